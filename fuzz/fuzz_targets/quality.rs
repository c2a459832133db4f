//! `quality` on arbitrary wrench sets (up to 64 fingers): never panics; Q is 0 or positive and
//! at most Q_f (Lemma 1); with force closure the reported face lies at distance Q along the
//! reported normal and no wrench is beyond that plane (Q is the smallest facet distance); the
//! number alone (`quality_value`, what synthesis evaluates) is the same Q.
#![no_main]
use grasp4::Wrench;
use grasp4::method::quality::{quality, quality_value};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|w: Vec<(f64, f64)>| {
    let w: Vec<Wrench> = w
        .into_iter()
        .take(64)
        .filter(|(a, t)| a.is_finite() && t.is_finite() && t.abs() < 1e6)
        .map(|(a, t)| Wrench::new(a % 7.0, t))
        .collect();
    let r = quality(&w);
    assert!(r.quality >= 0.0 && r.quality.is_finite());
    assert!(r.quality <= r.q_f + 1e-9, "Lemma 1: {r:?}");
    assert_eq!(quality_value(&w), r.quality, "quality_value differs: {r:?}");
    if r.force_closure {
        let u = r.normal.expect("a face with force closure");
        let size = w.iter().map(|x| x.tau.abs()).fold(1.0, f64::max);
        for x in &w {
            let p = x.vector();
            let d = u[0] * p[0] + u[1] * p[1] + u[2] * p[2];
            assert!(
                d <= r.quality + 1e-9 * size,
                "a wrench beyond the binding plane: {r:?}"
            );
        }
        assert!(r.face.len() >= 3);
    }
});
