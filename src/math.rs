//! Named tolerances and small numeric helpers, in one place.
//!
//! Every comparison against a tolerance in the crate goes through a constant defined here, so
//! that a reader can see, and a test can pin, what "zero", "strictly inside" or "on the
//! boundary" means.

/// A quality at or below this fraction of the largest Q the grasp's scale allows is *not* force
/// closure: the origin must be strictly inside the wrench polytope by more than
/// [`force_closure_eps`]. Tested right at the boundary in `quality` and `range`.
pub const EPS_FORCE_CLOSURE: f64 = 1e-12;

/// The force-closure threshold on Q for wrenches whose largest |τ| is `torque_scale`:
/// `max(EPS_FORCE_CLOSURE · min(1, torque_scale), EPS_Q_RESOLUTION)`.
///
/// Why relative to `min(1, T)`: every wrench `(cos α, sin α, τ)` has a unit force and
/// `|τ| ≤ T`, so the polytope lies in the slab `|τ| ≤ T` inside the unit cylinder, and the
/// inscribed ball has `Q ≤ min(1, T)` (Lemma 1 gives `Q ≤ Q_f ≤ 1`). The threshold is
/// therefore the same fraction of the largest possible Q at every scale of the torques; with
/// tiny torques (a part drawn in metres with λ = 1e9, say) a good grasp has Q ~ T, and an
/// absolute threshold would call it "no force closure". It is also the scale of the rounding
/// error of D (eq. (3)): the numerator's terms are O(T), the denominator O(max(1, T)).
///
/// The floor [`EPS_Q_RESOLUTION`] is absolute: the force components `cos α`, `sin α` are
/// themselves rounded (by up to ε/2), and Q is 1-Lipschitz in the wrenches, so a Q of a few ε
/// cannot be told from 0 in double precision whatever the torques.
#[inline]
pub fn force_closure_eps(torque_scale: f64) -> f64 {
    let rel = if torque_scale.is_finite() {
        EPS_FORCE_CLOSURE * torque_scale.min(1.0)
    } else {
        EPS_FORCE_CLOSURE
    };
    rel.max(EPS_Q_RESOLUTION)
}

/// The smallest Q that double precision resolves for unit forces: 64 ε ≈ 1.4e-14 (see
/// [`force_closure_eps`]).
pub const EPS_Q_RESOLUTION: f64 = 64.0 * f64::EPSILON;

/// The largest |τ| of a set of torques (0 for none).
#[inline]
pub fn torque_scale(taus: impl IntoIterator<Item = f64>) -> f64 {
    taus.into_iter().fold(0.0, |m, t| m.max(t.abs()))
}

/// Two quality values closer than this (relative to the larger, with an absolute floor of the
/// same size) are treated as equal when deciding ties and plateaus.
pub const EPS_QUALITY: f64 = 1e-12;

/// Relative tolerance used when deciding that a linear coefficient (e.g. the τ4 slope of a
/// determinant) is zero, relative to the size of the terms it was computed from.
pub const EPS_COEFF: f64 = 1e-13;

/// Relative tolerance (to the polygon's size: the diagonal of its bounding box,
/// [`crate::geometry::polygon::Polygon::diameter_scale`]) for a `point` to count as lying on
/// the boundary. Relative, so that a part drawn in millimetres or in metres accepts and
/// rejects the same points. 1e-9 is far above the rounding of a point computed on an edge in
/// double precision (~1e-16 relative, times a few operations) and of coordinates printed with
/// 10 significant digits or more, and far below any real gap (1 µm on a 1-km part); the snap
/// it allows moves a torque by ~1e-9 relative, below every printed digit of Q.
pub const EPS_ON_BOUNDARY: f64 = 1e-9;

/// Two force directions whose angles differ by less than this (radians) are parallel: the force
/// polygon degenerates (two fingers on one edge, or the fourth finger parallel to a fixed one).
pub const EPS_PARALLEL: f64 = 1e-12;

/// 2D cross product `a × b`.
#[inline]
pub fn cross2(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// `a - b` for 2D points.
#[inline]
pub fn sub2(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

/// 3D cross product.
#[inline]
pub fn cross3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// 3D dot product.
#[inline]
pub fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `a - b` for 3D points.
#[inline]
pub fn sub3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Euclidean norm of a 3D vector.
#[inline]
pub fn norm3(a: [f64; 3]) -> f64 {
    dot3(a, a).sqrt()
}

/// Determinant of the 3×3 matrix with columns `a`, `b`, `c` (the triple product `a · (b × c)`).
#[inline]
pub fn det3(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    dot3(a, cross3(b, c))
}

/// Maps an angle to `[0, 2π)`.
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let r = a.rem_euclid(tau);
    if r >= tau { 0.0 } else { r }
}
