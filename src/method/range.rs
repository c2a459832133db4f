//! The force-closure range R_fc of the fourth torque (paper §III-A, eqs. (13)–(19),
//! Proposition 2).
//!
//! With the four wrenches as the columns of the 3×4 matrix `[w1 w2 w3 w4]`, its null vector is
//! `β = (det(w2,w3,w4), −det(w1,w3,w4), det(w1,w2,w4), −det(w1,w2,w3))` (Σ β_i w_i = 0). The
//! origin is strictly inside conv{w_i} — force closure — iff all four β_i are non-zero and of one
//! sign. This is the test (14) of the paper with the β_ij as the normalised components of β.
//!
//! `β4` does not depend on τ4, and each of `β1, β2, β3` is *affine* in τ4,
//! `β_p(τ4) = u_p + v_p τ4`, with a slope `v_p = ±(f_a × f_b)` that depends only on the two fixed
//! forces other than `f_p` — which is Proposition 2: the type of the range (infinite or limited)
//! depends only on the forces. The zero of `β_p` is the candidate `τ_4p` of eq. (13) (where the
//! plane through the origin and the two other fixed wrenches meets the vertical line over f4).
//! The closure of the set where all signs agree is an interval, possibly unbounded on one side.

use crate::interval::Interval;
use crate::math::{EPS_COEFF, cross2};
use crate::method::wrench::Wrench;
#[cfg(test)]
use crate::method::wrench::det_wrenches;

/// The type of R_fc (Proposition 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RangeType {
    /// One finite end: `[τ, ∞)` or `(−∞, τ]`.
    Infinite,
    /// Two finite ends.
    Limited,
}

/// Which fixed finger's face bounds R_fc at an end: β_p vanishes there, i.e. the face opposite
/// finger p passes through the origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceClosureRange {
    /// The range (closed; its ends have Q = 0).
    pub range: Interval,
    /// Fixed finger (0-based) whose face vanishes at `range.min` (None when −∞).
    pub min_face: Option<usize>,
    /// Fixed finger (0-based) whose face vanishes at `range.max` (None when +∞).
    pub max_face: Option<usize>,
    /// `sign(β4)`: the orientation that makes the face distances positive inside.
    pub sign: f64,
    /// The three candidates τ_4p of eq. (13) (None where the two other forces are parallel:
    /// "the corresponding candidate does not exist").
    pub candidates: [Option<f64>; 3],
}

impl ForceClosureRange {
    /// Infinite or limited (Proposition 2).
    pub fn kind(&self) -> RangeType {
        if self.range.is_bounded() {
            RangeType::Limited
        } else {
            RangeType::Infinite
        }
    }
}

/// Why there is no force-closure range.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EmptyRange {
    /// The three fixed wrenches and the origin are coplanar: no fourth wrench can bring the
    /// origin strictly inside.
    FixedCoplanar,
    /// The sign conditions of (14) cannot all hold for any τ4.
    NoTorque,
}

/// R_fc for the fixed wrenches `w` and the fourth force direction `alpha4` (§III-A).
///
/// # Errors
/// [`EmptyRange`] when no τ4 gives force closure.
pub fn force_closure_range(w: &[Wrench; 3], alpha4: f64) -> Result<ForceClosureRange, EmptyRange> {
    let f = [
        w[0].force(),
        w[1].force(),
        w[2].force(),
        [alpha4.cos(), alpha4.sin()],
    ];
    force_closure_range_of_forces(w, &f)
}

/// [`force_closure_range`] with the four unit forces already computed (`f[i]` is the force of
/// `w[i]`, `f[3]` the fourth).
pub fn force_closure_range_of_forces(
    w: &[Wrench; 3],
    f: &[[f64; 2]; 4],
) -> Result<ForceClosureRange, EmptyRange> {
    let v3 = |i: usize| [f[i][0], f[i][1], w[i].tau];
    let beta4 = -crate::math::det3(v3(0), v3(1), v3(2));
    // Scale of the terms of β4 = −det(w1, w2, w3) (each term is a torque times a product of
    // unit-force components), for a relative zero test: the same at every scale of the torques.
    let scale4: f64 = w.iter().map(|x| x.tau.abs()).sum();
    if beta4.abs() <= EPS_COEFF * scale4 {
        return Err(EmptyRange::FixedCoplanar);
    }
    let sign = beta4.signum();
    let f4 = f[3];
    let mut lo = f64::NEG_INFINITY;
    let mut hi = f64::INFINITY;
    let mut lo_face = None;
    let mut hi_face = None;
    let mut candidates = [None; 3];
    for (p, candidate) in candidates.iter_mut().enumerate() {
        // The two fixed wrenches other than p, in increasing index order, and the sign of β_p.
        let (ia, ib) = match p {
            0 => (1, 2),
            1 => (0, 2),
            _ => (0, 1),
        };
        let (a, b) = (w[ia], w[ib]);
        let s = if p == 1 { -1.0 } else { 1.0 };
        // β_p(τ) = s · det(a, b, w4(τ)) = s · (w4 · (a × b)) = u + v τ.
        let ab = crate::math::cross3(v3(ia), v3(ib));
        let u = s * (f4[0] * ab[0] + f4[1] * ab[1]);
        let v = s * cross2(f[ia], f[ib]);
        let su = sign * u;
        let sv = sign * v;
        // v = ±sin(α_b − α_a) is made of unit forces (scale 1); u of torques times unit
        // forces (scale |τ_a| + |τ_b|).
        let scale_u = a.tau.abs() + b.tau.abs();
        if v.abs() <= EPS_COEFF {
            // β_p does not depend on τ4 (the two other fixed forces are parallel).
            if su <= EPS_COEFF * scale_u {
                return Err(EmptyRange::NoTorque);
            }
            continue;
        }
        let root = -u / v;
        *candidate = Some(root);
        if sv > 0.0 {
            // Need τ > root.
            if root > lo {
                lo = root;
                lo_face = Some(p);
            }
        } else if root < hi {
            hi = root;
            hi_face = Some(p);
        }
    }
    if lo >= hi {
        return Err(EmptyRange::NoTorque);
    }
    Ok(ForceClosureRange {
        range: Interval::new(lo, hi),
        min_face: lo_face,
        max_face: hi_face,
        sign,
        candidates,
    })
}

#[cfg(test)]
#[allow(clippy::approx_constant)] // the paper's inputs are rounded to 4 decimals (1.5708)
mod tests {
    use super::*;

    fn ex1() -> [Wrench; 3] {
        [
            Wrench::new(0.0, -0.2),
            Wrench::new(4.9574, 0.5),
            Wrench::new(2.7744, 1.0),
        ]
    }

    fn ex3() -> [Wrench; 3] {
        [
            Wrench::new(0.0, 0.2),
            Wrench::new(2.7744, 1.0),
            Wrench::new(1.5708, 0.4),
        ]
    }

    /// Paper §IV: R_fc = (−∞, −1.7568] in the example of Case 1.
    #[test]
    fn paper_case1_range() {
        let r = force_closure_range(&ex1(), 4.1123).unwrap();
        assert_eq!(r.kind(), RangeType::Infinite);
        assert_eq!(r.range.min, f64::NEG_INFINITY);
        assert!((r.range.max - -1.7568).abs() < 2e-4, "{:?}", r.range);
    }

    /// Paper §IV: R_fc = [−2.8409, −0.4430] in the example of Case 3.
    #[test]
    fn paper_case3_range() {
        let r = force_closure_range(&ex3(), 4.1123).unwrap();
        assert_eq!(r.kind(), RangeType::Limited);
        assert!((r.range.min - -2.8409).abs() < 2e-4, "{:?}", r.range);
        assert!((r.range.max - -0.4430).abs() < 2e-4, "{:?}", r.range);
    }

    /// The β vector is a null vector of [w1 w2 w3 w4].
    #[test]
    fn beta_is_null_vector() {
        let w = ex3();
        let w4 = Wrench::new(4.1123, -1.0);
        let b = [
            det_wrenches(w[1], w[2], w4),
            -det_wrenches(w[0], w[2], w4),
            det_wrenches(w[0], w[1], w4),
            -det_wrenches(w[0], w[1], w[2]),
        ];
        let all = [w[0], w[1], w[2], w4];
        for r in 0..3 {
            let s: f64 = (0..4).map(|i| b[i] * all[i].vector()[r]).sum();
            assert!(s.abs() < 1e-14);
        }
    }

    #[test]
    fn coplanar_fixed_is_empty() {
        // All three torques zero: w1, w2, w3 lie in the plane τ = 0 through the origin.
        let w = [
            Wrench::new(0.0, 0.0),
            Wrench::new(2.0, 0.0),
            Wrench::new(4.0, 0.0),
        ];
        assert_eq!(force_closure_range(&w, 1.0), Err(EmptyRange::FixedCoplanar));
    }
}
