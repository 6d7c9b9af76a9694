//! Linear and circular moves of the tool centre point (TCP), exact at any time.
//!
//! A Cartesian move is a pose trajectory of the tool frame in the world (`soave-geom`: a
//! segment, or the arc through a via point, timed by arc length at minimum time under a linear
//! and a rotational speed and acceleration; the slower of position and orientation sets the
//! duration) turned into joints by inverse kinematics at every evaluation:
//!
//! ```text
//! q(t)   = IK(T(t))                      on the start configuration's branch
//! qd(t)  = J(q)^-1 (v, w)                 J: geometric Jacobian at the TCP, world axes
//! qdd(t) = J(q)^-1 ((a, wdot) - Jdot qd)
//! ```
//! so positions, velocities and accelerations are exact (no differencing of samples).
//!
//! **Branch.** An arm with a closed-form solver keeps the start joint vector's configuration
//! flags (S, E, W) for the whole move; each joint takes the whole-turn variant nearest to the
//! joint vector stored for the nearest point of the planning grid, so that a joint crossing
//! ±pi stays continuous. An arm without one (a URDF) runs Newton's method on the pose error
//! from that stored joint vector. Both are deterministic and allocate nothing at evaluation.
//!
//! **Orientation.** [`OrientationMode::AxisAngle`]: about the fixed axis of `Ri^T Rf` (the
//! lecture's axis-angle method), timed on its own law. [`OrientationMode::PathRelative`]
//! (`$ORNT_TYPE RS_TRAJ`): the frame turns with the path's tangent (on an arc of axis `a` and
//! curvature `kappa`, by `kappa s` about `a`; on a segment not at all), and whatever rotation
//! is left to reach the target is spread over the path by arc length about a fixed axis of the
//! tool:
//! ```text
//! R(s) = Rot(a, kappa s) Ri Rot(r, theta_r s / L),  Rot(r, theta_r) = (Rot(a, kappa L) Ri)^T Rf
//! w    = sdot (kappa a + theta_r/L c),  c = Rot(a, kappa s) Ri r
//! |w| <= sdot (kappa + theta_r/L),  |wdot| <= sddot (kappa + theta_r/L) + sdot^2 kappa theta_r/L
//! ```
//! and the arc-length law is planned under the linear limits and under the rotational ones
//! through these bounds.
//!
//! **Limits.** Joint limits along a Cartesian move have no closed form. Planning walks a grid
//! no coarser than the control period (on the final, slowed clock), both sides of every break
//! of the timing laws, and refines every local maximum of each joint's position, speed and
//! acceleration by golden-section search between its grid neighbours. A move that exceeds a
//! joint's velocity or acceleration limit is slowed uniformly (`t -> t/k`: `qd/k`, `qdd/k^2`)
//! until it holds; [`LimitReport`] says what was checked and by how much the move was slowed.
//! The move's errors name it (its index) and the fraction of the path where they occur.

use crate::error::{Error, Result};
use crate::segment::{check_state, JointState, Segment, Workspace};
use nalgebra::{Matrix3, Matrix6, Rotation3, Translation3, Unit, Vector3, Vector6};
use soave_geom::path::LENGTH_TOLERANCE;
use soave_geom::{
    axis_angle, laws, AnyPath, Arc as ArcPath, AxisAnglePath, LawSpec, OrientationPath, Path,
    PoseLimits, PoseTrajectory, Segment as LinePath, TimedOrientation, TimedPath,
};
use soave_robot::{
    configuration_of, forward_kinematics, ik_all, jacobian_dot_times_qd, rotation_log,
    Configuration, Data, JointKind, Model, Transform,
};
use std::f64::consts::{SQRT_2, TAU};
use std::sync::Arc;

/// Smallest singular value of the 6 x 6 Jacobian (columns in m and rad per joint unit) below
/// which the arm counts as singular: there a TCP speed of 1 m/s would need joint rates above
/// 1000 rad/s.
pub const SINGULAR_VALUE_TOLERANCE: f64 = 1e-3;

/// The control period assumed when none is given [s].
pub const DEFAULT_PERIOD: f64 = 0.002;

/// Position and rotation residual at which Newton's method stops [m, rad].
const NEWTON_TOLERANCE: f64 = 1e-13;

/// Most Newton iterations per evaluation (from a grid point no more than half a control
/// period away it needs two or three).
const NEWTON_ITERATIONS: usize = 30;

/// Relative margin added to a slowdown so that the slowed peaks sit strictly within the limits.
const SLOWDOWN_MARGIN: f64 = 1e-9;

/// Most grid points a move is checked on (about 35 min at 2 ms): beyond it planning would hold
/// hundreds of MB.
pub const MAX_GRID_POINTS: usize = 1 << 20;

/// Fewest grid intervals a move is checked on, however long the period: a move at rest at both
/// ends checked on its two end points alone would show no speed at all, and a local maximum is
/// refined only between two grid neighbours.
pub const MIN_GRID_INTERVALS: usize = 4;

/// Golden-section iterations of a refinement (the bracket shrinks by 0.618 each).
const REFINE_ITERATIONS: usize = 40;

/// Absolute tolerance [rad or m] of a joint step against the integral of its speed; below it a
/// mismatch is rounding (the IK is exact to about 1e-13).
const JUMP_TOLERANCE: f64 = 1e-9;

/// Half-width of the two evaluations around a break [s]: the two sides of the break.
const BREAK_SIDE: f64 = 1e-9;

/// How the tool's orientation moves from the start to the target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OrientationMode {
    /// About the fixed axis of `Ri^T Rf`, by its angle (in `[0, pi]`): `$ORNT_TYPE RS_WORLD`.
    #[default]
    AxisAngle,
    /// Fixed relative to the path's tangent, the residual rotation spread by arc length:
    /// `$ORNT_TYPE RS_TRAJ`.
    PathRelative,
}

impl OrientationMode {
    /// The mode's name ("axis_angle", "path_relative").
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            OrientationMode::AxisAngle => "axis_angle",
            OrientationMode::PathRelative => "path_relative",
        }
    }
}

/// What a Cartesian move is planned with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartesianOptions {
    /// Linear speed and acceleration of the TCP [m/s, m/s²], rotational speed and
    /// acceleration [rad/s, rad/s²].
    pub limits: PoseLimits,
    /// The timing law, planned at minimum time under the limits.
    pub law: LawSpec,
    /// The orientation interpolation.
    pub orientation: OrientationMode,
    /// The control period [s]: the joint-limit grid is no coarser than it.
    pub period: f64,
    /// The configuration flags the target was taught with (PDL2's configuration string), for
    /// an arm with a closed-form solver: a move whose start has other flags is refused, since
    /// a linear or circular move cannot change configuration. `None`: the start's flags.
    pub configuration: Option<Configuration>,
}

impl CartesianOptions {
    /// Options with the given limits, a trapezoidal law, axis-angle orientation and a 2 ms
    /// control period.
    #[must_use]
    pub fn new(limits: PoseLimits) -> Self {
        Self {
            limits,
            law: LawSpec::from(&laws::TrapezoidLaw),
            orientation: OrientationMode::AxisAngle,
            period: DEFAULT_PERIOD,
            configuration: None,
        }
    }
}

/// The planned state of the tool frame (world axes) at one instant of a move's own clock
/// before any slowdown.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TcpState {
    /// Fraction of the path travelled (of the rotation for a move in place), in `[0, 1]`.
    pub fraction: f64,
    /// Position [m].
    pub position: Vector3<f64>,
    /// Linear velocity [m/s].
    pub velocity: Vector3<f64>,
    /// Linear acceleration [m/s²].
    pub acceleration: Vector3<f64>,
    /// Orientation.
    pub rotation: Matrix3<f64>,
    /// Angular velocity [rad/s].
    pub angular_velocity: Vector3<f64>,
    /// Angular acceleration [rad/s²].
    pub angular_acceleration: Vector3<f64>,
}

impl TcpState {
    /// The pose as a rigid transform.
    #[must_use]
    pub fn pose(&self) -> Transform {
        Transform::from_parts(
            Translation3::from(self.position),
            Rotation3::from_matrix_unchecked(self.rotation),
        )
    }
}

/// What the planning check of a Cartesian move looked at, and what it changed.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitReport {
    /// The control period asked for [s].
    pub period: f64,
    /// Spacing of the checked grid on the final clock [s] (`<= period`).
    pub grid_step: f64,
    /// Grid points checked (both ends included).
    pub grid_points: usize,
    /// Break sides checked (two per interior break of the timing laws).
    pub break_sides: usize,
    /// Local maxima of joint position, speed or acceleration refined between grid points.
    pub refinements: usize,
    /// Uniform slowdown `k >= 1` (duration multiplied by `k`, speeds divided by `k`,
    /// accelerations by `k^2`); 1 when the joint limits held as planned.
    pub slowdown: f64,
    /// The joint and the limit ("velocity" or "acceleration") that set the slowdown.
    pub slowed_by: Option<(usize, &'static str)>,
    /// Smallest distance of any joint to its position limits over the move [rad or m].
    pub position_margin: f64,
    /// Largest `|qd_i| / velocity_limit_i` after the slowdown (0 without finite limits).
    pub velocity_ratio: f64,
    /// Largest `|qdd_i| / acceleration_limit_i` after the slowdown.
    pub acceleration_ratio: f64,
    /// Smallest singular value of the Jacobian at the grid point where its cheap lower bound
    /// `1/|J^-1|_F` is smallest: within a factor sqrt(6) of the smallest on the grid (each
    /// point below the singularity tolerance by its bound gets an exact SVD).
    pub min_singular_value: f64,
}

/// A linear or circular move of the TCP, planned and checked: a [`Segment`].
#[derive(Debug, Clone)]
pub struct CartesianMove {
    kind: &'static str,
    index: usize,
    model: Arc<Model>,
    /// The model the closed-form solver runs on: position limits removed, so that every
    /// branch is returned and limits are checked here, with the value that violates them.
    ik_model: Option<Arc<Model>>,
    config: Option<Configuration>,
    motion: Motion,
    /// The duration before the slowdown [s].
    base_duration: f64,
    slowdown: f64,
    /// Joint vectors at `grid_step * j` on the unslowed clock: the branch references.
    grid: Vec<[f64; 6]>,
    grid_step: f64,
    breaks: Vec<f64>,
    report: LimitReport,
}

impl CartesianMove {
    /// A linear move of the TCP from where `start` puts it to `target` (a world pose of the
    /// model's tool frame). `index` is the move's place in its sequence, named by errors.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for an arm that does not have 6 joints or a bad option;
    /// [`Error::Move`] (naming `index` and the fraction of the path) for an unreachable
    /// target, a joint limit, a singularity or a configuration change met along the move.
    pub fn linear(
        model: &Arc<Model>,
        index: usize,
        start: &[f64],
        target: &Transform,
        options: &CartesianOptions,
    ) -> Result<Self> {
        Self::plan(model, index, start, None, target, options)
    }

    /// A circular move of the TCP from where `start` puts it, through the point `via` [m,
    /// world], to `target`; the via point's orientation plays no part.
    ///
    /// # Errors
    /// As [`CartesianMove::linear`]; a degenerate circle (coincident or collinear points).
    pub fn circular(
        model: &Arc<Model>,
        index: usize,
        start: &[f64],
        via: &Vector3<f64>,
        target: &Transform,
        options: &CartesianOptions,
    ) -> Result<Self> {
        Self::plan(model, index, start, Some(via), target, options)
    }

    fn plan(
        model: &Arc<Model>,
        index: usize,
        start: &[f64],
        via: Option<&Vector3<f64>>,
        target: &Transform,
        options: &CartesianOptions,
    ) -> Result<Self> {
        let kind = if via.is_some() { "circular" } else { "linear" };
        validate(model, start, via, target, options).map_err(|e| e.in_move(index))?;
        Self::plan_motion(model, index, start, target, options, kind, |p| {
            Motion::build(p, via, target, options)
        })
    }

    /// Linear moves of the TCP from where `start` puts it through `targets` (world poses of the
    /// model's tool frame), each corner rounded by an arc that leaves and rejoins the segments
    /// at `zones[k]` [m] from the corner at `targets[k]` (at most half of either neighbouring
    /// segment), timed as one path by arc length under `options` (FLY_CART: the TCP keeps its
    /// speed through the corners; the rotational limits hold through bounds of the orientation's
    /// derivatives along the path). Orientation about a fixed axis on each segment, blended in
    /// the arcs (see the module's text). The move starts and ends at rest.
    ///
    /// # Errors
    /// As [`CartesianMove::linear`]; [`Error::InvalidInput`] for `zones` not one shorter than
    /// `targets`, a non-positive zone, path-relative orientation, or a corner that turns back
    /// on itself.
    pub fn linear_chain(
        model: &Arc<Model>,
        index: usize,
        start: &[f64],
        targets: &[Transform],
        zones: &[f64],
        options: &CartesianOptions,
    ) -> Result<Self> {
        let at = |e: Error| e.in_move(index);
        let Some(last) = targets.last() else {
            return Err(at(Error::invalid(
                "targets",
                "none",
                "give at least one target",
            )));
        };
        if zones.len() + 1 != targets.len() {
            return Err(at(Error::invalid(
                "zones",
                format!("{} zones for {} targets", zones.len(), targets.len()),
                "one zone per corner: one fewer than the targets",
            )));
        }
        if let Some(z) = zones.iter().find(|z| !(z.is_finite() && **z > 0.0)) {
            return Err(at(Error::invalid("zone", z, "must be finite and > 0 [m]")));
        }
        if options.orientation != OrientationMode::AxisAngle {
            return Err(at(Error::invalid(
                "orientation",
                options.orientation.name(),
                "a Cartesian fly chain turns the tool about a fixed axis per segment: use axis_angle",
            )));
        }
        for t in targets {
            validate(model, start, None, t, options).map_err(at)?;
        }
        Self::plan_motion(model, index, start, last, options, "linear", |p| {
            Ok(Motion::Chain(Box::new(Chain::build(
                p, targets, zones, options,
            )?)))
        })
    }

    /// The corners of a chain: (start, middle, end) of each arc, on the move's clock (the three
    /// equal at a corner that does not turn; empty for other moves).
    #[must_use]
    pub fn chain_corners(&self) -> Vec<(f64, f64, f64)> {
        let Motion::Chain(c) = &self.motion else {
            return Vec::new();
        };
        let law = c.path.law();
        let t_of = |s: f64| {
            let (mut lo, mut hi) = (0.0, law.duration());
            for _ in 0..60 {
                let m = 0.5 * (lo + hi);
                if law.eval(m).position < s {
                    lo = m;
                } else {
                    hi = m;
                }
            }
            0.5 * (lo + hi) * self.slowdown
        };
        c.corners()
            .into_iter()
            .map(|(a, m, b)| (t_of(a), t_of(m), t_of(b)))
            .collect()
    }

    #[allow(clippy::too_many_arguments)]
    fn plan_motion(
        model: &Arc<Model>,
        index: usize,
        start: &[f64],
        target: &Transform,
        options: &CartesianOptions,
        kind: &'static str,
        build: impl FnOnce(&Transform) -> soave_geom::Result<Motion>,
    ) -> Result<Self> {
        let mut data = model.data();
        let start_pose = forward_kinematics(model, &mut data, start)?;
        let motion = build(&start_pose).map_err(|e| Error::from(e).in_move(index))?;
        let (ik_model, config) = if model.analytic_ik().is_some() {
            // the target alone first, so that an unreachable one says so plainly
            if let Err(e) = ik_all(model, target) {
                if matches!(e, soave_robot::Error::Unreachable { .. }) {
                    return Err(Error::at_move(
                        index,
                        format!("the target is unreachable ({e})"),
                        Some(1.0),
                    ));
                }
            }
            let mut free = (**model).clone();
            for j in free.joints_mut() {
                j.limits.lower = f64::NEG_INFINITY;
                j.limits.upper = f64::INFINITY;
            }
            (
                Some(Arc::new(free)),
                Some(configuration_of(model, start).map_err(|e| Error::from(e).in_move(index))?),
            )
        } else {
            (None, None)
        };
        match (&options.configuration, &config) {
            (Some(want), Some(have)) if !want.same_flags(have) => {
                let (mut w, mut h) = (*want, *have);
                (w.turns, h.turns) = ([0; 6], [0; 6]);
                return Err(Error::at_move(
                    index,
                    format!(
                        "the target's configuration {:?} differs from the start's {:?}: a {kind} move would need a configuration change; use a joint move",
                        w.to_string(),
                        h.to_string()
                    ),
                    Some(1.0),
                ));
            }
            (Some(want), None) => {
                return Err(Error::invalid(
                    "configuration",
                    format!("{:?}", want.to_string()),
                    format!(
                        "configuration flags need an arm with a closed-form solver; {:?} has none",
                        model.name()
                    ),
                )
                .in_move(index));
            }
            _ => {}
        }
        let mut q0 = [0.0; 6];
        q0.copy_from_slice(start);
        let base_duration = motion.duration();
        let mut mv = CartesianMove {
            kind,
            index,
            model: Arc::clone(model),
            ik_model,
            config,
            breaks: motion.breaks(),
            motion,
            base_duration,
            slowdown: 1.0,
            grid: vec![q0],
            grid_step: 0.0,
            report: LimitReport {
                period: options.period,
                grid_step: 0.0,
                grid_points: 1,
                break_sides: 0,
                refinements: 0,
                slowdown: 1.0,
                slowed_by: None,
                position_margin: f64::INFINITY,
                velocity_ratio: 0.0,
                acceleration_ratio: 0.0,
                min_singular_value: f64::INFINITY,
            },
        };
        mv.check(&mut data, &q0, options.period)?;
        Ok(mv)
    }

    /// The move's index in its sequence.
    #[must_use]
    pub fn index(&self) -> usize {
        self.index
    }
    /// What the planning check looked at and the slowdown it applied.
    #[must_use]
    pub fn report(&self) -> &LimitReport {
        &self.report
    }
    /// The configuration flags the move keeps (arms with a closed-form solver).
    #[must_use]
    pub fn configuration(&self) -> Option<&Configuration> {
        self.config.as_ref()
    }
    /// The joint vector at the end of the move.
    #[must_use]
    pub fn end_joints(&self) -> [f64; 6] {
        self.grid[self.grid.len() - 1]
    }
    /// The uniform slowdown applied (>= 1).
    #[must_use]
    pub fn slowdown(&self) -> f64 {
        self.slowdown
    }
    /// The programmed tool pose at time `t` of the move's (slowed) clock, with its velocity
    /// and acceleration on that clock.
    #[must_use]
    pub fn tcp(&self, t: f64) -> TcpState {
        let k = self.slowdown;
        let mut st = self.motion.state((t / k).clamp(0.0, self.base_duration));
        st.velocity /= k;
        st.angular_velocity /= k;
        st.acceleration /= k * k;
        st.angular_acceleration /= k * k;
        st
    }

    /// How fast the path fraction of [`TcpState::fraction`] grows at time `t` of the move's
    /// (slowed) clock [1/s]: the arc-length speed over the path's length (the turning speed
    /// over the angle for a move in place). The time-optimal timing of the move's path
    /// ([`crate::TimeOptimal::cartesian`]) takes the joint rates per unit of fraction from it.
    pub(crate) fn fraction_rate(&self, t: f64) -> f64 {
        let k = self.slowdown;
        self.motion
            .fraction_rate((t / k).clamp(0.0, self.base_duration))
            / k
    }

    /// The model the move runs on (its base and tool in force).
    pub(crate) fn model(&self) -> &Arc<Model> {
        &self.model
    }

    /// The reference joint vector for the unslowed time `tau`: the nearest grid point.
    fn reference(&self, tau: f64) -> &[f64; 6] {
        if self.grid_step <= 0.0 {
            return &self.grid[0];
        }
        let j = (tau / self.grid_step).round();
        let j = if j.is_finite() && j > 0.0 {
            (j as usize).min(self.grid.len() - 1)
        } else {
            0
        };
        &self.grid[j]
    }

    /// The IK of `pose` on the move's branch, next to `reference`.
    fn solve(&self, data: &mut Data, pose: &Transform, reference: &[f64; 6]) -> Fail<[f64; 6]> {
        match (&self.ik_model, &self.config) {
            (Some(free), Some(config)) => closed_form(free, config, pose, reference),
            _ => newton(&self.model, data, pose, reference),
        }
    }

    /// Joint state on the unslowed clock at `tau` with the Jacobian's smallest singular value
    /// where it matters: exact (an SVD) when the cheap lower bound `1/|J^-1|_F` is below
    /// `exact_below`, the bound otherwise (`sigma_min` lies in `[bound, sqrt(6) bound]`, so a
    /// point whose bound is above the singularity tolerance, or above the smallest value met
    /// so far, cannot be singular nor the smallest).
    fn sample(
        &self,
        data: &mut Data,
        tau: f64,
        reference: &[f64; 6],
        exact_below: f64,
    ) -> Fail<Sample> {
        let mut s = self.sample_fast(data, tau, reference)?;
        if s.sigma < exact_below {
            s.sigma = jacobian6(&self.model, data).singular_values().min();
        }
        Ok(s)
    }

    /// Joint state on the unslowed clock at `tau`: `q` by IK, `qd`, `qdd` by an LU solve of the
    /// Jacobian with `Jdot qd` from the robot crate; `sigma` is the lower bound `1/|J^-1|_F` of
    /// the smallest singular value. What evaluation and the refinements use.
    fn sample_fast(&self, data: &mut Data, tau: f64, reference: &[f64; 6]) -> Fail<Sample> {
        let st = self.motion.state(tau);
        let q = self.solve(data, &st.pose(), reference)?;
        let unreachable = |e: soave_robot::Error| Failure::Unreachable(e.to_string());
        forward_kinematics(&self.model, data, &q).map_err(unreachable)?;
        let lu = jacobian6(&self.model, data).lu();
        let (v, w) = (st.velocity, st.angular_velocity);
        let twist = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
        let x = lu.solve(&twist).ok_or(Failure::Singular(0.0))?;
        let qd: [f64; 6] = x.into();
        let bias = jacobian_dot_times_qd(&self.model, data, &q, &qd).map_err(unreachable)?;
        let (a, dw) = (st.acceleration, st.angular_acceleration);
        let rhs = Vector6::new(
            a.x - bias[0],
            a.y - bias[1],
            a.z - bias[2],
            dw.x - bias[3],
            dw.y - bias[4],
            dw.z - bias[5],
        );
        let qdd: [f64; 6] = lu.solve(&rhs).ok_or(Failure::Singular(0.0))?.into();
        let inverse = lu.try_inverse().ok_or(Failure::Singular(0.0))?;
        let bound = 1.0 / inverse.norm();
        if !(qd.iter().chain(qdd.iter()).all(|v| v.is_finite()) && bound.is_finite()) {
            return Err(Failure::Singular(0.0));
        }
        Ok(Sample {
            fraction: st.fraction,
            q,
            qd,
            qdd,
            sigma: bound,
        })
    }

    fn fail(&self, f: Failure, fraction: f64) -> Error {
        let what = match f {
            Failure::Unreachable(reason) => format!("the path is unreachable ({reason})"),
            Failure::Singular(sigma) => format!(
                "the arm is singular (smallest singular value of the Jacobian {sigma:.3e} < {SINGULAR_VALUE_TOLERANCE:e})"
            ),
            Failure::ConfigChange { from, to } => format!(
                "a {} move would need a configuration change (from {:?} to {:?})",
                self.kind,
                from.to_string(),
                to
            ),
            Failure::Jump { joint, step } => format!(
                "joint {joint} would jump by {step:.6} between neighbouring points: the {} move would need a configuration change",
                self.kind
            ),
            Failure::Limit { joint, name, value, lower, upper } => format!(
                "joint {joint} ({name}) reaches {value:.9} outside its limits [{lower}, {upper}]"
            ),
        };
        Error::at_move(
            self.index,
            format!("{what} at fraction {fraction:.6} of the {} move", self.kind),
            Some(fraction),
        )
    }

    /// Walks the grid, refines, slows down until the velocity and acceleration limits hold.
    fn check(&mut self, data: &mut Data, start: &[f64; 6], period: f64) -> Result<()> {
        let t_base = self.base_duration;
        if t_base <= 0.0 {
            let s = self
                .sample(data, 0.0, start, f64::INFINITY)
                .map_err(|f| self.fail(f, 0.0))?;
            self.grid = vec![s.q];
            self.report.position_margin = self.position_margin(&s.q);
            self.report.min_singular_value = s.sigma;
            return Ok(());
        }
        let mut k = 1.0_f64;
        for _pass in 0..6 {
            // a grid no coarser than the period on the slowed clock
            let points = (t_base * k / period).ceil();
            if points.is_nan() || points > MAX_GRID_POINTS as f64 {
                return Err(Error::at_move(
                    self.index,
                    format!(
                        "the {} move lasts {:.6} s (slowed {k:.6} times): checking it every {period} s needs {points:.0} points, more than {MAX_GRID_POINTS}; use higher speeds or a longer period",
                        self.kind,
                        t_base * k
                    ),
                    None,
                ));
            }
            let n = (points as usize).max(MIN_GRID_INTERVALS);
            let h = t_base / n as f64;
            let mut grid = Vec::with_capacity(n + 1);
            let mut samples: Vec<Sample> = Vec::with_capacity(n + 1);
            let mut reference = *start;
            // the point of smallest bound 1/|J^-1|_F, where the report's SVD is taken
            let (mut min_sigma, mut min_at) = (f64::INFINITY, *start);
            for j in 0..=n {
                let tau = if j == n { t_base } else { h * j as f64 };
                let s = self
                    .sample(data, tau, &reference, SINGULAR_VALUE_TOLERANCE)
                    .map_err(|f| self.fail(f, self.motion.state(tau).fraction))?;
                let sigma = s.sigma;
                if sigma < SINGULAR_VALUE_TOLERANCE {
                    return Err(self.fail(Failure::Singular(sigma), s.fraction));
                }
                if sigma < min_sigma {
                    (min_sigma, min_at) = (sigma, s.q);
                }
                if let Some(prev) = samples.last() {
                    let tprev = h * (j - 1) as f64;
                    self.continuous(data, tprev, prev, tau, &s, 0)
                        .map_err(|(f, at)| self.fail(f, at))?;
                }
                self.limits_at(&s)?;
                reference = s.q;
                grid.push(s.q);
                samples.push(s);
            }
            self.grid = grid;
            self.grid_step = h;
            // both sides of every interior break
            let mut extra: Vec<Sample> = Vec::new();
            for &b in &self.breaks {
                if b <= 0.0 || b >= t_base {
                    continue;
                }
                for tau in [b - BREAK_SIDE, b + BREAK_SIDE] {
                    let r = *self.reference(tau);
                    let s = self
                        .sample_fast(data, tau, &r)
                        .map_err(|f| self.fail(f, self.motion.state(tau).fraction))?;
                    self.limits_at(&s)?;
                    extra.push(s);
                }
            }
            let break_sides = extra.len();
            // refine each local maximum of every limited quantity
            let mut refinements = 0;
            for i in 0..6 {
                let lim = self.model.joints()[i].limits;
                let quantities: [(bool, Quantity); 4] = [
                    (lim.upper.is_finite(), |s, i| s.q[i]),
                    (lim.lower.is_finite(), |s, i| -s.q[i]),
                    (lim.velocity.is_finite(), |s, i| s.qd[i].abs()),
                    (lim.acceleration.is_finite(), |s, i| s.qdd[i].abs()),
                ];
                for (limited, f) in quantities {
                    if !limited {
                        continue;
                    }
                    for j in 1..n {
                        let (a, b, c) = (
                            f(&samples[j - 1], i),
                            f(&samples[j], i),
                            f(&samples[j + 1], i),
                        );
                        if b > a && b >= c {
                            let s =
                                self.refine(data, h * (j - 1) as f64, h * (j + 1) as f64, i, f)?;
                            self.limits_at(&s)?;
                            extra.push(s);
                            refinements += 1;
                        }
                    }
                }
            }
            // the slowdown that the velocity and acceleration limits need
            let (mut need, mut by) = (1.0_f64, None);
            let (mut rv, mut ra, mut margin) = (0.0_f64, 0.0_f64, f64::INFINITY);
            for s in samples.iter().chain(extra.iter()) {
                margin = margin.min(self.position_margin(&s.q));
                for (i, j) in self.model.joints().iter().enumerate() {
                    let v = s.qd[i].abs() / j.limits.velocity;
                    let a = s.qdd[i].abs() / j.limits.acceleration;
                    rv = rv.max(v);
                    ra = ra.max(a);
                    if v > need {
                        need = v;
                        by = Some((i, "velocity"));
                    }
                    if a.sqrt() > need {
                        need = a.sqrt();
                        by = Some((i, "acceleration"));
                    }
                }
            }
            if need <= k {
                self.slowdown = k;
                self.report = LimitReport {
                    period,
                    grid_step: h * k,
                    grid_points: n + 1,
                    break_sides,
                    refinements,
                    slowdown: k,
                    slowed_by: if k > 1.0 { self.report.slowed_by } else { None },
                    position_margin: margin,
                    velocity_ratio: rv / k,
                    acceleration_ratio: ra / (k * k),
                    min_singular_value: {
                        forward_kinematics(&self.model, data, &min_at)?;
                        jacobian6(&self.model, data).singular_values().min()
                    },
                };
                return Ok(());
            }
            k = need * (1.0 + SLOWDOWN_MARGIN);
            self.report.slowed_by = by;
        }
        Err(Error::at_move(
            self.index,
            format!(
                "the joint velocity and acceleration limits did not settle after slowing the {} move down {k:.6} times",
                self.kind
            ),
            None,
        ))
    }

    /// Distance of `q` to the nearest position limit.
    fn position_margin(&self, q: &[f64; 6]) -> f64 {
        self.model
            .joints()
            .iter()
            .zip(q)
            .map(|(j, &v)| (v - j.limits.lower).min(j.limits.upper - v))
            .fold(f64::INFINITY, f64::min)
    }

    fn limits_at(&self, s: &Sample) -> Result<()> {
        for (i, j) in self.model.joints().iter().enumerate() {
            if !j.limits.contains(s.q[i], soave_robot::model::LIMIT_SLACK) {
                return Err(self.fail(
                    Failure::Limit {
                        joint: i,
                        name: j.name.clone(),
                        value: s.q[i],
                        lower: j.limits.lower,
                        upper: j.limits.upper,
                    },
                    s.fraction,
                ));
            }
        }
        Ok(())
    }

    /// Whether the joint motion from `a` (at `ta`) to `b` (at `tb`) is continuous: each joint's
    /// step must match the integral of its speed (the trapezoid rule with its end correction,
    /// `h (qd_a + qd_b)/2 - h^2 (qdd_b - qdd_a)/12`, exact to `O(h^5)`), or, bisected, do so on
    /// both halves; a step that stays as the interval shrinks is a jump to another branch.
    fn continuous(
        &self,
        data: &mut Data,
        ta: f64,
        a: &Sample,
        tb: f64,
        b: &Sample,
        depth: usize,
    ) -> std::result::Result<(), (Failure, f64)> {
        let h = tb - ta;
        let mut ok = true;
        let mut worst = (0, 0.0);
        for i in 0..6 {
            let step = b.q[i] - a.q[i];
            let predicted = 0.5 * h * (a.qd[i] + b.qd[i]) - h * h / 12.0 * (b.qdd[i] - a.qdd[i]);
            if (step - predicted).abs() > JUMP_TOLERANCE + 1e-3 * step.abs() {
                ok = false;
                if step.abs() > worst.1 {
                    worst = (i, step.abs());
                }
            }
        }
        if ok {
            return Ok(());
        }
        if depth >= 48 || h < 1e-10 {
            // what is left is either rounding or a step that did not shrink with the interval
            return if worst.1 > 1e3 * JUMP_TOLERANCE {
                Err((
                    Failure::Jump {
                        joint: worst.0,
                        step: worst.1,
                    },
                    b.fraction,
                ))
            } else {
                Ok(())
            };
        }
        let tm = 0.5 * (ta + tb);
        let m = self
            .sample(data, tm, &a.q, SINGULAR_VALUE_TOLERANCE)
            .map_err(|f| (f, self.motion.state(tm).fraction))?;
        let sigma = m.sigma;
        if sigma < SINGULAR_VALUE_TOLERANCE {
            return Err((Failure::Singular(sigma), m.fraction));
        }
        self.continuous(data, ta, a, tm, &m, depth + 1)?;
        self.continuous(data, tm, &m, tb, b, depth + 1)
    }

    /// The sample of largest `f(., joint)` in `[lo, hi]` by golden-section search.
    fn refine(
        &self,
        data: &mut Data,
        lo: f64,
        hi: f64,
        joint: usize,
        f: Quantity,
    ) -> Result<Sample> {
        let g = 0.5 * (5.0_f64.sqrt() - 1.0);
        let (mut a, mut b) = (lo, hi);
        let mut eval = |tau: f64, this: &Self| -> Result<Sample> {
            let r = *this.reference(tau);
            this.sample_fast(data, tau, &r)
                .map_err(|e| this.fail(e, this.motion.state(tau).fraction))
        };
        let mut x1 = b - g * (b - a);
        let mut x2 = a + g * (b - a);
        let mut s1 = eval(x1, self)?;
        let mut s2 = eval(x2, self)?;
        for _ in 0..REFINE_ITERATIONS {
            if f(&s1, joint) >= f(&s2, joint) {
                b = x2;
                x2 = x1;
                s2 = s1;
                x1 = b - g * (b - a);
                s1 = eval(x1, self)?;
            } else {
                a = x1;
                x1 = x2;
                s1 = s2;
                x2 = a + g * (b - a);
                s2 = eval(x2, self)?;
            }
        }
        Ok(if f(&s1, joint) >= f(&s2, joint) {
            s1
        } else {
            s2
        })
    }
}

impl Segment for CartesianMove {
    fn dof(&self) -> usize {
        6
    }
    fn duration(&self) -> f64 {
        self.base_duration * self.slowdown
    }
    fn kind(&self) -> &'static str {
        self.kind
    }
    fn eval(&self, t: f64, ws: &mut Workspace, out: &mut JointState) -> Result<()> {
        check_state(out, 6)?;
        if t.is_nan() {
            return Err(Error::invalid("t", t, "must be a number [s]"));
        }
        let k = self.slowdown;
        let tau = (t / k).clamp(0.0, self.base_duration);
        let reference = *self.reference(tau);
        let s = self
            .sample_fast(&mut ws.data, tau, &reference)
            .map_err(|f| self.fail(f, self.motion.state(tau).fraction))?;
        for i in 0..6 {
            out.q[i] = s.q[i];
            out.qd[i] = s.qd[i] / k;
            out.qdd[i] = s.qdd[i] / (k * k);
            out.jerk[i] = 0.0;
        }
        out.has_jerk = false;
        Ok(())
    }
    fn breaks(&self) -> Vec<f64> {
        self.breaks.iter().map(|b| b * self.slowdown).collect()
    }
    /// The TCP accelerates until the later of the position's and the orientation's laws ends
    /// its acceleration, and decelerates from the earlier start of their decelerations.
    fn ramps(&self) -> (f64, f64) {
        let (a, d) = self.motion.ramps();
        (a * self.slowdown, d * self.slowdown)
    }
}

/// A quantity of joint `i` at a sample, whose maxima are refined.
type Quantity = fn(&Sample, usize) -> f64;

/// One evaluated point of a move, on the unslowed clock.
#[derive(Debug, Clone, Copy)]
struct Sample {
    fraction: f64,
    q: [f64; 6],
    qd: [f64; 6],
    qdd: [f64; 6],
    /// Smallest singular value of the Jacobian, or a lower bound of it (see `sample`).
    sigma: f64,
}

/// Why a point of a move cannot be evaluated (made into an [`Error::Move`] with the fraction).
#[derive(Debug, Clone)]
enum Failure {
    Unreachable(String),
    Singular(f64),
    ConfigChange {
        from: Configuration,
        to: String,
    },
    Jump {
        joint: usize,
        step: f64,
    },
    Limit {
        joint: usize,
        name: String,
        value: f64,
        lower: f64,
        upper: f64,
    },
}

type Fail<T> = std::result::Result<T, Failure>;

fn validate(
    model: &Model,
    start: &[f64],
    via: Option<&Vector3<f64>>,
    target: &Transform,
    options: &CartesianOptions,
) -> Result<()> {
    if model.dof() != 6 {
        return Err(Error::invalid(
            "model",
            format!("{:?} with {} joints", model.name(), model.dof()),
            "Cartesian moves need an arm of 6 joints (a unique inverse kinematics)",
        ));
    }
    if model
        .joints()
        .iter()
        .any(|j| j.kind != JointKind::Revolute && j.kind != JointKind::Prismatic)
    {
        return Err(Error::invalid(
            "model",
            model.name(),
            "joints must be revolute or prismatic",
        ));
    }
    model.check_limits(start).map_err(|e| match e {
        soave_robot::Error::JointLimit {
            joint,
            value,
            lower,
            upper,
            ..
        } => Error::invalid(
            format!("start[{joint}]"),
            value,
            format!("must be within the joint limits [{lower}, {upper}]"),
        ),
        e => Error::from(e),
    })?;
    let t = target.translation.vector;
    for (i, v) in t.iter().enumerate() {
        if !v.is_finite() {
            return Err(Error::invalid(
                format!("target position[{i}]"),
                v,
                "must be finite [m]",
            ));
        }
    }
    for (i, v) in target.rotation.matrix().iter().enumerate() {
        if !v.is_finite() {
            return Err(Error::invalid(
                format!("target rotation[{}][{}]", i % 3, i / 3),
                v,
                "must be finite",
            ));
        }
    }
    if let Some(v) = via {
        for (i, c) in v.iter().enumerate() {
            if !c.is_finite() {
                return Err(Error::invalid(format!("via[{i}]"), c, "must be finite [m]"));
            }
        }
    }
    if !(options.period.is_finite() && options.period > 0.0) {
        return Err(Error::invalid(
            "period",
            options.period,
            "must be finite and > 0 [s]",
        ));
    }
    let l = options.limits;
    for (name, v) in [
        ("max_linear_velocity", l.max_linear_velocity),
        ("max_linear_acceleration", l.max_linear_acceleration),
        ("max_angular_velocity", l.max_angular_velocity),
        ("max_angular_acceleration", l.max_angular_acceleration),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::invalid(name, v, "must be finite and > 0"));
        }
    }
    Ok(())
}

/// The timed pose of a move, on its own (unslowed) clock.
// One per move, built once and never moved on a hot path: the size difference does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
enum Motion {
    /// Start and target coincide: duration 0.
    Rest { pose: Transform },
    /// The TCP stays; the frame turns about a fixed axis.
    Rotation {
        position: Vector3<f64>,
        orientation: TimedOrientation<AxisAnglePath>,
    },
    /// Path and axis-angle orientation, each at minimum time, the faster slowed to the other.
    Pose(PoseTrajectory<AnyPath, AxisAnglePath>),
    /// Orientation fixed to the path (RS_TRAJ).
    PathRelative(Box<PathRelative>),
    /// Linear moves through several targets with rounded corners (FLY_CART).
    Chain(Box<Chain>),
}

#[derive(Debug, Clone)]
struct PathRelative {
    path: TimedPath<AnyPath>,
    start: Matrix3<f64>,
    end: Matrix3<f64>,
    /// Axis the tangent turns about (the arc's axis; any on a segment, where kappa = 0).
    turn_axis: Unit<Vector3<f64>>,
    kappa: f64,
    /// Residual rotation axis in the start frame, and its angle over the path.
    residual_axis: Unit<Vector3<f64>>,
    residual_rate: f64,
    length: f64,
}

impl Motion {
    fn build(
        start: &Transform,
        via: Option<&Vector3<f64>>,
        target: &Transform,
        o: &CartesianOptions,
    ) -> soave_geom::Result<Self> {
        let (p0, p1) = (start.translation.vector, target.translation.vector);
        let (r0, r1) = (*start.rotation.matrix(), *target.rotation.matrix());
        let scale = 1.0_f64.max(p0.norm()).max(p1.norm());
        let path: Option<AnyPath> = match via {
            Some(v) => Some(ArcPath::through(p0, *v, p1)?.into()),
            None if (p1 - p0).norm() <= LENGTH_TOLERANCE * scale => None,
            None => Some(LinePath::new(p0, p1)?.into()),
        };
        let l = o.limits;
        let Some(path) = path else {
            let ori = AxisAnglePath::from_frames(&r0, &r1)?;
            if ori.angle() == 0.0 {
                return Ok(Motion::Rest { pose: *target });
            }
            let orientation = TimedOrientation::min_time(
                ori,
                o.law,
                l.max_angular_velocity,
                l.max_angular_acceleration,
            )?;
            return Ok(Motion::Rotation {
                position: p1,
                orientation,
            });
        };
        match o.orientation {
            OrientationMode::AxisAngle => {
                let ori = AxisAnglePath::from_frames(&r0, &r1)?;
                Ok(Motion::Pose(PoseTrajectory::min_time(path, ori, l, o.law)?))
            }
            OrientationMode::PathRelative => {
                let (axis, kappa) = match &path {
                    AnyPath::Arc(a) => (a.axis(), 1.0 / a.radius()),
                    _ => (Vector3::z(), 0.0),
                };
                let turn_axis = Unit::new_normalize(axis);
                let length = path.length();
                let turned =
                    Rotation3::from_axis_angle(&turn_axis, kappa * length).into_inner() * r0;
                let (raxis, rangle) =
                    axis_angle(&Rotation3::from_matrix_unchecked(turned.transpose() * r1));
                let rate = rangle / length;
                // |w| <= sdot g, |wdot| <= sddot g + sdot^2 kappa rate
                let g = kappa + rate;
                let mut v = l.max_linear_velocity;
                let mut a = l.max_linear_acceleration;
                if g > 0.0 {
                    v = v.min(l.max_angular_velocity / g);
                    // TimedPath plans sddot with a/√2 on a curve, a on a segment
                    let tangential = l.max_angular_acceleration / (2.0 * g);
                    a = a.min(if kappa > 0.0 {
                        tangential * SQRT_2
                    } else {
                        tangential
                    });
                    if kappa * rate > 0.0 {
                        v = v.min((l.max_angular_acceleration / (2.0 * kappa * rate)).sqrt());
                    } else {
                        // no quadratic term: the whole budget may go to sddot
                        let full = l.max_angular_acceleration / g;
                        a = l.max_linear_acceleration.min(if kappa > 0.0 {
                            full * SQRT_2
                        } else {
                            full
                        });
                    }
                }
                let timed = TimedPath::min_time(path, o.law, v, a)?;
                Ok(Motion::PathRelative(Box::new(PathRelative {
                    path: timed,
                    start: r0,
                    end: r1,
                    turn_axis,
                    kappa,
                    residual_axis: Unit::new_normalize(raxis),
                    residual_rate: rate,
                    length,
                })))
            }
        }
    }

    fn duration(&self) -> f64 {
        match self {
            Motion::Rest { .. } => 0.0,
            Motion::Rotation { orientation, .. } => orientation.duration(),
            Motion::Pose(p) => p.duration(),
            Motion::PathRelative(p) => p.path.duration(),
            Motion::Chain(c) => c.path.duration(),
        }
    }

    /// Acceleration and deceleration durations: over the laws that move, the longest of each
    /// (up to a law's first interior break, from its last; half its duration for a law of one
    /// piece).
    fn ramps(&self) -> (f64, f64) {
        let laws: [Option<&soave_geom::ParameterLaw>; 2] = match self {
            Motion::Rest { .. } => [None, None],
            Motion::Rotation { orientation, .. } => [Some(orientation.law()), None],
            Motion::Pose(p) => [Some(p.position().law()), Some(p.orientation().law())],
            Motion::PathRelative(p) => [Some(p.path.law()), None],
            Motion::Chain(c) => [Some(c.path.law()), None],
        };
        let (mut acc, mut dec) = (0.0_f64, 0.0_f64);
        for law in laws.into_iter().flatten() {
            if law.plan().is_none() {
                continue;
            }
            let t = law.duration();
            let mut b = vec![0.0];
            law_breaks(law, &mut b);
            b.push(t);
            b.retain(|x| *x > 1e-12 * t.max(1.0) && *x < t * (1.0 - 1e-12));
            let (a, d) = match (b.first(), b.last()) {
                (Some(&f), Some(&l)) => (f, t - l),
                _ => (0.5 * t, 0.5 * t),
            };
            acc = acc.max(a);
            dec = dec.max(d);
        }
        let t = self.duration();
        (acc.min(t), dec.min(t))
    }

    /// Breaks of the timing laws, from 0 to the duration.
    fn breaks(&self) -> Vec<f64> {
        let t = self.duration();
        let mut out = vec![0.0];
        match self {
            Motion::Rest { .. } => {}
            Motion::Rotation { orientation, .. } => law_breaks(orientation.law(), &mut out),
            Motion::Pose(p) => {
                law_breaks(p.position().law(), &mut out);
                law_breaks(p.orientation().law(), &mut out);
            }
            Motion::PathRelative(p) => law_breaks(p.path.law(), &mut out),
            Motion::Chain(c) => law_breaks(c.path.law(), &mut out),
        }
        out.push(t);
        out.retain(|b| (0.0..=t).contains(b));
        out.sort_by(f64::total_cmp);
        out.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * t.max(1.0));
        out
    }

    /// d(fraction)/d(tau) on the move's own clock (see [`CartesianMove::fraction_rate`]).
    fn fraction_rate(&self, tau: f64) -> f64 {
        match self {
            Motion::Rest { .. } => 0.0,
            Motion::Rotation { orientation, .. } => {
                orientation.law().eval(tau).velocity / orientation.path().angle()
            }
            Motion::Pose(p) => p.eval(tau).velocity.norm() / p.position().path().length(),
            Motion::PathRelative(p) => p.path.eval(tau).s.velocity / p.length,
            Motion::Chain(c) => c.path.eval(tau).s.velocity / c.length,
        }
    }

    #[inline]
    fn state(&self, tau: f64) -> TcpState {
        match self {
            Motion::Rest { pose } => TcpState {
                fraction: 0.0,
                position: pose.translation.vector,
                velocity: Vector3::zeros(),
                acceleration: Vector3::zeros(),
                rotation: *pose.rotation.matrix(),
                angular_velocity: Vector3::zeros(),
                angular_acceleration: Vector3::zeros(),
            },
            Motion::Rotation {
                position,
                orientation,
            } => {
                let o = orientation.eval(tau);
                let u = orientation.law().eval(tau).position;
                TcpState {
                    fraction: u / orientation.path().angle(),
                    position: *position,
                    velocity: Vector3::zeros(),
                    acceleration: Vector3::zeros(),
                    rotation: o.rotation.into_inner(),
                    angular_velocity: o.angular_velocity,
                    angular_acceleration: o.angular_acceleration,
                }
            }
            Motion::Pose(p) => {
                let st = p.eval(tau);
                TcpState {
                    fraction: st.s / p.position().path().length(),
                    position: st.position,
                    velocity: st.velocity,
                    acceleration: st.acceleration,
                    rotation: st.rotation.into_inner(),
                    angular_velocity: st.angular_velocity,
                    angular_acceleration: st.angular_acceleration,
                }
            }
            Motion::PathRelative(p) => p.state(tau),
            Motion::Chain(c) => c.state(tau),
        }
    }
}

impl PathRelative {
    #[inline]
    fn state(&self, tau: f64) -> TcpState {
        let st = self.path.eval(tau);
        let (s, sd, sdd) = (st.s.position, st.s.velocity, st.s.acceleration);
        let a = self.turn_axis.into_inner();
        let turn = Rotation3::from_axis_angle(&self.turn_axis, self.kappa * s).into_inner();
        let rotation = if s >= self.length {
            self.end
        } else {
            turn * self.start
                * Rotation3::from_axis_angle(&self.residual_axis, self.residual_rate * s)
                    .into_inner()
        };
        let c = turn * (self.start * self.residual_axis.into_inner());
        let wa = a * self.kappa;
        let wc = c * self.residual_rate;
        TcpState {
            fraction: s / self.length,
            position: st.position,
            velocity: st.velocity,
            acceleration: st.acceleration,
            rotation,
            angular_velocity: (wa + wc) * sd,
            angular_acceleration: (wa + wc) * sdd + (wa * sd).cross(&wc) * sd,
        }
    }
}

/// Linear moves through `targets`, each corner rounded by the arc tangent to both segments that
/// leaves and rejoins them at its zone `e` from the corner, timed as one path by arc length (so
/// the TCP keeps its speed through the corners). Orientation: segment `k` turns from `R_k` to
/// `R_(k+1)` about the fixed axis, `R = R_k Exp(mu_k w_k)` with `mu_k` its share of the
/// segment's length; in the arc at corner `k + 1` both `mu_k` (to 1) and `mu_(k+1)` (from 0)
/// move on cubic Hermite curves whose slopes match the straight parts, so that `R = R_k
/// Exp(mu_k w_k) Exp(mu_(k+1) w_(k+1))` and the angular velocity are continuous.
#[derive(Debug, Clone)]
struct Chain {
    path: TimedPath<AnyPath>,
    /// The start's and the targets' rotations (n + 1).
    rot: Vec<Matrix3<f64>>,
    /// Segment k's rotation vector `theta_k a_k` in the frame `rot[k]` (n).
    spin: Vec<Vector3<f64>>,
    /// Segment lengths (n).
    len: Vec<f64>,
    /// Zones at the corners, `zone[k]` at target k (`zone[0] = zone[n] = 0`).
    zone: Vec<f64>,
    /// Arc length where segment k's straight part starts and ends (n).
    straight: Vec<(f64, f64)>,
    length: f64,
}

/// Cubic Hermite on [0, 1] from `p0` (slope `m0`) to `p1` (slope `m1`): value, first and
/// second derivative at `x`.
fn hermite(p0: f64, m0: f64, p1: f64, m1: f64, x: f64) -> [f64; 3] {
    let (x2, x3) = (x * x, x * x * x);
    [
        p0 * (2.0 * x3 - 3.0 * x2 + 1.0)
            + m0 * (x3 - 2.0 * x2 + x)
            + p1 * (-2.0 * x3 + 3.0 * x2)
            + m1 * (x3 - x2),
        p0 * (6.0 * x2 - 6.0 * x)
            + m0 * (3.0 * x2 - 4.0 * x + 1.0)
            + p1 * (-6.0 * x2 + 6.0 * x)
            + m1 * (3.0 * x2 - 2.0 * x),
        p0 * (12.0 * x - 6.0)
            + m0 * (6.0 * x - 4.0)
            + p1 * (-12.0 * x + 6.0)
            + m1 * (6.0 * x - 2.0),
    ]
}

/// Largest |first| and |second| derivative of a Hermite cubic on [0, 1] (the first is a
/// parabola: its ends or its vertex; the second is linear: its ends).
fn hermite_bounds(p0: f64, m0: f64, p1: f64, m1: f64) -> (f64, f64) {
    let at = |x: f64| hermite(p0, m0, p1, m1, x);
    let (a0, a1) = (at(0.0), at(1.0));
    let mut d1 = a0[1].abs().max(a1[1].abs());
    // h'' = 0 at the vertex of h'
    let slope = a1[2] - a0[2];
    if slope != 0.0 {
        let x = -a0[2] / slope;
        if (0.0..=1.0).contains(&x) {
            d1 = d1.max(at(x)[1].abs());
        }
    }
    (d1, a0[2].abs().max(a1[2].abs()))
}

impl Chain {
    fn build(
        start: &Transform,
        targets: &[Transform],
        zones: &[f64],
        o: &CartesianOptions,
    ) -> soave_geom::Result<Self> {
        let n = targets.len();
        let mut pts = vec![start.translation.vector];
        pts.extend(targets.iter().map(|t| t.translation.vector));
        let mut rot = vec![*start.rotation.matrix()];
        rot.extend(targets.iter().map(|t| *t.rotation.matrix()));
        let len: Vec<f64> = (0..n).map(|k| (pts[k + 1] - pts[k]).norm()).collect();
        let spin: Vec<Vector3<f64>> = (0..n)
            .map(|k| {
                Rotation3::from_matrix_unchecked(rot[k].transpose() * rot[k + 1]).scaled_axis()
            })
            .collect();
        // the arcs, each from the three points around its corner; zones no longer than half of
        // either neighbouring segment
        let mut zone = vec![0.0; n + 1];
        let mut arcs: Vec<Option<ArcPath>> = vec![None; n + 1];
        for k in 1..n {
            let e = zones[k - 1].min(0.5 * len[k - 1]).min(0.5 * len[k]);
            let c = soave_geom::Composite::rounded(
                &[pts[k - 1], pts[k], pts[k + 1]],
                soave_geom::Rounding::Zone(e),
            )?;
            for p in c.pieces() {
                if let soave_geom::Piece::Arc(a) = p {
                    arcs[k] = Some(*a);
                    zone[k] = e;
                }
            }
        }
        let mut pieces = Vec::new();
        let mut straight = Vec::with_capacity(n);
        let mut s = 0.0;
        for k in 0..n {
            let u = (pts[k + 1] - pts[k]) / len[k];
            let (a, b) = (pts[k] + u * zone[k], pts[k + 1] - u * zone[k + 1]);
            let l = len[k] - zone[k] - zone[k + 1];
            if l > LENGTH_TOLERANCE * len[k].max(1.0) {
                pieces.push(soave_geom::Piece::Segment(LinePath::new(a, b)?));
            }
            straight.push((s, s + l.max(0.0)));
            s += l.max(0.0);
            if let Some(arc) = arcs[k + 1] {
                s += arc.length();
                pieces.push(soave_geom::Piece::Arc(arc));
            }
        }
        let composite = soave_geom::Composite::new(pieces)?;
        let length = composite.length();
        let mut chain = Chain {
            path: TimedPath::min_time(AnyPath::Composite(composite.clone()), o.law, 1.0, 1.0)?,
            rot,
            spin,
            len,
            zone,
            straight,
            length,
        };
        // The rotational limits through bounds of |dR/ds| (rho) and |d2R/ds2| (rho2):
        // |w| <= sdot rho, |wdot| <= sddot rho + sdot^2 rho2.
        let (mut rho, mut rho2) = (0.0_f64, 0.0_f64);
        for k in 0..n {
            rho = rho.max(chain.spin[k].norm() / chain.len[k]);
            if k + 1 < n {
                let lf = chain.straight[k + 1].0 - chain.straight[k].1;
                if lf > 0.0 {
                    let (ha, hb) = chain.fillet_curves(k, lf);
                    let (ta, tb) = (chain.spin[k].norm(), chain.spin[k + 1].norm());
                    let (a1, a2) = hermite_bounds(ha[0], ha[1], ha[2], ha[3]);
                    let (b1, b2) = hermite_bounds(hb[0], hb[1], hb[2], hb[3]);
                    rho = rho.max((a1 * ta + b1 * tb) / lf);
                    rho2 = rho2.max((a2 * ta + b2 * tb + a1 * b1 * ta * tb) / (lf * lf));
                }
            }
        }
        let l = o.limits;
        let mut v = l.max_linear_velocity;
        let mut a = l.max_linear_acceleration;
        if rho > 0.0 {
            v = v.min(l.max_angular_velocity / rho);
            a = a.min(0.5 * l.max_angular_acceleration / rho);
        }
        if rho2 > 0.0 {
            v = v.min((0.5 * l.max_angular_acceleration / rho2).sqrt());
        }
        chain.path = TimedPath::min_time(AnyPath::Composite(composite), o.law, v, a)?;
        Ok(chain)
    }

    /// The Hermite data `[p0, m0, p1, m1]` (slopes per unit of the arc's fraction) of `mu_k`
    /// and `mu_(k+1)` in the arc after segment k, of length `lf`.
    fn fillet_curves(&self, k: usize, lf: f64) -> ([f64; 4], [f64; 4]) {
        let (la, lb) = (self.len[k], self.len[k + 1]);
        let e = self.zone[k + 1];
        (
            [(la - e) / la, lf / la, 1.0, 0.0],
            [0.0, 0.0, e / lb, lf / lb],
        )
    }

    /// Arc length of the middle of the arc at each corner, with the arc's ends (all three the
    /// corner itself where it is straight).
    fn corners(&self) -> Vec<(f64, f64, f64)> {
        (0..self.len.len().saturating_sub(1))
            .map(|k| {
                let (a, b) = (self.straight[k].1, self.straight[k + 1].0);
                (a, 0.5 * (a + b), b)
            })
            .collect()
    }

    #[inline]
    fn state(&self, tau: f64) -> TcpState {
        let st = self.path.eval(tau);
        let (s, sd, sdd) = (st.s.position, st.s.velocity, st.s.acceleration);
        let n = self.len.len();
        // the segment whose straight part, or the arc after it, holds s
        let mut k = 0;
        while k + 1 < n && s >= self.straight[k + 1].0 {
            k += 1;
        }
        let (rotation, w, wd) = if s <= self.straight[k].1 || k + 1 == n {
            let mu = ((self.zone[k] + s - self.straight[k].0) / self.len[k]).clamp(0.0, 1.0);
            let ws = self.rot[k] * self.spin[k] / self.len[k];
            let r = if k + 1 == n && s >= self.length {
                self.rot[n]
            } else {
                self.rot[k] * Rotation3::new(self.spin[k] * mu).into_inner()
            };
            (r, ws * sd, ws * sdd)
        } else {
            let (a, b) = (self.straight[k].1, self.straight[k + 1].0);
            let lf = b - a;
            let x = ((s - a) / lf).clamp(0.0, 1.0);
            let (ha, hb) = self.fillet_curves(k, lf);
            let ma = hermite(ha[0], ha[1], ha[2], ha[3], x);
            let mb = hermite(hb[0], hb[1], hb[2], hb[3], x);
            let ra = self.rot[k] * Rotation3::new(self.spin[k] * ma[0]).into_inner();
            let r = ra * Rotation3::new(self.spin[k + 1] * mb[0]).into_inner();
            let wa = self.rot[k] * self.spin[k];
            let wb = ra * self.spin[k + 1];
            // d/dt of mu: mu' sdot / lf; second: mu'' sdot^2 / lf^2 + mu' sddot / lf
            let (da, db) = (ma[1] * sd / lf, mb[1] * sd / lf);
            let dda = ma[2] * sd * sd / (lf * lf) + ma[1] * sdd / lf;
            let ddb = mb[2] * sd * sd / (lf * lf) + mb[1] * sdd / lf;
            let w = wa * da + wb * db;
            let wd = wa * dda + wb * ddb + (wa * da).cross(&wb) * db;
            (r, w, wd)
        };
        TcpState {
            fraction: s / self.length,
            position: st.position,
            velocity: st.velocity,
            acceleration: st.acceleration,
            rotation,
            angular_velocity: w,
            angular_acceleration: wd,
        }
    }
}

/// Appends the breaks of a law's plan, on the law's clock.
fn law_breaks(law: &soave_geom::ParameterLaw, out: &mut Vec<f64>) {
    if let Some(soave_traj::Plan::Piecewise(pp)) = law.plan() {
        let start = pp.breaks()[0];
        let k = law.dilation();
        out.extend(pp.breaks().iter().map(|b| (b - start) / k));
    }
}

/// The closed form on the start configuration's flags, each joint the whole-turn variant
/// nearest to `reference`.
fn closed_form(
    free: &Model,
    config: &Configuration,
    pose: &Transform,
    reference: &[f64; 6],
) -> Fail<[f64; 6]> {
    let sols = ik_all(free, pose).map_err(|e| Failure::Unreachable(e.to_string()))?;
    let Some(s) = sols.as_slice().iter().find(|s| s.config.same_flags(config)) else {
        let mut best: Option<(f64, Configuration)> = None;
        for s in sols.as_slice() {
            let d: f64 =
                s.q.iter()
                    .zip(reference)
                    .map(|(a, b)| {
                        let x = soave_robot::wrap_angle(a - b);
                        x * x
                    })
                    .sum();
            if !matches!(best, Some((bd, _)) if d >= bd) {
                best = Some((d, s.config));
            }
        }
        return Err(Failure::ConfigChange {
            from: *config,
            to: best.map_or_else(
                || "none".to_string(),
                |(_, c)| {
                    let mut c = c;
                    c.turns = [0; 6];
                    c.to_string()
                },
            ),
        });
    };
    let mut q = s.q;
    for i in 0..6 {
        q[i] += TAU * ((reference[i] - q[i]) / TAU).round();
    }
    Ok(q)
}

/// Newton's method on the world pose error from `reference`.
fn newton(
    model: &Model,
    data: &mut Data,
    pose: &Transform,
    reference: &[f64; 6],
) -> Fail<[f64; 6]> {
    let mut q = *reference;
    let scale = 1.0_f64.max(pose.translation.vector.norm());
    let mut last = f64::INFINITY;
    for _ in 0..NEWTON_ITERATIONS {
        let now =
            forward_kinematics(model, data, &q).map_err(|e| Failure::Unreachable(e.to_string()))?;
        let dp = pose.translation.vector - now.translation.vector;
        let dr = rotation_log(&(pose.rotation * now.rotation.inverse()));
        let err = dp.norm() / scale + dr.norm();
        if err <= NEWTON_TOLERANCE {
            return Ok(q);
        }
        if err >= last && err < 1e-11 {
            // rounding floor reached
            return Ok(q);
        }
        last = err;
        let jac = jacobian6(model, data);
        let e = Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z);
        let dq = jac.lu().solve(&e).ok_or(Failure::Singular(0.0))?;
        for i in 0..6 {
            q[i] += dq[i];
        }
    }
    Err(Failure::Unreachable(format!(
        "Newton's method left a pose error of {last:.3e} after {NEWTON_ITERATIONS} iterations"
    )))
}

/// The 6 x 6 geometric Jacobian at the TCP from the poses in `data` (world axes, rows v, w), on
/// the stack for Newton's method.
fn jacobian6(model: &Model, data: &Data) -> Matrix6<f64> {
    let pt = data.tool_pose.translation.vector;
    let mut out = Matrix6::zeros();
    for (i, j) in model.joints().iter().enumerate().take(6) {
        let b = &data.body_poses[i];
        let z = b.rotation * j.axis;
        let (v, w) = match j.kind {
            JointKind::Revolute => (z.cross(&(pt - b.translation.vector)), z),
            JointKind::Prismatic => (z, Vector3::zeros()),
        };
        out.fixed_view_mut::<3, 1>(0, i).copy_from(&v);
        out.fixed_view_mut::<3, 1>(3, i).copy_from(&w);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_newton_jacobian_is_the_robot_crate_one() {
        let m = soave_robot::puma560().unwrap();
        let mut d = m.data();
        let q = [0.3, -0.5, 0.8, 0.4, -0.7, 0.2];
        let j = soave_robot::jacobian(&m, &mut d, &q).unwrap();
        forward_kinematics(&m, &mut d, &q).unwrap();
        assert!((jacobian6(&m, &d) - j).norm() < 1e-15);
    }

    #[test]
    fn the_cheap_bound_brackets_the_smallest_singular_value() {
        // 1/|J^-1|_F <= sigma_min <= sqrt(6)/|J^-1|_F, near and far from singularities
        let m = soave_robot::ur5e().unwrap();
        let mut d = m.data();
        let mut x = 0.1_f64;
        for k in 0..200 {
            let mut q = [0.0; 6];
            for v in &mut q {
                x = (x * 7.31 + 0.17).fract();
                *v = 6.0 * x - 3.0;
            }
            q[4] = 1e-4 * f64::from(k); // the wrist approaches its singularity
            forward_kinematics(&m, &mut d, &q).unwrap();
            let j = jacobian6(&m, &d);
            let sigma = j.singular_values().min();
            let Some(inv) = j.try_inverse() else { continue };
            if sigma < 1e-12 {
                continue; // numerically singular: both are rounding noise
            }
            let bound = 1.0 / inv.norm();
            assert!(
                bound <= sigma * (1.0 + 1e-9) && sigma <= bound * 6f64.sqrt() * (1.0 + 1e-9),
                "{bound} {sigma}"
            );
        }
    }
}
