//! The Ferrari–Canny quality of any set of frictionless wrenches (paper eq. (2)).
//!
//! `Q = min over the faces of conv{w_i} of the distance from the origin`, and `Q = 0` when the
//! origin is not strictly inside. Equivalently, with the support function
//! `h(u) = max_i u·w_i`, `Q = max(0, min over unit u of h(u))`: for every unit `u`,
//! `h(u) ≥ r` (the inscribed ball lies in the polytope), with equality at facet normals.
//!
//! The evaluator builds the exact convex hull of the wrenches ([`crate::method::hull`], exact
//! predicates, expected O(n log n)) and takes the smallest signed distance of a facet plane
//! from the origin. Which face is reported, and the doubles of Q, are those of the O(n⁴)
//! evaluation that preceded it (the smallest support value `h(u)` over the normals of all
//! non-degenerate triples, both signs; kept as the test oracle in `tests/all/quality_hull.rs`):
//! only triples of points within the face tolerance of the nearest facet plane can bind up to
//! rounding, and when they are few they are enumerated in the same order with the same
//! arithmetic, so a tie between symmetric faces is broken the same way. Coplanar or collinear
//! sets, repeated contacts and flat polytopes give a correct 0 rather than a hull error: a flat
//! set reports its plane with the normal of smaller support (`h ≤ 0`).
//!
//! Without force closure the reported face is a hull facet whose plane separates the origin
//! from the polytope (or passes through it) — the facet with the smallest signed offset. (The
//! triple enumeration could report a non-facet triple there, such as a single vertex; both
//! give Q = 0.)
//!
//! Cost: O(n log n) expected for n wrenches (`docs/performance.md`: 10⁴ fingers in a few ms).

use crate::math::{cross3, dot3, force_closure_eps, norm3, sub3, torque_scale};
use crate::method::force::ForceSpace;
use crate::method::hull::Hull;
use crate::method::wrench::Wrench;

/// Q and where it is attained.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct QualityReport {
    /// The Ferrari–Canny Q (0 without force closure).
    pub quality: f64,
    /// `quality > force_closure_eps(max |τ_i|)`: the origin is strictly inside the wrench
    /// polytope (see [`crate::math::force_closure_eps`]).
    pub force_closure: bool,
    /// The wrenches (0-based, ascending) on the face nearest the origin, or on a face that
    /// separates the origin when there is no force closure; empty when the set is degenerate
    /// (fewer than three wrenches or all collinear).
    pub face: Vec<usize>,
    /// The unit outward normal of that face.
    pub normal: Option<[f64; 3]>,
    /// Q_f of the forces (Lemma 1: Q ≤ Q_f).
    pub q_f: f64,
}

/// The Ferrari–Canny Q of a set of wrenches (eq. (2)), with its binding face.
///
/// # Example
/// Four fingers a quarter turn apart with torques ±1: Q = 1/√5 (every face is the plane
/// 2y + z = 1 up to symmetry).
///
/// ```
/// use grasp4::{Wrench, quality};
/// use std::f64::consts::PI;
///
/// let w = [
///     Wrench::new(0.0, 1.0),
///     Wrench::new(PI / 2.0, -1.0),
///     Wrench::new(PI, 1.0),
///     Wrench::new(1.5 * PI, -1.0),
/// ];
/// let r = quality(&w);
/// assert!(r.force_closure && (r.quality - 1.0 / 5f64.sqrt()).abs() < 1e-12);
/// assert!(r.quality <= r.q_f); // Lemma 1
/// ```
#[must_use]
pub fn quality(wrenches: &[Wrench]) -> QualityReport {
    report(wrenches, min_support)
}

/// [`quality`] evaluated through the convex hull even for a few wrenches (where [`quality`]
/// enumerates the triples): for the tests that check the hull against the enumeration.
#[doc(hidden)]
#[must_use]
pub fn quality_by_hull(wrenches: &[Wrench]) -> QualityReport {
    report(wrenches, min_support_hull)
}

type MinSupport = fn(&[[f64; 3]], f64) -> (f64, Option<[f64; 3]>);

fn report(wrenches: &[Wrench], min_support: MinSupport) -> QualityReport {
    let pts: Vec<[f64; 3]> = wrenches.iter().map(|w| w.vector()).collect();
    let q_f = ForceSpace::new(&wrenches.iter().map(|w| w.alpha).collect::<Vec<_>>()).q_f;
    let eps = force_closure_eps(torque_scale(wrenches.iter().map(|w| w.tau)));
    let (h, normal) = min_support(&pts, eps);
    let Some(u) = normal else {
        return QualityReport {
            quality: 0.0,
            force_closure: false,
            face: Vec::new(),
            normal: None,
            q_f,
        };
    };
    // On the face: support value h up to 1e-9 relative, or the rounding of u·p (|p| ≥ 1).
    let size = pts.iter().map(|p| norm3(*p)).fold(1.0, f64::max);
    let tol = 1e-9 * h.abs() + 64.0 * f64::EPSILON * size;
    let face = pts
        .iter()
        .enumerate()
        .filter(|(_, p)| dot3(u, **p) >= h - tol)
        .map(|(i, _)| i)
        .collect();
    let h = lemma1_net(&pts, h, q_f, eps);
    let quality = if h > eps { h } else { 0.0 };
    QualityReport {
        quality,
        force_closure: h > eps,
        face,
        normal: Some(u),
        q_f,
    }
}

/// Lemma 1 (Q ≤ Q_f) decides where the rounding of the faces cannot: forces that do not
/// positively span the plane give no force closure, whatever the support value `h` says
/// (found by fuzzing on slivers 1e-42 thick, through the hull and through the triple
/// enumeration alike). When `h` exceeds Q_f the face found is wrong: the enumeration of every
/// triple decides when it is affordable (capped at Q_f), else no force closure is claimed.
fn lemma1_net(pts: &[[f64; 3]], h: f64, q_f: f64, eps: f64) -> f64 {
    if q_f <= eps {
        h.min(0.0)
    } else if h > q_f * (1.0 + 1e-9) + eps {
        let n = pts.len();
        let triples = n * n.saturating_sub(1) * n.saturating_sub(2) / 6;
        if triples.saturating_mul(n) <= ENUMERATION_WORK {
            let all: Vec<usize> = (0..n).collect();
            min_over_triples(pts, &all).map_or(0.0, |(h, _)| h.min(q_f))
        } else {
            0.0
        }
    } else {
        h
    }
}

/// Just the number: `quality(w).quality`, with the same Lemma-1 net (Q_f is computed only
/// when the faces claim force closure).
///
/// # Performance
/// Expected O(n log n) for n wrenches (the hull); four wrenches cost a few orientation tests.
#[must_use]
pub fn quality_value(wrenches: &[Wrench]) -> f64 {
    let pts: Vec<[f64; 3]> = wrenches.iter().map(|w| w.vector()).collect();
    let eps = force_closure_eps(torque_scale(wrenches.iter().map(|w| w.tau)));
    let (h, n) = min_support(&pts, eps);
    if n.is_none() || h <= eps {
        return 0.0;
    }
    let q_f = ForceSpace::new(&wrenches.iter().map(|w| w.alpha).collect::<Vec<_>>()).q_f;
    let h = lemma1_net(&pts, h, q_f, eps);
    if h > eps { h } else { 0.0 }
}

/// The old-style support value of the triple `a < b < c` (indices ascending): the unit normal of
/// `(p_b − p_a) × (p_c − p_a)` with both signs, each with `h(u) = max_i u·p_i` over all points,
/// the smaller first (`+` on a tie); `None` for a (nearly) collinear triple. This is the exact
/// arithmetic of the O(n⁴) enumeration that preceded the hull, so that on the triples that can
/// bind the two give the same doubles.
fn triple_support(pts: &[[f64; 3]], a: usize, b: usize, c: usize) -> Option<(f64, [f64; 3])> {
    let ab = sub3(pts[b], pts[a]);
    let nrm = cross3(ab, sub3(pts[c], pts[a]));
    let len = norm3(nrm);
    // A degenerate (collinear) triple spans no plane; relative test on the edge sizes.
    let size = norm3(ab) * norm3(sub3(pts[c], pts[a]));
    if len <= 1e-14 * size || len == 0.0 || !len.is_finite() {
        return None;
    }
    let u = [nrm[0] / len, nrm[1] / len, nrm[2] / len];
    let mut best: Option<(f64, [f64; 3])> = None;
    for sgn in [1.0, -1.0] {
        let v = [sgn * u[0], sgn * u[1], sgn * u[2]];
        let h = support(pts, v);
        if best.is_none_or(|(b, _)| h < b) {
            best = Some((h, v));
        }
    }
    best
}

/// `h(u) = max_i u·p_i`.
fn support(pts: &[[f64; 3]], u: [f64; 3]) -> f64 {
    pts.iter()
        .map(|p| dot3(u, *p))
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The smallest [`triple_support`] over the triples of `idx` (ascending), lexicographically
/// first on a tie.
fn min_over_triples(pts: &[[f64; 3]], idx: &[usize]) -> Option<(f64, [f64; 3])> {
    let mut best: Option<(f64, [f64; 3])> = None;
    for (i, &a) in idx.iter().enumerate() {
        for (j, &b) in idx.iter().enumerate().skip(i + 1) {
            for &c in &idx[j + 1..] {
                if let Some((h, v)) = triple_support(pts, a, b, c)
                    && best.is_none_or(|(b, _)| h < b)
                {
                    best = Some((h, v));
                }
            }
        }
    }
    best
}

/// Up to this many wrenches [`min_support`] enumerates all triples instead of building the hull
/// (4 fingers: 4 triples; 12: 220).
const SMALL: usize = 12;

/// Coordinates smaller than this are taken as 0 and larger than its inverse leave the hull to
/// the enumeration (see [`min_support`]).
const SNAP: f64 = 1e-60;

/// Work (dot products) below which the binding face is settled by enumerating the triples of
/// the points near it, as the O(n⁴) evaluation did over all triples.
const ENUMERATION_WORK: usize = 2_000_000;

/// `min over facet planes of the signed distance` of the exact hull (Q when the origin is
/// inside), and the outward unit normal of the minimising face; `(0, None)` when the points
/// span no plane. `eps` is the force-closure threshold on Q.
///
/// Which facet: the hull's facets with an offset within the face tolerance of the smallest are
/// candidates; the points within that tolerance of the nearest plane, and the candidates'
/// vertices, are the only ones whose triples can bind up to rounding, and when they are few
/// they are enumerated as [`triple_support`] does (so a tie between symmetric faces is broken
/// as before: the lexicographically first triple). A flat set (all points on one plane) gives
/// the plane's normal with the sign of smaller support (`h ≤ 0`: no force closure).
pub(crate) fn min_support(pts: &[[f64; 3]], eps: f64) -> (f64, Option<[f64; 3]>) {
    // Up to SMALL points the exact enumeration of every triple (O(n⁴), the evaluation that
    // preceded the hull) is cheap and has no failure mode of its own: the hull serves the
    // grasps with many fingers, which the enumeration could not evaluate in reasonable time.
    if pts.len() <= SMALL {
        // Indices from a constant: no allocation on synthesis's hot path (4 points a call).
        const ALL: [usize; SMALL] = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11];
        match min_over_triples(pts, &ALL[..pts.len()]) {
            Some((h, u)) => (h, Some(u)),
            None => (0.0, None),
        }
    } else {
        min_support_hull(pts, eps)
    }
}

/// [`min_support`] through the hull, whatever the number of points.
fn min_support_hull(pts: &[[f64; 3]], eps: f64) -> (f64, Option<[f64; 3]>) {
    // The exact predicates are exact only while their products neither underflow nor
    // overflow: coordinates below SNAP in magnitude are set to 0 (a move of at most
    // √3·SNAP, and Q is 1-Lipschitz in the wrenches, far below EPS_Q_RESOLUTION), and
    // coordinates above 1/SNAP make the hull unreliable (the enumeration takes over when it
    // is affordable). Found by fuzzing: a sine of 1e-309 made the hull lose its flat faces
    // and Q come out 0.21 for a set 4e-16 thick.
    let snapped: Vec<[f64; 3]> = pts
        .iter()
        .map(|p| p.map(|x| if x.abs() < SNAP { 0.0 } else { x }))
        .collect();
    let pts = &snapped[..];
    let n = pts.len();
    let size = pts.iter().map(|p| norm3(*p)).fold(1.0, f64::max);
    let huge = pts.iter().flatten().any(|x| x.abs() > 1.0 / SNAP);
    let hull = if huge {
        Hull::Unreliable
    } else {
        Hull::new(pts)
    };
    let found = match hull {
        Hull::Degenerate => None,
        Hull::Unreliable => {
            // Non-finite or astronomically scaled coordinates: the enumeration when it is
            // affordable (it needs no exact predicate), else no face.
            let all: Vec<usize> = (0..n).collect();
            let triples = n * n.saturating_sub(1) * n.saturating_sub(2) / 6;
            if triples.saturating_mul(n) <= ENUMERATION_WORK
                && pts.iter().flatten().all(|x| x.is_finite())
            {
                min_over_triples(pts, &all)
            } else {
                None
            }
        }
        Hull::Plane([a, b, c]) => {
            let all: Vec<usize> = (0..n).collect();
            let triples = n * n.saturating_sub(1) * n.saturating_sub(2) / 6;
            if triples.saturating_mul(n) <= ENUMERATION_WORK {
                min_over_triples(pts, &all)
            } else {
                let mut t = [a, b, c];
                t.sort_unstable();
                triple_support(pts, t[0], t[1], t[2]).or_else(|| plane_support(pts, a, b, c))
            }
        }
        Hull::Solid(facets) => {
            // Outward unit normals and offsets (from the facet's own vertices).
            let faces: Vec<([usize; 3], [f64; 3], f64)> = facets
                .iter()
                .filter_map(|&f| {
                    let (u, d) = facet_plane(pts, f)?;
                    Some((f, u, d))
                })
                .collect();
            let Some(&(_, u0, m)) = faces.iter().min_by(|x, y| x.2.total_cmp(&y.2)) else {
                return (0.0, None);
            };
            let tol = 1e-9 * m.abs() + 64.0 * f64::EPSILON * size;
            let cands: Vec<&([usize; 3], [f64; 3], f64)> =
                faces.iter().filter(|x| x.2 <= m + tol).collect();
            // The points on (within `tol` of) the candidate planes: the facets' vertices, and
            // repeated or coplanar points that the hull did not need as vertices.
            let mut near: Vec<usize> = if cands.len().saturating_mul(n) <= ENUMERATION_WORK {
                (0..n)
                    .filter(|&i| cands.iter().any(|x| dot3(x.1, pts[i]) >= x.2 - tol))
                    .collect()
            } else {
                (0..n).filter(|&i| dot3(u0, pts[i]) >= m - tol).collect()
            };
            near.extend(cands.iter().flat_map(|x| x.0));
            near.sort_unstable();
            near.dedup();
            let k = near.len();
            let triples = k * k.saturating_sub(1) * k.saturating_sub(2) / 6;
            if m > eps && triples.saturating_mul(n) <= ENUMERATION_WORK {
                min_over_triples(pts, &near)
            } else {
                // No force closure (the face must be a facet, which separates the origin), or
                // many faces tie (a symmetric grasp of many fingers): the candidate facets, by
                // their sorted vertex triple, each with its support over all points when that
                // is affordable.
                let exact = cands.len().saturating_mul(n) <= ENUMERATION_WORK;
                let mut best: Option<([usize; 3], f64, [f64; 3])> = None;
                for &&(f, u, d) in &cands {
                    let mut t = f;
                    t.sort_unstable();
                    let h = if exact { support(pts, u) } else { d };
                    if best.is_none_or(|(bt, bh, _)| h < bh || (h == bh && t < bt)) {
                        best = Some((t, h, u));
                    }
                }
                best.map(|(_, h, u)| (h, u))
            }
        }
    };
    // A theorem bounds Q: every wrench has |τ| ≤ T, so the polytope lies in the slab |τ| ≤ T
    // and h(±e_τ) ≤ T. A larger value means the hull's rounded facet normals misled the choice
    // (slivers thinner than the rounding of their normals; found by fuzzing): the enumeration
    // decides when affordable, else no face is claimed (Q = 0, conservative).
    let t = pts.iter().map(|p| p[2].abs()).fold(0.0, f64::max);
    let cap = t * (1.0 + 1e-9) + 64.0 * f64::EPSILON * size;
    let found = match found {
        Some((h, _)) if h > cap => {
            let all: Vec<usize> = (0..n).collect();
            let triples = n * n.saturating_sub(1) * n.saturating_sub(2) / 6;
            if triples.saturating_mul(n) <= ENUMERATION_WORK {
                min_over_triples(pts, &all).filter(|&(h, _)| h <= cap)
            } else {
                None
            }
        }
        f => f,
    };
    match found {
        Some((h, u)) => (h, Some(u)),
        None => (0.0, None),
    }
}

/// The outward unit normal of a hull facet (vertices counter-clockwise from outside), computed
/// from its vertices in ascending index order as [`triple_support`] does, and its offset (the
/// largest of the vertices' dot products). `None` when the rounded normal vanishes.
fn facet_plane(pts: &[[f64; 3]], f: [usize; 3]) -> Option<([f64; 3], f64)> {
    let mut t = f;
    t.sort_unstable();
    // Sorting is an even permutation (a rotation) or odd (one swap) of the facet's order.
    let even = (f[0] == t[0] && f[1] == t[1])
        || (f[1] == t[0] && f[2] == t[1])
        || (f[2] == t[0] && f[0] == t[1]);
    let nrm = cross3(sub3(pts[t[1]], pts[t[0]]), sub3(pts[t[2]], pts[t[0]]));
    let len = norm3(nrm);
    if len == 0.0 || !len.is_finite() {
        return None;
    }
    let s = if even { 1.0 } else { -1.0 } / len;
    let u = [s * nrm[0], s * nrm[1], s * nrm[2]];
    let d = t
        .iter()
        .map(|&i| dot3(u, pts[i]))
        .fold(f64::NEG_INFINITY, f64::max);
    Some((u, d))
}

/// A flat set's plane through `a, b, c` without the collinearity threshold of
/// [`triple_support`] (the hull found the three exactly non-collinear).
fn plane_support(pts: &[[f64; 3]], a: usize, b: usize, c: usize) -> Option<(f64, [f64; 3])> {
    let nrm = cross3(sub3(pts[b], pts[a]), sub3(pts[c], pts[a]));
    let len = norm3(nrm);
    if len == 0.0 || !len.is_finite() {
        return None;
    }
    let u = [nrm[0] / len, nrm[1] / len, nrm[2] / len];
    let neg = [-u[0], -u[1], -u[2]];
    let (hp, hn) = (support(pts, u), support(pts, neg));
    Some(if hn < hp { (hn, neg) } else { (hp, u) })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::Rng;
    use std::f64::consts::PI;

    #[test]
    fn fewer_than_four_is_zero() {
        let w = [
            Wrench::new(0.0, 1.0),
            Wrench::new(2.0, -1.0),
            Wrench::new(4.0, 0.5),
        ];
        for n in 0..=3 {
            let r = quality(&w[..n]);
            assert_eq!(r.quality, 0.0);
            assert!(!r.force_closure);
        }
    }

    #[test]
    fn coplanar_and_repeated_are_zero() {
        let w: Vec<Wrench> = (0..6).map(|i| Wrench::new(i as f64, 0.0)).collect();
        assert_eq!(quality(&w).quality, 0.0);
        let w = vec![Wrench::new(0.0, 1.0); 5];
        assert_eq!(quality(&w).quality, 0.0);
    }

    /// A symmetric grasp: forces at 0, 90, 180, 270 degrees with torques ±t alternating.
    /// The faces are planes at distance computable by hand.
    #[test]
    fn symmetric_square_grasp() {
        let t = 1.0;
        let w = [
            Wrench::new(0.0, t),
            Wrench::new(PI / 2.0, -t),
            Wrench::new(PI, t),
            Wrench::new(1.5 * PI, -t),
        ];
        // Face through w0, w1, w2: points (1,0,1), (0,1,-1), (-1,0,1) lie on the plane
        // 2y + z = 1, at distance 1/√5 from the origin; by symmetry every face is.
        let r = quality(&w);
        assert!((r.quality - 1.0 / 5f64.sqrt()).abs() < 1e-12, "{r:?}");
        assert!(r.force_closure);
        assert_eq!(r.face.len(), 3);
    }

    /// Lemma 1: Q ≤ Q_f.
    #[test]
    fn lemma1_holds() {
        let mut rng = Rng::new(3);
        let mut next = || rng.unit();
        for _ in 0..2000 {
            let w: Vec<Wrench> = (0..5)
                .map(|_| Wrench::new(next() * 6.3, next() * 2.0 - 1.0))
                .collect();
            let r = quality(&w);
            assert!(r.quality <= r.q_f + 1e-12);
        }
    }
}
