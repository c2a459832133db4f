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
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join("polygons"))
        .unwrap()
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
    assert_bad("nan-at.toml", &text, &["fingers[0].at", "finite", "NaN"]);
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
    assert_bad("nan-point.toml", &text, &["fingers[2].point", "finite"]);
}

#[test]
fn bad_nan_wrench_alpha() {
    let text = wrench("", &["alpha = nan\ntau = -0.2", W1, W2], W4);
    assert_bad(
        "nan-alpha.toml",
        &text,
        &["fingers[0].alpha", "finite", "NaN"],
    );
}

#[test]
fn bad_inf_wrench_tau() {
    let text = wrench("", &[W0, "alpha = 4.9574\ntau = inf", W2], W4);
    assert_bad("inf-tau.toml", &text, &["fingers[1].tau", "finite", "inf"]);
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
        &["fingers[0].edge", "edge 7 does not exist", "4 edges"],
    );
}

#[test]
fn bad_finger_edge_out_of_range_with_point() {
    let text = square("", &[F0, F1, "edge = 4\npoint = [0.5, 1]"], "edge = 3");
    assert_bad("point-edge.toml", &text, &["fingers[2].edge", "edge 4"]);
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
    assert_bad("at-high.toml", &text, &["fingers[1].at", "[0, 1]", "1.5"]);
}

#[test]
fn bad_at_below_zero() {
    let text = square("", &["edge = 0\nat = -0.1", F1, F2], "edge = 3");
    assert_bad("at-low.toml", &text, &["fingers[0].at", "[0, 1]", "-0.1"]);
}

#[test]
fn bad_point_off_boundary() {
    let text = square("", &[F0, F1, "point = [0.5, 0.5]"], "edge = 3");
    assert_bad(
        "point-off.toml",
        &text,
        &["fingers[2].point", "not on the polygon boundary"],
    );
}

#[test]
fn bad_point_not_on_given_edge() {
    let text = square("", &[F0, F1, "edge = 0\npoint = [0.5, 1]"], "edge = 3");
    assert_bad(
        "point-edge0.toml",
        &text,
        &["fingers[2].point", "not on edge 0"],
    );
}

#[test]
fn bad_point_at_vertex_without_edge() {
    let text = square("", &[F0, F1, "point = [1, 1]"], "edge = 3");
    assert_bad(
        "point-vertex.toml",
        &text,
        &[
            "fingers[2].point",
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
    assert_bad("mix-alpha.toml", &text, &["fingers[0]", "wrench mode"]);
}

#[test]
fn bad_tau_on_a_polygon_finger() {
    let text = square("", &[F0, F1, "edge = 2\nat = 0.5\ntau = 0.1"], "edge = 3");
    assert_bad("mix-tau.toml", &text, &["fingers[2]", "wrench mode"]);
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
    assert_bad("mix-edge.toml", &text, &["fingers[1]", "polygon mode"]);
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
fn bad_fourth_edge_any_not_supported() {
    let text = square("", &[F0, F1, F2], "edge = \"any\"");
    assert_bad("any.toml", &text, &["fourth.edge", "\"any\""]);
}

#[test]
fn bad_finger_without_contact() {
    let text = square("", &[F0, F1, "edge = 2"], "edge = 3");
    assert_bad("no-contact.toml", &text, &["fingers[2]", "missing contact"]);
}

#[test]
fn bad_at_without_edge() {
    let text = square("", &["at = 0.3", F1, F2], "edge = 3");
    assert_bad(
        "at-no-edge.toml",
        &text,
        &["fingers[0]", "`at` needs `edge`"],
    );
}

#[test]
fn bad_at_and_point() {
    let text = square(
        "",
        &["edge = 0\nat = 0.3\npoint = [0.3, 0]", F1, F2],
        "edge = 3",
    );
    assert_bad("at-point.toml", &text, &["fingers[0]", "not both"]);
}

#[test]
fn bad_wrench_finger_missing_tau() {
    let text = wrench("", &["alpha = 0.0", W1, W2], W4);
    assert_bad("no-tau.toml", &text, &["fingers[0].tau", "missing"]);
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
    check_bad(&r, "polygons/does-not-exist.toml", &["cannot read file"]);
}

#[test]
fn bad_unknown_extension() {
    let text = square("", &[F0, F1, F2], "edge = 3");
    assert_bad(
        "problem.txt",
        &text,
        &["unknown input format", ".toml or .json"],
    );
}

#[test]
fn bad_no_extension() {
    let text = square("", &[F0, F1, F2], "edge = 3");
    assert_bad("problem", &text, &["unknown input format"]);
}

#[test]
fn bad_directory_instead_of_file() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("dir.toml")).unwrap();
    let mut c = assert_cmd::cargo::cargo_bin_cmd!("grasp4");
    c.current_dir(dir.path()).args(["solve", "dir.toml"]);
    check_bad(&run(&mut c), "dir.toml", &["cannot read file"]);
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
    let text = std::fs::read_to_string(root().join("polygons/paper-case3.toml")).unwrap();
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
fn stdin_json_without_flag_is_a_toml_error() {
    let text = std::fs::read_to_string(root().join("polygons/hexagon.json")).unwrap();
    let r = run(grasp4().args(["solve", "-"]).write_stdin(text));
    check_bad(&r, "-", &["TOML parse error", "line 1"]);
}

#[test]
fn stdin_bad_input_names_stdin() {
    let r = run(grasp4()
        .args(["solve", "--input-format", "json", "-"])
        .write_stdin("{\"fingers\": 3}"));
    check_bad(&r, "-", &["line 1, column", "invalid type"]);
}

#[test]
fn input_format_flag_does_not_override_file_extension() {
    let r = run(grasp4().args(["solve", "--input-format", "json", "polygons/square.toml"]));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
}

// ---------------------------------------------------------------------------------------------
// Several files
// ---------------------------------------------------------------------------------------------

#[test]
fn several_files_json_lines_in_input_order() {
    let files = [
        "polygons/square.toml",
        "polygons/paper-case3.toml",
        "polygons/hexagon.json",
        "polygons/paper-case1.toml",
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
        "polygons/paper-case1.toml",
    ]));
    assert_eq!(r.code, Some(2), "worst of 0, 2, 1, 0");
    let files: Vec<Value> = r.stdout.lines().map(|l| json(l)["file"].clone()).collect();
    assert_eq!(
        files,
        [
            "polygons/square.toml",
            "polygons/u-channel-slot-no-closure.toml",
            "polygons/paper-case1.toml"
        ]
    );
    assert!(
        r.stderr.starts_with(&format!("grasp4: {bad}: ")),
        "{}",
        r.stderr
    );
    assert!(r.stderr.contains("fourth.edge"), "{}", r.stderr);
    assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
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
        "polygons/paper-case1.toml",
        "nope.json",
        "polygons/paper-case3.toml",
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
    let (_, v) = solve_json("polygons/paper-case1.toml");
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
    let a = json(&solve_text("m0.toml", &square("", &[F0, F1, F2], "edge = 3"), &[]).stdout);
    let b = json(
        &solve_text(
            "m1.toml",
            &square("", &[F0, F1, F2], "edge = 3\nmargin = 0.1"),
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
    let (code, v) = solve_json("polygons/paper-case1.toml");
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
    let (code, v) = solve_json("polygons/paper-case3.toml");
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
    for (file, case) in [
        ("polygons/paper-case1.toml", 1),
        ("polygons/paper-case3.toml", 3),
    ] {
        let r = run(grasp4().args(["solve", file, "--format", "table"]));
        assert_eq!(r.code, Some(0), "{}", r.stderr);
        for needle in ["Procedure", &format!("Case {case}"), "Solution"] {
            assert!(r.stdout.contains(needle), "{file}: {needle}:\n{}", r.stdout);
        }
        assert!(r.stdout.trim_start().starts_with("grasp4 solve:"));
    }
    let r = run(grasp4().args(["solve", "polygons/paper-case3.toml", "--format", "table"]));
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
        "polygons/paper-case1.toml",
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
    // Without the flag there are more digits.
    let r = run(grasp4().args(["solve", "polygons/paper-case3.toml"]));
    assert!(max_decimals(&r.stdout) > 4);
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
    let r = run(grasp4().args(["solve", "polygons/paper-case3.toml", "--precision", "0"]));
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
        let r = run(grasp4().args([
            "solve",
            &format!("polygons/{stem}.toml"),
            "--format",
            "table",
        ]));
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
            .or_else(|| name.strip_suffix(".json"))
            .unwrap_or_else(|| panic!("unexpected file tests/golden/{name}"));
        assert!(
            stems.iter().any(|s| s == stem),
            "tests/golden/{name} has no polygons/{stem}.*"
        );
    }
}
