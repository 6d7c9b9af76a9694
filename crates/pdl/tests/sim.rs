//! The simulated arm against spec §10, with the times soave-motion itself gives the same moves.

use soave_geom::PoseLimits;
use soave_motion::cartesian::{CartesianMove, CartesianOptions};
use soave_motion::{End, JointLimitsView, JointMove, MoveOptions, ProfileKind, Program, Segment};
use soave_pdl::arm::{
    Arm, Destination, FlyTraj, FlyType, MoveCommand, MoveKind, MoveSettings, OrntType, RelFrame,
    SpdOpt, Target, TermType,
};
use soave_pdl::sim::{SimArm, SETTLE_TIME_CONSTANT};
use soave_robot::nalgebra::{Translation3, UnitQuaternion, Vector3};
use soave_robot::{Model, Transform};
use std::sync::Arc;

const Q1: [f64; 6] = [0.5, 0.6, -0.5, 0.2, 0.4, 0.1];
const Q2: [f64; 6] = [0.9, 0.9, -0.9, 0.4, 0.7, 0.6];
const Q3: [f64; 6] = [0.2, 0.7, -1.1, -0.3, 0.9, 0.2];

fn puma() -> Arc<Model> {
    Arc::new(soave_robot::builtin("puma560").unwrap())
}

fn arm() -> SimArm {
    SimArm::at_home(puma(), 0.002).unwrap()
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

fn cmd(kind: MoveKind, dest: Destination, fly: bool, advance: bool) -> MoveCommand {
    MoveCommand {
        arm: 1,
        kind,
        dest,
        fly,
        advance,
        settings: settings(),
        target_name: Some("p".into()),
        line: 1,
    }
}

fn joints(q: &[f64]) -> Destination {
    Destination::To(Target::Joints(q.to_vec()))
}

fn pose(p: Transform) -> Destination {
    Destination::To(Target::Pose {
        pose: p,
        config: String::new(),
    })
}

fn home() -> Vec<f64> {
    soave_pdl::sim::home(&puma())
}

/// soave-motion's own duration of a joint move from `a` to `b` at `speed` %.
fn joint_duration(a: &[f64], b: &[f64], speed: f64) -> f64 {
    let m = puma();
    let (mut v, a_lim) = m.kinematic_limits().unwrap();
    v.iter_mut().for_each(|x| *x *= speed / 100.0);
    JointMove::plan(
        a,
        b,
        JointLimitsView {
            velocity: &v,
            acceleration: &a_lim,
            deceleration: &a_lim,
        },
        ProfileKind::Trapezoid,
    )
    .unwrap()
    .duration()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn move_waits_for_the_end_and_moves_follow_each_other() {
    let mut arm = arm();
    let d1 = joint_duration(&home(), &Q1, 100.0);
    let d2 = joint_duration(&Q1, &Q2, 100.0);
    let a = arm
        .queue(0.0, &cmd(MoveKind::Joint, joints(&Q1), false, false))
        .unwrap();
    assert_eq!((a.index, a.start), (0, 0.0));
    assert!(
        close(a.end, d1, 1e-12) && close(a.resume_at, d1, 1e-12),
        "{a:?} {d1}"
    );
    let b = arm
        .queue(
            a.resume_at,
            &cmd(MoveKind::Joint, joints(&Q2), false, false),
        )
        .unwrap();
    assert!(
        close(b.start, d1, 1e-12) && close(b.end, d1 + d2, 1e-12),
        "{b:?}"
    );
    assert!(d1 > 1.0 && d2 > 0.5, "real moves: {d1} {d2}");
    let rec = arm.finish().unwrap();
    let m = rec.motion.unwrap();
    assert!(close(m.duration(), d1 + d2, 1e-9));
    assert!(close(rec.moves[1].start, d1, 1e-9) && close(rec.moves[1].end, d1 + d2, 1e-9));
    assert!(m.certificate().holds(1e-9));
}

#[test]
fn a_late_move_starts_when_queued_after_a_pause() {
    let mut arm = arm();
    let a = arm
        .queue(0.0, &cmd(MoveKind::Joint, joints(&Q1), false, false))
        .unwrap();
    let late = a.resume_at + 1.25;
    let b = arm
        .queue(late, &cmd(MoveKind::Joint, joints(&Q2), false, false))
        .unwrap();
    assert_eq!(b.start, late);
    // the arm stands at Q1 during the pause
    let q = arm.joints_at(a.resume_at + 0.6).unwrap();
    assert!(q.iter().zip(Q1).all(|(a, b)| close(*a, b, 1e-12)));
    let rec = arm.finish().unwrap();
    assert!(close(rec.moves[1].start, late, 1e-9), "{:?}", rec.moves);
    let mut ws = soave_motion::Workspace::new(&puma());
    let mut st = soave_motion::JointState::zeros(6);
    rec.motion
        .unwrap()
        .eval(a.resume_at + 0.6, &mut ws, &mut st)
        .unwrap();
    assert!(st.q.iter().zip(Q1).all(|(a, b)| close(*a, b, 1e-12)));
}

#[test]
fn settling_fine_coarse_nosettle_and_timeout() {
    let times = |term: TermType| {
        let mut arm = arm();
        let mut c = cmd(MoveKind::Joint, joints(&Q1), false, false);
        c.settings.term_type = term;
        let q = arm.queue(0.0, &c).unwrap();
        q.resume_at - q.end
    };
    let (fine, coarse, none) = (
        times(TermType::Fine),
        times(TermType::Coarse),
        times(TermType::NoSettle),
    );
    let (jf, jc) = (times(TermType::JntFine), times(TermType::JntCoarse));
    assert_eq!(none, 0.0);
    assert!(fine > coarse && coarse > 0.0, "{fine} {coarse}");
    assert!(jf > jc && jc > 0.0, "{jf} {jc}");
    // settle = tau ln(e0 / tol): the two tolerances differ by a factor 10
    let ln10 = SETTLE_TIME_CONSTANT * 10f64.ln();
    assert!(
        close(fine - coarse, ln10, 1e-12),
        "{} vs {ln10}",
        fine - coarse
    );
    assert!(close(jf - jc, ln10, 1e-12));
    // the next move starts after the settling
    let mut arm = arm();
    let mut c = cmd(MoveKind::Joint, joints(&Q1), false, true);
    c.settings.term_type = TermType::Fine;
    let a = arm.queue(0.0, &c).unwrap();
    assert_eq!(a.resume_at, 0.0);
    let b = arm
        .queue(0.0, &cmd(MoveKind::Joint, joints(&Q2), false, false))
        .unwrap();
    assert!(close(b.start, a.end + fine, 1e-12), "{b:?} {a:?} {fine}");
    assert!(close(arm.idle_at(0.0).unwrap(), b.end, 1e-12));
    // R6 past $TOL_TOUT
    let mut arm = self::arm();
    let mut c = cmd(MoveKind::Joint, joints(&Q1), false, false);
    c.settings.term_type = TermType::Fine;
    c.settings.tol_tout = 0.5 * fine;
    let e = arm.queue(0.0, &c).unwrap_err();
    assert_eq!(e.code, "R6");
    assert!(
        e.message.contains("'p'") && e.message.contains("$TOL_FINE"),
        "{}",
        e.message
    );
}

#[test]
fn advance_continues_at_once_and_the_arm_still_stops() {
    let mut arm = arm();
    let d1 = joint_duration(&home(), &Q1, 100.0);
    let a = arm
        .queue(0.0, &cmd(MoveKind::Joint, joints(&Q1), false, true))
        .unwrap();
    assert_eq!(a.resume_at, 0.0);
    let b = arm
        .queue(0.1, &cmd(MoveKind::Joint, joints(&Q2), false, true))
        .unwrap();
    assert_eq!(b.resume_at, 0.1);
    assert!(close(b.start, d1, 1e-12));
    let rec = arm.finish().unwrap();
    assert!(rec.motion.unwrap().blends().is_empty());
}

/// The speed of the planned joints at `t` (Euclidean norm of qd).
fn speed_at(m: &soave_motion::Motion, t: f64) -> f64 {
    let mut ws = soave_motion::Workspace::new(m.model());
    let mut st = soave_motion::JointState::zeros(m.dof());
    m.eval(t, &mut ws, &mut st).unwrap();
    st.qd.iter().map(|v| v * v).sum::<f64>().sqrt()
}

#[test]
fn movefly_advance_blends_without_stopping() {
    let mut arm = arm();
    let a = arm
        .queue(0.0, &cmd(MoveKind::Joint, joints(&Q1), true, true))
        .unwrap();
    assert_eq!(a.resume_at, 0.0);
    let b = arm
        .queue(0.0, &cmd(MoveKind::Joint, joints(&Q2), false, false))
        .unwrap();
    // the times soave-motion gives the same program
    let mut p = Program::new(&puma(), &home()).unwrap();
    let fly = MoveOptions {
        end: End::Fly { percent: 100.0 },
        ..MoveOptions::default()
    };
    p.joint_to(&Q1, &fly).unwrap();
    p.joint_to(&Q2, &MoveOptions::default()).unwrap();
    let want = p.plan().unwrap().moves();
    assert!(
        close(b.start, want[1].start, 1e-12) && close(b.end, want[1].end, 1e-12),
        "{b:?} {want:?}"
    );
    let d1 = joint_duration(&home(), &Q1, 100.0);
    assert!(
        b.start < d1 - 0.1,
        "blend starts before the first move's end: {} {d1}",
        b.start
    );
    assert!(close(b.resume_at, b.end, 1e-12));
    let rec = arm.finish().unwrap();
    let m = rec.motion.unwrap();
    assert_eq!(m.blends().len(), 1);
    assert!(close(rec.moves[1].start, b.start, 1e-9));
    // never at rest between the two moves: sampled at 1 ms from the first move's start
    let s = m.sample(0.001).unwrap();
    let mut slowest = f64::INFINITY;
    for (k, &t) in s.time.iter().enumerate() {
        if t > 0.05 && t < rec.moves[1].end - 0.05 {
            let v: f64 = s.qd[6 * k..6 * k + 6]
                .iter()
                .map(|v| v * v)
                .sum::<f64>()
                .sqrt();
            slowest = slowest.min(v);
        }
    }
    assert!(
        slowest > 1e-3,
        "slowest joint speed between the moves {slowest}"
    );
    assert!(speed_at(&m, rec.moves[0].end - 1e-3) > 1e-3);
    assert!(m.certificate().holds(1e-9));
}

#[test]
fn movefly_whose_next_move_comes_too_late_stops() {
    let mut arm = arm();
    let d1 = joint_duration(&home(), &Q1, 100.0);
    let a = arm
        .queue(0.0, &cmd(MoveKind::Joint, joints(&Q1), true, true))
        .unwrap();
    let late = d1 - 0.01; // after the fly start, before the end
    let b = arm
        .queue(late, &cmd(MoveKind::Joint, joints(&Q2), false, false))
        .unwrap();
    assert!(close(b.start, d1, 1e-12), "{b:?} {a:?}");
    let rec = arm.finish().unwrap();
    let m = rec.motion.unwrap();
    assert!(m.blends().is_empty());
    assert!(speed_at(&m, d1) < 1e-12);
}

#[test]
fn movefly_without_advance_resumes_at_the_fly_start() {
    let mut arm = arm();
    let mut c = cmd(MoveKind::Joint, joints(&Q1), true, false);
    c.settings.fly_per = 60.0;
    let a = arm.queue(0.0, &c).unwrap();
    let mv = {
        let m = puma();
        let (v, acc) = m.kinematic_limits().unwrap();
        JointMove::plan(
            &home(),
            &Q1,
            JointLimitsView {
                velocity: &v,
                acceleration: &acc,
                deceleration: &acc,
            },
            ProfileKind::Trapezoid,
        )
        .unwrap()
    };
    let want = mv.duration() - 0.6 * mv.ramps().1;
    assert!(close(a.resume_at, want, 1e-12), "{} {want}", a.resume_at);
    let b = arm
        .queue(
            a.resume_at,
            &cmd(MoveKind::Joint, joints(&Q2), false, false),
        )
        .unwrap();
    assert!(
        b.start >= a.resume_at - 1e-12 && b.start < mv.duration(),
        "{b:?}"
    );
    let rec = arm.finish().unwrap();
    assert_eq!(rec.motion.unwrap().blends().len(), 1);
}

#[test]
fn a_full_queue_blocks_until_a_move_starts() {
    let mut arm = arm();
    let d1 = joint_duration(&home(), &Q1, 100.0);
    let d2 = joint_duration(&Q1, &Q2, 100.0);
    let c = |q: &[f64]| {
        let mut c = cmd(MoveKind::Joint, joints(q), false, true);
        c.settings.queue_depth = 1;
        c
    };
    let a = arm.queue(0.0, &c(&Q1)).unwrap();
    let b = arm.queue(0.0, &c(&Q2)).unwrap();
    assert_eq!((a.resume_at, b.resume_at), (0.0, 0.0));
    // b waits in the queue: c finds it full and goes on when b starts
    let c3 = arm.queue(0.0, &c(&Q3)).unwrap();
    assert!(close(c3.resume_at, d1, 1e-12), "{c3:?} {d1}");
    assert!(close(c3.start, d1 + d2, 1e-12));
    // depth 2 holds both
    let mut arm = self::arm();
    for q in [&Q1, &Q2, &Q3] {
        let mut k = cmd(MoveKind::Joint, joints(q), false, true);
        k.settings.queue_depth = 2;
        assert_eq!(arm.queue(0.0, &k).unwrap().resume_at, 0.0);
    }
}

#[test]
fn joint_to_a_position_reaches_the_pose() {
    let m = puma();
    let target = soave_robot::tool_pose(&m, &Q2).unwrap();
    let mut arm = arm();
    let q = arm
        .queue(0.0, &cmd(MoveKind::Joint, pose(target), false, false))
        .unwrap();
    let end = arm.joints_at(q.end + 1.0).unwrap();
    let got = soave_robot::tool_pose(&m, &end).unwrap();
    assert!((got.translation.vector - target.translation.vector).norm() < 1e-9);
    assert!((got.rotation.matrix() - target.rotation.matrix()).norm() < 1e-9);
    // with a configuration string: the solution with those flags
    let id = Transform::identity();
    let (p, cfg) = arm.pose_of(&Q2, &id, &id, &id).unwrap();
    let all = soave_robot::ik_all(&m, &target).unwrap();
    let other = all
        .as_slice()
        .iter()
        .find(|s| {
            !s.config
                .same_flags(&soave_robot::configuration_of(&m, &Q2).unwrap())
        })
        .expect("another branch within the limits");
    let (_, cfg_o) = arm.pose_of(&other.q, &id, &id, &id).unwrap();
    assert_ne!(cfg, cfg_o);
    let mut arm = self::arm();
    let c = cmd(
        MoveKind::Joint,
        Destination::To(Target::Pose {
            pose: p,
            config: cfg_o.clone(),
        }),
        false,
        false,
    );
    let q = arm.queue(0.0, &c).unwrap();
    let end = arm.joints_at(q.end).unwrap();
    let (p2, cfg2) = arm.pose_of(&end, &id, &id, &id).unwrap();
    assert_eq!(cfg2, cfg_o);
    assert!((p2.translation.vector - p.translation.vector).norm() < 1e-9);
}

#[test]
fn linear_to_a_jointpos_ends_there_on_a_line() {
    let m = puma();
    let mut arm = SimArm::new(Arc::clone(&m), &Q1, 0.002).unwrap();
    let q = arm
        .queue(0.0, &cmd(MoveKind::Linear, joints(&Q3), false, false))
        .unwrap();
    let end = arm.joints_at(q.end).unwrap();
    assert!(
        end.iter().zip(Q3).all(|(a, b)| close(*a, b, 1e-9)),
        "{end:?}"
    );
    // the duration is soave-motion's own for the move at $LIN_SPD, $ROT_SPD
    let target = soave_robot::tool_pose(&m, &Q3).unwrap();
    let o = CartesianOptions::new(PoseLimits {
        max_linear_velocity: 0.3,
        max_linear_acceleration: soave_pdl::sim::LINEAR_ACCELERATION,
        max_angular_velocity: 1.0,
        max_angular_acceleration: soave_pdl::sim::ANGULAR_ACCELERATION,
    });
    let mv = CartesianMove::linear(&m, 0, &Q1, &target, &o).unwrap();
    assert!(
        close(q.end, mv.duration(), 1e-12),
        "{} {}",
        q.end,
        mv.duration()
    );
    // on the segment at mid-time
    let a = soave_robot::tool_pose(&m, &Q1).unwrap().translation.vector;
    let b = target.translation.vector;
    let mid = arm.joints_at(0.37 * q.end).unwrap();
    let p = soave_robot::tool_pose(&m, &mid).unwrap().translation.vector;
    let u = (b - a).normalize();
    let off = (p - a) - u * (p - a).dot(&u);
    assert!(off.norm() < 1e-9, "{}", off.norm());
    let rec = arm.finish().unwrap();
    assert!(close(rec.moves[0].end, q.end, 1e-9));
}

#[test]
fn unreachable_and_out_of_limits_are_r4_naming_them() {
    let mut arm = arm();
    let far = Transform::from_parts(Translation3::new(3.0, 0.0, 0.5), Default::default());
    let mut c = cmd(MoveKind::Joint, pose(far), false, false);
    c.target_name = Some("lontano".into());
    let e = arm.queue(0.0, &c).unwrap_err();
    assert_eq!(e.code, "R4");
    assert!(
        e.message.contains("'lontano'") && e.message.contains("unreachable"),
        "{}",
        e.message
    );
    let mut c = cmd(MoveKind::Linear, pose(far), false, false);
    c.target_name = Some("lontano".into());
    let e = arm.queue(0.0, &c).unwrap_err();
    assert_eq!(e.code, "R4");
    assert!(e.message.contains("'lontano'"), "{}", e.message);
    let mut bad = Q1;
    bad[1] = 4.5; // PUMA joint 2: [-45, 225] deg
    let e = arm
        .queue(0.0, &cmd(MoveKind::Joint, joints(&bad), false, false))
        .unwrap_err();
    assert_eq!(e.code, "R4");
    assert!(
        e.message.contains("axis 2") && e.message.contains("'p'"),
        "{}",
        e.message
    );
    // nothing was queued by the failures
    let ok = arm
        .queue(0.0, &cmd(MoveKind::Joint, joints(&Q1), false, false))
        .unwrap();
    assert_eq!((ok.index, ok.start), (0, 0.0));
}

#[test]
fn overrides_scale_the_move_and_bad_ones_are_refused() {
    let mut arm = arm();
    let mut c = cmd(MoveKind::Joint, joints(&Q1), false, false);
    c.settings.speed_override = 30.0;
    let q = arm.queue(0.0, &c).unwrap();
    assert!(close(q.end, joint_duration(&home(), &Q1, 30.0), 1e-12));
    for v in [0.0, -5.0, 100.5, f64::NAN] {
        let mut c = cmd(MoveKind::Joint, joints(&Q2), false, false);
        c.settings.speed_override = v;
        let e = arm.queue(0.0, &c).unwrap_err();
        assert_eq!(e.code, "R3");
        assert!(e.message.contains("speed override"), "{}", e.message);
    }
    // a product of overrides under 1 %: still a move, slower than at 1 %
    let mut arm = self::arm();
    let mut c = cmd(MoveKind::Joint, joints(&Q1), false, false);
    c.settings.speed_override = 0.5;
    let q = arm.queue(0.0, &c).unwrap();
    assert!(close(q.end, joint_duration(&home(), &Q1, 0.5), 1e-9));
    assert!(q.end > joint_duration(&home(), &Q1, 1.0));
    let rec = arm.finish().unwrap();
    assert!(close(rec.moves[0].end, q.end, 1e-9));
    // a move longer than the motion layer checks (2^20 control periods) is refused
    let mut arm = self::arm();
    let mut c = cmd(MoveKind::Joint, joints(&Q1), false, false);
    c.settings.speed_override = 1e-5;
    let e = arm.queue(0.0, &c).unwrap_err();
    assert_eq!(e.code, "R3");
    assert!(
        e.message.contains("would last 2.86") && e.message.contains("1e-5 %"),
        "{}",
        e.message
    );
}

#[test]
fn frames_user_tool_and_base() {
    let m = puma();
    let tool = Transform::from_parts(
        Translation3::new(0.0, 0.02, 0.12),
        UnitQuaternion::from_euler_angles(0.2, 0.0, 0.3).to_rotation_matrix(),
    );
    let base = Transform::from_parts(
        Translation3::new(0.1, -0.2, 0.3),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 0.4).to_rotation_matrix(),
    );
    let uframe = Transform::from_parts(
        Translation3::new(0.5, 0.1, 0.2),
        UnitQuaternion::from_euler_angles(0.1, -0.2, 0.7).to_rotation_matrix(),
    );
    let mut arm = arm();
    // the pose of Q2 in the user frame with this base and tool, and back
    let (p, cfg) = arm.pose_of(&Q2, &base, &tool, &uframe).unwrap();
    let mut k = (*m).clone();
    k.set_base(base);
    k.set_tool(tool);
    let world = soave_robot::tool_pose(&k, &Q2).unwrap();
    assert!(((uframe * p).translation.vector - world.translation.vector).norm() < 1e-12);
    let q = arm.joints_of(&p, &cfg, &Q1, &base, &tool, &uframe).unwrap();
    assert!(q.iter().zip(Q2).all(|(a, b)| close(*a, b, 1e-9)), "{q:?}");
    // JOINT TO p in those frames ends at Q2
    let mut c = cmd(MoveKind::Joint, pose(p), false, false);
    (c.settings.base, c.settings.tool, c.settings.uframe) = (base, tool, uframe);
    let a = arm.queue(0.0, &c).unwrap();
    let end = arm.joints_at(a.end).unwrap();
    assert!(
        end.iter().zip(Q2).all(|(a, b)| close(*a, b, 1e-9)),
        "{end:?}"
    );
    // RELATIVE in the tool frame: the TCP moves along the tool's own axes
    let by = [0.01, -0.02, 0.03];
    let mut c = cmd(
        MoveKind::Linear,
        Destination::Relative {
            by,
            frame: RelFrame::Tool,
        },
        false,
        false,
    );
    (c.settings.base, c.settings.tool, c.settings.uframe) = (base, tool, uframe);
    let b = arm.queue(a.resume_at, &c).unwrap();
    let end = arm.joints_at(b.end).unwrap();
    let (p2, _) = arm.pose_of(&end, &base, &tool, &uframe).unwrap();
    let want = p.translation.vector + p.rotation * Vector3::from(by);
    assert!(
        (p2.translation.vector - want).norm() < 1e-9,
        "{}",
        (p2.translation.vector - want).norm()
    );
    assert!((p2.rotation.matrix() - p.rotation.matrix()).norm() < 1e-9);
    // AWAY: back along the approach axis of the tool
    let mut c = cmd(
        MoveKind::Linear,
        Destination::Away { distance: 0.05 },
        false,
        false,
    );
    (c.settings.base, c.settings.tool, c.settings.uframe) = (base, tool, uframe);
    let d = arm.queue(b.resume_at, &c).unwrap();
    let qd = arm.joints_at(d.end).unwrap();
    let (p3, _) = arm.pose_of(&qd, &base, &tool, &uframe).unwrap();
    let want = p2.translation.vector - p2.rotation * Vector3::z() * 0.05;
    assert!((p3.translation.vector - want).norm() < 1e-9);
    // ABOUT the tool's z through the TCP: position kept, rotated by the angle
    let mut c = cmd(
        MoveKind::Joint,
        Destination::About {
            axis: [0.0, 0.0, 2.0],
            angle: 0.3,
            frame: RelFrame::Tool,
        },
        false,
        false,
    );
    (c.settings.base, c.settings.tool, c.settings.uframe) = (base, tool, uframe);
    let e = arm.queue(d.resume_at, &c).unwrap();
    let qe = arm.joints_at(e.end).unwrap();
    let (p4, _) = arm.pose_of(&qe, &base, &tool, &uframe).unwrap();
    assert!((p4.translation.vector - p3.translation.vector).norm() < 1e-9);
    let rel = p3.rotation.inverse() * p4.rotation;
    assert!(close(rel.angle(), 0.3, 1e-9));
    assert!((rel.axis().unwrap().into_inner() - Vector3::z()).norm() < 1e-9);
    // the final motion reports each move's own TCP: at the end of the RELATIVE move
    let rec = arm.finish().unwrap();
    let mm = rec.motion.unwrap();
    let mut ws = soave_motion::Workspace::new(&m);
    let mut st = soave_motion::JointState::zeros(6);
    let (w, _) = mm.tcp(rec.moves[1].end - 1e-9, &mut ws, &mut st).unwrap();
    assert!(((uframe * p2).translation.vector - w.translation.vector).norm() < 1e-6);
}

#[test]
fn near_backs_off_along_the_target_approach() {
    let m = puma();
    let target = soave_robot::tool_pose(&m, &Q2).unwrap();
    let mut arm = arm();
    let c = cmd(
        MoveKind::Joint,
        Destination::Near {
            target: Target::Pose {
                pose: target,
                config: String::new(),
            },
            distance: 0.04,
        },
        false,
        false,
    );
    let q = arm.queue(0.0, &c).unwrap();
    let got = soave_robot::tool_pose(&m, &arm.joints_at(q.end).unwrap()).unwrap();
    let want = target.translation.vector - target.rotation * Vector3::z() * 0.04;
    assert!((got.translation.vector - want).norm() < 1e-9);
}

#[test]
fn circular_through_a_via_point() {
    let m = puma();
    let mut arm = SimArm::new(Arc::clone(&m), &Q1, 0.002).unwrap();
    let a = soave_robot::tool_pose(&m, &Q1).unwrap();
    let b = soave_robot::tool_pose(&m, &Q3).unwrap();
    let mid = soave_robot::tool_pose(&m, &[0.35, 0.65, -0.8, -0.05, 0.65, 0.15]).unwrap();
    let c = cmd(
        MoveKind::Circular,
        Destination::Circular {
            via: Target::Pose {
                pose: mid,
                config: String::new(),
            },
            to: Target::Pose {
                pose: b,
                config: String::new(),
            },
        },
        false,
        false,
    );
    let q = arm.queue(0.0, &c).unwrap();
    let end = soave_robot::tool_pose(&m, &arm.joints_at(q.end).unwrap()).unwrap();
    assert!((end.translation.vector - b.translation.vector).norm() < 1e-9);
    // every point on the circle through the three points
    let (p1, p2, p3) = (
        a.translation.vector,
        mid.translation.vector,
        b.translation.vector,
    );
    let n = (p2 - p1).cross(&(p3 - p1)).normalize();
    for k in 1..10 {
        let p = soave_robot::tool_pose(&m, &arm.joints_at(q.end * k as f64 / 10.0).unwrap())
            .unwrap()
            .translation
            .vector;
        assert!((p - p1).dot(&n).abs() < 1e-9, "off the plane");
    }
    assert!(arm
        .queue(q.end, &cmd(MoveKind::Circular, joints(&Q1), false, false))
        .is_err());
}

#[test]
fn fly_cart_maps_to_a_distance_zone_and_zero_distance_stops() {
    let m = puma();
    let corner =
        soave_robot::tool_pose(&m, &Q1).unwrap().translation.vector + Vector3::new(0.1, 0.0, 0.0);
    let run = |dist: f64| {
        let mut arm = SimArm::new(puma(), &Q1, 0.002).unwrap();
        let rel = |by| Destination::Relative {
            by,
            frame: RelFrame::Base,
        };
        let mut c = cmd(MoveKind::Linear, rel([0.1, 0.0, 0.0]), true, true);
        c.settings.fly_type = FlyType::Cart;
        c.settings.fly_dist = dist;
        arm.queue(0.0, &c).unwrap();
        arm.queue(
            0.0,
            &cmd(MoveKind::Linear, rel([0.0, 0.1, 0.0]), false, false),
        )
        .unwrap();
        arm.finish().unwrap().motion.unwrap()
    };
    assert!(run(0.0).blends().is_empty());
    assert!(run(-1.0).blends().is_empty());
    let m2 = run(0.005);
    assert_eq!(m2.blends().len(), 1, "{:?}", m2.moves());
    // within the zone around the corner, and closer to it than the zone's edge somewhere
    let b = m2.blends()[0];
    let mut ws = soave_motion::Workspace::new(&m);
    let mut st = soave_motion::JointState::zeros(6);
    let mut far: f64 = 0.0;
    for k in 0..=400 {
        let t = b.start + (b.end - b.start) * k as f64 / 400.0;
        let (w, _) = m2.tcp(t, &mut ws, &mut st).unwrap();
        far = far.max((w.translation.vector - corner).norm());
    }
    assert!(far <= 0.005 + 1e-9 && far > 1e-4, "{far}");
}

#[test]
fn times_reported_while_queueing_equal_the_final_plan() {
    // a mixed program: joint, fly, linear, waits, settles
    let m = puma();
    let mut arm = arm();
    let p3 = soave_robot::tool_pose(&m, &Q3).unwrap();
    let mut now = 0.0;
    let mut got = Vec::new();
    let script: Vec<(MoveKind, Destination, bool, bool, TermType, f64)> = vec![
        (
            MoveKind::Joint,
            joints(&Q1),
            true,
            true,
            TermType::Fine,
            0.0,
        ),
        (
            MoveKind::Joint,
            joints(&Q2),
            true,
            false,
            TermType::Fine,
            0.0,
        ),
        (
            MoveKind::Joint,
            pose(p3),
            false,
            false,
            TermType::Coarse,
            0.3,
        ),
        (
            MoveKind::Linear,
            Destination::Relative {
                by: [0.0, 0.0, -0.05],
                frame: RelFrame::Base,
            },
            false,
            true,
            TermType::Fine,
            0.0,
        ),
        (
            MoveKind::Joint,
            joints(&Q1),
            false,
            false,
            TermType::JntFine,
            0.0,
        ),
    ];
    for (kind, dest, fly, adv, term, wait) in script {
        let mut c = cmd(kind, dest, fly, adv);
        c.settings.term_type = term;
        let q = arm.queue(now, &c).unwrap();
        got.push(q);
        now = q.resume_at + wait;
    }
    let idle = arm.idle_at(now).unwrap();
    let rec = arm.finish().unwrap();
    let mo = rec.motion.unwrap();
    for (q, s) in got.iter().zip(&rec.moves) {
        assert!(close(q.start, s.start, 1e-9), "{q:?} {s:?}");
    }
    // the ends of the moves that do not blend
    // move 0 blends into move 1 (which ends it later than first planned: soave-motion derates
    // its deceleration for the blend); move 1 cannot blend into move 2 without moving its start
    assert_eq!(mo.blends().len(), 1);
    assert_eq!(mo.blends()[0].from, 0);
    for (k, (q, s)) in got.iter().zip(&rec.moves).enumerate().skip(1) {
        assert!(close(q.end, s.end, 1e-9), "{k}: {q:?} {s:?}");
    }
    assert!(close(mo.duration(), idle, 1e-9), "{} {idle}", mo.duration());
    assert!(mo.certificate().holds(1e-6));
}

#[test]
fn joints_at_before_between_and_after() {
    let mut arm = arm();
    assert_eq!(arm.joints_at(5.0).unwrap(), home());
    let a = arm
        .queue(1.0, &cmd(MoveKind::Joint, joints(&Q1), false, false))
        .unwrap();
    assert_eq!(a.start, 1.0);
    assert_eq!(arm.joints_at(0.5).unwrap(), home());
    assert_eq!(arm.joints_at(a.end + 3.0).unwrap(), Q1.to_vec());
    let mid = arm.joints_at(0.5 * (a.start + a.end)).unwrap();
    let want = joint_duration(&home(), &Q1, 100.0);
    assert!(close(a.end - a.start, want, 1e-12));
    // on the joint-space line, half way by symmetry of the trapezoid
    for j in 0..6 {
        assert!(close(mid[j], 0.5 * (home()[j] + Q1[j]), 1e-9), "{mid:?}");
    }
    assert!(arm.joints_at(f64::NAN).is_err());
    let rec = arm.finish().unwrap();
    assert!(close(rec.moves[0].start, 1.0, 1e-12));
}

#[test]
fn finish_without_moves_and_trait_basics() {
    let mut arm = arm();
    assert_eq!(arm.name(), "puma560");
    assert_eq!(arm.axes(), 6);
    assert_eq!(arm.prismatic(), vec![false; 6]);
    let r = arm.finish().unwrap();
    assert!(r.motion.is_none() && r.moves.is_empty());
    assert!(SimArm::new(puma(), &[0.0; 5], 0.002).is_err());
    assert!(SimArm::new(puma(), &home(), 0.0).is_err());
}

#[test]
fn a_long_blended_chain_keeps_the_final_plan_times() {
    // eight joint moves that all fly (ADVANCE), then a fine one: every start as reported
    let qs = [Q1, Q2, Q3, Q1, Q2, Q3, Q1, Q2, Q3];
    let mut arm = arm();
    let mut got = Vec::new();
    for (k, q) in qs.iter().enumerate() {
        let fly = k + 1 < qs.len();
        let mut c = cmd(MoveKind::Joint, joints(q), fly, fly);
        c.settings.fly_per = 70.0;
        got.push(arm.queue(0.0, &c).unwrap());
    }
    let rec = arm.finish().unwrap();
    let m = rec.motion.unwrap();
    assert!(m.blends().len() >= 6, "{:?}", m.blends());
    // the last move's end is its final one (nothing blends after it); the resume time too
    let last = got.last().unwrap();
    assert!(
        close(last.end, rec.moves[8].end, 1e-9),
        "{last:?} {:?}",
        rec.moves[8]
    );
    assert!(close(last.resume_at, m.duration(), 1e-9));
    assert!(m.certificate().holds(1e-9));
}

/// The lecture's program, examples/pezzo.pdl with its taught positions, on the simulated
/// PUMA 560 through the interpreter: three cycles, a piece present from 0.5 s, rejected in the
/// second cycle.
#[test]
fn pezzo_runs_on_the_simulated_arm() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/");
    let src = std::fs::read_to_string(format!("{dir}pezzo.pdl")).unwrap();
    let var = std::fs::read_to_string(format!("{dir}pezzo.lsv")).unwrap();
    let t = std::time::Instant::now();
    let (checked, vars, vdiags) = soave_pdl::check_with_vars(
        "pezzo.pdl",
        &src,
        &var,
        &[6],
        &soave_pdl::Options::default(),
    );
    assert!(!checked.has_errors() && vdiags.is_empty());
    let scenario = "[[event]]\ntime = 0.5\nport = '$DIN[1]'\nvalue = true\n";
    let opts = soave_pdl::RunOptions {
        cycles: 3,
        vars,
        io: soave_pdl::io::Scenario::parse(scenario).unwrap(),
        ..soave_pdl::RunOptions::default()
    };
    let mut arm = arm();
    let r = soave_pdl::run(checked.program.as_ref().unwrap(), &mut arm, &opts);
    let elapsed = t.elapsed();
    assert!(r.completed(), "{:?}", r.error_line("pezzo.pdl"));
    assert_eq!(r.moves, 9);
    let m = r.motion.as_ref().unwrap();
    let moves: Vec<(f64, f64)> = r
        .timeline
        .iter()
        .filter_map(|e| match e.kind {
            soave_pdl::run::EventKind::Move { start, end, .. } => Some((start, end)),
            _ => None,
        })
        .collect();
    assert_eq!(moves.len(), 9);
    // the moves follow each other, each after the previous one's end, and match the plan
    let planned = m.moves();
    let mut k = 0;
    for w in moves.windows(2) {
        assert!(w[1].0 >= w[0].1 - 1e-9, "{moves:?}");
    }
    for p in planned.iter().filter(|p| p.kind != "dwell") {
        assert!(close(p.start, moves[k].0, 1e-9) && close(p.end, moves[k].1, 1e-9));
        k += 1;
    }
    assert_eq!(k, 9);
    // riposo is reached: the tool at the end of the first move is the taught pose (ZYZ)
    let mut ws = soave_motion::Workspace::new(m.model());
    let mut st = soave_motion::JointState::zeros(6);
    let (tcp, _) = m.tcp(moves[0].1, &mut ws, &mut st).unwrap();
    let want = Vector3::new(0.346624, -0.15005, 0.97145);
    assert!(
        (tcp.translation.vector - want).norm() < 1e-9,
        "{:?}",
        tcp.translation
    );
    let deg = std::f64::consts::PI / 180.0;
    let rz = |a: f64| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a * deg);
    let ry = |a: f64| UnitQuaternion::from_axis_angle(&Vector3::y_axis(), a * deg);
    let r_want = (rz(-180.0) * ry(57.296) * rz(-180.0)).to_rotation_matrix();
    assert!((tcp.rotation.matrix() - r_want.matrix()).norm() < 1e-9);
    assert!(m.certificate().holds(1e-6));
    // the program ends with OPEN HAND after the arm has settled at its last target
    assert!(
        r.end_time >= m.duration() - 1e-9,
        "{} {}",
        r.end_time,
        m.duration()
    );
    eprintln!(
        "pezzo, 3 cycles: {elapsed:?} (check, run, plan), cycle time {:.3} s, motion {:.3} s",
        r.cycle_starts.get(1).copied().unwrap_or(0.0),
        m.duration()
    );
}

#[test]
fn a_move_over_an_effort_limit_is_timed_as_the_final_plan_slows_it() {
    // the PUMA with joint 1's effort limit at its Coulomb friction plus 60 % of the rest of
    // what the move from home to Q2 needs
    let base = puma();
    let mut p = Program::new(&base, &home()).unwrap();
    p.joint_to(&Q2, &MoveOptions::default()).unwrap();
    let peak = p.plan().unwrap().certificate().peak_torque[0];
    let mut weak = (*base).clone();
    let f = weak.joints()[0].friction;
    let coulomb = f.coulomb_positive.max(-f.coulomb_negative);
    assert!(peak > coulomb * 1.1, "{peak} {coulomb}");
    weak.joints_mut()[0].limits.effort = coulomb + 0.6 * (peak - coulomb);
    let weak = Arc::new(weak);
    let nominal = joint_duration(&home(), &Q2, 100.0);
    let mut arm = SimArm::at_home(Arc::clone(&weak), 0.002).unwrap();
    let a = arm
        .queue(0.0, &cmd(MoveKind::Joint, joints(&Q2), false, false))
        .unwrap();
    assert!(
        a.end > nominal * 1.05,
        "slowed for the torque: {} vs {nominal}",
        a.end
    );
    let b = arm
        .queue(
            a.resume_at,
            &cmd(MoveKind::Joint, joints(&Q1), false, false),
        )
        .unwrap();
    let rec = arm.finish().unwrap();
    let m = rec.motion.unwrap();
    assert!(
        close(rec.moves[0].end, a.end, 1e-9),
        "{:?} {a:?}",
        rec.moves
    );
    assert!(close(rec.moves[1].start, b.start, 1e-9) && close(rec.moves[1].end, b.end, 1e-9));
    let c = m.certificate();
    assert!(
        c.torque_use[0] <= 1.0 && c.torque_use[0] > 0.9,
        "{:?}",
        c.torque_use
    );
}

#[test]
fn unsupported_settings_are_r9() {
    let mut arm = SimArm::new(puma(), &Q1, 0.002).unwrap();
    let p3 = soave_robot::tool_pose(&puma(), &Q3).unwrap();
    let mut c = cmd(MoveKind::Linear, pose(p3), false, false);
    c.settings.ornt_type = OrntType::EulWorld;
    let e = arm.queue(0.0, &c).unwrap_err();
    assert_eq!(e.code, "R9");
    assert!(e.message.contains("EUL_WORLD"), "{}", e.message);
    let mut c = cmd(MoveKind::Linear, pose(p3), true, true);
    (c.settings.fly_type, c.settings.fly_traj) = (FlyType::Cart, FlyTraj::Pass);
    let e = arm.queue(0.0, &c).unwrap_err();
    assert_eq!(e.code, "R9");
    assert!(e.message.contains("FLY_PASS"), "{}", e.message);
}

/// A MOVEFLY … ADVANCE pair in PDL2 through the interpreter: the moves overlap in the timeline,
/// the arm never stops between them, and the output after the second MOVE comes once it has
/// ended and settled.
#[test]
fn a_pdl_movefly_advance_pair_blends_through_the_interpreter() {
    let src = "PROGRAM fly\nBEGIN\n  MOVEFLY TO {28.6, 34.4, -28.6, 11.5, 22.9, 5.7} ADVANCE\n  \
               MOVE TO {51.6, 51.6, -51.6, 22.9, 40.1, 34.4}\n  $DOUT[1] := ON\nEND fly\n";
    let checked = soave_pdl::check("fly.pdl", src, &soave_pdl::Options::default());
    assert!(!checked.has_errors(), "{}", checked.render("fly.pdl", src));
    let mut arm = arm();
    let r = soave_pdl::run(
        checked.program.as_ref().unwrap(),
        &mut arm,
        &Default::default(),
    );
    assert!(r.completed(), "{:?}", r.error_line("fly.pdl"));
    let mut moves = Vec::new();
    let mut dout = None;
    for e in &r.timeline {
        match e.kind {
            soave_pdl::run::EventKind::Move { start, end, .. } => moves.push((start, end)),
            soave_pdl::run::EventKind::Output { .. } => dout = Some(e.time),
            _ => {}
        }
    }
    assert_eq!(moves.len(), 2);
    assert!(
        moves[1].0 < moves[0].1 - 0.1,
        "the second starts inside the first: {moves:?}"
    );
    let m = r.motion.as_ref().unwrap();
    assert_eq!(m.blends().len(), 1);
    for k in 1..1000 {
        let t = moves[0].0 + 0.02 + (moves[1].1 - 0.04 - moves[0].0) * k as f64 / 1000.0;
        assert!(speed_at(m, t) > 1e-4, "at rest at {t}");
    }
    let dout = dout.expect("the output event");
    assert!(
        dout > moves[1].1 && dout < moves[1].1 + 0.2,
        "{dout} {moves:?}"
    );
    assert!(
        close(m.duration(), dout, 1e-9),
        "settled when the output is set"
    );
}

const ARM6_URDF: &str = r#"<?xml version="1.0"?>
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
</robot>"#;

#[test]
fn a_urdf_arm_without_a_closed_form_solver() {
    let m = Arc::new(Model::from_urdf_str(ARM6_URDF, None).unwrap());
    let q0 = [0.0, 0.5, 0.6, 0.0, 0.7, 0.0];
    let qa = [0.3, 0.3, 0.8, 0.2, 0.5, -0.2];
    let qb = [-0.2, 0.6, 0.4, -0.1, 0.9, 0.3];
    let mut arm = SimArm::new(Arc::clone(&m), &q0, 0.002).unwrap();
    assert_eq!(arm.name(), "arm6");
    // JOINT TO a POSITION by the numeric solver, nearest the current joints
    let target = soave_robot::tool_pose(&m, &qa).unwrap();
    let a = arm
        .queue(0.0, &cmd(MoveKind::Joint, pose(target), false, false))
        .unwrap();
    let qe = arm.joints_at(a.end).unwrap();
    let got = soave_robot::tool_pose(&m, &qe).unwrap();
    assert!((got.translation.vector - target.translation.vector).norm() < 1e-9);
    assert!((got.rotation.matrix() - target.rotation.matrix()).norm() < 1e-9);
    // the duration is soave-motion's joint move under the URDF's velocity limits
    let mut p = Program::new(&m, &q0).unwrap();
    p.joint_to(&qe, &MoveOptions::default()).unwrap();
    assert!(close(a.end, p.plan().unwrap().moves()[0].end, 1e-12));
    // LINEAR TO a JOINTPOS, and a configuration string is refused on this arm
    let b = arm
        .queue(
            a.resume_at,
            &cmd(MoveKind::Linear, joints(&qb), false, false),
        )
        .unwrap();
    let end = arm.joints_at(b.end).unwrap();
    assert!(
        end.iter().zip(qb).all(|(x, y)| close(*x, y, 1e-9)),
        "{end:?}"
    );
    let c = cmd(
        MoveKind::Joint,
        Destination::To(Target::Pose {
            pose: target,
            config: "S".into(),
        }),
        false,
        false,
    );
    let e = arm.queue(b.resume_at, &c).unwrap_err();
    assert!(e.message.contains("closed-form"), "{}", e.message);
    let (_, cfg) = arm
        .pose_of(
            &qb,
            &Transform::identity(),
            &Transform::identity(),
            &Transform::identity(),
        )
        .unwrap();
    assert_eq!(cfg, "");
    let rec = arm.finish().unwrap();
    assert!(close(rec.moves[1].end, b.end, 1e-9));
}

#[test]
fn cartesian_speeds_follow_spd_opt_and_the_override() {
    let m = puma();
    let p3 = soave_robot::tool_pose(&m, &Q3).unwrap();
    let acc = [
        soave_pdl::sim::LINEAR_ACCELERATION,
        soave_pdl::sim::ANGULAR_ACCELERATION,
    ];
    let [fv, fa, fw, fwa] = soave_pdl::sim::FREE_LIMITS;
    let expected = |v: f64, a: f64, w: f64, wa: f64, path: bool| {
        let mut o = CartesianOptions::new(PoseLimits {
            max_linear_velocity: v,
            max_linear_acceleration: a,
            max_angular_velocity: w,
            max_angular_acceleration: wa,
        });
        if path {
            o.orientation = soave_motion::cartesian::OrientationMode::PathRelative;
        }
        CartesianMove::linear(&m, 0, &Q1, &p3, &o)
            .unwrap()
            .duration()
    };
    let run = |spd: SpdOpt, ovr: f64, acc_ovr: f64, ornt: OrntType| {
        let mut arm = SimArm::new(puma(), &Q1, 0.002).unwrap();
        let mut c = cmd(MoveKind::Linear, pose(p3), false, false);
        c.settings.spd_opt = spd;
        c.settings.speed_override = ovr;
        c.settings.acc_override = acc_ovr;
        c.settings.ornt_type = ornt;
        arm.queue(0.0, &c).unwrap().end
    };
    let (lin, rot) = (0.3, 1.0);
    let cases = [
        (
            run(SpdOpt::Const, 50.0, 100.0, OrntType::RsWorld),
            expected(0.5 * lin, acc[0], 0.5 * rot, acc[1], false),
        ),
        (
            run(SpdOpt::Lin, 50.0, 100.0, OrntType::RsWorld),
            expected(0.5 * lin, acc[0], fw, acc[1], false),
        ),
        (
            run(SpdOpt::Rot, 100.0, 100.0, OrntType::RsWorld),
            expected(fv, acc[0], rot, acc[1], false),
        ),
        (
            run(SpdOpt::Jnt, 100.0, 100.0, OrntType::RsWorld),
            expected(fv, fa, fw, fwa, false),
        ),
        (
            run(SpdOpt::Const, 100.0, 25.0, OrntType::RsWorld),
            expected(lin, 0.25 * acc[0], rot, 0.25 * acc[1], false),
        ),
        (
            run(SpdOpt::Const, 100.0, 100.0, OrntType::RsTraj),
            expected(lin, acc[0], rot, acc[1], true),
        ),
    ];
    for (k, (got, want)) in cases.iter().enumerate() {
        assert!(close(*got, *want, 1e-12), "case {k}: {got} vs {want}");
    }
    // half the override is slower, a quarter of the acceleration slower still
    let full = run(SpdOpt::Const, 100.0, 100.0, OrntType::RsWorld);
    assert!(
        cases[0].0 > full && cases[4].0 > 1.5 * full,
        "{cases:?} {full}"
    );
}

mod fuzz {
    use super::*;
    use proptest::prelude::*;
    use soave_testkit::fuzz::{config, wild};

    /// A value that is usually `sane` and sometimes anything.
    fn maybe(sane: f64) -> impl Strategy<Value = f64> {
        prop_oneof![3 => Just(sane), 1 => wild()]
    }

    prop_compose! {
        fn command()(kind in 0..3usize, dest in 0..7usize, which in 0..3usize,
                     axis in 0..6usize, bump in maybe(0.0), d in maybe(0.02),
                     fly in any::<bool>(), advance in any::<bool>(), fly_cart in any::<bool>(),
                     speed in maybe(100.0), acc in maybe(100.0), per in maybe(100.0),
                     dist in maybe(0.01), lin in maybe(0.3), tol in maybe(1e-3),
                     tout in maybe(5.0), term in 0..5usize, spd in 0..4usize,
                     depth in prop_oneof![Just(3usize), 0..3usize], wait in maybe(0.0))
                     -> (MoveCommand, f64) {
            let mut q = [Q1, Q2, Q3][which];
            q[axis] += bump;
            let m = soave_robot::builtin("puma560").unwrap();
            let p = soave_robot::tool_pose(&m, &[Q1, Q2, Q3][(which + 1) % 3]).unwrap();
            let dest = match dest {
                0 => joints(&q),
                1 => pose(p),
                2 => Destination::Near { target: Target::Joints(q.to_vec()), distance: d },
                3 => Destination::Away { distance: d },
                4 => Destination::Relative { by: [d, bump, 0.01], frame: RelFrame::Tool },
                5 => Destination::About { axis: [bump, 0.0, 1.0], angle: d, frame: RelFrame::User },
                _ => Destination::Circular {
                    via: Target::Joints(q.to_vec()),
                    to: Target::Pose { pose: p, config: String::new() },
                },
            };
            let kind = [MoveKind::Joint, MoveKind::Linear, MoveKind::Circular][kind];
            let mut c = cmd(kind, dest, fly, advance);
            let s = &mut c.settings;
            (s.speed_override, s.acc_override, s.fly_per, s.fly_dist) = (speed, acc, per, dist);
            (s.lin_spd, s.tol_fine, s.tol_tout, s.queue_depth) = (lin, tol, tout, depth);
            s.fly_type = if fly_cart { FlyType::Cart } else { FlyType::Norm };
            s.term_type = [TermType::Fine, TermType::Coarse, TermType::NoSettle,
                           TermType::JntFine, TermType::JntCoarse][term];
            s.spd_opt = [SpdOpt::Const, SpdOpt::Lin, SpdOpt::Rot, SpdOpt::Jnt][spd];
            (c, wait)
        }
    }

    proptest! {
        #![proptest_config(config())]

        /// Whatever the commands, the arm answers or faults, and never panics; what it queued
        /// plans into a record with one span per queued move.
        #[test]
        fn fuzz_sim_never_panics(cmds in prop::collection::vec(command(), 1..5), t in wild()) {
            let mut arm = SimArm::at_home(puma(), 0.002).unwrap();
            let mut now = 0.0;
            let mut queued = 0;
            for (c, wait) in &cmds {
                if let Ok(q) = arm.queue(now, c) {
                    queued += 1;
                    prop_assert!(q.start >= 0.0 && q.end >= q.start && q.resume_at >= now);
                    now = q.resume_at;
                }
                let w = if wait.is_finite() { wait.abs().min(10.0) } else { 0.0 };
                now += w;
                let _ = arm.joints_at(t);
                let _ = arm.joints_at(now);
            }
            let id = Transform::identity();
            let _ = arm.pose_of(&[t; 6], &id, &id, &id);
            let _ = arm.joints_of(&id, "S E W", &[t; 6], &id, &id, &id);
            let _ = arm.idle_at(t);
            if let Ok(rec) = arm.finish() {
                prop_assert_eq!(rec.moves.len(), queued);
            }
        }
    }
}

#[test]
fn fly_cart_between_linear_moves_keeps_the_tool_speed() {
    let m = puma();
    let mut arm = SimArm::new(puma(), &Q1, 0.002).unwrap();
    let rel = |by| Destination::Relative {
        by,
        frame: RelFrame::Base,
    };
    let mut c = cmd(MoveKind::Linear, rel([0.15, 0.0, 0.0]), true, true);
    c.settings.fly_type = FlyType::Cart;
    c.settings.fly_dist = 0.02;
    c.settings.lin_spd = 0.1;
    let a = arm.queue(0.0, &c).unwrap();
    let mut d = cmd(MoveKind::Linear, rel([0.0, 0.15, 0.0]), false, false);
    d.settings.lin_spd = 0.1;
    let b = arm.queue(0.0, &d).unwrap();
    let rec = arm.finish().unwrap();
    let mo = rec.motion.unwrap();
    assert!(close(rec.moves[1].start, b.start, 1e-9) && close(rec.moves[1].end, b.end, 1e-9));
    assert!(close(rec.moves[0].start, a.start, 1e-9));
    // the tool's speed from 1 s after the start to 1 s before the end
    let mut ws = soave_motion::Workspace::new(&m);
    let mut st = soave_motion::JointState::zeros(6);
    let corner =
        soave_robot::tool_pose(&m, &Q1).unwrap().translation.vector + Vector3::new(0.15, 0.0, 0.0);
    let (mut vmin, mut vmax, mut dmin) = (f64::INFINITY, 0.0f64, f64::INFINITY);
    let (t0, t1) = (rec.moves[0].start + 1.0, rec.moves[1].end - 1.0);
    for k in 0..=500 {
        let t = t0 + (t1 - t0) * k as f64 / 500.0;
        let (w, tw) = mo.tcp(t, &mut ws, &mut st).unwrap();
        let v = Vector3::new(tw[0], tw[1], tw[2]).norm();
        (vmin, vmax) = (vmin.min(v), vmax.max(v));
        dmin = dmin.min((w.translation.vector - corner).norm());
    }
    // one speed through the corner (the PUMA's joint limits slow the whole path uniformly
    // below the programmed 0.1 m/s), on the arc tangent to both lines 20 mm from the corner
    assert!(
        vmin > 0.04 && vmax <= 0.1 + 1e-12 && vmax - vmin < 1e-9 * vmax,
        "{vmin} {vmax}"
    );
    assert!(close(dmin, 0.02 * (2f64.sqrt() - 1.0), 1e-6), "{dmin}");
    assert_eq!(mo.blends().len(), 1);
}

/// The PUMA with joint 1's effort limit at its Coulomb friction plus `share` of the rest of
/// what the uniform move from home to `q` needs.
fn weak_puma(q: &[f64], share: f64) -> Arc<Model> {
    let base = puma();
    let mut p = Program::new(&base, &home()).unwrap();
    p.joint_to(q, &MoveOptions::default()).unwrap();
    let peak = p.plan().unwrap().certificate().peak_torque[0];
    let mut weak = (*base).clone();
    let f = weak.joints()[0].friction;
    let coulomb = f.coulomb_positive.max(-f.coulomb_negative);
    weak.joints_mut()[0].limits.effort = coulomb + share * (peak - coulomb);
    Arc::new(weak)
}

#[test]
fn time_optimal_beats_uniform_scaling_where_the_torque_binds() {
    let weak = weak_puma(&Q2, 0.6);
    let mv = cmd(MoveKind::Joint, joints(&Q2), false, false);
    let mut uniform = SimArm::at_home(Arc::clone(&weak), 0.002).unwrap();
    assert_eq!(uniform.time_optimal_use(), None);
    let u = uniform.queue(0.0, &mv).unwrap();
    let mut arm = SimArm::at_home(Arc::clone(&weak), 0.002).unwrap();
    arm.set_time_optimal(true);
    let t = arm.queue(0.0, &mv).unwrap();
    let back = arm
        .queue(
            t.resume_at,
            &cmd(MoveKind::Joint, joints(&home()), false, false),
        )
        .unwrap();
    eprintln!("uniform {:.6} s, TOPP {:.6} s", u.end, t.end);
    assert!(t.end < 0.97 * u.end, "TOPP {} vs uniform {}", t.end, u.end);
    let used = arm.time_optimal_use().unwrap();
    // back home TOPP is faster too (5.374 against 6.419 s when measured, since the viscous
    // bounds follow the controllable sets): both moves run TOPP's timing
    assert_eq!((used.moves, used.moves_optimal), (2, 2), "{used:?}");
    let back_uniform = used.duration_uniform - u.end;
    let back_topp = used.duration_topp - t.end;
    eprintln!("back home: uniform {back_uniform:.6} s, TOPP {back_topp:.6} s");
    assert!(back_topp < 0.9 * back_uniform, "{used:?}");
    assert!(close(back.end - back.start, back_topp, 1e-9), "{used:?}");
    assert!(
        close(used.duration_optimal, used.duration_topp, 1e-9),
        "{used:?}"
    );
    assert!(
        close(used.saved, used.duration_uniform - used.duration_topp, 1e-9),
        "{used:?}"
    );
    assert!(used.saved > (u.end - t.end) + 0.9 * (back_uniform - back_topp));
    let rec = arm.finish().unwrap();
    // the final plan keeps the times given while queueing, and no limit is exceeded
    assert!(
        close(rec.moves[0].end, t.end, 1e-9),
        "{:?} {t:?}",
        rec.moves
    );
    assert!(close(rec.moves[1].start, back.start, 1e-9) && close(rec.moves[1].end, back.end, 1e-9));
    let c = rec.motion.unwrap().certificate().clone();
    assert!(c.holds(soave_pdl::output::LIMIT_TOLERANCE), "{c:?}");
    assert!(c.torque_use[0] > 0.9, "{:?}", c.torque_use);
}

#[test]
fn time_optimal_equals_the_trapezoid_under_box_limits() {
    for speed in [100.0, 10.0] {
        let mut arm = SimArm::at_home(puma(), 0.002).unwrap();
        arm.set_time_optimal(true);
        let mut mv = cmd(MoveKind::Joint, joints(&Q1), false, false);
        mv.settings.speed_override = speed;
        let t = arm.queue(0.0, &mv).unwrap();
        let used = arm.time_optimal_use().unwrap();
        let trap = joint_duration(&home(), &Q1, speed);
        eprintln!(
            "speed {speed} %: trapezoid {trap:.9} s, TOPP {:.9} s",
            used.duration_topp
        );
        assert_eq!(used.moves, 1);
        assert!(close(used.duration_uniform, trap, 1e-12), "{used:?} {trap}");
        assert!(
            ((used.duration_topp - trap) / trap).abs() <= 1e-3,
            "TOPP {} vs trapezoid {trap}",
            used.duration_topp
        );
        assert!(t.end <= trap + 1e-12, "{} {trap}", t.end);
        let c = arm.finish().unwrap().motion.unwrap().certificate().clone();
        assert!(c.holds(soave_pdl::output::LIMIT_TOLERANCE), "{c:?}");
    }
}
