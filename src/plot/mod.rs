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
use crate::method::solver::{Grasp, Solution, faces};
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
mod layout;
mod panels;
mod part;
mod writer;

pub use part::{PART_HEIGHT, PART_WIDTH, PartContact, PartPlot, render_part};

use layout::*;
use panels::*;
use writer::*;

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
    /// Holes of an imported outline (closed polylines inside the polygon), drawn white and not
    /// grasped; empty for a typed-in polygon.
    pub holes: &'a [Vec<[f64; 2]>],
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
    extra.extend(sol.tau());
    extra.extend([e.min, e.max]);
    for i in [sol.r_fc.map(|r| r.range), sol.feasible, sol.plateau()]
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

/// Whether the picture marks an optimum (a grasp).
fn has_optimum(sol: &Solution) -> bool {
    sol.force_closure()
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
    let summary = match sol.grasp() {
        Some(g) => format!(
            "optimum \u{3c4}4 = {}, Q = {}",
            num(g.tau, 4),
            num(g.quality, 4)
        ),
        None => "no force closure".to_string(),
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
