//! `--format csv`: one row per input under a header, fixed columns (docs/formats.md), for
//! spreadsheets. Numbers are written as in the JSON records (rounded to `--precision`, 0 up to
//! rounding as 0); an unknown value is an empty field; a bad input's row has `file`, `line`,
//! `name` and `error` (its message on one line) and the other fields empty. Every row is one
//! line, so `--resume` counts rows by lines.

use super::*;

/// The columns of `solve`.
pub const SOLVE: &str =
    "file,line,name,mode,force_closure,case,quality,tau,edge,at,x,y,reason,error";
/// The columns of `quality`.
pub const QUALITY: &str = "file,line,name,mode,force_closure,quality,q_f,fingers,face,error";
/// The columns of `synth`.
pub const SYNTH: &str = "file,line,name,force_closure,quality,q_lo,q_hi,upper_bound,certified,\
edge1,at1,edge2,at2,edge3,at3,edge4,at4,error";

/// One CSV row being built.
pub(crate) struct Row(Vec<String>);

impl Row {
    pub(crate) fn new(file: &str, line: Option<u64>, name: Option<&str>) -> Self {
        let mut r = Row(Vec::new());
        r.text(file);
        r.int(line);
        r.text(name.unwrap_or(""));
        r
    }

    /// A text field, quoted when it holds a comma, a quote or a line break (RFC 4180).
    pub(crate) fn text(&mut self, s: &str) {
        if s.contains([',', '"', '\n', '\r']) {
            self.0.push(format!("\"{}\"", s.replace('"', "\"\"")));
        } else {
            self.0.push(s.to_string());
        }
    }

    pub(crate) fn int(&mut self, x: Option<impl fmt::Display>) {
        self.0.push(x.map(|x| x.to_string()).unwrap_or_default());
    }

    pub(crate) fn bool(&mut self, b: bool) {
        self.0.push(b.to_string());
    }

    /// A number as the JSON records write it; empty when not finite or unknown.
    pub(crate) fn num(&mut self, x: Option<Num>) {
        let s = x
            .and_then(|n| serde_json::to_string(&n).ok())
            .filter(|s| s != "null")
            .unwrap_or_default();
        self.0.push(s);
    }

    /// Appends the row (padded with empty fields to `columns`) and a newline.
    pub(crate) fn write(mut self, columns: usize, out: &mut Vec<u8>) {
        while self.0.len() < columns {
            self.0.push(String::new());
        }
        out.extend_from_slice(self.0.join(",").as_bytes());
        out.push(b'\n');
    }
}

/// The number of columns of `header`.
pub fn count(header: &str) -> usize {
    header.split(',').count()
}

/// A message on one line: a multi-line parser message (position, the line with a caret, the
/// message) becomes its first line and its last (`line` and `column` have their own fields in
/// the JSON record).
pub fn one_line(msg: &str) -> String {
    let lines: Vec<&str> = msg.lines().filter(|l| !l.trim().is_empty()).collect();
    match lines.as_slice() {
        [] => String::new(),
        [one] => one.to_string(),
        [first, .., last] => format!("{first}: {}", last.trim()),
    }
}

/// Appends the row of a bad input: `file`, `line`, `name`, empty fields, `error` last.
pub fn write_error_csv(info: &ErrorInfo, header: &str, out: &mut Vec<u8>) {
    let n = count(header);
    let mut r = Row::new(info.file, info.line, info.name);
    while r.0.len() < n - 1 {
        r.0.push(String::new());
    }
    r.text(&one_line(info.error));
    r.write(n, out);
}

impl Report<'_> {
    /// The `solve` row ([`SOLVE`]).
    pub(super) fn csv(&self, line: Option<u64>, p: Precision, out: &mut Vec<u8>) {
        let s = &self.sol;
        let mut r = Row::new(self.file, line, self.name);
        r.text(match self.ctx {
            Ctx::Polygon { .. } => "polygon",
            Ctx::Wrench(_) => "wrench",
        });
        r.bool(s.force_closure());
        r.int(self.case());
        r.num(Some(p.num(s.quality())));
        r.num(p.opt(s.tau()));
        let c = self.contact();
        let unit = match self.ctx {
            Ctx::Polygon { prepared, .. } => {
                unit_of(prepared.contacts.iter().map(|c| &c.point)).max(prepared.lambda.abs())
            }
            Ctx::Wrench(_) => 1.0,
        };
        let pl = p.with_unit(unit);
        r.int(c.map(|c| c.edge));
        r.num(c.map(|c| p.num(c.at)));
        r.num(c.map(|c| pl.length(c.point[0])));
        r.num(c.map(|c| pl.length(c.point[1])));
        r.text(s.reason().map(|r| r.describe()).unwrap_or(""));
        r.write(count(SOLVE), out);
    }
}

impl GraspReport<'_> {
    /// The `quality` row ([`QUALITY`]): `fingers` is their number, `face` the binding (or
    /// separating) face's fingers, space-separated.
    pub(super) fn csv(&self, line: Option<u64>, p: Precision, out: &mut Vec<u8>) {
        let q = &self.q;
        let mut r = Row::new(self.file, line, self.loaded.name.as_deref());
        r.text(if self.loaded.polygon {
            "polygon"
        } else {
            "wrench"
        });
        r.bool(q.force_closure);
        r.num(Some(p.num(q.quality)));
        r.num(Some(p.num(q.q_f)));
        r.int(Some(self.loaded.fingers.len()));
        let face: Vec<String> = q.face.iter().map(|i| (i + 1).to_string()).collect();
        r.text(&face.join(" "));
        r.write(count(QUALITY), out);
    }
}
