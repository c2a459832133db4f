//! `grasp4 synth` on large outlines: flattened cams, gears, stars and filleted rectangles of
//! 100, 1,000 and 10,000 edges (no two edges collinear), certified to tol 1e-9.
//!
//! `cargo run --release --example synth_big [-- RUNS [EDGES...]]` prints the table of
//! docs/performance.md (median of RUNS seeded outlines per kind and size; default 3 runs of
//! 100, 1000 and 10000 edges).

use grasp4::synth::{SynthOptions, synthesize};
use std::time::Instant;

#[path = "../benches/common/mod.rs"]
mod common;

fn main() {
    let runs: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    let mut sizes: Vec<usize> = std::env::args()
        .skip(2)
        .filter_map(|s| s.parse().ok())
        .collect();
    if sizes.is_empty() {
        sizes = vec![100, 1000, 10000];
    }
    println!(
        "| outline | edges | runs | median time (s) | max time (s) | median boxes | Q (first run) | certified |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|");
    for n in sizes {
        for kind in common::OUTLINES {
            let (mut times, mut boxes) = (Vec::new(), Vec::new());
            let mut certified = 0;
            let mut q0 = 0.0;
            for run in 0..runs {
                let p = common::outline(kind, n, 0xB16_0000 + run as u64);
                let t = Instant::now();
                let r = synthesize(&p, &SynthOptions::default()).expect("valid problem");
                times.push(t.elapsed().as_secs_f64());
                boxes.push(r.boxes as f64);
                certified += usize::from(r.certified);
                if run == 0 {
                    q0 = r.quality;
                }
            }
            let med = |v: &mut Vec<f64>| {
                v.sort_by(f64::total_cmp);
                v[v.len() / 2]
            };
            let max = times.iter().cloned().fold(0.0, f64::max);
            println!(
                "| {kind} | {n} | {runs} | {:.3} | {:.3} | {:.0} | {q0:.9} | {certified}/{runs} |",
                med(&mut times),
                max,
                med(&mut boxes)
            );
        }
    }
}
