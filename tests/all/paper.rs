//! The paper's two worked examples (§IV) as golden tests of the library, to the paper's printed
//! precision (its inputs are themselves rounded to four decimals, so 2e-4).

#![allow(clippy::approx_constant)] // the paper's inputs are rounded (1.5708 for π/2)

use grasp4::interval::Interval;
use grasp4::method::cases::Case;
use grasp4::method::solver::solve;
use grasp4::method::wrench::Wrench;
use grasp4::problem::FourthFinger;

const TOL: f64 = 2e-4;

fn problem(fixed: [(f64, f64); 3]) -> FourthFinger {
    FourthFinger {
        fixed: fixed.map(|(a, t)| Wrench::new(a, t)),
        alpha: 4.1123,
        edge_range: Interval::new(-2.4630, -0.1609),
    }
}

fn near(x: f64, want: f64, what: &str) {
    assert!((x - want).abs() <= TOL, "{what}: got {x}, paper {want}");
}

/// §IV, "Example of Case 1": R_fc = (−∞, −1.7568], Q_f = 0.1826 (f1 f3), C23 = 0.4612,
/// Case 1, τ4opt = −2.4630 (edge end), Q = D2 = 0.0383.
#[test]
fn paper_example_case1() {
    let s = solve(&problem([(0.0, -0.2), (4.9574, 0.5), (2.7744, 1.0)]));
    assert!(s.force_closure());
    let r = s.r_fc.expect("R_fc").range;
    assert_eq!(r.min, f64::NEG_INFINITY);
    near(r.max, -1.7568, "R_fc max");
    near(s.force.q_f, 0.1826, "Q_f");
    assert_eq!(s.force.q_f_pair, Some([0, 2]));
    let c = s.class.expect("case");
    assert_eq!(c.case, Case::One);
    near(c.c_ij, 0.4612, "C23");
    assert_eq!(c.pair, [1, 2]);
    near(s.tau().unwrap(), -2.4630, "tau4opt");
    near(s.quality(), 0.0383, "Q");
    // Q = D2 at the optimum (the paper's "Q = D2(τ4opt)").
    let d = s.distances.unwrap();
    assert!((d[1] - s.quality()).abs() < 1e-12, "{d:?}");
    assert!(s.plateau().is_none());
    // The paper's own procedure agrees.
    assert!((s.paper_quality.unwrap() - s.quality()).abs() < 1e-12);
}

/// §IV, "Example of Case 3": R_fc = [−2.8409, −0.4430], Q_f = 0.4665 (f1 f4), C12 = 0.1826,
/// Case 3, τ4' = −0.9386 from D3 = D2 with D1(τ4') = 0.3686 ≥ D2 = D3 = 0.1674, and
/// τ4'''' = 1.1537 ∉ R_fc from ∂D3/∂τ4 = 0.
#[test]
fn paper_example_case3() {
    let s = solve(&problem([(0.0, 0.2), (2.7744, 1.0), (1.5708, 0.4)]));
    assert!(s.force_closure());
    let r = s.r_fc.expect("R_fc").range;
    near(r.min, -2.8409, "R_fc min");
    near(r.max, -0.4430, "R_fc max");
    near(s.force.q_f, 0.4665, "Q_f");
    assert_eq!(s.force.q_f_pair, Some([0, 3]));
    let c = s.class.expect("case");
    assert_eq!(c.case, Case::Three);
    near(c.c_ij, 0.1826, "C12");
    assert_eq!(c.pair, [0, 1]);
    let t = s.tau().unwrap();
    near(t, -0.9386, "tau4opt");
    near(s.quality(), 0.1674, "Q");
    let d = s.distances.unwrap();
    near(d[0], 0.3686, "D1(tau4')");
    near(d[1], 0.1674, "D2(tau4')");
    near(d[2], 0.1674, "D3(tau4')");
    let paper = s.paper.as_ref().unwrap();
    let max3 = paper
        .candidates
        .iter()
        .find(|c| matches!(c.step, grasp4::method::cases::Step::Max(2)))
        .expect("step 4 candidate");
    near(max3.tau, 1.1537, "tau4'''' (max of D3)");
    assert!(!max3.in_range);
    near(paper.tau, -0.9386, "paper tau4opt");
}

/// The fixed face w1 w2 w3 that the paper's D1–D3 leave out is far in both examples: its
/// distance D0 matches the one computed here independently (|det(w1, w2, w3)| over the
/// normal's length, in double-double) and the values 0.378 and 0.585 found for the paper's two
/// worked examples (§IV) by an independent brute force, and it is well above the
/// optimal Q, so it does not bind.
#[test]
fn paper_examples_fixed_face_is_far() {
    for (fixed, notes) in [
        ([(0.0, -0.2), (4.9574, 0.5), (2.7744, 1.0)], 0.378),
        ([(0.0, 0.2), (2.7744, 1.0), (1.5708, 0.4)], 0.585),
    ] {
        let s = solve(&problem(fixed));
        let d0 = s.fixed_face.unwrap();
        let w = fixed.map(|(a, t): (f64, f64)| [a.cos(), a.sin(), t]);
        let direct = crate::dd::plane_distance(w[0], w[1], w[2]);
        assert!((d0 - direct).abs() < 1e-14, "{d0} vs {direct}");
        assert!((d0 - notes).abs() < 5e-4, "{d0} vs the notes' {notes}");
        assert!(d0 > 2.0 * s.quality(), "D0 = {d0}, Q = {}", s.quality());
        assert!(s.plateau().is_none());
    }
}

/// The library validates a wrench-space problem: `FourthFinger::new` names the bad field, and
/// `solve` on an invalid one (which used to answer "force closure" for a NaN R_edge end)
/// computes nothing and says why.
#[test]
fn invalid_fourth_finger_problems_are_refused() {
    use grasp4::method::solver::NoForceClosure;
    let fixed = [(0.0, 0.2), (2.7744, 1.0), (1.5708, 0.4)];
    let good = problem(fixed);
    assert!(grasp4::FourthFinger::new(good.fixed, good.alpha, good.edge_range).is_ok());
    let nan = f64::NAN;
    let cases = [
        ("fixed[0].tau", {
            let mut p = good;
            p.fixed[0].tau = nan;
            p
        }),
        ("fixed[2].alpha", {
            let mut p = good;
            p.fixed[2].alpha = f64::INFINITY;
            p
        }),
        ("alpha", {
            let mut p = good;
            p.alpha = nan;
            p
        }),
        ("edge_range", {
            let mut p = good;
            p.edge_range.min = nan;
            p
        }),
        ("edge_range", {
            let mut p = good;
            p.edge_range.max = f64::INFINITY;
            p
        }),
        ("edge_range", {
            let mut p = good;
            p.edge_range = grasp4::Interval::new(1.0, -1.0);
            p
        }),
    ];
    for (field, p) in cases {
        let e = grasp4::FourthFinger::new(p.fixed, p.alpha, p.edge_range).unwrap_err();
        assert_eq!(e.field(), field);
        let s = solve(&p);
        assert!(!s.force_closure() && s.tau().is_none() && s.quality() == 0.0);
        assert_eq!(s.reason(), Some(NoForceClosure::InvalidProblem));
    }
}
