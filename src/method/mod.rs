//! The paper's method, one file per concept (Cornellà and Suárez, §II–§III):
//!
//! | module | paper | what |
//! |---|---|---|
//! | [`wrench`] | §II-A, eqs. (1)–(11) | wrenches, the face distance D(τ) and its k1…k7, L, M |
//! | [`force`] | §II-B, eq. (12), Lemma 1, Def. 1 | force polygon P_f, Q_f, internal bounds C_ij |
//! | [`range`] | §III-A, eqs. (13)–(19), Prop. 2 | the force-closure range R_fc |
//! | [`cases`] | §III-B, §III-D, Prop. 3 | the four cases and the paper's efficient procedure |
//! | [`solver`] | §III-B, §III-C | the true global optimum of the fourth finger |
//! | [`hull`] | eq. (1) | the exact convex hull of a point set of R³ (the wrench polytope) |
//! | [`quality`] | eq. (2) | the Ferrari–Canny Q of any set of frictionless wrenches |
//! | [`verify`] | eq. (2), §III-A | a proof by interval bisection that a fourth finger is optimal |
//! | [`any_edge`] | §III (re-grasping) | the fourth finger on every edge, ranked |

pub mod any_edge;
pub mod cases;
pub mod force;
pub mod hull;
pub mod quality;
pub mod range;
pub mod solver;
pub mod verify;
pub mod wrench;
