//! The interpreter: walks a checked [`Program`] on simulated time, asks an [`Arm`] to move and
//! collects the timeline of what happened (spec §5–§10).
//!
//! Every name is already resolved by the checker, so a variable is a slot (a program variable
//! by index, a local or parameter by the slot of the current call frame) and no name is looked
//! up while the program runs. Values are in the language's units (mm, degrees); motion
//! statements are converted to SI at the [`Arm`] boundary ([`motion`]).
//!
//! Time: the interpreter's clock `now` [s] advances only in DELAY, WAIT FOR, hand actions and
//! when a motion statement waits for its move (`Queued::resume_at`); everything else takes no
//! simulated time.

mod builtins;
mod call;
mod clock;
mod eval;
mod exec;
mod handlers;
mod motion;
mod sysvars;
pub mod value;

use crate::arm::Arm;
use crate::ast::{Program, Stmt};
use crate::diag::{Diagnostic, Span};
use crate::run::{Event, EventKind, RunOptions, RunResult};
use call::Frame;
use std::collections::HashMap;
use value::Value;

/// A runtime error (boxed: the `Ok` path stays small).
pub(crate) type Rt = Box<Diagnostic>;
/// A result of the interpreter.
pub(crate) type R<T> = Result<T, Rt>;

/// A runtime error with `code` at `span`.
pub(crate) fn rt(code: &'static str, span: Span, msg: impl Into<String>) -> Rt {
    Box::new(Diagnostic::error(code, span, msg))
}

/// How a statement list ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Flow {
    /// Go on with the next statement.
    Next,
    /// BREAK out of the innermost loop.
    Break,
    /// CONTINUE with the innermost loop's next iteration.
    Continue,
    /// RETURN from the routine (or the main program).
    Return,
    /// EXIT CYCLE: the next iteration of the CYCLE.
    ExitCycle,
}

/// A move queued on the arm: its timeline event and the arm's index.
struct QueuedMove {
    event: usize,
    index: usize,
}

/// The interpreter's state.
pub(crate) struct Interp<'p, 'a> {
    prog: &'p Program,
    arm: &'a mut dyn Arm,
    opts: &'a RunOptions,
    /// Program variables.
    globals: Vec<Value>,
    /// Whether a program variable got its value from the variable file (for R1's message).
    var_file: String,
    /// User constants, evaluated once.
    consts: Vec<Value>,
    /// Routine call frames (the innermost last).
    frames: Vec<Frame>,
    /// Non-indexed predefined variables, by [`crate::tables::SysVarId`].
    sys: Vec<Value>,
    /// Port values: (predefined variable, index) → value.
    ports: HashMap<(u16, i64), Value>,
    /// `$TIMER[i]`: (time set [s], value set [ms]).
    timers: HashMap<i64, (f64, i64)>,
    /// Scheduled changes (PULSE ends, hand outputs, attached condition handlers): time, what,
    /// the line of the statement that scheduled it.
    pending: Vec<(f64, handlers::Pending, u32)>,
    /// Condition handlers by number, once their CONDITION statement has run.
    handlers: HashMap<i64, handlers::Handler<'p>>,
    /// How many enabled handlers have a `WHEN expr` to watch.
    watch: usize,
    /// Whether a handler's actions are running (no handler fires inside another).
    in_handler: bool,
    /// The next scenario event to apply.
    next_input: usize,
    /// The clock [s].
    now: f64,
    /// The line of the statement running.
    line: u32,
    /// The place of the statement running (for the run's limits, R8).
    span: Span,
    /// Statements executed.
    steps: u64,
    /// Set when an expression reads the time ($TIMER, CLOCK, ARM_POS, ARM_JNTP).
    read_time: bool,
    /// The timeline so far (sorted at the end).
    events: Vec<Event>,
    /// LUN_CRT text.
    output: String,
    /// Moves queued.
    moves: Vec<QueuedMove>,
    /// Start of each cycle [s].
    cycle_starts: Vec<f64>,
    /// The value of the function returning.
    ret: Option<Value>,
    /// RANDOM's state.
    rng: u64,
    /// Each built-in's kind, by [`crate::tables::BuiltinId`].
    builtin_kinds: Vec<builtins::Bi>,
}

/// Runs a checked program (one without errors) on `arm`.
///
/// The run stops at the first runtime error (spec §12 R-codes); everything computed up to it is
/// in the result, with [`RunResult::error`] set. The arm's plan is finished in either case.
pub fn run(program: &Program, arm: &mut dyn Arm, options: &RunOptions) -> RunResult {
    let mut it = Interp::new(program, arm, options);
    let outcome = it.main();
    it.finish(outcome)
}

impl<'p, 'a> Interp<'p, 'a> {
    fn new(prog: &'p Program, arm: &'a mut dyn Arm, opts: &'a RunOptions) -> Self {
        let mut globals: Vec<Value> = prog
            .vars
            .iter()
            .map(|v| Value::initial(&v.resolved, prog))
            .collect();
        for b in &opts.vars {
            if let Some(slot) = globals.get_mut(b.var) {
                *slot = Value::from_lsv(&b.value);
            }
        }
        let var_file = if opts.var_file.is_empty() {
            format!("{}.lsv", prog.name.text)
        } else {
            opts.var_file.clone()
        };
        let mut it = Interp {
            prog,
            arm,
            opts,
            globals,
            var_file,
            consts: Vec::new(),
            frames: Vec::new(),
            sys: Vec::new(),
            ports: HashMap::new(),
            timers: HashMap::new(),
            pending: Vec::new(),
            handlers: HashMap::new(),
            watch: 0,
            in_handler: false,
            next_input: 0,
            now: 0.0,
            line: prog.name.span.line,
            span: prog.name.span,
            steps: 0,
            read_time: false,
            events: Vec::new(),
            output: String::new(),
            moves: Vec::new(),
            cycle_starts: Vec::new(),
            ret: None,
            rng: opts.seed,
            builtin_kinds: crate::tables::BUILTINS
                .iter()
                .map(|b| builtins::Bi::of(b.name))
                .collect(),
        };
        it.sys = it.initial_sysvars();
        it
    }

    fn main(&mut self) -> R<()> {
        for c in &self.prog.consts {
            let v = self.eval(&c.value)?;
            self.consts.push(v);
        }
        self.advance_to(0.0)?;
        let body: &'p [Stmt] = &self.prog.body;
        match self.prog.cycle_start {
            None => {
                self.cycle_starts.push(0.0);
                self.block(body)?;
            }
            Some(k) => {
                let (init, cycle) = body.split_at(k.min(body.len()));
                if self.block(init)? != Flow::Return {
                    for n in 1..=self.opts.cycles {
                        self.cycle_starts.push(self.now);
                        self.set_cycle(i64::from(n));
                        if self.block(cycle)? == Flow::Return {
                            break;
                        }
                    }
                }
            }
        }
        self.line = self
            .prog
            .end_name
            .as_ref()
            .map_or(self.line, |e| e.span.line);
        let end_span = self
            .prog
            .end_name
            .as_ref()
            .map_or(self.prog.name.span, |e| e.span);
        let t = self
            .arm
            .idle_at(self.now)
            .map_err(|f| rt(f.code, end_span, f.message))?;
        // Scheduled outputs (PULSE ends, hand outputs) still happen after the last statement.
        let last = self.pending.iter().map(|p| p.0).fold(t, f64::max);
        self.advance_to(last.max(self.now))?;
        Ok(())
    }

    fn finish(mut self, outcome: R<()>) -> RunResult {
        let mut error = outcome.err().map(|b| *b);
        let mut motion = None;
        match self.arm.finish() {
            Ok(rec) => {
                for m in &self.moves {
                    if let Some(span) = rec.moves.get(m.index) {
                        let e = &mut self.events[m.event];
                        e.time = span.start;
                        if let EventKind::Move { start, end, .. } = &mut e.kind {
                            *start = span.start;
                            *end = span.end;
                        }
                    }
                }
                motion = rec.motion;
            }
            Err(f) => {
                if error.is_none() {
                    error = Some(Diagnostic::error(f.code, self.span, f.message));
                }
            }
        }
        let mut end_time = self.now;
        for e in &self.events {
            if let EventKind::Move { end, .. } = e.kind {
                end_time = end_time.max(end);
            }
        }
        self.events.sort_by(|a, b| a.time.total_cmp(&b.time));
        if self.cycle_starts.is_empty() {
            self.cycle_starts.push(0.0);
        }
        RunResult {
            robot: self.arm.name().to_string(),
            motion,
            timeline: self.events,
            output: self.output,
            moves: self.moves.len(),
            cycle_starts: self.cycle_starts,
            end_time,
            error,
        }
    }

    /// Records an event at the current time on the current line.
    fn event(&mut self, kind: EventKind) {
        self.events.push(Event {
            time: self.now,
            line: self.line,
            kind,
        });
    }
}
