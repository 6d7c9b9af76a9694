//! The checker: name resolution, the types of §9, and the rules of §12 (C3–C18, W2–W5). It
//! writes what it finds into the tree ([`Res`] of every name, [`Type`] of every expression)
//! and collects every diagnostic; it never stops at the first.

use crate::ast::*;
use crate::diag::{nearest, Diagnostic, Span};
use crate::tables::{
    self, Arg, BuiltinId, Group, PredefValue, Ret, ARM_DATA_FIELDS, BUILTINS, PREDEFS,
    UNSUPPORTED_CONSTS, UNSUPPORTED_SYSVARS,
};
use crate::types::Type;
use std::collections::{HashMap, HashSet};

/// Bare STRING means STRING[128] (spec §4, W4).
pub const DEFAULT_STRING_LEN: u32 = 128;
/// Longest STRING[n] accepted.
pub const MAX_STRING_LEN: i64 = 2048;
/// Most axes of a JOINTPOS (spec §4).
pub const MAX_AXES: u32 = 10;

/// Checker options.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// `--lenient`: a hand operation without a hand number uses hand 1, a 6-argument POS gets
    /// the configuration '' (W5 instead of C16/C17); the tree is rewritten accordingly.
    pub lenient: bool,
}

#[derive(Debug, Clone)]
struct TypeInfo {
    kind: TypeDefKind,
    fields: Vec<(String, String, Type)>,
}

#[derive(Debug, Clone)]
struct Sig {
    name: String,
    params: Vec<Type>,
    ret: Type,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum VarKey {
    Global(usize),
    Local(usize, usize),
}

struct Checker {
    diags: Vec<Diagnostic>,
    lenient: bool,
    prog_name: String,
    nohold: bool,
    has_cycle: bool,
    types: Vec<TypeInfo>,
    type_names: HashMap<String, usize>,
    globals: HashMap<String, (Res, Span)>,
    global_tys: Vec<Type>,
    consts: Vec<(Type, Option<i64>)>,
    routines: Vec<Sig>,
    locals: HashMap<String, (Res, Type)>,
    local_tys: Vec<Type>,
    params: Vec<Type>,
    routine: Option<usize>,
    ret: Type,
    used: HashSet<VarKey>,
    for_vars: Vec<String>,
    loops: u32,
    in_handler: bool,
    conditions: HashSet<i64>,
    saw_return_value: bool,
    spellings: HashMap<String, String>,
    shadowed_locals: HashSet<(usize, usize)>,
}

/// Checks `prog` in place; `file_stem` is the file's base name for C15 (`None`: not checked).
pub fn check_program(
    prog: &mut Program,
    file_stem: Option<&str>,
    opts: &Options,
) -> Vec<Diagnostic> {
    let mut c = Checker {
        diags: Vec::new(),
        lenient: opts.lenient,
        prog_name: prog.name.key.clone(),
        nohold: prog.attrs.iter().any(|(a, _)| *a == Attr::NoHold),
        has_cycle: prog.cycle_start.is_some(),
        types: Vec::new(),
        type_names: HashMap::new(),
        globals: HashMap::new(),
        global_tys: Vec::new(),
        consts: Vec::new(),
        routines: Vec::new(),
        locals: HashMap::new(),
        local_tys: Vec::new(),
        params: Vec::new(),
        routine: None,
        ret: Type::Void,
        used: HashSet::new(),
        for_vars: Vec::new(),
        loops: 0,
        in_handler: false,
        conditions: HashSet::new(),
        saw_return_value: false,
        spellings: HashMap::new(),
        shadowed_locals: HashSet::new(),
    };
    c.run(prog, file_stem);
    c.diags
}

fn conditions_in(stmts: &[Stmt], out: &mut HashSet<i64>) {
    for s in stmts {
        match &s.kind {
            StmtKind::Condition { number, .. } => {
                if let ExprKind::Int(n) = number.kind {
                    out.insert(n);
                }
            }
            StmtKind::If { then, els, .. } => {
                conditions_in(then, out);
                if let Some(e) = els {
                    conditions_in(e, out);
                }
            }
            StmtKind::While { body, .. }
            | StmtKind::Repeat { body, .. }
            | StmtKind::For { body, .. } => {
                conditions_in(body, out);
            }
            StmtKind::Select { cases, els, .. } => {
                for c in cases {
                    conditions_in(&c.body, out);
                }
                if let Some(e) = els {
                    conditions_in(e, out);
                }
            }
            _ => {}
        }
    }
}

/// Whether a statement may start a motion (a MOVE, or a call of a user routine, which may move).
fn may_move(s: &Stmt) -> bool {
    match &s.kind {
        StmtKind::Move(_) => true,
        StmtKind::Call { res, .. } => matches!(res, Res::Routine(_) | Res::Unresolved),
        StmtKind::If { then, els, .. } => {
            then.iter().any(may_move) || els.as_ref().is_some_and(|e| e.iter().any(may_move))
        }
        StmtKind::While { body, .. }
        | StmtKind::Repeat { body, .. }
        | StmtKind::For { body, .. } => body.iter().any(may_move),
        StmtKind::Select { cases, els, .. } => {
            cases.iter().any(|c| c.body.iter().any(may_move))
                || els.as_ref().is_some_and(|e| e.iter().any(may_move))
        }
        _ => false,
    }
}

fn is_lvalue_shape(e: &Expr) -> bool {
    match &e.kind {
        ExprKind::Name { .. } | ExprKind::SysVar { .. } => true,
        ExprKind::Index { base, .. } | ExprKind::Field { base, .. } => is_lvalue_shape(base),
        _ => false,
    }
}

impl Checker {
    fn error(&mut self, code: &'static str, span: Span, msg: impl Into<String>) {
        self.diags.push(Diagnostic::error(code, span, msg));
    }
    fn error_hint(
        &mut self,
        code: &'static str,
        span: Span,
        msg: impl Into<String>,
        hint: impl Into<String>,
    ) {
        self.diags
            .push(Diagnostic::error(code, span, msg).with_hint(hint));
    }
    fn warn(&mut self, code: &'static str, span: Span, msg: impl Into<String>) {
        self.diags.push(Diagnostic::warning(code, span, msg));
    }

    fn type_name(&self, t: &Type) -> String {
        match t {
            Type::Record(i) | Type::Node(i) | Type::Path(i) | Type::NodeList(i) => {
                let name = self
                    .type_names
                    .iter()
                    .find(|(_, v)| *v == i)
                    .map_or("?", |(k, _)| k.as_str());
                match t {
                    Type::Path(_) => format!("PATH OF {name}"),
                    Type::NodeList(_) => format!("the nodes of a PATH OF {name}"),
                    _ => name.to_string(),
                }
            }
            _ => t.to_string(),
        }
    }

    // ---- declarations --------------------------------------------------------------------

    /// C5 for a program-level name clashing with a declared or predefined one.
    fn clash(&mut self, id: &Ident) -> bool {
        self.spellings
            .entry(id.key.clone())
            .or_insert_with(|| id.text.clone());
        if let Some((_, sp)) = self.globals.get(&id.key) {
            let line = sp.line;
            self.error(
                "C5",
                id.span,
                format!("'{}' is already declared (line {line})", id.text),
            );
            return true;
        }
        self.clash_predefined(id)
    }

    fn clash_predefined(&mut self, id: &Ident) -> bool {
        if tables::builtin(&id.key).is_some() {
            self.error(
                "C5",
                id.span,
                format!("'{}' is the name of a built-in routine", id.text),
            );
            return true;
        }
        if tables::predef(&id.key).is_some() {
            self.error(
                "C5",
                id.span,
                format!("'{}' is the name of a predefined constant", id.text),
            );
            return true;
        }
        false
    }

    fn resolve_type(&mut self, te: &TypeExpr) -> Type {
        match &te.kind {
            TypeExprKind::Integer => Type::Integer,
            TypeExprKind::Real => Type::Real,
            TypeExprKind::Boolean => Type::Boolean,
            TypeExprKind::Vector => Type::Vector,
            TypeExprKind::Position => Type::Position,
            TypeExprKind::Semaphore => Type::Semaphore,
            TypeExprKind::String(None) => {
                self.diags.push(
                    Diagnostic::warning("W4", te.span, "STRING without a length is STRING[128]")
                        .with_hint("write STRING[n] with the longest length needed"),
                );
                Type::String(DEFAULT_STRING_LEN)
            }
            TypeExprKind::String(Some(n)) => {
                if (1..=MAX_STRING_LEN).contains(n) {
                    Type::String(*n as u32)
                } else {
                    self.error(
                        "C7",
                        te.span,
                        format!("string length {n} is out of range (1 to {MAX_STRING_LEN})"),
                    );
                    Type::Error
                }
            }
            TypeExprKind::JointPos(arm) | TypeExprKind::XtndPos(arm) => {
                let arm = match arm {
                    Some(a) if !(1..=4).contains(a) => {
                        self.error(
                            "C7",
                            te.span,
                            format!("arm number {a} is out of range (1 to 4)"),
                        );
                        None
                    }
                    Some(a) => Some(*a as u32),
                    None => None,
                };
                if matches!(te.kind, TypeExprKind::JointPos(_)) {
                    Type::JointPos(arm)
                } else {
                    Type::XtndPos(arm)
                }
            }
            TypeExprKind::Array(dims, el) => {
                let el = self.resolve_type(el);
                let mut d = Vec::new();
                for n in dims {
                    if !(1..=65535).contains(n) {
                        self.error(
                            "C7",
                            te.span,
                            format!("array size {n} is out of range (1 to 65535)"),
                        );
                        return Type::Error;
                    }
                    d.push(*n as u32);
                }
                Type::Array(Box::new((el, d)))
            }
            TypeExprKind::Path(id) => match self.type_names.get(&id.key) {
                Some(&i) if self.types[i].kind == TypeDefKind::NodeDef => Type::Path(i),
                Some(_) => {
                    self.error(
                        "C7",
                        id.span,
                        format!("PATH OF needs a NODEDEF type; '{}' is a RECORD", id.text),
                    );
                    Type::Error
                }
                None => {
                    self.undeclared_type(id);
                    Type::Error
                }
            },
            TypeExprKind::Named(id) => match self.type_names.get(&id.key) {
                Some(&i) => match self.types[i].kind {
                    TypeDefKind::Record => Type::Record(i),
                    TypeDefKind::NodeDef => Type::Node(i),
                },
                None => {
                    self.undeclared_type(id);
                    Type::Error
                }
            },
        }
    }

    fn undeclared_type(&mut self, id: &Ident) {
        let names: Vec<String> = self.type_names.keys().cloned().collect();
        let mut d = Diagnostic::error("C4", id.span, format!("undeclared type '{}'", id.text));
        if let Some(n) = nearest(&id.key, names.iter().map(String::as_str)) {
            d = d.with_hint(format!("did you mean '{}'?", n.to_ascii_lowercase()));
            d.message = format!(
                "undeclared type '{}' (did you mean '{}'?)",
                id.text,
                n.to_ascii_lowercase()
            );
            d.hint = None;
        }
        self.diags.push(d);
    }

    fn exported(&mut self, from: &Option<Ident>) {
        if let Some(p) = from {
            if p.key != self.prog_name {
                self.error(
                    "C18",
                    p.span,
                    format!(
                        "program '{}' is not available: a run loads one program (spec §1)",
                        p.text
                    ),
                );
            }
        }
    }

    /// Evaluates a constant expression: a literal, a signed number, or an earlier constant.
    fn const_value(&mut self, e: &mut Expr) -> Option<(Type, Option<i64>)> {
        let r = match &mut e.kind {
            ExprKind::Int(v) => Some((Type::Integer, Some(*v))),
            ExprKind::Real(_) => Some((Type::Real, None)),
            ExprKind::Str(s) => Some((Type::String(s.chars().count().max(1) as u32), None)),
            ExprKind::Bool(_) => Some((Type::Boolean, None)),
            ExprKind::Paren(inner) => self.const_value(inner),
            ExprKind::Unary(op @ (UnOp::Neg | UnOp::Plus), inner) => {
                let neg = *op == UnOp::Neg;
                match self.const_value(inner) {
                    Some((Type::Integer, v)) => {
                        Some((Type::Integer, v.map(|x| if neg { -x } else { x })))
                    }
                    Some((Type::Real, _)) => Some((Type::Real, None)),
                    _ => None,
                }
            }
            ExprKind::Name { ident, res } => {
                if let Some((Res::Const(i), _)) = self.globals.get(&ident.key) {
                    *res = Res::Const(*i);
                    Some(self.consts[*i].clone())
                } else if let Some(p) = tables::predef(&ident.key) {
                    *res = Res::Predef(p);
                    let info = p.info();
                    Some((
                        info.ty(),
                        match info.value {
                            PredefValue::Int(v) => Some(v),
                            PredefValue::Str(_) => None,
                        },
                    ))
                } else {
                    None
                }
            }
            _ => None,
        };
        if let Some((t, _)) = &r {
            e.ty = t.clone();
        }
        r
    }

    fn run(&mut self, prog: &mut Program, file_stem: Option<&str>) {
        if let Some(stem) = file_stem {
            if !stem.eq_ignore_ascii_case(&prog.name.text) {
                self.error_hint(
                    "C15",
                    prog.name.span,
                    format!(
                        "program '{}' must be in a file named '{}.pdl', not '{stem}'",
                        prog.name.text, prog.name.text
                    ),
                    format!("rename the file or write 'PROGRAM {stem}'"),
                );
            }
        }
        for (a, sp) in &prog.attrs {
            if let Attr::ProgArm(n) = a {
                if !(1..=4).contains(n) {
                    self.error(
                        "C7",
                        *sp,
                        format!("PROG_ARM = {n} is out of range (1 to 4)"),
                    );
                }
            }
            if let Attr::Stack(n) = a {
                if *n < 1 {
                    self.error("C7", *sp, format!("STACK = {n} must be positive"));
                }
            }
        }
        for (p, sp) in &prog.imports {
            if !p.eq_ignore_ascii_case(&prog.name.text) {
                self.error(
                    "C18",
                    *sp,
                    format!("IMPORT '{p}': program '{p}' is not available: a run loads one program (spec §1)"),
                );
            }
        }
        // Types: names first (fields may refer to later types), then fields.
        for (i, td) in prog.types.iter().enumerate() {
            if self.type_names.contains_key(&td.name.key) || self.clash(&td.name) {
                if self.type_names.contains_key(&td.name.key) {
                    self.error(
                        "C5",
                        td.name.span,
                        format!("type '{}' is already declared", td.name.text),
                    );
                }
                continue;
            }
            self.type_names.insert(td.name.key.clone(), i);
        }
        self.types = prog
            .types
            .iter()
            .map(|td| TypeInfo {
                kind: td.kind,
                fields: Vec::new(),
            })
            .collect();
        for (i, td) in prog.types.iter_mut().enumerate() {
            let mut seen: HashMap<String, Span> = HashMap::new();
            for f in &mut td.fields {
                if let Some(sp) = seen.get(&f.name.key) {
                    let line = sp.line;
                    self.error(
                        "C5",
                        f.name.span,
                        format!("field '{}' is already declared (line {line})", f.name.text),
                    );
                    continue;
                }
                seen.insert(f.name.key.clone(), f.name.span);
                f.resolved = if f.predefined {
                    match tables::sysvar(&f.name.key) {
                        Some(id) if id.info().node_field || f.name.key == "$LIN_SPD" => {
                            let t = id.info().ty.ty();
                            if let (Type::JointPos(_), TypeExprKind::JointPos(Some(a))) =
                                (&t, &f.ty.kind)
                            {
                                Type::JointPos(Some(*a as u32))
                            } else {
                                t
                            }
                        }
                        _ => {
                            self.error(
                                "C6",
                                f.name.span,
                                format!("'{}' is not a predefined node field ($MAIN_POS, $MAIN_JNTP, $LIN_SPD)", f.name.text),
                            );
                            Type::Error
                        }
                    }
                } else {
                    self.resolve_type(&f.ty)
                };
                self.types[i].fields.push((
                    f.name.key.clone(),
                    f.name.text.clone(),
                    f.resolved.clone(),
                ));
            }
        }
        // Constants.
        for (i, cd) in prog.consts.iter_mut().enumerate() {
            let v = self.const_value(&mut cd.value);
            let v = v.unwrap_or_else(|| {
                self.error(
                    "C13",
                    cd.value.span,
                    format!("the value of constant '{}' must be a literal (a number, string or TRUE/FALSE)", cd.name.text),
                );
                (Type::Error, None)
            });
            self.consts.push(v);
            if !self.clash(&cd.name) {
                self.globals
                    .insert(cd.name.key.clone(), (Res::Const(i), cd.name.span));
            }
        }
        // Variables.
        for (i, vd) in prog.vars.iter_mut().enumerate() {
            vd.resolved = self.resolve_type(&vd.ty);
            self.global_tys.push(vd.resolved.clone());
            self.exported(&vd.exported_from);
            if !self.clash(&vd.name) {
                self.globals
                    .insert(vd.name.key.clone(), (Res::Global(i), vd.name.span));
            }
        }
        // Routines: a prototype followed by its definition is one routine.
        for (i, r) in prog.routines.iter_mut().enumerate() {
            for p in &mut r.params {
                p.resolved = self.resolve_type(&p.ty);
            }
            r.ret_resolved = match &r.ret {
                Some(t) => self.resolve_type(t),
                None => Type::Void,
            };
            self.exported(&r.exported_from);
            self.routines.push(Sig {
                name: r.name.text.clone(),
                params: r.params.iter().map(|p| p.resolved.clone()).collect(),
                ret: r.ret_resolved.clone(),
            });
            if !self.clash(&r.name) {
                self.globals
                    .insert(r.name.key.clone(), (Res::Routine(i), r.name.span));
            }
        }
        conditions_in(&prog.body, &mut self.conditions);
        for r in &prog.routines {
            if let Some(b) = &r.body {
                conditions_in(b, &mut self.conditions);
            }
        }
        // Routine bodies.
        for i in 0..prog.routines.len() {
            let mut r = std::mem::replace(&mut prog.routines[i], placeholder_routine());
            self.routine_body(i, &mut r);
            prog.routines[i] = r;
        }
        // The main body.
        self.routine = None;
        self.ret = Type::Void;
        self.locals.clear();
        let mut body = std::mem::take(&mut prog.body);
        self.block(&mut body, prog.cycle_start);
        prog.body = body;
        if let Some(e) = &prog.end_name {
            if e.key != prog.name.key {
                self.error_hint(
                    "C3",
                    e.span,
                    format!(
                        "'END {}' does not match 'PROGRAM {}'",
                        e.text, prog.name.text
                    ),
                    format!("write 'END {}'", prog.name.text),
                );
            }
        }
        // W3: variables never referred to.
        for (i, vd) in prog.vars.iter().enumerate() {
            let registered =
                matches!(self.globals.get(&vd.name.key), Some((Res::Global(g), _)) if *g == i);
            if registered && !self.used.contains(&VarKey::Global(i)) && vd.exported_from.is_none() {
                self.warn(
                    "W3",
                    vd.name.span,
                    format!("variable '{}' is declared but never used", vd.name.text),
                );
            }
        }
        for (ri, r) in prog.routines.iter().enumerate() {
            for (li, vd) in r.locals.iter().enumerate() {
                if !self.used.contains(&VarKey::Local(ri, li))
                    && !self.shadowed_locals.contains(&(ri, li))
                {
                    self.warn(
                        "W3",
                        vd.name.span,
                        format!(
                            "variable '{}' of routine '{}' is declared but never used",
                            vd.name.text, r.name.text
                        ),
                    );
                }
            }
        }
    }

    fn routine_body(&mut self, i: usize, r: &mut Routine) {
        self.routine = Some(i);
        self.ret = r.ret_resolved.clone();
        self.locals.clear();
        self.local_tys.clear();
        self.params = r.params.iter().map(|p| p.resolved.clone()).collect();
        for (k, p) in r.params.iter().enumerate() {
            if self.locals.contains_key(&p.name.key) {
                self.error(
                    "C5",
                    p.name.span,
                    format!("parameter '{}' is already declared", p.name.text),
                );
                continue;
            }
            self.clash_predefined(&p.name);
            self.spellings
                .insert(p.name.key.clone(), p.name.text.clone());
            self.locals.insert(
                p.name.key.clone(),
                (
                    Res::Param {
                        routine: i,
                        slot: k,
                    },
                    p.resolved.clone(),
                ),
            );
        }
        for (k, vd) in r.locals.iter_mut().enumerate() {
            vd.resolved = self.resolve_type(&vd.ty);
            self.local_tys.push(vd.resolved.clone());
            if self.locals.contains_key(&vd.name.key) {
                self.error(
                    "C5",
                    vd.name.span,
                    format!(
                        "'{}' is already declared in routine '{}'",
                        vd.name.text, r.name.text
                    ),
                );
                continue;
            }
            self.clash_predefined(&vd.name);
            self.spellings
                .insert(vd.name.key.clone(), vd.name.text.clone());
            self.locals.insert(
                vd.name.key.clone(),
                (
                    Res::Local {
                        routine: i,
                        slot: k,
                    },
                    vd.resolved.clone(),
                ),
            );
        }
        self.saw_return_value = false;
        if let Some(mut body) = r.body.take() {
            self.block(&mut body, None);
            r.body = Some(body);
            if r.ret_resolved != Type::Void && !r.ret_resolved.is_error() && !self.saw_return_value
            {
                self.error(
                    "C12",
                    r.name.span,
                    format!("function '{}' never returns a value", r.name.text),
                );
            }
        }
        if let Some(e) = &r.end_name {
            if e.key != r.name.key {
                self.error_hint(
                    "C3",
                    e.span,
                    format!("'END {}' does not match 'ROUTINE {}'", e.text, r.name.text),
                    format!("write 'END {}'", r.name.text),
                );
            }
        }
        self.routine = None;
    }

    // ---- statements ----------------------------------------------------------------------

    /// Checks a block; `loop_from` is where a repeating block restarts (for W2).
    fn block(&mut self, stmts: &mut [Stmt], loop_from: Option<usize>) {
        for s in stmts.iter_mut() {
            self.stmt(s);
        }
        for (i, s) in stmts.iter().enumerate() {
            let StmtKind::Move(m) = &s.kind else { continue };
            if !m.fly {
                continue;
            }
            if !m.advance {
                self.diags.push(
                    Diagnostic::warning(
                        "W2",
                        s.span,
                        "MOVEFLY without ADVANCE ends at the fly-start point: only an immediately following motion blends",
                    )
                    .with_hint("write 'MOVEFLY … ADVANCE'"),
                );
                continue;
            }
            let later = stmts[i + 1..].iter().any(may_move)
                || loop_from.is_some_and(|k| stmts[k.min(i)..i].iter().any(may_move) || k <= i);
            if !later {
                self.warn(
                    "W2",
                    s.span,
                    "no motion follows this MOVEFLY: it stops at its target (no blend)",
                );
            }
        }
    }

    fn nested(&mut self, stmts: &mut [Stmt], looping: bool) {
        if looping {
            self.loops += 1;
        }
        self.block(stmts, looping.then_some(0));
        if looping {
            self.loops -= 1;
        }
    }

    fn want(&mut self, e: &mut Expr, t: &Type, what: &str) {
        let got = self.expr(e);
        if !t.accepts(&got) {
            let mut d = Diagnostic::error(
                "C7",
                e.span,
                format!(
                    "{what} must be {}, found {}",
                    self.type_name(t),
                    self.type_name(&got)
                ),
            );
            if *t == Type::Integer && got == Type::Real {
                d = d.with_hint("convert with ROUND(…) or TRUNC(…)");
            }
            self.diags.push(d);
        }
    }

    fn want_bool(&mut self, e: &mut Expr, what: &str) {
        self.want(e, &Type::Boolean, what);
    }

    fn stmt(&mut self, s: &mut Stmt) {
        if self.in_handler
            && !matches!(
                s.kind,
                StmtKind::Assign { .. }
                    | StmtKind::Call { .. }
                    | StmtKind::EnableCondition { .. }
                    | StmtKind::Signal(_)
            )
        {
            self.error(
                "C2",
                s.span,
                "a condition handler's actions are assignments, calls, ENABLE/DISABLE CONDITION and SIGNAL",
            );
            return;
        }
        let span = s.span;
        match &mut s.kind {
            StmtKind::Assign { target, value } => self.assign(target, value),
            StmtKind::Call { callee, args, res } => {
                *res = self.call(callee, args, span, true).0;
            }
            StmtKind::If { cond, then, els } => {
                self.want_bool(cond, "the IF condition");
                self.nested(then, false);
                if let Some(e) = els {
                    self.nested(e, false);
                }
            }
            StmtKind::While { cond, body } => {
                self.want_bool(cond, "the WHILE condition");
                self.nested(body, true);
            }
            StmtKind::Repeat { body, cond } => {
                self.nested(body, true);
                self.want_bool(cond, "the UNTIL condition");
            }
            StmtKind::For {
                var,
                from,
                to,
                body,
                ..
            } => {
                let t = self.expr(var);
                let key = match &var.kind {
                    ExprKind::Name { ident, res } => {
                        match res {
                            Res::Global(_) | Res::Local { .. } | Res::Param { .. } => {
                                if t != Type::Integer && !t.is_error() {
                                    self.error(
                                        "C7",
                                        var.span,
                                        format!(
                                            "the FOR variable '{}' must be INTEGER, found {}",
                                            ident.text,
                                            self.type_name(&t)
                                        ),
                                    );
                                }
                            }
                            Res::Unresolved => {}
                            _ => self.error(
                                "C8",
                                var.span,
                                format!(
                                    "'{}' is not a variable; FOR needs an INTEGER variable",
                                    ident.text
                                ),
                            ),
                        }
                        if self.for_vars.contains(&ident.key) {
                            self.error(
                                "C8",
                                var.span,
                                format!(
                                    "'{}' is already the variable of an enclosing FOR",
                                    ident.text
                                ),
                            );
                        }
                        Some(ident.key.clone())
                    }
                    _ => None,
                };
                self.want(from, &Type::Integer, "the FOR start");
                self.want(to, &Type::Integer, "the FOR end");
                if let Some(k) = &key {
                    self.for_vars.push(k.clone());
                }
                self.nested(body, true);
                if key.is_some() {
                    self.for_vars.pop();
                }
            }
            StmtKind::Select { expr, cases, els } => {
                self.want(expr, &Type::Integer, "the SELECT value");
                let mut seen: HashMap<i64, u32> = HashMap::new();
                for c in cases.iter_mut() {
                    for l in &mut c.labels {
                        match self.const_value(l) {
                            Some((Type::Integer, Some(v))) => {
                                if let Some(line) = seen.get(&v) {
                                    self.error(
                                        "C13",
                                        l.span,
                                        format!("duplicate CASE label {v} (first at line {line})"),
                                    );
                                } else {
                                    seen.insert(v, l.span.line);
                                }
                            }
                            Some((t, _)) => self.error(
                                "C7",
                                l.span,
                                format!(
                                    "a CASE label must be an INTEGER constant, found {}",
                                    self.type_name(&t)
                                ),
                            ),
                            None => {
                                self.expr(l);
                                self.error(
                                    "C13",
                                    l.span,
                                    "a CASE label must be a constant (a literal or a CONST)",
                                );
                            }
                        }
                    }
                    self.nested(&mut c.body, false);
                }
                if let Some(e) = els {
                    self.nested(e, false);
                }
            }
            StmtKind::WaitFor(e) => self.want_bool(e, "the WAIT FOR condition"),
            StmtKind::Delay(e) => {
                let t = self.expr(e);
                if !Type::Integer.accepts(&t) {
                    self.error_hint(
                        "C7",
                        e.span,
                        format!(
                            "DELAY takes INTEGER milliseconds, found {}",
                            self.type_name(&t)
                        ),
                        "e.g. DELAY 500, or DELAY ROUND(x)",
                    );
                }
            }
            StmtKind::Pause
            | StmtKind::CancelAll
            | StmtKind::Lock
            | StmtKind::Unlock
            | StmtKind::Resume => {}
            StmtKind::WaitSem(e) | StmtKind::Signal(e) | StmtKind::CancelSem(e) => {
                self.want(e, &Type::Semaphore, "the operand");
            }
            StmtKind::Hand { action, hand, arm } => {
                let word = match action {
                    HandAction::Open => "OPEN",
                    HandAction::Close => "CLOSE",
                    HandAction::Relax => "RELAX",
                };
                match hand {
                    Some(h) => {
                        self.want(h, &Type::Integer, "the hand number");
                        if let ExprKind::Int(n) = h.kind {
                            if !(1..=2).contains(&n) {
                                self.error(
                                    "C7",
                                    h.span,
                                    format!("hand {n} does not exist (hands 1 and 2)"),
                                );
                            }
                        }
                    }
                    None if self.lenient => {
                        self.warn(
                            "W5",
                            span,
                            format!("{word} HAND without a hand number: hand 1 assumed"),
                        );
                        *hand = Some(Box::new(Expr {
                            kind: ExprKind::Int(1),
                            span,
                            ty: Type::Integer,
                        }));
                    }
                    None => self.error_hint(
                        "C16",
                        span,
                        format!("{word} HAND needs a hand number, e.g. '{word} HAND 1'"),
                        "--lenient assumes hand 1",
                    ),
                }
                if let Some(a) = arm {
                    self.arm(a);
                }
            }
            StmtKind::Move(m) => self.motion(m, span),
            StmtKind::Condition { number, whens, .. } => {
                let t = self.expr(number);
                if !matches!(number.kind, ExprKind::Int(_)) && !t.is_error() {
                    self.error(
                        "C7",
                        number.span,
                        "a CONDITION number must be an INTEGER literal",
                    );
                }
                for w in whens.iter_mut() {
                    if let Trigger::Expr(e) = &mut w.trigger {
                        self.want_bool(e, "the WHEN condition");
                    }
                    let saved = self.in_handler;
                    self.in_handler = true;
                    self.block(&mut w.body, None);
                    self.in_handler = saved;
                }
            }
            StmtKind::EnableCondition { number, .. } => self.condition_ref(number),
            StmtKind::Write { lun, items } => {
                if let Some(l) = lun {
                    self.expr(l);
                    let ok = matches!(&l.kind, ExprKind::Name { res: Res::Predef(p), .. } if p.info().group == Some(Group::Lun));
                    if !ok && !l.ty.is_error() {
                        self.error("C7", l.span, "WRITE's unit must be LUN_CRT or LUN_TP");
                    }
                }
                for it in items {
                    let t = self.expr(it);
                    if !matches!(
                        t,
                        Type::Integer
                            | Type::Real
                            | Type::Boolean
                            | Type::String(_)
                            | Type::Vector
                            | Type::Position
                            | Type::JointPos(_)
                            | Type::Error
                            | Type::Unknown
                    ) {
                        self.error(
                            "C7",
                            it.span,
                            format!("WRITE cannot print {}", self.type_name(&t)),
                        );
                    }
                }
            }
            StmtKind::Pulse { target, ms } => {
                let t = self.target(target);
                if !Type::Boolean.accepts(&t) {
                    self.error(
                        "C7",
                        target.span,
                        format!(
                            "PULSE needs a BOOLEAN output such as $DOUT[n], found {}",
                            self.type_name(&t)
                        ),
                    );
                }
                self.want(ms, &Type::Integer, "the PULSE duration (ms)");
            }
            StmtKind::Return(v) => {
                let ret = self.ret.clone();
                match (v, &ret) {
                    (Some(e), Type::Void) => {
                        self.expr(e);
                        let msg = if self.routine.is_some() {
                            "a procedure returns no value: write RETURN alone"
                        } else {
                            "the main program returns no value: write RETURN alone"
                        };
                        self.error("C12", e.span, msg);
                    }
                    (Some(e), t) => {
                        self.saw_return_value = true;
                        let t = t.clone();
                        self.want(e, &t, "the returned value");
                    }
                    (None, Type::Void) => {}
                    (None, t) => {
                        let name = self
                            .routine
                            .map(|i| self.routines[i].name.clone())
                            .unwrap_or_default();
                        self.error(
                            "C12",
                            span,
                            format!(
                                "function '{name}' must return a value of type {}: RETURN (value)",
                                self.type_name(t)
                            ),
                        );
                    }
                }
            }
            StmtKind::ExitCycle => {
                if !self.has_cycle || self.routine.is_some() {
                    self.error(
                        "C2",
                        span,
                        "EXIT CYCLE outside the CYCLE of the main program",
                    );
                }
            }
            StmtKind::Break | StmtKind::Continue => {
                if self.loops == 0 {
                    self.error("C2", span, "BREAK/CONTINUE outside a loop");
                }
            }
            StmtKind::Attach { arm, .. } => self.arm(arm),
        }
    }

    fn arm(&mut self, a: &mut Expr) {
        self.want(a, &Type::Integer, "the arm number");
        if let ExprKind::Int(n) = a.kind {
            if !(1..=4).contains(&n) {
                self.error(
                    "C7",
                    a.span,
                    format!("arm {n} does not exist (arms 1 to 4)"),
                );
            }
        }
    }

    fn condition_ref(&mut self, number: &mut Expr) {
        self.want(number, &Type::Integer, "the condition number");
        if let ExprKind::Int(n) = number.kind {
            if !self.conditions.contains(&n) {
                self.error(
                    "C4",
                    number.span,
                    format!("CONDITION[{n}] is not defined in this program"),
                );
            }
        }
    }

    fn motion(&mut self, m: &mut Move, span: Span) {
        if self.nohold {
            self.error("C14", span, "a NOHOLD program may not move an arm");
        }
        if m.alias {
            self.warn("W1", span, "MOVEALONG is an alias: write 'MOVE ALONG'");
        }
        if let Some(a) = &mut m.arm {
            self.arm(a);
        }
        let circular = m.trajectory == Some(Trajectory::Circular);
        match &mut m.dest {
            Dest::To { target, via } => {
                self.destination(target, "MOVE TO");
                match via {
                    Some(v) => {
                        self.destination(v, "VIA");
                        if !circular {
                            self.error_hint(
                                "C10",
                                v.span,
                                "VIA is only for CIRCULAR moves",
                                "write 'MOVE CIRCULAR TO … VIA …'",
                            );
                        }
                    }
                    None if circular => self.error_hint(
                        "C10",
                        target.span,
                        "a CIRCULAR move needs a VIA point",
                        "write 'MOVE CIRCULAR TO destination VIA point'",
                    ),
                    None => {}
                }
            }
            other => {
                if circular {
                    self.error("C10", span, "CIRCULAR takes 'TO destination VIA point'");
                }
                match other {
                    Dest::Near { target, by } => {
                        self.destination(target, "MOVE NEAR");
                        self.want(by, &Type::Real, "the NEAR distance (mm)");
                    }
                    Dest::Away(d) => self.want(d, &Type::Real, "the AWAY distance (mm)"),
                    Dest::Relative { by, .. } => {
                        self.want(by, &Type::Vector, "the RELATIVE displacement")
                    }
                    Dest::About { axis, angle, .. } => {
                        self.want(axis, &Type::Vector, "the ABOUT axis");
                        self.want(angle, &Type::Real, "the ABOUT angle (degrees)");
                    }
                    Dest::Along { path, from, to } => {
                        let t = self.expr(path);
                        if !matches!(t, Type::Path(_)) && !t.is_error() {
                            self.error(
                                "C7",
                                path.span,
                                format!("ALONG needs a PATH, found {}", self.type_name(&t)),
                            );
                        }
                        if let Some(f) = from {
                            self.want(f, &Type::Integer, "the first node");
                        }
                        if let Some(t) = to {
                            // `pth[i]` shares one expression for both ends.
                            if from.as_ref().map(|f| f.span) != Some(t.span) {
                                self.want(t, &Type::Integer, "the last node");
                            } else {
                                t.ty = Type::Integer;
                            }
                        }
                    }
                    Dest::To { .. } => {}
                }
            }
        }
        for w in &mut m.with {
            match w {
                WithItem::Set {
                    name,
                    span,
                    res,
                    value,
                } => {
                    let vt = self.expr(value);
                    match tables::sysvar(name) {
                        Some(id) => {
                            *res = Res::SysVar(id);
                            let info = id.info();
                            if !info.with {
                                self.error_hint(
                                    "C9",
                                    *span,
                                    format!("{name} cannot be set in a WITH clause"),
                                    "WITH takes the motion variables of spec §6 ($PROG_SPD_OVR, $LIN_SPD, $TERM_TYPE, …)",
                                );
                            } else {
                                let t = info.ty.ty();
                                if !t.accepts(&vt) {
                                    self.error(
                                        "C7",
                                        value.span,
                                        format!("{name} is {t}, found {}", self.type_name(&vt)),
                                    );
                                } else {
                                    self.group_check(info.group, name, value);
                                }
                            }
                        }
                        None => self.unknown_sysvar(name, *span),
                    }
                }
                WithItem::Condition(n) => self.condition_ref(n),
            }
        }
    }

    fn destination(&mut self, e: &mut Expr, what: &str) {
        let t = self.expr(e);
        if !t.is_destination() {
            self.error(
                "C7",
                e.span,
                format!(
                    "{what} needs a POSITION or JOINTPOS, found {}",
                    self.type_name(&t)
                ),
            );
        } else if let Type::Aggregate(n) = t {
            if n > MAX_AXES {
                self.error(
                    "C7",
                    e.span,
                    format!("a joint list has at most {MAX_AXES} values, found {n}"),
                );
            }
        }
    }

    /// C7 when an enum constant of one group goes to a variable of another.
    fn group_check(&mut self, target: Option<Group>, target_name: &str, value: &Expr) {
        let inner = match &value.kind {
            ExprKind::Paren(e) => e.as_ref(),
            _ => value,
        };
        if let ExprKind::Name {
            res: Res::Predef(p),
            ident,
        } = &inner.kind
        {
            let g = p.info().group;
            if g.is_some() && g != target {
                let owner = g.map_or("", Group::owner);
                self.error(
                    "C7",
                    value.span,
                    format!("{} is a value of {owner}, not of {target_name}", ident.text),
                );
            }
        }
    }

    fn assign(&mut self, target: &mut Expr, value: &mut Expr) {
        let tt = self.target(target);
        let vt = self.expr(value);
        if !tt.accepts(&vt) {
            let mut d = Diagnostic::error(
                "C7",
                value.span,
                format!(
                    "cannot assign {} to {}",
                    self.type_name(&vt),
                    self.type_name(&tt)
                ),
            );
            d = match (&tt, &vt) {
                (Type::Integer, Type::Real) => d.with_hint("convert with ROUND(…) or TRUNC(…)"),
                (Type::JointPos(_), Type::Position) => {
                    d.with_hint("convert with POS_TO_JNTP(position, jointpos)")
                }
                (Type::Position, Type::JointPos(_)) => {
                    d.with_hint("convert with JNTP_TO_POS(jointpos, position)")
                }
                _ => d,
            };
            self.diags.push(d);
            return;
        }
        if let ExprKind::SysVar {
            name,
            res: Res::SysVar(id),
        } = &target.kind
        {
            let name = name.clone();
            self.group_check(id.info().group, &name, value);
        }
    }

    /// Checks an assignment target; returns its type.
    fn target(&mut self, e: &mut Expr) -> Type {
        let t = self.expr(e);
        if t.is_error() {
            return t;
        }
        self.writable(e);
        t
    }

    /// C8 (or C7) when `e` cannot be written.
    fn writable(&mut self, e: &Expr) -> bool {
        match &e.kind {
            ExprKind::Name { ident, res } => match res {
                Res::Global(_) | Res::Local { .. } | Res::Param { .. } => {
                    if self.for_vars.contains(&ident.key) {
                        self.error(
                            "C8",
                            e.span,
                            format!("cannot assign to '{}' inside its FOR loop", ident.text),
                        );
                        return false;
                    }
                    true
                }
                Res::Const(_) | Res::Predef(_) => {
                    self.error(
                        "C8",
                        e.span,
                        format!("cannot assign to the constant '{}'", ident.text),
                    );
                    false
                }
                Res::Routine(_) | Res::Builtin(_) => {
                    self.error(
                        "C7",
                        e.span,
                        format!("'{}' is a routine, not a variable", ident.text),
                    );
                    false
                }
                _ => false,
            },
            ExprKind::SysVar { name, res } => {
                if let Res::SysVar(id) = res {
                    if id.info().readonly {
                        self.error("C8", e.span, format!("{name} is read-only"));
                        return false;
                    }
                }
                true
            }
            ExprKind::Index { base, .. } | ExprKind::Field { base, .. } => self.writable(base),
            _ => {
                self.error("C7", e.span, "only a variable can be assigned");
                false
            }
        }
    }

    // ---- expressions ---------------------------------------------------------------------

    fn lookup(&mut self, id: &Ident) -> Option<(Res, Type)> {
        if let Some((r, t)) = self.locals.get(&id.key) {
            let (r, t) = (*r, t.clone());
            if let Res::Local { routine, slot } = r {
                self.used.insert(VarKey::Local(routine, slot));
            }
            return Some((r, t));
        }
        if let Some((r, _)) = self.globals.get(&id.key) {
            let r = *r;
            let t = match r {
                Res::Global(i) => {
                    self.used.insert(VarKey::Global(i));
                    self.global_tys[i].clone()
                }
                Res::Const(i) => self.consts[i].0.clone(),
                Res::Routine(i) => self.routines[i].ret.clone(),
                _ => Type::Error,
            };
            return Some((r, t));
        }
        if let Some(p) = tables::predef(&id.key) {
            return Some((Res::Predef(p), p.info().ty()));
        }
        if let Some(b) = tables::builtin(&id.key) {
            return Some((Res::Builtin(b), Type::Void));
        }
        None
    }

    fn undeclared(&mut self, id: &Ident, what: &str) {
        if UNSUPPORTED_CONSTS.contains(&id.key.as_str()) {
            self.error(
                "C6",
                id.span,
                format!("'{}' is a controller constant outside the subset", id.text),
            );
            return;
        }
        let mut names: Vec<String> = Vec::new();
        for k in self.locals.keys() {
            names.push(k.clone());
        }
        for k in self.globals.keys() {
            names.push(k.clone());
        }
        names.sort();
        // Keep the suggestion in the declared spelling where there is one.
        let mut best = nearest(&id.key, names.iter().map(String::as_str)).map(str::to_string);
        if best.is_none() && id.key.len() >= 4 {
            let pre: Vec<&str> = PREDEFS
                .iter()
                .map(|p| p.name)
                .chain(BUILTINS.iter().map(|b| b.name))
                .collect();
            best = nearest(&id.key, pre.iter().copied()).map(str::to_string);
        }
        let msg = match best {
            Some(b) => format!(
                "undeclared {what} '{}' (did you mean '{}'?)",
                id.text,
                self.spelling(&b)
            ),
            None => format!("undeclared {what} '{}'", id.text),
        };
        self.error("C4", id.span, msg);
    }

    /// The declared spelling of an upper-case key (as written at its declaration), else the
    /// key itself.
    fn spelling(&self, key: &str) -> String {
        self.spellings
            .get(key)
            .cloned()
            .unwrap_or_else(|| key.to_string())
    }

    fn unknown_sysvar(&mut self, name: &str, span: Span) {
        if UNSUPPORTED_SYSVARS.contains(&name) {
            self.error(
                "C6",
                span,
                format!("{name} is not supported by this interpreter (spec §7)"),
            );
            return;
        }
        let names: Vec<&str> = tables::SYSVARS
            .iter()
            .filter(|s| !s.node_field)
            .map(|s| s.name)
            .collect();
        match nearest(name, names) {
            Some(n) => self.error(
                "C6",
                span,
                format!("unknown predefined variable {name} (did you mean {n}?)"),
            ),
            None => self.error("C6", span, format!("unknown predefined variable {name}")),
        }
    }

    /// Types an expression (and everything in it), records the type in it and returns it.
    fn expr(&mut self, e: &mut Expr) -> Type {
        let preset_error = e.ty == Type::Error;
        let t = self.expr_kind(e);
        let t = if preset_error { Type::Error } else { t };
        e.ty = t.clone();
        t
    }

    fn expr_kind(&mut self, e: &mut Expr) -> Type {
        let span = e.span;
        match &mut e.kind {
            ExprKind::Int(_) => Type::Integer,
            ExprKind::Real(_) => Type::Real,
            ExprKind::Str(s) => Type::String(s.chars().count().max(1) as u32),
            ExprKind::Bool(_) => Type::Boolean,
            ExprKind::Paren(inner) => self.expr(inner),
            ExprKind::Aggregate(items) => {
                for it in items.iter_mut() {
                    let t = self.expr(it);
                    if !t.is_numeric() {
                        self.error(
                            "C7",
                            it.span,
                            format!("a joint list holds numbers, found {}", self.type_name(&t)),
                        );
                    }
                }
                Type::Aggregate(items.len() as u32)
            }
            ExprKind::Name { ident, res } => {
                let ident = ident.clone();
                match self.lookup(&ident) {
                    Some((r, t)) => {
                        *res = r;
                        match r {
                            Res::Routine(i) => {
                                let sig = self.routines[i].clone();
                                if sig.ret == Type::Void {
                                    self.error(
                                        "C11",
                                        span,
                                        format!("procedure '{}' has no value", ident.text),
                                    );
                                    Type::Error
                                } else if !sig.params.is_empty() {
                                    self.error(
                                        "C11",
                                        span,
                                        format!(
                                            "'{}' takes {} argument(s), found 0",
                                            ident.text,
                                            sig.params.len()
                                        ),
                                    );
                                    sig.ret
                                } else {
                                    t
                                }
                            }
                            Res::Builtin(b) => {
                                let info = b.info();
                                if info.ret == Ret::None {
                                    self.error(
                                        "C11",
                                        span,
                                        format!("built-in procedure {} has no value", info.name),
                                    );
                                    Type::Error
                                } else if info.min > 0 {
                                    self.error(
                                        "C11",
                                        span,
                                        format!(
                                            "{} takes {} argument(s), found 0",
                                            info.name, info.min
                                        ),
                                    );
                                    Type::Error
                                } else {
                                    self.builtin_ret(b, &[])
                                }
                            }
                            _ => t,
                        }
                    }
                    None => {
                        self.undeclared(&ident, "identifier");
                        Type::Error
                    }
                }
            }
            ExprKind::SysVar { name, res } => match tables::sysvar(name) {
                Some(id) => {
                    *res = Res::SysVar(id);
                    let info = id.info();
                    if info.node_field {
                        self.error(
                            "C6",
                            span,
                            format!("{name} is a PATH node field, not a variable"),
                        );
                        Type::Error
                    } else if info.indexed {
                        self.error_hint(
                            "C7",
                            span,
                            format!("{name} needs an index"),
                            format!("e.g. {name}[1]"),
                        );
                        Type::Error
                    } else {
                        info.ty.ty()
                    }
                }
                None => {
                    let n = name.clone();
                    self.unknown_sysvar(&n, span);
                    Type::Error
                }
            },
            ExprKind::Index { base, indices } => {
                // An indexed predefined variable: $DIN[i].
                let bt = if let ExprKind::SysVar { name, res } = &mut base.kind {
                    match tables::sysvar(name) {
                        Some(id) if id.info().indexed => {
                            *res = Res::SysVar(id);
                            let t = id.info().ty.ty();
                            base.ty = t.clone();
                            if indices.len() != 1 {
                                self.error(
                                    "C7",
                                    span,
                                    format!("{name} takes one index, found {}", indices.len()),
                                );
                            }
                            for ix in indices.iter_mut() {
                                self.want(ix, &Type::Integer, "an index");
                                if let ExprKind::Int(n) = ix.kind {
                                    if n < 1 {
                                        self.error(
                                            "C7",
                                            ix.span,
                                            format!("{name}[{n}]: indices start at 1"),
                                        );
                                    }
                                }
                            }
                            return t;
                        }
                        _ => self.expr(base),
                    }
                } else {
                    self.expr(base)
                };
                for ix in indices.iter_mut() {
                    self.want(ix, &Type::Integer, "an index");
                }
                match bt {
                    Type::Array(a) => {
                        let (el, dims) = *a;
                        if dims.len() != indices.len() {
                            self.error(
                                "C7",
                                span,
                                format!(
                                    "the array has {} dimension(s), found {} index(es)",
                                    dims.len(),
                                    indices.len()
                                ),
                            );
                        }
                        el
                    }
                    Type::JointPos(_) if indices.len() == 1 => Type::Real,
                    Type::NodeList(i) if indices.len() == 1 => Type::Node(i),
                    t if t.is_error() => Type::Error,
                    t => {
                        self.error(
                            "C7",
                            span,
                            format!("{} cannot be indexed", self.type_name(&t)),
                        );
                        Type::Error
                    }
                }
            }
            ExprKind::Field { base, field } => {
                let bt = self.expr(base);
                let key = field.key.trim_start_matches('$').to_string();
                match &bt {
                    Type::Record(i) | Type::Node(i) => {
                        let i = *i;
                        let found = self.types[i]
                            .fields
                            .iter()
                            .find(|(k, _, _)| *k == field.key || k.trim_start_matches('$') == key)
                            .map(|(_, _, t)| t.clone());
                        match found {
                            Some(t) => t,
                            None => {
                                let names: Vec<String> = self.types[i]
                                    .fields
                                    .iter()
                                    .map(|(_, s, _)| s.clone())
                                    .collect();
                                let msg =
                                    match nearest(&field.key, names.iter().map(String::as_str)) {
                                        Some(n) => format!(
                                            "no field '{}' in {} (did you mean '{n}'?)",
                                            field.text,
                                            self.type_name(&bt)
                                        ),
                                        None => format!(
                                            "no field '{}' in {}",
                                            field.text,
                                            self.type_name(&bt)
                                        ),
                                    };
                                self.error("C4", field.span, msg);
                                Type::Error
                            }
                        }
                    }
                    Type::Path(i) if key == "NODE" => Type::NodeList(*i),
                    Type::ArmData => match ARM_DATA_FIELDS.iter().find(|(n, _)| *n == key) {
                        Some((_, t)) => t.ty(),
                        None => {
                            self.error("C6", field.span, format!("$ARM_DATA has no field '{}' (CAL_SYS, ARM_OVR, ARM_SPD_OVR, ARM_ACC_OVR, ARM_DEC_OVR)", field.text));
                            Type::Error
                        }
                    },
                    Type::XtndPos(_) if key == "POS" => Type::Position,
                    Type::XtndPos(_) if key == "AUX" => {
                        Type::Array(Box::new((Type::Real, vec![MAX_AXES])))
                    }
                    t if t.is_error() => Type::Error,
                    t => {
                        self.error(
                            "C7",
                            field.span,
                            format!("{} has no field '{}'", self.type_name(t), field.text),
                        );
                        Type::Error
                    }
                }
            }
            ExprKind::Call { callee, args, res } => {
                let callee = callee.clone();
                let (r, t) = self.call(&callee, args, span, false);
                *res = r;
                t
            }
            ExprKind::Unary(op, inner) => {
                let t = self.expr(inner);
                let op = *op;
                match (op, &t) {
                    (_, t) if t.is_error() => Type::Error,
                    (UnOp::Not, Type::Boolean) => Type::Boolean,
                    (UnOp::Not, Type::Integer) => Type::Integer,
                    (UnOp::Neg | UnOp::Plus, Type::Integer | Type::Real | Type::Vector) => {
                        t.clone()
                    }
                    _ => {
                        let sym = match op {
                            UnOp::Not => "NOT",
                            UnOp::Neg => "-",
                            UnOp::Plus => "+",
                        };
                        self.error(
                            "C7",
                            span,
                            format!("'{sym}' does not apply to {}", self.type_name(&t)),
                        );
                        Type::Error
                    }
                }
            }
            ExprKind::Binary(op, l, r) => {
                let op = *op;
                let chained = op.is_comparison()
                    && matches!(&l.kind, ExprKind::Binary(o, ..) if o.is_comparison());
                let lt = self.expr(l);
                let rt = self.expr(r);
                if chained {
                    return Type::Error;
                }
                self.binary(op, &lt, &rt, span, l, r)
            }
        }
    }

    fn binary(&mut self, op: BinOp, lt: &Type, rt: &Type, span: Span, l: &Expr, r: &Expr) -> Type {
        use Type::*;
        if lt.is_error() || rt.is_error() {
            return if op.is_comparison() { Boolean } else { Error };
        }
        let num = |t: &Type| matches!(t, Integer | Real);
        let res = match op {
            BinOp::Add | BinOp::Sub => match (lt, rt) {
                (Integer, Integer) => Some(Integer),
                (a, b) if num(a) && num(b) => Some(Real),
                (Vector, Vector) => Some(Vector),
                _ => None,
            },
            BinOp::Mul => match (lt, rt) {
                (Integer, Integer) => Some(Integer),
                (a, b) if num(a) && num(b) => Some(Real),
                (Vector, b) if num(b) => Some(Vector),
                (a, Vector) if num(a) => Some(Vector),
                _ => None,
            },
            BinOp::Div => match (lt, rt) {
                (a, b) if num(a) && num(b) => Some(Real),
                (Vector, b) if num(b) => Some(Vector),
                _ => None,
            },
            BinOp::IntDiv | BinOp::Mod | BinOp::Shl | BinOp::Shr | BinOp::Rol | BinOp::Ror => {
                match (lt, rt) {
                    (Integer, Integer) => Some(Integer),
                    _ => None,
                }
            }
            BinOp::And | BinOp::Or | BinOp::Xor => match (lt, rt) {
                (Boolean, Boolean) => Some(Boolean),
                (Integer, Integer) => Some(Integer),
                _ => None,
            },
            BinOp::Compose => match (lt, rt) {
                (Position, Position) => Some(Position),
                _ => None,
            },
            BinOp::Eq | BinOp::Ne => match (lt, rt) {
                (a, b) if num(a) && num(b) => Some(Boolean),
                (Boolean, Boolean) => Some(Boolean),
                (String(_), String(_)) => Some(Boolean),
                _ => None,
            },
            BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge => match (lt, rt) {
                (a, b) if num(a) && num(b) => Some(Boolean),
                (String(_), String(_)) => Some(Boolean),
                _ => None,
            },
        };
        if let Some(t) = res {
            return t;
        }
        let mut d = Diagnostic::error(
            "C7",
            span,
            format!(
                "'{}' does not apply to {} and {}",
                op.symbol(),
                self.type_name(lt),
                self.type_name(rt)
            ),
        );
        let logic = matches!(op, BinOp::And | BinOp::Or | BinOp::Xor);
        if logic && (matches!(lt, Boolean) || matches!(rt, Boolean)) {
            d = d.with_hint("AND/OR/XOR bind tighter than comparisons: parenthesise each comparison, e.g. (a > 0) AND (b < 5)");
        } else if matches!(op, BinOp::IntDiv | BinOp::Mod) {
            d = d.with_hint("DIV and MOD take INTEGERs; '/' divides REALs");
        }
        let _ = (l, r);
        self.diags.push(d);
        if op.is_comparison() {
            Boolean
        } else {
            Error
        }
    }

    fn builtin_ret(&self, b: BuiltinId, args: &[Type]) -> Type {
        match b.info().ret {
            Ret::None => Type::Void,
            Ret::Int => Type::Integer,
            Ret::Real => Type::Real,
            Ret::Bool => Type::Boolean,
            Ret::Pos => Type::Position,
            Ret::Vec => Type::Vector,
            Ret::Jnt => Type::JointPos(None),
            Ret::SameAsFirst => args.first().cloned().unwrap_or(Type::Error),
            Ret::StrCat => {
                let n: u32 = args
                    .iter()
                    .map(|t| if let Type::String(n) = t { *n } else { 0 })
                    .sum();
                Type::String(n.clamp(1, MAX_STRING_LEN as u32))
            }
            Ret::Random => {
                if args.is_empty() {
                    Type::Real
                } else {
                    Type::Integer
                }
            }
        }
    }

    /// A call as a statement (`stmt`) or in an expression.
    fn call(
        &mut self,
        callee: &Ident,
        args: &mut Vec<Expr>,
        span: Span,
        stmt: bool,
    ) -> (Res, Type) {
        let found = self.lookup(callee);
        let Some((res, _)) = found else {
            for a in args.iter_mut() {
                self.expr(a);
            }
            self.undeclared(callee, "routine");
            return (Res::Unresolved, Type::Error);
        };
        match res {
            Res::Routine(i) => {
                let sig = self.routines[i].clone();
                if sig.params.len() != args.len() {
                    self.error(
                        "C11",
                        span,
                        format!(
                            "'{}' takes {} argument(s), found {}",
                            sig.name,
                            sig.params.len(),
                            args.len()
                        ),
                    );
                }
                for (k, a) in args.iter_mut().enumerate() {
                    let t = self.expr(a);
                    if let Some(p) = sig.params.get(k) {
                        if !p.accepts(&t) {
                            self.error(
                                "C11",
                                a.span,
                                format!(
                                    "argument {} of '{}' must be {}, found {}",
                                    k + 1,
                                    sig.name,
                                    self.type_name(p),
                                    self.type_name(&t)
                                ),
                            );
                        }
                    }
                }
                if stmt && sig.ret != Type::Void {
                    self.error_hint(
                        "C11",
                        span,
                        format!("'{}' is a function: its value must be used", sig.name),
                        "e.g. x := f(…)",
                    );
                }
                if !stmt && sig.ret == Type::Void {
                    self.error(
                        "C11",
                        span,
                        format!("procedure '{}' has no value", sig.name),
                    );
                    return (res, Type::Error);
                }
                (res, sig.ret)
            }
            Res::Builtin(b) => {
                let info = b.info();
                let mut tys = Vec::new();
                for a in args.iter_mut() {
                    tys.push(self.expr(a));
                }
                let n = args.len();
                if info.name == "POS" && n == 6 {
                    if self.lenient {
                        self.warn(
                            "W5",
                            span,
                            "POS without a configuration string: '' assumed (the nearest solution)",
                        );
                        args.push(Expr {
                            kind: ExprKind::Str(String::new()),
                            span,
                            ty: Type::String(1),
                        });
                        tys.push(Type::String(1));
                    } else {
                        self.error_hint(
                            "C17",
                            span,
                            "POS needs 7 arguments: x, y, z, e1, e2, e3 and the configuration string",
                            "add '' for the controller's nearest solution, e.g. POS(x, y, z, e1, e2, e3, '')",
                        );
                    }
                } else if n < info.min || n > info.max {
                    let want = if info.min == info.max {
                        info.min.to_string()
                    } else {
                        format!("{} to {}", info.min, info.max)
                    };
                    self.error(
                        "C11",
                        span,
                        format!("{} takes {want} argument(s), found {n}", info.name),
                    );
                }
                for (k, a) in args.iter().enumerate() {
                    if k >= info.max {
                        break;
                    }
                    let kind = info.arg(k);
                    if !kind.accepts(&tys[k]) {
                        self.error(
                            "C11",
                            a.span,
                            format!(
                                "argument {} of {} must be {}, found {}",
                                k + 1,
                                info.name,
                                kind.describe(),
                                self.type_name(&tys[k])
                            ),
                        );
                    } else if kind.is_out() && kind != Arg::AnyVar && !self.is_variable(a) {
                        self.error(
                            "C11",
                            a.span,
                            format!(
                                "argument {} of {} must be a variable (it is written)",
                                k + 1,
                                info.name
                            ),
                        );
                    } else if kind == Arg::AnyVar && !is_lvalue_shape(a) {
                        self.error(
                            "C11",
                            a.span,
                            format!("argument {} of {} must be a variable", k + 1, info.name),
                        );
                    }
                }
                if stmt && info.ret != Ret::None {
                    self.error_hint(
                        "C11",
                        span,
                        format!("{} is a function: its value must be used", info.name),
                        "e.g. x := f(…)",
                    );
                }
                if !stmt && info.ret == Ret::None {
                    self.error(
                        "C11",
                        span,
                        format!("built-in procedure {} has no value", info.name),
                    );
                    return (res, Type::Error);
                }
                let t = self.builtin_ret(b, &tys);
                (res, t)
            }
            _ => {
                for a in args.iter_mut() {
                    self.expr(a);
                }
                if stmt {
                    self.error_hint(
                        "C2",
                        span,
                        format!("'{}' is not a routine", callee.text),
                        format!("an assignment is '{} := value'", callee.text),
                    );
                } else {
                    self.error("C11", span, format!("'{}' is not a routine", callee.text));
                }
                (res, Type::Error)
            }
        }
    }

    /// Whether `e` is a variable (or a writable part of one), without reporting.
    fn is_variable(&self, e: &Expr) -> bool {
        match &e.kind {
            ExprKind::Name { res, .. } => {
                matches!(res, Res::Global(_) | Res::Local { .. } | Res::Param { .. })
            }
            ExprKind::SysVar {
                res: Res::SysVar(id),
                ..
            } => !id.info().readonly,
            ExprKind::Index { base, .. } | ExprKind::Field { base, .. } => self.is_variable(base),
            _ => false,
        }
    }
}

fn placeholder_routine() -> Routine {
    Routine {
        name: Ident {
            text: String::new(),
            key: String::new(),
            span: Span::default(),
        },
        params: Vec::new(),
        ret: None,
        ret_resolved: Type::Void,
        exported_from: None,
        locals: Vec::new(),
        body: None,
        end_name: None,
    }
}
