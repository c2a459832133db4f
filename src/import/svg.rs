//! SVG drawings, read with `usvg` (the same version resvg uses for `grasp4 plot -o x.png`).
//!
//! usvg resolves the document first: `rect` (with rounded corners), `circle`, `ellipse`,
//! `polygon`, `polyline`, `line` and `path` all become paths of lines and quadratic or cubic
//! Béziers (elliptical arcs become cubics), with every `transform` and the `viewBox` composed
//! into one map per path. Each subpath is one piece; `Z` closes it exactly. Images and text are
//! skipped and counted; elements that draw nothing (no fill and no stroke, `display="none"`) are
//! dropped by usvg before this module sees them.
//!
//! Coordinates are those of the canvas, with y turned upwards (`y' = height − y`) so that the
//! part is not mirrored. When the root `<svg>` states its `width` (or else its `height`) in a
//! physical unit (`mm`, `cm`, `in`, `pt`, `pc`, `Q`), the canvas is measured in that unit
//! ([`Units::Svg`]: `width="100mm" viewBox="0 0 100 50"` gives coordinates in millimetres, a
//! user unit being 1 mm; `width="100mm"` without a viewBox gives user units of 1 CSS pixel,
//! converted to millimetres at 96 pixels per inch). Otherwise (no width, a bare number, `px`,
//! `%`, `em`) the coordinates are CSS pixels ([`Units::SvgPixels`]), and the outputs say that
//! the drawing states no physical unit. usvg stores
//! coordinates in single precision; the default gap tolerance is never below the resulting
//! rounding (16 ε₃₂ × the largest coordinate).

use super::contour::{Affine, Collected, Curve, MAX_POINTS, Piece, Seg, assemble};
use super::{ImportError, ImportOptions, Outline, Units};
use std::collections::HashMap;
use usvg::tiny_skia_path::PathSegment;
use usvg::{Node, Tree};

/// Reads the outline of an SVG document.
///
/// # Errors
/// The text is not SVG ([`ImportError::Parse`]), no element has the `layer` id, the document
/// has no closed shape, or any bad drawing of [`ImportError`].
pub fn read(text: &str, opts: &ImportOptions) -> Result<Outline, ImportError> {
    let parse_error = |e: usvg::Error| ImportError::Parse {
        format: "SVG",
        message: e.to_string(),
    };
    // The XML parsed once, as usvg parses it (a DOCTYPE allowed: Illustrator and older
    // Inkscape write one), for every look at the document: the arc budget, the size, the text
    // count and usvg itself. Parsed without the DOCTYPE allowed, such a document used to be
    // read by usvg but not here: its `width="100mm"` was ignored (coordinates in pixels,
    // reported as `px`), its text was not counted and its arcs were not budgeted.
    let doc = usvg::roxmltree::Document::parse_with_options(
        text,
        usvg::roxmltree::ParsingOptions {
            allow_dtd: true,
            ..Default::default()
        },
    )
    .map_err(|e| parse_error(usvg::Error::ParsingFailed(e)))?;
    arc_budget(&doc)?;
    let tree = Tree::from_xmltree(&doc, &usvg::Options::default()).map_err(parse_error)?;
    let height = f64::from(tree.size().height());
    let (units, px_per_unit) = physical_units(&doc);
    let k = 1.0 / px_per_unit;
    // Canvas pixels to the document's unit, y turned upwards.
    let flip = Affine([k, 0.0, 0.0, -k, 0.0, k * height]);
    let mut c = Collected::default();
    match &opts.layer {
        Some(id) => {
            let Some(node) = tree.node_by_id(id) else {
                let mut ids = Vec::new();
                group_ids(tree.root(), &mut ids);
                return Err(ImportError::EmptyLayer {
                    layer: id.clone(),
                    layers: ids,
                });
            };
            visit(node, flip, &mut c);
            if c.entities == 0 && c.skipped.is_empty() && !has_text(&doc, id) {
                return Err(ImportError::EmptyLayer {
                    layer: id.clone(),
                    layers: Vec::new(),
                });
            }
        }
        None => {
            for n in tree.root().children() {
                visit(n, flip, &mut c);
            }
        }
    }
    // Text elements, counted from the XML (under the layer's element, if any).
    let top = match &opts.layer {
        Some(id) => doc
            .descendants()
            .find(|n| n.attribute("id") == Some(id.as_str())),
        None => Some(doc.root()),
    };
    if let Some(top) = top {
        for _ in top.descendants().filter(|n| n.has_tag_name("text")) {
            c.skip("text");
        }
    }
    let largest = c
        .pieces
        .iter()
        .flat_map(|p| &p.segs)
        .flat_map(|s| match &s.curve {
            Curve::Bezier(pts) => pts.iter().map(|&q| s.map.apply(q)).collect::<Vec<_>>(),
            Curve::Line(a, b) => vec![s.map.apply(*a), s.map.apply(*b)],
            _ => Vec::new(),
        })
        .fold(0.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs()));
    c.gap_floor = 16.0 * f64::from(f32::EPSILON) * largest;
    assemble(c, units, opts)
}

/// An upper bound on the cubic pieces usvg makes of one elliptical arc (kurbo 0.11,
/// `Arc::append_iter` with svgtypes' tolerance 0.1: about (r / 0.1)^(1/6) per turn, r the
/// larger radius after the SVG rule that scales the radii up until they reach the end
/// point), and that radius. It grows without bound with the radius, so an arc whose radius is
/// absurd (an end point near 10²⁸ in a mutated path: the radii are scaled up to reach it)
/// would take minutes and gigabytes inside usvg, before this module sees a single piece.
///
/// A bound, not the count: svgtypes starts each arc at the end of the previous piece *as it
/// computed it*, which may differ from the end point written in the path by rounding (found by
/// fuzzing: an arc of radius 2.5·10²⁰ ended 2.5·10⁷ away from its written end, and the next
/// arc, with radii 20 and 4·10²⁰, was then scaled up to 2.5·10²⁶ and made 28,000 pieces where
/// the written end points give 4,036). So the chord is widened by 10⁻⁶ of the end points'
/// size, the radii are scaled by the largest factor that chord can need (`chord / (2 r_min)`,
/// at least 1), and the arc is counted as a whole turn (the most it can sweep); an arc whose
/// ends coincide (a line for kurbo) counts as a whole ellipse too, unless its radii are ≤ 10⁻⁵
/// (then kurbo always draws a line).
fn arc_cubics(arc: &kurbo::SvgArc) -> (f64, f64) {
    let (rx, ry) = (arc.radii.x.abs(), arc.radii.y.abs());
    if rx <= 1e-5 || ry <= 1e-5 {
        return (0.0, 0.0);
    }
    let (r_min, r_max) = (rx.min(ry), rx.max(ry));
    let size = arc.from.to_vec2().hypot() + arc.to.to_vec2().hypot();
    let chord = (arc.to - arc.from).hypot() + 1e-6 * size;
    let r = r_max * (chord / (2.0 * r_min)).max(1.0);
    let n = (1.1163 * r / 0.1).powf(1.0 / 6.0).max(3.999_999).ceil();
    // NaN (a NaN radius or end point) is counted as infinitely many: refused.
    (if n.is_nan() { f64::INFINITY } else { n }, r)
}

/// At most this many cubic pieces for one elliptical arc. usvg's conversion of one arc is
/// quadratic in its pieces (found by fuzzing: an arc with a radius of 10³⁴ makes about 4·10⁵
/// pieces and ran for minutes while the total stayed below [`MAX_POINTS`]; measured in release:
/// ~9·10³ pieces 0.3 s, ~4·10⁴ pieces 5 s). 4,096 pieces is an arc of radius ≈ 10²² drawing
/// units at usvg's tolerance of 0.1: no real drawing comes near it.
pub const MAX_ARC_CUBICS: usize = 4_096;

/// At most this much conversion work in all: the sum over every elliptical arc (every copy of
/// it) of the square of its cubic pieces, the cost of svgtypes' conversion of one arc (found by
/// fuzzing: 16 arcs of ≈ 3,600 pieces each, every one below [`MAX_ARC_CUBICS`], made 0.3 s in
/// release, 6·10⁹ instructions, nearly all of it `memcpy` inside svgtypes' arc simplifier, and
/// over 1 s in the fuzz build). 2²⁶ is four arcs at the per-arc cap (≈ 0.1 s); an ordinary
/// drawing (arcs of a few to a few tens of pieces) would need over 10⁵ arcs to reach it, and
/// meets [`MAX_POINTS`] first.
pub const MAX_ARC_WORK: f64 = (1u64 << 26) as f64;

/// The pieces of path data `d` (those before a syntax error, as usvg reads them): the cubics
/// of its elliptical arcs, tracking the current point as svgtypes' simplifying parser does,
/// and one per other segment; the conversion work (the sum of the squares of the arcs' pieces,
/// [`MAX_ARC_WORK`]); and the largest radius. An arc of more than [`MAX_ARC_CUBICS`] pieces
/// counts as infinitely many.
fn path_arc_cubics(d: &str) -> Pieces {
    use svgtypes::PathSegment as S;
    let (mut x, mut y, mut sx, mut sy) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let (mut total, mut work, mut largest) = (0.0, 0.0, 0.0f64);
    for seg in svgtypes::PathParser::from(d) {
        let Ok(seg) = seg else { break };
        let rel = |abs: bool, px: f64, py: f64| if abs { (px, py) } else { (x + px, y + py) };
        match seg {
            S::MoveTo { abs, x: px, y: py } => {
                (x, y) = rel(abs, px, py);
                (sx, sy) = (x, y);
            }
            S::LineTo { abs, x: px, y: py }
            | S::SmoothQuadratic { abs, x: px, y: py }
            | S::Quadratic {
                abs, x: px, y: py, ..
            }
            | S::SmoothCurveTo {
                abs, x: px, y: py, ..
            }
            | S::CurveTo {
                abs, x: px, y: py, ..
            } => {
                (x, y) = rel(abs, px, py);
                total += 1.0;
            }
            S::HorizontalLineTo { abs, x: px } => {
                x = if abs { px } else { x + px };
                total += 1.0;
            }
            S::VerticalLineTo { abs, y: py } => {
                y = if abs { py } else { y + py };
                total += 1.0;
            }
            S::EllipticalArc {
                abs,
                rx,
                ry,
                x_axis_rotation,
                large_arc,
                sweep,
                x: px,
                y: py,
            } => {
                let to = rel(abs, px, py);
                let (n, r) = arc_cubics(&kurbo::SvgArc {
                    from: kurbo::Point::new(x, y),
                    to: kurbo::Point::new(to.0, to.1),
                    radii: kurbo::Vec2::new(rx, ry),
                    x_rotation: x_axis_rotation.to_radians(),
                    large_arc,
                    sweep,
                });
                total += if n > MAX_ARC_CUBICS as f64 {
                    f64::INFINITY
                } else {
                    n
                };
                work += n * n;
                largest = largest.max(r);
                (x, y) = to;
            }
            S::ClosePath { .. } => (x, y) = (sx, sy),
        }
    }
    Pieces {
        count: total,
        work,
        radius: largest,
    }
}

/// What one element (or a subtree, with its `<use>` copies) costs usvg: cubic pieces and other
/// segments, the arcs' conversion work, and the largest radius.
#[derive(Debug, Clone, Copy, Default)]
struct Pieces {
    count: f64,
    work: f64,
    radius: f64,
}

/// Refuses a document that would make more than [`MAX_POINTS`] pieces inside usvg:
/// [`ImportError::TooManyPoints`] before usvg is asked to convert it. An element's pieces: the
/// cubics of its elliptical arcs (in `path` data, and the radii of `circle`, `ellipse` and
/// rounded `rect`) and one per other path segment or `polygon`/`polyline` point. Each `<use>`
/// counts its target again, recursively (usvg converts a used element once per use: found
/// while hardening, 1,000 uses of one circle took 14 s and 530 MB, and nested uses multiply),
/// so "billion laughs" documents are refused at once; a cycle of uses counts once (usvg
/// refuses it). Elements inside `defs` are counted once more than they are drawn (an upper
/// bound). A radius given with a unit is counted as if in inches (96 px, the largest factor
/// of the common units).
fn arc_budget(doc: &usvg::roxmltree::Document) -> Result<(), ImportError> {
    let mut largest = 0.0f64;
    let mut arc_capped = false;
    let mut own = |n: &usvg::roxmltree::Node| -> Pieces {
        let p = element_pieces(n);
        largest = largest.max(2.0 * p.radius);
        arc_capped |= p.count.is_infinite();
        p
    };
    let ids: HashMap<&str, usvg::roxmltree::NodeId> = doc
        .descendants()
        .filter_map(|n| n.attribute("id").map(|id| (id, n.id())))
        .collect();
    let target = |n: &usvg::roxmltree::Node| -> Option<usvg::roxmltree::NodeId> {
        if !n.has_tag_name("use") {
            return None;
        }
        let href = n
            .attribute(("http://www.w3.org/1999/xlink", "href"))
            .or_else(|| n.attribute("href"))?;
        ids.get(href.strip_prefix('#')?).copied()
    };
    // Post-order over the element tree plus the use → target edges, iteratively (a deep
    // document must not overflow the stack); `cost` memoises each node's total.
    let mut cost: HashMap<usvg::roxmltree::NodeId, Pieces> = HashMap::new();
    let mut open: std::collections::HashSet<usvg::roxmltree::NodeId> = Default::default();
    let mut stack = vec![(doc.root(), false)];
    while let Some((n, expanded)) = stack.pop() {
        if cost.contains_key(&n.id()) {
            continue;
        }
        let deps = n
            .children()
            .filter(|c| c.is_element())
            .chain(target(&n).map(|t| doc.get_node(t).expect("an id of this document")));
        if !expanded {
            open.insert(n.id());
            stack.push((n, true));
            for c in deps {
                if !cost.contains_key(&c.id()) && !open.contains(&c.id()) {
                    stack.push((c, false));
                }
            }
            continue;
        }
        // A dependency still open is a cycle through `use`: counted once, elsewhere.
        let total = deps
            .map(|c| cost.get(&c.id()).copied().unwrap_or_default())
            .fold(own(&n), |a, b| Pieces {
                count: a.count + b.count,
                work: a.work + b.work,
                radius: a.radius.max(b.radius),
            });
        open.remove(&n.id());
        let too_much_work = total.work.is_nan() || total.work > MAX_ARC_WORK;
        if total.count.is_nan() || total.count > MAX_POINTS as f64 || too_much_work {
            return Err(ImportError::TooManyPoints {
                limit: if arc_capped || too_much_work {
                    MAX_ARC_CUBICS
                } else {
                    MAX_POINTS
                },
                tolerance: None,
                size: largest,
            });
        }
        cost.insert(n.id(), total);
    }
    Ok(())
}

/// The pieces usvg makes of one element by itself (not its children) and its largest radius
/// ([`arc_budget`]).
fn element_pieces(n: &usvg::roxmltree::Node) -> Pieces {
    let radius = |a: &str| -> f64 {
        n.attribute(a)
            .and_then(|v| v.parse::<svgtypes::Length>().ok())
            .map_or(0.0, |l| {
                l.number.abs()
                    * if l.unit == svgtypes::LengthUnit::None {
                        1.0
                    } else {
                        96.0
                    }
            })
    };
    let plain = |count: f64| Pieces {
        count,
        ..Pieces::default()
    };
    match n.tag_name().name() {
        "path" => n.attribute("d").map_or(Pieces::default(), path_arc_cubics),
        "polygon" | "polyline" => plain(n.attribute("points").map_or(0.0, |p| {
            (p.split([',', ' ', '\t', '\n', '\r']).count() / 2) as f64
        })),
        "circle" | "ellipse" | "rect" => {
            let r = radius("r").max(radius("rx")).max(radius("ry"));
            if r == 0.0 {
                plain(if n.has_tag_name("rect") { 4.0 } else { 0.0 })
            } else {
                let r = r.min(f64::from(f32::MAX));
                // Four quarter arcs, each a quarter of the whole turn that `arc_cubics` counts
                // (usvg builds them from the radius itself: no end point to round).
                let quarter = kurbo::SvgArc {
                    from: kurbo::Point::new(r, 0.0),
                    to: kurbo::Point::new(0.0, r),
                    radii: kurbo::Vec2::new(r, r),
                    x_rotation: 0.0,
                    large_arc: false,
                    sweep: true,
                };
                let n = (arc_cubics(&quarter).0 / 4.0).ceil();
                Pieces {
                    count: if n > MAX_ARC_CUBICS as f64 {
                        f64::INFINITY
                    } else {
                        4.0 * n + 4.0
                    },
                    work: 4.0 * n * n,
                    radius: r,
                }
            }
        }
        _ => Pieces::default(),
    }
}

/// The unit of the document and the CSS pixels in one of it, from the root element's `width`
/// (else `height`): `(Units::SvgPixels, 1)` when neither states a physical unit.
fn physical_units(doc: &usvg::roxmltree::Document) -> (Units, f64) {
    let root = doc.root_element();
    for attr in ["width", "height"] {
        if let Some(v) = root.attribute(attr)
            && let Some(u) = unit_of(v)
        {
            return u;
        }
    }
    (Units::SvgPixels, 1.0)
}

/// The physical unit of a length like `100mm` (CSS: 96 px per inch), if it has one.
fn unit_of(length: &str) -> Option<(Units, f64)> {
    let v = length.trim();
    let split = v
        .find(|c: char| c.is_ascii_alphabetic() || c == '%')
        .unwrap_or(v.len());
    let (num, unit) = v.split_at(split);
    if num
        .trim()
        .parse::<f64>()
        .ok()
        .is_none_or(|x| !(x.is_finite() && x > 0.0))
    {
        return None;
    }
    let (name, px) = match unit.trim() {
        "mm" => ("millimeters", 96.0 / 25.4),
        // A quarter-millimetre: reported in millimetres.
        "Q" | "q" => ("millimeters", 96.0 / 25.4),
        "cm" => ("centimeters", 96.0 / 2.54),
        "in" => ("inches", 96.0),
        "pt" => ("points", 96.0 / 72.0),
        "pc" => ("picas", 16.0),
        _ => return None,
    };
    Some((Units::Svg(name), px))
}

fn group_ids(g: &usvg::Group, out: &mut Vec<String>) {
    for n in g.children() {
        if !n.id().is_empty() {
            out.push(n.id().to_string());
        }
        if let Node::Group(g) = n {
            group_ids(g, out);
        }
    }
}

fn visit(node: &Node, flip: Affine, c: &mut Collected) {
    match node {
        Node::Group(g) => {
            for n in g.children() {
                visit(n, flip, c);
            }
        }
        Node::Path(p) => {
            let t = p.abs_transform();
            let map = flip.then_after(Affine([
                f64::from(t.sx),
                f64::from(t.kx),
                f64::from(t.ky),
                f64::from(t.sy),
                f64::from(t.tx),
                f64::from(t.ty),
            ]));
            let before = c.pieces.len();
            path(p.data(), map, c);
            if c.pieces.len() > before {
                c.entities += 1;
            }
        }
        Node::Image(_) => c.skip("image"),
        // Counted from the document itself (usvg drops text that no font can lay out).
        Node::Text(_) => {}
    }
}

/// One piece per subpath.
fn path(data: &usvg::tiny_skia_path::Path, map: Affine, c: &mut Collected) {
    let p = |q: usvg::tiny_skia_path::Point| [f64::from(q.x), f64::from(q.y)];
    let mut segs: Vec<Seg> = Vec::new();
    let mut start = [0.0, 0.0];
    let mut at = [0.0, 0.0];
    let finish = |segs: &mut Vec<Seg>, c: &mut Collected| {
        if !segs.is_empty() {
            c.pieces.push(Piece {
                segs: std::mem::take(segs),
                kind: "path",
            });
        }
    };
    for s in data.segments() {
        match s {
            PathSegment::MoveTo(q) => {
                finish(&mut segs, c);
                start = p(q);
                at = start;
            }
            PathSegment::LineTo(q) => {
                segs.push(Seg::new(Curve::Line(at, p(q)), map));
                at = p(q);
            }
            PathSegment::QuadTo(q1, q) => {
                segs.push(Seg::new(Curve::Bezier(vec![at, p(q1), p(q)]), map));
                at = p(q);
            }
            PathSegment::CubicTo(q1, q2, q) => {
                segs.push(Seg::new(Curve::Bezier(vec![at, p(q1), p(q2), p(q)]), map));
                at = p(q);
            }
            PathSegment::Close => {
                if at != start {
                    segs.push(Seg::new(Curve::Line(at, start), map));
                }
                at = start;
                finish(&mut segs, c);
            }
        }
    }
    finish(&mut segs, c);
}

/// Whether the element with `id` holds text (which makes it a non-empty layer).
fn has_text(doc: &usvg::roxmltree::Document, id: &str) -> bool {
    doc.descendants()
        .find(|n| n.attribute("id") == Some(id))
        .is_some_and(|n| n.descendants().any(|d| d.has_tag_name("text")))
}
