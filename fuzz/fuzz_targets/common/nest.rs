//! The nesting mode of the byte-taking reader targets (`svg`, `dxf`, `toml`, `json`; issue 21
//! §4): an input that starts with [`NEST`] is not read as it is but as
//!
//! ```text
//! 0xFF, kind, n0, n1, n2, content…
//! ```
//!
//! — the content wrapped in N = n0 + 256·n1 + 65,536·(n2 & 1) levels (up to 131,071: past
//! every limit, and past where the parsers' recursion used to overflow the stack) of the
//! nesting `kind` picks (modulo the target's kinds): nested elements, `<use>` and reference
//! chains, cycles, entities (SVG); blocks inserting blocks, a cycle, a fan-out, arrays (DXF);
//! nested arrays, inline tables, dotted keys (TOML); nested arrays, objects, a record (JSON).
//! 0xFF starts no UTF-8 text and no ASCII DXF, so the mode takes nothing from the plain
//! inputs. Seeds: `fuzz/seeds/TARGET/nesting-*.bin`.

/// The first byte of a nesting-mode input.
pub const NEST: u8 = 0xFF;

/// `(kind, N, content)` of a nesting-mode input, `None` for a plain one.
pub fn header(data: &[u8]) -> Option<(u8, usize, &[u8])> {
    match data {
        [NEST, kind, n0, n1, n2, content @ ..] => Some((
            *kind,
            usize::from(*n0) | usize::from(*n1) << 8 | usize::from(*n2 & 1) << 16,
            content,
        )),
        _ => None,
    }
}

/// A triangle, for the SVG wrappers' drawn part.
const TRIANGLE: &str = r#"<path d="M0 0 L10 0 L10 10 Z"/>"#;

/// The SVG document of a nesting-mode input: `content` (any text) inside `n` levels of the
/// `kind`'s nesting.
pub fn svg(kind: u8, n: usize, content: &str) -> String {
    let head = r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="100" height="100">"#;
    // A chain of `n` definitions, each linking to the next; the last links to the first when
    // `cycle`.
    let chain = |def: &dyn Fn(usize, usize) -> String, cycle: bool| -> String {
        (0..n)
            .map(|i| def(i, if cycle && i + 1 == n { 0 } else { i + 1 }))
            .collect()
    };
    match kind % 8 {
        0 => format!(
            "{head}{}{content}{TRIANGLE}{}</svg>",
            "<g>".repeat(n),
            "</g>".repeat(n)
        ),
        1 => {
            let uses = chain(
                &|i, j| format!(r##"<g id="l{j}"><use xlink:href="#l{i}"/></g>"##),
                false,
            );
            format!(
                r##"{head}<defs><g id="l0">{content}{TRIANGLE}</g>{uses}</defs><use href="#l{n}"/></svg>"##
            )
        }
        2 | 3 => {
            // Clip paths clipped by the next; a cycle for kind 3.
            let clips = chain(
                &|i, j| {
                    format!(
                        r#"<clipPath id="c{i}" clip-path="url(#c{j})">{content}<rect width="5" height="5"/></clipPath>"#
                    )
                },
                kind % 8 == 3,
            );
            format!(
                r#"{head}<defs>{clips}</defs><path d="M0 0 L10 0 L10 10 Z" clip-path="url(#c0)"/></svg>"#
            )
        }
        4 => {
            let patterns = chain(
                &|i, j| {
                    format!(
                        r#"<pattern id="p{i}" width="5" height="5" patternUnits="userSpaceOnUse">{content}<rect width="2" height="2" fill="url(#p{j})"/></pattern>"#
                    )
                },
                false,
            );
            format!(
                r#"{head}<defs>{patterns}</defs><path d="M0 0 L10 0 L10 10 Z" fill="url(#p0)"/></svg>"#
            )
        }
        5 => {
            let markers = chain(
                &|i, j| {
                    format!(
                        r#"<marker id="m{i}">{content}<path d="M0 0 L3 0 L3 3" marker-start="url(#m{j})"/></marker>"#
                    )
                },
                false,
            );
            format!(
                r#"{head}<defs>{markers}</defs><path d="M0 0 L10 0 L10 10 Z" marker-start="url(#m0)"/></svg>"#
            )
        }
        6 => {
            // Clip paths chained by a `<style>` sheet: at most 2,047 (past the limit), since
            // every rule is matched against every element (usvg's cost too, quadratic: 10⁵
            // rules would be a timeout that says nothing about nesting).
            let n = n % 2048;
            let rules: String = (0..n)
                .map(|i| format!(".k{i}{{clip-path:url(#c{})}}", i + 1))
                .collect();
            let clips: String = (0..n)
                .map(|i| {
                    format!(
                        r#"<clipPath id="c{i}" class="k{i}">{content}<rect width="5" height="5"/></clipPath>"#
                    )
                })
                .collect();
            format!(
                r#"{head}<style>{rules}</style><defs>{clips}</defs><path d="M0 0 L10 0 L10 10 Z" clip-path="url(#c0)"/></svg>"#
            )
        }
        _ => format!(
            r#"<!DOCTYPE svg [<!ENTITY deep '{}{}'>]>{head}&deep;{TRIANGLE}</svg>"#,
            "<g>".repeat(n) + content,
            "</g>".repeat(n)
        ),
    }
}

/// One `(code, value)` group of an ASCII DXF.
fn group(out: &mut String, code: u16, value: &str) {
    out.push_str(&format!("{code:>3}\n{value}\n"));
}

/// An INSERT of `name` with `cols` × `rows` cells.
fn insert(out: &mut String, name: &str, cols: i16, rows: i16) {
    group(out, 0, "INSERT");
    group(out, 8, "0");
    group(out, 2, name);
    for c in [10, 20, 30] {
        group(out, c, "0.0");
    }
    if cols != 1 || rows != 1 {
        group(out, 70, &cols.to_string());
        group(out, 71, &rows.to_string());
        group(out, 44, "20.0");
        group(out, 45, "20.0");
    }
}

/// The ASCII DXF of a nesting-mode input: `n` blocks `B0` … inserting one another (`kind`:
/// a chain, a chain whose last block inserts the first, each inserting the next twice, or
/// arrays of `n` × `n` cells), the innermost holding `content` (group codes as text) and a
/// square; the model space inserts `B0`.
pub fn dxf(kind: u8, n: usize, content: &str) -> String {
    let n = n.max(1);
    let mut s = String::new();
    group(&mut s, 0, "SECTION");
    group(&mut s, 2, "BLOCKS");
    for k in 0..n {
        let name = format!("B{k}");
        group(&mut s, 0, "BLOCK");
        group(&mut s, 8, "0");
        group(&mut s, 2, &name);
        group(&mut s, 70, "0");
        for c in [10, 20, 30] {
            group(&mut s, c, "0.0");
        }
        group(&mut s, 3, &name);
        let next = format!("B{}", k + 1);
        match kind % 4 {
            _ if k + 1 < n && kind % 4 != 3 => {
                insert(&mut s, &next, 1, 1);
                if kind % 4 == 2 {
                    insert(&mut s, &next, 1, 1);
                }
            }
            1 => insert(&mut s, "B0", 1, 1),
            3 if k + 1 < n => {
                let cells = i16::try_from(n).unwrap_or(i16::MAX);
                insert(&mut s, &next, cells, cells);
            }
            _ => {}
        }
        if k + 1 == n {
            s.push_str(content);
            if !content.is_empty() && !content.ends_with('\n') {
                s.push('\n');
            }
            for (a, b) in [
                ([0, 0], [10, 0]),
                ([10, 0], [10, 10]),
                ([10, 10], [0, 10]),
                ([0, 10], [0, 0]),
            ] {
                group(&mut s, 0, "LINE");
                group(&mut s, 8, "0");
                for (c, v) in [(10, a[0]), (20, a[1]), (11, b[0]), (21, b[1])] {
                    group(&mut s, c, &v.to_string());
                }
            }
        }
        group(&mut s, 0, "ENDBLK");
        group(&mut s, 8, "0");
    }
    group(&mut s, 0, "ENDSEC");
    group(&mut s, 0, "SECTION");
    group(&mut s, 2, "ENTITIES");
    insert(&mut s, "B0", 1, 1);
    group(&mut s, 0, "ENDSEC");
    group(&mut s, 0, "EOF");
    s
}

/// The TOML problem text of a nesting-mode input: `content` (a value) inside `n` nested arrays,
/// `n` nested inline tables, or as the value of a dotted key of `n` parts.
pub fn toml(kind: u8, n: usize, content: &str) -> String {
    let value = if content.trim().is_empty() {
        "1"
    } else {
        content
    };
    match kind % 3 {
        0 => format!("import = {}{value}{}\n", "[".repeat(n), "]".repeat(n)),
        1 => format!(
            "name = \"x\"\nimport = {}{value}{}\n",
            "{a = ".repeat(n),
            "}".repeat(n)
        ),
        _ => format!("{} = {value}\n", vec!["k"; n.max(1)].join(".")),
    }
}

/// The JSON problem text of a nesting-mode input: `content` (a value) inside `n` nested arrays
/// or objects under `import`, the whole content inside `n` arrays, or a `quality` record whose
/// `fingers` nest `n` deep.
pub fn json(kind: u8, n: usize, content: &str) -> String {
    let value = if content.trim().is_empty() {
        "1"
    } else {
        content
    };
    match kind % 4 {
        0 => format!("{{\"import\": {}{value}{}}}", "[".repeat(n), "]".repeat(n)),
        1 => format!(
            "{{\"name\": \"x\", \"import\": {}{value}{}}}",
            "{\"a\": ".repeat(n),
            "}".repeat(n)
        ),
        2 => format!("{}{value}{}", "[".repeat(n), "]".repeat(n)),
        _ => format!(
            "{{\"file\": \"x\", \"fingers\": {}{value}{}}}",
            "[".repeat(n),
            "]".repeat(n)
        ),
    }
}
