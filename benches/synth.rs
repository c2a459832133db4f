//! Benchmark of `grasp4 synth`'s core: certified (tol 1e-9) synthesis on seeded random
//! star-shaped polygons with 4, 6 and 8 edges. `cargo bench --bench synth`.
//! (The scaling table to 64 edges: `cargo run --release --example synth_scaling`.)

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use grasp4::synth::{SynthOptions, SynthProblem, synthesize};
use grasp4_testkit::rng::Rng;
use grasp4_testkit::synth_inputs::star;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("synth_certified_1e-9");
    g.sample_size(20);
    for n in [4usize, 6, 8] {
        let mut rng = Rng::new(0xB0B0 + n as u64);
        let set: Vec<SynthProblem> = (0..16).map(|_| star(&mut rng, n)).collect();
        g.bench_with_input(BenchmarkId::new("edges", n), &set, |b, set| {
            let mut k = 0;
            b.iter(|| {
                k = (k + 1) % set.len();
                black_box(synthesize(black_box(&set[k]), &SynthOptions::default()).unwrap())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
