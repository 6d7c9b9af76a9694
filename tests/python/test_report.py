"""The HTML report in a real headless Chromium (Debian's package, installed by `make browser`;
Playwright drives that system browser and never downloads one). Without the browser these
tests skip, except under CI=true, where they fail.

Each report must load with no console error and no request but its own file, draw a 3D canvas
that is not blank, show the arm at different places at different times, put the arm at the
trajectory's last joint vector (and the page's own forward kinematics at the trajectory's TCP)
after scrubbing to the end, and list as many moves as the program has: for a built-in arm
without meshes, a `soave run` folder, a URDF arm with an STL and a DAE mesh, and a 10-minute
trajectory at 2 ms."""

import io
import json
import os
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest

import soave

CHROMIUM = os.environ.get("SOAVE_CHROMIUM", "/usr/bin/chromium")
IN_CI = os.environ.get("CI", "").lower() == "true"
FLAGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--enable-unsafe-swiftshader",
]
DATA = Path(__file__).parent / "data"
VIEW = (1280, 900)


@pytest.fixture(scope="module")
def browser():
    missing = None
    if not (os.path.isfile(CHROMIUM) and os.access(CHROMIUM, os.X_OK)):
        missing = f"{CHROMIUM} is not installed (make browser installs Debian's chromium)"
    try:
        from playwright.sync_api import sync_playwright
    except ImportError as e:
        missing = f"playwright cannot be imported: {e}"
    if missing:
        if IN_CI:
            pytest.fail(f"{missing}, and the browser tests must run under CI=true", pytrace=False)
        pytest.skip(missing)
    profile = tempfile.mkdtemp(prefix="soave-chromium-")
    with sync_playwright() as p:
        # a fresh profile (--user-data-dir) every run; the system browser, headless
        ctx = p.chromium.launch_persistent_context(
            profile, executable_path=CHROMIUM, headless=True, args=FLAGS,
            viewport={"width": VIEW[0], "height": VIEW[1]},
        )
        yield ctx
        ctx.close()
    shutil.rmtree(profile, ignore_errors=True)


class Page:
    """A report opened in the browser, with what it logged and requested."""

    def __init__(self, ctx, path):
        self.page = ctx.new_page()
        self.errors, self.requests = [], []
        self.page.on("console", lambda m: m.type == "error" and self.errors.append(m.text))
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.on("request", lambda r: self.requests.append(r.url))
        self.url = Path(path).resolve().as_uri()
        t = time.perf_counter()
        self.page.goto(self.url)
        # A function, not an expression string: Playwright polls a string predicate through
        # eval(), which the page's Content-Security-Policy (no 'unsafe-eval') refuses whenever
        # the first poll is too early (seen on a fresh CI machine with the meshed URDF arm).
        self.page.wait_for_function("() => window.soaveReport !== undefined", timeout=60_000)
        self.wall = time.perf_counter() - t
        self.ready_ms = self.page.evaluate("window.soaveReport.readyAt")

    def state(self):
        return self.page.evaluate("window.soaveReport.state()")

    def seek(self, t):
        self.page.evaluate(f"window.soaveReport.seek({float(t)!r})")
        self.page.wait_for_timeout(60)  # one animation frame draws the new pose
        return self.state()

    def canvas(self):
        """The 3D canvas as an (h, w, 3) array."""
        from PIL import Image

        png = self.page.locator(".view canvas").screenshot()
        return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)

    def screen(self, p):
        return self.page.evaluate(f"window.soaveReport.screen({json.dumps(list(map(float, p)))})")

    def check_clean(self):
        assert self.errors == [], self.errors
        others = [u for u in self.requests if u != self.url]
        assert others == [], f"requests besides the page itself: {others[:5]}"

    def close(self):
        self.page.close()


def not_blank(img):
    """Share of the canvas that is not the background colour."""
    bg = np.array([0xF4, 0xF6, 0xF8])
    return float((np.abs(img - bg).sum(axis=2) > 30).mean())


def check_moves_apart(pg, t1, t2, tcp1, tcp2):
    """Two screenshots at t1 and t2 differ, and they differ where the arm's tool is."""
    pg.seek(t1)
    a = pg.canvas()
    pg.seek(t2)
    b = pg.canvas()
    diff = np.abs(a - b).sum(axis=2) > 40
    assert diff.mean() > 0.002, f"only {diff.mean():.4%} of the canvas changed"
    ys, xs = np.nonzero(diff)
    # the tool point at either time lies inside the region that changed (its bounding box,
    # with a margin for the tool drawing's own size)
    scale = a.shape[1] / pg.page.evaluate("document.querySelector('.view').clientWidth")
    hits = 0
    for p in (tcp1, tcp2):
        x, y = (c * scale for c in pg.screen(p))
        near = (np.abs(xs - x) < 25 * scale) & (np.abs(ys - y) < 25 * scale)
        hits += near.any()
    assert hits >= 1, "the pixels that changed are not where the tool is"


def check_end(pg, sampled):
    """Scrub to the end with the slider (keyboard End): the arm at the last sample."""
    pg.page.focus(".controls .scrub")
    pg.page.keyboard.press("End")
    pg.page.wait_for_timeout(60)
    s = pg.state()
    assert s["time"] == pytest.approx(sampled["t"][-1], abs=1e-9)
    np.testing.assert_allclose(s["q"], sampled["q"][-1], atol=2e-6)
    # the page's own forward kinematics agrees with the trajectory's TCP
    np.testing.assert_allclose(s["tcp"], sampled["tcp_position"][-1], atol=2e-5)
    return s


def ten_move_program():
    robot = soave.Robot.builtin("puma560")
    q0 = np.array([0.0, 0.6, -2.4, 0.0, 0.8, 0.0])
    prog = soave.Program(robot, q0)
    lin = dict(linear_speed=0.5, linear_acceleration=2.0, angular_speed=1.5, angular_acceleration=6.0)
    pose = lambda q: robot.fk(np.asarray(q))  # noqa: E731
    prog.joint_to([0.5, 0.7, -2.2, 0.3, 0.6, 0.2], fly=60)
    prog.joint_to([0.9, 0.5, -2.0, 0.1, 0.9, -0.3])
    prog.linear_to(pose([0.7, 0.8, -2.3, 0.2, 0.7, 0.0]), **lin)
    prog.dwell(0.5)
    prog.joint_to([-0.4, 0.4, -2.1, -0.3, 0.5, 0.4], fly=60, law="double_s", jerk_time=0.1)
    prog.joint_to([-0.8, 0.6, -2.5, 0.0, 0.9, 0.0], fly=60)
    prog.joint_to([-0.2, 0.9, -2.6, 0.4, 0.4, -0.4])
    prog.linear_to(pose([0.0, 0.7, -2.2, 0.0, 0.8, 0.0]), **lin)
    prog.joint_to([0.3, 0.5, -2.0, -0.2, 0.7, 0.3], speed=50)
    prog.joint_to(q0)
    return prog.plan()


def test_builtin_arm_report(browser, tmp_path):
    motion = ten_move_program()
    path = tmp_path / "report.html"
    t = time.perf_counter()
    out = motion.report(path, source="-- a program\nMOVE TO p1\n")
    write_ms = (time.perf_counter() - t) * 1e3
    assert out == str(path)
    s = motion.sample(0.002)
    pg = Page(browser, path)
    print(f"\n10-move report: {path.stat().st_size / 1e6:.2f} MB written in {write_ms:.0f} ms; "
          f"ready {pg.ready_ms:.0f} ms after navigation")
    st = pg.state()
    assert st["samples"] == len(s["t"])
    assert st["moves"] == len(motion) == 10
    assert pg.page.locator(".moves-table tbody tr").count() == len(motion.moves())
    assert not_blank(pg.canvas()) > 0.02
    # the arm moves between t = 1 s and t = 6 s: the pixels around the tool change
    i1, i2 = np.searchsorted(s["t"], [1.0, 6.0])
    check_moves_apart(pg, s["t"][i1], s["t"][i2], s["tcp_position"][i1], s["tcp_position"][i2])
    # mid-trajectory, the page's pose is the sample's
    mid = pg.seek(s["t"][i2])
    np.testing.assert_allclose(mid["q"], s["q"][i2], atol=2e-6)
    np.testing.assert_allclose(mid["tcp"], s["tcp_position"][i2], atol=2e-5)
    check_end(pg, s)
    # play at 4x, then pause: the clock runs at about four times the wall clock
    pg.page.select_option(".controls select", "4")
    pg.seek(0)
    pg.page.click(".controls .play")
    pg.page.wait_for_timeout(500)
    pg.page.click(".controls .play")
    st = pg.state()
    assert not st["playing"] and st["speed"] == 4 and st["time"] > 0.5
    # a click on a move in the timeline jumps to its start; the table marks it
    moves = motion.moves()
    pg.page.locator(".lanes .block").nth(4).click()
    st = pg.state()
    assert st["time"] == pytest.approx(moves[4]["start"], abs=1e-9)
    assert st["currentMove"] == 4
    assert "current" in pg.page.locator(".moves-table tbody tr").nth(4).get_attribute("class")
    pg.check_clean()
    pg.close()


def write_run_folder(motion, d, program):
    """The three files of `soave run --out d`, in the documented format."""
    s = motion.sample(0.002)
    n = s["q"].shape[1]
    cols = ["time"] + [f"{p}{j}" for p in ("q", "qd", "qdd") for j in range(1, n + 1)]
    cols += ["tcp_x", "tcp_y", "tcp_z", "tcp_qw", "tcp_qx", "tcp_qy", "tcp_qz"]
    quat = np.tile([1.0, 0.0, 0.0, 0.0], (len(s["t"]), 1))
    table = np.column_stack([s["t"], s["q"], s["qd"], s["qdd"], s["tcp_position"], quat])
    np.savetxt(d / "trajectory.csv", table, delimiter=",", header=",".join(cols), comments="", fmt="%.17g")
    events, k = [], 0
    for m in motion.moves():
        if m["kind"] == "dwell":
            events.append({"time": m["start"], "kind": "wait", "line": 4, "start": m["start"], "end": m["end"]})
            continue
        k += 1
        events.append({"time": m["start"], "kind": "move", "line": 4 + k, "start": m["start"], "end": m["end"],
                       "target": f"pnt{k:04d}p"})
    events.append({"time": 0.0, "kind": "output", "line": 3, "port": "$DOUT[3]", "value": True})
    events.append({"time": 0.0, "kind": "hand", "line": 2, "hand": 1, "action": "open"})
    events.append({"time": motion.duration, "kind": "write", "line": 20, "text": "done"})
    events.sort(key=lambda e: e["time"])
    (d / "timeline.json").write_text(json.dumps(events))
    (d / "summary.json").write_text(json.dumps({
        "cycle_time": motion.duration, "moves": k, "robot": "puma560", "limits_held": True,
        "program": "prog.pdl",
    }))
    (d / "prog.pdl").write_text(program)
    return events


def test_run_folder_report(browser, tmp_path):
    motion = ten_move_program()
    program = "".join(f"-- line {i}\n" for i in range(1, 21))
    events = write_run_folder(motion, tmp_path, program)
    out = soave.view(tmp_path)
    assert out == str(tmp_path / "report.html")
    pg = Page(browser, out)
    moves = [e for e in events if e["kind"] == "move"]
    assert pg.page.locator(".moves-table tbody tr").count() == len(moves) == 9
    # in the middle of the third move, its line runs and is highlighted in the source
    m = moves[2]
    st = pg.seek((m["start"] + m["end"]) / 2)
    assert st["currentLine"] == m["line"]
    assert pg.page.locator(".src-line.current .tx").inner_text() == f"-- line {m['line']}"
    assert f"line {m['line']}: MOVE TO {m['target']}" in pg.page.locator(".controls .now").inner_text()
    assert pg.page.locator(".lanes .tick").count() == 3  # the output, the hand and the write
    check_end(pg, motion.sample(0.002))
    pg.check_clean()
    pg.close()


def test_urdf_arm_with_stl_and_dae_meshes(browser, tmp_path):
    urdf = DATA / "meshed_arm" / "arm.urdf"
    robot = soave.Robot.from_urdf(str(urdf))
    assert robot.dof == 3
    prog = soave.Program(robot, [0.0, 0.3, 0.6])
    prog.joint_to([1.2, -0.4, 1.2], fly=50)
    prog.joint_to([-1.0, 0.6, -0.8])
    prog.joint_to([0.0, 0.3, 0.6])
    motion = prog.plan()
    path = soave.view(motion, tmp_path / "meshed.html", urdf=urdf)
    pg = Page(browser, path)
    info = pg.page.evaluate("window.soaveReport.scene()")
    # base cylinder, shoulder sphere, STL upper arm (12 triangles), DAE forearm (12), tool box
    assert info["visuals"] == 5
    assert info["visualMeshes"] == 5
    assert info["visualTriangles"] >= 24 + 12
    assert not_blank(pg.canvas()) > 0.02
    s = motion.sample(0.002)
    i1, i2 = np.searchsorted(s["t"], [0.25 * motion.duration, 0.6 * motion.duration])
    check_moves_apart(pg, s["t"][i1], s["t"][i2], s["tcp_position"][i1], s["tcp_position"][i2])
    check_end(pg, s)
    assert pg.page.locator(".moves-table tbody tr").count() == 3
    pg.check_clean()
    pg.close()


def test_ten_minute_trajectory(browser, tmp_path):
    # seeded random joint moves, varied speeds, some blended: no repetition for the
    # compression to exploit
    robot = soave.Robot.builtin("puma560")
    rng = np.random.default_rng(11)
    lo = np.array([-2.0, -0.3, -3.0, -1.5, -1.4, -3.0])
    hi = np.array([2.0, 2.5, 0.0, 2.5, 1.4, 3.0])
    prog = soave.Program(robot, [0.0, 0.6, -2.4, 0.0, 0.8, 0.0])

    def add(k):
        for _ in range(k):
            fly = float(rng.uniform(20, 90)) if rng.random() < 0.4 else None
            prog.joint_to(rng.uniform(lo, hi), speed=float(rng.uniform(15, 100)), fly=fly)

    add(150)
    motion = prog.plan()
    while motion.duration < 600.0:
        add(10)
        motion = prog.plan()
    path = tmp_path / "long.html"
    t = time.perf_counter()
    motion.report(path)
    write_s = time.perf_counter() - t
    size = path.stat().st_size
    n = len(motion.sample(0.002)["t"])
    assert n >= 300_000
    assert size < 20e6, f"{size / 1e6:.1f} MB"
    pg = Page(browser, path)
    st = pg.state()
    assert st["samples"] == n
    assert not_blank(pg.canvas()) > 0.02
    # it plays: frames keep coming while the clock runs
    f0 = st["frames"]
    pg.page.click(".controls .play")
    pg.page.wait_for_timeout(1000)
    st = pg.state()
    fps = st["frames"] - f0
    pg.page.click(".controls .play")
    assert st["playing"] and st["time"] > 0.5 and fps >= 5
    print(f"\n10-minute report: {n} samples x 6 joints, {len(motion)} moves, {size / 1e6:.2f} MB, "
          f"written in {write_s:.2f} s; ready {pg.ready_ms:.0f} ms after navigation "
          f"(goto to ready {pg.wall:.2f} s); {fps} frames in 1 s of playing")
    check_end(pg, motion.sample(0.002))
    pg.check_clean()
    pg.close()


def test_urdf_arm_with_obj_meshes_from_pybullet_data(browser, tmp_path):
    """A URDF arm that a package ships: pybullet_data's KUKA iiwa, whose visuals are OBJ."""
    from oracle import require

    pybullet_data = require("pybullet_data")
    urdf = Path(pybullet_data.getDataPath()) / "kuka_iiwa" / "model.urdf"
    robot = soave.Robot.from_urdf(str(urdf))
    q0 = np.zeros(robot.dof)
    prog = soave.Program(robot, q0)
    prog.joint_to([0.8, 0.6, -0.4, -1.2, 0.5, 0.9, 0.3], fly=40)
    prog.joint_to([-0.7, 0.9, 0.3, -0.6, -0.4, 0.5, -0.6])
    motion = prog.plan()
    path = motion.report(tmp_path / "iiwa.html", urdf=str(urdf))
    pg = Page(browser, path)
    info = pg.page.evaluate("window.soaveReport.scene()")
    assert info["visuals"] == 8  # lbr_iiwa_link_0 .. 7
    assert info["visualMeshes"] >= 8 and info["visualTriangles"] > 1000
    assert not_blank(pg.canvas()) > 0.02
    s = motion.sample(0.002)
    i1, i2 = np.searchsorted(s["t"], [0.3 * motion.duration, 0.8 * motion.duration])
    check_moves_apart(pg, s["t"][i1], s["t"][i2], s["tcp_position"][i1], s["tcp_position"][i2])
    check_end(pg, s)
    pg.check_clean()
    pg.close()


def test_bad_input_is_refused_by_name(tmp_path):
    """No browser needed: what view and Motion.report refuse, and how they say it."""
    motion = ten_move_program()
    with pytest.raises(soave.InvalidInputError, match="^invalid what: a int"):
        soave.view(3)
    with pytest.raises(soave.InvalidInputError, match="^invalid robot: only for a soave run folder"):
        soave.view(motion, tmp_path / "r.html", robot="ur5e")
    with pytest.raises(soave.InvalidInputError, match="^invalid period: a folder's samples"):
        soave.view(tmp_path, period=0.01)
    with pytest.raises(soave.InvalidInputError, match="^invalid file .*summary.json"):
        soave.view(tmp_path)
    with pytest.raises(soave.InvalidInputError, match="period"):
        motion.report(tmp_path / "r.html", period=-1.0)
    # a URDF that is not the motion's robot
    urdf = DATA / "meshed_arm" / "arm.urdf"
    with pytest.raises(soave.InvalidInputError, match="^invalid urdf: .*has no movable joint"):
        motion.report(tmp_path / "r.html", urdf=urdf)
    assert not (tmp_path / "r.html").exists()


def test_lecture_program_run_report(browser, tmp_path):
    """The lecture's program (examples/pezzo.pdl with its taught values and I/O scenario), run
    by soave.pdl.run, written as a soave run folder and viewed: its moves, its lines, its I/O."""
    ex = Path(__file__).parents[2] / "examples"
    run = soave.pdl.run(ex / "pezzo.pdl", var=ex / "pezzo.lsv", io=ex / "pezzo.toml")
    assert run.complete
    tr = run.trajectory
    n = tr["q"].shape[1]
    cols = ["time"] + [f"{p}{j}" for p in ("q", "qd", "qdd") for j in range(1, n + 1)]
    cols += ["tcp_x", "tcp_y", "tcp_z", "tcp_qw", "tcp_qx", "tcp_qy", "tcp_qz"]
    table = np.column_stack([tr["time"], tr["q"], tr["qd"], tr["qdd"], tr["tcp_position"], tr["tcp_quaternion"]])
    np.savetxt(tmp_path / "trajectory.csv", table, delimiter=",", header=",".join(cols), comments="", fmt="%.17g")
    (tmp_path / "timeline.json").write_text(json.dumps(run.timeline))
    summary = dict(run.summary, program=str(ex / "pezzo.pdl"))
    (tmp_path / "summary.json").write_text(json.dumps(summary))
    pg = Page(browser, soave.view(tmp_path))
    moves = [e for e in run.timeline if e["kind"] == "move"]
    assert pg.page.locator(".moves-table tbody tr").count() == len(moves) == run.summary["moves"]
    instants = [e for e in run.timeline if e["kind"] in ("output", "input", "hand", "write")]
    assert pg.page.locator(".lanes .tick").count() == len(instants)
    source = (ex / "pezzo.pdl").read_text().split("\n")
    m = moves[1]
    st = pg.seek((m["start"] + m["end"]) / 2)
    assert st["currentLine"] == m["line"]
    assert pg.page.locator(".src-line.current .tx").inner_text() == source[m["line"] - 1]
    assert not_blank(pg.canvas()) > 0.02
    check_end(pg, {"t": tr["time"], "q": tr["q"], "tcp_position": tr["tcp_position"]})
    pg.check_clean()
    pg.close()
