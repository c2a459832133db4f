//! From an object and its contacts to the wrench-space problem of §III (paper §III-C, Fig. 3).
//!
//! Polygon mode: the user gives the polygon, λ, the centre of mass and the three contacts as
//! `(edge, at)` or boundary points; this module derives for each contact its inward normal
//! direction α and its torque τ = ((p − c) × n)/λ, and for the fourth edge its torque range
//! R_edge (shrunk by the security margin at both ends, §III-C). Wrench mode: the user gives α and
//! τ directly, and the range of the fourth edge (this is how the paper's tables are given).

use crate::error::{Error, ErrorKind};
use crate::geometry::fingers::{Corners, FingerSize, separated_intervals};
use crate::geometry::polygon::{Polygon, torque};
use crate::interval::Interval;
use crate::method::wrench::Wrench;

/// The problem of §III in wrench space: three fixed wrenches, the direction of the fourth force
/// and the torque range of the fourth edge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourthFinger {
    /// w1, w2, w3.
    pub fixed: [Wrench; 3],
    /// α4, the direction of the fourth (inward) force.
    pub alpha: f64,
    /// R_edge: the torques τ4 the fourth edge can produce (after any security margin).
    pub edge_range: Interval,
}

impl FourthFinger {
    /// A validated problem.
    ///
    /// # Errors
    /// See [`FourthFinger::validate`].
    pub fn new(fixed: [Wrench; 3], alpha: f64, edge_range: Interval) -> Result<Self, Error> {
        let p = FourthFinger {
            fixed,
            alpha,
            edge_range,
        };
        p.validate()?;
        Ok(p)
    }

    /// Checks what the solver needs: finite directions and torques, and a finite R_edge with
    /// `min ≤ max`. ([`crate::solve`] returns "no force closure" with the reason
    /// `InvalidProblem` for a problem that fails this, without computing anything.)
    ///
    /// # Errors
    /// The field, in the library's terms: `fixed[i].alpha`, `fixed[i].tau`, `alpha`,
    /// `edge_range`.
    pub fn validate(&self) -> Result<(), Error> {
        // (The field names are formatted only on the error path: this runs on every solve.)
        for (i, w) in self.fixed.iter().enumerate() {
            if !w.alpha.is_finite() {
                return Err(Error::new(
                    format!("fixed[{i}].alpha"),
                    ErrorKind::NonFinite(w.alpha),
                ));
            }
            if !w.tau.is_finite() {
                return Err(Error::new(
                    format!("fixed[{i}].tau"),
                    ErrorKind::NonFinite(w.tau),
                ));
            }
        }
        Error::finite("alpha", self.alpha)?;
        let r = self.edge_range;
        Error::finite("edge_range", r.min)?;
        Error::finite("edge_range", r.max)?;
        if r.min > r.max {
            return Err(Error::new(
                "edge_range",
                ErrorKind::Reversed {
                    min: r.min,
                    max: r.max,
                },
            ));
        }
        Ok(())
    }
}

/// λ of the wrench metric (paper §II-A: a length that makes torques commensurable with
/// forces, "considered to be the radius of gyration"; the paper takes λ = 1 for simplicity).
///
/// The default is [`Lambda::Gyration`]: it is a length of the part itself, so the answer does
/// not depend on the unit the part was drawn in (with λ = 1, redrawing a part in millimetres
/// instead of metres multiplies every torque by 1000 and changes the optimal grasp).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Lambda {
    /// A given length > 0 (the paper uses 1).
    Value(f64),
    /// The polygon's radius of gyration about its centroid (the default).
    #[default]
    Gyration,
}

/// How a contact is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactSpec {
    /// A fraction `at` ∈ [0, 1] along edge `edge` from `vertices[edge]`.
    At {
        /// Edge index.
        edge: usize,
        /// Fraction along it.
        at: f64,
    },
    /// A boundary point, optionally with the edge it is on (needed at a vertex).
    Point {
        /// The edge, if given.
        edge: Option<usize>,
        /// The point.
        point: [f64; 2],
    },
}

/// A problem in polygon mode.
#[derive(Debug, Clone, PartialEq)]
pub struct PolygonProblem {
    /// The object.
    pub polygon: Polygon,
    /// λ.
    pub lambda: Lambda,
    /// Centre of mass; `None` = area centroid.
    pub center: Option<[f64; 2]>,
    /// The three fixed contacts.
    pub fingers: [ContactSpec; 3],
    /// The edge for the fourth finger.
    pub fourth_edge: usize,
    /// The free distance kept from every corner along the boundary (object units; the paper's
    /// security margin of §III-C when both ends of the edge are corners). See
    /// [`crate::geometry::fingers`].
    pub margin: f64,
    /// The smallest distance between the fourth contact and each fixed one, in the plane
    /// (object units).
    pub separation: f64,
    /// A vertex where the boundary turns by more than this (radians) is a corner.
    pub corner_angle: f64,
}

impl PolygonProblem {
    /// The finger size of the problem.
    pub fn finger_size(&self) -> FingerSize {
        FingerSize {
            margin: self.margin,
            separation: self.separation,
            corner_angle: self.corner_angle,
        }
    }
}

/// A contact resolved on the polygon.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Edge index.
    pub edge: usize,
    /// Fraction along the edge.
    pub at: f64,
    /// The point.
    pub point: [f64; 2],
    /// Its wrench.
    pub wrench: Wrench,
}

/// The torque of a unit inward force along an edge, τ(at) = τ_start + at (τ_end − τ_start).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeTorque {
    /// Edge index.
    pub edge: usize,
    /// α of its inward normal.
    pub alpha: f64,
    /// τ at `at = 0`.
    pub tau_start: f64,
    /// τ at `at = 1`.
    pub tau_end: f64,
    /// Usable fractions after the margin.
    pub at_min: f64,
    /// Usable fractions after the margin.
    pub at_max: f64,
}

impl EdgeTorque {
    /// R_edge: the torques of the usable part of the edge.
    pub fn range(&self) -> Interval {
        let a = self.tau(self.at_min);
        let b = self.tau(self.at_max);
        Interval::new(a.min(b), a.max(b))
    }

    /// τ at a fraction.
    pub fn tau(&self, at: f64) -> f64 {
        self.tau_start + at * (self.tau_end - self.tau_start)
    }

    /// The fraction producing torque `tau` (clamped to the usable part).
    pub fn at(&self, tau: f64) -> f64 {
        let at = (tau - self.tau_start) / (self.tau_end - self.tau_start);
        at.clamp(self.at_min, self.at_max)
    }
}

/// A polygon-mode problem resolved into wrench space.
#[derive(Debug, Clone, PartialEq)]
pub struct Prepared {
    /// The wrench-space problem, R_edge shrunk by the margin only (the separation is in
    /// `pieces`): private, so that the obvious call is [`Prepared::solve`], which honours both.
    problem: FourthFinger,
    /// The three fixed contacts.
    pub contacts: [Contact; 3],
    /// The fourth edge.
    pub fourth: EdgeTorque,
    /// λ used.
    pub lambda: f64,
    /// Centre used, in absolute coordinates (reported; torques were computed from it in the
    /// polygon's local frame).
    pub center: [f64; 2],
    /// The torques of the fourth edge's points that are at least `separation` from every fixed
    /// contact, in increasing order: pieces of `problem.edge_range` (which is shrunk by the
    /// margin only). Empty when the separation leaves no room; see [`crate::solve_prepared`].
    pub pieces: Vec<Interval>,
}

impl Prepared {
    /// The wrench-space problem of §III: the three fixed wrenches, α4 and R_edge shrunk by the
    /// margin only. **The separation is not in it** (it cuts R_edge into
    /// [`Prepared::pieces`]): `solve(prepared.wrench_problem())` may put the fourth finger
    /// closer than the separation to a fixed one; `Prepared::solve`
    /// ([`crate::method::solver`]) does not.
    pub fn wrench_problem(&self) -> &FourthFinger {
        &self.problem
    }

    /// The contact of the fourth finger producing torque `tau`.
    pub fn fourth_contact(&self, polygon: &Polygon, tau: f64) -> Contact {
        let at = self.fourth.at(tau);
        Contact {
            edge: self.fourth.edge,
            at,
            point: polygon.point_at(self.fourth.edge, at),
            wrench: Wrench::new(self.fourth.alpha, tau),
        }
    }
}

fn check_edge(field: String, edge: usize, polygon: &Polygon) -> Result<usize, Error> {
    if edge < polygon.len() {
        Ok(edge)
    } else {
        Err(Error::new(
            field,
            ErrorKind::EdgeOutOfRange {
                edge,
                edges: polygon.len(),
            },
        ))
    }
}

/// The torque map of edge `e`, usable where it is at least `margin` from every corner along
/// the boundary ([`Corners::margin_interval`]). `center_local` is the centre of mass in the
/// polygon's local frame ([`Polygon::to_local`], [`Polygon::local_centroid`]): torques are
/// computed there, so that they do not depend on where the part lies.
pub fn edge_torque(
    polygon: &Polygon,
    corners: &Corners,
    e: usize,
    center_local: [f64; 2],
    lambda: f64,
    margin: f64,
) -> Result<EdgeTorque, ErrorKind> {
    let center = center_local;
    let n = polygon.inward_normal(e);
    let (a, b) = polygon.local_edge(e);
    let len = polygon.edge_length(e);
    let Some((at_min, at_max)) = corners.margin_interval(e, margin) else {
        return Err(ErrorKind::MarginTooLarge {
            margin,
            edge: e,
            length: len,
        });
    };
    Ok(EdgeTorque {
        edge: e,
        alpha: polygon.normal_angle(e),
        tau_start: torque(a, n, center, lambda),
        tau_end: torque(b, n, center, lambda),
        at_min,
        at_max,
    })
}

/// Resolves a contact on the polygon; `center_local` is the centre of mass in the polygon's
/// local frame (its torque is computed there; [`Contact::point`] is absolute).
pub fn resolve_contact(
    polygon: &Polygon,
    spec: ContactSpec,
    center_local: [f64; 2],
    lambda: f64,
    field: &str,
) -> Result<Contact, Error> {
    let (edge, at) = match spec {
        ContactSpec::At { edge, at } => {
            let edge = check_edge(format!("{field}.edge"), edge, polygon)?;
            let at = Error::finite(&format!("{field}.at"), at)?;
            if !(0.0..=1.0).contains(&at) {
                return Err(Error::new(
                    format!("{field}.at"),
                    ErrorKind::AtOutOfRange(at),
                ));
            }
            (edge, at)
        }
        ContactSpec::Point { edge, point } => {
            Error::finite(&format!("{field}.point"), point[0])?;
            Error::finite(&format!("{field}.point"), point[1])?;
            if let Some(e) = edge {
                check_edge(format!("{field}.edge"), e, polygon)?;
            }
            polygon
                .locate(point, edge)
                .map_err(|e| Error::new(format!("{field}.point"), e.into()))?
        }
    };
    let n = polygon.inward_normal(edge);
    let local = polygon.local_point_at(edge, at);
    Ok(Contact {
        edge,
        at,
        point: polygon.point_at(edge, at),
        wrench: Wrench::new(
            polygon.normal_angle(edge),
            torque(local, n, center_local, lambda),
        ),
    })
}

/// λ (a value > 0, or the radius of gyration) and the centre of mass (given, or the area
/// centroid) of a polygon-mode input; the centre in the polygon's local frame (a given centre
/// translated by [`Polygon::to_local`], the centroid as computed there,
/// [`Polygon::local_centroid`], not rounded to absolute coordinates).
///
/// # Errors
/// `lambda` not finite or ≤ 0; `center` not finite.
pub fn lambda_and_center(
    polygon: &Polygon,
    lambda: Lambda,
    center: Option<[f64; 2]>,
) -> Result<(f64, [f64; 2]), Error> {
    let lambda = match lambda {
        Lambda::Value(l) => {
            Error::finite("lambda", l)?;
            if l <= 0.0 {
                return Err(Error::new("lambda", ErrorKind::NotPositive(l)));
            }
            l
        }
        Lambda::Gyration => polygon.radius_of_gyration(),
    };
    let center = match center {
        Some(c) => polygon.to_local([
            Error::finite("center", c[0])?,
            Error::finite("center", c[1])?,
        ]),
        None => polygon.local_centroid(),
    };
    Ok((lambda, center))
}

/// Resolves a polygon-mode problem into wrench space.
///
/// # Errors
/// An [`Error`] naming the field of [`PolygonProblem`] (in the library's terms; the command
/// line maps them to its file keys): `fingers[i]` (an edge out of range, `at` outside [0, 1], a
/// point off the boundary), `fourth_edge` (out of range), `lambda` (≤ 0, not finite, or so
/// small that the torques overflow), `center` (not finite), `margin` (negative, not finite, or
/// leaving nothing of the fourth edge).
pub fn prepare(p: &PolygonProblem) -> Result<Prepared, Error> {
    p.finger_size().validate()?;
    prepare_with(p, &Corners::new(&p.polygon, p.corner_angle))
}

/// [`prepare`] with the polygon's corners already found (for a loop over the edges).
///
/// # Errors
/// As [`prepare`]; the finger size is not validated here.
pub fn prepare_with(p: &PolygonProblem, corners: &Corners) -> Result<Prepared, Error> {
    let polygon = &p.polygon;
    let (lambda, center) = lambda_and_center(polygon, p.lambda, p.center)?;
    let center_abs = p.center.unwrap_or_else(|| polygon.centroid());
    let mut contacts = [Contact {
        edge: 0,
        at: 0.0,
        point: [0.0; 2],
        wrench: Wrench::new(0.0, 0.0),
    }; 3];
    for (i, spec) in p.fingers.iter().enumerate() {
        contacts[i] = resolve_contact(polygon, *spec, center, lambda, &format!("fingers[{i}]"))?;
    }
    let e = check_edge("fourth_edge".into(), p.fourth_edge, polygon)?;
    let margin = Error::finite("margin", p.margin)?;
    if margin < 0.0 {
        return Err(Error::new("margin", ErrorKind::Negative(margin)));
    }
    let fourth = edge_torque(polygon, corners, e, center, lambda, margin)
        .map_err(|k| Error::new("margin", k))?;
    // τ = ((p − c) × n)/λ overflows for a tiny λ (or huge coordinates); the solver would then
    // work on infinities and report nonsense.
    let taus = contacts.iter().map(|c| c.wrench.tau);
    if taus
        .chain([fourth.tau_start, fourth.tau_end])
        .any(|t| !t.is_finite())
    {
        return Err(Error::torque_overflow(lambda));
    }
    let pieces = separated_intervals(
        polygon,
        e,
        (fourth.at_min, fourth.at_max),
        p.separation,
        &contacts.map(|c| polygon.local_point_at(c.edge, c.at)),
    )
    .into_iter()
    .map(|(a, b)| {
        let (x, y) = (fourth.tau(a), fourth.tau(b));
        Interval::new(x.min(y), x.max(y))
    })
    .collect::<Vec<_>>();
    let mut pieces = pieces;
    pieces.sort_by(|a, b| a.min.total_cmp(&b.min));
    Ok(Prepared {
        problem: FourthFinger {
            fixed: [contacts[0].wrench, contacts[1].wrench, contacts[2].wrench],
            alpha: fourth.alpha,
            edge_range: fourth.range(),
        },
        contacts,
        fourth,
        lambda,
        center: center_abs,
        pieces,
    })
}

/// A wrench-mode problem (the paper's tables): validates and builds the [`FourthFinger`].
///
/// # Errors
/// `fingers` (not three), `fingers[i].alpha` / `fingers[i].tau`, `alpha4` (not finite),
/// `tau_range` (not finite, or reversed).
pub fn wrench_problem(
    fingers: &[(f64, f64)],
    alpha4: f64,
    tau_range: [f64; 2],
) -> Result<FourthFinger, Error> {
    if fingers.len() != 3 {
        return Err(Error::new("fingers", ErrorKind::FingerCount(fingers.len())));
    }
    let mut fixed = [Wrench::new(0.0, 0.0); 3];
    for (i, &(a, t)) in fingers.iter().enumerate() {
        fixed[i] = Wrench::new(
            Error::finite(&format!("fingers[{i}].alpha"), a)?,
            Error::finite(&format!("fingers[{i}].tau"), t)?,
        );
    }
    let alpha = Error::finite("alpha4", alpha4)?;
    let lo = Error::finite("tau_range", tau_range[0])?;
    let hi = Error::finite("tau_range", tau_range[1])?;
    if lo > hi {
        return Err(Error::new(
            "tau_range",
            ErrorKind::Reversed { min: lo, max: hi },
        ));
    }
    Ok(FourthFinger {
        fixed,
        alpha,
        edge_range: Interval::new(lo, hi),
    })
}
