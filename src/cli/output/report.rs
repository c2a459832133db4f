//! Where the command line solves (`Solved`: the record, the table and the picture are all
//! drawn from it), and the two reports built from it: `Report` (a `solve` record) and
//! `GraspReport` (a `quality` record). Their JSON types, the precision and the error records are
//! in the parent module.

use super::*;

/// The problem a report is about (for any-edge inputs: the winning edge's).
#[derive(Clone, Copy)]
pub(super) enum Ctx<'a> {
    Polygon {
        problem: &'a PolygonProblem,
        prepared: &'a Prepared,
    },
    Wrench(&'a FourthFinger),
}

/// A loaded `solve` input and its solution: the one place where the command line solves
/// (parse → build → **solve** → render). The JSON record, the table and the picture are all
/// drawn from it.
pub struct Solved<'a> {
    /// The input.
    pub loaded: &'a Loaded,
    /// The solution reported: for `fourth.edge = "any"`, the winning edge's.
    pub solution: Solution,
    /// For `fourth.edge = "any"`: every edge's optimum, the ranking and the winner (the
    /// library's one best-edge rule, `any_edge::rank`).
    pub any: Option<any_edge::AnyEdge>,
}

impl<'a> Solved<'a> {
    /// Solves the loaded problem (every edge, for `fourth.edge = "any"`).
    pub fn new(loaded: &'a Loaded) -> Self {
        match &loaded.kind {
            Kind::Polygon { prepared, .. } => Solved {
                loaded,
                solution: grasp4::solve_prepared(prepared),
                any: None,
            },
            Kind::Wrench(p) => Solved {
                loaded,
                solution: solver::solve(p),
                any: None,
            },
            Kind::AnyEdge { edges, .. } => {
                let any = any_edge::solve_edges(edges);
                let Some(solution) = any.solutions[any.best].clone() else {
                    unreachable!("the winning edge has a solution");
                };
                Solved {
                    loaded,
                    solution,
                    any: Some(any),
                }
            }
        }
    }

    /// The prepared polygon problem of the solution shown (the winning edge's for "any"),
    /// `None` in wrench mode.
    pub fn prepared(&self) -> Option<(&PolygonProblem, &Prepared)> {
        match &self.loaded.kind {
            Kind::Polygon { problem, prepared } => Some((problem, prepared)),
            Kind::AnyEdge { problem, edges } => {
                let best = self.any.as_ref().map_or(0, |a| a.best);
                edges[best].as_ref().map(|p| (&**problem, p))
            }
            Kind::Wrench(_) => None,
        }
    }
}

impl Record for Report<'_> {
    fn write_json(&self, line: Option<u64>, p: Precision, out: &mut Vec<u8>) {
        self.json(line, p, out)
    }

    fn write_csv(&self, line: Option<u64>, p: Precision, out: &mut Vec<u8>) {
        self.csv(line, p, out)
    }

    fn to_table(&self, prec: u32) -> String {
        self.table(prec)
    }

    fn answer(&self) -> Answer {
        Answer::new(self.sol.force_closure(), self.case())
    }
}

impl Record for GraspReport<'_> {
    fn write_json(&self, line: Option<u64>, p: Precision, out: &mut Vec<u8>) {
        self.json(line, p, out)
    }

    fn write_csv(&self, line: Option<u64>, p: Precision, out: &mut Vec<u8>) {
        self.csv(line, p, out)
    }

    fn to_table(&self, prec: u32) -> String {
        self.table(prec)
    }

    fn answer(&self) -> Answer {
        Answer::new(self.q.force_closure, None)
    }
}

/// One solved input, ready to print.
pub struct Report<'a> {
    pub(super) file: &'a str,
    pub(super) name: Option<&'a str>,
    pub(super) ctx: Ctx<'a>,
    pub(super) sol: &'a Solution,
    pub(super) ranking: Option<&'a [Ranked]>,
    pub(super) loaded_kind: &'a Kind,
    pub(super) outline: Option<&'a serde_json::Value>,
    pub(super) verified: Option<Verification>,
    pub(super) fourth_edge_not_applied: bool,
}

impl<'a> Report<'a> {
    /// The record of a solved input (the solving is done by [`Solved::new`], once).
    pub fn new(file: &'a str, solved: &'a Solved<'a>) -> Self {
        let loaded = solved.loaded;
        let ctx = match (solved.prepared(), &loaded.kind) {
            (Some((problem, prepared)), _) => Ctx::Polygon { problem, prepared },
            (None, Kind::Wrench(p)) => Ctx::Wrench(p),
            (None, _) => unreachable!("polygon inputs have a prepared problem"),
        };
        Report {
            file,
            name: loaded.name.as_deref(),
            ctx,
            sol: &solved.solution,
            ranking: solved.any.as_ref().map(|a| a.ranking.as_slice()),
            loaded_kind: &loaded.kind,
            outline: loaded.outline.as_ref(),
            verified: None,
            fourth_edge_not_applied: loaded.fourth_edge_not_applied,
        }
    }

    /// `--verify`: proves the reported optimum over the whole feasible range (the record gains
    /// `verified`): every piece of the edge that keeps the separation, or the margin's range.
    pub fn verify(&mut self) {
        // The solution's R_edge is the piece of the edge it was solved on (the margin's range,
        // or with a binding separation the piece holding the optimum); the claim is checked on
        // every piece, so a wrong choice of piece is refuted.
        let problem = FourthFinger {
            edge_range: self.sol.r_edge,
            ..*self.fixed()
        };
        let pieces: &[grasp4::Interval] = match self.ctx {
            Ctx::Polygon { prepared, .. } => &prepared.pieces,
            _ => &[],
        };
        self.verified = Some(verify::verify_pieces(
            &problem,
            pieces,
            self.sol.tau(),
            self.sol.quality(),
        ));
    }

    /// Proposition 3's case of the optimum (with force closure only).
    pub fn case(&self) -> Option<u8> {
        if self.sol.force_closure() {
            self.sol.class.map(|c| c.case.number())
        } else {
            None
        }
    }

    pub(super) fn fixed(&self) -> &FourthFinger {
        match self.ctx {
            Ctx::Polygon { prepared, .. } => prepared.wrench_problem(),
            Ctx::Wrench(p) => p,
        }
    }

    /// The ranking of `fourth.edge = "any"`, each entry with its fourth contact's clearance.
    pub(super) fn ranking_json(&self, ranking: &[Ranked], p: Precision) -> Vec<RankedJson> {
        let (Ctx::Polygon { problem, .. }, Kind::AnyEdge { edges, .. }) =
            (self.ctx, &self.loaded_kind)
        else {
            return ranking.iter().map(|r| r.to_json(p)).collect();
        };
        let corners = Corners::new(&problem.polygon, problem.corner_angle);
        ranking
            .iter()
            .map(|r| {
                let mut j = r.to_json(p);
                if let (Some(t), Some(Some(prep))) = (r.tau, edges.get(r.edge)) {
                    let c = prep.fourth_contact(&problem.polygon, t);
                    j.corner_distance = p.opt(corners.distance(c.edge, c.at));
                    j.nearest_contact = prep
                        .contacts
                        .iter()
                        .map(|f| (f.point[0] - c.point[0]).hypot(f.point[1] - c.point[1]))
                        .reduce(f64::min)
                        .map(|d| p.num(d));
                }
                j
            })
            .collect()
    }

    /// Polygon mode: the clearance of the three fixed contacts and (when there is a grasp) the
    /// fourth, in finger order.
    pub(super) fn clearances(&self) -> Vec<Clearance> {
        match self.ctx {
            Ctx::Polygon { problem, prepared } => {
                let corners = Corners::new(&problem.polygon, problem.corner_angle);
                let mut list: Vec<(usize, f64, [f64; 2])> = prepared
                    .contacts
                    .iter()
                    .map(|c| (c.edge, c.at, problem.polygon.local_point_at(c.edge, c.at)))
                    .collect();
                if let Some(c) = self.contact() {
                    list.push((c.edge, c.at, problem.polygon.local_point_at(c.edge, c.at)));
                }
                clearances(&corners, &list)
            }
            Ctx::Wrench(_) => Vec::new(),
        }
    }

    /// Polygon mode: what the three given fingers violate of the margin and the separation
    /// (the fourth keeps both by construction).
    pub(super) fn warnings(&self) -> Option<Vec<String>> {
        match self.ctx {
            Ctx::Polygon { problem, .. } => {
                let clear = self.clearances();
                let given: Vec<Clearance> = clear
                    .iter()
                    .take(3)
                    .map(|c| Clearance {
                        corner: c.corner,
                        // Between the given fingers only: the fourth keeps its distance.
                        contact: None,
                    })
                    .collect();
                let mut w = violations(&problem.finger_size(), &given);
                if let Ctx::Polygon { prepared, .. } = self.ctx {
                    let pts = prepared
                        .contacts
                        .map(|c| problem.polygon.local_point_at(c.edge, c.at));
                    for i in 0..3 {
                        for j in i + 1..3 {
                            let d = (pts[i][0] - pts[j][0]).hypot(pts[i][1] - pts[j][1]);
                            if d < problem.separation * (1.0 - 1e-9) {
                                w.push(format!(
                                    "fingers {} and {} are {d:.6} apart, less than the \
                                     separation {:.6}",
                                    i + 1,
                                    j + 1,
                                    problem.separation
                                ));
                            }
                        }
                    }
                    let mut list: Vec<(usize, f64)> =
                        prepared.contacts.iter().map(|c| (c.edge, c.at)).collect();
                    if let Some(c) = self.contact() {
                        list.push((c.edge, c.at));
                    }
                    w.extend(point_rounding(&problem.polygon, &list, "finger"));
                }
                Some(w)
            }
            Ctx::Wrench(_) => None,
        }
    }

    pub(super) fn contact(&self) -> Option<Contact> {
        match (self.ctx, self.sol.tau()) {
            (Ctx::Polygon { problem, prepared }, Some(t)) => {
                Some(prepared.fourth_contact(&problem.polygon, t))
            }
            _ => None,
        }
    }

    pub(super) fn fingers_json(&self, p: Precision) -> [FingerJson; 4] {
        let tau4 = p.opt(self.sol.tau());
        match self.ctx {
            Ctx::Polygon { problem, prepared } => {
                let c = &prepared.contacts;
                let f4 = &prepared.fourth;
                let at = self
                    .sol
                    .tau()
                    .map(|t| prepared.fourth_contact(&problem.polygon, t));
                let clear = self.clearances();
                let mut f = [
                    fixed_finger(1, Some(&c[0]), c[0].wrench, p),
                    fixed_finger(2, Some(&c[1]), c[1].wrench, p),
                    fixed_finger(3, Some(&c[2]), c[2].wrench, p),
                    FingerJson {
                        finger: 4,
                        contact: Some((
                            f4.edge,
                            at.map(|c| p.num(c.at)),
                            at.map(|c| p.point(c.point)),
                        )),
                        clearance: None,
                        alpha: p.num(f4.alpha),
                        tau: tau4,
                    },
                ];
                for (k, fj) in f.iter_mut().enumerate() {
                    fj.clearance = Some(
                        clear
                            .get(k)
                            .map_or((None, None), |c| (p.opt(c.corner), p.opt(c.contact))),
                    );
                }
                f
            }
            Ctx::Wrench(w) => [
                fixed_finger(1, None, w.fixed[0], p),
                fixed_finger(2, None, w.fixed[1], p),
                fixed_finger(3, None, w.fixed[2], p),
                FingerJson {
                    finger: 4,
                    contact: None,
                    clearance: None,
                    alpha: p.num(w.alpha),
                    tau: tau4,
                },
            ],
        }
    }

    /// Appends the JSON record (stable key order; `line` after `file` for a JSON Lines
    /// record) and a newline to `out`.
    pub(super) fn json(&self, line: Option<u64>, p: Precision, out: &mut Vec<u8>) {
        let s = &self.sol;
        let p = match self.ctx {
            Ctx::Polygon { prepared, .. } => p.with_unit(
                unit_of(prepared.contacts.iter().map(|c| &c.point))
                    .max(unit_of([&prepared.center]))
                    .max(prepared.lambda.abs()),
            ),
            Ctx::Wrench(_) => p,
        };
        let (mode, lambda, center) = match self.ctx {
            Ctx::Polygon { prepared, .. } => (
                "polygon",
                Some(p.size(prepared.lambda)),
                Some(p.point(prepared.center)),
            ),
            Ctx::Wrench(_) => ("wrench", None, None),
        };
        let rec = SolveJson {
            file: self.file,
            line,
            name: self.name,
            mode,
            force_closure: s.force_closure(),
            reason: s.reason().map(|r| r.describe()),
            case: self.case(),
            tau: p.opt(s.tau()),
            quality: p.num(s.quality()),
            contact: self.contact().map(|c| ContactJson {
                edge: c.edge,
                at: p.num(c.at),
                point: p.point(c.point),
            }),
            r_fc: s.r_fc.map(|r| p.interval(r.range)),
            r_edge: p.interval(s.r_edge),
            feasible: s.feasible.map(|i| p.interval(i)),
            plateau: s.plateau().map(|i| p.interval(i)),
            q_f: p.num(s.force.q_f),
            q_f_pair: s.force.q_f_pair.map(|q| [q[0] + 1, q[1] + 1]),
            internal_bound: s.class.map(|c| BoundJson {
                value: p.num(c.c_ij),
                pair: [c.pair[0] + 1, c.pair[1] + 1],
                opposite: c.k + 1,
            }),
            fixed_face: p.opt(s.fixed_face),
            distances: match (s.distances, s.force_closure()) {
                (Some(d), true) => Some(DistancesJson {
                    d1: p.num(d[0]),
                    d2: p.num(d[1]),
                    d3: p.num(d[2]),
                    d0: p.num(d[3]),
                }),
                _ => None,
            },
            fingers: self.fingers_json(p),
            lambda,
            center,
            finger_size: match self.ctx {
                Ctx::Polygon { problem, .. } => Some(SizeJson {
                    margin: p.num(problem.margin),
                    separation: p.num(problem.separation),
                    corner_angle: p.num(problem.corner_angle.to_degrees()),
                }),
                Ctx::Wrench(_) => None,
            },
            pieces: match self.ctx {
                Ctx::Polygon { prepared, .. } => {
                    Some(prepared.pieces.iter().map(|i| p.interval(*i)).collect())
                }
                Ctx::Wrench(_) => None,
            },
            warnings: self.warnings(),
            candidates: SeqJson(&s.candidates, p),
            paper: match (&s.paper, s.paper_quality) {
                (Some(pp), Some(q)) => Some(PaperJson {
                    tau: p.num(pp.tau),
                    quality: p.num(q),
                    agrees: q >= s.quality() - 1e-9 * s.quality(),
                    steps: SeqJson(&pp.candidates, p),
                }),
                _ => None,
            },
            ranking: self.ranking.map(|r| self.ranking_json(r, p)),
            fourth_edge_option: self.fourth_edge_not_applied.then_some(
                "not applied: a wrench-mode problem has its fourth finger (alpha, tau_range); \
                 solved as given",
            ),
            outline: self.outline,
            verified: self.verified.as_ref().map(|v| VerifiedJson {
                verified: v.verified,
                eps: v.eps,
                q_enclosure: v.q_enclosure,
                upper_bound: v.upper_bound,
                boxes: v.boxes,
                tau_in_range: v.tau_in_range,
                better: v.better,
            }),
        };
        let _ = serde_json::to_writer(&mut *out, &rec);
        out.push(b'\n');
    }
}

/// One evaluated grasp (`grasp4 quality`), ready to print.
pub struct GraspReport<'a> {
    pub(super) file: &'a str,
    pub(super) loaded: &'a LoadedGrasp,
    pub(super) q: QualityReport,
}

impl<'a> GraspReport<'a> {
    /// Evaluates the Ferrari–Canny Q of the loaded grasp over all hull faces.
    pub fn new(file: &'a str, loaded: &'a LoadedGrasp) -> Self {
        let w: Vec<Wrench> = loaded.fingers.iter().map(|f| f.wrench).collect();
        GraspReport {
            file,
            loaded,
            q: quality::quality(&w),
        }
    }

    /// Appends the JSON record and a newline to `out`.
    pub(super) fn json(&self, line: Option<u64>, p: Precision, out: &mut Vec<u8>) {
        let q = &self.q;
        let p = p.with_unit(unit_of(
            self.loaded
                .fingers
                .iter()
                .filter_map(|f| f.contact.as_ref().map(|c| &c.point)),
        ));
        let rec = GraspJson {
            file: self.file,
            line,
            name: self.loaded.name.as_deref(),
            mode: if self.loaded.polygon {
                "polygon"
            } else {
                "wrench"
            },
            from: self.loaded.record,
            force_closure: q.force_closure,
            quality: p.num(q.quality),
            face: q.face.iter().map(|i| i + 1).collect(),
            normal: q.normal.map(|n| [p.num(n[0]), p.num(n[1]), p.num(n[2])]),
            q_f: p.num(q.q_f),
            fingers: self
                .loaded
                .fingers
                .iter()
                .enumerate()
                .map(|(i, f)| fixed_finger(i + 1, f.contact.as_ref(), f.wrench, p))
                .collect(),
        };
        let _ = serde_json::to_writer(&mut *out, &rec);
        out.push(b'\n');
    }
}
