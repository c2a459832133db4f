//! The convex hull of a finite set of points of R³ (the wrench polytope `P_f = conv{w_i}` of
//! eq. (1) for any number of wrenches), with exact combinatorics.
//!
//! Randomised incremental construction (Clarkson–Shor) in the quickhull bookkeeping: every
//! point not yet inserted that lies strictly outside the current hull is kept in the outside
//! list of one facet it sees; inserting a point removes the facets it sees (a connected disc,
//! found from its own facet across edges), joins the horizon to it, and hands the outside points
//! of the removed facets to the new facets. A point that sees none of the new facets is inside
//! the new hull: a point strictly outside it that saw a removed facet `F` sees the new facet
//! that the segment from it to the interior of `F` crosses, because the old hull lies on the
//! inner side of `F`'s plane. The insertion order is a fixed pseudo-random permutation (seeded
//! by `n`, so the result is deterministic), which makes the expected cost O(n log n).
//!
//! Every sign decision (is a point strictly above a facet's plane, are three points collinear,
//! four coplanar) is made by the exact predicates of the `robust` crate (Shewchuk's adaptive
//! `orient2d`/`orient3d`), so the hull is the exact convex hull of the given doubles, whatever
//! the degeneracies: repeated points, points coplanar with a facet (they are not inserted:
//! strictly-above visibility leaves coplanar neighbouring triangles, which is still a
//! triangulation of the exact hull's boundary), all points on one plane or one line.

use robust::{Coord, Coord3D, orient2d, orient3d};

/// The exact convex hull of a point set, by affine dimension.
#[derive(Debug, Clone, PartialEq)]
pub enum Hull {
    /// Fewer than three affinely independent points (none, one, or all on a line).
    Degenerate,
    /// All points on one plane, which the three points (indices) span.
    Plane([usize; 3]),
    /// A solid: the boundary triangulated, each facet's vertices (indices into the points)
    /// counter-clockwise seen from outside.
    Solid(Vec<[usize; 3]>),
    /// The predicates contradicted each other, which they cannot do on exact input: some
    /// coordinate is not finite, or so large or small that the predicates' products overflow
    /// or underflow (beyond about 1e±100). No hull is claimed.
    Unreliable,
}

const NONE: u32 = u32::MAX;

#[inline]
fn c3(p: [f64; 3]) -> Coord3D<f64> {
    Coord3D {
        x: p[0],
        y: p[1],
        z: p[2],
    }
}

/// `orient3d(a, b, c, d) < 0`: `d` strictly on the side from which `a, b, c` turn
/// counter-clockwise (the outside of a facet stored counter-clockwise from outside).
#[inline]
fn above(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3]) -> bool {
    orient3d(c3(a), c3(b), c3(c), c3(d)) < 0.0
}

/// Whether three points lie on one line, exactly: the three coordinate projections are all
/// collinear.
fn collinear(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> bool {
    let pr = |p: [f64; 3], i: usize, j: usize| Coord { x: p[i], y: p[j] };
    [(0, 1), (1, 2), (2, 0)]
        .iter()
        .all(|&(i, j)| orient2d(pr(a, i, j), pr(b, i, j), pr(c, i, j)) == 0.0)
}

struct Facet {
    /// The vertices' coordinates (a copy: the visibility tests read one facet, not three
    /// scattered points).
    p: [[f64; 3]; 3],
    v: [u32; 3],
    /// `nb[i]`: the facet across the edge `v[i] → v[(i + 1) % 3]`.
    nb: [u32; 3],
    alive: bool,
    /// Insertion step at which the visibility below was decided.
    mark: u32,
    visible: bool,
    outside: Vec<u32>,
}

/// SplitMix64, for the insertion order.
fn shuffle(order: &mut [u32], seed: u64) {
    let mut s = seed;
    let mut next = || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    for i in (1..order.len()).rev() {
        let j = (next() % (i as u64 + 1)) as usize;
        order.swap(i, j);
    }
}

/// A biased randomised insertion order (Amenta, Choi and Rote): a random permutation cut into
/// rounds of doubling size, each round sorted along a Morton (Z-order) curve, so that
/// consecutive insertions touch nearby facets (memory locality) while the rounds keep the
/// expected O(n log n) of a random order.
fn brio(pts: &[[f64; 3]], seed: u64) -> Vec<u32> {
    let n = pts.len();
    let mut order: Vec<u32> = (0..n as u32).collect();
    shuffle(&mut order, seed);
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in pts {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let key = |i: u32| -> u64 {
        let p = pts[i as usize];
        let mut code = 0u64;
        for k in 0..3 {
            let w = hi[k] - lo[k];
            let t = if w > 0.0 { (p[k] - lo[k]) / w } else { 0.0 };
            let q = (t * 2_097_151.0) as u64; // 21 bits per axis
            for b in 0..21 {
                code |= ((q >> b) & 1) << (3 * b + k);
            }
        }
        code
    };
    let mut start = 0;
    let mut len = 1;
    while start < n {
        let end = (start + len).min(n);
        order[start..end].sort_by_cached_key(|&i| key(i));
        start = end;
        len *= 2;
    }
    order
}

impl Hull {
    /// The exact convex hull of `pts` (every coordinate finite; a non-finite coordinate makes
    /// the predicates meaningless, and callers reject such input first).
    ///
    /// # Performance
    /// Expected O(n log n) for n points (random insertion order); O(n) extra memory.
    #[must_use]
    pub fn new(pts: &[[f64; 3]]) -> Hull {
        if pts.iter().flatten().any(|x| !x.is_finite()) {
            return Hull::Unreliable;
        }
        Self::build(pts).unwrap_or(Hull::Unreliable)
    }

    fn build(pts: &[[f64; 3]]) -> Option<Hull> {
        let n = pts.len();
        if n < 3 {
            return Some(Hull::Degenerate);
        }
        if n >= NONE as usize {
            return None;
        }
        // A first simplex: the first point, the first one distinct from it, the first not on
        // their line, the first not on their plane (exact tests).
        let i0 = 0;
        let Some(i1) = (1..n).find(|&i| pts[i] != pts[i0]) else {
            return Some(Hull::Degenerate);
        };
        let Some(i2) = (1..n).find(|&i| !collinear(pts[i0], pts[i1], pts[i])) else {
            return Some(Hull::Degenerate);
        };
        let Some(i3) =
            (1..n).find(|&i| orient3d(c3(pts[i0]), c3(pts[i1]), c3(pts[i2]), c3(pts[i])) != 0.0)
        else {
            return Some(Hull::Plane([i0, i1, i2]));
        };
        let s = [i0, i1, i2, i3].map(|i| i as u32);
        let mut facets: Vec<Facet> = Vec::with_capacity(8 + 4 * n);
        // The four faces, each oriented away from the opposite vertex.
        for (tri, opp) in [
            ([0, 1, 2], 3),
            ([1, 0, 3], 2),
            ([2, 1, 3], 0),
            ([0, 2, 3], 1),
        ] {
            let mut v = tri.map(|k| s[k]);
            let p = |k: u32| pts[k as usize];
            if above(p(v[0]), p(v[1]), p(v[2]), p(s[opp])) {
                v.swap(1, 2);
            }
            facets.push(Facet {
                p: v.map(|k| pts[k as usize]),
                v,
                nb: [NONE; 3],
                alive: true,
                mark: 0,
                visible: false,
                outside: Vec::new(),
            });
        }
        // Neighbours of the simplex's faces: the face holding the reversed edge.
        for f in 0..4 {
            for e in 0..3 {
                let (a, b) = (facets[f].v[e], facets[f].v[(e + 1) % 3]);
                let g = (0..4).find(|&g| {
                    g != f && (0..3).any(|k| facets[g].v[k] == b && facets[g].v[(k + 1) % 3] == a)
                })?;
                facets[f].nb[e] = g as u32;
            }
        }
        let mut conflict = vec![NONE; n];
        for q in 0..n as u32 {
            if s.contains(&q) {
                continue;
            }
            let pq = pts[q as usize];
            if let Some(f) = (0..4).find(|&f| {
                let v = facets[f].v;
                above(
                    pts[v[0] as usize],
                    pts[v[1] as usize],
                    pts[v[2] as usize],
                    pq,
                )
            }) {
                conflict[q as usize] = f as u32;
                facets[f].outside.push(q);
            }
        }
        let order = brio(pts, 0x6a09_e667_f3bc_c908 ^ n as u64);
        let mut start_of = vec![NONE; n];
        let mut stack: Vec<u32> = Vec::new();
        let mut dead: Vec<u32> = Vec::new();
        let mut fresh: Vec<u32> = Vec::new();
        for (step, &p) in order.iter().enumerate() {
            let f0 = conflict[p as usize];
            if f0 == NONE {
                continue; // inside the hull, on its boundary, or a vertex already
            }
            let step = step as u32 + 1;
            let pp = pts[p as usize];
            let vis = |f: &Facet| above(f.p[0], f.p[1], f.p[2], pp);
            // The visible disc, from the point's own facet across edges.
            dead.clear();
            fresh.clear();
            stack.clear();
            facets[f0 as usize].mark = step;
            facets[f0 as usize].visible = true;
            stack.push(f0);
            // Horizon edges: (a, b, the invisible facet across, its edge index).
            let mut horizon: Vec<(u32, u32, u32)> = Vec::new();
            while let Some(f) = stack.pop() {
                dead.push(f);
                for e in 0..3 {
                    let g = facets[f as usize].nb[e];
                    if facets[g as usize].mark != step {
                        let visible = vis(&facets[g as usize]);
                        let fg = &mut facets[g as usize];
                        fg.mark = step;
                        fg.visible = visible;
                        if visible {
                            stack.push(g);
                        }
                    }
                    if !facets[g as usize].visible {
                        let v = facets[f as usize].v;
                        horizon.push((v[e], v[(e + 1) % 3], g));
                    }
                }
            }
            for &(a, b, g) in &horizon {
                let nf = facets.len() as u32;
                let j = (0..3).find(|&j| {
                    facets[g as usize].v[j] == b && facets[g as usize].v[(j + 1) % 3] == a
                })?;
                facets[g as usize].nb[j] = nf;
                facets.push(Facet {
                    p: [pts[a as usize], pts[b as usize], pp],
                    v: [a, b, p],
                    nb: [g, NONE, NONE],
                    alive: true,
                    mark: step,
                    visible: false,
                    outside: Vec::new(),
                });
                start_of[a as usize] = nf;
                fresh.push(nf);
            }
            // The horizon is one cycle: the new facet (a, b, p) meets (b, c, p) across b–p.
            for &nf in &fresh {
                let b = facets[nf as usize].v[1];
                let next = start_of[b as usize];
                // A horizon that is not one cycle (only from contradictory predicates).
                if next == NONE {
                    return None;
                }
                facets[nf as usize].nb[1] = next;
                facets[next as usize].nb[2] = nf;
            }
            for &nf in &fresh {
                start_of[facets[nf as usize].v[0] as usize] = NONE;
                if facets[nf as usize].nb.contains(&NONE) {
                    return None;
                }
            }
            conflict[p as usize] = NONE;
            for &f in &dead {
                facets[f as usize].alive = false;
                let outside = std::mem::take(&mut facets[f as usize].outside);
                for q in outside {
                    if q == p {
                        continue;
                    }
                    let pq = pts[q as usize];
                    let to = fresh.iter().copied().find(|&g| {
                        let v = facets[g as usize].v;
                        above(
                            pts[v[0] as usize],
                            pts[v[1] as usize],
                            pts[v[2] as usize],
                            pq,
                        )
                    });
                    match to {
                        Some(g) => {
                            conflict[q as usize] = g;
                            facets[g as usize].outside.push(q);
                        }
                        None => conflict[q as usize] = NONE,
                    }
                }
            }
        }
        Some(Hull::Solid(
            facets
                .iter()
                .filter(|f| f.alive)
                .map(|f| f.v.map(|i| i as usize))
                .collect(),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{cross3, dot3, sub3};
    use crate::testing::Rng;

    /// Every point is on the inner side (or on) every facet plane, exactly, and the boundary is
    /// closed: every directed edge appears once, its reverse once.
    fn check(pts: &[[f64; 3]], facets: &[[usize; 3]]) {
        let mut edges = std::collections::HashSet::new();
        for f in facets {
            for e in 0..3 {
                assert!(edges.insert((f[e], f[(e + 1) % 3])), "edge twice");
            }
            for p in pts {
                assert!(!above(pts[f[0]], pts[f[1]], pts[f[2]], *p));
            }
        }
        for &(a, b) in &edges {
            assert!(edges.contains(&(b, a)), "open boundary");
        }
    }

    #[test]
    fn random_and_degenerate_sets() {
        let mut rng = Rng::new(41);
        for k in 0..400 {
            let n = 4 + (k % 60);
            let mut pts: Vec<[f64; 3]> = (0..n)
                .map(|_| {
                    let a = rng.unit() * 6.3;
                    [a.cos(), a.sin(), rng.unit() * 2.0 - 1.0]
                })
                .collect();
            match k % 4 {
                1 => {
                    // a grid: many coplanar and collinear points
                    for p in pts.iter_mut() {
                        *p = p.map(|x| (x * 2.0).round());
                    }
                }
                2 => {
                    let m = pts.len();
                    for i in 0..m / 2 {
                        pts[i] = pts[m - 1 - i]; // repeated points
                    }
                }
                _ => {}
            }
            match Hull::new(&pts) {
                Hull::Solid(f) => {
                    check(&pts, &f);
                    let mut verts: Vec<usize> = f.iter().flatten().copied().collect();
                    verts.sort_unstable();
                    verts.dedup();
                    // Euler: a triangulated sphere has 2V − 4 triangles.
                    assert_eq!(f.len(), 2 * verts.len() - 4);
                }
                h => {
                    // Only the grid, or repeated points leaving fewer than four distinct ones.
                    let mut d = pts.clone();
                    d.sort_by(|a, b| a.partial_cmp(b).unwrap());
                    d.dedup();
                    assert!(k % 4 == 1 || d.len() < 4, "{h:?}");
                }
            }
        }
    }

    #[test]
    fn flat_and_linear_sets() {
        let line: Vec<[f64; 3]> = (0..5).map(|i| [i as f64, 2.0 * i as f64, 0.5]).collect();
        assert_eq!(Hull::new(&line), Hull::Degenerate);
        assert_eq!(Hull::new(&[[0.0; 3]; 7]), Hull::Degenerate);
        let flat: Vec<[f64; 3]> = (0..6)
            .map(|i| {
                let a = i as f64;
                [a.cos(), a.sin(), 0.3]
            })
            .collect();
        let Hull::Plane([a, b, c]) = Hull::new(&flat) else {
            panic!("coplanar set")
        };
        let nrm = cross3(sub3(flat[b], flat[a]), sub3(flat[c], flat[a]));
        assert!(dot3(nrm, nrm) > 0.0);
    }
}
