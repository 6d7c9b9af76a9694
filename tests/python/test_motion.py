"""soave.Program and soave.Motion: joint moves that arrive together within the overridden limits,
blends continuous and within the limits (the reversing joint included), the tool pose and twist
against pinocchio, and errors that name the move. Sweep size: SOAVE_SWEEP (default 2000)."""

import os
from pathlib import Path

import numpy as np
import pytest

import soave

from oracle import needs, optional

pin = optional("pinocchio")
pybullet_data = optional("pybullet_data")

SWEEP = int(os.environ.get("SOAVE_SWEEP", "2000"))
needs_pin = needs(pin, pybullet_data, reason="pinocchio and pybullet_data are the oracle")


def limits(robot):
    lim = robot.limits
    v = np.asarray(lim["velocity"], dtype=float)
    a = np.asarray(lim["acceleration"], dtype=float)
    a = np.where(np.isfinite(a), a, v)  # the documented default: top speed in 1 s
    return v, a


def random_q(robot, rng):
    lim = robot.limits
    return rng.uniform(np.maximum(lim["lower"], -2.5), np.minimum(lim["upper"], 2.5))


def test_joint_move_arrives_together_within_overridden_limits():
    robot = soave.Robot.builtin("puma560")
    vmax, amax = limits(robot)
    rng = np.random.default_rng(90)
    for _ in range(max(SWEEP // 100, 5)):
        q0, q1 = random_q(robot, rng), random_q(robot, rng)
        spd, acc = rng.uniform(1, 100, 2)
        p = soave.Program(robot, q0)
        assert p.joint_to(q1, speed=spd, acceleration=acc, deceleration=acc) == 0
        m = p.plan()
        s = m.sample(0.001)
        assert s["t"][-1] == m.duration
        assert np.array_equal(s["q"][-1], q1)
        # every joint reaches the same fraction of its way at every sample: one profile
        h = q1 - q0
        k = np.argmax(np.abs(h))
        frac = (s["q"][:, k] - q0[k]) / h[k]
        moving = np.abs(h) > 1e-9
        assert np.allclose((s["q"][:, moving] - q0[moving]) / h[moving], frac[:, None], atol=1e-9)
        c = m.certificate()
        assert np.all(c["peak_velocity"] <= vmax * spd / 100 * (1 + 1e-9))
        assert np.all(c["peak_acceleration"] <= amax * acc / 100 * (1 + 1e-9))
        assert np.all(np.abs(s["qd"]).max(axis=0) <= c["peak_velocity"] * (1 + 1e-9) + 1e-12)
        # numpy's differences of the samples agree with the exact velocity
        fd = np.gradient(s["q"], s["t"], axis=0)
        assert np.abs(fd[1:-1] - s["qd"][1:-1]).max() < 5e-3


def test_blends_continuous_within_limits_and_faster():
    robot = soave.Robot.builtin("puma560")
    vmax, amax = limits(robot)
    rng = np.random.default_rng(91)
    for case in range(max(SWEEP // 200, 4)):
        q0 = random_q(robot, rng)
        goals = [random_q(robot, rng) for _ in range(5)]

        def plan(fly):
            p = soave.Program(robot, q0)
            for g in goals:
                p.joint_to(g, fly=fly, law="double_s" if case % 2 else "trapezoid", jerk_time=0.1 if case % 2 else None)
            return p.plan()

        stops, blended = plan(None), plan(100.0)
        assert stops.unmade_blends() == []
        made = {b["from"] for b in blended.blends()}
        # every fly either blends or is listed as a stop instead
        assert sorted(made | set(blended.unmade_blends())) == list(range(len(goals) - 1))
        assert not made & set(blended.unmade_blends())
        if blended.blends():
            assert blended.duration < stops.duration
        s = blended.sample(2.5e-4)
        assert np.all(np.abs(s["qd"]).max(axis=0) <= vmax * (1 + 1e-9))
        assert np.all(np.abs(s["qdd"]).max(axis=0) <= amax * (1 + 1e-9))
        # no jump of the velocity larger than the acceleration limit allows over one step
        assert np.all(np.abs(np.diff(s["qd"], axis=0)).max(axis=0) <= amax * 2.5e-4 * (1 + 1e-6))
        c = blended.certificate()
        assert np.all(c["velocity_use"] <= 1 + 1e-9) and np.all(c["acceleration_use"] <= 1 + 1e-9)


def test_reversal_would_double_the_acceleration_and_is_slowed():
    robot = soave.Robot.builtin("ur5e")
    vmax, amax = limits(robot)
    q0 = np.array([0.0, -1.5, 1.5, -1.5, -1.5, 0.0])
    out = q0 + np.array([1.0, 0, 0, 0, 0, 0])
    p = soave.Program(robot, q0)
    p.joint_to(out, fly=100)
    p.joint_to(q0)
    m = p.plan()
    assert [b["from"] for b in m.blends()] == [0]
    assert [s["index"] for s in m.slowed()] == [0, 1]
    assert m.unmade_blends() == []
    s = m.sample(1e-4)
    assert np.abs(s["qdd"][:, 0]).max() <= amax[0] * (1 + 1e-9)
    # without the slow-down the overlap would reach twice the limit: it does reach the limit
    assert np.abs(s["qdd"][:, 0]).max() > 0.99 * amax[0]


def test_moves_blends_and_fine_stops_are_timed():
    robot = soave.Robot.builtin("puma560")
    q0 = np.array([0.0, 0.8, -0.8, 0.0, 0.5, 0.0])
    p = soave.Program(robot, q0)
    p.joint_to(q0 + 0.3, fly=50)
    p.joint_to(q0 + np.array([0.6, 0.2, 0.1, 0.3, 0.3, 0.3]))
    p.dwell(0.5)
    m = p.plan()
    mv, bl = m.moves(), m.blends()
    assert [x["kind"] for x in mv] == ["joint", "joint", "dwell"]
    assert len(bl) == 1 and bl[0]["from"] == 0
    assert bl[0]["start"] == pytest.approx(mv[1]["start"]) and bl[0]["end"] == pytest.approx(mv[0]["end"])
    assert mv[2]["end"] - mv[2]["start"] == pytest.approx(0.5)
    assert m.duration == pytest.approx(mv[2]["end"])
    e = m.eval(mv[1]["end"])
    assert np.allclose(e["qd"], 0.0) and np.allclose(e["q"], p.current)


@needs_pin
def test_tool_pose_and_twist_against_pinocchio():
    path = os.path.join(pybullet_data.getDataPath(), "kuka_iiwa/model.urdf")
    robot = soave.Robot.from_urdf(path)
    model = pin.buildModelFromUrdf(path)
    data = model.createData()
    fid = model.getFrameId("lbr_iiwa_link_7")
    rng = np.random.default_rng(92)
    p = soave.Program(robot, np.zeros(7))
    for _ in range(3):
        p.joint_to(rng.uniform(-1.0, 1.0, 7), fly=80, speed=60)
    m = p.plan()
    s = m.sample(0.01)
    for k in range(0, len(s["t"]), 7):
        q, qd = s["q"][k], s["qd"][k]
        pin.forwardKinematics(model, data, q, qd)
        pin.updateFramePlacements(model, data)
        assert np.abs(data.oMf[fid].translation - s["tcp_position"][k]).max() < 1e-9
        v = pin.getFrameVelocity(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
        assert np.abs(np.concatenate([v.linear, v.angular]) - s["tcp_twist"][k]).max() < 1e-9
        pose, twist = m.tcp(s["t"][k])
        assert np.abs(pose[:3, 3] - s["tcp_position"][k]).max() < 1e-12
        assert np.abs(twist - s["tcp_twist"][k]).max() < 1e-12


def test_torque_certificate_bounds_the_samples():
    robot = soave.Robot.builtin("puma560")
    q0 = np.array([0.0, 0.8, -0.8, 0.0, 0.5, 0.0])
    p = soave.Program(robot, q0)
    p.joint_to(q0 + np.array([0.5, -0.3, 0.4, 0.6, -0.4, 0.8]), fly=100)
    p.joint_to(q0)
    m = p.plan()
    s = m.sample(0.0005)
    tau = np.array([robot.rnea(q, v, a) for q, v, a in zip(s["q"], s["qd"], s["qdd"])])
    c = m.certificate()
    most = np.abs(tau).max(axis=0)
    # a bound: above every sample, within 0.5 % of the effort limit of them and of a reached torque
    effort = np.asarray(robot.limits["effort"])
    assert np.all(most <= c["peak_torque"])
    assert np.all(c["peak_torque"] - most <= 0.005 * effort + 1e-9)
    assert np.all(c["torque_reached"] <= c["peak_torque"])
    assert np.all(c["peak_torque"] - c["torque_reached"] <= 0.005 * effort + 1e-9)
    assert 0 < c["torque_boxes"] and c["torque_points"] < m.duration / 0.002
    assert np.all(c["torque_use"] == pytest.approx(c["peak_torque"] / effort))


def test_errors_name_the_move():
    robot = soave.Robot.builtin("puma560")
    q0 = np.array([0.0, 0.8, -0.8, 0.0, 0.5, 0.0])
    p = soave.Program(robot, q0)
    p.joint_to(q0 + 0.1)
    with pytest.raises(soave.InvalidInputError, match="speed override"):
        p.joint_to(q0, speed=0.5)
    with pytest.raises(soave.InvalidInputError, match="fly"):
        p.joint_to(q0, fly=120)
    with pytest.raises(soave.InvalidInputError, match="jerk_time"):
        p.joint_to(q0, law="double_s")
    with pytest.raises(soave.InfeasibleError, match="move 1"):
        p.joint_to(np.array([9.0, 0, 0, 0, 0, 0]))
    with pytest.raises(soave.InfeasibleError, match="move 1: target unreachable"):
        p.joint_to_pose([5.0, 0, 0, 0, 0, 0])
    with pytest.raises(soave.SoaveError, match="move 1"):
        p.dwell(-1.0)
    assert len(p) == 1
    with pytest.raises(soave.InvalidInputError):
        soave.Program(robot, np.zeros(3))
    with pytest.raises(soave.InvalidInputError, match="no moves"):
        soave.Program(robot, q0).plan()


def test_cartesian_moves_in_a_program():
    robot = soave.Robot.builtin("puma560")
    q0 = np.array([0.0, 0.6, -2.4, 0.0, 0.8, 0.0])
    start = robot.fk(q0)
    a, b = start.copy(), start.copy()
    a[:3, 3] += [0.0, 0.12, 0.0]
    b[:3, 3] += [0.0, 0.12, 0.1]
    lim = dict(linear_speed=0.3, linear_acceleration=1.5, angular_speed=1.0, angular_acceleration=4.0)

    def plan(fly_distance):
        p = soave.Program(robot, q0)
        assert p.linear_to(a, fly_distance=fly_distance, **lim) == 0
        p.linear_to(b, **lim)
        return p.plan()

    stops, blended = plan(None), plan(0.01)
    assert [m["kind"] for m in blended.moves()] == ["linear", "linear"]
    assert len(blended.blends()) == 1 and blended.duration < stops.duration
    s = stops.sample(0.002)
    # with stops the tool is on the two segments: x and z fixed on the first, x and y on the second
    t1 = stops.moves()[0]["end"]
    first = s["t"] <= t1
    assert np.abs(s["tcp_position"][first, [0]] - start[0, 3]).max() < 1e-9
    assert np.abs(s["tcp_position"][first, 2] - start[2, 3]).max() < 1e-9
    assert np.abs(s["tcp_position"][~first, 1] - a[1, 3]).max() < 1e-9
    # the blend keeps the tool within 10 mm of the corner and its speed continuous
    bs = blended.sample(1e-4)
    bl = blended.blends()[0]
    inside = (bs["t"] >= bl["start"]) & (bs["t"] <= bl["end"])
    assert np.linalg.norm(bs["tcp_position"][inside] - a[:3, 3], axis=1).max() <= 0.01 * (1 + 1e-6)
    speed = np.linalg.norm(bs["tcp_twist"][:, :3], axis=1)
    assert np.abs(np.diff(speed)).max() < 1e-3
    assert np.all(blended.certificate()["velocity_use"] <= 1 + 1e-9)
    p = soave.Program(robot, q0)
    via = (a[:3, 3] + b[:3, 3]) / 2 + np.array([0.0, 0.02, -0.02])
    p.linear_to(a, fly=100, **lim)
    p.circular_to(via, b, **lim)
    m = p.plan()
    assert np.abs(m.tcp(m.duration)[0][:3, 3] - b[:3, 3]).max() < 1e-9
    with pytest.raises(soave.SoaveError, match="move 2: the target is unreachable"):
        p.linear_to([3.0, 0, 0.5, 0, 0, 0], **lim)
    assert len(p) == 2


def _rot(axis, angle):
    """Rodrigues: the rotation by angle about axis (a 3 x 3 matrix)."""
    k = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def _pose(xyz, axis=(0, 0, 1), angle=0.0):
    T = np.eye(4)
    T[:3, :3] = _rot(axis, angle)
    T[:3, 3] = xyz
    return T


def _user_pose(robot, frames, q):
    """uframe^-1 base FK(q) tool, by the robot's own forward kinematics with the frames set."""
    r = robot.with_base(frames["base"]).with_tool(frames["tool"])
    return np.linalg.inv(frames["uframe"]) @ r.fk(q)


CART = dict(linear_speed=0.3, linear_acceleration=1.5, angular_speed=1.0, angular_acceleration=4.0)


def test_frames_and_relative_moves_in_a_program():
    robot = soave.Robot.builtin("puma560")
    q0 = np.array([0.0, 0.6, -2.4, 0.0, 0.8, 0.0])
    p = soave.Program(robot, q0)
    tool_a = _pose([0.01, 0.0, 0.12], (1, 0, 0), 0.2)
    uframe = _pose([0.3, -0.2, 0.1], (0.2, -0.1, 1.0), 0.7)
    p.set_frames(tool=tool_a, uframe=uframe)
    f = p.frames
    np.testing.assert_allclose(f["tool"], tool_a, atol=1e-15)
    np.testing.assert_allclose(f["uframe"], uframe, atol=1e-15)
    here = p.current_pose
    np.testing.assert_allclose(here, _user_pose(robot, f, q0), atol=1e-12)

    # a linear move to a target in the user frame
    target = here.copy()
    target[:3, 3] += [0.0, 0.05, 0.02]
    p.linear_to(target, **CART)
    np.testing.assert_allclose(_user_pose(robot, f, p.current), target, atol=1e-9)
    # translate 3 cm along the tool's z, as a joint move
    want = target @ _pose([0.0, 0.0, 0.03])
    p.translate([0.0, 0.0, 0.03], "tool", speed=50)
    np.testing.assert_allclose(_user_pose(robot, f, p.current), want, atol=1e-9)
    # rotate 0.2 rad about the user frame's x through the TCP, linearly
    w = uframe @ want  # world
    w2 = w.copy()
    w2[:3, :3] = _rot(uframe[:3, :3] @ [1, 0, 0], 0.2) @ w[:3, :3]
    p.rotate([1, 0, 0], 0.2, "user", path="linear", **CART)
    np.testing.assert_allclose(uframe @ _user_pose(robot, f, p.current), w2, atol=1e-9)

    # change the tool mid-program: the next moves use the new TCP
    tool_b = _pose([0.0, -0.02, 0.06], (0, 1, 0), -0.15)
    p.set_frames(tool=tool_b)
    fb = p.frames
    np.testing.assert_allclose(fb["uframe"], uframe, atol=1e-15)  # kept
    nt = p.current_pose
    np.testing.assert_allclose(nt, _user_pose(robot, fb, p.current), atol=1e-12)
    goal = nt.copy()
    goal[:3, 3] += [0.03, 0.0, -0.02]
    p.near(goal, 0.02, path="linear", fly_distance=0.005, **CART)
    back = goal @ _pose([0.0, 0.0, -0.02])
    np.testing.assert_allclose(_user_pose(robot, fb, p.current), back, atol=1e-9)
    p.move_to(goal, path="linear", **CART)
    p.away(0.04)
    np.testing.assert_allclose(
        _user_pose(robot, fb, p.current), goal @ _pose([0.0, 0.0, -0.04]), atol=1e-9
    )
    m = p.plan()
    assert len(m) == 6
    assert len(m.blends()) == 1
    assert m.certificate()["velocity_use"].max() <= 1 + 1e-9
    # the end joints reach the last pose; Motion.tcp reports the tool in force (world frame)
    q_end = m.eval(m.duration)["q"]
    np.testing.assert_allclose(q_end, p.current, atol=1e-9)
    pose_end, _ = m.tcp(m.duration)
    np.testing.assert_allclose(pose_end, uframe @ goal @ _pose([0.0, 0.0, -0.04]), atol=1e-9)
    mv = m.moves()
    pose_0, _ = m.tcp(mv[0]["end"])  # end of the first move, tool a
    np.testing.assert_allclose(pose_0, uframe @ target, atol=1e-9)


def test_frame_and_relative_errors_name_the_parameter():
    robot = soave.Robot.builtin("puma560")
    p = soave.Program(robot, np.array([0.0, 0.6, -2.4, 0.0, 0.8, 0.0]))
    bad = np.eye(4)
    bad[1, 3] = np.nan
    with pytest.raises(soave.InvalidInputError, match="tool"):
        p.set_frames(tool=bad)
    with pytest.raises(soave.InvalidInputError, match="frame"):
        p.translate([0, 0, 0.01], "world")
    with pytest.raises(soave.InvalidInputError, match="path"):
        p.away(0.01, path="circular")
    with pytest.raises(soave.InvalidInputError, match="linear_speed"):
        p.away(0.01, path="linear")
    with pytest.raises(soave.InvalidInputError, match="speed"):
        p.away(0.01, path="linear", speed=50, **CART)
    with pytest.raises(soave.InfeasibleError, match="^move 0:.*axis"):
        p.rotate([0, 0, 0], 0.1)
    with pytest.raises(soave.InfeasibleError, match="^move 0:.*unreachable"):
        p.translate([5.0, 0.0, 0.0])
    assert len(p) == 0


PLANAR = """<robot name="planar2">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.25 0 0"/><mass value="5"/>
    <inertia ixx="0.01" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.2 0 0"/><mass value="2"/>
    <inertia ixx="0.005" iyy="0.03" izz="0.03" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="2" effort="1.0"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="2" effort="50"/></joint>
</robot>"""


def test_a_move_over_an_effort_limit_is_slowed_by_dynamic_scaling():
    # A horizontal two-link arm (no gravity torque): joint 0 needs about 1.6 N m at the
    # default acceleration and has 1 N m.
    robot = soave.Robot.from_urdf(PLANAR)
    p = soave.Program(robot, np.array([0.0, 0.3]))
    p.joint_to(np.array([2.0, 1.0]))
    m = p.plan()
    (s,) = m.slowed()
    assert s["index"] == 0 and s["torque_joint"] == 0 and s["reason"] == "torque, joint 0"
    assert s["for_torque"] > 1.1 and s["factor"] == pytest.approx(s["for_torque"])
    c = m.certificate()
    assert c["torque_use"][0] <= 1.0
    d = m.sample(2e-4)
    tau = np.array([robot.rnea(q, v, a) for q, v, a in zip(d["q"], d["qd"], d["qdd"])])
    use = np.abs(tau[:, 0]).max() / 1.0
    assert 0.995 < use <= 1.0  # the smallest slow-down: the limit is used


def test_fly_cart_keeps_the_tcp_speed_through_the_corner():
    robot = soave.Robot.builtin("puma560")
    q0 = np.array([0.0, 0.6, -2.4, 0.0, 0.8, 0.0])
    start = robot.fk(q0)
    a, b = start.copy(), start.copy()
    a[:3, 3] += [0.0, 0.15, 0.0]
    b[:3, 3] = a[:3, 3] + [0.0, 0.0, 0.12]
    lim = dict(linear_speed=0.1, linear_acceleration=1.5, angular_speed=1.0, angular_acceleration=4.0)
    p = soave.Program(robot, q0)
    p.linear_to(a, fly_cart=0.02, **lim)
    p.linear_to(b, **lim)
    m = p.plan()
    (bl,) = m.blends()
    s = m.sample(1e-4)
    zone = (s["t"] >= bl["start"]) & (s["t"] <= bl["end"])
    speed = np.linalg.norm(s["tcp_twist"][zone, :3], axis=1)
    # one speed through the corner (here below 0.1 m/s: the chain is slowed uniformly for the
    # PUMA's joint limits)
    assert np.ptp(speed) < 1e-9 and 0.05 < speed[0] <= 0.1 + 1e-12
    dist = np.linalg.norm(s["tcp_position"][zone] - a[:3, 3], axis=1)
    assert dist.max() <= 0.02 * (1 + 1e-9) and dist.max() > 0.0198
    np.testing.assert_allclose(robot.fk(p.current), b, atol=1e-9)
    with pytest.raises(soave.InvalidInputError, match="fly_cart"):
        p.linear_to(b, fly=50, fly_cart=0.01, **lim)


# A 6R arm with offsets everywhere (no closed-form inverse kinematics: soave runs Newton's
# method along its Cartesian moves), the same arm as crates/motion/tests/cartesian.rs.
ARM6 = """<?xml version="1.0"?>
<robot name="arm6">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/>
  <link name="l4"/><link name="l5"/><link name="l6"/><link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="3"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.05 0.08 0"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="100" velocity="3"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0 -0.02 0.4"/><axis xyz="0 1 0"/><limit lower="-2.8" upper="2.8" effort="50" velocity="3"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0.3 0.03 0.04"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="20" velocity="4"/></joint>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/>
    <origin xyz="0.06 0 0.02"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="20" velocity="4"/></joint>
  <joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/>
    <origin xyz="0.05 0.01 0"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="10" velocity="5"/></joint>
  <joint name="flange" type="fixed"><parent link="l6"/><child link="tool"/><origin xyz="0.08 0 0"/></joint>
</robot>"""


def _circle(p0, p1, p2):
    """Centre, unit normal and radius of the circle through three points (numpy only)."""
    a, b = p1 - p0, p2 - p0
    n = np.cross(a, b)
    c = p0 + (np.dot(b, b) * np.cross(n, a) + np.dot(a, a) * np.cross(b, n)) / (2 * np.dot(n, n))
    return c, n / np.linalg.norm(n), np.linalg.norm(p0 - c)


@needs(pin, reason="pinocchio is the oracle")
def test_pinocchio_reproduces_the_tcp_path_of_linear_and_circular_moves_on_a_urdf_arm():
    # pinocchio's forward kinematics of soave's sampled joints puts the TCP on the programmed
    # segment and circle to 1e-9 m, the orientation on the axis-angle geodesic to 1e-9, and
    # pinocchio's TCP velocity never above the programmed linear speed.
    robot = soave.Robot.from_urdf(ARM6)
    model = pin.buildModelFromXML(ARM6)
    data = model.createData()
    fid = model.getFrameId("tool")
    lim = dict(linear_speed=0.25, linear_acceleration=1.0, angular_speed=1.0, angular_acceleration=4.0)
    rng = np.random.default_rng(93)
    checked = 0
    for case in range(max(SWEEP // 400, 3)):
        q0 = np.array([0.0, 0.5, 0.6, 0.0, 0.7, 0.0]) + rng.uniform(-0.3, 0.3, 6)
        a = robot.fk(q0 + rng.uniform(-0.3, 0.3, 6))
        b = robot.fk(q0 + rng.uniform(-0.3, 0.3, 6))
        start = robot.fk(q0)
        p = soave.Program(robot, q0)
        try:
            p.linear_to(a, **lim)
            mid = (a[:3, 3] + b[:3, 3]) / 2
            side = np.cross(b[:3, 3] - a[:3, 3], rng.normal(size=3))
            via = mid + 0.04 * side / np.linalg.norm(side)
            p.circular_to(via, b, **lim)
        except soave.InfeasibleError as e:  # a random target off the branch or the limits
            assert str(e).startswith("move ")
            continue
        m = p.plan()
        s = m.sample(0.002)
        t1 = m.moves()[0]["end"]
        centre, normal, radius = _circle(a[:3, 3], via, b[:3, 3])
        for k in range(len(s["t"])):
            q, qd = s["q"][k], s["qd"][k]
            pin.forwardKinematics(model, data, q, qd)
            pin.updateFramePlacements(model, data)
            oMf = data.oMf[fid]
            x, R = oMf.translation, oMf.rotation
            assert np.abs(x - s["tcp_position"][k]).max() < 1e-9
            first = s["t"][k] <= t1
            p0, p1 = (start, a) if first else (a, b)
            if first:
                u = (p1[:3, 3] - p0[:3, 3]) / np.linalg.norm(p1[:3, 3] - p0[:3, 3])
                rel = x - p0[:3, 3]
                assert np.linalg.norm(rel - u * np.dot(rel, u)) < 1e-9
            else:
                rel = x - centre
                assert abs(np.dot(rel, normal)) < 1e-9
                assert abs(np.linalg.norm(rel) - radius) < 1e-9
            # orientation: R0 Exp(u w), w the axis of R0^T R1, u in [0, angle]
            w = pin.log3(p0[:3, :3].T @ p1[:3, :3])
            angle = np.linalg.norm(w)
            r = pin.log3(p0[:3, :3].T @ R)
            along = np.dot(r, w) / angle
            assert -1e-9 <= along <= angle + 1e-9
            assert np.abs(p0[:3, :3] @ pin.exp3(w / angle * along) - R).max() < 1e-9
            v = pin.getFrameVelocity(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
            assert np.linalg.norm(v.linear) <= lim["linear_speed"] * (1 + 1e-9)
            assert np.abs(np.concatenate([v.linear, v.angular]) - s["tcp_twist"][k]).max() < 1e-9
            checked += 1
    assert checked > 500


# The same 6R arm with masses (crates/motion/tests/time_optimal_cartesian.rs): its torques
# bind a time-optimal move, and pinocchio's RNEA on the same URDF is the oracle (rigid bodies:
# the URDF gives no friction or armature, so soave's model has none either).
ARM6M = (Path(__file__).parent / "data" / "arm6m.urdf").read_text()


@needs(pin, reason="pinocchio is the oracle")
@pytest.mark.parametrize("effort1", [100.0, 2.0])
def test_time_optimal_linear_and_circular_moves_checked_by_pinocchio(effort1):
    # time_optimal=True: the same line and arc timed by TOPP. pinocchio's FK of the 1 kHz samples
    # keeps the TCP within 1e-5 m of the line and the circle, its RNEA within the effort limits
    # and its TCP velocity within linear_speed; the joints within their velocity and
    # acceleration limits; faster than the uniform moves. With the base joint's effort at
    # 2 N·m (the moves need up to 2.6 at 100) the torque binds.
    urdf = ARM6M.replace("EFFORT1", str(effort1))
    robot = soave.Robot.from_urdf(urdf)
    model = pin.buildModelFromXML(urdf)
    data = model.createData()
    fid = model.getFrameId("tool")
    lim = dict(linear_speed=0.5, linear_acceleration=1.0, angular_speed=3.0, angular_acceleration=10.0)
    q0 = np.array([0.3, 0.5, 0.9, 0.4, 0.6, 0.2])
    start = robot.fk(q0)
    a = start.copy()
    a[:3, 3] += [-0.12, 0.15, -0.1]
    via = a[:3, 3] + [0.05, 0.05, 0.02]
    b = a.copy()
    b[:3, 3] += [0.1, 0.0, 0.05]
    durations = {}
    for topp in (False, True):
        p = soave.Program(robot, q0, period=0.001)
        p.linear_to(a, time_optimal=topp, **lim)
        p.circular_to(via, b, time_optimal=topp, **lim)
        m = p.plan()
        assert m.slowed() == [] or not topp
        durations[topp] = [mv["end"] - mv["start"] for mv in m.moves()]
    assert all(t < u for t, u in zip(durations[True], durations[False])), durations
    s = m.sample(0.001)
    t1 = m.moves()[0]["end"]
    centre, normal, radius = _circle(a[:3, 3], via, b[:3, 3])
    L = robot.limits
    # the URDF gives no acceleration limits: planners take the velocity limit per second
    # (soave_robot::DEFAULT_ACCELERATION_TIME = 1 s)
    amax = np.where(np.isfinite(L["acceleration"]), L["acceleration"], L["velocity"] / 1.0)
    worst = dict(line=0.0, arc=0.0, torque=0.0, tcp=0.0, v=0.0, acc=0.0)
    for k in range(len(s["t"])):
        q, qd, qdd = s["q"][k], s["qd"][k], s["qdd"][k]
        pin.forwardKinematics(model, data, q, qd)
        pin.updateFramePlacements(model, data)
        x = data.oMf[fid].translation
        if s["t"][k] <= t1:
            u = (a[:3, 3] - start[:3, 3]) / np.linalg.norm(a[:3, 3] - start[:3, 3])
            rel = x - start[:3, 3]
            worst["line"] = max(worst["line"], np.linalg.norm(rel - u * np.dot(rel, u)))
        else:
            rel = x - centre
            worst["arc"] = max(worst["arc"], np.hypot(np.dot(rel, normal), np.linalg.norm(rel - normal * np.dot(rel, normal)) - radius))
        v = pin.getFrameVelocity(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
        worst["tcp"] = max(worst["tcp"], np.linalg.norm(v.linear) / lim["linear_speed"])
        tau = pin.rnea(model, data, q, qd, qdd)
        worst["torque"] = max(worst["torque"], np.max(np.abs(tau) / L["effort"]))
        worst["v"] = max(worst["v"], np.max(np.abs(qd) / L["velocity"]))
        worst["acc"] = max(worst["acc"], np.max(np.abs(qdd) / amax))
    print(effort1, durations, worst)
    assert worst["line"] <= 1e-5 and worst["arc"] <= 1e-5, worst
    for key in ("torque", "tcp", "v", "acc"):
        assert worst[key] <= 1 + 1e-9, worst
    if effort1 < 100:
        assert worst["torque"] > 0.99, worst
    else:
        assert max(worst["acc"], worst["tcp"], worst["v"]) > 0.99, worst


def test_time_optimal_cartesian_moves_refuse_a_fly_and_a_bad_tolerance():
    robot = soave.Robot.builtin("puma560")
    q0 = np.array([0.0, 0.8, -0.8, 0.0, 0.5, 0.0])
    target = robot.fk(q0)
    target[:3, 3] += [-0.1, 0.1, -0.1]
    lim = dict(linear_speed=0.3, linear_acceleration=1.0, angular_speed=1.0, angular_acceleration=4.0)
    p = soave.Program(robot, q0)
    with pytest.raises(soave.InvalidInputError, match="invalid time_optimal = True with fly"):
        p.linear_to(target, time_optimal=True, fly=50, **lim)
    with pytest.raises(soave.InvalidInputError, match="invalid path_tolerance = 0"):
        p.linear_to(target, time_optimal=True, path_tolerance=0.0, **lim)
    with pytest.raises(soave.InfeasibleError, match=r"^move 0: the target is unreachable"):
        far = target.copy()
        far[:3, 3] += [3.0, 0.0, 0.0]
        p.linear_to(far, time_optimal=True, **lim)
    with pytest.raises(soave.InfeasibleError, match=r"^move 0: the joint path fitted to the linear move .* max_knots"):
        p.linear_to(target, time_optimal=True, path_tolerance=1e-16, **lim)
    assert len(p) == 0
    assert p.linear_to(target, time_optimal=True, **lim) == 0
    assert p.plan().moves()[0]["kind"] == "time-optimal"


@needs(pin, reason="pinocchio is the oracle")
def test_time_optimal_chain_checked_by_pinocchio():
    # Program.time_optimal_chain: a joint move, a line and an arc that blend into each other and
    # a joint move that stops, timed by one TOPP. Sampled at 1 kHz: the joints within their
    # velocity and acceleration limits, pinocchio's RNEA within the effort limits, its TCP speed
    # on the Cartesian moves within linear_speed (the chain keeps it throughout), q and qd
    # continuous; each fly_distance corner keeps the TCP within its distance of the via point;
    # faster than the same moves blended uniformly.
    urdf = ARM6M.replace("EFFORT1", "100")
    robot = soave.Robot.from_urdf(urdf)
    model = pin.buildModelFromXML(urdf)
    data = model.createData()
    fid = model.getFrameId("tool")
    lim = dict(linear_speed=0.5, linear_acceleration=1.0, angular_speed=3.0, angular_acceleration=10.0)
    q0 = np.array([0.3, 0.5, 0.9, 0.4, 0.6, 0.2])
    q1 = np.array([0.0, 0.4, 1.1, 0.2, 0.5, 0.0])
    a = robot.fk(q1)
    a[:3, 3] += [-0.12, 0.1, -0.05]
    b = a.copy()
    b[:3, 3] += [0.1, 0.1, 0.05]
    via = 0.5 * (a[:3, 3] + b[:3, 3]) + [0.03, -0.03, 0.02]
    c = b.copy()
    c[:3, 3] += [0.0, -0.05, 0.08]
    moves = [
        dict(q=q1, fly=60),
        dict(pose=a, fly_distance=0.02, **lim),
        dict(via=via, pose=c, fly_distance=0.01, **lim),
        dict(q=q0),
    ]
    p = soave.Program(robot, q0, period=0.001)
    rep = p.time_optimal_chain(moves)
    assert rep["index"] == 0 and len(p) == 1
    assert [m["kind"] for m in rep["moves"]] == ["joint", "linear", "circular", "joint"]
    assert rep["tcp_speed"] == 0.5
    assert all(m["fit_deviation"] <= 1e-5 for m in rep["moves"][1:3])
    corners = rep["corners"]
    assert [k["from"] for k in corners] == [0, 1, 2]
    assert corners[1]["tcp_max_distance"] <= 0.02 * (1 + 1e-9)
    assert corners[2]["tcp_max_distance"] <= 0.01 * (1 + 1e-9)
    m = p.plan()
    assert m.slowed() == []
    assert abs(m.duration - rep["duration"]) < 1e-9
    s = m.sample(0.001)
    v = np.asarray(robot.limits["velocity"])
    amax = v / 1.0  # the URDF gives no acceleration limits: the velocity limit per second
    effort = np.asarray(robot.limits["effort"])
    assert np.all(np.abs(s["qd"]) <= v * (1 + 1e-9))
    assert np.all(np.abs(s["qdd"]) <= amax * (1 + 1e-9))
    assert np.max(np.abs(np.diff(s["q"], axis=0))) <= np.max(v) * 1e-3 * (1 + 1e-9)
    assert np.max(np.abs(np.diff(s["qd"], axis=0))) <= np.max(amax) * 1e-3 * (1 + 1e-6)
    t_cart = (rep["moves"][1]["start"], rep["moves"][2]["end"])
    worst_tau = worst_tcp = 0.0
    for k in range(len(s["t"])):
        q, qd, qdd = s["q"][k], s["qd"][k], s["qdd"][k]
        tau = pin.rnea(model, data, q, qd, qdd)
        worst_tau = max(worst_tau, float(np.max(np.abs(tau) / effort)))
        pin.forwardKinematics(model, data, q, qd)
        pin.updateFramePlacements(model, data)
        w = pin.getFrameVelocity(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).linear
        if t_cart[0] <= s["t"][k] <= t_cart[1]:
            worst_tcp = max(worst_tcp, float(np.linalg.norm(w)))
    assert worst_tau <= 1 + 1e-9 and worst_tcp <= 0.5 * (1 + 1e-9), (worst_tau, worst_tcp)
    # the same moves blended uniformly
    u = soave.Program(robot, q0, period=0.001)
    u.joint_to(q1, fly=60)
    u.linear_to(a, fly_distance=0.02, **lim)
    u.circular_to(via, c, fly_distance=0.01, **lim)
    u.joint_to(q0)
    t_uniform = u.plan().duration
    print(f"chain {m.duration:.4f} s, uniform blended {t_uniform:.4f} s, torque use {worst_tau:.3f}, tcp {worst_tcp:.4f}")
    assert m.duration < t_uniform
    # the quintic corners: continuous in q'' too, slower
    p2 = soave.Program(robot, q0, period=0.001)
    rep2 = p2.time_optimal_chain(moves, corners="quintic")
    assert rep2["duration"] > rep["duration"]


def test_time_optimal_chain_refuses_bad_moves_naming_them():
    robot = soave.Robot.builtin("ur5e")
    q0 = np.array([0.0, -1.2, 1.0, -1.4, 1.2, 0.0])
    q1 = np.array([0.7, -0.8, 0.6, -1.0, 0.9, 0.4])
    q2 = np.array([1.2, -1.3, 1.3, -1.6, 1.3, 0.9])
    p = soave.Program(robot, q0)
    with pytest.raises(soave.InvalidInputError, match="invalid moves: must be a list"):
        p.time_optimal_chain("q1")
    with pytest.raises(soave.InvalidInputError, match=r'invalid moves\[1\] key "speed"'):
        p.time_optimal_chain([dict(q=q1, fly=50), dict(q=q2, speed=50)])
    with pytest.raises(soave.InvalidInputError, match=r"invalid moves\[0\]: needs 'q'"):
        p.time_optimal_chain([dict(fly=50), dict(q=q2)])
    with pytest.raises(soave.InvalidInputError, match='invalid corners = "round"'):
        p.time_optimal_chain([dict(q=q1, fly=50), dict(q=q2)], corners="round")
    with pytest.raises(soave.InfeasibleError, match=r"^move 1: the last move of a time-optimal chain must stop"):
        p.time_optimal_chain([dict(q=q1, fly=50), dict(q=q2, fly=50)])
    with pytest.raises(soave.InfeasibleError, match=r"^move 0: every move of a time-optimal chain but the last must blend"):
        p.time_optimal_chain([dict(q=q1), dict(q=q2)])
    assert len(p) == 0
    rep = p.time_optimal_chain([dict(q=q1, fly=50), dict(q=q2)])
    assert rep["index"] == 0 and rep["tcp_speed"] is None
    assert rep["corners"][0]["joint_deviation"] > 0.0


@needs(pin, reason="pinocchio is the oracle")
def test_move_to_and_relative_moves_time_optimal():
    # time_optimal=True on move_to (joint and linear paths) and on translate, rotate, near and
    # away: each stops at the same target as without it (pinocchio's FK of the end joints),
    # within the joint limits on 1 kHz samples; a linear move in less time, a joint move (the
    # trapezoid is already time-optimal on its line under box limits) within 0.2 % of it.
    urdf = ARM6M.replace("EFFORT1", "100")
    robot = soave.Robot.from_urdf(urdf)
    model = pin.buildModelFromXML(urdf)
    data = model.createData()
    fid = model.getFrameId("tool")
    lim = dict(linear_speed=0.5, linear_acceleration=1.0, angular_speed=3.0, angular_acceleration=10.0)
    q0 = np.array([0.3, 0.5, 0.9, 0.4, 0.6, 0.2])
    target = robot.fk(q0)
    target[:3, 3] += [-0.1, 0.1, -0.05]
    calls = [
        lambda p, **k: p.move_to(target, **k),
        lambda p, **k: p.move_to(target, path="linear", **lim, **k),
        lambda p, **k: p.translate([0.05, -0.08, 0.04], "tool", path="linear", **lim, **k),
        lambda p, **k: p.rotate([0, 0, 1], 0.4, "tool", **k),
        lambda p, **k: p.near(target, 0.05, path="linear", **lim, **k),
        lambda p, **k: p.away(0.06, **k),
    ]
    v = np.asarray(robot.limits["velocity"])
    for i, call in enumerate(calls):
        ends, durations = [], []
        for topp in (False, True):
            p = soave.Program(robot, q0, period=0.001)
            assert call(p, time_optimal=topp) == 0
            m = p.plan()
            assert m.moves()[0]["kind"] == ("time-optimal" if topp else m.moves()[0]["kind"])
            s = m.sample(0.001)
            assert np.all(np.abs(s["qd"]) <= v * (1 + 1e-9))
            q_end = s["q"][-1]
            pin.framesForwardKinematics(model, data, q_end)
            ends.append(np.array(data.oMf[fid].homogeneous))
            durations.append(m.duration)
        assert np.max(np.abs(ends[1] - ends[0])) < 1e-6, (i, ends)
        if i in (0, 3, 5):
            # a joint move under box limits: TOPP's straight line is the trapezoid, to its grid
            assert abs(durations[1] - durations[0]) <= 2e-3 * durations[0], (i, durations)
        else:
            assert durations[1] < durations[0], (i, durations)
    p = soave.Program(robot, q0)
    with pytest.raises(soave.InvalidInputError, match="invalid time_optimal = True with fly"):
        p.move_to(target, time_optimal=True, fly=50)
    with pytest.raises(soave.InvalidInputError, match="path_tolerance: it applies with time_optimal=True only"):
        p.move_to(target, path="linear", path_tolerance=1e-6, **lim)
    with pytest.raises(soave.InvalidInputError, match="invalid time_optimal: must be True or False"):
        p.move_to(target, time_optimal="yes")
