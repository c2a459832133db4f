//! Commands that fit together (issue 12): directories with unreadable entries, every command
//! on `polygons/`, `quality` of a solved record, `--fourth-edge any` on mixed streams, `plot`
//! taking what `solve` takes, value errors with their line, the boundary tolerance of `point`.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn bin() -> &'static Path {
    assert_cmd::cargo::cargo_bin!("grasp4")
}

/// `grasp4`, run from the package root.
fn grasp4() -> Command {
    let mut c = Command::new(bin());
    c.current_dir(root());
    c
}

struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn run(cmd: &mut Command) -> Run {
    let out = cmd.stdin(Stdio::null()).output().expect("grasp4 runs");
    Run {
        code: out.status.code(),
        stdout: String::from_utf8(out.stdout).expect("stdout is UTF-8"),
        stderr: String::from_utf8(out.stderr).expect("stderr is UTF-8"),
    }
}

/// Runs `cmd` with `input` on standard input.
fn run_with_stdin(cmd: &mut Command, input: &str) -> Run {
    use std::io::Write;
    let mut child = cmd
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("grasp4 starts");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    Run {
        code: out.status.code(),
        stdout: String::from_utf8(out.stdout).expect("stdout is UTF-8"),
        stderr: String::from_utf8(out.stderr).expect("stderr is UTF-8"),
    }
}

fn records(s: &str) -> Vec<Value> {
    s.lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("not JSON ({e}): {l}")))
        .collect()
}

const SQUARE: &str = "name = \"sq\"\nvertices = [[0, 0], [1, 0], [1, 1], [0, 1]]\n\
    [[fingers]]\nedge = 0\nat = 0.3\n[[fingers]]\nedge = 1\nat = 0.6\n\
    [[fingers]]\nedge = 2\nat = 0.5\n[fourth]\nedge = 3\n";

// ---------------------------------------------------------------------------------------------
// Directories with an unreadable entry
// ---------------------------------------------------------------------------------------------

/// A directory with a good `a.toml` and an unreadable subdirectory `locked/`: `a.toml` is
/// solved, and only `locked` gets an error record, naming it. As root, `chmod 000` does not
/// deny reading, so the command then runs as `nobody` (uid 65534), for whom it does.
#[test]
fn an_unreadable_subdirectory_does_not_lose_the_files_beside_it() {
    use std::os::unix::fs::{MetadataExt, PermissionsExt};
    use std::os::unix::process::CommandExt;
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("batch");
    std::fs::create_dir(&dir).unwrap();
    std::fs::write(dir.join("a.toml"), SQUARE).unwrap();
    let locked = dir.join("locked");
    std::fs::create_dir(&locked).unwrap();
    std::fs::write(locked.join("b.toml"), SQUARE).unwrap();
    let root_user = std::fs::metadata(dir.join("a.toml")).unwrap().uid() == 0;
    for p in [tmp.path(), dir.as_path()] {
        std::fs::set_permissions(p, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    std::fs::set_permissions(dir.join("a.toml"), std::fs::Permissions::from_mode(0o644)).unwrap();
    std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o000)).unwrap();
    let mut cmd = Command::new(bin());
    cmd.current_dir(tmp.path()).args(["solve", "batch"]);
    if root_user {
        cmd.uid(65534).gid(65534);
    }
    let r = run(&mut cmd);
    std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o755)).unwrap();
    if root_user && r.stderr.contains("Permission denied") && r.stdout.is_empty() {
        // `nobody` could not even run the binary (a private target directory): nothing to
        // learn here; say so rather than pass silently.
        eprintln!("skipped: cannot run grasp4 as nobody: {}", r.stderr);
        return;
    }
    let recs = records(&r.stdout);
    assert_eq!(
        recs.len(),
        2,
        "a record for a.toml and one for locked: {}",
        r.stdout
    );
    assert_eq!(recs[0]["file"], "batch/a.toml", "{}", r.stdout);
    assert_eq!(
        recs[0]["force_closure"], true,
        "a.toml is solved: {}",
        r.stdout
    );
    assert_eq!(recs[1]["file"], "batch/locked", "{}", r.stdout);
    let err = recs[1]["error"].as_str().unwrap_or_default();
    assert!(err.contains("cannot read directory"), "{}", r.stdout);
    assert_eq!(r.code, Some(2), "a bad entry makes the batch exit 2");
}

// ---------------------------------------------------------------------------------------------
// --fourth-edge -1
// ---------------------------------------------------------------------------------------------

/// A negative `--fourth-edge` says how edges are numbered, not "use '-- -1'" (which would make
/// -1 a file name).
#[test]
fn a_negative_fourth_edge_says_edges_are_numbered_from_zero() {
    for arg in ["--fourth-edge=-1", "--fourth-edge"] {
        let mut c = grasp4();
        c.args(["solve", "polygons/square.toml", arg]);
        if arg == "--fourth-edge" {
            c.arg("-1");
        }
        let r = run(&mut c);
        assert_eq!(r.code, Some(2), "{}", r.stderr);
        assert!(!r.stderr.contains("'-- -1'"), "{}", r.stderr);
        assert!(
            r.stderr.contains("numbered from 0") && r.stderr.contains("-1 is not an edge"),
            "{}",
            r.stderr
        );
    }
}

// ---------------------------------------------------------------------------------------------
// --fourth-edge any on a stream that mixes wrench-mode problems
// ---------------------------------------------------------------------------------------------

/// The problem file `path` as one JSON line.
fn json_line(path: &str) -> String {
    let text = std::fs::read_to_string(root().join(path)).unwrap();
    let v: Value = if path.ends_with(".json") {
        serde_json::from_str(&text).unwrap()
    } else {
        serde_json::to_value(toml::from_str::<toml::Value>(&text).unwrap()).unwrap()
    };
    serde_json::to_string(&v).unwrap()
}

/// Wrench-mode lines are solved as they are (their fourth finger is given), the record says
/// the option did not apply, and the polygon lines get the best edge.
#[test]
fn fourth_edge_any_on_mixed_lines_solves_the_wrench_lines_as_given() {
    let lines = [
        "polygons/square.toml",
        "paper/paper-case1.toml",
        "polygons/l-bracket.toml",
        "paper/paper-case3.toml",
    ];
    let input: String = lines.iter().map(|p| json_line(p) + "\n").collect();
    let r = run_with_stdin(
        grasp4().args(["solve", "--lines", "-", "--fourth-edge", "any"]),
        &input,
    );
    assert_eq!(r.code, Some(0), "{}\n{}", r.stdout, r.stderr);
    let recs = records(&r.stdout);
    assert_eq!(recs.len(), 4);
    for (rec, path) in recs.iter().zip(lines) {
        assert!(rec.get("error").is_none(), "{path}: {rec}");
        let wrench = path.starts_with("paper/");
        assert_eq!(rec["mode"], if wrench { "wrench" } else { "polygon" });
        assert_eq!(
            rec.get("fourth_edge_option").is_some(),
            wrench,
            "{path}: {rec}"
        );
        assert_eq!(rec.get("ranking").is_some(), !wrench, "{path}: {rec}");
        if wrench {
            // The same record as without the option.
            let plain = run(grasp4().args(["solve", path]));
            let want: Value = serde_json::from_str(&plain.stdout).unwrap();
            assert_eq!(rec["quality"], want["quality"], "{path}");
            assert_eq!(rec["tau"], want["tau"], "{path}");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// How close a `point` must be to the boundary
// ---------------------------------------------------------------------------------------------

/// The documented rule (README, "Problem files"): within 1e-9 × the bounding-box diagonal a
/// point is on the edge, farther it is not — and the same part at any scale behaves the same.
#[test]
fn the_boundary_tolerance_of_a_point_is_relative_to_the_part() {
    use grasp4::geometry::polygon::Polygon;
    let diag = std::f64::consts::SQRT_2;
    for k in -6..=6 {
        let s = 10f64.powi(k);
        let sq = Polygon::new(vec![[0.0, 0.0], [s, 0.0], [s, s], [0.0, s]]).unwrap();
        // Offsets as fractions of the side: 1e-9 (below 1e-9·√2: on the edge), 2e-9 (above),
        // 1e-6 (the issue's example: off), both sides of the edge.
        for (off, on) in [(0.5e-9, true), (1e-9, true), (2e-9, false), (1e-6, false)] {
            for sign in [-1.0, 1.0] {
                let p = [0.3 * s, sign * off * s];
                let r = sq.locate(p, None);
                assert_eq!(
                    r.is_ok(),
                    on,
                    "scale {s}, offset {off}·side ({sign}): {r:?}"
                );
                let r = sq.locate(p, Some(0));
                assert_eq!(
                    r.is_ok(),
                    on,
                    "scale {s}, offset {off}·side on edge 0: {r:?}"
                );
                if let Ok((e, at)) = r {
                    assert_eq!(e, 0);
                    assert!((at - 0.3).abs() <= 1e-12, "scale {s}: at {at}");
                }
            }
        }
        // The threshold itself is 1e-9 × the diagonal, at every scale.
        let tol = 1e-9 * diag;
        assert!(sq.locate([0.3 * s, -0.99 * tol * s], Some(0)).is_ok());
        assert!(sq.locate([0.3 * s, -1.01 * tol * s], Some(0)).is_err());
    }
}

/// On the command line: the unit square rejects a point 1e-6 off and the square of side 1000
/// rejects 1e-3 (the same relative offset), and both accept 1e-10 relative; the message gives
/// the rule.
#[test]
fn a_point_off_the_boundary_is_judged_the_same_at_every_scale() {
    for s in [1.0, 1000.0, 1e-3] {
        for (off, ok) in [(1e-6, false), (1e-10, true)] {
            let text = format!(
                "vertices = [[0, 0], [{s}, 0], [{s}, {s}], [0, {s}]]\n\
                 [[fingers]]\npoint = [{}, {}]\n[[fingers]]\nedge = 1\nat = 0.6\n\
                 [[fingers]]\nedge = 2\nat = 0.5\n[fourth]\nedge = 3\n",
                0.3 * s,
                -off * s
            );
            let r = run_with_stdin(grasp4().args(["solve", "-"]), &text);
            if ok {
                assert_eq!(r.code, Some(0), "scale {s}, offset {off}: {}", r.stderr);
                let v: Value = serde_json::from_str(&r.stdout).unwrap();
                assert!((v["fingers"][0]["at"].as_f64().unwrap() - 0.3).abs() < 1e-9);
                assert!((v["quality"].as_f64().unwrap() - 0.2115213892).abs() < 1e-9);
            } else {
                assert_eq!(r.code, Some(2), "scale {s}, offset {off}");
                assert!(
                    r.stderr.contains("not on the polygon boundary")
                        && r.stderr.contains("1e-9 × the diagonal"),
                    "{}",
                    r.stderr
                );
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// `quality` of a solved grasp
// ---------------------------------------------------------------------------------------------

fn shipped_examples() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = ["polygons", "paper"]
        .iter()
        .flat_map(|d| std::fs::read_dir(root().join(d)).unwrap())
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml" || e == "json"))
        .collect();
    v.sort();
    v
}

fn q_of(v: &Value) -> f64 {
    v["quality"]
        .as_f64()
        .unwrap_or_else(|| panic!("no quality: {v}"))
}

/// `grasp4 solve x | grasp4 quality -` for every shipped example: the same Q, re-evaluated
/// from the contacts (torques recomputed from the points in polygon mode); a record without
/// force closure is an error that says so.
#[test]
fn solve_piped_into_quality_gives_the_same_q_for_every_example() {
    let mut compared = 0;
    for p in shipped_examples() {
        let file = p
            .strip_prefix(root())
            .unwrap()
            .to_str()
            .unwrap()
            .to_string();
        let solved = run(grasp4().args(["solve", &file]));
        let rec: Value = serde_json::from_str(&solved.stdout).unwrap();
        let q = run_with_stdin(grasp4().args(["quality", "-"]), &solved.stdout);
        if rec["force_closure"] == true {
            assert_eq!(q.code, Some(0), "{file}: {}", q.stderr);
            let v: Value = serde_json::from_str(&q.stdout).unwrap();
            assert_eq!(v["from"], "solve", "{file}");
            assert_eq!(v["mode"], rec["mode"], "{file}");
            assert_eq!(v["fingers"].as_array().unwrap().len(), 4, "{file}");
            let (a, b) = (q_of(&rec), q_of(&v));
            assert!(
                (a - b).abs() <= 1e-12 * (1.0 + a),
                "{file}: solve Q {a}, quality Q {b}"
            );
            compared += 1;
        } else {
            assert_eq!(q.code, Some(2), "{file}");
            assert!(
                q.stderr.contains("no force-closure grasp"),
                "{file}: {}",
                q.stderr
            );
        }
    }
    assert!(compared >= 8, "{compared} examples compared");
}

/// `grasp4 synth polygons/ | grasp4 quality --lines -`: every synthesised grasp re-evaluated
/// to its Q; and `solve --fourth-edge any` records (the winning edge) too.
#[test]
fn synth_and_any_edge_records_piped_into_quality_give_the_same_q() {
    for args in [
        vec!["synth", "polygons"],
        vec!["solve", "polygons", "--fourth-edge", "any"],
    ] {
        let s = run(grasp4().args(&args));
        assert_eq!(s.code, Some(0), "{args:?}: {}", s.stderr);
        let recs = records(&s.stdout);
        let q = run_with_stdin(grasp4().args(["quality", "--lines", "-"]), &s.stdout);
        assert_eq!(q.code, Some(0), "{args:?}: {}", q.stderr);
        let qs = records(&q.stdout);
        assert_eq!(qs.len(), recs.len());
        assert!(recs.len() >= 7);
        for (r, v) in recs.iter().zip(&qs) {
            assert_eq!(v["from"], args[0]);
            let (a, b) = (q_of(r), q_of(v));
            assert!(
                (a - b).abs() <= 1e-12 * (1.0 + a),
                "{args:?} {}: Q {a}, re-evaluated {b}",
                r["file"]
            );
        }
    }
}

/// A record's torques are recomputed, not copied: a record whose fourth point is moved gives
/// another Q; an error record and a record of something else are errors.
#[test]
fn quality_of_a_record_uses_its_contacts() {
    let solved = run(grasp4().args(["solve", "polygons/square.toml"]));
    let mut rec: Value = serde_json::from_str(&solved.stdout).unwrap();
    rec["fingers"][3]["point"] = serde_json::json!([0.0, 0.5]);
    let q = run_with_stdin(grasp4().args(["quality", "-"]), &rec.to_string());
    assert_eq!(q.code, Some(0), "{}", q.stderr);
    let v: Value = serde_json::from_str(&q.stdout).unwrap();
    // The square-four grasp (fourth finger at the middle of edge 3), evaluated from its file.
    let direct = run(grasp4().args(["quality", "grasps/square-four.toml", "--precision", "12"]));
    let want: Value = serde_json::from_str(&direct.stdout).unwrap();
    // square-four uses the default λ too, so Q agrees.
    assert!((q_of(&v) - q_of(&want)).abs() < 1e-9, "{v}\n{want}");
    assert!(
        (q_of(&v) - q_of(&rec)).abs() > 1e-3,
        "the moved point changes Q"
    );
    for (text, needle) in [
        (
            r#"{"file":"x.toml","error":"invalid problem: vertices: missing"}"#,
            "error record",
        ),
        (r#"{"file":"x.toml","name":"x"}"#, "expected a record"),
    ] {
        let q = run_with_stdin(grasp4().args(["quality", "-"]), text);
        assert_eq!(q.code, Some(2));
        assert!(q.stderr.contains(needle), "{}", q.stderr);
    }
}

// ---------------------------------------------------------------------------------------------
// Value errors: their line and column, fingers numbered from 1
// ---------------------------------------------------------------------------------------------

/// The 1-based line and column of the first `needle` in `text`.
fn position_of(text: &str, needle: &str) -> (usize, usize) {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle:?} not in {text}"));
    let line = text[..at].matches('\n').count() + 1;
    let start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    (line, text[start..at].chars().count() + 1)
}

/// A value the parser accepts but the problem does not (a fraction outside [0, 1], a point off
/// the boundary, an edge that does not exist) gives the line and column of that value, in TOML
/// and JSON, in files and in `--lines`; fingers are numbered from 1 as in the records.
#[test]
fn value_errors_give_the_line_and_column_of_the_value() {
    let toml = "name = \"sq\"\nvertices = [[0, 0], [1, 0], [1, 1], [0, 1]]\n\n\
                [[fingers]]\nedge = 0\nat = 0.3\n\n[[fingers]]\nedge = 1\nat = 1.25\n\n\
                [[fingers]]\nedge = 2\nat = 0.5\n\n[fourth]\nedge = 3\n";
    let json = r#"{"vertices": [[0, 0], [1, 0], [1, 1], [0, 1]],
 "fingers": [{"edge": 0, "at": 0.3},
   {"edge": 1, "at": 0.6}, {"point": [0.5, 1.25]}],
 "fourth": {"edge": 9}}"#;
    let cases: [(&str, String, &str, &str); 4] = [
        ("p.toml", toml.to_string(), "fingers[2].at", "1.25"),
        (
            "p.json",
            json.to_string(),
            "fingers[3].point",
            "[0.5, 1.25]",
        ),
        (
            "q.toml",
            toml.replace("at = 1.25", "at = 0.6")
                .replace("edge = 3", "edge = 7"),
            "fourth.edge",
            "7\n",
        ),
        (
            "r.json",
            json.replace("[0.5, 1.25]", "[0.5, 1.0]"),
            "fourth.edge",
            "9}",
        ),
    ];
    for (name, text, field, value) in &cases {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join(name), text).unwrap();
        let mut c = Command::new(bin());
        c.current_dir(dir.path()).args(["solve", name]);
        let r = run(&mut c);
        assert_eq!(r.code, Some(2), "{name}: {}", r.stderr);
        let (l, col) = position_of(text, value);
        assert!(
            r.stderr.contains(&format!("{field}:"))
                && r.stderr.contains(&format!("(line {l}, column {col})")),
            "{name}: want {field} at {l}:{col}: {}",
            r.stderr
        );
    }
    // --lines: the line of the JSON Lines file, the column on it.
    let one = json.replace('\n', " ");
    let good = json_line("polygons/square.toml");
    let input = format!("{good}\n\n{one}\n");
    let r = run_with_stdin(grasp4().args(["solve", "--lines", "-"]), &input);
    let (_, col) = position_of(&one, "[0.5, 1.25]");
    let recs = records(&r.stdout);
    assert_eq!(recs.len(), 2);
    let err = recs[1]["error"].as_str().unwrap();
    assert!(
        err.contains("fingers[3].point") && err.contains(&format!("(line 3, column {col})")),
        "{err}"
    );
    // `quality` and `synth` too.
    let grasp = toml.replace("edge = 3\n", "edge = 3\nat = 0.5\n");
    let r = run_with_stdin(grasp4().args(["quality", "-"]), &grasp);
    assert!(
        r.stderr.contains("fingers[2].at") && r.stderr.contains("(line 10, column 6)"),
        "{}",
        r.stderr
    );
    let r = run_with_stdin(
        grasp4().args(["synth", "-"]),
        "vertices = [[0, 0], [1, 0], [1, 1], [0, 1]]\n[synth]\nmargin = -1.0\n",
    );
    assert!(
        r.stderr.contains("synth.margin") && r.stderr.contains("(line 3, column 10)"),
        "{}",
        r.stderr
    );
}

// ---------------------------------------------------------------------------------------------
// `plot` takes what `solve` takes
// ---------------------------------------------------------------------------------------------

/// `plot DIR -o OUT/`: one picture per input, each the same bytes as `plot FILE -o x.svg`; the
/// exit code is the worst (u-channel has no force closure: 1); a bad input among them is
/// reported and the others are drawn.
#[test]
fn plot_draws_one_picture_per_input_of_a_directory() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("pictures");
    let r = run(grasp4().args(["plot", "polygons", "paper", "-o", out.to_str().unwrap()]));
    assert_eq!(r.code, Some(1), "{}", r.stderr);
    let inputs = shipped_examples();
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    let mut want: Vec<String> = inputs
        .iter()
        .map(|p| format!("{}.svg", p.file_stem().unwrap().to_str().unwrap()))
        .collect();
    want.sort();
    assert_eq!(names, want);
    for p in &inputs {
        let one = tmp.path().join("one.svg");
        let file = p.strip_prefix(root()).unwrap().to_str().unwrap();
        let r = run(grasp4().args(["plot", file, "-o", one.to_str().unwrap()]));
        assert!(matches!(r.code, Some(0 | 1)), "{file}: {}", r.stderr);
        let stem = p.file_stem().unwrap().to_str().unwrap();
        assert_eq!(
            std::fs::read(&one).unwrap(),
            std::fs::read(out.join(format!("{stem}.svg"))).unwrap(),
            "{file}"
        );
    }
    // A bad input among good ones: exit 2, the good one still drawn.
    let dir = tmp.path().join("mixed");
    std::fs::create_dir(&dir).unwrap();
    std::fs::write(dir.join("a.toml"), SQUARE).unwrap();
    std::fs::write(dir.join("b.toml"), "vertices = 1\n").unwrap();
    let pics = tmp.path().join("mixed-pictures");
    let r = run(grasp4().args([
        "plot",
        dir.to_str().unwrap(),
        "-o",
        pics.to_str().unwrap(),
        "--format",
        "png",
    ]));
    assert_eq!(r.code, Some(2));
    assert!(r.stderr.contains("b.toml"), "{}", r.stderr);
    assert!(
        std::fs::read(pics.join("a.png"))
            .unwrap()
            .starts_with(b"\x89PNG")
    );
    assert!(!pics.join("b.png").exists());
}

/// `plot --fourth-edge any` draws the winning edge, as `solve --fourth-edge any --plot` does;
/// `--fourth-edge N` replaces the file's edge.
#[test]
fn plot_takes_fourth_edge_like_solve() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a.svg"), tmp.path().join("b.svg"));
    for edge in ["any", "2"] {
        let r = run(grasp4().args([
            "plot",
            "polygons/l-bracket.toml",
            "--fourth-edge",
            edge,
            "-o",
            a.to_str().unwrap(),
        ]));
        assert!(matches!(r.code, Some(0 | 1)), "{edge}: {}", r.stderr);
        let s = run(grasp4().args([
            "solve",
            "polygons/l-bracket.toml",
            "--fourth-edge",
            edge,
            "--plot",
            b.to_str().unwrap(),
        ]));
        assert_eq!(r.code, s.code, "{edge}");
        assert_eq!(
            std::fs::read(&a).unwrap(),
            std::fs::read(&b).unwrap(),
            "{edge}"
        );
    }
    let plain = run(grasp4().args(["plot", "polygons/l-bracket.toml", "-o", b.to_str().unwrap()]));
    assert!(matches!(plain.code, Some(0 | 1)));
    assert_ne!(
        std::fs::read(&a).unwrap(),
        std::fs::read(&b).unwrap(),
        "edge 2 is not the file's edge"
    );
}

/// Every command runs on the shipped folders as a whole: `solve`, `solve --fourth-edge any`,
/// `synth` and `plot` on `polygons/`, `solve` and `plot` on `paper/`, `quality` on `grasps/`
/// — no error record (exit 0, or 1 for the example without force closure).
#[test]
fn every_command_runs_on_the_shipped_folders() {
    let tmp = tempfile::tempdir().unwrap();
    let pics = tmp.path().join("p");
    let pics = pics.to_str().unwrap();
    for args in [
        vec!["solve", "polygons"],
        vec!["solve", "polygons", "--fourth-edge", "any"],
        vec!["synth", "polygons"],
        vec!["solve", "paper"],
        vec!["quality", "grasps"],
        vec!["plot", "polygons", "paper", "-o", pics],
    ] {
        let r = run(grasp4().args(&args));
        assert!(matches!(r.code, Some(0 | 1)), "{args:?}: {}", r.stderr);
        assert!(!r.stdout.contains("\"error\""), "{args:?}: {}", r.stdout);
        assert!(r.stderr.is_empty(), "{args:?}: {}", r.stderr);
    }
}
