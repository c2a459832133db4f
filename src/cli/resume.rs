//! `--resume OUTPUT`: how many inputs an interrupted `--lines` run wrote to OUTPUT, so that
//! the run goes on from there and appends to it.
//!
//! A record is one line in JSON (JSON Lines) and in CSV (after the header; error messages are
//! kept on one line there). A partial last line (the process was killed without a chance to
//! finish its write) is not a record: it is cut off, and its input is run again.

use crate::cli::output::Format;
use anyhow::{Context, Result, bail};
use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom};
use std::path::Path;

/// Opens OUTPUT for appending after its last whole record; returns the number of records it
/// holds (the inputs to skip), whether it holds anything (a CSV header, then), and the file.
pub fn open(path: &Path, format: Format) -> Result<(u64, bool, File)> {
    let name = path.display();
    if format == Format::Table {
        bail!(
            "--resume {name}: a table cannot be resumed (its blocks are not counted); use JSON or \
             CSV output, or --skip N"
        );
    }
    // Only a regular file can be counted and appended to (not /dev/stdout, a pipe or a
    // device such as /dev/full, which reads forever).
    if let Ok(m) = std::fs::metadata(path)
        && !m.is_file()
    {
        bail!("--resume {name}: not a regular file (give the file the interrupted run wrote)");
    }
    let mut file = OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(path)
        .with_context(|| format!("--resume {name}: cannot open"))?;
    let mut bytes = Vec::new();
    file.read_to_end(&mut bytes)
        .with_context(|| format!("--resume {name}: cannot read"))?;
    let whole = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    if whole < bytes.len() {
        file.set_len(whole as u64)
            .with_context(|| format!("--resume {name}: cannot cut the partial last line"))?;
    }
    file.seek(SeekFrom::Start(whole as u64))
        .with_context(|| format!("--resume {name}: cannot seek"))?;
    let lines = bytes[..whole].iter().filter(|&&b| b == b'\n').count() as u64;
    let records = match format {
        // The first line is the header.
        Format::Csv => lines.saturating_sub(1),
        _ => lines,
    };
    Ok((records, lines > 0, file))
}
