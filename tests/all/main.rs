//! The integration-test binary (one binary keeps link time low).

// What the tests share with the benchmarks and examples lives in the testkit crate (testkit/):
// the oracles, the seeded generator, the instance generators, the drawings. Imported here, the
// modules name them as before (`crate::oracle`, `crate::rng::Rng`, `crate::drawings`, …).
use grasp4_testkit::{dd, draw, drawings, oracle, rng, synth_oracle};

mod batch_stop;
mod cli;
mod cmds;
mod cross_check;
mod far;
mod fingers;
mod hostile;
mod import;
mod interop;
mod invariance;
mod paper;
mod plot;
mod props;
mod quality_hull;
mod scale;
mod scripts;
mod shell;
mod simplicity;
mod synth;
mod synth_big;
mod synth_cross;
