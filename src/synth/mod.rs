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

mod certify;
mod lp;
mod sep;
mod tree;
use certify::{Cert, Certifier};
pub use lp::{LP_MAX_PIVOTS, LpStatus};
use lp::{MAX_ROWS, maxmin_rows};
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

/// `max over the box of Q ≤ Q(conv of the 8 segment ends)`: every grasp in the box has its four
/// wrenches on the four segments, so its polytope lies inside the hull of their ends, and Q is
/// monotone under inclusion.
pub fn box_upper_bound(alphas: &[f64; 4], boxes: &[Interval; 4]) -> f64 {
    let mut w = [Wrench::new(0.0, 0.0); 8];
    for i in 0..4 {
        w[2 * i] = Wrench::new(alphas[i], boxes[i].min);
        w[2 * i + 1] = Wrench::new(alphas[i], boxes[i].max);
    }
    quality_value(&w)
}

/// `min over the box of Q = min(Q(all at lower τ), Q(all at upper τ))`.
///
/// Q = max(0, min over unit u of max_i u·w_i) and u·w_i is affine in τ_i alone, so for a fixed u
/// the minimum over the product box of the maximum of separate terms is reached with every τ_i
/// at its lower end when u_z ≥ 0 and at its upper end when u_z ≤ 0.
pub fn box_min_quality(alphas: &[f64; 4], boxes: &[Interval; 4]) -> f64 {
    let lo: Vec<Wrench> = (0..4)
        .map(|i| Wrench::new(alphas[i], boxes[i].min))
        .collect();
    let hi: Vec<Wrench> = (0..4)
        .map(|i| Wrench::new(alphas[i], boxes[i].max))
        .collect();
    quality_value(&lo).min(quality_value(&hi))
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

impl Search<'_> {
    fn alphas(&self, set: &[usize; 4]) -> [f64; 4] {
        set.map(|e| self.edges[e].map.alpha)
    }

    /// Q of a placement: `quality_value` on the edges' precomputed force vectors (the same
    /// numbers, without recomputing the cosines).
    fn q_at(&self, set: &[usize; 4], tau: &[f64; 4]) -> f64 {
        let pts: [[f64; 3]; 4] = std::array::from_fn(|i| {
            let f = self.edges[set[i]].force;
            [f[0], f[1], tau[i]]
        });
        let eps = force_closure_eps(torque_scale(tau.iter().copied()));
        let (h, n) = min_support(&pts, eps);
        if n.is_some() && h > eps { h } else { 0.0 }
    }

    /// Whether the placement keeps every two contacts `separation` apart in the plane (the
    /// margin holds by construction: the τ ranges are the margin's).
    fn separated(&self, set: &[usize; 4], tau: &[f64; 4]) -> bool {
        if self.separation <= 0.0 {
            return true;
        }
        let p: [[f64; 2]; 4] = std::array::from_fn(|i| self.edges[set[i]].point(tau[i]));
        (0..4).all(|i| {
            (i + 1..4)
                .all(|j| (p[i][0] - p[j][0]).hypot(p[i][1] - p[j][1]) >= self.separation_incumbent)
        })
    }

    /// The τ-intervals of usable edge `k` whose points keep the margin and are `separation`
    /// from each of `others`.
    fn pieces(&self, k: usize, others: &[[f64; 2]]) -> Vec<Interval> {
        let e = &self.edges[k];
        if self.separation <= 0.0 {
            return vec![e.range];
        }
        separated_intervals(
            self.polygon,
            e.id,
            (e.map.at_min, e.map.at_max),
            self.separation_incumbent,
            others,
        )
        .into_iter()
        .map(|(a, b)| {
            let (x, y) = (e.map.tau(a), e.map.tau(b));
            Interval::new(x.min(y), x.max(y))
                .intersect(&e.range)
                .unwrap_or(e.range)
        })
        .collect()
    }

    /// Whether some pair of the box's parts is closer than the separation wherever the two
    /// fingers are: the largest distance between their sets (bounded by their segments' ends,
    /// or a run's bounding box's corners — distance is convex, so its maximum over a box or a
    /// segment is at a corner or an end) is below `separation`. Such a box holds no feasible
    /// placement.
    fn inseparable(&self, parts: &[Part; 4]) -> bool {
        if self.separation <= 0.0 {
            return false;
        }
        let corners = |p: &Part| -> ([[f64; 2]; 4], usize) {
            let n = self.node(p);
            if n.is_leaf() {
                let e = &self.edges[n.lo as usize];
                let (a, b) = (e.point(p.iv.min), e.point(p.iv.max));
                ([a, b, a, b], 2)
            } else {
                let b = self.bbox[p.node as usize];
                ([[b[0], b[1]], [b[2], b[1]], [b[0], b[3]], [b[2], b[3]]], 4)
            }
        };
        let c: [([[f64; 2]; 4], usize); 4] = std::array::from_fn(|i| corners(&parts[i]));
        // A cheap certain "no": a squared distance above s² by far more than its rounding
        // (≤ 3 ulps, and `hypot` is within 1 ulp) means that pair's `hypot` is ≥ s, so the
        // exact test below would answer "separable" for it — without calling `hypot`.
        let s2 = self.separation * self.separation * (1.0 + 1e-10);
        (0..4).any(|i| {
            (i + 1..4).any(|j| {
                let surely_far = c[i].0[..c[i].1].iter().any(|a| {
                    c[j].0[..c[j].1].iter().any(|b| {
                        let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
                        dx * dx + dy * dy > s2
                    })
                });
                if surely_far {
                    return false;
                }
                let mut far = 0.0f64;
                for a in &c[i].0[..c[i].1] {
                    for b in &c[j].0[..c[j].1] {
                        far = far.max((a[0] - b[0]).hypot(a[1] - b[1]));
                    }
                }
                far < self.separation
            })
        })
    }

    /// Whether the multiset `set` (usable-edge indices) is left out of this search.
    fn is_excluded(&self, set: &[usize; 4]) -> bool {
        if self.excluded.is_empty() {
            return false;
        }
        let mut s = set.map(|e| self.edge_ids[e]);
        s.sort_unstable();
        self.excluded.contains(&s)
    }

    fn offer(&mut self, set: [usize; 4], tau: [f64; 4], q: f64) {
        if self.is_excluded(&set) || !self.separated(&set, &tau) {
            return;
        }
        if q > self.best_q {
            self.best_q = q;
            self.best = Some((set, tau));
        }
    }

    fn node(&self, p: &Part) -> &Node {
        &self.tree.nodes[p.node as usize]
    }

    /// Whether the box holds no placement sorted by (edge, τ): some finger's part lies
    /// entirely after the next finger's. Every placement is a relabelling of a sorted one and Q
    /// does not depend on the labels, so these boxes are skipped.
    fn is_mirror(&self, parts: &[Part; 4]) -> bool {
        (0..3).any(|i| {
            let (a, b) = (self.node(&parts[i]), self.node(&parts[i + 1]));
            a.lo > b.hi
                || (a.is_leaf()
                    && b.is_leaf()
                    && a.lo == b.lo
                    && parts[i].iv.min > parts[i + 1].iv.max)
        })
    }

    /// The bound of a box (docs/synthesis.md, B1 over arcs and B2 over runs):
    /// `min(Lemma 1 over the four arcs, min over candidate directions u of max_i h_i(u))`,
    /// where `h_i` is the exact support function of the prism `arc_i × τ-interval_i` that
    /// contains every wrench finger i can produce in the box. Any u gives a bound (the largest
    /// ball about the origin in the polytope of any grasp of the box has radius ≤ h(u)); the
    /// candidates are the normals of the triples of the 8 points "arc middle × interval end",
    /// which on single edges are exactly the segment ends, so that on an all-single-edge box
    /// this is `box_upper_bound`.
    fn bound(&self, parts: &[Part; 4]) -> (f64, Cert) {
        const KEEP: usize = 6;
        let arcs: [Arc; 4] = std::array::from_fn(|i| self.node(&parts[i]).arc);
        let lemma1 = arcs_force_bound(&arcs);
        if lemma1 <= 0.0 {
            return (0.0, Cert::Lemma1);
        }
        let nodes: [&Node; 4] = std::array::from_fn(|i| self.node(&parts[i]));
        let mut pts = [[0.0f64; 3]; 8];
        for i in 0..4 {
            if nodes[i].is_leaf() {
                let m = arcs[i].mid;
                pts[2 * i] = [m[0], m[1], parts[i].iv.min];
                pts[2 * i + 1] = [m[0], m[1], parts[i].iv.max];
            } else {
                pts[2 * i] = nodes[i].samples[0];
                pts[2 * i + 1] = nodes[i].samples[1];
            }
        }
        // The candidate directions: triple normals of the 8 points, ranked by their support
        // over those points; the exact enclosing support is evaluated for the best few only
        // (any direction gives a bound; on single edges the 8 points are the whole set, and the
        // best candidate gives B2 exactly).
        //
        // The differences `pts[b] − pts[a]` and their norms are computed once per pair (the
        // same numbers the triple loop used to recompute), and a normal and its opposite are
        // ranked from one pass over the points: `(−u)·p = −(u·p)` exactly in floating point
        // (negation is exact and rounding is symmetric), so the support of −u over the points
        // is `−min_p u·p`.
        let mut diff = [[[0.0f64; 3]; 8]; 8];
        let mut dnorm = [[0.0f64; 8]; 8];
        for a in 0..8 {
            for b in a + 1..8 {
                diff[a][b] = sub3(pts[b], pts[a]);
                dnorm[a][b] = norm3(diff[a][b]);
            }
        }
        let px: [f64; 8] = std::array::from_fn(|k| pts[k][0]);
        let py: [f64; 8] = std::array::from_fn(|k| pts[k][1]);
        let pz: [f64; 8] = std::array::from_fn(|k| pts[k][2]);
        let mut cand: [([f64; 3], f64); KEEP] = [([0.0; 3], f64::INFINITY); KEEP];
        let insert = |cand: &mut [([f64; 3], f64); KEEP], u: [f64; 3], h: f64| {
            if h < cand[KEEP - 1].1 {
                let mut k = KEEP - 1;
                while k > 0 && cand[k - 1].1 > h {
                    cand[k] = cand[k - 1];
                    k -= 1;
                }
                cand[k] = (u, h);
            }
        };
        for a in 0..8 {
            for b in a + 1..8 {
                let ab = diff[a][b];
                for c in b + 1..8 {
                    let ac = diff[a][c];
                    let nrm = cross3(ab, ac);
                    let len = norm3(nrm);
                    if len <= 1e-14 * dnorm[a][b] * dnorm[a][c] || len == 0.0 {
                        continue;
                    }
                    let u = [nrm[0] / len, nrm[1] / len, nrm[2] / len];
                    // The 8 dot products (the same sums, in the same order, as `u·p`), two
                    // points at a time so that they vectorise across points, reduced by
                    // comparisons in two lanes (the largest and smallest value do not depend
                    // on the order).
                    let (mut hi2, mut lo2) = ([f64::NEG_INFINITY; 2], [f64::INFINITY; 2]);
                    for j in 0..4 {
                        for l in 0..2 {
                            let k = 2 * j + l;
                            let x = u[0] * px[k] + u[1] * py[k] + u[2] * pz[k];
                            hi2[l] = if x > hi2[l] { x } else { hi2[l] };
                            lo2[l] = if x < lo2[l] { x } else { lo2[l] };
                        }
                    }
                    let hi = if hi2[1] > hi2[0] { hi2[1] } else { hi2[0] };
                    let lo = if lo2[1] < lo2[0] { lo2[1] } else { lo2[0] };
                    insert(&mut cand, u, hi);
                    insert(&mut cand, [-u[0], -u[1], -u[2]], -lo);
                }
            }
        }
        // min over the candidates of max_i h_i(u): a candidate's maximum over the fingers is
        // abandoned as soon as it reaches the smallest value so far (it cannot lower it).
        // The fingers are visited from the one that ended the previous candidate's pass (the
        // maximum does not depend on the order).
        let mut best = lemma1;
        let mut cert = Cert::Lemma1;
        let mut start = 0;
        for (u, h) in cand {
            if h.is_finite() {
                let mut m = f64::NEG_INFINITY;
                for j in 0..4 {
                    let i = (start + j) & 3;
                    m = m.max(self.part_support(&parts[i], u));
                    if m >= best {
                        start = i;
                        break;
                    }
                }
                if m < best {
                    best = m;
                    cert = Cert::Dir(u);
                }
            }
        }
        if !nodes.iter().all(|n| n.is_leaf()) {
            (best, cert) = self.support_step(parts, best, cert);
        }
        (best.max(0.0), cert)
    }

    /// The support-point step of (B2′) (docs/synthesis.md): from the direction u of `cert`
    /// (bound `best`), the plane through the points where the three largest of the four
    /// supports `h_i(u)` are attained; its normal v (oriented like u) is tried as one more
    /// direction. Returns the better of the two bounds with its certificate. Any direction
    /// gives a valid bound, so this only affects how tight the bound is: on a run the
    /// candidate normals come from sample points at the run's first and last edges, while the
    /// run's support is attained in between; the plane through the support points is the
    /// facet of the hull of the four sets near u (the cutting-plane step for
    /// `min over u of max_i h_i(u)`).
    fn support_step(&self, parts: &[Part; 4], best: f64, cert: Cert) -> (f64, Cert) {
        let Cert::Dir(u) = cert else {
            return (best, cert);
        };
        let mut vx: [(f64, [f64; 3]); 4] = std::array::from_fn(|i| {
            let n = self.node(&parts[i]);
            let x = if n.is_leaf() {
                let t = if u[2] >= 0.0 {
                    parts[i].iv.max
                } else {
                    parts[i].iv.min
                };
                [n.arc.a[0], n.arc.a[1], t]
            } else {
                n.support_point(u)
            };
            (u[0] * x[0] + u[1] * x[1] + u[2] * x[2], x)
        });
        vx.sort_unstable_by(|a, b| b.0.total_cmp(&a.0));
        // The three largest distinct points (two fingers on one run give the same point).
        let mut p = [[0.0f64; 3]; 3];
        let mut np = 0;
        for &(_, x) in &vx {
            if np < 3 && !p[..np].contains(&x) {
                p[np] = x;
                np += 1;
            }
        }
        if np < 3 {
            return (best, cert);
        }
        let (ab, ac) = (sub3(p[1], p[0]), sub3(p[2], p[0]));
        let n = cross3(ab, ac);
        let len = norm3(n);
        if len <= 1e-14 * norm3(ab) * norm3(ac) || len == 0.0 {
            return (best, cert);
        }
        let s = if n[0] * u[0] + n[1] * u[1] + n[2] * u[2] >= 0.0 {
            len
        } else {
            -len
        };
        let v = [n[0] / s, n[1] / s, n[2] / s];
        match self.dir_bound(parts, v, best) {
            Some(m) => (m, Cert::Dir(v)),
            None => (best, cert),
        }
    }

    /// `max_i h_i(u)` over the four parts (the (B2′) bound of direction u) when it is below
    /// `cap`; `None` as soon as one part's support reaches `cap`.
    fn dir_bound(&self, parts: &[Part; 4], u: [f64; 3], cap: f64) -> Option<f64> {
        let mut m = f64::NEG_INFINITY;
        for part in parts {
            m = m.max(self.part_support(part, u));
            if m >= cap {
                return None;
            }
        }
        Some(m)
    }

    /// `h_i(u)` of (B2′) for one part: the exact support of its segment on a single edge, of
    /// its run's two prisms otherwise ([`Node::support`]).
    fn part_support(&self, p: &Part, u: [f64; 3]) -> f64 {
        let n = self.node(p);
        if n.is_leaf() {
            n.arc.support(u[0], u[1]) + (u[2] * p.iv.min).max(u[2] * p.iv.max)
        } else {
            n.support(u)
        }
    }

    /// A cheap bound of the box: `min(B1′, max_i h_i(hint))` (the hint is
    /// the parent box's certificate direction), then one support-point step from the best
    /// direction ([`Search::support_step`]), with its certificate. Valid for the same reason
    /// as [`Search::bound`] (any u gives a bound); it skips the ranking of the 56 candidates.
    fn quick_bound(&self, parts: &[Part; 4], hint: Option<[f64; 3]>) -> (f64, Cert) {
        let arcs: [Arc; 4] = std::array::from_fn(|i| self.node(&parts[i]).arc);
        let lemma1 = arcs_force_bound(&arcs);
        if lemma1 <= 0.0 {
            return (0.0, Cert::Lemma1);
        }
        let (mut best, mut cert) = (lemma1, Cert::Lemma1);
        if let Some(u) = hint
            && let Some(m) = self.dir_bound(parts, u, best)
        {
            (best, cert) = (m, Cert::Dir(u));
        }
        (best, cert) = self.support_step(parts, best, cert);
        (best.max(0.0), cert)
    }

    /// The box's centre placement: on a single edge the middle of its interval, on a run the
    /// middle of its middle edge.
    fn centre(&self, parts: &[Part; 4]) -> Placement {
        sorted_placement(std::array::from_fn(|i| {
            let n = self.node(&parts[i]);
            if n.is_leaf() {
                (n.lo as usize, 0.5 * (parts[i].iv.min + parts[i].iv.max))
            } else {
                let e = ((n.lo + n.hi) / 2) as usize;
                let r = self.edges[e].range;
                (e, 0.5 * (r.min + r.max))
            }
        }))
    }

    /// Queues the box (bound `ub`) unless it is proven unable to beat the incumbent by more
    /// than `tol`, by its bound or (on single edges) by the relaxation; a dropped box's bound is
    /// remembered.
    fn queue(&mut self, parts: [Part; 4], ub: f64, cert: Cert, tight: bool, tol: f64) {
        if ub <= self.best_q + tol {
            self.dropped_bound = self.dropped_bound.max(ub);
            self.drop_rigorously(&parts, cert);
            return;
        }
        if parts.iter().all(|p| self.node(p).is_leaf()) {
            let set = parts.map(|p| self.node(&p).lo as usize);
            let iv = parts.map(|p| p.iv);
            if !self.relaxation_alive(&set, &iv, tol) {
                // Dropped with bound t = best + tol only if the LP's multipliers prove it in
                // interval arithmetic; otherwise the LP's answer is not used: the box is kept
                // and refined (the simplex can report "optimal" at a point below the LP's
                // maximum on thin boxes; seen on polygons/square.toml).
                let t = self.best_q + tol;
                let cuts = &self.cuts[..self.n_cuts];
                if self
                    .certifier
                    .relaxation_empty(&parts, t, &self.duals, cuts)
                {
                    self.rigorous_dropped = self.rigorous_dropped.max(t);
                    return;
                }
                self.relaxation_unproven += 1;
            }
            // The relaxation's point may have raised the incumbent.
            if ub <= self.best_q + tol {
                self.dropped_bound = self.dropped_bound.max(ub);
                self.drop_rigorously(&parts, cert);
                return;
            }
        }
        self.push(parts, ub, cert, tight);
    }

    /// Puts the box on the queue.
    fn push(&mut self, parts: [Part; 4], ub: f64, cert: Cert, tight: bool) {
        let slot = match self.free.pop() {
            Some(k) => {
                self.store[k as usize] = (parts, cert);
                k
            }
            None => {
                self.store.push((parts, cert));
                (self.store.len() - 1) as u32
            }
        };
        self.heap.push(BoxNode {
            ub,
            seq: self.seq,
            slot,
            tight,
        });
        self.seq += 1;
    }

    /// The queued box with the largest bound (earliest on ties): its bound, parts and the
    /// certificate of its bound.
    fn pop(&mut self) -> Option<(f64, [Part; 4], Cert, bool)> {
        let b = self.heap.pop()?;
        self.free.push(b.slot);
        let (parts, cert) = self.store[b.slot as usize];
        Some((b.ub, parts, cert, b.tight))
    }

    /// Whether the box may still hold a grasp with Q > best + tol, by the second-order tight
    /// linear relaxation of [`Faces::relaxation`] (for both orientations). A relaxation that is
    /// feasible also proposes a point, which is evaluated as an incumbent.
    fn relaxation_alive(&mut self, set: &[usize; 4], iv: &[Interval; 4], tol: f64) -> bool {
        let t = self.best_q + tol;
        let alive = self.relaxation_feasible(set, iv, t);
        if !alive {
            // Proven: no grasp in this box reaches t.
            self.dropped_bound = self.dropped_bound.max(t);
        }
        alive
    }

    fn relaxation_feasible(&mut self, set: &[usize; 4], iv: &[Interval; 4], t: f64) -> bool {
        let faces = Faces::new(&self.alphas(set));
        let c = iv.map(|i| 0.5 * (i.min + i.max));
        // The separation cuts (S1): one more affine function per undecided pair, ≥ 0 at every
        // separated placement of the box, so that the max–min is over the separated part.
        (self.cuts, self.n_cuts) = if self.separation > 0.0 {
            separation_cuts(self.edges, set, iv, self.separation)
        } else {
            ([Cut::default(); 6], 0)
        };
        let rows = 4 + self.n_cuts;
        let mut alive = false;
        for (k, sigma) in [1.0, -1.0].into_iter().enumerate() {
            let (g4, h4) = faces.relaxation(t, sigma, &c);
            let mut g = [[0.0; 4]; MAX_ROWS];
            let mut h = [0.0; MAX_ROWS];
            g[..4].copy_from_slice(&g4);
            h[..4].copy_from_slice(&h4);
            for (r, cut) in self.cuts[..self.n_cuts].iter().enumerate() {
                g[4 + r][cut.i] = cut.c[0];
                g[4 + r][cut.j] = cut.c[1];
                h[4 + r] = cut.c0;
            }
            let (v, tau, status, duals) =
                maxmin_rows(&g[..rows], &h[..rows], iv, self.lp_max_pivots);
            self.duals[k] = duals;
            if status == LpStatus::NotConverged {
                // The value is only a lower bound on the LP's maximum: the box may not be
                // pruned on it. It stays alive and is refined.
                self.lp_not_converged += 1;
                alive = true;
            }
            if v >= -RELAX_EPS {
                alive = true;
                let q = self.q_at(set, &tau);
                if q > self.best_q {
                    self.ascend(*set, tau);
                }
            }
        }
        alive
    }

    /// Coordinate ascent with the one-finger analytic solver from `tau`, on the edges `set`,
    /// within the constraints: each finger moves to its best position on the pieces of its edge
    /// that keep the separation from the other three (and the margin). A start that violates
    /// the separation is first repaired, finger by finger, to the nearest allowed position.
    fn ascend(&mut self, set: [usize; 4], mut tau: [f64; 4]) {
        if self.is_excluded(&set) {
            return;
        }
        let point = |tau: &[f64; 4], j: usize| self.edges[set[j]].point(tau[j]);
        if !self.separated(&set, &tau) {
            for i in 0..4 {
                let others: Vec<[f64; 2]> =
                    (0..4).filter(|&j| j != i).map(|j| point(&tau, j)).collect();
                let pieces = self.pieces(set[i], &others);
                let t = tau[i];
                let Some(near) = pieces
                    .iter()
                    .map(|iv| iv.clamp(t))
                    .min_by(|a, b| (a - t).abs().total_cmp(&(b - t).abs()))
                else {
                    return;
                };
                tau[i] = near;
            }
            if !self.separated(&set, &tau) {
                return;
            }
        }
        let mut q = self.q_at(&set, &tau);
        for _ in 0..12 {
            let mut improved = false;
            for i in 0..4 {
                let others: Vec<usize> = (0..4).filter(|&j| j != i).collect();
                let fixed = [0, 1, 2].map(|k| {
                    let j = others[k];
                    Wrench::new(self.edges[set[j]].map.alpha, tau[j])
                });
                let e = &self.edges[set[i]];
                let pieces = if self.separation > 0.0 {
                    let pts: Vec<[f64; 2]> = others.iter().map(|&j| point(&tau, j)).collect();
                    self.pieces(set[i], &pts)
                } else {
                    vec![e.range]
                };
                for piece in pieces {
                    let sol = solve_optimum(&FourthFinger {
                        fixed,
                        alpha: e.map.alpha,
                        edge_range: piece,
                    });
                    if let Some(t) = sol.tau() {
                        let mut cand = tau;
                        cand[i] = t;
                        let qc = self.q_at(&set, &cand);
                        if qc > q * (1.0 + 1e-15) + 1e-300 && self.separated(&set, &cand) {
                            q = qc;
                            tau = cand;
                            improved = true;
                        }
                    }
                }
            }
            if !improved {
                break;
            }
        }
        self.offer(set, tau, q);
    }

    /// Splits the box's widest part: a run into its two halves, a single edge's interval in
    /// the middle. The width of a run is its arc's width plus its torque interval's length
    /// (both in units of the wrench space).
    fn split(&self, parts: &[Part; 4]) -> [[Part; 4]; 2] {
        let width = |p: &Part| {
            let n = self.node(p);
            if n.is_leaf() {
                p.iv.len()
            } else {
                n.arc.width.min(2.0) + n.tau.len()
            }
        };
        let k = (0..4)
            .max_by(|&a, &b| {
                width(&parts[a])
                    .total_cmp(&width(&parts[b]))
                    .then(b.cmp(&a))
            })
            .unwrap_or(0);
        let mut l = *parts;
        let mut r = *parts;
        match self.node(&parts[k]).kids {
            Some((a, b)) => {
                l[k] = Part {
                    node: a,
                    iv: self.tree.nodes[a as usize].tau,
                };
                r[k] = Part {
                    node: b,
                    iv: self.tree.nodes[b as usize].tau,
                };
            }
            None => {
                let iv = parts[k].iv;
                let mid = 0.5 * (iv.min + iv.max);
                l[k].iv = Interval::new(iv.min, mid);
                r[k].iv = Interval::new(mid, iv.max);
            }
        }
        [l, r]
    }
}

impl Search<'_> {
    /// A box leaves the search with the float bound of certificate `cert`: its rigorous bound
    /// (`certify.rs`) enters the reported `upper_bound`.
    fn drop_rigorously(&mut self, parts: &[Part; 4], cert: Cert) {
        let r = self.certifier.bound(parts, cert);
        self.rigorous_dropped = self.rigorous_dropped.max(r);
    }

    /// Bounds a new box (a child of a box with bound `parent_ub`, computed from
    /// `parent_cert`), samples its centre and queues it unless it is a mirror box or proven
    /// unable to beat the incumbent.
    ///
    /// A box of four single edges gets its full bound at once (it goes on to the relaxation
    /// LP); a box with a run gets the quick bound of [`Search::quick_bound`] (Lemma 1 over
    /// arcs and the parent's direction), and the full candidate search only when it
    /// reaches the top of the queue ([`Search::refine`]).
    fn consider(
        &mut self,
        parts: [Part; 4],
        parent_ub: f64,
        parent_cert: Cert,
        hint: Option<[f64; 3]>,
        tol: f64,
    ) {
        if self.is_mirror(&parts) {
            return;
        }
        if self.inseparable(&parts) {
            // No placement of the box keeps the separation: nothing to bound — if that is
            // proven again in interval arithmetic; otherwise the box's rigorous bound counts.
            self.separated_out += 1;
            if !self.certifier.inseparable(&parts) {
                let (own, cert) = self.bound(&parts);
                let cert = if own <= parent_ub { cert } else { parent_cert };
                self.drop_rigorously(&parts, cert);
            }
            return;
        }
        let all_leaves = parts.iter().all(|p| self.node(p).is_leaf());
        if all_leaves && !self.excluded.is_empty() && self.is_excluded(&self.centre(&parts).0) {
            // A multiset left out of the problem: neither a grasp nor a bound of it counts.
            return;
        }
        self.boxes += 1;
        // A box with a run is sampled when it is split ([`Search::sample`]), not here.
        if all_leaves {
            let (set, tau) = self.centre(&parts);
            let first_visit = self.visited.insert(set);
            if first_visit {
                self.examined += 1;
            }
            let q = self.q_at(&set, &tau);
            if q > self.best_q || first_visit {
                // (A multiset's first box is polished even when it cannot win: a good
                // incumbent early prunes more.)
                // A new incumbent: polish it with the analytic one-finger solver, so that the
                // bound only has to come down to the true optimum, not to a sample.
                self.ascend(set, tau);
            } else {
                self.offer(set, tau, q);
            }
        }
        let (own, cert) = if all_leaves {
            self.bound(&parts)
        } else {
            self.quick_bound(&parts, hint)
        };
        let (ub, cert) = self.audited_min(&parts, own, cert, parent_ub, parent_cert);
        self.queue(parts, ub, cert, all_leaves, tol);
    }

    /// Samples the centre of a box with a run that is about to be split (the middle of each
    /// run's middle edge) and polishes it by coordinate ascent if it beats the incumbent. Done
    /// once per split rather than for every box created: the search is best-first, so a box
    /// is split only if its bound is at least the optimum's box bound, whatever the incumbent
    /// (which decides which boxes are dropped instead of queued, and drops at the top of the
    /// queue only within `tol` of it); the final grasp comes from the all-leaf boxes. The
    /// samples keep an incumbent early (a search stopped by `max_boxes` still reports a grasp).
    fn sample(&mut self, parts: &[Part; 4]) {
        if parts.iter().all(|p| self.node(p).is_leaf()) {
            return;
        }
        let (set, tau) = self.centre(parts);
        if self.q_at(&set, &tau) > self.best_q {
            self.ascend(set, tau);
        }
    }

    /// `min(own, parent_ub)` with its certificate, after the test hooks (the audit of the
    /// rigorous bound against the float one, and the scaling of the float bound).
    fn audited_min(
        &mut self,
        parts: &[Part; 4],
        own: f64,
        cert: Cert,
        parent_ub: f64,
        parent_cert: Cert,
    ) -> (f64, Cert) {
        if self.knobs.audit {
            let r = self.certifier.bound(parts, cert);
            self.audit.boxes += 1;
            self.audit.worst = self.audit.worst.min(r - own);
        }
        let own = own * self.knobs.bound_scale;
        if own <= parent_ub {
            (own, cert)
        } else {
            (parent_ub, parent_cert)
        }
    }

    /// A box popped with only its quick bound `ub` (certificate `cert`): its full bound
    /// ([`Search::bound`]). Returns the bound to split it with, or `None` when the box has
    /// left the split: dropped (the full bound cannot beat the incumbent by more than `tol`)
    /// or queued again with the full bound (below the next box's, so it is no longer first).
    fn refine(&mut self, parts: &[Part; 4], ub: f64, cert: Cert, tol: f64) -> Option<(f64, Cert)> {
        let (own, c) = self.bound(parts);
        let (ub, cert) = self.audited_min(parts, own, c, ub, cert);
        if ub <= self.best_q + tol {
            self.dropped_bound = self.dropped_bound.max(ub);
            self.drop_rigorously(parts, cert);
            return None;
        }
        if self.heap.peek().is_some_and(|b| b.ub > ub) {
            self.push(*parts, ub, cert, true);
            return None;
        }
        Some((ub, cert))
    }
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

/// [`search_excluding`] with test hooks.
fn search_with(
    problem: &SynthProblem,
    opts: &SynthOptions,
    excluded: &HashSet<[usize; 4]>,
    knobs: Knobs,
) -> Result<(SynthResult, Audit), Error> {
    problem.validate(opts)?;
    let poly = &problem.polygon;
    let (edges, edge_ids) = usable_edges(problem);
    let m = edges.len();
    // C(m+3, 4) multisets of four usable edges (saturating: only reported).
    let total = {
        let m = m as u128;
        let c = (m + 3) * (m + 2) * (m + 1) * m / 24;
        usize::try_from(c).unwrap_or(usize::MAX)
    };
    let alphas: Vec<f64> = edges.iter().map(|e| e.map.alpha).collect();
    let ranges: Vec<Interval> = edges.iter().map(|e| e.range).collect();
    let tree = Tree::new(&alphas, &ranges);
    let bbox: Vec<[f64; 4]> = tree
        .nodes
        .iter()
        .map(|n| {
            let mut b = [
                f64::INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
            ];
            for e in &edges[n.lo as usize..=n.hi as usize] {
                for p in [e.point(e.range.min), e.point(e.range.max)] {
                    b = [
                        b[0].min(p[0]),
                        b[1].min(p[1]),
                        b[2].max(p[0]),
                        b[3].max(p[1]),
                    ];
                }
            }
            b
        })
        .collect();
    let certifier = Certifier::new(
        poly,
        &edges,
        &tree,
        problem.local_center(),
        problem.lambda,
        problem.separation,
    );
    let mut search = Search {
        edges: &edges,
        edge_ids: &edge_ids,
        excluded,
        polygon: poly,
        separation: problem.separation,
        separation_incumbent: if problem.separation > 0.0 {
            let scale = poly
                .local_vertices()
                .iter()
                .fold(0.0f64, |m, v| m.max(v[0].abs()).max(v[1].abs()));
            problem.separation * (1.0 + 1e-12) + 64.0 * f64::EPSILON * scale
        } else {
            0.0
        },
        bbox,
        separated_out: 0,
        tree,
        best_q: 0.0,
        best: None,
        visited: HashSet::new(),
        examined: 0,
        boxes: 0,
        dropped_bound: 0.0,
        certifier,
        rigorous_dropped: 0.0,
        duals: [[0.0; MAX_ROWS]; 2],
        cuts: [Cut::default(); 6],
        n_cuts: 0,
        knobs,
        audit: Audit {
            boxes: 0,
            worst: f64::INFINITY,
        },
        heap: BinaryHeap::new(),
        store: Vec::new(),
        free: Vec::new(),
        seq: 0,
        lp_max_pivots: opts.lp_max_pivots,
        lp_not_converged: 0,
        relaxation_unproven: 0,
    };
    // Prune at half the tolerance, so that the proven gap stays within `tol` after rounding.
    let tol = 0.5 * opts.tol;
    let root = Part {
        node: 0,
        iv: search.tree.nodes[0].tau,
    };
    let (mut capped, mut cancelled) = (false, false);
    let mut rounds = 0usize;
    search.consider([root; 4], f64::INFINITY, Cert::Lemma1, None, tol);
    loop {
        let top_ub = search.heap.peek().map(|b| b.ub).unwrap_or(0.0);
        if top_ub <= search.best_q + tol {
            break;
        }
        if search.boxes >= opts.max_boxes {
            capped = true;
            break;
        }
        rounds += 1;
        if rounds.is_multiple_of(CANCEL_EVERY) && opts.cancel.is_some_and(|c| c.is_set()) {
            (capped, cancelled) = (true, true);
            break;
        }
        let Some((ub, parts, cert, tight)) = search.pop() else {
            break;
        };
        let (ub, cert) = if tight {
            (ub, cert)
        } else {
            match search.refine(&parts, ub, cert, tol) {
                Some(b) => b,
                None => continue,
            }
        };
        search.sample(&parts);
        for child in search.split(&parts) {
            search.consider(child, ub, cert, hint_of(cert), tol);
        }
    }
    let top_ub = search.heap.peek().map(|b| b.ub).unwrap_or(0.0);
    // Every sorted placement lies in a box still queued (Q ≤ its bound) or a box dropped on the
    // way (Q ≤ dropped_bound); every placement is a relabelling of a sorted one.
    let float_upper_bound = top_ub.max(search.dropped_bound).max(search.best_q);
    let quality = search.best_q;
    // The theorem: the same partition, with every bound re-evaluated rigorously — the boxes
    // still queued, every box dropped (`rigorous_dropped`) and the incumbent's enclosure.
    // The reported fractions (`EdgeTorque::at` clamps them to the usable fractions).
    let best_at: Option<[f64; 4]> = search
        .best
        .map(|(set, tau)| std::array::from_fn(|i| edges[set[i]].map.at(tau[i])));
    let (q_enclosure, feasible) = match (search.best, best_at) {
        (Some((set, _)), Some(at)) => (
            search.certifier.quality(&set, &at),
            search.certifier.feasible(&set, &at),
        ),
        _ => ([0.0, 0.0], true),
    };
    let upper_bound = search
        .heap
        .iter()
        .map(|b| {
            let (parts, cert) = &search.store[b.slot as usize];
            search.certifier.bound(parts, *cert)
        })
        .fold(search.rigorous_dropped, f64::max)
        .max(q_enclosure[1]);
    let mut contacts: Vec<SynthContact> = Vec::new();
    let best_set = search.best;
    if let (Some((set, tau)), Some(ats)) = (best_set, best_at) {
        for i in 0..4 {
            let e = &edges[set[i]];
            let at = ats[i];
            contacts.push(SynthContact {
                edge: edge_ids[set[i]],
                at,
                point: poly.point_at(edge_ids[set[i]], at),
                alpha: e.map.alpha,
                tau: tau[i],
            });
        }
    }
    let mut order: Vec<usize> = (0..4.min(contacts.len())).collect();
    order.sort_by(|&a, &b| {
        contacts[a]
            .edge
            .cmp(&contacts[b].edge)
            .then(contacts[a].at.total_cmp(&contacts[b].at))
    });
    let contacts_sorted: Vec<SynthContact> = order.iter().map(|&i| contacts[i]).collect();
    let regions = match (opts.regions, best_set) {
        (Some(f), Some((set, tau))) if quality > 0.0 => {
            let r = grow_regions(&edges, &set, &tau, f * quality);
            let at: [[f64; 2]; 4] = std::array::from_fn(|i| {
                let e = &edges[set[i]];
                [e.map.at(r[i].min), e.map.at(r[i].max)]
            });
            let segs: Vec<Region> = order
                .iter()
                .map(|&i| Region {
                    edge: edge_ids[set[i]],
                    at_min: at[i][0].min(at[i][1]),
                    at_max: at[i][0].max(at[i][1]),
                })
                .collect();
            let min_quality = box_min_quality(&set.map(|e| edges[e].map.alpha), &r);
            Some(Regions {
                fraction: f,
                segments: segs,
                min_quality,
                min_quality_lo: search.certifier.region_min_quality(&set, &at),
            })
        }
        _ => None,
    };
    let examined = search.examined;
    let audit = search.audit;
    let result = SynthResult {
        // quality_value is 0 unless the grasp is force closure (its threshold is relative).
        force_closure: quality > 0.0,
        quality,
        contacts: contacts_sorted,
        upper_bound,
        float_upper_bound,
        q_enclosure,
        certified: !capped && feasible && upper_bound - q_enclosure[0] <= opts.tol,
        tol: opts.tol,
        edge_sets: EdgeSets {
            total,
            examined,
            pruned: total - examined.min(total),
        },
        boxes: search.boxes,
        top: Vec::new(),
        regions,
        lp_not_converged: search.lp_not_converged,
        relaxation_unproven: search.relaxation_unproven,
        capped,
        cancelled,
    };
    Ok((result, audit))
}

/// Grows independent regions around `tau` whose exact minimum Q (two corners) stays ≥ `floor`:
/// first all fingers together by a common fraction of their free room (bisection), then each
/// end of each finger in turn as far as it will go (bisection), for a few rounds. Every accepted
/// step is checked exactly, so the result is valid whatever the shape of Q.
fn grow_regions(edges: &[UEdge], set: &[usize; 4], tau: &[f64; 4], floor: f64) -> [Interval; 4] {
    let alphas = set.map(|e| edges[e].map.alpha);
    let full = set.map(|e| edges[e].range);
    let corner_ok = |v: &[f64; 4]| {
        let w: [Wrench; 4] = std::array::from_fn(|i| Wrench::new(alphas[i], v[i]));
        quality_value(&w) >= floor
    };
    let mut lo = *tau;
    let mut hi = *tau;
    // Each corner condition involves only its own ends: grow lo and hi separately.
    for (ends, target) in [(&mut lo, 0usize), (&mut hi, 1usize)] {
        let limit = |i: usize| {
            if target == 0 {
                full[i].min
            } else {
                full[i].max
            }
        };
        let at = |s: f64| -> [f64; 4] { std::array::from_fn(|i| tau[i] + s * (limit(i) - tau[i])) };
        let (mut a, mut b) = (0.0, 1.0);
        if corner_ok(&at(1.0)) {
            a = 1.0;
        } else {
            for _ in 0..50 {
                let m = 0.5 * (a + b);
                if corner_ok(&at(m)) {
                    a = m;
                } else {
                    b = m;
                }
            }
        }
        *ends = at(a);
        for _ in 0..3 {
            for i in 0..4 {
                let mut v = *ends;
                v[i] = limit(i);
                if corner_ok(&v) {
                    *ends = v;
                    continue;
                }
                let (mut x, mut y) = (ends[i], limit(i));
                for _ in 0..50 {
                    let m = 0.5 * (x + y);
                    let mut w = *ends;
                    w[i] = m;
                    if corner_ok(&w) {
                        x = m;
                    } else {
                        y = m;
                    }
                }
                ends[i] = x;
            }
        }
    }
    std::array::from_fn(|i| Interval::new(lo[i], hi[i]))
}

/// The four faces of a four-finger grasp as functions of the torques: for the face opposite
/// finger d (through the other three, a < b < c), `det_F(τ) = Σ coef·τ` (linear) and the face
/// normal `n_F = (w_b − w_a) × (w_c − w_a) = (nx·τ, ny·τ, nz)`, with the sign `(−1)^d` that
/// turns `det_F` into the d-th component of the null vector β (see `crate::method::range`).
#[derive(Debug, Clone, Copy)]
struct Faces {
    det: [[f64; 4]; 4],
    nx: [[f64; 4]; 4],
    ny: [[f64; 4]; 4],
    nz: [f64; 4],
}

impl Faces {
    fn new(alphas: &[f64; 4]) -> Self {
        let f: [[f64; 2]; 4] = alphas.map(|a| [a.cos(), a.sin()]);
        let cr = |p: [f64; 2], q: [f64; 2]| p[0] * q[1] - p[1] * q[0];
        let mut det = [[0.0; 4]; 4];
        let mut nx = [[0.0; 4]; 4];
        let mut ny = [[0.0; 4]; 4];
        let mut nz = [0.0; 4];
        for d in 0..4 {
            let o: Vec<usize> = (0..4).filter(|&k| k != d).collect();
            let (a, b, c) = (o[0], o[1], o[2]);
            let sign = if d % 2 == 0 { 1.0 } else { -1.0 };
            det[d][a] = sign * cr(f[b], f[c]);
            det[d][b] = sign * cr(f[c], f[a]);
            det[d][c] = sign * cr(f[a], f[b]);
            let (dbx, dby) = (f[b][0] - f[a][0], f[b][1] - f[a][1]);
            let (dcx, dcy) = (f[c][0] - f[a][0], f[c][1] - f[a][1]);
            // n_x = dby (τc − τa) − dcy (τb − τa); n_y = dcx (τb − τa) − dbx (τc − τa).
            nx[d][c] += dby;
            nx[d][a] -= dby;
            nx[d][b] -= dcy;
            nx[d][a] += dcy;
            ny[d][b] += dcx;
            ny[d][a] -= dcx;
            ny[d][c] -= dbx;
            ny[d][a] += dbx;
            nz[d] = dbx * dcy - dby * dcx;
        }
        Faces { det, nx, ny, nz }
    }

    /// The linear relaxation at level `t` and orientation `sigma` around the box centre `c`:
    /// `Q(τ) ≥ t` with orientation σ means `σ β_F(τ) ≥ t |n_F(τ)|` for every face, and
    /// `|n| ≥ e·n` for the unit `e = n_F(c)/|n_F(c)|`, so every such τ satisfies the linear
    /// `σ β_F(τ) − t e·n_F(τ) ≥ 0`. The error of `|n| ≥ e·n` is second order in the box size.
    fn relaxation(&self, t: f64, sigma: f64, c: &[f64; 4]) -> ([[f64; 4]; 4], [f64; 4]) {
        let dot =
            |a: &[f64; 4], b: &[f64; 4]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
        let mut g = [[0.0; 4]; 4];
        let mut h = [0.0; 4];
        for f in 0..4 {
            let (x, y, z) = (dot(&self.nx[f], c), dot(&self.ny[f], c), self.nz[f]);
            let len = (x * x + y * y + z * z).sqrt();
            let (ex, ey, ez) = if len > 0.0 {
                (x / len, y / len, z / len)
            } else {
                (0.0, 0.0, 0.0)
            };
            for (k, gk) in g[f].iter_mut().enumerate() {
                *gk = sigma * self.det[f][k] - t * (ex * self.nx[f][k] + ey * self.ny[f][k]);
            }
            h[f] = -t * ez * z;
        }
        (g, h)
    }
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
