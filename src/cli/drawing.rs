//! Drawings on the command line: `grasp4 outline FILE`, a `.dxf`/`.svg` path where a problem
//! file is expected, and `outline = "part.dxf"` in a problem file. The file access is here; the
//! geometry is the library's (`grasp4::import`).
//!
//! A problem file with `outline` (and optional `layer`, `part`, `tolerance`, `gap`) is rewritten
//! before it is parsed: those keys are replaced by the imported `vertices` and an `[import]`
//! table (units, tolerances, the part taken, the holes), which every command accepts and
//! ignores. A drawing given directly is the problem file that `grasp4 outline` prints: a polygon
//! without fingers.

use crate::cli::failure::InputError;
use anyhow::{Context, Result, anyhow};
use grasp4::import::{self, ImportOptions, Outline};
use std::fmt::Write as _;
use std::path::Path;

/// Whether `path` names a drawing (`.dxf` or `.svg`, any case).
pub fn is_drawing(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("dxf") || e.eq_ignore_ascii_case("svg"))
}

/// Reads a drawing file and imports its outline.
pub fn read_outline(path: &Path, opts: &ImportOptions) -> Result<Outline> {
    let bytes = std::fs::read(path).context("cannot read file")?;
    let dxf = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("dxf"));
    let outline = if dxf {
        import::dxf::read(&bytes, opts)
    } else {
        let text = std::str::from_utf8(&bytes).map_err(|e| anyhow!("the SVG is not UTF-8: {e}"))?;
        import::svg::read(text, opts)
    };
    outline.map_err(|e| anyhow!("{e}"))
}

/// A float that reads back as the same float, and as a float (`6.0`, not `6`).
fn num(x: f64) -> String {
    format!("{x:?}")
}

fn points(v: &[[f64; 2]]) -> String {
    v.iter()
        .map(|p| format!("[{}, {}]", num(p[0]), num(p[1])))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The `[import]` table's lines (TOML).
fn import_table(source: &str, o: &Outline) -> String {
    let mut s = String::new();
    let p = &o.parts[o.part];
    let _ = writeln!(s, "[import]");
    let _ = writeln!(s, "source = {}", toml_str(source));
    if let Some(l) = &o.layer {
        let _ = writeln!(s, "layer = {}", toml_str(l));
    }
    let _ = writeln!(s, "units = {}", toml_str(o.units.name()));
    let _ = writeln!(s, "part = {}", o.part);
    let _ = writeln!(s, "parts = {}", o.parts.len());
    let _ = writeln!(s, "bbox = [{}]", points(&[p.min, p.max]));
    let _ = writeln!(s, "area = {}", num(p.area));
    let _ = writeln!(s, "tolerance = {}", num(o.tolerance));
    let _ = writeln!(
        s,
        "tolerance_default = {}",
        if o.tolerance_relative {
            "true"
        } else {
            "false"
        }
    );
    let _ = writeln!(s, "gap = {}", num(o.gap_tolerance));
    let _ = writeln!(s, "entities = {}", o.entities);
    if !o.skipped.is_empty() {
        let _ = writeln!(
            s,
            "skipped = {}",
            toml_str(&import::skipped_note(&o.skipped))
        );
    }
    let _ = writeln!(s, "holes = [");
    for h in &o.holes {
        let _ = writeln!(s, "  [{}],", points(h));
    }
    let _ = writeln!(s, "]");
    s
}

fn toml_str(s: &str) -> String {
    // A TOML basic string is a JSON string (the escapes JSON needs are valid in TOML).
    serde_json::to_string(s).expect("a string serialises")
}

/// With holes, the mass properties of the part with them removed (without, the polygon's own
/// are the defaults and nothing is written).
fn holes_mass(o: &Outline) -> Option<import::MassProperties> {
    if o.holes.is_empty() {
        return None;
    }
    o.mass_properties().ok()
}

/// Three points on the outline for the fingers template: the midpoints of the three longest
/// edges.
fn template_points(v: &[[f64; 2]]) -> Vec<(usize, [f64; 2])> {
    let n = v.len();
    let mut edges: Vec<(f64, usize)> = (0..n)
        .map(|i| {
            let (a, b) = (v[i], v[(i + 1) % n]);
            ((b[0] - a[0]).hypot(b[1] - a[1]), i)
        })
        .collect();
    edges.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    edges
        .iter()
        .take(3)
        .map(|&(_, i)| {
            let (a, b) = (v[i], v[(i + 1) % n]);
            (i, [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])])
        })
        .collect()
}

/// The outline as a ready problem file (TOML): the polygon, comments saying what was taken, a
/// commented `[[fingers]]` template, and the `[import]` table.
pub fn outline_toml(source: &str, name: &str, o: &Outline) -> String {
    let mut s = String::new();
    let p = &o.parts[o.part];
    let _ = writeln!(s, "# From {source} by `grasp4 outline`.");
    let _ = writeln!(
        s,
        "# Units: {}{}. Part {} of {} (bounding box {} to {}, area {}), {} vertices.",
        o.units,
        match o.units {
            import::Units::Unitless => " (the DXF states no unit)",
            import::Units::SvgPixels => " (the SVG states no physical size: CSS pixels)",
            _ => "",
        },
        o.part,
        o.parts.len(),
        points(&[p.min]),
        points(&[p.max]),
        num(p.area),
        o.vertices.len()
    );
    let _ = writeln!(
        s,
        "# Curves flattened to a chord tolerance of {}{}; pieces joined within {}.",
        num(o.tolerance),
        if o.tolerance_relative {
            " (the default: 1e-3 of the part's size)"
        } else {
            ""
        },
        num(o.gap_tolerance)
    );
    let _ = writeln!(
        s,
        "# Holes (not grasped): {}.{}",
        o.holes.len(),
        if o.skipped.is_empty() {
            String::new()
        } else {
            format!(" Skipped: {}.", import::skipped_note(&o.skipped))
        }
    );
    let _ = writeln!(s, "name = {}", toml_str(name));
    if let Some(m) = holes_mass(o) {
        let _ = writeln!(
            s,
            "# The centre of mass and lambda (the radius of gyration) of the part with its holes."
        );
        let _ = writeln!(s, "center = [{}, {}]", num(m.center[0]), num(m.center[1]));
        let _ = writeln!(s, "lambda = {}", num(m.radius_of_gyration));
    }
    let _ = writeln!(s, "vertices = [");
    for v in &o.vertices {
        let _ = writeln!(s, "  [{}, {}],", num(v[0]), num(v[1]));
    }
    let _ = writeln!(s, "]");
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "# Three fingers by points on the outline (here the midpoints of the longest edges),"
    );
    let _ = writeln!(
        s,
        "# and the edge for the fourth; then `grasp4 solve` (or `grasp4 synth` for all four)."
    );
    for (i, q) in template_points(&o.vertices) {
        let _ = writeln!(s, "# [[fingers]]");
        let _ = writeln!(
            s,
            "# point = [{}, {}]   # on edge {i}",
            num(q[0]),
            num(q[1])
        );
    }
    let _ = writeln!(s, "# [fourth]");
    let _ = writeln!(s, "# edge = \"any\"");
    let _ = writeln!(s);
    s.push_str(&import_table(source, o));
    s
}

/// The `[import]` table of an outline as JSON (the holes' vertices included).
fn import_json(source: &str, o: &Outline) -> serde_json::Map<String, serde_json::Value> {
    use serde_json::{Value, json};
    let pts = |v: &[[f64; 2]]| Value::Array(v.iter().map(|p| json!([p[0], p[1]])).collect());
    let p = &o.parts[o.part];
    let mut import = serde_json::Map::new();
    import.insert("source".into(), json!(source));
    if let Some(l) = &o.layer {
        import.insert("layer".into(), json!(l));
    }
    import.insert("units".into(), json!(o.units.name()));
    import.insert("part".into(), json!(o.part));
    import.insert("parts".into(), json!(o.parts.len()));
    import.insert("bbox".into(), pts(&[p.min, p.max]));
    import.insert("area".into(), json!(p.area));
    import.insert("tolerance".into(), json!(o.tolerance));
    import.insert("tolerance_default".into(), json!(o.tolerance_relative));
    import.insert("gap".into(), json!(o.gap_tolerance));
    import.insert("entities".into(), json!(o.entities));
    if !o.skipped.is_empty() {
        import.insert("skipped".into(), json!(import::skipped_note(&o.skipped)));
    }
    import.insert(
        "holes".into(),
        Value::Array(o.holes.iter().map(|h| pts(h)).collect()),
    );
    import
}

/// The outline as a ready problem file (JSON); the fingers template is under
/// `import.fingers_template`. Indented two spaces a level, with every point (an array of
/// numbers) on one line: `[x, y]`.
pub fn outline_json(source: &str, name: &str, o: &Outline) -> String {
    use serde_json::{Value, json};
    let pts = |v: &[[f64; 2]]| Value::Array(v.iter().map(|p| json!([p[0], p[1]])).collect());
    let mut import = import_json(source, o);
    import.insert(
        "fingers_template".into(),
        Value::Array(
            template_points(&o.vertices)
                .into_iter()
                .map(|(_, q)| json!({ "point": [q[0], q[1]] }))
                .collect(),
        ),
    );
    let mut doc = serde_json::Map::new();
    doc.insert("name".into(), json!(name));
    if let Some(m) = holes_mass(o) {
        doc.insert("center".into(), json!(m.center));
        doc.insert("lambda".into(), json!(m.radius_of_gyration));
    }
    doc.insert("vertices".into(), pts(&o.vertices));
    doc.insert("import".into(), Value::Object(import));
    let mut s = String::new();
    write_json(&mut s, &Value::Object(doc), 0);
    s.push('\n');
    s
}

/// `serde_json`'s pretty form, except that an array of numbers (a point) stays on one line.
fn write_json(out: &mut String, v: &serde_json::Value, indent: usize) {
    use serde_json::Value;
    let pad = |out: &mut String, n: usize| out.extend(std::iter::repeat_n(' ', 2 * n));
    match v {
        Value::Array(a) if a.is_empty() => out.push_str("[]"),
        Value::Array(a) if a.iter().all(Value::is_number) => {
            out.push('[');
            for (i, x) in a.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                out.push_str(&x.to_string());
            }
            out.push(']');
        }
        Value::Array(a) => {
            out.push_str("[\n");
            for (i, x) in a.iter().enumerate() {
                pad(out, indent + 1);
                write_json(out, x, indent + 1);
                out.push_str(if i + 1 < a.len() { ",\n" } else { "\n" });
            }
            pad(out, indent);
            out.push(']');
        }
        Value::Object(m) if m.is_empty() => out.push_str("{}"),
        Value::Object(m) => {
            out.push_str("{\n");
            for (i, (k, x)) in m.iter().enumerate() {
                pad(out, indent + 1);
                out.push_str(&Value::String(k.clone()).to_string());
                out.push_str(": ");
                write_json(out, x, indent + 1);
                out.push_str(if i + 1 < m.len() { ",\n" } else { "\n" });
            }
            pad(out, indent);
            out.push('}');
        }
        scalar => out.push_str(&scalar.to_string()),
    }
}

/// `grasp4 outline --format table`: what was imported, for a person (not a problem file).
pub fn outline_table(source: &str, o: &Outline) -> String {
    let mut note = serde_json::Value::Object(import_json(source, o));
    if let Some(m) = note.as_object_mut() {
        m.insert("holes".into(), serde_json::Value::from(o.holes.len()));
    }
    let p = &o.parts[o.part];
    let mut s = String::new();
    let _ = writeln!(s, "grasp4 outline: {source}");
    s.push_str(&outline_summary(&note));
    let _ = writeln!(
        s,
        "  polygon: {} vertices, x {} to {}, y {} to {}",
        o.vertices.len(),
        num(p.min[0]),
        num(p.max[0]),
        num(p.min[1]),
        num(p.max[1])
    );
    for (i, q) in o.parts.iter().enumerate() {
        let _ = writeln!(
            s,
            "  part {i}{}: x {} to {}, y {} to {}, area {}, {} hole{}, {} vertices",
            if i == o.part { " (taken)" } else { "" },
            num(q.min[0]),
            num(q.max[0]),
            num(q.min[1]),
            num(q.max[1]),
            num(q.area),
            q.holes,
            if q.holes == 1 { "" } else { "s" },
            q.vertices
        );
    }
    s
}

/// A drawing given where a problem file is expected: the problem file `grasp4 outline` prints
/// (TOML), with default import options.
pub fn drawing_as_problem(path: &Path) -> Result<String> {
    let o = read_outline(path, &ImportOptions::default())?;
    let name = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("outline");
    Ok(outline_toml(&path.display().to_string(), name, &o))
}

/// `outline = "part.dxf"` in a problem file: the text with `outline`, `layer`, `part`,
/// `tolerance` and `gap` replaced by the imported `vertices` and an `[import]` table; `None` when
/// the file has no `outline`. `file` is the problem file (the drawing's path is relative to it).
pub fn expand_outline(text: &str, json: bool, file: &Path) -> Result<Option<String>> {
    let mut doc: serde_json::Map<String, serde_json::Value> = if json {
        match serde_json::from_str(text) {
            Ok(serde_json::Value::Object(m)) => m,
            // Not an object, or not JSON: the parser's own error comes later.
            _ => return Ok(None),
        }
    } else {
        match toml::from_str::<toml::Table>(text) {
            Ok(t) => match serde_json::to_value(t) {
                Ok(serde_json::Value::Object(m)) => m,
                _ => return Ok(None),
            },
            Err(_) => return Ok(None),
        }
    };
    let Some(outline) = doc.remove("outline") else {
        return Ok(None);
    };
    let serde_json::Value::String(rel) = outline else {
        return Err(InputError::problem(
            "outline",
            "expected the path of a .dxf or .svg file (a string)",
        )
        .into());
    };
    if doc.contains_key("vertices") {
        return Err(InputError::problem(
            "outline",
            "give either `vertices` or `outline`, not both",
        )
        .into());
    }
    let num =
        |doc: &mut serde_json::Map<String, serde_json::Value>, key: &str| -> Result<Option<f64>> {
            match doc.remove(key) {
                None => Ok(None),
                Some(v) => v.as_f64().map(Some).ok_or_else(|| {
                    InputError::problem(key, &format!("expected a number, got {v}")).into()
                }),
            }
        };
    let opts = ImportOptions {
        layer: match doc.remove("layer") {
            None => None,
            Some(serde_json::Value::String(s)) => Some(s),
            Some(v) => {
                return Err(
                    InputError::problem("layer", &format!("expected a string, got {v}")).into(),
                );
            }
        },
        part: match doc.remove("part") {
            None => None,
            Some(v) => Some(v.as_u64().map(|p| p as usize).ok_or_else(|| {
                anyhow::Error::from(InputError::problem(
                    "part",
                    &format!("expected an integer >= 0, got {v}"),
                ))
            })?),
        },
        tolerance: num(&mut doc, "tolerance")?,
        gap: num(&mut doc, "gap")?,
    };
    let path = file.parent().unwrap_or(Path::new("")).join(&rel);
    if !is_drawing(&path) {
        return Err(
            InputError::problem("outline", &format!("{rel:?} is not a .dxf or .svg file")).into(),
        );
    }
    let o = read_outline(&path, &opts).with_context(|| format!("outline {}", path.display()))?;
    // The rewritten problem, in TOML (JSON values convert; key order is kept).
    let mut out = toml::Table::new();
    for (k, v) in doc {
        if k == "vertices" || k == "import" {
            continue;
        }
        let v: toml::Value =
            serde_json::from_value(v).map_err(|e| InputError::problem(&k, &e.to_string()))?;
        out.insert(k, v);
    }
    let vertices: toml::Value = o
        .vertices
        .iter()
        .map(|p| toml::Value::Array(vec![p[0].into(), p[1].into()]))
        .collect::<Vec<_>>()
        .into();
    out.insert("vertices".into(), vertices);
    // The part's mass properties with its holes removed, unless the file gives its own.
    if let Some(m) = holes_mass(&o) {
        if !out.contains_key("center") {
            out.insert(
                "center".into(),
                toml::Value::Array(vec![m.center[0].into(), m.center[1].into()]),
            );
        }
        if !out.contains_key("lambda") {
            out.insert("lambda".into(), m.radius_of_gyration.into());
        }
    }
    let table: toml::Table = toml::from_str(&import_table(&path.display().to_string(), &o))
        .map_err(|e| anyhow!("internal: the [import] table does not parse: {e}"))?;
    if let Some(t) = table.get("import") {
        out.insert("import".into(), t.clone());
    }
    Ok(Some(toml::to_string(&out).map_err(|e| {
        anyhow!("internal: cannot write the problem: {e}")
    })?))
}

/// A number for a person: 6 significant digits, shortest form (`0.0001`, `2364.22`).
fn sig(x: f64) -> String {
    format!("{x:.5e}")
        .parse::<f64>()
        .map_or_else(|_| x.to_string(), |r| r.to_string())
}

/// The lines of a text table that say what an imported outline is (the record's `outline`, the
/// `[import]` table with the holes as a count): the drawing, its units, the contour taken, the
/// holes ignored, the skipped entities and the tolerances. Each line starts with two spaces.
pub fn outline_summary(note: &serde_json::Value) -> String {
    let s = |k: &str| note.get(k).and_then(|v| v.as_str());
    let n = |k: &str| note.get(k).and_then(|v| v.as_f64());
    let u = |k: &str| note.get(k).and_then(|v| v.as_u64());
    let units = s("units").unwrap_or("unitless");
    let stated = match units {
        "unitless" => " (the DXF states no unit)",
        "px" => " (the SVG states no physical size: CSS pixels)",
        _ => "",
    };
    let mut o = String::new();
    let _ = write!(o, "  outline: {}", s("source").unwrap_or("drawing"));
    if let Some(l) = s("layer") {
        let _ = write!(o, ", layer {l:?}");
    }
    let _ = writeln!(o, "; units {units}{stated}");
    let holes = match note.get("holes") {
        Some(serde_json::Value::Array(h)) => h.len() as u64,
        Some(v) => v.as_u64().unwrap_or(0),
        None => 0,
    };
    let _ = writeln!(
        o,
        "  contour taken: part {} of {} (area {}), {} hole{} ignored (not grasped), from {} \
         entit{}",
        u("part").unwrap_or(0),
        u("parts").unwrap_or(1),
        n("area").map(sig).unwrap_or_else(|| "?".into()),
        holes,
        if holes == 1 { "" } else { "s" },
        u("entities").unwrap_or(0),
        if u("entities") == Some(1) { "y" } else { "ies" }
    );
    let _ = writeln!(o, "  skipped: {}", s("skipped").unwrap_or("nothing"));
    let _ = writeln!(
        o,
        "  chord tolerance {}{}, gap tolerance {}",
        n("tolerance").map(sig).unwrap_or_else(|| "?".into()),
        if note.get("tolerance_default").and_then(|v| v.as_bool()) == Some(true) {
            " (default: 1e-3 of the part's size)"
        } else {
            " (given)"
        },
        n("gap").map(sig).unwrap_or_else(|| "?".into())
    );
    o
}

/// The problem text as a JSON value (TOML converted), if it parses.
fn as_value(text: &str, format: crate::cli::input::InputFormat) -> Option<serde_json::Value> {
    match format {
        crate::cli::input::InputFormat::Json => serde_json::from_str(text).ok(),
        crate::cli::input::InputFormat::Toml => toml::from_str::<toml::Table>(text)
            .ok()
            .and_then(|t| serde_json::to_value(t).ok()),
    }
}

/// What a problem file says about its imported outline: the holes, and a caption (units and
/// tolerances); nothing for a typed-in polygon.
pub fn import_info(
    text: &str,
    format: crate::cli::input::InputFormat,
) -> (Vec<Vec<[f64; 2]>>, Option<String>) {
    let Some(v) = as_value(text, format) else {
        return (Vec::new(), None);
    };
    let Some(imp) = v.get("import") else {
        return (Vec::new(), None);
    };
    let pair = |p: &serde_json::Value| -> Option<[f64; 2]> {
        Some([p.get(0)?.as_f64()?, p.get(1)?.as_f64()?])
    };
    let holes: Vec<Vec<[f64; 2]>> = imp
        .get("holes")
        .and_then(|h| h.as_array())
        .map(|hs| {
            hs.iter()
                .filter_map(|h| h.as_array()?.iter().map(pair).collect::<Option<Vec<_>>>())
                .collect()
        })
        .unwrap_or_default();
    let caption = format!(
        "{}: {}, part {} of {}, {} hole{} (not grasped), chord tolerance {}{}",
        imp.get("source")
            .and_then(|s| s.as_str())
            .unwrap_or("drawing"),
        imp.get("units")
            .and_then(|s| s.as_str())
            .unwrap_or("unitless"),
        imp.get("part").and_then(|p| p.as_u64()).unwrap_or(0),
        imp.get("parts").and_then(|p| p.as_u64()).unwrap_or(1),
        holes.len(),
        if holes.len() == 1 { "" } else { "s" },
        imp.get("tolerance")
            .and_then(|t| t.as_f64())
            .map(|t| format!("{t:.3e}"))
            .unwrap_or_else(|| "?".into()),
        imp.get("skipped")
            .and_then(|s| s.as_str())
            .map(|s| format!("; skipped {s}"))
            .unwrap_or_default()
    );
    (holes, Some(caption))
}

/// Whether a problem text gives `[[fingers]]` (if it does not parse, the parser will say why).
pub fn has_fingers(text: &str, format: crate::cli::input::InputFormat) -> bool {
    as_value(text, format).is_none_or(|v| v.get("fingers").is_some())
}
