//! `soave run`: the lecture's program on the simulated default arm with its taught positions and
//! an I/O scenario; the three files; WRITE text on stdout; check errors, runtime errors and bad
//! options with their exit codes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn soave() -> Command {
    Command::new(env!("CARGO_BIN_EXE_soave"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A fresh folder for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("soave-run-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn text(b: &[u8]) -> String {
    String::from_utf8(b.to_vec()).unwrap()
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn run_in(dir: &Path, args: &[&str]) -> Output {
    soave()
        .current_dir(dir)
        .arg("run")
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn pezzo_runs_with_its_positions_and_scenario() {
    let out_dir = scratch("pezzo");
    let out = run_in(
        &root(),
        &[
            "examples/pezzo.pdl",
            "--io",
            "examples/pezzo.toml",
            "--cycles",
            "3",
            "--out",
            out_dir.to_str().unwrap(),
        ],
    );
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    // pezzo writes nothing: stdout stays empty; the report is on stderr.
    assert_eq!(text(&out.stdout), "");
    assert!(
        stderr.contains("examples/pezzo.pdl: 3 cycles on puma560, cycle time "),
        "{stderr}"
    );

    let s = json(&out_dir.join("summary.json"));
    assert_eq!(s["complete"], true);
    assert_eq!(s["robot"], "puma560");
    assert_eq!(s["cycles"], 3);
    // Three moves a cycle: riposo, trasp, then tavola or scarto.
    assert_eq!(s["moves"], 9);
    assert_eq!(s["limits_held"], true);
    let joints = s["joints"].as_array().unwrap();
    assert_eq!(joints.len(), 6);
    for j in joints {
        for k in [
            "position_use",
            "velocity_use",
            "acceleration_use",
            "torque_use",
        ] {
            let u = j[k].as_f64().unwrap();
            assert!((0.0..=1.0 + 1e-9).contains(&u), "{k} = {u}");
        }
    }
    let cycle_time = s["cycle_time"].as_f64().unwrap();
    let end = s["end_time"].as_f64().unwrap();
    assert!(
        (cycle_time * 3.0 - end).abs() < 1e-9,
        "{cycle_time} x 3 vs {end}"
    );

    // The timeline: moves to the taught positions, the hand, the waits for $DIN[1], the inputs.
    let tl = json(&out_dir.join("timeline.json"));
    let events = tl.as_array().unwrap();
    let targets: Vec<&str> = events
        .iter()
        .filter(|e| e["kind"] == "move")
        .map(|e| e["target"].as_str().unwrap())
        .collect();
    assert_eq!(targets.len(), 9);
    assert_eq!(&targets[..3], ["riposo", "trasp", "tavola"]);
    assert!(
        targets.contains(&"scarto"),
        "a reject goes to scarto: {targets:?}"
    );
    let mut last = 0.0;
    for e in events {
        let t = e["time"].as_f64().unwrap();
        assert!(t >= last, "timeline out of order at {e}");
        last = t;
        assert!(e["line"].as_u64().unwrap() >= 9);
    }
    assert!(events
        .iter()
        .any(|e| e["kind"] == "hand" && e["action"] == "close"));
    assert!(events
        .iter()
        .any(|e| e["kind"] == "input" && e["port"] == "$DIN[1]"));

    // The trajectory: the header of issue 10 and one row per sample.
    let csv = std::fs::read_to_string(out_dir.join("trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let mut want = vec!["time".to_string()];
    for q in ["q", "qd", "qdd"] {
        want.extend((1..=6).map(|j| format!("{q}{j}")));
    }
    want.extend(
        [
            "tcp_x", "tcp_y", "tcp_z", "tcp_qw", "tcp_qx", "tcp_qy", "tcp_qz",
        ]
        .map(String::from),
    );
    assert_eq!(header, want);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len() as u64, s["samples"].as_u64().unwrap());
    assert_eq!(rows[1][0], 0.002);
    assert_eq!(rows.last().unwrap()[0], end);
    std::fs::remove_dir_all(&out_dir).unwrap();
}

#[test]
fn the_variable_file_and_the_scenario_beside_the_program_are_the_defaults() {
    let out_dir = scratch("defaults");
    let out = run_in(
        &root(),
        &["examples/pezzo.pdl", "--out", out_dir.to_str().unwrap()],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let s = json(&out_dir.join("summary.json"));
    assert_eq!(s["complete"], true);
    assert_eq!(
        (s["cycles"].as_u64(), s["moves"].as_u64()),
        (Some(1), Some(3))
    );
    // examples/pezzo.toml: the first piece arrives at 3 s; the arm waits for it.
    let tl = json(&out_dir.join("timeline.json"));
    let trasp = tl
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["target"] == "trasp")
        .unwrap();
    let start = trasp["start"].as_f64().unwrap();
    assert!((3.0..3.011).contains(&start), "{start}");
    std::fs::remove_dir_all(&out_dir).unwrap();
}

#[test]
fn write_goes_to_stdout_and_the_var_file_is_found_beside_the_program() {
    let dir = scratch("write");
    std::fs::write(
        dir.join("hello.pdl"),
        "PROGRAM hello\nVAR n : INTEGER\nBEGIN\n  FOR n := 1 TO 3 DO\n    WRITE LUN_CRT ('piece ', n, NL)\n  ENDFOR\n  MOVE TO home\nEND hello\n"
            .replace("VAR n : INTEGER", "VAR n : INTEGER\n  home : JOINTPOS"),
    )
    .unwrap();
    std::fs::write(
        dir.join("hello.lsv"),
        "home          JNTP Arm: 1 Ax: 6 Priv\n  1: 10 2: 20 3: -30 4: 0 5: 15 6: 0\n",
    )
    .unwrap();
    let out = run_in(&dir, &["hello.pdl", "--out", "o"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(text(&out.stdout), "piece 1\npiece 2\npiece 3\n");
    let s = json(&dir.join("o/summary.json"));
    assert_eq!(s["moves"], 1);
    // The move ends at the taught joints (degrees in the file, radians in the CSV).
    let csv = std::fs::read_to_string(dir.join("o/trajectory.csv")).unwrap();
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|c| c.parse().unwrap())
        .collect();
    for (j, deg) in [10.0_f64, 20.0, -30.0, 0.0, 15.0, 0.0].iter().enumerate() {
        assert!(
            (last[1 + j] - deg.to_radians()).abs() < 1e-9,
            "joint {j}: {last:?}"
        );
    }
    let tl = json(&dir.join("o/timeline.json"));
    let writes: Vec<&str> = tl
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["kind"] == "write")
        .map(|e| e["text"].as_str().unwrap())
        .collect();
    assert_eq!(writes.len(), 3);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_program_with_errors_is_not_run() {
    let dir = scratch("errors");
    let out = soave()
        .current_dir(root().join("crates/pdl/tests/data/lecture"))
        .args(["run", "pezzo.pdl", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains(
            "pezzo.pdl:13:13: error C4: undeclared identifier 'scarico' (did you mean 'scarto'?)\n   |\n13 |     MOVE TO scarico\n"
        ),
        "{stderr}"
    );
    assert!(stderr.contains("pezzo.pdl: 2 errors; not run"), "{stderr}");
    assert_eq!(text(&out.stdout), "");
    assert!(!dir.join("summary.json").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_runtime_error_stops_the_run_and_the_files_say_so() {
    // pezzo.pdl without its variable file: riposo has no value (spec §12's R1).
    let dir = scratch("r1");
    std::fs::copy(root().join("examples/pezzo.pdl"), dir.join("pezzo.pdl")).unwrap();
    let out = run_in(&dir, &["pezzo.pdl", "--out", "o"]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = text(&out.stderr);
    assert!(
        stderr.starts_with(
            "pezzo.pdl:9:11: runtime error R1: 'riposo' is uninitialised (no value in pezzo.lsv)\n  |\n9 |   MOVE TO riposo\n  |           ^~~~~~\n"
        ),
        "{stderr}"
    );
    let s = json(&dir.join("o/summary.json"));
    assert_eq!(s["complete"], false);
    assert_eq!(s["error"]["code"], "R1");
    assert_eq!(s["error"]["line"], 9);
    assert_eq!(s["moves"], 0);
    assert!(dir.join("o/trajectory.csv").is_file());
    assert!(dir.join("o/timeline.json").is_file());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_options_are_usage_errors_naming_the_option() {
    let cases: [(&[&str], &str); 4] = [
        (&["--period", "0"], "--period 0"),
        (&["--period", "-0.002"], "--period -0.002"),
        (&["--robot", "kuka"], "--robot kuka"),
        (&["--io", "missing.toml"], "missing.toml"),
    ];
    for (args, want) in cases {
        let out = soave()
            .current_dir(root())
            .args(["run", "examples/pezzo.pdl"])
            .args(args)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let stderr = text(&out.stderr);
        assert!(stderr.contains(want), "{args:?}: {stderr}");
    }
}

#[test]
fn a_bad_scenario_is_reported_at_its_line() {
    let dir = scratch("scenario");
    std::fs::write(
        dir.join("bad.toml"),
        "[[event]]\ntime = 1.0\nport = '$DIN[1]'\nvalue = true\n\n[[event]]\ntime = -2\nport = '$DIN[1]'\nvalue = false\n",
    )
    .unwrap();
    let out = soave()
        .current_dir(root())
        .args(["run", "examples/pezzo.pdl", "--io"])
        .arg(dir.join("bad.toml"))
        .arg("--out")
        .arg(dir.join("o"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = text(&out.stderr);
    assert!(stderr.contains("bad.toml:7:"), "{stderr}");
    assert!(!dir.join("o/summary.json").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_urdf_arm_and_a_plot() {
    let dir = scratch("urdf");
    std::fs::write(
        dir.join("three.pdl"),
        "PROGRAM three\nBEGIN\n  MOVE TO {20, -10, 30}\n  MOVE TO {0, 0, 0}\nEND three\n",
    )
    .unwrap();
    let urdf = root().join("tests/python/data/meshed_arm/arm.urdf");
    let out = soave()
        .current_dir(&dir)
        .args([
            "run",
            "three.pdl",
            "--out",
            "o",
            "--plot",
            "o/run.html",
            "--robot",
        ])
        .arg(&urdf)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let s = json(&dir.join("o/summary.json"));
    assert_eq!(s["robot"], "meshed_arm");
    assert_eq!(s["joints"].as_array().unwrap().len(), 3);
    assert_eq!(
        s["urdf"].as_str().map(PathBuf::from),
        Some(std::fs::canonicalize(&urdf).unwrap())
    );
    let csv = std::fs::read_to_string(dir.join("o/trajectory.csv")).unwrap();
    assert_eq!(
        csv.lines().next().unwrap(),
        "time,q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3,tcp_x,tcp_y,tcp_z,tcp_qw,tcp_qx,tcp_qy,tcp_qz"
    );
    let html = std::fs::read_to_string(dir.join("o/run.html")).unwrap();
    assert!(
        html.contains("soave run three.pdl") && html.contains("<svg"),
        "{}",
        &html[..200]
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn time_optimal_writes_what_topp_saved_to_the_summary() {
    let dir = scratch("topp");
    std::fs::write(
        dir.join("topp.pdl"),
        "PROGRAM topp\nVAR a, b : JOINTPOS\nBEGIN\n  MOVE TO a\n  MOVE TO b\nEND topp\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("topp.lsv"),
        "a             JNTP Arm: 1 Ax: 6 Priv\n  1: 60 2: 40 3: -60 4: 20 5: 30 6: 10\nb             JNTP Arm: 1 Ax: 6 Priv\n  1: -30 2: 20 3: -40 4: 0 5: 15 6: 0\n",
    )
    .unwrap();
    let plain = run_in(&dir, &["topp.pdl", "--out", "u"]);
    assert_eq!(plain.status.code(), Some(0), "{}", text(&plain.stderr));
    assert!(json(&dir.join("u/summary.json"))
        .get("time_optimal")
        .is_none());
    let out = run_in(&dir, &["topp.pdl", "--out", "t", "--time-optimal"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let s = json(&dir.join("t/summary.json"));
    let t = &s["time_optimal"];
    eprintln!("{t}");
    assert_eq!(t["moves"], 2, "{t}");
    let f = |k: &str| t[k].as_f64().unwrap();
    assert!(f("duration_uniform") > 1.0, "{t}");
    assert!(
        f("duration_optimal") <= f("duration_uniform") + 1e-12,
        "{t}"
    );
    assert!(f("duration_optimal") <= f("duration_topp") + 1e-12, "{t}");
    assert!(
        (f("saved") - (f("duration_uniform") - f("duration_optimal"))).abs() < 1e-12,
        "{t}"
    );
    assert_eq!(s["limits_held"], true);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn spd_topp_times_a_linear_move_and_a_move_topp_cannot_time_warns_and_runs_uniformly() {
    let dir = scratch("topp_linear");
    std::fs::write(
        dir.join("lin.pdl"),
        "PROGRAM lin\nBEGIN\n  MOVE LINEAR RELATIVE VEC(-100, 120, -100) IN BASE WITH $SPD_OPT = SPD_TOPP\n  MOVE LINEAR RELATIVE VEC(100, -120, 100) IN BASE\nEND lin\n",
    )
    .unwrap();
    let out = run_in(&dir, &["lin.pdl", "--out", "t"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(
        !text(&out.stderr).contains("warning"),
        "{}",
        text(&out.stderr)
    );
    let s = json(&dir.join("t/summary.json"));
    let t = &s["time_optimal"];
    eprintln!("{t}");
    assert_eq!(
        (
            t["moves"].as_u64(),
            t["moves_cartesian"].as_u64(),
            t["fallbacks"].as_u64()
        ),
        (Some(1), Some(1), Some(0)),
        "{t}"
    );
    let f = |k: &str| t[k].as_f64().unwrap();
    assert!(f("duration_optimal") < f("duration_uniform"), "{t}");
    assert!(
        f("max_path_deviation") > 0.0 && f("max_path_deviation") < 1e-5,
        "{t}"
    );
    assert_eq!(s["limits_held"], true);
    // --time-optimal with a fit tolerance no path meets: both moves fall back, with a warning
    let out = run_in(
        &dir,
        &[
            "lin.pdl",
            "--out",
            "f",
            "--time-optimal",
            "--path-tolerance",
            "1e-16",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let err = text(&out.stderr);
    eprintln!("{err}");
    assert!(
        err.contains("lin.pdl:3: warning: the linear move to the RELATIVE position runs with the uniform timing: TOPP cannot time it: move 0: the joint path fitted to the linear move")
            && err.contains("lin.pdl:4: warning: the linear move"),
        "{err}"
    );
    let s = json(&dir.join("f/summary.json"));
    let t = &s["time_optimal"];
    assert_eq!(
        (t["moves"].as_u64(), t["fallbacks"].as_u64()),
        (Some(0), Some(2)),
        "{t}"
    );
    assert_eq!(t["fallback"][0]["line"], 3, "{t}");
    assert_eq!(t["fallback"][1]["type"], "linear", "{t}");
    assert!(
        t["fallback"][0]["reason"]
            .as_str()
            .unwrap()
            .contains("max_knots"),
        "{t}"
    );
    // the same times as without TOPP
    let src = std::fs::read_to_string(dir.join("lin.pdl")).unwrap();
    std::fs::write(
        dir.join("lin.pdl"),
        src.replace(" WITH $SPD_OPT = SPD_TOPP", ""),
    )
    .unwrap();
    let plain = run_in(&dir, &["lin.pdl", "--out", "u"]);
    assert_eq!(plain.status.code(), Some(0));
    assert_eq!(
        json(&dir.join("u/summary.json"))["end_time"],
        json(&dir.join("f/summary.json"))["end_time"]
    );
    let bad = run_in(&dir, &["lin.pdl", "--out", "b", "--path-tolerance", "0"]);
    assert_ne!(bad.status.code(), Some(0));
    assert!(
        text(&bad.stderr).contains("--path-tolerance: path tolerance = 0: must be finite and > 0"),
        "{}",
        text(&bad.stderr)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
