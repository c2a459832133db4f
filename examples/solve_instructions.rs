//! The workload of docs/performance.md's instruction counts: 256 seeded force-closure
//! wrench-space instances, each solved by `solve_optimum` N times (N from the command line).
//! Under callgrind the count of N = 20 minus that of N = 0 is the cost of 5,120 solves, which
//! does not depend on what else the machine is doing:
//!
//! ```sh
//! cargo build --release --example solve_instructions
//! for n in 0 20; do valgrind --tool=callgrind --callgrind-out-file=/dev/null \
//!     target/release/examples/solve_instructions $n; done
//! ```
//!
//! It prints the sum of the optimal Q, so that two builds can be checked to agree.

use grasp4::{FourthFinger, Interval, Wrench, solve, solve_optimum};
use grasp4_testkit::rng::Rng;

fn main() {
    let iters: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(20);
    let mut rng = Rng::new(12345);
    let mut problems = Vec::new();
    while problems.len() < 256 {
        let lo = rng.range(-2.5, 1.5);
        let p = FourthFinger {
            fixed: std::array::from_fn(|_| {
                Wrench::new(rng.range(0.0, std::f64::consts::TAU), rng.range(-1.5, 1.5))
            }),
            alpha: rng.range(0.0, std::f64::consts::TAU),
            edge_range: Interval::new(lo, lo + rng.range(0.2, 3.0)),
        };
        if solve(&p).force_closure() {
            problems.push(p);
        }
    }
    let mut sum = 0.0;
    for _ in 0..iters {
        for p in &problems {
            sum += std::hint::black_box(solve_optimum(std::hint::black_box(p))).quality();
        }
    }
    println!("{sum}");
}
