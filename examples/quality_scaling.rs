//! The cost of `quality` in the number of fingers (docs/performance.md): seeded random grasps
//! of n = 10² … 10⁵ fingers (random directions and torques, so every wrench is a hull vertex),
//! the best of 5 wall-clock times per size.
//!
//! ```sh
//! cargo run --release --example quality_scaling            # 10², 10³, 10⁴, 10⁵ fingers
//! cargo build --release --example quality_scaling
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null \
//!     target/release/examples/quality_scaling 10000 1      # instructions, load-independent
//! ```
//!
//! Arguments: the sizes (default 100 1000 10000 100000) and, last, the repetitions per size
//! when more than one number is given (default 5). It prints n, the best and mean times in
//! milliseconds and Q, so two builds can be checked to agree.

use grasp4::{Wrench, quality};
use grasp4_testkit::rng::Rng;
use std::time::Instant;

fn main() {
    let mut rng = Rng::new(2026);
    println!(
        "{:>8}  {:>10}  {:>10}  Q",
        "fingers", "ms (best)", "ms (mean)"
    );
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let (sizes, reps) = match args.len() {
        0 => (vec![100, 1_000, 10_000, 100_000], 5),
        1 => (args.clone(), 5),
        _ => (args[..args.len() - 1].to_vec(), args[args.len() - 1].max(1)),
    };
    for n in sizes {
        let w: Vec<Wrench> = (0..n)
            .map(|_| Wrench::new(rng.range(0.0, std::f64::consts::TAU), rng.range(-1.0, 1.0)))
            .collect();
        let mut best = f64::INFINITY;
        let mut total = 0.0;
        let mut q = 0.0;
        for _ in 0..reps {
            let t = Instant::now();
            q = std::hint::black_box(quality(std::hint::black_box(&w))).quality;
            let ms = t.elapsed().as_secs_f64() * 1e3;
            best = best.min(ms);
            total += ms;
        }
        println!(
            "{n:>8}  {best:>10.2}  {:>10.2}  {q:.12}",
            total / reps as f64
        );
    }
}
