//! `grasp4::method::quality::quality` against the brute-force hull enumerations of the oracles on random
//! grasps (any number of fingers, degenerate sets included), and invariances of the polygon-mode
//! solve: rigid motions and uniform scaling of the object (λ scaled with it) and relabelling the
//! fixed fingers leave τ4's contact point and Q unchanged.

use crate::rng::Rng;
use crate::{oracle, synth_oracle};
use grasp4::geometry::polygon::Polygon;
use grasp4::method::quality::quality;
use grasp4::method::solver::solve;
use grasp4::method::wrench::Wrench;
use grasp4::problem::{ContactSpec, Lambda, PolygonProblem, prepare};
use std::f64::consts::TAU;

/// Random sets of 1–8 wrenches: generic, repeated contacts, coplanar (equal torques on a plane
/// through the origin), collinear forces, and tiny perturbations of those.
#[test]
fn quality_matches_brute_force_on_random_grasps() {
    let mut rng = Rng::new(71);
    let mut nonzero = 0;
    let mut degenerate = 0;
    for k in 0..6000 {
        let n = 1 + rng.below(8);
        let mut w: Vec<Wrench> = (0..n)
            .map(|_| Wrench::new(rng.range(0.0, TAU), rng.range(-1.0, 1.0)))
            .collect();
        match k % 5 {
            1 if n >= 2 => {
                let j = rng.below(n);
                w[(j + 1) % n] = w[j]; // repeated contact
                degenerate += 1;
            }
            2 => {
                for x in w.iter_mut() {
                    x.tau = 0.0; // all in the plane τ = 0 through the origin
                }
                degenerate += 1;
            }
            3 => {
                let a = rng.range(0.0, TAU);
                for (i, x) in w.iter_mut().enumerate() {
                    x.alpha = if i % 2 == 0 {
                        a
                    } else {
                        a + std::f64::consts::PI
                    };
                }
                degenerate += 1;
            }
            _ => {}
        }
        let r = quality(&w);
        let pairs: Vec<(f64, f64)> = w.iter().map(|x| (x.alpha, x.tau)).collect();
        let o = oracle::quality(&pairs);
        let pts: Vec<[f64; 3]> = w.iter().map(|x| x.vector()).collect();
        let o2 = synth_oracle::wrench_quality(&pts);
        assert!(
            (r.quality - o).abs() <= 1e-10,
            "{w:?}: {} vs oracle {o}",
            r.quality
        );
        assert!(
            (r.quality - o2).abs() <= 1e-10,
            "{w:?}: {} vs synth oracle {o2}",
            r.quality
        );
        assert_eq!(r.force_closure, r.quality > 0.0);
        if r.quality > 0.0 {
            nonzero += 1;
            // The binding face is at distance Q along its normal.
            let u = r.normal.unwrap();
            for &i in &r.face {
                let d = u[0] * pts[i][0] + u[1] * pts[i][1] + u[2] * pts[i][2];
                assert!((d - r.quality).abs() < 1e-9);
            }
            assert!(r.face.len() >= 3);
            assert!(r.quality <= r.q_f + 1e-12, "Lemma 1");
        }
    }
    assert!(nonzero > 500 && degenerate > 3000, "{nonzero} {degenerate}");
}

fn transform(p: [f64; 2], rot: f64, scale: f64, shift: [f64; 2]) -> [f64; 2] {
    let (s, c) = rot.sin_cos();
    [
        scale * (c * p[0] - s * p[1]) + shift[0],
        scale * (s * p[0] + c * p[1]) + shift[1],
    ]
}

/// Rigid motions, uniform scaling (λ = gyration scales with the object) and relabelling the
/// fixed fingers leave the optimum's Q and its contact (as `at` on the same edge) unchanged.
#[test]
fn solve_is_invariant_under_motion_scaling_relabelling() {
    let mut rng = Rng::new(72);
    let base = vec![
        [0.0, 0.0],
        [2.0, 0.0],
        [2.0, 1.0],
        [1.0, 1.0],
        [1.0, 2.0],
        [0.0, 2.0],
    ];
    let mut checked = 0;
    for _ in 0..6000 {
        if checked >= 150 {
            break;
        }
        let fingers: [ContactSpec; 3] = std::array::from_fn(|_| ContactSpec::At {
            edge: rng.below(6),
            at: rng.range(0.0, 1.0),
        });
        let fourth = rng.below(6);
        let make = |v: Vec<[f64; 2]>, f: [ContactSpec; 3]| PolygonProblem {
            polygon: Polygon::new(v).unwrap(),
            lambda: Lambda::Gyration,
            center: None,
            fingers: f,
            fourth_edge: fourth,
            margin: 0.0,
            separation: 0.0,
            corner_angle: 0.0,
        };
        let p0 = prepare(&make(base.clone(), fingers)).unwrap();
        let s0 = solve(p0.wrench_problem());
        let rot = rng.range(0.0, TAU);
        let scale = rng.range(0.2, 5.0);
        let shift = [rng.range(-1e3, 1e3), rng.range(-1e3, 1e3)];
        let moved: Vec<[f64; 2]> = base
            .iter()
            .map(|&p| transform(p, rot, scale, shift))
            .collect();
        let mut relabelled = fingers;
        relabelled.rotate_left(1 + rng.below(2));
        for (what, v, f) in [
            ("moved", moved, fingers),
            ("relabelled", base.clone(), relabelled),
        ] {
            let p1 = prepare(&make(v, f)).unwrap();
            let s1 = solve(p1.wrench_problem());
            assert_eq!(s0.force_closure(), s1.force_closure(), "{what}");
            assert!(
                (s0.quality() - s1.quality()).abs() <= 1e-9,
                "{what}: {} vs {}",
                s0.quality(),
                s1.quality()
            );
            if let (Some(t0), Some(t1)) = (s0.tau(), s1.tau())
                && s0.plateau().is_none()
            {
                let a0 = p0.fourth.at(t0);
                let a1 = p1.fourth.at(t1);
                assert!((a0 - a1).abs() <= 1e-7, "{what}: contact at {a0} vs {a1}");
                checked += 1;
            }
        }
    }
    assert!(
        checked >= 150,
        "only {checked} instances with a unique optimum"
    );
}
