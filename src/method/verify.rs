//! A proof that a reported fourth-finger optimum is optimal: outward-rounded interval
//! arithmetic and bisection on τ4 over the whole edge range (`grasp4 solve --verify`).
//!
//! The theorem (`docs/method.md`, "Verification"), for the problem as given — the doubles
//! α_i, τ_i of the fixed wrenches, α4 and the ends of R_edge, read as exact real numbers:
//!
//! 1. For every τ4, `Q(τ4) ≤ min over the four faces f of |D_f(τ4)|`, where `D_f` is the
//!    distance from the origin to the plane of face `f` (eq. (2): with force closure Q is the
//!    smallest of them; without it Q = 0).
//! 2. Q(τ4) = 0 wherever two components of the null vector β (range.rs, eqs. (13)–(19)) have
//!    strictly opposite signs (no force closure).
//! 3. Evaluated in interval arithmetic with every operation rounded outward (`next_down` of the
//!    lower end, `next_up` of the upper; `sqrt` and the four operations are correctly rounded in
//!    IEEE 754, so the exact result lies between) and `cos`, `sin` widened by two ulps (the
//!    platform's libm is within one ulp), 1 and 2 give on every box `T` of τ4 an upper bound
//!    `U(T) ≥ sup over T of Q`. The boxes are bisected until `U(T) ≤ q_lo + ε` or the box
//!    budget runs out; `upper_bound` is the largest `U` over the final boxes, which cover
//!    R_edge, so `Q(τ4) ≤ upper_bound` for every τ4 in R_edge (and R_edge ∩ R_fc ⊆ R_edge).
//! 4. At the reported τ4, the same arithmetic encloses Q: when every β_i is provably of one
//!    sign, Q = min_f |D_f| lies in `[q_lo, q_hi]`; otherwise `q_lo = 0`.
//!
//! `verified` is `upper_bound ≤ q_lo + ε`: no τ4 in the edge range beats the reported one by
//! more than ε, as a statement about real numbers, not up to rounding.

use crate::interval::Interval;
use crate::math::{force_closure_eps, torque_scale};
use crate::problem::FourthFinger;
use crate::rigorous::{Iv, V, closure, cross, dot, face_distance};

/// ε relative to the reported Q (floored at the force-closure threshold, so that "no τ4 has Q
/// above ε" for an answer without force closure means "none has force closure").
pub const VERIFY_REL: f64 = 1e-9;

/// At most this many boxes are evaluated (a few hundred suffice on the shipped examples).
pub const MAX_BOXES: usize = 50_000;

/// What [`verify`] proved.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Verification {
    /// The tolerance of the claim.
    pub eps: f64,
    /// An enclosure `[q_lo, q_hi]` of the true Q at the reported τ4 (`[0, 0]` when none).
    pub q_enclosure: [f64; 2],
    /// A proven upper bound of Q over the whole edge range.
    pub upper_bound: f64,
    /// Boxes of τ4 evaluated.
    pub boxes: usize,
    /// `upper_bound ≤ q_lo + eps`.
    pub verified: bool,
    /// The reported τ4 lies in the edge range (`None` when no τ4 was reported).
    pub tau_in_range: Option<bool>,
    /// A τ4 whose Q provably exceeds the reported one by more than ε, when one was met.
    pub better: Option<f64>,
}

struct Setup {
    fixed: [V; 3],
    f4: [Iv; 2],
    /// The fixed face's distance and β4 = −det(w1, w2, w3) (independent of τ4).
    d0: Iv,
    beta4: Iv,
}

impl Setup {
    fn new(p: &FourthFinger) -> Setup {
        let fixed = p.fixed.map(|w| {
            [
                Iv::approx(w.alpha.cos()),
                Iv::approx(w.alpha.sin()),
                Iv::pt(w.tau),
            ]
        });
        let d0 = face_distance(fixed[0], fixed[1], fixed[2]);
        let beta4 = dot(fixed[0], cross(fixed[1], fixed[2])).neg();
        Setup {
            fixed,
            f4: [Iv::approx(p.alpha.cos()), Iv::approx(p.alpha.sin())],
            d0,
            beta4,
        }
    }

    /// Enclosures of the four face distances and whether force closure is proven / refuted
    /// for every τ4 in `t`.
    fn eval(&self, t: Iv) -> ([Iv; 4], Option<bool>) {
        let [a, b, c] = self.fixed;
        let d = [self.f4[0], self.f4[1], t];
        let dist = [
            self.d0,
            face_distance(a, b, d),
            face_distance(a, c, d),
            face_distance(b, c, d),
        ];
        let beta = [
            dot(b, cross(c, d)),
            dot(a, cross(c, d)).neg(),
            dot(a, cross(b, d)),
            self.beta4,
        ];
        (dist, closure(&beta))
    }

    /// A proven lower bound of Q at the point `t` (0 unless force closure is proven there).
    fn lower_at(&self, t: f64) -> f64 {
        let (dist, closure) = self.eval(Iv::pt(t));
        if closure == Some(true) {
            dist.iter().map(|x| x.lo).fold(f64::INFINITY, f64::min)
        } else {
            0.0
        }
    }

    /// `U(T)`: an upper bound of Q over the box.
    fn upper(&self, t: Iv) -> f64 {
        let (dist, closure) = self.eval(t);
        if closure == Some(false) {
            return 0.0;
        }
        dist.iter().map(|x| x.hi).fold(f64::INFINITY, f64::min)
    }
}

/// Proves (or fails to prove, saying so) that no τ4 in the problem's edge range has a quality
/// above the one reported at `tau` by more than ε ([`Verification::eps`]); see the module
/// documentation for the theorem. `quality` is the reported Q (it sets ε).
///
/// # Performance
/// A few hundred boxes, each a few hundred floating-point operations, on typical problems;
/// at most [`MAX_BOXES`].
#[must_use]
pub fn verify(problem: &FourthFinger, tau: Option<f64>, quality: f64) -> Verification {
    let s = Setup::new(problem);
    let scale = torque_scale(problem.fixed.iter().map(|w| w.tau));
    let eps = (VERIFY_REL * quality).max(force_closure_eps(scale));
    let q_enclosure = match tau {
        Some(t) if t.is_finite() => {
            let (dist, closure) = s.eval(Iv::pt(t));
            let hi = if closure == Some(false) {
                0.0
            } else {
                dist.iter().map(|x| x.hi).fold(f64::INFINITY, f64::min)
            };
            [s.lower_at(t), hi]
        }
        _ => [0.0, 0.0],
    };
    let r: Interval = problem.edge_range;
    let tau_in_range = tau.map(|t| r.contains(t));
    if !r.is_bounded() {
        return Verification {
            eps,
            q_enclosure,
            upper_bound: f64::INFINITY,
            boxes: 0,
            verified: false,
            tau_in_range,
            better: None,
        };
    }
    let target = q_enclosure[0] + eps;
    let mut stack = vec![(r.min, r.max)];
    let mut boxes = 0;
    let mut upper_bound: f64 = 0.0;
    let mut verified = true;
    let mut better = None;
    while let Some((lo, hi)) = stack.pop() {
        boxes += 1;
        let u = s.upper(Iv { lo, hi });
        if u <= target {
            upper_bound = upper_bound.max(u);
            continue;
        }
        let mid = 0.5 * lo + 0.5 * hi;
        // A τ4 provably better than the reported one by more than ε refutes the claim: the
        // remaining boxes only bound Q, unsplit.
        if better.is_none() && s.lower_at(mid) > target {
            better = Some(mid);
        }
        if better.is_some() || boxes + stack.len() >= MAX_BOXES || !(mid > lo && mid < hi) {
            upper_bound = upper_bound.max(u);
            verified = false;
            continue;
        }
        stack.push((mid, hi));
        stack.push((lo, mid));
    }
    // The boxes are closed and share their ends, so together they cover R_edge exactly.
    Verification {
        eps,
        q_enclosure,
        upper_bound,
        boxes,
        verified: verified && upper_bound <= target,
        tau_in_range,
        better,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Wrench;
    use crate::method::solver::solve;
    use crate::testing::Rng;

    #[test]
    fn interval_ops_enclose() {
        let a = Iv { lo: 0.1, hi: 0.3 };
        let b = Iv { lo: -0.2, hi: 0.7 };
        let m = a.mul(b);
        assert!(m.lo <= 0.3 * -0.2 && m.hi >= 0.3 * 0.7);
        let s = Iv::pt(2.0).sqrt();
        assert!(s.lo < std::f64::consts::SQRT_2 && s.hi > std::f64::consts::SQRT_2);
        assert!(b.sqr().lo == 0.0 && b.abs().hi == 0.7);
    }

    /// The solver's optimum is verified, and its Q lies in the enclosure; a τ4 that is not the
    /// optimum (an end of the range when the optimum is inside) fails to verify.
    #[test]
    fn solver_optima_verify() {
        let mut rng = Rng::new(77);
        let (mut ok, mut refuted) = (0, 0);
        for _ in 0..300 {
            let lo = rng.range(-2.0, 1.0);
            let p = FourthFinger {
                fixed: std::array::from_fn(|_| {
                    Wrench::new(rng.range(0.0, std::f64::consts::TAU), rng.range(-1.5, 1.5))
                }),
                alpha: rng.range(0.0, std::f64::consts::TAU),
                edge_range: Interval::new(lo, lo + rng.range(0.2, 3.0)),
            };
            let sol = solve(&p);
            let v = verify(&p, sol.tau(), sol.quality());
            assert!(v.verified, "{p:?} {sol:?} {v:?}");
            assert!(v.upper_bound >= v.q_enclosure[0]);
            if let Some(t) = sol.tau() {
                assert_eq!(v.tau_in_range, Some(true));
                let [lo, hi] = v.q_enclosure;
                assert!(
                    lo <= sol.quality() + 1e-12 && sol.quality() <= hi + 1e-12,
                    "{v:?}"
                );
                ok += 1;
                // A worse τ4: the range end farther from the optimum.
                let r = p.edge_range;
                let other = if t - r.min > r.max - t { r.min } else { r.max };
                let q_other = crate::quality(&[
                    p.fixed[0],
                    p.fixed[1],
                    p.fixed[2],
                    Wrench::new(p.alpha, other),
                ])
                .quality;
                if q_other < sol.quality() - 1e-6 {
                    let w = verify(&p, Some(other), q_other);
                    assert!(!w.verified, "{p:?}: τ4 = {other} verified");
                    let b = w.better.expect("a better τ4 is exhibited");
                    assert!(r.contains(b) && w.upper_bound >= v.q_enclosure[0] - 1e-12);
                    refuted += 1;
                }
            }
        }
        assert!(ok > 50 && refuted > 20, "{ok} {refuted}");
    }
}
