//! The boundary between the language and the motion layer: what the interpreter asks of an arm.
//!
//! The interpreter ([`crate::run`]) evaluates a motion statement into a [`MoveCommand`]: the
//! destination in SI units (m, rad) and in the frames in force, and every modal motion variable
//! sampled when the statement executes, with its `WITH` overrides applied (spec §10 rule 7).
//! The arm queues the move on its motion layer and answers when the interpreter may go on
//! (spec §10 rules 1–5). The arm knows no PDL2 syntax; the interpreter plans no motion.
//!
//! Units: lengths in metres, angles in radians, times in seconds, overrides in percent. The
//! interpreter converts the language's millimetres and degrees at this boundary (a `JOINTPOS`
//! holds degrees for a revolute joint and millimetres for a prismatic one: see
//! [`Arm::prismatic`]).

use soave_robot::Transform;

/// The trajectory of a move (`$MOVE_TYPE` or the statement's keyword); in `timeline.json` the
/// `type` of a move event: `"joint"`, `"linear"` or `"circular"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum MoveKind {
    /// A joint move: all joints start and stop together.
    Joint,
    /// A straight line of the tool centre point.
    Linear,
    /// A circular arc of the tool centre point through a via point.
    Circular,
}

/// A destination as a value of the language.
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// A `JOINTPOS` or `{…}` aggregate: one value per axis [rad or m].
    Joints(Vec<f64>),
    /// A `POSITION`: the tool centre point's pose in the user frame (`$UFRAME`) and the
    /// configuration string (`'S E W T1:n …'`; empty = the solution nearest the current joints).
    Pose {
        /// The pose (metres, rotation).
        pose: Transform,
        /// The configuration string as written in the language.
        config: String,
    },
}

/// The frame a relative move is expressed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RelFrame {
    /// The tool frame (`IN TOOL`).
    Tool,
    /// The base frame (`IN BASE`).
    Base,
    /// The user frame (`IN UFRAME`).
    User,
}

/// Where a move goes (spec §6), resolved to values.
#[derive(Debug, Clone, PartialEq)]
pub enum Destination {
    /// `TO e`.
    To(Target),
    /// `CIRCULAR TO e VIA v`.
    Circular {
        /// The point the arc passes through.
        via: Target,
        /// The end of the arc.
        to: Target,
    },
    /// `NEAR e BY d`: the target backed off by `distance` [m] along the tool's approach axis
    /// (sign as docs/pdl2.md decides).
    Near {
        /// The target.
        target: Target,
        /// The distance [m].
        distance: f64,
    },
    /// `AWAY d`: the current pose backed off by `distance` [m] along the approach axis.
    Away {
        /// The distance [m].
        distance: f64,
    },
    /// `RELATIVE v IN frame`: the tool centre point translated by `by` [m].
    Relative {
        /// The translation [m].
        by: [f64; 3],
        /// The frame `by` is expressed in.
        frame: RelFrame,
    },
    /// `ABOUT v BY a IN frame`: the tool rotated by `angle` [rad] about the axis `axis`
    /// (through the tool centre point).
    About {
        /// The axis (not necessarily unit length; never zero: the interpreter refuses that).
        axis: [f64; 3],
        /// The angle [rad].
        angle: f64,
        /// The frame `axis` is expressed in.
        frame: RelFrame,
    },
}

/// `$TERM_TYPE`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TermType {
    /// FINE: tool within `$TOL_FINE`.
    Fine,
    /// COARSE: tool within `$TOL_COARSE`.
    Coarse,
    /// NOSETTLE: the trajectory has finished.
    NoSettle,
    /// JNT_FINE: every joint within `$TOL_JNT_FINE`.
    JntFine,
    /// JNT_COARSE: every joint within `$TOL_JNT_COARSE`.
    JntCoarse,
}

/// `$FLY_TYPE`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlyType {
    /// FLY_NORM: blend during the deceleration, `$FLY_PER` % of it.
    Norm,
    /// FLY_CART: keep the tool speed constant; the zone from `$FLY_TRAJ`.
    Cart,
}

/// `$FLY_TRAJ`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlyTraj {
    /// FLY_TOL: deviation at most `$FLY_DIST`.
    Tol,
    /// FLY_PASS: through the point.
    Pass,
    /// FLY_AUTO: automatic.
    Auto,
    /// FLY_FROM: start `$FLY_DIST` before the point.
    From,
}

/// `$SPD_OPT`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpdOpt {
    /// SPD_CONST: the slower of position and orientation sets the duration.
    Const,
    /// SPD_LIN: the linear speed `$LIN_SPD` sets it.
    Lin,
    /// SPD_JNT: the joints set it.
    Jnt,
    /// SPD_ROT: the rotational speed `$ROT_SPD` sets it.
    Rot,
    /// SPD_TOPP (soave's own value): a move that stops is timed by the time-optimal
    /// parameterization of its path (a joint move's line, a linear or circular move's own path
    /// with its TCP speed at most `$LIN_SPD`), as `soave run --time-optimal` times every such
    /// move; a move TOPP cannot time keeps the SPD_CONST timing and is reported.
    Topp,
}

/// `$ORNT_TYPE`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OrntType {
    /// RS_WORLD: axis-angle from start to target in the world.
    RsWorld,
    /// RS_TRAJ: fixed relative to the path.
    RsTraj,
    /// EUL_WORLD: Euler angles interpolated.
    EulWorld,
    /// WRIST_JNT: the wrist joints interpolated.
    WristJnt,
}

/// The modal motion variables (spec §7) as they stand when the statement executes, `WITH`
/// overrides applied, in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct MoveSettings {
    /// `$TERM_TYPE`.
    pub term_type: TermType,
    /// `$TOL_FINE` [m].
    pub tol_fine: f64,
    /// `$TOL_COARSE` [m].
    pub tol_coarse: f64,
    /// `$TOL_JNT_FINE` [rad].
    pub tol_jnt_fine: f64,
    /// `$TOL_JNT_COARSE` [rad].
    pub tol_jnt_coarse: f64,
    /// `$TOL_TOUT` [s]: settling longer than this is R6.
    pub tol_tout: f64,
    /// `$FLY_TYPE`.
    pub fly_type: FlyType,
    /// `$FLY_TRAJ`.
    pub fly_traj: FlyTraj,
    /// `$FLY_PER` [%].
    pub fly_per: f64,
    /// `$FLY_DIST` [m] (≤ 0: no fly, spec §10 rule 8).
    pub fly_dist: f64,
    /// `$SPD_OPT`.
    pub spd_opt: SpdOpt,
    /// `$LIN_SPD` [m/s].
    pub lin_spd: f64,
    /// `$ROT_SPD` [rad/s].
    pub rot_spd: f64,
    /// `$ORNT_TYPE`.
    pub ornt_type: OrntType,
    /// The speed override [%]: `$GEN_OVR · $ARM_OVR · $PROG_SPD_OVR · $ARM_SPD_OVR`, each as a
    /// fraction, times 100 (spec §10 rule 10).
    pub speed_override: f64,
    /// `$PROG_ACC_OVR · $ARM_ACC_OVR` [%].
    pub acc_override: f64,
    /// `$PROG_DEC_OVR · $ARM_DEC_OVR` [%].
    pub dec_override: f64,
    /// `$BASE`: the arm's base in the world.
    pub base: Transform,
    /// `$TOOL`: the tool centre point on the flange.
    pub tool: Transform,
    /// `$UFRAME`: the user frame in the world; `Target::Pose` values are in it.
    pub uframe: Transform,
    /// `$NUM_MB_AHEAD`: how many moves may wait in the queue before a MOVE blocks.
    pub queue_depth: usize,
}

/// One motion statement, evaluated.
#[derive(Debug, Clone, PartialEq)]
pub struct MoveCommand {
    /// The arm (1-based).
    pub arm: u32,
    /// Joint, linear or circular.
    pub kind: MoveKind,
    /// Where to.
    pub dest: Destination,
    /// `MOVEFLY`: blend into the next move when it is queued in time.
    pub fly: bool,
    /// `ADVANCE`: the interpreter goes on at once.
    pub advance: bool,
    /// The modal variables in force for this move.
    pub settings: MoveSettings,
    /// The destination variable's name as written (`riposo`), or `None` for an expression.
    pub target_name: Option<String>,
    /// The statement's line (1-based), for the arm's own messages.
    pub line: u32,
}

/// The arm's answer to a queued move.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Queued {
    /// The move's index in the arm's program (0-based, in queueing order).
    pub index: usize,
    /// When the interpreter goes on [s] (spec §10 rules 1–5): at once for ADVANCE (or when the
    /// queue has room), at the fly-start point for MOVEFLY without ADVANCE, after the move and
    /// its settling otherwise.
    pub resume_at: f64,
    /// When the move starts [s], as planned so far.
    pub start: f64,
    /// When the move ends [s], as planned so far (a later blend may end it earlier).
    pub end: f64,
}

/// The start and end [s] of one move in the final plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoveSpan {
    /// When the move starts [s].
    pub start: f64,
    /// When it ends (at its blend's end when it blends into the next) [s].
    pub end: f64,
}

/// What the arm did, once every move has finished.
#[derive(Debug, Clone)]
pub struct ArmRecord {
    /// The whole planned joint trajectory with its certificate (`None` when nothing moved).
    pub motion: Option<soave_motion::Motion>,
    /// One entry per queued move, in queueing order.
    pub moves: Vec<MoveSpan>,
}

/// A failure of the arm: a runtime code of spec §12 (`R4` unreachable, `R6` settle timeout)
/// and a message; the interpreter adds the statement's place.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmFault {
    /// The runtime code (`"R4"`, `"R6"`).
    pub code: &'static str,
    /// What went wrong, naming the value.
    pub message: String,
}

impl ArmFault {
    /// A fault with its code and message.
    #[must_use]
    pub fn new(code: &'static str, message: impl Into<String>) -> Self {
        Self {
            code,
            message: message.into(),
        }
    }
}

/// What the interpreter asks of one simulated arm.
pub trait Arm {
    /// The robot's name (for the summary).
    fn name(&self) -> &str;
    /// The number of axes.
    fn axes(&self) -> usize;
    /// Per axis: whether it is prismatic (its `JOINTPOS` values are mm, not degrees).
    fn prismatic(&self) -> Vec<bool>;
    /// Queues a move issued at simulated time `now` [s].
    ///
    /// # Errors
    /// [`ArmFault`] when the destination cannot be reached (R4) or settling times out (R6).
    fn queue(&mut self, now: f64, command: &MoveCommand) -> Result<Queued, ArmFault>;
    /// The joints [rad or m] at time `t` as planned so far (the last target after the last move).
    ///
    /// # Errors
    /// [`ArmFault`] when the plan cannot be evaluated.
    fn joints_at(&mut self, t: f64) -> Result<Vec<f64>, ArmFault>;
    /// The tool centre point's pose in `uframe` for joints `q`, with `base` and `tool`
    /// (`uframe : p = base : FK(q) : tool`), and the configuration string of `q`.
    ///
    /// # Errors
    /// [`ArmFault`] for a joint vector of the wrong length or not finite.
    fn pose_of(
        &self,
        q: &[f64],
        base: &Transform,
        tool: &Transform,
        uframe: &Transform,
    ) -> Result<(Transform, String), ArmFault>;
    /// The joints that put the tool centre point at `pose` (in `uframe`), with the
    /// configuration `config` (empty: the solution nearest `near`).
    ///
    /// # Errors
    /// R4 when no solution exists or it leaves the joint limits.
    #[allow(clippy::too_many_arguments)]
    fn joints_of(
        &self,
        pose: &Transform,
        config: &str,
        near: &[f64],
        base: &Transform,
        tool: &Transform,
        uframe: &Transform,
    ) -> Result<Vec<f64>, ArmFault>;
    /// The time [s] at which every queued move has finished and settled, given that the
    /// interpreter stands at `now` (at `END`, spec §10 rule 12).
    ///
    /// # Errors
    /// [`ArmFault`] as for [`Arm::queue`].
    fn idle_at(&mut self, now: f64) -> Result<f64, ArmFault>;
    /// Plans what was queued into one trajectory and gives the record of every move.
    ///
    /// # Errors
    /// [`ArmFault`] when the final plan fails.
    fn finish(&mut self) -> Result<ArmRecord, ArmFault>;
}
