//! grasp4 — optimal four-finger frictionless grasps of planar polygons.
//!
//! This crate implements Cornellà and Suárez, *On 2D 4-finger frictionless optimal grasps*
//! (the "paper"): given three fingers on a polygon and the edge for the fourth, the position of
//! the fourth finger that maximises the Ferrari–Canny quality Q is found analytically.
//!
//! The crate is the pure core: no file access, no printing. With `default-features = false` it
//! depends on `robust` alone; the command line (`cli`) and the PNG renderer (`png`) are features
//! that the default build turns on.
//!
//! # Quick start
//!
//! A polygon, three fingers and the edge for the fourth in; the optimal fourth contact out.
//! The finger size is `grasp4 solve`'s default ([`FingerSize::relative`]: a margin from the
//! corners and a separation between fingers, both relative to the part), so this is the
//! command line's answer:
//!
//! ```
//! use grasp4::{ContactSpec, FingerSize, Lambda, Outcome, Polygon, PolygonProblem, prepare};
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! // A 2 × 1 plate (either orientation; edge i runs from vertex i to vertex i + 1).
//! let plate = Polygon::new(vec![[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]])?;
//! let size = FingerSize::relative(&plate); // the command line's defaults
//! let problem = PolygonProblem {
//!     polygon: plate.clone(),
//!     lambda: Lambda::default(), // the radius of gyration: the same answer in every unit
//!     center: None,              // the area centroid
//!     fingers: [
//!         ContactSpec::At { edge: 0, at: 0.3 }, // 30 % along the bottom edge
//!         ContactSpec::At { edge: 1, at: 0.6 },
//!         ContactSpec::At { edge: 2, at: 0.5 },
//!     ],
//!     fourth_edge: 3, // the left side
//!     margin: size.margin,
//!     separation: size.separation,
//!     corner_angle: size.corner_angle,
//! };
//! let prepared = prepare(&problem)?; // validated, in wrench space (§III)
//! // A grasp that keeps the margin and the separation, or the reason there is none.
//! match prepared.solve().outcome {
//!     Outcome::Grasp(grasp) => {
//!         let contact = prepared.fourth_contact(&plate, grasp.tau);
//!         assert_eq!(contact.edge, 3);
//!         println!("fourth finger at {:?}, Q = {:.4}", contact.point, grasp.quality);
//!     }
//!     Outcome::NoGrasp(why) => panic!("no force closure: {}", why.describe()),
//! }
//! # Ok(())
//! # }
//! ```
//!
//! [`solve`] itself takes the wrench-space problem of the paper ([`FourthFinger`]: three
//! wrenches, α4 and R_edge, as in its tables); a [`Prepared`] polygon problem is solved with
//! [`Prepared::solve`], which also keeps the separation ([`Prepared::wrench_problem`] alone
//! does not).
//!
//! # Modules
//!
//! | module | paper | what |
//! |---|---|---|
//! | [`geometry::polygon`] | III-C, Fig. 3 | simple polygons, normals, centroid, radius of gyration |
//! | [`problem`] | III-C | from a polygon and contacts to the wrench-space problem ([`FourthFinger`]) |
//! | [`method::wrench`] | II-A, eqs. (1)–(11) | wrenches, the face distance D(τ) and its k1…k7, L, M |
//! | [`method::force`] | II-B, eq. (12), Lemma 1, Def. 1 | force polygon P_f, Q_f, internal bounds C_ij |
//! | [`method::range`] | III-A, eqs. (13)–(19), Prop. 2 | the force-closure range R_fc |
//! | [`method::cases`] | III-B, III-D, Prop. 3 | the four cases and the paper's efficient procedure |
//! | [`method::solver`] | III-B, III-C | the true global optimum of the fourth finger |
//! | [`method::quality`] | eq. (2) | the Ferrari–Canny Q of any set of frictionless wrenches |
//! | [`method::any_edge`] | III (re-grasping) | the fourth finger on every edge, ranked |
//! | `import` (feature `import`) | — | outlines from DXF and SVG drawings: curves flattened, chains joined, the outer contour and its holes |
//! | [`synth`] | V (beyond the paper) | the best place for all four fingers, certified |
//! | [`plot`] | Figs. 4, 5 | pictures of the grasp and of the distances D_p(τ4) |
//! | [`roots`] | — | real roots of polynomials up to degree 4 |
//! | [`interval`] | — | closed, possibly unbounded intervals |
//! | [`math`] | — | named tolerances |
//! | [`error`] | — | the library's error type |

#![deny(missing_docs)]

pub mod error;
pub mod geometry;
#[cfg(feature = "import")]
pub mod import;
pub mod interval;
pub mod math;
pub mod method;
pub mod plot;
pub mod problem;
mod rigorous;
pub mod roots;
pub mod synth;
#[cfg(test)]
mod testing;

pub use error::{Error, ErrorKind};
pub use geometry::fingers::FingerSize;
pub use geometry::polygon::Polygon;
pub use interval::Interval;
pub use method::any_edge::{AnyEdge, Ranked, Unranked, prepare_edges, solve_edges};
pub use method::quality::{QualityReport, quality};
pub use method::solver::{
    Grasp, NoForceClosure, Outcome, Solution, solve, solve_optimum, solve_pieces, solve_prepared,
};
pub use method::wrench::Wrench;
pub use plot::{PlotInput, render};
pub use problem::{ContactSpec, FourthFinger, Lambda, PolygonProblem, Prepared, prepare};
pub use synth::{SynthOptions, SynthProblem, SynthResult, synthesize};
