//! How `grasp4 synth` scales with the number of edges: seeded random star-shaped polygons
//! (non-convex in general), certified to tol 1e-9, λ = 1, centre = centroid.
//!
//! `cargo run --release --example synth_scaling [-- POLYGONS_PER_SIZE]` prints the table of
//! docs/performance.md.

use grasp4::polygon::Polygon;
use grasp4::synth::{SynthOptions, SynthProblem, synthesize};
use std::time::Instant;

struct SplitMix(u64);
impl SplitMix {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A random star-shaped polygon with `n` vertices (angles at least 0.2·2π/n apart).
fn star(rng: &mut SplitMix, n: usize) -> Polygon {
    loop {
        let mut ang: Vec<f64> = (0..n).map(|_| rng.unit() * std::f64::consts::TAU).collect();
        ang.sort_by(f64::total_cmp);
        let min_gap = 0.2 * std::f64::consts::TAU / n as f64;
        let ok = (0..n).all(|i| {
            let d = if i + 1 < n {
                ang[i + 1] - ang[i]
            } else {
                ang[0] + std::f64::consts::TAU - ang[i]
            };
            d > min_gap
        });
        if !ok {
            continue;
        }
        let v: Vec<[f64; 2]> = ang
            .iter()
            .map(|a| {
                let r = 0.5 + 0.5 * rng.unit();
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        if let Ok(p) = Polygon::new(v) {
            return p;
        }
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let per: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(15);
    println!(
        "| edges | polygons | median time (ms) | max time (ms) | multisets (total) | median examined | median boxes | certified |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|");
    for n in [4usize, 5, 6, 8, 12, 16, 24, 32, 48, 64] {
        let mut rng = SplitMix(0x5EED_0000 + n as u64);
        let (mut times, mut examined, mut boxes) = (Vec::new(), Vec::new(), Vec::new());
        let (mut total, mut certified) = (0, 0);
        for _ in 0..per {
            let polygon = star(&mut rng, n);
            let center = polygon.centroid();
            let p = SynthProblem {
                polygon,
                lambda: 1.0,
                center,
                margin: 0.0,
            };
            let t = Instant::now();
            let r = synthesize(&p, &SynthOptions::default());
            times.push(t.elapsed().as_secs_f64() * 1e3);
            examined.push(r.edge_sets.examined as f64);
            boxes.push(r.boxes as f64);
            total = r.edge_sets.total;
            certified += r.certified as usize;
        }
        let max = times.iter().cloned().fold(0.0, f64::max);
        println!(
            "| {n} | {per} | {:.2} | {:.1} | {total} | {:.0} | {:.0} | {certified}/{per} |",
            median(&mut times),
            max,
            median(&mut examined),
            median(&mut boxes)
        );
    }
}
