//! `verify` on arbitrary wrench-space problems (the same input layout as the `solve` target, so
//! the corpora are interchangeable): never panics, and never proves an upper bound below the
//! Q recomputed at `solve`'s optimum (`quality` of the four wrenches).
#![no_main]
use arbitrary::Arbitrary;
use grasp4::method::verify::verify;
use grasp4::{FourthFinger, Interval, Wrench, quality, solve};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
struct P {
    fixed: [(f64, f64); 3],
    alpha: f64,
    lo: f64,
    len: f64,
}

fuzz_target!(|p: P| {
    let fixed = p.fixed.map(|(a, t)| Wrench::new(a, t));
    let Ok(prob) = FourthFinger::new(fixed, p.alpha, Interval::new(p.lo, p.lo + p.len.abs()))
    else {
        return;
    };
    if prob
        .fixed
        .iter()
        .any(|w| w.tau.abs() > 1e6 || w.alpha.abs() > 1e3)
        || prob.alpha.abs() > 1e3
        || prob.edge_range.min.abs() > 1e6
        || prob.edge_range.max.abs() > 1e6
    {
        return;
    }
    let s = solve(&prob);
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
        let v = verify(&prob, s.tau(), s.quality());
        assert!(v.upper_bound >= q - 1e-9 * scale, "{v:?} below {q}");
    }
});
