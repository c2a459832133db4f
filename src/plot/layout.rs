//! Layout: text-width estimates, line wrapping, axis ticks, and the geometry that keeps labels
//! clear of the drawing (obstacles, directions, rotations).

/// A rough width of `text` in pixels (DejaVu Sans averages ≈ 0.6 em, bold ≈ 0.66 em), to keep
/// labels inside the plot.
pub(super) fn text_width(text: &str, size: f64, bold: bool) -> f64 {
    let em = if bold { 0.66 } else { 0.6 };
    text.chars().count() as f64 * em * size
}

/// Splits `text` into lines of at most `width` characters at spaces (a longer word gets its
/// own line).
pub(super) fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut cur = String::new();
    for word in text.split(' ').filter(|w| !w.is_empty()) {
        if !cur.is_empty() && cur.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut cur));
        }
        if !cur.is_empty() {
            cur.push(' ');
        }
        cur.push_str(word);
    }
    if !cur.is_empty() || lines.is_empty() {
        lines.push(cur);
    }
    lines
}

/// Nice tick values in `[lo, hi]` (steps 1, 2, 5 × 10^k) and the decimals to print them.
pub(super) fn ticks(lo: f64, hi: f64, target: f64) -> (Vec<f64>, usize) {
    let span = hi - lo;
    if span.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) || !span.is_finite() {
        return (vec![lo], 2);
    }
    let raw = span / target;
    let mag = 10f64.powf(raw.log10().floor());
    let r = raw / mag;
    let m = if r < 1.5 {
        1.0
    } else if r < 3.0 {
        2.0
    } else if r < 7.0 {
        5.0
    } else {
        10.0
    };
    let step = m * mag;
    let decimals = (-(step.log10().floor())).max(0.0) as usize;
    let k0 = (lo / step).ceil() as i64;
    let k1 = (hi / step).floor() as i64;
    ((k0..=k1).map(|k| k as f64 * step).collect(), decimals)
}

/// The pixel direction of an object-space unit vector (y flipped).
pub(super) fn pdir(n: [f64; 2]) -> [f64; 2] {
    [n[0], -n[1]]
}

pub(super) fn add(a: [f64; 2], b: [f64; 2], k: f64) -> [f64; 2] {
    [a[0] + k * b[0], a[1] + k * b[1]]
}

pub(super) fn unit(v: [f64; 2]) -> Option<[f64; 2]> {
    let l = v[0].hypot(v[1]);
    (l > 1e-12).then(|| [v[0] / l, v[1] / l])
}

/// What labels must keep clear of (pixels): points with a radius, and segments.
#[derive(Default)]
pub(super) struct Obstacles {
    pub(super) points: Vec<([f64; 2], f64)>,
    pub(super) segments: Vec<([f64; 2], [f64; 2])>,
}

impl Obstacles {
    /// The free distance around `q`.
    pub(super) fn clearance(&self, q: [f64; 2]) -> f64 {
        let d = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
        let pts = self.points.iter().map(|&(c, r)| d(q, c) - r);
        let segs = self.segments.iter().map(|&(a, b)| {
            let ab = [b[0] - a[0], b[1] - a[1]];
            let l2 = ab[0] * ab[0] + ab[1] * ab[1];
            let t = if l2 > 0.0 {
                (((q[0] - a[0]) * ab[0] + (q[1] - a[1]) * ab[1]) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            d(q, add(a, ab, t))
        });
        pts.chain(segs).fold(f64::INFINITY, f64::min)
    }

    /// The first candidate with at least `need` clearance, else the clearest one.
    pub(super) fn place(&self, candidates: &[[f64; 2]], need: f64) -> [f64; 2] {
        let mut best = candidates[0];
        let mut best_c = f64::NEG_INFINITY;
        for &q in candidates {
            let c = self.clearance(q);
            if c >= need {
                return q;
            }
            if c > best_c {
                best_c = c;
                best = q;
            }
        }
        best
    }
}

/// Whether the pixel point `q` is inside the polygon with pixel vertices `v` (even–odd rule).
pub(super) fn inside(v: &[[f64; 2]], q: [f64; 2]) -> bool {
    let mut c = false;
    for i in 0..v.len() {
        let (a, b) = (v[i], v[(i + 1) % v.len()]);
        if (a[1] > q[1]) != (b[1] > q[1]) {
            let x = a[0] + (q[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if q[0] < x {
                c = !c;
            }
        }
    }
    c
}

pub(super) fn rotate(v: [f64; 2], deg: f64) -> [f64; 2] {
    let (sn, cs) = deg.to_radians().sin_cos();
    [cs * v[0] - sn * v[1], sn * v[0] + cs * v[1]]
}
