//! Grasp synthesis: the best place for all four fingers, with a certificate of optimality.
//!
//! The paper answers "given three fingers and an edge, where does the fourth go?" and leaves the
//! whole problem — all four contacts free on the boundary — as work under development (§V).
//! This module solves it globally, by branch and bound, and proves the answer to a tolerance.
//! The method and its proofs are in `docs/synthesis.md`; in short:
//!
//! 1. **A hierarchy over the edge sequence.** The usable edges, in boundary order, are the
//!    leaves of a balanced binary tree whose nodes are runs of consecutive edges, each with an
//!    arc of normal directions and a (sheared) torque interval that contain all its wrenches
//!    (`tree.rs`). A box holds, per finger, a run or a τ-interval on one edge; the search
//!    starts from the whole boundary for every finger and refines to single edges only where
//!    the bound says a better grasp may be — it never enumerates the C(m+3, 4) edge multisets.
//! 2. **Bounds.** Over a box, Q ≤ Q_f ≤ the distance from the origin to the hull of the four
//!    arcs (Lemma 1 over arcs), and Q ≤ max_i h_i(u) for any unit u, with h_i the exact support
//!    function of a set containing finger i's wrenches. On four single edges this is
//!    `max over the box of Q ≤ Q(conv of the 8 segment ends)` ([`box_upper_bound`]), and a
//!    second-order tight linear relaxation (an LP) prunes further; with a separation, the LP
//!    also has one chord cut per pair of fingers whose separation the box leaves undecided
//!    (`sep.rs`), valid for every separated placement, so that it bounds the separated part.
//! 3. **Best-first search.** One priority queue holds the boxes by upper bound; the best one
//!    is split in two across its widest part; a box whose bound is within `tol` of the best
//!    grasp found is dropped. The search stops when the queue cannot beat the best grasp by more
//!    than `tol`. Every box that left the search then has its bound re-evaluated in
//!    outward-rounded interval arithmetic (`certify.rs`), so `upper_bound` is a theorem about
//!    real numbers and `certified` means `upper_bound − q_lo ≤ tol`, proven.
//! 4. **Incumbents.** Each box's centre is evaluated, and every new best is improved
//!    by coordinate ascent with the paper's one-finger analytic solver ([`crate::method::solver::solve_optimum`]);
//!    coordinate ascent alone stalls at kinks, which is why it is only a source of incumbents.
//! 5. **Regions.** Over a box, the *smallest* Q is attained at one of two corners: all fingers at
//!    their lower torque, or all at their upper torque ([`box_min_quality`]; proof in
//!    `docs/synthesis.md`). This makes independent contact regions exactly checkable.

mod bound;
mod certify;
mod lp;
mod regions;
mod search;
mod sep;
mod tree;
#[cfg(test)]
use bound::Faces;
pub use bound::{box_min_quality, box_upper_bound};
use certify::{Cert, Certifier};
pub use lp::{LP_MAX_PIVOTS, LpStatus};
use lp::{MAX_ROWS, maxmin_rows};
use regions::regions_of;
use search::search_with;
use sep::{Cut, separation_cuts};
use tree::{Arc, Node, Tree, arcs_force_bound};

use crate::error::{Error, ErrorKind};
use crate::geometry::fingers::{Corners, FingerSize, separated_intervals};
use crate::geometry::polygon::Polygon;
use crate::interval::Interval;
use crate::math::{cross3, force_closure_eps, norm3, sub3, torque_scale};
use crate::method::quality::{min_support, quality_value};
use crate::method::solver::solve_optimum;
use crate::method::wrench::Wrench;
use crate::problem::FourthFinger;
use crate::problem::{EdgeTorque, edge_torque};
use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashSet};

/// Slack allowed before the linear relaxation declares a box empty (the relaxation's values are
/// face-normal lengths times distances, of order 1).
const RELAX_EPS: f64 = 1e-12;

/// A synthesis problem: the object, λ, the centre of mass and the security margin.
#[derive(Debug, Clone, PartialEq)]
pub struct SynthProblem {
    /// The object.
    pub polygon: Polygon,
    /// λ (> 0).
    pub lambda: f64,
    /// Centre of mass, in absolute coordinates; `None` = the area centroid (computed in the
    /// polygon's local frame, so that it is not rounded to absolute coordinates far from the
    /// origin: prefer `None` to `Some(polygon.centroid())`).
    pub center: Option<[f64; 2]>,
    /// The free distance kept from every corner, along the boundary (object units); see
    /// [`crate::geometry::fingers`].
    pub margin: f64,
    /// The smallest distance between two contacts, in the plane (object units).
    pub separation: f64,
    /// A vertex where the boundary turns by more than this (radians) is a corner.
    pub corner_angle: f64,
}

/// One of the best distinct edge multisets ([`SynthResult::top`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopSet {
    /// The four edges (sorted; an edge twice when two fingers share it).
    pub edges: [usize; 4],
    /// Q of the best grasp found on them.
    pub quality: f64,
    /// No multiset not listed before this entry has a grasp with Q above this (proven in
    /// interval arithmetic, as [`SynthResult::upper_bound`]).
    pub upper_bound: f64,
    /// An enclosure of the true Q of the grasp found on them.
    pub q_enclosure: [f64; 2],
    /// `upper_bound − q_lo ≤ tol` (and the search was not capped).
    pub certified: bool,
}

/// Search settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SynthOptions {
    /// Absolute tolerance on Q of the certificate.
    pub tol: f64,
    /// How many edge multisets to list in [`SynthResult::top`]: the `K` best distinct ones,
    /// each certified ([`TopSet`]); every entry after the first costs one more search.
    pub top: usize,
    /// Independent contact regions: every placement inside them keeps Q ≥ F · quality.
    pub regions: Option<f64>,
    /// A safety cap on the number of boxes bounded; reaching it ends the search uncertified.
    pub max_boxes: usize,
    /// The pivot limit of each relaxation LP ([`LP_MAX_PIVOTS`]); an LP that reaches it never
    /// prunes its box (the box is refined instead), so a lower limit costs time, not
    /// correctness.
    pub lp_max_pivots: usize,
    /// A flag another thread (or a signal handler) may set to stop the search early: it is
    /// read every [`CANCEL_EVERY`] boxes, and a search that sees it set ends as if capped
    /// ([`SynthResult::cancelled`]; `upper_bound` still proven, `certified` false).
    pub cancel: Option<Cancel>,
}

/// How often (in boxes taken from the queue) the search reads [`SynthOptions::cancel`]: a few
/// milliseconds of work at most.
pub const CANCEL_EVERY: usize = 1024;

/// A cancellation flag for [`SynthOptions::cancel`] (compared by address).
#[derive(Debug, Clone, Copy)]
pub struct Cancel(pub &'static std::sync::atomic::AtomicBool);

impl Cancel {
    /// Whether the flag is set.
    pub fn is_set(&self) -> bool {
        self.0.load(std::sync::atomic::Ordering::Relaxed)
    }
}

impl PartialEq for Cancel {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.0, other.0)
    }
}

impl Default for SynthOptions {
    fn default() -> Self {
        SynthOptions {
            tol: 1e-9,
            top: 1,
            regions: None,
            max_boxes: 20_000_000,
            lp_max_pivots: LP_MAX_PIVOTS,
            cancel: None,
        }
    }
}

/// One contact of the synthesised grasp.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SynthContact {
    /// Edge index.
    pub edge: usize,
    /// Fraction along the edge.
    pub at: f64,
    /// The contact point.
    pub point: [f64; 2],
    /// Inward normal direction.
    pub alpha: f64,
    /// Torque / λ.
    pub tau: f64,
}

/// A finger's independent contact region.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Region {
    /// Edge index.
    pub edge: usize,
    /// Fractions along the edge.
    pub at_min: f64,
    /// Fractions along the edge.
    pub at_max: f64,
}

/// The regions and the guaranteed quality.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct Regions {
    /// F.
    pub fraction: f64,
    /// One segment per contact, in the order of [`SynthResult::contacts`].
    pub segments: Vec<Region>,
    /// The minimum of Q over the regions (≥ F · quality), evaluated in floating point at the
    /// two corners of (B4).
    pub min_quality: f64,
    /// A proven lower bound on the true Q over the regions (outward-rounded interval
    /// arithmetic, the segments' fractions read as exact): no placement inside has Q below it,
    /// as a theorem about real numbers. Below `min_quality` by rounding only.
    pub min_quality_lo: f64,
}

/// Counts of edge multisets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct EdgeSets {
    /// All multisets of four usable edges.
    pub total: usize,
    /// Multisets whose boxes were bounded.
    pub examined: usize,
    /// Multisets never opened: `total − examined`. When the search finished these were pruned
    /// (a bound at most best + tol); when it stopped at the box budget
    /// ([`SynthResult::capped`]) some of them may still have been waiting in the queue.
    pub pruned: usize,
}

/// The result of a synthesis.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct SynthResult {
    /// Whether some placement has force closure.
    pub force_closure: bool,
    /// The true Ferrari–Canny Q of the returned contacts.
    pub quality: f64,
    /// The four contacts, sorted by edge then `at` (empty without force closure).
    pub contacts: Vec<SynthContact>,
    /// A proven bound on Q over every placement, as a theorem about real numbers
    /// (outward-rounded interval arithmetic; docs/synthesis.md).
    pub upper_bound: f64,
    /// The same bound evaluated in double precision (what the search pruned with); never
    /// above `upper_bound` by more than rounding.
    pub float_upper_bound: f64,
    /// An enclosure `[q_lo, q_hi]` of the true Q of the reported contacts (`[0, 0]` without
    /// them); `quality` lies in it up to the float evaluation's rounding.
    pub q_enclosure: [f64; 2],
    /// `upper_bound − q_lo ≤ tol`, the reported contacts provably keep the margin and the
    /// separation, and the search was not capped: proved.
    pub certified: bool,
    /// The tolerance used.
    pub tol: f64,
    /// Multiset counts.
    pub edge_sets: EdgeSets,
    /// Boxes bounded.
    pub boxes: usize,
    /// The `top` best distinct edge multisets (best first), each with its certified optimum:
    /// entry `k` is the best grasp found when the multisets of entries `0..k` are excluded,
    /// with the upper bound of that search — so no multiset other than those of entries
    /// `0..k` has a grasp above its `upper_bound`. Entry 0 is this result's own grasp.
    pub top: Vec<TopSet>,
    /// Independent contact regions, when asked for.
    pub regions: Option<Regions>,
    /// How many relaxation LPs stopped at the pivot limit; their boxes were kept and refined,
    /// never pruned, so the certificate does not depend on them.
    pub lp_not_converged: usize,
    /// How many boxes the relaxation (B3) would have pruned in double precision but whose LP
    /// multipliers did not prove it in interval arithmetic; they were kept and refined.
    pub relaxation_unproven: usize,
    /// The search stopped at [`SynthOptions::max_boxes`] before closing the gap: `certified`
    /// is false, and `upper_bound` is still proven (it covers the boxes left in the queue).
    /// Also set when the search was cancelled.
    pub capped: bool,
    /// The search stopped because [`SynthOptions::cancel`] was set (then `capped` is set too).
    pub cancelled: bool,
}

/// A usable edge: its torque map and τ range.
#[derive(Debug, Clone, Copy)]
struct UEdge {
    map: EdgeTorque,
    range: Interval,
    /// `(cos α, sin α)`, as `Wrench::vector` computes it.
    force: [f64; 2],
    /// The polygon edge.
    id: usize,
    /// Its start vertex and `end − start`: the contact at fraction `at` is `a + at·d`.
    a: [f64; 2],
    d: [f64; 2],
}

impl UEdge {
    /// The contact point producing torque `tau`.
    fn point(&self, tau: f64) -> [f64; 2] {
        let at = self.map.at(tau);
        [self.a[0] + at * self.d[0], self.a[1] + at * self.d[1]]
    }
}

/// One finger's part of a box: a run of edges (a tree node) and, on a single edge, the
/// τ-interval of the box (on a run of several edges, the run's torque interval).
#[derive(Debug, Clone, Copy)]
struct Part {
    node: u32,
    iv: Interval,
}

#[derive(Debug, Clone, Copy)]
/// A queued box: its bound, its insertion number and where its parts are stored
/// ([`Search::store`]; the heap moves these 24 bytes, not the 96 of the parts).
struct BoxNode {
    ub: f64,
    seq: u64,
    slot: u32,
    /// Whether `ub` includes the full (B2′) candidate search; a box queued with only its quick
    /// bound gets the full one when it reaches the top of the queue (`Search::refine`).
    tight: bool,
}

impl PartialEq for BoxNode {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for BoxNode {}
impl PartialOrd for BoxNode {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for BoxNode {
    fn cmp(&self, o: &Self) -> Ordering {
        // Max-heap on the bound; earlier boxes first on ties (determinism).
        self.ub.total_cmp(&o.ub).then(o.seq.cmp(&self.seq))
    }
}

/// The direction to try first on a box's children ([`Search::quick_bound`]): that of the
/// parent's certificate, if it has one. (Passing all six candidates of the parent's full bound
/// was measured: it drops a few more boxes at creation but costs more than it saves.)
fn hint_of(cert: Cert) -> Option<[f64; 3]> {
    match cert {
        Cert::Dir(u) => Some(u),
        _ => None,
    }
}

/// A placement: four (usable-edge index, τ), sorted by edge then τ.
type Placement = ([usize; 4], [f64; 4]);

fn sorted_placement(mut p: [(usize, f64); 4]) -> Placement {
    p.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    (p.map(|x| x.0), p.map(|x| x.1))
}

struct Search<'a> {
    edges: &'a [UEdge],
    /// The polygon's edge index of each usable edge.
    edge_ids: &'a [usize],
    /// Multisets (sorted polygon edge indices) left out of this search (`top`'s later runs).
    excluded: &'a HashSet<[usize; 4]>,
    polygon: &'a Polygon,
    /// The smallest distance between two contacts (object units; 0: none).
    separation: f64,
    /// The separation an incumbent must keep in double precision: `separation` plus a slack
    /// far above the rounding of a contact point (relative 1e-12, and 64 ulps of the largest
    /// coordinate), so that the reported contacts keep `separation` as real numbers (proved
    /// by [`Certifier::feasible`]). The bounds use `separation` itself.
    separation_incumbent: f64,
    /// Per tree node, the bounding box `[x_min, y_min, x_max, y_max]` of its edges' usable
    /// segments.
    bbox: Vec<[f64; 4]>,
    /// Boxes proven to hold no placement that keeps the separation.
    separated_out: usize,
    tree: Tree,
    best_q: f64,
    best: Option<Placement>,
    /// Multisets reached by an all-single-edge box.
    visited: HashSet<[usize; 4]>,
    /// `visited.len()`.
    examined: usize,
    boxes: usize,
    /// The largest bound of any box dropped so far: every grasp in it has Q ≤ this.
    dropped_bound: f64,
    /// The rigorous counterparts (`certify.rs`): the problem's enclosures, and the largest
    /// rigorous bound of any box dropped so far.
    certifier: Certifier,
    rigorous_dropped: f64,
    /// The relaxation LP's multipliers of the last `relaxation_feasible`, per orientation:
    /// the four faces, then the separation cuts `cuts[..n_cuts]` of that box.
    duals: [[f64; MAX_ROWS]; 2],
    cuts: [Cut; 6],
    n_cuts: usize,
    /// Test hooks (`Knobs::default()` in every real run).
    knobs: Knobs,
    /// With `knobs.audit`: boxes bounded, and the smallest `rigorous − float` bound seen.
    audit: Audit,
    /// Boxes still to split, best bound first.
    heap: BinaryHeap<BoxNode>,
    /// The parts of the queued boxes and what their bounds were computed from (for the
    /// rigorous re-evaluation), by slot; `free` lists the slots of popped boxes.
    store: Vec<([Part; 4], Cert)>,
    free: Vec<u32>,
    /// Insertion counter (ties in the heap go to the earlier box).
    seq: u64,
    /// The relaxation LP's pivot limit.
    lp_max_pivots: usize,
    /// How many relaxation LPs stopped before optimality (their boxes were kept).
    lp_not_converged: usize,
    /// How many (B3) prunings the LP's multipliers did not prove (their boxes were kept).
    relaxation_unproven: usize,
}

impl SynthProblem {
    /// The centre of mass in absolute coordinates (reported): `center`, or the centroid.
    pub fn center_point(&self) -> [f64; 2] {
        self.center.unwrap_or_else(|| self.polygon.centroid())
    }

    /// The centre of mass in the polygon's local frame, where every torque is computed.
    pub fn local_center(&self) -> [f64; 2] {
        match self.center {
            Some(c) => self.polygon.to_local(c),
            None => self.polygon.local_centroid(),
        }
    }

    /// Checks the problem and the options as [`synthesize`] needs them.
    ///
    /// # Errors
    /// An [`Error`] naming the field in the library's terms: `lambda` (not finite, ≤ 0, or so
    /// small that the torques overflow), `center` (not finite), `margin` (not finite, < 0, or
    /// leaving nothing of any edge), `tol`
    /// (not finite or ≤ 0), `regions` (not in (0, 1]).
    pub fn validate(&self, opts: &SynthOptions) -> Result<(), Error> {
        let polygon = &self.polygon;
        let lambda = self.lambda;
        if !lambda.is_finite() {
            return Err(Error::new("lambda", ErrorKind::NonFinite(lambda)));
        }
        if lambda <= 0.0 {
            return Err(Error::new("lambda", ErrorKind::NotPositive(lambda)));
        }
        for c in self.center.into_iter().flatten() {
            if !c.is_finite() {
                return Err(Error::new("center", ErrorKind::NonFinite(c)));
            }
        }
        let margin = self.margin;
        FingerSize {
            margin,
            separation: self.separation,
            corner_angle: self.corner_angle,
        }
        .validate()?;
        if !opts.tol.is_finite() {
            return Err(Error::new("tol", ErrorKind::NonFinite(opts.tol)));
        }
        if opts.tol <= 0.0 {
            return Err(Error::new("tol", ErrorKind::NotPositive(opts.tol)));
        }
        if let Some(f) = opts.regions
            && !(f > 0.0 && f <= 1.0)
        {
            return Err(Error::new(
                "regions",
                ErrorKind::Invalid(format!("expected a fraction in (0, 1], got {f}")),
            ));
        }
        let corners = Corners::new(polygon, self.corner_angle);
        let usable = (0..polygon.len())
            .filter(|&e| corners.margin_interval(e, margin).is_some())
            .count();
        if usable == 0 {
            return Err(Error::new(
                "margin",
                ErrorKind::Invalid(format!(
                    "margin {margin} leaves nothing of any edge (every point of the boundary is \
                     closer than that to a corner)"
                )),
            ));
        }
        let scale = polygon.diameter_scale() / lambda;
        let c = self.local_center();
        let offset = (c[0].abs() + c[1].abs()) / lambda;
        if !scale.is_finite() || !offset.is_finite() {
            return Err(Error::torque_overflow(lambda));
        }
        Ok(())
    }
}

/// # Example
/// The unit square, λ = 1: the optimum is 1/(2√2), certified.
///
/// ```
/// use grasp4::{Polygon, SynthOptions, SynthProblem, synthesize};
///
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let polygon = Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])?;
/// let problem = SynthProblem {
///     polygon,
///     lambda: 1.0,
///     center: None, // the centroid
///     margin: 0.0,
///     separation: 0.0,
///     corner_angle: 20f64.to_radians(),
/// };
/// let r = synthesize(&problem, &SynthOptions::default())?;
/// assert!(r.certified && r.upper_bound - r.quality <= 1e-9);
/// assert!((r.quality - 0.125f64.sqrt()).abs() < 1e-9);
/// assert_eq!(r.contacts.len(), 4);
/// # Ok(())
/// # }
/// ```
///
/// Finds the placement of four fingers with the largest Q, with a proven upper bound.
///
/// # Errors
/// The problem or the options are invalid ([`SynthProblem::validate`]).
pub fn synthesize(problem: &SynthProblem, opts: &SynthOptions) -> Result<SynthResult, Error> {
    let mut result = search_excluding(problem, opts, &HashSet::new())?;
    // The runners-up: the same search with the multisets found so far left out, so that each
    // entry is the certified optimum over the multisets not listed before it.
    let entry = |r: &SynthResult| -> Option<TopSet> {
        if !r.force_closure || r.contacts.len() != 4 {
            return None;
        }
        let mut edges = [0; 4];
        for (e, c) in edges.iter_mut().zip(&r.contacts) {
            *e = c.edge;
        }
        edges.sort_unstable();
        Some(TopSet {
            edges,
            quality: r.quality,
            upper_bound: r.upper_bound,
            q_enclosure: r.q_enclosure,
            certified: r.certified,
        })
    };
    let mut top: Vec<TopSet> = entry(&result).into_iter().collect();
    let mut excluded = HashSet::new();
    let later = SynthOptions {
        top: 1,
        regions: None,
        ..*opts
    };
    while top.len() < opts.top {
        let Some(last) = top.last() else { break };
        excluded.insert(last.edges);
        let Some(next) = entry(&search_excluding(problem, &later, &excluded)?) else {
            break;
        };
        top.push(next);
    }
    top.truncate(opts.top);
    result.top = top;
    Ok(result)
}

/// [`synthesize`] over the multisets not in `excluded` (sorted polygon edge indices), without
/// its runners-up (`top` empty).
fn search_excluding(
    problem: &SynthProblem,
    opts: &SynthOptions,
    excluded: &HashSet<[usize; 4]>,
) -> Result<SynthResult, Error> {
    search_with(problem, opts, excluded, Knobs::default()).map(|r| r.0)
}

/// Test hooks of [`search_with`].
#[derive(Debug, Clone, Copy)]
struct Knobs {
    /// The float bound of every box is multiplied by this (1 in every real run; a test sets it
    /// below 1 to show that a wrong float pruning is caught by the rigorous re-evaluation).
    bound_scale: f64,
    /// Evaluate the rigorous bound of every box against its float bound ([`Audit`]).
    audit: bool,
}

impl Default for Knobs {
    fn default() -> Self {
        Knobs {
            bound_scale: 1.0,
            audit: false,
        }
    }
}

/// What [`Knobs::audit`] saw.
#[derive(Debug, Clone, Copy, Default)]
struct Audit {
    boxes: usize,
    /// The smallest `rigorous bound − float bound` over the boxes (≥ 0 expected).
    worst: f64,
}

/// The usable edges of the problem (those the margin leaves something of), in boundary order,
/// and their polygon edge indices.
fn usable_edges(problem: &SynthProblem) -> (Vec<UEdge>, Vec<usize>) {
    let poly = &problem.polygon;
    let corners = Corners::new(poly, problem.corner_angle);
    let mut edges: Vec<UEdge> = Vec::new();
    let mut edge_ids: Vec<usize> = Vec::new();
    for e in 0..poly.len() {
        if let Ok(map) = edge_torque(
            poly,
            &corners,
            e,
            problem.local_center(),
            problem.lambda,
            problem.margin,
        ) {
            let (a, b) = poly.local_edge(e);
            edges.push(UEdge {
                map,
                range: map.range(),
                force: [map.alpha.cos(), map.alpha.sin()],
                id: e,
                a,
                d: [b[0] - a[0], b[1] - a[1]],
            });
            edge_ids.push(e);
        }
    }
    (edges, edge_ids)
}
#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::Rng;

    /// The face functions reproduce Q: with σ the orientation, Q = min_F σ β_F / |n_F| when all
    /// are positive, for one of σ = ±1.
    #[test]
    fn faces_reproduce_quality() {
        let mut s = Rng::new(5);
        let mut checked = 0;
        for _ in 0..5000 {
            let alphas: [f64; 4] = std::array::from_fn(|_| s.unit() * std::f64::consts::TAU);
            let tau: [f64; 4] = std::array::from_fn(|_| s.unit() * 2.0 - 1.0);
            let f = Faces::new(&alphas);
            let dot = |a: &[f64; 4]| (0..4).map(|k| a[k] * tau[k]).sum::<f64>();
            let q = quality_value(&std::array::from_fn::<_, 4, _>(|i| {
                Wrench::new(alphas[i], tau[i])
            }));
            let mut best = 0.0f64;
            for sigma in [1.0, -1.0] {
                let m = (0..4)
                    .map(|d| {
                        let n = [dot(&f.nx[d]), dot(&f.ny[d]), f.nz[d]];
                        sigma * dot(&f.det[d]) / (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt()
                    })
                    .fold(f64::INFINITY, f64::min);
                best = best.max(m);
            }
            assert!((best.max(0.0) - q).abs() < 1e-12, "{best} vs {q}");
            if q > 0.0 {
                checked += 1;
            }
        }
        assert!(checked > 50);
    }

    /// The linear relaxation contains every grasp with Q ≥ t (it is a relaxation).
    #[test]
    fn relaxation_is_valid() {
        let mut s = Rng::new(13);
        for _ in 0..3000 {
            let alphas: [f64; 4] = std::array::from_fn(|k| {
                (k as f64 * std::f64::consts::FRAC_PI_2 + s.unit() - 0.5)
                    .rem_euclid(std::f64::consts::TAU)
            });
            let c: [f64; 4] = std::array::from_fn(|_| s.unit() - 0.5);
            let tau: [f64; 4] = std::array::from_fn(|k| c[k] + 0.3 * (s.unit() - 0.5));
            let q = quality_value(&std::array::from_fn::<_, 4, _>(|i| {
                Wrench::new(alphas[i], tau[i])
            }));
            if q <= 0.0 {
                continue;
            }
            let f = Faces::new(&alphas);
            let t = q * 0.999;
            let ok = [1.0, -1.0].iter().any(|&sigma| {
                let (g, h) = f.relaxation(t, sigma, &c);
                (0..4).all(|i| h[i] + (0..4).map(|k| g[i][k] * tau[k]).sum::<f64>() >= -1e-12)
            });
            assert!(
                ok,
                "a grasp with Q = {q} violates the relaxation at t = {t}"
            );
        }
    }
}
