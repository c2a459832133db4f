//! The text table of a `solve` or `quality` record, following the paper's "Procedure" (§IV):
//! R_fc, Q_f, C_ij, the case, every candidate, the paper's own answer and the solution.

use super::*;

impl Report<'_> {
    /// The text report, numbers with `prec` decimals.
    pub(super) fn table(&self, prec: u32) -> String {
        let s = &self.sol;
        let f = fmt_num(prec);
        let iv = |i: Interval| {
            let lo = if i.min.is_finite() { "[" } else { "(" };
            let hi = if i.max.is_finite() { "]" } else { ")" };
            format!("{lo}{}, {}{hi}", f(i.min), f(i.max))
        };
        let mut o = String::new();
        let title = self.name.unwrap_or(self.file);
        let _ = writeln!(o, "grasp4 solve: {title}");
        let _ = writeln!(o, "  finger       alpha         tau");
        let fixed = self.fixed();
        for (i, w) in fixed.fixed.iter().enumerate() {
            let _ = writeln!(o, "  {:>6}  {:>10}  {:>10}", i + 1, f(w.alpha), f(w.tau));
        }
        let _ = writeln!(
            o,
            "  {:>6}  {:>10}  {:>10}   R_edge = {}",
            4,
            f(fixed.alpha),
            s.tau().map(f).unwrap_or_else(|| "?".into()),
            iv(s.r_edge)
        );
        let _ = writeln!(o, "Procedure:");
        let mut n = 1;
        match s.r_fc {
            Some(r) => {
                let meet = if s.feasible.is_some() {
                    "≠ ∅"
                } else {
                    "= ∅"
                };
                let _ = writeln!(o, "  {n}. R_fc4 = {}  (R_4 ∩ R_fc4 {meet})", iv(r.range));
            }
            None => {
                let _ = writeln!(o, "  {n}. R_fc4 = empty");
            }
        }
        n += 1;
        match s.force.q_f_pair {
            Some(pq) => {
                let _ = writeln!(
                    o,
                    "  {n}. Q_f = {}  (determined by f{} f{})",
                    f(s.force.q_f),
                    pq[0] + 1,
                    pq[1] + 1
                );
            }
            None => {
                let _ = writeln!(
                    o,
                    "  {n}. Q_f = 0  (the forces do not positively span the plane)"
                );
            }
        }
        n += 1;
        if let Some(c) = s.class {
            let (i, j) = (c.pair[0] + 1, c.pair[1] + 1);
            let _ = writeln!(
                o,
                "  {n}. C{i}{j} = {}  (determined by f{i} f{j})",
                f(c.c_ij)
            );
            n += 1;
            // As `cases::classify` decides it (ties, within 1e-12, go to cases 1 and 2).
            let cmp = match c.case {
                grasp4::method::cases::Case::One | grasp4::method::cases::Case::Two => ">=",
                _ => "<",
            };
            let kind = if s.r_fc.map(|r| r.range.is_bounded()).unwrap_or(false) {
                "Limited"
            } else {
                "Infinite"
            };
            let note = if s.force_closure() {
                ""
            } else {
                " (but no force-closure position on this edge)"
            };
            let _ = writeln!(
                o,
                "  {n}. C{i}{j} {cmp} Q_f, R_fc4 is {kind} => Case {}{note}",
                c.case.number()
            );
            n += 1;
        }
        if let Some(d0) = s.fixed_face {
            let _ = writeln!(o, "  {n}. D0 (fixed face w1 w2 w3) = {}", f(d0));
            n += 1;
        }
        if !s.candidates.is_empty() {
            let _ = writeln!(o, "  {n}. Candidates (all, on R_4 ∩ R_fc4):");
            for c in &s.candidates {
                let _ = writeln!(
                    o,
                    "       {:<16} tau4 = {:>10}  Q = {}",
                    source(c.source),
                    f(c.tau),
                    f(c.quality)
                );
            }
        }
        if let (Some(pp), Some(q)) = (&s.paper, s.paper_quality) {
            let _ = writeln!(
                o,
                "  Paper's procedure (III-D): tau4 = {}, Q = {}",
                f(pp.tau),
                f(q)
            );
        }
        match s.outcome {
            Outcome::Grasp(g) => {
                let _ = write!(o, "Solution: tau4opt = {}, Q = {}", f(g.tau), f(g.quality));
                if let Some(c) = self.contact() {
                    let _ = write!(o, " at edge {} (at = {})", c.edge, f(c.at));
                }
                let _ = writeln!(o);
                if let Some(pl) = g.plateau {
                    let _ = writeln!(
                        o,
                        "  Q is flat on the plateau {} (the fixed face binds)",
                        iv(pl)
                    );
                }
            }
            Outcome::NoGrasp(why) => {
                let _ = writeln!(o, "No force-closure position: {}", why.describe());
            }
        }
        if let Ctx::Polygon { problem, .. } = self.ctx {
            let _ = writeln!(
                o,
                "Fingers: margin {} from corners (turning > {} deg), separation {}",
                f(problem.margin),
                f(problem.corner_angle.to_degrees()),
                f(problem.separation)
            );
            let opt = |x: Option<f64>| x.map_or_else(|| "-".to_string(), f);
            for (i, c) in self.clearances().iter().enumerate() {
                let _ = writeln!(
                    o,
                    "  finger {}: {} from the nearest corner, {} from the nearest contact",
                    i + 1,
                    opt(c.corner),
                    opt(c.contact)
                );
            }
            for w in self.warnings().unwrap_or_default() {
                let _ = writeln!(o, "  warning: {w}");
            }
        }
        if let Some(ranking) = self.ranking {
            let _ = writeln!(o, "Edges, best first:");
            for r in ranking {
                match (r.tau, r.reason) {
                    (Some(t), None) => {
                        let _ = writeln!(
                            o,
                            "  edge {:>3}  Q = {}  tau4 = {}",
                            r.edge,
                            f(r.quality),
                            f(t)
                        );
                    }
                    (_, why) => {
                        let why = why.map_or("no force closure", |w| w.describe());
                        let _ = writeln!(o, "  edge {:>3}  no grasp: {why}", r.edge);
                    }
                }
            }
        }
        let _ = writeln!(o);
        o
    }
}

impl GraspReport<'_> {
    /// The text report, numbers with `prec` decimals.
    pub(super) fn table(&self, prec: u32) -> String {
        let f = fmt_num(prec);
        let mut o = String::new();
        let title = self.loaded.name.as_deref().unwrap_or(self.file);
        let _ = writeln!(o, "grasp4 quality: {title}");
        if self.loaded.polygon {
            let _ = writeln!(o, "  finger  edge          at       alpha         tau");
        } else {
            let _ = writeln!(o, "  finger       alpha         tau");
        }
        for (i, fi) in self.loaded.fingers.iter().enumerate() {
            let (a, t) = (f(fi.wrench.alpha), f(fi.wrench.tau));
            match fi.contact {
                Some(c) => {
                    let _ = writeln!(
                        o,
                        "  {:>6}  {:>4}  {:>10}  {:>10}  {:>10}",
                        i + 1,
                        c.edge,
                        f(c.at),
                        a,
                        t
                    );
                }
                None => {
                    let _ = writeln!(o, "  {:>6}  {a:>10}  {t:>10}", i + 1);
                }
            }
        }
        let q = &self.q;
        let _ = writeln!(o, "Q_f = {}", f(q.q_f));
        let face = q
            .face
            .iter()
            .map(|i| format!("f{}", i + 1))
            .collect::<Vec<_>>()
            .join(" ");
        if q.force_closure {
            let _ = writeln!(o, "Q = {}  (binding face: {face})", f(q.quality));
        } else if face.is_empty() {
            let _ = writeln!(o, "No force closure: Q = 0 (the wrenches span no face)");
        } else {
            let _ = writeln!(o, "No force closure: Q = 0 (separating face: {face})");
        }
        let _ = writeln!(o);
        o
    }
}

/// Appends the table-format block of a bad input to `out`.
pub fn write_error_table(
    title: &str,
    file: &str,
    line: Option<u64>,
    error: &str,
    out: &mut String,
) {
    let at = line.map(|l| format!(":{l}")).unwrap_or_default();
    let _ = writeln!(out, "grasp4 {title}: {file}{at}");
    for l in error.lines() {
        let _ = writeln!(out, "  error: {l}");
    }
    let _ = writeln!(out);
}

/// Formats a number with `prec` decimals; no "-0.000"; ±inf for infinities.
fn fmt_num(prec: u32) -> impl Fn(f64) -> String + Copy {
    let p = prec as usize;
    move |x: f64| {
        if x.is_finite() {
            let s = format!("{x:.p$}");
            // A roundoff-sized negative (-5.6e-17) would print as "-0.0000".
            match s.strip_prefix('-') {
                Some(abs) if abs.bytes().all(|b| b == b'0' || b == b'.') => abs.to_string(),
                _ => s,
            }
        } else if x > 0.0 {
            "+inf".to_string()
        } else {
            "-inf".to_string()
        }
    }
}
