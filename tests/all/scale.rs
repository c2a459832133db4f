//! One answer at every scale and in every unit (issue 8): the reproductions of the scale bug,
//! scale invariance of polygon problems (every shipped polygon and seeded random ones, through
//! the command line and through the library), the default λ, and numbers read exactly (the
//! same problem as JSON and as TOML gives byte-identical output through files, stdin and
//! `--lines`).

use crate::dd;
use crate::rng::Rng;
use grasp4::geometry::polygon::Polygon;
use grasp4::interval::Interval;
use grasp4::method::solver::solve;
use grasp4::method::wrench::Wrench;
use grasp4::problem::FourthFinger;
use grasp4::problem::{ContactSpec, Lambda, PolygonProblem, prepare};
use serde_json::Value;
use std::f64::consts::TAU;
use std::path::Path;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn grasp4() -> assert_cmd::Command {
    let mut c = assert_cmd::cargo::cargo_bin_cmd!("grasp4");
    c.current_dir(root());
    c
}

fn stdout_of(c: &mut assert_cmd::Command) -> (Option<i32>, String) {
    let out = c.output().expect("grasp4 runs");
    (
        out.status.code(),
        String::from_utf8(out.stdout).expect("UTF-8"),
    )
}

/// The brute-force best Q over `[lo, hi]` in double-double: 20,001 samples and golden-section
/// refinement around the best one (Q is quasi-concave in τ4).
fn dd_best(p: &FourthFinger) -> (f64, f64) {
    let fixed = p.fixed.map(|w| (w.alpha, w.tau));
    let q = |t: f64| dd::q4(fixed, p.alpha, t);
    let (lo, hi) = (p.edge_range.min, p.edge_range.max);
    let n = 20_000;
    let at = |i: usize| lo + (hi - lo) * i as f64 / n as f64;
    let best = (0..=n)
        .max_by(|&a, &b| q(at(a)).total_cmp(&q(at(b))))
        .unwrap();
    let (mut a, mut b) = (at(best.saturating_sub(1)), at((best + 1).min(n)));
    let g = 0.618_033_988_749_894_9;
    for _ in 0..200 {
        let (x1, x2) = (b - g * (b - a), a + g * (b - a));
        if q(x1) < q(x2) {
            a = x1;
        } else {
            b = x2;
        }
    }
    let t = 0.5 * (a + b);
    (t, q(t))
}

/// Issue 8, wrench mode: torques in the thousands. The crossing D1 = D3 at τ4 ≈ 10797.14 was
/// missed (the crossing quartic's leading coefficient, ~1e-16 of its constant term, was dropped
/// as negligible), and the range end τ4 = 16969 with Q = 0.0444 was returned.
#[test]
fn issue8_wrench_mode_torques_in_the_thousands() {
    let p = FourthFinger {
        fixed: [
            Wrench::new(2.963, 1761.0),
            Wrench::new(0.148, -9202.0),
            Wrench::new(2.415, 2818.0),
        ],
        alpha: 4.697,
        edge_range: Interval::new(921.0, 16969.0),
    };
    let s = solve(&p);
    let t = s.tau().expect("force closure");
    assert!((t - 10797.14).abs() < 0.01, "tau4 = {t}");
    assert!((s.quality() - 0.123688).abs() < 1e-6, "Q = {}", s.quality());
    let (bt, bq) = dd_best(&p);
    assert!(bq <= s.quality() * (1.0 + 1e-9), "brute force {bq} at {bt}");
    assert!(s.paper_quality.unwrap() <= s.quality());
}

/// Issue 8, polygon mode with λ = 1 and coordinates in the thousands: "no force closure" was
/// reported; the optimum is τ4 ≈ −3127.91 with Q ≈ 0.042232. The same polygon scaled by 1e-4
/// with λ = 1e-4 is the same problem and gives the same answer.
#[test]
fn issue8_polygon_in_the_thousands_with_lambda_one() {
    let v = [
        [-11831.0, -2333.0],
        [-4046.0, 4720.0],
        [-4858.0, 5707.0],
        [-7977.0, 7028.0],
    ];
    for s in [1.0, 1e-4] {
        let problem = PolygonProblem {
            polygon: Polygon::new(v.iter().map(|p| [p[0] * s, p[1] * s])).unwrap(),
            lambda: Lambda::Value(s),
            center: None,
            fingers: [
                ContactSpec::At { edge: 2, at: 0.29 },
                ContactSpec::At { edge: 1, at: 0.37 },
                ContactSpec::At { edge: 3, at: 0.68 },
            ],
            fourth_edge: 0,
            margin: 0.0,
            separation: 0.0,
            corner_angle: 0.0,
        };
        let p = prepare(&problem).unwrap();
        let sol = solve(p.wrench_problem());
        let t = sol.tau().expect("force closure");
        assert!((t + 3127.91).abs() < 0.01, "scale {s}: tau4 = {t}");
        assert!(
            (sol.quality() - 0.042232).abs() < 1e-6,
            "Q = {}",
            sol.quality()
        );
        let (bt, bq) = dd_best(p.wrench_problem());
        assert!(
            bq <= sol.quality() * (1.0 + 1e-9),
            "brute force {bq} at {bt}"
        );
    }
}

/// The root finder on the crossing quartic of the issue's example, directly: coefficients from
/// 1.5e16 down to 2, roots at |τ| ~ 1e4; in the scaled variable and on a finite interval the
/// degree is not lowered.
#[test]
fn quartic_with_roots_in_the_thousands_keeps_its_degree() {
    // (x − 10797)(x − 14000)(x + 2000)(x + 30000) · 2
    let c = crate::draw::from_roots(&[10797.0, 14000.0, -2000.0, -30000.0], 2.0);
    let got = grasp4::roots::real_roots_in(&c, 5000.0, 17000.0);
    assert_eq!(got.len(), 2, "{got:?} for {c:?}");
    assert!((got.as_slice()[0] - 10797.0).abs() < 1e-8);
    assert!((got.as_slice()[1] - 14000.0).abs() < 1e-8);
}

/// Scales every length of a polygon-mode problem (as JSON) by `s`: vertices, centre, points,
/// margins, and a numeric λ.
fn scale_problem(v: &mut Value, s: f64) {
    let scale_pt = |p: &mut Value| {
        for x in p.as_array_mut().unwrap() {
            *x = Value::from(x.as_f64().unwrap() * s);
        }
    };
    if let Some(vs) = v.get_mut("vertices") {
        for p in vs.as_array_mut().unwrap() {
            scale_pt(p);
        }
    }
    if let Some(c) = v.get_mut("center") {
        scale_pt(c);
    }
    if let Some(l) = v.get_mut("lambda")
        && l.is_number()
    {
        *l = Value::from(l.as_f64().unwrap() * s);
    }
    if let Some(fs) = v.get_mut("fingers") {
        for f in fs.as_array_mut().unwrap() {
            if let Some(p) = f.get_mut("point") {
                scale_pt(p);
            }
        }
    }
    for section in ["fourth", "synth"] {
        if let Some(m) = v.get_mut(section).and_then(|x| x.get_mut("margin")) {
            *m = Value::from(m.as_f64().unwrap() * s);
        }
    }
}

/// A shipped problem file as JSON.
fn as_json(path: &Path) -> Value {
    let text = std::fs::read_to_string(path).unwrap();
    if path.extension().is_some_and(|e| e == "json") {
        serde_json::from_str(&text).unwrap()
    } else {
        serde_json::to_value(toml::from_str::<toml::Value>(&text).unwrap()).unwrap()
    }
}

fn shipped() -> Vec<std::path::PathBuf> {
    let mut v: Vec<_> = ["polygons", "paper"]
        .iter()
        .flat_map(|d| std::fs::read_dir(root().join(d)).unwrap())
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml" || e == "json"))
        .collect();
    v.sort();
    v
}

fn rel_close(what: &str, a: f64, b: f64, tol: f64) {
    assert!(
        (a - b).abs() <= tol * a.abs().max(b.abs()).max(f64::MIN_POSITIVE),
        "{what}: {a} vs {b}"
    );
}

/// Every shipped polygon, scaled by s in 1e-6 … 1e6 (λ with it when it is a number), solved
/// through the command line: the same Q, case, `at`, τ4 and contact (up to the scale).
#[test]
fn shipped_polygons_are_scale_invariant() {
    let dir = tempfile::tempdir().unwrap();
    let mut checked = 0;
    for path in shipped() {
        let base = as_json(&path);
        if base.get("vertices").is_none() {
            continue; // wrench mode: torques are given, there is no length to scale
        }
        let solve_at = |s: f64| -> Value {
            let mut v = base.clone();
            scale_problem(&mut v, s);
            let f = dir.path().join("p.json");
            std::fs::write(&f, serde_json::to_string(&v).unwrap()).unwrap();
            let (_, out) = stdout_of(grasp4().args(["solve", f.to_str().unwrap()]));
            serde_json::from_str(&out).unwrap()
        };
        let r1 = solve_at(1.0);
        for s in [1e-6, 1e-3, 0.37, 8.0, 1e3, 1e6] {
            let r = solve_at(s);
            let name = format!("{} × {s}", path.display());
            assert_eq!(r["force_closure"], r1["force_closure"], "{name}");
            assert_eq!(r["case"], r1["case"], "{name}");
            rel_close(
                &format!("{name} Q"),
                r["quality"].as_f64().unwrap(),
                r1["quality"].as_f64().unwrap(),
                1e-9,
            );
            if r1["force_closure"] == true {
                rel_close(
                    &format!("{name} tau"),
                    r["tau"].as_f64().unwrap(),
                    r1["tau"].as_f64().unwrap(),
                    1e-9,
                );
                let (c, c1) = (&r["contact"], &r1["contact"]);
                assert_eq!(c["edge"], c1["edge"], "{name}");
                let at = c["at"].as_f64().unwrap();
                assert!((at - c1["at"].as_f64().unwrap()).abs() <= 1e-9, "{name} at");
                let size = base["vertices"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .flat_map(|p| p.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
                    .fold(0.0f64, |m, x| m.max(x.abs()));
                for k in 0..2 {
                    let a = c["point"][k].as_f64().unwrap() / s;
                    let b = c1["point"][k].as_f64().unwrap();
                    assert!((a - b).abs() <= 1e-9 * size, "{name} point");
                }
            }
            checked += 1;
        }
    }
    assert!(checked >= 6 * 7, "only {checked} scaled problems");
}

/// Seeded random polygons (3–8 vertices, star-shaped, convex or not) at scales 1e-6 … 1e6, λ
/// scaled with them (numeric) or the default radius of gyration: the same answer.
#[test]
fn random_polygons_are_scale_invariant() {
    let mut rng = Rng::new(0x5CA1E);
    let mut solved = 0;
    for k in 0..2000 {
        let n = 3 + rng.below(6);
        let v = crate::draw::star(&mut rng, n, 1.0, [0.3, -0.2]);
        let fingers: [ContactSpec; 3] = std::array::from_fn(|_| ContactSpec::At {
            edge: rng.below(n),
            at: rng.range(0.0, 1.0),
        });
        let fourth = rng.below(n);
        let gyration = k % 2 == 0;
        if Polygon::new(v.clone()).is_err() {
            continue; // polar order with a vertex on an edge's line: not a simple polygon
        }
        let solve_at = |s: f64| {
            let p = PolygonProblem {
                polygon: Polygon::new(v.iter().map(|p| [p[0] * s, p[1] * s]))
                    .unwrap_or_else(|e| panic!("valid at scale 1, not at {s:e}: {e}")),
                lambda: if gyration {
                    Lambda::Gyration
                } else {
                    Lambda::Value(0.8 * s)
                },
                center: None,
                fingers,
                fourth_edge: fourth,
                margin: 0.01 * s,
                separation: 0.0,
                corner_angle: 0.0,
            };
            let prep = prepare(&p)?;
            let sol = prep.solve();
            let contact = sol.tau().map(|t| prep.fourth_contact(&p.polygon, t));
            Ok::<_, grasp4::error::Error>((sol, contact))
        };
        let s = 10f64.powf(rng.range(-6.0, 6.0));
        let Ok((s1, c1)) = solve_at(1.0) else {
            continue; // e.g. the margin is longer than the fourth edge
        };
        let (ss, cs) =
            solve_at(s).unwrap_or_else(|e| panic!("valid at scale 1, not at {s:e}: {e}"));
        let name = format!("polygon {k} × {s:e}");
        assert_eq!(ss.force_closure(), s1.force_closure(), "{name}");
        assert_eq!(
            ss.class.map(|c| c.case.number()),
            s1.class.map(|c| c.case.number()),
            "{name}"
        );
        rel_close(&name, ss.quality(), s1.quality(), 1e-9);
        if let (Some(a), Some(b)) = (cs, c1) {
            solved += 1;
            assert_eq!(a.edge, b.edge, "{name}");
            assert!(
                (a.at - b.at).abs() <= 1e-9,
                "{name}: at {} vs {}",
                a.at,
                b.at
            );
            for i in 0..2 {
                assert!((a.point[i] / s - b.point[i]).abs() <= 1e-9, "{name}: point");
            }
        }
    }
    assert!(solved > 300, "only {solved} with force closure");
}

/// The default λ in polygon mode is the radius of gyration: a part redrawn in millimetres gives
/// the same answer, and the record states the λ used.
#[test]
fn default_lambda_is_the_radius_of_gyration() {
    let dir = tempfile::tempdir().unwrap();
    let m = "vertices = [[0,0],[2,0],[2,1],[0,1]]\n\
             [[fingers]]\nedge = 0\nat = 0.3\n[[fingers]]\nedge = 1\nat = 0.6\n\
             [[fingers]]\nedge = 2\nat = 0.5\n[fourth]\nedge = 3\n";
    let mm = "vertices = [[0,0],[2000,0],[2000,1000],[0,1000]]\n\
              [[fingers]]\nedge = 0\nat = 0.3\n[[fingers]]\nedge = 1\nat = 0.6\n\
              [[fingers]]\nedge = 2\nat = 0.5\n[fourth]\nedge = 3\n";
    let run = |name: &str, text: &str| -> Value {
        let f = dir.path().join(name);
        std::fs::write(&f, text).unwrap();
        let (code, out) = stdout_of(grasp4().args(["solve", f.to_str().unwrap()]));
        assert_eq!(code, Some(0), "{out}");
        serde_json::from_str(&out).unwrap()
    };
    let (a, b) = (run("m.toml", m), run("mm.toml", mm));
    // Radius of gyration of a 2 × 1 rectangle about its centroid: sqrt((4 + 1) / 12).
    let k = (5.0f64 / 12.0).sqrt();
    rel_close("lambda", a["lambda"].as_f64().unwrap(), k, 1e-12);
    rel_close(
        "lambda mm",
        b["lambda"].as_f64().unwrap(),
        1000.0 * k,
        1e-12,
    );
    rel_close(
        "Q",
        a["quality"].as_f64().unwrap(),
        b["quality"].as_f64().unwrap(),
        1e-9,
    );
    assert_eq!(a["contact"]["at"], b["contact"]["at"]);
    // λ = 1 stays available by writing it, and then the unit matters.
    let c = run("one.toml", &format!("lambda = 1.0\n{mm}"));
    assert_eq!(c["lambda"].as_f64(), Some(1.0));
    assert!((c["quality"].as_f64().unwrap() - b["quality"].as_f64().unwrap()).abs() > 1e-3);
}

/// A seeded random problem (polygon mode or wrench mode) with awkward floats, as JSON.
fn random_problem(rng: &mut Rng) -> Value {
    // Floats with 17 significant digits, some of which serde_json's fast path misreads.
    let mut x = |lo: f64, hi: f64| -> f64 { rng.range(lo, hi) };
    if x(0.0, 1.0) < 0.5 {
        let n = 4;
        let vs: Vec<Value> = (0..n)
            .map(|i| {
                let a = TAU * i as f64 / n as f64 + x(-0.3, 0.3);
                let r = x(0.5, 1.5) * 10f64.powf(x(-3.0, 3.0)).round().max(1.0);
                serde_json::json!([r * a.cos(), r * a.sin()])
            })
            .collect();
        serde_json::json!({
            "vertices": vs,
            "fingers": [
                {"edge": 0, "at": x(0.0, 1.0)},
                {"edge": 1, "at": x(0.0, 1.0)},
                {"edge": 2, "at": x(0.0, 1.0)}
            ],
            // Point fingers: a short fourth edge of these wild shapes is no error then.
            "fourth": {"edge": 3, "margin": 0.0}
        })
    } else {
        let e = x(-6.0, 6.0);
        let k = 10f64.powf(e);
        let lo = x(-2.0, 1.0) * k;
        serde_json::json!({
            "fingers": [
                {"alpha": x(0.0, TAU), "tau": x(-1.5, 1.5) * k},
                {"alpha": x(0.0, TAU), "tau": x(-1.5, 1.5) * k},
                {"alpha": x(0.0, TAU), "tau": x(-1.5, 1.5) * k}
            ],
            "fourth": {"alpha": x(0.0, TAU), "tau_range": [lo, lo + x(0.2, 3.0) * k]}
        })
    }
}

/// The same problem as JSON and as TOML gives byte-identical output: every shipped example and
/// 300 seeded random problems, through files, standard input and `--lines` (JSON floats used to
/// be read one ulp off: `-1.4333555620425327` became `-1.433355562042533`).
#[test]
fn json_and_toml_give_identical_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let mut rng = Rng::new(0x7011);
    let mut problems: Vec<Value> = shipped().iter().map(|p| as_json(p)).collect();
    problems.extend((0..300).map(|_| random_problem(&mut rng)));
    // The literal of the issue, read from JSON, must be the same f64 as from TOML.
    problems.push(serde_json::json!({
        "fingers": [
            {"alpha": 0.1, "tau": -1.4333555620425327},
            {"alpha": 2.2, "tau": 0.5},
            {"alpha": 4.0, "tau": 1.0}
        ],
        "fourth": {"alpha": 5.1, "tau_range": [-2.0, 1.0]}
    }));
    let mut lines_json = String::new();
    let mut lines_toml_out = String::new();
    for (i, v) in problems.iter().enumerate() {
        let json_text = serde_json::to_string(v).unwrap();
        let toml_text = toml::to_string(v).unwrap();
        // Files, with the same name in two folders so that the `file` field matches.
        let (dj, dt) = (dir.path().join("j"), dir.path().join("t"));
        std::fs::create_dir_all(&dj).unwrap();
        std::fs::create_dir_all(&dt).unwrap();
        std::fs::write(dj.join("p.json"), &json_text).unwrap();
        std::fs::write(dt.join("p.toml"), &toml_text).unwrap();
        let mut c = assert_cmd::cargo::cargo_bin_cmd!("grasp4");
        let (_, a) = stdout_of(
            c.current_dir(&dj)
                .args(["solve", "p.json", "--precision", "17"]),
        );
        let mut c = assert_cmd::cargo::cargo_bin_cmd!("grasp4");
        let (_, b) = stdout_of(
            c.current_dir(&dt)
                .args(["solve", "p.toml", "--precision", "17"]),
        );
        let strip = |s: &str| {
            s.replacen("\"p.json\"", "F", 1)
                .replacen("\"p.toml\"", "F", 1)
        };
        assert_eq!(strip(&a), strip(&b), "problem {i}: {json_text}");
        assert!(!a.is_empty());
        // Standard input.
        let (_, sa) = stdout_of(
            grasp4()
                .args(["solve", "-", "--input-format", "json"])
                .write_stdin(json_text.clone()),
        );
        let (_, sb) = stdout_of(
            grasp4()
                .args(["solve", "-", "--input-format", "toml"])
                .write_stdin(toml_text.clone()),
        );
        assert_eq!(sa, sb, "problem {i} on stdin");
        lines_json.push_str(&json_text);
        lines_json.push('\n');
        lines_toml_out.push_str(&sb);
    }
    // --lines (JSON Lines) against the TOML results one by one: the same records, each with
    // its line number after `file`.
    let (_, out) = stdout_of(
        grasp4()
            .args(["solve", "--lines", "-"])
            .write_stdin(lines_json),
    );
    let got: Vec<&str> = out.lines().collect();
    let want: Vec<&str> = lines_toml_out.lines().collect();
    assert_eq!(got.len(), want.len());
    for (k, (g, w)) in got.iter().zip(&want).enumerate() {
        let g = g.replacen(&format!("\"line\":{},", k + 1), "", 1);
        assert_eq!(&g, w, "line {}", k + 1);
    }
}
