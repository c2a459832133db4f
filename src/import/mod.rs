//! Outlines from drawings: a DXF or SVG file's bytes in, a polygon ready for
//! [`Polygon::new`](crate::Polygon::new) out (feature `import`, on by default).
//!
//! A real drawing is not a vertex list: fillets and arcs, splines, holes, text and dimensions on
//! the same layer, outlines inside blocks, millimetres or inches. This module turns one into the
//! paper's object (a simple polygon, §III-C):
//!
//! 1. the reader ([`dxf::read`], [`svg::read`]) turns each entity into curves in drawing
//!    coordinates (blocks expanded, transforms applied) and counts what it skips;
//! 2. open pieces are joined end to end when their ends are within the *gap tolerance*
//!    ([`ImportOptions::gap`], default [`contour::DEFAULT_GAP_RELATIVE`] × the drawing's
//!    diagonal);
//! 3. each closed contour is flattened: every chord is within the *chord tolerance* (the
//!    sagitta, [`ImportOptions::tolerance`], default [`contour::DEFAULT_CHORD_RELATIVE`] × the
//!    contour's diagonal) of the curve; collinear joints are merged;
//! 4. the contours must be simple and must not cross or touch; the *parts* are the contours that
//!    no other contains, and a part's *holes* are the contours directly inside it. One part is
//!    chosen ([`ImportOptions::part`], needed when there are several). A contour inside a hole
//!    (an island) is counted in [`Outline::skipped`] as `contour inside a hole`, not offered
//!    as a part.
//!
//! Every default is relative to the drawing's size, never an absolute length, so the same part
//! drawn in millimetres or in inches gives the same polygon, scaled, and the same grasp quality.
//!
//! The library reads bytes and strings; opening files is the caller's business.
//!
//! # Example
//! ```
//! use grasp4::import::{ImportOptions, svg};
//! let drawing = r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="60">
//!   <rect x="10" y="10" width="80" height="40" rx="5"/>
//!   <circle cx="30" cy="30" r="8"/>
//! </svg>"#;
//! let outline = svg::read(drawing, &ImportOptions::default())?;
//! assert_eq!(outline.holes.len(), 1);
//! let plate = grasp4::Polygon::new(outline.vertices.clone())?;
//! assert!((plate.area() - (80.0 * 40.0 - (4.0 - std::f64::consts::PI) * 25.0)).abs() < 1.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod contour;
pub mod dxf;
mod nesting;
pub mod svg;

use std::collections::BTreeMap;
use std::fmt;

/// What to take from a drawing.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ImportOptions {
    /// Only entities on this layer (DXF, case-insensitive) or inside the element with this `id`
    /// (SVG). `None`: everything in model space / the whole document.
    pub layer: Option<String>,
    /// Which part (0 = the largest by area) when the drawing holds several disjoint parts.
    pub part: Option<usize>,
    /// The chord tolerance in drawing units (the largest distance between a curve and its
    /// chords). `None`: [`contour::DEFAULT_CHORD_RELATIVE`] × each contour's diagonal.
    pub tolerance: Option<f64>,
    /// The gap tolerance in drawing units (piece ends closer than this are joined). `None`:
    /// [`contour::DEFAULT_GAP_RELATIVE`] × the drawing's diagonal.
    pub gap: Option<f64>,
}

/// The unit of a drawing's coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Units {
    /// DXF `$INSUNITS` 0 or absent: no unit stated.
    Unitless,
    /// A DXF `$INSUNITS` unit (its name, e.g. `millimeters`, `inches`).
    Dxf(&'static str),
    /// An SVG whose root `width` and `height` state no physical unit (absent, bare numbers,
    /// `px`, `%`, `em`, `ex`): the coordinates are CSS pixels of its viewport, 96 per inch (one
    /// per user unit when it states no size at all). [`svg`] gives the rules.
    SvgPixels,
    /// The physical unit of an SVG's root `width`, else of its `height` (`millimeters`, for
    /// `mm` and `Q`; `centimeters`, `inches`, `points`, `picas`): one coordinate unit is one of
    /// it, along x and y. [`svg`] gives how the viewport and the viewBox set the scale.
    Svg(&'static str),
}

impl Units {
    /// The name written in outputs (`millimeters`, `inches`, `unitless`, `px`).
    ///
    /// `unitless` (a DXF without `$INSUNITS`) and `px` (an SVG without a physical size) say
    /// that the drawing states no physical unit; [`Units::is_physical`] tells which.
    pub fn name(&self) -> &'static str {
        match self {
            Units::Unitless => "unitless",
            Units::Dxf(n) | Units::Svg(n) => n,
            Units::SvgPixels => "px",
        }
    }
}

impl Units {
    /// Whether the drawing states a physical unit (not [`Units::Unitless`] or
    /// [`Units::SvgPixels`]).
    pub fn is_physical(&self) -> bool {
        matches!(self, Units::Dxf(_) | Units::Svg(_))
    }
}

impl fmt::Display for Units {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One disjoint part of a drawing: a contour that no other contains.
#[derive(Debug, Clone, PartialEq)]
pub struct PartSummary {
    /// Lower-left corner of its bounding box.
    pub min: [f64; 2],
    /// Upper-right corner of its bounding box.
    pub max: [f64; 2],
    /// Its area (holes not subtracted).
    pub area: f64,
    /// The number of holes in it.
    pub holes: usize,
    /// The number of vertices of its flattened outline.
    pub vertices: usize,
}

/// An outline read from a drawing.
#[derive(Debug, Clone, PartialEq)]
pub struct Outline {
    /// The outer contour of the chosen part, flattened: ready for
    /// [`Polygon::new`](crate::Polygon::new) (checked).
    pub vertices: Vec<[f64; 2]>,
    /// The holes of the chosen part, flattened (reported, not grasped).
    pub holes: Vec<Vec<[f64; 2]>>,
    /// The drawing's unit.
    pub units: Units,
    /// The index of the chosen part in [`Outline::parts`].
    pub part: usize,
    /// Every part of the drawing, largest first.
    pub parts: Vec<PartSummary>,
    /// Entities not used for any contour, by kind (`TEXT`, `DIMENSION`, `duplicate LINE`, …).
    pub skipped: BTreeMap<String, usize>,
    /// Entities that gave geometry.
    pub entities: usize,
    /// The chord tolerance used for the outer contour, in drawing units.
    pub tolerance: f64,
    /// Whether [`Outline::tolerance`] is the default (relative to the part's size).
    pub tolerance_relative: bool,
    /// The gap tolerance used to join pieces, in drawing units.
    pub gap_tolerance: f64,
    /// The layer read ([`ImportOptions::layer`]).
    pub layer: Option<String>,
}

/// The mass properties of a part with holes (a uniform plate): the outer contour minus the
/// holes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Area, holes subtracted.
    pub area: f64,
    /// Centre of mass.
    pub center: [f64; 2],
    /// Radius of gyration about the centre of mass, `√(J / A)`: the default λ of the paper's
    /// torque normalisation for this part.
    pub radius_of_gyration: f64,
}

impl Outline {
    /// The area, centre of mass and radius of gyration of the part with its holes removed.
    /// ([`Polygon::centroid`](crate::Polygon::centroid) of [`Outline::vertices`] alone would
    /// ignore the holes.)
    ///
    /// # Errors
    /// A contour is not a valid polygon (cannot happen for an outline this module returned).
    pub fn mass_properties(
        &self,
    ) -> Result<MassProperties, crate::geometry::polygon::PolygonError> {
        let outer = crate::Polygon::new(self.vertices.clone())?;
        let holes = self
            .holes
            .iter()
            .map(|h| crate::Polygon::new(h.clone()))
            .collect::<Result<Vec<_>, _>>()?;
        let parts = std::iter::once((1.0, &outer)).chain(holes.iter().map(|h| (-1.0, h)));
        // Every centroid in the outer contour's local frame (a hole's own frame differs from it
        // by the difference of the two origins, exact far from the origin), so that a part
        // drawn far from the origin is not summed in rounded absolute coordinates.
        let o = outer.origin();
        let local = |p: &crate::Polygon| {
            let (c, q) = (p.local_centroid(), p.origin());
            [c[0] + (q[0] - o[0]), c[1] + (q[1] - o[1])]
        };
        let (mut a, mut mx, mut my) = (0.0, 0.0, 0.0);
        for (sign, p) in parts.clone() {
            let c = local(p);
            a += sign * p.area();
            mx += sign * p.area() * c[0];
            my += sign * p.area() * c[1];
        }
        let c = [mx / a, my / a];
        // Parallel-axis theorem: J about c of each contour, signed.
        let mut j = 0.0;
        for (sign, p) in parts {
            let pc = local(p);
            let d = [pc[0] - c[0], pc[1] - c[1]];
            let rg = p.radius_of_gyration();
            j += sign * p.area() * (rg * rg + d[0] * d[0] + d[1] * d[1]);
        }
        Ok(MassProperties {
            area: a,
            center: [c[0] + o[0], c[1] + o[1]],
            radius_of_gyration: (j / a).max(0.0).sqrt(),
        })
    }
}

/// Why a drawing gives no outline.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub enum ImportError {
    /// The DXF or SVG reader could not read the bytes.
    Parse {
        /// `DXF` or `SVG`.
        format: &'static str,
        /// The reader's message.
        message: String,
    },
    /// A binary DXF (or DXB): only ASCII DXF is read (every CAD package can save one).
    BinaryDxf,
    /// No entity on the requested layer (or no element with that id).
    EmptyLayer {
        /// The layer asked for.
        layer: String,
        /// The layers that do hold entities.
        layers: Vec<String>,
    },
    /// A block that an INSERT names does not exist, or inserts itself.
    Block {
        /// The block's name.
        name: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// The drawing nests deeper than the reader follows: SVG elements inside elements, with
    /// the `<use>`, `href` and `url(#…)` references followed ([`svg::MAX_NESTING`]); DXF
    /// blocks inserting blocks ([`dxf::MAX_BLOCK_DEPTH`]). Refused before the parsers that
    /// recurse once per level (the XML parser, usvg) see it: 10⁵ levels overflowed the stack.
    TooDeep {
        /// What nests, for the message.
        what: &'static str,
        /// The limit (levels).
        limit: usize,
        /// Where (`line 3`, `block "A"`).
        at: String,
    },
    /// A circular reference: a DXF block that inserts itself, an SVG element that uses or
    /// references itself, directly or through others (SVG calls it an error; usvg either drops
    /// the reference or recursed without end). It would nest past any limit.
    Cycle {
        /// How each node refers to the next, for the message.
        what: &'static str,
        /// The blocks or elements of the cycle (the first ones of a long one), each referring
        /// to the next and the last to the first (repeated at the end).
        path: Vec<String>,
        /// The nesting limit it would pass.
        limit: usize,
    },
    /// DXF INSERTs (nested blocks, arrays) would expand to more than `limit` entities
    /// ([`dxf::MAX_EXPANDED`]): counted before anything is expanded.
    TooManyCopies {
        /// The limit.
        limit: usize,
        /// The entities the INSERTs would expand to.
        copies: f64,
        /// The block whose expansion passes the limit (`block "A"`, or `the model space`).
        at: String,
    },
    /// Nothing drawable: no curve at all (everything was skipped).
    NoGeometry {
        /// What was skipped, by kind.
        skipped: BTreeMap<String, usize>,
    },
    /// A chain of pieces ends without meeting another piece.
    OpenContour {
        /// The loose end.
        at: [f64; 2],
        /// The nearest other loose or joined end, if any.
        nearest: Option<[f64; 2]>,
        /// The distance to it (the size of the gap).
        gap: Option<f64>,
        /// The gap tolerance in force.
        gap_tolerance: f64,
        /// The kind of entity that ends there.
        kind: &'static str,
    },
    /// More than two piece ends meet at one point (a branch, a T-junction, a construction line
    /// sharing an end point with the outline).
    Branch {
        /// Where.
        at: [f64; 2],
        /// How many ends meet there.
        count: usize,
    },
    /// A closed contour is not a simple polygon (it crosses itself).
    BadContour {
        /// Its bounding box.
        bbox: [[f64; 2]; 2],
        /// Why, from [`Polygon::new`](crate::Polygon::new).
        reason: String,
    },
    /// Two contours cross or touch.
    Crossing {
        /// A point where they meet.
        at: [f64; 2],
        /// The bounding box of one.
        a: [[f64; 2]; 2],
        /// The bounding box of the other.
        b: [[f64; 2]; 2],
    },
    /// Several disjoint parts and no [`ImportOptions::part`].
    SeveralParts {
        /// The parts, largest first.
        parts: Vec<PartSummary>,
    },
    /// [`ImportOptions::part`] is not below the number of parts.
    PartOutOfRange {
        /// The part asked for.
        part: usize,
        /// The parts there are.
        parts: Vec<PartSummary>,
    },
    /// The root `<svg>`'s `width`, `height`, `viewBox` or `preserveAspectRatio` cannot be read
    /// (an unknown unit such as `100furlong`, a space inside `12 mm`, a size that is not > 0,
    /// a viewBox that is not four numbers): the drawing's size, and so the scale of every
    /// coordinate, would be a guess. usvg ignores such a value (it takes `100%`, or no
    /// viewBox); this reader refuses it.
    SvgSize {
        /// The attribute (`width`, `height`, `viewBox`, `preserveAspectRatio`).
        attribute: &'static str,
        /// Its value, as written.
        value: String,
        /// What is wrong and what is accepted.
        reason: String,
    },
    /// The chord tolerance is not a finite number > 0.
    InvalidTolerance(f64),
    /// The gap tolerance is not a finite number ≥ 0.
    InvalidGap(f64),
    /// Flattening would give more than `limit` points ([`contour::MAX_POINTS`], all contours
    /// together; or, for an SVG, its elliptical arcs would become more than that many cubic
    /// pieces in usvg): a chord tolerance far below the size of the curves, or a curve of
    /// absurd size. Refused, never truncated.
    TooManyPoints {
        /// The limit.
        limit: usize,
        /// The chord tolerance in force (drawing units); `None` for an SVG's arcs (usvg's own
        /// conversion to cubics).
        tolerance: Option<f64>,
        /// The size (bounding-box diagonal) of the contour or curve that hit the limit.
        size: f64,
    },
}

fn fmt_parts(f: &mut fmt::Formatter<'_>, parts: &[PartSummary]) -> fmt::Result {
    for (i, p) in parts.iter().enumerate() {
        write!(
            f,
            "\n  part {i}: x {} to {}, y {} to {}, area {}, {} hole{}",
            g(p.min[0]),
            g(p.max[0]),
            g(p.min[1]),
            g(p.max[1]),
            g(p.area),
            p.holes,
            if p.holes == 1 { "" } else { "s" }
        )?;
    }
    Ok(())
}

/// A number for a message: 6 significant digits.
fn g(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let mag = x.abs().log10().floor() as i32;
    if (-4..6).contains(&mag) {
        let d = (5 - mag).max(0) as usize;
        let s = format!("{x:.d$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{x:.5e}")
    }
}

fn pt(p: [f64; 2]) -> String {
    format!("({}, {})", g(p[0]), g(p[1]))
}

fn bx(b: &[[f64; 2]; 2]) -> String {
    format!(
        "x {} to {}, y {} to {}",
        g(b[0][0]),
        g(b[1][0]),
        g(b[0][1]),
        g(b[1][1])
    )
}

impl fmt::Display for ImportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ImportError::Parse { format, message } => {
                write!(f, "cannot read the {format}: {message}")
            }
            ImportError::BinaryDxf => f.write_str(
                "this is a binary DXF, which is not read: save the drawing as an ASCII DXF (the \
                 usual `DXF` choice of any CAD package) and try again",
            ),
            ImportError::EmptyLayer { layer, layers } => {
                write!(f, "layer {layer:?} is empty or missing")?;
                if layers.is_empty() {
                    Ok(())
                } else {
                    write!(f, "; layers with entities: {}", layers.join(", "))
                }
            }
            ImportError::Block { name, reason } => write!(f, "block {name:?}: {reason}"),
            ImportError::TooDeep { what, limit, at } => write!(
                f,
                "{what} more than {limit} levels deep (the limit), at {at}: refused before \
                 parsing it (no real drawing nests so deep; the parsers recurse once per level)"
            ),
            ImportError::Cycle { what, path, limit } => write!(
                f,
                "circular reference: {} ({what}): it would nest without end, past the limit \
                 of {limit} levels",
                path.join(" → ")
            ),
            ImportError::TooManyCopies { limit, copies, at } => write!(
                f,
                "{at} would expand to {} entities through nested INSERTs and arrays, more than \
                 {limit} (the limit)",
                g(*copies)
            ),
            ImportError::NoGeometry { skipped } => {
                f.write_str("no closed shape: the drawing has no line, arc or curve to take")?;
                if !skipped.is_empty() {
                    write!(f, " (skipped: {})", skipped_note(skipped))?;
                }
                Ok(())
            }
            ImportError::OpenContour {
                at,
                nearest,
                gap,
                gap_tolerance,
                kind,
            } => {
                write!(
                    f,
                    "open contour: a {kind} ends at {} and joins nothing",
                    pt(*at)
                )?;
                if let (Some(q), Some(d)) = (nearest, gap) {
                    write!(
                        f,
                        "; the nearest other end is at {}, a gap of {} (the gap tolerance is {}; \
                         close the gap in the drawing or give a larger `gap`)",
                        pt(*q),
                        g(*d),
                        g(*gap_tolerance)
                    )?;
                }
                Ok(())
            }
            ImportError::Branch { at, count } => write!(
                f,
                "{count} piece ends meet at {}: the contour branches there (a construction line \
                 or a T-junction?); an outline needs exactly two ends at every joint",
                pt(*at)
            ),
            ImportError::BadContour { bbox, reason } => {
                write!(f, "the contour in {} is not simple: {reason}", bx(bbox))
            }
            ImportError::Crossing { at, a, b } => write!(
                f,
                "crossing contours: the contour in {} and the contour in {} meet at {}",
                bx(a),
                bx(b),
                pt(*at)
            ),
            ImportError::SeveralParts { parts } => {
                write!(
                    f,
                    "the drawing holds {} disjoint parts; choose one with `part` (0 = the largest):",
                    parts.len()
                )?;
                fmt_parts(f, parts)
            }
            ImportError::PartOutOfRange { part, parts } => {
                write!(
                    f,
                    "part {part} does not exist: the drawing holds {} part{}:",
                    parts.len(),
                    if parts.len() == 1 { "" } else { "s" }
                )?;
                fmt_parts(f, parts)
            }
            ImportError::SvgSize {
                attribute,
                value,
                reason,
            } => write!(
                f,
                "the root <svg> has {attribute}={value:?}, which gives no size: {reason}"
            ),
            ImportError::InvalidTolerance(t) => {
                write!(f, "tolerance must be a finite number > 0, got {t}")
            }
            ImportError::InvalidGap(t) => {
                write!(f, "gap must be a finite number >= 0, got {t}")
            }
            ImportError::TooManyPoints {
                limit,
                tolerance,
                size,
            } => {
                write!(
                    f,
                    "the drawing would flatten to more than {limit} points (the limit): a curve \
                     of size {}",
                    g(*size)
                )?;
                match tolerance {
                    None => f.write_str(
                        " in its elliptical arcs, path segments and `<use>` copies, counted \
                         before usvg converts them (an arc of absurd radius, or uses nested \
                         many times?)",
                    ),
                    Some(t) => write!(
                        f,
                        " with a chord tolerance of {}; give a larger `tolerance` or fix the \
                         drawing's scale",
                        g(*t)
                    ),
                }
            }
        }
    }
}

impl std::error::Error for ImportError {}

/// `3 TEXT, 1 DIMENSION`: the skipped entities as a note.
pub fn skipped_note(skipped: &BTreeMap<String, usize>) -> String {
    skipped
        .iter()
        .map(|(k, n)| format!("{n} {k}"))
        .collect::<Vec<_>>()
        .join(", ")
}
