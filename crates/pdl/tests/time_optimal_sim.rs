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
    // TOPP was asked for: it was tried where the uniform timing failed, and failed too
    assert!(
        e.message.contains("; its time-optimal timing fails too: "),
        "{}",
        e.message
    );
    // without TOPP the same move stops the run with the uniform timing's reason alone
    let mut plain = SimArm::at_home(Arc::clone(&weak), 0.002).unwrap();
    let u = plain.queue(0.0, &cmds[0]).unwrap_err();
    assert!(
        e.message.starts_with(&u.message) && !u.message.contains("time-optimal timing"),
        "{}",
        u.message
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

/// A 6R arm in URDF with offsets everywhere (no closed-form IK), masses and no acceleration
/// limits (the planners take each joint's velocity limit per second); its base joint's effort
/// limit is `EFFORT1` [N·m].
const ARM6_URDF: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../tests/python/data/arm6m.urdf"
));

#[test]
fn where_the_uniform_timing_fails_but_topp_can_time_the_move_topp_times_it() {
    let q0 = [0.3, 0.5, 0.9, 0.4, 0.6, 0.2];
    let arm6 = |effort: f64| {
        Arc::new(
            Model::from_urdf_str(&ARM6_URDF.replace("EFFORT1", &effort.to_string()), None).unwrap(),
        )
    };
    let line = |m: &Model| {
        let p0 = soave_robot::tool_pose(m, &q0).unwrap();
        MoveCommand {
            arm: 1,
            kind: MoveKind::Linear,
            dest: Destination::To(at(
                p0.translation.vector + Vector3::new(-0.12, 0.15, -0.1),
                &p0,
            )),
            fly: false,
            advance: false,
            settings: MoveSettings {
                lin_spd: 0.5,
                ..settings()
            },
            target_name: Some("p7".into()),
            line: 7,
        }
    };
    let sim = |m: &Arc<Model>, topp: bool| {
        let mut arm = SimArm::new(Arc::clone(m), &q0, 0.002).unwrap();
        arm.set_cartesian_accelerations(1.0, 10.0).unwrap();
        arm.set_time_optimal(topp);
        arm
    };
    let weak = arm6(1.5);
    let cmd = line(&weak);
    // without TOPP the run stops: slowing uniformly does not bring the base joint's torque
    // within 1.5 N·m
    let e = sim(&weak, false).queue(0.0, &cmd).unwrap_err();
    eprintln!("uniform: {}", e.message);
    assert!(
        e.message.contains("'p7'")
            && e.message
                .contains("still over its effort limit after 8 passes"),
        "{}",
        e.message
    );
    // asked for TOPP: it times the move, and the summary says why it has no uniform timing
    let mut arm = sim(&weak, true);
    let q = arm.queue(0.0, &cmd).unwrap();
    let used = arm.time_optimal_use().unwrap();
    eprintln!("{used:?}");
    assert_eq!(
        (used.moves, used.moves_topp_only, used.fallbacks),
        (0, 1, 0),
        "{used:?}"
    );
    let only = &used.topp_only[0];
    assert_eq!(
        (only.line, only.kind, only.duration_uniform),
        (7, MoveKind::Linear, None)
    );
    assert_eq!(only.reason, e.message);
    assert!((only.duration_topp - (q.end - q.start)).abs() < 1e-9);
    assert!(used.max_path_deviation > 0.0 && used.max_path_deviation <= 0.5e-5);
    let json = serde_json::to_value(&used).unwrap();
    assert!(json["topp_only"][0]["duration_uniform"].is_null(), "{json}");
    assert_eq!(json["moves_topp_only"], 1);
    // the final plan certifies it: the base joint's torque within its 1.5 N·m
    let rec = arm.finish().unwrap();
    let motion = rec.motion.unwrap();
    let cert = motion.certificate();
    assert!(cert.holds(soave_pdl::output::LIMIT_TOLERANCE), "{cert:?}");
    assert!(
        cert.peak_torque[0] <= 1.5 * (1.0 + 1e-9),
        "{:?}",
        cert.peak_torque
    );
    assert!(cert.peak_torque[0] >= 1.5 * 0.99, "{:?}", cert.peak_torque);
    // with 100 N·m both timings exist and TOPP's is shorter than under 1.5 N·m
    let full = arm6(100.0);
    let mut fast = sim(&full, true);
    let f = fast.queue(0.0, &line(&full)).unwrap();
    let fu = fast.time_optimal_use().unwrap();
    eprintln!(
        "TOPP under 1.5 N·m {:.4} s; under 100 N·m {:.4} s (uniform {:.4} s)",
        q.end - q.start,
        f.end - f.start,
        fu.duration_uniform
    );
    assert_eq!((fu.moves, fu.moves_topp_only), (1, 0));
    assert!(q.end - q.start > f.end - f.start);
}

/// A joint move, a line, an arc (MOVEFLY) and a joint move back (MOVE) on the PUMA 560, on
/// lines 10..=13, each asking for TOPP where `topp`.
fn chain_program(m: &Model, topp: bool) -> Vec<MoveCommand> {
    let home = soave_pdl::sim::home(m);
    let q1 = vec![0.4, 0.6, -0.5, 0.3, 0.7, 0.2];
    let p1 = soave_robot::tool_pose(m, &q1).unwrap();
    let a = p1.translation.vector + Vector3::new(-0.1, 0.1, -0.05);
    let b = a + Vector3::new(0.08, 0.08, 0.04);
    let via = 0.5 * (a + b) + Vector3::new(0.03, -0.03, 0.02);
    let spd = if topp { SpdOpt::Topp } else { SpdOpt::Const };
    let mk = |kind, dest, line, fly, fly_type| MoveCommand {
        arm: 1,
        kind,
        dest,
        fly,
        advance: false,
        settings: MoveSettings {
            spd_opt: spd,
            fly_type,
            fly_traj: FlyTraj::Tol,
            fly_per: 60.0,
            fly_dist: 0.02,
            lin_spd: 0.5,
            ..settings()
        },
        target_name: Some(format!("p{line}")),
        line,
    };
    vec![
        mk(
            MoveKind::Joint,
            Destination::To(Target::Joints(q1)),
            10,
            true,
            FlyType::Norm,
        ),
        mk(
            MoveKind::Linear,
            Destination::To(at(a, &p1)),
            11,
            true,
            FlyType::Cart,
        ),
        mk(
            MoveKind::Circular,
            Destination::Circular {
                via: at(via, &p1),
                to: at(b, &p1),
            },
            12,
            true,
            FlyType::Cart,
        ),
        mk(
            MoveKind::Joint,
            Destination::To(Target::Joints(home)),
            13,
            false,
            FlyType::Norm,
        ),
    ]
}

#[test]
fn a_movefly_chain_asking_for_topp_is_timed_as_one_path() {
    let m = puma();
    let mut uniform = SimArm::at_home(Arc::clone(&m), 0.002).unwrap();
    let u = queue_all(&mut uniform, &chain_program(&m, false));
    assert_eq!(uniform.time_optimal_use(), None);
    let mut arm = SimArm::at_home(Arc::clone(&m), 0.002).unwrap();
    let cmds = chain_program(&m, true);
    let mut now = 0.0;
    let mut t = Vec::new();
    for c in &cmds {
        let q = arm.queue(now, c).unwrap();
        // a MOVEFLY that asks for TOPP lets the interpreter go on at once (look-ahead)
        if c.fly {
            assert_eq!(q.resume_at, now);
        }
        now = q.resume_at;
        t.push((q.start, q.end));
    }
    let used = arm.time_optimal_use().unwrap();
    eprintln!("uniform {u:?}\n{used:?}");
    assert_eq!(
        (
            used.chains,
            used.chain_moves,
            used.chains_optimal,
            used.fallbacks
        ),
        (1, 4, 1, 0),
        "{used:?}"
    );
    let c = &used.chain[0];
    assert_eq!(c.lines, [10, 11, 12, 13]);
    // the uniform blended timing is the one the same program gets without TOPP
    assert!(
        (c.duration_uniform - (u[3].1 - u[0].0)).abs() < 1e-9,
        "{c:?} {u:?}"
    );
    let d = c.duration_topp.unwrap();
    assert!(d < c.duration_uniform && (used.chain_duration_optimal - d).abs() < 1e-12);
    assert!(
        c.max_path_deviation > 0.0 && c.max_path_deviation <= 1e-5,
        "{c:?}"
    );
    // $FLY_TYPE = FLY_CART, $FLY_TRAJ = FLY_TOL: the TCP within $FLY_DIST = 2 cm of the via
    // points of lines 11 and 12; the $FLY_PER = 60 % corner of line 10 passes its via point
    assert_eq!(c.corner_distance.len(), 3);
    for k in 1..3 {
        assert!(
            c.corner_distance[k] > 0.0 && c.corner_distance[k] <= 0.02 * (1.0 + 1e-9),
            "{c:?}"
        );
    }
    assert!(c
        .corner_deviation
        .iter()
        .zip(&c.corner_distance)
        .all(|(a, b)| a <= b && *a > 0.0));
    eprintln!(
        "chain: {d:.4} s against {:.4} s blended uniformly ({:.1} % faster)",
        c.duration_uniform,
        100.0 * (1.0 - d / c.duration_uniform)
    );
    // the final program runs the chain as one segment: it starts where the first move was
    // queued to start and ends where the MOVE's queueing said (the earlier moves' ends were
    // provisional); each move's span runs from where the chain leaves the previous move's
    // path to where it rejoins the next one's, so consecutive spans overlap by the corner
    let rec = arm.finish().unwrap();
    assert_eq!(rec.moves.len(), 4);
    assert!((rec.moves[0].start - t[0].0).abs() < 1e-9);
    assert!((rec.moves[3].end - t[3].1).abs() < 1e-9 && (t[3].0 - rec.moves[3].start).abs() < 1e-9);
    for w in rec.moves.windows(2) {
        assert!(
            w[0].start < w[1].start && w[1].start < w[0].end && w[0].end < w[1].end,
            "{:?}",
            rec.moves
        );
    }
    assert!((rec.moves[3].end - rec.moves[0].start - d).abs() < 1e-9);
    let motion = rec.motion.unwrap();
    let cert = motion.certificate().clone();
    assert!(cert.holds(soave_pdl::output::LIMIT_TOLERANCE), "{cert:?}");
    // at 1 kHz and random times: within the joint limits, q and qd continuous
    let (v, a) = m.kinematic_limits().unwrap();
    let mut ws = soave_motion::Workspace::new(&m);
    let mut st = soave_motion::JointState::zeros(6);
    let n = (d * 1000.0) as usize;
    let mut prev: Option<(Vec<f64>, Vec<f64>)> = None;
    for k in 0..=n {
        let time = rec.moves[0].start + k as f64 * 1e-3;
        motion.eval(time, &mut ws, &mut st).unwrap();
        for j in 0..6 {
            assert!(st.qd[j].abs() <= v[j] * (1.0 + 1e-9), "joint {j} at {time}");
            assert!(
                st.qdd[j].abs() <= a[j] * (1.0 + 1e-9),
                "joint {j} at {time}"
            );
        }
        if let Some((q, qd)) = &prev {
            for j in 0..6 {
                assert!((st.q[j] - q[j]).abs() <= v[j] * 1e-3 * (1.0 + 1e-9));
                assert!((st.qd[j] - qd[j]).abs() <= a[j] * 1e-3 * (1.0 + 1e-6));
            }
        }
        prev = Some((st.q.clone(), st.qd.clone()));
    }
    // the arm passes where the moves' targets are near: at the end, the home posture
    let end = arm.joints_at(rec.moves[3].end).unwrap();
    let home = soave_pdl::sim::home(&m);
    assert!(end.iter().zip(&home).all(|(x, y)| (x - y).abs() < 1e-9));
}

#[test]
fn a_chain_that_is_not_all_topp_or_has_started_keeps_its_blended_timing() {
    let m = puma();
    let mut plain = SimArm::at_home(Arc::clone(&m), 0.002).unwrap();
    let u = queue_all(&mut plain, &chain_program(&m, false));
    // one MOVEFLY without SPD_TOPP: not a TOPP chain, the uniform timing, nothing reported
    let mut cmds = chain_program(&m, true);
    cmds[1].settings.spd_opt = SpdOpt::Const;
    let mut arm = SimArm::at_home(Arc::clone(&m), 0.002).unwrap();
    let mut now = 0.0;
    let mut t = Vec::new();
    for c in &cmds {
        let q = arm.queue(now, c).unwrap();
        now = q.resume_at;
        t.push((q.start, q.end));
    }
    assert_eq!(arm.time_optimal_use(), None);
    assert!((t[3].1 - u[3].1).abs() < 1e-9, "{t:?} {u:?}");
    // all asking, but the last move queued after the chain started (a pause before it): the
    // blended timing, and the fallback says why
    let cmds = chain_program(&m, true);
    let mut arm = SimArm::at_home(Arc::clone(&m), 0.002).unwrap();
    let mut now = 0.0;
    let mut t = Vec::new();
    for (k, c) in cmds.iter().enumerate() {
        let q = arm.queue(if k == 3 { now + 0.5 } else { now }, c).unwrap();
        now = q.resume_at;
        t.push((q.start, q.end));
    }
    let used = arm.time_optimal_use().unwrap();
    assert_eq!(
        (used.chains, used.chain.len(), used.fallbacks),
        (0, 1, 1),
        "{used:?}"
    );
    assert_eq!(used.chain[0].duration_topp, None);
    let f = &used.fallback[0];
    assert_eq!(f.line, 13);
    assert!(
        f.reason.contains("lines [10, 11, 12, 13]") && f.reason.contains("started moving"),
        "{}",
        f.reason
    );
    let rec = arm.finish().unwrap();
    assert!(rec
        .motion
        .unwrap()
        .certificate()
        .holds(soave_pdl::output::LIMIT_TOLERANCE));
}

#[test]
fn movefly_moves_with_spd_topp_through_the_interpreter_are_one_chain() {
    let src = "PROGRAM t
BEGIN
  MOVEFLY LINEAR RELATIVE VEC(-100, 120, -100) IN BASE WITH $SPD_OPT = SPD_TOPP
  MOVEFLY LINEAR RELATIVE VEC(100, 80, 50) IN BASE WITH $SPD_OPT = SPD_TOPP
  MOVE LINEAR RELATIVE VEC(0, -150, 60) IN BASE WITH $SPD_OPT = SPD_TOPP
END t
";
    let run = |src: &str| {
        let (checked, _, _) =
            soave_pdl::check_with_vars("t.pdl", src, "", &[6], &soave_pdl::Options::default());
        assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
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
    let used = used.expect("the moves asked for TOPP");
    let (none, uniform) = run(&src.replace(" WITH $SPD_OPT = SPD_TOPP", ""));
    assert_eq!(none, None);
    eprintln!("{used:?}\nTOPP {topp:?}\nuniform {uniform:?}");
    assert_eq!(
        (
            used.chains,
            used.chain_moves,
            used.chains_optimal,
            used.fallbacks
        ),
        (1, 3, 1, 0),
        "{used:?}"
    );
    assert_eq!(used.chain[0].lines, [3, 4, 5]);
    let (d, du) = (topp[2].1 - topp[0].0, uniform[2].1 - uniform[0].0);
    assert!(
        (du - used.chain_duration_uniform).abs() < 1e-9,
        "{du} {used:?}"
    );
    assert!(
        (d - used.chain_duration_optimal).abs() < 1e-9,
        "{d} {used:?}"
    );
    assert!(d < du, "TOPP {d} vs uniform {du}");
    let json = serde_json::to_value(&used).unwrap();
    assert_eq!(json["chain"][0]["lines"], serde_json::json!([3, 4, 5]));
    assert_eq!(json["chains"], 1);
}
