//! Output for scripts and CI (issue 12): `--quiet`, error records with their position as
//! keys, tables labelled by file and aligned at any precision, CSV, `--relative-to`, values
//! meant as 0 written as 0, the progress bar's first frame.

use serde_json::Value;
use std::path::Path;
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn grasp4(args: &[&str]) -> (Option<i32>, String, String) {
    grasp4_in(root(), args)
}

fn grasp4_in(dir: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(assert_cmd::cargo::cargo_bin!("grasp4"))
        .current_dir(dir)
        .args(args)
        .stdin(std::process::Stdio::null())
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

fn examples() -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(root().join("polygons"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| format!("polygons/{}", p.file_name().unwrap().to_str().unwrap()))
        .collect();
    v.sort();
    v
}

/// Every number of `v` with its key path.
fn numbers(v: &Value, path: &str, out: &mut Vec<(String, f64)>) {
    match v {
        Value::Number(n) => out.push((path.to_string(), n.as_f64().unwrap())),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, x)| numbers(x, &format!("{path}[{i}]"), out)),
        Value::Object(o) => o
            .iter()
            .for_each(|(k, x)| numbers(x, &format!("{path}.{k}"), out)),
        _ => {}
    }
}

/// `internal_bound.value` was 6.123e-17 (cos π/2) and qualities 2.7e-17 for values meant as 0.
#[test]
fn values_meant_as_zero_are_written_as_zero() {
    for f in examples() {
        for cmd in ["solve", "quality", "synth"] {
            let (_, out, _) = grasp4(&[cmd, &f]);
            for line in out.lines() {
                let v: Value = serde_json::from_str(line).unwrap();
                let mut nums = Vec::new();
                numbers(&v, "", &mut nums);
                for (k, x) in nums {
                    assert!(
                        x == 0.0 || x.abs() > 1e-15,
                        "{cmd} {f}: {k} = {x:e} is 0 up to rounding"
                    );
                }
            }
        }
    }
    // A real value of that size in a part drawn small is kept: lengths snap relative to the
    // part's size, not to 1.
    let (_, out, _) = grasp4(&["solve", "polygons/square.toml"]);
    let big: Value = serde_json::from_str(&out).unwrap();
    let text = std::fs::read_to_string(root().join("polygons/square.toml")).unwrap();
    let mut t: toml::Table = toml::from_str(&text).unwrap();
    let s = 1e-20;
    let verts: Vec<Vec<f64>> = t["vertices"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            p.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_float().or(x.as_integer().map(|i| i as f64)).unwrap() * s)
                .collect()
        })
        .collect();
    t.insert("vertices".into(), toml::Value::try_from(verts).unwrap());
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("tiny.toml"), toml::to_string(&t).unwrap()).unwrap();
    let (_, out, err) = grasp4_in(dir.path(), &["solve", "tiny.toml"]);
    let tiny: Value = serde_json::from_str(&out).unwrap_or_else(|_| panic!("{err}"));
    let (bp, tp) = (&big["contact"]["point"], &tiny["contact"]["point"]);
    for i in 0..2 {
        let (b, t) = (bp[i].as_f64().unwrap(), tp[i].as_f64().unwrap());
        assert!(
            (t - b * s).abs() <= 1e-9 * s,
            "point[{i}]: {t:e} vs {b} x {s:e}"
        );
    }
}

/// The synth table printed `-0.0000` (a roundoff-sized negative `at`).
#[test]
fn synth_table_prints_no_negative_zero() {
    for f in examples() {
        let (_, out, _) = grasp4(&["synth", &f, "--format", "table"]);
        let neg_zero = out
            .split(|c: char| c.is_whitespace() || "(),[]".contains(c))
            .any(|w| w.starts_with("-0.") && w[3..].bytes().all(|b| b == b'0'));
        assert!(!neg_zero, "{f}:\n{out}");
    }
}

/// `paper.steps` said `q` where everything else says `quality`.
#[test]
fn paper_steps_say_quality() {
    let (_, out, _) = grasp4(&["solve", "polygons/square.toml"]);
    let v: Value = serde_json::from_str(&out).unwrap();
    let steps = v["paper"]["steps"].as_array().unwrap();
    assert!(!steps.is_empty());
    for s in steps {
        let s = s.as_object().unwrap();
        assert!(s.contains_key("quality") && !s.contains_key("q"), "{s:?}");
    }
}

/// The finger tables: every row ends where the header ends (right-aligned columns), at any
/// `--precision` (at 8 the numbers overflowed their 10-character columns).
#[test]
fn table_columns_stay_aligned_at_any_precision() {
    for prec in ["0", "4", "8", "12", "17"] {
        for (cmd, f) in [
            ("solve", "paper/paper-case1.toml"),
            ("quality", "grasps/square-four.toml"),
            ("synth", "polygons/square.toml"),
        ] {
            let (_, out, _) = grasp4(&[cmd, f, "--format", "table", "--precision", prec]);
            let lines: Vec<&str> = out.lines().collect();
            let header = lines
                .iter()
                .position(|l| l.starts_with("  finger"))
                .unwrap();
            let rows: Vec<&str> = lines[header..]
                .iter()
                .take_while(|l| {
                    l.trim_start()
                        .starts_with(|c: char| c.is_ascii_digit() || c == 'f')
                })
                .map(|l| l.split("   R_edge").next().unwrap())
                .collect();
            assert!(rows.len() >= 4, "{cmd} --precision {prec}:\n{out}");
            // Each column's right edge: the ends of the non-blank runs.
            let edges = |l: &str| -> Vec<usize> {
                let b = l.as_bytes();
                (0..b.len())
                    .filter(|&i| b[i] != b' ' && (i + 1 == b.len() || b[i + 1] == b' '))
                    .collect()
            };
            let want = edges(rows[0]);
            for r in &rows[1..] {
                // The synth table's point column is one cell with a space inside.
                let got: Vec<usize> = edges(r);
                assert!(
                    want.iter().all(|e| got.contains(e)),
                    "{cmd} --precision {prec}: misaligned\n{}\n{r}",
                    rows[0]
                );
            }
        }
    }
}

/// `--format table` on a batch labelled each block by `name` (two files with the same name
/// could not be told apart): the label is the file, then the name.
#[test]
fn table_blocks_are_labelled_by_file() {
    let dir = tempfile::tempdir().unwrap();
    for cmd in ["solve", "quality", "synth"] {
        // quality evaluates a four-finger grasp (the problem file plus its fourth contact).
        let src = if cmd == "quality" {
            "grasps/square-four.toml"
        } else {
            "polygons/square.toml"
        };
        let sq = std::fs::read_to_string(root().join(src)).unwrap();
        std::fs::write(dir.path().join("a.toml"), &sq).unwrap();
        std::fs::write(dir.path().join("b.toml"), &sq).unwrap();
        let name = if cmd == "quality" {
            "square-four"
        } else {
            "square"
        };
        let (_, out, _) = grasp4_in(dir.path(), &[cmd, "a.toml", "b.toml", "--format", "table"]);
        let titles: Vec<&str> = out.lines().filter(|l| l.starts_with("grasp4 ")).collect();
        assert_eq!(
            titles,
            [
                format!("grasp4 {cmd}: a.toml ({name})"),
                format!("grasp4 {cmd}: b.toml ({name})")
            ],
            "{out}"
        );
    }
}

/// Error records carry `name`, `line`, `column` and `field` as keys beside the message, so
/// that a script can group them without parsing text.
#[test]
fn error_records_carry_name_and_position() {
    let dir = tempfile::tempdir().unwrap();
    let sq = std::fs::read_to_string(root().join("polygons/square.toml")).unwrap();
    // A syntax error on line 3 (TOML), a value error, an unknown key.
    std::fs::write(
        dir.path().join("a.toml"),
        "name = \"broken\"\n\nvertices = [[0, 0],\n= 3\n",
    )
    .unwrap();
    let bad_edge = sq.replace("edge = 3", "edge = 17");
    assert_ne!(bad_edge, sq);
    std::fs::write(dir.path().join("b.toml"), bad_edge).unwrap();
    std::fs::write(
        dir.path().join("c.json"),
        "{\"name\": \"c\",\n  \"colour\": 1}\n",
    )
    .unwrap();
    let (code, out, _) = grasp4_in(dir.path(), &["solve", "a.toml", "b.toml", "c.json"]);
    assert_eq!(code, Some(2));
    let recs: Vec<Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    for r in &recs {
        let keys: Vec<&String> = r.as_object().unwrap().keys().collect();
        assert_eq!(
            keys,
            ["file", "line", "column", "field", "name", "error"],
            "{r}"
        );
    }
    assert_eq!(recs[0]["name"], "broken");
    assert_eq!(recs[0]["line"], 4, "{}", recs[0]);
    assert!(recs[0]["column"].as_u64().is_some(), "{}", recs[0]);
    assert_eq!(recs[1]["name"], "square");
    assert_eq!(recs[1]["field"], "fourth.edge", "{}", recs[1]);
    assert_eq!(recs[2]["name"], "c");
    assert_eq!(recs[2]["field"], "colour", "{}", recs[2]);
    assert_eq!(recs[2]["line"], 2, "{}", recs[2]);
    // --lines: `line` is the input's line, the column the parser's.
    let lines = "{\"name\": \"ok\"}\n\n{\"name\": \"x\", \"vertices\": oops}\n";
    std::fs::write(dir.path().join("in.jsonl"), lines).unwrap();
    let (_, out, _) = grasp4_in(dir.path(), &["solve", "--lines", "in.jsonl"]);
    let recs: Vec<Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(recs[1]["line"], 3);
    assert!(recs[1]["column"].as_u64().unwrap() > 20, "{}", recs[1]);
    assert_eq!(recs[1]["name"], "x", "read from a line that does not parse");
}

/// `--quiet`: no progress bar (drawn on a terminal: run under `script`, which gives the child
/// a pseudo-terminal), only records and errors.
#[cfg(target_os = "linux")]
#[test]
fn quiet_draws_no_progress_bar() {
    if Command::new("script").arg("--version").output().is_err() {
        eprintln!("skipped: no `script` (util-linux) to give the run a terminal");
        return;
    }
    // More than 1,000 inputs: the bar is drawn from the first chunk on.
    let dir = tempfile::tempdir().unwrap();
    let hex = std::fs::read_to_string(root().join("polygons/hexagon.json")).unwrap();
    for i in 0..1100 {
        std::fs::write(dir.path().join(format!("h{i:04}.json")), &hex).unwrap();
    }
    let bin = assert_cmd::cargo::cargo_bin!("grasp4")
        .display()
        .to_string();
    let stderr_of = |quiet: &str| {
        let cmd = format!("{bin} solve . {quiet} >/dev/null");
        let out = Command::new("script")
            .current_dir(dir.path())
            .args(["-qec", &cmd, "/dev/null"])
            .stdin(std::process::Stdio::null())
            .output()
            .unwrap();
        String::from_utf8_lossy(&out.stdout).to_string()
    };
    let loud = stderr_of("");
    assert!(
        loud.contains("/1100"),
        "a progress bar without --quiet: {loud:?}"
    );
    let quiet = stderr_of("--quiet");
    assert_eq!(quiet.trim(), "", "--quiet printed {quiet:?}");
}

/// `file` is the path as typed; `--relative-to DIR` writes it relative to DIR (for golden
/// files that do not depend on the working directory).
#[test]
fn relative_to_rewrites_file() {
    let abs = root().join("polygons/square.toml");
    let abs = abs.to_str().unwrap();
    let file = |args: &[&str], dir: &Path| {
        let (_, out, err) = grasp4_in(dir, args);
        let v: Value = serde_json::from_str(out.lines().next().unwrap_or(""))
            .unwrap_or_else(|_| panic!("{err}"));
        v["file"].as_str().unwrap().to_string()
    };
    assert_eq!(file(&["solve", abs], root()), abs, "as typed");
    assert_eq!(
        file(&["solve", abs, "--relative-to", "."], root()),
        "polygons/square.toml"
    );
    assert_eq!(
        file(
            &[
                "solve",
                "./polygons/../polygons/square.toml",
                "--relative-to",
                "polygons"
            ],
            root()
        ),
        "square.toml"
    );
    let docs = root().join("docs");
    let grasp = root().join("grasps/square-four.toml");
    assert_eq!(
        file(
            &["quality", grasp.to_str().unwrap(), "--relative-to", "."],
            &docs
        ),
        "../grasps/square-four.toml"
    );
    assert_eq!(
        file(
            &["synth", "../polygons/square.toml", "--relative-to", ".."],
            &docs
        ),
        "polygons/square.toml"
    );
}

/// Fields of one CSV line (RFC 4180 quoting).
fn csv_fields(line: &str) -> Vec<String> {
    let (mut out, mut cur, mut quoted) = (Vec::new(), String::new(), false);
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => out.push(std::mem::take(&mut cur)),
            (c, _) => cur.push(c),
        }
    }
    out.push(cur);
    out
}

/// `--format csv`: a header (the one docs/formats.md documents), then one row per input with
/// as many fields, the same `file`, `name`, `force_closure` and `quality` as the JSON records;
/// a bad input's row carries its message in `error`.
#[test]
fn csv_has_the_documented_header_and_one_row_per_input() {
    let doc = std::fs::read_to_string(root().join("docs/formats.md")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    for f in examples() {
        let to = dir.path().join(Path::new(&f).file_name().unwrap());
        std::fs::copy(root().join(&f), to).unwrap();
    }
    std::fs::write(
        dir.path().join("zz-bad.toml"),
        "name = \"bad, \\\"quoted\\\"\"\nvertices = [[0, 0],\n= 3\n",
    )
    .unwrap();
    for cmd in ["solve", "quality", "synth"] {
        let (_, csv, _) = grasp4_in(dir.path(), &[cmd, ".", "--format", "csv"]);
        let (_, json, _) = grasp4_in(dir.path(), &[cmd, "."]);
        let rows: Vec<&str> = csv.lines().collect();
        let header = csv_fields(rows[0]);
        assert!(
            doc.contains(&format!("`{}`", rows[0])),
            "{cmd}: header {} not in docs/formats.md",
            rows[0]
        );
        let recs: Vec<Value> = json
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        assert_eq!(rows.len() - 1, recs.len(), "{cmd}: one row per input");
        let col = |name: &str| header.iter().position(|h| h == name).unwrap();
        for (row, rec) in rows[1..].iter().zip(&recs) {
            let r = csv_fields(row);
            assert_eq!(r.len(), header.len(), "{cmd}: {row}");
            assert_eq!(r[col("file")], rec["file"].as_str().unwrap());
            assert_eq!(r[col("name")], rec["name"].as_str().unwrap_or(""), "{row}");
            if let Some(e) = rec.get("error") {
                assert!(!r[col("error")].is_empty(), "{row}");
                assert!(
                    e.as_str()
                        .unwrap()
                        .starts_with(r[col("error")].split(": ").next().unwrap())
                );
            } else {
                assert_eq!(r[col("force_closure")], rec["force_closure"].to_string());
                let q: f64 = r[col("quality")].parse().unwrap();
                assert_eq!(q, rec["quality"].as_f64().unwrap(), "{cmd}: {row}");
                assert_eq!(r[col("error")], "");
            }
        }
    }
}
