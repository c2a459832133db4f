//! Real roots of polynomials of degree ≤ 4 on an interval, without heap allocation.
//!
//! # Algorithm: isolation by derivatives, closed forms at the bottom
//!
//! The real roots of `p'` split `[lo, hi]` into pieces on which `p` is monotone. A monotone
//! piece holds at most one root, and holds one exactly when `p` changes sign between its ends;
//! it is then found by safeguarded Halley–bisection in that bracket (see `Halley`: at most
//! `MAX_ITER` = 100 steps, stopping when the predicted error is at rounding level or the
//! bracket is two adjacent floats; the bisection works on bit patterns when the bracket spans
//! orders of magnitude, so at most 64 of its steps exhaust any bracket). Sign changes of the
//! rounded polynomial are never missed, and every simple root is polished to a few ulps.
//!
//! * Degree 1: `-c0/c1`. Degree 2: the cancellation-free closed form (`q = -(b + sgn(b)√Δ)/2`,
//!   roots `q/a`, `c/q`), with the tangency rule below at the vertex `-b/2a`.
//! * Degree 3: critical points from the quadratic `p'`; the first root found is deflated and
//!   the resulting quadratic gives starting points that converge at once for the others.
//! * Degree 4: the critical points are the roots of the cubic `p'`. The real root of largest
//!   magnitude comes from the closed form (trigonometric / Cardano) and Newton, the other two
//!   from deflating it (the closed form's own other roots can merge a pair of close critical
//!   points when cancellation spoils the discriminant). If the polished root fails its residual
//!   check, the critical points are found iteratively instead (as for a cubic). Brackets of the
//!   quartic are then solved two at a time, interleaved (the iteration is latency-bound).
//! * Finite intervals, degrees 3 and 4: a Taylor test at the midpoint first decides, with a
//!   margin for rounding, "no root in `[lo, hi]`" or "`p` monotone on it" (then one bracketed
//!   solve and no critical points) — the common cases for narrow intervals.
//!
//! Cost (release, 2.5 GHz-class shared EPYC VM): linear ≈ 30 ns, quadratic ≈ 60 ns, quartic
//! 130–250 ns on a narrow interval, 400–600 ns for three or four real roots on a wide one.
//!
//! **Tangencies and multiple roots.** A critical point `x*` where `|p(x*)|` is tiny relative to
//! the size of the terms, `|p(x*)| ≤ 1e-10 · Σ|c_i||x*|^i`, is a double root or a tangency and is
//! reported as a root (unless `p` crosses zero on both sides of it: then the crossings are the
//! roots). If `|p(x*)|` is at the rounding-noise level (`≤ 1e-13 · Σ…`), `p(x*)` is taken to be
//! exactly 0, so that noise around a multiple root is not mistaken for sign changes: the
//! multiple root is reported once, and a cluster of roots that the rounded polynomial cannot
//! resolve (|p| at noise level all across it) is represented by one point of the cluster.
//!
//! **Why not Ferrari alone.** The closed quartic formulas lose accuracy near multiple roots and
//! with a small leading coefficient, and decide real against complex by the sign of rounded
//! discriminants — exactly where a missed root would be a bug here. They are used only where an
//! error is caught (the critical points, with a residual check and a fallback).
//!
//! # Pre-processing
//!
//! * Non-finite coefficients or bounds, or `lo > hi`: no roots.
//! * Negligible leading coefficients are dropped (the degree is lowered); a polynomial that is
//!   then constant (including the zero polynomial) has no roots. On a finite interval with
//!   `R = max(|lo|, |hi|)`, `c_d` is negligible when `|c_d| R^d ≤ 1e-14 · max_{i<d} |c_i| R^i`:
//!   the term is then below a few rounding errors of `p` everywhere on the interval, and the
//!   rule is invariant under rescaling `x` with the interval. On an infinite interval the rule
//!   is `|c_d| ≤ 1e-14 · max|c_i|`, which is *not* invariant under rescaling `x` (roots beyond
//!   about `1e14 × max|c_i/c_d|` disappear with the dropped term): callers solve in a variable
//!   scaled to their problem (see `wrench::FaceDistance::crossings`).
//! * Coefficients of extreme size (`max|c_i|` outside `[2^-300, 2^300]`) are multiplied by a
//!   power of two (exactly) so that `max|c_i| ∈ [1, 2)`.
//! * Exactly-zero low coefficients are factored out as the root `x = 0` (exact deflation).
//! * For degrees 3 and 4, interval ends beyond `±1e30` are clamped to Fujiwara's root bound
//!   (so infinite ends are fine and evaluations cannot overflow).
//! * Interval ends where `|p|` is within the rounding error of its evaluation
//!   (`≤ 16 ε Σ|c_i||x|^i`) are reported as roots, so a root lying exactly on `lo` or `hi` is
//!   never lost to rounding.
//! * Candidates closer than `1e-12` relative are merged; fixed-capacity buffers throughout.

/// Leading coefficients at or below this fraction of `max|c_i|` are treated as zero.
const NEGLIGIBLE_LEADING: f64 = 1e-14;
/// A critical point with `|p| ≤ TINY · Σ|c_i||x|^i` is a (double) root / tangency.
const TINY: f64 = 1e-10;
/// A value `|p| ≤ ZEROISH · Σ|c_i||x|^i` is rounding noise: `p` is taken to be exactly 0.
const ZEROISH: f64 = 1e-13;
/// An end of the interval with `|p| ≤ ENDPOINT · Σ|c_i||x|^i` is a root (the bound on the
/// rounding error of evaluating `p`, `γ_8 ≈ 8ε`, with a factor 2 to spare).
const ENDPOINT: f64 = 16.0 * f64::EPSILON;
/// Candidates closer than this (relative) are one root.
const DEDUPE: f64 = 1e-12;
/// Hard cap on the iterations of one bracketed solve.
const MAX_ITER: usize = HALLEY_STEPS as usize + 66;
/// Halley steps after which a bracketed solve only bisects: far from a root (a bracket of
/// 1e25 with the root near 1), Halley's step shrinks the bracket by a constant factor only, so
/// an unbounded number of them could exhaust [`MAX_ITER`]; 64 bit-pattern bisections then
/// reach two adjacent floats from any bracket (found by fuzzing: a non-root was reported).
const HALLEY_STEPS: u32 = 32;
/// Below this magnitude, `f'²` or `f f''` in Halley's step could underflow (`1e-150² < 2^-1022`
/// with room for the product of three values).
const UNDERFLOW_SAFE: f64 = 1e-100;
/// Target relative accuracy of a root (rounding level).
const TOL_ROOT: f64 = f64::EPSILON;
/// Target relative accuracy of a critical point found iteratively: it only splits the interval
/// and locates tangencies, for which an error δ changes `p` by `O(δ²)`.
const TOL_CRIT: f64 = 1e-10;
/// Accuracy of the first root of a cubic, which is deflated to give the others.
const TOL_DEFL: f64 = 1e-15;
/// Interval ends within this magnitude are searched as given (degrees 3 and 4); beyond it, they
/// are clamped to the root bound.
const MODERATE: f64 = 1e30;
/// Coefficients whose largest magnitude lies in `[SCALE_MIN, SCALE_MAX]` are used as given;
/// others are first scaled by a power of two.
const SCALE_MIN: f64 = 4.909093465297727e-91; // 2^-300
const SCALE_MAX: f64 = 2.037035976334486e90; // 2^300
/// Capacity of the internal candidate buffers (over-reported near-roots can exceed 4: a quartic
/// yields at most 4 crossings and 3 tangent critical points, plus x = 0 and the two ends).
const CAP: usize = 12;
/// At most this many critical points split an interval (a cubic derivative has 3 roots).
const MAX_CRIT: usize = 3;

/// Coefficients, lowest degree first, of a polynomial of degree ≤ 4.
type Coeffs = [f64; 5];

/// Up to 4 real roots, ascending. Fixed capacity, no heap.
///
/// Unused slots are kept at `0.0`, so the derived `PartialEq` compares the roots only.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Roots {
    buf: [f64; 4],
    len: usize,
}

impl Roots {
    /// The roots, ascending.
    pub fn as_slice(&self) -> &[f64] {
        &self.buf[..self.len]
    }

    /// Number of roots (0 to 4).
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are no roots.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The roots, ascending, by value.
    pub fn iter(&self) -> impl Iterator<Item = f64> + '_ {
        self.as_slice().iter().copied()
    }

    /// Appends a value (callers keep the order); ignored once 4 are held.
    pub fn push(&mut self, x: f64) {
        if self.len < 4 {
            self.buf[self.len] = x;
            self.len += 1;
        }
    }
}

/// Evaluate `c[0] + c[1] x + ... + c[n] x^n` (Horner). The empty slice is the zero polynomial.
///
/// ```
/// assert_eq!(grasp4::roots::eval(&[1.0, -3.0, 2.0], 2.0), 3.0);
/// ```
pub fn eval(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ci| acc * x + ci)
}

/// All real roots of `p(x) = c[0] + c[1] x + ... + c[d] x^d` (`d = c.len() - 1 ≤ 4`) that lie
/// in the closed interval `[lo, hi]`, ascending, each double/near-double root reported once.
///
/// * `lo` may be `-∞` and `hi` `+∞` (Fujiwara's bound is used then).
/// * Negligible leading coefficients lower the degree: on a finite interval, a term below
///   `1e-14` of the largest lower term everywhere on it (relative to `max(|lo|, |hi|)`); on an
///   infinite one, `|c[d]| ≤ 1e-14 · max|c|`. The zero polynomial and constants have no
///   roots. A polynomial whose degree is still above 4 after that has no
///   roots reported (outside the contract).
/// * A critical point where `|p(x)| ≤ 1e-10 · Σ|c_i||x|^i` (a double root or tangency) counts
///   as a root. Near-roots may be over-reported; every real root in `[lo, hi]` is reported.
/// * Simple roots are accurate to a few ulps (relative), up to their conditioning.
/// * Never panics: NaN or infinite coefficients, a NaN bound or `lo > hi` give no roots.
///
/// No heap allocation; each bracketed solve is capped at 100 iterations.
///
/// # Examples
///
/// ```
/// use grasp4::roots::real_roots_in;
///
/// let close = |a: &[f64], b: &[f64]| {
///     a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-14 * y.abs())
/// };
/// // (x - 1)(x - 2)(x - 3) = x³ - 6x² + 11x - 6
/// let c = [-6.0, 11.0, -6.0, 1.0];
/// assert!(close(real_roots_in(&c, 1.5, 10.0).as_slice(), &[2.0, 3.0]));
/// // Roots on the ends of the interval are included.
/// assert!(close(real_roots_in(&c, 1.0, 2.0).as_slice(), &[1.0, 2.0]));
/// assert!(close(real_roots_in(&c, 3.0, f64::INFINITY).as_slice(), &[3.0]));
/// // A double root is reported once: (x - 1)² (x + 1) = x³ - x² - x + 1.
/// let r = real_roots_in(&[1.0, -1.0, -1.0, 1.0], f64::NEG_INFINITY, f64::INFINITY);
/// assert_eq!(r.len(), 2);
/// assert!((r.as_slice()[0] + 1.0).abs() < 1e-12 && (r.as_slice()[1] - 1.0).abs() < 1e-7);
/// // x⁴ + 1 has no real roots.
/// assert!(real_roots_in(&[1.0, 0.0, 0.0, 0.0, 1.0], -10.0, 10.0).is_empty());
/// ```
#[must_use]
pub fn real_roots_in(c: &[f64], lo: f64, hi: f64) -> Roots {
    let res = Roots::default();
    if lo.is_nan() || hi.is_nan() || lo > hi {
        return res;
    }
    let mut m = 0.0f64;
    for &ci in c {
        if !ci.is_finite() {
            return res;
        }
        m = m.max(ci.abs());
    }
    if m == 0.0 {
        return res;
    }
    // Degree after dropping negligible leading coefficients: on a finite interval, negligible
    // means that the term is negligible everywhere on it (relative to R = max(|lo|, |hi|));
    // on an infinite one, relative to the largest coefficient.
    let mut d = c.len() - 1;
    let r = lo.abs().max(hi.abs());
    if r.is_finite() && r > 0.0 {
        // Fast accept: with ρ = min(1, R), |c_d| ρ^d > 1e-14 · max|c_i| implies
        // |c_d| R^(d−i) > 1e-14 |c_i| for every i < d (R^(d−i) ≥ ρ^d), so c_d is kept.
        let rho = r.min(1.0);
        let rho_d = (0..d).fold(1.0, |p, _| p * rho);
        while d > 0 && c[d].abs() * rho_d <= NEGLIGIBLE_LEADING * m && negligible_on(c, d, r) {
            d -= 1;
        }
    } else {
        while d > 0 && c[d].abs() <= NEGLIGIBLE_LEADING * m {
            d -= 1;
        }
    }
    if d == 0 || d > 4 {
        return res;
    }
    let mut q: Coeffs = [0.0; 5];
    q[..=d].copy_from_slice(&c[..=d]);
    if !(SCALE_MIN..=SCALE_MAX).contains(&m) {
        scale_pow2(&mut q, m);
    }
    roots_of(q, d, lo, hi, true)
}

/// [`real_roots_in`] after validation and the degree reduction: `q` of degree `d ≥ 1`
/// (`q[d] ≠ 0`) with its largest magnitude in `[2^-300, 2^300]`. With `rescale`, a cubic or
/// quartic whose roots may lie far from 1 (see [`variable_scale`]) is solved as
/// `p(2^k y)` instead, exactly the same polynomial in a unit in which its roots are near 1.
fn roots_of(mut q: Coeffs, mut d: usize, lo: f64, hi: f64, rescale: bool) -> Roots {
    let mut res = Roots::default();
    // Exact deflation of x = 0.
    let mut k = 0;
    while k < d && q[k] == 0.0 {
        k += 1;
    }
    let mut cand = Cands::new();
    let zero_root = k > 0;
    if zero_root {
        if lo <= 0.0 && 0.0 <= hi {
            cand.push(0.0);
        }
        for i in 0..=d - k {
            q[i] = q[i + k];
        }
        for qi in q.iter_mut().skip(d - k + 1) {
            *qi = 0.0;
        }
        d -= k;
    }

    if rescale
        && d >= 2
        && let Some(k) = variable_scale(&q, d)
    {
        return rescaled(&q, d, k, lo, hi, zero_root);
    }

    if d > 0 {
        // Degrees 1 and 2 are closed forms and need no bound; higher degrees search
        // [lo, hi] ∩ [-B, B] with B Fujiwara's root bound, unless [lo, hi] is moderate (then
        // every term |c_i x^i| < 2^300 · 1e120: no overflow).
        let (lo_e, hi_e) = if d <= 2 || (lo >= -MODERATE && hi <= MODERATE) {
            (lo, hi)
        } else {
            let b = fujiwara_bound(&q, d);
            (lo.max(-b), hi.min(b))
        };
        if lo_e <= hi_e {
            match d {
                1 => push_in(&mut cand, -q[0] / q[1], lo_e, hi_e),
                2 => quadratic(&q, lo_e, hi_e, &mut cand),
                3 | 4 if lo.is_finite() && hi.is_finite() && hi_e > lo_e => {
                    // A finite interval often holds no root, or p is monotone on it: decide
                    // that cheaply first.
                    let quick = if d == 3 {
                        taylor_test::<3>(&q, lo_e, hi_e, &mut cand)
                    } else {
                        taylor_test::<4>(&q, lo_e, hi_e, &mut cand)
                    };
                    if !quick {
                        if d == 3 {
                            cubic(&q, lo_e, hi_e, TOL_ROOT, &mut cand);
                        } else {
                            quartic(&q, lo_e, hi_e, &mut cand);
                        }
                    }
                }
                3 => cubic(&q, lo_e, hi_e, TOL_ROOT, &mut cand),
                _ => quartic(&q, lo_e, hi_e, &mut cand),
            }
            // Roots on an end of the interval, up to rounding.
            if lo_e == lo && on_root(&q, d, lo) {
                cand.push(lo);
            }
            if hi_e == hi && hi != lo && on_root(&q, d, hi) {
                cand.push(hi);
            }
        }
    }

    // Residual used to pick between merged candidates (0 for the deflated exact root).
    let resid = |x: f64| -> f64 {
        if zero_root && x == 0.0 {
            0.0
        } else {
            let s = magnitude(&q, d, x);
            if s > 0.0 {
                horner(&q, d, x).abs() / s
            } else {
                0.0
            }
        }
    };

    // Sort (insertion sort, at most CAP items).
    let n = cand.len;
    let v = &mut cand.buf;
    for i in 1..n {
        let x = v[i];
        let mut j = i;
        while j > 0 && v[j - 1] > x {
            v[j] = v[j - 1];
            j -= 1;
        }
        v[j] = x;
    }
    // Merge near-duplicates, keeping the better one.
    let mut out = [0.0f64; CAP];
    let mut len = 0usize;
    for &x in &v[..n] {
        if len > 0 && close(out[len - 1], x) {
            if resid(x) < resid(out[len - 1]) {
                out[len - 1] = x;
            }
        } else {
            out[len] = x;
            len += 1;
        }
    }
    // More than 4 candidates only happens with over-reported near-roots: drop the worst.
    while len > 4 {
        let mut worst = 0;
        let mut worst_r = resid(out[0]);
        for (i, &x) in out[..len].iter().enumerate().skip(1) {
            let r = resid(x);
            if r > worst_r {
                worst = i;
                worst_r = r;
            }
        }
        for i in worst..len - 1 {
            out[i] = out[i + 1];
        }
        len -= 1;
    }
    res.buf[..len].copy_from_slice(&out[..len]);
    res.len = len;
    res
}

/// Coefficient ratio beyond which the roots of a quadratic, cubic or quartic may lie so far
/// from 1 that the closed forms over- or underflow (the discriminant `q_1² - 4 q_0 q_2`,
/// `(q_2/q_3)^6` for the critical points) or a bracket spans hundreds of binades: `2^60`.
const WIDE: f64 = 1_152_921_504_606_846_976.0; // 2^60

/// `Some(k)` when `q` (degree `d ≥ 2`, `q[0] ≠ 0`) should be solved in the variable
/// `y = x / 2^k`: its extreme coefficients differ from the largest by more than [`WIDE`], and
/// Fujiwara's bound `2^k` on its roots is beyond `2^±30`. Cauchy's bounds put every root in
/// `[|q_0| / (|q_0| + M), 1 + M / |q_d|]` (`M = max|q_i|`), so when neither ratio exceeds
/// `WIDE` the roots lie within `2^±61` of 1 and nothing is done (every polynomial the solver
/// builds from a grasp). Found by fuzzing: coefficients from `1e-78` to `1e-183` gave a
/// non-root.
#[inline]
fn variable_scale(q: &Coeffs, d: usize) -> Option<i32> {
    let m = q[..=d].iter().fold(0.0f64, |a, x| a.max(x.abs()));
    if q[d].abs() * WIDE >= m && q[0].abs() * WIDE >= m {
        return None;
    }
    // Fujiwara's bound 2 max_i |q_{d-i} / q_d|^(1/i) on the roots, in exponents (a ratio of a
    // subnormal q_d could overflow): within a factor 4 of it.
    let ed = exponent(q[d]);
    let k = (1..=d)
        .filter(|&i| q[d - i] != 0.0)
        .map(|i| (exponent(q[d - i]) + 1 - ed).div_euclid(i as i32) + 2)
        .max()?;
    if k.abs() <= 30 {
        return None;
    }
    // In the new variable the coefficients must stay representable: when the roots span more
    // than that (terms of 2^±1000 in one polynomial), no scale serves all of them and the
    // polynomial is solved as given.
    let (mut lo_e, mut hi_e) = (i32::MAX, i32::MIN);
    for (i, &qi) in q[..=d].iter().enumerate() {
        if qi != 0.0 {
            let e = exponent(qi) + k * i as i32;
            lo_e = lo_e.min(e);
            hi_e = hi_e.max(e);
        }
    }
    (hi_e - lo_e <= 1000).then_some(k)
}

/// The binary exponent `e` of a finite non-zero `x`, `2^e ≤ |x| < 2^(e+1)`.
fn exponent(x: f64) -> i32 {
    let e = ((x.abs().to_bits() >> 52) & 0x7ff) as i32;
    if e == 0 {
        // Subnormal: scale into the normal range first.
        exponent(x * 2f64.powi(64)) - 64
    } else {
        e - 1023
    }
}

/// `x · 2^e`, exact unless the result over- or underflows (no intermediate overflow).
fn ldexp(mut x: f64, mut e: i32) -> f64 {
    while e > 1000 {
        x *= 2f64.powi(1000);
        e -= 1000;
    }
    while e < -1000 {
        x *= 2f64.powi(-1000);
        e += 1000;
    }
    x * 2f64.powi(e)
}

/// The roots in `[lo, hi]` of `q` (degree `d`, `q[0] ≠ 0`), solved as `r(y) = p(2^k y) / 2^E`
/// (`E` the exponent of its largest coefficient, so that `r`'s coefficients are at most 2):
/// powers of two, so `r` is `p` exactly except for coefficients below `2^-1074` of the largest
/// (which no double evaluation of `p` resolves), and `y`'s roots times `2^k` are `p`'s. With
/// `zero_root`, 0 (deflated by the caller) is among the roots.
#[cold]
#[inline(never)]
fn rescaled(q: &Coeffs, d: usize, k: i32, lo: f64, hi: f64, zero_root: bool) -> Roots {
    let big = (0..=d)
        .filter(|&i| q[i] != 0.0)
        .map(|i| exponent(q[i]) + k * i as i32)
        .max()
        .unwrap_or(0);
    let mut r: Coeffs = [0.0; 5];
    for i in 0..=d {
        if q[i] != 0.0 {
            r[i] = ldexp(q[i], k * i as i32 - big);
        }
    }
    let inner = roots_of(r, d, ldexp(lo, -k), ldexp(hi, -k), false);
    let mut out = [0.0f64; 5];
    let mut n = 0;
    if zero_root && lo <= 0.0 && 0.0 <= hi {
        out[0] = 0.0;
        n = 1;
    }
    for y in inner.iter() {
        let x = ldexp(y, k).clamp(lo, hi);
        if !out[..n].iter().any(|&z| close(z, x)) {
            out[n] = x;
            n += 1;
        }
    }
    out[..n].sort_by(f64::total_cmp);
    let mut res = Roots::default();
    let n = n.min(4);
    res.buf[..n].copy_from_slice(&out[..n]);
    res.len = n;
    res
}

/// Convenience: all real roots on the whole line; see [`real_roots_in`].
///
/// ```
/// let r = grasp4::roots::real_roots(&[4.0, 0.0, -5.0, 0.0, 1.0]); // x⁴ - 5x² + 4
/// assert_eq!(r.len(), 4);
/// for (x, want) in r.iter().zip([-2.0, -1.0, 1.0, 2.0]) {
///     assert!((x - want).abs() < 1e-14);
/// }
/// ```
#[must_use]
pub fn real_roots(c: &[f64]) -> Roots {
    real_roots_in(c, f64::NEG_INFINITY, f64::INFINITY)
}

// ---------------------------------------------------------------------------------------------
// Internals
// ---------------------------------------------------------------------------------------------

/// Fixed-capacity candidate list.
#[derive(Clone, Copy)]
struct Cands {
    buf: [f64; CAP],
    len: usize,
}

impl Cands {
    const fn new() -> Self {
        Cands {
            buf: [0.0; CAP],
            len: 0,
        }
    }

    #[inline]
    fn push(&mut self, x: f64) {
        if self.len < CAP {
            self.buf[self.len] = x;
            self.len += 1;
        }
    }

    /// Push `x` (candidates arrive ascending) unless it duplicates the last one.
    #[inline]
    fn push_dedupe(&mut self, x: f64) {
        if self.len > 0 && close(self.buf[self.len - 1], x) {
            return;
        }
        self.push(x);
    }
}

/// Whether the term `c[d] x^d` is negligible on `|x| ≤ r`: `|c_d| r^d ≤ NEGLIGIBLE_LEADING ·
/// max_{i<d} |c_i| r^i`. Then for every `|x| ≤ r` the term is at most `NEGLIGIBLE_LEADING` times
/// the largest lower term at `x` (because `(|x|/r)^d ≤ (|x|/r)^i` for `i < d`), i.e. a few
/// times the rounding error of evaluating `p` there: dropping it cannot move a root that the
/// rounded polynomial resolves. Computed as ratios, so that `r^d` cannot overflow.
fn negligible_on(c: &[f64], d: usize, r: f64) -> bool {
    let lead = c[d].abs();
    if lead == 0.0 {
        return true;
    }
    // |c_d| r^(d−i) ≤ NEGLIGIBLE_LEADING |c_i| for some i < d ? By multiplication while r^d
    // cannot overflow or underflow (the common case), else by repeated division.
    if (1e-60..=1e60).contains(&r) {
        let mut p = lead; // |c_d| r^(d−i), for i = d−1, d−2, …
        for i in (0..d).rev() {
            p *= r;
            if p <= NEGLIGIBLE_LEADING * c[i].abs() {
                return true;
            }
        }
        return false;
    }
    let mut pw = 1.0 / r; // r^(i-d) for i = d-1, d-2, ...
    for i in (0..d).rev() {
        if c[i].abs() * pw * NEGLIGIBLE_LEADING >= lead {
            return true;
        }
        pw /= r;
        if pw == 0.0 || !pw.is_finite() {
            break;
        }
    }
    false
}

#[inline]
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= DEDUPE * a.abs().max(b.abs())
}

/// Whether `p(x)` is zero up to the rounding error of its evaluation, `|p(x)| ≤ ENDPOINT ·
/// Σ|c_i||x|^i` (false for infinite or overflowing `x`): a root of the rounded polynomial lies
/// within a few ulps (times its condition number) of `x`.
#[inline]
fn on_root(c: &Coeffs, d: usize, x: f64) -> bool {
    let v = horner(c, d, x);
    let s = magnitude(c, d, x);
    s.is_finite() && v.abs() <= ENDPOINT * s
}

#[inline]
fn push_in(out: &mut Cands, x: f64, lo: f64, hi: f64) {
    if x >= lo && x <= hi {
        out.push(x);
    }
}

/// Multiplies `q` by a power of two (exactly) so that its largest magnitude `m` lands in
/// `[1, 2)`; used when `m` is outside `[2^-300, 2^300]`, to keep evaluations far from overflow
/// and underflow (moderate coefficients are left untouched, so that tiny low-order coefficients
/// do not underflow).
#[cold]
#[inline(never)]
fn scale_pow2(q: &mut Coeffs, m: f64) {
    let mut pre = 1.0;
    let mut mm = m;
    if mm < 1e-300 {
        pre = 2f64.powi(600);
        mm *= pre;
    }
    let e = ((mm.to_bits() >> 52) & 0x7ff) as i32 - 1023; // mm is normal here
    let e1 = e / 2;
    let e2 = e - e1;
    let s1 = 2f64.powi(-e1);
    let s2 = 2f64.powi(-e2);
    for qi in q.iter_mut() {
        *qi = *qi * pre * s1 * s2;
    }
}

/// Cube root, to about 1e-14 relative: bit-level first guess (3% off) and two Halley steps
/// (about twice as fast as `std`'s; the root it serves is polished by Newton anyway).
#[inline]
fn cbrt(x: f64) -> f64 {
    let ax = x.abs();
    if !(1e-290..=1e290).contains(&ax) {
        return x.cbrt();
    }
    let mut y = f64::from_bits(ax.to_bits() / 3 + 0x2A9F_7893_782D_A1CE);
    for _ in 0..2 {
        let y3 = y * y * y;
        y *= (y3 + 2.0 * ax) / (2.0 * y3 + ax);
    }
    y.copysign(x)
}

/// Fujiwara's bound on the magnitude of the roots, `2 max_i |c_{d-i} / c_d|^{1/i}` (the last
/// term halved), with each `i`-th root rounded up to a power of two (no `cbrt`, no division
/// by a variable; at most a factor 4 looser).
fn fujiwara_bound(c: &Coeffs, d: usize) -> f64 {
    let inv = 1.0 / c[d].abs();
    let mut b = 0.0f64;
    for i in 1..=d {
        let mut r = c[d - i].abs() * inv;
        if i == d {
            r *= 0.5;
        }
        b = b.max(pow2_root_upper(r, i as i32));
    }
    2.0 * b
}

/// A power of two `≥ r^(1/i)`, within a factor 4 of it (`r ≥ 0` finite, `1 ≤ i ≤ 4`).
fn pow2_root_upper(r: f64, i: i32) -> f64 {
    if r == 0.0 {
        return 0.0;
    }
    if r < f64::MIN_POSITIVE {
        return 2f64.powi(-1022 / i + 1);
    }
    // r < 2^(e+1), so r^(1/i) < 2^((e+1)/i) ≤ 2^k with k = ceil((e+1)/i) (constant divisors).
    let n = ((r.to_bits() >> 52) & 0x7ff) as i32 - 1023 + 1;
    // ceil(n / i); n / 3 may round up past an integer, which only loosens the bound.
    let k = match i {
        1 => n,
        2 => (n + 1) >> 1,
        3 => (f64::from(n) * (1.0 / 3.0)).ceil() as i32,
        _ => (n + 3) >> 2,
    };
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// `p(x)` for the degree-`D` polynomial `c` (Horner, unrolled).
#[inline(always)]
fn horner_n<const D: usize>(c: &Coeffs, x: f64) -> f64 {
    let mut p = c[D];
    let mut i = D;
    while i > 0 {
        i -= 1;
        p = p * x + c[i];
    }
    p
}

/// `(p(x), p'(x), p''(x) / 2)` for the degree-`D` polynomial `c`. For degrees 3 and 4 this is
/// Estrin's scheme (shorter dependency chains than Horner: the root iterations are
/// latency-bound); its rounding error is of the same order, `O(ε Σ|c_i||x|^i)`.
#[inline(always)]
fn horner3<const D: usize>(c: &Coeffs, x: f64) -> (f64, f64, f64) {
    if D == 4 {
        let x2 = x * x;
        let p = (c[0] + c[1] * x) + x2 * ((c[2] + c[3] * x) + c[4] * x2);
        let d1 = (c[1] + 2.0 * c[2] * x) + x2 * (3.0 * c[3] + 4.0 * c[4] * x);
        let h = (c[2] + 3.0 * c[3] * x) + 6.0 * c[4] * x2;
        return (p, d1, h);
    }
    if D == 3 {
        let x2 = x * x;
        let p = (c[0] + c[1] * x) + x2 * (c[2] + c[3] * x);
        let d1 = (c[1] + 2.0 * c[2] * x) + 3.0 * c[3] * x2;
        let h = c[2] + 3.0 * c[3] * x;
        return (p, d1, h);
    }
    let mut p = c[D];
    let mut d1 = 0.0;
    let mut h = 0.0;
    let mut i = D;
    while i > 0 {
        i -= 1;
        h = h * x + d1;
        d1 = d1 * x + p;
        p = p * x + c[i];
    }
    (p, d1, h)
}

/// `Σ |c_i| |x|^i` for the degree-`D` polynomial `c` (the scale of the rounding error of `p(x)`).
#[inline(always)]
fn magnitude_n<const D: usize>(c: &Coeffs, x: f64) -> f64 {
    let ax = x.abs();
    let mut s = c[D].abs();
    let mut i = D;
    while i > 0 {
        i -= 1;
        s = s * ax + c[i].abs();
    }
    s
}

/// `p(x)` for a runtime degree `d ≤ 4`.
fn horner(c: &Coeffs, d: usize, x: f64) -> f64 {
    match d {
        0 => c[0],
        1 => horner_n::<1>(c, x),
        2 => horner_n::<2>(c, x),
        3 => horner_n::<3>(c, x),
        _ => horner_n::<4>(c, x),
    }
}

/// `Σ |c_i| |x|^i` for a runtime degree `d ≤ 4`.
fn magnitude(c: &Coeffs, d: usize, x: f64) -> f64 {
    match d {
        0 => c[0].abs(),
        1 => magnitude_n::<1>(c, x),
        2 => magnitude_n::<2>(c, x),
        3 => magnitude_n::<3>(c, x),
        _ => magnitude_n::<4>(c, x),
    }
}

/// Roots in `[lo, hi]` of `c0 + c1 x + c2 x²`, `c2 ≠ 0`, ascending.
fn quadratic(c: &Coeffs, lo: f64, hi: f64, out: &mut Cands) {
    let (c0, c1, c2) = (c[0], c[1], c[2]);
    // Everything is computed up front (independent operations overlap), then selected.
    let xs = -c1 / (c2 + c2);
    let fs = (c2 * xs + c1) * xs + c0;
    let ss = (c2.abs() * xs.abs() + c1.abs()) * xs.abs() + c0.abs();
    let disc = (c1 * c1 - 4.0 * c2 * c0).max(0.0);
    let q = -0.5 * (c1 + disc.sqrt().copysign(c1));
    let (r1, r2) = (q / c2, c0 / q);
    if fs.abs() <= ZEROISH * ss {
        // Double root, up to rounding.
        push_in(out, xs, lo, hi);
    } else if (fs < 0.0) == (c2 > 0.0) {
        // The vertex value and the leading coefficient differ in sign: two real roots.
        let (r1, r2) = if q != 0.0 {
            (r1, r2)
        } else {
            let r = (-c0 / c2).sqrt();
            (-r, r)
        };
        let (r1, r2) = if r1 <= r2 { (r1, r2) } else { (r2, r1) };
        push_in(out, r1, lo, hi);
        push_in(out, r2, lo, hi);
    } else if fs.abs() <= TINY * ss {
        // Tangency: |p| has a tiny local minimum at the vertex.
        push_in(out, xs, lo, hi);
    }
}

/// Quick decisions on a finite `[lo, hi]` (`lo < hi`) for degrees 3 and 4, from the Taylor
/// expansion `p(m + t) = Σ a_k t^k` at the midpoint `m`, `|t| ≤ r`:
///
/// * `|a_0| > Σ_{k≥1} |a_k| r^k`: `p` has no root in `[lo, hi]`;
/// * `|a_1| > Σ_{k≥2} k |a_k| r^{k-1}`: `p'` has none, `p` is monotone and has a root iff it
///   changes sign between the ends (one bracketed solve, no critical points needed).
///
/// Each inequality must hold with a margin covering the rounding of the `a_k`
/// (`16 ε Σ|c_i| (|m| + r)^i`, resp. for `p'`), so a "no root" is never wrong. Returns whether
/// it decided (roots, if any, pushed to `out`).
fn taylor_test<const D: usize>(c: &Coeffs, lo: f64, hi: f64, out: &mut Cands) -> bool {
    let m = lo + 0.5 * (hi - lo);
    let r = 0.5 * (hi - lo);
    let (a0, a1, a2) = horner3::<D>(c, m);
    let (a3, a4) = if D == 4 {
        (c[3] + 4.0 * c[4] * m, c[4])
    } else {
        (c[3], 0.0)
    };
    let am = m.abs() + r;
    let tail0 = r * (a1.abs() + r * (a2.abs() + r * (a3.abs() + r * a4.abs())));
    if a0.abs() > tail0 + 16.0 * f64::EPSILON * magnitude_n::<D>(c, am) {
        return true;
    }
    let tail1 = r * (2.0 * a2.abs() + r * (3.0 * a3.abs() + r * 4.0 * a4.abs()));
    let dm = magnitude_n::<D>(&derivative(c, D), am) * 16.0 * f64::EPSILON;
    if a1.abs() > tail1 + dm {
        let (fa, ga, ha) = horner3::<D>(c, lo);
        let (fb, gb, hb) = horner3::<D>(c, hi);
        if (fa < 0.0 && fb > 0.0) || (fa > 0.0 && fb < 0.0) {
            let guess = if fa.abs() <= fb.abs() {
                lo + model_step(fa, ga, ha, 1.0)
            } else {
                hi + model_step(fb, gb, hb, -1.0)
            };
            out.push(solve::<D>(c, lo, fa, hi, fb, guess, TOL_ROOT));
        }
        return true;
    }
    false
}

/// Derivative coefficients of the degree-`d` polynomial `c`.
#[inline(always)]
fn derivative(c: &Coeffs, d: usize) -> Coeffs {
    let mut dc = [0.0; 5];
    for i in 1..=d {
        dc[i - 1] = c[i] * i as f64;
    }
    dc
}

/// Roots in `[lo, hi]` of the cubic `c` (`c[3] ≠ 0`), to relative accuracy `tol`.
fn cubic(c: &Coeffs, lo: f64, hi: f64, tol: f64, out: &mut Cands) {
    let mut crit = Cands::new();
    quadratic(&derivative(c, 3), lo, hi, &mut crit);
    isolate::<3>(c, &crit, lo, hi, tol, out);
}

/// Roots in `[lo, hi]` of the quartic `c` (`c[4] ≠ 0`), to full accuracy.
fn quartic(c: &Coeffs, lo: f64, hi: f64, out: &mut Cands) {
    let mut crit = Cands::new();
    cubic_crit(&derivative(c, 4), lo, hi, &mut crit);
    isolate::<4>(c, &crit, lo, hi, TOL_ROOT, out);
}

/// Split points for a quartic: the real roots in `[lo, hi]` of its derivative, the cubic `q`
/// (`q[3] ≠ 0`), ascending. The closed form (trigonometric for three real roots, Cardano for
/// one) gives the real root `r` of largest magnitude, which Newton polishes to full precision;
/// the other two are the roots of the deflated quadratic `q / (x - r)` (closed form, with its
/// tangency rule). Deflating, rather than using the closed form's other roots, keeps a pair of
/// close critical points apart even when the classification of the discriminant is spoilt by
/// cancellation (a huge shift `a/3` against moderate roots). If the polished `r` is not a root
/// (the closed form failed), the iterative [`cubic`] is used instead.
fn cubic_crit(q: &Coeffs, lo: f64, hi: f64, out: &mut Cands) {
    let inv = 1.0 / q[3];
    let (a, b, c) = (q[2] * inv, q[1] * inv, q[0] * inv);
    // x = t - a/3: t³ + P t + Q = 0.
    let shift = a * (1.0 / 3.0);
    let pp = b - a * shift;
    let qq = c - shift * (b - 2.0 * shift * shift);
    let half_q = 0.5 * qq;
    let third_p = pp * (1.0 / 3.0);
    let disc = half_q * half_q + third_p * third_p * third_p;
    let mut r = if disc < 0.0 {
        // Three real roots (P < 0): t = m cos(φ - 2πk/3), cos 3φ = (Q/2) / (-P/3)^(3/2); the
        // largest in magnitude is the largest (k = 0) or the smallest (k = 1) after the shift.
        let rt = (-third_p).sqrt();
        let m = 2.0 * rt;
        let cos3 = (-half_q / (rt * rt * rt)).clamp(-1.0, 1.0);
        let (s0, c0) = (cos3.acos() * (1.0 / 3.0)).sin_cos();
        let hi_root = m * c0 - shift;
        let lo_root = m * (-0.5 * c0 - 0.866_025_403_784_438_6 * s0) - shift;
        if hi_root.abs() >= lo_root.abs() {
            hi_root
        } else {
            lo_root
        }
    } else {
        // One real root: t = A + B with A = -sgn(Q) (|Q|/2 + √Δ)^(1/3), B = -P / (3A).
        let big_a = -cbrt(half_q.abs() + disc.sqrt()).copysign(qq);
        let big_b = if big_a != 0.0 { -third_p / big_a } else { 0.0 };
        big_a + big_b - shift
    };
    // Newton to full precision (quadratic convergence from the closed form's accuracy).
    for _ in 0..8 {
        let (f, g, _) = horner3::<3>(q, r);
        let step = f / g;
        if !step.is_finite() {
            break;
        }
        r -= step;
        if step.abs() <= 4.0 * f64::EPSILON * r.abs() {
            break;
        }
    }
    let is_root = horner_n::<3>(q, r).abs() <= TINY * magnitude_n::<3>(q, r); // false for NaN
    if !is_root {
        cubic(q, lo, hi, TOL_CRIT, out);
        return;
    }
    let mut rest = Cands::new();
    quadratic(&deflate_cubic(q, r), lo, hi, &mut rest);
    // Merge r (if in range) with the (ascending) quadratic roots.
    let mut pushed = !(r >= lo && r <= hi);
    for &x in &rest.buf[..rest.len] {
        if !pushed && r <= x {
            out.push_dedupe(r);
            pushed = true;
        }
        out.push_dedupe(x);
    }
    if !pushed {
        out.push_dedupe(r);
    }
}

/// The quadratic `q / (x - r)` for a root `r` of the cubic `q`: forward deflation (stable when
/// `r` is the smallest root in magnitude) or backward deflation (when it is the largest),
/// whichever is the more self-consistent.
fn deflate_cubic(q: &Coeffs, r: f64) -> Coeffs {
    let (q0, q1, q2, q3) = (q[0], q[1], q[2], q[3]);
    let fb = q2 + r * q3;
    let fc = q1 + r * fb;
    let fwd_err = (q0 + r * fc).abs() / (q0.abs() + (r * fc).abs()).max(f64::MIN_POSITIVE);
    if r != 0.0 {
        let inv = 1.0 / r;
        let bc = -q0 * inv;
        let bb = (bc - q1) * inv;
        let ba = (bb - q2) * inv;
        let bwd_err = (ba - q3).abs() / q3.abs();
        if bwd_err < fwd_err {
            return [bc, bb, q3, 0.0, 0.0];
        }
    }
    [fc, fb, q3, 0.0, 0.0]
}

/// Roots in `[lo, hi]` (finite, `lo ≤ hi`) of the degree-`D` polynomial `c`, given the roots
/// `crit` of its derivative in `[lo, hi]` (ascending), appended to `out` ascending and
/// de-duplicated.
fn isolate<const D: usize>(c: &Coeffs, crit: &Cands, lo: f64, hi: f64, tol: f64, out: &mut Cands) {
    let n = crit.len.min(MAX_CRIT); // always: a quadratic or cubic derivative
    // Split points t (lo, critical points, hi) with p, p' and p''/2 there.
    let mut t = [0.0; MAX_CRIT + 2];
    let mut f = [0.0; MAX_CRIT + 2];
    let mut g = [0.0; MAX_CRIT + 2];
    let mut h = [0.0; MAX_CRIT + 2];
    let mut fraw = [0.0; MAX_CRIT + 2];
    let mut tiny = [false; MAX_CRIT + 2];
    for k in 0..n + 2 {
        let x = if k == 0 {
            lo
        } else if k == n + 1 {
            hi
        } else {
            crit.buf[k - 1]
        };
        let (fx, gx, hx) = horner3::<D>(c, x);
        t[k] = x;
        f[k] = fx;
        fraw[k] = fx;
        g[k] = gx;
        h[k] = hx;
        if k > 0 && k <= n {
            let s = magnitude_n::<D>(c, x);
            tiny[k] = fx.abs() <= TINY * s;
            if fx.abs() <= ZEROISH * s {
                f[k] = 0.0;
            }
        }
    }

    // One root per monotone piece with a strict sign change.
    let mut root = [0.0; MAX_CRIT + 1];
    let mut found = [false; MAX_CRIT + 1];
    let mut first = true;
    let mut defl = Cands::new();
    // Pending bracket (quartics: solved in interleaved pairs).
    let mut pending: Option<(usize, Halley)> = None;
    for j in 0..=n {
        if !((f[j] < 0.0 && f[j + 1] > 0.0) || (f[j] > 0.0 && f[j + 1] < 0.0)) {
            continue;
        }
        found[j] = true;
        // First guess: the root of the second-order Taylor model at the end where |p| is
        // smaller (at a critical point, t ± sqrt(-p / (p''/2))) ...
        let mut guess = if f[j].abs() <= f[j + 1].abs() {
            t[j] + model_step(f[j], g[j], h[j], 1.0)
        } else {
            t[j + 1] + model_step(f[j + 1], g[j + 1], h[j + 1], -1.0)
        };
        if D == 3 {
            if !first {
                // ... or, for a cubic, a root of the quadratic left by deflating the first
                // root: accurate enough as a critical point, and a start that converges at
                // once otherwise.
                let z = defl.buf[..defl.len]
                    .iter()
                    .copied()
                    .find(|&z| z > t[j] && z < t[j + 1]);
                if let Some(z) = z {
                    if tol > TOL_ROOT {
                        root[j] = z;
                        continue;
                    }
                    guess = z;
                }
            }
            root[j] = solve::<D>(c, t[j], f[j], t[j + 1], f[j + 1], guess, tol.min(TOL_DEFL));
            if first {
                let q = deflate_cubic(c, root[j]);
                quadratic(&q, f64::NEG_INFINITY, f64::INFINITY, &mut defl);
            }
            first = false;
        } else {
            let hb = Halley::new(t[j], f[j], t[j + 1], f[j + 1], guess);
            match pending.take() {
                None => pending = Some((j, hb)),
                Some((i, ha)) => {
                    let (ra, rb) = solve2::<D>(c, ha, hb, tol);
                    root[i] = ra;
                    root[j] = rb;
                }
            }
        }
    }
    if let Some((i, ha)) = pending {
        let mut ha = ha;
        for _ in 0..MAX_ITER {
            ha.step::<D>(c, tol);
            if ha.done {
                break;
            }
        }
        root[i] = ha.x;
    }

    // Assemble ascending: a tiny critical point is a root unless p crosses zero on both sides
    // of it (then the two crossings are the roots and the critical point is not one). Two
    // neighbouring critical points where p is zero up to rounding, with no crossing between
    // them, are one (multiple) root: the better one is kept.
    let mut last_zero_crit = usize::MAX;
    for j in 0..=n {
        if j >= 1 && tiny[j] && !(found[j - 1] && found[j]) {
            if f[j] == 0.0 && last_zero_crit == j - 1 && out.len > 0 {
                if fraw[j].abs() < fraw[j - 1].abs() {
                    out.buf[out.len - 1] = t[j];
                }
            } else {
                out.push_dedupe(t[j]);
            }
            if f[j] == 0.0 {
                last_zero_crit = j;
            }
        }
        if found[j] {
            out.push_dedupe(root[j]);
            last_zero_crit = usize::MAX;
        }
    }
}

/// The step `δ` of sign `dir` with the smallest magnitude solving `f + g δ + h δ² = 0` (the
/// root of the second-order Taylor model), NaN when there is none.
#[inline(always)]
fn model_step(f: f64, g: f64, h: f64, dir: f64) -> f64 {
    let disc = g * g - 4.0 * h * f;
    if disc.is_nan() || disc < 0.0 {
        return f64::NAN;
    }
    let q = -0.5 * (g + disc.sqrt().copysign(g));
    // The two roots are q / h and f / q; either may be infinite or NaN.
    let r1 = q / h;
    let r2 = f / q;
    let ok1 = r1 * dir > 0.0 && r1.is_finite();
    let ok2 = r2 * dir > 0.0 && r2.is_finite();
    match (ok1, ok2) {
        (true, true) => {
            if r1.abs() < r2.abs() {
                r1
            } else {
                r2
            }
        }
        (true, false) => r1,
        (false, true) => r2,
        (false, false) => f64::NAN,
    }
}

/// The root of the degree-`D` polynomial `c` in `[a, b]`, where `p(a) = fa` and `p(b) = fb` are
/// non-zero and of opposite signs, to relative accuracy about `tol`, starting from `guess`; see
/// [`Halley`].
fn solve<const D: usize>(
    c: &Coeffs,
    a: f64,
    fa: f64,
    b: f64,
    fb: f64,
    guess: f64,
    tol: f64,
) -> f64 {
    let mut h = Halley::new(a, fa, b, fb, guess);
    for _ in 0..MAX_ITER {
        h.step::<D>(c, tol);
        if h.done {
            break;
        }
    }
    h.x
}

/// Two independent [`solve`]s interleaved: the iteration is latency-bound, so two brackets
/// cost little more than one.
fn solve2<const D: usize>(c: &Coeffs, mut h0: Halley, mut h1: Halley, tol: f64) -> (f64, f64) {
    for _ in 0..MAX_ITER {
        if !h0.done {
            h0.step::<D>(c, tol);
        }
        if !h1.done {
            h1.step::<D>(c, tol);
        }
        if h0.done && h1.done {
            break;
        }
    }
    (h0.x, h1.x)
}

/// Safeguarded Halley–bisection on a bracket `[a, b]` with `p(a)`, `p(b)` non-zero and of
/// opposite signs.
///
/// Halley's step `f f' / (f'² - f f''/2)` converges cubically; it is taken when it stays inside
/// the bracket and at least halves the step before last, otherwise the bracket is split. The
/// iteration is done when the step, or the error predicted from the last two steps under cubic
/// convergence (`16 s (s / s_prev)³`), is below `tol · |x|`, when `p(x) = 0`, or when the
/// bracket is two adjacent floats; callers cap the number of steps at [`MAX_ITER`].
#[derive(Clone, Copy)]
struct Halley {
    a: f64,
    b: f64,
    a_neg: bool,
    x: f64,
    dx: f64,
    dx_old: f64,
    /// The previous step, when it was an accepted Halley step (else infinity).
    prev: f64,
    done: bool,
    /// Steps taken so far; from [`HALLEY_STEPS`] on, only bisection.
    steps: u32,
}

impl Halley {
    /// The bracket `[a, b]` (`a < b`) with the start `guess` (regula falsi if it is not inside).
    #[inline(always)]
    fn new(a: f64, fa: f64, b: f64, fb: f64, guess: f64) -> Self {
        let mut x = guess;
        if !(x > a && x < b) {
            // Regula falsi, computed from the end nearer to it.
            x = if fa.abs() < fb.abs() {
                a - fa * ((b - a) / (fb - fa))
            } else {
                b - fb * ((b - a) / (fb - fa))
            };
            if !(x > a && x < b) {
                x = bisect(a, b);
            }
        }
        Halley {
            a,
            b,
            a_neg: fa < 0.0,
            x,
            dx: b - a,
            dx_old: b - a,
            prev: f64::INFINITY,
            done: false,
            steps: 0,
        }
    }

    /// One evaluation and step.
    #[inline(always)]
    fn step<const D: usize>(&mut self, c: &Coeffs, tol: f64) {
        let x = self.x;
        let (fx, d1, h) = horner3::<D>(c, x);
        if fx == 0.0 {
            self.done = true;
            return;
        }
        if (fx < 0.0) == self.a_neg {
            self.a = x;
        } else {
            self.b = x;
        }
        let (a, b) = (self.a, self.b);
        self.steps += 1;
        if self.steps > HALLEY_STEPS {
            let mid = bisect(a, b);
            if !(mid > a && mid < b) {
                self.done = true; // the bracket is two adjacent floats
                return;
            }
            self.x = mid;
            return;
        }
        let step = if d1.abs() > UNDERFLOW_SAFE && fx.abs() > UNDERFLOW_SAFE {
            fx * d1 / (d1 * d1 - fx * h)
        } else {
            // The same step as (f / f') / (1 - (f / f') (f'' / 2) / f'): products of tiny
            // values would underflow to 0 and fake convergence (found by fuzzing: a root near
            // 3e-61 reported at 6e-91).
            let u = fx / d1;
            u / (1.0 - u * (h / d1))
        };
        let xn = x - step;
        let s = step.abs();
        // Halley's step agrees with Newton's |f / f'| (within 2, even at a multiple root)
        // except near a critical point that is not a root, where it is tiny (≈ f' / (f''/2))
        // and would fake convergence: there the bracket is split instead (found by fuzzing:
        // a solve started on a critical point stopped there).
        let consistent = fx.abs() <= (s + s) * d1.abs();
        if xn >= a && xn <= b && step != 0.0 && consistent {
            let lim = tol * xn.abs();
            let rho = s / self.prev;
            // The predicted error ignores the rounding of x - step (ε|x|): when xn is much
            // smaller than x (a root near 0 approached from far), xn is only known to ε|x|
            // and the iteration goes on (found by fuzzing: a root at 1e-83 reported as 3e-36).
            if s <= lim
                || (self.prev < f64::INFINITY
                    && rho < 0.5
                    && 16.0 * s * rho * rho * rho <= lim
                    && xn.abs() + xn.abs() >= x.abs())
            {
                self.x = xn;
                self.done = true;
                return;
            }
        }
        if consistent && xn > a && xn < b && s + s <= self.dx_old.abs() {
            self.dx_old = self.dx;
            self.dx = step;
            self.prev = s;
            self.x = xn;
        } else {
            let mid = bisect(a, b);
            if !(mid > a && mid < b) {
                self.done = true; // the bracket is two adjacent floats
                return;
            }
            self.dx_old = self.dx;
            self.dx = mid - x;
            self.prev = f64::INFINITY;
            self.x = mid;
        }
    }
}

/// The splitting point of the bracket `[a, b]`: the midpoint when both ends have one sign and
/// are within a factor 16 of each other, otherwise the midpoint of their bit patterns (as
/// ordered integers), which halves the number of doubles in the bracket: from any bracket at
/// most 64 such steps reach two adjacent floats, whatever the magnitudes involved.
#[inline(always)]
fn bisect(a: f64, b: f64) -> f64 {
    if (a > 0.0 && b <= 16.0 * a) || (b < 0.0 && a >= 16.0 * b) {
        a + 0.5 * (b - a)
    } else {
        let key = |x: f64| -> i128 {
            let bits = x.to_bits() as i64;
            i128::from(if bits < 0 { -(bits & i64::MAX) } else { bits })
        };
        let m = (key(a) + key(b)).div_euclid(2);
        if m < 0 {
            f64::from_bits((-m) as u64 | (1u64 << 63))
        } else {
            f64::from_bits(m as u64)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::testing::Rng;

    /// Coefficients (ascending) of `lead · Π (x - r_i)`.
    fn from_roots(roots: &[f64], lead: f64) -> Vec<f64> {
        let mut c = vec![lead];
        for &r in roots {
            let mut n = vec![0.0; c.len() + 1];
            for (i, &ci) in c.iter().enumerate() {
                n[i + 1] += ci;
                n[i] -= r * ci;
            }
            c = n;
        }
        c
    }

    /// `p(x)` by compensated Horner (Graillat, Langlois, Louvet): about twice the working
    /// precision, as a reference.
    fn eval_comp(c: &[f64], x: f64) -> f64 {
        let n = c.len();
        let (mut s, mut e) = (c[n - 1], 0.0);
        for i in (0..n - 1).rev() {
            let p = s * x;
            let pe = s.mul_add(x, -p); // exact error of the product
            let t = p + c[i];
            let bb = t - p;
            let se = (p - (t - bb)) + (c[i] - bb); // exact error of the sum
            e = e * x + (pe + se);
            s = t;
        }
        s + e
    }

    /// The root of `c` next to `x`, by Newton with compensated evaluation.
    fn reference_root(c: &[f64], x: f64) -> f64 {
        let dc: Vec<f64> = (1..c.len()).map(|i| c[i] * i as f64).collect();
        let mut r = x;
        for _ in 0..4 {
            let d = eval(&dc, r);
            if d == 0.0 {
                break;
            }
            r -= eval_comp(c, r) / d;
        }
        r
    }

    /// Error of `x` against the reference root, in ulps of the reference, and the root's
    /// condition number `Σ|c_i||r|^i / (|r| |p'(r)|)`.
    fn ulps_and_cond(c: &[f64], x: f64) -> (f64, f64) {
        let r = reference_root(c, x);
        let ulp = r.abs() * f64::EPSILON;
        let dc: Vec<f64> = (1..c.len()).map(|i| c[i] * i as f64).collect();
        let s: f64 = c
            .iter()
            .enumerate()
            .map(|(i, ci)| ci.abs() * r.abs().powi(i as i32))
            .sum();
        ((x - r).abs() / ulp, s / (r.abs() * eval(&dc, r).abs()))
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
    }

    fn assert_roots(got: Roots, want: &[f64], tol: f64) {
        assert_eq!(got.len(), want.len(), "got {got:?}, want {want:?}");
        for (g, w) in got.iter().zip(want) {
            assert!(
                (g - w).abs() <= tol * w.abs().max(1e-300),
                "got {got:?}, want {want:?}"
            );
        }
    }

    /// Relative residual `|p(x)| / Σ|c_i||x|^i`.
    fn resid(c: &[f64], x: f64) -> f64 {
        let s: f64 = c
            .iter()
            .enumerate()
            .map(|(i, ci)| ci.abs() * x.abs().powi(i as i32))
            .sum();
        if s == 0.0 { 0.0 } else { eval(c, x).abs() / s }
    }

    #[test]
    fn roots_struct_and_eval() {
        let r = real_roots(&[-2.0, 1.0]);
        assert_eq!(r.as_slice(), &[2.0]);
        assert_eq!(r.len(), 1);
        assert!(!r.is_empty());
        assert_eq!(r.iter().collect::<Vec<_>>(), vec![2.0]);
        assert!(Roots::default().is_empty());
        assert_eq!(eval(&[], 3.0), 0.0);
        assert_eq!(eval(&[1.0, 2.0, 3.0], 2.0), 17.0);
        assert_eq!(eval(&[4.0, 0.0, -5.0, 0.0, 1.0], 2.0), 0.0);
    }

    #[test]
    fn known_roots_random() {
        let mut rng = Rng::new(0x1234_5678);
        let mut max_err = 0.0f64;
        let mut max_ulps_wc = 0.0f64; // well-conditioned roots (cond <= 10)
        let mut max_ulps_rel = 0.0f64; // ulps / (1 + cond)
        let mut cases = 0;
        for deg in 1..=4usize {
            // Keep the spread of coefficients within the 1e-14 negligible-leading rule.
            let emax = (12 / deg).min(6) as f64;
            let mut done = 0;
            while done < 5000 {
                let rs = 10f64.powf(rng.range(-emax, emax));
                let lead = rng.sign() * 10f64.powf(rng.range(-6.0, 6.0));
                let mut r: Vec<f64> = (0..deg)
                    .map(|_| rng.sign() * rs * rng.range(0.1, 1.0))
                    .collect();
                r.sort_by(f64::total_cmp);
                if r.windows(2).any(|w| w[1] - w[0] < 0.05 * rs) {
                    continue;
                }
                done += 1;
                let c = from_roots(&r, lead);
                let got = real_roots(&c);
                assert_eq!(got.len(), deg, "roots {r:?}, coeffs {c:?}, got {got:?}");
                for (g, w) in got.iter().zip(&r) {
                    let e = rel(g, *w);
                    assert!(e <= 1e-9, "roots {r:?}, got {got:?}");
                    max_err = max_err.max(e);
                    // Against the exact root of the rounded coefficients.
                    let (ulps, cond) = ulps_and_cond(&c, g);
                    assert!(
                        ulps <= 4.0 + 4.0 * cond,
                        "{c:?}: {g} is {ulps} ulps off, cond {cond}"
                    );
                    max_ulps_rel = max_ulps_rel.max(ulps / (1.0 + cond));
                    if cond <= 10.0 {
                        max_ulps_wc = max_ulps_wc.max(ulps);
                    }
                }
                // Interval exactly [r_first, r_last]: both ends included.
                let got = real_roots_in(&c, r[0], r[deg - 1]);
                assert_eq!(got.len(), deg, "roots {r:?}, clipped, got {got:?}");
                // An interval strictly between roots excludes the outer ones.
                if deg >= 3 {
                    let lo = 0.5 * (r[0] + r[1]);
                    let hi = 0.5 * (r[deg - 2] + r[deg - 1]);
                    let got = real_roots_in(&c, lo, hi);
                    assert_eq!(got.len(), deg - 2, "roots {r:?}, inner, got {got:?}");
                }
                cases += 1;
            }
        }
        println!(
            "known_roots_random: {cases} cases, max relative error vs the constructed roots \
             {max_err:e}; vs the exact roots of the rounded coefficients: {max_ulps_wc} ulps \
             (cond <= 10), max ulps / (1 + cond) = {max_ulps_rel:.2}"
        );
    }

    #[test]
    fn multiple_roots() {
        // (x-1)^2 (x-2)(x+3)
        let c = from_roots(&[1.0, 1.0, 2.0, -3.0], 1.0);
        assert_roots(real_roots(&c), &[-3.0, 1.0, 2.0], 1e-9);
        // (x-1)^3 (x+2)
        let c = from_roots(&[1.0, 1.0, 1.0, -2.0], 1.0);
        assert_roots(real_roots(&c), &[-2.0, 1.0], 1e-9);
        // (x-0.5)^4
        let c = from_roots(&[0.5; 4], 1.0);
        assert_roots(real_roots(&c), &[0.5], 1e-9);
        // (x-3)^2 (x+1)^2, scaled
        let c = from_roots(&[3.0, 3.0, -1.0, -1.0], -2.5e4);
        assert_roots(real_roots(&c), &[-1.0, 3.0], 1e-9);
        // Double root of a quadratic and a cubic.
        assert_roots(real_roots(&[1.0, -2.0, 1.0]), &[1.0], 1e-15);
        assert_roots(real_roots(&from_roots(&[2.0; 3], 1.0)), &[2.0], 1e-9);
        // Double root at zero (deflated exactly) and on the interval end.
        assert_roots(real_roots(&[0.0, 0.0, -1.0, 1.0]), &[0.0, 1.0], 0.0);
        let c = from_roots(&[1.0, 1.0, 2.0, -3.0], 1.0);
        assert_roots(real_roots_in(&c, 1.0, 1.5), &[1.0], 1e-9);
        assert_roots(real_roots_in(&c, 0.0, 1.0), &[1.0], 1e-9);
    }

    #[test]
    fn random_multiple_roots_reported_once() {
        let mut rng = Rng::new(99);
        let mut max_err = 0.0f64;
        for _ in 0..3000 {
            let rs = 10f64.powf(rng.range(-2.0, 2.0));
            let a = rng.sign() * rs * rng.range(0.1, 1.0);
            let b = rng.sign() * rs * rng.range(0.1, 1.0);
            let e = rng.sign() * rs * rng.range(0.1, 1.0);
            if (a - b).abs() < 0.05 * rs || (a - e).abs() < 0.05 * rs || (b - e).abs() < 0.05 * rs {
                continue;
            }
            let lead = rng.sign() * 10f64.powf(rng.range(-3.0, 3.0));
            // Double a, simple b, e.
            let c = from_roots(&[a, a, b, e], lead);
            let got = real_roots(&c);
            let mut want = [a, b, e];
            want.sort_by(f64::total_cmp);
            assert_eq!(got.len(), 3, "double {a}, simple {b} {e}: got {got:?}");
            for (g, w) in got.iter().zip(&want) {
                let tol = if *w == a { 1e-6 } else { 1e-9 };
                assert!(rel(g, *w) <= tol, "double {a}, simple {b} {e}: got {got:?}");
                if *w == a {
                    max_err = max_err.max(rel(g, *w));
                }
            }
            // Double a and double b (tangent at both).
            let c = from_roots(&[a, a, b, b], lead);
            let got = real_roots(&c);
            let mut want = [a, b];
            want.sort_by(f64::total_cmp);
            assert_eq!(got.len(), 2, "doubles {a} {b}: got {got:?}");
            for (g, w) in got.iter().zip(&want) {
                assert!(rel(g, *w) <= 1e-6, "doubles {a} {b}: got {got:?}");
            }
            // Triple a, simple b.
            let c = from_roots(&[a, a, a, b], lead);
            let got = real_roots(&c);
            assert!(
                (1..=2).contains(&got.len())
                    && got.iter().any(|g| rel(g, a) <= 1e-4)
                    && got.iter().any(|g| rel(g, b) <= 1e-9),
                "triple {a}, simple {b}: got {got:?}"
            );
            // Tangency with a complex pair: (x-a)^2 (x^2 + b^2).
            let c = from_roots(&[a, a], lead);
            let c = [c[0] * b * b, c[1] * b * b, c[0] + c[2] * b * b, c[1], c[2]];
            let got = real_roots(&c);
            assert!(
                got.len() == 1 && rel(got.as_slice()[0], a) <= 1e-6,
                "{got:?} vs {a}"
            );
        }
        println!("random double roots: max relative error {max_err:e}");
    }

    #[test]
    fn special_polynomials() {
        assert_roots(
            real_roots(&[4.0, 0.0, -5.0, 0.0, 1.0]),
            &[-2.0, -1.0, 1.0, 2.0],
            1e-15,
        );
        assert!(real_roots(&[1.0, 0.0, 0.0, 0.0, 1.0]).is_empty());
        assert!(real_roots(&[1.0, 0.0, 1.0]).is_empty());
        // Negligible leading coefficient lowers the degree.
        assert_roots(
            real_roots(&[-1.0, 0.0, 1.0, 0.0, 1e-18]),
            &[-1.0, 1.0],
            1e-15,
        );
        assert_roots(real_roots(&[-2.0, 1.0, 1e-15 * 0.5]), &[2.0], 1e-15);
        // Small but not negligible: both roots of 1e-12 x^2 + x - 1 (≈ 1 and ≈ -1e12).
        let r = real_roots(&[-1.0, 1.0, 1e-12]);
        assert_eq!(r.len(), 2);
        assert!(rel(r.as_slice()[0], -1e12 - 1.0) < 1e-12 && rel(r.as_slice()[1], 1.0) < 1e-11);
        // Zero, all-negligible and constant polynomials.
        assert!(real_roots(&[]).is_empty());
        assert!(real_roots(&[0.0; 5]).is_empty());
        assert!(real_roots(&[0.0]).is_empty());
        assert!(real_roots(&[3.0]).is_empty());
        assert!(real_roots(&[3.0, 1e-20, 0.0, 1e-16]).is_empty());
        // Pure powers: root 0 once.
        assert_roots(real_roots(&[0.0, 0.0, 0.0, 0.0, 2.0]), &[0.0], 0.0);
        assert_roots(real_roots(&[0.0, 5.0]), &[0.0], 0.0);
        // Trailing zeros beyond degree 4 are fine; a true degree 5 gives nothing.
        assert_roots(
            real_roots(&[-1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            &[1.0],
            0.0,
        );
        assert!(real_roots(&[-1.0, 0.0, 0.0, 0.0, 0.0, 1.0]).is_empty());
        // Tiny roots and huge coefficients.
        assert_roots(real_roots(&[1e-30, 1.0]), &[-1e-30], 1e-15);
        // 1e-10 is negligible next to 1e300: a constant, no roots.
        assert!(real_roots(&[-1e300, 1e-10]).is_empty());
        let c = from_roots(&[1e-150, -3e-150], 1.0);
        assert_roots(real_roots(&c), &[-3e-150, 1e-150], 1e-14);
        let c = from_roots(&[1e-150, -3e-150], 1e200);
        assert_roots(real_roots(&c), &[-3e-150, 1e-150], 1e-14);
        let c = from_roots(&[1.0, 2.0, 3.0, 4.0], 1e300);
        assert_roots(real_roots(&c), &[1.0, 2.0, 3.0, 4.0], 1e-13);
        let c = from_roots(&[1.0, 2.0, 3.0, 4.0], 1e-300);
        assert_roots(real_roots(&c), &[1.0, 2.0, 3.0, 4.0], 1e-13);
        // Near-double roots: resolvable pair, and pair at the noise level (once).
        let r = real_roots(&[1.0 - 1e-10, -2.0, 1.0]); // (x-1)^2 - 1e-10
        assert_roots(r, &[1.0 - 1e-5, 1.0 + 1e-5], 1e-10);
        let r = real_roots(&[1.0 - 1e-15, -2.0, 1.0, 0.0]);
        assert_roots(r, &[1.0], 1e-7);
        let r = real_roots(&[1.0 + 1e-12, -2.0, 1.0]); // (x-1)^2 + 1e-12: tangency-like
        assert_roots(r, &[1.0], 1e-15);
        assert!(real_roots(&[1.0 + 1e-6, -2.0, 1.0]).is_empty());
    }

    #[test]
    fn interval_clipping() {
        let c = [-6.0, 11.0, -6.0, 1.0]; // (x-1)(x-2)(x-3)
        assert_roots(real_roots_in(&c, 1.0, 3.0), &[1.0, 2.0, 3.0], 1e-15);
        assert_roots(real_roots_in(&c, 1.5, 2.5), &[2.0], 1e-15);
        assert_roots(real_roots_in(&c, 2.0, 2.0), &[2.0], 0.0);
        assert!(real_roots_in(&c, 2.1, 2.1).is_empty());
        assert_roots(real_roots_in(&c, 2.5, 3.0), &[3.0], 0.0);
        assert_roots(real_roots_in(&c, f64::NEG_INFINITY, 1.0), &[1.0], 0.0);
        assert_roots(real_roots_in(&c, 3.0, f64::INFINITY), &[3.0], 0.0);
        assert!(real_roots_in(&c, 3.5, f64::INFINITY).is_empty());
        assert!(real_roots_in(&c, 2.5, 2.4).is_empty());
        assert!(real_roots_in(&c, f64::INFINITY, f64::INFINITY).is_empty());
        assert_roots(real_roots_in(&c, -1e300, 1e300), &[1.0, 2.0, 3.0], 1e-15);
        assert_roots(real_roots_in(&c, -1e40, 1e40), &[1.0, 2.0, 3.0], 1e-15);
        // Inexact roots on the ends.
        let c = from_roots(&[0.1, 0.7, 0.3, -0.9], 3.0);
        assert_roots(real_roots_in(&c, 0.1, 0.7), &[0.1, 0.3, 0.7], 1e-14);
        assert_roots(real_roots_in(&c, -0.9, 0.1), &[-0.9, 0.1], 1e-14);
        let c = from_roots(&[0.1, 0.7], 3.0);
        assert_roots(real_roots_in(&c, 0.1, 0.7), &[0.1, 0.7], 1e-14);
        assert_roots(real_roots_in(&[-0.3, 3.0], 0.1, 0.1), &[0.1], 1e-14);
        // Zero root clipped.
        assert!(real_roots_in(&[0.0, -1.0, 1.0], 0.5, 2.0).as_slice() == [1.0]);
    }

    #[test]
    fn bad_inputs_never_panic() {
        let c = [-6.0, 11.0, -6.0, 1.0];
        assert!(real_roots_in(&c, f64::NAN, 1.0).is_empty());
        assert!(real_roots_in(&c, 0.0, f64::NAN).is_empty());
        assert!(real_roots(&[1.0, f64::NAN]).is_empty());
        assert!(real_roots(&[1.0, f64::INFINITY, 1.0]).is_empty());
        assert!(real_roots(&[f64::NEG_INFINITY]).is_empty());
        assert!(real_roots(&[f64::MIN_POSITIVE * 1e-10, -5e-324]).len() == 1);
        assert!(real_roots(&[f64::MAX, -f64::MAX, f64::MAX, -f64::MAX, f64::MAX]).is_empty());
        let r = real_roots(&[-f64::MAX, 0.0, f64::MAX]);
        assert_roots(r, &[-1.0, 1.0], 1e-15);
    }

    /// Real eigenvalues of the companion matrix (nalgebra Schur, capped at 1000 iterations),
    /// compared with ours on `n` random quartics of three families (uniform coefficients,
    /// coefficients of spread magnitudes, products of random real factors): every Schur
    /// eigenvalue with |Im| < 1e-7 that is separated from the others must be found, every
    /// reported root must have a tiny residual. Returns (checked, separated real roots, max
    /// distance to the Schur root, max residual).
    fn schur_cross_check(n: usize, seed: u64) -> (usize, usize, f64, f64) {
        use nalgebra::{Matrix4, Schur};
        let mut rng = Rng::new(seed);
        let (mut checked, mut schur_roots) = (0usize, 0usize);
        let mut max_err = 0.0f64;
        let mut max_resid = 0.0f64;
        for inst in 0..n {
            let mut c = [0.0; 5];
            for ci in c.iter_mut() {
                *ci = rng.range(-1.0, 1.0);
                if inst % 3 == 1 {
                    *ci *= 10f64.powf(rng.range(-3.0, 3.0));
                }
            }
            if inst % 3 == 2 {
                let r: Vec<f64> = (0..4).map(|_| rng.range(-3.0, 3.0)).collect();
                let p = from_roots(&r, rng.range(0.5, 2.0) * rng.sign());
                c.copy_from_slice(&p);
            }
            if c[4].abs() < 1e-3 {
                continue;
            }
            let got = real_roots(&c);
            for x in got.iter() {
                let e = resid(&c, x);
                assert!(e <= 1e-9, "coeffs {c:?}: root {x} residual {e}");
                max_resid = max_resid.max(e);
            }
            let k = |i: usize| -c[i] / c[4];
            #[rustfmt::skip]
            let m = Matrix4::new(
                0.0, 0.0, 0.0, k(0),
                1.0, 0.0, 0.0, k(1),
                0.0, 1.0, 0.0, k(2),
                0.0, 0.0, 1.0, k(3),
            );
            let Some(s) = Schur::try_new(m, f64::EPSILON, 1000) else {
                continue;
            };
            let ev = s.complex_eigenvalues();
            checked += 1;
            for (i, z) in ev.iter().enumerate() {
                let size = z.re.abs().max(1.0);
                if z.im.abs() >= 1e-7 * size {
                    continue;
                }
                let separated = ev
                    .iter()
                    .enumerate()
                    .all(|(k, w)| k == i || (w - z).norm() > 1e-3 * size);
                if !separated {
                    continue;
                }
                schur_roots += 1;
                let best = got
                    .iter()
                    .map(|x| (x - z.re).abs() / size)
                    .fold(f64::INFINITY, f64::min);
                assert!(best <= 1e-8, "coeffs {c:?}: Schur root {z}, ours {got:?}");
                max_err = max_err.max(best);
            }
        }
        (checked, schur_roots, max_err, max_resid)
    }

    /// Schur cross-check, sized for the debug profile (nalgebra's Schur costs ~0.35 ms per
    /// 4×4 matrix unoptimised); `cross_check_against_schur_full` runs 20,000 instances, and
    /// `cross_check_sign_changes` checks 12,000 more quartics against an independent oracle.
    #[test]
    fn cross_check_against_schur() {
        let (checked, roots, err, res) = schur_cross_check(1_500, 2024);
        assert!(checked > 1_300);
        println!(
            "schur: {checked} quartics, {roots} separated real roots, \
             max |ours - schur| / max(1,|x|) = {err:e}, max residual {res:e}"
        );
    }

    /// The full Schur cross-check (20,000 random quartics); about 7 s in debug, 0.1 s with
    /// `--release`: `cargo test --release --lib poly -- --ignored`.
    #[test]
    #[ignore]
    fn cross_check_against_schur_full() {
        let (checked, roots, err, res) = schur_cross_check(20_000, 7);
        assert!(checked > 19_000);
        println!(
            "schur (full): {checked} quartics, {roots} separated real roots, \
             max |ours - schur| / max(1,|x|) = {err:e}, max residual {res:e}"
        );
    }

    /// 12,000 random quartics (the three families of the Schur check) against an oracle that
    /// shares nothing with the solver: compensated evaluation on a grid of 129 points over
    /// Cauchy's root bound. Every grid cell whose ends have certified opposite signs (|p| well
    /// above rounding) holds a real root, and a reported root must lie in it.
    #[test]
    fn cross_check_sign_changes() {
        let mut rng = Rng::new(4242);
        let (mut cells, mut instances) = (0usize, 0usize);
        for inst in 0..12_000 {
            let mut c = [0.0; 5];
            for ci in c.iter_mut() {
                *ci = rng.range(-1.0, 1.0);
                if inst % 3 == 1 {
                    *ci *= 10f64.powf(rng.range(-3.0, 3.0));
                }
            }
            if inst % 3 == 2 {
                let r: Vec<f64> = (0..4).map(|_| rng.range(-3.0, 3.0)).collect();
                let p = from_roots(&r, rng.range(0.5, 2.0) * rng.sign());
                c.copy_from_slice(&p);
            }
            if c[4].abs() < 1e-3 {
                continue;
            }
            instances += 1;
            let got = real_roots(&c);
            let bound = 1.0 + c[..4].iter().map(|x| (x / c[4]).abs()).fold(0.0, f64::max);
            let n = 128;
            let grid = |k: usize| bound * (2.0 * k as f64 / n as f64 - 1.0);
            let certified = |x: f64| {
                let v = eval_comp(&c, x);
                let s: f64 = (0..5).map(|i| c[i].abs() * x.abs().powi(i as i32)).sum();
                if v.abs() > 1e-12 * s { v.signum() } else { 0.0 }
            };
            let mut prev = certified(grid(0));
            for k in 1..=n {
                let (a, b) = (grid(k - 1), grid(k));
                let cur = certified(b);
                if prev * cur < 0.0 {
                    cells += 1;
                    assert!(
                        got.iter().any(|x| x >= a && x <= b),
                        "coeffs {c:?}: sign change in [{a}, {b}], roots {got:?}"
                    );
                }
                if cur != 0.0 {
                    prev = cur;
                }
            }
        }
        assert!(instances > 10_000);
        println!("sign-change oracle: {instances} quartics, {cells} certified cells, none missed");
    }

    /// Narrow intervals around, next to and exactly on known roots (the quick Taylor decisions
    /// on finite intervals must never drop a root).
    #[test]
    fn narrow_intervals() {
        let mut rng = Rng::new(31);
        for _ in 0..4000 {
            let deg = 3 + (rng.next_u64() % 2) as usize;
            let mut r: Vec<f64> = (0..deg).map(|_| rng.sign() * rng.range(0.1, 3.0)).collect();
            r.sort_by(f64::total_cmp);
            if r.windows(2).any(|w| w[1] - w[0] < 0.05) {
                continue;
            }
            let c = from_roots(&r, rng.sign() * 10f64.powf(rng.range(-3.0, 3.0)));
            let k = (rng.next_u64() % deg as u64) as usize;
            // The root of the rounded coefficients (rounding moves it from r[k]).
            let x = reference_root(&c, r[k]);
            let (_, cond) = ulps_and_cond(&c, x);
            // Attainable accuracy: a few ulps times the condition number.
            let tol = (4.0 + 8.0 * cond) * f64::EPSILON * x.abs();
            let d = (x.abs() * 10f64.powf(rng.range(-11.0, -2.0))).max(4.0 * tol);
            let found = |lo: f64, hi: f64| {
                let got = real_roots_in(&c, lo, hi);
                assert!(
                    got.iter().all(|g| g >= lo && g <= hi),
                    "{got:?} outside [{lo}, {hi}]"
                );
                got.iter().any(|g| (g - x).abs() <= tol)
            };
            assert!(
                found(x - d, x + d),
                "root {x} in [x - {d}, x + {d}], roots {r:?}"
            );
            assert!(
                found(x - d * rng.unit(), x + d),
                "root {x} near the left end"
            );
            assert!(
                found(x - d, x + d * rng.unit()),
                "root {x} near the right end"
            );
            assert!(found(x, x + d) && found(x - d, x), "root {x} on an end");
            // An interval next to the root, without it (nor any other root): nothing.
            let (lo, hi) = (x + 2.0 * d, x + 3.0 * d);
            if r.iter().all(|&y| y < lo - d || y > hi + d) {
                let got = real_roots_in(&c, lo, hi);
                assert!(got.is_empty(), "no root in [{lo}, {hi}] for {r:?}: {got:?}");
            }
        }
    }

    /// Roots of very different magnitudes (a small leading coefficient) together with a close
    /// pair: the closed-form cubic for the critical points loses the pair to cancellation, the
    /// deflation must not.
    #[test]
    fn disparate_magnitudes_and_close_pairs() {
        // c4 x^4 + (x - 1)(x - 1.01)(x + 2): roots ≈ -1/c4, -2, 1, 1.01.
        for c4 in [1e-13, 1e-11, 1e-9] {
            let mut c = from_roots(&[1.0, 1.01, -2.0], 1.0);
            c.push(c4);
            let got = real_roots(&c);
            assert_eq!(got.len(), 4, "c4 = {c4}: {got:?}");
            assert!(rel(got.as_slice()[0], -1.0 / c4) < 1e-6, "{got:?}");
            for (g, w) in got.as_slice()[1..].iter().zip([-2.0, 1.0, 1.01]) {
                assert!((g - w).abs() < 1e-6, "c4 = {c4}: {got:?}");
            }
        }
        let mut rng = Rng::new(77);
        let mut max_pair = 0.0f64;
        for _ in 0..4000 {
            let big = rng.sign() * 10f64.powf(rng.range(3.0, 12.0));
            let a = rng.sign() * rng.range(0.5, 2.0);
            let b = rng.sign() * rng.range(0.5, 2.0);
            if (a - b).abs() < 0.1 {
                continue;
            }
            let sep = 10f64.powf(rng.range(-5.0, -2.0));
            let lead = rng.sign() * 10f64.powf(rng.range(-3.0, 3.0));
            let c = from_roots(&[big, a, a + sep, b], lead);
            let got = real_roots(&c);
            let mut want = [big, a, a + sep, b];
            want.sort_by(f64::total_cmp);
            assert_eq!(got.len(), 4, "roots {want:?}: got {got:?}");
            for (g, w) in got.iter().zip(&want) {
                let e = (g - w).abs();
                if *w == a || *w == a + sep {
                    assert!(e <= 0.05 * sep, "roots {want:?}: got {got:?}");
                    max_pair = max_pair.max(e / sep);
                } else {
                    assert!(e <= 1e-9 * w.abs(), "roots {want:?}: got {got:?}");
                }
            }
        }
        println!("close pairs next to a huge root: max error / separation {max_pair:e}");
    }

    /// Inputs the fuzzer and a wide-range probe found, each once a wrong root: a bracket of
    /// 1e25 that Halley's iteration could not close in the step budget, Halley's step
    /// underflowing to 0, a cancellation taken for convergence, a solve started on a critical
    /// point, an overflowing ratio in the root bound, an underflowing discriminant.
    #[test]
    fn regressions_from_fuzzing() {
        // Halley's budget on a huge bracket (was -341.99).
        let c = [
            1.0,
            -4.439_381_047_236_951_6e-100,
            0.0,
            1.0,
            -86.596_485_848_769_6,
        ];
        let want = real_roots_in(&[1.0, 0.0, 0.0, 1.0, c[4]], -1e6, 1e6);
        assert_eq!(want.len(), 2);
        assert_roots(
            real_roots_in(&c, -9.989_143_605_586_797e24, 85_568_076.737_386_67),
            want.as_slice(),
            1e-12,
        );
        // y⁴ + y³/2 + 2^-604: the small root -2^-201 (was -5.6e-91: Halley's step underflowed).
        let c = [2f64.powi(-604), 0.0, 0.0, 0.5, 1.0];
        let r = real_roots(&c);
        assert_eq!(r.len(), 2, "{r:?}");
        assert!(rel(r.as_slice()[1], -(2f64.powi(-201))) < 1e-12, "{r:?}");
        assert!(rel(r.as_slice()[0], -0.5) < 1e-12, "{r:?}");
        // A root 1e-83 approached from 1e-20 (was 3e-36, after the rescaling: -1 in x).
        let c = [
            7.733_934_321_786_207e-82,
            1.693_921_706_189_69e-34,
            0.0,
            -1.715_322_150_199_819_7e-104,
            4.949_862_646_054_144e-199,
        ];
        let r = real_roots_in(&c, -7.261_821_948_814_647e32, 2.485_661_734_895_566e38);
        assert_eq!(r.len(), 2, "{r:?}");
        assert!(rel(r.as_slice()[0], -c[0] / c[1]) < 1e-12, "{r:?}");
        assert!(rel(r.as_slice()[1], (c[1] / -c[3]).sqrt()) < 1e-12, "{r:?}");
        // A solve started on the critical point 6e-10 stopped there (x = 1.29 was reported).
        let c = [
            -5.780_784_435_112_252e-250,
            0.0,
            -5.295_115_237_294_618e-284,
            0.0,
            1.597_007_921_125_004e-284,
        ];
        let (b, k): (f64, f64) = (c[2] / c[4], c[0] / c[4]); // x² = u: u² + b u + k = 0
        let u = 0.5 * (-b + (b * b - 4.0 * k).sqrt());
        assert_roots(
            real_roots_in(&c, 3.011_663_967_241_502_5e-54, 5.786e16),
            &[u.sqrt()],
            1e-12,
        );
        // 1e-323 x⁴ + 1.2e-72 has no real root (the bound's 1/c4 overflowed; 0 was reported).
        assert!(
            real_roots_in(
                &[1.207_974_279_920_337_4e-72, 0.0, 0.0, 0.0, 1e-323],
                -9.5e52,
                8.5e64
            )
            .is_empty()
        );
        // x² (4.3e-84 x² - 6.1e-261 x - 7e-251): roots 0 and ±4e-84, none in [-5.7e70, -29]
        // (the discriminant underflowed: -2.3e10 was reported).
        let c = [
            0.0,
            0.0,
            -6.980_397_905_400_005_6e-251,
            -6.095_580_730_762_176e-261,
            4.259_207_882_644_05e-84,
        ];
        assert!(real_roots_in(&c, -5.7e70, -29.068_886_896_932_767).is_empty());
        let r = real_roots(&c);
        let s = (-c[2] / c[4]).sqrt();
        assert_roots(r, &[-s, 0.0, s], 1e-9);
    }

    /// Coefficients of independent magnitudes from 1e-330 to 1 (subnormals, zeros) on intervals
    /// up to 1e100 wide: every reported root lies in the interval and is a root (relative
    /// residual), the fuzz target's invariant at a scale it rarely reaches.
    #[test]
    fn wide_range_coefficients_give_only_roots() {
        let mut rng = Rng::new(7);
        let n = if cfg!(debug_assertions) {
            100_000
        } else {
            1_000_000
        };
        for _ in 0..n {
            let mut c = [0.0; 5];
            for ci in &mut c {
                if rng.below(4) != 0 {
                    let e = -(rng.below(330) as i32) + 300 * rng.below(2) as i32;
                    *ci = rng.range(-1.0, 1.0) * 10f64.powi(e.min(0));
                }
            }
            let a = rng.range(-1.0, 1.0) * 10f64.powi(rng.below(200) as i32 - 100);
            let b = rng.range(-1.0, 1.0) * 10f64.powi(rng.below(200) as i32 - 100);
            let (lo, hi) = (a.min(b), a.max(b));
            let size: f64 = c
                .iter()
                .map(|x| x.abs())
                .sum::<f64>()
                .max(f64::MIN_POSITIVE);
            for x in real_roots_in(&c, lo, hi).iter() {
                assert!(x >= lo && x <= hi, "{c:?} on [{lo}, {hi}]: {x} outside");
                let v = eval(&c, x).abs() / (size * (1.0 + x.abs()).powi(4));
                assert!(
                    v.is_nan() || v < 1e-6,
                    "{c:?} on [{lo}, {hi}]: {x} is not a root ({v})"
                );
            }
        }
    }

    /// Known roots spread over 1e-40 … 1e40 with a leading coefficient from 1e-200 to 1e100:
    /// every root is found, to 1e-9 relative.
    #[test]
    fn roots_spread_over_eighty_decades_are_all_found() {
        let mut rng = Rng::new(11);
        let n = if cfg!(debug_assertions) {
            5_000
        } else {
            50_000
        };
        for _ in 0..n {
            let d = 2 + rng.below(3);
            let mut want: Vec<f64> = (0..d)
                .map(|_| rng.sign() * rng.range(1.0, 2.0) * 10f64.powi(rng.below(81) as i32 - 40))
                .collect();
            want.sort_by(f64::total_cmp);
            // Well separated roots only (a close pair is a conditioning test, not this one).
            if want
                .windows(2)
                .any(|w| (w[1] - w[0]).abs() < 0.5 * w[0].abs().max(w[1].abs()))
            {
                continue;
            }
            let lead = rng.sign() * 10f64.powi(rng.below(301) as i32 - 200);
            let c = from_roots(&want, lead);
            if c.iter()
                .any(|x| !x.is_finite() || (*x != 0.0 && x.abs() < 1e-290))
            {
                continue;
            }
            let got = real_roots_in(&c, -1e41, 1e41);
            assert_roots(got, &want, 1e-9);
        }
    }
}
