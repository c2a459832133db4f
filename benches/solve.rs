//! Benchmarks: the analytic solve (per case and mixed), the quality evaluation, and the
//! brute-force reference on the same instances.
//!
//! `cargo bench --bench solve` (figures and machine in docs/performance.md).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use grasp4::interval::Interval;
use grasp4::method::quality::quality_value;
use grasp4::method::solver::{solve, solve_optimum};
use grasp4::method::wrench::Wrench;
use grasp4::problem::FourthFinger;
use grasp4_testkit::oracle;
use grasp4_testkit::rng::Rng;
use std::hint::black_box;

/// Seeded random instances with force closure, bucketed by case (index 0 = case 1).
fn instances(per_case: usize) -> [Vec<FourthFinger>; 4] {
    let mut rng = Rng::new(0xBE4C_0001);
    let mut out: [Vec<FourthFinger>; 4] = Default::default();
    while out.iter().any(|v| v.len() < per_case) {
        let a: Vec<f64> = (0..4).map(|_| rng.unit() * std::f64::consts::TAU).collect();
        let t: Vec<f64> = (0..3).map(|_| rng.unit() * 3.0 - 1.5).collect();
        let lo = rng.unit() * 4.0 - 2.5;
        let p = FourthFinger {
            fixed: [
                Wrench::new(a[0], t[0]),
                Wrench::new(a[1], t[1]),
                Wrench::new(a[2], t[2]),
            ],
            alpha: a[3],
            edge_range: Interval::new(lo, lo + 0.2 + rng.unit() * 2.8),
        };
        let s = solve(&p);
        if let (true, Some(c)) = (s.force_closure(), s.class) {
            let v = &mut out[c.case.number() as usize - 1];
            if v.len() < per_case {
                v.push(p);
            }
        }
    }
    out
}

fn pairs(p: &FourthFinger) -> [(f64, f64); 3] {
    p.fixed.map(|w| (w.alpha, w.tau))
}

/// The brute-force reference at 1e-6 accuracy: Q is 1-Lipschitz in τ4, so a uniform grid of
/// step 2e-6 finds the maximum to within 1e-6.
fn dense_grid(p: &FourthFinger) -> (f64, f64) {
    let r = p.edge_range;
    let n = ((r.max - r.min) / 2e-6).ceil() as usize;
    let mut best = (r.min, 0.0);
    let mut w = [
        p.fixed[0],
        p.fixed[1],
        p.fixed[2],
        Wrench::new(p.alpha, 0.0),
    ];
    for i in 0..=n {
        let t = r.min + (r.max - r.min) * i as f64 / n as f64;
        w[3].tau = t;
        let q = oracle::quality(&w.map(|x| (x.alpha, x.tau)));
        if q > best.1 {
            best = (t, q);
        }
    }
    best
}

fn bench(c: &mut Criterion) {
    let sets = instances(64);
    let mut g = c.benchmark_group("analytic_solve");
    for (i, set) in sets.iter().enumerate() {
        g.bench_with_input(BenchmarkId::new("case", i + 1), set, |b, set| {
            let mut k = 0;
            b.iter(|| {
                k = (k + 1) % set.len();
                black_box(solve_optimum(black_box(&set[k])))
            })
        });
    }
    let mixed: Vec<FourthFinger> = (0..64)
        .flat_map(|i| sets.iter().map(move |s| s[i]))
        .collect();
    g.bench_function("mixed", |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) % mixed.len();
            black_box(solve_optimum(black_box(&mixed[k])))
        })
    });
    // The full report: also runs the paper's §III-D procedure for comparison.
    g.bench_function("mixed_with_paper_report", |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) % mixed.len();
            black_box(solve(black_box(&mixed[k])))
        })
    });
    g.finish();

    let mut g = c.benchmark_group("quality");
    let grasps: Vec<[Wrench; 4]> = mixed
        .iter()
        .map(|p| {
            let t = solve(p).tau().unwrap_or(p.edge_range.min);
            [p.fixed[0], p.fixed[1], p.fixed[2], Wrench::new(p.alpha, t)]
        })
        .collect();
    g.bench_function("four_wrenches", |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) % grasps.len();
            black_box(quality_value(black_box(&grasps[k])))
        })
    });
    g.finish();

    let mut g = c.benchmark_group("brute_force");
    g.sample_size(10);
    g.bench_function("oracle_sample_refine", |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) % mixed.len();
            let p = &mixed[k];
            black_box(oracle::best_fourth(
                pairs(p),
                p.alpha,
                p.edge_range.min,
                p.edge_range.max,
            ))
        })
    });
    g.bench_function("dense_grid_1e-6", |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) % mixed.len();
            black_box(dense_grid(&mixed[k]))
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
