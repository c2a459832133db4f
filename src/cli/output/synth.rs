//! Output of `grasp4 synth`: the JSON record (deterministic: no timings unless `--timings`)
//! and a text report.

use crate::cli::answer::Answer;
use crate::cli::input::LoadedSynth;
use crate::cli::output::{
    Num, Precision, Record, cells, columns, csv, fmt_num, fmt_upper, title, unit_of,
};
use grasp4::geometry::fingers::{Clearance, Corners, clearances, point_rounding};
use grasp4::synth::SynthResult;
use schemars::{JsonSchema, Schema, SchemaGenerator};
use serde::Serialize;
use std::fmt::Write as _;

#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields, rename = "SynthContactJson")]
struct ContactJson {
    edge: usize,
    at: Num,
    point: [Num; 2],
    /// Along the boundary to the nearest corner (null: the part has none).
    corner_distance: Option<Num>,
    /// In the plane to the nearest other contact.
    nearest_contact: Option<Num>,
    alpha: Num,
    tau: Num,
}

#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
struct EdgeSetsJson {
    total: usize,
    examined: usize,
    pruned: usize,
}

#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
struct TopJson {
    edges: [usize; 4],
    quality: Num,
    /// A proven enclosure `[q_lo, q_hi]` of the true Q of this entry's grasp (never rounded).
    q_enclosure: [Num; 2],
    /// No edge multiset not listed before this entry has a grasp above this (proven in
    /// interval arithmetic).
    upper_bound: Num,
    certified: bool,
}

#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
struct SegmentJson {
    edge: usize,
    at_min: Num,
    at_max: Num,
}

#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
struct RegionsJson {
    fraction: Num,
    min_quality: Num,
    /// A proven lower bound on Q over the regions (interval arithmetic; never rounded).
    min_quality_lo: Num,
    segments: Vec<SegmentJson>,
}

/// The `synth` record, fields in the documented order.
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields, rename = "SynthRecord")]
struct SynthJson<'a> {
    file: &'a str,
    /// With `--lines` only: the input's line (1-based).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(with = "u64", range(min = 1))]
    line: Option<u64>,
    name: Option<&'a str>,
    force_closure: bool,
    quality: Num,
    /// A proven enclosure `[q_lo, q_hi]` of the true Q of the contacts (never rounded).
    q_enclosure: [Num; 2],
    /// Proven in interval arithmetic: no placement has Q above this.
    upper_bound: Num,
    /// `upper_bound − q_lo ≤ tol`.
    certified: bool,
    /// The search stopped at its box budget (`--max-boxes`) before closing the gap.
    capped: bool,
    tol: f64,
    contacts: Vec<ContactJson>,
    edge_sets: EdgeSetsJson,
    boxes: usize,
    top: Vec<TopJson>,
    regions: Option<RegionsJson>,
    lambda: Num,
    center: [Num; 2],
    margin: Num,
    separation: Num,
    /// Degrees.
    corner_angle: Num,
    /// With `--timings` only.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(with = "f64")]
    seconds: Option<f64>,
    /// An imported outline's source, units, tolerances and part.
    #[serde(skip_serializing_if = "Option::is_none")]
    outline: Option<&'a serde_json::Value>,
    /// Only when there is something to say: e.g. absolute contact points rounded far from the
    /// origin (the contacts' `edge` and `at` are exact).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    warnings: Vec<String>,
}

/// One synthesised input.
pub struct SynthReport<'a> {
    /// Source.
    pub file: &'a str,
    /// The loaded problem.
    pub loaded: &'a LoadedSynth,
    /// The result.
    pub result: SynthResult,
    /// Wall time of the search.
    pub seconds: f64,
    /// `--timings`: the JSON record has `seconds` (the table always has the time).
    pub timings: bool,
}

impl SynthReport<'_> {
    /// Each contact's distance to the nearest corner (along the boundary) and to the nearest
    /// other contact (in the plane).
    fn clearances(&self) -> Vec<Clearance> {
        let pr = &self.loaded.problem;
        let corners = Corners::new(&pr.polygon, pr.corner_angle);
        let list: Vec<(usize, f64, [f64; 2])> = self
            .result
            .contacts
            .iter()
            .map(|c| (c.edge, c.at, pr.polygon.local_point_at(c.edge, c.at)))
            .collect();
        clearances(&corners, &list)
    }
}

impl Record for SynthReport<'_> {
    fn answer(&self) -> Answer {
        Answer::new(self.result.force_closure, None)
    }

    /// The CSV row ([`csv::SYNTH`]): the four contacts' edges and `at`.
    fn write_csv(&self, line: Option<u64>, p: Precision, out: &mut Vec<u8>) {
        let r = &self.result;
        let mut row = csv::Row::new(self.file, line, self.loaded.name.as_deref());
        row.bool(r.force_closure);
        row.num(Some(p.num(r.quality)));
        row.num(Some(Num::exact(r.q_enclosure[0])));
        row.num(Some(Num::exact(r.q_enclosure[1])));
        row.num(Some(p.upper(r.upper_bound)));
        row.bool(r.certified);
        for k in 0..4 {
            let c = r.contacts.get(k);
            row.int(c.map(|c| c.edge));
            row.num(c.map(|c| p.num(c.at)));
        }
        row.write(csv::count(csv::SYNTH), out);
    }

    /// Appends the JSON record (one line).
    fn write_json(&self, line: Option<u64>, p: Precision, out: &mut Vec<u8>) {
        let r = &self.result;
        let p = p.with_unit(
            unit_of(r.contacts.iter().map(|c| &c.point))
                .max(unit_of([&self.loaded.problem.center_point()]))
                .max(self.loaded.problem.lambda.abs()),
        );
        let clear = self.clearances();
        let rec = SynthJson {
            file: self.file,
            line,
            name: self.loaded.name.as_deref(),
            force_closure: r.force_closure,
            quality: p.num(r.quality),
            q_enclosure: r.q_enclosure.map(Num::exact),
            upper_bound: p.upper(r.upper_bound),
            certified: r.certified,
            capped: r.capped,
            tol: r.tol,
            contacts: r
                .contacts
                .iter()
                .zip(&clear)
                .map(|(c, k)| ContactJson {
                    edge: c.edge,
                    at: p.num(c.at),
                    point: p.point(c.point),
                    corner_distance: p.opt(k.corner),
                    nearest_contact: p.opt(k.contact),
                    alpha: p.num(c.alpha),
                    tau: p.num(c.tau),
                })
                .collect(),
            edge_sets: EdgeSetsJson {
                total: r.edge_sets.total,
                examined: r.edge_sets.examined,
                pruned: r.edge_sets.pruned,
            },
            boxes: r.boxes,
            top: r
                .top
                .iter()
                .map(|t| TopJson {
                    edges: t.edges,
                    quality: p.num(t.quality),
                    q_enclosure: t.q_enclosure.map(Num::exact),
                    upper_bound: p.upper(t.upper_bound),
                    certified: t.certified,
                })
                .collect(),
            regions: r.regions.as_ref().map(|g| RegionsJson {
                fraction: p.num(g.fraction),
                min_quality: p.num(g.min_quality),
                min_quality_lo: Num::exact(g.min_quality_lo),
                segments: g
                    .segments
                    .iter()
                    .map(|s| SegmentJson {
                        edge: s.edge,
                        at_min: p.num(s.at_min),
                        at_max: p.num(s.at_max),
                    })
                    .collect(),
            }),
            lambda: p.size(self.loaded.problem.lambda),
            center: p.point(self.loaded.problem.center_point()),
            margin: p.num(self.loaded.problem.margin),
            separation: p.num(self.loaded.problem.separation),
            corner_angle: p.num(self.loaded.problem.corner_angle.to_degrees()),
            seconds: self.timings.then_some(self.seconds),
            outline: self.loaded.outline.as_ref(),
            warnings: point_rounding(
                &self.loaded.problem.polygon,
                &r.contacts
                    .iter()
                    .map(|c| (c.edge, c.at))
                    .collect::<Vec<_>>(),
                "contact",
            )
            .into_iter()
            .collect(),
        };
        // Writing into a Vec cannot fail.
        let _ = serde_json::to_writer(&mut *out, &rec);
        out.push(b'\n');
    }

    /// The text report, numbers with `prec` decimals (timings included); columns as wide as
    /// their widest number.
    fn to_table(&self, prec: u32) -> String {
        let f = fmt_num(prec);
        let up = fmt_upper(prec);
        let r = &self.result;
        let mut o = String::new();
        let _ = writeln!(
            o,
            "grasp4 synth: {}",
            title(self.file, self.loaded.name.as_deref())
        );
        if r.force_closure {
            let clear = self.clearances();
            let opt = |x: Option<f64>| x.map_or("-".to_string(), &f);
            let mut rows = vec![cells([
                "finger", "edge", "at", "point", "alpha", "tau", "corner", "contact",
            ])];
            for (i, (c, k)) in r.contacts.iter().zip(&clear).enumerate() {
                rows.push(vec![
                    (i + 1).to_string(),
                    c.edge.to_string(),
                    f(c.at),
                    format!("({}, {})", f(c.point[0]), f(c.point[1])),
                    f(c.alpha),
                    f(c.tau),
                    opt(k.corner),
                    opt(k.contact),
                ]);
            }
            for l in columns(&rows, &[6, 4, 8, 20, 10, 10, 10, 10]) {
                let _ = writeln!(o, "{l}");
            }
            let sz = &self.loaded.problem;
            let _ = writeln!(
                o,
                "  margin {} from corners (turning > {:.1} deg), separation {}",
                f(sz.margin),
                sz.corner_angle.to_degrees(),
                f(sz.separation)
            );
            let _ = writeln!(
                o,
                "  Q = {}  (proven in [{:e}, {:e}])",
                f(r.quality),
                r.q_enclosure[0],
                r.q_enclosure[1]
            );
        } else {
            let _ = writeln!(o, "  no force-closure grasp on the usable edges");
        }
        let gap = r.upper_bound - r.q_enclosure[0];
        let cert = if r.certified {
            "certified"
        } else if r.capped {
            "NOT certified, stopped at the box budget"
        } else {
            "NOT certified"
        };
        let _ = writeln!(
            o,
            "  upper bound = {}, proven  ({cert}: gap {:.1e} {} tol {:.1e})",
            up(r.upper_bound),
            gap,
            if gap <= r.tol { "<=" } else { ">" },
            r.tol
        );
        let _ = writeln!(
            o,
            "  edge multisets: {} total, {} examined, {} {}; {} boxes; {:.2} ms",
            r.edge_sets.total,
            r.edge_sets.examined,
            r.edge_sets.pruned,
            if r.capped {
                "not opened (pruned or still queued at the budget)"
            } else {
                "pruned"
            },
            r.boxes,
            self.seconds * 1e3
        );
        if !r.top.is_empty() {
            let _ = writeln!(
                o,
                "  best distinct edge multisets (each certified over the ones not listed above it):"
            );
            for t in &r.top {
                let _ = writeln!(
                    o,
                    "    {:?}  Q = {}  (upper bound {}{})",
                    t.edges,
                    f(t.quality),
                    up(t.upper_bound),
                    if t.certified { "" } else { ", not certified" }
                );
            }
        }
        if let Some(g) = &r.regions {
            let _ = writeln!(
                o,
                "  regions (every placement inside keeps Q >= {} x Q; minimum {}, proven >= {:e}):",
                g.fraction,
                f(g.min_quality),
                g.min_quality_lo
            );
            for s in &g.segments {
                let _ = writeln!(
                    o,
                    "    edge {:>3}: at in [{}, {}]",
                    s.edge,
                    f(s.at_min),
                    f(s.at_max)
                );
            }
        }
        if let Some(note) = self.loaded.outline.as_ref() {
            o.push_str(&crate::cli::drawing::outline_summary(note));
        }
        let _ = writeln!(o);
        o
    }
}

/// The `synth` record's JSON Schema.
pub fn schema(g: &mut SchemaGenerator) -> Schema {
    g.root_schema_for::<SynthJson<'static>>()
}
