//! The cost of `solve --verify`'s box search in a plain release build:
//! `cargo run --release --example verify_cost`. The instance is one of the seeded problems of
//! `method::verify::tests::solver_optima_verify` whose optimum sits at a crossing of two faces,
//! where the proof needs tens of thousands of boxes (the budget is `verify::MAX_BOXES`); the
//! fuzz build (coverage instrumentation) runs the same search about 5× slower.

use grasp4::method::verify::{MAX_BOXES, verify};
use grasp4::{FourthFinger, Interval, Wrench, solve};
use std::time::Instant;

fn main() {
    let p = FourthFinger::new(
        [
            Wrench::new(5.708030778281802, 1.3815959860748581),
            Wrench::new(2.6729486311034143, -0.12292866959950621),
            Wrench::new(2.428099869225299, 0.8427276520052862),
        ],
        5.706841198145497,
        Interval::new(-1.6163323065721078, -0.6148853974752813),
    )
    .expect("a valid problem");
    let s = solve(&p);
    let mut best = f64::INFINITY;
    let mut v = None;
    for _ in 0..5 {
        let t = Instant::now();
        v = Some(verify(&p, s.tau(), s.quality()));
        best = best.min(t.elapsed().as_secs_f64());
    }
    let v = v.expect("ran");
    println!(
        "verify: {} boxes (budget {MAX_BOXES}), verified = {}, best of 5 {:.4} s = {:.2} µs per box",
        v.boxes,
        v.verified,
        best,
        best * 1e6 / v.boxes as f64
    );
}
