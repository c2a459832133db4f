//! A picture of a part by itself: its outline, its holes, the centre of mass and any number of
//! frictionless contacts with their forces along the inward normals — what `grasp4 plot` draws
//! for a drawing, or for the four fingers `grasp4 synth` placed.

use super::*;

/// Width of the part picture's viewBox (pixels).
pub const PART_WIDTH: f64 = 720.0;
/// Height of the part picture's viewBox (pixels).
pub const PART_HEIGHT: f64 = 560.0;

const BOX_LEFT: f64 = 20.0;
const BOX_RIGHT: f64 = PART_WIDTH - 20.0;
const BOX_TOP: f64 = 84.0;
const BOX_BOTTOM: f64 = PART_HEIGHT - 20.0;

/// One contact of a [`PartPlot`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartContact {
    /// The contact point.
    pub point: [f64; 2],
    /// The unit inward normal: the finger's force direction.
    pub normal: [f64; 2],
}

/// What [`render_part`] draws.
#[derive(Debug, Clone, Copy)]
pub struct PartPlot<'a> {
    /// The title (escaped).
    pub title: &'a str,
    /// A second line under the title (the units and tolerances of an imported outline, the
    /// quality of a grasp); escaped.
    pub caption: &'a str,
    /// The part's outer contour.
    pub polygon: &'a Polygon,
    /// Its holes (closed polylines), drawn and not grasped.
    pub holes: &'a [Vec<[f64; 2]>],
    /// The centre of mass to mark, if any.
    pub center: Option<[f64; 2]>,
    /// The contacts, numbered f1, f2, … in this order.
    pub contacts: &'a [PartContact],
}

/// Renders a part picture: a standalone SVG (720 × 560 viewBox), the same bytes for the same
/// input. Elements carry stable ids: `object`, `hole-K`, `center`, `contact-K`, `force-K`.
///
/// # Example
/// ```
/// use grasp4::Polygon;
/// use grasp4::plot::{PartContact, PartPlot, render_part};
/// let square = Polygon::new(vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]).unwrap();
/// let hole = vec![vec![[0.5, 0.5], [1.5, 0.5], [1.0, 1.5]]];
/// let contacts = [PartContact { point: [1.0, 0.0], normal: [0.0, 1.0] }];
/// let svg = render_part(&PartPlot {
///     title: "plate",
///     caption: "one finger",
///     polygon: &square,
///     holes: &hole,
///     center: Some(square.centroid()),
///     contacts: &contacts,
/// });
/// assert!(svg.contains("id=\"hole-0\"") && svg.contains("id=\"force-1\""));
/// ```
#[must_use]
pub fn render_part(p: &PartPlot) -> String {
    let mut s = Svg::default();
    s.raw(&format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
         <svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
         viewBox=\"0 0 {w} {h}\" font-family=\"{FONT}\" font-size=\"13\">\n",
        w = PART_WIDTH,
        h = PART_HEIGHT
    ));
    s.raw(&format!("<title>{}</title>\n", esc(p.title)));
    s.raw(&format!(
        "<rect x=\"0\" y=\"0\" width=\"{PART_WIDTH}\" height=\"{PART_HEIGHT}\" fill=\"#ffffff\"/>\n"
    ));
    s.text(
        PART_WIDTH / 2.0,
        30.0,
        "id=\"title\" text-anchor=\"middle\" font-size=\"18\" font-weight=\"bold\"",
        p.title,
    );
    s.text(
        PART_WIDTH / 2.0,
        54.0,
        "id=\"caption\" text-anchor=\"middle\" font-size=\"13\" fill=\"#333333\"",
        p.caption,
    );
    // Fit the outline (holes are inside it) with room for the arrows.
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for v in p.polygon.vertices() {
        for k in 0..2 {
            lo[k] = lo[k].min(v[k]);
            hi[k] = hi[k].max(v[k]);
        }
    }
    let margin = ARROW_LEN + 24.0;
    let (bw, bh) = (
        BOX_RIGHT - BOX_LEFT - 2.0 * margin,
        BOX_BOTTOM - BOX_TOP - 2.0 * margin,
    );
    let (w, h) = ((hi[0] - lo[0]).max(1e-300), (hi[1] - lo[1]).max(1e-300));
    let scale = round6((bw / w).min(bh / h));
    let tr = ObjectTransform {
        scale,
        ox: round6(0.5 * (BOX_LEFT + BOX_RIGHT) - scale * 0.5 * (lo[0] + hi[0])),
        oy: round6(0.5 * (BOX_TOP + BOX_BOTTOM) + scale * 0.5 * (lo[1] + hi[1])),
    };
    let _ = writeln!(
        s.out,
        "<g id=\"part-panel\" data-scale=\"{}\" data-ox=\"{}\" data-oy=\"{}\">",
        num(tr.scale, 6),
        num(tr.ox, 6),
        num(tr.oy, 6)
    );
    let points = |v: &[[f64; 2]]| {
        let mut pts = String::new();
        for (k, q) in v.iter().enumerate() {
            let q = tr.map(*q);
            let _ = write!(
                pts,
                "{}{},{}",
                if k == 0 { "" } else { " " },
                px(q[0]),
                px(q[1])
            );
        }
        pts
    };
    let _ = writeln!(
        s.out,
        "<polygon id=\"object\" points=\"{}\" fill=\"#e2e2e2\" stroke=\"#333333\" \
         stroke-width=\"1.5\" stroke-linejoin=\"round\"/>",
        points(p.polygon.vertices())
    );
    for (k, h) in p.holes.iter().enumerate() {
        let _ = writeln!(
            s.out,
            "<polygon id=\"hole-{k}\" points=\"{}\" fill=\"#ffffff\" stroke=\"#333333\" \
             stroke-width=\"1.2\" stroke-linejoin=\"round\"/>",
            points(h)
        );
    }
    if let Some(c) = p.center {
        let q = tr.map(c);
        let _ = writeln!(
            s.out,
            "<g id=\"center\"><circle cx=\"{x}\" cy=\"{y}\" r=\"4\" fill=\"#ffffff\" \
             stroke=\"#111111\" stroke-width=\"1.5\"/><line x1=\"{x0}\" y1=\"{y}\" x2=\"{x1}\" \
             y2=\"{y}\" stroke=\"#111111\" stroke-width=\"1\"/><line x1=\"{x}\" y1=\"{y0}\" \
             x2=\"{x}\" y2=\"{y1}\" stroke=\"#111111\" stroke-width=\"1\"/></g>",
            x = px(q[0]),
            y = px(q[1]),
            x0 = px(q[0] - 7.0),
            x1 = px(q[0] + 7.0),
            y0 = px(q[1] - 7.0),
            y1 = px(q[1] + 7.0),
        );
    }
    for (k, c) in p.contacts.iter().enumerate() {
        let q = tr.map(c.point);
        // The normal in pixels (y down), pointing into the part.
        let n = [c.normal[0], -c.normal[1]];
        let tail = [q[0] - ARROW_LEN * n[0], q[1] - ARROW_LEN * n[1]];
        s.arrow(tail, q, "#1f5fbf", 2.5, &format!("id=\"force-{}\"", k + 1));
        let _ = writeln!(
            s.out,
            "<circle id=\"contact-{}\" cx=\"{}\" cy=\"{}\" r=\"{DOT_R}\" fill=\"#1f5fbf\" \
             stroke=\"#ffffff\" stroke-width=\"1\"/>",
            k + 1,
            px(q[0]),
            px(q[1])
        );
        let label = [tail[0] - 12.0 * n[0], tail[1] - 12.0 * n[1] + 4.0];
        s.text(
            label[0],
            label[1],
            "text-anchor=\"middle\" font-size=\"13\" font-weight=\"bold\" fill=\"#1f5fbf\"",
            &format!("f{}", k + 1),
        );
    }
    s.raw("</g>\n</svg>\n");
    s.out
}
