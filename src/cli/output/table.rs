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
        let _ = writeln!(o, "grasp4 solve: {}", title(self.file, self.name));
        let fixed = self.fixed();
        let mut rows = vec![cells(["finger", "alpha", "tau"])];
        for (i, w) in fixed.fixed.iter().enumerate() {
            rows.push(vec![(i + 1).to_string(), f(w.alpha), f(w.tau)]);
        }
        rows.push(vec![
            "4".into(),
            f(fixed.alpha),
            s.tau().map(f).unwrap_or_else(|| "?".into()),
        ]);
        let lines = columns(&rows, &[6, 10, 10]);
        let tau_width = lines[0].len() - 2 - 6 - 2 - 10 - 2;
        for (k, l) in lines.iter().enumerate() {
            if k == lines.len() - 1 {
                let _ = writeln!(o, "{l}   R_edge = {}", iv(s.r_edge));
            } else {
                let _ = writeln!(o, "{l}");
            }
        }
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
                    "       {:<16} tau4 = {:>tau_width$}  Q = {}",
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
        if let Some(note) = self.outline {
            o.push_str(&crate::cli::drawing::outline_summary(note));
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
        let _ = writeln!(
            o,
            "grasp4 quality: {}",
            title(self.file, self.loaded.name.as_deref())
        );
        let polygon = self.loaded.polygon;
        let mut rows = vec![if polygon {
            cells(["finger", "edge", "at", "alpha", "tau"])
        } else {
            cells(["finger", "alpha", "tau"])
        }];
        for (i, fi) in self.loaded.fingers.iter().enumerate() {
            let (a, t) = (f(fi.wrench.alpha), f(fi.wrench.tau));
            rows.push(match fi.contact {
                Some(c) if polygon => vec![(i + 1).to_string(), c.edge.to_string(), f(c.at), a, t],
                _ => vec![(i + 1).to_string(), a, t],
            });
        }
        let min: &[usize] = if polygon {
            &[6, 4, 10, 10, 10]
        } else {
            &[6, 10, 10]
        };
        for l in columns(&rows, min) {
            let _ = writeln!(o, "{l}");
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
    command: &str,
    file: &str,
    line: Option<u64>,
    error: &str,
    out: &mut String,
) {
    let at = line.map(|l| format!(":{l}")).unwrap_or_default();
    let _ = writeln!(out, "grasp4 {command}: {file}{at}");
    for l in error.lines() {
        let _ = writeln!(out, "  error: {l}");
    }
    let _ = writeln!(out);
}

/// A block's title: the input's `file` (as in its JSON record), then its `name` if it has one
/// (a batch's blocks are told apart by file; names need not be unique).
pub(crate) fn title(file: &str, name: Option<&str>) -> String {
    match name {
        Some(n) => format!("{file} ({n})"),
        None => file.to_string(),
    }
}

pub(crate) fn cells<const N: usize>(c: [&str; N]) -> Vec<String> {
    c.iter().map(|s| s.to_string()).collect()
}

/// Right-aligned columns separated by two spaces (and indented by two): each column as wide as
/// its widest cell and at least `min`, so that they stay aligned at any `--precision`.
pub(crate) fn columns(rows: &[Vec<String>], min: &[usize]) -> Vec<String> {
    let n = rows.iter().map(Vec::len).max().unwrap_or(0);
    let width: Vec<usize> = (0..n)
        .map(|j| {
            rows.iter()
                .filter_map(|r| r.get(j))
                .map(|c| c.chars().count())
                .chain(min.get(j).copied())
                .max()
                .unwrap_or(0)
        })
        .collect();
    rows.iter()
        .map(|r| {
            let mut l = String::new();
            for (c, w) in r.iter().zip(&width) {
                let _ = write!(l, "  {c:>w$}");
            }
            l
        })
        .collect()
}

/// Formats a proven upper bound with `prec` decimals, rounded up ([`ceil_decimal`]): the
/// decimal printed is never below `x`.
pub(crate) fn fmt_upper(prec: u32) -> impl Fn(f64) -> String + Copy {
    let f = fmt_num(prec);
    move |x: f64| match ceil_decimal(x, 10f64.powi(prec as i32)) {
        Some(r) => f(r),
        None => format!("{x:e}"),
    }
}

/// Formats a number with `prec` decimals; 0 up to rounding ([`snap`]) as 0, no "-0.000";
/// ±inf for infinities.
pub(crate) fn fmt_num(prec: u32) -> impl Fn(f64) -> String + Copy {
    let p = prec as usize;
    move |x: f64| {
        let x = snap(x, 1.0);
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
