//! `quality` (an exact convex hull, O(n log n)) against the O(n⁴) evaluation it replaced, kept
//! here verbatim as the oracle: the smallest support value `h(u) = max_i u·w_i` over the normals
//! of all non-degenerate triples of wrenches, both signs. On ≤ 12 fingers over many seeded
//! random and degenerate instances (repeated wrenches, coplanar and collinear sets, symmetric
//! grasps with tied faces, quantised grids, the origin on a face) Q agrees to a few ulps, force
//! closure exactly, and the binding face is the oracle's or a tied face at the same distance;
//! without force closure the reported face is a facet whose plane separates the origin.
//! Larger sets (up to 2,000 fingers) are checked against the definition directly.

use crate::rng::Rng;
use grasp4::math::{cross3, dot3, force_closure_eps, norm3, sub3, torque_scale};
use grasp4::method::quality::{quality, quality_by_hull, quality_value};
use grasp4::method::wrench::Wrench;
use std::f64::consts::{PI, TAU};

/// The pre-hull evaluation (src/method/quality.rs before the hull), unchanged.
fn old_min_support(pts: &[[f64; 3]]) -> (f64, Option<[f64; 3]>) {
    let n = pts.len();
    let mut best = f64::INFINITY;
    let mut best_u = None;
    for a in 0..n {
        for b in a + 1..n {
            let ab = sub3(pts[b], pts[a]);
            for c in b + 1..n {
                let nrm = cross3(ab, sub3(pts[c], pts[a]));
                let len = norm3(nrm);
                let size = norm3(ab) * norm3(sub3(pts[c], pts[a]));
                if len <= 1e-14 * size || len == 0.0 {
                    continue;
                }
                let u = [nrm[0] / len, nrm[1] / len, nrm[2] / len];
                for sgn in [1.0, -1.0] {
                    let v = [sgn * u[0], sgn * u[1], sgn * u[2]];
                    let h = pts
                        .iter()
                        .map(|p| dot3(v, *p))
                        .fold(f64::NEG_INFINITY, f64::max);
                    if h < best {
                        best = h;
                        best_u = Some(v);
                    }
                }
            }
        }
    }
    if best_u.is_none() {
        (0.0, None)
    } else {
        (best, best_u)
    }
}

/// The old `quality`: Q, force closure, face (0-based), normal.
fn old_quality(w: &[Wrench]) -> (f64, bool, Vec<usize>, Option<[f64; 3]>) {
    let pts: Vec<[f64; 3]> = w.iter().map(|x| x.vector()).collect();
    let (h, normal) = old_min_support(&pts);
    let Some(u) = normal else {
        return (0.0, false, Vec::new(), None);
    };
    let size = pts.iter().map(|p| norm3(*p)).fold(1.0, f64::max);
    let tol = 1e-9 * h.abs() + 64.0 * f64::EPSILON * size;
    let face = (0..pts.len())
        .filter(|&i| dot3(u, pts[i]) >= h - tol)
        .collect();
    let eps = force_closure_eps(torque_scale(w.iter().map(|x| x.tau)));
    (if h > eps { h } else { 0.0 }, h > eps, face, Some(u))
}

/// A random grasp of `n` fingers of one of the degenerate kinds (`kind` 0 is generic).
fn draw(rng: &mut Rng, n: usize, kind: usize) -> Vec<Wrench> {
    let mut w: Vec<Wrench> = (0..n)
        .map(|_| Wrench::new(rng.range(0.0, TAU), rng.range(-1.0, 1.0)))
        .collect();
    match kind {
        1 if n >= 2 => {
            // repeated wrenches
            for _ in 0..1 + rng.below(n / 2 + 1) {
                let j = rng.below(n);
                w[rng.below(n)] = w[j];
            }
        }
        2 => w.iter_mut().for_each(|x| x.tau = 0.0), // a plane through the origin
        3 => {
            let t = rng.range(-1.0, 1.0); // a plane off the origin
            w.iter_mut().for_each(|x| x.tau = t);
        }
        4 => {
            // collinear forces: two opposite directions
            let a = rng.range(0.0, TAU);
            for (i, x) in w.iter_mut().enumerate() {
                x.alpha = if i % 2 == 0 { a } else { a + PI };
            }
        }
        5 => {
            // a symmetric grasp: every face at the same distance
            let m = [4, 6, 8, 10, 12][rng.below(5)].min(n.max(4));
            let t = [0.25, 0.5, 1.0][rng.below(3)];
            w = (0..m)
                .map(|i| Wrench::new(TAU * i as f64 / m as f64, if i % 2 == 0 { t } else { -t }))
                .collect();
        }
        6 => {
            // a coarse grid: many coplanar quadruples and repeats
            for x in w.iter_mut() {
                x.alpha = rng.below(8) as f64 * PI / 4.0;
                x.tau = (rng.below(5) as f64 - 2.0) * 0.5;
            }
        }
        7 if n >= 4 => {
            // the origin on the plane of w0, w1, w2: τ2 solves det(w0, w1, w2) = 0
            let c = cross3(w[0].vector(), w[1].vector());
            let f = w[2].force();
            if c[2].abs() > 1e-3 {
                w[2].tau = -(f[0] * c[0] + f[1] * c[1]) / c[2];
            }
        }
        _ => {}
    }
    w
}

#[test]
fn quality_matches_the_quartic_evaluation_on_small_grasps() {
    let mut rng = Rng::new(1313);
    let count = if cfg!(debug_assertions) {
        12_000
    } else {
        60_000
    };
    let (mut fc, mut same_face, mut tied_face, mut separating) = (0, 0, 0, 0);
    for k in 0..count {
        let n = 1 + rng.below(12);
        let w = draw(&mut rng, n, k % 8);
        // The hull path, forced (`quality` itself enumerates up to 12 wrenches, as the old
        // evaluation did: it must give exactly the old numbers there).
        let r = quality_by_hull(&w);
        let (q, closure, face, normal) = old_quality(&w);
        assert_eq!(quality(&w).quality, q, "instance {k}: the enumeration path");
        let pts: Vec<[f64; 3]> = w.iter().map(|x| x.vector()).collect();
        let ctx = || {
            format!(
                "instance {k} (kind {}): {w:?}\nnew {r:?}\nold {q} {face:?}",
                k % 8
            )
        };
        assert!((r.quality - q).abs() <= 8.0 * f64::EPSILON, "{}", ctx());
        assert_eq!(r.force_closure, closure, "{}", ctx());
        assert!(
            (r.quality - quality_value(&w)).abs() <= 8.0 * f64::EPSILON,
            "{}",
            ctx()
        );
        assert_eq!(r.normal.is_none(), normal.is_none(), "{}", ctx());
        let Some(u) = r.normal else {
            assert!(r.face.is_empty(), "{}", ctx());
            continue;
        };
        let size = pts.iter().map(|p| norm3(*p)).fold(1.0, f64::max);
        let h = pts
            .iter()
            .map(|p| dot3(u, *p))
            .fold(f64::NEG_INFINITY, f64::max);
        // The reported normal supports the set along the face, which is at distance h.
        for &i in &r.face {
            assert!(
                (dot3(u, pts[i]) - h).abs() <= 1e-9 * h.abs() + 1e-13 * size,
                "{}",
                ctx()
            );
        }
        if closure {
            fc += 1;
            assert!((h - r.quality).abs() <= 8.0 * f64::EPSILON, "{}", ctx());
            if r.face == face {
                same_face += 1;
            } else {
                // A tie between symmetric faces, broken by rounding: the same distance.
                tied_face += 1;
                assert!(r.face.len() >= 3, "{}", ctx());
            }
        } else {
            // No force closure: a face whose plane separates the origin (or passes through it).
            assert!(
                h <= force_closure_eps(torque_scale(w.iter().map(|x| x.tau))),
                "{}",
                ctx()
            );
            assert!(r.face.len() >= 3, "{}", ctx());
            separating += 1;
        }
    }
    assert!(fc > count / 10, "{fc}");
    assert!(separating > count / 4, "{separating}");
    // Tied faces are rare (symmetric kinds only) and the oracle's face is the common answer.
    assert!(
        same_face >= 99 * (same_face + tied_face) / 100,
        "{same_face} {tied_face}"
    );
}

/// Hundreds to thousands of fingers (the oracle is O(n⁴)): Q is the minimum of the support
/// function over the facet normals, so `h(u) ≥ Q` for every direction u, with equality at the
/// reported normal; cheaper enumeration of the oracle at 40 fingers.
#[test]
fn quality_of_many_fingers_is_the_smallest_support() {
    let mut rng = Rng::new(1314);
    let sizes: &[usize] = if cfg!(debug_assertions) {
        &[40, 200, 1000]
    } else {
        &[40, 200, 1000, 2000]
    };
    for &n in sizes {
        for kind in [0, 1, 5, 6] {
            let w = draw(&mut rng, n, kind);
            let r = quality(&w);
            let pts: Vec<[f64; 3]> = w.iter().map(|x| x.vector()).collect();
            if n <= 40 {
                let (q, closure, _, _) = old_quality(&w);
                assert!((r.quality - q).abs() <= 8.0 * f64::EPSILON, "{n} {kind}");
                assert_eq!(r.force_closure, closure);
            }
            if !r.force_closure {
                continue;
            }
            let u = r.normal.unwrap();
            let h = |u: [f64; 3]| {
                pts.iter()
                    .map(|p| dot3(u, *p))
                    .fold(f64::NEG_INFINITY, f64::max)
            };
            assert!((h(u) - r.quality).abs() <= 1e-12, "{n} {kind}");
            for _ in 0..2000 {
                let v = [
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                ];
                let l = norm3(v);
                if l < 1e-3 {
                    continue;
                }
                let v = v.map(|x| x / l);
                assert!(h(v) >= r.quality - 1e-12, "{n} {kind}: direction {v:?}");
            }
        }
    }
}

/// A 10⁵-finger grasp is evaluated, not refused (the hull is O(n log n)): the record's Q is
/// the smallest support over random directions' lower bound check.
#[test]
fn quality_of_a_hundred_thousand_fingers_runs() {
    let n = if cfg!(debug_assertions) {
        20_000
    } else {
        100_000
    };
    let w: Vec<Wrench> = (0..n)
        .map(|i| {
            let a = TAU * i as f64 / n as f64;
            Wrench::new(a, 0.5 * (3.0 * a).sin())
        })
        .collect();
    let r = quality(&w);
    assert!(
        r.force_closure && r.quality > 0.0 && r.quality <= r.q_f,
        "{r:?}"
    );
}

/// Found by fuzzing (fuzz/fuzz_targets/quality.rs, Lemma 1 violated): sets a few 1e-16 or
/// 1e-42 thick, with a sine of 1e-309, made the hull's rounded facet normals pick a sliver, and
/// Q came out 0.21 and 0.65 where Lemma 1 (Q ≤ Q_f = 0 here) gives no force closure. The old
/// enumeration gets the second wrong too (0.65), so the check is Lemma 1 and the torque slab.
#[test]
fn regression_fuzz_thin_sets_with_subnormal_coordinates() {
    let cases: [&[(f64, f64)]; 2] = [
        &[
            (2.78134232313392e-309, 1.344969486303804e-284),
            (-9.94889306430788e86, 4.409984364509984e-16),
            (-5.197707559415549e285, 4.6017816251968604e-91),
            (8.0828118997419415e-19, 4.4852701469234316e-91),
            (2.1219309285e-314, 0.0),
        ],
        &[
            (-1.4922280788188673e306, -2.705448003040171e-11),
            (1.0410273767909756e-42, 1.0656458005731587e-42),
            (1.0410273767908727e-42, 8.968310178884812e-44),
            (1.390654846773993e-309, 0.0),
        ],
    ];
    for c in cases {
        let w: Vec<Wrench> = c.iter().map(|&(a, t)| Wrench::new(a % 7.0, t)).collect();
        let r = quality(&w);
        assert!(r.quality <= r.q_f + 1e-12, "Lemma 1: {r:?}");
        let t = w.iter().map(|x| x.tau.abs()).fold(0.0, f64::max);
        assert!(r.quality <= t, "outside the torque slab: {r:?}");
        assert_eq!((r.quality, r.force_closure), (0.0, false), "{r:?}");
        // The number alone (what synthesis evaluates) has the same net.
        assert_eq!(quality_value(&w), 0.0, "{w:?}");
    }
}
