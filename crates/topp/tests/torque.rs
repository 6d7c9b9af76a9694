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

/// Issue 12 (friction): a PUMA 560 spline whose base joint's Coulomb friction (27.2 N·m when
/// moving backward) nearly fills its torque limit. The viscous term's linear bounds touch
/// where the previous solution went (the first from a solve without it, 30-60 % faster): their
/// overestimate at low speed closed the backward pass on feasible problems ("the path velocity
/// ... needed at s = ... cannot be reached"). Every scale of the limits whose gravity and
/// Coulomb friction stay inside must solve, hold every limit resampled (torque by the RNEA
/// with friction) and be no faster than a looser scale; past it the error names the joint,
/// the Coulomb friction and the limit.
#[test]
fn friction_near_the_torque_limits_solves_every_feasible_scale_and_names_the_infeasible_one() {
    let m = builtin("puma560").unwrap();
    let n = m.dof();
    let mut rng = ChaCha8Rng::seed_from_u64(1012);
    let path = random_path(&mut rng, n, 7, 1.2);
    let mut d = m.data();
    let (mut q, mut d1, mut d2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    // Gravity plus Coulomb friction along the path, per joint and side (the low-speed need).
    let (mut need_hi, mut need_lo) = (vec![0.0f64; n], vec![0.0f64; n]);
    for k in 0..=2000 {
        let s = k as f64 / 2000.0;
        path.eval_into(s, &mut q, &mut d1, &mut d2);
        let g = soave_robot::gravity_torques(&m, &mut d, &q)
            .unwrap()
            .to_vec();
        for j in 0..n {
            let c = g[j] + m.joints()[j].friction.coulomb(d1[j]);
            need_hi[j] = need_hi[j].max(c);
            need_lo[j] = need_lo[j].min(c);
        }
    }
    let effort = m.effort_limits();
    let tau: Vec<f64> = (0..n)
        .map(|j| need_hi[j].max(-need_lo[j]) + 0.08 * effort[j].min(60.0))
        .collect();
    let v: Vec<f64> = (0..n).map(|_| rng.random_range(1.0..3.0)).collect();
    let a: Vec<f64> = (0..n).map(|_| rng.random_range(5.0..20.0)).collect();
    let solve = |f: f64| {
        let hi: Vec<f64> = tau.iter().map(|t| t * f).collect();
        let lo: Vec<f64> = hi.iter().map(|h| -h).collect();
        let lim = Limits::symmetric(&v, &a)
            .unwrap()
            .with_torque(Torque::new(m.clone(), &lo, &hi, true).unwrap());
        (parameterize(&path, &lim, &Options::default()), lo, hi)
    };
    // The scale at which gravity plus Coulomb friction meets a limit.
    let edge = (0..n)
        .map(|j| need_hi[j].max(-need_lo[j]) / tau[j])
        .fold(0.0f64, f64::max);
    assert!(edge > 0.8 && edge < 0.97, "edge {edge}");
    let mut last = 0.0f64;
    let mut solved = 0;
    // Down to 1.003 of the edge, where the viscous term may take only 0.3 % of the limit and the
    // motion is many times slower than the friction-free one.
    for f in [1.0, 0.98, 0.96, 0.94, 0.92, 0.9, edge * 1.01, edge * 1.003] {
        if f <= edge {
            continue;
        }
        let (p, lo, hi) = solve(f);
        let p = p.unwrap_or_else(|e| panic!("scale {f} (gravity + Coulomb at {edge:.4}): {e}"));
        let ts = times(&p, &mut rng);
        let (worst, _) = torque_excess(&p, &m, &lo, &hi, &ts);
        assert!(worst <= 1e-9, "scale {f}: torque excess {worst:e}");
        let (mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n]);
        for &t in &ts {
            p.eval_into(t, &mut q, &mut qd, &mut qdd);
            for j in 0..n {
                assert!(
                    qd[j].abs() <= v[j] * (1.0 + 1e-9),
                    "scale {f}: velocity at t = {t}"
                );
                assert!(
                    qdd[j].abs() <= a[j] * (1.0 + 1e-9),
                    "scale {f}: acceleration at {t}"
                );
            }
        }
        assert!(
            p.duration() >= last * (1.0 - 1e-9),
            "scale {f}: {} s, faster than {last} s at a looser scale",
            p.duration()
        );
        println!("scale {f}: {:.6} s in {} rounds", p.duration(), p.rounds());
        last = p.duration();
        solved += 1;
    }
    assert!(solved >= 5, "only {solved} scales above the edge {edge:.4}");
    let (e, _, _) = solve(edge * 0.97);
    let msg = e.unwrap_err().to_string();
    assert!(
        msg.contains("needs") && msg.contains("Coulomb") && msg.contains("torque limit"),
        "{msg}"
    );
    assert!(!msg.contains("geometry"), "{msg}");
    println!("{msg}");
}

/// Issue 12 (diagnostics): a torque limit that gravity alone holds but gravity plus Coulomb
/// friction exceeds at the end of the path (the shoulder of a PUMA 560 coming to rest with
/// its arm out, its limit at 0.9 of the need) names the joint, the two terms, the place and
/// the limit, not "the path's geometry"; at 1.05 of the need the same move is timed.
#[test]
fn gravity_plus_coulomb_over_a_torque_limit_names_the_joint_the_terms_and_the_limit() {
    let m = builtin("puma560").unwrap();
    let mut d = m.data();
    let rest = [0.0; 6];
    let g = soave_robot::gravity_torques(&m, &mut d, &rest).unwrap()[1];
    // Move the shoulder so that its Coulomb friction adds to gravity on the way in.
    let dir = g.signum();
    let way = vec![
        vec![0.3, 0.0],
        vec![-0.5 * dir, 0.0],
        vec![0.0, 0.0],
        vec![0.0, 0.0],
        vec![0.0, 0.0],
        vec![0.0, 0.0],
    ];
    let path = spline(&way);
    let need = g + m.joints()[1].friction.coulomb(dir);
    assert!(need.abs() > g.abs() * 1.1, "{need} {g}");
    let limits = |k: f64| {
        let mut hi = m.effort_limits();
        let mut lo: Vec<f64> = hi.iter().map(|h| -h).collect();
        if dir > 0.0 {
            hi[1] = k * need;
        } else {
            lo[1] = k * need;
        }
        Limits::symmetric(&[2.0; 6], &[5.0; 6])
            .unwrap()
            .with_torque(Torque::new(m.clone(), &lo, &hi, true).unwrap())
    };
    let e = parameterize(&path, &limits(0.9), &Options::default()).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, Error::Infeasible { .. }), "{msg}");
    let side = if dir > 0.0 {
        "over its upper"
    } else {
        "below its lower"
    };
    let expect = format!("joint 1 needs {:.2}", need);
    assert!(msg.contains(&expect), "{msg} ({expect})");
    assert!(msg.contains("Coulomb") && msg.contains(side), "{msg}");
    assert!(
        msg.contains("at s = 0.99") || msg.contains("at s = 1.0"),
        "{msg}"
    );
    assert!(!msg.contains("geometry"), "{msg}");
    println!("{msg}");
    let p = parameterize(&path, &limits(1.05), &Options::default()).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let ts = times(&p, &mut rng);
    let lim = limits(1.05);
    let t = lim.torque.as_ref().unwrap();
    let (worst, _) = torque_excess(&p, &m, &t.lower, &t.upper, &ts);
    assert!(worst <= 1e-9, "torque excess {worst:e}");
}
