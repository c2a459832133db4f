//! The input text formats ([`InputFormat`]) and where a value error is in an input text: a
//! field path (`fingers[0].at`, `fourth.edge`, `vertices`) located in the TOML (with the toml
//! crate's spans) or JSON document (a small scanner), so that an error found after parsing — a
//! fraction outside [0, 1], a point off the boundary — gives its line and column like a parse
//! error does.
//!
//! One numbering: the records number fingers from 1 (`"finger": 1`), and so do messages:
//! `fingers[1]` is the first `[[fingers]]` table. The library names them 0-based (its arrays);
//! [`ValueError::new`] renumbers.

use anyhow::{Result, bail};
use grasp4::error::Error;
use std::fmt;
use std::path::Path;

/// Input text formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum InputFormat {
    /// TOML.
    Toml,
    /// JSON.
    Json,
}

impl InputFormat {
    /// From the text itself, for a file whose extension says neither: a JSON problem is an
    /// object, so its first non-blank character is `{`; a TOML file never starts with one.
    pub fn sniff(text: &str) -> Self {
        if text.trim_start().starts_with('{') {
            InputFormat::Json
        } else {
            InputFormat::Toml
        }
    }

    /// From a file's extension.
    pub fn from_path(path: &Path) -> Result<Self> {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("toml") => Ok(InputFormat::Toml),
            Some(e) if e.eq_ignore_ascii_case("json") => Ok(InputFormat::Json),
            _ => bail!("unknown input format: expected a .toml or .json file"),
        }
    }
}

/// A value error of an input: the message, and the field, line and column as data (for the
/// error records' `field`, `line` and `column` keys).
#[derive(Debug, Clone)]
pub struct ValueError {
    /// The field as the messages name it (fingers from 1), e.g. `fingers[1].at`.
    pub field: String,
    /// 1-based line of the offending value in the input's source (for `--lines`: the line of
    /// the JSON Lines file), if it could be located.
    pub line: Option<usize>,
    /// 1-based column (in characters) of the value on that line.
    pub column: Option<usize>,
    /// What is wrong (without the field).
    pub what: String,
    /// `invalid problem` or `invalid grasp`.
    context: &'static str,
}

impl ValueError {
    /// The library error `e` (0-based field names) of the input `text`, whose first line is
    /// line `first_line` of its source.
    pub fn new(
        context: &'static str,
        text: &str,
        format: InputFormat,
        first_line: usize,
        e: &Error,
    ) -> Self {
        let path = parse_path(e.field());
        let at = match format {
            InputFormat::Toml => toml_locate(text, &path),
            InputFormat::Json => json_locate(text, &path),
        };
        let (line, column) = match at {
            Some(offset) => {
                let (l, c) = line_column(text, offset);
                (Some(l + first_line - 1), Some(c))
            }
            None => (None, None),
        };
        ValueError {
            field: renumber(e.field()),
            line,
            column,
            what: e.kind().to_string(),
            context,
        }
    }
}

impl fmt::Display for ValueError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}: {}", self.context, self.field, self.what)?;
        if let (Some(l), Some(c)) = (self.line, self.column) {
            write!(f, " (line {l}, column {c})")?;
        }
        Ok(())
    }
}

impl std::error::Error for ValueError {}

/// `fingers[i]…` (0-based, the library's) as the messages number fingers: `fingers[i+1]…`.
pub fn renumber(field: &str) -> String {
    if let Some(rest) = field.strip_prefix("fingers[")
        && let Some(close) = rest.find(']')
        && let Ok(i) = rest[..close].parse::<usize>()
    {
        return format!("fingers[{}]{}", i + 1, &rest[close + 1..]);
    }
    field.to_string()
}

/// One step of a field path.
#[derive(Debug, PartialEq)]
enum Seg<'a> {
    Key(&'a str),
    Index(usize),
}

/// `fingers[0].at` → `fingers`, 0, `at`. Anything that is not a path (`--tol`) gives the
/// segments it can; locating then fails quietly.
fn parse_path(field: &str) -> Vec<Seg<'_>> {
    let mut out = Vec::new();
    for part in field.split('.') {
        let (key, mut rest) = match part.find('[') {
            Some(b) => (&part[..b], &part[b..]),
            None => (part, ""),
        };
        if !key.is_empty() {
            out.push(Seg::Key(key));
        }
        while let Some(r) = rest.strip_prefix('[') {
            let Some(close) = r.find(']') else { break };
            match r[..close].parse() {
                Ok(i) => out.push(Seg::Index(i)),
                Err(_) => return out,
            }
            rest = &r[close + 1..];
        }
    }
    out
}

/// 1-based line and character column of byte `offset`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, text[start..offset].chars().count() + 1)
}

/// The byte offset of the value at `path` in a TOML document: the deepest part of the path
/// that exists (a missing key points at its table).
fn toml_locate(text: &str, path: &[Seg]) -> Option<usize> {
    use toml::de::{DeTable, DeValue};
    let doc = DeTable::parse(text).ok()?;
    let mut best: Option<usize> = None;
    let mut table: Option<&DeTable> = Some(doc.get_ref());
    let mut value: Option<&DeValue> = None;
    for seg in path {
        let next = match (seg, table, value) {
            (Seg::Key(k), Some(t), _) => t
                .iter()
                .find(|(name, _)| name.get_ref().as_ref() == *k)
                .map(|(_, v)| v),
            (Seg::Index(i), _, Some(DeValue::Array(a))) => a.get(*i),
            _ => None,
        };
        let Some(v) = next else { break };
        let span = v.span();
        // An element of an array of tables spans its keys; point at its first key then.
        best = Some(span.start);
        value = Some(v.get_ref());
        table = match v.get_ref() {
            DeValue::Table(t) => Some(t),
            _ => None,
        };
    }
    best
}

/// The byte offset of the value at `path` in a JSON document (the deepest part that exists).
fn json_locate(text: &str, path: &[Seg]) -> Option<usize> {
    let b = text.as_bytes();
    let mut pos = skip_ws(b, 0);
    let mut best = None;
    for seg in path {
        let found = match (seg, b.get(pos)) {
            (Seg::Key(k), Some(b'{')) => object_member(b, pos, k)?,
            (Seg::Index(i), Some(b'[')) => array_element(b, pos, *i)?,
            _ => None,
        };
        let Some(p) = found else { break };
        pos = p;
        best = Some(p);
    }
    best
}

fn skip_ws(b: &[u8], mut i: usize) -> usize {
    while i < b.len() && b[i].is_ascii_whitespace() {
        i += 1;
    }
    i
}

/// The end of the string starting at `i` (at its `"`), just past the closing quote.
fn skip_string(b: &[u8], mut i: usize) -> Option<usize> {
    i += 1;
    while i < b.len() {
        match b[i] {
            b'\\' => i += 2,
            b'"' => return Some(i + 1),
            _ => i += 1,
        }
    }
    None
}

/// The end of the value starting at `i`.
fn skip_value(b: &[u8], i: usize) -> Option<usize> {
    match b.get(i)? {
        b'"' => skip_string(b, i),
        b'{' | b'[' => {
            let mut depth = 0usize;
            let mut j = i;
            while j < b.len() {
                match b[j] {
                    b'"' => {
                        j = skip_string(b, j)?;
                        continue;
                    }
                    b'{' | b'[' => depth += 1,
                    b'}' | b']' => {
                        depth -= 1;
                        if depth == 0 {
                            return Some(j + 1);
                        }
                    }
                    _ => {}
                }
                j += 1;
            }
            None
        }
        _ => {
            let mut j = i;
            while j < b.len() && !matches!(b[j], b',' | b'}' | b']') && !b[j].is_ascii_whitespace()
            {
                j += 1;
            }
            Some(j)
        }
    }
}

/// The start of member `key`'s value in the object at `i` (`Some(None)`: no such key).
fn object_member(b: &[u8], i: usize, key: &str) -> Option<Option<usize>> {
    let mut j = skip_ws(b, i + 1);
    loop {
        match b.get(j)? {
            b'}' => return Some(None),
            b'"' => {
                let end = skip_string(b, j)?;
                let name: String = serde_json::from_slice(&b[j..end]).ok()?;
                let colon = skip_ws(b, end);
                if b.get(colon) != Some(&b':') {
                    return None;
                }
                let v = skip_ws(b, colon + 1);
                if name == key {
                    return Some(Some(v));
                }
                j = skip_ws(b, skip_value(b, v)?);
                if b.get(j) == Some(&b',') {
                    j = skip_ws(b, j + 1);
                }
            }
            _ => return None,
        }
    }
}

/// The start of element `n` of the array at `i` (`Some(None)`: too short).
fn array_element(b: &[u8], i: usize, n: usize) -> Option<Option<usize>> {
    let mut j = skip_ws(b, i + 1);
    let mut k = 0;
    loop {
        if b.get(j)? == &b']' {
            return Some(None);
        }
        if k == n {
            return Some(Some(j));
        }
        j = skip_ws(b, skip_value(b, j)?);
        if b.get(j) == Some(&b',') {
            j = skip_ws(b, j + 1);
        }
        k += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_are_split_into_keys_and_indices() {
        assert_eq!(
            parse_path("fingers[2].at"),
            [Seg::Key("fingers"), Seg::Index(2), Seg::Key("at")]
        );
        assert_eq!(parse_path("fourth"), [Seg::Key("fourth")]);
        assert_eq!(renumber("fingers[0].at"), "fingers[1].at");
        assert_eq!(renumber("fourth.edge"), "fourth.edge");
    }

    #[test]
    fn json_values_are_found_where_they_are() {
        let t = r#"{"a": [1, {"b": "x,]}"}, 3], "fingers": [{"at": 1}, {"edge": 2, "at": 1.5}]}"#;
        let p = json_locate(t, &parse_path("fingers[1].at")).unwrap();
        assert_eq!(&t[p..p + 3], "1.5");
        let p = json_locate(t, &parse_path("a[2]")).unwrap();
        assert_eq!(&t[p..p + 1], "3");
        // A missing key: the deepest part that exists.
        let p = json_locate(t, &parse_path("fingers[0].point")).unwrap();
        assert_eq!(&t[p..p + 2], "{\"");
    }

    #[test]
    fn toml_values_are_found_where_they_are() {
        let t = "vertices = [[0, 0], [1, 0], [1, 1]]\n\n[[fingers]]\nedge = 0\nat = 0.5\n\n\
                 [[fingers]]\nedge = 1\nat = 1.5\n";
        let p = toml_locate(t, &parse_path("fingers[1].at")).unwrap();
        assert_eq!(&t[p..p + 3], "1.5");
        assert_eq!(line_column(t, p), (9, 6));
        let p = toml_locate(t, &parse_path("vertices")).unwrap();
        assert_eq!(line_column(t, p), (1, 12));
    }
}
