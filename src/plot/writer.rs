//! The SVG writer: elements with fixed-precision numbers and escaped text, so that the same
//! picture is the same bytes.

use super::*;

#[derive(Default)]
pub(super) struct Svg {
    pub(super) out: String,
}

impl Svg {
    pub(super) fn raw(&mut self, t: &str) {
        self.out.push_str(t);
    }

    /// A text element; `attrs` are extra attributes (already formatted).
    pub(super) fn text(&mut self, x: f64, y: f64, attrs: &str, content: &str) {
        let _ = writeln!(
            self.out,
            "<text x=\"{}\" y=\"{}\"{}{}>{}</text>",
            px(x),
            px(y),
            if attrs.is_empty() { "" } else { " " },
            attrs,
            esc(content)
        );
    }

    pub(super) fn line(&mut self, a: [f64; 2], b: [f64; 2], attrs: &str) {
        let _ = writeln!(
            self.out,
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" {attrs}/>",
            px(a[0]),
            px(a[1]),
            px(b[0]),
            px(b[1])
        );
    }

    /// An arrow from `a` to `b` (pixels) with a filled head at `b`.
    pub(super) fn arrow(
        &mut self,
        a: [f64; 2],
        b: [f64; 2],
        colour: &str,
        width: f64,
        attrs: &str,
    ) {
        let d = [b[0] - a[0], b[1] - a[1]];
        let len = d[0].hypot(d[1]);
        if len <= 0.0 {
            return;
        }
        let u = [d[0] / len, d[1] / len];
        let head = 10.0_f64.min(0.6 * len);
        let base = [b[0] - head * u[0], b[1] - head * u[1]];
        let n = [-u[1] * 0.42 * head, u[0] * 0.42 * head];
        let _ = writeln!(
            self.out,
            "<g {attrs}><line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{colour}\" \
             stroke-width=\"{}\"/><polygon points=\"{},{} {},{} {},{}\" fill=\"{colour}\"/></g>",
            px(a[0]),
            px(a[1]),
            px(base[0]),
            px(base[1]),
            px(width),
            px(b[0]),
            px(b[1]),
            px(base[0] + n[0]),
            px(base[1] + n[1]),
            px(base[0] - n[0]),
            px(base[1] - n[1]),
        );
    }
}

/// A number with `d` decimals, never "-0.00", never "NaN".
pub(super) fn num(x: f64, d: usize) -> String {
    if !x.is_finite() {
        return if x.is_nan() {
            "nan".into()
        } else if x > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        };
    }
    let s = format!("{x:.d$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.bytes().all(|c| c == b'0' || c == b'.') => rest.to_string(),
        _ => s,
    }
}

/// A pixel coordinate: 2 decimals, clamped to a sane range.
pub(super) fn px(x: f64) -> String {
    let x = if x.is_finite() {
        x.clamp(-1e5, 1e5)
    } else {
        0.0
    };
    num(x, 2)
}

/// XML-escapes text and attribute values.
pub(super) fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c if (c as u32) < 0x20 && c != '\n' && c != '\t' => o.push(' '),
            c => o.push(c),
        }
    }
    o
}
