//! The JSON problem reader of the command line (`src/cli/input.rs`, compiled in as it is) on
//! arbitrary UTF-8 text (seeds: the shipped problems as JSON, solve/synth records,
//! `fuzz/seeds/json`): never panics; a problem that parses validates or errs, and one that
//! validates solves within the `solve` target's invariants (see `cli/mod.rs`). An input
//! starting with 0xFF is the nesting mode (`common/nest.rs`).
#![no_main]
mod cli;
mod common;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    // The nesting mode (`common/nest.rs`): the rest as a value nested up to 131,071 deep.
    if let Some((kind, n, content)) = common::nest::header(data) {
        if let Ok(content) = std::str::from_utf8(content) {
            let text = common::nest::json(kind, n, content);
            cli::check_text(&text, cli::input::InputFormat::Json, 1);
        }
        return;
    }
    if let Ok(text) = std::str::from_utf8(data) {
        cli::check_text(text, cli::input::InputFormat::Json, 1);
    }
});
