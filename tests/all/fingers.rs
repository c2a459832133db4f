//! Fingers of a real size (issue 11, part 2): margin from corners, separation between contacts,
//! for `solve` (the fourth finger) and `synth` (all four), checked against brute forces whose
//! corner distances are computed here independently (cumulative arc length around the boundary,
//! corners from the turn at each vertex), with the independent Q of `oracle::quality`.

use crate::dd::Dd;
use crate::oracle;
use crate::rng::Rng;
use crate::synth_oracle::random_polygon;
use grasp4::Polygon;
use grasp4::geometry::fingers::{FingerSize, part_diameter};
use grasp4::problem::{ContactSpec, Lambda, PolygonProblem, prepare};
use grasp4::solve_prepared;
use grasp4::synth::{SynthOptions, SynthProblem, synthesize};

const ANGLE: f64 = 20.0;

/// Arc-length positions of the corners (vertices turning by more than `ANGLE` degrees) and the
/// perimeter, computed from the vertex list alone.
fn corner_positions(v: &[[f64; 2]]) -> (Vec<f64>, Vec<f64>, f64) {
    let n = v.len();
    let lens: Vec<f64> = (0..n)
        .map(|i| {
            let b = v[(i + 1) % n];
            (b[0] - v[i][0]).hypot(b[1] - v[i][1])
        })
        .collect();
    let start: Vec<f64> = (0..n).map(|i| lens[..i].iter().sum()).collect();
    let perimeter: f64 = lens.iter().sum();
    let corners: Vec<f64> = (0..n)
        .filter(|&i| {
            let p = v[(i + n - 1) % n];
            let q = v[(i + 1) % n];
            let d1 = [v[i][0] - p[0], v[i][1] - p[1]];
            let d2 = [q[0] - v[i][0], q[1] - v[i][1]];
            let cos = (d1[0] * d2[0] + d1[1] * d2[1]) / (d1[0].hypot(d1[1]) * d2[0].hypot(d2[1]));
            cos.clamp(-1.0, 1.0).acos() > ANGLE.to_radians()
        })
        .map(|i| start[i])
        .collect();
    (start, corners, perimeter)
}

/// Distance along the boundary from the point at fraction `at` of edge `e` to the nearest
/// corner (infinite without corners).
fn corner_distance(v: &[[f64; 2]], e: usize, at: f64) -> f64 {
    let (start, corners, perim) = corner_positions(v);
    let b = v[(e + 1) % v.len()];
    let s = start[e] + at * (b[0] - v[e][0]).hypot(b[1] - v[e][1]);
    corners
        .iter()
        .map(|c| {
            let d = (s - c).abs();
            d.min(perim - d)
        })
        .fold(f64::INFINITY, f64::min)
}

fn point(v: &[[f64; 2]], e: usize, at: f64) -> [f64; 2] {
    let b = v[(e + 1) % v.len()];
    [
        v[e][0] + at * (b[0] - v[e][0]),
        v[e][1] + at * (b[1] - v[e][1]),
    ]
}

/// The squared distance between the points at fractions `p.1` of edge `p.0` and `q.1` of edge
/// `q.0`, in double-double.
fn dd_distance2(v: &[[f64; 2]], p: (usize, f64), q: (usize, f64)) -> Dd {
    let at = |(e, t): (usize, f64)| -> [Dd; 2] {
        let (a, b) = (v[e], v[(e + 1) % v.len()]);
        std::array::from_fn(|k| {
            Dd::from(a[k]).add(Dd::from(t).mul(Dd::from(b[k]).sub(Dd::from(a[k]))))
        })
    };
    let (a, b) = (at(p), at(q));
    let (dx, dy) = (a[0].sub(b[0]), a[1].sub(b[1]));
    dx.mul(dx).add(dy.mul(dy))
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// The wrench of a contact as the library defines it (α of the inward normal, τ about the
/// centre over λ).
fn wrench(poly: &Polygon, e: usize, at: f64, c: [f64; 2], lambda: f64) -> (f64, f64) {
    let p = poly.point_at(e, at);
    let n = poly.inward_normal(e);
    let t = ((p[0] - c[0]) * n[1] - (p[1] - c[1]) * n[0]) / lambda;
    (poly.normal_angle(e), t)
}

/// solve: the fourth finger's optimum over the margin and separation is never beaten by a fine
/// grid of feasible positions, and is itself feasible.
#[test]
fn solve_with_margin_and_separation_is_the_constrained_optimum() {
    let instances = if cfg!(debug_assertions) { 120 } else { 600 };
    let grid = if cfg!(debug_assertions) { 600 } else { 3000 };
    let (mut checked, mut binding) = (0, 0);
    for seed in 0..instances as u64 {
        let mut rng = Rng::new(seed ^ 0xF1_4E);
        let n = 3 + (seed % 7) as usize;
        let v = random_polygon(seed + 7000, n, seed % 3 == 0);
        let Ok(poly) = Polygon::new(v.clone()) else {
            continue;
        };
        let d = part_diameter(&poly);
        let margin = rng.range(0.0, 0.1) * d;
        let separation = rng.range(0.0, 0.4) * d;
        let fingers = [0, 1, 2].map(|_| ContactSpec::At {
            edge: rng.below(n),
            at: rng.unit(),
        });
        let problem = PolygonProblem {
            polygon: poly.clone(),
            lambda: Lambda::Gyration,
            center: None,
            fingers,
            fourth_edge: rng.below(n),
            margin,
            separation,
            corner_angle: ANGLE.to_radians(),
        };
        let Ok(prep) = prepare(&problem) else {
            continue; // the margin leaves nothing of the fourth edge
        };
        let sol = solve_prepared(&prep);
        let e = problem.fourth_edge;
        let fixed: Vec<(f64, f64)> = prep
            .contacts
            .iter()
            .map(|c| (c.wrench.alpha, c.wrench.tau))
            .collect();
        let pts: Vec<[f64; 2]> = prep.contacts.iter().map(|c| c.point).collect();
        let slack = 1e-9 * d;
        if let Some(t) = sol.tau() {
            let c = prep.fourth_contact(&poly, t);
            assert!(
                corner_distance(&v, e, c.at) >= margin - slack,
                "seed {seed}: the fourth finger is within the margin of a corner"
            );
            for p in &pts {
                assert!(
                    dist(c.point, *p) >= separation - slack,
                    "seed {seed}: the fourth finger is too close to a fixed one"
                );
            }
        }
        let mut grid_best = 0.0f64;
        for k in 0..=grid {
            let at = k as f64 / grid as f64;
            let p = point(&v, e, at);
            if corner_distance(&v, e, at) < margin || pts.iter().any(|q| dist(p, *q) < separation) {
                continue;
            }
            let w4 = wrench(&poly, e, at, prep.center, prep.lambda);
            let mut w = fixed.clone();
            w.push(w4);
            grid_best = grid_best.max(oracle::quality(&w));
        }
        assert!(
            grid_best <= sol.quality() + 1e-9 * sol.quality().max(1e-3),
            "seed {seed}: a feasible grid point has Q {grid_best} > solve's {}",
            sol.quality()
        );
        checked += 1;
        if prep.pieces.len() != 1 || prep.pieces[0] != prep.wrench_problem().edge_range {
            binding += 1;
        }
    }
    assert!(checked > instances / 2, "{checked}");
    assert!(
        binding > instances / 10,
        "the separation bound too rarely: {binding}"
    );
}

/// synth: a brute force over a grid of feasible placements never beats the certified upper
/// bound, and the reported grasp keeps the margin and the separation.
#[test]
fn synth_with_margin_and_separation_is_certified_for_the_constrained_problem() {
    // Debug builds (the CI's `cargo test`): 8 instances of 3 to 6 edges, 3 positions per edge
    // (≤ 2,380 subsets each); release: 40 instances of 3 to 6 edges, 9 positions per edge. (The
    // hexagon of seed 3, whose optimum lies on the separation, took 28 s in release before the
    // relaxation had separation cuts, and 6 minutes in debug; see docs/performance.md.)
    let debug = cfg!(debug_assertions) || std::env::var_os("GRASP4_DEBUG_SIZE").is_some();
    let instances = if debug { 8 } else { 40 };
    let per_edge = if debug { 3 } else { 9 };
    let mut binding = 0;
    for seed in 0..instances as u64 {
        let mut rng = Rng::new(seed ^ 0x5E_9A);
        let n = 3 + (seed % 4) as usize;
        let v = random_polygon(seed + 9100, n, seed % 2 == 0);
        let Ok(poly) = Polygon::new(v.clone()) else {
            continue;
        };
        let d = part_diameter(&poly);
        let lambda = poly.radius_of_gyration();
        let center = poly.centroid();
        let margin = rng.range(0.0, 0.06) * d;
        let separation = rng.range(0.05, 0.35) * d;
        let problem = SynthProblem {
            polygon: poly.clone(),
            lambda,
            center: Some(center),
            margin,
            separation,
            corner_angle: ANGLE.to_radians(),
        };
        let Ok(r) = synthesize(&problem, &SynthOptions::default()) else {
            continue;
        };
        assert!(r.certified, "seed {seed}: not certified");
        let slack = 1e-9 * d;
        for (i, c) in r.contacts.iter().enumerate() {
            assert!(
                corner_distance(&v, c.edge, c.at) >= margin - slack,
                "seed {seed}"
            );
            for c2 in &r.contacts[i + 1..] {
                assert!(dist(c.point, c2.point) >= separation - slack, "seed {seed}");
                // And as real numbers, with no slack: the contacts at their reported
                // fractions, in double-double (error ~1e-30 relative, far below the
                // margin the search keeps).
                let d2 = dd_distance2(&v, (c.edge, c.at), (c2.edge, c2.at));
                let gap = d2.sub(Dd::from(separation).mul(Dd::from(separation)));
                assert!(
                    !gap.is_neg(),
                    "seed {seed}: contacts closer than the separation by {}",
                    -gap.to_f64()
                );
            }
        }
        // The grid: `per_edge` feasible-by-margin positions per edge, every 4-subset that
        // keeps the separation.
        let mut cand: Vec<(usize, f64, [f64; 2])> = Vec::new();
        for e in 0..n {
            for k in 0..per_edge {
                let at = (k as f64 + 0.5) / per_edge as f64;
                if corner_distance(&v, e, at) >= margin {
                    cand.push((e, at, point(&v, e, at)));
                }
            }
        }
        let m = cand.len();
        let mut best = 0.0f64;
        for a in 0..m {
            for b in a + 1..m {
                if dist(cand[a].2, cand[b].2) < separation {
                    continue;
                }
                for c in b + 1..m {
                    if dist(cand[a].2, cand[c].2) < separation
                        || dist(cand[b].2, cand[c].2) < separation
                    {
                        continue;
                    }
                    for dd in c + 1..m {
                        if [a, b, c]
                            .iter()
                            .any(|&x| dist(cand[x].2, cand[dd].2) < separation)
                        {
                            continue;
                        }
                        let w: Vec<(f64, f64)> = [a, b, c, dd]
                            .iter()
                            .map(|&x| wrench(&poly, cand[x].0, cand[x].1, center, lambda))
                            .collect();
                        best = best.max(oracle::quality(&w));
                    }
                }
            }
        }
        assert!(
            best <= r.upper_bound + 1e-9,
            "seed {seed}: a feasible grid placement has Q {best} > the certified bound {}",
            r.upper_bound
        );
        // Does the separation bind? (Compare with point fingers at the same margin.)
        let free = synthesize(
            &SynthProblem {
                separation: 0.0,
                ..problem.clone()
            },
            &SynthOptions::default(),
        )
        .unwrap();
        assert!(r.quality <= free.upper_bound + 1e-9);
        if r.quality < free.quality - 1e-6 {
            binding += 1;
        }
    }
    assert!(
        binding >= if debug { 1 } else { 2 },
        "the separation bound too rarely: {binding}"
    );
}

/// Answers do not depend on the unit of length: scaling a part by 25.4 or by 1/1000 with the
/// default (relative) finger size scales the contacts and leaves Q unchanged.
#[test]
fn default_finger_size_is_unit_free() {
    let parts = [
        vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
        vec![
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ],
        random_polygon(31, 6, false),
    ];
    for v in parts {
        let run = |s: f64| {
            let poly =
                Polygon::new(v.iter().map(|p| [p[0] * s, p[1] * s]).collect::<Vec<_>>()).unwrap();
            let size = FingerSize::relative(&poly);
            let p = SynthProblem {
                lambda: poly.radius_of_gyration(),
                center: None,
                polygon: poly,
                margin: size.margin,
                separation: size.separation,
                corner_angle: size.corner_angle,
            };
            synthesize(&p, &SynthOptions::default()).unwrap()
        };
        let base = run(1.0);
        assert!(base.certified && base.force_closure);
        for s in [25.4, 1e-3] {
            let r = run(s);
            assert!(r.certified);
            assert!(
                (r.quality - base.quality).abs() <= 2e-9,
                "scale {s}: Q {} vs {}",
                r.quality,
                base.quality
            );
        }
    }
}

/// Issue 11's regressions: with the defaults no two contacts share a point and none sits on a
/// corner, on the unit square (two contacts were at (1, 1)) and on a 10-point star (two shared
/// its tip (0, 1.3)); with explicit zeros the old supremum comes back.
#[test]
fn default_fingers_do_not_share_a_point_or_sit_on_a_corner() {
    let square = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let star: Vec<[f64; 2]> = (0..20)
        .map(|k| {
            let t = std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * k as f64 / 10.0;
            let r = if k % 2 == 0 { 1.3 } else { 0.6 };
            [r * t.cos(), r * t.sin()]
        })
        .collect();
    for (k, v) in [square, star].into_iter().enumerate() {
        let poly = Polygon::new(v.clone()).unwrap();
        let size = FingerSize::relative(&poly);
        let mk = |m: f64, s: f64| SynthProblem {
            polygon: poly.clone(),
            lambda: poly.radius_of_gyration(),
            center: None,
            margin: m,
            separation: s,
            corner_angle: size.corner_angle,
        };
        let r = synthesize(&mk(size.margin, size.separation), &SynthOptions::default()).unwrap();
        assert!(r.certified && r.force_closure);
        for (i, c) in r.contacts.iter().enumerate() {
            assert!(corner_distance(&v, c.edge, c.at) >= size.margin * (1.0 - 1e-9));
            for c2 in &r.contacts[i + 1..] {
                assert!(dist(c.point, c2.point) >= size.separation * (1.0 - 1e-9));
            }
        }
        let zero = synthesize(&mk(0.0, 0.0), &SynthOptions::default()).unwrap();
        assert!(zero.quality >= r.quality - 1e-9);
        let min_pair = (0..4)
            .flat_map(|i| (i + 1..4).map(move |j| (i, j)))
            .map(|(i, j)| dist(zero.contacts[i].point, zero.contacts[j].point))
            .fold(f64::INFINITY, f64::min);
        println!("part {k}: point fingers' closest pair {min_pair}");
        if k == 0 {
            assert!(min_pair < 1e-9, "point fingers share a vertex: {min_pair}");
        }
    }
}

/// `synth --top K` lists the K best *distinct* edge multisets, each certified: no multiset not
/// listed before entry k has a grid placement above entry k's Q (+ tol), and every entry is a
/// different multiset, best first. The grid and Q are this file's brute force
/// (`oracle::quality`), independent of the search.
#[test]
fn top_k_lists_the_best_distinct_multisets_each_certified() {
    let instances = if cfg!(debug_assertions) { 4 } else { 16 };
    let per_edge = 5;
    let k_top = 4;
    let mut checked = 0;
    for seed in 0..instances as u64 {
        let n = 3 + (seed % 3) as usize;
        let v = random_polygon(seed + 4200, n, seed % 2 == 0);
        let Ok(poly) = Polygon::new(v.clone()) else {
            continue;
        };
        let lambda = poly.radius_of_gyration();
        let center = poly.centroid();
        let problem = SynthProblem {
            polygon: poly.clone(),
            lambda,
            center: Some(center),
            margin: 0.0,
            separation: 0.0,
            corner_angle: ANGLE.to_radians(),
        };
        let opts = SynthOptions {
            top: k_top,
            ..SynthOptions::default()
        };
        let Ok(r) = synthesize(&problem, &opts) else {
            continue;
        };
        if !r.force_closure {
            continue;
        }
        assert!(!r.top.is_empty(), "seed {seed}");
        assert_eq!(
            r.top[0].quality, r.quality,
            "seed {seed}: entry 0 is the result"
        );
        // The best grid Q of every multiset of edges.
        let mut grid_best: std::collections::HashMap<[usize; 4], f64> = Default::default();
        let pts: Vec<(usize, f64)> = (0..n)
            .flat_map(|e| (0..per_edge).map(move |k| (e, (k as f64 + 0.5) / per_edge as f64)))
            .collect();
        let m = pts.len();
        for a in 0..m {
            for b in a..m {
                for c in b..m {
                    for d in c..m {
                        let w: Vec<(f64, f64)> = [a, b, c, d]
                            .iter()
                            .map(|&x| wrench(&poly, pts[x].0, pts[x].1, center, lambda))
                            .collect();
                        let q = oracle::quality(&w);
                        let mut set = [pts[a].0, pts[b].0, pts[c].0, pts[d].0];
                        set.sort_unstable();
                        let e = grid_best.entry(set).or_insert(0.0);
                        *e = e.max(q);
                    }
                }
            }
        }
        for (k, t) in r.top.iter().enumerate() {
            assert!(t.certified, "seed {seed}: entry {k} not certified");
            assert!(t.quality <= t.upper_bound + 1e-12, "seed {seed}: entry {k}");
            let listed = &r.top[..k];
            assert!(
                listed.iter().all(|u| u.edges != t.edges),
                "seed {seed}: entry {k} repeats a multiset"
            );
            if k > 0 {
                assert!(
                    t.quality <= r.top[k - 1].quality + 1e-9,
                    "seed {seed}: order"
                );
            }
            for (set, &q) in &grid_best {
                if listed.iter().any(|u| u.edges == *set) {
                    continue;
                }
                assert!(
                    q <= t.quality + opts.tol + 1e-9,
                    "seed {seed}: multiset {set:?} has a grid grasp of Q {q} above entry {k} \
                     ({:?}, Q {})",
                    t.edges,
                    t.quality
                );
            }
            checked += 1;
        }
        // Fewer than K entries only when no other multiset has a grasp.
        if r.top.len() < k_top {
            for (set, &q) in &grid_best {
                assert!(
                    q <= 1e-9 || r.top.iter().any(|u| u.edges == *set),
                    "seed {seed}: {set:?} has Q {q} but the list stopped at {}",
                    r.top.len()
                );
            }
        }
    }
    assert!(checked >= instances, "only {checked} entries checked");
}
