//! Part II in Python: motion through given points (polynomial, Hermite cubics, cubic splines,
//! parabolic blends, overlapped trapezoids), one joint (`q` of shape (n,)) → `Plan`, several
//! joints (`q` of shape (n, m)) → `MultiPlan`; times given, or derived from vmax/amax.

use crate::arrays;
use crate::errors::{IntoPy, InvalidInputError};
use crate::plan::{PyMultiPlan, PyPlan};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use soave_traj::interp::timing::{build_with_times, interpolate, Method, Timing};
use soave_traj::interp::{self, BlendSpec, Limits, Overlap, SplineEnds};
use soave_traj::{MultiPlan, PiecewisePolynomial, Plan};

/// Positions as joint columns: a 1-D array is one joint, a 2-D array (n, m) is m joints.
struct Joints {
    columns: Vec<Vec<f64>>,
    multi: bool,
}

impl Joints {
    fn refs(&self) -> Vec<&[f64]> {
        self.columns.iter().map(Vec::as_slice).collect()
    }
    fn len(&self) -> usize {
        self.columns.len()
    }
    fn points(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }
}

/// Splits row-major (n, m) values into m columns.
fn columns_of(v: &[f64], n: usize, m: usize) -> Vec<Vec<f64>> {
    (0..m)
        .map(|j| (0..n).map(|i| v[i * m + j]).collect())
        .collect()
}

fn joints_of(q: &Bound<'_, PyAny>, name: &str) -> PyResult<Joints> {
    joints_from(arrays::array(q, name)?, name)
}

fn joints_from(a: arrays::Floats, name: &str) -> PyResult<Joints> {
    match *a.shape.as_slice() {
        [_] => Ok(Joints {
            columns: vec![a.values],
            multi: false,
        }),
        [n, m] if m >= 1 => Ok(Joints {
            columns: columns_of(&a.values, n, m),
            multi: true,
        }),
        _ => Err(arrays::shape_error(
            name,
            &a.shape,
            "(n,) for one joint or (n, m) with m >= 1 for m joints",
        )),
    }
}

/// A scalar or one value per item, broadcast to `count`.
fn per(obj: &Bound<'_, PyAny>, name: &str, count: usize, what: &str) -> PyResult<Vec<f64>> {
    let v = arrays::vector(obj, name)?;
    match v.len() {
        1 => Ok(vec![v[0]; count]),
        k if k == count => Ok(v),
        k => Err(InvalidInputError::new_err(format!(
            "invalid {name}: has {k} values; give one, or one per {what} ({count})"
        ))),
    }
}

/// Given times: a 1-D array.
fn times_of(t: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let a = arrays::array(t, "t")?;
    if a.ndim() != 1 {
        return Err(arrays::shape_error("t", &a.shape, "a 1-D array (n,)"));
    }
    Ok(a.values)
}

fn limits_of(
    vmax: Option<&Bound<'_, PyAny>>,
    amax: Option<&Bound<'_, PyAny>>,
    m: usize,
) -> PyResult<Option<Vec<Limits>>> {
    match (vmax, amax) {
        (None, None) => Ok(None),
        (Some(v), Some(a)) => {
            let v = per(v, "vmax", m, "joint")?;
            let a = per(a, "amax", m, "joint")?;
            v.iter()
                .zip(&a)
                .map(|(&v, &a)| Limits::new(v, a))
                .collect::<Result<Vec<_>, _>>()
                .py()
                .map(Some)
        }
        _ => Err(InvalidInputError::new_err(
            "invalid vmax/amax: give both (or neither, with the times t)",
        )),
    }
}

fn wrap(
    py: Python<'_>,
    mut plans: Vec<PiecewisePolynomial>,
    condition: Option<f64>,
    multi: bool,
    law: &str,
    mut info: Vec<(String, f64)>,
) -> PyResult<Py<PyAny>> {
    if let Some(c) = condition {
        info.push(("condition".into(), c));
        info.push((
            "ill_conditioned".into(),
            f64::from(u8::from(c.is_nan() || c > interp::CONDITION_WARNING)),
        ));
    }
    if multi {
        let inner = MultiPlan::new(plans.into_iter().map(Plan::from).collect(), None).py()?;
        Ok(Bound::new(
            py,
            PyMultiPlan {
                inner,
                law: law.into(),
            },
        )?
        .into_any()
        .unbind())
    } else {
        let p = Plan::from(plans.pop().expect("one joint"));
        Ok(Bound::new(py, PyPlan::new(p, law, info))?
            .into_any()
            .unbind())
    }
}

/// Builds with the given times or derives them from the limits.
fn run(
    method: Method,
    t: Option<&Bound<'_, PyAny>>,
    joints: &Joints,
    limits: &Option<Vec<Limits>>,
) -> PyResult<(Vec<PiecewisePolynomial>, Option<f64>)> {
    let refs = joints.refs();
    match (t, limits) {
        (Some(t), _) => {
            let ts = times_of(t)?;
            let plans = build_with_times(&method, &ts, &refs).py()?;
            let cond = matches!(method, Method::Polynomial)
                .then(|| interp::vandermonde_condition(&ts))
                .transpose()
                .py()?;
            Ok((plans, cond))
        }
        (None, Some(l)) => {
            let r = interpolate(&method, &Timing::FromLimits(l.clone()), &refs).py()?;
            let plans = r
                .plan
                .axes()
                .iter()
                .map(|p| match p {
                    Plan::Piecewise(pp) => pp.clone(),
                    _ => unreachable!("interpolation plans are piecewise polynomials"),
                })
                .collect();
            Ok((plans, r.condition))
        }
        (None, None) => Err(InvalidInputError::new_err(
            "invalid t: None needs vmax and amax to derive the times",
        )),
    }
}

/// The polynomial of degree n-1 through n points (Newton's divided differences, no matrix
/// inverse). `t` [s] of shape (n,) (None: derived from vmax/amax), `q` of shape (n,) or (n, m)
/// [rad or any unit]. A one-joint plan reports `info["condition"]`, the 2-norm condition number
/// of the Vandermonde matrix on `t`, and `info["ill_conditioned"]` (1.0 above 1e8).
#[pyfunction]
#[pyo3(signature = (t, q, *, vmax = None, amax = None))]
fn polynomial_through(
    py: Python<'_>,
    t: Option<&Bound<'_, PyAny>>,
    q: &Bound<'_, PyAny>,
    vmax: Option<&Bound<'_, PyAny>>,
    amax: Option<&Bound<'_, PyAny>>,
) -> PyResult<Py<PyAny>> {
    let joints = joints_of(q, "q")?;
    let multi = joints.multi;
    let limits = limits_of(vmax, amax, joints.len())?;
    let (plans, cond) = run(Method::Polynomial, t, &joints, &limits)?;
    wrap(py, plans, cond, multi, "polynomial", vec![])
}

/// Piecewise cubics through the points with velocities `v` at the points (same shape as `q`,
/// [unit/s]); `v=None` uses the lecture's heuristic velocities. `t` [s] (None: derived from
/// vmax [unit/s] and amax [unit/s²]). Continuous velocity; the acceleration jumps at the points.
#[pyfunction]
#[pyo3(signature = (t, q, v = None, *, vmax = None, amax = None))]
fn hermite(
    py: Python<'_>,
    t: Option<&Bound<'_, PyAny>>,
    q: &Bound<'_, PyAny>,
    v: Option<&Bound<'_, PyAny>>,
    vmax: Option<&Bound<'_, PyAny>>,
    amax: Option<&Bound<'_, PyAny>>,
) -> PyResult<Py<PyAny>> {
    let joints = joints_of(q, "q")?;
    let multi = joints.multi;
    let limits = limits_of(vmax, amax, joints.len())?;
    let vel = match v {
        None => None,
        Some(v) => {
            let vj = joints_of(v, "v")?;
            if vj.multi != multi || vj.len() != joints.len() {
                return Err(InvalidInputError::new_err(format!(
                    "invalid v: has {} joint(s); expected the shape of q ({} joint(s))",
                    vj.len(),
                    joints.len()
                )));
            }
            Some(vj.columns)
        }
    };
    let law = if vel.is_some() {
        "hermite"
    } else {
        "hermite_heuristic"
    };
    let (plans, _) = run(Method::Hermite(vel), t, &joints, &limits)?;
    wrap(py, plans, None, multi, law, vec![])
}

/// The cubic spline through the points (C², O(n)). `bc`: "clamped" (end velocities `start`,
/// `end` [unit/s], default 0), "natural" (zero end accelerations), "periodic" (needs
/// q[0] == q[-1]), "acceleration" (end accelerations `start`, `end` [unit/s²]). `start`/`end`
/// are scalars or one per joint. `t` [s] (None: derived from vmax and amax).
#[pyfunction]
#[pyo3(signature = (t, q, bc = "clamped", start = None, end = None, *, vmax = None, amax = None))]
#[allow(clippy::too_many_arguments)]
fn cubic_spline(
    py: Python<'_>,
    t: Option<&Bound<'_, PyAny>>,
    q: &Bound<'_, PyAny>,
    bc: &str,
    start: Option<&Bound<'_, PyAny>>,
    end: Option<&Bound<'_, PyAny>>,
    vmax: Option<&Bound<'_, PyAny>>,
    amax: Option<&Bound<'_, PyAny>>,
) -> PyResult<Py<PyAny>> {
    let qa = arrays::array(q, "q")?;
    // (n, m) positions with given times take the row-major path (no split into columns).
    let rows = qa.ndim() == 2 && t.is_some();
    let m = if rows { qa.shape[1] } else { 0 };
    let (joints, qs) = if rows {
        let j = Joints {
            columns: vec![],
            multi: true,
        };
        (j, qa.values)
    } else {
        (joints_from(qa, "q")?, vec![])
    };
    let multi = joints.multi;
    let m = if rows { m } else { joints.len() };
    let limits = limits_of(vmax, amax, m)?;
    let value = |o: Option<&Bound<'_, PyAny>>, name: &str| -> PyResult<Vec<f64>> {
        match o {
            None => Ok(vec![0.0; m]),
            Some(x) => per(x, name, m, "joint"),
        }
    };
    let (s, e) = (value(start, "start")?, value(end, "end")?);
    let ends: Vec<SplineEnds> = match bc {
        "clamped" => (0..m).map(|j| SplineEnds::Clamped { start: s[j], end: e[j] }).collect(),
        "acceleration" => (0..m).map(|j| SplineEnds::Acceleration { start: s[j], end: e[j] }).collect(),
        "natural" | "periodic" => {
            if start.is_some() || end.is_some() {
                return Err(InvalidInputError::new_err(format!("invalid start/end: bc = {bc:?} takes no end values")));
            }
            vec![if bc == "natural" { SplineEnds::Natural } else { SplineEnds::Periodic }]
        }
        other => {
            return Err(InvalidInputError::new_err(format!(
                "invalid bc = {other:?}: allowed are \"clamped\", \"natural\", \"periodic\", \"acceleration\""
            )))
        }
    };
    if let (Some(tt), true) = (t, rows) {
        let ts = times_of(tt)?;
        if m == 0 {
            return Err(InvalidInputError::new_err(format!(
                "invalid q: has shape ({}, 0); at least one joint is needed",
                ts.len()
            )));
        }
        // Without the GIL: a long spline takes milliseconds that other Python threads can use.
        // `ts` and `qs` are copies (arrays::array), so those threads may change the arrays.
        let plans = py
            .detach(|| interp::cubic_spline_rows(&ts, &qs, m, &ends))
            .py()?;
        return wrap(py, plans, None, multi, "cubic_spline", vec![]);
    }
    let (plans, _) = run(Method::Spline(ends), t, &joints, &limits)?;
    wrap(py, plans, None, multi, "cubic_spline", vec![])
}

/// Linear segments with parabolic blends through via points (passes near the intermediate
/// points; starts and stops at rest at the ends). Give exactly one of `durations` [s] or
/// `accelerations` [unit/s², magnitudes]: a scalar or one per point. With `t` given, `vmax`/
/// `amax` are checked (an error if exceeded); with `t=None` the times are derived from them
/// (accelerations required, default amax).
#[pyfunction]
#[pyo3(signature = (t, q, *, durations = None, accelerations = None, vmax = None, amax = None))]
fn parabolic_blends(
    py: Python<'_>,
    t: Option<&Bound<'_, PyAny>>,
    q: &Bound<'_, PyAny>,
    durations: Option<&Bound<'_, PyAny>>,
    accelerations: Option<&Bound<'_, PyAny>>,
    vmax: Option<&Bound<'_, PyAny>>,
    amax: Option<&Bound<'_, PyAny>>,
) -> PyResult<Py<PyAny>> {
    let joints = joints_of(q, "q")?;
    let multi = joints.multi;
    let n = joints.points();
    let limits = limits_of(vmax, amax, joints.len())?;
    let spec = match (durations, accelerations) {
        (Some(d), None) => BlendSpec::Durations(per(d, "durations", n, "point")?),
        (None, Some(a)) => BlendSpec::Accelerations(per(a, "accelerations", n, "point")?),
        (None, None) if t.is_none() => match &limits {
            Some(l) => BlendSpec::Accelerations(vec![
                l.iter()
                    .map(|x| x.amax())
                    .fold(f64::INFINITY, f64::min);
                n
            ]),
            None => {
                return Err(InvalidInputError::new_err(
                    "invalid t: None needs vmax and amax to derive the times",
                ))
            }
        },
        _ => {
            return Err(InvalidInputError::new_err(
                "invalid durations/accelerations: give exactly one of them",
            ))
        }
    };
    if let (Some(t), Some(lims)) = (t, &limits) {
        // Times given: build each joint with its limits checked.
        let tv = times_of(t)?;
        let mut plans = Vec::with_capacity(joints.len());
        for (j, q) in joints.refs().iter().enumerate() {
            plans.push(
                interp::parabolic_blends(&tv, q, &spec, Some(&lims[j]))
                    .py()?
                    .plan,
            );
        }
        return wrap(py, plans, None, multi, "parabolic_blends", vec![]);
    }
    let (plans, _) = run(Method::Blends(spec), t, &joints, &limits)?;
    wrap(py, plans, None, multi, "parabolic_blends", vec![])
}

/// Overlapped trapezoids through the positions `q` ((n,) or (n, m)), starting at t = 0: each
/// segment is a minimum-time trapezoid under `vmax` [unit/s] and `amax` [unit/s²] (shared
/// duration across joints), and the next starts `overlap` seconds before the previous ends
/// (None: chosen from the limits; a scalar or one per intermediate point). The limits are
/// certified on the analytic peaks.
#[pyfunction]
#[pyo3(signature = (q, vmax, amax, overlap = None))]
fn overlapped_trapezoids(
    py: Python<'_>,
    q: &Bound<'_, PyAny>,
    vmax: &Bound<'_, PyAny>,
    amax: &Bound<'_, PyAny>,
    overlap: Option<&Bound<'_, PyAny>>,
) -> PyResult<Py<PyAny>> {
    let joints = joints_of(q, "q")?;
    let multi = joints.multi;
    let limits = limits_of(Some(vmax), Some(amax), joints.len())?.expect("both given");
    let n = joints.points();
    let ov = match overlap {
        None => Overlap::FromLimits,
        Some(o) => Overlap::Given(per(
            o,
            "overlap",
            n.saturating_sub(2),
            "intermediate point",
        )?),
    };
    let r = interp::overlapped_trapezoids_multi(&joints.refs(), &limits, &ov).py()?;
    let info = vec![("segments".to_string(), r.durations.len() as f64)];
    wrap(py, r.plans, None, multi, "overlapped_trapezoids", info)
}

/// The 2-norm condition number of the Vandermonde matrix T[i][j] = t_i^j (ratio of the extreme
/// singular values, one-sided Jacobi SVD).
#[pyfunction]
fn vandermonde_condition(t: &Bound<'_, PyAny>) -> PyResult<f64> {
    let t = arrays::vector(t, "t")?;
    arrays::finite("t", &t, "every time")?;
    interp::vandermonde_condition(&t).py()
}

/// The lecture's heuristic velocities [unit/s] at the points (t [s], q of shape (n,)).
#[pyfunction]
fn heuristic_velocities<'py>(
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let v = interp::heuristic_velocities(&times_of(t)?, &arrays::vector(q, "q")?).py()?;
    Ok(PyArray1::from_vec(py, v))
}

fn piecewise(p: &Plan) -> PyResult<&soave_traj::PiecewisePolynomial> {
    match p {
        Plan::Piecewise(pp) => Ok(pp),
        _ => Err(InvalidInputError::new_err(
            "invalid plan: eval_sorted needs a piecewise-polynomial plan",
        )),
    }
}

/// Joint-samples from which an evaluation releases the GIL.
const DETACH_FROM: usize = 1 << 14;

/// Fast evaluation at many times [s] (fastest when increasing): position and derivatives up to
/// `derivatives` (0..3). A Plan gives shape (n, derivatives+1); a MultiPlan (n, axes,
/// derivatives+1). Times are clamped to the plan's interval.
#[pyfunction]
#[pyo3(signature = (plan, t, derivatives = None))]
fn eval_sorted(
    py: Python<'_>,
    plan: &Bound<'_, PyAny>,
    t: &Bound<'_, PyAny>,
    derivatives: Option<&Bound<'_, PyAny>>,
) -> PyResult<Py<PyAny>> {
    // A copy (arrays::array): the evaluation below may release the GIL, and another thread
    // may then change the caller's array.
    let ts = times_of(t)?;
    arrays::finite("t", &ts, "every time")?;
    let derivatives = match derivatives {
        None => 2,
        Some(d) => arrays::count(
            d,
            "derivatives",
            u64::from(u32::MAX),
            "must be a non-negative integer (the highest derivative wanted)",
        )? as usize,
    };
    let w = derivatives + 1;
    // The output is written once (never zeroed first) and given to numpy without a copy.
    if let Ok(p) = plan.extract::<PyRef<'_, PyPlan>>() {
        let pp = piecewise(&p.inner)?;
        let run = || interp::eval_sorted_multi_vec(&[pp], &ts, derivatives);
        // Without the GIL when long (releasing it costs more than a short evaluation).
        let out = if ts.len() >= DETACH_FROM {
            py.detach(run)
        } else {
            run()
        }
        .py()?;
        return Ok(PyArray1::from_vec(py, out)
            .reshape([ts.len(), w])?
            .into_any()
            .unbind());
    }
    let mp = plan.extract::<PyRef<'_, PyMultiPlan>>().map_err(|_| {
        InvalidInputError::new_err("invalid plan: give a soave.Plan or soave.MultiPlan")
    })?;
    let m = mp.inner.len();
    let pps = mp
        .inner
        .axes()
        .iter()
        .map(piecewise)
        .collect::<PyResult<Vec<_>>>()?;
    let run = || interp::eval_sorted_multi_vec(&pps, &ts, derivatives);
    let out = if ts.len() * m >= DETACH_FROM {
        py.detach(run)
    } else {
        run()
    }
    .py()?;
    Ok(PyArray1::from_vec(py, out)
        .reshape([ts.len(), m, w])?
        .into_any()
        .unbind())
}

/// Registers the Part II functions on the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(polynomial_through, m)?)?;
    m.add_function(wrap_pyfunction!(hermite, m)?)?;
    m.add_function(wrap_pyfunction!(cubic_spline, m)?)?;
    m.add_function(wrap_pyfunction!(parabolic_blends, m)?)?;
    m.add_function(wrap_pyfunction!(overlapped_trapezoids, m)?)?;
    m.add_function(wrap_pyfunction!(vandermonde_condition, m)?)?;
    m.add_function(wrap_pyfunction!(heuristic_velocities, m)?)?;
    m.add_function(wrap_pyfunction!(eval_sorted, m)?)?;
    Ok(())
}
