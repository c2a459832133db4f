//! Looks for instances where the paper's §III-D procedure returns a worse τ4 than the true
//! optimum: 3,000,000 seeded random wrench-space problems at three torque scales.
//!
//! `cargo run --release --example paper_procedure_search` (figures in docs/method.md).

use grasp4::interval::Interval;
use grasp4::method::solver::solve;
use grasp4::method::wrench::Wrench;
use grasp4::problem::FourthFinger;

fn main() {
    let mut s = 77u64;
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64) / ((1u64 << 53) as f64)
    };
    let (mut fc, mut short, mut fallback) = (0usize, 0usize, 0usize);
    for it in 0..3_000_000usize {
        let scale = [0.3, 1.5, 5.0][it % 3];
        let a: Vec<f64> = (0..4).map(|_| next() * std::f64::consts::TAU).collect();
        let t: Vec<f64> = (0..3).map(|_| (next() * 2.0 - 1.0) * scale).collect();
        let lo = (next() * 2.0 - 1.0) * scale * 2.0;
        let p = FourthFinger {
            fixed: [
                Wrench::new(a[0], t[0]),
                Wrench::new(a[1], t[1]),
                Wrench::new(a[2], t[2]),
            ],
            alpha: a[3],
            edge_range: Interval::new(lo, lo + next() * scale * 3.0),
        };
        let r = solve(&p);
        if !r.force_closure() {
            continue;
        }
        fc += 1;
        if r.paper.as_ref().is_some_and(|x| x.fallback.is_some()) {
            fallback += 1;
        }
        if let Some(q) = r.paper_quality
            && q < r.quality() * (1.0 - 1e-7)
        {
            short += 1;
            if short <= 5 {
                println!(
                    "paper short: paper tau4 {:?} Q {q}, true tau4 {:?} Q {}: {p:?}",
                    r.paper.as_ref().map(|x| x.tau),
                    r.tau(),
                    r.quality()
                );
            }
        }
    }
    println!(
        "force-closure instances: {fc}; paper's τ4 worse: {short}; fallbacks used: {fallback}"
    );
}
