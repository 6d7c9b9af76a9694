//! Time-optimal path parameterization (soave-topp) along a cubic spline through waypoints.

use crate::arrays;
use crate::errors::{InfeasibleError, IntoPy, InvalidInputError};
use crate::robot::PyRobot;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use soave_topp::{
    parameterize, parameterize_jerk, Error, Jerk, JerkParameterization, JointPath, Limits, Options,
    Parameterization, TcpSpeed, Torque,
};
use soave_traj::interp::{cubic_spline_multi, SplineEnds};

fn topp_err(e: Error) -> PyErr {
    match e {
        Error::Infeasible { .. } => InfeasibleError::new_err(e.to_string()),
        _ => InvalidInputError::new_err(e.to_string()),
    }
}

/// The result of `soave.topp`: the fastest timing `s(t)` along the path, exact between grid
/// points (constant path acceleration on each interval).
#[pyclass(name = "Topp", module = "soave", frozen)]
pub struct PyTopp {
    inner: Parameterization,
}

#[pymethods]
impl PyTopp {
    /// Duration of the motion [s].
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }

    /// The grid on the path parameter s.
    #[getter]
    fn grid<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.grid())
    }

    /// The times of the grid points [s].
    #[getter]
    fn times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.times())
    }

    /// The path velocity ṡ at the grid points.
    #[getter]
    fn path_speed<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v: Vec<f64> = self
            .inner
            .path_speed_squared()
            .iter()
            .map(|x| x.sqrt())
            .collect();
        PyArray1::from_vec(py, v)
    }

    /// The certified largest |q̇_j| per joint.
    #[getter]
    fn velocity_peaks<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.velocity_peaks())
    }

    /// The certified largest |q̈_j| per joint.
    #[getter]
    fn acceleration_peaks<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.acceleration_peaks())
    }

    /// The certified lowest and highest torque per joint [N·m], or None without torque limits.
    #[getter]
    #[allow(clippy::type_complexity)]
    fn torque_range<'py>(
        &self,
        py: Python<'py>,
    ) -> Option<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>)> {
        self.inner
            .torque_range()
            .map(|(lo, hi)| (PyArray1::from_slice(py, lo), PyArray1::from_slice(py, hi)))
    }

    /// The certified highest tool-point speed [m/s], or None without a tool-speed limit.
    #[getter]
    fn tcp_speed_peak(&self) -> Option<f64> {
        self.inner.tcp_speed_peak()
    }

    /// Solve-and-certify rounds it took (1: the first solution held).
    #[getter]
    fn rounds(&self) -> usize {
        self.inner.rounds()
    }

    /// Where ṡ falls to zero inside the path: a list of (s, [binding limits, in words]).
    #[getter]
    fn stops(&self) -> Vec<(f64, Vec<String>)> {
        self.inner
            .stops()
            .iter()
            .map(|s| (s.s, s.binding.iter().map(ToString::to_string).collect()))
            .collect()
    }

    /// Joint positions, velocities and accelerations at the times `t` (a number or a 1-D
    /// array, clamped to [0, duration]): three arrays of shape (len(t), dof), or (dof,) for a
    /// number.
    #[allow(clippy::type_complexity)]
    fn eval<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let (ts, scalar) = arrays::times(t, "t")?;
        let n = self.inner.path().dof();
        let k = ts.len();
        let (mut q, mut qd, mut qdd) = (vec![0.0; k * n], vec![0.0; k * n], vec![0.0; k * n]);
        for (i, &ti) in ts.iter().enumerate() {
            let r = i * n..(i + 1) * n;
            let (a, b, c) = (&mut q[r.clone()], &mut qd[r.clone()], &mut qdd[r]);
            self.inner.eval_into(ti, a, b, c);
        }
        let shape = |v: Vec<f64>| -> PyResult<Bound<'py, PyAny>> {
            let a = PyArray1::from_vec(py, v);
            Ok(if scalar {
                a.into_any()
            } else {
                a.reshape([k, n])?.into_any()
            })
        };
        Ok((shape(q)?, shape(qd)?, shape(qdd)?))
    }

    fn __repr__(&self) -> String {
        format!(
            "Topp(duration={:.6}, dof={}, grid={}, rounds={})",
            self.inner.duration(),
            self.inner.path().dof(),
            self.inner.grid().len(),
            self.inner.rounds()
        )
    }
}

/// Joint positions, velocities, accelerations (and jerks) at the times `t` as arrays of shape
/// (len(t), dof), or (dof,) for a number: `each(t, outputs)` fills one row per time.
fn sampled<'py, const K: usize>(
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    n: usize,
    mut each: impl FnMut(f64, [&mut [f64]; K]),
) -> PyResult<Vec<Bound<'py, PyAny>>> {
    let (ts, scalar) = arrays::times(t, "t")?;
    let k = ts.len();
    let mut out: Vec<Vec<f64>> = (0..K).map(|_| vec![0.0; k * n]).collect();
    for (i, &ti) in ts.iter().enumerate() {
        let r = i * n..(i + 1) * n;
        let mut it = out.iter_mut();
        let rows: [&mut [f64]; K] =
            std::array::from_fn(|_| &mut it.next().expect("K outputs")[r.clone()]);
        each(ti, rows);
    }
    out.into_iter()
        .map(|v| {
            let a = PyArray1::from_vec(py, v);
            Ok(if scalar {
                a.into_any()
            } else {
                a.reshape([k, n])?.into_any()
            })
        })
        .collect()
}

/// The result of `soave.topp(..., jerk=...)`: the TOPP result smoothed by a moving average so
/// that the joint jerk is limited, every limit (the jerk included) certified between samples.
#[pyclass(name = "ToppJerk", module = "soave", frozen)]
pub struct PyToppJerk {
    inner: JerkParameterization,
}

#[pymethods]
impl PyToppJerk {
    /// Duration of the motion [s].
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }

    /// Duration of the plain TOPP result under the same limits, without the jerk limit [s].
    #[getter]
    fn topp_duration(&self) -> f64 {
        self.inner.topp_duration()
    }

    /// The averaging window T [s] (0 without a finite jerk limit).
    #[getter]
    fn window(&self) -> f64 {
        self.inner.window()
    }

    /// Factors (≤ 1) by which the limits of the TOPP solve that was smoothed were tightened
    /// everywhere: {"velocity", "acceleration", "torque", "tcp_speed"} (1 unless the local
    /// tightening did not settle).
    #[getter]
    fn tightening(&self) -> std::collections::BTreeMap<&'static str, f64> {
        let t = self.inner.tightening();
        ["velocity", "acceleration", "torque", "tcp_speed"]
            .into_iter()
            .zip(t)
            .collect()
    }

    /// Where every limit of the TOPP solve that was smoothed was tightened: a list of
    /// (s_from, s_to, factor).
    #[getter]
    fn local_tightening(&self) -> Vec<(f64, f64, f64)> {
        self.inner.local_tightening().to_vec()
    }

    /// The factor (≤ 1) on the velocity limits (its square on the accelerations) where the
    /// path's geometry needed a slower motion for its jerk.
    #[getter]
    fn speed_scale(&self) -> f64 {
        self.inner.speed_scale()
    }

    /// The TOPP result that was smoothed.
    #[getter]
    fn base(&self) -> PyTopp {
        PyTopp {
            inner: self.inner.base().clone(),
        }
    }

    /// The breaks of the cubic pieces of s(t) [s].
    #[getter]
    fn breaks<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.breaks())
    }

    /// The certified largest |q̇_j| per joint.
    #[getter]
    fn velocity_peaks<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.velocity_peaks())
    }

    /// The certified largest |q̈_j| per joint.
    #[getter]
    fn acceleration_peaks<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.acceleration_peaks())
    }

    /// The certified largest |q⃛_j| per joint.
    #[getter]
    fn jerk_peaks<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.jerk_peaks())
    }

    /// The certified lowest and highest torque per joint [N·m], or None without torque limits.
    #[getter]
    #[allow(clippy::type_complexity)]
    fn torque_range<'py>(
        &self,
        py: Python<'py>,
    ) -> Option<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>)> {
        self.inner
            .torque_range()
            .map(|(lo, hi)| (PyArray1::from_slice(py, lo), PyArray1::from_slice(py, hi)))
    }

    /// The certified highest tool-point speed [m/s], or None without a tool-speed limit.
    #[getter]
    fn tcp_speed_peak(&self) -> Option<f64> {
        self.inner.tcp_speed_peak()
    }

    /// Rounds of solve, smooth and certify it took (1: the first held).
    #[getter]
    fn rounds(&self) -> usize {
        self.inner.rounds()
    }

    /// Time boxes the last certificate decided.
    #[getter]
    fn boxes(&self) -> usize {
        self.inner.boxes()
    }

    /// Joint positions, velocities, accelerations and jerks at the times `t` (a number or a
    /// 1-D array, clamped to [0, duration]): four arrays of shape (len(t), dof), or (dof,) for
    /// a number.
    #[allow(clippy::type_complexity)]
    fn eval<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
    ) -> PyResult<(
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
    )> {
        let n = self.inner.path().dof();
        let mut v = sampled::<4>(py, t, n, |ti, [a, b, c, d]| {
            self.inner.eval_into(ti, a, b, c, d);
        })?
        .into_iter();
        let mut next = || v.next().expect("four arrays");
        Ok((next(), next(), next(), next()))
    }

    fn __repr__(&self) -> String {
        format!(
            "ToppJerk(duration={:.6}, topp_duration={:.6}, window={:.6}, dof={}, rounds={})",
            self.inner.duration(),
            self.inner.topp_duration(),
            self.inner.window(),
            self.inner.path().dof(),
            self.inner.rounds()
        )
    }
}

/// The time-optimal parameterization of the cubic spline through the waypoints `q` (shape
/// (n, dof)) at the path parameters `s` (n increasing values), with zero path derivative at
/// both ends (`bc = "clamped"`) or zero second derivative (`"natural"`). Per-joint limits
/// `vmax`, `amax` (scalars or one per joint, > 0, inf for none); `vmin`, `amin` the lower ones
/// (< 0; default -vmax, -amax). `start_speed`/`end_speed`: the path velocity ṡ at the ends.
/// With a `robot`: `torque` (scalar, one per joint, or "effort" for the model's limits) bounds
/// the joint torques of its inverse dynamics, `torque_min` the lower side (default -torque),
/// with the model's friction unless `friction=False`; `tcp_speed` [m/s] bounds the speed of
/// its tool point. With `jerk` (scalar or one per joint, > 0, inf for none; `jerk_min` the
/// lower side, default -jerk) the result is a `ToppJerk`: the TOPP result smoothed so that the
/// joint jerk is limited, every other limit still certified (it starts and ends at rest).
#[pyfunction]
#[pyo3(signature = (s, q, vmax, amax, *, vmin = None, amin = None, bc = "clamped", grid = None, start_speed = 0.0, end_speed = 0.0, robot = None, torque = None, torque_min = None, friction = true, tcp_speed = None, jerk = None, jerk_min = None))]
#[allow(clippy::too_many_arguments)]
fn topp(
    py: Python<'_>,
    s: &Bound<'_, PyAny>,
    q: &Bound<'_, PyAny>,
    vmax: &Bound<'_, PyAny>,
    amax: &Bound<'_, PyAny>,
    vmin: Option<&Bound<'_, PyAny>>,
    amin: Option<&Bound<'_, PyAny>>,
    bc: &str,
    grid: Option<&Bound<'_, PyAny>>,
    start_speed: f64,
    end_speed: f64,
    robot: Option<PyRef<'_, PyRobot>>,
    torque: Option<&Bound<'_, PyAny>>,
    torque_min: Option<&Bound<'_, PyAny>>,
    friction: bool,
    tcp_speed: Option<f64>,
    jerk: Option<&Bound<'_, PyAny>>,
    jerk_min: Option<&Bound<'_, PyAny>>,
) -> PyResult<Py<PyAny>> {
    let ss = arrays::vector(s, "s")?;
    arrays::finite("s", &ss, "a path parameter")?;
    if let Some(k) = (1..ss.len()).find(|&k| ss[k] <= ss[k - 1]) {
        return Err(InvalidInputError::new_err(format!(
            "invalid s: must be strictly increasing (a path of zero length has nothing to \
             parameterize), but s[{}] = {} >= s[{k}] = {}",
            k - 1,
            ss[k - 1],
            ss[k]
        )));
    }
    let qa = arrays::array(q, "q")?;
    let [rows, dof] = qa.shape[..] else {
        return Err(arrays::shape_error(
            "q",
            &qa.shape,
            "(n, dof) waypoints, one row per value of s",
        ));
    };
    let qv = qa.values;
    if rows != ss.len() {
        return Err(InvalidInputError::new_err(format!(
            "invalid q: has {rows} rows; s has {} values, one row per value",
            ss.len()
        )));
    }
    if dof == 0 {
        return Err(InvalidInputError::new_err(
            "invalid q: has no joints; at least one is needed",
        ));
    }
    arrays::finite("q", &qv, "a waypoint")?;
    let per = |o: &Bound<'_, PyAny>, name: &str| -> PyResult<Vec<f64>> {
        let v = arrays::vector(o, name)?;
        match v.len() {
            1 => Ok(vec![v[0]; dof]),
            n if n == dof => Ok(v),
            n => Err(InvalidInputError::new_err(format!(
                "invalid {name}: has {n} values; expected 1 or {dof} (one per joint)"
            ))),
        }
    };
    let (vu, au) = (per(vmax, "vmax")?, per(amax, "amax")?);
    let vl = match vmin {
        Some(o) => per(o, "vmin")?,
        None => vu.iter().map(|x| -x).collect(),
    };
    let al = match amin {
        Some(o) => per(o, "amin")?,
        None => au.iter().map(|x| -x).collect(),
    };
    let grid = match grid {
        Some(g) => {
            arrays::count(g, "grid", 1_000_000, "an interval count in 1..=1000000")? as usize
        }
        None => Options::default().grid,
    };
    let ends = match bc {
        "clamped" => SplineEnds::Clamped {
            start: 0.0,
            end: 0.0,
        },
        "natural" => SplineEnds::Natural,
        other => {
            return Err(InvalidInputError::new_err(format!(
                "invalid bc = {other:?}: allowed are \"clamped\", \"natural\""
            )))
        }
    };
    let mut limits = Limits::asymmetric(&vl, &vu, &al, &au).map_err(topp_err)?;
    if robot.is_none() && (torque.is_some() || torque_min.is_some() || tcp_speed.is_some()) {
        return Err(InvalidInputError::new_err(
            "invalid robot: None; torque, torque_min and tcp_speed need the robot whose \
             dynamics or tool they limit",
        ));
    }
    if let Some(r) = &robot {
        let model = r.model.clone();
        if model.dof() != dof {
            return Err(InvalidInputError::new_err(format!(
                "invalid robot: has {} joints; q has {dof} columns",
                model.dof()
            )));
        }
        if let Some(t) = torque {
            let hi = if t.extract::<String>().is_ok_and(|v| v == "effort") {
                model.effort_limits()
            } else {
                per(t, "torque")?
            };
            let lo = match torque_min {
                Some(o) => per(o, "torque_min")?,
                None => hi.iter().map(|x| -x).collect(),
            };
            let t = Torque::new(model.clone(), &lo, &hi, friction).map_err(|e| {
                InvalidInputError::new_err(
                    e.to_string()
                        .replace("torque_upper", "torque")
                        .replace("torque_lower", "torque_min"),
                )
            })?;
            limits = limits.with_torque(t);
        } else if torque_min.is_some() {
            return Err(InvalidInputError::new_err(
                "invalid torque_min: given without torque; give both (or torque alone)",
            ));
        }
        if let Some(v) = tcp_speed {
            limits = limits.with_tcp_speed(TcpSpeed::new(model, v).map_err(topp_err)?);
        }
    }
    let jerk = match jerk {
        Some(o) => {
            let hi = per(o, "jerk")?;
            let lo = match jerk_min {
                Some(o) => per(o, "jerk_min")?,
                None => hi.iter().map(|x| -x).collect(),
            };
            let j = Jerk::asymmetric(&lo, &hi).map_err(|e| {
                InvalidInputError::new_err(
                    e.to_string()
                        .replace("jerk_upper", "jerk")
                        .replace("jerk_lower", "jerk_min"),
                )
            })?;
            Some(j)
        }
        None if jerk_min.is_some() => {
            return Err(InvalidInputError::new_err(
                "invalid jerk_min: given without jerk; give both (or jerk alone)",
            ))
        }
        None => None,
    };
    let columns: Vec<Vec<f64>> = (0..dof)
        .map(|j| (0..rows).map(|i| qv[i * dof + j]).collect())
        .collect();
    let opts = Options {
        grid,
        start_speed,
        end_speed,
    };
    let solved = py.detach(|| {
        let refs: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
        let plans = cubic_spline_multi(&ss, &refs, &[ends]).py()?;
        let path = JointPath::new(&plans).map_err(topp_err)?;
        match &jerk {
            Some(j) => parameterize_jerk(&path, &limits, j, &opts)
                .map(|j| Solved::Jerk(Box::new(j)))
                .map_err(topp_err),
            None => parameterize(&path, &limits, &opts)
                .map(|p| Solved::Plain(Box::new(p)))
                .map_err(topp_err),
        }
    })?;
    Ok(match solved {
        Solved::Plain(inner) => Py::new(py, PyTopp { inner: *inner })?.into_any(),
        Solved::Jerk(inner) => Py::new(py, PyToppJerk { inner: *inner })?.into_any(),
    })
}

enum Solved {
    Plain(Box<Parameterization>),
    Jerk(Box<JerkParameterization>),
}

/// Registers `topp` and its result class.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTopp>()?;
    m.add_class::<PyToppJerk>()?;
    m.add_function(wrap_pyfunction!(topp, m)?)?;
    Ok(())
}
