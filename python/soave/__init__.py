"""soave: robot trajectory planning and motion programming.

Exact, analytic trajectories with certified limits, on numpy arrays. Units are SI (rad, m, s)
unless a parameter says otherwise.
"""

from . import _soave
from ._soave import (
    InfeasibleError,
    InvalidInputError,
    MultiPlan,
    Plan,
    SoaveError,
    __version__,
    cubic,
    cycloidal,
    double_s,
    harmonic,
    min_duration,
    normalized,
    normalized_peaks,
    plan_joints,
    quintic,
    sample_count,
    set_threads,
    synchronize,
    threads,
    trapezoid,
)

__all__ = [
    "InfeasibleError",
    "InvalidInputError",
    "MultiPlan",
    "Plan",
    "SoaveError",
    "__version__",
    "cubic",
    "cycloidal",
    "double_s",
    "harmonic",
    "min_duration",
    "normalized",
    "normalized_peaks",
    "plan_joints",
    "quintic",
    "sample_count",
    "set_threads",
    "synchronize",
    "threads",
    "trapezoid",
]

# Part II: motion through given points.
from ._soave import (  # noqa: E402
    cubic_spline,
    eval_sorted,
    hermite,
    heuristic_velocities,
    overlapped_trapezoids,
    parabolic_blends,
    polynomial_through,
    vandermonde_condition,
)

__all__ += [
    "cubic_spline",
    "eval_sorted",
    "hermite",
    "heuristic_velocities",
    "overlapped_trapezoids",
    "parabolic_blends",
    "polynomial_through",
    "vandermonde_condition",
]

# Part III: operational space.
from ._soave import (  # noqa: E402
    Orientation,
    Path,
    PoseTrajectory,
    TimedPath,
    axis_angle,
    euler_to_matrix,
    matrix_to_euler,
)

__all__ += [
    "Orientation",
    "Path",
    "PoseTrajectory",
    "TimedPath",
    "axis_angle",
    "euler_to_matrix",
    "matrix_to_euler",
]

# Robot models.
from ._soave import DEFAULT_ROBOT, Robot  # noqa: E402

__all__ += ["DEFAULT_ROBOT", "Robot"]

# Motion programs: moves, stops and blends planned into one certified trajectory.
from ._soave import Motion, Program  # noqa: E402

__all__ += ["Motion", "Program"]

# Time-optimal path parameterization along a spline through waypoints.
from ._soave import Topp, ToppJerk, topp  # noqa: E402

__all__ += ["Topp", "ToppJerk", "topp"]

# PDL2 programs (a submodule: soave.pdl.check, soave.pdl.run).
from . import pdl  # noqa: E402

# The HTML report of a motion or of a `soave run` folder.
from ._soave import view  # noqa: E402

__all__ += ["view"]
