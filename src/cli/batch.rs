//! The batch machinery shared by `solve` and `quality`: inputs (files, directories, JSON
//! Lines), processed in parallel and written in input order, error records, the exit code,
//! `--summary` and the progress bar.
//!
//! Every input is processed independently, its record appended to the buffer of its run of
//! consecutive inputs, and the buffers are written in input order, so the output does not
//! depend on `--jobs`, byte for byte. JSON Lines are streamed through a three-stage pipeline:
//! while the workers solve chunk k (8,192 lines or 8 MiB), this thread writes the records of
//! chunk k − 1 and reads chunk k + 1; at most three chunks are in memory, whatever the length of
//! the input.

use crate::cli::input::InputFormat;
use crate::cli::output::{self, Format};
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use std::io::{BufRead, BufReader, IsTerminal, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Severity of one input's outcome, ordered so that the worst wins (it is the exit code).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Outcome {
    /// An optimum (`solve`) or a force-closure grasp (`quality`).
    Solved = 0,
    /// A valid input without force closure.
    NoForceClosure = 1,
    /// A bad input.
    Bad = 2,
}

/// What a good input gave.
#[derive(Debug, Clone, Copy)]
pub struct Good {
    /// Solved or no force closure.
    pub outcome: Outcome,
    /// Proposition 3's case (`solve` with force closure).
    pub case: Option<u8>,
}

impl Good {
    /// A good input with or without force closure, and its case (`solve`).
    pub fn new(force_closure: bool, case: Option<u8>) -> Self {
        Good {
            outcome: if force_closure {
                Outcome::Solved
            } else {
                Outcome::NoForceClosure
            },
            case,
        }
    }
}

/// One input as a task sees it: its text and where it came from.
#[derive(Debug, Clone, Copy)]
pub struct Input<'a> {
    /// The path (or `-`).
    pub file: &'a str,
    /// Its line in a JSON Lines file (1-based).
    pub line: Option<u64>,
    /// The text of one problem.
    pub text: &'a str,
    /// How to parse it.
    pub format: InputFormat,
}

impl Input<'_> {
    /// The line of the file where `text` starts (for parser positions).
    pub fn first_line(&self) -> usize {
        self.line.unwrap_or(1) as usize
    }
}

/// One command's work on one input.
pub trait Task: Sync {
    /// The command's name (`solve`, `quality`), for the table format's error blocks.
    fn name(&self) -> &'static str;
    /// The summary's word for [`Outcome::Solved`].
    fn solved_word(&self) -> &'static str {
        "force closure"
    }
    /// Parses, validates and processes one input, appending its record to `out`.
    fn run(&self, input: &Input, out: &mut Vec<u8>) -> Result<Good>;
}

/// How a batch runs.
#[derive(Debug, Clone, Copy)]
pub struct Settings {
    /// Output format (for error records).
    pub format: Format,
    /// `--jobs` (0: all cores).
    pub jobs: usize,
    /// `--summary`.
    pub summary: bool,
    /// Format of standard input (`-`) as a file.
    pub stdin_format: Option<InputFormat>,
}

/// Lines of a JSON Lines file solved together (then written, then the next chunk is read).
const LINES_PER_CHUNK: usize = 8192;
/// A chunk also ends after this many bytes (very long lines).
const BYTES_PER_CHUNK: usize = 8 << 20;
/// Files read and solved together.
const FILES_PER_CHUNK: usize = 256;
/// Inputs per parallel task within a chunk.
const PER_TASK: usize = 64;

/// Which input a result is about.
enum Who {
    /// A file (its label).
    File(String),
    /// A line of the JSON Lines file.
    Line(u64),
}

/// The results of consecutive inputs, before they are written.
struct Done {
    /// Their records (or error records / blocks), in order, ready to write.
    out: Vec<u8>,
    /// Each input's outcome (`Err`: bad, with the message for stderr).
    items: Vec<(std::result::Result<Good, String>, Who)>,
}

/// Output buffers, reused from chunk to chunk (fresh ones cost page faults).
static BUFFERS: Mutex<Vec<Vec<u8>>> = Mutex::new(Vec::new());

impl Done {
    fn with_capacity(n: usize) -> Self {
        let out = BUFFERS
            .lock()
            .ok()
            .and_then(|mut b| b.pop())
            .unwrap_or_else(|| Vec::with_capacity(n * 1024));
        Done {
            out,
            items: Vec::with_capacity(n),
        }
    }

    /// Gives the output buffer back for reuse.
    fn recycle(mut self) {
        self.out.clear();
        if let Ok(mut b) = BUFFERS.lock()
            && b.len() < 1024
        {
            b.push(self.out);
        }
    }
}

/// Counts for the exit code and `--summary`.
#[derive(Debug, Default)]
struct Counts {
    solved: u64,
    no_fc: u64,
    bad: u64,
    cases: [u64; 4],
}

impl Counts {
    fn add(&mut self, r: &std::result::Result<Good, String>) {
        match r {
            Ok(g) if g.outcome == Outcome::Solved => {
                self.solved += 1;
                if let Some(c) = g.case.filter(|c| (1..=4).contains(c)) {
                    self.cases[c as usize - 1] += 1;
                }
            }
            Ok(_) => self.no_fc += 1,
            Err(_) => self.bad += 1,
        }
    }

    fn worst(&self) -> Outcome {
        if self.bad > 0 {
            Outcome::Bad
        } else if self.no_fc > 0 {
            Outcome::NoForceClosure
        } else {
            Outcome::Solved
        }
    }

    fn total(&self) -> u64 {
        self.solved + self.no_fc + self.bad
    }
}

/// Writes a line to stderr, ignoring a closed stderr (`eprintln!` would panic).
fn eprint_line(msg: &str) {
    let mut e = std::io::stderr().lock();
    let _ = writeln!(e, "{msg}");
}

/// The progress bar: drawn on stderr only when it is a terminal and the batch is long (more
/// than 1,000 inputs, or running for more than a second).
struct Progress {
    bar: ProgressBar,
    /// Counting bytes (JSON Lines) rather than inputs.
    bytes: bool,
    tty: bool,
    shown: bool,
    start: Instant,
}

impl Progress {
    /// `len`: the number of inputs, or (for JSON Lines) the file's size in bytes.
    fn new(len: Option<u64>, bytes: bool) -> Self {
        let tty = std::io::stderr().is_terminal();
        let bar = ProgressBar::with_draw_target(len, ProgressDrawTarget::hidden());
        let template = match (len.is_some(), bytes) {
            (true, true) => {
                "{elapsed_precise} [{wide_bar}] {bytes}/{total_bytes}, {msg}, eta {eta}"
            }
            (true, false) => "{elapsed_precise} [{wide_bar}] {pos}/{len}, {msg}, eta {eta}",
            (false, _) => "{elapsed_precise} {spinner} {msg}",
        };
        if let Ok(style) = ProgressStyle::with_template(template) {
            bar.set_style(style.progress_chars("=> "));
        }
        Progress {
            bar,
            bytes: len.is_none() || bytes,
            tty,
            shown: false,
            start: Instant::now(),
        }
    }

    /// After `items` inputs, at `pos` (inputs or bytes); `total_items` if known in advance.
    fn update(&mut self, items: u64, pos: u64, total_items: Option<u64>) {
        if !self.tty {
            return;
        }
        if !self.shown
            && (items > 1000
                || total_items.is_some_and(|n| n > 1000)
                || self.start.elapsed() > Duration::from_secs(1))
        {
            self.shown = true;
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        if self.shown {
            self.bar.set_position(pos);
            let secs = self.start.elapsed().as_secs_f64().max(1e-9);
            let rate = items as f64 / secs;
            self.bar.set_message(if self.bytes {
                format!("{items} inputs, {rate:.0}/s")
            } else {
                format!("{rate:.0}/s")
            });
        }
    }

    fn eprint(&self, msg: &str) {
        if self.shown {
            self.bar.suspend(|| eprint_line(msg));
        } else {
            eprint_line(msg);
        }
    }

    fn finish(&self) {
        if self.shown {
            self.bar.finish_and_clear();
        }
    }
}

/// Writes the outputs of a chunk in order, messages on stderr, and counts. `label`: the
/// file of JSON Lines results.
fn emit(
    done: Done,
    label: &str,
    out: &mut impl Write,
    counts: &mut Counts,
    progress: &Progress,
) -> Result<()> {
    out.write_all(&done.out)?;
    for (result, who) in &done.items {
        if let Err(msg) = result {
            match who {
                Who::File(f) => progress.eprint(&format!("grasp4: {f}: {msg}")),
                Who::Line(n) => progress.eprint(&format!("grasp4: {label}:{n}: {msg}")),
            }
        }
        counts.add(result);
    }
    done.recycle();
    Ok(())
}

/// Runs one input, appending its record to `out`; `batch`: a bad input gets an error record
/// (else only its message).
fn run_one<T: Task>(
    task: &T,
    settings: &Settings,
    batch: bool,
    file: &str,
    line: Option<u64>,
    text: Result<(&str, InputFormat)>,
    out: &mut Vec<u8>,
) -> std::result::Result<Good, String> {
    let start = out.len();
    let result = text
        .and_then(|(text, format)| {
            let input = Input {
                file,
                line,
                text,
                format,
            };
            task.run(&input, out)
        })
        .map_err(|e| format!("{e:#}"));
    if let Err(msg) = &result {
        out.truncate(start);
        if batch {
            match settings.format {
                Format::Json => output::write_error_json(file, line, msg, out),
                Format::Table => {
                    let mut s = String::new();
                    output::write_error_table(task.name(), file, line, msg, &mut s);
                    out.extend_from_slice(s.as_bytes());
                }
            }
        }
    }
    result
}

/// A file input, or one that failed before reading (an empty or unreadable directory).
enum Source {
    File(PathBuf),
    Failed(PathBuf, String),
}

/// A problem file (`.toml`, `.json`) or a drawing (`.dxf`, `.svg`: a polygon without fingers,
/// which `synth` takes and `solve` / `quality` answer with an error record saying why).
fn is_input(p: &Path) -> bool {
    super::drawing::is_drawing(p)
        || p.extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("toml") || e.eq_ignore_ascii_case("json"))
}

/// Every `*.toml` / `*.json` / `*.dxf` / `*.svg` file under `dir`, recursively (not following
/// links to directories), sorted by path.
fn walk(dir: &Path, found: &mut Vec<PathBuf>) -> std::io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        let path = entry.path();
        if entry.file_type()?.is_dir() {
            walk(&path, found)?;
        } else if is_input(&path) && path.is_file() {
            found.push(path);
        }
    }
    Ok(())
}

fn expand(args: &[PathBuf]) -> Vec<Source> {
    let mut sources = Vec::new();
    for a in args {
        if a.as_os_str() != "-" && a.is_dir() {
            let mut found = Vec::new();
            match walk(a, &mut found) {
                Err(e) => sources.push(Source::Failed(
                    a.clone(),
                    format!("cannot read directory: {e}"),
                )),
                Ok(()) if found.is_empty() => sources.push(Source::Failed(
                    a.clone(),
                    "no .toml, .json, .dxf or .svg files in this directory".into(),
                )),
                Ok(()) => {
                    found.sort();
                    sources.extend(found.into_iter().map(Source::File));
                }
            }
        } else {
            sources.push(Source::File(a.clone()));
        }
    }
    sources
}

/// The text of one input and its format: `--input-format` when given (for any input), else a
/// file's extension, else the content ([`InputFormat::sniff`]); a byte-order mark is dropped.
pub(crate) fn read_source(path: &Path, flag: Option<InputFormat>) -> Result<(String, InputFormat)> {
    if path.as_os_str() == "-" {
        let mut s = String::new();
        std::io::stdin()
            .read_to_string(&mut s)
            .context("cannot read standard input")?;
        let s = strip_bom(s);
        let format = flag.unwrap_or_else(|| InputFormat::sniff(&s));
        return Ok((s, format));
    }
    if !path.exists() {
        anyhow::bail!("no such file or directory");
    }
    // A drawing is the polygon `grasp4 outline` prints (no fingers).
    if super::drawing::is_drawing(path) {
        return Ok((super::drawing::drawing_as_problem(path)?, InputFormat::Toml));
    }
    let text = strip_bom(std::fs::read_to_string(path).context("cannot read file")?);
    // The extension decides; another extension is read by its content.
    let format = match flag {
        Some(f) => f,
        None => InputFormat::from_path(path).unwrap_or_else(|_| InputFormat::sniff(&text)),
    };
    // `outline = "part.dxf"`: the drawing's polygon in place of `vertices`.
    if text.contains("outline")
        && let Some(t) = super::drawing::expand_outline(&text, format == InputFormat::Json, path)?
    {
        return Ok((t, InputFormat::Toml));
    }
    Ok((text, format))
}

/// A UTF-8 byte-order mark (some Windows editors write one) is not part of the text.
fn strip_bom(s: String) -> String {
    match s.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_string(),
        None => s,
    }
}

fn pool(jobs: usize) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .context("cannot start the worker threads")
}

/// Files and directories: one record per file, in order. Exactly one argument that is a file
/// (or `-`) is the *single-file* case, where a bad input prints nothing on stdout.
pub fn run_files<T: Task>(
    task: &T,
    settings: &Settings,
    args: &[PathBuf],
    out: &mut impl Write,
) -> Result<Outcome> {
    let batch = !(args.len() == 1 && (args[0].as_os_str() == "-" || !args[0].is_dir()));
    let sources = expand(args);
    let pool = pool(settings.jobs)?;
    let total = sources.len() as u64;
    let mut progress = Progress::new(Some(total), false);
    let mut counts = Counts::default();
    for chunk in sources.chunks(FILES_PER_CHUNK) {
        let done: Vec<Done> = pool.install(|| {
            chunk
                .par_iter()
                .map(|s| {
                    let mut d = Done::with_capacity(1);
                    let (label, text) = match s {
                        Source::File(p) => (
                            p.display().to_string(),
                            read_source(p, settings.stdin_format),
                        ),
                        Source::Failed(p, msg) => {
                            (p.display().to_string(), Err(anyhow::anyhow!("{msg}")))
                        }
                    };
                    let text = text.as_ref().map(|(t, f)| (t.as_str(), *f));
                    let r = run_one(
                        task,
                        settings,
                        batch,
                        &label,
                        None,
                        text.map_err(clone_err),
                        &mut d.out,
                    );
                    d.items.push((r, Who::File(label)));
                    d
                })
                .collect()
        });
        for d in done {
            emit(d, "", out, &mut counts, &progress)?;
        }
        progress.update(counts.total(), counts.total(), Some(total));
    }
    out.flush()?;
    progress.finish();
    finish(task, settings, &counts);
    Ok(counts.worst())
}

/// `anyhow::Error` is not `Clone`; its chain, formatted, is all that is kept.
fn clone_err(e: &anyhow::Error) -> anyhow::Error {
    anyhow::anyhow!("{e:#}")
}

/// A chunk of JSON Lines: the bytes, and each non-blank line's range and number.
struct Chunk {
    buf: Vec<u8>,
    lines: Vec<(usize, usize, u64)>,
}

/// Reads up to a chunk of lines; blank lines are skipped but counted. False at the end.
fn read_chunk(r: &mut impl BufRead, chunk: &mut Chunk, line_no: &mut u64) -> Result<bool> {
    chunk.buf.clear();
    chunk.lines.clear();
    let mut any = false;
    while chunk.lines.len() < LINES_PER_CHUNK && chunk.buf.len() < BYTES_PER_CHUNK {
        let start = chunk.buf.len();
        let n = r.read_until(b'\n', &mut chunk.buf).context("cannot read")?;
        if n == 0 {
            break;
        }
        any = true;
        *line_no += 1;
        let mut end = chunk.buf.len();
        while end > start && matches!(chunk.buf[end - 1], b'\n' | b'\r') {
            end -= 1;
        }
        if chunk.buf[start..end].iter().all(u8::is_ascii_whitespace) {
            chunk.buf.truncate(start);
            continue;
        }
        chunk.lines.push((start, end, *line_no));
    }
    Ok(any)
}

/// Solves the lines of a chunk in parallel (on the current pool), results in order.
fn solve_chunk<T: Task>(task: &T, settings: &Settings, label: &str, chunk: &Chunk) -> Vec<Done> {
    let buf = &chunk.buf;
    chunk
        .lines
        .par_chunks(PER_TASK)
        .map(|lines| {
            let mut d = Done::with_capacity(lines.len());
            for &(s, e, n) in lines {
                let text = std::str::from_utf8(&buf[s..e])
                    .map(|t| (t, InputFormat::Json))
                    .map_err(|_| anyhow::anyhow!("the line is not valid UTF-8"));
                let r = run_one(task, settings, true, label, Some(n), text, &mut d.out);
                d.items.push((r, Who::Line(n)));
            }
            d
        })
        .collect()
}

/// `--lines FILE|-`: one JSON problem per line, streamed in chunks.
pub fn run_lines<T: Task>(
    task: &T,
    settings: &Settings,
    path: &Path,
    out: &mut impl Write,
) -> Result<Outcome> {
    let label = if path.as_os_str() == "-" {
        "-".to_string()
    } else {
        path.display().to_string()
    };
    let (reader, size): (Box<dyn Read>, Option<u64>) = if path.as_os_str() == "-" {
        (Box::new(std::io::stdin().lock()), None)
    } else {
        let f = std::fs::File::open(path).with_context(|| format!("{label}: cannot read file"))?;
        let size = f.metadata().ok().filter(|m| m.is_file()).map(|m| m.len());
        (Box::new(f), size)
    };
    let mut reader = BufReader::with_capacity(1 << 20, reader);
    let pool = pool(settings.jobs)?;
    let mut progress = Progress::new(size, true);
    let mut counts = Counts::default();
    let mut chunk = Chunk {
        buf: Vec::with_capacity(BYTES_PER_CHUNK / 4),
        lines: Vec::with_capacity(LINES_PER_CHUNK),
    };
    let mut next = Chunk {
        buf: Vec::with_capacity(BYTES_PER_CHUNK / 4),
        lines: Vec::with_capacity(LINES_PER_CHUNK),
    };
    let mut line_no = 0u64;
    let mut consumed = 0u64;
    let read_error = |e: anyhow::Error| e.context(format!("{label}: cannot read"));
    let mut more = read_chunk(&mut reader, &mut chunk, &mut line_no).map_err(read_error)?;
    let mut pending: Option<Vec<Done>> = None;
    // A pipeline of three stages: while the workers solve chunk k, this thread writes the
    // results of chunk k - 1 and reads chunk k + 1.
    while more {
        consumed += chunk.buf.len() as u64;
        let mut solved: Option<Vec<Done>> = None;
        let mut io: Result<bool> = Ok(false);
        pool.in_place_scope(|scope| {
            let (current, solved, name) = (&chunk, &mut solved, label.as_str());
            scope.spawn(move |_| *solved = Some(solve_chunk(task, settings, name, current)));
            io = (|| {
                if let Some(done) = pending.take() {
                    for d in done {
                        emit(d, &label, out, &mut counts, &progress)?;
                    }
                    progress.update(counts.total(), consumed, None);
                }
                read_chunk(&mut reader, &mut next, &mut line_no).map_err(read_error)
            })();
        });
        more = io?;
        pending = solved;
        std::mem::swap(&mut chunk, &mut next);
    }
    for d in pending.into_iter().flatten() {
        emit(d, &label, out, &mut counts, &progress)?;
    }
    out.flush()?;
    progress.finish();
    finish(task, settings, &counts);
    Ok(counts.worst())
}

fn finish<T: Task>(task: &T, settings: &Settings, c: &Counts) {
    if !settings.summary {
        return;
    }
    eprint_line(&format!(
        "grasp4: summary: {} inputs: {} {}, {} no force closure, {} bad",
        c.total(),
        c.solved,
        task.solved_word(),
        c.no_fc,
        c.bad
    ));
    if task.name() == "solve" {
        eprint_line(&format!(
            "grasp4: solved by case: 1: {}, 2: {}, 3: {}, 4: {}",
            c.cases[0], c.cases[1], c.cases[2], c.cases[3]
        ));
    }
}
