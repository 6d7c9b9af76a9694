//! The simulated arm: [`SimArm`] implements [`Arm`] on soave-motion's [`Program`] for a
//! [`soave_robot::Model`] (a built-in arm or a URDF), with the execution model of spec §10.
//!
//! Every queued move is planned when it is queued (so that an unreachable target is an error
//! at its statement), and timed from the motion layer's own durations: a move that stops is
//! laid after the previous one and its settling, and a chain of moves that blend is planned as
//! one small [`Program`] to give the blends' times. The certified [`Motion`] of the whole run is
//! planned once, in [`Arm::finish`]; its times equal the ones reported while queueing (tested).
//!
//! Time model (docs/pdl2.md, "The simulated arm"):
//!
//! ```text
//! MOVE             resume = end + settle          (settle: SETTLE model below, R6 past $TOL_TOUT)
//! MOVE ... ADVANCE resume = queued                (queued = now, or when the queue has room)
//! MOVEFLY ADVANCE  resume = queued; blends when the next move is queued by the fly start
//! MOVEFLY          resume = fly start = end - $FLY_PER % of the deceleration (FLY_NORM)
//!                                     = end - the whole deceleration (FLY_CART)
//! settle           = tau ln(e0 / tol) when e0 > tol, else 0;  e0 = tau v_peak
//! ```
//!
//! with `tau` = [`SETTLE_TIME_CONSTANT`] (a first-order servo lags its reference by `tau v` at
//! speed `v`, and that error decays as `exp(-t / tau)` once the reference stops), `v_peak` the
//! move's peak TCP speed (FINE, COARSE) or each joint's peak speed (JNT_FINE, JNT_COARSE).

use crate::arm::{
    Arm, ArmFault, ArmRecord, Destination, FlyTraj, FlyType, MoveCommand, MoveKind, MoveSettings,
    MoveSpan, OrntType, Queued, RelFrame, SpdOpt, Target, TermType,
};
use soave_geom::PoseLimits;
use soave_motion::cartesian::{CartesianMove, CartesianOptions, OrientationMode};
use soave_motion::frames::{self, Frames, RelativeTo};
use soave_motion::{CartesianTopp, TimeOptimal};
use soave_motion::{
    End, JointLimitsView, JointMove, JointState, Motion, MoveOptions, ProfileKind, Program,
    Segment, Workspace,
};
use soave_robot::nalgebra::Vector3;
use soave_robot::{Configuration, JointKind, Model, Transform};
use soave_topp::{JointPath, Limits, Options as ToppOptions, Torque};
use soave_traj::PiecewisePolynomial;
use std::sync::Arc;

/// Time constant of the simulated servo [s]: the tracking error at speed `v` is `tau v`, and it
/// decays as `exp(-t / tau)` after the reference stops (see the module docs).
pub const SETTLE_TIME_CONSTANT: f64 = 0.02;

/// Linear acceleration of Cartesian moves at 100 % acceleration override [m/s²] (default of
/// [`SimArm::set_cartesian_accelerations`]): low enough that the PUMA 560, whose joints
/// accelerate at 40–90 °/s², runs and blends Cartesian moves without the motion layer slowing
/// them for its joint limits.
pub const LINEAR_ACCELERATION: f64 = 0.2;

/// Rotational acceleration of Cartesian moves at 100 % acceleration override [rad/s²] (as
/// [`LINEAR_ACCELERATION`]).
pub const ANGULAR_ACCELERATION: f64 = 1.0;

/// The Cartesian limits that `$SPD_OPT` leaves free, high enough never to bind on an arm:
/// linear speed [m/s], linear acceleration [m/s²], angular speed [rad/s], angular acceleration
/// [rad/s²]. SPD_LIN frees the rotational speed and SPD_ROT the linear speed (the accelerations
/// stay, so that the freed part still has ramps the joints can follow); SPD_JNT frees all four,
/// and the joints' limits set the duration through the motion layer's uniform slowdown.
pub const FREE_LIMITS: [f64; 4] = [10.0, 100.0, 30.0, 300.0];

/// The code of a motion setting the simulated arm cannot use (an override outside `(0, 100]`,
/// a queue depth of 0, a negative tolerance): a bad value for a predefined variable.
pub const CODE_SETTING: &str = "R3";
/// The code of a setting the simulated arm does not support (`$ORNT_TYPE` EUL_WORLD and
/// WRIST_JNT, `$FLY_TRAJ` FLY_PASS): not supported at run time.
pub const CODE_UNSUPPORTED: &str = "R9";
/// The code of an unreachable destination, a joint limit, a singularity or a blend that
/// cannot be made.
pub const CODE_UNREACHABLE: &str = "R4";
/// The code of a settling that takes longer than `$TOL_TOUT`.
pub const CODE_SETTLE: &str = "R6";

/// Times closer than this are equal [s] (rounding of sums of durations).
const TIME_EPS: f64 = 1e-9;

/// Points at which a move is sampled for its peak speeds (the settle model), besides its
/// breaks.
const SETTLE_SAMPLES: usize = 64;

/// A segment shared between the chain plans and the final plan.
#[derive(Debug, Clone)]
struct Shared(Arc<dyn Segment>);

impl Segment for Shared {
    fn dof(&self) -> usize {
        self.0.dof()
    }
    fn duration(&self) -> f64 {
        self.0.duration()
    }
    fn kind(&self) -> &'static str {
        self.0.kind()
    }
    fn eval(&self, t: f64, ws: &mut Workspace, out: &mut JointState) -> soave_motion::Result<()> {
        self.0.eval(t, ws, out)
    }
    fn breaks(&self) -> Vec<f64> {
        self.0.breaks()
    }
    fn ramps(&self) -> (f64, f64) {
        self.0.ramps()
    }
}

/// A segment on a clock `k` times slower: `q(t) = q_seg(t / k)`, speeds / k, accelerations
/// / k², jerks / k³.
#[derive(Debug, Clone)]
struct Scaled {
    seg: Arc<dyn Segment>,
    k: f64,
}

impl Segment for Scaled {
    fn dof(&self) -> usize {
        self.seg.dof()
    }
    fn duration(&self) -> f64 {
        self.seg.duration() * self.k
    }
    fn kind(&self) -> &'static str {
        self.seg.kind()
    }
    fn eval(&self, t: f64, ws: &mut Workspace, out: &mut JointState) -> soave_motion::Result<()> {
        self.seg.eval(t / self.k, ws, out)?;
        let r = 1.0 / self.k;
        for j in 0..out.q.len() {
            out.qd[j] *= r;
            out.qdd[j] *= r * r;
            out.jerk[j] *= r * r * r;
        }
        Ok(())
    }
    fn breaks(&self) -> Vec<f64> {
        self.seg.breaks().iter().map(|b| b * self.k).collect()
    }
    fn ramps(&self) -> (f64, f64) {
        let (a, d) = self.seg.ramps();
        (a * self.k, d * self.k)
    }
}

/// How a move is settled after it stops.
#[derive(Debug, Clone, Copy)]
struct Settle {
    term: TermType,
    tol_fine: f64,
    tol_coarse: f64,
    tol_jnt_fine: f64,
    tol_jnt_coarse: f64,
    tol_tout: f64,
}

/// One queued move.
#[derive(Debug, Clone)]
struct Rec {
    /// How messages name the destination.
    label: String,
    seg: Arc<dyn Segment>,
    /// Joint moves planned by the program (exact peaks, ramps derated in blends), with their
    /// overrides; `None`: pushed as a segment.
    joint: Option<MoveOptions>,
    /// The ending asked for (`End::Fine` for MOVE or a fly without a zone).
    end: End,
    /// A linear move's world target and options: the program plans it itself (so that a
    /// FLY_CART blend into the next linear move can make the two one path).
    linear: Option<(Transform, CartesianOptions)>,
    qf: Vec<f64>,
    frames: Frames,
    kin: Arc<Model>,
    settle_spec: Settle,
    /// Start and end [s] as planned so far.
    start: f64,
    finish: f64,
    /// Whether the ending is decided: `blends` is then true when it blends into the next move.
    decided: bool,
    blends: bool,
    /// Settling time once it stops [s].
    settle: f64,
    /// The plan of its blends (`None`: it runs alone, as its segment).
    plan: Option<PlanRef>,
    /// For a move TOPP timed ([`SimArm::set_time_optimal`]): its duration under the uniform
    /// timing (synchronized trapezoid, slowed uniformly for the effort limits) and under TOPP
    /// [s]; it runs the shorter.
    uniform: Option<(f64, f64)>,
    /// The statement's line.
    line: u32,
    /// The move's trajectory (joint, linear, circular).
    kind: MoveKind,
    /// A linear or circular move as planned (the path TOPP times).
    cart: Option<Arc<CartesianMove>>,
    /// For a Cartesian move TOPP timed: the largest TCP deviation of its fitted joint path [m].
    deviation: Option<f64>,
    /// Why TOPP could not time a move that asked for it (it then keeps the uniform timing).
    fallback: Option<String>,
    /// Why the uniform timing of a move that asked for TOPP failed, where TOPP timed it.
    uniform_failure: Option<String>,
    /// For a move that asked for TOPP: the joint limits and the TCP speed limit it asked for
    /// (a blended chain of such moves is timed under the tightest of its moves').
    topp: Option<(Limits, Option<f64>)>,
    /// For a move of a blended chain TOPP timed ([`SimArm::set_time_optimal`]): its part.
    in_chain: Option<ChainPart>,
    /// For the last move of a blended chain whose moves all asked for TOPP: how it was timed.
    chain_use: Option<ToppChainUse>,
}

/// A move's share of a blended chain timed by TOPP as one segment.
#[derive(Debug, Clone)]
struct ChainPart {
    /// The chain's segment (the final program holds it once, at the chain's first move).
    seg: Arc<dyn Segment>,
    /// The move's index in the chain.
    k: usize,
    /// The move's start and end on the chain's clock [s].
    span: (f64, f64),
}

/// A blended chain of moves that all asked for TOPP (`time_optimal.chain` in summary.json).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ToppChainUse {
    /// The statements' lines (1-based), in order: MOVEFLY moves and the MOVE that ends it.
    pub lines: Vec<u32>,
    /// Its duration under the uniform blended timing [s].
    pub duration_uniform: f64,
    /// Its duration as one TOPP path [s] (`None` where TOPP could not time it).
    pub duration_topp: Option<f64>,
    /// Whether it runs TOPP's timing (the shorter one).
    pub optimal: bool,
    /// Per corner, the largest distance [m] of the TCP on the rounded corner from the via
    /// point (at most the `$FLY_DIST` of a FLY_TOL/FLY_FROM corner).
    pub corner_distance: Vec<f64>,
    /// Per corner, the smallest distance [m] of the TCP from the via point: how far from it
    /// the chain passes.
    pub corner_deviation: Vec<f64>,
    /// The largest TCP deviation of a linear or circular move's fitted joint path [m].
    pub max_path_deviation: f64,
}

/// A run of moves each of which (but the last) blends into the next.
#[derive(Debug, Clone)]
struct Chain {
    /// The first move's start [s].
    t0: f64,
    first: usize,
    last: usize,
}

/// The plan that gave a move its times: a blend with the previous move, or its whole chain.
#[derive(Debug, Clone)]
struct PlanRef {
    motion: Arc<Motion>,
    /// Where the plan's clock starts [s].
    t0: f64,
    /// The move's index in the plan.
    k: usize,
}

impl PlanRef {
    /// Whether the plan left the move as its blends found it (no derated ramp, no slowdown for
    /// a blend).
    fn untouched(&self) -> bool {
        !touched(&self.motion, self.k)
    }
}

/// Whether move `k` of a plan was changed for its blends (a derated ramp or a slowdown).
fn touched(m: &Motion, k: usize) -> bool {
    m.slowed()
        .iter()
        .any(|s| s.index == k && s.for_blends > 1.0)
}

/// A destination as a world TCP pose, the configuration it asks for, and its joints when it
/// was given as joints.
type TargetPose = (Transform, Option<Configuration>, Option<Vec<f64>>);

/// A planned move: its segment, the options of a joint move that the program plans itself,
/// the joints where it ends, for a linear move its world target and options, and for a linear
/// or circular move the move itself.
type Planned = (
    Arc<dyn Segment>,
    Option<MoveOptions>,
    Vec<f64>,
    Option<(Transform, CartesianOptions)>,
    Option<Arc<CartesianMove>>,
);

/// One step of the final program.
#[derive(Debug, Clone, Copy)]
enum Step {
    Move(usize),
    Dwell(f64),
}

/// The simulated arm: a [`soave_robot::Model`] driven through soave-motion (spec §10).
///
/// ```
/// use std::sync::Arc;
/// use soave_pdl::arm::Arm;
/// let model = Arc::new(soave_robot::builtin("puma560")?);
/// let mut arm = soave_pdl::sim::SimArm::at_home(model, 0.002)?;
/// assert_eq!(arm.axes(), 6);
/// assert_eq!(arm.idle_at(1.5).unwrap(), 1.5);
/// # Ok::<(), soave_motion::Error>(())
/// ```
#[derive(Debug)]
pub struct SimArm {
    model: Arc<Model>,
    period: f64,
    q0: Vec<f64>,
    tau: f64,
    /// Linear [m/s²] and rotational [rad/s²] acceleration of Cartesian moves at 100 %.
    cart_acc: [f64; 2],
    /// Models with a `$BASE` and `$TOOL` in force (the last few).
    kins: Vec<Arc<Model>>,
    recs: Vec<Rec>,
    steps: Vec<Step>,
    chains: Vec<Chain>,
    ws: Workspace,
    state: JointState,
    /// Whether moves that stop are timed by TOPP ([`SimArm::set_time_optimal`]).
    time_optimal: bool,
    /// The largest TCP deviation [m, rad] of the joint path TOPP fits to a Cartesian move
    /// ([`SimArm::set_path_tolerance`]).
    path_tolerance: (f64, f64),
}

/// A move that asked for TOPP and kept the uniform timing because TOPP could not time it
/// (`time_optimal.fallback` in summary.json).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ToppFallback {
    /// The statement's line (1-based).
    pub line: u32,
    /// The move's trajectory.
    #[serde(rename = "type")]
    pub kind: MoveKind,
    /// The destination as messages name it.
    pub target: String,
    /// Why TOPP could not time it.
    pub reason: String,
}

/// A move that asked for TOPP whose uniform timing failed (a torque still over its effort limit
/// after the program's passes of slowing, for one): TOPP timed it instead of the run stopping
/// (`time_optimal.topp_only` in summary.json).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ToppOnly {
    /// The statement's line (1-based).
    pub line: u32,
    /// The move's trajectory.
    #[serde(rename = "type")]
    pub kind: MoveKind,
    /// The destination as messages name it.
    pub target: String,
    /// Always `None` (null in summary.json): the move has no uniform timing.
    pub duration_uniform: Option<f64>,
    /// Its duration under TOPP [s].
    pub duration_topp: f64,
    /// Why the uniform timing failed.
    pub reason: String,
}

/// What TOPP timing saved over a run ([`SimArm::time_optimal_use`]; `time_optimal` in
/// summary.json).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TimeOptimalUse {
    /// Moves that stop (joint, linear and circular), timed both ways.
    pub moves: usize,
    /// Of those, the linear and circular ones (timed along a joint path fitted to their IK).
    pub moves_cartesian: usize,
    /// Those that run TOPP's timing (the others keep the uniform one, where TOPP's sound
    /// bounds on friction make it no shorter).
    pub moves_optimal: usize,
    /// Their total duration under the uniform timing [s].
    pub duration_uniform: f64,
    /// Their total duration under TOPP [s].
    pub duration_topp: f64,
    /// Their total duration as run: the shorter of the two per move [s].
    pub duration_optimal: f64,
    /// `duration_uniform - duration_optimal` [s].
    pub saved: f64,
    /// The largest TCP deviation of a Cartesian move's fitted joint path from its true path
    /// [m] (0 without one; below [`CartesianTopp`]'s tolerance of 1e-5 m by construction).
    pub max_path_deviation: f64,
    /// Moves that asked for TOPP but run with the uniform timing, because TOPP could not time
    /// them (infeasible, not certified, the fit's tolerance not met).
    pub fallbacks: usize,
    /// Those moves, in queueing order, with the reason.
    pub fallback: Vec<ToppFallback>,
    /// Moves that asked for TOPP whose uniform timing failed and that TOPP timed (not counted
    /// in `moves` and the durations above, which compare the two timings).
    pub moves_topp_only: usize,
    /// Those moves, in queueing order, with the reason the uniform timing failed.
    pub topp_only: Vec<ToppOnly>,
    /// Blended chains (MOVEFLY moves ending with a MOVE, all asking for TOPP) timed both
    /// ways, and the moves in them.
    pub chains: usize,
    /// See `chains`.
    pub chain_moves: usize,
    /// Of the chains, those that run TOPP's timing.
    pub chains_optimal: usize,
    /// Their total duration under the uniform blended timing [s].
    pub chain_duration_uniform: f64,
    /// Their total duration as run (the shorter of the two per chain) [s].
    pub chain_duration_optimal: f64,
    /// Every chain whose moves all asked for TOPP, in order (a chain TOPP could not time is
    /// also in `fallback`, at its last move).
    pub chain: Vec<ToppChainUse>,
}

/// The home posture used when the caller gives none: for the PUMA 560 `(0, 0.8, -0.8, 0, 0.5,
/// 0)` rad (arm raised, elbow bent, wrist bent: away from every singularity), for the UR5e
/// `(0, -pi/2, pi/2, -pi/2, -pi/2, 0)` (UR's upright home); for any other arm each joint at 0,
/// or at the middle of its range where 0 is outside it.
#[must_use]
pub fn home(model: &Model) -> Vec<f64> {
    use std::f64::consts::FRAC_PI_2;
    match model.name() {
        "puma560" => vec![0.0, 0.8, -0.8, 0.0, 0.5, 0.0],
        "ur5e" => vec![0.0, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, 0.0],
        _ => model
            .joints()
            .iter()
            .map(|j| {
                let (lo, hi) = (j.limits.lower, j.limits.upper);
                if (lo..=hi).contains(&0.0) {
                    0.0
                } else if lo.is_finite() && hi.is_finite() {
                    0.5 * (lo + hi)
                } else if lo.is_finite() {
                    lo
                } else {
                    hi
                }
            })
            .collect(),
    }
}

fn fault_setting(name: &str, value: impl std::fmt::Display, allowed: &str) -> ArmFault {
    ArmFault::new(CODE_SETTING, format!("{name} = {value}: {allowed}"))
}

fn unreachable(message: impl Into<String>) -> ArmFault {
    ArmFault::new(CODE_UNREACHABLE, message)
}

/// An error of the motion layer as a fault about the move to `label`.
fn motion_fault(label: &str, e: &soave_motion::Error) -> ArmFault {
    match e {
        soave_motion::Error::Move {
            message, fraction, ..
        } => {
            let at = fraction
                .filter(|f| *f > 0.0 && *f < 1.0)
                .map(|f| format!(" (at {:.1} % of the path)", 100.0 * f))
                .unwrap_or_default();
            unreachable(format!("the move to {label} cannot be made: {message}{at}"))
        }
        soave_motion::Error::InvalidInput { .. } => ArmFault::new(
            CODE_SETTING,
            format!("the move to {label} cannot be planned: {e}"),
        ),
        e => unreachable(format!("the move to {label} cannot be made: {e}")),
    }
}

fn robot_fault(label: &str, e: &soave_robot::Error) -> ArmFault {
    match e {
        soave_robot::Error::InvalidInput { .. } | soave_robot::Error::InvalidParameter { .. } => {
            ArmFault::new(CODE_SETTING, format!("{label}: {e}"))
        }
        e => unreachable(format!("{label} is unreachable: {e}")),
    }
}

fn rel_frame(f: RelFrame) -> RelativeTo {
    match f {
        RelFrame::Tool => RelativeTo::Tool,
        RelFrame::Base => RelativeTo::Base,
        RelFrame::User => RelativeTo::User,
    }
}

fn check_frame(name: &str, t: &Transform) -> Result<(), ArmFault> {
    let m = t.to_homogeneous();
    if let Some(x) = m.iter().find(|x| !x.is_finite()) {
        return Err(fault_setting(name, x, "every element must be finite"));
    }
    let r = t.rotation.matrix();
    let err = (r.transpose() * r - soave_robot::nalgebra::Matrix3::identity())
        .abs()
        .max();
    if err > 1e-9 || r.determinant() <= 0.0 {
        return Err(fault_setting(
            name,
            format!("a rotation with |R^T R - I| = {err:.3e}"),
            "must be a proper rotation",
        ));
    }
    Ok(())
}

/// A percentage for a message: plainly, or in exponent form when tiny.
fn percent(v: f64) -> String {
    if v >= 1e-3 {
        format!("{v} %")
    } else {
        format!("{v:e} %")
    }
}

fn fmt_pose(p: &Transform) -> String {
    let t = p.translation.vector * 1000.0;
    format!("({:.3}, {:.3}, {:.3}) mm", t.x, t.y, t.z)
}

/// Checks the settings a move uses; returns its ending.
fn check_settings(s: &MoveSettings, fly: bool, kind: MoveKind) -> Result<End, ArmFault> {
    for (name, v) in [
        ("speed override", s.speed_override),
        ("acceleration override", s.acc_override),
        ("deceleration override", s.dec_override),
    ] {
        if !(v.is_finite() && v > 0.0 && v <= 100.0) {
            return Err(fault_setting(name, v, "must be in (0, 100] %"));
        }
    }
    for (name, v) in [
        ("$TOL_FINE", s.tol_fine),
        ("$TOL_COARSE", s.tol_coarse),
        ("$TOL_JNT_FINE", s.tol_jnt_fine),
        ("$TOL_JNT_COARSE", s.tol_jnt_coarse),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(fault_setting(name, v, "must be finite and >= 0"));
        }
    }
    if s.tol_tout.is_nan() || s.tol_tout < 0.0 {
        return Err(fault_setting("$TOL_TOUT", s.tol_tout, "must be >= 0 [s]"));
    }
    if s.queue_depth == 0 {
        return Err(fault_setting(
            "$NUM_MB_AHEAD",
            0,
            "must be at least 1 (moves that may wait in the queue)",
        ));
    }
    if kind != MoveKind::Joint {
        for (name, v) in [("$LIN_SPD", s.lin_spd), ("$ROT_SPD", s.rot_spd)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(fault_setting(name, v, "must be finite and > 0"));
            }
        }
        if matches!(s.ornt_type, OrntType::EulWorld | OrntType::WristJnt) {
            let name = if s.ornt_type == OrntType::EulWorld {
                "EUL_WORLD"
            } else {
                "WRIST_JNT"
            };
            return Err(ArmFault::new(
                CODE_UNSUPPORTED,
                format!(
                    "$ORNT_TYPE = {name} is not supported at run time: the simulated arm interpolates RS_WORLD and RS_TRAJ"
                ),
            ));
        }
    }
    for (name, t) in [
        ("$BASE", &s.base),
        ("$TOOL", &s.tool),
        ("$UFRAME", &s.uframe),
    ] {
        check_frame(name, t)?;
    }
    if !fly {
        return Ok(End::Fine);
    }
    match s.fly_type {
        FlyType::Norm => {
            if !(s.fly_per.is_finite() && (0.0..=100.0).contains(&s.fly_per)) {
                return Err(fault_setting("$FLY_PER", s.fly_per, "must be in 0..=100 %"));
            }
            Ok(End::Fly { percent: s.fly_per })
        }
        FlyType::Cart => match s.fly_traj {
            FlyTraj::Pass => Err(ArmFault::new(
                CODE_UNSUPPORTED,
                "$FLY_TRAJ = FLY_PASS is not supported at run time: a blend through the point is \
                 not simulated (use FLY_TOL, FLY_FROM or FLY_AUTO)",
            )),
            FlyTraj::Auto => {
                if !(s.fly_per.is_finite() && (0.0..=100.0).contains(&s.fly_per)) {
                    return Err(fault_setting("$FLY_PER", s.fly_per, "must be in 0..=100 %"));
                }
                Ok(End::Fly { percent: s.fly_per })
            }
            FlyTraj::Tol | FlyTraj::From => {
                if s.fly_dist.is_nan() {
                    return Err(fault_setting(
                        "$FLY_DIST",
                        s.fly_dist,
                        "must be a number [m]",
                    ));
                }
                if s.fly_dist <= 0.0 {
                    Ok(End::Fine)
                } else if s.fly_dist.is_finite() {
                    Ok(End::FlyDistance {
                        distance: s.fly_dist,
                    })
                } else {
                    Err(fault_setting("$FLY_DIST", s.fly_dist, "must be finite [m]"))
                }
            }
        },
    }
}

/// The Cartesian options of a move (spec §10 rule 10).
fn cartesian_options(s: &MoveSettings, period: f64, acc: [f64; 2]) -> CartesianOptions {
    let k = s.speed_override / 100.0;
    let ka = s.acc_override.min(s.dec_override) / 100.0;
    let [fv, fa, fw, fwa] = FREE_LIMITS;
    let lin = (s.lin_spd * k, acc[0] * ka);
    let rot = (s.rot_spd * k, acc[1] * ka);
    let ((v, a), (w, wa)) = match s.spd_opt {
        SpdOpt::Const | SpdOpt::Topp => (lin, rot),
        SpdOpt::Lin => (lin, (fw, rot.1)),
        SpdOpt::Rot => ((fv, lin.1), rot),
        SpdOpt::Jnt => ((fv, fa), (fw, fwa)),
    };
    let mut o = CartesianOptions::new(PoseLimits {
        max_linear_velocity: v,
        max_linear_acceleration: a,
        max_angular_velocity: w,
        max_angular_acceleration: wa,
    });
    o.orientation = match s.ornt_type {
        OrntType::RsTraj => OrientationMode::PathRelative,
        _ => OrientationMode::AxisAngle,
    };
    o.period = period;
    o
}

fn parse_config(config: &str, label: &str) -> Result<Option<Configuration>, ArmFault> {
    if config.trim().is_empty() {
        return Ok(None);
    }
    config.parse::<Configuration>().map(Some).map_err(|e| {
        ArmFault::new(
            CODE_SETTING,
            format!("the configuration {config:?} of {label}: {e}"),
        )
    })
}

impl SimArm {
    /// A simulated `model` starting at rest at `q0`, with the control period `period` [s]
    /// (the trajectory's sampling and the motion layer's limit grid).
    ///
    /// # Errors
    /// [`soave_motion::Error`] naming `q0` (wrong length, not finite, outside the limits) or
    /// `period` (not finite and > 0).
    pub fn new(model: Arc<Model>, q0: &[f64], period: f64) -> soave_motion::Result<Self> {
        let mut p = Program::with_shared_model(Arc::clone(&model), q0)?;
        p.set_period(period)?;
        let ws = Workspace::new(&model);
        let state = JointState::zeros(model.dof());
        Ok(Self {
            model,
            period,
            q0: q0.to_vec(),
            tau: SETTLE_TIME_CONSTANT,
            cart_acc: [LINEAR_ACCELERATION, ANGULAR_ACCELERATION],
            kins: Vec::new(),
            recs: Vec::new(),
            steps: Vec::new(),
            chains: Vec::new(),
            ws,
            state,
            time_optimal: false,
            path_tolerance: {
                let d = CartesianTopp::default();
                (d.tolerance, d.angular_tolerance)
            },
        })
    }

    /// As [`SimArm::new`] at the arm's [`home`] posture.
    ///
    /// # Errors
    /// As [`SimArm::new`].
    pub fn at_home(model: Arc<Model>, period: f64) -> soave_motion::Result<Self> {
        let q0 = home(&model);
        Self::new(model, &q0, period)
    }

    /// The joints the arm starts at.
    #[must_use]
    pub fn start(&self) -> &[f64] {
        &self.q0
    }

    /// The arm's model.
    #[must_use]
    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }

    /// Sets the servo time constant of the settle model [s] (default
    /// [`SETTLE_TIME_CONSTANT`]); 0 settles at once.
    ///
    /// # Errors
    /// [`ArmFault`] (R3) for a value that is not finite and >= 0.
    pub fn set_settle_time_constant(&mut self, tau: f64) -> Result<(), ArmFault> {
        if !(tau.is_finite() && tau >= 0.0) {
            return Err(fault_setting(
                "settle time constant",
                tau,
                "must be finite and >= 0 [s]",
            ));
        }
        self.tau = tau;
        Ok(())
    }

    /// Sets the acceleration of Cartesian moves at 100 % acceleration override: linear
    /// [m/s²] and rotational [rad/s²] (defaults [`LINEAR_ACCELERATION`],
    /// [`ANGULAR_ACCELERATION`]). PDL2's subset has no variable for them.
    ///
    /// # Errors
    /// [`ArmFault`] (R3) for a value that is not finite and > 0.
    pub fn set_cartesian_accelerations(
        &mut self,
        linear: f64,
        angular: f64,
    ) -> Result<(), ArmFault> {
        for (name, v) in [
            ("linear acceleration", linear),
            ("angular acceleration", angular),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(fault_setting(name, v, "must be finite and > 0"));
            }
        }
        self.cart_acc = [linear, angular];
        Ok(())
    }

    /// Times every move that stops (one that does not ask to fly and that no earlier move
    /// blends into) by TOPP instead of its uniform timing: a joint move along its straight
    /// joint-space line, a linear or circular move along its own path (a joint path fitted to
    /// its IK within 1e-5 m, [`TimeOptimal::cartesian`]) with the TCP speed limited to its
    /// programmed linear speed times the speed override; under the model's velocity limits
    /// times the speed override, its acceleration limits times the lower of the acceleration
    /// and deceleration overrides, and its effort limits (friction included). A move TOPP
    /// cannot time keeps the uniform timing and is reported ([`TimeOptimalUse::fallback`]);
    /// one whose uniform timing fails is timed by TOPP alone where TOPP can time it
    /// ([`TimeOptimalUse::topp_only`]). A run of MOVEFLY moves ending with a MOVE, all asking
    /// for TOPP, is timed as one TOPP path ([`soave_motion::ToppChain`], docs/pdl2.md) where that
    /// is shorter than its uniform blended timing ([`TimeOptimalUse::chain`]); such a MOVEFLY
    /// lets the interpreter go on at once. Off by default.
    pub fn set_time_optimal(&mut self, on: bool) {
        self.time_optimal = on;
    }

    /// Sets how closely the joint path that TOPP times a linear or circular move along must
    /// follow the move's TCP path: position [m] and orientation [rad] (defaults 1e-5 and 1e-5,
    /// [`CartesianTopp`]). A move whose fit cannot meet them keeps the uniform timing.
    ///
    /// # Errors
    /// [`ArmFault`] (R3) for a value that is not finite and > 0.
    pub fn set_path_tolerance(&mut self, position: f64, angle: f64) -> Result<(), ArmFault> {
        for (name, v) in [
            ("path tolerance", position),
            ("angular path tolerance", angle),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(fault_setting(name, v, "must be finite and > 0"));
            }
        }
        self.path_tolerance = (position, angle);
        Ok(())
    }

    /// The moves timed by TOPP so far (both timings), and those that fell back; `None` unless
    /// [`SimArm::set_time_optimal`] is on or a move asked for it (`$SPD_OPT = SPD_TOPP`).
    #[must_use]
    pub fn time_optimal_use(&self) -> Option<TimeOptimalUse> {
        if !self.time_optimal
            && self.recs.iter().all(|r| {
                r.uniform.is_none()
                    && r.fallback.is_none()
                    && r.uniform_failure.is_none()
                    && r.chain_use.is_none()
            })
        {
            return None;
        }
        let mut u = TimeOptimalUse {
            moves: 0,
            moves_cartesian: 0,
            moves_optimal: 0,
            duration_uniform: 0.0,
            duration_topp: 0.0,
            duration_optimal: 0.0,
            saved: 0.0,
            max_path_deviation: 0.0,
            fallbacks: 0,
            fallback: Vec::new(),
            moves_topp_only: 0,
            topp_only: Vec::new(),
            chains: 0,
            chain_moves: 0,
            chains_optimal: 0,
            chain_duration_uniform: 0.0,
            chain_duration_optimal: 0.0,
            chain: Vec::new(),
        };
        for r in &self.recs {
            if let Some((uniform, topp)) = r.uniform {
                u.moves += 1;
                u.moves_cartesian += usize::from(r.kind != MoveKind::Joint);
                u.moves_optimal += usize::from(topp < uniform);
                u.duration_uniform += uniform;
                u.duration_topp += topp;
                u.duration_optimal += r.seg.duration();
                u.max_path_deviation = u.max_path_deviation.max(r.deviation.unwrap_or(0.0));
            }
            if let Some(c) = &r.chain_use {
                if c.duration_topp.is_some() {
                    u.chains += 1;
                    u.chain_moves += c.lines.len();
                    u.chains_optimal += usize::from(c.optimal);
                    u.chain_duration_uniform += c.duration_uniform;
                    u.chain_duration_optimal += if c.optimal {
                        c.duration_topp.unwrap_or(c.duration_uniform)
                    } else {
                        c.duration_uniform
                    };
                    u.max_path_deviation = u.max_path_deviation.max(c.max_path_deviation);
                }
                u.chain.push(c.clone());
            }
            if let Some(reason) = &r.uniform_failure {
                u.max_path_deviation = u.max_path_deviation.max(r.deviation.unwrap_or(0.0));
                u.topp_only.push(ToppOnly {
                    line: r.line,
                    kind: r.kind,
                    target: r.label.clone(),
                    duration_uniform: None,
                    duration_topp: r.seg.duration(),
                    reason: reason.clone(),
                });
            }
            if let Some(reason) = &r.fallback {
                u.fallback.push(ToppFallback {
                    line: r.line,
                    kind: r.kind,
                    target: r.label.clone(),
                    reason: reason.clone(),
                });
            }
        }
        u.fallbacks = u.fallback.len();
        u.moves_topp_only = u.topp_only.len();
        u.saved = u.duration_uniform - u.duration_optimal;
        Some(u)
    }

    /// The joint limits TOPP times a move under: the model's velocity limits times the speed
    /// override, its acceleration limits times the lower of the acceleration and deceleration
    /// overrides, its effort limits through its dynamics (friction included).
    fn topp_limits(&self, s: &MoveSettings) -> Result<Limits, String> {
        let (mut v, mut a) = self.model.kinematic_limits().map_err(|e| e.to_string())?;
        let ka = s.acc_override.min(s.dec_override) / 100.0;
        v.iter_mut().for_each(|x| *x *= s.speed_override / 100.0);
        a.iter_mut().for_each(|x| *x *= ka);
        let mut limits = Limits::symmetric(&v, &a).map_err(|e| e.to_string())?;
        if self.model.effort_limits().iter().any(|e| e.is_finite()) {
            let torque =
                Torque::from_model((*self.model).clone(), true).map_err(|e| e.to_string())?;
            limits = limits.with_torque(torque);
        }
        Ok(limits)
    }

    /// Replaces the uniform timing of a move that runs alone and stops by its TOPP timing
    /// (a joint move along the same straight line, a linear or circular move along its own
    /// path), slowed as the final plan would slow it where that plan's certificate finds a
    /// limit exceeded between TOPP's grid points; where TOPP cannot time it, says why (the
    /// move keeps the uniform timing). With `instead` (the uniform timing failed), TOPP's
    /// timing replaces it whatever their durations.
    fn time_optimally(
        &self,
        rec: &mut Rec,
        qi: &[f64],
        s: &MoveSettings,
        instead: bool,
    ) -> Result<(), String> {
        if rec.seg.duration() <= 0.0 || (qi == rec.qf.as_slice() && rec.cart.is_none()) {
            return Ok(());
        }
        let limits = self.topp_limits(s)?;
        let topp = match &rec.cart {
            None => {
                let lines = qi
                    .iter()
                    .zip(&rec.qf)
                    .map(|(x, y)| PiecewisePolynomial::new(vec![0.0, 1.0], 2, vec![*x, y - x]))
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|e| e.to_string())?;
                let path = JointPath::new(&lines).map_err(|e| e.to_string())?;
                TimeOptimal::new(&path, &limits, &ToppOptions::default())
            }
            Some(mv) => {
                let o = cartesian_options(s, self.period, self.cart_acc);
                let topp = CartesianTopp {
                    limits: Some(limits),
                    tcp_speed: Some(o.limits.max_linear_velocity),
                    tolerance: self.path_tolerance.0,
                    angular_tolerance: self.path_tolerance.1,
                    ..CartesianTopp::default()
                };
                TimeOptimal::cartesian(mv, &topp)
            }
        }
        .map_err(|e| e.to_string())?;
        let deviation = topp.fit().map(|f| f.position_deviation);
        let mut seg: Arc<dyn Segment> = Arc::new(topp);
        let mut p = Program::with_shared_model(Arc::clone(&self.model), qi)
            .and_then(|mut p| p.set_period(self.period).map(|()| p))
            .map_err(|e| e.to_string())?;
        let m = p
            .push(Box::new(Shared(Arc::clone(&seg))), End::Fine)
            .and_then(|_| p.plan())
            .map_err(|e| format!("its time-optimal timing is not certified: {e}"))?;
        if let Some(k) = m.slowed().iter().find(|x| x.index == 0).map(|x| x.factor) {
            seg = Arc::new(Scaled { seg, k });
        }
        // TOPP bounds the friction soundly but not tightly (Coulomb friction of either sign at
        // rest, viscous friction by a chord): where that makes it slower than the uniform
        // timing, whose torque the certificate bounds exactly, the move keeps the uniform one
        rec.deviation = deviation;
        if instead {
            (rec.seg, rec.joint, rec.linear) = (seg, None, None);
            return Ok(());
        }
        rec.uniform = Some((rec.seg.duration(), seg.duration()));
        if seg.duration() < rec.seg.duration() {
            (rec.seg, rec.joint, rec.linear) = (seg, None, None);
        }
        Ok(())
    }

    /// Times the blended chain of moves `first..` and `rec` (the MOVE that ends it, queued at
    /// `queued`) as one TOPP path when every move of it asked for TOPP, and runs that timing
    /// where it is the shorter; where TOPP cannot time it, the chain keeps its uniform blended
    /// timing and `rec` says why (`fallback`).
    fn time_chain(&mut self, first: usize, rec: &mut Rec, queued: f64) {
        let index = self.recs.len();
        if first >= index
            || rec.topp.is_none()
            || self.recs[first..].iter().any(|r| r.topp.is_none())
        {
            return;
        }
        let t0 = self.recs[first].start;
        let uniform = rec.finish - t0;
        let lines: Vec<u32> = self.recs[first..]
            .iter()
            .map(|r| r.line)
            .chain([rec.line])
            .collect();
        let mut usage = ToppChainUse {
            lines: lines.clone(),
            duration_uniform: uniform,
            duration_topp: None,
            optimal: false,
            corner_distance: Vec::new(),
            corner_deviation: Vec::new(),
            max_path_deviation: 0.0,
        };
        match self.chain_timing(first, rec, queued, t0) {
            Ok((seg, motion, report, k)) => {
                let d = seg.duration();
                usage.duration_topp = Some(d);
                usage.corner_distance = report.corners.iter().map(|c| c.tcp_max_distance).collect();
                usage.corner_deviation = report.corners.iter().map(|c| c.tcp_deviation).collect();
                usage.max_path_deviation = report.max_fit_deviation();
                if d < uniform {
                    usage.optimal = true;
                    let n = report.moves.len();
                    let motion = Arc::new(motion);
                    for (j, m) in report.moves.iter().enumerate() {
                        let start = if j == 0 {
                            0.0
                        } else {
                            report.corners[j - 1].start
                        };
                        let end = if j + 1 == n {
                            m.end
                        } else {
                            report.corners[j].end
                        };
                        let span = (start * k, end * k);
                        let r = if first + j < index {
                            &mut self.recs[first + j]
                        } else {
                            &mut *rec
                        };
                        r.start = t0 + span.0;
                        r.finish = t0 + span.1;
                        r.plan = Some(PlanRef {
                            motion: Arc::clone(&motion),
                            t0,
                            k: 0,
                        });
                        r.in_chain = Some(ChainPart {
                            seg: Arc::clone(&seg),
                            k: j,
                            span,
                        });
                    }
                }
            }
            Err(reason) => {
                rec.fallback = Some(format!(
                    "the blended chain of the moves on lines {lines:?} keeps its uniform timing: TOPP cannot time it as one path: {reason}"
                ));
            }
        }
        rec.chain_use = Some(usage);
    }

    /// The TOPP timing of the chain `first..` and `rec` from `t0` (see [`SimArm::time_chain`]):
    /// the segment (slowed where the program's certificate asks), its plan, the chain's report
    /// and the slow-down.
    fn chain_timing(
        &self,
        first: usize,
        rec: &Rec,
        queued: f64,
        t0: f64,
    ) -> Result<(Arc<dyn Segment>, Motion, soave_motion::ChainReport, f64), String> {
        if queued > t0 + TIME_EPS {
            return Err(format!(
                "the chain started moving at {t0:.6} s, before its last move was queued at {queued:.6} s (the moves of a chain must be queued before it starts: within the queue depth, without a pause between them)"
            ));
        }
        let recs: Vec<&Rec> = self.recs[first..].iter().chain([rec]).collect();
        if recs.iter().any(|r| !Arc::ptr_eq(&r.kin, &rec.kin)) {
            return Err("its moves do not share one $TOOL and $BASE".into());
        }
        let q0 = if first == 0 {
            self.q0.clone()
        } else {
            self.recs[first - 1].qf.clone()
        };
        let mut chain = soave_motion::ToppChain::new(&rec.kin, &q0).map_err(|e| e.to_string())?;
        let last = recs.len() - 1;
        let mut limits: Option<Limits> = None;
        for (j, r) in recs.iter().enumerate() {
            let end = if j < last { r.end } else { End::Fine };
            let (l, speed) = r.topp.as_ref().expect("checked by the caller");
            limits = Some(match limits {
                None => l.clone(),
                Some(mut m) => {
                    for i in 0..m.velocity_upper.len() {
                        m.velocity_upper[i] = m.velocity_upper[i].min(l.velocity_upper[i]);
                        m.velocity_lower[i] = m.velocity_lower[i].max(l.velocity_lower[i]);
                        m.acceleration_upper[i] =
                            m.acceleration_upper[i].min(l.acceleration_upper[i]);
                        m.acceleration_lower[i] =
                            m.acceleration_lower[i].max(l.acceleration_lower[i]);
                    }
                    m
                }
            });
            match (&r.cart, r.kind) {
                (_, MoveKind::Joint) => chain.joint(&r.qf, end),
                (Some(mv), _) => chain.cartesian(Arc::clone(mv), *speed, end),
                (None, _) => {
                    return Err(format!(
                        "the move on line {} has no planned path to time",
                        r.line
                    ))
                }
            }
            .map_err(|e| format!("the move on line {}: {e}", r.line))?;
        }
        let topp = CartesianTopp {
            limits,
            tolerance: self.path_tolerance.0,
            angular_tolerance: self.path_tolerance.1,
            ..CartesianTopp::default()
        };
        let timed = chain.build(&topp).map_err(|e| e.to_string())?;
        let report = timed
            .chain()
            .expect("a chain's timing has its report")
            .clone();
        let mut seg: Arc<dyn Segment> = Arc::new(timed);
        let plan = |seg: &Arc<dyn Segment>| -> Result<Motion, String> {
            let mut p = Program::with_shared_model(Arc::clone(&self.model), &q0)
                .and_then(|mut p| p.set_period(self.period).map(|()| p))
                .map_err(|e| e.to_string())?;
            p.push(Box::new(Shared(Arc::clone(seg))), End::Fine)
                .and_then(|_| p.plan())
                .map_err(|e| format!("its time-optimal timing is not certified: {e}"))
        };
        let m = plan(&seg)?;
        let k = m
            .slowed()
            .iter()
            .find(|x| x.index == 0)
            .map_or(1.0, |x| x.factor);
        if k > 1.0 {
            seg = Arc::new(Scaled { seg, k });
            let m = plan(&seg)?;
            return Ok((seg, m, report, k));
        }
        Ok((seg, m, report, 1.0))
    }

    /// The model with `base` and `tool` in force.
    fn kin(&mut self, base: &Transform, tool: &Transform) -> Arc<Model> {
        if let Some(k) = self
            .kins
            .iter()
            .find(|k| k.base() == base && k.tool() == tool)
        {
            return Arc::clone(k);
        }
        let mut m = (*self.model).clone();
        m.set_base(*base);
        m.set_tool(*tool);
        let k = Arc::new(m);
        if self.kins.len() >= 8 {
            self.kins.remove(0);
        }
        self.kins.push(Arc::clone(&k));
        k
    }

    /// The joints where the last queued move ends.
    fn current(&self) -> &[f64] {
        self.recs.last().map_or(&self.q0, |r| &r.qf)
    }

    /// How messages name a move's destination.
    fn label(cmd: &MoveCommand) -> String {
        match &cmd.target_name {
            Some(n) => format!("'{n}'"),
            None => match &cmd.dest {
                Destination::To(Target::Pose { pose, .. })
                | Destination::Circular {
                    to: Target::Pose { pose, .. },
                    ..
                }
                | Destination::Near {
                    target: Target::Pose { pose, .. },
                    ..
                } => format!("the position {} in $UFRAME", fmt_pose(pose)),
                Destination::To(Target::Joints(q))
                | Destination::Circular {
                    to: Target::Joints(q),
                    ..
                }
                | Destination::Near {
                    target: Target::Joints(q),
                    ..
                } => format!("the joint position {q:?}"),
                Destination::Away { .. } => "the AWAY position".to_string(),
                Destination::Relative { .. } => "the RELATIVE position".to_string(),
                Destination::About { .. } => "the ABOUT position".to_string(),
            },
        }
    }

    fn check_joints(&self, q: &[f64], label: &str) -> Result<(), ArmFault> {
        let n = self.model.dof();
        if q.len() != n {
            return Err(ArmFault::new(
                CODE_SETTING,
                format!("{label} has {} values, the arm {n} axes", q.len()),
            ));
        }
        if let Some((j, v)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(ArmFault::new(
                CODE_SETTING,
                format!("{label}: axis {} = {v} is not finite", j + 1),
            ));
        }
        self.model.check_limits(q).map_err(|e| match e {
            soave_robot::Error::JointLimit {
                joint,
                name,
                value,
                lower,
                upper,
            } => unreachable(format!(
                "{label} is unreachable: axis {} ({name}) = {value:.6} is outside its limits [{lower:.6}, {upper:.6}]",
                joint + 1
            )),
            e => robot_fault(label, &e),
        })
    }

    /// A target as a world TCP pose, its configuration and its joints (for a joint value).
    fn target_pose(
        &self,
        t: &Target,
        kin: &Model,
        fr: &Frames,
        label: &str,
    ) -> Result<TargetPose, ArmFault> {
        match t {
            Target::Joints(q) => {
                self.check_joints(q, label)?;
                let p = soave_robot::tool_pose(kin, q).map_err(|e| robot_fault(label, &e))?;
                let c = if kin.analytic_ik().is_some() {
                    Some(
                        soave_robot::configuration_of(kin, q)
                            .map_err(|e| robot_fault(label, &e))?,
                    )
                } else {
                    None
                };
                Ok((p, c, Some(q.clone())))
            }
            Target::Pose { pose, config } => {
                check_frame(label, pose)?;
                let c = parse_config(config, label)?;
                Ok((fr.to_world(pose), c, None))
            }
        }
    }

    /// The joints of a world TCP pose: with `config`, or nearest `near`.
    fn ik(
        kin: &Model,
        world: &Transform,
        config: Option<&Configuration>,
        near: &[f64],
        label: &str,
    ) -> Result<Vec<f64>, ArmFault> {
        let r = match config {
            Some(c) if kin.analytic_ik().is_some() => {
                soave_robot::ik_config(kin, world, c).map(|q| q.to_vec())
            }
            Some(c) => {
                return Err(ArmFault::new(
                    CODE_SETTING,
                    format!(
                        "{label}: the configuration '{c}' needs an arm with a closed-form solver; {:?} has none (use '')",
                        kin.name()
                    ),
                ))
            }
            None => soave_robot::ik_nearest(kin, world, near),
        };
        r.map_err(|e| match e {
            soave_robot::Error::JointLimit {
                joint,
                name,
                value,
                lower,
                upper,
            } => unreachable(format!(
                "{label} at {} is unreachable: axis {} ({name}) would be {value:.6}, outside its limits [{lower:.6}, {upper:.6}]",
                fmt_pose(world),
                joint + 1
            )),
            e => unreachable(format!("{label} at {} is unreachable: {e}", fmt_pose(world))),
        })
    }

    /// The world pose and configuration a relative or pose destination asks for.
    fn dest_pose(
        &self,
        dest: &Destination,
        kin: &Model,
        fr: &Frames,
        qi: &[f64],
        label: &str,
    ) -> Result<TargetPose, ArmFault> {
        let here = || soave_robot::tool_pose(kin, qi).map_err(|e| robot_fault(label, &e));
        let lift = |e: soave_motion::Error| motion_fault(label, &e);
        match dest {
            Destination::To(t) => self.target_pose(t, kin, fr, label),
            Destination::Near { target, distance } => {
                let (p, c, q) = self.target_pose(target, kin, fr, label)?;
                Ok((frames::near(&p, *distance).map_err(lift)?, c, q))
            }
            Destination::Away { distance } => {
                Ok((frames::away(&here()?, *distance).map_err(lift)?, None, None))
            }
            Destination::Relative { by, frame } => {
                let v = Vector3::new(by[0], by[1], by[2]);
                let p = fr
                    .translated(&here()?, &v, rel_frame(*frame))
                    .map_err(lift)?;
                Ok((p, None, None))
            }
            Destination::About { axis, angle, frame } => {
                let a = Vector3::new(axis[0], axis[1], axis[2]);
                let p = fr
                    .rotated(&here()?, &a, *angle, rel_frame(*frame))
                    .map_err(lift)?;
                Ok((p, None, None))
            }
            Destination::Circular { .. } => Err(ArmFault::new(
                CODE_SETTING,
                format!("{label}: a VIA destination needs a CIRCULAR move"),
            )),
        }
    }

    /// Plans the move's segment from `qi`: the segment, the joint move's options (when the
    /// program plans it) and the joints where it ends.
    fn plan_segment(
        &mut self,
        cmd: &MoveCommand,
        kin: &Arc<Model>,
        fr: &Frames,
        qi: &[f64],
        label: &str,
    ) -> Result<Planned, ArmFault> {
        let s = &cmd.settings;
        let index = self.recs.len();
        match cmd.kind {
            MoveKind::Joint => {
                let qf = match &cmd.dest {
                    Destination::To(Target::Joints(q)) => {
                        self.check_joints(q, label)?;
                        q.clone()
                    }
                    Destination::Near {
                        target: Target::Joints(q),
                        distance,
                    } => {
                        self.check_joints(q, label)?;
                        let p =
                            soave_robot::tool_pose(kin, q).map_err(|e| robot_fault(label, &e))?;
                        let w = frames::near(&p, *distance).map_err(|e| motion_fault(label, &e))?;
                        Self::ik(kin, &w, None, q, label)?
                    }
                    d => {
                        let (w, c, _) = self.dest_pose(d, kin, fr, qi, label)?;
                        Self::ik(kin, &w, c.as_ref(), qi, label)?
                    }
                };
                self.check_joints(&qf, label)?;
                self.joint_segment(qi, &qf, s, label)
            }
            MoveKind::Linear | MoveKind::Circular => {
                let o = cartesian_options(s, self.period, self.cart_acc);
                let mut linear = None;
                let mv = match (&cmd.dest, cmd.kind) {
                    (Destination::Circular { via, to }, MoveKind::Circular) => {
                        let (vp, _, _) = self.target_pose(via, kin, fr, label)?;
                        let (tp, c, _) = self.target_pose(to, kin, fr, label)?;
                        let o = CartesianOptions {
                            configuration: c,
                            ..o
                        };
                        let v = vp.translation.vector;
                        CartesianMove::circular(kin, index, qi, &v, &tp, &o)
                    }
                    (_, MoveKind::Circular) => {
                        return Err(ArmFault::new(
                            CODE_SETTING,
                            format!("{label}: a CIRCULAR move needs a VIA point"),
                        ))
                    }
                    (d, _) => {
                        let (tp, c, _) = self.dest_pose(d, kin, fr, qi, label)?;
                        let o = CartesianOptions {
                            configuration: c,
                            ..o
                        };
                        linear = Some((tp, o));
                        CartesianMove::linear(kin, index, qi, &tp, &o)
                    }
                };
                let mv = Arc::new(mv.map_err(|e| motion_fault(label, &e))?);
                let mut st = JointState::zeros(self.model.dof());
                mv.eval(mv.duration(), &mut self.ws, &mut st)
                    .map_err(|e| motion_fault(label, &e))?;
                let seg: Arc<dyn Segment> = Arc::clone(&mv) as Arc<dyn Segment>;
                Ok((seg, None, st.q, linear, Some(mv)))
            }
        }
    }

    /// A joint move from `qi` to `qf` under the overrides, planned exactly as
    /// [`Program::joint_to`] plans it (the program plans it again, the same, in the final
    /// plan); below 1 % the program cannot take the override, and the move is planned here
    /// under the scaled limits and pushed as a segment.
    fn joint_segment(
        &self,
        qi: &[f64],
        qf: &[f64],
        s: &MoveSettings,
        label: &str,
    ) -> Result<Planned, ArmFault> {
        let (mut v, mut a) = self
            .model
            .kinematic_limits()
            .map_err(|e| robot_fault(label, &e))?;
        let d: Vec<f64> = a.iter().map(|x| x * s.dec_override / 100.0).collect();
        v.iter_mut().for_each(|x| *x *= s.speed_override / 100.0);
        a.iter_mut().for_each(|x| *x *= s.acc_override / 100.0);
        let mv = JointMove::plan(
            qi,
            qf,
            JointLimitsView {
                velocity: &v,
                acceleration: &a,
                deceleration: &d,
            },
            ProfileKind::Trapezoid,
        )
        .map_err(|e| motion_fault(label, &e))?;
        let in_program = [s.speed_override, s.acc_override, s.dec_override]
            .iter()
            .all(|x| (1.0..=100.0).contains(x));
        let opts = in_program.then_some(MoveOptions {
            speed: s.speed_override,
            acceleration: s.acc_override,
            deceleration: s.dec_override,
            law: ProfileKind::Trapezoid,
            end: End::Fine,
        });
        Ok((Arc::new(mv), opts, qf.to_vec(), None, None))
    }

    /// Plans a move that runs alone (it starts and ends at rest) as the final plan will, and
    /// builds into its segment the slowdown that plan applies: for the effort limits (the
    /// motion layer slows a move whose certified torque is over one), or for the joint limits
    /// along a Cartesian move. The final plan then finds nothing to slow, and the move's times
    /// are its segment's.
    fn plan_alone(&self, rec: &mut Rec, qi: &[f64], s: &MoveSettings) -> Result<(), ArmFault> {
        let mut p = Program::with_shared_model(Arc::clone(&self.model), qi)
            .and_then(|mut p| p.set_period(self.period).map(|()| p))
            .map_err(|e| motion_fault(&rec.label, &e))?;
        let m = Self::add(&mut p, rec, End::Fine)
            .and_then(|_| p.plan())
            .map_err(|e| motion_fault(&rec.label, &e))?;
        let Some(k) = m.slowed().iter().find(|x| x.index == 0).map(|x| x.factor) else {
            return Ok(());
        };
        if rec.joint.is_some() {
            // a joint move slowed uniformly by k is the move under limits v/k, a/k^2
            let scaled = MoveSettings {
                speed_override: s.speed_override / k,
                acc_override: s.acc_override / (k * k),
                dec_override: s.dec_override / (k * k),
                ..s.clone()
            };
            let (seg, joint, _, _, _) = self.joint_segment(qi, &rec.qf, &scaled, &rec.label)?;
            (rec.seg, rec.joint) = (seg, joint);
        } else {
            rec.seg = Arc::new(Scaled {
                seg: Arc::clone(&rec.seg),
                k,
            });
            // planned here now: the program cannot make it part of a FLY_CART chain
            rec.linear = None;
        }
        Ok(())
    }

    /// Peak TCP speed [m/s] and peak joint speeds of a move, from samples.
    fn peaks(&mut self, rec: &Rec) -> Result<(f64, Vec<f64>), ArmFault> {
        let seg = &rec.seg;
        let d = seg.duration();
        let n = self.model.dof();
        let mut times: Vec<f64> = (0..=SETTLE_SAMPLES)
            .map(|k| d * k as f64 / SETTLE_SAMPLES as f64)
            .collect();
        times.extend(seg.breaks());
        let mut data = rec.kin.data();
        let mut tcp: f64 = 0.0;
        let mut joint = vec![0.0; n];
        for t in times {
            seg.eval(t, &mut self.ws, &mut self.state)
                .map_err(|e| motion_fault(&rec.label, &e))?;
            let j = soave_robot::jacobian(&rec.kin, &mut data, &self.state.q)
                .map_err(|e| robot_fault(&rec.label, &e))?;
            let mut v = Vector3::zeros();
            for (i, qd) in self.state.qd.iter().enumerate() {
                v += Vector3::new(j[(0, i)], j[(1, i)], j[(2, i)]) * *qd;
                joint[i] = f64::max(joint[i], qd.abs());
            }
            tcp = tcp.max(v.norm());
        }
        Ok((tcp, joint))
    }

    /// The settling time of a move that stops (spec §10 rule 9), R6 past `$TOL_TOUT`.
    fn settle_time(&mut self, rec: &Rec) -> Result<f64, ArmFault> {
        let s = rec.settle_spec;
        let tau = self.tau;
        let time = |e0: f64, tol: f64| -> f64 {
            if e0 <= tol || tau == 0.0 {
                0.0
            } else if tol <= 0.0 {
                f64::INFINITY
            } else {
                tau * (e0 / tol).ln()
            }
        };
        let (t, what, tol) = match s.term {
            TermType::NoSettle => return Ok(0.0),
            TermType::Fine | TermType::Coarse => {
                let (v, _) = self.peaks(rec)?;
                let (name, tol) = if s.term == TermType::Fine {
                    ("$TOL_FINE", s.tol_fine)
                } else {
                    ("$TOL_COARSE", s.tol_coarse)
                };
                (time(tau * v, tol), name, format!("{tol} m"))
            }
            TermType::JntFine | TermType::JntCoarse => {
                let (_, v) = self.peaks(rec)?;
                let (name, tol) = if s.term == TermType::JntFine {
                    ("$TOL_JNT_FINE", s.tol_jnt_fine)
                } else {
                    ("$TOL_JNT_COARSE", s.tol_jnt_coarse)
                };
                let t = v.iter().map(|&x| time(tau * x, tol)).fold(0.0, f64::max);
                (t, name, format!("{tol} rad"))
            }
        };
        if t > s.tol_tout {
            return Err(ArmFault::new(
                CODE_SETTLE,
                format!(
                    "the move to {} does not settle within {what} = {tol} in $TOL_TOUT = {} s (it would take {t:.6} s)",
                    rec.label, s.tol_tout
                ),
            ));
        }
        Ok(t)
    }

    /// The fly-start point of a move that may blend [s]: its end less `$FLY_PER` % of its
    /// deceleration (FLY_NORM) or less its whole deceleration (a distance zone).
    fn fly_start(rec: &Rec) -> f64 {
        let decel = rec.seg.ramps().1;
        match rec.end {
            End::Fine => rec.finish,
            End::Fly { percent } => rec.finish - percent / 100.0 * decel,
            End::FlyDistance { .. } | End::FlyCartesian { .. } => rec.finish - decel,
        }
    }

    /// A program of moves `recs[first..]` then `extra`, from where `first` starts.
    fn chain_program(&self, first: usize, extra: Option<&Rec>) -> soave_motion::Result<Program> {
        let q0 = if first == 0 {
            self.q0.clone()
        } else {
            self.recs[first - 1].qf.clone()
        };
        let mut p = Program::with_shared_model(Arc::clone(&self.model), &q0)?;
        let recs: Vec<&Rec> = self.recs[first..].iter().chain(extra).collect();
        p.set_period(self.period)?;
        let last = recs.len() - 1;
        for (k, r) in recs.iter().enumerate() {
            let end = if k < last { r.end } else { End::Fine };
            Self::add(&mut p, r, end)?;
        }
        Ok(p)
    }

    fn add(p: &mut Program, r: &Rec, end: End) -> soave_motion::Result<usize> {
        // the move's frames: its TCP is the one the final motion reports while it runs
        p.set_frames(&r.frames)?;
        if let Some((world, o)) = &r.linear {
            return p.linear_to(&r.frames.to_user(world), o, end);
        }
        match r.joint {
            Some(o) => p.joint_to(&r.qf, &MoveOptions { end, ..o }),
            None => p.push(Box::new(Shared(Arc::clone(&r.seg))), end),
        }
    }

    /// Whether move `k - 1` flies into move `k` by a FLY_CART corner: the program makes the
    /// two one path, so a plan cannot start at `k`.
    fn fly_cart_into(&self, k: usize) -> bool {
        let (a, b) = (&self.recs[k - 1], &self.recs[k]);
        matches!(a.end, End::FlyCartesian { .. }) && a.linear.is_some() && b.linear.is_some()
    }

    /// When a move queued at `now` finds room in a queue of `depth` waiting moves.
    fn room_at(&self, now: f64, depth: usize) -> f64 {
        let waiting: Vec<f64> = self
            .recs
            .iter()
            .rev()
            .take_while(|r| r.start > now + TIME_EPS)
            .map(|r| r.start)
            .collect();
        // `waiting` runs from the latest start back; room comes when all but depth - 1 started
        if waiting.len() >= depth {
            waiting[depth - 1]
        } else {
            now
        }
    }

    /// Decides that the last move stops: its settling time (R6).
    fn stop_last(&mut self) -> Result<(), ArmFault> {
        let Some(last) = self.recs.last() else {
            return Ok(());
        };
        if last.decided {
            return Ok(());
        }
        let rec = last.clone();
        let t = self.settle_time(&rec)?;
        let r = self.recs.last_mut().expect("checked above");
        r.decided = true;
        r.blends = false;
        r.settle = t;
        Ok(())
    }

    /// When the arm has stopped and settled after the last move [s] (0 before any move).
    fn free_at(&self) -> f64 {
        self.recs.last().map_or(0.0, |r| r.finish + r.settle)
    }
}

impl Arm for SimArm {
    fn name(&self) -> &str {
        self.model.name()
    }

    fn axes(&self) -> usize {
        self.model.dof()
    }

    fn prismatic(&self) -> Vec<bool> {
        self.model
            .joints()
            .iter()
            .map(|j| j.kind == JointKind::Prismatic)
            .collect()
    }

    fn queue(&mut self, now: f64, cmd: &MoveCommand) -> Result<Queued, ArmFault> {
        if !(now.is_finite() && now >= 0.0) {
            return Err(fault_setting("time", now, "must be finite and >= 0 [s]"));
        }
        let s = &cmd.settings;
        let end = check_settings(s, cmd.fly, cmd.kind)?;
        let label = Self::label(cmd);
        let kin = self.kin(&s.base, &s.tool);
        let fr = Frames {
            base: s.base,
            tool: s.tool,
            uframe: s.uframe,
        };
        let qi = self.current().to_vec();
        let (seg, joint, qf, linear, cart) = self.plan_segment(cmd, &kin, &fr, &qi, &label)?;
        // the motion layer checks and certifies a move on the control period's grid
        let longest = soave_motion::cartesian::MAX_GRID_POINTS as f64 * self.period;
        if seg.duration() > longest {
            return Err(ArmFault::new(
                CODE_SETTING,
                format!(
                    "the move to {label} would last {:.6e} s, more than the {longest:.0} s ({} control periods) a move may take: raise the overrides (speed {}, acceleration {}, deceleration {})",
                    seg.duration(),
                    soave_motion::cartesian::MAX_GRID_POINTS,
                    percent(s.speed_override),
                    percent(s.acc_override),
                    percent(s.dec_override)
                ),
            ));
        }
        let mut rec = Rec {
            label,
            seg,
            joint,
            end: match end {
                // the constant-speed Cartesian blend exists between linear moves only
                End::FlyDistance { distance }
                    if cmd.settings.fly_type == FlyType::Cart && linear.is_some() =>
                {
                    End::FlyCartesian { distance }
                }
                e => e,
            },
            linear,
            qf,
            frames: fr,
            kin,
            settle_spec: Settle {
                term: s.term_type,
                tol_fine: s.tol_fine,
                tol_coarse: s.tol_coarse,
                tol_jnt_fine: s.tol_jnt_fine,
                tol_jnt_coarse: s.tol_jnt_coarse,
                tol_tout: s.tol_tout,
            },
            start: 0.0,
            finish: 0.0,
            decided: !end.blends(),
            blends: false,
            settle: 0.0,
            plan: None,
            uniform: None,
            line: cmd.line,
            kind: cmd.kind,
            cart,
            deviation: None,
            fallback: None,
            uniform_failure: None,
            topp: None,
            in_chain: None,
            chain_use: None,
        };
        let topp_asked = self.time_optimal || s.spd_opt == SpdOpt::Topp;
        if topp_asked {
            let speed = rec.cart.as_ref().map(|_| {
                cartesian_options(s, self.period, self.cart_acc)
                    .limits
                    .max_linear_velocity
            });
            rec.topp = self.topp_limits(s).ok().map(|l| (l, speed));
        }
        let queued = self.room_at(now, s.queue_depth);
        let index = self.recs.len();
        // Rule 3: blend into this move when the previous one flies and this one is queued by
        // its fly start, and the blend the planner makes starts no earlier than the queueing.
        let mut blended: Option<(Arc<Motion>, f64, usize)> = None;
        if let Some(prev) = self.recs.last() {
            if !prev.decided && queued <= Self::fly_start(prev) + TIME_EPS {
                let chain = self.chains.last().expect("a move belongs to a chain");
                let plan = |first: usize| {
                    self.chain_program(first, Some(&rec))
                        .and_then(|p| p.plan())
                        .map_err(|e| motion_fault(&rec.label, &e))
                };
                // Blends interact only through the moves they share: a move that its blends
                // leave as planned alone (no derated ramp, no slowdown for a blend; a slowdown
                // for its own limits does not depend on its neighbours) cuts the chain, and the
                // chain from the latest such move on, planned alone, gives the times that the
                // whole chain would, provided that move stays untouched by the new blend. So
                // the cut is tried first and the whole chain planned again only without one.
                let cut = (chain.first + 1..index).rev().find(|&k| {
                    self.recs[k].plan.as_ref().is_none_or(PlanRef::untouched)
                        && !self.fly_cart_into(k)
                });
                let mut attempt = None;
                if let Some(c) = cut {
                    let m = plan(c)?;
                    if !touched(&m, 0) {
                        attempt = Some((m, self.recs[c].start, c));
                    }
                }
                let (motion, t0, first) = match attempt {
                    Some(a) => a,
                    None => (plan(chain.first)?, chain.t0, chain.first),
                };
                // Accepted when the blend starts no earlier than the queueing and no move
                // that had started by then starts at another time (a blend that derates the
                // ramps of a short move can move its start: the past cannot change).
                let timing = motion.moves();
                let start = t0 + timing[index - first].start;
                let past_kept = (first..index).all(|k| {
                    let old = self.recs[k].start;
                    old > queued + TIME_EPS
                        || (t0 + timing[k - first].start - old).abs() <= TIME_EPS
                });
                if start >= queued - TIME_EPS && past_kept {
                    blended = Some((Arc::new(motion), t0, first));
                }
            }
        }
        if let Some((motion, t0, first)) = blended {
            let timing = motion.moves();
            let p = self.recs.last_mut().expect("checked above");
            p.decided = true;
            p.blends = true;
            for (k, m) in timing.iter().enumerate() {
                let r = if first + k < index {
                    &mut self.recs[first + k]
                } else {
                    &mut rec
                };
                r.start = t0 + m.start;
                r.finish = t0 + m.end;
                r.plan = Some(PlanRef {
                    motion: Arc::clone(&motion),
                    t0,
                    k,
                });
            }
            let chain = self.chains.last_mut().expect("checked above");
            chain.last = index;
            let first = chain.first;
            if !end.blends() && topp_asked {
                self.time_chain(first, &mut rec, queued);
            }
        } else {
            let topp = self.time_optimal || s.spd_opt == SpdOpt::Topp;
            let asks = topp && matches!(rec.end, End::Fine);
            match self.plan_alone(&mut rec, &qi, s) {
                Ok(()) if asks => {
                    // a move TOPP cannot time runs with the uniform timing, which worked
                    if let Err(reason) = self.time_optimally(&mut rec, &qi, s, false) {
                        rec.fallback = Some(reason);
                    }
                }
                Ok(()) => {}
                Err(fault) if asks => {
                    // the uniform timing cannot hold the limits: TOPP's may, and it was asked
                    if let Err(reason) = self.time_optimally(&mut rec, &qi, s, true) {
                        return Err(ArmFault::new(
                            fault.code,
                            format!(
                                "{}; its time-optimal timing fails too: {reason}",
                                fault.message
                            ),
                        ));
                    }
                    rec.uniform_failure = Some(fault.message);
                }
                Err(fault) => return Err(fault),
            }
            self.stop_last()?;
            let prev_finish = self.recs.last().map_or(0.0, |r| r.finish);
            let start = queued.max(self.free_at());
            if start > prev_finish {
                self.steps.push(Step::Dwell(start - prev_finish));
            }
            rec.start = start;
            rec.finish = start + rec.seg.duration();
            self.chains.push(Chain {
                t0: start,
                first: index,
                last: index,
            });
        }
        if rec.decided {
            rec.settle = self.settle_time(&rec)?;
        }
        let resume_at = if cmd.advance || (end.blends() && topp_asked) {
            // a MOVEFLY that asks for TOPP looks ahead: its chain is timed as one path when
            // the move that ends it is queued
            queued
        } else if end.blends() {
            Self::fly_start(&rec).max(queued)
        } else {
            rec.finish + rec.settle
        };
        let q = Queued {
            index,
            resume_at,
            start: rec.start,
            end: rec.finish,
        };
        self.steps.push(Step::Move(index));
        // the planned Cartesian move was kept for TOPP only (and for a chain it may join)
        if !(topp_asked && end.blends()) {
            rec.cart = None;
            for r in self.recs.iter_mut().rev().take_while(|r| r.cart.is_some()) {
                r.cart = None;
            }
        }
        self.recs.push(rec);
        Ok(q)
    }

    fn joints_at(&mut self, t: f64) -> Result<Vec<f64>, ArmFault> {
        if t.is_nan() {
            return Err(fault_setting("time", t, "must be a number [s]"));
        }
        // the last move started by t: in a blend, the later of the two, whose plan holds it
        let k = self.recs.partition_point(|r| r.start <= t);
        if k == 0 {
            return Ok(self.q0.clone());
        }
        let last = &self.recs[k - 1];
        if t >= last.finish {
            return Ok(last.qf.clone());
        }
        let r = match &last.plan {
            Some(p) => p.motion.eval(t - p.t0, &mut self.ws, &mut self.state),
            None => last.seg.eval(t - last.start, &mut self.ws, &mut self.state),
        };
        r.map_err(|e| motion_fault(&last.label, &e))?;
        Ok(self.state.q.clone())
    }

    fn pose_of(
        &self,
        q: &[f64],
        base: &Transform,
        tool: &Transform,
        uframe: &Transform,
    ) -> Result<(Transform, String), ArmFault> {
        let n = self.model.dof();
        if q.len() != n || q.iter().any(|v| !v.is_finite()) {
            return Err(fault_setting(
                "joint position",
                format!("{q:?}"),
                &format!("must be {n} finite values"),
            ));
        }
        for (name, t) in [("$BASE", base), ("$TOOL", tool), ("$UFRAME", uframe)] {
            check_frame(name, t)?;
        }
        let mut m = (*self.model).clone();
        m.set_base(*base);
        m.set_tool(*tool);
        let world = soave_robot::tool_pose(&m, q).map_err(|e| robot_fault("joints", &e))?;
        let config = if m.analytic_ik().is_some() {
            soave_robot::configuration_of(&m, q)
                .map_err(|e| robot_fault("joints", &e))?
                .to_string()
        } else {
            String::new()
        };
        Ok((uframe.inverse() * world, config))
    }

    fn joints_of(
        &self,
        pose: &Transform,
        config: &str,
        near: &[f64],
        base: &Transform,
        tool: &Transform,
        uframe: &Transform,
    ) -> Result<Vec<f64>, ArmFault> {
        let label = format!("the position {} in $UFRAME", fmt_pose(pose));
        for (name, t) in [("$BASE", base), ("$TOOL", tool), ("$UFRAME", uframe)] {
            check_frame(name, t)?;
        }
        check_frame(&label, pose)?;
        let n = self.model.dof();
        if near.len() != n || near.iter().any(|v| !v.is_finite()) {
            return Err(fault_setting(
                "reference joints",
                format!("{near:?}"),
                &format!("must be {n} finite values"),
            ));
        }
        let c = parse_config(config, &label)?;
        let mut m = (*self.model).clone();
        m.set_base(*base);
        m.set_tool(*tool);
        Self::ik(&m, &(uframe * pose), c.as_ref(), near, &label)
    }

    fn idle_at(&mut self, now: f64) -> Result<f64, ArmFault> {
        if now.is_nan() {
            return Err(fault_setting("time", now, "must be a number [s]"));
        }
        self.stop_last()?;
        Ok(now.max(self.free_at()))
    }

    fn finish(&mut self) -> Result<ArmRecord, ArmFault> {
        self.stop_last()?;
        if self.recs.is_empty() {
            return Ok(ArmRecord {
                motion: None,
                moves: Vec::new(),
            });
        }
        let label = |i: usize| self.recs[i].label.clone();
        let mut p = Program::with_shared_model(Arc::clone(&self.model), &self.q0)
            .map_err(|e| motion_fault("the program", &e))?;
        p.set_period(self.period)
            .map_err(|e| motion_fault("the program", &e))?;
        let mut step_of = vec![0; self.recs.len()];
        for step in &self.steps {
            match *step {
                Step::Dwell(d) => {
                    p.dwell(d).map_err(|e| motion_fault("a pause", &e))?;
                }
                Step::Move(i) => {
                    let r = &self.recs[i];
                    step_of[i] = match &r.in_chain {
                        // a chain timed by TOPP is one segment, added at its first move
                        Some(c) if c.k > 0 => step_of[i - 1],
                        Some(c) => p
                            .push(Box::new(Shared(Arc::clone(&c.seg))), End::Fine)
                            .map_err(|e| motion_fault(&label(i), &e))?,
                        None => {
                            let end = if r.blends { r.end } else { End::Fine };
                            Self::add(&mut p, r, end).map_err(|e| motion_fault(&label(i), &e))?
                        }
                    };
                }
            }
        }
        let last = self.recs.last().expect("checked above");
        if last.settle > 0.0 {
            p.dwell(last.settle)
                .map_err(|e| motion_fault("the settling", &e))?;
        }
        let motion = p.plan().map_err(|e| match &e {
            soave_motion::Error::Move { index, .. } => {
                let i = step_of.iter().position(|s| s == index);
                motion_fault(&i.map_or("a pause".into(), label), &e)
            }
            _ => motion_fault("the program", &e),
        })?;
        let timing = motion.moves();
        let moves = step_of
            .iter()
            .zip(&self.recs)
            .map(|(&s, r)| match &r.in_chain {
                Some(c) => MoveSpan {
                    start: timing[s].start + c.span.0,
                    end: timing[s].start + c.span.1,
                },
                None => MoveSpan {
                    start: timing[s].start,
                    end: timing[s].end,
                },
            })
            .collect();
        Ok(ArmRecord {
            motion: Some(motion),
            moves,
        })
    }
}
