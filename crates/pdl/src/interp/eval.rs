//! Expressions (spec §9) and places (what a designator denotes: a slot and a path into it).

use super::call::Slot;
use super::value::{Pos, Value};
use super::{rt, Interp, R};
use crate::ast::{BinOp, Expr, ExprKind, Res, UnOp};
use crate::diag::Span;
use crate::tables::{PredefValue, SysVarId, ARM_DATA_FIELDS};
use crate::types::Type;
use std::rc::Rc;

/// Where a variable lives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Root {
    /// A program variable.
    Global(usize),
    /// A local of call frame `.0`.
    Local(usize, usize),
    /// A by-value parameter of call frame `.0`.
    Param(usize, usize),
}

/// One step into a value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Step {
    /// An array element (row-major index).
    Elem(usize),
    /// A record or node field.
    Field(usize),
    /// A PATH node.
    Node(usize),
    /// A JOINTPOS axis.
    Axis(usize),
}

/// A designator, resolved: its root and the path into it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Place {
    pub root: Root,
    pub steps: Vec<Step>,
}

/// What an assignment or an out-argument writes.
pub(crate) enum Target {
    /// A variable (or part of one).
    Place(Place),
    /// A non-indexed predefined variable.
    Sys(SysVarId),
    /// A port `$X[i]`.
    Port(SysVarId, i64),
}

const MIN32: i64 = i32::MIN as i64;
const MAX32: i64 = i32::MAX as i64;

/// The 32-bit range check of INTEGER arithmetic (R3).
#[inline(always)]
fn int32(v: Option<i64>, span: Span, what: impl FnOnce() -> String) -> R<Value> {
    match v {
        Some(n) if (MIN32..=MAX32).contains(&n) => Ok(Value::Int(n)),
        _ => Err(rt(
            "R3",
            span,
            format!(
                "INTEGER overflow: {} is outside -2147483648..2147483647",
                what()
            ),
        )),
    }
}

#[inline]
fn real(x: f64, span: Span, what: &str) -> R<Value> {
    if x.is_finite() {
        Ok(Value::Real(x))
    } else {
        Err(rt("R3", span, format!("REAL overflow in {what}")))
    }
}

/// A designator as written, for messages (`a[…].f`).
pub(crate) fn describe(e: &Expr) -> String {
    match &e.kind {
        ExprKind::Name { ident, .. } => ident.text.clone(),
        ExprKind::SysVar { name, .. } => name.to_string(),
        ExprKind::Index { base, indices } => {
            let ix: Vec<String> = indices
                .iter()
                .map(|i| match i.kind {
                    ExprKind::Int(n) => n.to_string(),
                    _ => "…".into(),
                })
                .collect();
            format!("{}[{}]", describe(base), ix.join(", "))
        }
        ExprKind::Field { base, field } => format!("{}.{}", describe(base), field.text),
        ExprKind::Paren(inner) => describe(inner),
        _ => "the value".into(),
    }
}

impl Interp<'_, '_> {
    /// R1 for the designator `e`.
    fn uninit(&self, e: &Expr) -> Box<crate::diag::Diagnostic> {
        let mut e = e;
        while let ExprKind::Paren(inner) = &e.kind {
            e = inner;
        }
        let mut root = e;
        loop {
            match &root.kind {
                ExprKind::Index { base, .. } | ExprKind::Field { base, .. } => root = base,
                ExprKind::Paren(inner) => root = inner,
                _ => break,
            }
        }
        let from_file = matches!(
            &root.kind,
            ExprKind::Name { res: Res::Global(i), .. }
                if super::value::file_type(&self.prog.vars[*i].resolved)
        );
        let name = describe(e);
        let msg = if from_file && std::ptr::eq(root, e) {
            format!("'{name}' is uninitialised (no value in {})", self.var_file)
        } else {
            format!("'{name}' is uninitialised")
        };
        rt("R1", e.span, msg)
    }

    /// Evaluates an expression; reading an uninitialised variable is R1.
    pub(crate) fn eval(&mut self, e: &Expr) -> R<Value> {
        let v = self.eval_raw(e)?;
        if matches!(v, Value::Uninit) {
            return Err(self.uninit(e));
        }
        Ok(v)
    }

    /// A BOOLEAN expression.
    pub(crate) fn eval_bool(&mut self, e: &Expr) -> R<bool> {
        match self.eval(e)? {
            Value::Bool(b) => Ok(b),
            other => Err(rt(
                "R3",
                e.span,
                format!("expected a BOOLEAN, found {}", other.display()),
            )),
        }
    }

    /// An INTEGER expression.
    pub(crate) fn eval_int(&mut self, e: &Expr) -> R<i64> {
        match self.eval(e)? {
            Value::Int(n) => Ok(n),
            other => Err(rt(
                "R3",
                e.span,
                format!("expected an INTEGER, found {}", other.display()),
            )),
        }
    }

    /// A number as REAL.
    pub(crate) fn eval_num(&mut self, e: &Expr) -> R<f64> {
        let v = self.eval(e)?;
        v.num().ok_or_else(|| {
            rt(
                "R3",
                e.span,
                format!("expected a number, found {}", v.display()),
            )
        })
    }

    /// A value, possibly uninitialised (VAR_UNINIT, and `eval` before its check).
    pub(crate) fn eval_raw(&mut self, e: &Expr) -> R<Value> {
        match &e.kind {
            ExprKind::Int(n) => Ok(Value::Int(*n)),
            ExprKind::Real(x) => Ok(Value::Real(*x)),
            ExprKind::Bool(b) => Ok(Value::Bool(*b)),
            ExprKind::Str(s) => Ok(Value::Str(Rc::from(s.as_str()))),
            ExprKind::Paren(inner) => self.eval_raw(inner),
            ExprKind::Name { res, ident } => match *res {
                Res::Global(i) => Ok(self.globals[i].clone()),
                Res::Local { slot, .. } => {
                    let f = self.frames.len() - 1;
                    Ok(self.frames[f].locals[slot].clone())
                }
                Res::Param { slot, .. } => {
                    let f = self.frames.len() - 1;
                    match &self.frames[f].params[slot] {
                        Slot::Val(v) => Ok(v.clone()),
                        Slot::Ref(p) => {
                            let p = p.clone();
                            Ok(self.load(&p))
                        }
                    }
                }
                Res::Const(i) => Ok(self.consts.get(i).cloned().unwrap_or(Value::Uninit)),
                Res::Predef(p) => Ok(match p.info().value {
                    PredefValue::Int(v) => Value::Int(v),
                    PredefValue::Str(s) => Value::Str(Rc::from(s)),
                }),
                Res::Routine(r) => self.call_routine(r, &[], e.span),
                Res::Builtin(b) => self.call_builtin(b, &[], e.span),
                Res::SysVar(_) | Res::Unresolved => Err(rt(
                    "R9",
                    e.span,
                    format!("'{}' was not resolved by the checker", ident.text),
                )),
            },
            ExprKind::SysVar { res, name } => match *res {
                Res::SysVar(id) => Ok(self.sys_get(id)),
                _ => Err(rt(
                    "R9",
                    e.span,
                    format!("{name} was not resolved by the checker"),
                )),
            },
            ExprKind::Index { base, indices } => {
                if let ExprKind::SysVar {
                    res: Res::SysVar(id),
                    ..
                } = base.kind
                {
                    let ix = self.eval_int(&indices[0])?;
                    return self.port_get(id, ix, indices[0].span);
                }
                if matches!(base.ty, Type::ArmData) {
                    return Err(rt(
                        "R9",
                        e.span,
                        "$ARM_DATA[n] is read through one of its fields ($ARM_DATA[1].CAL_SYS)",
                    ));
                }
                let p = self.place(e)?;
                Ok(self.load(&p))
            }
            ExprKind::Field { base, field } => {
                if let Type::ArmData = base.ty {
                    return self.arm_data(base, &field.key, e.span);
                }
                let p = self.place(e)?;
                Ok(self.load(&p))
            }
            ExprKind::Call { args, res, callee } => match *res {
                Res::Routine(r) => self.call_routine(r, args, e.span),
                Res::Builtin(b) => self.call_builtin(b, args, e.span),
                _ => Err(rt(
                    "R9",
                    e.span,
                    format!("'{}' was not resolved by the checker", callee.text),
                )),
            },
            ExprKind::Unary(op, inner) => {
                let v = self.eval(inner)?;
                unary(*op, v, e.span)
            }
            ExprKind::Binary(op, l, r) => {
                let a = self.eval(l)?;
                let b = self.eval(r)?;
                binary(*op, a, b, e.span, r.span)
            }
            ExprKind::Aggregate(items) => {
                let mut out = Vec::with_capacity(items.len());
                for it in items {
                    out.push(self.eval_num(it)?);
                }
                Ok(Value::Jnt(out))
            }
        }
    }

    /// `$ARM_DATA[n].field`.
    fn arm_data(&mut self, base: &Expr, key: &str, span: Span) -> R<Value> {
        if let ExprKind::Index { indices, .. } = &base.kind {
            let n = self.eval_int(&indices[0])?;
            self.arm_number(n, indices[0].span)?;
        }
        let key = key.trim_start_matches('$');
        match ARM_DATA_FIELDS.iter().find(|(n, _)| *n == key) {
            Some(("CAL_SYS", _)) => Ok(self.sys_named("$CAL_SYS")),
            Some((n, _)) => Ok(self.sys_named(&format!("${n}"))),
            None => Err(rt("R9", span, format!("$ARM_DATA has no field {key}"))),
        }
    }

    pub(crate) fn sys_named(&self, name: &str) -> Value {
        crate::tables::sysvar(name).map_or(Value::Uninit, |id| self.sys_get(id))
    }

    /// Checks an arm number: this cell has one arm (R2 otherwise).
    pub(crate) fn arm_number(&self, n: i64, span: Span) -> R<()> {
        if n == 1 {
            Ok(())
        } else {
            Err(rt(
                "R2",
                span,
                format!("ARM[{n}] does not exist: the simulated cell has one arm (ARM[1])"),
            ))
        }
    }

    /// The place a designator denotes (indices evaluated, R2 on one out of range).
    pub(crate) fn place(&mut self, e: &Expr) -> R<Place> {
        match &e.kind {
            ExprKind::Name { res, ident } => match *res {
                Res::Global(i) => Ok(Place {
                    root: Root::Global(i),
                    steps: Vec::new(),
                }),
                Res::Local { slot, .. } => Ok(Place {
                    root: Root::Local(self.frames.len() - 1, slot),
                    steps: Vec::new(),
                }),
                Res::Param { slot, .. } => {
                    let f = self.frames.len() - 1;
                    match &self.frames[f].params[slot] {
                        Slot::Val(_) => Ok(Place {
                            root: Root::Param(f, slot),
                            steps: Vec::new(),
                        }),
                        Slot::Ref(p) => Ok(p.clone()),
                    }
                }
                _ => Err(rt(
                    "R9",
                    e.span,
                    format!("'{}' is not a variable", ident.text),
                )),
            },
            ExprKind::Paren(inner) => self.place(inner),
            ExprKind::Index { base, indices } => {
                let mut p = self.place(base)?;
                match &base.ty {
                    Type::Array(a) => {
                        let dims = &a.1;
                        let mut flat = 0usize;
                        for (ix, (d, ie)) in dims.iter().zip(indices).enumerate() {
                            let i = self.eval_int(ie)?;
                            if i < 1 || i > i64::from(*d) {
                                return Err(rt(
                                    "R2",
                                    ie.span,
                                    format!(
                                        "index {i} of '{}' is out of range 1..{d}{}",
                                        describe(base),
                                        if dims.len() > 1 {
                                            format!(" (dimension {})", ix + 1)
                                        } else {
                                            String::new()
                                        }
                                    ),
                                ));
                            }
                            flat = flat * (*d as usize) + (i - 1) as usize;
                        }
                        p.steps.push(Step::Elem(flat));
                    }
                    Type::JointPos(_) => {
                        let i = self.eval_int(&indices[0])?;
                        let n = match self.load(&p) {
                            Value::Jnt(j) => j.len(),
                            _ => self.arm.axes(),
                        };
                        if i < 1 || i as usize > n {
                            return Err(rt(
                                "R2",
                                indices[0].span,
                                format!("axis {i} of '{}' is out of range 1..{n}", describe(base)),
                            ));
                        }
                        p.steps.push(Step::Axis((i - 1) as usize));
                    }
                    Type::NodeList(_) => {
                        let i = self.eval_int(&indices[0])?;
                        let n = match self.load(&p) {
                            Value::Path(nodes) => nodes.len(),
                            _ => 0,
                        };
                        if i < 1 || i as usize > n {
                            return Err(rt(
                                "R2",
                                indices[0].span,
                                format!(
                                    "node {i} of '{}' is out of range: the path has {n} node(s)",
                                    describe(base)
                                ),
                            ));
                        }
                        p.steps.push(Step::Node((i - 1) as usize));
                    }
                    t => {
                        return Err(rt("R9", e.span, format!("{t} cannot be indexed")));
                    }
                }
                Ok(p)
            }
            ExprKind::Field { base, field } => {
                let mut p = self.place(base)?;
                match &base.ty {
                    Type::Record(i) | Type::Node(i) => {
                        let key = field.key.trim_start_matches('$');
                        let k = self.prog.types[*i]
                            .fields
                            .iter()
                            .position(|f| f.name.key.trim_start_matches('$') == key)
                            .ok_or_else(|| {
                                rt("R9", field.span, format!("no field '{}'", field.text))
                            })?;
                        p.steps.push(Step::Field(k));
                    }
                    Type::Path(_) => {}
                    t => {
                        return Err(rt(
                            "R9",
                            field.span,
                            format!("{t} has no field '{}' at run time", field.text),
                        ));
                    }
                }
                Ok(p)
            }
            _ => Err(rt(
                "R9",
                e.span,
                "this expression is not a variable".to_string(),
            )),
        }
    }

    fn root(&self, r: Root) -> &Value {
        match r {
            Root::Global(i) => &self.globals[i],
            Root::Local(f, s) => &self.frames[f].locals[s],
            Root::Param(f, s) => match &self.frames[f].params[s] {
                Slot::Val(v) => v,
                Slot::Ref(_) => &Value::Uninit,
            },
        }
    }

    fn root_mut(&mut self, r: Root) -> Option<&mut Value> {
        match r {
            Root::Global(i) => self.globals.get_mut(i),
            Root::Local(f, s) => self.frames.get_mut(f)?.locals.get_mut(s),
            Root::Param(f, s) => match self.frames.get_mut(f)?.params.get_mut(s)? {
                Slot::Val(v) => Some(v),
                Slot::Ref(_) => None,
            },
        }
    }

    /// The value at a place (uninitialised where nothing is stored).
    pub(crate) fn load(&self, p: &Place) -> Value {
        let mut v = self.root(p.root);
        for s in &p.steps {
            // `get`: a PATH may have lost nodes since a reference to one was taken.
            let next = match (s, v) {
                (Step::Elem(k), Value::Array(a)) => a.get(*k),
                (Step::Field(k), Value::Record(f)) => f.get(*k),
                (Step::Node(k), Value::Path(n)) => n.get(*k),
                (Step::Axis(k), Value::Jnt(j)) => {
                    return j.get(*k).map_or(Value::Uninit, |x| Value::Real(*x))
                }
                _ => None,
            };
            match next {
                Some(n) => v = n,
                None => return Value::Uninit,
            }
        }
        v.clone()
    }

    /// Stores a value (already converted to the place's type).
    pub(crate) fn store(&mut self, p: &Place, val: Value, span: Span, what: &Expr) -> R<()> {
        let mut slot = self.root_mut(p.root);
        for s in &p.steps {
            let Some(cur) = slot else { break };
            slot = match (s, cur) {
                (Step::Elem(k), Value::Array(a)) => a.get_mut(*k),
                (Step::Field(k), Value::Record(f)) => f.get_mut(*k),
                (Step::Node(k), Value::Path(n)) => n.get_mut(*k),
                (Step::Axis(k), Value::Jnt(j)) => {
                    if let (Some(x), Some(v)) = (j.get_mut(*k), val.num()) {
                        *x = v;
                        return Ok(());
                    }
                    None
                }
                (Step::Axis(_), Value::Uninit) => {
                    return Err(rt(
                        "R1",
                        span,
                        format!(
                            "'{}' is uninitialised: give the whole JOINTPOS a value first",
                            describe(strip_index(what))
                        ),
                    ));
                }
                _ => None,
            };
        }
        match slot {
            Some(s) => {
                *s = val;
                Ok(())
            }
            None => Err(rt(
                "R9",
                span,
                format!("cannot store into '{}'", describe(what)),
            )),
        }
    }

    /// What a designator writes to.
    pub(crate) fn target(&mut self, e: &Expr) -> R<Target> {
        match &e.kind {
            ExprKind::SysVar {
                res: Res::SysVar(id),
                ..
            } => Ok(Target::Sys(*id)),
            ExprKind::Index { base, indices } => {
                if let ExprKind::SysVar {
                    res: Res::SysVar(id),
                    ..
                } = base.kind
                {
                    let i = self.eval_int(&indices[0])?;
                    Self::port_index(id, i, indices[0].span)?;
                    return Ok(Target::Port(id, i));
                }
                Ok(Target::Place(self.place(e)?))
            }
            ExprKind::Paren(inner) => self.target(inner),
            _ => Ok(Target::Place(self.place(e)?)),
        }
    }

    /// Writes `v` (converted to the designator's type) to a target.
    pub(crate) fn write_target(&mut self, t: Target, v: Value, e: &Expr) -> R<()> {
        match t {
            Target::Place(p) => {
                let v = v.coerce(&e.ty);
                self.store(&p, v, e.span, e)
            }
            Target::Sys(id) => self.sys_set(id, v, e.span),
            Target::Port(id, i) => {
                let v = v.coerce(&id.info().ty.ty());
                self.port_set(id, i, v, e.span)
            }
        }
    }

    /// The value at a target, possibly uninitialised.
    pub(crate) fn read_target(&mut self, t: &Target, span: Span) -> R<Value> {
        match t {
            Target::Place(p) => Ok(self.load(p)),
            Target::Sys(id) => Ok(self.sys_get(*id)),
            Target::Port(id, i) => self.port_get(*id, *i, span),
        }
    }
}

fn strip_index(e: &Expr) -> &Expr {
    match &e.kind {
        ExprKind::Index { base, .. } => base,
        _ => e,
    }
}

fn type_err(op: &str, a: &Value, b: &Value, span: Span) -> Box<crate::diag::Diagnostic> {
    rt(
        "R9",
        span,
        format!(
            "'{op}' does not apply to {} and {}",
            a.display(),
            b.display()
        ),
    )
}

/// A unary operator.
pub(crate) fn unary(op: UnOp, v: Value, span: Span) -> R<Value> {
    match (op, v) {
        (UnOp::Plus, v) => Ok(v),
        (UnOp::Neg, Value::Int(n)) => int32(n.checked_neg(), span, || format!("-({n})")),
        (UnOp::Neg, Value::Real(x)) => Ok(Value::Real(-x)),
        (UnOp::Neg, Value::Vec3(a)) => Ok(Value::Vec3([-a[0], -a[1], -a[2]])),
        (UnOp::Not, Value::Bool(b)) => Ok(Value::Bool(!b)),
        (UnOp::Not, Value::Int(n)) => Ok(Value::Int(i64::from(!(n as i32)))),
        (_, v) => Err(rt(
            "R9",
            span,
            format!("the operator does not apply to {}", v.display()),
        )),
    }
}

fn shift_count(b: i64, span: Span) -> R<u32> {
    if (0..32).contains(&b) {
        Ok(b as u32)
    } else {
        Err(rt("R3", span, format!("shift count {b} is outside 0..31")))
    }
}

fn cmp<T: PartialOrd>(op: BinOp, a: T, b: T) -> bool {
    match op {
        BinOp::Eq => a == b,
        BinOp::Ne => a != b,
        BinOp::Lt => a < b,
        BinOp::Le => a <= b,
        BinOp::Gt => a > b,
        _ => a >= b,
    }
}

/// A binary operator. `rspan` is the right operand's place (a zero divisor is reported there).
#[inline]
pub(crate) fn binary(op: BinOp, a: Value, b: Value, span: Span, rspan: Span) -> R<Value> {
    use Value::{Bool, Int, Real, Vec3};
    // The common cases first, without the general dispatch below.
    match (&a, &b) {
        (Int(x), Int(y)) => {
            let (x, y) = (*x, *y);
            match op {
                BinOp::Add => return int32(x.checked_add(y), span, || format!("{x} + {y}")),
                BinOp::Sub => return int32(x.checked_sub(y), span, || format!("{x} - {y}")),
                BinOp::Mul => return int32(x.checked_mul(y), span, || format!("{x} * {y}")),
                BinOp::Eq | BinOp::Ne | BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge => {
                    return Ok(Bool(cmp(op, x, y)))
                }
                _ => {}
            }
        }
        (Real(x), Real(y)) => {
            let (x, y) = (*x, *y);
            match op {
                BinOp::Add => return real(x + y, span, "+"),
                BinOp::Sub => return real(x - y, span, "-"),
                BinOp::Mul => return real(x * y, span, "*"),
                BinOp::Eq | BinOp::Ne | BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge => {
                    return Ok(Bool(cmp(op, x, y)))
                }
                _ => {}
            }
        }
        _ => {}
    }
    match (op, &a, &b) {
        (BinOp::Add, Int(x), Int(y)) => int32(x.checked_add(*y), span, || format!("{x} + {y}")),
        (BinOp::Sub, Int(x), Int(y)) => int32(x.checked_sub(*y), span, || format!("{x} - {y}")),
        (BinOp::Mul, Int(x), Int(y)) => int32(x.checked_mul(*y), span, || format!("{x} * {y}")),
        (BinOp::IntDiv | BinOp::Mod, Int(_), Int(0)) => Err(rt(
            "R3",
            rspan,
            format!("{} by zero", if op == BinOp::Mod { "MOD" } else { "DIV" }),
        )),
        (BinOp::IntDiv, Int(x), Int(y)) => {
            int32(x.checked_div(*y), span, || format!("{x} DIV {y}"))
        }
        (BinOp::Mod, Int(x), Int(y)) => int32(x.checked_rem(*y), span, || format!("{x} MOD {y}")),
        (BinOp::And, Bool(x), Bool(y)) => Ok(Bool(*x && *y)),
        (BinOp::Or, Bool(x), Bool(y)) => Ok(Bool(*x || *y)),
        (BinOp::Xor, Bool(x), Bool(y)) => Ok(Bool(x != y)),
        (BinOp::And, Int(x), Int(y)) => Ok(Int(i64::from(*x as i32 & *y as i32))),
        (BinOp::Or, Int(x), Int(y)) => Ok(Int(i64::from(*x as i32 | *y as i32))),
        (BinOp::Xor, Int(x), Int(y)) => Ok(Int(i64::from(*x as i32 ^ *y as i32))),
        (BinOp::Shl, Int(x), Int(y)) => {
            let s = shift_count(*y, rspan)?;
            Ok(Int(i64::from(((*x as i32 as u32) << s) as i32)))
        }
        (BinOp::Shr, Int(x), Int(y)) => {
            let s = shift_count(*y, rspan)?;
            Ok(Int(i64::from(((*x as i32 as u32) >> s) as i32)))
        }
        (BinOp::Rol, Int(x), Int(y)) => {
            let s = shift_count(*y, rspan)?;
            Ok(Int(i64::from((*x as i32 as u32).rotate_left(s) as i32)))
        }
        (BinOp::Ror, Int(x), Int(y)) => {
            let s = shift_count(*y, rspan)?;
            Ok(Int(i64::from((*x as i32 as u32).rotate_right(s) as i32)))
        }
        (BinOp::Div, _, _) if a.num().is_some() && b.num().is_some() => {
            let (x, y) = (a.num().unwrap_or(0.0), b.num().unwrap_or(0.0));
            if y == 0.0 {
                return Err(rt("R3", rspan, "division by zero"));
            }
            real(x / y, span, "'/'")
        }
        (BinOp::Add | BinOp::Sub | BinOp::Mul, _, _) if a.num().is_some() && b.num().is_some() => {
            let (x, y) = (a.num().unwrap_or(0.0), b.num().unwrap_or(0.0));
            let r = match op {
                BinOp::Add => x + y,
                BinOp::Sub => x - y,
                _ => x * y,
            };
            real(r, span, op.symbol())
        }
        (BinOp::Add, Vec3(x), Vec3(y)) => Ok(Vec3([x[0] + y[0], x[1] + y[1], x[2] + y[2]])),
        (BinOp::Sub, Vec3(x), Vec3(y)) => Ok(Vec3([x[0] - y[0], x[1] - y[1], x[2] - y[2]])),
        (BinOp::Mul, Vec3(x), _) if b.num().is_some() => {
            let k = b.num().unwrap_or(0.0);
            Ok(Vec3([x[0] * k, x[1] * k, x[2] * k]))
        }
        (BinOp::Mul, _, Vec3(y)) if a.num().is_some() => {
            let k = a.num().unwrap_or(0.0);
            Ok(Vec3([y[0] * k, y[1] * k, y[2] * k]))
        }
        (BinOp::Div, Vec3(x), _) if b.num().is_some() => {
            let k = b.num().unwrap_or(0.0);
            if k == 0.0 {
                return Err(rt("R3", rspan, "division of a VECTOR by zero"));
            }
            Ok(Vec3([x[0] / k, x[1] / k, x[2] / k]))
        }
        (BinOp::Compose, Value::Pos(x), Value::Pos(y)) => Ok(Value::Pos(Box::new(x.compose(y)))),
        (o, _, _) if o.is_comparison() => match (&a, &b) {
            (Int(x), Int(y)) => Ok(Bool(cmp(op, x, y))),
            (Bool(x), Bool(y)) if matches!(op, BinOp::Eq | BinOp::Ne) => Ok(Bool(cmp(op, x, y))),
            (Value::Str(x), Value::Str(y)) => Ok(Bool(cmp(op, &**x, &**y))),
            _ if a.num().is_some() && b.num().is_some() => Ok(Bool(cmp(
                op,
                a.num().unwrap_or(0.0),
                b.num().unwrap_or(0.0),
            ))),
            (Vec3(x), Vec3(y)) if matches!(op, BinOp::Eq | BinOp::Ne) => Ok(Bool(cmp(op, x, y))),
            _ => Err(type_err(op.symbol(), &a, &b, span)),
        },
        _ => Err(type_err(op.symbol(), &a, &b, span)),
    }
}

/// A POSITION from a value (R9 for anything else).
pub(crate) fn as_pos(v: Value, span: Span) -> R<Pos> {
    match v {
        Value::Pos(p) => Ok(*p),
        Value::Xtnd(x) => Ok(x.0),
        other => Err(rt(
            "R9",
            span,
            format!("expected a POSITION, found {}", other.display()),
        )),
    }
}
