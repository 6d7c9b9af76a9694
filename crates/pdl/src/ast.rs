//! The syntax tree. The parser builds it with every name unresolved ([`Res::Unresolved`]) and
//! every expression untyped ([`Type::Unknown`]); the checker fills both in place, so that a
//! checked [`Program`] is what an interpreter walks: each name says what it denotes, each
//! expression has its type, each statement its source span.

use crate::diag::Span;
use crate::tables::{BuiltinId, PredefId, SysVarId};
use crate::types::Type;

/// A name as written, with its upper-cased key (names are case-insensitive) and place.
#[derive(Debug, Clone, PartialEq)]
pub struct Ident {
    /// Spelling as written (used in messages).
    pub text: String,
    /// Upper-cased spelling (used for lookup).
    pub key: String,
    /// Where it is written.
    pub span: Span,
}

/// A program attribute on the `PROGRAM` line.
#[derive(Debug, Clone, PartialEq)]
pub enum Attr {
    /// `HOLD` (the default): the program may move an arm.
    Hold,
    /// `NOHOLD`: the program may not move (C14).
    NoHold,
    /// `DETACH` (parse-only).
    Detach,
    /// `EZ` (parse-only).
    Ez,
    /// `&PA` (parse-only).
    Pa,
    /// `PROG_ARM = n`: the default arm of the motion statements.
    ProgArm(i64),
    /// `STACK = n` (parse-only).
    Stack(i64),
}

/// The whole program.
#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    /// The name after `PROGRAM`.
    pub name: Ident,
    /// Attributes with their places.
    pub attrs: Vec<(Attr, Span)>,
    /// `IMPORT 'p'` lines.
    pub imports: Vec<(String, Span)>,
    /// Constants, in order.
    pub consts: Vec<ConstDecl>,
    /// RECORD and NODEDEF types.
    pub types: Vec<TypeDef>,
    /// Program variables (one entry per name).
    pub vars: Vec<VarDecl>,
    /// Routines (prototypes and definitions).
    pub routines: Vec<Routine>,
    /// The main body.
    pub body: Vec<Stmt>,
    /// Where the repeating part starts: `Some(0)` for `BEGIN CYCLE`, `Some(k)` when `CYCLE`
    /// stands before statement `k` of `body`, `None` for a program that runs once.
    pub cycle_start: Option<usize>,
    /// The name after `END` (if the parser got that far).
    pub end_name: Option<Ident>,
}

/// `NAME = literal`.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstDecl {
    /// The name.
    pub name: Ident,
    /// Its value expression (a literal or a signed literal).
    pub value: Expr,
}

/// RECORD or NODEDEF.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TypeDefKind {
    /// `RECORD … ENDRECORD`.
    Record,
    /// `NODEDEF … ENDNODEDEF` (a PATH node).
    NodeDef,
}

/// A field of a RECORD or NODEDEF.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// The name (a `$`-name for the predefined node fields, stored upper-case with its `$`).
    pub name: Ident,
    /// Whether it is a predefined node field (`$MAIN_POS`, `$MAIN_JNTP`, `$LIN_SPD`).
    pub predefined: bool,
    /// The declared type (for predefined fields, the type of the predefined variable).
    pub ty: TypeExpr,
    /// Filled by the checker.
    pub resolved: Type,
}

/// `name = RECORD … ENDRECORD` or `name = NODEDEF … ENDNODEDEF`.
#[derive(Debug, Clone, PartialEq)]
pub struct TypeDef {
    /// The type's name.
    pub name: Ident,
    /// Record or node definition.
    pub kind: TypeDefKind,
    /// Fields in order.
    pub fields: Vec<Field>,
}

/// A type as written.
#[derive(Debug, Clone, PartialEq)]
pub struct TypeExpr {
    /// What was written.
    pub kind: TypeExprKind,
    /// Where.
    pub span: Span,
}

/// The forms of [`TypeExpr`].
#[derive(Debug, Clone, PartialEq)]
pub enum TypeExprKind {
    /// INTEGER
    Integer,
    /// REAL
    Real,
    /// BOOLEAN
    Boolean,
    /// VECTOR
    Vector,
    /// POSITION
    Position,
    /// SEMAPHORE
    Semaphore,
    /// `STRING[n]`, or bare STRING (`None`, W4).
    String(Option<i64>),
    /// `JOINTPOS [FOR ARM[n]]`.
    JointPos(Option<i64>),
    /// `XTNDPOS [FOR ARM[n]]`.
    XtndPos(Option<i64>),
    /// `ARRAY[n] OF t` / `ARRAY[r, c] OF t`.
    Array(Vec<i64>, Box<TypeExpr>),
    /// `PATH OF nodedef`.
    Path(Ident),
    /// A RECORD/NODEDEF name.
    Named(Ident),
}

/// One declared variable (a `VAR a, b : T` line gives one per name).
#[derive(Debug, Clone, PartialEq)]
pub struct VarDecl {
    /// The name.
    pub name: Ident,
    /// The type as written.
    pub ty: TypeExpr,
    /// `EXPORTED FROM p` (parse-only; another program is C18).
    pub exported_from: Option<Ident>,
    /// `GLOBAL` (parse-only).
    pub global: bool,
    /// `NOSAVE` (parse-only).
    pub nosave: bool,
    /// The type, filled by the checker.
    pub resolved: Type,
}

/// A routine parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// The name.
    pub name: Ident,
    /// The type as written.
    pub ty: TypeExpr,
    /// Filled by the checker.
    pub resolved: Type,
}

/// `ROUTINE name(params) [: type]` with a body, or a prototype `EXPORTED FROM p`.
#[derive(Debug, Clone, PartialEq)]
pub struct Routine {
    /// The name.
    pub name: Ident,
    /// Parameters in order.
    pub params: Vec<Param>,
    /// The result type of a function (`None`: a procedure).
    pub ret: Option<TypeExpr>,
    /// Filled by the checker ([`Type::Void`] for a procedure).
    pub ret_resolved: Type,
    /// `EXPORTED FROM p` of a prototype.
    pub exported_from: Option<Ident>,
    /// Local variables.
    pub locals: Vec<VarDecl>,
    /// The body (`None` for a prototype).
    pub body: Option<Vec<Stmt>>,
    /// The name after `END`.
    pub end_name: Option<Ident>,
}

/// What a name denotes, filled in by the checker.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Res {
    /// Not resolved (before checking, or undeclared: C4).
    Unresolved,
    /// A program variable: index into [`Program::vars`].
    Global(usize),
    /// A local of routine `routine`: index into its `locals`.
    Local {
        /// Index into [`Program::routines`].
        routine: usize,
        /// Index into that routine's `locals`.
        slot: usize,
    },
    /// A parameter of routine `routine`.
    Param {
        /// Index into [`Program::routines`].
        routine: usize,
        /// Index into that routine's `params`.
        slot: usize,
    },
    /// A user constant: index into [`Program::consts`].
    Const(usize),
    /// A predefined constant (JOINT, FINE, LUN_CRT, MAXINT, …).
    Predef(PredefId),
    /// A user routine: index into [`Program::routines`].
    Routine(usize),
    /// A built-in function or procedure.
    Builtin(BuiltinId),
    /// A predefined variable.
    SysVar(SysVarId),
}

/// An expression.
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    /// What it is.
    pub kind: ExprKind,
    /// From its first to its last token.
    pub span: Span,
    /// Its type, filled in by the checker.
    pub ty: Type,
}

/// Unary operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnOp {
    /// `-`
    Neg,
    /// `+`
    Plus,
    /// `NOT` (logical on BOOLEAN, bitwise on INTEGER).
    Not,
}

/// Binary operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    /// `*`
    Mul,
    /// `/` (always REAL)
    Div,
    /// `DIV` (INTEGER)
    IntDiv,
    /// `MOD`
    Mod,
    /// `AND`
    And,
    /// `:` (POSITION composition)
    Compose,
    /// `SHL`
    Shl,
    /// `SHR`
    Shr,
    /// `ROL`
    Rol,
    /// `ROR`
    Ror,
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `OR`
    Or,
    /// `XOR`
    Xor,
    /// `=`
    Eq,
    /// `<>`
    Ne,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
}

impl BinOp {
    /// The operator as written.
    #[must_use]
    pub fn symbol(self) -> &'static str {
        match self {
            BinOp::Mul => "*",
            BinOp::Div => "/",
            BinOp::IntDiv => "DIV",
            BinOp::Mod => "MOD",
            BinOp::And => "AND",
            BinOp::Compose => ":",
            BinOp::Shl => "SHL",
            BinOp::Shr => "SHR",
            BinOp::Rol => "ROL",
            BinOp::Ror => "ROR",
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Or => "OR",
            BinOp::Xor => "XOR",
            BinOp::Eq => "=",
            BinOp::Ne => "<>",
            BinOp::Lt => "<",
            BinOp::Le => "<=",
            BinOp::Gt => ">",
            BinOp::Ge => ">=",
        }
    }
    /// Whether this is a comparison (level 5 of §9).
    #[must_use]
    pub fn is_comparison(self) -> bool {
        matches!(
            self,
            BinOp::Eq | BinOp::Ne | BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge
        )
    }
}

/// The forms of [`Expr`].
#[derive(Debug, Clone, PartialEq)]
pub enum ExprKind {
    /// INTEGER literal.
    Int(i64),
    /// REAL literal.
    Real(f64),
    /// STRING literal.
    Str(String),
    /// TRUE/ON or FALSE/OFF.
    Bool(bool),
    /// A name: variable, constant, predefined constant, or a routine/built-in called without
    /// arguments.
    Name {
        /// The name.
        ident: Box<Ident>,
        /// What it denotes.
        res: Res,
    },
    /// A predefined variable `$NAME` (upper-case, with `$`).
    SysVar {
        /// The name.
        name: Box<str>,
        /// What it denotes ([`Res::SysVar`] once checked).
        res: Res,
    },
    /// `base[i]` or `base[i, j]`.
    Index {
        /// The indexed expression.
        base: Box<Expr>,
        /// The indices.
        indices: Vec<Expr>,
    },
    /// `base.field` (the field may be a `$`-name, stored with its `$`).
    Field {
        /// The record, node, or `$ARM_DATA[n]`.
        base: Box<Expr>,
        /// The field.
        field: Box<Ident>,
    },
    /// `f(args)`.
    Call {
        /// The routine or built-in.
        callee: Box<Ident>,
        /// Arguments.
        args: Vec<Expr>,
        /// What `callee` denotes.
        res: Res,
    },
    /// Unary operator.
    Unary(UnOp, Box<Expr>),
    /// Binary operator.
    Binary(BinOp, Box<Expr>, Box<Expr>),
    /// `(e)`: kept, because an argument in its own parentheses passes by value.
    Paren(Box<Expr>),
    /// `{e1, …, en}` (a joint-value list).
    Aggregate(Vec<Expr>),
}

/// A statement with its span (first token to end of the statement's first line).
#[derive(Debug, Clone, PartialEq)]
pub struct Stmt {
    /// What it is.
    pub kind: StmtKind,
    /// Where it starts and ends.
    pub span: Span,
}

/// OPEN, CLOSE or RELAX.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HandAction {
    /// `OPEN HAND`
    Open,
    /// `CLOSE HAND`
    Close,
    /// `RELAX HAND`
    Relax,
}

/// A `CASE (labels):` arm of SELECT.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// The labels (constants).
    pub labels: Vec<Expr>,
    /// The statements.
    pub body: Vec<Stmt>,
    /// The `CASE` keyword.
    pub span: Span,
}

/// The trigger of a `WHEN` in a condition handler.
#[derive(Debug, Clone, PartialEq)]
pub enum Trigger {
    /// `WHEN AT START`
    AtStart,
    /// `WHEN AT END`
    AtEnd,
    /// `WHEN expr`
    Expr(Expr),
}

/// One `WHEN … DO` of a condition handler.
#[derive(Debug, Clone, PartialEq)]
pub struct When {
    /// What fires it.
    pub trigger: Trigger,
    /// The actions.
    pub body: Vec<Stmt>,
    /// The `WHEN` keyword.
    pub span: Span,
}

/// JOINT, LINEAR or CIRCULAR.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Trajectory {
    /// In joint space.
    Joint,
    /// Straight line of the tool point.
    Linear,
    /// Arc (`TO … VIA …`).
    Circular,
}

/// TOOL, BASE or UFRAME of RELATIVE/ABOUT.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Frame {
    /// The tool frame.
    Tool,
    /// The base frame.
    Base,
    /// The user frame.
    Uframe,
}

/// The destination clause of a motion.
#[derive(Debug, Clone, PartialEq)]
pub enum Dest {
    /// `TO e [VIA v]`
    To {
        /// The target.
        target: Expr,
        /// The via point of a CIRCULAR move.
        via: Option<Expr>,
    },
    /// `NEAR e BY d`
    Near {
        /// The target.
        target: Expr,
        /// The distance [mm].
        by: Expr,
    },
    /// `AWAY d`
    Away(Expr),
    /// `RELATIVE v IN frame`
    Relative {
        /// The translation (VECTOR, mm).
        by: Expr,
        /// The frame of `by`.
        frame: Frame,
    },
    /// `ABOUT v BY a IN frame`
    About {
        /// The axis (VECTOR).
        axis: Expr,
        /// The angle [deg].
        angle: Expr,
        /// The frame of `axis`.
        frame: Frame,
    },
    /// `ALONG pth[i..j]`
    Along {
        /// The PATH variable.
        path: Expr,
        /// First node (default 1).
        from: Option<Expr>,
        /// Last node (default the last; `pth[i]` is `from == to`).
        to: Option<Expr>,
    },
}

/// An item of a WITH clause.
#[derive(Debug, Clone, PartialEq)]
pub enum WithItem {
    /// `$NAME = e`
    Set {
        /// The predefined variable (upper-case with `$`).
        name: String,
        /// Its place.
        span: Span,
        /// What it denotes ([`Res::SysVar`] once checked).
        res: Res,
        /// The value.
        value: Expr,
    },
    /// `CONDITION[n]`
    Condition(Expr),
}

/// A motion statement.
#[derive(Debug, Clone, PartialEq)]
pub struct Move {
    /// MOVEFLY.
    pub fly: bool,
    /// Written `MOVEALONG` (W1).
    pub alias: bool,
    /// `ARM[n]` (default: the PROG_ARM attribute, else 1).
    pub arm: Option<Expr>,
    /// JOINT/LINEAR/CIRCULAR (default: `$MOVE_TYPE`).
    pub trajectory: Option<Trajectory>,
    /// The destination clause.
    pub dest: Dest,
    /// ADVANCE.
    pub advance: bool,
    /// WITH items, inline and block, in order.
    pub with: Vec<WithItem>,
}

/// The forms of [`Stmt`].
#[derive(Debug, Clone, PartialEq)]
pub enum StmtKind {
    /// `target := value`
    Assign {
        /// A designator.
        target: Box<Expr>,
        /// The value.
        value: Box<Expr>,
    },
    /// A routine or built-in procedure call (a bare name, or `name(args)`).
    Call {
        /// The routine or built-in.
        callee: Box<Ident>,
        /// Arguments.
        args: Vec<Expr>,
        /// What `callee` denotes.
        res: Res,
    },
    /// `IF c THEN … [ELSE …] ENDIF`
    If {
        /// Condition.
        cond: Box<Expr>,
        /// THEN part.
        then: Vec<Stmt>,
        /// ELSE part.
        els: Option<Vec<Stmt>>,
    },
    /// `WHILE c DO … ENDWHILE`
    While {
        /// Condition.
        cond: Box<Expr>,
        /// Body.
        body: Vec<Stmt>,
    },
    /// `REPEAT … UNTIL c`
    Repeat {
        /// Body.
        body: Vec<Stmt>,
        /// Exit condition.
        cond: Box<Expr>,
    },
    /// `FOR v := a TO|DOWNTO b DO … ENDFOR`
    For {
        /// The loop variable (a name expression).
        var: Box<Expr>,
        /// First value.
        from: Box<Expr>,
        /// Last value.
        to: Box<Expr>,
        /// DOWNTO.
        down: bool,
        /// Body.
        body: Vec<Stmt>,
    },
    /// `SELECT e OF CASE (…): … [ELSE: …] ENDSELECT`
    Select {
        /// The selector.
        expr: Box<Expr>,
        /// The cases.
        cases: Vec<Case>,
        /// The ELSE part.
        els: Option<Vec<Stmt>>,
    },
    /// `WAIT FOR c`
    WaitFor(Box<Expr>),
    /// `DELAY ms`
    Delay(Box<Expr>),
    /// `PAUSE`
    Pause,
    /// `WAIT sem`
    WaitSem(Box<Expr>),
    /// `SIGNAL sem`
    Signal(Box<Expr>),
    /// `CANCEL sem`
    CancelSem(Box<Expr>),
    /// `OPEN|CLOSE|RELAX HAND n [FOR ARM[m]]`
    Hand {
        /// Which action.
        action: HandAction,
        /// The hand number (`None`: missing, C16; in lenient mode hand 1).
        hand: Option<Box<Expr>>,
        /// `FOR ARM[m]`.
        arm: Option<Box<Expr>>,
    },
    /// A motion.
    Move(Box<Move>),
    /// A condition handler definition.
    Condition {
        /// Its number.
        number: Box<Expr>,
        /// NODISABLE.
        nodisable: bool,
        /// The WHEN parts.
        whens: Vec<When>,
    },
    /// `ENABLE|DISABLE CONDITION[n]`
    EnableCondition {
        /// ENABLE (true) or DISABLE.
        enable: bool,
        /// The condition number.
        number: Box<Expr>,
    },
    /// `WRITE [lun] (items)`
    Write {
        /// LUN_CRT / LUN_TP (default LUN_CRT).
        lun: Option<Box<Expr>>,
        /// Items.
        items: Vec<Expr>,
    },
    /// `PULSE $DOUT[n], ms`
    Pulse {
        /// The output.
        target: Box<Expr>,
        /// Duration [ms].
        ms: Box<Expr>,
    },
    /// `RETURN [(e)]`
    Return(Option<Box<Expr>>),
    /// `EXIT CYCLE`
    ExitCycle,
    /// `BREAK`
    Break,
    /// `CONTINUE`
    Continue,
    /// `CANCEL ALL`
    CancelAll,
    /// `LOCK`
    Lock,
    /// `UNLOCK`
    Unlock,
    /// `RESUME`
    Resume,
    /// `ATTACH ARM[n]` / `DETACH ARM[n]` (parse-only).
    Attach {
        /// DETACH.
        detach: bool,
        /// The arm.
        arm: Box<Expr>,
    },
}

#[cfg(test)]
mod tests {
    use super::{Expr, Ident, Stmt};

    /// A 10 000-line program holds about 10^5 expressions and 10^4 statements: the tree's size
    /// is mostly these two structs (issue 10: they were 176 and 584 bytes, an 18 MB tree whose
    /// fresh pages cost more than checking it). Large, rare parts are boxed; keep it so.
    #[test]
    fn tree_nodes_stay_small() {
        let (stmt, expr, ident) = (
            std::mem::size_of::<Stmt>(),
            std::mem::size_of::<Expr>(),
            std::mem::size_of::<Ident>(),
        );
        assert!(
            stmt <= 88,
            "size_of::<Stmt>() = {stmt} bytes, at most 88 allowed"
        );
        assert!(
            expr <= 96,
            "size_of::<Expr>() = {expr} bytes, at most 96 allowed"
        );
        assert!(
            ident <= 72,
            "size_of::<Ident>() = {ident} bytes, at most 72 allowed"
        );
        let ty = std::mem::size_of::<crate::types::Type>();
        assert!(
            ty <= 16,
            "size_of::<Type>() = {ty} bytes, at most 16 allowed"
        );
    }
}
