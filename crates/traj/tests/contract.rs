//! Regressions of issue 13 ("never abort, never hang, never a silent infinity"): each input
//! once killed the process, ran for minutes or returned an infinite certificate. Each must now
//! be an error naming the parameter, or a finite plan of what was asked.

use soave_traj::interp::{
    eval_sorted_multi_vec, hermite, polynomial_through, vandermonde_condition,
    MAX_POLYNOMIAL_POINTS,
};
use soave_traj::{
    grid_len, polynomial, sample_plan, DoubleS, Error, JerkLimits, Plan, Trajectory, MAX_SAMPLES,
};
use std::time::Instant;

fn message(e: &Error) -> String {
    e.to_string()
}

#[test]
fn r13_eval_sorted_refuses_ten_billion_derivatives_before_allocating() {
    let Plan::Piecewise(pp) = polynomial::cubic(0.0, 1.0, 0.0, 0.0, 1.0).unwrap() else {
        panic!("a cubic is piecewise")
    };
    let t: Vec<f64> = (0..10).map(|k| f64::from(k) / 9.0).collect();
    let e = eval_sorted_multi_vec(&[&pp], &t, 10_000_000_000).unwrap_err();
    let m = message(&e);
    assert!(
        m.contains("derivatives") && m.contains("10000000000") && m.contains("0 to 3"),
        "{m}"
    );
    // The bound itself still works: 4 values a sample.
    assert_eq!(eval_sorted_multi_vec(&[&pp], &t, 3).unwrap().len(), 40);
}

#[test]
fn r13_sampling_beyond_the_limit_says_how_many_samples_were_asked_for() {
    let plan = polynomial::cubic(0.0, 1.0, 0.0, 0.0, 1.0).unwrap();
    let e = sample_plan(&plan, 1e-9).unwrap_err();
    let m = message(&e);
    assert!(m.starts_with("invalid period = 0.000000001"), "{m}");
    assert!(m.contains("1000000000 samples"), "{m}");
    assert!(m.contains(&MAX_SAMPLES.to_string()), "{m}");
    // A subnormal period (an infinite count) and a huge duration are refused as well.
    assert!(grid_len(1.0, 5e-324)
        .unwrap_err()
        .to_string()
        .contains("samples"));
    assert!(grid_len(1e300, 1e-3).is_err());
    // The largest grid allowed is exactly MAX_SAMPLES samples.
    let period = 1e-3;
    let duration = (MAX_SAMPLES - 1) as f64 * period;
    assert_eq!(grid_len(duration, period).unwrap(), MAX_SAMPLES);
    assert!(grid_len(duration + 2.0 * period, period).is_err());
}

#[test]
fn r13_a_polynomial_through_thousands_of_points_is_refused_at_once() {
    let t: Vec<f64> = (0..3000).map(|k| f64::from(k) / 2999.0).collect();
    let q: Vec<f64> = t.iter().map(|x| x.sin()).collect();
    let start = Instant::now();
    let e = polynomial_through(&t, &q).unwrap_err();
    let m = message(&e);
    assert!(
        m.contains("3000 points") && m.contains("cubic_spline"),
        "{m}"
    );
    assert!(vandermonde_condition(&t).is_err());
    assert!(start.elapsed().as_secs_f64() < 0.5, "{:?}", start.elapsed());
    // At the limit the fit, its condition and its peaks are finite and quick.
    let n = MAX_POLYNOMIAL_POINTS;
    let t: Vec<f64> = (0..n).map(|k| k as f64 / (n - 1) as f64).collect();
    let q: Vec<f64> = t.iter().map(|x| x.sin()).collect();
    let start = Instant::now();
    let fit = polynomial_through(&t, &q).unwrap();
    let pk = fit.plan.peaks();
    assert!(
        fit.ill_conditioned && fit.condition > 1e16,
        "{}",
        fit.condition
    );
    assert!(pk.velocity.is_finite() && pk.acceleration.is_finite() && pk.jerk.is_finite());
    assert!(start.elapsed().as_secs_f64() < 2.0, "{:?}", start.elapsed());
}

#[test]
fn r13_a_double_s_of_zero_displacement_holds_for_the_duration_asked() {
    let l = JerkLimits::new(5.0, 10.0, 30.0);
    let d = DoubleS::with_duration(1.0, 1.0, 2.0, l).unwrap();
    assert_eq!(d.duration(), 2.0);
    assert_eq!(d.phases().t_v, 2.0);
    assert_eq!(d.peak_velocity(), 0.0);
    assert_eq!(d.peak_jerk(), 0.0);
    let p = d.into_plan();
    assert_eq!(p.duration(), 2.0);
    for t in [0.0, 0.7, 2.0, 3.0] {
        let s = p.eval(t);
        assert_eq!((s.position, s.velocity, s.acceleration), (1.0, 0.0, 0.0));
    }
    assert_eq!(sample_plan(&p, 0.5).unwrap().len(), 5);
    // Zero asked for stays a plan of zero length.
    assert_eq!(
        DoubleS::with_duration(1.0, 1.0, 0.0, l).unwrap().duration(),
        0.0
    );
}

#[test]
fn r13_overflowing_pieces_and_laws_are_errors_not_infinite_peaks() {
    let e = hermite(&[0.0, 1e-200], &[0.0, 1.0], &[0.0, 0.0]).unwrap_err();
    let m = message(&e);
    assert!(
        m.starts_with("invalid t:") && m.contains("too short"),
        "{m}"
    );
    for law in [polynomial::harmonic, polynomial::cycloidal] {
        let e = law(0.0, 1.0, 1e-110).unwrap_err();
        let m = message(&e);
        assert!(
            m.starts_with("invalid duration = 0.") && m.contains("f64"),
            "{m}"
        );
        // The shortest durations that still fit give finite certificates.
        let p = law(0.0, 1.0, 1e-100).unwrap();
        let pk = p.peaks();
        assert!(pk.velocity.is_finite() && pk.acceleration.is_finite() && pk.jerk.is_finite());
    }
    // A cubic whose coefficients are finite but whose jerk (6 a3) is not.
    let e = polynomial::cubic(0.0, 1.5e307, 0.0, 0.0, 1.0).unwrap_err();
    assert!(message(&e).starts_with("invalid duration = 1:"), "{e}");
    assert!(polynomial::cubic_coefficients(0.0, 1.5e307, 0.0, 0.0, 1.0).is_ok());
}

#[test]
fn r13_overlapped_trapezoids_whose_total_time_overflows_are_an_error() {
    // Found by the fuzz under debug assertions: a displacement of f64::MAX at 0.01 rad/s² makes
    // the total time infinite, every break merged into one, and a plan without pieces.
    use soave_traj::interp::{overlapped_trapezoids, Limits, Overlap};
    let q = [0.0, f64::MAX, 0.0];
    let limits = Limits::new(2.445666915808758, 0.01).unwrap();
    for overlap in [Overlap::FromLimits, Overlap::Given(vec![])] {
        let e = overlapped_trapezoids(&q, limits, &overlap).unwrap_err();
        let m = message(&e);
        assert!(
            m.contains("overflow") || m.contains("finite") || m.contains("overlap"),
            "{m}"
        );
    }
}
