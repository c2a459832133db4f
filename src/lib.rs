//! grasp4 — optimal four-finger frictionless grasps of planar polygons.
//!
//! This crate implements Cornellà and Suárez, *On 2D 4-finger frictionless optimal grasps*
//! (the "paper"): given three fingers on a polygon and the edge for the fourth, the position of
//! the fourth finger that maximises the Ferrari–Canny quality Q is found analytically.
//!
//! The crate is the pure core: no file access, no printing. Modules follow the paper:
//!
//! | module | paper | what |
//! |---|---|---|
//! | [`polygon`] | III-C, Fig. 3 | simple polygons, normals, centroid, radius of gyration |
//! | [`wrench`] | II-A, eqs. (1)–(11) | wrenches, the face distance D(τ) and its k1…k7, L, M |
//! | [`force`] | II-B, eq. (12), Lemma 1, Def. 1 | force polygon P_f, Q_f, internal bounds C_ij |
//! | [`range`] | III-A, eqs. (13)–(19), Prop. 2 | the force-closure range R_fc |
//! | [`cases`] | III-B, III-D, Prop. 3 | the four cases and the paper's efficient procedure |
//! | [`solver`] | III-B, III-C | the true global optimum of the fourth finger |
//! | [`quality`] | eq. (2) | the Ferrari–Canny Q of any set of frictionless wrenches |
//! | [`problem`] | III-C | from a polygon and contacts to the wrench-space problem |
//! | [`any_edge`] | III (re-grasping) | the fourth finger on every edge, ranked |
//! | [`synth`] | V (beyond the paper) | the best place for all four fingers, certified |
//! | [`svg`] | Figs. 4, 5 | pictures of the grasp and of the distances D_p(τ4) |
//! | [`poly`] | — | real roots of polynomials up to degree 4 |
//! | [`math`] | — | named tolerances |

pub mod any_edge;
pub mod cases;
pub mod error;
pub mod force;
pub mod math;
pub mod poly;
pub mod polygon;
pub mod problem;
pub mod quality;
pub mod range;
pub mod solver;
pub mod svg;
pub mod synth;
pub mod wrench;
