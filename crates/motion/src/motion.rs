//! A planned program: one exact joint trajectory, its timing and its limit certificate.

use crate::error::{Error, Result};
use crate::program::{blend_state, Body, Step};
use crate::segment::{JointState, Workspace};
use crate::torque::{self, CubicWindow};
use crate::window::{Extremes, Term};
use rayon::prelude::*;
use soave_robot::{JointKind, Model, Transform};
use std::sync::Arc;

/// Torque points per part below which the certificate's grid is not split (handing a part to
/// another thread costs microseconds; a point, eval plus RNEA, about 0.3 us).
const TORQUE_POINTS_PER_THREAD: usize = 4000;

/// One piece of the timeline: a move alone, or the blend of a move into the next.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Piece {
    Solo(usize),
    Blend(usize),
}

/// A move that was slowed (uniform time scaling: velocities / factor, accelerations /
/// factor²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slowdown {
    /// The move's index.
    pub index: usize,
    /// Its total slow-down factor (new duration / planned duration), > 1.
    pub factor: f64,
    /// The part needed for the move alone to keep the joint limits (1 when none).
    pub for_limits: f64,
    /// The part needed for its blends to keep the joint limits (1 when none).
    pub for_blends: f64,
}

/// When a move runs on the program's clock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoveTiming {
    /// Index of the move.
    pub index: usize,
    /// Kind of segment ("joint", "linear", "dwell", ...).
    pub kind: &'static str,
    /// Start [s] (inside the previous blend when it blends in).
    pub start: f64,
    /// End [s] (inside the next blend when it blends out).
    pub end: f64,
}

/// A blend on the program's clock: move `from` blends into move `from + 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlendTiming {
    /// Index of the move that blends out.
    pub from: usize,
    /// Start [s].
    pub start: f64,
    /// End [s].
    pub end: f64,
}

/// The limit certificate of a planned program, per joint. A use is the peak over the limit
/// (0 where the model gives no limit).
#[derive(Debug, Clone, PartialEq)]
pub struct Certificate {
    /// Peak |qd| [rad/s or m/s]: exact for joint moves and their blends, otherwise from a grid
    /// no coarser than the control period plus both sides of every break.
    pub peak_velocity: Vec<f64>,
    /// Peak |qdd| (as `peak_velocity`).
    pub peak_acceleration: Vec<f64>,
    /// Peak |jerk| inside the pieces (0 for laws without jerk, such as the trapezoid).
    pub peak_jerk: Vec<f64>,
    /// Peak |torque| [N·m or N] (rigid bodies, gravity, friction, armature): over joint moves
    /// and their blends a rigorous upper bound (interval inverse dynamics, branch and bound,
    /// within [`crate::torque::TOLERANCE`] of the effort limit above `torque_reached`); over
    /// other segments the largest on the control period's grid plus both sides of every break.
    pub peak_torque: Vec<f64>,
    /// Largest |torque| computed at a point of the motion (a torque the motion reaches;
    /// `peak_torque` is at least this).
    pub torque_reached: Vec<f64>,
    /// Lowest q reached.
    pub min_position: Vec<f64>,
    /// Highest q reached.
    pub max_position: Vec<f64>,
    /// peak_velocity / velocity limit.
    pub velocity_use: Vec<f64>,
    /// peak_acceleration / acceleration limit.
    pub acceleration_use: Vec<f64>,
    /// peak_torque / effort limit.
    pub torque_use: Vec<f64>,
    /// Number of points where the torque was computed.
    pub torque_points: usize,
    /// Number of interval enclosures of the torque (time boxes of the branch and bound).
    pub torque_boxes: usize,
}

impl Certificate {
    /// Whether every peak is within its limit (with `tolerance`, relative) and every position
    /// within the joint range.
    #[must_use]
    pub fn holds(&self, tolerance: f64) -> bool {
        let ok = |u: &[f64]| u.iter().all(|&x| x <= 1.0 + tolerance);
        ok(&self.velocity_use) && ok(&self.acceleration_use) && ok(&self.torque_use)
    }
}

/// Samples of a planned program on a time grid (row-major: sample after sample).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MotionSamples {
    /// Number of joints.
    pub dof: usize,
    /// Times [s], the last exactly at the end.
    pub time: Vec<f64>,
    /// q, `n x dof`.
    pub q: Vec<f64>,
    /// qd, `n x dof`.
    pub qd: Vec<f64>,
    /// qdd, `n x dof`.
    pub qdd: Vec<f64>,
    /// jerk, `n x dof` (0 where the law defines none).
    pub jerk: Vec<f64>,
    /// Tool position in the world [m], `n x 3`.
    pub tcp_position: Vec<f64>,
    /// Tool twist in world axes (linear [m/s], angular [rad/s]), `n x 6`.
    pub tcp_twist: Vec<f64>,
}

/// A planned program: one exact joint trajectory from rest to rest.
#[derive(Debug, Clone)]
pub struct Motion {
    model: Arc<Model>,
    steps: Vec<Arc<Step>>,
    period: f64,
    scales: Vec<f64>,
    overlaps: Vec<f64>,
    starts: Vec<f64>,
    piece_starts: Vec<f64>,
    pieces: Vec<Piece>,
    duration: f64,
    certificate: Certificate,
    slowed: Vec<Slowdown>,
}

impl Motion {
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn assemble(
        model: &Arc<Model>,
        steps: &[Arc<Step>],
        period: f64,
        scales: Vec<f64>,
        overlaps: Vec<f64>,
        starts: Vec<f64>,
        pieces: Vec<(f64, Piece)>,
        duration: f64,
        kinematic: Extremes,
        slowed: Vec<Slowdown>,
    ) -> Result<Self> {
        let dof = model.dof();
        let mut m = Motion {
            model: Arc::clone(model),
            steps: steps.to_vec(),
            period,
            scales,
            overlaps,
            starts,
            piece_starts: pieces.iter().map(|p| p.0).collect(),
            pieces: pieces.iter().map(|p| p.1).collect(),
            duration,
            certificate: Certificate {
                peak_velocity: kinematic.velocity,
                peak_acceleration: kinematic.acceleration,
                peak_jerk: kinematic.jerk,
                peak_torque: vec![0.0; dof],
                torque_reached: vec![0.0; dof],
                min_position: kinematic.qmin,
                max_position: kinematic.qmax,
                velocity_use: vec![0.0; dof],
                acceleration_use: vec![0.0; dof],
                torque_use: vec![0.0; dof],
                torque_points: 0,
                torque_boxes: 0,
            },
            slowed,
        };
        m.torques()?;
        let c = &mut m.certificate;
        let use_of = |peak: f64, limit: f64| if limit.is_finite() { peak / limit } else { 0.0 };
        for (j, joint) in model.joints().iter().enumerate() {
            let l = joint.limits;
            c.velocity_use[j] = use_of(c.peak_velocity[j], l.velocity);
            c.acceleration_use[j] = use_of(c.peak_acceleration[j], l.planning_acceleration());
            c.torque_use[j] = use_of(c.peak_torque[j], l.effort);
        }
        Ok(m)
    }

    /// The torque part of the certificate: joint moves and their blends by the branch and
    /// bound of [`crate::torque`] (a rigorous bound), other segments on the control period's
    /// grid plus both sides of every break (sampled).
    fn torques(&mut self) -> Result<()> {
        let dof = self.model.dof();
        let mut windows = Vec::new();
        let mut sampled = vec![false; self.pieces.len()];
        for (k, piece) in self.pieces.iter().enumerate() {
            let t0 = self.piece_starts[k];
            let t1 = self
                .piece_starts
                .get(k + 1)
                .copied()
                .unwrap_or(self.duration);
            let joint = |i: usize| match &self.steps[i].body {
                Body::Joint(mv, _) => Some(mv),
                Body::Other(_) => None,
            };
            match *piece {
                Piece::Solo(i) => match joint(i) {
                    Some(mv) => {
                        let s = self.starts[i];
                        let term = Term {
                            mv,
                            scale: self.scales[i],
                            offset: 0.0,
                        };
                        CubicWindow::collect(
                            &[term],
                            &self.steps[i].qi,
                            s,
                            t0 - s,
                            t1 - s,
                            &mut windows,
                        );
                    }
                    None => sampled[k] = true,
                },
                Piece::Blend(i) => match (joint(i), joint(i + 1)) {
                    (Some(ma), Some(mb)) => {
                        let s = self.starts[i];
                        let terms = [
                            Term {
                                mv: ma,
                                scale: self.scales[i],
                                offset: 0.0,
                            },
                            Term {
                                mv: mb,
                                scale: self.scales[i + 1],
                                offset: self.starts[i + 1] - s,
                            },
                        ];
                        CubicWindow::collect(
                            &terms,
                            &self.steps[i].qi,
                            s,
                            t0 - s,
                            t1 - s,
                            &mut windows,
                        );
                    }
                    _ => sampled[k] = true,
                },
            }
        }
        let limits: Vec<f64> = self
            .model
            .joints()
            .iter()
            .map(|j| j.limits.effort)
            .collect();
        let mut data = self.model.data();
        let b = torque::bound(&self.model, &mut data, &windows, &limits)?;
        let mut peak = b.bound;
        let mut reached = b.reached;

        // The other segments: sampled.
        let mut times = Vec::new();
        if sampled.iter().any(|&s| s) {
            times = soave_traj::grid(0.0, self.duration, self.period)?;
            for (i, step) in self.steps.iter().enumerate() {
                for b in step.segment().breaks() {
                    let t = self.starts[i] + b * self.scales[i];
                    let eps = 1e-9 * t.abs().max(1.0);
                    times.extend([t - eps, t + eps]);
                }
            }
            for &t in &self.piece_starts {
                let eps = 1e-9 * t.abs().max(1.0);
                times.extend([t - eps, t + eps]);
            }
            times.retain(|&t| (0.0..=self.duration).contains(&t) && sampled[self.piece_at(t)]);
        }
        // The grid splits into ranges that threads share (each with its own workspace); the
        // peaks do not depend on the split.
        let parts = soave_traj::parallel::threads()
            .min(times.len() / TORQUE_POINTS_PER_THREAD)
            .max(1);
        let this = &*self;
        let chunk = times.len().div_ceil(parts).max(1);
        let run = |ts: &[f64]| -> Result<Vec<f64>> {
            let mut ws = Workspace::new(&this.model);
            let mut s = JointState::zeros(dof);
            let mut peak = vec![0.0; dof];
            for &t in ts {
                this.eval(t, &mut ws, &mut s)?;
                let tau = soave_robot::rnea(&this.model, &mut ws.data, &s.q, &s.qd, &s.qdd)?;
                for (p, x) in peak.iter_mut().zip(tau) {
                    *p = f64::max(*p, x.abs());
                }
            }
            Ok(peak)
        };
        // The ranges run on rayon's pool, shared by the whole process (no threads started per
        // plan).
        let results: Vec<Result<Vec<f64>>> = if parts <= 1 {
            vec![run(&times)]
        } else {
            times.par_chunks(chunk).map(run).collect()
        };
        for r in results {
            for (j, x) in r?.into_iter().enumerate() {
                peak[j] = peak[j].max(x);
                reached[j] = reached[j].max(x);
            }
        }
        let c = &mut self.certificate;
        c.peak_torque = peak;
        c.torque_reached = reached;
        c.torque_points = times.len() + b.points;
        c.torque_boxes = b.boxes;
        Ok(())
    }

    /// The arm.
    #[must_use]
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Number of joints.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.model.dof()
    }

    /// Total duration [s].
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The control period [s] the certificate used.
    #[must_use]
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Number of moves.
    #[must_use]
    pub fn len(&self) -> usize {
        self.steps.len()
    }

    /// Always false: a motion has at least one move.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }

    /// The limit certificate.
    #[must_use]
    pub fn certificate(&self) -> &Certificate {
        &self.certificate
    }

    /// The moves that were slowed, and by how much.
    #[must_use]
    pub fn slowed(&self) -> &[Slowdown] {
        &self.slowed
    }

    /// Each move's start and end on the program's clock.
    #[must_use]
    pub fn moves(&self) -> Vec<MoveTiming> {
        self.steps
            .iter()
            .enumerate()
            .map(|(i, s)| MoveTiming {
                index: i,
                kind: s.segment().kind(),
                start: self.starts[i],
                end: self.starts[i] + s.segment().duration() * self.scales[i],
            })
            .collect()
    }

    /// Each move's final joint vector: its target (a move that blends out passes near it
    /// instead of through it).
    #[must_use]
    pub fn targets(&self) -> Vec<&[f64]> {
        self.steps.iter().map(|s| s.qf.as_slice()).collect()
    }

    /// Each blend's start and end on the program's clock.
    #[must_use]
    pub fn blends(&self) -> Vec<BlendTiming> {
        self.overlaps
            .iter()
            .enumerate()
            .filter(|(_, &o)| o > 0.0)
            .map(|(i, &o)| {
                let end = self.starts[i] + self.steps[i].segment().duration() * self.scales[i];
                BlendTiming {
                    from: i,
                    start: end - o,
                    end,
                }
            })
            .collect()
    }

    /// Writes the joint state at `t` (clamped to `[0, duration]`) into `out`. Allocates nothing.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for a non-finite `t` or an `out` of the wrong size;
    /// [`Error::Move`] where a segment fails to evaluate.
    pub fn eval(&self, t: f64, ws: &mut Workspace, out: &mut JointState) -> Result<()> {
        if t.is_nan() {
            return Err(Error::invalid("t", t, "must be a number [s]"));
        }
        crate::segment::check_state(out, self.model.dof())?;
        let t = t.clamp(0.0, self.duration);
        let k = self.piece_at(t);
        match self.pieces[k] {
            Piece::Solo(i) => self.steps[i]
                .eval(self.scales[i], t - self.starts[i], ws, out)
                .map_err(|e| e.in_move(i)),
            Piece::Blend(i) => {
                let (a, b) = (&self.steps[i], &self.steps[i + 1]);
                let off = self.starts[i + 1] - self.starts[i];
                blend_state(
                    a,
                    b,
                    self.scales[i],
                    self.scales[i + 1],
                    off,
                    t - self.starts[i],
                    ws,
                    out,
                )
                .map_err(|e| e.in_move(i))
            }
        }
    }

    /// The pose (world frame) and twist (linear [m/s], angular [rad/s], world axes) at `t` of
    /// the TCP of the tool in force for the move that runs at `t` (in a blend: of the move
    /// blending out, whose tool `FlyDistance` bounds); `state` receives the joint state.
    /// Allocates nothing.
    ///
    /// # Errors
    /// As [`Motion::eval`].
    pub fn tcp(
        &self,
        t: f64,
        ws: &mut Workspace,
        state: &mut JointState,
    ) -> Result<(Transform, [f64; 6])> {
        self.eval(t, ws, state)?;
        // The tool and base of the move that runs at t (of the move blending out, in a blend).
        let k = self.piece_at(t.clamp(0.0, self.duration));
        let (Piece::Solo(i) | Piece::Blend(i)) = self.pieces[k];
        let kin = &self.steps[i].kin;
        let pose = soave_robot::forward_kinematics(kin, &mut ws.data, &state.q)?;
        Ok((pose, twist(kin, &ws.data, &state.qd)))
    }

    /// The index of the piece that runs at `t` (in `[0, duration]`).
    fn piece_at(&self, t: f64) -> usize {
        self.piece_starts.partition_point(|&s| s <= t).max(1) - 1
    }

    /// Samples every `period` [s] from 0, the last sample exactly at the end.
    ///
    /// # Errors
    /// [`Error::Traj`] for a period that is not finite and > 0 or gives too many samples; as
    /// [`Motion::eval`].
    pub fn sample(&self, period: f64) -> Result<MotionSamples> {
        let time = soave_traj::grid(0.0, self.duration, period)?;
        let n = self.model.dof();
        let k = time.len();
        let mut s = MotionSamples {
            dof: n,
            q: Vec::with_capacity(k * n),
            qd: Vec::with_capacity(k * n),
            qdd: Vec::with_capacity(k * n),
            jerk: Vec::with_capacity(k * n),
            tcp_position: Vec::with_capacity(k * 3),
            tcp_twist: Vec::with_capacity(k * 6),
            time: Vec::new(),
        };
        let mut ws = Workspace::new(&self.model);
        let mut st = JointState::zeros(n);
        for &t in &time {
            let (pose, tw) = self.tcp(t, &mut ws, &mut st)?;
            s.q.extend_from_slice(&st.q);
            s.qd.extend_from_slice(&st.qd);
            s.qdd.extend_from_slice(&st.qdd);
            if st.has_jerk {
                s.jerk.extend_from_slice(&st.jerk);
            } else {
                s.jerk.extend(std::iter::repeat_n(0.0, n));
            }
            s.tcp_position
                .extend_from_slice(pose.translation.vector.as_slice());
            s.tcp_twist.extend_from_slice(&tw);
        }
        s.time = time;
        Ok(s)
    }
}

/// The tool twist from the poses already in `data` (after forward kinematics) and `qd`: the
/// geometric Jacobian applied without forming it.
fn twist(model: &Model, data: &soave_robot::Data, qd: &[f64]) -> [f64; 6] {
    let pt = data.tool_pose.translation.vector;
    let mut v = soave_robot::nalgebra::Vector3::zeros();
    let mut w = soave_robot::nalgebra::Vector3::zeros();
    for (i, j) in model.joints().iter().enumerate() {
        let b = &data.body_poses[i];
        let z = b.rotation * j.axis;
        match j.kind {
            JointKind::Revolute => {
                v += z.cross(&(pt - b.translation.vector)) * qd[i];
                w += z * qd[i];
            }
            JointKind::Prismatic => v += z * qd[i],
        }
    }
    [v.x, v.y, v.z, w.x, w.y, w.z]
}
