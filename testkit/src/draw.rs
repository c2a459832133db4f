//! Seeded generators shared by the integration tests: random star-shaped polygons and
//! polynomials with known roots.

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
