//! The bounds of a box of the search: the relaxation's upper bound (B1/B2/B2′), the quick
//! bound from a hint, the relaxation's feasibility LP, the box corners' exact minimum, and
//! the four faces of a grasp as functions of the torques (docs/synthesis.md).

use super::*;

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

impl Search<'_> {
    /// The bound of a box (docs/synthesis.md, B1 over arcs and B2 over runs):
    /// `min(Lemma 1 over the four arcs, min over candidate directions u of max_i h_i(u))`,
    /// where `h_i` is the exact support function of the prism `arc_i × τ-interval_i` that
    /// contains every wrench finger i can produce in the box. Any u gives a bound (the largest
    /// ball about the origin in the polytope of any grasp of the box has radius ≤ h(u)); the
    /// candidates are the normals of the triples of the 8 points "arc middle × interval end",
    /// which on single edges are exactly the segment ends, so that on an all-single-edge box
    /// this is `box_upper_bound`.
    pub(super) fn bound(&self, parts: &[Part; 4]) -> (f64, Cert) {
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
    pub(super) fn support_step(&self, parts: &[Part; 4], best: f64, cert: Cert) -> (f64, Cert) {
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
    pub(super) fn dir_bound(&self, parts: &[Part; 4], u: [f64; 3], cap: f64) -> Option<f64> {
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
    pub(super) fn part_support(&self, p: &Part, u: [f64; 3]) -> f64 {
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
    pub(super) fn quick_bound(&self, parts: &[Part; 4], hint: Option<[f64; 3]>) -> (f64, Cert) {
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

    /// Whether the box may still hold a grasp with Q > best + tol, by the second-order tight
    /// linear relaxation of [`Faces::relaxation`] (for both orientations). A relaxation that is
    /// feasible also proposes a point, which is evaluated as an incumbent.
    pub(super) fn relaxation_alive(
        &mut self,
        set: &[usize; 4],
        iv: &[Interval; 4],
        tol: f64,
    ) -> bool {
        let t = self.best_q + tol;
        let alive = self.relaxation_feasible(set, iv, t);
        if !alive {
            // Proven: no grasp in this box reaches t.
            self.dropped_bound = self.dropped_bound.max(t);
        }
        alive
    }

    pub(super) fn relaxation_feasible(
        &mut self,
        set: &[usize; 4],
        iv: &[Interval; 4],
        t: f64,
    ) -> bool {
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

    /// `min(own, parent_ub)` with its certificate, after the test hooks (the audit of the
    /// rigorous bound against the float one, and the scaling of the float bound).
    pub(super) fn audited_min(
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
}

/// The four faces of a four-finger grasp as functions of the torques: for the face opposite
/// finger d (through the other three, a < b < c), `det_F(τ) = Σ coef·τ` (linear) and the face
/// normal `n_F = (w_b − w_a) × (w_c − w_a) = (nx·τ, ny·τ, nz)`, with the sign `(−1)^d` that
/// turns `det_F` into the d-th component of the null vector β (see `crate::method::range`).
#[derive(Debug, Clone, Copy)]
pub(super) struct Faces {
    pub(super) det: [[f64; 4]; 4],
    pub(super) nx: [[f64; 4]; 4],
    pub(super) ny: [[f64; 4]; 4],
    pub(super) nz: [f64; 4],
}

impl Faces {
    pub(super) fn new(alphas: &[f64; 4]) -> Self {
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
    pub(super) fn relaxation(&self, t: f64, sigma: f64, c: &[f64; 4]) -> ([[f64; 4]; 4], [f64; 4]) {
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
