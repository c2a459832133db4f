//! Polygon-mode `solve` (what `grasp4 solve` runs) on random star polygons of 3–12 vertices
//! (simple by construction), three contacts anywhere on the boundary, any fourth edge, λ given
//! or the radius of gyration, margin and separation, at a fuzzed power-of-two scale. Never
//! panics; when it finds force closure: the fourth contact is on its edge, clear of the edge's
//! corner ends by the margin and at least `separation` from each fixed contact; Q equals Q
//! recomputed from the four contact points alone (`quality` of the wrenches
//! τ = ((p − c) × n)/λ); and the same problem redrawn at a second power-of-two scale (exact in
//! floating point) gives the same outcome and the same Q: an answer never depends on the unit.
#![no_main]
mod common;

use arbitrary::Arbitrary;
use common::turns;
use grasp4::{
    ContactSpec, Lambda, Polygon, PolygonProblem, Wrench, prepare, quality, solve_prepared,
};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
struct P {
    /// Per vertex: angle step and radius, each 1..=256 (scaled below).
    star: Vec<(u8, u8)>,
    fingers: [(u8, u16); 3],
    fourth: u8,
    pow2: i8,
    pow2_other: i8,
    margin: u8,
    separation: u8,
    lambda: u8,
    gyration: bool,
}

struct Found {
    quality: f64,
    force_closure: bool,
}

fuzz_target!(|p: P| {
    let n = p.star.len();
    if !(3..=12).contains(&n) {
        return;
    }
    let a = run(&p, i32::from(p.pow2 % 64));
    let b = run(&p, i32::from(p.pow2_other % 64));
    match (a, b) {
        (Some(a), Some(b)) => {
            assert_eq!(a.force_closure, b.force_closure, "outcome depends on the scale");
            assert!(
                (a.quality - b.quality).abs() <= 1e-9 * a.quality.abs().max(1.0),
                "Q {} vs {} at another scale",
                a.quality,
                b.quality
            );
        }
        (None, None) => {}
        _ => panic!("accepted at one power-of-two scale and refused at another"),
    }
});

/// Solves the problem at scale 2^k and checks the answer; `None` if it is refused.
fn run(p: &P, k: i32) -> Option<Found> {
    let n = p.star.len();
    let scale = 2f64.powi(k);
    // Built at scale 1, then scaled: multiplying by 2^k is exact.
    let v = common::star(&p.star, scale);
    let polygon = Polygon::new(v).ok()?;
    let size = polygon.diameter_scale();
    let lambda = if p.gyration {
        Lambda::Gyration
    } else {
        Lambda::Value(scale * (f64::from(p.lambda) + 1.0) / 64.0)
    };
    let fingers = p.fingers.map(|(e, at)| ContactSpec::At {
        edge: usize::from(e) % n,
        at: f64::from(at) / f64::from(u16::MAX),
    });
    let problem = PolygonProblem {
        polygon,
        lambda,
        center: None,
        fingers,
        fourth_edge: usize::from(p.fourth) % n,
        margin: scale * f64::from(p.margin) / 2048.0,
        separation: scale * f64::from(p.separation) / 1024.0,
        corner_angle: 0.0,
    };
    let prepared = prepare(&problem).ok()?;
    let s = solve_prepared(&prepared);
    let poly = &problem.polygon;
    if let Some(t) = s.tau() {
        let k4 = prepared.fourth_contact(poly, t);
        let e = k4.edge;
        assert_eq!(e, problem.fourth_edge);
        assert!((0.0..=1.0).contains(&k4.at), "at = {}", k4.at);
        let eps = 1e-9 * size;
        let len = poly.edge_length(e);
        if turns(poly, e) {
            assert!(k4.at * len >= problem.margin - eps, "{k4:?} within the margin");
        }
        if turns(poly, (e + 1) % n) {
            assert!(
                (1.0 - k4.at) * len >= problem.margin - eps,
                "{k4:?} within the margin"
            );
        }
        for f in &prepared.contacts {
            let d = (f.point[0] - k4.point[0]).hypot(f.point[1] - k4.point[1]);
            assert!(d >= problem.separation - eps, "{k4:?} {d} from {f:?}");
        }
        let c = prepared.center;
        let points = [
            (prepared.contacts[0].edge, prepared.contacts[0].point),
            (prepared.contacts[1].edge, prepared.contacts[1].point),
            (prepared.contacts[2].edge, prepared.contacts[2].point),
            (e, k4.point),
        ];
        let w = points.map(|(edge, q)| {
            let nrm = poly.inward_normal(edge);
            let tau = ((q[0] - c[0]) * nrm[1] - (q[1] - c[1]) * nrm[0]) / prepared.lambda;
            Wrench::new(nrm[1].atan2(nrm[0]), tau)
        });
        let q = quality(&w).quality;
        let torque = w.iter().map(|w| w.tau.abs()).fold(1.0, f64::max);
        assert!(
            (q - s.quality()).abs() <= 1e-9 * torque,
            "Q {} vs recomputed {q}",
            s.quality()
        );
    }
    Some(Found {
        quality: s.quality(),
        force_closure: s.force_closure(),
    })
}
