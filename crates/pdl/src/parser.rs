//! Recursive-descent parser for the grammar of spec §13. Line-oriented recovery: a syntax error
//! (C2) abandons the rest of its line only, so every line's first mistake is reported.

use crate::ast::*;
use crate::diag::{Diagnostic, Span};
use crate::lexer::{Tok, Token};
use crate::tables::is_reserved;
use crate::types::Type;

/// Deepest nesting of expressions or blocks before the parser gives up on a line (C2) instead
/// of exhausting the stack.
const MAX_DEPTH: u32 = 200;

/// A syntax error already recorded; the caller skips to the end of the line.
struct Fail;
type P<T> = Result<T, Fail>;

/// Words that end a block.
const BLOCK_END: &[&str] = &[
    "ELSE",
    "ENDIF",
    "ENDWHILE",
    "ENDFOR",
    "UNTIL",
    "CASE",
    "ENDSELECT",
    "END",
    "WHEN",
    "ENDCONDITION",
    "ENDMOVE",
];

/// Words that start a declaration section.
const DECL_START: &[&str] = &["CONST", "TYPE", "VAR", "ROUTINE", "IMPORT", "BEGIN"];

struct Parser<'t> {
    toks: &'t [Token],
    pos: usize,
    diags: Vec<Diagnostic>,
    depth: u32,
    /// The terminators that the enclosing constructs accept, innermost last.
    open: Vec<&'static [&'static str]>,
    /// Lines with a lexical error (C1): syntax errors there are not reported, they would only
    /// repeat it.
    lex_lines: std::collections::HashSet<u32>,
}

/// Parses a token list (from [`crate::lexer::lex`]) into a program, with the syntax
/// diagnostics. `None` when not even the `PROGRAM` line could be read.
pub(crate) fn parse(toks: &[Token]) -> (Option<Program>, Vec<Diagnostic>) {
    let mut p = Parser {
        toks,
        pos: 0,
        diags: Vec::new(),
        depth: 0,
        open: vec![&["END"]],
        lex_lines: toks
            .iter()
            .filter(|t| t.tok == Tok::Error)
            .map(|t| t.span.line)
            .collect(),
    };
    let prog = p.program();
    (prog, p.diags)
}

fn ident_of(t: &Token) -> Option<Ident> {
    match &t.tok {
        Tok::Word { upper, text } => Some(Ident {
            text: text.clone(),
            key: upper.clone(),
            span: t.span,
        }),
        _ => None,
    }
}

fn expr(kind: ExprKind, span: Span) -> Expr {
    Expr {
        kind,
        span,
        ty: Type::Unknown,
    }
}

impl Parser<'_> {
    // ---- token helpers -------------------------------------------------------------------

    fn peek(&self) -> &Token {
        &self.toks[self.pos.min(self.toks.len() - 1)]
    }
    fn peek_at(&self, k: usize) -> &Token {
        &self.toks[(self.pos + k).min(self.toks.len() - 1)]
    }
    fn bump(&mut self) -> Token {
        let t = self.peek().clone();
        if self.pos < self.toks.len() - 1 {
            self.pos += 1;
        }
        t
    }
    fn at_kw(&self, kw: &str) -> bool {
        self.peek().is_kw(kw)
    }
    fn at_sym(&self, s: &str) -> bool {
        self.peek().is_sym(s)
    }
    fn at_eol(&self) -> bool {
        matches!(self.peek().tok, Tok::Newline | Tok::Eof)
    }
    fn at_eof(&self) -> bool {
        matches!(self.peek().tok, Tok::Eof)
    }
    fn eat_kw(&mut self, kw: &str) -> bool {
        if self.at_kw(kw) {
            self.bump();
            true
        } else {
            false
        }
    }
    fn eat_sym(&mut self, s: &str) -> bool {
        if self.at_sym(s) {
            self.bump();
            true
        } else {
            false
        }
    }
    fn upper(&self) -> Option<&str> {
        match &self.peek().tok {
            Tok::Word { upper, .. } => Some(upper.as_str()),
            _ => None,
        }
    }

    fn err(&mut self, span: Span, msg: impl Into<String>) -> Fail {
        if !self.lex_lines.contains(&span.line) {
            self.diags.push(Diagnostic::error("C2", span, msg));
        }
        Fail
    }
    fn err_hint(&mut self, span: Span, msg: impl Into<String>, hint: impl Into<String>) -> Fail {
        if !self.lex_lines.contains(&span.line) {
            self.diags
                .push(Diagnostic::error("C2", span, msg).with_hint(hint));
        }
        Fail
    }
    /// "expected X, found Y" at the current token, with the hints of §12 for the usual
    /// mistakes of other languages.
    fn expected(&mut self, what: &str) -> Fail {
        let t = self.peek().clone();
        let msg = format!("expected {what}, found {}", t.describe());
        if t.is_sym("==") {
            return self.err_hint(t.span, msg, "PDL2 compares with '='");
        }
        if t.is_sym(";") {
            return self.err_hint(t.span, msg, "comments start with '--'");
        }
        self.err(t.span, msg)
    }
    fn expect_kw(&mut self, kw: &str) -> P<Span> {
        if self.at_kw(kw) {
            Ok(self.bump().span)
        } else {
            Err(self.expected(&format!("'{kw}'")))
        }
    }
    fn expect_sym(&mut self, s: &str) -> P<Span> {
        if self.at_sym(s) {
            Ok(self.bump().span)
        } else {
            Err(self.expected(&format!("'{s}'")))
        }
    }
    /// A name that is not a reserved word.
    fn ident(&mut self, what: &str) -> P<Ident> {
        let t = self.peek().clone();
        match ident_of(&t) {
            Some(id) if !is_reserved(&id.key) => {
                self.bump();
                Ok(id)
            }
            Some(id) => Err(self.err(
                t.span,
                format!("'{}' is a reserved word and cannot be {what}", id.text),
            )),
            None => Err(self.expected(what)),
        }
    }
    fn int_literal(&mut self, what: &str) -> P<(i64, Span)> {
        let t = self.peek().clone();
        if let Tok::Int(v) = t.tok {
            self.bump();
            Ok((v, t.span))
        } else {
            Err(self.expected(what))
        }
    }
    /// Skips to the start of the next line.
    fn skip_line(&mut self) {
        while !self.at_eol() {
            self.bump();
        }
        if matches!(self.peek().tok, Tok::Newline) {
            self.bump();
        }
    }
    fn skip_newlines(&mut self) {
        while matches!(self.peek().tok, Tok::Newline) {
            self.bump();
        }
    }
    /// Requires the end of the line (and consumes it); reports trailing text.
    fn end_line(&mut self) -> P<()> {
        if self.at_eol() {
            if !self.at_eof() {
                self.bump();
            }
            Ok(())
        } else {
            Err(self.expected("end of line"))
        }
    }
    /// Runs `f`; on failure skips the rest of the line.
    fn line<T>(&mut self, f: impl FnOnce(&mut Self) -> P<T>) -> Option<T> {
        match f(self) {
            Ok(v) => Some(v),
            Err(Fail) => {
                self.skip_line();
                None
            }
        }
    }
    fn prev_span(&self) -> Span {
        self.toks[self.pos.saturating_sub(1)].span
    }

    // ---- program and declarations --------------------------------------------------------

    fn program(&mut self) -> Option<Program> {
        self.skip_newlines();
        if !self.at_kw("PROGRAM") {
            self.expected("'PROGRAM name' on the first line");
            return None;
        }
        self.bump();
        let name = match self.ident("a program name") {
            Ok(n) => n,
            Err(Fail) => {
                self.skip_line();
                return None;
            }
        };
        let attrs = self.line(Self::attrs).unwrap_or_default();
        let mut prog = Program {
            name,
            attrs,
            imports: Vec::new(),
            consts: Vec::new(),
            types: Vec::new(),
            vars: Vec::new(),
            routines: Vec::new(),
            body: Vec::new(),
            cycle_start: None,
            end_name: None,
        };
        // Declarations until BEGIN.
        loop {
            self.skip_newlines();
            if self.at_eof() {
                let sp = self.peek().span;
                self.err(sp, "missing 'BEGIN': the program has no main body");
                return Some(prog);
            }
            if self.at_kw("BEGIN") {
                break;
            }
            self.decl(&mut prog);
        }
        let begin = self.bump().span;
        if self.eat_kw("CYCLE") {
            prog.cycle_start = Some(0);
        }
        if self.line(Self::end_line).is_none() {
            // already reported
        }
        let _ = begin;
        prog.body = self.block(BlockCtx::Main, &mut prog.cycle_start);
        if self.at_kw("END") {
            self.bump();
            prog.end_name = self.line(|p| {
                let n = p.ident("the program name after END")?;
                Ok(n)
            });
            if prog.end_name.is_some() && !self.at_eol() {
                let t = self.peek().clone();
                self.err(
                    t.span,
                    format!("unexpected {} after 'END {}'", t.describe(), prog.name.text),
                );
                self.skip_line();
            }
            self.skip_newlines();
            if !self.at_eof() {
                let t = self.peek().clone();
                self.err(
                    t.span,
                    format!("text after 'END {}': {}", prog.name.text, t.describe()),
                );
            }
        } else {
            self.block_end_error("END", "the main program", begin);
        }
        Some(prog)
    }

    fn attrs(&mut self) -> P<Vec<(Attr, Span)>> {
        let mut out = Vec::new();
        while !self.at_eol() {
            let t = self.bump();
            let a = match t.tok {
                Tok::Word { ref upper, .. } => match upper.as_str() {
                    "HOLD" => Attr::Hold,
                    "NOHOLD" => Attr::NoHold,
                    "DETACH" => Attr::Detach,
                    "EZ" => Attr::Ez,
                    "&PA" => Attr::Pa,
                    "PROG_ARM" | "STACK" => {
                        let arm = upper == "PROG_ARM";
                        self.expect_sym("=")?;
                        let (v, _) = self.int_literal("an INTEGER")?;
                        if arm {
                            Attr::ProgArm(v)
                        } else {
                            Attr::Stack(v)
                        }
                    }
                    _ => {
                        return Err(self.err(
                            t.span,
                            format!(
                                "unknown program attribute {}; expected HOLD, NOHOLD, DETACH, EZ, &PA, PROG_ARM = n or STACK = n",
                                t.describe()
                            ),
                        ))
                    }
                },
                _ => return Err(self.err(t.span, format!("expected a program attribute, found {}", t.describe()))),
            };
            out.push((a, t.span.to(self.prev_span())));
            self.eat_sym(",");
        }
        self.end_line()?;
        Ok(out)
    }

    /// Whether the current line starts a declaration item: `name =` (CONST/TYPE) or
    /// `name ,`/`name :` (VAR).
    fn at_item(&self, sep: &[&str]) -> bool {
        matches!(&self.peek().tok, Tok::Word { upper, .. } if !is_reserved(upper))
            && sep.iter().any(|s| self.peek_at(1).is_sym(s))
    }

    fn decl(&mut self, prog: &mut Program) {
        let t = self.peek().clone();
        match self.upper() {
            Some("IMPORT") => {
                self.bump();
                let r = self.line(|p| {
                    let t = p.peek().clone();
                    let Tok::Str(s) = t.tok else {
                        return Err(p.expected("a program name in quotes, e.g. IMPORT 'other'"));
                    };
                    p.bump();
                    p.end_line()?;
                    Ok((s, t.span))
                });
                if let Some(i) = r {
                    prog.imports.push(i);
                }
            }
            Some("CONST") => {
                self.bump();
                if self.at_eol() {
                    self.skip_line();
                }
                loop {
                    self.skip_newlines();
                    if !self.at_item(&["=", ":="]) {
                        break;
                    }
                    if let Some(c) = self.line(Self::const_item) {
                        prog.consts.push(c);
                    }
                }
            }
            Some("TYPE") => {
                self.bump();
                if self.at_eol() {
                    self.skip_line();
                }
                loop {
                    self.skip_newlines();
                    if !self.at_item(&["="]) {
                        break;
                    }
                    if let Some(td) = self.typedef() {
                        prog.types.push(td);
                    }
                }
            }
            Some("VAR") => {
                self.bump();
                if self.at_eol() {
                    self.skip_line();
                }
                self.var_lines(&mut prog.vars);
            }
            Some("ROUTINE") => {
                if let Some(r) = self.routine() {
                    prog.routines.push(r);
                }
            }
            _ => {
                let stmt_word =
                    matches!(self.upper(), Some(w) if is_reserved(w) && !DECL_START.contains(&w));
                let msg = format!(
                    "expected CONST, TYPE, VAR, ROUTINE, IMPORT or BEGIN, found {}",
                    t.describe()
                );
                if stmt_word || matches!(t.tok, Tok::Word { .. } | Tok::SysVar(_)) {
                    self.err_hint(t.span, msg, "statements go after BEGIN");
                } else {
                    self.expected("CONST, TYPE, VAR, ROUTINE, IMPORT or BEGIN");
                }
                self.skip_line();
            }
        }
    }

    fn const_item(&mut self) -> P<ConstDecl> {
        let name = self.ident("a constant name")?;
        if self.at_sym(":=") {
            let sp = self.peek().span;
            return Err(self.err_hint(
                sp,
                "a constant is declared with '=', not ':='",
                format!("{} = value", name.text),
            ));
        }
        self.expect_sym("=")?;
        let value = self.expr()?;
        self.end_line()?;
        Ok(ConstDecl { name, value })
    }

    fn var_lines(&mut self, out: &mut Vec<VarDecl>) {
        loop {
            self.skip_newlines();
            if !self.at_item(&[",", ":"]) {
                // A reserved word used as a name: report it here rather than as a misplaced
                // statement.
                if let Tok::Word { upper, text } = &self.peek().tok {
                    if is_reserved(upper)
                        && !DECL_START.contains(&upper.as_str())
                        && (self.peek_at(1).is_sym(",") || self.peek_at(1).is_sym(":"))
                    {
                        let sp = self.peek().span;
                        self.err(
                            sp,
                            format!("'{text}' is a reserved word and cannot be a variable name"),
                        );
                        self.skip_line();
                        continue;
                    }
                }
                break;
            }
            if let Some(v) = self.line(Self::var_item) {
                out.extend(v);
            }
        }
    }

    fn idlist(&mut self, what: &str) -> P<Vec<Ident>> {
        let mut names = vec![self.ident(what)?];
        while self.eat_sym(",") {
            names.push(self.ident(what)?);
        }
        Ok(names)
    }

    fn var_item(&mut self) -> P<Vec<VarDecl>> {
        let names = self.idlist("a variable name")?;
        self.expect_sym(":")?;
        let ty = self.type_expr()?;
        let mut exported_from = None;
        let mut global = false;
        let mut nosave = false;
        loop {
            if self.eat_kw("EXPORTED") {
                self.expect_kw("FROM")?;
                exported_from = Some(self.ident("a program name")?);
            } else if self.eat_kw("GLOBAL") {
                global = true;
            } else if self.eat_kw("NOSAVE") {
                nosave = true;
            } else {
                break;
            }
        }
        self.end_line()?;
        Ok(names
            .into_iter()
            .map(|name| VarDecl {
                name,
                ty: ty.clone(),
                exported_from: exported_from.clone(),
                global,
                nosave,
                resolved: Type::Unknown,
            })
            .collect())
    }

    fn for_arm(&mut self) -> P<Option<i64>> {
        if !self.eat_kw("FOR") {
            return Ok(None);
        }
        self.expect_kw("ARM")?;
        self.expect_sym("[")?;
        let (v, _) = self.int_literal("an arm number")?;
        self.expect_sym("]")?;
        Ok(Some(v))
    }

    fn type_expr(&mut self) -> P<TypeExpr> {
        let t = self.peek().clone();
        let Some(word) = self.upper().map(str::to_string) else {
            return Err(self.expected("a type"));
        };
        self.bump();
        let kind = match word.as_str() {
            "INTEGER" => TypeExprKind::Integer,
            "REAL" => TypeExprKind::Real,
            "BOOLEAN" => TypeExprKind::Boolean,
            "VECTOR" => TypeExprKind::Vector,
            "POSITION" => TypeExprKind::Position,
            "SEMAPHORE" => TypeExprKind::Semaphore,
            "STRING" => {
                if self.eat_sym("[") {
                    let (n, _) = self.int_literal("a string length")?;
                    self.expect_sym("]")?;
                    TypeExprKind::String(Some(n))
                } else {
                    TypeExprKind::String(None)
                }
            }
            "JOINTPOS" => TypeExprKind::JointPos(self.for_arm()?),
            "XTNDPOS" => TypeExprKind::XtndPos(self.for_arm()?),
            "ARRAY" => {
                self.expect_sym("[")?;
                let mut dims = vec![self.int_literal("an array size")?.0];
                if self.eat_sym(",") {
                    dims.push(self.int_literal("an array size")?.0);
                }
                self.expect_sym("]")?;
                self.expect_kw("OF")?;
                let el = self.type_expr()?;
                TypeExprKind::Array(dims, Box::new(el))
            }
            "PATH" => {
                self.expect_kw("OF")?;
                TypeExprKind::Path(self.ident("a NODEDEF type name")?)
            }
            _ => {
                let id = ident_of(&t).expect("a word");
                if is_reserved(&id.key) {
                    return Err(self.err(t.span, format!("expected a type, found '{}'", id.text)));
                }
                TypeExprKind::Named(id)
            }
        };
        Ok(TypeExpr {
            kind,
            span: t.span.to(self.prev_span()),
        })
    }

    fn typedef(&mut self) -> Option<TypeDef> {
        let head = self.line(|p| {
            let name = p.ident("a type name")?;
            p.expect_sym("=")?;
            let kind = if p.eat_kw("RECORD") {
                TypeDefKind::Record
            } else if p.eat_kw("NODEDEF") {
                TypeDefKind::NodeDef
            } else {
                return Err(p.expected("RECORD or NODEDEF"));
            };
            p.end_line()?;
            Ok((name, kind))
        })?;
        let (name, kind) = head;
        let close = match kind {
            TypeDefKind::Record => "ENDRECORD",
            TypeDefKind::NodeDef => "ENDNODEDEF",
        };
        let mut fields = Vec::new();
        loop {
            self.skip_newlines();
            if self.eat_kw(close) {
                self.line(Self::end_line);
                break;
            }
            if self.at_eof() || DECL_START.iter().any(|k| self.at_kw(k)) {
                let sp = self.peek().span;
                self.err(
                    sp,
                    format!("expected '{close}' to close the type '{}'", name.text),
                );
                break;
            }
            let r = self.line(|p| {
                let t = p.peek().clone();
                if let Tok::SysVar(s) = &t.tok {
                    if kind != TypeDefKind::NodeDef {
                        return Err(
                            p.err(t.span, format!("'{s}' can only be a field of a NODEDEF"))
                        );
                    }
                    p.bump();
                    let arm = p.for_arm()?;
                    p.end_line()?;
                    let id = Ident {
                        text: s.clone(),
                        key: s.clone(),
                        span: t.span,
                    };
                    return Ok(vec![Field {
                        name: id,
                        predefined: true,
                        ty: TypeExpr {
                            kind: TypeExprKind::JointPos(arm),
                            span: t.span,
                        },
                        resolved: Type::Unknown,
                    }]);
                }
                let names = p.idlist("a field name")?;
                p.expect_sym(":")?;
                let ty = p.type_expr()?;
                p.end_line()?;
                Ok(names
                    .into_iter()
                    .map(|name| Field {
                        name,
                        predefined: false,
                        ty: ty.clone(),
                        resolved: Type::Unknown,
                    })
                    .collect())
            });
            if let Some(f) = r {
                fields.extend(f);
            }
        }
        Some(TypeDef { name, kind, fields })
    }

    fn routine(&mut self) -> Option<Routine> {
        let start = self.bump().span; // ROUTINE
        let head = self.line(|p| {
            let name = p.ident("a routine name")?;
            let mut params = Vec::new();
            if p.eat_sym("(") {
                if !p.at_sym(")") {
                    loop {
                        let names = p.idlist("a parameter name")?;
                        p.expect_sym(":")?;
                        let ty = p.type_expr()?;
                        for n in names {
                            params.push(Param {
                                name: n,
                                ty: ty.clone(),
                                resolved: Type::Unknown,
                            });
                        }
                        if !p.eat_sym(";") {
                            break;
                        }
                    }
                }
                p.expect_sym(")")?;
            }
            let ret = if p.eat_sym(":") {
                Some(p.type_expr()?)
            } else {
                None
            };
            let exported_from = if p.eat_kw("EXPORTED") {
                p.expect_kw("FROM")?;
                Some(p.ident("a program name")?)
            } else {
                None
            };
            p.end_line()?;
            Ok((name, params, ret, exported_from))
        })?;
        let (name, params, ret, exported_from) = head;
        let mut r = Routine {
            name,
            params,
            ret,
            ret_resolved: Type::Unknown,
            exported_from,
            locals: Vec::new(),
            body: None,
            end_name: None,
        };
        if r.exported_from.is_some() {
            return Some(r);
        }
        loop {
            self.skip_newlines();
            if self.eat_kw("VAR") {
                if self.at_eol() {
                    self.skip_line();
                }
                self.var_lines(&mut r.locals);
                continue;
            }
            break;
        }
        if !self.at_kw("BEGIN") {
            self.expected(&format!("'BEGIN' (the body of routine '{}')", r.name.text));
            // Give up on this routine: skip to its END or the next section.
            while !self.at_eof()
                && !self.at_kw("END")
                && !self.at_kw("ROUTINE")
                && !self.at_kw("BEGIN")
            {
                self.skip_line();
            }
            if self.at_kw("BEGIN") && self.peek_at(1).is_kw("CYCLE") {
                return Some(r);
            }
            if !self.at_kw("BEGIN") {
                if self.eat_kw("END") {
                    self.skip_line();
                }
                return Some(r);
            }
        }
        let begin = self.bump().span;
        self.line(Self::end_line);
        let mut none = None;
        r.body = Some(self.block(BlockCtx::Routine, &mut none));
        if self.eat_kw("END") {
            r.end_name = self.line(|p| {
                let n = p.ident("the routine name after END")?;
                p.end_line()?;
                Ok(n)
            });
        } else {
            self.block_end_error("END", &format!("routine '{}'", r.name.text), begin);
        }
        let _ = start;
        Some(r)
    }

    // ---- statements ----------------------------------------------------------------------

    /// Reports a missing block terminator `close` of the construct opened at `open`.
    fn block_end_error(&mut self, close: &str, what: &str, open: Span) {
        let t = self.peek().clone();
        let msg = format!(
            "expected '{close}' to close {what} (opened at line {}), found {}",
            open.line,
            t.describe()
        );
        self.err(t.span, msg);
    }

    fn block(&mut self, ctx: BlockCtx, cycle: &mut Option<usize>) -> Vec<Stmt> {
        let mut out = Vec::new();
        loop {
            self.skip_newlines();
            if self.at_eof() {
                break;
            }
            if let Some(w) = BLOCK_END.iter().find(|k| self.at_kw(k)) {
                if self.open.iter().any(|o| o.contains(w)) {
                    break;
                }
                let t = self.peek().clone();
                self.err(
                    t.span,
                    format!(
                        "unexpected {}: no open construct ends with it",
                        t.describe()
                    ),
                );
                self.skip_line();
                continue;
            }
            if self.at_kw("CYCLE") && ctx == BlockCtx::Main {
                let sp = self.bump().span;
                if cycle.is_some() {
                    self.err(sp, "a program has one CYCLE");
                } else {
                    *cycle = Some(out.len());
                }
                self.line(Self::end_line);
                continue;
            }
            if self.depth > MAX_DEPTH {
                let sp = self.peek().span;
                self.err(sp, "statements nested too deeply");
                self.skip_line();
                continue;
            }
            self.depth += 1;
            let s = self.stmt();
            self.depth -= 1;
            if let Some(s) = s {
                out.push(s);
            }
        }
        out
    }

    /// One statement, with its line end; `None` after an error (the line is skipped).
    fn stmt(&mut self) -> Option<Stmt> {
        let start = self.peek().span;
        let word = self.upper().map(str::to_string);
        let kind = match word.as_deref() {
            Some("IF") => self.if_stmt(),
            Some("WHILE") => self.while_stmt(),
            Some("REPEAT") => self.repeat_stmt(),
            Some("FOR") => self.for_stmt(),
            Some("SELECT") => self.select_stmt(),
            Some("CONDITION") => self.condition_stmt(),
            Some("MOVE" | "MOVEFLY" | "MOVEALONG") => self.move_stmt(),
            _ => {
                let r = self.line(|p| {
                    let k = p.simple_stmt()?;
                    p.end_line()?;
                    Ok(k)
                });
                r.ok_or(Fail)
            }
        };
        let kind = kind.ok()?;
        let end = self.last_real_span(start);
        Some(Stmt {
            kind,
            span: start.to(end),
        })
    }

    /// The span of the last non-newline token consumed on the statement's first line.
    fn last_real_span(&self, start: Span) -> Span {
        let mut i = self.pos;
        while i > 0 {
            i -= 1;
            let t = &self.toks[i];
            if t.span.line == start.line && !matches!(t.tok, Tok::Newline | Tok::Eof) {
                return t.span;
            }
            if t.span.line < start.line {
                break;
            }
        }
        start
    }

    fn simple_stmt(&mut self) -> P<StmtKind> {
        let t = self.peek().clone();
        let word = self.upper().map(str::to_string);
        match word.as_deref() {
            Some("WAIT") => {
                self.bump();
                if self.eat_kw("FOR") {
                    Ok(StmtKind::WaitFor(Box::new(self.expr()?)))
                } else {
                    Ok(StmtKind::WaitSem(Box::new(self.designator()?)))
                }
            }
            Some("DELAY") => {
                self.bump();
                Ok(StmtKind::Delay(Box::new(self.expr()?)))
            }
            Some("PAUSE") => {
                self.bump();
                Ok(StmtKind::Pause)
            }
            Some("SIGNAL") => {
                self.bump();
                Ok(StmtKind::Signal(Box::new(self.designator()?)))
            }
            Some("OPEN" | "CLOSE" | "RELAX") => {
                self.bump();
                let action = match word.as_deref() {
                    Some("OPEN") => HandAction::Open,
                    Some("CLOSE") => HandAction::Close,
                    _ => HandAction::Relax,
                };
                self.expect_kw("HAND")?;
                let hand = if self.at_eol() || self.at_kw("FOR") {
                    None
                } else {
                    Some(self.expr()?)
                };
                let arm = if self.eat_kw("FOR") {
                    Some(self.arm_clause()?)
                } else {
                    None
                };
                Ok(StmtKind::Hand {
                    action,
                    hand: hand.map(Box::new),
                    arm: arm.map(Box::new),
                })
            }
            Some("ENABLE" | "DISABLE") => {
                self.bump();
                self.expect_kw("CONDITION")?;
                self.expect_sym("[")?;
                let number = self.expr()?;
                self.expect_sym("]")?;
                Ok(StmtKind::EnableCondition {
                    enable: word.as_deref() == Some("ENABLE"),
                    number: Box::new(number),
                })
            }
            Some("WRITE") => {
                self.bump();
                let lun = if let Tok::Word { .. } = self.peek().tok {
                    let id = self.ident("a unit (LUN_CRT or LUN_TP)")?;
                    let sp = id.span;
                    Some(expr(
                        ExprKind::Name {
                            ident: Box::new(id),
                            res: Res::Unresolved,
                        },
                        sp,
                    ))
                } else {
                    None
                };
                self.expect_sym("(")?;
                let items = self.expr_list(")")?;
                self.expect_sym(")")?;
                Ok(StmtKind::Write {
                    lun: lun.map(Box::new),
                    items,
                })
            }
            Some("PULSE") => {
                self.bump();
                let target = self.designator()?;
                self.expect_sym(",")?;
                let ms = self.expr()?;
                Ok(StmtKind::Pulse {
                    target: Box::new(target),
                    ms: Box::new(ms),
                })
            }
            Some("RETURN") => {
                self.bump();
                if self.at_eol() {
                    Ok(StmtKind::Return(None))
                } else {
                    Ok(StmtKind::Return(Some(Box::new(self.expr()?))))
                }
            }
            Some("EXIT") => {
                self.bump();
                self.expect_kw("CYCLE")?;
                Ok(StmtKind::ExitCycle)
            }
            Some("BREAK") => {
                self.bump();
                Ok(StmtKind::Break)
            }
            Some("CONTINUE") => {
                self.bump();
                Ok(StmtKind::Continue)
            }
            Some("CANCEL") => {
                self.bump();
                if self.at_kw("ALL") {
                    self.bump();
                    Ok(StmtKind::CancelAll)
                } else {
                    Ok(StmtKind::CancelSem(Box::new(self.designator()?)))
                }
            }
            Some("LOCK") => {
                self.bump();
                Ok(StmtKind::Lock)
            }
            Some("UNLOCK") => {
                self.bump();
                Ok(StmtKind::Unlock)
            }
            Some("RESUME") => {
                self.bump();
                Ok(StmtKind::Resume)
            }
            Some("ATTACH" | "DETACH") => {
                self.bump();
                self.expect_kw("ARM")?;
                let arm = self.bracketed()?;
                Ok(StmtKind::Attach {
                    detach: word.as_deref() == Some("DETACH"),
                    arm: Box::new(arm),
                })
            }
            Some("GOTO") => Err(self.err(t.span, "GOTO is outside the subset (spec §1)")),
            Some("CYCLE") => Err(self.err(
                t.span,
                "CYCLE is allowed only at the top level of the main program",
            )),
            Some(w) if is_reserved(w) => Err(self.err(
                t.span,
                format!("unexpected {} at the start of a statement", t.describe()),
            )),
            _ => self.assign_or_call(),
        }
    }

    fn assign_or_call(&mut self) -> P<StmtKind> {
        let t = self.peek().clone();
        if !matches!(t.tok, Tok::Word { .. } | Tok::SysVar(_)) {
            return Err(self.expected("a statement"));
        }
        let target = self.designator()?;
        if self.at_sym(":=") {
            self.bump();
            let value = self.expr()?;
            return Ok(StmtKind::Assign {
                target: Box::new(target),
                value: Box::new(value),
            });
        }
        if self.at_sym("=") {
            let sp = self.peek().span;
            return Err(self.err_hint(
                sp,
                "expected ':=' in an assignment, found '='",
                "assignment is ':='; '=' compares",
            ));
        }
        if (self.at_sym("+") || self.at_sym("-")) && self.peek_at(1).is_sym("=") {
            let sp = self.peek().span;
            let op = if self.at_sym("+") { "+" } else { "-" };
            return Err(self.err_hint(
                sp,
                format!("'{op}=' is outside the subset"),
                format!("write 'x := x {op} e'"),
            ));
        }
        // A call: a bare name, or name(args).
        match target.kind {
            ExprKind::Name { ident, .. } => Ok(StmtKind::Call {
                callee: ident,
                args: Vec::new(),
                res: Res::Unresolved,
            }),
            ExprKind::Call { callee, args, .. } => Ok(StmtKind::Call {
                callee,
                args,
                res: Res::Unresolved,
            }),
            _ => Err(self.expected("':='")),
        }
    }

    fn arm_clause(&mut self) -> P<Expr> {
        self.expect_kw("ARM")?;
        self.bracketed()
    }

    fn bracketed(&mut self) -> P<Expr> {
        self.expect_sym("[")?;
        let e = self.expr()?;
        self.expect_sym("]")?;
        Ok(e)
    }

    /// `KW expr THEN/DO` header on one line; returns the expression.
    fn header(&mut self, after: &str) -> P<Expr> {
        self.bump();
        let e = self.expr()?;
        self.expect_kw(after)?;
        self.end_line()?;
        Ok(e)
    }

    fn error_expr(span: Span) -> Expr {
        Expr {
            kind: ExprKind::Bool(true),
            span,
            ty: Type::Error,
        }
    }

    fn close(&mut self, close: &str, what: &str, open: Span) -> P<()> {
        if self.at_kw(close) {
            self.bump();
            self.line(Self::end_line);
            Ok(())
        } else {
            self.block_end_error(close, what, open);
            // Do not consume: the outer construct may own this terminator.
            if !self.at_eof() && !BLOCK_END.iter().any(|k| self.at_kw(k)) {
                self.skip_line();
            }
            Ok(())
        }
    }

    /// A block inside a construct that ends with one of `ends`.
    fn inner(&mut self, ends: &'static [&'static str]) -> Vec<Stmt> {
        self.open.push(ends);
        let mut none = None;
        let b = self.block(BlockCtx::Nested, &mut none);
        self.open.pop();
        b
    }

    fn if_stmt(&mut self) -> P<StmtKind> {
        let open = self.peek().span;
        let cond = self
            .line(|p| p.header("THEN"))
            .unwrap_or_else(|| Self::error_expr(open));
        let then = self.inner(&["ELSE", "ENDIF"]);
        let els = if self.at_kw("ELSE") {
            self.bump();
            self.line(Self::end_line);
            Some(self.inner(&["ENDIF"]))
        } else {
            None
        };
        self.close("ENDIF", "IF", open)?;
        Ok(StmtKind::If {
            cond: Box::new(cond),
            then,
            els,
        })
    }

    fn while_stmt(&mut self) -> P<StmtKind> {
        let open = self.peek().span;
        let cond = self
            .line(|p| p.header("DO"))
            .unwrap_or_else(|| Self::error_expr(open));
        let body = self.inner(&["ENDWHILE"]);
        self.close("ENDWHILE", "WHILE", open)?;
        Ok(StmtKind::While {
            cond: Box::new(cond),
            body,
        })
    }

    fn repeat_stmt(&mut self) -> P<StmtKind> {
        let open = self.bump().span;
        self.line(Self::end_line);
        let body = self.inner(&["UNTIL"]);
        let cond = if self.at_kw("UNTIL") {
            self.bump();
            self.line(|p| {
                let e = p.expr()?;
                p.end_line()?;
                Ok(e)
            })
            .unwrap_or_else(|| Self::error_expr(open))
        } else {
            self.block_end_error("UNTIL", "REPEAT", open);
            Self::error_expr(open)
        };
        Ok(StmtKind::Repeat {
            body,
            cond: Box::new(cond),
        })
    }

    fn for_stmt(&mut self) -> P<StmtKind> {
        let open = self.peek().span;
        let head = self.line(|p| {
            p.bump();
            let id = p.ident("the loop variable")?;
            let var = expr(
                ExprKind::Name {
                    ident: Box::new(id.clone()),
                    res: Res::Unresolved,
                },
                id.span,
            );
            p.expect_sym(":=")?;
            let from = p.expr()?;
            let down = if p.eat_kw("DOWNTO") {
                true
            } else {
                p.expect_kw("TO")?;
                false
            };
            let to = p.expr()?;
            p.expect_kw("DO")?;
            p.end_line()?;
            Ok((var, from, to, down))
        });
        let body = self.inner(&["ENDFOR"]);
        self.close("ENDFOR", "FOR", open)?;
        let (var, from, to, down) = head.ok_or(Fail)?;
        Ok(StmtKind::For {
            var: Box::new(var),
            from: Box::new(from),
            to: Box::new(to),
            down,
            body,
        })
    }

    fn select_stmt(&mut self) -> P<StmtKind> {
        let open = self.peek().span;
        let e = self
            .line(|p| p.header("OF"))
            .unwrap_or_else(|| Self::error_expr(open));
        let mut cases = Vec::new();
        let mut els = None;
        loop {
            self.skip_newlines();
            if self.at_kw("CASE") {
                let cs = self.bump().span;
                let labels = self.line(|p| {
                    p.expect_sym("(")?;
                    let l = p.expr_list(")")?;
                    p.expect_sym(")")?;
                    p.expect_sym(":")?;
                    if !p.at_eol() {
                        return Err(p.expected("end of line after 'CASE (…):'"));
                    }
                    p.end_line()?;
                    Ok(l)
                });
                let body = self.inner(&["CASE", "ELSE", "ENDSELECT"]);
                cases.push(Case {
                    labels: labels.unwrap_or_default(),
                    body,
                    span: cs,
                });
            } else if self.at_kw("ELSE") {
                self.bump();
                self.line(|p| {
                    p.expect_sym(":")?;
                    p.end_line()
                });
                els = Some(self.inner(&["ENDSELECT"]));
            } else {
                break;
            }
        }
        self.close("ENDSELECT", "SELECT", open)?;
        Ok(StmtKind::Select {
            expr: Box::new(e),
            cases,
            els,
        })
    }

    fn condition_stmt(&mut self) -> P<StmtKind> {
        let open = self.peek().span;
        let head = self.line(|p| {
            p.bump();
            let n = p.bracketed()?;
            let nodisable = p.eat_kw("NODISABLE");
            p.expect_sym(":")?;
            p.end_line()?;
            Ok((n, nodisable))
        });
        let mut whens = Vec::new();
        loop {
            self.skip_newlines();
            if !self.at_kw("WHEN") {
                break;
            }
            let ws = self.bump().span;
            let trig = self.line(|p| {
                let trig = if p.eat_kw("AT") {
                    if p.at_kw("START") {
                        p.bump();
                        Trigger::AtStart
                    } else if p.at_kw("END") {
                        p.bump();
                        Trigger::AtEnd
                    } else {
                        return Err(p.expected("START or END after WHEN AT"));
                    }
                } else {
                    Trigger::Expr(p.expr()?)
                };
                p.expect_kw("DO")?;
                p.end_line()?;
                Ok(trig)
            });
            let body = self.inner(&["WHEN", "ENDCONDITION"]);
            if let Some(trigger) = trig {
                whens.push(When {
                    trigger,
                    body,
                    span: ws,
                });
            }
        }
        self.close("ENDCONDITION", "CONDITION", open)?;
        let (number, nodisable) = head.ok_or(Fail)?;
        Ok(StmtKind::Condition {
            number: Box::new(number),
            nodisable,
            whens,
        })
    }

    fn frame(&mut self) -> P<Frame> {
        self.expect_kw("IN")?;
        let f = match self.upper() {
            Some("TOOL") => Frame::Tool,
            Some("BASE") => Frame::Base,
            Some("UFRAME") => Frame::Uframe,
            _ => return Err(self.expected("TOOL, BASE or UFRAME")),
        };
        self.bump();
        Ok(f)
    }

    fn pathref(&mut self) -> P<Dest> {
        let id = self.ident("a PATH variable")?;
        let sp = id.span;
        let path = expr(
            ExprKind::Name {
                ident: Box::new(id),
                res: Res::Unresolved,
            },
            sp,
        );
        let (mut from, mut to) = (None, None);
        if self.eat_sym("[") {
            let a = self.expr()?;
            if self.eat_sym("..") {
                to = Some(self.expr()?);
            } else {
                to = Some(a.clone());
            }
            from = Some(a);
            self.expect_sym("]")?;
        }
        Ok(Dest::Along { path, from, to })
    }

    fn move_stmt(&mut self) -> P<StmtKind> {
        let first = self.peek().clone();
        let head = self.line(|p| {
            let w = p.upper().unwrap_or("").to_string();
            p.bump();
            let alias = w == "MOVEALONG";
            let fly = w == "MOVEFLY";
            let mut m = Move {
                fly,
                alias,
                arm: None,
                trajectory: None,
                dest: Dest::Away(Self::error_expr(first.span)),
                advance: false,
                with: Vec::new(),
            };
            if alias {
                m.dest = p.pathref()?;
            } else {
                if p.at_kw("ARM") {
                    m.arm = Some(p.arm_clause()?);
                }
                m.trajectory = match p.upper() {
                    Some("JOINT") => Some(Trajectory::Joint),
                    Some("LINEAR") => Some(Trajectory::Linear),
                    Some("CIRCULAR") => Some(Trajectory::Circular),
                    _ => None,
                };
                if m.trajectory.is_some() {
                    p.bump();
                }
                let w = p.upper().unwrap_or("").to_string();
                m.dest = match w.as_str() {
                    "TO" => {
                        p.bump();
                        let target = p.expr()?;
                        let via = if p.eat_kw("VIA") {
                            Some(p.expr()?)
                        } else {
                            None
                        };
                        Dest::To { target, via }
                    }
                    "NEAR" => {
                        p.bump();
                        let target = p.expr()?;
                        p.expect_kw("BY")?;
                        let by = p.expr()?;
                        Dest::Near { target, by }
                    }
                    "AWAY" => {
                        p.bump();
                        Dest::Away(p.expr()?)
                    }
                    "RELATIVE" => {
                        p.bump();
                        let by = p.expr()?;
                        let frame = p.frame()?;
                        Dest::Relative { by, frame }
                    }
                    "ABOUT" => {
                        p.bump();
                        let axis = p.expr()?;
                        p.expect_kw("BY")?;
                        let angle = p.expr()?;
                        let frame = p.frame()?;
                        Dest::About { axis, angle, frame }
                    }
                    "ALONG" => {
                        p.bump();
                        p.pathref()?
                    }
                    _ => {
                        return Err(
                            p.expected("a destination: TO, NEAR, AWAY, RELATIVE, ABOUT or ALONG")
                        )
                    }
                };
                m.advance = p.eat_kw("ADVANCE");
            }
            let mut block = false;
            while p.at_kw("WITH") {
                if p.with_list(&mut m.with)? {
                    block = true;
                    break;
                }
            }
            if !block && p.at_sym(",") {
                p.bump();
                block = true;
            }
            if block && !p.at_eol() {
                return Err(p.expected("end of line after ',' (a WITH block follows)"));
            }
            p.end_line()?;
            Ok((m, block))
        });
        let (mut m, block) = head.ok_or(Fail)?;
        if block {
            loop {
                self.skip_newlines();
                if self.at_kw("ENDMOVE") {
                    self.bump();
                    self.line(Self::end_line);
                    break;
                }
                if !self.at_kw("WITH") {
                    self.block_end_error("ENDMOVE", "the MOVE's WITH block", first.span);
                    break;
                }
                let mut items = Vec::new();
                let ok = self.line(|p| {
                    p.with_list(&mut items)?;
                    p.eat_sym(",");
                    p.end_line()
                });
                if ok.is_some() {
                    m.with.extend(items);
                }
            }
        }
        Ok(StmtKind::Move(Box::new(m)))
    }

    /// `WITH item {, item}`; returns true when it ended in a ',' before the line end (the
    /// block form follows).
    fn with_list(&mut self, out: &mut Vec<WithItem>) -> P<bool> {
        self.expect_kw("WITH")?;
        loop {
            out.push(self.with_item()?);
            if self.at_sym(",") {
                if matches!(self.peek_at(1).tok, Tok::Newline | Tok::Eof) {
                    self.bump();
                    return Ok(true);
                }
                self.bump();
                if self.at_kw("WITH") {
                    self.bump();
                }
                continue;
            }
            return Ok(false);
        }
    }

    fn with_item(&mut self) -> P<WithItem> {
        let t = self.peek().clone();
        if self.eat_kw("CONDITION") {
            return Ok(WithItem::Condition(self.bracketed()?));
        }
        let Tok::SysVar(name) = t.tok else {
            self.diags.push(Diagnostic::error(
                "C9",
                t.span,
                format!(
                    "a WITH item is '$name = value' or 'CONDITION[n]', found {}",
                    t.describe()
                ),
            ));
            return Err(Fail);
        };
        self.bump();
        if self.at_sym(":=") {
            let sp = self.peek().span;
            self.diags.push(
                Diagnostic::error("C9", sp, "WITH uses '=', not ':='")
                    .with_hint(format!("WITH {name} = …")),
            );
            self.bump();
        } else {
            self.expect_sym("=")?;
        }
        let value = self.expr()?;
        Ok(WithItem::Set {
            name,
            span: t.span,
            res: Res::Unresolved,
            value,
        })
    }

    // ---- expressions ---------------------------------------------------------------------

    fn expr_list(&mut self, close: &str) -> P<Vec<Expr>> {
        let mut v = Vec::new();
        if self.at_sym(close) {
            return Ok(v);
        }
        loop {
            v.push(self.expr()?);
            if !self.eat_sym(",") {
                return Ok(v);
            }
        }
    }

    fn relop(&self) -> Option<BinOp> {
        let t = self.peek();
        Some(match &t.tok {
            Tok::Sym("=") | Tok::Sym("==") => BinOp::Eq,
            Tok::Sym("<>") => BinOp::Ne,
            Tok::Sym("<") => BinOp::Lt,
            Tok::Sym("<=") => BinOp::Le,
            Tok::Sym(">") => BinOp::Gt,
            Tok::Sym(">=") => BinOp::Ge,
            _ => return None,
        })
    }

    fn expr(&mut self) -> P<Expr> {
        if self.depth > MAX_DEPTH {
            let sp = self.peek().span;
            return Err(self.err(sp, "expression nested too deeply"));
        }
        self.depth += 1;
        let r = self.expr_inner();
        self.depth -= 1;
        r
    }

    fn expr_inner(&mut self) -> P<Expr> {
        let mut left = self.simple()?;
        let mut chained = false;
        while let Some(op) = self.relop() {
            let t = self.bump();
            if t.is_sym("==") {
                self.diags.push(
                    Diagnostic::error("C2", t.span, "'==' is not an operator")
                        .with_hint("PDL2 compares with '='"),
                );
            }
            if chained {
                // Only the first extra comparison is reported.
            } else if matches!(&left.kind, ExprKind::Binary(o, ..) if o.is_comparison()) {
                chained = true;
                self.diags.push(
                    Diagnostic::error(
                        "C7",
                        t.span,
                        format!(
                            "comparisons do not chain: '{}' compares the BOOLEAN result of the comparison before it",
                            op.symbol()
                        ),
                    )
                    .with_hint("AND/OR bind tighter than comparisons: parenthesise each comparison, e.g. ($DIN[1] = ON) AND ($DIN[2] = OFF)"),
                );
            }
            let right = self.simple()?;
            let span = left.span.to(right.span);
            left = expr(ExprKind::Binary(op, Box::new(left), Box::new(right)), span);
            if chained {
                left.ty = Type::Error;
            }
        }
        Ok(left)
    }

    fn simple(&mut self) -> P<Expr> {
        let t = self.peek().clone();
        let mut left = if self.at_sym("-") || self.at_sym("+") {
            self.bump();
            let e = self.term()?;
            let op = if t.is_sym("-") { UnOp::Neg } else { UnOp::Plus };
            let span = t.span.to(e.span);
            expr(ExprKind::Unary(op, Box::new(e)), span)
        } else {
            self.term()?
        };
        loop {
            let op = match &self.peek().tok {
                Tok::Sym("+") => BinOp::Add,
                Tok::Sym("-") => BinOp::Sub,
                Tok::Word { upper, .. } if upper == "OR" => BinOp::Or,
                Tok::Word { upper, .. } if upper == "XOR" => BinOp::Xor,
                _ => break,
            };
            self.bump();
            let right = self.term()?;
            let span = left.span.to(right.span);
            left = expr(ExprKind::Binary(op, Box::new(left), Box::new(right)), span);
        }
        Ok(left)
    }

    fn term(&mut self) -> P<Expr> {
        let mut left = self.factor()?;
        loop {
            let op = match &self.peek().tok {
                Tok::Sym("*") => BinOp::Mul,
                Tok::Sym("/") => BinOp::Div,
                Tok::Sym(":") => BinOp::Compose,
                Tok::Word { upper, .. } => match upper.as_str() {
                    "DIV" => BinOp::IntDiv,
                    "MOD" => BinOp::Mod,
                    "AND" => BinOp::And,
                    "SHL" => BinOp::Shl,
                    "SHR" => BinOp::Shr,
                    "ROL" => BinOp::Rol,
                    "ROR" => BinOp::Ror,
                    _ => break,
                },
                _ => break,
            };
            self.bump();
            let right = self.factor()?;
            let span = left.span.to(right.span);
            left = expr(ExprKind::Binary(op, Box::new(left), Box::new(right)), span);
        }
        Ok(left)
    }

    fn factor(&mut self) -> P<Expr> {
        if self.depth > MAX_DEPTH {
            let sp = self.peek().span;
            return Err(self.err(sp, "expression nested too deeply"));
        }
        let t = self.peek().clone();
        match &t.tok {
            Tok::Int(v) => {
                self.bump();
                Ok(expr(ExprKind::Int(*v), t.span))
            }
            Tok::Real(v) => {
                self.bump();
                Ok(expr(ExprKind::Real(*v), t.span))
            }
            Tok::Str(s) => {
                self.bump();
                Ok(expr(ExprKind::Str(s.clone()), t.span))
            }
            Tok::Error => {
                self.bump();
                Ok(Self::error_expr(t.span))
            }
            Tok::Sym("(") => {
                self.bump();
                let e = self.expr()?;
                let close = self.expect_sym(")")?;
                Ok(expr(ExprKind::Paren(Box::new(e)), t.span.to(close)))
            }
            Tok::Sym("{") => {
                self.bump();
                let items = self.expr_list("}")?;
                let close = self.expect_sym("}")?;
                Ok(expr(ExprKind::Aggregate(items), t.span.to(close)))
            }
            Tok::Word { upper, .. } => match upper.as_str() {
                "TRUE" | "ON" => {
                    self.bump();
                    Ok(expr(ExprKind::Bool(true), t.span))
                }
                "FALSE" | "OFF" => {
                    self.bump();
                    Ok(expr(ExprKind::Bool(false), t.span))
                }
                "NOT" => {
                    self.bump();
                    self.depth += 1;
                    let e = self.factor();
                    self.depth -= 1;
                    let e = e?;
                    let span = t.span.to(e.span);
                    Ok(expr(ExprKind::Unary(UnOp::Not, Box::new(e)), span))
                }
                _ => self.designator(),
            },
            Tok::SysVar(_) => self.designator(),
            _ => Err(self.expected("an expression")),
        }
    }

    /// `(IDENT | SYSVAR) { [i, j] | .field }`, or `name(args)` (a call).
    fn designator(&mut self) -> P<Expr> {
        let t = self.peek().clone();
        let mut e = match &t.tok {
            Tok::SysVar(s) => {
                self.bump();
                expr(
                    ExprKind::SysVar {
                        name: s.as_str().into(),
                        res: Res::Unresolved,
                    },
                    t.span,
                )
            }
            Tok::Word { .. } => {
                let id = self.ident("a name")?;
                if self.at_sym("(") {
                    self.bump();
                    let args = self.expr_list(")")?;
                    let close = self.expect_sym(")")?;
                    return Ok(expr(
                        ExprKind::Call {
                            callee: Box::new(id),
                            args,
                            res: Res::Unresolved,
                        },
                        t.span.to(close),
                    ));
                }
                expr(
                    ExprKind::Name {
                        ident: Box::new(id),
                        res: Res::Unresolved,
                    },
                    t.span,
                )
            }
            _ => return Err(self.expected("a name")),
        };
        loop {
            if self.at_sym("[") {
                self.bump();
                let indices = self.expr_list("]")?;
                if indices.is_empty() {
                    return Err(self.expected("an index"));
                }
                let close = self.expect_sym("]")?;
                let span = e.span.to(close);
                e = expr(
                    ExprKind::Index {
                        base: Box::new(e),
                        indices,
                    },
                    span,
                );
            } else if self.at_sym(".") {
                self.bump();
                let ft = self.peek().clone();
                let field = match &ft.tok {
                    Tok::Word { upper, text } => Ident {
                        text: text.clone(),
                        key: upper.clone(),
                        span: ft.span,
                    },
                    Tok::SysVar(s) => Ident {
                        text: s.clone(),
                        key: s.clone(),
                        span: ft.span,
                    },
                    _ => return Err(self.expected("a field name")),
                };
                self.bump();
                let span = e.span.to(ft.span);
                e = expr(
                    ExprKind::Field {
                        base: Box::new(e),
                        field: Box::new(field),
                    },
                    span,
                );
            } else {
                return Ok(e);
            }
        }
    }
}

/// Where a block is: the main body (where CYCLE may stand), a routine body, or nested.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum BlockCtx {
    Main,
    Routine,
    Nested,
}
