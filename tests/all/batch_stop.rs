//! Batches that lose nothing (issue 13 §3): a `--lines` run stopped by SIGINT, SIGTERM or a
//! closed pipe at a random moment leaves a prefix of the full output ending on a whole record,
//! and says on stderr how many inputs were done; `--resume OUTPUT` and `--skip N` continue it
//! to the byte-identical full output (any `--jobs`); a full disk is an error naming standard
//! output, exit 2, with nothing counted that was not written.
//!
//! The runs are real: the built binary on a generated JSON Lines file, killed after a seeded
//! random delay. Debug builds (the CI's `cargo test`) use fewer and shorter runs.

use crate::rng::Rng;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn bin() -> &'static Path {
    assert_cmd::cargo::cargo_bin!("grasp4")
}

/// A JSON Lines input of `n` generated problems (bad lines, no-closure ones and wrench mode
/// among them), written to `dir/in.jsonl`.
fn input(dir: &Path, n: usize) -> PathBuf {
    let path = dir.join("in.jsonl");
    let mut text = crate::cli::generated_lines(n, 13, 97).join("\n");
    text.push('\n');
    std::fs::write(&path, text).unwrap();
    path
}

/// The uninterrupted run's stdout and exit code, and how long it took.
fn full_run(input: &Path, extra: &[&str]) -> (Vec<u8>, i32, Duration) {
    let start = Instant::now();
    let out = Command::new(bin())
        .args(["solve", "--lines"])
        .arg(input)
        .args(extra)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert!(out.status.code().is_some_and(|c| c <= 2), "{out:?}");
    (out.stdout, out.status.code().unwrap(), start.elapsed())
}

fn records(bytes: &[u8]) -> usize {
    bytes.iter().filter(|&&b| b == b'\n').count()
}

/// `N` in the stderr line "… N inputs done …".
fn inputs_done(stderr: &str, what: &str) -> usize {
    let line = stderr
        .lines()
        .find(|l| l.contains(what))
        .unwrap_or_else(|| panic!("no {what:?} on stderr: {stderr}"));
    let before = line
        .split(" inputs done")
        .next()
        .unwrap()
        .rsplit(' ')
        .next()
        .unwrap();
    before
        .parse()
        .unwrap_or_else(|_| panic!("no count in {line:?}"))
}

fn send(pid: u32, sig: &str) {
    // The child may have finished on its own already: a failed kill is not an error.
    let _ = Command::new("kill")
        .args(["-s", sig, &pid.to_string()])
        .status()
        .unwrap();
}

/// Killed at random moments by SIGINT or SIGTERM: each output is a prefix of the full one on
/// a record boundary, the count on stderr is the number of records written, the exit code is
/// 128 + the signal; `--resume` (with another `--jobs`) completes the file byte for byte.
#[cfg(unix)]
#[test]
fn interrupted_lines_runs_leave_whole_records_and_resume_to_the_full_output() {
    use std::os::unix::process::ExitStatusExt;
    let (n, runs) = if cfg!(debug_assertions) {
        (3000, 8)
    } else {
        (20000, 30)
    };
    let dir = tempfile::tempdir().unwrap();
    let input = input(dir.path(), n);
    let (full, full_code, took) = full_run(&input, &["--jobs", "2"]);
    assert_eq!(records(&full), n);
    let mut rng = Rng::new(0x5106);
    let (mut interrupted, mut resumed) = (0, 0);
    for run in 0..runs {
        let (sig, code) = if rng.below(2) == 0 {
            ("INT", 130)
        } else {
            ("TERM", 143)
        };
        let out_path = dir.path().join(format!("out{run}.jsonl"));
        let jobs = (1 + rng.below(3)).to_string();
        let mut child = Command::new(bin())
            .args(["solve", "--jobs", &jobs, "--lines"])
            .arg(&input)
            .stdin(Stdio::null())
            .stdout(std::fs::File::create(&out_path).unwrap())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Anywhere from start-up to the end of the run (the first and last moments included).
        let delay = took.mul_f64(rng.range(0.0, 1.0));
        std::thread::sleep(delay);
        send(child.id(), sig);
        let mut stderr = String::new();
        child
            .stderr
            .take()
            .unwrap()
            .read_to_string(&mut stderr)
            .unwrap();
        let status = child.wait().unwrap();
        let got = std::fs::read(&out_path).unwrap();
        let what = format!("run {run} ({sig} after {delay:?}, --jobs {jobs})");
        assert!(
            full.starts_with(&got),
            "{what}: not a prefix of the full output"
        );
        assert!(
            got.is_empty() || got.ends_with(b"\n"),
            "{what}: ends inside a record"
        );
        if status.code() == Some(code) {
            interrupted += 1;
            assert_eq!(
                inputs_done(&stderr, &format!("interrupted by SIG{sig}")),
                records(&got),
                "{what}: the count on stderr is the records written: {stderr}"
            );
            assert!(
                stderr.contains(&format!("--skip {}", records(&got))),
                "{stderr}"
            );
        } else if status.signal().is_some() {
            // Killed before the handlers were installed (the first milliseconds): nothing
            // written.
            assert!(got.is_empty(), "{what}: {status}");
        } else {
            // Done before the signal came.
            assert_eq!(status.code(), Some(full_code), "{what}: {stderr}");
            assert_eq!(got, full, "{what}");
        }
        // Continue every other run with --resume and a different --jobs.
        if run % 2 == 0 {
            let jobs = if jobs == "1" { "3" } else { "1" };
            let st = Command::new(bin())
                .args(["solve", "--jobs", jobs, "--lines"])
                .arg(&input)
                .arg("--resume")
                .arg(&out_path)
                .stdin(Stdio::null())
                .output()
                .unwrap();
            assert!(
                st.stdout.is_empty(),
                "--resume appends to OUTPUT, not stdout"
            );
            // The exit code is this run's (its inputs only): never worse than the full run's.
            assert!(
                st.status.code().is_some_and(|c| c <= full_code),
                "{what}: resume: {}",
                String::from_utf8_lossy(&st.stderr)
            );
            assert!(
                std::fs::read(&out_path).unwrap() == full,
                "{what}: resumed output differs from the full run"
            );
            resumed += 1;
        }
    }
    assert!(
        interrupted >= runs / 2,
        "only {interrupted} of {runs} runs were interrupted"
    );
    assert!(resumed > 0);
}

/// A record cut in half (the process was killed with SIGKILL mid-write) is not counted:
/// `--resume` drops the partial line and runs its input again.
#[test]
fn resume_drops_a_partial_last_line() {
    let dir = tempfile::tempdir().unwrap();
    let input = input(dir.path(), 300);
    let (full, code, _) = full_run(&input, &[]);
    let offsets: Vec<usize> = full
        .iter()
        .enumerate()
        .filter(|(_, b)| **b == b'\n')
        .map(|(i, _)| i + 1)
        .collect();
    let mut rng = Rng::new(7);
    for _ in 0..3 {
        let cut = offsets[rng.below(offsets.len() - 1)] + 1 + rng.below(50);
        let out = dir.path().join("out.jsonl");
        std::fs::write(&out, &full[..cut]).unwrap();
        let st = Command::new(bin())
            .args(["solve", "--lines"])
            .arg(&input)
            .arg("--resume")
            .arg(&out)
            .output()
            .unwrap();
        assert!(st.status.code().is_some_and(|c| c <= code));
        assert!(std::fs::read(&out).unwrap() == full, "cut at {cut}");
    }
}

/// `--skip N` prints the records after the first N inputs: the interrupted output followed by
/// it is the full output (for JSON and for the table, any `--jobs`); a larger N than the
/// input has is an error.
#[test]
fn skip_continues_on_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let input = input(dir.path(), 400);
    for format in ["json", "table"] {
        let (full, code, _) = full_run(&input, &["--format", format]);
        let (head, _, _) = full_run(&input, &["--format", format, "--jobs", "1"]);
        assert_eq!(head, full, "--jobs changes nothing");
        for skip in [0, 1, 137, 399, 400] {
            let st = Command::new(bin())
                .args(["solve", "--format", format, "--jobs", "3", "--lines"])
                .arg(&input)
                .args(["--skip", &skip.to_string()])
                .output()
                .unwrap();
            assert!(st.status.code().is_some_and(|c| c <= code));
            // The first `skip` records of the full output, then the skipped run's.
            let cut = if format == "json" {
                nth_end(&full, b"\n", skip)
            } else {
                nth_end(&full, b"\n\n", skip)
            };
            assert!(
                full[..cut].iter().chain(&st.stdout).eq(full.iter()),
                "{format} --skip {skip}"
            );
        }
    }
    let st = Command::new(bin())
        .args(["solve", "--lines"])
        .arg(&input)
        .args(["--skip", "401"])
        .output()
        .unwrap();
    assert_eq!(st.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&st.stderr).contains("--skip 401"));
}

/// The end of the `k`-th occurrence of `sep` (0 for k = 0).
fn nth_end(bytes: &[u8], sep: &[u8], k: usize) -> usize {
    let mut seen = 0;
    let mut i = 0;
    while seen < k {
        let at = bytes[i..]
            .windows(sep.len())
            .position(|w| w == sep)
            .expect("enough records");
        i += at + sep.len();
        seen += 1;
    }
    i
}

/// The reader of the output goes away at a random moment: the run ends (exit 0, as for
/// `grasp4 … | head`), what was read is a prefix of the full output, and stderr says how many
/// inputs were done — at least every record the reader got whole.
#[cfg(unix)]
#[test]
fn closed_pipe_stops_the_run_with_a_count() {
    let dir = tempfile::tempdir().unwrap();
    let n = if cfg!(debug_assertions) { 2000 } else { 10000 };
    let input = input(dir.path(), n);
    let (full, _, _) = full_run(&input, &[]);
    let mut rng = Rng::new(0xC105);
    for run in 0..4 {
        let want = rng.below(full.len() / 2);
        let mut child = Command::new(bin())
            .args(["solve", "--lines"])
            .arg(&input)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut stdout = child.stdout.take().unwrap();
        let mut got = vec![0u8; want];
        stdout.read_exact(&mut got).unwrap();
        drop(stdout);
        let mut stderr = String::new();
        child
            .stderr
            .take()
            .unwrap()
            .read_to_string(&mut stderr)
            .unwrap();
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(0), "run {run}: {stderr}");
        assert!(full.starts_with(&got), "run {run}");
        let done = inputs_done(&stderr, "the output was closed");
        assert!(
            done >= records(&got),
            "run {run}: {done} < {}",
            records(&got)
        );
        assert!(done < n, "run {run}: {stderr}");
    }
}

/// A full disk: the error names standard output (or the `--resume` file), exit 2, and the
/// count says nothing was written.
#[cfg(target_os = "linux")]
#[test]
fn full_disk_is_an_error_naming_standard_output() {
    let dir = tempfile::tempdir().unwrap();
    let input = input(dir.path(), 50);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let cases: Vec<Vec<std::ffi::OsString>> = vec![
        vec!["solve".into(), "polygons/square.toml".into()],
        vec![
            "solve".into(),
            "polygons".into(),
            "--format".into(),
            "table".into(),
        ],
        vec!["quality".into(), "grasps/square-four.toml".into()],
        vec!["synth".into(), "polygons/square.toml".into()],
        vec!["solve".into(), "--lines".into(), input.clone().into()],
        vec!["schema".into(), "output".into()],
        vec!["man".into()],
        vec![
            "plot".into(),
            "polygons/square.toml".into(),
            "-o".into(),
            "-".into(),
        ],
    ];
    for args in cases {
        let st = Command::new(bin())
            .current_dir(root)
            .args(&args)
            .stdout(
                std::fs::OpenOptions::new()
                    .write(true)
                    .open("/dev/full")
                    .unwrap(),
            )
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&st.stderr);
        assert_eq!(st.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains("writing standard output: No space left on device"),
            "{args:?}: {stderr}"
        );
        if args[0] == "solve" && args.len() > 2 {
            assert!(
                stderr.contains(" 0 inputs done") || stderr.contains("0 of "),
                "{stderr}"
            );
        }
    }
}

/// CSV: `--resume` keeps the one header and counts rows after it; `--skip N` (N > 0) writes no
/// header, so the interrupted output followed by it is the full output.
#[test]
fn csv_output_resumes_and_skips_without_a_second_header() {
    let dir = tempfile::tempdir().unwrap();
    let input = input(dir.path(), 200);
    let (full, code, _) = full_run(&input, &["--format", "csv"]);
    assert_eq!(records(&full), 201, "a header and a row per input");
    for k in [0, 1, 57, 200] {
        // The header and k rows, and a partial row.
        let cut = nth_end(&full, b"\n", k + 1);
        let mut partial = full[..cut].to_vec();
        partial.extend_from_slice(&full[cut..(cut + 5).min(full.len())]);
        let out = dir.path().join("out.csv");
        std::fs::write(&out, &partial).unwrap();
        let st = Command::new(bin())
            .args(["solve", "--format", "csv", "--lines"])
            .arg(&input)
            .arg("--resume")
            .arg(&out)
            .output()
            .unwrap();
        assert!(st.status.code().is_some_and(|c| c <= code));
        assert!(
            std::fs::read(&out).unwrap() == full,
            "resumed after {k} rows"
        );
        let st = Command::new(bin())
            .args(["solve", "--format", "csv", "--lines"])
            .arg(&input)
            .args(["--skip", &k.to_string()])
            .output()
            .unwrap();
        let skipped = if k == 0 { 0 } else { cut };
        assert!(
            full[..skipped].iter().chain(&st.stdout).eq(full.iter()),
            "--skip {k}"
        );
    }
    // An empty OUTPUT gets the header.
    let out = dir.path().join("fresh.csv");
    let st = Command::new(bin())
        .args(["solve", "--format", "csv", "--lines"])
        .arg(&input)
        .arg("--resume")
        .arg(&out)
        .output()
        .unwrap();
    assert!(st.status.code().is_some_and(|c| c <= code));
    assert!(std::fs::read(&out).unwrap() == full);
}

/// A regular polygon of `n` vertices as a synth input (JSON): its many symmetric optima make
/// `synth` run for over a minute at n = 96 (docs/performance.md).
fn regular_polygon(n: usize) -> String {
    let v: Vec<String> = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            format!("[{},{}]", a.cos(), a.sin())
        })
        .collect();
    format!(r#"{{"vertices":[{}]}}"#, v.join(","))
}

/// SIGTERM or SIGINT during one long `synth` search stops it within moments (the search reads
/// the stop flag every `CANCEL_EVERY` boxes), not when the search ends: nothing is written
/// for the input that was cut (its record would not be the full run's), the count says 0 of 1
/// done, and the exit code is 128 + the signal. The same in a `--lines` run after a first
/// quick input, whose record is kept.
#[cfg(unix)]
#[test]
fn a_long_synth_search_stops_at_the_signal() {
    use std::os::unix::process::ExitStatusExt;
    let dir = tempfile::tempdir().unwrap();
    let slow = dir.path().join("ngon.json");
    std::fs::write(&slow, regular_polygon(96)).unwrap();
    let square = r#"{"vertices":[[0,0],[1,0],[1,1],[0,1]]}"#;
    let lines = dir.path().join("in.jsonl");
    std::fs::write(&lines, format!("{square}\n{}\n", regular_polygon(96))).unwrap();
    for (sig, num, lines_mode) in [("TERM", 15, false), ("INT", 2, true)] {
        let mut cmd = Command::new(bin());
        cmd.arg("synth");
        if lines_mode {
            cmd.arg("--lines").arg(&lines);
        } else {
            cmd.arg(&slow);
        }
        let mut child = cmd
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Long enough for the quick first input (debug builds are ~20× slower), far below
        // the slow one's minute.
        let wait = if cfg!(debug_assertions) { 6000 } else { 1500 };
        std::thread::sleep(Duration::from_millis(wait));
        let sent = Instant::now();
        send(child.id(), sig);
        let mut out = Vec::new();
        child.stdout.take().unwrap().read_to_end(&mut out).unwrap();
        let mut err = String::new();
        child
            .stderr
            .take()
            .unwrap()
            .read_to_string(&mut err)
            .unwrap();
        let status = child.wait().unwrap();
        let took = sent.elapsed();
        assert!(
            took < Duration::from_secs(10),
            "SIG{sig}: the search ran on for {took:?} after the signal"
        );
        assert_eq!(status.code(), Some(128 + num), "SIG{sig}: {status:?} {err}");
        assert!(status.signal().is_none());
        let (want_records, want) = if lines_mode {
            (1, "1 inputs done")
        } else {
            (0, "0 of 1 inputs done")
        };
        assert_eq!(
            records(&out),
            want_records,
            "SIG{sig}: {}",
            String::from_utf8_lossy(&out)
        );
        assert!(
            err.contains(&format!("interrupted by SIG{sig}")) && err.contains(want),
            "{err}"
        );
        if lines_mode {
            let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
            assert_eq!(v["certified"], true, "the quick input's record is whole");
        }
    }
}
