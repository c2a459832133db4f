//! `grasp4::synth` at the size of real parts (issue 11): the hierarchy over the edge sequence
//! must give the same certified optimum whatever the number of edges a boundary is cut into.

use crate::rng::Rng;
use grasp4::geometry::polygon::Polygon;
use grasp4::method::quality::quality_value;
use grasp4::method::wrench::Wrench;
use grasp4::synth::{SynthOptions, SynthProblem, synthesize};
use std::f64::consts::TAU;

fn problem(v: Vec<[f64; 2]>, lambda: f64) -> SynthProblem {
    let polygon = Polygon::new(v).expect("valid polygon");
    let center = polygon.centroid();
    SynthProblem {
        polygon,
        lambda,
        center: Some(center),
        margin: 0.0,
        separation: 0.0,
        corner_angle: 0.0,
    }
}

/// Every edge of `v` cut into `k` collinear pieces.
fn split(v: &[[f64; 2]], k: usize) -> Vec<[f64; 2]> {
    let n = v.len();
    let mut out = Vec::with_capacity(n * k);
    for i in 0..n {
        let (a, b) = (v[i], v[(i + 1) % n]);
        for j in 0..k {
            let t = j as f64 / k as f64;
            out.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
        }
    }
    out
}

/// Splitting every edge into collinear pieces does not change the certified optimum: up to
/// 1,000+ pieces in all (a square of 4 × 256 and random polygons of 5–7 edges × 150), and the
/// grasp found on the split polygon has the same Q on the original one.
#[test]
fn collinear_pieces_do_not_change_the_optimum() {
    let mut rng = Rng::new(0x5111);
    let square = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let mut cases: Vec<(Vec<[f64; 2]>, usize)> = vec![(square, 256)];
    let randoms = if cfg!(debug_assertions) { 2 } else { 6 };
    for _ in 0..randoms {
        let n = 5 + rng.below(3);
        let mut ang: Vec<f64> = (0..n)
            .map(|k| (k as f64 + 0.6 * rng.unit()) * TAU / n as f64)
            .collect();
        ang.sort_by(f64::total_cmp);
        let v: Vec<[f64; 2]> = ang
            .iter()
            .map(|a| {
                let r = rng.range(0.6, 1.0);
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        cases.push((v, 150));
    }
    for (v, k) in cases {
        for lambda in [1.0, 0.4] {
            let base = synthesize(&problem(v.clone(), lambda), &SynthOptions::default()).unwrap();
            let fine_v = split(&v, k);
            assert!(fine_v.len() >= 750);
            let fine = synthesize(&problem(fine_v, lambda), &SynthOptions::default()).unwrap();
            assert!(base.certified && fine.certified, "{base:?}\n{fine:?}");
            assert!(
                (base.quality - fine.quality).abs() <= 1e-9,
                "{} edges: {} vs {} pieces: {}",
                v.len(),
                base.quality,
                v.len() * k,
                fine.quality
            );
            assert!(fine.upper_bound >= base.quality - 1e-12);
            assert!(base.upper_bound >= fine.quality - 1e-12);
        }
    }
}

/// A smooth closed curve (a cam-like r(θ)) flattened to `n` vertices.
fn curve(n: usize) -> Vec<[f64; 2]> {
    (0..n)
        .map(|k| {
            let a = (k as f64 + 0.3) * TAU / n as f64;
            let r = 1.0 + 0.2 * (2.0 * a).cos() + 0.05 * (3.0 * a).sin();
            [r * a.cos(), r * a.sin()]
        })
        .collect()
}

/// The optimum of one curve flattened to 1,000 and to 4,000 edges agrees within the flattening
/// error (the largest turn of the coarser outline at a vertex, the error of its normals), and
/// both are certified; the brute-force samples never beat either bound.
#[test]
fn flattenings_of_one_curve_agree() {
    let (n1, n2) = if cfg!(debug_assertions) {
        (250, 1000)
    } else {
        (1000, 4000)
    };
    let (v1, v2) = (curve(n1), curve(n2));
    let p1 = problem(v1, 1.0);
    let p2 = problem(v2, 1.0);
    let r1 = synthesize(&p1, &SynthOptions::default()).unwrap();
    let r2 = synthesize(&p2, &SynthOptions::default()).unwrap();
    assert!(r1.certified && r2.certified);
    let turn = (0..n1)
        .map(|e| {
            let d = (p1.polygon.normal_angle((e + 1) % n1) - p1.polygon.normal_angle(e))
                .rem_euclid(TAU);
            d.min(TAU - d)
        })
        .fold(0.0, f64::max);
    let diff = (r1.quality - r2.quality).abs();
    println!(
        "Q at {n1} edges {} and at {n2} edges {}: difference {diff:.2e}, largest turn {turn:.2e}",
        r1.quality, r2.quality
    );
    assert!(diff <= turn, "{diff} > {turn}");
    // Random placements on the fine outline never beat its bound.
    let mut rng = Rng::new(0xF1A7);
    for _ in 0..20_000 {
        let w: Vec<Wrench> = (0..4)
            .map(|_| {
                let e = rng.below(n2);
                let at = rng.unit();
                let pt = p2.polygon.point_at(e, at);
                let nrm = p2.polygon.inward_normal(e);
                Wrench::new(
                    p2.polygon.normal_angle(e),
                    grasp4::geometry::polygon::torque(pt, nrm, p2.center_point(), p2.lambda),
                )
            })
            .collect();
        assert!(quality_value(&w) <= r2.upper_bound + 1e-12);
    }
}

/// Regions keep working on a large outline: every placement inside them keeps Q ≥ F · Q.
#[test]
fn regions_on_a_large_outline() {
    let p = problem(curve(if cfg!(debug_assertions) { 300 } else { 1000 }), 1.0);
    let f = 0.9;
    let r = synthesize(
        &p,
        &SynthOptions {
            regions: Some(f),
            ..SynthOptions::default()
        },
    )
    .unwrap();
    let reg = r.regions.as_ref().expect("regions");
    assert!(reg.min_quality >= f * r.quality - 1e-12);
    // The proven bound is below the float minimum, and only by rounding.
    assert!(reg.min_quality_lo <= reg.min_quality, "{reg:?}");
    assert!(reg.min_quality_lo >= reg.min_quality - 1e-12, "{reg:?}");
    let mut rng = Rng::new(0x2E61);
    for _ in 0..3000 {
        let w: Vec<Wrench> = reg
            .segments
            .iter()
            .map(|s| {
                let at = rng.range(s.at_min, s.at_max);
                let pt = p.polygon.point_at(s.edge, at);
                let nrm = p.polygon.inward_normal(s.edge);
                Wrench::new(
                    p.polygon.normal_angle(s.edge),
                    grasp4::geometry::polygon::torque(pt, nrm, p.center_point(), p.lambda),
                )
            })
            .collect();
        assert!(quality_value(&w) >= reg.min_quality - 1e-12);
    }
}
