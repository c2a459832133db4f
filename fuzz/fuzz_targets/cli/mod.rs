//! The command line's own reader sources (`src/cli/input.rs`, `position.rs`, `lines.rs`),
//! compiled into the reader targets as they are: the fuzzed path is the one `grasp4 solve`,
//! `quality` and `synth` run on a problem file or a JSON Lines stream, not a copy. Plus the
//! checks every reader target applies to what parses.
#![allow(dead_code)]

#[path = "../../../src/cli/input.rs"]
pub mod input;
#[path = "../../../src/cli/lines.rs"]
pub mod lines;
#[path = "../../../src/cli/position.rs"]
pub mod position;

use grasp4::{FourthFinger, Wrench, quality, solve};
use input::{EdgeSel, InputFormat, Kind, LoadOptions, SizeFlags};

/// The `solve` target's invariants on one wrench-space problem: τ4 ∈ R_edge, and Q equals
/// `quality` recomputed at the reported contact (when the magnitudes are sane, as there).
pub fn check_fourth(prob: &FourthFinger) {
    let s = solve(prob);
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
    }
}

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
                    check_fourth(&prepared.problem);
                    let s = grasp4::problem::solve_prepared(prepared);
                    if let Some(t) = s.tau() {
                        assert!(prepared.problem.edge_range.contains(t));
                    }
                }
                Kind::AnyEdge { edges, .. } => {
                    // Bounded: a fuzzed polygon has few edges (the input is ≤ 4 KiB).
                    for e in edges.iter().flatten().take(16) {
                        check_fourth(&e.problem);
                    }
                    if edges.len() <= 64 && edges.iter().any(Option::is_some) {
                        let _ = grasp4::solve_edges(edges);
                    }
                }
                Kind::Wrench(p) => check_fourth(p),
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
