//! Time-optimal linear and circular moves (`TimeOptimal::linear` / `::circular`): the joint path
//! fitted to the move's IK stays within its tolerance of the true line or arc, every joint,
//! torque and tool-speed limit holds when the result is resampled at 1 kHz and at random times
//! (and stays within the peaks the parameterization certifies), and the timing is no slower
//! than the uniform Cartesian move the motion layer plans for the same move and limits.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use soave_geom::PoseLimits;
use soave_motion::cartesian::{CartesianMove, CartesianOptions};
use soave_motion::{CartesianTopp, End, Program, Segment, TimeOptimal};
use soave_robot::nalgebra::{Rotation3, Translation3, Vector3};
use soave_robot::{builtin, forward_kinematics, jacobian, pose_error, rnea, Model, Transform};
use soave_topp::Parameterization;
use std::sync::Arc;

/// A 6R arm in URDF with offsets everywhere (no closed-form IK: Newton's method) and masses;
/// its base joint's effort limit is the token `EFFORT1` (100 N·m here).
const ARM6_URDF: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../tests/python/data/arm6m.urdf"
));

const TOL: f64 = 1e-5;
const REL: f64 = 1e-9;

fn arm6() -> Model {
    let mut m = Model::from_urdf_str(&ARM6_URDF.replace("EFFORT1", "100"), None).unwrap();
    // URDF gives no acceleration limits: the same ones for both timings
    for (j, a) in m
        .joints_mut()
        .iter_mut()
        .zip([6.0, 6.0, 8.0, 10.0, 10.0, 12.0])
    {
        j.limits.acceleration = a;
    }
    m
}

/// A move: start joints and target (and via point for an arc).
struct Case {
    name: &'static str,
    model: Arc<Model>,
    q0: [f64; 6],
    via: Option<Vector3<f64>>,
    target: Transform,
    options: CartesianOptions,
}

fn pose_of(model: &Model, q: &[f64]) -> Transform {
    let mut d = model.data();
    forward_kinematics(model, &mut d, q).unwrap()
}

fn shifted(p: &Transform, by: [f64; 3], axis: [f64; 3], angle: f64) -> Transform {
    let r = Rotation3::from_axis_angle(
        &soave_robot::nalgebra::Unit::new_normalize(Vector3::from(axis)),
        angle,
    );
    Transform::from_parts(
        Translation3::from(p.translation.vector + Vector3::from(by)),
        r * p.rotation,
    )
}

fn options(v: f64, a: f64) -> CartesianOptions {
    CartesianOptions::new(PoseLimits {
        max_linear_velocity: v,
        max_linear_acceleration: a,
        max_angular_velocity: 3.0,
        max_angular_acceleration: 10.0,
    })
}

fn cases(model: &Arc<Model>, name: &'static str, q0: [f64; 6], v: f64, a: f64) -> [Case; 2] {
    let p0 = pose_of(model, &q0);
    let c = p0.translation.vector;
    [
        Case {
            name,
            model: Arc::clone(model),
            q0,
            via: None,
            target: shifted(&p0, [-0.12, 0.15, -0.1], [0.3, -0.2, 1.0], 0.35),
            options: options(v, a),
        },
        Case {
            name,
            model: Arc::clone(model),
            q0,
            via: Some(c + Vector3::new(-0.06, 0.10, -0.04)),
            target: shifted(&p0, [-0.15, 0.03, -0.12], [1.0, 0.2, 0.1], -0.25),
            options: options(v, a),
        },
    ]
}

fn puma_cases(v: f64, a: f64) -> [Case; 2] {
    let m = Arc::new(builtin("puma560").unwrap());
    cases(&m, "puma560", [0.0, 0.8, -0.8, 0.0, 0.5, 0.0], v, a)
}

fn urdf_cases(v: f64, a: f64) -> [Case; 2] {
    let m = Arc::new(arm6());
    cases(&m, "arm6m", [0.3, 0.5, 0.9, 0.4, 0.6, 0.2], v, a)
}

impl Case {
    fn kind(&self) -> &'static str {
        if self.via.is_some() {
            "circular"
        } else {
            "linear"
        }
    }
    fn planned(&self) -> CartesianMove {
        match &self.via {
            None => CartesianMove::linear(&self.model, 0, &self.q0, &self.target, &self.options),
            Some(v) => {
                CartesianMove::circular(&self.model, 0, &self.q0, v, &self.target, &self.options)
            }
        }
        .unwrap()
    }
    fn topp(&self, topp: &CartesianTopp) -> soave_motion::Result<TimeOptimal> {
        match &self.via {
            None => {
                TimeOptimal::linear(&self.model, 0, &self.q0, &self.target, &self.options, topp)
            }
            Some(v) => TimeOptimal::circular(
                &self.model,
                0,
                &self.q0,
                v,
                &self.target,
                &self.options,
                topp,
            ),
        }
    }
    /// The uniform Cartesian move as the motion layer plans it today (slowed for the joint
    /// and torque limits by the program's certificate), its duration.
    fn uniform(&self) -> f64 {
        let mut p = Program::with_shared_model(Arc::clone(&self.model), &self.q0).unwrap();
        match &self.via {
            None => p.linear_to(&self.target, &self.options, End::Fine),
            Some(v) => p.circular_to(v, &self.target, &self.options, End::Fine),
        }
        .unwrap();
        let m = p.plan().unwrap();
        assert!(m.certificate().holds(1e-9), "{m:?}");
        m.duration()
    }
    /// The TOPP segment planned in a program: its certified duration.
    fn in_program(&self, seg: TimeOptimal) -> f64 {
        let mut p = Program::with_shared_model(Arc::clone(&self.model), &self.q0).unwrap();
        p.push(Box::new(seg), End::Fine).unwrap();
        let m = p.plan().unwrap();
        assert!(
            m.certificate().holds(1e-9),
            "{}: {:?}",
            self.name,
            m.certificate()
        );
        m.duration()
    }
}

/// The true pose at path fraction `sigma`: the planned move's own, by bisection on its clock.
fn true_pose(mv: &CartesianMove, sigma: f64) -> Transform {
    let (mut lo, mut hi) = (0.0, mv.duration());
    for _ in 0..80 {
        let m = 0.5 * (lo + hi);
        if mv.tcp(m).fraction < sigma {
            lo = m;
        } else {
            hi = m;
        }
    }
    mv.tcp(0.5 * (lo + hi)).pose()
}

/// Times at 1 kHz and 2000 random times.
fn dense_times(d: f64, seed: u64) -> Vec<f64> {
    let mut ts: Vec<f64> = (0..=(d * 1000.0).ceil() as usize)
        .map(|k| (k as f64 * 1e-3).min(d))
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    ts.extend((0..2000).map(|_| rng.random::<f64>() * d));
    ts
}

/// What the dense check found: the largest deviations from the line/arc and the peaks.
#[derive(Debug)]
struct Found {
    geometric: f64,
    pose: f64,
    angle: f64,
    v_ratio: f64,
    a_ratio: f64,
    tau_ratio: f64,
    tcp_ratio: f64,
    range_excess: f64,
}

/// Resamples `p` and checks every limit, the certified peaks, and the TCP against the true
/// line (or arc: centre and radius from the three points).
fn check(case: &Case, p: &Parameterization, tcp_speed: f64) -> Found {
    let m = &case.model;
    let mv = case.planned();
    let (v, a) = m.kinematic_limits().unwrap();
    let effort = m.effort_limits();
    let p0 = pose_of(m, &case.q0).translation.vector;
    let p1 = case.target.translation.vector;
    // the arc's centre and radius
    let arc = case.via.map(|pv| {
        let (u, w) = (pv - p0, p1 - p0);
        let n = u.cross(&w);
        let c = p0
            + (n.cross(&u) * w.norm_squared() + w.cross(&n) * u.norm_squared())
                / (2.0 * n.norm_squared());
        (c, (p0 - c).norm(), n.normalize())
    });
    let vpk = p.velocity_peaks();
    let apk = p.acceleration_peaks();
    let (tlo, thi) = p.torque_range().expect("torque limits given");
    let cpk = p.tcp_speed_peak().expect("a tool-speed limit given");
    let mut d = m.data();
    let (mut q, mut qd, mut qdd) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    let mut f = Found {
        geometric: 0.0,
        pose: 0.0,
        angle: 0.0,
        v_ratio: 0.0,
        a_ratio: 0.0,
        tau_ratio: 0.0,
        tcp_ratio: 0.0,
        range_excess: 0.0,
    };
    for t in dense_times(p.duration(), 7) {
        let (sigma, _, _) = p.path_state(t);
        p.eval_into(t, &mut q, &mut qd, &mut qdd);
        let x = forward_kinematics(m, &mut d, &q).unwrap();
        let pos = x.translation.vector;
        let geo = match arc {
            None => {
                // on the line at the fraction: p0 + sigma (p1 - p0)
                (pos - (p0 + (p1 - p0) * sigma)).norm()
            }
            Some((c, r, n)) => {
                let off = (pos - c).dot(&n);
                let inplane = (pos - c) - n * off;
                off.hypot(inplane.norm() - r)
            }
        };
        f.geometric = f.geometric.max(geo);
        let (dp, dr) = pose_error(&true_pose(&mv, sigma), &x);
        f.pose = f.pose.max(dp);
        f.angle = f.angle.max(dr);
        let tau = rnea(m, &mut d, &q, &qd, &qdd).unwrap().to_vec();
        let jac = jacobian(m, &mut d, &q).unwrap();
        let mut vt = Vector3::zeros();
        for j in 0..6 {
            vt += Vector3::new(jac[(0, j)], jac[(1, j)], jac[(2, j)]) * qd[j];
            assert!(
                qd[j].abs() <= v[j] * (1.0 + REL),
                "{} {}: joint {j} velocity {} > {}",
                case.name,
                case.kind(),
                qd[j],
                v[j]
            );
            assert!(
                qd[j].abs() <= vpk[j] * (1.0 + REL) + 1e-12,
                "{}: velocity above its certified peak",
                case.name
            );
            assert!(
                qdd[j].abs() <= a[j] * (1.0 + REL),
                "{} {}: joint {j} acceleration {} > {}",
                case.name,
                case.kind(),
                qdd[j],
                a[j]
            );
            assert!(
                qdd[j].abs() <= apk[j] * (1.0 + REL) + 1e-12,
                "{}: acceleration above its certified peak",
                case.name
            );
            assert!(
                tau[j].abs() <= effort[j] * (1.0 + REL),
                "{} {}: joint {j} torque {} > {} at t = {t}",
                case.name,
                case.kind(),
                tau[j],
                effort[j]
            );
            // soave-topp certifies the torque near its limits; the range it reports elsewhere
            // comes from its grid samples: recorded, and held to 1e-4 of the effort
            let ex = ((tau[j] - thi[j]).max(tlo[j] - tau[j]) / effort[j]).max(0.0);
            f.range_excess = f.range_excess.max(ex);
            f.v_ratio = f.v_ratio.max(qd[j].abs() / v[j]);
            f.a_ratio = f.a_ratio.max(qdd[j].abs() / a[j]);
            f.tau_ratio = f.tau_ratio.max(tau[j].abs() / effort[j]);
        }
        let s = vt.norm();
        assert!(
            s <= tcp_speed * (1.0 + REL),
            "{}: TCP speed {s} > {tcp_speed}",
            case.name
        );
        assert!(
            s <= cpk * (1.0 + REL) + 1e-12,
            "{}: TCP speed above its certified peak",
            case.name
        );
        f.tcp_ratio = f.tcp_ratio.max(s / tcp_speed);
    }
    assert!(
        f.range_excess <= 1e-4,
        "{} {}: torque outside its reported range by {:.2e} of the effort",
        case.name,
        case.kind(),
        f.range_excess
    );
    f
}

#[test]
fn linear_and_circular_moves_stay_on_the_path_within_every_limit_and_beat_the_uniform_move() {
    for case in puma_cases(0.5, 1.0).into_iter().chain(urdf_cases(0.5, 1.0)) {
        let seg = case.topp(&CartesianTopp::default()).unwrap();
        let fit = *seg.fit().expect("a Cartesian fit");
        assert!(fit.position_deviation <= 0.5 * TOL && fit.orientation_deviation <= 0.5 * TOL);
        let found = check(&case, seg.parameterization(), 0.5);
        assert!(
            found.geometric <= TOL,
            "{} {}: {found:?}",
            case.name,
            case.kind()
        );
        assert!(
            found.pose <= TOL && found.angle <= TOL,
            "{} {}: {found:?}",
            case.name,
            case.kind()
        );
        let t_topp = seg.duration();
        let t_prog = case.in_program(seg);
        let t_uniform = case.uniform();
        eprintln!(
            "{} {}: {} knots, deviation {:.2e} m / {:.2e} rad (dense: {:.2e} m from the {}, {:.2e} m / {:.2e} rad from the move's pose); TOPP {t_topp:.4} s (in a program {t_prog:.4} s), uniform {t_uniform:.4} s; peaks v {:.4} a {:.4} torque {:.4} tcp {:.4}; torque beyond its reported range {:.1e}",
            case.name,
            case.kind(),
            fit.knots,
            fit.position_deviation,
            fit.orientation_deviation,
            found.geometric,
            if case.via.is_some() { "arc" } else { "line" },
            found.pose,
            found.angle,
            found.v_ratio,
            found.a_ratio,
            found.tau_ratio,
            found.tcp_ratio,
            found.range_excess
        );
        assert!(
            t_prog <= t_uniform * (1.0 + 1e-9),
            "{} {}: TOPP {t_prog} vs uniform {t_uniform}",
            case.name,
            case.kind()
        );
        // the TCP speed limit (0.5 m/s) binds somewhere
        assert!(
            found.tcp_ratio > 0.99
                || found.v_ratio > 0.99
                || found.a_ratio > 0.99
                || found.tau_ratio > 0.99,
            "{found:?}"
        );
    }
}

#[test]
fn where_joint_and_torque_limits_bind_topp_is_faster_than_uniform_scaling() {
    // a fast programmed speed: the uniform move is slowed as a whole for its tightest joint
    for case in puma_cases(3.0, 20.0)
        .into_iter()
        .chain(urdf_cases(3.0, 20.0))
    {
        let mv = case.planned();
        let seg = case.topp(&CartesianTopp::default()).unwrap();
        let found = check(&case, seg.parameterization(), 3.0);
        let t_prog = case.in_program(seg);
        let t_uniform = case.uniform();
        eprintln!(
            "{} {} at 3 m/s: uniform slowed {:.3}x by {:?}: {t_uniform:.4} s; TOPP {t_prog:.4} s ({:.1} % faster); peaks v {:.4} a {:.4} torque {:.4} tcp {:.4}",
            case.name,
            case.kind(),
            mv.slowdown(),
            mv.report().slowed_by,
            100.0 * (1.0 - t_prog / t_uniform),
            found.v_ratio,
            found.a_ratio,
            found.tau_ratio,
            found.tcp_ratio
        );
        assert!(
            mv.slowdown() > 1.0,
            "the uniform move is slowed for the joints"
        );
        assert!(
            t_prog < 0.97 * t_uniform,
            "{} {}: TOPP {t_prog} vs uniform {t_uniform}",
            case.name,
            case.kind()
        );
    }
    // effort limits of the PUMA's shoulder and elbow lowered to 1.5 x the largest gravity
    // torque along the line (plus 2 N·m): the torque binds
    {
        let k = 0;
        let mut m = builtin("puma560").unwrap();
        let base = &puma_cases(3.0, 20.0)[k];
        let mv = base.planned();
        let mut g = [0.0f64; 6];
        let mut d = m.data();
        let mut st = soave_motion::JointState::zeros(6);
        let mut ws = soave_motion::Workspace::new(&m);
        for i in 0..=200 {
            mv.eval(mv.duration() * f64::from(i) / 200.0, &mut ws, &mut st)
                .unwrap();
            let tau = rnea(&m, &mut d, &st.q, &[0.0; 6], &[0.0; 6]).unwrap();
            for j in 0..6 {
                g[j] = g[j].max(tau[j].abs());
            }
        }
        for j in [1, 2] {
            m.joints_mut()[j].limits.effort = 1.5 * g[j] + 2.0;
        }
        let m = Arc::new(m);
        let case = cases(
            &m,
            "puma560 (low effort)",
            [0.0, 0.8, -0.8, 0.0, 0.5, 0.0],
            3.0,
            20.0,
        )
        .into_iter()
        .nth(k)
        .unwrap();
        let seg = case.topp(&CartesianTopp::default()).unwrap();
        let found = check(&case, seg.parameterization(), 3.0);
        let t_prog = case.in_program(seg);
        let t_uniform = case.uniform();
        let free = base.in_program(base.topp(&CartesianTopp::default()).unwrap());
        eprintln!(
            "{} {}: effort of joints 1, 2 {:.2}, {:.2} N·m: uniform {t_uniform:.4} s; TOPP {t_prog:.4} s ({:.1} % faster; {free:.4} s with the full effort); peak torque {:.4} of the effort",
            case.name,
            case.kind(),
            m.joints()[1].limits.effort,
            m.joints()[2].limits.effort,
            100.0 * (1.0 - t_prog / t_uniform),
            found.tau_ratio
        );
        assert!(found.tau_ratio > 0.99, "the torque binds: {found:?}");
        assert!(t_prog > free, "the torque limit costs time");
        assert!(
            t_prog < t_uniform,
            "{} {}: TOPP {t_prog} vs uniform {t_uniform}",
            case.name,
            case.kind()
        );
    }
}

#[test]
fn a_fit_that_cannot_meet_its_tolerance_and_bad_options_are_clear_errors() {
    let case = &puma_cases(0.5, 1.0)[1];
    let topp = CartesianTopp {
        tolerance: 1e-14,
        max_knots: 40,
        ..CartesianTopp::default()
    };
    let e = case.topp(&topp).unwrap_err().to_string();
    assert!(
        e.starts_with("move 0: ")
            && e.contains("circular move")
            && e.contains("max_knots = 40")
            && e.contains("fraction"),
        "{e}"
    );
    for (topp, name) in [
        (
            CartesianTopp {
                tolerance: 0.0,
                ..CartesianTopp::default()
            },
            "invalid tolerance = 0",
        ),
        (
            CartesianTopp {
                angular_tolerance: f64::NAN,
                ..CartesianTopp::default()
            },
            "invalid angular_tolerance = NaN",
        ),
        (
            CartesianTopp {
                max_knots: 1,
                ..CartesianTopp::default()
            },
            "invalid max_knots = 1",
        ),
        (
            CartesianTopp {
                tcp_speed: Some(-1.0),
                ..CartesianTopp::default()
            },
            "tcp_speed",
        ),
    ] {
        let e = case.topp(&topp).unwrap_err().to_string();
        assert!(e.contains(name), "{e}");
    }
    // start and target coincide: nothing to time
    let here = pose_of(&case.model, &case.q0);
    let e = TimeOptimal::linear(
        &case.model,
        3,
        &case.q0,
        &here,
        &case.options,
        &CartesianTopp::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("move 3: ") && e.contains("does not move"),
        "{e}"
    );
}

#[test]
fn a_singular_or_unreachable_path_names_the_move_and_the_place() {
    let m = Arc::new(builtin("puma560").unwrap());
    let q0 = [0.0, 0.8, -0.8, 0.0, 0.5, 0.0];
    let p0 = pose_of(&m, &q0);
    // far out of reach
    let far = shifted(&p0, [3.0, 0.0, 0.0], [0.0, 0.0, 1.0], 0.0);
    let e = TimeOptimal::linear(
        &m,
        2,
        &q0,
        &far,
        &options(0.5, 1.0),
        &CartesianTopp::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("move 2: ") && e.contains("the target is unreachable"),
        "{e}"
    );
    // through the wrist singularity (q5 = 0): a line whose IK turns the wrist through it
    let qs = [0.0, 0.8, -0.8, 0.0, 0.3, 0.0];
    let ps = pose_of(&m, &qs);
    let mut qb = qs;
    qb[4] = -0.3;
    let through = pose_of(&m, &qb);
    let target = Transform::from_parts(
        Translation3::from(ps.translation.vector + Vector3::new(0.0, 0.0, 0.001)),
        through.rotation,
    );
    let e = TimeOptimal::linear(
        &m,
        1,
        &qs,
        &target,
        &options(0.5, 1.0),
        &CartesianTopp::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("move 1: ") && e.contains("fraction"), "{e}");
    eprintln!("{e}");
}

#[test]
fn a_turn_in_place_and_a_path_relative_line_are_timed_too() {
    let m = Arc::new(builtin("puma560").unwrap());
    let q0 = [0.0, 0.8, -0.8, 0.0, 0.5, 0.0];
    let p0 = pose_of(&m, &q0);
    // the TCP stays, the tool turns by 0.5 rad: the path fraction is the angle's
    let turn = shifted(&p0, [0.0; 3], [0.2, 1.0, 0.3], 0.5);
    let seg = TimeOptimal::linear(
        &m,
        0,
        &q0,
        &turn,
        &options(0.5, 1.0),
        &CartesianTopp::default(),
    )
    .unwrap();
    let fit = *seg.fit().unwrap();
    let p = seg.parameterization();
    let mut d = m.data();
    let (mut q, mut qd, mut qdd) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    let mut off = 0.0f64;
    for t in dense_times(p.duration(), 3) {
        p.eval_into(t, &mut q, &mut qd, &mut qdd);
        let x = forward_kinematics(&m, &mut d, &q).unwrap();
        off = off.max((x.translation.vector - p0.translation.vector).norm());
    }
    p.eval_into(p.duration(), &mut q, &mut qd, &mut qdd);
    let (dp, dr) = pose_error(&forward_kinematics(&m, &mut d, &q).unwrap(), &turn);
    eprintln!(
        "turn in place: {:.4} s, {} knots, TCP off its point by {off:.2e} m, end {dp:.1e} m / {dr:.1e} rad",
        p.duration(),
        fit.knots
    );
    assert!(off <= TOL && dp < 1e-9 && dr < 1e-9, "{off} {dp} {dr}");
    // a line with the tool turning by arc length about a fixed tool axis (RS_TRAJ)
    let mut o = options(0.5, 1.0);
    o.orientation = soave_motion::cartesian::OrientationMode::PathRelative;
    let case = Case {
        name: "puma560 path-relative",
        model: Arc::clone(&m),
        q0,
        via: None,
        target: shifted(&p0, [-0.12, 0.15, -0.1], [0.3, -0.2, 1.0], 0.35),
        options: o,
    };
    let seg = case.topp(&CartesianTopp::default()).unwrap();
    let found = check(&case, seg.parameterization(), 0.5);
    eprintln!("{}: {found:?}", case.name);
    assert!(
        found.geometric <= TOL && found.pose <= TOL && found.angle <= TOL,
        "{found:?}"
    );
}
