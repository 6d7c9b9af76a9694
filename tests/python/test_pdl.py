"""soave.pdl: PDL2 programs from Python (diagnostics as objects; runs on a simulated arm)."""

import pathlib

import numpy as np
import pytest

import soave
from soave import pdl

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "pezzo.pdl"
LECTURE = ROOT / "crates" / "pdl" / "tests" / "data" / "lecture" / "pezzo.pdl"


def test_the_lecture_program_gives_the_spec_diagnostics():
    source = LECTURE.read_text()
    ds = pdl.check(source, file_name="pezzo.pdl")
    assert [(d.code, d.severity, d.line, d.col) for d in ds] == [
        ("C4", "error", 13, 13),
        ("C16", "error", 15, 3),
        ("W3", "warning", 3, 26),
    ]
    assert str(ds[0]) == "pezzo.pdl:13:13: error C4: undeclared identifier 'scarico' (did you mean 'scarto'?)"
    assert str(ds[1]) == "pezzo.pdl:15:3: error C16: OPEN HAND needs a hand number, e.g. 'OPEN HAND 1'"
    assert str(ds[2]) == "pezzo.pdl:3:26: warning W3: variable 'scarto' is declared but never used"
    assert ds[0].is_error and not ds[2].is_error
    assert ds[1].hint == "--lenient assumes hand 1"
    assert ds[0].hint is None
    assert ds[0].message == "undeclared identifier 'scarico' (did you mean 'scarto'?)"
    # The rendering of `soave check`: the line, the caret under the token, the hint.
    assert ds[0].rendered.splitlines() == [
        str(ds[0]),
        "   |",
        "13 |     MOVE TO scarico",
        "   |             ^~~~~~~",
    ]
    assert ds[1].rendered.splitlines()[-1] == "  = hint: --lenient assumes hand 1"
    assert source.encode()[ds[0].start : ds[0].end] == b"scarico"


def test_a_path_gives_its_own_name_and_lenient_downgrades():
    ds = pdl.check(LECTURE)
    assert ds[0].file == str(LECTURE)
    assert str(ds[0]).startswith(f"{LECTURE}:13:13: error C4:")
    lenient = pdl.check(LECTURE, lenient=True)
    assert [(d.code, d.line) for d in lenient] == [("C4", 13), ("W3", 3), ("W5", 15)]


def test_the_corrected_program_and_its_variable_file_pass():
    assert pdl.check(EXAMPLE) == []
    assert pdl.check(EXAMPLE, var=EXAMPLE.with_suffix(".lsv")) == []


def test_a_string_without_a_name_skips_c15():
    src = "PROGRAM demo\nVAR n : INTEGER\nBEGIN\n  n := 2.5\nEND demo\n"
    (d,) = pdl.check(src)
    assert (d.code, d.line, d.col, d.file) == ("C7", 4, 8, "<source>")
    assert str(d).startswith("<source>:4:8: error C7:")
    c15 = pdl.check(src, file_name="other.pdl")
    assert [(x.code, x.line) for x in c15] == [("C15", 1), ("C7", 4)]


def test_variable_file_diagnostics_follow_the_program():
    src = "PROGRAM cell\nVAR home : JOINTPOS\nBEGIN\n  MOVE TO home\nEND cell\n"
    var = "home          JNTP Arm: 1 Ax: 7 Priv\n  1: 0 2: 0 3: 0 4: 0 5: 0 6: 0 7: 0\nextra         INT  Priv 3\n"
    ds = pdl.check(src, file_name="cell.pdl", var=var)
    assert [(d.code, d.line, d.file) for d in ds] == [("L4", 1, "<var>"), ("L1", 3, "<var>")]
    assert "arm 1 has 6 axes" in ds[0].message
    # A 7-axis arm has room for it.
    robot = soave.Robot.from_dh([[0.1, 0.0, 0.0, 0.0]] * 7)
    assert [d.code for d in pdl.check(src, file_name="cell.pdl", var=var, robot=robot)] == ["L1"]


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"source": 3}, "source"),
        ({"source": None}, "source"),
        ({"source": pathlib.Path("/nonexistent/x.pdl")}, "source"),
        ({"source": "PROGRAM a\nBEGIN\nEND a\n", "file_name": 1}, "file_name"),
        ({"source": "PROGRAM a\nBEGIN\nEND a\n", "lenient": 1}, "lenient"),
        ({"source": "PROGRAM a\nBEGIN\nEND a\n", "var": 2.0}, "var"),
        ({"source": "PROGRAM a\nBEGIN\nEND a\n", "robot": "kuka"}, "robot"),
        ({"source": "PROGRAM a\nBEGIN\nEND a\n", "robot": 5}, "robot"),
    ],
)
def test_bad_arguments_raise_soave_error_naming_them(kwargs, name):
    with pytest.raises(soave.SoaveError, match=rf"^invalid {name}\b"):
        pdl.check(**kwargs)


# --- soave.pdl.run ---------------------------------------------------------------------------

SCENARIO = ROOT / "examples" / "pezzo.toml"


def test_pezzo_runs_on_the_default_arm():
    run = pdl.run(EXAMPLE, var=EXAMPLE.with_suffix(".lsv"), io=SCENARIO, cycles=2)
    assert run.complete and run.error is None and run.warnings == []
    s = run.summary
    assert s["robot"] == "puma560" and s["complete"] is True and s["limits_held"] is True
    assert s["cycles"] == 2 and s["moves"] == 6
    assert s["cycle_time"] == pytest.approx(s["end_time"] / 2, abs=1e-12)
    t = run.trajectory
    n = len(t["time"])
    assert n == s["samples"] and n > 1000
    assert t["q"].shape == (n, 6) and t["qd"].shape == (n, 6) and t["qdd"].shape == (n, 6)
    assert t["tcp_position"].shape == (n, 3) and t["tcp_quaternion"].shape == (n, 4)
    assert t["time"][0] == 0.0 and t["time"][1] == 0.002 and t["time"][-1] == s["end_time"]
    assert np.allclose(np.linalg.norm(t["tcp_quaternion"], axis=1), 1.0, atol=1e-12)
    # The samples are the arm's: FK of q is the TCP.
    robot = soave.Robot.builtin("puma560")
    for k in (0, n // 3, n - 1):
        assert np.allclose(robot.fk(t["q"][k])[:3, 3], t["tcp_position"][k], atol=1e-12)
    # The timeline: the moves of the lecture's program, in time order.
    moves = [e for e in run.timeline if e["kind"] == "move"]
    assert [e["target"] for e in moves] == ["riposo", "trasp", "tavola", "riposo", "trasp", "scarto"]
    times = [e["time"] for e in run.timeline]
    assert times == sorted(times)
    # The arm waits for the first piece ($DIN[1] at 3 s), then moves to trasp.
    assert 3.0 <= moves[1]["start"] < 3.011
    assert {"time": 3.0, "line": 11, "kind": "input", "port": "$DIN[1]", "value": True} in run.timeline
    # Every joint's limit use, from the certificate, within 1.
    for j in s["joints"]:
        for k in ("position_use", "velocity_use", "acceleration_use", "torque_use"):
            assert 0.0 <= j[k] <= 1.0 + 1e-9


def test_spd_topp_moves_are_reported_in_the_summary():
    src = """PROGRAM t
VAR a, h : JOINTPOS
BEGIN
  h := ARM_JNTP
  a := h
  a[1] := a[1] + 40
  MOVE TO a WITH $SPD_OPT = SPD_TOPP
  MOVE TO h
END t
"""
    run = pdl.run(src)
    assert run.complete
    moves = [e for e in run.timeline if e["kind"] == "move"]
    assert [e["type"] for e in moves] == ["joint", "joint"]
    used = run.summary["time_optimal"]
    assert used["moves"] == 1
    # box limits only: TOPP's optimum is the trapezoid of the move back (same line, reversed)
    back = moves[1]["end"] - moves[1]["start"]
    assert used["duration_topp"] == pytest.approx(back, rel=1e-3)
    assert "time_optimal" not in pdl.run(src.replace(" WITH $SPD_OPT = SPD_TOPP", "")).summary


def test_spd_topp_times_linear_and_circular_moves_along_their_path():
    # MOVE LINEAR / MOVE CIRCULAR ... WITH $SPD_OPT = SPD_TOPP: timed by TOPP along their own
    # path (a joint path fitted within 1e-5 m), faster than the uniform Cartesian law on the
    # PUMA, whose wrist slows that one as a whole.
    src = """PROGRAM t
VAR h, v, e : POSITION
BEGIN
  h := ARM_POS
  MOVE LINEAR RELATIVE VEC(-100, 120, -100) IN BASE WITH $SPD_OPT = SPD_TOPP
  v := ARM_POS
  e := ARM_POS
  POS_SHIFT(v, VEC(50, 50, 20))
  POS_SHIFT(e, VEC(100, 0, 50))
  MOVE CIRCULAR TO e VIA v WITH $SPD_OPT = SPD_TOPP
  MOVE LINEAR TO h WITH $SPD_OPT = SPD_TOPP
END t
"""
    run = pdl.run(src)
    assert run.complete, run.error
    used = run.summary["time_optimal"]
    assert (used["moves"], used["moves_cartesian"], used["moves_optimal"], used["fallbacks"]) == (3, 3, 3, 0)
    assert used["fallback"] == []
    assert 0 < used["max_path_deviation"] <= 5e-6
    assert used["duration_optimal"] < 0.8 * used["duration_uniform"]
    moves = [e for e in run.timeline if e["kind"] == "move"]
    assert [e["type"] for e in moves] == ["linear", "circular", "linear"]
    assert sum(e["end"] - e["start"] for e in moves) == pytest.approx(used["duration_optimal"], abs=1e-9)
    plain = pdl.run(src.replace(" WITH $SPD_OPT = SPD_TOPP", ""))
    assert "time_optimal" not in plain.summary
    assert plain.summary["motion_duration"] > run.summary["motion_duration"] + 1.0
    # time_optimal=True times them all the same; with a fit tolerance no path meets, each
    # keeps the uniform timing and is listed with its line and the reason
    every = pdl.run(src.replace(" WITH $SPD_OPT = SPD_TOPP", ""), time_optimal=True)
    assert every.summary["time_optimal"]["moves_cartesian"] == 3
    assert every.summary["motion_duration"] == pytest.approx(run.summary["motion_duration"], abs=1e-9)
    fell = pdl.run(src, path_tolerance=1e-16)
    used = fell.summary["time_optimal"]
    assert fell.complete and (used["moves"], used["fallbacks"]) == (0, 3)
    assert [(f["line"], f["type"]) for f in used["fallback"]] == [(5, "linear"), (10, "circular"), (11, "linear")]
    assert all("max_knots" in f["reason"] for f in used["fallback"]), used["fallback"]
    assert fell.summary["motion_duration"] == pytest.approx(plain.summary["motion_duration"], abs=1e-9)
    for bad, name in [({"time_optimal": 1}, "time_optimal"), ({"path_tolerance": 0.0}, "path_tolerance")]:
        with pytest.raises(soave.InvalidInputError, match=rf"^invalid {name}\b"):
            pdl.run(src, **bad)


def test_write_text_and_a_runtime_error():
    src = (
        "PROGRAM w\nVAR n : INTEGER\n  home : JOINTPOS\nBEGIN\n"
        "  FOR n := 1 TO 2 DO\n    WRITE LUN_CRT ('n = ', n, NL)\n  ENDFOR\n"
        "  MOVE TO home\nEND w\n"
    )
    run = pdl.run(src, "w.pdl")
    assert run.output == "n = 1\nn = 2\n"
    assert not run.complete and run.summary["complete"] is False
    e = run.error
    assert (e.code, e.line, e.col) == ("R1", 8, 11)
    assert str(e).startswith("w.pdl:8:11: runtime error R1: 'home' is uninitialised")
    assert e.rendered.splitlines()[2] == "8 |   MOVE TO home"
    assert run.summary["error"]["code"] == "R1" and run.summary["moves"] == 0
    assert [x["kind"] for x in run.timeline] == ["write", "write"]
    # Nothing moved: an empty trajectory with the arm's columns.
    assert run.trajectory["q"].shape == (0, 6)
    # With the taught joints (degrees in the file) it moves there.
    var = "home          JNTP Arm: 1 Ax: 6 Priv\n  1: 10 2: 20 3: -30 4: 0 5: 15 6: 0\n"
    ok = pdl.run(src, "w.pdl", var=var, robot="ur5e", period=0.01)
    assert ok.complete and ok.summary["robot"] == "ur5e"
    assert np.allclose(ok.trajectory["q"][-1], np.radians([10, 20, -30, 0, 15, 0]), atol=1e-12)
    assert np.allclose(np.diff(ok.trajectory["time"][:-1]), 0.01)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"source": 3}, "source"),
        ({"source": LECTURE}, "source"),  # the lecture's program has errors: not run
        ({"var": "riposo POS Priv\n  X:1 Y:2\n"}, "var"),
        ({"io": "[[event]]\ntime = -1\nport = '$DIN[1]'\nvalue = true\n"}, "io"),
        ({"io": 5}, "io"),
        ({"period": 0}, "period"),
        ({"period": float("nan")}, "period"),
        ({"period": "0.002"}, "period"),
        ({"cycles": 0}, "cycles"),
        ({"cycles": 1.5}, "cycles"),
        ({"robot": "kuka"}, "robot"),
        ({"lenient": "yes"}, "lenient"),
    ],
)
def test_run_refuses_bad_arguments_naming_them(kwargs, name):
    args = {"source": EXAMPLE, "io": SCENARIO, **kwargs}
    with pytest.raises(soave.SoaveError, match=rf"^invalid {name}\b"):
        pdl.run(**args)
