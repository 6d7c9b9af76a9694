"""soave.topp against toppra 0.6 on the same seeded 6/7-joint spline problems, in one process:
solve time (median of 5), duration, and the largest limit excess resampled at 1 kHz."""

import time

import numpy as np
import toppra as ta
import toppra.algorithm as talgo
import toppra.constraint as tcons

import soave

ta.setup_logging("WARNING")


def problem(seed):
    rng = np.random.default_rng(seed)
    dof = 6 if seed % 2 == 0 else 7
    n = int(rng.integers(5, 21))
    return np.linspace(0, 1, n), rng.uniform(-2, 2, (n, dof)), rng.uniform(0.5, 3, dof), rng.uniform(1, 10, dof)


def peer(s, way, v, a):
    path = ta.SplineInterpolator(s, way, bc_type="clamped")
    cons = [tcons.JointVelocityConstraint(np.c_[-v, v]), tcons.JointAccelerationConstraint(np.c_[-a, a])]
    return talgo.TOPPRA(cons, path, parametrizer="ParametrizeConstAccel").compute_trajectory()


def timed(f, reps=5):
    ts, out = [], None
    for _ in range(reps):
        t0 = time.perf_counter()
        out = f()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts)) * 1e3, out


def excess(qd, qdd, v, a):
    return max((np.abs(qd) / v).max(), (np.abs(qdd) / a).max()) - 1.0


print("| seed | dof | points | soave [ms] | toppra [ms] | soave T [s] | toppra T [s] | T ratio | soave excess | toppra excess |")
print("|---|---|---|---|---|---|---|---|---|---|")
for seed in range(8):
    s, way, v, a = problem(seed)
    ms_s, ours = timed(lambda: soave.topp(s, way, v, a))
    ms_t, theirs = timed(lambda: peer(s, way, v, a))
    t1 = np.arange(0, ours.duration, 1e-3)
    _, qd, qdd = ours.eval(t1)
    t2 = np.arange(0, theirs.duration, 1e-3)
    e_s, e_t = excess(qd, qdd, v, a), excess(theirs(t2, 1), theirs(t2, 2), v, a)
    print(f"| {seed} | {len(v)} | {len(s)} | {ms_s:.1f} | {ms_t:.1f} | {ours.duration:.4f} | {theirs.duration:.4f} | "
          f"{ours.duration / theirs.duration:.5f} | {max(e_s, 0):.1e} | {e_t * 100:.2f} % |")


# --- with torque limits, against the grid size ---------------------------------------------

robot = soave.Robot.builtin("puma560")
rng = np.random.default_rng(1000)
n = 8
s_t = np.linspace(0, 1, n)
way_t = rng.uniform(-1.2, 1.2, (n, 6))
v_t, a_t = np.full(6, 2.0), np.full(6, 10.0)
tau_t = 0.6 * robot.limits["effort"]


def peer_torque(grid):
    path = ta.SplineInterpolator(s_t, way_t, bc_type="clamped")

    def inv_dyn(q, qd, qdd):
        return robot.rnea(q, qd, qdd, friction=False)

    cons = [
        tcons.JointVelocityConstraint(np.c_[-v_t, v_t]),
        tcons.JointAccelerationConstraint(np.c_[-a_t, a_t]),
        tcons.JointTorqueConstraint(inv_dyn, np.c_[-tau_t, tau_t], np.zeros(6)),
    ]
    algo = talgo.TOPPRA(cons, path, gridpoints=np.linspace(0, 1, grid + 1), parametrizer="ParametrizeConstAccel")
    return algo.compute_trajectory()


def torque_excess(q, qd, qdd):
    t = np.array([robot.rnea(q[k], qd[k], qdd[k], friction=False) for k in range(len(q))])
    return (np.abs(t) / tau_t).max() - 1.0


print()
print("PUMA 560, 6 joints, 8 waypoints; velocity, acceleration and torque limits (friction off on both sides)")
print("| grid | soave [ms] | toppra [ms] | ratio | soave [µs/point] | toppra [µs/point] | soave T [s] | toppra T [s] | soave torque excess | toppra torque excess |")
print("|---|---|---|---|---|---|---|---|---|---|")
for grid in (100, 300, 1000, 3000, 10000):
    reps = 5 if grid <= 3000 else 3
    ms_s, ours = timed(lambda: soave.topp(s_t, way_t, v_t, a_t, robot=robot, torque=tau_t, friction=False, grid=grid), reps)
    ms_t, theirs = timed(lambda: peer_torque(grid), reps)
    t1 = np.arange(0, ours.duration, 1e-3)
    e_s = torque_excess(*ours.eval(t1))
    t2 = np.arange(0, theirs.duration, 1e-3)
    e_t = torque_excess(theirs(t2), theirs(t2, 1), theirs(t2, 2))
    print(f"| {grid} | {ms_s:.2f} | {ms_t:.1f} | {ms_t / ms_s:.1f} | {1e3 * ms_s / grid:.2f} | {1e3 * ms_t / grid:.1f} | "
          f"{ours.duration:.5f} | {theirs.duration:.5f} | {'none' if e_s <= 1e-9 else f'{e_s:.1e}'} | {max(e_t, 0) * 100:.1f} % |")
