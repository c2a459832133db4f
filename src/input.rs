//! Reading problems (TOML or JSON) into the library's types. All I/O-format knowledge lives
//! here; the library never sees text.
//!
//! Unknown keys, wrong types and malformed text are rejected by the parser, whose message gives
//! the line and column; semantic errors name the field (`fingers[1].at`).

use anyhow::{Result, anyhow, bail};
use grasp4::polygon::Polygon;
use grasp4::problem::{self, ContactSpec, Lambda, PolygonProblem, Prepared};
use grasp4::solver::FourthFinger;
use serde::Deserialize;
use serde::de::{self, Deserializer, IgnoredAny, Visitor};
use std::fmt;
use std::path::Path;

/// Input text formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum InputFormat {
    /// TOML.
    Toml,
    /// JSON.
    Json,
}

impl InputFormat {
    /// From a file's extension.
    pub fn from_path(path: &Path) -> Result<Self> {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("toml") => Ok(InputFormat::Toml),
            Some(e) if e.eq_ignore_ascii_case("json") => Ok(InputFormat::Json),
            _ => bail!("unknown input format: expected a .toml or .json file"),
        }
    }
}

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

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFinger {
    edge: Option<usize>,
    at: Option<f64>,
    point: Option<Pair>,
    alpha: Option<f64>,
    tau: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFourth {
    edge: Option<EdgeSel>,
    margin: Option<f64>,
    alpha: Option<f64>,
    tau_range: Option<Pair>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawProblem {
    name: Option<String>,
    vertices: Option<Vec<Pair>>,
    lambda: Option<RawLambda>,
    center: Option<Pair>,
    fingers: Option<Vec<RawFinger>>,
    fourth: Option<RawFourth>,
    /// Settings of `grasp4 synth`; accepted and not used by `solve`.
    #[allow(dead_code)]
    synth: Option<IgnoredAny>,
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
}

fn parse(text: &str, format: InputFormat) -> Result<RawProblem> {
    match format {
        InputFormat::Toml => {
            toml::from_str(text).map_err(|e| anyhow!("{}", e.to_string().trim_end()))
        }
        InputFormat::Json => serde_json::from_str(text).map_err(|e| json_error(text, &e)),
    }
}

/// A JSON error shown like the TOML parser's: position, the offending line with a caret (so
/// that the key is in view: serde_json's message alone does not name the field), then the
/// message.
fn json_error(text: &str, e: &serde_json::Error) -> anyhow::Error {
    // A top-level array or number would be read as a struct "by position", with a baffling
    // message; say what is expected instead.
    if let Ok(v) = serde_json::from_str::<serde_json::Value>(text)
        && !v.is_object()
    {
        return anyhow!(
            "JSON parse error at line 1, column 1: expected an object {{...}} at the top level"
        );
    }
    let (line, col) = (e.line(), e.column());
    let msg = e.to_string();
    // serde_json appends " at line L column C"; the position is given up front instead.
    let msg = msg
        .strip_suffix(&format!(" at line {line} column {col}"))
        .unwrap_or(&msg);
    let Some(src) = line.checked_sub(1).and_then(|i| text.lines().nth(i)) else {
        return anyhow!("JSON parse error: {msg}");
    };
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
    anyhow!(
        "JSON parse error at line {line}, column {col}\n{:w$} |\n{line} | {shown}\n{:w$} | {:caret$}^\n{msg}",
        "",
        "",
        ""
    )
}

/// Parses and validates one problem.
pub fn load(text: &str, format: InputFormat) -> Result<Loaded> {
    let raw = parse(text, format)?;
    let kind = build(
        raw.vertices.map(|v| v.into_iter().map(|p| p.0).collect()),
        raw.lambda,
        pair(raw.center),
        raw.fingers,
        raw.fourth,
    )
    .map_err(|e| anyhow!("invalid problem: {e}"))?;
    Ok(Loaded {
        name: raw.name,
        kind,
    })
}

fn build(
    vertices: Option<Vec<[f64; 2]>>,
    lambda: Option<RawLambda>,
    center: Option<[f64; 2]>,
    fingers: Option<Vec<RawFinger>>,
    fourth: Option<RawFourth>,
) -> Result<Kind, grasp4::error::Error> {
    use grasp4::error::{Error, ErrorKind::Invalid};
    let err = |field: &str, msg: &str| Error::new(field, Invalid(msg.to_string()));
    let fingers = fingers.ok_or_else(|| err("fingers", "missing: give exactly 3 [[fingers]]"))?;
    let fourth = fourth.ok_or_else(|| err("fourth", "missing: give the [fourth] table"))?;
    if fingers.len() != 3 {
        return Err(Error::new(
            "fingers",
            grasp4::error::ErrorKind::FingerCount(fingers.len()),
        ));
    }
    match vertices {
        Some(vertices) => {
            let polygon = Polygon::new(vertices).map_err(|e| Error::new("vertices", e.into()))?;
            let mut specs = Vec::with_capacity(3);
            for (i, f) in fingers.iter().enumerate() {
                let field = format!("fingers[{i}]");
                if f.alpha.is_some() || f.tau.is_some() {
                    return Err(err(
                        &field,
                        "`alpha`/`tau` are for wrench mode (no `vertices`); give `edge` and `at`, or `point`",
                    ));
                }
                let spec = match (f.edge, f.at, f.point) {
                    (Some(edge), Some(at), None) => ContactSpec::At { edge, at },
                    (edge, None, Some(point)) => ContactSpec::Point {
                        edge,
                        point: point.0,
                    },
                    (_, Some(_), Some(_)) => {
                        return Err(err(&field, "give either `at` or `point`, not both"));
                    }
                    (None, Some(_), None) => return Err(err(&field, "`at` needs `edge`")),
                    (_, None, None) => {
                        return Err(err(
                            &field,
                            "missing contact: give `edge` and `at`, or `point`",
                        ));
                    }
                };
                specs.push(spec);
            }
            if fourth.alpha.is_some() || fourth.tau_range.is_some() {
                return Err(err(
                    "fourth",
                    "`alpha`/`tau_range` are for wrench mode (no `vertices`); give `edge`",
                ));
            }
            let edge = match fourth.edge {
                Some(EdgeSel::Index(e)) => e,
                Some(EdgeSel::Any) => {
                    return Err(err(
                        "fourth.edge",
                        "\"any\" is not supported yet; give an edge index",
                    ));
                }
                None => {
                    return Err(err(
                        "fourth.edge",
                        "missing: give the edge for the fourth finger",
                    ));
                }
            };
            let problem = PolygonProblem {
                polygon,
                lambda: lambda.map(|l| l.0).unwrap_or(Lambda::Value(1.0)),
                center,
                fingers: specs,
                fourth_edge: edge,
                margin: fourth.margin.unwrap_or(0.0),
            };
            let prepared = problem::prepare(&problem)?;
            Ok(Kind::Polygon {
                problem: Box::new(problem),
                prepared: Box::new(prepared),
            })
        }
        None => {
            if lambda.is_some() {
                return Err(err(
                    "lambda",
                    "only in polygon mode (with `vertices`); wrench-mode torques are already divided by lambda",
                ));
            }
            if center.is_some() {
                return Err(err("center", "only in polygon mode (with `vertices`)"));
            }
            let mut fixed = Vec::with_capacity(3);
            for (i, f) in fingers.iter().enumerate() {
                let field = format!("fingers[{i}]");
                if f.edge.is_some() || f.at.is_some() || f.point.is_some() {
                    return Err(err(
                        &field,
                        "`edge`/`at`/`point` need `vertices` (polygon mode); in wrench mode give `alpha` and `tau`",
                    ));
                }
                match (f.alpha, f.tau) {
                    (Some(a), Some(t)) => fixed.push((a, t)),
                    (None, _) => return Err(err(&format!("{field}.alpha"), "missing")),
                    (_, None) => return Err(err(&format!("{field}.tau"), "missing")),
                }
            }
            if fourth.edge.is_some() || fourth.margin.is_some() {
                return Err(err(
                    "fourth",
                    "`edge`/`margin` need `vertices` (polygon mode); in wrench mode give `alpha` and `tau_range`",
                ));
            }
            let alpha = fourth.alpha.ok_or_else(|| err("fourth.alpha", "missing"))?;
            let range = pair(fourth.tau_range).ok_or_else(|| err("fourth.tau_range", "missing"))?;
            Ok(Kind::Wrench(problem::wrench_problem(&fixed, alpha, range)?))
        }
    }
}
