//! Shell and ecosystem conventions: completion scripts, the man page, `--help` with examples
//! and exit codes, and the JSON Schemas of the problem file and the records (checked in under
//! docs/; every golden output, the other records and the shipped examples validate against
//! them, and a wrong key does not).
//!
//! The checked-in docs/man/*.1 and docs/schema/*.json are regenerated with
//! `GRASP4_BLESS=1 cargo test --test all shell::` (review the diff).

use serde_json::{Value, json};
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// `grasp4`, run from the package root.
fn grasp4() -> assert_cmd::Command {
    let mut c = assert_cmd::cargo::cargo_bin_cmd!("grasp4");
    c.current_dir(root());
    c
}

/// Runs `grasp4 ARGS`: (exit code, stdout, stderr).
fn run(args: &[&str]) -> (Option<i32>, String, String) {
    run_in(root(), args)
}

fn run_in(dir: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    let out = grasp4().current_dir(dir).args(args).output().expect("runs");
    (
        out.status.code(),
        String::from_utf8(out.stdout).expect("UTF-8"),
        String::from_utf8(out.stderr).expect("UTF-8"),
    )
}

/// Stdout of a command that must exit with one of `codes`.
fn stdout_of(args: &[&str], codes: &[i32]) -> String {
    let (code, out, err) = run(args);
    assert!(
        code.is_some_and(|c| codes.contains(&c)),
        "grasp4 {args:?}: exit {code:?}, want one of {codes:?}\n{err}"
    );
    out
}

fn bless() -> bool {
    std::env::var("GRASP4_BLESS").is_ok_and(|v| v == "1")
}

/// Compares `actual` with the checked-in file, or rewrites it when blessing.
fn current(path: &Path, actual: &str) {
    if bless() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, actual).unwrap();
        return;
    }
    let want = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{}: {e} (run with GRASP4_BLESS=1)", path.display()));
    assert!(
        want == actual,
        "{} is out of date: regenerate with GRASP4_BLESS=1 cargo test --test all shell:: \
         and review the diff",
        path.display()
    );
}

/// The subcommands, as `grasp4 --help` lists them (without `help`).
fn subcommands() -> Vec<String> {
    let help = stdout_of(&["--help"], &[0]);
    let list = help
        .split("Commands:\n")
        .nth(1)
        .expect("--help lists the commands");
    let names: Vec<String> = list
        .lines()
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|n| *n != "help")
        .map(str::to_string)
        .collect();
    for want in [
        "solve",
        "quality",
        "synth",
        "plot",
        "completions",
        "man",
        "schema",
    ] {
        assert!(names.iter().any(|n| n == want), "{want} in {names:?}");
    }
    names
}

// ---------------------------------------------------------------------------------------------
// Completions and the man page
// ---------------------------------------------------------------------------------------------

#[test]
fn completions_for_each_shell_mention_every_subcommand() {
    let subs = subcommands();
    // Each shell's script has its own marker, so a script for the wrong shell fails.
    for (shell, marker) in [
        ("bash", "complete -F _grasp4"),
        ("zsh", "#compdef grasp4"),
        ("fish", "complete -c grasp4"),
        ("powershell", "Register-ArgumentCompleter"),
        ("elvish", "edit:completion:arg-completer[grasp4]"),
    ] {
        let script = stdout_of(&["completions", shell], &[0]);
        assert!(script.contains(marker), "{shell}: no {marker:?}");
        // Whole words (`man` inside `command` does not count); flags without their dashes,
        // as fish spells them (`-l fourth-edge`).
        let words: std::collections::HashSet<&str> = script
            .split(|c: char| !(c.is_ascii_alphanumeric() || c == '-'))
            .map(|w| w.trim_start_matches('-'))
            .collect();
        for sub in &subs {
            assert!(words.contains(sub.as_str()), "{shell}: no {sub}");
        }
        for flag in ["fourth-edge", "precision", "regions", "input-format"] {
            assert!(words.contains(flag), "{shell}: no --{flag}");
        }
    }
    // The bash script is valid bash (where bash is installed).
    let script = stdout_of(&["completions", "bash"], &[0]);
    if let Ok(out) = std::process::Command::new("bash")
        .args(["-n", "-c", &script])
        .output()
    {
        assert!(
            out.status.success(),
            "bash -n: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    // An unknown shell is a usage error.
    let (code, out, err) = run(&["completions", "tcsh"]);
    assert_eq!(code, Some(2), "{err}");
    assert_eq!(out, "");
    assert!(err.contains("possible values"), "{err}");
}

#[test]
fn man_pages_are_roff_and_current() {
    let subs = subcommands();
    let top = stdout_of(&["man"], &[0]);
    assert!(top.contains(".TH grasp4 1"), "no .TH header");
    assert!(top.contains(".SH NAME") && top.contains(".SH SYNOPSIS"));
    assert!(top.contains("Exit codes"), "grasp4(1): no exit codes");
    let mut want = vec!["grasp4.1".to_string()];
    for sub in &subs {
        // The top page lists every command's page, and each exists.
        assert!(
            top.contains(&format!("grasp4\\-{sub}(1)")),
            "grasp4(1): no {sub}"
        );
        let page = stdout_of(&["man", sub], &[0]);
        assert!(
            page.contains(&format!(".TH grasp4-{sub} 1")),
            "{sub}: no .TH"
        );
        assert!(
            page.contains("Exit codes") && page.contains("Examples"),
            "{sub}"
        );
        current(&root().join(format!("docs/man/grasp4-{sub}.1")), &page);
        want.push(format!("grasp4-{sub}.1"));
    }
    current(&root().join("docs/man/grasp4.1"), &top);
    // No stale page is left in docs/man/.
    if !bless() {
        let mut have: Vec<String> = std::fs::read_dir(root().join("docs/man"))
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        have.sort();
        want.sort();
        assert_eq!(have, want);
    }
    let (code, out, err) = run(&["man", "solv"]);
    assert_eq!((code, out.as_str()), (Some(2), ""), "{err}");
    assert!(err.contains("grasp4-solve.1"), "{err}");
}

// ---------------------------------------------------------------------------------------------
// --help: examples and exit codes, and the examples run
// ---------------------------------------------------------------------------------------------

/// The exit codes a help text documents (`  N  meaning` lines after `Exit codes:`).
fn documented_codes(help: &str) -> Vec<i32> {
    let section = help
        .split("Exit codes:\n")
        .nth(1)
        .expect("an Exit codes section");
    section
        .lines()
        .take_while(|l| l.starts_with("  "))
        .map(|l| {
            l.split_whitespace()
                .next()
                .and_then(|n| n.parse().ok())
                .unwrap_or_else(|| panic!("exit code line {l:?}"))
        })
        .collect()
}

#[test]
fn help_of_each_subcommand_has_examples_and_exit_codes_and_the_examples_run() {
    // The examples run in a copy of polygons/ (and paper/, drawings/), so that a picture they write lands there.
    let dir = tempfile::tempdir().unwrap();
    for folder in ["polygons", "paper", "grasps", "drawings"] {
        std::fs::create_dir(dir.path().join(folder)).unwrap();
        for e in std::fs::read_dir(root().join(folder)).unwrap() {
            let p = e.unwrap().path();
            std::fs::copy(&p, dir.path().join(folder).join(p.file_name().unwrap())).unwrap();
        }
    }
    let mut ran = 0;
    for sub in subcommands() {
        let long = stdout_of(&[&sub, "--help"], &[0]);
        let short = stdout_of(&[&sub, "-h"], &[0]);
        let via_help = stdout_of(&["help", &sub], &[0]);
        for help in [&long, &short, &via_help] {
            assert!(help.contains("\nExamples:\n"), "{sub}: no examples\n{help}");
            assert!(help.contains("\nExit codes:\n"), "{sub}: no exit codes");
        }
        let codes = documented_codes(&long);
        assert!(
            codes.contains(&0) && codes.contains(&2),
            "{sub}: codes {codes:?}"
        );
        let examples: Vec<&str> = long
            .lines()
            .filter_map(|l| l.trim_start().strip_prefix("$ grasp4 "))
            .collect();
        assert!(!examples.is_empty(), "{sub}: no `$ grasp4 …` example");
        for ex in examples {
            let args: Vec<&str> = ex.split_whitespace().collect();
            assert_eq!(args[0], sub, "{sub}: example {ex:?} runs another command");
            let (code, out, err) = run_in(dir.path(), &args);
            let code = code.expect("an exit code");
            assert!(
                code != 2 && codes.contains(&code),
                "grasp4 {ex}: exit {code}, documented {codes:?}\n{err}"
            );
            let wrote = args
                .windows(2)
                .find(|w| w[0] == "-o")
                .map(|w| dir.path().join(w[1]));
            match wrote {
                Some(p) => assert!(std::fs::metadata(&p).unwrap().len() > 0, "{ex}"),
                None => assert!(!out.is_empty(), "grasp4 {ex}: printed nothing"),
            }
            ran += 1;
        }
    }
    assert!(ran >= 15, "{ran} examples ran");
    // The top-level help has the exit codes too.
    let top = stdout_of(&["--help"], &[0]);
    assert_eq!(documented_codes(&top), [0, 1, 2, 130, 143]);
}

// ---------------------------------------------------------------------------------------------
// JSON Schemas
// ---------------------------------------------------------------------------------------------

const SCHEMAS: [&str; 6] = ["input", "output", "solve", "quality", "synth", "error"];

/// The schema as `grasp4 schema NAME` prints it.
fn schema(name: &str) -> Value {
    serde_json::from_str(&stdout_of(&["schema", name], &[0])).expect("a schema is JSON")
}

fn validator(name: &str) -> jsonschema::Validator {
    jsonschema::validator_for(&schema(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Panics with every error if `v` does not validate.
fn valid(val: &jsonschema::Validator, what: &str, v: &Value) {
    let errors: Vec<String> = val
        .iter_errors(v)
        .map(|e| format!("{} at {}", e, e.instance_path()))
        .collect();
    assert!(errors.is_empty(), "{what}: {errors:#?}");
}

#[test]
fn schemas_are_valid_draft_2020_12_and_current() {
    for name in SCHEMAS {
        let text = stdout_of(&["schema", name], &[0]);
        let v: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(
            v["$schema"], "https://json-schema.org/draft/2020-12/schema",
            "{name}"
        );
        if let Err(e) = jsonschema::meta::validate(&v) {
            panic!("{name}: not a valid schema: {e}");
        }
        current(&root().join(format!("docs/schema/{name}.json")), &text);
    }
    let (code, _, err) = run(&["schema", "records"]);
    assert_eq!(code, Some(2), "{err}");
}

/// Every JSON line of a text.
fn lines(text: &str) -> Vec<Value> {
    text.lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect()
}

#[test]
fn every_golden_output_validates() {
    let (solve, synth, any) = (validator("solve"), validator("synth"), validator("output"));
    let mut n = 0;
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("tests/golden"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    for p in files {
        let name = p.file_name().unwrap().to_str().unwrap().to_string();
        // The table goldens are text, not records.
        if name.ends_with(".table.txt") {
            continue;
        }
        let record = if name.ends_with(".synth.json") {
            &synth
        } else {
            assert!(name.ends_with(".json"), "unexpected golden {name}");
            &solve
        };
        for v in lines(&std::fs::read_to_string(&p).unwrap()) {
            valid(record, &name, &v);
            valid(&any, &name, &v);
            n += 1;
        }
    }
    assert!(n >= 16, "{n} golden records");
}

/// The shipped examples, sorted.
fn examples() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = ["polygons", "paper"]
        .iter()
        .flat_map(|d| std::fs::read_dir(root().join(d)).unwrap())
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml" || e == "json"))
        .collect();
    v.sort();
    v
}

/// A problem file as JSON (TOML read into the same data model).
fn problem_json(p: &Path) -> Value {
    let text = std::fs::read_to_string(p).unwrap();
    if p.extension().is_some_and(|e| e == "toml") {
        toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
    } else {
        serde_json::from_str(&text).unwrap()
    }
}

#[test]
fn shipped_examples_validate_against_the_input_schema() {
    let input = validator("input");
    let examples = examples();
    assert!(examples.len() >= 8);
    for p in &examples {
        valid(&input, &p.display().to_string(), &problem_json(p));
    }
}

#[test]
fn quality_synth_options_and_error_records_validate() {
    let any = validator("output");
    let check = |name: &str, text: &str, want: usize| {
        let one = validator(name);
        let records = lines(text);
        assert_eq!(records.len(), want, "{name}: {text}");
        for v in &records {
            valid(&one, name, v);
            valid(&any, name, v);
        }
    };
    // `quality` of the shipped grasps (polygon and wrench mode), and of the `solve` record of
    // every shipped example with force closure (a record read from a file).
    let mut files: Vec<String> = std::fs::read_dir(root().join("grasps"))
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            p.strip_prefix(root()).unwrap().display().to_string()
        })
        .collect();
    files.sort();
    let dir = tempfile::tempdir().unwrap();
    for p in examples() {
        let rec = stdout_of(&["solve", p.to_str().unwrap()], &[0, 1]);
        if rec.contains("\"force_closure\":true") {
            let f = dir
                .path()
                .join(format!("{}.json", p.file_stem().unwrap().display()));
            std::fs::write(&f, rec).unwrap();
            files.push(f.display().to_string());
        }
    }
    assert!(files.len() >= 8, "{files:?}");
    let mut args = vec!["quality"];
    args.extend(files.iter().map(String::as_str));
    check("quality", &stdout_of(&args, &[0, 1]), files.len());
    // `solve` with the keys the goldens lack: `line` (JSON Lines) and `ranking` (any edge).
    let line = serde_json::to_string(&problem_json(&root().join("polygons/square.toml"))).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let jsonl = dir.path().join("in.jsonl");
    std::fs::write(&jsonl, format!("{line}\n{{\"vertices\": 3}}\n")).unwrap();
    let jsonl = jsonl.to_str().unwrap();
    let (_, out, _) = run(&["solve", "--lines", jsonl, "--fourth-edge", "any"]);
    let recs = lines(&out);
    assert_eq!(recs.len(), 2, "{out}");
    assert!(recs[0]["ranking"].is_array() && recs[0]["line"] == 1);
    valid(&validator("solve"), "solve --lines", &recs[0]);
    // The bad line's error record, with `line`.
    assert_eq!(recs[1]["line"], 2);
    valid(&validator("error"), "error --lines", &recs[1]);
    valid(&any, "error --lines", &recs[1]);
    // An error record without `line` (a bad file in a batch).
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "vertices = 3\n").unwrap();
    let out = stdout_of(
        &["solve", "polygons/square.toml", bad.to_str().unwrap()],
        &[2],
    );
    check("output", &out, 2);
    valid(&validator("error"), "error", &lines(&out)[1]);
    // `synth` with `regions` and `seconds`.
    let out = stdout_of(
        &[
            "synth",
            "polygons/square.toml",
            "--regions",
            "0.9",
            "--timings",
        ],
        &[0],
    );
    let recs = lines(&out);
    assert!(recs[0]["regions"].is_object() && recs[0]["seconds"].is_number());
    check("synth", &out, 1);
}

// ---------------------------------------------------------------------------------------------
// The schemas are strict: a wrong key, a missing key or a wrong type fails
// ---------------------------------------------------------------------------------------------

fn golden(name: &str) -> Value {
    lines(&std::fs::read_to_string(root().join("tests/golden").join(name)).unwrap()).remove(0)
}

fn invalid(val: &jsonschema::Validator, what: &str, v: &Value) {
    assert!(!val.is_valid(v), "{what}: accepted {v}");
}

#[test]
fn schemas_reject_wrong_keys_missing_keys_and_wrong_types() {
    let (solve, synth, error, any) = (
        validator("solve"),
        validator("synth"),
        validator("error"),
        validator("output"),
    );
    let base = golden("square.json");
    valid(&solve, "base", &base);
    type Edit = fn(&mut Value);
    let edits: [(&str, Edit); 8] = [
        ("a misspelt key", |v| {
            v["qualty"] = json!(0.5);
        }),
        ("a renamed key", |v| {
            let q = v.as_object_mut().unwrap().shift_remove("quality").unwrap();
            v["q"] = q;
        }),
        ("a missing key", |v| {
            v.as_object_mut().unwrap().shift_remove("r_edge");
        }),
        ("a wrong type", |v| {
            v["quality"] = json!("0.5");
        }),
        ("an unknown mode", |v| {
            v["mode"] = json!("polygonal");
        }),
        ("a wrong key in a finger", |v| {
            v["fingers"][0]["edg"] = json!(1);
        }),
        ("a finger with `edge` but no `point`", |v| {
            v["fingers"][0]
                .as_object_mut()
                .unwrap()
                .shift_remove("point");
        }),
        ("a misnamed candidate source", |v| {
            v["candidates"][0]["source"] = json!("D1==D2");
        }),
    ];
    for (what, edit) in edits {
        let mut v = base.clone();
        edit(&mut v);
        invalid(&solve, what, &v);
        invalid(&any, what, &v);
    }
    let mut v = golden("square.synth.json");
    valid(&synth, "synth", &v);
    v["contacts"][0]["alpha4"] = json!(1.0);
    invalid(&synth, "synth: a wrong key in a contact", &v);
    invalid(&any, "synth: a wrong key in a contact", &v);
    let e = json!({"file": "a.toml", "line": 3, "column": null, "field": "fourth.edge",
                   "name": null, "error": "bad"});
    valid(&error, "error", &e);
    // Every key of an error record is always there (scripts group by them).
    invalid(
        &error,
        "error: no field key",
        &json!({"file": "a.toml", "error": "bad"}),
    );
    invalid(
        &error,
        "error: a wrong key",
        &json!({"file": "a.toml", "eror": "bad"}),
    );
    invalid(
        &any,
        "error: a wrong key",
        &json!({"file": "a.toml", "eror": "bad"}),
    );
}

#[test]
fn input_schema_rejects_what_the_reader_rejects() {
    let input = validator("input");
    let base = problem_json(&root().join("polygons/square.toml"));
    valid(&input, "square", &base);
    type Edit = fn(&mut Value);
    let edits: [(&str, Edit); 6] = [
        ("a misspelt table", |v| {
            let f = v.as_object_mut().unwrap().shift_remove("fourth").unwrap();
            v["fourht"] = f;
        }),
        ("a wrong key in a finger", |v| {
            v["fingers"][0]["edg"] = json!(1);
        }),
        ("a wrong key in [fourth]", |v| {
            v["fourth"]["side"] = json!(1);
        }),
        ("three coordinates", |v| {
            v["vertices"][0] = json!([0.0, 0.0, 1.0]);
        }),
        ("a negative fourth edge", |v| {
            v["fourth"]["edge"] = json!(-1);
        }),
        ("an unknown lambda word", |v| {
            v["lambda"] = json!("radius");
        }),
    ];
    let dir = tempfile::tempdir().unwrap();
    for (what, edit) in edits {
        let mut v = base.clone();
        edit(&mut v);
        invalid(&input, what, &v);
        // The command line refuses the same file (exit 2), so the schema is not stricter or
        // looser than the reader here.
        let p = dir.path().join("p.json");
        std::fs::write(&p, serde_json::to_string(&v).unwrap()).unwrap();
        let (code, _, err) = run(&["solve", p.to_str().unwrap()]);
        assert_eq!(code, Some(2), "{what}: {err}");
    }
}
