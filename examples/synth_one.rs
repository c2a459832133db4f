//! One large outline, for profiling: `cargo run --release --example synth_one -- KIND EDGES [TOL]
//! [RUN] [--default-fingers]` (KIND: cam, gear, star, fillet; RUN: the seed offset of
//! `synth_big`'s run, default 0; point fingers unless `--default-fingers`); prints the result's
//! figures and the time.

use grasp4::synth::{SynthOptions, synthesize};
use grasp4_testkit::synth_inputs::{outline, with_default_fingers};
use std::time::Instant;

fn main() {
    let mut a: Vec<String> = std::env::args().collect();
    let fingers = a.iter().any(|s| s == "--default-fingers");
    a.retain(|s| s != "--default-fingers");
    let kind = a.get(1).map(String::as_str).unwrap_or("cam");
    let n: usize = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let tol: f64 = a.get(3).and_then(|s| s.parse().ok()).unwrap_or(1e-9);
    let run: u64 = a.get(4).and_then(|s| s.parse().ok()).unwrap_or(0);
    let mut p = outline(kind, n, 0xB16_0000 + run);
    if fingers {
        p = with_default_fingers(p);
    }
    let t = Instant::now();
    let r = synthesize(
        &p,
        &SynthOptions {
            tol,
            ..SynthOptions::default()
        },
    )
    .expect("valid problem");
    println!(
        "{kind} {n}: Q = {:.12} ub = {:.12} certified = {} boxes = {} examined = {} lp_not_converged = {} in {:.3} s",
        r.quality,
        r.upper_bound,
        r.certified,
        r.boxes,
        r.edge_sets.examined,
        r.lp_not_converged,
        t.elapsed().as_secs_f64()
    );
}
