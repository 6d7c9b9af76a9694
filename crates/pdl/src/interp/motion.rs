//! Motion statements (spec §6, §10): each is evaluated into [`MoveCommand`]s in SI units, with
//! the modal variables sampled at the statement and its WITH overrides applied, and queued on
//! the arm; the clock then moves to the arm's resume time.

use super::eval::describe;
use super::sysvars::{group_member, validate};
use super::value::{Pos, Value};
use super::{rt, Interp, QueuedMove, R};
use crate::arm::{
    Destination, FlyTraj, FlyType, MoveCommand, MoveKind, MoveSettings, OrntType, RelFrame, SpdOpt,
    Target, TermType,
};
use crate::ast::{Dest, Expr, ExprKind, Frame, Move, Res, Trajectory, WithItem};
use crate::diag::Span;
use crate::run::EventKind;
use crate::tables::{self, Group, SysVarId};
use crate::types::Type;

impl Interp<'_, '_> {
    /// A value as a motion target.
    fn target_of(&self, v: Value, span: Span) -> R<Target> {
        match v {
            Value::Pos(p) => Ok(Target::Pose {
                pose: p.to_transform(),
                config: p.cnfg.to_string(),
            }),
            Value::Jnt(j) => {
                let n = self.arm.axes();
                if j.len() != n {
                    return Err(rt(
                        "R4",
                        span,
                        format!(
                            "the joint target has {} value(s); the arm has {n} axes",
                            j.len()
                        ),
                    ));
                }
                Ok(Target::Joints(self.to_si_joints(&j)))
            }
            Value::Xtnd(_) => Err(rt(
                "R9",
                span,
                "XTNDPOS targets are parse-only: not supported at run time",
            )),
            other => Err(rt(
                "R9",
                span,
                format!("{} is not a motion target", other.display()),
            )),
        }
    }

    fn eval_target(&mut self, e: &Expr) -> R<Target> {
        let v = self.eval(e)?;
        self.target_of(v, e.span)
    }

    /// The name of a destination variable, for the timeline.
    fn target_name(e: &Expr) -> Option<String> {
        match &e.kind {
            ExprKind::Name {
                res: Res::Global(_) | Res::Local { .. } | Res::Param { .. },
                ..
            }
            | ExprKind::Index { .. }
            | ExprKind::Field { .. } => Some(describe(e)),
            ExprKind::SysVar { name, .. } => Some(name.to_string()),
            _ => None,
        }
    }

    /// Reads a modal variable, the statement's WITH value first.
    fn modal(&self, with: &[(SysVarId, Value)], name: &str) -> Value {
        if let Some(id) = tables::sysvar(name) {
            if let Some((_, v)) = with.iter().find(|(w, _)| *w == id) {
                return v.clone();
            }
            return self.sys_get(id);
        }
        Value::Uninit
    }

    fn modal_num(&self, with: &[(SysVarId, Value)], name: &str) -> f64 {
        self.modal(with, name).num().unwrap_or(0.0)
    }

    fn modal_enum(&self, with: &[(SysVarId, Value)], name: &str, g: Group) -> &'static str {
        match self.modal(with, name) {
            Value::Int(n) => group_member(g, n).unwrap_or(""),
            _ => "",
        }
    }

    fn modal_pos(&self, with: &[(SysVarId, Value)], name: &str) -> Pos {
        match self.modal(with, name) {
            Value::Pos(p) => *p,
            _ => Pos::identity(),
        }
    }

    /// The settings of a move, in SI units.
    fn settings(&self, with: &[(SysVarId, Value)]) -> MoveSettings {
        let n = |s: &str| self.modal_num(with, s);
        let term_type = match self.modal_enum(with, "$TERM_TYPE", Group::TermType) {
            "COARSE" => TermType::Coarse,
            "NOSETTLE" => TermType::NoSettle,
            "JNT_FINE" => TermType::JntFine,
            "JNT_COARSE" => TermType::JntCoarse,
            _ => TermType::Fine,
        };
        let fly_type = match self.modal_enum(with, "$FLY_TYPE", Group::FlyType) {
            "FLY_CART" => FlyType::Cart,
            _ => FlyType::Norm,
        };
        let fly_traj = match self.modal_enum(with, "$FLY_TRAJ", Group::FlyTraj) {
            "FLY_TOL" => FlyTraj::Tol,
            "FLY_PASS" => FlyTraj::Pass,
            "FLY_FROM" => FlyTraj::From,
            _ => FlyTraj::Auto,
        };
        let spd_opt = match self.modal_enum(with, "$SPD_OPT", Group::SpdOpt) {
            "SPD_LIN" => SpdOpt::Lin,
            "SPD_JNT" => SpdOpt::Jnt,
            "SPD_ROT" => SpdOpt::Rot,
            "SPD_TOPP" => SpdOpt::Topp,
            _ => SpdOpt::Const,
        };
        let ornt_type = match self.modal_enum(with, "$ORNT_TYPE", Group::OrntType) {
            "RS_TRAJ" => OrntType::RsTraj,
            "EUL_WORLD" => OrntType::EulWorld,
            "WRIST_JNT" => OrntType::WristJnt,
            _ => OrntType::RsWorld,
        };
        let pct = |names: &[&str]| names.iter().fold(100.0, |acc, s| acc * n(s) / 100.0);
        MoveSettings {
            term_type,
            tol_fine: n("$TOL_FINE") * 1e-3,
            tol_coarse: n("$TOL_COARSE") * 1e-3,
            tol_jnt_fine: n("$TOL_JNT_FINE").to_radians(),
            tol_jnt_coarse: n("$TOL_JNT_COARSE").to_radians(),
            tol_tout: n("$TOL_TOUT") * 1e-3,
            fly_type,
            fly_traj,
            fly_per: n("$FLY_PER"),
            fly_dist: n("$FLY_DIST") * 1e-3,
            spd_opt,
            lin_spd: n("$LIN_SPD"),
            rot_spd: n("$ROT_SPD"),
            ornt_type,
            speed_override: pct(&["$GEN_OVR", "$ARM_OVR", "$PROG_SPD_OVR", "$ARM_SPD_OVR"]),
            acc_override: pct(&["$PROG_ACC_OVR", "$ARM_ACC_OVR"]),
            dec_override: pct(&["$PROG_DEC_OVR", "$ARM_DEC_OVR"]),
            base: self.modal_pos(with, "$BASE").to_transform(),
            tool: self.modal_pos(with, "$TOOL").to_transform(),
            uframe: self.modal_pos(with, "$UFRAME").to_transform(),
            // Read-only (C8), so always its default, 3.
            queue_depth: self.modal_num(with, "$NUM_MB_AHEAD") as usize,
        }
    }

    fn rel_frame(f: Frame) -> RelFrame {
        match f {
            Frame::Tool => RelFrame::Tool,
            Frame::Base => RelFrame::Base,
            Frame::Uframe => RelFrame::User,
        }
    }

    /// Runs a motion statement.
    pub(crate) fn motion(&mut self, m: &Move, span: Span) -> R<()> {
        let arm = match &m.arm {
            Some(a) => {
                let n = self.eval_int(a)?;
                self.arm_number(n, a.span)?;
                n
            }
            None => match self.sys_named("$PROG_ARM") {
                Value::Int(n) => n,
                _ => 1,
            },
        };
        // WITH overrides, for this move only.
        let mut with: Vec<(SysVarId, Value)> = Vec::new();
        let mut conditions: Vec<i64> = Vec::new();
        for w in &m.with {
            match w {
                WithItem::Set {
                    res: Res::SysVar(id),
                    value,
                    span: wspan,
                    ..
                } => {
                    let v = self.eval(value)?.coerce(&id.info().ty.ty());
                    validate(*id, &v, *wspan)?;
                    with.push((*id, v));
                }
                WithItem::Set { name, span, .. } => {
                    return Err(rt("R9", *span, format!("{name} is not resolved")))
                }
                WithItem::Condition(e) => {
                    let n = self.handler_number(e)?;
                    conditions.push(n);
                }
            }
        }
        let kind = match m.trajectory {
            Some(Trajectory::Joint) => MoveKind::Joint,
            Some(Trajectory::Linear) => MoveKind::Linear,
            Some(Trajectory::Circular) => MoveKind::Circular,
            None => match self.modal_enum(&with, "$MOVE_TYPE", Group::MoveType) {
                "LINEAR" => MoveKind::Linear,
                "CIRCULAR" => MoveKind::Circular,
                _ => MoveKind::Joint,
            },
        };
        let settings = self.settings(&with);
        let make = |dest, name: Option<String>, fly: bool, advance: bool, settings| MoveCommand {
            arm: arm as u32,
            kind,
            dest,
            fly,
            advance,
            settings,
            target_name: name,
            line: span.line,
        };
        match &m.dest {
            Dest::To { target, via } => {
                let to = self.eval_target(target)?;
                let dest = match via {
                    Some(v) => Destination::Circular {
                        via: self.eval_target(v)?,
                        to,
                    },
                    None => Destination::To(to),
                };
                let cmd = make(dest, Self::target_name(target), m.fly, m.advance, settings);
                self.queue(&cmd, span, &conditions)
            }
            Dest::Near { target, by } => {
                let t = self.eval_target(target)?;
                let d = self.eval_num(by)?;
                let cmd = make(
                    Destination::Near {
                        target: t,
                        distance: d * 1e-3,
                    },
                    Self::target_name(target),
                    m.fly,
                    m.advance,
                    settings,
                );
                self.queue(&cmd, span, &conditions)
            }
            Dest::Away(d) => {
                let d = self.eval_num(d)?;
                let cmd = make(
                    Destination::Away { distance: d * 1e-3 },
                    None,
                    m.fly,
                    m.advance,
                    settings,
                );
                self.queue(&cmd, span, &conditions)
            }
            Dest::Relative { by, frame } => {
                let v = self.vector(by)?;
                let cmd = make(
                    Destination::Relative {
                        by: [v[0] * 1e-3, v[1] * 1e-3, v[2] * 1e-3],
                        frame: Self::rel_frame(*frame),
                    },
                    None,
                    m.fly,
                    m.advance,
                    settings,
                );
                self.queue(&cmd, span, &conditions)
            }
            Dest::About { axis, angle, frame } => {
                let v = self.vector(axis)?;
                if v.iter().all(|x| *x == 0.0) {
                    return Err(rt(
                        "R3",
                        axis.span,
                        "ABOUT needs a non-zero axis, found VEC(0, 0, 0)",
                    ));
                }
                let a = self.eval_num(angle)?;
                let cmd = make(
                    Destination::About {
                        axis: v,
                        angle: a.to_radians(),
                        frame: Self::rel_frame(*frame),
                    },
                    None,
                    m.fly,
                    m.advance,
                    settings,
                );
                self.queue(&cmd, span, &conditions)
            }
            Dest::Along { path, from, to } => {
                let nodes = match self.eval(path)? {
                    Value::Path(n) => n,
                    other => {
                        return Err(rt(
                            "R9",
                            path.span,
                            format!("ALONG needs a PATH, found {}", other.display()),
                        ))
                    }
                };
                let len = nodes.len() as i64;
                let first = match from {
                    Some(e) => self.eval_int(e)?,
                    None => 1,
                };
                let last = match (to, from) {
                    (Some(e), _) => self.eval_int(e)?,
                    (None, Some(_)) => first,
                    (None, None) => len,
                };
                for (k, e) in [(first, from), (last, to)] {
                    if k < 1 || k > len {
                        let sp = e.as_ref().map_or(path.span, |e| e.span);
                        return Err(rt(
                            "R2",
                            sp,
                            format!(
                                "node {k} of '{}' is out of range: the path has {len} node(s)",
                                describe(path)
                            ),
                        ));
                    }
                }
                let Type::Path(ti) = path.ty else {
                    return Err(rt("R9", path.span, "ALONG needs a PATH"));
                };
                let fields = &self.prog.types[ti].fields;
                let field = |key: &str| fields.iter().position(|f| f.name.key == key);
                let (fpos, fjnt, fspd) =
                    (field("$MAIN_POS"), field("$MAIN_JNTP"), field("$LIN_SPD"));
                let step: i64 = if last >= first { 1 } else { -1 };
                let mut i = first;
                loop {
                    let Value::Record(vals) = &nodes[(i - 1) as usize] else {
                        return Err(rt("R9", path.span, "a PATH node is not a record"));
                    };
                    let dest = match (fpos.map(|k| &vals[k]), fjnt.map(|k| &vals[k])) {
                        (Some(v @ Value::Pos(_)), _) | (_, Some(v @ Value::Jnt(_))) => {
                            self.target_of(v.clone(), path.span)?
                        }
                        _ => {
                            return Err(rt(
                                "R1",
                                path.span,
                                format!(
                                    "node {i} of '{}' has no destination: $MAIN_POS or $MAIN_JNTP is uninitialised",
                                    describe(path)
                                ),
                            ))
                        }
                    };
                    let mut s = settings.clone();
                    if let Some(Value::Real(v)) = fspd.map(|k| &vals[k]) {
                        if !(*v > 0.0 && v.is_finite()) {
                            return Err(rt(
                                "R3",
                                path.span,
                                format!("node {i}: $LIN_SPD = {v} must be > 0"),
                            ));
                        }
                        s.lin_spd = *v;
                    }
                    let last_node = i == last;
                    let cmd = make(
                        Destination::To(dest),
                        Some(format!("{}.NODE[{i}]", describe(path))),
                        m.fly,
                        m.advance || !last_node,
                        s,
                    );
                    self.queue(&cmd, span, &conditions)?;
                    if last_node {
                        break;
                    }
                    i += step;
                }
                Ok(())
            }
        }
    }

    fn vector(&mut self, e: &Expr) -> R<[f64; 3]> {
        match self.eval(e)? {
            Value::Vec3(v) => Ok(v),
            other => Err(rt(
                "R9",
                e.span,
                format!("expected a VECTOR, found {}", other.display()),
            )),
        }
    }

    /// Queues one command and moves the clock to its resume time.
    fn queue(&mut self, cmd: &MoveCommand, span: Span, conditions: &[i64]) -> R<()> {
        let q = self
            .arm
            .queue(self.now, cmd)
            .map_err(|f| rt(f.code, span, f.message))?;
        let event = self.events.len();
        self.event_at(
            q.start,
            EventKind::Move {
                motion: cmd.kind,
                start: q.start,
                end: q.end,
                target: cmd.target_name.clone(),
            },
        );
        self.moves.push(QueuedMove {
            event,
            index: q.index,
        });
        for &n in conditions {
            self.attach(n, q.start, q.end);
        }
        if q.resume_at.is_finite() {
            let queued_at = self.now;
            self.advance_to(q.resume_at)?;
            if cmd.advance && q.resume_at > queued_at {
                // An ADVANCE move that had to wait: the queue was full ($NUM_MB_AHEAD).
                self.event_at(
                    queued_at,
                    EventKind::Wait {
                        start: queued_at,
                        end: self.now,
                    },
                );
            }
        }
        Ok(())
    }
}
