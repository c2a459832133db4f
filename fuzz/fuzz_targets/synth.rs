//! `synthesize` on small random polygons (3–8 vertices on a star around the origin, so that
//! the polygon is simple; coordinates scaled by a fuzzed 2^k·10^m), random margin, separation
//! and λ, and a box budget (`max_boxes`) so that one input cannot run long. Never panics; when
//! it finds force closure: quality ≤ upper_bound; four contacts, each on its edge of the
//! polygon, clear of the edge's corner ends by the margin, pairwise at least `separation`
//! apart; and Q recomputed from the contacts alone (`quality` of the four wrenches
//! τ = ((p − c) × n)/λ) equals `quality` to 1e-9 relative.
#![no_main]
mod common;

use arbitrary::Arbitrary;
use common::turns;
use grasp4::{Polygon, SynthOptions, SynthProblem, Wrench, quality, synthesize};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
struct P {
    /// Per vertex: angle step and radius, each 1..=255 (scaled below).
    star: Vec<(u8, u8)>,
    pow2: i8,
    pow10: i8,
    margin: u8,
    separation: u8,
    lambda: u8,
    gyration: bool,
}

fuzz_target!(|p: P| {
    let n = p.star.len();
    if !(3..=8).contains(&n) {
        return;
    }
    let scale = 2f64.powi(i32::from(p.pow2 % 40)) * 10f64.powi(i32::from(p.pow10 % 20));
    let v = common::star(&p.star, scale);
    let Ok(polygon) = Polygon::new(v) else {
        return;
    };
    let size = polygon.diameter_scale();
    let lambda = if p.gyration {
        polygon.radius_of_gyration()
    } else {
        size * (f64::from(p.lambda) + 1.0) / 64.0
    };
    let problem = SynthProblem {
        center: None,
        lambda,
        margin: size * f64::from(p.margin) / 2048.0,
        separation: size * f64::from(p.separation) / 1024.0,
        corner_angle: 0.0,
        polygon,
    };
    let opts = SynthOptions {
        max_boxes: 2_000,
        ..SynthOptions::default()
    };
    let Ok(r) = synthesize(&problem, &opts) else {
        return;
    };
    let tol = 1e-9 * r.upper_bound.abs().max(1e-300);
    assert!(
        r.quality <= r.upper_bound + tol,
        "Q {} > bound {}",
        r.quality,
        r.upper_bound
    );
    if !r.force_closure {
        return;
    }
    assert_eq!(r.contacts.len(), 4);
    let poly = &problem.polygon;
    let eps = 1e-9 * size;
    let c = problem.center_point();
    let mut w = Vec::new();
    for k in &r.contacts {
        let (a, b) = poly.edge(k.edge);
        let len = poly.edge_length(k.edge);
        // On the edge: the point at `at`, within the edge.
        assert!((0.0..=1.0).contains(&k.at), "at = {}", k.at);
        let q = [a[0] + k.at * (b[0] - a[0]), a[1] + k.at * (b[1] - a[1])];
        assert!(
            (q[0] - k.point[0]).hypot(q[1] - k.point[1]) <= eps,
            "{k:?} off its edge"
        );
        // With corner_angle 0 every vertex that turns is a corner: the margin is kept along
        // the edge from each end that turns (by more than 1e-6 rad, clear of rounding).
        if turns(poly, k.edge) {
            assert!(
                k.at * len >= problem.margin - eps,
                "{k:?} within the margin"
            );
        }
        if turns(poly, (k.edge + 1) % poly.len()) {
            assert!(
                (1.0 - k.at) * len >= problem.margin - eps,
                "{k:?} within the margin"
            );
        }
        let nrm = poly.inward_normal(k.edge);
        let tau = ((k.point[0] - c[0]) * nrm[1] - (k.point[1] - c[1]) * nrm[0]) / problem.lambda;
        w.push(Wrench::new(nrm[1].atan2(nrm[0]), tau));
    }
    for i in 0..4 {
        for j in i + 1..4 {
            let (a, b) = (r.contacts[i].point, r.contacts[j].point);
            assert!(
                (a[0] - b[0]).hypot(a[1] - b[1]) >= problem.separation - eps,
                "contacts {i}, {j} closer than the separation"
            );
        }
    }
    let q = quality(&w).quality;
    // Q is 1-Lipschitz in the wrenches: the recomputed τ differ from the search's by the
    // rounding of the points (≈ ulps of |p| + |c|, over λ) and the normals by a few ulps, so
    // the two Q agree to 1e-9 relative or to that absolute rounding, whichever is larger
    // (found by fuzzing: Q = 2.9e-7 differed by 3.4e-16, 1.2e-9 relative).
    let reach = r
        .contacts
        .iter()
        .map(|k| k.point[0].abs().max(k.point[1].abs()))
        .fold(0.0f64, f64::max)
        + c[0].abs().max(c[1].abs());
    let rounding = 64.0 * f64::EPSILON * (1.0 + reach / problem.lambda);
    assert!(
        (q - r.quality).abs() <= 1e-9 * r.quality.abs().max(q.abs()) + rounding,
        "Q {} vs recomputed {q}",
        r.quality
    );
});
