//! How `grasp4 synth` scales with the number of edges: seeded random star-shaped polygons
//! (non-convex in general), certified to tol 1e-9, λ = 1, centre = centroid.
//!
//! `cargo run --release --example synth_scaling [-- POLYGONS_PER_SIZE [EDGES...]]` prints the
//! table of docs/performance.md (default: 15 polygons for each of 4, 5, 6, 8, 12, 16, 24, 32,
//! 48 and 64 edges).

use grasp4::synth::{SynthOptions, synthesize};
use grasp4_testkit::rng::Rng;
use grasp4_testkit::synth_inputs::star;
use std::time::Instant;

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let per: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(15);
    println!(
        "| edges | polygons | median time (ms) | max time (ms) | multisets (total) | median examined | median boxes | certified |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|");
    let mut sizes: Vec<usize> = std::env::args()
        .skip(2)
        .filter_map(|s| s.parse().ok())
        .collect();
    if sizes.is_empty() {
        sizes = vec![4, 5, 6, 8, 12, 16, 24, 32, 48, 64];
    }
    for n in sizes {
        let mut rng = Rng::new(0x5EED_0000 + n as u64);
        let (mut times, mut examined, mut boxes) = (Vec::new(), Vec::new(), Vec::new());
        let (mut total, mut certified) = (0, 0);
        for _ in 0..per {
            let p = star(&mut rng, n);
            let t = Instant::now();
            let r = synthesize(&p, &SynthOptions::default()).expect("a valid synthesis problem");
            times.push(t.elapsed().as_secs_f64() * 1e3);
            examined.push(r.edge_sets.examined as f64);
            boxes.push(r.boxes as f64);
            total = r.edge_sets.total;
            certified += r.certified as usize;
        }
        let max = times.iter().cloned().fold(0.0, f64::max);
        println!(
            "| {n} | {per} | {:.2} | {:.1} | {total} | {:.0} | {:.0} | {certified}/{per} |",
            median(&mut times),
            max,
            median(&mut examined),
            median(&mut boxes)
        );
    }
}
