//! The sequencer: a program of moves, each ending at its target (fine) or blended into the next
//! (fly), planned into one exact joint trajectory with its limit certificate.
//!
//! ```
//! use soave_motion::{End, MoveOptions, Program};
//! let robot = soave_robot::builtin("ur5e")?;
//! let mut p = Program::new(&robot, &[0.0; 6])?;
//! let fly = MoveOptions { end: End::Fly { percent: 100.0 }, ..MoveOptions::default() };
//! p.joint_to(&[0.5, -1.0, 1.0, 0.0, 0.5, 0.0], &fly)?;
//! p.joint_to(&[1.0, -1.2, 0.8, 0.3, 0.5, 0.0], &MoveOptions { speed: 50.0, ..MoveOptions::default() })?;
//! let motion = p.plan()?;
//! assert_eq!(motion.blends().len(), 1);
//! let c = motion.certificate();
//! assert!(c.velocity_use.iter().all(|&u| u <= 1.0 + 1e-9));
//! # Ok::<(), soave_motion::Error>(())
//! ```

use crate::cartesian::{CartesianMove, CartesianOptions};
use crate::error::{Error, Result};
use crate::frames::{self, Frames, RelativeTo};
use crate::joint::{Dwell, JointLimitsView, JointMove};
use crate::motion::{Motion, Piece, Slowdown};
use crate::profile::ProfileKind;
use crate::segment::{JointState, Segment, Workspace};
use crate::window::{self, Extremes, Term};
use soave_robot::nalgebra::Vector3;
use soave_robot::{Configuration, Model, Transform};
use std::sync::Arc;

/// Relative excess over a limit that counts as exceeding it (rounding of the analytic peaks).
pub const LIMIT_TOLERANCE: f64 = 1e-9;

/// Margin added to a slow-down factor so that the slowed motion is within the limits after
/// rounding, not on them.
const SLOW_MARGIN: f64 = 1e-9;

/// How often a program is planned again after slowing moves for their torques, before giving
/// up.
const MAX_TORQUE_PASSES: usize = 8;

/// Share of the effort limit kept free when a move is slowed for its torque, so that the
/// certificate's bound (within [`crate::torque::TOLERANCE`] of the torque) can prove it holds.
pub const TORQUE_MARGIN: f64 = 1e-3;

/// How often the blends are revisited after slowing moves for them, before giving up.
const MAX_BLEND_PASSES: usize = 12;

/// How far (absolute, rad or m) a segment handed to [`Program::push`] may start from where the
/// previous move ends, and how fast (rad/s) it may move at its ends.
pub const JOIN_TOLERANCE: f64 = 1e-7;

/// How a move ends.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum End {
    /// Stop at the target.
    #[default]
    Fine,
    /// Blend into the next move in joint space: the next move starts while this one
    /// decelerates, `percent` (0..=100) of the deceleration before its end (never more than the
    /// next move's acceleration). The corner is not reached exactly.
    Fly {
        /// share of the deceleration that is overlapped [%]
        percent: f64,
    },
    /// Blend into the next move so that the tool stays within `distance` [m] of the
    /// programmed corner: the longest overlap (up to the whole deceleration, and the next
    /// move's acceleration) whose tool path keeps that distance.
    FlyDistance {
        /// largest distance of the tool from the corner during the blend [m]
        distance: f64,
    },
    /// A Cartesian blend (PDL2's FLY_CART) of a linear move into the next linear move: the
    /// corner is rounded by the arc tangent to both segments that leaves and rejoins them at
    /// `distance` [m] from the corner (at most half of either segment), and the moves are timed
    /// as one path, so the TCP keeps its speed through the corner. Into any other move (or with
    /// another tool or base in force), as [`End::FlyDistance`].
    FlyCartesian {
        /// distance from the corner where the rounding leaves and rejoins the segments [m]
        distance: f64,
    },
}

impl End {
    /// Checks the parameters.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for a percentage outside `0..=100` or a distance that is not
    /// finite and > 0.
    pub fn validate(&self) -> Result<()> {
        match *self {
            End::Fine => Ok(()),
            End::Fly { percent } if !(percent.is_finite() && (0.0..=100.0).contains(&percent)) => {
                Err(Error::invalid(
                    "fly percent",
                    percent,
                    "must be in 0..=100 [%]",
                ))
            }
            End::FlyDistance { distance } | End::FlyCartesian { distance }
                if !(distance.is_finite() && distance > 0.0) =>
            {
                Err(Error::invalid(
                    "fly distance",
                    distance,
                    "must be finite and > 0 [m]",
                ))
            }
            _ => Ok(()),
        }
    }

    /// Whether the move blends into the next one.
    #[must_use]
    pub fn blends(&self) -> bool {
        !matches!(self, End::Fine)
    }
}

/// Options of one joint move: overrides as percentages of the arm's limits, timing law, ending.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoveOptions {
    /// Share of each joint's velocity limit [%], 1..=100.
    pub speed: f64,
    /// Share of each joint's acceleration limit while speeding up [%], 1..=100.
    pub acceleration: f64,
    /// Share of each joint's acceleration limit while slowing down [%], 1..=100.
    pub deceleration: f64,
    /// The timing law.
    pub law: ProfileKind,
    /// How the move ends.
    pub end: End,
}

impl Default for MoveOptions {
    fn default() -> Self {
        Self {
            speed: 100.0,
            acceleration: 100.0,
            deceleration: 100.0,
            law: ProfileKind::Trapezoid,
            end: End::Fine,
        }
    }
}

impl MoveOptions {
    /// Checks every option.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] naming the option.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("speed override", self.speed),
            ("acceleration override", self.acceleration),
            ("deceleration override", self.deceleration),
        ] {
            if !(v.is_finite() && (1.0..=100.0).contains(&v)) {
                return Err(Error::invalid(name, v, "must be in 1..=100 [%]"));
            }
        }
        self.law.validate()?;
        self.end.validate()
    }
}

/// What a step of the program is.
// A step lives behind an Arc, once per move: the size of the larger variant costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug)]
pub(crate) enum Body {
    /// A joint move (exact peaks), with the limits it was planned under so that its ramps can
    /// be derated for a blend.
    Joint(JointMove, Box<JointSpec>),
    /// Any other segment (peaks from samples).
    Other(Box<dyn Segment>),
}

/// The overridden limits and the law of a joint move.
#[derive(Debug, Clone)]
pub(crate) struct JointSpec {
    pub velocity: Vec<f64>,
    pub acceleration: Vec<f64>,
    pub deceleration: Vec<f64>,
    pub law: ProfileKind,
}

impl JointSpec {
    /// The move from `qi` to `qf` with its acceleration divided by `acc` and its deceleration
    /// by `dec`.
    fn plan(&self, qi: &[f64], qf: &[f64], acc: f64, dec: f64) -> Result<JointMove> {
        let a: Vec<f64> = self.acceleration.iter().map(|x| x / acc).collect();
        let d: Vec<f64> = self.deceleration.iter().map(|x| x / dec).collect();
        JointMove::plan(
            qi,
            qf,
            JointLimitsView {
                velocity: &self.velocity,
                acceleration: &a,
                deceleration: &d,
            },
            self.law,
        )
    }
}

/// One move of the program.
#[derive(Debug)]
pub(crate) struct Step {
    pub body: Body,
    pub end: End,
    pub qi: Vec<f64>,
    pub qf: Vec<f64>,
    /// The arm with the `$BASE` and `$TOOL` in force for this move: its TCP is the one the
    /// move interpolates and the one [`Motion::tcp`] reports while it runs.
    pub kin: Arc<Model>,
    /// For a linear move: its world target and options (a FLY_CART chain is rebuilt from them).
    pub linear: Option<(Transform, CartesianOptions)>,
    /// For a part of a FLY_CART chain: the index of the chain's first move (the moves of one
    /// chain share one clock scaling).
    pub group: Option<usize>,
    /// For a part of a FLY_CART chain that rounds the corner at its end: the arc's start and
    /// end on the part's clock (the end lies in the next part).
    pub zone: Option<(f64, f64)>,
}

/// A time window `[t0, t1]` of a FLY_CART chain: the share of one programmed move.
#[derive(Debug)]
struct ChainPart {
    chain: Arc<CartesianMove>,
    t0: f64,
    t1: f64,
}

impl Segment for ChainPart {
    fn dof(&self) -> usize {
        6
    }
    fn duration(&self) -> f64 {
        self.t1 - self.t0
    }
    fn kind(&self) -> &'static str {
        "linear"
    }
    fn eval(&self, t: f64, ws: &mut Workspace, out: &mut JointState) -> Result<()> {
        if t.is_nan() {
            return Err(Error::invalid("t", t, "must be a number [s]"));
        }
        self.chain
            .eval((self.t0 + t).clamp(self.t0, self.t1), ws, out)
    }
    fn breaks(&self) -> Vec<f64> {
        let d = self.t1 - self.t0;
        let mut b = vec![0.0];
        b.extend(
            self.chain
                .breaks()
                .into_iter()
                .filter(|&x| x > self.t0 && x < self.t1)
                .map(|x| x - self.t0),
        );
        b.push(d);
        b
    }
    fn ramps(&self) -> (f64, f64) {
        let d = self.t1 - self.t0;
        let (a, e) = self.chain.ramps();
        let first = self.t0 <= 0.0;
        let last = self.t1 >= self.chain.duration();
        (
            if first { a.min(d) } else { 0.0 },
            if last { e.min(d) } else { 0.0 },
        )
    }
}

impl Step {
    pub fn segment(&self) -> &dyn Segment {
        match &self.body {
            Body::Joint(m, _) => m,
            Body::Other(s) => s.as_ref(),
        }
    }

    /// The state at `tau` of the clock slowed by `scale`.
    #[inline]
    pub fn eval(
        &self,
        scale: f64,
        tau: f64,
        ws: &mut Workspace,
        out: &mut JointState,
    ) -> Result<()> {
        self.segment().eval(tau / scale, ws, out)?;
        if scale != 1.0 {
            let r = 1.0 / scale;
            let (r2, r3) = (r * r, r * r * r);
            for j in 0..out.q.len() {
                out.qd[j] *= r;
                out.qdd[j] *= r2;
                out.jerk[j] *= r3;
            }
        }
        Ok(())
    }
}

/// How a move of [`Program::move_to`] and the relative moves reaches its target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Path {
    /// A joint move (straight in joint space) to the inverse kinematics solution nearest the
    /// joints where the program stands.
    Joint(MoveOptions),
    /// A linear move of the TCP, ending as the [`End`] says.
    Linear(CartesianOptions, End),
}

/// A program of moves for one arm, planned into a [`Motion`].
///
/// Frames (see [`Frames`]): `uframe * p = base * FK(q) * tool`, where `p` is the TCP pose
/// written in the user frame, `FK(q)` the flange in the robot's root frame. The frames can be
/// changed between moves ([`Program::set_frames`]); each move keeps the frames in force when it
/// was added. Targets are written in the user frame.
#[derive(Debug)]
pub struct Program {
    model: Arc<Model>,
    /// `model` with the base and tool of `frames`: the kinematics of the next move.
    kin: Arc<Model>,
    frames: Frames,
    q0: Vec<f64>,
    steps: Vec<Arc<Step>>,
    period: f64,
    ws: Workspace,
}

impl Program {
    /// An empty program for `model`, starting at rest at `q0`.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] / [`Error::Robot`] for a `q0` of the wrong length, not finite or
    /// outside the joint limits.
    pub fn new(model: &Model, q0: &[f64]) -> Result<Self> {
        Self::with_shared_model(Arc::new(model.clone()), q0)
    }

    /// As [`Program::new`] with a model shared with the caller.
    ///
    /// # Errors
    /// As [`Program::new`].
    pub fn with_shared_model(model: Arc<Model>, q0: &[f64]) -> Result<Self> {
        model.check_limits(q0).map_err(|e| match e {
            soave_robot::Error::JointLimit { .. } => Error::invalid(
                "q0",
                format!("{q0:?}"),
                format!("must be within the joint limits ({e})"),
            ),
            e => Error::from(e),
        })?;
        let ws = Workspace::new(&model);
        Ok(Self {
            kin: Arc::clone(&model),
            frames: Frames::of(&model),
            model,
            q0: q0.to_vec(),
            steps: Vec::new(),
            period: soave_traj::DEFAULT_PERIOD,
            ws,
        })
    }

    /// The arm as given to [`Program::new`]: its joint limits and its dynamics (gravity
    /// through its own base) are the certificate's, whatever frames are set later.
    #[must_use]
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The frames in force for the next move.
    #[must_use]
    pub fn frames(&self) -> &Frames {
        &self.frames
    }

    /// Sets `$BASE`, `$TOOL` and `$UFRAME` for the moves added from now on (those added before
    /// keep theirs).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] naming the frame for a non-finite element or a rotation that is
    /// not proper (`|R^T R - I| > 1e-9` or `det R < 0`).
    pub fn set_frames(&mut self, frames: &Frames) -> Result<()> {
        for (name, t) in [
            ("base", &frames.base),
            ("tool", &frames.tool),
            ("uframe", &frames.uframe),
        ] {
            frames::check_transform(name, t)?;
        }
        if frames.base != *self.kin.base() || frames.tool != *self.kin.tool() {
            let mut m = (*self.model).clone();
            frames.apply(&mut m);
            self.kin = Arc::new(m);
        }
        self.frames = *frames;
        Ok(())
    }

    /// Sets `$TOOL` (the tool frame in the flange) for the moves added from now on.
    ///
    /// # Errors
    /// As [`Program::set_frames`].
    pub fn set_tool(&mut self, tool: &Transform) -> Result<()> {
        let f = Frames {
            tool: *tool,
            ..self.frames
        };
        self.set_frames(&f)
    }

    /// Sets `$BASE` (the robot's root in the world) for the moves added from now on.
    ///
    /// # Errors
    /// As [`Program::set_frames`].
    pub fn set_base(&mut self, base: &Transform) -> Result<()> {
        let f = Frames {
            base: *base,
            ..self.frames
        };
        self.set_frames(&f)
    }

    /// Sets `$UFRAME` (the user frame in the world) for the moves added from now on.
    ///
    /// # Errors
    /// As [`Program::set_frames`].
    pub fn set_uframe(&mut self, uframe: &Transform) -> Result<()> {
        let f = Frames {
            uframe: *uframe,
            ..self.frames
        };
        self.set_frames(&f)
    }

    /// The pose of the current tool's TCP where the program stands, in the current user frame:
    /// `uframe^-1 * base * FK(q) * tool`.
    ///
    /// # Errors
    /// None in practice (the joints were checked when the moves were added); a robot error
    /// otherwise.
    pub fn current_pose(&self) -> Result<Transform> {
        Ok(self.frames.to_user(&self.world_pose()?))
    }

    /// The current tool's TCP in the world where the program stands.
    fn world_pose(&self) -> Result<Transform> {
        Ok(soave_robot::tool_pose(&self.kin, self.current())?)
    }

    /// The arm, shared (for the constructors of other segments, which keep it).
    #[must_use]
    pub fn shared_model(&self) -> &Arc<Model> {
        &self.model
    }

    /// The control period [s].
    #[must_use]
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The joints where the program stands after its last move (the start when it has none).
    #[must_use]
    pub fn current(&self) -> &[f64] {
        self.steps.last().map_or(&self.q0, |s| &s.qf)
    }

    /// Number of moves.
    #[must_use]
    pub fn len(&self) -> usize {
        self.steps.len()
    }

    /// Whether the program has no move.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }

    /// The control period [s] used for the torque grid and the sampled checks (default 2 ms).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for a period that is not finite and > 0.
    pub fn set_period(&mut self, period: f64) -> Result<()> {
        if !(period.is_finite() && period > 0.0) {
            return Err(Error::invalid(
                "period",
                period,
                "must be finite and > 0 [s]",
            ));
        }
        self.period = period;
        Ok(())
    }

    /// Adds a joint move to the joint vector `q`; returns the move's index.
    ///
    /// # Errors
    /// [`Error::Move`] naming this move for bad options, a target of the wrong length, not
    /// finite or outside the joint limits, or joint limits the arm does not give.
    pub fn joint_to(&mut self, q: &[f64], opts: &MoveOptions) -> Result<usize> {
        let index = self.steps.len();
        let qf = q.to_vec();
        self.add_joint(qf, opts).map_err(|e| e.in_move(index))
    }

    /// Adds a joint move to the tool pose `pose` (the TCP of the current tool, written in the
    /// current user frame): the inverse kinematics solution with configuration `config` when
    /// given, otherwise the one nearest the joints where the program stands.
    ///
    /// # Errors
    /// As [`Program::joint_to`]; an unreachable pose names this move.
    pub fn joint_to_pose(
        &mut self,
        pose: &Transform,
        config: Option<&Configuration>,
        opts: &MoveOptions,
    ) -> Result<usize> {
        let world = self.frames.to_world(pose);
        self.joint_to_world(&world, config, opts)
    }

    fn joint_to_world(
        &mut self,
        world: &Transform,
        config: Option<&Configuration>,
        opts: &MoveOptions,
    ) -> Result<usize> {
        let index = self.steps.len();
        let q = match config {
            Some(c) => soave_robot::ik_config(&self.kin, world, c).map(|q| q.to_vec()),
            None => soave_robot::ik_nearest(&self.kin, world, self.current()),
        }
        .map_err(|e| Error::at_move(index, format!("target unreachable: {e}"), Some(1.0)))?;
        self.add_joint(q, opts).map_err(|e| e.in_move(index))
    }

    fn add_joint(&mut self, qf: Vec<f64>, opts: &MoveOptions) -> Result<usize> {
        opts.validate()?;
        self.model.check_limits(&qf)?;
        // The model's velocity limits, and its acceleration limits or the documented default
        // where the arm gives none; an unknown velocity limit is an error naming the joint.
        let (mut v, mut a) = self.model.kinematic_limits()?;
        let d: Vec<f64> = a.iter().map(|x| x * opts.deceleration / 100.0).collect();
        v.iter_mut().for_each(|x| *x *= opts.speed / 100.0);
        a.iter_mut().for_each(|x| *x *= opts.acceleration / 100.0);
        let qi = self.current().to_vec();
        let spec = JointSpec {
            velocity: v,
            acceleration: a,
            deceleration: d,
            law: opts.law,
        };
        let mv = spec.plan(&qi, &qf, 1.0, 1.0)?;
        self.steps.push(Arc::new(Step {
            body: Body::Joint(mv, Box::new(spec)),
            end: opts.end,
            qi,
            qf,
            kin: Arc::clone(&self.kin),
            linear: None,
            group: None,
            zone: None,
        }));
        Ok(self.steps.len() - 1)
    }

    /// Adds a linear move of the current tool's TCP to `target` (written in the current user
    /// frame), planned by [`CartesianMove::linear`] from where the program stands, ending as
    /// `end` says.
    ///
    /// # Errors
    /// As [`CartesianMove::linear`] and [`Program::push`], naming this move.
    pub fn linear_to(
        &mut self,
        target: &Transform,
        options: &CartesianOptions,
        end: End,
    ) -> Result<usize> {
        let world = self.frames.to_world(target);
        self.linear_to_world(&world, options, end)
    }

    fn linear_to_world(
        &mut self,
        world: &Transform,
        options: &CartesianOptions,
        end: End,
    ) -> Result<usize> {
        let index = self.steps.len();
        if let Some(prev) = self.steps.last() {
            if let (End::FlyCartesian { .. }, Some(_)) = (prev.end, &prev.linear) {
                if Arc::ptr_eq(&prev.kin, &self.kin) {
                    return self.extend_chain(world, options, end);
                }
            }
        }
        let mv = CartesianMove::linear(&self.kin, index, self.current(), world, options)
            .map_err(|e| e.in_move(index))?;
        self.push(Box::new(mv), end)?;
        if let Some(step) = self.steps.last_mut().and_then(Arc::get_mut) {
            step.linear = Some((*world, *options));
        }
        Ok(index)
    }

    /// Adds a linear move after a linear move that ends `FlyCartesian`: the moves since the
    /// last one that does not become one FLY_CART chain, each move a part of it.
    fn extend_chain(
        &mut self,
        world: &Transform,
        options: &CartesianOptions,
        end: End,
    ) -> Result<usize> {
        let index = self.steps.len();
        end.validate().map_err(|e| e.in_move(index))?;
        let g = self.steps[index - 1].group.unwrap_or(index - 1);
        let mut targets = Vec::new();
        let mut zones = Vec::new();
        let mut opts = *options;
        for st in &self.steps[g..] {
            let (t, o) = st.linear.as_ref().expect("a chain's moves are linear");
            targets.push(*t);
            if let End::FlyCartesian { distance } = st.end {
                zones.push(distance);
            }
            // the tightest limits of the moves
            let (l, m) = (&mut opts.limits, &o.limits);
            l.max_linear_velocity = l.max_linear_velocity.min(m.max_linear_velocity);
            l.max_linear_acceleration = l.max_linear_acceleration.min(m.max_linear_acceleration);
            l.max_angular_velocity = l.max_angular_velocity.min(m.max_angular_velocity);
            l.max_angular_acceleration = l.max_angular_acceleration.min(m.max_angular_acceleration);
            opts.period = opts.period.min(o.period);
        }
        targets.push(*world);
        let qi = self.steps[g].qi.clone();
        let chain = Arc::new(
            CartesianMove::linear_chain(&self.kin, index, &qi, &targets, &zones, &opts)
                .map_err(|e| e.in_move(index))?,
        );
        let corners = chain.chain_corners();
        let mut cuts = vec![0.0];
        cuts.extend(corners.iter().map(|c| c.1));
        cuts.push(chain.duration());
        let mut parts = Vec::with_capacity(targets.len());
        let mut s = JointState::zeros(6);
        let mut q_at = |t: f64, ws: &mut Workspace| -> Result<Vec<f64>> {
            chain.eval(t, ws, &mut s).map_err(|e| e.in_move(index))?;
            Ok(s.q.clone())
        };
        for j in 0..targets.len() {
            let (t0, t1) = (cuts[j], cuts[j + 1]);
            let qi = q_at(t0, &mut self.ws)?;
            let qf = q_at(t1, &mut self.ws)?;
            let (step_end, linear) = if g + j < index {
                let st = &self.steps[g + j];
                (st.end, st.linear)
            } else {
                (end, Some((*world, *options)))
            };
            parts.push(Arc::new(Step {
                body: Body::Other(Box::new(ChainPart {
                    chain: Arc::clone(&chain),
                    t0,
                    t1,
                })),
                end: step_end,
                qi,
                qf,
                kin: Arc::clone(&self.kin),
                linear,
                group: Some(g),
                zone: corners.get(j).map(|c| (c.0 - t0, c.2 - t0)),
            }));
        }
        self.steps.truncate(g);
        self.steps.extend(parts);
        Ok(index)
    }

    /// Adds a move to the world pose `world` along `path`.
    fn move_to_world(&mut self, world: &Transform, path: &Path) -> Result<usize> {
        match path {
            Path::Joint(o) => self.joint_to_world(world, None, o),
            Path::Linear(o, end) => self.linear_to_world(world, o, *end),
        }
    }

    /// Adds a move of the current tool's TCP to `target` (current user frame) along `path`:
    /// [`Program::joint_to_pose`] with the nearest solution, or [`Program::linear_to`].
    ///
    /// # Errors
    /// As those.
    pub fn move_to(&mut self, target: &Transform, path: &Path) -> Result<usize> {
        let world = self.frames.to_world(target);
        self.move_to_world(&world, path)
    }

    /// Adds a move that translates the TCP by `by` [m], a vector in the axes of `frame` (the
    /// base, the current tool at the pose where the program stands, or the user frame); the
    /// orientation is kept: `p' = p + R_frame by`.
    ///
    /// # Errors
    /// [`Error::Move`] naming this move for a non-finite `by`, and as [`Program::move_to`].
    pub fn translate(
        &mut self,
        by: &Vector3<f64>,
        frame: RelativeTo,
        path: &Path,
    ) -> Result<usize> {
        let index = self.steps.len();
        let here = self.world_pose().map_err(|e| e.in_move(index))?;
        let world = self
            .frames
            .translated(&here, by, frame)
            .map_err(|e| e.in_move(index))?;
        self.move_to_world(&world, path)
    }

    /// Adds a move that rotates the tool by `angle` [rad] about the axis `axis` (in the axes
    /// of `frame`) through the TCP; the TCP's position is kept: `R' = Rot(R_frame axis, angle)
    /// R`.
    ///
    /// # Errors
    /// [`Error::Move`] naming this move for a non-finite or zero axis or a non-finite angle,
    /// and as [`Program::move_to`].
    pub fn rotate(
        &mut self,
        axis: &Vector3<f64>,
        angle: f64,
        frame: RelativeTo,
        path: &Path,
    ) -> Result<usize> {
        let index = self.steps.len();
        let here = self.world_pose().map_err(|e| e.in_move(index))?;
        let world = self
            .frames
            .rotated(&here, axis, angle, frame)
            .map_err(|e| e.in_move(index))?;
        self.move_to_world(&world, path)
    }

    /// Adds a move to `target` (current user frame) backed off by `distance` [m] along the
    /// target's approach axis (its tool z): `p' = p - distance z_target` (PDL2's `NEAR target
    /// BY distance`; a positive distance stops short of the target).
    ///
    /// # Errors
    /// [`Error::Move`] naming this move for a non-finite distance, and as
    /// [`Program::move_to`].
    pub fn near(&mut self, target: &Transform, distance: f64, path: &Path) -> Result<usize> {
        let index = self.steps.len();
        let world =
            frames::near(&self.frames.to_world(target), distance).map_err(|e| e.in_move(index))?;
        self.move_to_world(&world, path)
    }

    /// Adds a move that backs the TCP off by `distance` [m] from where the program stands,
    /// along the current approach axis (the tool's z): `p' = p - distance z` (PDL2's `AWAY
    /// distance`).
    ///
    /// # Errors
    /// [`Error::Move`] naming this move for a non-finite distance, and as
    /// [`Program::move_to`].
    pub fn away(&mut self, distance: f64, path: &Path) -> Result<usize> {
        let index = self.steps.len();
        let here = self.world_pose().map_err(|e| e.in_move(index))?;
        let world = frames::away(&here, distance).map_err(|e| e.in_move(index))?;
        self.move_to_world(&world, path)
    }

    /// Adds a circular move of the current tool's TCP through `via` [m] to `target`, both
    /// written in the current user frame, planned by [`CartesianMove::circular`] from where the
    /// program stands.
    ///
    /// # Errors
    /// As [`CartesianMove::circular`] and [`Program::push`], naming this move.
    pub fn circular_to(
        &mut self,
        via: &Vector3<f64>,
        target: &Transform,
        options: &CartesianOptions,
        end: End,
    ) -> Result<usize> {
        let index = self.steps.len();
        let via = self.frames.uframe * soave_robot::nalgebra::Point3::from(*via);
        let target = self.frames.to_world(target);
        let mv = CartesianMove::circular(
            &self.kin,
            index,
            self.current(),
            &via.coords,
            &target,
            options,
        )
        .map_err(|e| e.in_move(index))?;
        self.push(Box::new(mv), end)
    }

    /// Adds a pause of `seconds` at the joints where the program stands.
    ///
    /// # Errors
    /// [`Error::Move`] naming this move for a duration that is not finite and >= 0.
    pub fn dwell(&mut self, seconds: f64) -> Result<usize> {
        let index = self.steps.len();
        let q = self.current().to_vec();
        let d = Dwell::new(&q, seconds).map_err(|e| e.in_move(index))?;
        self.steps.push(Arc::new(Step {
            body: Body::Other(Box::new(d)),
            end: End::Fine,
            qi: q.clone(),
            qf: q,
            kin: Arc::clone(&self.kin),
            linear: None,
            group: None,
            zone: None,
        }));
        Ok(index)
    }

    /// Adds any segment (a Cartesian move, for one) that starts at rest where the program
    /// stands, ending as `end` says; returns its index.
    ///
    /// # Errors
    /// [`Error::Move`] naming this move when the segment has another number of joints, starts
    /// elsewhere (by more than [`JOIN_TOLERANCE`]), is not at rest at its ends, or fails to
    /// evaluate.
    pub fn push(&mut self, segment: Box<dyn Segment>, end: End) -> Result<usize> {
        let index = self.steps.len();
        let n = self.model.dof();
        let at = |e: Error| e.in_move(index);
        end.validate().map_err(at)?;
        if segment.dof() != n {
            return Err(Error::at_move(
                index,
                format!("the segment has {} joints, the arm {n}", segment.dof()),
                None,
            ));
        }
        let d = segment.duration();
        if !(d.is_finite() && d >= 0.0) {
            return Err(Error::at_move(
                index,
                format!("the segment's duration {d} is not finite and >= 0"),
                None,
            ));
        }
        let mut s = JointState::zeros(n);
        segment.eval(0.0, &mut self.ws, &mut s).map_err(at)?;
        let cur = self.current();
        if let Some(j) = (0..n).find(|&j| (s.q[j] - cur[j]).abs() > JOIN_TOLERANCE) {
            return Err(Error::at_move(
                index,
                format!(
                    "the {} segment starts with joint {j} at {} but the previous move ends at {}",
                    segment.kind(),
                    s.q[j],
                    cur[j]
                ),
                Some(0.0),
            ));
        }
        let qi = cur.to_vec();
        let rest = |s: &JointState| s.qd.iter().all(|v| v.abs() <= JOIN_TOLERANCE);
        if !rest(&s) {
            return Err(Error::at_move(
                index,
                format!("the {} segment does not start at rest", segment.kind()),
                Some(0.0),
            ));
        }
        segment.eval(d, &mut self.ws, &mut s).map_err(at)?;
        if !rest(&s) {
            return Err(Error::at_move(
                index,
                format!("the {} segment does not end at rest", segment.kind()),
                Some(1.0),
            ));
        }
        self.steps.push(Arc::new(Step {
            body: Body::Other(segment),
            end,
            qi,
            qf: s.q,
            kin: Arc::clone(&self.kin),
            linear: None,
            group: None,
            zone: None,
        }));
        Ok(index)
    }

    /// Plans the whole program into one trajectory: moves slowed where they exceed a joint's
    /// velocity or acceleration limit, blends made (and slowed until they keep the limits),
    /// the certificate computed.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for a program without moves; [`Error::Move`] naming the move
    /// whose segment fails to evaluate, or whose blend cannot be made within the limits.
    pub fn plan(&self) -> Result<Motion> {
        let n = self.steps.len();
        if n == 0 {
            return Err(Error::invalid(
                "program",
                "no moves",
                "add at least one move before planning",
            ));
        }
        // Plan; where a torque is over an effort limit, slow those moves (dynamic scaling) and
        // plan again, until the certificate's bound holds.
        let mut torque = vec![(1.0, None); n];
        for _ in 0..MAX_TORQUE_PASSES {
            let mut planner = Planner::new(self, &torque);
            planner.slow_moves()?;
            planner.make_blends()?;
            let motion = planner.finish(&torque)?;
            let slow = motion.torque_slowdowns(TORQUE_MARGIN)?;
            if slow.is_empty() {
                return Ok(motion);
            }
            // the parts of a FLY_CART chain together, by the largest k among them
            let mut by_group: Vec<(std::ops::Range<usize>, f64, usize)> = Vec::new();
            for (i, k, j) in slow {
                let g = members(&self.steps, i);
                match by_group.iter_mut().find(|(r, _, _)| *r == g) {
                    Some(e) if e.1 < k => (e.1, e.2) = (k, j),
                    Some(_) => {}
                    None => by_group.push((g, k, j)),
                }
            }
            for (g, k, j) in by_group {
                for m in g {
                    let t: &mut (f64, Option<usize>) = &mut torque[m];
                    t.0 *= k;
                    t.1 = Some(j);
                }
            }
        }
        let i = (0..n)
            .max_by(|&a, &b| torque[a].0.total_cmp(&torque[b].0))
            .unwrap_or(0);
        Err(Error::at_move(
            i,
            format!(
                "the torque of joint {} is still over its effort limit after {MAX_TORQUE_PASSES} \
                 passes of slowing (by {:.6} so far)",
                torque[i].1.unwrap_or(0),
                torque[i].0
            ),
            None,
        ))
    }
}

/// The state of one planning run.
pub(crate) struct Planner<'a> {
    prog: &'a Program,
    steps: Vec<Arc<Step>>,
    durations: Vec<f64>,
    acc_derate: Vec<f64>,
    dec_derate: Vec<f64>,
    declined: Vec<bool>,
    /// Per blend, the uniform slow-down applied to its two moves for it.
    blend_scale: Vec<f64>,
    ws: Workspace,
    state: JointState,
    vlim: Vec<f64>,
    alim: Vec<f64>,
    scales: Vec<f64>,
    by_limits: Vec<f64>,
    by_blends: Vec<f64>,
    overlaps: Vec<f64>,
    ex: Extremes,
}

impl<'a> Planner<'a> {
    /// A planner whose moves start slowed by the first of `torque` (1 for none).
    fn new(prog: &'a Program, torque: &[(f64, Option<usize>)]) -> Self {
        let n = prog.steps.len();
        let m = &prog.model;
        Self {
            prog,
            steps: prog.steps.clone(),
            durations: prog.steps.iter().map(|s| s.segment().duration()).collect(),
            acc_derate: vec![1.0; n],
            dec_derate: vec![1.0; n],
            declined: vec![false; n],
            blend_scale: vec![1.0; n],
            ws: Workspace::new(m),
            state: JointState::zeros(m.dof()),
            vlim: m.joints().iter().map(|j| j.limits.velocity).collect(),
            alim: m
                .joints()
                .iter()
                .map(|j| j.limits.planning_acceleration())
                .collect(),
            scales: torque.iter().map(|t| t.0).collect(),
            by_limits: vec![1.0; n],
            by_blends: vec![1.0; n],
            overlaps: vec![0.0; n.saturating_sub(1)],
            ex: Extremes::new(m.dof()),
        }
    }

    /// The slow-down that brings extremes within the velocity and acceleration limits: the
    /// velocity scales as 1/r and the acceleration as 1/r^2 under a uniform time scaling r.
    fn ratio(&self, ex: &Extremes) -> f64 {
        let mut r: f64 = 1.0;
        for j in 0..self.vlim.len() {
            if self.vlim[j].is_finite() {
                r = r.max(ex.velocity[j] / self.vlim[j]);
            }
            if self.alim[j].is_finite() {
                r = r.max((ex.acceleration[j] / self.alim[j]).sqrt());
            }
        }
        r
    }

    /// Largest velocity over its limit.
    fn velocity_ratio(&self, ex: &Extremes) -> f64 {
        (0..self.vlim.len())
            .filter(|&j| self.vlim[j].is_finite())
            .map(|j| ex.velocity[j] / self.vlim[j])
            .fold(0.0, f64::max)
    }

    /// Largest acceleration over its limit.
    fn acceleration_ratio(&self, ex: &Extremes) -> f64 {
        (0..self.alim.len())
            .filter(|&j| self.alim[j].is_finite())
            .map(|j| ex.acceleration[j] / self.alim[j])
            .fold(0.0, f64::max)
    }

    /// The time that slowing blend `i` adds to the two moves: derating the ramps of joint
    /// moves (the deceleration of move `i`, the acceleration of move `i + 1`), or the uniform
    /// slow-down of other segments.
    fn blend_cost(&self, i: usize) -> Result<f64> {
        // Segments slowed uniformly for this blend: the whole of both moves runs slower.
        let r = self.blend_scale[i];
        let mut cost = (1.0 - 1.0 / r)
            * (self.steps[i].segment().duration() * self.scales[i]
                + self.steps[i + 1].segment().duration() * self.scales[i + 1]);
        for (k, acc, dec) in [
            (i, self.acc_derate[i], 1.0),
            (i + 1, 1.0, self.dec_derate[i + 1]),
        ] {
            let step = &self.steps[k];
            if let Body::Joint(mv, spec) = &step.body {
                let without = spec
                    .plan(&step.qi, &step.qf, acc, dec)
                    .map_err(|e| e.in_move(k))?;
                cost += (mv.duration() - without.duration()) * self.scales[k];
            }
        }
        Ok(cost)
    }

    /// Replans joint move `k` with its current derating of the ramps.
    fn replan(&mut self, k: usize) -> Result<()> {
        let step = &self.steps[k];
        if let Body::Joint(_, spec) = &step.body {
            let mv = spec
                .plan(&step.qi, &step.qf, self.acc_derate[k], self.dec_derate[k])
                .map_err(|e| e.in_move(k))?;
            let new = Step {
                body: Body::Joint(mv, spec.clone()),
                end: step.end,
                qi: step.qi.clone(),
                qf: step.qf.clone(),
                kin: Arc::clone(&step.kin),
                linear: step.linear,
                group: step.group,
                zone: step.zone,
            };
            self.steps[k] = Arc::new(new);
        }
        Ok(())
    }

    /// Extremes of step `i` alone over `[w0, w1]` of its (slowed) clock, into `self.ex`.
    fn step_extremes(&mut self, i: usize, w0: f64, w1: f64) -> Result<()> {
        self.ex.clear();
        let step = &self.steps[i];
        let scale = self.scales[i];
        match &step.body {
            Body::Joint(mv, _) => {
                let term = Term {
                    mv,
                    scale,
                    offset: 0.0,
                };
                window::analytic(&[term], &step.qi, w0, w1, &mut self.ex);
            }
            Body::Other(seg) => {
                let breaks: Vec<f64> = seg.breaks().iter().map(|b| b * scale).collect();
                let h = (self.prog.period).min((w1 - w0) / 64.0).max(1e-6);
                let ws = &mut self.ws;
                window::sampled(
                    w0,
                    w1,
                    h,
                    &breaks,
                    &mut self.state,
                    |u, out| step.eval(scale, u, ws, out),
                    &mut self.ex,
                )
                .map_err(|e| e.in_move(i))?;
            }
        }
        Ok(())
    }

    /// Extremes over the blend of steps `i` and `i + 1` with overlap `o`, into `self.ex`, on the
    /// clock of step `i` (the window is `[Ti - o, Ti]`).
    fn blend_extremes(&mut self, i: usize, o: f64) -> Result<()> {
        self.ex.clear();
        let (a, b) = (&self.steps[i], &self.steps[i + 1]);
        let (sa, sb) = (self.scales[i], self.scales[i + 1]);
        let ta = a.segment().duration() * sa;
        let off = ta - o;
        if let (Body::Joint(ma, _), Body::Joint(mb, _)) = (&a.body, &b.body) {
            let terms = [
                Term {
                    mv: ma,
                    scale: sa,
                    offset: 0.0,
                },
                Term {
                    mv: mb,
                    scale: sb,
                    offset: off,
                },
            ];
            window::analytic(&terms, &a.qi, off, ta, &mut self.ex);
            return Ok(());
        }
        let mut breaks: Vec<f64> = a.segment().breaks().iter().map(|t| t * sa).collect();
        breaks.extend(b.segment().breaks().iter().map(|t| off + t * sb));
        let h = self.prog.period.min(o / 64.0).max(1e-6);
        let ws = &mut self.ws;
        window::sampled(
            off,
            ta,
            h,
            &breaks,
            &mut self.state,
            |u, out| blend_state(a, b, sa, sb, off, u, ws, out),
            &mut self.ex,
        )
        .map_err(|e| e.in_move(i))
    }

    /// The steps that share step `k`'s clock scaling: the parts of its FLY_CART chain, or
    /// itself.
    fn members(&self, k: usize) -> std::ops::Range<usize> {
        members(&self.steps, k)
    }

    /// Slows each move that alone exceeds a joint's velocity or acceleration limit (the parts
    /// of a FLY_CART chain together).
    fn slow_moves(&mut self) -> Result<()> {
        let mut i = 0;
        while i < self.steps.len() {
            let group = self.members(i);
            i = group.end;
            if let Body::Joint(..) = self.steps[group.start].body {
                continue; // within the (overridden) limits by construction
            }
            let mut r: f64 = 1.0;
            for k in group.clone() {
                let d = self.steps[k].segment().duration() * self.scales[k];
                self.step_extremes(k, 0.0, d)?;
                r = r.max(self.ratio(&self.ex));
            }
            if r > 1.0 + LIMIT_TOLERANCE {
                let f = r * (1.0 + SLOW_MARGIN);
                for k in group {
                    self.scales[k] *= f;
                    self.by_limits[k] = f;
                }
            }
        }
        Ok(())
    }

    /// The overlap that move `i`'s ending asks for, before the limit checks.
    fn wanted_overlap(&mut self, i: usize) -> Result<f64> {
        let (a, b) = (&self.steps[i], &self.steps[i + 1]);
        if !a.end.blends() || (a.group.is_some() && a.group == b.group) {
            return Ok(0.0);
        }
        let (sa, sb) = (self.scales[i], self.scales[i + 1]);
        let (da, db) = (a.segment().duration() * sa, b.segment().duration() * sb);
        if da <= 0.0 || db <= 0.0 {
            return Ok(0.0);
        }
        let decel = a.segment().ramps().1 * sa;
        let accel = b.segment().ramps().0 * sb;
        let cap = decel.min(accel).min(da).min(db).max(0.0);
        match a.end {
            End::Fine => Ok(0.0),
            End::Fly { percent } => Ok((percent / 100.0 * decel).min(cap)),
            End::FlyDistance { distance } | End::FlyCartesian { distance } => {
                self.overlap_for_distance(i, cap, distance)
            }
        }
    }

    /// Largest tool distance from the corner of moves `i`, `i + 1` over a blend of overlap `o`.
    fn corner_distance(&mut self, i: usize, o: f64, samples: usize) -> Result<f64> {
        let (a, b) = (&self.steps[i], &self.steps[i + 1]);
        let (sa, sb) = (self.scales[i], self.scales[i + 1]);
        let ta = a.segment().duration() * sa;
        let off = ta - o;
        // The corner and the blend's path are those of move i's tool.
        let model = &a.kin;
        let corner = soave_robot::forward_kinematics(model, &mut self.ws.data, &a.qf)?
            .translation
            .vector;
        let mut worst: f64 = 0.0;
        for k in 0..=samples {
            let u = off + o * (k as f64 / samples as f64);
            blend_state(a, b, sa, sb, off, u, &mut self.ws, &mut self.state)
                .map_err(|e| e.in_move(i))?;
            let p = soave_robot::forward_kinematics(model, &mut self.ws.data, &self.state.q)?;
            worst = worst.max((p.translation.vector - corner).norm());
        }
        Ok(worst)
    }

    /// The longest overlap up to `cap` whose blend keeps the tool within `distance` of the
    /// corner (bisection on a coarse grid, then checked on the control period's grid).
    fn overlap_for_distance(&mut self, i: usize, cap: f64, distance: f64) -> Result<f64> {
        let fine = |o: f64, period: f64| ((o / period).ceil() as usize).clamp(8, 4096);
        let period = self.prog.period;
        if self.corner_distance(i, cap, fine(cap, period))? <= distance {
            return Ok(cap);
        }
        let (mut lo, mut hi) = (0.0, cap);
        for _ in 0..24 {
            let mid = 0.5 * (lo + hi);
            if self.corner_distance(i, mid, 24)? <= distance {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let mut o = lo;
        for _ in 0..40 {
            if o <= 0.0 || self.corner_distance(i, o, fine(o, period))? <= distance {
                return Ok(o);
            }
            o *= 0.9;
        }
        Ok(0.0)
    }

    /// Chooses every blend's overlap and slows moves until every blend keeps the limits.
    fn make_blends(&mut self) -> Result<()> {
        let n = self.steps.len();
        if n < 2 {
            return Ok(());
        }
        let lower: Vec<f64> = self.prog.model.lower_limits();
        let upper: Vec<f64> = self.prog.model.upper_limits();
        let mut settled = false;
        for _pass in 0..MAX_BLEND_PASSES * n {
            let mut changed = false;
            for i in 0..n - 1 {
                if self.declined[i] {
                    self.overlaps[i] = 0.0;
                    continue;
                }
                let mut o = self.wanted_overlap(i)?;
                if o <= 0.0 {
                    self.overlaps[i] = 0.0;
                    continue;
                }
                // A blend that leaves the position limits is shortened until it stays in.
                let mut tries = 0;
                loop {
                    self.blend_extremes(i, o)?;
                    let inside = (0..lower.len()).all(|j| {
                        self.ex.qmin[j] >= lower[j] - 1e-12 && self.ex.qmax[j] <= upper[j] + 1e-12
                    });
                    if inside {
                        break;
                    }
                    tries += 1;
                    o *= 0.5;
                    if tries > 30 {
                        o = 0.0;
                        break;
                    }
                }
                // Velocities over a limit: shorten the overlap (both profiles are at rest at
                // the corner, so a short enough overlap keeps any velocity limit).
                if o > 0.0 && self.velocity_ratio(&self.ex) > 1.0 + LIMIT_TOLERANCE {
                    let (mut lo, mut hi) = (0.0, o);
                    for _ in 0..40 {
                        let mid = 0.5 * (lo + hi);
                        self.blend_extremes(i, mid)?;
                        if self.velocity_ratio(&self.ex) <= 1.0 + LIMIT_TOLERANCE {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    o = lo;
                    if o > 0.0 {
                        self.blend_extremes(i, o)?;
                    }
                }
                self.overlaps[i] = o;
                if o <= 0.0 {
                    continue;
                }
                // Accelerations over a limit (a joint that reverses: the deceleration of one
                // move and the acceleration of the next add up): slow the overlapped ramps.
                let ar = self.acceleration_ratio(&self.ex);
                if ar > 1.0 + LIMIT_TOLERANCE {
                    let f = ar * (1.0 + SLOW_MARGIN);
                    let joints = matches!(self.steps[i].body, Body::Joint(..))
                        && matches!(self.steps[i + 1].body, Body::Joint(..));
                    if joints {
                        // Joint moves: replan the two ramps with the acceleration divided by f
                        // (a ramp's acceleration scales with its limit).
                        self.dec_derate[i] *= f;
                        self.acc_derate[i + 1] *= f;
                        self.replan(i)?;
                        self.replan(i + 1)?;
                    } else {
                        // Other segments: slow both uniformly (acceleration / r^2).
                        let r = f.sqrt();
                        self.blend_scale[i] *= r;
                        for k in self.members(i).start..self.members(i + 1).end {
                            self.scales[k] *= r;
                            self.by_blends[k] *= r;
                        }
                    }
                    changed = true;
                }
            }
            if !changed {
                // A blend whose slowed ramps cost more time than its overlap saves is not worth
                // making: stop there instead, and settle the others again.
                let mut declined = false;
                for i in 0..n - 1 {
                    if self.overlaps[i] > 0.0 && self.blend_cost(i)? >= self.overlaps[i] {
                        self.declined[i] = true;
                        self.overlaps[i] = 0.0;
                        self.dec_derate[i] = 1.0;
                        self.acc_derate[i + 1] = 1.0;
                        self.replan(i)?;
                        self.replan(i + 1)?;
                        let r = self.blend_scale[i];
                        self.blend_scale[i] = 1.0;
                        for k in self.members(i).start..self.members(i + 1).end {
                            self.scales[k] /= r;
                            self.by_blends[k] /= r;
                        }
                        declined = true;
                    }
                }
                if !declined {
                    settled = true;
                    break;
                }
            }
        }
        if settled {
            return Ok(());
        }
        // The passes did not settle: name the first blend that still exceeds a limit.
        for i in 0..n - 1 {
            let o = self.wanted_overlap(i)?;
            if o > 0.0 {
                self.blend_extremes(i, o)?;
                if self.ratio(&self.ex) > 1.0 + LIMIT_TOLERANCE {
                    return Err(Error::at_move(
                        i,
                        format!(
                            "the blend into move {} cannot be made within the joint limits \
                             (still over after {MAX_BLEND_PASSES} passes of slowing)",
                            i + 1
                        ),
                        Some(1.0),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Lays the moves on one clock and computes the certificate.
    fn finish(mut self, torque: &[(f64, Option<usize>)]) -> Result<Motion> {
        let n = self.steps.len();
        let mut starts = Vec::with_capacity(n);
        let mut t = 0.0;
        for i in 0..n {
            starts.push(t);
            let d = self.steps[i].segment().duration() * self.scales[i];
            t += d - if i + 1 < n { self.overlaps[i] } else { 0.0 };
        }
        let duration = t;
        let mut pieces = Vec::with_capacity(2 * n);
        for i in 0..n {
            let d = self.steps[i].segment().duration() * self.scales[i];
            let before = if i > 0 { self.overlaps[i - 1] } else { 0.0 };
            let after = if i + 1 < n { self.overlaps[i] } else { 0.0 };
            pieces.push((starts[i] + before, Piece::Solo(i)));
            if after > 0.0 {
                pieces.push((starts[i] + d - after, Piece::Blend(i)));
            }
        }
        // Kinematic extremes piece by piece: exact for joint moves and their blends.
        let dof = self.prog.model.dof();
        let mut total = Extremes::new(dof);
        for i in 0..n {
            let d = self.steps[i].segment().duration() * self.scales[i];
            let before = if i > 0 { self.overlaps[i - 1] } else { 0.0 };
            let after = if i + 1 < n { self.overlaps[i] } else { 0.0 };
            self.step_extremes(i, before, d - after)?;
            total.merge(&self.ex);
            if after > 0.0 {
                self.blend_extremes(i, after)?;
                total.merge(&self.ex);
            }
        }
        let mut slowed = Vec::new();
        for i in 0..n {
            let now = self.steps[i].segment().duration() * self.scales[i];
            let factor = if self.durations[i] > 0.0 {
                now / self.durations[i]
            } else {
                1.0
            };
            if factor > 1.0 {
                let (for_torque, joint) = torque[i];
                slowed.push(Slowdown {
                    index: i,
                    factor,
                    for_limits: self.by_limits[i],
                    for_blends: (factor / (self.by_limits[i] * for_torque)).max(1.0),
                    for_torque,
                    torque_joint: joint,
                });
            }
        }
        let unmade_blends = (0..n.saturating_sub(1))
            .filter(|&i| {
                let step = &self.steps[i];
                let in_chain = step.group.is_some() && step.group == self.steps[i + 1].group;
                let asked = match step.end {
                    End::Fine => false,
                    End::Fly { percent } => percent > 0.0,
                    End::FlyDistance { distance } | End::FlyCartesian { distance } => {
                        distance > 0.0
                    }
                };
                asked && !in_chain && self.overlaps[i] <= 0.0
            })
            .collect();
        let mut motion = Motion::assemble(
            &self.prog.model,
            &self.steps,
            self.prog.period,
            self.scales,
            self.overlaps,
            starts,
            pieces,
            duration,
            total,
            slowed,
        )?;
        motion.unmade_blends = unmade_blends;
        Ok(motion)
    }
}

/// The steps that share step `k`'s clock: the parts of its FLY_CART chain, or itself.
fn members(steps: &[Arc<Step>], k: usize) -> std::ops::Range<usize> {
    match steps[k].group {
        Some(g) => {
            let mut e = g;
            while e < steps.len() && steps[e].group == Some(g) {
                e += 1;
            }
            g..e
        }
        None => k..k + 1,
    }
}

/// The state of the blend of steps `a` and `b` at time `u` of `a`'s clock, `b` starting at
/// `off`: `a`'s tail plus `b`'s head minus the corner. Allocates nothing.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(crate) fn blend_state(
    a: &Step,
    b: &Step,
    sa: f64,
    sb: f64,
    off: f64,
    u: f64,
    ws: &mut Workspace,
    out: &mut JointState,
) -> Result<()> {
    a.eval(sa, u, ws, out)?;
    let mut head = std::mem::take(&mut ws.scratch);
    let r = b.eval(sb, u - off, ws, &mut head);
    if r.is_ok() {
        for j in 0..out.q.len() {
            out.q[j] += head.q[j] - a.qf[j];
            out.qd[j] += head.qd[j];
            out.qdd[j] += head.qdd[j];
            out.jerk[j] += head.jerk[j];
        }
        out.has_jerk &= head.has_jerk;
    }
    ws.scratch = head;
    r
}
