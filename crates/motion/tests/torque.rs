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

/// Joint 0 of the arm on a cycloid of `h` [rad] in `duration` [s]: a segment the certificate
/// knows only through the trait, so its torque is sampled (and refined), not bounded.
#[derive(Debug)]
struct Cycloid {
    q0: Vec<f64>,
    h: f64,
    duration: f64,
}

impl soave_motion::Segment for Cycloid {
    fn dof(&self) -> usize {
        self.q0.len()
    }
    fn duration(&self) -> f64 {
        self.duration
    }
    fn kind(&self) -> &'static str {
        "cycloid"
    }
    fn eval(
        &self,
        t: f64,
        _ws: &mut soave_motion::Workspace,
        out: &mut soave_motion::JointState,
    ) -> soave_motion::Result<()> {
        let d = self.duration;
        let x = t.clamp(0.0, d) / d;
        let w = std::f64::consts::TAU;
        out.q.copy_from_slice(&self.q0);
        out.qd.fill(0.0);
        out.qdd.fill(0.0);
        out.jerk.fill(0.0);
        out.q[0] += self.h * (x - (w * x).sin() / w);
        out.qd[0] = self.h / d * (1.0 - (w * x).cos());
        out.qdd[0] = self.h * w / (d * d) * (w * x).sin();
        out.jerk[0] = self.h * w * w / (d * d * d) * (w * x).cos();
        out.has_jerk = true;
        Ok(())
    }
    fn breaks(&self) -> Vec<f64> {
        vec![0.0, self.duration]
    }
}

#[test]
fn the_sampled_torque_of_a_segment_is_refined_between_grid_points() {
    // UR5e joint 0 (no friction) alone on a cycloid of 0.4 rad in 1 s: its torque is M00 qdd,
    // whose size peaks at a quarter and three quarters of the move. The control period is a
    // third of the move, so the grid points (thirds) miss both peaks; the golden-section
    // refinement of each joint's largest grid torque finds them.
    let m = soave_robot::builtin("ur5e").unwrap();
    let q0 = [0.0, -1.3, 1.6, -1.5, -1.5, 0.0];
    let d = 1.0;
    let mut p = Program::new(&m, &q0).unwrap();
    p.set_period(d / 3.0).unwrap();
    p.push(
        Box::new(Cycloid {
            q0: q0.to_vec(),
            h: 0.4,
            duration: d,
        }),
        End::Fine,
    )
    .unwrap();
    let motion = p.plan().unwrap();
    assert!(motion.slowed().is_empty());
    let c = motion.certificate();
    assert_eq!(c.torque_boxes, 0);
    assert_eq!(c.torque_refinements, 6, "{c:?}");
    let s = motion.sample(1e-4).unwrap();
    let tau = soave_robot::torques_along(&m, &s.q, &s.qd, &s.qdd, soave_robot::Terms::ALL).unwrap();
    let dense = (0..s.time.len())
        .map(|k| tau[k * 6].abs())
        .fold(0.0, f64::max);
    let grid = soave_motion::Motion::sample(&motion, d / 3.0).unwrap();
    let tg = soave_robot::torques_along(&m, &grid.q, &grid.qd, &grid.qdd, soave_robot::Terms::ALL)
        .unwrap();
    let on_grid = (0..grid.time.len())
        .map(|k| tg[k * 6].abs())
        .fold(0.0, f64::max);
    eprintln!(
        "joint 0: certificate {:.9} N·m, 0.1 ms samples {dense:.9}, the 4 grid points {on_grid:.9}; \
         {} torque points, {} refinements",
        c.peak_torque[0], c.torque_points, c.torque_refinements
    );
    assert!(on_grid < 0.95 * dense, "{on_grid} vs {dense}");
    assert!(
        (c.peak_torque[0] - dense).abs() <= 1e-6 * dense,
        "{} vs {dense}",
        c.peak_torque[0]
    );
    assert!(c.torque_reached[0] == c.peak_torque[0]);
    // 4 grid points, the inner sides of the move's two ends and of the piece's start, 6
    // refinements of 2 + 24 points
    assert_eq!(c.torque_points, 4 + 3 + 6 * 26, "{c:?}");
}
