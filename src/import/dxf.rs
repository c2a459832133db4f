//! DXF drawings, read with the `dxf` crate (ASCII DXF; a binary DXF is refused with
//! [`ImportError::BinaryDxf`], before the crate sees it).
//!
//! Taken: LINE, ARC, CIRCLE, LWPOLYLINE (with bulges), POLYLINE (2D, R12 style, with bulges),
//! SPLINE (rational B-splines by their control points), ELLIPSE, in model space, and INSERTed
//! blocks expanded (insertion point, scale, rotation, arrays; entities on layer `0` inside a
//! block take the INSERT's layer; nested at most [`MAX_BLOCK_DEPTH`] deep, at most
//! [`MAX_EXPANDED`] entities in all, a block that inserts itself refused — checked before
//! anything is expanded). Arcs and polylines are read in their object coordinate
//! system: an extrusion direction of (0, 0, −1) mirrors them, as AutoCAD draws them. Everything
//! else (TEXT, MTEXT, DIMENSION, HATCH, POINT, SOLID, 3D entities, paper-space entities, …) is
//! skipped and counted by its DXF type name in [`Outline::skipped`](super::Outline::skipped).
//! The `dxf` crate drops some entities without a word (the kinds it does not know, HATCH for
//! one, and R12 DIMENSIONs without a subclass marker): the ASCII file's group codes are scanned
//! too, and every entity the scan finds beyond those the crate returned is counted under its
//! type name.
//!
//! `$INSUNITS` gives [`Outline::units`](super::Outline::units).

use super::contour::{Affine, Collected, Curve, Piece, Seg, assemble};
use super::{ImportError, ImportOptions, Outline, Units};
use ::dxf::entities::{Entity, EntityType};
use ::dxf::enums::Units as DxfUnits;
use ::dxf::{Block, Drawing};
use std::collections::{BTreeSet, HashMap};

/// The first bytes of a binary DXF.
const BINARY_SENTINEL: &[u8] = b"AutoCAD Binary DXF";

/// At most this many blocks inside one another (a block inserting a block inserting a block …):
/// deeper is refused with [`ImportError::TooDeep`] before anything is expanded (real drawings
/// nest a few levels). A block that inserts itself, directly or through others, is
/// [`ImportError::Cycle`].
pub const MAX_BLOCK_DEPTH: usize = 32;

/// At most this many entities from the expansion of INSERTs: every copy of every block, nested
/// blocks and array cells (`row_count` × `column_count`, up to 32,767² each) multiplied out.
/// Counted before anything is expanded ([`ImportError::TooManyCopies`]): ten blocks each
/// inserting the next ten times are 10¹⁰ entities, which the expansion would take hours and
/// all the memory to make. The same bound as the points of all contours
/// ([`MAX_POINTS`](super::contour::MAX_POINTS)): each entity that draws gives at least one.
pub const MAX_EXPANDED: usize = 1_000_000;

/// Reads the outline of a DXF drawing.
///
/// # Errors
/// The file cannot be read ([`ImportError::Parse`]), its blocks nest too deep, insert
/// themselves or expand to too many entities ([`ImportError::TooDeep`],
/// [`ImportError::Cycle`], [`ImportError::TooManyCopies`]), the layer is empty, or any bad
/// drawing of [`ImportError`] (open contours with the gap, branches, crossing contours, several
/// parts).
///
/// # Example
/// ```
/// use grasp4::import::{ImportOptions, dxf};
/// let mut d = ::dxf::Drawing::new();
/// for (a, b) in [((0.0, 0.0), (4.0, 0.0)), ((4.0, 0.0), (4.0, 3.0)), ((4.0, 3.0), (0.0, 0.0))] {
///     let line = ::dxf::entities::Line::new(
///         ::dxf::Point::new(a.0, a.1, 0.0),
///         ::dxf::Point::new(b.0, b.1, 0.0),
///     );
///     d.add_entity(::dxf::entities::Entity::new(::dxf::entities::EntityType::Line(line)));
/// }
/// let mut bytes = Vec::new();
/// d.save(&mut bytes)?;
/// let outline = dxf::read(&bytes, &ImportOptions::default())?;
/// assert_eq!(outline.vertices.len(), 3);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn read(bytes: &[u8], opts: &ImportOptions) -> Result<Outline, ImportError> {
    // A binary DXF (or DXB) is refused before the crate sees it: the skipped-entity scan below
    // reads ASCII group codes only, so nothing could vouch that no entity was dropped silently.
    if bytes.starts_with(BINARY_SENTINEL) || bytes.starts_with(b"AutoCAD DXB") {
        return Err(ImportError::BinaryDxf);
    }
    // The dxf crate panics on some malformed values (found by fuzzing: a header date whose
    // Julian day overflows chrono's `DateTime + TimeDelta`); a panic there is a parse error
    // of the file, not a crash of the caller.
    let loaded = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        Drawing::load(&mut std::io::Cursor::new(bytes))
    }));
    let drawing = match loaded {
        Ok(r) => r.map_err(|e| ImportError::Parse {
            format: "DXF",
            message: e.to_string(),
        })?,
        Err(p) => {
            let why = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown".to_string());
            return Err(ImportError::Parse {
                format: "DXF",
                message: format!("the DXF reader failed on a malformed value ({why})"),
            });
        }
    };
    let units = units(drawing.header.default_drawing_units);
    let blocks: HashMap<String, &Block> = drawing
        .blocks()
        .map(|b| (b.name.to_ascii_uppercase(), b))
        .collect();
    check_inserts(&drawing, &blocks)?;
    let mut r = Reader {
        blocks,
        layer: opts.layer.as_ref().map(|l| l.to_ascii_uppercase()),
        layers: BTreeSet::new(),
        on_layer: 0,
        c: Collected::default(),
    };
    // What the crate returned, by kind, on the layer (by the entity's own group 8), for the
    // comparison with the scan.
    let on = |e: &Entity| {
        opts.layer
            .as_deref()
            .is_none_or(|l| e.common.layer.eq_ignore_ascii_case(l))
    };
    let mut returned: HashMap<(bool, &'static str), usize> = HashMap::new();
    for e in drawing.entities().filter(|e| on(e)) {
        *returned.entry((false, kind_name(&e.specific))).or_insert(0) += 1;
    }
    for e in drawing
        .blocks()
        .flat_map(|b| b.entities.iter())
        .filter(|e| on(e))
    {
        *returned.entry((true, kind_name(&e.specific))).or_insert(0) += 1;
    }
    for e in drawing.entities() {
        if e.common.is_in_paper_space {
            r.c.skip("paper-space entity");
            continue;
        }
        r.entity(e, Affine::IDENTITY, None, 0)?;
    }
    for ((in_block, kind), n) in scan_entities(bytes, r.layer.as_deref()) {
        let got = returned
            .get(&(in_block, kind.as_str()))
            .copied()
            .unwrap_or(0);
        if n > got {
            let name = if in_block {
                format!("{kind} (in a block)")
            } else {
                kind
            };
            *r.c.skipped.entry(name).or_insert(0) += n - got;
            r.on_layer += n - got;
        }
    }
    if let Some(layer) = &opts.layer
        && r.on_layer == 0
    {
        return Err(ImportError::EmptyLayer {
            layer: layer.clone(),
            layers: r.layers.into_iter().collect(),
        });
    }
    assemble(r.c, units, opts)
}

struct Reader<'a> {
    blocks: HashMap<String, &'a Block>,
    /// The layer asked for, upper case.
    layer: Option<String>,
    /// Every effective layer seen (for the error message).
    layers: BTreeSet<String>,
    /// Entities seen on the layer asked for (or in all, without one).
    on_layer: usize,
    c: Collected,
}

impl Reader<'_> {
    fn entity(
        &mut self,
        e: &Entity,
        map: Affine,
        inherited: Option<&str>,
        depth: usize,
    ) -> Result<(), ImportError> {
        // Layer `0` inside a block takes the INSERT's layer.
        let layer = match inherited {
            Some(l) if e.common.layer == "0" => l.to_string(),
            _ => e.common.layer.clone(),
        };
        if let EntityType::Insert(ins) = &e.specific {
            return self.insert(ins, map, &layer, depth);
        }
        self.layers.insert(layer.clone());
        if let Some(want) = &self.layer
            && !layer.eq_ignore_ascii_case(want)
        {
            return Ok(());
        }
        self.on_layer += 1;
        let kind = kind_name(&e.specific);
        let z =
            |n: &::dxf::Vector| n.x.abs() <= 1e-12 * n.z.abs() && n.y.abs() <= 1e-12 * n.z.abs();
        // The object coordinate system of a planar entity with normal ±z: x mirrored for −z.
        let ocs = |n: &::dxf::Vector| {
            if n.z < 0.0 {
                Affine::scale(-1.0, 1.0)
            } else {
                Affine::IDENTITY
            }
        };
        let segs: Vec<Seg> = match &e.specific {
            EntityType::Line(l) => vec![Seg::new(
                Curve::Line([l.p1.x, l.p1.y], [l.p2.x, l.p2.y]),
                map,
            )],
            EntityType::Arc(a) if z(&a.normal) => {
                let sweep = (a.end_angle - a.start_angle).rem_euclid(360.0);
                let sweep = if sweep == 0.0 { 360.0 } else { sweep };
                vec![Seg::new(
                    Curve::Arc {
                        center: [a.center.x, a.center.y],
                        radius: a.radius,
                        start: a.start_angle.to_radians(),
                        sweep: sweep.to_radians(),
                    },
                    map.then_after(ocs(&a.normal)),
                )]
            }
            EntityType::Circle(a) if z(&a.normal) => vec![Seg::new(
                Curve::Arc {
                    center: [a.center.x, a.center.y],
                    radius: a.radius,
                    start: 0.0,
                    sweep: std::f64::consts::TAU,
                },
                map.then_after(ocs(&a.normal)),
            )],
            EntityType::LwPolyline(p) if z(&p.extrusion_direction) => {
                let v: Vec<([f64; 2], f64)> =
                    p.vertices.iter().map(|v| ([v.x, v.y], v.bulge)).collect();
                polyline(
                    &v,
                    p.is_closed(),
                    map.then_after(ocs(&p.extrusion_direction)),
                )
            }
            EntityType::Polyline(p) if z(&p.normal) && p.flags & (8 | 16 | 64) == 0 => {
                // Spline-frame control points (vertex flag 16) are not on the curve.
                let v: Vec<([f64; 2], f64)> = p
                    .vertices()
                    .filter(|v| v.flags & 16 == 0)
                    .map(|v| ([v.location.x, v.location.y], v.bulge))
                    .collect();
                polyline(&v, p.is_closed(), map.then_after(ocs(&p.normal)))
            }
            EntityType::Spline(s) if !s.control_points.is_empty() => {
                if s.control_points.iter().any(|p| p.z != 0.0) {
                    self.c.skip("SPLINE not in the XY plane");
                    return Ok(());
                }
                vec![Seg::new(
                    Curve::Nurbs {
                        degree: s.degree_of_curve.max(0) as usize,
                        knots: s.knot_values.clone(),
                        points: s.control_points.iter().map(|p| [p.x, p.y]).collect(),
                        weights: s.weight_values.clone(),
                    },
                    map,
                )]
            }
            EntityType::Spline(_) => {
                self.c.skip("SPLINE with fit points only");
                return Ok(());
            }
            EntityType::Ellipse(el) if z(&el.normal) => {
                let m = [el.major_axis.x, el.major_axis.y];
                let s = el.normal.z.signum() * el.minor_axis_ratio;
                let sweep =
                    (el.end_parameter - el.start_parameter).rem_euclid(std::f64::consts::TAU);
                let sweep = if sweep <= 1e-12 {
                    std::f64::consts::TAU
                } else {
                    sweep
                };
                vec![Seg::new(
                    Curve::Ellipse {
                        center: [el.center.x, el.center.y],
                        u: m,
                        v: [-m[1] * s, m[0] * s],
                        start: el.start_parameter,
                        sweep,
                    },
                    map,
                )]
            }
            EntityType::Arc(_)
            | EntityType::Circle(_)
            | EntityType::LwPolyline(_)
            | EntityType::Ellipse(_) => {
                self.c.skip(format!("{kind} not in the XY plane"));
                return Ok(());
            }
            EntityType::Polyline(_) => {
                self.c.skip("3D POLYLINE or mesh");
                return Ok(());
            }
            _ => {
                self.c.skip(kind);
                return Ok(());
            }
        };
        if segs.is_empty() {
            self.c.skip(format!("{kind} with fewer than 2 vertices"));
            return Ok(());
        }
        self.c.entities += 1;
        self.c.pieces.push(Piece { segs, kind });
        Ok(())
    }

    fn insert(
        &mut self,
        ins: &::dxf::entities::Insert,
        map: Affine,
        layer: &str,
        depth: usize,
    ) -> Result<(), ImportError> {
        let Some(block) = self.blocks.get(&ins.name.to_ascii_uppercase()).copied() else {
            return Err(ImportError::Block {
                name: ins.name.clone(),
                reason: "the INSERT names a block the drawing does not define",
            });
        };
        // (`check_inserts` refused deeper nesting and cycles before the expansion began.)
        if depth >= MAX_BLOCK_DEPTH {
            return Err(ImportError::Block {
                name: ins.name.clone(),
                reason: "blocks nested more than 32 deep",
            });
        }
        let n = &ins.extrusion_direction;
        if !(n.x.abs() <= 1e-12 * n.z.abs() && n.y.abs() <= 1e-12 * n.z.abs()) {
            self.c.skip("INSERT not in the XY plane");
            return Ok(());
        }
        let ocs = if n.z < 0.0 {
            Affine::scale(-1.0, 1.0)
        } else {
            Affine::IDENTITY
        };
        let scale = Affine::scale(ins.x_scale_factor, ins.y_scale_factor)
            .then_after(Affine::translate(-block.base_point.x, -block.base_point.y));
        for row in 0..ins.row_count.max(1) {
            for col in 0..ins.column_count.max(1) {
                let m = map
                    .then_after(ocs)
                    .then_after(Affine::translate(ins.location.x, ins.location.y))
                    .then_after(Affine::rotate(ins.rotation.to_radians()))
                    .then_after(Affine::translate(
                        f64::from(col) * ins.column_spacing,
                        f64::from(row) * ins.row_spacing,
                    ))
                    .then_after(scale);
                for e in &block.entities {
                    self.entity(e, m, Some(layer), depth + 1)?;
                }
            }
        }
        Ok(())
    }
}

/// Refuses INSERTs that nest blocks more than [`MAX_BLOCK_DEPTH`] deep, blocks that insert
/// themselves (directly or through others), and expansions to more than [`MAX_EXPANDED`]
/// entities — all before anything is expanded, by one walk over the blocks reachable from
/// model space ([`super::nesting::walk`]: iterative, each block counted once). An INSERT of a
/// block the drawing does not define is left to the expansion to report.
fn check_inserts(drawing: &Drawing, blocks: &HashMap<String, &Block>) -> Result<(), ImportError> {
    use super::nesting::{Walk, cycle_names, walk};
    // A node: `None` the model space, `Some(key)` a block (its upper-case name).
    let entities = |n: Option<&str>| -> Vec<&Entity> {
        match n {
            None => drawing
                .entities()
                .filter(|e| !e.common.is_in_paper_space)
                .collect(),
            Some(k) => blocks[k].entities.iter().collect(),
        }
    };
    let target = |e: &Entity| -> Option<(&str, f64)> {
        let EntityType::Insert(ins) = &e.specific else {
            return None;
        };
        let (key, _) = blocks.get_key_value(&ins.name.to_ascii_uppercase())?;
        let cells = f64::from(ins.row_count.max(1)) * f64::from(ins.column_count.max(1));
        Some((key.as_str(), cells))
    };
    let at = |n: Option<&str>| match n {
        None => "the model space".to_string(),
        Some(k) => format!("block {:?}", blocks[k].name),
    };
    // A block's value: the blocks nested in it, itself included, and the entities it expands to.
    let r = walk(
        None,
        |n| {
            entities(n)
                .into_iter()
                .filter_map(|e| target(e).map(|(k, cells)| (Some(k), cells)))
                .collect()
        },
        |n, deps: &[(f64, &(usize, f64))]| {
            let own = entities(n)
                .into_iter()
                .filter(|e| target(e).is_none())
                .count();
            let depth = deps.iter().map(|(_, d)| d.0).max().unwrap_or(0) + usize::from(n.is_some());
            let copies = own as f64 + deps.iter().map(|(cells, d)| cells * d.1).sum::<f64>();
            if depth > MAX_BLOCK_DEPTH {
                return Err(ImportError::TooDeep {
                    what: "DXF blocks nested (INSERTs of blocks that insert blocks)",
                    limit: MAX_BLOCK_DEPTH,
                    at: at(n),
                });
            }
            if copies > MAX_EXPANDED as f64 {
                return Err(ImportError::TooManyCopies {
                    limit: MAX_EXPANDED,
                    copies,
                    at: at(n),
                });
            }
            Ok((depth, copies))
        },
    );
    match r {
        Ok(_) => Ok(()),
        Err(Walk::Refused(e)) => Err(e),
        Err(Walk::Cycle(path)) => Err(ImportError::Cycle {
            what: "each block INSERTs the next",
            path: cycle_names(
                &path
                    .iter()
                    .map(|n| n.map_or_else(String::new, |k| blocks[k].name.clone()))
                    .collect::<Vec<_>>(),
            ),
            limit: MAX_BLOCK_DEPTH,
        }),
    }
}

/// The segments of a 2D polyline with bulges (`bulge = tan(θ/4)`, θ the arc's signed angle).
fn polyline(v: &[([f64; 2], f64)], closed: bool, map: Affine) -> Vec<Seg> {
    if v.len() < 2 {
        return Vec::new();
    }
    let n = if closed { v.len() } else { v.len() - 1 };
    (0..n)
        .map(|i| {
            let (a, bulge) = v[i];
            let b = v[(i + 1) % v.len()].0;
            Seg::new(bulge_curve(a, b, bulge), map)
        })
        .collect()
}

/// The curve from `a` to `b` with `bulge`: a line for 0, else the arc of angle 4·atan(bulge)
/// (counter-clockwise for a positive bulge).
fn bulge_curve(a: [f64; 2], b: [f64; 2], bulge: f64) -> Curve {
    let c = [b[0] - a[0], b[1] - a[1]];
    let d = c[0].hypot(c[1]);
    if bulge == 0.0 || d == 0.0 || !bulge.is_finite() {
        return Curve::Line(a, b);
    }
    // The centre lies on the chord's perpendicular bisector, (1 − b²)/(4b)·d to the left.
    let h = (1.0 - bulge * bulge) / (4.0 * bulge);
    let m = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
    let center = [m[0] - h * c[1], m[1] + h * c[0]];
    let radius = (a[0] - center[0]).hypot(a[1] - center[1]);
    Curve::Arc {
        center,
        radius,
        start: (a[1] - center[1]).atan2(a[0] - center[0]),
        sweep: 4.0 * bulge.atan(),
    }
}

fn kind_name(e: &EntityType) -> &'static str {
    match e {
        EntityType::Line(_) => "LINE",
        EntityType::Arc(_) => "ARC",
        EntityType::Circle(_) => "CIRCLE",
        EntityType::LwPolyline(_) => "LWPOLYLINE",
        EntityType::Polyline(_) => "POLYLINE",
        EntityType::Spline(_) => "SPLINE",
        EntityType::Ellipse(_) => "ELLIPSE",
        EntityType::Insert(_) => "INSERT",
        EntityType::Text(_) => "TEXT",
        EntityType::MText(_) => "MTEXT",
        EntityType::RotatedDimension(_)
        | EntityType::RadialDimension(_)
        | EntityType::DiameterDimension(_)
        | EntityType::AngularThreePointDimension(_)
        | EntityType::OrdinateDimension(_) => "DIMENSION",
        EntityType::Leader(_) => "LEADER",
        EntityType::ModelPoint(_) => "POINT",
        EntityType::Solid(_) => "SOLID",
        EntityType::Trace(_) => "TRACE",
        EntityType::Ray(_) => "RAY",
        EntityType::XLine(_) => "XLINE",
        EntityType::Attribute(_) => "ATTRIB",
        EntityType::AttributeDefinition(_) => "ATTDEF",
        EntityType::Image(_) => "IMAGE",
        EntityType::Tolerance(_) => "TOLERANCE",
        EntityType::MLine(_) => "MLINE",
        EntityType::Face3D(_) => "3DFACE",
        EntityType::Solid3D(_) => "3DSOLID",
        EntityType::Region(_) => "REGION",
        EntityType::Body(_) => "BODY",
        EntityType::Wipeout(_) => "WIPEOUT",
        EntityType::Shape(_) => "SHAPE",
        EntityType::Helix(_) => "HELIX",
        EntityType::ProxyEntity(_) => "ACAD_PROXY_ENTITY",
        EntityType::ArcAlignedText(_) => "ARCALIGNEDTEXT",
        EntityType::Light(_) => "LIGHT",
        EntityType::OleFrame(_) => "OLEFRAME",
        EntityType::Ole2Frame(_) => "OLE2FRAME",
        EntityType::RText(_) => "RTEXT",
        EntityType::Section(_) => "SECTION",
        EntityType::Seqend(_) => "SEQEND",
        EntityType::Vertex(_) => "VERTEX",
        EntityType::DgnUnderlay(_) => "DGNUNDERLAY",
        EntityType::DwfUnderlay(_) => "DWFUNDERLAY",
        EntityType::PdfUnderlay(_) => "PDFUNDERLAY",
    }
}

/// Entity records that are parts of another entity (a POLYLINE's vertices, an INSERT's
/// attributes) or section structure, not entities of their own.
const NOT_ENTITIES: &[&str] = &[
    "VERTEX", "SEQEND", "ATTRIB", "BLOCK", "ENDBLK", "ENDSEC", "EOF",
];

/// Counts the entities of the ENTITIES and BLOCKS sections (`(in a block, kind)`), on `layer`
/// if given (by their own group 8), from the ASCII group codes. This reads no geometry: it only
/// makes sure that nothing the `dxf` crate drops is dropped silently.
fn scan_entities(bytes: &[u8], layer: Option<&str>) -> Vec<((bool, String), usize)> {
    let text = String::from_utf8_lossy(bytes);
    let mut lines = text.lines().map(str::trim);
    let mut out: HashMap<(bool, String), usize> = HashMap::new();
    let mut section = String::new();
    let mut current: Option<((bool, String), Option<String>)> = None;
    type Current = Option<((bool, String), Option<String>)>;
    let flush = |cur: &mut Current, out: &mut HashMap<(bool, String), usize>| {
        if let Some((key, l)) = cur.take() {
            let on = match (layer, l) {
                (None, _) => true,
                (Some(want), Some(l)) => l.eq_ignore_ascii_case(want),
                (Some(_), None) => false,
            };
            if on {
                *out.entry(key).or_insert(0) += 1;
            }
        }
    };
    let mut expect_section_name = false;
    while let (Some(code), Some(value)) = (lines.next(), lines.next()) {
        match code {
            "0" => {
                flush(&mut current, &mut out);
                expect_section_name = value == "SECTION";
                if value == "ENDSEC" {
                    section.clear();
                }
                if (section == "ENTITIES" || section == "BLOCKS")
                    && !expect_section_name
                    && !NOT_ENTITIES.contains(&value)
                    && !value.is_empty()
                {
                    // The crate reads 3DLINE as a LINE.
                    let kind = if value == "3DLINE" { "LINE" } else { value };
                    current = Some(((section == "BLOCKS", kind.to_string()), None));
                }
            }
            "2" if expect_section_name => {
                section = value.to_string();
                expect_section_name = false;
            }
            "8" => {
                if let Some((_, l)) = &mut current
                    && l.is_none()
                {
                    *l = Some(value.to_string());
                }
            }
            _ => {}
        }
    }
    flush(&mut current, &mut out);
    let mut v: Vec<_> = out.into_iter().collect();
    v.sort();
    v
}

fn units(u: DxfUnits) -> Units {
    let name = match u {
        DxfUnits::Unitless => return Units::Unitless,
        DxfUnits::Inches => "inches",
        DxfUnits::Feet => "feet",
        DxfUnits::Miles => "miles",
        DxfUnits::Millimeters => "millimeters",
        DxfUnits::Centimeters => "centimeters",
        DxfUnits::Meters => "meters",
        DxfUnits::Kilometers => "kilometers",
        DxfUnits::Microinches => "microinches",
        DxfUnits::Mils => "mils",
        DxfUnits::Yards => "yards",
        DxfUnits::Angstroms => "angstroms",
        DxfUnits::Nanometers => "nanometers",
        DxfUnits::Microns => "microns",
        DxfUnits::Decimeters => "decimeters",
        DxfUnits::Decameters => "decameters",
        DxfUnits::Hectometers => "hectometers",
        DxfUnits::Gigameters => "gigameters",
        DxfUnits::AstronomicalUnits => "astronomical units",
        DxfUnits::LightYears => "light years",
        DxfUnits::Parsecs => "parsecs",
        DxfUnits::USSurveyFeet => "US survey feet",
        DxfUnits::USSurveyInch => "US survey inches",
        DxfUnits::USSurveyYard => "US survey yards",
        DxfUnits::USSurveyMile => "US survey miles",
    };
    Units::Dxf(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bulge_of_one_is_a_half_circle_to_the_right_of_the_chord() {
        // From (0,0) to (2,0), bulge 1: counter-clockwise half circle about (1,0) through (1,-1).
        let c = bulge_curve([0.0, 0.0], [2.0, 0.0], 1.0);
        let mid = c.eval(0.5);
        assert!(
            (mid[0] - 1.0).abs() < 1e-15 && (mid[1] + 1.0).abs() < 1e-15,
            "{mid:?}"
        );
        let end = c.eval(1.0);
        assert!((end[0] - 2.0).abs() < 1e-15 && end[1].abs() < 1e-15);
        // A small negative bulge bulges to the left.
        let c = bulge_curve([0.0, 0.0], [2.0, 0.0], -0.25);
        assert!(c.eval(0.5)[1] > 0.0);
        let e = c.eval(1.0);
        assert!((e[0] - 2.0).abs() < 1e-14 && e[1].abs() < 1e-14);
    }
}
