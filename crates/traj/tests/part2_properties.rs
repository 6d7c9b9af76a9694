//! Seeded random property sweeps of Part II. The number of cases per property comes from the
//! environment variable SOAVE_SWEEP (default 2000); the seed is fixed, so a failure repeats.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use soave_traj::interp::timing::{interpolate, Method, Timing};
use soave_traj::interp::{
    cubic_spline, eval_sorted_into, hermite, hermite_heuristic, overlapped_trapezoids_multi,
    parabolic_blends, polynomial_through, BlendSpec, Limits, Overlap, SplineEnds, LIMIT_TOLERANCE,
};
use soave_traj::{PiecewisePolynomial, Trajectory};

use soave_testkit::sweep;

fn points(rng: &mut ChaCha8Rng, n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut t = vec![rng.random_range(-5.0..5.0)];
    for _ in 1..n {
        let last = *t.last().unwrap();
        t.push(last + rng.random_range(0.05..3.0));
    }
    let q = (0..n).map(|_| rng.random_range(-50.0..50.0)).collect();
    (t, q)
}

/// Value scale of a plan for relative tolerances.
fn scale(q: &[f64]) -> f64 {
    q.iter().fold(1.0f64, |m, x| m.max(x.abs()))
}

fn through(p: &PiecewisePolynomial, t: &[f64], q: &[f64], tol: f64) {
    let s = scale(q);
    for (x, y) in t.iter().zip(q) {
        let e = p.eval(*x).position;
        assert!((e - y).abs() <= tol * s, "q({x}) = {e}, expected {y}");
    }
}

/// Jumps of derivative k at the breaks, relative to the derivative's magnitude.
fn assert_continuous(p: &PiecewisePolynomial, order: usize, tol: f64) {
    for k in 0..=order {
        let mag = (0..p.pieces())
            .map(|i| {
                let s = p.eval_in_piece(i, p.breaks()[i]);
                [s.position, s.velocity, s.acceleration][k].abs()
            })
            .fold(1.0f64, f64::max);
        let j = p.max_jump(k);
        assert!(j <= tol * mag, "derivative {k} jumps by {j} (scale {mag})");
    }
}

#[test]
fn splines_interpolate_with_c2_and_their_end_conditions() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_0002);
    for case in 0..sweep() {
        let kind = case % 4;
        let n = rng.random_range(if kind == 2 { 3 } else { 2 }..40);
        let (t, mut q) = points(&mut rng, n);
        let (a, b) = (rng.random_range(-20.0..20.0), rng.random_range(-20.0..20.0));
        let ends = match kind {
            0 => SplineEnds::Clamped { start: a, end: b },
            1 => SplineEnds::Natural,
            2 => {
                q[n - 1] = q[0];
                SplineEnds::Periodic
            }
            _ => SplineEnds::Acceleration { start: a, end: b },
        };
        let p = cubic_spline(&t, &q, ends).unwrap();
        through(&p, &t, &q, 1e-12);
        assert_continuous(&p, 2, 1e-9);
        let (s, e) = (p.eval(t[0]), p.eval(t[n - 1]));
        let tol = 1e-9
            * (scale(&q) / (t[1] - t[0]).min(t[n - 1] - t[n - 2]))
                .powi(2)
                .max(1.0);
        match ends {
            SplineEnds::Clamped { start, end } => assert!(
                (s.velocity - start).abs() < 1e-12 * start.abs().max(1.0)
                    && (e.velocity - end).abs() < 1e-12 * end.abs().max(1.0)
            ),
            SplineEnds::Natural => assert!(
                s.acceleration.abs() < tol && e.acceleration.abs() < tol,
                "{s:?} {e:?}"
            ),
            SplineEnds::Periodic => {
                assert!(
                    (s.velocity - e.velocity).abs() < tol
                        && (s.acceleration - e.acceleration).abs() < tol,
                    "{s:?} {e:?}"
                )
            }
            SplineEnds::Acceleration { start, end } => {
                assert!((s.acceleration - start).abs() < tol && (e.acceleration - end).abs() < tol)
            }
        }
    }
}

#[test]
fn hermite_and_polynomial_interpolate() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..sweep() {
        let n = rng.random_range(2..30);
        let (t, q) = points(&mut rng, n);
        let v: Vec<f64> = (0..n).map(|_| rng.random_range(-30.0..30.0)).collect();
        let p = hermite(&t, &q, &v).unwrap();
        through(&p, &t, &q, 1e-12);
        assert_continuous(&p, 1, 1e-9);
        for (x, vk) in t.iter().zip(&v) {
            assert!((p.eval(*x).velocity - vk).abs() < 1e-9 * vk.abs().max(1.0));
        }
        let h = hermite_heuristic(&t, &q).unwrap();
        through(&h, &t, &q, 1e-12);
        assert_continuous(&h, 1, 1e-9);
        assert_eq!(h.eval(t[0]).velocity, 0.0);
        let m = n.min(7);
        let fit = polynomial_through(&t[..m], &q[..m]).unwrap();
        // Local time keeps the expansion accurate; error relative to the data scale.
        through(&fit.plan, &t[..m], &q[..m], 1e-8);
    }
}

#[test]
fn blends_stay_in_their_windows_and_reach_the_ends() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut done = 0;
    let mut tries = 0;
    while done < sweep() {
        tries += 1;
        assert!(tries < 50 * sweep(), "too few feasible draws");
        let n = rng.random_range(2..12);
        let (t, q) = points(&mut rng, n);
        let spec = if rng.random_bool(0.5) {
            BlendSpec::Accelerations((0..n).map(|_| rng.random_range(50.0..2000.0)).collect())
        } else {
            let td: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
            BlendSpec::Durations(
                (0..n)
                    .map(|k| {
                        let room = if k == 0 {
                            td[0]
                        } else if k == n - 1 {
                            td[n - 2]
                        } else {
                            td[k - 1].min(td[k])
                        };
                        rng.random_range(0.05..0.5) * room
                    })
                    .collect(),
            )
        };
        let b = match parabolic_blends(&t, &q, &spec, None) {
            Ok(b) => b,
            Err(soave_traj::Error::Infeasible { .. }) => continue,
            Err(e) => panic!("{e}"),
        };
        done += 1;
        let p = &b.plan;
        assert_continuous(p, 1, 1e-9);
        let (s, e) = (p.eval(t[0]), p.eval(t[n - 1]));
        let sc = scale(&q);
        assert!((s.position - q[0]).abs() < 1e-12 * sc && s.velocity == 0.0);
        assert!(
            (e.position - q[n - 1]).abs() < 1e-9 * sc,
            "{} vs {}",
            e.position,
            q[n - 1]
        );
        assert!(e.velocity.abs() < 1e-9 * sc);
        // Windows inside [t0, tn], in order, not overlapping.
        for k in 0..n {
            let (ws, we) = b.windows[k];
            assert!(ws >= t[0] - 1e-12 && we <= t[n - 1] + 1e-12 && ws <= we);
            if k + 1 < n {
                assert!(we <= b.windows[k + 1].0 + 1e-9);
            }
        }
        // Acceleration is the blend's inside each window and zero outside every window.
        for i in 0..p.pieces() {
            let mid = 0.5 * (p.breaks()[i] + p.breaks()[i + 1]);
            let a = p.eval(mid).acceleration;
            match b.windows.iter().position(|&(ws, we)| mid > ws && mid < we) {
                Some(k) => assert!(
                    (a - b.accelerations[k]).abs() <= 1e-9 * a.abs().max(1.0),
                    "{a} vs {}",
                    b.accelerations[k]
                ),
                None => assert!(a.abs() < 1e-12, "acceleration {a} outside the windows"),
            }
        }
        // Interior via points: the line through them is reached, so the plan is at q_k where
        // the blend has zero length.
        for k in 1..n - 1 {
            if b.windows[k].0 == b.windows[k].1 {
                assert!((p.eval(t[k]).position - q[k]).abs() < 1e-9 * sc);
            }
        }
    }
}

#[test]
fn overlapped_trapezoids_hold_the_limits() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    for _ in 0..sweep() {
        let n = rng.random_range(2..10);
        let m = rng.random_range(1..4);
        let joints: Vec<Vec<f64>> = (0..m)
            .map(|_| (0..n).map(|_| rng.random_range(-3.0..3.0)).collect())
            .collect();
        let refs: Vec<&[f64]> = joints.iter().map(Vec::as_slice).collect();
        let limits: Vec<Limits> = (0..m)
            .map(|_| Limits::new(rng.random_range(0.5..4.0), rng.random_range(0.5..10.0)).unwrap())
            .collect();
        let r = overlapped_trapezoids_multi(&refs, &limits, &Overlap::FromLimits).unwrap();
        for (j, p) in r.plans.iter().enumerate() {
            let pk = p.peaks();
            soave_testkit::check_tight(&p.clone().into())
                .unwrap_or_else(|e| panic!("joint {j}: {e}"));
            assert!(
                pk.velocity <= limits[j].vmax() * (1.0 + LIMIT_TOLERANCE),
                "{} > {}",
                pk.velocity,
                limits[j].vmax()
            );
            assert!(
                pk.acceleration <= limits[j].amax() * (1.0 + LIMIT_TOLERANCE),
                "{} > {}",
                pk.acceleration,
                limits[j].amax()
            );
            assert_continuous(p, 1, 1e-9);
            let (s, e) = (p.eval(p.start_time()), p.eval(p.end_time()));
            assert!((s.position - joints[j][0]).abs() < 1e-12 && s.velocity == 0.0);
            assert!(
                (e.position - joints[j][n - 1]).abs() < 1e-9 && e.velocity.abs() < 1e-9,
                "{e:?}"
            );
        }
        // Overlapping shortens the motion against stopping at every point.
        let stop =
            overlapped_trapezoids_multi(&refs, &limits, &Overlap::Given(vec![0.0; n - 2])).unwrap();
        assert!(r.plans[0].duration() <= stop.plans[0].duration() + 1e-12);
    }
}

#[test]
fn derived_times_bring_the_peaks_to_the_limits() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    for case in 0..sweep() / 4 {
        let n = rng.random_range(2..8);
        let m = rng.random_range(1..3);
        let joints: Vec<Vec<f64>> = (0..m)
            .map(|_| (0..n).map(|_| rng.random_range(-2.0..2.0)).collect())
            .collect();
        let refs: Vec<&[f64]> = joints.iter().map(Vec::as_slice).collect();
        let lim = Limits::new(rng.random_range(0.5..3.0), rng.random_range(0.5..6.0)).unwrap();
        let (method, exact) = match case % 7 {
            0 => (Method::Polynomial, true),
            1 => (Method::Hermite(None), true),
            2 => (Method::Spline(vec![SplineEnds::default()]), true),
            3 => (Method::Spline(vec![SplineEnds::Natural]), true),
            // Shapes that change with the time scale: iterated, within the limits, not tight.
            4 => (
                Method::Spline(vec![SplineEnds::Clamped {
                    start: 0.3 * lim.vmax(),
                    end: -0.2 * lim.vmax(),
                }]),
                false,
            ),
            5 => (
                Method::Hermite(Some(vec![
                    (0..n)
                        .map(|k| if k == 0 || k == n - 1 {
                            0.0
                        } else {
                            0.5 * lim.vmax()
                        })
                        .collect();
                    m
                ])),
                false,
            ),
            _ => (
                Method::Blends(BlendSpec::Accelerations(vec![lim.amax(); n])),
                false,
            ),
        };
        let r = interpolate(&method, &Timing::FromLimits(vec![lim]), &refs)
            .unwrap_or_else(|e| panic!("{method:?} {refs:?} {lim:?}: {e}"));
        let mut ratio: f64 = 0.0;
        for (j, axis) in r.plan.axes().iter().enumerate() {
            soave_testkit::check_tight(axis)
                .unwrap_or_else(|e| panic!("{method:?} joint {j}: {e}"));
        }
        for (j, p) in r.plan.peaks().iter().enumerate() {
            assert!(
                p.velocity <= lim.vmax() * (1.0 + LIMIT_TOLERANCE),
                "joint {j}: {} > {}",
                p.velocity,
                lim.vmax()
            );
            assert!(
                p.acceleration <= lim.amax() * (1.0 + LIMIT_TOLERANCE),
                "joint {j}: {} > {}",
                p.acceleration,
                lim.amax()
            );
            ratio = ratio.max((p.velocity / lim.vmax()).max(p.acceleration / lim.amax()));
        }
        if exact {
            assert!(
                ratio >= 1.0 - 1e-6,
                "{method:?}: the binding peak is at {ratio} of its limit"
            );
        }
        // Through the points where the method interpolates.
        if !matches!(method, Method::Blends(_)) {
            for (j, q) in joints.iter().enumerate() {
                for (x, y) in r.times.iter().zip(q) {
                    assert!((r.plan.axes()[j].eval(*x).position - y).abs() < 1e-8);
                }
            }
        }
    }
}

#[test]
fn sorted_evaluation_matches_eval() {
    let mut rng = ChaCha8Rng::seed_from_u64(19);
    for _ in 0..sweep() / 10 {
        let n = rng.random_range(2..200);
        let (t, q) = points(&mut rng, n);
        let p = cubic_spline(&t, &q, SplineEnds::Natural).unwrap();
        let mut times: Vec<f64> = (0..300)
            .map(|_| rng.random_range(t[0] - 1.0..t[n - 1] + 1.0))
            .collect();
        if rng.random_bool(0.5) {
            times.sort_by(f64::total_cmp);
        }
        let mut out = vec![0.0; times.len() * 4];
        eval_sorted_into(&p, &times, 3, &mut out).unwrap();
        for (k, &x) in times.iter().enumerate() {
            let s = p.eval(x);
            for (d, e) in [s.position, s.velocity, s.acceleration, s.jerk]
                .iter()
                .enumerate()
            {
                assert!(
                    (out[4 * k + d] - e).abs() <= 1e-12 * e.abs().max(scale(&q)),
                    "{} vs {e}",
                    out[4 * k + d]
                );
            }
        }
    }
}

#[test]
fn joints_share_one_time_grid() {
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    for case in 0..sweep() / 20 {
        let method = match case % 3 {
            0 => Method::Spline(vec![SplineEnds::Natural]),
            1 => Method::Hermite(None),
            _ => Method::Polynomial,
        };
        // One polynomial in monomial form loses digits fast with the degree (the lecture's
        // point about the Vandermonde matrix): keep it small.
        let n = if matches!(method, Method::Polynomial) {
            rng.random_range(3..8)
        } else {
            rng.random_range(3..20)
        };
        let (t, _) = points(&mut rng, n);
        let joints: Vec<Vec<f64>> = (0..4)
            .map(|_| (0..n).map(|_| rng.random_range(-5.0..5.0)).collect())
            .collect();
        let refs: Vec<&[f64]> = joints.iter().map(Vec::as_slice).collect();
        let r = interpolate(&method, &Timing::Given(t.clone()), &refs).unwrap();
        assert_eq!(r.times, t);
        for (j, a) in r.plan.axes().iter().enumerate() {
            let soave_traj::Plan::Piecewise(pp) = a else {
                panic!("piecewise expected")
            };
            assert_eq!(
                (pp.breaks()[0], *pp.breaks().last().unwrap()),
                (t[0], t[n - 1])
            );
            if !matches!(method, Method::Polynomial) {
                assert_eq!(pp.breaks(), &t[..]);
            }
            let tol = if matches!(method, Method::Polynomial) {
                1e-6
            } else {
                1e-12
            };
            through(pp, &t, &joints[j], tol);
        }
    }
}

#[test]
fn shared_elimination_equals_one_joint_at_a_time() {
    let mut rng = ChaCha8Rng::seed_from_u64(29);
    for case in 0..sweep() / 10 {
        let n = rng.random_range(2..60);
        let (t, _) = points(&mut rng, n);
        let joints: Vec<Vec<f64>> = (0..5)
            .map(|_| (0..n).map(|_| rng.random_range(-9.0..9.0)).collect())
            .collect();
        let refs: Vec<&[f64]> = joints.iter().map(Vec::as_slice).collect();
        let ends: Vec<SplineEnds> = (0..5)
            .map(|j| match case % 3 {
                0 => SplineEnds::Clamped {
                    start: j as f64,
                    end: -(j as f64),
                },
                1 => SplineEnds::Natural,
                _ => SplineEnds::Acceleration {
                    start: 2.0 * j as f64,
                    end: 1.0,
                },
            })
            .collect();
        let many = soave_traj::interp::cubic_spline_multi(&t, &refs, &ends).unwrap();
        let rows: Vec<f64> = (0..n)
            .flat_map(|k| joints.iter().map(move |q| q[k]))
            .collect();
        let from_rows = soave_traj::interp::cubic_spline_rows(&t, &rows, 5, &ends).unwrap();
        assert_eq!(from_rows, many);
        for (j, p) in many.iter().enumerate() {
            let one = cubic_spline(&t, &joints[j], ends[j]).unwrap();
            // Two eliminations (the shared one and the one-joint one take their pivots by
            // different recurrences) agree to rounding, relative to the plan's coefficients.
            let scale = one
                .coefficients()
                .iter()
                .fold(1.0f64, |s, c| s.max(c.abs()));
            for (a, b) in p.coefficients().iter().zip(one.coefficients()) {
                assert!((a - b).abs() <= 1e-13 * scale, "{a} vs {b} (scale {scale})");
            }
        }
    }
}
