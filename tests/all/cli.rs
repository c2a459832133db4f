//! The `grasp4 solve` command line: flags, exit codes (0 optimum, 1 no force closure, 2 bad
//! input or usage), error messages (file, field, line), JSON and table output, golden files.
//!
//! Golden files: `tests/golden/<stem>.json` for every example in `polygons/`, and
//! `tests/golden/<stem>.table.txt` for the two paper examples. Regenerate them with
//! `GRASP4_BLESS=1 cargo test --test all cli::golden` (and review the diff).

use assert_cmd::Command;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Stdio;

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// `grasp4`, run from the package root (so that `polygons/…` paths and the `file` field of the
/// golden files are stable).
fn grasp4() -> Command {
    let mut c = assert_cmd::cargo::cargo_bin_cmd!("grasp4");
    c.current_dir(root());
    c
}

fn bin() -> &'static Path {
    assert_cmd::cargo::cargo_bin!("grasp4")
}

/// The result of one run.
struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn run(cmd: &mut Command) -> Run {
    let out = cmd.output().expect("grasp4 runs");
    Run {
        code: out.status.code(),
        stdout: String::from_utf8(out.stdout).expect("stdout is UTF-8"),
        stderr: String::from_utf8(out.stderr).expect("stderr is UTF-8"),
    }
}

fn json(s: &str) -> Value {
    serde_json::from_str(s).unwrap_or_else(|e| panic!("not JSON ({e}): {s}"))
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn close(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, want {want} (tolerance {tol})"
    );
}

/// The 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle:?} not in {text}"));
    text[..at].matches('\n').count() + 1
}

/// The three fixed fingers of [`square`] (all on edges 0, 1, 2 of the unit square).
const F0: &str = "edge = 0\nat = 0.3";
const F1: &str = "edge = 1\nat = 0.6";
const F2: &str = "edge = 2\nat = 0.5";

/// A polygon-mode problem on the unit square: `top` (extra top-level keys) and `vertices`, the
/// fingers, and the body of `[fourth]`.
fn polygon(vertices: &str, top: &str, fingers: &[&str], fourth: &str) -> String {
    let mut s = format!("name = \"test\"\nvertices = {vertices}\n{top}\n");
    for fi in fingers {
        s.push_str(&format!("\n[[fingers]]\n{fi}\n"));
    }
    s.push_str(&format!("\n[fourth]\n{fourth}\n"));
    s
}

const SQUARE: &str = "[[0, 0], [1, 0], [1, 1], [0, 1]]";

/// The unit-square problem with one part changed.
fn square(top: &str, fingers: &[&str], fourth: &str) -> String {
    polygon(SQUARE, top, fingers, fourth)
}

/// The paper's Case 1 example (wrench mode) with the fingers and `[fourth]` replaceable.
fn wrench(top: &str, fingers: &[&str], fourth: &str) -> String {
    let mut s = format!("name = \"wrench\"\n{top}\n");
    for fi in fingers {
        s.push_str(&format!("\n[[fingers]]\n{fi}\n"));
    }
    s.push_str(&format!("\n[fourth]\n{fourth}\n"));
    s
}

const W0: &str = "alpha = 0.0\ntau = -0.2";
const W1: &str = "alpha = 4.9574\ntau = 0.5";
const W2: &str = "alpha = 2.7744\ntau = 1.0";
const W4: &str = "alpha = 4.1123\ntau_range = [-2.4630, -0.1609]";

/// Writes `text` to `name` in a fresh directory and runs `grasp4 solve name` there.
fn solve_text(name: &str, text: &str, extra: &[&str]) -> Run {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join(name), text).unwrap();
    let mut c = assert_cmd::cargo::cargo_bin_cmd!("grasp4");
    c.current_dir(dir.path()).arg("solve").arg(name).args(extra);
    run(&mut c)
}

/// Asserts the contract for a bad input: exit 2, nothing on stdout, one message on stderr that
/// starts with `grasp4: <file>: ` and contains every `needle`; no panic. Returns stderr.
fn assert_bad(name: &str, text: &str, needles: &[&str]) -> String {
    let r = solve_text(name, text, &[]);
    check_bad(&r, name, needles);
    r.stderr
}

fn check_bad(r: &Run, name: &str, needles: &[&str]) {
    assert_eq!(
        r.code,
        Some(2),
        "exit code for {name}; stderr: {}",
        r.stderr
    );
    assert_eq!(r.stdout, "", "nothing on stdout for the bad {name}");
    assert!(
        r.stderr.starts_with(&format!("grasp4: {name}: ")),
        "stderr names the file {name}: {}",
        r.stderr
    );
    assert_eq!(
        r.stderr.matches("grasp4: ").count(),
        1,
        "one message: {}",
        r.stderr
    );
    assert!(!r.stderr.contains("panicked"), "panic: {}", r.stderr);
    for n in needles {
        assert!(
            r.stderr.contains(n),
            "stderr for {name} should contain {n:?}:\n{}",
            r.stderr
        );
    }
}

/// Asserts that a TOML/JSON parse error gives the line of `needle` in `text`.
fn assert_bad_at_line(name: &str, text: &str, line_needle: &str, needles: &[&str]) -> String {
    let line = line_of(text, line_needle);
    let mut all = needles.to_vec();
    let l = format!("line {line},");
    all.push(&l);
    assert_bad(name, text, &all)
}

fn examples() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = ["polygons", "paper"]
        .iter()
        .flat_map(|d| std::fs::read_dir(root().join(d)).unwrap())
        .map(|e| e.unwrap().path())
        .filter(|p| {
            matches!(
                p.extension().and_then(|e| e.to_str()),
                Some("toml" | "json")
            )
        })
        .collect();
    v.sort();
    assert!(!v.is_empty(), "no examples in polygons/");
    v
}

fn rel(p: &Path) -> String {
    p.strip_prefix(root())
        .unwrap()
        .to_str()
        .unwrap()
        .replace('\\', "/")
}

fn bless() -> bool {
    std::env::var("GRASP4_BLESS").is_ok_and(|v| v == "1")
}

/// Compares `actual` with the golden file (or rewrites it when blessing); collects failures.
fn golden(path: &Path, actual: &str, failures: &mut Vec<String>) {
    if bless() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, actual).unwrap();
        return;
    }
    match std::fs::read_to_string(path) {
        Ok(want) if want == actual => {}
        Ok(want) => failures.push(format!(
            "{} differs:\n--- golden\n{want}\n+++ actual\n{actual}",
            path.display()
        )),
        Err(e) => failures.push(format!(
            "{}: {e} (run with GRASP4_BLESS=1 to create it)",
            path.display()
        )),
    }
}

// ---------------------------------------------------------------------------------------------
// The unmodified base problems solve (so each bad input below differs by one thing only)
// ---------------------------------------------------------------------------------------------

#[test]
fn base_square_problem_solves() {
    let r = solve_text("square.toml", &square("", &[F0, F1, F2], "edge = 3"), &[]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert_eq!(r.stderr, "");
    let v = json(&r.stdout);
    assert_eq!(v["force_closure"], true);
    assert_eq!(v["mode"], "polygon");
}

#[test]
fn base_wrench_problem_solves() {
    let r = solve_text("wrench.toml", &wrench("", &[W0, W1, W2], W4), &[]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let v = json(&r.stdout);
    assert_eq!(v["mode"], "wrench");
    assert_eq!(v["case"], 1);
}

#[test]
fn base_square_problem_solves_as_json() {
    let text = r#"{"name": "j", "vertices": [[0,0],[1,0],[1,1],[0,1]],
 "fingers": [{"edge": 0, "at": 0.3}, {"edge": 1, "at": 0.6}, {"edge": 2, "at": 0.5}],
 "fourth": {"edge": 3}}
"#;
    let r = solve_text("square.json", text, &[]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert_eq!(json(&r.stdout)["force_closure"], true);
}

// ---------------------------------------------------------------------------------------------
// Bad inputs: exit 2, empty stdout, stderr names the file and the field (and line, column)
// ---------------------------------------------------------------------------------------------

#[test]
fn bad_malformed_toml() {
    let text = square("", &[F0, F1, F2], "edge = 3").replacen("[[fingers]]", "[[fingers]", 1);
    assert_bad_at_line(
        "malformed.toml",
        &text,
        "[[fingers]\n",
        &["TOML parse error", "column"],
    );
}

#[test]
fn bad_malformed_json() {
    let text = "{\"vertices\": [[0,0],[1,0],[1,1],[0,1]],\n \"fingers\": [{\"edge\": 0, \"at\": 0.3},\n   {\"edge\": 1 \"at\": 0.6}]}\n";
    assert_bad(
        "malformed.json",
        text,
        &[
            "JSON parse error",
            "line 3, column 15",
            "\"edge\": 1 \"at\"",
        ],
    );
}

#[test]
fn bad_unknown_key_in_fourth() {
    let text = square("", &[F0, F1, F2], "edge = 3\ncolour = \"red\"");
    assert_bad_at_line(
        "unknown-key.toml",
        &text,
        "colour",
        &["unknown field `colour`"],
    );
}

#[test]
fn bad_unknown_top_level_key() {
    let text = square("frobnicate = 1", &[F0, F1, F2], "edge = 3");
    assert_bad_at_line(
        "unknown-top.toml",
        &text,
        "frobnicate",
        &["unknown field `frobnicate`"],
    );
}

#[test]
fn bad_unknown_key_in_finger() {
    let text = square("", &[F0, "edge = 1\nat = 0.6\nforce = 2", F2], "edge = 3");
    assert_bad_at_line(
        "unknown-finger-key.toml",
        &text,
        "force",
        &["unknown field `force`"],
    );
}

#[test]
fn bad_unknown_key_json() {
    let text = "{\"vertices\": [[0,0],[1,0],[1,1],[0,1]],\n \"fingers\": [{\"edge\": 0, \"at\": 0.3, \"force\": 2}, {\"edge\": 1, \"at\": 0.6}, {\"edge\": 2, \"at\": 0.5}],\n \"fourth\": {\"edge\": 3}}\n";
    assert_bad(
        "unknown-key.json",
        text,
        &["unknown field `force`", "line 2, column"],
    );
}

#[test]
fn bad_wrong_type_margin_string() {
    let text = square("", &[F0, F1, F2], "edge = 3\nmargin = \"wide\"");
    assert_bad_at_line(
        "wrong-type.toml",
        &text,
        "margin",
        &["margin = \"wide\"", "invalid type: string \"wide\""],
    );
}

#[test]
fn bad_wrong_type_at_string() {
    let text = square("", &["edge = 0\nat = \"half\"", F1, F2], "edge = 3");
    assert_bad_at_line(
        "wrong-type-at.toml",
        &text,
        "\"half\"",
        &["at = \"half\"", "invalid type"],
    );
}

#[test]
fn bad_wrong_type_vertices_not_an_array() {
    let text = polygon("5", "", &[F0, F1, F2], "edge = 3");
    assert_bad_at_line(
        "wrong-type-vertices.toml",
        &text,
        "vertices",
        &["vertices = 5", "invalid type"],
    );
}

#[test]
fn bad_wrong_type_edge_float() {
    let text = square("", &["edge = 1.5\nat = 0.3", F1, F2], "edge = 3");
    assert_bad_at_line(
        "wrong-type-edge.toml",
        &text,
        "edge = 1.5",
        &["edge = 1.5", "invalid type"],
    );
}

#[test]
fn bad_negative_edge_index() {
    let text = square("", &[F0, F1, F2], "edge = -1");
    assert_bad_at_line(
        "negative-edge.toml",
        &text,
        "edge = -1",
        &["edge = -1", "expected an edge index"],
    );
}

#[test]
fn bad_wrong_type_json() {
    let text = "{\"vertices\": [[0,0],[1,0],[1,1],[0,1]],\n \"fingers\": [{\"edge\": 0, \"at\": 0.3}, {\"edge\": 1, \"at\": 0.6}, {\"edge\": 2, \"at\": 0.5}],\n \"fourth\": {\"edge\": \"three\"}}\n";
    assert_bad(
        "wrong-type.json",
        text,
        &[
            "line 3, column 27",
            "\"fourth\": {\"edge\": \"three\"}",
            "expected an edge index",
        ],
    );
}

#[test]
fn bad_nan_at() {
    let text = square("", &["edge = 0\nat = nan", F1, F2], "edge = 3");
    assert_bad("nan-at.toml", &text, &["fingers[1].at", "finite", "NaN"]);
}

#[test]
fn bad_inf_vertex() {
    let text = polygon(
        "[[0, 0], [inf, 0], [1, 1], [0, 1]]",
        "",
        &[F0, F1, F2],
        "edge = 3",
    );
    assert_bad(
        "inf-vertex.toml",
        &text,
        &["vertices", "vertex 1", "non-finite"],
    );
}

#[test]
fn bad_inf_margin() {
    let text = square("", &[F0, F1, F2], "edge = 3\nmargin = inf");
    assert_bad(
        "inf-margin.toml",
        &text,
        &["fourth.margin", "finite", "inf"],
    );
}

#[test]
fn bad_inf_lambda() {
    let text = square("lambda = -inf", &[F0, F1, F2], "edge = 3");
    assert_bad("inf-lambda.toml", &text, &["lambda", "finite", "-inf"]);
}

#[test]
fn bad_nan_center() {
    let text = square("center = [0.5, nan]", &[F0, F1, F2], "edge = 3");
    assert_bad("nan-center.toml", &text, &["center", "finite", "NaN"]);
}

#[test]
fn bad_nan_point() {
    let text = square("", &[F0, F1, "point = [nan, 1]"], "edge = 3");
    assert_bad("nan-point.toml", &text, &["fingers[3].point", "finite"]);
}

#[test]
fn bad_nan_wrench_alpha() {
    let text = wrench("", &["alpha = nan\ntau = -0.2", W1, W2], W4);
    assert_bad(
        "nan-alpha.toml",
        &text,
        &["fingers[1].alpha", "finite", "NaN"],
    );
}

#[test]
fn bad_inf_wrench_tau() {
    let text = wrench("", &[W0, "alpha = 4.9574\ntau = inf", W2], W4);
    assert_bad("inf-tau.toml", &text, &["fingers[2].tau", "finite", "inf"]);
}

#[test]
fn bad_inf_tau_range() {
    let text = wrench(
        "",
        &[W0, W1, W2],
        "alpha = 4.1123\ntau_range = [-inf, -0.1609]",
    );
    assert_bad(
        "inf-range.toml",
        &text,
        &["fourth.tau_range", "finite", "-inf"],
    );
}

#[test]
fn bad_json_number_out_of_range() {
    let text = "{\"vertices\": [[0,0],[1,0],[1,1],[0,1]],\n \"fingers\": [{\"edge\": 0, \"at\": 1e400}, {\"edge\": 1, \"at\": 0.6}, {\"edge\": 2, \"at\": 0.5}],\n \"fourth\": {\"edge\": 3}}\n";
    assert_bad(
        "big.json",
        text,
        &["number out of range", "line 2, column", "\"at\": 1e400"],
    );
}

#[test]
fn bad_too_few_vertices() {
    let text = polygon("[[0, 0], [1, 0]]", "", &[F0, F1, F2], "edge = 3");
    assert_bad(
        "two-vertices.toml",
        &text,
        &["vertices", "at least 3", "found 2"],
    );
}

#[test]
fn bad_no_vertices() {
    let text = polygon("[]", "", &[F0, F1, F2], "edge = 3");
    assert_bad(
        "no-vertices.toml",
        &text,
        &["vertices", "at least 3", "found 0"],
    );
}

#[test]
fn bad_duplicate_consecutive_vertices() {
    let text = polygon(
        "[[0, 0], [1, 0], [1, 0], [1, 1], [0, 1]]",
        "",
        &[F0, F1, F2],
        "edge = 3",
    );
    assert_bad(
        "duplicate.toml",
        &text,
        &["vertices", "vertex 1 coincides with the next"],
    );
}

#[test]
fn bad_duplicate_vertex_closing_the_polygon() {
    let text = polygon(
        "[[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]",
        "",
        &[F0, F1, F2],
        "edge = 3",
    );
    assert_bad("closed.toml", &text, &["vertices", "vertex 4 coincides"]);
}

#[test]
fn bad_self_intersecting_bow_tie() {
    let text = polygon(
        "[[0, 0], [1, 1], [1, 0], [0, 1]]",
        "",
        &[F0, F1, F2],
        "edge = 3",
    );
    assert_bad(
        "bowtie.toml",
        &text,
        &["vertices", "self-intersecting", "edges 0 and 2"],
    );
}

#[test]
fn bad_zero_area_collinear() {
    let text = polygon("[[0, 0], [1, 0], [2, 0]]", "", &[F0, F1, F2], "edge = 1");
    let err = assert_bad("collinear.toml", &text, &["vertices"]);
    assert!(
        err.contains("zero area") || err.contains("self-intersecting"),
        "{err}"
    );
}

#[test]
fn bad_zero_area_collinear_four_points() {
    // Not folding back on itself at a vertex, so only the area test can catch it... or the
    // intersection test; either way it is rejected with the field.
    let text = polygon(
        "[[0, 0], [1, 1], [3, 3], [2, 2]]",
        "",
        &[F0, F1, F2],
        "edge = 1",
    );
    assert_bad("collinear4.toml", &text, &["vertices", "polygon"]);
}

#[test]
fn bad_finger_edge_out_of_range() {
    let text = square("", &["edge = 7\nat = 0.3", F1, F2], "edge = 3");
    assert_bad(
        "finger-edge.toml",
        &text,
        &["fingers[1].edge", "edge 7 does not exist", "4 edges"],
    );
}

#[test]
fn bad_finger_edge_out_of_range_with_point() {
    let text = square("", &[F0, F1, "edge = 4\npoint = [0.5, 1]"], "edge = 3");
    assert_bad("point-edge.toml", &text, &["fingers[3].edge", "edge 4"]);
}

#[test]
fn bad_fourth_edge_out_of_range() {
    let text = square("", &[F0, F1, F2], "edge = 4");
    assert_bad(
        "fourth-edge.toml",
        &text,
        &["fourth.edge", "edge 4 does not exist", "numbered 0 to 3"],
    );
}

#[test]
fn bad_at_above_one() {
    let text = square("", &[F0, "edge = 1\nat = 1.5", F2], "edge = 3");
    assert_bad("at-high.toml", &text, &["fingers[2].at", "[0, 1]", "1.5"]);
}

#[test]
fn bad_at_below_zero() {
    let text = square("", &["edge = 0\nat = -0.1", F1, F2], "edge = 3");
    assert_bad("at-low.toml", &text, &["fingers[1].at", "[0, 1]", "-0.1"]);
}

#[test]
fn bad_point_off_boundary() {
    let text = square("", &[F0, F1, "point = [0.5, 0.5]"], "edge = 3");
    assert_bad(
        "point-off.toml",
        &text,
        &["fingers[3].point", "not on the polygon boundary"],
    );
}

#[test]
fn bad_point_not_on_given_edge() {
    let text = square("", &[F0, F1, "edge = 0\npoint = [0.5, 1]"], "edge = 3");
    assert_bad(
        "point-edge0.toml",
        &text,
        &["fingers[3].point", "not on edge 0"],
    );
}

#[test]
fn bad_point_at_vertex_without_edge() {
    let text = square("", &[F0, F1, "point = [1, 1]"], "edge = 3");
    assert_bad(
        "point-vertex.toml",
        &text,
        &[
            "fingers[3].point",
            "vertex 2",
            "edges 1 and 2",
            "give `edge`",
        ],
    );
}

#[test]
fn point_at_vertex_with_edge_is_accepted() {
    for edge in [1, 2] {
        let fi = format!("edge = {edge}\npoint = [1, 1]");
        let r = solve_text(
            "vertex-ok.toml",
            &square("", &[F0, F1, &fi], "edge = 3"),
            &[],
        );
        assert!(matches!(r.code, Some(0 | 1)), "edge {edge}: {}", r.stderr);
        let v = json(&r.stdout);
        assert_eq!(v["fingers"][2]["edge"], edge);
        assert_eq!(v["fingers"][2]["at"], if edge == 1 { 1.0 } else { 0.0 });
    }
}

#[test]
fn bad_two_fingers() {
    let text = square("", &[F0, F1], "edge = 3");
    assert_bad("two.toml", &text, &["fingers", "exactly 3", "found 2"]);
}

#[test]
fn bad_four_fingers() {
    let text = square("", &[F0, F1, F2, "edge = 3\nat = 0.5"], "edge = 3");
    assert_bad("four.toml", &text, &["fingers", "exactly 3", "found 4"]);
}

#[test]
fn bad_two_fingers_wrench_mode() {
    let text = wrench("", &[W0, W1], W4);
    assert_bad("two-w.toml", &text, &["fingers", "exactly 3", "found 2"]);
}

#[test]
fn bad_four_fingers_wrench_mode() {
    let text = wrench("", &[W0, W1, W2, W0], W4);
    assert_bad("four-w.toml", &text, &["fingers", "exactly 3", "found 4"]);
}

#[test]
fn bad_missing_fingers() {
    let text = polygon(SQUARE, "", &[], "edge = 3");
    assert_bad("no-fingers.toml", &text, &["fingers", "missing"]);
}

#[test]
fn bad_lambda_zero() {
    let text = square("lambda = 0", &[F0, F1, F2], "edge = 3");
    assert_bad("lambda0.toml", &text, &["lambda", "> 0", "got 0"]);
}

#[test]
fn bad_lambda_negative() {
    let text = square("lambda = -1.5", &[F0, F1, F2], "edge = 3");
    assert_bad("lambda-neg.toml", &text, &["lambda", "> 0", "-1.5"]);
}

#[test]
fn bad_lambda_foo() {
    let text = square("lambda = \"foo\"", &[F0, F1, F2], "edge = 3");
    assert_bad_at_line(
        "lambda-foo.toml",
        &text,
        "lambda",
        &["lambda = \"foo\"", "\"foo\"", "\"gyration\""],
    );
}

#[test]
fn bad_lambda_in_wrench_mode() {
    let text = wrench("lambda = 1", &[W0, W1, W2], W4);
    assert_bad("lambda-w.toml", &text, &["lambda", "polygon mode"]);
}

#[test]
fn bad_center_in_wrench_mode() {
    let text = wrench("center = [0, 0]", &[W0, W1, W2], W4);
    assert_bad("center-w.toml", &text, &["center", "polygon mode"]);
}

#[test]
fn bad_reversed_tau_range() {
    let text = wrench(
        "",
        &[W0, W1, W2],
        "alpha = 4.1123\ntau_range = [-0.1609, -2.4630]",
    );
    assert_bad(
        "reversed.toml",
        &text,
        &["fourth.tau_range", "reversed", "min <= max"],
    );
}

#[test]
fn bad_margin_leaves_nothing_of_the_edge() {
    let text = square("", &[F0, F1, F2], "edge = 3\nmargin = 0.6");
    assert_bad(
        "margin.toml",
        &text,
        &["fourth.margin", "leaves nothing of edge 3", "length 1"],
    );
}

#[test]
fn margin_of_exactly_half_the_edge_is_accepted() {
    let r = solve_text(
        "half.toml",
        &square("", &[F0, F1, F2], "edge = 3\nmargin = 0.5"),
        &[],
    );
    assert!(matches!(r.code, Some(0 | 1)), "{}", r.stderr);
    let v = json(&r.stdout);
    assert_eq!(v["r_edge"]["min"], v["r_edge"]["max"]);
}

#[test]
fn bad_negative_margin() {
    let text = square("", &[F0, F1, F2], "edge = 3\nmargin = -0.1");
    assert_bad("margin-neg.toml", &text, &["fourth.margin", ">= 0", "-0.1"]);
}

#[test]
fn bad_alpha_on_a_polygon_finger() {
    let text = square("", &["edge = 0\nat = 0.3\nalpha = 1.0", F1, F2], "edge = 3");
    assert_bad("mix-alpha.toml", &text, &["fingers[1]", "wrench mode"]);
}

#[test]
fn bad_tau_on_a_polygon_finger() {
    let text = square("", &[F0, F1, "edge = 2\nat = 0.5\ntau = 0.1"], "edge = 3");
    assert_bad("mix-tau.toml", &text, &["fingers[3]", "wrench mode"]);
}

#[test]
fn bad_tau_range_on_a_polygon_fourth() {
    let text = square("", &[F0, F1, F2], "edge = 3\ntau_range = [0, 1]");
    assert_bad("mix-range.toml", &text, &["fourth", "wrench mode"]);
}

#[test]
fn bad_alpha_on_a_polygon_fourth() {
    let text = square("", &[F0, F1, F2], "edge = 3\nalpha = 1.0");
    assert_bad("mix-alpha4.toml", &text, &["fourth", "`alpha`"]);
}

#[test]
fn bad_edge_on_a_wrench_finger() {
    let text = wrench("", &[W0, "alpha = 4.9574\ntau = 0.5\nedge = 1", W2], W4);
    assert_bad("mix-edge.toml", &text, &["fingers[2]", "polygon mode"]);
}

#[test]
fn bad_margin_on_a_wrench_fourth() {
    let text = wrench("", &[W0, W1, W2], &format!("{W4}\nmargin = 0.1"));
    assert_bad("mix-margin.toml", &text, &["fourth", "polygon mode"]);
}

#[test]
fn bad_missing_fourth() {
    let mut text = square("", &[F0, F1, F2], "edge = 3");
    text.truncate(text.find("[fourth]").unwrap());
    assert_bad("no-fourth.toml", &text, &["fourth", "missing", "[fourth]"]);
}

#[test]
fn bad_missing_fourth_edge() {
    let text = square("", &[F0, F1, F2], "margin = 0.1");
    assert_bad("no-edge.toml", &text, &["fourth.edge", "missing"]);
}

#[test]
fn bad_fourth_edge_any_in_wrench_mode() {
    let text = wrench("", &[W0, W1, W2], "alpha = 4.1123\nedge = \"any\"");
    assert_bad(
        "any.toml",
        &text,
        &["fourth.edge", "\"any\"", "polygon mode"],
    );
}

/// `--fourth-edge` chooses among a polygon's edges: a wrench-mode problem has its fourth
/// finger, is solved as given, and its record says the option did not apply.
#[test]
fn fourth_edge_flag_in_wrench_mode_does_not_apply() {
    let text = wrench("", &[W0, W1, W2], W4);
    let plain = solve_text("flag.toml", &text, &[]);
    for flag in ["any", "2"] {
        let r = solve_text("flag.toml", &text, &["--fourth-edge", flag]);
        assert_eq!(r.code, Some(0), "{}", r.stderr);
        let (a, mut b) = (json(&plain.stdout), json(&r.stdout));
        assert!(
            b["fourth_edge_option"]
                .as_str()
                .is_some_and(|s| s.contains("not applied")),
            "{}",
            r.stdout
        );
        b.as_object_mut().unwrap().remove("fourth_edge_option");
        assert_eq!(a, b, "solved as given");
    }
}

#[test]
fn bad_finger_without_contact() {
    let text = square("", &[F0, F1, "edge = 2"], "edge = 3");
    assert_bad("no-contact.toml", &text, &["fingers[3]", "missing contact"]);
}

#[test]
fn bad_at_without_edge() {
    let text = square("", &["at = 0.3", F1, F2], "edge = 3");
    assert_bad(
        "at-no-edge.toml",
        &text,
        &["fingers[1]", "`at` needs `edge`"],
    );
}

#[test]
fn bad_at_and_point() {
    let text = square(
        "",
        &["edge = 0\nat = 0.3\npoint = [0.3, 0]", F1, F2],
        "edge = 3",
    );
    assert_bad("at-point.toml", &text, &["fingers[1]", "not both"]);
}

#[test]
fn bad_wrench_finger_missing_tau() {
    let text = wrench("", &["alpha = 0.0", W1, W2], W4);
    assert_bad("no-tau.toml", &text, &["fingers[1].tau", "missing"]);
}

#[test]
fn bad_wrench_fourth_missing_tau_range() {
    let text = wrench("", &[W0, W1, W2], "alpha = 4.1123");
    assert_bad("no-range.toml", &text, &["fourth.tau_range", "missing"]);
}

#[test]
fn bad_empty_file() {
    assert_bad("empty.toml", "", &["fingers", "missing"]);
}

#[test]
fn bad_nonexistent_file() {
    let r = run(grasp4().args(["solve", "polygons/does-not-exist.toml"]));
    check_bad(
        &r,
        "polygons/does-not-exist.toml",
        &["no such file or directory"],
    );
    // A typo for a folder says the path does not exist (it said "unknown input format").
    let r = run(grasp4().args(["solve", "polygon"]));
    check_bad(&r, "polygon", &["no such file or directory"]);
    assert!(!r.stderr.contains("input format"), "{}", r.stderr);
}

/// A file whose extension says neither TOML nor JSON is read by its content (JSON starts with
/// `{`), as are files without an extension; the answer is the same as from a .toml/.json file.
#[test]
fn other_extensions_are_read_by_content() {
    let toml = square("", &[F0, F1, F2], "edge = 3");
    let want = json(&solve_text("problem.toml", &toml, &[]).stdout);
    for name in ["problem.txt", "problem"] {
        let r = solve_text(name, &toml, &[]);
        assert_eq!(r.code, Some(0), "{name}: {}", r.stderr);
        assert_eq!(json(&r.stdout)["quality"], want["quality"], "{name}");
    }
    let js = std::fs::read_to_string(root().join("polygons/hexagon.json")).unwrap();
    let want = json(&run(grasp4().args(["solve", "polygons/hexagon.json"])).stdout);
    let r = solve_text("hexagon.dat", &js, &[]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert_eq!(json(&r.stdout)["quality"], want["quality"]);
    // A UTF-8 byte-order mark is accepted, in either format.
    let r = solve_text("bom.toml", &format!("\u{feff}{toml}"), &[]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let r = solve_text("bom.json", &format!("\u{feff}{js}"), &[]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
}

/// A directory is a batch (every .toml/.json file under it); an empty one is a bad item: an
/// error record naming it, its message on stderr, exit 2.
#[test]
fn bad_empty_directory_is_an_error_record() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("dir.toml")).unwrap();
    let mut c = assert_cmd::cargo::cargo_bin_cmd!("grasp4");
    c.current_dir(dir.path()).args(["solve", "dir.toml"]);
    let r = run(&mut c);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    let v = json(&r.stdout);
    assert_eq!(v["file"], "dir.toml");
    assert!(
        v["error"]
            .as_str()
            .unwrap()
            .contains("no .toml, .json, .dxf or .svg files"),
        "{v}"
    );
    assert!(
        r.stderr
            .starts_with("grasp4: dir.toml: no .toml, .json, .dxf or .svg files"),
        "{}",
        r.stderr
    );
}

#[test]
fn bad_not_utf8() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bin.toml"), [0xff, 0xfe, 0x00, 0x41]).unwrap();
    let mut c = assert_cmd::cargo::cargo_bin_cmd!("grasp4");
    c.current_dir(dir.path()).args(["solve", "bin.toml"]);
    check_bad(&run(&mut c), "bin.toml", &["cannot read file"]);
}

// --- usage errors ---

fn assert_usage_error(args: &[&str], needle: &str) {
    let r = run(grasp4().args(args));
    assert_eq!(r.code, Some(2), "{args:?}: {}", r.stderr);
    assert_eq!(r.stdout, "", "{args:?}");
    assert!(r.stderr.contains(needle), "{args:?}: {}", r.stderr);
    assert!(!r.stderr.contains("panicked"), "{}", r.stderr);
}

#[test]
fn usage_unknown_flag() {
    assert_usage_error(&["solve", "--bogus", "polygons/square.toml"], "--bogus");
}

#[test]
fn usage_unknown_subcommand() {
    assert_usage_error(&["frobnicate"], "frobnicate");
}

#[test]
fn usage_no_subcommand() {
    assert_usage_error(&[], "Usage");
}

#[test]
fn usage_no_files() {
    assert_usage_error(&["solve"], "<FILE>");
}

#[test]
fn usage_bad_format() {
    assert_usage_error(&["solve", "--format", "xml", "polygons/square.toml"], "xml");
}

#[test]
fn usage_bad_input_format() {
    assert_usage_error(&["solve", "--input-format", "yaml", "-"], "yaml");
}

#[test]
fn usage_precision_out_of_range() {
    assert_usage_error(
        &["solve", "--precision", "99", "polygons/square.toml"],
        "--precision",
    );
    assert_usage_error(
        &["solve", "--precision=-1", "polygons/square.toml"],
        "--precision",
    );
    assert_usage_error(
        &["solve", "--precision", "four", "polygons/square.toml"],
        "--precision",
    );
}

#[test]
fn help_and_version_exit_zero() {
    for args in [&["--help"][..], &["solve", "--help"], &["--version"]] {
        let r = run(grasp4().args(args));
        assert_eq!(r.code, Some(0), "{args:?}: {}", r.stderr);
        assert!(!r.stdout.is_empty(), "{args:?}");
    }
    let r = run(grasp4().args(["solve", "--help"]));
    for flag in ["--format", "--precision", "--input-format"] {
        assert!(r.stdout.contains(flag), "{flag} in help:\n{}", r.stdout);
    }
}

// ---------------------------------------------------------------------------------------------
// Regression tests (bugs found while writing these tests)
// ---------------------------------------------------------------------------------------------

/// The TOML parser let `[f64; 2]` silently drop extra elements: `[1, 0, 5]` was read as
/// `[1, 0]` and the problem solved (exit 0).
#[test]
fn regression_toml_extra_coordinate_silently_dropped() {
    let cases = [
        (
            polygon(
                "[[0, 0], [1, 0, 5], [1, 1], [0, 1]]",
                "",
                &[F0, F1, F2],
                "edge = 3",
            ),
            "[1, 0, 5]",
        ),
        (
            square("center = [0.5, 0.5, 7]", &[F0, F1, F2], "edge = 3"),
            "center",
        ),
        (
            square("", &[F0, F1, "point = [0.5, 1, 0]"], "edge = 3"),
            "point",
        ),
        (
            wrench(
                "",
                &[W0, W1, W2],
                "alpha = 4.1123\ntau_range = [-2.4630, -0.1609, 3]",
            ),
            "tau_range",
        ),
    ];
    for (text, needle) in &cases {
        assert_bad_at_line(
            "extra.toml",
            text,
            needle,
            &["invalid length 3", "2 numbers"],
        );
    }
    // And too short.
    let text = polygon(
        "[[0, 0], [1], [1, 1], [0, 1]]",
        "",
        &[F0, F1, F2],
        "edge = 3",
    );
    assert_bad_at_line("short.toml", &text, "[1]", &["invalid length 1"]);
}

/// Same for JSON, where the message used to be a baffling "trailing characters".
#[test]
fn regression_json_extra_coordinate_message() {
    let text = "{\"vertices\": [[0,0],[1,0,5],[1,1],[0,1]],\n \"fingers\": [{\"edge\": 0, \"at\": 0.3}, {\"edge\": 1, \"at\": 0.6}, {\"edge\": 2, \"at\": 0.5}],\n \"fourth\": {\"edge\": 3}}\n";
    assert_bad("extra.json", text, &["line 1, column", "invalid length 3"]);
}

/// JSON errors gave only "line L column C" and serde's message, which does not name the field;
/// the offending line is now shown (like the TOML parser does), so the key is in view.
#[test]
fn regression_json_error_shows_the_offending_line() {
    let text = "{\"vertices\": [[0,0],[1,0],[1,1],[0,1]],\n \"fingers\": [{\"edge\": 0, \"at\": 0.3}, {\"edge\": 1, \"at\": 0.6}, {\"edge\": 2, \"at\": 0.5}],\n \"fourth\": {\"edge\": 3, \"margin\": \"wide\"}}\n";
    let err = assert_bad(
        "margin.json",
        text,
        &["line 3, column", "\"margin\": \"wide\"", "invalid type"],
    );
    // The caret is under the error position.
    let lines: Vec<&str> = err.lines().collect();
    let src = lines.iter().position(|l| l.starts_with("3 | ")).unwrap();
    assert!(lines[src + 1].trim_end().ends_with('^'), "{err}");
}

/// A long single-line (minified) JSON file: the shown excerpt is cut around the error.
#[test]
fn regression_json_error_excerpt_of_a_long_line() {
    let text = format!(
        "{{\"name\": \"{}\", \"vertices\": [[0,0],[1,0],[1,1],[0,1]], \"fingers\": [{{\"edge\": 0, \"at\": 0.3}}, {{\"edge\": 1, \"at\": 0.6}}, {{\"edge\": 2, \"at\": 0.5}}], \"fourth\": {{\"edge\": 3, \"colour\": 1}}, \"x\": \"{}\"}}",
        "n".repeat(300),
        "é".repeat(300)
    );
    let err = assert_bad("long.json", &text, &["line 1, column", "colour", "..."]);
    assert!(err.len() < 600, "the excerpt is short: {err}");
}

/// A top-level JSON array was read as a struct "by position" and reported as
/// "invalid type: integer `1`, expected a string".
#[test]
fn regression_json_top_level_array_message() {
    assert_bad("array.json", "[1, 2]", &["expected an object"]);
    assert_bad("string.json", "\"x\"", &["expected an object"]);
}

/// λ = 1e-320 made every torque infinite; the solver then printed nonsense ("r_edge":
/// {"min": null, "max": null}, i.e. unbounded) with exit 1 instead of rejecting the input.
#[test]
fn regression_tiny_lambda_overflowing_torques_is_rejected() {
    let text = square("lambda = 1e-320", &[F0, F1, F2], "edge = 3");
    assert_bad("tiny-lambda.toml", &text, &["lambda", "overflow", "1e-320"]);
}

/// A pipe whose reader is already gone: every write to it fails with EPIPE (deterministic,
/// unlike closing the reader after spawning, which races with the child's first write).
fn broken_pipe() -> Stdio {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    Stdio::from(writer)
}

/// A broken stdout pipe with JSON output: serde_json wrapped the EPIPE, `main` did not
/// recognise it and printed "grasp4: Broken pipe (os error 32)" with exit 2.
#[test]
fn regression_broken_stdout_pipe_json_exits_quietly() {
    for format in ["json", "table"] {
        let mut args = vec!["solve", "--format", format];
        args.extend(std::iter::repeat_n("polygons/square.toml", 50));
        let out = std::process::Command::new(bin())
            .current_dir(root())
            .args(&args)
            .stdin(Stdio::null())
            .stdout(broken_pipe())
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{format}: {stderr}");
        assert_eq!(stderr, "", "{format}: quiet on a broken pipe");
    }
}

/// `eprintln!` panics (exit 101) when stderr is a closed pipe, e.g.
/// `grasp4 solve bad.toml 2>&1 | true`.
#[test]
fn regression_broken_stderr_pipe_does_not_panic() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, square("lambda = 0", &[F0, F1, F2], "edge = 3")).unwrap();
    for stdout in [false, true] {
        let status = std::process::Command::new(bin())
            .current_dir(root())
            .args(["solve", "polygons/square.toml"])
            .arg(&bad)
            .stdin(Stdio::null())
            .stdout(if stdout { broken_pipe() } else { Stdio::null() })
            .stderr(broken_pipe())
            .status()
            .unwrap();
        // With stdout broken too, the quiet broken-pipe exit (0) is also acceptable.
        let want: &[i32] = if stdout { &[0, 2] } else { &[2] };
        assert!(
            status.code().is_some_and(|c| want.contains(&c)),
            "stdout broken: {stdout}; got {status}"
        );
    }
}

/// A usage error printed to a closed stderr must still exit 2: `e.print()?` turned the EPIPE
/// into the quiet broken-pipe exit 0.
#[test]
fn regression_usage_error_with_closed_stderr_exits_two() {
    let status = std::process::Command::new(bin())
        .args(["solve", "--bogus"])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(broken_pipe())
        .status()
        .unwrap();
    assert_eq!(status.code(), Some(2));
}

/// The table printed a roundoff-sized negative torque (-5.6e-17) as "-0.0000".
#[test]
fn regression_table_prints_no_negative_zero() {
    let r = run(grasp4().args(["solve", "polygons/hexagon.json", "--format", "table"]));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert!(!r.stdout.contains("-0.0000 "), "{}", r.stdout);
    assert!(
        !r.stdout
            .split(|c: char| c.is_whitespace() || c == ',' || c == '[' || c == ']' || c == '(')
            .any(|w| w == "-0.0000"),
        "{}",
        r.stdout
    );
}

// ---------------------------------------------------------------------------------------------
// Standard input
// ---------------------------------------------------------------------------------------------

#[test]
fn stdin_toml_by_default() {
    let text = std::fs::read_to_string(root().join("polygons/square.toml")).unwrap();
    let r = run(grasp4().args(["solve", "-"]).write_stdin(text));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let v = json(&r.stdout);
    assert_eq!(v["file"], "-");
    assert_eq!(v["name"], "square");
    let file = json(&run(grasp4().args(["solve", "polygons/square.toml"])).stdout);
    assert_eq!(v["tau"], file["tau"]);
}

#[test]
fn stdin_with_input_format_toml() {
    let text = std::fs::read_to_string(root().join("paper/paper-case3.toml")).unwrap();
    let r = run(grasp4()
        .args(["solve", "--input-format", "toml", "-"])
        .write_stdin(text));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert_eq!(json(&r.stdout)["case"], 3);
}

#[test]
fn stdin_with_input_format_json() {
    let text = std::fs::read_to_string(root().join("polygons/hexagon.json")).unwrap();
    let r = run(grasp4()
        .args(["solve", "--input-format", "json", "-"])
        .write_stdin(text));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let v = json(&r.stdout);
    assert_eq!(v["name"], "hexagon");
    assert_eq!(v["file"], "-");
}

#[test]
fn stdin_is_read_by_its_content() {
    // JSON on standard input without --input-format: detected (it was a TOML error at 1:1).
    let text = std::fs::read_to_string(root().join("polygons/hexagon.json")).unwrap();
    let want = run(grasp4().args(["solve", "polygons/hexagon.json"])).stdout;
    let r = run(grasp4().args(["solve", "-"]).write_stdin(text.clone()));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert_eq!(json(&r.stdout)["quality"], json(&want)["quality"]);
    // And TOML, with a byte-order mark.
    let toml = std::fs::read_to_string(root().join("polygons/square.toml")).unwrap();
    let r = run(grasp4()
        .args(["solve", "-"])
        .write_stdin(format!("\u{feff}{toml}")));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    // An explicit --input-format still decides: TOML read as JSON is a JSON error.
    let r = run(grasp4()
        .args(["solve", "--input-format", "json", "-"])
        .write_stdin(toml));
    check_bad(&r, "-", &["JSON", "line 1"]);
}

#[test]
fn stdin_bad_input_names_stdin() {
    let r = run(grasp4()
        .args(["solve", "--input-format", "json", "-"])
        .write_stdin("{\"fingers\": 3}"));
    check_bad(&r, "-", &["line 1, column", "invalid type"]);
}

#[test]
fn input_format_flag_is_honoured_for_any_path() {
    // --input-format json on a TOML file reads it as JSON (and says so); --input-format toml
    // on it agrees with its extension.
    let r = run(grasp4().args(["solve", "--input-format", "json", "polygons/square.toml"]));
    check_bad(&r, "polygons/square.toml", &["JSON", "line 1"]);
    let r = run(grasp4().args(["solve", "--input-format", "toml", "polygons/square.toml"]));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
}

// ---------------------------------------------------------------------------------------------
// Several files
// ---------------------------------------------------------------------------------------------

#[test]
fn several_files_json_lines_in_input_order() {
    let files = [
        "polygons/square.toml",
        "paper/paper-case3.toml",
        "polygons/hexagon.json",
        "paper/paper-case1.toml",
    ];
    let r = run(grasp4().arg("solve").args(files));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert!(r.stdout.ends_with('\n'));
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert_eq!(lines.len(), files.len(), "{}", r.stdout);
    for (line, file) in lines.iter().zip(files) {
        assert!(!line.contains('\n'));
        let v = json(line);
        assert_eq!(v["file"], file);
        // Each line equals the single-file run.
        let single = run(grasp4().args(["solve", file]));
        assert_eq!(single.stdout, format!("{line}\n"), "{file}");
    }
}

#[test]
fn several_files_bad_one_in_the_middle_keeps_the_others_worst_code_wins() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, square("", &[F0, F1, F2], "edge = 9")).unwrap();
    let bad = bad.to_str().unwrap().to_string();
    let r = run(grasp4().args([
        "solve",
        "polygons/square.toml",
        &bad,
        "polygons/u-channel-slot-no-closure.toml",
        "paper/paper-case1.toml",
    ]));
    assert_eq!(r.code, Some(2), "worst of 0, 2, 1, 0");
    let lines: Vec<Value> = r.stdout.lines().map(json).collect();
    let files: Vec<&Value> = lines.iter().map(|v| &v["file"]).collect();
    assert_eq!(
        files,
        [
            "polygons/square.toml",
            bad.as_str(),
            "polygons/u-channel-slot-no-closure.toml",
            "paper/paper-case1.toml"
        ]
    );
    // The bad file's line is an error record (its position and field as keys: see
    // scripts::error_records_carry_name_and_position).
    let rec = lines[1].as_object().unwrap();
    assert_eq!(
        rec.keys().collect::<Vec<_>>(),
        ["file", "line", "column", "field", "name", "error"]
    );
    let msg = rec["error"].as_str().unwrap();
    assert!(msg.contains("fourth.edge"), "{msg}");
    assert_eq!(r.stderr, format!("grasp4: {bad}: {msg}\n"));
}

#[test]
fn several_files_no_closure_gives_exit_one() {
    let r = run(grasp4().args([
        "solve",
        "polygons/u-channel-slot-no-closure.toml",
        "polygons/square.toml",
    ]));
    assert_eq!(r.code, Some(1), "worst of 1, 0");
    assert_eq!(r.stdout.lines().count(), 2);
    assert_eq!(r.stderr, "");
}

#[test]
fn several_files_missing_file_and_table_format() {
    let r = run(grasp4().args([
        "solve",
        "--format",
        "table",
        "paper/paper-case1.toml",
        "nope.json",
        "paper/paper-case3.toml",
    ]));
    assert_eq!(r.code, Some(2));
    assert!(r.stderr.contains("nope.json"), "{}", r.stderr);
    let a = r.stdout.find("paper-case1").expect("first report");
    let b = r.stdout.find("paper-case3").expect("second report");
    assert!(a < b);
}

#[test]
fn same_file_twice_gives_two_identical_lines() {
    let r = run(grasp4().args(["solve", "polygons/square.toml", "polygons/square.toml"]));
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0], lines[1]);
}

// ---------------------------------------------------------------------------------------------
// JSON fields
// ---------------------------------------------------------------------------------------------

fn solve_json(file: &str) -> (Option<i32>, Value) {
    let r = run(grasp4().args(["solve", file]));
    assert_eq!(r.stderr, "", "{file}");
    assert_eq!(r.stdout.lines().count(), 1, "{file}");
    (r.code, json(&r.stdout))
}

/// A (possibly half-unbounded) interval as (min, max) with null = ∓∞.
fn interval(v: &Value) -> (f64, f64) {
    let lo = if v["min"].is_null() {
        f64::NEG_INFINITY
    } else {
        f(&v["min"])
    };
    let hi = if v["max"].is_null() {
        f64::INFINITY
    } else {
        f(&v["max"])
    };
    (lo, hi)
}

fn within(what: &str, x: f64, iv: (f64, f64)) {
    let eps = 1e-9 * (1.0 + x.abs());
    assert!(
        iv.0 - eps <= x && x <= iv.1 + eps,
        "{what}: {x} not in [{}, {}]",
        iv.0,
        iv.1
    );
}

/// The invariants of one record, checked on every example.
fn check_record(file: &str, code: Option<i32>, v: &Value) {
    for key in [
        "file",
        "name",
        "mode",
        "force_closure",
        "reason",
        "case",
        "tau",
        "quality",
        "contact",
        "r_fc",
        "r_edge",
        "feasible",
        "plateau",
        "q_f",
        "fingers",
    ] {
        assert!(v.get(key).is_some(), "{file}: key {key} missing");
    }
    let fc = v["force_closure"]
        .as_bool()
        .expect("force_closure is a bool");
    assert_eq!(code, Some(if fc { 0 } else { 1 }), "{file}: exit code");
    let r_edge = interval(&v["r_edge"]);
    assert!(r_edge.0.is_finite() && r_edge.1.is_finite() && r_edge.0 <= r_edge.1);
    if let Some(o) = v["r_fc"].as_object() {
        assert_eq!(o.len(), 2, "{file}: r_fc is {{min, max}}");
        let (lo, hi) = interval(&v["r_fc"]);
        assert!(lo <= hi, "{file}: r_fc");
    } else {
        assert!(v["r_fc"].is_null(), "{file}: r_fc object or null");
    }
    if fc {
        let case = v["case"].as_u64().expect("case is a number");
        assert!((1..=4).contains(&case), "{file}: case {case}");
        assert!(v["reason"].is_null(), "{file}");
        let tau = f(&v["tau"]);
        let q = f(&v["quality"]);
        assert!(q > 0.0, "{file}: quality {q}");
        within(&format!("{file}: tau in r_edge"), tau, r_edge);
        within(&format!("{file}: tau in r_fc"), tau, interval(&v["r_fc"]));
        within(
            &format!("{file}: tau in feasible"),
            tau,
            interval(&v["feasible"]),
        );
        if !v["plateau"].is_null() {
            let (lo, hi) = interval(&v["plateau"]);
            assert!(lo <= hi);
            within(&format!("{file}: tau on the plateau"), tau, (lo, hi));
        }
        assert_eq!(
            v["fingers"][3]["tau"], v["tau"],
            "{file}: finger 4 is the optimum"
        );
        if v["mode"] == "polygon" {
            let c = &v["contact"];
            let at = f(&c["at"]);
            assert!((0.0..=1.0).contains(&at), "{file}: contact.at");
            assert_eq!(c["point"].as_array().unwrap().len(), 2);
            assert_eq!(c["edge"], v["fingers"][3]["edge"]);
            assert_eq!(c["point"], v["fingers"][3]["point"]);
        } else {
            assert!(v["contact"].is_null(), "{file}: no contact in wrench mode");
        }
    } else {
        assert!(v["case"].is_null(), "{file}");
        assert!(v["tau"].is_null(), "{file}");
        assert!(v["contact"].is_null(), "{file}");
        assert_eq!(f(&v["quality"]), 0.0, "{file}");
        let reason = v["reason"].as_str().expect("a reason string");
        assert!(!reason.is_empty());
    }
}

/// The contact points of polygon-mode records lie where `edge`/`at` say, on the input polygon.
fn check_contacts_on_polygon(path: &Path, v: &Value) {
    if v["mode"] != "polygon" {
        return;
    }
    let text = std::fs::read_to_string(path).unwrap();
    let input: Value = if path.extension().unwrap() == "json" {
        json(&text)
    } else {
        let t: toml::Value = toml::from_str(&text).unwrap();
        serde_json::to_value(t).unwrap()
    };
    let verts: Vec<[f64; 2]> = input["vertices"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| [f(&p[0]), f(&p[1])])
        .collect();
    let n = verts.len();
    for fi in v["fingers"].as_array().unwrap() {
        if fi["at"].is_null() {
            continue;
        }
        let e = fi["edge"].as_u64().unwrap() as usize;
        let at = f(&fi["at"]);
        let (a, b) = (verts[e], verts[(e + 1) % n]);
        let want = [a[0] + at * (b[0] - a[0]), a[1] + at * (b[1] - a[1])];
        let got = [f(&fi["point"][0]), f(&fi["point"][1])];
        for k in 0..2 {
            close(
                &format!("{}: finger {} point", path.display(), fi["finger"]),
                got[k],
                want[k],
                1e-9,
            );
        }
    }
}

#[test]
fn every_example_record_is_sensible() {
    for p in examples() {
        let file = rel(&p);
        let (code, v) = solve_json(&file);
        check_record(&file, code, &v);
        check_contacts_on_polygon(&p, &v);
    }
}

#[test]
fn no_force_closure_record_and_exit_one() {
    let (code, v) = solve_json("polygons/u-channel-slot-no-closure.toml");
    assert_eq!(code, Some(1));
    assert_eq!(v["force_closure"], false);
    assert!(v["case"].is_null());
    assert!(v["tau"].is_null());
    assert!(v["contact"].is_null());
    assert_eq!(v["quality"], 0.0);
    assert!(
        v["reason"].as_str().is_some_and(|s| s.contains("R_fc")),
        "{v}"
    );
    assert!(v["fingers"][3]["at"].is_null());
}

#[test]
fn empty_r_fc_is_null() {
    // The fourth force along the first one: the four forces cannot positively span the plane.
    let text = wrench("", &["alpha = 4.1123\ntau = -0.2", W1, W2], W4);
    let r = solve_text("parallel.toml", &text, &[]);
    assert_eq!(r.code, Some(1), "{}", r.stderr);
    let v = json(&r.stdout);
    assert!(v["r_fc"].is_null(), "{v}");
    assert_eq!(v["force_closure"], false);
    assert!(v["reason"].is_string());
}

#[test]
fn unbounded_r_fc_end_is_null() {
    let (_, v) = solve_json("paper/paper-case1.toml");
    assert!(v["r_fc"]["min"].is_null(), "{v}");
    assert!(v["r_fc"]["max"].is_number());
}

#[test]
fn plateau_is_an_interval_or_null() {
    let (_, hex) = solve_json("polygons/hexagon.json");
    assert!(hex["plateau"].is_object(), "the hexagon has a plateau");
    let (lo, hi) = interval(&hex["plateau"]);
    assert!(lo.is_finite() && hi.is_finite() && lo < hi);
    let (_, sq) = solve_json("polygons/square.toml");
    assert!(sq["plateau"].is_null());
}

#[test]
fn polygon_contact_fields() {
    let (_, v) = solve_json("polygons/square.toml");
    let c = v["contact"].as_object().expect("contact object");
    let keys: Vec<&str> = c.keys().map(String::as_str).collect();
    assert_eq!(keys, ["edge", "at", "point"]);
    assert_eq!(v["contact"]["edge"], 3);
    // Edge 3 of the unit square runs from (0, 1) to (0, 0).
    let at = f(&v["contact"]["at"]);
    close("x", f(&v["contact"]["point"][0]), 0.0, 1e-12);
    close("y", f(&v["contact"]["point"][1]), 1.0 - at, 1e-12);
}

#[test]
fn gyration_lambda_is_reported() {
    let (_, v) = solve_json("polygons/l-bracket.toml");
    // L-bracket: three unit squares; about the centroid (5/6, 5/6): J/A = 11/18.
    close("lambda", f(&v["lambda"]), (11.0f64 / 18.0).sqrt(), 1e-9);
    close("center x", f(&v["center"][0]), 5.0 / 6.0, 1e-12);
}

#[test]
fn margin_shrinks_the_usable_edge() {
    // With λ = 1 a margin of 0.1 shrinks the torque range by 0.1 at each end (both ends of
    // the square's edge are corners).
    let a = json(
        &solve_text(
            "m0.toml",
            &square("lambda = 1.0", &[F0, F1, F2], "edge = 3\nmargin = 0.0"),
            &[],
        )
        .stdout,
    );
    let b = json(
        &solve_text(
            "m1.toml",
            &square("lambda = 1.0", &[F0, F1, F2], "edge = 3\nmargin = 0.1"),
            &[],
        )
        .stdout,
    );
    let (a0, a1) = interval(&a["r_edge"]);
    let (b0, b1) = interval(&b["r_edge"]);
    close("shrunk min", b0, a0 + 0.1, 1e-12);
    close("shrunk max", b1, a1 - 0.1, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// The paper's two examples, numerically (Cornellà & Suárez §IV; tolerance 2e-4)
// ---------------------------------------------------------------------------------------------

#[test]
fn paper_case1_numbers() {
    let (code, v) = solve_json("paper/paper-case1.toml");
    assert_eq!(code, Some(0));
    let t = 2e-4;
    assert_eq!(v["case"], 1);
    assert!(v["r_fc"]["min"].is_null(), "R_fc unbounded below");
    close("r_fc.max", f(&v["r_fc"]["max"]), -1.7568, t);
    close("q_f", f(&v["q_f"]), 0.1826, t);
    close("C23", f(&v["internal_bound"]["value"]), 0.4612, t);
    assert_eq!(v["internal_bound"]["pair"], serde_json::json!([2, 3]));
    close("tau", f(&v["tau"]), -2.4630, t);
    close("quality", f(&v["quality"]), 0.0383, t);
}

#[test]
fn paper_case3_numbers() {
    let (code, v) = solve_json("paper/paper-case3.toml");
    assert_eq!(code, Some(0));
    let t = 2e-4;
    assert_eq!(v["case"], 3);
    close("r_fc.min", f(&v["r_fc"]["min"]), -2.8409, t);
    close("r_fc.max", f(&v["r_fc"]["max"]), -0.4430, t);
    close("q_f", f(&v["q_f"]), 0.4665, t);
    close("C12", f(&v["internal_bound"]["value"]), 0.1826, t);
    assert_eq!(v["internal_bound"]["pair"], serde_json::json!([1, 2]));
    close("tau", f(&v["tau"]), -0.9386, t);
    close("quality", f(&v["quality"]), 0.1674, t);
}

// ---------------------------------------------------------------------------------------------
// Table format, precision, determinism
// ---------------------------------------------------------------------------------------------

#[test]
fn table_format_follows_the_procedure() {
    for (file, case) in [("paper/paper-case1.toml", 1), ("paper/paper-case3.toml", 3)] {
        let r = run(grasp4().args(["solve", file, "--format", "table"]));
        assert_eq!(r.code, Some(0), "{}", r.stderr);
        for needle in ["Procedure", &format!("Case {case}"), "Solution"] {
            assert!(r.stdout.contains(needle), "{file}: {needle}:\n{}", r.stdout);
        }
        assert!(r.stdout.trim_start().starts_with("grasp4 solve:"));
    }
    let r = run(grasp4().args(["solve", "paper/paper-case3.toml", "--format", "table"]));
    assert!(r.stdout.contains("tau4opt = -0.9387"), "{}", r.stdout);
    assert!(r.stdout.contains("Q = 0.1674"), "{}", r.stdout);
}

#[test]
fn table_format_no_force_closure() {
    let r = run(grasp4().args([
        "solve",
        "polygons/u-channel-slot-no-closure.toml",
        "--format",
        "table",
    ]));
    assert_eq!(r.code, Some(1));
    assert!(r.stdout.contains("Procedure"));
    assert!(
        r.stdout.contains("No force-closure position"),
        "{}",
        r.stdout
    );
    assert!(!r.stdout.contains("Solution:"));
}

#[test]
fn table_precision_flag() {
    let r = run(grasp4().args([
        "solve",
        "paper/paper-case1.toml",
        "--format",
        "table",
        "--precision",
        "2",
    ]));
    assert!(
        r.stdout.contains("tau4opt = -2.46, Q = 0.04"),
        "{}",
        r.stdout
    );
}

/// Every number token of a JSON text has at most `d` decimals.
fn max_decimals(text: &str) -> usize {
    let mut max = 0;
    let mut cur: Option<usize> = None;
    let mut in_str = false;
    let mut prev = ' ';
    for ch in text.chars() {
        if in_str {
            if ch == '"' && prev != '\\' {
                in_str = false;
            }
        } else if ch == '"' {
            in_str = true;
        } else if ch == '.' {
            cur = Some(0);
        } else if ch.is_ascii_digit() {
            if let Some(c) = cur.as_mut() {
                *c += 1;
                max = max.max(*c);
            }
        } else {
            assert!(
                !(ch == 'e' || ch == 'E') || cur.is_none(),
                "exponent notation in {text}"
            );
            cur = None;
        }
        prev = ch;
    }
    max
}

#[test]
fn precision_rounds_every_number() {
    for p in examples() {
        let file = rel(&p);
        let full = json(&run(grasp4().args(["solve", &file])).stdout);
        let r = run(grasp4().args(["solve", &file, "--precision", "4"]));
        assert!(max_decimals(&r.stdout) <= 4, "{file}: {}", r.stdout);
        let rounded = json(&r.stdout);
        compare_rounded(&file, &full, &rounded, 4);
    }
    // Without the flag there are more digits (and roundoff-sized values such as 2e-17 may be
    // written in exponent notation, so `max_decimals` does not apply).
    let r = run(grasp4().args(["solve", "paper/paper-case3.toml"]));
    let tau = f(&json(&r.stdout)["tau"]);
    assert_ne!(tau, (tau * 1e4).round() / 1e4);
}

/// `rounded` is `full` with every number rounded to `d` decimals (same keys, same shape).
fn compare_rounded(file: &str, full: &Value, rounded: &Value, d: i32) {
    match (full, rounded) {
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            let s = 10f64.powi(d);
            close(file, b, (a * s).round() / s, 1e-12);
        }
        (Value::Array(a), Value::Array(b)) => {
            assert_eq!(a.len(), b.len(), "{file}");
            for (x, y) in a.iter().zip(b) {
                compare_rounded(file, x, y, d);
            }
        }
        (Value::Object(a), Value::Object(b)) => {
            let ka: Vec<_> = a.keys().collect();
            let kb: Vec<_> = b.keys().collect();
            assert_eq!(ka, kb, "{file}: same keys in the same order");
            for (k, x) in a {
                compare_rounded(file, x, &b[k], d);
            }
        }
        (a, b) => assert_eq!(a, b, "{file}"),
    }
}

#[test]
fn precision_zero_and_negative_zero() {
    let r = run(grasp4().args(["solve", "paper/paper-case3.toml", "--precision", "0"]));
    let v = json(&r.stdout);
    assert_eq!(v["tau"], -1.0);
    assert_eq!(v["quality"], 0.0);
    assert!(!r.stdout.contains("-0.0"), "no negative zero: {}", r.stdout);
}

#[test]
fn output_is_deterministic() {
    let files: Vec<String> = examples().iter().map(|p| rel(p)).collect();
    for format in ["json", "table"] {
        let a = grasp4()
            .arg("solve")
            .args(&files)
            .args(["--format", format])
            .output()
            .unwrap();
        let b = grasp4()
            .arg("solve")
            .args(&files)
            .args(["--format", format])
            .output()
            .unwrap();
        assert!(!a.stdout.is_empty());
        assert_eq!(a.stdout, b.stdout, "{format}: two runs differ");
        assert_eq!(a.status.code(), b.status.code());
    }
}

// ---------------------------------------------------------------------------------------------
// Golden files
// ---------------------------------------------------------------------------------------------

#[test]
fn golden_json_of_every_example() {
    let mut failures = Vec::new();
    let mut seen = 0;
    for p in examples() {
        let file = rel(&p);
        let r = run(grasp4().args(["solve", &file, "--precision", "10"]));
        assert!(matches!(r.code, Some(0 | 1)), "{file}: {}", r.stderr);
        let stem = p.file_stem().unwrap().to_str().unwrap();
        golden(
            &root().join(format!("tests/golden/{stem}.json")),
            &r.stdout,
            &mut failures,
        );
        seen += 1;
    }
    assert!(seen >= 2);
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn golden_table_of_the_paper_examples() {
    let mut failures = Vec::new();
    for stem in ["paper-case1", "paper-case3"] {
        let r = run(grasp4().args(["solve", &format!("paper/{stem}.toml"), "--format", "table"]));
        assert_eq!(r.code, Some(0), "{stem}: {}", r.stderr);
        golden(
            &root().join(format!("tests/golden/{stem}.table.txt")),
            &r.stdout,
            &mut failures,
        );
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// Every golden file has its example (a renamed example would leave a stale golden behind).
#[test]
fn golden_files_have_examples() {
    let stems: Vec<String> = examples()
        .iter()
        .map(|p| p.file_stem().unwrap().to_str().unwrap().to_string())
        .collect();
    let Ok(dir) = std::fs::read_dir(root().join("tests/golden")) else {
        return assert!(bless(), "tests/golden missing: run with GRASP4_BLESS=1");
    };
    for e in dir {
        let name = e.unwrap().file_name().into_string().unwrap();
        let stem = name
            .strip_suffix(".table.txt")
            .or_else(|| name.strip_suffix(".synth.json"))
            .or_else(|| name.strip_suffix(".json"))
            .unwrap_or_else(|| panic!("unexpected file tests/golden/{name}"));
        assert!(
            stems.iter().any(|s| s == stem),
            "tests/golden/{name} has no polygons/{stem}.*"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Batches: directories, JSON Lines, --jobs, --summary
// ---------------------------------------------------------------------------------------------

/// `grasp4 solve|quality ARGS…` run in `dir`.
fn run_in(dir: &Path, args: &[&str]) -> Run {
    let mut c = assert_cmd::cargo::cargo_bin_cmd!("grasp4");
    c.current_dir(dir).args(args);
    run(&mut c)
}

/// An example file as one line of JSON (TOML converted).
fn example_as_json_line(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let v: Value = if path.extension().unwrap() == "json" {
        json(&text)
    } else {
        serde_json::to_value(toml::from_str::<toml::Value>(&text).unwrap()).unwrap()
    };
    serde_json::to_string(&v).unwrap()
}

/// `v` without the key `key`.
fn without(v: &Value, key: &str) -> Value {
    let mut v = v.clone();
    v.as_object_mut().unwrap().shift_remove(key);
    v
}

/// Seeded random problems, one JSON object per line: polygon mode (star-shaped polygons,
/// contacts by `at` or `point`, margins, gyration) and wrench mode, with a bad line every
/// `bad_every` lines.
pub(crate) fn generated_lines(n: usize, seed: u64, bad_every: usize) -> Vec<String> {
    use std::f64::consts::TAU;
    let mut rng = crate::rng::Rng::new(seed);
    let r6 = |x: f64| (x * 1e6).round() / 1e6;
    (0..n)
        .map(|i| {
            if bad_every > 0 && i % bad_every == bad_every - 1 {
                return ["{\"fingers\": [", "{\"vertices\": 3}", "{\"colour\": 1}"][i % 3].into();
            }
            if rng.below(2) == 0 {
                let k = 3 + rng.below(5);
                let verts: Vec<[f64; 2]> = (0..k)
                    .map(|j| {
                        let a = (j as f64 + 0.1 + 0.8 * rng.unit()) * TAU / k as f64;
                        let r = rng.range(0.6, 1.4);
                        [r6(r * a.cos()), r6(r * a.sin())]
                    })
                    .collect();
                let start = rng.below(k);
                let edge = |j: usize| (start + (j * k).div_ceil(4)) % k;
                let fingers: Vec<Value> = (0..3)
                    .map(|j| {
                        let (e, at) = (edge(j), r6(rng.range(0.05, 0.95)));
                        if rng.below(5) == 0 {
                            let (a, b) = (verts[e], verts[(e + 1) % k]);
                            let p = [a[0] + at * (b[0] - a[0]), a[1] + at * (b[1] - a[1])];
                            serde_json::json!({"edge": e, "point": p})
                        } else {
                            serde_json::json!({"edge": e, "at": at})
                        }
                    })
                    .collect();
                let mut v = serde_json::json!({"name": format!("p{i}"), "vertices": verts,
                    "fingers": fingers, "fourth": {"edge": edge(3)}});
                if rng.below(5) == 0 {
                    v["fourth"]["margin"] = serde_json::json!(0.02);
                }
                if rng.below(5) == 0 {
                    v["lambda"] = serde_json::json!("gyration");
                }
                v.to_string()
            } else {
                let base = rng.range(0.0, TAU);
                let mut alpha =
                    |j: usize| r6((base + j as f64 * TAU / 4.0 + rng.range(-0.6, 0.6)) % TAU);
                let a: Vec<f64> = (0..4).map(&mut alpha).collect();
                let t: Vec<f64> = (0..3).map(|_| r6(rng.range(-1.0, 1.0))).collect();
                let (lo, hi) = (r6(rng.range(-2.0, 0.0)), r6(rng.range(0.0, 2.0)));
                serde_json::json!({"name": format!("w{i}"),
                    "fingers": [{"alpha": a[0], "tau": t[0]}, {"alpha": a[1], "tau": t[1]},
                                {"alpha": a[2], "tau": t[2]}],
                    "fourth": {"alpha": a[3], "tau_range": [lo, hi]}})
                .to_string()
            }
        })
        .collect()
}

#[test]
fn directory_input_is_recursive_and_sorted_by_path() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().join("set");
    std::fs::create_dir_all(d.join("a/z")).unwrap();
    let sq = std::fs::read_to_string(root().join("polygons/square.toml")).unwrap();
    let hex = std::fs::read_to_string(root().join("polygons/hexagon.json")).unwrap();
    let c1 = std::fs::read_to_string(root().join("paper/paper-case1.toml")).unwrap();
    std::fs::write(d.join("b.toml"), &sq).unwrap();
    std::fs::write(d.join("a/c.json"), &hex).unwrap();
    std::fs::write(d.join("a/z/d.toml"), &c1).unwrap();
    std::fs::write(d.join("a/e.TOML"), &sq).unwrap();
    std::fs::write(d.join("notes.txt"), "not a problem").unwrap();
    std::fs::write(d.join("a/z/README"), "not a problem").unwrap();
    let r = run_in(dir.path(), &["solve", "set"]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert_eq!(r.stderr, "");
    let files: Vec<String> = r
        .stdout
        .lines()
        .map(|l| json(l)["file"].as_str().unwrap().replace('\\', "/"))
        .collect();
    assert_eq!(
        files,
        [
            "set/a/c.json",
            "set/a/e.TOML",
            "set/a/z/d.toml",
            "set/b.toml"
        ]
    );
    // Each record is the single-file record of that file.
    for line in r.stdout.lines() {
        let file = json(line)["file"].as_str().unwrap().to_string();
        let single = run_in(dir.path(), &["solve", &file]);
        assert_eq!(single.stdout, format!("{line}\n"), "{file}");
    }
    // Directories and files mix, in argument order.
    let r = run_in(dir.path(), &["solve", "set/b.toml", "set/a", "set/b.toml"]);
    let files: Vec<String> = r
        .stdout
        .lines()
        .map(|l| json(l)["file"].as_str().unwrap().replace('\\', "/"))
        .collect();
    assert_eq!(
        files,
        [
            "set/b.toml",
            "set/a/c.json",
            "set/a/e.TOML",
            "set/a/z/d.toml",
            "set/b.toml"
        ]
    );
}

#[test]
fn directory_with_a_bad_file_gives_an_error_record_and_exit_two() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().join("set");
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("1.toml"), square("", &[F0, F1, F2], "edge = 3")).unwrap();
    std::fs::write(
        d.join("2.toml"),
        square("lambda = 0", &[F0, F1, F2], "edge = 3"),
    )
    .unwrap();
    std::fs::write(d.join("3.json"), "{").unwrap();
    std::fs::write(d.join("4.toml"), square("", &[F0, F1, F2], "edge = 3")).unwrap();
    let r = run_in(dir.path(), &["solve", "set"]);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    let v: Vec<Value> = r.stdout.lines().map(json).collect();
    assert_eq!(v.len(), 4, "{}", r.stdout);
    assert_eq!(v[0]["force_closure"], true);
    assert!(
        v[1]["error"].as_str().unwrap().contains("lambda"),
        "{}",
        v[1]
    );
    assert!(v[2]["error"].as_str().unwrap().contains("JSON parse error"));
    assert_eq!(v[3]["force_closure"], true);
    let err: Vec<&str> = r
        .stderr
        .lines()
        .filter(|l| l.starts_with("grasp4: "))
        .collect();
    assert_eq!(err.len(), 2, "{}", r.stderr);
    assert!(
        err[0]
            .replace('\\', "/")
            .starts_with("grasp4: set/2.toml: ")
    );
    assert!(
        err[1]
            .replace('\\', "/")
            .starts_with("grasp4: set/3.json: ")
    );
}

/// A single bad file keeps the old contract (nothing on stdout); in a batch it gets a record.
#[test]
fn single_bad_file_prints_nothing_but_in_a_batch_it_gets_a_record() {
    let text = square("", &[F0, F1, F2], "edge = 9");
    let r = solve_text("bad.toml", &text, &[]);
    check_bad(&r, "bad.toml", &["fourth.edge"]);
    let r = solve_text("bad.toml", &text, &["bad.toml"]);
    assert_eq!(r.code, Some(2));
    assert_eq!(r.stdout.lines().count(), 2);
    assert!(json(r.stdout.lines().next().unwrap())["error"].is_string());
}

#[test]
fn lines_bad_line_in_the_middle() {
    let good = example_as_json_line(&root().join("polygons/square.toml"));
    let none = example_as_json_line(&root().join("polygons/u-channel-slot-no-closure.toml"));
    // Line 2 blank (skipped, counted), line 3 bad, line 5 whitespace only.
    let text = format!("{good}\n\n{{\"vertices\": [[0,0],[1,0]], oops}}\n{none}\n   \n{good}\r\n");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.jsonl"), &text).unwrap();
    let r = run_in(dir.path(), &["solve", "--lines", "in.jsonl"]);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    let v: Vec<Value> = r.stdout.lines().map(json).collect();
    assert_eq!(v.len(), 4, "{}", r.stdout);
    let lines: Vec<u64> = v.iter().map(|v| v["line"].as_u64().unwrap()).collect();
    assert_eq!(lines, [1, 3, 4, 6]);
    for x in &v {
        assert_eq!(x["file"], "in.jsonl");
    }
    // The error record: file, line, position, error; the message gives the line of the file.
    let rec = v[1].as_object().unwrap();
    assert_eq!(
        rec.keys().collect::<Vec<_>>(),
        ["file", "line", "column", "field", "name", "error"]
    );
    let msg = rec["error"].as_str().unwrap();
    assert!(msg.contains("JSON parse error at line 3, column"), "{msg}");
    assert!(msg.contains("3 | {\"vertices\""), "{msg}");
    assert_eq!(v[0]["force_closure"], true);
    assert_eq!(v[2]["force_closure"], false);
    assert_eq!(v[3]["force_closure"], true);
    // stderr: the bad line's message, naming file and line.
    assert!(
        r.stderr.starts_with("grasp4: in.jsonl:3: JSON parse error"),
        "{}",
        r.stderr
    );
    assert_eq!(r.stderr.matches("grasp4: ").count(), 1, "{}", r.stderr);
    assert_eq!(r.stderr, format!("grasp4: in.jsonl:3: {msg}\n"));
}

#[test]
fn lines_exit_codes_and_stdin() {
    let good = example_as_json_line(&root().join("paper/paper-case3.toml"));
    let none = example_as_json_line(&root().join("polygons/u-channel-slot-no-closure.toml"));
    let r = run(grasp4()
        .args(["solve", "--lines", "-"])
        .write_stdin(format!("{good}\n{good}")));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let v: Vec<Value> = r.stdout.lines().map(json).collect();
    assert_eq!(v.len(), 2, "a last line without newline counts");
    assert_eq!(v[1]["file"], "-");
    assert_eq!(v[1]["line"], 2);
    let r = run(grasp4()
        .args(["solve", "--lines", "-"])
        .write_stdin(format!("{good}\n{none}\n")));
    assert_eq!(r.code, Some(1));
    assert_eq!(r.stderr, "");
    // An empty input: no records, exit 0.
    let r = run(grasp4().args(["solve", "--lines", "-"]).write_stdin("\n\n"));
    assert_eq!((r.code, r.stdout.as_str()), (Some(0), ""));
}

/// A --lines record is the file's record with `line` after `file`.
#[test]
fn lines_records_equal_file_records() {
    let mut text = String::new();
    let files: Vec<String> = examples().iter().map(|p| rel(p)).collect();
    for p in examples() {
        text.push_str(&example_as_json_line(&p));
        text.push('\n');
    }
    for precision in [None, Some("10")] {
        let mut args = vec!["solve", "--lines", "-"];
        let mut fargs = vec!["solve"];
        if let Some(p) = precision {
            args.extend(["--precision", p]);
            fargs.extend(["--precision", p]);
        }
        let r = run(grasp4().args(&args).write_stdin(text.clone()));
        let lines: Vec<&str> = r.stdout.lines().collect();
        assert_eq!(lines.len(), files.len());
        let f = run(grasp4().args(&fargs).args(&files));
        for (i, (line, file_line)) in lines.iter().zip(f.stdout.lines()).enumerate() {
            let v = json(line);
            let keys: Vec<&String> = v.as_object().unwrap().keys().take(3).collect();
            assert_eq!(keys, ["file", "line", "name"]);
            assert_eq!(v["line"], i + 1);
            let mut want = json(file_line);
            want["file"] = "-".into();
            assert_eq!(without(&v, "line"), want, "{}", files[i]);
            let want_keys: Vec<&String> = want.as_object().unwrap().keys().collect();
            let got = without(&v, "line");
            let got_keys: Vec<&String> = got.as_object().unwrap().keys().collect();
            assert_eq!(got_keys, want_keys);
        }
    }
}

#[test]
fn lines_invalid_utf8_line_is_a_bad_record() {
    let good = example_as_json_line(&root().join("polygons/square.toml"));
    let mut bytes = good.clone().into_bytes();
    bytes.extend_from_slice(b"\n{\"name\": \"\xff\"}\n");
    bytes.extend_from_slice(good.as_bytes());
    let r = run(grasp4().args(["solve", "--lines", "-"]).write_stdin(bytes));
    assert_eq!(r.code, Some(2));
    let v: Vec<Value> = r.stdout.lines().map(json).collect();
    assert_eq!(v.len(), 3);
    assert_eq!(v[1]["line"], 2);
    assert!(v[1]["error"].as_str().unwrap().contains("UTF-8"));
    assert!(r.stderr.starts_with("grasp4: -:2: "), "{}", r.stderr);
}

#[test]
fn lines_usage_errors() {
    // --lines and FILE together; a missing --lines file.
    assert_usage_error(
        &["solve", "--lines", "x.jsonl", "polygons/square.toml"],
        "--lines",
    );
    let r = run(grasp4().args(["solve", "--lines", "no-such.jsonl"]));
    assert_eq!(r.code, Some(2));
    assert_eq!(r.stdout, "");
    assert!(r.stderr.contains("no-such.jsonl"), "{}", r.stderr);
    assert!(r.stderr.contains("cannot read"), "{}", r.stderr);
    assert_usage_error(&["solve", "--jobs", "0", "polygons/square.toml"], "--jobs");
}

/// The output does not depend on the number of worker threads, byte for byte.
#[test]
fn jobs_one_and_two_are_byte_identical() {
    let lines = generated_lines(240, 20_260_101, 37);
    let dir = tempfile::tempdir().unwrap();
    let text = lines.join("\n") + "\n";
    std::fs::write(dir.path().join("batch.jsonl"), &text).unwrap();
    let set = dir.path().join("set");
    std::fs::create_dir(&set).unwrap();
    for (i, l) in lines.iter().enumerate() {
        std::fs::write(set.join(format!("{i:04}.json")), l).unwrap();
    }
    for cmd in ["solve", "quality"] {
        for format in ["json", "table"] {
            for input in [&["--lines", "batch.jsonl"][..], &["set"][..]] {
                let mut outs = Vec::new();
                for jobs in ["1", "2"] {
                    let mut args = vec![cmd, "--format", format, "--jobs", jobs, "--summary"];
                    args.extend(input);
                    outs.push(run_in(dir.path(), &args));
                }
                let (a, b) = (&outs[0], &outs[1]);
                assert!(!a.stdout.is_empty());
                assert_eq!(a.stdout, b.stdout, "{cmd} {format} {input:?}");
                assert_eq!(a.stderr, b.stderr, "{cmd} {format} {input:?}");
                assert_eq!(a.code, Some(2), "{cmd}: the batch has bad lines");
                assert_eq!(a.code, b.code);
            }
        }
    }
    // And the batch is varied: solved, no force closure and bad records, every case.
    let r = run_in(
        dir.path(),
        &["solve", "--lines", "batch.jsonl", "--summary"],
    );
    let v: Vec<Value> = r.stdout.lines().map(json).collect();
    assert_eq!(v.len(), 240);
    let solved = v.iter().filter(|v| v["force_closure"] == true).count();
    let bad = v.iter().filter(|v| v["error"].is_string()).count();
    assert_eq!(bad, 6);
    assert!(solved > 60 && solved + bad < 240, "solved {solved}");
    for case in 1..=4 {
        assert!(
            v.iter()
                .any(|v| v["case"] == case && v["force_closure"] == true)
        );
    }
}

#[test]
fn summary_counts() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "nonsense").unwrap();
    let bad = bad.to_str().unwrap();
    let r = run(grasp4().args([
        "solve",
        "--summary",
        "polygons/square.toml",
        "paper/paper-case1.toml",
        "paper/paper-case3.toml",
        "polygons/u-channel-slot-no-closure.toml",
        bad,
        "polygons/hexagon.json",
    ]));
    assert_eq!(r.code, Some(2));
    let cases: Vec<u64> = r
        .stdout
        .lines()
        .map(json)
        .filter(|v| v["force_closure"] == true)
        .map(|v| v["case"].as_u64().unwrap())
        .collect();
    let n = |c: u64| cases.iter().filter(|&&x| x == c).count();
    let tail: Vec<&str> = r.stderr.lines().rev().take(2).collect();
    assert_eq!(
        tail[1], "grasp4: summary: 6 inputs: 4 solved, 1 no force closure, 1 bad",
        "{}",
        r.stderr
    );
    assert_eq!(
        tail[0],
        format!(
            "grasp4: solved by case: 1: {}, 2: {}, 3: {}, 4: {}",
            n(1),
            n(2),
            n(3),
            n(4)
        )
    );
    assert_eq!(n(1) + n(2) + n(3) + n(4), 4);
    assert!(n(1) >= 1 && n(3) >= 1, "paper-case1 and paper-case3");
    // Without --summary, nothing but the bad file's message.
    let r = run(grasp4().args(["solve", "polygons/square.toml", bad]));
    assert_eq!(r.stderr.matches("grasp4: ").count(), 1, "{}", r.stderr);
    assert!(!r.stderr.contains("summary"));
}

/// No progress bar when stderr is not a terminal, however long the batch.
#[test]
fn long_batch_is_silent_when_stderr_is_not_a_terminal() {
    let text = generated_lines(1500, 7, 0).join("\n");
    let r = run(grasp4().args(["solve", "--lines", "-"]).write_stdin(text));
    assert!(matches!(r.code, Some(0 | 1)), "{}", r.stderr);
    assert_eq!(r.stdout.lines().count(), 1500);
    assert_eq!(r.stderr, "");
}

#[test]
fn help_mentions_the_batch_flags() {
    let r = run(grasp4().args(["solve", "--help"]));
    for flag in ["--lines", "--jobs", "--summary", "--fourth-edge"] {
        assert!(r.stdout.contains(flag), "{flag}:\n{}", r.stdout);
    }
    let r = run(grasp4().args(["quality", "--help"]));
    assert_eq!(r.code, Some(0));
    for flag in ["--lines", "--jobs", "--summary", "--format", "--precision"] {
        assert!(r.stdout.contains(flag), "{flag}:\n{}", r.stdout);
    }
}

// ---------------------------------------------------------------------------------------------
// The best edge for the fourth finger: `fourth.edge = "any"`, `--fourth-edge any`
// ---------------------------------------------------------------------------------------------

fn polygon_examples() -> Vec<String> {
    examples()
        .iter()
        .map(|p| rel(p))
        .filter(|f| json(&run(grasp4().args(["solve", f])).stdout)["mode"] == "polygon")
        .collect()
}

/// The ranking is best first (Q descending, ties by edge; infeasible edges last in edge order).
fn check_ranking(file: &str, v: &Value, edges: usize) {
    let ranking = v["ranking"].as_array().expect("ranking");
    assert_eq!(ranking.len(), edges, "{file}: every edge");
    let mut seen: Vec<u64> = ranking
        .iter()
        .map(|r| r["edge"].as_u64().unwrap())
        .collect();
    seen.sort();
    assert_eq!(seen, (0..edges as u64).collect::<Vec<_>>());
    for r in ranking {
        let keys: Vec<&String> = r.as_object().unwrap().keys().collect();
        if r["force_closure"] == false {
            // Every edge without a grasp says why (too short for the margin, or no closure).
            assert_eq!(
                keys,
                [
                    "edge",
                    "force_closure",
                    "reason",
                    "tau",
                    "quality",
                    "corner_distance",
                    "nearest_contact"
                ]
            );
            assert!(!r["reason"].as_str().unwrap().is_empty(), "{file}: {r}");
            assert!(r["tau"].is_null());
            assert_eq!(r["quality"], 0.0);
        } else {
            assert_eq!(
                keys,
                [
                    "edge",
                    "force_closure",
                    "tau",
                    "quality",
                    "corner_distance",
                    "nearest_contact"
                ]
            );
        }
    }
    for w in ranking.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        match (a["force_closure"] == true, b["force_closure"] == true) {
            (true, true) => {
                let (qa, qb) = (f(&a["quality"]), f(&b["quality"]));
                assert!(qa >= qb - 1e-12, "{file}: {a} before {b}");
                if (qa - qb).abs() <= 1e-12 * qa.max(1.0) {
                    assert!(a["edge"].as_u64() < b["edge"].as_u64(), "{file}: tie");
                }
            }
            (false, true) => panic!("{file}: infeasible {a} before feasible {b}"),
            (true, false) => {}
            (false, false) => assert!(a["edge"].as_u64() < b["edge"].as_u64(), "{file}"),
        }
    }
}

#[test]
fn any_edge_ranking_and_the_winner_equals_a_direct_solve() {
    let files = polygon_examples();
    assert!(files.len() >= 5);
    for file in &files {
        let r = run(grasp4().args(["solve", file, "--fourth-edge", "any"]));
        let v = json(&r.stdout);
        let edges = json(&run(grasp4().args(["solve", file])).stdout)["fingers"]
            .as_array()
            .unwrap()
            .len();
        assert_eq!(edges, 4);
        let text = std::fs::read_to_string(root().join(file)).unwrap();
        let n = {
            let input: Value = if file.ends_with(".json") {
                json(&text)
            } else {
                serde_json::to_value(toml::from_str::<toml::Value>(&text).unwrap()).unwrap()
            };
            input["vertices"].as_array().unwrap().len()
        };
        check_ranking(file, &v, n);
        let best = &v["ranking"][0];
        let fc = best["force_closure"] == true;
        assert_eq!(r.code, Some(if fc { 0 } else { 1 }), "{file}: {}", r.stderr);
        assert_eq!(v["force_closure"], best["force_closure"]);
        // The winning edge's record is exactly the record of a direct solve of that edge.
        let e = best["edge"].as_u64().unwrap().to_string();
        let direct = json(&run(grasp4().args(["solve", file, "--fourth-edge", &e])).stdout);
        assert_eq!(without(&v, "ranking"), direct, "{file}: edge {e}");
        assert_eq!(v["fingers"][3]["edge"], best["edge"]);
        if fc {
            assert_eq!(v["contact"]["edge"], best["edge"]);
            assert_eq!(v["tau"], best["tau"]);
            assert_eq!(v["quality"], best["quality"]);
            // No edge beats it: each ranked Q is the direct solve's Q on that edge.
            for rk in v["ranking"].as_array().unwrap() {
                let e = rk["edge"].as_u64().unwrap().to_string();
                let d = json(&run(grasp4().args(["solve", file, "--fourth-edge", &e])).stdout);
                assert_eq!(rk["quality"], d["quality"], "{file}: edge {e}");
                assert_eq!(rk["tau"], d["tau"], "{file}: edge {e}");
                assert!(f(&rk["quality"]) <= f(&v["quality"]));
            }
        }
        // The key order is the single-edge record's, with `ranking` last.
        let keys: Vec<&String> = v.as_object().unwrap().keys().collect();
        let mut want: Vec<&String> = direct.as_object().unwrap().keys().collect();
        let ranking = "ranking".to_string();
        want.push(&ranking);
        assert_eq!(keys, want);
    }
}

#[test]
fn any_edge_in_the_file_equals_the_flag() {
    let text = square("", &[F0, F1, F2], "edge = \"any\"");
    let a = solve_text("any.toml", &text, &[]);
    assert_eq!(a.code, Some(0), "{}", a.stderr);
    let b = solve_text(
        "any.toml",
        &square("", &[F0, F1, F2], "edge = 1"),
        &["--fourth-edge", "any"],
    );
    assert_eq!(a.stdout, b.stdout);
    let v = json(&a.stdout);
    check_ranking("square", &v, 4);
    // The flag also overrides an "any" file with an index.
    let c = solve_text("any.toml", &text, &["--fourth-edge", "3"]);
    assert!(json(&c.stdout).get("ranking").is_none());
    assert_eq!(json(&c.stdout)["contact"]["edge"], 3);
    // Table format: the winner's report, then the ranking.
    let t = solve_text("any.toml", &text, &["--format", "table"]);
    assert!(t.stdout.contains("Edges, best first:"), "{}", t.stdout);
    let best = v["ranking"][0]["edge"].as_u64().unwrap();
    assert!(
        t.stdout.contains(&format!("at edge {best} ")),
        "{}",
        t.stdout
    );
}

#[test]
fn any_edge_margin_makes_short_edges_infeasible_not_bad() {
    // A trapezoid with a short top edge (2, 0.2 long): margin 0.15 leaves nothing of it.
    let verts = "[[0, 0], [3, 0], [2.1, 1], [1.9, 1]]";
    let fingers = [
        "edge = 0\nat = 0.3",
        "edge = 1\nat = 0.5",
        "edge = 3\nat = 0.5",
    ];
    let text = polygon(verts, "", &fingers, "edge = \"any\"\nmargin = 0.15");
    let r = solve_text("trap.toml", &text, &[]);
    assert!(matches!(r.code, Some(0 | 1)), "{}", r.stderr);
    let v = json(&r.stdout);
    check_ranking("trap", &v, 4);
    let short = v["ranking"]
        .as_array()
        .unwrap()
        .iter()
        .find(|x| x["edge"] == 2)
        .unwrap();
    assert_eq!(short["force_closure"], false);
    assert!(short["tau"].is_null());
    assert_eq!(
        short["reason"],
        "every point of the edge is closer than the margin to a corner"
    );
    // The table says it too.
    let t = solve_text("trap.toml", &text, &["--format", "table"]);
    assert!(
        t.stdout.contains(
            "edge   2  no grasp: every point of the edge is closer than the margin to a corner"
        ),
        "{}",
        t.stdout
    );
    // Choosing the short edge explicitly is an error.
    let text = polygon(verts, "", &fingers, "edge = 2\nmargin = 0.15");
    assert_bad(
        "trap.toml",
        &text,
        &["fourth.margin", "leaves nothing of edge 2"],
    );
    // A margin too large for every edge is an error too.
    let text = polygon(verts, "", &fingers, "edge = \"any\"\nmargin = 5");
    assert_bad("trap.toml", &text, &["fourth.margin", "any edge"]);
}

#[test]
fn any_edge_without_force_closure_anywhere_exits_one() {
    // Three fingers on one edge push the same way: no fourth finger closes the grasp.
    let fingers = [
        "edge = 0\nat = 0.2",
        "edge = 0\nat = 0.5",
        "edge = 0\nat = 0.8",
    ];
    let r = solve_text("same.toml", &square("", &fingers, "edge = \"any\""), &[]);
    assert_eq!(r.code, Some(1), "{}", r.stderr);
    let v = json(&r.stdout);
    check_ranking("same", &v, 4);
    assert_eq!(v["force_closure"], false);
    assert!(v["reason"].is_string());
    let order: Vec<u64> = v["ranking"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["edge"].as_u64().unwrap())
        .collect();
    assert_eq!(order, [0, 1, 2, 3], "infeasible edges in edge order");
    assert_eq!(v["fingers"][3]["edge"], 0, "the record is edge 0's");
}

#[test]
fn any_edge_precision_rounds_the_ranking() {
    let r = run(grasp4().args([
        "solve",
        "polygons/l-bracket.toml",
        "--fourth-edge",
        "any",
        "--precision",
        "3",
    ]));
    assert!(max_decimals(&r.stdout) <= 3, "{}", r.stdout);
    let full = run(grasp4().args(["solve", "polygons/l-bracket.toml", "--fourth-edge", "any"]));
    compare_rounded("l-bracket", &json(&full.stdout), &json(&r.stdout), 3);
}

#[test]
fn fourth_edge_flag_usage() {
    assert_usage_error(
        &["solve", "--fourth-edge", "best", "polygons/square.toml"],
        "\"any\"",
    );
    assert_usage_error(
        &["solve", "--fourth-edge", "-1", "polygons/square.toml"],
        "-1",
    );
    let r = run(grasp4().args(["solve", "polygons/square.toml", "--fourth-edge", "9"]));
    check_bad(
        &r,
        "polygons/square.toml",
        &["fourth.edge", "edge 9 does not exist"],
    );
}

// ---------------------------------------------------------------------------------------------
// `grasp4 quality`: Ferrari–Canny Q of any grasp
// ---------------------------------------------------------------------------------------------

fn quality_text(name: &str, text: &str, extra: &[&str]) -> Run {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join(name), text).unwrap();
    let mut c = assert_cmd::cargo::cargo_bin_cmd!("grasp4");
    c.current_dir(dir.path())
        .arg("quality")
        .arg(name)
        .args(extra);
    run(&mut c)
}

/// A grasp on the unit square (no `[fourth]`).
fn square_grasp(fingers: &[&str]) -> String {
    // λ = 1 explicitly (the default is the radius of gyration): the hand calculations use it.
    let mut s = format!("name = \"grasp\"\nvertices = {SQUARE}\nlambda = 1.0\n");
    for fi in fingers {
        s.push_str(&format!("\n[[fingers]]\n{fi}\n"));
    }
    s
}

/// On the unit square (centre (½, ½), λ = 1) a finger at fraction `at` of any edge has torque
/// τ = at − ½ (edge 0 at (at, 0) pushing +y: (at − ½)·1 − (−½)·0; the others by symmetry).
/// With at = ½ + t on edges 0 and 2 and ½ − t on edges 1 and 3 the wrenches are
/// (0, 1, t), (−1, 0, −t), (0, −1, t), (1, 0, −t). The face through the first three contains
/// the direction (0, 1, 0) − (0, −1, 0) … more simply: w1 − w3 = (0, 2, 0) and
/// w2 − w1 = (−1, −1, −2t), so its normal is (2t, 0, −1)/√(1 + 4t²) up to sign, and its distance
/// from the origin is |w1 · n| = t/√(1 + 4t²). The symmetry of the grasp (a quarter turn with
/// τ → −τ) maps the four faces onto each other, so Q = t/√(1 + 4t²): 1/(2√5) ≈ 0.2236 for
/// t = ¼.
#[test]
fn quality_of_a_square_grasp_known_by_hand() {
    for t in [0.25f64, 0.1, 0.4] {
        let (hi, lo) = (0.5 + t, 0.5 - t);
        let fingers = [
            format!("edge = 0\nat = {hi}"),
            format!("edge = 1\nat = {lo}"),
            format!("edge = 2\nat = {hi}"),
            format!("edge = 3\nat = {lo}"),
        ];
        let fingers: Vec<&str> = fingers.iter().map(String::as_str).collect();
        let r = quality_text("sq.toml", &square_grasp(&fingers), &[]);
        assert_eq!(r.code, Some(0), "{}", r.stderr);
        let v = json(&r.stdout);
        let want = t / (1.0 + 4.0 * t * t).sqrt();
        close("Q", f(&v["quality"]), want, 1e-12);
        assert_eq!(v["force_closure"], true);
        // Q_f of four forces a quarter turn apart: cos(π/4).
        close("q_f", f(&v["q_f"]), 0.5f64.sqrt(), 1e-12);
        for (i, fi) in v["fingers"].as_array().unwrap().iter().enumerate() {
            let want_tau = if i % 2 == 0 { t } else { -t };
            close("tau", f(&fi["tau"]), want_tau, 1e-12);
        }
        // The binding face: three fingers, and its normal is a unit vector at distance Q.
        let face = v["face"].as_array().unwrap();
        assert_eq!(face.len(), 3, "{v}");
        let nrm: Vec<f64> = v["normal"].as_array().unwrap().iter().map(f).collect();
        close(
            "|normal|",
            nrm.iter().map(|x| x * x).sum::<f64>().sqrt(),
            1.0,
            1e-12,
        );
    }
    assert!((0.25f64 / 1.25f64.sqrt() - 1.0 / (2.0 * 5f64.sqrt())).abs() < 1e-15);
}

/// Four fingers at the middles of a square's sides have zero torque: the four wrenches lie in
/// the plane τ = 0 with the origin, so no torque can be resisted and Q = 0.
#[test]
fn quality_midpoints_of_a_square_is_zero() {
    let fingers = [
        "edge = 0\nat = 0.5",
        "edge = 1\nat = 0.5",
        "edge = 2\nat = 0.5",
        "edge = 3\nat = 0.5",
    ];
    let r = quality_text("mid.toml", &square_grasp(&fingers), &[]);
    assert_eq!(r.code, Some(1), "{}", r.stderr);
    let v = json(&r.stdout);
    assert_eq!(v["force_closure"], false);
    assert_eq!(v["quality"], 0.0);
    assert!(!r.stderr.contains("panicked"));
}

/// Degenerate sets: a correct 0 (exit 1), never a panic.
#[test]
fn quality_degenerate_sets_are_zero() {
    let cases: Vec<(&str, String)> = vec![
        ("one finger", square_grasp(&["edge = 0\nat = 0.3"])),
        (
            "two fingers",
            square_grasp(&["edge = 0\nat = 0.3", "edge = 2\nat = 0.3"]),
        ),
        // (Three fingers without a fourth contact are a `solve` problem missing its fourth
        // finger: an error, tested in quality_reads_the_fourth_contact_….)
        ("repeated contact", square_grasp(&["edge = 1\nat = 0.3"; 5])),
        (
            "all on one edge",
            square_grasp(&[
                "edge = 0\nat = 0.1",
                "edge = 0\nat = 0.5",
                "edge = 0\nat = 0.9",
                "edge = 0\nat = 0.7",
            ]),
        ),
        (
            "collinear wrenches",
            "[[fingers]]\nalpha = 0.0\ntau = 0.0\n[[fingers]]\nalpha = 0.0\ntau = 1.0\n\
             [[fingers]]\nalpha = 0.0\ntau = -1.0\n[[fingers]]\nalpha = 0.0\ntau = 2.0\n"
                .to_string(),
        ),
        (
            "coplanar wrenches",
            "[[fingers]]\nalpha = 0.0\ntau = 0.3\n[[fingers]]\nalpha = 2.0\ntau = 0.3\n\
             [[fingers]]\nalpha = 4.0\ntau = 0.3\n[[fingers]]\nalpha = 5.0\ntau = 0.3\n"
                .to_string(),
        ),
        (
            "zero torques",
            "[[fingers]]\nalpha = 0.0\ntau = 0\n[[fingers]]\nalpha = 2.0\ntau = 0\n\
             [[fingers]]\nalpha = 4.0\ntau = 0\n[[fingers]]\nalpha = 5.0\ntau = 0\n"
                .to_string(),
        ),
    ];
    for (what, text) in &cases {
        let r = quality_text("deg.toml", text, &[]);
        assert_eq!(r.code, Some(1), "{what}: {}", r.stderr);
        assert!(!r.stderr.contains("panicked"), "{what}");
        let v = json(&r.stdout);
        assert_eq!(v["quality"], 0.0, "{what}");
        assert_eq!(v["force_closure"], false, "{what}");
        let t = quality_text("deg.toml", text, &["--format", "table"]);
        assert_eq!(t.code, Some(1), "{what}");
        assert!(
            t.stdout.contains("No force closure"),
            "{what}: {}",
            t.stdout
        );
    }
}

#[test]
fn quality_with_no_fingers_is_bad_input() {
    for text in [
        format!("vertices = {SQUARE}\n"),
        format!("vertices = {SQUARE}\nfingers = []\n"),
        "fingers = []\n".to_string(),
    ] {
        let r = quality_text("none.toml", &text, &[]);
        check_bad(&r, "none.toml", &["fingers", "at least one"]);
    }
}

#[test]
fn quality_bad_inputs_name_the_field() {
    let r = quality_text("b.toml", &square_grasp(&["edge = 0\nat = 1.5"]), &[]);
    check_bad(&r, "b.toml", &["fingers[1].at", "[0, 1]"]);
    let r = quality_text("b.toml", &square_grasp(&["alpha = 0.0\ntau = 1.0"]), &[]);
    check_bad(&r, "b.toml", &["fingers[1]", "wrench mode"]);
    let r = quality_text("b.toml", "[[fingers]]\nalpha = 0.0\n", &[]);
    check_bad(&r, "b.toml", &["fingers[1].tau", "missing"]);
    let r = quality_text(
        "b.toml",
        "lambda = 2\n[[fingers]]\nalpha = 0.0\ntau = 1\n",
        &[],
    );
    check_bad(&r, "b.toml", &["lambda", "polygon mode"]);
    let r = quality_text(
        "b.toml",
        &square_grasp(&["edge = 0\nat = 0.5\ncolour = 1"]),
        &[],
    );
    check_bad(&r, "b.toml", &["unknown field", "colour"]);
}

/// `[fourth]`'s contact is the last finger; a three-finger `solve` problem without one is an
/// error that says what is missing (it used to evaluate to Q = 0); the record's fields are in
/// the documented order.
#[test]
fn quality_reads_the_fourth_contact_and_has_the_documented_fields() {
    let r = run(grasp4().args(["quality", "grasps/square-four.toml"]));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let v = json(&r.stdout);
    let keys: Vec<&String> = v.as_object().unwrap().keys().collect();
    assert_eq!(
        keys,
        [
            "file",
            "name",
            "mode",
            "force_closure",
            "quality",
            "face",
            "normal",
            "q_f",
            "fingers"
        ]
    );
    assert_eq!(v["fingers"].as_array().unwrap().len(), 4);
    assert_eq!(v["fingers"][3]["edge"], 3);
    assert_eq!(v["fingers"][3]["at"], 0.5);
    assert!(f(&v["quality"]) > 0.0);
    let fk: Vec<&String> = v["fingers"][0].as_object().unwrap().keys().collect();
    assert_eq!(fk, ["finger", "edge", "at", "point", "alpha", "tau"]);
    let r = run(grasp4().args(["quality", "grasps/paper-case1-four.toml"]));
    let v = json(&r.stdout);
    assert_eq!(v["mode"], "wrench");
    let fk: Vec<&String> = v["fingers"][0].as_object().unwrap().keys().collect();
    assert_eq!(fk, ["finger", "alpha", "tau"]);
    for (file, needle) in [
        ("polygons/square.toml", "`edge` and `at`, or `point`"),
        ("paper/paper-case1.toml", "`alpha` and `tau`"),
    ] {
        let r = run(grasp4().args(["quality", file]));
        check_bad(
            &r,
            file,
            &[
                "fourth",
                "missing its fourth contact",
                needle,
                "grasp4 solve",
            ],
        );
    }
}

/// The quality of `solve`'s four fingers (given by `edge`/`at` or `alpha`/`tau`) is `solve`'s
/// `quality`.
#[test]
fn quality_of_the_solved_grasp_equals_solve() {
    let mut checked = 0;
    for p in examples() {
        let file = rel(&p);
        let s = json(&run(grasp4().args(["solve", &file])).stdout);
        let polygon = s["mode"] == "polygon";
        let mut text = String::new();
        if polygon {
            let src = example_as_json_line(&p);
            let src = json(&src);
            text.push_str(&format!("vertices = {}\n", src["vertices"]));
            if let Some(l) = src.get("lambda") {
                text.push_str(&format!("lambda = {l}\n"));
            }
            if let Some(c) = src.get("center") {
                text.push_str(&format!("center = {c}\n"));
            }
        }
        if s["force_closure"] != true {
            continue;
        }
        for fi in s["fingers"].as_array().unwrap() {
            if polygon {
                text.push_str(&format!(
                    "[[fingers]]\nedge = {}\nat = {}\n",
                    fi["edge"], fi["at"]
                ));
            } else {
                text.push_str(&format!(
                    "[[fingers]]\nalpha = {}\ntau = {}\n",
                    fi["alpha"], fi["tau"]
                ));
            }
        }
        let r = quality_text("solved.toml", &text, &[]);
        assert_eq!(r.code, Some(0), "{file}: {}\n{text}", r.stderr);
        let q = json(&r.stdout);
        close(&file, f(&q["quality"]), f(&s["quality"]), 1e-12);
        close(&file, f(&q["q_f"]), f(&s["q_f"]), 1e-12);
        for k in 0..4 {
            close(
                &file,
                f(&q["fingers"][k]["tau"]),
                f(&s["fingers"][k]["tau"]),
                1e-12,
            );
        }
        checked += 1;
    }
    assert!(checked >= 6, "{checked}");
}

#[test]
fn quality_batches_lines_and_summary() {
    let good = "{\"fingers\":[{\"alpha\":0,\"tau\":0.3},{\"alpha\":1.5707963267948966,\"tau\":-0.3},\
                {\"alpha\":3.141592653589793,\"tau\":0.3},{\"alpha\":4.71238898038469,\"tau\":-0.3}]}";
    let none = "{\"fingers\":[{\"alpha\":0,\"tau\":0.3}]}";
    let text = format!("{good}\n{none}\n{{\"fingers\": 1}}\n\n{good}\n");
    let r = run(grasp4()
        .args(["quality", "--lines", "-", "--summary"])
        .write_stdin(text));
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    let v: Vec<Value> = r.stdout.lines().map(json).collect();
    assert_eq!(v.len(), 4);
    let lines: Vec<u64> = v.iter().map(|x| x["line"].as_u64().unwrap()).collect();
    assert_eq!(lines, [1, 2, 3, 5]);
    close(
        "Q",
        f(&v[0]["quality"]),
        0.3 / (1.0f64 + 4.0 * 0.09).sqrt(),
        1e-12,
    );
    assert_eq!(v[1]["force_closure"], false);
    assert!(v[2]["error"].is_string());
    assert!(r.stderr.starts_with("grasp4: -:3: "), "{}", r.stderr);
    assert!(
        r.stderr
            .ends_with("grasp4: summary: 4 inputs: 2 force closure, 1 no force closure, 1 bad\n"),
        "{}",
        r.stderr
    );
    // Several files: a three-finger problem without its fourth contact is a bad input with
    // its own error record.
    let r = run(grasp4().args([
        "quality",
        "grasps/square-four.toml",
        "polygons/hexagon.json",
    ]));
    assert_eq!(r.code, Some(2));
    let v: Vec<Value> = r.stdout.lines().map(json).collect();
    assert_eq!(v.len(), 2);
    assert_eq!(v[0]["force_closure"], true);
    assert!(v[1]["error"].as_str().unwrap().contains("fourth contact"));
    // Table format.
    let r = quality_text(
        "t.toml",
        &square_grasp(&[
            "edge = 0\nat = 0.75",
            "edge = 1\nat = 0.25",
            "edge = 2\nat = 0.75",
            "edge = 3\nat = 0.25",
        ]),
        &["--format", "table"],
    );
    assert_eq!(r.code, Some(0));
    // Titled by file, then the name.
    let title = r.stdout.lines().next().unwrap();
    assert!(
        title.starts_with("grasp4 quality: ") && title.ends_with("t.toml (grasp)"),
        "{}",
        r.stdout
    );
    assert!(r.stdout.contains("Q = 0.2236"), "{}", r.stdout);
}

// ---------------------------------------------------------------------------------------------
// grasp4 synth and grasp4 plot
// ---------------------------------------------------------------------------------------------

/// Golden synth records of every polygon-mode example (6 decimals: the optimum is certified to
/// 1e-9, so the printed digits are stable).
#[test]
fn golden_synth_of_every_polygon_example() {
    let mut failures = Vec::new();
    let mut seen = 0;
    for p in examples() {
        let file = rel(&p);
        let text = std::fs::read_to_string(&p).unwrap();
        if !text.contains("vertices") {
            continue;
        }
        let r = run(grasp4().args(["synth", &file, "--precision", "6"]));
        assert_eq!(r.code, Some(0), "{file}: {}", r.stderr);
        let v = json(&r.stdout);
        assert_eq!(v["certified"], true, "{file}");
        assert_eq!(v["contacts"].as_array().unwrap().len(), 4);
        let stem = p.file_stem().unwrap().to_str().unwrap();
        golden(
            &root().join(format!("tests/golden/{stem}.synth.json")),
            &r.stdout,
            &mut failures,
        );
        seen += 1;
    }
    assert!(seen >= 6);
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// The synth record's fields, and that its contacts' Q (by `grasp4 quality`) is its `quality`.
#[test]
fn synth_record_fields_and_quality_agree_with_quality_command() {
    let r = run(grasp4().args(["synth", "polygons/l-bracket.toml", "--top", "3"]));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let v = json(&r.stdout);
    for k in [
        "file",
        "name",
        "force_closure",
        "quality",
        "upper_bound",
        "certified",
        "tol",
        "contacts",
        "edge_sets",
        "boxes",
        "top",
        "regions",
        "lambda",
        "center",
        "margin",
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    assert!(v.get("seconds").is_none(), "timings must be opt-in");
    assert_eq!(v["top"].as_array().unwrap().len(), 3);
    let es = &v["edge_sets"];
    assert_eq!(
        es["total"].as_u64().unwrap(),
        es["examined"].as_u64().unwrap() + es["pruned"].as_u64().unwrap()
    );
    let q = v["quality"].as_f64().unwrap();
    let ub = v["upper_bound"].as_f64().unwrap();
    assert!(ub >= q && ub - q <= 1e-9);
    // Contacts sorted by edge then at.
    let cs = v["contacts"].as_array().unwrap();
    for w in cs.windows(2) {
        let a = (w[0]["edge"].as_u64().unwrap(), w[0]["at"].as_f64().unwrap());
        let b = (w[1]["edge"].as_u64().unwrap(), w[1]["at"].as_f64().unwrap());
        assert!(a <= b);
    }
    // Feed the contacts to `grasp4 quality`.
    let src = std::fs::read_to_string(root().join("polygons/l-bracket.toml")).unwrap();
    let head: String = src
        .lines()
        .take_while(|l| !l.starts_with("[[fingers]]"))
        .collect::<Vec<_>>()
        .join("\n");
    let mut grasp = format!("{head}\n");
    for c in cs {
        grasp += &format!("[[fingers]]\nedge = {}\nat = {}\n", c["edge"], c["at"]);
    }
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("g.toml");
    std::fs::write(&f, grasp).unwrap();
    let r = run(grasp4().args(["quality", f.to_str().unwrap()]));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let qq = json(&r.stdout)["quality"].as_f64().unwrap();
    assert!((qq - q).abs() <= 1e-12, "quality command {qq} vs synth {q}");
}

#[test]
fn synth_regions_and_table_and_timings() {
    let r = run(grasp4().args([
        "synth",
        "polygons/square.toml",
        "--regions",
        "0.9",
        "--timings",
    ]));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let v = json(&r.stdout);
    let g = &v["regions"];
    assert_eq!(g["segments"].as_array().unwrap().len(), 4);
    assert!(g["min_quality"].as_f64().unwrap() >= 0.9 * v["quality"].as_f64().unwrap() - 1e-12);
    assert!(v["seconds"].as_f64().unwrap() >= 0.0);
    let r = run(grasp4().args(["synth", "polygons/square.toml", "--format", "table"]));
    assert_eq!(r.code, Some(0));
    assert!(
        r.stdout.contains("upper bound") && r.stdout.contains("certified"),
        "{}",
        r.stdout
    );
}

/// `--max-boxes`: a search stopped early says so (`capped`, not certified, and the text
/// says why), and its `upper_bound` is still a bound: never below the optimum that the full
/// search certifies. Every polygon shipped, at budgets from 1 box up.
#[test]
fn synth_box_budget_is_reported_and_keeps_a_true_bound() {
    for file in [
        "polygons/square.toml",
        "polygons/l-bracket.toml",
        "polygons/hexagon.json",
    ] {
        let full = json(&run(grasp4().args(["synth", file])).stdout);
        assert_eq!(full["certified"], true, "{file}");
        assert_eq!(full["capped"], false, "{file}");
        let q_lo = full["q_enclosure"][0].as_f64().unwrap();
        let boxes = full["boxes"].as_u64().unwrap();
        let mut capped_seen = 0;
        for budget in [1, 2, 10, boxes / 4, boxes / 2, boxes - 1, boxes + 10] {
            let r = run(grasp4().args(["synth", file, "--max-boxes", &budget.max(1).to_string()]));
            assert!(
                r.code == Some(0) || r.code == Some(1),
                "{file}: {}",
                r.stderr
            );
            let v = json(&r.stdout);
            let capped = v["capped"].as_bool().unwrap();
            assert!(v["boxes"].as_u64().unwrap() <= budget.max(1).max(1) + 1 || !capped);
            if capped {
                capped_seen += 1;
                assert_eq!(v["certified"], false, "{file} at {budget}");
            }
            if budget > boxes {
                assert!(!capped, "{file}: a budget above the need is not reached");
                assert_eq!(v["certified"], true);
            }
            // Proven either way: the early bound is never below the certified optimum.
            let ub = v["upper_bound"].as_f64().unwrap();
            assert!(
                ub >= q_lo,
                "{file} at {budget}: bound {ub} below the optimum {q_lo}"
            );
        }
        assert!(
            capped_seen >= 3,
            "{file}: the small budgets stop the search"
        );
    }
    let r = run(grasp4().args([
        "synth",
        "polygons/square.toml",
        "--max-boxes",
        "5",
        "--format",
        "table",
    ]));
    assert!(
        r.stdout
            .contains("NOT certified, stopped at the box budget")
            && r.stdout.contains("> tol")
            && r.stdout
                .contains("not opened (pruned or still queued at the budget)")
            && !r.stdout.contains(" pruned;"),
        "{}",
        r.stdout
    );
    let r = run(grasp4().args(["synth", "polygons/square.toml", "--max-boxes", "0"]));
    assert_eq!(r.code, Some(2));
    assert!(r.stderr.contains("--max-boxes"), "{}", r.stderr);
}

#[test]
fn synth_bad_inputs_exit_2() {
    // Wrench mode has no polygon.
    let r = run(grasp4().args(["synth", "paper/paper-case1.toml"]));
    assert_eq!(r.code, Some(2));
    assert!(r.stdout.is_empty());
    assert!(
        r.stderr.contains("paper/paper-case1.toml") && r.stderr.contains("vertices"),
        "{}",
        r.stderr
    );
    for (body, field) in [
        ("[synth]\nmargin = -1.0\n", "synth.margin"),
        ("[synth]\nmargin = 5.0\n", "synth.margin"),
        ("[synth]\ntol = 0.0\n", "synth.tol"),
        ("[synth]\ncolour = 1\n", "colour"),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("p.toml");
        std::fs::write(&f, format!("vertices = [[0,0],[1,0],[1,1],[0,1]]\n{body}")).unwrap();
        let r = run(grasp4().args(["synth", f.to_str().unwrap()]));
        assert_eq!(r.code, Some(2), "{body}");
        assert!(r.stdout.is_empty());
        assert!(r.stderr.contains(field), "{body}: {}", r.stderr);
    }
    for (arg, flag) in [
        ("--tol=-1", "--tol"),
        ("--tol=0", "--tol"),
        ("--regions=1.5", "--regions"),
    ] {
        let r = run(grasp4().args(["synth", "polygons/square.toml", arg]));
        assert_eq!(r.code, Some(2));
        assert!(r.stdout.is_empty());
        assert!(r.stderr.contains(flag), "{arg}: {}", r.stderr);
    }
}

/// A batch over the polygon examples: every one synthesised (the wrench-mode paper examples
/// live in paper/), and a batch over paper/ flags each of them in its own record.
#[test]
fn synth_batch_over_directory() {
    let r = run(grasp4().args(["synth", "polygons", "--jobs", "2", "--precision", "6"]));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert_eq!(lines.len(), examples().len() - 2);
    assert_eq!(lines.iter().filter(|l| l.contains("\"error\"")).count(), 0);
    let p = run(grasp4().args(["synth", "paper"]));
    assert_eq!(p.code, Some(2));
    assert_eq!(
        p.stdout.lines().filter(|l| l.contains("\"error\"")).count(),
        2
    );
    let r1 = run(grasp4().args(["synth", "polygons", "--jobs", "1", "--precision", "6"]));
    assert_eq!(r.stdout, r1.stdout, "--jobs must not change the output");
}

#[test]
fn plot_command_and_solve_plot_flag_write_the_same_svg() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.svg");
    let b = dir.path().join("b.svg");
    let r = run(grasp4().args(["plot", "paper/paper-case3.toml", "-o", a.to_str().unwrap()]));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let r = run(grasp4().args([
        "solve",
        "paper/paper-case3.toml",
        "--plot",
        b.to_str().unwrap(),
    ]));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert!(json(&r.stdout)["force_closure"] == true);
    let sa = std::fs::read_to_string(&a).unwrap();
    assert_eq!(sa, std::fs::read_to_string(&b).unwrap());
    assert!(sa.starts_with("<svg") || sa.starts_with("<?xml"));
    assert_eq!(
        sa,
        std::fs::read_to_string(root().join("docs/gallery/paper-case3.svg")).unwrap()
    );
    // No force closure: the picture is still drawn, exit 1.
    let c = dir.path().join("c.svg");
    let r = run(grasp4().args([
        "plot",
        "polygons/u-channel-slot-no-closure.toml",
        "-o",
        c.to_str().unwrap(),
    ]));
    assert_eq!(r.code, Some(1));
    assert!(
        std::fs::read_to_string(&c)
            .unwrap()
            .contains("no force closure")
    );
    // Bad input: exit 2, nothing written.
    let d = dir.path().join("d.svg");
    let r = run(grasp4().args(["plot", "missing.toml", "-o", d.to_str().unwrap()]));
    assert_eq!(r.code, Some(2));
    assert!(!d.exists());
    // --plot needs one file.
    let r = run(grasp4().args(["solve", "polygons", "--plot", d.to_str().unwrap()]));
    assert_eq!(r.code, Some(2));
}

/// `--format png` (or an `.png` name): a PNG rasterised with resvg, twice the SVG's size.
#[test]
fn plot_png_output() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.png");
    let r = run(grasp4().args(["plot", "polygons/hexagon.json", "-o", a.to_str().unwrap()]));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let bytes = std::fs::read(&a).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    // IHDR: width and height, big-endian, at bytes 16..24.
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert_eq!((w, h), (2000, 980));
    let b = dir.path().join("b.svg");
    let r = run(grasp4().args([
        "plot",
        "polygons/hexagon.json",
        "-o",
        b.to_str().unwrap(),
        "--format",
        "png",
    ]));
    // The extension decides: a --format that contradicts it is an error, and nothing is
    // written.
    assert_eq!(r.code, Some(2));
    assert!(r.stderr.contains("contradicts"), "{}", r.stderr);
    assert!(!b.exists());
    // `-o -` has no extension: --format png writes the same PNG to standard output.
    let out = grasp4()
        .args([
            "plot",
            "polygons/hexagon.json",
            "-o",
            "-",
            "--format",
            "png",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(out.stdout, bytes);
}

/// The extension decides the picture format everywhere: `solve --plot x.png` writes a PNG (it
/// used to write SVG into it); an unsupported extension (`.pdf`, none) is an error naming the
/// supported ones, before anything is solved or written, for `plot -o` and `solve --plot`.
#[test]
fn picture_format_follows_the_extension() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("sq.PNG");
    let r = run(grasp4().args([
        "solve",
        "polygons/square.toml",
        "--plot",
        png.to_str().unwrap(),
    ]));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert_eq!(&std::fs::read(&png).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
    let svg = dir.path().join("sq.svg");
    let r = run(grasp4().args([
        "solve",
        "polygons/square.toml",
        "--plot",
        svg.to_str().unwrap(),
    ]));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg") && text.trim_end().ends_with("</svg>"));
    for bad in ["x.pdf", "x", "x.svgz"] {
        let out = dir.path().join(bad);
        let o = out.to_str().unwrap();
        for args in [
            vec!["plot", "polygons/square.toml", "-o", o],
            vec!["solve", "polygons/square.toml", "--plot", o],
        ] {
            let r = run(grasp4().args(&args));
            assert_eq!(r.code, Some(2), "{args:?}");
            assert!(
                r.stderr.contains(".svg and .png") && r.stdout.is_empty(),
                "{args:?}: {}",
                r.stderr
            );
            assert!(!out.exists(), "{args:?} wrote {bad}");
        }
    }
}

/// `synth --lines`: one JSON problem per line, records in order with their line numbers, a bad
/// line becomes an error record.
#[test]
fn synth_lines_stream_with_a_bad_line() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("p.jsonl");
    std::fs::write(
        &f,
        "{\"vertices\": [[0,0],[1,0],[1,1],[0,1]], \"lambda\": 1, \"synth\": {\"margin\": 0, \"separation\": 0}}\n\
         {\"vertices\": [[0,0],[1,0]]}\n\
         \n\
         {\"name\": \"tri\", \"vertices\": [[0,0],[4,0],[1,3]], \"synth\": {\"margin\": 0.1}}\n",
    )
    .unwrap();
    let r = run(grasp4().args(["synth", "--lines", f.to_str().unwrap(), "--precision", "6"]));
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    let lines: Vec<serde_json::Value> = r.stdout.lines().map(json).collect();
    assert_eq!(lines.len(), 3);
    assert_eq!(lines[0]["line"], 1);
    assert!((lines[0]["quality"].as_f64().unwrap() - 0.353553).abs() < 1e-6);
    assert_eq!(lines[1]["line"], 2);
    assert!(lines[1]["error"].as_str().unwrap().contains("vertices"));
    assert_eq!(lines[2]["line"], 4);
    assert_eq!(lines[2]["name"], "tri");
    assert_eq!(lines[2]["margin"], 0.1);
    assert_eq!(lines[2]["certified"], true);
    assert!(r.stderr.contains(":2:"), "{}", r.stderr);
}

/// Robustness: 3,000 mutated problems (bytes flipped, dropped or inserted; numbers replaced by
/// extreme values) through `solve --lines` and `quality --lines` never panic, and every
/// non-blank line gets exactly one record.
#[test]
fn mutated_inputs_never_panic() {
    let base = r#"{"vertices": [[0,0],[2,0],[2,1],[1,1],[1,2],[0,2]], "lambda": "gyration", "fingers": [{"edge": 0, "at": 0.25}, {"edge": 1, "at": 0.5}, {"point": [0.4, 2]}], "fourth": {"edge": 5, "margin": 0.05}}"#;
    let wrench = r#"{"fingers": [{"alpha": 0.0, "tau": -0.2}, {"alpha": 4.9574, "tau": 0.5}, {"alpha": 2.7744, "tau": 1.0}], "fourth": {"alpha": 4.1123, "tau_range": [-2.4630, -0.1609]}}"#;
    let extremes = [
        "1e308",
        "-1e308",
        "5e-324",
        "-0.0",
        "0",
        "1e16",
        "-1",
        "3",
        "99999999999999999999",
    ];
    // `quality` reads the same problems with the fourth contact placed (the same mutations:
    // the same seed).
    let base_q = base.replace("\"margin\": 0.05", "\"at\": 0.5");
    let wrench_q = wrench.replace("\"tau_range\": [-2.4630, -0.1609]", "\"tau\": -1.5");
    let mutated = |base: &str, wrench: &str| {
        let mut rng = crate::rng::Rng::new(0x1234_5678_9abc_def0);
        let mut next = |n: usize| rng.below(n);
        let mut lines = Vec::new();
        for k in 0..3000 {
            let src = if k % 3 == 0 { wrench } else { base };
            let mut b: Vec<u8> = src.as_bytes().to_vec();
            match k % 4 {
                0 => {
                    let i = next(b.len());
                    b[i] = b" ,:[]{}\"0123456789.-eE"[next(22)];
                }
                1 => {
                    let i = next(b.len());
                    b.remove(i);
                }
                2 => {
                    let i = next(b.len());
                    b.insert(i, b"[]{},:0-.\"a"[next(11)]);
                }
                _ => {
                    // Replace one number by an extreme value.
                    let text = String::from_utf8(b.clone()).unwrap();
                    let starts: Vec<usize> = text
                        .char_indices()
                        .filter(|&(i, c)| {
                            (c.is_ascii_digit() || c == '-')
                                && (i == 0 || !text.as_bytes()[i - 1].is_ascii_digit())
                        })
                        .map(|(i, _)| i)
                        .collect();
                    let s = starts[next(starts.len())];
                    let e = s + text[s..]
                        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e'))
                        .unwrap_or(0);
                    b = format!(
                        "{}{}{}",
                        &text[..s],
                        extremes[next(extremes.len())],
                        &text[e..]
                    )
                    .into_bytes();
                }
            }
            let line = String::from_utf8_lossy(&b).replace('\n', " ");
            lines.push(line);
        }
        lines
    };
    let dir = tempfile::tempdir().unwrap();
    for cmd in ["solve", "quality"] {
        let lines = if cmd == "solve" {
            mutated(base, wrench)
        } else {
            mutated(&base_q, &wrench_q)
        };
        let f = dir.path().join(format!("mutated-{cmd}.jsonl"));
        std::fs::write(&f, lines.join("\n") + "\n").unwrap();
        let expected = lines.iter().filter(|l| !l.trim().is_empty()).count();
        let r = run(grasp4().args([cmd, "--lines", f.to_str().unwrap(), "--jobs", "2"]));
        assert!(matches!(r.code, Some(0..=2)), "{cmd}: exit {:?}", r.code);
        assert!(!r.stderr.contains("panicked"), "{cmd}: {}", r.stderr);
        assert_eq!(
            r.stdout.lines().count(),
            expected,
            "{cmd}: one record per line"
        );
        for l in r.stdout.lines() {
            serde_json::from_str::<serde_json::Value>(l).expect("every record is valid JSON");
        }
        let bad = r.stdout.lines().filter(|l| l.contains("\"error\"")).count();
        // `solve` finds optima; `quality` of the four given fingers is a valid record.
        let good = r
            .stdout
            .lines()
            .filter(|l| {
                l.contains("\"force_closure\":true")
                    || (cmd == "quality" && l.contains("\"quality\":"))
            })
            .count();
        assert!(
            bad > 300 && good > 300,
            "{cmd}: {bad} bad, {good} good records"
        );
    }
}

/// One pipeline: `solve --plot` draws the record it printed (one solve), so it works on
/// standard input too, and with `fourth.edge = "any"` the picture shows the edge of the record
/// (the library's one best-edge rule).
#[test]
fn solve_plot_draws_the_solved_record() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.svg");
    let b = dir.path().join("b.svg");
    let text = std::fs::read_to_string(root().join("polygons/square.toml")).unwrap();
    let r = run(grasp4()
        .args(["solve", "-", "--plot", a.to_str().unwrap()])
        .write_stdin(text.clone()));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let r = run(grasp4().args(["plot", "polygons/square.toml", "-o", b.to_str().unwrap()]));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert_eq!(
        std::fs::read_to_string(&a).unwrap(),
        std::fs::read_to_string(&b).unwrap()
    );
    // "any": the picture is the winning edge's, the same as the record's.
    let c = dir.path().join("c.svg");
    let d = dir.path().join("d.svg");
    let r = run(grasp4().args([
        "solve",
        "polygons/hexagon.json",
        "--fourth-edge",
        "any",
        "--plot",
        c.to_str().unwrap(),
    ]));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let edge = json(&r.stdout)["contact"]["edge"].as_u64().unwrap();
    // The same problem with that edge given explicitly draws the same picture.
    let v: Value = serde_json::from_str(
        &std::fs::read_to_string(root().join("polygons/hexagon.json")).unwrap(),
    )
    .unwrap();
    let mut v = v;
    v["fourth"]["edge"] = Value::from(edge);
    let f = dir.path().join("hexagon.json");
    std::fs::write(&f, serde_json::to_string(&v).unwrap()).unwrap();
    let mut cmd = assert_cmd::cargo::cargo_bin_cmd!("grasp4");
    let r =
        run(cmd
            .current_dir(dir.path())
            .args(["plot", "hexagon.json", "-o", d.to_str().unwrap()]));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert_eq!(
        std::fs::read_to_string(&c).unwrap(),
        std::fs::read_to_string(&d).unwrap()
    );
}

/// `solve --verify` proves every shipped example's optimum (interval bisection over the edge
/// range: `upper_bound ≤ q_lo + eps`), the record's Q lies in the proven enclosure, τ4 in the
/// edge range; without `--verify` the record has no `verified` (the goldens above).
#[test]
fn solve_verify_proves_every_example() {
    for p in examples() {
        let file = rel(&p);
        let r = run(grasp4().args(["solve", &file, "--verify"]));
        assert!(matches!(r.code, Some(0 | 1)), "{file}: {}", r.stderr);
        let v = json(&r.stdout);
        let ver = &v["verified"];
        assert_eq!(ver["verified"], true, "{file}: {ver}");
        let (lo, hi) = (f(&ver["q_enclosure"][0]), f(&ver["q_enclosure"][1]));
        let q = f(&v["quality"]);
        assert!(lo <= q && q <= hi, "{file}: {q} not in [{lo}, {hi}]");
        assert!(
            f(&ver["upper_bound"]) <= lo + f(&ver["eps"]),
            "{file}: {ver}"
        );
        if v["force_closure"] == true {
            assert_eq!(ver["tau_in_range"], true, "{file}");
        }
        let plain = run(grasp4().args(["solve", &file]));
        assert!(json(&plain.stdout).get("verified").is_none(), "{file}");
    }
}

/// Hostile input: a 10⁶-deep TOML array and JSON array are refused at once with a parser
/// message, exit 2, no stack overflow (the readers' recursion limits).
#[test]
fn deeply_nested_arrays_are_refused() {
    let depth = 1_000_000;
    let toml = format!("vertices = {}{}\n", "[".repeat(depth), "]".repeat(depth));
    let r = quality_text("deep.toml", &toml, &[]);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(
        r.stderr.contains("deep.toml") && r.stderr.contains("more than 80 levels deep"),
        "{}",
        r.stderr
    );
    let json_text = format!(
        "{{\"vertices\": {}{}}}\n",
        "[".repeat(depth),
        "]".repeat(depth)
    );
    let r = quality_text("deep.json", &json_text, &[]);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(
        r.stderr.contains("deep.json") && r.stderr.contains("line 1"),
        "{}",
        r.stderr
    );
    assert!(!r.stderr.contains("panicked") && !r.stderr.contains("overflow"));
}
