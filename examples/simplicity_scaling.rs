//! The cost of validating a polygon (`Polygon::new`: the Shamos–Hoey simplicity sweep) and of
//! importing a drawing of many LINEs, in the number of vertices (docs/performance.md).
//!
//! ```sh
//! cargo run --release --example simplicity_scaling            # 10³ … 10⁶ vertices
//! cargo run --release --example simplicity_scaling 1000 10000 # chosen sizes
//! ```
//!
//! Per size n, the best of 3 wall-clock times of:
//! - `Polygon::new` on a random star-shaped polygon (simple; random radii, so its edges are
//!   at random slopes) and on a comb (every tooth spans the same height: n/2 edges on the sweep
//!   line at once, the worst case for the search tree's size);
//! - the same comb with one crossing added (found by the sweep: refused at once);
//! - the O(n²) scan of every pair (the oracle), for n ≤ 10⁴ only;
//! - `import::dxf::read` of the star drawn as n shuffled LINEs (for n ≤ 10⁵).

use grasp4::Polygon;
use grasp4::geometry::polygon::quadratic_self_intersection;
use grasp4::import::{ImportOptions, dxf};
use grasp4_testkit::rng::Rng;
use std::fmt::Write as _;
use std::time::Instant;

fn best_of<T>(reps: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..reps {
        let t = Instant::now();
        let r = f();
        best = best.min(t.elapsed().as_secs_f64());
        out = Some(r);
    }
    (best * 1e3, out.expect("at least one repetition"))
}

fn star(rng: &mut Rng, n: usize) -> Vec<[f64; 2]> {
    (0..n)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            let r = 1.0 + rng.unit();
            [r * t.cos(), r * t.sin()]
        })
        .collect()
}

fn comb(n: usize) -> Vec<[f64; 2]> {
    let teeth = n / 4;
    let mut v = Vec::with_capacity(4 * teeth + 3);
    for t in 0..teeth {
        let x = 4.0 * t as f64;
        v.extend([[x, 0.0], [x, 10.0], [x + 1.0, 10.0], [x + 1.0, 1.0]]);
    }
    v.extend([
        [4.0 * teeth as f64, 1.0],
        [4.0 * teeth as f64, -1.0],
        [0.0, -1.0],
    ]);
    v
}

/// The polygon as an ASCII DXF of LINEs in a shuffled order, each drawn in a random direction.
fn as_lines(rng: &mut Rng, v: &[[f64; 2]]) -> Vec<u8> {
    let n = v.len();
    let mut order: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        order.swap(i, rng.below(i + 1));
    }
    let mut s = String::from("  0\nSECTION\n  2\nENTITIES\n");
    for i in order {
        let (mut a, mut b) = (v[i], v[(i + 1) % n]);
        if rng.below(2) == 0 {
            std::mem::swap(&mut a, &mut b);
        }
        let _ = write!(
            s,
            "  0\nLINE\n  8\n0\n 10\n{:?}\n 20\n{:?}\n 30\n0.0\n 11\n{:?}\n 21\n{:?}\n 31\n0.0\n",
            a[0], a[1], b[0], b[1]
        );
    }
    s.push_str("  0\nENDSEC\n  0\nEOF\n");
    s.into_bytes()
}

fn main() {
    let sizes: Vec<usize> = {
        let a: Vec<usize> = std::env::args()
            .skip(1)
            .filter_map(|a| a.parse().ok())
            .collect();
        if a.is_empty() {
            vec![1_000, 10_000, 100_000, 1_000_000]
        } else {
            a
        }
    };
    let mut rng = Rng::new(2026);
    println!(
        "{:>9}  {:>12}  {:>12}  {:>14}  {:>12}  {:>14}",
        "vertices", "star ms", "comb ms", "comb+cross ms", "O(n²) ms", "import ms"
    );
    for n in sizes {
        let s = star(&mut rng, n);
        let (t_star, ok) = best_of(3, || Polygon::new(s.clone()).is_ok());
        assert!(ok, "the star is simple");
        let c = comb(n);
        let (t_comb, ok) = best_of(3, || Polygon::new(c.clone()).is_ok());
        assert!(ok, "the comb is simple");
        let mut crossed = c.clone();
        let t = (n / 4) / 2;
        crossed[4 * t + 2] = [4.0 * t as f64 + 5.5, 10.0];
        let (t_cross, bad) = best_of(3, || Polygon::new(crossed.clone()).is_err());
        assert!(bad, "the crossing is found");
        let quad = if n <= 10_000 {
            let (t, r) = best_of(1, || quadratic_self_intersection(&s));
            assert!(r.is_none());
            format!("{t:.1}")
        } else {
            "—".into()
        };
        let import = if n <= 100_000 {
            let bytes = as_lines(&mut rng, &s);
            let (t, o) = best_of(1, || dxf::read(&bytes, &ImportOptions::default()));
            let o = o.expect("the LINEs join into the star");
            // A few vertices within 1e-9 of the line through their neighbours are merged.
            assert!(o.vertices.len() > n - n / 100);
            format!("{t:.1}")
        } else {
            "—".into()
        };
        println!(
            "{n:>9}  {t_star:>12.1}  {t_comb:>12.1}  {t_cross:>14.1}  {quad:>12}  {import:>14}"
        );
    }
}
