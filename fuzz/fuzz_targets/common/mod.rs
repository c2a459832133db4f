//! What several fuzz targets share: the `solve` invariants on a wrench-space problem (the
//! `solve`, `verify` and reader targets), that problem's `arbitrary` layout, and the star
//! polygons of the `synth` and `solve_polygon` targets.
#![allow(dead_code)]

pub mod nest;

use arbitrary::Arbitrary;
use grasp4::{FourthFinger, Interval, Polygon, Solution, Wrench, quality, solve};

/// A wrench-space problem as the `solve` and `verify` targets draw it (one layout, so that
/// their corpora are interchangeable).
#[derive(Arbitrary, Debug)]
pub struct WrenchInput {
    pub fixed: [(f64, f64); 3],
    pub alpha: f64,
    pub lo: f64,
    pub len: f64,
}

impl WrenchInput {
    /// The problem, if it validates.
    pub fn problem(&self) -> Option<FourthFinger> {
        let fixed = self.fixed.map(|(a, t)| Wrench::new(a, t));
        FourthFinger::new(
            fixed,
            self.alpha,
            Interval::new(self.lo, self.lo + self.len.abs()),
        )
        .ok()
    }
}

/// What [`check_fourth`] checked: the solution, and, when there is an optimum, Q recomputed at
/// it and the torque scale of the tolerance.
pub struct Checked {
    pub solution: Solution,
    pub recomputed: Option<(f64, f64)>,
}

/// The `solve` target's invariants on one wrench-space problem: τ4 ∈ R_edge, and Q equals
/// `quality` recomputed at the reported contact (when the magnitudes are sane: |τ| ≤ 1e6,
/// |α| ≤ 1e3; `None` otherwise).
pub fn check_fourth(prob: &FourthFinger) -> Option<Checked> {
    let s = solve(prob);
    if prob
        .fixed
        .iter()
        .any(|w| w.tau.abs() > 1e6 || w.alpha.abs() > 1e3)
        || prob.alpha.abs() > 1e3
        || prob.edge_range.min.abs() > 1e6
        || prob.edge_range.max.abs() > 1e6
    {
        return None;
    }
    let mut recomputed = None;
    if let Some(t) = s.tau() {
        assert!(
            prob.edge_range.contains(t),
            "τ4 = {t} outside {:?}",
            prob.edge_range
        );
        let w = [
            prob.fixed[0],
            prob.fixed[1],
            prob.fixed[2],
            Wrench::new(prob.alpha, t),
        ];
        let q = quality(&w).quality;
        let scale = prob
            .fixed
            .iter()
            .map(|w| w.tau.abs())
            .fold(t.abs(), f64::max)
            .max(1.0);
        assert!(
            (q - s.quality()).abs() <= 1e-9 * scale,
            "Q {} vs recomputed {q}",
            s.quality()
        );
        recomputed = Some((q, scale));
    }
    Some(Checked {
        solution: s,
        recomputed,
    })
}

/// A star polygon around the origin (simple by construction): per vertex an angle step and a
/// radius, each 1..=256, the radii over 256 times `scale`.
pub fn star(star: &[(u8, u8)], scale: f64) -> Vec<[f64; 2]> {
    let steps: f64 = star.iter().map(|s| f64::from(s.0) + 1.0).sum();
    let mut angle = 0.0f64;
    let mut v = Vec::with_capacity(star.len());
    for &(a, r) in star {
        let rr = (1.0 + f64::from(r)) / 256.0;
        v.push([rr * angle.cos() * scale, rr * angle.sin() * scale]);
        angle += std::f64::consts::TAU * (f64::from(a) + 1.0) / steps;
    }
    v
}

/// Whether the boundary turns at vertex `i` by more than 1e-6 rad.
pub fn turns(poly: &Polygon, i: usize) -> bool {
    let v = poly.vertices();
    let n = v.len();
    let (a, b, c) = (v[(i + n - 1) % n], v[i], v[(i + 1) % n]);
    let (d1, d2) = ([b[0] - a[0], b[1] - a[1]], [c[0] - b[0], c[1] - b[1]]);
    let cross = d1[0] * d2[1] - d1[1] * d2[0];
    let dot = d1[0] * d2[0] + d1[1] * d2[1];
    cross.atan2(dot).abs() > 1e-6
}
