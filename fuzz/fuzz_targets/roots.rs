//! `real_roots_in` on arbitrary polynomials of degree ≤ 4: never panics; every root lies in the
//! interval and is a root (the polynomial changes sign or nearly vanishes around it).
#![no_main]
use grasp4::roots::{eval, real_roots_in};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|c: ([f64; 5], f64, f64)| {
    let (c, a, b) = c;
    if c.iter().any(|x| !x.is_finite() || x.abs() > 1e12) || !a.is_finite() || !b.is_finite() {
        return;
    }
    let (lo, hi) = (a.min(b), a.max(b));
    let r = real_roots_in(&c, lo, hi);
    let size: f64 = c
        .iter()
        .map(|x| x.abs())
        .sum::<f64>()
        .max(f64::MIN_POSITIVE);
    for x in r.iter() {
        assert!(x >= lo && x <= hi, "{x} outside [{lo}, {hi}]");
        let s = 1.0 + x.abs();
        let v = eval(&c, x).abs() / (size * s.powi(4));
        assert!(v.is_nan() || v < 1e-6, "{c:?}: {x} is not a root ({v})");
    }
});
