//! `verify` on arbitrary wrench-space problems (the `solve` target's input layout, so the
//! corpora are interchangeable): the `solve` invariants, then `verify` never panics and never
//! proves an upper bound below the Q recomputed at `solve`'s optimum.
#![no_main]
mod common;

use common::{WrenchInput, check_fourth};
use grasp4::method::verify::verify;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|p: WrenchInput| {
    let Some(prob) = p.problem() else { return };
    let Some(c) = check_fourth(&prob) else { return };
    if let Some((q, scale)) = c.recomputed {
        let s = &c.solution;
        let v = verify(&prob, s.tau(), s.quality());
        assert!(v.upper_bound >= q - 1e-9 * scale, "{v:?} below {q}");
    }
});
