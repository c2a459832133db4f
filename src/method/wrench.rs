//! Wrench space (paper §II-A, eqs. (1)–(11)).
//!
//! A frictionless finger pushing with a unit force of direction α produces the wrench
//! `w = (cos α, sin α, τ)` (paper: cylindrical coordinates of w_i), where τ is its torque about
//! the centre of mass divided by λ. Four wrenches span the polytope `P_f = conv{w_i}` of eq. (1),
//! and the Ferrari–Canny quality (eq. (2)) is the smallest distance from the origin to a face of
//! `P_f`.
//!
//! The distance from the origin to the plane through `w1, w2, w3` as a function of the torque τ3
//! of the third wrench is eq. (3),
//!
//! ```text
//! D(τ3) = (k1 + k2 τ3) / sqrt((k3 + k4 τ3)² + (k5 + k6 τ3)² + k7²)
//! ```
//!
//! with the constants of eqs. (4)–(10) (the OCR of the paper garbles them; the reading used here
//! is derived in `docs/method.md` and checked in this module's tests against the direct
//! plane-distance formula):
//!
//! | paper | code |
//! |---|---|
//! | k1 = sin(α3−α2)τ1 + sin(α1−α3)τ2 | `k[0]` |
//! | k2 = sin(α2−α1) | `k[1]` |
//! | k3 = (sin α3 − sin α2)τ1 + (sin α1 − sin α3)τ2 | `k[2]` |
//! | k4 = sin α2 − sin α1 | `k[3]` |
//! | k5 = (cos α3 − cos α2)τ1 + (cos α1 − cos α3)τ2 | `k[4]` |
//! | k6 = cos α2 − cos α1 | `k[5]` |
//! | k7 = sin(α2−α1) + sin(α3−α2) + sin(α1−α3) | `k[6]` |
//! | L (property 3) | [`FaceDistance::limit`] |
//! | M, τ_M (eq. (11)) | [`FaceDistance::stationary`] |
//!
//! The numerator `k1 + k2 τ3` is the determinant `det(w1, w2, w3)` and the denominator is the
//! norm of the face normal `(w2 − w1) × (w3 − w1)`, so D is a *signed* distance; the crate
//! multiplies it by an orientation sign so that it is positive when the origin is on the inner
//! side of the face (see [`FaceDistance::new`]).

use crate::math::{cross3, det3, norm3, sub3};
use crate::roots::{Roots, real_roots_in};

/// A frictionless contact in wrench space: a unit force of direction `alpha` (radians) with
/// normalised torque `tau` (torque divided by λ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wrench {
    /// Direction of the (inward) force, radians.
    pub alpha: f64,
    /// Torque of the unit force about the centre of mass, divided by λ.
    pub tau: f64,
}

impl Wrench {
    /// A wrench from its force direction and normalised torque.
    pub fn new(alpha: f64, tau: f64) -> Self {
        Wrench { alpha, tau }
    }

    /// The wrench of a frictionless contact from a wrench vector `(f_x, f_y, τ)` of any type
    /// that converts into `[f64; 3]` (nalgebra's `Vector3<f64>`, glam's `DVec3`, an array):
    /// α = atan2(f_y, f_x); τ is taken as given, for the force normalised to unit length
    /// (τ / |f|), as every wrench here has a unit force. `None` for a zero or non-finite force.
    pub fn from_vector(v: impl Into<[f64; 3]>) -> Option<Self> {
        let [fx, fy, tau] = v.into();
        let len = fx.hypot(fy);
        (len > 0.0 && len.is_finite() && tau.is_finite())
            .then(|| Wrench::new(crate::math::wrap_angle(fy.atan2(fx)), tau / len))
    }

    /// The unit force `(cos α, sin α)`.
    #[inline]
    pub fn force(&self) -> [f64; 2] {
        [self.alpha.cos(), self.alpha.sin()]
    }

    /// The wrench as a point of R³: `(cos α, sin α, τ)`.
    #[inline]
    pub fn vector(&self) -> [f64; 3] {
        [self.alpha.cos(), self.alpha.sin(), self.tau]
    }
}

/// Beyond this |τ|, [`FaceDistance::eval`] divides through by τ to avoid overflow.
pub const BIG_TAU: f64 = 1e100;

/// Signed distance from the origin to the plane through two fixed wrenches and a third whose
/// torque τ varies (eq. (3)), oriented so that positive means "origin on the inner side".
///
/// Stored as the numerator `n(τ) = a + b τ` and the squared-norm quadratic
/// `q(τ) = q0 + q1 τ + q2 τ²` of the face normal, with `D(τ) = n(τ) / sqrt(q(τ))`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceDistance {
    /// The paper's k1…k7 (eqs. (4)–(10)), already multiplied by the orientation sign where they
    /// enter the numerator (k1, k2).
    pub k: [f64; 7],
}

impl FaceDistance {
    /// The face through `w1`, `w2` and a third wrench of direction `alpha3` and free torque,
    /// with the sign `sign` (±1) applied to the numerator (eq. (3) gives the distance up to sign:
    /// "the sign of k1 and k2 must be taken together").
    pub fn new(w1: Wrench, w2: Wrench, alpha3: f64, sign: f64) -> Self {
        Self::from_forces(
            w1.force(),
            w1.tau,
            w2.force(),
            w2.tau,
            [alpha3.cos(), alpha3.sin()],
            sign,
        )
    }

    /// As [`FaceDistance::new`], from the unit forces `f_i = (cos α_i, sin α_i)` (no
    /// trigonometry: `sin(α_b − α_a) = f_a × f_b`).
    #[inline]
    pub fn from_forces(
        f1: [f64; 2],
        t1: f64,
        f2: [f64; 2],
        t2: f64,
        f3: [f64; 2],
        sign: f64,
    ) -> Self {
        let [c1, s1] = f1;
        let [c2, s2] = f2;
        let [c3, s3] = f3;
        let s32 = c2 * s3 - s2 * c3; // sin(α3 − α2)
        let s13 = c3 * s1 - s3 * c1; // sin(α1 − α3)
        let s21 = c1 * s2 - s1 * c2; // sin(α2 − α1)
        let k1 = s32 * t1 + s13 * t2;
        let k2 = s21;
        let k3 = (s3 - s2) * t1 + (s1 - s3) * t2;
        let k4 = s2 - s1;
        let k5 = (c3 - c2) * t1 + (c1 - c3) * t2;
        let k6 = c2 - c1;
        let k7 = s21 + s32 + s13;
        FaceDistance {
            k: [sign * k1, sign * k2, k3, k4, k5, k6, k7],
        }
    }

    /// Numerator coefficients `[a, b]` of `a + b τ` (signed determinant).
    #[inline]
    pub fn numerator(&self) -> [f64; 2] {
        [self.k[0], self.k[1]]
    }

    /// Coefficients `[q0, q1, q2]` of the squared norm of the face normal,
    /// `(k3 + k4 τ)² + (k5 + k6 τ)² + k7²`.
    #[inline]
    pub fn norm_sq(&self) -> [f64; 3] {
        let k = &self.k;
        [
            k[2] * k[2] + k[4] * k[4] + k[6] * k[6],
            2.0 * (k[2] * k[3] + k[4] * k[5]),
            k[3] * k[3] + k[5] * k[5],
        ]
    }

    /// D(τ) of eq. (3). Where the face degenerates (normal of zero length) it returns 0: the
    /// origin is then on the boundary of the (flat) polytope.
    /// For |τ| beyond [`BIG_TAU`] the quotient is evaluated divided through by |τ|, so that the
    /// squares cannot overflow (D tends to ±L there).
    #[inline]
    pub fn eval(&self, tau: f64) -> f64 {
        let k = &self.k;
        if tau.abs() > BIG_TAU {
            let r = 1.0 / tau;
            let s = tau.signum();
            let num = s * (k[0] * r + k[1]);
            let u = k[2] * r + k[3];
            let v = k[4] * r + k[5];
            let w = k[6] * r;
            let den = (u * u + v * v + w * w).sqrt();
            return if den > 0.0 { num / den } else { 0.0 };
        }
        let num = k[0] + k[1] * tau;
        let u = k[2] + k[3] * tau;
        let v = k[4] + k[5] * tau;
        let den = (u * u + v * v + k[6] * k[6]).sqrt();
        if den > 0.0 { num / den } else { 0.0 }
    }

    /// L of property 3: the limit of D(τ) as τ → +∞ (the limit at −∞ is −L). By Proposition 1 it
    /// is the distance from the origin to the line through the two fixed forces. `None` when the
    /// two fixed forces are parallel (then D does not depend on τ at all).
    pub fn limit(&self) -> Option<f64> {
        let q2 = self.norm_sq()[2];
        if q2 > 0.0 {
            Some(self.k[1] / q2.sqrt())
        } else {
            None
        }
    }

    /// τ_M of eq. (11): the single stationary point of D (its maximum M = D(τ_M) when D rises
    /// above its limit L, otherwise a minimum). `None` when D has no stationary point.
    ///
    /// With `n = a + bτ` and `q = q0 + q1 τ + q2 τ²`, `D' = 0` reduces to the *linear* equation
    /// `(b q1/2 − a q2) τ + (b q0 − a q1/2) = 0`, which is eq. (11).
    pub fn stationary(&self) -> Option<f64> {
        let [a, b] = self.numerator();
        let [q0, q1, q2] = self.norm_sq();
        let num = b * q0 - a * q1 * 0.5;
        let den = a * q2 - b * q1 * 0.5;
        let t = num / den;
        if den != 0.0 && t.is_finite() {
            Some(t)
        } else {
            None
        }
    }

    /// Coefficients (ascending) of the quartic whose real roots contain every τ with
    /// `D_self(τ) = D_other(τ)` (eqs. (20)–(22), (24)–(25) after squaring):
    /// `n_s² q_o − n_o² q_s = 0`. Roots where the two numerators have opposite signs are
    /// spurious (they solve `D_s = −D_o`); callers evaluate candidates exactly.
    pub fn crossing_poly(&self, other: &FaceDistance) -> [f64; 5] {
        let ns = sq_lin(self.numerator());
        let no = sq_lin(other.numerator());
        let qs = self.norm_sq();
        let qo = other.norm_sq();
        let a = mul_quad(ns, qo);
        let b = mul_quad(no, qs);
        [
            a[0] - b[0],
            a[1] - b[1],
            a[2] - b[2],
            a[3] - b[3],
            a[4] - b[4],
        ]
    }

    /// The torque scale of this face: the size of the fixed fingers' torques as they enter
    /// k1, k3, k5, relative to the force terms k2, k4, k6, k7 (which are O(1): unit forces).
    /// A power of two (so that dividing by it is exact), within a factor 4 of that ratio; 1
    /// when the face has no force terms.
    pub fn torque_scale(&self) -> f64 {
        let k = &self.k;
        let t = k[0].abs().max(k[2].abs()).max(k[4].abs());
        let f = k[1].abs().max(k[3].abs()).max(k[5].abs()).max(k[6].abs());
        // The ratio of the two powers of two, by exponent arithmetic (no division).
        match (exponent(t), exponent(f)) {
            (Some(et), Some(ef)) => pow2((et - ef).clamp(-1000, 1000)),
            (Some(et), None) => pow2(et.clamp(-1000, 1000)),
            _ => 1.0,
        }
    }

    /// The same distance as a function of `s = τ / t`: `D̃(s) = D(t s)`, exactly when `t` is a
    /// power of two. Dividing numerator and denominator of eq. (3) by `t` divides k1, k3, k5
    /// and k7 by `t` and leaves k2, k4, k6 as they are.
    pub fn scaled(&self, t: f64) -> FaceDistance {
        let k = &self.k;
        let r = 1.0 / t; // exact for a power of two
        FaceDistance {
            k: [k[0] * r, k[1], k[2] * r, k[3], k[4] * r, k[5], k[6] * r],
        }
    }

    /// Every τ in `[lo, hi]` where `D_self(τ) = D_other(τ) > 0`: the real roots of
    /// [`Self::crossing_poly`] (spurious ones, where the numerators have opposite signs, are
    /// dropped), each refined on the un-squared difference `D_self − D_other`, which is better
    /// conditioned than the squared quartic when Q is small.
    ///
    /// # Scale
    /// The quartic is solved in the variable `s = τ / T`, with `T` (a power of two) the larger
    /// of the two faces' [`Self::torque_scale`] and the finite ends of `[lo, hi]`. In τ its
    /// coefficients grow like `T^(4−i)` (c0 ~ T⁴, c4 ~ 1), so at torques in the thousands
    /// the leading one looks negligible next to c0 although the roots lie at |τ| ~ T; in `s`
    /// they are balanced, and the answer is the same at every scale of the torques.
    pub fn crossings(&self, other: &FaceDistance, lo: f64, hi: f64) -> Roots {
        let t = crossing_scale(&[self.torque_scale(), other.torque_scale()], lo, hi);
        self.crossings_in_scale(other, &self.scaled(t), &other.scaled(t), t, lo, hi)
    }

    /// [`Self::crossings`] with the scale `t` (a power of two, see [`crossing_scale`]) and the
    /// two faces already scaled by it (`scaled_self = self.scaled(t)`, likewise for `other`):
    /// for a caller that solves several pairs of the same faces.
    pub fn crossings_in_scale(
        &self,
        other: &FaceDistance,
        scaled_self: &FaceDistance,
        scaled_other: &FaceDistance,
        t: f64,
        lo: f64,
        hi: f64,
    ) -> Roots {
        let p = scaled_self.crossing_poly(scaled_other);
        let r = 1.0 / t;
        let mut out = Roots::default();
        for s in real_roots_in(&p, lo * r, hi * r).iter() {
            let x = (s * t).clamp(lo, hi);
            let x = self.polish_crossing(other, x, lo, hi, t);
            let (da, db) = (self.eval(x), other.eval(x));
            if da >= 0.0 && db >= 0.0 {
                out.push(x);
            }
        }
        out
    }

    /// D(τ) and a bound on its rounding error: a few ulps of the numerator's terms
    /// `|k1| + |k2 τ|` over the denominator, plus a few ulps of D.
    #[inline]
    fn eval_with_noise(&self, tau: f64) -> (f64, f64) {
        let k = &self.k;
        let num = k[0] + k[1] * tau;
        let u = k[2] + k[3] * tau;
        let v = k[4] + k[5] * tau;
        let den = (u * u + v * v + k[6] * k[6]).sqrt();
        if den > 0.0 && den.is_finite() {
            let d = num / den;
            let noise = 4.0 * f64::EPSILON * ((k[0].abs() + (k[1] * tau).abs()) / den + d.abs());
            (d, noise)
        } else {
            (self.eval(tau), 0.0)
        }
    }

    /// A few secant steps on `D_self − D_other` from `t`, kept only while they reduce the
    /// difference and stay in `[lo, hi]`; `scale` is the torque scale of the problem (the first
    /// step is `1e-7 (|t| + scale)`, relative to it). Nothing is done when the difference is
    /// already within the rounding error of the two distances (relative to their terms, so the
    /// same at every scale).
    fn polish_crossing(&self, other: &FaceDistance, t: f64, lo: f64, hi: f64, scale: f64) -> f64 {
        let d = |x: f64| self.eval(x) - other.eval(x);
        let (ds, ns) = self.eval_with_noise(t);
        let (dn, no) = other.eval_with_noise(t);
        let d0 = ds - dn;
        if d0.abs() <= ns + no {
            return t;
        }
        let (mut x0, mut d0) = (t, d0);
        let mut x1 = t + 1e-7 * (scale + t.abs());
        let mut d1 = d(x1);
        let (mut best, mut best_d) = (t, d0.abs());
        for _ in 0..4 {
            if d1 == d0 || best_d == 0.0 {
                break;
            }
            let x2 = x1 - d1 * (x1 - x0) / (d1 - d0);
            if !x2.is_finite() || x2 < lo || x2 > hi {
                break;
            }
            let d2 = d(x2);
            if d2.abs() < best_d {
                best = x2;
                best_d = d2.abs();
            } else {
                break;
            }
            (x0, d0, x1, d1) = (x1, d1, x2, d2);
        }
        best
    }

    /// Every τ in `[lo, hi]` where `D(τ) = d` (a constant: the fixed face, or a plateau's
    /// level), solved in `s = τ / T` as [`Self::crossings`] is.
    pub fn level_crossings(&self, d: f64, lo: f64, hi: f64) -> Roots {
        let t = crossing_scale(&[self.torque_scale()], lo, hi);
        let p = self.scaled(t).level_poly(d);
        let r = 1.0 / t;
        let mut out = Roots::default();
        for s in real_roots_in(&p, lo * r, hi * r).iter() {
            out.push((s * t).clamp(lo, hi));
        }
        out
    }

    /// Coefficients of the quadratic whose roots contain every τ with `D(τ) = d` for a constant
    /// `d` (used for the fixed face and for plateaus): `n² − d² q = 0`.
    pub fn level_poly(&self, d: f64) -> [f64; 3] {
        let n = sq_lin(self.numerator());
        let q = self.norm_sq();
        let d2 = d * d;
        [n[0] - d2 * q[0], n[1] - d2 * q[1], n[2] - d2 * q[2]]
    }
}

/// The binary exponent of a positive normal `x` (`x ∈ [2^e, 2^(e+1))`), `None` for 0,
/// subnormals, infinities and NaN.
#[inline]
fn exponent(x: f64) -> Option<i32> {
    if x.is_finite() && x >= f64::MIN_POSITIVE {
        Some(((x.to_bits() >> 52) & 0x7ff) as i32 - 1023)
    } else {
        None
    }
}

/// `2^e` for `e` in the normal range.
#[inline]
fn pow2(e: i32) -> f64 {
    f64::from_bits(((e + 1023) as u64) << 52)
}

/// The torque scale in which crossing quartics are solved (see [`FaceDistance::crossings`]):
/// the power of two at or below the largest of the faces' torque scales and the finite ends of
/// `[lo, hi]`; 1 when all are 0.
pub fn crossing_scale(face_scales: &[f64], lo: f64, hi: f64) -> f64 {
    let finite_abs = |x: f64| if x.is_finite() { x.abs() } else { 0.0 };
    let m = face_scales
        .iter()
        .fold(finite_abs(lo).max(finite_abs(hi)), |m, &x| m.max(x));
    match exponent(m) {
        Some(e) => pow2(e.clamp(-1000, 1000)),
        None => 1.0,
    }
}

/// `(a + b x)²` as ascending coefficients.
fn sq_lin([a, b]: [f64; 2]) -> [f64; 3] {
    [a * a, 2.0 * a * b, b * b]
}

/// Product of two quadratics, ascending coefficients.
fn mul_quad(p: [f64; 3], q: [f64; 3]) -> [f64; 5] {
    [
        p[0] * q[0],
        p[0] * q[1] + p[1] * q[0],
        p[0] * q[2] + p[1] * q[1] + p[2] * q[0],
        p[1] * q[2] + p[2] * q[1],
        p[2] * q[2],
    ]
}

/// Distance from the origin to the plane through three points of R³, `|det(a, b, c)| / |n|`
/// with `n = (b − a) × (c − a)` — the direct formula that eq. (3) rewrites; used for the fixed
/// face w1 w2 w3. 0 for a degenerate (collinear) triple.
pub fn origin_plane_distance(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    let n = cross3(sub3(b, a), sub3(c, a));
    let len = norm3(n);
    if len == 0.0 {
        return 0.0;
    }
    det3(a, b, c).abs() / len
}

/// `det(w1, w2, w3)` of three wrenches: the numerator of eq. (3) for the plane through them.
#[inline]
pub fn det_wrenches(w1: Wrench, w2: Wrench, w3: Wrench) -> f64 {
    det3(w1.vector(), w2.vector(), w3.vector())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::Rng;

    /// The reading of k1…k7 reproduces the direct distance |det| / |normal| (eq. (3)).
    #[test]
    fn k_constants_match_direct_plane_distance() {
        let mut s = Rng::new(7);
        for _ in 0..10_000 {
            let w1 = Wrench::new(s.unit() * 6.3, s.unit() * 4.0 - 2.0);
            let w2 = Wrench::new(s.unit() * 6.3, s.unit() * 4.0 - 2.0);
            let a3 = s.unit() * 6.3;
            let t3 = s.unit() * 10.0 - 5.0;
            let w3 = Wrench::new(a3, t3);
            let d = FaceDistance::new(w1, w2, a3, 1.0);
            let n = cross3(
                sub3(w2.vector(), w1.vector()),
                sub3(w3.vector(), w1.vector()),
            );
            let direct = det_wrenches(w1, w2, w3) / norm3(n);
            assert!((d.eval(t3) - direct).abs() <= 1e-12 * (1.0 + direct.abs()));
        }
    }

    /// Property 3 / Proposition 1: D tends to the distance from the origin to the line through
    /// the two fixed forces.
    #[test]
    fn limit_is_distance_to_force_line() {
        let w1 = Wrench::new(0.3, 0.7);
        let w2 = Wrench::new(2.1, -0.4);
        let d = FaceDistance::new(w1, w2, 4.0, 1.0);
        let l = d.limit().unwrap();
        let chord = ((2.1f64 - 0.3) / 2.0).cos().abs();
        assert!((l.abs() - chord).abs() < 1e-12);
        assert!((d.eval(1e9) - l).abs() < 1e-6);
        assert!((d.eval(-1e9) + l).abs() < 1e-6);
    }

    /// Eq. (11): the stationary point is an extremum of D — at every step h from 1e-3 down to
    /// 1e-7 (relative), D(τ_M) is at or beyond both neighbours D(τ_M ± h). (A central difference
    /// does not resolve faces whose k7 is tiny: D then has a sharp minimum of width ~k7.)
    #[test]
    fn stationary_point_is_an_extremum() {
        let mut s = Rng::new(11);
        let mut checked = 0;
        for _ in 0..1000 {
            let w1 = Wrench::new(s.unit() * 6.3, s.unit() * 4.0 - 2.0);
            let w2 = Wrench::new(s.unit() * 6.3, s.unit() * 4.0 - 2.0);
            let d = FaceDistance::new(w1, w2, s.unit() * 6.3, 1.0);
            let Some(t) = d.stationary() else { continue };
            if t.abs() > 1e4 {
                continue;
            }
            let m = d.eval(t);
            let noise = 1e-14 * (1.0 + m.abs());
            for e in [1e-3, 1e-4, 1e-5, 1e-6, 1e-7] {
                let h = e * (1.0 + t.abs());
                let (l, r) = (d.eval(t - h), d.eval(t + h));
                let is_max = m >= l - noise && m >= r - noise;
                let is_min = m <= l + noise && m <= r + noise;
                assert!(
                    is_max || is_min,
                    "τ_M = {t} is no extremum at h = {h}: {l} {m} {r} ({w1:?} {w2:?} {d:?})"
                );
            }
            checked += 1;
        }
        assert!(checked > 500, "{checked}");
    }

    #[test]
    fn crossing_poly_vanishes_at_crossings() {
        let d1 = FaceDistance::new(Wrench::new(0.0, 0.2), Wrench::new(2.0, -0.5), 4.1, 1.0);
        let d2 = FaceDistance::new(Wrench::new(1.0, 0.4), Wrench::new(2.0, -0.5), 4.1, -1.0);
        let p = d1.crossing_poly(&d2);
        for t in [-3.0, -1.0, 0.5, 2.0] {
            let lhs = crate::roots::eval(&p, t);
            let direct = {
                let n1 = d1.k[0] + d1.k[1] * t;
                let n2 = d2.k[0] + d2.k[1] * t;
                n1 * n1 * crate::roots::eval(&d2.norm_sq(), t)
                    - n2 * n2 * crate::roots::eval(&d1.norm_sq(), t)
            };
            assert!((lhs - direct).abs() < 1e-9 * (1.0 + direct.abs()));
        }
    }

    /// Huge torques (a 1e300-long edge range) do not overflow to NaN.
    #[test]
    fn eval_at_huge_tau_tends_to_limit() {
        let d = FaceDistance::new(Wrench::new(0.3, 0.7), Wrench::new(2.1, -0.4), 4.0, 1.0);
        let l = d.limit().unwrap();
        assert!((d.eval(1e300) - l).abs() < 1e-12);
        assert!((d.eval(-1e300) + l).abs() < 1e-12);
    }

    #[test]
    fn origin_plane_distance_of_unit_simplex() {
        let (a, b, c) = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
        assert!((origin_plane_distance(a, b, c) - 1.0 / 3f64.sqrt()).abs() < 1e-15);
        assert_eq!(origin_plane_distance(a, a, c), 0.0);
    }
}
