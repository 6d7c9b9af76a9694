//! Python bindings of soave: PyO3 glue only; the mathematics lives in the Rust crates.
//!
//! One file per area (`traj`, `interp`, `geom`, `robot`), each with a `register` function;
//! every error goes through `errors`.

use pyo3::prelude::*;

/// `d.set_item(key, value)` with the key a Python string made once per call site
/// (`pyo3::intern!`), not once per call: a dict of five entries took 200 ns less.
macro_rules! set {
    ($d:expr, $key:literal, $value:expr $(,)?) => {
        $d.set_item(pyo3::intern!($d.py(), $key), $value)
    };
}

mod arrays;
mod errors;
mod geom;
mod interp;
mod motion;
mod pdl;
mod plan;
mod report;
mod robot;
mod topp;
mod traj;

/// mimalloc: it keeps freed memory for reuse a while (a rebuilt spline of the same size needs
/// no fresh pages) and hints huge pages for its large regions, as numpy does for its arrays.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

#[pymodule]
fn _soave(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    m.add_class::<plan::PyPlan>()?;
    m.add_class::<plan::PyMultiPlan>()?;
    m.add_function(wrap_pyfunction!(plan::sample_count, m)?)?;
    m.add_function(wrap_pyfunction!(plan::set_threads, m)?)?;
    m.add_function(wrap_pyfunction!(plan::threads, m)?)?;
    interp::register(m)?;
    traj::register(m)?;
    geom::register(m)?;
    robot::register(m)?;
    motion::register(m)?;
    topp::register(m)?;
    report::register(m)?;
    pdl::register(m)?;
    Ok(())
}
