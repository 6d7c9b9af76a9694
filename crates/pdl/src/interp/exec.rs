//! Statements (spec §5): assignment, control flow, waits, WRITE, hands, PULSE, semaphores.

use super::value::Value;
use super::{rt, Flow, Interp, R};
use crate::ast::{HandAction, Stmt, StmtKind};
use crate::diag::Span;
use crate::run::{EventKind, HandActionKind};
use crate::tables::{self, PredefValue};

impl<'p> Interp<'p, '_> {
    /// Counts one step against the statement budget (R8).
    #[inline]
    pub(crate) fn tick(&mut self) -> R<()> {
        self.steps += 1;
        if self.steps > self.opts.max_steps {
            let span = self.span;
            return Err(rt(
                "R8",
                span,
                format!(
                    "the run executed its limit of {} statements (an endless loop?)",
                    self.opts.max_steps
                ),
            ));
        }
        Ok(())
    }

    /// Runs a statement list.
    pub(crate) fn block(&mut self, stmts: &'p [Stmt]) -> R<Flow> {
        for s in stmts {
            let f = self.stmt(s)?;
            if f != Flow::Next {
                return Ok(f);
            }
        }
        Ok(Flow::Next)
    }

    /// Runs a loop body: BREAK ends the loop (`None`), CONTINUE and the end go on.
    #[inline]
    fn body(&mut self, stmts: &'p [Stmt]) -> R<Option<Flow>> {
        match self.block(stmts)? {
            Flow::Break => Ok(None),
            Flow::Next | Flow::Continue => Ok(Some(Flow::Next)),
            f => Ok(Some(f)),
        }
    }

    fn stmt(&mut self, s: &'p Stmt) -> R<Flow> {
        if self.watch > 0 && !self.in_handler {
            self.check_handlers()?;
        }
        self.line = s.span.line;
        self.span = s.span;
        self.tick()?;
        match &s.kind {
            StmtKind::Assign { target, value } => {
                let v = self.eval(value)?;
                if let crate::ast::ExprKind::Name {
                    res: crate::ast::Res::Global(i),
                    ..
                } = target.kind
                {
                    self.globals[i].set(v.coerce(&target.ty));
                    return Ok(Flow::Next);
                }
                let t = self.target(target)?;
                self.write_target(t, v, target)?;
            }
            StmtKind::Call { args, res, callee } => match *res {
                crate::ast::Res::Routine(r) => {
                    self.call_routine(r, args, callee.span)?;
                }
                crate::ast::Res::Builtin(b) => {
                    self.call_builtin(b, args, callee.span)?;
                }
                _ => {
                    return Err(rt(
                        "R9",
                        callee.span,
                        format!("'{}' was not resolved by the checker", callee.text),
                    ))
                }
            },
            StmtKind::If { cond, then, els } => {
                if self.eval_bool(cond)? {
                    return self.block(then);
                } else if let Some(e) = els {
                    return self.block(e);
                }
            }
            StmtKind::While { cond, body } => {
                while self.eval_bool(cond)? {
                    match self.body(body)? {
                        None => break,
                        Some(Flow::Next) => self.tick()?,
                        Some(f) => return Ok(f),
                    }
                }
            }
            StmtKind::Repeat { body, cond } => loop {
                match self.body(body)? {
                    None => break,
                    Some(Flow::Next) => {}
                    Some(f) => return Ok(f),
                }
                if self.eval_bool(cond)? {
                    break;
                }
                self.tick()?;
            },
            StmtKind::For {
                var,
                from,
                to,
                down,
                body,
            } => {
                let a = self.eval_int(from)?;
                let b = self.eval_int(to)?;
                let place = self.place(var)?;
                let mut i = a;
                while if *down { i >= b } else { i <= b } {
                    match place.root {
                        super::eval::Root::Global(g) if place.steps.is_empty() => {
                            self.globals[g].set(Value::Int(i));
                        }
                        _ => self.store(&place, Value::Int(i), var.span, var)?,
                    }
                    match self.body(body)? {
                        None => break,
                        Some(Flow::Next) => {}
                        Some(f) => return Ok(f),
                    }
                    self.tick()?;
                    i += if *down { -1 } else { 1 };
                }
            }
            StmtKind::Select { expr, cases, els } => {
                let v = self.eval_int(expr)?;
                for c in cases {
                    for l in &c.labels {
                        if self.eval_int(l)? == v {
                            return self.block(&c.body);
                        }
                    }
                }
                if let Some(e) = els {
                    return self.block(e);
                }
            }
            StmtKind::WaitFor(c) => self.wait_for(c, s.span)?,
            StmtKind::Delay(e) => {
                let ms = self.eval_int(e)?;
                self.delay(ms, e.span)?;
            }
            StmtKind::Pause => {
                // A simulated run has no operator: the program resumes at once (docs/pdl2.md).
            }
            StmtKind::WaitSem(e) => {
                let t = self.target(e)?;
                match self.read_target(&t, e.span)? {
                    Value::Sem(n) if n > 0 => self.write_target(t, Value::Sem(n - 1), e)?,
                    _ => {
                        return Err(rt(
                            "R5",
                            e.span,
                            format!(
                                "deadlock: WAIT on '{}', which no other program can SIGNAL",
                                super::eval::describe(e)
                            ),
                        ))
                    }
                }
            }
            StmtKind::Signal(e) => {
                let t = self.target(e)?;
                let n = match self.read_target(&t, e.span)? {
                    Value::Sem(n) => n,
                    _ => 0,
                };
                self.write_target(t, Value::Sem(n.saturating_add(1)), e)?;
            }
            StmtKind::CancelSem(e) => {
                let t = self.target(e)?;
                self.write_target(t, Value::Sem(0), e)?;
            }
            StmtKind::Hand { action, hand, arm } => {
                if let Some(a) = arm {
                    let n = self.eval_int(a)?;
                    self.arm_number(n, a.span)?;
                }
                let Some(h) = hand else {
                    return Err(rt("C16", s.span, "the hand statement has no hand number"));
                };
                let n = self.eval_int(h)?;
                self.hand(*action, n, h.span)?;
            }
            StmtKind::Move(m) => self.motion(m, s.span)?,
            StmtKind::Write { lun, items } => {
                let mut text = String::new();
                for it in items {
                    let v = self.eval(it)?;
                    text.push_str(&v.display());
                }
                let tp = match lun {
                    Some(l) => self.eval_int(l)? == lun_tp(),
                    None => false,
                };
                if !tp {
                    self.output.push_str(&text);
                }
                self.event(EventKind::Write { text });
            }
            StmtKind::Pulse { target, ms } => {
                let t = self.target(target)?;
                let d = self.eval_int(ms)?;
                if d < 0 {
                    return Err(rt(
                        "R3",
                        ms.span,
                        format!("PULSE for {d} ms: a duration is ≥ 0"),
                    ));
                }
                let super::eval::Target::Port(id, index) = t else {
                    return Err(rt(
                        "R9",
                        target.span,
                        "PULSE drives a digital output port such as $DOUT[n]",
                    ));
                };
                self.port_set(id, index, Value::Bool(true), target.span)?;
                let at = self.now + d as f64 / 1000.0;
                self.schedule(at, id.0, index, Value::Bool(false));
            }
            StmtKind::Return(v) => {
                if let Some(e) = v {
                    let x = self.eval(e)?;
                    self.ret = Some(x);
                }
                return Ok(Flow::Return);
            }
            StmtKind::ExitCycle => return Ok(Flow::ExitCycle),
            StmtKind::Break => return Ok(Flow::Break),
            StmtKind::Continue => return Ok(Flow::Continue),
            StmtKind::Condition {
                number,
                nodisable,
                whens,
            } => {
                if self.in_handler {
                    return Err(Self::no_handler_here(s.span));
                }
                self.define_handler(number, *nodisable, whens)?;
            }
            StmtKind::EnableCondition { enable, number } => {
                let n = self.handler_number(number)?;
                self.set_enabled(n, *enable);
            }
            StmtKind::CancelAll
            | StmtKind::Lock
            | StmtKind::Unlock
            | StmtKind::Resume
            | StmtKind::Attach { .. } => {
                return Err(rt(
                    "R9",
                    s.span,
                    "this motion-control statement is parse-only: not supported at run time",
                ))
            }
        }
        Ok(Flow::Next)
    }

    /// OPEN/CLOSE/RELAX HAND n: the hand acts now, takes `hand_time` and then drives its
    /// mapped `$DOUT` (ON when closed).
    fn hand(&mut self, action: HandAction, n: i64, span: Span) -> R<()> {
        if !(1..=2).contains(&n) {
            return Err(rt(
                "R2",
                span,
                format!("hand {n} does not exist (hands 1 and 2)"),
            ));
        }
        let kind = match action {
            HandAction::Open => HandActionKind::Open,
            HandAction::Close => HandActionKind::Close,
            HandAction::Relax => HandActionKind::Relax,
        };
        self.event(EventKind::Hand {
            hand: n,
            action: kind,
        });
        let done = self.now + self.opts.hand_time;
        if let (Some(&dout), Some(id)) = (
            self.opts.hand_outputs.get((n - 1) as usize),
            tables::sysvar("$DOUT"),
        ) {
            self.schedule(
                done,
                id.0,
                i64::from(dout),
                Value::Bool(action == HandAction::Close),
            );
        }
        self.advance_to(done)
    }
}

fn lun_tp() -> i64 {
    tables::predef("LUN_TP")
        .map(|p| match p.info().value {
            PredefValue::Int(v) => v,
            PredefValue::Str(_) => 0,
        })
        .unwrap_or(0)
}
