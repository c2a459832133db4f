//! Property-based tests (proptest): the invariances of a polygon-mode solve — rigid motion,
//! relabelling of the fixed fingers, uniform scaling with λ, mirroring — on generated polygons
//! and contacts, and `roots::real_roots_in` against polynomials built from known roots.
//! Shrinking gives a minimal failing case when one breaks.

use grasp4::roots::real_roots_in;
use grasp4::{ContactSpec, Lambda, Polygon, PolygonProblem, Solution, prepare};
use proptest::prelude::*;
use std::f64::consts::TAU;

/// A star-shaped polygon from jittered angles and radii (always simple), three contacts and a
/// fourth edge.
#[derive(Debug, Clone)]
struct Case {
    vertices: Vec<[f64; 2]>,
    fingers: [ContactSpec; 3],
    fourth: usize,
}

fn case() -> impl Strategy<Value = Case> {
    (3usize..8)
        .prop_flat_map(|n| {
            (
                proptest::collection::vec((0.0f64..0.8, 0.4f64..1.0), n),
                proptest::array::uniform3((0..n, 0.0f64..1.0)),
                0..n,
            )
        })
        .prop_map(|(polar, fingers, fourth)| {
            let n = polar.len();
            let vertices = polar
                .iter()
                .enumerate()
                .map(|(k, &(j, r))| {
                    let a = (k as f64 + j) * TAU / n as f64;
                    [r * a.cos(), r * a.sin()]
                })
                .collect();
            Case {
                vertices,
                fingers: fingers.map(|(edge, at)| ContactSpec::At { edge, at }),
                fourth,
            }
        })
}

fn solve_case(
    v: Vec<[f64; 2]>,
    fingers: [ContactSpec; 3],
    fourth: usize,
    lambda: Lambda,
) -> Option<(Solution, f64)> {
    let p = PolygonProblem {
        polygon: Polygon::new(v).ok()?,
        lambda,
        center: None,
        fingers,
        fourth_edge: fourth,
        margin: 0.0,
        separation: 0.0,
        corner_angle: 0.0,
    };
    let prep = prepare(&p).ok()?;
    let s = prep.solve();
    let at = s.tau().map_or(f64::NAN, |t| prep.fourth.at(t));
    Some((s, at))
}

fn same(a: &(Solution, f64), b: &(Solution, f64), unique_at: bool) -> Result<(), TestCaseError> {
    prop_assert_eq!(a.0.force_closure(), b.0.force_closure());
    prop_assert!(
        (a.0.quality() - b.0.quality()).abs() <= 1e-9 * a.0.quality().max(1e-3),
        "Q {} vs {}",
        a.0.quality(),
        b.0.quality()
    );
    if unique_at && a.0.force_closure() && a.0.plateau().is_none() {
        prop_assert!((a.1 - b.1).abs() <= 1e-6, "at {} vs {}", a.1, b.1);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// Rotating, translating and scaling the part (λ = the radius of gyration scales with it)
    /// changes nothing.
    #[test]
    fn rigid_motion_and_scale(c in case(), rot in 0.0f64..TAU, s in 1e-3f64..1e3,
                              dx in -1e3f64..1e3, dy in -1e3f64..1e3) {
        let a = solve_case(c.vertices.clone(), c.fingers, c.fourth, Lambda::Gyration);
        prop_assume!(a.is_some());
        let a = a.unwrap();
        let (sin, cos) = rot.sin_cos();
        let moved = c.vertices.iter()
            .map(|p| [s * (cos * p[0] - sin * p[1]) + dx, s * (sin * p[0] + cos * p[1]) + dy])
            .collect();
        let b = solve_case(moved, c.fingers, c.fourth, Lambda::Gyration).expect("still valid");
        same(&a, &b, true)?;
    }

    /// A numeric λ scaled with the part gives the same answer.
    #[test]
    fn scale_with_lambda(c in case(), s in 1e-6f64..1e6, lambda in 0.1f64..10.0) {
        let a = solve_case(c.vertices.clone(), c.fingers, c.fourth, Lambda::Value(lambda));
        prop_assume!(a.is_some());
        let a = a.unwrap();
        let scaled = c.vertices.iter().map(|p| [s * p[0], s * p[1]]).collect();
        let b = solve_case(scaled, c.fingers, c.fourth, Lambda::Value(lambda * s)).expect("valid");
        same(&a, &b, true)?;
    }

    /// The order of the three fixed fingers does not matter.
    #[test]
    fn relabelling(c in case(), k in 1usize..3) {
        let a = solve_case(c.vertices.clone(), c.fingers, c.fourth, Lambda::Gyration);
        prop_assume!(a.is_some());
        let a = a.unwrap();
        let mut f = c.fingers;
        f.rotate_left(k);
        let b = solve_case(c.vertices.clone(), f, c.fourth, Lambda::Gyration).expect("valid");
        same(&a, &b, true)?;
    }

    /// The mirror image (x → −x, vertex order reversed so that edge i of the mirror is the
    /// mirror of edge n−1−i, and `at` measured from the other end) has the same Q, and the
    /// optimal contact is the mirror of the original one.
    #[test]
    fn mirror(c in case()) {
        let a = solve_case(c.vertices.clone(), c.fingers, c.fourth, Lambda::Gyration);
        prop_assume!(a.is_some());
        let a = a.unwrap();
        let n = c.vertices.len();
        let mirrored: Vec<[f64; 2]> = c.vertices.iter().rev().map(|p| [-p[0], p[1]]).collect();
        // Edge i runs from v_i to v_{i+1}; in the reversed list it runs from v'_{n-2-i} to
        // v'_{n-1-i}, i.e. it is edge n-2-i (mod n), traversed the other way.
        let edge = |e: usize| (2 * n - 2 - e) % n;
        let f = c.fingers.map(|s| match s {
            ContactSpec::At { edge: e, at } => ContactSpec::At {
                edge: edge(e),
                at: 1.0 - at,
            },
            other => other,
        });
        let b = solve_case(mirrored, f, edge(c.fourth), Lambda::Gyration).expect("valid");
        let b = (b.0, 1.0 - b.1);
        same(&a, &b, true)?;
    }

    /// Every root of a polynomial built from known roots (degree 1–4, well separated, any
    /// scale) is found in an interval that contains it, to 1e-9 relative.
    #[test]
    fn roots_of_known_polynomials(
        roots in proptest::collection::vec(-1.0f64..1.0, 1..=4),
        scale_exp in -6i32..=6,
        lead in prop_oneof![-10.0f64..-0.1, 0.1f64..10.0],
    ) {
        let s = 10f64.powi(scale_exp);
        let mut r: Vec<f64> = roots.iter().map(|x| x * s).collect();
        r.sort_by(f64::total_cmp);
        // Well separated (conditioning is not what this property is about).
        for w in r.windows(2) {
            prop_assume!(w[1] - w[0] > 0.05 * s);
        }
        let c = crate::draw::from_roots(&r, lead);
        let (lo, hi) = (-1.5 * s, 1.5 * s);
        let got = real_roots_in(&c, lo, hi);
        prop_assert_eq!(got.len(), r.len(), "{:?} for roots {:?}", got, r);
        for (g, w) in got.iter().zip(&r) {
            prop_assert!((g - w).abs() <= 1e-9 * s, "{} vs {}", g, w);
        }
    }
}
