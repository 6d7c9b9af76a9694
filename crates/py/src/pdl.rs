//! PDL2 programs from Python: the native half of `soave.pdl` (python/soave/pdl.py checks the
//! arguments' types and wraps the results in objects).
//!
//! `_pdl_check` gives the diagnostics of a program (and of its variable file) as dicts: `code`,
//! `severity`, `line`, `col`, `start`, `end`, `message`, `hint`, `file`, `headline` (the first
//! line, `file:line:col: error CODE: message`) and `rendered` (with the source line and caret,
//! as `soave check` prints it).
//!
//! `_pdl_run` checks, loads the taught values and the I/O scenario, runs the program on
//! `soave_pdl::sim::SimArm` and gives the trajectory as numpy arrays with the timeline and the
//! summary as JSON text (the same objects as `timeline.json` and `summary.json`).

use crate::errors::InvalidInputError;
use crate::robot::PyRobot;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use soave_pdl::output::Report;
use soave_pdl::Diagnostic;
use std::sync::Arc;

/// The name shown in messages for a program without a file name.
const NO_FILE: &str = "<source>";

fn diag_dict<'py>(
    py: Python<'py>,
    file: &str,
    source: &str,
    d: &Diagnostic,
) -> PyResult<Bound<'py, PyDict>> {
    let o = PyDict::new(py);
    set!(o, "code", d.code)?;
    set!(
        o,
        "severity",
        if d.is_error() { "error" } else { "warning" }
    )?;
    set!(o, "line", d.span.line)?;
    set!(o, "col", d.span.col)?;
    set!(o, "start", d.span.start)?;
    set!(o, "end", d.span.end)?;
    set!(o, "message", &d.message)?;
    set!(o, "hint", d.hint.as_deref())?;
    set!(o, "file", file)?;
    set!(o, "headline", d.headline(file))?;
    set!(
        o,
        "rendered",
        soave_pdl::diag::render(file, source, std::slice::from_ref(d))
    )?;
    Ok(o)
}

/// The diagnostics of `source` (errors first, then warnings, each in source order), then those
/// of the variable file `var` (its text) when given, checked against an arm of `axes` axes.
#[pyfunction]
#[pyo3(signature = (source, file_name, lenient, var, var_name, axes))]
fn _pdl_check<'py>(
    py: Python<'py>,
    source: &str,
    file_name: &str,
    lenient: bool,
    var: Option<&str>,
    var_name: &str,
    axes: usize,
) -> PyResult<Bound<'py, PyList>> {
    let shown = if file_name.is_empty() {
        NO_FILE
    } else {
        file_name
    };
    let options = soave_pdl::Options { lenient };
    let (checked, var_diags) = match var {
        Some(v) => {
            let (c, _, d) = soave_pdl::check_with_vars(file_name, source, v, &[axes], &options);
            (c, d)
        }
        None => (soave_pdl::check(file_name, source, &options), Vec::new()),
    };
    let out = PyList::empty(py);
    for d in &checked.diagnostics {
        out.append(diag_dict(py, shown, source, d)?)?;
    }
    for d in &var_diags {
        out.append(diag_dict(py, var_name, var.unwrap_or(""), d)?)?;
    }
    Ok(out)
}

/// `invalid NAME: N errors` and the rendered diagnostics, for a program, variable file or
/// scenario that cannot run.
fn refused(name: &str, file: &str, source: &str, diags: &[Diagnostic]) -> PyErr {
    let errors = diags.iter().filter(|d| d.is_error()).count();
    InvalidInputError::new_err(format!(
        "invalid {name}: {errors} error{}\n{}",
        if errors == 1 { "" } else { "s" },
        soave_pdl::diag::render(file, source, diags).trim_end()
    ))
}

/// The result of `_pdl_run`: trajectory arrays, timeline JSON, summary JSON, LUN_CRT text,
/// warnings (dicts), and the runtime error (a dict) or None.
type RunOut<'py> = (
    Bound<'py, PyDict>,
    String,
    String,
    String,
    Bound<'py, PyList>,
    Option<Bound<'py, PyDict>>,
);

/// Checks and runs a program on the simulated `robot` (see the module).
#[pyfunction]
#[pyo3(signature = (source, file_name, var, var_name, io, io_name, robot, period, cycles, lenient, time_optimal = false, path_tolerance = 1e-5))]
#[allow(clippy::too_many_arguments)]
fn _pdl_run<'py>(
    py: Python<'py>,
    source: &str,
    file_name: &str,
    var: Option<&str>,
    var_name: &str,
    io: Option<&str>,
    io_name: &str,
    robot: &PyRobot,
    period: f64,
    cycles: u32,
    lenient: bool,
    time_optimal: bool,
    path_tolerance: f64,
) -> PyResult<RunOut<'py>> {
    if !(period.is_finite() && period > 0.0) {
        return Err(InvalidInputError::new_err(format!(
            "invalid period = {period}: must be finite and > 0 [s]"
        )));
    }
    if cycles == 0 {
        return Err(InvalidInputError::new_err(
            "invalid cycles = 0: must be at least 1",
        ));
    }
    let shown = if file_name.is_empty() {
        NO_FILE
    } else {
        file_name
    };
    let model = robot.model.clone();
    let options = soave_pdl::Options { lenient };
    let (checked, bindings, var_diags) = match var {
        Some(v) => soave_pdl::check_with_vars(file_name, source, v, &[model.dof()], &options),
        None => (
            soave_pdl::check(file_name, source, &options),
            Vec::new(),
            Vec::new(),
        ),
    };
    let program = match &checked.program {
        Some(p) if !checked.has_errors() => p,
        _ => return Err(refused("source", shown, source, &checked.diagnostics)),
    };
    if var_diags.iter().any(Diagnostic::is_error) {
        return Err(refused("var", var_name, var.unwrap_or(""), &var_diags));
    }
    let scenario = match io {
        Some(text) => {
            soave_pdl::io::Scenario::parse(text).map_err(|d| refused("io", io_name, text, &d))?
        }
        None => soave_pdl::io::Scenario::default(),
    };
    let warnings = PyList::empty(py);
    for d in &checked.diagnostics {
        warnings.append(diag_dict(py, shown, source, d)?)?;
    }
    for d in &var_diags {
        warnings.append(diag_dict(py, var_name, var.unwrap_or(""), d)?)?;
    }
    let run_options = soave_pdl::RunOptions {
        cycles,
        io: scenario,
        vars: bindings,
        var_file: if var.is_some() {
            var_name.to_string()
        } else {
            String::new()
        },
        ..soave_pdl::RunOptions::default()
    };
    let model = Arc::new(model);
    let (result, report) = py
        .detach(|| {
            let mut arm =
                soave_pdl::sim::SimArm::at_home(Arc::clone(&model), soave_traj::DEFAULT_PERIOD)
                    .map_err(|e| format!("invalid robot: {e}"))?;
            // as soave run --time-optimal --path-tolerance
            arm.set_time_optimal(time_optimal);
            arm.set_path_tolerance(path_tolerance, path_tolerance)
                .map_err(|e| format!("invalid path_tolerance = {path_tolerance}: {}", e.message))?;
            let result = soave_pdl::run(program, &mut arm, &run_options);
            let mut report =
                Report::new(&result, &model, shown, period).map_err(|e| e.to_string())?;
            // moves timed by TOPP (time_optimal, WITH $SPD_OPT = SPD_TOPP) and those that fell
            // back to the uniform timing, as soave run reports them
            report.summary.time_optimal = arm.time_optimal_use();
            Ok::<_, String>((result, report))
        })
        .map_err(InvalidInputError::new_err)?;
    let t = report.trajectory;
    let (n, dof) = (t.len(), t.dof);
    let traj = PyDict::new(py);
    set!(traj, "time", PyArray1::from_vec(py, t.time))?;
    set!(traj, "q", PyArray1::from_vec(py, t.q).reshape([n, dof])?)?;
    set!(traj, "qd", PyArray1::from_vec(py, t.qd).reshape([n, dof])?)?;
    set!(
        traj,
        "qdd",
        PyArray1::from_vec(py, t.qdd).reshape([n, dof])?
    )?;
    set!(
        traj,
        "tcp_position",
        PyArray1::from_vec(py, t.tcp_position).reshape([n, 3])?
    )?;
    set!(
        traj,
        "tcp_quaternion",
        PyArray1::from_vec(py, t.tcp_quaternion).reshape([n, 4])?
    )?;
    let summary = serde_json::to_string(&report.summary)
        .map_err(|e| InvalidInputError::new_err(format!("summary: {e}")))?;
    let error = match &result.error {
        Some(d) => {
            let o = diag_dict(py, shown, source, d)?;
            set!(o, "headline", soave_pdl::output::runtime_headline(shown, d))?;
            set!(
                o,
                "rendered",
                soave_pdl::output::render_runtime(shown, source, d)
            )?;
            Some(o)
        }
        None => None,
    };
    Ok((
        traj,
        soave_pdl::output::timeline_json(&result.timeline),
        summary,
        result.output,
        warnings,
        error,
    ))
}

/// Registers the functions on the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_pdl_check, m)?)?;
    m.add_function(wrap_pyfunction!(_pdl_run, m)?)?;
    Ok(())
}
