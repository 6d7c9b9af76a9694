//! The predefined names of the subset: `$`-variables (spec §7), predefined constants (§2, §7)
//! and built-in functions and procedures (§8).

use crate::types::Type;

/// The value set an INTEGER enum constant or variable belongs to, so that
/// `$TERM_TYPE := FLY_NORM` is caught (C7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// `$MOVE_TYPE`: JOINT LINEAR CIRCULAR.
    MoveType,
    /// `$TERM_TYPE`: FINE COARSE NOSETTLE JNT_FINE JNT_COARSE.
    TermType,
    /// `$FLY_TYPE`: FLY_NORM FLY_CART.
    FlyType,
    /// `$FLY_TRAJ`: FLY_TOL FLY_PASS FLY_AUTO FLY_FROM.
    FlyTraj,
    /// `$SPD_OPT`: SPD_CONST SPD_LIN SPD_JNT SPD_ROT, and soave's SPD_TOPP.
    SpdOpt,
    /// `$ORNT_TYPE`: RS_WORLD RS_TRAJ EUL_WORLD WRIST_JNT.
    OrntType,
    /// WRITE's unit: LUN_CRT LUN_TP.
    Lun,
}

impl Group {
    /// The variable (or place) that takes this group's values.
    #[must_use]
    pub fn owner(self) -> &'static str {
        match self {
            Group::MoveType => "$MOVE_TYPE",
            Group::TermType => "$TERM_TYPE",
            Group::FlyType => "$FLY_TYPE",
            Group::FlyTraj => "$FLY_TRAJ",
            Group::SpdOpt => "$SPD_OPT",
            Group::OrntType => "$ORNT_TYPE",
            Group::Lun => "WRITE's unit",
        }
    }
}

/// The type of a predefined variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SvType {
    /// INTEGER
    Int,
    /// REAL
    Real,
    /// BOOLEAN
    Bool,
    /// POSITION
    Pos,
    /// JOINTPOS
    Jnt,
    /// `$ARM_DATA[n]`
    ArmData,
}

impl SvType {
    /// As a [`Type`].
    #[must_use]
    pub fn ty(self) -> Type {
        match self {
            SvType::Int => Type::Integer,
            SvType::Real => Type::Real,
            SvType::Bool => Type::Boolean,
            SvType::Pos => Type::Position,
            SvType::Jnt => Type::JointPos(None),
            SvType::ArmData => Type::ArmData,
        }
    }
}

/// A predefined variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SysVarInfo {
    /// Upper-case, with `$`.
    pub name: &'static str,
    /// Element type (of `$X[i]` for an indexed one).
    pub ty: SvType,
    /// Needs one INTEGER index (`$DIN[i]`).
    pub indexed: bool,
    /// Read-only (C8 on assignment).
    pub readonly: bool,
    /// Allowed in a WITH clause (§6).
    pub with: bool,
    /// The enum group of its values.
    pub group: Option<Group>,
    /// Only a PATH node field (NODEDEF), not a variable.
    pub node_field: bool,
}

/// Index into [`SYSVARS`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct SysVarId(pub u16);

const fn sv(name: &'static str, ty: SvType) -> SysVarInfo {
    SysVarInfo {
        name,
        ty,
        indexed: false,
        readonly: false,
        with: false,
        group: None,
        node_field: false,
    }
}
const fn port(name: &'static str, ty: SvType, readonly: bool) -> SysVarInfo {
    SysVarInfo {
        indexed: true,
        readonly,
        ..sv(name, ty)
    }
}
const fn ro(name: &'static str, ty: SvType) -> SysVarInfo {
    SysVarInfo {
        readonly: true,
        ..sv(name, ty)
    }
}
const fn with(name: &'static str, ty: SvType, group: Option<Group>) -> SysVarInfo {
    SysVarInfo {
        with: true,
        group,
        ..sv(name, ty)
    }
}

/// The predefined variables of §7.
pub static SYSVARS: &[SysVarInfo] = &[
    port("$DIN", SvType::Bool, true),
    port("$DOUT", SvType::Bool, false),
    port("$IN", SvType::Bool, true),
    port("$OUT", SvType::Bool, false),
    port("$FDIN", SvType::Bool, true),
    port("$FDOUT", SvType::Bool, false),
    port("$SDI", SvType::Bool, true),
    port("$SDO", SvType::Bool, false),
    port("$GI", SvType::Int, true),
    port("$GO", SvType::Int, false),
    port("$AIN", SvType::Int, true),
    port("$AOUT", SvType::Int, false),
    port("$TIMER", SvType::Int, false),
    sv("$BASE", SvType::Pos),
    sv("$TOOL", SvType::Pos),
    sv("$UFRAME", SvType::Pos),
    with("$MOVE_TYPE", SvType::Int, Some(Group::MoveType)),
    with("$TERM_TYPE", SvType::Int, Some(Group::TermType)),
    with("$TOL_FINE", SvType::Real, None),
    with("$TOL_COARSE", SvType::Real, None),
    sv("$TOL_JNT_FINE", SvType::Real),
    sv("$TOL_JNT_COARSE", SvType::Real),
    sv("$TOL_TOUT", SvType::Int),
    with("$FLY_TYPE", SvType::Int, Some(Group::FlyType)),
    with("$FLY_TRAJ", SvType::Int, Some(Group::FlyTraj)),
    with("$FLY_PER", SvType::Int, None),
    with("$FLY_DIST", SvType::Real, None),
    with("$SPD_OPT", SvType::Int, Some(Group::SpdOpt)),
    with("$LIN_SPD", SvType::Real, None),
    with("$ROT_SPD", SvType::Real, None),
    with("$ORNT_TYPE", SvType::Int, Some(Group::OrntType)),
    with("$PROG_SPD_OVR", SvType::Int, None),
    with("$PROG_ACC_OVR", SvType::Int, None),
    with("$PROG_DEC_OVR", SvType::Int, None),
    sv("$ARM_OVR", SvType::Int),
    with("$ARM_SPD_OVR", SvType::Int, None),
    with("$ARM_ACC_OVR", SvType::Int, None),
    with("$ARM_DEC_OVR", SvType::Int, None),
    sv("$GEN_OVR", SvType::Int),
    sv("$STRESS_PER", SvType::Int),
    sv("$CNFG_CARE", SvType::Bool),
    sv("$TURN_CARE", SvType::Bool),
    sv("$SING_CARE", SvType::Bool),
    sv("$JNT_MTURN", SvType::Bool),
    SysVarInfo {
        indexed: true,
        readonly: true,
        ..sv("$ARM_DATA", SvType::ArmData)
    },
    ro("$CAL_SYS", SvType::Jnt),
    ro("$HOME", SvType::Jnt),
    ro("$PROG_ARM", SvType::Int),
    ro("$NUM_MB_AHEAD", SvType::Int),
    ro("$CYCLE", SvType::Int),
    SysVarInfo {
        node_field: true,
        ..sv("$MAIN_POS", SvType::Pos)
    },
    SysVarInfo {
        node_field: true,
        ..sv("$MAIN_JNTP", SvType::Jnt)
    },
];

/// `$`-names of the controller that the subset does not support (C6 says so instead of
/// "unknown").
pub static UNSUPPORTED_SYSVARS: &[&str] = &[
    "$HAND_TYPE",
    "$SYNC_ARM",
    "$WEAVE_NUM",
    "$CONV_ACT",
    "$SYS_CALL",
    "$ERROR",
    "$JNT_LIMIT_AREA",
    "$APPL_ID",
    "$PAR",
    "$SENSOR_ENBL",
];

/// The fields of `$ARM_DATA[n]`: name and type.
pub static ARM_DATA_FIELDS: &[(&str, SvType)] = &[
    ("CAL_SYS", SvType::Jnt),
    ("ARM_OVR", SvType::Int),
    ("ARM_SPD_OVR", SvType::Int),
    ("ARM_ACC_OVR", SvType::Int),
    ("ARM_DEC_OVR", SvType::Int),
];

/// Looks a `$`-name up (upper-case, with `$`).
#[must_use]
pub fn sysvar(name: &str) -> Option<SysVarId> {
    SYSVARS
        .iter()
        .position(|s| s.name == name)
        .map(|i| SysVarId(i as u16))
}

impl SysVarId {
    /// The table entry.
    #[must_use]
    pub fn info(self) -> &'static SysVarInfo {
        &SYSVARS[self.0 as usize]
    }
}

/// A predefined constant's value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PredefValue {
    /// INTEGER (the enums and MAXINT/MININT).
    Int(i64),
    /// STRING (NL).
    Str(&'static str),
}

/// A predefined constant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PredefInfo {
    /// Upper-case name.
    pub name: &'static str,
    /// Its value.
    pub value: PredefValue,
    /// Its enum group.
    pub group: Option<Group>,
}

/// Index into [`PREDEFS`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PredefId(pub u16);

impl PredefId {
    /// The table entry.
    #[must_use]
    pub fn info(self) -> &'static PredefInfo {
        &PREDEFS[self.0 as usize]
    }
}

const fn en(name: &'static str, v: i64, g: Group) -> PredefInfo {
    PredefInfo {
        name,
        value: PredefValue::Int(v),
        group: Some(g),
    }
}

/// The predefined constants. Enum values are the project's (spec §2 [I]); values of different
/// groups differ, so that a value assigned to the wrong variable is also wrong at run time.
pub static PREDEFS: &[PredefInfo] = &[
    en("JOINT", 1, Group::MoveType),
    en("LINEAR", 2, Group::MoveType),
    en("CIRCULAR", 3, Group::MoveType),
    en("FINE", 11, Group::TermType),
    en("COARSE", 12, Group::TermType),
    en("NOSETTLE", 13, Group::TermType),
    en("JNT_FINE", 14, Group::TermType),
    en("JNT_COARSE", 15, Group::TermType),
    en("FLY_NORM", 21, Group::FlyType),
    en("FLY_CART", 22, Group::FlyType),
    en("FLY_TOL", 31, Group::FlyTraj),
    en("FLY_PASS", 32, Group::FlyTraj),
    en("FLY_AUTO", 33, Group::FlyTraj),
    en("FLY_FROM", 34, Group::FlyTraj),
    en("SPD_CONST", 41, Group::SpdOpt),
    en("SPD_LIN", 42, Group::SpdOpt),
    en("SPD_JNT", 43, Group::SpdOpt),
    en("SPD_ROT", 44, Group::SpdOpt),
    // soave's own value [I]: a move that stops is timed by TOPP (docs/pdl2.md).
    en("SPD_TOPP", 45, Group::SpdOpt),
    en("RS_WORLD", 51, Group::OrntType),
    en("RS_TRAJ", 52, Group::OrntType),
    en("EUL_WORLD", 53, Group::OrntType),
    en("WRIST_JNT", 54, Group::OrntType),
    en("LUN_CRT", 61, Group::Lun),
    en("LUN_TP", 62, Group::Lun),
    PredefInfo {
        name: "NL",
        value: PredefValue::Str("\n"),
        group: None,
    },
    PredefInfo {
        name: "MAXINT",
        value: PredefValue::Int(i32::MAX as i64),
        group: None,
    },
    PredefInfo {
        name: "MININT",
        value: PredefValue::Int(i32::MIN as i64),
        group: None,
    },
];

/// Controller constants outside the subset (C6 instead of C4).
pub static UNSUPPORTED_CONSTS: &[&str] = &[
    "FLY_HIGH", "SPD_SPN", "SPD_AUX1", "SPD_AUX2", "SPD_AUX3", "LUN_NULL", "LUN_SIO",
];

/// Looks a predefined constant up (upper-case).
#[must_use]
pub fn predef(name: &str) -> Option<PredefId> {
    PREDEFS
        .iter()
        .position(|s| s.name == name)
        .map(|i| PredefId(i as u16))
}

impl PredefInfo {
    /// Its type.
    #[must_use]
    pub fn ty(&self) -> Type {
        match self.value {
            PredefValue::Int(_) => Type::Integer,
            PredefValue::Str(s) => Type::String(s.len() as u32),
        }
    }
}

/// What a built-in argument must be.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Arg {
    /// INTEGER or REAL.
    Num,
    /// INTEGER.
    Int,
    /// STRING.
    Str,
    /// POSITION.
    Pos,
    /// VECTOR.
    Vec,
    /// JOINTPOS.
    Jnt,
    /// PATH.
    Path,
    /// A variable of any type (VAR_UNINIT).
    AnyVar,
    /// A REAL variable written by the procedure.
    OutReal,
    /// A STRING variable written by the procedure.
    OutStr,
    /// A POSITION variable written (or updated) by the procedure.
    OutPos,
    /// A JOINTPOS variable written by the procedure.
    OutJnt,
    /// An INTEGER variable updated by the procedure.
    OutInt,
    /// A PATH variable updated by the procedure.
    OutPath,
}

impl Arg {
    /// Whether the argument must be a variable (passed by reference and written).
    #[must_use]
    pub fn is_out(self) -> bool {
        matches!(
            self,
            Arg::AnyVar
                | Arg::OutReal
                | Arg::OutStr
                | Arg::OutPos
                | Arg::OutJnt
                | Arg::OutInt
                | Arg::OutPath
        )
    }
    /// Whether a value of type `t` fits.
    #[must_use]
    pub fn accepts(self, t: &Type) -> bool {
        if t.is_error() {
            return true;
        }
        match self {
            Arg::Num => t.is_numeric(),
            Arg::Int | Arg::OutInt => *t == Type::Integer,
            Arg::OutReal => *t == Type::Real,
            Arg::Str | Arg::OutStr => matches!(t, Type::String(_)),
            Arg::Pos | Arg::OutPos => *t == Type::Position,
            Arg::Vec => *t == Type::Vector,
            Arg::Jnt => matches!(t, Type::JointPos(_) | Type::Aggregate(_)),
            Arg::OutJnt => matches!(t, Type::JointPos(_)),
            Arg::Path | Arg::OutPath => matches!(t, Type::Path(_)),
            Arg::AnyVar => true,
        }
    }
    /// For messages.
    #[must_use]
    pub fn describe(self) -> &'static str {
        match self {
            Arg::Num => "a number",
            Arg::Int => "an INTEGER",
            Arg::Str => "a STRING",
            Arg::Pos => "a POSITION",
            Arg::Vec => "a VECTOR",
            Arg::Jnt => "a JOINTPOS",
            Arg::Path => "a PATH",
            Arg::AnyVar => "a variable",
            Arg::OutReal => "a REAL variable",
            Arg::OutStr => "a STRING variable",
            Arg::OutPos => "a POSITION variable",
            Arg::OutJnt => "a JOINTPOS variable",
            Arg::OutInt => "an INTEGER variable",
            Arg::OutPath => "a PATH variable",
        }
    }
}

/// The result of a built-in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ret {
    /// A procedure: no value.
    None,
    /// INTEGER.
    Int,
    /// REAL.
    Real,
    /// BOOLEAN.
    Bool,
    /// POSITION.
    Pos,
    /// VECTOR.
    Vec,
    /// JOINTPOS.
    Jnt,
    /// The type of the first argument (ABS).
    SameAsFirst,
    /// STRING as long as both arguments together (STR_CAT).
    StrCat,
    /// REAL without an argument, INTEGER with one (RANDOM).
    Random,
}

/// A built-in function or procedure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BuiltinInfo {
    /// Upper-case name.
    pub name: &'static str,
    /// Argument kinds; the last one repeats up to `max` when `max > args.len()`.
    pub args: &'static [Arg],
    /// Fewest arguments.
    pub min: usize,
    /// Most arguments.
    pub max: usize,
    /// Result.
    pub ret: Ret,
}

/// Index into [`BUILTINS`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct BuiltinId(pub u16);

impl BuiltinId {
    /// The table entry.
    #[must_use]
    pub fn info(self) -> &'static BuiltinInfo {
        &BUILTINS[self.0 as usize]
    }
}

const fn f(
    name: &'static str,
    args: &'static [Arg],
    min: usize,
    max: usize,
    ret: Ret,
) -> BuiltinInfo {
    BuiltinInfo {
        name,
        args,
        min,
        max,
        ret,
    }
}

const NUM7: &[Arg] = &[
    Arg::Num,
    Arg::Num,
    Arg::Num,
    Arg::Num,
    Arg::Num,
    Arg::Num,
    Arg::Str,
];
const XTRT: &[Arg] = &[
    Arg::Pos,
    Arg::OutReal,
    Arg::OutReal,
    Arg::OutReal,
    Arg::OutReal,
    Arg::OutReal,
    Arg::OutReal,
    Arg::OutStr,
];

/// The built-ins of §8. Angles in degrees, CLOCK in seconds.
pub static BUILTINS: &[BuiltinInfo] = &[
    f("ABS", &[Arg::Num], 1, 1, Ret::SameAsFirst),
    f("SQRT", &[Arg::Num], 1, 1, Ret::Real),
    f("SIN", &[Arg::Num], 1, 1, Ret::Real),
    f("COS", &[Arg::Num], 1, 1, Ret::Real),
    f("TAN", &[Arg::Num], 1, 1, Ret::Real),
    f("ASIN", &[Arg::Num], 1, 1, Ret::Real),
    f("ACOS", &[Arg::Num], 1, 1, Ret::Real),
    f("ATAN2", &[Arg::Num, Arg::Num], 2, 2, Ret::Real),
    f("EXP", &[Arg::Num], 1, 1, Ret::Real),
    f("LN", &[Arg::Num], 1, 1, Ret::Real),
    f("ROUND", &[Arg::Num], 1, 1, Ret::Int),
    f("TRUNC", &[Arg::Num], 1, 1, Ret::Int),
    f("RANDOM", &[Arg::Int], 0, 1, Ret::Random),
    f("CLOCK", &[], 0, 0, Ret::Real),
    f("STR_LEN", &[Arg::Str], 1, 1, Ret::Int),
    f("STR_CAT", &[Arg::Str, Arg::Str], 2, 2, Ret::StrCat),
    f("VAR_UNINIT", &[Arg::AnyVar], 1, 1, Ret::Bool),
    f("ARM_POS", &[Arg::Int], 0, 1, Ret::Pos),
    f("ARM_JNTP", &[Arg::Int], 0, 1, Ret::Jnt),
    f("POS", NUM7, 7, 7, Ret::Pos),
    f("VEC", &[Arg::Num, Arg::Num, Arg::Num], 3, 3, Ret::Vec),
    f("POS_INV", &[Arg::Pos], 1, 1, Ret::Pos),
    f(
        "POS_FRAME",
        &[Arg::Pos, Arg::Pos, Arg::Pos, Arg::Pos],
        3,
        4,
        Ret::Pos,
    ),
    f("PATH_LEN", &[Arg::Path], 1, 1, Ret::Int),
    f("BIT_TEST", &[Arg::Int, Arg::Int], 2, 2, Ret::Bool),
    f("JNT", &[Arg::OutJnt, Arg::Num], 2, 11, Ret::None),
    f("POS_SHIFT", &[Arg::OutPos, Arg::Vec], 2, 2, Ret::None),
    f("POS_XTRT", XTRT, 8, 8, Ret::None),
    f("POS_TO_JNTP", &[Arg::Pos, Arg::OutJnt], 2, 2, Ret::None),
    f("JNTP_TO_POS", &[Arg::Jnt, Arg::OutPos], 2, 2, Ret::None),
    f("BIT_SET", &[Arg::OutInt, Arg::Int], 2, 2, Ret::None),
    f("BIT_CLEAR", &[Arg::OutInt, Arg::Int], 2, 2, Ret::None),
    f("NODE_APP", &[Arg::OutPath, Arg::Int], 1, 2, Ret::None),
    f("NODE_DEL", &[Arg::OutPath, Arg::Int], 2, 2, Ret::None),
];

/// Looks a built-in up (upper-case).
#[must_use]
pub fn builtin(name: &str) -> Option<BuiltinId> {
    BUILTINS
        .iter()
        .position(|s| s.name == name)
        .map(|i| BuiltinId(i as u16))
}

impl BuiltinInfo {
    /// The kind of argument `i` (the last kind repeats).
    #[must_use]
    pub fn arg(&self, i: usize) -> Arg {
        self.args[i.min(self.args.len().saturating_sub(1))]
    }
}

/// Words that cannot be names (spec §2: identifiers are not reserved words). JOINT, LINEAR and
/// CIRCULAR are predefined constants instead (`$MOVE_TYPE := LINEAR`); attribute words, START
/// and ALL are keywords only where they are expected.
pub static RESERVED: &[&str] = &[
    "PROGRAM",
    "BEGIN",
    "END",
    "CYCLE",
    "CONST",
    "TYPE",
    "VAR",
    "ROUTINE",
    "IMPORT",
    "EXPORTED",
    "FROM",
    "GLOBAL",
    "NOSAVE",
    "RECORD",
    "ENDRECORD",
    "NODEDEF",
    "ENDNODEDEF",
    "INTEGER",
    "REAL",
    "BOOLEAN",
    "STRING",
    "VECTOR",
    "POSITION",
    "JOINTPOS",
    "XTNDPOS",
    "ARRAY",
    "OF",
    "PATH",
    "SEMAPHORE",
    "FOR",
    "ARM",
    "IF",
    "THEN",
    "ELSE",
    "ENDIF",
    "WHILE",
    "DO",
    "ENDWHILE",
    "TO",
    "DOWNTO",
    "ENDFOR",
    "REPEAT",
    "UNTIL",
    "SELECT",
    "CASE",
    "ENDSELECT",
    "WAIT",
    "DELAY",
    "PAUSE",
    "SIGNAL",
    "OPEN",
    "CLOSE",
    "RELAX",
    "HAND",
    "MOVE",
    "MOVEFLY",
    "MOVEALONG",
    "ADVANCE",
    "WITH",
    "ENDMOVE",
    "VIA",
    "NEAR",
    "BY",
    "AWAY",
    "RELATIVE",
    "IN",
    "ABOUT",
    "ALONG",
    "TOOL",
    "BASE",
    "UFRAME",
    "CONDITION",
    "NODISABLE",
    "WHEN",
    "AT",
    "ENDCONDITION",
    "ENABLE",
    "DISABLE",
    "WRITE",
    "PULSE",
    "RETURN",
    "EXIT",
    "BREAK",
    "CONTINUE",
    "CANCEL",
    "LOCK",
    "UNLOCK",
    "RESUME",
    "AND",
    "OR",
    "XOR",
    "NOT",
    "DIV",
    "MOD",
    "SHL",
    "SHR",
    "ROL",
    "ROR",
    "TRUE",
    "FALSE",
    "ON",
    "OFF",
    "ATTACH",
    "DETACH",
    "GOTO",
];

/// Whether `upper` is a reserved word.
#[must_use]
pub fn is_reserved(upper: &str) -> bool {
    RESERVED.contains(&upper)
}
