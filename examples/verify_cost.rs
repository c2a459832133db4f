//! The cost of `solve --verify`'s box search in a plain release build:
//! `cargo run --release --example verify_cost`.
//!
//! 1. One of the seeded problems of `method::verify::tests::solver_optima_verify` whose optimum
//!    sits at a crossing of two faces (29,579 boxes with the natural interval enclosure of
//!    the face distances; see docs/performance.md).
//! 2. The two inputs kept in `fuzz/seeds/solve-slow/` (decoded: the `arbitrary` bytes of
//!    `fuzz/fuzz_targets/solve.rs`'s nine f64, little-endian).
//! 3. The largest box count and time over seeded random problems (the generator of
//!    `solver_optima_verify`, torques and edge ranges scaled by 1e-6, 1 and 1e6; a
//!    degenerate family: angles on multiples of π/4, integer torques; and edge ranges up to
//!    2e6 long). Each is verified at
//!    the solver's optimum; a problem that fails to verify is counted and the worst named.

use grasp4::method::verify::{MAX_BOXES, Verification, verify};
use grasp4::{FourthFinger, Interval, Wrench, solve};
use grasp4_testkit::draw::fourth_finger;
use grasp4_testkit::rng::Rng;
use std::f64::consts::TAU;
use std::time::Instant;

/// The best of `reps` runs of `verify` at the solver's optimum: (verification, seconds).
fn timed(p: &FourthFinger, reps: usize) -> (Verification, f64) {
    let s = solve(p);
    let mut best = f64::INFINITY;
    let mut v = None;
    for _ in 0..reps {
        let t = Instant::now();
        v = Some(verify(p, s.tau(), s.quality()));
        best = best.min(t.elapsed().as_secs_f64());
    }
    (v.expect("ran"), best)
}

fn report(name: &str, p: &FourthFinger) {
    let (v, best) = timed(p, 5);
    println!(
        "{name}: {} boxes (budget {MAX_BOXES}), verified = {}, best of 5 {:.6} s = {:.2} µs per box",
        v.boxes,
        v.verified,
        best,
        best * 1e6 / v.boxes.max(1) as f64
    );
}

fn fuzz_input(bits: [u64; 9]) -> Option<FourthFinger> {
    let x = bits.map(f64::from_bits);
    let fixed = std::array::from_fn(|i| Wrench::new(x[2 * i], x[2 * i + 1]));
    FourthFinger::new(fixed, x[6], Interval::new(x[7], x[7] + x[8].abs())).ok()
}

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
    report("seeded instance", &p);

    // Every input kept in fuzz/seeds/solve-slow/ (short inputs are padded with zeros, as
    // `arbitrary` does).
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/fuzz/seeds/solve-slow");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    files.sort();
    for f in files {
        let Ok(mut b) = std::fs::read(&f) else {
            continue;
        };
        b.resize(b.len().max(72), 0);
        let bits = std::array::from_fn(|i| {
            u64::from_le_bytes(b[8 * i..8 * i + 8].try_into().expect("8 bytes"))
        });
        let name = f
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        match fuzz_input(bits) {
            Some(p) => report(&format!("fuzz {name}"), &p),
            None => println!("fuzz {name}: not a valid problem"),
        }
    }

    for (family, scale) in [
        ("random", 1e-6),
        ("random", 1.0),
        ("random", 1e6),
        ("degenerate", 1.0),
        ("wide", 1.0),
    ] {
        let mut rng = Rng::new(2026);
        let n = 2000;
        let (mut worst_boxes, mut worst_time, mut total, mut failed) = (0, 0.0f64, 0.0, 0);
        let (mut worst, mut failed_boxes) = (None, 0);
        for _ in 0..n {
            let p = if family == "wide" {
                // Torques of order 1, an edge range up to 2e6 long (the fuzz target's limit).
                let lo = -rng.range(0.0, 1e6);
                FourthFinger::new(
                    std::array::from_fn(|_| Wrench::new(rng.range(0.0, TAU), rng.range(-1.5, 1.5))),
                    rng.range(0.0, TAU),
                    Interval::new(lo, rng.range(0.0, 1e6)),
                )
                .ok()
            } else {
                fourth_finger(&mut rng, (family == "random").then_some(scale))
            };
            let Some(p) = p else { continue };
            let (v, t) = timed(&p, 3);
            total += t;
            worst_time = worst_time.max(t);
            if !v.verified {
                failed += 1;
                failed_boxes = failed_boxes.max(v.boxes);
                println!("  not verified ({} boxes): {p:?}", v.boxes);
            } else if v.boxes > worst_boxes {
                worst_boxes = v.boxes;
                worst = Some(p);
            }
        }
        println!(
            "{family} ×{scale:e}: {n} problems, verified ones need at most {worst_boxes} boxes; max {:.6} s, mean {:.1} µs (best of 3 each); {failed} not verified (at most {failed_boxes} boxes); worst verified {worst:?}",
            worst_time,
            total * 1e6 / n as f64
        );
    }
}
