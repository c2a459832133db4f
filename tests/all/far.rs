//! Issue 20: an answer does not depend on where the part lies, and the library's obvious call
//! is the command line's answer.
//!
//! A part translated by an offset whose sum with every coordinate is exact (checked here with
//! an error-free two-sum) is the same problem; Q, the case, `at` and every τ must agree to
//! 1e-12 at offsets from 1e-3 to 1e15, for `solve`, `solve --fourth-edge any`, `quality` (of a
//! problem file and of a piped `solve` / `synth` record) and `synth`, on every shipped example
//! (made exact for the offset: scaled by a power of two, put on a grid of a power of two,
//! contacts given by `point` turned into `edge`/`at`) and on seeded random star polygons
//! through the library.

use crate::rng::Rng;
use grasp4::synth::{SynthOptions, SynthProblem, synthesize};
use grasp4::{
    ContactSpec, FingerSize, Lambda, Polygon, PolygonProblem, Wrench, prepare, prepare_edges,
    quality, solve_edges,
};
use serde_json::{Value, json};
use std::path::Path;
use std::process::{Command, Stdio};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Runs `grasp4 ARGS FILE` on `problem` (written to a temporary JSON file); the JSON records.
fn grasp4(args: &[&str], problem: &Value) -> Vec<Value> {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("p.json");
    std::fs::write(&path, problem.to_string()).expect("write");
    let out = Command::new(assert_cmd::cargo::cargo_bin!("grasp4"))
        .current_dir(root())
        .args(args)
        .arg(&path)
        .stdin(Stdio::null())
        .output()
        .expect("grasp4 runs");
    records(&out.stdout, &out.stderr)
}

/// Runs `grasp4 ARGS -` with `input` on standard input.
fn grasp4_stdin(args: &[&str], input: &str) -> Vec<Value> {
    use std::io::Write;
    let mut child = Command::new(assert_cmd::cargo::cargo_bin!("grasp4"))
        .current_dir(root())
        .args(args)
        .arg("-")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("grasp4 runs");
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(input.as_bytes())
        .expect("write stdin");
    let out = child.wait_with_output().expect("grasp4 ends");
    records(&out.stdout, &out.stderr)
}

fn records(stdout: &[u8], stderr: &[u8]) -> Vec<Value> {
    let text = String::from_utf8_lossy(stdout);
    let recs: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).expect("a JSON record"))
        .collect();
    assert!(
        !recs.is_empty(),
        "no record; stderr: {}",
        String::from_utf8_lossy(stderr)
    );
    recs
}

/// `a + b` is exact (Knuth's two-sum error is 0).
fn exact_sum(a: f64, b: f64) -> bool {
    let s = a + b;
    let bb = s - a;
    (a - (s - bb)) + (b - bb) == 0.0 && s.is_finite()
}

fn pow2_ceil(x: f64) -> f64 {
    2f64.powi(x.log2().ceil() as i32)
}

/// The offsets: 10^k for k = −3 … 15, each rounded to 8 significant bits (so that its sum with
/// a coordinate on a grid of a power of two can be exact), along (1, −1/2).
fn offsets() -> Vec<[f64; 2]> {
    (-3..=15)
        .map(|k| {
            let d = 10f64.powi(k);
            let q = 2f64.powi(d.log2().floor() as i32 - 8);
            let d = (d / q).round() * q;
            [d, -0.5 * d]
        })
        .collect()
}

/// The shipped polygon-mode examples, as JSON problem values.
fn shipped() -> Vec<(String, Value)> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(root().join("polygons")).expect("polygons/") {
        let path = entry.expect("entry").path();
        let text = std::fs::read_to_string(&path).expect("read");
        let v: Value = match path.extension().and_then(|e| e.to_str()) {
            Some("toml") => {
                let t: toml::Value = toml::from_str(&text).expect("TOML");
                serde_json::to_value(t).expect("as JSON")
            }
            Some("json") => serde_json::from_str(&text).expect("JSON"),
            _ => continue,
        };
        out.push((path.display().to_string(), v));
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    assert!(out.len() >= 6, "{} examples", out.len());
    out
}

fn pair(v: &Value) -> [f64; 2] {
    [v[0].as_f64().expect("x"), v[1].as_f64().expect("y")]
}

fn vertices(v: &Value) -> Vec<[f64; 2]> {
    v["vertices"]
        .as_array()
        .expect("vertices")
        .iter()
        .map(pair)
        .collect()
}

/// `example` made exactly translatable by `d`: contacts given by `point` become `edge`/`at`
/// (located on the example as given), then the part is scaled by a power of two and its
/// coordinates (and `center`) rounded to a grid of a power of two on which `coordinate + d` is
/// exact; an explicit λ is scaled too. Returns the problem and the grid.
fn exact_for(example: &Value, d: [f64; 2]) -> Value {
    let mut p = example.clone();
    let poly = Polygon::new(vertices(example)).expect("a valid example");
    let contacts: Vec<&mut Value> = p["fingers"]
        .as_array_mut()
        .expect("fingers")
        .iter_mut()
        .collect();
    for f in contacts {
        if let Some(pt) = f.get("point").map(pair) {
            let edge = f.get("edge").and_then(Value::as_u64).map(|e| e as usize);
            let (e, at) = poly.locate(pt, edge).expect("on the boundary");
            *f = json!({"edge": e, "at": at});
        }
    }
    let r0 = vertices(example)
        .iter()
        .fold(0.0f64, |m, v| m.max(v[0].abs()).max(v[1].abs()));
    let dm = d[0].abs().max(d[1].abs());
    let mut g = pow2_ceil((dm + 16.0) / 2f64.powi(52));
    let s = loop {
        let s = pow2_ceil(((1u64 << 24) as f64 * g).max(4.0) / r0);
        if dm + 2.0 * s * r0 < 2f64.powi(52) * g {
            break s;
        }
        g *= 2.0;
    };
    let q = |x: f64| (x * s / g).round() * g;
    let vs: Vec<Value> = vertices(example)
        .iter()
        .map(|v| json!([q(v[0]), q(v[1])]))
        .collect();
    p["vertices"] = Value::Array(vs);
    if let Some(c) = example.get("center") {
        let c = pair(c);
        p["center"] = json!([q(c[0]), q(c[1])]);
    }
    if let Some(l) = example.get("lambda").and_then(Value::as_f64) {
        p["lambda"] = json!(l * s);
    }
    if let Some(m) = example.get("margin").and_then(Value::as_f64) {
        p["margin"] = json!(m * s);
    }
    if let Some(m) = example["fourth"].get("margin").and_then(Value::as_f64) {
        p["fourth"]["margin"] = json!(m * s);
    }
    p
}

/// `p` translated by `d`, after checking that every translated coordinate is exact.
fn translated(p: &Value, d: [f64; 2]) -> Value {
    let mut t = p.clone();
    let shift = |v: [f64; 2]| {
        assert!(
            exact_sum(v[0], d[0]) && exact_sum(v[1], d[1]),
            "{v:?} + {d:?} is not exact"
        );
        json!([v[0] + d[0], v[1] + d[1]])
    };
    t["vertices"] = Value::Array(vertices(p).into_iter().map(shift).collect());
    if let Some(c) = p.get("center") {
        t["center"] = shift(pair(c));
    }
    t
}

fn close(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() <= 1e-12, "{what}: {a} vs {b} ({:e})", a - b);
}

fn num(v: &Value, what: &str) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{what}: {v}"))
}

/// Q, case, the fourth contact's `at` and every finger's τ of two `solve` records agree.
fn same_solve(a: &Value, b: &Value, what: &str) {
    assert_eq!(a["force_closure"], b["force_closure"], "{what}");
    assert_eq!(a["case"], b["case"], "{what}: case");
    close(num(&a["quality"], what), num(&b["quality"], what), what);
    if a["force_closure"] == json!(true) {
        close(num(&a["tau"], what), num(&b["tau"], what), what);
        assert_eq!(a["contact"]["edge"], b["contact"]["edge"], "{what}");
        close(
            num(&a["contact"]["at"], what),
            num(&b["contact"]["at"], what),
            &format!("{what}: at"),
        );
    }
    let (fa, fb) = (a["fingers"].as_array(), b["fingers"].as_array());
    for (x, y) in fa.expect("fingers").iter().zip(fb.expect("fingers")) {
        if !x["tau"].is_null() {
            close(
                num(&x["tau"], what),
                num(&y["tau"], what),
                &format!("{what}: τ"),
            );
        }
    }
    close(
        num(&a["lambda"], what),
        num(&b["lambda"], what) * 1.0,
        &format!("{what}: λ"),
    );
}

#[test]
fn regression_square_far_from_the_origin_keeps_q_lambda_and_tau() {
    // The table: at 1e15 Q was 0.2456 (not 0.2115) and λ was printed as 0.
    let at = |d: f64| {
        json!({
            "vertices": [[d, d], [d + 1.0, d], [d + 1.0, d + 1.0], [d, d + 1.0]],
            "fingers": [{"edge": 0, "at": 0.3}, {"edge": 1, "at": 0.6}, {"edge": 2, "at": 0.5}],
            "fourth": {"edge": 3}
        })
    };
    let near = grasp4(&["solve"], &at(0.0)).remove(0);
    close(num(&near["quality"], "Q"), 0.21152138916540, "Q at 0");
    assert_eq!(near["warnings"], json!([]));
    for d in [1e8, 1e12, 1e15] {
        let far = grasp4(&["solve"], &at(d)).remove(0);
        same_solve(&near, &far, &format!("d = {d:e}"));
        // The printed points cannot hold the contacts at 1e12 and 1e15: said, not hidden.
        let w = far["warnings"].to_string();
        if d >= 1e12 {
            assert!(w.contains("rounded by up to"), "d = {d:e}: {w}");
        }
        // `solve | quality` agrees: the torques come from the contacts, not the rounded points.
        let q = grasp4_stdin(&["quality"], &far.to_string()).remove(0);
        close(
            num(&q["quality"], "quality"),
            num(&near["quality"], "Q"),
            &format!("solve | quality at {d:e}"),
        );
    }
}

#[test]
fn shipped_examples_are_translation_invariant_in_solve_any_edge_and_quality() {
    for (name, example) in shipped() {
        for d in offsets() {
            let p = exact_for(&example, d);
            let t = translated(&p, d);
            let what = format!("{name} + {d:?}");
            let (a, b) = (grasp4(&["solve"], &p), grasp4(&["solve"], &t));
            same_solve(&a[0], &b[0], &what);
            let (a, b) = (
                grasp4(&["solve", "--fourth-edge", "any"], &p),
                grasp4(&["solve", "--fourth-edge", "any"], &t),
            );
            same_solve(&a[0], &b[0], &format!("{what}, any edge"));
            if b[0]["force_closure"] == json!(true) {
                let q = grasp4_stdin(&["quality"], &b[0].to_string()).remove(0);
                close(
                    num(&q["quality"], &what),
                    num(&a[0]["quality"], &what),
                    &format!("{what}: solve | quality"),
                );
            }
            // `quality` of the problem file itself (the fourth contact at the solved `at`).
            if let Some(at) = a[0]["contact"]["at"].as_f64() {
                let place = |p: &Value| {
                    let mut p = p.clone();
                    p["fourth"] = json!({"edge": a[0]["contact"]["edge"], "at": at});
                    p
                };
                let (qa, qb) = (
                    grasp4(&["quality"], &place(&p)).remove(0),
                    grasp4(&["quality"], &place(&translated(&p, d))).remove(0),
                );
                close(
                    num(&qa["quality"], &what),
                    num(&qb["quality"], &what),
                    &format!("{what}: quality"),
                );
            }
        }
    }
}

#[test]
fn shipped_examples_are_translation_invariant_in_synth() {
    // Synthesis takes longer: every example at four offsets, up to 1e15.
    for (name, example) in shipped() {
        for d in [offsets()[0], offsets()[8], offsets()[12], offsets()[18]] {
            let p = exact_for(&example, d);
            let t = translated(&p, d);
            let what = format!("{name} + {d:?}: synth");
            let (a, b) = (
                grasp4(&["synth"], &p).remove(0),
                grasp4(&["synth"], &t).remove(0),
            );
            assert_eq!(a["force_closure"], b["force_closure"], "{what}");
            assert_eq!(a["certified"], b["certified"], "{what}");
            close(num(&a["quality"], &what), num(&b["quality"], &what), &what);
            close(
                num(&a["upper_bound"], &what),
                num(&b["upper_bound"], &what),
                &what,
            );
            // The optimum may be reached at mirror-image placements; each record's own contacts
            // give its Q when piped into `quality`.
            if b["force_closure"] == json!(true) {
                let q = grasp4_stdin(&["quality"], &b.to_string()).remove(0);
                close(
                    num(&q["quality"], &what),
                    num(&b["quality"], &what),
                    &format!("{what} | quality"),
                );
            }
        }
    }
}

/// A star polygon of 3–7 vertices on the grid of a power of two, size about 2^10 grid steps.
fn random_problem(rng: &mut Rng, g: f64) -> (Vec<[f64; 2]>, [ContactSpec; 3], usize) {
    loop {
        let n = 3 + (rng.unit() * 5.0) as usize;
        let v: Vec<[f64; 2]> = crate::draw::star(rng, n, 1024.0, [0.0, 0.0])
            .into_iter()
            .map(|p| [p[0].round() * g, p[1].round() * g])
            .collect();
        if Polygon::new(v.clone()).is_err() {
            continue;
        }
        let mut draw = || {
            let e = (rng.unit() * n as f64) as usize % n;
            // A fraction with few bits: the same contact in either frame.
            (e, (rng.unit() * 64.0).round() / 64.0)
        };
        let fingers = [0; 3].map(|_| {
            let (edge, at) = draw();
            ContactSpec::At { edge, at }
        });
        return (v, fingers, draw().0);
    }
}

fn problem(v: &[[f64; 2]], fingers: [ContactSpec; 3], fourth: usize) -> PolygonProblem {
    let polygon = Polygon::new(v.to_vec()).expect("valid");
    let size = FingerSize::relative(&polygon);
    PolygonProblem {
        polygon,
        lambda: Lambda::Gyration,
        center: None,
        fingers,
        fourth_edge: fourth,
        margin: size.margin,
        separation: size.separation,
        corner_angle: size.corner_angle,
    }
}

/// Q of the four contacts of a solved problem, from their wrenches.
fn q_of(p: &PolygonProblem) -> Option<(f64, f64, f64)> {
    let prep = prepare(p).ok()?;
    let s = prep.solve();
    let g = s.grasp()?;
    let c4 = prep.fourth_contact(&p.polygon, g.tau);
    let w: Vec<Wrench> = prep
        .contacts
        .iter()
        .map(|c| c.wrench)
        .chain([c4.wrench])
        .collect();
    Some((g.quality, c4.at, quality(&w).quality))
}

#[test]
fn random_polygons_are_translation_invariant_through_the_library() {
    let mut rng = Rng::new(20);
    let mut compared = 0;
    for _ in 0..60 {
        for d in offsets() {
            let dm = d[0].abs();
            // The grid on which `vertex + d` is exact, for |vertex| ≤ 1024 grid steps.
            let g = pow2_ceil((dm + 1.0) / 2f64.powi(42)).max(2f64.powi(-30));
            let (v, fingers, fourth) = random_problem(&mut rng, g);
            let far: Vec<[f64; 2]> = v
                .iter()
                .map(|p| {
                    assert!(exact_sum(p[0], d[0]) && exact_sum(p[1], d[1]));
                    [p[0] + d[0], p[1] + d[1]]
                })
                .collect();
            let (a, b) = (problem(&v, fingers, fourth), problem(&far, fingers, fourth));
            match (q_of(&a), q_of(&b)) {
                (Some(x), Some(y)) => {
                    close(x.0, y.0, &format!("{v:?} + {d:?}: Q"));
                    close(x.1, y.1, &format!("{v:?} + {d:?}: at"));
                    close(x.2, y.2, &format!("{v:?} + {d:?}: quality()"));
                    close(x.0, x.2, "Q of the solver vs quality()");
                    compared += 1;
                }
                (None, None) => {}
                (x, y) => panic!("{v:?} + {d:?}: {x:?} vs {y:?}"),
            }
            // Every edge as the fourth: the same ranking.
            let (ea, eb) = (prepare_edges(&a), prepare_edges(&b));
            if let (Ok(ea), Ok(eb)) = (&ea, &eb) {
                let (ra, rb) = (solve_edges(ea), solve_edges(eb));
                assert_eq!(ra.ranking.len(), rb.ranking.len());
                for (x, y) in ra.ranking.iter().zip(&rb.ranking) {
                    assert_eq!(x.edge, y.edge, "{v:?} + {d:?}: ranking");
                    close(x.quality, y.quality, "any edge: Q");
                }
            } else {
                assert_eq!(ea.is_ok(), eb.is_ok());
            }
        }
    }
    assert!(compared > 200, "only {compared} grasps compared");
}

#[test]
fn random_polygons_synthesise_the_same_grasp_far_from_the_origin() {
    let mut rng = Rng::new(2020);
    for k in 0..12 {
        let d = offsets()[[0, 6, 10, 13, 16, 18][k % 6]];
        let g = pow2_ceil((d[0].abs() + 1.0) / 2f64.powi(42)).max(2f64.powi(-30));
        let (v, _, _) = random_problem(&mut rng, g);
        let far: Vec<[f64; 2]> = v.iter().map(|p| [p[0] + d[0], p[1] + d[1]]).collect();
        let synth = |v: &[[f64; 2]]| {
            let polygon = Polygon::new(v.to_vec()).expect("valid");
            let size = FingerSize::relative(&polygon);
            let p = SynthProblem {
                lambda: polygon.radius_of_gyration(),
                polygon,
                center: None,
                margin: size.margin,
                separation: size.separation,
                corner_angle: size.corner_angle,
            };
            synthesize(&p, &SynthOptions::default()).expect("valid")
        };
        let (a, b) = (synth(&v), synth(&far));
        let what = format!("{v:?} + {d:?}");
        assert_eq!(a.certified, b.certified, "{what}");
        close(a.quality, b.quality, &what);
        close(a.upper_bound, b.upper_bound, &what);
        assert_eq!(a.contacts.len(), b.contacts.len(), "{what}");
    }
}

#[test]
fn coordinates_that_cannot_resolve_the_part_are_refused_with_a_reason() {
    // The unit square at 1e17, where doubles are 16 apart: its vertices collapse.
    for d in [1e17, 2f64.powi(60)] {
        let p = json!({
            "vertices": [[d, d], [d + 1.0, d], [d + 1.0, d + 1.0], [d, d + 1.0]],
            "fingers": [{"edge": 0, "at": 0.3}, {"edge": 1, "at": 0.6}, {"edge": 2, "at": 0.5}],
            "fourth": {"edge": 3}
        });
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("p.json");
        std::fs::write(&path, p.to_string()).expect("write");
        let out = Command::new(assert_cmd::cargo::cargo_bin!("grasp4"))
            .arg("solve")
            .arg(&path)
            .output()
            .expect("grasp4 runs");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(out.stdout.is_empty());
        assert!(
            err.contains("cannot resolve") && err.contains("vertices"),
            "{err}"
        );
    }
    // 2.8 units in the last place across: refused; eight (the unit square at 1e15): solved.
    let u = 2f64.powi(50).next_up() - 2f64.powi(50);
    let tri = |s: f64| {
        vec![
            [2f64.powi(50), 0.0],
            [2f64.powi(50) + s * u, 0.0],
            [2f64.powi(50), s * u],
        ]
    };
    assert!(matches!(
        Polygon::new(tri(2.0)),
        Err(grasp4::geometry::polygon::PolygonError::Unresolved { .. })
    ));
    assert!(Polygon::new(tri(8.0)).is_ok());
}

#[test]
fn regression_the_quick_start_call_keeps_the_separation_and_matches_the_command_line() {
    // The unit square with separation 0.6: `solve(&prepared.problem)` put the fourth finger
    // 0.487 from finger 1 (Q 0.2115); the command line keeps 0.6 (Q 0.0842).
    let square = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let fingers = [
        ContactSpec::At { edge: 0, at: 0.3 },
        ContactSpec::At { edge: 1, at: 0.6 },
        ContactSpec::At { edge: 2, at: 0.5 },
    ];
    for sep in [None, Some(0.6), Some(0.3)] {
        let mut p = problem(&square, fingers, 3);
        let mut file = json!({
            "vertices": square,
            "fingers": [{"edge": 0, "at": 0.3}, {"edge": 1, "at": 0.6}, {"edge": 2, "at": 0.5}],
            "fourth": {"edge": 3}
        });
        if let Some(s) = sep {
            p.separation = s;
            file["fourth"]["separation"] = json!(s);
        }
        let prep = prepare(&p).expect("valid");
        let lib = prep.solve();
        let cli = grasp4(&["solve"], &file).remove(0);
        close(
            lib.quality(),
            num(&cli["quality"], "Q"),
            &format!("{sep:?}"),
        );
        let g = lib.grasp().expect("force closure");
        let c4 = prep.fourth_contact(&p.polygon, g.tau);
        close(c4.at, num(&cli["contact"]["at"], "at"), &format!("{sep:?}"));
        if let Some(s) = sep {
            for c in &prep.contacts {
                let dist = (c.point[0] - c4.point[0]).hypot(c.point[1] - c4.point[1]);
                assert!(dist >= s * (1.0 - 1e-12), "{sep:?}: {dist}");
            }
        }
    }
}
