//! The optimal fourth finger: the true global maximiser of Q over R_edge ∩ R_fc
//! (paper §III-B and §III-C, extended to the fixed face).
//!
//! On R_fc every face distance is positive, and each D_p = (a + bτ)/sqrt(q(τ)) has exactly one
//! stationary point (eq. (11)), so on the set where it is positive it is *quasi-concave*
//! (increasing then decreasing, or monotone). The true quality
//!
//! ```text
//! Q(τ4) = min(D1(τ4), D2(τ4), D3(τ4), D0)        (D0: the fixed face w1 w2 w3)
//! ```
//!
//! is a minimum of quasi-concave functions, hence quasi-concave on the feasible interval
//! `F = R_edge ∩ R_fc`, and its maximum over the compact F lies at an end of F, at a stationary
//! point of one D_p (eqs. (23), (26)), or where two of them cross (eqs. (20)–(22), (24)–(25)).
//! The solver evaluates *all* of these candidates — it never relies on the case analysis to
//! skip one — and keeps the best. That is what makes it exact where the paper's shortcut is not.
//!
//! Faces whose distance does not depend on τ4 are treated as constants alongside D0: the fixed
//! face, a face whose two fixed fingers push in the same direction (two fingers on one edge),
//! and a face containing a fixed finger parallel to f4 (constant on R_fc). When such a constant
//! binds, Q is flat over an interval of τ4 (a *plateau*); the solver reports the plateau and
//! returns the τ4 in it that maximises the remaining, varying distances — the most robust
//! position among the optimal ones.

use crate::interval::Interval;
use crate::math::{EPS_QUALITY, force_closure_eps, torque_scale};
use crate::method::cases::{Classification, PaperOutcome, classify, paper_procedure};
use crate::method::force::{ForceSpace, chord_distance, same_direction};
use crate::method::range::{EmptyRange, ForceClosureRange, force_closure_range_of_forces};
use crate::method::wrench::{FaceDistance, Wrench, crossing_scale, origin_plane_distance};
use crate::problem::{FourthFinger, Prepared};
use crate::roots::Roots;

/// Why no force-closure position exists on the fourth edge.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoForceClosure {
    /// The four forces do not positively span the plane (Q_f = 0): no torques can help.
    ForcesDoNotSpan,
    /// The three fixed wrenches are coplanar with the origin.
    FixedCoplanar,
    /// No τ4 on the whole line gives force closure (R_fc is empty).
    RangeEmpty,
    /// R_edge ∩ R_fc is empty: force closure needs a torque this edge cannot produce.
    EdgeOutsideRange,
    /// R_edge only touches R_fc at an end, where Q = 0.
    TouchesBoundary,
    /// The problem is not valid ([`FourthFinger::validate`]): a NaN or infinite direction or
    /// torque, or an R_edge that is reversed or unbounded. Nothing is solved.
    InvalidProblem,
    /// Every point of the fourth edge left by the margin is closer than the separation to a
    /// fixed contact ([`solve_prepared`]).
    NoRoom,
}

impl NoForceClosure {
    /// A sentence for users.
    pub fn describe(self) -> &'static str {
        match self {
            NoForceClosure::ForcesDoNotSpan => {
                "the four forces do not positively span the plane (Q_f = 0)"
            }
            NoForceClosure::FixedCoplanar => {
                "the three fixed wrenches are coplanar with the origin"
            }
            NoForceClosure::RangeEmpty => "no torque of the fourth finger gives force closure",
            NoForceClosure::EdgeOutsideRange => {
                "R_edge and R_fc do not intersect: the edge cannot produce a force-closure torque"
            }
            NoForceClosure::TouchesBoundary => "R_edge touches R_fc only at its end, where Q = 0",
            NoForceClosure::InvalidProblem => {
                "the problem is invalid (a non-finite direction or torque, or a reversed or \
                 unbounded R_edge): nothing was solved"
            }
            NoForceClosure::NoRoom => {
                "no point of the fourth edge keeps the margin from the corners and the \
                 separation from the fixed fingers"
            }
        }
    }
}

/// Where a candidate τ4 came from (faces are 0-based: face p is opposite fixed finger p).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// An end of R_edge ∩ R_fc.
    End,
    /// The stationary point of D_p (eq. (11)).
    Stationary(usize),
    /// D_p = D_q.
    Crossing(usize, usize),
    /// D_p equal to the binding constant (plateau end).
    Level(usize),
}

/// A candidate τ4 with the true Q there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// Its origin.
    pub source: Source,
    /// τ4.
    pub tau: f64,
    /// The true Q(τ4).
    pub quality: f64,
}

/// A force-closure position of the fourth finger: the optimum of Q over R_edge ∩ R_fc.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grasp {
    /// The optimal τ4.
    pub tau: f64,
    /// The true Ferrari–Canny Q at `tau` (> 0).
    pub quality: f64,
    /// The interval of τ4 where Q equals its maximum, when it has positive length (`tau` is the
    /// most robust point of it: see the module documentation).
    pub plateau: Option<Interval>,
}

/// What a solve found: a grasp, or the reason there is none (never both, never neither).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// A force-closure position exists; the optimum.
    Grasp(Grasp),
    /// No force-closure position exists on the fourth edge, and why.
    NoGrasp(NoForceClosure),
}

/// The solution of one fourth-finger problem: the [`Outcome`] and what the method computed on
/// the way (the paper's quantities, for reports and pictures).
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The grasp, or why there is none.
    pub outcome: Outcome,
    /// Proposition 3's case and internal bound (whenever the forces positively span and R_fc
    /// exists).
    pub class: Option<Classification>,
    /// R_fc on the whole line.
    pub r_fc: Option<ForceClosureRange>,
    /// R_edge.
    pub r_edge: Interval,
    /// R_edge ∩ R_fc.
    pub feasible: Option<Interval>,
    /// The force polygon and Q_f.
    pub force: ForceSpace,
    /// D0, the distance from the origin to the plane of the fixed face w1 w2 w3 (independent
    /// of τ4; present for every valid problem).
    pub fixed_face: Option<f64>,
    /// D1, D2, D3 (faces opposite fixed fingers 1, 2, 3) and D0 at the best τ4 of the search
    /// (present whenever R_edge ∩ R_fc is not empty, also when Q is 0 there).
    pub distances: Option<[f64; 4]>,
    /// Every candidate evaluated, sorted by τ4.
    pub candidates: Vec<Candidate>,
    /// What the paper's efficient procedure alone returns.
    pub paper: Option<PaperOutcome>,
    /// The true Q at the paper's τ4.
    pub paper_quality: Option<f64>,
}

impl Solution {
    /// The grasp, when there is one.
    pub fn grasp(&self) -> Option<&Grasp> {
        match &self.outcome {
            Outcome::Grasp(g) => Some(g),
            Outcome::NoGrasp(_) => None,
        }
    }

    /// Whether a force-closure position exists (Q > 0 at [`Solution::tau`]).
    pub fn force_closure(&self) -> bool {
        matches!(self.outcome, Outcome::Grasp(_))
    }

    /// Why there is no grasp, when there is none.
    pub fn reason(&self) -> Option<NoForceClosure> {
        match self.outcome {
            Outcome::Grasp(_) => None,
            Outcome::NoGrasp(r) => Some(r),
        }
    }

    /// The optimal τ4, when there is a grasp.
    pub fn tau(&self) -> Option<f64> {
        self.grasp().map(|g| g.tau)
    }

    /// The optimal Q (0 without force closure).
    pub fn quality(&self) -> f64 {
        self.grasp().map_or(0.0, |g| g.quality)
    }

    /// The plateau of optimal τ4, when there is a grasp and Q is flat around its optimum.
    pub fn plateau(&self) -> Option<Interval> {
        self.grasp().and_then(|g| g.plateau)
    }
}

/// The face distances D_p of the faces through w4 (0-based p: the face opposite fixed finger
/// p), oriented positive inside.
pub fn faces(fixed: &[Wrench; 3], alpha4: f64, sign: f64) -> [FaceDistance; 3] {
    let f = [
        fixed[0].force(),
        fixed[1].force(),
        fixed[2].force(),
        [alpha4.cos(), alpha4.sin()],
    ];
    faces_from_forces(&f, fixed, sign)
}

/// [`faces`] from the four unit forces.
fn faces_from_forces(f: &[[f64; 2]; 4], fixed: &[Wrench; 3], sign: f64) -> [FaceDistance; 3] {
    let t = [fixed[0].tau, fixed[1].tau, fixed[2].tau];
    // β_p = s_p det(a, b, w4) with s = (+, −, +) (see `range`).
    [
        FaceDistance::from_forces(f[1], t[1], f[2], t[2], f[3], sign),
        FaceDistance::from_forces(f[0], t[0], f[2], t[2], f[3], -sign),
        FaceDistance::from_forces(f[0], t[0], f[1], t[1], f[3], sign),
    ]
}

/// The two fixed fingers of face p.
fn face_fingers(p: usize) -> (usize, usize) {
    match p {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}

/// Value of a face distance that does not vary with τ4 on R_fc, if it is one.
fn constant_face(fixed: &[Wrench; 3], alpha4: f64, face: &FaceDistance, p: usize) -> Option<f64> {
    let (a, b) = face_fingers(p);
    let (aa, ab) = (fixed[a].alpha, fixed[b].alpha);
    if same_direction(aa, ab) {
        // Vertical plane through f_a (= f_b) and f4: exactly constant.
        return Some(face.eval(0.0));
    }
    if same_direction(aa, alpha4) || same_direction(ab, alpha4) {
        // Vertical plane through f_a and f_b on R_fc (eq. (3) is piecewise constant).
        return Some(chord_distance(aa, ab));
    }
    None
}

/// Solves the fourth-finger problem: the τ4 in R_edge that maximises the true Q.
///
/// # Behaviour
/// Never fails: a problem without force closure is a [`Solution`] with `force_closure` false and
/// a `reason`.
///
/// # Example
/// The paper's example of Case 3 (§IV), in wrench space:
///
/// ```
/// use grasp4::{FourthFinger, Interval, Wrench, solve};
///
/// let problem = FourthFinger {
///     fixed: [
///         Wrench::new(0.0, 0.2),
///         Wrench::new(2.7744, 1.0),
///         Wrench::new(1.5708, 0.4),
///     ],
///     alpha: 4.1123,
///     edge_range: Interval::new(-2.4630, -0.1609),
/// };
/// let s = solve(&problem);
/// assert_eq!(s.class.unwrap().case.number(), 3);
/// let grasp = *s.grasp().expect("force closure");
/// assert!((grasp.tau - -0.9387).abs() < 1e-4 && (grasp.quality - 0.1674).abs() < 1e-4);
/// // The paper's own procedure agrees here.
/// assert_eq!(s.paper.unwrap().tau, grasp.tau);
/// ```
#[must_use]
pub fn solve(problem: &FourthFinger) -> Solution {
    solve_impl(problem, true)
}

/// [`solve`] without the comparison with the paper's procedure (`paper` and `paper_quality`
/// are `None`): the same optimum, for hot loops (synthesis, planners).
///
/// # Example
/// ```
/// use grasp4::{FourthFinger, Interval, Wrench, solve, solve_optimum};
///
/// let problem = FourthFinger {
///     fixed: [Wrench::new(0.0, -0.2), Wrench::new(4.9574, 0.5), Wrench::new(2.7744, 1.0)],
///     alpha: 4.1123,
///     edge_range: Interval::new(-2.4630, -0.1609),
/// };
/// let fast = solve_optimum(&problem);
/// assert!(fast.paper.is_none());
/// assert_eq!(fast.outcome, solve(&problem).outcome);
/// assert_eq!(fast.tau(), Some(-2.4630)); // the paper's Case 1: the end of the edge
/// ```
#[must_use]
pub fn solve_optimum(problem: &FourthFinger) -> Solution {
    solve_impl(problem, false)
}

fn solve_impl(problem: &FourthFinger, with_paper: bool) -> Solution {
    let fixed = &problem.fixed;
    let valid = problem.validate().is_ok();
    let alphas = [
        fixed[0].alpha,
        fixed[1].alpha,
        fixed[2].alpha,
        problem.alpha,
    ];
    let force = ForceSpace::new(&alphas);
    let forces = [
        fixed[0].force(),
        fixed[1].force(),
        fixed[2].force(),
        [problem.alpha.cos(), problem.alpha.sin()],
    ];
    let v3 = |i: usize| [forces[i][0], forces[i][1], fixed[i].tau];
    // D0 depends on the fixed wrenches only: reported whatever the outcome (of a valid problem).
    let d0 = if valid {
        origin_plane_distance(v3(0), v3(1), v3(2))
    } else {
        0.0
    };
    let fixed_face = valid.then_some(d0);
    let mut sol = Solution {
        outcome: Outcome::NoGrasp(NoForceClosure::InvalidProblem),
        class: None,
        r_fc: None,
        r_edge: problem.edge_range,
        feasible: None,
        force,
        fixed_face,
        distances: None,
        candidates: Vec::new(),
        paper: None,
        paper_quality: None,
    };
    if !valid {
        sol.outcome = Outcome::NoGrasp(NoForceClosure::InvalidProblem);
        return sol;
    }
    if !sol.force.positively_spans() {
        sol.outcome = Outcome::NoGrasp(NoForceClosure::ForcesDoNotSpan);
        return sol;
    }
    let r_fc = match force_closure_range_of_forces(fixed, &forces) {
        Ok(r) => r,
        Err(EmptyRange::FixedCoplanar) => {
            sol.outcome = Outcome::NoGrasp(NoForceClosure::FixedCoplanar);
            return sol;
        }
        Err(EmptyRange::NoTorque) => {
            sol.outcome = Outcome::NoGrasp(NoForceClosure::RangeEmpty);
            return sol;
        }
    };
    sol.r_fc = Some(r_fc);
    sol.class = classify(&r_fc, &sol.force);
    let Some(feasible) = r_fc.range.intersect(&problem.edge_range) else {
        sol.outcome = Outcome::NoGrasp(NoForceClosure::EdgeOutsideRange);
        return sol;
    };
    sol.feasible = Some(feasible);
    let faces = faces_from_forces(&forces, fixed, r_fc.sign);
    // The solver needs the crossings on F only (narrow, fast); the paper's procedure computes
    // the ones it needs on R_fc itself.
    let cross = Crossings::new(&faces, feasible);
    // The largest fixed |τ|: with the candidate τ4 it scales the thresholds on Q.
    let fixed_scale = torque_scale(fixed.iter().map(|w| w.tau));
    let opt = optimise(
        fixed,
        problem.alpha,
        &faces,
        &cross,
        d0,
        feasible,
        fixed_scale,
    );
    sol.candidates = opt.candidates;
    let q = opt.quality;
    let eval_all = |t: f64| [faces[0].eval(t), faces[1].eval(t), faces[2].eval(t), d0];
    sol.distances = Some(eval_all(opt.tau));
    // The same threshold as `quality::quality` applies to the four wrenches of the answer.
    if q > force_closure_eps(fixed_scale.max(opt.tau.abs())) {
        sol.outcome = Outcome::Grasp(Grasp {
            tau: opt.tau,
            quality: q,
            plateau: opt.plateau,
        });
    } else {
        sol.outcome = Outcome::NoGrasp(NoForceClosure::TouchesBoundary);
    }
    if let (true, Some(class)) = (with_paper, sol.class) {
        let paper = paper_procedure(&faces, &r_fc, class, feasible);
        sol.paper_quality = Some(true_quality(&faces, d0, paper.tau));
        sol.paper = Some(paper);
    }
    sol
}

/// The crossings D_a = D_b > 0 on R_edge ∩ R_fc of the three pairs of faces, computed once per
/// problem: `of(a, b)` selects one pair.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Crossings([Roots; 3]);

impl Crossings {
    fn new(faces: &[FaceDistance; 3], range: Interval) -> Self {
        // One torque scale for the problem, and each face scaled once (see
        // `FaceDistance::crossings`).
        let t = crossing_scale(&faces.map(|f| f.torque_scale()), range.min, range.max);
        let s = faces.map(|f| f.scaled(t));
        let (lo, hi) = (range.min, range.max);
        Crossings([
            faces[0].crossings_in_scale(&faces[1], &s[0], &s[1], t, lo, hi),
            faces[0].crossings_in_scale(&faces[2], &s[0], &s[2], t, lo, hi),
            faces[1].crossings_in_scale(&faces[2], &s[1], &s[2], t, lo, hi),
        ])
    }

    /// The crossings of faces `a` and `b` (any order, a ≠ b).
    fn of(&self, a: usize, b: usize) -> &Roots {
        &self.0[a + b - 1]
    }
}

/// Q(τ4) = max(0, min(D1, D2, D3, D0)).
fn true_quality(faces: &[FaceDistance; 3], d0: f64, t: f64) -> f64 {
    let m = faces.iter().map(|f| f.eval(t)).fold(d0, f64::min);
    m.max(0.0)
}

struct Optimum {
    tau: f64,
    quality: f64,
    plateau: Option<Interval>,
    candidates: Vec<Candidate>,
}

/// The complete candidate search on the compact interval `f`.
fn optimise(
    fixed: &[Wrench; 3],
    alpha4: f64,
    faces: &[FaceDistance; 3],
    cross: &Crossings,
    d0: f64,
    f: Interval,
    fixed_scale: f64,
) -> Optimum {
    // Split the faces into varying ones and constants (the binding constant c includes D0).
    let mut varying: [usize; 3] = [0; 3];
    let mut nv = 0;
    let mut c = d0;
    for (p, face) in faces.iter().enumerate() {
        match constant_face(fixed, alpha4, face, p) {
            Some(v) => c = c.min(v),
            None => {
                varying[nv] = p;
                nv += 1;
            }
        }
    }
    let varying = &varying[..nv];
    let is_varying = |p: usize| varying.contains(&p);
    let mut cands: Vec<Candidate> = Vec::with_capacity(12);
    // τ_h: the maximiser of the varying part h = min over varying D_p (unique where h is not
    // flat); ties → smallest τ. Each candidate's D_p are evaluated once for both Q and h.
    let mut best_tau = f.min;
    let mut best_h = f64::NEG_INFINITY;
    let mut push = |source: Source, tau: f64, cands: &mut Vec<Candidate>| {
        if !f.contains(tau) {
            return;
        }
        let d = [faces[0].eval(tau), faces[1].eval(tau), faces[2].eval(tau)];
        let (mut q, mut hv) = (d0, f64::INFINITY);
        for (p, &dp) in d.iter().enumerate() {
            q = q.min(dp);
            if is_varying(p) {
                hv = hv.min(dp);
            }
        }
        cands.push(Candidate {
            source,
            tau,
            quality: q.max(0.0),
        });
        if hv > best_h || (hv == best_h && tau < best_tau) {
            best_h = hv;
            best_tau = tau;
        }
    };
    push(Source::End, f.min, &mut cands);
    if f.max > f.min {
        push(Source::End, f.max, &mut cands);
    }
    for (n, &p) in varying.iter().enumerate() {
        if let Some(t) = faces[p].stationary() {
            push(Source::Stationary(p), t, &mut cands);
        }
        for &q in &varying[n + 1..] {
            for t in cross.of(p, q).iter() {
                push(Source::Crossing(p, q), t, &mut cands);
            }
        }
    }
    if varying.is_empty() {
        // Q is constant on F: all of F is the plateau; take its centre.
        let mid = 0.5 * (f.min + f.max);
        cands.sort_by(|a, b| a.tau.total_cmp(&b.tau));
        return Optimum {
            tau: mid,
            quality: c.max(0.0),
            plateau: (f.max > f.min).then_some(f),
            candidates: cands,
        };
    }
    // Ties with the constant: relative to it, above the rounding floor of D (which is
    // `force_closure_eps` of the torques, see there).
    let scale = fixed_scale.max(f.min.abs()).max(f.max.abs());
    let tol = EPS_QUALITY * c.abs() + force_closure_eps(scale);
    let mut plateau = None;
    let quality;
    if best_h > c + tol {
        // The constant binds: Q = c on {τ ∈ F : h(τ) ≥ c}, an interval around τ_h.
        quality = c.max(0.0);
        let (mut lo, mut hi) = (f.min, f.max);
        for &p in varying {
            for t in faces[p].level_crossings(c, f.min, f.max).iter() {
                cands.push(Candidate {
                    source: Source::Level(p),
                    tau: t,
                    quality: true_quality(faces, d0, t),
                });
                if t <= best_tau {
                    lo = lo.max(t);
                } else {
                    hi = hi.min(t);
                }
            }
        }
        if hi > lo {
            plateau = Some(Interval::new(lo, hi));
        }
    } else {
        quality = best_h.min(c).max(0.0);
    }
    cands.sort_by(|a, b| a.tau.total_cmp(&b.tau));
    Optimum {
        tau: best_tau,
        quality,
        plateau,
        candidates: cands,
    }
}

/// Solves a prepared polygon problem with the fingers' size: the optimum of Q over the pieces
/// of the fourth edge that keep the margin from the corners and the separation from the fixed
/// contacts ([`Prepared::pieces`]).
///
/// # Behaviour
/// Q is maximised exactly on each piece by [`solve`] (the optimum over a sub-interval may be at
/// its new end; [`solve`] evaluates the ends of the feasible interval among its candidates), and
/// the best piece wins (the first on a tie). The returned [`Solution`] is that piece's: its
/// `r_edge` is the piece. With one piece equal to `problem.edge_range` (no separation binds)
/// this is exactly `solve(prepared.wrench_problem())`. When the separation leaves no room the solution
/// is the edge's (margin only) with the outcome [`NoForceClosure::NoRoom`] and no candidates.
pub fn solve_prepared(prepared: &Prepared) -> Solution {
    solve_pieces(prepared, solve)
}

/// [`solve_prepared`] with a given solver ([`solve`] or [`crate::solve_optimum`]).
pub fn solve_pieces(prepared: &Prepared, solver: fn(&FourthFinger) -> Solution) -> Solution {
    let problem = prepared.wrench_problem();
    match prepared.pieces.as_slice() {
        [] => {
            let mut s = solver(problem);
            s.outcome = Outcome::NoGrasp(NoForceClosure::NoRoom);
            s.candidates.clear();
            s.distances = None;
            s.feasible = None;
            s
        }
        [one] if *one == problem.edge_range => solver(problem),
        pieces => {
            let mut best: Option<Solution> = None;
            for piece in pieces {
                let s = solver(&FourthFinger {
                    edge_range: *piece,
                    ..*problem
                });
                let better = match &best {
                    None => true,
                    Some(b) => s.quality() > b.quality(),
                };
                if better {
                    best = Some(s);
                }
            }
            best.unwrap_or_else(|| solver(problem))
        }
    }
}

impl Prepared {
    /// The optimal fourth finger of the problem as posed: the best over the pieces of the
    /// fourth edge that keep the margin from the corners *and* the separation from the fixed
    /// contacts ([`solve_prepared`]; what `grasp4 solve` computes).
    pub fn solve(&self) -> Solution {
        solve_prepared(self)
    }
}
