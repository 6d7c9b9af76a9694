//! Torque limits through the inverse dynamics and the tool-speed limit: every result resampled
//! at 1 kHz and at random times, the torque recomputed by soave-robot's RNEA with every term.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use soave_robot::{builtin, jacobian, rnea, Model};
use soave_topp::{
    parameterize, Error, JointPath, Limits, Options, Parameterization, TcpSpeed, Torque,
};
use soave_traj::interp::{cubic_spline_multi, SplineEnds};

fn spline(way: &[Vec<f64>]) -> JointPath {
    let t: Vec<f64> = (0..way[0].len())
        .map(|i| i as f64 / (way[0].len() - 1) as f64)
        .collect();
    let refs: Vec<&[f64]> = way.iter().map(Vec::as_slice).collect();
    let ends = SplineEnds::Clamped {
        start: 0.0,
        end: 0.0,
    };
    JointPath::new(&cubic_spline_multi(&t, &refs, &[ends]).unwrap()).unwrap()
}

fn random_path(rng: &mut ChaCha8Rng, dof: usize, points: usize, amp: f64) -> JointPath {
    let way: Vec<Vec<f64>> = (0..dof)
        .map(|_| (0..points).map(|_| rng.random_range(-amp..amp)).collect())
        .collect();
    spline(&way)
}

fn times(p: &Parameterization, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let t = p.duration();
    let k = (t * 1000.0).ceil() as usize;
    let mut out: Vec<f64> = (0..=k).map(|i| (i as f64 * 1e-3).min(t)).collect();
    out.extend((0..3000).map(|_| rng.random_range(0.0..=t)));
    out
}

/// Largest relative torque excess (0: within) and the largest |tau| / limit reached.
fn torque_excess(
    p: &Parameterization,
    m: &Model,
    lo: &[f64],
    hi: &[f64],
    ts: &[f64],
) -> (f64, f64) {
    let n = m.dof();
    let mut d = m.data();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut worst, mut reach) = (f64::NEG_INFINITY, 0.0f64);
    for &t in ts {
        p.eval_into(t, &mut q, &mut qd, &mut qdd);
        let tau = rnea(m, &mut d, &q, &qd, &qdd).unwrap();
        for j in 0..n {
            assert!(tau[j].is_finite(), "NaN torque at t = {t}");
            let r = (tau[j] / hi[j]).max(tau[j] / lo[j]);
            worst = worst.max(r - 1.0);
            reach = reach.max(r);
        }
    }
    (worst, reach)
}

#[test]
fn torque_limits_hold_between_grid_points_on_the_builtin_arms() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let mut binding = 0;
    for case in 0..8 {
        let name = if case % 2 == 0 { "puma560" } else { "ur5e" };
        let m = builtin(name).unwrap();
        let n = m.dof();
        let points = rng.random_range(5..12);
        let path = random_path(&mut rng, n, points, 1.2);
        let effort = m.effort_limits();
        // Tight enough that the torque binds, loose enough that gravity is held.
        let hi: Vec<f64> = effort
            .iter()
            .map(|e| e * rng.random_range(0.5..0.9))
            .collect();
        let lo: Vec<f64> = hi.iter().map(|h| -h * rng.random_range(0.6..1.0)).collect();
        let v = vec![3.0; n];
        let a = vec![20.0; n];
        let lim = Limits::symmetric(&v, &a)
            .unwrap()
            .with_torque(Torque::new(m.clone(), &lo, &hi, true).unwrap());
        let p = match parameterize(&path, &lim, &Options::default()) {
            Ok(p) => p,
            Err(Error::Infeasible { message }) if message.contains("below gravity") => continue,
            Err(e) => panic!("case {case}: {e}"),
        };
        let ts = times(&p, &mut rng);
        let (worst, reach) = torque_excess(&p, &m, &lo, &hi, &ts);
        assert!(worst <= 1e-9, "case {case} {name}: torque excess {worst:e}");
        let (tlo, thi) = p.torque_range().unwrap();
        for j in 0..n {
            assert!(thi[j] <= hi[j] * (1.0 + 1e-9) && tlo[j] >= lo[j] * (1.0 + 1e-9));
        }
        if reach > 0.999 {
            binding += 1;
        }
        // Without the torque limits the same path is faster (the limits bind).
        let free = parameterize(
            &path,
            &Limits::symmetric(&v, &a).unwrap(),
            &Options::default(),
        )
        .unwrap();
        assert!(free.duration() <= p.duration() * (1.0 + 1e-12));
    }
    assert!(
        binding >= 5,
        "the torque limits bound on only {binding} of 8 problems"
    );
}

#[test]
fn a_torque_limit_below_gravity_names_the_joint_and_the_place() {
    let m = builtin("puma560").unwrap();
    // The shoulder (joint 1) holds the arm out horizontally: gravity needs tens of N·m there.
    let way = vec![
        vec![0.0, 0.5],
        vec![0.0, 0.0],
        vec![0.0, 0.0],
        vec![0.0, 0.0],
        vec![0.0, 0.0],
        vec![0.0, 0.0],
    ];
    let path = spline(&way);
    let mut hi = m.effort_limits();
    hi[1] = 5.0;
    let lo: Vec<f64> = hi.iter().map(|h| -h).collect();
    let lim = Limits::symmetric(&[2.0; 6], &[5.0; 6])
        .unwrap()
        .with_torque(Torque::new(m, &lo, &hi, true).unwrap());
    let e = parameterize(&path, &lim, &Options::default()).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, Error::Infeasible { .. }), "{msg}");
    assert!(
        msg.contains("joint 1 is below gravity") && msg.contains("at s = 0.000000"),
        "{msg}"
    );
}

#[test]
fn bad_torque_limits_name_the_parameter() {
    let m = builtin("ur5e").unwrap();
    let e = Torque::new(m.clone(), &[-1.0; 5], &[1.0; 6], false).unwrap_err();
    assert!(e.to_string().contains("torque_lower"), "{e}");
    let e = Torque::symmetric(m.clone(), &[1.0, 1.0, 0.0, 1.0, 1.0, 1.0], false).unwrap_err();
    assert!(e.to_string().contains("torque[2] = 0"), "{e}");
    let e = TcpSpeed::new(m.clone(), f64::NAN).unwrap_err();
    assert!(e.to_string().contains("tcp_speed"), "{e}");
    let lim = Limits::symmetric(&[1.0; 3], &[1.0; 3])
        .unwrap()
        .with_torque(Torque::from_model(m, false).unwrap());
    let path = spline(&[vec![0.0, 1.0], vec![0.0, 1.0], vec![0.0, 1.0]]);
    let e = parameterize(&path, &lim, &Options::default()).unwrap_err();
    assert!(
        e.to_string().contains("torque: is for a robot of 6 joints"),
        "{e}"
    );
}

#[test]
fn the_tool_speed_limit_holds_between_grid_points() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let m = builtin("ur5e").unwrap();
    let mut d = m.data();
    for case in 0..4 {
        let path = random_path(&mut rng, 6, 8, 1.5);
        let vmax = 0.25 + 0.1 * case as f64;
        let kin = Limits::symmetric(&[3.0; 6], &[20.0; 6]).unwrap();
        let lim = kin
            .clone()
            .with_tcp_speed(TcpSpeed::new(m.clone(), vmax).unwrap());
        let p = parameterize(&path, &lim, &Options::default()).unwrap();
        let free = parameterize(&path, &kin, &Options::default()).unwrap();
        assert!(
            p.duration() > free.duration() * 1.01,
            "case {case}: the limit does not bind"
        );
        let ts = times(&p, &mut rng);
        let (mut q, mut qd, mut qdd) = (vec![0.0; 6], vec![0.0; 6], vec![0.0; 6]);
        let mut worst = 0.0f64;
        for &t in &ts {
            p.eval_into(t, &mut q, &mut qd, &mut qdd);
            let j = jacobian(&m, &mut d, &q).unwrap();
            let v = (j.fixed_rows::<3>(0) * soave_robot::nalgebra::DVector::from_column_slice(&qd))
                .norm();
            worst = worst.max(v / vmax);
        }
        assert!(worst <= 1.0 + 1e-9, "case {case}: tool speed {worst}");
        assert!(
            worst > 0.999,
            "case {case}: the limit is never reached ({worst})"
        );
        assert!(p.tcp_speed_peak().unwrap() <= vmax * (1.0 + 1e-9));
    }
}

/// Resamples `p`: every joint state, torque and tool speed finite, and within the limits.
fn check_all(p: &Parameterization, m: &Model, tau: &[f64], tcp: f64, rng: &mut ChaCha8Rng) {
    let n = m.dof();
    let lo: Vec<f64> = tau.iter().map(|t| -t).collect();
    let ts = times(p, rng);
    let (worst, _) = torque_excess(p, m, &lo, tau, &ts);
    assert!(worst <= 1e-9, "torque excess {worst:e}");
    let mut d = m.data();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for &t in &ts {
        p.eval_into(t, &mut q, &mut qd, &mut qdd);
        assert!(
            q.iter().chain(&qd).chain(&qdd).all(|v| v.is_finite()),
            "NaN at {t}"
        );
        let j = jacobian(m, &mut d, &q).unwrap();
        let v =
            (j.fixed_rows::<3>(0) * soave_robot::nalgebra::DVector::from_column_slice(&qd)).norm();
        assert!(v <= tcp * (1.0 + 1e-9), "tool speed {v} at {t}");
    }
}

#[test]
fn degenerate_paths_with_torque_and_tool_speed_give_a_result_or_a_clear_error() {
    let m = builtin("ur5e").unwrap();
    let tau: Vec<f64> = m.effort_limits().iter().map(|e| 0.5 * e).collect();
    let lim = Limits::symmetric(&[2.0; 6], &[8.0; 6])
        .unwrap()
        .with_torque(Torque::symmetric(m.clone(), &tau, true).unwrap())
        .with_tcp_speed(TcpSpeed::new(m.clone(), 0.5).unwrap());
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let o = Options::default();
    let base = [0.3, -1.2, 1.1, -1.4, 1.2, 0.4];
    // Duplicate waypoints (the spline stops and turns there).
    let way: Vec<Vec<f64>> = (0..6)
        .map(|j| vec![base[j], base[j] + 0.4, base[j] + 0.4, base[j] - 0.2])
        .collect();
    let p = parameterize(&spline(&way), &lim, &o).unwrap();
    check_all(&p, &m, &tau, 0.5, &mut rng);
    // A full reversal: out along a line and back (q' = 0 at the cusp, s = 0.5).
    let joints: Vec<soave_traj::PiecewisePolynomial> = (0..6)
        .map(|j| {
            let d = 0.3 * (j as f64 - 2.5);
            soave_traj::PiecewisePolynomial::new(
                vec![0.0, 1.0],
                3,
                vec![base[j], 4.0 * d, -4.0 * d],
            )
            .unwrap()
        })
        .collect();
    let cusp = JointPath::new(&joints).unwrap();
    let p = parameterize(&cusp, &lim, &o).unwrap();
    check_all(&p, &m, &tau, 0.5, &mut rng);
    // Through the wrist singularity (joint 4 through 0: joints 3 and 5 align) and the elbow's
    // (joint 2 through 0: the arm stretched).
    let way: Vec<Vec<f64>> = (0..6)
        .map(|j| match j {
            2 => vec![0.6, 0.0, -0.6],
            4 => vec![0.5, 0.0, -0.5],
            _ => vec![base[j], base[j] + 0.2, base[j] + 0.4],
        })
        .collect();
    let p = parameterize(&spline(&way), &lim, &o).unwrap();
    check_all(&p, &m, &tau, 0.5, &mut rng);
    // A path that does not move: the path velocity is unbounded, said so.
    let still: Vec<Vec<f64>> = (0..6).map(|j| vec![base[j]; 4]).collect();
    let e = parameterize(&spline(&still), &lim, &o).unwrap_err();
    assert!(e.to_string().contains("unbounded"), "{e}");
}
