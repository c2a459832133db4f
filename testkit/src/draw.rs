//! Seeded generators shared by the integration tests and examples: random star-shaped
//! polygons, polynomials with known roots, and the wrench-space problems of `solve --verify`.

use crate::rng::Rng;
use std::f64::consts::TAU;

/// The vertices of a random star-shaped polygon of `n` vertices around `offset`: sorted random
/// angles, radii in [0.4, 1) times `size`. (Polar order around a point gives a simple polygon
/// unless a vertex lands on an edge's line; callers validate with `Polygon::new`.)
pub fn star(rng: &mut Rng, n: usize, size: f64, offset: [f64; 2]) -> Vec<[f64; 2]> {
    let mut ang: Vec<f64> = (0..n).map(|_| rng.range(0.0, TAU)).collect();
    ang.sort_by(f64::total_cmp);
    ang.iter()
        .map(|&a| {
            let r = size * rng.range(0.4, 1.0);
            [offset[0] + r * a.cos(), offset[1] + r * a.sin()]
        })
        .collect()
}

/// Ascending coefficients of `lead · Π (x − r_i)`.
pub fn from_roots(roots: &[f64], lead: f64) -> Vec<f64> {
    let mut c = vec![lead];
    for &x in roots {
        let mut n = vec![0.0; c.len() + 1];
        for (i, &ci) in c.iter().enumerate() {
            n[i + 1] += ci;
            n[i] -= x * ci;
        }
        c = n;
    }
    c
}

/// A seeded wrench-space problem (three fixed wrenches, the fourth edge's α and τ range) of
/// the tests and examples of `solve --verify`: with `Some(scale)`, random angles and torques
/// of that scale (torques and edge range scaled together); with `None`, a degenerate one
/// (angles on multiples of π/4, integer torques: coincident wrenches, parallel and opposite
/// forces). `None` when the draw is not a valid problem. The same draws as the library's copy
/// (`src/testing.rs`) that `method::verify`'s unit tests use, so `examples/verify_cost.rs` times
/// their problems.
pub fn fourth_finger(rng: &mut Rng, scale: Option<f64>) -> Option<grasp4::FourthFinger> {
    use grasp4::interval::Interval;
    use grasp4::{FourthFinger, Wrench};
    use std::f64::consts::{FRAC_PI_4, TAU};
    match scale {
        Some(scale) => {
            let lo = rng.range(-2.0, 1.0);
            FourthFinger::new(
                std::array::from_fn(|_| {
                    Wrench::new(rng.range(0.0, TAU), scale * rng.range(-1.5, 1.5))
                }),
                rng.range(0.0, TAU),
                Interval::new(scale * lo, scale * (lo + rng.range(0.2, 3.0))),
            )
            .ok()
        }
        None => {
            let lo = rng.below(5) as f64 - 3.0;
            FourthFinger::new(
                std::array::from_fn(|_| {
                    Wrench::new(rng.below(8) as f64 * FRAC_PI_4, rng.below(5) as f64 - 2.0)
                }),
                rng.below(8) as f64 * FRAC_PI_4,
                Interval::new(lo, lo + 1.0 + rng.below(3) as f64),
            )
            .ok()
        }
    }
}
