# Type stubs of the native module soave._soave. Each area keeps its own section.
import os
from typing import Any, Optional, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

class SoaveError(ValueError): ...
class InvalidInputError(SoaveError): ...
class InfeasibleError(SoaveError): ...

FloatArray = npt.NDArray[np.float64]
# Any real array-like: numpy arrays of any float, integer or bool dtype and any strides, lists,
# tuples and numbers (a number or 0-d array where one value is meant).
ArrayLike = Union[float, FloatArray, npt.ArrayLike]

class Plan:
    """An exact trajectory of one axis."""
    @property
    def duration(self) -> float: ...
    @property
    def start_time(self) -> float: ...
    @property
    def end_time(self) -> float: ...
    @property
    def law(self) -> str: ...
    @property
    def info(self) -> dict[str, float]: ...
    @property
    def peaks(self) -> dict[str, Union[float, bool]]: ...
    @overload
    def eval(self, t: float) -> tuple[float, float, float, float]: ...
    @overload
    def eval(self, t: ArrayLike) -> FloatArray: ...
    def sample(self, period: float = 0.002) -> dict[str, FloatArray]: ...
    def piecewise(self) -> Optional[tuple[FloatArray, FloatArray]]: ...

class MultiPlan:
    """Several axes on one clock."""
    @property
    def duration(self) -> float: ...
    @property
    def axes(self) -> int: ...
    @property
    def law(self) -> str: ...
    @property
    def governing(self) -> Optional[int]: ...
    @property
    def peaks(self) -> dict[str, FloatArray]: ...
    def axis(self, i: int) -> Plan: ...
    def eval(self, t: ArrayLike) -> FloatArray:
        """As Plan.eval: a number gives (axes, 4), n times give (n, axes, 4)."""
    def sample(self, period: float = 0.002) -> dict[str, FloatArray]: ...

def sample_count(duration: float, period: float = 0.002) -> int: ...
def set_threads(n: int) -> None:
    """Most parts soave's large computations split into, run on one shared pool (1: none beyond the caller's)."""

def threads() -> int:
    """Most threads soave's large computations may use (default: available cores, at most 8)."""

# --- Part I: timing laws ---
# Positions in rad (or the joint's unit), times in s; velocities, accelerations, jerks per s^n.
# Law names: "cubic", "quintic", "harmonic", "cycloidal", "trapezoid", "double_s" ("double-s").

def cubic(qi: float, qf: float, duration: float, vi: float = 0.0, vf: float = 0.0) -> Plan:
    """Cubic from (qi, vi) to (qf, vf) in duration [s]; info holds a0..a3."""

def quintic(
    qi: float, qf: float, duration: float, vi: float = 0.0, vf: float = 0.0, ai: float = 0.0, af: float = 0.0
) -> Plan:
    """Quintic from (qi, vi, ai) to (qf, vf, af) in duration [s]; info holds a0..a5."""

def harmonic(qi: float, qf: float, duration: float) -> Plan:
    """Harmonic law, rest to rest, in duration [s]."""

def cycloidal(qi: float, qf: float, duration: float) -> Plan:
    """Cycloidal law, rest to rest, in duration [s]."""

def trapezoid(
    qi: float,
    qf: float,
    duration: Optional[float] = None,
    acceleration_time: Optional[float] = None,
    cruise_velocity: Optional[float] = None,
    acceleration: Optional[float] = None,
    max_velocity: Optional[float] = None,
    max_acceleration: Optional[float] = None,
) -> Plan:
    """Trapezoidal velocity: duration with one of acceleration_time [s], cruise_velocity
    [rad/s, magnitude], acceleration [rad/s^2, magnitude]; or max_velocity and max_acceleration
    for the minimum time (with duration: a profile of that duration within the limits).
    info holds ta, vv, a, duration, cruise_time."""

def double_s(
    qi: float,
    qf: float,
    max_velocity: float,
    max_acceleration: float,
    max_jerk: float,
    vi: float = 0.0,
    vf: float = 0.0,
    duration: Optional[float] = None,
) -> Plan:
    """Jerk-limited double S at minimum time (or of the given duration, rest to rest); info holds
    t_j1, t_a, t_v, t_d, t_j2 [s], duration, cruise_velocity, peak_velocity, peak_acceleration."""

def normalized(law: str, tau: Union[float, FloatArray]) -> FloatArray:
    """sigma, sigma', sigma'', sigma''' of a fixed-shape law at tau in [0, 1]: shape (n, 4)."""

def normalized_peaks(law: str) -> dict[str, float]:
    """velocity, velocity_at, acceleration, acceleration_at, jerk, jerk_at of sigma."""

def min_duration(
    law: str, displacement: float, max_velocity: float, max_acceleration: float, max_jerk: Optional[float] = None
) -> dict[str, Any]:
    """duration [s], bound (e.g. "velocity", "velocity+acceleration", "none") and the
    velocity_candidate, acceleration_candidate, jerk_candidate durations [s]."""

def plan_joints(
    law: str,
    qi: npt.ArrayLike,
    qf: npt.ArrayLike,
    max_velocity: npt.ArrayLike,
    max_acceleration: npt.ArrayLike,
    max_jerk: Optional[npt.ArrayLike] = None,
    duration: Optional[float] = None,
) -> MultiPlan:
    """Coordinated joints sharing the largest single-joint minimum time (or duration [s]);
    MultiPlan.governing names the joint that sets it."""

def synchronize(
    law: str,
    qi: npt.ArrayLike,
    qf: npt.ArrayLike,
    max_velocity: npt.ArrayLike,
    max_acceleration: npt.ArrayLike,
    max_jerk: Optional[npt.ArrayLike] = None,
    duration: Optional[float] = None,
) -> dict[str, Any]:
    """As plan_joints, with what set the duration: plan, duration [s], governing,
    min_durations (array [s]); trapezoid: acceleration_times, shared_acceleration_time."""

# --- Part II: interpolation through points ---
# q of shape (n,) gives a Plan, (n, m) a MultiPlan of m joints on one clock. t is in seconds;
# t=None derives the times from vmax [unit/s] and amax [unit/s²] (scalars or one per joint).

def polynomial_through(
    t: Optional[ArrayLike], q: ArrayLike, *, vmax: Optional[ArrayLike] = None, amax: Optional[ArrayLike] = None
) -> Union[Plan, MultiPlan]:
    """The polynomial of degree n-1 through n points (Newton form, no matrix inverse); a Plan's
    info has "condition" (2-norm, Vandermonde on t) and "ill_conditioned" (1.0 above 1e8)."""

def hermite(
    t: Optional[ArrayLike],
    q: ArrayLike,
    v: Optional[ArrayLike] = None,
    *,
    vmax: Optional[ArrayLike] = None,
    amax: Optional[ArrayLike] = None,
) -> Union[Plan, MultiPlan]:
    """Piecewise cubics with velocities v [unit/s] at the points (None: the lecture's heuristic)."""

def cubic_spline(
    t: Optional[ArrayLike],
    q: ArrayLike,
    bc: str = "clamped",
    start: Optional[ArrayLike] = None,
    end: Optional[ArrayLike] = None,
    *,
    vmax: Optional[ArrayLike] = None,
    amax: Optional[ArrayLike] = None,
) -> Union[Plan, MultiPlan]:
    """C² cubic spline in O(n); bc "clamped" (start/end velocities, default 0), "natural",
    "periodic" (q[0] == q[-1]) or "acceleration" (start/end accelerations)."""

def parabolic_blends(
    t: Optional[ArrayLike],
    q: ArrayLike,
    *,
    durations: Optional[ArrayLike] = None,
    accelerations: Optional[ArrayLike] = None,
    vmax: Optional[ArrayLike] = None,
    amax: Optional[ArrayLike] = None,
) -> Union[Plan, MultiPlan]:
    """Linear segments with parabolic blends (durations [s] or acceleration magnitudes
    [unit/s²], one or one per point); passes near the via points; limits checked when given."""

def overlapped_trapezoids(
    q: ArrayLike, vmax: ArrayLike, amax: ArrayLike, overlap: Optional[ArrayLike] = None
) -> Union[Plan, MultiPlan]:
    """Chained minimum-time trapezoids, each starting `overlap` [s] before the previous ends
    (None: chosen from the limits), superposed; starts at t = 0."""

def vandermonde_condition(t: ArrayLike) -> float:
    """2-norm condition number of T[i][j] = t_i^j (one-sided Jacobi SVD)."""

def heuristic_velocities(t: ArrayLike, q: ArrayLike) -> FloatArray:
    """The lecture's heuristic velocities [unit/s] at the points."""

def eval_sorted(plan: Union[Plan, MultiPlan], t: ArrayLike, derivatives: int = 2) -> FloatArray:
    """Position and derivatives up to `derivatives` (0..3) at t [s] with a piece cursor (fastest
    for increasing t): shape (n, d+1) for a Plan, (n, axes, d+1) for a MultiPlan."""

# --- Part III: operational space ---

class Path:
    """A path in space by arc length s [m]."""
    @staticmethod
    def segment(start: ArrayLike, end: ArrayLike) -> Path: ...
    @staticmethod
    def arc_through(start: ArrayLike, via: ArrayLike, end: ArrayLike) -> Path: ...
    @staticmethod
    def circle_through(start: ArrayLike, via: ArrayLike, other: ArrayLike) -> Path: ...
    @staticmethod
    def arc(centre: ArrayLike, start: ArrayLike, axis: ArrayLike, angle: float) -> Path: ...
    @staticmethod
    def circle(centre: ArrayLike, start: ArrayLike, axis: ArrayLike) -> Path: ...
    @staticmethod
    def rounded(
        points: ArrayLike,
        radius: Optional[float] = None,
        tolerance: Optional[float] = None,
        zone: Optional[float] = None,
    ) -> Path: ...
    @property
    def kind(self) -> str: ...
    @property
    def length(self) -> float: ...
    @property
    def max_curvature(self) -> float: ...
    @property
    def start(self) -> FloatArray: ...
    @property
    def end(self) -> FloatArray: ...
    def point(self, s: float) -> dict[str, Any]: ...
    def frenet(self, s: float) -> Optional[FloatArray]: ...
    def positions(self, s: ArrayLike) -> FloatArray: ...
    def tangents(self, s: ArrayLike) -> FloatArray: ...

class Orientation:
    """An orientation law between two frames by an angle parameter u [rad]."""
    @staticmethod
    def euler(start: ArrayLike, end: ArrayLike, convention: str = "zyz") -> Orientation: ...
    @staticmethod
    def axis_angle(start: ArrayLike, end: ArrayLike) -> Orientation: ...
    @staticmethod
    def about_axis(start: ArrayLike, axis: ArrayLike, angle: float) -> Orientation: ...
    @staticmethod
    def slerp(start: ArrayLike, end: ArrayLike) -> Orientation: ...
    @property
    def kind(self) -> str: ...
    @property
    def angle(self) -> float: ...
    def at(self, u: float, udot: float = 0.0, uddot: float = 0.0) -> dict[str, FloatArray]: ...

class TimedPath:
    """A path driven by a timing law on its arc length."""
    def __init__(self, path: Path, plan: Plan) -> None: ...
    @staticmethod
    def min_time(
        path: Path, vmax: float, amax: float, law: str = "trapezoid", jmax: Optional[float] = None
    ) -> TimedPath: ...
    @property
    def duration(self) -> float: ...
    @property
    def peaks(self) -> dict[str, float]: ...
    @property
    def law(self) -> Optional[Plan]: ...
    def eval(self, t: Union[float, FloatArray]) -> dict[str, Any]: ...

class PoseTrajectory:
    """Position and orientation timed together."""
    @staticmethod
    def min_time(
        path: Path,
        orientation: Orientation,
        vmax: float,
        amax: float,
        wmax: float,
        alphamax: float,
        law: str = "trapezoid",
        jmax: Optional[float] = None,
    ) -> PoseTrajectory: ...
    @staticmethod
    def from_normalized(path: Path, orientation: Orientation, plan: Plan) -> PoseTrajectory: ...
    @property
    def duration(self) -> float: ...
    @property
    def governing(self) -> str: ...
    @property
    def peaks(self) -> dict[str, float]: ...
    def eval(self, t: float) -> dict[str, Any]: ...
    def sample(self, period: float = 0.002) -> dict[str, FloatArray]: ...

def euler_to_matrix(angles: ArrayLike, convention: str = "zyz") -> FloatArray: ...
def matrix_to_euler(rotation: ArrayLike, convention: str = "zyz") -> FloatArray: ...
def axis_angle(rotation: ArrayLike) -> tuple[FloatArray, float]: ...

# --- Robot models ---
PoseLike = Union[FloatArray, list[float], tuple[float, ...]]
"""A 4 x 4 homogeneous matrix, or [x, y, z, rx, ry, rz] (m; fixed-axis roll, pitch, yaw in rad)."""

DEFAULT_ROBOT: str

class Robot:
    """A serial arm (DH table, URDF or built in). Units: m, rad, s, N·m."""
    @staticmethod
    def builtin(name: str = "puma560") -> Robot:
        """A built-in arm: "puma560" (the default) or "ur5e"."""
    @staticmethod
    def builtin_names() -> list[str]: ...
    @staticmethod
    def from_urdf(source: str, tip: Optional[str] = None) -> Robot:
        """A URDF file path or document; `tip` names the chain's last link."""
    @staticmethod
    def from_dh(
        table: ArrayLike,
        convention: str = "standard",
        prismatic: Optional[list[bool]] = None,
        lower: Optional[ArrayLike] = None,
        upper: Optional[ArrayLike] = None,
        effort: Optional[ArrayLike] = None,
        masses: Optional[ArrayLike] = None,
        coms: Optional[ArrayLike] = None,
        inertias: Optional[ArrayLike] = None,
        name: str = "dh",
    ) -> Robot:
        """Rows a [m], alpha [rad], d [m], theta [rad]; "standard" or "modified" convention."""
    @property
    def name(self) -> str: ...
    @property
    def dof(self) -> int: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def joint_kinds(self) -> list[str]: ...
    @property
    def source(self) -> str: ...
    @property
    def analytic_ik(self) -> Optional[str]: ...
    @property
    def limits(self) -> dict[str, FloatArray]:
        """lower, upper [rad or m], velocity, acceleration, effort [N·m]; inf where unknown."""
    @property
    def masses(self) -> FloatArray: ...
    @property
    def base(self) -> FloatArray: ...
    @property
    def tool(self) -> FloatArray: ...
    def with_base(self, pose: PoseLike) -> Robot: ...
    def with_tool(self, pose: PoseLike) -> Robot: ...
    def with_gravity(self, g: ArrayLike) -> Robot: ...
    def fk(self, q: ArrayLike, frame: str = "tool") -> FloatArray:
        """World pose (4, 4) of the tool or the flange."""
    def body_poses(self, q: ArrayLike) -> FloatArray: ...
    def jacobian(self, q: ArrayLike) -> FloatArray:
        """(6, n): rows vx, vy, vz, wx, wy, wz at the tool point, world axes."""
    def manipulability(self, q: ArrayLike) -> dict[str, float]: ...
    def ik(self, pose: PoseLike, config: Optional[str] = None, near: Optional[ArrayLike] = None) -> FloatArray:
        """All closed-form solutions (k, 6); with config "S E W T1:1" or near=q the one solution."""
    def configurations(self, pose: PoseLike) -> list[str]: ...
    def configuration(self, q: ArrayLike) -> str: ...
    def ik_numeric(
        self, pose: PoseLike, q0: Optional[ArrayLike] = None, tolerance: float = 1e-10, restarts: int = 50, seed: int = 0x5EED
    ) -> dict[str, Any]: ...
    def rnea(
        self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, gravity: bool = True, friction: bool = True, armature: bool = True
    ) -> FloatArray:
        """Joint torques [N·m] by recursive Newton–Euler."""
    def gravity_torques(self, q: ArrayLike) -> FloatArray: ...
    def mass_matrix(self, q: ArrayLike, armature: bool = True) -> FloatArray: ...
    def torques(self, trajectory: MultiPlan, period: float = 0.002) -> dict[str, FloatArray]: ...
    def dynamic_scaling(
        self, trajectory: MultiPlan, torque_limits: Optional[ArrayLike] = None, period: float = 1e-3
    ) -> dict[str, Any]:
        """Smallest stretch r >= 1 keeping |tau| within the limits: factor, binding_joint,
        binding_time, ratios_before, ratios_after, checked_points, trajectory."""

# --- Motion programs ---

class Program:
    """A program of moves for one arm, starting at rest at q0 [rad]; planned into a Motion.

    Each move method returns the move's index; an error of a move names it ("move 2: ...") and
    leaves the program unchanged. Overrides are % (1..100) of the arm's limits.
    """
    def __init__(self, robot: Robot, q0: ArrayLike, period: float = 0.002) -> None: ...
    def __len__(self) -> int: ...
    @property
    def current(self) -> FloatArray:
        """The joints where the program stands after its last move [rad]."""
    def joint_to(
        self,
        q: ArrayLike,
        *,
        speed: float = 100.0,
        acceleration: float = 100.0,
        deceleration: float = 100.0,
        law: str = "trapezoid",
        jerk_time: Optional[float] = None,
        fly: Optional[float] = None,
        fly_distance: Optional[float] = None,
    ) -> int:
        """Joint move to q [rad]; law 'trapezoid' or 'double_s' (jerk = acceleration / jerk_time);
        fly: blend overlapping this % of the deceleration; fly_distance: blend keeping the tool
        within this distance [m] of the corner."""
    def joint_to_pose(
        self,
        pose: PoseLike,
        config: Optional[str] = None,
        *,
        speed: float = 100.0,
        acceleration: float = 100.0,
        deceleration: float = 100.0,
        law: str = "trapezoid",
        jerk_time: Optional[float] = None,
        fly: Optional[float] = None,
        fly_distance: Optional[float] = None,
    ) -> int:
        """Joint move to a tool pose: the IK solution with `config` ('S E W T1:1'), else the one
        nearest the current joints."""
    def linear_to(
        self,
        pose: PoseLike,
        *,
        linear_speed: float,
        linear_acceleration: float,
        angular_speed: float,
        angular_acceleration: float,
        law: str = "trapezoid",
        max_jerk: Optional[float] = None,
        orientation: str = "axis_angle",
        config: Optional[str] = None,
        fly: Optional[float] = None,
        fly_distance: Optional[float] = None,
        fly_cart: Optional[float] = None,
        time_optimal: bool = False,
        path_tolerance: float = 1e-5,
    ) -> int:
        """Linear move of the tool to a pose under the tool's limits [m/s, m/s^2, rad/s, rad/s^2];
        orientation 'axis_angle' or 'path_relative'; fly_cart [m]: Cartesian blend into a next
        linear move (rounded corner, TCP speed kept). time_optimal: the same path timed by TOPP
        under the arm's joint velocity, acceleration and effort limits and a TCP speed of at
        most linear_speed, its joint path fitted within path_tolerance [m, rad]; it stops at the
        target (no fly)."""
    def circular_to(
        self,
        via: ArrayLike,
        pose: PoseLike,
        *,
        linear_speed: float,
        linear_acceleration: float,
        angular_speed: float,
        angular_acceleration: float,
        law: str = "trapezoid",
        max_jerk: Optional[float] = None,
        orientation: str = "axis_angle",
        config: Optional[str] = None,
        fly: Optional[float] = None,
        fly_distance: Optional[float] = None,
        time_optimal: bool = False,
        path_tolerance: float = 1e-5,
    ) -> int:
        """Circular move of the tool through the point `via` [m] to a pose; options as linear_to."""
    @property
    def frames(self) -> dict[str, FloatArray]:
        """The frames in force for the next move: base, tool, uframe (4 x 4 each);
        uframe @ p = base @ FK(q) @ tool."""
    def set_frames(
        self,
        *,
        base: Optional[PoseLike] = None,
        tool: Optional[PoseLike] = None,
        uframe: Optional[PoseLike] = None,
    ) -> None:
        """Sets $BASE, $TOOL, $UFRAME for the moves added from now on (None keeps one)."""
    @property
    def current_pose(self) -> FloatArray:
        """The current tool's TCP where the program stands, in the current user frame (4 x 4)."""
    def move_to(self, pose: PoseLike, *, path: str = "joint", **options: Any) -> int:
        """Move to a pose in the user frame: path='joint' (nearest IK solution; joint_to's
        options) or path='linear' (linear_to's options); fly / fly_distance for either.
        time_optimal=True (here and in the relative moves) times the move by TOPP and stops at
        the target: a joint move along its straight joint line under the arm's velocity
        limits x speed, acceleration limits x min(acceleration, deceleration) and effort
        limits; a linear move as linear_to(time_optimal=True) (path_tolerance too)."""
    def translate(
        self, by: ArrayLike, frame: str = "base", *, path: str = "joint", **options: Any
    ) -> int:
        """Translates the TCP by `by` [m] in the axes of 'base', 'tool' or 'user'."""
    def rotate(
        self,
        axis: ArrayLike,
        angle: float,
        frame: str = "tool",
        *,
        path: str = "joint",
        **options: Any,
    ) -> int:
        """Rotates the tool by `angle` [rad] about `axis` (axes of `frame`) through the TCP."""
    def near(self, pose: PoseLike, distance: float, *, path: str = "joint", **options: Any) -> int:
        """Move to `pose` (user frame) backed off by `distance` [m] along its tool z."""
    def away(self, distance: float, *, path: str = "joint", **options: Any) -> int:
        """Backs the TCP off by `distance` [m] along the current tool z."""
    def time_optimal_chain(
        self,
        moves: list[dict[str, Any]],
        *,
        path_tolerance: float = 1e-5,
        corners: str = "cubic",
    ) -> dict[str, Any]:
        """A blended sequence timed by TOPP as one move: each dict a joint move {'q': joints}
        or a linear move {'pose': pose, linear_speed, linear_acceleration, angular_speed,
        angular_acceleration, (law, max_jerk, orientation, config)} or with 'via' a circular
        one (user frame); each but the last with 'fly' [% of half the shorter adjoining move]
        or 'fly_distance' [m, the TCP within it of the via point]; the corners rounded in joint
        space ('cubic': fastest, 'quintic': continuous in q''), one TOPP at rest at the ends
        under the arm's joint, effort and the lowest linear_speed's TCP limits. Returns index,
        duration, tcp_speed, moves [{kind, start, end, path_start, path_end, fit_deviation}],
        corners [{from, radius, start, end, joint_deviation, tcp_deviation, tcp_max_distance}]."""
    def dwell(self, seconds: float) -> int: ...
    def plan(self) -> Motion: ...

class Motion:
    """A planned program: one exact joint trajectory from rest to rest, with its certificate."""
    @property
    def duration(self) -> float: ...
    def __len__(self) -> int: ...
    def eval(self, t: float) -> dict[str, FloatArray]:
        """q, qd, qdd, jerk at t [s] (clamped)."""
    def tcp(self, t: float) -> tuple[FloatArray, FloatArray]:
        """Tool pose (4 x 4) and twist (linear [m/s], angular [rad/s]) at t [s]."""
    def sample(self, period: float = 0.002) -> dict[str, FloatArray]:
        """t (n,), q, qd, qdd, jerk (n, dof), tcp_position (n, 3), tcp_twist (n, 6)."""
    def moves(self) -> list[dict[str, Any]]:
        """index, kind, start, end [s] of each move."""
    def blends(self) -> list[dict[str, Any]]:
        """from, start, end [s] of each blend."""
    def slowed(self) -> list[dict[str, Any]]:
        """index, factor, for_limits, for_blends of each slowed move."""
    def unmade_blends(self) -> list[int]:
        """The moves that asked to fly but stop at their target (the blend was not made)."""
    def certificate(self) -> dict[str, Any]:
        """Per-joint peaks (peak_torque: a bound; torque_reached: reached at a point), position
        range, uses of the limits, torque_points, torque_boxes, torque_refinements."""
    def report(
        self,
        path: str | os.PathLike[str],
        *,
        period: float = 0.002,
        title: Optional[str] = None,
        source: Optional[str] = None,
        urdf: Optional[str | os.PathLike[str]] = None,
    ) -> str:
        """Writes the HTML report (3D arm, timeline, plots, moves) to path; returns the path."""

# Time-optimal path parameterization

class Topp:
    """The fastest timing s(t) along a spline through waypoints; exact between grid points."""
    @property
    def duration(self) -> float: ...
    @property
    def grid(self) -> FloatArray: ...
    @property
    def times(self) -> FloatArray: ...
    @property
    def path_speed(self) -> FloatArray: ...
    @property
    def velocity_peaks(self) -> FloatArray: ...
    @property
    def acceleration_peaks(self) -> FloatArray: ...
    @property
    def torque_range(self) -> Optional[tuple[FloatArray, FloatArray]]: ...
    @property
    def tcp_speed_peak(self) -> Optional[float]: ...
    @property
    def rounds(self) -> int: ...
    @property
    def stops(self) -> list[tuple[float, list[str]]]: ...
    def eval(self, t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """q, qd, qdd at t (clamped): (len(t), dof) each, or (dof,) for a number."""

class ToppJerk:
    """A jerk-limited timing along the same spline: the TOPP result smoothed by a moving
    average, every limit (the jerk included) certified between samples; at rest at both ends."""
    @property
    def duration(self) -> float: ...
    @property
    def topp_duration(self) -> float:
        """The plain TOPP result's duration under the same limits (duration / topp_duration - 1
        is what the jerk limit costs)."""
    @property
    def window(self) -> float:
        """The averaging window [s]."""
    @property
    def tightening(self) -> dict[str, float]:
        """Factors by which the velocity, acceleration, torque and tcp_speed limits of the
        smoothed TOPP solve were tightened everywhere (1 unless the local tightening did not
        settle)."""
    @property
    def local_tightening(self) -> list[tuple[float, float, float]]:
        """Where every limit of the smoothed TOPP solve was tightened: (s_from, s_to, factor)."""
    @property
    def speed_scale(self) -> float: ...
    @property
    def base(self) -> Topp:
        """The TOPP result that was smoothed."""
    @property
    def breaks(self) -> FloatArray: ...
    @property
    def velocity_peaks(self) -> FloatArray: ...
    @property
    def acceleration_peaks(self) -> FloatArray: ...
    @property
    def jerk_peaks(self) -> FloatArray: ...
    @property
    def torque_range(self) -> Optional[tuple[FloatArray, FloatArray]]: ...
    @property
    def tcp_speed_peak(self) -> Optional[float]: ...
    @property
    def rounds(self) -> int: ...
    @property
    def boxes(self) -> int: ...
    def eval(self, t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """q, qd, qdd, jerk at t (clamped): (len(t), dof) each, or (dof,) for a number."""

@overload
def topp(
    s: ArrayLike,
    q: ArrayLike,
    vmax: ArrayLike,
    amax: ArrayLike,
    *,
    vmin: Optional[ArrayLike] = None,
    amin: Optional[ArrayLike] = None,
    bc: str = "clamped",
    grid: Optional[int] = None,
    start_speed: float = 0.0,
    end_speed: float = 0.0,
    robot: Optional[Robot] = None,
    torque: Optional[ArrayLike | str] = None,
    torque_min: Optional[ArrayLike] = None,
    friction: bool = True,
    tcp_speed: Optional[float] = None,
    jerk: None = None,
    jerk_min: None = None,
) -> Topp: ...
@overload
def topp(
    s: ArrayLike,
    q: ArrayLike,
    vmax: ArrayLike,
    amax: ArrayLike,
    *,
    vmin: Optional[ArrayLike] = None,
    amin: Optional[ArrayLike] = None,
    bc: str = "clamped",
    grid: Optional[int] = None,
    start_speed: float = 0.0,
    end_speed: float = 0.0,
    robot: Optional[Robot] = None,
    torque: Optional[ArrayLike | str] = None,
    torque_min: Optional[ArrayLike] = None,
    friction: bool = True,
    tcp_speed: Optional[float] = None,
    jerk: ArrayLike,
    jerk_min: Optional[ArrayLike] = None,
) -> ToppJerk:
    """Time-optimal parameterization of the cubic spline through q (n, dof) at s (n,) under
    per-joint velocity/acceleration limits (asymmetric via vmin/amin); grid default 1000. With
    a robot: torque limits through its inverse dynamics (torque="effort": the model's), and a
    tool-point speed limit tcp_speed [m/s]. With jerk (jerk_min the lower side): a ToppJerk,
    the result smoothed so that the joint jerk is limited (at rest at both ends)."""

# --- PDL2 programs (private: the public API is soave.pdl) ---
def _pdl_check(
    source: str, file_name: str, lenient: bool, var: Optional[str], var_name: str, axes: int
) -> list[dict[str, Any]]:
    """Diagnostics of a program and of its variable file as dicts (see soave.pdl.Diagnostic)."""
def _pdl_run(
    source: str,
    file_name: str,
    var: Optional[str],
    var_name: str,
    io: Optional[str],
    io_name: str,
    robot: Robot,
    period: float,
    cycles: int,
    lenient: bool,
    time_optimal: bool = False,
    path_tolerance: float = 1e-5,
) -> tuple[dict[str, FloatArray], str, str, str, list[dict[str, Any]], Optional[dict[str, Any]]]:
    """Checks and runs a program on the simulated robot (see soave.pdl.run)."""

# The HTML report

def view(
    what: Motion | str | os.PathLike[str],
    path: Optional[str | os.PathLike[str]] = None,
    *,
    robot: Optional[str] = None,
    tip: Optional[str] = None,
    program: Optional[str | os.PathLike[str]] = None,
    period: Optional[float] = None,
    urdf: Optional[str | os.PathLike[str]] = None,
) -> str:
    """Writes the HTML report of a planned Motion (to path, default 'report.html'; period [s],
    default 0.002; urdf: the URDF its robot came from, for the meshes) or of a soave run output
    folder (default dir/report.html; robot: a built-in name or URDF file, tip, program); returns
    the path written."""
