//! Routine calls: call frames, arguments by reference and by value (spec §3), functions'
//! results and the depth bound (R7).

use super::eval::Place;
use super::value::Value;
use super::{rt, Flow, Interp, R};
use crate::ast::{Expr, ExprKind, Res};
use crate::diag::Span;
use crate::types::Type;

/// A parameter's slot.
#[derive(Debug, Clone)]
pub(crate) enum Slot {
    /// Passed by value: the routine's own copy.
    Val(Value),
    /// Passed by reference: the caller's variable.
    Ref(Place),
}

/// One active routine call.
#[derive(Debug)]
pub(crate) struct Frame {
    /// Its locals.
    pub locals: Vec<Value>,
    /// Its parameters.
    pub params: Vec<Slot>,
}

/// Whether an argument passes by reference: a variable designator, not in its own parentheses.
fn by_reference(e: &Expr) -> bool {
    match &e.kind {
        ExprKind::Name { res, .. } => {
            matches!(res, Res::Global(_) | Res::Local { .. } | Res::Param { .. })
        }
        ExprKind::Index { base, .. } | ExprKind::Field { base, .. } => {
            !matches!(base.ty, Type::ArmData)
                && !matches!(base.kind, ExprKind::SysVar { .. })
                && by_reference(base)
        }
        _ => false,
    }
}

/// Whether a value of the argument's type may stand for the parameter without conversion.
fn same_type(param: &Type, arg: &Type) -> bool {
    match (param, arg) {
        (Type::String(_), Type::String(_)) => true,
        (Type::JointPos(_), Type::JointPos(_)) => true,
        (a, b) => a == b,
    }
}

impl<'p> Interp<'p, '_> {
    /// Calls user routine `r` with `args`; a function's value, or `Uninit` for a procedure.
    pub(crate) fn call_routine(&mut self, r: usize, args: &[Expr], span: Span) -> R<Value> {
        let prog: &'p crate::ast::Program = self.prog;
        let routine = &prog.routines[r];
        let Some(body) = &routine.body else {
            return Err(rt(
                "R9",
                span,
                format!(
                    "routine '{}' is only a prototype (EXPORTED FROM another program)",
                    routine.name.text
                ),
            ));
        };
        if self.frames.len() >= self.opts.max_depth {
            return Err(rt(
                "R7",
                span,
                format!(
                    "stack overflow: calling '{}' would nest {} routine calls (at most {})",
                    routine.name.text,
                    self.frames.len() + 1,
                    self.opts.max_depth
                ),
            ));
        }
        let mut params = Vec::with_capacity(args.len());
        for (a, p) in args.iter().zip(&routine.params) {
            if by_reference(a) && same_type(&p.resolved, &a.ty) {
                params.push(Slot::Ref(self.place(a)?));
            } else {
                let v = self.eval(a)?;
                params.push(Slot::Val(v.coerce(&p.resolved)));
            }
        }
        let locals = routine
            .locals
            .iter()
            .map(|l| Value::initial(&l.resolved, self.prog))
            .collect();
        self.frames.push(Frame { locals, params });
        let saved = (self.line, self.span);
        let flow = self.block(body);
        self.frames.pop();
        (self.line, self.span) = saved;
        let flow = flow?;
        let value = self.ret.take();
        if routine.ret_resolved == Type::Void {
            return Ok(Value::Uninit);
        }
        match (flow, value) {
            (Flow::Return, Some(v)) => Ok(v.coerce(&routine.ret_resolved)),
            _ => Err(rt(
                "R1",
                span,
                format!(
                    "function '{}' ended without RETURN (value): its result is uninitialised",
                    routine.name.text
                ),
            )),
        }
    }
}
