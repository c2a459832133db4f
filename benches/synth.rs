//! Benchmark of `grasp4 synth`'s core: certified (tol 1e-9) synthesis on seeded random
//! star-shaped polygons with 4, 6 and 8 edges. `cargo bench --bench synth`.
//! (The scaling table to 64 edges: `cargo run --release --example synth_scaling`.)

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use grasp4::polygon::Polygon;
use grasp4::synth::{SynthOptions, SynthProblem, synthesize};
use std::hint::black_box;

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

fn star(rng: &mut SplitMix, n: usize) -> SynthProblem {
    loop {
        let mut ang: Vec<f64> = (0..n).map(|_| rng.unit() * std::f64::consts::TAU).collect();
        ang.sort_by(f64::total_cmp);
        let gap = 0.2 * std::f64::consts::TAU / n as f64;
        if !(0..n).all(|i| {
            let d = if i + 1 < n {
                ang[i + 1] - ang[i]
            } else {
                ang[0] + std::f64::consts::TAU - ang[i]
            };
            d > gap
        }) {
            continue;
        }
        let v: Vec<[f64; 2]> = ang
            .iter()
            .map(|a| {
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

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("synth_certified_1e-9");
    g.sample_size(20);
    for n in [4usize, 6, 8] {
        let mut rng = SplitMix(0xB0B0 + n as u64);
        let set: Vec<SynthProblem> = (0..16).map(|_| star(&mut rng, n)).collect();
        g.bench_with_input(BenchmarkId::new("edges", n), &set, |b, set| {
            let mut k = 0;
            b.iter(|| {
                k = (k + 1) % set.len();
                black_box(synthesize(black_box(&set[k]), &SynthOptions::default()))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
