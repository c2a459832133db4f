//! The synthesis certificate as a theorem about real numbers (docs/synthesis.md, "What is
//! certified, and in what arithmetic"): the float search of `mod.rs` is unchanged; wherever a
//! box leaves it (dropped by its bound, by the relaxation (B3), as infeasible by the separation,
//! or still queued at the end) the *same* bound is re-evaluated here in outward-rounded interval
//! arithmetic ([`crate::rigorous`]) with the certificate data the float code used — the
//! direction u of (B2′), the LP multipliers of (B3) — and the reported `upper_bound` is the
//! largest of these rigorous values and the incumbent's rigorous `q_hi`.
//!
//! The problem is read as exact: the polygon's vertex doubles, the centre, λ, the separation
//! and each usable edge's margin fractions `[at_min, at_max]` as computed. From them, once per
//! problem, this module encloses (O(m log m)):
//!
//! | quantity | enclosure |
//! |---|---|
//! | the unit inward normal n_j of edge j | interval `sqrt`, division |
//! | τ at the edge's start and end, and its usable range T_j | affine in the contact point |
//! | the float τ-interval of a box ↔ the true one | widened by δ_j (below) |
//! | the direction of n_j | an angle interval `[θ − η, θ + η]`, proven by two cross products |
//! | a run's arc, torque interval T and sheared interval T′ | hulls of the above |
//! | a run's bounding box (separation) | hull of its segments' end enclosures |
//! | a separation cut of (B3) (S1) | its cut-off polygon's vertices, proven too close |
//!
//! **The float and the true τ.** The float search partitions edge j's float range
//! `[r_lo, r_hi]`; the true range `[T_lo, T_hi]` is the image of the increasing affine map φ
//! between them, so every true placement is φ of a float one, and φ moves no point by more than
//! `δ_j = max(|T_lo − r_lo|, |T_hi − r_hi|)` (an affine function's largest deviation is at an
//! end). A float box `[a, b]` on edge j therefore holds its true placements in `[a − δ_j, b + δ_j]`.

use super::lp::MAX_ROWS;
use super::sep::Cut;
use super::tree::{Arc, Tree, arcs_force_bound};
use super::{Part, UEdge};
use crate::geometry::polygon::Polygon;
use crate::interval::Interval;
use crate::rigorous::{Iv, V, quality4};
use std::f64::consts::{PI, TAU};

/// What the float bound of a box used: the data its rigorous re-evaluation needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Cert {
    /// (B1′) Lemma 1 over the arcs.
    Lemma1,
    /// (B2′) the direction u (any nonzero u is valid: `Q ≤ max_i h_i(u) / |u|`).
    Dir([f64; 3]),
}

/// 2π enclosed.
fn tau_iv() -> Iv {
    Iv::new(TAU, TAU.next_up())
}

/// Rigorous data of one usable edge.
#[derive(Debug, Clone, Copy)]
struct EdgeEnc {
    /// The unit inward normal.
    n: [Iv; 2],
    /// τ at `at = 0` and its change over the edge (`τ(at) = t0 + at·dt`).
    t0: Iv,
    dt: Iv,
    /// The usable fractions (as computed: part of the problem).
    at: [f64; 2],
    /// The true usable τ range.
    range: Iv,
    /// The float τ of a box moves by at most this to the true one.
    delta: f64,
    /// Start vertex and end vertex, in the polygon's local frame (enclosures of the exact
    /// `vertex − origin`: points where that subtraction is exact, as far from the origin).
    a: [Iv; 2],
    b: [Iv; 2],
}

/// An enclosure of `v − o`: the point itself when the subtraction is exact (two-sum error 0,
/// e.g. by Sterbenz's lemma for a vertex near the origin of the local frame), else rounded
/// outwards.
fn local_iv(v: f64, o: f64) -> Iv {
    let d = v - o;
    let bb = d - v;
    let err = (v - (d - bb)) + (-o - bb);
    if err == 0.0 {
        Iv::pt(d)
    } else {
        Iv::pt(v).sub(Iv::pt(o))
    }
}

/// Rigorous data of one tree node.
#[derive(Debug, Clone, Copy)]
struct NodeEnc {
    /// The run's first usable edge, and whether it is a single edge.
    lo: usize,
    leaf: bool,
    /// The arc `[a0, a1]` (unwrapped angles; leaves: the wrapped normal angle) containing every
    /// true normal direction of the run; `full` when not proven narrower than the circle.
    a0: f64,
    a1: f64,
    full: bool,
    /// `(cos, sin)` of `a0` and `a1`.
    ea: [Iv; 2],
    eb: [Iv; 2],
    /// The arc for (B1′), widened so that `arcs_force_bound`'s float gap is below the true one.
    lemma: Arc,
    /// The true torques of the run.
    tau: Iv,
    /// The float node's shear b and centre c (any values are valid), and the true
    /// `τ − b (α − c)` over the run; `shear == 0` when not used.
    shear: f64,
    c: f64,
    sheared: Iv,
    /// The bounding box of the run's usable segments: `[x, y]`.
    bbox: [Iv; 2],
}

/// The rigorous counterpart of a search: enclosures of the problem, precomputed once.
pub(super) struct Certifier {
    edges: Vec<EdgeEnc>,
    nodes: Vec<NodeEnc>,
    separation: f64,
}

fn dir(theta: f64) -> [Iv; 2] {
    [Iv::approx(theta.cos()), Iv::approx(theta.sin())]
}

fn cross2(p: [Iv; 2], q: [Iv; 2]) -> Iv {
    p[0].mul(q[1]).sub(p[1].mul(q[0]))
}

/// The smallest `η = 2^k · (ulp-scale)` such that `n` provably lies in the arc
/// `[θ − η, θ + η]` (checked by two cross products with enclosed ends), if any below 0.5.
fn angle_margin(theta: f64, n: [Iv; 2]) -> Option<f64> {
    let mut eta = 4.0 * f64::EPSILON * (1.0 + theta.abs());
    while eta < 0.5 {
        let (lo, hi) = (dir(theta - eta), dir(theta + eta));
        if cross2(lo, n).lo >= 0.0 && cross2(n, hi).lo >= 0.0 {
            // Rounding of θ ± η itself: the arc is that of the doubles θ − η and θ + η,
            // which the caller uses as such.
            return Some(eta);
        }
        eta *= 4.0;
    }
    None
}

fn point(e: &EdgeEnc, at: Iv) -> [Iv; 2] {
    let (a, b) = (e.a, e.b);
    [
        a[0].add(at.mul(b[0].sub(a[0]))),
        a[1].add(at.mul(b[1].sub(a[1]))),
    ]
}

/// An enclosure of the distance between two points given as enclosures.
fn distance(p: [Iv; 2], q: [Iv; 2]) -> Iv {
    p[0].sub(q[0]).sqr().add(p[1].sub(q[1]).sqr()).sqrt()
}

/// `max over x in X of x` rounded up, for sums of upper ends.
fn up_add(a: f64, b: f64) -> f64 {
    (a + b).next_up()
}

impl Certifier {
    /// Encloses the problem's data: usable edges (with their float torque maps), the float
    /// tree over them, the polygon, the centre (in the polygon's local frame, as the float
    /// search uses it), λ and the separation.
    pub(super) fn new(
        poly: &Polygon,
        edges: &[UEdge],
        tree: &Tree,
        center: [f64; 2],
        lambda: f64,
        separation: f64,
    ) -> Self {
        let ccw = poly.is_ccw();
        let lam = Iv::pt(lambda);
        let c = center.map(Iv::pt);
        let enc: Vec<EdgeEnc> = edges
            .iter()
            .map(|e| {
                let (a, b) = poly.edge(e.id);
                let d = [
                    Iv::pt(b[0]).sub(Iv::pt(a[0])),
                    Iv::pt(b[1]).sub(Iv::pt(a[1])),
                ];
                let len = d[0].sqr().add(d[1].sqr()).sqrt();
                let n = if ccw {
                    [d[1].neg().div(len), d[0].div(len)]
                } else {
                    [d[1].div(len), d[0].neg().div(len)]
                };
                let torque = |p: [Iv; 2]| {
                    p[0].sub(c[0])
                        .mul(n[1])
                        .sub(p[1].sub(c[1]).mul(n[0]))
                        .div(lam)
                };
                let o = poly.origin();
                let (a, b) = (
                    [local_iv(a[0], o[0]), local_iv(a[1], o[1])],
                    [local_iv(b[0], o[0]), local_iv(b[1], o[1])],
                );
                let t0 = torque(a);
                let t1 = torque(b);
                let mut ee = EdgeEnc {
                    n,
                    t0,
                    dt: t1.sub(t0),
                    at: [e.map.at_min, e.map.at_max],
                    range: Iv::pt(0.0),
                    delta: 0.0,
                    a,
                    b,
                };
                // τ at the usable ends, directly from the points (affine: no dependency loss).
                let [p, q] = ee.at.map(|at| torque(point(&ee, Iv::pt(at))));
                let (lo, hi) = (p.min(q), p.max(q));
                ee.range = lo.hull(hi);
                let dev = |x: Iv, r: f64| x.sub(Iv::pt(r)).abs().hi;
                ee.delta = dev(lo, e.range.min).max(dev(hi, e.range.max));
                ee
            })
            .collect();
        // The unwrapped directions, as the tree computes them (any values would do: each is
        // proven below to be its edge's true direction within η).
        let mut unwrapped: Vec<f64> = Vec::with_capacity(edges.len());
        for (j, e) in edges.iter().enumerate() {
            let a = e.map.alpha;
            if j == 0 {
                unwrapped.push(a);
            } else {
                let prev = unwrapped[j - 1];
                let mut d = (a - prev).rem_euclid(TAU);
                if d > PI {
                    d -= TAU;
                }
                unwrapped.push(prev + d);
            }
        }
        // Per edge: the proven angle interval in unwrapped coordinates (None: not proven).
        let ang: Vec<Option<(f64, f64)>> = unwrapped
            .iter()
            .zip(&enc)
            .map(|(&u, e)| angle_margin(u, e.n).map(|eta| (u - eta, u + eta)))
            .collect();
        let mut nodes: Vec<NodeEnc> = Vec::with_capacity(tree.nodes.len());
        for node in &tree.nodes {
            let (lo, hi) = (node.lo as usize, node.hi as usize);
            let run = &enc[lo..=hi];
            let tau = run.iter().fold(run[0].range, |t, e| t.hull(e.range));
            let ends = |e: &EdgeEnc| {
                let ab = [e.at[0], e.at[1]].map(|at| point(e, Iv::pt(at)));
                [ab[0][0].hull(ab[1][0]), ab[0][1].hull(ab[1][1])]
            };
            let bbox = run.iter().fold(ends(&run[0]), |b, e| {
                let x = ends(e);
                [b[0].hull(x[0]), b[1].hull(x[1])]
            });
            let (a0, a1, full) = if node.is_leaf() {
                // The wrapped angle, as the float leaf arc uses it.
                let al = edges[lo].map.alpha;
                match angle_margin(al, enc[lo].n) {
                    Some(eta) => (al - eta, al + eta, false),
                    None => (0.0, TAU, true),
                }
            } else if ang[lo..=hi].iter().all(Option::is_some) {
                let (mut a0, mut a1) = (f64::INFINITY, f64::NEG_INFINITY);
                for &(x, y) in ang[lo..=hi].iter().flatten() {
                    a0 = a0.min(x);
                    a1 = a1.max(y);
                }
                (a0, a1, a1 - a0 >= TAU - 1e-9)
            } else {
                (0.0, TAU, true)
            };
            let slack = 1e-12 * (1.0 + a0.abs() + a1.abs());
            let lemma = if full {
                Arc::new(0.0, 2.0 * TAU)
            } else {
                Arc::new(a0 - slack, (a1 - a0) + 2.0 * slack)
            };
            // The shear: the float node's b and c, with T′ over the proven angle intervals.
            let (shear, cc) = (node.shear, node.arc.start + 0.5 * node.arc.width);
            let (shear, sheared) = if shear != 0.0 && !full && !node.is_leaf() {
                let b = Iv::pt(shear);
                let s = (lo..=hi)
                    .map(|j| {
                        let (x, y) = ang[j].unwrap_or((0.0, 0.0));
                        let off = b.mul(Iv::new(x, y).sub(Iv::pt(cc)));
                        enc[j].range.sub(off)
                    })
                    .reduce(Iv::hull)
                    .unwrap_or(tau);
                (shear, s)
            } else {
                (0.0, tau)
            };
            nodes.push(NodeEnc {
                lo,
                leaf: node.is_leaf(),
                a0,
                a1,
                full,
                ea: dir(a0),
                eb: dir(a1),
                lemma,
                tau,
                shear,
                c: cc,
                sheared,
                bbox,
            });
        }
        Certifier {
            edges: enc,
            nodes,
            separation,
        }
    }

    /// The true τ of a leaf part (float interval widened by δ).
    fn leaf_tau(&self, edge: usize, iv: Interval) -> Iv {
        let d = Iv::pt(self.edges[edge].delta);
        Iv::new(Iv::pt(iv.min).sub(d).lo, Iv::pt(iv.max).add(d).hi)
    }

    /// (B1′) rigorously: `cos(g/2)` for the widest gap g the parts' proven arcs leave (each
    /// arc widened by a slack that absorbs the float sweep's rounding, so the gap used is below
    /// the true one), cos widened by two ulps; 0 when the gap is provably ≥ π.
    fn lemma1(&self, parts: &[Part; 4]) -> f64 {
        let arcs: [Arc; 4] = std::array::from_fn(|i| self.nodes[parts[i].node as usize].lemma);
        let v = arcs_force_bound(&arcs);
        if v <= 0.0 {
            // The float gap (of the widened arcs) is ≥ π, so the true one exceeds π.
            0.0
        } else if v >= 1.0 {
            1.0
        } else {
            Iv::approx(v).hi.min(1.0)
        }
    }

    /// An upper bound of `max over α ∈ [a0, a1] of u_x cos α + u_y sin α`.
    fn arc_support(&self, n: &NodeEnc, u: [f64; 3]) -> f64 {
        let (ux, uy) = (Iv::pt(u[0]), Iv::pt(u[1]));
        let r = ux.sqr().add(uy.sqr()).sqrt().hi;
        if n.full {
            return r;
        }
        let uv = [ux, uy];
        let w = n.a1 - n.a0;
        let outside = if w <= PI - 1e-6 {
            cross2(n.ea, uv).hi < 0.0 || cross2(uv, n.eb).hi < 0.0
        } else if (PI + 1e-6..TAU - 1e-6).contains(&w) {
            cross2(n.eb, uv).lo > 0.0 && cross2(uv, n.ea).lo > 0.0
        } else {
            false
        };
        if outside {
            let at = |e: [Iv; 2]| ux.mul(e[0]).add(uy.mul(e[1])).hi;
            at(n.ea).max(at(n.eb)).min(r)
        } else {
            r
        }
    }

    /// An upper bound of `u·w` over every true wrench of the run of node `k` (min of the plain
    /// and the sheared prism, as `Node::support`).
    fn node_support(&self, k: usize, u: [f64; 3]) -> f64 {
        let n = &self.nodes[k];
        let uz = Iv::pt(u[2]);
        let plain = up_add(self.arc_support(n, u), uz.mul(n.tau).hi);
        if n.shear == 0.0 {
            return plain;
        }
        let (ux, uy) = (Iv::pt(u[0]), Iv::pt(u[1]));
        let kk = uz.mul(Iv::pt(n.shear));
        let c = Iv::pt(n.c);
        let g = |e: [Iv; 2], a: f64| {
            ux.mul(e[0])
                .add(uy.mul(e[1]))
                .add(kk.mul(Iv::pt(a).sub(c)))
                .hi
        };
        let mut best = g(n.ea, n.a0).max(g(n.eb, n.a1));
        let t = uz.mul(n.sheared).hi;
        if up_add(best, t) >= plain {
            // The interior maxima can only raise `best`, and `up_add` is monotone: the answer
            // is `plain` whatever they are (the same value as computing them).
            return plain;
        }
        // Interior maxima: sin(α − φ) = k/r with cos(α − φ) ≥ 0, value √(r² − k²) + k(α − c).
        let r2 = ux.sqr().add(uy.sqr());
        let x2 = r2.sub(kk.sqr());
        if x2.hi >= 0.0 {
            let x = Iv::new(x2.lo.max(0.0), x2.hi).sqrt();
            let phi = Iv::approx(u[1].atan2(u[0]));
            let b_lo = if kk.lo >= 0.0 {
                kk.lo.atan2(x.hi)
            } else {
                kk.lo.atan2(x.lo)
            };
            let b_hi = if kk.hi >= 0.0 {
                kk.hi.atan2(x.lo)
            } else {
                kk.hi.atan2(x.hi)
            };
            let s = phi.add(Iv::new(Iv::approx(b_lo).lo, Iv::approx(b_hi).hi));
            // The stationary angles s + 2πm that may meet the arc.
            let m0 = ((n.a0 - s.hi) / TAU).floor() as i64 - 1;
            let m1 = ((n.a1 - s.lo) / TAU).ceil() as i64 + 1;
            for m in m0..=m1 {
                let sm = s.add(tau_iv().mul(Iv::pt(m as f64)));
                let (lo, hi) = (sm.lo.max(n.a0), sm.hi.min(n.a1));
                if lo <= hi {
                    let v = x.add(kk.mul(Iv::new(lo, hi).sub(c))).hi;
                    best = best.max(v);
                }
            }
        }
        up_add(best, t).min(plain)
    }

    /// (B2′) rigorously for the direction u: `max(0, max_i h_i(u)) / |u|`, rounded up.
    fn dir_bound(&self, parts: &[Part; 4], u: [f64; 3]) -> f64 {
        let uv = u.map(Iv::pt);
        let mut h = f64::NEG_INFINITY;
        for part in parts {
            let k = part.node as usize;
            let n = &self.nodes[k];
            let v = if n.leaf {
                let e = &self.edges[n.lo];
                let t = self.leaf_tau(n.lo, part.iv);
                uv[0]
                    .mul(e.n[0])
                    .add(uv[1].mul(e.n[1]))
                    .add(uv[2].mul(t))
                    .hi
            } else {
                self.node_support(k, u)
            };
            h = h.max(v);
        }
        if h.is_nan() {
            return 1.0;
        }
        if h <= 0.0 {
            return 0.0;
        }
        let len = uv[0].sqr().add(uv[1].sqr()).add(uv[2].sqr()).sqrt();
        if len.lo <= 0.0 {
            return 1.0;
        }
        (h / len.lo).next_up()
    }

    /// The rigorous bound of the box for the certificate `cert` its float bound used:
    /// an upper bound of Q over every true placement of the box, as a real number.
    pub(super) fn bound(&self, parts: &[Part; 4], cert: Cert) -> f64 {
        let l1 = self.lemma1(parts);
        match cert {
            Cert::Lemma1 => l1,
            Cert::Dir(u) => l1.min(self.dir_bound(parts, u)),
        }
    }

    /// (B3) rigorously: whether the relaxation at level `t`, with the LP multipliers `duals`
    /// (one set per orientation σ = +1, −1), proves that no true placement of the all-leaf box
    /// has Q ≥ t. For weights y ≥ 0, `max over the box of Σ y_F f_F(τ) < 0` means some
    /// `f_F(τ) < 0` at every τ, where `f_F = σ β_F − t e_F·n_F / |e_F|` is ≥ 0 wherever
    /// `Q ≥ t` with orientation σ (`|n| ≥ e·n/|e|`, Cauchy–Schwarz, any nonzero e).
    ///
    /// With separation cuts (S1; multipliers `duals[σ][4..4 + cuts.len()]`): each cut `g_k`
    /// whose validity [`Self::cut_proven`] proves (`g_k(τ) < 0` only at placements closer than
    /// s) enters the sum with its multiplier; then the sum < 0 means some `f_F(τ) < 0` or some
    /// `g_k(τ) < 0` at every τ, so no *separated* placement has Q ≥ t. An unproven cut is left
    /// out (its multiplier taken as 0), which can only make the proof fail, never wrong.
    pub(super) fn relaxation_empty(
        &self,
        parts: &[Part; 4],
        t: f64,
        duals: &[[f64; MAX_ROWS]; 2],
        cuts: &[Cut],
    ) -> bool {
        let es: [usize; 4] = std::array::from_fn(|i| self.nodes[parts[i].node as usize].lo);
        let f: [[Iv; 2]; 4] = es.map(|e| self.edges[e].n);
        let tb: [Iv; 4] = std::array::from_fn(|i| self.leaf_tau(es[i], parts[i].iv));
        let zero = Iv::pt(0.0);
        let mut det = [[zero; 4]; 4];
        let mut nx = [[zero; 4]; 4];
        let mut ny = [[zero; 4]; 4];
        let mut nz = [zero; 4];
        for d in 0..4 {
            let o: Vec<usize> = (0..4).filter(|&k| k != d).collect();
            let (a, b, c) = (o[0], o[1], o[2]);
            let sg = |x: Iv| if d % 2 == 0 { x } else { x.neg() };
            det[d][a] = sg(cross2(f[b], f[c]));
            det[d][b] = sg(cross2(f[c], f[a]));
            det[d][c] = sg(cross2(f[a], f[b]));
            let (dbx, dby) = (f[b][0].sub(f[a][0]), f[b][1].sub(f[a][1]));
            let (dcx, dcy) = (f[c][0].sub(f[a][0]), f[c][1].sub(f[a][1]));
            nx[d][c] = nx[d][c].add(dby);
            nx[d][a] = nx[d][a].sub(dby);
            nx[d][b] = nx[d][b].sub(dcy);
            nx[d][a] = nx[d][a].add(dcy);
            ny[d][b] = ny[d][b].add(dcx);
            ny[d][a] = ny[d][a].sub(dcx);
            ny[d][c] = ny[d][c].sub(dbx);
            ny[d][a] = ny[d][a].add(dbx);
            nz[d] = dbx.mul(dcy).sub(dby.mul(dcx));
        }
        let mid = |x: Iv| 0.5 * x.lo + 0.5 * x.hi;
        let centre: [f64; 4] = tb.map(mid);
        let tt = Iv::pt(t);
        let nonneg = |v: f64| if v.is_finite() { v.max(0.0) } else { 0.0 };
        // Which cuts are proven valid (evaluated once, only when some multiplier uses them).
        let used: Vec<bool> = (0..cuts.len().min(MAX_ROWS - 4))
            .map(|k| {
                duals.iter().any(|y| nonneg(y[4 + k]) > 0.0) && self.cut_proven(parts, &cuts[k])
            })
            .collect();
        [1.0, -1.0].iter().zip(duals).all(|(&sigma, yall)| {
            let y: [f64; 4] = std::array::from_fn(|f| nonneg(yall[f]));
            if y.iter().all(|&v| v == 0.0) {
                return false;
            }
            let sig = Iv::pt(sigma);
            let mut coef = [zero; 4];
            let mut cst = zero;
            for face in 0..4 {
                // e: the face normal at the box centre, from the midpoints (any e ≠ 0).
                let dotc = |row: &[Iv; 4]| (0..4).map(|k| mid(row[k]) * centre[k]).sum::<f64>();
                let e = [dotc(&nx[face]), dotc(&ny[face]), mid(nz[face])];
                let ev = e.map(Iv::pt);
                let elen = ev[0].sqr().add(ev[1].sqr()).add(ev[2].sqr()).sqrt();
                if elen.lo <= 0.0 {
                    return false;
                }
                let te = tt.div(elen);
                let yf = Iv::pt(y[face]);
                for k in 0..4 {
                    let g = sig
                        .mul(det[face][k])
                        .sub(te.mul(ev[0].mul(nx[face][k]).add(ev[1].mul(ny[face][k]))));
                    coef[k] = coef[k].add(yf.mul(g));
                }
                cst = cst.add(yf.mul(te.mul(ev[2].mul(nz[face])).neg()));
            }
            for (k, cut) in cuts.iter().enumerate().take(used.len()) {
                let mu = nonneg(yall[4 + k]);
                if used[k] && mu > 0.0 {
                    let m = Iv::pt(mu);
                    coef[cut.i] = coef[cut.i].add(m.mul(Iv::pt(cut.c[0])));
                    coef[cut.j] = coef[cut.j].add(m.mul(Iv::pt(cut.c[1])));
                    cst = cst.add(m.mul(Iv::pt(cut.c0)));
                }
            }
            let mut top = cst.hi;
            for k in 0..4 {
                top = up_add(top, coef[k].mul(tb[k]).hi);
            }
            top < 0.0
        })
    }

    /// Whether the separation cut (S1) is valid on the all-leaf box: every true placement of
    /// the box with `g(τ) = c[0] τ_i + c[1] τ_j + c0 < 0` has its contacts i and j closer than
    /// s. The placements with contacts closer than s are convex in `(τ_i, τ_j)` (the contact
    /// points are affine in the true torques), and the part of the rectangle of true torques
    /// (the float intervals widened by δ) where `g ≤ 0` is a convex polygon whose vertices are
    /// corners with `g ≤ 0` or crossings of the line `g = 0` with an edge; every such vertex
    /// lies in the hull of the points checked here (the corners where g may be ≤ 0, and the
    /// ends of each edge's enclosure of its crossing), so if every checked point is provably
    /// closer than s, so is the whole polygon.
    pub(super) fn cut_proven(&self, parts: &[Part; 4], cut: &Cut) -> bool {
        let (i, j) = (cut.i, cut.j);
        let (ni, nj) = (
            &self.nodes[parts[i].node as usize],
            &self.nodes[parts[j].node as usize],
        );
        if !ni.leaf || !nj.leaf || i == j || cut.c == [0.0, 0.0] {
            return false;
        }
        let (ei, ej) = (&self.edges[ni.lo], &self.edges[nj.lo]);
        let (x, y) = (
            self.leaf_tau(ni.lo, parts[i].iv),
            self.leaf_tau(nj.lo, parts[j].iv),
        );
        let (cx, cy, c0) = (Iv::pt(cut.c[0]), Iv::pt(cut.c[1]), Iv::pt(cut.c0));
        let g = |px: f64, py: f64| c0.add(cx.mul(Iv::pt(px))).add(cy.mul(Iv::pt(py)));
        // The true contact point at true torque τ: at = (τ − t0)/dt, affine in τ.
        let contact = |e: &EdgeEnc, tau: f64| point(e, Iv::pt(tau).sub(e.t0).div(e.dt));
        let close =
            |px: f64, py: f64| distance(contact(ei, px), contact(ej, py)).hi < self.separation;
        let mut pts: Vec<[f64; 2]> = Vec::with_capacity(12);
        for px in [x.lo, x.hi] {
            for py in [y.lo, y.hi] {
                let lo = g(px, py).lo;
                if lo.is_nan() || lo <= 0.0 {
                    pts.push([px, py]);
                }
            }
        }
        // Crossings of g = 0 with the edges τ_i = px (solved for τ_j) and τ_j = py.
        if cut.c[1] != 0.0 {
            for px in [x.lo, x.hi] {
                let yy = c0.add(cx.mul(Iv::pt(px))).neg().div(cy);
                if !(yy.hi < y.lo || yy.lo > y.hi) {
                    pts.push([px, yy.lo.max(y.lo)]);
                    pts.push([px, yy.hi.min(y.hi)]);
                }
            }
        }
        if cut.c[0] != 0.0 {
            for py in [y.lo, y.hi] {
                let xx = c0.add(cy.mul(Iv::pt(py))).neg().div(cx);
                if !(xx.hi < x.lo || xx.lo > x.hi) {
                    pts.push([xx.lo.max(x.lo), py]);
                    pts.push([xx.hi.min(x.hi), py]);
                }
            }
        }
        pts.iter()
            .all(|p| p[0].is_finite() && p[1].is_finite() && close(p[0], p[1]))
    }

    /// Enclosures of the extreme points of a convex set holding the part's true contact
    /// points: a single edge's segment ends (two boxes), or a run's bounding box's corners.
    fn part_points(&self, p: &Part) -> ([[Iv; 2]; 4], usize) {
        let n = &self.nodes[p.node as usize];
        let corners = |b: [Iv; 2]| {
            let c = |x: f64, y: f64| [Iv::pt(x), Iv::pt(y)];
            (
                [
                    c(b[0].lo, b[1].lo),
                    c(b[0].hi, b[1].lo),
                    c(b[0].lo, b[1].hi),
                    c(b[0].hi, b[1].hi),
                ],
                4,
            )
        };
        if !n.leaf {
            return corners(n.bbox);
        }
        let e = &self.edges[n.lo];
        let t = self.leaf_tau(n.lo, p.iv);
        let at = t.sub(e.t0).div(e.dt);
        let at = Iv::new(at.lo.max(e.at[0]), at.hi.min(e.at[1]));
        if at.lo > at.hi || at.lo.is_nan() {
            return corners(n.bbox);
        }
        let (a, b) = (point(e, Iv::pt(at.lo)), point(e, Iv::pt(at.hi)));
        ([a, b, a, b], 2)
    }

    /// Whether some pair of the box's parts is provably closer than the separation at every
    /// true placement: distance is convex, so its maximum over two convex sets is at a pair of
    /// their extreme points; over two point enclosures it is at most the corner-to-corner
    /// extent, rounded up. Below s for some pair: no true placement of the box is feasible.
    pub(super) fn inseparable(&self, parts: &[Part; 4]) -> bool {
        let b: [([[Iv; 2]; 4], usize); 4] = std::array::from_fn(|i| self.part_points(&parts[i]));
        let far = |p: Iv, q: Iv| {
            (p.hi - q.lo)
                .next_up()
                .max((q.hi - p.lo).next_up())
                .max(0.0)
        };
        (0..4).any(|i| {
            (i + 1..4).any(|j| {
                let mut d2 = 0.0f64;
                for p in &b[i].0[..b[i].1] {
                    for q in &b[j].0[..b[j].1] {
                        let dx = Iv::pt(far(p[0], q[0]));
                        let dy = Iv::pt(far(p[1], q[1]));
                        d2 = d2.max(dx.sqr().add(dy.sqr()).hi);
                    }
                }
                Iv::pt(d2).sqrt().hi < self.separation
            })
        })
    }

    /// A proven lower bound on the true Q over every placement with finger i anywhere on the
    /// segment of fractions `at[i]` (either order) of usable edge `set[i]` (the regions of
    /// `--regions`, their reported fractions read as exact). The true torques of a segment lie
    /// in `T_i = t0 + [at_lo, at_hi]·dt` (outward rounded); by (B4) Q's minimum over the
    /// product of the `T_i`, which contains the regions' true torques, is at its all-lower or
    /// all-upper corner, for the true normals; [`quality4`] bounds each corner from below for
    /// every normal in the edges' enclosures.
    pub(super) fn region_min_quality(&self, set: &[usize; 4], at: &[[f64; 2]; 4]) -> f64 {
        let t: [Iv; 4] = std::array::from_fn(|i| {
            let e = &self.edges[set[i]];
            let (a, b) = (at[i][0].min(at[i][1]), at[i][0].max(at[i][1]));
            e.t0.add(Iv::new(a, b).mul(e.dt))
        });
        let corner = |upper: bool| {
            let w: [V; 4] = std::array::from_fn(|i| {
                let e = &self.edges[set[i]];
                let tau = if upper { t[i].hi } else { t[i].lo };
                [e.n[0], e.n[1], Iv::pt(tau)]
            });
            quality4(&w)[0]
        };
        corner(false).min(corner(true))
    }

    /// Whether the placement with contacts at the fractions `at` of usable edges `set` (read
    /// as exact) provably keeps the constraints: every `at` inside its edge's usable fractions
    /// (the margin, as computed), and every two contact points at least the separation apart
    /// (the lower end of the interval distance between their enclosures is ≥ s).
    pub(super) fn feasible(&self, set: &[usize; 4], at: &[f64; 4]) -> bool {
        let inside = (0..4).all(|i| {
            let r = self.edges[set[i]].at;
            r[0].min(r[1]) <= at[i] && at[i] <= r[0].max(r[1])
        });
        if !inside {
            return false;
        }
        if self.separation <= 0.0 {
            return true;
        }
        let p: [[Iv; 2]; 4] = std::array::from_fn(|i| point(&self.edges[set[i]], Iv::pt(at[i])));
        (0..4).all(|i| (i + 1..4).all(|j| distance(p[i], p[j]).lo >= self.separation))
    }

    /// An enclosure `[q_lo, q_hi]` of the true Q of the placement with contacts at the
    /// fractions `at` of usable edges `set` (the reported grasp, read as exact).
    pub(super) fn quality(&self, set: &[usize; 4], at: &[f64; 4]) -> [f64; 2] {
        let w: [V; 4] = std::array::from_fn(|i| {
            let e = &self.edges[set[i]];
            let t = e.t0.add(Iv::pt(at[i]).mul(e.dt));
            [e.n[0], e.n[1], t]
        });
        quality4(&w)
    }
}

#[cfg(test)]
mod tests {
    use super::super::*;
    use crate::testing::Rng;

    /// A random star-shaped polygon of `n` vertices (convex or not), scaled by `scale` (drawn
    /// again when the draw is not simple, e.g. an angular gap wider than π).
    fn star(s: &mut Rng, n: usize, scale: f64) -> Polygon {
        loop {
            let mut ang: Vec<f64> = (0..n).map(|_| s.unit() * std::f64::consts::TAU).collect();
            ang.sort_by(f64::total_cmp);
            let v: Vec<[f64; 2]> = ang
                .iter()
                .map(|&a| {
                    let r = scale * (0.5 + s.unit());
                    [r * a.cos(), r * a.sin()]
                })
                .collect();
            if let Ok(p) = Polygon::new(v) {
                return p;
            }
        }
    }

    fn problem(polygon: Polygon, margin: f64, separation: f64) -> SynthProblem {
        let lambda = polygon.diameter_scale();
        SynthProblem {
            polygon,
            lambda,
            center: None,
            margin,
            separation,
            corner_angle: 20f64.to_radians(),
        }
    }

    fn audited(p: &SynthProblem, knobs: Knobs) -> (SynthResult, Audit) {
        search_with(p, &SynthOptions::default(), &HashSet::new(), knobs).expect("valid")
    }

    /// On every box of seeded random searches (with and without margin and separation), the
    /// rigorous bound of the box's certificate is ≥ its float bound; the result is certified,
    /// its enclosure contains the float Q, and the rigorous upper bound is ≥ the float one.
    #[test]
    fn rigorous_bound_is_never_below_the_float_bound() {
        let mut s = Rng::new(2024);
        let n = if cfg!(debug_assertions) { 6 } else { 30 };
        let mut boxes = 0;
        for k in 0..n {
            let poly = star(&mut s, 3 + k % 6, 1.0);
            let d = poly.diameter_scale();
            let (m, sep) = if k % 2 == 0 {
                (0.0, 0.0)
            } else {
                (0.02 * d, 0.1 * d)
            };
            let p = problem(poly, m, sep);
            let (r, a) = audited(
                &p,
                Knobs {
                    audit: true,
                    ..Knobs::default()
                },
            );
            assert!(a.boxes > 0);
            assert!(
                a.worst >= 0.0,
                "instance {k}: rigorous below float by {}",
                -a.worst
            );
            boxes += a.boxes;
            let [lo, hi] = r.q_enclosure;
            if r.force_closure {
                assert!(lo <= r.quality && r.quality <= hi, "{k}: {r:?}");
                assert!(hi - lo < 1e-12, "{k}: [{lo}, {hi}]");
            }
            assert!(r.upper_bound >= r.float_upper_bound, "{k}: {r:?}");
            assert!(r.upper_bound >= hi);
            assert!(r.certified, "instance {k} not certified: {r:?}");
        }
        assert!(boxes > 100 * n, "{boxes}");
    }

    /// The separation cuts (S1) are valid and proven: on random boxes of four single edges of
    /// random polygons (margin 2 %, separations of 5–35 % of the size), no sampled placement
    /// that keeps the separation violates a cut; wherever a cut the rigorous pass proves is
    /// violated, the two contacts are closer than s; and the proof succeeds on most cuts.
    #[test]
    fn separation_cuts_are_valid_and_proven() {
        let mut s = Rng::new(77);
        let polys = if cfg!(debug_assertions) { 12 } else { 40 };
        let (mut seen, mut proven, mut kept, mut cut_off) = (0usize, 0usize, 0usize, 0usize);
        for k in 0..polys {
            let poly = star(&mut s, 3 + k % 5, 1.0);
            let d = poly.diameter_scale();
            let sep = (0.05 + 0.3 * s.unit()) * d;
            let p = problem(poly, 0.02 * d, sep);
            let (edges, _) = usable_edges(&p);
            let alphas: Vec<f64> = edges.iter().map(|e| e.map.alpha).collect();
            let ranges: Vec<Interval> = edges.iter().map(|e| e.range).collect();
            let tree = Tree::new(&alphas, &ranges);
            let cert = Certifier::new(&p.polygon, &edges, &tree, p.local_center(), p.lambda, sep);
            let leaf: Vec<u32> = (0..edges.len())
                .map(|e| {
                    let k = tree
                        .nodes
                        .iter()
                        .position(|n| n.is_leaf() && n.lo as usize == e);
                    k.expect("a leaf per usable edge") as u32
                })
                .collect();
            for _ in 0..100 {
                let set: [usize; 4] = std::array::from_fn(|_| s.below(edges.len()));
                let iv: [Interval; 4] = std::array::from_fn(|i| {
                    let r = edges[set[i]].range;
                    let a = r.min + s.unit() * r.len();
                    let w = r.len() * 0.5 * s.unit();
                    Interval::new(a, (a + w).min(r.max))
                });
                let parts: [Part; 4] = std::array::from_fn(|i| Part {
                    node: leaf[set[i]],
                    iv: iv[i],
                });
                let (cuts, n) = sep::separation_cuts(&edges, &set, &iv, sep);
                for cut in &cuts[..n] {
                    seen += 1;
                    let ok = cert.cut_proven(&parts, cut);
                    proven += ok as usize;
                    let (ei, ej) = (&edges[set[cut.i]], &edges[set[cut.j]]);
                    let (x, y) = (iv[cut.i], iv[cut.j]);
                    for _ in 0..200 {
                        let (ti, tj) = (x.min + s.unit() * x.len(), y.min + s.unit() * y.len());
                        let g = cut.c[0] * ti + cut.c[1] * tj + cut.c0;
                        let (a, b) = (ei.point(ti), ej.point(tj));
                        let dist = (a[0] - b[0]).hypot(a[1] - b[1]);
                        if dist >= sep {
                            kept += 1;
                            assert!(g >= -1e-12, "a separated placement violates {cut:?}: {g}");
                        }
                        if ok && g < 0.0 {
                            cut_off += 1;
                            assert!(
                                dist < sep * (1.0 + 1e-12),
                                "{cut:?} cuts off {dist} ≥ {sep}"
                            );
                        }
                    }
                }
            }
        }
        assert!(
            seen > 50 && kept > 1000 && cut_off > 1000,
            "{seen} {kept} {cut_off}"
        );
        assert!(
            proven * 10 >= seen * 9,
            "only {proven} of {seen} cuts proven"
        );
    }

    /// If the float search pruned wrongly (its bounds scaled down by half), the certificate
    /// does not claim it: the rigorous re-evaluation of the dropped boxes' bounds (from their
    /// certificates, not the faulty values) stays above the true optimum of the square
    /// (1/(2√2)) and far above the grasp, so it is not certified.
    #[test]
    fn a_wrong_float_pruning_is_not_certified() {
        let poly =
            Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).expect("square");
        let mut p = problem(poly, 0.0, 0.0);
        p.lambda = 1.0;
        let opt = 0.125f64.sqrt();
        let honest = audited(&p, Knobs::default()).0;
        assert!(honest.certified && (honest.quality - opt).abs() < 1e-9);
        let (r, _) = audited(
            &p,
            Knobs {
                bound_scale: 0.5,
                ..Knobs::default()
            },
        );
        // The float search believes it is done (the old, float-only certificate would claim
        // it) ...
        assert!(r.float_upper_bound - r.quality <= 1e-9, "{r:?}");
        // ... but the bounds it pruned with were wrong, and the rigorous ones say so.
        assert!(r.upper_bound >= opt - 1e-12, "{r:?}");
        assert!(r.upper_bound - r.quality > 1e-3, "{r:?}");
        assert!(!r.certified, "{r:?}");
    }

    /// Certified at every scale: a random polygon drawn in units ×1e-6 and ×1e6 (λ and the
    /// constraints scaled with it) is certified with the same optimum.
    #[test]
    fn certified_at_every_scale() {
        let mut s = Rng::new(7);
        for k in 0..3 {
            let seed_poly = star(&mut s, 4 + k, 1.0);
            let mut qs = Vec::new();
            for scale in [1.0, 1e-6, 1e6] {
                let v: Vec<[f64; 2]> = seed_poly
                    .vertices()
                    .iter()
                    .map(|p| [p[0] * scale, p[1] * scale])
                    .collect();
                let poly = Polygon::new(v).expect("scaled");
                let d = poly.diameter_scale();
                for (m, sep) in [(0.0, 0.0), (0.02 * d, 0.1 * d)] {
                    let r = audited(&problem(poly.clone(), m, sep), Knobs::default()).0;
                    assert!(r.certified, "scale {scale}: {r:?}");
                    qs.push((sep > 0.0, r.quality));
                }
            }
            for w in [false, true] {
                let q: Vec<f64> = qs.iter().filter(|x| x.0 == w).map(|x| x.1).collect();
                assert!(q.iter().all(|x| (x - q[0]).abs() < 2e-9), "{q:?}");
            }
        }
    }
}
