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

use crate::cli::answer::{Answer, Severity};
use crate::cli::failure::InputError;
use crate::cli::input::InputFormat;
use crate::cli::lines;
use crate::cli::output::{self, Format};
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use std::io::{BufRead, BufReader, IsTerminal, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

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
    /// The header of its CSV output (the columns, comma-separated).
    fn csv_header(&self) -> &'static str;
    /// The command's name (`solve`, `quality`), for the table format's error blocks.
    fn name(&self) -> &'static str;
    /// The summary's word for [`Severity::Solved`].
    fn solved_word(&self) -> &'static str {
        "force closure"
    }
    /// Parses, validates and processes one input, appending its record to `out`.
    fn run(&self, input: &Input, out: &mut Vec<u8>) -> std::result::Result<Answer, InputError>;
}

/// How a batch runs.
#[derive(Debug, Clone)]
pub struct Settings {
    /// Output format (for error records).
    pub format: Format,
    /// `--jobs` (0: all cores).
    pub jobs: usize,
    /// `--summary`.
    pub summary: bool,
    /// Format of standard input (`-`) as a file.
    pub stdin_format: Option<InputFormat>,
    /// `--quiet`: no progress bar.
    pub quiet: bool,
    /// `--skip N` (or the records of `--resume OUTPUT`): JSON Lines inputs read but not run.
    pub skip: u64,
    /// `--relative-to DIR`: `file` is written relative to this directory (absolute).
    pub relative_to: Option<PathBuf>,
    /// The CSV header to write first (none after `--skip N` or when resuming a CSV output).
    pub header: Option<&'static str>,
    /// The longest line of `--lines` ([`super::lines::MAX_LINE_BYTES`]).
    pub max_line: usize,
}

impl Settings {
    /// An input's `file` as written in its record: the path as typed, or relative to
    /// `--relative-to`.
    pub fn label(&self, typed: &str) -> String {
        match &self.relative_to {
            Some(dir) if typed != "-" => relative_label(Path::new(typed), dir),
            _ => typed.to_string(),
        }
    }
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
    /// Each input's outcome (`Err`: bad, with the message for stderr) and where its record
    /// ends in `out`.
    items: Vec<(std::result::Result<Answer, String>, Who, usize)>,
    /// A stop was requested before all its inputs were run: the inputs after these are not
    /// done, and nothing after this buffer may be written (the output stays a prefix).
    cut: bool,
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
            cut: false,
        }
    }

    /// Records the outcome of the input whose record was just appended to `out`.
    fn push(&mut self, r: std::result::Result<Answer, String>, who: Who) {
        let end = self.out.len();
        self.items.push((r, who, end));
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

/// Counts for the exit code and `--summary`: of the inputs whose records are written.
#[derive(Debug, Default)]
struct Counts {
    solved: u64,
    no_fc: u64,
    bad: u64,
    cases: [u64; 4],
    /// The line of the last input written (JSON Lines).
    last_line: Option<u64>,
}

impl Counts {
    fn add(&mut self, r: &std::result::Result<Answer, String>) {
        match r {
            Ok(g) if g.outcome == Severity::Solved => {
                self.solved += 1;
                if let Some(c) = g.case.filter(|c| (1..=4).contains(c)) {
                    self.cases[c as usize - 1] += 1;
                }
            }
            Ok(_) => self.no_fc += 1,
            Err(_) => self.bad += 1,
        }
    }

    fn worst(&self) -> Severity {
        if self.bad > 0 {
            Severity::Bad
        } else if self.no_fc > 0 {
            Severity::NoForceClosure
        } else {
            Severity::Solved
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

/// Where the records go (standard output, or the file of `--resume`), unbuffered so that what
/// is counted as written has been handed to the operating system.
pub struct Sink<'w> {
    w: &'w mut dyn Write,
    /// What it is, for error messages: `standard output` or the file's path.
    name: String,
}

impl<'w> Sink<'w> {
    /// `w`, called `name` in error messages.
    pub fn new(w: &'w mut dyn Write, name: impl Into<String>) -> Self {
        Sink {
            w,
            name: name.into(),
        }
    }

    /// Writes `buf`, returning how many of its bytes were accepted before an error.
    fn write_counted(&mut self, buf: &[u8]) -> (usize, std::io::Result<()>) {
        let mut off = 0;
        while off < buf.len() {
            match self.w.write(&buf[off..]) {
                Ok(0) => return (off, Err(std::io::ErrorKind::WriteZero.into())),
                Ok(n) => off += n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => return (off, Err(e)),
            }
        }
        (off, self.w.flush())
    }
}

/// Why a batch stopped before its end.
enum Stop {
    /// SIGINT or SIGTERM.
    Signal(i32),
    /// Writing the output failed (a closed pipe, a full disk); the context names the output.
    Write(anyhow::Error),
}

/// The progress bar: drawn on stderr only when it is a terminal, `--quiet` is not given and
/// the batch is long (more than 1,000 inputs, or running for more than a second).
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
    fn new(len: Option<u64>, bytes: bool, quiet: bool) -> Self {
        let tty = !quiet && std::io::stderr().is_terminal();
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
        let bytes = len.is_none() || bytes;
        // The first frame is drawn before any rate is known: it says so rather than showing an
        // empty field (`3.71 MiB/4.53 MiB, , eta 0s`).
        bar.set_message(Self::message(bytes, 0, None));
        Progress {
            bar,
            bytes,
            tty,
            shown: false,
            start: Instant::now(),
        }
    }

    /// The bar's message after `items` inputs at `rate` per second (unknown at first).
    fn message(bytes: bool, items: u64, rate: Option<f64>) -> String {
        let rate = match rate {
            Some(r) => format!("{r:.0}/s"),
            None => "starting".to_string(),
        };
        if bytes {
            format!("{items} inputs, {rate}")
        } else {
            rate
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
            self.bar
                .set_message(Self::message(self.bytes, items, Some(rate)));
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

/// Writes the records of a chunk in order, messages on stderr, and counts the inputs whose
/// records were written (only those: after a failed write, what was not written is not
/// counted). `label`: the file of JSON Lines results. `Ok(false)`: the chunk was cut by a
/// stop request, nothing after it may be written.
fn emit(
    done: Done,
    label: &str,
    out: &mut Sink,
    counts: &mut Counts,
    progress: &Progress,
) -> std::result::Result<bool, Stop> {
    let (written, result) = out.write_counted(&done.out);
    for (result, who, end) in &done.items {
        if *end > written {
            break;
        }
        match (result, who) {
            (Err(msg), Who::File(f)) => progress.eprint(&format!("grasp4: {f}: {msg}")),
            (Err(msg), Who::Line(n)) => progress.eprint(&format!("grasp4: {label}:{n}: {msg}")),
            _ => {}
        }
        if let Who::Line(n) = who {
            counts.last_line = Some(*n);
        }
        counts.add(result);
    }
    let cut = done.cut;
    done.recycle();
    match result {
        Err(e) => {
            let what = format!("writing {}", out.name);
            Err(Stop::Write(anyhow::Error::new(e).context(what)))
        }
        Ok(()) => Ok(!cut),
    }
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
) -> std::result::Result<Answer, String> {
    let start = out.len();
    let source = text.as_ref().ok().copied();
    let result = text.map_err(InputError::from).and_then(|(text, format)| {
        let input = Input {
            file,
            line,
            text,
            format,
        };
        task.run(&input, out)
    });
    if let Err(e) = &result {
        out.truncate(start);
        if batch {
            // The error record's keys (JSON and CSV), from the error's data: a JSON Lines
            // input's line, else the line the error points at.
            let msg = e.to_string();
            let msg = msg.as_str();
            let name = source.and_then(|(t, f)| problem_name(t, f));
            let info = error_info(file, line, e, name.as_deref(), msg);
            match settings.format {
                Format::Json => output::write_error_json(&info, out),
                Format::Table => {
                    let mut s = String::new();
                    output::write_error_table(task.name(), file, line, msg, &mut s);
                    out.extend_from_slice(s.as_bytes());
                }
                Format::Csv => output::write_error_csv(&info, task.csv_header(), out),
            }
        }
    }
    result.map_err(|e| e.to_string())
}

/// An error record's data: the error's `field`, `line` and `column` (a JSON Lines input's own
/// line first), never read from its message.
fn error_info<'r>(
    file: &'r str,
    line: Option<u64>,
    e: &'r InputError,
    name: Option<&'r str>,
    msg: &'r str,
) -> output::ErrorInfo<'r> {
    output::ErrorInfo {
        file,
        line: line.or(e.line()),
        column: e.column(),
        field: e.field(),
        name,
        error: msg,
    }
}

/// The problem's `name` (for error records): from the parsed text, else from a top-level
/// `name = "…"` line (TOML) or the first `"name": "…"` (JSON) of a text that does not parse.
fn problem_name(text: &str, format: InputFormat) -> Option<String> {
    let parsed = match format {
        InputFormat::Json => serde_json::from_str::<serde_json::Value>(text)
            .ok()
            .map(|v| v.get("name").and_then(|n| n.as_str()).map(str::to_string)),
        InputFormat::Toml => toml::from_str::<toml::Table>(text)
            .ok()
            .map(|t| t.get("name").and_then(|n| n.as_str()).map(str::to_string)),
    };
    if let Some(name) = parsed {
        return name;
    }
    match format {
        InputFormat::Toml => text
            .lines()
            .take_while(|l| !l.trim_start().starts_with('['))
            .filter(|l| l.trim_start().starts_with("name"))
            .find_map(|l| toml::from_str::<toml::Table>(l).ok())
            .and_then(|t| t.get("name")?.as_str().map(str::to_string)),
        InputFormat::Json => {
            let rest = text[text.find("\"name\"")? + 6..].trim_start();
            let rest = rest.strip_prefix(':')?;
            serde_json::Deserializer::from_str(rest)
                .into_iter::<String>()
                .next()?
                .ok()
        }
    }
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

/// Every `*.toml` / `*.json` / `*.dxf` / `*.svg` file under `dir`, recursively (not following links to
/// directories), into `found`; an entry that cannot be read (a subdirectory without
/// permission, say) goes to `failed` with the reason, and the walk goes on: one bad entry
/// never loses the files beside it.
fn walk(dir: &Path, found: &mut Vec<PathBuf>, failed: &mut Vec<(PathBuf, String)>) {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) => {
            failed.push((dir.to_path_buf(), format!("cannot read directory: {e}")));
            return;
        }
    };
    for entry in entries {
        let entry = match entry {
            Ok(e) => e,
            Err(e) => {
                failed.push((dir.to_path_buf(), format!("cannot read directory: {e}")));
                continue;
            }
        };
        let path = entry.path();
        match entry.file_type() {
            Ok(t) if t.is_dir() => walk(&path, found, failed),
            Ok(_) => {
                if is_input(&path) && path.is_file() {
                    found.push(path);
                }
            }
            Err(e) => failed.push((path, format!("cannot read: {e}"))),
        }
    }
}

fn expand(args: &[PathBuf]) -> Vec<Source> {
    let mut sources = Vec::new();
    for a in args {
        if a.as_os_str() != "-" && a.is_dir() {
            let (mut found, mut failed) = (Vec::new(), Vec::new());
            walk(a, &mut found, &mut failed);
            if found.is_empty() && failed.is_empty() {
                sources.push(Source::Failed(
                    a.clone(),
                    "no .toml, .json, .dxf or .svg files in this directory".into(),
                ));
                continue;
            }
            // Files and unreadable entries in one order, by path.
            let mut all: Vec<Source> = found
                .into_iter()
                .map(Source::File)
                .chain(failed.into_iter().map(|(p, m)| Source::Failed(p, m)))
                .collect();
            all.sort_by(|x, y| x.path().cmp(y.path()));
            sources.extend(all);
        } else {
            sources.push(Source::File(a.clone()));
        }
    }
    sources
}

/// The inputs of `args` as [`run_files`] reads them (directories walked, sorted): a file, or
/// an entry that failed before reading with the reason (`grasp4 plot`).
pub(crate) fn expand_paths(
    args: &[PathBuf],
) -> Vec<std::result::Result<PathBuf, (PathBuf, String)>> {
    expand(args)
        .into_iter()
        .map(|s| match s {
            Source::File(p) => Ok(p),
            Source::Failed(p, m) => Err((p, m)),
        })
        .collect()
}

impl Source {
    fn path(&self) -> &Path {
        match self {
            Source::File(p) | Source::Failed(p, _) => p,
        }
    }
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

/// `path` relative to the absolute directory `dir`, both made absolute against the current
/// directory and normalised lexically (`.` and `..` resolved without following links), with
/// `..` for each level of `dir` that `path` is not under.
fn relative_label(path: &Path, dir: &Path) -> String {
    use std::path::Component;
    fn normal(p: &Path) -> Vec<Component<'_>> {
        let mut out: Vec<Component> = Vec::new();
        for c in p.components() {
            match c {
                Component::CurDir => {}
                Component::ParentDir => {
                    if matches!(out.last(), Some(Component::Normal(_))) {
                        out.pop();
                    }
                }
                c => out.push(c),
            }
        }
        out
    }
    let Ok(abs) = std::path::absolute(path) else {
        return path.display().to_string();
    };
    let (p, d) = (normal(&abs), normal(dir));
    let common = p.iter().zip(&d).take_while(|(a, b)| a == b).count();
    if common == 0 {
        // Another drive or root: no relative form.
        return abs.display().to_string();
    }
    let mut rel = PathBuf::new();
    for _ in common..d.len() {
        rel.push("..");
    }
    for c in &p[common..] {
        rel.push(c.as_os_str());
    }
    if rel.as_os_str().is_empty() {
        rel.push(".");
    }
    rel.display().to_string()
}

/// `--relative-to DIR` as an absolute directory (against the current one).
pub fn absolute_dir(dir: &Path) -> Result<PathBuf> {
    std::path::absolute(dir).with_context(|| format!("--relative-to {}", dir.display()))
}

fn pool(jobs: usize) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .context("cannot start the worker threads")
}

/// Files and directories: one record per file, in order. Exactly one argument that is a file
/// (or `-`) is the *single-file* case, where a bad input prints nothing on stdout. Returns the
/// exit code.
pub fn run_files<T: Task>(
    task: &T,
    settings: &Settings,
    args: &[PathBuf],
    out: &mut Sink,
) -> Result<u8> {
    let batch = !(args.len() == 1 && (args[0].as_os_str() == "-" || !args[0].is_dir()));
    let sources = expand(args);
    let pool = pool(settings.jobs)?;
    let total = sources.len() as u64;
    let mut progress = Progress::new(Some(total), false, settings.quiet);
    let mut counts = Counts::default();
    let mut stop = write_header(settings, out);
    'chunks: for chunk in sources.chunks(FILES_PER_CHUNK) {
        if stop.is_some() {
            break;
        }
        if let Some(sig) = super::stop::requested() {
            stop = Some(Stop::Signal(sig));
            break;
        }
        let done: Vec<Done> = pool.install(|| {
            chunk
                .par_iter()
                .map(|s| {
                    let mut d = Done::with_capacity(1);
                    if super::stop::requested().is_some() {
                        d.cut = true;
                        return d;
                    }
                    let (label, text) = match s {
                        Source::File(p) => (
                            p.display().to_string(),
                            read_source(p, settings.stdin_format),
                        ),
                        Source::Failed(p, msg) => {
                            (p.display().to_string(), Err(anyhow::anyhow!("{msg}")))
                        }
                    };
                    let label = settings.label(&label);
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
                    // A stop that came while this input ran: its record may be incomplete
                    // (a search cancelled early), so it is not written.
                    if super::stop::requested().is_some() {
                        d.out.clear();
                        d.cut = true;
                        return d;
                    }
                    d.push(r, Who::File(label));
                    d
                })
                .collect()
        });
        for d in done {
            match emit(d, "", out, &mut counts, &progress) {
                Ok(true) => {}
                Ok(false) => {
                    stop = super::stop::requested().map(Stop::Signal);
                    break 'chunks;
                }
                Err(e) => {
                    stop = Some(e);
                    break 'chunks;
                }
            }
        }
        progress.update(counts.total(), counts.total(), Some(total));
    }
    progress.finish();
    let code = stopped(stop, &counts, None, Some(total));
    finish(task, settings, &counts);
    code
}

/// Writes the CSV header, if any: `Some` when that fails.
fn write_header(settings: &Settings, out: &mut Sink) -> Option<Stop> {
    let h = settings.header?;
    let (_, r) = out.write_counted(format!("{h}\n").as_bytes());
    let what = format!("writing {}", out.name);
    r.err()
        .map(|e| Stop::Write(anyhow::Error::new(e).context(what)))
}

/// After a stop, says on stderr how many inputs are done (their records written) and how to
/// continue, and gives the exit code: 128 + the signal's number after SIGINT or SIGTERM; after
/// a failed write, the error (exit 2), except a closed pipe (`grasp4 … | head`), which ends
/// quietly for files and with the count for JSON Lines, exit 0. Without a stop: the worst
/// outcome. `lines`: the JSON Lines file and the inputs skipped (`--skip`).
fn stopped(
    stop: Option<Stop>,
    counts: &Counts,
    lines: Option<(&str, u64)>,
    total: Option<u64>,
) -> Result<u8> {
    let done = counts.total();
    let how_far = || {
        let n = match total {
            Some(t) => format!("{done} of {t} inputs done"),
            None => format!("{done} inputs done"),
        };
        match lines {
            Some((label, skip)) => {
                let through = match counts.last_line {
                    Some(l) => format!(", through line {l} of {label}"),
                    None => String::new(),
                };
                let skipped = if skip > 0 {
                    format!(" after the {skip} skipped")
                } else {
                    String::new()
                };
                format!(
                    "{n}{skipped} (their records are written{through}); continue with \
                     `--skip {}` or `--resume OUTPUT`",
                    skip + done
                )
            }
            None => format!("{n} (their records are written)"),
        }
    };
    match stop {
        None => Ok(counts.worst() as u8),
        Some(Stop::Signal(sig)) => {
            eprint_line(&format!(
                "grasp4: interrupted by {}: {}",
                super::stop::name(sig),
                how_far()
            ));
            Ok((128 + sig).clamp(0, 255) as u8)
        }
        Some(Stop::Write(e)) => {
            let closed = e
                .downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe);
            if closed {
                if lines.is_some() {
                    eprint_line(&format!("grasp4: the output was closed: {}", how_far()));
                }
                return Ok(0);
            }
            eprint_line(&format!("grasp4: {e:#}"));
            eprint_line(&format!("grasp4: stopped: {}", how_far()));
            Ok(2)
        }
    }
}

/// `anyhow::Error` is not `Clone`; its chain, formatted, is all that is kept.
fn clone_err(e: &anyhow::Error) -> anyhow::Error {
    anyhow::anyhow!("{e:#}")
}

/// A chunk of JSON Lines: the bytes, and each non-blank line's range and number (a line over
/// the length limit: its length instead of bytes, in `too_long`).
struct Chunk {
    buf: Vec<u8>,
    lines: Vec<(usize, usize, u64)>,
    /// The lines over the limit: (number, length), in order among `lines` (an empty range).
    too_long: Vec<(u64, u64)>,
    /// The bytes read for this chunk, skipped lines included.
    consumed: u64,
}

/// Reads up to a chunk of lines; blank lines are skipped but counted, and so are the first
/// `*skip` inputs (`--skip`), which are dropped. A line longer than `max_line` bytes is not
/// kept (an empty range, its length in `chunk.too_long`). False at the end.
fn read_chunk(
    r: &mut impl BufRead,
    chunk: &mut Chunk,
    line_no: &mut u64,
    skip: &mut u64,
    max_line: usize,
) -> Result<bool> {
    chunk.buf.clear();
    chunk.lines.clear();
    chunk.too_long.clear();
    chunk.consumed = 0;
    let mut any = false;
    while chunk.lines.len() < LINES_PER_CHUNK && chunk.buf.len() < BYTES_PER_CHUNK {
        let start = chunk.buf.len();
        let read = lines::read_line(r, &mut chunk.buf, max_line).context("cannot read")?;
        let too_long = match read {
            lines::Line::End => break,
            lines::Line::Read => None,
            lines::Line::TooLong(n) => Some(n),
        };
        any = true;
        *line_no += 1;
        chunk.consumed += too_long.map_or((chunk.buf.len() - start) as u64, |n| n + 1);
        let mut end = chunk.buf.len();
        while end > start && matches!(chunk.buf[end - 1], b'\n' | b'\r') {
            end -= 1;
        }
        if too_long.is_none() && chunk.buf[start..end].iter().all(u8::is_ascii_whitespace) {
            chunk.buf.truncate(start);
            continue;
        }
        if *skip > 0 {
            *skip -= 1;
            chunk.buf.truncate(start);
            continue;
        }
        chunk.lines.push((start, end, *line_no));
        if let Some(n) = too_long {
            chunk.too_long.push((*line_no, n));
        }
    }
    Ok(any)
}

/// Solves the lines of a chunk in parallel (on the current pool), results in order. After a
/// stop request each task ends before its next line (its buffer is marked `cut`).
fn solve_chunk<T: Task>(task: &T, settings: &Settings, label: &str, chunk: &Chunk) -> Vec<Done> {
    let buf = &chunk.buf;
    let too_long = |n: u64| {
        chunk
            .too_long
            .binary_search_by_key(&n, |&(k, _)| k)
            .ok()
            .map(|i| chunk.too_long[i].1)
    };
    chunk
        .lines
        .par_chunks(PER_TASK)
        .map(|lines| {
            let mut d = Done::with_capacity(lines.len());
            for &(s, e, n) in lines {
                if super::stop::requested().is_some() {
                    d.cut = true;
                    break;
                }
                let text = match too_long(n) {
                    Some(len) => Err(anyhow::anyhow!(
                        "{}",
                        lines::too_long_message(len, settings.max_line)
                    )),
                    None => std::str::from_utf8(&buf[s..e])
                        .map(|t| (t, InputFormat::Json))
                        .map_err(|_| anyhow::anyhow!("the line is not valid UTF-8")),
                };
                let start = d.out.len();
                let r = run_one(task, settings, true, label, Some(n), text, &mut d.out);
                // A stop that came while this input ran: its record may be incomplete (a
                // search cancelled early), so it is not written.
                if super::stop::requested().is_some() {
                    d.out.truncate(start);
                    d.cut = true;
                    break;
                }
                d.push(r, Who::Line(n));
            }
            d
        })
        .collect()
}

/// `--lines FILE|-`: one JSON problem per line, streamed in chunks; the first
/// `settings.skip` inputs are read but not run (`--skip`, `--resume`). Returns the exit code.
pub fn run_lines<T: Task>(
    task: &T,
    settings: &Settings,
    path: &Path,
    out: &mut Sink,
) -> Result<u8> {
    let label = if path.as_os_str() == "-" {
        "-".to_string()
    } else {
        settings.label(&path.display().to_string())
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
    let mut progress = Progress::new(size, true, settings.quiet);
    let mut counts = Counts::default();
    let new_chunk = || Chunk {
        buf: Vec::with_capacity(BYTES_PER_CHUNK / 4),
        lines: Vec::with_capacity(LINES_PER_CHUNK),
        too_long: Vec::new(),
        consumed: 0,
    };
    let (mut chunk, mut next) = (new_chunk(), new_chunk());
    let max_line = settings.max_line;
    let mut line_no = 0u64;
    let mut skip = settings.skip;
    let mut consumed = 0u64;
    let read_error = |e: anyhow::Error| e.context(format!("{label}: cannot read"));
    let mut more = read_chunk(&mut reader, &mut chunk, &mut line_no, &mut skip, max_line)
        .map_err(read_error)?;
    let mut pending: Option<Vec<Done>> = None;
    let mut stop: Option<Stop> = write_header(settings, out);
    // A pipeline of three stages: while the workers solve chunk k, this thread writes the
    // results of chunk k - 1 and reads chunk k + 1.
    while more && stop.is_none() {
        consumed += chunk.consumed;
        let mut solved: Option<Vec<Done>> = None;
        let mut io: Result<bool> = Ok(false);
        pool.in_place_scope(|scope| {
            let (current, solved, name) = (&chunk, &mut solved, label.as_str());
            scope.spawn(move |_| *solved = Some(solve_chunk(task, settings, name, current)));
            io = (|| {
                if let Some(done) = pending.take() {
                    for d in done {
                        match emit(d, &label, out, &mut counts, &progress) {
                            Ok(true) => {}
                            Ok(false) => {
                                stop = super::stop::requested().map(Stop::Signal);
                                return Ok(false);
                            }
                            Err(e) => {
                                stop = Some(e);
                                return Ok(false);
                            }
                        }
                    }
                    progress.update(counts.total(), consumed, None);
                }
                if super::stop::requested().is_some() {
                    // The chunk being solved is written (up to where it was cut), no more.
                    return Ok(false);
                }
                read_chunk(&mut reader, &mut next, &mut line_no, &mut skip, max_line)
                    .map_err(read_error)
            })();
        });
        more = io?;
        pending = if stop.is_none() { solved } else { None };
        std::mem::swap(&mut chunk, &mut next);
    }
    if stop.is_none() {
        for d in pending.into_iter().flatten() {
            match emit(d, &label, out, &mut counts, &progress) {
                Ok(true) => {}
                Ok(false) => {
                    stop = super::stop::requested().map(Stop::Signal);
                    break;
                }
                Err(e) => {
                    stop = Some(e);
                    break;
                }
            }
        }
    }
    if stop.is_none()
        && let Some(sig) = super::stop::requested()
    {
        stop = Some(Stop::Signal(sig));
    }
    progress.finish();
    if stop.is_none() && skip > 0 {
        anyhow::bail!(
            "--skip {}: {label} has only {} inputs",
            settings.skip,
            settings.skip - skip
        );
    }
    let code = stopped(stop, &counts, Some((&label, settings.skip)), None);
    finish(task, settings, &counts);
    code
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Every kind of input error, built by the real readers, keeps its record's `field`,
    /// `line` and `column` when its message is reworded: the keys come from the data.
    #[test]
    fn error_records_keep_their_keys_whatever_the_wording() {
        use crate::cli::failure::Failure;
        use crate::cli::input::{LoadOptions, load_at};
        let toml_unknown = "vertices = [[0, 0], [1, 0], [0, 1]]\ncolour = 3\n";
        let toml_syntax = "vertices = [[0, 0], [1, 0], [0, 1]]\nname = \n";
        let toml_value = "vertices = [[0, 0], [1, 0], [1, 1], [0, 1]]\n[[fingers]]\nedge = 0\nat = 0.3\n[[fingers]]\nedge = 1\nat = 2.5\n[[fingers]]\nedge = 2\nat = 0.5\n[fourth]\nedge = 3\n";
        let json_unknown = "{\"vertices\": [[0, 0], [1, 0], [0, 1]],\n \"colour\": 3}";
        let json_value = "{\"vertices\": [[0, 0], [1, 0], [1, 1], [0, 1]], \"fingers\": [{\"edge\": 0, \"at\": 0.3}, {\"edge\": 9, \"at\": 0.5}, {\"edge\": 2, \"at\": 0.5}], \"fourth\": {\"edge\": 3}}";
        let opts = LoadOptions::default;
        // The error, its kind, and the record's field, line and column.
        type Case<'a> = (
            anyhow::Error,
            Failure,
            Option<&'a str>,
            Option<u64>,
            Option<u64>,
        );
        let cases: Vec<Case> = vec![
            (
                load_at(toml_unknown, InputFormat::Toml, 1, opts()).unwrap_err(),
                Failure::Parse,
                Some("colour"),
                Some(2),
                Some(1),
            ),
            (
                load_at(toml_syntax, InputFormat::Toml, 1, opts()).unwrap_err(),
                Failure::Parse,
                None,
                Some(2),
                Some(8),
            ),
            (
                load_at(toml_value, InputFormat::Toml, 1, opts()).unwrap_err(),
                Failure::Value,
                Some("fingers[2].at"),
                Some(7),
                Some(6),
            ),
            (
                load_at(json_unknown, InputFormat::Json, 7, opts()).unwrap_err(),
                Failure::Parse,
                Some("colour"),
                Some(8),
                Some(9),
            ),
            (
                load_at("[1, 2]", InputFormat::Json, 3, opts()).unwrap_err(),
                Failure::Parse,
                None,
                Some(3),
                Some(1),
            ),
            (
                load_at(json_value, InputFormat::Json, 1, opts()).unwrap_err(),
                Failure::Value,
                Some("fingers[2].edge"),
                Some(1),
                Some(93),
            ),
            (
                load_at("outline = \"part.dxf\"", InputFormat::Toml, 1, opts()).unwrap_err(),
                Failure::Value,
                Some("outline"),
                None,
                None,
            ),
            (
                crate::cli::drawing::expand_outline(
                    "outline = \"part.dxf\"\nlayer = 3\n",
                    false,
                    Path::new("x.toml"),
                )
                .unwrap_err(),
                Failure::Value,
                Some("layer"),
                None,
                None,
            ),
        ];
        for (e, kind, field, line, column) in cases {
            let data = InputError::of(&e);
            let what = format!("{e:#}");
            assert_eq!(data.kind(), kind, "{what}");
            let reworded = data.reworded("something else entirely");
            let info = error_info("x", None, &reworded, None, "something else entirely");
            let mut out = Vec::new();
            output::write_error_json(&info, &mut out);
            let rec: serde_json::Value = serde_json::from_slice(&out).expect("a JSON record");
            assert_eq!(rec["error"], "something else entirely");
            assert_eq!(rec["field"].as_str(), field, "{what}");
            assert_eq!(rec["line"].as_u64(), line, "{what}");
            assert_eq!(rec["column"].as_u64(), column, "{what}");
        }
    }

    /// The progress bar's first frame showed an empty field: `3.71 MiB/4.53 MiB, , eta 0s`.
    #[test]
    fn the_first_frame_of_the_progress_bar_has_no_empty_field() {
        for (len, bytes) in [(Some(100), true), (Some(100), false), (None, true)] {
            let p = Progress::new(len, bytes, false);
            assert!(!p.bar.message().is_empty(), "{len:?} {bytes}");
        }
    }
}
