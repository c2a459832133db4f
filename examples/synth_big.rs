//! `grasp4 synth` on large outlines: flattened cams, gears, stars and filleted rectangles of
//! 100, 1,000 and 10,000 edges (no two edges collinear), certified to tol 1e-9.
//!
//! `cargo run --release --example synth_big [-- RUNS [EDGES...] [--default-fingers]]` prints the
//! table of docs/performance.md (median of RUNS seeded outlines per kind and size; default 3
//! runs of 100, 1000 and 10000 edges). The outlines have point fingers (margin 0, separation
//! 0); `--default-fingers` gives them the library's default finger size instead (margin 2 %,
//! separation 5 % of the diameter).

use grasp4::synth::{SynthOptions, synthesize};
use grasp4_testkit::synth_inputs::{OUTLINES, outline, with_default_fingers};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let fingers = args.iter().any(|a| a == "--default-fingers");
    let nums: Vec<usize> = args.iter().filter_map(|s| s.parse().ok()).collect();
    let runs: usize = nums.first().copied().unwrap_or(3);
    let mut sizes: Vec<usize> = nums.iter().skip(1).copied().collect();
    if sizes.is_empty() {
        sizes = vec![100, 1000, 10000];
    }
    println!(
        "{}",
        if fingers {
            "default finger size (margin 2 %, separation 5 % of the diameter)"
        } else {
            "point fingers (margin 0, separation 0)"
        }
    );
    println!(
        "| outline | edges | runs | median time (s) | max time (s) | median boxes | Q (first run) | certified |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|");
    for n in sizes {
        for kind in OUTLINES {
            let (mut times, mut boxes) = (Vec::new(), Vec::new());
            let mut certified = 0;
            let mut q0 = 0.0;
            for run in 0..runs {
                let mut p = outline(kind, n, 0xB16_0000 + run as u64);
                if fingers {
                    p = with_default_fingers(p);
                }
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
