//! Flags (clap) and the driver: inputs in, one record per input out, a meaningful exit code.
//!
//! Exit codes: 0 = every input has an optimum; 1 = some valid input has no force-closure
//! position; 2 = bad input or usage (the worst code of a batch wins).

use crate::input::{self, InputFormat, Loaded};
use crate::output::{self, Format};
use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use std::io::{BufWriter, Read, Write};
use std::path::PathBuf;
use std::process::ExitCode;

/// Optimal four-finger frictionless grasps of planar polygons (Cornellà & Suárez).
#[derive(Parser, Debug)]
#[command(name = "grasp4", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Optimal position of the fourth finger, given three fingers and its edge.
    Solve(SolveArgs),
}

#[derive(clap::Args, Debug)]
struct SolveArgs {
    /// Problem files (.toml or .json); `-` reads standard input.
    #[arg(required = true, value_name = "FILE")]
    files: Vec<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Json)]
    format: Format,
    /// Round every number in the output to N decimals (for golden files).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(0..=17))]
    precision: Option<u32>,
    /// Format of standard input (`-`); files use their extension.
    #[arg(long, value_enum, default_value_t = InputFormat::Toml)]
    input_format: InputFormat,
}

/// Severity of one input's outcome, ordered so that the worst wins.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Outcome {
    Solved = 0,
    NoForceClosure = 1,
    Bad = 2,
}

/// Parses the flags and runs the command.
pub fn run() -> Result<ExitCode> {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            // A closed stderr/stdout must not turn a usage error into success (or a panic).
            let _ = e.print();
            return Ok(ExitCode::from(code));
        }
    };
    let result = match cli.command {
        Command::Solve(args) => solve(args),
    };
    // Report failures here rather than in `main`, whose `eprintln!` panics when stderr is a
    // closed pipe. A broken stdout pipe (e.g. `grasp4 solve … | head`) ends quietly.
    result.or_else(|err| {
        if let Some(io) = err.downcast_ref::<std::io::Error>()
            && io.kind() == std::io::ErrorKind::BrokenPipe
        {
            return Ok(ExitCode::from(0));
        }
        let _ = writeln!(std::io::stderr(), "grasp4: {err:#}");
        Ok(ExitCode::from(2))
    })
}

fn read_source(path: &PathBuf, stdin_format: InputFormat) -> Result<(String, InputFormat)> {
    if path.as_os_str() == "-" {
        let mut s = String::new();
        std::io::stdin()
            .read_to_string(&mut s)
            .context("cannot read standard input")?;
        return Ok((s, stdin_format));
    }
    let format = InputFormat::from_path(path)?;
    let text = std::fs::read_to_string(path).context("cannot read file")?;
    Ok((text, format))
}

fn solve(args: SolveArgs) -> Result<ExitCode> {
    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let mut worst = Outcome::Solved;
    for path in &args.files {
        let name = path.display().to_string();
        let loaded: Result<Loaded> = read_source(path, args.input_format)
            .and_then(|(text, format)| input::load(&text, format));
        let loaded = match loaded {
            Ok(l) => l,
            Err(e) => {
                // Not `eprintln!`: it panics when stderr is a closed pipe.
                let _ = writeln!(std::io::stderr(), "grasp4: {name}: {e:#}");
                worst = worst.max(Outcome::Bad);
                continue;
            }
        };
        let report = output::Report::new(&name, &loaded);
        worst = worst.max(if report.force_closure() {
            Outcome::Solved
        } else {
            Outcome::NoForceClosure
        });
        match args.format {
            Format::Json => {
                let mut v = report.to_json();
                if let Some(p) = args.precision {
                    output::round_json(&mut v, p);
                }
                // Unwrap the I/O error, so that `main` recognises a broken pipe.
                serde_json::to_writer(&mut out, &v).map_err(std::io::Error::from)?;
                writeln!(out)?;
            }
            Format::Table => {
                write!(out, "{}", report.to_table(args.precision.unwrap_or(4)))?;
            }
        }
    }
    out.flush()?;
    Ok(ExitCode::from(worst as u8))
}
