//! The built-in functions and procedures of spec §8. Angles in degrees, lengths in mm, CLOCK in
//! simulated seconds; domain errors are R3.

use super::eval::{as_pos, Target};
use super::value::{frame, Pos, Value};
use super::{rt, Interp, R};
use crate::ast::Expr;
use crate::diag::Span;
use crate::tables::BuiltinId;
use std::rc::Rc;

const MIN32: f64 = i32::MIN as f64;
const MAX32: f64 = i32::MAX as f64;

fn to_int32(x: f64, what: &str, span: Span) -> R<Value> {
    if x.is_finite() && (MIN32..=MAX32).contains(&x) {
        Ok(Value::Int(x as i64))
    } else {
        Err(rt(
            "R3",
            span,
            format!("{what} = {x} is outside the INTEGER range -2147483648..2147483647"),
        ))
    }
}

fn finite(x: f64, what: &str, span: Span) -> R<Value> {
    if x.is_finite() {
        Ok(Value::Real(x))
    } else {
        Err(rt("R3", span, format!("{what} overflows REAL")))
    }
}

fn bit(b: i64, span: Span) -> R<u32> {
    if (1..=32).contains(&b) {
        Ok((b - 1) as u32)
    } else {
        Err(rt("R2", span, format!("bit {b} is out of range 1..32")))
    }
}

/// The built-ins the interpreter runs (dispatch without comparing names at each call).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Bi {
    Abs,
    Sqrt,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan2,
    Exp,
    Ln,
    Round,
    Trunc,
    Random,
    Clock,
    StrLen,
    StrCat,
    VarUninit,
    ArmPos,
    ArmJntp,
    Pos,
    Vec,
    PosInv,
    PosFrame,
    PathLen,
    BitTest,
    BitSet,
    BitClear,
    Jnt,
    PosShift,
    PosXtrt,
    PosToJntp,
    JntpToPos,
    NodeApp,
    NodeDel,
    Other,
}

impl Bi {
    /// The built-in of a table name.
    pub(crate) fn of(name: &str) -> Bi {
        match name {
            "ABS" => Bi::Abs,
            "SQRT" => Bi::Sqrt,
            "SIN" => Bi::Sin,
            "COS" => Bi::Cos,
            "TAN" => Bi::Tan,
            "ASIN" => Bi::Asin,
            "ACOS" => Bi::Acos,
            "ATAN2" => Bi::Atan2,
            "EXP" => Bi::Exp,
            "LN" => Bi::Ln,
            "ROUND" => Bi::Round,
            "TRUNC" => Bi::Trunc,
            "RANDOM" => Bi::Random,
            "CLOCK" => Bi::Clock,
            "STR_LEN" => Bi::StrLen,
            "STR_CAT" => Bi::StrCat,
            "VAR_UNINIT" => Bi::VarUninit,
            "ARM_POS" => Bi::ArmPos,
            "ARM_JNTP" => Bi::ArmJntp,
            "POS" => Bi::Pos,
            "VEC" => Bi::Vec,
            "POS_INV" => Bi::PosInv,
            "POS_FRAME" => Bi::PosFrame,
            "PATH_LEN" => Bi::PathLen,
            "BIT_TEST" => Bi::BitTest,
            "BIT_SET" => Bi::BitSet,
            "BIT_CLEAR" => Bi::BitClear,
            "JNT" => Bi::Jnt,
            "POS_SHIFT" => Bi::PosShift,
            "POS_XTRT" => Bi::PosXtrt,
            "POS_TO_JNTP" => Bi::PosToJntp,
            "JNTP_TO_POS" => Bi::JntpToPos,
            "NODE_APP" => Bi::NodeApp,
            "NODE_DEL" => Bi::NodeDel,
            _ => Bi::Other,
        }
    }
}

impl Interp<'_, '_> {
    fn arg_pos(&mut self, e: &Expr) -> R<Pos> {
        let v = self.eval(e)?;
        as_pos(v, e.span)
    }

    fn arg_vec(&mut self, e: &Expr) -> R<[f64; 3]> {
        match self.eval(e)? {
            Value::Vec3(v) => Ok(v),
            other => Err(rt(
                "R9",
                e.span,
                format!("expected a VECTOR, found {}", other.display()),
            )),
        }
    }

    fn arg_str(&mut self, e: &Expr) -> R<Rc<str>> {
        match self.eval(e)? {
            Value::Str(s) => Ok(s),
            other => Err(rt(
                "R9",
                e.span,
                format!("expected a STRING, found {}", other.display()),
            )),
        }
    }

    fn arg_jnt(&mut self, e: &Expr) -> R<Vec<f64>> {
        match self.eval(e)? {
            Value::Jnt(j) => Ok(j),
            other => Err(rt(
                "R9",
                e.span,
                format!("expected a JOINTPOS, found {}", other.display()),
            )),
        }
    }

    fn out(&mut self, e: &Expr, v: Value) -> R<()> {
        let t = self.target(e)?;
        self.write_target(t, v, e)
    }

    /// The arm's joints now [rad/m] (the arm number checked).
    fn joints_now(&mut self, args: &[Expr], span: Span) -> R<Vec<f64>> {
        if let Some(a) = args.first() {
            let n = self.eval_int(a)?;
            self.arm_number(n, a.span)?;
        }
        self.read_time = true;
        self.arm
            .joints_at(self.now)
            .map_err(|f| rt(f.code, span, f.message))
    }

    /// The pose of joints `q` [rad/m] in `$UFRAME`, with `$BASE` and `$TOOL`.
    pub(crate) fn pose_of_joints(&self, q: &[f64], span: Span) -> R<Pos> {
        let base = self.frame_var("$BASE").to_transform();
        let tool = self.frame_var("$TOOL").to_transform();
        let uframe = self.frame_var("$UFRAME").to_transform();
        let (t, cnfg) = self
            .arm
            .pose_of(q, &base, &tool, &uframe)
            .map_err(|f| rt(f.code, span, f.message))?;
        Ok(Pos::from_transform(&t, Rc::from(cnfg.as_str())))
    }

    /// Calls a built-in; its value, or `Uninit` for a procedure.
    #[allow(clippy::too_many_lines)]
    pub(crate) fn call_builtin(&mut self, b: BuiltinId, args: &[Expr], span: Span) -> R<Value> {
        let info = b.info();
        let deg = |x: f64| x.to_radians();
        match self.builtin_kinds[b.0 as usize] {
            Bi::Abs => match self.eval(&args[0])? {
                Value::Int(n) => {
                    if n == i64::from(i32::MIN) {
                        Err(rt("R3", span, "ABS(-2147483648) overflows INTEGER"))
                    } else {
                        Ok(Value::Int(n.abs()))
                    }
                }
                v => Ok(Value::Real(v.num().unwrap_or(0.0).abs())),
            },
            Bi::Sqrt => {
                let x = self.eval_num(&args[0])?;
                if x < 0.0 {
                    return Err(rt(
                        "R3",
                        args[0].span,
                        format!("SQRT({x}): the argument must be ≥ 0"),
                    ));
                }
                Ok(Value::Real(x.sqrt()))
            }
            Bi::Sin => Ok(Value::Real(deg(self.eval_num(&args[0])?).sin())),
            Bi::Cos => Ok(Value::Real(deg(self.eval_num(&args[0])?).cos())),
            Bi::Tan => {
                let x = self.eval_num(&args[0])?;
                finite(deg(x).tan(), &format!("TAN({x})"), span)
            }
            Bi::Asin | Bi::Acos => {
                let x = self.eval_num(&args[0])?;
                if !(-1.0..=1.0).contains(&x) {
                    return Err(rt(
                        "R3",
                        args[0].span,
                        format!("{}({x}): the argument must be in -1..1", info.name),
                    ));
                }
                let r = if info.name == "ASIN" {
                    x.asin()
                } else {
                    x.acos()
                };
                Ok(Value::Real(r.to_degrees()))
            }
            Bi::Atan2 => {
                let y = self.eval_num(&args[0])?;
                let x = self.eval_num(&args[1])?;
                Ok(Value::Real(y.atan2(x).to_degrees()))
            }
            Bi::Exp => {
                let x = self.eval_num(&args[0])?;
                finite(x.exp(), &format!("EXP({x})"), span)
            }
            Bi::Ln => {
                let x = self.eval_num(&args[0])?;
                if x <= 0.0 {
                    return Err(rt(
                        "R3",
                        args[0].span,
                        format!("LN({x}): the argument must be > 0"),
                    ));
                }
                Ok(Value::Real(x.ln()))
            }
            Bi::Round => {
                let x = self.eval_num(&args[0])?;
                to_int32(x.round(), &format!("ROUND({x})"), span)
            }
            Bi::Trunc => {
                let x = self.eval_num(&args[0])?;
                to_int32(x.trunc(), &format!("TRUNC({x})"), span)
            }
            Bi::Random => {
                let r = self.next_random();
                match args.first() {
                    None => Ok(Value::Real((r >> 11) as f64 / (1u64 << 53) as f64)),
                    Some(a) => {
                        let max = self.eval_int(a)?;
                        if max < 1 {
                            return Err(rt(
                                "R3",
                                a.span,
                                format!("RANDOM({max}): the bound must be ≥ 1"),
                            ));
                        }
                        Ok(Value::Int((r % max as u64) as i64))
                    }
                }
            }
            Bi::Clock => {
                self.read_time = true;
                Ok(Value::Real(self.now))
            }
            Bi::StrLen => {
                let s = self.arg_str(&args[0])?;
                Ok(Value::Int(s.chars().count() as i64))
            }
            Bi::StrCat => {
                let a = self.arg_str(&args[0])?;
                let b = self.arg_str(&args[1])?;
                Ok(Value::Str(Rc::from(format!("{a}{b}"))))
            }
            Bi::VarUninit => {
                let v = self.eval_raw(&args[0])?;
                Ok(Value::Bool(matches!(v, Value::Uninit)))
            }
            Bi::ArmPos => {
                let q = self.joints_now(args, span)?;
                Ok(Value::Pos(Box::new(self.pose_of_joints(&q, span)?)))
            }
            Bi::ArmJntp => {
                let q = self.joints_now(args, span)?;
                Ok(Value::Jnt(self.to_language_joints(&q)))
            }
            Bi::Pos => {
                let mut n = [0.0; 6];
                for (k, a) in args.iter().take(6).enumerate() {
                    n[k] = self.eval_num(a)?;
                }
                let cnfg = match args.get(6) {
                    Some(a) => self.arg_str(a)?,
                    None => Rc::from(""),
                };
                Ok(Value::Pos(Box::new(Pos {
                    xyz: [n[0], n[1], n[2]],
                    e: [n[3], n[4], n[5]],
                    cnfg,
                })))
            }
            Bi::Vec => {
                let x = self.eval_num(&args[0])?;
                let y = self.eval_num(&args[1])?;
                let z = self.eval_num(&args[2])?;
                Ok(Value::Vec3([x, y, z]))
            }
            Bi::PosInv => {
                let p = self.arg_pos(&args[0])?;
                Ok(Value::Pos(Box::new(p.inverse())))
            }
            Bi::PosFrame => {
                let c = self.arg_pos(&args[0])?;
                let x = self.arg_pos(&args[1])?;
                let xy = self.arg_pos(&args[2])?;
                let o = match args.get(3) {
                    Some(a) => Some(self.arg_pos(a)?),
                    None => None,
                };
                frame(&c, &x, &xy, o.as_ref())
                    .map(|p| Value::Pos(Box::new(p)))
                    .map_err(|m| rt("R3", span, m))
            }
            Bi::PathLen => match self.eval(&args[0])? {
                Value::Path(n) => Ok(Value::Int(n.len() as i64)),
                _ => Ok(Value::Int(0)),
            },
            Bi::BitTest => {
                let v = self.eval_int(&args[0])?;
                let k = bit(self.eval_int(&args[1])?, args[1].span)?;
                Ok(Value::Bool((v as i32 as u32) >> k & 1 == 1))
            }
            Bi::BitSet | Bi::BitClear => {
                let t = self.target(&args[0])?;
                let cur = match self.read_target(&t, args[0].span)? {
                    Value::Int(n) => n,
                    Value::Uninit => return Err(self.uninit_arg(&args[0])),
                    _ => 0,
                };
                let k = bit(self.eval_int(&args[1])?, args[1].span)?;
                let u = cur as i32 as u32;
                let r = if info.name == "BIT_SET" {
                    u | (1 << k)
                } else {
                    u & !(1 << k)
                };
                self.write_target(t, Value::Int(i64::from(r as i32)), &args[0])?;
                Ok(Value::Uninit)
            }
            Bi::Jnt => {
                let mut j = Vec::with_capacity(args.len() - 1);
                for a in &args[1..] {
                    j.push(self.eval_num(a)?);
                }
                self.out(&args[0], Value::Jnt(j))?;
                Ok(Value::Uninit)
            }
            Bi::PosShift => {
                let t = self.target(&args[0])?;
                let mut p = match self.read_target(&t, args[0].span)? {
                    Value::Pos(p) => *p,
                    Value::Uninit => return Err(self.uninit_arg(&args[0])),
                    other => as_pos(other, args[0].span)?,
                };
                let v = self.arg_vec(&args[1])?;
                for (x, d) in p.xyz.iter_mut().zip(v) {
                    *x += d;
                }
                self.write_target(t, Value::Pos(Box::new(p)), &args[0])?;
                Ok(Value::Uninit)
            }
            Bi::PosXtrt => {
                let p = self.arg_pos(&args[0])?;
                let parts = [p.xyz[0], p.xyz[1], p.xyz[2], p.e[0], p.e[1], p.e[2]];
                for (k, x) in parts.iter().enumerate() {
                    self.out(&args[k + 1], Value::Real(*x))?;
                }
                self.out(&args[7], Value::Str(p.cnfg.clone()))?;
                Ok(Value::Uninit)
            }
            Bi::PosToJntp => {
                let p = self.arg_pos(&args[0])?;
                let near = self
                    .arm
                    .joints_at(self.now)
                    .map_err(|f| rt(f.code, span, f.message))?;
                let base = self.frame_var("$BASE").to_transform();
                let tool = self.frame_var("$TOOL").to_transform();
                let uframe = self.frame_var("$UFRAME").to_transform();
                let q = self
                    .arm
                    .joints_of(&p.to_transform(), &p.cnfg, &near, &base, &tool, &uframe)
                    .map_err(|f| rt(f.code, args[0].span, f.message))?;
                let j = self.to_language_joints(&q);
                self.out(&args[1], Value::Jnt(j))?;
                Ok(Value::Uninit)
            }
            Bi::JntpToPos => {
                let j = self.arg_jnt(&args[0])?;
                let q = self.to_si_joints(&j);
                let p = self.pose_of_joints(&q, args[0].span)?;
                self.out(&args[1], Value::Pos(Box::new(p)))?;
                Ok(Value::Uninit)
            }
            Bi::NodeApp | Bi::NodeDel => {
                let t = self.target(&args[0])?;
                let Target::Place(place) = &t else {
                    return Err(rt("R9", args[0].span, "expected a PATH variable"));
                };
                let mut nodes = match self.load(place) {
                    Value::Path(n) => n,
                    _ => Vec::new(),
                };
                let node_type = match &args[0].ty {
                    crate::types::Type::Path(i) => *i,
                    _ => return Err(rt("R9", args[0].span, "expected a PATH variable")),
                };
                if info.name == "NODE_APP" {
                    let count = match args.get(1) {
                        Some(a) => self.eval_int(a)?,
                        None => 1,
                    };
                    if !(0..=100_000).contains(&count) {
                        return Err(rt(
                            "R2",
                            span,
                            format!("NODE_APP of {count} nodes: 0..100000 at a time"),
                        ));
                    }
                    let node = Value::initial(&crate::types::Type::Node(node_type), self.prog);
                    for _ in 0..count {
                        nodes.push(node.clone());
                    }
                } else {
                    let i = self.eval_int(&args[1])?;
                    if i < 1 || i as usize > nodes.len() {
                        return Err(rt(
                            "R2",
                            args[1].span,
                            format!("NODE_DEL of node {i}: the path has {} node(s)", nodes.len()),
                        ));
                    }
                    nodes.remove((i - 1) as usize);
                }
                let place = place.clone();
                self.store(&place, Value::Path(nodes), span, &args[0])?;
                Ok(Value::Uninit)
            }
            Bi::Other => Err(rt(
                "R9",
                span,
                format!("built-in {} is not supported at run time", info.name),
            )),
        }
    }

    fn uninit_arg(&self, e: &Expr) -> Box<crate::diag::Diagnostic> {
        rt(
            "R1",
            e.span,
            format!("'{}' is uninitialised", super::eval::describe(e)),
        )
    }

    /// splitmix64: RANDOM's generator, seeded by `RunOptions::seed`.
    fn next_random(&mut self) -> u64 {
        self.rng = self.rng.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.rng;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
}
