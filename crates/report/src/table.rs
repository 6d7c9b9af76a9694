//! The table of moves: for each move, its kind, target, timing, blend, and the use of each
//! joint's limits over the samples of the move, with the binding joint (the one closest to a
//! limit).

use crate::{Limits, Samples};
use serde::Serialize;

/// A move as the program ran it (the input of the table).
#[derive(Debug, Clone, PartialEq)]
pub struct MoveSpan {
    /// `joint`, `linear`, `circular`, `dwell`, ...
    pub kind: String,
    /// The target's name, if it has one.
    pub target: Option<String>,
    /// Start [s] on the program's clock.
    pub start: f64,
    /// End [s].
    pub end: f64,
    /// The program line, 1-based.
    pub line: Option<u32>,
    /// Duration of its blend into the next move [s]; `None` when it stops at its target.
    pub blend: Option<f64>,
}

/// A row of the moves table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MoveRow {
    /// Index of the move, from 0.
    pub index: usize,
    /// Kind.
    pub kind: String,
    /// The target's name, if it has one.
    pub target: Option<String>,
    /// Start [s].
    pub start: f64,
    /// End [s].
    pub end: f64,
    /// The program line.
    pub line: Option<u32>,
    /// Blend duration into the next move [s].
    pub blend: Option<f64>,
    /// The joint whose use of a limit is the highest during the move (from 0).
    pub binding: Option<usize>,
    /// Which limit that is: `velocity`, `acceleration` or `torque`.
    pub binding_limit: Option<&'static str>,
    /// Per joint: how far into its range from the middle the joint goes (1 at a limit).
    pub use_position: Vec<f64>,
    /// Per joint: peak |qd| / velocity limit (0 where unlimited).
    pub use_velocity: Vec<f64>,
    /// Per joint: peak |qdd| / acceleration limit.
    pub use_acceleration: Vec<f64>,
    /// Per joint: peak |torque| / effort limit (empty when torques were not computed).
    pub use_torque: Vec<f64>,
}

/// The rows of the table. `torque` is `n x dof` (sample after sample) or empty.
#[must_use]
pub fn rows(
    samples: &Samples,
    limits: &Limits,
    torque: &[f64],
    spans: &[MoveSpan],
) -> Vec<MoveRow> {
    let d = samples.dof;
    let t = &samples.time;
    spans
        .iter()
        .enumerate()
        .map(|(index, s)| {
            let a = t.partition_point(|&x| x < s.start);
            let b = t.partition_point(|&x| x <= s.end).max(a);
            let mut up = vec![0.0; d];
            let mut uv = vec![0.0; d];
            let mut ua = vec![0.0; d];
            let mut ut = if torque.is_empty() {
                Vec::new()
            } else {
                vec![0.0; d]
            };
            for i in a..b {
                for j in 0..d {
                    let k = i * d + j;
                    let (lo, hi) = (limits.lower[j], limits.upper[j]);
                    if lo.is_finite() && hi.is_finite() && hi > lo {
                        let (mid, half) = ((lo + hi) / 2.0, (hi - lo) / 2.0);
                        up[j] = f64::max(up[j], (samples.q[k] - mid).abs() / half);
                    }
                    uv[j] = f64::max(uv[j], ratio(samples.qd[k], limits.velocity[j]));
                    ua[j] = f64::max(ua[j], ratio(samples.qdd[k], limits.acceleration[j]));
                    if !ut.is_empty() {
                        ut[j] = f64::max(ut[j], ratio(torque[k], limits.effort[j]));
                    }
                }
            }
            let mut binding = None;
            let mut best = 0.0;
            for j in 0..d {
                let mut cands = vec![("velocity", uv[j]), ("acceleration", ua[j])];
                if !ut.is_empty() {
                    cands.push(("torque", ut[j]));
                }
                for (what, u) in cands {
                    if u > best {
                        best = u;
                        binding = Some((j, what));
                    }
                }
            }
            MoveRow {
                index,
                kind: s.kind.clone(),
                target: s.target.clone(),
                start: s.start,
                end: s.end,
                line: s.line,
                blend: s.blend,
                binding: binding.map(|b| b.0),
                binding_limit: binding.map(|b| b.1),
                use_position: up,
                use_velocity: uv,
                use_acceleration: ua,
                use_torque: ut,
            }
        })
        .collect()
}

fn ratio(v: f64, limit: f64) -> f64 {
    if limit.is_finite() && limit > 0.0 {
        v.abs() / limit
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binding_joint_is_the_one_nearest_a_limit() {
        // two joints, three samples; joint 1 reaches 90 % of its velocity limit in move 0
        let s = Samples {
            dof: 2,
            time: vec![0.0, 1.0, 2.0],
            q: vec![0.0, 0.0, 0.5, 0.0, 1.0, 0.0],
            qd: vec![0.1, 0.9, 0.2, 0.1, 0.0, 0.0],
            qdd: vec![0.0, 0.0, 0.0, 0.0, 0.5, 0.0],
            jerk: None,
            tcp: None,
        };
        let l = Limits {
            lower: vec![-1.0, -1.0],
            upper: vec![1.0, 1.0],
            velocity: vec![1.0, 1.0],
            acceleration: vec![1.0, f64::INFINITY],
            jerk: vec![f64::INFINITY; 2],
            effort: vec![f64::INFINITY; 2],
        };
        let spans = [
            MoveSpan {
                kind: "joint".into(),
                target: None,
                start: 0.0,
                end: 1.0,
                line: Some(3),
                blend: None,
            },
            MoveSpan {
                kind: "joint".into(),
                target: Some("p".into()),
                start: 1.0,
                end: 2.0,
                line: None,
                blend: None,
            },
        ];
        let r = rows(&s, &l, &[], &spans);
        assert_eq!(r[0].binding, Some(1));
        assert_eq!(r[0].binding_limit, Some("velocity"));
        assert!((r[0].use_velocity[1] - 0.9).abs() < 1e-15);
        assert!((r[0].use_position[0] - 0.5).abs() < 1e-15);
        // move 1 covers samples 1 and 2: the acceleration 0.5 of joint 0 binds
        assert_eq!(r[1].binding, Some(0));
        assert_eq!(r[1].binding_limit, Some("acceleration"));
        assert!((r[1].use_position[0] - 1.0).abs() < 1e-15);
    }
}
