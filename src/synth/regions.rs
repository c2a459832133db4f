//! Independent regions around the optimum (`--regions F`): every placement with each finger
//! anywhere in its segment keeps Q ≥ F · quality (docs/synthesis.md).

use super::*;

/// Grows independent regions around `tau` whose exact minimum Q (two corners) stays ≥ `floor`:
/// first all fingers together by a common fraction of their free room (bisection), then each
/// end of each finger in turn as far as it will go (bisection), for a few rounds. Every accepted
/// step is checked exactly, so the result is valid whatever the shape of Q.
pub(super) fn grow_regions(
    edges: &[UEdge],
    set: &[usize; 4],
    tau: &[f64; 4],
    floor: f64,
) -> [Interval; 4] {
    let alphas = set.map(|e| edges[e].map.alpha);
    let full = set.map(|e| edges[e].range);
    let corner_ok = |v: &[f64; 4]| {
        let w: [Wrench; 4] = std::array::from_fn(|i| Wrench::new(alphas[i], v[i]));
        quality_value(&w) >= floor
    };
    let mut lo = *tau;
    let mut hi = *tau;
    // Each corner condition involves only its own ends: grow lo and hi separately.
    for (ends, target) in [(&mut lo, 0usize), (&mut hi, 1usize)] {
        let limit = |i: usize| {
            if target == 0 {
                full[i].min
            } else {
                full[i].max
            }
        };
        let at = |s: f64| -> [f64; 4] { std::array::from_fn(|i| tau[i] + s * (limit(i) - tau[i])) };
        let (mut a, mut b) = (0.0, 1.0);
        if corner_ok(&at(1.0)) {
            a = 1.0;
        } else {
            for _ in 0..50 {
                let m = 0.5 * (a + b);
                if corner_ok(&at(m)) {
                    a = m;
                } else {
                    b = m;
                }
            }
        }
        *ends = at(a);
        for _ in 0..3 {
            for i in 0..4 {
                let mut v = *ends;
                v[i] = limit(i);
                if corner_ok(&v) {
                    *ends = v;
                    continue;
                }
                let (mut x, mut y) = (ends[i], limit(i));
                for _ in 0..50 {
                    let m = 0.5 * (x + y);
                    let mut w = *ends;
                    w[i] = m;
                    if corner_ok(&w) {
                        x = m;
                    } else {
                        y = m;
                    }
                }
                ends[i] = x;
            }
        }
    }
    std::array::from_fn(|i| Interval::new(lo[i], hi[i]))
}

/// The regions (`--regions F`) around the optimum `(set, tau)` of Q `quality`: each finger's
/// segment, the floating-point minimum of Q over them and its proven lower bound; `order` is
/// the order of the reported contacts.
pub(super) fn regions_of(
    edges: &[UEdge],
    edge_ids: &[usize],
    certifier: &Certifier,
    order: &[usize],
    (set, tau): ([usize; 4], [f64; 4]),
    fraction: f64,
    quality: f64,
) -> Regions {
    let r = grow_regions(edges, &set, &tau, fraction * quality);
    let at: [[f64; 2]; 4] = std::array::from_fn(|i| {
        let e = &edges[set[i]];
        [e.map.at(r[i].min), e.map.at(r[i].max)]
    });
    let segments: Vec<Region> = order
        .iter()
        .map(|&i| Region {
            edge: edge_ids[set[i]],
            at_min: at[i][0].min(at[i][1]),
            at_max: at[i][0].max(at[i][1]),
        })
        .collect();
    let min_quality = box_min_quality(&set.map(|e| edges[e].map.alpha), &r);
    Regions {
        fraction,
        segments,
        min_quality,
        min_quality_lo: certifier.region_min_quality(&set, &at),
    }
}
