//! SVG drawings, read with `usvg` (the same version resvg uses for `grasp4 plot -o x.png`).
//!
//! usvg resolves the document first: `rect` (with rounded corners), `circle`, `ellipse`,
//! `polygon`, `polyline`, `line` and `path` all become paths of lines and quadratic or cubic
//! Béziers (elliptical arcs become cubics), with every `transform` (and the root's `viewBox`,
//! whose map this reader replaces by its own: below) composed into one map per path. Each
//! subpath is one piece; `Z` closes it exactly. Images and text are skipped and counted;
//! elements that draw nothing (no fill and no stroke, `display="none"`) are dropped by usvg
//! before this module sees them.
//!
//! # Size and unit
//!
//! The coordinates are those of the drawing's viewport, in the unit its root `<svg>` states,
//! with y turned upwards (`y' = H − y`, H the viewport's height) so that the part is not
//! mirrored. CSS lengths: 96 px per inch, 25.4 mm per inch, 72 pt and 6 pc per inch, 4 Q per mm.
//!
//! - **The unit** is that of the root's `width` if it is physical (`mm`, `cm`, `Q`, `in`, `pt`,
//!   `pc`), else that of its `height`: [`Units::Svg`] (`millimeters`, also for `Q`,
//!   `centimeters`, `inches`, `points`, `picas`), one coordinate unit being one of it. The other
//!   size is converted (`width="100mm" height="2in"`: millimetres, the height 50.8 mm;
//!   `width="200px" height="50mm"`: millimetres, the width 200 × 25.4/96 mm). When neither is
//!   physical (absent, a bare number, `px`, `%`, `em`, `ex`) the coordinates are CSS pixels,
//!   [`Units::SvgPixels`], computed by the same rules, and the outputs say that the drawing
//!   states no physical size.
//! - **The viewport** `W × H` is the drawing's own size as SVG 2 (§8.2, intrinsic sizing) and
//!   CSS 2 (§10.3.2) give it for an SVG used as an image: a `width` or `height` that is a
//!   length (a unit above, `px`, a bare number, or `em`/`ex` at usvg's font size: the root's
//!   `font-size`, 12 px by default) is its own; a missing one, or a percentage (a drawing has no
//!   containing block), follows from the other and the viewBox's aspect ratio:
//!   `height="50mm" viewBox="0 0 100 50"` is 100 mm wide, 1 mm per user unit;
//!   `width="200mm" viewBox="0 0 100 50"` is 100 mm tall, 2 mm per user unit. With a viewBox
//!   and neither size the viewport is the viewBox, one CSS pixel per user unit.
//! - **The viewBox** `vx vy vw vh` maps onto the viewport: `sx = W / vw`, `sy = H / vh`. With
//!   `preserveAspectRatio` `meet` (the default is `xMidYMid meet`) both become min(sx, sy), with
//!   `slice` max(sx, sy): one scale, and the alignment only moves the part, to
//!   `tx = −vx·sx + fx·(W − vw·sx)` (fx = 0, ½, 1 for `xMin`, `xMid`, `xMax`; ty likewise with
//!   `YMin`, `YMid`, `YMax`). With `none` each axis keeps its own scale: the part is stretched as
//!   the drawing prints (a circle in it is an ellipse on paper) and the coordinates are still
//!   in the stated unit along both axes (a transform in the document that scales x and y
//!   differently is honoured the same way). When one size follows from the other the viewport
//!   has the viewBox's shape, so every alignment gives the same map. A user point `(x, y)` is
//!   at `((tx + sx·x) / u, (H − ty − sy·y) / u)`, u the CSS pixels in the reported unit.
//!   Nothing is clipped to the viewport (a `slice` drawing's part outside it is kept).
//! - **Without a viewBox** a user unit is one CSS pixel (`width="100mm" height="50mm"`: user
//!   units × 25.4/96 mm) and H is the `height`. Without a height (absent or a percentage), y is
//!   turned about usvg's canvas height, the drawing's bounding box: the part's lowest point
//!   lands at y = 0 (so too for a height in `em` or `ex` when the width is missing or a
//!   percentage: usvg then sizes its canvas by the bounding box); only the position depends on
//!   it.
//! - **Refused**, with [`ImportError::SvgSize`] naming the attribute, the value and what is
//!   accepted (usvg itself ignores such a value and takes `100%` or no viewBox, so the scale
//!   would be a guess): a `width` or `height` that is not a number > 0 followed at once by one
//!   of these units, lowercase, or by nothing (`100furlong`, `12 mm`, `5MM`, `-5mm`, `0`); a
//!   `viewBox` that is not four numbers with its width and height > 0; a `preserveAspectRatio`
//!   that is not `none` or `x(Min|Mid|Max)Y(Min|Mid|Max)`, optionally followed by `meet` or
//!   `slice` (a leading `defer`, for images only, is ignored); sizes beyond single precision.
//!
//! usvg's own canvas, what resvg renders, differs: usvg takes a missing or percentage size as
//! that percentage of the viewBox's (so `height="50mm" viewBox="0 0 100 50"` is a canvas 100 px
//! wide holding the drawing at 1 px per user unit, centred). This reader undoes usvg's root
//! transform (computed as usvg computes it) and applies the map above.
//!
//! usvg stores coordinates in single precision; the default gap tolerance is never below the
//! resulting rounding (16 ε₃₂ × the largest coordinate, of the outline or of usvg's canvas
//! carried to the outline's unit).

use super::contour::{Affine, Collected, Curve, MAX_POINTS, Piece, Seg, assemble};
use super::{ImportError, ImportOptions, Outline, Units};
use std::collections::HashMap;
use usvg::tiny_skia_path::PathSegment;
use usvg::{Node, Tree};

/// Reads the outline of an SVG document.
///
/// The document is parsed and converted on a thread of its own ([`STACK`]); images are never
/// loaded (each counts as skipped).
///
/// # Errors
/// The text is not SVG ([`ImportError::Parse`]), it nests more than [`MAX_NESTING`] levels
/// deep ([`ImportError::TooDeep`]) or refers to itself ([`ImportError::Cycle`]), no element
/// has the `layer` id, the document has no closed shape, or any bad drawing of
/// [`ImportError`].
pub fn read(text: &str, opts: &ImportOptions) -> Result<Outline, ImportError> {
    // Before any parser: the XML parser recurses once per element level.
    xml_depth(text)?;
    on_own_stack(|| read_checked(text, opts))
}

/// [`read`] past the byte scan, on the reader's own thread.
fn read_checked(text: &str, opts: &ImportOptions) -> Result<Outline, ImportError> {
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
    walk_document(&doc)?;
    // The size is checked before usvg, which would ignore a size it cannot read (a root that
    // is not `svg` is left to usvg to refuse).
    let root = doc.root_element();
    let size = if root.tag_name().name() == "svg" {
        root_size(&root)?
    } else {
        RootSize {
            width: Extent::Auto,
            height: Extent::Auto,
            view_box: None,
            align: None,
            slice: false,
        }
    };
    let tree = Tree::from_xmltree(&doc, &usvg_options()).map_err(parse_error)?;
    // usvg's canvas to the document's unit, y turned upwards.
    let (units, flip) = canvas_map(&root, &size, tree.size())?;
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
    // (and never below the rounding of usvg's canvas coordinates, counted in `visit`)
    c.gap_floor = c.gap_floor.max(16.0 * f64::from(f32::EPSILON) * largest);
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

/// At most this many levels of nesting in an SVG document: elements inside elements (the root
/// `<svg>` is level 1), and through the references usvg follows — a `<use>` puts its target 2
/// levels below itself (usvg counts it so), and a reference (`url(#…)` in `fill`, `stroke`,
/// `clip-path`, `mask`, `filter`, `marker-start`, `marker-mid`, `marker-end`, given by an
/// attribute, a `style` or a `<style>` sheet; the `href` of a pattern, gradient, filter,
/// `feImage` or `textPath`) puts its target 1 level below the deepest element under the
/// referring one (`fill` and the markers are inherited: their consumer may be that deep). Deeper
/// is refused with [`ImportError::TooDeep`], a reference back to where it started with
/// [`ImportError::Cycle`] — before any parser that recurses per level sees it: the XML parser
/// (10⁵ nested `<g>` overflowed the main thread's 8 MiB stack) and usvg's conversion, which
/// follows clip paths, masks, patterns, markers and filter images by recursion (a chain of 10⁵
/// of any of them overflowed the stack, and usvg followed some cycles without end).
///
/// usvg itself refuses elements more than 1,024 levels below the root ("nodes limit reached");
/// this limit is one lower, so that usvg's is never the one met: 1,023 levels of `<g>` between
/// the root and a path are refused here, 1,022 read (and 1,000 levels of `<g>`). usvg's
/// conversion runs on a thread of its own with a stack of [`STACK`] bytes, far above what this
/// depth takes (measured in release: at most ≈ 6 KB per reference followed, a marker's, and
/// ≈ 1.2 KB per plain level: ≈ 3 MB at the limit).
pub const MAX_NESTING: usize = 1024;

/// The stack of the thread the document is parsed and converted on (64 MiB: address space,
/// touched only as deep as the document goes), so that the depth [`MAX_NESTING`] allows fits
/// whatever thread calls [`read`] (a worker of a thread pool may have 2 MiB).
pub const STACK: usize = 64 << 20;

/// `f()` on a thread with a [`STACK`]-byte stack (in place if no thread can be started); a
/// panic is passed on.
fn on_own_stack<T: Send>(f: impl FnOnce() -> T + Send) -> T {
    let f = std::sync::Mutex::new(Some(f));
    let run = || (f.lock().expect("not poisoned").take().expect("run once"))();
    std::thread::scope(|s| {
        match std::thread::Builder::new()
            .name("grasp4 svg".into())
            .stack_size(STACK)
            .spawn_scoped(s, run)
        {
            Ok(h) => h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)),
            Err(_) => run(),
        }
    })
}

/// usvg's options: the defaults, but images are never loaded — not from a file the drawing
/// names (a drawing would make the reader open any file), not an SVG inside a `data:` URL
/// (usvg parses it as a document of its own, which no limit here would have seen). Each image
/// becomes a 1 × 1 pixel placeholder, so that usvg still places it and the reader counts it as
/// skipped.
fn usvg_options() -> usvg::Options<'static> {
    /// A 1 × 1 transparent PNG.
    const PIXEL: [u8; 67] = [
        0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44,
        0x52, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x06, 0x00, 0x00, 0x00, 0x1f,
        0x15, 0xc4, 0x89, 0x00, 0x00, 0x00, 0x0a, 0x49, 0x44, 0x41, 0x54, 0x78, 0x9c, 0x63, 0x00,
        0x01, 0x00, 0x00, 0x05, 0x00, 0x01, 0x0d, 0x0a, 0x2d, 0xb4, 0x00, 0x00, 0x00, 0x00, 0x49,
        0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82,
    ];
    let pixel = || Some(usvg::ImageKind::PNG(std::sync::Arc::new(PIXEL.to_vec())));
    usvg::Options {
        image_href_resolver: usvg::ImageHrefResolver {
            resolve_data: Box::new(move |_, _, _| pixel()),
            resolve_string: Box::new(move |_, _| pixel()),
        },
        ..usvg::Options::default()
    }
}

/// Where a byte scan of XML stopped counting: the deepest element level it saw (capped just
/// above [`MAX_NESTING`]) and the byte where that level first passed the limit.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct XmlDepth {
    depth: usize,
    over: Option<usize>,
}

/// The first `pat` in `b[from..end]`.
fn find(b: &[u8], from: usize, end: usize, pat: &[u8]) -> Option<usize> {
    b.get(from..end)?
        .windows(pat.len())
        .position(|w| w == pat)
        .map(|k| from + k)
}

/// Past the quoted value starting at `b[i]` (a `"` or `'`).
fn past_quote(b: &[u8], i: usize, end: usize) -> Option<usize> {
    let q = b[i];
    Some(i + 1 + b.get(i + 1..end)?.iter().position(|&c| c == q)? + 1)
}

/// The element levels of XML markup in `b[start..end]`, as roxmltree's parser reads it: a start
/// tag opens a level (unless it closes itself, `/>`), an end tag closes one; comments, CDATA
/// sections, processing instructions and quoted attribute values (which may hold `>`) open
/// none. A DOCTYPE's internal subset is skipped, the replacement texts of its entities noted in
/// `entities` (byte ranges). Where roxmltree would stop with an error (an unterminated
/// construct, `<!` that is none of these), the scan stops too: nothing after it is parsed. So
/// the scan counts at least the levels roxmltree's recursion reaches in the same text.
fn scan_xml(
    b: &[u8],
    start: usize,
    end: usize,
    mut entities: Option<&mut Vec<(usize, usize)>>,
) -> XmlDepth {
    let mut out = XmlDepth::default();
    let mut depth = 0usize;
    let mut i = start;
    while let Some(k) = b[i..end].iter().position(|&c| c == b'<') {
        let at = i + k;
        let rest = &b[at..end];
        let next = if rest.starts_with(b"<!--") {
            find(b, at + 4, end, b"-->").map(|j| j + 3)
        } else if rest.starts_with(b"<![CDATA[") {
            find(b, at + 9, end, b"]]>").map(|j| j + 3)
        } else if rest.starts_with(b"<?") {
            find(b, at + 2, end, b"?>").map(|j| j + 2)
        } else if rest.starts_with(b"<!DOCTYPE") {
            doctype(b, at + 9, end, entities.as_deref_mut())
        } else if rest.starts_with(b"<!") {
            None
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            find(b, at + 2, end, b">").map(|j| j + 1)
        } else {
            // A start tag: to its `>` outside quotes.
            let mut j = at + 1;
            let mut close = None;
            while j < end {
                match b[j] {
                    b'"' | b'\'' => match past_quote(b, j, end) {
                        Some(p) => j = p,
                        None => break,
                    },
                    b'>' => {
                        close = Some((j + 1, b[j - 1] == b'/'));
                        break;
                    }
                    _ => j += 1,
                }
            }
            if let Some((_, false)) = close {
                depth += 1;
                out.depth = out.depth.max(depth);
                if depth > MAX_NESTING {
                    out.over = Some(at);
                    return out;
                }
            }
            close.map(|(j, _)| j)
        };
        match next {
            Some(j) => i = j,
            None => break,
        }
    }
    out
}

/// Past a DOCTYPE whose `<!DOCTYPE` ends at `i` (`None` where roxmltree refuses it), noting the
/// quoted literals of its `<!ENTITY` declarations in `entities`. As roxmltree reads it: a name
/// and an external ID (quoted literals) up to `[` or `>`; in the internal subset, entity
/// declarations (to their `>` outside quotes), comments, processing instructions, `<!ELEMENT`,
/// `<!ATTLIST` and `<!NOTATION` (to their first `>`), then `]` and `>`.
fn doctype(
    b: &[u8],
    mut i: usize,
    end: usize,
    mut entities: Option<&mut Vec<(usize, usize)>>,
) -> Option<usize> {
    loop {
        match *b.get(i).filter(|_| i < end)? {
            b'"' | b'\'' => i = past_quote(b, i, end)?,
            b'>' => return Some(i + 1),
            b'[' => break,
            _ => i += 1,
        }
    }
    i += 1;
    loop {
        while i < end && b[i].is_ascii_whitespace() {
            i += 1;
        }
        let rest = b.get(i..end)?;
        if rest.starts_with(b"<!ENTITY") {
            i += 8;
            loop {
                match *b.get(i).filter(|_| i < end)? {
                    b'"' | b'\'' => {
                        let p = past_quote(b, i, end)?;
                        if let Some(e) = entities.as_deref_mut() {
                            e.push((i + 1, p - 1));
                        }
                        i = p;
                    }
                    b'>' => {
                        i += 1;
                        break;
                    }
                    _ => i += 1,
                }
            }
        } else if rest.starts_with(b"<!--") {
            i = find(b, i + 4, end, b"-->")? + 3;
        } else if rest.starts_with(b"<?") {
            i = find(b, i + 2, end, b"?>")? + 2;
        } else if rest.starts_with(b"]") {
            i += 1;
            while i < end && b[i].is_ascii_whitespace() {
                i += 1;
            }
            return (b.get(i) == Some(&b'>') && i < end).then_some(i + 1);
        } else if rest.starts_with(b"<!ELEMENT")
            || rest.starts_with(b"<!ATTLIST")
            || rest.starts_with(b"<!NOTATION")
        {
            i = find(b, i, end, b">")? + 1;
        } else {
            return None;
        }
    }
}

/// roxmltree expands entity references at most this many levels deep (its loop detector).
const XML_ENTITY_LEVELS: usize = 10;

/// The line (1-based) of byte `at`.
fn line_of(b: &[u8], at: usize) -> usize {
    1 + b[..at.min(b.len())].iter().filter(|&&c| c == b'\n').count()
}

/// Refuses a text whose elements nest more than [`MAX_NESTING`] deep, before roxmltree parses
/// it ([`scan_xml`]; its parser recurses once per level). An entity's replacement text is
/// parsed where the entity is referenced, up to [`XML_ENTITY_LEVELS`] references deep: the
/// document's depth plus that many times the deepest entity's is the bound then.
fn xml_depth(text: &str) -> Result<(), ImportError> {
    let b = text.as_bytes();
    let mut entities = Vec::new();
    let body = scan_xml(b, 0, b.len(), Some(&mut entities));
    let too_deep = |what, at: usize| ImportError::TooDeep {
        what,
        limit: MAX_NESTING,
        at: format!("line {}", line_of(b, at)),
    };
    if let Some(at) = body.over {
        return Err(too_deep("SVG elements nested inside one another", at));
    }
    for &(s, e) in &entities {
        let d = scan_xml(b, s, e, None);
        if body.depth + XML_ENTITY_LEVELS * d.depth > MAX_NESTING {
            return Err(too_deep(
                "SVG elements nested inside one another (with the DOCTYPE's entities expanded \
                 where they are referenced)",
                s,
            ));
        }
    }
    Ok(())
}

/// How an element reaches another in [`walk_document`].
#[derive(Debug, Clone, Copy, PartialEq)]
enum Link {
    /// A child element.
    Child,
    /// The target of a `<use>`.
    Use,
    /// A `url(#…)` or `href` reference.
    Ref,
}

/// The properties whose `url(#…)` usvg follows: the first five are inherited (an element's
/// own value, else its parent's), and followed where a shape, text or `<use>` draws with them.
const REFERENCING: [&str; 8] = [
    "fill",
    "stroke",
    "marker-start",
    "marker-mid",
    "marker-end",
    "clip-path",
    "mask",
    "filter",
];

/// How many of [`REFERENCING`] are inherited.
const INHERITED: usize = 5;

/// The elements whose `href` usvg follows to another element (an `<image>`'s is a file).
const HREF: [&str; 7] = [
    "use",
    "feImage",
    "pattern",
    "linearGradient",
    "radialGradient",
    "filter",
    "textPath",
];

/// The elements that draw with an inherited `fill`, `stroke` or marker (a `<use>` for its copy).
const CONSUMERS: [&str; 12] = [
    "path", "rect", "circle", "ellipse", "line", "polyline", "polygon", "text", "tspan",
    "textPath", "tref", "use",
];

/// The ids of every `url(#id)` in `v` (more candidates than svgtypes reads: extra ones name
/// no element or a real target; none is missed).
fn url_ids(v: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut rest = v;
    while let Some(k) = rest.find("url(") {
        rest = &rest[k + 4..];
        let r = rest.trim_start();
        let (r, quote) = match r.chars().next() {
            Some(q @ ('"' | '\'')) => (r[1..].trim_start(), Some(q)),
            _ => (r, None),
        };
        let Some(r) = r.strip_prefix('#') else {
            continue;
        };
        let upto = |stop: &dyn Fn(char) -> bool| r.find(stop).map_or(r, |e| &r[..e]);
        match quote {
            Some(q) => out.push(upto(&|c| c == q).trim_end()),
            None => {
                out.push(upto(&|c| c == ' ' || c == ')'));
                out.push(upto(&|c| c == ')').trim_end());
            }
        }
    }
    out.retain(|id| !id.is_empty());
    out
}

/// A roxmltree element as simplecss matches it (usvg's own adapter, so that a `<style>` rule
/// applies here to the elements it applies to in usvg).
struct XmlNode<'a, 'input>(usvg::roxmltree::Node<'a, 'input>);

impl simplecss::Element for XmlNode<'_, '_> {
    fn parent_element(&self) -> Option<Self> {
        self.0.parent_element().map(XmlNode)
    }
    fn prev_sibling_element(&self) -> Option<Self> {
        self.0.prev_sibling_element().map(XmlNode)
    }
    fn has_local_name(&self, name: &str) -> bool {
        self.0.tag_name().name() == name
    }
    fn attribute_matches(&self, name: &str, operator: simplecss::AttributeOperator) -> bool {
        self.0.attribute(name).is_some_and(|v| operator.matches(v))
    }
    fn pseudo_class_matches(&self, class: simplecss::PseudoClass) -> bool {
        matches!(class, simplecss::PseudoClass::FirstChild) && self.prev_sibling_element().is_none()
    }
}

/// The references each element makes ([`Link::Use`] or [`Link::Ref`] to each target), over
/// what usvg follows: the `href` of [`HREF`] elements; `url(#…)` in the [`REFERENCING`]
/// properties, from the element's attributes (no namespace or SVG's), its `style` and the
/// `<style>` sheets' rules that match it (simplecss, as usvg matches them); the inherited ones
/// (the first [`INHERITED`]) from the nearest ancestor that sets them, on the elements that draw
/// with them ([`CONSUMERS`]). A target id names the first and the last element with that id
/// (usvg resolves `<use>` to the first, other references to the last).
fn references<'a>(
    doc: &'a usvg::roxmltree::Document,
) -> HashMap<usvg::roxmltree::NodeId, Vec<(usvg::roxmltree::NodeId, Link)>> {
    use usvg::roxmltree::NodeId;
    let mut ids: HashMap<&str, (NodeId, NodeId)> = HashMap::new();
    for n in doc.descendants().filter(|n| n.is_element()) {
        if let Some(id) = n.attribute("id") {
            ids.entry(id).or_insert((n.id(), n.id())).1 = n.id();
        }
    }
    let mut sheet = simplecss::StyleSheet::new();
    for n in doc.descendants().filter(|n| n.has_tag_name("style")) {
        if matches!(n.attribute("type"), None | Some("text/css"))
            && let Some(t) = n.text()
        {
            sheet.parse_more(t);
        }
    }
    sheet
        .rules
        .retain(|r| r.declarations.iter().any(|d| d.value.contains("url(")));
    // The inherited properties' ids in force at each element (shared with the parent when the
    // element sets none of them).
    type Inherited<'t> = std::rc::Rc<[Vec<&'t str>; INHERITED]>;
    let mut inherited: HashMap<NodeId, Inherited> = HashMap::new();
    let mut out: HashMap<NodeId, Vec<(NodeId, Link)>> = HashMap::new();
    for n in doc.descendants().filter(|n| n.is_element()) {
        let mut own: [Option<Vec<&str>>; REFERENCING.len()] = Default::default();
        let mut set = |name: &str, value: &'a str| {
            let names: &[&str] = if name == "marker" {
                &["marker-start", "marker-mid", "marker-end"]
            } else {
                std::slice::from_ref(&name)
            };
            for name in names {
                if let Some(k) = REFERENCING.iter().position(|p| p == name) {
                    own[k].get_or_insert_with(Vec::new).extend(url_ids(value));
                }
            }
        };
        for a in n.attributes() {
            if matches!(a.namespace(), None | Some(SVG_NS)) && a.value().contains("url(") {
                if a.name() == "style" {
                    for d in simplecss::DeclarationTokenizer::from(a.value()) {
                        set(d.name, d.value);
                    }
                } else {
                    set(a.name(), a.value());
                }
            }
        }
        for r in &sheet.rules {
            if r.selector.matches(&XmlNode(n)) {
                for d in &r.declarations {
                    set(d.name, d.value);
                }
            }
        }
        let parent = n.parent().and_then(|p| inherited.get(&p.id()).cloned());
        let mine: Option<Inherited> = if own[..INHERITED].iter().any(Option::is_some) {
            let mut v: [Vec<&str>; INHERITED] = parent.as_deref().cloned().unwrap_or_default();
            for (k, o) in own[..INHERITED].iter_mut().enumerate() {
                if let Some(o) = o.take() {
                    v[k] = o;
                }
            }
            Some(std::rc::Rc::new(v))
        } else {
            parent
        };
        let mut targets: Vec<(&str, Link)> = Vec::new();
        if let Some(m) = &mine {
            if CONSUMERS.contains(&n.tag_name().name()) {
                targets.extend(m.iter().flatten().map(|&id| (id, Link::Ref)));
            }
            inherited.insert(n.id(), m.clone());
        }
        targets.extend(
            own[INHERITED..]
                .iter()
                .flatten()
                .flatten()
                .map(|&id| (id, Link::Ref)),
        );
        if HREF.contains(&n.tag_name().name())
            && let Some(href) = n
                .attribute(("http://www.w3.org/1999/xlink", "href"))
                .or_else(|| n.attribute("href"))
            && let Ok(iri) = svgtypes::IRI::from_str(href)
        {
            let link = if n.has_tag_name("use") {
                Link::Use
            } else {
                Link::Ref
            };
            targets.push((iri.0, link));
        }
        let mut edges = Vec::new();
        for (id, link) in targets {
            if let Some(&(first, last)) = ids.get(id) {
                edges.push((first, link));
                if last != first && link == Link::Ref {
                    edges.push((last, link));
                }
            }
        }
        if !edges.is_empty() {
            out.insert(n.id(), edges);
        }
    }
    out
}

/// What [`walk_document`] computes for an element: what usvg converts under it, and how deep.
#[derive(Debug, Clone, Copy, Default)]
struct Reach {
    /// Its pieces, with its children's and its `<use>` copies'.
    pieces: Pieces,
    /// The levels below it, children, `<use>` copies and references followed.
    depth: usize,
    /// The levels below it through children and `<use>` copies only.
    inner: usize,
}

/// The checks on the parsed document, before usvg converts it, in one walk over its elements
/// and the references between them ([`super::nesting::walk`]: iterative, each element once):
///
/// - **nesting**: at most [`MAX_NESTING`] levels from the root through children, `<use>`
///   targets and references ([`references`]), else [`ImportError::TooDeep`]; a reference that
///   comes back to where it started is [`ImportError::Cycle`] (usvg drops some, and recursed
///   or looped without end on others: a `feImage` of an element filtered by it, a pattern whose
///   content inherits a `fill` of that pattern, a gradient whose `href`s loop);
/// - **pieces**: at most [`MAX_POINTS`] pieces inside usvg, else
///   [`ImportError::TooManyPoints`] before usvg is asked to convert them. An element's pieces:
///   the cubics of its elliptical arcs (in `path` data, and the radii of `circle`, `ellipse`
///   and rounded `rect`) and one per other path segment or `polygon`/`polyline` point. Each
///   `<use>` counts its target again, recursively (usvg converts a used element once per use:
///   found while hardening, 1,000 uses of one circle took 14 s and 530 MB, and nested uses
///   multiply), so "billion laughs" documents are refused at once. Elements inside `defs` are
///   counted once more than they are drawn (an upper bound). A radius given with a unit is
///   counted as if in inches (96 px, the largest factor of the common units).
fn walk_document(doc: &usvg::roxmltree::Document) -> Result<(), ImportError> {
    use super::nesting::{Walk, cycle_names, walk};
    let refs = references(doc);
    let mut largest = 0.0f64;
    let mut arc_capped = false;
    let node = |id| doc.get_node(id).expect("a node of this document");
    let line = |id| doc.text_pos_at(node(id).range().start).row;
    let r = walk(
        doc.root().id(),
        |id| {
            let mut e: Vec<_> = node(id)
                .children()
                .filter(|c| c.is_element())
                .map(|c| (c.id(), Link::Child))
                .collect();
            if let Some(r) = refs.get(&id) {
                e.extend_from_slice(r);
            }
            e
        },
        |id, deps: &[(Link, &Reach)]| {
            let own = element_pieces(&node(id));
            largest = largest.max(2.0 * own.radius);
            arc_capped |= own.count.is_infinite();
            let mut total = Reach {
                pieces: own,
                ..Reach::default()
            };
            for &(link, d) in deps {
                let (depth, inner) = match link {
                    Link::Child => (1 + d.depth, 1 + d.inner),
                    Link::Use => (2 + d.depth, 2 + d.inner),
                    Link::Ref => (0, 0),
                };
                total.depth = total.depth.max(depth);
                total.inner = total.inner.max(inner);
                if link != Link::Ref {
                    let p = &mut total.pieces;
                    p.count += d.pieces.count;
                    p.work += d.pieces.work;
                    p.radius = p.radius.max(d.pieces.radius);
                }
            }
            // A reference is followed from the deepest element under this one.
            for &(link, d) in deps {
                if link == Link::Ref {
                    total.depth = total.depth.max(total.inner + 1 + d.depth);
                }
            }
            if total.depth > MAX_NESTING {
                return Err(ImportError::TooDeep {
                    what: "SVG elements nested inside one another and through `<use>`, `href` \
                           and `url(#…)` references",
                    limit: MAX_NESTING,
                    at: format!("line {}", line(id)),
                });
            }
            let p = total.pieces;
            let too_much_work = p.work.is_nan() || p.work > MAX_ARC_WORK;
            if p.count.is_nan() || p.count > MAX_POINTS as f64 || too_much_work {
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
            Ok(total)
        },
    );
    match r {
        Ok(_) => Ok(()),
        Err(Walk::Refused(e)) => Err(e),
        Err(Walk::Cycle(path)) => Err(ImportError::Cycle {
            what: "each element uses or references the next, by `<use>`, `href` or `url(#…)`",
            path: cycle_names(
                &path
                    .iter()
                    .map(|&n| match node(n).attribute("id") {
                        Some(id) => format!("#{id}"),
                        None => format!("<{}> (line {})", node(n).tag_name().name(), line(n)),
                    })
                    .collect::<Vec<_>>(),
            ),
            limit: MAX_NESTING,
        }),
    }
}

/// The pieces usvg makes of one element by itself (not its children) and its largest radius
/// ([`walk_document`]).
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

// ---------------------------------------------------------------------------------------------
// The drawing's size: from the root's `width`, `height`, `viewBox` and `preserveAspectRatio` to
// the map from user units to the reported unit (the module header says what is computed).

const SVG_NS: &str = "http://www.w3.org/2000/svg";

/// What a root `width` or `height` may be, for messages.
const LENGTHS: &str = "a number > 0 followed at once (no space) by mm, cm, Q, in, pt, pc or px, \
                       by nothing (CSS pixels), or by %, em or ex (which state no physical size)";

/// A root `width` or `height`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Extent {
    /// Absent, or a percentage (of a containing block a drawing does not have): no size of its
    /// own; it follows from the other one and the viewBox's aspect ratio.
    Auto,
    /// An absolute length in CSS pixels, and the physical unit it is written in with the CSS
    /// pixels in one of it (`None`: `px` or a bare number).
    Px(f64, Option<(Units, f64)>),
    /// In `em` or `ex`: a length usvg resolves with the root's font size (no physical unit).
    Font,
}

/// The root element's size attributes, read and checked.
#[derive(Debug, Clone, Copy, PartialEq)]
struct RootSize {
    width: Extent,
    height: Extent,
    /// `[min-x, min-y, width, height]`.
    view_box: Option<[f64; 4]>,
    /// Where the viewBox sits in the viewport along x and y (0, ½, 1 for min, mid, max);
    /// `None` for `none` (each axis scaled by itself).
    align: Option<[f64; 2]>,
    /// `slice` (cover the viewport) rather than `meet` (fit inside it).
    slice: bool,
}

/// An attribute of `n` as usvg reads it (no namespace, or the SVG namespace).
fn svg_attribute<'a>(n: &usvg::roxmltree::Node<'a, '_>, name: &str) -> Option<&'a str> {
    n.attributes()
        .find(|a| a.name() == name && matches!(a.namespace(), None | Some(SVG_NS)))
        .map(|a| a.value())
}

/// A number at the start of `v` (SVG's syntax: sign, digits, fraction, exponent) and the rest.
fn split_number(v: &str) -> Option<(f64, &str)> {
    let b = v.as_bytes();
    let digits = |mut i: usize| {
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        i
    };
    let mut i = usize::from(matches!(b.first(), Some(b'+' | b'-')));
    let int_end = digits(i);
    let mut any = int_end > i;
    i = int_end;
    if b.get(i) == Some(&b'.') {
        let frac_end = digits(i + 1);
        any |= frac_end > i + 1;
        i = frac_end;
    }
    if !any {
        return None;
    }
    if matches!(b.get(i), Some(b'e' | b'E')) {
        let j = i + 1 + usize::from(matches!(b.get(i + 1), Some(b'+' | b'-')));
        let exp_end = digits(j);
        // `1em` and `1ex` are units, not exponents.
        if exp_end > j {
            i = exp_end;
        }
    }
    Some((v[..i].parse().ok()?, &v[i..]))
}

/// Reads a root `width` or `height`.
fn extent(attribute: &'static str, value: Option<&str>) -> Result<Extent, ImportError> {
    let Some(value) = value else {
        return Ok(Extent::Auto);
    };
    let bad = |reason: String| ImportError::SvgSize {
        attribute,
        value: value.to_string(),
        reason,
    };
    let v = value.trim_matches([' ', '\t', '\n', '\r']);
    let Some((x, unit)) = split_number(v) else {
        return Err(bad(format!(
            "it is not a length; a {attribute} is {LENGTHS}"
        )));
    };
    let mm = (Units::Svg("millimeters"), 96.0 / 25.4);
    let physical = match unit {
        "" | "px" => None,
        "mm" => Some((1.0, mm)),
        // A quarter-millimetre: reported in millimetres.
        "Q" | "q" => Some((0.25, mm)),
        "cm" => Some((1.0, (Units::Svg("centimeters"), 96.0 / 2.54))),
        "in" => Some((1.0, (Units::Svg("inches"), 96.0))),
        "pt" => Some((1.0, (Units::Svg("points"), 96.0 / 72.0))),
        "pc" => Some((1.0, (Units::Svg("picas"), 16.0))),
        "%" | "em" | "ex" => None,
        _ => {
            return Err(bad(format!(
                "{unit:?} is not a unit this reader knows; a {attribute} is {LENGTHS}"
            )));
        }
    };
    if !x.is_finite() {
        return Err(bad("its number is not finite".to_string()));
    }
    if x <= 0.0 {
        return Err(bad(format!(
            "a {attribute} must be > 0 (SVG: a negative one is an error, zero disables \
             rendering)"
        )));
    }
    Ok(match unit {
        "%" => Extent::Auto,
        "em" | "ex" => Extent::Font,
        _ => {
            let px = physical.map_or(x, |(f, (_, px))| x * f * px);
            // usvg computes in single precision: a size it cannot hold is refused here.
            if !(px as f32).is_normal() {
                return Err(bad(format!(
                    "{px:e} CSS pixels is beyond single precision, in which usvg computes"
                )));
            }
            Extent::Px(px, physical.map(|(_, u)| u))
        }
    })
}

/// Reads and checks the root element's `width`, `height`, `viewBox` and `preserveAspectRatio`
/// ([`ImportError::SvgSize`] for any that cannot be read).
fn root_size(root: &usvg::roxmltree::Node) -> Result<RootSize, ImportError> {
    let bad = |attribute: &'static str, value: &str, reason: &str| ImportError::SvgSize {
        attribute,
        value: value.to_string(),
        reason: reason.to_string(),
    };
    let width = extent("width", svg_attribute(root, "width"))?;
    let height = extent("height", svg_attribute(root, "height"))?;
    let view_box = match svg_attribute(root, "viewBox") {
        None => None,
        Some(value) => {
            let numbers: Vec<_> = svgtypes::NumberListParser::from(value).collect();
            let reason = "a viewBox is four numbers, min-x min-y width height, with the width \
                          and the height > 0 (SVG: a negative one is an error, zero disables \
                          rendering)";
            let &[Ok(x), Ok(y), Ok(w), Ok(h)] = numbers.as_slice() else {
                return Err(bad("viewBox", value, reason));
            };
            if !([x, y, w, h].iter().all(|v| v.is_finite()) && w > 0.0 && h > 0.0) {
                return Err(bad("viewBox", value, reason));
            }
            if usvg::NonZeroRect::from_xywh(x as f32, y as f32, w as f32, h as f32).is_none() {
                return Err(bad(
                    "viewBox",
                    value,
                    "it is beyond single precision, in which usvg computes",
                ));
            }
            Some([x, y, w, h])
        }
    };
    let (align, slice) = match svg_attribute(root, "preserveAspectRatio") {
        None => (Some([0.5, 0.5]), false),
        Some(value) => {
            let reason = "a preserveAspectRatio is none or xMinYMin, xMidYMin, xMaxYMin, \
                          xMinYMid, xMidYMid, xMaxYMid, xMinYMax, xMidYMax or xMaxYMax, \
                          optionally followed by meet or slice";
            let mut words = value.split_ascii_whitespace().peekable();
            // `defer` applies to images only.
            if words.peek() == Some(&"defer") {
                words.next();
            }
            let frac = |s: &str| match s {
                "Min" => Some(0.0),
                "Mid" => Some(0.5),
                "Max" => Some(1.0),
                _ => None,
            };
            let align = match words.next() {
                Some("none") => None,
                Some(a)
                    if a.len() == 8
                        && a.is_char_boundary(4)
                        && a.starts_with('x')
                        && a[4..].starts_with('Y') =>
                {
                    match (frac(&a[1..4]), frac(&a[5..])) {
                        (Some(fx), Some(fy)) => Some([fx, fy]),
                        _ => return Err(bad("preserveAspectRatio", value, reason)),
                    }
                }
                _ => return Err(bad("preserveAspectRatio", value, reason)),
            };
            let slice = match words.next() {
                None | Some("meet") => false,
                Some("slice") => true,
                Some(_) => return Err(bad("preserveAspectRatio", value, reason)),
            };
            if words.next().is_some() {
                return Err(bad("preserveAspectRatio", value, reason));
            }
            (align, slice)
        }
    };
    Ok(RootSize {
        width,
        height,
        view_box,
        align,
        slice,
    })
}

/// The document's unit and the map from its user units (the root's coordinate system, inside
/// the viewBox) to that unit with y turned upwards. `font` is the width and height in CSS
/// pixels of a root `width` or `height` in `em` or `ex` (usvg resolves them); `fallback_height`
/// the height the y axis is turned about when the document sets none (usvg's canvas height).
fn user_map(size: &RootSize, font: [Option<f64>; 2], fallback_height: f64) -> (Units, Affine) {
    let resolve = |e: Extent, font: Option<f64>| match e {
        Extent::Px(px, _) => Some(px),
        Extent::Font => font,
        Extent::Auto => None,
    };
    let (w, h) = (resolve(size.width, font[0]), resolve(size.height, font[1]));
    let (units, px_per_unit) = [size.width, size.height]
        .into_iter()
        .find_map(|e| match e {
            Extent::Px(_, u) => u,
            _ => None,
        })
        .unwrap_or((Units::SvgPixels, 1.0));
    // The viewport's height and the map from user units to its pixels (y down): [sx, sy, tx, ty].
    let (viewport_height, [sx, sy, tx, ty]) = match size.view_box {
        // No viewBox: a user unit is a CSS pixel, the origin the viewport's top left corner.
        None => (h, [1.0, 1.0, 0.0, 0.0]),
        Some([vx, vy, vw, vh]) => {
            // A missing size follows from the other and the viewBox's aspect ratio (the
            // intrinsic size of the drawing as a replaced element: SVG 2 §8.2, CSS 2 §10.3.2);
            // with neither, the viewport is the viewBox itself, one user unit a CSS pixel.
            let (w, h) = match (w, h) {
                (Some(w), Some(h)) => (w, h),
                (Some(w), None) => (w, w * vh / vw),
                (None, Some(h)) => (h * vw / vh, h),
                (None, None) => (vw, vh),
            };
            let (sx, sy) = (w / vw, h / vh);
            let (sx, sy) = match size.align {
                None => (sx, sy),
                Some(_) if size.slice => (sx.max(sy), sx.max(sy)),
                Some(_) => (sx.min(sy), sx.min(sy)),
            };
            let [fx, fy] = size.align.unwrap_or([0.0, 0.0]);
            let tx = -vx * sx + fx * (w - vw * sx);
            let ty = -vy * sy + fy * (h - vh * sy);
            (Some(h), [sx, sy, tx, ty])
        }
    };
    let k = 1.0 / px_per_unit;
    let height = viewport_height.unwrap_or(fallback_height);
    (
        units,
        Affine([k * sx, 0.0, 0.0, -k * sy, k * tx, k * (height - ty)]),
    )
}

/// The root's viewBox as usvg reads it (`parse_viewbox`: what svgtypes parses, in single
/// precision, if not empty).
fn usvg_view_box(root: &usvg::roxmltree::Node) -> Option<usvg::NonZeroRect> {
    svg_attribute(root, "viewBox")
        .and_then(|v| v.parse::<svgtypes::ViewBox>().ok())
        .and_then(|v| usvg::NonZeroRect::from_xywh(v.x as f32, v.y as f32, v.w as f32, v.h as f32))
}

/// The transform usvg puts on the whole document, from the root's viewBox (as usvg reads it) to
/// its canvas of `canvas` pixels, exactly as usvg computes it (`ViewBox::to_transform`, single
/// precision): `[sx, sy, tx, ty]`.
fn usvg_root_transform(root: &usvg::roxmltree::Node, canvas: usvg::Size) -> [f32; 4] {
    let Some(vr) = usvg_view_box(root) else {
        // usvg's view box is then the canvas itself.
        return [1.0, 1.0, 0.0, 0.0];
    };
    let aspect: svgtypes::AspectRatio = svg_attribute(root, "preserveAspectRatio")
        .and_then(|v| v.parse().ok())
        .unwrap_or_default();
    let sx = canvas.width() / vr.width();
    let sy = canvas.height() / vr.height();
    let (sx, sy) = if aspect.align == svgtypes::Align::None {
        (sx, sy)
    } else {
        let s = if aspect.slice { sx.max(sy) } else { sx.min(sy) };
        (s, s)
    };
    let x = -vr.x() * sx;
    let y = -vr.y() * sy;
    let w = canvas.width() - vr.width() * sx;
    let h = canvas.height() - vr.height() * sy;
    use svgtypes::Align as A;
    let (tx, ty) = match aspect.align {
        A::None | A::XMinYMin => (x, y),
        A::XMidYMin => (x + w / 2.0, y),
        A::XMaxYMin => (x + w, y),
        A::XMinYMid => (x, y + h / 2.0),
        A::XMidYMid => (x + w / 2.0, y + h / 2.0),
        A::XMaxYMid => (x + w, y + h / 2.0),
        A::XMinYMax => (x, y + h),
        A::XMidYMax => (x + w / 2.0, y + h),
        A::XMaxYMax => (x + w, y + h),
    };
    [sx, sy, tx, ty]
}

/// The map from usvg's canvas (where its paths' `abs_transform` lands) to the document's unit,
/// y turned upwards: usvg's root transform undone, then [`user_map`]; and the unit.
fn canvas_map(
    root: &usvg::roxmltree::Node,
    size: &RootSize,
    canvas: usvg::Size,
) -> Result<(Units, Affine), ImportError> {
    // usvg's canvas is the root's own size when usvg did not fall back to the bounding box
    // (it does when a size is a percentage or missing and there is no viewBox): only then is
    // it the value of an `em` or `ex` size.
    let usvg_view_box = usvg_view_box(root).is_some();
    let percent = |a: &str| {
        svg_attribute(root, a)
            .and_then(|v| v.parse::<svgtypes::Length>().ok())
            .is_none_or(|l| l.unit == svgtypes::LengthUnit::Percent)
    };
    let canvas_is_size = usvg_view_box || !(percent("width") || percent("height"));
    let font = [
        (canvas_is_size && size.width == Extent::Font).then(|| f64::from(canvas.width())),
        (canvas_is_size && size.height == Extent::Font).then(|| f64::from(canvas.height())),
    ];
    let (units, user) = user_map(size, font, f64::from(canvas.height()));
    let [sx, sy, tx, ty] = usvg_root_transform(root, canvas).map(f64::from);
    let undo = Affine([1.0 / sx, 0.0, 0.0, 1.0 / sy, -tx / sx, -ty / sy]);
    let map = user.then_after(undo);
    let [a, _, _, d, e, f] = map.0;
    if !([a, d, e, f].iter().all(|v| v.is_finite()) && a != 0.0 && d != 0.0) {
        let (attribute, value) = ["viewBox", "width", "height"]
            .into_iter()
            .find_map(|a| svg_attribute(root, a).map(|v| (a, v)))
            .unwrap_or(("width", ""));
        return Err(ImportError::SvgSize {
            attribute,
            value: value.to_string(),
            reason: "the scale from user units to the drawing's unit is beyond single \
                     precision, in which usvg computes"
                .to_string(),
        });
    }
    Ok((units, map))
}

/// The ids of the nodes under `g`, in document order (iteratively: no recursion per level).
fn group_ids(g: &usvg::Group, out: &mut Vec<String>) {
    let mut stack: Vec<&Node> = g.children().iter().rev().collect();
    while let Some(n) = stack.pop() {
        if !n.id().is_empty() {
            out.push(n.id().to_string());
        }
        if let Node::Group(g) = n {
            stack.extend(g.children().iter().rev());
        }
    }
}

/// Collects the paths under `node` and counts what is skipped, in document order
/// (iteratively: no recursion per level).
fn visit(node: &Node, flip: Affine, c: &mut Collected) {
    let mut stack = vec![node];
    while let Some(node) = stack.pop() {
        visit_one(node, flip, c, &mut stack);
    }
}

/// One node of [`visit`]: a group's children pushed (last first), a path collected.
fn visit_one<'a>(node: &'a Node, flip: Affine, c: &mut Collected, stack: &mut Vec<&'a Node>) {
    match node {
        Node::Group(g) => stack.extend(g.children().iter().rev()),
        Node::Path(p) => {
            let t = p.abs_transform();
            let abs = Affine([
                f64::from(t.sx),
                f64::from(t.kx),
                f64::from(t.ky),
                f64::from(t.sy),
                f64::from(t.tx),
                f64::from(t.ty),
            ]);
            let map = flip.then_after(abs);
            // usvg's canvas coordinates are single precision: their rounding, carried to the
            // document's unit, is a floor of the gap tolerance too (the canvas may be larger
            // than the outline's coordinates: usvg centres a viewBox in a canvas of its own
            // size, which this reader undoes).
            let b = p.data().bounds();
            let canvas = [
                [b.left(), b.top()],
                [b.right(), b.top()],
                [b.left(), b.bottom()],
                [b.right(), b.bottom()],
            ]
            .into_iter()
            .map(|[x, y]| abs.apply([f64::from(x), f64::from(y)]))
            .fold(0.0f64, |m, q| m.max(q[0].abs()).max(q[1].abs()));
            let [a, b, c2, d, _, _] = flip.0;
            let gain = (a.abs() + b.abs()).max(c2.abs() + d.abs());
            c.gap_floor = c
                .gap_floor
                .max(16.0 * f64::from(f32::EPSILON) * gain * canvas);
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

#[cfg(test)]
mod tests {
    use super::*;

    fn doc(root_attributes: &str) -> String {
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" {root_attributes}>\
             <rect x=\"10\" y=\"10\" width=\"50\" height=\"20\"/></svg>"
        )
    }

    #[test]
    fn numbers_and_units_split_as_svg_writes_them() {
        assert_eq!(split_number("100mm"), Some((100.0, "mm")));
        assert_eq!(split_number("-1.5e2px"), Some((-150.0, "px")));
        assert_eq!(split_number(".5in"), Some((0.5, "in")));
        assert_eq!(split_number("2.em"), Some((2.0, "em")));
        // `e` followed by a unit letter is the unit, not an exponent.
        assert_eq!(split_number("1em"), Some((1.0, "em")));
        assert_eq!(split_number("1ex"), Some((1.0, "ex")));
        assert_eq!(split_number("1e"), Some((1.0, "e")));
        assert_eq!(split_number("12 mm"), Some((12.0, " mm")));
        assert_eq!(split_number("mm"), None);
        assert_eq!(split_number("."), None);
        assert_eq!(split_number("+"), None);
        assert_eq!(split_number(""), None);
    }

    #[test]
    fn root_lengths_in_each_unit_and_the_refused_ones() {
        let px = |v: &str| match extent("width", Some(v)).unwrap() {
            Extent::Px(px, u) => (px, u.map(|(u, _)| u.name())),
            e => panic!("{v}: {e:?}"),
        };
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b;
        let (p, u) = px("25.4mm");
        assert!(close(p, 96.0) && u == Some("millimeters"), "{p} {u:?}");
        let (p, u) = px("101.6Q");
        assert!(close(p, 96.0) && u == Some("millimeters"), "{p} {u:?}");
        let (p, u) = px("2.54cm");
        assert!(close(p, 96.0) && u == Some("centimeters"), "{p} {u:?}");
        assert_eq!(px("1in"), (96.0, Some("inches")));
        assert_eq!(px("72pt"), (96.0, Some("points")));
        assert_eq!(px("6pc"), (96.0, Some("picas")));
        assert_eq!(px("96px"), (96.0, None));
        assert_eq!(px(" 96 "), (96.0, None));
        assert_eq!(extent("width", None), Ok(Extent::Auto));
        assert_eq!(extent("width", Some("50%")), Ok(Extent::Auto));
        assert_eq!(extent("width", Some("3em")), Ok(Extent::Font));
        assert_eq!(extent("width", Some("3ex")), Ok(Extent::Font));
        for (bad, says) in [
            ("100furlong", "\"furlong\" is not a unit"),
            ("12 mm", "\" mm\" is not a unit"),
            ("100MM", "\"MM\" is not a unit"),
            ("mm", "not a length"),
            ("", "not a length"),
            ("-5mm", "must be > 0"),
            ("0", "must be > 0"),
            ("1e400mm", "not finite"),
            ("1e39in", "single precision"),
            ("1e-50mm", "single precision"),
        ] {
            let e = extent("height", Some(bad)).unwrap_err();
            let m = e.to_string();
            assert!(
                matches!(&e, ImportError::SvgSize { attribute: "height", value, .. } if value == bad)
                    && m.contains(says)
                    && m.contains(&format!("height={bad:?}")),
                "{bad}: {m}"
            );
            // The accepted units are named.
            if says.contains("unit") || says.contains("length") {
                assert!(m.contains("mm, cm, Q, in, pt, pc or px"), "{m}");
            }
        }
    }

    #[test]
    fn view_boxes_and_alignments_are_read_and_garbage_is_refused() {
        let size = |a: &str| {
            let text = doc(a);
            let d = usvg::roxmltree::Document::parse(&text).unwrap();
            root_size(&d.root_element())
        };
        let s = size("viewBox=\" -1,2 3e1\t40 \" preserveAspectRatio=\"defer xMaxYMin slice\"")
            .unwrap();
        assert_eq!(s.view_box, Some([-1.0, 2.0, 30.0, 40.0]));
        assert_eq!((s.align, s.slice), (Some([1.0, 0.0]), true));
        let s = size("preserveAspectRatio=\"none\"").unwrap();
        assert_eq!((s.view_box, s.align, s.slice), (None, None, false));
        let s = size("").unwrap();
        assert_eq!((s.align, s.slice), (Some([0.5, 0.5]), false));
        for bad in [
            "viewBox=\"0 0 100\"",
            "viewBox=\"0 0 100 50 7\"",
            "viewBox=\"0 0 !00 50\"",
            "viewBox=\"0 0 -100 50\"",
            "viewBox=\"0 0 100 0\"",
            "viewBox=\"\"",
            "viewBox=\"0 0 1e39 50\"",
            "preserveAspectRatio=\"xMidYMid stretch\"",
            "preserveAspectRatio=\"xmidymid\"",
            "preserveAspectRatio=\"xMidYMid meet meet\"",
            "preserveAspectRatio=\"\"",
            // Eight bytes, not eight ASCII letters: refused, not sliced inside a character.
            "preserveAspectRatio=\"x\u{e9}nYMid\"",
            "preserveAspectRatio=\"xMi\u{e9}Mid\"",
        ] {
            let e = size(bad).unwrap_err();
            assert!(matches!(e, ImportError::SvgSize { .. }), "{bad}: {e}");
        }
    }

    /// Every combination of root attributes, good and bad: never a panic. The ordinary ones
    /// (the first seven sizes, the first two viewBoxes, the first four alignments) read, with
    /// finite coordinates and the rect's 5 : 2 shape unless `preserveAspectRatio="none"`
    /// stretches it; garbage is refused with [`ImportError::SvgSize`]; absurd sizes (10³⁰
    /// user units) may also give no closed shape.
    #[test]
    fn every_combination_of_root_sizes_reads_or_is_refused() {
        let sizes = [
            None,
            Some("100mm"),
            Some("2in"),
            Some("300"),
            Some("50%"),
            Some("3em"),
            Some("7Q"),
            Some("1e30pc"),
            Some("1e-30mm"),
            Some("0"),
            Some("100furlong"),
        ];
        let boxes = [
            None,
            Some("0 0 100 50"),
            Some("-1e6 3 0.001 1e3"),
            Some("0 0 1e-30 1e30"),
            Some("0,0,0,0"),
            Some("x"),
        ];
        let aspects = [
            None,
            Some("xMaxYMin slice"),
            Some("none"),
            Some("xMinYMax meet"),
            Some("bogus"),
        ];
        let attr =
            |name: &str, v: Option<&str>| v.map_or(String::new(), |v| format!(" {name}=\"{v}\""));
        let ordinary = |i: usize, j: usize, k: usize, l: usize| i < 7 && j < 7 && k < 2 && l < 4;
        for (i, w) in sizes.into_iter().enumerate() {
            for (j, h) in sizes.into_iter().enumerate() {
                for (k, vb) in boxes.into_iter().enumerate() {
                    for (l, par) in aspects.into_iter().enumerate() {
                        let root = format!(
                            "{}{}{}{}",
                            attr("width", w),
                            attr("height", h),
                            attr("viewBox", vb),
                            attr("preserveAspectRatio", par)
                        );
                        match read(&doc(&root), &ImportOptions::default()) {
                            Ok(o) => {
                                let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
                                for p in &o.vertices {
                                    assert!(p[0].is_finite() && p[1].is_finite(), "{root}");
                                    for k in 0..2 {
                                        lo[k] = lo[k].min(p[k]);
                                        hi[k] = hi[k].max(p[k]);
                                    }
                                }
                                let ratio = (hi[0] - lo[0]) / (hi[1] - lo[1]);
                                if par != Some("none") {
                                    assert!((ratio - 2.5).abs() < 1e-4, "{root}: {ratio}");
                                }
                            }
                            Err(e) if ordinary(i, j, k, l) => panic!("{root}: {e}"),
                            Err(ImportError::SvgSize { .. } | ImportError::NoGeometry { .. }) => {}
                            Err(e) => panic!("{root}: {e}"),
                        }
                    }
                }
            }
        }
    }

    /// The transform undone is the one usvg applied: for every kind of root, the rect's
    /// `abs_transform` (its path is in its own coordinates, under the root alone) is
    /// `usvg_root_transform`, to the bit.
    #[test]
    fn the_root_transform_is_usvgs_own() {
        let roots = [
            "",
            "width=\"100\" height=\"50\"",
            "viewBox=\"0 0 100 50\"",
            "width=\"200mm\" viewBox=\"0 0 100 50\"",
            "height=\"50mm\" viewBox=\"0 0 100 50\"",
            "width=\"200mm\" height=\"50mm\" viewBox=\"-3 7 100 50\"",
            "width=\"200mm\" height=\"50mm\" viewBox=\"0 0 100 50\" preserveAspectRatio=\"none\"",
            "width=\"7in\" height=\"50mm\" viewBox=\"0.1 0 100.3 50\" preserveAspectRatio=\"xMaxYMax slice\"",
            "width=\"7in\" height=\"50mm\" viewBox=\"0 0 100 50\" preserveAspectRatio=\"xMinYMid\"",
            "width=\"30%\" height=\"2em\" viewBox=\"5 5 100 50\" preserveAspectRatio=\"xMidYMax meet\"",
            "width=\"100Q\" viewBox=\"0 0 100 50\"",
        ];
        for r in roots {
            let text = doc(r);
            let d = usvg::roxmltree::Document::parse(&text).unwrap();
            let tree = Tree::from_xmltree(&d, &usvg::Options::default()).unwrap();
            let mut paths = Vec::new();
            fn collect(g: &usvg::Group, out: &mut Vec<usvg::Transform>) {
                for n in g.children() {
                    match n {
                        Node::Group(g) => collect(g, out),
                        Node::Path(p) => out.push(p.abs_transform()),
                        _ => {}
                    }
                }
            }
            collect(tree.root(), &mut paths);
            let t = paths[0];
            assert_eq!(t.kx, 0.0, "{r}");
            assert_eq!(t.ky, 0.0, "{r}");
            assert_eq!(
                usvg_root_transform(&d.root_element(), tree.size()),
                [t.sx, t.sy, t.tx, t.ty],
                "{r}"
            );
        }
    }
}
