//! The analytic solver against the independent brute force of `oracle` (in the testkit, sharing
//! no code with the library) on many seeded random instances, degenerate ones included.
//!
//! For each instance: the brute-force best Q over R_edge never beats the analytic Q by more than
//! 1e-9 (relative); the analytic Q is the true Q of the returned grasp (re-evaluated by the
//! oracle); R_fc matches the oracle's force-closure set; and the count of instances where the
//! paper's own procedure (§III-D) falls short of the true optimum is reported per case.

use crate::dd;
use crate::oracle;
use crate::rng::Rng;
use grasp4::geometry::polygon::Polygon;
use grasp4::interval::Interval;
use grasp4::method::solver::solve;
use grasp4::method::wrench::Wrench;
use grasp4::problem::FourthFinger;
use grasp4::problem::{ContactSpec, Lambda, PolygonProblem, prepare};
use std::collections::BTreeMap;
use std::f64::consts::{PI, TAU};

/// The kinds of instance generated, to cover every case and the degenerate ones.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Kind {
    /// Uniform directions and torques.
    Generic,
    /// Two fixed fingers on one edge (parallel forces).
    TwoOnOneEdge,
    /// The fourth force parallel to a fixed one.
    FourthParallel,
    /// Exactly antiparallel forces (opposite polygon edges).
    Antiparallel,
    /// A short edge: the optimum is often at an edge end.
    ShortEdge,
    /// Small torques: the fixed face is near, plateaus appear.
    NearFixedFace,
    /// An edge range far from R_fc: empty feasible set.
    FarEdge,
    /// Four forces 90° apart (a rectangle-like object).
    Rectangle,
    /// Nearly parallel or antiparallel forces (1e-15 to 1e-6 rad off): the tolerance borders.
    NearParallel,
    /// Torques and torque ranges of 1e3 to 1e9 (a part in millimetres with λ = 1, or a tiny λ).
    LargeTorque,
    /// Torques and torque ranges of 1e-9 to 1e-3 (a huge λ): the polytope is thin, Q ~ τ.
    TinyTorque,
    /// Polygon mode: coordinates in the thousands (a part drawn in millimetres), λ = 1.
    MmPart,
    /// Polygon mode: a unit-size part with λ from 1e-9 to 1e9.
    ExtremeLambda,
}

const KINDS: [Kind; 13] = [
    Kind::Generic,
    Kind::TwoOnOneEdge,
    Kind::FourthParallel,
    Kind::Antiparallel,
    Kind::ShortEdge,
    Kind::NearFixedFace,
    Kind::FarEdge,
    Kind::Rectangle,
    Kind::NearParallel,
    Kind::LargeTorque,
    Kind::TinyTorque,
    Kind::MmPart,
    Kind::ExtremeLambda,
];

/// Instances per kind: the kinds of scale (issue 8) get at least 3,000 each.
fn per_kind(kind: Kind) -> usize {
    match kind {
        Kind::LargeTorque | Kind::TinyTorque | Kind::MmPart | Kind::ExtremeLambda => 3000,
        _ => 1300,
    }
}

/// A random star-shaped polygon of 3–8 vertices, of size `size` around `offset`, three random
/// contacts and a random fourth edge, prepared into wrench space with `lambda`.
fn polygon_instance(rng: &mut Rng, size: f64, offset: [f64; 2], lambda: f64) -> FourthFinger {
    loop {
        let n = 3 + rng.below(6);
        let v = crate::draw::star(rng, n, size, offset);
        let Ok(polygon) = Polygon::new(v) else {
            continue;
        };
        let fingers = std::array::from_fn(|_| ContactSpec::At {
            edge: rng.below(n),
            at: rng.range(0.0, 1.0),
        });
        let problem = PolygonProblem {
            polygon,
            lambda: Lambda::Value(lambda),
            center: None,
            fingers,
            fourth_edge: rng.below(n),
            margin: 0.0,
            separation: 0.0,
            corner_angle: 0.0,
        };
        if let Ok(p) = prepare(&problem) {
            return *p.wrench_problem();
        }
    }
}

/// An instance of `kind`; four in five (except [`Kind::FarEdge`]) are redrawn until they have a
/// force-closure position, so that every case is well populated (the others check the claims of
/// "no force closure" against the brute force).
fn instance(rng: &mut Rng, kind: Kind) -> FourthFinger {
    let want_fc = kind != Kind::FarEdge && rng.unit() < 0.8;
    let mut p = draw(rng, kind);
    for _ in 0..200 {
        if !want_fc || solve(&p).force_closure() {
            break;
        }
        p = draw(rng, kind);
    }
    p
}

fn draw(rng: &mut Rng, kind: Kind) -> FourthFinger {
    match kind {
        Kind::MmPart => {
            let size = 10f64.powf(rng.range(3.0, 4.0));
            let offset = [rng.range(-1e4, 1e4), rng.range(-1e4, 1e4)];
            return polygon_instance(rng, size, offset, 1.0);
        }
        Kind::ExtremeLambda => {
            let lambda = 10f64.powf(rng.range(-9.0, 9.0));
            let offset = [rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)];
            let size = rng.range(0.5, 2.0);
            return polygon_instance(rng, size, offset, lambda);
        }
        _ => {}
    }
    let mut a = [0.0; 4];
    for x in a.iter_mut() {
        *x = rng.range(0.0, TAU);
    }
    let mut t = [0.0; 3];
    for x in t.iter_mut() {
        *x = rng.range(-1.5, 1.5);
    }
    let mut lo = rng.range(-2.5, 1.5);
    let mut len = rng.range(0.2, 3.0);
    match kind {
        Kind::Generic => {}
        Kind::TwoOnOneEdge => {
            let i = rng.below(3);
            let j = (i + 1 + rng.below(2)) % 3;
            a[j] = a[i];
        }
        Kind::FourthParallel => a[3] = a[rng.below(3)],
        Kind::Antiparallel => {
            let i = rng.below(4);
            let j = (i + 1 + rng.below(3)) % 4;
            a[j] = (a[i] + PI) % TAU;
        }
        Kind::ShortEdge => len = rng.range(0.01, 0.3),
        Kind::NearFixedFace => {
            for x in t.iter_mut() {
                *x *= 0.1;
            }
            lo = rng.range(-0.6, 0.3);
            len = rng.range(0.3, 1.5);
        }
        Kind::FarEdge => {
            lo = if rng.unit() < 0.5 { -8.0 } else { 6.0 };
            len = 1.0;
        }
        Kind::NearParallel => {
            let i = rng.below(4);
            let j = (i + 1 + rng.below(3)) % 4;
            let off =
                10f64.powf(rng.range(-15.0, -6.0)) * if rng.unit() < 0.5 { -1.0 } else { 1.0 };
            let flip = if rng.unit() < 0.3 { PI } else { 0.0 };
            a[j] = (a[i] + flip + off).rem_euclid(TAU);
        }
        Kind::LargeTorque | Kind::TinyTorque => {
            let e = if kind == Kind::LargeTorque {
                rng.range(3.0, 9.0)
            } else {
                rng.range(-9.0, -3.0)
            };
            let k = 10f64.powf(e);
            for x in t.iter_mut() {
                *x *= k;
            }
            lo *= k;
            len *= k;
        }
        Kind::MmPart | Kind::ExtremeLambda => unreachable!("polygon kinds are drawn above"),
        Kind::Rectangle => {
            let base = rng.range(0.0, TAU);
            let perm = [0usize, 1, 2, 3];
            let mut p = perm;
            for i in (1..4).rev() {
                p.swap(i, rng.below(i + 1));
            }
            for (k, x) in a.iter_mut().enumerate() {
                *x = (base + p[k] as f64 * PI / 2.0) % TAU;
            }
        }
    }
    FourthFinger {
        fixed: [
            Wrench::new(a[0], t[0]),
            Wrench::new(a[1], t[1]),
            Wrench::new(a[2], t[2]),
        ],
        alpha: a[3],
        edge_range: Interval::new(lo, lo + len),
    }
}

fn as_pairs(p: &FourthFinger) -> [(f64, f64); 3] {
    p.fixed.map(|w| (w.alpha, w.tau))
}

#[derive(Default, Debug)]
struct Tally {
    instances: usize,
    solved: usize,
    no_fc: usize,
    plateaus: usize,
    paper_short: usize,
    d0_binds: usize,
    paper_fallback: usize,
    worst_rel: f64,
}

/// The absolute resolution of Q in double precision for torques up to 1 (see the test).
const RESOLUTION: f64 = 64.0 * f64::EPSILON;

/// The torque scale of an instance: the largest |τ| of the fixed fingers and of R_edge's ends.
fn scale_of(p: &FourthFinger) -> f64 {
    p.fixed
        .iter()
        .map(|w| w.tau.abs())
        .chain([p.edge_range.min.abs(), p.edge_range.max.abs()])
        .fold(0.0, f64::max)
}

/// 23,700 seeded instances (1,300 of each of the nine original kinds, 3,000 of each of the four
/// kinds of scale): never beaten by the brute force, Q is the true Q, R_fc matches.
///
/// Every comparison of Q is made twice: in double precision (the oracle's own values) and in
/// double-double (`dd`, ~106 bits) at the same two torques, the oracle's best and the
/// analytic one. The double-double comparison is the one asserted, so that where the oracle's
/// double-precision evaluation runs out of precision no instance is dropped; how far the
/// oracle's double-precision Q is from the double-double one is reported per kind.
#[test]
fn analytic_never_beaten_by_brute_force() {
    let mut rng = Rng::new(0x6EA5_F004);
    let mut by_case: BTreeMap<String, Tally> = BTreeMap::new();
    let mut by_kind: BTreeMap<String, Tally> = BTreeMap::new();
    let mut worst = (0.0f64, String::new());
    let mut paper_examples: Vec<String> = Vec::new();
    let mut r_fc_checked = 0usize;
    let mut r_fc_far = 0usize;
    let mut r_fc_dd_checked = 0usize;
    let mut total_of_kind: BTreeMap<String, usize> = BTreeMap::new();
    let mut oracle_f64_err: BTreeMap<String, f64> = BTreeMap::new();
    // Per kind: instances beaten by more than 1e-9 relative but within the floor; instances
    // whose reported Q is off by more than 1e-9 relative but within the floor.
    let mut tallies: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    for &kind in &KINDS {
        for _ in 0..per_kind(kind) {
            let p = instance(&mut rng, kind);
            *total_of_kind.entry(format!("{kind:?}")).or_default() += 1;
            let s = solve(&p);
            let r = p.edge_range;
            let scale = scale_of(&p);
            let (ot, oq) = oracle::best_fourth(as_pairs(&p), p.alpha, r.min, r.max);
            // The two Q values in double-double.
            let oq_dd = if oq > 0.0 {
                dd::q4(as_pairs(&p), p.alpha, ot)
            } else {
                0.0
            };
            let sq_dd = s.tau().map_or(0.0, |t| dd::q4(as_pairs(&p), p.alpha, t));
            if oq_dd > 0.0 {
                let e = oracle_f64_err.entry(format!("{kind:?}")).or_default();
                *e = e.max((oq - oq_dd).abs() / oq_dd);
            }
            // The resolution of double precision at this scale: D's numerator has terms of size
            // T and its denominator max(1, T), so D (and Q) carry an absolute rounding error of
            // a few ε · min(1, T) (the wrench coordinates themselves are rounded by ε / 2).
            let floor = RESOLUTION * scale.min(1.0);
            // 1. Never beaten by more than 1e-9 relative (decided in double-double), or, when Q
            //    is so small that 1e-9 of it is below the floor, by more than the floor.
            let rel = if oq_dd > 0.0 {
                (oq_dd - sq_dd) / oq_dd
            } else {
                0.0
            };
            let tally = tallies.entry(format!("{kind:?}")).or_default();
            if rel > 1e-9 {
                tally.0 += 1;
            }
            let q_err = (sq_dd - s.quality()).abs();
            if q_err > 1e-9 * sq_dd {
                tally.1 += 1;
            }
            assert!(
                oq_dd - sq_dd <= 1e-9 * oq_dd + floor,
                "{kind:?}: brute force Q = {oq} ({oq_dd} in double-double) at tau4 = {ot} beats \
                 analytic Q = {} ({sq_dd}) at {:?}\n{p:?}",
                s.quality(),
                s.tau()
            );
            if rel > worst.0 {
                worst = (rel, format!("{kind:?} {p:?}"));
            }
            // 2. The analytic Q is the true Q of the returned grasp, to 1e-9 relative.
            if let Some(t) = s.tau() {
                assert!(r.contains(t), "tau4 = {t} outside R_edge {r:?}");
                let mut w = as_pairs(&p).to_vec();
                w.push((p.alpha, t));
                let q = oracle::quality(&w);
                assert!(
                    q_err <= 1e-9 * sq_dd + floor,
                    "{kind:?}: analytic Q = {} but the grasp's true Q = {sq_dd} (oracle: {q})\n{p:?}",
                    s.quality()
                );
                assert!(s.force_closure() && s.quality() > 0.0);
                if let Some(pl) = s.plateau() {
                    assert!(pl.min <= t && t <= pl.max, "tau outside plateau");
                    // Q is flat on the plateau.
                    for f in [0.1, 0.5, 0.9] {
                        let x = pl.min + f * (pl.max - pl.min);
                        let qx = dd::q4(as_pairs(&p), p.alpha, x);
                        assert!(
                            (qx - s.quality()).abs() <= 1e-9 * s.quality() + floor,
                            "plateau not flat at {x}: {qx} vs {}",
                            s.quality()
                        );
                    }
                }
            } else {
                assert!(!s.force_closure() && s.quality() == 0.0);
                assert!(s.reason().is_some());
                // Q ≤ min(1, T) for torques up to T: "no force closure" is checked relative to it.
                assert!(
                    oq_dd <= 1e-9 * scale.min(1.0),
                    "{kind:?}: no force closure claimed, brute force finds Q = {oq_dd}\n{p:?}"
                );
            }
            // 3. R_fc. (a) In double-double, at every instance: Q > 0 just inside each finite
            //    end and Q = 0 just outside it (δ = 1e-6 of the end's size), and Q > 0 inside.
            let q_at = |t: f64| dd::q4(as_pairs(&p), p.alpha, t);
            let min_sine = [(0, 1), (0, 2), (1, 2)]
                .iter()
                .map(|&(a, b)| (p.fixed[a].alpha - p.fixed[b].alpha).sin().abs())
                .fold(1.0, f64::min);
            let t_s = scale.max(f64::MIN_POSITIVE);
            let fc = s.r_fc.map(|r| r.range);
            if let Some(i) = fc {
                for (end, inward) in [(i.min, 1.0), (i.max, -1.0)] {
                    if !end.is_finite() {
                        continue;
                    }
                    // The end −u/v (see `range`; v is the sine of the angle between two fixed
                    // forces) is only defined by the inputs to about ε / |v| relative: the
                    // force components are rounded by ε / 2, which moves v by ~ε. δ covers it.
                    let rel = 1e-6 + RESOLUTION / min_sine;
                    let d = (rel * end.abs().max(t_s)).min(0.25 * i.len());
                    if d > 0.0 {
                        assert!(
                            q_at(end + inward * d) > 0.0,
                            "{kind:?}: R_fc {i:?}, but no force closure just inside {end}\n{p:?}"
                        );
                    }
                    let d = rel * end.abs().max(t_s);
                    assert!(
                        q_at(end - inward * d) == 0.0,
                        "{kind:?}: R_fc {i:?}, but force closure just outside {end}\n{p:?}"
                    );
                }
                r_fc_dd_checked += 1;
            }
            // (b) Against the oracle's sampled force-closure set on a window, where the oracle's
            //     double-precision tolerances (1e-12 relative to max(1, |w|)) resolve it: torques
            //     of order 1 and ends within ±1e3 (nearly parallel forces put ends at 1e6 and
            //     beyond; torques of 1e-9 make Q smaller than the oracle's tolerance near the
            //     ends, torques of 1e9 make the tolerance larger than Q). There (a) decides.
            let window = match fc {
                Some(i) => {
                    let m = [i.min, i.max]
                        .iter()
                        .filter(|x| x.is_finite())
                        .fold(4.0 * t_s, |m, x| m.max(x.abs()));
                    2.0 * m + t_s
                }
                None => 10.0 * t_s,
            };
            let resolved = window <= 1e3 && t_s >= 1e-2;
            let o = if resolved {
                oracle::fc_window(as_pairs(&p), p.alpha, -window, window)
            } else {
                // Still look for force closure where none is claimed (sampling, with each
                // positive find confirmed in double-double).
                None
            };
            match (fc, o) {
                _ if !resolved => {
                    r_fc_far += 1;
                    if fc.is_none() {
                        for k in 0..=400 {
                            let t = -window + 2.0 * window * k as f64 / 400.0;
                            assert!(
                                q_at(t) == 0.0,
                                "{kind:?}: R_fc empty but Q({t}) > 0 in double-double\n{p:?}"
                            );
                        }
                    }
                }
                (None, None) => {}
                (Some(i), Some((a, b))) => {
                    let tol = 1e-6 * window;
                    let want_a = i.min.max(-window);
                    let want_b = i.max.min(window);
                    assert!(
                        (a - want_a).abs() <= tol && (b - want_b).abs() <= tol,
                        "{kind:?}: R_fc {i:?} but brute force finds [{a}, {b}] on ±{window}\n{p:?}"
                    );
                    r_fc_checked += 1;
                }
                (Some(i), None) => {
                    // The oracle samples; only a very narrow range may slip between samples.
                    assert!(
                        i.len() < 4.0 * window / 4000.0,
                        "{kind:?}: R_fc {i:?} but brute force finds none\n{p:?}"
                    );
                }
                (None, Some((a, b))) => {
                    panic!("{kind:?}: R_fc empty but brute force finds [{a}, {b}]\n{p:?}")
                }
            }
            // Tallies.
            let case = match (s.force_closure(), s.class) {
                (true, Some(c)) => format!("case {}", c.case.number()),
                _ => "no force closure".to_string(),
            };
            for t in [
                by_case.entry(case.clone()).or_default(),
                by_kind.entry(format!("{kind:?}")).or_default(),
            ] {
                t.instances += 1;
                if s.force_closure() {
                    t.solved += 1;
                } else {
                    t.no_fc += 1;
                }
                if s.plateau().is_some() {
                    t.plateaus += 1;
                }
                t.worst_rel = t.worst_rel.max(rel);
                if s.paper.as_ref().is_some_and(|x| x.fallback.is_some()) {
                    t.paper_fallback += 1;
                }
                if let Some(d) = s.distances
                    && s.force_closure()
                    && d[3] <= s.quality() * (1.0 + 1e-12)
                {
                    t.d0_binds += 1;
                }
                if let Some(pq) = s.paper_quality
                    && s.force_closure()
                    && pq < s.quality() * (1.0 - 1e-9)
                {
                    t.paper_short += 1;
                }
            }
            if let Some(pq) = s.paper_quality
                && s.force_closure()
                && pq < s.quality() * (1.0 - 1e-9)
                && paper_examples.len() < 8
            {
                paper_examples.push(format!(
                    "{case} {kind:?}: paper tau4 = {:?} Q = {pq:.6}; true tau4 = {:?} Q = {:.6}; {p:?}",
                    s.paper.as_ref().map(|x| x.tau),
                    s.tau(),
                    s.quality()
                ));
            }
        }
    }
    let total: usize = by_case.values().map(|t| t.instances).sum();
    println!(
        "per kind: oracle's double-precision Q against double-double (worst relative \
         difference); instances within the floor but beyond 1e-9 relative (beaten / Q off)"
    );
    for (k, e) in &oracle_f64_err {
        let t = tallies.get(k).copied().unwrap_or_default();
        println!("  {k:<16} {e:>8.1e} {:>6} {:>6}", t.0, t.1);
    }
    println!(
        "cross-check: {total} instances; R_fc ends checked in double-double on {r_fc_dd_checked}; \
         R_fc compared with the sampling oracle on {r_fc_checked} (not resolved by it: {r_fc_far})"
    );
    println!(
        "{:<18} {:>9} {:>7} {:>6} {:>9} {:>9} {:>12} {:>9} {:>10}",
        "",
        "instances",
        "solved",
        "no FC",
        "plateaus",
        "D0 binds",
        "paper short",
        "fallback",
        "worst rel"
    );
    for (name, t) in by_case.iter().chain(by_kind.iter()) {
        println!(
            "{name:<18} {:>9} {:>7} {:>6} {:>9} {:>9} {:>12} {:>9} {:>10.1e}",
            t.instances,
            t.solved,
            t.no_fc,
            t.plateaus,
            t.d0_binds,
            t.paper_short,
            t.paper_fallback,
            t.worst_rel
        );
    }
    println!(
        "worst relative deviation (brute force over analytic): {:.3e} ({})",
        worst.0, worst.1
    );
    for e in &paper_examples {
        println!("paper shortfall: {e}");
    }
    // Every kind ran in full (a kind that silently stopped early would fail here).
    for &kind in &KINDS {
        assert_eq!(
            total_of_kind[&format!("{kind:?}")],
            per_kind(kind),
            "{kind:?}"
        );
    }
    assert_eq!(total, KINDS.iter().map(|&k| per_kind(k)).sum::<usize>());
    // Every case of Proposition 3 is exercised.
    for c in 1..=4 {
        let n = by_case
            .get(&format!("case {c}"))
            .map(|t| t.solved)
            .unwrap_or(0);
        assert!(n >= 100, "case {c} only has {n} instances");
    }
    assert!(
        by_case.values().map(|t| t.plateaus).sum::<usize>() >= 50,
        "too few plateaus"
    );
    assert!(
        by_case
            .get("no force closure")
            .map(|t| t.instances)
            .unwrap_or(0)
            >= 100
    );
}
