"""Wall time of the `soave` command on PDL2 programs (issue 10's performance targets), end to end
as a user runs it: process start, reading, checking, running, writing the files.

- `soave check` on a generated program of 10 000 lines (routines with parameters and locals,
  loops, IF/SELECT, arithmetic, WRITE, positions and moves; it checks without a diagnostic):
  target under 50 ms.
- `soave run examples/pezzo.pdl` with its variable file and I/O scenario, writing
  trajectory.csv, timeline.json and summary.json: target under 100 ms.

Medians (and the spread) of many runs of the release binary, interleaved, after a warm-up run.

Usage: python bench/bench_pdl.py [--runs 41] [--soave target/release/soave] [--lines 10000]
"""

import argparse
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]


def routine(k):
    """One routine of 27 lines that uses every declaration it makes."""
    return f"""ROUTINE step{k}(n : INTEGER; x : REAL) : REAL
VAR
  i, acc : INTEGER
  y : REAL
BEGIN
  acc := 0
  y := x
  FOR i := 1 TO n DO
    acc := acc + i * {k % 7 + 1} MOD 5
    IF acc > 100 THEN
      acc := acc DIV 2
    ELSE
      y := y + SQRT(ABS(y) + 1.0) / 3
    ENDIF
  ENDFOR
  SELECT acc MOD 3 OF
    CASE (0):
      y := y * 0.5
    CASE (1, 2):
      y := y - 1
    ELSE:
  ENDSELECT
  WHILE y > 1000.0 DO
    y := y / 10
  ENDWHILE
  RETURN (y + acc)
END step{k}
"""


def program(lines):
    """A program of about `lines` lines: routines, then a main body that calls each one."""
    head = ["PROGRAM big", "VAR", "  total : REAL", "  count : INTEGER",
            "  home, work : POSITION", "  label : STRING[40]"]
    # Per routine: its lines and 2 lines of the body that call it.
    per = routine(0).count("\n") + 2
    n = max(1, -(-(lines - len(head) - 8) // per))
    out = head[:]
    for k in range(n):
        out.append(routine(k).rstrip("\n"))
    out += ["BEGIN", "  total := 0", "  count := 0", "  label := 'start'", "  MOVE TO home"]
    for k in range(n):
        out.append(f"  total := total + step{k}(count + {k % 9}, total)")
        out.append("  count := count + 1")
    out += ["  MOVE TO work", "  WRITE LUN_CRT (label, ' ', total, NL)", "END big"]
    return "\n".join(out) + "\n"


def once(cmd, cwd):
    """Wall and CPU time (user + system, from the child's rusage) of one run [s]."""
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode != 0:
        sys.exit(f"{' '.join(map(str, cmd))}: exit {p.returncode}")
    return wall, ru.ru_utime + ru.ru_stime


def median_ms(cmd, runs, cwd):
    """Median wall [ms] (min, max) and median CPU [ms] of `runs` runs (one warm-up first)."""
    once(cmd, cwd)
    walls, cpus = zip(*(once(cmd, cwd) for _ in range(runs)))
    ms = lambda xs: [x * 1e3 for x in xs]  # noqa: E731
    walls, cpus = ms(walls), ms(cpus)
    return statistics.median(walls), min(walls), max(walls), statistics.median(cpus)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=41)
    ap.add_argument("--lines", type=int, default=10000)
    ap.add_argument("--soave", default=str(ROOT / "target" / "release" / "soave"))
    ap.add_argument("--skip-run", action="store_true", help="time soave check only")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        big = tmp / "big.pdl"
        big.write_text(program(a.lines))
        nlines = big.read_text().count("\n")
        check = [a.soave, "check", str(big)]
        r = subprocess.run(check, capture_output=True, text=True, check=False)
        if r.returncode != 0 or r.stdout:
            sys.exit(f"the generated program does not check cleanly:\n{r.stdout[:2000]}{r.stderr}")
        print(f"load average {os.getloadavg()[0]:.1f}; {a.runs} runs each, after one warm-up")
        med, lo, hi, cpu = median_ms(check, a.runs, ROOT)
        print(f"soave check, {nlines} lines ({big.stat().st_size} bytes): wall median {med:.1f} ms "
              f"(min {lo:.1f}, max {hi:.1f}), CPU median {cpu:.1f} ms; target < 50 ms")
        if not a.skip_run:
            run = [a.soave, "run", "examples/pezzo.pdl", "--out", str(tmp / "out")]
            for extra in ([], ["--cycles", "4"]):
                med, lo, hi, cpu = median_ms(run + extra, a.runs, ROOT)
                rows = (tmp / "out" / "trajectory.csv").read_text().count("\n") - 1
                print(f"soave run examples/pezzo.pdl {' '.join(extra)} (3 files, {rows} rows): wall "
                      f"median {med:.1f} ms (min {lo:.1f}, max {hi:.1f}), CPU median {cpu:.1f} ms; "
                      "target < 100 ms")


if __name__ == "__main__":
    main()
