//! Output: the solved record ([`Solved`], [`Report`], [`GraspReport`]) written as JSON here
//! (one object per input, stable key order) and as a text table in [`table`].
//!
//! The JSON records are `#[derive(Serialize)]` structs whose fields are in the documented order,
//! written straight to the output buffer; `--precision` rounding happens as each number is
//! written ([`Num`]), so no intermediate `serde_json::Value` tree is built.

pub mod csv;
mod report;
pub mod synth;
mod table;
pub use csv::write_error_csv;
use report::Ctx;
pub use report::{GraspReport, Report, Solved};
pub use table::write_error_table;
pub(crate) use table::{cells, columns, fmt_num, fmt_upper, title};

use crate::cli::answer::Answer;
use crate::cli::input::{Kind, Loaded, LoadedGrasp};
use grasp4::geometry::fingers::{Clearance, Corners, clearances, point_rounding, violations};
use grasp4::interval::Interval;
use grasp4::method::any_edge::{self, Ranked};
use grasp4::method::cases::{PaperCandidate, Step};
use grasp4::method::quality::{self, QualityReport};
use grasp4::method::solver::{self, Candidate, Outcome, Solution, Source};
use grasp4::method::verify::{self, Verification};
use grasp4::method::wrench::Wrench;
use grasp4::problem::FourthFinger;
use grasp4::problem::{Contact, PolygonProblem, Prepared};
use schemars::{JsonSchema, Schema, SchemaGenerator, json_schema};
use serde::Serialize;
use serde::ser::{SerializeSeq, SerializeStruct, Serializer};
use std::borrow::Cow;
use std::fmt::{self, Write as _};

/// Output formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// One JSON object per input (JSON Lines for several).
    Json,
    /// A readable report.
    Table,
    /// One row per input under a header, fixed columns (docs/formats.md).
    Csv,
}

/// `--precision`: the scale `10^N` by which numbers are rounded, or none; and the scale of
/// lengths in the record being written (see [`Precision::with_unit`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Precision(Option<f64>, f64);

/// Values within this many ulps of their scale from 0 are written as 0: they are 0 up to
/// rounding (`cos(π/2)` = 6.1e-17 for an internal bound meant as 0; a torque of −5.6e-17).
/// Dimensionless values (qualities, torques over λ, angles, `at`, distances) have scale 1;
/// lengths (points, λ) the record's [`Precision::with_unit`], so that the snapping does not
/// depend on the unit a part is drawn in.
pub(crate) const ZERO_ULPS: f64 = 4.0;

/// `x`, or 0 when it is within [`ZERO_ULPS`] ulps of `scale` from 0 (and never −0).
pub(crate) fn snap(x: f64, scale: f64) -> f64 {
    if x.abs() <= ZERO_ULPS * f64::EPSILON * scale {
        0.0
    } else {
        x
    }
}

impl Precision {
    /// Rounding to `decimals` places, or none.
    pub fn new(decimals: Option<u32>) -> Self {
        Precision(decimals.map(|d| 10f64.powi(d as i32)), 1.0)
    }

    /// The same rounding, with `unit` (> 0; the largest coordinate magnitude of the record's
    /// points, say) as the scale of lengths.
    pub fn with_unit(self, unit: f64) -> Self {
        let unit = if unit.is_finite() && unit > 0.0 {
            unit
        } else {
            1.0
        };
        Precision(self.0, unit)
    }

    /// A dimensionless number.
    pub(crate) fn num(self, x: f64) -> Num {
        Num(snap(x, 1.0), self.0)
    }

    /// A length (scale: the unit).
    pub(crate) fn length(self, x: f64) -> Num {
        Num(snap(x, self.1), self.0)
    }

    /// A positive length of the part itself (λ): rounded to the precision, never snapped to 0
    /// (the snapping scale of lengths is the size of the coordinates, which far from the
    /// origin is far larger than the part: λ = 0.41 at 10¹⁵ was written as 0).
    pub(crate) fn size(self, x: f64) -> Num {
        Num(x, self.0)
    }

    /// A proven upper bound: rounded *up* to the precision (never snapped to 0), so that the
    /// number written is still an upper bound; see [`ceil_decimal`].
    pub(crate) fn upper(self, x: f64) -> Num {
        match self.0 {
            Some(scale) => Num(ceil_decimal(x, scale).unwrap_or(x), None),
            None => Num(x, None),
        }
    }

    pub(crate) fn opt(self, x: Option<f64>) -> Option<Num> {
        x.map(|x| self.num(x))
    }

    /// A point (its coordinates are lengths).
    pub(crate) fn point(self, p: [f64; 2]) -> [Num; 2] {
        [self.length(p[0]), self.length(p[1])]
    }

    fn interval(self, i: Interval) -> Iv {
        Iv {
            min: self.num(i.min),
            max: self.num(i.max),
        }
    }
}

/// `x` rounded up to a multiple of `1/scale` (`scale` = 10^N, N ≤ 22, so exact): the double
/// nearest to the decimal k/10^N with k = ⌈x·10^N⌉, which is ≥ x as a real number, so that
/// the double read back from its shortest decimal (JSON, CSV) or written with N decimals
/// (tables) is never below `x`. `None` when x is not finite or k is not exact in a double
/// (|x|·10^N ≥ 2^52; the value is then written unrounded).
///
/// k: t = fl(fl(x·s)·(1 ± 4ε)) moves fl(x·s) away from below x·s (two roundings of at most ε/2
/// each are absorbed by the 4ε nudge), so ⌈t⌉ ≥ t > x·s; k/s is then correctly rounded, and
/// rounding is monotone, so fl(k/s) ≥ x.
pub(crate) fn ceil_decimal(x: f64, scale: f64) -> Option<f64> {
    if !x.is_finite() || !(1.0..=1e22).contains(&scale) {
        return None;
    }
    if x == 0.0 {
        return Some(0.0);
    }
    let xs = x * scale;
    let nudge = if xs > 0.0 {
        1.0 + 4.0 * f64::EPSILON
    } else {
        1.0 - 4.0 * f64::EPSILON
    };
    let k = (xs * nudge).ceil();
    if k.is_nan() || k.abs() >= 2f64.powi(52) {
        return None;
    }
    let r = k / scale;
    Some(if r == 0.0 { 0.0 } else { r })
}

/// The largest coordinate magnitude of `points` (the unit of a record's lengths).
pub(crate) fn unit_of<'a>(points: impl IntoIterator<Item = &'a [f64; 2]>) -> f64 {
    points
        .into_iter()
        .flat_map(|p| [p[0].abs(), p[1].abs()])
        .filter(|x| x.is_finite())
        .fold(0.0, f64::max)
}

/// A number as written: null when not finite, −0 as 0, rounded to the precision (a value whose
/// rounding overflows is written unrounded); values that are 0 up to rounding are already
/// snapped to 0 ([`snap`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Num(f64, Option<f64>);

impl Num {
    /// `x` exactly as computed: never rounded to `--precision` nor snapped to 0 (the ends of a
    /// proven enclosure, which rounding could move inside).
    pub(crate) fn exact(x: f64) -> Num {
        Num(x, None)
    }
}

impl Serialize for Num {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let x = self.0;
        if !x.is_finite() {
            return s.serialize_none();
        }
        let mut x = if x == 0.0 { 0.0 } else { x };
        if let Some(scale) = self.1 {
            let r = (x * scale).round() / scale;
            if r.is_finite() {
                x = if r == 0.0 { 0.0 } else { r };
            }
        }
        s.serialize_f64(x)
    }
}

/// As [`Num`] serialises: a number, or null when not finite.
impl JsonSchema for Num {
    fn schema_name() -> Cow<'static, str> {
        "Num".into()
    }

    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({
            "description": "A number (rounded to --precision), or null when not finite.",
            "type": ["number", "null"]
        })
    }
}

/// The `mode` of a record.
fn mode_schema(_: &mut SchemaGenerator) -> Schema {
    json_schema!({ "enum": ["polygon", "wrench"] })
}

#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
struct Iv {
    min: Num,
    max: Num,
}

#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
struct ContactJson {
    edge: usize,
    at: Num,
    point: [Num; 2],
}

#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
struct BoundJson {
    value: Num,
    pair: [usize; 2],
    opposite: usize,
}

#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
struct DistancesJson {
    d1: Num,
    d2: Num,
    d3: Num,
    d0: Num,
}

/// One finger: `finger`, in polygon mode `edge`, `at`, `point` (null when unknown), `alpha`,
/// `tau`.
struct FingerJson {
    finger: usize,
    contact: Option<(usize, Option<Num>, Option<[Num; 2]>)>,
    /// Polygon mode: the distance along the boundary to the nearest corner and in the plane to
    /// the nearest other contact (null when there is none, or the contact is unknown).
    clearance: Option<(Option<Num>, Option<Num>)>,
    alpha: Num,
    tau: Option<Num>,
}

impl Serialize for FingerJson {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let n = if self.contact.is_some() { 8 } else { 3 };
        let mut st = s.serialize_struct("Finger", n)?;
        st.serialize_field("finger", &self.finger)?;
        if let Some((edge, at, point)) = &self.contact {
            st.serialize_field("edge", edge)?;
            st.serialize_field("at", at)?;
            st.serialize_field("point", point)?;
            if let Some((corner, contact)) = &self.clearance {
                st.serialize_field("corner_distance", corner)?;
                st.serialize_field("nearest_contact", contact)?;
            }
        }
        st.serialize_field("alpha", &self.alpha)?;
        st.serialize_field("tau", &self.tau)?;
        st.end()
    }
}

/// As [`FingerJson`] serialises: `edge`, `at` and `point` together (polygon mode) or none.
impl JsonSchema for FingerJson {
    fn schema_name() -> Cow<'static, str> {
        "FingerJson".into()
    }

    fn json_schema(g: &mut SchemaGenerator) -> Schema {
        let num = g.subschema_for::<Num>();
        let point = g.subschema_for::<[Num; 2]>();
        json_schema!({
            "description": "One finger (numbered from 1): in polygon mode its contact `edge`, `at` and `point` (null when unknown) and, in `solve` records, its `corner_distance` (along the boundary to the nearest corner; null without corners or contact) and `nearest_contact` (in the plane to the nearest other known contact), then `alpha` and `tau` (null when unknown).",
            "type": "object",
            "properties": {
                "finger": { "type": "integer", "minimum": 1 },
                "edge": { "type": "integer", "minimum": 0 },
                "at": { "anyOf": [num.clone(), { "type": "null" }] },
                "point": { "anyOf": [point, { "type": "null" }] },
                "corner_distance": { "anyOf": [num.clone(), { "type": "null" }] },
                "nearest_contact": { "anyOf": [num.clone(), { "type": "null" }] },
                "alpha": num.clone(),
                "tau": { "anyOf": [num, { "type": "null" }] }
            },
            "required": ["finger", "alpha", "tau"],
            "dependentRequired": {
                "edge": ["at", "point"],
                "at": ["edge", "point"],
                "point": ["edge", "at"]
            },
            "additionalProperties": false
        })
    }
}

fn fixed_finger(finger: usize, c: Option<&Contact>, w: Wrench, p: Precision) -> FingerJson {
    FingerJson {
        finger,
        contact: c.map(|c| (c.edge, Some(p.num(c.at)), Some(p.point(c.point)))),
        clearance: None,
        alpha: p.num(w.alpha),
        tau: Some(p.num(w.tau)),
    }
}

/// The names of candidates and steps, for faces 0..3, made once.
struct Names {
    stationary: [String; 3],
    crossing: [[String; 3]; 3],
    level: [String; 3],
    prime: [[String; 3]; 3],
    second: [[String; 3]; 3],
    max: [String; 3],
}

fn names() -> &'static Names {
    static NAMES: std::sync::OnceLock<Names> = std::sync::OnceLock::new();
    NAMES.get_or_init(|| {
        let one = |f: &dyn Fn(usize) -> String| [f(0), f(1), f(2)];
        let two =
            |f: &dyn Fn(usize, usize) -> String| [0, 1, 2].map(|a| [f(a, 0), f(a, 1), f(a, 2)]);
        Names {
            stationary: one(&|p| Named(Source::Stationary(p)).to_string()),
            crossing: two(&|p, q| Named(Source::Crossing(p, q)).to_string()),
            level: one(&|p| Named(Source::Level(p)).to_string()),
            prime: two(&|j, k| Named(Step::Prime(j, k)).to_string()),
            second: two(&|i, j| Named(Step::Second(i, j)).to_string()),
            max: one(&|k| Named(Step::Max(k)).to_string()),
        }
    })
}

/// A candidate's source or a procedure step, named as the records spell it: the names are made
/// once ([`names`]) and served from there, formatted only when out of range.
trait Name: Copy {
    /// The name made once, if there is one.
    fn cached(self) -> Option<&'static str>;
    /// The name, formatted.
    fn write(self, f: &mut fmt::Formatter) -> fmt::Result;
}

impl Name for Source {
    fn cached(self) -> Option<&'static str> {
        let n = names();
        match self {
            Source::End => Some("end"),
            Source::Stationary(p) => n.stationary.get(p).map(String::as_str),
            Source::Crossing(p, q) => n.crossing.get(p)?.get(q).map(String::as_str),
            Source::Level(p) => n.level.get(p).map(String::as_str),
        }
    }

    fn write(self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            Source::End => f.write_str("end"),
            Source::Stationary(p) => write!(f, "dD{}/dtau4=0", p + 1),
            Source::Crossing(p, q) => write!(f, "D{}=D{}", p + 1, q + 1),
            Source::Level(p) => write!(f, "D{}=plateau", p + 1),
        }
    }
}

impl Name for Step {
    fn cached(self) -> Option<&'static str> {
        let n = names();
        match self {
            Step::Prime(j, k) => n.prime.get(j)?.get(k).map(String::as_str),
            Step::Second(i, j) => n.second.get(i)?.get(j).map(String::as_str),
            Step::Max(k) => n.max.get(k).map(String::as_str),
        }
    }

    fn write(self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            Step::Prime(j, k) => write!(f, "tau4' : D{}=D{}", j + 1, k + 1),
            Step::Second(i, j) => write!(f, "tau4'': D{}=D{}", i + 1, j + 1),
            Step::Max(k) => write!(f, "tau4'''': dD{}/dtau4=0", k + 1),
        }
    }
}

/// A [`Name`] for printing and for JSON.
#[derive(Clone, Copy)]
struct Named<T>(T);

impl<T: Name> fmt::Display for Named<T> {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        self.0.write(f)
    }
}

impl<T: Name> Serialize for Named<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.0.cached() {
            Some(name) => s.serialize_str(name),
            None => s.collect_str(self),
        }
    }
}

/// As `Named<Source>` serialises: `end`, `dDp/dtau4=0`, `Dp=Dq` or `Dp=plateau`.
impl JsonSchema for Named<Source> {
    fn schema_name() -> Cow<'static, str> {
        "Source".into()
    }

    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({
            "description": "Where a candidate comes from: an end of the range, a stationary point of Dp, a crossing Dp = Dq, or Dp meeting the plateau.",
            "type": "string",
            "pattern": "^(end|dD[1-9][0-9]*/dtau4=0|D[1-9][0-9]*=D[1-9][0-9]*|D[1-9][0-9]*=plateau)$"
        })
    }
}

/// As `Named<Step>` serialises: the steps of the paper's procedure (§IV).
impl JsonSchema for Named<Step> {
    fn schema_name() -> Cow<'static, str> {
        "Step".into()
    }

    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({
            "description": "A step of the paper's procedure: tau4' : Dj=Dk, tau4'': Di=Dj or tau4'''': dDk/dtau4=0.",
            "type": "string",
            "pattern": "^(tau4' : D[1-9][0-9]*=D[1-9][0-9]*|tau4'': D[1-9][0-9]*=D[1-9][0-9]*|tau4'''': dD[1-9][0-9]*/dtau4=0)$"
        })
    }
}

fn source(s: Source) -> String {
    Named(s).to_string()
}

#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
struct CandidateJson {
    source: Named<Source>,
    tau: Num,
    quality: Num,
}

/// Library values that have a JSON form at a precision.
trait ToJson {
    /// The JSON form.
    type Json: Serialize;
    /// Converts, rounding to `p`.
    fn to_json(&self, p: Precision) -> Self::Json;
}

/// A slice serialised element by element (nothing is collected first).
struct SeqJson<'r, T>(&'r [T], Precision);

impl<T: ToJson> Serialize for SeqJson<'_, T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(self.0.len()))?;
        for c in self.0 {
            seq.serialize_element(&c.to_json(self.1))?;
        }
        seq.end()
    }
}

/// As [`SeqJson`] serialises: an array of the elements' JSON form.
impl<T: ToJson> JsonSchema for SeqJson<'_, T>
where
    T::Json: JsonSchema,
{
    fn schema_name() -> Cow<'static, str> {
        format!("Array_of_{}", T::Json::schema_name()).into()
    }

    fn json_schema(g: &mut SchemaGenerator) -> Schema {
        Vec::<T::Json>::json_schema(g)
    }

    fn inline_schema() -> bool {
        true
    }
}

impl ToJson for Candidate {
    type Json = CandidateJson;
    fn to_json(&self, p: Precision) -> CandidateJson {
        CandidateJson {
            source: Named(self.source),
            tau: p.num(self.tau),
            quality: p.num(self.quality),
        }
    }
}

#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
struct StepJson {
    step: Named<Step>,
    tau: Num,
    quality: Num,
    in_r_fc: bool,
}

impl ToJson for PaperCandidate {
    type Json = StepJson;
    fn to_json(&self, p: Precision) -> StepJson {
        StepJson {
            step: Named(self.step),
            tau: p.num(self.tau),
            quality: p.num(self.q),
            in_r_fc: self.in_range,
        }
    }
}

#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
struct PaperJson<'r> {
    tau: Num,
    quality: Num,
    agrees: bool,
    steps: SeqJson<'r, PaperCandidate>,
}

#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
struct RankedJson {
    edge: usize,
    force_closure: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    reason: Option<&'static str>,
    tau: Option<Num>,
    quality: Num,
    /// The fourth contact's distance along the boundary to the nearest corner (null without a
    /// grasp or without corners).
    corner_distance: Option<Num>,
    /// The fourth contact's distance in the plane to the nearest fixed contact (null without a
    /// grasp).
    nearest_contact: Option<Num>,
}

impl ToJson for Ranked {
    type Json = RankedJson;
    fn to_json(&self, p: Precision) -> RankedJson {
        RankedJson {
            edge: self.edge,
            force_closure: self.force_closure,
            reason: self.reason.map(|r| r.describe()),
            tau: p.opt(self.tau),
            quality: p.num(self.quality),
            corner_distance: None,
            nearest_contact: None,
        }
    }
}

/// The `solve` record, fields in the documented order.
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields, rename = "SolveRecord")]
struct SolveJson<'r> {
    file: &'r str,
    /// With `--lines` only: the input's line (1-based).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(with = "u64", range(min = 1))]
    line: Option<u64>,
    name: Option<&'r str>,
    #[schemars(schema_with = "mode_schema")]
    mode: &'static str,
    force_closure: bool,
    reason: Option<&'static str>,
    #[schemars(range(min = 1, max = 4))]
    case: Option<u8>,
    tau: Option<Num>,
    quality: Num,
    contact: Option<ContactJson>,
    r_fc: Option<Iv>,
    r_edge: Iv,
    feasible: Option<Iv>,
    plateau: Option<Iv>,
    q_f: Num,
    q_f_pair: Option<[usize; 2]>,
    internal_bound: Option<BoundJson>,
    fixed_face: Option<Num>,
    distances: Option<DistancesJson>,
    fingers: [FingerJson; 4],
    /// Polygon mode only.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(with = "Num")]
    lambda: Option<Num>,
    /// Polygon mode only.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(with = "[Num; 2]")]
    center: Option<[Num; 2]>,
    /// Polygon mode only: the fingers' size used (`corner_angle` in degrees).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(with = "SizeJson")]
    finger_size: Option<SizeJson>,
    /// Polygon mode only: the pieces of R_edge that keep the separation from the fixed
    /// fingers (R_edge itself when it binds nowhere).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(with = "Vec<Iv>")]
    pieces: Option<Vec<Iv>>,
    /// Polygon mode only: what the given fingers violate of the margin and the separation
    /// (they are used as given).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(with = "Vec<String>")]
    warnings: Option<Vec<String>>,
    candidates: SeqJson<'r, Candidate>,
    paper: Option<PaperJson<'r>>,
    /// With `fourth.edge = "any"` only.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(with = "Vec<RankedJson>")]
    ranking: Option<Vec<RankedJson>>,
    /// `--fourth-edge` given for a wrench-mode problem: why it did not apply (the problem is
    /// solved as given).
    #[serde(skip_serializing_if = "Option::is_none")]
    fourth_edge_option: Option<&'static str>,
    /// An imported outline's source, units, tolerances and part (`outline = "part.dxf"`).
    #[serde(skip_serializing_if = "Option::is_none")]
    outline: Option<&'r serde_json::Value>,
    #[serde(skip_serializing_if = "Option::is_none")]
    verified: Option<VerifiedJson>,
}

/// The fingers' size: `margin` and `separation` in object units, `corner_angle` in degrees.
#[derive(Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub(crate) struct SizeJson {
    pub(crate) margin: Num,
    pub(crate) separation: Num,
    pub(crate) corner_angle: Num,
}

/// `verified` (with `--verify`): what the interval bisection proved. Not rounded by
/// `--precision` (the bounds are the proof's own doubles).
#[derive(Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
struct VerifiedJson {
    verified: bool,
    eps: f64,
    q_enclosure: [f64; 2],
    upper_bound: f64,
    boxes: usize,
    tau_in_range: Option<bool>,
    better: Option<f64>,
}

/// The record of a bad input in a batch: every key is always there (null when unknown), so
/// that a script can group errors by `field` or `line` without reading the message.
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields, rename = "ErrorRecord")]
pub struct ErrorInfo<'r> {
    /// The input's path as typed (or relative to `--relative-to`).
    pub file: &'r str,
    /// With `--lines`, the input's line (1-based); else the line the error points at, when the
    /// parser gives one.
    #[schemars(range(min = 1))]
    pub line: Option<u64>,
    /// The column the error points at (1-based), when the parser gives one.
    #[schemars(range(min = 1))]
    pub column: Option<u64>,
    /// The input field at fault (`fingers[0].at`, `fourth.edge`, `colour`), when known.
    pub field: Option<&'r str>,
    /// The problem's `name`, when the input parses far enough to have one.
    pub name: Option<&'r str>,
    /// What is wrong (the message also printed on stderr).
    pub error: &'r str,
}

/// Appends the JSON error record of a bad input (and a newline) to `out`.
pub fn write_error_json(info: &ErrorInfo, out: &mut Vec<u8>) {
    // Writing to a `Vec` cannot fail, and these types always serialize.
    let _ = serde_json::to_writer(&mut *out, info);
    out.push(b'\n');
}

/// The record of one good input, in either format.
pub trait Record {
    /// Appends the JSON record (one line, stable key order; `line` after `file` for a JSON
    /// Lines record).
    fn write_json(&self, line: Option<u64>, p: Precision, out: &mut Vec<u8>);
    /// The text report, numbers with `prec` decimals.
    fn to_table(&self, prec: u32) -> String;
    /// Appends the CSV row (and a newline).
    fn write_csv(&self, line: Option<u64>, p: Precision, out: &mut Vec<u8>);
    /// What the batch counts (and the exit code).
    fn answer(&self) -> Answer;
}

/// The `quality` record, fields in the documented order.
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields, rename = "QualityRecord")]
struct GraspJson<'r> {
    file: &'r str,
    /// With `--lines` only: the input's line (1-based).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(with = "u64", range(min = 1))]
    line: Option<u64>,
    name: Option<&'r str>,
    #[schemars(schema_with = "mode_schema")]
    mode: &'static str,
    /// Read from a record of this command (`solve` or `synth`), re-evaluated; absent for a
    /// problem file.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(with = "String", regex(pattern = "^(solve|synth)$"))]
    from: Option<&'static str>,
    force_closure: bool,
    quality: Num,
    face: Vec<usize>,
    normal: Option<[Num; 3]>,
    q_f: Num,
    fingers: Vec<FingerJson>,
}

/// The `solve` record's JSON Schema.
pub fn schema_solve(g: &mut SchemaGenerator) -> Schema {
    g.root_schema_for::<SolveJson<'static>>()
}

/// The `quality` record's JSON Schema.
pub fn schema_quality(g: &mut SchemaGenerator) -> Schema {
    g.root_schema_for::<GraspJson<'static>>()
}

/// The JSON Schema of a bad input's error record.
pub fn schema_error(g: &mut SchemaGenerator) -> Schema {
    g.root_schema_for::<ErrorInfo<'static>>()
}

#[cfg(test)]
mod tests {
    use super::*;
    use grasp4_testkit::rng::Rng;
    use std::cmp::Ordering;

    /// The exact order of two decimals written as `[-]digits.digits` (an independent check:
    /// no floating point).
    fn cmp_decimal(a: &str, b: &str) -> Ordering {
        let neg = |s: &str| s.starts_with('-');
        let (na, nb) = (neg(a), neg(b));
        let abs = |s: &str| {
            let s = s.trim_start_matches('-');
            let (i, f) = s.split_once('.').unwrap_or((s, ""));
            let i = i.trim_start_matches('0').to_string();
            (i, f.trim_end_matches('0').to_string())
        };
        let mag = |a: &str, b: &str| {
            let ((ia, fa), (ib, fb)) = (abs(a), abs(b));
            ia.len().cmp(&ib.len()).then(ia.cmp(&ib)).then_with(|| {
                let w = fa.len().max(fb.len());
                format!("{fa:0<w$}").cmp(&format!("{fb:0<w$}"))
            })
        };
        let zero = |s: &str| abs(s) == (String::new(), String::new());
        match (na && !zero(a), nb && !zero(b)) {
            (false, false) => mag(a, b),
            (true, true) => mag(b, a),
            (true, false) => Ordering::Less,
            (false, true) => Ordering::Greater,
        }
    }

    #[test]
    fn ceil_decimal_never_writes_below_the_bound_and_rounds_by_at_most_one_step() {
        let mut rng = Rng::new(0x5eed_ce11);
        let mut cases = vec![0.4553436983725763, 0.1, 0.3, 1.0, 1e-17, -1e-17, 2.5, -2.5];
        let n_cases = if cfg!(debug_assertions) { 300 } else { 2_000 };
        for _ in 0..n_cases {
            let m = rng.range(-1.0, 1.0) * 10f64.powi(rng.below(25) as i32 - 12);
            let m = if m.abs() < 1e-17 { 1e-17 } else { m };
            cases.push(m);
            // Values on or next to a decimal grid point, the hard cases.
            let d = rng.below(12) as i32;
            let g = (rng.range(-1e6, 1e6)).round() / 10f64.powi(d);
            cases.extend([g, g.next_up(), g.next_down()]);
        }
        for &x in &cases {
            for n in 0..=15u32 {
                let scale = 10f64.powi(n as i32);
                let Some(r) = ceil_decimal(x, scale) else {
                    assert!(x.abs() * scale >= 2f64.powi(51), "{x} at {n}: refused");
                    continue;
                };
                // Exact: every |x| ≥ 1e-17 here has fewer than 200 binary-fraction digits.
                let exact = format!("{x:.200}");
                // The double written (shortest round trip, as JSON and CSV write it) and the
                // table's n decimals are both ≥ x as decimals.
                for shown in [format!("{r:.200}"), format!("{r:.0$}", n as usize)] {
                    assert_ne!(
                        cmp_decimal(&shown, &exact),
                        Ordering::Less,
                        "{x} at {n} decimals: {shown} below"
                    );
                }
                assert_eq!(r.to_string().parse::<f64>().unwrap(), r);
                // At most one step of 10^-n above (plus the double's own rounding).
                assert!(r - x <= 1.0 / scale * (1.0 + 1e-9) + 8.0 * f64::EPSILON * x.abs());
            }
        }
    }
}
