//! The input contract of soave-traj (docs/contract.md), fuzzed with proptest: for any input,
//! including NaN, ±inf, subnormals, 1e±300 and exact zeros, every public entry point
//!
//! - never panics (proptest reports a panic as a failure, with the shrunk input);
//! - returns `Ok` only with a finite duration, finite certified peaks and finite samples;
//! - returns `Err` only with a message that names a parameter.
//!
//! Cases per target: `SOAVE_FUZZ` (default 256, the CI size); a long run is
//! `SOAVE_FUZZ=100000 cargo test --release -p soave-traj --test fuzz_traj`.

use proptest::prelude::*;
use soave_testkit::fuzz::{config, wild};
use soave_traj::interp::{
    cubic_spline, eval_sorted_multi_vec, hermite, hermite_heuristic, interpolate,
    overlapped_trapezoids, parabolic_blends, polynomial_through, vandermonde_condition, BlendSpec,
    Limits, Method, Overlap, SplineEnds, Timing,
};
use soave_traj::laws::{self, Ends};
use soave_traj::{
    polynomial, sample_plan, sync::synchronize, DoubleS, Error, JerkLimits, LawLimits,
    PiecewisePolynomial, Plan, Trajectory, Trapezoid,
};

/// Mostly sane positive values (limits, durations), sometimes wild.
fn limit() -> impl Strategy<Value = f64> {
    prop_oneof![3 => 0.01..100.0f64, 1 => wild()]
}

fn err_names_a_parameter(e: &Error) -> Result<(), TestCaseError> {
    let (name, text) = match e {
        Error::InvalidParameter { name, .. }
        | Error::InvalidInput { name, .. }
        | Error::Infeasible { name, .. } => (name.clone(), e.to_string()),
        other => (String::new(), other.to_string()),
    };
    prop_assert!(
        !name.is_empty(),
        "an error without a parameter name: {text}"
    );
    prop_assert!(
        text.starts_with("invalid ") || text.starts_with("infeasible "),
        "{text}"
    );
    prop_assert!(text.contains(&name), "{text}");
    Ok(())
}

/// Everything a caller reads from a plan is finite: duration, peaks, states at the ends, in
/// the middle and at a wild time (clamped), and a 33-sample grid.
fn finite_plan(p: &Plan, wild_t: f64) -> Result<(), TestCaseError> {
    let d = p.duration();
    prop_assert!(d.is_finite() && d >= 0.0, "duration {d}");
    prop_assert!(p.start_time().is_finite() && p.end_time().is_finite());
    let pk = p.peaks();
    prop_assert!(
        pk.velocity.is_finite() && pk.acceleration.is_finite() && pk.jerk.is_finite(),
        "{pk:?}"
    );
    for t in [
        p.start_time(),
        p.start_time() + 0.5 * d,
        p.end_time(),
        wild_t,
    ] {
        let s = p.eval(t);
        prop_assert!(
            s.position.is_finite()
                && s.velocity.is_finite()
                && s.acceleration.is_finite()
                && s.jerk.is_finite(),
            "state at {t}: {s:?} of {p:?}"
        );
    }
    // A grid of about 33 samples (a subnormal duration rounds the period, so allow a few more).
    if d / 32.0 > 0.0 {
        let s = sample_plan(p, d / 32.0).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(s.len() >= 2 && s.len() <= 64, "{} samples", s.len());
        for col in [&s.time, &s.position, &s.velocity, &s.acceleration, &s.jerk] {
            prop_assert!(col.iter().all(|x| x.is_finite()));
        }
    }
    Ok(())
}

fn check_plan(r: soave_traj::Result<Plan>, wild_t: f64) -> Result<(), TestCaseError> {
    match r {
        Ok(p) => finite_plan(&p, wild_t),
        Err(e) => err_names_a_parameter(&e),
    }
}

fn check_pp(r: soave_traj::Result<PiecewisePolynomial>, t: f64) -> Result<(), TestCaseError> {
    check_plan(r.map(Plan::from), t)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn polynomial_laws(qi in wild(), qf in wild(), vi in wild(), vf in wild(), ai in wild(),
                       af in wild(), t in wild(), at in wild()) {
        check_plan(polynomial::cubic(qi, qf, vi, vf, t), at)?;
        check_plan(polynomial::quintic(qi, qf, vi, vf, ai, af, t), at)?;
        check_plan(polynomial::harmonic(qi, qf, t), at)?;
        check_plan(polynomial::cycloidal(qi, qf, t), at)?;
        for law in laws::ALL {
            check_plan(law.rest_to_rest(qi, qf, t), at)?;
        }
    }

    #[test]
    fn trapezoid_specifications(qi in wild(), qf in wild(), t in limit(), x in limit(),
                                vmax in limit(), amax in limit(), pref in wild(), at in wild()) {
        check_plan(Trapezoid::with_acceleration_time(qi, qf, t, x).map(Trapezoid::into_plan), at)?;
        check_plan(Trapezoid::with_cruise_velocity(qi, qf, t, x).map(Trapezoid::into_plan), at)?;
        check_plan(Trapezoid::with_acceleration(qi, qf, t, x).map(Trapezoid::into_plan), at)?;
        check_plan(Trapezoid::min_time(qi, qf, vmax, amax).map(Trapezoid::into_plan), at)?;
        for p in [None, Some(pref)] {
            check_plan(
                Trapezoid::within_limits(qi, qf, t, vmax, amax, p).map(Trapezoid::into_plan),
                at,
            )?;
        }
    }

    #[test]
    fn double_s(qi in wild(), qf in wild(), vi in wild(), vf in wild(), vmax in limit(),
                amax in limit(), jmax in limit(), t in limit(), at in wild()) {
        let l = JerkLimits::new(vmax, amax, jmax);
        check_plan(DoubleS::min_time(qi, qf, vi, vf, l).map(DoubleS::into_plan), at)?;
        check_plan(DoubleS::min_time(qi, qf, 0.0, 0.0, l).map(DoubleS::into_plan), at)?;
        check_plan(DoubleS::with_duration(qi, qf, t, l).map(DoubleS::into_plan), at)?;
        if let Ok(d) = DoubleS::min_time(qi, qf, vi, vf, l) {
            prop_assert!(d.peak_velocity().is_finite() && d.peak_acceleration().is_finite());
        }
    }

    #[test]
    fn min_durations(h in wild(), vmax in limit(), amax in limit(), jmax in limit(),
                     tau in wild()) {
        for law in laws::ALL {
            for j in [None, Some(jmax)] {
                match law.min_duration(h, vmax, amax, j) {
                    Ok(m) => prop_assert!(m.duration.is_finite() && m.duration >= 0.0, "{m:?}"),
                    Err(e) => err_names_a_parameter(&e)?,
                }
                let l = LawLimits::new(vmax, amax, j);
                check_plan(law.min_time(0.0, h, &Ends::REST, &l), tau)?;
                check_plan(law.within_limits(0.0, h, vmax, &l), tau)?;
            }
            match law.normalized(tau) {
                Ok(s) => prop_assert!(s.iter().all(|x| x.is_finite())),
                Err(e) => err_names_a_parameter(&e)?,
            }
        }
    }

    #[test]
    fn synchronized_joints(qi in prop::collection::vec(wild(), 1..4),
                           qf in prop::collection::vec(wild(), 1..4),
                           vmax in prop::collection::vec(limit(), 1..4),
                           amax in prop::collection::vec(limit(), 1..4),
                           jmax in prop::collection::vec(limit(), 1..4),
                           t in prop::option::of(limit()), at in wild()) {
        for law in laws::ALL {
            let j = (law.name() == "double_s").then_some(jmax.as_slice());
            match synchronize(law, &qi, &qf, &vmax, &amax, j, t) {
                Ok(s) => {
                    prop_assert!(s.duration.is_finite());
                    for axis in s.plan.axes() {
                        finite_plan(axis, at)?;
                    }
                }
                Err(e) => err_names_a_parameter(&e)?,
            }
        }
    }

    #[test]
    fn interpolation_with_given_times(t in prop::collection::vec(wild(), 0..7),
                                      q in prop::collection::vec(wild(), 0..7),
                                      v in prop::collection::vec(wild(), 0..7),
                                      a in wild(), b in wild(), at in wild()) {
        // Half of the cases get increasing times, so the builders are reached.
        let mut ts = t.clone();
        ts.sort_by(f64::total_cmp);
        for t in [&t, &ts] {
            check_pp(hermite(t, &q, &v), at)?;
            check_pp(hermite_heuristic(t, &q), at)?;
            check_pp(polynomial_through(t, &q).map(|f| f.plan), at)?;
            for ends in [
                SplineEnds::Clamped { start: a, end: b },
                SplineEnds::Natural,
                SplineEnds::Acceleration { start: a, end: b },
                SplineEnds::Periodic,
            ] {
                check_pp(cubic_spline(t, &q, ends), at)?;
            }
            for spec in [BlendSpec::Durations(v.clone()), BlendSpec::Accelerations(v.clone())] {
                check_pp(parabolic_blends(t, &q, &spec, None).map(|b| b.plan), at)?;
            }
            match vandermonde_condition(t) {
                Ok(c) => prop_assert!(c >= 1.0 - 1e-12, "condition {c}"),
                Err(e) => err_names_a_parameter(&e)?,
            }
        }
    }

    #[test]
    fn interpolation_from_limits(q in prop::collection::vec(wild(), 0..6), vmax in limit(),
                                 amax in limit(), o in prop::collection::vec(wild(), 0..6),
                                 at in wild()) {
        // Limits exist only through Limits::new, which refuses what the planners could not use
        // and names it (vmax or amax, with the value).
        let limits = match Limits::new(vmax, amax) {
            Ok(l) => [l],
            Err(e) => {
                err_names_a_parameter(&e)?;
                let named = if vmax.is_finite() && vmax > 0.0 { "amax" } else { "vmax" };
                prop_assert!(e.to_string().contains(named), "{e}");
                return Ok(());
            }
        };
        for method in [
            Method::Polynomial,
            Method::Hermite(None),
            Method::Spline(vec![SplineEnds::Natural]),
            Method::Blends(BlendSpec::Accelerations(vec![amax; q.len()])),
        ] {
            match interpolate(&method, &Timing::FromLimits(limits.to_vec()), &[&q]) {
                Ok(r) => {
                    prop_assert!(r.times.iter().all(|x| x.is_finite()));
                    for axis in r.plan.axes() {
                        finite_plan(axis, at)?;
                    }
                }
                Err(e) => err_names_a_parameter(&e)?,
            }
        }
        for overlap in [Overlap::FromLimits, Overlap::Given(o.clone())] {
            match overlapped_trapezoids(&q, limits[0], &overlap) {
                Ok(r) => {
                    for p in r.plans {
                        finite_plan(&p.into(), at)?;
                    }
                }
                Err(e) => err_names_a_parameter(&e)?,
            }
        }
    }

    #[test]
    fn piecewise_polynomials_and_sampling(breaks in prop::collection::vec(wild(), 0..5),
                                          order in 0usize..6,
                                          coeffs in prop::collection::vec(wild(), 0..20),
                                          period in wild(), times in prop::collection::vec(wild(), 0..6),
                                          derivatives in prop_oneof![0usize..6, Just(usize::MAX), Just(10_000_000_000)],
                                          at in wild()) {
        let mut sorted = breaks.clone();
        sorted.sort_by(f64::total_cmp);
        sorted.dedup();
        for b in [breaks.clone(), sorted] {
            let n = b.len().saturating_sub(1);
            let c: Vec<f64> = coeffs.iter().copied().cycle().take(n * order).collect();
            check_pp(PiecewisePolynomial::new(b.clone(), order, coeffs.clone()), at)?;
            let built = PiecewisePolynomial::new(b, order, c);
            check_pp(built.clone(), at)?;
            if let Ok(pp) = built {
                match eval_sorted_multi_vec(&[&pp], &times, derivatives) {
                    Ok(v) => prop_assert!(v.iter().all(|x| x.is_finite())),
                    Err(e) => err_names_a_parameter(&e)?,
                }
                match sample_plan(&pp.into(), period) {
                    Ok(s) => prop_assert!(s.position.iter().all(|x| x.is_finite())),
                    Err(e) => err_names_a_parameter(&e)?,
                }
            }
        }
    }
}
