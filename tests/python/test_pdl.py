"""soave.pdl: PDL2 programs from Python (diagnostics as objects; runs on a simulated arm)."""

import pathlib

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
