//! Seeded inputs shared by the benchmarks and `examples/synth_scaling.rs`.

#![allow(dead_code)]

use grasp4::geometry::polygon::Polygon;
use grasp4::synth::SynthProblem;

/// The crate's seeded generator (SplitMix64), the one every test and benchmark draws from.
pub use grasp4::testing::Rng as SplitMix;

/// A random star-shaped (generally non-convex) polygon with `n` vertices: jittered angles
/// `(k + 0.8 u_k) 2π/n` (so consecutive vertices are at least 0.2·2π/n apart) at radii in
/// [0.5, 1], as a synthesis problem with λ = 1 and the centroid as centre. (Rejection sampling
/// of uniform angles, used before, never finishes for large n.)
pub fn star(rng: &mut SplitMix, n: usize) -> SynthProblem {
    let tau = std::f64::consts::TAU;
    loop {
        let v: Vec<[f64; 2]> = (0..n)
            .map(|k| {
                let a = (k as f64 + 0.8 * rng.unit()) * tau / n as f64;
                let r = 0.5 + 0.5 * rng.unit();
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        if let Ok(polygon) = Polygon::new(v) {
            let center = polygon.centroid();
            return SynthProblem {
                polygon,
                lambda: 1.0,
                center,
                margin: 0.0,
            };
        }
    }
}
