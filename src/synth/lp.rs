//! The linear relaxation's small LP (docs/synthesis.md, B3): max over a box of the minimum of
//! four affine functions, by a dense simplex with a status, so that an answer that did not
//! converge is never used to prune.

use crate::interval::Interval;

/// How the small simplex of the linear relaxation (docs/synthesis.md, B3) ended.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LpStatus {
    /// No improving column is left: the value is the maximum (up to rounding).
    Optimal,
    /// The pivot limit was reached, or no pivot row was found (which a bounded box cannot
    /// produce, but rounding might): the value is a lower bound only, and must not be used to
    /// prune.
    NotConverged,
}

/// The default pivot limit of the relaxation LP (8 rows: an optimum is typically reached in
/// fewer than 16 pivots).
pub const LP_MAX_PIVOTS: usize = 64;

/// The most affine functions [`maxmin_rows`] takes: the four faces and one separation cut per
/// pair of fingers (docs/synthesis.md, "The constraints").
pub(super) const MAX_ROWS: usize = 10;

/// `max over τ in the box of min_F (g_F·τ + h_F)` and a maximiser, by a dense simplex (Bland's
/// rule) on the (n + 4) × (n + 9) tableau of `max s  s.t.  s ≤ g_F·τ + h_F,  lo ≤ τ ≤ hi`.
/// Returns the value, the maximiser, whether the simplex converged, and the multipliers
/// `y_F ≥ 0` of the n rows `s ≤ g_F·τ + h_F`, in the first n entries (the objective row's
/// reduced costs of their slacks; at an optimum they sum to 1 and `max over the box of
/// Σ y_F (g_F·τ + h_F)` equals the max–min, by LP duality — the certificate that `certify.rs`
/// re-checks rigorously).
///
/// Any number `n ≤ MAX_ROWS` of affine functions (`g.len() == h.len()`): the four faces of
/// the relaxation and its separation cuts.
pub(super) fn maxmin_rows(
    g: &[[f64; 4]],
    h: &[f64],
    bx: &[Interval; 4],
    max_pivots: usize,
) -> (f64, [f64; 4], LpStatus, [f64; MAX_ROWS]) {
    const RMAX: usize = MAX_ROWS + 4;
    const CMAX: usize = 5 + MAX_ROWS + 4;
    let n = g.len().min(h.len()).min(MAX_ROWS);
    let r_n = n + 4;
    let c_n = 5 + n + 4; // x0..x3, s̃, n + 4 slacks
    let lo = bx.map(|i| i.min);
    let mut hh = [0.0; MAX_ROWS];
    for f in 0..n {
        hh[f] = h[f] + (0..4).map(|k| g[f][k] * lo[k]).sum::<f64>();
    }
    // s = s̃ − shift with s̃ ≥ 0 and every right-hand side ≥ 0 at x = 0, s̃ = 0.
    let shift = hh[..n].iter().fold(0.0f64, |m, &v| m.max(-v)) + 1.0;
    // Each row: the c_n coefficients, then the right-hand side at index CMAX.
    let mut a = [[0.0f64; CMAX + 1]; RMAX];
    for f in 0..n {
        for k in 0..4 {
            a[f][k] = -g[f][k];
        }
        a[f][4] = 1.0;
        a[f][5 + f] = 1.0;
        a[f][CMAX] = hh[f] + shift;
    }
    for i in 0..4 {
        a[n + i][i] = 1.0;
        a[n + i][5 + n + i] = 1.0;
        a[n + i][CMAX] = bx[i].len().max(0.0);
    }
    let mut obj = [0.0f64; CMAX + 1];
    obj[4] = -1.0;
    let mut basis = [0usize; RMAX];
    for (r, b) in basis.iter_mut().enumerate().take(r_n) {
        *b = 5 + r;
    }
    let eps = 1e-14;
    let mut status = LpStatus::NotConverged;
    for pivots in 0..=max_pivots {
        let Some(col) = (0..c_n).find(|&j| obj[j] < -eps) else {
            status = LpStatus::Optimal;
            break;
        };
        if pivots == max_pivots {
            break; // an improving column is left, but no pivot may be made
        }
        let mut row = None;
        let mut best = f64::INFINITY;
        for r in 0..r_n {
            if a[r][col] > eps {
                let ratio = a[r][CMAX] / a[r][col];
                if ratio < best - 1e-15
                    || (ratio <= best + 1e-15 && row.is_some_and(|q: usize| basis[r] < basis[q]))
                {
                    best = ratio;
                    row = Some(r);
                }
            }
        }
        let Some(r) = row else { break };
        let p = a[r][col];
        for v in a[r][..c_n].iter_mut() {
            *v /= p;
        }
        a[r][CMAX] /= p;
        let pivot_row = a[r];
        for (q, rowq) in a.iter_mut().enumerate().take(r_n) {
            if q != r && rowq[col] != 0.0 {
                let m = rowq[col];
                for j in (0..c_n).chain(std::iter::once(CMAX)) {
                    rowq[j] -= m * pivot_row[j];
                }
            }
        }
        let m = obj[col];
        for j in (0..c_n).chain(std::iter::once(CMAX)) {
            obj[j] -= m * pivot_row[j];
        }
        basis[r] = col;
    }
    let mut x = [0.0; 5];
    for r in 0..r_n {
        if basis[r] < 5 {
            x[basis[r]] = a[r][CMAX];
        }
    }
    let tau: [f64; 4] = std::array::from_fn(|k| (lo[k] + x[k]).clamp(bx[k].min, bx[k].max));
    // Evaluate the objective at the point found (robust to the tableau's rounding).
    let v = (0..n)
        .map(|f| h[f] + (0..4).map(|k| g[f][k] * tau[k]).sum::<f64>())
        .fold(f64::INFINITY, f64::min);
    let mut duals = [0.0; MAX_ROWS];
    for (f, d) in duals.iter_mut().enumerate().take(n) {
        *d = obj[5 + f].max(0.0);
    }
    (v, tau, status, duals)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::Rng;

    /// With 4 rows (the faces alone; 2,000 trials) and with 5 to `MAX_ROWS` rows (the faces
    /// and the separation cuts), the simplex's max–min over a box is attained at the point it
    /// returns and not beaten by random points, and its multipliers certify it: `max over the
    /// box of Σ y_F (g_F·τ + h_F)` is the value.
    #[test]
    fn maxmin_rows_is_optimal_and_certified_by_its_multipliers() {
        let mut s = Rng::new(41);
        for trial in 0..3500 {
            let n = if trial < 2000 {
                4
            } else {
                4 + trial % (MAX_ROWS - 3)
            };
            let g: Vec<[f64; 4]> = (0..n)
                .map(|_| std::array::from_fn(|_| s.unit() * 2.0 - 1.0))
                .collect();
            let h: Vec<f64> = (0..n).map(|_| s.unit() - 0.5).collect();
            let bx: [Interval; 4] = std::array::from_fn(|_| {
                let a = s.unit() * 2.0 - 1.0;
                Interval::new(a, a + s.unit())
            });
            let (v, x, status, y) = maxmin_rows(&g, &h, &bx, LP_MAX_PIVOTS);
            assert_eq!(status, LpStatus::Optimal, "trial {trial}");
            let val = |t: &[f64; 4]| {
                (0..n)
                    .map(|f| h[f] + (0..4).map(|k| g[f][k] * t[k]).sum::<f64>())
                    .fold(f64::INFINITY, f64::min)
            };
            assert!((val(&x) - v).abs() < 1e-12);
            for k in 0..4 {
                assert!(bx[k].contains(x[k]));
            }
            for _ in 0..200 {
                let t: [f64; 4] = std::array::from_fn(|k| bx[k].min + s.unit() * bx[k].len());
                assert!(val(&t) <= v + 1e-9, "{} beats {v}", val(&t));
            }
            // The dual certificate: Σ y = 1, and the weighted sum's maximum over the box (a
            // sum of per-coordinate maxima) is the max–min.
            assert!(y[n..].iter().all(|&d| d == 0.0));
            assert!((y.iter().sum::<f64>() - 1.0).abs() < 1e-9, "{y:?}");
            let mut top = (0..n).map(|f| y[f] * h[f]).sum::<f64>();
            for k in 0..4 {
                let c: f64 = (0..n).map(|f| y[f] * g[f][k]).sum();
                top += (c * bx[k].min).max(c * bx[k].max);
            }
            assert!((top - v).abs() < 1e-9, "trial {trial}: {top} vs {v}");
        }
    }
}
