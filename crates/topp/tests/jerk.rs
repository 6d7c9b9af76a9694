//! The jerk-limited timing (soave_topp::jerk): against the double-S optimum on straight paths,
//! every limit (jerk included) resampled at 1 kHz and at random times on seeded splines, the
//! torque on the PUMA 560, the tool speed on the UR5e, degenerate paths and bad input.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use soave_robot::{builtin, rnea_with, tool_pose, Terms};
use soave_topp::{
    parameterize, parameterize_jerk, Error, Jerk, JerkParameterization, JointPath, Limits, Options,
    TcpSpeed, Torque,
};
use soave_traj::interp::{cubic_spline_multi, SplineEnds};
use soave_traj::{DoubleS, JerkLimits, PiecewisePolynomial};

fn line(d: &[f64]) -> JointPath {
    let joints: Vec<PiecewisePolynomial> = d
        .iter()
        .map(|&dj| PiecewisePolynomial::new(vec![0.0, 1.0], 2, vec![0.3, dj]).unwrap())
        .collect();
    JointPath::new(&joints).unwrap()
}

fn spline(way: &[Vec<f64>]) -> JointPath {
    let t: Vec<f64> = (0..way[0].len())
        .map(|i| i as f64 / (way[0].len() - 1) as f64)
        .collect();
    let refs: Vec<&[f64]> = way.iter().map(Vec::as_slice).collect();
    JointPath::new(&cubic_spline_multi(&t, &refs, &[SplineEnds::Natural]).unwrap()).unwrap()
}

fn random_path(rng: &mut ChaCha8Rng, dof: usize, points: usize, amp: f64) -> JointPath {
    let way: Vec<Vec<f64>> = (0..dof)
        .map(|_| (0..points).map(|_| rng.random_range(-amp..amp)).collect())
        .collect();
    spline(&way)
}

/// 1 kHz and 2000 random times.
fn times(p: &JerkParameterization, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let t = p.duration();
    let k = (t * 1000.0).ceil() as usize;
    let mut v: Vec<f64> = (0..=k).map(|i| (i as f64 * 1e-3).min(t)).collect();
    v.extend((0..2000).map(|_| rng.random_range(0.0..=t)));
    v
}

/// Largest relative excess of the joint limits and the jerk limits at `ts` (negative: below),
/// and the largest |jerk| / limit reached. Also checks the certified peaks against what is
/// reached.
fn kinematic_excess(p: &JerkParameterization, lim: &Limits, jerk: &Jerk, ts: &[f64]) -> (f64, f64) {
    let n = p.path().dof();
    let mut b = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    let mut worst = f64::NEG_INFINITY;
    let mut reach = 0.0f64;
    let ratio = |x: f64, lo: f64, hi: f64| if x >= 0.0 { x / hi } else { x / lo };
    for &t in ts {
        let [q, qd, qdd, qj] = &mut b;
        p.eval_into(t, q, qd, qdd, qj);
        for j in 0..n {
            assert!(
                q[j].is_finite() && qd[j].is_finite() && qdd[j].is_finite() && qj[j].is_finite(),
                "NaN at t = {t}"
            );
            let rj = ratio(qj[j], jerk.lower[j], jerk.upper[j]);
            reach = reach.max(rj);
            worst = worst
                .max(ratio(qd[j], lim.velocity_lower[j], lim.velocity_upper[j]) - 1.0)
                .max(ratio(qdd[j], lim.acceleration_lower[j], lim.acceleration_upper[j]) - 1.0)
                .max(rj - 1.0);
            assert!(qd[j].abs() <= p.velocity_peaks()[j] * (1.0 + 1e-12) + 1e-300);
            assert!(qdd[j].abs() <= p.acceleration_peaks()[j] * (1.0 + 1e-12) + 1e-300);
            assert!(qj[j].abs() <= p.jerk_peaks()[j] * (1.0 + 1e-12) + 1e-300);
        }
    }
    (worst, reach)
}

fn rest_at_both_ends(p: &JerkParameterization) {
    let n = p.path().dof();
    let mut b = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    for t in [0.0, p.duration()] {
        let [q, qd, qdd, qj] = &mut b;
        p.eval_into(t, q, qd, qdd, qj);
        for j in 0..n {
            assert!(
                qd[j].abs() <= 1e-9 && qdd[j].abs() <= 1e-9,
                "not at rest at t = {t}"
            );
        }
    }
    let [s0, sd0, sdd0, _] = p.path_state(0.0);
    let [s1, sd1, sdd1, _] = p.path_state(p.duration());
    assert_eq!(s0, p.path().start());
    assert!((s1 - p.path().end()).abs() <= 1e-12);
    assert!(sd0 == 0.0 && sdd0 == 0.0 && sd1.abs() <= 1e-12 && sdd1.abs() <= 1e-9);
}

#[test]
fn a_straight_path_is_the_double_s_optimum() {
    // d = (2, -1, 0.5), v = 2, a = (8, 4, 2), j = (80, 20, 10): path limits V = 1, A = 4,
    // J = min j/|d| = 20. With cruise and the acceleration reached the optimum is the trapezoid's
    // 1/V + V/A plus A/J = 1.45 s; soave's smoothing of the trapezoid over T = A/J is it.
    let path = line(&[2.0, -1.0, 0.5]);
    let lim = Limits::symmetric(&[2.0; 3], &[8.0, 4.0, 2.0]).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    // (jerk limits, the path's V, A, J, the ratio to the optimum at most, the jerk reached at
    // least). The first two: the smoothing is the double S, up to the room of 0.1 % of the
    // window that the window search leaves. The third: the window A/J = 0.4 s is longer than
    // the ramp (0.25 s), where the double S no longer reaches A: 1.1 % longer. The fourth:
    // A/J = 1 s, and a window between the cruise (0.75 s) and the whole motion (1.25 s) would
    // average the acceleration with the deceleration (jerk 2A/T): at full speed the window is
    // the whole TOPP motion (2.5 s in all, 25 % longer than the optimum); a slower TOPP result
    // (0.73 s window) takes 2.194 s, 9.7 % longer.
    for (jl, v, a, j, grid, most, reached) in [
        ([80.0, 20.0, 10.0], 1.0, 4.0, 20.0, 96, 1.0002, 0.998),
        ([400.0, 200.0, 100.0], 1.0, 4.0, 200.0, 1000, 1.00002, 0.998),
        ([40.0, 10.0, 5.0], 1.0, 4.0, 10.0, 1000, 1.012, 0.998),
        ([8.0, 4.0, 2.0], 1.0, 4.0, 4.0, 1000, 1.0970, 0.95),
    ] {
        let jerk = Jerk::symmetric(&jl).unwrap();
        let opts = Options {
            grid,
            ..Options::default()
        };
        let p = parameterize_jerk(&path, &lim, &jerk, &opts).unwrap();
        let ds = DoubleS::min_time(0.0, 1.0, 0.0, 0.0, JerkLimits::new(v, a, j)).unwrap();
        let ratio = p.duration() / ds.duration();
        println!(
            "line J={j}: soave {:.9} s, double-S {:.9} s, ratio {ratio:.9}, TOPP {:.6}, window {:.6}, rounds {}",
            p.duration(),
            ds.duration(),
            p.topp_duration(),
            p.window(),
            p.rounds()
        );
        // Never shorter than the optimum.
        assert!(
            ratio >= 1.0 - 1e-9,
            "J = {j}: shorter than the double S ({ratio})"
        );
        assert!(ratio <= most, "J = {j}: {ratio} times the double S");
        let ts = times(&p, &mut rng);
        let (worst, reach) = kinematic_excess(&p, &lim, &jerk, &ts);
        assert!(worst <= 1e-9, "J = {j}: excess {worst:e}");
        assert!(
            reach > reached,
            "J = {j}: the jerk limit is not reached ({reach})"
        );
        rest_at_both_ends(&p);
    }
}

#[test]
fn seeded_splines_hold_every_limit_and_the_cost_is_measured() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let cases = soave_testkit::sweep_div(20).max(4);
    for case in 0..cases {
        let dof = if case % 2 == 0 { 6 } else { 7 };
        let points = rng.random_range(5..=12);
        let path = random_path(&mut rng, dof, points, 2.0);
        let v: Vec<f64> = (0..dof).map(|_| rng.random_range(0.5..3.0)).collect();
        let a: Vec<f64> = (0..dof).map(|_| rng.random_range(1.0..10.0)).collect();
        let vl: Vec<f64> = v.iter().map(|x| -x * rng.random_range(0.5..1.0)).collect();
        let al: Vec<f64> = a.iter().map(|x| -x * rng.random_range(0.5..1.0)).collect();
        let lim = Limits::asymmetric(&vl, &v, &al, &a).unwrap();
        // The cost in time against plain TOPP at most (the default sweep of 100 problems
        // measured at most 0.57 %, 2.5 % and 31 %; medians 0.15 %, 0.83 % and 11 %).
        for (jf, most) in [(200.0, 0.01), (50.0, 0.05), (10.0, 0.5)] {
            let jl: Vec<f64> = a.iter().map(|x| x * jf / 5.0).collect();
            let jerk = Jerk::symmetric(&jl).unwrap();
            let t0 = std::time::Instant::now();
            let p = match parameterize_jerk(&path, &lim, &jerk, &Options::default()) {
                Ok(p) => p,
                Err(e) => panic!("case {case} jerk x{jf}: {e}"),
            };
            let dt = t0.elapsed().as_secs_f64();
            println!(
                "case {case} dof {dof} pts {points} jerk {jf:>5}/s: T {:.4} s, TOPP {:.4} s, cost {:+.2} %, window {:.4} s, tightening {:.4?}, local {}, speed {:.4}, rounds {}, boxes {}, {:.1} ms",
                p.duration(),
                p.topp_duration(),
                100.0 * (p.duration() / p.topp_duration() - 1.0),
                p.window(),
                p.tightening(),
                p.local_tightening().iter().fold(1.0f64, |m, x| m.min(x.2)),
                p.speed_scale(),
                p.rounds(),
                p.boxes(),
                1e3 * dt
            );
            assert!(p.duration() >= p.topp_duration() * (1.0 - 1e-12));
            let cost = p.duration() / p.topp_duration() - 1.0;
            assert!(cost <= most, "case {case} jerk x{jf}: costs {cost}");
            let ts = times(&p, &mut rng);
            let (worst, _) = kinematic_excess(&p, &lim, &jerk, &ts);
            assert!(worst <= 1e-9, "case {case}: excess {worst:e}");
            rest_at_both_ends(&p);
        }
    }
}

/// Largest relative torque excess at `ts` (negative: below), by soave-robot's RNEA with every
/// term the limit has.
fn torque_excess(p: &JerkParameterization, t: &Torque, ts: &[f64]) -> (f64, f64) {
    let m = &t.model;
    let n = m.dof();
    let mut data = m.data();
    let mut b = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    let terms = Terms {
        gravity: true,
        friction: t.friction,
        armature: true,
    };
    let (mut worst, mut reach) = (f64::NEG_INFINITY, 0.0f64);
    let (lo, hi) = p.torque_range().unwrap();
    for &time in ts {
        let [q, qd, qdd, qj] = &mut b;
        p.eval_into(time, q, qd, qdd, qj);
        let tau = rnea_with(m, &mut data, q, qd, qdd, terms).unwrap();
        for j in 0..n {
            let r = if tau[j] >= 0.0 {
                tau[j] / t.upper[j]
            } else {
                tau[j] / t.lower[j]
            };
            worst = worst.max(r - 1.0);
            reach = reach.max(r);
            assert!(tau[j] <= hi[j] + 1e-9 * hi[j].abs() && tau[j] >= lo[j] - 1e-9 * lo[j].abs());
        }
    }
    (worst, reach)
}

#[test]
fn torque_limits_with_friction_hold_on_the_puma560() {
    let m = builtin("puma560").unwrap();
    let n = m.dof();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut binding = 0;
    let (mut solved, mut refused) = (0, 0);
    for case in 0..8 {
        let points = rng.random_range(5..9);
        let path = random_path(&mut rng, n, points, 1.2);
        let v = vec![3.0; n];
        let a = vec![20.0; n];
        let lim0 = Limits::symmetric(&v, &a).unwrap();
        // Tight enough that the torque binds, loose enough that gravity is held (as the TOPP
        // torque tests choose them).
        let hi: Vec<f64> = m
            .effort_limits()
            .iter()
            .map(|e| e * rng.random_range(0.5..0.9))
            .collect();
        let lo: Vec<f64> = hi.iter().map(|h| -h * rng.random_range(0.6..1.0)).collect();
        let torque = Torque::new(m.clone(), &lo, &hi, true).unwrap();
        let lim = lim0.with_torque(torque.clone());
        let jerk = Jerk::symmetric(&vec![200.0; n]).unwrap();
        let t0 = std::time::Instant::now();
        let p = match parameterize_jerk(&path, &lim, &jerk, &Options::default()) {
            Ok(p) => p,
            Err(Error::Infeasible { message }) if message.contains("below gravity") => continue,
            // The torque limits tightened toward gravity for the room the smoothing needs can
            // make the TOPP solve infeasible: a clear error, counted.
            Err(Error::Infeasible { message }) if message.contains("tightened") => {
                println!("puma560 case {case}: {message}");
                refused += 1;
                continue;
            }
            Err(e) => panic!("case {case}: {e}"),
        };
        solved += 1;
        let dt = t0.elapsed().as_secs_f64();
        let ts = times(&p, &mut rng);
        let (worst, _) = kinematic_excess(&p, &lim, &jerk, &ts);
        assert!(worst <= 1e-9, "case {case}: kinematic excess {worst:e}");
        let (tw, reach) = torque_excess(&p, &torque, &ts);
        println!(
            "puma560 case {case}: T {:.4} s, TOPP {:.4} s, cost {:+.2} %, torque excess {tw:.2e}, reach {reach:.4}, tightening {:.4?}, rounds {}, boxes {}, {:.0} ms",
            p.duration(),
            p.topp_duration(),
            100.0 * (p.duration() / p.topp_duration() - 1.0),
            p.tightening(),
            p.rounds(),
            p.boxes(),
            1e3 * dt
        );
        assert!(tw <= 1e-9, "case {case}: torque excess {tw:e}");
        if reach > 0.97 {
            binding += 1;
        }
        rest_at_both_ends(&p);
    }
    assert!(solved >= 5, "only {solved} of 8 solved ({refused} refused)");
    assert!(
        binding >= 3,
        "the torque bound on only {binding} of {solved}"
    );
}

#[test]
fn the_tool_speed_limit_holds_on_the_ur5e() {
    let m = builtin("ur5e").unwrap();
    let n = m.dof();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let path = random_path(&mut rng, n, 6, 1.5);
    let lim = Limits::symmetric(&vec![3.0; n], &vec![10.0; n])
        .unwrap()
        .with_tcp_speed(TcpSpeed::new(m.clone(), 0.25).unwrap());
    let jerk = Jerk::symmetric(&vec![100.0; n]).unwrap();
    let p = parameterize_jerk(&path, &lim, &jerk, &Options::default()).unwrap();
    let ts = times(&p, &mut rng);
    let (worst, _) = kinematic_excess(&p, &lim, &jerk, &ts);
    assert!(worst <= 1e-9, "kinematic excess {worst:e}");
    // The tool speed by finite differences of the tool position over 1e-6 s.
    let mut b = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    let mut top = 0.0f64;
    let h = 1e-6;
    for &t in &ts {
        let t = t.clamp(h, p.duration() - h);
        let [q, qd, qdd, qj] = &mut b;
        p.eval_into(t - h, q, qd, qdd, qj);
        let a = tool_pose(&m, q).unwrap().translation.vector;
        p.eval_into(t + h, q, qd, qdd, qj);
        let c = tool_pose(&m, q).unwrap().translation.vector;
        top = top.max((c - a).norm() / (2.0 * h));
    }
    let peak = p.tcp_speed_peak().unwrap();
    println!(
        "ur5e tool speed: resampled {top:.6} m/s, certified {peak:.6}, limit 0.25; T {:.4} s, TOPP {:.4} s, tightening {:?} rounds {}",
        p.duration(),
        p.topp_duration(),
        p.tightening(),
        p.rounds()
    );
    assert!(top <= 0.25 * (1.0 + 1e-6), "tool speed {top}");
    assert!(peak <= 0.25 * (1.0 + 1e-9) && peak >= top * (1.0 - 1e-6));
    assert!(top > 0.2, "the tool speed limit does not bind ({top})");
}

#[test]
fn no_finite_jerk_limit_is_the_plain_topp_result() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let path = random_path(&mut rng, 3, 6, 2.0);
    let lim = Limits::symmetric(&[1.0, 2.0, 1.5], &[3.0, 4.0, 5.0]).unwrap();
    let jerk = Jerk::symmetric(&[f64::INFINITY; 3]).unwrap();
    let p = parameterize_jerk(&path, &lim, &jerk, &Options::default()).unwrap();
    let plain = parameterize(&path, &lim, &Options::default()).unwrap();
    assert_eq!(p.window(), 0.0);
    println!(
        "no jerk limit: {} s against TOPP {} s, tightening {:?}, rounds {}, boxes {}",
        p.duration(),
        plain.duration(),
        p.tightening(),
        p.rounds(),
        p.boxes()
    );
    // The plain result, certified again (boxes where it touches a limit may need a tightening
    // by 1e-4 where the enclosures cannot get within the tolerance).
    assert!(p.duration() >= plain.duration() * (1.0 - 1e-12));
    assert!(p.duration() <= plain.duration() * 1.0002);
    assert_eq!(p.topp_duration(), plain.duration());
}

#[test]
fn asymmetric_jerk_limits_hold() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let path = random_path(&mut rng, 4, 7, 2.0);
    let lim = Limits::symmetric(&[1.0, 2.0, 1.5, 2.5], &[3.0, 4.0, 5.0, 6.0]).unwrap();
    let jerk = Jerk::asymmetric(&[-20.0, -10.0, -40.0, -30.0], &[60.0, 15.0, 20.0, 30.0]).unwrap();
    let p = parameterize_jerk(&path, &lim, &jerk, &Options::default()).unwrap();
    let ts = times(&p, &mut rng);
    let (worst, reach) = kinematic_excess(&p, &lim, &jerk, &ts);
    assert!(worst <= 1e-9, "excess {worst:e}");
    assert!(reach > 0.9, "the jerk limits do not bind ({reach})");
    // Symmetric at the tighter side of each joint is no faster.
    let sym = Jerk::symmetric(&[20.0, 10.0, 20.0, 30.0]).unwrap();
    let q = parameterize_jerk(&path, &lim, &sym, &Options::default()).unwrap();
    println!(
        "asymmetric {:.4} s, symmetric at the tighter side {:.4} s",
        p.duration(),
        q.duration()
    );
}

#[test]
fn degenerate_paths_give_a_result_or_a_clear_error() {
    let lim = Limits::symmetric(&[1.0; 2], &[3.0; 2]).unwrap();
    let jerk = Jerk::symmetric(&[30.0; 2]).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    // Duplicate waypoints and a full reversal (a cusp, q' = 0 at s = 0.5).
    for way in [
        vec![vec![0.0, 1.0, 1.0, 2.0], vec![0.0, 0.5, 0.5, -1.0]],
        vec![vec![0.0, 1.0, 0.0], vec![0.0, -1.0, 0.0]],
    ] {
        let path = spline(&way);
        let p = parameterize_jerk(&path, &lim, &jerk, &Options::default()).unwrap();
        let ts = times(&p, &mut rng);
        let (worst, _) = kinematic_excess(&p, &lim, &jerk, &ts);
        assert!(worst <= 1e-9, "excess {worst:e}");
        rest_at_both_ends(&p);
    }
    // A path that does not move: the plain TOPP's error.
    let still = spline(&[vec![0.5, 0.5, 0.5], vec![1.0, 1.0, 1.0]]);
    let e = parameterize_jerk(&still, &lim, &jerk, &Options::default()).unwrap_err();
    assert!(matches!(e, Error::Infeasible { .. }), "{e}");
    assert!(e.to_string().contains("unbounded"), "{e}");
}

#[test]
fn bad_input_names_the_parameter_the_value_and_what_is_allowed() {
    let path = line(&[1.0, 2.0]);
    let lim = Limits::symmetric(&[1.0; 2], &[3.0; 2]).unwrap();
    for (v, name) in [(0.0, "jerk[1]"), (-2.0, "jerk[1]"), (f64::NAN, "jerk[1]")] {
        match Jerk::symmetric(&[5.0, v]).unwrap_err() {
            Error::InvalidParameter {
                name: n, allowed, ..
            } => {
                assert_eq!(n, name);
                assert!(allowed.contains("> 0"), "{allowed}");
            }
            e => panic!("{e}"),
        }
    }
    match Jerk::asymmetric(&[-1.0, 1.0], &[1.0, 1.0]).unwrap_err() {
        Error::InvalidParameter { name, value, .. } => {
            assert_eq!(name, "jerk_lower[1]");
            assert_eq!(value, 1.0);
        }
        e => panic!("{e}"),
    }
    assert!(matches!(
        Jerk::asymmetric(&[-1.0], &[1.0, 1.0]).unwrap_err(),
        Error::InvalidInput { name, .. } if name == "jerk_lower"
    ));
    assert!(matches!(
        Jerk::symmetric(&[]).unwrap_err(),
        Error::InvalidInput { .. }
    ));
    let three = Jerk::symmetric(&[5.0; 3]).unwrap();
    let e = parameterize_jerk(&path, &lim, &three, &Options::default()).unwrap_err();
    assert!(
        e.to_string()
            .contains("has 3 limits; the path has 2 joints"),
        "{e}"
    );
    let jerk = Jerk::symmetric(&[5.0; 2]).unwrap();
    for (opts, name) in [
        (
            Options {
                start_speed: 0.5,
                ..Options::default()
            },
            "start_speed",
        ),
        (
            Options {
                end_speed: 0.1,
                ..Options::default()
            },
            "end_speed",
        ),
    ] {
        match parameterize_jerk(&path, &lim, &jerk, &opts).unwrap_err() {
            Error::InvalidParameter {
                name: n, allowed, ..
            } => {
                assert_eq!(n, name);
                assert!(allowed.contains("at rest"), "{allowed}");
            }
            e => panic!("{e}"),
        }
    }
    let e = parameterize_jerk(
        &path,
        &lim,
        &jerk,
        &Options {
            grid: 0,
            ..Options::default()
        },
    )
    .unwrap_err();
    assert!(
        matches!(e, Error::InvalidParameter { ref name, .. } if name == "grid"),
        "{e}"
    );
    // Limits of another joint count: the plain TOPP's error.
    let lim3 = Limits::symmetric(&[1.0; 3], &[3.0; 3]).unwrap();
    let e = parameterize_jerk(&path, &lim3, &jerk, &Options::default()).unwrap_err();
    assert!(matches!(e, Error::InvalidInput { .. }), "{e}");
}

#[test]
fn a_local_scale_tightens_the_limits_where_it_is_given() {
    // The straight path of the double-S test: V = 1, A = 4, T = 1/V + V/A = 1.25 s. Every limit
    // at half over the whole path: V = 0.5, A = 2, T = 2 + 0.25 = 2.25 s.
    let path = line(&[2.0, -1.0, 0.5]);
    let lim = Limits::symmetric(&[2.0; 3], &[8.0, 4.0, 2.0]).unwrap();
    let opts = Options {
        grid: 96,
        ..Options::default()
    };
    let half = lim.clone().with_local_scale(&[(0.0, 1.0, 0.5)]).unwrap();
    assert!((parameterize(&path, &half, &opts).unwrap().duration() - 2.25).abs() < 1e-12);
    // Only on the cruise's middle, s in [0.4, 0.6]: slower, not as slow.
    let mid = lim.clone().with_local_scale(&[(0.4, 0.6, 0.5)]).unwrap();
    let t = parameterize(&path, &mid, &opts).unwrap().duration();
    assert!(t > 1.25 + 0.1 && t < 2.25, "{t}");
    for (place, name) in [
        ((0.0, 1.0, 0.0), "local_scale[0].factor"),
        ((0.0, 1.0, 1.5), "local_scale[0].factor"),
        ((0.0, 1.0, f64::NAN), "local_scale[0].factor"),
        ((0.6, 0.4, 0.5), "local_scale[0].s_to"),
    ] {
        match lim.clone().with_local_scale(&[place]).unwrap_err() {
            Error::InvalidParameter { name: n, .. } => assert_eq!(n, name),
            e => panic!("{e}"),
        }
    }
}

#[test]
fn a_jerk_limit_far_below_the_path_needs_is_met_by_a_slower_motion() {
    // Twenty waypoints and a jerk limit of 5 rad/s³: at the TOPP speed the window would be
    // 30.7 s against a 17.2 s motion (47.9 s in all); a slower TOPP result (its s̈ scales with
    // the square of the speed) needs a shorter one, and the whole is shorter.
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    let path = random_path(&mut rng, 3, 20, 2.0);
    let lim = Limits::symmetric(&[3.0; 3], &[10.0; 3]).unwrap();
    let jerk = Jerk::symmetric(&[5.0; 3]).unwrap();
    let p = parameterize_jerk(&path, &lim, &jerk, &Options::default()).unwrap();
    println!(
        "jerk 5: {:.3} s against TOPP {:.3} s, window {:.3} s, speed {:.4}",
        p.duration(),
        p.topp_duration(),
        p.window(),
        p.speed_scale()
    );
    assert!(p.speed_scale() < 0.8, "{}", p.speed_scale());
    assert!(p.duration() < 42.0 && p.duration() > p.topp_duration());
    let ts = times(&p, &mut rng);
    let (worst, reach) = kinematic_excess(&p, &lim, &jerk, &ts);
    assert!(worst <= 1e-9, "excess {worst:e}");
    assert!(reach > 0.95, "the jerk limit does not bind ({reach})");
    rest_at_both_ends(&p);
}

#[test]
fn extreme_jerk_limits_give_a_result_or_a_clear_error_never_nan() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    for case in 0..12 {
        let dof = rng.random_range(1..=4);
        let points = rng.random_range(2..=8);
        let path = random_path(&mut rng, dof, points, 2.0);
        let v: Vec<f64> = (0..dof)
            .map(|_| 10f64.powf(rng.random_range(-1.0..1.0)))
            .collect();
        let a: Vec<f64> = (0..dof)
            .map(|_| 10f64.powf(rng.random_range(-1.0..1.5)))
            .collect();
        let lim = Limits::symmetric(&v, &a).unwrap();
        let j: Vec<f64> = (0..dof)
            .map(|_| 10f64.powf(rng.random_range(-2.0..5.0)))
            .collect();
        let jerk = Jerk::symmetric(&j).unwrap();
        let opts = Options {
            grid: rng.random_range(20..400),
            ..Options::default()
        };
        match parameterize_jerk(&path, &lim, &jerk, &opts) {
            Ok(p) => {
                assert!(p.duration().is_finite() && p.duration() >= p.topp_duration());
                let ts = times(&p, &mut rng);
                let (worst, _) = kinematic_excess(&p, &lim, &jerk, &ts);
                assert!(worst <= 1e-9, "case {case}: excess {worst:e}");
                rest_at_both_ends(&p);
            }
            Err(e) => {
                let m = e.to_string();
                assert!(
                    matches!(e, Error::Infeasible { .. }) && !m.contains("NaN"),
                    "{m}"
                );
                println!("case {case}: {m}");
            }
        }
    }
}

#[test]
fn absurd_jerk_limits_are_refused_at_once_and_the_largest_allowed_one_costs_nothing() {
    // Found by trying the entry point with extreme values: 1e300 failed with an internal
    // "local_scale[942].factor = 0", 1e18..1e40 gave motions of 3e5..4e19 s where TOPP takes
    // 6.3 s, and 1e-300 searched for minutes.
    let path = spline(&[vec![0.0, 1.0, -0.5, 0.8], vec![0.5, -0.5, 1.0, 0.0]]);
    let lim = Limits::symmetric(&[1.0; 2], &[5.0; 2]).unwrap();
    for v in [1e10, 1e300, f64::MAX] {
        match Jerk::symmetric(&[5.0, v]).unwrap_err() {
            Error::InvalidParameter {
                name,
                value,
                allowed,
            } => {
                assert_eq!((name.as_str(), value), ("jerk[1]", v));
                assert!(allowed.contains("at most 1e9"), "{allowed}");
            }
            e => panic!("{e}"),
        }
    }
    assert!(Jerk::asymmetric(&[-1e12, -1.0], &[1.0, 1.0]).is_err());
    let started = std::time::Instant::now();
    let tiny = Jerk::symmetric(&[1e-300, 1e-300]).unwrap();
    let e = parameterize_jerk(&path, &lim, &tiny, &Options::default()).unwrap_err();
    assert!(
        matches!(&e, Error::InvalidParameter { name, .. } if name == "jerk[0]")
            && e.to_string().contains("smoothing window"),
        "{e}"
    );
    assert!(
        started.elapsed().as_secs_f64() < 5.0,
        "{:?}",
        started.elapsed()
    );
    let top = Jerk::symmetric(&[soave_topp::jerk::MAX_LIMIT; 2]).unwrap();
    let p = parameterize_jerk(&path, &lim, &top, &Options::default()).unwrap();
    let rel = p.duration() / p.topp_duration() - 1.0;
    assert!((0.0..2e-4).contains(&rel), "{rel:e}");
}
