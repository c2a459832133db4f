//! The analytic solver against the independent brute force of `oracle.rs` (which shares no
//! code with the library) on many seeded random instances, degenerate ones included.
//!
//! For each instance: the brute-force best Q over R_edge never beats the analytic Q by more than
//! 1e-9 (relative); the analytic Q is the true Q of the returned grasp (re-evaluated by the
//! oracle); R_fc matches the oracle's force-closure set; and the count of instances where the
//! paper's own procedure (§III-D) falls short of the true optimum is reported per case.

use crate::oracle;
use crate::rng::Rng;
use grasp4::range::Interval;
use grasp4::solver::{FourthFinger, solve};
use grasp4::wrench::Wrench;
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
    /// Nearly parallel or antiparallel forces (1e-14 to 1e-6 rad off): the tolerance borders.
    NearParallel,
}

const KINDS: [Kind; 9] = [
    Kind::Generic,
    Kind::TwoOnOneEdge,
    Kind::FourthParallel,
    Kind::Antiparallel,
    Kind::ShortEdge,
    Kind::NearFixedFace,
    Kind::FarEdge,
    Kind::Rectangle,
    Kind::NearParallel,
];

/// An instance of `kind`; four in five (except [`Kind::FarEdge`]) are redrawn until they have a
/// force-closure position, so that every case is well populated (the others check the claims of
/// "no force closure" against the brute force).
fn instance(rng: &mut Rng, kind: Kind) -> FourthFinger {
    let want_fc = kind != Kind::FarEdge && rng.unit() < 0.8;
    let mut p = draw(rng, kind);
    for _ in 0..200 {
        if !want_fc || solve(&p).force_closure {
            break;
        }
        p = draw(rng, kind);
    }
    p
}

fn draw(rng: &mut Rng, kind: Kind) -> FourthFinger {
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
                10f64.powf(rng.range(-14.0, -6.0)) * if rng.unit() < 0.5 { -1.0 } else { 1.0 };
            let flip = if rng.unit() < 0.3 { PI } else { 0.0 };
            a[j] = (a[i] + flip + off).rem_euclid(TAU);
        }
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

/// ≥ 10,000 seeded instances: never beaten by the brute force, Q is the true Q, R_fc matches.
#[test]
fn analytic_never_beaten_by_brute_force() {
    let per_kind = 1300;
    let mut rng = Rng::new(0x6EA5_F004);
    let mut by_case: BTreeMap<String, Tally> = BTreeMap::new();
    let mut by_kind: BTreeMap<String, Tally> = BTreeMap::new();
    let mut worst = (0.0f64, String::new());
    let mut paper_examples: Vec<String> = Vec::new();
    let mut r_fc_checked = 0usize;
    let mut r_fc_far = 0usize;
    for &kind in &KINDS {
        for _ in 0..per_kind {
            let p = instance(&mut rng, kind);
            let s = solve(&p);
            let r = p.edge_range;
            let (ot, oq) = oracle::best_fourth(as_pairs(&p), p.alpha, r.min, r.max);
            // 1. Never beaten by more than 1e-9 relative.
            let rel = if oq > 0.0 { (oq - s.quality) / oq } else { 0.0 };
            assert!(
                rel <= 1e-9,
                "{kind:?}: brute force Q = {oq} at tau4 = {ot} beats analytic Q = {} at {:?}\n{p:?}",
                s.quality,
                s.tau
            );
            if rel > worst.0 {
                worst = (rel, format!("{kind:?} {p:?}"));
            }
            // 2. The analytic Q is the true Q of the returned grasp.
            if let Some(t) = s.tau {
                assert!(r.contains(t), "tau4 = {t} outside R_edge {r:?}");
                let mut w = as_pairs(&p).to_vec();
                w.push((p.alpha, t));
                let q = oracle::quality(&w);
                assert!(
                    (q - s.quality).abs() <= 1e-9 * q.max(1e-6),
                    "{kind:?}: analytic Q = {} but the grasp's true Q = {q}\n{p:?}",
                    s.quality
                );
                assert!(s.force_closure && s.quality > 0.0);
                if let Some(pl) = s.plateau {
                    assert!(pl.min <= t && t <= pl.max, "tau outside plateau");
                    // Q is flat on the plateau.
                    for f in [0.1, 0.5, 0.9] {
                        let x = pl.min + f * (pl.max - pl.min);
                        let mut w = as_pairs(&p).to_vec();
                        w.push((p.alpha, x));
                        let qx = oracle::quality(&w);
                        assert!(
                            (qx - s.quality).abs() <= 1e-9 * s.quality.max(1e-6),
                            "plateau not flat at {x}: {qx} vs {}",
                            s.quality
                        );
                    }
                }
            } else {
                assert!(!s.force_closure && s.quality == 0.0);
                assert!(s.reason.is_some());
                assert!(
                    oq <= 1e-9,
                    "{kind:?}: no force closure claimed, brute force finds Q = {oq}\n{p:?}"
                );
            }
            // 3. R_fc against the oracle's force-closure set on a window.
            let fc = s.r_fc.map(|r| r.range);
            let window = match fc {
                Some(i) => {
                    let m = [i.min, i.max]
                        .iter()
                        .filter(|x| x.is_finite())
                        .fold(4.0f64, |m, x| m.max(x.abs()));
                    2.0 * m + 1.0
                }
                None => 10.0,
            };
            // Far ends (nearly parallel forces put them at 1e6 and beyond) are beyond the
            // sampling oracle's resolution: there only the edge-range optimum is compared.
            let o = oracle::fc_window(as_pairs(&p), p.alpha, -window, window);
            let o = if window > 1e3 { None } else { o };
            match (fc, o) {
                _ if window > 1e3 => r_fc_far += 1,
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
            let case = match (s.force_closure, s.class) {
                (true, Some(c)) => format!("case {}", c.case.number()),
                _ => "no force closure".to_string(),
            };
            for t in [
                by_case.entry(case.clone()).or_default(),
                by_kind.entry(format!("{kind:?}")).or_default(),
            ] {
                t.instances += 1;
                if s.force_closure {
                    t.solved += 1;
                } else {
                    t.no_fc += 1;
                }
                if s.plateau.is_some() {
                    t.plateaus += 1;
                }
                t.worst_rel = t.worst_rel.max(rel);
                if s.paper.as_ref().is_some_and(|x| x.fallback.is_some()) {
                    t.paper_fallback += 1;
                }
                if let Some(d) = s.distances
                    && s.force_closure
                    && d[3] <= s.quality * (1.0 + 1e-12)
                {
                    t.d0_binds += 1;
                }
                if let Some(pq) = s.paper_quality
                    && s.force_closure
                    && pq < s.quality * (1.0 - 1e-9)
                {
                    t.paper_short += 1;
                }
            }
            if let Some(pq) = s.paper_quality
                && s.force_closure
                && pq < s.quality * (1.0 - 1e-9)
                && paper_examples.len() < 8
            {
                paper_examples.push(format!(
                    "{case} {kind:?}: paper tau4 = {:?} Q = {pq:.6}; true tau4 = {:?} Q = {:.6}; {p:?}",
                    s.paper.as_ref().map(|x| x.tau),
                    s.tau,
                    s.quality
                ));
            }
        }
    }
    let total: usize = by_case.values().map(|t| t.instances).sum();
    println!(
        "cross-check: {total} instances, R_fc compared on {r_fc_checked} (not compared: {r_fc_far} with an end beyond ±500)"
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
    assert!(total >= 10_000);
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
