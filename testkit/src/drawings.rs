//! Drawings written by code — DXF with the `dxf` crate's writer, SVG as text — shared by the
//! gallery example (the filleted bracket and the plate with holes of docs/gallery.md) and the
//! import tests, and the pictures the gallery makes of them.

// The dxf crate's entities have dozens of fields; the code sets the few it means.
#![allow(clippy::field_reassign_with_default)]

use dxf::entities::{Arc, Circle, Entity, EntityType, Line, LwPolyline};
use dxf::enums::{AcadVersion, Units};
use dxf::{Drawing, LwPolylineVertex, Point};

/// A new R2018 drawing (LWPOLYLINE, SPLINE, ELLIPSE and `$INSUNITS` need R2000 or later).
pub fn drawing(units: Units) -> Drawing {
    let mut d = Drawing::new();
    d.header.version = AcadVersion::R2018;
    d.header.default_drawing_units = units;
    d
}

/// The ASCII bytes of a drawing.
pub fn bytes(d: &Drawing) -> Vec<u8> {
    let mut out = Vec::new();
    d.save(&mut out).expect("the dxf writer writes to memory");
    out
}

/// An entity of `kind` on `layer`.
pub fn on(layer: &str, e: EntityType) -> Entity {
    let mut e = Entity::new(e);
    e.common.layer = layer.to_string();
    e
}

pub fn line(a: [f64; 2], b: [f64; 2]) -> EntityType {
    EntityType::Line(Line::new(
        Point::new(a[0], a[1], 0.0),
        Point::new(b[0], b[1], 0.0),
    ))
}

/// A counter-clockwise arc, angles in degrees.
pub fn arc(c: [f64; 2], r: f64, start: f64, end: f64) -> EntityType {
    EntityType::Arc(Arc::new(Point::new(c[0], c[1], 0.0), r, start, end))
}

pub fn circle(c: [f64; 2], r: f64) -> EntityType {
    EntityType::Circle(Circle::new(Point::new(c[0], c[1], 0.0), r))
}

/// A closed LWPOLYLINE of `(x, y, bulge)` vertices.
pub fn lwpolyline(v: &[[f64; 3]]) -> EntityType {
    let mut p = LwPolyline::default();
    p.set_is_closed(true);
    p.vertices = v
        .iter()
        .map(|v| LwPolylineVertex {
            x: v[0],
            y: v[1],
            bulge: v[2],
            ..Default::default()
        })
        .collect();
    EntityType::LwPolyline(p)
}

/// The filleted bracket: an L of outer size `w` × `h` (in the drawing's unit, `s` times the
/// nominal millimetre drawing), its outer corners filleted with radius 6 s and the inner corner
/// with 4 s, drawn as LINEs and ARCs, with two mounting holes (CIRCLEs), a TEXT and a
/// dimension on the same layer.
pub fn bracket(s: f64) -> Vec<Entity> {
    let p = |x: f64, y: f64| [x * s, y * s];
    let (r, ri) = (6.0, 4.0);
    // The L: (0,0)-(80,0)-(80,20)-(20,20)-(20,60)-(0,60); fillets at (0,0), (80,0), (80,20),
    // (20,60), (0,60) of radius r and the inner corner (20,20) of radius ri.
    let mut e = vec![
        line(p(r, 0.0), p(80.0 - r, 0.0)),
        arc(p(80.0 - r, r), r * s, 270.0, 360.0),
        line(p(80.0, r), p(80.0, 20.0 - r)),
        arc(p(80.0 - r, 20.0 - r), r * s, 0.0, 90.0),
        line(p(80.0 - r, 20.0), p(20.0 + ri, 20.0)),
        // The inner fillet turns clockwise: an ARC from 180° to 270° about (24, 24), walked
        // backwards by the chain.
        arc(p(20.0 + ri, 20.0 + ri), ri * s, 180.0, 270.0),
        line(p(20.0, 20.0 + ri), p(20.0, 60.0 - r)),
        arc(p(20.0 - r, 60.0 - r), r * s, 0.0, 90.0),
        line(p(20.0 - r, 60.0), p(r, 60.0)),
        arc(p(r, 60.0 - r), r * s, 90.0, 180.0),
        line(p(0.0, 60.0 - r), p(0.0, r)),
        arc(p(r, r), r * s, 180.0, 270.0),
        circle(p(60.0, 10.0), 3.0 * s),
        circle(p(10.0, 45.0), 3.0 * s),
    ]
    .into_iter()
    .map(|e| on("CUT", e))
    .collect::<Vec<_>>();
    let mut text = dxf::entities::Text::default();
    text.value = "BRACKET".into();
    text.location = Point::new(30.0 * s, 5.0 * s, 0.0);
    e.push(on("CUT", EntityType::Text(text)));
    e.push(on(
        "CUT",
        EntityType::RotatedDimension(dxf::entities::RotatedDimension::default()),
    ));
    e
}

/// The bracket's exact area in nominal millimetres.
pub fn bracket_area() -> f64 {
    let (r, ri) = (6.0f64, 4.0f64);
    let corner = |r: f64| r * r * (1.0 - std::f64::consts::FRAC_PI_4);
    80.0 * 20.0 + 20.0 * 40.0 - 5.0 * corner(r) + corner(ri)
}

/// A drawing holding `entities`.
pub fn dxf_of(units: Units, entities: Vec<Entity>) -> Vec<u8> {
    let mut d = drawing(units);
    for e in entities {
        d.add_entity(e);
    }
    bytes(&d)
}

/// The plate with holes as SVG: a 120 × 80 rounded rectangle with three holes (a circle, an
/// ellipse and a rotated slot), some text, in a group with id `cut`.
pub fn plate_svg() -> String {
    r#"<svg xmlns="http://www.w3.org/2000/svg" width="140" height="100" viewBox="0 0 140 100">
  <g id="cut" fill="none" stroke="black">
    <rect x="10" y="10" width="120" height="80" rx="10"/>
    <circle cx="40" cy="50" r="12"/>
    <ellipse cx="85" cy="30" rx="14" ry="7"/>
    <path transform="rotate(30 95 68)" d="M 85 63 H 105 A 5 5 0 0 1 105 73 H 85 A 5 5 0 0 1 85 63 Z"/>
    <text x="20" y="95">PLATE</text>
  </g>
</svg>"#
        .to_string()
}

/// The gallery's drawing pictures: `(stem, svg)` for the filleted bracket (DXF, millimetres)
/// and the plate with holes (SVG), each imported, its four fingers synthesised with the
/// part's own centre and radius of gyration (holes subtracted), drawn by
/// `grasp4::plot::render_part`.
pub fn pictures() -> Vec<(&'static str, String)> {
    use grasp4::import::{ImportOptions, Outline};
    let bracket = grasp4::import::dxf::read(
        &dxf_of(Units::Millimeters, bracket(1.0)),
        &ImportOptions::default(),
    )
    .expect("the bracket imports");
    let plate = grasp4::import::svg::read(&plate_svg(), &ImportOptions::default())
        .expect("the plate imports");
    let draw = |title: &str, source: &str, o: &Outline| {
        let m = o.mass_properties().expect("valid contours");
        let polygon = grasp4::Polygon::new(o.vertices.clone()).expect("a valid outline");
        let problem = grasp4::SynthProblem {
            polygon: polygon.clone(),
            lambda: m.radius_of_gyration,
            center: Some(m.center),
            margin: 0.0,
            separation: 0.0,
            corner_angle: 0.0,
        };
        let r = grasp4::synthesize(&problem, &grasp4::SynthOptions::default()).expect("synth");
        let contacts: Vec<grasp4::plot::PartContact> = r
            .contacts
            .iter()
            .map(|c| grasp4::plot::PartContact {
                point: c.point,
                normal: [c.alpha.cos(), c.alpha.sin()],
            })
            .collect();
        let caption = format!(
            "synth: Q = {:.4} (proven bound {:.4}); {source}: {}, {} vertices, chord tolerance {:.3}",
            r.quality,
            r.upper_bound,
            o.units,
            o.vertices.len(),
            o.tolerance
        );
        grasp4::plot::render_part(&grasp4::plot::PartPlot {
            title,
            caption: &caption,
            polygon: &polygon,
            holes: &o.holes,
            center: Some(m.center),
            contacts: &contacts,
        })
    };
    vec![
        ("drawing-bracket", draw("filleted bracket", "DXF", &bracket)),
        ("drawing-plate", draw("plate with holes", "SVG", &plate)),
    ]
}

/// The drawings shipped in `drawings/` for users to try (`grasp4 outline drawings/bracket.dxf`):
/// `(file name, bytes)`, written by the gallery example and kept current by a test.
pub fn shipped() -> Vec<(&'static str, Vec<u8>)> {
    vec![
        (
            "bracket.dxf",
            fixed_stamps(&dxf_of(Units::Millimeters, bracket(1.0))),
        ),
        ("plate.svg", plate_svg().into_bytes()),
    ]
}

/// The DXF writer stamps each file with the time and two random GUIDs: fixed values here, so
/// that a shipped drawing is the same bytes on every run (the values do not affect the outline).
fn fixed_stamps(dxf: &[u8]) -> Vec<u8> {
    let text = String::from_utf8(dxf.to_vec()).expect("ASCII DXF");
    let mut lines: Vec<String> = text.split("\r\n").map(str::to_string).collect();
    for i in 0..lines.len().saturating_sub(2) {
        let fixed = match lines[i].trim() {
            "$TDCREATE" | "$TDUCREATE" | "$TDUPDATE" | "$TDUUPDATE" => "2461390.5",
            "$FINGERPRINTGUID" | "$VERSIONGUID" => "00000000-0000-0000-0000-000000000000",
            _ => continue,
        };
        lines[i + 2] = fixed.to_string();
    }
    lines.join("\r\n").into_bytes()
}
