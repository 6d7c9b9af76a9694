//! PDL2 programs from Python: the native half of `soave.pdl` (python/soave/pdl.py checks the
//! arguments' types and wraps the results in objects).
//!
//! `_pdl_check` gives the diagnostics of a program (and of its variable file) as dicts: `code`,
//! `severity`, `line`, `col`, `start`, `end`, `message`, `hint`, `file`, `headline` (the first
//! line, `file:line:col: error CODE: message`) and `rendered` (with the source line and caret,
//! as `soave check` prints it).

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use soave_pdl::Diagnostic;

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

/// Registers the functions on the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_pdl_check, m)?)?;
    Ok(())
}
