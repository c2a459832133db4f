//! Reading one line of a JSON Lines stream with a bounded buffer: a line longer than the limit
//! is skipped to its newline in the reader's own chunks, never held in memory whole, and
//! reported (its length) so that the batch writes an error record for it and goes on.
//!
//! std only (the fuzz target `jsonl` includes this file as it is).

use std::io::{self, BufRead};

/// The longest line `--lines` reads, in bytes (without its `\n`): 64 MiB. A problem of a
/// million vertices is about 40 MB of JSON; a longer line gets an error record that states
/// the limit, and the next line is read.
pub const MAX_LINE_BYTES: usize = 64 << 20;

/// What [`read_line`] found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Line {
    /// The end of the input: nothing was read.
    End,
    /// A line, appended to the buffer (with its `\n` if it had one).
    Read,
    /// A line longer than the limit: this many bytes (without the `\n`), consumed and dropped;
    /// the buffer is as it was.
    TooLong(u64),
}

/// Appends the next line of `r` (up to and including `\n`, or to the end of the input) to
/// `buf`, unless its content is longer than `max` bytes: then it is consumed chunk by chunk
/// (the reader's buffer) without being stored, and its length is returned. `buf` never grows
/// by more than `max + 1` bytes.
///
/// # Errors
/// The reader's.
pub fn read_line(r: &mut impl BufRead, buf: &mut Vec<u8>, max: usize) -> io::Result<Line> {
    let start = buf.len();
    let mut len = 0u64;
    let mut any = false;
    let mut too_long = false;
    loop {
        let avail = match r.fill_buf() {
            Ok(a) => a,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => {
                buf.truncate(start);
                return Err(e);
            }
        };
        if avail.is_empty() {
            break;
        }
        any = true;
        let newline = avail.iter().position(|&b| b == b'\n');
        let content = newline.unwrap_or(avail.len());
        let take = newline.map_or(avail.len(), |i| i + 1);
        len += content as u64;
        if !too_long && len > max as u64 {
            too_long = true;
            buf.truncate(start);
        }
        if !too_long {
            buf.extend_from_slice(&avail[..take]);
        }
        r.consume(take);
        if newline.is_some() {
            break;
        }
    }
    Ok(match (any, too_long) {
        (false, _) => Line::End,
        (true, false) => Line::Read,
        (true, true) => Line::TooLong(len),
    })
}

/// The message of the error record of a line longer than `max` bytes.
pub fn too_long_message(len: u64, max: usize) -> String {
    format!(
        "the line is {len} bytes long, over the limit of {max} bytes for one input of --lines; \
         it was skipped"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines(text: &[u8], cap: usize, max: usize) -> Vec<Result<Vec<u8>, u64>> {
        let mut r = io::BufReader::with_capacity(cap, text);
        let mut out = Vec::new();
        loop {
            let mut buf = Vec::new();
            match read_line(&mut r, &mut buf, max).unwrap() {
                Line::End => return out,
                Line::Read => out.push(Ok(buf)),
                Line::TooLong(n) => {
                    assert!(buf.is_empty());
                    out.push(Err(n));
                }
            }
        }
    }

    #[test]
    fn lines_over_the_limit_are_measured_and_skipped_in_any_chunking() {
        let text = b"ab\n0123456789\n\nxyz\n0123456789abc";
        for cap in [1, 2, 3, 5, 7, 64] {
            assert_eq!(
                lines(text, cap, 5),
                vec![
                    Ok(b"ab\n".to_vec()),
                    Err(10),
                    Ok(b"\n".to_vec()),
                    Ok(b"xyz\n".to_vec()),
                    Err(13)
                ],
                "capacity {cap}"
            );
            // At the limit exactly: kept.
            assert_eq!(lines(b"12345\n12345", cap, 5).len(), 2);
            assert_eq!(
                lines(b"12345\n12345", cap, 5),
                vec![Ok(b"12345\n".to_vec()), Ok(b"12345".to_vec())]
            );
            assert_eq!(lines(b"123456", cap, 5), vec![Err(6)]);
        }
    }
}
