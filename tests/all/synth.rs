//! `grasp4::synth` — the bounds it relies on, its certificate, its invariances and its regions.
//! (The cross-check against the independent brute force is in `synth_cross`.)

use crate::rng::Rng;
use grasp4::geometry::polygon::Polygon;
use grasp4::interval::Interval;
use grasp4::method::quality::quality_value;
use grasp4::method::wrench::Wrench;
use grasp4::synth::{SynthOptions, SynthProblem, box_min_quality, box_upper_bound, synthesize};
use std::f64::consts::TAU;

fn random_box(rng: &mut Rng) -> ([f64; 4], [Interval; 4]) {
    // Forces roughly 90° apart (so that many boxes hold force-closure grasps) or uniform.
    let spread = rng.unit() < 0.7;
    let base = rng.range(0.0, TAU);
    let alphas: [f64; 4] = std::array::from_fn(|k| {
        if spread {
            (base + k as f64 * TAU / 4.0 + rng.range(-0.6, 0.6)).rem_euclid(TAU)
        } else {
            rng.range(0.0, TAU)
        }
    });
    let iv = std::array::from_fn(|_| {
        let a = rng.range(-0.6, 0.4);
        Interval::new(a, a + rng.range(0.0, 0.5))
    });
    (alphas, iv)
}

fn q_of(alphas: &[f64; 4], tau: &[f64; 4]) -> f64 {
    let w: [Wrench; 4] = std::array::from_fn(|i| Wrench::new(alphas[i], tau[i]));
    quality_value(&w)
}

/// Fact 3 of the issue, and the sharper form used: the smallest Q over a box is attained at the
/// all-lower or all-upper corner — hence it equals the minimum over all 16 corners, and no
/// sampled point of the box is below it.
#[test]
fn box_minimum_is_at_two_corners() {
    let mut rng = Rng::new(31);
    let mut nonzero = 0;
    for _ in 0..3000 {
        let (alphas, iv) = random_box(&mut rng);
        let m = box_min_quality(&alphas, &iv);
        let mut corners = f64::INFINITY;
        for c in 0..16u32 {
            let tau: [f64; 4] = std::array::from_fn(|i| {
                if c >> i & 1 == 0 {
                    iv[i].min
                } else {
                    iv[i].max
                }
            });
            corners = corners.min(q_of(&alphas, &tau));
        }
        assert!(
            (m - corners).abs() <= 1e-12,
            "two corners {m} vs 16 corners {corners}"
        );
        for _ in 0..20 {
            let tau: [f64; 4] = std::array::from_fn(|i| rng.range(iv[i].min, iv[i].max));
            assert!(q_of(&alphas, &tau) >= m - 1e-12);
        }
        if m > 0.0 {
            nonzero += 1;
        }
    }
    assert!(nonzero > 100, "too few force-closure boxes ({nonzero})");
}

/// Fact 3: the Q of the hull of the 8 segment ends bounds Q over the box.
#[test]
fn box_upper_bound_is_never_beaten() {
    let mut rng = Rng::new(32);
    for _ in 0..3000 {
        let (alphas, iv) = random_box(&mut rng);
        let ub = box_upper_bound(&alphas, &iv);
        for _ in 0..20 {
            let tau: [f64; 4] = std::array::from_fn(|i| rng.range(iv[i].min, iv[i].max));
            assert!(q_of(&alphas, &tau) <= ub + 1e-12);
        }
    }
}

fn problem(v: Vec<[f64; 2]>, lambda: f64, margin: f64) -> SynthProblem {
    let polygon = Polygon::new(v).expect("valid polygon");
    let center = polygon.centroid();
    SynthProblem {
        polygon,
        lambda,
        center: Some(center),
        margin,
        separation: 0.0,
        corner_angle: 0.0,
    }
}

fn star(rng: &mut Rng, n: usize) -> Vec<[f64; 2]> {
    loop {
        let mut ang: Vec<f64> = (0..n).map(|_| rng.range(0.0, TAU)).collect();
        ang.sort_by(f64::total_cmp);
        let ok = (0..n).all(|i| {
            let d = if i + 1 < n {
                ang[i + 1] - ang[i]
            } else {
                ang[0] + TAU - ang[i]
            };
            d > 0.1
        });
        if ok {
            return ang
                .iter()
                .map(|a| {
                    let r = rng.range(0.5, 1.0);
                    [r * a.cos(), r * a.sin()]
                })
                .collect();
        }
    }
}

/// The unit square: pairs of fingers meet at opposite corners, Q = 1/(2√2).
#[test]
fn square_optimum_is_known() {
    let r = synthesize(
        &problem(
            vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
            1.0,
            0.0,
        ),
        &SynthOptions::default(),
    )
    .expect("a valid synthesis problem");
    assert!(r.certified && r.force_closure);
    assert!(
        (r.quality - 1.0 / 8f64.sqrt()).abs() < 1e-9,
        "{}",
        r.quality
    );
    assert!(r.upper_bound >= r.quality && r.upper_bound - r.quality <= 1e-9);
    assert_eq!(r.contacts.len(), 4);
    // The contacts' own Q is the reported quality.
    let w: Vec<Wrench> = r
        .contacts
        .iter()
        .map(|c| Wrench::new(c.alpha, c.tau))
        .collect();
    assert!((quality_value(&w) - r.quality).abs() < 1e-15);
}

/// Rotating the vertex list, reversing the orientation and translating far from the origin
/// leave the optimum unchanged (to 1e-9).
#[test]
fn invariant_under_relabelling_reversal_translation() {
    let mut rng = Rng::new(33);
    for n in [3, 4, 5, 6, 7] {
        let v = star(&mut rng, n);
        let base = synthesize(&problem(v.clone(), 1.0, 0.0), &SynthOptions::default())
            .expect("a valid synthesis problem");
        assert!(base.certified);
        let mut rot = v.clone();
        rot.rotate_left(2 % n);
        let mut rev = v.clone();
        rev.reverse();
        let far: Vec<[f64; 2]> = v.iter().map(|p| [p[0] + 1e4, p[1] - 3e4]).collect();
        for (what, w) in [("rotated", rot), ("reversed", rev), ("translated", far)] {
            let r = synthesize(&problem(w, 1.0, 0.0), &SynthOptions::default())
                .expect("a valid synthesis problem");
            assert!(r.certified);
            assert!(
                (r.quality - base.quality).abs() <= 1e-9,
                "n = {n}, {what}: {} vs {}",
                r.quality,
                base.quality
            );
        }
    }
}

/// The upper bound is never beaten by any sampled placement, and with margins no contact is
/// closer than the margin to an edge end.
#[test]
fn upper_bound_never_beaten_by_samples_and_margin_respected() {
    let mut rng = Rng::new(34);
    for k in 0..12 {
        let n = 3 + k % 6;
        let v = star(&mut rng, n);
        let margin = if k % 2 == 0 { 0.0 } else { 0.05 };
        let p = problem(v, 1.0, margin);
        let r = synthesize(&p, &SynthOptions::default()).expect("a valid synthesis problem");
        assert!(r.certified);
        for c in &r.contacts {
            let len = p.polygon.edge_length(c.edge);
            assert!(c.at * len >= margin - 1e-12 && (1.0 - c.at) * len >= margin - 1e-12);
        }
        let edges: Vec<usize> = (0..n)
            .filter(|&e| p.polygon.edge_length(e) >= 2.0 * margin)
            .collect();
        for _ in 0..2000 {
            let w: Vec<Wrench> = (0..4)
                .map(|_| {
                    let e = edges[rng.below(edges.len())];
                    let len = p.polygon.edge_length(e);
                    let at = rng.range(margin / len, 1.0 - margin / len);
                    let pt = p.polygon.point_at(e, at);
                    let nrm = p.polygon.inward_normal(e);
                    Wrench::new(
                        p.polygon.normal_angle(e),
                        grasp4::geometry::polygon::torque(pt, nrm, p.center_point(), p.lambda),
                    )
                })
                .collect();
            assert!(quality_value(&w) <= r.upper_bound + 1e-12);
        }
    }
}

/// Regions: random placements inside the reported segments never fall below F · quality, and
/// the reported minimum is attained (it is exact, from the two corners).
#[test]
fn regions_hold_their_guarantee() {
    let mut rng = Rng::new(35);
    for k in 0..10 {
        let v = star(&mut rng, 3 + k % 5);
        let f = [0.5, 0.8, 0.9, 0.95, 0.99][k % 5];
        let p = problem(v, 1.0, 0.0);
        let r = synthesize(
            &p,
            &SynthOptions {
                regions: Some(f),
                ..SynthOptions::default()
            },
        )
        .expect("a valid synthesis problem");
        let reg = r.regions.as_ref().expect("regions");
        assert!(reg.min_quality >= f * r.quality - 1e-12);
        // The proven bound is below the float minimum, and only by rounding.
        assert!(reg.min_quality_lo <= reg.min_quality, "{reg:?}");
        assert!(reg.min_quality_lo >= reg.min_quality - 1e-12, "{reg:?}");
        let mut seen_min = f64::INFINITY;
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
            let q = quality_value(&w);
            assert!(
                q >= f * r.quality - 1e-12,
                "placement in the regions has Q = {q} < {f} × {}",
                r.quality
            );
            seen_min = seen_min.min(q);
        }
        assert!(seen_min >= reg.min_quality - 1e-12);
        assert!(seen_min >= reg.min_quality_lo - 1e-13);
        // Each segment contains its optimal contact and has positive length.
        for (s, c) in reg.segments.iter().zip(&r.contacts) {
            assert_eq!(s.edge, c.edge);
            assert!(s.at_min <= c.at + 1e-12 && c.at <= s.at_max + 1e-12);
            assert!(s.at_max > s.at_min);
        }
    }
}

/// Fact 2 of the issue: coordinate ascent with the one-finger analytic solver stalls at kinks.
/// On the unit square (optimum 1/(2√2), pairs of fingers meeting at opposite corners), started
/// from random placements on the four sides, it mostly ends below the optimum — which is why
/// synthesis uses it only for incumbents and proves the optimum by bounds.
#[test]
fn coordinate_ascent_alone_stalls_below_the_optimum() {
    use grasp4::method::solver::solve_optimum;
    use grasp4::problem::FourthFinger;
    use grasp4::problem::edge_torque;
    let sq = Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap();
    let c = sq.centroid();
    let corners = grasp4::geometry::fingers::Corners::new(&sq, 0.0);
    let maps: Vec<_> = (0..4)
        .map(|e| edge_torque(&sq, &corners, e, c, 1.0, 0.0).unwrap())
        .collect();
    let best = 1.0 / 8f64.sqrt();
    let mut rng = Rng::new(36);
    let (mut stalled, mut runs) = (0, 0);
    for _ in 0..200 {
        let mut tau: [f64; 4] = std::array::from_fn(|i| maps[i].tau(rng.unit()));
        let q_of = |t: &[f64; 4]| q_of(&std::array::from_fn(|i| maps[i].alpha), t);
        if q_of(&tau) <= 0.0 {
            continue;
        }
        for _ in 0..50 {
            let mut moved = false;
            for i in 0..4 {
                let others: Vec<usize> = (0..4).filter(|&j| j != i).collect();
                let sol = solve_optimum(&FourthFinger {
                    fixed: std::array::from_fn(|k| {
                        Wrench::new(maps[others[k]].alpha, tau[others[k]])
                    }),
                    alpha: maps[i].alpha,
                    edge_range: maps[i].range(),
                });
                if let Some(t) = sol.tau()
                    && sol.quality() > q_of(&tau) * (1.0 + 1e-12)
                {
                    tau[i] = t;
                    moved = true;
                }
            }
            if !moved {
                break;
            }
        }
        runs += 1;
        let q = q_of(&tau);
        assert!(q <= best + 1e-12);
        if q < best - 1e-6 {
            stalled += 1;
        }
    }
    println!(
        "coordinate ascent on the square: {stalled} of {runs} runs end more than 1e-6 below the optimum"
    );
    assert!(runs >= 50 && 2 * stalled > runs, "{stalled} of {runs}");
    let r = synthesize(
        &problem(
            vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
            1.0,
            0.0,
        ),
        &SynthOptions::default(),
    )
    .expect("a valid synthesis problem");
    assert!((r.quality - best).abs() < 1e-9);
}

/// The library validates what the command line used to check alone: λ = NaN used to return
/// `force_closure = false, certified = true`, and λ = −1 a "certified" Q = 0.354.
#[test]
fn synthesize_rejects_invalid_problems() {
    let sq = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let field =
        |p: SynthProblem, o: SynthOptions| synthesize(&p, &o).unwrap_err().field().to_string();
    let d = SynthOptions::default;
    assert_eq!(field(problem(sq.clone(), f64::NAN, 0.0), d()), "lambda");
    assert_eq!(field(problem(sq.clone(), -1.0, 0.0), d()), "lambda");
    assert_eq!(field(problem(sq.clone(), 0.0, 0.0), d()), "lambda");
    assert_eq!(field(problem(sq.clone(), 1e-320, 0.0), d()), "lambda");
    assert_eq!(field(problem(sq.clone(), 1.0, -0.1), d()), "margin");
    assert_eq!(
        field(problem(sq.clone(), 1.0, f64::INFINITY), d()),
        "margin"
    );
    assert_eq!(field(problem(sq.clone(), 1.0, 0.6), d()), "margin");
    let mut p = problem(sq.clone(), 1.0, 0.0);
    p.center = Some([f64::NAN, 0.5]);
    assert_eq!(field(p, d()), "center");
    for tol in [0.0, -1e-9, f64::NAN] {
        let o = SynthOptions { tol, ..d() };
        assert_eq!(field(problem(sq.clone(), 1.0, 0.0), o), "tol");
    }
    for f in [0.0, 1.5, f64::NAN] {
        let o = SynthOptions {
            regions: Some(f),
            ..d()
        };
        assert_eq!(field(problem(sq.clone(), 1.0, 0.0), o), "regions");
    }
}

/// A relaxation LP that stops at its pivot limit never prunes its box: with a limit of 0 pivots
/// (no LP converges) the search only refines more, and the certified optimum is the same.
#[test]
fn unconverged_relaxation_lps_never_prune() {
    // Without relaxation pruning the search needs many more boxes: a coarse tolerance keeps it
    // short (the property does not depend on it).
    let tol = 1e-3;
    let mut rng = Rng::new(0x1A1A);
    for _ in 0..3 {
        let n = 3 + rng.below(2);
        let p = problem(star(&mut rng, n), 1.0, 0.0);
        let base = synthesize(&p, &SynthOptions::default()).unwrap();
        let capped = synthesize(
            &p,
            &SynthOptions {
                lp_max_pivots: 0,
                tol,
                ..SynthOptions::default()
            },
        )
        .unwrap();
        assert!(capped.lp_not_converged > 0, "{capped:?}");
        assert!(capped.certified, "{capped:?}");
        // Its grasp is within tol of the optimum, and its bound is still a bound.
        assert!(
            capped.quality >= base.quality - tol && capped.quality <= base.upper_bound + 1e-12,
            "{} vs {}",
            capped.quality,
            base.quality
        );
        assert!(capped.upper_bound >= base.quality - 1e-9);
        assert_eq!(base.lp_not_converged, 0);
    }
}

/// A set cancellation flag ends the search at its next check (`CANCEL_EVERY` boxes): the
/// result says so, is not certified, and its `upper_bound` is still a bound (≥ the certified
/// optimum of the same problem); an unset flag changes nothing.
#[test]
fn a_cancelled_search_stops_early_with_a_true_bound() {
    use grasp4::synth::{CANCEL_EVERY, Cancel};
    use std::sync::atomic::AtomicBool;
    static SET: AtomicBool = AtomicBool::new(true);
    static UNSET: AtomicBool = AtomicBool::new(false);
    // A regular 16-gon: ≈ 3,000 boxes (its symmetric optima), well over two checks.
    let n = 16;
    let v: Vec<[f64; 2]> = (0..n)
        .map(|k| {
            let a = TAU * k as f64 / n as f64;
            [a.cos(), a.sin()]
        })
        .collect();
    let p = problem(v, 1.0, 0.0);
    let full = synthesize(&p, &SynthOptions::default()).unwrap();
    assert!(full.certified && !full.cancelled && full.boxes > 2 * CANCEL_EVERY);
    let with = |flag: &'static AtomicBool| {
        let opts = SynthOptions {
            cancel: Some(Cancel(flag)),
            ..SynthOptions::default()
        };
        synthesize(&p, &opts).unwrap()
    };
    let cut = with(&SET);
    assert!(cut.cancelled && cut.capped && !cut.certified, "{cut:?}");
    assert!(cut.boxes <= 4 * CANCEL_EVERY, "{}", cut.boxes);
    assert!(cut.upper_bound >= full.q_enclosure[0]);
    let same = with(&UNSET);
    assert!(!same.cancelled && same.certified);
    assert_eq!((same.quality, same.boxes), (full.quality, full.boxes));
}
