"""Property-based fuzz of the whole public Python API (hypothesis).

Every function, class, method and property in `soave.__all__` is called with numbers drawn
with NaN, ±inf, subnormals, ±1e±300 and exact zeros among ordinary values, and with arrays of
many shapes (empty ones included), dtypes (float16..64, integers, bools) and strides (views,
negative steps, Fortran order), given as numpy arrays, lists or 0-d arrays. The property: each
call either returns, within SOAVE_FUZZ_SLOW_S seconds, a result in which every number is finite
(objects are probed through all their properties and their repr), or raises a `SoaveError`
whose message names the parameter ("invalid <name>..." / "infeasible <name>..."). Any other
exception, a panic, a non-finite number or a slow call fails the test.

Budget: SOAVE_FUZZ_EXAMPLES examples in all (default 1500, about 20 s, the same examples on
every run; `make fuzz` runs 10^5 random ones, SOAVE_FUZZ_RANDOM=1), spread evenly over the
fuzzed names. SOAVE_FUZZ_REPORT=path writes a JSON report (examples,
returned, refused, slowest call per name; failures). `test_every_public_name_is_fuzzed` keeps
the list of fuzzed names equal to the public API, so a new function cannot escape the fuzz.
"""

import json
import math
import os
import re
import resource
import time
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import soave

TOTAL = int(os.environ.get("SOAVE_FUZZ_EXAMPLES", "1500"))
SLOW_S = float(os.environ.get("SOAVE_FUZZ_SLOW_S", "10"))
REPORT = os.environ.get("SOAVE_FUZZ_REPORT")
# The same examples on every run (CI) unless SOAVE_FUZZ_RANDOM=1 (`make fuzz`).
RANDOM = os.environ.get("SOAVE_FUZZ_RANDOM") == "1"
# Address space allowed while a fuzz test runs: an allocation beyond fails (and aborts the test
# process) instead of pushing the shared machine into its out-of-memory killer.
MEMORY = int(float(os.environ.get("SOAVE_FUZZ_MEMORY_GB", "8")) * 2**30)

# --- numbers -----------------------------------------------------------------------------------

SPECIAL = [
    0.0, -0.0, math.nan, math.inf, -math.inf,
    5e-324, -5e-324, 2.2250738585072014e-308, 1e-300, -1e-300, 1e300, -1e300,
    1e-9, 1e9, 1.0, -1.0, 0.5, 2.0, 3.0, 10.0,
]
ANY_FLOAT = st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True)
NUMBER = st.one_of(st.sampled_from(SPECIAL), ANY_FLOAT, st.floats(-5, 5), st.integers(-3, 3).map(float))
# Mostly values a caller would give, so that calls reach past the first check.
POSITIVE = st.one_of(st.floats(0.05, 20), st.floats(0.05, 20), NUMBER)
SMALL = st.one_of(st.floats(-3, 3), st.floats(-3, 3), NUMBER)


def scalar_forms(s):
    """A float as Python float, numpy float64/float32 scalar or 0-d array."""
    return st.one_of(
        s,
        s.map(np.float64),
        s.map(lambda x: np.array(x)),
        s.map(lambda x: np.float32(x) if abs(x) < 3e38 or not math.isfinite(x) else x),
    )


def optional(s):
    return st.one_of(st.none(), s)


# --- arrays ------------------------------------------------------------------------------------

DTYPES = [np.float64, np.float64, np.float32, np.float16, np.int64, np.int32, np.uint8, np.bool_]


def cast(a, dtype):
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        return a.astype(dtype)


@st.composite
def strided(draw, base):
    """The same values in another memory layout, or another container."""
    a = base
    form = draw(st.sampled_from(["plain", "plain", "reversed", "every_other", "fortran", "list", "dtype"]))
    if form == "reversed" and a.ndim >= 1:
        return np.flip(np.flip(a, 0).copy(), 0)  # negative strides, same values
    if form == "every_other" and a.ndim >= 1:
        wide = np.repeat(a, 2, axis=0)
        return wide[::2]  # non-contiguous view
    if form == "fortran":
        return np.asfortranarray(a)
    if form == "list":
        return a.tolist()
    if form == "dtype":
        return cast(a, draw(st.sampled_from(DTYPES)))
    return a


def array_of(shape, elements=NUMBER):
    return hnp.arrays(np.float64, shape, elements=elements).flatmap(strided)


ANY_SHAPE = hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=5)
ANY_ARRAY = array_of(ANY_SHAPE)


@st.composite
def increasing(draw, n=None, lo=1, hi=8):
    """Increasing times from 0 (mostly), with an occasional repeat or bad value."""
    n = draw(st.integers(lo, hi)) if n is None else n
    steps = draw(st.lists(st.floats(0.05, 3), min_size=n, max_size=n))
    t = np.cumsum(steps) - (steps[0] if n else 0.0)
    if n and draw(st.integers(0, 9)) == 0:
        t[draw(st.integers(0, n - 1))] = draw(NUMBER)
    return draw(strided(t))


def vector(n_min=0, n_max=6, elements=SMALL):
    return st.one_of(
        st.integers(n_min, n_max).flatmap(lambda n: array_of((n,), elements)),
        ANY_ARRAY,
        scalar_forms(elements),
    )


def fixed3(elements=SMALL):
    return st.one_of(array_of((3,), elements), array_of((3,), elements), ANY_ARRAY)


@st.composite
def points(draw):
    """Times and positions (n,) or (n, m) of matching length, or a mismatch."""
    n = draw(st.integers(0, 8))
    t = draw(increasing(n=n))
    m = draw(st.sampled_from([None, None, 1, 2, 3, 0]))
    shape = (n,) if m is None else (n, m)
    q = draw(st.one_of(array_of(shape, SMALL), array_of(shape, SMALL), ANY_ARRAY))
    return t, q, (1 if m is None else m)


@st.composite
def rotation_like(draw):
    kind = draw(st.sampled_from(["matrix", "quaternion", "bad"]))
    if kind == "matrix":
        angles = draw(st.lists(st.floats(-4, 4), min_size=3, max_size=3))
        m = soave.euler_to_matrix(angles, "rpy")
        if draw(st.booleans()):
            m = m + draw(array_of((3, 3), st.floats(-1e-6, 1e-6)))
        return draw(strided(np.asarray(m)))
    if kind == "quaternion":
        q = np.array(draw(st.lists(st.floats(-1, 1), min_size=4, max_size=4)))
        if np.linalg.norm(q) > 1e-3 and draw(st.booleans()):
            q = q / np.linalg.norm(q)
        return draw(strided(q))
    return draw(ANY_ARRAY)


LAWS = ["cubic", "quintic", "harmonic", "cycloidal", "trapezoid", "double_s", "double-s"]
LAW = st.one_of(st.sampled_from(LAWS), st.sampled_from(LAWS), st.text(max_size=12))
TEXT = st.text(max_size=16)

# --- the property ------------------------------------------------------------------------------

# How soave's messages begin: "invalid <parameter>...", the geometry's "degenerate <what>",
# the URDF reader's "malformed URDF", "unknown joint type", "not a serial chain", and a
# program's "move <i>: " before any of them.
NAMES_PARAMETER = re.compile(
    r"^(move \d+: )?(invalid|infeasible|degenerate|malformed|unknown joint type|not a serial chain)"
    r"[ :]+\S.*\S",
    re.S,
)
STATS = {}
FAILURES = []
# The documented infinities (README, "Errors"): limits a model does not know (a DH table has
# no velocity limit), and the condition number of a singular matrix (a Jacobian whose smallest
# singular value is 0, a Vandermonde matrix of repeated times). NaN is never allowed.
INFINITE_ALLOWED = {"Robot.limits", "Robot.manipulability", "vandermonde_condition"}
# polynomial_through reports that condition number in info["condition"].
INFINITE_AT = {("polynomial_through", "info['condition']")}


def stat(name):
    return STATS.setdefault(name, {"examples": 0, "returned": 0, "refused": 0, "slowest_s": 0.0})


def fail(name, msg):
    FAILURES.append({"name": name, "failure": msg})
    pytest.fail(f"{name}: {msg}")


def check_finite(name, value, where, allow_inf=False):
    if isinstance(value, (bool, int, str, type(None))):
        return
    if isinstance(value, float):
        allow_inf = allow_inf or any(name == n and where.endswith(w) for n, w in INFINITE_AT)
        if math.isnan(value) or (math.isinf(value) and not allow_inf):
            fail(name, f"returned {value} at {where}")
        return
    if isinstance(value, np.ndarray):
        if value.dtype.kind == "f":
            bad = np.isnan(value) if allow_inf else ~np.isfinite(value)
            if bad.any():
                fail(name, f"returned a non-finite {value[bad][0]} at {where}")
        return
    if isinstance(value, (tuple, list)):
        for i, v in enumerate(value):
            check_finite(name, v, f"{where}[{i}]", allow_inf)
        return
    if isinstance(value, dict):
        for k, v in value.items():
            check_finite(name, v, f"{where}[{k!r}]", allow_inf)
        return
    cls = type(value).__name__
    if getattr(soave, cls, None) is type(value):
        probe(name, value, where)
        return
    fail(name, f"returned an unexpected {type(value).__name__} at {where}")


def probe(name, obj, where):
    """Reads every property of a soave object (and its repr): all must be finite."""
    cls = type(obj)
    repr(obj)
    for attr in PROPERTIES[cls.__name__]:
        key = f"{cls.__name__}.{attr}"
        v = timed(key, lambda: getattr(obj, attr))
        check_finite(name, v, f"{where}.{attr}", allow_inf=key in INFINITE_ALLOWED)


def timed(name, thunk):
    t0 = time.perf_counter()
    try:
        out = thunk()
    finally:
        dt = time.perf_counter() - t0
        s = stat(name)
        s["slowest_s"] = max(s["slowest_s"], dt)
    if dt > SLOW_S:
        fail(name, f"took {dt:.2f} s (more than SOAVE_FUZZ_SLOW_S = {SLOW_S} s)")
    return out


def call(_name, fn, *args, **kwargs):
    """Calls fn; checks the property; returns the result or None when refused."""
    name = _name
    s = stat(name)
    s["examples"] += 1
    try:
        out = timed(name, lambda: fn(*args, **kwargs))
    except soave.SoaveError as e:
        s["refused"] += 1
        msg = str(e)
        if isinstance(e, soave.InvalidInputError):
            if not NAMES_PARAMETER.match(msg):
                fail(name, f"error message does not name the parameter: {msg!r}")
        elif not any(c.isdigit() for c in msg):
            # An InfeasibleError says which numbers cannot be met.
            fail(name, f"infeasibility without numbers: {msg!r}")
        return None
    except (KeyboardInterrupt, SystemExit):
        raise
    except BaseException as e:  # a PyO3 panic is a BaseException
        if isinstance(e, pytest.fail.Exception):
            raise
        fail(name, f"raised {type(e).__name__} (not a SoaveError): {e} with args={args!r} kwargs={kwargs!r}")
    s["returned"] += 1
    check_finite(name, out, "result", allow_inf=name in INFINITE_ALLOWED)
    return out


# --- objects to call methods on ------------------------------------------------------------------


def plans():
    t = np.linspace(0, 3, 6)
    q = np.array([0.0, 0.4, -0.2, 1.0, 0.5, 0.8])
    return [
        soave.cubic(0, 1, 2),
        soave.quintic(-1, 1, 0.5, 1, 0, 2, 0),
        soave.harmonic(0, 2, 1),
        soave.cycloidal(1, 0, 3),
        soave.trapezoid(0, 1, max_velocity=1, max_acceleration=2),
        soave.double_s(0, 10, 5, 10, 30),
        soave.double_s(0, 0, 5, 10, 30),
        soave.cubic_spline(t, q),
        soave.polynomial_through(t, q),
        soave.hermite(t, q),
        soave.parabolic_blends(t, q, durations=0.2),
        soave.overlapped_trapezoids(q, 1.0, 2.0),
        soave.cubic(0, 1e300, 1e-300) if False else soave.cubic(0, 1e6, 1e-3),
    ]


def multiplans():
    t = np.linspace(0, 3, 6)
    q = np.column_stack([np.sin(t), np.cos(t)])
    return [
        soave.plan_joints("trapezoid", [0, 0], [1, -2], [1, 1], [2, 2]),
        soave.plan_joints("double_s", [0, 0, 0], [1, 2, 3], [1, 1, 1], [2, 2, 2], [9, 9, 9]),
        soave.cubic_spline(t, q),
        soave.hermite(t, q),
        soave.plan_joints("cubic", [0] * 6, [0.5, -0.3, 0.2, 0.1, 0.4, -0.2], [1] * 6, [2] * 6),
    ]


def paths():
    return [
        soave.Path.segment([0, 0, 0], [1, 0, 0]),
        soave.Path.arc_through([0, 0, 0], [1, 1, 0], [2, 0, 0]),
        soave.Path.circle([0, 0, 0], [1, 0, 0], [0, 0, 1]),
        soave.Path.rounded([[0, 0, 0], [1, 0, 0], [1, 1, 0], [1, 1, 1]], radius=0.1),
    ]


def orientations():
    return [
        soave.Orientation.euler([0, 0, 0], [0.5, 0.2, -0.3]),
        soave.Orientation.axis_angle(np.eye(3), soave.euler_to_matrix([0.3, 0.2, 0.1], "rpy")),
        soave.Orientation.about_axis(np.eye(3), [0, 0, 1], 7.0),
        soave.Orientation.slerp([1, 0, 0, 0], [0, 1, 0, 0]),
    ]


def timed_paths():
    return [soave.TimedPath.min_time(p, 1.0, 2.0) for p in paths()] + [
        soave.TimedPath.min_time(paths()[1], 1.0, 2.0, "double_s", 10.0)
    ]


def poses():
    return [
        soave.PoseTrajectory.min_time(paths()[0], orientations()[1], 1, 2, 1, 2),
        soave.PoseTrajectory.from_normalized(paths()[1], orientations()[3], soave.quintic(0, 1, 2)),
    ]


URDF = """<robot name="two">
  <link name="base"/><link name="l1"><inertial><mass value="1"/><origin xyz="0.1 0 0"/>
  <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><mass value="0.5"/><origin xyz="0.1 0 0"/>
  <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
  <limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.3 0 0"/>
  <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="5" velocity="2"/></joint>
</robot>"""


def robots():
    return [
        soave.Robot.builtin("puma560"),
        soave.Robot.builtin("ur5e"),
        soave.Robot.from_dh(np.array([[0.3, 0, 0, 0], [0.2, 0, 0, 0]]), masses=[1, 1]),
        soave.Robot.from_urdf(URDF),
    ]


POOLS = {}


def pool(kind):
    if kind not in POOLS:
        POOLS[kind] = globals()[kind]()
    return st.sampled_from(POOLS[kind])


# --- one entry per public name ------------------------------------------------------------------

FUZZ = {}  # name -> (strategy of (args, kwargs) or of a callable plan, body)


def fuzz(_name, **params):
    """Registers `name` fuzzed with keyword strategies `params` (a leading `_self` is the
    object a method is called on; `_args` a tuple of positional arguments)."""

    def register(fn):
        FUZZ[_name] = (st.fixed_dictionaries(params), fn)
        return fn

    return register


def kw(drawn, *skip):
    """The drawn keywords, leaving out those drawn as None (their defaults) and `skip`."""
    return {k: v for k, v in drawn.items() if v is not None and k not in skip and not k.startswith("_")}


F = scalar_forms(SMALL)
P = scalar_forms(POSITIVE)
OPT_P = optional(P)


# Part I
@fuzz("cubic", qi=F, qf=F, duration=P, vi=optional(F), vf=optional(F))
def _(d):
    call("cubic", soave.cubic, **kw(d))


@fuzz("quintic", qi=F, qf=F, duration=P, vi=optional(F), vf=optional(F), ai=optional(F), af=optional(F))
def _(d):
    call("quintic", soave.quintic, **kw(d))


@fuzz("harmonic", qi=F, qf=F, duration=P)
def _(d):
    call("harmonic", soave.harmonic, **kw(d))


@fuzz("cycloidal", qi=F, qf=F, duration=P)
def _(d):
    call("cycloidal", soave.cycloidal, **kw(d))


@fuzz(
    "trapezoid",
    qi=F, qf=F, duration=OPT_P, acceleration_time=OPT_P, cruise_velocity=OPT_P, acceleration=OPT_P,
    max_velocity=OPT_P, max_acceleration=OPT_P,
)
def _(d):
    call("trapezoid", soave.trapezoid, **kw(d))


@fuzz("double_s", qi=F, qf=F, max_velocity=P, max_acceleration=P, max_jerk=P, vi=optional(F), vf=optional(F), duration=OPT_P)
def _(d):
    call("double_s", soave.double_s, **kw(d))


@fuzz("normalized", law=LAW, tau=vector(elements=st.one_of(st.floats(0, 1), NUMBER)))
def _(d):
    call("normalized", soave.normalized, d["law"], d["tau"])


@fuzz("normalized_peaks", law=LAW)
def _(d):
    call("normalized_peaks", soave.normalized_peaks, d["law"])


@fuzz("min_duration", law=LAW, displacement=F, max_velocity=P, max_acceleration=P, max_jerk=OPT_P)
def _(d):
    call("min_duration", soave.min_duration, **kw(d))


JOINT_ARGS = dict(
    law=LAW,
    n=st.integers(0, 7),
    qi=vector(), qf=vector(), max_velocity=vector(elements=POSITIVE), max_acceleration=vector(elements=POSITIVE),
    max_jerk=optional(vector(elements=POSITIVE)), duration=OPT_P, same=st.booleans(),
)


@st.composite
def joints(draw):
    """plan_joints / synchronize arguments: mostly n joints of matching lengths."""
    n = draw(st.integers(0, 7))
    if draw(st.booleans()):
        one = lambda e: array_of((n,), e)  # noqa: E731
        d = {
            "law": draw(LAW), "qi": draw(one(SMALL)), "qf": draw(one(SMALL)),
            "max_velocity": draw(one(POSITIVE)), "max_acceleration": draw(one(POSITIVE)),
            "max_jerk": draw(optional(one(POSITIVE))), "duration": draw(OPT_P),
        }
    else:
        d = {k: draw(JOINT_ARGS[k]) for k in ["law", "qi", "qf", "max_velocity", "max_acceleration", "max_jerk", "duration"]}
    return d


FUZZ["plan_joints"] = (joints(), lambda d: call("plan_joints", soave.plan_joints, **kw(d)))
FUZZ["synchronize"] = (joints(), lambda d: call("synchronize", soave.synchronize, **kw(d)))


@fuzz("sample_count", duration=scalar_forms(st.one_of(st.floats(0, 100), NUMBER)), period=OPT_P)
def _(d):
    call("sample_count", soave.sample_count, **kw(d))


THREADS = st.one_of(st.integers(-2, 20), st.sampled_from([0, 1, 2, 2**31, 2**64, -(2**64)]))


@fuzz("set_threads", n=THREADS)
def _(d):
    before = soave.threads()
    try:
        call("set_threads", soave.set_threads, d["n"])
    finally:
        soave.set_threads(before)


@fuzz("threads")
def _(d):
    assert call("threads", soave.threads) >= 1


def periods(lo):
    """Sampling periods: ordinary ones, and any number outside [1e-8, 1e-5) s. Inside that band
    a grid may be up to the 2^24 samples allowed (3.9 GB for a pose), which an 8 GB fuzz
    process cannot always hold; test_issue13 checks the refusal of larger grids."""
    band = lambda p: not (isinstance(p, float) and 1e-8 <= p < 1e-5)  # noqa: E731
    return scalar_forms(st.one_of(st.floats(lo, 1), NUMBER.filter(band)))


@fuzz("Plan.sample", _self=pool("plans"), period=periods(1e-4))
def _(d):
    call("Plan.sample", d["_self"].sample, d["period"])


@fuzz("MultiPlan.sample", _self=pool("multiplans"), period=periods(1e-4))
def _(d):
    call("MultiPlan.sample", d["_self"].sample, d["period"])


TIMES = vector(elements=st.one_of(st.floats(-1, 12), NUMBER))


@fuzz("Plan.eval", _self=pool("plans"), t=TIMES)
def _(d):
    call("Plan.eval", d["_self"].eval, d["t"])


@fuzz("MultiPlan.eval", _self=pool("multiplans"), t=TIMES)
def _(d):
    call("MultiPlan.eval", d["_self"].eval, d["t"])


@fuzz("Plan.piecewise", _self=pool("plans"))
def _(d):
    call("Plan.piecewise", d["_self"].piecewise)


INDEX = st.one_of(st.integers(-3, 8), st.sampled_from([2**63, 2**64, -(2**64)]))


@fuzz("MultiPlan.axis", _self=pool("multiplans"), i=INDEX)
def _(d):
    call("MultiPlan.axis", d["_self"].axis, d["i"])


# Part II
LIMIT = optional(vector(elements=POSITIVE))


@st.composite
def interpolation(draw, with_v=False):
    t, q, m = draw(points())
    d = {"t": None if draw(st.integers(0, 3)) == 0 else t, "q": q}
    if d["t"] is None or draw(st.integers(0, 3)) == 0:
        d["vmax"] = draw(st.one_of(P, array_of((m,), POSITIVE), LIMIT))
        d["amax"] = draw(st.one_of(P, array_of((m,), POSITIVE), LIMIT))
    if with_v and draw(st.booleans()):
        d["v"] = draw(st.one_of(array_of(np.shape(q), SMALL), ANY_ARRAY))
    return d


def interp_call(name, fn, d, **extra):
    args = {k: v for k, v in d.items() if k not in ("t", "q") and v is not None}
    return call(name, fn, d["t"], d["q"], **args, **extra)


FUZZ["polynomial_through"] = (interpolation(), lambda d: interp_call("polynomial_through", soave.polynomial_through, d))
FUZZ["hermite"] = (interpolation(with_v=True), lambda d: interp_call("hermite", soave.hermite, d))

BC = st.one_of(st.sampled_from(["clamped", "natural", "periodic", "acceleration"]), TEXT)


@fuzz("cubic_spline", p=interpolation(), bc=BC, start=optional(vector()), end=optional(vector()))
def _(d):
    extra = {k: d[k] for k in ("bc", "start", "end") if d[k] is not None}
    interp_call("cubic_spline", soave.cubic_spline, d["p"], **extra)


@fuzz("parabolic_blends", p=interpolation(), durations=optional(vector(elements=POSITIVE)), accelerations=optional(vector(elements=POSITIVE)))
def _(d):
    extra = {k: d[k] for k in ("durations", "accelerations") if d[k] is not None}
    interp_call("parabolic_blends", soave.parabolic_blends, d["p"], **extra)


@fuzz("overlapped_trapezoids", p=points(), vmax=st.one_of(P, vector(elements=POSITIVE)), amax=st.one_of(P, vector(elements=POSITIVE)), overlap=optional(vector(elements=POSITIVE)))
def _(d):
    extra = {"overlap": d["overlap"]} if d["overlap"] is not None else {}
    call("overlapped_trapezoids", soave.overlapped_trapezoids, d["p"][1], d["vmax"], d["amax"], **extra)


@fuzz("vandermonde_condition", t=st.one_of(increasing(lo=0, hi=12), vector()))
def _(d):
    call("vandermonde_condition", soave.vandermonde_condition, d["t"])


@fuzz("heuristic_velocities", p=points(), t=optional(vector()))
def _(d):
    t = d["p"][0] if d["t"] is None else d["t"]
    call("heuristic_velocities", soave.heuristic_velocities, t, d["p"][1])


DERIVATIVES = st.one_of(st.integers(-2, 6), st.sampled_from([10**10, 2**64, -(2**64)]))


@fuzz("eval_sorted", plan=st.one_of(pool("plans"), pool("multiplans")), t=TIMES, derivatives=optional(DERIVATIVES))
def _(d):
    call("eval_sorted", soave.eval_sorted, **kw(d))


# Part III
V3 = fixed3()


@fuzz("Path.segment", start=V3, end=V3)
def _(d):
    call("Path.segment", soave.Path.segment, d["start"], d["end"])


@fuzz("Path.arc_through", start=V3, via=V3, end=V3)
def _(d):
    call("Path.arc_through", soave.Path.arc_through, d["start"], d["via"], d["end"])


@fuzz("Path.circle_through", start=V3, via=V3, other=V3)
def _(d):
    call("Path.circle_through", soave.Path.circle_through, d["start"], d["via"], d["other"])


@fuzz("Path.arc", centre=V3, start=V3, axis=V3, angle=F)
def _(d):
    call("Path.arc", soave.Path.arc, d["centre"], d["start"], d["axis"], d["angle"])


@fuzz("Path.circle", centre=V3, start=V3, axis=V3)
def _(d):
    call("Path.circle", soave.Path.circle, d["centre"], d["start"], d["axis"])


@fuzz(
    "Path.rounded",
    points=st.one_of(st.integers(0, 6).flatmap(lambda n: array_of((n, 3), SMALL)), ANY_ARRAY),
    radius=OPT_P, tolerance=OPT_P, zone=OPT_P,
)
def _(d):
    call("Path.rounded", soave.Path.rounded, **kw(d))


S = scalar_forms(st.one_of(st.floats(-1, 10), NUMBER))


@fuzz("Path.point", _self=pool("paths"), s=S)
def _(d):
    call("Path.point", d["_self"].point, d["s"])


@fuzz("Path.frenet", _self=pool("paths"), s=S)
def _(d):
    call("Path.frenet", d["_self"].frenet, d["s"])


@fuzz("Path.positions", _self=pool("paths"), s=TIMES)
def _(d):
    call("Path.positions", d["_self"].positions, d["s"])


@fuzz("Path.tangents", _self=pool("paths"), s=TIMES)
def _(d):
    call("Path.tangents", d["_self"].tangents, d["s"])


CONVENTION = st.one_of(st.sampled_from(["zyz", "rpy", "ZYZ", "RPY"]), TEXT)


@fuzz("Orientation.euler", start=V3, end=V3, convention=optional(CONVENTION))
def _(d):
    call("Orientation.euler", soave.Orientation.euler, **kw(d))


@fuzz("Orientation.axis_angle", start=rotation_like(), end=rotation_like())
def _(d):
    call("Orientation.axis_angle", soave.Orientation.axis_angle, d["start"], d["end"])


@fuzz("Orientation.about_axis", start=rotation_like(), axis=V3, angle=F)
def _(d):
    call("Orientation.about_axis", soave.Orientation.about_axis, d["start"], d["axis"], d["angle"])


@fuzz("Orientation.slerp", start=rotation_like(), end=rotation_like())
def _(d):
    call("Orientation.slerp", soave.Orientation.slerp, d["start"], d["end"])


@fuzz("Orientation.at", _self=pool("orientations"), u=S, udot=optional(F), uddot=optional(F))
def _(d):
    call("Orientation.at", d["_self"].at, **kw(d))


@fuzz("TimedPath", path=pool("paths"), plan=pool("plans"))
def _(d):
    call("TimedPath", soave.TimedPath, d["path"], d["plan"])


@fuzz("TimedPath.min_time", path=pool("paths"), vmax=P, amax=P, law=optional(LAW), jmax=OPT_P)
def _(d):
    call("TimedPath.min_time", soave.TimedPath.min_time, **kw(d))


@fuzz("TimedPath.eval", _self=pool("timed_paths"), t=TIMES)
def _(d):
    call("TimedPath.eval", d["_self"].eval, d["t"])


@fuzz(
    "PoseTrajectory.min_time",
    path=pool("paths"), orientation=pool("orientations"), vmax=P, amax=P, wmax=P, alphamax=P,
    law=optional(LAW), jmax=OPT_P,
)
def _(d):
    call("PoseTrajectory.min_time", soave.PoseTrajectory.min_time, **kw(d))


@fuzz("PoseTrajectory.from_normalized", path=pool("paths"), orientation=pool("orientations"), plan=pool("plans"))
def _(d):
    call("PoseTrajectory.from_normalized", soave.PoseTrajectory.from_normalized, d["path"], d["orientation"], d["plan"])


@fuzz("PoseTrajectory.eval", _self=pool("poses"), t=S)
def _(d):
    call("PoseTrajectory.eval", d["_self"].eval, d["t"])


@fuzz("PoseTrajectory.sample", _self=pool("poses"), period=periods(1e-3))
def _(d):
    call("PoseTrajectory.sample", d["_self"].sample, d["period"])


@fuzz("euler_to_matrix", angles=V3, convention=optional(CONVENTION))
def _(d):
    call("euler_to_matrix", soave.euler_to_matrix, **kw(d))


@fuzz("matrix_to_euler", rotation=rotation_like(), convention=optional(CONVENTION))
def _(d):
    call("matrix_to_euler", soave.matrix_to_euler, **kw(d))


@fuzz("axis_angle", rotation=rotation_like())
def _(d):
    call("axis_angle", soave.axis_angle, d["rotation"])


# Robot models
NAME = st.one_of(st.sampled_from(["puma560", "ur5e", "PUMA560", ""]), TEXT)


@fuzz("Robot.builtin", name=optional(NAME))
def _(d):
    call("Robot.builtin", soave.Robot.builtin, **kw(d))


@fuzz("Robot.builtin_names")
def _(d):
    call("Robot.builtin_names", soave.Robot.builtin_names)


@st.composite
def urdf_text(draw):
    """The URDF above with one attribute value replaced, or arbitrary text starting with '<'."""
    if draw(st.booleans()):
        return "<" + draw(st.text(max_size=40))
    values = ['"1"', '"0.1 0 0"', '"0 0 1"', '"-3"', '"3"', '"10"', '"2"', '"0.01"', '"0.5"', '"0.3 0 0"']
    old = draw(st.sampled_from(values))
    new = draw(st.sampled_from(['"nan"', '"inf"', '"-1e300"', '"0"', '"0 0 0"', '"x"', '""', '"1e-320"', '"-1"']))
    return URDF.replace(old, new, 1)


@fuzz("Robot.from_urdf", source=urdf_text(), tip=optional(st.one_of(st.sampled_from(["l1", "l2", "base"]), TEXT)))
def _(d):
    call("Robot.from_urdf", soave.Robot.from_urdf, **kw(d))


@st.composite
def dh(draw):
    n = draw(st.integers(0, 7))
    d = {"table": draw(st.one_of(array_of((n, 4), SMALL), array_of((n, 4), SMALL), ANY_ARRAY))}
    if draw(st.booleans()):
        d["convention"] = draw(st.one_of(st.sampled_from(["standard", "modified"]), TEXT))
    if draw(st.booleans()):
        d["prismatic"] = draw(st.lists(st.booleans(), min_size=n, max_size=n))
    for k, e in [("lower", SMALL), ("upper", SMALL), ("effort", POSITIVE), ("masses", POSITIVE)]:
        if draw(st.booleans()):
            d[k] = draw(st.one_of(array_of((n,), e), vector()))
    if draw(st.booleans()):
        d["coms"] = draw(st.one_of(array_of((n, 3), SMALL), ANY_ARRAY))
    if draw(st.booleans()):
        d["inertias"] = draw(st.one_of(array_of((n, 6), POSITIVE), ANY_ARRAY))
    return d


FUZZ["Robot.from_dh"] = (dh(), lambda d: call("Robot.from_dh", soave.Robot.from_dh, **d))


@st.composite
def joint_values(draw, robot):
    n = robot.dof
    return draw(st.one_of(array_of((n,), st.floats(-3, 3)), array_of((n,), SMALL), vector(0, 8)))


@st.composite
def pose_like(draw, robot):
    kind = draw(st.sampled_from(["fk", "xyzrpy", "bad"]))
    if kind == "fk":
        q = draw(array_of((robot.dof,), st.floats(-2, 2)).map(lambda a: np.asarray(a, dtype=float)))
        try:
            return robot.fk(q)
        except soave.SoaveError:
            return np.eye(4)
    if kind == "xyzrpy":
        return draw(array_of((6,), SMALL))
    return draw(st.one_of(ANY_ARRAY, array_of((4, 4), SMALL)))


def robot_method(name, extra=None, pose=False, q_names=("q",)):
    method = name.split(".")[1]

    @st.composite
    def args(draw):
        r = draw(pool("robots"))
        d = {"_self": r}
        if pose:
            d["pose"] = draw(pose_like(r))
        for q in q_names:
            d[q] = draw(joint_values(r))
        for k, s in (extra or {}).items():
            v = draw(s(r) if callable(s) and not isinstance(s, st.SearchStrategy) else s)
            if v is not None:
                d[k] = v
        return d

    FUZZ[name] = (args(), lambda d: call(name, getattr(d["_self"], method), **kw(d)))


robot_method("Robot.fk", {"frame": optional(st.one_of(st.sampled_from(["tool", "flange"]), TEXT))})
robot_method("Robot.body_poses")
robot_method("Robot.jacobian")
robot_method("Robot.manipulability")
robot_method("Robot.configuration")
robot_method("Robot.gravity_torques")
robot_method("Robot.mass_matrix", {"armature": optional(st.booleans())})
robot_method("Robot.rnea", {"gravity": optional(st.booleans()), "friction": optional(st.booleans())}, q_names=("q", "qd", "qdd"))
robot_method(
    "Robot.ik",
    {"config": optional(st.one_of(st.sampled_from(["S E W", "-S -E -W", "S E W T1:1", "S E W T9:-9"]), TEXT)),
     "near": lambda r: optional(joint_values(r))},
    pose=True, q_names=(),
)
robot_method("Robot.configurations", pose=True, q_names=())
robot_method(
    "Robot.ik_numeric",
    {"q0": lambda r: optional(joint_values(r)), "tolerance": optional(P),
     "restarts": optional(st.one_of(st.integers(-1, 4), st.sampled_from([2**64]))),
     "seed": optional(st.one_of(st.integers(-1, 10), st.sampled_from([2**64 - 1, 2**64])))},
    pose=True, q_names=(),
)
robot_method("Robot.with_base", {"pose": lambda r: pose_like(r)}, q_names=())
robot_method("Robot.with_tool", {"pose": lambda r: pose_like(r)}, q_names=())
robot_method("Robot.with_gravity", {"g": V3}, q_names=())


@st.composite
def robot_trajectory(draw):
    r = draw(pool("robots"))
    n = r.dof if draw(st.integers(0, 5)) else draw(st.integers(1, 7))
    qf = draw(array_of((n,), st.floats(-1, 1)).map(lambda a: np.asarray(a, dtype=float)))
    v = draw(st.floats(0.2, 5))
    traj = soave.plan_joints("quintic", np.zeros(n), qf + 0.1, np.full(n, v), np.full(n, 2 * v))
    return r, traj


@fuzz("Robot.torques", rt=robot_trajectory(), period=optional(periods(1e-3)))
def _(d):
    r, traj = d["rt"]
    call("Robot.torques", r.torques, traj, **kw(d, "rt"))


@fuzz(
    "Robot.dynamic_scaling",
    rt=robot_trajectory(),
    torque_limits=optional(vector(0, 7, POSITIVE)),
    period=optional(periods(2e-3)),
)
def _(d):
    r, traj = d["rt"]
    call("Robot.dynamic_scaling", r.dynamic_scaling, traj, **kw(d, "rt"))


# Motion programs
MOVE_OPTIONS = dict(
    speed=optional(scalar_forms(st.one_of(st.floats(1, 100), NUMBER))),
    acceleration=optional(scalar_forms(st.one_of(st.floats(1, 100), NUMBER))),
    deceleration=optional(scalar_forms(st.one_of(st.floats(1, 100), NUMBER))),
    law=optional(st.one_of(st.sampled_from(["trapezoid", "double_s"]), LAW)),
    jerk_time=optional(scalar_forms(st.one_of(st.floats(0.001, 0.5), NUMBER))),
    fly=optional(scalar_forms(st.one_of(st.floats(0, 100), NUMBER))),
    fly_distance=optional(scalar_forms(st.one_of(st.floats(0, 0.2), NUMBER))),
)


@st.composite
def program(draw, moves=None):
    """A fresh Program on a pooled robot, with 0..3 valid joint moves already in it."""
    r = draw(pool("robots"))
    prog = soave.Program(r, np.zeros(r.dof))
    for _ in range(draw(st.integers(0, 3)) if moves is None else moves):
        q = np.asarray(draw(array_of((r.dof,), st.floats(-0.5, 0.5))), dtype=float)
        try:
            prog.joint_to(q, fly=draw(optional(st.floats(0, 100))))
        except soave.SoaveError:
            pass
    return prog


@fuzz("Program", robot=pool("robots"), q0=vector(0, 8), period=optional(scalar_forms(st.one_of(st.floats(1e-4, 0.1), NUMBER))))
def _(d):
    call("Program", soave.Program, **kw(d))


@st.composite
def joint_move(draw):
    prog = draw(program())
    dof = prog.current.shape[0]
    q = draw(st.one_of(array_of((dof,), st.floats(-2, 2)), vector(0, 8)))
    return {"_self": prog, "q": q, **{k: draw(v) for k, v in MOVE_OPTIONS.items()}}


FUZZ["Program.joint_to"] = (joint_move(), lambda d: call("Program.joint_to", d["_self"].joint_to, **kw(d)))


@st.composite
def pose_move(draw):
    prog = draw(program())
    r = POOLS["robots"][[x.dof for x in POOLS["robots"]].index(prog.current.shape[0])]
    d = {"_self": prog, "pose": draw(pose_like(r))}
    d["config"] = draw(optional(st.one_of(st.sampled_from(["S E W", "-S E -W", "S E W T1:1"]), TEXT)))
    return {**d, **{k: draw(v) for k, v in MOVE_OPTIONS.items()}}


FUZZ["Program.joint_to_pose"] = (pose_move(), lambda d: call("Program.joint_to_pose", d["_self"].joint_to_pose, **kw(d)))


CARTESIAN_OPTIONS = dict(
    linear_speed=scalar_forms(st.one_of(st.floats(0.05, 2), NUMBER)),
    linear_acceleration=scalar_forms(st.one_of(st.floats(0.1, 5), NUMBER)),
    angular_speed=scalar_forms(st.one_of(st.floats(0.1, 3), NUMBER)),
    angular_acceleration=scalar_forms(st.one_of(st.floats(0.1, 10), NUMBER)),
    law=optional(LAW),
    max_jerk=optional(P),
    orientation=optional(st.one_of(st.sampled_from(["axis_angle", "path_relative"]), TEXT)),
    config=optional(st.one_of(st.sampled_from(["S E W", "-S E -W"]), TEXT)),
    fly=optional(scalar_forms(st.one_of(st.floats(0, 100), NUMBER))),
    fly_distance=optional(scalar_forms(st.one_of(st.floats(0, 0.2), NUMBER))),
    time_optimal=optional(st.booleans()),
    path_tolerance=optional(scalar_forms(st.one_of(st.floats(1e-7, 1e-3), NUMBER))),
)


@st.composite
def cartesian_move(draw, circular):
    prog = draw(program())
    r = POOLS["robots"][[x.dof for x in POOLS["robots"]].index(prog.current.shape[0])]
    d = {"_self": prog}
    if circular:
        d["via"] = draw(st.one_of(st.just(np.asarray(r.fk(prog.current))[:3, 3] + 0.05), V3))
    target = draw(pose_like(r))
    if draw(st.booleans()):
        # A short move from where the program stands, so that it is often reachable.
        here = np.array(r.fk(prog.current))
        here[:3, 3] += np.asarray(draw(array_of((3,), st.floats(-0.1, 0.1))), dtype=float)
        target = here
    d["pose"] = target
    return {**d, **{k: draw(v) for k, v in CARTESIAN_OPTIONS.items()}}


FUZZ["Program.linear_to"] = (
    cartesian_move(False),
    lambda d: call("Program.linear_to", d["_self"].linear_to, d["pose"], **kw(d, "pose")),
)
FUZZ["Program.circular_to"] = (
    cartesian_move(True),
    lambda d: call("Program.circular_to", d["_self"].circular_to, d["via"], d["pose"], **kw(d, "pose", "via")),
)


PATH_KIND = optional(st.one_of(st.sampled_from(["joint", "linear"]), TEXT))
REL_FRAME = optional(st.one_of(st.sampled_from(["base", "tool", "user"]), TEXT))


def robot_of(prog):
    return POOLS["robots"][[x.dof for x in POOLS["robots"]].index(prog.current.shape[0])]


@st.composite
def near_here(draw, prog):
    """A pose near the program's TCP (often reachable) or any pose-like input."""
    r = robot_of(prog)
    if draw(st.booleans()):
        here = np.array(r.fk(prog.current))
        here[:3, 3] += np.asarray(draw(array_of((3,), st.floats(-0.1, 0.1))), dtype=float)
        return here
    return draw(pose_like(r))


@st.composite
def frames_args(draw):
    prog = draw(program())
    r = robot_of(prog)
    return {"_self": prog, **{k: draw(optional(pose_like(r))) for k in ("base", "tool", "uframe")}}


FUZZ["Program.set_frames"] = (frames_args(), lambda d: call("Program.set_frames", d["_self"].set_frames, **kw(d)))


@st.composite
def relative_args(draw, kind):
    prog = draw(program())
    d = {"_self": prog, "path": draw(PATH_KIND), "fly": draw(MOVE_OPTIONS["fly"])}
    d["time_optimal"] = draw(optional(st.one_of(st.booleans(), TEXT)))
    if draw(st.booleans()):
        d["path_tolerance"] = draw(CARTESIAN_OPTIONS["path_tolerance"])
    if d["path"] == "linear" and draw(st.booleans()):
        for k in ("linear_speed", "linear_acceleration", "angular_speed", "angular_acceleration"):
            d[k] = draw(CARTESIAN_OPTIONS[k])
    if kind in ("move_to", "near"):
        d["pose"] = draw(near_here(prog))
    if kind in ("near", "away"):
        d["distance"] = draw(scalar_forms(st.one_of(st.floats(-0.1, 0.1), NUMBER)))
    if kind == "translate":
        d["by"] = draw(st.one_of(array_of((3,), st.floats(-0.1, 0.1)), V3))
        d["frame"] = draw(REL_FRAME)
    if kind == "rotate":
        d["axis"] = draw(st.one_of(array_of((3,), st.floats(-1, 1)), V3))
        d["angle"] = draw(scalar_forms(st.one_of(st.floats(-1, 1), NUMBER)))
        d["frame"] = draw(REL_FRAME)
    return d


FUZZ["Program.move_to"] = (
    relative_args("move_to"),
    lambda d: call("Program.move_to", d["_self"].move_to, d["pose"], **kw(d, "pose")),
)
FUZZ["Program.near"] = (
    relative_args("near"),
    lambda d: call("Program.near", d["_self"].near, d["pose"], d["distance"], **kw(d, "pose", "distance")),
)
FUZZ["Program.away"] = (
    relative_args("away"),
    lambda d: call("Program.away", d["_self"].away, d["distance"], **kw(d, "distance")),
)
FUZZ["Program.translate"] = (
    relative_args("translate"),
    lambda d: call("Program.translate", d["_self"].translate, d["by"], **kw(d, "by")),
)
FUZZ["Program.rotate"] = (
    relative_args("rotate"),
    lambda d: call("Program.rotate", d["_self"].rotate, d["axis"], d["angle"], **kw(d, "axis", "angle")),
)


@st.composite
def chain_args(draw):
    """A list of 1..4 move dicts for Program.time_optimal_chain: joint moves ('q') and linear or
    circular ones ('pose', 'via') near where the program stands, fly endings, bad keys."""
    prog = draw(program())
    r = robot_of(prog)
    moves = []
    for _ in range(draw(st.integers(0, 4))):
        kind = draw(st.sampled_from(["joint", "linear", "circular", "junk"]))
        if kind == "joint":
            m = {"q": draw(st.one_of(array_of((r.dof,), st.floats(-1, 1)), vector(0, 8)))}
        elif kind == "junk":
            m = draw(st.one_of(st.just({}), st.just({"speed": 50}), TEXT, st.just(None)))
        else:
            m = {"pose": draw(near_here(prog))}
            if kind == "circular":
                m["via"] = draw(st.one_of(st.just(np.asarray(r.fk(prog.current))[:3, 3] + 0.03), V3))
            for k in ("linear_speed", "linear_acceleration", "angular_speed", "angular_acceleration"):
                m[k] = draw(CARTESIAN_OPTIONS[k])
        if isinstance(m, dict):
            m["fly"] = draw(MOVE_OPTIONS["fly"])
            if draw(st.booleans()):
                m["fly_distance"] = draw(MOVE_OPTIONS["fly_distance"])
        moves.append(m)
    return {
        "_self": prog,
        "moves": draw(st.one_of(st.just(moves), TEXT)),
        "path_tolerance": draw(optional(CARTESIAN_OPTIONS["path_tolerance"])),
        "corners": draw(optional(st.one_of(st.sampled_from(["cubic", "quintic"]), TEXT))),
    }


FUZZ["Program.time_optimal_chain"] = (
    chain_args(),
    lambda d: call("Program.time_optimal_chain", d["_self"].time_optimal_chain, d["moves"], **kw(d, "moves")),
)


@fuzz("Program.dwell", _self=program(), seconds=scalar_forms(st.one_of(st.floats(0, 5), NUMBER)))
def _(d):
    call("Program.dwell", d["_self"].dwell, d["seconds"])


@fuzz("Program.plan", _self=program())
def _(d):
    call("Program.plan", d["_self"].plan)


def motions():
    out = []
    for r in robots():
        if not np.isfinite(r.limits["velocity"]).all():
            continue  # a DH table without limits: joint moves refuse it
        prog = soave.Program(r, np.zeros(r.dof))
        prog.joint_to(np.full(r.dof, 0.3), fly=50)
        prog.joint_to(np.full(r.dof, -0.2), law="double_s", jerk_time=0.05)
        prog.dwell(0.1)
        out.append(prog.plan())
    return out


MOTION_T = scalar_forms(st.one_of(st.floats(-1, 10), NUMBER))


@fuzz("Motion.eval", _self=pool("motions"), t=MOTION_T)
def _(d):
    call("Motion.eval", d["_self"].eval, d["t"])


@fuzz("Motion.tcp", _self=pool("motions"), t=MOTION_T)
def _(d):
    call("Motion.tcp", d["_self"].tcp, d["t"])


@fuzz("Motion.sample", _self=pool("motions"), period=optional(periods(1e-3)))
def _(d):
    call("Motion.sample", d["_self"].sample, **kw(d))


for _m in ["moves", "blends", "slowed", "unmade_blends", "certificate"]:
    FUZZ[f"Motion.{_m}"] = (
        st.fixed_dictionaries({"_self": pool("motions")}),
        (lambda m: lambda d: call(f"Motion.{m}", getattr(d["_self"], m)))(_m),
    )


# The HTML report: pages written into one temporary folder; soave.view of a Motion, of folders
# that are no `soave run` output (refused by name) and of things that are neither.
REPORT_DIR = __import__("tempfile").mkdtemp(prefix="soave-fuzz-report-")
REPORT_PATH = os.path.join(REPORT_DIR, "report.html")


@fuzz("Motion.report", _self=pool("motions"), period=optional(periods(1e-3)), title=optional(TEXT),
      source=optional(TEXT))
def _(d):
    call("Motion.report", d["_self"].report, REPORT_PATH, **kw(d))


VIEW_WHAT = st.one_of(
    pool("motions"),
    st.sampled_from([REPORT_DIR, os.path.join(REPORT_DIR, "missing"), REPORT_PATH, ""]),
    NUMBER,
    TEXT,
)


@fuzz("view", what=VIEW_WHAT, robot=optional(TEXT), period=optional(periods(1e-3)))
def _(d):
    what = d["what"]
    kwargs = kw(d, "what")
    call("view", soave.view, what, REPORT_PATH if isinstance(what, soave.Motion) else None, **kwargs)



# Time-optimal path parameterization
@st.composite
def topp_args(draw):
    t, q, m = draw(points())
    d = {"s": t, "q": q, "vmax": draw(st.one_of(P, vector(elements=POSITIVE))), "amax": draw(st.one_of(P, vector(elements=POSITIVE)))}
    for k in ("vmin", "amin"):
        if draw(st.booleans()):
            d[k] = draw(st.one_of(P, vector(elements=POSITIVE)))
    if draw(st.booleans()):
        d["bc"] = draw(BC)
    if draw(st.booleans()):
        d["grid"] = draw(st.one_of(st.integers(-2, 300), st.sampled_from([2**64])))
    for k in ("start_speed", "end_speed"):
        if draw(st.booleans()):
            d[k] = draw(F)
    if draw(st.booleans()):
        d["jerk"] = draw(st.one_of(P, vector(elements=POSITIVE)))
        if draw(st.booleans()):
            d["jerk_min"] = draw(st.one_of(P, vector(elements=POSITIVE)))
    elif draw(st.integers(0, 9)) == 0:
        d["jerk_min"] = draw(P)
    return d


FUZZ["topp"] = (topp_args(), lambda d: call("topp", soave.topp, **d))


def topps():
    s = np.linspace(0, 1, 5)
    q = np.column_stack([np.sin(3 * s), np.cos(2 * s)])
    return [soave.topp(s, q, [1.0, 2.0], [3.0, 4.0], grid=50)]


@fuzz("Topp.eval", _self=pool("topps"), t=TIMES)
def _(d):
    call("Topp.eval", d["_self"].eval, d["t"])


def topp_jerks():
    s = np.linspace(0, 1, 5)
    q = np.column_stack([np.sin(3 * s), np.cos(2 * s)])
    return [
        soave.topp(s, q, [1.0, 2.0], [3.0, 4.0], grid=50, jerk=[20.0, 30.0]),
        soave.topp(s, q, [1.0, 2.0], [3.0, 4.0], grid=50, jerk=np.inf),
    ]


@fuzz("ToppJerk.eval", _self=pool("topp_jerks"), t=TIMES)
def _(d):
    call("ToppJerk.eval", d["_self"].eval, d["t"])


# Properties: read on the pool's objects and on every object a call returns (check_finite).
PROPERTIES = {
    "Plan": ["duration", "start_time", "end_time", "law", "info", "peaks"],
    "MultiPlan": ["duration", "axes", "law", "governing", "peaks"],
    "Path": ["kind", "length", "max_curvature", "start", "end"],
    "Orientation": ["kind", "angle"],
    "TimedPath": ["duration", "peaks", "law"],
    "PoseTrajectory": ["duration", "governing", "peaks"],
    "Robot": [
        "name", "dof", "joint_names", "joint_kinds", "source", "analytic_ik", "limits", "masses",
        "base", "tool",
    ],
    "Program": ["current", "frames", "current_pose"],
    "Motion": ["duration"],
    "Topp": [
        "duration", "grid", "times", "path_speed", "velocity_peaks", "acceleration_peaks",
        "rounds", "stops", "torque_range", "tcp_speed_peak",
    ],
    "ToppJerk": [
        "duration", "topp_duration", "window", "tightening", "local_tightening", "speed_scale",
        "base", "breaks",
        "velocity_peaks", "acceleration_peaks", "jerk_peaks", "torque_range", "tcp_speed_peak",
        "rounds", "boxes",
    ],
}
POOL_OF = {
    "Plan": "plans", "MultiPlan": "multiplans", "Path": "paths", "Orientation": "orientations",
    "TimedPath": "timed_paths", "PoseTrajectory": "poses", "Robot": "robots",
    "Program": "programs", "Motion": "motions", "Topp": "topps", "ToppJerk": "topp_jerks",
}


def programs():
    return [soave.Program(r, np.full(r.dof, 0.1)) for r in robots()]


def properties_of(cls):
    def body(d):
        name = f"{cls}.*properties"
        stat(name)["examples"] += 1
        stat(name)["returned"] += 1
        check_finite(name, d["obj"], cls)

    return (st.fixed_dictionaries({"obj": pool(POOL_OF[cls])}), body)


for _cls in PROPERTIES:
    FUZZ[f"{_cls}.*properties"] = properties_of(_cls)


def fuzzed_names():
    names = set()
    for key in FUZZ:
        if key.endswith(".*properties"):
            cls = key.split(".")[0]
            names.update(f"{cls}.{p}" for p in PROPERTIES[cls])
        else:
            names.add(key)
    return names


def public_names():
    names = set()
    for n in soave.__all__:
        obj = getattr(soave, n)
        if isinstance(obj, type) and issubclass(obj, BaseException):
            continue  # the error classes are what the fuzz expects, not inputs
        if isinstance(obj, type):
            try:
                obj()
            except TypeError as e:
                if "cannot create" not in str(e) and "No constructor defined" not in str(e):
                    names.add(n)
            else:
                names.add(n)
            names.update(f"{n}.{m}" for m in dir(obj) if not m.startswith("_"))
        elif callable(obj):
            names.add(n)
    return names


def test_every_public_name_is_fuzzed():
    public, fuzzed = public_names(), fuzzed_names()
    assert public - fuzzed == set(), "public names the fuzz does not call"
    assert fuzzed - public == set(), "fuzzed names that are not public"


PER_TARGET = max(10, math.ceil(TOTAL / len(FUZZ)))


def make_test(key, examples):
    strategy, body = FUZZ[key]

    @settings(
        max_examples=examples,
        derandomize=not RANDOM,
        database=None if not RANDOM else settings.default.database,
        deadline=None,
        suppress_health_check=list(HealthCheck),
        print_blob=True,
    )
    @given(strategy)
    def test(d):
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            body(d)

    test.__name__ = f"test_fuzz[{key}]"
    return test


# Examples a target could not use (hypothesis stops early on a small input space, such as a
# method without arguments on a pool of four objects) go to the targets after it, so that a run
# makes its whole budget.
CARRY = [0]


def examples_run():
    return sum(s["examples"] for s in STATS.values())


@pytest.mark.parametrize("key", sorted(FUZZ))
def test_fuzz(key):
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    limit = MEMORY if hard == resource.RLIM_INFINITY else min(MEMORY, hard)
    resource.setrlimit(resource.RLIMIT_AS, (limit, hard))
    budget, before = PER_TARGET + CARRY[0], examples_run()
    try:
        make_test(key, budget)()
    finally:
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))
        CARRY[0] = max(0, budget - (examples_run() - before))


def test_zz_write_report():
    """Last in this file: the report of the run (and the figures a reader checks)."""
    examples = sum(s["examples"] for s in STATS.values())
    report = {
        "budget": TOTAL,
        "per_target": PER_TARGET,
        "targets": len(FUZZ),
        "examples": examples,
        "failures": FAILURES,
        "slowest_s": max((s["slowest_s"] for s in STATS.values()), default=0.0),
        "names": STATS,
    }
    if REPORT:
        with open(REPORT, "w") as f:
            json.dump(report, f, indent=1, sort_keys=True)
    assert FAILURES == []
