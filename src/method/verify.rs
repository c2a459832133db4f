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
//!    strictly opposite signs (no force closure), and for every τ4 when a vector `(h0, h1, 0)`
//!    has `h · w_i ≥ 0` for the four wrenches (the forces lie in a closed half-plane; see
//!    `half_plane`).
//! 3. Evaluated in interval arithmetic with every operation rounded outward (`next_down` of the
//!    lower end, `next_up` of the upper; `sqrt` and the four operations are correctly rounded in
//!    IEEE 754, so the exact result lies between) and `cos`, `sin` widened by two ulps (the
//!    platform's libm is within one ulp), 1 and 2 give on every box `T` of τ4 an upper bound
//!    `U(T) ≥ sup over T of Q`. Each face through w4 is enclosed in the form of `Face`: its
//!    signed distance `g = L/|c|` (L affine in τ4, c componentwise affine) has a derivative
//!    whose numerator is affine in τ4, so g is monotone on either side of its one critical
//!    point and its range on T is the hull of its values at the ends and near that point
//!    (a mean-value form where the numerator is ≈ 0 on T) — tight to rounding, where the
//!    natural interval extension of the same expression overestimates by O(|T|). The boxes
//!    are bisected until `U(T) ≤ q_lo + ε` or the box budget runs out; `upper_bound` is the
//!    largest `U` over the final boxes, which cover R_edge, so `Q(τ4) ≤ upper_bound` for
//!    every τ4 in R_edge (and R_edge ∩ R_fc ⊆ R_edge).
//! 4. At the reported τ4, the same arithmetic encloses Q: when every β_i is provably of one
//!    sign, Q = min_f |D_f| lies in `[q_lo, q_hi]`; otherwise `q_lo = 0`.
//!
//! `verified` is `upper_bound ≤ q_lo + ε`: no τ4 in the edge range beats the reported one by
//! more than ε, as a statement about real numbers, not up to rounding.

use crate::interval::Interval;
use crate::math::{force_closure_eps, torque_scale};
use crate::problem::FourthFinger;
use crate::rigorous::{Iv, V, closure, cross, dot, face_distance, vsub};

/// ε relative to the reported Q (floored at the force-closure threshold, so that "no τ4 has Q
/// above ε" for an answer without force closure means "none has force closure").
pub const VERIFY_REL: f64 = 1e-9;

/// At most this many boxes are evaluated. With the tight face enclosures (module docs) the
/// shipped examples need at most 63 and the seeded families of `examples/verify_cost.rs` at
/// most 187 (docs/performance.md); an optimum that cannot be proved (forces opposite to within
/// the libm rounding) spends the budget, ~30 ms in a release build.
pub const MAX_BOXES: usize = 2_048;

/// What [`verify`] proved.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Verification {
    /// The tolerance of the claim.
    pub eps: f64,
    /// An enclosure `[q_lo, q_hi]` of the true Q at the reported τ4 (`[0, 0]` when none).
    pub q_enclosure: [f64; 2],
    /// A proven upper bound of Q over the whole edge range (every piece, with [`verify_pieces`]).
    pub upper_bound: f64,
    /// Boxes of τ4 evaluated.
    pub boxes: usize,
    /// `upper_bound ≤ q_lo + eps`.
    pub verified: bool,
    /// The reported τ4 lies in the edge range, or in one of the pieces (`None` when no τ4 was
    /// reported).
    pub tau_in_range: Option<bool>,
    /// A τ4 whose Q provably exceeds the reported one by more than ε, when one was met.
    pub better: Option<f64>,
}

/// A face of the tetrahedron through two fixed wrenches `x`, `y` and `w4(t) = (cos α4, sin α4,
/// t)`, written so that t = τ4 occurs once in each factor:
///
/// - the signed numerator `L(t) = det(x, y, w4) = w4 · (x × y) = l0 + l1 t` (a component of β,
///   eqs. (13)–(19), up to sign);
/// - the normal `c(t) = (y − x) × (w4(t) − x) = p + m t`, componentwise affine;
/// - the signed distance `g(t) = L(t) / |c(t)|`, with `|D_f| = |g|` (eq. (2)).
///
/// `g' = N(t) / |c|³` with `N(t) = l1 |c|² − L (c · m)`, and the t² terms cancel:
/// `N(t) = (l1 P − l0 S) + (l1 S − l0 M) t` with `P = |p|²`, `S = p · m`, `M = |m|²`. `N` is
/// affine, so g has at most one critical point and is monotone on either side of it; that is
/// what [`Face::signed`] exploits.
struct Face {
    l: [Iv; 2],
    p: V,
    m: V,
    n: [Iv; 2],
}

impl Face {
    fn new(x: V, y: V, f4: [Iv; 2]) -> Face {
        let xy = cross(x, y);
        let l = [f4[0].mul(xy[0]).add(f4[1].mul(xy[1])), xy[2]];
        let u = vsub(y, x);
        let (v0, v1) = (f4[0].sub(x[0]), f4[1].sub(x[1]));
        let p = [
            u[1].mul(x[2]).add(u[2].mul(v1)).neg(),
            u[2].mul(v0).add(u[0].mul(x[2])),
            u[0].mul(v1).sub(u[1].mul(v0)),
        ];
        let m = [u[1], u[0].neg(), Iv::pt(0.0)];
        let (pp, s, mm) = (dot(p, p), dot(p, m), dot(m, m));
        let n = [l[1].mul(pp).sub(l[0].mul(s)), l[1].mul(s).sub(l[0].mul(mm))];
        Face { l, p, m, n }
    }

    /// `L(T)`: t occurs once.
    fn numerator(&self, t: Iv) -> Iv {
        self.l[0].add(self.l[1].mul(t))
    }

    /// `|c(T)|²`, each component affine in t with t once.
    fn norm2(&self, t: Iv) -> Iv {
        let c = |k: usize| self.p[k].add(self.m[k].mul(t));
        c(0).sqr().add(c(1).sqr()).add(c(2).sqr())
    }

    /// The natural enclosure of `g(T) = L(T) / |c(T)|`; `None` when `|c|` may vanish on T (the
    /// face may be degenerate).
    fn natural(&self, t: Iv) -> Option<Iv> {
        let den = self.norm2(t).sqrt();
        (den.lo > 0.0).then(|| self.numerator(t).div(den))
    }

    /// The mean-value enclosure `g(m) + g'(T) (T − m)` at the midpoint m, with
    /// `g'(T) = N(T) / |c(T)|³`, intersected with the natural one (both contain g(T)); `None`
    /// when `|c|` may vanish on T.
    fn mean_value(&self, t: Iv) -> Option<Iv> {
        let natural = self.natural(t)?;
        let m = (0.5 * t.lo + 0.5 * t.hi).clamp(t.lo, t.hi);
        let q = self.norm2(t);
        let slope = self.n[0].add(self.n[1].mul(t)).div(q.mul(q.sqrt()));
        let mv = self.natural(Iv::pt(m))?.add(slope.mul(t.sub(Iv::pt(m))));
        let (lo, hi) = (natural.lo.max(mv.lo), natural.hi.min(mv.hi));
        // Both contain g(T), so they intersect; the fallback guards a NaN end.
        Some(if lo <= hi { Iv::new(lo, hi) } else { natural })
    }

    /// An enclosure of the signed distance `g` over the box `t`, `None` when the face may be
    /// degenerate there. Where `N` is proved of one sign on T, g is monotone and its range is
    /// the hull of its values at the two ends (point evaluations, tight to rounding). Where N
    /// may vanish but its slope `l1 S − l0 M` is proved nonzero, the one zero t* of N lies in
    /// the enclosure `−n0 / n1`, g is monotone on either side of t*, and the range is the hull
    /// of the two ends and g on (that enclosure ∩ T). Otherwise (N ≈ 0 on T: g nearly constant,
    /// a plateau of Q) the [mean-value](Face::mean_value) enclosure.
    fn signed(&self, t: Iv) -> Option<Iv> {
        // |c| > 0 on T first: everything below divides by it.
        if !self.norm2(t).pos() {
            return None;
        }
        let ends = self
            .natural(Iv::pt(t.lo))?
            .hull(self.natural(Iv::pt(t.hi))?);
        let slope = self.n[0].add(self.n[1].mul(t));
        if slope.pos() || slope.neg_strict() {
            return Some(ends);
        }
        if self.n[1].pos() || self.n[1].neg_strict() {
            let star = self.n[0].div(self.n[1]).neg();
            let (lo, hi) = (star.lo.max(t.lo), star.hi.min(t.hi));
            if lo > hi {
                // The zero of N is outside T: g is monotone on T.
                return Some(ends);
            }
            return Some(ends.hull(self.mean_value(Iv::new(lo, hi))?));
        }
        self.mean_value(t)
    }
}

/// `[cos α, sin α]` enclosed: exact for α = 0 (the one double whose cosine and sine are
/// doubles), else the libm values widened by two ulps ([`Iv::approx`]).
fn cos_sin(alpha: f64) -> [Iv; 2] {
    if alpha == 0.0 {
        [Iv::pt(1.0), Iv::pt(0.0)]
    } else {
        [Iv::approx(alpha.cos()), Iv::approx(alpha.sin())]
    }
}

/// Whether a double vector `h = (h0, h1, 0)` is proved to have `h · w ≥ 0` for the four
/// wrenches (only their forces count, so for every τ4): then the origin is not interior to
/// their convex hull, there is no force closure and Q = 0 (eq. (2)) on the whole edge range.
/// This is the "forces do not span" case (docs/method.md), where the faces through coincident
/// wrenches are flat and the face bound alone cannot reach 0. Candidates: the axes and each
/// force, and for each pair of forces `±(sin α_j − sin α_i, cos α_i − cos α_j)`, the
/// direction equidistant from the two (the bisector of the arc between the two extreme
/// forces of a half-plane: for two nearly opposite forces it is nearly perpendicular to both
/// and its small component is what decides, so it is computed from the differences, not
/// from an angle).
fn half_plane(forces: &[[Iv; 2]; 4]) -> bool {
    let approx = forces.map(|f| [0.5 * f[0].lo + 0.5 * f[0].hi, 0.5 * f[1].lo + 0.5 * f[1].hi]);
    let mut candidates = vec![[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]];
    candidates.extend(approx);
    for i in 0..4 {
        for j in i + 1..4 {
            let h = [approx[j][1] - approx[i][1], approx[i][0] - approx[j][0]];
            candidates.extend([h, [-h[0], -h[1]]]);
        }
    }
    // `h_k · f_k` with the exact cases kept exact (0 · x = 0, ±1 · x = ±x), so that a force
    // at α = 0 ((1, 0) exactly) meets the axis h = (0, 1) with 0, not with [−ulp, ulp].
    let term = |h: f64, f: Iv| -> Option<Iv> {
        if h == 0.0 {
            None
        } else if h == 1.0 {
            Some(f)
        } else if h == -1.0 {
            Some(f.neg())
        } else {
            Some(Iv::pt(h).mul(f))
        }
    };
    candidates.iter().any(|h| {
        h.iter().all(|x| x.is_finite())
            && h != &[0.0, 0.0]
            && forces.iter().all(|f| {
                let d = match (term(h[0], f[0]), term(h[1], f[1])) {
                    (Some(x), Some(y)) => x.add(y),
                    (Some(x), None) | (None, Some(x)) => x,
                    (None, None) => Iv::pt(0.0),
                };
                d.lo >= 0.0
            })
    })
}

struct Setup {
    /// The four forces lie in a closed half-plane (proved): Q = 0 for every τ4.
    half_plane: bool,
    fixed: [V; 3],
    f4: [Iv; 2],
    /// The faces through w4 and (w1, w2), (w1, w3), (w2, w3).
    faces: [Face; 3],
    /// The fixed face's distance and β4 = −det(w1, w2, w3) (independent of τ4).
    d0: Iv,
    beta4: Iv,
}

impl Setup {
    fn new(p: &FourthFinger) -> Setup {
        let fixed = p.fixed.map(|w| {
            let [c, s] = cos_sin(w.alpha);
            [c, s, Iv::pt(w.tau)]
        });
        let d0 = face_distance(fixed[0], fixed[1], fixed[2]);
        let beta4 = dot(fixed[0], cross(fixed[1], fixed[2])).neg();
        let f4 = cos_sin(p.alpha);
        let [a, b, c] = fixed;
        let forces = [[a[0], a[1]], [b[0], b[1]], [c[0], c[1]], f4];
        Setup {
            half_plane: half_plane(&forces),
            fixed,
            f4,
            faces: [
                Face::new(a, b, f4),
                Face::new(a, c, f4),
                Face::new(b, c, f4),
            ],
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

    /// An enclosure `[lo, hi]` of Q over the box `t` from the [`Face`] forms: `hi = U(T)`, the
    /// smallest upper end of the four face distances (0 when force closure is refuted on all
    /// of T); `lo` the smallest lower end when force closure is proven on all of T, else 0.
    fn enclosure(&self, t: Iv) -> [f64; 2] {
        if self.half_plane {
            return [0.0, 0.0];
        }
        let [ab, ac, bc] = &self.faces;
        let beta = [
            bc.numerator(t),
            ac.numerator(t).neg(),
            ab.numerator(t),
            self.beta4,
        ];
        let closed = match closure(&beta) {
            Some(false) => return [0.0, 0.0],
            c => c == Some(true),
        };
        let dist = self
            .faces
            .iter()
            .map(|f| f.signed(t).map_or(Iv::new(0.0, f64::INFINITY), Iv::abs));
        let (lo, hi) = dist.fold((self.d0.lo, self.d0.hi), |(lo, hi), d| {
            (lo.min(d.lo), hi.min(d.hi))
        });
        [if closed { lo } else { 0.0 }, hi]
    }

    /// `U(T)`: an upper bound of Q over the box.
    fn upper(&self, t: Iv) -> f64 {
        self.enclosure(t)[1]
    }
}

/// Proves (or fails to prove, saying so) that no τ4 in the problem's edge range has a quality
/// above the one reported at `tau` by more than ε ([`Verification::eps`]); see the module
/// documentation for the theorem. `quality` is the reported Q (it sets ε).
///
/// # Performance
/// Tens of boxes on typical problems (a bisection to ε around a crossing of two faces), each a
/// few hundred floating-point operations; at most [`MAX_BOXES`].
#[must_use]
pub fn verify(problem: &FourthFinger, tau: Option<f64>, quality: f64) -> Verification {
    verify_pieces(problem, &[], tau, quality)
}

/// [`verify`] over a feasible set made of several pieces of the edge (the fourth finger's
/// torques that keep the separation from the fixed contacts, `Prepared::pieces`): the claim
/// holds only if it holds on every piece, so a solver that chose the wrong piece is refuted,
/// not verified on the piece it chose. The pieces share one box budget; `tau_in_range` says
/// whether some piece holds τ4. With no piece, the problem's own edge range is verified.
#[must_use]
pub fn verify_pieces(
    problem: &FourthFinger,
    pieces: &[Interval],
    tau: Option<f64>,
    quality: f64,
) -> Verification {
    let ranges = if pieces.is_empty() {
        std::slice::from_ref(&problem.edge_range)
    } else {
        pieces
    };
    let s = Setup::new(problem);
    let scale = torque_scale(problem.fixed.iter().map(|w| w.tau));
    let eps = (VERIFY_REL * quality).max(force_closure_eps(scale));
    let q_enclosure = match tau {
        // Q = 0 for every τ4 (the forces lie in a half-plane).
        Some(_) if s.half_plane => [0.0, 0.0],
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
    let tau_in_range = tau.map(|t| ranges.iter().any(|r| r.contains(t)));
    if !ranges.iter().all(Interval::is_bounded) {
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
    let mut stack: Vec<(f64, f64)> = ranges.iter().rev().map(|r| (r.min, r.max)).collect();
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
    // The boxes are closed and share their ends, so together they cover the ranges exactly.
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

    /// A seeded problem of one of four families ([`crate::testing::fourth_finger`]).
    fn draw(rng: &mut Rng, family: usize) -> Option<FourthFinger> {
        crate::testing::fourth_finger(rng, [Some(1e-6), Some(1.0), Some(1e6), None][family.min(3)])
    }

    /// The box enclosure `[lo, hi]` of [`Setup::enclosure`] (the [`Face`] forms and the
    /// half-plane certificate) contains the float Q of `crate::quality` at 9 points of every
    /// box (ends included), on boxes of R_edge split 1 to 64 ways and on boxes of widths 1e-3
    /// to 1e-12 of R_edge around the solver's optimum, for seeded random problems at scales
    /// 1e-6, 1 and 1e6 and degenerate ones. The float Q is within `1e-9 Q + 64 ε |w|` of the
    /// true one, and reads as 0 below the force-closure threshold. On the small boxes around a
    /// proven optimum the enclosure is tight: hi within `1e-6 Q + 1e-12 |w|` of the largest
    /// sampled Q (at torques of 1e6 the rounding of `L(τ4)`, terms of 1e12 cancelling to ~10,
    /// is of that order).
    #[test]
    fn box_enclosure_contains_the_sampled_quality() {
        let per_family = if cfg!(debug_assertions) { 25 } else { 250 };
        let mut rng = Rng::new(1313);
        let (mut boxes, mut closed, mut tight) = (0, 0, 0);
        for family in 0..4 {
            for _ in 0..per_family {
                let Some(p) = draw(&mut rng, family) else {
                    continue;
                };
                let s = Setup::new(&p);
                let r = p.edge_range;
                let q_at = |t: f64| {
                    crate::quality(&[p.fixed[0], p.fixed[1], p.fixed[2], Wrench::new(p.alpha, t)])
                        .quality
                };
                let size = p
                    .fixed
                    .iter()
                    .map(|w| w.tau.abs())
                    .fold(r.min.abs().max(r.max.abs()), f64::max)
                    .max(1.0);
                let fc = force_closure_eps(torque_scale(p.fixed.iter().map(|w| w.tau)));
                let mut check = |lo: f64, hi: f64| {
                    let [q_lo, q_hi] = s.enclosure(Iv::new(lo, hi));
                    assert!(q_lo <= q_hi, "{p:?} [{lo}, {hi}]: [{q_lo}, {q_hi}]");
                    boxes += 1;
                    if q_lo > 0.0 {
                        closed += 1;
                    }
                    let mut q_max: f64 = 0.0;
                    for k in 0..=8 {
                        let t = if k == 8 {
                            hi
                        } else {
                            (lo + (hi - lo) * f64::from(k) / 8.0).clamp(lo, hi)
                        };
                        let q = q_at(t);
                        q_max = q_max.max(q);
                        let tol = 1e-9 * q + 64.0 * f64::EPSILON * size;
                        assert!(
                            q <= q_hi + tol && q >= q_lo - tol - fc,
                            "{p:?}: Q({t}) = {q} ∉ [{q_lo}, {q_hi}] on [{lo}, {hi}]"
                        );
                    }
                    [q_lo, q_hi, q_max]
                };
                for k in [1, 2, 4, 16, 64] {
                    for i in 0..k {
                        let f = |j: usize| r.min + (r.max - r.min) * j as f64 / k as f64;
                        let hi = if i + 1 == k { r.max } else { f(i + 1) };
                        check(f(i), hi);
                    }
                }
                let sol = solve(&p);
                let Some(t) = sol.tau() else { continue };
                for w in [1e-3, 1e-6, 1e-9, 1e-12] {
                    let half = 0.5 * w * (r.max - r.min);
                    let (lo, hi) = ((t - half).max(r.min), (t + half).min(r.max));
                    let [q_lo, q_hi, q_max] = check(lo, hi);
                    if w <= 1e-9 && q_lo > 0.0 {
                        assert!(
                            q_hi <= q_max * (1.0 + 1e-6) + 1e-12 * size,
                            "{p:?}: {q_hi} on [{lo}, {hi}], sampled up to {q_max}"
                        );
                        tight += 1;
                    }
                }
            }
        }
        assert!(
            boxes > 100 * per_family && closed > 10 * per_family && tight > per_family,
            "{boxes} {closed} {tight}"
        );
    }

    /// Over several pieces the claim must hold on each: with the edge range cut in two and
    /// the optimum of the worse half reported, `verify_pieces` refutes it (a better τ4 in the
    /// other half) while `verify` on the reported half alone would verify it; the optimum of
    /// the better half verifies over both.
    #[test]
    fn pieces_are_all_verified_and_a_wrong_piece_is_refuted() {
        let mut rng = Rng::new(4242);
        let (mut refuted, mut ok) = (0, 0);
        for _ in 0..400 {
            let Some(p) = draw(&mut rng, 1) else { continue };
            let r = p.edge_range;
            let mid = 0.5 * (r.min + r.max);
            let halves = [Interval::new(r.min, mid), Interval::new(mid, r.max)];
            let sols = halves.map(|h| solve(&FourthFinger { edge_range: h, ..p }));
            let (qa, qb) = (sols[0].quality(), sols[1].quality());
            let (worse, best) = if qa < qb { (0, 1) } else { (1, 0) };
            let (qw, qs) = (sols[worse].quality(), sols[best].quality());
            let good = verify_pieces(&p, &halves, sols[best].tau(), qs);
            if good.verified {
                ok += 1;
            }
            if qs > qw * (1.0 + 1e-3) + 1e-6 && qw > 0.0 {
                let wrong = verify_pieces(&p, &halves, sols[worse].tau(), qw);
                assert!(!wrong.verified, "{p:?}: the worse half's optimum verified");
                assert!(wrong.upper_bound >= qs - 1e-9);
                let alone = verify(
                    &FourthFinger {
                        edge_range: halves[worse],
                        ..p
                    },
                    sols[worse].tau(),
                    qw,
                );
                if alone.verified {
                    refuted += 1;
                }
            }
        }
        assert!(ok > 200 && refuted > 20, "{ok} {refuted}");
    }
}
