//! The hierarchy over the edge sequence (docs/synthesis.md, "The hierarchy"): a balanced binary
//! tree whose nodes are runs of consecutive usable edges, each with an arc of the unit circle
//! that contains its edges' force directions and the interval of their torques, so that a
//! search box can hold a whole run of edges per finger and be bounded at once.
//!
//! | docs/synthesis.md | code |
//! |---|---|
//! | the arc A of a run (unwrapped angles) | [`Arc`] |
//! | `h_A(u_x, u_y) = max over α ∈ A of u·(cos α, sin α)` | [`Arc::support`] |
//! | the run's torque interval T | [`Node::tau`] |

use crate::interval::Interval;
use std::f64::consts::{PI, TAU};

/// An arc of the unit circle from angle `start` counter-clockwise over `width` radians (a full
/// circle when `width ≥ 2π`), with its end points precomputed.
#[derive(Debug, Clone, Copy)]
pub(super) struct Arc {
    /// The unwrapped start angle.
    pub start: f64,
    /// The width (≥ 0).
    pub width: f64,
    pub a: [f64; 2],
    pub b: [f64; 2],
    /// The unit vector at the arc's middle.
    pub mid: [f64; 2],
    /// `start.rem_euclid(2π)`, the start in [0, 2π) ([`arcs_force_bound`]).
    pub start_mod: f64,
}

impl Arc {
    pub fn new(start: f64, width: f64) -> Self {
        let end = start + width;
        let m = start + 0.5 * width;
        Arc {
            start,
            width,
            a: [start.cos(), start.sin()],
            b: [end.cos(), end.sin()],
            mid: [m.cos(), m.sin()],
            start_mod: start.rem_euclid(TAU),
        }
    }

    /// `max over α in the arc of u_x cos α + u_y sin α`: `|u|` when the direction of u lies in
    /// the arc, otherwise the larger value at the two ends (the function `cos(α − φ)` has a
    /// single maximum on the circle, at α = φ, and decreases away from it).
    ///
    /// The membership test is by the signs of two cross products; near the arc's ends its
    /// rounding can only answer "inside" for a direction just outside (returning `|u|`, an upper
    /// bound still) or "outside" for one just inside, where the end values are within rounding
    /// of `|u|` (the cosine is flat at its maximum).
    #[inline]
    pub fn support(&self, ux: f64, uy: f64) -> f64 {
        if self.width == 0.0 {
            return self.a[0] * ux + self.a[1] * uy;
        }
        self.support_with_norm(ux, uy, (ux * ux + uy * uy).sqrt())
    }

    /// [`Arc::support`] given `norm = (ux² + uy²).sqrt()` (computed once by the caller).
    #[inline]
    pub fn support_with_norm(&self, ux: f64, uy: f64, norm: f64) -> f64 {
        let at_a = self.a[0] * ux + self.a[1] * uy;
        if self.width == 0.0 {
            return at_a;
        }
        if self.contains([ux, uy]) {
            norm
        } else {
            at_a.max(self.b[0] * ux + self.b[1] * uy)
        }
    }

    /// Whether the direction of the nonzero vector `u` lies in the arc (of nonzero width), by
    /// the signs of two cross products (see [`Arc::support`] for their rounding).
    #[inline]
    pub fn contains(&self, u: [f64; 2]) -> bool {
        if self.width >= TAU {
            true
        } else if self.width <= PI {
            cross2(self.a, u) >= 0.0 && cross2(u, self.b) >= 0.0
        } else {
            // The complement, from b to a, is narrower than π.
            !(cross2(self.b, u) > 0.0 && cross2(u, self.a) > 0.0)
        }
    }
}

#[inline]
fn cross2(p: [f64; 2], q: [f64; 2]) -> f64 {
    p[0] * q[1] - p[1] * q[0]
}

/// A run `lo..=hi` of consecutive usable edges.
#[derive(Debug, Clone, Copy)]
pub(super) struct Node {
    pub lo: u32,
    pub hi: u32,
    /// Children (both or none).
    pub kids: Option<(u32, u32)>,
    /// Contains the force direction of every edge of the run.
    pub arc: Arc,
    /// Contains every torque the run's usable parts produce.
    pub tau: Interval,
    /// The shear b: every wrench of the run is `(cos α, sin α, τ' + b (α − c))` with α in the
    /// arc (unwrapped), c the arc's middle and τ' in [`Node::sheared`].
    pub shear: f64,
    /// The range of `τ' = τ − b (α − c)` over the run's segment ends.
    pub sheared: Interval,
    /// c, the arc's middle `start + width/2` (unwrapped).
    pub centre: f64,
    /// `start − c` and `start + width − c`: the arc's ends relative to c.
    pub end_offsets: [f64; 2],
    /// Two sample wrenches of the run (its first and last edges at their middles), from which
    /// the bound takes candidate directions.
    pub samples: [[f64; 3]; 2],
}

impl Node {
    /// The exact support function of the sheared prism
    /// `{(cos α, sin α, τ' + b (α − c)) : α ∈ arc, τ' ∈ sheared}`, which contains every wrench
    /// of the run: `max over α of [r cos(α − φ) + u_z b (α − c)] + max(u_z τ'_lo, u_z τ'_hi)`,
    /// where the maximum over the arc is at an end or where `sin(α − φ) = u_z b / r` with
    /// `cos(α − φ) > 0` (the function's local maxima).
    pub fn support(&self, u: [f64; 3]) -> f64 {
        let r2 = u[0] * u[0] + u[1] * u[1];
        let r = r2.sqrt();
        // The plain prism arc × tau contains the run too: the smaller support is still a bound.
        let plain = self.arc.support_with_norm(u[0], u[1], r)
            + (u[2] * self.tau.min).max(u[2] * self.tau.max);
        if self.shear == 0.0 {
            return plain;
        }
        let t = (u[2] * self.sheared.min).max(u[2] * self.sheared.max);
        // (A shear is only set on arcs narrower than π.)
        let k = u[2] * self.shear;
        let (ea, eb) = (self.arc.a, self.arc.b);
        let ends = (u[0] * ea[0] + u[1] * ea[1] + k * self.end_offsets[0])
            .max(u[0] * eb[0] + u[1] * eb[1] + k * self.end_offsets[1]);
        if ends + t >= plain {
            // The stationary value can only raise the maximum over the arc, and rounding is
            // monotone: the answer is `plain` whatever it is.
            return plain;
        }
        let mut best = ends;
        if let Some((v, ..)) = self.stationary(u, r2, r, k) {
            best = best.max(v);
        }
        (best + t).min(plain)
    }

    /// The interior maximum of the sheared prism's arc term `r cos(α − φ) + k (α − c)` (k =
    /// u_z b, r = |u_xy|, `r2 = r²`): at the direction d = u_xy/r turned by β, sin β = k/r,
    /// cos β > 0, when d lies in the arc (an arc narrower than π, where shears are set).
    /// Returns the value there `r cos β + k (α_d − c)`, d, and `α_d − c`.
    #[inline]
    fn stationary(&self, u: [f64; 3], r2: f64, r: f64, k: f64) -> Option<(f64, [f64; 2], f64)> {
        if r2 <= k * k {
            return None;
        }
        let (ea, eb) = (self.arc.a, self.arc.b);
        let (sb, cb) = (k / r, (r2 - k * k).sqrt() / r);
        let d = [(cb * u[0] - sb * u[1]) / r, (sb * u[0] + cb * u[1]) / r];
        if cross2(ea, d) >= 0.0 && cross2(d, eb) >= 0.0 {
            let off = cross2(ea, d).atan2(ea[0] * d[0] + ea[1] * d[1]);
            let o = self.arc.start + off - self.centre;
            Some((r * cb + k * o, d, o))
        } else {
            None
        }
    }
}

impl Node {
    /// A point where [`Node::support`] is attained: the maximiser of `u·w` over whichever of
    /// the two prisms gives the smaller support (a point of that prism, not necessarily a
    /// wrench of the run). Only used to choose directions (docs/synthesis.md, (B2′), "the
    /// support-point step"); it proves nothing.
    pub fn support_point(&self, u: [f64; 3]) -> [f64; 3] {
        let r2 = u[0] * u[0] + u[1] * u[1];
        let r = r2.sqrt();
        let (ea, eb) = (self.arc.a, self.arc.b);
        // Plain prism.
        let at_a = ea[0] * u[0] + ea[1] * u[1];
        let at_b = eb[0] * u[0] + eb[1] * u[1];
        let tp = if u[2] >= 0.0 {
            self.tau.max
        } else {
            self.tau.min
        };
        let inside = r > 0.0 && self.arc.width > 0.0 && self.arc.contains([u[0], u[1]]);
        let (pxy, pv) = if inside {
            ([u[0] / r, u[1] / r], r)
        } else if at_a >= at_b {
            (ea, at_a)
        } else {
            (eb, at_b)
        };
        let plain = pv + u[2] * tp;
        let plain_pt = [pxy[0], pxy[1], tp];
        if self.shear == 0.0 {
            return plain_pt;
        }
        let ts = if u[2] >= 0.0 {
            self.sheared.max
        } else {
            self.sheared.min
        };
        let k = u[2] * self.shear;
        let va = at_a + k * self.end_offsets[0];
        let vb = at_b + k * self.end_offsets[1];
        let (mut bv, mut bxy, mut boff) = if va >= vb {
            (va, ea, self.end_offsets[0])
        } else {
            (vb, eb, self.end_offsets[1])
        };
        if let Some((v, d, o)) = self.stationary(u, r2, r, k)
            && v > bv
        {
            (bv, bxy, boff) = (v, d, o);
        }
        if bv + u[2] * ts < plain {
            [bxy[0], bxy[1], ts + self.shear * boff]
        } else {
            plain_pt
        }
    }
}

impl Node {
    /// One edge.
    pub fn is_leaf(&self) -> bool {
        self.lo == self.hi
    }
}

/// The tree over `m` usable edges: node 0 is the root (all edges); a node of more than one edge
/// has two children splitting its run in the middle. `2m − 1` nodes.
pub(super) struct Tree {
    pub nodes: Vec<Node>,
}

impl Tree {
    /// `alphas[j]`, `ranges[j]`: force direction and torque range of usable edge j (in boundary
    /// order).
    pub fn new(alphas: &[f64], ranges: &[Interval]) -> Self {
        let m = alphas.len();
        // Unwrapped directions: each step is the turn in (−π, π] between consecutive edges, so
        // that every unwrapped angle is its edge's direction modulo 2π (all an arc needs).
        let mut unwrapped = Vec::with_capacity(m);
        for (j, &a) in alphas.iter().enumerate() {
            if j == 0 {
                unwrapped.push(a);
            } else {
                let prev: f64 = unwrapped[j - 1];
                let mut d = (a - prev).rem_euclid(TAU);
                if d > PI {
                    d -= TAU;
                }
                unwrapped.push(prev + d);
            }
        }
        let mut tree = Tree {
            nodes: Vec::with_capacity(2 * m),
        };
        if m > 0 {
            tree.build(0, m - 1, alphas, &unwrapped, ranges);
        }
        tree
    }

    fn build(
        &mut self,
        lo: usize,
        hi: usize,
        alphas: &[f64],
        unwrapped: &[f64],
        ranges: &[Interval],
    ) -> u32 {
        let id = self.nodes.len();
        if lo == hi {
            self.nodes.push(Node {
                lo: lo as u32,
                hi: hi as u32,
                kids: None,
                arc: Arc::new(alphas[lo], 0.0),
                tau: ranges[lo],
                shear: 0.0,
                sheared: ranges[lo],
                centre: alphas[lo],
                end_offsets: [0.0; 2],
                samples: [[0.0; 3]; 2],
            });
            return id as u32;
        }
        // Placeholder, filled after the children.
        self.nodes.push(Node {
            lo: lo as u32,
            hi: hi as u32,
            kids: None,
            arc: Arc::new(0.0, 0.0),
            tau: ranges[lo],
            shear: 0.0,
            sheared: ranges[lo],
            centre: 0.0,
            end_offsets: [0.0; 2],
            samples: [[0.0; 3]; 2],
        });
        let mid = lo + (hi - lo) / 2;
        let l = self.build(lo, mid, alphas, unwrapped, ranges);
        let r = self.build(mid + 1, hi, alphas, unwrapped, ranges);
        let (mut umin, mut umax) = (f64::INFINITY, f64::NEG_INFINITY);
        for &u in &unwrapped[lo..=hi] {
            umin = umin.min(u);
            umax = umax.max(u);
        }
        let (tl, tr) = (self.nodes[l as usize].tau, self.nodes[r as usize].tau);
        // The shear: the secant slope of τ against the unwrapped direction from the run's
        // first edge to its last (any slope is valid; this one follows a curve's wrenches).
        let du = unwrapped[hi] - unwrapped[lo];
        let mid_tau = |j: usize| 0.5 * (ranges[j].min + ranges[j].max);
        let shear = if du.abs() > 1e-9 && umax - umin < PI {
            (mid_tau(hi) - mid_tau(lo)) / du
        } else {
            0.0
        };
        let c = 0.5 * (umin + umax);
        let (mut smin, mut smax) = (f64::INFINITY, f64::NEG_INFINITY);
        for j in lo..=hi {
            let off = shear * (unwrapped[j] - c);
            smin = smin.min(ranges[j].min - off);
            smax = smax.max(ranges[j].max - off);
        }
        let node = &mut self.nodes[id];
        node.kids = Some((l, r));
        node.arc = Arc::new(umin, umax - umin);
        node.tau = Interval::new(tl.min.min(tr.min), tl.max.max(tr.max));
        node.shear = shear;
        node.sheared = Interval::new(smin, smax);
        // The same expressions the support function evaluated per call.
        let (a0, a1) = (node.arc.start, node.arc.start + node.arc.width);
        node.centre = node.arc.start + 0.5 * node.arc.width;
        node.end_offsets = [a0 - node.centre, a1 - node.centre];
        node.samples = [lo, hi].map(|j| [alphas[j].cos(), alphas[j].sin(), mid_tau(j)]);
        id as u32
    }
}

/// Lemma 1 over arcs: Q of any grasp whose force directions lie in the given arcs is at most
/// the distance from the origin to the boundary of the convex hull of the arcs' union,
/// `cos(g/2)` for the widest angular gap g the arcs leave uncovered (0 when g ≥ π: the forces
/// cannot positively span the plane).
pub(super) fn arcs_force_bound(arcs: &[Arc; 4]) -> f64 {
    let mut iv: [(f64, f64); 4] = arcs.map(|a| (a.start_mod, a.width));
    if iv.iter().any(|&(_, w)| w >= TAU) {
        return 1.0;
    }
    iv.sort_by(|x, y| x.0.total_cmp(&y.0));
    // Sweep [0, 2π) from 0: an arc running past 2π also covers [0, s + w − 2π).
    let wrapped = iv.iter().fold(0.0f64, |r, &(s, w)| r.max(s + w - TAU));
    let mut reach = wrapped;
    let mut gap = 0.0f64;
    for &(s, w) in &iv {
        gap = gap.max(s - reach);
        reach = reach.max(s + w);
    }
    // The gap that runs through 2π: from the last coverage to the first (at 0 if wrapped).
    let first = if wrapped > 0.0 { 0.0 } else { iv[0].0 };
    gap = gap.max(first + TAU - reach);
    if gap >= PI {
        0.0
    } else if gap <= 0.0 {
        1.0
    } else {
        (0.5 * gap).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::Rng;

    #[test]
    fn arc_support_is_the_maximum_over_the_arc() {
        let mut s = Rng::new(77);
        for _ in 0..3000 {
            let start = s.unit() * 20.0 - 10.0;
            let width = if s.unit() < 0.2 { 0.0 } else { s.unit() * 7.0 };
            let arc = Arc::new(start, width);
            let phi = s.unit() * TAU;
            let r = 0.1 + s.unit() * 3.0;
            let (ux, uy) = (r * phi.cos(), r * phi.sin());
            let h = arc.support(ux, uy);
            let mut sampled = f64::NEG_INFINITY;
            for k in 0..=400 {
                let a = start + width.min(TAU) * k as f64 / 400.0;
                sampled = sampled.max(ux * a.cos() + uy * a.sin());
            }
            // Never below any point of the arc, and close to the sampled maximum.
            assert!(h >= sampled - 1e-12, "{h} < {sampled}");
            assert!(h <= sampled + r * 1e-4, "{h} vs {sampled}");
        }
    }

    /// The normal directions and torque ranges of `m` edges: a curve-like run (directions
    /// turning steadily, torques drifting) or random ones.
    fn random_run(s: &mut Rng, m: usize, curve: bool) -> (Vec<f64>, Vec<Interval>) {
        let alphas: Vec<f64> = (0..m)
            .map(|j| {
                if curve {
                    (0.05 * j as f64 + 0.01 * s.unit()).rem_euclid(TAU)
                } else {
                    s.unit() * TAU
                }
            })
            .collect();
        let ranges: Vec<Interval> = (0..m)
            .map(|j| {
                let a = if curve {
                    0.02 * j as f64
                } else {
                    s.unit() - 0.5
                };
                Interval::new(a, a + 0.02 * s.unit())
            })
            .collect();
        (alphas, ranges)
    }

    /// The sheared prism's support is never below any wrench of the run (all segment ends, and
    /// points inside the segments).
    #[test]
    fn node_support_contains_the_run() {
        let mut s = Rng::new(80);
        for trial in 0..40 {
            let m = 64;
            let curve = trial % 2 == 0;
            let (alphas, ranges) = random_run(&mut s, m, curve);
            let t = Tree::new(&alphas, &ranges);
            for _ in 0..200 {
                let u: [f64; 3] = std::array::from_fn(|_| s.unit() * 2.0 - 1.0);
                for n in &t.nodes {
                    let h = n.support(u);
                    for j in n.lo..=n.hi {
                        let j = j as usize;
                        let r = ranges[j];
                        let tau = r.min + s.unit() * r.len();
                        for tt in [r.min, r.max, tau] {
                            let v = u[0] * alphas[j].cos() + u[1] * alphas[j].sin() + u[2] * tt;
                            assert!(v <= h + 1e-12, "{v} > {h}");
                        }
                    }
                }
            }
        }
    }

    /// The support point attains the support: `u·x = h(u)` (up to rounding), on curve-like
    /// and random runs.
    #[test]
    fn support_point_attains_the_support() {
        let mut s = Rng::new(81);
        for trial in 0..40 {
            let m = 64;
            let curve = trial % 2 == 0;
            let (alphas, ranges) = random_run(&mut s, m, curve);
            let t = Tree::new(&alphas, &ranges);
            for _ in 0..200 {
                let u: [f64; 3] = std::array::from_fn(|_| s.unit() * 2.0 - 1.0);
                for n in t.nodes.iter().filter(|n| !n.is_leaf()) {
                    let h = n.support(u);
                    let x = n.support_point(u);
                    let v = u[0] * x[0] + u[1] * x[1] + u[2] * x[2];
                    let scale = 1.0 + x[2].abs();
                    assert!((v - h).abs() <= 1e-12 * scale, "{v} vs {h}");
                }
            }
        }
    }

    #[test]
    fn arcs_force_bound_matches_points() {
        // Four single directions: the bound is Q_f of eq. (12).
        let mut s = Rng::new(78);
        for _ in 0..2000 {
            let alphas: [f64; 4] = std::array::from_fn(|_| s.unit() * TAU);
            let arcs = alphas.map(|a| Arc::new(a, 0.0));
            let qf = crate::method::force::ForceSpace::new(&alphas).q_f;
            assert!((arcs_force_bound(&arcs) - qf).abs() < 1e-9);
        }
    }

    #[test]
    fn tree_nodes_contain_their_edges() {
        let mut s = Rng::new(79);
        let m = 37;
        let alphas: Vec<f64> = (0..m).map(|_| s.unit() * TAU).collect();
        let ranges: Vec<Interval> = (0..m)
            .map(|_| {
                let a = s.unit() - 0.5;
                Interval::new(a, a + s.unit())
            })
            .collect();
        let t = Tree::new(&alphas, &ranges);
        assert_eq!(t.nodes.len(), 2 * m - 1);
        for n in &t.nodes {
            for j in n.lo..=n.hi {
                let j = j as usize;
                let a = alphas[j];
                assert!(n.arc.support(a.cos(), a.sin()) >= 1.0 - 1e-12);
                assert!(n.tau.min <= ranges[j].min && ranges[j].max <= n.tau.max);
            }
        }
    }
}
