//! Separation cuts for the relaxation (B3) (docs/synthesis.md, "The constraints: margin and
//! separation", (S1)): on a box of four single edges, a pair of fingers whose separation is
//! undecided — some corners of its rectangle of torques are closer than s, some are not — gets
//! one linear inequality that every separated placement of the box satisfies.
//!
//! For fingers i, j on edges whose contact points are affine in their torques, the placements
//! with `|p_i − p_j| < s` form the interior of an ellipse (a convex set, degenerate to a strip
//! when both are on one edge) in the `(τ_i, τ_j)` plane. When the corners of the rectangle
//! inside it are consecutive (one, two adjacent or three), the boundary of the rectangle crosses
//! the ellipse on exactly two edges; the chord through the two crossing points (each moved a
//! little towards its inside corner) cuts from the rectangle a convex polygon whose vertices —
//! the inside corners and the two chord ends — all lie in the open ellipse, so the whole polygon
//! does: every separated placement is on the other side of the chord. The cut is second-order
//! tight (the arc bulges from the chord by the ellipse's curvature times the square of the box's
//! size), which is what lets the relaxation prune boxes that straddle the constraint near a
//! constrained optimum. This module only proposes cuts; `certify.rs` proves each one used.

use super::UEdge;
use crate::interval::Interval;

/// A separation cut on a box of four single edges: every placement of the box that keeps the
/// separation has `c[0] τ_i + c[1] τ_j + c0 ≥ 0` (fingers `i < j` of the box; `|c| = 1`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct Cut {
    pub(super) i: usize,
    pub(super) j: usize,
    pub(super) c: [f64; 2],
    pub(super) c0: f64,
}

/// How far (as a fraction of the edge) each chord end is moved from the computed crossing
/// towards its inside corner, so that it lies strictly inside the ellipse whatever the
/// rounding (the rigorous pass proves it; a cut it cannot prove is not used).
const INSET: f64 = 1e-8;

/// The cuts of the box: at most one per pair of fingers, for the pairs whose separation is
/// undecided with consecutive inside corners (see the module documentation). `set` are the
/// usable edges of the four fingers, `iv` their τ-intervals, `s` the separation (> 0).
pub(super) fn separation_cuts(
    edges: &[UEdge],
    set: &[usize; 4],
    iv: &[Interval; 4],
    s: f64,
) -> ([Cut; 6], usize) {
    let mut cuts = [Cut::default(); 6];
    let mut n = 0;
    let s2 = s * s;
    for i in 0..4 {
        for j in i + 1..4 {
            let (ei, ej) = (&edges[set[i]], &edges[set[j]]);
            let (x, y) = (iv[i], iv[j]);
            // The rectangle's corners, in order around it.
            let corner = [
                [x.min, y.min],
                [x.max, y.min],
                [x.max, y.max],
                [x.min, y.max],
            ];
            let diff = |c: [f64; 2]| {
                let (p, q) = (ei.point(c[0]), ej.point(c[1]));
                [p[0] - q[0], p[1] - q[1]]
            };
            let d: [[f64; 2]; 4] = corner.map(diff);
            let inside = d.map(|v| v[0] * v[0] + v[1] * v[1] < s2 * (1.0 - 1e-9));
            let count = inside.iter().filter(|&&b| b).count();
            if count == 0 || count == 4 || (count == 2 && inside[0] == inside[2]) {
                continue;
            }
            // The two edges of the rectangle where "inside" changes, each from its inside end
            // u towards its outside end o: the crossing u + t (o − u), |D0 + t D1| = s.
            let mut ends = [[0.0f64; 2]; 2];
            let mut k = 0;
            let mut ok = true;
            for a in 0..4 {
                let b = (a + 1) % 4;
                if inside[a] == inside[b] {
                    continue;
                }
                let (u, o) = if inside[a] { (a, b) } else { (b, a) };
                let d0 = d[u];
                let d1 = [d[o][0] - d0[0], d[o][1] - d0[1]];
                let qa = d1[0] * d1[0] + d1[1] * d1[1];
                let qb = d0[0] * d1[0] + d0[1] * d1[1];
                let qc = d0[0] * d0[0] + d0[1] * d0[1] - s2;
                let disc = qb * qb - qa * qc;
                if qa <= 0.0 || disc.is_nan() || disc < 0.0 {
                    ok = false;
                    break;
                }
                let t = ((-qb + disc.sqrt()) / qa).clamp(0.0, 1.0) * (1.0 - INSET);
                ends[k] = [
                    corner[u][0] + t * (corner[o][0] - corner[u][0]),
                    corner[u][1] + t * (corner[o][1] - corner[u][1]),
                ];
                k += 1;
            }
            if !ok || k != 2 {
                continue;
            }
            // g(τ) = n·(τ − P1), n ⟂ P2 − P1, negative at the inside corners.
            let v = [ends[1][0] - ends[0][0], ends[1][1] - ends[0][1]];
            let len = v[0].hypot(v[1]);
            if len.is_nan() || len <= 0.0 {
                continue;
            }
            let mut c = [-v[1] / len, v[0] / len];
            let Some(u) = (0..4).find(|&a| inside[a]) else {
                continue;
            };
            let side = c[0] * (corner[u][0] - ends[0][0]) + c[1] * (corner[u][1] - ends[0][1]);
            if side == 0.0 || !side.is_finite() {
                continue;
            }
            if side > 0.0 {
                c = [-c[0], -c[1]];
            }
            let c0 = -(c[0] * ends[0][0] + c[1] * ends[0][1]);
            cuts[n] = Cut { i, j, c, c0 };
            n += 1;
        }
    }
    (cuts, n)
}
