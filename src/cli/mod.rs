//! Flags (clap) and the commands: inputs in, one record per input out, a meaningful exit code.
//!
//! Exit codes: 0 = every input has an optimum (`solve`) or is force closure (`quality`);
//! 1 = some valid input has no force closure; 2 = bad input or usage (the worst code of a batch
//! wins).

pub mod answer;
pub mod batch;
pub mod drawing;
pub mod failure;
pub mod input;
pub mod lines;
pub mod nesting;
pub mod output;
pub mod position;
pub mod resume;
pub mod schema;
pub mod stop;

use answer::Answer;
use anyhow::Result;
use batch::{Input, Settings, Task};
use clap::{CommandFactory, Parser, Subcommand};
use input::{EdgeSel, InputFormat, LoadOptions};
use output::{Format, Precision, Record};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// Optimal four-finger frictionless grasps of planar polygons (Cornellà & Suárez).
#[derive(Parser, Debug)]
#[command(name = "grasp4", version, about, long_about = None, after_help = TOP_HELP)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

// The text after each command's `--help`: examples (run by tests/all/shell.rs from a copy of
// polygons/) and the exit codes.

const TOP_HELP: &str = "\
Examples:
  $ grasp4 solve polygons/square.toml
  $ grasp4 help solve

Exit codes:
  0  every input has a force-closure grasp (or the command succeeded)
  1  some valid input has no force-closure grasp
  2  bad input or usage (the worst code of a batch wins), or the output cannot be written
  130  a batch stopped by SIGINT after the records written
  143  a batch stopped by SIGTERM";

const SOLVE_HELP: &str = "\
Examples:
  $ grasp4 solve polygons/square.toml
  $ grasp4 solve polygons/l-bracket.toml --fourth-edge any --format table
  $ grasp4 solve polygons/square.toml polygons/l-bracket.toml --precision 4 --summary

Exit codes:
  0  every input has an optimum (force closure)
  1  some valid input has no force-closure position of the fourth finger
  2  bad input or usage (in a batch, bad inputs get an error record; the worst code wins), or the output cannot be written
  130  stopped by SIGINT: the output ends on a whole record (--resume continues it)
  143  stopped by SIGTERM: likewise";

const QUALITY_HELP: &str = "\
Examples:
  $ grasp4 quality grasps/square-four.toml
  $ grasp4 quality grasps/paper-case1-four.toml --format table

A solved grasp, re-evaluated from its contacts (a `solve` or `synth` record, or many with
--lines -):
  grasp4 solve polygons/square.toml | grasp4 quality -
  grasp4 synth polygons/ | grasp4 quality --lines -

A problem file gives its fingers and the fourth contact in [fourth]: `edge` and `at` (or
`point`), or in wrench mode `alpha` and `tau`; a three-finger problem without it is an error.

Exit codes:
  0  every grasp is force closure
  1  some valid grasp is not force closure (Q = 0)
  2  bad input or usage (in a batch, bad inputs get an error record; the worst code wins), or the output cannot be written
  130  stopped by SIGINT: the output ends on a whole record (--resume continues it)
  143  stopped by SIGTERM: likewise";

const SYNTH_HELP: &str = "\
Examples:
  $ grasp4 synth polygons/square.toml
  $ grasp4 synth polygons/l-bracket.toml --regions 0.9 --top 2 --precision 4

Exit codes:
  0  every input has a force-closure grasp (certified optimum in the record)
  1  some valid input has no force-closure grasp on its usable edges
  2  bad input or usage (in a batch, bad inputs get an error record; the worst code wins), or the output cannot be written
  130  stopped by SIGINT: the output ends on a whole record (--resume continues it)
  143  stopped by SIGTERM: likewise";

const PLOT_HELP: &str = "\
Examples:
  $ grasp4 plot paper/paper-case3.toml -o case3.svg
  $ grasp4 plot polygons/square.toml -o square.png
  $ grasp4 plot polygons/l-bracket.toml --fourth-edge any -o l-any.svg
  $ grasp4 plot polygons/square.toml --synth -o square-synth.svg
  $ grasp4 plot polygons -o pictures/

Exit codes:
  0  the picture is written and the grasp is force closure
  1  the picture is written; no force-closure position of the fourth finger
  2  bad input or usage, or the picture could not be written";

const OUTLINE_HELP: &str = "\
Examples:
  $ grasp4 outline drawings/bracket.dxf
  $ grasp4 outline drawings/plate.svg --format json

Then add three [[fingers]] (by `point`) and a [fourth] edge to the printed file and run
`grasp4 solve` on it; `grasp4 synth drawings/bracket.dxf` places all four fingers itself.

Exit codes:
  0  the outline is printed
  2  the drawing cannot be read or holds no single closed outer contour (the message says why)";

const COMPLETIONS_HELP: &str = "\
Examples:
  $ grasp4 completions bash
  $ grasp4 completions zsh
  $ grasp4 completions fish
  $ grasp4 completions powershell

Install (bash): grasp4 completions bash > ~/.local/share/bash-completion/completions/grasp4
Install (zsh):  grasp4 completions zsh > ~/.zfunc/_grasp4  (with ~/.zfunc in fpath)
Install (fish): grasp4 completions fish > ~/.config/fish/completions/grasp4.fish

Exit codes:
  0  the script is printed
  2  usage error";

const MAN_HELP: &str = "\
Examples:
  $ grasp4 man
  $ grasp4 man solve

Install: grasp4 man > ~/.local/share/man/man1/grasp4.1 (then `man grasp4`), and likewise
grasp4 man solve > …/grasp4-solve.1 for each command; the same pages are docs/man/ in the
repository.

Exit codes:
  0  the page is printed
  2  usage error";

const SCHEMA_HELP: &str = "\
Examples:
  $ grasp4 schema input
  $ grasp4 schema output
  $ grasp4 schema solve

The same schemas are docs/schema/*.json in the repository.

Exit codes:
  0  the schema is printed
  2  usage error";

#[derive(Subcommand, Debug)]
enum Command {
    /// Optimal position of the fourth finger, given three fingers and its edge.
    #[command(after_help = SOLVE_HELP)]
    Solve(SolveArgs),
    /// Ferrari–Canny quality Q of a given grasp (any number of fingers), or of a `solve` /
    /// `synth` record.
    #[command(after_help = QUALITY_HELP)]
    Quality(QualityArgs),
    /// The best place for all four fingers, with a proven upper bound (beyond the paper).
    #[command(after_help = SYNTH_HELP)]
    Synth(SynthArgs),
    /// Draw the grasp and its quality curves (the paper's Figs. 4 and 5) as SVG.
    #[command(after_help = PLOT_HELP)]
    Plot(PlotArgs),
    /// The polygon of a DXF or SVG drawing, printed as a ready problem file.
    #[command(after_help = OUTLINE_HELP)]
    Outline(OutlineArgs),
    /// Print a shell completion script (bash, zsh, fish, powershell or elvish).
    #[command(after_help = COMPLETIONS_HELP)]
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// Print the man page grasp4(1), or grasp4-COMMAND(1) of a command (roff).
    #[command(after_help = MAN_HELP)]
    Man {
        /// The command whose page to print (default: grasp4(1) itself).
        #[arg(value_name = "COMMAND")]
        command: Option<String>,
    },
    /// Print the JSON Schema (draft 2020-12) of a problem file or of the JSON records.
    #[command(after_help = SCHEMA_HELP)]
    Schema {
        /// Which schema.
        #[arg(value_enum)]
        which: schema::Which,
    },
}

/// `grasp4 outline --format`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum OutlineFormat {
    /// A TOML problem file with comments and a `[[fingers]]` template.
    Toml,
    /// A JSON problem file.
    Json,
    /// What was imported, for a person: units, the contour taken, the holes ignored, the
    /// skipped entities, the tolerances (not a problem file).
    Table,
}

#[derive(clap::Args, Debug)]
struct OutlineArgs {
    /// The drawing (.dxf or .svg).
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// Only this layer (DXF) or the element with this id (SVG).
    #[arg(long, value_name = "NAME")]
    layer: Option<String>,
    /// Which part (0 = the largest) when the drawing holds several.
    #[arg(long, value_name = "N")]
    part: Option<usize>,
    /// Chord tolerance for flattening curves, in drawing units (default: 1e-3 of the part's
    /// size).
    #[arg(long, value_name = "T")]
    tolerance: Option<f64>,
    /// Gap tolerance for joining pieces, in drawing units (default: 1e-6 of the drawing's
    /// size).
    #[arg(long, value_name = "G")]
    gap: Option<f64>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = OutlineFormat::Toml)]
    format: OutlineFormat,
}

/// Inputs, output and batch flags shared by the commands.
#[derive(clap::Args, Debug)]
struct Common {
    /// Problem files (.toml or .json), drawings (.dxf or .svg: a polygon without fingers) or
    /// directories (every .toml/.json/.dxf/.svg file under it, recursively, sorted by path);
    /// `-` reads standard input.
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
    /// Input format, for every input (default: a file's extension, else its content — JSON
    /// when it starts with `{`, TOML otherwise; standard input by its content).
    #[arg(long, value_enum)]
    input_format: Option<InputFormat>,
    /// Worker threads (default: all cores). The output does not depend on it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=4096))]
    jobs: Option<u64>,
    /// Print counts (solved / no force closure / bad; for `solve` also solved per case) on
    /// stderr at the end.
    #[arg(long)]
    summary: bool,
    /// No progress bar and no notes: only the records, and errors on stderr.
    #[arg(long, short = 'q')]
    quiet: bool,
    /// With --lines: skip the first N inputs (non-blank lines), e.g. those an interrupted run
    /// wrote; their line numbers still count. Without a header in CSV when N > 0.
    #[arg(long, value_name = "N", requires = "lines", conflicts_with = "resume")]
    skip: Option<u64>,
    /// With --lines: continue the interrupted run whose output is OUTPUT (JSON or CSV): skip
    /// as many inputs as OUTPUT has whole records, drop a partial last line, and append the
    /// rest to OUTPUT (nothing on stdout), so that OUTPUT ends as an uninterrupted run's.
    #[arg(long, value_name = "OUTPUT", requires = "lines")]
    resume: Option<PathBuf>,
    /// Write each record's `file` relative to DIR instead of as typed (e.g. `--relative-to .`
    /// with absolute inputs; paths are resolved lexically, without following links).
    #[arg(long, value_name = "DIR")]
    relative_to: Option<PathBuf>,
}

#[derive(clap::Args, Debug)]
struct SolveArgs {
    #[command(flatten)]
    common: Common,
    /// The edge for the fourth finger: an index (from 0), or `any` (try every edge, report the
    /// best); replaces the files' `fourth.edge`. A wrench-mode problem has its fourth finger
    /// already: it is solved as given, and its record says the option did not apply.
    // A negative number reaches the parser (which says edges are numbered from 0) instead of
    // clap's hint "use '-- -1'", which would make -1 a file name.
    #[arg(long, value_name = "EDGE|any", allow_negative_numbers = true)]
    fourth_edge: Option<EdgeSel>,
    #[command(flatten)]
    size: SizeArgs,
    /// Also draw the grasp and its quality curves to this file (one input file only): `.svg`
    /// or `.png`, by its extension.
    #[arg(long, value_name = "OUT")]
    plot: Option<PathBuf>,
    /// Prove the optimum: interval bisection over the whole edge range shows that no τ4 beats
    /// the reported one by more than eps (adds `verified` to the record).
    #[arg(long)]
    verify: bool,
}

/// The fingers' size (replaces the file's `fourth.*` or `synth.*` keys).
#[derive(clap::Args, Debug, Clone, Copy)]
struct SizeArgs {
    /// The free distance kept from every corner, along the boundary (object units; default
    /// 2 % of the part's diameter; 0 = point fingers).
    #[arg(long, value_name = "M")]
    margin: Option<f64>,
    /// The smallest distance between two contacts, in the plane (object units; default 5 % of
    /// the part's diameter; 0 = none).
    #[arg(long, value_name = "S")]
    separation: Option<f64>,
    /// A vertex where the boundary turns by more than this many degrees is a corner (default
    /// 20).
    #[arg(long, value_name = "DEG")]
    corner_angle: Option<f64>,
}

impl SizeArgs {
    fn flags(self) -> input::SizeFlags {
        input::SizeFlags {
            margin: self.margin,
            separation: self.separation,
            corner_angle: self.corner_angle,
        }
    }
}

#[derive(clap::Args, Debug)]
struct QualityArgs {
    #[command(flatten)]
    common: Common,
}

#[derive(clap::Args, Debug)]
struct SynthArgs {
    #[command(flatten)]
    common: Common,
    /// Absolute tolerance on Q of the certificate (overrides the files' `synth.tol`;
    /// default 1e-9).
    #[arg(long, value_name = "T")]
    tol: Option<f64>,
    #[command(flatten)]
    size: SizeArgs,
    /// List the K best distinct edge multisets in `top`, each with its certified optimum
    /// (every entry after the first is one more search, with the multisets above it left out).
    #[arg(long, value_name = "K", default_value_t = 1)]
    top: usize,
    /// Independent contact regions: every placement inside them keeps Q >= F x quality
    /// (0 < F < 1).
    #[arg(long, value_name = "F")]
    regions: Option<f64>,
    /// Stop each search after bounding N boxes (a budget in work, so the output stays
    /// deterministic): the record is then `certified: false`, `capped: true`, with its
    /// `upper_bound` still proven. Default 20000000.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    max_boxes: Option<u64>,
    /// Add the search's wall time (`seconds`) to the JSON records (not deterministic).
    #[arg(long)]
    timings: bool,
}

/// `grasp4 plot --format`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum PictureFormat {
    /// Scalable vector graphics (byte-stable).
    Svg,
    /// A 2000-pixel-wide PNG rasterised with resvg.
    Png,
}

impl PictureFormat {
    fn name(self) -> &'static str {
        match self {
            PictureFormat::Svg => "svg",
            PictureFormat::Png => "png",
        }
    }
}

#[derive(clap::Args, Debug)]
struct PlotArgs {
    /// Problem files (.toml or .json) or directories, as for `solve`; `-` reads standard
    /// input.
    #[arg(value_name = "FILE", required = true)]
    files: Vec<PathBuf>,
    /// Where to write the picture: a `.svg` or `.png` file (the extension decides), or `-` for
    /// standard output (SVG unless `--format png`); for several inputs or a directory, a
    /// directory (`-o pictures/`): one STEM.svg (or .png with `--format png`) per input.
    #[arg(short, long, value_name = "OUT")]
    output: PathBuf,
    /// Picture format; must agree with OUT's extension (needed only for `-o -`, and for PNG
    /// into a directory).
    #[arg(long, value_enum)]
    format: Option<PictureFormat>,
    /// The edge for the fourth finger, as for `solve`: an index, or `any` (the winning edge
    /// is drawn); replaces the files' `fourth.edge`.
    #[arg(long, value_name = "EDGE|any", allow_negative_numbers = true)]
    fourth_edge: Option<EdgeSel>,
    /// Input format (default: the file's extension, else its content).
    #[arg(long, value_enum)]
    input_format: Option<InputFormat>,
    /// Draw the four fingers `grasp4 synth` places instead of the `solve` result (the default
    /// for a drawing or a polygon without fingers).
    #[arg(long)]
    synth: bool,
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
                emit: Emit::new(&args.common),
                opts: LoadOptions {
                    fourth_edge: args.fourth_edge,
                    size: args.size.flags(),
                },
                plot: None,
                verify: args.verify,
            };
            match &args.plot {
                None => run_task(&task, &args.common),
                Some(out) => solve_and_plot(task, out, &args.common),
            }
        }
        Command::Quality(args) => {
            let task = QualityTask {
                emit: Emit::new(&args.common),
            };
            run_task(&task, &args.common)
        }
        Command::Synth(args) => synth_command(args),
        Command::Plot(args) => plot_command(args),
        Command::Outline(args) => outline_command(args),
        Command::Completions { shell } => print_bytes(&completions(shell)),
        Command::Man { command } => {
            let pages = man_pages();
            let want = match &command {
                None => "grasp4.1".to_string(),
                Some(c) => format!("grasp4-{c}.1"),
            };
            match pages.iter().find(|(name, _)| *name == want) {
                Some((_, page)) => print_bytes(page),
                None => {
                    let _ = writeln!(
                        std::io::stderr(),
                        "grasp4 man: no command {:?}; the pages are: {}",
                        command.unwrap_or_default(),
                        pages
                            .iter()
                            .map(|(n, _)| n.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    );
                    Ok(ExitCode::from(2))
                }
            }
        }
        Command::Schema { which } => print_bytes(schema::text(which).as_bytes()),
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

/// The completion script for `shell`.
pub fn completions(shell: clap_complete::Shell) -> Vec<u8> {
    let mut out = Vec::new();
    clap_complete::generate(shell, &mut Cli::command(), "grasp4", &mut out);
    out
}

/// The man pages, roff, by file name: grasp4.1 and grasp4-COMMAND.1 for each command (as
/// `clap_mangen::generate_to` writes them; docs/man/ holds copies).
pub fn man_pages() -> Vec<(String, Vec<u8>)> {
    fn add(cmd: clap::Command, pages: &mut Vec<(String, Vec<u8>)>) {
        let man = clap_mangen::Man::new(cmd.clone())
            .source(concat!("grasp4 ", env!("CARGO_PKG_VERSION")));
        let mut page = Vec::new();
        // Rendering into a Vec cannot fail.
        let _ = man.render(&mut page);
        pages.push((man.get_filename(), page));
        for sub in cmd.get_subcommands().filter(|s| !s.is_hide_set()) {
            add(sub.clone(), pages);
        }
    }
    // `grasp4 help` is not a page of its own.
    let mut cmd = Cli::command().disable_help_subcommand(true);
    cmd.build();
    let mut pages = Vec::new();
    add(cmd, &mut pages);
    pages
}

fn print_bytes(bytes: &[u8]) -> Result<ExitCode> {
    use anyhow::Context;
    let mut out = stdout_raw()?;
    out.write_all(bytes)
        .and_then(|()| out.flush())
        .context("writing standard output")?;
    Ok(ExitCode::from(0))
}

/// Standard output, unbuffered: on Unix a duplicate of descriptor 1, so that a closed
/// standard output (`grasp4 … >&-`) is an error ("Bad file descriptor") rather than the
/// silent success the standard library makes of it, and every write reaches the system.
fn stdout_raw() -> Result<Box<dyn Write>> {
    #[cfg(unix)]
    {
        use anyhow::Context;
        use std::os::fd::AsFd;
        let fd = std::io::stdout()
            .as_fd()
            .try_clone_to_owned()
            .context("writing standard output: it is closed")?;
        Ok(Box::new(std::fs::File::from(fd)))
    }
    #[cfg(not(unix))]
    {
        Ok(Box::new(std::io::stdout()))
    }
}

/// The line-length limit of `--lines`: [`lines::MAX_LINE_BYTES`], or (for the tests, which
/// cannot write a 64 MiB line in a debug build's time) the undocumented environment variable
/// `GRASP4_MAX_LINE_BYTES`.
fn max_line_bytes() -> Result<usize> {
    match std::env::var("GRASP4_MAX_LINE_BYTES") {
        Ok(v) => v
            .parse()
            .map_err(|_| anyhow::anyhow!("GRASP4_MAX_LINE_BYTES: not a byte count: {v:?}")),
        Err(_) => Ok(lines::MAX_LINE_BYTES),
    }
}

fn run_task<T: Task>(task: &T, c: &Common) -> Result<ExitCode> {
    let relative_to = c
        .relative_to
        .as_deref()
        .map(batch::absolute_dir)
        .transpose()?;
    let mut settings = Settings {
        format: c.format,
        jobs: c.jobs.map(|j| j as usize).unwrap_or(0),
        summary: c.summary,
        stdin_format: c.input_format,
        quiet: c.quiet,
        skip: c.skip.unwrap_or(0),
        relative_to,
        header: None,
        max_line: max_line_bytes()?,
    };
    let header = |written: bool| (c.format == Format::Csv && !written).then(|| task.csv_header());
    // SIGINT / SIGTERM end a batch on a whole record, with a count on stderr (stop.rs).
    stop::install();
    let code = match &c.resume {
        Some(path) => {
            let (done, written, mut file) = resume::open(path, c.format)?;
            settings.skip = done;
            settings.header = header(written);
            let mut sink = batch::Sink::new(&mut file, path.display().to_string());
            run_batch(task, &settings, c, &mut sink)?
        }
        None => {
            // After `--skip N`, the header came with the first N records.
            settings.header = header(settings.skip > 0);
            let mut stdout = stdout_raw()?;
            let mut sink = batch::Sink::new(&mut *stdout, "standard output");
            run_batch(task, &settings, c, &mut sink)?
        }
    };
    Ok(ExitCode::from(code))
}

fn run_batch<T: Task>(
    task: &T,
    settings: &Settings,
    c: &Common,
    sink: &mut batch::Sink,
) -> Result<u8> {
    match &c.lines {
        Some(path) => batch::run_lines(task, settings, path, sink),
        None => batch::run_files(task, settings, &c.files, sink),
    }
}

/// How a command writes its records: the format and the `--precision` settings.
#[derive(Debug, Clone, Copy)]
struct Emit {
    format: Format,
    decimals: Option<u32>,
    precision: Precision,
}

impl Emit {
    fn new(c: &Common) -> Self {
        Emit {
            format: c.format,
            decimals: c.precision,
            precision: Precision::new(c.precision),
        }
    }

    /// Appends the record in the chosen format (tables default to 4 decimals) and says what
    /// the batch counts.
    fn record(&self, out: &mut Vec<u8>, line: Option<u64>, record: &impl Record) -> Answer {
        match self.format {
            Format::Json => record.write_json(line, self.precision, out),
            Format::Table => {
                out.extend_from_slice(record.to_table(self.decimals.unwrap_or(4)).as_bytes())
            }
            Format::Csv => record.write_csv(line, self.precision, out),
        }
        record.answer()
    }
}

/// `grasp4 solve`.
struct SolveTask {
    emit: Emit,
    opts: LoadOptions,
    /// `--plot OUT`: the picture of the solution, drawn from the same solve as the record.
    plot: Option<(PathBuf, PictureFormat)>,
    /// `--verify`: prove the optimum ([`grasp4::method::verify`]).
    verify: bool,
}

impl Task for SolveTask {
    fn csv_header(&self) -> &'static str {
        output::csv::SOLVE
    }

    fn name(&self) -> &'static str {
        "solve"
    }

    fn solved_word(&self) -> &'static str {
        "solved"
    }

    fn run(&self, input: &Input, out: &mut Vec<u8>) -> Result<Answer, failure::InputError> {
        let (file, line) = (input.file, input.line);
        no_fingers_in_a_drawing(file, "solve")?;
        let loaded = input::load_at(input.text, input.format, input.first_line(), self.opts)?;
        let solved = output::Solved::new(&loaded);
        if let Some((path, format)) = &self.plot {
            let (holes, _) = drawing::import_info(input.text, input.format);
            write_picture(path, *format, &render_plot(file, &solved, &holes))?;
        }
        let mut report = output::Report::new(file, &solved);
        if self.verify {
            report.verify();
        }
        Ok(self.emit.record(out, line, &report))
    }
}

/// `grasp4 quality`.
struct QualityTask {
    emit: Emit,
}

impl Task for QualityTask {
    fn csv_header(&self) -> &'static str {
        output::csv::QUALITY
    }

    fn name(&self) -> &'static str {
        "quality"
    }

    fn run(&self, input: &Input, out: &mut Vec<u8>) -> Result<Answer, failure::InputError> {
        let (file, line) = (input.file, input.line);
        no_fingers_in_a_drawing(file, "quality")?;
        let loaded = input::load_grasp_at(input.text, input.format, input.first_line())?;
        Ok(self
            .emit
            .record(out, line, &output::GraspReport::new(file, &loaded)))
    }
}

fn synth_command(args: SynthArgs) -> Result<ExitCode> {
    if let Some(t) = args.tol
        && !(t.is_finite() && t > 0.0)
    {
        let _ = writeln!(
            std::io::stderr(),
            "grasp4: --tol: expected a number > 0, got {t}"
        );
        return Ok(ExitCode::from(2));
    }
    if let Some(f) = args.regions
        && !(f > 0.0 && f < 1.0)
    {
        let _ = writeln!(
            std::io::stderr(),
            "grasp4: --regions: expected a fraction 0 < F < 1, got {f}"
        );
        return Ok(ExitCode::from(2));
    }
    let task = SynthTask {
        emit: Emit::new(&args.common),
        tol: args.tol,
        size: args.size.flags(),
        top: args.top,
        regions: args.regions,
        max_boxes: args
            .max_boxes
            .map_or(grasp4::synth::SynthOptions::default().max_boxes, |n| {
                usize::try_from(n).unwrap_or(usize::MAX)
            }),
        timings: args.timings,
    };
    run_task(&task, &args.common)
}

/// `grasp4 synth`.
struct SynthTask {
    emit: Emit,
    tol: Option<f64>,
    size: input::SizeFlags,
    top: usize,
    regions: Option<f64>,
    max_boxes: usize,
    timings: bool,
}

impl Task for SynthTask {
    fn csv_header(&self) -> &'static str {
        output::csv::SYNTH
    }

    fn name(&self) -> &'static str {
        "synth"
    }

    fn run(&self, input: &Input, out: &mut Vec<u8>) -> Result<Answer, failure::InputError> {
        let (file, line) = (input.file, input.line);
        let loaded =
            input::load_synth_with(input.text, input.format, input.first_line(), self.size)?;
        let opts = grasp4::synth::SynthOptions {
            tol: self
                .tol
                .or(loaded.tol)
                .unwrap_or(grasp4::synth::SynthOptions::default().tol),
            top: self.top,
            regions: self.regions,
            max_boxes: self.max_boxes,
            cancel: Some(grasp4::synth::Cancel(stop::flag())),
            ..Default::default()
        };
        let start = std::time::Instant::now();
        let result = grasp4::synth::synthesize(&loaded.problem, &opts).map_err(|e| {
            // Only the flags can be wrong here (the file was validated on loading).
            let field = match e.field() {
                "tol" => "--tol",
                "regions" => "--regions",
                other => other,
            };
            failure::InputError::problem(field, &e.kind().to_string())
        })?;
        let report = crate::cli::output::synth::SynthReport {
            file,
            loaded: &loaded,
            result,
            seconds: start.elapsed().as_secs_f64(),
            timings: self.timings,
        };
        Ok(self.emit.record(out, line, &report))
    }
}

/// A picture's title: the problem's `name`, else the file's stem.
fn plot_title(name: Option<&str>, file: &str) -> String {
    name.map(str::to_string).unwrap_or_else(|| {
        std::path::Path::new(file)
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or(file)
            .to_string()
    })
}

/// The SVG of one solved `solve` problem (single fourth edge; with `"any"`, the winning edge).
/// It draws the solution it is given: rendering never solves.
fn render_plot(file: &str, solved: &output::Solved, holes: &[Vec<[f64; 2]>]) -> String {
    use grasp4::plot::{PlotInput, PolygonPlot, render};
    let loaded = solved.loaded;
    let title = plot_title(loaded.name.as_deref(), file);
    match (solved.prepared(), &loaded.kind) {
        (Some((problem, prep)), _) => render(&PlotInput {
            title: &title,
            problem: prep.wrench_problem(),
            solution: &solved.solution,
            polygon: Some(PolygonPlot {
                polygon: &problem.polygon,
                center: prep.center,
                contacts: prep.contacts,
                fourth: prep.fourth,
                holes,
            }),
        }),
        (None, input::Kind::Wrench(p)) => render(&PlotInput {
            title: &title,
            problem: p,
            solution: &solved.solution,
            polygon: None,
        }),
        (None, _) => unreachable!("polygon inputs have a prepared problem"),
    }
}

/// `solve FILE --plot OUT`: the usual record, and the picture of the same solution (the task
/// draws it; see [`SolveTask::plot`]).
fn solve_and_plot(mut task: SolveTask, out: &std::path::Path, c: &Common) -> Result<ExitCode> {
    let single = c.lines.is_none() && c.files.len() == 1 && !c.files[0].is_dir();
    if !single {
        let _ = writeln!(
            std::io::stderr(),
            "grasp4: --plot needs exactly one input file (not a directory or --lines)"
        );
        return Ok(ExitCode::from(2));
    }
    match picture_format(out, None) {
        Ok(format) => task.plot = Some((out.to_path_buf(), format)),
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "grasp4: --plot: {e:#}");
            return Ok(ExitCode::from(2));
        }
    }
    run_task(&task, c)
}

/// The picture format of `path`: its extension decides (`.svg`, `.png`, any case); `-`
/// (standard output) is SVG unless `flag` says PNG. A `flag` that contradicts the extension,
/// and any other extension, are errors (nothing is written in a format the name does not say).
fn picture_format(path: &std::path::Path, flag: Option<PictureFormat>) -> Result<PictureFormat> {
    if path.as_os_str() == "-" {
        return Ok(flag.unwrap_or(PictureFormat::Svg));
    }
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    let by_name = if ext.eq_ignore_ascii_case("svg") {
        PictureFormat::Svg
    } else if ext.eq_ignore_ascii_case("png") {
        PictureFormat::Png
    } else {
        anyhow::bail!(
            "{}: cannot tell the picture format from {}: the supported extensions are .svg and \
             .png",
            path.display(),
            if ext.is_empty() {
                "a name without an extension".to_string()
            } else {
                format!("the extension .{ext}")
            }
        );
    };
    if let Some(f) = flag
        && f != by_name
    {
        anyhow::bail!(
            "{}: --format {} contradicts the file's extension",
            path.display(),
            f.name()
        );
    }
    Ok(by_name)
}

/// Writes the picture in `format` (PNG: rasterised).
fn write_picture(path: &std::path::Path, format: PictureFormat, svg: &str) -> Result<()> {
    match format {
        PictureFormat::Svg => write_bytes(path, svg.as_bytes()),
        PictureFormat::Png => write_bytes(path, &rasterise(svg)?),
    }
}

fn write_bytes(path: &std::path::Path, bytes: &[u8]) -> Result<()> {
    use anyhow::Context;
    if path.as_os_str() == "-" {
        print_bytes(bytes).map(|_| ())
    } else {
        std::fs::write(path, bytes)
            .with_context(|| format!("{}: cannot write the picture", path.display()))
    }
}

/// Without the `png` feature there is no rasteriser: say so.
#[cfg(not(feature = "png"))]
fn rasterise(_svg: &str) -> Result<Vec<u8>> {
    anyhow::bail!("this grasp4 was built without the `png` feature: write an .svg instead")
}

/// The SVG rasterised by resvg at twice its size (2000 px wide), white background, as PNG.
#[cfg(feature = "png")]
fn rasterise(svg: &str) -> Result<Vec<u8>> {
    use resvg::{tiny_skia, usvg};
    let mut opt = usvg::Options::default();
    opt.fontdb_mut().load_system_fonts();
    let tree = usvg::Tree::from_str(svg, &opt)?;
    let size = tree.size().to_int_size();
    let (w, h) = (size.width() * 2, size.height() * 2);
    let mut pix = tiny_skia::Pixmap::new(w, h)
        .ok_or_else(|| anyhow::anyhow!("cannot allocate a {w}x{h} picture"))?;
    pix.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(2.0, 2.0),
        &mut pix.as_mut(),
    );
    Ok(pix.encode_png()?)
}

/// `grasp4 plot FILE|DIR... -o OUT`: one picture per input (into the directory OUT when there
/// are several inputs, a directory among them, or OUT is a directory); a bad input is
/// reported on stderr and the others are still drawn; the worst exit code wins.
fn plot_command(args: PlotArgs) -> Result<ExitCode> {
    let many = args.files.len() > 1 || args.files.iter().any(|f| f.is_dir());
    let into_dir =
        many || args.output.is_dir() || args.output.as_os_str().to_string_lossy().ends_with('/');
    if !into_dir {
        let picture = match picture_format(&args.output, args.format) {
            Ok(f) => f,
            Err(e) => {
                let _ = writeln!(std::io::stderr(), "grasp4: -o: {e:#}");
                return Ok(ExitCode::from(2));
            }
        };
        let code = plot_or_report(&args, &args.files[0], &args.output, picture)?;
        return Ok(ExitCode::from(code));
    }
    if args.output.as_os_str() == "-" {
        let _ = writeln!(
            std::io::stderr(),
            "grasp4: -o -: several pictures need a directory (-o DIR/), not standard output"
        );
        return Ok(ExitCode::from(2));
    }
    let picture = args.format.unwrap_or(PictureFormat::Svg);
    if let Err(e) = std::fs::create_dir_all(&args.output) {
        let _ = writeln!(
            std::io::stderr(),
            "grasp4: -o {}: cannot create the directory: {e}",
            args.output.display()
        );
        return Ok(ExitCode::from(2));
    }
    let mut worst = 0u8;
    let mut written: std::collections::HashMap<PathBuf, PathBuf> = Default::default();
    for source in batch::expand_paths(&args.files) {
        let code = match source {
            Err((path, msg)) => {
                let _ = writeln!(std::io::stderr(), "grasp4: {}: {msg}", path.display());
                2
            }
            Ok(path) => {
                let stem = path
                    .file_stem()
                    .and_then(|s| s.to_str())
                    .filter(|_| path.as_os_str() != "-")
                    .unwrap_or("stdin");
                let out = args.output.join(format!("{stem}.{}", picture.name()));
                if let Some(first) = written.insert(out.clone(), path.clone()) {
                    let _ = writeln!(
                        std::io::stderr(),
                        "grasp4: {}: not drawn: {} is the picture of {} already",
                        path.display(),
                        out.display(),
                        first.display()
                    );
                    2
                } else {
                    plot_or_report(&args, &path, &out, picture)?
                }
            }
        };
        worst = worst.max(code);
    }
    Ok(ExitCode::from(worst))
}

/// One picture: the exit code (0 force closure, 1 none, 2 a bad input, reported on stderr).
/// Only a failure to write the picture is an `Err`.
fn plot_or_report(
    args: &PlotArgs,
    file: &std::path::Path,
    out: &std::path::Path,
    picture: PictureFormat,
) -> Result<u8> {
    let name = file.display().to_string();
    match plot_one(args, file) {
        Ok((svg, fc)) => {
            write_picture(out, picture, &svg)?;
            Ok(if fc { 0 } else { 1 })
        }
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "grasp4: {name}: {e:#}");
            Ok(2)
        }
    }
}

/// The SVG of one input and whether its grasp is force closure.
fn plot_one(args: &PlotArgs, file: &std::path::Path) -> Result<(String, bool)> {
    let name = file.display().to_string();
    let (text, format) = batch::read_source(file, args.input_format)?;
    let info = drawing::import_info(&text, format);
    // A polygon without fingers (a drawing, say), or `--synth`: the four fingers that
    // `grasp4 synth` places.
    if args.synth || !drawing::has_fingers(&text, format) {
        return plot_synth(&name, &text, format, info);
    }
    let loaded = input::load_at(
        &text,
        format,
        1,
        LoadOptions {
            fourth_edge: args.fourth_edge,
            size: Default::default(),
        },
    )?;
    let solved = output::Solved::new(&loaded);
    let svg = render_plot(&name, &solved, &info.0);
    // The winning edge has force closure iff some edge has (the ranking puts those first).
    Ok((svg, solved.solution.force_closure()))
}

/// `grasp4 plot` of a polygon without fingers: synthesise the four (as `grasp4 synth` does,
/// with the file's `synth.tol`) and draw them on the part with its holes. Returns the SVG and
/// whether the grasp is force closure.
fn plot_synth(
    file: &str,
    text: &str,
    format: InputFormat,
    (holes, import): (Vec<Vec<[f64; 2]>>, Option<String>),
) -> Result<(String, bool)> {
    use grasp4::plot::{PartContact, PartPlot, render_part};
    let loaded = input::load_synth_at(text, format, 1)?;
    let opts = grasp4::synth::SynthOptions {
        tol: loaded
            .tol
            .unwrap_or(grasp4::synth::SynthOptions::default().tol),
        ..Default::default()
    };
    let result = grasp4::synth::synthesize(&loaded.problem, &opts)
        .map_err(|e| failure::InputError::problem(e.field(), &e.kind().to_string()))?;
    let contacts: Vec<PartContact> = result
        .contacts
        .iter()
        .map(|c| PartContact {
            point: c.point,
            normal: [c.alpha.cos(), c.alpha.sin()],
        })
        .collect();
    let title = plot_title(loaded.name.as_deref(), file);
    let grasp = if result.force_closure {
        format!(
            "synth: Q = {:.4} (proven bound {:.4})",
            result.quality, result.upper_bound
        )
    } else {
        "synth: no force-closure grasp".to_string()
    };
    let caption = match import {
        Some(i) => format!("{grasp}; {i}"),
        None => grasp,
    };
    let svg = render_part(&PartPlot {
        title: &title,
        caption: &caption,
        polygon: &loaded.problem.polygon,
        holes: &holes,
        center: Some(loaded.problem.center_point()),
        contacts: &contacts,
    });
    Ok((svg, result.force_closure))
}

/// A drawing given to a command that needs fingers: say how to get there.
fn no_fingers_in_a_drawing(file: &str, command: &str) -> Result<()> {
    if drawing::is_drawing(std::path::Path::new(file)) {
        anyhow::bail!(
            "a drawing is a polygon without fingers, and `grasp4 {command}` needs three of them: \
             write a problem file with `grasp4 outline {file} > part.toml`, give three \
             [[fingers]] (by `point`) and a [fourth] edge, then `grasp4 {command} part.toml`; \
             `grasp4 synth {file}` places all four fingers itself"
        );
    }
    Ok(())
}

/// `grasp4 outline`: the drawing's polygon as a problem file on stdout.
fn outline_command(args: OutlineArgs) -> Result<ExitCode> {
    let name = args.file.display().to_string();
    let opts = grasp4::import::ImportOptions {
        layer: args.layer.clone(),
        part: args.part,
        tolerance: args.tolerance,
        gap: args.gap,
    };
    let result = (|| -> Result<String> {
        if args.file.is_dir() {
            anyhow::bail!(
                "is a directory: `grasp4 outline` prints one drawing's problem file; give a .dxf \
                 or .svg file (`grasp4 synth {name}` takes every drawing in it)"
            );
        }
        if !drawing::is_drawing(&args.file) {
            anyhow::bail!("expected a .dxf or .svg drawing");
        }
        let o = drawing::read_outline(&args.file, &opts)?;
        let stem = args
            .file
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("outline");
        Ok(match args.format {
            OutlineFormat::Toml => drawing::outline_toml(&name, stem, &o),
            OutlineFormat::Json => drawing::outline_json(&name, stem, &o),
            OutlineFormat::Table => drawing::outline_table(&name, &o),
        })
    })();
    match result {
        Ok(text) => print_bytes(text.as_bytes()),
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "grasp4: {name}: {e:#}");
            Ok(ExitCode::from(2))
        }
    }
}
