//! `solve` on arbitrary wrench-space problems: never panics; an optimum's τ4 lies in R_edge;
//! and its Q equals Q recomputed at the reported contact (`quality` of the four wrenches).
//! (`verify` on the same inputs is the `verify` target.)
#![no_main]
mod common;

use common::{WrenchInput, check_fourth};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|p: WrenchInput| {
    if let Some(prob) = p.problem() {
        check_fourth(&prob);
    }
});
