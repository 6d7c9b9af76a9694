//! `soave run --time-optimal` and `WITH $SPD_OPT = SPD_TOPP` on linear and circular moves: the
//! simulated arm times them by TOPP along their own path, reports them, and keeps the uniform
//! timing (reported, not an error) where TOPP cannot time a move.

use soave_pdl::arm::{
    Arm, Destination, FlyTraj, FlyType, MoveCommand, MoveKind, MoveSettings, OrntType, SpdOpt,
    Target, TermType,
};
use soave_pdl::run::EventKind;
use soave_pdl::sim::SimArm;
use soave_pdl::RunOptions;
use soave_robot::nalgebra::{Translation3, Vector3};
use soave_robot::{Model, Transform};
use std::sync::Arc;

fn puma() -> Arc<Model> {
    Arc::new(soave_robot::builtin("puma560").unwrap())
}

fn settings() -> MoveSettings {
    MoveSettings {
        term_type: TermType::NoSettle,
        tol_fine: 1e-4,
        tol_coarse: 1e-3,
        tol_jnt_fine: 1e-4,
        tol_jnt_coarse: 1e-3,
        tol_tout: 10.0,
        fly_type: FlyType::Norm,
        fly_traj: FlyTraj::Tol,
        fly_per: 100.0,
        fly_dist: 0.0,
        spd_opt: SpdOpt::Const,
        lin_spd: 0.3,
        rot_spd: 1.0,
        ornt_type: OrntType::RsWorld,
        speed_override: 100.0,
        acc_override: 100.0,
        dec_override: 100.0,
        base: Transform::identity(),
        tool: Transform::identity(),
        uframe: Transform::identity(),
        queue_depth: 3,
    }
}

fn at(p: Vector3<f64>, like: &Transform) -> Target {
    Target::Pose {
        pose: Transform::from_parts(Translation3::from(p), like.rotation),
        config: String::new(),
    }
}

/// A linear move, an arc and a linear move back, on lines 3, 4 and 5.
fn program(m: &Model) -> (Vec<MoveCommand>, Vector3<f64>, Vector3<f64>) {
    let home = soave_pdl::sim::home(m);
    let p0 = soave_robot::tool_pose(m, &home).unwrap();
    let c = p0.translation.vector;
    let a = c + Vector3::new(-0.1, 0.12, -0.1);
    let mk = |kind, dest, line| MoveCommand {
        arm: 1,
        kind,
        dest,
        fly: false,
        advance: false,
        settings: settings(),
        target_name: Some(format!("p{line}")),
        line,
    };
    (
        vec![
            mk(MoveKind::Linear, Destination::To(at(a, &p0)), 3),
            mk(
                MoveKind::Circular,
                Destination::Circular {
                    via: at(a + Vector3::new(0.05, 0.05, 0.02), &p0),
                    to: at(a + Vector3::new(0.1, 0.0, 0.05), &p0),
                },
                4,
            ),
            mk(MoveKind::Linear, Destination::To(at(c, &p0)), 5),
        ],
        c,
        a,
    )
}

fn queue_all(arm: &mut SimArm, cmds: &[MoveCommand]) -> Vec<(f64, f64)> {
    let mut now = 0.0;
    cmds.iter()
        .map(|c| {
            let q = arm.queue(now, c).unwrap();
            now = q.resume_at;
            (q.start, q.end)
        })
        .collect()
}

#[test]
fn linear_and_circular_moves_that_stop_are_timed_by_topp() {
    let m = puma();
    let (cmds, c, a) = program(&m);
    let mut uniform = SimArm::at_home(Arc::clone(&m), 0.002).unwrap();
    let u = queue_all(&mut uniform, &cmds);
    assert_eq!(uniform.time_optimal_use(), None);
    let mut arm = SimArm::at_home(Arc::clone(&m), 0.002).unwrap();
    arm.set_time_optimal(true);
    let t = queue_all(&mut arm, &cmds);
    let used = arm.time_optimal_use().unwrap();
    eprintln!("uniform {u:?}\nTOPP    {t:?}\n{used:?}");
    assert_eq!(
        (
            used.moves,
            used.moves_cartesian,
            used.moves_optimal,
            used.fallbacks
        ),
        (3, 3, 3, 0),
        "{used:?}"
    );
    assert!(
        used.max_path_deviation > 0.0 && used.max_path_deviation <= 0.5e-5,
        "{used:?}"
    );
    for k in 0..3 {
        let (du, dt) = (u[k].1 - u[k].0, t[k].1 - t[k].0);
        assert!(dt < du, "move {k}: TOPP {dt} vs uniform {du}");
    }
    assert!(
        (used.duration_uniform - (u[2].1 - u[0].0)).abs() < 1e-9,
        "{used:?}"
    );
    assert!((used.saved - (used.duration_uniform - used.duration_optimal)).abs() < 1e-12);
    let rec = arm.finish().unwrap();
    for (k, span) in rec.moves.iter().enumerate() {
        assert!((span.start - t[k].0).abs() < 1e-9 && (span.end - t[k].1).abs() < 1e-9);
    }
    let motion = rec.motion.unwrap();
    let cert = motion.certificate().clone();
    assert!(cert.holds(soave_pdl::output::LIMIT_TOLERANCE), "{cert:?}");
    // at 1 kHz: the TCP on the first line within 1e-5 m, at most $LIN_SPD = 0.3 m/s
    let mut ws = soave_motion::Workspace::new(&m);
    let mut st = soave_motion::JointState::zeros(6);
    let (mut dev, mut vmax) = (0.0f64, 0.0f64);
    let u_dir = (a - c).normalize();
    let n = ((t[0].1 - t[0].0) * 1000.0) as usize;
    for k in 0..=n {
        let time = (t[0].0 + k as f64 * 1e-3).min(t[0].1);
        let (w, tw) = motion.tcp(time, &mut ws, &mut st).unwrap();
        let d = w.translation.vector - c;
        dev = dev.max((d - u_dir * d.dot(&u_dir)).norm());
        vmax = vmax.max(Vector3::new(tw[0], tw[1], tw[2]).norm());
    }
    eprintln!("first line: {dev:.2e} m off the line, peak TCP speed {vmax:.6} m/s");
    assert!(dev <= 1e-5, "{dev}");
    assert!(vmax <= 0.3 * (1.0 + 1e-9), "{vmax}");
}

#[test]
fn a_move_topp_cannot_time_runs_with_the_uniform_timing_and_is_reported() {
    let m = puma();
    let (cmds, _, _) = program(&m);
    let mut uniform = SimArm::at_home(Arc::clone(&m), 0.002).unwrap();
    let u = queue_all(&mut uniform, &cmds);
    let mut arm = SimArm::at_home(Arc::clone(&m), 0.002).unwrap();
    arm.set_time_optimal(true);
    // a fit tolerance no joint path of at most 20 000 knots meets
    arm.set_path_tolerance(1e-16, 1e-16).unwrap();
    let t = queue_all(&mut arm, &cmds);
    let used = arm.time_optimal_use().unwrap();
    assert_eq!((used.moves, used.fallbacks), (0, 3), "{used:?}");
    for (k, f) in used.fallback.iter().enumerate() {
        assert_eq!(f.line, 3 + k as u32);
        assert_eq!(f.target, format!("'p{}'", 3 + k));
        assert!(
            f.reason.contains("tolerances 1e-16 m") || f.reason.contains("cannot be refined"),
            "{}",
            f.reason
        );
        // the same times as without TOPP
        assert!((t[k].0 - u[k].0).abs() < 1e-9 && (t[k].1 - u[k].1).abs() < 1e-9);
    }
    assert_eq!(used.fallback[0].kind, MoveKind::Linear);
    assert_eq!(used.fallback[1].kind, MoveKind::Circular);
    eprintln!("{}", used.fallback[1].reason);
    let rec = arm.finish().unwrap();
    assert!(rec
        .motion
        .unwrap()
        .certificate()
        .holds(soave_pdl::output::LIMIT_TOLERANCE));
    let e = arm.set_path_tolerance(0.0, 1e-5).unwrap_err();
    assert_eq!(e.code, "R3");
    assert!(e.message.contains("path tolerance = 0"), "{}", e.message);
}

#[test]
fn where_the_uniform_timing_fails_too_the_move_stops_the_run() {
    // the shoulder's effort limit below gravity along the line: neither timing holds it
    let mut weak = (*puma()).clone();
    weak.joints_mut()[1].limits.effort = 5.0;
    let weak = Arc::new(weak);
    let (cmds, _, _) = program(&weak);
    let mut arm = SimArm::at_home(Arc::clone(&weak), 0.002).unwrap();
    arm.set_time_optimal(true);
    let e = arm.queue(0.0, &cmds[0]).unwrap_err();
    assert_eq!(e.code, "R4", "{e:?}");
    assert!(
        e.message.contains("against gravity") && e.message.contains("'p3'"),
        "{}",
        e.message
    );
}

#[test]
fn move_linear_with_spd_opt_spd_topp_through_the_interpreter() {
    let src = "PROGRAM t
BEGIN
  MOVE LINEAR RELATIVE VEC(-100, 120, -100) IN BASE WITH $SPD_OPT = SPD_TOPP
  MOVE LINEAR RELATIVE VEC(100, -120, 100) IN BASE
END t
";
    let (checked, _, _) =
        soave_pdl::check_with_vars("t.pdl", src, "", &[6], &soave_pdl::Options::default());
    assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
    let run = |src: &str| {
        let (checked, _, _) =
            soave_pdl::check_with_vars("t.pdl", src, "", &[6], &soave_pdl::Options::default());
        let mut arm = SimArm::at_home(puma(), 0.002).unwrap();
        let r = soave_pdl::run(
            checked.program.as_ref().unwrap(),
            &mut arm,
            &RunOptions::default(),
        );
        assert!(r.completed(), "{:?}", r.error_line("t.pdl"));
        let spans: Vec<(f64, f64)> = r
            .timeline
            .iter()
            .filter_map(|e| match &e.kind {
                EventKind::Move { start, end, .. } => Some((*start, *end)),
                _ => None,
            })
            .collect();
        (arm.time_optimal_use(), spans)
    };
    let (used, topp) = run(src);
    let used = used.expect("a move asked for TOPP");
    let (none, uniform) = run(&src.replace(" WITH $SPD_OPT = SPD_TOPP", ""));
    assert_eq!(none, None);
    eprintln!("{used:?}\nTOPP {topp:?}\nuniform {uniform:?}");
    assert_eq!(
        (used.moves, used.moves_cartesian, used.fallbacks),
        (1, 1, 0),
        "{used:?}"
    );
    let (d0, d0u) = (topp[0].1 - topp[0].0, uniform[0].1 - uniform[0].0);
    assert!(
        (d0 - used.duration_optimal).abs() < 1e-9 && (d0u - used.duration_uniform).abs() < 1e-9
    );
    assert!(d0 < d0u, "TOPP {d0} vs uniform {d0u}");
    // the move back did not ask: uniform, the same as without SPD_TOPP
    let (d1, d1u) = (topp[1].1 - topp[1].0, uniform[1].1 - uniform[1].0);
    assert!((d1 - d1u).abs() < 1e-9, "{d1} {d1u}");
}
