//! What went wrong with one input, as data.
//!
//! An error is built where it happens — the TOML or JSON parser (with the position the parser
//! gives: a toml span, serde_json's line and column), a value the library refused
//! ([`crate::cli::position::ValueError`], located in the text), a key of the problem file that
//! the command line checks itself — as an [`InputError`]: its [`Failure`] kind, the field path,
//! the line and the column, and the message. It travels inside `anyhow` (so that context can
//! be added on the way), and the batch finds it again in the error's chain
//! ([`InputError::of`]): the error records' `field`, `line` and `column` keys (JSON and CSV)
//! come from this data, never from the message's wording.

use std::fmt;

/// What kind of error an input had.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Failure {
    /// The text is not valid TOML or JSON, or not a problem (an unknown, missing or duplicate
    /// key, a value of the wrong type): the parser's position.
    Parse,
    /// A value was read but refused (a fraction outside [0, 1], a point off the boundary, a
    /// polygon that crosses itself), or a key the command line checks (`outline`, `layer`).
    Value,
    /// Anything else: a file that cannot be read, a drawing that gives no outline, a record
    /// that is not a grasp.
    Other,
}

/// An input's error: its kind, where it is, and the message (as printed).
#[derive(Debug, Clone)]
pub struct InputError {
    #[cfg_attr(not(test), allow(dead_code))]
    kind: Failure,
    field: Option<String>,
    line: Option<u64>,
    column: Option<u64>,
    message: String,
}

impl InputError {
    /// A parse error at `line`/`column` (1-based, of the input's source), naming `field` when
    /// the parser says which key is at fault.
    pub fn parse(message: String, line: Option<u64>, column: Option<u64>) -> Self {
        let field = serde_field(&message);
        InputError {
            kind: Failure::Parse,
            field,
            line,
            column,
            message,
        }
    }

    /// A refused value of `field`, at `line`/`column` when it could be located.
    pub fn value(field: &str, line: Option<u64>, column: Option<u64>, message: String) -> Self {
        InputError {
            kind: Failure::Value,
            field: Some(field.to_string()),
            line,
            column,
            message,
        }
    }

    /// `invalid problem: FIELD: WHAT` — a key the command line checks itself (no position).
    pub fn problem(field: &str, what: &str) -> Self {
        InputError::value(
            field,
            None,
            None,
            format!("invalid problem: {field}: {what}"),
        )
    }

    /// What kind of error it is. (The records have no key for it yet; the tests read it, and
    /// the readers' move into the library (issue 21 §2) will hand it to library callers.)
    #[cfg_attr(not(test), allow(dead_code))]
    pub fn kind(&self) -> Failure {
        self.kind
    }

    /// The field at fault (`fingers[1].at`, `fourth.edge`, `colour`), when known.
    pub fn field(&self) -> Option<&str> {
        self.field.as_deref()
    }

    /// The line it points at (1-based), when known.
    pub fn line(&self) -> Option<u64> {
        self.line
    }

    /// The column it points at (1-based), when known.
    pub fn column(&self) -> Option<u64> {
        self.column
    }

    /// The error's data found in `e`'s chain (the outermost [`InputError`], or the
    /// [`ValueError`](crate::cli::position::ValueError) it was built from); an error without
    /// one is [`Failure::Other`] with no position. The message is always `e`'s whole chain.
    pub fn of(e: &anyhow::Error) -> Self {
        let message = format!("{e:#}");
        for cause in e.chain() {
            if let Some(ie) = cause.downcast_ref::<InputError>() {
                return InputError {
                    message,
                    ..ie.clone()
                };
            }
            if let Some(v) = cause.downcast_ref::<crate::cli::position::ValueError>() {
                return InputError {
                    kind: Failure::Value,
                    field: Some(v.field.clone()),
                    line: v.line.map(|l| l as u64),
                    column: v.column.map(|c| c as u64),
                    message,
                };
            }
        }
        InputError {
            kind: Failure::Other,
            field: None,
            line: None,
            column: None,
            message,
        }
    }

    /// The same data with another message (the tests reword every message with it, to show
    /// that the records' keys do not depend on it).
    #[cfg(test)]
    pub fn reworded(self, message: &str) -> Self {
        InputError {
            message: message.to_string(),
            ..self
        }
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for InputError {}

/// A task's `?` on an `anyhow` error keeps the data of the [`InputError`] in its chain.
impl From<anyhow::Error> for InputError {
    fn from(e: anyhow::Error) -> Self {
        InputError::of(&e)
    }
}

/// The line and column (1-based) of byte `index` of a TOML text as the toml crate's own
/// message states them (its `translate_position`: at or past the end, the column runs on
/// past the last character), so that an error record's keys and its message agree.
pub fn toml_position(input: &str, index: usize) -> (u64, u64) {
    let input = input.as_bytes();
    if input.is_empty() {
        return (1, index as u64 + 1);
    }
    let safe = index.min(input.len() - 1);
    let past = index - safe;
    let line_start = input[..safe]
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |nl| nl + 1);
    let line = input[..line_start].iter().filter(|&&b| b == b'\n').count();
    let column = std::str::from_utf8(&input[line_start..=safe])
        .map(|s| s.chars().count() - 1)
        .unwrap_or(safe - line_start)
        + past;
    (line as u64 + 1, column as u64 + 1)
}

/// The key that serde's derived deserialisers name in their own messages (``unknown field
/// `x` ``, ``missing field `x` ``, ``duplicate field `x` ``): serde gives it only in the text,
/// so it is read there once, where the parser's error is turned into data.
fn serde_field(msg: &str) -> Option<String> {
    ["unknown field `", "missing field `", "duplicate field `"]
        .iter()
        .find_map(|word| {
            let rest = &msg[msg.find(word)? + word.len()..];
            Some(rest[..rest.find('`')?].to_string())
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn serde_names_its_fields_in_the_message() {
        assert_eq!(
            serde_field("unknown field `colour`, expected one of `name`").as_deref(),
            Some("colour")
        );
        assert_eq!(
            serde_field("missing field `vertices`").as_deref(),
            Some("vertices")
        );
        assert_eq!(serde_field("expected a value"), None);
    }

    #[test]
    fn the_data_is_found_under_any_context() {
        let e = anyhow::Error::new(InputError::problem("layer", "expected a string, got 3"))
            .context("reading x.toml");
        let d = InputError::of(&e);
        assert_eq!(d.kind(), Failure::Value);
        assert_eq!(d.field(), Some("layer"));
        assert_eq!(
            d.to_string(),
            "reading x.toml: invalid problem: layer: expected a string, got 3"
        );
        let plain = InputError::of(&anyhow::anyhow!("no such file or directory"));
        assert_eq!(plain.kind(), Failure::Other);
        assert_eq!(
            (plain.field(), plain.line(), plain.column()),
            (None, None, None)
        );
    }
}
