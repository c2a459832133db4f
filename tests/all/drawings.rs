//! Drawings the tests write themselves (shared with the gallery example).

#[path = "../../examples/gallery/drawings.rs"]
mod shared;
pub use shared::*;
