//! The O(n log n) simplicity test (a Shamos–Hoey sweep) against the O(n²) scan of every pair of
//! edges, on seeded random polygons, most of them degenerate: vertices on a small integer grid
//! (collinear overlaps, vertices touching edges, repeated points, vertical edges), random
//! simple polygons with one vertex moved onto another edge, and near-collinear slivers.

use crate::rng::Rng;
use grasp4::Polygon;
use grasp4::geometry::polygon::{
    FIRST_PAIR_LIMIT, PolygonError, quadratic_self_intersection, sweep_self_intersection,
};

/// The oracle's preconditions: at least 3 vertices and no zero-length edge.
fn valid_input(v: &[[f64; 2]]) -> bool {
    let n = v.len();
    n >= 3 && (0..n).all(|i| v[i] != v[(i + 1) % n])
}

/// Whether edges `i < j` meet other than adjacent edges at their shared vertex, written out
/// again here from the definition (exact orientations; closed segments), independently of the
/// library's helpers.
fn pair_meets(v: &[[f64; 2]], i: usize, j: usize) -> bool {
    let n = v.len();
    let (a, b) = (v[i], v[(i + 1) % n]);
    let (c, d) = (v[j], v[(j + 1) % n]);
    let o = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
        robust::orient2d(
            robust::Coord { x: p[0], y: p[1] },
            robust::Coord { x: q[0], y: q[1] },
            robust::Coord { x: r[0], y: r[1] },
        )
    };
    let within = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
        r[0] >= p[0].min(q[0])
            && r[0] <= p[0].max(q[0])
            && r[1] >= p[1].min(q[1])
            && r[1] <= p[1].max(q[1])
    };
    let adjacent_next = j == i + 1;
    let adjacent_wrap = i == 0 && j == n - 1;
    if adjacent_next || adjacent_wrap {
        // Sharing one vertex: they meet elsewhere only if collinear and folding back.
        let (p, shared, q) = if adjacent_next { (a, b, d) } else { (c, a, b) };
        let u = [p[0] - shared[0], p[1] - shared[1]];
        let w = [q[0] - shared[0], q[1] - shared[1]];
        return o(p, shared, q) == 0.0 && u[0] * w[0] + u[1] * w[1] > 0.0;
    }
    let (d1, d2, d3, d4) = (o(a, b, c), o(a, b, d), o(c, d, a), o(c, d, b));
    ((d1 > 0.0 && d2 < 0.0 || d1 < 0.0 && d2 > 0.0)
        && (d3 > 0.0 && d4 < 0.0 || d3 < 0.0 && d4 > 0.0))
        || (d1 == 0.0 && within(a, b, c))
        || (d2 == 0.0 && within(a, b, d))
        || (d3 == 0.0 && within(c, d, a))
        || (d4 == 0.0 && within(c, d, b))
}

/// A random polygon on a `g × g` integer grid, scaled and shifted (exactly, by powers of two),
/// with no zero-length edge: mostly not simple, full of collinear and touching edges.
fn grid_polygon(rng: &mut Rng, n: usize, g: usize, scale: f64, shift: f64) -> Vec<[f64; 2]> {
    let mut v: Vec<[f64; 2]> = Vec::with_capacity(n);
    while v.len() < n {
        let p = [
            rng.below(g) as f64 * scale + shift,
            rng.below(g) as f64 * scale - shift,
        ];
        if v.last() != Some(&p) {
            v.push(p);
        }
    }
    if v.len() > 1 && v[0] == v[v.len() - 1] {
        v.pop();
    }
    v
}

/// A random simple polygon: a star around the origin on a grid of angles, radii on a grid (so
/// that some vertices are collinear), vertices possibly repeated radially (straight runs).
fn star_polygon(rng: &mut Rng, n: usize) -> Vec<[f64; 2]> {
    (0..n)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            let r = 1.0 + rng.below(4) as f64;
            [(r * t.cos() * 64.0).round(), (r * t.sin() * 64.0).round()]
        })
        .collect::<Vec<_>>()
}

/// Checks the sweep against the scan on one vertex list: the same verdict, a reported pair
/// that does meet, the scan's first pair for small polygons, and `Polygon::new` agreeing.
fn check(v: &[[f64; 2]], stats: &mut [usize; 2]) {
    if !valid_input(v) {
        return;
    }
    let sweep = sweep_self_intersection(v).expect("the sweep's order stays consistent");
    let scan = quadratic_self_intersection(v);
    assert_eq!(
        sweep.is_some(),
        scan.is_some(),
        "{v:?}: sweep {sweep:?} scan {scan:?}"
    );
    if let Some((i, j)) = sweep {
        assert!(
            i < j && pair_meets(v, i, j),
            "{v:?}: sweep pair ({i}, {j}) does not meet"
        );
        stats[1] += 1;
    } else {
        stats[0] += 1;
    }
    if let Some((i, j)) = scan {
        assert!(
            pair_meets(v, i, j),
            "{v:?}: scan pair ({i}, {j}) does not meet"
        );
    }
    // The library reports the scan's first pair (small polygons) and accepts exactly what
    // neither finds crossing (unless the area test rejects it first).
    match Polygon::new(v.to_vec()) {
        Err(PolygonError::SelfIntersecting { edge_a, edge_b }) => {
            assert!(v.len() <= FIRST_PAIR_LIMIT);
            assert_eq!(Some((edge_a, edge_b)), scan, "{v:?}");
        }
        Ok(_) => assert!(scan.is_none(), "{v:?}"),
        Err(_) => {}
    }
}

#[test]
fn the_sweep_agrees_with_the_quadratic_scan_on_degenerate_grid_polygons() {
    let mut rng = Rng::new(0x5eed_5151);
    let mut stats = [0usize; 2];
    let rounds = if cfg!(debug_assertions) {
        6_000
    } else {
        40_000
    };
    for k in 0..rounds {
        let n = 3 + rng.below(if k % 10 == 0 { 40 } else { 9 });
        let g = 2 + rng.below(6);
        // Exact scalings (powers of two) and shifts keep the grid's degeneracies.
        let scale = [1.0, 0.5, 1024.0, 1.0 / 1024.0][rng.below(4)];
        let shift = [0.0, 3.0, -1e6][rng.below(3)];
        let v = grid_polygon(&mut rng, n, g, scale, shift);
        check(&v, &mut stats);
    }
    // Both verdicts are exercised, many times each.
    assert!(
        stats[0] > rounds / 50 && stats[1] > rounds / 50,
        "{stats:?}"
    );
}

#[test]
fn the_sweep_agrees_with_the_quadratic_scan_on_stars_with_one_vertex_moved() {
    let mut rng = Rng::new(0x57a2);
    let mut stats = [0usize; 2];
    let rounds = if cfg!(debug_assertions) {
        1_500
    } else {
        10_000
    };
    for _ in 0..rounds {
        let n = 4 + rng.below(60);
        let mut v = star_polygon(&mut rng, n);
        match rng.below(4) {
            // As it is (simple, with collinear runs).
            0 => {}
            // A vertex moved onto another vertex (a repeated point) or onto the middle of
            // another edge (touching), or anywhere (often crossing).
            1 => {
                let (i, j) = (rng.below(n), rng.below(n));
                v[i] = v[j];
            }
            2 => {
                let (i, j) = (rng.below(n), rng.below(n));
                let (a, b) = (v[j], v[(j + 1) % n]);
                v[i] = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
            }
            _ => {
                let i = rng.below(n);
                v[i] = [
                    rng.range(-300.0, 300.0).round(),
                    rng.range(-300.0, 300.0).round(),
                ];
            }
        }
        // Mirrored or transposed half the time (vertical edges, the other sweep direction).
        if rng.below(2) == 0 {
            for p in &mut v {
                *p = [p[1], -p[0]];
            }
        }
        check(&v, &mut stats);
    }
    assert!(
        stats[0] > rounds / 20 && stats[1] > rounds / 20,
        "{stats:?}"
    );
}

#[test]
fn the_sweep_agrees_on_random_real_polygons_and_slivers() {
    let mut rng = Rng::new(0xa11_7e57);
    let mut stats = [0usize; 2];
    let rounds = if cfg!(debug_assertions) { 1_000 } else { 8_000 };
    for k in 0..rounds {
        let n = 3 + rng.below(30);
        let v: Vec<[f64; 2]> = if k % 2 == 0 {
            // Random points: almost never simple beyond a few vertices.
            (0..n).map(|_| [rng.unit(), rng.unit()]).collect()
        } else {
            // A thin sliver: points near a line, in order along it, then back (nearly
            // collinear edges, orientation decided by the exact predicate).
            let mut v: Vec<[f64; 2]> = (0..n)
                .map(|i| {
                    let t = i as f64 / n as f64;
                    [t, 0.5 * t + 1e-15 * rng.range(-1.0, 1.0)]
                })
                .collect();
            v.push([0.5, 0.25 + 1e-14 * rng.sign()]);
            v
        };
        check(&v, &mut stats);
    }
    assert!(stats[0] > 0 && stats[1] > 0, "{stats:?}");
}

/// Large simple polygons (beyond the first-pair limit) are accepted, and one crossing added
/// anywhere is reported with a pair that meets.
#[test]
fn large_polygons_are_checked_by_the_sweep_and_crossings_are_found() {
    let n = if cfg!(debug_assertions) {
        20_000
    } else {
        200_000
    };
    // A comb: n/2 teeth, every vertical edge spans the same y range (a worst case for the
    // number of edges on the sweep line at once).
    let teeth = n / 4;
    let mut v: Vec<[f64; 2]> = Vec::with_capacity(4 * teeth + 2);
    for t in 0..teeth {
        let x = 4.0 * t as f64;
        v.extend([[x, 0.0], [x, 10.0], [x + 1.0, 10.0], [x + 1.0, 1.0]]);
    }
    v.push([4.0 * teeth as f64, 1.0]);
    v.push([4.0 * teeth as f64, -1.0]);
    v.push([0.0, -1.0]);
    // The last edge runs from (0, -1) to (0, 0), collinear with the first tooth's edge.
    let p = Polygon::new(v.clone());
    // The first edge (0,0)→(0,10) and the closing edge (0,−1)→(0,0) are adjacent and straight.
    assert!(p.is_ok(), "{:?}", p.err());
    assert_eq!(sweep_self_intersection(&v), Ok(None));
    let mut rng = Rng::new(77);
    for _ in 0..5 {
        // One tooth's top vertex pushed into its neighbour tooth: a crossing.
        let t = rng.below(teeth - 2);
        let mut w = v.clone();
        w[4 * t + 2] = [4.0 * t as f64 + 5.5, 10.0];
        let (i, j) = sweep_self_intersection(&w)
            .unwrap()
            .expect("the crossing is found");
        assert!(pair_meets(&w, i, j), "({i}, {j})");
        assert!(matches!(
            Polygon::new(w),
            Err(PolygonError::SelfIntersecting { .. })
        ));
    }
}

/// A star of thousands of vertices with random radii (simple: the angles increase), checked
/// directly and drawn as shuffled LINEs, each in a random direction, then imported.
#[test]
fn a_random_star_of_thousands_of_vertices_is_simple_directly_and_imported() {
    let mut rng = Rng::new(4242);
    let n = if cfg!(debug_assertions) { 1500 } else { 5000 };
    let v: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            let r = 1.0 + rng.unit();
            [r * t.cos(), r * t.sin()]
        })
        .collect();
    assert_eq!(quadratic_self_intersection(&v), None);
    assert_eq!(sweep_self_intersection(&v), Ok(None));
    Polygon::new(v.clone()).unwrap();
    let mut order: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        order.swap(i, rng.below(i + 1));
    }
    let mut text = String::from("  0\nSECTION\n  2\nENTITIES\n");
    for i in order {
        let (mut a, mut b) = (v[i], v[(i + 1) % n]);
        if rng.below(2) == 0 {
            std::mem::swap(&mut a, &mut b);
        }
        text.push_str(&format!(
            "  0\nLINE\n  8\n0\n 10\n{:?}\n 20\n{:?}\n 11\n{:?}\n 21\n{:?}\n",
            a[0], a[1], b[0], b[1]
        ));
    }
    text.push_str("  0\nENDSEC\n  0\nEOF\n");
    let o = grasp4::import::dxf::read(text.as_bytes(), &Default::default()).unwrap();
    assert_eq!(o.entities, n);
    // The same polygon but for the vertices the import merges as collinear (within 1e-9 of
    // the size of the line through their neighbours): as many vertices, but for a few, and
    // the same area.
    assert!(
        o.vertices.len() > n - n / 100,
        "{} of {n}",
        o.vertices.len()
    );
    let star = Polygon::new(v).unwrap();
    let imported = Polygon::new(o.vertices).unwrap();
    assert!(
        (star.area() - imported.area()).abs() <= 1e-9 * star.area(),
        "{} vs {}",
        imported.area(),
        star.area()
    );
}
