//! The instances of `fingers::synth_with_margin_and_separation_is_certified_for_the_constrained_problem`
//! (tests/all/fingers.rs, release size: 40 seeded polygons of 3–6 edges, margins up to 6 % and
//! separations of 5–35 % of the diameter), timed one by one:
//! `cargo run --release --example synth_sep [SEED…]` (all 40 without arguments). Prints per
//! instance the certified optimum, the bound, the boxes and the time (docs/performance.md, "A
//! slow case with a binding separation").

use grasp4::Polygon;
use grasp4::geometry::fingers::part_diameter;
use grasp4::synth::{SynthOptions, SynthProblem, synthesize};
// The instances' polygons, from the generator the test draws them with (not a copy of it).
use grasp4_testkit::rng::Rng;
use grasp4_testkit::synth_oracle::random_polygon;
use std::time::Instant;

fn main() {
    let seeds: Vec<u64> = std::env::args()
        .skip(1)
        .filter_map(|s| s.parse().ok())
        .collect();
    let seeds = if seeds.is_empty() {
        (0..40).collect()
    } else {
        seeds
    };
    let mut total = 0.0;
    for seed in seeds {
        let mut rng = Rng::new(seed ^ 0x5E_9A);
        let n = 3 + (seed % 4) as usize;
        let v = random_polygon(seed + 9100, n, seed % 2 == 0);
        let Ok(poly) = Polygon::new(v) else {
            continue;
        };
        let d = part_diameter(&poly);
        let margin = rng.range(0.0, 0.06) * d;
        let separation = rng.range(0.05, 0.35) * d;
        let problem = SynthProblem {
            lambda: poly.radius_of_gyration(),
            center: None,
            polygon: poly,
            margin,
            separation,
            corner_angle: 20f64.to_radians(),
        };
        let t = Instant::now();
        let Ok(r) = synthesize(&problem, &SynthOptions::default()) else {
            continue;
        };
        let dt = t.elapsed().as_secs_f64();
        total += dt;
        println!(
            "seed {seed:2} n {n} sep/d {:.3}: Q = {:.12} ub = {:.12} certified = {} boxes = {} unproven = {} in {dt:.3} s",
            separation / d,
            r.quality,
            r.upper_bound,
            r.certified,
            r.boxes,
            r.relaxation_unproven,
        );
    }
    println!("total {total:.3} s");
}
