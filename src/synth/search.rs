//! The branch and bound itself: boxes queued best first, split, sampled and polished, each
//! leaving with a certificate (docs/synthesis.md, The search).

use super::*;

impl Search<'_> {
    pub(super) fn alphas(&self, set: &[usize; 4]) -> [f64; 4] {
        set.map(|e| self.edges[e].map.alpha)
    }

    /// Q of a placement: `quality_value` on the edges' precomputed force vectors (the same
    /// numbers, without recomputing the cosines).
    pub(super) fn q_at(&self, set: &[usize; 4], tau: &[f64; 4]) -> f64 {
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
    pub(super) fn separated(&self, set: &[usize; 4], tau: &[f64; 4]) -> bool {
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
    pub(super) fn pieces(&self, k: usize, others: &[[f64; 2]]) -> Vec<Interval> {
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
    pub(super) fn inseparable(&self, parts: &[Part; 4]) -> bool {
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
    pub(super) fn is_excluded(&self, set: &[usize; 4]) -> bool {
        if self.excluded.is_empty() {
            return false;
        }
        let mut s = set.map(|e| self.edge_ids[e]);
        s.sort_unstable();
        self.excluded.contains(&s)
    }

    pub(super) fn offer(&mut self, set: [usize; 4], tau: [f64; 4], q: f64) {
        if self.is_excluded(&set) || !self.separated(&set, &tau) {
            return;
        }
        if q > self.best_q {
            self.best_q = q;
            self.best = Some((set, tau));
        }
    }

    pub(super) fn node(&self, p: &Part) -> &Node {
        &self.tree.nodes[p.node as usize]
    }

    /// Whether the box holds no placement sorted by (edge, τ): some finger's part lies
    /// entirely after the next finger's. Every placement is a relabelling of a sorted one and Q
    /// does not depend on the labels, so these boxes are skipped.
    pub(super) fn is_mirror(&self, parts: &[Part; 4]) -> bool {
        (0..3).any(|i| {
            let (a, b) = (self.node(&parts[i]), self.node(&parts[i + 1]));
            a.lo > b.hi
                || (a.is_leaf()
                    && b.is_leaf()
                    && a.lo == b.lo
                    && parts[i].iv.min > parts[i + 1].iv.max)
        })
    }

    /// The box's centre placement: on a single edge the middle of its interval, on a run the
    /// middle of its middle edge.
    pub(super) fn centre(&self, parts: &[Part; 4]) -> Placement {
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
    pub(super) fn queue(&mut self, parts: [Part; 4], ub: f64, cert: Cert, tight: bool, tol: f64) {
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
    pub(super) fn push(&mut self, parts: [Part; 4], ub: f64, cert: Cert, tight: bool) {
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
    pub(super) fn pop(&mut self) -> Option<(f64, [Part; 4], Cert, bool)> {
        let b = self.heap.pop()?;
        self.free.push(b.slot);
        let (parts, cert) = self.store[b.slot as usize];
        Some((b.ub, parts, cert, b.tight))
    }

    /// Coordinate ascent with the one-finger analytic solver from `tau`, on the edges `set`,
    /// within the constraints: each finger moves to its best position on the pieces of its edge
    /// that keep the separation from the other three (and the margin). A start that violates
    /// the separation is first repaired, finger by finger, to the nearest allowed position.
    pub(super) fn ascend(&mut self, set: [usize; 4], mut tau: [f64; 4]) {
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
    pub(super) fn split(&self, parts: &[Part; 4]) -> [[Part; 4]; 2] {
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

    /// A box leaves the search with the float bound of certificate `cert`: its rigorous bound
    /// (`certify.rs`) enters the reported `upper_bound`.
    pub(super) fn drop_rigorously(&mut self, parts: &[Part; 4], cert: Cert) {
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
    pub(super) fn consider(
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
    pub(super) fn sample(&mut self, parts: &[Part; 4]) {
        if parts.iter().all(|p| self.node(p).is_leaf()) {
            return;
        }
        let (set, tau) = self.centre(parts);
        if self.q_at(&set, &tau) > self.best_q {
            self.ascend(set, tau);
        }
    }

    /// A box popped with only its quick bound `ub` (certificate `cert`): its full bound
    /// ([`Search::bound`]). Returns the bound to split it with, or `None` when the box has
    /// left the split: dropped (the full bound cannot beat the incumbent by more than `tol`)
    /// or queued again with the full bound (below the next box's, so it is no longer first).
    pub(super) fn refine(
        &mut self,
        parts: &[Part; 4],
        ub: f64,
        cert: Cert,
        tol: f64,
    ) -> Option<(f64, Cert)> {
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

/// [`search_excluding`] with test hooks.
pub(super) fn search_with(
    problem: &SynthProblem,
    opts: &SynthOptions,
    excluded: &HashSet<[usize; 4]>,
    knobs: Knobs,
) -> Result<(SynthResult, Audit), Error> {
    problem.validate(opts)?;
    let (edges, edge_ids) = usable_edges(problem);
    let m = edges.len();
    // C(m+3, 4) multisets of four usable edges (saturating: only reported).
    let total = {
        let m = m as u128;
        let c = (m + 3) * (m + 2) * (m + 1) * m / 24;
        usize::try_from(c).unwrap_or(usize::MAX)
    };
    let mut search = Search::new(problem, opts, &edges, &edge_ids, excluded, knobs);
    // Prune at half the tolerance, so that the proven gap stays within `tol` after rounding.
    let tol = 0.5 * opts.tol;
    let (capped, cancelled) = search.run(opts, tol);
    Ok(search.finish(opts, total, capped, cancelled))
}

impl<'a> Search<'a> {
    /// The search over the usable edges of `problem`: the tree over them, the boxes' point
    /// bounds, the certifier, an empty queue.
    fn new(
        problem: &'a SynthProblem,
        opts: &SynthOptions,
        edges: &'a [UEdge],
        edge_ids: &'a [usize],
        excluded: &'a HashSet<[usize; 4]>,
        knobs: Knobs,
    ) -> Self {
        let poly = &problem.polygon;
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
            edges,
            &tree,
            problem.local_center(),
            problem.lambda,
            problem.separation,
        );
        Search {
            edges,
            edge_ids,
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
        }
    }

    /// Runs the branch and bound to the tolerance `tol` (half the problem's), the box budget or
    /// a cancellation: whether it was capped, and whether by the cancellation.
    fn run(&mut self, opts: &SynthOptions, tol: f64) -> (bool, bool) {
        let root = Part {
            node: 0,
            iv: self.tree.nodes[0].tau,
        };
        let (mut capped, mut cancelled) = (false, false);
        let mut rounds = 0usize;
        self.consider([root; 4], f64::INFINITY, Cert::Lemma1, None, tol);
        loop {
            let top_ub = self.heap.peek().map(|b| b.ub).unwrap_or(0.0);
            if top_ub <= self.best_q + tol {
                break;
            }
            if self.boxes >= opts.max_boxes {
                capped = true;
                break;
            }
            rounds += 1;
            if rounds.is_multiple_of(CANCEL_EVERY) && opts.cancel.is_some_and(|c| c.is_set()) {
                (capped, cancelled) = (true, true);
                break;
            }
            let Some((ub, parts, cert, tight)) = self.pop() else {
                break;
            };
            let (ub, cert) = if tight {
                (ub, cert)
            } else {
                match self.refine(&parts, ub, cert, tol) {
                    Some(b) => b,
                    None => continue,
                }
            };
            self.sample(&parts);
            for child in self.split(&parts) {
                self.consider(child, ub, cert, hint_of(cert), tol);
            }
        }
        (capped, cancelled)
    }

    /// The result of a finished search: the incumbent, the proven bounds over what is left in
    /// the queue and what was dropped, the contacts, the regions (`--regions`).
    fn finish(
        self,
        opts: &SynthOptions,
        total: usize,
        capped: bool,
        cancelled: bool,
    ) -> (SynthResult, Audit) {
        let top_ub = self.heap.peek().map(|b| b.ub).unwrap_or(0.0);
        // Every sorted placement lies in a box still queued (Q ≤ its bound) or a box dropped on the
        // way (Q ≤ dropped_bound); every placement is a relabelling of a sorted one.
        let float_upper_bound = top_ub.max(self.dropped_bound).max(self.best_q);
        let quality = self.best_q;
        // The theorem: the same partition, with every bound re-evaluated rigorously — the boxes
        // still queued, every box dropped (`rigorous_dropped`) and the incumbent's enclosure.
        // The reported fractions (`EdgeTorque::at` clamps them to the usable fractions).
        let best_at: Option<[f64; 4]> = self
            .best
            .map(|(set, tau)| std::array::from_fn(|i| self.edges[set[i]].map.at(tau[i])));
        let (q_enclosure, feasible) = match (self.best, best_at) {
            (Some((set, _)), Some(at)) => (
                self.certifier.quality(&set, &at),
                self.certifier.feasible(&set, &at),
            ),
            _ => ([0.0, 0.0], true),
        };
        let upper_bound = self
            .heap
            .iter()
            .map(|b| {
                let (parts, cert) = &self.store[b.slot as usize];
                self.certifier.bound(parts, *cert)
            })
            .fold(self.rigorous_dropped, f64::max)
            .max(q_enclosure[1]);
        let mut contacts: Vec<SynthContact> = Vec::new();
        let best_set = self.best;
        if let (Some((set, tau)), Some(ats)) = (best_set, best_at) {
            for i in 0..4 {
                let e = &self.edges[set[i]];
                let at = ats[i];
                contacts.push(SynthContact {
                    edge: self.edge_ids[set[i]],
                    at,
                    point: self.polygon.point_at(self.edge_ids[set[i]], at),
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
            (Some(f), Some((set, tau))) if quality > 0.0 => Some(regions_of(
                self.edges,
                self.edge_ids,
                &self.certifier,
                &order,
                (set, tau),
                f,
                quality,
            )),
            _ => None,
        };
        let examined = self.examined;
        let audit = self.audit;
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
            boxes: self.boxes,
            top: Vec::new(),
            regions,
            lp_not_converged: self.lp_not_converged,
            relaxation_unproven: self.relaxation_unproven,
            capped,
            cancelled,
        };
        (result, audit)
    }
}
