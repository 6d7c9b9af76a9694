//! The variable file (spec §11): the text listing `.lsv` (or a text `.var`) that holds the taught
//! values of a program's variables, read ([`parse`]), matched to the program's declarations
//! ([`bind`], codes L1–L4) and written back in the same layout ([`write`]).

use crate::ast::Program;
use crate::diag::{Diagnostic, Span};
use crate::types::Type;
use std::fmt::Write as _;

/// The type tag of an entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tag {
    /// `INT`: INTEGER.
    Int,
    /// `REA`: REAL.
    Rea,
    /// `BOO`: BOOLEAN.
    Boo,
    /// `STR`: STRING.
    Str,
    /// `POS`: POSITION.
    Pos,
    /// `JNTP`: JOINTPOS.
    Jntp,
    /// `XTND`: XTNDPOS.
    Xtnd,
}

impl Tag {
    fn parse(word: &str) -> Option<Tag> {
        Some(match word.to_ascii_uppercase().as_str() {
            "INT" => Tag::Int,
            "REA" => Tag::Rea,
            "BOO" => Tag::Boo,
            "STR" => Tag::Str,
            "POS" => Tag::Pos,
            "JNTP" => Tag::Jntp,
            "XTND" => Tag::Xtnd,
            _ => return None,
        })
    }
    /// As written in the file.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Tag::Int => "INT",
            Tag::Rea => "REA",
            Tag::Boo => "BOO",
            Tag::Str => "STR",
            Tag::Pos => "POS",
            Tag::Jntp => "JNTP",
            Tag::Xtnd => "XTND",
        }
    }
    /// The PDL2 type name of the tag.
    #[must_use]
    pub fn type_name(self) -> &'static str {
        match self {
            Tag::Int => "INTEGER",
            Tag::Rea => "REAL",
            Tag::Boo => "BOOLEAN",
            Tag::Str => "STRING",
            Tag::Pos => "POSITION",
            Tag::Jntp => "JOINTPOS",
            Tag::Xtnd => "XTNDPOS",
        }
    }
    fn matches(self, t: &Type) -> bool {
        matches!(
            (self, t),
            (Tag::Int, Type::Integer)
                | (Tag::Rea, Type::Real)
                | (Tag::Boo, Type::Boolean)
                | (Tag::Str, Type::String(_))
                | (Tag::Pos, Type::Position)
                | (Tag::Jntp, Type::JointPos(_))
                | (Tag::Xtnd, Type::XtndPos(_))
        )
    }
}

/// A taught Cartesian pose: x, y, z [mm], A, E, R = e1, e2, e3 [deg] (ZYZ), configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct PosValue {
    /// x, y, z [mm] and e1, e2, e3 [deg].
    pub xyzaer: [f64; 6],
    /// The configuration string (`'S E W T1:n …'`, `''` = nearest).
    pub cnfg: String,
}

/// A value of the file.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// INT
    Int(i64),
    /// REA
    Real(f64),
    /// BOO
    Bool(bool),
    /// STR
    Str(String),
    /// POS
    Pos(PosValue),
    /// JNTP: joint values [deg or mm], axis 1 first.
    Jnt(Vec<f64>),
    /// XTND: the pose and the auxiliary axes.
    Xtnd(PosValue, Vec<f64>),
    /// `*******`: declared in the file without a value.
    Uninit,
}

/// One entry of the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// The variable's name as written.
    pub name: String,
    /// Its type tag.
    pub tag: Tag,
    /// `Arm: n` (JNTP, XTND).
    pub arm: Option<u32>,
    /// `Ax: n` (JNTP, XTND).
    pub axes: Option<u32>,
    /// Attribute words (`Priv`, …), kept for writing back.
    pub attrs: Vec<String>,
    /// The value.
    pub value: Value,
    /// The line of the entry's first line (1-based).
    pub line: u32,
}

/// A parsed file: the header lines and the entries.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VarFile {
    /// Free lines before the first entry (real files carry `NAME.VAR` and a date).
    pub header: Vec<String>,
    /// Entries in order.
    pub entries: Vec<Entry>,
}

fn span_at(line: u32, text: &str, col0: usize, len: usize) -> Span {
    let col = text[..col0.min(text.len())].chars().count() as u32 + 1;
    Span {
        line,
        col,
        start: 0,
        end: len,
    }
}

/// Splits a line into (byte offset, word) pairs, keeping a quoted string as one word.
fn words(text: &str) -> Vec<(usize, &str)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_whitespace() {
            i += 1;
            continue;
        }
        let s = i;
        if b[i] == b'\'' {
            i += 1;
            while i < b.len() {
                if b[i] == b'\'' {
                    if i + 1 < b.len() && b[i + 1] == b'\'' {
                        i += 2;
                        continue;
                    }
                    i += 1;
                    break;
                }
                i += 1;
            }
        } else {
            while i < b.len() && !b[i].is_ascii_whitespace() {
                i += 1;
            }
        }
        out.push((s, &text[s..i]));
    }
    out
}

fn unquote(w: &str) -> Option<String> {
    let inner = w.strip_prefix('\'')?.strip_suffix('\'')?;
    if inner.replace("''", "").contains('\'') {
        return None;
    }
    Some(inner.replace("''", "'"))
}

fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', "''"))
}

/// `KEY: value` pairs of a value line (`X:1.0 Y: 2` or `1: 0.0 2: -10`), keys upper-cased.
/// A key, its value and the byte offset of the key.
type Pair = (String, f64, usize);

fn pairs(text: &str) -> Result<Vec<Pair>, (usize, String)> {
    let ws = words(text);
    let mut out = Vec::new();
    let mut i = 0;
    while i < ws.len() {
        let (off, w) = ws[i];
        let Some(colon) = w.find(':') else {
            return Err((off, format!("expected 'KEY:value', found '{w}'")));
        };
        let key = w[..colon].to_ascii_uppercase();
        if key.is_empty() {
            return Err((off, format!("missing key before ':' in '{w}'")));
        }
        let mut val = &w[colon + 1..];
        if val.is_empty() {
            i += 1;
            let Some((_, v)) = ws.get(i) else {
                return Err((off, format!("missing value after '{w}'")));
            };
            val = v;
        }
        let v: f64 = val
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .ok_or_else(|| (off, format!("'{val}' is not a number (value of {key})")))?;
        out.push((key, v, off));
        i += 1;
    }
    Ok(out)
}

fn is_stars(t: &str) -> bool {
    t.len() >= 3 && t.bytes().all(|c| c == b'*')
}

struct Lines<'a> {
    lines: Vec<&'a str>,
    i: usize,
}

impl<'a> Lines<'a> {
    fn peek(&self) -> Option<&'a str> {
        self.lines.get(self.i).copied()
    }
}

/// Whether a line is an entry head: a name then a known tag.
fn entry_head(text: &str) -> bool {
    let ws = words(text);
    ws.len() >= 2
        && !text.starts_with([' ', '\t'])
        && ws[0]
            .1
            .bytes()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic())
        && ws[0]
            .1
            .bytes()
            .all(|c| c.is_ascii_alphanumeric() || c == b'_')
        && Tag::parse(ws[1].1).is_some()
}

/// Reads a variable file. Malformed entries are reported (L3) and skipped.
#[must_use]
pub fn parse(src: &str) -> (VarFile, Vec<Diagnostic>) {
    let mut diags = Vec::new();
    let mut file = VarFile::default();
    let mut ls = Lines {
        lines: src
            .split('\n')
            .map(|l| l.strip_suffix('\r').unwrap_or(l))
            .collect(),
        i: 0,
    };
    if src.ends_with('\n') {
        ls.lines.pop();
    }
    while let Some(l) = ls.peek() {
        if entry_head(l) {
            break;
        }
        file.header.push(l.to_string());
        ls.i += 1;
    }
    while let Some(l) = ls.peek() {
        let line = ls.i as u32 + 1;
        ls.i += 1;
        if l.trim().is_empty() {
            continue;
        }
        if !entry_head(l) {
            diags.push(Diagnostic::error(
                "L3",
                span_at(line, l, l.len() - l.trim_start().len(), l.trim().len()),
                format!("expected an entry 'name TAG …' (TAG one of INT REA BOO STR POS JNTP XTND), found '{}'", l.trim()),
            ));
            continue;
        }
        match entry(l, line, &mut ls) {
            Ok(e) => file.entries.push(e),
            Err(d) => {
                diags.push(d);
                // Skip the value lines of the broken entry.
                while ls
                    .peek()
                    .is_some_and(|n| !entry_head(n) && n.starts_with([' ', '\t']))
                {
                    ls.i += 1;
                }
            }
        }
    }
    (file, diags)
}

fn entry(l: &str, line: u32, ls: &mut Lines<'_>) -> Result<Entry, Diagnostic> {
    let ws = words(l);
    let name = ws[0].1.to_string();
    let tag = Tag::parse(ws[1].1).expect("entry_head checked the tag");
    let bad = |off: usize, w: &str, msg: String| {
        Diagnostic::error("L3", span_at(line, l, off, w.len()), msg)
    };
    let mut k = 2;
    let mut arm = None;
    let mut axes = None;
    let mut attrs = Vec::new();
    let mut scalar: Option<(usize, &str)> = None;
    while k < ws.len() {
        let (off, w) = ws[k];
        let up = w.to_ascii_uppercase();
        let (key, inline) = match up.split_once(':') {
            Some((a, b)) if a == "ARM" || a == "AX" => (Some(a.to_string()), b.to_string()),
            _ => (None, String::new()),
        };
        if let Some(key) = key {
            let val = if inline.is_empty() {
                k += 1;
                ws.get(k).map(|x| x.1.to_string()).unwrap_or_default()
            } else {
                inline
            };
            let n: u32 = val.parse().ok().filter(|n| *n >= 1).ok_or_else(|| {
                bad(
                    off,
                    w,
                    format!("'{key}:' needs a positive whole number, found '{val}'"),
                )
            })?;
            if key == "ARM" {
                arm = Some(n);
            } else {
                axes = Some(n);
            }
        } else if scalar.is_none()
            && matches!(tag, Tag::Int | Tag::Rea | Tag::Boo | Tag::Str)
            && (w.starts_with(['\'', '-', '+', '.'])
                || w.as_bytes()[0].is_ascii_digit()
                || is_stars(w)
                || !attrs.is_empty())
        {
            scalar = Some((off, w));
        } else if scalar.is_none() && w.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            attrs.push(w.to_string());
        } else {
            return Err(bad(
                off,
                w,
                format!("unexpected '{w}' in the entry of '{name}'"),
            ));
        }
        k += 1;
    }
    let value = match tag {
        Tag::Int | Tag::Rea | Tag::Boo | Tag::Str => match scalar {
            None => Value::Uninit,
            Some((_, w)) if is_stars(w) => Value::Uninit,
            Some((off, w)) => {
                let v = match tag {
                    Tag::Int => w
                        .parse::<i64>()
                        .ok()
                        .filter(|v| i32::try_from(*v).is_ok())
                        .map(Value::Int),
                    Tag::Rea => w
                        .parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite())
                        .map(Value::Real),
                    Tag::Boo => match w.to_ascii_uppercase().as_str() {
                        "TRUE" | "ON" => Some(Value::Bool(true)),
                        "FALSE" | "OFF" => Some(Value::Bool(false)),
                        _ => None,
                    },
                    _ => unquote(w).map(Value::Str),
                };
                v.ok_or_else(|| {
                    bad(
                        off,
                        w,
                        format!("'{w}' is not a {} value for '{name}'", tag.type_name()),
                    )
                })?
            }
        },
        Tag::Pos | Tag::Xtnd | Tag::Jntp => {
            let Some(vl) = ls.peek() else {
                return Err(bad(
                    0,
                    l,
                    format!("the {} entry '{name}' has no value line", tag.as_str()),
                ));
            };
            let vline = ls.i as u32 + 1;
            ls.i += 1;
            if is_stars(vl.trim()) {
                Value::Uninit
            } else {
                let ps = pairs(vl).map_err(|(off, msg)| {
                    Diagnostic::error(
                        "L3",
                        span_at(vline, vl, off, 1),
                        format!("{msg} (entry '{name}')"),
                    )
                })?;
                let lead = vl.len() - vl.trim_start().len();
                let vbad = |msg: String| {
                    Diagnostic::error("L3", span_at(vline, vl, lead, vl.trim().len()), msg)
                };
                if tag == Tag::Jntp {
                    let mut v = Vec::new();
                    for (i, (key, x, _)) in ps.iter().enumerate() {
                        if key.parse::<usize>().ok() != Some(i + 1) {
                            return Err(vbad(format!("joint values are '1: v 2: v …' in order; found '{key}:' as value {} of '{name}'", i + 1)));
                        }
                        v.push(*x);
                    }
                    if let Some(n) = axes {
                        if n as usize != v.len() {
                            return Err(vbad(format!(
                                "'{name}' declares Ax: {n} but lists {} joint values",
                                v.len()
                            )));
                        }
                    }
                    Value::Jnt(v)
                } else {
                    const KEYS: [&str; 6] = ["X", "Y", "Z", "A", "E", "R"];
                    if ps.len() < 6
                        || ps
                            .iter()
                            .take(6)
                            .zip(KEYS)
                            .any(|((k, _, _), want)| k != want)
                    {
                        return Err(vbad(format!(
                            "a position line is 'X:x Y:y Z:z A:a E:e R:r' (entry '{name}')"
                        )));
                    }
                    let mut xyz = [0.0; 6];
                    for (i, (_, x, _)) in ps.iter().take(6).enumerate() {
                        xyz[i] = *x;
                    }
                    let mut aux = Vec::new();
                    for (i, (key, x, _)) in ps.iter().skip(6).enumerate() {
                        if tag == Tag::Pos || key.parse::<usize>().ok() != Some(i + 1) {
                            return Err(vbad(format!(
                                "unexpected '{key}:' after R: in entry '{name}'"
                            )));
                        }
                        aux.push(*x);
                    }
                    if tag == Tag::Xtnd {
                        if let Some(n) = axes {
                            if n as usize != aux.len() {
                                return Err(vbad(format!(
                                    "'{name}' declares Ax: {n} but lists {} auxiliary values",
                                    aux.len()
                                )));
                            }
                        }
                    }
                    let mut cnfg = String::new();
                    if let Some(cl) = ls.peek() {
                        let t = cl.trim_start();
                        if t.len() >= 5 && t[..5].eq_ignore_ascii_case("CNFG:") {
                            let cline = ls.i as u32 + 1;
                            ls.i += 1;
                            let rest = t[5..].trim();
                            cnfg = unquote(rest).ok_or_else(|| {
                                Diagnostic::error(
                                    "L3",
                                    span_at(cline, cl, cl.len() - t.len(), t.len()),
                                    format!("the configuration of '{name}' must be quoted, e.g. CNFG: 'S E'"),
                                )
                            })?;
                        }
                    }
                    let p = PosValue { xyzaer: xyz, cnfg };
                    if tag == Tag::Pos {
                        Value::Pos(p)
                    } else {
                        Value::Xtnd(p, aux)
                    }
                }
            }
        }
    };
    Ok(Entry {
        name,
        tag,
        arm,
        axes,
        attrs,
        value,
        line,
    })
}

fn num(x: f64) -> String {
    // Shortest text that reads back to the same number.
    format!("{x}")
}

/// Writes a variable file in the layout [`parse`] reads (and that the examples of spec §11
/// show); `parse(write(f)) == f` for every file `parse` accepts, line numbers aside.
#[must_use]
pub fn write(file: &VarFile) -> String {
    let mut s = String::new();
    for h in &file.header {
        let _ = writeln!(s, "{h}");
    }
    for e in &file.entries {
        // The name in a column of 14, and at least one space after a longer one.
        let _ = write!(s, "{:<13} {:<5}", e.name, e.tag.as_str());
        if let Some(a) = e.arm {
            let _ = write!(s, "Arm: {a} ");
        }
        if let Some(a) = e.axes {
            let _ = write!(s, "Ax: {a} ");
        }
        let _ = write!(s, "{}", e.attrs.join(" "));
        let pos = |s: &mut String, p: &PosValue, aux: &[f64]| {
            let v = p.xyzaer;
            let _ = write!(
                s,
                "  X:{} Y:{} Z:{} A:{} E:{} R:{}",
                num(v[0]),
                num(v[1]),
                num(v[2]),
                num(v[3]),
                num(v[4]),
                num(v[5])
            );
            for (i, x) in aux.iter().enumerate() {
                let _ = write!(s, " {}: {}", i + 1, num(*x));
            }
            let _ = writeln!(s);
            let _ = writeln!(s, "  CNFG: {}", quote(&p.cnfg));
        };
        match &e.value {
            Value::Int(v) => {
                let _ = writeln!(s, " {v}");
            }
            Value::Real(v) => {
                let mut t = num(*v);
                if !t.contains(['.', 'e', 'E', 'i', 'N']) {
                    t.push_str(".0");
                }
                let _ = writeln!(s, " {t}");
            }
            Value::Bool(v) => {
                let _ = writeln!(s, " {}", if *v { "TRUE" } else { "FALSE" });
            }
            Value::Str(v) => {
                let _ = writeln!(s, " {}", quote(v));
            }
            Value::Uninit => {
                // `*******` marks the missing value: on its own line for a position, after the
                // attributes for a scalar.
                if matches!(e.tag, Tag::Pos | Tag::Jntp | Tag::Xtnd) {
                    let _ = writeln!(s);
                    let _ = writeln!(s, "  *******");
                } else {
                    let _ = writeln!(s, " *******");
                }
            }
            Value::Pos(p) => {
                let _ = writeln!(s);
                pos(&mut s, p, &[]);
            }
            Value::Xtnd(p, aux) => {
                let _ = writeln!(s);
                pos(&mut s, p, aux);
            }
            Value::Jnt(v) => {
                let _ = writeln!(s);
                let items: Vec<String> = v
                    .iter()
                    .enumerate()
                    .map(|(i, x)| format!("{}: {}", i + 1, num(*x)))
                    .collect();
                let _ = writeln!(s, "  {}", items.join(" "));
            }
        }
    }
    s
}

/// An entry matched to a program variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Binding {
    /// Index into [`Program::vars`].
    pub var: usize,
    /// The value (a STRING already cut to the declared length).
    pub value: Value,
}

/// Matches the entries to the program's variables: L1 (warning) for an entry no VAR declares,
/// L2 for a tag that is not the declared type, L4 for more joint values than the arm has axes
/// (`arm_axes[k]` = axes of arm k+1). Entries with an error are left out of the result.
#[must_use]
pub fn bind(
    file: &VarFile,
    program: &Program,
    arm_axes: &[usize],
) -> (Vec<Binding>, Vec<Diagnostic>) {
    let mut out: Vec<Binding> = Vec::new();
    let mut diags = Vec::new();
    let default_arm = program
        .attrs
        .iter()
        .find_map(|(a, _)| match a {
            crate::ast::Attr::ProgArm(n) => u32::try_from(*n).ok(),
            _ => None,
        })
        .unwrap_or(1);
    for e in &file.entries {
        let sp = Span {
            line: e.line,
            col: 1,
            start: 0,
            end: e.name.len(),
        };
        let key = e.name.to_ascii_uppercase();
        let Some(vi) = program.vars.iter().position(|v| v.name.key == key) else {
            diags.push(Diagnostic::warning(
                "L1",
                sp,
                format!(
                    "'{}' is not a variable of program '{}' (entry ignored)",
                    e.name, program.name.text
                ),
            ));
            continue;
        };
        if out.iter().any(|b| b.var == vi) {
            diags.push(Diagnostic::error(
                "L3",
                sp,
                format!("'{}' has two entries", e.name),
            ));
            continue;
        }
        let decl = &program.vars[vi];
        if !e.tag.matches(&decl.resolved) {
            diags.push(Diagnostic::error(
                "L2",
                sp,
                format!(
                    "'{}' is declared {} in the program, but the entry is {} ({})",
                    e.name,
                    decl.resolved,
                    e.tag.type_name(),
                    e.tag.as_str()
                ),
            ));
            continue;
        }
        let declared_arm = match decl.resolved {
            Type::JointPos(a) | Type::XtndPos(a) => a,
            _ => None,
        };
        let arm = e.arm.or(declared_arm).unwrap_or(default_arm);
        if let (Some(d), Some(a)) = (declared_arm, e.arm) {
            if d != a {
                diags.push(Diagnostic::error(
                    "L2",
                    sp,
                    format!(
                        "'{}' is declared FOR ARM[{d}], but the entry is for arm {a}",
                        e.name
                    ),
                ));
                continue;
            }
        }
        if matches!(e.tag, Tag::Jntp | Tag::Xtnd) {
            let count = match &e.value {
                Value::Jnt(v) => v.len(),
                _ => e.axes.unwrap_or(0) as usize,
            };
            let count = if e.tag == Tag::Xtnd {
                e.axes.unwrap_or(0) as usize
            } else {
                count
            };
            match (arm as usize).checked_sub(1).and_then(|i| arm_axes.get(i)) {
                None => {
                    diags.push(Diagnostic::error(
                        "L4",
                        sp,
                        format!(
                            "'{}' is for arm {arm}, but the cell has {} arm(s)",
                            e.name,
                            arm_axes.len()
                        ),
                    ));
                    continue;
                }
                Some(&n) if e.tag == Tag::Jntp && count > n => {
                    diags.push(Diagnostic::error(
                        "L4",
                        sp,
                        format!(
                            "'{}' has {count} joint values, but arm {arm} has {n} axes",
                            e.name
                        ),
                    ));
                    continue;
                }
                _ => {}
            }
        }
        let value = match (&e.value, &decl.resolved) {
            (Value::Str(s), Type::String(n)) => Value::Str(s.chars().take(*n as usize).collect()),
            (v, _) => v.clone(),
        };
        out.push(Binding { var: vi, value });
    }
    (out, diags)
}
