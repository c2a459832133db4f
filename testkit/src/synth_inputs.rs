//! Seeded synthesis problems shared by the benchmarks (`benches/synth.rs`) and the examples
//! `synth_scaling`, `synth_big` and `synth_one`.

use crate::rng::Rng;
use grasp4::geometry::polygon::Polygon;
use grasp4::synth::SynthProblem;

/// A random star-shaped (generally non-convex) polygon with `n` vertices: jittered angles
/// `(k + 0.8 u_k) 2π/n` (so consecutive vertices are at least 0.2·2π/n apart) at radii in
/// [0.5, 1], as a synthesis problem with λ = 1 and the centroid as centre. (Rejection sampling
/// of uniform angles, used before, never finishes for large n.)
pub fn star(rng: &mut Rng, n: usize) -> SynthProblem {
    let tau = std::f64::consts::TAU;
    loop {
        let v: Vec<[f64; 2]> = (0..n)
            .map(|k| {
                let a = (k as f64 + 0.8 * rng.unit()) * tau / n as f64;
                let r = 0.5 + 0.5 * rng.unit();
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        if let Ok(polygon) = Polygon::new(v) {
            let center = polygon.centroid();
            return SynthProblem {
                polygon,
                lambda: 1.0,
                center: Some(center),
                margin: 0.0,
                separation: 0.0,
                corner_angle: 0.0,
            };
        }
    }
}

/// A closed curve `r(θ)` about the origin flattened to `n` vertices at jittered angles (no two
/// edges collinear: the curve is strictly curved everywhere).
fn flatten(rng: &mut Rng, n: usize, r: impl Fn(f64) -> f64) -> Vec<[f64; 2]> {
    let tau = std::f64::consts::TAU;
    (0..n)
        .map(|k| {
            let a = (k as f64 + 0.5 * rng.unit()) * tau / n as f64;
            let rr = r(a);
            [rr * a.cos(), rr * a.sin()]
        })
        .collect()
}

/// The outlines of the large-outline benchmark (`examples/synth_big.rs`), each flattened to
/// `n` edges, no two collinear: `"cam"` (an eccentric cam), `"gear"` (12 rounded teeth),
/// `"star"` (5 rounded points) and `"fillet"` (a 2 × 1 rectangle whose corners are quarter
/// circles of radius 0.25 and whose sides bulge by a circular arc of small sagitta).
pub const OUTLINES: [&str; 4] = ["cam", "gear", "star", "fillet"];

/// One of [`OUTLINES`] with `n` edges, as a synthesis problem (λ = radius of gyration, centre =
/// centroid, margin 0), seeded.
pub fn outline(kind: &str, n: usize, seed: u64) -> SynthProblem {
    let mut rng = Rng::new(seed);
    let tau = std::f64::consts::TAU;
    let v = match kind {
        "cam" => flatten(&mut rng, n, |a| {
            1.0 + 0.25 * a.cos() + 0.05 * (2.0 * a).sin()
        }),
        "gear" => flatten(&mut rng, n, |a| 1.0 + 0.06 * (12.0 * a).cos()),
        "star" => flatten(&mut rng, n, |a| 1.0 + 0.3 * (5.0 * a).cos()),
        _ => fillet(n),
    };
    let _ = tau;
    let polygon = Polygon::new(v).expect("the outlines are simple");
    let center = polygon.centroid();
    let lambda = polygon.radius_of_gyration();
    SynthProblem {
        polygon,
        lambda,
        center: Some(center),
        margin: 0.0,
        separation: 0.0,
        corner_angle: 0.0,
    }
}

/// The same problem with the library's default finger size (`FingerSize::relative`: margin 2 %
/// and separation 5 % of the part's diameter, corner angle 20°) instead of point fingers.
pub fn with_default_fingers(mut p: SynthProblem) -> SynthProblem {
    let f = grasp4::FingerSize::relative(&p.polygon);
    p.margin = f.margin;
    p.separation = f.separation;
    p.corner_angle = f.corner_angle;
    p
}

/// A 2 × 1 rounded rectangle with n vertices: corner quarter circles of radius 0.25, sides
/// replaced by circular arcs of sagitta 0.01 (so no two edges are collinear).
fn fillet(n: usize) -> Vec<[f64; 2]> {
    // Parametrise by arc length over the 8 pieces, vertices evenly spread.
    let (w, h, rc, sag) = (2.0f64, 1.0f64, 0.25f64, 0.01f64);
    let corners = [
        [w / 2.0 - rc, h / 2.0 - rc],
        [-w / 2.0 + rc, h / 2.0 - rc],
        [-w / 2.0 + rc, -h / 2.0 + rc],
        [w / 2.0 - rc, -h / 2.0 + rc],
    ];
    // Each side: a bulging arc from one corner circle's end to the next one's start.
    let mut pieces: Vec<Box<dyn Fn(f64) -> [f64; 2]>> = Vec::new();
    let mut lens = Vec::new();
    let half = std::f64::consts::FRAC_PI_2;
    for k in 0..4 {
        let c = corners[k];
        let a0 = k as f64 * half;
        pieces.push(Box::new(move |t: f64| {
            let a = a0 + t * half;
            [c[0] + rc * a.cos(), c[1] + rc * a.sin()]
        }));
        lens.push(rc * half);
        let c2 = corners[(k + 1) % 4];
        let a1 = a0 + half;
        let p = [c[0] + rc * a1.cos(), c[1] + rc * a1.sin()];
        let q = [c2[0] + rc * a1.cos(), c2[1] + rc * a1.sin()];
        let len = ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt();
        let out = [a1.cos(), a1.sin()];
        pieces.push(Box::new(move |t: f64| {
            let b = 4.0 * sag * t * (1.0 - t);
            [
                p[0] + t * (q[0] - p[0]) + b * out[0],
                p[1] + t * (q[1] - p[1]) + b * out[1],
            ]
        }));
        lens.push(len);
    }
    let total: f64 = lens.iter().sum();
    let mut v = Vec::with_capacity(n);
    for i in 0..n {
        let mut s = i as f64 / n as f64 * total;
        let mut k = 0;
        while s > lens[k] && k + 1 < lens.len() {
            s -= lens[k];
            k += 1;
        }
        v.push(pieces[k](s / lens[k]));
    }
    v
}
