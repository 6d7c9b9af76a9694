//! The predefined variables of spec §7: their defaults, the ports, `$TIMER`, and the checks on
//! what a program may store in them.

use super::value::{Pos, Value};
use super::{rt, Interp, R};
use crate::diag::Span;
use crate::run::{EventKind, IoValue};
use crate::tables::{self, Group, PredefValue, SvType, SysVarId, PREDEFS, SYSVARS};

/// Highest port index.
pub(crate) const MAX_PORT: i64 = 4096;

/// The default of a non-indexed predefined variable (project decisions, docs/pdl2.md).
fn default_of(name: &str) -> Value {
    let c = |n: &str| Value::Int(predef_int(n));
    match name {
        "$BASE" | "$TOOL" | "$UFRAME" => Value::Pos(Box::new(Pos::identity())),
        "$MOVE_TYPE" => c("JOINT"),
        "$TERM_TYPE" => c("FINE"),
        "$TOL_FINE" => Value::Real(1.0),
        "$TOL_COARSE" => Value::Real(5.0),
        "$TOL_JNT_FINE" => Value::Real(0.1),
        "$TOL_JNT_COARSE" => Value::Real(1.0),
        "$TOL_TOUT" => Value::Int(5000),
        "$FLY_TYPE" => c("FLY_NORM"),
        "$FLY_TRAJ" => c("FLY_AUTO"),
        "$FLY_PER" => Value::Int(100),
        "$FLY_DIST" => Value::Real(10.0),
        "$SPD_OPT" => c("SPD_CONST"),
        "$LIN_SPD" => Value::Real(1.0),
        "$ROT_SPD" => Value::Real(1.0),
        "$ORNT_TYPE" => c("RS_WORLD"),
        "$PROG_SPD_OVR" | "$PROG_ACC_OVR" | "$PROG_DEC_OVR" | "$ARM_OVR" | "$ARM_SPD_OVR"
        | "$ARM_ACC_OVR" | "$ARM_DEC_OVR" | "$GEN_OVR" => Value::Int(100),
        "$STRESS_PER" => Value::Int(50),
        "$CNFG_CARE" | "$TURN_CARE" | "$SING_CARE" => Value::Bool(true),
        "$JNT_MTURN" => Value::Bool(false),
        "$PROG_ARM" => Value::Int(1),
        "$NUM_MB_AHEAD" => Value::Int(3),
        "$CYCLE" => Value::Int(0),
        _ => Value::Uninit,
    }
}

/// The value of a predefined INTEGER constant (JOINT, FINE, …).
pub(crate) fn predef_int(name: &str) -> i64 {
    PREDEFS
        .iter()
        .find_map(|p| match p.value {
            PredefValue::Int(v) if p.name == name => Some(v),
            _ => None,
        })
        .unwrap_or(0)
}

/// The names of a group's constants, for messages.
fn group_names(g: Group) -> String {
    PREDEFS
        .iter()
        .filter(|p| p.group == Some(g))
        .map(|p| p.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// The constant of group `g` with value `v`, if any.
pub(crate) fn group_member(g: Group, v: i64) -> Option<&'static str> {
    PREDEFS.iter().find_map(|p| match p.value {
        PredefValue::Int(x) if x == v && p.group == Some(g) => Some(p.name),
        _ => None,
    })
}

/// Checks a value stored into a predefined variable: enum groups, overrides in 1..100,
/// speeds > 0, tolerances and times ≥ 0.
pub(crate) fn validate(id: SysVarId, v: &Value, span: Span) -> R<()> {
    let info = id.info();
    let name = info.name;
    if let (Some(g), Value::Int(n)) = (info.group, v) {
        if group_member(g, *n).is_none() {
            return Err(rt(
                "R3",
                span,
                format!("{n} is not a value of {name} (one of {})", group_names(g)),
            ));
        }
        return Ok(());
    }
    let x = v.num();
    let bad = |allowed: &str| {
        Err(rt(
            "R3",
            span,
            format!("{} is not allowed for {name}: {allowed}", v.display()),
        ))
    };
    match (name, x) {
        (
            "$PROG_SPD_OVR" | "$PROG_ACC_OVR" | "$PROG_DEC_OVR" | "$ARM_OVR" | "$ARM_SPD_OVR"
            | "$ARM_ACC_OVR" | "$ARM_DEC_OVR" | "$GEN_OVR",
            Some(x),
        ) if !(1.0..=100.0).contains(&x) => bad("an override is 1..100 %"),
        ("$FLY_PER" | "$STRESS_PER", Some(x)) if !(0.0..=100.0).contains(&x) => {
            bad("a percentage is 0..100")
        }
        ("$LIN_SPD" | "$ROT_SPD", Some(x)) if !(x > 0.0 && x.is_finite()) => {
            bad("a speed is a number > 0")
        }
        (
            "$TOL_FINE" | "$TOL_COARSE" | "$TOL_JNT_FINE" | "$TOL_JNT_COARSE" | "$TOL_TOUT",
            Some(x),
        ) if !(x >= 0.0 && x.is_finite()) => bad("a tolerance or timeout is ≥ 0"),
        _ => Ok(()),
    }
}

impl Interp<'_, '_> {
    pub(crate) fn initial_sysvars(&mut self) -> Vec<Value> {
        let prog_arm = self
            .prog
            .attrs
            .iter()
            .find_map(|(a, _)| match a {
                crate::ast::Attr::ProgArm(n) => Some(*n),
                _ => None,
            })
            .unwrap_or(1);
        SYSVARS
            .iter()
            .map(|s| match s.name {
                "$PROG_ARM" => Value::Int(prog_arm),
                "$CAL_SYS" => Value::Jnt(vec![0.0; self.arm.axes()]),
                "$HOME" => match self.arm.joints_at(0.0) {
                    Ok(q) => Value::Jnt(self.to_language_joints(&q)),
                    Err(_) => Value::Uninit,
                },
                n => default_of(n),
            })
            .collect()
    }

    pub(crate) fn set_cycle(&mut self, n: i64) {
        if let Some(id) = tables::sysvar("$CYCLE") {
            self.sys[id.0 as usize] = Value::Int(n);
        }
    }

    /// Reads a non-indexed predefined variable.
    pub(crate) fn sys_get(&self, id: SysVarId) -> Value {
        self.sys[id.0 as usize].clone()
    }

    /// Checks a port index (R2).
    pub(crate) fn port_index(id: SysVarId, index: i64, span: Span) -> R<()> {
        if (1..=MAX_PORT).contains(&index) {
            Ok(())
        } else {
            Err(rt(
                "R2",
                span,
                format!(
                    "{}[{index}]: the index is out of range 1..{MAX_PORT}",
                    id.info().name
                ),
            ))
        }
    }

    /// Reads `$X[index]`.
    pub(crate) fn port_get(&mut self, id: SysVarId, index: i64, span: Span) -> R<Value> {
        Self::port_index(id, index, span)?;
        let info = id.info();
        if info.name == "$TIMER" {
            self.read_time = true;
            let (t0, v0) = self.timers.get(&index).copied().unwrap_or((0.0, 0));
            let ms = v0 as f64 + ((self.now - t0) * 1000.0).round();
            return Ok(Value::Int(wrap32(ms as i64)));
        }
        Ok(self
            .ports
            .get(&(id.0, index))
            .cloned()
            .unwrap_or(match info.ty {
                SvType::Bool => Value::Bool(false),
                _ => Value::Int(0),
            }))
    }

    /// Writes `$X[index] := v` (an output event for an output port).
    pub(crate) fn port_set(&mut self, id: SysVarId, index: i64, v: Value, span: Span) -> R<()> {
        Self::port_index(id, index, span)?;
        let info = id.info();
        if info.name == "$TIMER" {
            let ms = match v {
                Value::Int(n) => n,
                other => other.num().unwrap_or(0.0) as i64,
            };
            self.timers.insert(index, (self.now, ms));
            return Ok(());
        }
        let port = format!("{}[{index}]", info.name);
        let value = io_value(&v);
        self.ports.insert((id.0, index), v);
        self.event(EventKind::Output { port, value });
        Ok(())
    }

    /// Writes a non-indexed predefined variable (validated).
    pub(crate) fn sys_set(&mut self, id: SysVarId, v: Value, span: Span) -> R<()> {
        let v = v.coerce(&id.info().ty.ty());
        validate(id, &v, span)?;
        self.sys[id.0 as usize] = v;
        Ok(())
    }

    /// Joint values [rad/m] to the language's [deg/mm].
    pub(crate) fn to_language_joints(&self, q: &[f64]) -> Vec<f64> {
        let pr = self.arm.prismatic();
        q.iter()
            .enumerate()
            .map(|(i, x)| {
                if pr.get(i).copied().unwrap_or(false) {
                    x * 1e3
                } else {
                    x.to_degrees()
                }
            })
            .collect()
    }

    /// Joint values [deg/mm] to SI [rad/m].
    pub(crate) fn to_si_joints(&self, q: &[f64]) -> Vec<f64> {
        let pr = self.arm.prismatic();
        q.iter()
            .enumerate()
            .map(|(i, x)| {
                if pr.get(i).copied().unwrap_or(false) {
                    x * 1e-3
                } else {
                    x.to_radians()
                }
            })
            .collect()
    }

    /// A frame variable ($BASE, $TOOL, $UFRAME) as a POSITION.
    pub(crate) fn frame_var(&self, name: &str) -> Pos {
        match tables::sysvar(name).map(|id| self.sys_get(id)) {
            Some(Value::Pos(p)) => *p,
            _ => Pos::identity(),
        }
    }
}

/// An INTEGER wrapped to 32 bits (the controller's counters).
fn wrap32(v: i64) -> i64 {
    i64::from(v as i32)
}

/// A port value for the timeline.
pub(crate) fn io_value(v: &Value) -> IoValue {
    match v {
        Value::Bool(b) => IoValue::Bool(*b),
        other => IoValue::Number(other.num().unwrap_or(0.0)),
    }
}

/// A scenario value as a port value.
pub(crate) fn from_io(v: IoValue) -> Value {
    match v {
        IoValue::Bool(b) => Value::Bool(b),
        IoValue::Number(x) => Value::Int(x as i64),
    }
}
