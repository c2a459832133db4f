//! A JSON Lines batch (`--lines`) on arbitrary bytes, one line or many: split by the command
//! line's own bounded line reader (`src/cli/lines.rs`, here with a 256-byte limit so that the
//! over-long path is reached), each non-blank line checked as `--lines` runs it (UTF-8, then
//! the JSON reader of `src/cli/input.rs` at its line number). Never panics; no line is lost or
//! duplicated (the lines read and skipped add up to the input); what validates solves within
//! the `solve` target's invariants (see `cli/mod.rs`).
#![no_main]
mod cli;
mod common;
use cli::lines::{Line, read_line};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    const MAX: usize = 256;
    // A small reader buffer: lines cross its chunks.
    let mut r = std::io::BufReader::with_capacity(64, data);
    let mut consumed = 0u64;
    let mut line_no = 0usize;
    loop {
        let mut buf = Vec::new();
        match read_line(&mut r, &mut buf, MAX).expect("reading a slice cannot fail") {
            Line::End => break,
            Line::TooLong(n) => {
                assert!(n > MAX as u64 && buf.is_empty());
                line_no += 1;
                let rest = &data[consumed as usize..];
                assert!(!rest[..n as usize].contains(&b'\n'));
                consumed += n + u64::from(rest.get(n as usize) == Some(&b'\n'));
            }
            Line::Read => {
                line_no += 1;
                assert!(buf.len() <= MAX + 1);
                assert_eq!(
                    &data[consumed as usize..consumed as usize + buf.len()],
                    &buf[..]
                );
                consumed += buf.len() as u64;
                let text = buf.strip_suffix(b"\n").unwrap_or(&buf);
                let text = text.strip_suffix(b"\r").unwrap_or(text);
                if text.iter().all(u8::is_ascii_whitespace) {
                    continue;
                }
                if let Ok(t) = std::str::from_utf8(text) {
                    cli::check_text(t, cli::input::InputFormat::Json, line_no);
                }
            }
        }
    }
    assert_eq!(consumed, data.len() as u64, "bytes lost or read twice");
});
