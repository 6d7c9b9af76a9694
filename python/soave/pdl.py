"""PDL2 programs: check a program's text, and run it on a simulated arm.

`check(source)` returns every diagnostic of the program (and of its variable file) as
`Diagnostic` objects, errors first, then warnings; `str(d)` is the compiler-style line
`file:line:col: error CODE: message`, `d.rendered` adds the source line, the caret and the hint
as `soave check` prints them. The codes are those of docs/pdl2.md.

Texts are given as `str`; a `pathlib.Path` (any `os.PathLike`) is read as a file instead. Every
bad argument raises `soave.InvalidInputError` (a `soave.SoaveError`) naming it.

`run(source, var=..., io=..., robot=..., period=..., cycles=...)` checks the program (a program
with an error is refused, naming `source`), runs it on the simulated arm and returns a `Run`:
the trajectory as numpy arrays, the timeline as a list of dicts (the objects of
`timeline.json`), the summary as a dict (`summary.json`), the LUN_CRT text and the warnings. A
runtime error does not raise: the run stops, `run.error` holds it and `summary["complete"]` is
False, with everything computed up to it.
"""

from __future__ import annotations

import json
import math
import numbers
import os
from dataclasses import dataclass, field
from typing import Any, Optional, Union

import numpy as np

from . import _soave
from ._soave import DEFAULT_ROBOT, InvalidInputError, Robot

__all__ = ["Diagnostic", "Run", "check", "run"]

TextOrPath = Union[str, "os.PathLike[str]"]


@dataclass(frozen=True)
class Diagnostic:
    """One diagnostic: a code of spec §12 (C1-C18, L1-L4, W1-W5; R1-R7 at run time)."""

    code: str
    """The code, e.g. "C4"."""
    severity: str
    """"error" or "warning"."""
    line: int
    """1-based line."""
    col: int
    """1-based column of the token's first character (a tab counts as one)."""
    message: str
    """What is wrong, without the code."""
    hint: Optional[str]
    """How to fix it, where that helps."""
    file: str
    """The file name shown (the program's, or the variable file's for L-codes)."""
    start: int
    """Byte offset of the token in the file."""
    end: int
    """Byte offset one past the token."""
    headline: str
    """`file:line:col: error CODE: message`."""
    rendered: str
    """The headline, the source line with a caret under the token, and the hint."""

    def __str__(self) -> str:
        return self.headline

    @property
    def is_error(self) -> bool:
        """Whether the diagnostic is an error (the program is rejected)."""
        return self.severity == "error"


def _text(value: object, name: str, what: str) -> tuple[str, str]:
    """A text argument: `(text, shown name)`; a path is read."""
    if isinstance(value, str):
        return value, ""
    if isinstance(value, os.PathLike):
        path = os.fspath(value)
        try:
            with open(path, encoding="utf-8") as f:
                return f.read(), str(path)
        except (OSError, UnicodeDecodeError) as e:
            raise InvalidInputError(f"invalid {name} = {path!r}: cannot read {what}: {e}") from None
    raise InvalidInputError(
        f"invalid {name}: must be {what} as a str, or a pathlib.Path to read, got {type(value).__name__}"
    )


def _flag(value: object, name: str) -> bool:
    if not isinstance(value, bool):
        raise InvalidInputError(f"invalid {name} = {value!r}: must be True or False")
    return value


def _robot(robot: object) -> Robot:
    """The arm: None (the default arm), a built-in name, a URDF file, or a soave.Robot."""
    if robot is None:
        return Robot.builtin(DEFAULT_ROBOT)
    if isinstance(robot, Robot):
        return robot
    if isinstance(robot, os.PathLike):
        robot = os.fspath(robot)
    if isinstance(robot, str):
        if robot.lower() in Robot.builtin_names():
            return Robot.builtin(robot.lower())
        if robot.endswith(".urdf") or os.path.isfile(robot):
            try:
                return Robot.from_urdf(robot)
            except _soave.SoaveError as e:
                raise InvalidInputError(f"invalid robot = {robot!r}: {e}") from None
        names = ", ".join(Robot.builtin_names())
        raise InvalidInputError(
            f"invalid robot = {robot!r}: not a built-in arm ({names}) nor a URDF file"
        )
    raise InvalidInputError(
        f"invalid robot: must be a built-in name, a URDF path or a soave.Robot, got {type(robot).__name__}"
    )


def check(
    source: TextOrPath,
    file_name: Optional[str] = None,
    *,
    var: Optional[TextOrPath] = None,
    lenient: bool = False,
    robot: Union[str, Robot, None] = None,
) -> list[Diagnostic]:
    """Every diagnostic of a program, errors first, then warnings, each in source order.

    `file_name` is the name shown in the messages and the one the PROGRAM name must match (C15);
    without it (and for a `str` source) the messages say `<source>` and C15 is not checked. A
    path as `source` gives its own name. `var` is the variable file (`.lsv` / `.var`); its
    diagnostics (L1-L4) follow the program's, joint counts checked against `robot` (default: the
    default arm). `lenient` accepts OPEN/CLOSE HAND without a number and POS without a
    configuration, with warning W5.
    """
    text, shown = _text(source, "source", "the program's text")
    if file_name is not None:
        if not isinstance(file_name, str):
            raise InvalidInputError(
                f"invalid file_name: must be a str, got {type(file_name).__name__}"
            )
        shown = file_name
    lenient = _flag(lenient, "lenient")
    var_text, var_shown = (None, "")
    if var is not None:
        var_text, var_shown = _text(var, "var", "the variable file's text")
    arm = _robot(robot)
    items = _soave._pdl_check(text, shown, lenient, var_text, var_shown or "<var>", arm.dof)
    return [Diagnostic(**d) for d in items]


@dataclass(frozen=True)
class Run:
    """What a run gives (see the module's docstring and docs/pdl2.md, "soave run")."""

    trajectory: dict[str, np.ndarray]
    """`time` (n,) [s], `q`, `qd`, `qdd` (n, dof) [rad, rad/s, rad/s²], `tcp_position` (n, 3)
    [m], `tcp_quaternion` (n, 4) as w, x, y, z: the columns of trajectory.csv."""
    timeline: list[dict[str, Any]]
    """The events in time order: `time`, `kind`, `line` and the fields of the kind."""
    summary: dict[str, Any]
    """summary.json: `cycle_time`, `moves`, `robot`, `joints` (the peak use of each limit),
    `limits_held`, `complete`, `error`, ..."""
    output: str
    """What the program wrote to LUN_CRT."""
    warnings: list[Diagnostic] = field(default_factory=list)
    """The warnings of the check (and of the variable file)."""
    error: Optional[Diagnostic] = None
    """The runtime error that stopped the run (R1-R8), or None."""

    @property
    def complete(self) -> bool:
        """Whether the run completed without a runtime error."""
        return self.error is None


def _number(value: object, name: str, allowed: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InvalidInputError(f"invalid {name} = {value!r}: must be a number, {allowed}")
    x = float(value)
    if not math.isfinite(x) or x <= 0:
        raise InvalidInputError(f"invalid {name} = {value!r}: must be {allowed}")
    return x


def run(
    source: TextOrPath,
    file_name: Optional[str] = None,
    *,
    var: Optional[TextOrPath] = None,
    io: Optional[TextOrPath] = None,
    robot: Union[str, Robot, None] = None,
    period: float = 0.002,
    cycles: int = 1,
    lenient: bool = False,
    time_optimal: bool = False,
    path_tolerance: float = 1e-5,
) -> Run:
    """Checks and runs a program on the simulated arm `robot` (default: the default arm).

    `var` is the variable file (the taught values), `io` the I/O scenario (TOML `[[event]]`
    tables with `time`, `port`, `value`); both texts or paths. `period` [s] samples the
    trajectory; `cycles` is how many times the CYCLE part of a `BEGIN CYCLE` program runs.
    `time_optimal` times every move that stops by TOPP, as `soave run --time-optimal` does
    (joint moves along their line, linear and circular moves along their path, fitted within
    `path_tolerance` [m]); a move TOPP cannot time keeps the uniform timing and is listed in
    `summary["time_optimal"]["fallback"]`.
    """
    text, shown = _text(source, "source", "the program's text")
    if file_name is not None:
        if not isinstance(file_name, str):
            raise InvalidInputError(
                f"invalid file_name: must be a str, got {type(file_name).__name__}"
            )
        shown = file_name
    var_text, var_shown = (None, "")
    if var is not None:
        var_text, var_shown = _text(var, "var", "the variable file's text")
    io_text, io_shown = (None, "")
    if io is not None:
        io_text, io_shown = _text(io, "io", "the I/O scenario (TOML)")
    period = _number(period, "period", "finite and > 0 [s]")
    if isinstance(cycles, bool) or not isinstance(cycles, numbers.Integral) or not 1 <= cycles <= 2**32 - 1:
        raise InvalidInputError(f"invalid cycles = {cycles!r}: must be a whole number >= 1")
    lenient = _flag(lenient, "lenient")
    time_optimal = _flag(time_optimal, "time_optimal")
    path_tolerance = _number(path_tolerance, "path_tolerance", "finite and > 0 [m]")
    arm = _robot(robot)
    traj, timeline, summary, output, warnings, error = _soave._pdl_run(
        text, shown, var_text, var_shown or "<var>", io_text, io_shown or "<io>",
        arm, period, int(cycles), lenient, time_optimal, path_tolerance,
    )
    return Run(
        trajectory=traj,
        timeline=json.loads(timeline),
        summary=json.loads(summary),
        output=output,
        warnings=[Diagnostic(**d) for d in warnings],
        error=None if error is None else Diagnostic(**error),
    )
