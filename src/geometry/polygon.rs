//! Simple planar polygons: the grasped object of the paper.
//!
//! Cornellà and Suárez, *On 2D 4-finger frictionless optimal grasps*, section III-C and Fig. 3:
//! a rigid planar polygonal object is touched by frictionless fingers, each of which pushes
//! along the inward normal of the edge it touches.
//!
//! # Conventions
//!
//! * **Edges.** A polygon with `n` vertices has `n` edges; edge `i` runs from `vertices[i]` to
//!   `vertices[(i + 1) % n]`. Either orientation (counter-clockwise or clockwise) is accepted;
//!   [`Polygon::is_ccw`] tells which one was given. Vertices are never reordered.
//! * **Normals.** [`Polygon::inward_normal`] is the unit normal of an edge pointing *into* the
//!   polygon, whatever the orientation: for a counter-clockwise polygon it is the edge direction
//!   turned left by 90°, for a clockwise one turned right. This is the direction of the force
//!   a frictionless finger applies.
//! * **Angles.** [`Polygon::normal_angle`] is the angle α of the inward normal,
//!   `atan2(n_y, n_x)` wrapped to `[0, 2π)`.
//! * **Positions on an edge.** A boundary point is `(edge, at)` with `at ∈ [0, 1]`, the point
//!   `start + at · (end − start)` ([`Polygon::point_at`], [`Polygon::locate`]).
//! * **Torque.** The torque of a unit force `n` applied at `p` about the centre `c` is
//!   `τ = ((p − c) × n) / λ` ([`torque`]), with `×` the 2D cross product and `λ > 0` a length
//!   that normalises torques to force units (1, or the radius of gyration
//!   [`Polygon::radius_of_gyration`]).
//!
//! # The local frame
//! A polygon keeps its vertices as given and, beside them, in a *local frame*: translated by
//! [`Polygon::origin`] (the lower-left corner of the bounding box), so that local coordinates
//! are of the size of the part, wherever it was drawn. The origin's coordinates are vertex
//! coordinates, so a part translated exactly (every `coordinate + offset` a double) has the
//! same local coordinates bit for bit, and every answer computed from them is the same. Area, centroid, second moment, torques
//! ([`Polygon::local_point_at`], [`Polygon::local_centroid`]) and distances between contacts are
//! computed there, so that a part translated by any amount gives the same answers: far from
//! the origin, `p − c` of two absolute points would carry the rounding of their coordinates
//! (at 10¹⁵ doubles are 0.125 apart), not of the part. Only reported points
//! ([`Polygon::point_at`], [`Polygon::centroid`]) are absolute. A part whose size is within a
//! few units in the last place of its coordinates cannot be resolved at all and is refused
//! ([`PolygonError::Unresolved`]). Simplicity is checked with the exact orientation predicate of the `robust`
//! crate.

pub use crate::error::{LocateError, PolygonError};
use crate::math::{EPS_ON_BOUNDARY, cross2, sub2, wrap_angle};

/// A polygon whose area is at most `EPS_ZERO_AREA · diameter_scale()²` is rejected as
/// [`PolygonError::ZeroArea`]. Exactly collinear vertex sets are always rejected; this catches
/// slivers whose area is lost in rounding (the shoelace sum carries an error of roughly
/// `n · 1e-16 · diameter²`).
pub const EPS_ZERO_AREA: f64 = 1e-12;

/// A polygon whose size is below this many units in the last place of its largest coordinate
/// is refused as [`PolygonError::Unresolved`]: its coordinates cannot hold its shape. (The unit
/// square at 10¹⁵, where doubles are 0.125 apart, is 8 units across and is accepted; its
/// vertices, integers, are exact.)
pub const UNRESOLVED_ULPS: f64 = 4.0;

/// Smallest supported polygon size (bounding-box diagonal).
pub const MIN_SCALE: f64 = 1e-100;
/// Largest supported polygon size (bounding-box diagonal): its second moment, of order
/// size⁴, must stay finite.
pub const MAX_SCALE: f64 = 1e100;

/// A validated simple polygon with non-zero area, in either orientation.
///
/// Construct with [`Polygon::new`]. Shape quantities (area, centroid, radius of gyration, size
/// scale) are computed once at construction.
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon {
    vertices: Vec<[f64; 2]>,
    /// `vertices[i] − origin`.
    local: Vec<[f64; 2]>,
    /// The local frame's origin: the lower-left corner of the bounding box.
    origin: [f64; 2],
    ccw: bool,
    area: f64,
    /// The centroid in the local frame.
    centroid_local: [f64; 2],
    radius_of_gyration: f64,
    diameter_scale: f64,
}

impl Polygon {
    /// Validates and builds a polygon.
    ///
    /// Checks, in this order: at least 3 vertices ([`PolygonError::TooFewVertices`]), finite
    /// coordinates ([`PolygonError::NonFinite`]), coordinates that can resolve the part
    /// ([`PolygonError::Unresolved`], see [`UNRESOLVED_ULPS`]), no zero-length edge
    /// ([`PolygonError::DuplicateVertex`]), not all vertices collinear
    /// ([`PolygonError::ZeroArea`]), simple — no two edges intersecting except adjacent edges at
    /// their shared vertex, decided with exact predicates from the `robust` crate
    /// ([`PolygonError::SelfIntersecting`]) — and non-negligible area
    /// ([`PolygonError::ZeroArea`], see [`EPS_ZERO_AREA`]). Either orientation is accepted.
    ///
    /// The simplicity test is a Shamos–Hoey sweep, O(n log n) time and O(n) memory: a
    /// million vertices take 1–8 s in a release build (docs/performance.md). Which pair of
    /// edges [`PolygonError::SelfIntersecting`] names: the first (lowest `edge_a`, then
    /// `edge_b`) for up to [`FIRST_PAIR_LIMIT`] vertices, else one the sweep met.
    ///
    /// # Points from other crates
    /// Any point type that converts into `[f64; 2]` is accepted, so the types of the Rust
    /// geometry and robotics crates hand over directly, whatever their version: nalgebra's
    /// `Point2<f64>` (as parry2d-f64 and rapier2d-f64 use), glam's `DVec2`, or plain arrays.
    ///
    /// ```
    /// use grasp4::Polygon;
    /// // Arrays …
    /// let a = Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]).unwrap();
    /// // … or anything that converts into them, such as a parry2d-f64 shape's `points()`:
    /// // `Polygon::new(shape.points().iter().copied())`.
    /// let b = Polygon::new([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]].into_iter()).unwrap();
    /// assert_eq!(a, b);
    /// ```
    pub fn new<P: Into<[f64; 2]>>(
        vertices: impl IntoIterator<Item = P>,
    ) -> Result<Polygon, PolygonError> {
        let vertices: Vec<[f64; 2]> = vertices.into_iter().map(Into::into).collect();
        let n = vertices.len();
        if n < 3 {
            return Err(PolygonError::TooFewVertices { found: n });
        }
        if let Some(vertex) = vertices
            .iter()
            .position(|v| !(v[0].is_finite() && v[1].is_finite()))
        {
            return Err(PolygonError::NonFinite { vertex });
        }
        {
            let (lo, hi) = bounding_box(&vertices);
            let scale = (hi[0] - lo[0]).hypot(hi[1] - lo[1]);
            let magnitude = vertices
                .iter()
                .fold(0.0f64, |m, v| m.max(v[0].abs()).max(v[1].abs()));
            let spacing = magnitude.next_up() - magnitude;
            if magnitude > 0.0 && scale < UNRESOLVED_ULPS * spacing {
                return Err(PolygonError::Unresolved {
                    size: scale,
                    magnitude,
                    spacing,
                });
            }
            if let Some(vertex) = (0..n).find(|&i| vertices[i] == vertices[(i + 1) % n]) {
                return Err(PolygonError::DuplicateVertex { vertex });
            }
            if !(MIN_SCALE..=MAX_SCALE).contains(&scale) {
                return Err(PolygonError::OutOfScale { scale });
            }
        }
        // vertices[0] != vertices[1] here, so they define a line.
        if vertices[2..]
            .iter()
            .all(|&v| orient(vertices[0], vertices[1], v) == 0.0)
        {
            return Err(PolygonError::ZeroArea);
        }
        if let Some((edge_a, edge_b)) = find_self_intersection(&vertices) {
            return Err(PolygonError::SelfIntersecting { edge_a, edge_b });
        }

        let (lo, hi) = bounding_box(&vertices);
        let diameter_scale = (hi[0] - lo[0]).hypot(hi[1] - lo[1]);
        // The local frame's origin: the lower-left corner of the bounding box. Its coordinates
        // are vertex coordinates, so a part translated exactly has the same local coordinates,
        // bit for bit, and every answer computed from them is the same.
        let origin = lo;
        let local: Vec<[f64; 2]> = vertices.iter().map(|&v| sub2(v, origin)).collect();

        // Shoelace sums in the local frame.
        let mut twice_area = 0.0;
        let mut cx = 0.0;
        let mut cy = 0.0;
        let mut j12 = 0.0;
        for i in 0..n {
            let p = local[i];
            let q = local[(i + 1) % n];
            let cr = cross2(p, q);
            twice_area += cr;
            cx += (p[0] + q[0]) * cr;
            cy += (p[1] + q[1]) * cr;
            j12 += cr
                * (p[0] * p[0]
                    + p[0] * q[0]
                    + q[0] * q[0]
                    + p[1] * p[1]
                    + p[1] * q[1]
                    + q[1] * q[1]);
        }
        let signed_area = 0.5 * twice_area;
        if signed_area.is_nan()
            || signed_area.abs() <= EPS_ZERO_AREA * diameter_scale * diameter_scale
        {
            return Err(PolygonError::ZeroArea);
        }
        let c = [cx / (3.0 * twice_area), cy / (3.0 * twice_area)];
        // Polar second moment about the (translated) origin, then about the centroid.
        let j_origin = j12 / 12.0;
        let j_centroid = j_origin - signed_area * (c[0] * c[0] + c[1] * c[1]);
        let radius_of_gyration = (j_centroid / signed_area).max(0.0).sqrt();

        Ok(Polygon {
            ccw: signed_area > 0.0,
            area: signed_area.abs(),
            centroid_local: c,
            origin,
            radius_of_gyration,
            diameter_scale,
            vertices,
            local,
        })
    }

    /// The vertices, in the order given to [`Polygon::new`].
    pub fn vertices(&self) -> &[[f64; 2]] {
        &self.vertices
    }

    /// The number of vertices, which is also the number of edges.
    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    /// Always `false`: a valid polygon has at least three vertices.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Whether the vertices are in counter-clockwise order (positive signed area).
    pub fn is_ccw(&self) -> bool {
        self.ccw
    }

    /// The (positive) area.
    pub fn area(&self) -> f64 {
        self.area
    }

    /// The area centroid (centre of mass for uniform density), in absolute coordinates
    /// (rounded to them: far from the origin, use [`Polygon::local_centroid`] for computing).
    pub fn centroid(&self) -> [f64; 2] {
        [
            self.centroid_local[0] + self.origin[0],
            self.centroid_local[1] + self.origin[1],
        ]
    }

    /// The origin of the local frame (the lower-left corner of the bounding box): local
    /// coordinates are absolute ones minus this. See the module documentation.
    pub fn origin(&self) -> [f64; 2] {
        self.origin
    }

    /// The vertices in the local frame (`vertices()[i] − origin()`).
    pub fn local_vertices(&self) -> &[[f64; 2]] {
        &self.local
    }

    /// The area centroid in the local frame (computed there: not rounded to absolute
    /// coordinates).
    pub fn local_centroid(&self) -> [f64; 2] {
        self.centroid_local
    }

    /// A point in absolute coordinates, in the local frame (`p − origin()`; exact when `p` is
    /// near the part, by Sterbenz's lemma, wherever the part lies).
    pub fn to_local(&self, p: [f64; 2]) -> [f64; 2] {
        sub2(p, self.origin)
    }

    /// Edge `i` in the local frame.
    ///
    /// # Panics
    /// If `i >= self.len()`.
    pub fn local_edge(&self, i: usize) -> ([f64; 2], [f64; 2]) {
        let n = self.local.len();
        assert!(i < n, "edge index {i} out of range (polygon has {n} edges)");
        (self.local[i], self.local[(i + 1) % n])
    }

    /// [`Polygon::point_at`] in the local frame: what torques and distances are computed from.
    ///
    /// # Panics
    /// If `i >= self.len()`.
    pub fn local_point_at(&self, i: usize, at: f64) -> [f64; 2] {
        let (a, b) = self.local_edge(i);
        [a[0] + at * (b[0] - a[0]), a[1] + at * (b[1] - a[1])]
    }

    /// How far a point of absolute coordinates of this polygon can be from the point it
    /// stands for: half the spacing of doubles at the polygon's largest coordinate. Far from
    /// the origin this is what an absolute contact point is rounded by (0.0625 at 10¹⁵);
    /// local coordinates carry no such rounding.
    pub fn absolute_rounding(&self) -> f64 {
        let m = self
            .vertices
            .iter()
            .fold(0.0f64, |m, v| m.max(v[0].abs()).max(v[1].abs()));
        0.5 * (m.next_up() - m)
    }

    /// The radius of gyration about the centroid, `sqrt(J_c / A)`, with `J_c` the polar second
    /// moment of area about the centroid (uniform density). A natural choice for λ in [`torque`].
    pub fn radius_of_gyration(&self) -> f64 {
        self.radius_of_gyration
    }

    /// A size scale of the polygon: the diagonal of its axis-aligned bounding box (> 0).
    /// Boundary tolerances are relative to it.
    pub fn diameter_scale(&self) -> f64 {
        self.diameter_scale
    }

    /// Edge `i` as `(start, end)` = `(vertices[i], vertices[(i + 1) % n])`.
    ///
    /// # Panics
    /// If `i >= self.len()`.
    pub fn edge(&self, i: usize) -> ([f64; 2], [f64; 2]) {
        let n = self.vertices.len();
        assert!(i < n, "edge index {i} out of range (polygon has {n} edges)");
        (self.vertices[i], self.vertices[(i + 1) % n])
    }

    /// The length of edge `i` (> 0).
    ///
    /// # Panics
    /// If `i >= self.len()`.
    pub fn edge_length(&self, i: usize) -> f64 {
        let (a, b) = self.edge(i);
        let d = sub2(b, a);
        d[0].hypot(d[1])
    }

    /// The unit normal of edge `i` pointing into the polygon (the direction of a finger's force
    /// on that edge), for either orientation.
    ///
    /// # Panics
    /// If `i >= self.len()`.
    pub fn inward_normal(&self, i: usize) -> [f64; 2] {
        let (a, b) = self.edge(i);
        let d = sub2(b, a);
        let len = d[0].hypot(d[1]);
        if self.ccw {
            [-d[1] / len, d[0] / len]
        } else {
            [d[1] / len, -d[0] / len]
        }
    }

    /// The angle α of the inward normal of edge `i`, `atan2(n_y, n_x)` wrapped to `[0, 2π)`.
    ///
    /// # Panics
    /// If `i >= self.len()`.
    pub fn normal_angle(&self, i: usize) -> f64 {
        let nrm = self.inward_normal(i);
        wrap_angle(nrm[1].atan2(nrm[0]))
    }

    /// The point `start + at · (end − start)` of edge `i` (`at` is not clamped).
    ///
    /// # Panics
    /// If `i >= self.len()`.
    pub fn point_at(&self, i: usize, at: f64) -> [f64; 2] {
        let (a, b) = self.edge(i);
        [a[0] + at * (b[0] - a[0]), a[1] + at * (b[1] - a[1])]
    }

    /// Where a boundary point lies: `Ok((edge, at))` with `at ∈ [0, 1]`.
    ///
    /// A point within `EPS_ON_BOUNDARY · diameter_scale()` of an edge counts as on it, and is
    /// snapped: `at` is the projection parameter of `p` onto the edge, clamped to `[0, 1]`.
    ///
    /// * With `edge = Some(e)`: `p` must be on edge `e`
    ///   ([`LocateError::EdgeOutOfRange`] if `e >= len()`, [`LocateError::NotOnEdge`] if too
    ///   far). This is how a point at a vertex is assigned to one of its two edges.
    /// * With `edge = None`: if `p` is within the tolerance of a vertex it is on two edges and
    ///   the answer is ambiguous: [`LocateError::AtVertex`]. Otherwise the nearest edge within
    ///   tolerance is returned (lowest index on a tie), or [`LocateError::OffBoundary`] with the
    ///   distance to the nearest edge.
    ///
    /// A non-finite `p` is never on the boundary (reported distance: infinity).
    pub fn locate(&self, p: [f64; 2], edge: Option<usize>) -> Result<(usize, f64), LocateError> {
        let n = self.vertices.len();
        let tol = EPS_ON_BOUNDARY * self.diameter_scale;
        let finite = p[0].is_finite() && p[1].is_finite();
        if let Some(e) = edge {
            if e >= n {
                return Err(LocateError::EdgeOutOfRange { edge: e, edges: n });
            }
            if !finite {
                return Err(LocateError::NotOnEdge {
                    edge: e,
                    distance: f64::INFINITY,
                });
            }
            let (a, b) = self.local_edge(e);
            let (distance, at) = project(self.to_local(p), a, b);
            return if distance <= tol {
                Ok((e, at))
            } else {
                Err(LocateError::NotOnEdge { edge: e, distance })
            };
        }
        if !finite {
            return Err(LocateError::OffBoundary {
                distance: f64::INFINITY,
            });
        }

        // At a vertex (nearest one within tolerance)?
        let p = self.to_local(p);
        let mut nearest_vertex: Option<(usize, f64)> = None;
        for (k, &v) in self.local.iter().enumerate() {
            let d = sub2(p, v);
            let dist = d[0].hypot(d[1]);
            if dist <= tol && nearest_vertex.is_none_or(|(_, best)| dist < best) {
                nearest_vertex = Some((k, dist));
            }
        }
        if let Some((vertex, _)) = nearest_vertex {
            return Err(LocateError::AtVertex {
                vertex,
                edges: [(vertex + n - 1) % n, vertex],
            });
        }

        let mut best: Option<(usize, f64, f64)> = None;
        for e in 0..n {
            let (a, b) = self.local_edge(e);
            let (dist, at) = project(p, a, b);
            if best.is_none_or(|(_, d, _)| dist < d) {
                best = Some((e, dist, at));
            }
        }
        match best {
            Some((e, dist, at)) if dist <= tol => Ok((e, at)),
            Some((_, distance, _)) => Err(LocateError::OffBoundary { distance }),
            None => Err(LocateError::OffBoundary {
                distance: f64::INFINITY,
            }),
        }
    }
}

/// The torque of a unit force `n` applied at `p` about the centre `c`, in normalised units:
/// `τ = ((p − c) × n) / λ` (2D cross product; positive = counter-clockwise). `lambda` is a
/// length, expected `> 0` (1, or e.g. [`Polygon::radius_of_gyration`]).
pub fn torque(p: [f64; 2], n: [f64; 2], c: [f64; 2], lambda: f64) -> f64 {
    cross2(sub2(p, c), n) / lambda
}

/// Exact orientation of `c` relative to the directed line `a → b`: > 0 left, < 0 right,
/// 0 collinear.
fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    robust::orient2d(
        robust::Coord { x: a[0], y: a[1] },
        robust::Coord { x: b[0], y: b[1] },
        robust::Coord { x: c[0], y: c[1] },
    )
}

/// Axis-aligned bounding box `(min, max)` of a non-empty point set.
fn bounding_box(points: &[[f64; 2]]) -> ([f64; 2], [f64; 2]) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for p in points {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

/// Distance from `p` to segment `a b` (with `a != b`) and the clamped projection parameter.
fn project(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> (f64, f64) {
    let d = sub2(b, a);
    let w = sub2(p, a);
    let at = ((w[0] * d[0] + w[1] * d[1]) / (d[0] * d[0] + d[1] * d[1])).clamp(0.0, 1.0);
    let q = [a[0] + at * d[0], a[1] + at * d[1]];
    let r = sub2(p, q);
    (r[0].hypot(r[1]), at)
}

/// Whether `p`, known to be collinear with `a` and `b`, lies on the closed segment `a b`.
fn on_collinear_segment(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> bool {
    (a[0].min(b[0])..=a[0].max(b[0])).contains(&p[0])
        && (a[1].min(b[1])..=a[1].max(b[1])).contains(&p[1])
}

/// Whether the closed segments `a b` and `c d` share any point (exact).
fn segments_touch(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let o1 = orient(a, b, c);
    let o2 = orient(a, b, d);
    let o3 = orient(c, d, a);
    let o4 = orient(c, d, b);
    let opposite = |x: f64, y: f64| (x > 0.0 && y < 0.0) || (x < 0.0 && y > 0.0);
    (opposite(o1, o2) && opposite(o3, o4))
        || (o1 == 0.0 && on_collinear_segment(a, b, c))
        || (o2 == 0.0 && on_collinear_segment(a, b, d))
        || (o3 == 0.0 && on_collinear_segment(c, d, a))
        || (o4 == 0.0 && on_collinear_segment(c, d, b))
}

/// Whether adjacent edges `a → b` and `b → c` (sharing only `b`, with `a != b != c`) overlap
/// beyond `b`, i.e. are collinear and fold back onto each other.
fn folds_back(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> bool {
    if orient(a, b, c) != 0.0 {
        return false;
    }
    // Exactly collinear: `a − b` and `c − b` are parallel, so the dot product has no
    // cancellation and its sign is reliable.
    let u = sub2(a, b);
    let v = sub2(c, b);
    u[0] * v[0] + u[1] * v[1] > 0.0
}

/// Whether edges `i < j` meet other than adjacent edges at their shared vertex (adjacent edges
/// folding back onto each other do). Requires `n >= 3` and no zero-length edge.
fn edges_meet(v: &[[f64; 2]], i: usize, j: usize) -> bool {
    let n = v.len();
    let (a, b) = (v[i], v[(i + 1) % n]);
    let (c, d) = (v[j], v[(j + 1) % n]);
    if j == i + 1 {
        // Edge i ends where edge j starts.
        folds_back(a, b, d)
    } else if i == 0 && j == n - 1 {
        // Edge n−1 ends where edge 0 starts.
        folds_back(c, a, b)
    } else {
        let (lo_i, hi_i) = bounding_box(&[a, b]);
        let (lo_j, hi_j) = bounding_box(&[c, d]);
        let disjoint =
            hi_i[0] < lo_j[0] || hi_j[0] < lo_i[0] || hi_i[1] < lo_j[1] || hi_j[1] < lo_i[1];
        !disjoint && segments_touch(a, b, c, d)
    }
}

/// Up to this many vertices, a polygon found not simple reports the first offending pair
/// (lowest `edge_a`, then `edge_b`), found by the quadratic scan; beyond, the pair the sweep
/// found. (The answer simple / not simple is always the sweep's, O(n log n).)
pub const FIRST_PAIR_LIMIT: usize = 2048;

/// A pair of edges `(i, j)`, `i < j`, that intersect other than adjacent edges at their shared
/// vertex, if any: O(n log n) by [`sweep_self_intersection`]; for at most
/// [`FIRST_PAIR_LIMIT`] vertices the first such pair. Requires `n >= 3` and no zero-length
/// edge.
fn find_self_intersection(v: &[[f64; 2]]) -> Option<(usize, usize)> {
    match sweep_self_intersection(v) {
        Ok(None) => None,
        Ok(Some(pair)) if v.len() > FIRST_PAIR_LIMIT => Some(pair),
        // The first pair (small polygons), or the safety net: the sweep's search structure saw
        // an inconsistent order (which the cross-checks have never produced).
        _ => quadratic_self_intersection(v),
    }
}

/// The first pair of edges `(i, j)`, `i < j` (lowest `i`, then `j`), that intersect other than
/// adjacent edges at their shared vertex: every pair is tested, O(n²) with a bounding-box
/// pre-filter. The oracle of [`sweep_self_intersection`]; requires `n >= 3` and no zero-length
/// edge.
#[doc(hidden)]
pub fn quadratic_self_intersection(v: &[[f64; 2]]) -> Option<(usize, usize)> {
    let n = v.len();
    (0..n).find_map(|i| ((i + 1)..n).find(|&j| edges_meet(v, i, j)).map(|j| (i, j)))
}

/// Lexicographic order of points (x, then y); the coordinates are finite (−0 = +0).
fn lex(a: [f64; 2], b: [f64; 2]) -> std::cmp::Ordering {
    let c = |x: f64, y: f64| {
        if x < y {
            std::cmp::Ordering::Less
        } else if x > y {
            std::cmp::Ordering::Greater
        } else {
            std::cmp::Ordering::Equal
        }
    };
    c(a[0], b[0]).then(c(a[1], b[1]))
}

/// An edge in the sweep: its lexicographically smaller end `l`, larger end `r`, and index.
#[derive(Debug, Clone, Copy)]
struct SweepEdge {
    l: [f64; 2],
    r: [f64; 2],
    id: usize,
}

impl SweepEdge {
    fn of(v: &[[f64; 2]], id: usize) -> SweepEdge {
        let (a, b) = (v[id], v[(id + 1) % v.len()]);
        if lex(a, b) == std::cmp::Ordering::Greater {
            SweepEdge { l: b, r: a, id }
        } else {
            SweepEdge { l: a, r: b, id }
        }
    }
}

impl PartialEq for SweepEdge {
    fn eq(&self, o: &Self) -> bool {
        self.id == o.id
    }
}
impl Eq for SweepEdge {}
impl PartialOrd for SweepEdge {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for SweepEdge {
    /// Below / above on the sweep line, for two edges both crossing it that do not cross each
    /// other before it: decided at the later left end with the exact orientation predicate
    /// (which side of the earlier edge it lies on; on it, which side the later edge leaves
    /// to). Collinear overlapping edges (an intersection the neighbour tests report) are
    /// ordered by index.
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        use std::cmp::Ordering::*;
        if self.id == o.id {
            return Equal;
        }
        if lex(self.l, o.l) == Less {
            return o.cmp(self).reverse();
        }
        let side = |x: f64| {
            if x > 0.0 {
                Some(Greater)
            } else if x < 0.0 {
                Some(Less)
            } else {
                None
            }
        };
        side(orient(o.l, o.r, self.l))
            .or_else(|| side(orient(o.l, o.r, self.r)))
            .unwrap_or_else(|| self.id.cmp(&o.id))
    }
}

/// Shamos–Hoey: a pair of edges `(i, j)`, `i < j`, that meet other than adjacent edges at
/// their shared vertex, if any, in O(n log n) time and O(n) memory.
///
/// The vertices are swept in lexicographic order (x, then y: a sweep line turned an
/// infinitesimal angle, so vertical edges need no special case). A vertex repeated anywhere is
/// found first, from the sorted order; then every vertex is a single event where its two
/// edges end (removed first) or start (inserted). The edges crossing the sweep line are kept
/// in a `BTreeSet` ordered by [`SweepEdge`]'s exact comparison, and each pair that becomes
/// adjacent in it is tested with the same exact predicate as the quadratic scan
/// ([`quadratic_self_intersection`]): the leftmost meeting point of two edges is reached with
/// two of the edges through it adjacent, so a polygon that is not simple is always caught.
///
/// `Err(())` if the set's order turned out inconsistent (an edge not found where the order
/// says it is), which can only follow an intersection that was missed; the caller then falls
/// back to the quadratic scan. The cross-checks against the quadratic scan never see it.
///
/// Requires `n >= 3`, finite coordinates and no zero-length edge.
#[doc(hidden)]
#[allow(clippy::result_unit_err)]
pub fn sweep_self_intersection(v: &[[f64; 2]]) -> Result<Option<(usize, usize)>, ()> {
    use std::collections::BTreeSet;
    use std::ops::Bound::{Excluded, Unbounded};
    let n = v.len();
    let pair = |i: usize, j: usize| (i.min(j), i.max(j));
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| lex(v[i], v[j]).then(i.cmp(&j)));
    // A repeated vertex: the edges starting at its two copies touch there (they are not
    // adjacent, as no edge has zero length).
    if let Some(w) = order
        .windows(2)
        .find(|w| lex(v[w[0]], v[w[1]]) == std::cmp::Ordering::Equal)
    {
        return Ok(Some(pair(w[0], w[1])));
    }
    let meet = |a: &SweepEdge, b: &SweepEdge| {
        let (i, j) = pair(a.id, b.id);
        edges_meet(v, i, j).then_some((i, j))
    };
    let mut set: BTreeSet<SweepEdge> = BTreeSet::new();
    for &k in &order {
        let p = v[k];
        let edges = [SweepEdge::of(v, (k + n - 1) % n), SweepEdge::of(v, k)];
        // Edges ending here leave the sweep line first: their neighbours become adjacent.
        for e in edges.iter().filter(|e| e.r == p) {
            let below = set.range(..*e).next_back().copied();
            let above = set.range((Excluded(*e), Unbounded)).next().copied();
            if !set.remove(e) {
                return Err(());
            }
            if let (Some(b), Some(a)) = (below, above)
                && let Some(found) = meet(&b, &a)
            {
                return Ok(Some(found));
            }
        }
        // Then the edges starting here, each tested against its new neighbours.
        for e in edges.iter().filter(|e| e.l == p) {
            if !set.insert(*e) {
                return Err(());
            }
            let below = set.range(..*e).next_back().copied();
            let above = set.range((Excluded(*e), Unbounded)).next().copied();
            for other in [below, above].into_iter().flatten() {
                if let Some(found) = meet(e, &other) {
                    return Ok(Some(found));
                }
            }
        }
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A square of side 1e200 used to be reported as "zero area" (its area overflows).
    #[test]
    fn regression_huge_polygon_is_out_of_scale_not_zero_area() {
        for side in [1e200, 1e-200] {
            let v = vec![[0.0, 0.0], [side, 0.0], [side, side], [0.0, side]];
            assert!(matches!(
                Polygon::new(v),
                Err(PolygonError::OutOfScale { .. })
            ));
        }
        let v = vec![[0.0, 0.0], [1e50, 0.0], [1e50, 1e50], [0.0, 1e50]];
        let p = Polygon::new(v).unwrap();
        assert!((p.area() - 1e100).abs() < 1e86);
        assert!(p.radius_of_gyration().is_finite());
    }
    use std::f64::consts::{FRAC_PI_2, PI};

    fn approx(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * a.abs().max(b.abs()).max(1.0)
    }

    fn approx2(a: [f64; 2], b: [f64; 2], tol: f64) -> bool {
        approx(a[0], b[0], tol) && approx(a[1], b[1], tol)
    }

    fn square_ccw() -> Polygon {
        Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).expect("valid square")
    }

    fn hexagon(r: f64, centre: [f64; 2]) -> Vec<[f64; 2]> {
        (0..6)
            .map(|k| {
                let t = k as f64 * PI / 3.0 + 0.1;
                [centre[0] + r * t.cos(), centre[1] + r * t.sin()]
            })
            .collect()
    }

    #[test]
    fn unit_square() {
        let s = square_ccw();
        assert_eq!(s.len(), 4);
        assert!(!s.is_empty());
        assert!(s.is_ccw());
        assert!(approx(s.area(), 1.0, 1e-15));
        assert!(approx2(s.centroid(), [0.5, 0.5], 1e-15));
        assert!(approx(s.radius_of_gyration(), (1.0f64 / 6.0).sqrt(), 1e-14));
        assert!(approx(s.diameter_scale(), 2f64.sqrt(), 1e-15));
        assert_eq!(s.edge(0), ([0.0, 0.0], [1.0, 0.0]));
        assert_eq!(s.edge(3), ([0.0, 1.0], [0.0, 0.0]));
        assert_eq!(s.edge_length(2), 1.0);
        assert_eq!(s.inward_normal(0), [0.0, 1.0]);
        assert_eq!(s.inward_normal(1), [-1.0, 0.0]);
        assert_eq!(s.inward_normal(2), [0.0, -1.0]);
        assert_eq!(s.inward_normal(3), [1.0, 0.0]);
        assert!(approx(s.normal_angle(0), FRAC_PI_2, 1e-15));
        assert!(approx(s.normal_angle(1), PI, 1e-15));
        assert!(approx(s.normal_angle(2), 1.5 * PI, 1e-15));
        assert_eq!(s.normal_angle(3), 0.0);
        assert_eq!(s.point_at(1, 0.25), [1.0, 0.25]);
        assert_eq!(s.vertices().len(), 4);
    }

    #[test]
    #[should_panic(expected = "out of range")]
    fn edge_out_of_range_panics() {
        let _ = square_ccw().edge(4);
    }

    #[test]
    fn cw_and_ccw_agree() {
        let ccw = square_ccw();
        let cw = Polygon::new(vec![[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]]).expect("cw");
        assert!(!cw.is_ccw());
        assert_eq!(cw.area(), ccw.area());
        assert!(approx2(cw.centroid(), ccw.centroid(), 1e-15));
        assert!(approx(
            cw.radius_of_gyration(),
            ccw.radius_of_gyration(),
            1e-14
        ));
        // cw edge 0 is the left side x = 0: inward is +x.
        assert_eq!(cw.inward_normal(0), [1.0, 0.0]);
        assert_eq!(cw.inward_normal(1), [0.0, -1.0]);
        assert_eq!(cw.inward_normal(2), [-1.0, 0.0]);
        assert_eq!(cw.inward_normal(3), [0.0, 1.0]);
        // Every inward normal points towards the centroid from the edge midpoint.
        for p in [&ccw, &cw] {
            for i in 0..p.len() {
                let m = p.point_at(i, 0.5);
                let to_c = sub2(p.centroid(), m);
                let nrm = p.inward_normal(i);
                assert!(to_c[0] * nrm[0] + to_c[1] * nrm[1] > 0.0);
            }
        }
    }

    #[test]
    fn l_bracket() {
        let v = vec![
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ];
        let p = Polygon::new(v.clone()).expect("L");
        assert!(approx(p.area(), 3.0, 1e-15));
        assert!(approx2(p.centroid(), [5.0 / 6.0, 5.0 / 6.0], 1e-14));
        // Two rectangles + parallel axis theorem: J_c = 11/6, k² = 11/18.
        assert!(approx(
            p.radius_of_gyration(),
            (11.0f64 / 18.0).sqrt(),
            1e-14
        ));
        // Concave corner edge 2 (from (2,1) to (1,1)) has inward normal -y.
        assert_eq!(p.inward_normal(2), [0.0, -1.0]);
        assert_eq!(p.inward_normal(3), [-1.0, 0.0]);
        // Reversed order: same shape.
        let mut r = v;
        r.reverse();
        let q = Polygon::new(r).expect("L reversed");
        assert!(!q.is_ccw());
        assert!(approx(q.area(), 3.0, 1e-15));
        assert!(approx2(q.centroid(), p.centroid(), 1e-14));
        assert!(approx(
            q.radius_of_gyration(),
            p.radius_of_gyration(),
            1e-14
        ));
    }

    #[test]
    fn right_triangle() {
        let t = Polygon::new(vec![[0.0, 0.0], [3.0, 0.0], [0.0, 4.0]]).expect("triangle");
        assert!(approx(t.area(), 6.0, 1e-15));
        assert!(approx2(t.centroid(), [1.0, 4.0 / 3.0], 1e-14));
        // I_x = b h³/36 = 16/3, I_y = h b³/36 = 3, J = 25/3, k² = 25/18.
        assert!(approx(
            t.radius_of_gyration(),
            (25.0f64 / 18.0).sqrt(),
            1e-14
        ));
        assert_eq!(t.edge_length(1), 5.0);
        let nrm = t.inward_normal(1);
        assert!(approx2(nrm, [-0.8, -0.6], 1e-15));
    }

    #[test]
    fn regular_hexagon() {
        let r = 2.0;
        let h = Polygon::new(hexagon(r, [0.0, 0.0])).expect("hexagon");
        assert!(approx(h.area(), 1.5 * 3f64.sqrt() * r * r, 1e-14));
        assert!(h.centroid()[0].abs() < 1e-14 && h.centroid()[1].abs() < 1e-14);
        // J = 5√3/8 r⁴, A = 3√3/2 r², k² = 5/12 r².
        assert!(approx(
            h.radius_of_gyration(),
            r * (5.0f64 / 12.0).sqrt(),
            1e-14
        ));
        for i in 0..6 {
            assert!(approx(h.edge_length(i), r, 1e-14));
            let nrm = h.inward_normal(i);
            assert!(approx(nrm[0].hypot(nrm[1]), 1.0, 1e-15));
            // Inward normal of a regular polygon points at the centre from the edge midpoint.
            let m = h.point_at(i, 0.5);
            assert!(approx(cross2(nrm, m), 0.0, 1e-14));
            assert!(nrm[0] * m[0] + nrm[1] * m[1] < 0.0);
            let a = h.normal_angle(i);
            assert!((0.0..std::f64::consts::TAU).contains(&a));
        }
    }

    #[test]
    fn shifted_far_is_stable() {
        let shift = [1e6, 1e6];
        for base in [
            vec![
                [0.0, 0.0],
                [2.0, 0.0],
                [2.0, 1.0],
                [1.0, 1.0],
                [1.0, 2.0],
                [0.0, 2.0],
            ],
            hexagon(1.0, [0.3, -0.2]),
        ] {
            let near = Polygon::new(base.clone()).expect("near");
            let far_v: Vec<[f64; 2]> = base
                .iter()
                .map(|v| [v[0] + shift[0], v[1] + shift[1]])
                .collect();
            let far = Polygon::new(far_v).expect("far");
            assert!(approx(far.area(), near.area(), 1e-9));
            let off = sub2(far.centroid(), shift);
            assert!(approx2(off, near.centroid(), 1e-9), "{off:?}");
            assert!(approx(
                far.radius_of_gyration(),
                near.radius_of_gyration(),
                1e-9
            ));
            assert!(approx(far.diameter_scale(), near.diameter_scale(), 1e-9));
        }
    }

    #[test]
    fn error_too_few_and_nan() {
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [1.0, 0.0]]),
            Err(PolygonError::TooFewVertices { found: 2 })
        );
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [1.0, f64::NAN]]),
            Err(PolygonError::NonFinite { vertex: 2 })
        );
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [f64::INFINITY, 0.0], [1.0, 1.0]]),
            Err(PolygonError::NonFinite { vertex: 1 })
        );
    }

    #[test]
    fn error_duplicate_vertex() {
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]]),
            Err(PolygonError::DuplicateVertex { vertex: 1 })
        );
        // Closing vertex repeated (last == first).
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]),
            Err(PolygonError::DuplicateVertex { vertex: 3 })
        );
    }

    #[test]
    fn error_bow_tie() {
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]),
            Err(PolygonError::SelfIntersecting {
                edge_a: 0,
                edge_b: 2
            })
        );
    }

    #[test]
    fn error_repeated_vertex_non_consecutive() {
        // (1,1) appears as vertices 2 and 5: a pinch, edges 1 and 4 touch there.
        assert_eq!(
            Polygon::new(vec![
                [0.0, 0.0],
                [2.0, 0.0],
                [1.0, 1.0],
                [2.0, 2.0],
                [0.0, 2.0],
                [1.0, 1.0],
            ]),
            Err(PolygonError::SelfIntersecting {
                edge_a: 1,
                edge_b: 4
            })
        );
    }

    #[test]
    fn error_touching_vertex_on_edge() {
        // Vertex 4 = (1, 0) lies inside edge 0: non-adjacent edges 0 and 3 touch.
        assert_eq!(
            Polygon::new(vec![
                [0.0, 0.0],
                [2.0, 0.0],
                [2.0, 2.0],
                [1.5, 2.0],
                [1.0, 0.0],
                [0.5, 2.0],
                [0.0, 2.0],
            ]),
            Err(PolygonError::SelfIntersecting {
                edge_a: 0,
                edge_b: 3
            })
        );
    }

    #[test]
    fn error_fold_back() {
        // Edge 1 goes back along edge 0.
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [1.0, 1.0]]),
            Err(PolygonError::SelfIntersecting {
                edge_a: 0,
                edge_b: 1
            })
        );
        // A spike going up from (1,2) to (1,3) and back down to (1,2.5).
        assert_eq!(
            Polygon::new(vec![
                [0.0, 0.0],
                [2.0, 0.0],
                [2.0, 2.0],
                [1.0, 2.0],
                [1.0, 3.0],
                [1.0, 2.5],
                [0.0, 2.0],
            ]),
            Err(PolygonError::SelfIntersecting {
                edge_a: 3,
                edge_b: 4
            })
        );
        // Fold at vertex 0, between the last edge and edge 0.
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [2.0, 1.0], [2.0, 0.0]]),
            Err(PolygonError::SelfIntersecting {
                edge_a: 0,
                edge_b: 3
            })
        );
    }

    #[test]
    fn collinear_vertices_are_not_self_intersection_when_straight() {
        // A vertex in the middle of a straight side is fine.
        let p = Polygon::new(vec![
            [0.0, 0.0],
            [1.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [0.0, 1.0],
        ])
        .expect("straight collinear vertex");
        assert!(approx(p.area(), 2.0, 1e-15));
    }

    #[test]
    fn error_zero_area() {
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]),
            Err(PolygonError::ZeroArea)
        );
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]]),
            Err(PolygonError::ZeroArea)
        );
        // A sliver whose area is below the tolerance.
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [0.5, 1e-14]]),
            Err(PolygonError::ZeroArea)
        );
    }

    #[test]
    fn error_messages() {
        let msg = |e: PolygonError| e.to_string();
        assert_eq!(
            msg(PolygonError::TooFewVertices { found: 2 }),
            "polygon needs at least 3 vertices, found 2"
        );
        assert_eq!(
            msg(PolygonError::NonFinite { vertex: 3 }),
            "vertex 3 has a non-finite coordinate"
        );
        assert_eq!(
            msg(PolygonError::DuplicateVertex { vertex: 2 }),
            "vertex 2 coincides with the next vertex (zero-length edge 2)"
        );
        assert_eq!(
            msg(PolygonError::SelfIntersecting {
                edge_a: 1,
                edge_b: 4
            }),
            "polygon is self-intersecting: edges 1 and 4 intersect"
        );
        assert_eq!(msg(PolygonError::ZeroArea), "polygon has zero area");
        assert_eq!(
            LocateError::OffBoundary { distance: 0.25 }.to_string(),
            "point is not on the polygon boundary (nearest edge is 0.25 away; the tolerance is \
             1e-9 × the diagonal of the polygon's bounding box)"
        );
        assert_eq!(
            LocateError::NotOnEdge {
                edge: 2,
                distance: 0.5
            }
            .to_string(),
            "point is not on edge 2 (0.5 away; the tolerance is 1e-9 × the diagonal of the \
             polygon's bounding box)"
        );
        assert_eq!(
            LocateError::AtVertex {
                vertex: 3,
                edges: [2, 3]
            }
            .to_string(),
            "point is vertex 3, shared by edges 2 and 3: give `edge` to choose"
        );
        assert_eq!(
            LocateError::EdgeOutOfRange { edge: 5, edges: 4 }.to_string(),
            "edge 5 is out of range (the polygon has 4 edges)"
        );
    }

    #[test]
    fn locate_on_edge() {
        let s = square_ccw();
        assert_eq!(s.locate([0.25, 0.0], None), Ok((0, 0.25)));
        assert_eq!(s.locate([1.0, 0.75], None), Ok((1, 0.75)));
        assert_eq!(s.locate([0.0, 0.25], None), Ok((3, 0.75)));
        assert_eq!(s.locate([0.25, 0.0], Some(0)), Ok((0, 0.25)));
    }

    #[test]
    fn locate_at_vertex() {
        let s = square_ccw();
        assert_eq!(
            s.locate([1.0, 0.0], None),
            Err(LocateError::AtVertex {
                vertex: 1,
                edges: [0, 1]
            })
        );
        assert_eq!(
            s.locate([0.0, 0.0], None),
            Err(LocateError::AtVertex {
                vertex: 0,
                edges: [3, 0]
            })
        );
        // Within tolerance of a vertex still counts as the vertex.
        assert_eq!(
            s.locate([1.0 + 1e-12, -1e-12], None),
            Err(LocateError::AtVertex {
                vertex: 1,
                edges: [0, 1]
            })
        );
        // The hint chooses the edge.
        assert_eq!(s.locate([1.0, 0.0], Some(0)), Ok((0, 1.0)));
        assert_eq!(s.locate([1.0, 0.0], Some(1)), Ok((1, 0.0)));
        assert_eq!(s.locate([1.0 + 1e-12, 0.0], Some(0)), Ok((0, 1.0)));
        assert_eq!(
            s.locate([1.0, 0.0], Some(2)),
            Err(LocateError::NotOnEdge {
                edge: 2,
                distance: 1.0
            })
        );
        assert_eq!(
            s.locate([1.0, 0.0], Some(4)),
            Err(LocateError::EdgeOutOfRange { edge: 4, edges: 4 })
        );
    }

    #[test]
    fn locate_off_and_near_boundary() {
        let s = square_ccw();
        assert_eq!(
            s.locate([0.5, 0.25], None),
            Err(LocateError::OffBoundary { distance: 0.25 })
        );
        assert_eq!(
            s.locate([0.5, -0.5], Some(0)),
            Err(LocateError::NotOnEdge {
                edge: 0,
                distance: 0.5
            })
        );
        match s.locate([0.5, 1e-6], None) {
            Err(LocateError::OffBoundary { distance }) => assert!(approx(distance, 1e-6, 1e-9)),
            other => panic!("expected OffBoundary, got {other:?}"),
        }
        // Within EPS_ON_BOUNDARY · diameter: snapped, inside or outside.
        assert_eq!(s.locate([0.5, 1e-12], None), Ok((0, 0.5)));
        assert_eq!(s.locate([0.5, -1e-12], None), Ok((0, 0.5)));
        assert_eq!(s.locate([1.0 + 1e-12, 0.5], Some(1)), Ok((1, 0.5)));
        assert_eq!(
            s.locate([f64::NAN, 0.0], None),
            Err(LocateError::OffBoundary {
                distance: f64::INFINITY
            })
        );
        assert!(matches!(
            s.locate([f64::NAN, 0.0], Some(0)),
            Err(LocateError::NotOnEdge { edge: 0, .. })
        ));
    }

    #[test]
    fn locate_round_trip_far_away() {
        let v: Vec<[f64; 2]> = hexagon(1.0, [1e6, -1e6]);
        let h = Polygon::new(v).expect("far hexagon");
        for i in 0..h.len() {
            let p = h.point_at(i, 0.3);
            let (e, at) = h.locate(p, None).expect("on boundary");
            assert_eq!(e, i);
            assert!(approx(at, 0.3, 1e-6));
        }
    }

    #[test]
    fn torque_sign() {
        let s = square_ccw();
        let c = [0.5, 0.5];
        let nrm = s.inward_normal(0);
        assert_eq!(nrm, [0.0, 1.0]);
        assert_eq!(torque([1.0, 0.0], nrm, c, 1.0), 0.5);
        assert_eq!(torque([0.0, 0.0], nrm, c, 1.0), -0.5);
        assert_eq!(torque([1.0, 0.0], nrm, c, 0.5), 1.0);
        // A force through the centre has no torque.
        assert_eq!(torque([0.5, 0.0], nrm, c, 1.0), 0.0);
    }

    /// A 3,000-vertex star (radii alternating 1 and 0.9) is validated as simple, and its area,
    /// centroid and radius of gyration match the closed forms: n triangles of area
    /// ½ · 1 · 0.9 · sin(2π/n) about the origin, centroid at the origin by symmetry. (Speed is
    /// measured in the benchmarks, not here.)
    #[test]
    fn many_vertices_match_closed_forms() {
        let n = 3000;
        let d = std::f64::consts::TAU / n as f64;
        let v: Vec<[f64; 2]> = (0..n)
            .map(|k| {
                let t = k as f64 * d;
                let r = if k % 2 == 0 { 1.0 } else { 0.9 };
                [r * t.cos(), r * t.sin()]
            })
            .collect();
        let p = Polygon::new(v).expect("star");
        assert_eq!(p.len(), n);
        let area = n as f64 * 0.5 * 0.9 * d.sin();
        assert!(
            (p.area().abs() - area).abs() <= 1e-12 * area,
            "{}",
            p.area()
        );
        let c = p.centroid();
        assert!(c[0].abs() < 1e-12 && c[1].abs() < 1e-12, "{c:?}");
        // Polar moment of each triangle (0, a, b) about the origin: A (|a|² + |b|² + a·b) / 6.
        let tri = 0.5 * 0.9 * d.sin();
        let j = n as f64 * tri * (1.0 + 0.81 + 0.9 * d.cos()) / 6.0;
        let k = (j / area).sqrt();
        assert!((p.radius_of_gyration() - k).abs() <= 1e-12 * k);
    }
}
