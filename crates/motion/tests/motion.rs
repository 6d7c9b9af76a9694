//! Integration tests of soave-motion: joint moves, sequences with stops and blends, the
//! certificate against dense sampling, and every error with its move index. Seeded random
//! sweeps (size from SOAVE_SWEEP, default 2000, divided per test).

#![allow(clippy::needless_range_loop)]

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use soave_motion::{
    End, Error, JointState, Motion, MoveOptions, ProfileKind, Program, Segment, Workspace,
};
use soave_robot::Model;

fn sweep(div: usize) -> usize {
    (soave_testkit::sweep() / div).max(1)
}

/// The UR5e with acceleration limits that differ from joint to joint (the built-in model has
/// 180 deg/s^2 on every joint), so that no single joint governs every phase.
fn arm() -> Model {
    let mut m = soave_robot::builtin("ur5e").unwrap();
    for (j, joint) in m.joints_mut().iter_mut().enumerate() {
        joint.limits.acceleration = [6.0, 5.0, 7.0, 10.0, 10.0, 12.0][j];
    }
    m
}

fn random_q(rng: &mut ChaCha8Rng, m: &Model) -> Vec<f64> {
    m.joints()
        .iter()
        .map(|j| {
            let (lo, hi) = (j.limits.lower.max(-3.0), j.limits.upper.min(3.0));
            rng.random_range(lo..hi)
        })
        .collect()
}

fn fly(percent: f64) -> MoveOptions {
    MoveOptions {
        end: End::Fly { percent },
        ..MoveOptions::default()
    }
}

/// Max |qd|, |qdd| per joint and the largest jump of qd between neighbouring samples, on a grid
/// of `step`.
fn dense(m: &Motion, step: f64) -> (Vec<f64>, Vec<f64>, f64) {
    let n = m.dof();
    let mut ws = Workspace::new(m.model());
    let mut s = JointState::zeros(n);
    let (mut v, mut a) = (vec![0.0; n], vec![0.0; n]);
    let mut prev: Option<Vec<f64>> = None;
    let mut jump: f64 = 0.0;
    let count = (m.duration() / step).ceil() as usize;
    for k in 0..=count {
        let t = (k as f64 * step).min(m.duration());
        m.eval(t, &mut ws, &mut s).unwrap();
        for j in 0..n {
            v[j] = f64::max(v[j], s.qd[j].abs());
            a[j] = f64::max(a[j], s.qdd[j].abs());
        }
        if let Some(p) = &prev {
            for j in 0..n {
                jump = jump.max((s.qd[j] - p[j]).abs());
            }
        }
        prev = Some(s.qd.clone());
    }
    (v, a, jump)
}

#[test]
fn joint_move_all_joints_arrive_together_within_overridden_limits() {
    let m = arm();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for case in 0..sweep(20) {
        let q0 = random_q(&mut rng, &m);
        let q1 = random_q(&mut rng, &m);
        let opts = MoveOptions {
            speed: rng.random_range(1.0..=100.0),
            acceleration: rng.random_range(1.0..=100.0),
            deceleration: rng.random_range(1.0..=100.0),
            law: if case % 2 == 0 {
                ProfileKind::Trapezoid
            } else {
                ProfileKind::DoubleS {
                    jerk_time: rng.random_range(0.01..0.5),
                }
            },
            end: End::Fine,
        };
        let mut p = Program::new(&m, &q0).unwrap();
        p.joint_to(&q1, &opts).unwrap();
        let motion = p.plan().unwrap();
        let t = motion.duration();
        let mut ws = Workspace::new(&m);
        let mut s = JointState::zeros(6);
        // Every joint is still short of its target just before the end and on it at the end.
        motion.eval(t, &mut ws, &mut s).unwrap();
        assert_eq!(s.q, q1);
        motion.eval(0.999 * t, &mut ws, &mut s).unwrap();
        for j in 0..6 {
            let h = q1[j] - q0[j];
            if h.abs() > 1e-6 {
                assert!((s.q[j] - q0[j]) / h < 1.0, "joint {j} arrived early");
                assert!((s.q[j] - q0[j]) / h > 0.9, "joint {j} lags");
            }
        }
        let c = motion.certificate();
        for (j, joint) in m.joints().iter().enumerate() {
            let vl = joint.limits.velocity * opts.speed / 100.0;
            let al = joint.limits.acceleration * opts.acceleration.max(opts.deceleration) / 100.0;
            assert!(
                c.peak_velocity[j] <= vl * (1.0 + 1e-9),
                "case {case} joint {j}"
            );
            assert!(
                c.peak_acceleration[j] <= al * (1.0 + 1e-9),
                "case {case} joint {j}"
            );
        }
        // At least one joint uses its velocity or one of its acceleration limits fully
        // (minimum time).
        let full = m.joints().iter().enumerate().any(|(j, joint)| {
            let vl = joint.limits.velocity * opts.speed / 100.0;
            let al = joint.limits.acceleration * opts.acceleration.min(opts.deceleration) / 100.0;
            c.peak_velocity[j] >= vl * (1.0 - 1e-9) || c.peak_acceleration[j] >= al * (1.0 - 1e-9)
        });
        assert!(full, "case {case}: no limit reached, not minimum time");
        let (v, a, _) = dense(&motion, 1e-3);
        for j in 0..6 {
            assert!(v[j] <= c.peak_velocity[j] * (1.0 + 1e-9) + 1e-12);
            assert!(a[j] <= c.peak_acceleration[j] * (1.0 + 1e-9) + 1e-12);
            // and tight: the samples come within 2 % of the certified peaks
            assert!(v[j] >= 0.98 * c.peak_velocity[j], "case {case} joint {j}");
            assert!(
                a[j] >= 0.98 * c.peak_acceleration[j],
                "case {case} joint {j}"
            );
        }
    }
}

#[test]
fn one_joint_move_takes_the_lecture_time() {
    // A trapezoid with a cruise: T = h / v + v / a (lecture Part I); a triangle: T = 2 sqrt(h / a).
    let m = arm();
    let q0 = [0.0; 6];
    let vl = m.joints()[0].limits.velocity;
    let al = m.joints()[0].limits.acceleration;
    for h in [2.5, 0.3] {
        let mut p = Program::new(&m, &q0).unwrap();
        p.joint_to(&[h, 0.0, 0.0, 0.0, 0.0, 0.0], &MoveOptions::default())
            .unwrap();
        let t = p.plan().unwrap().duration();
        let want = if h >= vl * vl / al {
            h / vl + vl / al
        } else {
            2.0 * (h / al).sqrt()
        };
        assert!((t - want).abs() < 1e-12, "h {h}: {t} vs {want}");
        // and the same as soave-traj's minimum-time trapezoid
        let tr = soave_traj::Trapezoid::min_time(0.0, h, vl, al).unwrap();
        assert!((t - soave_traj::Trajectory::duration(&tr.into_plan())).abs() < 1e-12);
    }
    // Double S against soave-traj's minimum-time double S with jerk = a / jerk_time.
    let jt = 0.1;
    let mut p = Program::new(&m, &q0).unwrap();
    let opts = MoveOptions {
        law: ProfileKind::DoubleS { jerk_time: jt },
        ..MoveOptions::default()
    };
    p.joint_to(&[1.7, 0.0, 0.0, 0.0, 0.0, 0.0], &opts).unwrap();
    let t = p.plan().unwrap().duration();
    let ds = soave_traj::TimingLaw::min_duration(
        &soave_traj::laws::DoubleSLaw,
        1.7,
        vl,
        al,
        Some(al / jt),
    )
    .unwrap();
    assert!((t - ds.duration).abs() < 1e-9, "{t} vs {}", ds.duration);
}

#[test]
fn fine_sequence_stops_at_every_target() {
    let m = arm();
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    let q0 = random_q(&mut rng, &m);
    let mut p = Program::new(&m, &q0).unwrap();
    let targets: Vec<Vec<f64>> = (0..5).map(|_| random_q(&mut rng, &m)).collect();
    for q in &targets {
        p.joint_to(q, &MoveOptions::default()).unwrap();
    }
    p.dwell(0.25).unwrap();
    let motion = p.plan().unwrap();
    let moves = motion.moves();
    assert_eq!(moves.len(), 6);
    assert!(motion.blends().is_empty());
    let mut ws = Workspace::new(&m);
    let mut s = JointState::zeros(6);
    for (i, q) in targets.iter().enumerate() {
        assert_eq!(moves[i + 1].start, moves[i].end);
        motion.eval(moves[i].end, &mut ws, &mut s).unwrap();
        for j in 0..6 {
            assert!((s.q[j] - q[j]).abs() < 1e-12);
            assert!(s.qd[j].abs() < 1e-12);
        }
    }
    assert_eq!(moves[5].kind, "dwell");
    assert!((moves[5].end - moves[5].start - 0.25).abs() < 1e-15);
    assert!((motion.duration() - moves[5].end).abs() < 1e-12);
}

#[test]
fn blends_are_continuous_within_limits_and_shorter_than_stops() {
    let m = arm();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut slowed_seen = 0;
    let mut blends_made = 0;
    let cases = sweep(100);
    for case in 0..cases {
        let q0 = random_q(&mut rng, &m);
        let targets: Vec<Vec<f64>> = (0..6).map(|_| random_q(&mut rng, &m)).collect();
        let law = if case % 2 == 0 {
            ProfileKind::Trapezoid
        } else {
            ProfileKind::DoubleS { jerk_time: 0.08 }
        };
        let percent = rng.random_range(10.0..=100.0);
        let plan = |end: End| {
            let mut p = Program::new(&m, &q0).unwrap();
            for q in &targets {
                let o = MoveOptions {
                    law,
                    end,
                    speed: 80.0,
                    ..MoveOptions::default()
                };
                p.joint_to(q, &o).unwrap();
            }
            p.plan().unwrap()
        };
        let stops = plan(End::Fine);
        let blended = plan(End::Fly { percent });
        let made = blended.blends().len();
        blends_made += made;
        assert!(made <= 5, "case {case}");
        assert!(
            if made > 0 {
                blended.duration() < stops.duration()
            } else {
                blended.duration() == stops.duration()
            },
            "case {case}: {} !< {}",
            blended.duration(),
            stops.duration()
        );
        slowed_seen += blended.slowed().len();
        let c = blended.certificate();
        assert!(c.holds(1e-9), "case {case}: {c:?}");
        let (v, a, jump) = dense(&blended, 2.5e-4);
        for (j, joint) in m.joints().iter().enumerate() {
            assert!(v[j] <= joint.limits.velocity * (1.0 + 1e-9));
            assert!(a[j] <= joint.limits.acceleration * (1.0 + 1e-9));
            assert!(v[j] <= c.peak_velocity[j] * (1.0 + 1e-9) + 1e-12);
            assert!(a[j] <= c.peak_acceleration[j] * (1.0 + 1e-9) + 1e-12);
            assert!(v[j] >= 0.99 * c.peak_velocity[j], "case {case} joint {j}");
            assert!(
                a[j] >= 0.99 * c.peak_acceleration[j],
                "case {case} joint {j}"
            );
        }
        // Velocity continuous: no step larger than the acceleration limit allows in one step.
        assert!(
            jump <= 12.0 * 2.5e-4 * (1.0 + 1e-6),
            "case {case}: jump {jump}"
        );
        // At each blend's ends the state is continuous.
        let mut ws = Workspace::new(&m);
        let (mut l, mut r) = (JointState::zeros(6), JointState::zeros(6));
        for b in blended.blends() {
            for t in [b.start, b.end] {
                blended.eval(t - 1e-9, &mut ws, &mut l).unwrap();
                blended.eval(t + 1e-9, &mut ws, &mut r).unwrap();
                for j in 0..6 {
                    assert!((l.q[j] - r.q[j]).abs() < 1e-7);
                    assert!((l.qd[j] - r.qd[j]).abs() < 1e-6);
                }
            }
        }
    }
    assert!(slowed_seen > 0, "no random case needed a blend slowed");
    // Most blends are worth making.
    assert!(
        blends_made * 2 > cases * 5,
        "{blends_made} blends in {cases} cases"
    );
}

#[test]
fn reversal_blend_that_would_double_the_acceleration_is_slowed() {
    // Joint 0 goes out and straight back: in the overlap the deceleration of the first move and
    // the acceleration of the second have the same sign and add up to twice the limit.
    let m = arm();
    let al = m.joints()[0].limits.acceleration;
    let mut p = Program::new(&m, &[0.0; 6]).unwrap();
    p.joint_to(&[1.0, 0.0, 0.0, 0.0, 0.0, 0.0], &fly(100.0))
        .unwrap();
    p.joint_to(&[0.0; 6], &MoveOptions::default()).unwrap();
    let motion = p.plan().unwrap();
    assert_eq!(motion.blends().len(), 1);
    assert!(motion.unmade_blends().is_empty());
    let s = motion.slowed();
    assert_eq!(s.len(), 2);
    assert_eq!((s[0].index, s[1].index), (0, 1));
    // The two ramps of joint 0 in the overlap are replanned at half the acceleration (twice
    // the limit before): 1 rad at amax 5 is a triangle of 2 sqrt(1/5) s; with the second half at
    // amax / 2 it takes sqrt(1/5) (1 + sqrt 2)... as long as the cruise is not reached.
    let vl = m.joints()[0].limits.velocity;
    let v = (2.0 / (1.0 / al + 2.0 / al)).sqrt();
    assert!(v < vl);
    let want = (v / al + 2.0 * v / al) / (2.0 * (1.0 / al).sqrt());
    assert!((s[0].factor - want).abs() < 1e-6, "{:?} vs {want}", s[0]);
    assert!((s[0].for_blends - s[0].factor).abs() < 1e-12 && s[0].for_limits == 1.0);
    let (_, a, _) = dense(&motion, 1e-4);
    assert!(a[0] <= al * (1.0 + 1e-9), "{} > {al}", a[0]);
    assert!((motion.certificate().peak_acceleration[0] - al).abs() < 1e-6 * al);
}

#[test]
fn a_blend_whose_velocities_would_add_over_the_limit_is_shortened() {
    // Joint 0 cruises at its limit vl and decelerates at half its acceleration limit (ramp
    // T = 2 vl / al) while the next segment, a cycloid in the same direction whose speed peaks
    // at vl, accelerates over its first half, also T long. Overlapped in full the speeds add
    // to vl (1 - x) + vl/2 (1 - cos pi x), x = t / T: up to 1.105 vl. The planner shortens the
    // overlap until the sum holds the limit.
    let m = arm();
    let vl = m.joints()[0].limits.velocity;
    let al = m.joints()[0].limits.acceleration;
    let ramp = vl / (0.5 * al);
    let naive = (0..=1000)
        .map(|k| {
            let x = f64::from(k) / 1000.0;
            1.0 - x + 0.5 * (1.0 - (std::f64::consts::PI * x).cos())
        })
        .fold(0.0_f64, f64::max);
    assert!(naive > 1.1, "{naive}");
    let q0 = [-3.0, -1.5, 1.5, -1.5, -1.5, 0.0];
    let q1 = [0.0, -1.5, 1.5, -1.5, -1.5, 0.0];
    let plan = |end: End| {
        let mut p = Program::new(&m, &q0).unwrap();
        let o = MoveOptions {
            deceleration: 50.0,
            end,
            ..MoveOptions::default()
        };
        p.joint_to(&q1, &o).unwrap();
        // peak speed 2 h / D = vl with D = 2 ramp; peak acceleration pi vl / D = 0.785 al
        p.push(
            Box::new(TooFast {
                q0: q1.to_vec(),
                h: vl * ramp,
                duration: 2.0 * ramp,
            }),
            End::Fine,
        )
        .unwrap();
        p.plan().unwrap()
    };
    let stops = plan(End::Fine);
    let blended = plan(End::Fly { percent: 100.0 });
    assert!(stops.slowed().is_empty() && blended.slowed().is_empty());
    let b = blended.blends();
    assert_eq!(b.len(), 1);
    let overlap = b[0].end - b[0].start;
    assert!(
        overlap > 0.1 * ramp && overlap < 0.99 * ramp,
        "overlap {overlap} of the {ramp} s wanted"
    );
    assert!(blended.duration() < stops.duration());
    let (v, a, jump) = dense(&blended, 1e-4);
    eprintln!(
        "overlap {overlap:.6} s of {ramp:.6}; peak speed {:.9} (limit {vl}), unshortened {:.4} vl; \
         {:.4} s against {:.4} s with a stop",
        v[0],
        naive,
        blended.duration(),
        stops.duration()
    );
    assert!(v[0] <= vl * (1.0 + 1e-9), "{} > {vl}", v[0]);
    // shortened just enough: the sum comes close to the limit
    assert!(v[0] > 0.995 * vl, "{}", v[0]);
    assert!(a[0] <= al * (1.0 + 1e-9));
    assert!(jump <= al * 1e-4 * (1.0 + 1e-6), "jump {jump}");
    let c = blended.certificate();
    assert!(c.holds(1e-9), "{c:?}");
    assert!(c.peak_velocity[0] >= v[0] * (1.0 - 1e-9));
}

#[test]
fn pose_targets_through_configuration_and_nearest() {
    let m = arm();
    let q0 = [0.1, -1.2, 1.3, -0.4, 1.2, 0.2];
    let target_q = [0.6, -1.0, 1.1, -0.2, 1.0, 0.5];
    let pose = soave_robot::tool_pose(&m, &target_q).unwrap();
    let config = soave_robot::configuration_of(&m, &target_q).unwrap();
    let mut p = Program::new(&m, &q0).unwrap();
    p.joint_to_pose(&pose, Some(&config), &MoveOptions::default())
        .unwrap();
    p.joint_to_pose(&pose, None, &MoveOptions::default())
        .unwrap();
    for j in 0..6 {
        assert!((p.current()[j] - target_q[j]).abs() < 1e-9);
    }
    let motion = p.plan().unwrap();
    let mut ws = Workspace::new(&m);
    let mut s = JointState::zeros(6);
    let (at_end, twist) = motion.tcp(motion.duration(), &mut ws, &mut s).unwrap();
    assert!((at_end.translation.vector - pose.translation.vector).norm() < 1e-9);
    assert!(twist.iter().all(|x| x.abs() < 1e-12));
}

#[test]
fn fly_distance_keeps_the_tool_near_the_corner() {
    let m = arm();
    let q0 = [0.0, -1.5, 1.5, -1.5, -1.5, 0.0];
    let q1 = [0.8, -1.2, 1.2, -1.5, -1.5, 0.0];
    let q2 = [0.8, -0.9, 0.9, -1.2, -1.5, 0.3];
    let corner = soave_robot::tool_pose(&m, &q1).unwrap().translation.vector;
    for d in [0.01, 0.05] {
        let mut p = Program::new(&m, &q0).unwrap();
        let o = MoveOptions {
            end: End::FlyDistance { distance: d },
            ..MoveOptions::default()
        };
        p.joint_to(&q1, &o).unwrap();
        p.joint_to(&q2, &MoveOptions::default()).unwrap();
        let motion = p.plan().unwrap();
        let b = motion.blends();
        assert_eq!(b.len(), 1);
        let mut ws = Workspace::new(&m);
        let mut s = JointState::zeros(6);
        let mut worst: f64 = 0.0;
        let mut t = b[0].start;
        while t <= b[0].end {
            let (pose, _) = motion.tcp(t, &mut ws, &mut s).unwrap();
            worst = worst.max((pose.translation.vector - corner).norm());
            t += 1e-4;
        }
        assert!(worst <= d * (1.0 + 1e-6), "d {d}: {worst}");
        // and the blend does use most of the zone
        assert!(worst > 0.5 * d, "d {d}: {worst}");
    }
}

fn move_index(e: &Error) -> Option<usize> {
    match e {
        Error::Move { index, .. } => Some(*index),
        _ => None,
    }
}

#[test]
fn errors_name_the_move() {
    let m = arm();
    let q0 = [0.0, -1.5, 1.5, -1.5, -1.5, 0.0];
    let mut p = Program::new(&m, &q0).unwrap();
    p.joint_to(&[0.1, -1.5, 1.5, -1.5, -1.5, 0.0], &MoveOptions::default())
        .unwrap();
    // 1: override out of range
    let e = p
        .joint_to(
            &q0,
            &MoveOptions {
                speed: 150.0,
                ..MoveOptions::default()
            },
        )
        .unwrap_err();
    assert_eq!(move_index(&e), Some(1));
    assert!(e.to_string().contains("speed override"), "{e}");
    // 1: target outside the joint limits
    let e = p
        .joint_to(&[9.0, 0.0, 0.0, 0.0, 0.0, 0.0], &MoveOptions::default())
        .unwrap_err();
    assert_eq!(move_index(&e), Some(1));
    // 1: wrong length, NaN
    let e = p.joint_to(&[0.0; 5], &MoveOptions::default()).unwrap_err();
    assert_eq!(move_index(&e), Some(1));
    let e = p
        .joint_to(
            &[f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0],
            &MoveOptions::default(),
        )
        .unwrap_err();
    assert_eq!(move_index(&e), Some(1));
    // 1: unreachable pose
    let far = soave_robot::pose_from_xyz_rpy([5.0, 0.0, 0.0], [0.0; 3]).unwrap();
    let e = p
        .joint_to_pose(&far, None, &MoveOptions::default())
        .unwrap_err();
    assert_eq!(move_index(&e), Some(1));
    assert!(e.to_string().contains("unreachable"), "{e}");
    // 1: fly parameters
    for end in [
        End::Fly { percent: 120.0 },
        End::FlyDistance { distance: -1.0 },
    ] {
        let e = p
            .joint_to(
                &q0,
                &MoveOptions {
                    end,
                    ..MoveOptions::default()
                },
            )
            .unwrap_err();
        assert_eq!(move_index(&e), Some(1), "{e}");
    }
    // 1: bad jerk time
    let e = p
        .joint_to(
            &q0,
            &MoveOptions {
                law: ProfileKind::DoubleS { jerk_time: 0.0 },
                ..MoveOptions::default()
            },
        )
        .unwrap_err();
    assert_eq!(move_index(&e), Some(1));
    // 1: a dwell of negative time
    assert_eq!(move_index(&p.dwell(-1.0).unwrap_err()), Some(1));
    // 1: a segment that starts elsewhere
    let other = soave_motion::Dwell::new(&[0.5; 6], 1.0).unwrap();
    let e = p.push(Box::new(other), End::Fine).unwrap_err();
    assert_eq!(move_index(&e), Some(1));
    // the failed moves left nothing behind
    assert_eq!(p.len(), 1);
    // 1: an arm without a velocity limit
    let mut bare = arm();
    bare.joints_mut()[2].limits.velocity = f64::INFINITY;
    let mut p2 = Program::new(&bare, &q0).unwrap();
    p2.dwell(0.1).unwrap();
    let e = p2.joint_to(&q0, &MoveOptions::default()).unwrap_err();
    assert_eq!(move_index(&e), Some(1));
    assert!(e.to_string().contains("joints[2]"), "{e}");
    // no move, bad start
    let empty = Program::new(&m, &q0).unwrap();
    assert!(matches!(empty.plan(), Err(Error::InvalidInput { .. })));
    assert!(Program::new(&m, &[0.0; 3]).is_err());
    assert!(Program::new(&m, &[9.0, 0.0, 0.0, 0.0, 0.0, 0.0]).is_err());
}

/// A segment that moves joint 0 twice as fast as the limits allow: the sequencer slows it.
#[derive(Debug)]
struct TooFast {
    q0: Vec<f64>,
    h: f64,
    duration: f64,
}

impl Segment for TooFast {
    fn dof(&self) -> usize {
        self.q0.len()
    }
    fn duration(&self) -> f64 {
        self.duration
    }
    fn kind(&self) -> &'static str {
        "test"
    }
    fn eval(&self, t: f64, _ws: &mut Workspace, out: &mut JointState) -> soave_motion::Result<()> {
        // cycloidal law on joint 0
        let tt = self.duration;
        let tau = t.clamp(0.0, tt) / tt;
        let w = 2.0 * std::f64::consts::PI;
        out.q.copy_from_slice(&self.q0);
        out.qd.fill(0.0);
        out.qdd.fill(0.0);
        out.jerk.fill(0.0);
        out.q[0] += self.h * (tau - (w * tau).sin() / w);
        out.qd[0] = self.h / tt * (1.0 - (w * tau).cos());
        out.qdd[0] = self.h / tt * w / tt * (w * tau).sin();
        out.jerk[0] = self.h / tt * w * w / (tt * tt) * (w * tau).cos();
        out.has_jerk = true;
        Ok(())
    }
    fn breaks(&self) -> Vec<f64> {
        vec![0.0, self.duration]
    }
}

#[test]
fn a_segment_over_the_limits_is_slowed_uniformly() {
    let m = arm();
    let vl = m.joints()[0].limits.velocity;
    let al = m.joints()[0].limits.acceleration;
    let q0 = [0.0, -1.5, 1.5, -1.5, -1.5, 0.0];
    // peak velocity 2h/T = 2 vl; peak acceleration 2 pi h / T^2
    let h = 1.0;
    let tt = 2.0 * h / (2.0 * vl);
    let mut p = Program::new(&m, &q0).unwrap();
    p.push(
        Box::new(TooFast {
            q0: q0.to_vec(),
            h,
            duration: tt,
        }),
        End::Fine,
    )
    .unwrap();
    let motion = p.plan().unwrap();
    let s = motion.slowed();
    assert_eq!(s.len(), 1);
    let want = (2.0f64).max((2.0 * std::f64::consts::PI * h / (tt * tt) / al).sqrt());
    assert!(
        (s[0].factor - want).abs() < 1e-3 * want,
        "{:?} vs {want}",
        s[0]
    );
    assert!((motion.duration() - tt * s[0].factor).abs() < 1e-12);
    assert!(motion.certificate().holds(1e-9));
}

#[test]
fn samples_end_on_the_end_and_torques_are_certified() {
    let m = arm();
    let mut p = Program::new(&m, &[0.0, -1.5, 1.5, -1.5, -1.5, 0.0]).unwrap();
    p.joint_to(&[0.5, -1.0, 1.0, -1.0, -1.0, 0.5], &fly(50.0))
        .unwrap();
    p.joint_to(&[1.0, -1.5, 1.5, -1.5, -1.5, 0.0], &MoveOptions::default())
        .unwrap();
    let motion = p.plan().unwrap();
    let s = motion.sample(0.002).unwrap();
    assert_eq!(*s.time.last().unwrap(), motion.duration());
    assert_eq!(s.q.len(), s.time.len() * 6);
    assert_eq!(s.tcp_position.len(), s.time.len() * 3);
    // The certificate's torque is a bound: the torques of samples 0.1 ms apart never exceed it,
    // and it is within the tolerance (0.5 % of the effort limit) of what they reach, found with
    // far fewer RNEA evaluations than the 2 ms grid has points.
    let dense = motion.sample(1e-4).unwrap();
    let tau =
        soave_robot::torques_along(&m, &dense.q, &dense.qd, &dense.qdd, soave_robot::Terms::ALL)
            .unwrap();
    let c = motion.certificate();
    let mut most = [0.0f64; 6];
    for (k, t) in tau.iter().enumerate() {
        assert!(t.abs() <= c.peak_torque[k % 6]);
        most[k % 6] = most[k % 6].max(t.abs());
    }
    for j in 0..6 {
        let lim = m.joints()[j].limits.effort;
        assert!(lim.is_finite());
        let slack = c.peak_torque[j] - most[j];
        assert!(
            slack <= soave_motion::torque::TOLERANCE * lim + 1e-9,
            "joint {j}: bound {} vs sampled {} (limit {lim})",
            c.peak_torque[j],
            most[j]
        );
        assert!(c.torque_reached[j] <= c.peak_torque[j]);
        assert!(c.torque_reached[j] >= most[j] - soave_motion::torque::TOLERANCE * lim);
    }
    assert!(c.torque_points + c.torque_boxes < s.time.len(), "{c:?}");
    assert!(c.peak_torque[1] > 1.0);
}

#[test]
fn joint_moves_blend_with_other_segments() {
    // A joint move flies into a segment the sequencer knows only through the trait (checked by
    // samples), which flies into a joint move: continuous, within the limits, shorter than with
    // stops, and the tool stays within the corner distance of the second blend.
    let m = arm();
    let q0 = [0.0, -1.5, 1.5, -1.5, -1.5, 0.0];
    let q1 = [0.4, -1.3, 1.3, -1.5, -1.5, 0.0];
    let vl = m.joints()[0].limits.velocity;
    let plan = |first: End, second: End| {
        let mut p = Program::new(&m, &q0).unwrap();
        p.joint_to(
            &q1,
            &MoveOptions {
                end: first,
                ..MoveOptions::default()
            },
        )
        .unwrap();
        // joint 0 on a cycloid of 0.6 rad at half its velocity limit (peak 2h/T)
        let h = 0.6;
        p.push(
            Box::new(TooFast {
                q0: q1.to_vec(),
                h,
                duration: 2.0 * h / (0.5 * vl),
            }),
            second,
        )
        .unwrap();
        let q2 = p.current().to_vec();
        let q3 = [q2[0] + 0.5, -1.0, 1.0, -1.2, -1.5, 0.2];
        p.joint_to(&q3, &MoveOptions::default()).unwrap();
        (p.plan().unwrap(), q2)
    };
    let (stops, _) = plan(End::Fine, End::Fine);
    let d = 0.02;
    let (blended, corner_q) = plan(
        End::Fly { percent: 100.0 },
        End::FlyDistance { distance: d },
    );
    assert_eq!(blended.blends().len(), 2);
    assert!(blended.duration() < stops.duration());
    let c = blended.certificate();
    assert!(c.holds(1e-9), "{c:?}");
    let (v, a, jump) = dense(&blended, 2.5e-4);
    for (j, joint) in m.joints().iter().enumerate() {
        assert!(v[j] <= joint.limits.velocity * (1.0 + 1e-9));
        assert!(a[j] <= joint.limits.acceleration * (1.0 + 1e-9));
    }
    assert!(jump <= 12.0 * 2.5e-4 * (1.0 + 1e-6), "jump {jump}");
    let corner = soave_robot::tool_pose(&m, &corner_q)
        .unwrap()
        .translation
        .vector;
    let b = blended.blends()[1];
    let mut ws = Workspace::new(&m);
    let mut s = JointState::zeros(6);
    let mut t = b.start;
    while t <= b.end {
        let (pose, _) = blended.tcp(t, &mut ws, &mut s).unwrap();
        assert!((pose.translation.vector - corner).norm() <= d * (1.0 + 1e-6));
        t += 1e-4;
    }
}

#[test]
fn a_blend_is_never_slower_than_stopping() {
    // A trait-only segment reverses into a joint move at full acceleration: the accelerations
    // of the overlap add up, so the blend must be slowed; whatever the planner chooses, the
    // program is never slower than with a stop, and the limits hold.
    let m = arm();
    let vl = m.joints()[0].limits.velocity;
    let q0 = [0.0, -1.5, 1.5, -1.5, -1.5, 0.0];
    let (mut made, mut unmade) = (0, 0);
    for h in [0.2, 0.6, 1.2] {
        let plan = |end: End| {
            let mut p = Program::new(&m, &q0).unwrap();
            p.push(
                Box::new(TooFast {
                    q0: q0.to_vec(),
                    h,
                    duration: 2.0 * h / (0.9 * vl),
                }),
                end,
            )
            .unwrap();
            p.joint_to(&q0, &MoveOptions::default()).unwrap();
            p.plan().unwrap()
        };
        let stops = plan(End::Fine);
        let blended = plan(End::Fly { percent: 100.0 });
        assert!(blended.duration() <= stops.duration(), "h {h}");
        assert!(stops.unmade_blends().is_empty());
        eprintln!(
            "h {h}: {} blends, unmade {:?}, {:.6} s against {:.6} s with a stop",
            blended.blends().len(),
            blended.unmade_blends(),
            blended.duration(),
            stops.duration()
        );
        if blended.blends().is_empty() {
            // the blend was not made: the move stops, named, and the program is the stop's
            assert_eq!(blended.unmade_blends(), &[0], "h {h}");
            assert_eq!(blended.duration(), stops.duration(), "h {h}");
            unmade += 1;
        } else {
            assert!(blended.unmade_blends().is_empty(), "h {h}");
            assert!(blended.duration() < stops.duration(), "h {h}");
            made += 1;
        }
        assert!(blended.certificate().holds(1e-9), "h {h}");
        let (_, a, _) = dense(&blended, 2.5e-4);
        assert!(
            a[0] <= m.joints()[0].limits.acceleration * (1.0 + 1e-9),
            "h {h}"
        );
    }
    // at these sizes the slowed ramps of the reversal always cost more than the overlap saves
    assert_eq!((made, unmade), (0, 3));
}

#[test]
fn the_torque_bound_holds_between_samples_for_random_double_s_and_trapezoid_programs() {
    // Seeded random programs of the PUMA 560 (friction, armature) and the UR5e: the torques of
    // samples 0.2 ms apart never exceed the bound, which stays within the tolerance of them.
    let mut rng = ChaCha8Rng::seed_from_u64(2026);
    for name in ["puma560", "ur5e"] {
        let m = soave_robot::builtin(name).unwrap();
        for case in 0..sweep(400).max(3) {
            let rand_q = |rng: &mut ChaCha8Rng| -> Vec<f64> {
                m.joints()
                    .iter()
                    .map(|j| {
                        let (lo, hi) = (j.limits.lower.max(-2.0), j.limits.upper.min(2.0));
                        lo + (hi - lo) * rng.random::<f64>()
                    })
                    .collect()
            };
            let mut p = Program::new(&m, &rand_q(&mut rng)).unwrap();
            for k in 0..4 {
                let law = if (case + k) % 2 == 0 {
                    ProfileKind::DoubleS {
                        jerk_time: rng.random_range(0.05..0.3),
                    }
                } else {
                    ProfileKind::Trapezoid
                };
                let o = MoveOptions {
                    speed: rng.random_range(30.0..100.0),
                    law,
                    end: if k < 3 {
                        End::Fly {
                            percent: rng.random_range(0.0..100.0),
                        }
                    } else {
                        End::Fine
                    },
                    ..MoveOptions::default()
                };
                p.joint_to(&rand_q(&mut rng), &o).unwrap();
            }
            let motion = p.plan().unwrap();
            let s = motion.sample(2e-4).unwrap();
            let tau = soave_robot::torques_along(&m, &s.q, &s.qd, &s.qdd, soave_robot::Terms::ALL)
                .unwrap();
            let c = motion.certificate();
            let mut most = [0.0f64; 6];
            for (k, t) in tau.iter().enumerate() {
                assert!(
                    t.abs() <= c.peak_torque[k % 6],
                    "{name} case {case} joint {}: {t} over the bound {}",
                    k % 6,
                    c.peak_torque[k % 6]
                );
                most[k % 6] = most[k % 6].max(t.abs());
            }
            for j in 0..6 {
                let tol = soave_motion::torque::TOLERANCE * m.joints()[j].limits.effort;
                assert!(
                    c.peak_torque[j] - most[j] <= tol + 1e-9,
                    "{name} {case} {j}"
                );
            }
        }
    }
}
