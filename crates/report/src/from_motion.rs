//! A report of a planned [`Motion`]: its samples, moves, blends, targets and certificate.

use crate::error::Result;
use crate::{Blend, Event, MoveSpan, Report, Samples, Target};
use serde_json::json;
use soave_motion::Motion;

impl Report {
    /// The report of `motion` sampled every `period` [s] (the last sample at the end), on its
    /// arm drawn from the kinematics. Targets are the moves' final joint vectors, labelled
    /// `P1`, `P2`, ...; the summary holds the cycle time and the limit certificate.
    ///
    /// # Errors
    /// [`crate::Error::Motion`] for a `period` that is not finite and > 0 (or gives too many
    /// samples).
    pub fn from_motion(motion: &Motion, period: f64) -> Result<Self> {
        let model = motion.model();
        let m = motion.sample(period)?;
        let samples = Samples {
            dof: m.dof,
            time: m.time,
            q: m.q,
            qd: m.qd,
            qdd: m.qdd,
            jerk: Some(m.jerk),
            tcp: Some(m.tcp_position),
        };
        let mut r = Report::new(model, samples)?;
        r.title = format!(
            "soave motion: {} ({} moves, {:.3} s)",
            model.name(),
            motion.len(),
            motion.duration()
        );
        let blends = motion.blends();
        let mut data = model.data();
        let targets = motion.targets();
        for mv in motion.moves() {
            let blend = blends
                .iter()
                .find(|b| b.from == mv.index)
                .map(|b| b.end - b.start);
            let label = format!("P{}", mv.index + 1);
            r.moves.push(MoveSpan {
                kind: mv.kind.to_string(),
                target: Some(label.clone()),
                start: mv.start,
                end: mv.end,
                line: None,
                blend,
            });
            r.events.push(Event {
                time: mv.start,
                end: Some(mv.end),
                kind: if mv.kind == "dwell" {
                    "wait".into()
                } else {
                    "move".into()
                },
                line: None,
                label: format!("{} move to {label}", mv.kind),
                move_index: Some(mv.index),
            });
            if mv.kind != "dwell" {
                let p = soave_robot::forward_kinematics(model, &mut data, targets[mv.index])?;
                let v = p.translation.vector;
                r.targets.push(Target {
                    label,
                    position: [v.x, v.y, v.z],
                    time: mv.end,
                    fly: blend.is_some(),
                });
            }
        }
        r.blends = blends
            .iter()
            .map(|b| Blend {
                from: b.from,
                start: b.start,
                end: b.end,
            })
            .collect();
        let c = motion.certificate();
        r.summary
            .insert("cycle_time".into(), json!(motion.duration()));
        r.summary.insert("moves".into(), json!(motion.len()));
        r.summary.insert("robot".into(), json!(model.name()));
        r.summary.insert("limits_held".into(), json!(c.holds(1e-9)));
        r.summary
            .insert("velocity_use".into(), json!(c.velocity_use));
        r.summary
            .insert("acceleration_use".into(), json!(c.acceleration_use));
        r.summary.insert("torque_use".into(), json!(c.torque_use));
        Ok(r)
    }
}
