//! A byte-deterministic SVG picture of a solved fourth-finger problem, after the paper's
//! Figures 4 and 5 (§IV).
//!
//! The paper illustrates each worked example with two panels: a) the distances D_p(τ4) from the
//! origin to the faces of P_w through w4, the range of possible solutions R_edge ∩ R_fc (dark
//! segment) and the maximum Q (white circle); b) the object with the possible solutions on the
//! fourth edge (dark segment) and the optimal position of the fourth finger (white circle).
//! [`render`] draws the same two panels side by side:
//!
//! - the **curve panel** (Fig. 4a / 5a): D1, D2, D3 (the faces opposite fixed fingers 1–3, see
//!   [`crate::method::solver::faces`]) and the fixed face D0 (w1 w2 w3, constant), their lower envelope
//!   Q(τ4) = max(0, min(D1, D2, D3, D0)) drawn thick, R_fc as a band, R_edge and
//!   R_edge ∩ R_fc as bars under the τ4 axis, and the optimum (τ4opt, Q) as a white circle;
//! - the **object panel** (Fig. 4b / 5b) in polygon mode: the polygon, its vertices and edges,
//!   the centre of mass, the three fixed fingers with their forces along the inward normals, the
//!   feasible part of the fourth edge (thick) and the optimal fourth contact (white circle);
//!   in wrench mode (no polygon, as in the paper's tables) the **force-space panel** instead:
//!   the unit circle, the forces f1–f4, the force polygon P_f, the circle of radius Q_f
//!   (eq. (12), Lemma 1) and the internal bound C_ij of Proposition 3.
//!
//! The writer is hand-written and pure: numbers are printed with fixed decimals (2 for pixel
//! coordinates), so the same input always gives the same bytes. Elements carry stable `id`s
//! (`curve-D1`, `curve-D2`, `curve-D3`, `curve-D0`, `curve-Q`, `band-rfc`, `band-redge`,
//! `feasible-tau`, `optimum`, `object`, `feasible-segment`, `optimal-contact`, …) and the
//! panels carry their data → pixel transforms as `data-*` attributes, so that tests and other
//! tools can find and check them.

use std::fmt::Write as _;

use crate::geometry::polygon::Polygon;
use crate::interval::Interval;
use crate::method::solver::{Solution, faces};
use crate::method::wrench::{FaceDistance, det_wrenches};
use crate::problem::FourthFinger;
use crate::problem::{Contact, EdgeTorque};

/// Width of the SVG viewBox (pixels).
pub const WIDTH: f64 = 1000.0;
/// Height of the SVG viewBox (pixels).
pub const HEIGHT: f64 = 490.0;
/// Uniform samples per curve (the special points — candidates, the optimum, range ends — are
/// added to them, so that the Q path passes exactly through the optimum).
pub const SAMPLES: usize = 400;

/// Plot area of the curve panel, pixels.
const PLOT_LEFT: f64 = 540.0;
const PLOT_RIGHT: f64 = 980.0;
const PLOT_TOP: f64 = 86.0;
/// Without an optimum the plot area starts lower, leaving room for the note above it.
const NOTE_ROOM: f64 = 40.0;
const PLOT_BOTTOM: f64 = 352.0;
/// The bars of R_edge and R_edge ∩ R_fc under the τ4 axis.
const BAR_TOP: f64 = 360.0;
const BAR_HEIGHT: f64 = 9.0;

/// The object (or force-space) panel's drawing box, pixels.
const OBJ_LEFT: f64 = 20.0;
const OBJ_RIGHT: f64 = 460.0;
const OBJ_TOP: f64 = 86.0;
const OBJ_BOTTOM: f64 = 440.0;

/// Length of a finger's force arrow and the radius of a finger dot, pixels.
const ARROW_LEN: f64 = 44.0;
const DOT_R: f64 = 5.0;

const FONT: &str = "DejaVu Sans, Helvetica, Arial, sans-serif";

/// What to draw: the solved problem, and the polygon-mode extras when there is a polygon.
#[derive(Debug, Clone, Copy)]
pub struct PlotInput<'a> {
    /// The picture's title (typically the input's `name`, or its file stem); escaped.
    pub title: &'a str,
    /// The wrench-space problem that was solved.
    pub problem: &'a FourthFinger,
    /// Its solution ([`crate::method::solver::solve`]).
    pub solution: &'a Solution,
    /// The object, in polygon mode; `None` in wrench mode (the force-space panel is drawn).
    pub polygon: Option<PolygonPlot<'a>>,
}

/// The polygon-mode extras of a [`PlotInput`] (all from [`crate::problem::Prepared`]).
#[derive(Debug, Clone, Copy)]
pub struct PolygonPlot<'a> {
    /// The object.
    pub polygon: &'a Polygon,
    /// The centre of mass used for the torques.
    pub center: [f64; 2],
    /// The three fixed fingers.
    pub contacts: [Contact; 3],
    /// The fourth edge's torque map (`at` ↔ τ4).
    pub fourth: EdgeTorque,
}

/// The data → pixel mapping of the curve panel (Figs. 4a and 5a): τ4 on the horizontal axis,
/// the face distances on the vertical one.
///
/// The same numbers are written on the panel's `<g id="curve-panel">` as `data-tau-min`,
/// `data-tau-max`, `data-dist-min`, `data-dist-max`, `data-left`, `data-right`, `data-bottom`
/// and `data-top`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveAxes {
    /// The τ4 window `[min, max]` (R_edge and the nearby finite ends of R_fc, widened by 30%).
    pub tau: [f64; 2],
    /// The distance range `[min, max]` (from min(0, the curves) — but not below −0.35 × max —
    /// to the largest curve value on the window, plus 8%).
    pub dist: [f64; 2],
    /// Pixel x of `tau[0]` and `tau[1]`.
    pub x: [f64; 2],
    /// Pixel y of `dist[0]` (bottom) and `dist[1]` (top).
    pub y: [f64; 2],
}

impl CurveAxes {
    /// The pixel position of the data point (τ4, distance).
    pub fn map(&self, tau: f64, dist: f64) -> [f64; 2] {
        let u = (tau - self.tau[0]) / (self.tau[1] - self.tau[0]);
        let v = (dist - self.dist[0]) / (self.dist[1] - self.dist[0]);
        [
            self.x[0] + u * (self.x[1] - self.x[0]),
            self.y[0] + v * (self.y[1] - self.y[0]),
        ]
    }
}

/// The data → pixel mapping of the object panel (Figs. 4b and 5b): a uniform scale with y up,
/// `px = ox + scale · x`, `py = oy − scale · y`; written on `<g id="object-panel">` as
/// `data-scale`, `data-ox`, `data-oy`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectTransform {
    /// Pixels per object unit (the same in x and y: the aspect ratio is kept).
    pub scale: f64,
    /// Pixel x of the object's x = 0.
    pub ox: f64,
    /// Pixel y of the object's y = 0.
    pub oy: f64,
}

impl ObjectTransform {
    /// The pixel position of an object point.
    pub fn map(&self, p: [f64; 2]) -> [f64; 2] {
        [self.ox + self.scale * p[0], self.oy - self.scale * p[1]]
    }
}

/// The curves of the curve panel, evaluated.
struct Curves {
    axes: CurveAxes,
    faces: [FaceDistance; 3],
    d0: f64,
    taus: Vec<f64>,
}

impl Curves {
    fn value(&self, curve: usize, t: f64) -> f64 {
        match curve {
            0..=2 => self.faces[curve].eval(t),
            3 => self.d0,
            _ => q_of(&self.faces, self.d0, t),
        }
    }
}

/// Q(τ4) = max(0, min(D1, D2, D3, D0)), as the solver computes it.
fn q_of(faces: &[FaceDistance; 3], d0: f64, t: f64) -> f64 {
    faces.iter().map(|f| f.eval(t)).fold(d0, f64::min).max(0.0)
}

/// Rounds to 6 decimals, so that the `data-*` attributes (printed with 6 decimals) are exact.
fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

/// The orientation sign of the face distances: sign(β4) = sign(−det(w1, w2, w3)), as in
/// [`crate::method::range::force_closure_range`] (1 when the fixed wrenches are coplanar with 0).
fn face_sign(problem: &FourthFinger, solution: &Solution) -> f64 {
    if let Some(r) = solution.r_fc {
        return r.sign;
    }
    let b4 = -det_wrenches(problem.fixed[0], problem.fixed[1], problem.fixed[2]);
    if b4 < 0.0 { -1.0 } else { 1.0 }
}

fn curves(input: &PlotInput) -> Curves {
    let (problem, sol) = (input.problem, input.solution);
    let faces = faces(&problem.fixed, problem.alpha, face_sign(problem, sol));
    let d0 = sol.fixed_face.unwrap_or(0.0);
    // The τ4 window: R_edge, extended to the finite ends of R_fc that are not too far away.
    let e = sol.r_edge;
    let le = if e.len() > 1e-9 * (1.0 + e.min.abs()) {
        e.len()
    } else {
        1.0
    };
    let (mut lo, mut hi) = (e.min, e.max);
    if let Some(r) = sol.r_fc {
        for end in [r.range.min, r.range.max] {
            if end.is_finite() && end >= e.min - 2.0 * le && end <= e.max + 2.0 * le {
                lo = lo.min(end);
                hi = hi.max(end);
            }
        }
    }
    let pad = 0.3 * (hi - lo).max(le);
    let tau = [round6(lo - pad), round6(hi + pad)];
    // Samples: uniform, plus every special point inside the window.
    let mut taus: Vec<f64> = (0..SAMPLES)
        .map(|i| tau[0] + (tau[1] - tau[0]) * i as f64 / (SAMPLES - 1) as f64)
        .collect();
    let mut extra: Vec<f64> = sol.candidates.iter().map(|c| c.tau).collect();
    extra.extend(sol.tau);
    extra.extend([e.min, e.max]);
    for i in [sol.r_fc.map(|r| r.range), sol.feasible, sol.plateau]
        .into_iter()
        .flatten()
    {
        extra.extend([i.min, i.max]);
    }
    extra.extend(faces.iter().filter_map(|f| f.stationary()));
    taus.extend(
        extra
            .into_iter()
            .filter(|t| t.is_finite() && *t > tau[0] && *t < tau[1]),
    );
    taus.sort_by(f64::total_cmp);
    taus.dedup();
    // The distance range.
    let (mut dmin, mut dmax) = (d0, d0);
    for &t in &taus {
        for f in &faces {
            let v = f.eval(t);
            dmin = dmin.min(v);
            dmax = dmax.max(v);
        }
    }
    let top = if dmax > 0.0 { 1.08 * dmax } else { 1.0 };
    let bottom = dmin.max(-0.35 * top).min(0.0);
    let dist = [round6(bottom), round6(top)];
    Curves {
        axes: CurveAxes {
            tau,
            dist,
            x: [PLOT_LEFT, PLOT_RIGHT],
            y: [
                PLOT_BOTTOM,
                if has_optimum(sol) {
                    PLOT_TOP
                } else {
                    PLOT_TOP + NOTE_ROOM
                },
            ],
        },
        faces,
        d0,
        taus,
    }
}

/// Whether the picture marks an optimum (force closure with a τ4).
fn has_optimum(sol: &Solution) -> bool {
    sol.force_closure && sol.tau.is_some()
}

/// The axes of the curve panel that [`render`] uses for this input, so that a caller can find
/// any data point, e.g. the optimum (τ4opt, Q), on the picture.
pub fn curve_axes(input: &PlotInput) -> CurveAxes {
    curves(input).axes
}

/// The object panel's transform that [`render`] uses (polygon mode), `None` in wrench mode.
pub fn object_transform(input: &PlotInput) -> Option<ObjectTransform> {
    input.polygon.as_ref().map(object_fit)
}

fn object_fit(pp: &PolygonPlot) -> ObjectTransform {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for p in pp.polygon.vertices().iter().chain([&pp.center]) {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    // Room for the arrows and labels outside the object.
    let margin = ARROW_LEN + 26.0;
    let (bw, bh) = (
        OBJ_RIGHT - OBJ_LEFT - 2.0 * margin,
        OBJ_BOTTOM - OBJ_TOP - 2.0 * margin,
    );
    let (w, h) = ((hi[0] - lo[0]).max(1e-12), (hi[1] - lo[1]).max(1e-12));
    let scale = round6((bw / w).min(bh / h));
    let cx = 0.5 * (OBJ_LEFT + OBJ_RIGHT);
    let cy = 0.5 * (OBJ_TOP + OBJ_BOTTOM);
    ObjectTransform {
        scale,
        ox: round6(cx - scale * 0.5 * (lo[0] + hi[0])),
        oy: round6(cy + scale * 0.5 * (lo[1] + hi[1])),
    }
}

/// Renders the picture: a complete, standalone SVG document (1000 × 490 viewBox), the same bytes
/// for the same input.
///
/// Left: the object panel (polygon mode, the paper's Figs. 4b and 5b) or the force-space panel
/// (wrench mode). Right: the distances to the faces of P_w as functions of τ4 with Q, R_fc,
/// R_edge and the optimum (Figs. 4a and 5a). Without force closure the curves and ranges are
/// still drawn, without an optimum, under a note `no force closure: <reason>`.
///
/// # Example
/// ```
/// use grasp4::{FourthFinger, Interval, PlotInput, Wrench, render, solve};
///
/// let problem = FourthFinger {
///     fixed: [Wrench::new(0.0, 0.2), Wrench::new(2.7744, 1.0), Wrench::new(1.5708, 0.4)],
///     alpha: 4.1123,
///     edge_range: Interval::new(-2.4630, -0.1609),
/// };
/// let solution = solve(&problem);
/// let svg = render(&PlotInput { title: "case 3", problem: &problem, solution: &solution, polygon: None });
/// assert!(svg.starts_with("<?xml") && svg.trim_end().ends_with("</svg>"));
/// ```
#[must_use]
pub fn render(input: &PlotInput) -> String {
    let mut s = Svg::default();
    let sol = input.solution;
    s.raw(&format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
         <svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
         viewBox=\"0 0 {w} {h}\" font-family=\"{FONT}\" font-size=\"13\">\n",
        w = WIDTH,
        h = HEIGHT
    ));
    s.raw(&format!("<title>{}</title>\n", esc(input.title)));
    s.raw(
        "<desc>Optimal fourth finger (Cornella and Suarez, 4-finger frictionless grasps, \
         after Figs. 4 and 5): left, the object or the force space; right, the distances to \
         the faces of P_w as functions of tau4, Q and the optimum.</desc>\n",
    );
    s.raw(&format!(
        "<rect x=\"0\" y=\"0\" width=\"{WIDTH}\" height=\"{HEIGHT}\" fill=\"#ffffff\"/>\n"
    ));
    // Title line.
    let summary = match (sol.force_closure, sol.tau) {
        (true, Some(t)) => format!(
            "optimum \u{3c4}4 = {}, Q = {}",
            num(t, 4),
            num(sol.quality, 4)
        ),
        _ => "no force closure".to_string(),
    };
    s.raw(&format!(
        "<text id=\"title\" x=\"{}\" y=\"26\" text-anchor=\"middle\" font-size=\"18\">\
         <tspan font-weight=\"bold\">{}</tspan> \u{2014} {}</text>\n",
        px(WIDTH / 2.0),
        esc(input.title),
        esc(&summary)
    ));
    s.raw(&format!(
        "<line x1=\"{x}\" y1=\"44\" x2=\"{x}\" y2=\"{}\" stroke=\"#bbbbbb\" stroke-width=\"1\"/>\n",
        px(HEIGHT - 10.0),
        x = px(OBJ_RIGHT + 12.0)
    ));
    match &input.polygon {
        Some(pp) => object_panel(&mut s, input, pp),
        None => force_panel(&mut s, input),
    }
    curve_panel(&mut s, input);
    s.raw("</svg>\n");
    s.out
}

#[derive(Default)]
struct Svg {
    out: String,
}

impl Svg {
    fn raw(&mut self, t: &str) {
        self.out.push_str(t);
    }

    /// A text element; `attrs` are extra attributes (already formatted).
    fn text(&mut self, x: f64, y: f64, attrs: &str, content: &str) {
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

    fn line(&mut self, a: [f64; 2], b: [f64; 2], attrs: &str) {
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
    fn arrow(&mut self, a: [f64; 2], b: [f64; 2], colour: &str, width: f64, attrs: &str) {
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
fn num(x: f64, d: usize) -> String {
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
fn px(x: f64) -> String {
    let x = if x.is_finite() {
        x.clamp(-1e5, 1e5)
    } else {
        0.0
    };
    num(x, 2)
}

/// A rough width of `text` in pixels (DejaVu Sans averages ≈ 0.6 em, bold ≈ 0.66 em), to keep
/// labels inside the plot.
fn text_width(text: &str, size: f64, bold: bool) -> f64 {
    let em = if bold { 0.66 } else { 0.6 };
    text.chars().count() as f64 * em * size
}

/// Splits `text` into lines of at most `width` characters at spaces (a longer word gets its
/// own line).
fn wrap(text: &str, width: usize) -> Vec<String> {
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

/// XML-escapes text and attribute values.
fn esc(s: &str) -> String {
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

/// "D1"… labels of the faces opposite fixed fingers 1–3.
const CURVE_NAMES: [&str; 5] = ["D1", "D2", "D3", "D0", "Q"];
/// Colour, dash pattern and width of each curve: distinguishable in greyscale by the dashes.
const CURVE_STYLE: [(&str, &str, f64); 5] = [
    ("#1f5fa8", "", 1.8),
    ("#c0392b", "9 5", 1.8),
    ("#1e8449", "2 3", 2.2),
    ("#7d3c98", "10 4 2 4", 1.8),
    ("#000000", "", 3.6),
];

fn curve_style(i: usize) -> String {
    let (c, dash, w) = CURVE_STYLE[i];
    let mut a = format!(
        "fill=\"none\" stroke=\"{c}\" stroke-width=\"{}\" stroke-linejoin=\"round\"",
        num(w, 1)
    );
    if !dash.is_empty() {
        let _ = write!(a, " stroke-dasharray=\"{dash}\"");
    }
    a
}

/// Nice tick values in `[lo, hi]` (steps 1, 2, 5 × 10^k) and the decimals to print them.
fn ticks(lo: f64, hi: f64, target: f64) -> (Vec<f64>, usize) {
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

fn curve_panel(s: &mut Svg, input: &PlotInput) {
    let sol = input.solution;
    let c = curves(input);
    let a = c.axes;
    let _ = writeln!(
        s.out,
        "<g id=\"curve-panel\" data-tau-min=\"{}\" data-tau-max=\"{}\" data-dist-min=\"{}\" \
         data-dist-max=\"{}\" data-left=\"{}\" data-right=\"{}\" data-bottom=\"{}\" data-top=\"{}\">",
        num(a.tau[0], 6),
        num(a.tau[1], 6),
        num(a.dist[0], 6),
        num(a.dist[1], 6),
        px(a.x[0]),
        px(a.x[1]),
        px(a.y[0]),
        px(a.y[1]),
    );
    // Panel title (the case of Proposition 3).
    let cx = 0.5 * (PLOT_LEFT + PLOT_RIGHT);
    let title = match sol.class {
        Some(cl) => format!("Case {}: distances to the faces of P_w", cl.case.number()),
        None => "Distances to the faces of P_w".to_string(),
    };
    s.text(
        cx,
        56.0,
        "id=\"curve-title\" text-anchor=\"middle\" font-size=\"16\" font-weight=\"bold\"",
        &title,
    );
    if let Some(cl) = sol.class {
        let kind = match sol.r_fc.map(|r| r.kind()) {
            Some(crate::method::range::RangeType::Limited) => "limited",
            _ => "infinite",
        };
        // Proposition 3: Cases 1 and 2 have C_ij ≥ Q_f, Cases 3 and 4 C_ij < Q_f.
        let rel = if cl.case.number() <= 2 {
            "\u{2265}"
        } else {
            "<"
        };
        s.text(
            cx,
            74.0,
            "text-anchor=\"middle\" font-size=\"13\" fill=\"#333333\"",
            &format!(
                "C{}{} = {} {rel} Q_f = {}, R_fc {kind}",
                cl.pair[0] + 1,
                cl.pair[1] + 1,
                num(cl.c_ij, 4),
                num(cl.q_f, 4)
            ),
        );
    }
    // Clip region and frame.
    let top = a.y[1];
    let (w, h) = (PLOT_RIGHT - PLOT_LEFT, PLOT_BOTTOM - top);
    let _ = writeln!(
        s.out,
        "<clipPath id=\"plot-clip\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath>",
        px(PLOT_LEFT),
        px(top),
        px(w),
        px(h)
    );
    // R_fc band.
    let clamp_x = |t: f64| t.clamp(a.tau[0], a.tau[1]);
    if let Some(r) = sol.r_fc {
        let (t0, t1) = (clamp_x(r.range.min), clamp_x(r.range.max));
        if t1 > t0 {
            let (x0, x1) = (a.map(t0, 0.0)[0], a.map(t1, 0.0)[0]);
            let _ = writeln!(
                s.out,
                "<rect id=\"band-rfc\" data-min=\"{}\" data-max=\"{}\" x=\"{}\" y=\"{}\" \
                 width=\"{}\" height=\"{}\" fill=\"#d6e6f5\"/>",
                num(r.range.min, 6),
                num(r.range.max, 6),
                px(x0),
                px(top),
                px(x1 - x0),
                px(h)
            );
            s.text(
                x0 + 4.0,
                top + 14.0,
                "font-size=\"12\" fill=\"#2c5a85\"",
                "R_fc",
            );
        }
    }
    // Grid and ticks.
    let (xt, xd) = ticks(a.tau[0], a.tau[1], 7.0);
    let (yt, yd) = ticks(a.dist[0], a.dist[1], 6.0);
    s.raw("<g id=\"grid\" stroke=\"#e3e3e3\" stroke-width=\"1\">\n");
    for &t in &xt {
        let x = a.map(t, 0.0)[0];
        s.line([x, top], [x, PLOT_BOTTOM], "");
    }
    for &d in &yt {
        let y = a.map(a.tau[0], d)[1];
        s.line([PLOT_LEFT, y], [PLOT_RIGHT, y], "");
    }
    s.raw("</g>\n");
    // The zero line.
    if a.dist[0] < 0.0 {
        let y = a.map(a.tau[0], 0.0)[1];
        s.line(
            [PLOT_LEFT, y],
            [PLOT_RIGHT, y],
            "id=\"zero-line\" stroke=\"#777777\" stroke-width=\"1\"",
        );
    }
    // The curves: one path each, clipped to the plot area.
    s.raw("<g clip-path=\"url(#plot-clip)\">\n");
    let lim = [
        a.dist[0] - (a.dist[1] - a.dist[0]),
        a.dist[1] + (a.dist[1] - a.dist[0]),
    ];
    let mut drawn: Vec<[f64; 2]> = Vec::with_capacity(5 * c.taus.len());
    for (i, name) in CURVE_NAMES.iter().enumerate() {
        let mut d = String::with_capacity(c.taus.len() * 16);
        for (k, &t) in c.taus.iter().enumerate() {
            let v = c.value(i, t).clamp(lim[0], lim[1]);
            let p = a.map(t, v);
            drawn.push(p);
            let _ = write!(
                d,
                "{}{} {}",
                if k == 0 { "M" } else { " L" },
                px(p[0]),
                px(p[1])
            );
        }
        let _ = writeln!(
            s.out,
            "<path id=\"curve-{name}\" class=\"curve\" {} d=\"{d}\"/>",
            curve_style(i)
        );
    }
    s.raw("</g>\n");
    // Frame, ticks and labels.
    let _ = writeln!(
        s.out,
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#333333\" \
         stroke-width=\"1\"/>",
        px(PLOT_LEFT),
        px(top),
        px(w),
        px(h)
    );
    s.raw("<g id=\"ticks\" stroke=\"#333333\" stroke-width=\"1\">\n");
    for &t in &xt {
        let x = a.map(t, 0.0)[0];
        s.line([x, PLOT_BOTTOM], [x, PLOT_BOTTOM - 5.0], "");
    }
    for &d in &yt {
        let y = a.map(a.tau[0], d)[1];
        s.line([PLOT_LEFT, y], [PLOT_LEFT + 5.0, y], "");
    }
    s.raw("</g>\n");
    let label_y = BAR_TOP + BAR_HEIGHT + 16.0;
    for &t in &xt {
        let x = a.map(t, 0.0)[0];
        s.text(
            x,
            label_y,
            "text-anchor=\"middle\" font-size=\"13\"",
            &num(t, xd),
        );
    }
    for &d in &yt {
        let y = a.map(a.tau[0], d)[1];
        s.text(
            PLOT_LEFT - 6.0,
            y + 4.5,
            "text-anchor=\"end\" font-size=\"13\"",
            &num(d, yd),
        );
    }
    s.text(
        cx,
        label_y + 20.0,
        "id=\"x-label\" text-anchor=\"middle\" font-size=\"15\"",
        "\u{3c4}4",
    );
    let ylx = PLOT_LEFT - 52.0;
    let yly = 0.5 * (top + PLOT_BOTTOM);
    let _ = writeln!(
        s.out,
        "<text id=\"y-label\" x=\"{x}\" y=\"{y}\" text-anchor=\"middle\" font-size=\"15\" \
         transform=\"rotate(-90 {x} {y})\">distance</text>",
        x = px(ylx),
        y = px(yly)
    );
    // R_edge and R_edge ∩ R_fc bars under the axis.
    let e = sol.r_edge;
    let (x0, x1) = (a.map(e.min, 0.0)[0], a.map(e.max, 0.0)[0]);
    let _ = writeln!(
        s.out,
        "<rect id=\"band-redge\" data-min=\"{}\" data-max=\"{}\" x=\"{}\" y=\"{}\" width=\"{}\" \
         height=\"{}\" fill=\"#f5cba7\" stroke=\"#935116\" stroke-width=\"1\"/>",
        num(e.min, 6),
        num(e.max, 6),
        px(x0),
        px(BAR_TOP),
        px((x1 - x0).max(1.0)),
        px(BAR_HEIGHT)
    );
    if let Some(f) = sol.feasible {
        let (x0, x1) = (a.map(f.min, 0.0)[0], a.map(f.max, 0.0)[0]);
        let _ = writeln!(
            s.out,
            "<rect id=\"feasible-tau\" data-min=\"{}\" data-max=\"{}\" x=\"{}\" y=\"{}\" \
             width=\"{}\" height=\"{}\" fill=\"#222222\"/>",
            num(f.min, 6),
            num(f.max, 6),
            px(x0),
            px(BAR_TOP),
            px((x1 - x0).max(2.0)),
            px(BAR_HEIGHT)
        );
    }
    // The optimum, or the note.
    if let (true, Some(t)) = (sol.force_closure, sol.tau) {
        let q = sol.quality;
        let p = a.map(t, q);
        let base = a.map(t, a.dist[0].max(0.0));
        s.line(
            p,
            [base[0], PLOT_BOTTOM],
            "id=\"optimum-guide\" stroke=\"#555555\" stroke-width=\"1\" stroke-dasharray=\"2 3\"",
        );
        let _ = writeln!(
            s.out,
            "<circle id=\"optimum\" data-tau=\"{}\" data-q=\"{}\" cx=\"{}\" cy=\"{}\" r=\"6\" \
             fill=\"#ffffff\" stroke=\"#000000\" stroke-width=\"2\"/>",
            num(t, 6),
            num(q, 6),
            px(p[0]),
            px(p[1])
        );
        let label = format!("\u{3c4}4 = {}, Q = {}", num(t, 4), num(q, 4));
        let plateau = sol
            .plateau
            .map(|pl| format!("plateau {} to {}", num(pl.min, 4), num(pl.max, 4)));
        // The label box: the candidate position (around the marker, inside the plot) that
        // covers the fewest curve points; ties go to the first (above, centred).
        let width = text_width(&label, 14.0, true)
            .max(plateau.as_ref().map_or(0.0, |l| text_width(l, 13.0, false)));
        let height = if plateau.is_some() { 38.0 } else { 21.0 };
        let mut cands = Vec::with_capacity(12);
        for gap in [10.0, 36.0] {
            cands.extend([
                (p[0] - 0.5 * width, p[1] - gap - 2.0 - height),
                (p[0] + gap, p[1] - gap - height),
                (p[0] - gap - width, p[1] - gap - height),
                (p[0] - 0.5 * width, p[1] + gap + 2.0),
                (p[0] + gap, p[1] + gap),
                (p[0] - gap - width, p[1] + gap),
            ]);
        }
        let mut best = (usize::MAX, 0.0, 0.0);
        for (x, y) in cands {
            let x = x.clamp(PLOT_LEFT + 4.0, PLOT_RIGHT - 4.0 - width);
            let y = y.clamp(top + 4.0, PLOT_BOTTOM - 4.0 - height);
            let hit = |q: &[f64; 2]| {
                q[0] >= x - 4.0
                    && q[0] <= x + width + 4.0
                    && q[1] >= y - 4.0
                    && q[1] <= y + height + 4.0
            };
            // Covering Q (the last curve drawn) costs most.
            let q_from = drawn.len() - c.taus.len();
            let mut score = drawn[..q_from].iter().filter(|q| hit(q)).count()
                + 5 * drawn[q_from..].iter().filter(|q| hit(q)).count();
            // Never over the marker itself.
            if (p[0] - (x + 0.5 * width)).abs() < 0.5 * width + 8.0
                && (p[1] - (y + 0.5 * height)).abs() < 0.5 * height + 8.0
            {
                score += 10_000;
            }
            if score < best.0 {
                best = (score, x, y);
            }
        }
        let (_, bx, by) = best;
        let _ = writeln!(
            s.out,
            "<rect id=\"optimum-label-bg\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" \
             rx=\"3\" fill=\"#ffffff\" fill-opacity=\"0.85\"/>",
            px(bx),
            px(by),
            px(width),
            px(height)
        );
        let (lx, ly) = (bx + 0.0, by + 16.0);
        let halo = "stroke=\"#ffffff\" stroke-width=\"4\" stroke-linejoin=\"round\" \
                    paint-order=\"stroke\"";
        s.text(
            lx,
            ly,
            &format!("id=\"optimum-label\" font-size=\"14\" font-weight=\"bold\" {halo}"),
            &label,
        );
        if let Some(pl) = plateau {
            s.text(
                lx,
                ly + 17.0,
                &format!("id=\"plateau-label\" font-size=\"13\" {halo}"),
                &pl,
            );
        }
    } else {
        let reason = sol
            .reason
            .map(|r| r.describe())
            .unwrap_or("Q = 0 everywhere on the edge");
        let note = format!("no force closure: {reason}");
        let _ = write!(
            s.out,
            "<text id=\"note\" x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"14\" \
             font-weight=\"bold\" fill=\"#922b21\">",
            px(cx),
            px(PLOT_TOP + 10.0)
        );
        for (k, line) in wrap(&note, 58).iter().enumerate() {
            let _ = write!(
                s.out,
                "<tspan x=\"{}\" dy=\"{}\">{}</tspan>",
                px(cx),
                if k == 0 { "0" } else { "17" },
                esc(line)
            );
        }
        s.raw("</text>\n");
    }
    curve_legend(s);
    s.raw("</g>\n");
}

fn curve_legend(s: &mut Svg) {
    s.raw("<g id=\"legend\" font-size=\"13\">\n");
    let y1 = 440.0;
    let y2 = 464.0;
    let labels = ["D1", "D2", "D3", "D0 (w1 w2 w3)", "Q(\u{3c4}4)"];
    let xs = [PLOT_LEFT - 40.0, 600.0, 680.0, 760.0, 900.0];
    for i in 0..5 {
        let x = xs[i];
        s.line(
            [x, y1 - 4.0],
            [x + 30.0, y1 - 4.0],
            &curve_style(i).replace("fill=\"none\" ", ""),
        );
        s.text(x + 36.0, y1, "", labels[i]);
    }
    let x = PLOT_LEFT - 40.0;
    let _ = writeln!(
        s.out,
        "<rect x=\"{}\" y=\"{}\" width=\"30\" height=\"12\" fill=\"#d6e6f5\" stroke=\"#9bb8d3\"/>",
        px(x),
        px(y2 - 10.0)
    );
    s.text(x + 36.0, y2, "", "R_fc");
    let x = 600.0;
    let _ = writeln!(
        s.out,
        "<rect x=\"{}\" y=\"{}\" width=\"30\" height=\"{}\" fill=\"#f5cba7\" stroke=\"#935116\"/>",
        px(x),
        px(y2 - 9.0),
        px(BAR_HEIGHT)
    );
    s.text(x + 36.0, y2, "", "R_edge");
    let x = 700.0;
    let _ = writeln!(
        s.out,
        "<rect x=\"{}\" y=\"{}\" width=\"30\" height=\"{}\" fill=\"#222222\"/>",
        px(x),
        px(y2 - 9.0),
        px(BAR_HEIGHT)
    );
    s.text(x + 36.0, y2, "", "R_edge \u{2229} R_fc");
    let x = 860.0;
    let _ = writeln!(
        s.out,
        "<circle cx=\"{}\" cy=\"{}\" r=\"6\" fill=\"#ffffff\" stroke=\"#000000\" \
         stroke-width=\"2\"/>",
        px(x + 15.0),
        px(y2 - 4.5)
    );
    s.text(x + 36.0, y2, "", "optimum");
    s.raw("</g>\n");
}

/// The pixel direction of an object-space unit vector (y flipped).
fn pdir(n: [f64; 2]) -> [f64; 2] {
    [n[0], -n[1]]
}

fn add(a: [f64; 2], b: [f64; 2], k: f64) -> [f64; 2] {
    [a[0] + k * b[0], a[1] + k * b[1]]
}

fn unit(v: [f64; 2]) -> Option<[f64; 2]> {
    let l = v[0].hypot(v[1]);
    (l > 1e-12).then(|| [v[0] / l, v[1] / l])
}

/// Where a finger's pieces go (pixels): the arrow from `tail` to `head` along the inward normal,
/// ending just outside the contact `p`, and the label beyond the tail.
struct FingerGeometry {
    p: [f64; 2],
    head: [f64; 2],
    tail: [f64; 2],
    label: [f64; 2],
}

impl FingerGeometry {
    fn new(p: [f64; 2], n: [f64; 2]) -> Self {
        let tail = add(p, n, -(DOT_R + 2.0 + ARROW_LEN));
        FingerGeometry {
            p,
            head: add(p, n, -(DOT_R + 2.0)),
            tail,
            label: add(tail, n, -12.0),
        }
    }
}

/// A finger: its force arrow, a dot (or the white circle of the optimum) and its label.
fn finger(s: &mut Svg, g: &FingerGeometry, label: &str, id: &str, optimal: bool) {
    let _ = writeln!(s.out, "<g id=\"{id}\">");
    s.arrow(g.tail, g.head, "#000000", 2.0, "class=\"force-arrow\"");
    if optimal {
        let _ = writeln!(
            s.out,
            "<circle id=\"optimal-contact\" cx=\"{}\" cy=\"{}\" r=\"6.5\" fill=\"#ffffff\" \
             stroke=\"#000000\" stroke-width=\"2.2\"/>",
            px(g.p[0]),
            px(g.p[1])
        );
    } else {
        let _ = writeln!(
            s.out,
            "<circle class=\"finger\" cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"#000000\"/>",
            px(g.p[0]),
            px(g.p[1]),
            px(DOT_R)
        );
    }
    s.text(
        g.label[0],
        g.label[1] + 5.0,
        "text-anchor=\"middle\" font-size=\"15\" font-weight=\"bold\"",
        label,
    );
    s.raw("</g>\n");
}

/// What labels must keep clear of (pixels): points with a radius, and segments.
#[derive(Default)]
struct Obstacles {
    points: Vec<([f64; 2], f64)>,
    segments: Vec<([f64; 2], [f64; 2])>,
}

impl Obstacles {
    /// The free distance around `q`.
    fn clearance(&self, q: [f64; 2]) -> f64 {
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
    fn place(&self, candidates: &[[f64; 2]], need: f64) -> [f64; 2] {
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
fn inside(v: &[[f64; 2]], q: [f64; 2]) -> bool {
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

fn rotate(v: [f64; 2], deg: f64) -> [f64; 2] {
    let (sn, cs) = deg.to_radians().sin_cos();
    [cs * v[0] - sn * v[1], sn * v[0] + cs * v[1]]
}

fn object_panel(s: &mut Svg, input: &PlotInput, pp: &PolygonPlot) {
    let sol = input.solution;
    let tr = object_fit(pp);
    let poly = pp.polygon;
    let n = poly.len();
    let _ = writeln!(
        s.out,
        "<g id=\"object-panel\" data-scale=\"{}\" data-ox=\"{}\" data-oy=\"{}\">",
        num(tr.scale, 6),
        num(tr.ox, 6),
        num(tr.oy, 6)
    );
    let cx = 0.5 * (OBJ_LEFT + OBJ_RIGHT);
    s.text(
        cx,
        56.0,
        "id=\"object-title\" text-anchor=\"middle\" font-size=\"16\" font-weight=\"bold\"",
        &format!("Object: fourth finger on edge e{}", pp.fourth.edge),
    );
    s.text(
        cx,
        74.0,
        "text-anchor=\"middle\" font-size=\"13\" fill=\"#333333\"",
        &format!(
            "fixed fingers on e{}, e{}, e{}",
            pp.contacts[0].edge, pp.contacts[1].edge, pp.contacts[2].edge
        ),
    );
    // The polygon.
    let mut pts = String::new();
    for (k, v) in poly.vertices().iter().enumerate() {
        let p = tr.map(*v);
        let _ = write!(
            pts,
            "{}{},{}",
            if k == 0 { "" } else { " " },
            px(p[0]),
            px(p[1])
        );
    }
    let _ = writeln!(
        s.out,
        "<polygon id=\"object\" points=\"{pts}\" fill=\"#e2e2e2\" stroke=\"#333333\" \
         stroke-width=\"1.5\" stroke-linejoin=\"round\"/>"
    );
    // The fourth edge (its usable part) and the feasible segment on it.
    let e4 = pp.fourth.edge;
    let a0 = tr.map(poly.point_at(e4, pp.fourth.at_min));
    let a1 = tr.map(poly.point_at(e4, pp.fourth.at_max));
    s.line(
        a0,
        a1,
        "id=\"fourth-edge\" stroke=\"#d35400\" stroke-width=\"4\" stroke-linecap=\"butt\"",
    );
    if let Some([t0, t1]) = feasible_on_edge(sol.feasible, &pp.fourth) {
        let p0 = tr.map(poly.point_at(e4, t0));
        let p1 = tr.map(poly.point_at(e4, t1));
        let _ = writeln!(
            s.out,
            "<line id=\"feasible-segment\" data-at-min=\"{}\" data-at-max=\"{}\" x1=\"{}\" \
             y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#111111\" stroke-width=\"7\" \
             stroke-linecap=\"butt\"/>",
            num(t0, 6),
            num(t1, 6),
            px(p0[0]),
            px(p0[1]),
            px(p1[0]),
            px(p1[1])
        );
    }
    // The fingers' geometry first: labels keep clear of it.
    let fixed: Vec<FingerGeometry> = pp
        .contacts
        .iter()
        .map(|ct| FingerGeometry::new(tr.map(ct.point), pdir(poly.inward_normal(ct.edge))))
        .collect();
    let optimal = sol.force_closure.then_some(sol.tau).flatten().map(|t| {
        let p = tr.map(poly.point_at(e4, pp.fourth.at(t)));
        FingerGeometry::new(p, pdir(poly.inward_normal(e4)))
    });
    let c = tr.map(pp.center);
    let mut obs = Obstacles::default();
    obs.points.push((c, 8.0));
    for g in fixed.iter().chain(optimal.as_ref()) {
        obs.points.push((g.p, DOT_R + 2.0));
        obs.points.push((g.label, 9.0));
        obs.segments.push((g.tail, g.head));
    }
    let pix: Vec<[f64; 2]> = poly.vertices().iter().map(|v| tr.map(*v)).collect();
    // Vertex labels outside, along the outward bisector or turned away from what is there.
    let mut vertex_pos = Vec::with_capacity(n);
    for i in 0..n {
        let prev = (i + n - 1) % n;
        let ni = poly.inward_normal(i);
        let np = poly.inward_normal(prev);
        let out = unit([-(ni[0] + np[0]), -(ni[1] + np[1])]).unwrap_or_else(|| {
            // A spike: the incoming edge's direction points outward.
            let (a, b) = poly.edge(prev);
            unit([b[0] - a[0], b[1] - a[1]]).unwrap_or([0.0, 1.0])
        });
        let cands: Vec<[f64; 2]> = [0.0, 50.0, -50.0, 100.0, -100.0]
            .iter()
            .flat_map(|&deg| [14.0, 22.0].map(|r| add(pix[i], rotate(pdir(out), deg), r)))
            .filter(|&q| !inside(&pix, q))
            .collect();
        let q = if cands.is_empty() {
            add(pix[i], pdir(out), 14.0)
        } else {
            obs.place(&cands, 14.0)
        };
        obs.points.push((q, 8.0));
        vertex_pos.push(q);
    }
    // Edge labels inside the object, at the midpoint or slid along the edge to keep clear.
    let mut edge_pos = Vec::with_capacity(n);
    for i in 0..n {
        let nrm = pdir(poly.inward_normal(i));
        let cands: Vec<[f64; 2]> = [0.5, 0.35, 0.65, 0.2, 0.8]
            .iter()
            .map(|&at| add(tr.map(poly.point_at(i, at)), nrm, 16.0))
            .collect();
        let q = obs.place(&cands, 14.0);
        obs.points.push((q, 8.0));
        edge_pos.push(q);
    }
    s.raw("<g id=\"edge-labels\" font-size=\"13\" fill=\"#555555\" text-anchor=\"middle\">\n");
    for (i, q) in edge_pos.iter().enumerate() {
        s.text(q[0], q[1] + 4.5, "", &format!("e{i}"));
    }
    s.raw("</g>\n");
    s.raw("<g id=\"vertex-labels\" font-size=\"13\" fill=\"#1a5276\" text-anchor=\"middle\">\n");
    for (i, q) in vertex_pos.iter().enumerate() {
        s.text(q[0], q[1] + 4.5, "", &format!("v{i}"));
    }
    s.raw("</g>\n");
    // Centre of mass.
    let _ = writeln!(
        s.out,
        "<path id=\"center-of-mass\" d=\"M{} {} L{} {} M{} {} L{} {}\" stroke=\"#000000\" \
         stroke-width=\"2\"/>",
        px(c[0] - 7.0),
        px(c[1] - 7.0),
        px(c[0] + 7.0),
        px(c[1] + 7.0),
        px(c[0] - 7.0),
        px(c[1] + 7.0),
        px(c[0] + 7.0),
        px(c[1] - 7.0)
    );
    // The fingers.
    for (k, g) in fixed.iter().enumerate() {
        finger(
            s,
            g,
            &format!("f{}", k + 1),
            &format!("finger-{}", k + 1),
            false,
        );
    }
    if let Some(g) = &optimal {
        finger(s, g, "f4", "finger-4", true);
    }
    // Legend.
    let y = 468.0;
    s.raw("<g id=\"object-legend\" font-size=\"13\">\n");
    let _ = writeln!(
        s.out,
        "<circle cx=\"30\" cy=\"{}\" r=\"{}\" fill=\"#000000\"/>",
        px(y - 4.5),
        px(DOT_R)
    );
    s.text(40.0, y, "", "fixed finger");
    let _ = writeln!(
        s.out,
        "<circle cx=\"140\" cy=\"{}\" r=\"6\" fill=\"#ffffff\" stroke=\"#000000\" \
         stroke-width=\"2\"/>",
        px(y - 4.5)
    );
    s.text(150.0, y, "", "optimal f4");
    s.line(
        [240.0, y - 4.5],
        [262.0, y - 4.5],
        "stroke=\"#111111\" stroke-width=\"7\"",
    );
    s.text(268.0, y, "", "feasible");
    s.line(
        [336.0, y - 4.5],
        [356.0, y - 4.5],
        "stroke=\"#d35400\" stroke-width=\"4\"",
    );
    s.text(362.0, y, "", "edge");
    let _ = writeln!(
        s.out,
        "<path d=\"M401 {} L411 {} M401 {} L411 {}\" stroke=\"#000000\" stroke-width=\"2\"/>",
        px(y - 9.5),
        px(y + 0.5),
        px(y + 0.5),
        px(y - 9.5)
    );
    s.text(416.0, y, "", "CoM");
    s.raw("</g>\n");
    s.raw("</g>\n");
}

fn force_panel(s: &mut Svg, input: &PlotInput) {
    let sol = input.solution;
    let problem = input.problem;
    let cx = 0.5 * (OBJ_LEFT + OBJ_RIGHT);
    let cy = 0.5 * (OBJ_TOP + OBJ_BOTTOM) + 4.0;
    let r = 140.0;
    let _ = writeln!(
        s.out,
        "<g id=\"force-panel\" data-cx=\"{}\" data-cy=\"{}\" data-r=\"{}\">",
        px(cx),
        px(cy),
        px(r)
    );
    s.text(
        cx,
        56.0,
        "id=\"force-title\" text-anchor=\"middle\" font-size=\"16\" font-weight=\"bold\"",
        "Force space: P_f and its bounds",
    );
    let mut sub = match sol.force.q_f_pair {
        Some(pq) => format!(
            "Q_f = {} (f{} f{})",
            num(sol.force.q_f, 4),
            pq[0] + 1,
            pq[1] + 1
        ),
        None => "the forces do not positively span the plane".to_string(),
    };
    if let Some(cl) = sol.class {
        let _ = write!(
            sub,
            ", C{}{} = {}",
            cl.pair[0] + 1,
            cl.pair[1] + 1,
            num(cl.c_ij, 4)
        );
    }
    s.text(
        cx,
        74.0,
        "text-anchor=\"middle\" font-size=\"13\" fill=\"#333333\"",
        &sub,
    );
    let map = |f: [f64; 2], k: f64| [cx + r * k * f[0], cy - r * k * f[1]];
    // Axes and unit circle.
    s.line(
        [cx - r - 20.0, cy],
        [cx + r + 20.0, cy],
        "stroke=\"#cccccc\" stroke-width=\"1\"",
    );
    s.line(
        [cx, cy - r - 20.0],
        [cx, cy + r + 20.0],
        "stroke=\"#cccccc\" stroke-width=\"1\"",
    );
    let _ = writeln!(
        s.out,
        "<circle id=\"unit-circle\" cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"none\" stroke=\"#888888\" \
         stroke-width=\"1\"/>",
        px(cx),
        px(cy),
        px(r)
    );
    let alphas = [
        problem.fixed[0].alpha,
        problem.fixed[1].alpha,
        problem.fixed[2].alpha,
        problem.alpha,
    ];
    let dir = |a: f64| [a.cos(), a.sin()];
    // P_f: the tips in angular order (points on a circle: the polygon is convex).
    let mut pts = String::new();
    for (k, &i) in sol.force.order.iter().enumerate() {
        let p = map(dir(alphas[i]), 1.0);
        let _ = write!(
            pts,
            "{}{},{}",
            if k == 0 { "" } else { " " },
            px(p[0]),
            px(p[1])
        );
    }
    let _ = writeln!(
        s.out,
        "<polygon id=\"force-polygon\" points=\"{pts}\" fill=\"#e2e2e2\" fill-opacity=\"0.8\" \
         stroke=\"#333333\" stroke-width=\"1.5\" stroke-linejoin=\"round\"/>"
    );
    // Q_f circle.
    if sol.force.q_f > 0.0 {
        let _ = writeln!(
            s.out,
            "<circle id=\"qf-circle\" data-q-f=\"{}\" cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"none\" \
             stroke=\"#000000\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"/>",
            num(sol.force.q_f, 6),
            px(cx),
            px(cy),
            px(r * sol.force.q_f)
        );
    }
    // The internal bound C_ij.
    if let Some(cl) = sol.class {
        let (i, j) = (cl.pair[0], cl.pair[1]);
        let (pi, pj) = (map(dir(alphas[i]), 1.0), map(dir(alphas[j]), 1.0));
        s.line(
            pi,
            pj,
            "id=\"internal-bound\" stroke=\"#c0392b\" stroke-width=\"2.5\" \
             stroke-dasharray=\"10 4 2 4\"",
        );
    }
    // Forces.
    for (k, &a) in alphas.iter().enumerate() {
        let tip = map(dir(a), 1.0);
        s.arrow(
            [cx, cy],
            tip,
            if k == 3 { "#000000" } else { "#333333" },
            if k == 3 { 2.5 } else { 1.8 },
            &format!("id=\"force-{}\"", k + 1),
        );
        let lp = map(dir(a), 1.0 + 22.0 / r);
        s.text(
            lp[0],
            lp[1] + 5.0,
            "text-anchor=\"middle\" font-size=\"15\" font-weight=\"bold\"",
            &format!("f{}", k + 1),
        );
    }
    // Legend.
    let y = 468.0;
    s.raw("<g id=\"force-legend\" font-size=\"13\">\n");
    s.line(
        [30.0, y - 4.5],
        [60.0, y - 4.5],
        "stroke=\"#000000\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"",
    );
    s.text(66.0, y, "", "radius Q_f");
    s.line(
        [160.0, y - 4.5],
        [190.0, y - 4.5],
        "stroke=\"#c0392b\" stroke-width=\"2.5\" stroke-dasharray=\"10 4 2 4\"",
    );
    s.text(196.0, y, "", "internal bound C_ij");
    let _ = writeln!(
        s.out,
        "<rect x=\"340\" y=\"{}\" width=\"24\" height=\"12\" fill=\"#e2e2e2\" stroke=\"#333333\"/>",
        px(y - 10.0)
    );
    s.text(370.0, y, "", "P_f");
    s.raw("</g>\n");
    s.raw("</g>\n");
}

/// Helper for callers: the feasible interval's image on the fourth edge, as `at` fractions
/// (`None` without a feasible interval). This is what the object panel's `feasible-segment`
/// draws.
pub fn feasible_on_edge(feasible: Option<Interval>, fourth: &EdgeTorque) -> Option<[f64; 2]> {
    feasible.map(|f| {
        let (a, b) = (fourth.at(f.min), fourth.at(f.max));
        [a.min(b), a.max(b)]
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_fixed_and_never_negative_zero() {
        assert_eq!(num(-0.0, 2), "0.00");
        assert_eq!(num(-0.001, 2), "0.00");
        assert_eq!(num(-0.006, 2), "-0.01");
        assert_eq!(num(1.0 / 3.0, 4), "0.3333");
        assert_eq!(px(f64::NAN), "0.00");
    }

    #[test]
    fn escapes_xml() {
        assert_eq!(
            esc("a<b & \"c\" 'd'>"),
            "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;"
        );
    }

    #[test]
    fn nice_ticks() {
        let (t, d) = ticks(-3.53, 0.53, 7.0);
        assert_eq!(d, 1);
        assert_eq!(t.first().copied(), Some(-3.5));
        assert!(t.iter().all(|x| (-3.53..=0.53).contains(x)));
        let (t, d) = ticks(0.0, 0.4, 6.0);
        assert_eq!(d, 2);
        assert_eq!(t.len(), 9);
    }
}
