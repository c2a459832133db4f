//! Flags (clap) and the commands: inputs in, one record per input out, a meaningful exit code.
//!
//! Exit codes: 0 = every input has an optimum (`solve`) or is force closure (`quality`);
//! 1 = some valid input has no force closure; 2 = bad input or usage (the worst code of a batch
//! wins).

use crate::batch::{self, Good, Outcome, Settings, Task};
use crate::input::{self, EdgeSel, InputFormat, LoadOptions};
use crate::output::{self, Format, Precision};
use anyhow::Result;
use clap::{Parser, Subcommand};
use std::io::{BufWriter, Write};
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
    /// Ferrari–Canny quality Q of a given grasp (any number of fingers).
    Quality(QualityArgs),
}

/// Inputs, output and batch flags shared by the commands.
#[derive(clap::Args, Debug)]
struct Common {
    /// Problem files (.toml or .json) or directories (every .toml/.json file under it,
    /// recursively, sorted by path); `-` reads standard input.
    #[arg(
        required_unless_present = "lines",
        conflicts_with = "lines",
        value_name = "FILE"
    )]
    files: Vec<PathBuf>,
    /// Read one JSON problem per line (JSON Lines) from FILE, or `-` for standard input.
    #[arg(long, value_name = "FILE")]
    lines: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Json)]
    format: Format,
    /// Round every number in the output to N decimals (for golden files).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(0..=17))]
    precision: Option<u32>,
    /// Format of standard input (`-`); files use their extension.
    #[arg(long, value_enum, default_value_t = InputFormat::Toml)]
    input_format: InputFormat,
    /// Worker threads (default: all cores). The output does not depend on it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=4096))]
    jobs: Option<u64>,
    /// Print counts (solved / no force closure / bad; for `solve` also solved per case) on
    /// stderr at the end.
    #[arg(long)]
    summary: bool,
}

#[derive(clap::Args, Debug)]
struct SolveArgs {
    #[command(flatten)]
    common: Common,
    /// The edge for the fourth finger: an index, or `any` (try every edge, report the best);
    /// replaces the files' `fourth.edge`.
    #[arg(long, value_name = "EDGE|any")]
    fourth_edge: Option<EdgeSel>,
}

#[derive(clap::Args, Debug)]
struct QualityArgs {
    #[command(flatten)]
    common: Common,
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
        Command::Solve(args) => {
            let task = SolveTask {
                format: args.common.format,
                decimals: args.common.precision,
                precision: Precision::new(args.common.precision),
                opts: LoadOptions {
                    fourth_edge: args.fourth_edge,
                },
            };
            run_task(&task, &args.common)
        }
        Command::Quality(args) => {
            let task = QualityTask {
                format: args.common.format,
                decimals: args.common.precision,
                precision: Precision::new(args.common.precision),
            };
            run_task(&task, &args.common)
        }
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

fn run_task<T: Task>(task: &T, c: &Common) -> Result<ExitCode> {
    let settings = Settings {
        format: c.format,
        jobs: c.jobs.map(|j| j as usize).unwrap_or(0),
        summary: c.summary,
        stdin_format: c.input_format,
    };
    let stdout = std::io::stdout();
    let mut out = BufWriter::with_capacity(1 << 16, stdout.lock());
    let worst = match &c.lines {
        Some(path) => batch::run_lines(task, &settings, path, &mut out)?,
        None => batch::run_files(task, &settings, &c.files, &mut out)?,
    };
    Ok(ExitCode::from(worst as u8))
}

/// `grasp4 solve`.
struct SolveTask {
    format: Format,
    decimals: Option<u32>,
    precision: Precision,
    opts: LoadOptions,
}

impl Task for SolveTask {
    fn name(&self) -> &'static str {
        "solve"
    }

    fn solved_word(&self) -> &'static str {
        "solved"
    }

    fn run(
        &self,
        file: &str,
        line: Option<u64>,
        text: &str,
        format: InputFormat,
        out: &mut Vec<u8>,
    ) -> Result<Good> {
        let first_line = line.unwrap_or(1) as usize;
        let loaded = input::load_at(text, format, first_line, self.opts)?;
        let report = output::Report::new(file, &loaded);
        match self.format {
            Format::Json => report.write_json(line, self.precision, out),
            Format::Table => {
                out.extend_from_slice(report.to_table(self.decimals.unwrap_or(4)).as_bytes())
            }
        }
        Ok(Good {
            outcome: if report.force_closure() {
                Outcome::Solved
            } else {
                Outcome::NoForceClosure
            },
            case: report.case(),
        })
    }
}

/// `grasp4 quality`.
struct QualityTask {
    format: Format,
    decimals: Option<u32>,
    precision: Precision,
}

impl Task for QualityTask {
    fn name(&self) -> &'static str {
        "quality"
    }

    fn solved_word(&self) -> &'static str {
        "force closure"
    }

    fn run(
        &self,
        file: &str,
        line: Option<u64>,
        text: &str,
        format: InputFormat,
        out: &mut Vec<u8>,
    ) -> Result<Good> {
        let first_line = line.unwrap_or(1) as usize;
        let loaded = input::load_grasp_at(text, format, first_line)?;
        let report = output::GraspReport::new(file, &loaded);
        match self.format {
            Format::Json => report.write_json(line, self.precision, out),
            Format::Table => {
                out.extend_from_slice(report.to_table(self.decimals.unwrap_or(4)).as_bytes())
            }
        }
        Ok(Good {
            outcome: if report.force_closure() {
                Outcome::Solved
            } else {
                Outcome::NoForceClosure
            },
            case: None,
        })
    }
}
