//! # soave-testkit: what every test crate of soave shares (dev-only, never published)
//!
//! - [`sweep`]: the size of the seeded random sweeps, from the one environment variable
//!   `SOAVE_SWEEP` (default 2000), parsed by one rule: an unparsable value fails the test run
//!   loudly instead of silently running the default.
//! - [`fuzz_cases`]: the number of proptest cases of the `fuzz_*` targets, from `SOAVE_FUZZ`
//!   (default 256; `SOAVE_FUZZ=100000` for a long run); [`fuzz::config`] and [`fuzz::wild`],
//!   the proptest settings and the float generator those targets share.
//! - [`dense_max`], [`dense_peaks`] and [`check_tight`]: a certificate must be sound (no sample
//!   above it) **and tight** (equal to the dense maximum within a tolerance), so a peak that
//!   over-reports twofold fails as surely as one that under-reports.
#![deny(missing_docs)]

use soave_traj::{Peaks, PiecewisePolynomial, Plan, Trajectory};

/// The default sweep size.
pub const DEFAULT_SWEEP: usize = 2000;
/// The default number of fuzz cases per target.
pub const DEFAULT_FUZZ: u32 = 256;

/// Reads a positive count from the environment variable `name`, `default` when it is unset.
///
/// # Panics
/// When the variable is set but is not a positive integer (`SOAVE_SWEEP=2k`): a misspelt size
/// must not quietly run the default.
#[must_use]
pub fn count_from_env(name: &str, default: usize) -> usize {
    match std::env::var(name) {
        Err(std::env::VarError::NotPresent) => default,
        Err(e) => panic!("{name}: {e}"),
        Ok(s) => match s.trim().replace('_', "").parse::<usize>() {
            Ok(n) if n > 0 => n,
            _ => panic!("{name} = {s:?}: give a positive integer (e.g. {name}=200)"),
        },
    }
}

/// The sweep size: `SOAVE_SWEEP` (default [`DEFAULT_SWEEP`]).
///
/// # Panics
/// As [`count_from_env`].
#[must_use]
pub fn sweep() -> usize {
    count_from_env("SOAVE_SWEEP", DEFAULT_SWEEP)
}

/// The sweep size divided by `div` (for costlier cases), at least 1.
///
/// # Panics
/// As [`count_from_env`].
#[must_use]
pub fn sweep_div(div: usize) -> usize {
    (sweep() / div.max(1)).max(1)
}

/// The number of proptest cases of a fuzz target: `SOAVE_FUZZ` (default [`DEFAULT_FUZZ`]).
///
/// # Panics
/// As [`count_from_env`], and for a count beyond `u32`.
#[must_use]
pub fn fuzz_cases() -> u32 {
    let n = count_from_env("SOAVE_FUZZ", DEFAULT_FUZZ as usize);
    u32::try_from(n).unwrap_or_else(|_| panic!("SOAVE_FUZZ = {n}: at most {}", u32::MAX))
}

/// What the `fuzz_*` proptest targets of every crate share.
pub mod fuzz {
    use proptest::prelude::*;
    use proptest::test_runner::Config;

    /// The targets' proptest settings: [`crate::fuzz_cases`] cases, no failure files (a
    /// failure prints its shrunk input; `PROPTEST_RNG_SEED` repeats a run).
    #[must_use]
    pub fn config() -> Config {
        Config {
            cases: crate::fuzz_cases(),
            failure_persistence: None,
            ..Config::default()
        }
    }

    /// Floats that break things: NaN, infinities, zeros of both signs, subnormals, the
    /// extremes of the exponent range, and ordinary values of every magnitude.
    pub fn wild() -> impl Strategy<Value = f64> {
        prop_oneof![
            1 => Just(f64::NAN),
            1 => Just(f64::INFINITY),
            1 => Just(f64::NEG_INFINITY),
            2 => Just(0.0),
            1 => Just(-0.0),
            1 => Just(5e-324),
            1 => Just(-2.5e-310),
            1 => Just(1e300),
            1 => Just(-1e300),
            1 => Just(1e-300),
            1 => Just(f64::MAX),
            6 => -10.0..10.0f64,
            4 => (-300.0..300.0f64, any::<bool>()).prop_map(|(e, neg)| {
                let m = 10f64.powf(e);
                if neg {
                    -m
                } else {
                    m
                }
            }),
        ]
    }
}

/// Samples per piece (or per plan) of the dense search, before the refinement.
pub const DENSE_SAMPLES: usize = 64;

/// Relative tolerance of [`check_tight`]: the certificate may exceed the dense maximum by this
/// fraction (the refined search finds an interior maximum to about 1e-12; the rest is slack
/// for rounding in large or long plans).
pub const TIGHT_TOLERANCE: f64 = 1e-7;

/// The maximum of `|f|` over `[a, b]`: `samples + 1` equally spaced values, then a golden-
/// section search between the neighbours of every local maximum of the samples (the true
/// maximum of a smooth `|f|` lies in one of those brackets once the samples resolve its shape;
/// two near-equal humps are both refined).
pub fn dense_max(f: impl Fn(f64) -> f64, a: f64, b: f64, samples: usize) -> f64 {
    let n = samples.max(2);
    let x = |k: usize| {
        if k == n {
            b
        } else {
            a + (b - a) * (k as f64 / n as f64)
        }
    };
    let v: Vec<f64> = (0..=n).map(|k| f(x(k)).abs()).collect();
    let mut best = v.iter().copied().fold(0.0, f64::max);
    for k in 0..=n {
        let left = if k == 0 { f64::NEG_INFINITY } else { v[k - 1] };
        let right = if k == n { f64::NEG_INFINITY } else { v[k + 1] };
        if v[k] >= left && v[k] >= right {
            best = best.max(golden_max(&f, x(k.saturating_sub(1)), x((k + 1).min(n))));
        }
    }
    best
}

/// Golden-section search for the maximum of `|f|` on `[lo, hi]`; the best value seen.
fn golden_max(f: &impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut f1, mut f2) = (f(x1).abs(), f(x2).abs());
    let mut best = f1.max(f2);
    for _ in 0..80 {
        if f1 > f2 {
            hi = x2;
            (x2, f2) = (x1, f1);
            x1 = hi - g * (hi - lo);
            f1 = f(x1).abs();
        } else {
            lo = x1;
            (x1, f1) = (x2, f2);
            x2 = lo + g * (hi - lo);
            f2 = f(x2).abs();
        }
        best = best.max(f1).max(f2);
    }
    best
}

/// The dense maxima of `|velocity|`, `|acceleration|` and `|jerk|` of a plan: each piece of a
/// piecewise polynomial searched on its own closed interval (both one-sided values at every
/// break count, as in the certificate), a harmonic or cycloidal law over its duration.
#[must_use]
pub fn dense_peaks(plan: &Plan) -> Peaks {
    match plan {
        Plan::Piecewise(pp) => dense_piecewise(pp),
        other => {
            let (a, b) = (other.start_time(), other.end_time());
            Peaks {
                velocity: dense_max(|t| other.eval(t).velocity, a, b, DENSE_SAMPLES * 4),
                acceleration: dense_max(|t| other.eval(t).acceleration, a, b, DENSE_SAMPLES * 4),
                jerk: dense_max(|t| other.eval(t).jerk, a, b, DENSE_SAMPLES * 4),
                acceleration_continuous: other.peaks().acceleration_continuous,
            }
        }
    }
}

/// [`dense_peaks`] of a piecewise polynomial.
#[must_use]
pub fn dense_piecewise(pp: &PiecewisePolynomial) -> Peaks {
    let b = pp.breaks();
    let mut pk = Peaks {
        acceleration_continuous: pp.peaks().acceleration_continuous,
        ..Peaks::default()
    };
    for i in 0..pp.pieces() {
        let (lo, hi) = (b[i], b[i + 1]);
        let at = |t: f64| pp.eval_in_piece(i, t);
        pk.velocity = pk
            .velocity
            .max(dense_max(|t| at(t).velocity, lo, hi, DENSE_SAMPLES));
        pk.acceleration =
            pk.acceleration
                .max(dense_max(|t| at(t).acceleration, lo, hi, DENSE_SAMPLES));
        pk.jerk = pk
            .jerk
            .max(dense_max(|t| at(t).jerk, lo, hi, DENSE_SAMPLES));
    }
    pk
}

/// Checks one certified value against its dense maximum: `dense <= certified` (sound, up to
/// rounding) and `certified <= dense (1 + TIGHT_TOLERANCE) + abs` (tight). `abs` is the
/// absolute slack where the value is rounding noise (a jerk of 1e-300 against 0).
///
/// # Errors
/// A message naming `what` and both numbers.
pub fn check_value(what: &str, certified: f64, dense: f64, abs: f64) -> Result<(), String> {
    if !(certified.is_finite() && dense.is_finite()) {
        return Err(format!(
            "{what}: certified {certified}, dense {dense}: not finite"
        ));
    }
    let slack = TIGHT_TOLERANCE * dense.abs().max(certified.abs()) + abs;
    if dense > certified + slack {
        return Err(format!(
            "{what}: certified {certified} is beaten by the dense maximum {dense} (unsound)"
        ));
    }
    if certified > dense + slack {
        return Err(format!(
            "{what}: certified {certified} over-reports the dense maximum {dense} by a factor {:.6} (not tight)",
            certified / dense
        ));
    }
    Ok(())
}

/// Checks that `plan.peaks()` is sound and tight against [`dense_peaks`] for the velocity,
/// the acceleration and the jerk.
///
/// # Errors
/// The first quantity whose certificate is not, with both numbers.
pub fn check_tight(plan: &Plan) -> Result<(), String> {
    let (c, d) = (plan.peaks(), dense_peaks(plan));
    let abs = 1e-300;
    check_value("velocity", c.velocity, d.velocity, abs)?;
    check_value("acceleration", c.acceleration, d.acceleration, abs)?;
    check_value("jerk", c.jerk, d.jerk, abs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use soave_traj::polynomial;

    #[test]
    fn dense_max_finds_an_interior_peak_between_samples() {
        // |sin| peaks at pi/2, which no sample of 7 hits.
        let m = dense_max(f64::sin, 0.0, 3.0, 7);
        assert!((m - 1.0).abs() < 1e-12, "{m}");
    }

    #[test]
    fn dense_max_refines_every_hump_not_only_the_best_sample() {
        // Two humps: 1.0 at x = 0.5 and 1.0001 at x = 2.5, neither sampled exactly; the
        // samples' best lies on the lower hump.
        let f = |x: f64| {
            (1.0 - (x - 0.5).powi(2))
                .max(1.0001 - 30.0 * (x - 2.5).powi(2))
                .max(0.0)
        };
        let m = dense_max(f, 0.0, 3.0, 7);
        assert!((m - 1.0001).abs() < 1e-12, "{m}");
    }

    #[test]
    fn a_cubic_certificate_is_tight_and_a_doubled_one_is_not() {
        let p = polynomial::cubic(10.0, 30.0, 0.0, 0.0, 1.0).unwrap();
        check_tight(&p).unwrap();
        let d = dense_peaks(&p);
        assert!((d.velocity - 30.0).abs() < 1e-9 && (d.acceleration - 120.0).abs() < 1e-9);
        let e = check_value("velocity", 2.0 * d.velocity, d.velocity, 0.0).unwrap_err();
        assert!(e.contains("not tight") && e.contains("2.000000"), "{e}");
        let e = check_value("velocity", 0.5 * d.velocity, d.velocity, 0.0).unwrap_err();
        assert!(e.contains("unsound"), "{e}");
    }

    #[test]
    fn harmonic_and_cycloidal_certificates_are_tight() {
        check_tight(&polynomial::harmonic(0.0, 10.0, 8.0).unwrap()).unwrap();
        check_tight(&polynomial::cycloidal(-1.0, 2.0, 0.3).unwrap()).unwrap();
    }

    #[test]
    fn counts_parse_by_one_rule() {
        // The variable names are this test's own, so parallel tests do not see them.
        std::env::set_var("SOAVE_TESTKIT_PROBE_A", "1_000");
        assert_eq!(count_from_env("SOAVE_TESTKIT_PROBE_A", 7), 1000);
        assert_eq!(count_from_env("SOAVE_TESTKIT_PROBE_UNSET", 7), 7);
        std::env::set_var("SOAVE_TESTKIT_PROBE_B", "2k");
        let r = std::panic::catch_unwind(|| count_from_env("SOAVE_TESTKIT_PROBE_B", 7));
        assert!(r.is_err());
        std::env::set_var("SOAVE_TESTKIT_PROBE_C", "0");
        assert!(std::panic::catch_unwind(|| count_from_env("SOAVE_TESTKIT_PROBE_C", 7)).is_err());
    }
}
