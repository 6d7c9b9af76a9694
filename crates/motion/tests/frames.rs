//! Frames and relative moves inside a program: `uframe * p = base * FK(q) * tool`, the tool
//! and base changeable between moves, targets in the user frame, and the relative moves
//! (translation and rotation in the base, tool or user frame, near, away) as joint or linear
//! moves. Every end pose is checked against an independent forward kinematics of the end
//! joints to 1e-9.

use soave_geom::PoseLimits;
use soave_motion::cartesian::CartesianOptions;
use soave_motion::{End, Frames, JointState, MoveOptions, Path, Program, RelativeTo, Workspace};
use soave_robot::nalgebra::{Rotation3, Translation3, Vector3};
use soave_robot::{Model, Transform};

const Q0: [f64; 6] = [0.0, 0.6, -2.4, 0.0, 0.8, 0.0];

fn options() -> CartesianOptions {
    CartesianOptions::new(PoseLimits {
        max_linear_velocity: 0.3,
        max_linear_acceleration: 1.5,
        max_angular_velocity: 1.0,
        max_angular_acceleration: 4.0,
    })
}

fn linear() -> Path {
    Path::Linear(options(), End::Fine)
}

fn joint() -> Path {
    Path::Joint(MoveOptions::default())
}

fn pose(xyz: [f64; 3], rpy: [f64; 3]) -> Transform {
    Transform::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// A tool 12 cm out along the flange's z, tilted 0.2 rad about its x, 1 cm off to the side.
fn tool_a() -> Transform {
    pose([0.01, 0.0, 0.12], [0.2, 0.0, 0.0])
}

fn tool_b() -> Transform {
    pose([0.0, -0.02, 0.06], [0.0, -0.15, 0.3])
}

fn uframe() -> Transform {
    pose([0.3, -0.2, 0.1], [0.1, -0.05, 0.7])
}

/// The TCP in the user frame from the end joints, by an independent forward kinematics of the
/// arm with `frames` (`uframe^-1 * base * FK(q) * tool`).
fn user_pose(robot: &Model, frames: &Frames, q: &[f64]) -> Transform {
    let mut m = robot.clone();
    m.set_base(frames.base);
    m.set_tool(frames.tool);
    frames.uframe.inverse() * soave_robot::tool_pose(&m, q).unwrap()
}

fn assert_pose(a: &Transform, b: &Transform, tol: f64, what: &str) {
    let dp = (a.translation.vector - b.translation.vector).norm();
    // |Ra - Rb| (the angle from acos loses half the digits near 0)
    let dr = (a.rotation.matrix() - b.rotation.matrix()).norm();
    assert!(
        dp <= tol && dr <= tol,
        "{what}: position off by {dp:e} m, rotation by {dr:e} rad"
    );
}

fn end_joints(p: &Program) -> Vec<f64> {
    let m = p.plan().unwrap();
    let mut ws = Workspace::new(m.model());
    let mut s = JointState::zeros(m.dof());
    m.eval(m.duration(), &mut ws, &mut s).unwrap();
    for (a, b) in s.q.iter().zip(p.current()) {
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
    s.q
}

#[test]
fn targets_are_in_the_user_frame_with_the_tool_in_force() {
    let robot = soave_robot::builtin("puma560").unwrap();
    let mut p = Program::new(&robot, &Q0).unwrap();
    let frames = Frames {
        tool: tool_a(),
        uframe: uframe(),
        ..Frames::of(&robot)
    };
    p.set_frames(&frames).unwrap();
    assert_eq!(*p.frames(), frames);
    let here = p.current_pose().unwrap();
    assert_pose(
        &here,
        &user_pose(&robot, &frames, &Q0),
        1e-12,
        "current pose",
    );
    // 5 cm along the user frame's y and a small turn, by a linear move, then a joint move.
    let mut target = here;
    target.translation.vector += Vector3::new(0.0, 0.05, 0.02);
    target.rotation = Rotation3::from_euler_angles(0.0, 0.0, 0.1) * target.rotation;
    p.linear_to(&target, &options(), End::Fine).unwrap();
    assert_pose(
        &user_pose(&robot, &frames, &end_joints(&p)),
        &target,
        1e-9,
        "linear_to",
    );
    let mut t2 = target;
    t2.translation.vector += Vector3::new(0.03, -0.02, -0.04);
    p.move_to(&t2, &joint()).unwrap();
    assert_pose(
        &user_pose(&robot, &frames, &end_joints(&p)),
        &t2,
        1e-9,
        "move_to joint",
    );
    // the same target with the default frames is another joint vector
    let world_only = user_pose(&robot, &Frames::of(&robot), p.current());
    assert!((world_only.translation.vector - t2.translation.vector).norm() > 0.05);
}

#[test]
fn a_tool_change_mid_program_moves_the_new_tcp_on_a_line() {
    let robot = soave_robot::builtin("puma560").unwrap();
    let mut p = Program::new(&robot, &Q0).unwrap();
    p.set_tool(&tool_a()).unwrap();
    let fa = *p.frames();
    let a0 = p.current_pose().unwrap();
    let mut a1 = a0;
    a1.translation.vector += Vector3::new(0.0, 0.08, 0.0);
    p.linear_to(&a1, &options(), End::Fine).unwrap();
    let q_mid = p.current().to_vec();
    p.set_tool(&tool_b()).unwrap();
    let fb = *p.frames();
    // where the program stands, with the new tool
    let b0 = p.current_pose().unwrap();
    assert_pose(
        &b0,
        &user_pose(&robot, &fb, &q_mid),
        1e-12,
        "pose after the change",
    );
    assert!((b0.translation.vector - a1.translation.vector).norm() > 0.03);
    let mut b1 = b0;
    b1.translation.vector += Vector3::new(0.0, 0.0, 0.06);
    p.linear_to(&b1, &options(), End::Fine).unwrap();
    let q_end = end_joints(&p);
    assert_pose(
        &user_pose(&robot, &fb, &q_end),
        &b1,
        1e-9,
        "second move, tool b",
    );
    // the first move still ends where tool a says
    assert_pose(
        &user_pose(&robot, &fa, &q_mid),
        &a1,
        1e-9,
        "first move, tool a",
    );

    // Motion::tcp reports each move's own tool: both TCPs stay on their lines.
    let m = p.plan().unwrap();
    let mv = m.moves();
    let mut ws = Workspace::new(m.model());
    let mut s = JointState::zeros(6);
    for (k, (from, to)) in [(a0, a1), (b0, b1)].iter().enumerate() {
        let d = to.translation.vector - from.translation.vector;
        let u = d / d.norm();
        let mut worst: f64 = 0.0;
        for i in 0..=200 {
            let t = mv[k].start + (mv[k].end - mv[k].start) * (f64::from(i) / 200.0);
            let t = t.min(mv[k].end - 1e-9).max(mv[k].start + 1e-9);
            let (w, _) = m.tcp(t, &mut ws, &mut s).unwrap();
            let r = w.translation.vector - from.translation.vector;
            worst = worst.max((r - u * r.dot(&u)).norm());
        }
        assert!(worst < 1e-9, "move {k}: TCP off its line by {worst:e} m");
    }
}

#[test]
fn a_base_change_reaches_world_targets_through_the_new_base() {
    let robot = soave_robot::builtin("puma560").unwrap();
    let mut p = Program::new(&robot, &Q0).unwrap();
    let here = p.current_pose().unwrap();
    // The base is said to be 2 cm higher and turned 0.05 rad: the same world target needs
    // other joints.
    let base = pose([0.0, 0.0, 0.02], [0.0, 0.0, 0.05]);
    p.set_base(&base).unwrap();
    let f = *p.frames();
    p.move_to(&here, &joint()).unwrap();
    let q = end_joints(&p);
    assert_pose(
        &user_pose(&robot, &f, &q),
        &here,
        1e-9,
        "through the new base",
    );
    assert!(q.iter().zip(Q0).any(|(a, b)| (a - b).abs() > 1e-3));
}

#[test]
fn relative_translations_in_each_frame() {
    let robot = soave_robot::builtin("puma560").unwrap();
    let base = pose([0.0, 0.0, 0.0], [0.0, 0.0, 0.4]);
    let by = Vector3::new(0.02, -0.03, 0.04);
    for (frame, path) in [
        (RelativeTo::Base, linear()),
        (RelativeTo::Tool, linear()),
        (RelativeTo::User, joint()),
        (RelativeTo::Tool, joint()),
    ] {
        let mut p = Program::new(&robot, &Q0).unwrap();
        p.set_frames(&Frames {
            base,
            tool: tool_a(),
            uframe: uframe(),
        })
        .unwrap();
        let f = *p.frames();
        let here = f.uframe * p.current_pose().unwrap(); // world
        let axes = match frame {
            RelativeTo::Base => base.rotation,
            RelativeTo::Tool => here.rotation,
            RelativeTo::User => uframe().rotation,
        };
        let mut want = here;
        want.translation.vector += axes * by;
        p.translate(&by, frame, &path).unwrap();
        let got = f.uframe * user_pose(&robot, &f, &end_joints(&p));
        assert_pose(
            &got,
            &want,
            1e-9,
            &format!("translate in {frame:?} by {path:?}"),
        );
    }
}

#[test]
fn relative_rotations_about_the_tcp() {
    let robot = soave_robot::builtin("puma560").unwrap();
    let axis = Vector3::new(0.3, -0.2, 1.0);
    let angle = 0.25;
    for (frame, path) in [
        (RelativeTo::Tool, linear()),
        (RelativeTo::Base, joint()),
        (RelativeTo::User, linear()),
    ] {
        let mut p = Program::new(&robot, &Q0).unwrap();
        p.set_tool(&tool_a()).unwrap();
        p.set_uframe(&uframe()).unwrap();
        let f = *p.frames();
        let here = f.uframe * p.current_pose().unwrap();
        let world_axis = match frame {
            RelativeTo::Base => f.base.rotation * axis,
            RelativeTo::Tool => here.rotation * axis,
            RelativeTo::User => f.uframe.rotation * axis,
        };
        let want = Transform::from_parts(
            here.translation,
            Rotation3::new(world_axis.normalize() * angle) * here.rotation,
        );
        p.rotate(&axis, angle, frame, &path).unwrap();
        let got = f.uframe * user_pose(&robot, &f, &end_joints(&p));
        assert_pose(&got, &want, 1e-9, &format!("rotate in {frame:?}"));
        // about the tool's own axis in the tool frame: R' = R Rot(axis, angle)
        if frame == RelativeTo::Tool {
            let local = here.rotation.inverse() * got.rotation;
            let expect = Rotation3::new(axis.normalize() * angle);
            assert!((local.matrix() - expect.matrix()).norm() < 1e-9);
        }
    }
}

#[test]
fn near_and_away_back_off_along_the_approach_axis() {
    let robot = soave_robot::builtin("puma560").unwrap();
    let mut p = Program::new(&robot, &Q0).unwrap();
    p.set_tool(&tool_a()).unwrap();
    p.set_uframe(&uframe()).unwrap();
    let f = *p.frames();
    let mut target = p.current_pose().unwrap();
    target.translation.vector += Vector3::new(0.04, 0.03, -0.02);
    // NEAR target BY 3 cm, as a joint move: 3 cm short along the target's tool z.
    p.near(&target, 0.03, &joint()).unwrap();
    let z = target.rotation * Vector3::z();
    let want = Transform::from_parts(
        Translation3::from(target.translation.vector - 0.03 * z),
        target.rotation,
    );
    let got = user_pose(&robot, &f, &end_joints(&p));
    assert_pose(&got, &want, 1e-9, "near");
    assert!(((got.translation.vector - target.translation.vector).norm() - 0.03).abs() < 1e-9);
    // then onto the target linearly, and AWAY 5 cm linearly
    p.linear_to(&target, &options(), End::Fine).unwrap();
    p.away(0.05, &linear()).unwrap();
    let got = user_pose(&robot, &f, &end_joints(&p));
    let want = Transform::from_parts(
        Translation3::from(target.translation.vector - 0.05 * z),
        target.rotation,
    );
    assert_pose(&got, &want, 1e-9, "away");
}

#[test]
fn relative_moves_blend_and_keep_the_limits() {
    let robot = soave_robot::builtin("puma560").unwrap();
    let mut p = Program::new(&robot, &Q0).unwrap();
    p.set_tool(&tool_a()).unwrap();
    let fly = Path::Linear(options(), End::FlyDistance { distance: 0.005 });
    p.translate(&Vector3::new(0.0, 0.06, 0.0), RelativeTo::Base, &fly)
        .unwrap();
    // The corner: tool a's TCP where the first move ends (the user frame is the world here).
    let corner = p.current_pose().unwrap();
    p.translate(&Vector3::new(0.0, 0.0, 0.05), RelativeTo::Base, &linear())
        .unwrap();
    let m = p.plan().unwrap();
    assert_eq!(m.blends().len(), 1);
    assert!(m.certificate().holds(1e-9));
    let b = m.blends()[0];
    let mut ws = Workspace::new(m.model());
    let mut s = JointState::zeros(6);
    let mut worst: f64 = 0.0;
    let mut t = b.start;
    while t <= b.end {
        let (w, _) = m.tcp(t, &mut ws, &mut s).unwrap();
        worst = worst.max((w.translation.vector - corner.translation.vector).norm());
        t += 1e-4;
    }
    assert!(worst <= 0.005 * (1.0 + 1e-6), "{worst}");
    assert!(worst > 0.001, "{worst}");
}

#[test]
fn bad_frames_and_relative_requests_are_errors_that_name_them() {
    let robot = soave_robot::builtin("puma560").unwrap();
    let mut p = Program::new(&robot, &Q0).unwrap();
    let mut bad = tool_a();
    bad.translation.vector.y = f64::NAN;
    let e = p.set_tool(&bad).unwrap_err().to_string();
    assert!(e.contains("invalid tool"), "{e}");
    let e = p.set_uframe(&Transform::from_parts(
        Translation3::new(0.0, 0.0, 0.0),
        Rotation3::from_matrix_unchecked(soave_robot::nalgebra::Matrix3::new(
            1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.1,
        )),
    ));
    assert!(e.unwrap_err().to_string().contains("invalid uframe"));
    assert_eq!(
        *p.frames(),
        Frames::of(&robot),
        "a refused change changes nothing"
    );
    p.joint_to(&[0.1, 0.6, -2.4, 0.0, 0.8, 0.0], &MoveOptions::default())
        .unwrap();
    let e = p
        .translate(
            &Vector3::new(f64::NAN, 0.0, 0.0),
            RelativeTo::Tool,
            &linear(),
        )
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("move 1:") && e.contains("by[0]"), "{e}");
    let e = p
        .rotate(&Vector3::zeros(), 0.1, RelativeTo::Base, &joint())
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("move 1:") && e.contains("axis"), "{e}");
    let e = p.away(f64::INFINITY, &joint()).unwrap_err().to_string();
    assert!(e.starts_with("move 1:") && e.contains("distance"), "{e}");
    let e = p
        .translate(&Vector3::new(5.0, 0.0, 0.0), RelativeTo::Base, &joint())
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("move 1:") && e.contains("unreachable"), "{e}");
    assert_eq!(p.len(), 1);
}
