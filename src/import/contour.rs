//! The drawing-independent half of importing an outline: curves, flattening them to a chord
//! tolerance, joining open pieces into closed contours within a gap tolerance, and choosing the
//! outer contour and its holes.
//!
//! The readers ([`super::dxf`], [`super::svg`]) turn entities into [`Piece`]s — chains of
//! [`Curve`]s seen through an affine [`Affine`] map (a block insertion, an SVG transform, the
//! mirror of a DXF extrusion direction) — and hand them to `assemble`. Every tolerance here is
//! relative to a size of the drawing, so the same part drawn in millimetres or inches gives the
//! same polygon, scaled.

use super::{ImportError, ImportOptions, Outline, PartSummary, Units};
use std::collections::BTreeMap;

/// Default chord (sagitta) tolerance, relative to the contour's size (its bounding-box
/// diagonal): a flattened curve is nowhere farther than `1e-3 · diagonal` from the true curve.
pub const DEFAULT_CHORD_RELATIVE: f64 = 1e-3;

/// Default gap tolerance, relative to the drawing's size (the bounding-box diagonal of all the
/// geometry read): two piece ends closer than this are the same point.
pub const DEFAULT_GAP_RELATIVE: f64 = 1e-6;

/// Consecutive flattened vertices that deviate from the line through their neighbours by less
/// than this (relative to the contour's diagonal) are merged: a line drawn as two LINEs, or the
/// joint of an arc and its tangent line, does not leave a collinear vertex behind.
pub const EPS_COLLINEAR_RELATIVE: f64 = 1e-9;

/// Largest number of bisections of one initial piece of a curve while flattening (2^20 chords:
/// a tolerance far below the curve's size is capped rather than allowed to exhaust memory).
const MAX_DEPTH: u32 = 20;

/// Largest number of points the flattened contours of one drawing may hold, all contours
/// together ([`ImportError::TooManyPoints`]). A real part stays far below it (a 10,000-chord
/// fillet is 1 % of it); a tolerance far below a huge curve's size (a hostile or broken
/// drawing) is refused at this count instead of exhausting time and memory. Never truncated.
pub const MAX_POINTS: usize = 1_000_000;

/// An affine map `x' = a·x + b·y + e`, `y' = c·x + d·y + f`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Affine(pub [f64; 6]);

impl Affine {
    /// The identity.
    pub const IDENTITY: Affine = Affine([1.0, 0.0, 0.0, 1.0, 0.0, 0.0]);

    /// A translation.
    pub fn translate(x: f64, y: f64) -> Affine {
        Affine([1.0, 0.0, 0.0, 1.0, x, y])
    }

    /// A rotation by `angle` radians (counter-clockwise).
    pub fn rotate(angle: f64) -> Affine {
        let (s, c) = angle.sin_cos();
        Affine([c, -s, s, c, 0.0, 0.0])
    }

    /// A scaling about the origin.
    pub fn scale(sx: f64, sy: f64) -> Affine {
        Affine([sx, 0.0, 0.0, sy, 0.0, 0.0])
    }

    /// `self ∘ other`: apply `other` first.
    pub fn then_after(self, other: Affine) -> Affine {
        let [a, b, c, d, e, f] = self.0;
        let [a2, b2, c2, d2, e2, f2] = other.0;
        Affine([
            a * a2 + b * c2,
            a * b2 + b * d2,
            c * a2 + d * c2,
            c * b2 + d * d2,
            a * e2 + b * f2 + e,
            c * e2 + d * f2 + f,
        ])
    }

    /// The image of a point.
    pub fn apply(&self, p: [f64; 2]) -> [f64; 2] {
        let [a, b, c, d, e, f] = self.0;
        [a * p[0] + b * p[1] + e, c * p[0] + d * p[1] + f]
    }
}

/// One curve, in its own (local) coordinates, parametrised over `[0, 1]`.
#[derive(Debug, Clone, PartialEq)]
pub enum Curve {
    /// A straight segment.
    Line([f64; 2], [f64; 2]),
    /// A circular arc: centre, radius, start angle and signed sweep (radians; positive is
    /// counter-clockwise).
    Arc {
        /// Centre.
        center: [f64; 2],
        /// Radius.
        radius: f64,
        /// Start angle (radians).
        start: f64,
        /// Signed sweep (radians).
        sweep: f64,
    },
    /// An elliptical arc `c + u·cos t + v·sin t`, `t` from `start` over `sweep`.
    Ellipse {
        /// Centre.
        center: [f64; 2],
        /// The semi-major axis vector (t = 0).
        u: [f64; 2],
        /// The semi-minor axis vector (t = π/2).
        v: [f64; 2],
        /// Start parameter.
        start: f64,
        /// Signed sweep of the parameter.
        sweep: f64,
    },
    /// A Bézier curve of degree 1 to 3 (its control points).
    Bezier(Vec<[f64; 2]>),
    /// A (rational) B-spline: degree, knot vector, control points and weights (empty: all 1).
    Nurbs {
        /// Degree p.
        degree: usize,
        /// Knots (n + p + 1 of them for n control points).
        knots: Vec<f64>,
        /// Control points.
        points: Vec<[f64; 2]>,
        /// Weights (empty or one per control point).
        weights: Vec<f64>,
    },
}

impl Curve {
    /// The point at parameter `t ∈ [0, 1]`.
    pub fn eval(&self, t: f64) -> [f64; 2] {
        match self {
            Curve::Line(a, b) => [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])],
            Curve::Arc {
                center,
                radius,
                start,
                sweep,
            } => {
                let (s, c) = (start + t * sweep).sin_cos();
                [center[0] + radius * c, center[1] + radius * s]
            }
            Curve::Ellipse {
                center,
                u,
                v,
                start,
                sweep,
            } => {
                let (s, c) = (start + t * sweep).sin_cos();
                [
                    center[0] + u[0] * c + v[0] * s,
                    center[1] + u[1] * c + v[1] * s,
                ]
            }
            Curve::Bezier(p) => {
                // De Casteljau.
                let mut q = p.clone();
                for k in (1..q.len()).rev() {
                    for i in 0..k {
                        q[i] = [
                            q[i][0] + t * (q[i + 1][0] - q[i][0]),
                            q[i][1] + t * (q[i + 1][1] - q[i][1]),
                        ];
                    }
                }
                q[0]
            }
            Curve::Nurbs {
                degree,
                knots,
                points,
                weights,
            } => {
                let (lo, hi) = nurbs_domain(*degree, knots, points.len());
                de_boor(*degree, knots, points, weights, lo + t * (hi - lo))
            }
        }
    }

    /// Parameters in `[0, 1]` that cut the curve into pieces each simple enough for the
    /// midpoint test of [`flatten`] (arcs of at most 45°, one knot span of a spline in four).
    fn initial_cuts(&self) -> Vec<f64> {
        let n = match self {
            Curve::Line(..) => 1,
            Curve::Arc { sweep, .. } | Curve::Ellipse { sweep, .. } => {
                ((sweep.abs() / std::f64::consts::FRAC_PI_4).ceil() as usize).clamp(1, 64)
            }
            Curve::Bezier(p) => 2 * p.len().saturating_sub(1).max(1),
            Curve::Nurbs {
                degree,
                knots,
                points,
                ..
            } => {
                let (lo, hi) = nurbs_domain(*degree, knots, points.len());
                let mut cuts = vec![0.0];
                let mut spans: Vec<f64> = knots
                    .iter()
                    .copied()
                    .filter(|&k| k > lo && k < hi)
                    .collect();
                spans.dedup();
                let mut prev = lo;
                for k in spans.into_iter().chain(std::iter::once(hi)) {
                    for j in 1..=4 {
                        let x = prev + (k - prev) * j as f64 / 4.0;
                        cuts.push(((x - lo) / (hi - lo)).clamp(0.0, 1.0));
                    }
                    prev = k;
                }
                cuts.dedup();
                return cuts;
            }
        };
        (0..=n).map(|i| i as f64 / n as f64).collect()
    }

    /// Whether the curve's data is finite and usable (a NURBS with a consistent knot vector).
    pub fn is_valid(&self) -> bool {
        let fin = |p: &[f64; 2]| p[0].is_finite() && p[1].is_finite();
        match self {
            Curve::Line(a, b) => fin(a) && fin(b),
            Curve::Arc {
                center,
                radius,
                start,
                sweep,
            } => {
                fin(center)
                    && radius.is_finite()
                    && *radius > 0.0
                    && start.is_finite()
                    && sweep.is_finite()
            }
            Curve::Ellipse {
                center,
                u,
                v,
                start,
                sweep,
            } => fin(center) && fin(u) && fin(v) && start.is_finite() && sweep.is_finite(),
            Curve::Bezier(p) => (2..=4).contains(&p.len()) && p.iter().all(fin),
            Curve::Nurbs {
                degree,
                knots,
                points,
                weights,
            } => {
                *degree >= 1
                    && points.len() > *degree
                    && knots.len() == points.len() + degree + 1
                    && knots.iter().all(|k| k.is_finite())
                    && knots.windows(2).all(|w| w[0] <= w[1])
                    && (weights.is_empty()
                        || (weights.len() == points.len()
                            && weights.iter().all(|w| w.is_finite() && *w > 0.0)))
                    && points.iter().all(fin)
                    && {
                        let (lo, hi) = nurbs_domain(*degree, knots, points.len());
                        hi > lo
                    }
            }
        }
    }
}

fn nurbs_domain(degree: usize, knots: &[f64], n: usize) -> (f64, f64) {
    (knots[degree], knots[n])
}

/// A point of a rational B-spline by de Boor's algorithm in homogeneous coordinates.
fn de_boor(p: usize, knots: &[f64], points: &[[f64; 2]], weights: &[f64], x: f64) -> [f64; 2] {
    let n = points.len();
    // The span k with knots[k] <= x < knots[k + 1], within [p, n - 1].
    let mut k = p;
    while k + 1 < n && knots[k + 1] <= x {
        k += 1;
    }
    let w = |i: usize| if weights.is_empty() { 1.0 } else { weights[i] };
    let mut d: Vec<[f64; 3]> = (0..=p)
        .map(|j| {
            let i = j + k - p;
            let wi = w(i);
            [points[i][0] * wi, points[i][1] * wi, wi]
        })
        .collect();
    for r in 1..=p {
        for j in (r..=p).rev() {
            let i = j + k - p;
            let den = knots[i + p + 1 - r] - knots[i];
            let a = if den > 0.0 { (x - knots[i]) / den } else { 0.0 };
            let prev = d[j - 1];
            for (c, q) in d[j].iter_mut().enumerate() {
                *q = (1.0 - a) * prev[c] + a * *q;
            }
        }
    }
    [d[p][0] / d[p][2], d[p][1] / d[p][2]]
}

/// A curve seen through a map, possibly walked backwards.
#[derive(Debug, Clone, PartialEq)]
pub struct Seg {
    /// The curve in its local coordinates.
    pub curve: Curve,
    /// Local → drawing coordinates.
    pub map: Affine,
    /// Walked from t = 1 to t = 0.
    pub reversed: bool,
}

impl Seg {
    /// A segment.
    pub fn new(curve: Curve, map: Affine) -> Seg {
        Seg {
            curve,
            map,
            reversed: false,
        }
    }

    /// The point at `t` in drawing coordinates (walking direction applied).
    pub fn at(&self, t: f64) -> [f64; 2] {
        let t = if self.reversed { 1.0 - t } else { t };
        self.map.apply(self.curve.eval(t))
    }

    fn start(&self) -> [f64; 2] {
        self.at(0.0)
    }

    fn end(&self) -> [f64; 2] {
        self.at(1.0)
    }

    /// A few points on the segment (for sizes and duplicate tests).
    fn samples(&self) -> impl Iterator<Item = [f64; 2]> + '_ {
        (0..=16).map(move |i| self.at(i as f64 / 16.0))
    }
}

/// A chain of segments from one entity (a LINE, an open polyline, a closed polyline, a circle,
/// an SVG subpath), end to end.
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    /// The segments, each starting where the previous one ends.
    pub segs: Vec<Seg>,
    /// The entity kind, for messages (`LINE`, `ARC`, `path`).
    pub kind: &'static str,
}

impl Piece {
    fn start(&self) -> [f64; 2] {
        self.segs[0].start()
    }
    fn end(&self) -> [f64; 2] {
        self.segs[self.segs.len() - 1].end()
    }
    fn reverse(&mut self) {
        self.segs.reverse();
        for s in &mut self.segs {
            s.reversed = !s.reversed;
        }
    }
}

/// Points of `seg` from its start, excluding its end, each chord within `tol` of the curve,
/// appended to `out`. Stops (with `out` holding more than `cap` points) as soon as `out` holds
/// more than `cap`: the caller refuses the drawing then ([`MAX_POINTS`]).
pub fn flatten(seg: &Seg, tol: f64, out: &mut Vec<[f64; 2]>, cap: usize) {
    if let Curve::Line(..) = seg.curve {
        out.push(seg.start());
        return;
    }
    let mut cuts = seg.curve.initial_cuts();
    if seg.reversed {
        // Raw parameters walked downwards.
        cuts.reverse();
    }
    let eval = |t: f64| seg.map.apply(seg.curve.eval(t));
    for w in cuts.windows(2) {
        if out.len() > cap {
            return;
        }
        let (a, b) = (w[0], w[1]);
        subdivide(&eval, a, eval(a), b, eval(b), tol, 0, out, cap);
    }
}

#[allow(clippy::too_many_arguments)]
fn subdivide(
    f: &dyn Fn(f64) -> [f64; 2],
    t0: f64,
    p0: [f64; 2],
    t1: f64,
    p1: [f64; 2],
    tol: f64,
    depth: u32,
    out: &mut Vec<[f64; 2]>,
    cap: usize,
) {
    if out.len() > cap {
        return;
    }
    let tm = 0.5 * (t0 + t1);
    let pm = f(tm);
    if depth >= MAX_DEPTH || dist_to_segment(pm, p0, p1) <= tol {
        out.push(p0);
        return;
    }
    subdivide(f, t0, p0, tm, pm, tol, depth + 1, out, cap);
    subdivide(f, tm, pm, t1, p1, tol, depth + 1, out, cap);
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

fn dist_to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    if l2 == 0.0 {
        return dist(p, a);
    }
    let t = (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0);
    dist(p, [a[0] + t * d[0], a[1] + t * d[1]])
}

/// An axis-aligned box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bbox {
    pub min: [f64; 2],
    pub max: [f64; 2],
}

impl Bbox {
    fn empty() -> Bbox {
        Bbox {
            min: [f64::INFINITY; 2],
            max: [f64::NEG_INFINITY; 2],
        }
    }
    fn add(&mut self, p: [f64; 2]) {
        for (k, x) in p.into_iter().enumerate() {
            self.min[k] = self.min[k].min(x);
            self.max[k] = self.max[k].max(x);
        }
    }
    fn of(points: impl IntoIterator<Item = [f64; 2]>) -> Bbox {
        let mut b = Bbox::empty();
        for p in points {
            b.add(p);
        }
        b
    }
    fn diagonal(&self) -> f64 {
        (self.max[0] - self.min[0]).hypot(self.max[1] - self.min[1])
    }
    fn overlaps(&self, o: &Bbox) -> bool {
        self.min[0] <= o.max[0]
            && o.min[0] <= self.max[0]
            && self.min[1] <= o.max[1]
            && o.min[1] <= self.max[1]
    }
}

/// What a reader found, before assembly.
#[derive(Debug, Default)]
pub struct Collected {
    /// The curves, one piece per entity.
    pub pieces: Vec<Piece>,
    /// Entities not used, by kind.
    pub skipped: BTreeMap<String, usize>,
    /// Number of entities that gave geometry.
    pub entities: usize,
    /// The smallest default gap tolerance the reader's precision allows (0 for exact readers).
    pub gap_floor: f64,
}

impl Collected {
    /// Counts one skipped entity of `kind`.
    pub fn skip(&mut self, kind: impl Into<String>) {
        *self.skipped.entry(kind.into()).or_insert(0) += 1;
    }
}

/// A closed contour, flattened.
struct Contour {
    points: Vec<[f64; 2]>,
    bbox: Bbox,
    area: f64,
    tol: f64,
    kinds: Vec<&'static str>,
}

/// From pieces to the outline: join, flatten, classify, choose.
///
/// # Errors
/// Every bad drawing of [`ImportError`] that geometry can detect.
pub(crate) fn assemble(
    mut c: Collected,
    units: Units,
    opts: &ImportOptions,
) -> Result<Outline, ImportError> {
    if let Some(t) = opts.tolerance
        && !(t.is_finite() && t > 0.0)
    {
        return Err(ImportError::InvalidTolerance(t));
    }
    if let Some(g) = opts.gap
        && !(g.is_finite() && g >= 0.0)
    {
        return Err(ImportError::InvalidGap(g));
    }
    // Drop curves with unusable data (counted), then size the drawing.
    let mut pieces = Vec::new();
    for p in std::mem::take(&mut c.pieces) {
        if p.segs.is_empty() || p.segs.iter().any(|s| !s.curve.is_valid()) {
            c.skip(format!("{} with invalid geometry", p.kind));
        } else {
            pieces.push(p);
        }
    }
    let all = Bbox::of(
        pieces
            .iter()
            .flat_map(|p| p.segs.iter().flat_map(Seg::samples)),
    );
    let size = all.diagonal();
    if pieces.is_empty() || !(size.is_finite() && size > 0.0) {
        return Err(ImportError::NoGeometry {
            skipped: c.skipped.clone(),
        });
    }
    let gap = opts
        .gap
        .unwrap_or((DEFAULT_GAP_RELATIVE * size).max(c.gap_floor));

    // Zero-length and duplicate pieces. A duplicate of a piece has its ends within `gap` of
    // the piece's, so the smaller x of its two ends is within `gap` of the piece's too: only
    // the pieces in that window of the x-sorted list are compared (not every earlier one).
    let mut kept: Vec<Piece> = Vec::new();
    let mut zero = vec![false; pieces.len()];
    for (i, p) in pieces.iter().enumerate() {
        zero[i] = dist(p.start(), p.end()) <= gap
            && p.segs
                .iter()
                .flat_map(Seg::samples)
                .all(|q| dist(q, p.start()) <= gap);
    }
    let key: Vec<f64> = pieces
        .iter()
        .map(|p| p.start()[0].min(p.end()[0]))
        .collect();
    let mut by_key: Vec<usize> = (0..pieces.len()).collect();
    by_key.sort_by(|&i, &j| key[i].total_cmp(&key[j]).then(i.cmp(&j)));
    let mut rank = vec![0; pieces.len()];
    for (r, &i) in by_key.iter().enumerate() {
        rank[i] = r;
    }
    let mut is_kept = vec![false; pieces.len()];
    for (i, p) in pieces.iter().enumerate() {
        if zero[i] {
            c.skip(format!("zero-length {}", p.kind));
            continue;
        }
        // The earlier kept pieces within `gap` in key, either side in the sorted order.
        let r = rank[i];
        let window = by_key[..r]
            .iter()
            .rev()
            .take_while(|&&j| key[i] - key[j] <= gap)
            .chain(
                by_key[r + 1..]
                    .iter()
                    .take_while(|&&j| key[j] - key[i] <= gap),
            );
        let dup = window
            .copied()
            .any(|j| j < i && is_kept[j] && same_piece(&pieces[j], p, gap));
        if dup {
            c.skip(format!("duplicate {}", p.kind));
        } else {
            is_kept[i] = true;
        }
    }
    for (i, p) in pieces.into_iter().enumerate() {
        if is_kept[i] {
            kept.push(p);
        }
    }

    // Closed pieces stand alone; open ones are joined end to end.
    let (mut closed, open): (Vec<Piece>, Vec<Piece>) = kept
        .into_iter()
        .partition(|p| dist(p.start(), p.end()) <= gap);
    closed.extend(join(open, gap)?);

    // Flatten each contour with its own chord tolerance.
    let mut contours = Vec::with_capacity(closed.len());
    let mut total = 0usize;
    for p in &closed {
        let b = Bbox::of(p.segs.iter().flat_map(Seg::samples));
        let tol = opts
            .tolerance
            .unwrap_or(DEFAULT_CHORD_RELATIVE * b.diagonal());
        let mut pts = Vec::new();
        let cap = MAX_POINTS - total;
        for s in &p.segs {
            flatten(s, tol, &mut pts, cap);
            if pts.len() > cap {
                return Err(ImportError::TooManyPoints {
                    limit: MAX_POINTS,
                    tolerance: Some(tol),
                    size: b.diagonal(),
                });
            }
        }
        total += pts.len();
        let pts = clean(pts, gap, EPS_COLLINEAR_RELATIVE * b.diagonal());
        let mut kinds: Vec<&'static str> = p.segs.iter().map(|_| p.kind).collect();
        kinds.dedup();
        if pts.len() < 3 {
            // A closed piece smaller than the tolerances: nothing to grasp.
            c.skip(format!("degenerate closed {}", p.kind));
            continue;
        }
        let bbox = Bbox::of(pts.iter().copied());
        contours.push(Contour {
            area: signed_area(&pts).abs(),
            points: pts,
            bbox,
            tol,
            kinds,
        });
    }
    if contours.is_empty() {
        return Err(ImportError::NoGeometry {
            skipped: c.skipped.clone(),
        });
    }
    // Duplicated closed contours (a circle drawn twice): same box and area.
    let mut uniq: Vec<Contour> = Vec::new();
    for k in contours {
        let dup = uniq.iter().any(|u| {
            (0..2).all(|i| {
                (u.bbox.min[i] - k.bbox.min[i]).abs() <= gap.max(u.tol)
                    && (u.bbox.max[i] - k.bbox.max[i]).abs() <= gap.max(u.tol)
            }) && (u.area - k.area).abs() <= 1e-6 * u.area.max(k.area)
                && crossing(&u.points, &k.points).is_some()
        });
        if dup {
            c.skip(format!("duplicate closed {}", k.kinds[0]));
        } else {
            uniq.push(k);
        }
    }
    let contours = uniq;

    // Each contour must be simple, and no two may cross or touch.
    for k in &contours {
        if let Err(e) = crate::Polygon::new(k.points.iter().copied()) {
            return Err(ImportError::BadContour {
                bbox: summary_box(&k.bbox),
                reason: e.to_string(),
            });
        }
    }
    for i in 0..contours.len() {
        for j in i + 1..contours.len() {
            let (a, b) = (&contours[i], &contours[j]);
            if a.bbox.overlaps(&b.bbox)
                && let Some(at) = crossing(&a.points, &b.points)
            {
                return Err(ImportError::Crossing {
                    at,
                    a: summary_box(&a.bbox),
                    b: summary_box(&b.bbox),
                });
            }
        }
    }

    // Nesting depth: the number of contours containing a contour.
    let inside = |a: &Contour, b: &Contour| -> bool {
        // Is a inside b? (No crossings, so one vertex decides.)
        b.bbox.overlaps(&a.bbox) && b.area > a.area && point_in(a.points[0], &b.points)
    };
    let depth: Vec<usize> = (0..contours.len())
        .map(|i| {
            (0..contours.len())
                .filter(|&j| j != i && inside(&contours[i], &contours[j]))
                .count()
        })
        .collect();
    let mut parts: Vec<usize> = (0..contours.len()).filter(|&i| depth[i] == 0).collect();
    // Largest first; ties by position.
    parts.sort_by(|&i, &j| {
        let (a, b) = (&contours[i], &contours[j]);
        b.area
            .total_cmp(&a.area)
            .then(a.bbox.min[0].total_cmp(&b.bbox.min[0]))
            .then(a.bbox.min[1].total_cmp(&b.bbox.min[1]))
    });
    let holes_of = |p: usize| -> Vec<usize> {
        (0..contours.len())
            .filter(|&i| depth[i] == 1 && inside(&contours[i], &contours[p]))
            .collect()
    };
    let summaries: Vec<PartSummary> = parts
        .iter()
        .map(|&p| {
            let k = &contours[p];
            PartSummary {
                min: k.bbox.min,
                max: k.bbox.max,
                area: k.area,
                holes: holes_of(p).len(),
                vertices: k.points.len(),
            }
        })
        .collect();
    let chosen = match opts.part {
        Some(n) if n < parts.len() => n,
        Some(n) => {
            return Err(ImportError::PartOutOfRange {
                part: n,
                parts: summaries,
            });
        }
        None if parts.len() == 1 => 0,
        None => return Err(ImportError::SeveralParts { parts: summaries }),
    };
    let outer = &contours[parts[chosen]];
    let holes: Vec<Vec<[f64; 2]>> = holes_of(parts[chosen])
        .into_iter()
        .map(|h| contours[h].points.clone())
        .collect();
    let nested = (0..contours.len())
        .filter(|&i| depth[i] >= 2 && inside(&contours[i], &contours[parts[chosen]]))
        .count();
    if nested > 0 {
        *c.skipped
            .entry("contour inside a hole".to_string())
            .or_insert(0) += nested;
    }
    Ok(Outline {
        vertices: outer.points.clone(),
        holes,
        units,
        part: chosen,
        parts: summaries,
        skipped: c.skipped,
        entities: c.entities,
        tolerance: outer.tol,
        tolerance_relative: opts.tolerance.is_none(),
        gap_tolerance: gap,
        layer: opts.layer.clone(),
    })
}

fn summary_box(b: &Bbox) -> [[f64; 2]; 2] {
    [b.min, b.max]
}

/// Two pieces trace the same curve (either direction), within `gap`.
fn same_piece(a: &Piece, b: &Piece, gap: f64) -> bool {
    // Cheap first: the ends must match, one way or the other.
    let (a0, a1, b0, b1) = (a.start(), a.end(), b.start(), b.end());
    if !((dist(a0, b0) <= gap && dist(a1, b1) <= gap)
        || (dist(a0, b1) <= gap && dist(a1, b0) <= gap))
    {
        return false;
    }
    let pa: Vec<[f64; 2]> = a.segs.iter().flat_map(Seg::samples).collect();
    let mut b = b.clone();
    for _ in 0..2 {
        let pb: Vec<[f64; 2]> = b.segs.iter().flat_map(Seg::samples).collect();
        if pa.len() == pb.len() && pa.iter().zip(&pb).all(|(p, q)| dist(*p, *q) <= gap) {
            return true;
        }
        b.reverse();
    }
    false
}

/// Joins open pieces whose ends meet (within `gap`) into closed ones.
fn join(open: Vec<Piece>, gap: f64) -> Result<Vec<Piece>, ImportError> {
    // Ends: (piece, is_end). Cluster ends within `gap` by a sweep in x.
    let n = open.len();
    let ends: Vec<[f64; 2]> = open.iter().flat_map(|p| [p.start(), p.end()]).collect();
    let mut order: Vec<usize> = (0..ends.len()).collect();
    order.sort_by(|&i, &j| ends[i][0].total_cmp(&ends[j][0]));
    // Union-find over end indices.
    let mut parent: Vec<usize> = (0..ends.len()).collect();
    fn find(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for a in 0..order.len() {
        let i = order[a];
        for &j in &order[a + 1..] {
            if ends[j][0] - ends[i][0] > gap {
                break;
            }
            if dist(ends[i], ends[j]) <= gap {
                let (ri, rj) = (find(&mut parent, i), find(&mut parent, j));
                parent[ri] = rj;
            }
        }
    }
    let node: Vec<usize> = (0..ends.len()).map(|i| find(&mut parent, i)).collect();
    let mut incident: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for (e, &v) in node.iter().enumerate() {
        incident.entry(v).or_default().push(e);
    }
    for list in incident.values() {
        match list.len() {
            2 => {}
            1 => {
                let e = list[0];
                let at = ends[e];
                // The nearest end that is not this one's own node.
                let (nearest, gap_size) = ends
                    .iter()
                    .enumerate()
                    .filter(|&(f, _)| node[f] != node[e] && f != (e ^ 1))
                    .map(|(_, &q)| (q, dist(q, at)))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .map(|(q, d)| (Some(q), Some(d)))
                    .unwrap_or((None, None));
                return Err(ImportError::OpenContour {
                    at,
                    nearest,
                    gap: gap_size,
                    gap_tolerance: gap,
                    kind: open[e / 2].kind,
                });
            }
            k => {
                return Err(ImportError::Branch {
                    at: ends[list[0]],
                    count: k,
                });
            }
        }
    }
    // Walk the cycles.
    let mut used = vec![false; n];
    let mut out = Vec::new();
    for s in 0..n {
        if used[s] {
            continue;
        }
        used[s] = true;
        let mut chain = open[s].clone();
        let first = node[2 * s];
        let mut at = node[2 * s + 1];
        while at != first {
            let next = incident[&at]
                .iter()
                .copied()
                .find(|&e| !used[e / 2])
                .expect("every node of a chain has two ends, one of them unused");
            used[next / 2] = true;
            let mut p = open[next / 2].clone();
            if next % 2 == 1 {
                p.reverse();
            }
            at = node[(next / 2) * 2 + (1 - next % 2)];
            chain.segs.extend(p.segs);
        }
        out.push(chain);
    }
    Ok(out)
}

/// Removes vertices closer than `gap` to the previous one, and vertices within `flat` of the
/// line through their neighbours (collinear joints, spikes).
fn clean(pts: Vec<[f64; 2]>, gap: f64, flat: f64) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::with_capacity(pts.len());
    for p in pts {
        if out.last().is_some_and(|&q| dist(p, q) <= gap) {
            continue;
        }
        out.push(p);
    }
    while out.len() > 1 && dist(out[0], out[out.len() - 1]) <= gap {
        out.pop();
    }
    // Collinear vertices, repeated until none is left (removing one may expose another).
    loop {
        let n = out.len();
        if n < 4 {
            return out;
        }
        let keep: Vec<bool> = (0..n)
            .map(|i| {
                let (a, p, b) = (out[(i + n - 1) % n], out[i], out[(i + 1) % n]);
                line_distance(p, a, b) > flat
            })
            .collect();
        if keep.iter().all(|&k| k) {
            return out;
        }
        // Never drop two neighbours at once (their decision used each other).
        let mut drop = vec![false; n];
        for i in 0..n {
            if !keep[i] && !drop[(i + n - 1) % n] {
                drop[i] = true;
            }
        }
        if drop[n - 1] && drop[0] {
            drop[n - 1] = false;
        }
        out = out
            .into_iter()
            .zip(drop)
            .filter(|(_, d)| !d)
            .map(|(p, _)| p)
            .collect();
    }
}

/// Distance from `p` to the infinite line through `a` and `b` (to `a` if they coincide).
fn line_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l = d[0].hypot(d[1]);
    if l == 0.0 {
        return dist(p, a);
    }
    ((p[0] - a[0]) * d[1] - (p[1] - a[1]) * d[0]).abs() / l
}

fn signed_area(p: &[[f64; 2]]) -> f64 {
    let o = p[0];
    let mut s = 0.0;
    for i in 1..p.len().saturating_sub(1) {
        let (a, b) = (p[i], p[i + 1]);
        s += (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    }
    0.5 * s
}

/// Even-odd test of a point against a closed polygon.
fn point_in(p: [f64; 2], poly: &[[f64; 2]]) -> bool {
    let n = poly.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// A point where two closed polylines cross or touch, if any (exact orientation predicates).
fn crossing(a: &[[f64; 2]], b: &[[f64; 2]]) -> Option<[f64; 2]> {
    let seg_box = |p: [f64; 2], q: [f64; 2]| Bbox::of([p, q]);
    let bb = Bbox::of(b.iter().copied());
    for i in 0..a.len() {
        let (p, q) = (a[i], a[(i + 1) % a.len()]);
        let sa = seg_box(p, q);
        if !sa.overlaps(&bb) {
            continue;
        }
        for j in 0..b.len() {
            let (r, s) = (b[j], b[(j + 1) % b.len()]);
            if !sa.overlaps(&seg_box(r, s)) {
                continue;
            }
            let o = |u: [f64; 2], v: [f64; 2], w: [f64; 2]| {
                robust::orient2d(
                    robust::Coord { x: u[0], y: u[1] },
                    robust::Coord { x: v[0], y: v[1] },
                    robust::Coord { x: w[0], y: w[1] },
                )
            };
            let (d1, d2, d3, d4) = (o(p, q, r), o(p, q, s), o(r, s, p), o(r, s, q));
            // Crossing or touching; collinear pieces reach here only when their boxes overlap,
            // that is when they overlap.
            if d1 * d2 <= 0.0 && d3 * d4 <= 0.0 {
                return Some(if d1 == 0.0 {
                    r
                } else if d2 == 0.0 {
                    s
                } else {
                    p
                });
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arc_flattening_stays_within_the_chord_tolerance() {
        let seg = Seg::new(
            Curve::Arc {
                center: [1.0, 2.0],
                radius: 3.0,
                start: 0.3,
                sweep: 4.0,
            },
            Affine::IDENTITY,
        );
        for tol in [1e-1, 1e-3, 1e-6] {
            let mut pts = Vec::new();
            flatten(&seg, tol, &mut pts, MAX_POINTS);
            pts.push(seg.at(1.0));
            for w in pts.windows(2) {
                // The sagitta of the chord: r − distance from the centre to its midpoint.
                let m = [0.5 * (w[0][0] + w[1][0]), 0.5 * (w[0][1] + w[1][1])];
                let s = 3.0 - dist(m, [1.0, 2.0]);
                assert!(s <= tol * (1.0 + 1e-9), "sagitta {s} > {tol}");
                assert!((dist(w[0], [1.0, 2.0]) - 3.0).abs() < 1e-12);
            }
            // Not absurdly many: within 2× the optimal count for the sweep.
            let optimal = (4.0 / (2.0 * (1.0 - tol / 3.0f64).acos())).ceil();
            assert!(
                (pts.len() - 1) as f64 <= 2.0 * optimal + 8.0,
                "{} chords",
                pts.len()
            );
        }
    }

    #[test]
    fn a_nurbs_circle_quarter_is_a_circle() {
        // The rational quadratic quarter circle: weights 1, √2/2, 1.
        let w = std::f64::consts::FRAC_1_SQRT_2;
        let c = Curve::Nurbs {
            degree: 2,
            knots: vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
            points: vec![[1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
            weights: vec![1.0, w, 1.0],
        };
        assert!(c.is_valid());
        for i in 0..=10 {
            let p = c.eval(i as f64 / 10.0);
            assert!((p[0].hypot(p[1]) - 1.0).abs() < 1e-12);
        }
        assert_eq!(c.eval(0.0), [1.0, 0.0]);
        let e = c.eval(1.0);
        assert!(dist(e, [0.0, 1.0]) < 1e-15);
    }

    #[test]
    fn clean_removes_collinear_joints_and_repeats() {
        let pts = vec![
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0 + 1e-14],
            [0.0, 1.0],
        ];
        let c = clean(pts, 1e-9, 1e-9);
        assert_eq!(c, vec![[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]);
    }

    #[test]
    fn affine_composition_applies_the_right_map_first() {
        let m = Affine::translate(1.0, 0.0).then_after(Affine::rotate(std::f64::consts::FRAC_PI_2));
        let p = m.apply([1.0, 0.0]);
        assert!(dist(p, [1.0, 1.0]) < 1e-15);
    }
}
