//! The interpreter on the real simulated arm (soave_pdl::sim::SimArm, PUMA 560): the lecture's
//! program with its taught positions and an I/O scenario, a blending MOVEFLY … ADVANCE pair, an
//! output between moves, and a palletizing loop inside the joint limits.

use soave_pdl::io::Scenario;
use soave_pdl::run::{EventKind, RunResult};
use soave_pdl::sim::SimArm;
use soave_pdl::RunOptions;
use std::sync::Arc;

fn sim() -> SimArm {
    let puma = Arc::new(soave_robot::builtin("puma560").unwrap());
    SimArm::at_home(puma, 0.002).unwrap()
}

fn run(name: &str, src: &str, lsv: &str, opts: RunOptions) -> RunResult {
    let (checked, vars, vdiags) = soave_pdl::check_with_vars(
        &format!("{name}.pdl"),
        src,
        lsv,
        &[6],
        &soave_pdl::Options::default(),
    );
    assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
    assert!(vdiags.is_empty(), "{vdiags:?}");
    let mut arm = sim();
    let opts = RunOptions { vars, ..opts };
    let r = soave_pdl::run(checked.program.as_ref().unwrap(), &mut arm, &opts);
    assert!(
        r.completed(),
        "{}",
        r.error_line(&format!("{name}.pdl")).unwrap()
    );
    r
}

fn moves(r: &RunResult) -> Vec<(f64, f64, Option<String>)> {
    r.timeline
        .iter()
        .filter_map(|e| match &e.kind {
            EventKind::Move {
                start, end, target, ..
            } => Some((*start, *end, target.clone())),
            _ => None,
        })
        .collect()
}

fn speed(m: &soave_motion::Motion, t: f64) -> f64 {
    let mut ws = soave_motion::Workspace::new(m.model());
    let mut st = soave_motion::JointState::zeros(m.dof());
    m.eval(t, &mut ws, &mut st).unwrap();
    st.qd.iter().map(|v| v * v).sum::<f64>().sqrt()
}

#[test]
fn pezzo_runs_on_the_simulated_arm() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/");
    let src = std::fs::read_to_string(format!("{dir}pezzo.pdl")).unwrap();
    let lsv = std::fs::read_to_string(format!("{dir}pezzo.lsv")).unwrap();
    // Cycle 1: a good piece at 3 s; cycle 2: a piece at 12 s, rejected ($DIN[2] ON from 10 s).
    let io = Scenario::parse(
        "[[event]]\ntime = 3.0\nport = \"$DIN[1]\"\nvalue = true\n\
         [[event]]\ntime = 9.0\nport = \"$DIN[1]\"\nvalue = false\n\
         [[event]]\ntime = 10.0\nport = \"$DIN[2]\"\nvalue = true\n\
         [[event]]\ntime = 12.0\nport = \"$DIN[1]\"\nvalue = true\n",
    )
    .unwrap();
    let r = run(
        "pezzo",
        &src,
        &lsv,
        RunOptions {
            io,
            cycles: 2,
            ..RunOptions::default()
        },
    );
    let m = moves(&r);
    let names: Vec<&str> = m.iter().map(|x| x.2.as_deref().unwrap()).collect();
    assert_eq!(
        names,
        ["riposo", "trasp", "tavola", "riposo", "trasp", "scarto"]
    );
    // No ADVANCE: each move starts after the previous one and the hand action between them.
    for w in m.windows(2) {
        assert!(w[1].0 >= w[0].1 + 0.2 - 1e-9, "{w:?}");
    }
    for x in &m {
        assert!(x.1 > x.0 && x.1.is_finite(), "{x:?}");
    }
    // trasp waits for the piece: the move starts at the first 10 ms scan at or after the input.
    let wait_end = |from: f64| {
        r.timeline
            .iter()
            .find_map(|e| match e.kind {
                EventKind::Wait { start, end } if start >= from => Some(end),
                _ => None,
            })
            .unwrap()
    };
    let w1 = wait_end(0.0);
    assert!((3.0..3.0 + 0.01 + 1e-9).contains(&w1), "{w1}");
    assert!((m[1].0 - w1).abs() < 1e-9);
    let w2 = wait_end(m[3].1);
    assert!((12.0..12.01 + 1e-9).contains(&w2), "{w2}");
    assert!(m[4].0 >= 12.0);
    assert_eq!(r.cycle_starts.len(), 2);
    // The run ends with the last OPEN HAND (0.2 s), after the last move and its settling.
    let settle = r.end_time - 0.2 - m[5].1;
    assert!(settle > 0.0 && settle < 0.1, "{} {:?}", r.end_time, m[5]);
    let motion = r.motion.as_ref().expect("a trajectory");
    assert!(motion.certificate().holds(1e-9));
    // The arm stands still while waiting for the piece.
    assert!(speed(motion, (m[0].1 + m[1].0) / 2.0) < 1e-9);
    assert_eq!(r.robot, "puma560");
}

#[test]
fn movefly_advance_blends_and_an_output_fires_between_moves() {
    let src = "PROGRAM fly
BEGIN
  MOVE TO {0, 30, -40, 0, 20, 0}
  $DOUT[1] := ON
  MOVEFLY TO {30, 45, -60, 10, 40, 20} ADVANCE
  MOVE TO {50, 30, -70, 20, 60, 30}
  $DOUT[1] := OFF
END fly
";
    let r = run("fly", src, "", RunOptions::default());
    let m = moves(&r);
    assert_eq!(m.len(), 3);
    // The output between the first two moves is set when the first one has ended, the second
    // output when the last one has.
    let outs: Vec<(f64, bool)> = r
        .timeline
        .iter()
        .filter_map(|e| match &e.kind {
            EventKind::Output {
                value: soave_pdl::run::IoValue::Bool(b),
                ..
            } => Some((e.time, *b)),
            _ => None,
        })
        .collect();
    assert_eq!(outs.len(), 2);
    assert!(
        outs[0].0 >= m[0].1 && outs[0].0 <= m[1].0 + 1e-9,
        "{outs:?} {m:?}"
    );
    assert!(outs[1].0 >= m[2].1 - 1e-9, "{outs:?} {m:?}");
    // The MOVEFLY blends into the next move: the arm never stops between them.
    let motion = r.motion.as_ref().unwrap();
    assert_eq!(motion.blends().len(), 1);
    let mut slowest = f64::INFINITY;
    let mut t = m[1].0 + 0.05;
    while t < m[2].1 - 0.05 {
        slowest = slowest.min(speed(motion, t));
        t += 0.001;
    }
    assert!(slowest > 1e-3, "slowest joint speed {slowest}");
    assert!(
        m[2].0 < m[1].1,
        "the second move starts inside the first's blend: {m:?}"
    );
}

#[test]
fn a_palletizing_loop_stays_inside_the_joint_limits() {
    let src = "PROGRAM pallet
VAR corner, p : POSITION
VAR i, j : INTEGER
BEGIN
  corner := POS(450, -150, 450, 0, 180, 0, '')
  FOR i := 0 TO 2 DO
    FOR j := 0 TO 1 DO
      p := corner
      POS_SHIFT(p, VEC(0, 100 * i, 80 * j))
      MOVE TO p
      MOVE LINEAR RELATIVE VEC(0, 0, -50) IN BASE
      CLOSE HAND 1
      MOVE LINEAR AWAY 50
      OPEN HAND 1
    ENDFOR
  ENDFOR
END pallet
";
    let r = run("pallet", src, "", RunOptions::default());
    assert_eq!(r.moves, 18);
    let motion = r.motion.as_ref().unwrap();
    let model = motion.model();
    let s = motion.sample(0.002).unwrap();
    let n = model.dof();
    let mut worst: f64 = 0.0;
    for k in 0..s.time.len() {
        for (jj, joint) in model.joints().iter().enumerate() {
            let q = s.q[n * k + jj];
            let (lo, hi) = (joint.limits.lower, joint.limits.upper);
            assert!(
                q >= lo - 1e-9 && q <= hi + 1e-9,
                "joint {} at {q} outside {lo}..{hi}",
                jj + 1
            );
            let v = s.qd[n * k + jj].abs() / joint.limits.velocity;
            worst = worst.max(v);
        }
    }
    assert!(worst <= 1.0 + 1e-9, "peak velocity use {worst}");
    assert!(motion.certificate().holds(1e-9));
}

#[test]
fn advance_moves_block_on_a_full_queue() {
    let src = "PROGRAM queue
BEGIN
  MOVE TO {0, 30, -40, 0, 20, 0} ADVANCE
  MOVE TO {10, 35, -45, 0, 25, 0} ADVANCE
  MOVE TO {20, 40, -50, 0, 30, 0} ADVANCE
  MOVE TO {30, 45, -55, 0, 35, 0} ADVANCE
  MOVE TO {40, 50, -60, 0, 40, 0} ADVANCE
  WRITE ('queued', NL)
END queue
";
    let r = run("queue", src, "", RunOptions::default());
    let m = moves(&r);
    assert_eq!(m.len(), 5);
    // $NUM_MB_AHEAD = 3 moves may wait behind the one running: the first four are queued at
    // 0 s, the fifth waits until the first has finished and the second starts.
    let waits: Vec<(u32, f64, f64)> = r
        .timeline
        .iter()
        .filter_map(|e| match e.kind {
            EventKind::Wait { start, end } => Some((e.line, start, end)),
            _ => None,
        })
        .collect();
    assert_eq!(waits.len(), 1, "{waits:?}");
    assert_eq!((waits[0].0, waits[0].1), (7, 0.0));
    assert!(
        waits[0].2 >= m[0].1 - 1e-9 && waits[0].2 <= m[1].0 + 1e-9,
        "{waits:?} {m:?}"
    );
    let write = r
        .timeline
        .iter()
        .find(|e| matches!(e.kind, EventKind::Write { .. }))
        .unwrap();
    assert!((write.time - waits[0].2).abs() < 1e-12);
    assert!(r.end_time >= m[4].1);
}

#[test]
fn kinematic_built_ins_agree_with_the_arm() {
    let src = "PROGRAM kin
VAR j, j2 : JOINTPOS
VAR p, q, r : POSITION
VAR x, y, z, e1, e2, e3 : REAL
VAR cf : STRING[20]
BEGIN
  $TOOL := POS(0, 0, 50, 0, 0, 0, '')
  j := {10, 40, -60, 5, 30, 15}
  JNTP_TO_POS(j, p)
  POS_TO_JNTP(p, j2)
  WRITE (j2, NL)
  MOVE TO j
  q := ARM_POS
  POS_XTRT(POS_INV(p) : q, x, y, z, e1, e2, e3, cf)
  WRITE (ROUND(1000 * (ABS(x) + ABS(y) + ABS(z))), ' ', ROUND(1000 * (ABS(e1 + e3) + ABS(e2))), NL)
  r := p
  POS_SHIFT(r, VEC(0, 0, -40))
  MOVE LINEAR TO r
  q := ARM_POS
  POS_XTRT(POS_INV(r) : q, x, y, z, e1, e2, e3, cf)
  WRITE (ROUND(1000 * (ABS(x) + ABS(y) + ABS(z))), NL)
  WRITE ($ARM_DATA[1].CAL_SYS, NL)
END kin
";
    let r = run("kin", src, "", RunOptions::default());
    let lines: Vec<&str> = r.output.lines().collect();
    // POS_TO_JNTP(JNTP_TO_POS(j)) gives j back (the configuration string of j selects it).
    let back: Vec<f64> = lines[0]
        .trim_matches(|c| c == '{' || c == '}')
        .split(", ")
        .map(|s| s.parse().unwrap())
        .collect();
    for (a, b) in back.iter().zip([10.0, 40.0, -60.0, 5.0, 30.0, 15.0]) {
        assert!((a - b).abs() < 1e-6, "{back:?}");
    }
    // ARM_POS after the joint move is the pose JNTP_TO_POS computed (to 1 µm, 0.001 deg).
    assert_eq!(lines[1], "0 0");
    // After the linear move 40 mm down (POS_SHIFT is in the base frame), ARM_POS is that pose.
    assert_eq!(lines[2], "0");
    assert_eq!(lines[3], "{0.0, 0.0, 0.0, 0.0, 0.0, 0.0}");
}

#[test]
fn with_spd_opt_spd_topp_times_that_move_by_topp() {
    // Two moves to the same joints and back; only the first asks for TOPP. On the stock PUMA
    // only velocity and acceleration bind, where TOPP's optimum is the trapezoid itself.
    let src = "PROGRAM t
VAR a, h : JOINTPOS
BEGIN
  h := ARM_JNTP
  a := h
  a[1] := a[1] + 40
  a[2] := a[2] - 20
  MOVE TO a WITH $SPD_OPT = SPD_TOPP
  MOVE TO h
END t
";
    let (checked, _, _) =
        soave_pdl::check_with_vars("t.pdl", src, "", &[6], &soave_pdl::Options::default());
    assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
    let mut arm = sim();
    let r = soave_pdl::run(
        checked.program.as_ref().unwrap(),
        &mut arm,
        &RunOptions::default(),
    );
    assert!(r.completed(), "{}", r.error_line("t.pdl").unwrap());
    let used = arm.time_optimal_use().expect("a move asked for TOPP");
    assert_eq!(used.moves, 1, "{used:?}");
    assert!(
        ((used.duration_topp - used.duration_uniform) / used.duration_uniform).abs() <= 1e-3,
        "{used:?}"
    );
    let m = moves(&r);
    // the move back is the same line reversed under the same limits: the same duration
    let (d0, d1) = (m[0].1 - m[0].0, m[1].1 - m[1].0);
    assert!((d0 - used.duration_optimal).abs() <= 1e-9, "{d0} {used:?}");
    assert!((d1 - used.duration_uniform).abs() <= 1e-9, "{d1} {used:?}");
    // without SPD_TOPP nothing is timed by TOPP
    let plain = src.replace(" WITH $SPD_OPT = SPD_TOPP", "");
    let (checked, _, _) =
        soave_pdl::check_with_vars("t.pdl", &plain, "", &[6], &soave_pdl::Options::default());
    let mut arm = sim();
    let r = soave_pdl::run(
        checked.program.as_ref().unwrap(),
        &mut arm,
        &RunOptions::default(),
    );
    assert!(r.completed());
    assert_eq!(arm.time_optimal_use(), None);
}
