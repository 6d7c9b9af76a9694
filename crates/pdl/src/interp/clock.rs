//! Simulated time and I/O: the clock, the scenario's inputs, scheduled outputs, WAIT FOR and
//! DELAY.

use super::handlers::Pending;
use super::sysvars::{from_io, io_value};
use super::{rt, Interp, R};
use crate::ast::Expr;
use crate::diag::Span;
use crate::run::EventKind;

/// The WAIT FOR scan period [s] (spec §5: each 10 ms).
pub(crate) const SCAN: f64 = 0.01;

impl Interp<'_, '_> {
    /// The time of the next input change or scheduled output after the clock, if any.
    fn next_change(&self) -> Option<f64> {
        let input = self.opts.io.events.get(self.next_input).map(|e| e.time);
        let pending = self.pending.iter().map(|p| p.0).min_by(f64::total_cmp);
        match (input, pending) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// Moves the clock to `t` (never back), applying every input change and scheduled change
    /// up to it in time order, each an event on the current line. While a condition handler
    /// watches an expression, the clock stops at every 10 ms scan to evaluate it.
    pub(crate) fn advance_to(&mut self, t: f64) -> R<()> {
        let t = t.max(self.now);
        if t > self.opts.max_time {
            let span = self.span;
            return Err(rt(
                "R8",
                span,
                format!(
                    "the run passed its time limit of {} s of simulated time",
                    self.opts.max_time
                ),
            ));
        }
        while self.watch > 0 && !self.in_handler {
            // The next instant of the 10 ms grid (from time 0) after the clock.
            let next = ((self.now / SCAN + 1e-9).floor() + 1.0) * SCAN;
            if next >= t {
                break;
            }
            self.advance_plain(next)?;
            self.check_handlers()?;
        }
        self.advance_plain(t)?;
        if self.watch > 0 && !self.in_handler {
            self.check_handlers()?;
        }
        Ok(())
    }

    fn advance_plain(&mut self, t: f64) -> R<()> {
        loop {
            let input = self
                .opts
                .io
                .events
                .get(self.next_input)
                .filter(|e| e.time <= t)
                .map(|e| e.time);
            let pend = self
                .pending
                .iter()
                .enumerate()
                .filter(|(_, p)| p.0 <= t)
                .min_by(|a, b| a.1 .0.total_cmp(&b.1 .0))
                .map(|(i, p)| (i, p.0));
            match (input, pend) {
                (Some(ti), p) if p.is_none_or(|(_, tp)| ti <= tp) => {
                    let e = &self.opts.io.events[self.next_input];
                    self.next_input += 1;
                    self.now = self.now.max(ti);
                    let port = e.port_name();
                    self.ports.insert((e.port.0, e.index), from_io(e.value));
                    let value = e.value;
                    self.event(EventKind::Input { port, value });
                }
                (_, Some((i, tp))) => {
                    let (_, what, line) = self.pending.remove(i);
                    self.now = self.now.max(tp);
                    let saved = self.line;
                    self.line = line;
                    let r = self.apply(what);
                    self.line = saved;
                    r?;
                }
                _ => break,
            }
        }
        self.now = t;
        Ok(())
    }

    fn apply(&mut self, what: Pending) -> R<()> {
        match what {
            Pending::Output { id, index, value } => {
                let port = format!("{}[{index}]", crate::tables::SysVarId(id).info().name);
                let v = io_value(&value);
                self.ports.insert((id, index), value);
                self.event(EventKind::Output { port, value: v });
                Ok(())
            }
            Pending::Fire { number, at_end } => self.fire_attached(number, at_end),
            Pending::Detach { number } => {
                self.set_enabled(number, false);
                Ok(())
            }
        }
    }

    /// `WAIT FOR cond`: the condition is evaluated now and then every [`SCAN`] seconds of
    /// simulated time; a condition that reads no clock can only change with an input, so the
    /// scans between two changes are skipped (same result, same scan instants).
    pub(crate) fn wait_for(&mut self, cond: &Expr, span: Span) -> R<()> {
        let start = self.now;
        let mut k: u64 = 0;
        loop {
            self.read_time = false;
            if self.eval_bool(cond)? {
                break;
            }
            // A handler watching an expression may change what the condition reads at any scan.
            let timed = self.read_time || self.watch > 0;
            let target = if timed {
                k + 1
            } else {
                match self.next_change() {
                    Some(tc) => {
                        let mut n = ((tc - start) / SCAN).ceil().max(0.0) as u64;
                        while start + n as f64 * SCAN < tc {
                            n += 1;
                        }
                        n.max(k + 1)
                    }
                    None => {
                        return Err(rt(
                            "R5",
                            span,
                            format!(
                                "WAIT FOR can never end: its condition is false at {} s and the I/O scenario changes no input after that",
                                fmt_time(self.now)
                            ),
                        ));
                    }
                }
            };
            k = target;
            self.tick()?;
            self.advance_to(start + k as f64 * SCAN)?;
        }
        self.event_at(
            start,
            EventKind::Wait {
                start,
                end: self.now,
            },
        );
        Ok(())
    }

    /// `DELAY ms`.
    pub(crate) fn delay(&mut self, ms: i64, span: Span) -> R<()> {
        if ms < 0 {
            return Err(rt(
                "R3",
                span,
                format!("DELAY {ms}: a delay is a number of milliseconds ≥ 0"),
            ));
        }
        let start = self.now;
        self.advance_to(start + ms as f64 / 1000.0)?;
        self.event_at(
            start,
            EventKind::Wait {
                start,
                end: self.now,
            },
        );
        Ok(())
    }

    /// Schedules an output change at `t`.
    pub(crate) fn schedule(&mut self, t: f64, id: u16, index: i64, value: super::value::Value) {
        self.pending
            .push((t, Pending::Output { id, index, value }, self.line));
    }

    /// Records an event at time `t` on the current line.
    pub(crate) fn event_at(&mut self, t: f64, kind: EventKind) {
        self.events.push(crate::run::Event {
            time: t,
            line: self.line,
            kind,
        });
    }
}

/// A time for messages: at most 6 decimals, no trailing zeros.
pub(crate) fn fmt_time(t: f64) -> String {
    let s = format!("{t:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}
