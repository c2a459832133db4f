//! Force space (paper §II-B): the force polygon P_f, its bound Q_f (eq. (12), Lemma 1) and the
//! internal bounds C_ij (Definition 1).
//!
//! All forces are unit vectors `f_i = (cos α_i, sin α_i)`, so every side and diagonal of P_f is a
//! chord of the unit circle: the distance from the origin to the chord between directions α_a and
//! α_b is `|cos((α_a − α_b)/2)|`, and the foot of the perpendicular is the chord's midpoint, so
//! the distance to the *segment* (Definition 1) equals the distance to its *line* (Proposition 1).
//!
//! | paper | code |
//! |---|---|
//! | P_f = conv{f_i} | [`ForceSpace`] (directions sorted by angle) |
//! | Q_f (eq. (12)) | [`ForceSpace::q_f`] with the side [`ForceSpace::q_f_pair`] |
//! | C_ij (Def. 1) | [`ForceSpace::internal_bound`] |
//!
//! Lemma 1: Q ≤ Q_f for every choice of torques, because P_f ⊂ the infinite prism over P_f.

use crate::math::{EPS_PARALLEL, wrap_angle};
use std::f64::consts::{PI, TAU};

/// Distance from the origin to the chord of the unit circle between directions `a` and `b`.
#[inline]
pub fn chord_distance(a: f64, b: f64) -> f64 {
    ((a - b) * 0.5).cos().abs()
}

/// Whether two force directions are parallel (same direction, not opposite), within
/// [`EPS_PARALLEL`].
#[inline]
pub fn same_direction(a: f64, b: f64) -> bool {
    let d = wrap_angle(a - b);
    d < EPS_PARALLEL || TAU - d < EPS_PARALLEL
}

/// The force polygon of a set of unit forces, with its bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceSpace {
    /// Finger indices (0-based) sorted counter-clockwise by force direction, ties by index.
    pub order: Vec<usize>,
    /// The directions, wrapped to `[0, 2π)`, indexed like the input.
    pub alphas: Vec<f64>,
    /// Q_f of eq. (12): distance from the origin to the boundary of P_f, 0 when the origin is not
    /// strictly inside P_f (the forces do not positively span the plane).
    pub q_f: f64,
    /// The two fingers (0-based) whose forces span the side of P_f nearest the origin.
    pub q_f_pair: Option<[usize; 2]>,
}

impl ForceSpace {
    /// The force polygon of forces with directions `alphas` (any count).
    pub fn new(alphas: &[f64]) -> Self {
        let alphas: Vec<f64> = alphas.iter().map(|&a| wrap_angle(a)).collect();
        let mut order: Vec<usize> = (0..alphas.len()).collect();
        order.sort_by(|&i, &j| alphas[i].total_cmp(&alphas[j]).then(i.cmp(&j)));
        // Distinct directions in order (parallel forces collapse to one vertex of P_f).
        let mut distinct: Vec<usize> = Vec::with_capacity(order.len());
        for &i in &order {
            if let Some(&last) = distinct.last()
                && same_direction(alphas[last], alphas[i])
            {
                continue;
            }
            distinct.push(i);
        }
        if distinct.len() > 1
            && same_direction(alphas[distinct[0]], alphas[*distinct.last().unwrap_or(&0)])
        {
            distinct.pop();
        }
        let mut q_f = 0.0;
        let mut q_f_pair = None;
        if distinct.len() >= 3 {
            let mut min = f64::INFINITY;
            let mut pair = [0, 0];
            let mut spans = true;
            for s in 0..distinct.len() {
                let a = distinct[s];
                let b = distinct[(s + 1) % distinct.len()];
                let gap = wrap_angle(alphas[b] - alphas[a]);
                if gap >= PI - EPS_PARALLEL {
                    spans = false;
                    break;
                }
                let d = (gap * 0.5).cos();
                if d < min {
                    min = d;
                    pair = if a < b { [a, b] } else { [b, a] };
                }
            }
            if spans {
                q_f = min;
                q_f_pair = Some(pair);
            }
        }
        ForceSpace {
            order,
            alphas,
            q_f,
            q_f_pair,
        }
    }

    /// Whether the forces positively span the plane (origin strictly inside P_f): the necessary
    /// condition for force closure in the force subspace.
    pub fn positively_spans(&self) -> bool {
        self.q_f_pair.is_some()
    }

    /// For a four-finger grasp whose last finger (index 3) is the free one: the internal bound
    /// C_ij of Proposition 3 that does not involve the fourth force, as `(C_ij, [i, j], k)` with
    /// 0-based finger indices; `k` is the fixed finger opposite the fourth one.
    ///
    /// In the cyclic order f4, f_i, f_k, f_j of the forces, C_ij is the diagonal f_i f_j of P_f
    /// (Definition 1). When the fourth force is parallel to a fixed one, P_f degenerates to a
    /// triangle; the tie is broken by placing f4 just after its parallel partner, so that C_ij
    /// is a side of the triangle through the doubled vertex, as the paper describes.
    pub fn internal_bound(&self) -> Option<(f64, [usize; 2], usize)> {
        if self.alphas.len() != 4 {
            return None;
        }
        // Cyclic order with f4 placed after any fixed force of the same direction.
        let a4 = self.alphas[3];
        let key = |i: usize| {
            let d = wrap_angle(self.alphas[i] - a4);
            // Parallel-to-f4 fixed forces come last (just before f4 when cycling).
            if d < EPS_PARALLEL || TAU - d < EPS_PARALLEL {
                TAU
            } else {
                d
            }
        };
        let mut fixed = [0usize, 1, 2];
        fixed.sort_by(|&i, &j| key(i).total_cmp(&key(j)).then(i.cmp(&j)));
        // f4, fixed[0], fixed[1], fixed[2] counter-clockwise: neighbours of f4 are fixed[0] and
        // fixed[2]; the opposite one is fixed[1].
        let (i, k, j) = (fixed[0], fixed[1], fixed[2]);
        let c = chord_distance(self.alphas[i], self.alphas[j]);
        let pair = if i < j { [i, j] } else { [j, i] };
        Some((c, pair, k))
    }

    /// Both internal bounds of a four-finger grasp (the two diagonals of P_f), as
    /// `[(C, [a, b]); 2]`.
    pub fn internal_bounds(&self) -> Option<[(f64, [usize; 2]); 2]> {
        let (c, pair, k) = self.internal_bound()?;
        let other = [k.min(3), k.max(3)];
        Some([
            (c, pair),
            (chord_distance(self.alphas[k], self.alphas[3]), other),
        ])
    }
}

#[cfg(test)]
#[allow(clippy::approx_constant)] // the paper's inputs are rounded to 4 decimals (1.5708)
mod tests {
    use super::*;

    /// Paper §IV, example of Case 1: Q_f = 0.1826 (f1 f3), C23 = 0.4612.
    #[test]
    fn paper_case1_bounds() {
        let fs = ForceSpace::new(&[0.0, 4.9574, 2.7744, 4.1123]);
        assert!((fs.q_f - 0.1826).abs() < 1e-4);
        assert_eq!(fs.q_f_pair, Some([0, 2]));
        let (c, pair, k) = fs.internal_bound().unwrap();
        assert!((c - 0.4612).abs() < 1e-4);
        assert_eq!(pair, [1, 2]);
        assert_eq!(k, 0);
    }

    /// Paper §IV, example of Case 3: Q_f = 0.4665 (f1 f4), C12 = 0.1826.
    #[test]
    fn paper_case3_bounds() {
        let fs = ForceSpace::new(&[0.0, 2.7744, 1.5708, 4.1123]);
        assert!((fs.q_f - 0.4665).abs() < 1e-4);
        assert_eq!(fs.q_f_pair, Some([0, 3]));
        let (c, pair, k) = fs.internal_bound().unwrap();
        assert!((c - 0.1826).abs() < 1e-4);
        assert_eq!(pair, [0, 1]);
        assert_eq!(k, 2);
    }

    #[test]
    fn not_spanning_gives_zero() {
        let fs = ForceSpace::new(&[0.0, 1.0, 2.0, 3.0]);
        assert_eq!(fs.q_f, 0.0);
        assert!(!fs.positively_spans());
        // Exactly antiparallel pair only: a line, not positively spanning.
        let fs = ForceSpace::new(&[0.0, PI, 0.0, PI]);
        assert!(!fs.positively_spans());
    }

    #[test]
    fn parallel_forces_collapse_to_triangle() {
        // Two fingers on one edge (same direction) plus two others: a triangle.
        let a = 2.0 * PI / 3.0;
        let fs = ForceSpace::new(&[0.0, 0.0, a, 2.0 * a]);
        assert!((fs.q_f - 0.5).abs() < 1e-12);
        let (c, _, _) = fs.internal_bound().unwrap();
        assert!((c - 0.5).abs() < 1e-12);
    }

    #[test]
    fn lemma1_bound_on_square() {
        let fs = ForceSpace::new(&[0.0, PI / 2.0, PI, 1.5 * PI]);
        assert!((fs.q_f - (PI / 4.0).cos()).abs() < 1e-12);
    }
}
