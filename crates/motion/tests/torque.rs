//! Torque enforcement: a move whose torque is over an effort limit is slowed by dynamic scaling
//! (inertia and Coriolis / k², viscous friction / k, gravity and Coulomb friction unchanged) by
//! the smallest k that holds, reported with its reason; where gravity alone is over the limit,
//! an error names the move, the joint and the torque.

use soave_motion::{End, MoveOptions, Program};
use soave_robot::Model;

const Q0: [f64; 6] = [0.0, 0.8, -0.8, 0.0, 0.5, 0.0];
const Q1: [f64; 6] = [1.4, 0.5, -0.4, 0.6, 0.9, 0.8];

fn with_effort(m: &Model, joint: usize, effort: f64) -> Model {
    let mut m = m.clone();
    m.joints_mut()[joint].limits.effort = effort;
    m
}

fn dense_torque_use(m: &Model, motion: &soave_motion::Motion, joint: usize) -> f64 {
    let s = motion.sample(2e-4).unwrap();
    let tau = soave_robot::torques_along(m, &s.q, &s.qd, &s.qdd, soave_robot::Terms::ALL).unwrap();
    let n = m.dof();
    (0..s.time.len())
        .map(|k| tau[k * n + joint].abs())
        .fold(0.0, f64::max)
        / m.joints()[joint].limits.effort
}

#[test]
fn a_move_over_an_effort_limit_is_slowed_by_the_smallest_k() {
    let puma = soave_robot::builtin("puma560").unwrap();
    let plan = |m: &Model| {
        let mut p = Program::new(m, &Q0).unwrap();
        p.joint_to(&Q1, &MoveOptions::default()).unwrap();
        p.plan().unwrap()
    };
    let free = plan(&puma);
    assert!(free.slowed().is_empty());
    let peak0 = free.certificate().torque_reached[0];
    // Joint 0 (vertical axis: no gravity) gets its Coulomb friction (which does not scale)
    // plus 60 % of the rest of the torque it needs.
    let fc = puma.joints()[0].friction.coulomb_positive;
    assert!(peak0 > fc + 1.0, "{peak0} {fc}");
    let m = with_effort(&puma, 0, fc + 0.6 * (peak0 - fc));
    let motion = plan(&m);
    let c = motion.certificate();
    assert!(c.holds(1e-12), "{c:?}");
    assert!(c.torque_use[0] <= 1.0);
    let s = motion.slowed();
    assert_eq!(s.len(), 1);
    assert_eq!(s[0].index, 0);
    assert_eq!(s[0].torque_joint, Some(0));
    assert!(
        s[0].reason().contains("torque, joint 0"),
        "{}",
        s[0].reason()
    );
    assert!((s[0].factor - s[0].for_torque).abs() < 1e-12);
    assert!((motion.duration() - free.duration() * s[0].factor).abs() < 1e-9);
    // The smallest k: the slowed move uses its limit (to the 0.1 % margin and the grid), on
    // samples 0.2 ms apart; between 1/0.6 (all of the rest viscous) and sqrt(1/0.6) (all of it
    // inertial).
    let u = dense_torque_use(&m, &motion, 0);
    assert!(u <= 1.0 && u > 0.995, "use {u}");
    assert!(
        s[0].for_torque > (1.0f64 / 0.6).sqrt() - 0.01 && s[0].for_torque < 1.0 / 0.6,
        "{}",
        s[0].for_torque
    );
}

#[test]
fn only_the_moves_over_a_limit_are_slowed() {
    let puma = soave_robot::builtin("puma560").unwrap();
    let q2 = [1.3, 0.55, -0.45, 0.6, 0.85, 0.8]; // a small move: little torque
    let plan = |m: &Model| {
        let mut p = Program::new(m, &Q0).unwrap();
        let fly = MoveOptions {
            end: End::Fly { percent: 50.0 },
            ..MoveOptions::default()
        };
        p.joint_to(&q2, &MoveOptions { speed: 20.0, ..fly })
            .unwrap();
        p.joint_to(&Q0, &fly).unwrap();
        p.joint_to(&Q1, &MoveOptions::default()).unwrap();
        p.plan().unwrap()
    };
    let free = plan(&puma);
    let peak0 = free.certificate().torque_reached[0];
    let fc = puma.joints()[0].friction.coulomb_positive;
    let m = with_effort(&puma, 0, fc + 0.7 * (peak0 - fc));
    let motion = plan(&m);
    assert!(motion.certificate().holds(1e-12));
    let slowed: Vec<usize> = motion
        .slowed()
        .iter()
        .filter(|s| s.for_torque > 1.0)
        .map(|s| s.index)
        .collect();
    assert!(slowed.contains(&2), "{:?}", motion.slowed());
    assert!(!slowed.contains(&0), "{:?}", motion.slowed());
    assert!(dense_torque_use(&m, &motion, 0) <= 1.0);
}

#[test]
fn gravity_alone_over_the_limit_is_an_error_naming_move_joint_and_torque() {
    let puma = soave_robot::builtin("puma560").unwrap();
    let g1 = soave_robot::gravity_torques(&puma, &mut puma.data(), &Q1).unwrap()[1];
    let g0 = soave_robot::gravity_torques(&puma, &mut puma.data(), &Q0).unwrap()[1];
    assert!(g1.abs() > 1.0 && g0.abs() < g1.abs() - 3.0, "{g0} {g1}");
    // Joint 1 holds the start but not the target against gravity.
    let m = with_effort(&puma, 1, 0.5 * (g0.abs() + g1.abs()));
    let mut p = Program::new(&m, &Q0).unwrap();
    p.dwell(0.2).unwrap();
    p.joint_to(&Q1, &MoveOptions::default()).unwrap();
    let e = p.plan().unwrap_err().to_string();
    assert!(e.starts_with("move 1: joint 1 needs"), "{e}");
    assert!(
        e.contains("against gravity") && e.contains("no slowing holds it"),
        "{e}"
    );
    let needs: f64 = e
        .split("needs ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|x| x.parse().ok())
        .unwrap();
    assert!(
        needs.abs() > m.joints()[1].limits.effort && needs.abs() <= g1.abs() + 50.0,
        "{e}"
    );
}
