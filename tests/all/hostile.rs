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

// ---------------------------------------------------------------------------------------------
// Nesting (issue 21 §4): input nested past what a parser's recursion survives is refused with a
// message naming the limit, exit 2 — never "thread 'main' has overflowed its stack" (exit 134).
// The binary runs with the default stacks (the main thread's 8 MiB, RUST_MIN_STACK unset).

/// A run of the binary in `dir`: the exit code, stdout and stderr.
fn run_in(dir: &std::path::Path, args: &[&str]) -> (Option<i32>, String, String) {
    let out = grasp4_in(dir).args(args).output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// `args` in `dir` exits 2 with every one of `words` (the file, the limit) on stderr and no
/// stack overflow.
fn assert_refused(dir: &std::path::Path, args: &[&str], words: &[&str]) -> String {
    let (code, _, err) = run_in(dir, args);
    assert!(!err.contains("overflowed its stack"), "{args:?}: {err}");
    assert_eq!(code, Some(2), "{args:?}: {err}");
    for w in words {
        assert!(err.contains(w), "{args:?}: no {w:?} in {err}");
    }
    err
}

/// `<svg>` with `levels` nested `<g>` around a triangle.
fn nested_groups(levels: usize) -> String {
    format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100">{}<path d="M0 0 L10 0 L10 10 Z"/>{}</svg>"#,
        "<g>".repeat(levels),
        "</g>".repeat(levels)
    )
}

const SVG_LIMIT: &str = "more than 1024 levels deep (the limit)";

/// 100,000 nested `<g>` overflowed the stack inside the XML parser under usvg (roxmltree's
/// recursive descent; 2,000 levels already failed cleanly in usvg, "nodes limit reached"). Now a
/// scan of the bytes refuses more than `svg::MAX_NESTING` = 1,024 levels before any parser
/// runs. 1,000 levels of `<g>` still read, and 1,022 (with the root and the path, 1,024
/// elements inside one another): the real accepted depth; usvg's own limit (1,025) is never
/// the one met. Through `outline`, through `solve` with `outline = "deep.svg"`, and in a batch
/// whose other files still get their records.
#[test]
fn regression_deep_svg_nesting_is_refused_not_a_stack_overflow() {
    use grasp4::import::svg::MAX_NESTING;
    assert_eq!(MAX_NESTING, 1024);
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("deep.svg"), nested_groups(100_000)).unwrap();
    let err = assert_refused(
        dir.path(),
        &["outline", "deep.svg"],
        &["deep.svg", SVG_LIMIT, "nested inside one another", "line 1"],
    );
    assert!(err.len() < 1000, "{err}");
    let e = isvg::read(&nested_groups(100_000), &ImportOptions::default()).unwrap_err();
    assert!(
        matches!(e, ImportError::TooDeep { limit: 1024, .. }),
        "{e:?}"
    );
    // Just inside and just outside.
    for levels in [1_000, MAX_NESTING - 2] {
        let o = isvg::read(&nested_groups(levels), &ImportOptions::default())
            .unwrap_or_else(|e| panic!("{levels}: {e}"));
        assert_eq!(o.vertices.len(), 3);
    }
    let e = isvg::read(&nested_groups(MAX_NESTING - 1), &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, ImportError::TooDeep { .. }), "{e:?}");
    std::fs::write(dir.path().join("ok.svg"), nested_groups(1_000)).unwrap();
    let (code, out, err) = run_in(dir.path(), &["outline", "ok.svg"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("vertices"), "{out}");

    // A problem file whose outline is the deep drawing; and a batch with a good file.
    std::fs::write(
        dir.path().join("part.toml"),
        "outline = \"deep.svg\"\n[[fingers]]\nedge = 0\nat = 0.5\n",
    )
    .unwrap();
    assert_refused(
        dir.path(),
        &["solve", "part.toml"],
        &["deep.svg", SVG_LIMIT],
    );
    let batch = dir.path().join("batch");
    std::fs::create_dir(&batch).unwrap();
    std::fs::write(batch.join("a-deep.svg"), nested_groups(100_000)).unwrap();
    std::fs::write(
        batch.join("b-square.toml"),
        include_str!("../../polygons/square.toml"),
    )
    .unwrap();
    let (code, out, err) = run_in(dir.path(), &["synth", "batch", "--quiet"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(!err.contains("overflowed"), "{err}");
    let recs: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(recs.len(), 2, "{out}");
    assert!(
        recs[0]["error"].as_str().unwrap().contains(SVG_LIMIT),
        "{}",
        recs[0]
    );
    assert!(recs[1].get("error").is_none(), "{}", recs[1]);
}

/// The byte scan counts what the XML parser nests, no more: comments, CDATA sections,
/// processing instructions, attribute values holding `>` and self-closing tags open no level
/// (100,000 of each read), and an entity's replacement text counts where it could be expanded
/// (the DOCTYPE's entities, up to 10 references deep in roxmltree).
#[test]
fn the_svg_depth_scan_skips_what_does_not_nest_and_counts_entities() {
    let triangle = r#"<path d="M0 0 L10 0 L10 10 Z"/>"#;
    let svg = |inner: &str| {
        format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100">{inner}{triangle}</svg>"#
        )
    };
    let many = |s: &str| s.repeat(100_000);
    for inner in [
        format!("<!-- {} -->", many("<g>")),
        format!("<desc><![CDATA[{}]]></desc>", many("<g>")),
        format!("<?pi {} ?>", many("<g>")),
        many("<g/>"),
        many(r#"<g data-x="a > b" data-y='/>'/>"#),
    ] {
        let o = isvg::read(&svg(&inner), &ImportOptions::default())
            .unwrap_or_else(|e| panic!("{}: {e}", &inner[..40]));
        assert_eq!(o.vertices.len(), 3);
    }
    // `>` inside quoted values of nested (not self-closing) groups still nests.
    let deep = format!("{}{}", many(r#"<g data-x="1 > 0">"#), many("</g>"));
    let e = isvg::read(&svg(&deep), &ImportOptions::default()).unwrap_err();
    assert!(e.to_string().contains(SVG_LIMIT), "{e}");
    // An entity holding 5,000 nested groups, expanded in the document.
    let text = format!(
        r#"<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY deep "{}{}">]><svg xmlns="http://www.w3.org/2000/svg" width="100" height="100">&deep;{triangle}</svg>"#,
        "<g>".repeat(5_000),
        "</g>".repeat(5_000)
    );
    let e = isvg::read(&text, &ImportOptions::default()).unwrap_err();
    assert!(
        matches!(&e, ImportError::TooDeep { what, .. } if what.contains("entities")),
        "{e:?}"
    );
    // An ordinary DOCTYPE with entities (Illustrator's) reads.
    let text = format!(
        r#"<!DOCTYPE svg PUBLIC "-//W3C//DTD SVG 1.1//EN" "http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd" [<!ENTITY ns_svg "http://www.w3.org/2000/svg"><!-- [x] --><!ATTLIST svg a CDATA #IMPLIED>]><svg xmlns="&ns_svg;" width="100" height="100"><g><g>{triangle}</g></g></svg>"#
    );
    let o = isvg::read(&text, &ImportOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(o.vertices.len(), 3);
}

/// A chain of `<use>` 100,000 deep (each level a group using the one below): usvg refused it
/// with its "nodes limit reached"; now refused first, naming the limit (a `<use>` puts its target
/// two levels below itself, as usvg counts it), and a chain of 300 still reads.
#[test]
fn a_deep_use_chain_is_refused_naming_the_limit() {
    let leaf = r#"<path d="M0 0 L10 0 L10 10 Z"/>"#;
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("uses.svg"), nested_uses(100_000, 1, leaf)).unwrap();
    assert_refused(
        dir.path(),
        &["outline", "uses.svg"],
        &["uses.svg", SVG_LIMIT, "`<use>`"],
    );
    let o = isvg::read(&nested_uses(300, 1, leaf), &ImportOptions::default()).unwrap();
    assert_eq!(o.vertices.len(), 3);
    let e = isvg::read(&nested_uses(400, 1, leaf), &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, ImportError::TooDeep { .. }), "{e:?}");
}

/// A `<use>` inside the group it uses (usvg dropped that use silently), and three groups using
/// one another in a ring (usvg expanded it until its nodes limit): a circular reference, named,
/// exit 2.
#[test]
fn a_self_referencing_use_is_a_cycle() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("self.svg"),
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100"><g id="a"><use href="#a"/><path d="M0 0 L10 0 L10 10 Z"/></g></svg>"##,
    )
    .unwrap();
    assert_refused(
        dir.path(),
        &["outline", "self.svg"],
        &[
            "self.svg",
            "circular reference: #a → <use>",
            "the limit of 1024 levels",
        ],
    );
    let ring = r##"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink"><g id="a"><use xlink:href="#b"/><path d="M0 0 L4 0 L4 3 Z"/></g><g id="b"><use href=" #c "/></g><g id="c"><use href="#a"/></g></svg>"##;
    let e = isvg::read(ring, &ImportOptions::default()).unwrap_err();
    let ImportError::Cycle { path, .. } = &e else {
        panic!("{e:?}")
    };
    let ids: Vec<&str> = path
        .iter()
        .filter(|p| p.starts_with('#'))
        .map(String::as_str)
        .collect();
    assert_eq!(ids, ["#a", "#b", "#c", "#a"], "{e}");
}

/// Chains of 100,000 references that usvg follows by recursion, one kind each — a clip path
/// clipped by the next, a mask masked by the next, a pattern whose content is filled with the
/// next, a marker whose path carries the next, a filter whose `feImage` shows an element
/// filtered by the next — overflowed the stack inside usvg's conversion (exit 134); and a clip
/// chain given by a `<style>` sheet's rules is followed as usvg follows it (2,000 here). Now
/// each is refused, naming the limit; 300 of each read (a link costs 2 or 3 levels; the
/// conversion runs on a thread of its own with room for the accepted depth, whatever thread
/// calls the reader).
#[test]
fn reference_chains_are_refused_not_a_stack_overflow() {
    let head = r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="100" height="100"><defs>"#;
    let chain = |kind: &str, n: usize| -> String {
        let body: String = (0..n)
            .map(|i| {
                let j = i + 1;
                match kind {
                    "clip" => format!(r#"<clipPath id="c{i}" clip-path="url(#c{j})"><rect width="50" height="50"/></clipPath>"#),
                    "mask" => format!(r#"<mask id="c{i}"><rect width="50" height="50" fill="white" mask="url(#c{j})"/></mask>"#),
                    "pattern" => format!(r#"<pattern id="c{i}" width="5" height="5" patternUnits="userSpaceOnUse"><rect width="2" height="2" fill="url(#c{j})"/></pattern>"#),
                    "marker" => format!(r#"<marker id="c{i}" markerWidth="5" markerHeight="5"><path d="M0 0 L3 0 L3 3" marker-start="url(#c{j})"/></marker>"#),
                    "feImage" => format!(r##"<filter id="c{i}"><feImage xlink:href="#r{j}"/></filter><rect id="r{j}" width="5" height="5" filter="url(#c{j})"/>"##),
                    "css" => format!(r#"<clipPath id="c{i}" class="k{i}"><rect width="50" height="50"/></clipPath>"#),
                    _ => unreachable!(),
                }
            })
            .collect();
        let style: String = if kind == "css" {
            let rules: String = (0..n)
                .map(|i| format!(".k{i}{{clip-path:url(#c{})}}", i + 1))
                .collect();
            format!("<style>{rules}</style>")
        } else {
            String::new()
        };
        let attr = match kind {
            "clip" | "css" => "clip-path",
            "mask" => "mask",
            "pattern" => "fill",
            "marker" => "marker-start",
            _ => "filter",
        };
        format!(
            r#"{head}{style}{body}</defs><path d="M0 0 L10 0 L10 10 Z" {attr}="url(#c0)"/></svg>"#
        )
    };
    let dir = tempfile::tempdir().unwrap();
    for kind in ["clip", "mask", "pattern", "marker", "feImage", "css"] {
        let file = format!("{kind}.svg");
        // (A `<style>` sheet is matched against every element, as usvg matches it: 2,000
        // rules and clip paths, past the limit, keep that quadratic cost low.)
        let n = if kind == "css" { 2_000 } else { 100_000 };
        std::fs::write(dir.path().join(&file), chain(kind, n)).unwrap();
        assert_refused(
            dir.path(),
            &["outline", &file],
            &[&file, SVG_LIMIT, "url(#…)"],
        );
        // 300 deep reads (the outline may be refused for its geometry: a marker's open
        // path, the filtered rects beside the triangle; not for its depth).
        if let Err(
            e @ (ImportError::TooDeep { .. }
            | ImportError::Cycle { .. }
            | ImportError::Parse { .. }),
        ) = isvg::read(&chain(kind, 300), &ImportOptions::default())
        {
            panic!("{kind}: {e}")
        }
    }
}

/// Circular references usvg did not catch: a filter image of an element that the filter
/// filters (usvg recursed without end: exit 134), a pattern whose content inherits the
/// pattern as its `fill` from the pattern's parent (likewise), gradients whose `href`s loop
/// (usvg's `href` walk would loop); and ones it dropped silently (a clip path clipped by
/// itself, through a `<style>` rule): each is a named cycle now, exit 2.
#[test]
fn circular_references_are_refused_not_followed() {
    let svg = |defs: &str, attr: &str| {
        format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="100" height="100"><defs>{defs}</defs><path d="M0 0 L10 0 L10 10 Z" {attr}/></svg>"#
        )
    };
    let cases = [
        (
            "feimage",
            svg(
                r##"<filter id="fa"><feImage xlink:href="#rb"/></filter><filter id="fb"><feImage xlink:href="#ra"/></filter><rect id="ra" width="5" height="5" filter="url(#fa)"/><rect id="rb" width="5" height="5" filter="url(#fb)"/>"##,
                r#"filter="url(#fa)""#,
            ),
            "#fa",
        ),
        (
            "inherited",
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100"><g fill="url(#p)"><pattern id="p" width="5" height="5" patternUnits="userSpaceOnUse"><rect width="2" height="2"/></pattern><path d="M0 0 L10 0 L10 10 Z"/></g></svg>"#
                .to_string(),
            "#p",
        ),
        (
            "gradients",
            svg(
                r##"<linearGradient id="x" xlink:href="#a"/><linearGradient id="a" xlink:href="#b"/><linearGradient id="b" xlink:href="#a"/>"##,
                r#"fill="url(#x)""#,
            ),
            "#a",
        ),
        (
            "css",
            svg(
                r#"<style>#c0 { clip-path: url(#c0) }</style><clipPath id="c0"><rect width="5" height="5"/></clipPath>"#,
                r#"clip-path="url('#c0')""#,
            ),
            "#c0",
        ),
    ];
    let dir = tempfile::tempdir().unwrap();
    for (name, text, id) in cases {
        let file = format!("{name}.svg");
        std::fs::write(dir.path().join(&file), &text).unwrap();
        assert_refused(
            dir.path(),
            &["outline", &file],
            &[&file, "circular reference", id, "the limit of 1024 levels"],
        );
    }
    // A gradient used by the group that holds it is no cycle (its stops draw nothing).
    let text = r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100"><g fill="url(#g)"><linearGradient id="g"><stop offset="0"/></linearGradient><path d="M0 0 L10 0 L10 10 Z"/></g></svg>"#;
    let o = isvg::read(text, &ImportOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(o.vertices.len(), 3);
}

/// An `<image>` is never loaded: usvg loaded the file an `href` names (relative to the current
/// directory) and parsed an SVG in a `data:` URL as a document of its own, past every limit of
/// the reader — a deep SVG behind an image overflowed the stack. Now each image is a placeholder,
/// counted as skipped.
#[test]
fn images_are_not_loaded_so_a_deep_svg_behind_one_is_harmless() {
    let dir = tempfile::tempdir().unwrap();
    let deep = nested_groups(100_000);
    std::fs::write(dir.path().join("deep.svg"), &deep).unwrap();
    // base64 by hand (no crate for it here).
    let b64 = {
        const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        let mut s = String::new();
        for c in deep.as_bytes().chunks(3) {
            let n = (u32::from(c[0]) << 16)
                | (u32::from(*c.get(1).unwrap_or(&0)) << 8)
                | u32::from(*c.get(2).unwrap_or(&0));
            for k in 0..4 {
                if k <= c.len() {
                    s.push(T[(n >> (18 - 6 * k) & 63) as usize] as char);
                } else {
                    s.push('=');
                }
            }
        }
        s
    };
    std::fs::write(
        dir.path().join("images.svg"),
        format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100"><image href="deep.svg" width="10" height="10"/><image href="data:image/svg+xml;base64,{b64}" width="10" height="10"/><path d="M0 0 L10 0 L10 10 Z"/></svg>"#
        ),
    )
    .unwrap();
    let (code, out, err) = run_in(dir.path(), &["outline", "images.svg"]);
    assert!(!err.contains("overflowed"), "{err}");
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("2 image"), "{out}");
}

/// Blocks inserting blocks (`dxf.rs`: the expansion recurses once per level): a block that
/// inserts itself, directly or through another, is a named cycle; 33 blocks nested (the limit is
/// `dxf::MAX_BLOCK_DEPTH` = 32) are refused, 32 read; and nesting that multiplies — ten blocks
/// each inserting the next ten times (10¹⁰ copies), or one array INSERT of 32,767 × 32,767 — is
/// refused before anything is expanded (`dxf::MAX_EXPANDED`), not left to take hours.
#[test]
// The dxf crate's entities have dozens of fields; the test sets the few it means.
#[allow(clippy::field_reassign_with_default)]
fn dxf_block_recursion_and_self_insertion_are_refused() {
    use dxf::entities::{Entity, EntityType, Insert};
    use dxf::{Block, Drawing};
    use grasp4::import::dxf::{MAX_BLOCK_DEPTH, MAX_EXPANDED};
    let square = || {
        crate::drawings::lwpolyline(&[
            [0.0, 0.0, 0.0],
            [10.0, 0.0, 0.0],
            [10.0, 10.0, 0.0],
            [0.0, 10.0, 0.0],
        ])
    };
    let insert = |name: &str, cols: i16| {
        let mut ins = Insert::default();
        ins.name = name.into();
        ins.column_count = cols;
        ins.column_spacing = 20.0;
        Entity::new(EntityType::Insert(ins))
    };
    // Blocks `name → entities`, and the model space inserting the first.
    let drawing = |blocks: Vec<(String, Vec<Entity>)>, top: Entity| {
        let mut d: Drawing = crate::drawings::drawing(Units::Millimeters);
        for (name, entities) in blocks {
            let mut b = Block::default();
            b.name = name;
            b.entities = entities;
            d.add_block(b);
        }
        d.add_entity(top);
        crate::drawings::bytes(&d)
    };
    let chain = |n: usize, fan: usize| {
        let blocks = (0..n)
            .map(|k| {
                let inner = if k + 1 == n {
                    vec![Entity::new(square())]
                } else {
                    (0..fan)
                        .map(|_| insert(&format!("B{}", k + 1), 1))
                        .collect()
                };
                (format!("B{k}"), inner)
            })
            .collect();
        drawing(blocks, insert("B0", 1))
    };
    let dir = tempfile::tempdir().unwrap();
    let self_insert = drawing(
        vec![(
            "SELF".into(),
            vec![Entity::new(square()), insert("SELF", 1)],
        )],
        insert("SELF", 1),
    );
    std::fs::write(dir.path().join("self.dxf"), &self_insert).unwrap();
    assert_refused(
        dir.path(),
        &["outline", "self.dxf"],
        &[
            "self.dxf",
            "circular reference: SELF → SELF",
            "the limit of 32 levels",
        ],
    );
    let ring = drawing(
        vec![
            ("A".into(), vec![insert("B", 1)]),
            ("B".into(), vec![Entity::new(square()), insert("A", 1)]),
        ],
        insert("A", 1),
    );
    let e = idxf::read(&ring, &ImportOptions::default()).unwrap_err();
    assert!(
        matches!(&e, ImportError::Cycle { path, .. } if path == &["A", "B", "A"]),
        "{e:?}"
    );
    assert_eq!(MAX_BLOCK_DEPTH, 32);
    std::fs::write(dir.path().join("deep.dxf"), chain(MAX_BLOCK_DEPTH + 1, 1)).unwrap();
    assert_refused(
        dir.path(),
        &["outline", "deep.dxf"],
        &[
            "deep.dxf",
            "more than 32 levels deep (the limit)",
            "block \"B0\"",
        ],
    );
    let o = idxf::read(&chain(MAX_BLOCK_DEPTH, 1), &ImportOptions::default()).unwrap();
    assert_eq!(o.vertices.len(), 4);
    // Multiplying nesting: refused at once.
    let t = std::time::Instant::now();
    std::fs::write(dir.path().join("fan.dxf"), chain(11, 10)).unwrap();
    assert_refused(
        dir.path(),
        &["outline", "fan.dxf"],
        &[
            "fan.dxf",
            "entities through nested INSERTs and arrays, more than 1000000 (the limit)",
        ],
    );
    let array = drawing(vec![("SQ".into(), vec![Entity::new(square())])], {
        let mut e = insert("SQ", i16::MAX);
        if let EntityType::Insert(i) = &mut e.specific {
            i.row_count = i16::MAX;
            i.row_spacing = 20.0;
        }
        e
    });
    let e = idxf::read(&array, &ImportOptions::default()).unwrap_err();
    assert!(
        matches!(e, ImportError::TooManyCopies { limit, .. } if limit == MAX_EXPANDED),
        "{e:?}"
    );
    assert!(t.elapsed().as_secs() < 30, "{:?}", t.elapsed());
    // 1,000 copies of a square in an array read (as 1,000 parts).
    let ok = drawing(
        vec![("SQ".into(), vec![Entity::new(square())])],
        insert("SQ", 1000),
    );
    let e = idxf::read(&ok, &ImportOptions::default()).unwrap_err();
    assert!(
        matches!(&e, ImportError::SeveralParts { parts } if parts.len() == 1000),
        "{e:?}"
    );
}

/// A problem file nested 100,000 deep — TOML arrays, TOML inline tables, JSON arrays, JSON
/// objects, under keys whose values are read whole (`import`, a `serde_json::Value`) or
/// checked (`synth`) — is refused by the parser's own limit (the toml crate: 80 levels;
/// serde_json: 127), now named in the message (the toml crate's own message quoted the whole
/// 200 kB line), through `solve`, `quality` and `synth`, a `quality` record, and `--lines`;
/// a batch goes on to its other files.
#[test]
fn deep_toml_and_json_problem_files_are_refused_naming_the_limit() {
    let n = 100_000;
    let toml_limit = "more than 80 levels deep";
    let json_limit = "more than 127 levels deep";
    let files = [
        (
            "arrays.toml",
            format!("import = {}{}\n", "[".repeat(n), "]".repeat(n)),
            toml_limit,
        ),
        (
            "tables.toml",
            format!(
                "name = \"t\"\n[synth]\nmargin = {}1{}\n",
                "{a = ".repeat(n),
                "}".repeat(n)
            ),
            toml_limit,
        ),
        (
            "arrays.json",
            format!("{{\"import\": {}{}}}", "[".repeat(n), "]".repeat(n)),
            json_limit,
        ),
        (
            "objects.json",
            format!(
                "{{\"name\": \"o\", \"import\": {}1{}}}",
                "{\"a\": ".repeat(n),
                "}".repeat(n)
            ),
            json_limit,
        ),
    ];
    let dir = tempfile::tempdir().unwrap();
    for (name, text, limit) in &files {
        std::fs::write(dir.path().join(name), text).unwrap();
        for cmd in ["solve", "quality", "synth"] {
            // `quality` skips an `import` value unread (no recursion): JSON `import` is no
            // error there.
            if cmd == "quality" && name.ends_with(".json") {
                continue;
            }
            let err = assert_refused(dir.path(), &[cmd, name], &[name, limit, "(the limit"]);
            assert!(err.len() < 2000, "{cmd} {name}: {} bytes", err.len());
        }
    }
    // A `quality` record nested too deep: the depth is the error, not its `file` key.
    let record = format!(
        "{{\"file\": \"x\", \"fingers\": {}{}}}",
        "[".repeat(n),
        "]".repeat(n)
    );
    std::fs::write(dir.path().join("record.json"), &record).unwrap();
    assert_refused(
        dir.path(),
        &["quality", "record.json"],
        &["record.json", json_limit],
    );
    // `--lines`: the deep line gets an error record, the next line is solved.
    let good = r#"{"fingers":[{"alpha":0,"tau":0.5},{"alpha":2.0944,"tau":0.5},{"alpha":4.18879,"tau":0.5}],"fourth":{"alpha":1.0,"tau_range":[-1,1]}}"#;
    std::fs::write(
        dir.path().join("in.jsonl"),
        format!("{}\n{good}\n", files[2].1),
    )
    .unwrap();
    let (code, out, err) = run_in(dir.path(), &["solve", "--lines", "in.jsonl", "--quiet"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(!err.contains("overflowed"), "{err}");
    let recs: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(recs.len(), 2, "{out}");
    assert!(
        recs[0]["error"].as_str().unwrap().contains(json_limit),
        "{}",
        recs[0]
    );
    assert_eq!(recs[0]["line"], 1);
    assert!(recs[1].get("error").is_none(), "{}", recs[1]);
    // A batch of the deep files and a good one: every file has its record.
    let batch = dir.path().join("batch");
    std::fs::create_dir(&batch).unwrap();
    for (name, text, _) in &files {
        std::fs::write(batch.join(name), text).unwrap();
    }
    std::fs::write(
        batch.join("z-square.toml"),
        include_str!("../../polygons/square.toml"),
    )
    .unwrap();
    let (code, out, err) = run_in(dir.path(), &["solve", "batch", "--quiet", "--jobs", "2"]);
    assert_eq!(code, Some(2), "{err}");
    let recs: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(recs.len(), 5, "{out}");
    for r in &recs[..4] {
        let e = r["error"].as_str().unwrap();
        assert!(e.contains(toml_limit) || e.contains(json_limit), "{r}");
    }
    assert!(recs[4].get("error").is_none(), "{}", recs[4]);
}
