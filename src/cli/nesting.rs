//! How deep a problem file may nest (issue 21 §4): the limits of the parsers the command line
//! reads TOML and JSON with, and their errors worded to name the limit.
//!
//! Both parsers bound their own recursion, so a deeply nested file is an error, never a stack
//! overflow: the toml crate's parser refuses arrays and inline tables nested more than
//! [`TOML_MAX_DEPTH`] deep, and keys (dotted, or a table's header) of more than
//! [`TOML_MAX_DEPTH`] parts,
//! serde_json refuses arrays and objects nested more than [`JSON_MAX_DEPTH`] deep — for typed
//! reads and for `serde_json::Value` alike (the drawing rewrite of `outline = "part.dxf"`, a
//! batch's `problem_name`, a `quality` record are such reads; a value serde ignores is skipped
//! without recursion). Their own messages do not say what the limit is ("cannot recurse
//! further", "recursion limit exceeded"), and the toml crate's quotes the whole offending
//! line (a 10⁶-deep array is a 2 MB message): these functions say it instead. The tests pin
//! both numbers to the parsers' behaviour.

/// The toml crate's nesting limit (its parser's `LIMIT`): arrays and inline tables inside one
/// another, at most this many deep.
pub const TOML_MAX_DEPTH: usize = 80;

/// serde_json's nesting limit: arrays and objects inside one another, the top-level object
/// included, at most this many deep (its recursion limit of 128 is reached by the 128th).
pub const JSON_MAX_DEPTH: usize = 127;

/// The toml crate's own messages for its limit: its parser's (nesting; a key of 82 parts or
/// more), its deserialiser's (a key of 81 parts, without a position).
const TOML_DEPTH_MESSAGES: [&str; 2] = [
    "cannot recurse further; max recursion depth met",
    "recursion limit",
];

/// The message for a TOML parse error `e` that is the nesting limit (`None`: another error),
/// at `line`:`column` (1-based, as the toml crate counts them).
pub fn toml_too_deep(
    e: &toml::de::Error,
    line: Option<u64>,
    column: Option<u64>,
) -> Option<String> {
    if !TOML_DEPTH_MESSAGES.contains(&e.message().trim()) {
        return None;
    }
    let at = match (line, column) {
        (Some(l), Some(c)) => format!(" at line {l}, column {c}"),
        _ => String::new(),
    };
    Some(format!(
        "TOML parse error{at}: nested too deep: arrays and inline tables inside one another \
         more than {TOML_MAX_DEPTH} levels deep, or a key of more than {TOML_MAX_DEPTH} parts \
         (the limit of the TOML parser); no problem file nests so deep"
    ))
}

/// serde_json's message for its limit, without its position.
const JSON_DEPTH_MESSAGE: &str = "recursion limit exceeded";

/// Whether the JSON parse error `e` is the nesting limit.
pub fn json_too_deep(e: &serde_json::Error) -> bool {
    e.to_string().starts_with(JSON_DEPTH_MESSAGE)
}

/// serde_json's message `msg` (its position cut off), reworded when it is the nesting limit.
pub fn json_message(msg: &str) -> std::borrow::Cow<'_, str> {
    if msg == JSON_DEPTH_MESSAGE {
        format!(
            "nested too deep: arrays and objects inside one another more than {JSON_MAX_DEPTH} \
             levels deep (the limit of the JSON parser); no problem file nests so deep"
        )
        .into()
    } else {
        msg.into()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arrays(depth: usize) -> String {
        format!("a = {}{}", "[".repeat(depth), "]".repeat(depth))
    }

    fn tables(depth: usize) -> String {
        format!("a = {}1{}", "{b = ".repeat(depth), "}".repeat(depth))
    }

    #[test]
    fn the_toml_limit_is_the_parsers() {
        for text in [arrays(TOML_MAX_DEPTH), tables(TOML_MAX_DEPTH)] {
            toml::from_str::<toml::Table>(&text).unwrap_or_else(|e| panic!("{e}"));
        }
        for text in [arrays(TOML_MAX_DEPTH + 1), tables(TOML_MAX_DEPTH + 1)] {
            let e = toml::from_str::<toml::Table>(&text).unwrap_err();
            let m = toml_too_deep(&e, Some(1), Some(5)).expect("the nesting limit");
            assert!(m.contains("more than 80 levels deep"), "{m}");
        }
        // Keys count too, dotted or in a header: 80 parts read, 81 and 82 do not (the
        // deserialiser's message, then the parser's).
        let key = |parts: usize| vec!["k"; parts].join(".");
        for text in [
            |k: &str| format!("{k} = 1"),
            |k: &str| format!("[{k}]\na = 1"),
        ] {
            toml::from_str::<toml::Table>(&text(&key(TOML_MAX_DEPTH))).unwrap();
            for parts in [TOML_MAX_DEPTH + 1, TOML_MAX_DEPTH + 2] {
                let e = toml::from_str::<toml::Table>(&text(&key(parts))).unwrap_err();
                assert!(toml_too_deep(&e, None, None).is_some(), "{parts}: {e}");
            }
        }
        // Another error is left alone.
        let e = toml::from_str::<toml::Table>("a = [1, ").unwrap_err();
        assert!(toml_too_deep(&e, None, None).is_none(), "{e}");
    }

    #[test]
    fn the_json_limit_is_the_parsers() {
        // The top-level object is one level.
        let text = |depth: usize| {
            format!(
                "{{\"a\": {}{}}}",
                "[".repeat(depth - 1),
                "]".repeat(depth - 1)
            )
        };
        serde_json::from_str::<serde_json::Value>(&text(JSON_MAX_DEPTH)).unwrap();
        let e = serde_json::from_str::<serde_json::Value>(&text(JSON_MAX_DEPTH + 1)).unwrap_err();
        assert!(json_too_deep(&e), "{e}");
        assert!(json_message(JSON_DEPTH_MESSAGE).contains("more than 127 levels deep"));
        let e = serde_json::from_str::<serde_json::Value>("[1,").unwrap_err();
        assert!(!json_too_deep(&e));
        assert_eq!(json_message("expected value"), "expected value");
    }
}
