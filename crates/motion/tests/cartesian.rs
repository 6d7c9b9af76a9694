//! Cartesian moves on the PUMA 560, the UR5e and a URDF arm without a closed form: seeded
//! random linear and circular moves between reachable poses, checked at random times against
//! the geometry (segment, circle), the orientation law, the programmed speed, finite
//! differences of the joint motion and the joint limits; and every planning error, with the
//! move's index and the fraction of the path. The sweep size is `SOAVE_SWEEP` (default 2000;
//! moves = sweep / 20 per robot and kind).

// The checks index several per-joint arrays with one index.
#![allow(clippy::needless_range_loop)]

use nalgebra::{Matrix3, Rotation3, Translation3, Unit, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use soave_geom::{axis_angle, laws, Arc as ArcPath, LawSpec, Path, PoseLimits, Rotation};
use soave_motion::cartesian::{
    CartesianMove, CartesianOptions, OrientationMode, MIN_GRID_INTERVALS,
};
use soave_motion::frames::{away, near, Frames, RelativeTo};
use soave_motion::{Error, JointState, Segment, Workspace};
use soave_robot::{builtin, forward_kinematics, jacobian, Model, Transform};
use std::sync::Arc;

fn sweep() -> usize {
    soave_testkit::sweep()
}

/// A 6R arm in URDF with offsets everywhere (no spherical wrist, no closed form).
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

fn arm6() -> Model {
    Model::from_urdf_str(ARM6_URDF, None).unwrap()
}

fn puma() -> Model {
    builtin("puma560").unwrap()
}

fn ur5e() -> Model {
    builtin("ur5e").unwrap()
}

/// A joint vector of `m` in a comfortable region (away from the usual singularities).
fn random_q(m: &Model, rng: &mut ChaCha8Rng) -> [f64; 6] {
    let name = m.name().to_string();
    let centre: [f64; 6] = match name.as_str() {
        "puma560" => [0.0, 0.6, -2.4, 0.0, 0.8, 0.0],
        "ur5e" => [0.0, -1.3, 1.6, -1.5, -1.5, 0.0],
        _ => [0.0, 0.5, 0.6, 0.0, 0.7, 0.0],
    };
    let mut q = [0.0; 6];
    for i in 0..6 {
        q[i] = centre[i] + rng.random_range(-0.5..0.5);
    }
    q
}

fn pose_of(m: &Model, q: &[f64]) -> Transform {
    let mut d = m.data();
    forward_kinematics(m, &mut d, q).unwrap()
}

fn random_options(rng: &mut ChaCha8Rng, fast: f64) -> CartesianOptions {
    let limits = PoseLimits {
        max_linear_velocity: fast * rng.random_range(0.1..1.0),
        max_linear_acceleration: fast * fast * rng.random_range(0.5..5.0),
        max_angular_velocity: fast * rng.random_range(0.5..2.0),
        max_angular_acceleration: fast * fast * rng.random_range(2.0..10.0),
    };
    let law = match rng.random_range(0..3) {
        0 => LawSpec::from(&laws::TrapezoidLaw),
        1 => LawSpec::from(&laws::QuinticLaw),
        _ => LawSpec::from(&laws::CycloidalLaw),
    };
    let orientation = if rng.random_bool(0.5) {
        OrientationMode::AxisAngle
    } else {
        OrientationMode::PathRelative
    };
    CartesianOptions {
        limits,
        law,
        orientation,
        period: 0.002,
        configuration: None,
    }
}

/// The geometric expectation of a move, computed here independently of the crate.
enum Shape {
    Line { p0: Vector3<f64>, p1: Vector3<f64> },
    Circle(ArcPath),
}

struct Stats {
    planned: usize,
    errors: usize,
    worst_path: f64,
    worst_rotation: f64,
    worst_speed_ratio: f64,
    worst_qd: f64,
    worst_qdd: f64,
    slowed: usize,
}

fn eval(mv: &CartesianMove, ws: &mut Workspace, t: f64) -> JointState {
    let mut out = JointState::zeros(6);
    mv.eval(t, ws, &mut out).unwrap();
    out
}

/// Checks one planned move at `samples` random times; returns the worst errors seen.
#[allow(clippy::too_many_arguments)]
fn check_move(
    m: &Model,
    mv: &CartesianMove,
    shape: &Shape,
    start: &Transform,
    target: &Transform,
    o: &CartesianOptions,
    rng: &mut ChaCha8Rng,
    samples: usize,
    st: &mut Stats,
) {
    let mut ws = Workspace::new(m);
    let mut d = m.data();
    let dur = mv.duration();
    assert!(dur > 0.0 && dur.is_finite());
    let breaks = mv.breaks();
    assert_eq!(breaks.first(), Some(&0.0));
    assert!((breaks.last().unwrap() - dur).abs() < 1e-12);
    // the end is the target
    let end = eval(mv, &mut ws, dur);
    let pe = forward_kinematics(m, &mut d, &end.q).unwrap();
    let (dp, dr) = soave_robot::pose_error(&pe, target);
    assert!(
        dp < 1e-9 && dr < 1e-9,
        "end off the target by {dp} m, {dr} rad"
    );
    let ri = *start.rotation.matrix();
    let rf = *target.rotation.matrix();
    let (axis, theta) = axis_angle(&Rotation::from_matrix_unchecked(ri.transpose() * rf));
    let h = 1e-6;
    let mut max_qd = 0.0_f64;
    for _ in 0..samples {
        let t = rng.random_range(0.0..dur);
        let s = eval(mv, &mut ws, t);
        let pose = forward_kinematics(m, &mut d, &s.q).unwrap();
        let p = pose.translation.vector;
        let r = *pose.rotation.matrix();
        // on the path, and the arc length travelled from the start
        let (off, arc_s, length) = match shape {
            Shape::Line { p0, p1 } => {
                let u = (p1 - p0).normalize();
                let along = (p - p0).dot(&u);
                let off = (p - p0 - u * along).norm();
                let out = (-along).max(along - (p1 - p0).norm()).max(0.0);
                (off.max(out), along, (p1 - p0).norm())
            }
            Shape::Circle(c) => {
                let rel = p - c.centre();
                let radial = (rel.norm() - c.radius()).abs();
                let planar = rel.dot(&c.axis()).abs();
                let u = (c.start_point() - c.centre()) / c.radius();
                let v = c.axis().cross(&u);
                let mut ang = rel.dot(&v).atan2(rel.dot(&u));
                if ang < -1e-9 {
                    ang += std::f64::consts::TAU;
                }
                let past = (ang - c.angle()).max(0.0) * c.radius();
                (radial.max(planar).max(past), ang * c.radius(), c.length())
            }
        };
        st.worst_path = st.worst_path.max(off);
        assert!(off < 1e-9, "TCP {off} m off the path at t = {t}");
        // orientation against the chosen law
        let expected = match (o.orientation, shape) {
            (OrientationMode::PathRelative, Shape::Circle(c)) => {
                let kappa = 1.0 / c.radius();
                let ax = Unit::new_normalize(c.axis());
                let turned = Rotation3::from_axis_angle(&ax, kappa * length).into_inner() * ri;
                let (ra, rth) =
                    axis_angle(&Rotation::from_matrix_unchecked(turned.transpose() * rf));
                Rotation3::from_axis_angle(&ax, kappa * arc_s).into_inner()
                    * ri
                    * Rotation3::from_axis_angle(&Unit::new_normalize(ra), rth * arc_s / length)
                        .into_inner()
            }
            (OrientationMode::PathRelative, Shape::Line { .. }) => {
                ri * Rotation3::from_axis_angle(&Unit::new_normalize(axis), theta * arc_s / length)
                    .into_inner()
            }
            _ => {
                // on the geodesic Ri Rot(axis, u), u in [0, theta]
                let rel = ri.transpose() * r;
                let (a2, u) = axis_angle(&Rotation::from_matrix_unchecked(rel));
                let u = if a2.dot(&axis) < 0.0 { -u } else { u };
                assert!(
                    (-1e-9..=theta + 1e-9).contains(&u),
                    "rotation {u} outside [0, {theta}]"
                );
                ri * Rotation3::from_axis_angle(&Unit::new_normalize(axis), u).into_inner()
            }
        };
        let dev = (expected - r).amax();
        st.worst_rotation = st.worst_rotation.max(dev);
        assert!(dev < 1e-9, "orientation {dev} off the law at t = {t}");
        // TCP speed against the programmed one
        let j = jacobian(m, &mut d, &s.q).unwrap();
        let tw = &j * nalgebra::DVector::from_column_slice(&s.qd);
        let speed = tw.fixed_rows::<3>(0).norm();
        st.worst_speed_ratio = st
            .worst_speed_ratio
            .max(speed / o.limits.max_linear_velocity);
        assert!(
            speed <= o.limits.max_linear_velocity * (1.0 + 1e-9),
            "TCP speed {speed} above {}",
            o.limits.max_linear_velocity
        );
        // joint limits
        for (i, jt) in m.joints().iter().enumerate() {
            assert!(s.q[i] >= jt.limits.lower - 1e-12 && s.q[i] <= jt.limits.upper + 1e-12);
            assert!(
                s.qd[i].abs() <= jt.limits.velocity * (1.0 + 1e-7),
                "joint {i} speed {} above {}",
                s.qd[i],
                jt.limits.velocity
            );
            assert!(s.qdd[i].abs() <= jt.limits.acceleration * (1.0 + 1e-7));
            max_qd = max_qd.max(s.qd[i].abs());
        }
        // finite differences, away from the breaks (where the acceleration may jump)
        if t < 2.0 * h || t > dur - 2.0 * h || breaks.iter().any(|b| (b - t).abs() < 3.0 * h) {
            continue;
        }
        let a = eval(mv, &mut ws, t - h);
        let b = eval(mv, &mut ws, t + h);
        let scale_qd = s.qd.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
        let scale_qdd = s.qdd.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
        for i in 0..6 {
            let fd = (b.q[i] - a.q[i]) / (2.0 * h);
            let e = (fd - s.qd[i]).abs() / scale_qd;
            st.worst_qd = st.worst_qd.max(e);
            assert!(
                e < 1e-5,
                "joint {i} qd {} vs finite difference {fd} at t = {t}",
                s.qd[i]
            );
            let fdd = (b.qd[i] - a.qd[i]) / (2.0 * h);
            let e = (fdd - s.qdd[i]).abs() / scale_qdd;
            st.worst_qdd = st.worst_qdd.max(e);
            assert!(
                e < 1e-4,
                "joint {i} qdd {} vs finite difference {fdd} at t = {t}",
                s.qdd[i]
            );
        }
    }
    let rep = mv.report();
    assert!(
        rep.grid_step <= o.period * (1.0 + 1e-12),
        "grid {} coarser than the period",
        rep.grid_step
    );
    assert!(rep.grid_points >= 2);
    assert!(rep.velocity_ratio <= 1.0 && rep.acceleration_ratio <= 1.0);
    if rep.slowdown > 1.0 {
        st.slowed += 1;
        assert!(rep.slowed_by.is_some());
        // slowed just enough: some sample comes close to the governing limit
        let (i, what) = rep.slowed_by.unwrap();
        if what == "velocity" {
            assert!(rep.velocity_ratio > 0.999, "{rep:?}");
            assert!(max_qd <= m.joints()[i].limits.velocity * (1.0 + 1e-7));
        }
    }
}

/// Seeded random moves of one kind on one robot; returns the statistics.
fn sweep_robot(m: Model, circular: bool, seed: u64, fast: f64) -> Stats {
    let moves = (sweep() / 20).max(10);
    let samples = 1000;
    let model = Arc::new(m);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut st = Stats {
        planned: 0,
        errors: 0,
        worst_path: 0.0,
        worst_rotation: 0.0,
        worst_speed_ratio: 0.0,
        worst_qd: 0.0,
        worst_qdd: 0.0,
        slowed: 0,
    };
    for index in 0..moves {
        let q0 = random_q(&model, &mut rng);
        let mut q1 = q0;
        for v in q1.iter_mut() {
            *v += rng.random_range(-0.4..0.4);
        }
        let start = pose_of(&model, &q0);
        let target = pose_of(&model, &q1);
        let o = random_options(&mut rng, fast);
        let (res, shape) = if circular {
            let p0 = start.translation.vector;
            let p1 = target.translation.vector;
            let mid = 0.5 * (p0 + p1);
            let chord = p1 - p0;
            let mut side = Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            side -= chord * (side.dot(&chord) / chord.norm_squared());
            let via = mid + side.normalize() * rng.random_range(0.02..0.1);
            let arc = ArcPath::through(p0, via, p1).unwrap();
            (
                CartesianMove::circular(&model, index, &q0, &via, &target, &o),
                Shape::Circle(arc),
            )
        } else {
            (
                CartesianMove::linear(&model, index, &q0, &target, &o),
                Shape::Line {
                    p0: start.translation.vector,
                    p1: target.translation.vector,
                },
            )
        };
        match res {
            Ok(mv) => {
                st.planned += 1;
                check_move(
                    &model, &mv, &shape, &start, &target, &o, &mut rng, samples, &mut st,
                );
            }
            Err(Error::Move {
                index: i,
                fraction,
                message,
            }) => {
                st.errors += 1;
                assert_eq!(i, index, "{message}");
                let f = fraction.unwrap_or_else(|| panic!("no fraction: {message}"));
                assert!((0.0..=1.0).contains(&f), "{message}");
                assert!(
                    [
                        "unreachable",
                        "outside its limits",
                        "singular",
                        "configuration change"
                    ]
                    .iter()
                    .any(|w| message.contains(w)),
                    "{message}"
                );
            }
            Err(e) => panic!("move {index}: unexpected error {e}"),
        }
    }
    eprintln!(
        "{} {}: {} planned, {} refused; worst: path {:.2e} m, rotation {:.2e}, speed/limit {:.6}, qd fd {:.2e}, qdd fd {:.2e}; {} slowed",
        model.name(),
        if circular { "circular" } else { "linear" },
        st.planned,
        st.errors,
        st.worst_path,
        st.worst_rotation,
        st.worst_speed_ratio,
        st.worst_qd,
        st.worst_qdd,
        st.slowed
    );
    assert!(
        st.planned * 2 >= moves,
        "only {} of {moves} moves planned",
        st.planned
    );
    st
}

#[test]
fn puma_linear_sweep() {
    sweep_robot(puma(), false, 1, 1.0);
}

#[test]
fn puma_circular_sweep() {
    sweep_robot(puma(), true, 2, 1.0);
}

#[test]
fn ur5e_linear_sweep() {
    sweep_robot(ur5e(), false, 3, 1.0);
}

#[test]
fn ur5e_fast_moves_are_slowed_to_the_joint_speed_limit() {
    // UR5e joints move at most 180 deg/s: at up to 8 m/s most moves are slowed
    let st = sweep_robot(ur5e(), false, 7, 8.0);
    assert!(
        st.slowed * 2 >= st.planned,
        "{} of {} slowed",
        st.slowed,
        st.planned
    );
}

#[test]
fn ur5e_circular_sweep() {
    sweep_robot(ur5e(), true, 4, 1.0);
}

#[test]
fn urdf_linear_sweep() {
    sweep_robot(arm6(), false, 5, 1.0);
}

#[test]
fn urdf_circular_sweep() {
    sweep_robot(arm6(), true, 6, 1.0);
}

#[test]
fn acceleration_limits_slow_the_move_by_the_square_root() {
    let mut m = puma();
    for j in m.joints_mut() {
        j.limits.acceleration = 2.0;
    }
    let model = Arc::new(m);
    let q0 = [0.0, 0.6, -2.4, 0.0, 0.8, 0.0];
    let q1 = [0.3, 0.8, -2.2, 0.2, 0.6, 0.3];
    let target = pose_of(&model, &q1);
    let o = CartesianOptions::new(PoseLimits {
        max_linear_velocity: 1.0,
        max_linear_acceleration: 10.0,
        max_angular_velocity: 3.0,
        max_angular_acceleration: 30.0,
    });
    let mv = CartesianMove::linear(&model, 0, &q0, &target, &o).unwrap();
    let rep = mv.report();
    assert!(rep.slowdown > 1.0, "{rep:?}");
    assert_eq!(rep.slowed_by.map(|s| s.1), Some("acceleration"));
    assert!(
        rep.acceleration_ratio > 0.999 && rep.acceleration_ratio <= 1.0,
        "{rep:?}"
    );
    // the duration grew by the slowdown and the sampled accelerations stay under the limit
    let mut ws = Workspace::new(&model);
    let mut out = JointState::zeros(6);
    let mut peak = 0.0_f64;
    let n = 20000;
    for k in 0..=n {
        mv.eval(mv.duration() * k as f64 / n as f64, &mut ws, &mut out)
            .unwrap();
        peak = out.qdd.iter().fold(peak, |p, v| p.max(v.abs()));
    }
    assert!(peak <= 2.0 * (1.0 + 1e-7) && peak > 1.99, "peak {peak}");
    eprintln!(
        "slowed {:.6}x by joint {:?}; {rep:?}",
        rep.slowdown, rep.slowed_by
    );
}

/// Dense peak |qd| over all joints of `mv` (10 001 samples) and the peak on the grid points of
/// its report alone.
fn speed_peaks(model: &Model, mv: &CartesianMove) -> (f64, f64) {
    let mut ws = Workspace::new(model);
    let mut out = JointState::zeros(6);
    let (mut dense, mut on_grid) = (0.0_f64, 0.0_f64);
    let n = 10_000;
    for k in 0..=n {
        mv.eval(mv.duration() * k as f64 / n as f64, &mut ws, &mut out)
            .unwrap();
        dense = out.qd.iter().fold(dense, |p, v| p.max(v.abs()));
    }
    let step = mv.report().grid_step;
    for k in 0..mv.report().grid_points {
        mv.eval((step * k as f64).min(mv.duration()), &mut ws, &mut out)
            .unwrap();
        on_grid = out.qd.iter().fold(on_grid, |p, v| p.max(v.abs()));
    }
    (dense, on_grid)
}

#[test]
fn a_coarse_grid_is_refined_near_each_maximum() {
    // A quintic linear move (bell-shaped joint speeds) whose fastest joint peaks at P with
    // free limits; with every joint limited to P / 1.5 it must be slowed by exactly 1.5. On a
    // grid of five intervals the grid points miss the peak, the golden-section refinement
    // between grid neighbours finds it; on a period longer than the move the grid still has
    // MIN_GRID_INTERVALS intervals (two end points at rest alone would show no speed).
    let q0 = [0.0, 0.6, -2.4, 0.0, 0.8, 0.0];
    let q1 = [0.2, 0.7, -2.3, 0.1, 0.7, 0.2];
    let limited = |v: f64| {
        let mut m = puma();
        for j in m.joints_mut() {
            j.limits.velocity = v;
            j.limits.acceleration = 1000.0;
        }
        Arc::new(m)
    };
    let mut o = CartesianOptions::new(PoseLimits {
        max_linear_velocity: 0.5,
        max_linear_acceleration: 5.0,
        max_angular_velocity: 3.0,
        max_angular_acceleration: 30.0,
    });
    o.law = LawSpec::from(&laws::QuinticLaw);
    let free = limited(100.0);
    let target = pose_of(&free, &q1);
    let mv = CartesianMove::linear(&free, 0, &q0, &target, &o).unwrap();
    assert_eq!(mv.report().slowdown, 1.0);
    let (p, _) = speed_peaks(&free, &mv);
    let vl = p / 1.5;
    let model = limited(vl);
    let fine = CartesianMove::linear(&model, 0, &q0, &target, &o).unwrap();
    for period in [0.002, fine.duration() / 5.0, 10.0 * fine.duration()] {
        o.period = period;
        let mv = CartesianMove::linear(&model, 0, &q0, &target, &o).unwrap();
        let rep = mv.report();
        let (dense, on_grid) = speed_peaks(&model, &mv);
        eprintln!(
            "period {period:.4}: {} grid points, {} refinements, slowed {:.9}x by {:?}; peak \
             joint speed {:.9} of the limit (grid points alone {:.4})",
            rep.grid_points,
            rep.refinements,
            rep.slowdown,
            rep.slowed_by,
            dense / vl,
            on_grid / vl
        );
        assert_eq!(rep.slowed_by.map(|s| s.1), Some("velocity"), "{rep:?}");
        assert!((rep.slowdown - 1.5).abs() < 1e-6, "{rep:?}");
        assert!(rep.refinements >= 1, "{rep:?}");
        assert!(rep.grid_points > MIN_GRID_INTERVALS, "{rep:?}");
        assert!(
            dense <= vl * (1.0 + 1e-7) && dense > vl * 0.9999,
            "{dense} vs {vl}"
        );
        if rep.grid_points == 6 {
            // five intervals: the peak falls between grid points, the refinement found it
            assert!(on_grid < 0.97 * vl, "{on_grid} vs {vl}");
        }
    }
}

#[test]
fn unreachable_target_names_the_move() {
    let model = Arc::new(puma());
    let q0 = [0.0, 0.6, -2.4, 0.0, 0.8, 0.0];
    let far = Transform::from_parts(Translation3::new(3.0, 0.0, 0.5), Rotation3::identity());
    let o = CartesianOptions::new(PoseLimits {
        max_linear_velocity: 0.5,
        max_linear_acceleration: 2.0,
        max_angular_velocity: 1.0,
        max_angular_acceleration: 4.0,
    });
    match CartesianMove::linear(&model, 7, &q0, &far, &o).unwrap_err() {
        Error::Move {
            index,
            fraction,
            message,
        } => {
            assert_eq!(index, 7);
            assert_eq!(fraction, Some(1.0));
            assert!(message.contains("target is unreachable"), "{message}");
        }
        e => panic!("{e}"),
    }
    // the URDF arm (numeric) finds it too, part way
    let arm = Arc::new(arm6());
    let q = [0.0, 0.5, 0.6, 0.0, 0.7, 0.0];
    let e = CartesianMove::linear(&arm, 2, &q, &far, &o).unwrap_err();
    match e {
        Error::Move {
            index,
            fraction,
            message,
        } => {
            assert_eq!(index, 2);
            let f = fraction.unwrap();
            assert!(f > 0.0 && f < 1.0, "{message}");
            assert!(
                message.contains("unreachable") || message.contains("singular"),
                "{message}"
            );
        }
        e => panic!("{e}"),
    }
}

#[test]
fn a_circle_that_leaves_the_workspace_fails_part_way() {
    let model = Arc::new(puma());
    let q0 = [0.0, 0.6, -2.4, 0.0, 0.8, 0.0];
    let q1 = [0.4, 0.6, -2.4, 0.0, 0.8, 0.0];
    let (p0, target) = (pose_of(&model, &q0), pose_of(&model, &q1));
    let mid = 0.5 * (p0.translation.vector + target.translation.vector);
    let via = mid + Vector3::new(2.0, 0.0, 0.0);
    let o = CartesianOptions::new(PoseLimits {
        max_linear_velocity: 0.5,
        max_linear_acceleration: 2.0,
        max_angular_velocity: 1.0,
        max_angular_acceleration: 4.0,
    });
    match CartesianMove::circular(&model, 4, &q0, &via, &target, &o).unwrap_err() {
        Error::Move {
            index,
            fraction,
            message,
        } => {
            assert_eq!(index, 4);
            let f = fraction.unwrap();
            assert!(f > 0.0 && f < 0.5, "{message}");
            assert!(
                message.contains("unreachable") || message.contains("singular"),
                "{message}"
            );
            eprintln!("{message}");
        }
        e => panic!("{e}"),
    }
}

#[test]
fn a_joint_limit_part_way_names_joint_and_fraction() {
    let base = puma();
    let q0 = [0.0, 0.6, -2.4, 0.0, 0.8, 0.0];
    let q1 = [0.8, 0.6, -2.4, 0.0, 0.8, 0.0];
    let model = Arc::new(base.clone());
    let target = pose_of(&model, &q1);
    let o = CartesianOptions::new(PoseLimits {
        max_linear_velocity: 0.5,
        max_linear_acceleration: 2.0,
        max_angular_velocity: 1.0,
        max_angular_acceleration: 4.0,
    });
    let mv = CartesianMove::linear(&model, 0, &q0, &target, &o).unwrap();
    // find a joint with an interior maximum
    let mut ws = Workspace::new(&model);
    let mut out = JointState::zeros(6);
    let n = 2000;
    let mut found = None;
    for i in 0..6 {
        let (mut best, mut at) = (f64::NEG_INFINITY, 0.0);
        for k in 0..=n {
            let t = mv.duration() * k as f64 / n as f64;
            mv.eval(t, &mut ws, &mut out).unwrap();
            if out.q[i] > best {
                best = out.q[i];
                at = k as f64 / n as f64;
            }
        }
        let ends = q0[i].max(mv.end_joints()[i]);
        if best > ends + 1e-3 {
            found = Some((i, best, ends, at));
            break;
        }
    }
    let (i, best, ends, at) = found.expect("some joint peaks inside the move");
    let mut limited = base;
    limited.joints_mut()[i].limits.upper = 0.5 * (best + ends);
    let model = Arc::new(limited);
    match CartesianMove::linear(&model, 5, &q0, &target, &o).unwrap_err() {
        Error::Move {
            index,
            fraction,
            message,
        } => {
            assert_eq!(index, 5);
            assert!(
                message.contains(&format!("joint {i}")) && message.contains("outside its limits"),
                "{message}"
            );
            let f = fraction.unwrap();
            // the time fraction of the peak and the path fraction of the violation straddle
            assert!(
                f > 0.0 && f < 1.0 && (f - at).abs() < 0.5,
                "{message} (peak at {at})"
            );
            eprintln!("{message}");
        }
        e => panic!("{e}"),
    }
}

/// A linear move through a wrist-singular pose (theta5 = 0) at the middle of the path.
fn through_wrist_singularity(period: f64) -> Error {
    let model = Arc::new(puma());
    let qm = [0.2, 0.6, -2.4, 0.3, 0.0, 0.2];
    let pm = pose_of(&model, &qm);
    let d = Vector3::new(0.03, 0.04, 0.0);
    let at = |s: f64| {
        Transform::from_parts(
            Translation3::from(pm.translation.vector + d * s),
            pm.rotation,
        )
    };
    let start = at(-1.0);
    let target = at(1.0);
    // the start joint vector: the IK of the start pose nearest to qm
    let q0 = soave_robot::ik_nearest(&model, &start, &qm).unwrap();
    let o = CartesianOptions {
        period,
        ..CartesianOptions::new(PoseLimits {
            max_linear_velocity: 0.1,
            max_linear_acceleration: 1.0,
            max_angular_velocity: 1.0,
            max_angular_acceleration: 4.0,
        })
    };
    CartesianMove::linear(&model, 3, &q0, &target, &o).unwrap_err()
}

#[test]
fn a_singularity_part_way_names_the_fraction() {
    match through_wrist_singularity(0.002) {
        Error::Move {
            index,
            fraction,
            message,
        } => {
            assert_eq!(index, 3);
            let f = fraction.unwrap();
            assert!((f - 0.5).abs() < 0.05, "{message}");
            assert!(
                message.contains("singular") || message.contains("configuration change"),
                "{message}"
            );
            eprintln!("{message}");
        }
        e => panic!("{e}"),
    }
}

#[test]
fn a_coarse_grid_still_finds_the_singularity() {
    // grid points 0.37 s apart step over the singular point: the wrist would flip between two
    // of them, and the bisection that finds the jump stops at the singularity
    match through_wrist_singularity(0.37) {
        Error::Move {
            index,
            fraction,
            message,
        } => {
            assert_eq!(index, 3);
            let f = fraction.unwrap();
            assert!(message.contains("singular"), "{message}");
            assert!((f - 0.5).abs() < 0.05, "{message}");
            eprintln!("{message}");
        }
        e => panic!("{e}"),
    }
}

#[test]
fn a_configuration_change_is_refused() {
    let model = Arc::new(puma());
    let q0 = [0.0, 0.6, -2.4, 0.0, 0.8, 0.0];
    let target = pose_of(&model, &[0.1, 0.6, -2.4, 0.0, 0.8, 0.0]);
    let start = soave_robot::configuration_of(&model, &q0).unwrap();
    let mut o = CartesianOptions::new(PoseLimits {
        max_linear_velocity: 0.3,
        max_linear_acceleration: 2.0,
        max_angular_velocity: 1.0,
        max_angular_acceleration: 4.0,
    });
    // the same flags (other turns) are fine
    let mut same = start;
    same.turns[5] = 1;
    o.configuration = Some(same);
    assert!(CartesianMove::linear(&model, 8, &q0, &target, &o).is_ok());
    let mut flipped = start;
    flipped.wrist = !flipped.wrist;
    o.configuration = Some(flipped);
    match CartesianMove::linear(&model, 8, &q0, &target, &o).unwrap_err() {
        Error::Move {
            index,
            fraction,
            message,
        } => {
            assert_eq!(index, 8);
            assert_eq!(fraction, Some(1.0));
            assert!(message.contains("configuration change"), "{message}");
            eprintln!("{message}");
        }
        e => panic!("{e}"),
    }
    // flags mean nothing to an arm without a closed form
    let arm = Arc::new(arm6());
    let q = [0.0, 0.5, 0.6, 0.0, 0.7, 0.0];
    let e = CartesianMove::linear(&arm, 1, &q, &pose_of(&arm, &q), &o).unwrap_err();
    assert!(e.to_string().contains("configuration"), "{e}");
}

#[test]
fn relative_moves_reach_their_targets() {
    let model = Arc::new(puma());
    let q0 = [0.1, 0.6, -2.3, 0.2, 0.8, 0.1];
    let here = pose_of(&model, &q0);
    let frames = Frames::of(&model);
    let o = CartesianOptions::new(PoseLimits {
        max_linear_velocity: 0.3,
        max_linear_acceleration: 2.0,
        max_angular_velocity: 1.0,
        max_angular_acceleration: 4.0,
    });
    let mut ws = Workspace::new(&model);
    let mut out = JointState::zeros(6);
    let mut d = model.data();
    let targets = [
        frames
            .translated(&here, &Vector3::new(0.0, 0.0, 0.05), RelativeTo::Tool)
            .unwrap(),
        frames
            .translated(&here, &Vector3::new(0.05, 0.0, 0.0), RelativeTo::Base)
            .unwrap(),
        frames
            .rotated(&here, &Vector3::z(), 0.4, RelativeTo::Tool)
            .unwrap(),
        near(&here, 0.04).unwrap(),
        away(&here, 0.04).unwrap(),
    ];
    for (k, target) in targets.iter().enumerate() {
        let mv = CartesianMove::linear(&model, k, &q0, target, &o).unwrap();
        mv.eval(mv.duration(), &mut ws, &mut out).unwrap();
        let p = forward_kinematics(&model, &mut d, &out.q).unwrap();
        let (dp, dr) = soave_robot::pose_error(&p, target);
        assert!(
            dp < 1e-9 && dr < 1e-9,
            "relative move {k}: {dp} m, {dr} rad"
        );
        if k == 2 {
            // a rotation about the TCP: the TCP does not move at any time
            for i in 0..=50 {
                mv.eval(mv.duration() * i as f64 / 50.0, &mut ws, &mut out)
                    .unwrap();
                let p = forward_kinematics(&model, &mut d, &out.q).unwrap();
                assert!((p.translation.vector - here.translation.vector).norm() < 1e-9);
            }
            // 0.4 rad at 1 rad/s and 4 rad/s² (trapezoid with a cruise): 0.4/1 + 1/4 s, times
            // the slowdown that the PUMA's joint limits ask for
            let k = mv.slowdown();
            assert!(k >= 1.0);
            assert!(
                (mv.duration() - 0.65 * k).abs() < 1e-12,
                "{} ({k})",
                mv.duration()
            );
        }
    }
    // a move to where the tool already is takes no time
    let mv = CartesianMove::linear(&model, 9, &q0, &here, &o).unwrap();
    assert_eq!(mv.duration(), 0.0);
    mv.eval(0.0, &mut ws, &mut out).unwrap();
    for i in 0..6 {
        assert!((out.q[i] - q0[i]).abs() < 1e-9 && out.qd[i] == 0.0);
    }
}

#[test]
fn the_user_frame_and_tool_change_between_moves() {
    let mut m = puma();
    let q0 = [0.1, 0.6, -2.3, 0.2, 0.8, 0.1];
    let mut frames = Frames::of(&m);
    frames.tool = Transform::from_parts(Translation3::new(0.0, 0.0, 0.1), Rotation3::identity());
    frames.uframe = Transform::from_parts(
        Translation3::new(0.2, 0.1, 0.0),
        Rotation3::from_axis_angle(&Vector3::z_axis(), 0.5),
    );
    frames.apply(&mut m);
    let model = Arc::new(m);
    let here = pose_of(&model, &q0);
    // a taught point 3 cm along the user frame's x from here
    let mut user = frames.to_user(&here);
    user.translation.vector.x += 0.03;
    let target = frames.to_world(&user);
    let o = CartesianOptions::new(PoseLimits {
        max_linear_velocity: 0.3,
        max_linear_acceleration: 2.0,
        max_angular_velocity: 1.0,
        max_angular_acceleration: 4.0,
    });
    let mv = CartesianMove::linear(&model, 0, &q0, &target, &o).unwrap();
    let mut ws = Workspace::new(&model);
    let mut out = JointState::zeros(6);
    mv.eval(mv.duration(), &mut ws, &mut out).unwrap();
    let p = pose_of(&model, &out.q);
    let moved = p.translation.vector - here.translation.vector;
    let ux = frames.uframe.rotation * Vector3::x();
    assert!((moved - ux * 0.03).norm() < 1e-9, "{moved}");
    // the TCP (10 cm out along the flange's z) moves on a straight line
    for i in 0..=20 {
        mv.eval(mv.duration() * i as f64 / 20.0, &mut ws, &mut out)
            .unwrap();
        let p = pose_of(&model, &out.q).translation.vector - here.translation.vector;
        assert!((p - ux * p.dot(&ux)).norm() < 1e-9);
    }
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let model = Arc::new(puma());
    let q0 = [0.0, 0.6, -2.4, 0.0, 0.8, 0.0];
    let target = pose_of(&model, &[0.1, 0.6, -2.4, 0.0, 0.8, 0.0]);
    let good = CartesianOptions::new(PoseLimits {
        max_linear_velocity: 0.3,
        max_linear_acceleration: 2.0,
        max_angular_velocity: 1.0,
        max_angular_acceleration: 4.0,
    });
    let mut bad = good;
    bad.limits.max_linear_velocity = -1.0;
    let e = CartesianMove::linear(&model, 1, &q0, &target, &bad).unwrap_err();
    assert!(e.to_string().contains("max_linear_velocity"), "{e}");
    let mut bad = good;
    bad.period = 0.0;
    assert!(CartesianMove::linear(&model, 1, &q0, &target, &bad)
        .unwrap_err()
        .to_string()
        .contains("period"));
    let e = CartesianMove::linear(&model, 1, &[0.0; 5], &target, &good).unwrap_err();
    assert!(e.to_string().contains("q"), "{e}");
    let e = CartesianMove::linear(&model, 1, &[0.0, 0.6, -2.4, 0.0, 9.0, 0.0], &target, &good)
        .unwrap_err();
    assert!(e.to_string().contains("start[4]"), "{e}");
    let mut nan = target;
    nan.translation.vector.y = f64::NAN;
    let e = CartesianMove::linear(&model, 1, &q0, &nan, &good).unwrap_err();
    assert!(e.to_string().contains("target position[1]"), "{e}");
    // a move too slow to check on the control-period grid is refused, not a memory blow-up
    let mut slow = good;
    slow.limits.max_linear_velocity = 1e-7;
    let e = CartesianMove::linear(&model, 1, &q0, &target, &slow).unwrap_err();
    assert!(e.to_string().contains("points, more than"), "{e}");
    // a via point on the line is no circle
    let mid = 0.5 * (pose_of(&model, &q0).translation.vector + target.translation.vector);
    let e = CartesianMove::circular(&model, 6, &q0, &mid, &target, &good).unwrap_err();
    assert!(matches!(e, Error::Move { index: 6, .. }), "{e}");
    // a 2-joint arm is refused
    let two = Arc::new(
        Model::from_dh(
            "two",
            &[
                soave_robot::DhRow::revolute(1.0, 0.0, 0.0, 0.0),
                soave_robot::DhRow::revolute(1.0, 0.0, 0.0, 0.0),
            ],
            soave_robot::DhConvention::Standard,
        )
        .unwrap(),
    );
    let e = CartesianMove::linear(&two, 0, &[0.0, 0.0], &target, &good).unwrap_err();
    assert!(e.to_string().contains("6 joints"), "{e}");
    // eval with a short buffer and NaN time
    let mv = CartesianMove::linear(&model, 1, &q0, &target, &good).unwrap();
    let mut ws = Workspace::new(&model);
    assert!(mv.eval(0.1, &mut ws, &mut JointState::zeros(5)).is_err());
    assert!(mv
        .eval(f64::NAN, &mut ws, &mut JointState::zeros(6))
        .is_err());
    // times outside the move are clamped
    let mut a = JointState::zeros(6);
    let mut b = JointState::zeros(6);
    mv.eval(-1.0, &mut ws, &mut a).unwrap();
    mv.eval(0.0, &mut ws, &mut b).unwrap();
    assert_eq!(a, b);
    let _ = Matrix3::<f64>::identity();
}

#[test]
fn a_program_mixes_joint_linear_and_circular_moves() {
    use soave_motion::{End, MoveOptions, Program};
    let model = puma();
    let q0 = [0.0, 0.6, -2.4, 0.0, 0.8, 0.0];
    let mut p = Program::new(&model, &q0).unwrap();
    let o = CartesianOptions::new(PoseLimits {
        max_linear_velocity: 0.3,
        max_linear_acceleration: 2.0,
        max_angular_velocity: 1.0,
        max_angular_acceleration: 4.0,
    });
    let q1 = [0.2, 0.7, -2.3, 0.1, 0.7, 0.1];
    p.joint_to(&q1, &MoveOptions::default()).unwrap();
    let here = pose_of(&model, &q1);
    let a = Frames::of(&model)
        .translated(&here, &Vector3::new(0.0, 0.06, 0.0), RelativeTo::Base)
        .unwrap();
    let b = Frames::of(&model)
        .translated(&a, &Vector3::new(0.0, 0.0, 0.05), RelativeTo::Base)
        .unwrap();
    let via = a.translation.vector + Vector3::new(0.02, 0.0, 0.025);
    assert_eq!(p.linear_to(&a, &o, End::Fine).unwrap(), 1);
    assert_eq!(p.circular_to(&via, &b, &o, End::Fine).unwrap(), 2);
    let motion = p.plan().unwrap();
    let moves = motion.moves();
    assert_eq!(
        moves.iter().map(|m| m.kind).collect::<Vec<_>>(),
        ["joint", "linear", "circular"]
    );
    // the linear move's TCP stays on its segment on the program's clock
    let mut ws = Workspace::new(&model);
    let mut out = JointState::zeros(6);
    let (p0, p1) = (here.translation.vector, a.translation.vector);
    let u = (p1 - p0).normalize();
    for k in 0..=100 {
        let t = moves[1].start + (moves[1].end - moves[1].start) * k as f64 / 100.0;
        motion.eval(t, &mut ws, &mut out).unwrap();
        let x = pose_of(&model, &out.q).translation.vector - p0;
        assert!((x - u * x.dot(&u)).norm() < 1e-9, "off the line at {t}");
    }
    motion.eval(motion.duration(), &mut ws, &mut out).unwrap();
    let (dp, dr) = soave_robot::pose_error(&pose_of(&model, &out.q), &b);
    assert!(dp < 1e-9 && dr < 1e-9, "{dp} {dr}");
    // a linear move that the program cannot start names its index
    let far = Transform::from_parts(Translation3::new(3.0, 0.0, 0.0), Rotation3::identity());
    match p.linear_to(&far, &o, End::Fine).unwrap_err() {
        Error::Move { index, .. } => assert_eq!(index, 3),
        e => panic!("{e}"),
    }
}

#[test]
fn ramps_are_the_trapezoid_ramps() {
    let model = Arc::new(puma());
    let q0 = [0.1, 0.6, -2.3, 0.2, 0.8, 0.1];
    let here = pose_of(&model, &q0);
    let target = Frames::of(&model)
        .translated(&here, &Vector3::new(0.0, 0.05, 0.0), RelativeTo::Base)
        .unwrap();
    // 0.05 m at 0.1 m/s and 1 m/s²: ramps of 0.1 s and a cruise of 0.4 s
    let o = CartesianOptions::new(PoseLimits {
        max_linear_velocity: 0.1,
        max_linear_acceleration: 1.0,
        max_angular_velocity: 1.0,
        max_angular_acceleration: 4.0,
    });
    let mv = CartesianMove::linear(&model, 0, &q0, &target, &o).unwrap();
    let k = mv.slowdown();
    let (a, d) = mv.ramps();
    assert!(
        (a - 0.1 * k).abs() < 1e-12 && (d - 0.1 * k).abs() < 1e-12,
        "{a} {d} ({k})"
    );
    assert!((mv.duration() - 0.6 * k).abs() < 1e-12);
}

#[test]
fn random_requests_never_panic() {
    // targets anywhere (most out of reach), random via points and limits over six decades:
    // every outcome is a plan or an error that names the move
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for (r, model) in [puma(), ur5e(), arm6()].into_iter().enumerate() {
        let model = Arc::new(model);
        for index in 0..(sweep() / 40).max(10) {
            let q0 = random_q(&model, &mut rng);
            let here = pose_of(&model, &q0);
            let p = here.translation.vector
                + Vector3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                ) * rng.random_range(0.0..1.5);
            let target = Transform::from_parts(
                Translation3::from(p),
                Rotation3::from_euler_angles(
                    rng.random_range(-3.0..3.0),
                    rng.random_range(-1.5..1.5),
                    rng.random_range(-3.0..3.0),
                ),
            );
            let e = |rng: &mut ChaCha8Rng| 10f64.powf(rng.random_range(-2.0..4.0));
            let mut o = random_options(&mut rng, 1.0);
            o.period = rng.random_range(0.002..0.05);
            o.limits = PoseLimits {
                max_linear_velocity: e(&mut rng),
                max_linear_acceleration: e(&mut rng),
                max_angular_velocity: e(&mut rng),
                max_angular_acceleration: e(&mut rng),
            };
            let res = if rng.random_bool(0.5) {
                let via = 0.5 * (here.translation.vector + p)
                    + Vector3::new(
                        rng.random_range(-0.3..0.3),
                        rng.random_range(-0.3..0.3),
                        0.1,
                    );
                CartesianMove::circular(&model, index, &q0, &via, &target, &o)
            } else {
                CartesianMove::linear(&model, index, &q0, &target, &o)
            };
            match res {
                Ok(mv) => {
                    let mut ws = Workspace::new(&model);
                    let mut out = JointState::zeros(6);
                    for k in 0..=10 {
                        mv.eval(mv.duration() * k as f64 / 10.0, &mut ws, &mut out)
                            .unwrap();
                        assert!(out
                            .q
                            .iter()
                            .chain(&out.qd)
                            .chain(&out.qdd)
                            .all(|v| v.is_finite()));
                    }
                }
                Err(Error::Move { index: i, .. }) => assert_eq!(i, index),
                Err(e) => panic!("robot {r} move {index}: {e}"),
            }
        }
    }
}
