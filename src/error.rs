//! The library's error type: what is wrong and where (the input field, as a path such as
//! `fingers[1].edge`, indices 0-based like the library's arrays). The command line adds the
//! file name, the line and column of the value, and numbers fingers from 1 as its records do.
//!
//! "No force-closure position" is *not* an error: it is a [`crate::method::solver::Solution`] with
//! `force_closure == false`.

use crate::math::EPS_ON_BOUNDARY;

/// An invalid problem, with the field it concerns: read with [`Error::field`] and
/// [`Error::kind`] (the fields are private, so that the error can grow without breaking its
/// users, as ripgrep's and hyperfine's library errors do).
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct Error {
    field: String,
    kind: ErrorKind,
}

impl Error {
    /// The input field, as a path in the library's terms (indices 0-based): `vertices`,
    /// `fingers[2].at`, `fourth.margin`.
    pub fn field(&self) -> &str {
        &self.field
    }

    /// What is wrong with it.
    pub fn kind(&self) -> &ErrorKind {
        &self.kind
    }

    /// The same error under another field name (a caller reporting it in its own terms).
    pub fn with_field(self, field: impl Into<String>) -> Error {
        Error {
            field: field.into(),
            ..self
        }
    }

    /// An error of `kind` at `field`.
    pub fn new(field: impl Into<String>, kind: ErrorKind) -> Self {
        Error {
            field: field.into(),
            kind,
        }
    }

    /// `x` if it is finite, else a [`ErrorKind::NonFinite`] error at `field`.
    ///
    /// # Errors
    /// `x` is NaN or infinite.
    pub fn finite(field: &str, x: f64) -> Result<f64, Error> {
        if x.is_finite() {
            Ok(x)
        } else {
            Err(Error::new(field, ErrorKind::NonFinite(x)))
        }
    }

    /// The torques τ = ((p − c) × n) / λ overflow: λ is too small for the object.
    pub fn torque_overflow(lambda: f64) -> Error {
        Error::new(
            "lambda",
            ErrorKind::Invalid(format!(
                "the torques (p - c) x n / lambda overflow: lambda = {lambda:e} is too small for \
                 this object (or the coordinates are too large)"
            )),
        )
    }
}

/// What is wrong.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub enum ErrorKind {
    /// The polygon is not a valid simple polygon.
    Polygon(PolygonError),
    /// A `point` contact is not on the boundary (or not on the given edge).
    Locate(LocateError),
    /// Not exactly three fixed fingers.
    FingerCount(usize),
    /// An edge index beyond the polygon.
    EdgeOutOfRange {
        /// The index given.
        edge: usize,
        /// Number of edges.
        edges: usize,
    },
    /// `at` outside [0, 1].
    AtOutOfRange(f64),
    /// NaN or ±∞.
    NonFinite(f64),
    /// A value that must be > 0.
    NotPositive(f64),
    /// A value that must be ≥ 0.
    Negative(f64),
    /// The security margin leaves nothing of the edge.
    MarginTooLarge {
        /// The margin.
        margin: f64,
        /// The edge.
        edge: usize,
        /// Its length.
        length: f64,
    },
    /// `[min, max]` with `min > max`.
    Reversed {
        /// First value.
        min: f64,
        /// Second value.
        max: f64,
    },
    /// Anything else, described.
    Invalid(String),
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.field, self.kind)
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.kind)
    }
}

impl std::fmt::Display for ErrorKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ErrorKind::Polygon(e) => e.fmt(f),
            ErrorKind::Locate(e) => e.fmt(f),
            ErrorKind::FingerCount(n) => write!(f, "expected exactly 3 fingers, found {n}"),
            ErrorKind::EdgeOutOfRange { edge, edges } => write!(
                f,
                "edge {edge} does not exist (the polygon has {edges} edges, numbered 0 to {})",
                edges.saturating_sub(1)
            ),
            ErrorKind::AtOutOfRange(x) => write!(f, "expected a fraction in [0, 1], got {x}"),
            ErrorKind::NonFinite(x) => write!(f, "expected a finite number, got {x}"),
            ErrorKind::NotPositive(x) => write!(f, "expected a number > 0, got {x}"),
            ErrorKind::Negative(x) => write!(f, "expected a number >= 0, got {x}"),
            ErrorKind::MarginTooLarge {
                margin,
                edge,
                length,
            } => write!(
                f,
                "margin {margin} leaves nothing of edge {edge} (length {length}): every point of it \
                 is closer than that to a corner along the boundary"
            ),
            ErrorKind::Reversed { min, max } => {
                write!(f, "reversed range [{min}, {max}]: expected min <= max")
            }
            ErrorKind::Invalid(s) => f.write_str(s),
        }
    }
}

impl std::error::Error for ErrorKind {}

impl From<PolygonError> for ErrorKind {
    fn from(e: PolygonError) -> Self {
        ErrorKind::Polygon(e)
    }
}

impl From<LocateError> for ErrorKind {
    fn from(e: LocateError) -> Self {
        ErrorKind::Locate(e)
    }
}

// The geometry's own errors, defined here (and re-exported by `geometry::polygon`) so that
// the import graph has no cycle: the geometry uses the library's `Error`, not the reverse.

/// Why a vertex list is not a valid simple polygon.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub enum PolygonError {
    /// Fewer than three vertices were given.
    TooFewVertices {
        /// The number of vertices given.
        found: usize,
    },
    /// A coordinate is NaN or infinite.
    NonFinite {
        /// Index of the offending vertex.
        vertex: usize,
    },
    /// `vertices[vertex] == vertices[(vertex + 1) % n]`: edge `vertex` has zero length.
    DuplicateVertex {
        /// Index of the first of the two coincident consecutive vertices (= the edge index).
        vertex: usize,
    },
    /// Two edges cross, touch or overlap other than adjacent edges at their shared vertex
    /// (this includes a vertex repeated non-consecutively, and adjacent edges folding back onto
    /// each other). `edge_a < edge_b`.
    SelfIntersecting {
        /// The lower edge index of the first offending pair found.
        edge_a: usize,
        /// The higher edge index of that pair.
        edge_b: usize,
    },
    /// The signed area is negligible (see
    /// [`EPS_ZERO_AREA`](crate::geometry::polygon::EPS_ZERO_AREA)), e.g. all vertices collinear.
    ZeroArea,
    /// The polygon's size (bounding-box diagonal) is outside
    /// [[`MIN_SCALE`](crate::geometry::polygon::MIN_SCALE),
    /// [`MAX_SCALE`](crate::geometry::polygon::MAX_SCALE)]: its area or second moment would
    /// overflow or underflow in double precision.
    OutOfScale {
        /// The bounding-box diagonal.
        scale: f64,
    },
    /// The part is too small for the coordinates it is drawn at: its size (bounding-box
    /// diagonal) is below [`UNRESOLVED_ULPS`](crate::geometry::polygon::UNRESOLVED_ULPS) units in the last place of its largest
    /// coordinate, so rounding the coordinates to doubles changes its shape.
    Unresolved {
        /// The bounding-box diagonal.
        size: f64,
        /// The largest absolute coordinate.
        magnitude: f64,
        /// The spacing of doubles there (one unit in the last place of `magnitude`).
        spacing: f64,
    },
}

/// Why a point could not be placed on the polygon boundary by [`Polygon::locate`](crate::Polygon::locate).
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub enum LocateError {
    /// No edge is within the boundary tolerance of the point.
    OffBoundary {
        /// Distance to the nearest edge (infinite for a non-finite point).
        distance: f64,
    },
    /// The requested edge is not within the boundary tolerance of the point.
    NotOnEdge {
        /// The requested edge.
        edge: usize,
        /// Distance from the point to that edge (infinite for a non-finite point).
        distance: f64,
    },
    /// No edge was given and the point is (within tolerance) a vertex, shared by two edges.
    AtVertex {
        /// The vertex index.
        vertex: usize,
        /// The edge ending at the vertex, then the edge starting at it.
        edges: [usize; 2],
    },
    /// The requested edge index is not below the number of edges.
    EdgeOutOfRange {
        /// The requested edge.
        edge: usize,
        /// The number of edges of the polygon.
        edges: usize,
    },
}

impl std::fmt::Display for PolygonError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PolygonError::TooFewVertices { found } => {
                write!(f, "polygon needs at least 3 vertices, found {found}")
            }
            PolygonError::NonFinite { vertex } => {
                write!(f, "vertex {vertex} has a non-finite coordinate")
            }
            PolygonError::DuplicateVertex { vertex } => write!(
                f,
                "vertex {vertex} coincides with the next vertex (zero-length edge {vertex})"
            ),
            PolygonError::SelfIntersecting { edge_a, edge_b } => write!(
                f,
                "polygon is self-intersecting: edges {edge_a} and {edge_b} intersect"
            ),
            PolygonError::ZeroArea => f.write_str("polygon has zero area"),
            PolygonError::OutOfScale { scale } => write!(
                f,
                "polygon size {scale:e} is outside the supported range 1e-100 to 1e100 (change \
                 the units)"
            ),
            PolygonError::Unresolved {
                size,
                magnitude,
                spacing,
            } => write!(
                f,
                "the coordinates cannot resolve the polygon: it is {size:e} across, but its \
                 coordinates reach {magnitude:e}, where doubles are {spacing:e} apart (move it \
                 nearer the origin)"
            ),
        }
    }
}

impl std::error::Error for PolygonError {}

impl std::fmt::Display for LocateError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LocateError::OffBoundary { distance } => write!(
                f,
                "point is not on the polygon boundary (nearest edge is {distance} away; the \
                 tolerance is {EPS_ON_BOUNDARY:e} × the diagonal of the polygon's bounding box)"
            ),
            LocateError::NotOnEdge { edge, distance } => write!(
                f,
                "point is not on edge {edge} ({distance} away; the tolerance is \
                 {EPS_ON_BOUNDARY:e} × the diagonal of the polygon's bounding box)"
            ),
            LocateError::AtVertex { vertex, edges } => write!(
                f,
                "point is vertex {vertex}, shared by edges {} and {}: give `edge` to choose",
                edges[0], edges[1]
            ),
            LocateError::EdgeOutOfRange { edge, edges } => write!(
                f,
                "edge {edge} is out of range (the polygon has {edges} edges)"
            ),
        }
    }
}

impl std::error::Error for LocateError {}
