//! What a run of a program gives: the events of its timeline, the text it wrote, the planned
//! trajectory and, when it stopped early, the runtime error. The interpreter fills a
//! [`RunResult`]; `soave run`, the Python API and the report read it.
//!
//! Every [`Event`] serialises to one object of `timeline.json`: `time` [s], `kind`, `line`
//! (1-based) and the fields of its kind.

use crate::diag::Diagnostic;
use crate::io::Scenario;
use crate::lsv::Binding;
use serde::Serialize;

/// How [`crate::run`] runs a program. `RunOptions::default()` runs once, without inputs or
/// taught values, with the limits below.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// How many times the `CYCLE` part of a `BEGIN CYCLE` program runs (default 1).
    pub cycles: u32,
    /// The simulated inputs.
    pub io: Scenario,
    /// The taught values (from the variable file, [`crate::lsv::bind`]).
    pub vars: Vec<Binding>,
    /// The variable file's name, for messages (R1: "no value in pezzo.lsv"); empty: the
    /// program's name with `.lsv`.
    pub var_file: String,
    /// Statements executed at most (a loop that never ends is runtime error R8).
    pub max_steps: u64,
    /// Simulated seconds at most (a WAIT FOR or DELAY past it is runtime error R8).
    pub max_time: f64,
    /// Routine calls nested at most (deeper is R7, stack overflow).
    pub max_depth: usize,
    /// The seed of RANDOM.
    pub seed: u64,
    /// How long a hand takes to open or close [s]; the statement waits for it.
    pub hand_time: f64,
    /// `hand_outputs[n - 1]`: the `$DOUT` that hand n drives (ON when closed), or none.
    pub hand_outputs: Vec<u32>,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            cycles: 1,
            io: Scenario::default(),
            vars: Vec::new(),
            var_file: String::new(),
            max_steps: 50_000_000,
            max_time: 86_400.0,
            max_depth: 200,
            seed: 1,
            hand_time: 0.2,
            hand_outputs: Vec::new(),
        }
    }
}

/// The value of a port: digital ports are booleans, analog ports numbers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum IoValue {
    /// `$DIN`, `$DOUT`, … : ON/OFF.
    Bool(bool),
    /// `$AIN`, `$AOUT`: a number.
    Number(f64),
}

/// A hand action.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum HandActionKind {
    /// `OPEN HAND n`.
    Open,
    /// `CLOSE HAND n`.
    Close,
    /// `RELAX HAND n`.
    Relax,
}

/// What happened, with the fields of its kind.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum EventKind {
    /// A move: its trajectory, when it starts and ends [s] and the destination variable's name.
    Move {
        /// Joint, linear or circular (`"type"` in the JSON).
        #[serde(rename = "type")]
        motion: crate::arm::MoveKind,
        /// Start [s].
        start: f64,
        /// End [s] (the end of its blend when it blends into the next move).
        end: f64,
        /// The destination variable (`riposo`), or `None` for an expression.
        target: Option<String>,
    },
    /// An output port set by the program.
    Output {
        /// As written in PDL2: `$DOUT[3]`.
        port: String,
        /// The value written.
        value: IoValue,
    },
    /// An input port changed by the I/O scenario (the line of the statement that was running
    /// or waiting then).
    Input {
        /// As written in PDL2: `$DIN[1]`.
        port: String,
        /// The new value.
        value: IoValue,
    },
    /// A hand opened or closed.
    Hand {
        /// The hand's number.
        hand: i64,
        /// What it did.
        action: HandActionKind,
    },
    /// A `WAIT FOR` or `DELAY` (or a MOVE blocked on a full queue): from `start` to `end` [s].
    Wait {
        /// Start [s].
        start: f64,
        /// End [s].
        end: f64,
    },
    /// Text written by `WRITE` (to LUN_CRT or LUN_TP).
    Write {
        /// The text, `NL` as a newline.
        text: String,
    },
}

/// One event of the timeline.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Event {
    /// When [s from program start].
    pub time: f64,
    /// The statement's line (1-based).
    pub line: u32,
    /// What happened.
    #[serde(flatten)]
    pub kind: EventKind,
}

/// The outcome of a run.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The robot's name.
    pub robot: String,
    /// The whole joint trajectory with its certificate (`None` when nothing moved).
    pub motion: Option<soave_motion::Motion>,
    /// Every event, in time order (ties in execution order).
    pub timeline: Vec<Event>,
    /// Everything written to LUN_CRT (standard output of `soave run`).
    pub output: String,
    /// The number of moves queued.
    pub moves: usize,
    /// When each cycle of a `BEGIN CYCLE` program started [s] (one entry for a program that
    /// runs once: 0).
    pub cycle_starts: Vec<f64>,
    /// When the program ended or stopped [s] (every motion finished).
    pub end_time: f64,
    /// The runtime error that stopped the run (spec §12 R-codes), with its statement's place;
    /// `None` for a run that completed. What was computed up to it is still here.
    pub error: Option<Diagnostic>,
}

impl RunResult {
    /// Whether the run completed without a runtime error.
    #[must_use]
    pub fn completed(&self) -> bool {
        self.error.is_none()
    }
    /// The runtime error as `soave run` prints it: `file:line:col: runtime error CODE: message`
    /// ([`crate::output::runtime_headline`]).
    #[must_use]
    pub fn error_line(&self, file: &str) -> Option<String> {
        self.error
            .as_ref()
            .map(|d| crate::output::runtime_headline(file, d))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn events_serialise_as_timeline_json_objects() {
        let e = Event {
            time: 1.5,
            line: 12,
            kind: EventKind::Move {
                motion: crate::arm::MoveKind::Linear,
                start: 1.5,
                end: 2.25,
                target: Some("riposo".into()),
            },
        };
        assert_eq!(
            serde_json::to_string(&e).unwrap(),
            r#"{"time":1.5,"line":12,"kind":"move","type":"linear","start":1.5,"end":2.25,"target":"riposo"}"#
        );
        let o = Event {
            time: 0.0,
            line: 3,
            kind: EventKind::Output {
                port: "$DOUT[3]".into(),
                value: IoValue::Bool(true),
            },
        };
        assert_eq!(
            serde_json::to_string(&o).unwrap(),
            r#"{"time":0.0,"line":3,"kind":"output","port":"$DOUT[3]","value":true}"#
        );
        let h = Event {
            time: 2.0,
            line: 4,
            kind: EventKind::Hand {
                hand: 1,
                action: HandActionKind::Open,
            },
        };
        assert_eq!(
            serde_json::to_string(&h).unwrap(),
            r#"{"time":2.0,"line":4,"kind":"hand","hand":1,"action":"open"}"#
        );
    }
}
