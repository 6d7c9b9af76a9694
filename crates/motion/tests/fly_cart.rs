//! FLY_CART: a linear move flying into the next linear move through a rounded corner, timed as
//! one path: the TCP keeps its speed through the corner, stays within the distance of the
//! programmed corner, the joint velocities and the tool's angular velocity are continuous, and
//! outside the corners the TCP is on the programmed segments.

use soave_geom::PoseLimits;
use soave_motion::cartesian::CartesianOptions;
use soave_motion::{End, JointState, Motion, MoveOptions, Program, Workspace};
use soave_robot::nalgebra::{Rotation3, Vector3};
use soave_robot::Transform;

const Q0: [f64; 6] = [0.0, 0.6, -2.4, 0.0, 0.8, 0.0];

fn options(v: f64) -> CartesianOptions {
    CartesianOptions::new(PoseLimits {
        max_linear_velocity: v,
        max_linear_acceleration: 1.5,
        max_angular_velocity: 1.0,
        max_angular_acceleration: 4.0,
    })
}

fn moved(p: &Transform, d: [f64; 3], turn: [f64; 3]) -> Transform {
    let mut q = *p;
    q.translation.vector += Vector3::from(d);
    q.rotation = Rotation3::new(Vector3::from(turn)) * q.rotation;
    q
}

/// Distance of `p` from the segment `a`-`b`.
fn off_segment(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let u = b - a;
    let x = ((p - a).dot(&u) / u.norm_squared()).clamp(0.0, 1.0);
    (p - (a + u * x)).norm()
}

struct Samples {
    t: Vec<f64>,
    p: Vec<Vector3<f64>>,
    v: Vec<Vector3<f64>>,
    w: Vec<Vector3<f64>>,
    qd: Vec<Vec<f64>>,
}

fn sample(m: &Motion, h: f64) -> Samples {
    let mut ws = Workspace::new(m.model());
    let mut s = JointState::zeros(6);
    let n = (m.duration() / h).ceil() as usize;
    let mut out = Samples {
        t: vec![],
        p: vec![],
        v: vec![],
        w: vec![],
        qd: vec![],
    };
    for k in 0..=n {
        let t = (k as f64 * h).min(m.duration());
        let (pose, tw) = m.tcp(t, &mut ws, &mut s).unwrap();
        out.t.push(t);
        out.p.push(pose.translation.vector);
        out.v.push(Vector3::new(tw[0], tw[1], tw[2]));
        out.w.push(Vector3::new(tw[3], tw[4], tw[5]));
        out.qd.push(s.qd.clone());
    }
    out
}

#[test]
fn a_rounded_corner_keeps_the_speed_and_the_distance() {
    let robot = soave_robot::builtin("puma560").unwrap();
    let start = soave_robot::tool_pose(&robot, &Q0).unwrap();
    let a = moved(&start, [0.0, 0.15, 0.0], [0.0, 0.0, 0.2]);
    let b = moved(&a, [0.0, 0.0, 0.12], [0.15, 0.0, 0.0]);
    let d = 0.02;
    let plan = |end: End| {
        let mut p = Program::new(&robot, &Q0).unwrap();
        assert_eq!(p.linear_to(&a, &options(0.1), end).unwrap(), 0);
        assert_eq!(p.linear_to(&b, &options(0.1), End::Fine).unwrap(), 1);
        (p.plan().unwrap(), p.current().to_vec())
    };
    let (m, q_end) = plan(End::FlyCartesian { distance: d });
    let (stops, _) = plan(End::Fine);
    assert!(m.duration() < stops.duration());
    assert!(m.certificate().holds(1e-9), "{:?}", m.certificate());
    let mv = m.moves();
    assert_eq!(mv.len(), 2);
    assert_eq!((mv[0].kind, mv[1].kind), ("linear", "linear"));
    assert!((mv[0].end - mv[1].start).abs() < 1e-12 && mv[1].end == m.duration());
    let bl = m.blends();
    assert_eq!(bl.len(), 1);
    assert_eq!(bl[0].from, 0);
    assert!(bl[0].start < mv[0].end && mv[0].end < bl[0].end);
    // the end joints reach b
    let end = soave_robot::tool_pose(&robot, &q_end).unwrap();
    assert!((end.translation.vector - b.translation.vector).norm() < 1e-9);
    assert!((end.rotation.matrix() - b.rotation.matrix()).norm() < 1e-9);

    let h = 1e-4;
    let s = sample(&m, h);
    let (pa, p0, pb) = (
        a.translation.vector,
        start.translation.vector,
        b.translation.vector,
    );
    let (mut worst, mut lo, mut hi) = (0.0f64, f64::INFINITY, 0.0f64);
    for k in 0..s.t.len() {
        let t = s.t[k];
        if t >= bl[0].start && t <= bl[0].end {
            worst = worst.max((s.p[k] - pa).norm());
            lo = lo.min(s.v[k].norm());
            hi = hi.max(s.v[k].norm());
        } else {
            // outside the corner: on the programmed segments
            let off = off_segment(&s.p[k], &p0, &pa).min(off_segment(&s.p[k], &pa, &pb));
            assert!(off < 1e-9, "t = {t}: {off:e} m off the segments");
        }
    }
    assert!(worst <= d * (1.0 + 1e-9), "{worst}");
    assert!(worst > 0.99 * d, "{worst}");
    // constant speed through the corner: the programmed 0.1 m/s (the cruise reaches the zone)
    assert!((hi - lo) < 1e-9 && (hi - 0.1).abs() < 1e-9, "{lo} .. {hi}");
    // joint velocities and the tool's angular velocity continuous: steps of at most the peak
    // acceleration times the sample spacing
    let c = m.certificate();
    for k in 1..s.t.len() {
        for j in 0..6 {
            let step = (s.qd[k][j] - s.qd[k - 1][j]).abs();
            assert!(
                step <= 1.01 * c.peak_acceleration[j] * h + 1e-12,
                "joint {j} at {}: {step}",
                s.t[k]
            );
        }
        assert!((s.w[k] - s.w[k - 1]).norm() < 4.0 * 1.01 * h + 1e-12);
    }
}

#[test]
fn chains_of_three_moves_and_fallbacks() {
    let robot = soave_robot::builtin("puma560").unwrap();
    let start = soave_robot::tool_pose(&robot, &Q0).unwrap();
    let a = moved(&start, [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]);
    let b = moved(&a, [0.0, 0.0, 0.03], [0.0, 0.0, 0.0]); // short: the zones are halved
    let c = moved(&b, [0.0, -0.08, 0.02], [0.0, 0.1, 0.0]);
    let plan = |last: End| {
        let mut p = Program::new(&robot, &Q0).unwrap();
        p.linear_to(&a, &options(0.05), End::FlyCartesian { distance: 0.03 })
            .unwrap();
        p.linear_to(&b, &options(0.08), End::FlyCartesian { distance: 0.01 })
            .unwrap();
        p.linear_to(&c, &options(0.05), last).unwrap();
        // into a joint move: as FlyDistance (a joint-space blend within the distance)
        p.joint_to(&[0.3, 0.5, -2.2, 0.2, 0.6, 0.3], &MoveOptions::default())
            .unwrap();
        p.plan().unwrap()
    };
    let m = plan(End::FlyCartesian { distance: 0.01 });
    let same = plan(End::FlyDistance { distance: 0.01 });
    assert_eq!(m.duration(), same.duration());
    assert_eq!(m.blends(), same.blends());
    assert!(m.certificate().holds(1e-9));
    let bl = m.blends();
    // the two rounded corners (the planner declines the joint-space blend into the joint move
    // here, with FlyDistance too: it would not save time)
    assert_eq!(
        bl.iter().map(|b| b.from).take(2).collect::<Vec<_>>(),
        [0, 1]
    );
    let s = sample(&m, 1e-4);
    for (k, corner, zone) in [
        (0, a.translation.vector, 0.015), // half of the 3 cm segment
        (1, b.translation.vector, 0.01),
    ] {
        let (mut worst, mut lo, mut hi) = (0.0f64, f64::INFINITY, 0.0f64);
        for i in 0..s.t.len() {
            if s.t[i] >= bl[k].start && s.t[i] <= bl[k].end {
                worst = worst.max((s.p[i] - corner).norm());
                lo = lo.min(s.v[i].norm());
                hi = hi.max(s.v[i].norm());
            }
        }
        assert!(
            worst <= zone * (1.0 + 1e-9) && worst > 0.99 * zone,
            "corner {k}: {worst}"
        );
        // one speed through the corner, at most the tightest of the moves' speeds (0.05 m/s;
        // here lower: the rotational acceleration bound in the tight arcs sets it)
        assert!(
            hi - lo < 1e-9 && hi <= 0.05 + 1e-12,
            "corner {k}: {lo} .. {hi}"
        );
    }
    // bad distance
    let mut p = Program::new(&robot, &Q0).unwrap();
    let e = p
        .linear_to(&a, &options(0.1), End::FlyCartesian { distance: f64::NAN })
        .unwrap_err()
        .to_string();
    assert!(e.contains("fly distance"), "{e}");
}

#[test]
fn a_chain_slowed_for_torque_is_slowed_as_one() {
    let puma = soave_robot::builtin("puma560").unwrap();
    let start = soave_robot::tool_pose(&puma, &Q0).unwrap();
    let a = moved(&start, [0.0, 0.15, 0.0], [0.0, 0.0, 0.2]);
    let b = moved(&a, [0.0, 0.0, 0.12], [0.15, 0.0, 0.0]);
    let plan = |m: &soave_robot::Model| {
        let mut p = Program::new(m, &Q0).unwrap();
        let mut o = options(0.4);
        o.limits.max_linear_acceleration = 6.0;
        p.linear_to(&a, &o, End::FlyCartesian { distance: 0.02 })
            .unwrap();
        p.linear_to(&b, &o, End::Fine).unwrap();
        p.plan().unwrap()
    };
    let free = plan(&puma);
    assert!(free.slowed().iter().all(|s| s.for_torque == 1.0));
    // joint 2 gets gravity and friction plus half of the rest of what it needs
    let c = free.certificate();
    let mut data = puma.data();
    let mut ws = Workspace::new(&puma);
    let mut st = JointState::zeros(6);
    let mut statics: f64 = 0.0;
    let n = 400;
    for k in 0..=n {
        free.eval(
            free.duration() * f64::from(k) / f64::from(n),
            &mut ws,
            &mut st,
        )
        .unwrap();
        let g = soave_robot::gravity_torques(&puma, &mut data, &st.q).unwrap()[2];
        statics = statics.max(g.abs() + puma.joints()[2].friction.coulomb_positive.abs());
    }
    assert!(
        c.torque_reached[2] > statics + 0.5,
        "{} {statics}",
        c.torque_reached[2]
    );
    let mut m = puma.clone();
    m.joints_mut()[2].limits.effort = statics + 0.5 * (c.torque_reached[2] - statics);
    let slow = plan(&m);
    assert!(slow.certificate().holds(1e-12));
    let s = slow.slowed();
    assert_eq!(s.len(), 2, "{s:?}");
    assert_eq!(s[0].for_torque, s[1].for_torque);
    assert!(s[0].for_torque > 1.0 && s[0].reason().contains("torque, joint 2"));
    // still one speed through the corner, and continuous joint velocities
    let bl = slow.blends();
    assert_eq!(bl.len(), 1);
    let smp = sample(&slow, 1e-4);
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for k in 0..smp.t.len() {
        if smp.t[k] >= bl[0].start && smp.t[k] <= bl[0].end {
            lo = lo.min(smp.v[k].norm());
            hi = hi.max(smp.v[k].norm());
        }
        if k > 0 {
            for j in 0..6 {
                let step = (smp.qd[k][j] - smp.qd[k - 1][j]).abs();
                assert!(step <= 1.01 * slow.certificate().peak_acceleration[j] * 1e-4 + 1e-12);
            }
        }
    }
    assert!(hi - lo < 1e-9, "{lo} .. {hi}");
}
