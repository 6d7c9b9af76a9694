//! The input contract of soave-geom (docs/contract.md), fuzzed with proptest: paths and timed
//! paths built from any floats (NaN, ±inf, subnormals, 1e±300, zeros) never panic; `Ok`
//! means a finite length, duration, peaks and states; `Err` names a parameter. Cases:
//! `SOAVE_FUZZ` (default 256); `SOAVE_FUZZ=100000 cargo test --release -p soave-geom --test
//! fuzz_geom` for a long run.

use nalgebra::Vector3;
use proptest::prelude::*;
use soave_geom::*;
use soave_testkit::fuzz::{config, wild};
use soave_traj::LawSpec;

fn point() -> impl Strategy<Value = Vector3<f64>> {
    (wild(), wild(), wild()).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

fn named(e: &Error) -> std::result::Result<(), TestCaseError> {
    let text = e.to_string();
    prop_assert!(
        text.starts_with("invalid ")
            || text.starts_with("degenerate ")
            || text.starts_with("infeasible "),
        "{text}"
    );
    Ok(())
}

fn check_timed<P: Path>(
    r: Result<TimedPath<P>>,
    at: f64,
) -> std::result::Result<(), TestCaseError> {
    let tp = match r {
        Ok(tp) => tp,
        Err(e) => return named(&e),
    };
    let d = tp.duration();
    prop_assert!(d.is_finite() && d >= 0.0, "duration {d}");
    let pk = tp.peaks();
    prop_assert!(
        pk.speed.is_finite() && pk.acceleration.is_finite(),
        "{pk:?}"
    );
    for t in [0.0, 0.5 * d, d, at] {
        let st = tp.eval(t);
        prop_assert!(
            st.position.iter().all(|x| x.is_finite())
                && st.velocity.iter().all(|x| x.is_finite())
                && st.acceleration.iter().all(|x| x.is_finite()),
            "state at {t}: {st:?}"
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn segments_arcs_and_polylines(a in point(), b in point(), c in point(), d in point(),
                                   r in wild(), vmax in wild(), amax in wild(), at in wild(),
                                   law in 0usize..4) {
        let spec = match law {
            0 => LawSpec::parse("trapezoid", None),
            1 => LawSpec::parse("quintic", None),
            2 => LawSpec::parse("cycloidal", None),
            _ => LawSpec::parse("double_s", Some(vmax.abs() * 10.0)),
        };
        let spec = match spec {
            Ok(s) => s,
            Err(e) => { prop_assert!(e.to_string().contains("max_jerk"), "{e}"); return Ok(()); }
        };
        match Segment::new(a, b) {
            Ok(s) => {
                prop_assert!(s.length().is_finite());
                check_timed(TimedPath::min_time(s, spec, vmax, amax), at)?;
            }
            Err(e) => named(&e)?,
        }
        match Arc::through(a, b, c) {
            Ok(arc) => {
                prop_assert!(
                    arc.length().is_finite() && arc.radius().is_finite(),
                    "arc through {a:?}, {b:?}, {c:?}: length {}, radius {}",
                    arc.length(),
                    arc.radius()
                );
                check_timed(TimedPath::min_time(arc, spec, vmax, amax), at)?;
            }
            Err(e) => named(&e)?,
        }
        for rounding in [Rounding::Radius(r), Rounding::Tolerance(r)] {
            match Composite::rounded(&[a, b, c, d], rounding) {
                Ok(p) => {
                    prop_assert!(p.length().is_finite() && p.max_curvature().is_finite());
                    check_timed(TimedPath::min_time(p, spec, vmax, amax), at)?;
                }
                Err(e) => named(&e)?,
            }
        }
    }
}

/// What the fuzz found once it drew the floats of soave-testkit (those of the traj fuzz).
#[test]
fn fuzz_regressions_huge_paths_and_limits() {
    // A 1.3e77 m segment at limits of 1e300: sdot^2 overflows, the straight path has no
    // normal acceleration; it was 0 * inf = NaN in the peaks and the states.
    let seg = Segment::new(Vector3::new(0.0, 1.328e77, 0.0), Vector3::zeros()).unwrap();
    let tp = TimedPath::min_time(
        seg,
        LawSpec::parse("trapezoid", None).unwrap(),
        1e300,
        1e300,
    )
    .unwrap();
    let pk = tp.peaks();
    assert_eq!(pk.acceleration, pk.tangential_acceleration);
    assert!(
        pk.acceleration.is_finite() && pk.speed.is_finite(),
        "{pk:?}"
    );
    for t in [0.0, 0.3 * tp.duration(), tp.duration()] {
        let st = tp.eval(t);
        assert!(
            st.acceleration
                .iter()
                .chain(&st.jerk)
                .all(|x| x.is_finite()),
            "{st:?}"
        );
    }
    // An arc through points of 1e130 m: the cross products squared overflowed (NaN centre).
    let (a, b, c) = (
        Vector3::new(0.0, 0.0, 1.6),
        Vector3::zeros(),
        Vector3::new(0.0, 1.2, 0.0),
    );
    let unit = Arc::through(a, b, c).unwrap();
    let big = Arc::through(a * 1e130, b * 1e130, c * 1e130).unwrap();
    assert!((big.radius() / (unit.radius() * 1e130) - 1.0).abs() < 1e-14);
    assert!((big.length() / (unit.length() * 1e130) - 1.0).abs() < 1e-14);
    // amax = f64::MAX on an arc: the certified bound hypot(sddot, sdot^2 kappa) overflows;
    // an error naming the limit, not an infinite peak.
    let e = TimedPath::min_time(
        unit,
        LawSpec::parse("trapezoid", None).unwrap(),
        1e300,
        f64::MAX,
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .starts_with(&format!("invalid max_acceleration = {}", f64::MAX))
            && e.to_string().contains("inf m/s²"),
        "{e}"
    );
}
