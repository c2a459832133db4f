//! Fingers of a real size: corners, the margin kept from them and the separation between
//! contacts.
//!
//! The paper's contacts are points and its optimum may sit on a vertex, or put two fingers at
//! one point (a vertex shared by two edges). A real fingertip needs room. Three numbers say how
//! much ([`FingerSize`]):
//!
//! * a **corner** is a vertex where the boundary turns by more than `corner_angle` (the angle
//!   between the directions of its two edges, either way). The joints of a flattened arc turn by
//!   a little each and are not corners, so a finger may sit anywhere on a fillet, however much
//!   the whole fillet turns;
//! * the **margin** is the free distance kept from every corner, measured along the boundary
//!   (so on a run of short edges it may reach over several of them);
//! * the **separation** is the smallest distance allowed between two contacts, in the plane.
//!   The distance along the boundary between two points is never shorter than the straight one,
//!   so this also keeps them `separation` apart along the boundary.
//!
//! The defaults ([`FingerSize::relative`]) are fractions of the part's diameter (the largest
//! distance between two of its points, [`part_diameter`]), so that a part's answer does not
//! depend on the unit it was drawn in, nor on how it lies in the plane. `margin = 0,
//! separation = 0` is the paper's problem (the mathematical supremum).
//!
//! Everything here is O(n) in the number of edges, except [`part_diameter`] (O(n log n)).

use crate::geometry::polygon::Polygon;

/// The default margin, as a fraction of the part's diameter.
pub const DEFAULT_MARGIN_FRACTION: f64 = 0.02;
/// The default separation, as a fraction of the part's diameter.
pub const DEFAULT_SEPARATION_FRACTION: f64 = 0.05;
/// The default corner angle, in degrees: a vertex turning by more is a corner.
pub const DEFAULT_CORNER_ANGLE_DEG: f64 = 20.0;

/// How big the fingers are, in object units (angles in radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingerSize {
    /// The free distance kept from every corner, along the boundary (≥ 0).
    pub margin: f64,
    /// The smallest distance between two contacts, in the plane (≥ 0).
    pub separation: f64,
    /// A vertex is a corner when the boundary turns there by more than this (radians, in
    /// [0, π]).
    pub corner_angle: f64,
}

impl FingerSize {
    /// Point fingers: no margin, no separation (the paper's problem). Every vertex that turns
    /// by more than the default corner angle still counts as a corner for the reports.
    pub fn points() -> Self {
        FingerSize {
            margin: 0.0,
            separation: 0.0,
            corner_angle: DEFAULT_CORNER_ANGLE_DEG.to_radians(),
        }
    }

    /// The defaults for a polygon: margin [`DEFAULT_MARGIN_FRACTION`] and separation
    /// [`DEFAULT_SEPARATION_FRACTION`] of its diameter, corner angle
    /// [`DEFAULT_CORNER_ANGLE_DEG`].
    pub fn relative(polygon: &Polygon) -> Self {
        let d = part_diameter(polygon);
        FingerSize {
            margin: DEFAULT_MARGIN_FRACTION * d,
            separation: DEFAULT_SEPARATION_FRACTION * d,
            corner_angle: DEFAULT_CORNER_ANGLE_DEG.to_radians(),
        }
    }

    /// Checks the three numbers.
    ///
    /// # Errors
    /// The field (`margin`, `separation`, `corner_angle`) that is not finite, negative, or (the
    /// angle) above π.
    pub fn validate(&self) -> Result<(), crate::Error> {
        use crate::{Error, ErrorKind};
        for (field, v) in [("margin", self.margin), ("separation", self.separation)] {
            Error::finite(field, v)?;
            if v < 0.0 {
                return Err(Error::new(field, ErrorKind::Negative(v)));
            }
        }
        let a = Error::finite("corner_angle", self.corner_angle)?;
        if !(0.0..=std::f64::consts::PI).contains(&a) {
            return Err(Error::new(
                "corner_angle",
                ErrorKind::Invalid(format!(
                    "expected an angle in [0, 180] degrees, got {}",
                    a.to_degrees()
                )),
            ));
        }
        Ok(())
    }
}

/// The diameter of a polygon: the largest distance between two of its points (two vertices of
/// its convex hull; monotone chain and rotating calipers). Invariant under rigid motions and
/// proportional to a uniform scaling, unlike a bounding box's diagonal.
pub fn part_diameter(polygon: &Polygon) -> f64 {
    let mut p: Vec<[f64; 2]> = polygon.local_vertices().to_vec();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(p.len() + 1);
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    let dist = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    let h = hull.len();
    if h < 3 {
        return p
            .iter()
            .flat_map(|a| p.iter().map(move |b| dist(*a, *b)))
            .fold(0.0, f64::max);
    }
    let mut best = 0.0f64;
    let mut j = 1;
    for i in 0..h {
        let ni = (i + 1) % h;
        let e = [hull[ni][0] - hull[i][0], hull[ni][1] - hull[i][1]];
        let area = |k: usize| {
            let q = hull[k];
            e[0] * (q[1] - hull[i][1]) - e[1] * (q[0] - hull[i][0])
        };
        // Advance the antipodal vertex while it gets farther from the line of edge i.
        let mut steps = 0;
        while steps < h && area((j + 1) % h) > area(j) {
            j = (j + 1) % h;
            steps += 1;
        }
        best = best
            .max(dist(hull[i], hull[j]))
            .max(dist(hull[ni], hull[j]));
    }
    best
}

/// The corners of a polygon and, for every edge, how far its ends are from the nearest corner
/// along the boundary.
#[derive(Debug, Clone, PartialEq)]
pub struct Corners {
    /// `corner[v]`: whether vertex v is a corner.
    corner: Vec<bool>,
    /// Edge lengths.
    len: Vec<f64>,
    /// `before[e]`: boundary distance from vertex e backwards to the nearest corner (0 when
    /// vertex e is one; infinite without corners).
    before: Vec<f64>,
    /// `after[e]`: boundary distance from vertex e + 1 forwards to the nearest corner.
    after: Vec<f64>,
}

impl Corners {
    /// Finds the corners: vertex v (between edges v − 1 and v) is one when the directions of
    /// its two edges differ by more than `corner_angle` (radians).
    pub fn new(polygon: &Polygon, corner_angle: f64) -> Self {
        let n = polygon.len();
        let dir = |e: usize| {
            let (a, b) = polygon.edge(e);
            [b[0] - a[0], b[1] - a[1]]
        };
        let corner: Vec<bool> = (0..n)
            .map(|v| {
                let (p, q) = (dir((v + n - 1) % n), dir(v));
                let turn = (p[0] * q[1] - p[1] * q[0])
                    .atan2(p[0] * q[0] + p[1] * q[1])
                    .abs();
                turn > corner_angle
            })
            .collect();
        let len: Vec<f64> = (0..n).map(|e| polygon.edge_length(e)).collect();
        // Two passes around the cycle settle every distance (the second starts from a corner's
        // value when there is one).
        let mut before = vec![f64::INFINITY; n];
        let mut d = f64::INFINITY;
        for k in 0..2 * n {
            let v = k % n;
            if corner[v] {
                d = 0.0;
            }
            before[v] = before[v].min(d);
            d += len[v];
        }
        let mut after = vec![f64::INFINITY; n];
        let mut d = f64::INFINITY;
        for k in (0..2 * n).rev() {
            let e = k % n;
            let v = (e + 1) % n;
            if corner[v] {
                d = 0.0;
            }
            after[e] = after[e].min(d);
            d += len[e];
        }
        Corners {
            corner,
            len,
            before,
            after,
        }
    }

    /// Whether vertex v is a corner.
    pub fn is_corner(&self, v: usize) -> bool {
        self.corner[v]
    }

    /// The number of corners.
    pub fn count(&self) -> usize {
        self.corner.iter().filter(|c| **c).count()
    }

    /// The distance along the boundary from the point at fraction `at` of edge `e` to the
    /// nearest corner (`None` when the polygon has no corner).
    pub fn distance(&self, e: usize, at: f64) -> Option<f64> {
        let s = at * self.len[e];
        let d = (s + self.before[e]).min(self.len[e] - s + self.after[e]);
        d.is_finite().then_some(d.max(0.0))
    }

    /// The fractions `[at_min, at_max]` of edge `e` at least `margin` from every corner along
    /// the boundary (`None`: none of the edge is).
    pub fn margin_interval(&self, e: usize, margin: f64) -> Option<(f64, f64)> {
        let l = self.len[e];
        let lo = (margin - self.before[e]).max(0.0);
        let hi = l - (margin - self.after[e]).max(0.0);
        (lo <= hi).then(|| ((lo / l).clamp(0.0, 1.0), (hi / l).clamp(0.0, 1.0)))
    }
}

/// The parts of `[lo, hi]` (fractions of edge `e`) whose points are at least `separation` from
/// each of `others` in the plane, in increasing order (closed intervals; empty when nothing is
/// left). `others` are in the polygon's local frame ([`Polygon::local_point_at`]), where
/// distances carry no rounding of far-away absolute coordinates.
pub fn separated_intervals(
    polygon: &Polygon,
    e: usize,
    (lo, hi): (f64, f64),
    separation: f64,
    others: &[[f64; 2]],
) -> Vec<(f64, f64)> {
    let (a, b) = polygon.local_edge(e);
    let l = polygon.edge_length(e);
    let u = [(b[0] - a[0]) / l, (b[1] - a[1]) / l];
    // Each other contact forbids the open interval of fractions within `separation` of it.
    let mut holes: Vec<(f64, f64)> = Vec::new();
    if separation > 0.0 {
        for p in others {
            let d = [p[0] - a[0], p[1] - a[1]];
            let along = d[0] * u[0] + d[1] * u[1];
            let across = d[0] * u[1] - d[1] * u[0];
            if across.abs() < separation {
                let h = (separation * separation - across * across).sqrt();
                holes.push(((along - h) / l, (along + h) / l));
            }
        }
    }
    holes.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut out = Vec::new();
    let mut start = lo;
    for (h0, h1) in holes {
        if h1 <= start {
            continue;
        }
        if h0 > start {
            out.push((start, h0.min(hi)));
        }
        start = start.max(h1);
        if start > hi {
            break;
        }
    }
    if start <= hi {
        out.push((start, hi));
    }
    out.retain(|(x, y)| x <= y);
    out
}

/// A contact's absolute point is said to be rounded (in a record's `warnings`,
/// [`point_rounding`]) when it is further than this fraction of the part's size
/// ([`Polygon::diameter_scale`]) from the point it stands for.
pub const POINT_ROUNDING_WARN: f64 = 1e-9;

/// A sentence for a record's `warnings` when absolute coordinates cannot hold the contacts
/// `(edge, at)` (named `{noun} 1`, …): far from the origin doubles are coarse (0.125 apart at
/// 10¹⁵), so a reported point may be further than [`POINT_ROUNDING_WARN`] × the part's size
/// from the contact it stands for. The contacts themselves are exact (`edge`, `at`), and the
/// torques, Q and distances were computed in the polygon's local frame; `None` when every point
/// holds its contact.
pub fn point_rounding(polygon: &Polygon, contacts: &[(usize, f64)], noun: &str) -> Option<String> {
    let o = polygon.origin();
    let size = polygon.diameter_scale();
    let mut worst = 0.0f64;
    let mut which = Vec::new();
    for (k, &(e, at)) in contacts.iter().enumerate() {
        let l = polygon.local_point_at(e, at);
        let abs = [o[0] + l[0], o[1] + l[1]];
        // Back in the local frame (exact: the two are close, Sterbenz's lemma).
        let back = polygon.to_local(abs);
        let err = (back[0] - l[0]).hypot(back[1] - l[1]);
        if err > POINT_ROUNDING_WARN * size {
            worst = worst.max(err);
            which.push((k + 1).to_string());
        }
    }
    if which.is_empty() {
        return None;
    }
    let spacing = 2.0 * polygon.absolute_rounding();
    let names = match which.as_slice() {
        [one] => format!("the point of {noun} {one} is"),
        [init @ .., last] => format!("the points of {noun}s {} and {last} are", init.join(", ")),
        [] => unreachable!("checked above"),
    };
    Some(format!(
        "{names} rounded by up to {worst:.3e} ({:.1e} of the part's size): at these \
         coordinates doubles are {spacing:e} apart; `edge` and `at` are exact, and torques, Q \
         and distances were computed in the part's own frame",
        worst / size
    ))
}

/// How far a contact is from what a finger must keep away from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance {
    /// Along the boundary, to the nearest corner (`None`: the polygon has no corner).
    pub corner: Option<f64>,
    /// In the plane, to the nearest other contact (`None`: there is no other).
    pub contact: Option<f64>,
}

/// The [`Clearance`] of each contact `(edge, at, point)`; the points in the polygon's local
/// frame ([`Polygon::local_point_at`]), so that far from the origin the distances between them
/// are not those of rounded absolute coordinates.
pub fn clearances(corners: &Corners, contacts: &[(usize, f64, [f64; 2])]) -> Vec<Clearance> {
    contacts
        .iter()
        .enumerate()
        .map(|(i, &(e, at, p))| Clearance {
            corner: corners.distance(e, at),
            contact: contacts
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != i)
                .map(|(_, q)| (p[0] - q.2[0]).hypot(p[1] - q.2[1]))
                .reduce(f64::min),
        })
        .collect()
}

/// What a given contact violates, as sentences for a record's `warnings` (the contacts are
/// named `finger 1`…, their clearances as from [`clearances`]). A relative slack of 1e-9 of the
/// limit absorbs rounding.
pub fn violations(size: &FingerSize, clear: &[Clearance]) -> Vec<String> {
    let mut out = Vec::new();
    for (i, c) in clear.iter().enumerate() {
        if let Some(d) = c.corner
            && d < size.margin * (1.0 - 1e-9)
        {
            out.push(format!(
                "finger {} is {d:.6} from a corner along the boundary, less than the margin {:.6}",
                i + 1,
                size.margin
            ));
        }
        if let Some(d) = c.contact
            && d < size.separation * (1.0 - 1e-9)
        {
            out.push(format!(
                "finger {} is {d:.6} from another contact, less than the separation {:.6}",
                i + 1,
                size.separation
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::Rng;

    fn poly(v: Vec<[f64; 2]>) -> Polygon {
        Polygon::new(v).unwrap()
    }

    #[test]
    fn diameter_equals_the_largest_vertex_distance() {
        let mut s = Rng::new(3);
        for _ in 0..300 {
            let n = 3 + (s.unit() * 30.0) as usize;
            // A star-shaped polygon (simple by construction).
            let v: Vec<[f64; 2]> = (0..n)
                .map(|k| {
                    let t = std::f64::consts::TAU * (k as f64 + 0.3 * s.unit()) / n as f64;
                    let r = 0.2 + s.unit();
                    [r * t.cos() + 5.0, r * t.sin() - 2.0]
                })
                .collect();
            let Ok(p) = Polygon::new(v.clone()) else {
                continue;
            };
            let brute = v
                .iter()
                .flat_map(|a| v.iter().map(move |b| (a[0] - b[0]).hypot(a[1] - b[1])))
                .fold(0.0, f64::max);
            assert!((part_diameter(&p) - brute).abs() <= 1e-12 * brute, "{n}");
        }
    }

    #[test]
    fn square_corners_and_margin() {
        let p = poly(vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]);
        let c = Corners::new(&p, 20f64.to_radians());
        assert_eq!(c.count(), 4);
        assert_eq!(c.margin_interval(0, 0.5), Some((0.25, 0.75)));
        assert_eq!(c.margin_interval(0, 1.5), None);
        assert_eq!(c.distance(1, 0.25), Some(0.5));
        assert_eq!(c.margin_interval(2, 0.0), Some((0.0, 1.0)));
    }

    /// A quarter fillet flattened into 30 joints of 3° each: no corner on it, the margin is
    /// measured along the boundary from the square corners at its far ends.
    #[test]
    fn a_flattened_fillet_is_not_a_corner() {
        // (0,0) (10,0) (10,8), the arc (8 + 2 cos t, 8 + 2 sin t) for t = 0°, 3°, … 90°,
        // ending at (8,10), then (0,10).
        let r = 2.0;
        let mut q = vec![[0.0, 0.0], [10.0, 0.0]];
        for k in 0..=30 {
            let t = std::f64::consts::FRAC_PI_2 * k as f64 / 30.0;
            q.push([8.0 + r * t.cos(), 8.0 + r * t.sin()]);
        }
        q.push([0.0, 10.0]);
        let p = poly(q);
        let c = Corners::new(&p, 20f64.to_radians());
        // Corners: (0,0), (10,0), (0,10); the arc's joints turn by 3° and its ends (10, 8) and
        // (8, 10) by 1.5°, although the whole fillet turns by 90°.
        assert_eq!(c.count(), 3);
        for v in 2..=32 {
            assert!(!c.is_corner(v), "joint {v}");
        }
        // Every edge of the arc is usable with a margin of 1 (its ends are ≥ 8 along the
        // boundary from a corner), and the middle of the arc is 8 + (half the arc, ≈ π/2) away.
        for e in 2..=31 {
            assert_eq!(c.margin_interval(e, 1.0), Some((0.0, 1.0)));
        }
        let mid = c.distance(16, 1.0).unwrap();
        assert!(
            (mid - (8.0 + std::f64::consts::FRAC_PI_2)).abs() < 1e-3,
            "{mid}"
        );
        // The edge (10,0)–(10,8) loses only its first unit to the corner (10, 0).
        let (lo, hi) = c.margin_interval(1, 1.0).unwrap();
        assert!((lo - 1.0 / 8.0).abs() < 1e-15 && hi == 1.0);
    }

    #[test]
    fn separation_cuts_holes() {
        let p = poly(vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]]);
        let local = [p.to_local([5.0, 0.0]), p.to_local([9.0, 1.0])];
        let iv = separated_intervals(&p, 0, (0.1, 0.9), 2.0, &local);
        // Around x = 5: (3, 7); around (9, 1): half-width sqrt(3) → (9 − 1.732, …).
        assert_eq!(iv.len(), 2);
        assert!((iv[0].0 - 0.1).abs() < 1e-15 && (iv[0].1 - 0.3).abs() < 1e-15);
        assert!((iv[1].0 - 0.7).abs() < 1e-15);
        assert!((iv[1].1 - (9.0 - 3f64.sqrt()) / 10.0).abs() < 1e-15);
        assert_eq!(
            separated_intervals(&p, 0, (0.0, 1.0), 0.0, &[p.to_local([5.0, 0.0])]),
            vec![(0.0, 1.0)]
        );
    }
}
