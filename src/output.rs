//! Output writers: JSON (one object per input, stable key order) and a text table that follows
//! the paper's "Procedure" (§IV).

use crate::input::{Kind, Loaded};
use grasp4::cases::Step;
use grasp4::range::Interval;
use grasp4::solver::{self, Solution, Source};
use serde_json::{Map, Value, json};
use std::fmt::Write as _;

/// Output formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// One JSON object per input (JSON Lines for several).
    Json,
    /// A readable report.
    Table,
}

/// One solved input, ready to print.
pub struct Report<'a> {
    file: &'a str,
    loaded: &'a Loaded,
    sol: Solution,
}

fn num(x: f64) -> Value {
    if x.is_finite() {
        json!(if x == 0.0 { 0.0 } else { x })
    } else {
        Value::Null
    }
}

fn interval(i: Option<Interval>) -> Value {
    match i {
        Some(i) => json!({"min": num(i.min), "max": num(i.max)}),
        None => Value::Null,
    }
}

fn source(s: Source) -> String {
    match s {
        Source::End => "end".into(),
        Source::Stationary(p) => format!("dD{}/dtau4=0", p + 1),
        Source::Crossing(p, q) => format!("D{}=D{}", p + 1, q + 1),
        Source::Level(p) => format!("D{}=plateau", p + 1),
    }
}

fn step(s: Step) -> String {
    match s {
        Step::Prime(j, k) => format!("tau4' : D{}=D{}", j + 1, k + 1),
        Step::Second(i, j) => format!("tau4'': D{}=D{}", i + 1, j + 1),
        Step::Max(k) => format!("tau4'''': dD{}/dtau4=0", k + 1),
    }
}

impl<'a> Report<'a> {
    /// Solves the loaded problem.
    pub fn new(file: &'a str, loaded: &'a Loaded) -> Self {
        let problem = match &loaded.kind {
            Kind::Polygon { prepared, .. } => prepared.problem,
            Kind::Wrench(p) => *p,
        };
        Report {
            file,
            loaded,
            sol: solver::solve(&problem),
        }
    }

    /// Whether an optimum with force closure was found.
    pub fn force_closure(&self) -> bool {
        self.sol.force_closure
    }

    fn contact(&self) -> Value {
        match (&self.loaded.kind, self.sol.tau) {
            (Kind::Polygon { problem, prepared }, Some(t)) => {
                let c = prepared.fourth_contact(&problem.polygon, t);
                json!({"edge": c.edge, "at": num(c.at), "point": [num(c.point[0]), num(c.point[1])]})
            }
            _ => Value::Null,
        }
    }

    fn fingers(&self) -> Value {
        let mut v = Vec::new();
        match &self.loaded.kind {
            Kind::Polygon { problem, prepared } => {
                for (i, c) in prepared.contacts.iter().enumerate() {
                    v.push(json!({"finger": i + 1, "edge": c.edge, "at": num(c.at),
                        "point": [num(c.point[0]), num(c.point[1])],
                        "alpha": num(c.wrench.alpha), "tau": num(c.wrench.tau)}));
                }
                let f4 = &prepared.fourth;
                let mut m = Map::new();
                m.insert("finger".into(), json!(4));
                m.insert("edge".into(), json!(f4.edge));
                if let Some(t) = self.sol.tau {
                    let c = prepared.fourth_contact(&problem.polygon, t);
                    m.insert("at".into(), num(c.at));
                    m.insert("point".into(), json!([num(c.point[0]), num(c.point[1])]));
                } else {
                    m.insert("at".into(), Value::Null);
                    m.insert("point".into(), Value::Null);
                }
                m.insert("alpha".into(), num(f4.alpha));
                m.insert("tau".into(), self.sol.tau.map(num).unwrap_or(Value::Null));
                v.push(Value::Object(m));
            }
            Kind::Wrench(p) => {
                for (i, w) in p.fixed.iter().enumerate() {
                    v.push(json!({"finger": i + 1, "alpha": num(w.alpha), "tau": num(w.tau)}));
                }
                v.push(json!({"finger": 4, "alpha": num(p.alpha),
                    "tau": self.sol.tau.map(num).unwrap_or(Value::Null)}));
            }
        }
        Value::Array(v)
    }

    /// The JSON record (stable key order).
    pub fn to_json(&self) -> Value {
        let s = &self.sol;
        let mut m = Map::new();
        m.insert("file".into(), json!(self.file));
        m.insert("name".into(), json!(self.loaded.name));
        let mode = match self.loaded.kind {
            Kind::Polygon { .. } => "polygon",
            Kind::Wrench(_) => "wrench",
        };
        m.insert("mode".into(), json!(mode));
        m.insert("force_closure".into(), json!(s.force_closure));
        m.insert(
            "reason".into(),
            s.reason.map(|r| json!(r.describe())).unwrap_or(Value::Null),
        );
        let case = if s.force_closure {
            s.class.map(|c| json!(c.case.number()))
        } else {
            None
        };
        m.insert("case".into(), case.unwrap_or(Value::Null));
        m.insert("tau".into(), s.tau.map(num).unwrap_or(Value::Null));
        m.insert("quality".into(), num(s.quality));
        m.insert("contact".into(), self.contact());
        m.insert("r_fc".into(), interval(s.r_fc.map(|r| r.range)));
        m.insert("r_edge".into(), interval(Some(s.r_edge)));
        m.insert("feasible".into(), interval(s.feasible));
        m.insert("plateau".into(), interval(s.plateau));
        m.insert("q_f".into(), num(s.force.q_f));
        m.insert(
            "q_f_pair".into(),
            s.force
                .q_f_pair
                .map(|p| json!([p[0] + 1, p[1] + 1]))
                .unwrap_or(Value::Null),
        );
        m.insert(
            "internal_bound".into(),
            s.class
                .map(|c| {
                    json!({"value": num(c.c_ij), "pair": [c.pair[0] + 1, c.pair[1] + 1],
                        "opposite": c.k + 1})
                })
                .unwrap_or(Value::Null),
        );
        m.insert(
            "fixed_face".into(),
            s.fixed_face.map(num).unwrap_or(Value::Null),
        );
        m.insert(
            "distances".into(),
            match (s.distances, s.force_closure) {
                (Some(d), true) => {
                    json!({"d1": num(d[0]), "d2": num(d[1]), "d3": num(d[2]), "d0": num(d[3])})
                }
                _ => Value::Null,
            },
        );
        m.insert("fingers".into(), self.fingers());
        if let Kind::Polygon { prepared, .. } = &self.loaded.kind {
            m.insert("lambda".into(), num(prepared.lambda));
            m.insert(
                "center".into(),
                json!([num(prepared.center[0]), num(prepared.center[1])]),
            );
        }
        m.insert(
            "candidates".into(),
            Value::Array(
                s.candidates
                    .iter()
                    .map(|c| {
                        json!({"source": source(c.source), "tau": num(c.tau),
                            "quality": num(c.quality)})
                    })
                    .collect(),
            ),
        );
        m.insert(
            "paper".into(),
            match (&s.paper, s.paper_quality) {
                (Some(p), Some(q)) => json!({
                    "tau": num(p.tau),
                    "quality": num(q),
                    "agrees": q >= s.quality - 1e-9 * s.quality,
                    "steps": p.candidates.iter().map(|c| json!({
                        "step": step(c.step), "tau": num(c.tau), "q": num(c.q),
                        "in_r_fc": c.in_range})).collect::<Vec<_>>(),
                }),
                _ => Value::Null,
            },
        );
        Value::Object(m)
    }

    /// The text report, numbers with `prec` decimals.
    pub fn to_table(&self, prec: u32) -> String {
        let p = prec as usize;
        let s = &self.sol;
        let f = |x: f64| {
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
        };
        let iv = |i: Interval| {
            let lo = if i.min.is_finite() { "[" } else { "(" };
            let hi = if i.max.is_finite() { "]" } else { ")" };
            format!("{lo}{}, {}{hi}", f(i.min), f(i.max))
        };
        let mut o = String::new();
        let title = self.loaded.name.as_deref().unwrap_or(self.file);
        let _ = writeln!(o, "grasp4 solve: {title}");
        let _ = writeln!(o, "  finger       alpha         tau");
        let fixed = match &self.loaded.kind {
            Kind::Polygon { prepared, .. } => prepared.problem,
            Kind::Wrench(p) => *p,
        };
        for (i, w) in fixed.fixed.iter().enumerate() {
            let _ = writeln!(o, "  {:>6}  {:>10}  {:>10}", i + 1, f(w.alpha), f(w.tau));
        }
        let _ = writeln!(
            o,
            "  {:>6}  {:>10}  {:>10}   R_edge = {}",
            4,
            f(fixed.alpha),
            s.tau.map(f).unwrap_or_else(|| "?".into()),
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
            let cmp = if c.c_ij >= c.q_f { ">=" } else { "<" };
            let kind = if s.r_fc.map(|r| r.range.is_bounded()).unwrap_or(false) {
                "Limited"
            } else {
                "Infinite"
            };
            let _ = writeln!(
                o,
                "  {n}. C{i}{j} {cmp} Q_f, R_fc4 is {kind} => Case {}",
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
        match (s.force_closure, s.tau) {
            (true, Some(t)) => {
                let _ = write!(o, "Solution: tau4opt = {}, Q = {}", f(t), f(s.quality));
                if let Some(c) = self.contact().as_object() {
                    let _ = write!(
                        o,
                        " at edge {} (at = {})",
                        c["edge"],
                        c["at"].as_f64().map(f).unwrap_or_default()
                    );
                }
                let _ = writeln!(o);
                if let Some(pl) = s.plateau {
                    let _ = writeln!(
                        o,
                        "  Q is flat on the plateau {} (the fixed face binds)",
                        iv(pl)
                    );
                }
            }
            _ => {
                let why = s.reason.map(|r| r.describe()).unwrap_or("no force closure");
                let _ = writeln!(o, "No force-closure position: {why}");
            }
        }
        let _ = writeln!(o);
        o
    }
}

/// Rounds every number of `v` to `decimals` places (and turns −0 into 0).
pub fn round_json(v: &mut Value, decimals: u32) {
    match v {
        Value::Number(n) if n.is_f64() => {
            if let Some(x) = n.as_f64() {
                let s = 10f64.powi(decimals as i32);
                let mut r = (x * s).round() / s;
                if r == 0.0 {
                    r = 0.0;
                }
                if let Some(m) = serde_json::Number::from_f64(r) {
                    *n = m;
                }
            }
        }
        Value::Array(a) => a.iter_mut().for_each(|x| round_json(x, decimals)),
        Value::Object(o) => o.values_mut().for_each(|x| round_json(x, decimals)),
        _ => {}
    }
}
