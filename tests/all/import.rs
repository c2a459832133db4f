//! Outlines from drawings (`grasp4::import`): every entity kind, units, blocks, several parts,
//! holes and each bad drawing, on drawings written here.

// The dxf crate's entities have dozens of fields; a test sets the few it means.
#![allow(clippy::field_reassign_with_default)]

use crate::drawings::{self, bracket, bracket_area, circle, dxf_of, line, lwpolyline, on};
use dxf::entities::{Ellipse, Entity, EntityType, Insert, Polyline, Spline, Vertex};
use dxf::enums::Units;
use dxf::{Block, Point, Vector};
use grasp4::import::{ImportError, ImportOptions, Outline, dxf as idxf, svg as isvg};
use grasp4::{ContactSpec, Lambda, Polygon, PolygonProblem, prepare};
use std::f64::consts::PI;

fn read(bytes: &[u8]) -> Outline {
    idxf::read(bytes, &ImportOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn area(v: &[[f64; 2]]) -> f64 {
    let n = v.len();
    0.5 * (0..n)
        .map(|i| v[i][0] * v[(i + 1) % n][1] - v[(i + 1) % n][0] * v[i][1])
        .sum::<f64>()
        .abs()
}

fn perimeter(v: &[[f64; 2]]) -> f64 {
    let n = v.len();
    (0..n)
        .map(|i| (v[(i + 1) % n][0] - v[i][0]).hypot(v[(i + 1) % n][1] - v[i][1]))
        .sum()
}

/// The flattened area is within perimeter × tolerance of the exact one (each chord cuts off a
/// sliver at most `tol` thick).
fn assert_area(o: &Outline, exact: f64) {
    let a = area(&o.vertices);
    let slack = perimeter(&o.vertices) * o.tolerance;
    assert!(
        (a - exact).abs() <= slack,
        "area {a}, exact {exact}, allowed {slack}"
    );
    // And the flattening is not trivially coarse: the tolerance is the default 1e-3 of the size.
    assert!(o.tolerance > 0.0);
}

#[test]
fn the_filleted_bracket_from_lines_and_arcs() {
    let o = read(&dxf_of(Units::Millimeters, bracket(1.0)));
    assert_area(&o, bracket_area());
    assert_eq!(o.units.name(), "millimeters");
    assert_eq!(o.holes.len(), 2, "two mounting holes");
    for h in &o.holes {
        // Each hole is one of the two circles, its vertices on the circle.
        let on_circle = |c: [f64; 2]| {
            h.iter()
                .all(|p| ((p[0] - c[0]).hypot(p[1] - c[1]) - 3.0).abs() < 1e-9)
        };
        assert!(
            on_circle([60.0, 10.0]) || on_circle([10.0, 45.0]),
            "hole {h:?}"
        );
    }
    assert_eq!(o.skipped.get("TEXT"), Some(&1));
    assert_eq!(o.skipped.get("DIMENSION"), Some(&1));
    assert_eq!(o.entities, 14);
    // The default tolerance is relative: 1e-3 of the outline's diagonal (80 × 60 → 100).
    assert!((o.tolerance - 0.1).abs() < 1e-9, "{}", o.tolerance);
    assert!(o.tolerance_relative);
    // Ready for the library, and with far fewer vertices than a naive fine flattening.
    let p = Polygon::new(o.vertices.clone()).unwrap();
    assert!(
        o.vertices.len() > 12 && o.vertices.len() < 80,
        "{}",
        o.vertices.len()
    );
    // No vertex is collinear with its neighbours (the joints of arcs and lines are clean).
    let n = o.vertices.len();
    for i in 0..n {
        let (a, b, c) = (
            o.vertices[(i + n - 1) % n],
            o.vertices[i],
            o.vertices[(i + 1) % n],
        );
        let cr = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        assert!(cr.abs() > 1e-9, "vertex {i} is collinear");
    }
    assert!(p.area() > 0.0);
}

#[test]
fn a_smaller_tolerance_gives_more_vertices_and_a_closer_area() {
    let bytes = dxf_of(Units::Millimeters, bracket(1.0));
    let coarse = read(&bytes);
    let fine = idxf::read(
        &bytes,
        &ImportOptions {
            tolerance: Some(1e-4),
            ..Default::default()
        },
    )
    .unwrap();
    assert!(!fine.tolerance_relative);
    assert_eq!(fine.tolerance, 1e-4);
    assert!(fine.vertices.len() > 3 * coarse.vertices.len());
    assert_area(&fine, bracket_area());
    assert!(
        (area(&fine.vertices) - bracket_area()).abs()
            < (area(&coarse.vertices) - bracket_area()).abs()
    );
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = idxf::read(
            &bytes,
            &ImportOptions {
                tolerance: Some(bad),
                ..Default::default()
            },
        )
        .unwrap_err();
        assert!(matches!(e, ImportError::InvalidTolerance(_)), "{e}");
    }
}

/// Solves one problem on the bracket with fingers given by points (in nominal mm × s), with
/// the outer contour's own centre and λ.
fn bracket_q(o: &Outline, s: f64) -> (f64, [f64; 2]) {
    bracket_q_with(o, s, Lambda::Gyration, None)
}

fn bracket_q_with(
    o: &Outline,
    s: f64,
    lambda: Lambda,
    center: Option<[f64; 2]>,
) -> (f64, [f64; 2]) {
    let polygon = Polygon::new(o.vertices.clone()).unwrap();
    let fourth_edge = polygon
        .locate([40.0 * s, 20.0 * s], None)
        .expect("the top of the bottom bar")
        .0;
    let problem = PolygonProblem {
        polygon: polygon.clone(),
        lambda,
        center,
        fingers: [
            ContactSpec::Point {
                edge: None,
                point: [40.0 * s, 0.0],
            },
            ContactSpec::Point {
                edge: None,
                point: [80.0 * s, 10.0 * s],
            },
            ContactSpec::Point {
                edge: None,
                point: [0.0, 30.0 * s],
            },
        ],
        fourth_edge,
        margin: 0.0,
        separation: 0.0,
        corner_angle: 0.0,
    };
    let prepared = prepare(&problem).unwrap();
    let sol = prepared.solve();
    assert!(sol.force_closure());
    let c = prepared.fourth_contact(&polygon, sol.tau().unwrap());
    (sol.quality(), c.point)
}

#[test]
fn the_same_part_in_millimetres_and_inches_gives_the_same_q_and_scaled_contacts() {
    let mm = read(&dxf_of(Units::Millimeters, bracket(1.0)));
    let inch = read(&dxf_of(Units::Inches, bracket(1.0 / 25.4)));
    assert_eq!(inch.units.name(), "inches");
    assert_eq!(mm.vertices.len(), inch.vertices.len());
    for (a, b) in mm.vertices.iter().zip(&inch.vertices) {
        assert!((a[0] / 25.4 - b[0]).abs() < 1e-12 && (a[1] / 25.4 - b[1]).abs() < 1e-12);
    }
    assert!((mm.tolerance / 25.4 - inch.tolerance).abs() < 1e-15);
    let (q_mm, c_mm) = bracket_q(&mm, 1.0);
    let (q_in, c_in) = bracket_q(&inch, 1.0 / 25.4);
    assert!((q_mm - q_in).abs() <= 1e-12 * q_mm, "{q_mm} vs {q_in}");
    assert!((c_mm[0] / 25.4 - c_in[0]).abs() < 1e-9 && (c_mm[1] / 25.4 - c_in[1]).abs() < 1e-9);
}

#[test]
fn lwpolyline_bulges_make_a_slot() {
    // A 40 × 10 slot: two lines and two half circles (bulge 1), counter-clockwise.
    let slot = lwpolyline(&[
        [0.0, 0.0, 0.0],
        [40.0, 0.0, 1.0],
        [40.0, 10.0, 0.0],
        [0.0, 10.0, 1.0],
    ]);
    let o = read(&dxf_of(Units::Millimeters, vec![on("0", slot)]));
    assert_area(&o, 400.0 + PI * 25.0);
    // The caps bulge outwards: x reaches −5 and 45.
    let xmin = o
        .vertices
        .iter()
        .map(|p| p[0])
        .fold(f64::INFINITY, f64::min);
    let xmax = o
        .vertices
        .iter()
        .map(|p| p[0])
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        (xmin + 5.0).abs() < 1e-9 && (xmax - 45.0).abs() < 1e-9,
        "{xmin} {xmax}"
    );
}

#[test]
fn an_r12_polyline_with_a_negative_bulge_is_read_in_its_coordinates() {
    let mut d = drawings::drawing(Units::Millimeters);
    let mut p = Polyline::default();
    p.set_is_closed(true);
    // A square with its top edge bulging inwards (clockwise half circle of radius 5 below
    // y = 20, walking from (20, 20) to (0, 20)... a bulge of −0.5 is a shallower arc).
    for (x, y, b) in [
        (0.0, 0.0, 0.0),
        (20.0, 0.0, 0.0),
        (20.0, 20.0, -0.5),
        (0.0, 20.0, 0.0),
    ] {
        let mut v = Vertex::new(Point::new(x, y, 0.0));
        v.bulge = b;
        p.add_vertex(&mut d, v);
    }
    d.add_entity(Entity::new(EntityType::Polyline(p)));
    let o = read(&drawings::bytes(&d));
    // The bulge −0.5: angle θ = 4 atan(0.5), chord 20; the segment's area is removed.
    let theta = 4.0 * 0.5f64.atan();
    let r = 10.0 / (theta / 2.0).sin();
    let segment = 0.5 * r * r * (theta - theta.sin());
    assert_area(&o, 400.0 - segment);
    assert!(o.vertices.iter().all(|p| p[1] <= 20.0 + 1e-9));
}

#[test]
fn a_rational_spline_circle_and_an_ellipse() {
    // A full circle of radius 10 as a rational quadratic NURBS of 9 control points.
    let w = std::f64::consts::FRAC_1_SQRT_2;
    let mut s = Spline::default();
    s.degree_of_curve = 2;
    s.set_is_rational(true);
    s.knot_values = vec![
        0.0, 0.0, 0.0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1.0, 1.0, 1.0,
    ];
    let cp = [
        (10.0, 0.0),
        (10.0, 10.0),
        (0.0, 10.0),
        (-10.0, 10.0),
        (-10.0, 0.0),
        (-10.0, -10.0),
        (0.0, -10.0),
        (10.0, -10.0),
        (10.0, 0.0),
    ];
    s.control_points = cp.iter().map(|&(x, y)| Point::new(x, y, 0.0)).collect();
    s.weight_values = (0..9).map(|i| if i % 2 == 1 { w } else { 1.0 }).collect();
    let o = read(&dxf_of(
        Units::Millimeters,
        vec![Entity::new(EntityType::Spline(s))],
    ));
    assert_area(&o, PI * 100.0);
    for p in &o.vertices {
        assert!(
            (p[0].hypot(p[1]) - 10.0).abs() < 1e-9,
            "{p:?} is not on the circle"
        );
    }
    // An ellipse with semi-axes 30 (along (3, 4)/5) and 12, rotated.
    let mut e = Ellipse::default();
    e.center = Point::new(5.0, 5.0, 0.0);
    e.major_axis = Vector::new(18.0, 24.0, 0.0);
    e.minor_axis_ratio = 0.4;
    e.start_parameter = 0.0;
    e.end_parameter = 2.0 * PI;
    let o = read(&dxf_of(
        Units::Millimeters,
        vec![Entity::new(EntityType::Ellipse(e))],
    ));
    assert_area(&o, PI * 30.0 * 12.0);
}

#[test]
fn a_half_ellipse_closed_by_a_line_and_a_mirrored_arc() {
    let mut e = Ellipse::default();
    e.major_axis = Vector::new(20.0, 0.0, 0.0);
    e.minor_axis_ratio = 0.5;
    e.start_parameter = 0.0;
    e.end_parameter = PI;
    let ents = vec![
        Entity::new(EntityType::Ellipse(e)),
        Entity::new(line([-20.0, 0.0], [20.0, 0.0])),
    ];
    let o = read(&dxf_of(Units::Unitless, ents));
    assert_eq!(o.units.name(), "unitless");
    assert_area(&o, PI * 20.0 * 10.0 / 2.0);
    assert!(o.vertices.iter().all(|p| p[1] >= -1e-9));
    // An ARC with extrusion (0, 0, −1): its OCS x axis points along −x, so centre (10, 0) and
    // angles 0°..180° draw the upper half circle about (−10, 0), from (−20, 0) to (0, 0).
    let mut a = dxf::entities::Arc::new(Point::new(10.0, 0.0, 0.0), 10.0, 0.0, 180.0);
    a.normal = Vector::new(0.0, 0.0, -1.0);
    let ents = vec![
        Entity::new(EntityType::Arc(a)),
        Entity::new(line([-20.0, 0.0], [0.0, 0.0])),
    ];
    let o = read(&dxf_of(Units::Unitless, ents));
    assert_area(&o, PI * 50.0);
    let xs: Vec<f64> = o.vertices.iter().map(|p| p[0]).collect();
    assert!(
        xs.iter().all(|&x| (-20.0 - 1e-9..=1e-9).contains(&x)),
        "{xs:?}"
    );
    assert!(o.vertices.iter().all(|p| p[1] >= -1e-9));
}

#[test]
fn inserted_blocks_are_expanded_with_scale_rotation_base_point_and_arrays() {
    // The bracket in a block with base point (10, 5); inserted at (100, 50), scale 2 × 2,
    // rotated 90°. The outline must be the directly drawn bracket mapped the same way.
    let mut d = drawings::drawing(Units::Millimeters);
    let mut b = Block::default();
    b.name = "BRACKET".into();
    b.base_point = Point::new(10.0, 5.0, 0.0);
    b.entities = bracket(1.0)
        .into_iter()
        .map(|mut e| {
            e.common.layer = "0".into();
            e
        })
        .collect();
    d.add_block(b);
    let mut ins = Insert::default();
    ins.name = "BRACKET".into();
    ins.location = Point::new(100.0, 50.0, 0.0);
    ins.x_scale_factor = 2.0;
    ins.y_scale_factor = 2.0;
    ins.rotation = 90.0;
    let mut e = Entity::new(EntityType::Insert(ins));
    e.common.layer = "CUT".into();
    d.add_entity(e);
    let bytes = drawings::bytes(&d);
    // Layer 0 inside the block takes the INSERT's layer.
    let o = idxf::read(
        &bytes,
        &ImportOptions {
            layer: Some("cut".into()),
            ..Default::default()
        },
    )
    .unwrap();
    let direct = read(&dxf_of(Units::Millimeters, bracket(1.0)));
    let map = |p: [f64; 2]| {
        let (x, y) = (2.0 * (p[0] - 10.0), 2.0 * (p[1] - 5.0));
        [100.0 - y, 50.0 + x]
    };
    assert_eq!(o.vertices.len(), direct.vertices.len());
    for (a, b) in o.vertices.iter().zip(&direct.vertices) {
        let m = map(*b);
        assert!(
            (a[0] - m[0]).abs() < 1e-9 && (a[1] - m[1]).abs() < 1e-9,
            "{a:?} vs {m:?}"
        );
    }
    assert_eq!(o.holes.len(), 2);
    assert_eq!(o.skipped.get("TEXT"), Some(&1));

    // A 1 × 3 array of a nested block (a block inserting a block of a square) is three parts.
    let mut d = drawings::drawing(Units::Millimeters);
    let mut sq = Block::default();
    sq.name = "SQ".into();
    sq.entities = vec![Entity::new(lwpolyline(&[
        [0.0, 0.0, 0.0],
        [10.0, 0.0, 0.0],
        [10.0, 10.0, 0.0],
        [0.0, 10.0, 0.0],
    ]))];
    d.add_block(sq);
    let mut outer = Block::default();
    outer.name = "OUTER".into();
    let mut inner = Insert::default();
    inner.name = "SQ".into();
    outer.entities = vec![Entity::new(EntityType::Insert(inner))];
    d.add_block(outer);
    let mut ins = Insert::default();
    ins.name = "OUTER".into();
    ins.column_count = 3;
    ins.column_spacing = 20.0;
    d.add_entity(Entity::new(EntityType::Insert(ins)));
    let e = idxf::read(&drawings::bytes(&d), &ImportOptions::default()).unwrap_err();
    let ImportError::SeveralParts { parts } = &e else {
        panic!("{e}")
    };
    assert_eq!(parts.len(), 3);
    let mut xs: Vec<f64> = parts.iter().map(|p| p.min[0]).collect();
    xs.sort_by(f64::total_cmp);
    assert_eq!(xs, vec![0.0, 20.0, 40.0]);

    // An INSERT of a block that does not exist.
    let mut ins = Insert::default();
    ins.name = "NOPE".into();
    let e = idxf::read(
        &dxf_of(
            Units::Millimeters,
            vec![Entity::new(EntityType::Insert(ins))],
        ),
        &ImportOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("\"NOPE\""), "{e}");
}

fn square(x: f64, y: f64, s: f64) -> Vec<Entity> {
    vec![
        Entity::new(line([x, y], [x + s, y])),
        Entity::new(line([x + s, y], [x + s, y + s])),
        Entity::new(line([x + s, y + s], [x, y + s])),
        Entity::new(line([x, y + s], [x, y])),
    ]
}

#[test]
fn several_parts_need_part_and_are_listed_with_boxes_and_areas() {
    let mut ents = square(0.0, 0.0, 10.0);
    ents.extend(square(30.0, 0.0, 20.0));
    ents.push(Entity::new(circle([40.0, 10.0], 5.0)));
    let bytes = dxf_of(Units::Millimeters, ents);
    let e = idxf::read(&bytes, &ImportOptions::default()).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("2 disjoint parts"), "{msg}");
    assert!(
        msg.contains("part 0: x 30 to 50, y 0 to 20, area 400, 1 hole"),
        "{msg}"
    );
    assert!(
        msg.contains("part 1: x 0 to 10, y 0 to 10, area 100, 0 holes"),
        "{msg}"
    );
    let big = idxf::read(
        &bytes,
        &ImportOptions {
            part: Some(0),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(big.holes.len(), 1);
    assert_eq!(big.parts.len(), 2);
    let small = idxf::read(
        &bytes,
        &ImportOptions {
            part: Some(1),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(small.part, 1);
    assert_eq!(small.vertices.len(), 4);
    assert!(small.holes.is_empty());
    let e = idxf::read(
        &bytes,
        &ImportOptions {
            part: Some(2),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(
        matches!(e, ImportError::PartOutOfRange { part: 2, .. }),
        "{e}"
    );
}

#[test]
fn lines_split_in_two_and_drawn_twice_leave_no_extra_vertex() {
    let mut ents = vec![
        Entity::new(line([0.0, 0.0], [5.0, 0.0])),
        Entity::new(line([5.0, 0.0], [10.0, 0.0])),
        Entity::new(line([10.0, 0.0], [10.0, 10.0])),
        Entity::new(line([10.0, 10.0], [0.0, 10.0])),
        Entity::new(line([0.0, 10.0], [0.0, 0.0])),
    ];
    // The right side drawn twice, once backwards.
    ents.push(Entity::new(line([10.0, 10.0], [10.0, 0.0])));
    let o = read(&dxf_of(Units::Millimeters, ents));
    assert_eq!(o.vertices.len(), 4, "{:?}", o.vertices);
    assert_eq!(o.skipped.get("duplicate LINE"), Some(&1));
}

#[test]
fn an_open_contour_says_where_and_how_big_the_gap_is() {
    let ents = vec![
        Entity::new(line([0.0, 0.0], [10.0, 0.0])),
        Entity::new(line([10.0, 0.0], [10.0, 10.0])),
        Entity::new(line([10.0, 10.0], [0.0, 10.0])),
        Entity::new(line([0.0, 10.0], [0.0, 0.05])),
    ];
    let e = idxf::read(
        &dxf_of(Units::Millimeters, ents.clone()),
        &ImportOptions::default(),
    )
    .unwrap_err();
    let ImportError::OpenContour { gap, .. } = &e else {
        panic!("{e}")
    };
    assert!((gap.unwrap() - 0.05).abs() < 1e-12);
    let msg = e.to_string();
    assert!(
        msg.contains("open contour") && msg.contains("a gap of 0.05"),
        "{msg}"
    );
    // A gap tolerance above the gap joins it.
    let o = idxf::read(
        &dxf_of(Units::Millimeters, ents),
        &ImportOptions {
            gap: Some(0.1),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(o.gap_tolerance, 0.1);
    assert_eq!(o.vertices.len(), 4);
}

#[test]
fn branches_and_crossing_contours_are_errors() {
    let mut ents = square(0.0, 0.0, 10.0);
    ents.push(Entity::new(line([10.0, 10.0], [20.0, 20.0])));
    ents.push(Entity::new(line([20.0, 20.0], [10.0, 10.0 + 1e-3])));
    let e = idxf::read(&dxf_of(Units::Millimeters, ents), &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, ImportError::Branch { count: 3, .. }), "{e}");

    let ents = vec![
        Entity::new(circle([0.0, 0.0], 10.0)),
        Entity::new(circle([15.0, 0.0], 10.0)),
    ];
    let e = idxf::read(&dxf_of(Units::Millimeters, ents), &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, ImportError::Crossing { .. }), "{e}");
    assert!(e.to_string().starts_with("crossing contours"), "{e}");

    // A bow tie (one self-crossing polyline).
    let ents = vec![Entity::new(lwpolyline(&[
        [0.0, 0.0, 0.0],
        [10.0, 10.0, 0.0],
        [10.0, 0.0, 0.0],
        [0.0, 10.0, 0.0],
    ]))];
    let e = idxf::read(&dxf_of(Units::Millimeters, ents), &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, ImportError::BadContour { .. }), "{e}");
}

#[test]
fn layers_empty_or_missing_and_skipped_entities_are_named() {
    let mut ents: Vec<Entity> = square(0.0, 0.0, 10.0);
    for e in &mut ents {
        e.common.layer = "Outline".into();
    }
    ents.push(on("NOTES", line([50.0, 0.0], [60.0, 0.0])));
    let bytes = dxf_of(Units::Millimeters, ents);
    let e = idxf::read(
        &bytes,
        &ImportOptions {
            layer: Some("CUT".into()),
            ..Default::default()
        },
    )
    .unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("layer \"CUT\" is empty or missing"), "{msg}");
    assert!(msg.contains("NOTES") && msg.contains("Outline"), "{msg}");
    let o = idxf::read(
        &bytes,
        &ImportOptions {
            layer: Some("outline".into()),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(o.vertices.len(), 4);
    // Without a layer the stray LINE on NOTES is an open contour.
    assert!(matches!(
        idxf::read(&bytes, &ImportOptions::default()),
        Err(ImportError::OpenContour { .. })
    ));

    // A HATCH (which the dxf crate does not read) and MTEXT are counted, not dropped silently.
    let mut ents = square(0.0, 0.0, 10.0);
    ents.push(Entity::new(EntityType::MText(Default::default())));
    let text = String::from_utf8(dxf_of(Units::Millimeters, ents)).unwrap();
    let at = text
        .find("\r\n  0\r\nLINE")
        .or_else(|| text.find("\n  0\nLINE"))
        .unwrap();
    let nl = if text.contains("\r\n") { "\r\n" } else { "\n" };
    let hatch = format!("{nl}  0{nl}HATCH{nl}  8{nl}0{nl}");
    let with_hatch = format!("{}{}{}", &text[..at], hatch.trim_end(), &text[at..]);
    let o = read(with_hatch.as_bytes());
    assert_eq!(o.skipped.get("HATCH"), Some(&1), "{:?}", o.skipped);
    assert_eq!(o.skipped.get("MTEXT"), Some(&1), "{:?}", o.skipped);
    assert_eq!(o.vertices.len(), 4);

    // Only text: no closed shape.
    let e = idxf::read(
        &dxf_of(
            Units::Millimeters,
            vec![Entity::new(EntityType::MText(Default::default()))],
        ),
        &ImportOptions::default(),
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("no closed shape") && e.to_string().contains("1 MTEXT"),
        "{e}"
    );
}

#[test]
fn a_binary_dxf_is_refused_before_the_crate_reads_it_and_garbage_is_a_parse_error() {
    let mut d = drawings::drawing(Units::Millimeters);
    for e in bracket(1.0) {
        d.add_entity(e);
    }
    let mut bin = Vec::new();
    d.save_binary(&mut bin).unwrap();
    assert!(bin.starts_with(b"AutoCAD Binary DXF"));
    // The ASCII drawing reads; the same drawing in binary is refused, whatever follows the
    // sentinel (the crate never sees it).
    read(&drawings::bytes(&d));
    for bytes in [
        bin.clone(),
        bin[..40].to_vec(),
        b"AutoCAD Binary DXF\r\n\x1a\0".to_vec(),
    ] {
        let e = idxf::read(&bytes, &ImportOptions::default()).unwrap_err();
        assert_eq!(e, ImportError::BinaryDxf);
        assert!(
            e.to_string().contains("binary DXF") && e.to_string().contains("ASCII"),
            "{e}"
        );
    }
    for bad in [
        &b"not a drawing at all"[..],
        &b"  0\nSECTION\n  2\nENTITIES\n  0\nLINE\n 10\nx\n"[..],
    ] {
        let e = idxf::read(bad, &ImportOptions::default()).unwrap_err();
        assert!(
            matches!(e, ImportError::Parse { format: "DXF", .. })
                || matches!(e, ImportError::NoGeometry { .. }),
            "{e}"
        );
    }
    // On the command line: exit 2, the file named, what to do said.
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("bin.dxf");
    std::fs::write(&f, &bin).unwrap();
    for cmd in [&["outline"][..], &["synth"][..]] {
        let out = grasp4().args(cmd).arg(&f).output().unwrap();
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("bin.dxf") && err.contains("binary DXF"),
            "{err}"
        );
    }
}

/// A drawing's text with raw entities spliced in before its first LINE (entities the crate's
/// writer cannot write: a HATCH, an R12 DIMENSION without a subclass marker).
fn splice_before_first_line(bytes: &[u8], raw: &[&str]) -> Vec<u8> {
    let text = String::from_utf8(bytes.to_vec()).unwrap();
    let nl = if text.contains("\r\n") { "\r\n" } else { "\n" };
    let at = text.find(&format!("{nl}  0{nl}LINE")).unwrap();
    let mut extra = String::new();
    for r in raw {
        extra.push_str(&r.replace('\n', nl));
    }
    format!("{}{nl}{}{}", &text[..at], extra.trim_end(), &text[at..]).into_bytes()
}

#[test]
fn every_skipped_entity_kind_is_counted_under_its_own_name() {
    use dxf::entities::{ModelPoint, RotatedDimension, Solid, Text};
    let mut ents = square(0.0, 0.0, 10.0);
    ents.push(Entity::new(EntityType::Text(Text::default())));
    ents.push(Entity::new(EntityType::Text(Text::default())));
    ents.push(Entity::new(EntityType::MText(Default::default())));
    ents.push(Entity::new(EntityType::RotatedDimension(
        RotatedDimension::default(),
    )));
    ents.push(Entity::new(EntityType::ModelPoint(ModelPoint::default())));
    ents.push(Entity::new(EntityType::Solid(Solid::default())));
    let bytes = splice_before_first_line(
        &dxf_of(Units::Millimeters, ents),
        &[
            "  0\nHATCH\n  8\n0\n",
            "  0\nHATCH\n  8\n0\n",
            // R12: no subclass marker; the dxf crate drops it without a word.
            "  0\nDIMENSION\n  8\n0\n  2\n*D1\n 70\n0\n",
            "  0\nWIPEOUT_UNKNOWN_KIND\n  8\n0\n",
        ],
    );
    let o = read(&bytes);
    assert_eq!(o.vertices.len(), 4);
    let want: &[(&str, usize)] = &[
        ("TEXT", 2),
        ("MTEXT", 1),
        ("DIMENSION", 2),
        ("HATCH", 2),
        ("POINT", 1),
        ("SOLID", 1),
        ("WIPEOUT_UNKNOWN_KIND", 1),
    ];
    for (k, n) in want {
        assert_eq!(o.skipped.get(*k), Some(n), "{k}: {:?}", o.skipped);
    }
    assert_eq!(o.skipped.len(), want.len(), "{:?}", o.skipped);
    // The note names them all.
    let note = grasp4::import::skipped_note(&o.skipped);
    assert!(
        note.contains("2 DIMENSION") && note.contains("2 HATCH"),
        "{note}"
    );
    // On another layer they are not counted (they are not on the layer read).
    let mut ents = square(0.0, 0.0, 10.0);
    for e in &mut ents {
        e.common.layer = "CUT".into();
    }
    ents.push(on("NOTES", EntityType::Text(Text::default())));
    let bytes = splice_before_first_line(
        &dxf_of(Units::Millimeters, ents),
        &[
            "  0\nDIMENSION\n  8\nNOTES\n 70\n0\n",
            "  0\nHATCH\n  8\nCUT\n",
        ],
    );
    let o = idxf::read(
        &bytes,
        &ImportOptions {
            layer: Some("cut".into()),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(
        o.skipped
            .iter()
            .map(|(k, n)| (k.as_str(), *n))
            .collect::<Vec<_>>(),
        vec![("HATCH", 1)]
    );
}

#[test]
fn svg_rect_circle_ellipse_and_a_transformed_path_with_arcs() {
    let o = isvg::read(&drawings::plate_svg(), &ImportOptions::default()).unwrap();
    // usvg turns arcs into cubics; they are within its own accuracy of the circle.
    let exact = 120.0 * 80.0 - (4.0 - PI) * 100.0;
    let a = area(&o.vertices);
    assert!((a - exact).abs() < 1e-3 * exact, "{a} vs {exact}");
    assert_eq!(o.holes.len(), 3);
    assert_eq!(o.units.name(), "px");
    assert_eq!(o.skipped.get("text"), Some(&1), "{:?}", o.skipped);
    let mut hole_areas: Vec<f64> = o.holes.iter().map(|h| area(h)).collect();
    hole_areas.sort_by(f64::total_cmp);
    let mut exact: Vec<f64> = vec![PI * 144.0, PI * 14.0 * 7.0, 200.0 + PI * 25.0];
    exact.sort_by(f64::total_cmp);
    // Holes are flattened to 1e-3 of their own diagonal: within perimeter × tolerance ≈ 0.7 %.
    for (a, e) in hole_areas.iter().zip(&exact) {
        assert!((a - e).abs() < 7e-3 * e, "{a} vs {e}");
    }
    // y is turned upwards: the circle hole at SVG y = 50 of a 100-high canvas stays at 50, the
    // ellipse at y = 30 moves to 70.
    let c = |h: &Vec<[f64; 2]>| {
        let n = h.len() as f64;
        [
            h.iter().map(|p| p[0]).sum::<f64>() / n,
            h.iter().map(|p| p[1]).sum::<f64>() / n,
        ]
    };
    assert!(
        o.holes
            .iter()
            .any(|h| (c(h)[0] - 85.0).abs() < 0.5 && (c(h)[1] - 70.0).abs() < 0.5)
    );
    Polygon::new(o.vertices.clone()).unwrap();

    // A layer is an element id.
    let e = isvg::read(
        &drawings::plate_svg(),
        &ImportOptions {
            layer: Some("nope".into()),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("\"nope\" is empty or missing") && e.to_string().contains("cut"),
        "{e}"
    );
    let o2 = isvg::read(
        &drawings::plate_svg(),
        &ImportOptions {
            layer: Some("cut".into()),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(o2.vertices, o.vertices);
}

#[test]
fn svg_without_a_closed_shape_and_bad_svg_are_errors() {
    let open = r#"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10">
        <path d="M 0 0 L 10 0 L 10 10" stroke="black" fill="none"/></svg>"#;
    let e = isvg::read(open, &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, ImportError::OpenContour { .. }), "{e}");
    let text = r#"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10"><text x="1" y="5">hi</text></svg>"#;
    let e = isvg::read(text, &ImportOptions::default()).unwrap_err();
    assert!(e.to_string().contains("no closed shape"), "{e}");
    let e = isvg::read("<svg", &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, ImportError::Parse { format: "SVG", .. }), "{e}");
    // A polygon element and a polyline closed by its own points.
    let poly = r#"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10">
        <polygon points="0,0 10,0 10,10 0,10" fill="gray"/></svg>"#;
    let o = isvg::read(poly, &ImportOptions::default()).unwrap();
    assert_eq!(o.vertices.len(), 4);
    assert!((area(&o.vertices) - 100.0).abs() < 1e-9);
}

/// A DOCTYPE (Illustrator and older Inkscape write one) used to make this reader's own XML
/// parse fail while usvg, which allows it, read the drawing: `width="100mm"` was ignored (the
/// coordinates came out in pixels, reported as `px`), the text was not counted and the arc
/// budget was skipped. Now the XML is parsed once, as usvg parses it.
#[test]
fn regression_svg_with_a_doctype_keeps_its_millimetres_its_text_and_its_arc_budget() {
    let doctype = "<?xml version=\"1.0\" standalone=\"no\"?>\n<!DOCTYPE svg PUBLIC \
                   \"-//W3C//DTD SVG 1.1//EN\" \
                   \"http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd\">\n";
    let text = format!(
        "{doctype}<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"100mm\" height=\"50mm\" \
         viewBox=\"0 0 100 50\"><rect x=\"10\" y=\"10\" width=\"50\" height=\"20\"/>\
         <text x=\"1\" y=\"5\">T</text></svg>"
    );
    let o = isvg::read(&text, &ImportOptions::default()).unwrap();
    assert_eq!(o.units.name(), "millimeters");
    // 1 user unit = 1 mm: the 50 × 20 rect is 1,000 mm², from x 10 to 60 and (y turned
    // upwards, y' = 50 − y) from y 20 to 40.
    assert!(
        (area(&o.vertices) - 1000.0).abs() < 1e-3,
        "{:?}",
        o.vertices
    );
    assert_eq!(o.skipped.get("text"), Some(&1), "{:?}", o.skipped);
    let arc = include_str!("../../fuzz/seeds/svg-timeout-1ebcb205.svg.txt");
    let e = isvg::read(&format!("{doctype}{arc}"), &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, ImportError::TooManyPoints { .. }), "{e:?}");
}

/// The plate of `plate_svg` in another document: root `width`/`height` (an empty one left
/// out), an optional viewBox, and a transform on the drawing's group.
fn plate_in(width: &str, height: &str, view_box: Option<&str>, transform: &str) -> String {
    let body = drawings::plate_svg();
    let start = body.find("<g id=\"cut\"").unwrap();
    let end = body.rfind("</svg>").unwrap();
    let vb = view_box
        .map(|v| format!(" viewBox=\"{v}\""))
        .unwrap_or_default();
    let attr = |name: &str, v: &str| {
        if v.is_empty() {
            String::new()
        } else {
            format!(" {name}=\"{v}\"")
        }
    };
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\"{}{}{vb}>\n\
         <g transform=\"{transform}\">{}</g>\n</svg>",
        attr("width", width),
        attr("height", height),
        &body[start..end]
    )
}

/// Solves one problem on the plate with fingers given by points (in nominal plate units × s):
/// the bottom, the right and the left side, the fourth on the top.
fn plate_q(o: &Outline, s: f64) -> (f64, [f64; 2]) {
    let polygon = Polygon::new(o.vertices.clone()).unwrap();
    // The nearest boundary point (usvg's single precision leaves the straight sides a few
    // 1e-7 of the size off the nominal lines): the edge and the fraction along it.
    let nearest = |q: [f64; 2]| -> (usize, f64) {
        (0..polygon.len())
            .map(|i| {
                let (a, b) = polygon.edge(i);
                let d = [b[0] - a[0], b[1] - a[1]];
                let t = (((q[0] - a[0]) * d[0] + (q[1] - a[1]) * d[1])
                    / (d[0] * d[0] + d[1] * d[1]))
                    .clamp(0.0, 1.0);
                let e = [a[0] + t * d[0] - q[0], a[1] + t * d[1] - q[1]];
                (e[0].hypot(e[1]), i, t)
            })
            .min_by(|x, y| x.0.total_cmp(&y.0))
            .map(|(_, i, t)| (i, t))
            .unwrap()
    };
    let fourth_edge = nearest([60.0 * s, 90.0 * s]).0;
    let p = |x: f64, y: f64| {
        let (edge, at) = nearest([x * s, y * s]);
        ContactSpec::At { edge, at }
    };
    let problem = PolygonProblem {
        polygon: polygon.clone(),
        lambda: Lambda::Gyration,
        center: None,
        fingers: [p(70.0, 10.0), p(130.0, 45.0), p(10.0, 55.0)],
        fourth_edge,
        margin: 0.0,
        separation: 0.0,
        corner_angle: 20f64.to_radians(),
    };
    let prepared = prepare(&problem).unwrap();
    let sol = prepared.solve();
    assert!(sol.force_closure());
    let c = prepared.fourth_contact(&polygon, sol.tau().unwrap());
    (sol.quality(), c.point)
}

#[test]
fn svg_physical_units_are_converted_and_reported_and_q_is_the_same_in_every_unit() {
    let px_per_mm = 96.0 / 25.4;
    // (width, height, viewBox, transform, reported unit, plate units per reported unit).
    type Family<'a> = (String, String, Option<&'a str>, String, &'a str, f64);
    let families: Vec<Family> = vec![
        (
            "140".into(),
            "100".into(),
            Some("0 0 140 100"),
            String::new(),
            "px",
            1.0,
        ),
        (
            "140mm".into(),
            "100mm".into(),
            Some("0 0 140 100"),
            String::new(),
            "millimeters",
            1.0,
        ),
        (
            "14cm".into(),
            "10cm".into(),
            Some("0 0 140 100"),
            String::new(),
            "centimeters",
            0.1,
        ),
        // The same canvas in centimetres, drawn in centimetre user units by a scale.
        (
            "14cm".into(),
            "10cm".into(),
            Some("0 0 14 10"),
            "scale(0.1)".into(),
            "centimeters",
            0.1,
        ),
        (
            format!("{}in", 140.0 / 25.4),
            format!("{}in", 100.0 / 25.4),
            Some("0 0 140 100"),
            String::new(),
            "inches",
            1.0 / 25.4,
        ),
        (
            format!("{}pt", 140.0 * 72.0 / 25.4),
            format!("{}pt", 100.0 * 72.0 / 25.4),
            Some("0 0 140 100"),
            String::new(),
            "points",
            72.0 / 25.4,
        ),
        // No viewBox: user units are CSS pixels; the plate scaled to 96 px per inch is the
        // same millimetres.
        (
            "140mm".into(),
            "100mm".into(),
            None,
            format!("scale({px_per_mm})"),
            "millimeters",
            1.0,
        ),
        // Pixels, scaled: no physical unit, coordinates twice the plate's.
        (
            "280".into(),
            "200px".into(),
            None,
            "scale(2)".into(),
            "px",
            2.0,
        ),
        (
            "100%".into(),
            "100%".into(),
            Some("0 0 140 100"),
            String::new(),
            "px",
            1.0,
        ),
        // One size alone (issue 20): the other follows from the viewBox's aspect ratio, so
        // 280 mm wide is 200 mm tall, a user unit 2 mm; 50 mm tall is 70 mm wide, 0.5 mm; 5 cm
        // tall, 0.05 cm; 280 px wide, 2 px. Q is the same, the contacts scale.
        (
            "280mm".into(),
            String::new(),
            Some("0 0 140 100"),
            String::new(),
            "millimeters",
            2.0,
        ),
        (
            String::new(),
            "50mm".into(),
            Some("0 0 140 100"),
            String::new(),
            "millimeters",
            0.5,
        ),
        (
            "100%".into(),
            "5cm".into(),
            Some("0 0 140 100"),
            String::new(),
            "centimeters",
            0.05,
        ),
        (
            "280".into(),
            String::new(),
            Some("0 0 140 100"),
            String::new(),
            "px",
            2.0,
        ),
    ];
    let reference = isvg::read(&drawings::plate_svg(), &ImportOptions::default()).unwrap();
    let (q0, c0) = plate_q(&reference, 1.0);
    for (w, h, vb, t, unit, s) in &families {
        let text = plate_in(w, h, *vb, t);
        let o = isvg::read(&text, &ImportOptions::default())
            .unwrap_or_else(|e| panic!("{w} {h} {vb:?} {t}: {e}"));
        assert_eq!(o.units.name(), *unit, "{w} {h} {vb:?} {t}");
        assert_eq!(o.units.is_physical(), *unit != "px");
        assert_eq!(o.vertices.len(), reference.vertices.len(), "{w} {vb:?} {t}");
        // The coordinates are the plate's, in the reported unit (usvg works in single
        // precision: to its accuracy).
        for (a, b) in reference.vertices.iter().zip(&o.vertices) {
            for k in 0..2 {
                assert!(
                    (a[k] * s - b[k]).abs() <= 2e-5 * 140.0 * s,
                    "{w} {vb:?} {t}: {a:?} x {s} vs {b:?}"
                );
            }
        }
        assert!((o.tolerance - reference.tolerance * s).abs() <= 1e-5 * reference.tolerance * s);
        let (q, c) = plate_q(&o, *s);
        assert!((q - q0).abs() <= 1e-6 * q0, "{w} {vb:?} {t}: Q {q} vs {q0}");
        for k in 0..2 {
            assert!(
                (c[k] / s - c0[k]).abs() <= 1e-4,
                "{w} {vb:?} {t}: contact {c:?} / {s} vs {c0:?}"
            );
        }
    }
}

#[test]
fn millimetre_and_inch_svgs_give_the_same_q() {
    // The same plate in a document scaled by 1/25.4 through a transform.
    let mm = isvg::read(&drawings::plate_svg(), &ImportOptions::default()).unwrap();
    let scaled = drawings::plate_svg()
        .replace(
            "<g id=\"cut\"",
            "<g transform=\"scale(0.03937007874015748)\"><g id=\"cut\"",
        )
        .replace("</g>\n</svg>", "</g></g>\n</svg>");
    let inch = isvg::read(&scaled, &ImportOptions::default()).unwrap();
    assert_eq!(mm.vertices.len(), inch.vertices.len());
    let pm = Polygon::new(mm.vertices.clone()).unwrap();
    let pi = Polygon::new(inch.vertices.clone()).unwrap();
    // usvg works in single precision: the shapes agree to its accuracy.
    let ratio = pm.radius_of_gyration() / pi.radius_of_gyration();
    assert!((ratio - 25.4).abs() < 1e-4 * 25.4, "{ratio}");
}

// ---------------------------------------------------------------------------------------------
// The drawing's size (issue 20, part 2): every width / height / viewBox / preserveAspectRatio
// combination against sizes computed by hand.

/// One 50 × 20 rect at user (10, 10), under a root `<svg>` with these attributes.
fn rect_in(root: &str) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" {root}>\
         <rect x=\"10\" y=\"10\" width=\"50\" height=\"20\"/></svg>"
    )
}

/// `[x_min, x_max, y_min, y_max]` of the vertices.
fn bbox(v: &[[f64; 2]]) -> [f64; 4] {
    v.iter().fold(
        [
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ],
        |b, p| {
            [
                b[0].min(p[0]),
                b[1].max(p[0]),
                b[2].min(p[1]),
                b[3].max(p[1]),
            ]
        },
    )
}

/// The outline has this unit, bounding box and area (to usvg's single precision).
fn assert_rect(what: &str, v: &[[f64; 2]], units: &str, got_units: &str, want: [f64; 4], a: f64) {
    assert_eq!(got_units, units, "{what}");
    assert_eq!(v.len(), 4, "{what}: {v:?}");
    let b = bbox(v);
    let size = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for k in 0..4 {
        assert!(
            (b[k] - want[k]).abs() <= 1e-6 * size,
            "{what}: box {b:?}, want {want:?}"
        );
    }
    assert!(
        (area(v) - a).abs() <= 1e-6 * a,
        "{what}: area {}, want {a}",
        area(v)
    );
}

/// The root's size, by hand. The rect spans user x 10…60, y 10…30. With a viewBox the viewport
/// is `W × H` (a missing or percentage size follows from the other and the viewBox's aspect
/// ratio; with neither, the viewport is the viewBox); `sx = W / vb_w`, `sy = H / vb_h`, made
/// one `s` (the smaller for meet, the larger for slice) unless `none`; the viewBox is placed
/// at `tx = −vb_x·sx + fx·(W − vb_w·sx)` (fx = 0, ½, 1 for xMin, xMid, xMax; likewise ty);
/// then `x' = tx + sx·x`, `y' = H − (ty + sy·y)` (y upwards), in the unit of `width` (else
/// `height`). Without a viewBox a user unit is a CSS pixel (`k = 25.4 / 96` mm).
#[test]
fn svg_sizes_follow_the_svg_rules_for_every_width_height_viewbox_and_alignment() {
    let k = 25.4 / 96.0;
    let vb = "viewBox=\"0 0 100 50\"";
    // (root attributes, unit, [x_min, x_max, y_min, y_max], area)
    let cases: Vec<(String, &str, [f64; 4], f64)> = vec![
        // Height alone: W = 50 mm × 100/50 = 100 mm, s = 1 mm: x 10…60, y' = 50 − y: 20…40.
        (
            format!("height=\"50mm\" {vb}"),
            "millimeters",
            [10.0, 60.0, 20.0, 40.0],
            1000.0,
        ),
        // Width alone: H = 200 mm × 50/100 = 100 mm, s = 2 mm: x 20…120, y' = 100 − 2y.
        (
            format!("width=\"200mm\" {vb}"),
            "millimeters",
            [20.0, 120.0, 40.0, 80.0],
            4000.0,
        ),
        // A percentage is no size of its own: as if absent.
        (
            format!("width=\"200mm\" height=\"100%\" {vb}"),
            "millimeters",
            [20.0, 120.0, 40.0, 80.0],
            4000.0,
        ),
        (
            format!("width=\"50%\" height=\"50mm\" {vb}"),
            "millimeters",
            [10.0, 60.0, 20.0, 40.0],
            1000.0,
        ),
        // 'none' with one size: the viewport has the viewBox's shape, the scale is uniform.
        (
            format!("width=\"200mm\" {vb} preserveAspectRatio=\"none\""),
            "millimeters",
            [20.0, 120.0, 40.0, 80.0],
            4000.0,
        ),
        // Both, the viewBox's shape: s = 1 mm.
        (
            format!("width=\"100mm\" height=\"50mm\" {vb}"),
            "millimeters",
            [10.0, 60.0, 20.0, 40.0],
            1000.0,
        ),
        // 200 × 50 mm, meet (default xMidYMid): s = min(2, 1) = 1, tx = ½(200 − 100) = 50.
        (
            format!("width=\"200mm\" height=\"50mm\" {vb}"),
            "millimeters",
            [60.0, 110.0, 20.0, 40.0],
            1000.0,
        ),
        (
            format!("width=\"200mm\" height=\"50mm\" {vb} preserveAspectRatio=\"xMinYMin\""),
            "millimeters",
            [10.0, 60.0, 20.0, 40.0],
            1000.0,
        ),
        (
            format!("width=\"200mm\" height=\"50mm\" {vb} preserveAspectRatio=\"xMaxYMax meet\""),
            "millimeters",
            [110.0, 160.0, 20.0, 40.0],
            1000.0,
        ),
        // slice: s = max(2, 1) = 2, ty = ½(50 − 100) = −25: y' = 50 − (−25 + 2y) = 75 − 2y.
        (
            format!("width=\"200mm\" height=\"50mm\" {vb} preserveAspectRatio=\"xMidYMid slice\""),
            "millimeters",
            [20.0, 120.0, 15.0, 55.0],
            4000.0,
        ),
        // xMinYMin slice: ty = 0: y' = 50 − 2y: −10…30.
        (
            format!("width=\"200mm\" height=\"50mm\" {vb} preserveAspectRatio=\"xMinYMin slice\""),
            "millimeters",
            [20.0, 120.0, -10.0, 30.0],
            4000.0,
        ),
        // none: sx = 2, sy = 1, each axis by itself: x 20…120, y' = 50 − y; 100 × 20.
        (
            format!("width=\"200mm\" height=\"50mm\" {vb} preserveAspectRatio=\"none\""),
            "millimeters",
            [20.0, 120.0, 20.0, 40.0],
            2000.0,
        ),
        // 100 × 100 mm: sx = 1, sy = 2. meet: s = 1, ty = ½(100 − 50) = 25: y' = 75 − y.
        (
            format!("width=\"100mm\" height=\"100mm\" {vb}"),
            "millimeters",
            [10.0, 60.0, 45.0, 65.0],
            1000.0,
        ),
        (
            format!("width=\"100mm\" height=\"100mm\" {vb} preserveAspectRatio=\"xMidYMin\""),
            "millimeters",
            [10.0, 60.0, 70.0, 90.0],
            1000.0,
        ),
        (
            format!("width=\"100mm\" height=\"100mm\" {vb} preserveAspectRatio=\"defer xMidYMax\""),
            "millimeters",
            [10.0, 60.0, 20.0, 40.0],
            1000.0,
        ),
        // slice: s = 2, tx = ½(100 − 200) = −50: x' = 2x − 50: −30…70, y' = 100 − 2y: 40…80.
        (
            format!("width=\"100mm\" height=\"100mm\" {vb} preserveAspectRatio=\"xMidYMid slice\""),
            "millimeters",
            [-30.0, 70.0, 40.0, 80.0],
            4000.0,
        ),
        // none: x' = x, y' = 100 − 2y: 50 × 40.
        (
            format!("width=\"100mm\" height=\"100mm\" {vb} preserveAspectRatio=\"none\""),
            "millimeters",
            [10.0, 60.0, 40.0, 80.0],
            2000.0,
        ),
        // A viewBox away from the origin: tx = 50, ty = 25: x' = x + 50, y' = 50 − (y + 25).
        (
            "width=\"100mm\" height=\"50mm\" viewBox=\"-50 -25 100 50\"".into(),
            "millimeters",
            [60.0, 110.0, -5.0, 15.0],
            1000.0,
        ),
        // Mixed units, reported in the width's: 254 mm × 5 in = 127 mm, s = 2.54 mm:
        // x 25.4…152.4, y' = 127 − 2.54y: 50.8…101.6.
        (
            format!("width=\"254mm\" height=\"5in\" {vb}"),
            "millimeters",
            [25.4, 152.4, 50.8, 101.6],
            127.0 * 50.8,
        ),
        // 10 in × 127 mm = 5 in: s = 0.1 in: x 1…6, y' = 5 − 0.1y: 2…4.
        (
            format!("width=\"10in\" height=\"127mm\" {vb}"),
            "inches",
            [1.0, 6.0, 2.0, 4.0],
            10.0,
        ),
        // A width in px and a height in mm: reported in mm. W = 200 px = 200k mm, H = 50 mm;
        // s = min(2k, 1) = 2k mm, ty = ½(50 − 50·2k) = 25 − 50k: y' = 25 + 50k − 2ky.
        (
            format!("width=\"200px\" height=\"50mm\" {vb}"),
            "millimeters",
            [20.0 * k, 120.0 * k, 25.0 - 10.0 * k, 25.0 + 30.0 * k],
            4000.0 * k * k,
        ),
        // Each physical unit: 800 Q = 200 mm; 5 cm tall → 10 cm wide, s = 0.1 cm; 72 pt wide →
        // s = 0.72 pt, H = 36 pt; 10 pc wide → s = 0.1 pc, H = 5 pc.
        (
            format!("width=\"800Q\" {vb}"),
            "millimeters",
            [20.0, 120.0, 40.0, 80.0],
            4000.0,
        ),
        (
            format!("height=\"5cm\" {vb}"),
            "centimeters",
            [1.0, 6.0, 2.0, 4.0],
            10.0,
        ),
        (
            format!("width=\"72pt\" {vb}"),
            "points",
            [7.2, 43.2, 14.4, 28.8],
            36.0 * 14.4,
        ),
        (
            format!("width=\"10pc\" {vb}"),
            "picas",
            [1.0, 6.0, 2.0, 4.0],
            10.0,
        ),
        // No physical unit: CSS pixels by the same rules. 200 px wide → s = 2 px, H = 100.
        (
            format!("width=\"200\" {vb}"),
            "px",
            [20.0, 120.0, 40.0, 80.0],
            4000.0,
        ),
        (
            format!("width=\"200px\" {vb}"),
            "px",
            [20.0, 120.0, 40.0, 80.0],
            4000.0,
        ),
        // 10 em at usvg's font size of 12 px = 120 px: s = 1.2, H = 60: y' = 60 − 1.2y.
        (
            format!("width=\"10em\" {vb}"),
            "px",
            [12.0, 72.0, 24.0, 48.0],
            1440.0,
        ),
        // The root's own font size: 10 em = 200 px, s = 2 px.
        (
            format!("width=\"10em\" font-size=\"20\" {vb}"),
            "px",
            [20.0, 120.0, 40.0, 80.0],
            4000.0,
        ),
        // Neither size: the viewport is the viewBox, a user unit one pixel.
        (vb.to_string(), "px", [10.0, 60.0, 20.0, 40.0], 1000.0),
        (
            format!("width=\"100%\" height=\"50%\" {vb}"),
            "px",
            [10.0, 60.0, 20.0, 40.0],
            1000.0,
        ),
        // No viewBox: a user unit is a CSS pixel, k mm; y' = H − k·y.
        (
            "width=\"100mm\" height=\"50mm\"".into(),
            "millimeters",
            [10.0 * k, 60.0 * k, 50.0 - 30.0 * k, 50.0 - 10.0 * k],
            1000.0 * k * k,
        ),
        (
            "width=\"100mm\" height=\"2in\"".into(),
            "millimeters",
            [10.0 * k, 60.0 * k, 50.8 - 30.0 * k, 50.8 - 10.0 * k],
            1000.0 * k * k,
        ),
        // No height and no viewBox: no viewport height; y is turned about usvg's canvas, the
        // drawing's bounding box (bottom at y = 30): y' = k(30 − y).
        (
            "width=\"100mm\"".into(),
            "millimeters",
            [10.0 * k, 60.0 * k, 0.0, 20.0 * k],
            1000.0 * k * k,
        ),
        (
            "width=\"100\" height=\"50\"".into(),
            "px",
            [10.0, 60.0, 20.0, 40.0],
            1000.0,
        ),
        (String::new(), "px", [10.0, 60.0, 0.0, 20.0], 1000.0),
    ];
    for (root, units, want, a) in &cases {
        let o = isvg::read(&rect_in(root), &ImportOptions::default())
            .unwrap_or_else(|e| panic!("{root}: {e}"));
        assert_rect(root, &o.vertices, units, o.units.name(), *want, *a);
        assert_eq!(o.units.is_physical(), *units != "px", "{root}");
    }
}

/// Issue 20: `<svg height="50mm" viewBox="0 0 100 50">` gave area 70.0043 mm² for a 50 × 20
/// rect (usvg's canvas, the viewBox's 100 user units wide, read as pixels). The width follows
/// from the viewBox's aspect ratio, 100 mm: 1 user unit = 1 mm, 1,000 mm², x 10…60 and
/// (y' = 50 − y) y 20…40.
#[test]
fn regression_issue_20_svg_height_alone_sets_the_scale() {
    let text = rect_in("height=\"50mm\" viewBox=\"0 0 100 50\"");
    let o = isvg::read(&text, &ImportOptions::default()).unwrap();
    let want = [10.0, 60.0, 20.0, 40.0];
    assert_rect(
        "library",
        &o.vertices,
        "millimeters",
        o.units.name(),
        want,
        1000.0,
    );
    let (v, units) = outline_cli("height.svg", &text);
    assert_rect("grasp4 outline", &v, "millimeters", &units, want, 1000.0);
}

/// Issue 20: `<svg width="200mm" viewBox="0 0 100 50">` gave the same 70.0043 mm² (and moved
/// the rect), though the module's documentation gave this very case as handled. The height is
/// 100 mm, 1 user unit = 2 mm: 100 × 40 mm = 4,000 mm², x 20…120, y' = 100 − 2y: 40…80.
#[test]
fn regression_issue_20_svg_width_alone_sets_the_scale() {
    let text = rect_in("width=\"200mm\" viewBox=\"0 0 100 50\"");
    let o = isvg::read(&text, &ImportOptions::default()).unwrap();
    let want = [20.0, 120.0, 40.0, 80.0];
    assert_rect(
        "library",
        &o.vertices,
        "millimeters",
        o.units.name(),
        want,
        4000.0,
    );
    let (v, units) = outline_cli("width.svg", &text);
    assert_rect("grasp4 outline", &v, "millimeters", &units, want, 4000.0);
}

/// Issue 20: `width="100furlong"` was read as pixels. An unknown unit (or any size that cannot
/// be read) is refused, naming the attribute, the value and the accepted units; the command
/// line exits 2 naming the file.
#[test]
fn regression_issue_20_svg_unknown_unit_is_refused() {
    for (root, attribute, value) in [
        (
            "width=\"100furlong\" viewBox=\"0 0 100 50\"",
            "width",
            "100furlong",
        ),
        ("width=\"12 mm\" viewBox=\"0 0 100 50\"", "width", "12 mm"),
        ("height=\"5MM\"", "height", "5MM"),
    ] {
        let text = rect_in(root);
        let e = isvg::read(&text, &ImportOptions::default()).unwrap_err();
        assert!(
            matches!(&e, ImportError::SvgSize { attribute: a, value: v, .. }
                if *a == attribute && v == value),
            "{root}: {e:?}"
        );
        let m = e.to_string();
        assert!(
            m.contains(&format!("{attribute}=\"{value}\""))
                && m.contains("mm, cm, Q, in, pt, pc or px"),
            "{m}"
        );
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("furlong.svg");
        std::fs::write(&file, &text).unwrap();
        let out = grasp4().arg("outline").arg(&file).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains("furlong.svg") && err.contains(&m), "{err}");
    }
    // Sizes that are not > 0 and viewBoxes or alignments that cannot be read: refused too.
    for (root, attribute) in [
        ("width=\"-5mm\"", "width"),
        ("width=\"0\"", "width"),
        ("viewBox=\"0 0 !00 50\"", "viewBox"),
        ("viewBox=\"0 0 100\"", "viewBox"),
        ("viewBox=\"0 0 -100 50\"", "viewBox"),
        (
            "viewBox=\"0 0 100 50\" preserveAspectRatio=\"stretch\"",
            "preserveAspectRatio",
        ),
    ] {
        let e = isvg::read(&rect_in(root), &ImportOptions::default()).unwrap_err();
        assert!(
            matches!(&e, ImportError::SvgSize { attribute: a, .. } if *a == attribute),
            "{root}: {e:?}"
        );
    }
}

/// `grasp4 outline FILE` on `text`: the vertices of the problem file it prints and the unit
/// its comment states.
fn outline_cli(name: &str, text: &str) -> (Vec<[f64; 2]>, String) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join(name);
    std::fs::write(&file, text).unwrap();
    let toml_text = stdout(grasp4().arg("outline").arg(&file));
    let parsed: toml::Table = toml::from_str(&toml_text).unwrap();
    let v = parsed["vertices"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let p = p.as_array().unwrap();
            [p[0].as_float().unwrap(), p[1].as_float().unwrap()]
        })
        .collect();
    let units = parsed["import"]["units"].as_str().unwrap().to_string();
    assert!(
        toml_text.contains(&format!("# Units: {units}")),
        "{toml_text}"
    );
    (v, units)
}

// ---------------------------------------------------------------------------------------------
// The command line: `grasp4 outline`, drawings where a problem is expected, `outline = "…"`.

fn grasp4() -> assert_cmd::Command {
    assert_cmd::cargo::cargo_bin_cmd!("grasp4")
}

fn stdout(c: &mut assert_cmd::Command) -> String {
    let out = c.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn from_a_drawing_to_outline_to_solve_and_synth() {
    let dir = tempfile::tempdir().unwrap();
    let dxf = dir.path().join("bracket.dxf");
    std::fs::write(&dxf, dxf_of(Units::Millimeters, bracket(1.0))).unwrap();

    // `grasp4 outline` prints a problem file that says what it took.
    let toml_text = stdout(grasp4().arg("outline").arg(&dxf));
    assert!(toml_text.contains("# Units: millimeters."), "{toml_text}");
    assert!(
        toml_text.contains("# Holes (not grasped): 2."),
        "{toml_text}"
    );
    assert!(
        toml_text.contains("Skipped: 1 DIMENSION, 1 TEXT."),
        "{toml_text}"
    );
    assert!(
        toml_text.contains("# [[fingers]]\n# point = ["),
        "{toml_text}"
    );
    let parsed: toml::Table = toml::from_str(&toml_text).unwrap();
    let direct = read(&dxf_of(Units::Millimeters, bracket(1.0)));
    let verts = parsed["vertices"].as_array().unwrap();
    assert_eq!(verts.len(), direct.vertices.len());
    // The vertices are written exactly (they read back as the same floats).
    for (v, d) in verts.iter().zip(&direct.vertices) {
        let v = v.as_array().unwrap();
        assert_eq!([v[0].as_float().unwrap(), v[1].as_float().unwrap()], *d);
    }
    assert_eq!(parsed["import"]["units"].as_str(), Some("millimeters"));
    assert_eq!(parsed["import"]["holes"].as_array().unwrap().len(), 2);
    assert_eq!(
        parsed["import"]["tolerance"].as_float(),
        Some(direct.tolerance)
    );

    // JSON too, with the same vertices.
    let json_text = stdout(grasp4().args(["outline", "--format", "json"]).arg(&dxf));
    let j: serde_json::Value = serde_json::from_str(&json_text).unwrap();
    assert_eq!(
        j["vertices"].as_array().unwrap().len(),
        direct.vertices.len()
    );
    assert_eq!(j["import"]["fingers_template"].as_array().unwrap().len(), 3);

    // Add fingers by point: the printed file plus three fingers and a fourth edge solves, and
    // gives the same answer as the library on the same outline.
    let problem = format!(
        "{}\n[[fingers]]\npoint = [40.0, 0.0]\n[[fingers]]\npoint = [80.0, 10.0]\n[[fingers]]\npoint = [0.0, 30.0]\n",
        toml_text.replace("\n[import]", "\n[fourth]\nedge = \"any\"\n\n[import]")
    );
    let p = dir.path().join("bracket.toml");
    std::fs::write(&p, &problem).unwrap();
    let rec: serde_json::Value =
        serde_json::from_str(&stdout(grasp4().arg("solve").arg(&p))).unwrap();
    assert_eq!(rec["force_closure"], true, "{rec}");
    let q_file = rec["quality"].as_f64().unwrap();

    // The same problem by `outline = "bracket.dxf"` (relative to the problem file), from
    // another working directory.
    let by_ref = dir.path().join("by-ref.toml");
    std::fs::write(
        &by_ref,
        "name = \"by reference\"\noutline = \"bracket.dxf\"\nlayer = \"cut\"\n\
         [[fingers]]\npoint = [40.0, 0.0]\n[[fingers]]\npoint = [80.0, 10.0]\n[[fingers]]\npoint = [0.0, 30.0]\n",
    )
    .unwrap();
    let rec: serde_json::Value = serde_json::from_str(&stdout(
        grasp4()
            .current_dir("/")
            .args(["solve", "--fourth-edge", "any"])
            .arg(&by_ref),
    ))
    .unwrap();
    assert_eq!(rec["quality"].as_f64().unwrap(), q_file, "{rec}");
    assert_eq!(rec["name"], "by reference");
    // The record states what was imported: units, tolerances, part, holes.
    let note = &rec["outline"];
    assert_eq!(note["units"], "millimeters", "{rec}");
    assert_eq!(note["layer"], "cut", "{rec}");
    assert_eq!(note["tolerance"].as_f64(), Some(direct.tolerance), "{rec}");
    assert_eq!(note["gap"].as_f64(), Some(direct.gap_tolerance), "{rec}");
    assert_eq!(note["holes"], 2, "{rec}");
    assert_eq!(note["skipped"], "1 DIMENSION, 1 TEXT", "{rec}");
    // The same fourth-finger problem in the library: the any-edge optimum is at least the
    // optimum of the edge on the top of the bottom bar.
    // The problem files carry the centre and λ of the part with its holes.
    let m = direct.mass_properties().unwrap();
    assert_eq!(rec["center"][0].as_f64(), Some(m.center[0]), "{rec}");
    let (q_lib, _) = bracket_q_with(
        &direct,
        1.0,
        Lambda::Value(m.radius_of_gyration),
        Some(m.center),
    );
    assert!(q_file >= q_lib - 1e-12, "{q_file} < {q_lib}");

    // `grasp4 synth` on the drawing itself.
    let rec: serde_json::Value =
        serde_json::from_str(&stdout(grasp4().arg("synth").arg(&dxf))).unwrap();
    assert_eq!(rec["force_closure"], true, "{rec}");
    assert_eq!(rec["outline"]["units"], "millimeters", "{rec}");
    assert_eq!(rec["outline"]["tolerance_default"], true, "{rec}");
    assert!(rec["quality"].as_f64().unwrap() >= q_file - 1e-9);
}

#[test]
fn drawing_errors_exit_2_and_name_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let open = dir.path().join("open.dxf");
    std::fs::write(
        &open,
        dxf_of(
            Units::Millimeters,
            vec![
                Entity::new(line([0.0, 0.0], [10.0, 0.0])),
                Entity::new(line([10.0, 0.0], [10.0, 10.0])),
                Entity::new(line([10.0, 10.0], [0.0, 0.2])),
            ],
        ),
    )
    .unwrap();
    for args in [
        vec!["outline"],
        vec!["synth"],
        vec!["solve"],
        vec!["plot", "-o", "-"],
    ] {
        let out = grasp4().args(&args).arg(&open).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("open.dxf"), "{args:?}: {err}");
        if args[0] != "solve" && args[0] != "plot" {
            assert!(
                err.contains("open contour") && err.contains("a gap of 0.2"),
                "{err}"
            );
        }
    }
    // solve on a drawing says what to do.
    let good = dir.path().join("good.svg");
    std::fs::write(&good, drawings::plate_svg()).unwrap();
    let out = grasp4().arg("solve").arg(&good).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("grasp4 outline"));
    // A problem whose outline is missing, or that gives vertices too.
    let p = dir.path().join("p.toml");
    std::fs::write(
        &p,
        "outline = \"nope.dxf\"\n[[fingers]]\npoint = [0.0, 0.0]\n",
    )
    .unwrap();
    let out = grasp4().arg("solve").arg(&p).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("p.toml") && err.contains("nope.dxf") && err.contains("cannot read file"),
        "{err}"
    );
    std::fs::write(
        &p,
        "outline = \"good.svg\"\nvertices = [[0, 0], [1, 0], [0, 1]]\n",
    )
    .unwrap();
    let out = grasp4().arg("synth").arg(&p).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("either `vertices` or `outline`"));
    // `outline` from standard input has no file to be relative to.
    let out = grasp4()
        .args(["solve", "-"])
        .write_stdin("outline = \"good.svg\"\n")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("only from a problem file"));
    // Several parts without `part`: listed.
    let two = dir.path().join("two.dxf");
    let mut ents = square(0.0, 0.0, 10.0);
    ents.extend(square(20.0, 0.0, 5.0));
    std::fs::write(&two, dxf_of(Units::Millimeters, ents)).unwrap();
    let out = grasp4().arg("outline").arg(&two).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("2 disjoint parts") && err.contains("part 1: x 20 to 25"),
        "{err}"
    );
    let t = stdout(grasp4().args(["outline", "--part", "1"]).arg(&two));
    assert!(t.contains("Part 1 of 2"), "{t}");
}

#[test]
fn mass_properties_subtract_the_holes() {
    // A 2 × 2 square with a 0.5 × 0.5 hole at [0.5, 1]²: area 3.75, the centre moves away from
    // the hole, J by the parallel-axis theorem.
    let mut ents = square(0.0, 0.0, 2.0);
    ents.extend(square(0.5, 0.5, 0.5));
    let o = read(&dxf_of(Units::Millimeters, ents));
    let m = o.mass_properties().unwrap();
    assert!((m.area - 3.75).abs() < 1e-12);
    let cx = (4.0 * 1.0 - 0.25 * 0.75) / 3.75;
    assert!(
        (m.center[0] - cx).abs() < 1e-12 && (m.center[1] - cx).abs() < 1e-12,
        "{:?}",
        m.center
    );
    // J about the origin of a w × h rectangle at (x0, y0): ∫∫ x² + y².
    let j0 = |x0: f64, y0: f64, w: f64, h: f64| {
        let ix = ((x0 + w).powi(3) - x0.powi(3)) / 3.0 * h;
        let iy = ((y0 + h).powi(3) - y0.powi(3)) / 3.0 * w;
        ix + iy
    };
    let j_origin = j0(0.0, 0.0, 2.0, 2.0) - j0(0.5, 0.5, 0.5, 0.5);
    let j_c = j_origin - 3.75 * (m.center[0].powi(2) + m.center[1].powi(2));
    assert!((m.radius_of_gyration - (j_c / 3.75).sqrt()).abs() < 1e-12);
    // Without holes: the polygon's own.
    let o = read(&dxf_of(Units::Millimeters, square(0.0, 0.0, 2.0)));
    let p = Polygon::new(o.vertices.clone()).unwrap();
    let m = o.mass_properties().unwrap();
    assert!((m.radius_of_gyration - p.radius_of_gyration()).abs() < 1e-15);
}

#[test]
fn plot_draws_a_drawing_with_its_holes_and_the_synth_fingers_in_any_unit() {
    let dir = tempfile::tempdir().unwrap();
    let mm = dir.path().join("bracket-mm.dxf");
    let inch = dir.path().join("bracket-in.dxf");
    std::fs::write(&mm, dxf_of(Units::Millimeters, bracket(1.0))).unwrap();
    std::fs::write(&inch, dxf_of(Units::Inches, bracket(1.0 / 25.4))).unwrap();
    let out = dir.path().join("bracket.svg");
    let status = grasp4()
        .arg("plot")
        .arg(&mm)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let svg = std::fs::read_to_string(&out).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let id = |s: &str| doc.descendants().any(|n| n.attribute("id") == Some(s));
    for k in [
        "object",
        "hole-0",
        "hole-1",
        "center",
        "contact-1",
        "contact-4",
        "force-4",
    ] {
        assert!(id(k), "no {k}");
    }
    assert!(!id("hole-2") && !id("contact-5"));
    let caption = doc
        .descendants()
        .find(|n| n.attribute("id") == Some("caption"))
        .and_then(|n| n.text())
        .unwrap()
        .to_string();
    assert!(
        caption.contains("millimeters") && caption.contains("synth: Q = "),
        "{caption}"
    );
    // The same picture from the inch drawing (same pixels: the fit removes the unit), and the
    // same synthesised Q.
    let out_in = dir.path().join("bracket-in.svg");
    assert!(
        grasp4()
            .arg("plot")
            .arg(&inch)
            .arg("-o")
            .arg(&out_in)
            .output()
            .unwrap()
            .status
            .success()
    );
    let svg_in = std::fs::read_to_string(&out_in).unwrap();
    let polys = |s: &str| {
        let d = roxmltree::Document::parse(s).unwrap();
        d.descendants()
            .filter(|n| {
                n.has_tag_name("polygon")
                    && n.attribute("id")
                        .is_some_and(|i| i == "object" || i.starts_with("hole"))
            })
            .map(|n| n.attribute("points").unwrap().to_string())
            .collect::<Vec<_>>()
    };
    assert_eq!(polys(&svg), polys(&svg_in));
    let q = |f: &std::path::Path| -> f64 {
        let r: serde_json::Value =
            serde_json::from_str(&stdout(grasp4().arg("synth").arg(f))).unwrap();
        r["quality"].as_f64().unwrap()
    };
    let (qm, qi) = (q(&mm), q(&inch));
    assert!((qm - qi).abs() <= 2e-9, "{qm} vs {qi}");
}

// ---------------------------------------------------------------------------------------------
// Seeded random drawings against what they were drawn from.

/// The cyclic vertex sequence `got` is `want`, starting anywhere, in either direction.
fn same_cycle(got: &[[f64; 2]], want: &[[f64; 2]], tol: f64) -> bool {
    let n = want.len();
    if got.len() != n {
        return false;
    }
    let close = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() <= tol && (a[1] - b[1]).abs() <= tol;
    (0..n).any(|s| {
        (0..n).all(|i| close(got[i], want[(s + i) % n]))
            || (0..n).all(|i| close(got[i], want[(s + n - i) % n]))
    })
}

#[test]
fn random_polygons_drawn_as_shuffled_lines_come_back_exactly() {
    let mut rng = crate::rng::Rng::new(0x1a9e5);
    let count = if cfg!(debug_assertions) { 60 } else { 400 };
    let mut done = 0;
    for k in 0..count {
        let n = 3 + rng.below(30);
        let size = 10f64.powf(rng.range(-3.0, 4.0));
        let offset = [
            rng.range(-100.0, 100.0) * size,
            rng.range(-100.0, 100.0) * size,
        ];
        let v = crate::draw::star(&mut rng, n, size, offset);
        if Polygon::new(v.clone()).is_err() {
            continue;
        }
        // Each edge a LINE, some split in two collinear halves, some reversed, all shuffled;
        // every fifth drawing has one edge drawn twice.
        let mut ents: Vec<Entity> = Vec::new();
        for i in 0..n {
            let (a, b) = (v[i], v[(i + 1) % n]);
            // (Edge 0 stays whole: it is the one drawn twice.)
            let pieces = if i > 0 && rng.below(4) == 0 {
                let m = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
                vec![(a, m), (m, b)]
            } else {
                vec![(a, b)]
            };
            for (p, q) in pieces {
                let e = if rng.below(2) == 0 {
                    line(p, q)
                } else {
                    line(q, p)
                };
                ents.push(Entity::new(e));
            }
        }
        if k % 5 == 0 {
            ents.push(Entity::new(line(v[1], v[0])));
        }
        for i in (1..ents.len()).rev() {
            ents.swap(i, rng.below(i + 1));
        }
        let o = read(&dxf_of(Units::Millimeters, ents));
        // The midpoints of split edges are collinear and merged away (their deviation is
        // rounding, far below the merge threshold); what is left is the polygon.
        assert!(
            same_cycle(&o.vertices, &v, 1e-9 * size),
            "case {k}: {:?} vs {v:?}",
            o.vertices
        );
        if k % 5 == 0 {
            assert_eq!(o.skipped.get("duplicate LINE"), Some(&1));
        }
        done += 1;
    }
    assert!(done > count / 2, "{done} of {count}");
}

#[test]
fn random_bulged_polylines_have_the_exact_area_within_the_chord_tolerance() {
    let mut rng = crate::rng::Rng::new(0xb01e);
    let count = if cfg!(debug_assertions) { 80 } else { 600 };
    let (mut done, mut crossed) = (0, 0);
    for k in 0..count {
        let n = 3 + rng.below(12);
        let size = 10f64.powf(rng.range(-2.0, 3.0));
        let mut v = crate::draw::star(&mut rng, n, size, [0.0, 0.0]);
        let Ok(p) = Polygon::new(v.clone()) else {
            continue;
        };
        if !p.is_ccw() {
            v.reverse();
        }
        // Bulges of either sign: a positive one (counter-clockwise arc) bulges out of a
        // counter-clockwise polygon and adds its circular segment, a negative one removes it.
        let bulges: Vec<f64> = (0..n)
            .map(|_| {
                if rng.below(3) == 0 {
                    0.0
                } else {
                    rng.range(-0.6, 0.6)
                }
            })
            .collect();
        let mut exact = area(&v);
        for i in 0..n {
            let (a, b) = (v[i], v[(i + 1) % n]);
            let d = (b[0] - a[0]).hypot(b[1] - a[1]);
            let theta = 4.0 * bulges[i].abs().atan();
            if theta > 0.0 {
                let r = d / (2.0 * (theta / 2.0).sin());
                exact += bulges[i].signum() * 0.5 * r * r * (theta - theta.sin());
            }
        }
        let pl: Vec<[f64; 3]> = (0..n).map(|i| [v[i][0], v[i][1], bulges[i]]).collect();
        let tol = if k % 2 == 0 {
            None
        } else {
            Some(size * 10f64.powf(rng.range(-5.0, -2.0)))
        };
        let got = idxf::read(
            &dxf_of(Units::Millimeters, vec![Entity::new(lwpolyline(&pl))]),
            &ImportOptions {
                tolerance: tol,
                ..Default::default()
            },
        );
        match got {
            Ok(o) => {
                // (Large negative bulges can turn the outline inside out: compare magnitudes.)
                let (a, exact) = (area(&o.vertices), exact.abs());
                let slack = perimeter(&o.vertices) * o.tolerance * (1.0 + 1e-9) + 1e-12 * exact;
                assert!(
                    (a - exact).abs() <= slack,
                    "case {k}: area {a}, exact {exact}, slack {slack}"
                );
                if let Some(t) = tol {
                    assert_eq!(o.tolerance, t);
                }
                done += 1;
            }
            // A bulge may make the outline cross itself: that must be the error, and it must be
            // one (the flattened outline really is not simple).
            Err(ImportError::BadContour { .. }) => crossed += 1,
            Err(e) => panic!("case {k}: {e}"),
        }
    }
    assert!(
        done > count / 2,
        "{done} read, {crossed} self-crossing of {count}"
    );
}

#[test]
fn random_scales_and_offsets_give_the_same_outline_scaled() {
    let mut rng = crate::rng::Rng::new(0x5ca1e);
    let base = read(&dxf_of(Units::Millimeters, bracket(1.0)));
    for _ in 0..if cfg!(debug_assertions) { 6 } else { 40 } {
        let s = 10f64.powf(rng.range(-4.0, 4.0));
        let (dx, dy) = (rng.range(-1e3, 1e3) * s, rng.range(-1e3, 1e3) * s);
        let ents: Vec<Entity> = bracket(1.0)
            .into_iter()
            .map(|e| e.specific)
            .filter_map(|e| match e {
                EntityType::Line(mut l) => {
                    l.p1 = Point::new(l.p1.x * s + dx, l.p1.y * s + dy, 0.0);
                    l.p2 = Point::new(l.p2.x * s + dx, l.p2.y * s + dy, 0.0);
                    Some(EntityType::Line(l))
                }
                EntityType::Arc(mut a) => {
                    a.center = Point::new(a.center.x * s + dx, a.center.y * s + dy, 0.0);
                    a.radius *= s;
                    Some(EntityType::Arc(a))
                }
                EntityType::Circle(mut c) => {
                    c.center = Point::new(c.center.x * s + dx, c.center.y * s + dy, 0.0);
                    c.radius *= s;
                    Some(EntityType::Circle(c))
                }
                _ => None,
            })
            .map(Entity::new)
            .collect();
        let o = read(&dxf_of(Units::Unitless, ents));
        assert_eq!(o.vertices.len(), base.vertices.len(), "scale {s}");
        // The DXF writer prints coordinates with 12 decimals (an absolute 5e-13), on top of the
        // rounding relative to the part's offset and size.
        let far = (dx.abs() + dy.abs()).max(100.0 * s);
        let tol = 1e-12 * far + 1e-12;
        for (a, b) in o.vertices.iter().zip(&base.vertices) {
            let want = [b[0] * s + dx, b[1] * s + dy];
            assert!(
                (a[0] - want[0]).abs() <= tol && (a[1] - want[1]).abs() <= tol,
                "scale {s}: {a:?} vs {want:?}"
            );
        }
        assert!((o.tolerance / s - base.tolerance).abs() <= 1e-9 * base.tolerance);
        assert_eq!(o.holes.len(), 2);
    }
}

#[test]
fn a_mirrored_insert_mirrors_arcs_and_islands_in_holes_are_counted() {
    // The bracket block inserted with x scale −1 (a mirror): arcs turn the other way.
    let mut d = drawings::drawing(Units::Millimeters);
    let mut b = Block::default();
    b.name = "B".into();
    b.entities = bracket(1.0);
    d.add_block(b);
    let mut ins = Insert::default();
    ins.name = "B".into();
    ins.x_scale_factor = -1.0;
    d.add_entity(Entity::new(EntityType::Insert(ins)));
    let o = read(&drawings::bytes(&d));
    let direct = read(&dxf_of(Units::Millimeters, bracket(1.0)));
    let mirrored: Vec<[f64; 2]> = direct.vertices.iter().map(|p| [-p[0], p[1]]).collect();
    assert!(same_cycle(&o.vertices, &mirrored, 1e-9), "{:?}", o.vertices);
    assert_area(&o, bracket_area());

    // A washer with a square island inside its hole: the island is a separate solid that
    // the outer part does not hold; it is counted, not taken as a hole.
    let ents = vec![
        Entity::new(circle([0.0, 0.0], 20.0)),
        Entity::new(circle([0.0, 0.0], 10.0)),
    ]
    .into_iter()
    .chain(square(-2.0, -2.0, 4.0))
    .collect();
    let o = read(&dxf_of(Units::Millimeters, ents));
    assert_eq!(o.holes.len(), 1);
    assert_eq!(o.skipped.get("contour inside a hole"), Some(&1));
    assert_eq!(o.parts.len(), 1);
}

#[test]
fn table_output_states_what_was_imported_as_json_does() {
    let dir = tempfile::tempdir().unwrap();
    let dxf = dir.path().join("bracket.dxf");
    std::fs::write(&dxf, dxf_of(Units::Millimeters, bracket(1.0))).unwrap();
    let direct = read(&dxf_of(Units::Millimeters, bracket(1.0)));
    let expect = |t: &str| {
        for want in [
            "outline: ",
            "bracket.dxf; units millimeters",
            "contour taken: part 0 of 1",
            "2 holes ignored (not grasped), from 14 entities",
            "skipped: 1 DIMENSION, 1 TEXT",
            "chord tolerance 0.1 (default: 1e-3 of the part's size), gap tolerance 0.0001",
        ] {
            assert!(t.contains(want), "{want:?} not in\n{t}");
        }
    };
    // synth on the drawing itself.
    let t = stdout(grasp4().args(["synth", "--format", "table"]).arg(&dxf));
    expect(&t);
    // solve on a problem file that names the drawing.
    let by_ref = dir.path().join("by-ref.toml");
    std::fs::write(
        &by_ref,
        "outline = \"bracket.dxf\"\n[fourth]\nedge = \"any\"\n\
         [[fingers]]\npoint = [40.0, 0.0]\n[[fingers]]\npoint = [80.0, 10.0]\n[[fingers]]\npoint = [0.0, 30.0]\n",
    )
    .unwrap();
    let t = stdout(grasp4().args(["solve", "--format", "table"]).arg(&by_ref));
    expect(&t);
    assert!(t.contains("Solution:"), "{t}");
    // `grasp4 outline --format table`: the same, and the parts.
    let t = stdout(grasp4().args(["outline", "--format", "table"]).arg(&dxf));
    expect(&t);
    assert!(
        t.contains(&format!("polygon: {} vertices", direct.vertices.len())),
        "{t}"
    );
    assert!(
        t.contains("part 0 (taken): x 0.0 to 80.0, y 0.0 to 60.0"),
        "{t}"
    );
    // A typed-in polygon says nothing of the kind.
    let sq = dir.path().join("sq.toml");
    std::fs::write(
        &sq,
        "vertices = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]\n",
    )
    .unwrap();
    let t = stdout(grasp4().args(["synth", "--format", "table"]).arg(&sq));
    assert!(
        !t.contains("outline:") && !t.contains("chord tolerance"),
        "{t}"
    );
    // An SVG without a physical size says so; one in millimetres says millimeters.
    let svg = dir.path().join("plate.svg");
    std::fs::write(&svg, drawings::plate_svg()).unwrap();
    let t = stdout(grasp4().args(["outline", "--format", "table"]).arg(&svg));
    assert!(
        t.contains("units px (the SVG states no physical size: CSS pixels)")
            && t.contains("3 holes ignored")
            && t.contains("skipped: 1 text"),
        "{t}"
    );
    let toml_text = stdout(grasp4().arg("outline").arg(&svg));
    assert!(
        toml_text.contains("# Units: px (the SVG states no physical size: CSS pixels)."),
        "{toml_text}"
    );
    let mm = dir.path().join("plate-mm.svg");
    std::fs::write(&mm, plate_in("140mm", "100mm", Some("0 0 140 100"), "")).unwrap();
    let t = stdout(grasp4().args(["synth", "--format", "table"]).arg(&mm));
    assert!(t.contains("plate-mm.svg; units millimeters\n"), "{t}");
}

#[test]
fn outline_json_prints_one_point_per_line_and_reads_back_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let dxf = dir.path().join("bracket.dxf");
    std::fs::write(&dxf, dxf_of(Units::Millimeters, bracket(1.0))).unwrap();
    let direct = read(&dxf_of(Units::Millimeters, bracket(1.0)));
    let text = stdout(grasp4().args(["outline", "--format", "json"]).arg(&dxf));
    // Deterministic.
    assert_eq!(
        text,
        stdout(grasp4().args(["outline", "--format", "json"]).arg(&dxf))
    );
    let point_lines: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with('[') && l.trim_end_matches(',').ends_with(']'))
        .collect();
    // Every vertex, of the outline and of the holes, is one `[x, y]` line.
    let hole_points: usize = direct.holes.iter().map(Vec::len).sum();
    assert!(
        point_lines.len() >= direct.vertices.len() + hole_points,
        "{} point lines",
        point_lines.len()
    );
    for v in &direct.vertices {
        let line = format!("[{:?}, {:?}]", v[0], v[1]);
        assert!(
            point_lines.iter().any(|l| l.trim_end_matches(',') == line),
            "{line} not a line of\n{text}"
        );
    }
    // No line holds a lone number.
    assert!(
        !text
            .lines()
            .any(|l| l.trim().trim_end_matches(',').parse::<f64>().is_ok()),
        "{text}"
    );
    // It is JSON, with the vertices exactly.
    let j: serde_json::Value = serde_json::from_str(&text).unwrap();
    let got: Vec<[f64; 2]> = j["vertices"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
        .collect();
    assert_eq!(got, direct.vertices);
    assert_eq!(j["import"]["holes"].as_array().unwrap().len(), 2);
    assert!(text.starts_with("{\n  \"name\": \"bracket\",\n"), "{text}");
    // And `grasp4 solve` reads it back (as a polygon without fingers, `synth` does).
    let f = dir.path().join("bracket.json");
    std::fs::write(&f, &text).unwrap();
    let rec: serde_json::Value =
        serde_json::from_str(&stdout(grasp4().arg("synth").arg(&f))).unwrap();
    assert_eq!(rec["force_closure"], true, "{rec}");
}

#[test]
fn a_directory_of_problems_and_drawings_is_a_batch_for_synth_and_solve_says_why_per_drawing() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("a-bracket.dxf"),
        dxf_of(Units::Millimeters, bracket(1.0)),
    )
    .unwrap();
    std::fs::write(dir.path().join("b-plate.svg"), drawings::plate_svg()).unwrap();
    std::fs::write(
        dir.path().join("c-square.toml"),
        "vertices = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]\n\
         [[fingers]]\nedge = 0\nat = 0.3\n[[fingers]]\nedge = 1\nat = 0.6\n\
         [[fingers]]\nedge = 2\nat = 0.5\n[fourth]\nedge = 3\n",
    )
    .unwrap();
    // Not an input: ignored.
    std::fs::write(dir.path().join("notes.txt"), "not a problem").unwrap();
    let records = |cmd: &str| -> (Option<i32>, Vec<serde_json::Value>) {
        let out = grasp4().arg(cmd).arg(dir.path()).output().unwrap();
        let recs = String::from_utf8(out.stdout)
            .unwrap()
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        (out.status.code(), recs)
    };
    // synth: all three, in path order, the drawings with their import notes.
    let (code, recs) = records("synth");
    assert_eq!(code, Some(0), "{recs:?}");
    assert_eq!(recs.len(), 3);
    assert!(recs[0]["file"].as_str().unwrap().ends_with("a-bracket.dxf"));
    assert_eq!(recs[0]["outline"]["units"], "millimeters");
    assert!(recs[1]["file"].as_str().unwrap().ends_with("b-plate.svg"));
    assert_eq!(recs[1]["outline"]["holes"], 3);
    assert!(recs.iter().all(|r| r["force_closure"] == true), "{recs:?}");
    // solve: the square is solved; each drawing's own record says why it is not.
    let (code, recs) = records("solve");
    assert_eq!(code, Some(2));
    assert_eq!(recs.len(), 3);
    for r in &recs[..2] {
        let e = r["error"].as_str().unwrap();
        assert!(
            e.contains("a drawing is a polygon without fingers") && e.contains("grasp4 outline"),
            "{e}"
        );
    }
    assert_eq!(recs[2]["force_closure"], true, "{:?}", recs[2]);
    // outline writes one document: a directory is refused, saying what to do.
    let out = grasp4().arg("outline").arg(dir.path()).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("is a directory") && err.contains("grasp4 synth"),
        "{err}"
    );
    // plot draws one picture per input into a directory, drawings included.
    let pics = tempfile::tempdir().unwrap();
    let out = grasp4()
        .arg("plot")
        .arg(dir.path())
        .arg("-o")
        .arg(format!("{}/", pics.path().display()))
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for stem in ["a-bracket", "b-plate", "c-square"] {
        let svg = std::fs::read_to_string(pics.path().join(format!("{stem}.svg"))).unwrap();
        assert!(
            svg.starts_with("<svg") || svg.starts_with("<?xml"),
            "{stem}"
        );
    }
}
