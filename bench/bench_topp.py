"""soave.topp against toppra 0.6 on the same problems, in one process, the two calls alternating
so that both see the same load: solve time (median of the runs, CPU time of the process and
wall time), duration, and the largest limit excess resampled at 1 kHz.

Part 1: seeded 6/7-joint spline problems with velocity and acceleration limits.
Part 2: the PUMA 560 with velocity, acceleration and torque limits, against the grid size, on
two problems: torque limits that do not bind on the path, and torque limits that do.

numpy's BLAS runs single-threaded (set before numpy loads, unless set already): soave runs
single-threaded, and BLAS threads spinning after a toppra call count in the process CPU time
of the calls after it (on this 2-core machine they made toppra slower in wall time too)."""

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import time  # noqa: E402

import numpy as np  # noqa: E402
import toppra as ta  # noqa: E402
import toppra.algorithm as talgo  # noqa: E402
import toppra.constraint as tcons  # noqa: E402

import soave  # noqa: E402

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


def alternate(f, g, reps):
    """Runs f and g in turn `reps` times: their results and median (CPU, wall) times [ms]."""
    times = {f: ([], []), g: ([], [])}
    out = {}
    for _ in range(reps):
        for h in (f, g):
            c0, w0 = time.process_time(), time.perf_counter()
            out[h] = h()
            times[h][0].append(time.process_time() - c0)
            times[h][1].append(time.perf_counter() - w0)
    med = {h: (float(np.median(c)) * 1e3, float(np.median(w)) * 1e3) for h, (c, w) in times.items()}
    return out[f], med[f], out[g], med[g]


def excess(qd, qdd, v, a):
    return max((np.abs(qd) / v).max(), (np.abs(qdd) / a).max()) - 1.0


print("Velocity and acceleration limits; times: median of 5, CPU [ms] / wall [ms]")
print("| seed | dof | points | soave CPU / wall [ms] | toppra CPU / wall [ms] | ratio (CPU) | soave T [s] | toppra T [s] | T ratio | soave excess | toppra excess |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for seed in range(8):
    s, way, v, a = problem(seed)
    ours, (c_s, w_s), theirs, (c_t, w_t) = alternate(lambda: soave.topp(s, way, v, a), lambda: peer(s, way, v, a), 5)
    t1 = np.arange(0, ours.duration, 1e-3)
    _, qd, qdd = ours.eval(t1)
    t2 = np.arange(0, theirs.duration, 1e-3)
    e_s, e_t = excess(qd, qdd, v, a), excess(theirs(t2, 1), theirs(t2, 2), v, a)
    print(f"| {seed} | {len(v)} | {len(s)} | {c_s:.2f} / {w_s:.2f} | {c_t:.1f} / {w_t:.1f} | {c_t / c_s:.1f} | "
          f"{ours.duration:.4f} | {theirs.duration:.4f} | {ours.duration / theirs.duration:.5f} | "
          f"{'none' if e_s <= 1e-9 else f'{e_s:.1e}'} | {e_t * 100:.2f} % |")


# --- with torque limits, against the grid size ---------------------------------------------

robot = soave.Robot.builtin("puma560")
rng = np.random.default_rng(1000)
n = 8
s_t = np.linspace(0, 1, n)
way_t = rng.uniform(-1.2, 1.2, (n, 6))
# (title, torque limits as a share of the effort limits, velocity, acceleration limits)
PROBLEMS = [
    ("torque limits 60 % of effort, velocity 2 rad/s, acceleration 10 rad/s² (the torque does not bind)", 0.6, 2.0, 10.0),
    ("torque limits 25 % of effort, velocity 4 rad/s, acceleration 40 rad/s² (the torque binds)", 0.25, 4.0, 40.0),
]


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


for title, share, vmax, amax in PROBLEMS:
    v_t, a_t = np.full(6, vmax), np.full(6, amax)
    tau_t = share * robot.limits["effort"]
    print()
    print(f"PUMA 560, 6 joints, 8 waypoints; {title}; friction off on both sides;")
    print("toppra on the same uniform grid; times: median of 9 (5 at 10000), CPU [ms] / wall [ms]; "
          "T kin: soave's duration without the torque limits")
    print("| grid | soave CPU / wall [ms] | toppra CPU / wall [ms] | ratio CPU (wall) | soave CPU [µs/point] | toppra CPU [µs/point] | soave T [s] | toppra T [s] | T kin [s] | soave torque excess | toppra torque excess |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for grid in (100, 300, 1000, 3000, 10000):
        reps = 9 if grid <= 3000 else 5
        ours, (c_s, w_s), theirs, (c_t, w_t) = alternate(
            lambda: soave.topp(s_t, way_t, v_t, a_t, robot=robot, torque=tau_t, friction=False, grid=grid),
            lambda: peer_torque(grid),
            reps,
        )
        kin = soave.topp(s_t, way_t, v_t, a_t, grid=grid).duration
        t1 = np.arange(0, ours.duration, 1e-3)
        e_s = torque_excess(*ours.eval(t1))
        t2 = np.arange(0, theirs.duration, 1e-3)
        e_t = torque_excess(theirs(t2), theirs(t2, 1), theirs(t2, 2))
        print(f"| {grid} | {c_s:.2f} / {w_s:.2f} | {c_t:.1f} / {w_t:.1f} | {c_t / c_s:.1f} ({w_t / w_s:.1f}) | "
              f"{1e3 * c_s / grid:.2f} | {1e3 * c_t / grid:.1f} | {ours.duration:.5f} | {theirs.duration:.5f} | {kin:.5f} | "
              f"{'none' if e_s <= 1e-9 else f'{e_s:.1e}'} | {max(e_t, 0) * 100:.2f} % |")
