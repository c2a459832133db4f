//! The command line's own reader sources (`src/cli/input.rs`, `failure.rs`, `position.rs`,
//! `lines.rs`, `nesting.rs`),
//! compiled into the reader targets as they are: the fuzzed path is the one `grasp4 solve`,
//! `quality` and `synth` run on a problem file or a JSON Lines stream, not a copy. Plus the
//! checks every reader target applies to what parses.
#![allow(dead_code)]

#[path = "../../../src/cli/failure.rs"]
pub mod failure;
#[path = "../../../src/cli/input.rs"]
pub mod input;
#[path = "../../../src/cli/lines.rs"]
pub mod lines;
#[path = "../../../src/cli/nesting.rs"]
pub mod nesting;
#[path = "../../../src/cli/position.rs"]
pub mod position;

use crate::common::check_fourth;
use grasp4::{Wrench, quality};
use input::{EdgeSel, InputFormat, Kind, LoadOptions, SizeFlags};

/// Everything the command line does with a problem text, short of printing: `solve` (the
/// file's fourth edge, and `--fourth-edge any` with `--margin`), `quality` and `synth`'s
/// reading. Whatever parses validates or errs (never panics), and what validates solves within
/// the solver's invariants.
pub fn check_text(text: &str, format: InputFormat, first_line: usize) {
    for opts in [
        LoadOptions::default(),
        LoadOptions {
            fourth_edge: Some(EdgeSel::Any),
            size: SizeFlags {
                margin: Some(0.0),
                ..SizeFlags::default()
            },
        },
    ] {
        if let Ok(loaded) = input::load_at(text, format, first_line, opts) {
            match &loaded.kind {
                Kind::Polygon { prepared, .. } => {
                    check_fourth(prepared.wrench_problem());
                    let s = grasp4::solve_prepared(prepared);
                    if let Some(t) = s.tau() {
                        assert!(prepared.wrench_problem().edge_range.contains(t));
                    }
                }
                Kind::AnyEdge { edges, .. } => {
                    // Bounded: a fuzzed polygon has few edges (the input is ≤ 4 KiB).
                    for e in edges.iter().flatten().take(16) {
                        check_fourth(e.wrench_problem());
                    }
                    if edges.len() <= 64 && edges.iter().any(Option::is_some) {
                        let _ = grasp4::solve_edges(edges);
                    }
                }
                Kind::Wrench(p) => {
                    check_fourth(p);
                }
            }
        }
    }
    if let Ok(g) = input::load_grasp_at(text, format, first_line) {
        let w: Vec<Wrench> = g.fingers.iter().map(|f| f.wrench).collect();
        let r = quality(&w);
        assert!(r.quality >= 0.0 || r.quality.is_nan(), "Q = {}", r.quality);
    }
    // synth is not run (a search, not a reading); its problem must read or err.
    let _ = input::load_synth_at(text, format, first_line);
}
