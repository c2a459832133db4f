//! Flags (clap) and the commands: inputs in, one record per input out, a meaningful exit code.
//!
//! Exit codes: 0 = every input has an optimum (`solve`) or is force closure (`quality`);
//! 1 = some valid input has no force closure; 2 = bad input or usage (the worst code of a batch
//! wins).

pub mod batch;
pub mod drawing;
pub mod input;
pub mod output;
pub mod synth_out;

use anyhow::Result;
use batch::{Good, Outcome, Settings, Task};
use clap::{Parser, Subcommand};
use input::{EdgeSel, InputFormat, LoadOptions};
use output::{Format, Precision};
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
    /// The best place for all four fingers, with a proven upper bound (beyond the paper).
    Synth(SynthArgs),
    /// Draw the grasp and its quality curves (the paper's Figs. 4 and 5) as SVG.
    Plot(PlotArgs),
    /// The polygon of a DXF or SVG drawing, printed as a ready problem file.
    Outline(OutlineArgs),
}

/// `grasp4 outline --format`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum OutlineFormat {
    /// A TOML problem file with comments and a `[[fingers]]` template.
    Toml,
    /// A JSON problem file.
    Json,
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
    /// Also draw the grasp and its quality curves to this SVG file (one input file only).
    #[arg(long, value_name = "OUT")]
    plot: Option<PathBuf>,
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
    /// How many edge multisets to list in `top`.
    #[arg(long, value_name = "K", default_value_t = 5)]
    top: usize,
    /// Independent contact regions: every placement inside them keeps Q >= F x quality
    /// (0 < F < 1).
    #[arg(long, value_name = "F")]
    regions: Option<f64>,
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

#[derive(clap::Args, Debug)]
struct PlotArgs {
    /// The problem file (.toml or .json), as for `solve`; `-` reads standard input.
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// Where to write the picture (`-`: standard output).
    #[arg(short, long, value_name = "OUT")]
    output: PathBuf,
    /// Picture format (default: from OUT's extension, `.png` for PNG, else SVG).
    #[arg(long, value_enum)]
    format: Option<PictureFormat>,
    /// Format of standard input (`-`).
    #[arg(long, value_enum, default_value_t = InputFormat::Toml)]
    input_format: InputFormat,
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
                },
                plot: args.plot.clone(),
            };
            match &args.plot {
                None => run_task(&task, &args.common),
                Some(_) => solve_and_plot(&task, &args.common),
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

    /// Appends the record in the chosen format (tables default to 4 decimals).
    fn write(
        &self,
        out: &mut Vec<u8>,
        json: impl FnOnce(Precision, &mut Vec<u8>),
        table: impl FnOnce(u32) -> String,
    ) {
        match self.format {
            Format::Json => json(self.precision, out),
            Format::Table => out.extend_from_slice(table(self.decimals.unwrap_or(4)).as_bytes()),
        }
    }
}

/// The outcome of one good input.
fn good(force_closure: bool, case: Option<u8>) -> Good {
    Good {
        outcome: if force_closure {
            Outcome::Solved
        } else {
            Outcome::NoForceClosure
        },
        case,
    }
}

/// `grasp4 solve`.
struct SolveTask {
    emit: Emit,
    opts: LoadOptions,
    /// `--plot OUT`: the picture of the solution, drawn from the same solve as the record.
    plot: Option<PathBuf>,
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
        no_fingers_in_a_drawing(file, "solve")?;
        let first_line = line.unwrap_or(1) as usize;
        let loaded = input::load_at(text, format, first_line, self.opts)?;
        let solved = output::Solved::new(&loaded);
        if let Some(out) = &self.plot {
            let (holes, _) = drawing::import_info(text, format);
            write_svg(out, &render_plot(file, &solved, &holes))?;
        }
        let report = output::Report::new(file, &solved);
        self.emit.write(
            out,
            |p, o| report.write_json(line, p, o),
            |d| report.to_table(d),
        );
        Ok(good(report.force_closure(), report.case()))
    }
}

/// `grasp4 quality`.
struct QualityTask {
    emit: Emit,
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
        no_fingers_in_a_drawing(file, "quality")?;
        let loaded = input::load_grasp_at(text, format, first_line)?;
        let report = output::GraspReport::new(file, &loaded);
        self.emit.write(
            out,
            |p, o| report.write_json(line, p, o),
            |d| report.to_table(d),
        );
        Ok(good(report.force_closure(), None))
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
        top: args.top,
        regions: args.regions,
        timings: args.timings,
    };
    run_task(&task, &args.common)
}

/// `grasp4 synth`.
struct SynthTask {
    emit: Emit,
    tol: Option<f64>,
    top: usize,
    regions: Option<f64>,
    timings: bool,
}

impl Task for SynthTask {
    fn name(&self) -> &'static str {
        "synth"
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
        let loaded = input::load_synth_at(text, format, first_line)?;
        let opts = grasp4::synth::SynthOptions {
            tol: self
                .tol
                .or(loaded.tol)
                .unwrap_or(grasp4::synth::SynthOptions::default().tol),
            top: self.top,
            regions: self.regions,
            ..Default::default()
        };
        let start = std::time::Instant::now();
        let result = grasp4::synth::synthesize(&loaded.problem, &opts).map_err(|e| {
            // Only the flags can be wrong here (the file was validated on loading).
            let field = match e.field.as_str() {
                "tol" => "--tol",
                "regions" => "--regions",
                other => other,
            };
            anyhow::anyhow!("invalid problem: {}: {}", field, e.kind)
        })?;
        let report = crate::cli::synth_out::SynthReport {
            file,
            loaded: &loaded,
            result,
            seconds: start.elapsed().as_secs_f64(),
        };
        self.emit.write(
            out,
            |p, o| report.write_json(line, p, self.timings, o),
            |d| report.to_table(d),
        );
        Ok(good(report.result.force_closure, None))
    }
}

/// The SVG of one solved `solve` problem (single fourth edge; with `"any"`, the winning edge).
/// It draws the solution it is given: rendering never solves.
fn render_plot(file: &str, solved: &output::Solved, holes: &[Vec<[f64; 2]>]) -> String {
    use grasp4::plot::{PlotInput, PolygonPlot, render};
    let loaded = solved.loaded;
    let title = loaded.name.clone().unwrap_or_else(|| {
        std::path::Path::new(file)
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or(file)
            .to_string()
    });
    match (solved.prepared(), &loaded.kind) {
        (Some((problem, prep)), _) => render(&PlotInput {
            title: &title,
            problem: &prep.problem,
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
fn solve_and_plot(task: &SolveTask, c: &Common) -> Result<ExitCode> {
    let single = c.lines.is_none() && c.files.len() == 1 && !c.files[0].is_dir();
    if !single {
        let _ = writeln!(
            std::io::stderr(),
            "grasp4: --plot needs exactly one input file (not a directory or --lines)"
        );
        return Ok(ExitCode::from(2));
    }
    run_task(task, c)
}

fn write_svg(path: &std::path::Path, svg: &str) -> Result<()> {
    write_bytes(path, svg.as_bytes())
}

fn write_bytes(path: &std::path::Path, bytes: &[u8]) -> Result<()> {
    use anyhow::Context;
    if path.as_os_str() == "-" {
        let mut out = std::io::stdout().lock();
        out.write_all(bytes)?;
        out.flush()?;
        Ok(())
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

fn plot_command(args: PlotArgs) -> Result<ExitCode> {
    use std::io::Read;
    let name = args.file.display().to_string();
    let loaded = (|| -> Result<(String, InputFormat)> {
        let (text, format) = if args.file.as_os_str() == "-" {
            let mut s = String::new();
            std::io::stdin().read_to_string(&mut s)?;
            (s, args.input_format)
        } else {
            batch::read_source(&args.file, args.input_format)?
        };
        Ok((text, format))
    })()
    .and_then(|(text, format)| {
        let info = drawing::import_info(&text, format);
        // A polygon without fingers (a drawing, say), or `--synth`: the four fingers that
        // `grasp4 synth` places.
        if args.synth || !drawing::has_fingers(&text, format) {
            return Ok(Err((text, format, info)));
        }
        Ok(Ok((
            input::load_at(&text, format, 1, LoadOptions::default())?,
            info,
        )))
    });
    let (loaded, (holes, _)) = match loaded {
        Ok(Ok(l)) => l,
        Ok(Err((text, format, info))) => match plot_synth(&name, &text, format, info) {
            Ok((svg, fc)) => {
                write_picture(&args, &svg)?;
                return Ok(ExitCode::from(if fc { 0 } else { 1 }));
            }
            Err(e) => {
                let _ = writeln!(std::io::stderr(), "grasp4: {name}: {e:#}");
                return Ok(ExitCode::from(2));
            }
        },
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "grasp4: {name}: {e:#}");
            return Ok(ExitCode::from(2));
        }
    };
    let solved = output::Solved::new(&loaded);
    let svg = render_plot(&name, &solved, &holes);
    write_picture(&args, &svg)?;
    // The winning edge has force closure iff some edge has (the ranking puts those first).
    let fc = solved.solution.force_closure;
    Ok(ExitCode::from(if fc { 0 } else { 1 }))
}

/// Writes the picture as SVG or PNG (by `--format`, else OUT's extension).
fn write_picture(args: &PlotArgs, svg: &str) -> Result<()> {
    let png = match args.format {
        Some(f) => f == PictureFormat::Png,
        None => args
            .output
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("png")),
    };
    if png {
        let bytes = rasterise(svg)?;
        write_bytes(&args.output, &bytes)?;
    } else {
        write_svg(&args.output, svg)?;
    }
    Ok(())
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
        .map_err(|e| anyhow::anyhow!("invalid problem: {e}"))?;
    let contacts: Vec<PartContact> = result
        .contacts
        .iter()
        .map(|c| PartContact {
            point: c.point,
            normal: [c.alpha.cos(), c.alpha.sin()],
        })
        .collect();
    let title = loaded.name.clone().unwrap_or_else(|| {
        std::path::Path::new(file)
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or(file)
            .to_string()
    });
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
        center: Some(loaded.problem.center),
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
        })
    })();
    match result {
        Ok(text) => {
            let mut out = std::io::stdout().lock();
            out.write_all(text.as_bytes())?;
            out.flush()?;
            Ok(ExitCode::SUCCESS)
        }
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "grasp4: {name}: {e:#}");
            Ok(ExitCode::from(2))
        }
    }
}
