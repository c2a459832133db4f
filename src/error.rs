//! The library's error type: what is wrong and where (the input field, as a path such as
//! `fingers[1].edge`, indices 0-based like the library's arrays). The command line adds the
//! file name, the line and column of the value, and numbers fingers from 1 as its records do.
//!
//! "No force-closure position" is *not* an error: it is a [`crate::method::solver::Solution`] with
//! `force_closure == false`.

use crate::geometry::polygon::{LocateError, PolygonError};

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
