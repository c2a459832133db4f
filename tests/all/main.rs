//! The integration-test binary (one binary keeps link time low).

mod batch_stop;
mod cli;
mod cmds;
mod cross_check;
mod dd;
mod draw;
mod drawings;
mod fingers;
mod hostile;
mod import;
mod interop;
mod invariance;
mod oracle;
mod paper;
mod plot;
mod props;
mod quality_hull;
mod rng;
mod scale;
mod scripts;
mod shell;
mod simplicity;
mod synth;
mod synth_big;
mod synth_cross;
mod synth_oracle;
