//! What grasp4's integration tests (`tests/all/`), benchmarks (`benches/`) and examples
//! (`examples/`) share, in one crate instead of files included into each other with `#[path]`
//! (so that renaming a file breaks the build of every target that uses it):
//!
//! - [`oracle`]: an independent brute force of the fourth finger and of Q (written without
//!   access to grasp4's sources); [`synth_oracle`]: an independent brute force for synthesis
//!   (std only) and its random polygons; [`dd`]: Q of four wrenches in double-double;
//! - [`rng`]: the seeded generator (SplitMix64) of every random test, benchmark and example
//!   outside the library;
//! - [`draw`]: seeded random star polygons and polynomials with known roots;
//!   [`synth_inputs`]: the seeded synthesis problems of the benchmarks and the scaling examples
//!   (star polygons, flattened cams, gears, stars, filleted rectangles);
//! - [`load`]: the gallery's reader of the shipped problem files; [`drawings`]: the drawings the
//!   gallery and the import tests write (the bracket DXF, the plate SVG).
//!
//! Each module's own tests (the oracles checked by hand and against each other) run with
//! `cargo test --workspace` (README.md). Not published; grasp4's library unit tests do not use
//! it (a crate depending on grasp4 would hand them a second copy of its types).

pub mod dd;
pub mod draw;
pub mod drawings;
pub mod load;
pub mod oracle;
pub mod rng;
pub mod synth_inputs;
pub mod synth_oracle;
