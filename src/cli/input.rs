//! Reading problems (TOML or JSON) into the library's types. All I/O-format knowledge lives
//! here; the library never sees text.
//!
//! Unknown keys, wrong types and malformed text are rejected by the parser, whose message gives
//! the line and column; semantic errors name the field (`fingers[1].at`: fingers numbered from
//! 1, as in the records) and give the line and column of its value
//! ([`crate::cli::position::ValueError`]).

use crate::cli::failure::{InputError, toml_position};
pub use crate::cli::position::InputFormat;
use anyhow::{Result, anyhow, bail};
use grasp4::error::{Error, ErrorKind};
use grasp4::geometry::fingers::FingerSize;
use grasp4::geometry::polygon::Polygon;
use grasp4::method::any_edge;
use grasp4::method::wrench::Wrench;
use grasp4::problem::FourthFinger;
use grasp4::problem::{self, Contact, ContactSpec, Lambda, PolygonProblem, Prepared};
use schemars::{JsonSchema, Schema, SchemaGenerator, json_schema};
use serde::Deserialize;
use serde::de::{self, Deserializer, IgnoredAny, Visitor};
use std::borrow::Cow;
use std::fmt;

/// `lambda`: a number or `"gyration"`.
#[derive(Debug, Clone, Copy)]
struct RawLambda(Lambda);

impl<'de> Deserialize<'de> for RawLambda {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = RawLambda;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number > 0 or \"gyration\"")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawLambda, E> {
                Ok(RawLambda(Lambda::Value(v)))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawLambda, E> {
                Ok(RawLambda(Lambda::Value(v as f64)))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawLambda, E> {
                Ok(RawLambda(Lambda::Value(v as f64)))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawLambda, E> {
                if v == "gyration" {
                    Ok(RawLambda(Lambda::Gyration))
                } else {
                    Err(E::invalid_value(de::Unexpected::Str(v), &self))
                }
            }
        }
        d.deserialize_any(V)
    }
}

/// The schema of what [`RawLambda`]'s hand-written `Deserialize` accepts.
impl JsonSchema for RawLambda {
    fn schema_name() -> Cow<'static, str> {
        "Lambda".into()
    }

    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({
            "description": "The length λ that divides torques (paper §II-A): a number > 0, or \"gyration\" (the default: the polygon's radius of gyration about its centroid).",
            "anyOf": [{ "type": "number" }, { "const": "gyration" }]
        })
    }
}

/// `[x, y]`: exactly two numbers. (`[f64; 2]` would do for JSON, but the TOML parser lets it
/// silently drop a third element, so `[1, 0, 5]` was read as `[1, 0]`.)
#[derive(Debug, Clone, Copy)]
struct Pair([f64; 2]);

impl<'de> Deserialize<'de> for Pair {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Pair;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an array of 2 numbers")
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, mut seq: A) -> Result<Pair, A::Error> {
                let x: f64 = seq
                    .next_element()?
                    .ok_or_else(|| de::Error::invalid_length(0, &self))?;
                let y: f64 = seq
                    .next_element()?
                    .ok_or_else(|| de::Error::invalid_length(1, &self))?;
                let mut n = 2;
                while seq.next_element::<IgnoredAny>()?.is_some() {
                    n += 1;
                }
                if n != 2 {
                    return Err(de::Error::invalid_length(n, &self));
                }
                Ok(Pair([x, y]))
            }
        }
        d.deserialize_seq(V)
    }
}

/// The schema of what [`Pair`]'s hand-written `Deserialize` accepts.
impl JsonSchema for Pair {
    fn schema_name() -> Cow<'static, str> {
        "Pair".into()
    }

    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({
            "type": "array",
            "items": { "type": "number" },
            "minItems": 2,
            "maxItems": 2
        })
    }
}

fn pair(p: Option<Pair>) -> Option<[f64; 2]> {
    p.map(|p| p.0)
}

/// `fourth.edge`: an index or `"any"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EdgeSel {
    /// One edge.
    Index(usize),
    /// Every edge (the best one wins).
    Any,
}

impl std::str::FromStr for EdgeSel {
    type Err = String;

    /// `--fourth-edge`: `any` or an edge index.
    fn from_str(s: &str) -> Result<Self, String> {
        if s == "any" {
            return Ok(EdgeSel::Any);
        }
        if let Ok(n) = s.parse::<i128>()
            && n < 0
        {
            return Err(format!(
                "edges are numbered from 0 (edge i joins vertex i to vertex i+1), so {s} is not \
                 an edge: give an index 0..n-1 of the polygon's n edges, or \"any\""
            ));
        }
        s.parse::<usize>()
            .map(EdgeSel::Index)
            .map_err(|_| format!("expected an edge index (integer >= 0) or \"any\", got {s:?}"))
    }
}

impl<'de> Deserialize<'de> for EdgeSel {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = EdgeSel;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an edge index (integer >= 0) or \"any\"")
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<EdgeSel, E> {
                usize::try_from(v)
                    .map(EdgeSel::Index)
                    .map_err(|_| E::invalid_value(de::Unexpected::Signed(v), &self))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<EdgeSel, E> {
                usize::try_from(v)
                    .map(EdgeSel::Index)
                    .map_err(|_| E::invalid_value(de::Unexpected::Unsigned(v), &self))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<EdgeSel, E> {
                if v == "any" {
                    Ok(EdgeSel::Any)
                } else {
                    Err(E::invalid_value(de::Unexpected::Str(v), &self))
                }
            }
        }
        d.deserialize_any(V)
    }
}

/// The schema of what [`EdgeSel`]'s hand-written `Deserialize` accepts.
impl JsonSchema for EdgeSel {
    fn schema_name() -> Cow<'static, str> {
        "EdgeSel".into()
    }

    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({
            "description": "An edge index (edge i joins vertex i to vertex i+1), or \"any\": try every edge and report the best.",
            "anyOf": [{ "type": "integer", "minimum": 0 }, { "const": "any" }]
        })
    }
}

/// One fixed finger: in polygon mode `edge` and `at`, or `point`; in wrench mode `alpha` and
/// `tau`.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "Finger")]
struct RawFinger {
    /// Polygon mode: the edge touched (edge i joins vertex i to vertex i+1).
    edge: Option<usize>,
    /// Polygon mode: the position along `edge`, a fraction in [0, 1] from its first vertex.
    at: Option<f64>,
    /// Polygon mode: the contact point [x, y] on the boundary (instead of `at`).
    point: Option<Pair>,
    /// Wrench mode: the angle of the contact force, in radians.
    alpha: Option<f64>,
    /// Wrench mode: the torque of the contact force (divided by λ).
    tau: Option<f64>,
}

/// The fourth finger: in polygon mode its `edge` (and `margin`), in wrench mode its `alpha`
/// and `tau_range`.
#[derive(Debug, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "Fourth")]
struct RawFourth {
    /// Polygon mode: the edge for the fourth finger, or "any".
    edge: Option<EdgeSel>,
    /// Polygon mode: the free distance kept from every corner, along the boundary (object
    /// units; default 2 % of the part's diameter).
    margin: Option<f64>,
    /// Polygon mode: the smallest distance between the fourth contact and each fixed one, in
    /// the plane (object units; default 5 % of the part's diameter).
    separation: Option<f64>,
    /// Polygon mode: a vertex where the boundary turns by more than this many degrees is a
    /// corner (default 20).
    corner_angle: Option<f64>,
    /// Wrench mode: the angle of the fourth contact force, in radians.
    alpha: Option<f64>,
    /// Wrench mode: the range [min, max] of the fourth finger's torque (R_edge).
    tau_range: Option<Pair>,
    /// `grasp4 quality` only, polygon mode: the fourth contact's position along `edge`, a
    /// fraction in [0, 1] (`solve` places the fourth finger itself).
    at: Option<f64>,
    /// `grasp4 quality` only, polygon mode: the fourth contact point [x, y] (instead of `at`).
    point: Option<Pair>,
    /// `grasp4 quality` only, wrench mode: the fourth contact's torque (with `alpha`).
    tau: Option<f64>,
}

/// A problem file, as `solve`, `quality`, `synth` and `plot` read it (TOML, or JSON with the
/// same keys). Polygon mode gives `vertices`; wrench mode gives the fingers' wrenches instead.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "Problem")]
struct RawProblem {
    /// A name for the outputs.
    name: Option<String>,
    /// Polygon mode: the vertices [x, y] in order (either orientation).
    vertices: Option<Vec<Pair>>,
    /// Polygon mode: λ (default "gyration").
    lambda: Option<RawLambda>,
    /// Polygon mode: the centre of mass [x, y] that torques are taken about (default: the
    /// area centroid).
    center: Option<Pair>,
    /// The fixed fingers: exactly 3 for `solve`, any number for `quality`.
    fingers: Option<Vec<RawFinger>>,
    /// The fourth finger (`solve`).
    fourth: Option<RawFourth>,
    /// Settings of `grasp4 synth`; accepted and not used by `solve`.
    #[allow(dead_code)]
    #[schemars(with = "Option<RawSynth>")]
    synth: Option<IgnoredAny>,
    /// What `outline = "part.dxf"` imported (`grasp4 outline` writes it): stated in the record.
    import: Option<serde_json::Value>,
    /// A drawing (.dxf or .svg, relative to the problem file) instead of `vertices`, with the
    /// optional top-level keys `layer`, `part`, `tolerance` and `gap` (README, "Drawings"). It
    /// is replaced by `vertices` when a problem *file* is read; on standard input and in
    /// `--lines` it is an error (no file to be relative to).
    #[schemars(with = "Option<String>")]
    outline: Option<IgnoredAny>,
}

/// `grasp4 quality`: the same keys, any number of fingers; a `[fourth]` with a contact is the
/// last finger.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGrasp {
    name: Option<String>,
    vertices: Option<Vec<Pair>>,
    lambda: Option<RawLambda>,
    center: Option<Pair>,
    fingers: Option<Vec<RawFinger>>,
    /// The fourth contact (the fourth finger of a `solve` problem, placed); `margin` and
    /// `tau_range` are not used.
    fourth: Option<RawFourth>,
    /// Settings of `grasp4 synth`; ignored.
    #[allow(dead_code)]
    synth: Option<IgnoredAny>,
    /// What `outline = "part.dxf"` imported (`grasp4 outline` writes it); not used.
    #[allow(dead_code)]
    import: Option<IgnoredAny>,
    /// `outline = "part.dxf"` is replaced by `vertices` when a problem *file* is read; here it
    /// is an error (standard input, `--lines`: no file to be relative to).
    outline: Option<IgnoredAny>,
}

/// A problem ready to solve.
#[derive(Debug, Clone)]
pub enum Kind {
    /// Polygon mode.
    Polygon {
        /// The problem as given.
        problem: Box<PolygonProblem>,
        /// Resolved into wrench space.
        prepared: Box<Prepared>,
    },
    /// Polygon mode, `fourth.edge = "any"`: every edge is tried.
    AnyEdge {
        /// The problem as given (its `fourth_edge` is meaningless).
        problem: Box<PolygonProblem>,
        /// Each edge resolved into wrench space (`None`: too short for the margin).
        edges: Vec<Option<Prepared>>,
    },
    /// Wrench mode.
    Wrench(FourthFinger),
}

/// A loaded input.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// Its `name`, if any.
    pub name: Option<String>,
    /// The problem.
    pub kind: Kind,
    /// The `[import]` table of an imported outline (units, tolerances, part; the holes as a
    /// count), stated in the record as `outline`.
    pub outline: Option<serde_json::Value>,
    /// `--fourth-edge` was given but did not apply: a wrench-mode problem has its fourth
    /// finger already (`alpha`, `tau_range`), and is solved as it is. Stated in the record.
    pub fourth_edge_not_applied: bool,
}

/// The `[import]` table as the record's `outline`: everything but the holes' vertices, which
/// become a count.
fn outline_note(import: Option<serde_json::Value>) -> Option<serde_json::Value> {
    let mut v = import?;
    if let Some(m) = v.as_object_mut()
        && let Some(h) = m.get("holes").and_then(|h| h.as_array()).map(Vec::len)
    {
        m.insert("holes".into(), serde_json::Value::from(h));
    }
    Some(v)
}

/// Settings of the command line that change how a problem is read.
#[derive(Debug, Clone, Copy, Default)]
pub struct LoadOptions {
    /// `--fourth-edge`: replaces the file's `fourth.edge`.
    pub fourth_edge: Option<EdgeSel>,
    /// `--margin`, `--separation`, `--corner-angle`: replace the file's.
    pub size: SizeFlags,
}

/// The finger size as the command line or a file gives it: lengths in object units, the angle
/// in degrees; `None`: the default.
#[derive(Debug, Clone, Copy, Default)]
pub struct SizeFlags {
    /// `margin`.
    pub margin: Option<f64>,
    /// `separation`.
    pub separation: Option<f64>,
    /// `corner_angle` (degrees).
    pub corner_angle: Option<f64>,
}

impl SizeFlags {
    /// `self` where given, else `file`.
    pub fn over(self, file: SizeFlags) -> SizeFlags {
        SizeFlags {
            margin: self.margin.or(file.margin),
            separation: self.separation.or(file.separation),
            corner_angle: self.corner_angle.or(file.corner_angle),
        }
    }

    /// The finger size for `polygon`: what is given, else the defaults relative to the part's
    /// size ([`FingerSize::relative`]). `section` names the file's table for errors.
    ///
    /// # Errors
    /// A value not finite, negative, or an angle outside [0, 180].
    pub fn resolve(self, polygon: &Polygon, section: &str) -> Result<FingerSize, Error> {
        let d = FingerSize::relative(polygon);
        let size = FingerSize {
            margin: self.margin.unwrap_or(d.margin),
            separation: self.separation.unwrap_or(d.separation),
            corner_angle: self.corner_angle.map_or(d.corner_angle, f64::to_radians),
        };
        size.validate().map_err(|e| {
            let field = format!("{section}.{}", e.field());
            e.with_field(field)
        })?;
        Ok(size)
    }
}

/// One finger of a grasp to evaluate (`grasp4 quality`).
#[derive(Debug, Clone, Copy)]
pub struct GraspFinger {
    /// The contact on the polygon (polygon mode).
    pub contact: Option<Contact>,
    /// Its wrench.
    pub wrench: Wrench,
}

/// A loaded grasp (`grasp4 quality`).
#[derive(Debug, Clone)]
pub struct LoadedGrasp {
    /// Its `name`, if any.
    pub name: Option<String>,
    /// Polygon mode (`vertices` given)?
    pub polygon: bool,
    /// The fingers, in input order.
    pub fingers: Vec<GraspFinger>,
    /// Read from a `solve` or `synth` record (`"solve"`, `"synth"`), not a problem file.
    pub record: Option<&'static str>,
}

fn parse<T: de::DeserializeOwned>(text: &str, format: InputFormat, first_line: usize) -> Result<T> {
    match format {
        InputFormat::Toml => toml::from_str(text).map_err(|e| {
            let (line, column) = match e.span() {
                Some(span) => {
                    let (l, c) = toml_position(text, span.start);
                    (Some(l + first_line as u64 - 1), Some(c))
                }
                None => (None, None),
            };
            let message = crate::cli::nesting::toml_too_deep(&e, line, column)
                .unwrap_or_else(|| e.to_string().trim_end().to_string());
            anyhow::Error::new(InputError::parse(message, line, column))
        }),
        InputFormat::Json => {
            serde_json::from_str(text).map_err(|e| json_error(text, &e, first_line))
        }
    }
}

/// A JSON error shown like the TOML parser's: position, the offending line with a caret (so
/// that the key is in view: serde_json's message alone does not name the field), then the
/// message. `first_line` is the number of the text's first line (1 for a file; N for line N of
/// a JSON Lines file).
fn json_error(text: &str, e: &serde_json::Error, first_line: usize) -> anyhow::Error {
    // A top-level array or number would be read as a struct "by position", with a baffling
    // message; say what is expected instead.
    if let Ok(v) = serde_json::from_str::<serde_json::Value>(text)
        && !v.is_object()
    {
        return InputError::parse(
            format!(
                "JSON parse error at line {first_line}, column 1: expected an object {{...}} at \
                 the top level"
            ),
            Some(first_line as u64),
            Some(1),
        )
        .into();
    }
    let (line, col) = (e.line(), e.column());
    let msg = e.to_string();
    // serde_json appends " at line L column C"; the position is given up front instead.
    let msg = msg
        .strip_suffix(&format!(" at line {line} column {col}"))
        .unwrap_or(&msg);
    let msg = crate::cli::nesting::json_message(msg);
    let Some(src) = line.checked_sub(1).and_then(|i| text.lines().nth(i)) else {
        return InputError::parse(format!("JSON parse error: {msg}"), None, None).into();
    };
    let line = line + first_line - 1;
    // Columns are bytes; show at most ~60 characters before the error and 20 after.
    let at = col.saturating_sub(1).min(src.len());
    let at = (0..=at)
        .rev()
        .find(|&i| src.is_char_boundary(i))
        .unwrap_or(0);
    let start = src[..at]
        .char_indices()
        .rev()
        .nth(59)
        .map(|(i, _)| i)
        .unwrap_or(0);
    let end = src[at..]
        .char_indices()
        .nth(20)
        .map(|(i, _)| at + i)
        .unwrap_or(src.len());
    let (pre, post) = if start > 0 { ("...", "") } else { ("", "") };
    let post = if end < src.len() { "..." } else { post };
    let shown = format!("{pre}{}{post}", &src[start..end]);
    let caret = pre.len() + src[start..at].chars().count();
    let w = line.to_string().len();
    InputError::parse(
        format!(
            "JSON parse error at line {line}, column {col}\n{:w$} |\n{line} | {shown}\n{:w$} | \
             {:caret$}^\n{msg}",
            "", "", ""
        ),
        Some(line as u64),
        Some(col as u64),
    )
    .into()
}

/// Parses and validates one problem whose text starts at line `first_line` of its source (1
/// for a file, N for line N of a JSON Lines file).
pub fn load_at(
    text: &str,
    format: InputFormat,
    first_line: usize,
    opts: LoadOptions,
) -> Result<Loaded> {
    let raw: RawProblem = parse(text, format, first_line)?;
    if raw.outline.is_some() {
        return Err(outline_not_here());
    }
    // `--fourth-edge` chooses among a polygon's edges; a wrench-mode problem (a stream may mix
    // both) has its fourth finger given, and is solved as it is.
    let not_applied = opts.fourth_edge.is_some() && raw.vertices.is_none();
    let opts = if not_applied {
        LoadOptions {
            fourth_edge: None,
            ..opts
        }
    } else {
        opts
    };
    let kind = build(
        raw.vertices.map(|v| v.into_iter().map(|p| p.0).collect()),
        raw.lambda,
        pair(raw.center),
        raw.fingers,
        raw.fourth,
        opts,
    )
    .map_err(|e| value_error("invalid problem", text, format, first_line, &e))?;
    Ok(Loaded {
        name: raw.name,
        kind,
        outline: outline_note(raw.import),
        fourth_edge_not_applied: not_applied,
    })
}

/// Parses and validates one grasp (`grasp4 quality`), starting at line `first_line`: a
/// problem file (its fingers, and the fourth contact of `[fourth]`), or a JSON record of
/// `grasp4 solve` or `grasp4 synth` (its four contacts, re-evaluated from scratch).
pub fn load_grasp_at(text: &str, format: InputFormat, first_line: usize) -> Result<LoadedGrasp> {
    // A record starts with its `file` key, which no problem file has.
    if format == InputFormat::Json && text.trim_start().starts_with("{\"file\"") {
        match serde_json::from_str(text) {
            Ok(serde_json::Value::Object(rec)) => {
                return grasp_from_record(&rec).map_err(|e| anyhow!("invalid record: {e}"));
            }
            // A record nested too deep: that, not its `file` key, is what is wrong.
            Err(e) if crate::cli::nesting::json_too_deep(&e) => {
                return Err(json_error(text, &e, first_line));
            }
            _ => {}
        }
    }
    let raw: RawGrasp = parse(text, format, first_line)?;
    if raw.outline.is_some() {
        return Err(outline_not_here());
    }
    let polygon = raw.vertices.is_some();
    let fingers = build_grasp(
        raw.vertices.map(|v| v.into_iter().map(|p| p.0).collect()),
        raw.lambda,
        pair(raw.center),
        raw.fingers,
        raw.fourth,
    )
    .map_err(|e| value_error("invalid grasp", text, format, first_line, &e))?;
    Ok(LoadedGrasp {
        name: raw.name,
        polygon,
        fingers,
        record: None,
    })
}

/// The grasp of a `solve` record (`fingers`) or a `synth` record (`contacts`). Polygon mode
/// (the record has `lambda` and `center`): each torque is recomputed from the contact's
/// `point` and force direction `alpha`, τ = ((p − c) × n)/λ (paper §II-A), so the solver's
/// torques are checked, not copied; wrench mode: `alpha` and `tau` as printed. Other keys are
/// not read (records may gain keys).
fn grasp_from_record(rec: &serde_json::Map<String, serde_json::Value>) -> Result<LoadedGrasp> {
    use serde_json::Value;
    if let Some(e) = rec.get("error") {
        bail!(
            "this is an error record (its input was bad), not a grasp: {}",
            e.as_str().unwrap_or_default()
        );
    }
    let (kind, key, list) = match (rec.get("contacts"), rec.get("fingers")) {
        (Some(Value::Array(c)), _) => ("synth", "contacts", c),
        (_, Some(Value::Array(f))) => ("solve", "fingers", f),
        _ => bail!(
            "expected a record of `grasp4 solve` (with `fingers`) or `grasp4 synth` (with \
             `contacts`)"
        ),
    };
    let no_fc = rec.get("force_closure") == Some(&Value::Bool(false));
    if no_fc && (kind == "solve" || list.len() < 4) {
        let why = match rec.get("reason").and_then(Value::as_str) {
            Some(r) => format!(" ({r})"),
            None => String::new(),
        };
        bail!(
            "the {kind} record has no force-closure grasp{why}: it places no fourth finger, so \
             there is no grasp to evaluate"
        );
    }
    let num = |v: Option<&Value>| v.and_then(Value::as_f64).filter(|x| x.is_finite());
    let point = |v: Option<&Value>| match v.and_then(Value::as_array).map(Vec::as_slice) {
        Some([x, y]) => Some([num(Some(x))?, num(Some(y))?]),
        _ => None,
    };
    let polygon = match (num(rec.get("lambda")), point(rec.get("center"))) {
        (Some(l), Some(c)) if l > 0.0 => Some((l, c)),
        _ => None,
    };
    let mut fingers = Vec::with_capacity(list.len());
    for (i, f) in list.iter().enumerate() {
        let field = format!("{key}[{}]", i + 1);
        let missing = |what: &str| {
            let why = match rec.get("reason").and_then(Value::as_str) {
                Some(r) => format!(" (the {kind} found no force closure: {r})"),
                None => String::new(),
            };
            anyhow!("{field}.{what}: missing or not a number{why}")
        };
        let alpha = num(f.get("alpha")).ok_or_else(|| missing("alpha"))?;
        let finger = match polygon {
            Some((lambda, center)) => {
                let p = point(f.get("point")).ok_or_else(|| missing("point"))?;
                let n = [alpha.cos(), alpha.sin()];
                let edge = f.get("edge").and_then(Value::as_u64);
                let at = num(f.get("at"));
                // The torque is recomputed from the point, unless the point only differs from
                // the contact the solver placed by the rounding of its coordinates: then the
                // record's τ, which the solver computed from `edge` and `at` in the part's own
                // frame, is kept. Far from the origin the printed `point` and `center` are
                // rounded to the spacing of doubles there (0.125 at 1e15) and `(point −
                // center) × n` would be another grasp; a point moved by hand is still honoured.
                let from_point = grasp4::geometry::polygon::torque(p, n, center, lambda);
                let ulp = |x: f64| x.abs().next_up() - x.abs();
                let rounding =
                    4.0 * (ulp(p[0]).max(ulp(p[1])) + ulp(center[0]).max(ulp(center[1]))) / lambda;
                let tau = match (edge, at, num(f.get("tau"))) {
                    (Some(_), Some(_), Some(tau))
                        if (tau - from_point).abs() <= rounding + 1e-9 * (1.0 + tau.abs()) =>
                    {
                        tau
                    }
                    _ => from_point,
                };
                let wrench = Wrench::new(alpha, tau);
                GraspFinger {
                    contact: match (edge, at) {
                        (Some(e), Some(at)) => Some(Contact {
                            edge: e as usize,
                            at,
                            point: p,
                            wrench,
                        }),
                        _ => None,
                    },
                    wrench,
                }
            }
            None => GraspFinger {
                contact: None,
                wrench: Wrench::new(alpha, num(f.get("tau")).ok_or_else(|| missing("tau"))?),
            },
        };
        fingers.push(finger);
    }
    if fingers.is_empty() {
        bail!("{key}: empty: there is no grasp to evaluate");
    }
    Ok(LoadedGrasp {
        name: rec.get("name").and_then(Value::as_str).map(str::to_string),
        polygon: polygon.is_some(),
        fingers,
        record: Some(kind),
    })
}

/// `[fourth]` of a `quality` problem with three fingers has no contact: say what is missing
/// (three frictionless fingers never hold a planar part, so Q would be 0 for want of a key).
fn missing_fourth_contact(polygon: bool) -> Error {
    let give = if polygon {
        "give the fourth contact in [fourth]: `edge` and `at`, or `point`"
    } else {
        "give the fourth contact in [fourth]: `alpha` and `tau`"
    };
    invalid(
        "fourth",
        &format!(
            "a three-finger problem is missing its fourth contact (three frictionless fingers \
             never hold a planar part: Q would be 0); {give}, or evaluate a solved grasp with \
             `grasp4 solve FILE | grasp4 quality -`"
        ),
    )
}

/// `outline` where no problem file is read (standard input, `--lines`).
fn outline_not_here() -> anyhow::Error {
    InputError::problem(
        "outline",
        "a drawing is read only from a problem file (its path is relative to the file), not \
         from standard input or --lines; run `grasp4 outline DRAWING` and use its `vertices`",
    )
    .into()
}

/// A library error of the input `text` as the message and data the command line reports: the
/// field (fingers numbered from 1) with the line and column of its value
/// ([`crate::cli::position`]).
fn value_error(
    context: &'static str,
    text: &str,
    format: InputFormat,
    first_line: usize,
    e: &Error,
) -> anyhow::Error {
    anyhow::Error::new(crate::cli::position::ValueError::new(
        context, text, format, first_line, e,
    ))
}

fn invalid(field: &str, msg: &str) -> Error {
    Error::new(field, ErrorKind::Invalid(msg.to_string()))
}

/// A polygon-mode finger: its contact spec (`fingers[i]`).
fn polygon_finger(i: usize, f: &RawFinger) -> Result<ContactSpec, Error> {
    // The field name is only formatted for an error (this runs for every line of a batch).
    let err = |msg: &str| invalid(&format!("fingers[{i}]"), msg);
    if f.alpha.is_some() || f.tau.is_some() {
        return Err(err(
            "`alpha`/`tau` are for wrench mode (no `vertices`); give `edge` and `at`, or `point`",
        ));
    }
    match (f.edge, f.at, f.point) {
        (Some(edge), Some(at), None) => Ok(ContactSpec::At { edge, at }),
        (edge, None, Some(point)) => Ok(ContactSpec::Point {
            edge,
            point: point.0,
        }),
        (_, Some(_), Some(_)) => Err(err("give either `at` or `point`, not both")),
        (None, Some(_), None) => Err(err("`at` needs `edge`")),
        (_, None, None) => Err(err("missing contact: give `edge` and `at`, or `point`")),
    }
}

/// A wrench-mode finger: `(alpha, tau)` (`fingers[i]`).
fn wrench_finger(i: usize, f: &RawFinger) -> Result<(f64, f64), Error> {
    if f.edge.is_some() || f.at.is_some() || f.point.is_some() {
        return Err(invalid(
            &format!("fingers[{i}]"),
            "`edge`/`at`/`point` need `vertices` (polygon mode); in wrench mode give `alpha` and `tau`",
        ));
    }
    match (f.alpha, f.tau) {
        (Some(a), Some(t)) => Ok((a, t)),
        (None, _) => Err(invalid(&format!("fingers[{i}].alpha"), "missing")),
        (_, None) => Err(invalid(&format!("fingers[{i}].tau"), "missing")),
    }
}

/// A library error's field (named in the library's terms: `margin`, `fourth_edge`, `alpha4`,
/// `tau_range`, `fingers[i]`…) as the key of the problem file.
fn file_field(e: Error) -> Error {
    let field = match e.field() {
        "fourth_edge" => "fourth.edge".to_string(),
        "margin" => "fourth.margin".to_string(),
        "alpha4" => "fourth.alpha".to_string(),
        "tau_range" => "fourth.tau_range".to_string(),
        other => other.to_string(),
    };
    e.with_field(field)
}

/// `lambda` and `center` are for polygon mode only.
fn no_polygon_keys(lambda: Option<RawLambda>, center: Option<[f64; 2]>) -> Result<(), Error> {
    if lambda.is_some() {
        return Err(invalid(
            "lambda",
            "only in polygon mode (with `vertices`); wrench-mode torques are already divided by lambda",
        ));
    }
    if center.is_some() {
        return Err(invalid("center", "only in polygon mode (with `vertices`)"));
    }
    Ok(())
}

fn build(
    vertices: Option<Vec<[f64; 2]>>,
    lambda: Option<RawLambda>,
    center: Option<[f64; 2]>,
    fingers: Option<Vec<RawFinger>>,
    fourth: Option<RawFourth>,
    opts: LoadOptions,
) -> Result<Kind, Error> {
    let fingers =
        fingers.ok_or_else(|| invalid("fingers", "missing: give exactly 3 [[fingers]]"))?;
    // `--fourth-edge` may stand in for a missing `[fourth]` in polygon mode.
    let fourth = match fourth {
        Some(f) => f,
        None if opts.fourth_edge.is_some() && vertices.is_some() => RawFourth::default(),
        None => return Err(invalid("fourth", "missing: give the [fourth] table")),
    };
    if fingers.len() != 3 {
        return Err(Error::new("fingers", ErrorKind::FingerCount(fingers.len())));
    }
    if fourth.at.is_some() || fourth.point.is_some() || fourth.tau.is_some() {
        return Err(invalid(
            "fourth",
            "`at`/`point`/`tau` give a placed fourth contact, for `grasp4 quality`; `grasp4 \
             solve` places the fourth finger itself: give only its `edge` (wrench mode: \
             `alpha` and `tau_range`)",
        ));
    }
    match vertices {
        Some(vertices) => {
            let polygon = Polygon::new(vertices).map_err(|e| Error::new("vertices", e.into()))?;
            let specs = fingers
                .iter()
                .enumerate()
                .map(|(i, f)| polygon_finger(i, f))
                .collect::<Result<Vec<_>, _>>()?;
            if fourth.alpha.is_some() || fourth.tau_range.is_some() {
                return Err(invalid(
                    "fourth",
                    "`alpha`/`tau_range` are for wrench mode (no `vertices`); give `edge`",
                ));
            }
            let Some(edge) = opts.fourth_edge.or(fourth.edge) else {
                return Err(invalid(
                    "fourth.edge",
                    "missing: give the edge for the fourth finger",
                ));
            };
            let specs: [ContactSpec; 3] = specs.try_into().map_err(|v: Vec<ContactSpec>| {
                Error::new("fingers", ErrorKind::FingerCount(v.len()))
            })?;
            let size = opts
                .size
                .over(SizeFlags {
                    margin: fourth.margin,
                    separation: fourth.separation,
                    corner_angle: fourth.corner_angle,
                })
                .resolve(&polygon, "fourth")?;
            let mut problem = PolygonProblem {
                polygon,
                lambda: lambda.map(|l| l.0).unwrap_or_default(),
                center,
                fingers: specs,
                fourth_edge: 0,
                margin: size.margin,
                separation: size.separation,
                corner_angle: size.corner_angle,
            };
            match edge {
                EdgeSel::Index(e) => {
                    problem.fourth_edge = e;
                    let prepared = problem::prepare(&problem).map_err(file_field)?;
                    Ok(Kind::Polygon {
                        problem: Box::new(problem),
                        prepared: Box::new(prepared),
                    })
                }
                EdgeSel::Any => {
                    let edges = any_edge::prepare_edges(&problem).map_err(file_field)?;
                    Ok(Kind::AnyEdge {
                        problem: Box::new(problem),
                        edges,
                    })
                }
            }
        }
        None => {
            no_polygon_keys(lambda, center)?;
            let fixed = fingers
                .iter()
                .enumerate()
                .map(|(i, f)| wrench_finger(i, f))
                .collect::<Result<Vec<_>, _>>()?;
            if fourth.edge == Some(EdgeSel::Any) {
                return Err(invalid(
                    "fourth.edge",
                    "\"any\" needs `vertices` (polygon mode); in wrench mode give `alpha` and `tau_range`",
                ));
            }
            if fourth.edge.is_some()
                || fourth.margin.is_some()
                || fourth.separation.is_some()
                || fourth.corner_angle.is_some()
            {
                return Err(invalid(
                    "fourth",
                    "`edge`/`margin`/`separation`/`corner_angle` need `vertices` (polygon mode); in wrench mode give `alpha` and `tau_range`",
                ));
            }
            let alpha = fourth
                .alpha
                .ok_or_else(|| invalid("fourth.alpha", "missing"))?;
            let range =
                pair(fourth.tau_range).ok_or_else(|| invalid("fourth.tau_range", "missing"))?;
            Ok(Kind::Wrench(
                problem::wrench_problem(&fixed, alpha, range).map_err(file_field)?,
            ))
        }
    }
}

fn build_grasp(
    vertices: Option<Vec<[f64; 2]>>,
    lambda: Option<RawLambda>,
    center: Option<[f64; 2]>,
    fingers: Option<Vec<RawFinger>>,
    fourth: Option<RawFourth>,
) -> Result<Vec<GraspFinger>, Error> {
    let mut fingers = match fingers {
        Some(f) if !f.is_empty() => f,
        _ => {
            return Err(invalid("fingers", "missing: give at least one [[fingers]]"));
        }
    };
    // The fourth contact: the last finger. A `[fourth]` without one (a `solve` problem's edge)
    // is not a finger; with three fingers that is an error, not Q = 0.
    let polygon_mode = vertices.is_some();
    let fourth = fourth.unwrap_or_default();
    let has_contact = if polygon_mode {
        fourth.at.is_some() || fourth.point.is_some()
    } else {
        fourth.tau.is_some()
    };
    if has_contact {
        let edge = match fourth.edge {
            None => None,
            Some(EdgeSel::Index(e)) => Some(e),
            Some(EdgeSel::Any) => {
                return Err(invalid(
                    "fourth.edge",
                    "\"any\" is for `grasp4 solve` (which places the fourth finger); a grasp to \
                     evaluate gives the fourth contact's edge index",
                ));
            }
        };
        fingers.push(RawFinger {
            edge,
            at: fourth.at,
            point: fourth.point,
            alpha: fourth.alpha,
            tau: fourth.tau,
        });
    } else if fingers.len() == 3 {
        return Err(missing_fourth_contact(polygon_mode));
    }
    // Finger i of the list is `fingers[i]` in the file; the fourth contact is `[fourth]`.
    let n_listed = fingers.len() - usize::from(has_contact);
    let name = |i: usize| {
        if i < n_listed {
            format!("fingers[{i}]")
        } else {
            "fourth".to_string()
        }
    };
    match vertices {
        Some(vertices) => {
            let polygon = Polygon::new(vertices).map_err(|e| Error::new("vertices", e.into()))?;
            let specs = fingers
                .iter()
                .enumerate()
                .map(|(i, f)| {
                    polygon_finger(i, f).map_err(|e| {
                        let field = e.field().replacen(&format!("fingers[{i}]"), &name(i), 1);
                        e.with_field(field)
                    })
                })
                .collect::<Result<Vec<_>, _>>()?;
            // λ and the centre exactly as `problem::prepare` resolves them.
            let (lambda, center) = problem::lambda_and_center(
                &polygon,
                lambda.map(|l| l.0).unwrap_or_default(),
                center,
            )?;
            let mut out = Vec::with_capacity(specs.len());
            for (i, spec) in specs.into_iter().enumerate() {
                let c = problem::resolve_contact(&polygon, spec, center, lambda, &name(i))?;
                if !c.wrench.tau.is_finite() {
                    return Err(Error::torque_overflow(lambda));
                }
                out.push(GraspFinger {
                    contact: Some(c),
                    wrench: c.wrench,
                });
            }
            Ok(out)
        }
        None => {
            no_polygon_keys(lambda, center)?;
            let mut out = Vec::with_capacity(fingers.len());
            for (i, f) in fingers.iter().enumerate() {
                let (a, t) = wrench_finger(i, f).map_err(|e| {
                    let field = e.field().replacen(&format!("fingers[{i}]"), &name(i), 1);
                    e.with_field(field)
                })?;
                out.push(GraspFinger {
                    contact: None,
                    wrench: Wrench::new(
                        Error::finite(&format!("{}.alpha", name(i)), a)?,
                        Error::finite(&format!("{}.tau", name(i)), t)?,
                    ),
                });
            }
            Ok(out)
        }
    }
}

/// `[synth]`: settings of `grasp4 synth`.
#[derive(Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "Synth")]
struct RawSynth {
    /// The free distance kept from every corner, along the boundary (object units; default
    /// 2 % of the part's diameter).
    margin: Option<f64>,
    /// The smallest distance between two contacts, in the plane (object units; default 5 % of
    /// the part's diameter).
    separation: Option<f64>,
    /// A vertex where the boundary turns by more than this many degrees is a corner (default
    /// 20).
    corner_angle: Option<f64>,
    /// Absolute tolerance on Q of the certificate (default 1e-9).
    tol: Option<f64>,
}

/// `grasp4 synth`: polygon mode; `[[fingers]]` and `[fourth]` may be present and are not used.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSynthProblem {
    name: Option<String>,
    vertices: Option<Vec<Pair>>,
    lambda: Option<RawLambda>,
    center: Option<Pair>,
    #[allow(dead_code)]
    fingers: Option<IgnoredAny>,
    #[allow(dead_code)]
    fourth: Option<IgnoredAny>,
    synth: Option<RawSynth>,
    /// What `outline = "part.dxf"` imported: stated in the record.
    import: Option<serde_json::Value>,
    /// See [`RawProblem`]'s `outline`.
    outline: Option<IgnoredAny>,
}

/// A loaded synthesis problem.
#[derive(Debug, Clone)]
pub struct LoadedSynth {
    /// Its `name`, if any.
    pub name: Option<String>,
    /// The problem (λ and the centre resolved).
    pub problem: grasp4::synth::SynthProblem,
    /// `synth.tol`, if given.
    pub tol: Option<f64>,
    /// The imported outline's note (see [`Loaded::outline`]).
    pub outline: Option<serde_json::Value>,
}

/// Parses and validates one synthesis problem, starting at line `first_line`.
pub fn load_synth_at(text: &str, format: InputFormat, first_line: usize) -> Result<LoadedSynth> {
    load_synth_with(text, format, first_line, SizeFlags::default())
}

/// [`load_synth_at`] with the finger size of the command line (it replaces the file's).
pub fn load_synth_with(
    text: &str,
    format: InputFormat,
    first_line: usize,
    flags: SizeFlags,
) -> Result<LoadedSynth> {
    let raw: RawSynthProblem = parse(text, format, first_line)?;
    if raw.outline.is_some() {
        return Err(outline_not_here());
    }
    let build = || -> Result<LoadedSynth, Error> {
        let vertices = raw.vertices.ok_or_else(|| {
            invalid(
                "vertices",
                "missing: `grasp4 synth` places four fingers on a polygon, so it cannot use a \
                 wrench-mode problem (fingers given by `alpha` and `tau`); give `vertices`",
            )
        })?;
        let polygon = Polygon::new(vertices.into_iter().map(|p| p.0))
            .map_err(|e| Error::new("vertices", e.into()))?;
        // (Validates λ and the centre; the centre stays as given, absolute, or `None` for the
        // centroid, which synthesis computes in the polygon's local frame.)
        let center = pair(raw.center);
        let (lambda, _) = problem::lambda_and_center(
            &polygon,
            raw.lambda.map(|l| l.0).unwrap_or_default(),
            center,
        )?;
        let (file_size, tol) = match &raw.synth {
            Some(s) => (
                SizeFlags {
                    margin: s.margin,
                    separation: s.separation,
                    corner_angle: s.corner_angle,
                },
                s.tol,
            ),
            None => (SizeFlags::default(), None),
        };
        let size = flags.over(file_size).resolve(&polygon, "synth")?;
        let problem = grasp4::synth::SynthProblem {
            polygon,
            lambda,
            center,
            margin: size.margin,
            separation: size.separation,
            corner_angle: size.corner_angle,
        };
        // The library validates; its fields are named in its own terms, mapped to the file's.
        let opts = grasp4::synth::SynthOptions {
            tol: tol.unwrap_or(grasp4::synth::SynthOptions::default().tol),
            ..Default::default()
        };
        problem.validate(&opts).map_err(|e| {
            let field = match e.field() {
                "margin" => "synth.margin",
                "tol" => "synth.tol",
                "polygon" => "vertices",
                other => other,
            }
            .to_string();
            e.with_field(field)
        })?;
        Ok(LoadedSynth {
            name: raw.name.clone(),
            problem,
            tol,
            outline: outline_note(raw.import.clone()),
        })
    };
    build().map_err(|e| value_error("invalid problem", text, format, first_line, &e))
}

/// The JSON Schema of a problem file (`grasp4 schema input`): generated from the type that
/// `solve` reads, with `[synth]` as `synth` reads it (the other commands read a subset of the
/// same keys).
pub fn schema(generator: &mut SchemaGenerator) -> Schema {
    generator.root_schema_for::<RawProblem>()
}
