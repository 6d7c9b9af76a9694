//! The simulated I/O of a run: a scenario of input changes, read from TOML.
//!
//! ```toml
//! [[event]]
//! time = 1.5          # seconds from program start
//! port = "$DIN[1]"    # as written in PDL2
//! value = true        # true/false for a digital port, a number for $AIN/$GI
//! ```
//!
//! Only input ports can be driven (`$DIN $IN $FDIN $SDI` digital, `$AIN $GI` INTEGER); outputs
//! are the program's. Errors are [`Diagnostic`]s with code `S1`, at the line and column of the
//! bad key or value, naming it and what is allowed.

use crate::diag::{Diagnostic, Span};
use crate::run::IoValue;
use crate::tables::{self, SvType, SysVarId};
use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// One input change.
#[derive(Debug, Clone, PartialEq)]
pub struct IoEvent {
    /// When [s from program start].
    pub time: f64,
    /// The port's predefined variable (`$DIN`, …).
    pub port: SysVarId,
    /// The port's index (≥ 1).
    pub index: i64,
    /// The new value (a number only for the INTEGER ports `$AIN`, `$GI`, and then integral).
    pub value: IoValue,
    /// The line of the `[[event]]` table in the scenario file (1-based).
    pub line: u32,
}

impl IoEvent {
    /// The port as written in PDL2: `$DIN[1]`.
    #[must_use]
    pub fn port_name(&self) -> String {
        format!("{}[{}]", self.port.info().name, self.index)
    }
}

/// The input changes of a run, in time order (ties in file order).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Scenario {
    /// The events.
    pub events: Vec<IoEvent>,
}

/// The diagnostic code of every scenario error.
pub const CODE: &str = "S1";

/// The input ports a scenario may drive.
const INPUTS: &[&str] = &["$DIN", "$IN", "$FDIN", "$SDI", "$AIN", "$GI"];

struct Lines {
    starts: Vec<usize>,
}

impl Lines {
    fn new(src: &str) -> Self {
        let mut starts = vec![0];
        starts.extend(src.match_indices('\n').map(|(i, _)| i + 1));
        Self { starts }
    }
    fn span(&self, src: &str, range: std::ops::Range<usize>) -> Span {
        let start = range.start.min(src.len());
        let line = self.starts.partition_point(|&s| s <= start);
        let ls = self.starts[line - 1];
        let col = src.get(ls..start).map_or(1, |s| s.chars().count() + 1);
        Span {
            line: line as u32,
            col: col as u32,
            start,
            end: range.end.max(start),
        }
    }
}

/// Parses `port` text such as `$DIN[1]` into the port and its index.
///
/// # Errors
/// A message saying what is allowed.
pub fn parse_port(text: &str) -> Result<(SysVarId, i64), String> {
    let t = text.trim();
    let allowed = "an input port such as \"$DIN[1]\" ($DIN, $IN, $FDIN, $SDI, $AIN, $GI)";
    let Some(open) = t.find('[') else {
        return Err(format!("port \"{text}\" has no index: {allowed}"));
    };
    let Some(inner) = t[open + 1..].strip_suffix(']') else {
        return Err(format!("port \"{text}\" must end in ']': {allowed}"));
    };
    let name = t[..open].trim().to_ascii_uppercase();
    let id = match tables::sysvar(&name) {
        Some(id) if INPUTS.contains(&name.as_str()) => id,
        Some(id) if id.info().indexed => {
            return Err(format!(
                "port \"{text}\" is an output or not a port; a scenario drives {allowed}"
            ))
        }
        _ => return Err(format!("port \"{text}\" is not {allowed}")),
    };
    let index: i64 = inner
        .trim()
        .parse()
        .map_err(|_| format!("port \"{text}\": the index '{inner}' is not an integer ≥ 1"))?;
    if index < 1 {
        return Err(format!(
            "port \"{text}\": the index {index} is out of range (ports start at 1)"
        ));
    }
    Ok((id, index))
}

fn kind_name(v: &DeValue<'_>) -> &'static str {
    match v {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a date",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

fn int_of(i: &toml::de::DeInteger<'_>) -> Option<i64> {
    let digits: String = i.as_str().chars().filter(|c| *c != '_').collect();
    i64::from_str_radix(&digits, i.radix()).ok()
}

fn float_of(f: &toml::de::DeFloat<'_>) -> Option<f64> {
    let digits: String = f.as_str().chars().filter(|c| *c != '_').collect();
    digits.parse().ok()
}

fn number_of(v: &DeValue<'_>) -> Option<f64> {
    match v {
        DeValue::Integer(i) => int_of(i).map(|n| n as f64),
        DeValue::Float(f) => float_of(f),
        _ => None,
    }
}

impl Scenario {
    /// Parses a scenario file. Every error is reported (code `S1`), each at its key or value.
    ///
    /// # Errors
    /// The diagnostics, in file order, when any event is malformed.
    pub fn parse(src: &str) -> Result<Scenario, Vec<Diagnostic>> {
        let lines = Lines::new(src);
        let err = |range: std::ops::Range<usize>, msg: String| {
            Diagnostic::error(CODE, lines.span(src, range), msg)
        };
        let root = match DeTable::parse(src) {
            Ok(t) => t,
            Err(e) => {
                let range = e.span().unwrap_or(0..0);
                return Err(vec![err(
                    range,
                    format!("not valid TOML: {}", e.message().trim()),
                )]);
            }
        };
        let mut diags = Vec::new();
        let mut events = Vec::new();
        for (key, value) in root.get_ref() {
            if key.get_ref().as_ref() != "event" {
                diags.push(err(
                    key.span(),
                    format!(
                        "unknown key '{}': a scenario has only [[event]] tables",
                        key.get_ref()
                    ),
                ));
                continue;
            }
            let DeValue::Array(items) = value.get_ref() else {
                diags.push(err(
                    value.span(),
                    format!(
                        "'event' is {}: write each event as an [[event]] table",
                        kind_name(value.get_ref())
                    ),
                ));
                continue;
            };
            for item in items {
                match item.get_ref() {
                    DeValue::Table(t) => {
                        if let Some(e) = event(t, item, &err, &mut diags, &lines, src) {
                            events.push(e);
                        }
                    }
                    other => diags.push(err(
                        item.span(),
                        format!(
                            "an event is {}: it must be a table with time, port and value",
                            kind_name(other)
                        ),
                    )),
                }
            }
        }
        if !diags.is_empty() {
            diags.sort_by_key(|d| (d.span.line, d.span.col));
            return Err(diags);
        }
        events.sort_by(|a: &IoEvent, b: &IoEvent| a.time.total_cmp(&b.time));
        Ok(Scenario { events })
    }
}

fn event(
    t: &DeTable<'_>,
    whole: &Spanned<DeValue<'_>>,
    err: &dyn Fn(std::ops::Range<usize>, String) -> Diagnostic,
    diags: &mut Vec<Diagnostic>,
    lines: &Lines,
    src: &str,
) -> Option<IoEvent> {
    let before = diags.len();
    let mut time = None;
    let mut port = None;
    let mut value: Option<&Spanned<DeValue<'_>>> = None;
    for (k, v) in t {
        match k.get_ref().as_ref() {
            "time" => match number_of(v.get_ref()) {
                Some(x) if x.is_finite() && x >= 0.0 => time = Some(x),
                Some(x) => diags.push(err(
                    v.span(),
                    format!("time = {x}: a time is a finite number of seconds ≥ 0"),
                )),
                None => diags.push(err(
                    v.span(),
                    format!(
                        "time is {}: it must be a number of seconds ≥ 0",
                        kind_name(v.get_ref())
                    ),
                )),
            },
            "port" => match v.get_ref() {
                DeValue::String(s) => match parse_port(s) {
                    Ok(p) => port = Some(p),
                    Err(m) => diags.push(err(v.span(), m)),
                },
                other => diags.push(err(
                    v.span(),
                    format!(
                        "port is {}: it must be a string such as \"$DIN[1]\"",
                        kind_name(other)
                    ),
                )),
            },
            "value" => value = Some(v),
            other => diags.push(err(
                k.span(),
                format!("unknown key '{other}' in an event: the keys are time, port and value"),
            )),
        }
    }
    let head = whole.span();
    for (name, missing) in [
        (
            "time",
            time.is_none() && !t.iter().any(|(k, _)| k.get_ref() == "time"),
        ),
        (
            "port",
            port.is_none() && !t.iter().any(|(k, _)| k.get_ref() == "port"),
        ),
        ("value", value.is_none()),
    ] {
        if missing {
            diags.push(Diagnostic::error(
                CODE,
                lines.span(src, head.clone()),
                format!("the event has no '{name}' (an event has time, port and value)"),
            ));
        }
    }
    let (Some(time), Some((id, index)), Some(v)) = (time, port, value) else {
        return None;
    };
    let digital = id.info().ty == SvType::Bool;
    let name = format!("{}[{index}]", id.info().name);
    let val = match (digital, v.get_ref()) {
        (true, DeValue::Boolean(b)) => IoValue::Bool(*b),
        (true, other) => {
            diags.push(err(
                v.span(),
                format!(
                    "value for {name} is {}: a digital port takes true or false",
                    kind_name(other)
                ),
            ));
            return None;
        }
        (false, DeValue::Integer(i)) => {
            match int_of(i) {
                Some(n) if i32::try_from(n).is_ok() => IoValue::Number(n as f64),
                _ => {
                    diags.push(err(
                    v.span(),
                    format!("value {i} for {name} is outside the INTEGER range -2147483648..2147483647"),
                ));
                    return None;
                }
            }
        }
        (false, other) => {
            let shown = number_of(other).map_or_else(
                || kind_name(other).to_string(),
                |x| format!("{x} (not an integer)"),
            );
            diags.push(err(
                v.span(),
                format!("value for {name} is {shown}: {name} is an INTEGER port"),
            ));
            return None;
        }
    };
    if diags.len() > before {
        return None;
    }
    Some(IoEvent {
        time,
        port: id,
        index,
        value: val,
        line: lines.span(src, head).line,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn events_parse_and_sort() {
        let s = Scenario::parse(
            "[[event]]\ntime = 2\nport = \"$DIN[2]\"\nvalue = false\n\n[[event]]\ntime = 0.5\nport = \"$ain[3]\"\nvalue = 42\n",
        )
        .unwrap();
        assert_eq!(s.events.len(), 2);
        assert_eq!(s.events[0].time, 0.5);
        assert_eq!(s.events[0].port_name(), "$AIN[3]");
        assert_eq!(s.events[0].value, IoValue::Number(42.0));
        assert_eq!(s.events[1].port_name(), "$DIN[2]");
        assert_eq!(s.events[1].value, IoValue::Bool(false));
    }

    #[test]
    fn bad_fields_name_themselves() {
        let e = Scenario::parse("[[event]]\ntime = 1\nport = \"$DOUT[1]\"\nvalue = true\n")
            .unwrap_err();
        assert_eq!((e[0].span.line, e[0].span.col), (3, 8));
        assert!(e[0].message.contains("output"), "{}", e[0].message);
        let e =
            Scenario::parse("[[event]]\ntime = -1\nport = \"$DIN[0]\"\nvalue = 3\n").unwrap_err();
        assert_eq!(e.len(), 2);
        assert_eq!((e[0].span.line, e[0].span.col), (2, 8));
        assert_eq!((e[1].span.line, e[1].span.col), (3, 8));
        assert!(e[1].message.contains("index 0"), "{}", e[1].message);
    }
}
