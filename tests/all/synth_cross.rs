//! `grasp4 synth` against the independent brute force of `synth_oracle` (in the testkit: grid
//! over the four positions of every edge multiset + local refinement; no code shared with
//! `src/`), on seeded random simple polygons: convex and not, 3–10 edges, λ = 1 and
//! "gyration", margins.

use crate::synth_oracle as oracle;
use grasp4::geometry::polygon::Polygon;
use grasp4::synth::{SynthOptions, SynthProblem, synthesize};

#[test]
fn synth_never_beaten_by_brute_force() {
    let mut worst: f64 = 0.0;
    let mut above: f64 = 0.0;
    let mut count = 0;
    let mut with_fc = 0;
    for seed in 0..48u64 {
        let n = 3 + (seed as usize % 8);
        let convex = seed % 2 == 0;
        let gyration = seed % 3 == 0;
        let margin = if seed % 4 == 1 { 0.03 } else { 0.0 };
        let v = oracle::random_polygon(0xC0FFEE + seed, n, convex);
        let polygon = Polygon::new(v.clone()).expect("the oracle's polygons are simple");
        let lambda = if gyration {
            polygon.radius_of_gyration()
        } else {
            1.0
        };
        let center = polygon.centroid();
        let p = SynthProblem {
            polygon,
            lambda,
            center: Some(center),
            margin,
            separation: 0.0,
            corner_angle: 0.0,
        };
        let r = synthesize(&p, &SynthOptions::default()).expect("a valid synthesis problem");
        assert!(r.certified, "seed {seed}: not certified");
        let ol = if gyration {
            oracle::Lambda::Gyration
        } else {
            oracle::Lambda::Value(1.0)
        };
        let grid = match n {
            0..=6 => 7,
            7..=8 => 5,
            _ => 4,
        };
        let (bq, bc) = oracle::best_grasp(&v, ol, None, margin, grid);
        // Synth is never beaten by more than 1e-9, and its upper bound never by anything.
        assert!(
            bq <= r.quality + 1e-9,
            "seed {seed} (n = {n}): brute force Q = {bq} at {bc:?} beats synth Q = {}",
            r.quality
        );
        assert!(
            bq <= r.upper_bound + 1e-12,
            "seed {seed}: brute force beats the upper bound"
        );
        // The synthesised contacts' Q, evaluated by the oracle, is the reported quality.
        if r.force_closure {
            let contacts: Vec<(usize, f64)> = r.contacts.iter().map(|c| (c.edge, c.at)).collect();
            let q = oracle::grasp_quality(&v, ol, None, &contacts);
            assert!(
                (q - r.quality).abs() <= 1e-9,
                "seed {seed}: oracle Q of synth's contacts {q} vs {}",
                r.quality
            );
            // The proven enclosure holds the float Q and the oracle's independent value (up to
            // the oracle's own double-precision rounding), and is tight.
            let [lo, hi] = r.q_enclosure;
            assert!(lo <= r.quality && r.quality <= hi, "seed {seed}: {lo} {hi}");
            assert!(
                lo - 1e-12 <= q && q <= hi + 1e-12 && hi - lo < 1e-12,
                "seed {seed}: oracle Q {q} outside the enclosure [{lo}, {hi}]"
            );
            with_fc += 1;
        }
        worst = worst.max(bq - r.quality);
        above = above.max(r.quality - bq);
        count += 1;
    }
    println!(
        "synth vs brute force: {count} polygons ({with_fc} with force closure); brute force above synth by at most {worst:.2e}, synth above brute force by at most {above:.2e}"
    );
    assert!(with_fc >= 40);
}
