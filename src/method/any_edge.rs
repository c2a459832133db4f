//! The best edge for the fourth finger: the optimum of §III on every edge of the polygon, and
//! the edges ranked by their optimal Q.
//!
//! The security margin applies to every edge; an edge too short for it cannot hold the fourth
//! finger and ranks as infeasible (it is not an error, unlike an explicitly chosen edge).

use crate::error::{Error, ErrorKind};
use crate::geometry::fingers::Corners;
use crate::math::EPS_QUALITY;
use crate::method::solver::solve_prepared;
use crate::method::solver::{NoForceClosure, Outcome, Solution};
use crate::problem::{PolygonProblem, Prepared, prepare_with};

/// Every edge resolved into wrench space: `None` for an edge too short for the margin.
///
/// # Errors
/// Whatever [`prepare`](crate::problem::prepare) reports for the problem itself (fingers, λ, centre, a negative or
/// non-finite margin), and a margin that leaves nothing of *any* edge (field `fourth.margin`).
pub fn prepare_edges(p: &PolygonProblem) -> Result<Vec<Option<Prepared>>, Error> {
    p.finger_size().validate()?;
    let corners = Corners::new(&p.polygon, p.corner_angle);
    let mut q = p.clone();
    let mut edges = Vec::with_capacity(p.polygon.len());
    for e in 0..p.polygon.len() {
        q.fourth_edge = e;
        match prepare_with(&q, &corners) {
            Ok(prep) => edges.push(Some(prep)),
            Err(err) if matches!(err.kind(), ErrorKind::MarginTooLarge { .. }) => edges.push(None),
            Err(err) => return Err(err),
        }
    }
    if edges.iter().all(Option::is_none) {
        let longest = (0..p.polygon.len())
            .map(|e| p.polygon.edge_length(e))
            .fold(0.0, f64::max);
        return Err(Error::new(
            "margin",
            ErrorKind::Invalid(format!(
                "margin {} leaves nothing of any edge (the longest has length {longest}): every \
                 point of the boundary is closer than that to a corner",
                p.margin
            )),
        ));
    }
    Ok(edges)
}

/// Why an edge of the ranking holds no grasp.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unranked {
    /// No point of the edge is `margin` from the corners: it cannot hold the finger at all.
    TooShort,
    /// The fourth finger fits, but no position on the edge gives force closure.
    NoGrasp(NoForceClosure),
}

impl Unranked {
    /// A sentence for users.
    pub fn describe(self) -> &'static str {
        match self {
            Unranked::TooShort => "every point of the edge is closer than the margin to a corner",
            Unranked::NoGrasp(r) => r.describe(),
        }
    }
}

/// One edge of the ranking.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ranked {
    /// The edge.
    pub edge: usize,
    /// Whether a force-closure position exists on it.
    pub force_closure: bool,
    /// Its optimal τ4 (`None` without force closure).
    pub tau: Option<f64>,
    /// Its optimal Q (0 without force closure).
    pub quality: f64,
    /// Why there is no grasp on it (`None` exactly when `force_closure`).
    pub reason: Option<Unranked>,
}

/// The edges best first: force-closure edges by Q descending (Q within [`EPS_QUALITY`]
/// relative of the best of its group counts as a tie, broken by the lower edge index), then the
/// others in edge order. `solutions[e]` is edge `e`'s solution, `None` when it is infeasible.
#[must_use]
pub fn rank(solutions: &[Option<&Solution>]) -> Vec<Ranked> {
    let entry = |edge: usize, s: Option<&Solution>| {
        let (grasp, reason) = match s.map(|s| s.outcome) {
            Some(Outcome::Grasp(g)) => (Some(g), None),
            Some(Outcome::NoGrasp(r)) => (None, Some(Unranked::NoGrasp(r))),
            None => (None, Some(Unranked::TooShort)),
        };
        Ranked {
            edge,
            force_closure: grasp.is_some(),
            tau: grasp.map(|g| g.tau),
            quality: grasp.map_or(0.0, |g| g.quality),
            reason,
        }
    };
    let all: Vec<Ranked> = solutions
        .iter()
        .enumerate()
        .map(|(e, s)| entry(e, *s))
        .collect();
    let mut good: Vec<Ranked> = all.iter().copied().filter(|r| r.force_closure).collect();
    good.sort_by(|a, b| b.quality.total_cmp(&a.quality).then(a.edge.cmp(&b.edge)));
    // Ties: each group of qualities within tolerance of its first (largest) member, by edge.
    let mut i = 0;
    while i < good.len() {
        let top = good[i].quality;
        let tol = EPS_QUALITY * top.abs();
        let mut j = i + 1;
        while j < good.len() && top - good[j].quality <= tol {
            j += 1;
        }
        good[i..j].sort_by_key(|r| r.edge);
        i = j;
    }
    good.extend(all.into_iter().filter(|r| !r.force_closure));
    good
}

/// The optimum on every edge.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct AnyEdge {
    /// Edge `e`'s solution (`None`: too short for the margin).
    pub solutions: Vec<Option<Solution>>,
    /// The ranking, best first (see [`rank`]).
    pub ranking: Vec<Ranked>,
    /// The winning edge: the first of the ranking that could hold the finger.
    pub best: usize,
}

/// Solves the fourth-finger problem on every edge of [`prepare_edges`].
///
/// # Example
/// ```
/// use grasp4::{ContactSpec, Lambda, Polygon, PolygonProblem, prepare_edges, solve_edges};
///
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let problem = PolygonProblem {
///     polygon: Polygon::new(vec![[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]])?,
///     lambda: Lambda::default(),
///     center: None,
///     fingers: [
///         ContactSpec::At { edge: 0, at: 0.3 },
///         ContactSpec::At { edge: 1, at: 0.6 },
///         ContactSpec::At { edge: 2, at: 0.5 },
///     ],
///     fourth_edge: 0, // not used: every edge is tried
///     margin: 0.0,
///     separation: 0.0,
///     corner_angle: 20f64.to_radians(),
/// };
/// let any = solve_edges(&prepare_edges(&problem)?);
/// assert_eq!(any.ranking.len(), 4); // every edge, best first
/// assert_eq!(any.ranking[0].edge, any.best);
/// assert!(any.solutions[any.best].as_ref().unwrap().force_closure());
/// # Ok(())
/// # }
/// ```
#[must_use]
pub fn solve_edges(edges: &[Option<Prepared>]) -> AnyEdge {
    let solutions: Vec<Option<Solution>> = edges
        .iter()
        .map(|p| p.as_ref().map(solve_prepared))
        .collect();
    let ranking = rank(&solutions.iter().map(Option::as_ref).collect::<Vec<_>>());
    let best = ranking
        .iter()
        .map(|r| r.edge)
        .find(|&e| solutions[e].is_some())
        .unwrap_or(0);
    AnyEdge {
        solutions,
        ranking,
        best,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::polygon::Polygon;
    use crate::method::solver::{Grasp, solve};
    use crate::problem::{ContactSpec, Lambda, prepare};

    fn square(margin: f64) -> PolygonProblem {
        PolygonProblem {
            polygon: Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap(),
            lambda: Lambda::Value(1.0),
            center: None,
            fingers: [
                ContactSpec::At { edge: 0, at: 0.3 },
                ContactSpec::At { edge: 1, at: 0.6 },
                ContactSpec::At { edge: 2, at: 0.5 },
            ],
            fourth_edge: 0,
            margin,
            separation: 0.0,
            corner_angle: 20f64.to_radians(),
        }
    }

    #[test]
    fn best_edge_is_first_and_matches_a_direct_solve() {
        let p = square(0.0);
        let edges = prepare_edges(&p).unwrap();
        let any = solve_edges(&edges);
        assert_eq!(any.ranking.len(), 4);
        let best = any.ranking[0];
        assert_eq!(best.edge, any.best);
        for w in any.ranking.windows(2) {
            if w[1].force_closure {
                assert!(w[0].quality >= w[1].quality);
            }
        }
        let mut q = p.clone();
        q.fourth_edge = best.edge;
        let direct = solve(prepare(&q).unwrap().wrench_problem());
        assert_eq!(Some(&direct), any.solutions[best.edge].as_ref());
    }

    #[test]
    fn margin_too_large_for_every_edge_is_an_error() {
        let err = prepare_edges(&square(0.6)).unwrap_err();
        assert_eq!(err.field(), "margin");
    }

    #[test]
    fn ties_go_to_the_lower_edge_and_infeasible_edges_come_last() {
        let fc = |q: f64| Solution {
            outcome: Outcome::Grasp(Grasp {
                tau: 0.0,
                quality: q,
                plateau: None,
            }),
            ..solve(prepare(&square(0.0)).unwrap().wrench_problem())
        };
        let (a, b, c) = (fc(0.5), fc(0.5 + 1e-15), fc(0.7));
        let r = rank(&[None, Some(&b), Some(&a), Some(&c), None]);
        let order: Vec<usize> = r.iter().map(|r| r.edge).collect();
        assert_eq!(order, [3, 1, 2, 0, 4]);
        assert!(!r[3].force_closure && r[3].tau.is_none() && r[3].quality == 0.0);
        assert_eq!(r[3].reason, Some(Unranked::TooShort));
        assert!(r.iter().all(|e| e.force_closure == e.reason.is_none()));
    }
}
