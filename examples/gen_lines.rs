//! A seeded generator of JSON Lines problems for `grasp4 solve --lines` (throughput tests).
//!
//! ```sh
//! cargo run --release --example gen_lines -- 1000000 > /tmp/big.jsonl       # seed 1
//! cargo run --release --example gen_lines -- 1000 42 > /tmp/small.jsonl     # seed 42
//! ```
//!
//! The mix, per line: ~60 % polygon mode (star-shaped polygons with 3–8 vertices, contacts by
//! `edge`/`at` or by `point`, sometimes `lambda = "gyration"` or a margin), ~40 % wrench mode
//! (random directions and torques), about 1 in 5,000 a bad line (malformed JSON, an unknown
//! key, an edge out of range) and about 1 in 5,000 a blank line. The same arguments always give
//! the same bytes.

use std::io::{BufWriter, Write};

/// The seeded generator of the tests and examples (SplitMix64).
use grasp4_testkit::rng::Rng;

fn polygon_line(rng: &mut Rng, i: u64, out: &mut String) {
    use std::fmt::Write as _;
    let n = 3 + rng.below(6);
    let r = rng.range(0.5, 2.0);
    let (cx, cy) = (rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
    // Star-shaped about (cx, cy) with strictly increasing angles: always simple.
    let verts: Vec<[f64; 2]> = (0..n)
        .map(|k| {
            let a = (k as f64 + 0.1 + 0.8 * rng.unit()) * std::f64::consts::TAU / n as f64;
            let rr = r * rng.range(0.75, 1.25);
            // Rounded as printed, so that `point` contacts lie on the printed edges.
            let round = |x: f64| (x * 1e6).round() / 1e6;
            [round(cx + rr * a.cos()), round(cy + rr * a.sin())]
        })
        .collect();
    let _ = write!(out, "{{\"name\":\"p{i}\",\"vertices\":[");
    for (k, v) in verts.iter().enumerate() {
        let sep = if k > 0 { "," } else { "" };
        let _ = write!(out, "{sep}[{:.6},{:.6}]", v[0], v[1]);
    }
    out.push(']');
    if rng.below(10) == 0 {
        out.push_str(",\"lambda\":\"gyration\"");
    }
    out.push_str(",\"fingers\":[");
    // Mostly edges spread around the polygon (force closure is then likely), sometimes any.
    let start = rng.below(n);
    let spread = rng.below(4) != 0;
    let edge = |k: usize, rng: &mut Rng| {
        if spread {
            (start + (k * n).div_ceil(4)) % n
        } else {
            rng.below(n)
        }
    };
    for k in 0..3 {
        let sep = if k > 0 { "," } else { "" };
        let e = edge(k, rng);
        let at = rng.range(0.05, 0.95);
        if rng.below(8) == 0 {
            let (a, b) = (verts[e], verts[(e + 1) % n]);
            let p = [a[0] + at * (b[0] - a[0]), a[1] + at * (b[1] - a[1])];
            let _ = write!(
                out,
                "{sep}{{\"edge\":{e},\"point\":[{:.12},{:.12}]}}",
                p[0], p[1]
            );
        } else {
            let _ = write!(out, "{sep}{{\"edge\":{e},\"at\":{at:.6}}}");
        }
    }
    let e4 = edge(3, rng);
    let _ = write!(out, "],\"fourth\":{{\"edge\":{e4}");
    if rng.below(10) == 0 {
        let _ = write!(out, ",\"margin\":{:.3}", rng.range(0.0, 0.1));
    }
    out.push_str("}}");
}

fn wrench_line(rng: &mut Rng, i: u64, out: &mut String) {
    use std::f64::consts::{FRAC_PI_2, TAU};
    use std::fmt::Write as _;
    let _ = write!(out, "{{\"name\":\"w{i}\",\"fingers\":[");
    // Directions roughly a quarter turn apart (the forces then span the plane), or random.
    let base = rng.range(0.0, TAU);
    let spread = rng.below(4) != 0;
    let alpha = |k: usize, rng: &mut Rng| {
        let a = if spread {
            base + k as f64 * FRAC_PI_2 + rng.range(-0.6, 0.6)
        } else {
            rng.range(0.0, TAU)
        };
        a.rem_euclid(TAU)
    };
    for k in 0..3 {
        let sep = if k > 0 { "," } else { "" };
        let a = alpha(k, rng);
        let _ = write!(
            out,
            "{sep}{{\"alpha\":{a:.6},\"tau\":{:.6}}}",
            rng.range(-1.0, 1.0)
        );
    }
    let a4 = alpha(3, rng);
    let (a, b) = (rng.range(-2.0, 2.0), rng.range(-2.0, 2.0));
    let _ = write!(
        out,
        "],\"fourth\":{{\"alpha\":{a4:.6},\"tau_range\":[{:.6},{:.6}]}}}}",
        a.min(b),
        a.max(b)
    );
}

fn main() -> std::io::Result<()> {
    let mut args = std::env::args().skip(1);
    let n: u64 = args
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let seed: u64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(1);
    let mut rng = Rng::new(seed);
    let stdout = std::io::stdout();
    let mut out = BufWriter::with_capacity(1 << 16, stdout.lock());
    let mut line = String::with_capacity(512);
    for i in 0..n {
        line.clear();
        match rng.below(5000) {
            0 => line.push_str("{\"vertices\": [[0,0],[1,0],[1,1]], \"fingers\": ["),
            1 => line.push_str(
                "{\"fingers\":[{\"alpha\":0,\"tau\":0},{\"alpha\":2,\"tau\":0},\
                 {\"alpha\":4,\"tau\":0}],\"fourth\":{\"alpha\":1,\"tau_range\":[0,1]},\"colour\":1}",
            ),
            2 => line.push_str(
                "{\"vertices\":[[0,0],[1,0],[1,1],[0,1]],\"fingers\":[{\"edge\":0,\"at\":0.3},\
                 {\"edge\":1,\"at\":0.6},{\"edge\":2,\"at\":0.5}],\"fourth\":{\"edge\":7}}",
            ),
            3 => {}
            k if k < 3000 => polygon_line(&mut rng, i, &mut line),
            _ => wrench_line(&mut rng, i, &mut line),
        }
        line.push('\n');
        out.write_all(line.as_bytes())?;
    }
    out.flush()
}
