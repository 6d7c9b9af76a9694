"""soave.topp against toppra (the peer) on the same seeded spline problems, and its limits
resampled at 1 kHz and at random times."""

import numpy as np
import pytest

import soave

from oracle import require  # noqa: E402

ta = require("toppra")
import toppra.algorithm as talgo  # noqa: E402
import toppra.constraint as tcons  # noqa: E402

ta.setup_logging("WARNING")


def problem(seed):
    rng = np.random.default_rng(seed)
    dof = 6 if seed % 2 == 0 else 7
    n = int(rng.integers(5, 21))
    s = np.linspace(0.0, 1.0, n)
    way = rng.uniform(-2.0, 2.0, (n, dof))
    v = rng.uniform(0.5, 3.0, dof)
    a = rng.uniform(1.0, 10.0, dof)
    return s, way, v, a


def excess(qd, qdd, v, a):
    return max((np.abs(qd) / v).max(), (np.abs(qdd) / a).max()) - 1.0


def toppra_solve(s, way, v, a):
    path = ta.SplineInterpolator(s, way, bc_type="clamped")
    cons = [tcons.JointVelocityConstraint(np.c_[-v, v]), tcons.JointAccelerationConstraint(np.c_[-a, a])]
    return talgo.TOPPRA(cons, path, parametrizer="ParametrizeConstAccel").compute_trajectory()


@pytest.mark.parametrize("seed", range(8))
def test_duration_within_half_a_percent_of_toppra_and_no_violation(seed):
    s, way, v, a = problem(seed)
    ours = soave.topp(s, way, v, a)
    peer = toppra_solve(s, way, v, a)
    # Same path: soave's spline and scipy's clamped spline through the same points.
    q0, _, _ = ours.eval(np.array([0.0, ours.duration]))
    assert np.allclose(q0, way[[0, -1]], atol=1e-12)
    assert ours.duration <= peer.duration * 1.005, (ours.duration, peer.duration)
    rng = np.random.default_rng(100 + seed)
    for t in (np.arange(0.0, ours.duration, 1e-3), rng.uniform(0.0, ours.duration, 5000)):
        _, qd, qdd = ours.eval(t)
        assert excess(qd, qdd, v, a) <= 1e-9
    assert np.all(ours.velocity_peaks <= v * (1 + 1e-9))
    assert np.all(ours.acceleration_peaks <= a * (1 + 1e-9))
    # toppra's own result, resampled the same way, exceeds its acceleration limits (recorded
    # in docs/topp.md); soave's never does.
    tt = np.arange(0.0, peer.duration, 1e-3)
    assert excess(peer(tt, 1), peer(tt, 2), v, a) > 0.0


def test_straight_path_matches_the_trapezoid():
    # q = s d on s in [0, 1]: V = min v/|d| = 1, A = min a/|d| = 4, T = 1/V + V/A = 1.25.
    d = np.array([2.0, -1.0, 0.5])
    s = np.linspace(0, 1, 5)
    way = np.outer(s, d)
    r = soave.topp(s, way, [2.0, 2.0, 2.0], [8.0, 4.0, 2.0], bc="natural", grid=96)
    assert r.duration == pytest.approx(1.25, rel=1e-12)


def test_errors_name_the_parameter():
    s, way, v, a = problem(0)
    with pytest.raises(soave.InvalidInputError, match="vmax"):
        soave.topp(s, way, v[:2], a)
    with pytest.raises(soave.InvalidInputError, match="velocity_upper\\[0\\]"):
        soave.topp(s, way, 0.0, a)
    with pytest.raises(soave.InfeasibleError, match="at s = 1.000000 .* limited by joint [0-9] acceleration"):
        soave.topp(s, way, v, a, end_speed=1e3)
    with pytest.raises(soave.InfeasibleError, match="unbounded"):
        soave.topp(s, np.zeros_like(way), v, a)


# --- torque limits through the inverse dynamics, against toppra's JointTorqueConstraint ------

from oracle import needs, optional  # noqa: E402

pin = optional("pinocchio")
pybullet_data = optional("pybullet_data")
needs_pin = needs(pin, pybullet_data, reason="pinocchio and pybullet_data are the torque oracle")

IIWA = "kuka_iiwa/model.urdf"


def arm(name):
    if name == "iiwa":
        if pybullet_data is None:
            pytest.skip("pybullet_data ships the URDF arm")
        import os

        return soave.Robot.from_urdf(os.path.join(pybullet_data.getDataPath(), IIWA))
    return soave.Robot.builtin(name)


def torque_problem(seed, robot):
    """A seeded spline through 5-11 random waypoints, with torque limits tight enough to bind
    and loose enough that gravity along the path is held."""
    rng = np.random.default_rng(1000 + seed)
    dof = robot.dof
    n = int(rng.integers(5, 12))
    s = np.linspace(0.0, 1.0, n)
    way = rng.uniform(-1.2, 1.2, (n, dof))
    v = rng.uniform(1.0, 3.0, dof)
    a = rng.uniform(5.0, 20.0, dof)
    dense = ta.SplineInterpolator(s, way, bc_type="clamped")(np.linspace(0, 1, 400))
    g = np.max(np.abs([robot.gravity_torques(q) for q in dense]), axis=0)
    effort = np.minimum(robot.limits["effort"], 60.0)
    tau = 1.1 * g + rng.uniform(0.03, 0.15, dof) * effort
    return s, way, v, a, tau


def toppra_torque(robot, s, way, v, a, tau):
    path = ta.SplineInterpolator(s, way, bc_type="clamped")

    def inv_dyn(q, qd, qdd):
        return robot.rnea(q, qd, qdd, friction=False)

    cons = [
        tcons.JointVelocityConstraint(np.c_[-v, v]),
        tcons.JointAccelerationConstraint(np.c_[-a, a]),
        tcons.JointTorqueConstraint(inv_dyn, np.c_[-tau, tau], np.zeros(len(v))),
    ]
    return talgo.TOPPRA(cons, path, parametrizer="ParametrizeConstAccel").compute_trajectory()


def torque_excess(robot, q, qd, qdd, tau, **kw):
    t = np.array([robot.rnea(q[k], qd[k], qdd[k], **kw) for k in range(len(q))])
    return (np.abs(t) / tau).max() - 1.0


def resample(r, seed):
    rng = np.random.default_rng(200 + seed)
    return np.concatenate([np.arange(0.0, r.duration, 1e-3), rng.uniform(0.0, r.duration, 2000)])


@pytest.mark.parametrize("name,seed", [(n, k) for n in ("puma560", "ur5e", "iiwa") for k in range(3)])
def test_torque_limits_against_toppra_and_no_violation(name, seed):
    robot = arm(name)
    s, way, v, a, tau = torque_problem(seed, robot)
    ours = soave.topp(s, way, v, a, robot=robot, torque=tau, friction=False)
    peer = toppra_torque(robot, s, way, v, a, tau)
    assert ours.duration <= peer.duration * 1.005, (ours.duration, peer.duration)
    t = resample(ours, seed)
    q, qd, qdd = ours.eval(t)
    assert excess(qd, qdd, v, a) <= 1e-9
    e_ours = torque_excess(robot, q, qd, qdd, tau, friction=False)
    assert e_ours <= 1e-9, e_ours
    # The torque limits bind: without them the same path is faster.
    assert soave.topp(s, way, v, a).duration < ours.duration * 0.999
    lo, hi = ours.torque_range
    assert np.all(hi <= tau * (1 + 1e-9)) and np.all(lo >= -tau * (1 + 1e-9))
    tt = np.arange(0.0, peer.duration, 1e-3)
    e_peer = torque_excess(robot, peer(tt), peer(tt, 1), peer(tt, 2), tau, friction=False)
    print(f"{name} {seed}: soave {ours.duration:.5f} s toppra {peer.duration:.5f} s "
          f"ratio {ours.duration / peer.duration:.5f}; torque excess soave {e_ours:.2e} toppra {e_peer:.2e}")


@pytest.mark.parametrize("name,seed", [(n, k) for n in ("puma560", "ur5e", "iiwa") for k in range(3)])
def test_torque_limits_hold_on_coarse_grids(name, seed):
    # Grids of 10 and 30 intervals: the certificate bounds the torque over each long interval
    # by sub-intervals instead of refusing it; the torque is kept at 1 kHz and at random times,
    # and the duration stays within a stated share of the default grid's (measured: +47 % to
    # +97 % at 10 intervals, +11 % to +38 % at 30: the cost of one path acceleration over each
    # long interval, as without torque limits).
    robot = arm(name)
    s, way, v, a, tau = torque_problem(seed, robot)
    fine = soave.topp(s, way, v, a, robot=robot, torque=tau, friction=False).duration
    for grid, most in ((10, 2.1), (30, 1.45)):
        r = soave.topp(s, way, v, a, robot=robot, torque=tau, friction=False, grid=grid)
        q, qd, qdd = r.eval(np.concatenate([resample(r, seed), np.asarray(r.times)]))
        assert excess(qd, qdd, v, a) <= 1e-9
        assert torque_excess(robot, q, qd, qdd, tau, friction=False) <= 1e-9
        assert fine <= r.duration <= most * fine, (grid, r.duration, fine)
        print(f"{name} {seed} grid {grid}: {r.duration:.4f} s against {fine:.4f} s ({r.duration / fine - 1:+.1%})")


def test_the_benchmark_problem_on_coarse_grids():
    # bench/bench_topp.py's problem: the torque limits (60 % of the effort) do not bind on this
    # path, so each grid's duration is the one without them.
    robot = soave.Robot.builtin("puma560")
    rng = np.random.default_rng(1000)
    s = np.linspace(0, 1, 8)
    way = rng.uniform(-1.2, 1.2, (8, 6))
    v, a, tau = np.full(6, 2.0), np.full(6, 10.0), 0.6 * robot.limits["effort"]
    for grid in (10, 30):
        r = soave.topp(s, way, v, a, robot=robot, torque=tau, friction=False, grid=grid)
        k = soave.topp(s, way, v, a, grid=grid)
        assert abs(r.duration - k.duration) <= 1e-9 * k.duration
        q, qd, qdd = r.eval(np.concatenate([resample(r, grid), np.asarray(r.times)]))
        assert torque_excess(robot, q, qd, qdd, tau, friction=False) <= 1e-9
        lo, hi = r.torque_range
        assert np.all(hi <= tau) and np.all(lo >= -tau)


@needs_pin
@pytest.mark.parametrize("seed", range(2))
def test_urdf_arm_torques_checked_by_pinocchio(seed):
    # The independent check: pinocchio's RNEA on the same URDF (rigid bodies: URDF has no
    # armature, and friction is switched off on both sides).
    import os

    robot = arm("iiwa")
    m = pin.buildModelFromUrdf(os.path.join(pybullet_data.getDataPath(), IIWA))
    d = m.createData()
    s, way, v, a, tau = torque_problem(10 + seed, robot)
    r = soave.topp(s, way, v, a, robot=robot, torque=tau, friction=False)
    q, qd, qdd = r.eval(resample(r, seed))
    t = np.array([pin.rnea(m, d, q[k], qd[k], qdd[k]).copy() for k in range(len(q))])
    assert (np.abs(t) / tau).max() <= 1 + 1e-9
    assert (np.abs(t) / tau).max() > 0.999  # the limit is reached


def test_friction_is_respected_when_resampled():
    robot = soave.Robot.builtin("puma560")
    s, way, v, a, tau = torque_problem(3, robot)
    tau = tau + 30.0  # room for the Coulomb friction of the heavy joints
    r = soave.topp(s, way, v, a, robot=robot, torque=tau)
    q, qd, qdd = r.eval(resample(r, 3))
    e = torque_excess(robot, q, qd, qdd, tau)  # every term, friction included
    assert -0.01 < e <= 1e-9, e


def test_friction_near_the_torque_limits_solves_every_feasible_scale():
    # Issue 12: the base joint's Coulomb friction (27.2 N·m backward) nearly fills its limit.
    # The scales down to 0.85 are feasible (gravity + Coulomb stay inside: at 0.85 within
    # 0.27 %; slowing the friction-free timing uniformly by 4-256x holds every torque); they
    # were refused with "the path velocity ... needed at s = ... cannot be reached".
    robot = soave.Robot.builtin("puma560")
    s, way, v, a, tau = torque_problem(3, robot)
    last = 0.0
    for f in [1.0, 0.98, 0.96, 0.93, 0.9, 0.87, 0.85]:
        t = (tau + 30) * f
        r = soave.topp(s, way, v, a, robot=robot, torque=t, friction=True)
        if r.duration < 100:
            times = resample(r, 3)
        else:  # 1 kHz over 566 s is too slow here: 20 000 random times
            times = np.random.default_rng(5).uniform(0.0, r.duration, 20000)
        q, qd, qdd = r.eval(times)
        assert excess(qd, qdd, v, a) <= 1e-9, f
        e = torque_excess(robot, q, qd, qdd, t)  # every term, friction included
        assert e <= 1e-9, (f, e)
        assert r.duration >= last * (1 - 1e-9), (f, r.duration, last)
        last = r.duration
    # Past the edge (gravity + Coulomb of joint 0 at 1.06 of its limit at 0.8): the joint, the
    # terms, the place and the limit.
    with pytest.raises(soave.InfeasibleError, match=r"joint 0 needs -27\.24 N·m at low speed "
                       r"\(gravity 0 \+ Coulomb -27\.24\) at s = 0\.99\d+, below its lower "
                       r"torque limit -25\.70"):
        soave.topp(s, way, v, a, robot=robot, torque=(tau + 30) * 0.8, friction=True)


def test_torque_below_gravity_names_joint_and_place():
    robot = soave.Robot.builtin("puma560")
    s = np.array([0.0, 1.0])
    way = np.array([[0.0] * 6, [0.5, 0, 0, 0, 0, 0]])
    tau = robot.limits["effort"].copy()
    tau[1] = 5.0
    with pytest.raises(soave.InfeasibleError, match="torque limit of joint 1 is below gravity: at s = 0.000000"):
        soave.topp(s, way, 2.0, 5.0, robot=robot, torque=tau)
    with pytest.raises(soave.InvalidInputError, match="robot"):
        soave.topp(s, way, 2.0, 5.0, torque=tau)
    with pytest.raises(soave.InvalidInputError, match="torque\\[2\\]"):
        soave.topp(s, way, 2.0, 5.0, robot=robot, torque=[1, 1, -1, 1, 1, 1])


def test_tcp_speed_limit_holds():
    robot = soave.Robot.builtin("ur5e")
    s, way, v, a = problem(2)
    way = way[:, :6] * 0.6
    r = soave.topp(s, way, v[:6], a[:6], robot=robot, tcp_speed=0.3)
    q, qd, _ = r.eval(resample(r, 9))
    speed = np.array([np.linalg.norm(robot.jacobian(q[k])[:3] @ qd[k]) for k in range(len(q))])
    assert speed.max() <= 0.3 * (1 + 1e-9)
    assert speed.max() > 0.299
    assert r.tcp_speed_peak <= 0.3 * (1 + 1e-9)


def test_degenerate_paths_with_torque_and_tool_speed():
    # Each gives a result whose every sample is finite and within the limits, or a clear error.
    robot = soave.Robot.builtin("ur5e")
    tau = 0.5 * robot.limits["effort"]
    base = np.array([0.3, -1.2, 1.1, -1.4, 1.2, 0.4])
    kw = dict(robot=robot, torque=tau, tcp_speed=0.5)

    def check(r):
        q, qd, qdd = r.eval(resample(r, 4))
        assert np.isfinite(q).all() and np.isfinite(qd).all() and np.isfinite(qdd).all()
        assert torque_excess(robot, q, qd, qdd, tau) <= 1e-9
        speed = np.array([np.linalg.norm(robot.jacobian(q[k])[:3] @ qd[k]) for k in range(len(q))])
        assert speed.max() <= 0.5 * (1 + 1e-9)

    # Duplicate waypoints.
    way = base + np.array([0.0, 0.4, 0.4, -0.2])[:, None]
    check(soave.topp(np.linspace(0, 1, 4), way, 2.0, 8.0, **kw))
    # A full reversal (out and back along the same joint path: a cusp at the middle).
    way = base + np.array([0.0, 0.5, 0.0])[:, None] * np.linspace(-1, 1, 6)
    check(soave.topp(np.linspace(0, 1, 3), way, 2.0, 8.0, **kw))
    # Through the wrist (joint 4 through 0) and elbow (joint 2 through 0) singularities.
    way = np.tile(base, (3, 1))
    way[:, 2] = [0.6, 0.0, -0.6]
    way[:, 4] = [0.5, 0.0, -0.5]
    check(soave.topp(np.linspace(0, 1, 3), way, 2.0, 8.0, **kw))
    # A path that does not move, and one of zero length in s: clear errors, no NaN.
    with pytest.raises(soave.InfeasibleError, match="unbounded"):
        soave.topp(np.linspace(0, 1, 4), np.tile(base, (4, 1)), 2.0, 8.0, **kw)
    with pytest.raises(soave.InvalidInputError, match="invalid s: must be strictly increasing"):
        soave.topp(np.zeros(2), np.tile(base, (2, 1)), 2.0, 8.0, **kw)


# --- the jerk limit: the TOPP result smoothed, every limit certified (soave.topp(..., jerk=)) ----

ruckig = optional("ruckig")
needs_ruckig = needs(ruckig, reason="ruckig is the jerk-limited time-optimal oracle")


def ruckig_duration(h, v, a, j):
    otg = ruckig.Ruckig(1)
    inp = ruckig.InputParameter(1)
    inp.current_position, inp.target_position = [0.0], [h]
    inp.current_velocity, inp.target_velocity = [0.0], [0.0]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [v], [a], [j]
    traj = ruckig.Trajectory(1)
    assert otg.calculate(inp, traj) in (ruckig.Result.Working, ruckig.Result.Finished)
    return traj.duration


def jerk_excess(r, times, v, a, j, vmin=None, amin=None, jmin=None):
    """Largest relative excess of the velocity, acceleration and jerk limits (<= 0: within)."""
    q, qd, qdd, qj = r.eval(times)
    assert np.isfinite(q).all() and np.isfinite(qd).all() and np.isfinite(qdd).all() and np.isfinite(qj).all()
    vmin = -v if vmin is None else vmin
    amin = -a if amin is None else amin
    jmin = -j if jmin is None else jmin

    def side(x, lo, hi):
        return np.where(x >= 0, x / hi, x / lo)

    # The certified peaks are never below a resampled value.
    for x, peak in ((qd, r.velocity_peaks), (qdd, r.acceleration_peaks), (qj, r.jerk_peaks)):
        assert (np.abs(x) <= peak * (1 + 1e-12) + 1e-300).all()
    return max(side(qd, vmin, v).max(), side(qdd, amin, a).max(), side(qj, jmin, j).max()) - 1.0


@needs_ruckig
def test_jerk_on_one_joint_is_ruckig_where_the_acceleration_is_reached_and_it_cruises():
    # A straight joint move (natural spline through two points: a line) under v, a, j. Where
    # the minimum-time profile reaches amax and cruises for longer than amax/jmax, soave's
    # smoothing of the trapezoid over T = amax/jmax is that profile: never shorter than ruckig's
    # optimum, and within 0.1 % of it (the room the window search leaves).
    rng = np.random.default_rng(12)
    worst, done = 0.0, 0
    while done < 12:
        h = rng.uniform(0.5, 3.0) * rng.choice([-1.0, 1.0])
        v, a = rng.uniform(0.5, 2.0), rng.uniform(1.0, 10.0)
        j = rng.uniform(5.0, 40.0) * a
        ramp, cruise = v / a, abs(h) / v - v / a
        if not (a / j <= ramp and a / j <= cruise):
            continue
        r = soave.topp([0.0, 1.0], [[0.0], [h]], v, a, bc="natural", jerk=j)
        ref = ruckig_duration(h, v, a, j)
        ratio = r.duration / ref
        assert ratio >= 1.0 - 1e-9, (h, v, a, j, ratio)
        assert ratio <= 1.001, (h, v, a, j, ratio)
        worst = max(worst, ratio - 1.0)
        t = np.concatenate([np.arange(0.0, r.duration, 1e-3), rng.uniform(0.0, r.duration, 2000)])
        assert jerk_excess(r, t, np.array([v]), np.array([a]), np.array([j])) <= 1e-9
        done += 1
    print(f"one joint against ruckig: at most {100 * worst:.4f} % longer")


@needs_ruckig
def test_jerk_on_one_joint_where_the_window_outgrows_the_ramp_or_the_cruise():
    # V = 1, A = 4 over h = 1: the TOPP trapezoid ramps for 0.25 s and cruises for 0.75 s. With
    # J = 10 the window A/J = 0.4 s is longer than the ramp: 1.1 % longer than the optimum. With
    # J = 4 a window between the cruise and the whole motion would average the acceleration with
    # the deceleration, so at full speed the window is the whole motion (25 % longer); a slower
    # TOPP result with a shorter window is 9.7 % longer.
    for j, lo, hi in ((10.0, 1.0105, 1.0115), (4.0, 1.0965, 1.0975)):
        r = soave.topp([0.0, 1.0], [[0.0], [1.0]], 1.0, 4.0, bc="natural", jerk=j)
        ratio = r.duration / ruckig_duration(1.0, 1.0, 4.0, j)
        assert lo <= ratio <= hi, (j, ratio)
        assert r.topp_duration == pytest.approx(1.25, rel=1e-12)


@pytest.mark.parametrize("seed", range(4))
def test_jerk_limited_splines_hold_every_limit_and_cost_little(seed):
    s, way, v, a = problem(seed)
    rng = np.random.default_rng(300 + seed)
    vmin, amin = -v * rng.uniform(0.5, 1.0, len(v)), -a * rng.uniform(0.5, 1.0, len(a))
    costs = []
    for factor, most in ((40.0, 0.01), (10.0, 0.03)):
        j = factor * a
        r = soave.topp(s, way, v, a, vmin=vmin, amin=amin, bc="natural", jerk=j)
        assert isinstance(r, soave.ToppJerk)
        assert r.duration >= r.topp_duration * (1 - 1e-12)
        plain = soave.topp(s, way, v, a, vmin=vmin, amin=amin, bc="natural")
        assert r.topp_duration == pytest.approx(plain.duration, rel=1e-12)
        cost = r.duration / r.topp_duration - 1.0
        costs.append(cost)
        assert cost <= most, (factor, cost)
        t = resample(r, seed)
        assert jerk_excess(r, t, v, a, j, vmin, amin) <= 1e-9
        q, qd, qdd, qj = r.eval([0.0, r.duration])
        assert np.abs(qd).max() <= 1e-9 and np.abs(qdd).max() <= 1e-9
        assert q[1] == pytest.approx(way[-1], abs=1e-9)
        assert set(r.tightening) == {"velocity", "acceleration", "torque", "tcp_speed"}
        for a0, b0, f in r.local_tightening:
            assert s[0] <= a0 <= b0 <= s[-1] and 0.0 < f < 1.0
        assert isinstance(r.base, soave.Topp) and r.base.duration <= r.duration
    print(f"seed {seed}: jerk 40 a costs {100 * costs[0]:.2f} %, 10 a {100 * costs[1]:.2f} %")


def test_jerk_with_torque_and_friction_on_the_puma560():
    robot = soave.Robot.builtin("puma560")
    s, way, v, a, tau = torque_problem(4, robot)
    tau = tau + 30.0  # room for the Coulomb friction of the heavy joints
    r = soave.topp(s, way, v, a, robot=robot, torque=tau, jerk=200.0)
    # 10.947 s against 10.803 s for the plain TOPP result (+1.3 %).
    assert r.duration <= 1.03 * r.topp_duration
    t = resample(r, 5)
    assert jerk_excess(r, t, v, a, np.full(len(v), 200.0)) <= 1e-9
    q, qd, qdd, _ = r.eval(t)
    e = torque_excess(robot, q, qd, qdd, tau)  # every term, friction included
    assert -0.05 < e <= 1e-9, e
    lo, hi = r.torque_range
    assert (hi <= tau * (1 + 1e-9)).all() and (lo >= -tau * (1 + 1e-9)).all()
    print(f"puma560 jerk 200: {r.duration:.4f} s against TOPP {r.topp_duration:.4f} s, torque excess {e:.2e}")


def test_jerk_errors_name_the_parameter_the_value_and_what_is_allowed():
    s, way, v, a = problem(0)
    dof = way.shape[1]
    with pytest.raises(soave.InvalidInputError, match="invalid jerk\\[1\\] = 0: a jerk limit > 0"):
        soave.topp(s, way, v, a, jerk=[5.0, 0.0] + [5.0] * (dof - 2))
    with pytest.raises(soave.InvalidInputError, match="invalid jerk\\[0\\] = NaN"):
        soave.topp(s, way, v, a, jerk=np.nan)
    with pytest.raises(soave.InvalidInputError, match="invalid jerk: has 2 values; expected 1 or"):
        soave.topp(s, way, v, a, jerk=[1.0, 2.0])
    with pytest.raises(soave.InvalidInputError, match="invalid jerk_min\\[0\\] = 3: a jerk limit < 0"):
        soave.topp(s, way, v, a, jerk=5.0, jerk_min=3.0)
    # absurd magnitudes are refused at once (they used to give 1e19 s motions, an internal
    # error or a search of minutes); a column view is read like a contiguous array
    with pytest.raises(soave.InvalidInputError, match="invalid jerk\\[0\\] = .*at most 1e9"):
        soave.topp(s, way, v, a, jerk=1e300)
    with pytest.raises(soave.InvalidInputError, match="smoothing window"):
        soave.topp(s, way, v, a, jerk=1e-300)
    col = np.full((dof, 3), 50.0)[:, 1]
    assert soave.topp(s, way, v, a, jerk=col).duration == soave.topp(s, way, v, a, jerk=np.full(dof, 50.0)).duration
    with pytest.raises(soave.InvalidInputError, match="jerk_min: given without jerk"):
        soave.topp(s, way, v, a, jerk_min=-3.0)
    with pytest.raises(soave.InvalidInputError, match="invalid start_speed = 0.5: 0 with a jerk limit"):
        soave.topp(s, way, v, a, jerk=5.0, start_speed=0.5)
    with pytest.raises(soave.SoaveError, match="unbounded"):
        soave.topp(s, np.zeros_like(way), v, a, jerk=5.0)
    # An infinite jerk limit is none: the plain TOPP result, certified again.
    r = soave.topp(s, way, v, a, jerk=np.inf)
    assert r.window == 0.0
    assert r.duration == pytest.approx(soave.topp(s, way, v, a).duration, rel=2e-4)
