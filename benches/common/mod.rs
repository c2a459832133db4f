//! Seeded inputs shared by the benchmarks and `examples/synth_scaling.rs`.

#![allow(dead_code)]

use grasp4::geometry::polygon::Polygon;
use grasp4::synth::SynthProblem;

/// SplitMix64: reproducible from its seed.
pub struct SplitMix(pub u64);

impl SplitMix {
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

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
