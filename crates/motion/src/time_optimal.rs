//! A time-optimal timing as a motion segment: a joint path followed with the fastest `s(t)`
//! that soave-topp finds under the arm's velocity, acceleration and torque limits (and a
//! tool-speed limit where one is given).
//!
//! ```
//! use soave_motion::{End, Program, TimeOptimal};
//! let robot = soave_robot::builtin("ur5e")?;
//! let q0 = [0.0, -1.2, 1.0, -1.4, 1.2, 0.0];
//! let q1 = [0.6, -0.9, 0.7, -1.2, 1.0, 0.3];
//! let q2 = [1.0, -1.3, 1.2, -1.5, 1.3, 0.6];
//! let seg = TimeOptimal::through(&robot, &[&q0, &q1, &q2], None, &Default::default())?;
//! let mut p = Program::new(&robot, &q0)?;
//! p.push(Box::new(seg), End::Fine)?;
//! let motion = p.plan()?;
//! assert!(motion.duration() > 0.0);
//! # Ok::<(), soave_motion::Error>(())
//! ```

use crate::cartesian::{CartesianMove, CartesianOptions};
use crate::chain::ChainReport;
use crate::error::{Error, Result};
use crate::segment::{check_state, JointState, Segment, Workspace};
use soave_robot::nalgebra::Vector3;
use soave_robot::{forward_kinematics, pose_error, Model, Transform};
use soave_topp::{parameterize, JointPath, Limits, Options, Parameterization, TcpSpeed, Torque};
use soave_traj::interp::{cubic_spline_multi, hermite, SplineEnds};
use std::sync::Arc;

/// Knot intervals a Cartesian move's fit starts from (the breaks of its timing laws added).
const FIT_START_INTERVALS: usize = 16;

/// Points checked inside each knot interval of a Cartesian fit (evenly spaced on the move's
/// clock, so that the middle, where a cubic Hermite's error peaks, is among them).
const FIT_CHECKS: usize = 7;

/// Share of the tolerance that the sampled deviation of a Cartesian fit must stay within: a
/// Hermite cubic's error on an interval is close to `c x² (1 - x)²`, whose peak lies at most
/// 4 % above the largest of the 7 samples, so half the tolerance at the samples keeps the
/// whole interval well within it.
const FIT_ACCEPT: f64 = 0.5;

/// Where the joint rates at the two ends of a Cartesian move are taken, as a share of its
/// duration from the end: at rest both the joint rates and the path's speed vanish, and their
/// ratio (the rate per unit of path fraction) is taken just inside.
const FIT_EDGE: f64 = 1e-7;

/// A joint path and its time-optimal parameterization, as a [`Segment`] for
/// [`crate::Program::push`]. It starts and ends at rest, like every segment.
#[derive(Debug, Clone)]
pub struct TimeOptimal {
    plan: Parameterization,
    ramps: (f64, f64),
    fit: Option<PathFit>,
    chain: Option<Arc<ChainReport>>,
}

/// How a linear or circular move is made time-optimal ([`TimeOptimal::cartesian`],
/// [`TimeOptimal::linear`], [`TimeOptimal::circular`]).
#[derive(Debug, Clone, PartialEq)]
pub struct CartesianTopp {
    /// The joint limits (velocity, acceleration, torque); `None`: the move's model's own
    /// ([`model_limits`]).
    pub limits: Option<Limits>,
    /// The largest speed of the TCP [m/s]; `None`: none for [`TimeOptimal::cartesian`], the
    /// move's programmed linear speed for [`TimeOptimal::linear`] and
    /// [`TimeOptimal::circular`]. Replaces a tool-speed limit that `limits` holds.
    pub tcp_speed: Option<f64>,
    /// The largest distance [m] of the TCP on the fitted joint path from the move's own point
    /// at the same path fraction (default 1e-5).
    pub tolerance: f64,
    /// The largest angle [rad] between the tool's orientation on the fitted joint path and the
    /// move's own at the same path fraction (default 1e-5).
    pub angular_tolerance: f64,
    /// The most knots the fit may use (default 20 000): a move that needs more is refused.
    pub max_knots: usize,
    /// The options of [`soave_topp::parameterize`] (its grid; the speeds at the ends must be 0).
    pub options: Options,
}

impl Default for CartesianTopp {
    fn default() -> Self {
        Self {
            limits: None,
            tcp_speed: None,
            tolerance: 1e-5,
            angular_tolerance: 1e-5,
            max_knots: 20_000,
            options: Options::default(),
        }
    }
}

/// How closely the joint path fitted to a Cartesian move follows the move's TCP path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathFit {
    /// Knots of the cubic Hermite joint path (the IK solutions it passes through).
    pub knots: usize,
    /// Points where the fitted path's TCP was compared with the move's, by forward kinematics.
    pub checked: usize,
    /// The largest TCP position deviation found [m].
    pub position_deviation: f64,
    /// The largest orientation deviation found [rad].
    pub orientation_deviation: f64,
    /// The path fraction where the position deviation is largest.
    pub worst_fraction: f64,
    /// The tolerances the fit met [m], [rad].
    pub tolerance: f64,
    /// See `tolerance`.
    pub angular_tolerance: f64,
}

/// One knot of a Cartesian fit: the move's time, the path fraction, the IK joints and the
/// joint rates per unit of path fraction.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Knot {
    t: f64,
    pub(crate) sigma: f64,
    pub(crate) q: [f64; 6],
    pub(crate) m: [f64; 6],
}

/// A model's own limits: its velocity and acceleration limits ([`Model::kinematic_limits`])
/// and, where it gives effort limits, those as torque limits through its inverse dynamics,
/// friction included.
///
/// # Errors
/// As [`Model::kinematic_limits`].
pub fn model_limits(model: &Model) -> Result<Limits> {
    let (v, a) = model.kinematic_limits()?;
    let mut l = Limits::symmetric(&v, &a).map_err(topp_error)?;
    if model.effort_limits().iter().any(|e| e.is_finite()) {
        l = l.with_torque(Torque::from_model(model.clone(), true).map_err(topp_error)?);
    }
    Ok(l)
}

pub(crate) fn topp_error(e: soave_topp::Error) -> Error {
    match e {
        soave_topp::Error::InvalidParameter {
            name,
            value,
            allowed,
        } => Error::invalid(name, value, allowed),
        soave_topp::Error::InvalidInput { name, message } => {
            Error::invalid(name, "as given", message)
        }
        soave_topp::Error::Infeasible { message } => Error::invalid(
            "limits",
            "as given",
            format!("no time-optimal timing exists: {message}"),
        ),
    }
}

impl TimeOptimal {
    /// The time-optimal timing of `path` under `limits`.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for a start or end speed other than 0 (a segment starts and
    /// ends at rest), and for every error of [`soave_topp::parameterize`] (an infeasible
    /// problem names the limit and the place).
    pub fn new(path: &JointPath, limits: &Limits, options: &Options) -> Result<Self> {
        for (name, v) in [
            ("start_speed", options.start_speed),
            ("end_speed", options.end_speed),
        ] {
            if v != 0.0 {
                return Err(Error::invalid(
                    name,
                    v,
                    "0: a motion segment starts and ends at rest",
                ));
            }
        }
        let plan = parameterize(path, limits, options).map_err(topp_error)?;
        Ok(Self::from_plan(plan))
    }

    /// Through joint waypoints (a clamped cubic spline on a uniform path parameter, at rest at
    /// both ends) under `limits`, by default the model's own: its velocity and acceleration
    /// limits ([`Model::kinematic_limits`]) and its effort limits as torque limits through its
    /// inverse dynamics, friction included (where the model gives them).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for fewer than two waypoints or waypoints of another length
    /// than the model's joint count; as [`TimeOptimal::new`] and
    /// [`Model::kinematic_limits`].
    pub fn through(
        model: &Model,
        waypoints: &[&[f64]],
        limits: Option<Limits>,
        options: &Options,
    ) -> Result<Self> {
        let n = model.dof();
        if waypoints.len() < 2 {
            return Err(Error::invalid(
                "waypoints",
                waypoints.len(),
                "at least 2 joint vectors",
            ));
        }
        if let Some((k, w)) = waypoints.iter().enumerate().find(|(_, w)| w.len() != n) {
            return Err(Error::invalid(
                format!("waypoints[{k}]"),
                format!("a vector of {} entries", w.len()),
                format!("one entry per joint ({n})"),
            ));
        }
        let m = waypoints.len();
        let s: Vec<f64> = (0..m).map(|i| i as f64 / (m - 1) as f64).collect();
        let cols: Vec<Vec<f64>> = (0..n)
            .map(|j| waypoints.iter().map(|w| w[j]).collect())
            .collect();
        let refs: Vec<&[f64]> = cols.iter().map(Vec::as_slice).collect();
        let ends = SplineEnds::Clamped {
            start: 0.0,
            end: 0.0,
        };
        let joints = cubic_spline_multi(&s, &refs, &[ends])?;
        let path = JointPath::new(&joints).map_err(topp_error)?;
        let limits = match limits {
            Some(l) => l,
            None => model_limits(model)?,
        };
        Self::new(&path, &limits, options)
    }

    /// A linear move of the TCP (as [`CartesianMove::linear`] plans it: the same path, frames,
    /// tool, orientation interpolation and IK branch) timed by TOPP along its path, under
    /// `topp`'s limits and a TCP speed limit of `topp.tcp_speed`, by default the programmed
    /// linear speed `options.limits.max_linear_velocity`. See [`TimeOptimal::cartesian`].
    ///
    /// # Errors
    /// As [`CartesianMove::linear`] (an unreachable target, a singularity, a joint limit or a
    /// configuration change, naming the move and the fraction of the path) and
    /// [`TimeOptimal::cartesian`].
    pub fn linear(
        model: &Arc<Model>,
        index: usize,
        start: &[f64],
        target: &Transform,
        options: &CartesianOptions,
        topp: &CartesianTopp,
    ) -> Result<Self> {
        let mv = CartesianMove::linear(model, index, start, target, options)?;
        Self::cartesian(&mv, &with_speed(topp, options))
    }

    /// A circular move of the TCP through `via` [m, world] (as [`CartesianMove::circular`]
    /// plans it) timed by TOPP; as [`TimeOptimal::linear`].
    ///
    /// # Errors
    /// As [`CartesianMove::circular`] and [`TimeOptimal::cartesian`].
    pub fn circular(
        model: &Arc<Model>,
        index: usize,
        start: &[f64],
        via: &Vector3<f64>,
        target: &Transform,
        options: &CartesianOptions,
        topp: &CartesianTopp,
    ) -> Result<Self> {
        let mv = CartesianMove::circular(model, index, start, via, target, options)?;
        Self::cartesian(&mv, &with_speed(topp, options))
    }

    /// The time-optimal timing of a planned linear or circular move's path.
    ///
    /// The path is the move's own pose curve, parameterized by the fraction `σ` of its length
    /// (of its angle for a move in place). Its joints come from the move's own inverse
    /// kinematics (the branch and configuration it keeps) at knots `σ_k`, with the joint rates
    /// per unit of `σ` from the Jacobian (`dq/dσ = J⁻¹ (dx/dt) / (dσ/dt)`); a cubic Hermite
    /// curve per joint through them is the joint path that TOPP times, under `topp.limits`
    /// and the tool-speed limit `topp.tcp_speed`.
    ///
    /// The fitted path is not the exact pose curve: between the knots its TCP is compared with
    /// the move's own by forward kinematics at 7 points per interval, and every
    /// interval whose deviation passes half of `topp.tolerance` (position) or
    /// `topp.angular_tolerance` (orientation) is split, until none does ([`TimeOptimal::fit`]
    /// reports the knots and the deviations found).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for a tolerance that is not finite and > 0 or `max_knots` below
    /// 2; [`Error::Move`] naming the move for a move that does not move, a fit that would need
    /// more than `max_knots` knots (naming the deviation and the fraction of the path where it
    /// is largest), an IK failure between the move's checked points, and every error of
    /// [`TimeOptimal::new`] (an infeasible timing names the limit and the place: `s` there is
    /// the fraction of the path).
    pub fn cartesian(mv: &CartesianMove, topp: &CartesianTopp) -> Result<Self> {
        let index = mv.index();
        let kind = mv.kind();
        for (name, v) in [
            ("tolerance", topp.tolerance),
            ("angular_tolerance", topp.angular_tolerance),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(name, v, "must be finite and > 0"));
            }
        }
        if topp.max_knots < 2 {
            return Err(Error::invalid(
                "max_knots",
                topp.max_knots,
                "must be at least 2",
            ));
        }
        let d = mv.duration();
        if d <= 0.0 {
            return Err(Error::at_move(
                index,
                format!("the {kind} move does not move (its start and target coincide): it has no path to time"),
                None,
            ));
        }
        let model = Arc::clone(mv.model());
        let (knots, fit) = fit_path(mv, topp)?;
        let path = hermite_path(&knots)?;
        let mut limits = match &topp.limits {
            Some(l) => l.clone(),
            None => model_limits(&model)?,
        };
        if let Some(v) = topp.tcp_speed {
            limits = limits.with_tcp_speed(TcpSpeed::new((*model).clone(), v).map_err(topp_error)?);
        }
        let mut seg = Self::new(&path, &limits, &topp.options).map_err(|e| {
            Error::at_move(
                index,
                format!("the time-optimal timing of the {kind} move (s is the fraction of its path): {e}"),
                None,
            )
        })?;
        seg.fit = Some(fit);
        Ok(seg)
    }

    pub(crate) fn from_plan(plan: Parameterization) -> Self {
        // The ramps a blend may overlap: up to where the path first stops accelerating, and
        // from where it last starts braking.
        let (t, u) = (plan.times(), plan.path_acceleration());
        let d = plan.duration();
        let first = u.iter().position(|v| *v <= 0.0).map_or(d, |i| t[i]);
        let last = u.iter().rposition(|v| *v >= 0.0).map_or(0.0, |i| t[i + 1]);
        let ramps = (first.clamp(0.0, d), (d - last).clamp(0.0, d));
        Self {
            plan,
            ramps,
            fit: None,
            chain: None,
        }
    }

    /// This timing with the report of the blended chain it times ([`crate::ToppChain`]).
    pub(crate) fn with_chain(mut self, report: ChainReport) -> Self {
        self.chain = Some(Arc::new(report));
        self
    }

    /// For a blended chain of moves timed as one path ([`crate::ToppChain::build`]): where
    /// each move lies on the segment's clock, and how each corner was rounded.
    #[must_use]
    pub fn chain(&self) -> Option<&ChainReport> {
        self.chain.as_deref()
    }

    /// For a Cartesian move ([`TimeOptimal::cartesian`]): how closely the fitted joint path
    /// follows the move's TCP path.
    #[must_use]
    pub fn fit(&self) -> Option<&PathFit> {
        self.fit.as_ref()
    }

    /// The parameterization: the grid, `ṡ`, `s̈`, the certified peaks, the stops.
    #[must_use]
    pub fn parameterization(&self) -> &Parameterization {
        &self.plan
    }
}

impl Segment for TimeOptimal {
    fn dof(&self) -> usize {
        self.plan.path().dof()
    }

    fn duration(&self) -> f64 {
        self.plan.duration()
    }

    fn kind(&self) -> &'static str {
        "time-optimal"
    }

    fn eval(&self, t: f64, _ws: &mut Workspace, out: &mut JointState) -> Result<()> {
        check_state(out, self.dof())?;
        self.plan
            .eval_into(t, &mut out.q, &mut out.qd, &mut out.qdd);
        out.jerk.fill(0.0);
        out.has_jerk = false;
        Ok(())
    }

    fn breaks(&self) -> Vec<f64> {
        self.plan.times().to_vec()
    }

    fn ramps(&self) -> (f64, f64) {
        self.ramps
    }
}

/// `topp` with the programmed linear speed as its tool-speed limit where it gives none.
fn with_speed(topp: &CartesianTopp, options: &CartesianOptions) -> CartesianTopp {
    CartesianTopp {
        tcp_speed: topp.tcp_speed.or(Some(options.limits.max_linear_velocity)),
        ..topp.clone()
    }
}

/// The knot of a Cartesian fit at time `t` of the move's clock.
fn knot(mv: &CartesianMove, t: f64, ws: &mut Workspace, st: &mut JointState) -> Result<Knot> {
    let d = mv.duration();
    let sigma = mv.tcp(t).fraction;
    mv.eval(t, ws, st)?;
    let mut q = [0.0; 6];
    q.copy_from_slice(&st.q);
    // at rest both dq/dt and dσ/dt vanish: their ratio is taken just inside
    let te = t.clamp(FIT_EDGE * d, (1.0 - FIT_EDGE) * d);
    if te != t {
        mv.eval(te, ws, st)?;
    }
    let rate = mv.fraction_rate(te);
    if !(rate.is_finite() && rate > 0.0) {
        return Err(Error::at_move(
            mv.index(),
            format!(
                "the {} move's path does not advance at {te:.6} s (rate {rate:e}): its joint path cannot be fitted",
                mv.kind()
            ),
            Some(sigma),
        ));
    }
    let mut m = [0.0; 6];
    for (mi, qd) in m.iter_mut().zip(&st.qd) {
        *mi = qd / rate;
    }
    if !m.iter().all(|v| v.is_finite()) {
        return Err(Error::at_move(
            mv.index(),
            format!(
                "the joint rates of the {} move are not finite at fraction {sigma:.6}",
                mv.kind()
            ),
            Some(sigma),
        ));
    }
    Ok(Knot { t, sigma, q, m })
}

/// The cubic Hermite joint path through the knots, on the path fraction.
fn hermite_path(knots: &[Knot]) -> Result<JointPath> {
    let sigma: Vec<f64> = knots.iter().map(|k| k.sigma).collect();
    let joints = (0..6)
        .map(|j| {
            let q: Vec<f64> = knots.iter().map(|k| k.q[j]).collect();
            let m: Vec<f64> = knots.iter().map(|k| k.m[j]).collect();
            hermite(&sigma, &q, &m)
        })
        .collect::<std::result::Result<Vec<_>, _>>()?;
    JointPath::new(&joints).map_err(topp_error)
}

/// Fits the joint path of a Cartesian move: knots at the move's IK, refined until the TCP of
/// the fitted path stays within the tolerances of the move's own (see
/// [`TimeOptimal::cartesian`]).
pub(crate) fn fit_path(mv: &CartesianMove, topp: &CartesianTopp) -> Result<(Vec<Knot>, PathFit)> {
    let model = mv.model();
    let (index, kind) = (mv.index(), mv.kind());
    let d = mv.duration();
    let mut ws = Workspace::new(model);
    let mut st = JointState::zeros(6);
    let mut times: Vec<f64> = (0..=FIT_START_INTERVALS)
        .map(|k| d * k as f64 / FIT_START_INTERVALS as f64)
        .collect();
    times.extend(mv.breaks());
    times.retain(|t| (0.0..=d).contains(t));
    times.sort_by(f64::total_cmp);
    times.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * d);
    let mut knots: Vec<Knot> = Vec::with_capacity(times.len());
    for t in times {
        let k = knot(mv, t, &mut ws, &mut st)?;
        if knots.last().is_none_or(|p| k.sigma > p.sigma) {
            knots.push(k);
        }
    }
    let mut data = model.data();
    let mut q = [0.0; 6];
    let (mut dq, mut ddq) = ([0.0; 6], [0.0; 6]);
    let (tol, atol) = (topp.tolerance, topp.angular_tolerance);
    loop {
        if knots.len() < 2 {
            return Err(Error::at_move(
                index,
                format!("the {kind} move's path is too short to fit a joint path to"),
                None,
            ));
        }
        let path = hermite_path(&knots)?;
        let mut fit = PathFit {
            knots: knots.len(),
            checked: 0,
            position_deviation: 0.0,
            orientation_deviation: 0.0,
            worst_fraction: 0.0,
            tolerance: tol,
            angular_tolerance: atol,
        };
        let mut split = vec![false; knots.len() - 1];
        for (i, w) in knots.windows(2).enumerate() {
            for c in 1..=FIT_CHECKS {
                let t = w[0].t + (w[1].t - w[0].t) * c as f64 / (FIT_CHECKS + 1) as f64;
                let tcp = mv.tcp(t);
                path.eval_into(tcp.fraction, &mut q, &mut dq, &mut ddq);
                let fitted = forward_kinematics(model, &mut data, &q)?;
                let (dp, dr) = pose_error(&tcp.pose(), &fitted);
                if !(dp.is_finite() && dr.is_finite()) {
                    return Err(Error::at_move(
                        index,
                        format!(
                            "the joint path fitted to the {kind} move is not finite at fraction {:.6}",
                            tcp.fraction
                        ),
                        Some(tcp.fraction),
                    ));
                }
                fit.checked += 1;
                if dp > fit.position_deviation {
                    fit.position_deviation = dp;
                    fit.worst_fraction = tcp.fraction;
                }
                fit.orientation_deviation = fit.orientation_deviation.max(dr);
                if dp > FIT_ACCEPT * tol || dr > FIT_ACCEPT * atol {
                    split[i] = true;
                }
            }
        }
        let more = split.iter().filter(|s| **s).count();
        if more == 0 {
            return Ok((knots, fit));
        }
        if knots.len() + more > topp.max_knots {
            return Err(Error::at_move(
                index,
                format!(
                    "the joint path fitted to the {kind} move through its inverse kinematics deviates from its TCP path by up to {:.3e} m and {:.3e} rad (largest near fraction {:.6}) with {} knots; meeting the tolerances {tol:e} m and {atol:e} rad would need more than max_knots = {} knots (the joints turn fast where it is largest, as near a singularity, or the tolerance is below what rounding allows)",
                    fit.position_deviation,
                    fit.orientation_deviation,
                    fit.worst_fraction,
                    knots.len(),
                    topp.max_knots
                ),
                Some(fit.worst_fraction),
            ));
        }
        let mut next = Vec::with_capacity(knots.len() + more);
        for (i, k) in knots.iter().enumerate() {
            next.push(*k);
            if i < split.len() && split[i] {
                let b = knots[i + 1];
                let mid = knot(mv, 0.5 * (k.t + b.t), &mut ws, &mut st)?;
                if !(mid.sigma > k.sigma && mid.sigma < b.sigma) {
                    return Err(Error::at_move(
                        index,
                        format!(
                            "the joint path fitted to the {kind} move cannot be refined near fraction {:.6}: its knots are as close as the path's resolution, and it still deviates by {:.3e} m",
                            k.sigma, fit.position_deviation
                        ),
                        Some(k.sigma),
                    ));
                }
                next.push(mid);
            }
        }
        knots = next;
    }
}
