//! The library's error type: what is wrong and where (the input field, as a path such as
//! `fingers[1].edge`). The command line adds the file name and, where the parser knows them, the
//! line and column.
//!
//! "No force-closure position" is *not* an error: it is a [`crate::solver::Solution`] with
//! `force_closure == false`.

use crate::polygon::{LocateError, PolygonError};

/// An invalid problem, with the field it concerns.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {kind}")]
pub struct Error {
    /// The input field, e.g. `vertices`, `fingers[2].at`, `fourth.margin`.
    pub field: String,
    /// What is wrong with it.
    pub kind: ErrorKind,
}

impl Error {
    /// An error of `kind` at `field`.
    pub fn new(field: impl Into<String>, kind: ErrorKind) -> Self {
        Error {
            field: field.into(),
            kind,
        }
    }
}

/// What is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ErrorKind {
    /// The polygon is not a valid simple polygon.
    #[error(transparent)]
    Polygon(#[from] PolygonError),
    /// A `point` contact is not on the boundary (or not on the given edge).
    #[error(transparent)]
    Locate(#[from] LocateError),
    /// Not exactly three fixed fingers.
    #[error("expected exactly 3 fingers, found {0}")]
    FingerCount(usize),
    /// An edge index beyond the polygon.
    #[error("edge {edge} does not exist (the polygon has {edges} edges, numbered 0 to {last})", last = edges.saturating_sub(1))]
    EdgeOutOfRange {
        /// The index given.
        edge: usize,
        /// Number of edges.
        edges: usize,
    },
    /// `at` outside [0, 1].
    #[error("expected a fraction in [0, 1], got {0}")]
    AtOutOfRange(f64),
    /// NaN or ±∞.
    #[error("expected a finite number, got {0}")]
    NonFinite(f64),
    /// A value that must be > 0.
    #[error("expected a number > 0, got {0}")]
    NotPositive(f64),
    /// A value that must be ≥ 0.
    #[error("expected a number >= 0, got {0}")]
    Negative(f64),
    /// The security margin leaves nothing of the edge.
    #[error(
        "margin {margin} leaves nothing of edge {edge} (length {length}; need 2 x margin <= length)"
    )]
    MarginTooLarge {
        /// The margin.
        margin: f64,
        /// The edge.
        edge: usize,
        /// Its length.
        length: f64,
    },
    /// `[min, max]` with `min > max`.
    #[error("reversed range [{min}, {max}]: expected min <= max")]
    Reversed {
        /// First value.
        min: f64,
        /// Second value.
        max: f64,
    },
    /// Anything else, described.
    #[error("{0}")]
    Invalid(String),
}
