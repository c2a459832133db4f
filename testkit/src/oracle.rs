//! Independent brute-force reference ("oracle") for Ferrari–Canny grasp quality of
//! frictionless planar grasps.
//!
//! A finger applies a unit force in direction `alpha`; its wrench is the point
//! `(cos alpha, sin alpha, tau)` in R^3.  The quality `Q(W)` of a finite wrench set `W` is the
//! radius of the largest origin-centred ball inside `conv(W)`, and 0 when the origin is not
//! strictly inside `conv(W)` (including when the hull is flat).
//!
//! Nothing here shares code or method with the crate's analytic solver: the hull is found by
//! plain enumeration of candidate facet planes, and the fourth-finger questions are answered by
//! dense sampling plus golden-section / bisection refinement.
#![allow(dead_code)]
// `!(x > tol)` is deliberate: it also rejects NaN. Index loops are kept for clarity (and
// for speed in debug builds).
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

type V3 = [f64; 3];

fn wrench(alpha: f64, tau: f64) -> V3 {
    [alpha.cos(), alpha.sin(), tau]
}

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}

/// Length scale of a point set (at least 1, since every wrench has a unit force part).
fn scale_of(p: &[V3]) -> f64 {
    p.iter().map(|&q| norm(q)).fold(1.0, f64::max)
}

const REL_TOL: f64 = 1e-12;

/// General n-point Q by direct facet enumeration, O(n^4).
fn quality_points(p: &[V3]) -> f64 {
    let n = p.len();
    if n < 4 {
        return 0.0;
    }
    let scale = scale_of(p);
    let tol = REL_TOL * scale; // tolerance on signed distances
    let area_tol = REL_TOL * scale * scale; // tolerance on |cross| for a degenerate triple
    let mut q_min = f64::INFINITY;
    let mut found_facet = false;
    for i in 0..n {
        for j in (i + 1)..n {
            for k in (j + 1)..n {
                let nrm = cross(sub(p[j], p[i]), sub(p[k], p[i]));
                let len = norm(nrm);
                if !(len > area_tol) {
                    continue; // collinear (or repeated) triple: no plane
                }
                let u = [nrm[0] / len, nrm[1] / len, nrm[2] / len];
                let d = dot(u, p[i]);
                let mut any_above = false;
                let mut any_below = false;
                for m in 0..n {
                    let s = dot(u, p[m]) - d;
                    if s > tol {
                        any_above = true;
                    } else if s < -tol {
                        any_below = true;
                    }
                }
                match (any_above, any_below) {
                    // Every point on this plane: the whole set is coplanar, hull is flat.
                    (false, false) => return 0.0,
                    // Points only below: outward normal u, offset d.
                    (false, true) => {
                        found_facet = true;
                        q_min = q_min.min(d);
                    }
                    // Points only above: outward normal -u, offset -d.
                    (true, false) => {
                        found_facet = true;
                        q_min = q_min.min(-d);
                    }
                    (true, true) => {} // not a supporting plane
                }
            }
        }
    }
    if !found_facet {
        return 0.0; // all points collinear / coincident
    }
    // Origin strictly inside every facet iff every outward offset is > 0.
    if q_min > 0.0 { q_min } else { 0.0 }
}

/// Specialised exactly-4-point (tetrahedron) Q.
fn quality_tetra(p: [V3; 4]) -> f64 {
    let scale = scale_of(&p);
    let len_tol = REL_TOL * scale * scale;
    // A flat tetrahedron (some face has the opposite vertex within tol of its plane, as in the
    // general path) gives 0.
    let mut q_min = f64::INFINITY;
    for k in 0..4 {
        // face opposite vertex k
        let (a, b, c) = match k {
            0 => (p[1], p[2], p[3]),
            1 => (p[0], p[2], p[3]),
            2 => (p[0], p[1], p[3]),
            _ => (p[0], p[1], p[2]),
        };
        let nrm = cross(sub(b, a), sub(c, a));
        let len = norm(nrm);
        if !(len > len_tol) {
            // Degenerate face => the four points are coplanar (or worse).
            return 0.0;
        }
        // Height of the opposite vertex above this face's plane.
        let h_opp = dot(nrm, sub(p[k], a)) / len;
        if !(h_opp.abs() > REL_TOL * scale) {
            return 0.0; // coplanar within tolerance
        }
        // Outward unit normal: pointing away from the opposite vertex.
        let sign = if h_opp > 0.0 { -1.0 } else { 1.0 };
        let d = sign * dot(nrm, a) / len; // outward offset = distance of plane from origin, signed
        q_min = q_min.min(d);
    }
    if q_min > 0.0 { q_min } else { 0.0 }
}

/// Ferrari–Canny Q of a set of wrenches given as (alpha, tau), any count >= 1. Computed by
/// enumerating the faces of the convex hull DIRECTLY: for every triple of points with a
/// non-degenerate plane, it is a facet plane iff all other points lie on one side (tolerance
/// relative 1e-12); Q = min facet distance from the origin if the origin is strictly on the
/// inner side of every facet, else 0. Fewer than 4 points, or all points coplanar → 0.
/// O(n^4), fine for n <= 12.
pub fn quality(w: &[(f64, f64)]) -> f64 {
    let p: Vec<V3> = w.iter().map(|&(a, t)| wrench(a, t)).collect();
    quality_points(&p)
}

/// Q of the three fixed wrenches plus the fourth one (alpha4, tau4), via the tetrahedron path.
fn q4(fixed: &[V3; 3], f4: V3, tau4: f64) -> f64 {
    quality_tetra([fixed[0], fixed[1], fixed[2], [f4[0], f4[1], tau4]])
}

/// One face of the tetrahedron through the moving fourth point p4(t) = (c4, s4, t) and two
/// fixed points a, b (the third fixed point c is the opposite vertex). Its raw normal
/// (b - a) × (p4(t) - a) is affine in t: n0 + t n1.
#[derive(Clone, Copy)]
struct MovingFace {
    n0: V3,
    n1: V3,
    a: V3,
    ca: V3, // c - a
}

/// The same quantity as `q4` / `quality_tetra` for a fixed triple and a fixed fourth
/// direction, with the t-independent parts precomputed and the per-t arithmetic written out
/// inline (so that it stays cheap in debug builds). Checked against `quality` in the tests.
struct FourthFinger {
    /// Raw normal of the fixed face (p1, p2, p3), its length, and its offset n·p1.
    nf: V3,
    lf: f64,
    of: f64,
    /// nf·(p4(t) - p1) = hf0 + t * nf[2].
    hf0: f64,
    faces: [MovingFace; 3],
    /// max(1, |p1|, |p2|, |p3|); the overall scale is max(this, |p4(t)|).
    scale_fixed: f64,
    /// |(c4, s4)|^2 (1 up to rounding).
    f4_sq: f64,
}

impl FourthFinger {
    fn new(fixed: [(f64, f64); 3], alpha4: f64) -> Self {
        let p = fixed_points(fixed);
        let f4 = wrench(alpha4, 0.0);
        let nf = cross(sub(p[1], p[0]), sub(p[2], p[0]));
        let face = |a: V3, b: V3, c: V3| {
            let e = sub(b, a);
            MovingFace {
                n0: cross(e, sub(f4, a)),
                n1: [e[1], -e[0], 0.0],
                a,
                ca: sub(c, a),
            }
        };
        FourthFinger {
            nf,
            lf: norm(nf),
            of: dot(nf, p[0]),
            hf0: dot(nf, sub(f4, p[0])),
            faces: [
                face(p[1], p[2], p[0]),
                face(p[0], p[2], p[1]),
                face(p[0], p[1], p[2]),
            ],
            scale_fixed: scale_of(&p),
            f4_sq: f4[0] * f4[0] + f4[1] * f4[1],
        }
    }

    fn q(&self, t: f64) -> f64 {
        // Same tests as `quality_tetra`, squared to avoid square roots:
        // |n| > tol_len  <=>  |n|^2 > tol_len^2, and |n·(c - a)| / |n| > tol_h likewise.
        let scale2 = (self.scale_fixed * self.scale_fixed).max(self.f4_sq + t * t);
        let len_tol2 = REL_TOL * REL_TOL * scale2 * scale2;
        let h_tol2 = REL_TOL * REL_TOL * scale2;
        // Face opposite the fourth point.
        let lf2 = self.lf * self.lf;
        if !(lf2 > len_tol2) {
            return 0.0;
        }
        let h_num = self.hf0 + t * self.nf[2];
        if !(h_num * h_num > h_tol2 * lf2) {
            return 0.0;
        }
        let mut q_min = if h_num > 0.0 {
            -self.of / self.lf
        } else {
            self.of / self.lf
        };
        // The three faces through the fourth point (an index loop: iterator adaptors are
        // costly in debug builds).
        let mut k = 0;
        while k < 3 {
            let f = &self.faces[k];
            k += 1;
            let nx = f.n0[0] + t * f.n1[0];
            let ny = f.n0[1] + t * f.n1[1];
            let nz = f.n0[2] + t * f.n1[2];
            let len2 = nx * nx + ny * ny + nz * nz;
            if !(len2 > len_tol2) {
                return 0.0;
            }
            let h_num = nx * f.ca[0] + ny * f.ca[1] + nz * f.ca[2];
            if !(h_num * h_num > h_tol2 * len2) {
                return 0.0;
            }
            let off_num = nx * f.a[0] + ny * f.a[1] + nz * f.a[2];
            let d_num = if h_num > 0.0 { -off_num } else { off_num };
            if !(d_num > 0.0) {
                return 0.0; // origin not strictly inside this face
            }
            let d = d_num / len2.sqrt();
            if d < q_min {
                q_min = d;
            }
        }
        if q_min > 0.0 { q_min } else { 0.0 }
    }
}

fn fixed_points(fixed: [(f64, f64); 3]) -> [V3; 3] {
    [
        wrench(fixed[0].0, fixed[0].1),
        wrench(fixed[1].0, fixed[1].1),
        wrench(fixed[2].0, fixed[2].1),
    ]
}

/// Number of uniform sampling intervals on the window (samples = N_SAMPLES + 1, both ends
/// included).
const N_SAMPLES: usize = 4000;

/// The i-th of the n + 1 uniform samples of [lo, hi] (exactly lo and hi at the ends).
fn grid_point(lo: f64, hi: f64, n: usize, i: usize) -> f64 {
    if i == n {
        hi
    } else {
        lo + (hi - lo) * (i as f64) / (n as f64)
    }
}

/// Q at every grid point (plain index loop: cheap in debug builds).
fn sample_q(ff: &FourthFinger, lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let mut qs = Vec::with_capacity(n + 1);
    let mut i = 0;
    while i <= n {
        qs.push(ff.q(grid_point(lo, hi, n, i)));
        i += 1;
    }
    qs
}

/// Brute-force best fourth finger: three fixed wrenches `fixed`, the fourth finger's direction
/// alpha4, and its torque constrained to [lo, hi] (finite, lo <= hi). Returns (tau4, Q)
/// maximising Q(fixed ∪ {(alpha4, tau4)}) over tau4 in [lo, hi], by dense sampling (4001
/// uniform samples including both ends) followed by golden-section refinement on the
/// neighbouring brackets of the best three samples, then also trying the bracket ends.
/// If every sample has Q == 0, return (f64::NAN, 0.0).
///
/// Accuracy notes. Q is 1-Lipschitz in tau4 (moving one point by d moves the hull by at most d
/// in Hausdorff distance), so (a) if every sample is 0, the true maximum is below
/// (hi - lo) / (2 * 4000); (b) the best sample is within (hi - lo) / 8000 of the true maximum
/// even before refinement. Q is also quasi-concave in tau4 (for r > 0, {tau4 : Q >= r} is an
/// intersection of half-lines, one per direction u), so the maximiser lies in a bracket next to
/// the best sample and golden-section search on those brackets converges to it.
pub fn best_fourth(fixed: [(f64, f64); 3], alpha4: f64, lo: f64, hi: f64) -> (f64, f64) {
    assert!(
        lo.is_finite() && hi.is_finite() && lo <= hi,
        "bad window [{lo}, {hi}]"
    );
    let ff = FourthFinger::new(fixed, alpha4);
    let f = |t: f64| ff.q(t);

    if lo == hi {
        let q = f(lo);
        return if q > 0.0 { (lo, q) } else { (f64::NAN, 0.0) };
    }

    let n = N_SAMPLES;
    let qs = sample_q(&ff, lo, hi, n);

    // Indices of the three best positive samples, best first (usize::MAX = none).
    let mut top = [usize::MAX; 3];
    let mut i = 0;
    while i <= n {
        let q = qs[i];
        if q > 0.0 {
            if top[0] == usize::MAX || q > qs[top[0]] {
                top = [i, top[0], top[1]];
            } else if top[1] == usize::MAX || q > qs[top[1]] {
                top = [top[0], i, top[1]];
            } else if top[2] == usize::MAX || q > qs[top[2]] {
                top[2] = i;
            }
        }
        i += 1;
    }
    if top[0] == usize::MAX {
        return (f64::NAN, 0.0);
    }

    let mut best_t = grid_point(lo, hi, n, top[0]);
    let mut best_q = qs[top[0]];

    // Brackets (cells [t_c, t_{c+1}]) next to each of the top samples, without repeats.
    let mut cells: Vec<usize> = Vec::with_capacity(6);
    for &i in &top {
        if i == usize::MAX {
            continue;
        }
        if i > 0 && !cells.contains(&(i - 1)) {
            cells.push(i - 1);
        }
        if i < n && !cells.contains(&i) {
            cells.push(i);
        }
    }
    for &c in &cells {
        let (a, b) = (grid_point(lo, hi, n, c), grid_point(lo, hi, n, c + 1));
        let (t, q) = golden_max(&f, a, b);
        for (t, q) in [(t, q), (a, qs[c]), (b, qs[c + 1])] {
            if q > best_q {
                best_q = q;
                best_t = t;
            }
        }
    }
    (best_t, best_q)
}

/// Golden-section search for the maximum of a unimodal `f` on [a, b] (at most 100 iterations,
/// stopping once the bracket is down to ~1e-14 relative); returns the best probe seen.
fn golden_max(f: &impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> (f64, f64) {
    const INV_PHI: f64 = 0.618_033_988_749_894_9; // (sqrt 5 - 1) / 2
    let tol = 1e-14 * (1.0 + a.abs() + b.abs());
    let mut x1 = b - INV_PHI * (b - a);
    let mut x2 = a + INV_PHI * (b - a);
    let mut f1 = f(x1);
    let mut f2 = f(x2);
    let (mut bt, mut bq) = if f1 >= f2 { (x1, f1) } else { (x2, f2) };
    let mut iter = 0;
    while iter < 100 && b - a > tol && x1 < x2 {
        iter += 1;
        if f1 < f2 {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + INV_PHI * (b - a);
            f2 = f(x2);
            if f2 > bq {
                bq = f2;
                bt = x2;
            }
        } else {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - INV_PHI * (b - a);
            f1 = f(x1);
            if f1 > bq {
                bq = f1;
                bt = x1;
            }
        }
    }
    (bt, bq)
}

/// Bisect for the boundary between a point with Q == 0 (`t_out`) and one with Q > 0 (`t_in`).
fn bisect_boundary(f: &impl Fn(f64) -> f64, mut t_out: f64, mut t_in: f64) -> f64 {
    for _ in 0..100 {
        let m = 0.5 * (t_out + t_in);
        if m == t_out || m == t_in {
            break;
        }
        if f(m) > 0.0 {
            t_in = m;
        } else {
            t_out = m;
        }
    }
    0.5 * (t_out + t_in)
}

/// The force-closure set of tau4 restricted to the window [lo, hi] (finite): the closure of
/// { tau4 : Q(fixed ∪ {(alpha4, tau4)}) > 0 }, found by sampling Q densely on the window and
/// bisecting each sign change ~100 times. Returns None when empty, Some((a, b)) otherwise.
/// If the sampling finds several disjoint runs (which theory says cannot happen: the set is an
/// interval), the hull of the runs is returned and a warning is printed to stderr.
/// An end equal to lo or hi means "the set extends at least to the window's end".
pub fn fc_window(fixed: [(f64, f64); 3], alpha4: f64, lo: f64, hi: f64) -> Option<(f64, f64)> {
    fc_runs(fixed, alpha4, lo, hi).map(|runs| {
        if runs.len() > 1 {
            eprintln!(
                "oracle::fc_window: {} disjoint force-closure runs found for fixed={fixed:?} \
                 alpha4={alpha4} window=[{lo}, {hi}]: {runs:?}; returning their hull",
                runs.len()
            );
        }
        (runs[0].0, runs[runs.len() - 1].1)
    })
}

/// All runs of Q > 0 found by sampling on [lo, hi], each refined by bisection.
fn fc_runs(fixed: [(f64, f64); 3], alpha4: f64, lo: f64, hi: f64) -> Option<Vec<(f64, f64)>> {
    assert!(
        lo.is_finite() && hi.is_finite() && lo <= hi,
        "bad window [{lo}, {hi}]"
    );
    let ff = FourthFinger::new(fixed, alpha4);
    let f = |t: f64| ff.q(t);
    if lo == hi {
        return if f(lo) > 0.0 {
            Some(vec![(lo, lo)])
        } else {
            None
        };
    }
    let n = N_SAMPLES;
    let qs = sample_q(&ff, lo, hi, n);
    let pos: Vec<bool> = qs.iter().map(|&q| q > 0.0).collect();
    let t = |i: usize| grid_point(lo, hi, n, i);
    let mut runs = Vec::new();
    let mut i = 0;
    while i <= n {
        if !pos[i] {
            i += 1;
            continue;
        }
        let start = i;
        while i < n && pos[i + 1] {
            i += 1;
        }
        let end = i;
        let a = if start == 0 {
            lo
        } else {
            bisect_boundary(&f, t(start - 1), t(start))
        };
        let b = if end == n {
            hi
        } else {
            bisect_boundary(&f, t(end + 1), t(end))
        };
        runs.push((a, b));
        i += 1;
    }
    if runs.is_empty() { None } else { Some(runs) }
}

#[cfg(test)]
#[allow(clippy::approx_constant)] // 1.5708 is the paper's (rounded) data, not a stand-in for π/2
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const TAU3: f64 = 2.0 * PI / 3.0;

    use crate::rng::Rng;

    /// Hand formula for the symmetric case: three wrenches at angles 0, 2π/3, 4π/3 with torque
    /// 1/2 (their plane z = 1/2 is at distance 1/2; the vertical faces through the fourth point
    /// straight below the third one are at distance 1/2 = inradius of the unit-circle triangle),
    /// plus (4π/3, -T). The face through wrenches 1, 2 and 4 contains the horizontal edge 1–2,
    /// which is at distance 1/2 from the torque axis in direction e = (cos π/3, sin π/3); in
    /// (e, z) coordinates the edge is the point (1/2, 1/2) and the fourth point is (-1, -T), so
    /// the line through them has outward normal ∝ (T + 1/2, -3/2) and offset
    /// (T - 1)/2 / sqrt((T + 1/2)^2 + 9/4). It is < 1/2, so it is Q for T > 1; Q = 0 for T <= 1.
    fn symmetric_expected(t: f64) -> f64 {
        let d = 0.5 * (t - 1.0) / ((t + 0.5).powi(2) + 2.25).sqrt();
        d.max(0.0)
    }

    fn symmetric_fixed() -> [(f64, f64); 3] {
        [(0.0, 0.5), (TAU3, 0.5), (2.0 * TAU3, 0.5)]
    }

    #[test]
    fn symmetric_tetrahedron_by_hand() {
        // T = 2: Q = 1/sqrt(34).
        let w = [
            (0.0, 0.5),
            (TAU3, 0.5),
            (2.0 * TAU3, 0.5),
            (2.0 * TAU3, -2.0),
        ];
        let q = quality(&w);
        assert!((q - 1.0 / 34f64.sqrt()).abs() < 1e-12, "q = {q}");
        for &t in &[0.0, 0.5, 1.0, 1.0 + 1e-6, 1.5, 2.0, 3.0, 10.0, 100.0] {
            let mut w = symmetric_fixed().to_vec();
            w.push((2.0 * TAU3, -t));
            let q = quality(&w);
            let e = symmetric_expected(t);
            assert!((q - e).abs() < 1e-12, "T = {t}: q = {q}, expected {e}");
            // tetrahedron path agrees
            let fp = fixed_points(symmetric_fixed());
            let q4v = q4(&fp, wrench(2.0 * TAU3, 0.0), -t);
            assert!((q4v - e).abs() < 1e-12, "T = {t}: q4 = {q4v}, expected {e}");
        }
    }

    #[test]
    fn symmetric_best_and_fc() {
        // Q increases with T, so the best on [-10, -1] is the window end -10.
        let (t, q) = best_fourth(symmetric_fixed(), 2.0 * TAU3, -10.0, -1.0);
        assert!((t + 10.0).abs() < 1e-12, "t = {t}");
        assert!((q - symmetric_expected(10.0)).abs() < 1e-12, "q = {q}");
        // Force closure iff tau4 < -1.
        let (a, b) = fc_window(symmetric_fixed(), 2.0 * TAU3, -10.0, 10.0).unwrap();
        assert_eq!(a, -10.0);
        assert!((b + 1.0).abs() < 1e-9, "b = {b}");
        assert_eq!(fc_window(symmetric_fixed(), 2.0 * TAU3, -0.9, 10.0), None);
        assert!(
            best_fourth(symmetric_fixed(), 2.0 * TAU3, -0.9, 10.0)
                .0
                .is_nan()
        );
        assert_eq!(
            best_fourth(symmetric_fixed(), 2.0 * TAU3, -0.9, 10.0).1,
            0.0
        );
    }

    #[test]
    fn triangular_prism_by_hand() {
        // Prism: Q = min(h, 1/2) — includes 4-point (non-triangular) facets.
        for &h in &[0.1, 0.3, 0.5, 0.7, 2.0] {
            let w: Vec<(f64, f64)> = (0..3)
                .flat_map(|k| [(k as f64 * TAU3, h), (k as f64 * TAU3, -h)])
                .collect();
            let q = quality(&w);
            assert!((q - h.min(0.5)).abs() < 1e-12, "h = {h}: q = {q}");
        }
        // Regular hexagon of directions, torques ±h: the side facets are at the hexagon's
        // inradius cos(π/6).
        let w: Vec<(f64, f64)> = (0..6)
            .flat_map(|k| [(k as f64 * PI / 3.0, 1.0), (k as f64 * PI / 3.0, -1.0)])
            .collect();
        let q = quality(&w);
        assert!((q - (PI / 6.0).cos()).abs() < 1e-12, "hexagon q = {q}");
    }

    #[test]
    fn paper_example_1() {
        let fixed = [(0.0, -0.2), (4.9574, 0.5), (2.7744, 1.0)];
        let (t, q) = best_fourth(fixed, 4.1123, -2.4630, -0.1609);
        eprintln!("example 1: best tau4 = {t:.6}, Q = {q:.6}");
        assert!((t + 2.4630).abs() < 2e-4, "t = {t}");
        assert!((q - 0.0383).abs() < 2e-4, "q = {q}");
        let (a, b) = fc_window(fixed, 4.1123, -100.0, 100.0).unwrap();
        eprintln!("example 1: fc on [-100, 100] = [{a:.6}, {b:.6}]");
        assert_eq!(a, -100.0);
        assert!((b + 1.7568).abs() < 2e-4, "b = {b}");
    }

    #[test]
    fn paper_example_2() {
        let fixed = [(0.0, 0.2), (2.7744, 1.0), (1.5708, 0.4)];
        let (t, q) = best_fourth(fixed, 4.1123, -2.4630, -0.1609);
        eprintln!("example 2: best tau4 = {t:.6}, Q = {q:.6}");
        assert!((t + 0.9386).abs() < 2e-4, "t = {t}");
        assert!((q - 0.1674).abs() < 2e-4, "q = {q}");
        let (a, b) = fc_window(fixed, 4.1123, -100.0, 100.0).unwrap();
        eprintln!("example 2: fc on [-100, 100] = [{a:.6}, {b:.6}]");
        assert!((a + 2.8409).abs() < 2e-4, "a = {a}");
        assert!((b + 0.4430).abs() < 2e-4, "b = {b}");
        let runs = fc_runs(fixed, 4.1123, -100.0, 100.0).unwrap();
        assert_eq!(runs.len(), 1);
    }

    #[test]
    fn degenerate_sets_give_zero() {
        // n = 1, 2, 3
        assert_eq!(quality(&[(0.3, 0.1)]), 0.0);
        assert_eq!(quality(&[(0.3, 0.1), (2.0, -0.5)]), 0.0);
        assert_eq!(quality(&[(0.0, 0.1), (2.0, -0.5), (4.0, 0.3)]), 0.0);
        // all coplanar: tau = 0 (plane through the origin)
        let w: Vec<(f64, f64)> = (0..8).map(|k| (k as f64 * 0.8, 0.0)).collect();
        assert_eq!(quality(&w), 0.0);
        // all coplanar, plane not through the origin: tau = alpha-independent affine in cos
        let w: Vec<(f64, f64)> = (0..7)
            .map(|k| (k as f64, 0.3 + 0.5 * (k as f64).cos()))
            .collect();
        assert_eq!(quality(&w), 0.0);
        // tetra path on a coplanar quadruple
        let fp = fixed_points([(0.0, 0.0), (2.0, 0.0), (4.0, 0.0)]);
        assert_eq!(q4(&fp, wrench(5.0, 0.0), 0.0), 0.0);
        // all collinear / coincident
        assert_eq!(quality(&[(1.0, 0.5); 6]), 0.0);
        let w = [(0.0, 0.0), (0.0, 1.0), (0.0, -1.0), (0.0, 2.0)];
        assert_eq!(quality(&w), 0.0);
        // origin outside: all forces in a half-plane
        let w = [(0.1, 1.0), (0.5, -1.0), (1.0, 0.7), (1.4, -0.3), (0.8, 0.0)];
        assert_eq!(quality(&w), 0.0);
        // origin outside: all torques positive
        let w = [(0.0, 0.5), (TAU3, 0.5), (2.0 * TAU3, 0.5), (1.0, 0.2)];
        assert_eq!(quality(&w), 0.0);
        // origin exactly on a facet (the T = 1 symmetric case)
        let w = [
            (0.0, 0.5),
            (TAU3, 0.5),
            (2.0 * TAU3, 0.5),
            (2.0 * TAU3, -1.0),
        ];
        assert!(quality(&w) < 1e-15);
    }

    #[test]
    fn repeated_points_do_not_break_it() {
        let base = [
            (0.0, 0.5),
            (TAU3, 0.5),
            (2.0 * TAU3, 0.5),
            (2.0 * TAU3, -2.0),
        ];
        let q0 = quality(&base);
        let mut w = base.to_vec();
        w.extend_from_slice(&base);
        w.push(base[0]);
        w.push(base[3]);
        let q = quality(&w);
        assert!((q - q0).abs() < 1e-12, "{q} vs {q0}");
        // a point on the hull's edge between the third and fourth wrenches changes nothing
        w.push((2.0 * TAU3, -1.0));
        let q = quality(&w);
        assert!((q - q0).abs() < 1e-12, "{q} vs {q0}");
    }

    #[test]
    fn permutation_invariance() {
        let mut rng = Rng::new(0x9e37_79b9_7f4a_7c15);
        for _ in 0..200 {
            let n = 4 + (rng.unit() * 5.0) as usize; // 4..=8
            let w: Vec<(f64, f64)> = (0..n)
                .map(|_| (rng.range(0.0, 2.0 * PI), rng.range(-1.5, 1.5)))
                .collect();
            let q = quality(&w);
            // all rotations and the reversal, plus a few random shuffles
            for r in 0..n {
                let mut v = w.clone();
                v.rotate_left(r);
                assert!((quality(&v) - q).abs() < 1e-12);
                v.reverse();
                assert!((quality(&v) - q).abs() < 1e-12);
            }
            for _ in 0..5 {
                let mut v = w.clone();
                for i in (1..n).rev() {
                    let j = (rng.unit() * (i + 1) as f64) as usize;
                    v.swap(i, j.min(i));
                }
                assert!((quality(&v) - q).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn tetra_path_matches_general_enumeration() {
        let mut rng = Rng::new(12345);
        let mut positive = 0;
        for _ in 0..20000 {
            let w: Vec<(f64, f64)> = (0..4)
                .map(|_| (rng.range(0.0, 2.0 * PI), rng.range(-2.0, 2.0)))
                .collect();
            let fp = fixed_points([w[0], w[1], w[2]]);
            let a = q4(&fp, wrench(w[3].0, 0.0), w[3].1);
            let b = quality(&w);
            let c = FourthFinger::new([w[0], w[1], w[2]], w[3].0).q(w[3].1);
            assert!((a - b).abs() < 1e-12, "{w:?}: tetra {a} vs general {b}");
            assert!(
                (c - b).abs() < 1e-12,
                "{w:?}: fast tetra {c} vs general {b}"
            );
            if b > 0.0 {
                positive += 1;
            }
        }
        assert!(positive > 500, "too few force-closure samples: {positive}");
    }

    /// Support function h(u) = max_i u·w_i of a point set, for unit u.
    fn support(p: &[V3], u: V3) -> f64 {
        p.iter()
            .map(|&q| dot(u, q))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Q from the definition max(0, min over unit u of h(u)), by a different route from
    /// `quality`: no facet classification, no tolerances — just h evaluated at candidate
    /// directions ±(unit normal of every non-degenerate triple). Each value is h at a unit u,
    /// so an upper bound on min h; the min of h on the sphere is attained at a facet normal
    /// (or is negative at one), so the minimum over the candidates is exact.
    fn q_support_candidates(w: &[(f64, f64)]) -> f64 {
        let p: Vec<V3> = w.iter().map(|&(a, t)| wrench(a, t)).collect();
        let mut best = f64::INFINITY;
        for i in 0..p.len() {
            for j in 0..p.len() {
                for k in 0..p.len() {
                    let c = cross(sub(p[j], p[i]), sub(p[k], p[i]));
                    let l = norm(c);
                    if l > 1e-9 {
                        best = best.min(support(&p, [c[0] / l, c[1] / l, c[2] / l]));
                    }
                }
            }
        }
        best.max(0.0)
    }

    #[test]
    fn general_enumeration_matches_support_function_definition() {
        let mut rng = Rng::new(777);
        let mut n_pos = 0;
        for _ in 0..300 {
            let n = 4 + (rng.unit() * 7.0) as usize; // 4..=10
            let w: Vec<(f64, f64)> = (0..n)
                .map(|_| (rng.range(0.0, 2.0 * PI), rng.range(-1.0, 1.0)))
                .collect();
            let q = quality(&w);
            let qc = q_support_candidates(&w);
            assert!(
                (q - qc).abs() < 1e-12,
                "{w:?}: enumerated {q} vs candidates {qc}"
            );
            // and, when Q > 0, h(u) >= Q for random unit u (the ball of radius Q is inside the
            // hull)
            let p: Vec<V3> = w.iter().map(|&(a, t)| wrench(a, t)).collect();
            for _ in 0..200 {
                let z = rng.range(-1.0, 1.0);
                let ph = rng.range(0.0, 2.0 * PI);
                let r = (1.0 - z * z).sqrt();
                let u = [r * ph.cos(), r * ph.sin(), z];
                assert!(
                    q == 0.0 || support(&p, u) >= q - 1e-12,
                    "{w:?}: h({u:?}) = {} < Q = {q}",
                    support(&p, u)
                );
            }
            if q > 0.0 {
                n_pos += 1;
            }
        }
        assert!(n_pos >= 30, "only {n_pos} cases with Q > 0");
    }

    #[test]
    fn best_fourth_consistent_with_sampling_and_fc() {
        let mut rng = Rng::new(4242);
        let mut checked = 0;
        for _ in 0..300 {
            let fixed = [
                (rng.range(0.0, 2.0 * PI), rng.range(-1.5, 1.5)),
                (rng.range(0.0, 2.0 * PI), rng.range(-1.5, 1.5)),
                (rng.range(0.0, 2.0 * PI), rng.range(-1.5, 1.5)),
            ];
            let alpha4 = rng.range(0.0, 2.0 * PI);
            let lo = rng.range(-4.0, 1.0);
            let hi = lo + rng.range(0.0, 4.0);
            let (t, q) = best_fourth(fixed, alpha4, lo, hi);
            let fc = fc_window(fixed, alpha4, lo, hi);
            match fc {
                None => {
                    assert!(t.is_nan() && q == 0.0);
                }
                Some((a, b)) => {
                    checked += 1;
                    assert!(q > 0.0 && t >= a - 1e-9 && t <= b + 1e-9);
                    // value matches the general enumeration at the returned point
                    let mut w = fixed.to_vec();
                    w.push((alpha4, t));
                    assert!((quality(&w) - q).abs() < 1e-12);
                    // On an independent grid (general enumeration): nothing beats the returned
                    // maximum, Q is 1-Lipschitz in tau4, and Q is unimodal (rises then falls).
                    let q_at = |s: f64| {
                        let mut w = fixed.to_vec();
                        w.push((alpha4, s));
                        quality(&w)
                    };
                    let m = 997;
                    let grid: Vec<(f64, f64)> = (0..=m)
                        .map(|k| {
                            let s = lo + (hi - lo) * k as f64 / m as f64;
                            (s, q_at(s))
                        })
                        .collect();
                    let mut falling = false;
                    for k in 0..=m {
                        assert!(grid[k].1 <= q + 1e-12);
                        if k > 0 {
                            let (ds, dq) = (grid[k].0 - grid[k - 1].0, grid[k].1 - grid[k - 1].1);
                            assert!(dq.abs() <= ds + 1e-12, "not 1-Lipschitz near {}", grid[k].0);
                            if dq < -1e-12 {
                                falling = true;
                            }
                            assert!(!(falling && dq > 1e-12), "not unimodal near {}", grid[k].0);
                        }
                    }
                    // The force-closure ends are sign changes of Q (where not a window end).
                    let e = 1e-9;
                    if a > lo {
                        assert!(q_at(a - e) == 0.0 && (b - a < 2.0 * e || q_at(a + e) > 0.0));
                    }
                    if b < hi {
                        assert!(q_at(b + e) == 0.0 && (b - a < 2.0 * e || q_at(b - e) > 0.0));
                    }
                    // a single run
                    assert_eq!(fc_runs(fixed, alpha4, lo, hi).unwrap().len(), 1);
                }
            }
        }
        assert!(checked > 20, "only {checked} force-closure cases");
    }

    #[test]
    fn degenerate_windows() {
        let fixed = [(0.0, 0.2), (2.7744, 1.0), (1.5708, 0.4)];
        // a one-point window
        let (t, q) = best_fourth(fixed, 4.1123, -0.9, -0.9);
        let mut w = fixed.to_vec();
        w.push((4.1123, -0.9));
        assert_eq!(t, -0.9);
        assert!((q - quality(&w)).abs() < 1e-12 && q > 0.0);
        assert_eq!(fc_window(fixed, 4.1123, -0.9, -0.9), Some((-0.9, -0.9)));
        assert_eq!(fc_window(fixed, 4.1123, 5.0, 5.0), None);
        assert!(best_fourth(fixed, 4.1123, 5.0, 5.0).0.is_nan());
        // a window entirely inside the force-closure set
        assert_eq!(fc_window(fixed, 4.1123, -2.0, -1.0), Some((-2.0, -1.0)));
        // a window entirely outside it
        assert_eq!(fc_window(fixed, 4.1123, -0.4, 3.0), None);
        // degenerate fixed triple (two equal wrenches): never force closure
        let bad = [(1.0, 0.3), (1.0, 0.3), (4.0, -0.2)];
        assert_eq!(fc_window(bad, 2.5, -5.0, 5.0), None);
        assert_eq!(best_fourth(bad, 2.5, -5.0, 5.0).1, 0.0);
    }
}
