//! Condition handlers (spec §5, opt): `CONDITION[n] [NODISABLE]: WHEN … DO … ENDCONDITION`,
//! `ENABLE|DISABLE CONDITION[n]` and `WITH CONDITION[n]` on a move.
//!
//! A handler exists once its CONDITION statement has run, and is inactive until enabled or
//! attached to a move. An enabled handler's `WHEN expr` parts are evaluated before every
//! statement and at every 10 ms scan while the clock advances (in a DELAY, WAIT FOR, a motion
//! statement or a hand action); when one holds, its actions run at that time and the handler
//! disables itself (not with NODISABLE). Attached to a move, its `WHEN AT START` actions run at
//! the move's start and its `WHEN AT END` actions at its end (as planned when the move was
//! queued), and its expressions are watched from the statement to the move's end.

use super::value::Value;
use super::{rt, Interp, R};
use crate::ast::{Expr, Trigger, When};
use crate::diag::Span;

/// A handler, defined.
pub(crate) struct Handler<'p> {
    whens: &'p [When],
    nodisable: bool,
    enabled: bool,
    has_expr: bool,
}

/// Something scheduled at a time.
#[derive(Debug, Clone)]
pub(crate) enum Pending {
    /// An output port changes (PULSE's end, a hand's output).
    Output { id: u16, index: i64, value: Value },
    /// An attached handler's AT START (or AT END) actions run.
    Fire { number: i64, at_end: bool },
    /// An attached handler stops watching (its move has ended).
    Detach { number: i64 },
}

impl<'p> Interp<'p, '_> {
    /// Runs a CONDITION statement: (re)defines handler `number`.
    pub(crate) fn define_handler(
        &mut self,
        number: &Expr,
        nodisable: bool,
        whens: &'p [When],
    ) -> R<()> {
        let n = self.eval_int(number)?;
        let was = self.handlers.get(&n).is_some_and(|h| h.enabled);
        self.set_enabled(n, false);
        let has_expr = whens.iter().any(|w| matches!(w.trigger, Trigger::Expr(_)));
        self.handlers.insert(
            n,
            Handler {
                whens,
                nodisable,
                enabled: false,
                has_expr,
            },
        );
        if was {
            self.set_enabled(n, true);
        }
        Ok(())
    }

    /// The handler number of `ENABLE/DISABLE/WITH CONDITION[n]`, which must be defined.
    pub(crate) fn handler_number(&mut self, number: &Expr) -> R<i64> {
        let n = self.eval_int(number)?;
        if self.handlers.contains_key(&n) {
            Ok(n)
        } else {
            Err(rt(
                "R1",
                number.span,
                format!("CONDITION[{n}] is not defined yet: its CONDITION statement has not run"),
            ))
        }
    }

    /// Enables or disables handler `n` (if it exists).
    pub(crate) fn set_enabled(&mut self, n: i64, on: bool) {
        if let Some(h) = self.handlers.get_mut(&n) {
            if h.enabled != on {
                h.enabled = on;
                if h.has_expr {
                    if on {
                        self.watch += 1;
                    } else {
                        self.watch -= 1;
                    }
                }
            }
        }
    }

    /// Attaches handler `n` to a move from `start` to `end`.
    pub(crate) fn attach(&mut self, n: i64, start: f64, end: f64) {
        self.set_enabled(n, true);
        let line = self.line;
        self.pending.push((
            start,
            Pending::Fire {
                number: n,
                at_end: false,
            },
            line,
        ));
        self.pending.push((
            end,
            Pending::Fire {
                number: n,
                at_end: true,
            },
            line,
        ));
        self.pending
            .push((end, Pending::Detach { number: n }, line));
    }

    /// Runs the actions of the WHENs that match, as a handler (no handler fires inside).
    fn run_actions(&mut self, whens: &'p [When], pick: impl Fn(&Trigger) -> bool) -> R<bool> {
        let mut fired = false;
        for w in whens {
            if pick(&w.trigger) {
                fired = true;
                let saved = (self.in_handler, self.line, self.span);
                self.in_handler = true;
                let r = self.block(&w.body);
                (self.in_handler, self.line, self.span) = saved;
                r?;
            }
        }
        Ok(fired)
    }

    /// An attached handler's AT START or AT END.
    pub(crate) fn fire_attached(&mut self, n: i64, at_end: bool) -> R<()> {
        let Some(h) = self.handlers.get(&n) else {
            return Ok(());
        };
        let whens = h.whens;
        self.run_actions(whens, |t| {
            matches!(
                (t, at_end),
                (Trigger::AtStart, false) | (Trigger::AtEnd, true)
            )
        })?;
        Ok(())
    }

    /// Evaluates every enabled handler's `WHEN expr` and runs the actions of those that hold.
    pub(crate) fn check_handlers(&mut self) -> R<()> {
        let mut ids: Vec<i64> = self
            .handlers
            .iter()
            .filter(|(_, h)| h.enabled && h.has_expr)
            .map(|(n, _)| *n)
            .collect();
        ids.sort_unstable();
        for n in ids {
            let Some(h) = self.handlers.get(&n) else {
                continue;
            };
            if !h.enabled {
                continue;
            }
            let (whens, nodisable) = (h.whens, h.nodisable);
            let saved = self.in_handler;
            self.in_handler = true;
            let mut hold = Vec::new();
            for (k, w) in whens.iter().enumerate() {
                if let Trigger::Expr(e) = &w.trigger {
                    match self.eval_bool(e) {
                        Ok(true) => hold.push(k),
                        Ok(false) => {}
                        Err(err) => {
                            self.in_handler = saved;
                            return Err(err);
                        }
                    }
                }
            }
            self.in_handler = saved;
            if hold.is_empty() {
                continue;
            }
            if !nodisable {
                self.set_enabled(n, false);
            }
            for k in hold {
                self.run_actions(&whens[k..=k], |_| true)?;
            }
        }
        Ok(())
    }

    /// R9 for a handler statement inside a handler's actions (the checker forbids it).
    pub(crate) fn no_handler_here(span: Span) -> Box<crate::diag::Diagnostic> {
        rt(
            "R9",
            span,
            "a condition handler cannot be defined inside a handler's actions",
        )
    }
}
