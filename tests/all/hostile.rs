//! Hostile input (issue 13 §2): limits that refuse at once, with a message naming the limit,
//! what would otherwise run for minutes or exhaust memory; and inputs found by fuzzing.

use crate::drawings::{circle, dxf_of, line, on};
use dxf::enums::Units;
use grasp4::import::contour::MAX_POINTS;
use grasp4::import::svg::{MAX_ARC_CUBICS, MAX_ARC_WORK};
use grasp4::import::{ImportError, ImportOptions, dxf as idxf, svg as isvg};
use std::io::Write;
use std::process::Command;

fn grasp4_in(dir: &std::path::Path) -> Command {
    let mut c = Command::new(assert_cmd::cargo::cargo_bin!("grasp4"));
    c.current_dir(dir);
    c
}

/// The fuzzer's SVG timeout: an arc whose end point is ~10⁷³ (its radii are scaled up to reach
/// it) made usvg's arc-to-cubic conversion run for minutes and take gigabytes (about
/// (r/0.1)^(1/6) cubics). Now refused before usvg converts it, naming the limit.
#[test]
fn regression_fuzz_svg_arc_of_absurd_radius_is_refused_at_once() {
    let text = include_str!("../../fuzz/seeds/svg-timeout-1ebcb205.svg.txt");
    let e = isvg::read(text, &ImportOptions::default()).unwrap_err();
    assert!(
        matches!(e, ImportError::TooManyPoints { limit, tolerance: None, .. }
            if limit == MAX_POINTS || limit == MAX_ARC_CUBICS),
        "{e:?}"
    );
    let msg = e.to_string();
    assert!(msg.contains("points (the limit)"), "{msg}");

    // Through the command line: exit 2 with the message.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("arc.svg"), text).unwrap();
    let out = grasp4_in(dir.path())
        .args(["outline", "arc.svg"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("arc.svg") && err.contains("the limit"),
        "{err}"
    );
}

/// The second SVG hang the fuzzer found: one half-ellipse of radius ≈ 3.6·10³⁴ (an `A` whose
/// `ry` is 1.8·10³⁴) becomes ≈ 4·10⁵ cubics in usvg — below the total cap, but usvg's conversion
/// of one arc is quadratic in its pieces (minutes). Refused by the per-arc cap, and a path with
/// many ordinary arcs (each a few cubics) still reads.
#[test]
fn regression_fuzz_svg_one_arc_of_huge_radius_is_refused_by_the_per_arc_cap() {
    let text = include_str!("../../fuzz/seeds/svg-timeout-c4d68723.svg.txt");
    let e = isvg::read(text, &ImportOptions::default()).unwrap_err();
    assert!(
        matches!(e, ImportError::TooManyPoints { limit, tolerance: None, .. } if limit == MAX_ARC_CUBICS),
        "{e:?}"
    );
    // Below the cap the same arc with ry = 1e16 passes the count and reaches usvg (which, in
    // single precision, makes a degenerate contour of it: refused for its geometry, not its size).
    let sane = text.replace("17777777777777777777777777777777770", "1e16");
    let r = isvg::read(&sane, &ImportOptions::default());
    assert!(
        !matches!(r, Err(ImportError::TooManyPoints { .. })),
        "{r:?}"
    );
    // 500 ordinary arcs in one path.
    let mut d = String::from("M 0 0");
    for k in 0..500 {
        d.push_str(&format!(" A 1 1 0 0 1 {} 0", 2 * (k + 1)));
    }
    d.push_str(" V -5 H 0 Z");
    let svg = format!(r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="{d}"/></svg>"#);
    let o = isvg::read(&svg, &ImportOptions::default()).unwrap();
    assert!(o.vertices.len() > 1000, "{}", o.vertices.len());
}

/// The third SVG slow input (fuzzing campaign 4b): many arcs each below the per-arc cap (16
/// near-full turns of radius 2.5·10²⁰, ≈ 3,600 cubics each) — svgtypes' conversion of an arc is
/// quadratic in its pieces, so the total work, not the largest arc, is what takes time (0.3 s
/// in release, over 1 s in the fuzz build). Refused by the work budget; four such arcs stay
/// below it and read, and thousands of ordinary arcs read. And the fuzzer's next finding
/// (campaign 5): an arc whose start svgtypes computed 2.5·10⁷ away from its written end point,
/// so that the next arc (radii 20 and 4·10²⁰) was scaled up to 2.5·10²⁶ and made 28,000
/// pieces where the written end points give 4,036: the count is now a bound over such
/// rounding, and the input is refused at once.
#[test]
fn regression_fuzz_svg_many_large_arcs_are_refused_by_the_work_budget() {
    let text = include_str!("../../fuzz/seeds/svg-slow-16arcs.svg.txt");
    let e = isvg::read(text, &ImportOptions::default()).unwrap_err();
    assert!(
        matches!(e, ImportError::TooManyPoints { limit, tolerance: None, .. } if limit == MAX_ARC_CUBICS),
        "{e:?}"
    );
    // 4 half turns of the same radius: counted as ≈ 3,780 cubics each (a whole turn, the
    // most an arc can sweep), 5.7·10⁷ < 2²⁶ of work.
    let mut d = String::from("M 0 0");
    for k in 0..4 {
        let x = if k % 2 == 0 {
            "500000000000000000000"
        } else {
            "0"
        };
        d.push_str(&format!(" A 5 5 0 0 1 {x} {}", k + 1));
    }
    let svg = format!(r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="{d} Z"/></svg>"#);
    let r = isvg::read(&svg, &ImportOptions::default());
    assert!(
        !matches!(r, Err(ImportError::TooManyPoints { .. })),
        "{r:?}"
    );
    // 2,000 quarter arcs of radius 10⁶ (a part with many fillets, drawn in micrometres).
    let mut d = String::from("M 0 0");
    for k in 0..1000 {
        let x0 = 4e6 * k as f64;
        d.push_str(&format!(
            " A 1e6 1e6 0 0 1 {} 1e6 A 1e6 1e6 0 0 1 {} 0",
            x0 + 1e6,
            x0 + 2e6
        ));
        d.push_str(&format!(" H {}", x0 + 4e6));
    }
    d.push_str(" V -1e7 H 0 Z");
    let svg = format!(r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="{d}"/></svg>"#);
    let o = isvg::read(&svg, &ImportOptions::default()).unwrap();
    assert!(o.vertices.len() > 4000, "{}", o.vertices.len());
    // The two inputs straddle the budget (≈ 3,780² per arc, 16 and 4 arcs).
    assert!(16.0 * 3780f64.powi(2) > MAX_ARC_WORK && 4.0 * 3780f64.powi(2) < MAX_ARC_WORK);
    let text = include_str!("../../fuzz/seeds/svg-slow-rounded-start.svg.txt");
    let e = isvg::read(text, &ImportOptions::default()).unwrap_err();
    assert!(
        matches!(e, ImportError::TooManyPoints { limit, tolerance: None, .. } if limit == MAX_ARC_CUBICS),
        "{e:?}"
    );
}

/// A DXF the fuzzer found that makes the dxf crate panic (a header date overflowing chrono):
/// an error naming the file, exit 2, never a crash.
#[test]
fn regression_fuzz_dxf_whose_reader_panics_is_a_parse_error() {
    let bytes = include_bytes!("../../fuzz/seeds/dxf-crash-a1aa6e8a.dxf.txt");
    let e = idxf::read(bytes, &ImportOptions::default()).unwrap_err();
    assert!(
        matches!(e, ImportError::Parse { format: "DXF", .. }),
        "{e:?}"
    );
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.dxf"), bytes).unwrap();
    let out = grasp4_in(dir.path())
        .args(["outline", "bad.dxf"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("bad.dxf") && err.contains("malformed value"),
        "{err}"
    );
}

/// Legitimate SVG arcs and circles, large and small, still read: the pre-count is of usvg's
/// cubics (a handful per arc), far below the limit.
#[test]
fn svg_arcs_of_ordinary_and_large_but_sane_size_still_read() {
    // (Not far below 1: usvg stores single precision.)
    for s in [1.0, 1e3, 1e6, 1e12] {
        let svg = format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="M 0 0 H {w} A {r} {r} 0 0 1 {w} {h} H 0 Z"/><circle cx="{cx}" cy="{cy}" r="{cr}"/></svg>"#,
            w = 4.0 * s,
            r = s,
            h = 2.0 * s,
            cx = s,
            cy = s,
            cr = 0.25 * s,
        );
        let o = isvg::read(&svg, &ImportOptions::default()).unwrap_or_else(|e| panic!("{s}: {e}"));
        assert!(
            o.vertices.len() > 10 && o.holes.len() == 1,
            "{s}: {}",
            o.vertices.len()
        );
    }
}

/// A document of nested `<use>` levels, each using the level below `fan` times.
fn nested_uses(levels: usize, fan: usize, leaf: &str) -> String {
    let mut s = String::from(
        r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="100" height="100"><defs>"#,
    );
    s += &format!(r#"<g id="l0">{leaf}</g>"#);
    for i in 1..=levels {
        s += &format!(r#"<g id="l{i}">"#);
        for k in 0..fan {
            s += &format!(r##"<use xlink:href="#l{}" x="{k}"/>"##, i - 1);
        }
        s += "</g>";
    }
    s + &format!(r##"</defs><use href="#l{levels}"/></svg>"##)
}

/// `<use>` multiplies what usvg converts (each use converts its target again), so the pre-count
/// counts every use of its target, recursively: found while hardening, 1,000 uses of one circle
/// of radius 10¹⁹ (≈ 4,300 cubics) took 14 s and 530 MB inside usvg, and nested uses multiply
/// ("billion laughs": 10 levels of 10 uses). Both are refused before usvg converts anything, in
/// either href spelling; a cycle of uses does not hang the count; a drawing placed by a few
/// uses still reads.
#[test]
fn svg_uses_are_counted_for_every_copy() {
    let circle = r#"<path d="M0 0 A 1e19 1e19 0 0 1 2e19 0 A 1e19 1e19 0 0 1 0 0 Z"/>"#;
    for text in [
        nested_uses(3, 10, circle),
        nested_uses(10, 10, r#"<path d="M0 0 L10 0 L10 10 Z"/>"#),
        nested_uses(40, 2, r#"<rect width="1" height="1"/>"#),
    ] {
        let e = isvg::read(&text, &ImportOptions::default()).unwrap_err();
        assert!(matches!(e, ImportError::TooManyPoints { .. }), "{e}");
        assert!(e.to_string().contains("<use>"), "{e}");
    }
    let cyclic = r##"<svg xmlns="http://www.w3.org/2000/svg"><g id="a"><use href="#b"/><path d="M0 0 L4 0 L4 3 Z"/></g><g id="b"><use href="#a"/></g></svg>"##;
    let _ = isvg::read(cyclic, &ImportOptions::default());
    // One square, drawn through two levels of single uses: read whole.
    let o = isvg::read(
        &nested_uses(2, 1, r#"<path d="M0 0 H 40 V 30 H 0 Z"/>"#),
        &ImportOptions::default(),
    )
    .unwrap();
    assert_eq!(o.vertices.len(), 4);
}

/// A DXF circle flattened to a tolerance far below its size would be ~6.7·10⁷ chords (64
/// initial pieces, 2²⁰ each): refused at [`MAX_POINTS`], naming the tolerance; a fine but sane
/// tolerance (a 10,000-edge circle) passes untruncated.
#[test]
fn dxf_flattening_is_capped_at_the_point_limit_and_fine_fillets_pass() {
    let bytes = dxf_of(Units::Millimeters, vec![on("0", circle([0.0, 0.0], 1e6))]);
    let opts = ImportOptions {
        tolerance: Some(1e-12),
        ..Default::default()
    };
    let e = idxf::read(&bytes, &opts).unwrap_err();
    assert!(
        matches!(e, ImportError::TooManyPoints { limit, tolerance: Some(t), .. } if limit == MAX_POINTS && t == 1e-12),
        "{e:?}"
    );
    assert!(e.to_string().contains("tolerance"), "{e}");

    // Sagitta r(1 − cos(π/n)) ≈ r·π²/(2n²): n ≈ 10⁴ chords for r = 1, tol = 5e-8.
    let bytes = dxf_of(Units::Millimeters, vec![on("0", circle([0.0, 0.0], 1.0))]);
    let opts = ImportOptions {
        tolerance: Some(5e-8),
        ..Default::default()
    };
    let o = idxf::read(&bytes, &opts).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        (8_000..MAX_POINTS).contains(&o.vertices.len()),
        "{}",
        o.vertices.len()
    );
    // A square whose corner is a 10,000-edge fillet of radius 5, from LINEs: reads whole
    // (each joint turns by π/20000, leaving it 6e-8 off its neighbours' chord: not merged as
    // collinear, 1e-9 of the diagonal).
    let n = 10_000;
    let mut es = vec![
        on("0", line([0.0, 0.0], [10.0, 0.0])),
        on("0", line([10.0, 0.0], [10.0, 5.0])),
        on("0", line([5.0, 10.0], [0.0, 10.0])),
        on("0", line([0.0, 10.0], [0.0, 0.0])),
    ];
    let p = |k: usize| {
        let a = std::f64::consts::FRAC_PI_2 * k as f64 / n as f64;
        [5.0 + 5.0 * a.cos(), 5.0 + 5.0 * a.sin()]
    };
    for k in 0..n {
        es.push(on("0", line(p(k), p(k + 1))));
    }
    let o = idxf::read(&dxf_of(Units::Millimeters, es), &ImportOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(o.vertices.len() >= n, "{}", o.vertices.len());
}

fn lines_run(input: &[u8], max: Option<usize>) -> (Option<i32>, Vec<serde_json::Value>, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("in.jsonl");
    std::fs::File::create(&path)
        .unwrap()
        .write_all(input)
        .unwrap();
    let mut c = grasp4_in(dir.path());
    c.args(["solve", "--lines", "in.jsonl", "--quiet"]);
    if let Some(m) = max {
        c.env("GRASP4_MAX_LINE_BYTES", m.to_string());
    }
    let out = c.output().unwrap();
    let records = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    (
        out.status.code(),
        records,
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// `--lines`: a line over the length limit (64 MiB; lowered here through the undocumented
/// `GRASP4_MAX_LINE_BYTES`) gets an error record that states its length and the limit, the
/// lines after it are solved, and the line is never held whole (read in the reader's chunks).
#[test]
fn a_line_over_the_length_limit_gets_an_error_record_and_the_batch_goes_on() {
    let good = r#"{"fingers":[{"alpha":0,"tau":0.5},{"alpha":2.0944,"tau":0.5},{"alpha":4.18879,"tau":0.5}],"fourth":{"alpha":1.0,"tau_range":[-1,1]}}"#;
    let long = format!(r#"{{"name": "{}"}}"#, "x".repeat(3_000_000));
    let input = format!("{good}\n{long}\n\n{good}\n{long}");
    let (code, recs, err) = lines_run(input.as_bytes(), Some(1 << 20));
    assert_eq!(code, Some(2), "{err}");
    assert_eq!(recs.len(), 4, "{recs:?}");
    for (k, line) in [(0, 1), (2, 4)] {
        assert!(recs[k].get("error").is_none(), "{}", recs[k]);
        assert_eq!(recs[k]["line"], line);
    }
    for (k, line) in [(1, 2), (3, 5)] {
        let e = recs[k]["error"].as_str().unwrap();
        assert_eq!(recs[k]["line"], line);
        assert!(
            e.contains(&format!("{} bytes long", long.len())) && e.contains("1048576 bytes"),
            "{e}"
        );
    }
    // Under the default limit the same long line is an ordinary input (its error is the
    // problem's own: no fingers).
    let (_, recs, _) = lines_run(format!("{long}\n{good}\n").as_bytes(), None);
    assert_eq!(recs.len(), 2);
    assert!(
        !recs[0]["error"].as_str().unwrap().contains("bytes long"),
        "{}",
        recs[0]
    );
    assert!(recs[1].get("error").is_none());
}
