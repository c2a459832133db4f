//! The Ferrari–Canny quality of any set of frictionless wrenches (paper eq. (2)).
//!
//! `Q = min over the faces of conv{w_i} of the distance from the origin`, and `Q = 0` when the
//! origin is not strictly inside. Equivalently, with the support function
//! `h(u) = max_i u·w_i`, `Q = max(0, min over unit u of h(u))`: for every unit `u`,
//! `h(u) ≥ r` (the inscribed ball lies in the polytope), with equality at facet normals.
//!
//! The evaluator below uses that identity without building a hull: it takes the normals of all
//! non-degenerate triples of wrenches (every facet normal is among them), both signs, and
//! returns the smallest support value. A triple that is not a facet only yields a larger value,
//! so no orientation or visibility test is needed, and coplanar or collinear sets, repeated
//! contacts and flat polytopes give a correct 0 rather than a hull error: if all wrenches lie in
//! one plane, one of the two normals of that plane has `h ≤ 0`.
//!
//! Cost: O(n⁴) for n wrenches (4 triples × 2 signs × 4 dot products for a four-finger grasp).

use crate::math::{cross3, dot3, force_closure_eps, norm3, sub3, torque_scale};
use crate::method::force::ForceSpace;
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
    let pts: Vec<[f64; 3]> = wrenches.iter().map(|w| w.vector()).collect();
    let q_f = ForceSpace::new(&wrenches.iter().map(|w| w.alpha).collect::<Vec<_>>()).q_f;
    let (h, normal) = min_support(&pts);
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
    let eps = force_closure_eps(torque_scale(wrenches.iter().map(|w| w.tau)));
    let quality = if h > eps { h } else { 0.0 };
    QualityReport {
        quality,
        force_closure: h > eps,
        face,
        normal: Some(u),
        q_f,
    }
}

/// Just the number: `quality(w).quality`.
#[must_use]
pub fn quality_value(wrenches: &[Wrench]) -> f64 {
    let pts: Vec<[f64; 3]> = wrenches.iter().map(|w| w.vector()).collect();
    let (h, n) = min_support(&pts);
    if n.is_some() && h > force_closure_eps(torque_scale(wrenches.iter().map(|w| w.tau))) {
        h
    } else {
        0.0
    }
}

/// `min over triple normals ±u of h(u)` and the minimising unit normal; `(0, None)` when no
/// triple spans a plane.
pub(crate) fn min_support(pts: &[[f64; 3]]) -> (f64, Option<[f64; 3]>) {
    let n = pts.len();
    let mut best = f64::INFINITY;
    let mut best_u = None;
    for a in 0..n {
        for b in a + 1..n {
            let ab = sub3(pts[b], pts[a]);
            for c in b + 1..n {
                let nrm = cross3(ab, sub3(pts[c], pts[a]));
                let len = norm3(nrm);
                // A degenerate (collinear) triple spans no plane; relative test on the edge sizes.
                let size = norm3(ab) * norm3(sub3(pts[c], pts[a]));
                if len <= 1e-14 * size || len == 0.0 {
                    continue;
                }
                let u = [nrm[0] / len, nrm[1] / len, nrm[2] / len];
                for sgn in [1.0, -1.0] {
                    let v = [sgn * u[0], sgn * u[1], sgn * u[2]];
                    let h = pts
                        .iter()
                        .map(|p| dot3(v, *p))
                        .fold(f64::NEG_INFINITY, f64::max);
                    if h < best {
                        best = h;
                        best_u = Some(v);
                    }
                }
            }
        }
    }
    if best_u.is_none() {
        (0.0, None)
    } else {
        (best, best_u)
    }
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
