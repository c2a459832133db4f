//! The SVG pictures of `grasp4::plot` (after the paper's Figs. 4 and 5): every generated document
//! is parsed with a real XML parser, its elements are checked against the solution through the
//! axis transforms the panels carry, one picture is rasterised with resvg, and the gallery in
//! docs/ is checked to be up to date.

use std::path::{Path, PathBuf};

use grasp4::method::solver::{Solution, solve};
use grasp4::plot::{PlotInput, curve_axes, object_transform, render};
use grasp4::problem::FourthFinger;
use grasp4::problem::wrench_problem;
use grasp4_testkit::load;
use roxmltree::{Document, Node};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn polygon_files() -> Vec<PathBuf> {
    ["polygons", "paper"]
        .iter()
        .flat_map(|d| load::problem_files(&root().join(d)))
        .collect()
}

/// The shipped files this loader handles, loaded.
fn shipped() -> Vec<(PathBuf, load::Loaded)> {
    let files: Vec<_> = polygon_files()
        .into_iter()
        .filter_map(|p| match load::load(&p) {
            Ok(Some(l)) => Some((p, l)),
            Ok(None) => None,
            Err(e) => panic!("{}: {e}", p.display()),
        })
        .collect();
    assert!(files.len() >= 9, "expected the shipped examples");
    files
}

/// The paper's §IV examples, built directly in wrench mode.
#[allow(clippy::approx_constant)] // the paper's inputs are rounded to 4 decimals (1.5708)
fn paper(case: u8) -> FourthFinger {
    let fixed = match case {
        1 => [(0.0, -0.2), (4.9574, 0.5), (2.7744, 1.0)],
        _ => [(0.0, 0.2), (2.7744, 1.0), (1.5708, 0.4)],
    };
    wrench_problem(&fixed, 4.1123, [-2.4630, -0.1609]).expect("paper example")
}

fn wrench_input<'a>(title: &'a str, p: &'a FourthFinger, s: &'a Solution) -> PlotInput<'a> {
    PlotInput {
        title,
        problem: p,
        solution: s,
        polygon: None,
    }
}

fn by_id<'a, 'i>(doc: &'a Document<'i>, id: &str) -> Vec<Node<'a, 'i>> {
    doc.descendants()
        .filter(|n| n.attribute("id") == Some(id))
        .collect()
}

fn one<'a, 'i>(doc: &'a Document<'i>, id: &str) -> Node<'a, 'i> {
    let v = by_id(doc, id);
    assert_eq!(v.len(), 1, "expected exactly one element with id {id}");
    v[0]
}

fn f(n: Node, attr: &str) -> f64 {
    let v = n
        .attribute(attr)
        .unwrap_or_else(|| panic!("<{}> has no {attr}", n.tag_name().name()));
    v.parse()
        .unwrap_or_else(|_| panic!("{attr}={v:?} is not a number"))
}

fn text_of(n: Node) -> String {
    n.descendants()
        .filter(|d| d.is_text())
        .filter_map(|d| d.text())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The vertices of a path made of `M x y L x y …`.
fn path_points(d: &str) -> Vec<[f64; 2]> {
    let toks: Vec<&str> = d.split_whitespace().collect();
    let mut pts = Vec::new();
    let mut i = 0;
    while i < toks.len() {
        let t = toks[i].trim_start_matches(['M', 'L']);
        let x: f64 = t.parse().expect("x");
        let y: f64 = toks[i + 1].parse().expect("y");
        pts.push([x, y]);
        i += 2;
    }
    pts
}

/// The polyline's y at pixel x (linear interpolation).
fn path_y_at(pts: &[[f64; 2]], x: f64) -> f64 {
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        if (a[0] <= x && x <= b[0]) && b[0] > a[0] {
            return a[1] + (x - a[0]) / (b[0] - a[0]) * (b[1] - a[1]);
        }
    }
    panic!("x = {x} outside the path");
}

/// The curve panel's transform, read back from its attributes (not from the library).
struct Axes {
    tau: [f64; 2],
    dist: [f64; 2],
    x: [f64; 2],
    y: [f64; 2],
}

impl Axes {
    fn read(doc: &Document) -> Axes {
        let g = one(doc, "curve-panel");
        Axes {
            tau: [f(g, "data-tau-min"), f(g, "data-tau-max")],
            dist: [f(g, "data-dist-min"), f(g, "data-dist-max")],
            x: [f(g, "data-left"), f(g, "data-right")],
            y: [f(g, "data-bottom"), f(g, "data-top")],
        }
    }

    fn px(&self, tau: f64, d: f64) -> [f64; 2] {
        [
            self.x[0] + (tau - self.tau[0]) / (self.tau[1] - self.tau[0]) * (self.x[1] - self.x[0]),
            self.y[0]
                + (d - self.dist[0]) / (self.dist[1] - self.dist[0]) * (self.y[1] - self.y[0]),
        ]
    }
}

const PX_TOL: f64 = 0.011;

/// Checks common to every picture; returns the parsed axes.
/// Pictures whose optimum label must cross no curve (the issue's two: D2 was hidden in
/// paper-case3, D1 in the hexagon); elsewhere the placement is the least-covering candidate.
const LABEL_CLEAR: [&str; 3] = ["paper-case3", "hexagon", "square"];

fn check_curve_panel(svg: &str, input: &PlotInput) {
    let doc = Document::parse(svg).expect("well-formed XML");
    let rootn = doc.root_element();
    assert_eq!(rootn.tag_name().name(), "svg");
    assert_eq!(rootn.attribute("viewBox"), Some("0 0 1000 490"));
    let sol = input.solution;
    let axes = Axes::read(&doc);
    // The library's axes are the ones written on the panel.
    let lib = curve_axes(input);
    for k in 0..2 {
        assert!((lib.tau[k] - axes.tau[k]).abs() < 1e-9);
        assert!((lib.dist[k] - axes.dist[k]).abs() < 1e-9);
        assert!((lib.x[k] - axes.x[k]).abs() < 1e-9);
        assert!((lib.y[k] - axes.y[k]).abs() < 1e-9);
    }
    // The window contains R_edge; the distance range contains 0.
    assert!(axes.tau[0] < sol.r_edge.min && axes.tau[1] > sol.r_edge.max);
    assert!(axes.dist[0] <= 0.0 && axes.dist[1] > 0.0);
    // One path per curve, densely sampled, inside the window.
    for name in ["D1", "D2", "D3", "D0", "Q"] {
        let p = one(&doc, &format!("curve-{name}"));
        assert_eq!(p.tag_name().name(), "path");
        let pts = path_points(p.attribute("d").expect("d"));
        assert!(pts.len() >= 400, "curve-{name}: {} points", pts.len());
        assert!((pts[0][0] - axes.x[0]).abs() < PX_TOL);
        assert!((pts.last().unwrap()[0] - axes.x[1]).abs() < PX_TOL);
        assert!(pts.windows(2).all(|w| w[1][0] >= w[0][0]), "x increases");
    }
    // D0 is the horizontal line at the fixed-face distance.
    let d0 = sol.fixed_face.expect("the solver always reports D0");
    let y0 = axes.px(0.0, d0)[1];
    let pts = path_points(one(&doc, "curve-D0").attribute("d").unwrap());
    assert!(pts.iter().all(|p| (p[1] - y0).abs() < PX_TOL), "D0 line");
    // Q never goes below the zero line.
    let yz = axes.px(0.0, 0.0)[1];
    let q = path_points(one(&doc, "curve-Q").attribute("d").unwrap());
    assert!(q.iter().all(|p| p[1] <= yz + PX_TOL), "Q >= 0");
    // R_edge bar at the right place.
    let bar = one(&doc, "band-redge");
    let x0 = axes.px(sol.r_edge.min, 0.0)[0];
    let x1 = axes.px(sol.r_edge.max, 0.0)[0];
    assert!((f(bar, "x") - x0).abs() < PX_TOL);
    assert!((f(bar, "x") + f(bar, "width") - x1).abs() < 2.0 * PX_TOL);
    // R_fc band, clamped to the window.
    match sol.r_fc {
        Some(r) => {
            let band = one(&doc, "band-rfc");
            let lo = r.range.min.max(axes.tau[0]);
            let hi = r.range.max.min(axes.tau[1]);
            assert!((f(band, "x") - axes.px(lo, 0.0)[0]).abs() < PX_TOL);
            assert!((f(band, "x") + f(band, "width") - axes.px(hi, 0.0)[0]).abs() < 2.0 * PX_TOL);
        }
        None => assert!(by_id(&doc, "band-rfc").is_empty()),
    }
    // The optimum marker, or the note.
    if let (true, Some(t)) = (sol.force_closure(), sol.tau()) {
        let m = one(&doc, "optimum");
        assert_eq!(m.tag_name().name(), "circle");
        assert!((f(m, "data-tau") - t).abs() < 1e-6);
        assert!((f(m, "data-q") - sol.quality()).abs() < 1e-6);
        let want = axes.px(t, sol.quality());
        assert!(
            (f(m, "cx") - want[0]).abs() < PX_TOL,
            "cx {} vs {}",
            f(m, "cx"),
            want[0]
        );
        assert!(
            (f(m, "cy") - want[1]).abs() < PX_TOL,
            "cy {} vs {}",
            f(m, "cy"),
            want[1]
        );
        // The thick Q envelope passes exactly through the optimum.
        assert!(
            q.iter()
                .any(|p| (p[0] - want[0]).abs() < PX_TOL && (p[1] - want[1]).abs() < PX_TOL),
            "Q path through the optimum"
        );
        assert_eq!(m.attribute("fill"), Some("#ffffff"));
        let label = text_of(one(&doc, "optimum-label"));
        assert_eq!(
            label,
            format!("\u{3c4}4 = {:.4}, Q = {:.4}", t, sol.quality())
        );
        let fe = one(&doc, "feasible-tau");
        let f0 = sol.feasible.unwrap();
        assert!((f(fe, "x") - axes.px(f0.min, 0.0)[0]).abs() < PX_TOL);
        assert!(by_id(&doc, "note").is_empty());
    } else {
        assert!(by_id(&doc, "optimum").is_empty());
        let note = text_of(one(&doc, "note"));
        let reason = sol.reason().expect("a reason").describe();
        assert_eq!(note, format!("no force closure: {reason}"));
    }
    // The case in the panel title.
    let title = text_of(one(&doc, "curve-title"));
    // Without force closure there is no case (the record's `case` is null).
    match sol.class.filter(|_| sol.force_closure()) {
        Some(c) => assert!(
            title.starts_with(&format!("Case {}", c.case.number())),
            "{title}"
        ),
        None => assert!(!title.contains("Case")),
    }
    assert_eq!(text_of(one(&doc, "x-label")), "\u{3c4}4");
    assert_eq!(text_of(one(&doc, "y-label")), "distance");
    let legend = text_of(one(&doc, "legend"));
    for l in ["D1", "D2", "D3", "D0", "R_fc", "R_edge"] {
        assert!(legend.contains(l), "legend lacks {l}");
    }
    assert_eq!(
        legend.contains("optimum"),
        sol.grasp().is_some(),
        "the legend lists the optimum iff there is one: {legend}"
    );
    // The optimum's label box crosses no curve (every segment of every path is checked).
    if let Some(bg) = by_id(&doc, "optimum-label-bg").first() {
        let r = [
            f(*bg, "x"),
            f(*bg, "y"),
            f(*bg, "x") + f(*bg, "width"),
            f(*bg, "y") + f(*bg, "height"),
        ];
        for name in ["D1", "D2", "D3", "D0", "Q"] {
            let pts = path_points(one(&doc, &format!("curve-{name}")).attribute("d").unwrap());
            let crossing = pts.windows(2).find(|w| {
                // Sampled finely: a point of the segment inside the box.
                (0..=8).any(|k| {
                    let t = k as f64 / 8.0;
                    let p = [
                        w[0][0] + t * (w[1][0] - w[0][0]),
                        w[0][1] + t * (w[1][1] - w[0][1]),
                    ];
                    p[0] > r[0] && p[0] < r[2] && p[1] > r[1] && p[1] < r[3]
                })
            });
            assert!(
                crossing.is_none() || !LABEL_CLEAR.contains(&input.title),
                "{}: the label box {r:?} hides {name} at {crossing:?}",
                input.title
            );
        }
    }
}

/// §IV, Example of Case 1 (Fig. 4): the optimum at the edge end τ4 = −2.4630, Q = D2 = 0.0383.
#[test]
fn paper_case1_picture() {
    let p = paper(1);
    let s = solve(&p);
    let input = wrench_input("paper-case1", &p, &s);
    let svg = render(&input);
    check_curve_panel(&svg, &input);
    let doc = Document::parse(&svg).unwrap();
    assert!(text_of(one(&doc, "curve-title")).starts_with("Case 1"));
    let m = one(&doc, "optimum");
    assert!((f(m, "data-tau") - -2.4630).abs() < 2e-4);
    assert!((f(m, "data-q") - 0.0383).abs() < 2e-4);
    // D2 binds: its curve passes through the marker.
    let d2 = path_points(one(&doc, "curve-D2").attribute("d").unwrap());
    assert!((path_y_at(&d2, f(m, "cx")) - f(m, "cy")).abs() < 0.05);
    // The optimum sits on the left end of the dark segment R_edge ∩ R_fc.
    let fe = one(&doc, "feasible-tau");
    assert!((f(fe, "x") - f(m, "cx")).abs() < PX_TOL);
    // Force space: four force arrows, P_f, the Q_f circle and C23.
    assert!(by_id(&doc, "object-panel").is_empty());
    one(&doc, "force-panel");
    for k in 1..=4 {
        one(&doc, &format!("force-{k}"));
    }
    one(&doc, "force-polygon");
    one(&doc, "unit-circle");
    let qf = one(&doc, "qf-circle");
    assert!((f(qf, "data-q-f") - 0.1826).abs() < 1e-4);
    let r = f(one(&doc, "force-panel"), "data-r");
    assert!((f(qf, "r") - 0.182567 * r).abs() < 0.01);
    one(&doc, "internal-bound");
    let svg_text = svg.as_str();
    assert!(svg_text.contains("C23 = 0.4612"));
    assert!(svg_text.contains("Q_f = 0.1826 (f1 f3)"));
}

/// §IV, Example of Case 3 (Fig. 5): τ4 = −0.9386 (exactly −0.93871), Q = 0.1674 where D2 = D3.
#[test]
fn paper_case3_picture() {
    let p = paper(3);
    let s = solve(&p);
    let input = wrench_input("paper-case3", &p, &s);
    let svg = render(&input);
    check_curve_panel(&svg, &input);
    let doc = Document::parse(&svg).unwrap();
    assert!(text_of(one(&doc, "curve-title")).starts_with("Case 3"));
    let m = one(&doc, "optimum");
    assert!((f(m, "data-tau") - -0.9386).abs() < 2e-4);
    assert!((f(m, "data-q") - 0.1674).abs() < 2e-4);
    for name in ["curve-D2", "curve-D3"] {
        let pts = path_points(one(&doc, name).attribute("d").unwrap());
        assert!(
            (path_y_at(&pts, f(m, "cx")) - f(m, "cy")).abs() < 0.05,
            "{name} through the optimum"
        );
    }
    // D1 is well above (0.3686).
    let axes = Axes::read(&doc);
    let d1 = path_points(one(&doc, "curve-D1").attribute("d").unwrap());
    let want = axes.px(-0.938714, 0.368651)[1];
    assert!((path_y_at(&d1, f(m, "cx")) - want).abs() < 0.5);
    // R_fc is limited: the band has both ends inside the window.
    let band = one(&doc, "band-rfc");
    assert!((f(band, "data-min") - -2.8409).abs() < 2e-4);
    assert!((f(band, "data-max") - -0.4430).abs() < 2e-4);
    assert!(svg.contains("C12 = 0.1826"));
    assert!(svg.contains("Q_f = 0.4665 (f1 f4)"));
}

/// Every shipped problem (polygon mode and the two wrench-mode paper tables): the curve panel,
/// and in polygon mode the object panel through its own transform.
#[test]
fn every_shipped_problem() {
    let mut polygons = 0;
    for (path, l) in shipped() {
        let s = solve(&l.problem);
        let input = l.plot_input(&s);
        let svg = render(&input);
        check_curve_panel(&svg, &input);
        let doc = Document::parse(&svg).unwrap();
        let Some((poly, prep)) = &l.polygon else {
            one(&doc, "force-panel");
            continue;
        };
        polygons += 1;
        let name = path.display();
        let g = one(&doc, "object-panel");
        let (sc, ox, oy) = (f(g, "data-scale"), f(g, "data-ox"), f(g, "data-oy"));
        let map = |p: [f64; 2]| [ox + sc * p[0], oy - sc * p[1]];
        let lib = object_transform(&input).expect("polygon mode");
        assert!((lib.scale - sc).abs() < 1e-9 && (lib.ox - ox).abs() < 1e-9);
        // The polygon, inside the panel, with a label for every vertex and edge.
        let pts: Vec<[f64; 2]> = one(&doc, "object")
            .attribute("points")
            .unwrap()
            .split_whitespace()
            .map(|xy| {
                let (x, y) = xy.split_once(',').unwrap();
                [x.parse().unwrap(), y.parse().unwrap()]
            })
            .collect();
        assert_eq!(pts.len(), poly.len(), "{name}");
        for (p, v) in pts.iter().zip(poly.vertices()) {
            let want = map(*v);
            assert!((p[0] - want[0]).abs() < PX_TOL && (p[1] - want[1]).abs() < PX_TOL);
            assert!(
                p[0] > 0.0 && p[0] < 470.0 && p[1] > 80.0 && p[1] < 450.0,
                "{name}"
            );
        }
        let labels = text_of(one(&doc, "vertex-labels"));
        let edges = text_of(one(&doc, "edge-labels"));
        for i in 0..poly.len() {
            assert!(
                labels.split(' ').any(|t| t == format!("v{i}")),
                "{name}: v{i}"
            );
            assert!(
                edges.split(' ').any(|t| t == format!("e{i}")),
                "{name}: e{i}"
            );
        }
        // Each fixed finger: a dot at its contact and an arrow along the inward normal, pointing
        // at the contact (the finger pushes into the object).
        for (k, c) in prep.contacts.iter().enumerate() {
            let grp = one(&doc, &format!("finger-{}", k + 1));
            let dot = grp
                .descendants()
                .find(|n| n.tag_name().name() == "circle")
                .unwrap();
            let want = map(c.point);
            assert!((f(dot, "cx") - want[0]).abs() < PX_TOL);
            assert!((f(dot, "cy") - want[1]).abs() < PX_TOL);
            let line = grp
                .descendants()
                .find(|n| n.tag_name().name() == "line")
                .unwrap();
            let d = [f(line, "x2") - f(line, "x1"), f(line, "y2") - f(line, "y1")];
            let len = d[0].hypot(d[1]);
            let n = poly.inward_normal(c.edge);
            // Pixel y points down.
            assert!(
                (d[0] / len - n[0]).abs() < 1e-2 && (d[1] / len + n[1]).abs() < 1e-2,
                "{name}: finger {} arrow {d:?} vs inward normal {n:?}",
                k + 1
            );
            let tip = [f(line, "x2"), f(line, "y2")];
            let tail = [f(line, "x1"), f(line, "y1")];
            let dist = |p: [f64; 2]| (p[0] - want[0]).hypot(p[1] - want[1]);
            assert!(dist(tip) < dist(tail));
        }
        // The centre of mass cross is centred on the centre.
        let com = path_points(
            &one(&doc, "center-of-mass")
                .attribute("d")
                .unwrap()
                .replace(['M', 'L'], " "),
        );
        let c = map(prep.center);
        let mid = [0.5 * (com[0][0] + com[1][0]), 0.5 * (com[0][1] + com[1][1])];
        assert!((mid[0] - c[0]).abs() < PX_TOL && (mid[1] - c[1]).abs() < PX_TOL);
        // The feasible segment on the fourth edge and the optimal contact.
        let e4 = prep.fourth.edge;
        let at_of =
            |t: f64| (t - prep.fourth.tau_start) / (prep.fourth.tau_end - prep.fourth.tau_start);
        match s.feasible {
            Some(fe) => {
                let seg = one(&doc, "feasible-segment");
                let (a0, a1) = (at_of(fe.min), at_of(fe.max));
                let ends = [
                    map(poly.point_at(e4, a0.min(a1))),
                    map(poly.point_at(e4, a0.max(a1))),
                ];
                let got = [[f(seg, "x1"), f(seg, "y1")], [f(seg, "x2"), f(seg, "y2")]];
                let close = |p: [f64; 2], q: [f64; 2]| {
                    (p[0] - q[0]).abs() < PX_TOL && (p[1] - q[1]).abs() < PX_TOL
                };
                assert!(
                    (close(got[0], ends[0]) && close(got[1], ends[1]))
                        || (close(got[0], ends[1]) && close(got[1], ends[0])),
                    "{name}: feasible segment {got:?} vs {ends:?}"
                );
            }
            None => assert!(by_id(&doc, "feasible-segment").is_empty()),
        }
        match (s.force_closure(), s.tau()) {
            (true, Some(t)) => {
                let c = one(&doc, "optimal-contact");
                let want = map(poly.point_at(e4, at_of(t)));
                assert!((f(c, "cx") - want[0]).abs() < PX_TOL, "{name}");
                assert!((f(c, "cy") - want[1]).abs() < PX_TOL, "{name}");
                assert_eq!(c.attribute("fill"), Some("#ffffff"));
                assert_eq!(c.attribute("stroke"), Some("#000000"));
            }
            _ => assert!(by_id(&doc, "optimal-contact").is_empty()),
        }
    }
    assert!(polygons >= 7, "polygon-mode examples: {polygons}");
}

/// Without force closure (the four forces do not positively span): curves still drawn, no
/// optimum, the reason in a note.
#[test]
fn no_force_closure_in_wrench_mode() {
    let p = wrench_problem(&[(0.0, 0.1), (0.4, -0.3), (0.8, 0.5)], 1.2, [-1.0, 1.0]).unwrap();
    let s = solve(&p);
    assert!(!s.force_closure());
    let input = wrench_input("no closure", &p, &s);
    let svg = render(&input);
    check_curve_panel(&svg, &input);
    let doc = Document::parse(&svg).unwrap();
    assert!(by_id(&doc, "qf-circle").is_empty());
    assert!(by_id(&doc, "internal-bound").is_empty());
}

/// Text is XML-escaped.
#[test]
fn title_is_escaped() {
    let p = paper(3);
    let s = solve(&p);
    let title = "a <b> & \"c\" 'd'";
    let svg = render(&wrench_input(title, &p, &s));
    let doc = Document::parse(&svg).expect("well-formed despite the title");
    let t = doc
        .descendants()
        .find(|n| n.tag_name().name() == "title")
        .unwrap();
    assert_eq!(text_of(t), title);
    assert!(text_of(one(&doc, "title")).starts_with(title));
}

/// The same input gives the same bytes.
#[test]
fn rendering_is_deterministic() {
    for (_, l) in shipped() {
        let s = solve(&l.problem);
        let a = render(&l.plot_input(&s));
        let s2 = solve(&l.problem);
        let b = render(&l.plot_input(&s2));
        assert_eq!(a, b);
        // Only R_fc's unbounded ends are written as infinite, never a coordinate.
        let rest = a
            .replace("data-max=\"inf\"", "")
            .replace("data-min=\"-inf\"", "");
        assert!(!rest.contains("NaN") && !rest.contains("\"nan\"") && !rest.contains("inf\""));
    }
}

/// A picture rasterised with resvg has ink in both panels, and every picture is valid SVG for
/// resvg's parser.
#[test]
fn resvg_renders_both_panels() {
    let mut opt = resvg::usvg::Options::default();
    opt.fontdb_mut().load_system_fonts();
    for (path, l) in shipped() {
        let s = solve(&l.problem);
        let svg = render(&l.plot_input(&s));
        let tree = resvg::usvg::Tree::from_str(&svg, &opt)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let size = tree.size().to_int_size();
        assert_eq!((size.width(), size.height()), (1000, 490));
        // Rasterise one of each kind: wrench mode, polygon mode, no force closure.
        let stem = path.file_stem().unwrap().to_str().unwrap();
        if !["paper-case3", "l-bracket", "u-channel-slot-no-closure"].contains(&stem) {
            continue;
        }
        let mut pix = resvg::tiny_skia::Pixmap::new(size.width(), size.height()).unwrap();
        resvg::render(
            &tree,
            resvg::tiny_skia::Transform::default(),
            &mut pix.as_mut(),
        );
        // Dark pixels (curves, outlines, arrows) in the left and the right panel.
        let (mut left, mut right) = (0usize, 0usize);
        for (i, p) in pix.pixels().iter().enumerate() {
            let x = i as u32 % size.width();
            let y = i as u32 / size.width();
            if y < 80 {
                continue; // skip the titles
            }
            if p.alpha() > 200 && p.red() < 80 && p.green() < 80 && p.blue() < 80 {
                if x < 470 {
                    left += 1;
                } else {
                    right += 1;
                }
            }
        }
        assert!(
            left > 500 && right > 500,
            "{}: dark pixels {left} / {right}",
            path.display()
        );
        // The background is white.
        let corner = pix.pixel(2, 2).unwrap();
        assert_eq!(
            (corner.red(), corner.green(), corner.blue()),
            (255, 255, 255)
        );
    }
}

/// docs/gallery/<stem>.svg is what `render` draws now (`cargo run --example gallery`
/// regenerates it).
#[test]
fn gallery_is_up_to_date() {
    for (path, l) in shipped() {
        let s = solve(&l.problem);
        let svg = render(&l.plot_input(&s));
        let stem = path.file_stem().unwrap().to_str().unwrap();
        let file = root().join(format!("docs/gallery/{stem}.svg"));
        let shipped = std::fs::read_to_string(&file).unwrap_or_default();
        assert!(
            shipped == svg,
            "{} is stale: run `cargo run --example gallery`",
            file.display()
        );
        let md = std::fs::read_to_string(root().join("docs/gallery.md")).expect("gallery.md");
        assert!(
            md.contains(&format!("(gallery/{stem}.svg)")),
            "gallery.md lacks {stem}"
        );
    }
}

/// The drawings shipped in drawings/ (for users and the `--help` examples) are what
/// the testkit's drawings.rs writes now, and they import.
#[test]
fn shipped_drawings_are_up_to_date() {
    for (name, bytes) in crate::drawings::shipped() {
        let file = root().join("drawings").join(name);
        let shipped = std::fs::read(&file).unwrap_or_default();
        assert!(
            shipped == bytes,
            "{} is stale: run `cargo run --example gallery`",
            file.display()
        );
    }
}

/// docs/gallery/drawing-*.svg are what the drawings of the testkit's drawings.rs give now:
/// imported, synthesised, drawn with their holes.
#[test]
fn gallery_drawings_are_up_to_date() {
    let md = std::fs::read_to_string(root().join("docs/gallery.md")).expect("gallery.md");
    for (stem, svg) in crate::drawings::pictures() {
        let file = root().join(format!("docs/gallery/{stem}.svg"));
        let shipped = std::fs::read_to_string(&file).unwrap_or_default();
        assert!(
            shipped == svg,
            "{} is stale: run `cargo run --example gallery`",
            file.display()
        );
        assert!(
            md.contains(&format!("(gallery/{stem}.svg)")),
            "gallery.md lacks {stem}"
        );
        let doc = Document::parse(&svg).expect("well-formed");
        for id in ["object", "hole-0", "contact-4", "force-4"] {
            assert!(
                doc.descendants().any(|n| n.attribute("id") == Some(id)),
                "{stem}: {id}"
            );
        }
    }
}

/// Random wrench-mode problems (with and without force closure, wide and degenerate edge
/// ranges) always give well-formed pictures with finite coordinates and the marker on the axes.
#[test]
fn random_problems_render_well_formed() {
    let mut rng = crate::rng::Rng::new(0x5eed);
    let mut next = || rng.unit();
    let (mut with, mut without) = (0, 0);
    for k in 0..300 {
        let mut fixed = [(0.0, 0.0); 3];
        for f in &mut fixed {
            *f = (next() * std::f64::consts::TAU, next() * 4.0 - 2.0);
        }
        let lo = next() * 6.0 - 3.0;
        let len = if k % 10 == 0 { 0.0 } else { next() * 4.0 };
        let p = wrench_problem(&fixed, next() * std::f64::consts::TAU, [lo, lo + len]).unwrap();
        let s = solve(&p);
        if s.force_closure() {
            with += 1;
        } else {
            without += 1;
        }
        let input = wrench_input("random", &p, &s);
        let svg = render(&input);
        let doc = Document::parse(&svg).expect("well-formed");
        for name in ["D1", "D2", "D3", "D0", "Q"] {
            one(&doc, &format!("curve-{name}"));
        }
        assert!(!svg.contains("NaN"));
        if let (true, Some(t)) = (s.force_closure(), s.tau()) {
            let m = one(&doc, "optimum");
            let want = Axes::read(&doc).px(t, s.quality());
            assert!((f(m, "cx") - want[0]).abs() < PX_TOL);
            assert!((f(m, "cy") - want[1]).abs() < PX_TOL);
        } else {
            one(&doc, "note");
        }
    }
    assert!(with > 20 && without > 20, "{with} / {without}");
}

/// The object panel marks the plateau (a flat interval of optimal τ4) on the fourth edge, the
/// legend lists only what is drawn ("optimal f4" only with an optimum, "plateau" with one), and
/// the curve panel has a secondary axis with the position `at` along the fourth edge, whose
/// ticks sit where τ4 = τ_start + at (τ_end − τ_start).
#[test]
fn object_marks_plateau_legend_lists_what_is_drawn_and_at_axis_is_placed() {
    let mut seen_plateau = 0;
    for (path, l) in shipped() {
        let s = solve(&l.problem);
        let input = l.plot_input(&s);
        let svg = render(&input);
        let doc = Document::parse(&svg).unwrap();
        let name = path.display().to_string();
        let Some(pp) = &input.polygon else {
            assert!(by_id(&doc, "at-axis").is_empty(), "{name}");
            continue;
        };
        let legend = text_of(one(&doc, "object-legend"));
        assert_eq!(
            legend.contains("optimal f4"),
            s.grasp().is_some(),
            "{name}: {legend}"
        );
        let plateau = s.plateau().filter(|_| s.force_closure());
        assert_eq!(
            legend.contains("plateau"),
            plateau.is_some(),
            "{name}: {legend}"
        );
        match plateau {
            Some(pl) => {
                let seg = one(&doc, "plateau-segment");
                let (a0, a1) = (pp.fourth.at(pl.min), pp.fourth.at(pl.max));
                assert!((f(seg, "data-at-min") - a0.min(a1)).abs() < 1e-6, "{name}");
                assert!((f(seg, "data-at-max") - a0.max(a1)).abs() < 1e-6, "{name}");
                seen_plateau += 1;
            }
            None => assert!(by_id(&doc, "plateau-segment").is_empty(), "{name}"),
        }
        // The secondary axis: each tick's τ is the edge's τ at that fraction, at its x.
        let axes = Axes::read(&doc);
        let axis = one(&doc, "at-axis");
        let ticks: Vec<Node> = axis
            .descendants()
            .filter(|n| n.attribute("class") == Some("at-tick"))
            .collect();
        assert!(ticks.len() >= 2, "{name}: {} at ticks", ticks.len());
        for t in ticks {
            let at = f(t, "data-at");
            let tau = pp.fourth.tau_start + at * (pp.fourth.tau_end - pp.fourth.tau_start);
            assert!((f(t, "data-tau") - tau).abs() < 1e-5, "{name}: at {at}");
            assert!(
                (f(t, "x") - axes.px(tau, 0.0)[0]).abs() < PX_TOL,
                "{name}: at {at}"
            );
        }
    }
    assert!(
        seen_plateau >= 1,
        "some shipped example has a plateau (the hexagon)"
    );
}
