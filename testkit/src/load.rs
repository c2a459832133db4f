//! A small loader of the shipped problem files (polygons/*.toml|json) into library types, shared
//! by the gallery example and the plot tests. It reads the keys documented in README.md; the
//! binary's own `input.rs` is the authoritative parser.

use std::path::Path;

use grasp4::geometry::polygon::Polygon;
use grasp4::method::solver::Solution;
use grasp4::plot::{PlotInput, PolygonPlot};
use grasp4::problem::FourthFinger;
use grasp4::problem::{ContactSpec, Lambda, PolygonProblem, Prepared, prepare, wrench_problem};
use serde_json::Value;

/// A loaded problem file.
pub struct Loaded {
    /// `name`, or the file stem.
    pub name: String,
    /// The wrench-space problem.
    pub problem: FourthFinger,
    /// Polygon mode: the object and the resolved contacts.
    pub polygon: Option<(Polygon, Prepared)>,
}

impl Loaded {
    /// What [`grasp4::plot::render`] needs, for this problem and its solution.
    pub fn plot_input<'a>(&'a self, solution: &'a Solution) -> PlotInput<'a> {
        PlotInput {
            title: &self.name,
            problem: &self.problem,
            solution,
            polygon: self.polygon.as_ref().map(|(polygon, prep)| PolygonPlot {
                polygon,
                center: prep.center,
                contacts: prep.contacts,
                fourth: prep.fourth,
                holes: &[],
            }),
        }
    }
}

fn num(v: &Value, what: &str) -> Result<f64, String> {
    v.as_f64().ok_or_else(|| format!("{what}: not a number"))
}

fn pair(v: &Value, what: &str) -> Result<[f64; 2], String> {
    match v.as_array().map(|a| a.as_slice()) {
        Some([x, y]) => Ok([num(x, what)?, num(y, what)?]),
        _ => Err(format!("{what}: not a pair")),
    }
}

/// The shipped problem files (`*.toml`, `*.json`) of a directory, sorted by name.
pub fn problem_files(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .expect("read the polygons directory")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            matches!(
                p.extension().and_then(|e| e.to_str()),
                Some("toml" | "json")
            )
        })
        .collect();
    files.sort();
    files
}

/// Loads one file. `Ok(None)`: a file this loader does not handle (e.g. `fourth.edge = "any"`).
pub fn load(path: &Path) -> Result<Option<Loaded>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let v: Value = match path.extension().and_then(|e| e.to_str()) {
        Some("json") => serde_json::from_str(&text).map_err(|e| e.to_string())?,
        _ => toml::from_str(&text).map_err(|e| e.to_string())?,
    };
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("problem");
    let name = v["name"].as_str().unwrap_or(stem).to_string();
    let fingers = v["fingers"].as_array().ok_or("fingers: missing")?;
    let fourth = &v["fourth"];
    if let Some(vertices) = v["vertices"].as_array() {
        let Some(edge) = fourth["edge"].as_u64() else {
            return Ok(None);
        };
        let vertices = vertices
            .iter()
            .map(|p| pair(p, "vertices"))
            .collect::<Result<Vec<_>, _>>()?;
        let polygon = Polygon::new(vertices).map_err(|e| e.to_string())?;
        let lambda = match &v["lambda"] {
            Value::Null => Lambda::default(),
            Value::String(s) if s == "gyration" => Lambda::Gyration,
            l => Lambda::Value(num(l, "lambda")?),
        };
        let center = match &v["center"] {
            Value::Null => None,
            c => Some(pair(c, "center")?),
        };
        let specs = fingers
            .iter()
            .map(|f| {
                let edge = f["edge"].as_u64().map(|e| e as usize);
                match (&f["at"], &f["point"]) {
                    (Value::Null, Value::Null) => Err("finger: no contact".to_string()),
                    (Value::Null, p) => Ok(ContactSpec::Point {
                        edge,
                        point: pair(p, "point")?,
                    }),
                    (at, _) => Ok(ContactSpec::At {
                        edge: edge.ok_or("finger: `at` needs `edge`")?,
                        at: num(at, "at")?,
                    }),
                }
            })
            .collect::<Result<Vec<_>, _>>()?;
        let margin = match &fourth["margin"] {
            Value::Null => 0.0,
            m => num(m, "margin")?,
        };
        let prepared = prepare(&PolygonProblem {
            polygon: polygon.clone(),
            lambda,
            center,
            fingers: specs
                .try_into()
                .map_err(|v: Vec<ContactSpec>| format!("expected 3 fingers, found {}", v.len()))?,
            fourth_edge: edge as usize,
            // The gallery draws the paper's point fingers: the margin as given, kept from every
            // vertex (corner angle 0), no separation.
            margin,
            separation: 0.0,
            corner_angle: 0.0,
        })
        .map_err(|e| e.to_string())?;
        Ok(Some(Loaded {
            name,
            problem: *prepared.wrench_problem(),
            polygon: Some((polygon, prepared)),
        }))
    } else {
        let fixed = fingers
            .iter()
            .map(|f| Ok((num(&f["alpha"], "alpha")?, num(&f["tau"], "tau")?)))
            .collect::<Result<Vec<_>, String>>()?;
        let problem = wrench_problem(
            &fixed,
            num(&fourth["alpha"], "fourth.alpha")?,
            pair(&fourth["tau_range"], "fourth.tau_range")?,
        )
        .map_err(|e| e.to_string())?;
        Ok(Some(Loaded {
            name,
            problem,
            polygon: None,
        }))
    }
}
