//! An independent brute-force reference ("synthetic oracle") for four-finger frictionless
//! grasps of planar polygons, written from the problem statement only (std only, shares no
//! code with the crate under test).
//!
//! Model: a finger at boundary point `p` of edge `e` pushes along the inward unit normal `n_e`;
//! its wrench is `(n_x, n_y, ((p - c) x n_e) / lambda)`. The Ferrari–Canny quality `Q` of four
//! wrenches is the radius of the largest origin-centred ball inside their convex hull in R^3
//! (0 if the origin is not strictly inside, including flat hulls).
//!
//! Observation used by the search (not by the quality functions): along an edge the force part
//! of the wrench is constant and the torque is affine in the edge fraction `at`, so every finger
//! slides on a vertical segment of wrench space.
//!
//! Search (`best_grasp`): every multiset of four usable edges (repetition allowed) whose normals
//! can positively span the plane (sorted by angle, no gap >= pi — a necessary condition only);
//! on each a uniform `grid^4` scan (with `k_i <= k_j` for fingers sharing an edge, as permuting
//! them does not change Q) ranked by the signed objective `F` (the smallest signed face
//! distance; `F > 0` iff the origin is strictly inside, and then `F = Q`, so infeasible grid
//! points still carry a useful signal). The best 3 grid points per multiset are refined, each
//! stage accepting only improvements of the true objective:
//! 1. coordinate-wise golden section (each finger over its whole usable range, then over a
//!    one-grid-step bracket), up to 3 rounds;
//! 2. a compass pattern search with shrinking steps down to 1e-12 (relative to the range);
//! 3. continuation on the soft-min `-ln(sum exp(-beta s_i)) / beta`, beta = 1e2 .. 1e8, by a
//!    projected Newton method with exact face-distance derivatives (the max-min optimum sits on
//!    kinks/ridges where the coordinate searches of 1.–2. stall);
//! 4. Newton's method on the KKT system `s_i(x) = t (i active), sum lambda_i grad s_i = 0 (free
//!    coordinates), sum lambda_i = 1`, for every subset of the near-active faces and with the
//!    coordinates at (or within 1e-6 / 1e-3 of) a bound held there — this nails the optimum
//!    to ~1e-15;
//! 5. a last short pattern search.
#![allow(dead_code, clippy::needless_range_loop)]

use std::f64::consts::PI;

/// The length that turns torques into the same units as forces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Lambda {
    /// A given length (> 0).
    Value(f64),
    /// The radius of gyration about the area centroid, `sqrt(J / A)`.
    Gyration,
}

// ---------------------------------------------------------------------------------------------
// small vector helpers
// ---------------------------------------------------------------------------------------------

#[inline(always)]
fn cross3(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
fn dot3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
fn sub3(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline(always)]
fn norm2_3(a: &[f64; 3]) -> f64 {
    dot3(a, a)
}

// ---------------------------------------------------------------------------------------------
// polygon geometry
// ---------------------------------------------------------------------------------------------

/// Signed area, area centroid and polar second moment about the centroid (all computed on the
/// vertices translated by the first vertex). Returns (signed area, centroid, J >= 0).
fn area_centroid_polar(v: &[[f64; 2]]) -> (f64, [f64; 2], f64) {
    let n = v.len();
    assert!(n >= 3, "polygon needs at least 3 vertices");
    let o = v[0];
    let mut a2 = 0.0; // twice the signed area
    let mut cx = 0.0;
    let mut cy = 0.0;
    let mut ixx = 0.0; // integral of y^2 (times 12, signed)
    let mut iyy = 0.0; // integral of x^2 (times 12, signed)
    for i in 0..n {
        let p = [v[i][0] - o[0], v[i][1] - o[1]];
        let q = [v[(i + 1) % n][0] - o[0], v[(i + 1) % n][1] - o[1]];
        let cr = p[0] * q[1] - q[0] * p[1];
        a2 += cr;
        cx += (p[0] + q[0]) * cr;
        cy += (p[1] + q[1]) * cr;
        ixx += (p[1] * p[1] + p[1] * q[1] + q[1] * q[1]) * cr;
        iyy += (p[0] * p[0] + p[0] * q[0] + q[0] * q[0]) * cr;
    }
    let area = 0.5 * a2;
    assert!(area != 0.0, "degenerate polygon (zero area)");
    let c_loc = [cx / (3.0 * a2), cy / (3.0 * a2)];
    // J about the local origin (signed like the area), then parallel-axis shift to the centroid.
    let j0 = (ixx + iyy) / 12.0;
    let jc = j0 - area * (c_loc[0] * c_loc[0] + c_loc[1] * c_loc[1]);
    let jc = (jc / area.signum()).max(0.0);
    (area, [c_loc[0] + o[0], c_loc[1] + o[1]], jc)
}

/// Area centroid of a simple polygon (either orientation).
pub fn centroid(v: &[[f64; 2]]) -> [f64; 2] {
    area_centroid_polar(v).1
}

/// Radius of gyration about the area centroid, `sqrt(J / A)`.
pub fn gyration_radius(v: &[[f64; 2]]) -> f64 {
    let (a, _, j) = area_centroid_polar(v);
    (j / a.abs()).sqrt()
}

/// One edge as seen by a finger: constant inward normal, torque affine in `at`
/// (`tau(at) = t0 + ts * at`), usable range `[lo, hi]` of `at`.
#[derive(Clone, Copy, Debug)]
struct EdgeF {
    nx: f64,
    ny: f64,
    t0: f64,
    ts: f64,
    lo: f64,
    hi: f64,
    usable: bool,
}

impl EdgeF {
    #[inline(always)]
    fn wrench(&self, at: f64) -> [f64; 3] {
        [self.nx, self.ny, self.t0 + self.ts * at]
    }
}

fn edge_table(v: &[[f64; 2]], lambda: Lambda, center: Option<[f64; 2]>, margin: f64) -> Vec<EdgeF> {
    let n = v.len();
    let (area, cen, j) = area_centroid_polar(v);
    let lam = match lambda {
        Lambda::Value(l) => l,
        Lambda::Gyration => (j / area.abs()).sqrt(),
    };
    assert!(lam > 0.0 && lam.is_finite(), "lambda must be positive");
    let c = center.unwrap_or(cen);
    let o = v[0];
    let cl = [c[0] - o[0], c[1] - o[1]];
    let ccw = area > 0.0;
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let p = [v[i][0] - o[0], v[i][1] - o[1]];
        let q = [v[(i + 1) % n][0] - o[0], v[(i + 1) % n][1] - o[1]];
        let d = [q[0] - p[0], q[1] - p[1]];
        let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
        if len == 0.0 {
            out.push(EdgeF {
                nx: 0.0,
                ny: 0.0,
                t0: 0.0,
                ts: 0.0,
                lo: 0.0,
                hi: 0.0,
                usable: false,
            });
            continue;
        }
        // inward normal: left of the edge for CCW polygons, right for CW ones
        let (nx, ny) = if ccw {
            (-d[1] / len, d[0] / len)
        } else {
            (d[1] / len, -d[0] / len)
        };
        let r = [p[0] - cl[0], p[1] - cl[1]];
        let t0 = (r[0] * ny - r[1] * nx) / lam;
        let ts = (d[0] * ny - d[1] * nx) / lam;
        let usable = len >= 2.0 * margin;
        let (lo, hi) = if usable {
            (margin / len, 1.0 - margin / len)
        } else {
            (0.0, 0.0)
        };
        let (lo, hi) = if lo > hi { (0.5, 0.5) } else { (lo, hi) };
        out.push(EdgeF {
            nx,
            ny,
            t0,
            ts,
            lo,
            hi,
            usable,
        });
    }
    out
}

// ---------------------------------------------------------------------------------------------
// quality of wrench sets
// ---------------------------------------------------------------------------------------------

/// Signed face distances of the tetrahedron (a, b, c, d) seen from the origin, in the order of
/// the opposite vertex; positive means the origin is on the inner side. `None` for flat or
/// degenerate tetrahedra.
///
/// With mu = (det[b,c,d], -det[a,c,d], det[a,b,d], -det[a,b,c]) one has sum mu_i w_i = 0, so the
/// origin is strictly inside iff all mu_i share a strict sign, and the distance from the origin
/// to the face opposite w_i is |mu_i| / |face normal_i|.
#[inline(always)]
fn tet_faces(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], d: &[f64; 3]) -> Option<[f64; 4]> {
    let cd = cross3(c, d);
    let ab = cross3(a, b);
    let m = [dot3(b, &cd), -dot3(a, &cd), dot3(d, &ab), -dot3(c, &ab)];
    let vol = m[0] + m[1] + m[2] + m[3];
    if vol == 0.0 || !vol.is_finite() {
        return None;
    }
    let sg = vol.signum();
    let ba = sub3(b, a);
    let ca = sub3(c, a);
    let da = sub3(d, a);
    let cb = sub3(c, b);
    let db = sub3(d, b);
    let n = [
        norm2_3(&cross3(&cb, &db)),
        norm2_3(&cross3(&ca, &da)),
        norm2_3(&cross3(&ba, &da)),
        norm2_3(&cross3(&ba, &ca)),
    ];
    if n[0] == 0.0 || n[1] == 0.0 || n[2] == 0.0 || n[3] == 0.0 {
        return None;
    }
    Some([
        sg * m[0] / n[0].sqrt(),
        sg * m[1] / n[1].sqrt(),
        sg * m[2] / n[2].sqrt(),
        sg * m[3] / n[3].sqrt(),
    ])
}

/// The signed objective: min signed face distance (`> 0` iff the origin is strictly inside,
/// and then it equals Q); `-inf` for flat/degenerate tetrahedra.
#[inline(always)]
fn tet_signed(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], d: &[f64; 3]) -> f64 {
    match tet_faces(a, b, c, d) {
        Some(s) => s[0].min(s[1]).min(s[2]).min(s[3]),
        None => f64::NEG_INFINITY,
    }
}

/// Fast Ferrari–Canny quality of exactly four wrenches (tetrahedron path).
#[inline(always)]
fn tet_quality(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], d: &[f64; 3]) -> f64 {
    let cd = cross3(c, d);
    let ab = cross3(a, b);
    let m = [dot3(b, &cd), -dot3(a, &cd), dot3(d, &ab), -dot3(c, &ab)];
    let pos = m[0] > 0.0 && m[1] > 0.0 && m[2] > 0.0 && m[3] > 0.0;
    let neg = m[0] < 0.0 && m[1] < 0.0 && m[2] < 0.0 && m[3] < 0.0;
    if !(pos || neg) {
        return 0.0;
    }
    let ba = sub3(b, a);
    let ca = sub3(c, a);
    let da = sub3(d, a);
    let cb = sub3(c, b);
    let db = sub3(d, b);
    let n = [
        norm2_3(&cross3(&cb, &db)),
        norm2_3(&cross3(&ca, &da)),
        norm2_3(&cross3(&ba, &da)),
        norm2_3(&cross3(&ba, &ca)),
    ];
    let mut best = f64::INFINITY;
    for i in 0..4 {
        let r = m[i] * m[i] / n[i];
        if r < best {
            best = r;
        }
    }
    best.sqrt()
}

/// Ferrari–Canny quality of any set of wrenches in R^3 (general path): enumerate triples; a
/// triple's plane is a facet iff all other points lie on one side (relative tolerance 1e-12);
/// Q = min facet distance if the origin is strictly inside all facets, else 0; 0 for fewer
/// than 4 points and for coplanar (flat) sets.
pub fn wrench_quality(w: &[[f64; 3]]) -> f64 {
    let n = w.len();
    if n < 4 {
        return 0.0;
    }
    let mut ext: f64 = 0.0;
    for p in w {
        ext = ext.max(norm2_3(&sub3(p, &w[0])).sqrt());
    }
    if ext.is_nan() || ext <= 0.0 || !ext.is_finite() {
        return 0.0;
    }
    let mut q = f64::INFINITY;
    let mut found = false;
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                let nrm = cross3(&sub3(&w[j], &w[i]), &sub3(&w[k], &w[i]));
                let nn = norm2_3(&nrm).sqrt();
                if nn <= 1e-12 * ext * ext {
                    continue; // collinear triple
                }
                let tol = 1e-12 * nn * ext;
                let (mut pos, mut neg) = (false, false);
                for (l, p) in w.iter().enumerate() {
                    if l == i || l == j || l == k {
                        continue;
                    }
                    let s = dot3(&nrm, &sub3(p, &w[i]));
                    if s > tol {
                        pos = true;
                    } else if s < -tol {
                        neg = true;
                    }
                }
                if pos == neg {
                    continue; // both sides: not a facet; neither side: coplanar triple
                }
                found = true;
                let inner = if pos { 1.0 } else { -1.0 };
                let so = -dot3(&nrm, &w[i]) * inner / nn; // signed distance of the origin, inward
                if so.is_nan() || so <= 0.0 {
                    return 0.0;
                }
                q = q.min(so);
            }
        }
    }
    if found { q } else { 0.0 }
}

/// The wrench of a finger at `(edge, at)`.
pub fn contact_wrench(
    vertices: &[[f64; 2]],
    lambda: Lambda,
    center: Option<[f64; 2]>,
    edge: usize,
    at: f64,
) -> [f64; 3] {
    let t = edge_table(vertices, lambda, center, 0.0);
    t[edge].wrench(at)
}

/// Q of contacts given as (edge, at) — four contacts use the tetrahedron path, any other count
/// the general path. Margins are not checked here.
pub fn grasp_quality(
    vertices: &[[f64; 2]],
    lambda: Lambda,
    center: Option<[f64; 2]>,
    contacts: &[(usize, f64)],
) -> f64 {
    let t = edge_table(vertices, lambda, center, 0.0);
    let w: Vec<[f64; 3]> = contacts.iter().map(|&(e, at)| t[e].wrench(at)).collect();
    if w.len() == 4 {
        tet_quality(&w[0], &w[1], &w[2], &w[3])
    } else {
        wrench_quality(&w)
    }
}

// ---------------------------------------------------------------------------------------------
// search
// ---------------------------------------------------------------------------------------------

/// Can the four force directions positively span the plane? (Sorted by angle, no gap >= pi.)
fn positively_spanning(e: &[EdgeF; 4]) -> bool {
    let mut a: Vec<f64> = e.iter().map(|f| f.ny.atan2(f.nx)).collect();
    a.sort_by(|x, y| x.partial_cmp(y).unwrap());
    let mut gap = 2.0 * PI + a[0] - a[3];
    for i in 0..3 {
        gap = gap.max(a[i + 1] - a[i]);
    }
    gap < PI
}

struct Local<'a> {
    e: &'a [EdgeF; 4],
    evals: usize,
}

impl Local<'_> {
    #[inline(always)]
    fn faces(&mut self, x: &[f64; 4]) -> Option<[f64; 4]> {
        self.evals += 1;
        let e = self.e;
        tet_faces(
            &e[0].wrench(x[0]),
            &e[1].wrench(x[1]),
            &e[2].wrench(x[2]),
            &e[3].wrench(x[3]),
        )
    }
    #[inline(always)]
    fn f(&mut self, x: &[f64; 4]) -> f64 {
        match self.faces(x) {
            Some(s) => s[0].min(s[1]).min(s[2]).min(s[3]),
            None => f64::NEG_INFINITY,
        }
    }

    fn clamp(&self, j: usize, t: f64) -> f64 {
        t.max(self.e[j].lo).min(self.e[j].hi)
    }

    /// Golden-section maximisation of coordinate `j` over [a, b]; returns the best point seen.
    fn golden(
        &mut self,
        x: &[f64; 4],
        j: usize,
        mut a: f64,
        mut b: f64,
        iters: usize,
    ) -> (f64, f64) {
        const R: f64 = 0.618_033_988_749_894_9;
        let mut y = *x;
        let mut c = b - R * (b - a);
        let mut d = a + R * (b - a);
        y[j] = c;
        let mut fc = self.f(&y);
        y[j] = d;
        let mut fd = self.f(&y);
        for _ in 0..iters {
            if fc >= fd {
                b = d;
                d = c;
                fd = fc;
                c = b - R * (b - a);
                y[j] = c;
                fc = self.f(&y);
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + R * (b - a);
                y[j] = d;
                fd = self.f(&y);
            }
        }
        if fc >= fd { (c, fc) } else { (d, fd) }
    }

    /// Compass search with shrinking steps (relative to each coordinate's range), improvements only.
    /// On success the step doubles (up to its start value), on failure it halves; the number of
    /// sweeps is capped (narrow ridges are left to the Newton stages).
    fn pattern(&mut self, x: &mut [f64; 4], fx: &mut f64, s0: f64, s_min: f64) {
        let range: [f64; 4] = std::array::from_fn(|j| self.e[j].hi - self.e[j].lo);
        let mut s = s0;
        let mut sweeps = 0;
        while s > s_min && sweeps < 400 {
            sweeps += 1;
            let mut improved = false;
            for j in 0..4 {
                if range[j] <= 0.0 {
                    continue;
                }
                for sign in [1.0, -1.0] {
                    let mut y = *x;
                    y[j] = self.clamp(j, x[j] + sign * s * range[j]);
                    if y[j] == x[j] {
                        continue;
                    }
                    let fy = self.f(&y);
                    if fy > *fx {
                        *x = y;
                        *fx = fy;
                        improved = true;
                        break;
                    }
                }
            }
            if improved {
                s = (2.0 * s).min(s0);
            } else {
                s *= 0.5;
            }
        }
    }

    /// Maximise the soft-min `phi = -ln(sum_i exp(-beta s_i)) / beta` over the box by projected
    /// (Levenberg-regularised) Newton steps with a backtracking line search. Returns the
    /// soft-min weights at the final point (estimates of the face multipliers).
    fn softmin_ascent(&mut self, x: &mut [f64; 4], beta: f64, max_it: usize) -> Option<[f64; 4]> {
        let mut wts = [0.25; 4];
        for _ in 0..max_it {
            let fd = self.derivs(x)?;
            let (phi, w, g, h) = softmin_model(&fd, beta);
            wts = w;
            // free coordinates: not at a bound that the gradient pushes against
            let free: [bool; 4] = std::array::from_fn(|j| {
                let e = &self.e[j];
                e.hi > e.lo && !(x[j] <= e.lo && g[j] <= 0.0) && !(x[j] >= e.hi && g[j] >= 0.0)
            });
            let fi: Vec<usize> = (0..4).filter(|&j| free[j]).collect();
            if fi.is_empty() {
                break;
            }
            let k = fi.len();
            let hmax = fi
                .iter()
                .flat_map(|&a| fi.iter().map(move |&b| (a, b)))
                .fold(0.0f64, |m, (a, b)| m.max(h[a][b].abs()));
            let mut mu = 0.0;
            let mut dir = None;
            for _ in 0..40 {
                // solve (-H_FF + mu I) d = g_F by Cholesky
                let mut m = vec![vec![0.0; k]; k];
                for (r, &a) in fi.iter().enumerate() {
                    for (c, &b) in fi.iter().enumerate() {
                        m[r][c] = -h[a][b] + if r == c { mu } else { 0.0 };
                    }
                }
                let rhs: Vec<f64> = fi.iter().map(|&a| g[a]).collect();
                if let Some(d) = cholesky_solve(m, rhs) {
                    dir = Some(d);
                    break;
                }
                mu = if mu == 0.0 {
                    1e-10 * hmax.max(1e-300)
                } else {
                    mu * 10.0
                };
            }
            let dir = dir?;
            let gd: f64 = fi.iter().zip(&dir).map(|(&a, d)| g[a] * d).sum();
            if gd.is_nan() || gd <= 0.0 {
                break;
            }
            let mut alpha = 1.0;
            let mut moved = false;
            while alpha > 1e-12 {
                let mut y = *x;
                for (&a, d) in fi.iter().zip(&dir) {
                    y[a] = self.clamp(a, x[a] + alpha * d);
                }
                if y == *x {
                    break;
                }
                if let Some(s) = self.faces(&y)
                    && softmin_value(&s, beta) > phi
                {
                    *x = y;
                    moved = true;
                    break;
                }
                alpha *= 0.5;
            }
            if !moved {
                break;
            }
        }
        Some(wts)
    }

    /// Newton's method on the KKT system of `max t s.t. s_i(x) >= t (i in act), x_j fixed at
    /// its bound (fixed[j])`: unknowns (free x, t, multipliers). Returns the point if it
    /// converged inside the box.
    fn kkt_newton(
        &mut self,
        x0: &[f64; 4],
        lam0: &[f64; 4],
        act: &[bool; 4],
        fixed: &[bool; 4],
    ) -> Option<[f64; 4]> {
        let fi: Vec<usize> = (0..4)
            .filter(|&j| !fixed[j] && self.e[j].hi > self.e[j].lo)
            .collect();
        let ai: Vec<usize> = (0..4).filter(|&i| act[i]).collect();
        let (nf, na) = (fi.len(), ai.len());
        if na == 0 {
            return None;
        }
        let n = nf + 1 + na;
        let mut x = *x0;
        let s0 = self.faces(&x)?;
        let mut t = ai.iter().map(|&i| s0[i]).fold(f64::INFINITY, f64::min);
        let ls: f64 = ai.iter().map(|&i| lam0[i].max(0.0)).sum();
        let mut lam: Vec<f64> = ai
            .iter()
            .map(|&i| {
                if ls > 0.0 {
                    lam0[i].max(0.0) / ls
                } else {
                    1.0 / na as f64
                }
            })
            .collect();
        let mut converged = false;
        for _ in 0..40 {
            let fd = self.derivs(&x)?;
            let mut a = vec![vec![0.0f64; n + 1]; n];
            for (r, &i) in ai.iter().enumerate() {
                for (c, &j) in fi.iter().enumerate() {
                    a[r][c] = fd.g[i][j];
                }
                a[r][nf] = -1.0;
                a[r][n] = -(fd.s[i] - t);
            }
            for (r, &j) in fi.iter().enumerate() {
                let row = na + r;
                let mut res = 0.0;
                for (q, &i) in ai.iter().enumerate() {
                    res += lam[q] * fd.g[i][j];
                    a[row][nf + 1 + q] = fd.g[i][j];
                }
                for (c, &k) in fi.iter().enumerate() {
                    a[row][c] = ai.iter().zip(&lam).map(|(&i, l)| l * fd.h[i][j][k]).sum();
                }
                a[row][n] = -res;
            }
            let last = na + nf;
            for q in 0..na {
                a[last][nf + 1 + q] = 1.0;
            }
            a[last][n] = -(lam.iter().sum::<f64>() - 1.0);
            let delta = gauss_solve(a)?;
            let mut big: f64 = 0.0;
            for (c, &j) in fi.iter().enumerate() {
                x[j] += delta[c];
                big = big.max(delta[c].abs());
                let e = &self.e[j];
                let slack = 1e-12 * (e.hi - e.lo);
                if x[j] < e.lo - slack || x[j] > e.hi + slack || !x[j].is_finite() {
                    return None;
                }
                x[j] = self.clamp(j, x[j]);
            }
            t += delta[nf];
            for q in 0..na {
                lam[q] += delta[nf + 1 + q];
            }
            if big < 1e-15 {
                converged = true;
                break;
            }
        }
        if converged { Some(x) } else { None }
    }

    /// Exact first and second derivatives of the signed face distances.
    fn derivs(&mut self, x: &[f64; 4]) -> Option<FaceDerivs> {
        self.evals += 1;
        face_derivs(self.e, x)
    }

    /// Full local refinement from a start point.
    fn refine(&mut self, x0: [f64; 4], grid_step: f64) -> ([f64; 4], f64) {
        let mut x = x0;
        let mut fx = self.f(&x);
        // 1. coordinate-wise golden section (whole range, then a local bracket)
        for _round in 0..3 {
            let before = fx;
            for j in 0..4 {
                let (lo, hi) = (self.e[j].lo, self.e[j].hi);
                if hi <= lo {
                    continue;
                }
                let (t, ft) = self.golden(&x, j, lo, hi, 40);
                if ft > fx {
                    x[j] = t;
                    fx = ft;
                }
                let r = grid_step * (hi - lo);
                let (a, b) = ((x[j] - r).max(lo), (x[j] + r).min(hi));
                if b > a {
                    let (t, ft) = self.golden(&x, j, a, b, 36);
                    if ft > fx {
                        x[j] = t;
                        fx = ft;
                    }
                }
            }
            if fx <= before {
                break;
            }
        }
        // 2. compass pattern search
        self.pattern(&mut x, &mut fx, 0.5 * grid_step, 1e-12);
        // 3. soft-min continuation (projected Newton), accepted only if the true objective improves
        if fx > f64::NEG_INFINITY {
            let mut y = x;
            let mut wts = None;
            for beta in [1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8] {
                match self.softmin_ascent(&mut y, beta, 30) {
                    Some(w) => wts = Some(w),
                    None => break,
                }
            }
            let fy = self.f(&y);
            if fy > fx {
                x = y;
                fx = fy;
            }
            // 4. KKT Newton polish on the identified active set
            // (coordinates within `snap` of a bound are put on it and held there)
            if let Some(w) = wts {
                let mut tried: Vec<([bool; 4], [bool; 4])> = vec![];
                for snap in [0.0, 1e-6, 1e-3] {
                    let mut ys = y;
                    for j in 0..4 {
                        let e = &self.e[j];
                        let r = e.hi - e.lo;
                        if ys[j] - e.lo <= snap * r {
                            ys[j] = e.lo;
                        } else if e.hi - ys[j] <= snap * r {
                            ys[j] = e.hi;
                        }
                    }
                    let fixed: [bool; 4] =
                        std::array::from_fn(|j| ys[j] <= self.e[j].lo || ys[j] >= self.e[j].hi);
                    // every subset of the near-active faces (degenerate optima can have more
                    // active constraints than unknowns, making the full set's system singular)
                    let near: [bool; 4] = std::array::from_fn(|i| w[i] > 1e-10);
                    for mask in (1u32..16).rev() {
                        let act: [bool; 4] = std::array::from_fn(|i| mask & (1 << i) != 0);
                        if (0..4).any(|i| act[i] && !near[i]) || tried.contains(&(act, fixed)) {
                            continue;
                        }
                        tried.push((act, fixed));
                        if let Some(z) = self.kkt_newton(&ys, &w, &act, &fixed) {
                            let fz = self.f(&z);
                            if fz > fx {
                                x = z;
                                fx = fz;
                            }
                        }
                    }
                }
            }
        }
        // 5. a last short pattern search
        self.pattern(&mut x, &mut fx, 1e-6, 1e-12);
        (x, fx)
    }
}

/// Signed face distances with their gradients and Hessians with respect to the four `at`s.
struct FaceDerivs {
    s: [f64; 4],
    g: [[f64; 4]; 4],
    h: [[[f64; 4]; 4]; 4],
}

/// Each face distance is `mu / sqrt(N)` with `mu = det[p, q, r]` linear and
/// `N = |(q - p) x (r - p)|^2` quadratic in the torques, and the torques are affine in `at`.
fn face_derivs(e: &[EdgeF; 4], x: &[f64; 4]) -> Option<FaceDerivs> {
    let w: [[f64; 3]; 4] = std::array::from_fn(|j| e[j].wrench(x[j]));
    let sg = {
        let cd = cross3(&w[2], &w[3]);
        let ab = cross3(&w[0], &w[1]);
        let vol = dot3(&w[1], &cd) - dot3(&w[0], &cd) + dot3(&w[3], &ab) - dot3(&w[2], &ab);
        if vol == 0.0 || !vol.is_finite() {
            return None;
        }
        vol.signum()
    };
    const FACES: [([usize; 3], f64); 4] = [
        ([1, 2, 3], 1.0),
        ([0, 2, 3], -1.0),
        ([0, 1, 3], 1.0),
        ([0, 1, 2], -1.0),
    ];
    let mut out = FaceDerivs {
        s: [0.0; 4],
        g: [[0.0; 4]; 4],
        h: [[[0.0; 4]; 4]; 4],
    };
    for (i, (idx, sgn)) in FACES.iter().enumerate() {
        let (p, q, r) = (&w[idx[0]], &w[idx[1]], &w[idx[2]]);
        let u = sub3(q, p);
        let v = sub3(r, p);
        let cx = u[1] * v[2] - u[2] * v[1];
        let cy = u[2] * v[0] - u[0] * v[2];
        let cz = u[0] * v[1] - u[1] * v[0];
        let nn = cx * cx + cy * cy + cz * cz;
        if nn == 0.0 {
            return None;
        }
        let mu = dot3(p, &cross3(q, r));
        let ts = [e[idx[0]].ts, e[idx[1]].ts, e[idx[2]].ts];
        // partial derivatives with respect to the torques of p, q, r, scaled to `at`
        let dcx = [(v[1] - u[1]) * ts[0], -v[1] * ts[1], u[1] * ts[2]];
        let dcy = [(u[0] - v[0]) * ts[0], v[0] * ts[1], -u[0] * ts[2]];
        let dmu = [
            (q[0] * r[1] - q[1] * r[0]) * ts[0],
            -(p[0] * r[1] - p[1] * r[0]) * ts[1],
            (p[0] * q[1] - p[1] * q[0]) * ts[2],
        ];
        let dn: [f64; 3] = std::array::from_fn(|k| 2.0 * (cx * dcx[k] + cy * dcy[k]));
        let sig = sg * sgn;
        let rn = 1.0 / nn.sqrt();
        let rn3 = rn * rn * rn;
        let rn5 = rn3 * rn * rn;
        out.s[i] = sig * mu * rn;
        for k in 0..3 {
            out.g[i][idx[k]] = sig * (dmu[k] * rn - 0.5 * mu * rn3 * dn[k]);
            for l in 0..3 {
                let d2n = 2.0 * (dcx[k] * dcx[l] + dcy[k] * dcy[l]);
                out.h[i][idx[k]][idx[l]] = sig
                    * (-0.5 * rn3 * (dmu[k] * dn[l] + dn[k] * dmu[l]) - 0.5 * mu * rn3 * d2n
                        + 0.75 * mu * rn5 * dn[k] * dn[l]);
            }
        }
    }
    Some(out)
}

fn softmin_value(s: &[f64; 4], beta: f64) -> f64 {
    let m = s[0].min(s[1]).min(s[2]).min(s[3]);
    let sum: f64 = s.iter().map(|&v| (-beta * (v - m)).exp()).sum();
    m - sum.ln() / beta
}

/// Soft-min value, weights, gradient and Hessian.
fn softmin_model(fd: &FaceDerivs, beta: f64) -> (f64, [f64; 4], [f64; 4], [[f64; 4]; 4]) {
    let s = &fd.s;
    let m = s[0].min(s[1]).min(s[2]).min(s[3]);
    let mut w: [f64; 4] = std::array::from_fn(|i| (-beta * (s[i] - m)).exp());
    let sum: f64 = w.iter().sum();
    for v in w.iter_mut() {
        *v /= sum;
    }
    let phi = m - sum.ln() / beta;
    let g: [f64; 4] = std::array::from_fn(|j| (0..4).map(|i| w[i] * fd.g[i][j]).sum());
    let h: [[f64; 4]; 4] = std::array::from_fn(|j| {
        std::array::from_fn(|k| {
            let mut v = 0.0;
            for i in 0..4 {
                v += w[i] * (fd.h[i][j][k] - beta * fd.g[i][j] * fd.g[i][k]);
            }
            v + beta * g[j] * g[k]
        })
    });
    (phi, w, g, h)
}

/// Solve a symmetric positive definite system; `None` if not positive definite.
fn cholesky_solve(mut m: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for j in 0..n {
        let mut d = m[j][j];
        for k in 0..j {
            d -= m[j][k] * m[j][k];
        }
        if d.is_nan() || d <= 0.0 {
            return None;
        }
        let d = d.sqrt();
        m[j][j] = d;
        for i in j + 1..n {
            let mut v = m[i][j];
            for k in 0..j {
                v -= m[i][k] * m[j][k];
            }
            m[i][j] = v / d;
        }
    }
    for i in 0..n {
        let mut v = b[i];
        for k in 0..i {
            v -= m[i][k] * b[k];
        }
        b[i] = v / m[i][i];
    }
    for i in (0..n).rev() {
        let mut v = b[i];
        for k in i + 1..n {
            v -= m[k][i] * b[k];
        }
        b[i] = v / m[i][i];
    }
    Some(b)
}

/// Gaussian elimination with partial pivoting on an augmented matrix `[A | b]`; `None` if
/// (numerically) singular.
fn gauss_solve(mut a: Vec<Vec<f64>>) -> Option<Vec<f64>> {
    let n = a.len();
    let scale = a
        .iter()
        .flat_map(|r| r[..n].iter())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    if scale.is_nan() || scale <= 0.0 {
        return None;
    }
    for col in 0..n {
        let piv =
            (col..n).max_by(|&p, &q| a[p][col].abs().partial_cmp(&a[q][col].abs()).unwrap())?;
        let p = a[piv][col].abs();
        if p.is_nan() || p <= 1e-13 * scale {
            return None;
        }
        a.swap(col, piv);
        for r in col + 1..n {
            let f = a[r][col] / a[col][col];
            if f != 0.0 {
                for c in col..=n {
                    a[r][c] -= f * a[col][c];
                }
            }
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let mut v = a[i][n];
        for k in i + 1..n {
            v -= a[i][k] * x[k];
        }
        x[i] = v / a[i][i];
    }
    if x.iter().all(|v| v.is_finite()) {
        Some(x)
    } else {
        None
    }
}

/// Best placement found by brute force: `(Q, [(edge, at); 4])` (see the module docs for the
/// method). `grid` is the number of scan positions per finger (>= 2; 1 means the midpoint).
/// If nothing positive is found the result is `(0.0, ..)` with the best signed-objective
/// placement (or `[(0, 0.5); 4]` when no edge is usable).
pub fn best_grasp(
    vertices: &[[f64; 2]],
    lambda: Lambda,
    center: Option<[f64; 2]>,
    margin: f64,
    grid: usize,
) -> (f64, [(usize, f64); 4]) {
    best_grasp_starts(vertices, lambda, center, margin, grid, 3)
}

/// `best_grasp` with a chosen number of refined grid starts per multiset.
pub fn best_grasp_starts(
    vertices: &[[f64; 2]],
    lambda: Lambda,
    center: Option<[f64; 2]>,
    margin: f64,
    grid: usize,
    starts: usize,
) -> (f64, [(usize, f64); 4]) {
    let tab = edge_table(vertices, lambda, center, margin);
    let usable: Vec<usize> = (0..tab.len()).filter(|&i| tab[i].usable).collect();
    let g = grid.max(1);
    let frac = |k: usize| {
        if g == 1 {
            0.5
        } else {
            k as f64 / (g - 1) as f64
        }
    };
    let grid_step = if g == 1 { 0.5 } else { 1.0 / (g - 1) as f64 };
    // per edge: grid positions and wrenches
    let pos: Vec<Vec<f64>> = tab
        .iter()
        .map(|e| (0..g).map(|k| e.lo + (e.hi - e.lo) * frac(k)).collect())
        .collect();
    let wr: Vec<Vec<[f64; 3]>> = (0..tab.len())
        .map(|i| pos[i].iter().map(|&t| tab[i].wrench(t)).collect())
        .collect();

    let mut best_f = f64::NEG_INFINITY;
    let mut best_c = [(0usize, 0.5f64); 4];
    if let Some(&u0) = usable.first() {
        best_c = [(u0, pos[u0][0]); 4];
    }
    let nu = usable.len();
    let starts = starts.max(1);
    let mut vals = vec![f64::NEG_INFINITY; g * g * g * g];
    for i0 in 0..nu {
        for i1 in i0..nu {
            for i2 in i1..nu {
                for i3 in i2..nu {
                    let ed = [usable[i0], usable[i1], usable[i2], usable[i3]];
                    let ef = [tab[ed[0]], tab[ed[1]], tab[ed[2]], tab[ed[3]]];
                    if !positively_spanning(&ef) {
                        continue;
                    }
                    // grid scan of the signed objective (canonical tuples only: k's of fingers
                    // sharing an edge are non-decreasing)
                    let (w0, w1, w2, w3) = (&wr[ed[0]], &wr[ed[1]], &wr[ed[2]], &wr[ed[3]]);
                    let at = |k: &[usize; 4]| ((k[0] * g + k[1]) * g + k[2]) * g + k[3];
                    for k0 in 0..g {
                        let s1 = if ed[1] == ed[0] { k0 } else { 0 };
                        for k1 in s1..g {
                            let s2 = if ed[2] == ed[1] { k1 } else { 0 };
                            for k2 in s2..g {
                                let s3 = if ed[3] == ed[2] { k2 } else { 0 };
                                for k3 in s3..g {
                                    vals[at(&[k0, k1, k2, k3])] =
                                        tet_signed(&w0[k0], &w1[k1], &w2[k2], &w3[k3]);
                                }
                            }
                        }
                    }
                    // starts: the best `starts` grid points that are local maxima with respect
                    // to their axis neighbours, with distinct values (diverse peaks rather than
                    // one peak's neighbours)
                    let canon = |mut k: [usize; 4]| {
                        for _ in 0..3 {
                            for j in 0..3 {
                                if ed[j] == ed[j + 1] && k[j] > k[j + 1] {
                                    k.swap(j, j + 1);
                                }
                            }
                        }
                        k
                    };
                    let mut top: Vec<(f64, [usize; 4])> = vec![(f64::NEG_INFINITY, [0; 4]); starts];
                    for k0 in 0..g {
                        let s1 = if ed[1] == ed[0] { k0 } else { 0 };
                        for k1 in s1..g {
                            let s2 = if ed[2] == ed[1] { k1 } else { 0 };
                            for k2 in s2..g {
                                let s3 = if ed[3] == ed[2] { k2 } else { 0 };
                                for k3 in s3..g {
                                    let k = [k0, k1, k2, k3];
                                    let f = vals[at(&k)];
                                    if f <= top[starts - 1].0 {
                                        continue;
                                    }
                                    let mut is_max = true;
                                    'nb: for j in 0..4 {
                                        for up in [false, true] {
                                            let mut kk = k;
                                            if up && k[j] + 1 < g {
                                                kk[j] += 1;
                                            } else if !up && k[j] > 0 {
                                                kk[j] -= 1;
                                            } else {
                                                continue;
                                            }
                                            if vals[at(&canon(kk))] > f {
                                                is_max = false;
                                                break 'nb;
                                            }
                                        }
                                    }
                                    // equal values are one plateau (or symmetric copies,
                                    // which refine to the same Q): keep one of them
                                    if !is_max
                                        || top.iter().any(|t| (t.0 - f).abs() <= 1e-12 * f.abs())
                                    {
                                        continue;
                                    }
                                    let mut p = starts - 1;
                                    while p > 0 && top[p - 1].0 < f {
                                        top[p] = top[p - 1];
                                        p -= 1;
                                    }
                                    top[p] = (f, k);
                                }
                            }
                        }
                    }
                    let mut loc = Local { e: &ef, evals: 0 };
                    for &(f, k) in &top {
                        if f == f64::NEG_INFINITY {
                            continue;
                        }
                        let x0: [f64; 4] = std::array::from_fn(|j| pos[ed[j]][k[j]]);
                        let (x, fx) = loc.refine(x0, grid_step);
                        if fx > best_f {
                            best_f = fx;
                            best_c = std::array::from_fn(|j| (ed[j], x[j]));
                        }
                    }
                }
            }
        }
    }
    (best_f.max(0.0), best_c)
}

// ---------------------------------------------------------------------------------------------
// random polygons
// ---------------------------------------------------------------------------------------------

use crate::rng::Rng as SmRng;

/// Random simple polygon, counter-clockwise, deterministic in `seed`: `n` sorted random angles
/// around the origin (consecutive gaps in [min(0.05, pi/n), pi - 0.05]) with radius 1 when
/// `convex` (a convex polygon inscribed in the unit circle) or random radii in [0.4, 1.0]
/// otherwise (star-shaped about the origin, non-convex in general); then a random rotation,
/// scale in [0.5, 2] and translation in [-3, 3]^2.
pub fn random_polygon(seed: u64, n: usize, convex: bool) -> Vec<[f64; 2]> {
    assert!(n >= 3);
    let mut rng = SmRng::new(seed ^ 0x005E_ED0F_5A17_0000 ^ ((n as u64) << 48) ^ (convex as u64));
    let min_gap = 0.05f64.min(PI / n as f64);
    let angles = loop {
        let mut a: Vec<f64> = (0..n).map(|_| rng.range(0.0, 2.0 * PI)).collect();
        a.sort_by(|x, y| x.partial_cmp(y).unwrap());
        let mut lo = 2.0 * PI + a[0] - a[n - 1];
        let mut hi = lo;
        for i in 0..n - 1 {
            let gp = a[i + 1] - a[i];
            lo = lo.min(gp);
            hi = hi.max(gp);
        }
        if lo >= min_gap && hi <= PI - 0.05 {
            break a;
        }
    };
    let rot = rng.range(0.0, 2.0 * PI);
    let scale = rng.range(0.5, 2.0);
    let t = [rng.range(-3.0, 3.0), rng.range(-3.0, 3.0)];
    let (sn, cs) = rot.sin_cos();
    angles
        .iter()
        .map(|&a| {
            let r = if convex { 1.0 } else { rng.range(0.4, 1.0) };
            let (y, x) = (r * a.sin(), r * a.cos());
            [
                scale * (cs * x - sn * y) + t[0],
                scale * (sn * x + cs * y) + t[1],
            ]
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// tests of the oracle itself
// ---------------------------------------------------------------------------------------------

#[cfg(test)]
mod tests {
    use super::*;

    const SQUARE: [[f64; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];

    fn regular(n: usize, r: f64) -> Vec<[f64; 2]> {
        (0..n)
            .map(|k| {
                let a = 2.0 * PI * k as f64 / n as f64;
                [r * a.cos(), r * a.sin()]
            })
            .collect()
    }

    #[test]
    fn geometry_basics() {
        let c = centroid(&SQUARE);
        assert!((c[0] - 0.5).abs() < 1e-15 && (c[1] - 0.5).abs() < 1e-15);
        assert!((gyration_radius(&SQUARE) - (1.0f64 / 6.0).sqrt()).abs() < 1e-15);
        // L-bracket: area 3, centroid (5/6, 5/6)
        let l = [
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ];
        let c = centroid(&l);
        assert!((c[0] - 5.0 / 6.0).abs() < 1e-14 && (c[1] - 5.0 / 6.0).abs() < 1e-14);
        // J about the centroid: sum over the three unit squares of (1/6 + d^2)
        let d2 = |x: f64, y: f64| (x - 5.0 / 6.0).powi(2) + (y - 5.0 / 6.0).powi(2);
        let j = 3.0 / 6.0 + d2(0.5, 0.5) + d2(1.5, 0.5) + d2(0.5, 1.5);
        assert!((gyration_radius(&l) - (j / 3.0).sqrt()).abs() < 1e-14);
        // inward normals, both orientations
        for v in [
            SQUARE.to_vec(),
            SQUARE.iter().rev().copied().collect::<Vec<_>>(),
        ] {
            let w = contact_wrench(&v, Lambda::Value(1.0), None, 0, 0.5);
            let mid = [(v[0][0] + v[1][0]) / 2.0, (v[0][1] + v[1][1]) / 2.0];
            let probe = [mid[0] + 0.1 * w[0], mid[1] + 0.1 * w[1]];
            assert!(probe[0] > 0.0 && probe[0] < 1.0 && probe[1] > 0.0 && probe[1] < 1.0);
            assert!(w[2].abs() < 1e-15);
        }
    }

    #[test]
    fn wrench_quality_known_shapes() {
        // cube (+-1)^3: the inscribed ball has radius 1
        let mut cube = vec![];
        for s in 0..8 {
            cube.push([
                if s & 1 == 0 { -1.0 } else { 1.0 },
                if s & 2 == 0 { -1.0 } else { 1.0 },
                if s & 4 == 0 { -1.0 } else { 1.0 },
            ]);
        }
        assert!((wrench_quality(&cube) - 1.0).abs() < 1e-15);
        // octahedron +-e_i: 1/sqrt(3)
        let oct = [
            [1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
        ];
        assert!((wrench_quality(&oct) - 1.0 / 3f64.sqrt()).abs() < 1e-15);
        // regular tetrahedron with vertices at distance 1: inradius 1/3
        let t = [
            [1.0, 1.0, 1.0],
            [1.0, -1.0, -1.0],
            [-1.0, 1.0, -1.0],
            [-1.0, -1.0, 1.0],
        ];
        let t: Vec<[f64; 3]> = t
            .iter()
            .map(|p| [p[0] / 3f64.sqrt(), p[1] / 3f64.sqrt(), p[2] / 3f64.sqrt()])
            .collect();
        assert!((wrench_quality(&t) - 1.0 / 3.0).abs() < 1e-15);
        assert!((tet_quality(&t[0], &t[1], &t[2], &t[3]) - 1.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn wrench_quality_degenerate_is_zero() {
        // fewer than four points
        assert_eq!(wrench_quality(&[]), 0.0);
        assert_eq!(
            wrench_quality(&[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [-1.0, -1.0, 0.0]]),
            0.0
        );
        // coplanar (flat) sets, origin in the plane
        let flat = [
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.3, 0.2, 0.0],
        ];
        assert_eq!(wrench_quality(&flat), 0.0);
        assert_eq!(tet_quality(&flat[0], &flat[1], &flat[2], &flat[3]), 0.0);
        // all points equal / collinear
        assert_eq!(wrench_quality(&[[1.0, 2.0, 3.0]; 5]), 0.0);
        let col: Vec<[f64; 3]> = (0..5).map(|k| [k as f64 - 2.0, 0.0, 0.0]).collect();
        assert_eq!(wrench_quality(&col), 0.0);
        // origin outside
        let out = [
            [1.0, 0.0, 0.0],
            [2.0, 1.0, 0.0],
            [2.0, 0.0, 1.0],
            [3.0, 0.0, 0.0],
        ];
        assert_eq!(wrench_quality(&out), 0.0);
        assert_eq!(tet_quality(&out[0], &out[1], &out[2], &out[3]), 0.0);
        // origin exactly on a facet
        let on = [
            [1.0, 0.0, 0.0],
            [-1.0, 1.0, 0.0],
            [-1.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
        ];
        assert_eq!(wrench_quality(&on), 0.0);
        assert_eq!(tet_quality(&on[0], &on[1], &on[2], &on[3]), 0.0);
        // the same with an interior point and a duplicate: still on a facet
        let on2 = [on[0], on[1], on[2], on[3], [0.0, 0.0, 0.5], on[1]];
        assert_eq!(wrench_quality(&on2), 0.0);
        // a grasp with all four fingers on parallel edges only (forces in a line): flat hull
        let q = grasp_quality(
            &SQUARE,
            Lambda::Value(1.0),
            None,
            &[(0, 0.1), (0, 0.9), (2, 0.2), (2, 0.7)],
        );
        assert_eq!(q, 0.0);
    }

    #[test]
    fn wrench_quality_permutation_invariant_and_matches_tetra_path() {
        let mut rng = SmRng::new(7);
        let mut positive = 0;
        for _ in 0..300 {
            let n = 4 + (rng.next_u64() % 5) as usize;
            let mut w: Vec<[f64; 3]> = (0..n)
                .map(|_| {
                    [
                        rng.range(-1.0, 1.0),
                        rng.range(-1.0, 1.0),
                        rng.range(-1.0, 1.0),
                    ]
                })
                .collect();
            let q = wrench_quality(&w);
            if q > 0.0 {
                positive += 1;
            }
            if n == 4 {
                let qt = tet_quality(&w[0], &w[1], &w[2], &w[3]);
                assert!((q - qt).abs() <= 1e-13, "{q} vs {qt}");
                // all 24 permutations of the fast path
                let idx = [0usize, 1, 2, 3];
                for a in 0..4 {
                    for b in 0..4 {
                        for c in 0..4 {
                            for d in 0..4 {
                                let p = [idx[a], idx[b], idx[c], idx[d]];
                                let mut s = p.to_vec();
                                s.sort();
                                s.dedup();
                                if s.len() < 4 {
                                    continue;
                                }
                                let qp = tet_quality(&w[p[0]], &w[p[1]], &w[p[2]], &w[p[3]]);
                                assert!((qp - qt).abs() <= 1e-13);
                            }
                        }
                    }
                }
            }
            for _ in 0..5 {
                for i in (1..n).rev() {
                    let j = (rng.next_u64() % (i as u64 + 1)) as usize;
                    w.swap(i, j);
                }
                let qp = wrench_quality(&w);
                assert!((qp - q).abs() <= 1e-13, "{qp} vs {q}");
            }
            // adding the origin-side interior point (centroid) never changes Q
            let cen = {
                let mut c = [0.0; 3];
                for p in &w {
                    for t in 0..3 {
                        c[t] += p[t] / n as f64;
                    }
                }
                c
            };
            let mut w2 = w.clone();
            w2.push(cen);
            assert!((wrench_quality(&w2) - q).abs() <= 1e-13);
        }
        assert!(positive > 20, "too few positive random sets: {positive}");
    }

    #[test]
    fn unit_square_lambda_one() {
        let (q, c) = best_grasp(&SQUARE, Lambda::Value(1.0), None, 0.0, 7);
        // independent route: a fine grid (41 positions per finger, i.e. steps of 1/40) over the
        // symmetric multiset {0, 1, 2, 3}, no local search
        let t = edge_table(&SQUARE, Lambda::Value(1.0), None, 0.0);
        let g = 41;
        let w: Vec<Vec<[f64; 3]>> = (0..4)
            .map(|e| {
                (0..g)
                    .map(|k| t[e].wrench(k as f64 / (g - 1) as f64))
                    .collect()
            })
            .collect();
        let mut fine = 0.0f64;
        for a in &w[0] {
            for b in &w[1] {
                for cc in &w[2] {
                    for d in &w[3] {
                        fine = fine.max(tet_quality(a, b, cc, d));
                    }
                }
            }
        }
        // closed form of the pinwheel grasp through the four corners: tau = +-1/2 alternately
        let closed = 0.5 / 2f64.sqrt();
        assert!(
            (fine - closed).abs() < 1e-12,
            "fine grid {fine} vs closed form {closed}"
        );
        assert!(
            (q - fine).abs() < 1e-9,
            "best_grasp {q} vs fine grid {fine}"
        );
        let qc = grasp_quality(&SQUARE, Lambda::Value(1.0), None, &c);
        assert!((qc - q).abs() < 1e-15);
    }

    #[test]
    fn equilateral_triangle_repeats_an_edge() {
        let tri = [[0.0, 0.0], [1.0, 0.0], [0.5, 3f64.sqrt() / 2.0]];
        let (q, c) = best_grasp(&tri, Lambda::Value(1.0), None, 0.0, 7);
        assert!(q > 0.0);
        let mut e: Vec<usize> = c.iter().map(|x| x.0).collect();
        e.sort();
        e.dedup();
        assert!(e.len() < 4, "{c:?}");
        assert!((grasp_quality(&tri, Lambda::Value(1.0), None, &c) - q).abs() < 1e-15);
    }

    fn transformed_variants(v: &[[f64; 2]]) -> Vec<Vec<[f64; 2]>> {
        let n = v.len();
        let mut out = vec![];
        for s in 1..n {
            out.push((0..n).map(|i| v[(i + s) % n]).collect());
        }
        out.push(v.iter().rev().copied().collect());
        out.push(v.iter().map(|p| [p[0] + 1e3, p[1] - 2e3]).collect());
        let mut r: Vec<[f64; 2]> = v.iter().rev().map(|p| [p[0] + 1e3, p[1] - 2e3]).collect();
        r.rotate_left(1);
        out.push(r);
        out
    }

    #[test]
    fn invariance_under_relabelling_reversal_translation() {
        let mut polys: Vec<(Vec<[f64; 2]>, Lambda, f64)> = vec![
            (SQUARE.to_vec(), Lambda::Value(1.0), 0.0),
            (regular(6, 1.0), Lambda::Gyration, 0.05),
            (
                vec![
                    [0.0, 0.0],
                    [2.0, 0.0],
                    [2.0, 1.0],
                    [1.0, 1.0],
                    [1.0, 2.0],
                    [0.0, 2.0],
                ],
                Lambda::Gyration,
                0.0,
            ),
        ];
        for seed in 0..3u64 {
            polys.push((
                random_polygon(seed, 5, seed % 2 == 0),
                Lambda::Value(0.7),
                0.02,
            ));
        }
        for (v, lam, m) in polys {
            let (q0, c0) = best_grasp(&v, lam, None, m, 7);
            assert!(q0 > 0.0);
            assert!((grasp_quality(&v, lam, None, &c0) - q0).abs() < 1e-15);
            for w in transformed_variants(&v) {
                let (q, _) = best_grasp(&w, lam, None, m, 7);
                assert!((q - q0).abs() < 1e-9, "{q} vs {q0} for {w:?}");
            }
        }
    }

    #[test]
    fn random_polygons_are_simple_ccw_and_deterministic() {
        for seed in 0..40u64 {
            for n in 3..9 {
                for convex in [false, true] {
                    let v = random_polygon(seed, n, convex);
                    assert_eq!(v, random_polygon(seed, n, convex));
                    assert_eq!(v.len(), n);
                    let (a, _, _) = area_centroid_polar(&v);
                    assert!(a > 0.0);
                    // no two non-adjacent edges intersect
                    let seg = |i: usize| (v[i], v[(i + 1) % n]);
                    let orient = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
                        (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
                    };
                    for i in 0..n {
                        for j in i + 1..n {
                            if j == i + 1 || (i == 0 && j == n - 1) {
                                continue;
                            }
                            let (p1, p2) = seg(i);
                            let (q1, q2) = seg(j);
                            let d1 = orient(p1, p2, q1);
                            let d2 = orient(p1, p2, q2);
                            let d3 = orient(q1, q2, p1);
                            let d4 = orient(q1, q2, p2);
                            assert!(
                                !(d1 * d2 < 0.0 && d3 * d4 < 0.0),
                                "self-intersection seed {seed} n {n}"
                            );
                        }
                    }
                    if convex {
                        for i in 0..n {
                            assert!(orient(v[i], v[(i + 1) % n], v[(i + 2) % n]) > 0.0);
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn face_derivatives_match_finite_differences() {
        let mut checked = 0;
        for seed in 0..40u64 {
            let v = random_polygon(seed, 5, seed % 3 == 0);
            let tab = edge_table(&v, Lambda::Gyration, None, 0.0);
            let mut rng = SmRng::new(seed + 100);
            let ed: [usize; 4] = std::array::from_fn(|_| (rng.next_u64() % 5) as usize);
            let e = [tab[ed[0]], tab[ed[1]], tab[ed[2]], tab[ed[3]]];
            let x: [f64; 4] = std::array::from_fn(|_| rng.range(0.1, 0.9));
            let Some(fd) = face_derivs(&e, &x) else {
                continue;
            };
            let s = tet_faces(
                &e[0].wrench(x[0]),
                &e[1].wrench(x[1]),
                &e[2].wrench(x[2]),
                &e[3].wrench(x[3]),
            )
            .unwrap();
            for i in 0..4 {
                assert!((s[i] - fd.s[i]).abs() < 1e-13);
            }
            let h = 1e-5;
            for j in 0..4 {
                let mut xp = x;
                let mut xm = x;
                xp[j] += h;
                xm[j] -= h;
                let (Some(p), Some(m)) = (face_derivs(&e, &xp), face_derivs(&e, &xm)) else {
                    continue;
                };
                checked += 1;
                for i in 0..4 {
                    let gfd = (p.s[i] - m.s[i]) / (2.0 * h);
                    assert!(
                        (gfd - fd.g[i][j]).abs() < 1e-7 * (1.0 + gfd.abs()),
                        "g {i} {j}"
                    );
                    for k in 0..4 {
                        let hfd = (p.g[i][k] - m.g[i][k]) / (2.0 * h);
                        assert!(
                            (hfd - fd.h[i][j][k]).abs() < 1e-6 * (1.0 + hfd.abs()),
                            "h {i} {j} {k}"
                        );
                    }
                }
            }
        }
        assert!(checked > 60, "{checked}");
    }

    #[test]
    fn explicit_centre_and_unusable_edges() {
        let v = random_polygon(11, 6, false);
        let c = centroid(&v);
        let (q0, _) = best_grasp(&v, Lambda::Gyration, None, 0.0, 7);
        let (q1, _) = best_grasp(&v, Lambda::Gyration, Some(c), 0.0, 7);
        assert!((q0 - q1).abs() < 1e-12);
        // an off-centroid centre changes the torques (and in general the optimum)
        let (q2, c2) = best_grasp(&v, Lambda::Gyration, Some([c[0] + 0.05, c[1]]), 0.0, 7);
        let chk = grasp_quality(&v, Lambda::Gyration, Some([c[0] + 0.05, c[1]]), &c2);
        assert!((q2 - chk).abs() < 1e-15);
        // a margin larger than half of every edge leaves nothing to touch
        assert_eq!(best_grasp(&SQUARE, Lambda::Value(1.0), None, 0.6, 7).0, 0.0);
        // a margin of exactly half an edge leaves only the midpoints: parallel pairs, flat hull
        assert_eq!(best_grasp(&SQUARE, Lambda::Value(1.0), None, 0.5, 7).0, 0.0);
    }

    #[test]
    fn margin_is_respected() {
        let v = random_polygon(3, 6, false);
        let m = 0.1;
        let (q, c) = best_grasp(&v, Lambda::Gyration, None, m, 7);
        assert!(q > 0.0);
        let n = v.len();
        for &(e, at) in &c {
            let l = ((v[(e + 1) % n][0] - v[e][0]).powi(2) + (v[(e + 1) % n][1] - v[e][1]).powi(2))
                .sqrt();
            assert!(l >= 2.0 * m);
            assert!(at >= m / l - 1e-15 && at <= 1.0 - m / l + 1e-15);
        }
    }
}
