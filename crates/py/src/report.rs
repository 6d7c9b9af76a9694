//! The HTML report from Python: `Motion.report(path)` and `soave.view(...)` (of a Motion or
//! of a `soave run` output folder).

use crate::errors::{InfeasibleError, InvalidInputError};
use pyo3::prelude::*;
use soave_report::{Error, Report, RunDirOptions, WriteOptions};
use std::path::PathBuf;

/// Every report error is bad input (a parameter, a file) except a motion that cannot be sampled.
fn err(e: Error) -> PyErr {
    match e {
        Error::Robot(r) => crate::errors::robot(r),
        Error::Motion(m) => crate::motion::err(m),
        Error::InvalidInput { .. } | Error::File { .. } => {
            InvalidInputError::new_err(e.to_string())
        }
        other => InfeasibleError::new_err(other.to_string()),
    }
}

/// Writes the report of `motion` (see `Motion.report`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn write_motion(
    py: Python<'_>,
    motion: &soave_motion::Motion,
    path: PathBuf,
    period: f64,
    title: Option<String>,
    source: Option<String>,
    urdf: Option<PathBuf>,
) -> PyResult<String> {
    py.detach(|| -> Result<String, Error> {
        let mut r = Report::from_motion(motion, period)?;
        if let Some(t) = title {
            r.title = t;
        }
        if let Some(text) = source {
            r.source = Some(soave_report::Source {
                name: "program".into(),
                text,
            });
        }
        if let Some(u) = urdf {
            let text = std::fs::read_to_string(&u).map_err(|e| Error::File {
                path: u.clone(),
                message: e.to_string(),
            })?;
            let model = motion.model();
            let names: Vec<String> = soave_robot::Model::from_urdf_str(&text, None)
                .map(|m| m.joints().iter().map(|j| j.name.clone()).collect())
                .unwrap_or_default();
            if let Some(j) = model.joints().iter().find(|j| !names.contains(&j.name)) {
                return Err(Error::InvalidInput {
                    name: "urdf".into(),
                    message: format!(
                        "{} has no movable joint {:?} of the motion's robot {:?}; give the URDF the robot was made from",
                        u.display(),
                        j.name,
                        model.name()
                    ),
                });
            }
            let dir = u.parent().map(std::path::Path::to_path_buf);
            let (drawing, notes) = soave_report::RobotDrawing::from_urdf(model, &text, dir.as_deref())?;
            r.robot = drawing;
            r.warnings.extend(notes);
        }
        r.write_html(&path, &WriteOptions::default())?;
        Ok(path.display().to_string())
    })
    .map_err(err)
}

/// view(what, path=None, *, robot=None, tip=None, program=None, period=None, urdf=None) -> str
///
/// Writes the HTML report of a planned `Motion` (to `path`, default "report.html"; `period`
/// [s] of the data the page keeps, default 0.002; `urdf`: the URDF file its robot came from,
/// to draw the meshes) or of a `soave run` output folder (trajectory.csv, timeline.json,
/// summary.json; to `path`, default dir/report.html; `robot`: a built-in name or a URDF file,
/// default the one summary.json names; `tip`: the URDF chain's last link; `program`: the
/// source to show, default summary.json's `program`). Returns the path written.
#[pyfunction]
#[pyo3(signature = (what, path = None, *, robot = None, tip = None, program = None, period = None, urdf = None))]
#[allow(clippy::too_many_arguments)]
fn view(
    py: Python<'_>,
    what: &Bound<'_, PyAny>,
    path: Option<PathBuf>,
    robot: Option<String>,
    tip: Option<String>,
    program: Option<PathBuf>,
    period: Option<f64>,
    urdf: Option<PathBuf>,
) -> PyResult<String> {
    if let Ok(m) = what.cast::<crate::motion::PyMotion>() {
        for (name, given) in [
            ("robot", robot.is_some()),
            ("tip", tip.is_some()),
            ("program", program.is_some()),
        ] {
            if given {
                return Err(InvalidInputError::new_err(format!(
                    "invalid {name}: only for a soave run folder, not a Motion"
                )));
            }
        }
        let path = path.unwrap_or_else(|| PathBuf::from("report.html"));
        return write_motion(
            py,
            &m.get().inner,
            path,
            period.unwrap_or(0.002),
            None,
            None,
            urdf,
        );
    }
    let Ok(dir) = what.extract::<PathBuf>() else {
        return Err(InvalidInputError::new_err(format!(
            "invalid what: a {}; give a soave.Motion or the path of a soave run output folder",
            what.get_type()
                .name()
                .map_or_else(|_| "?".to_string(), |n| n.to_string())
        )));
    };
    if urdf.is_some() {
        return Err(InvalidInputError::new_err(
            "invalid urdf: for a soave run folder, give the URDF as robot=",
        ));
    }
    if period.is_some() {
        return Err(InvalidInputError::new_err(
            "invalid period: a folder's samples are those of its trajectory.csv",
        ));
    }
    py.detach(|| -> Result<String, Error> {
        let r = soave_report::load_run_dir(
            &dir,
            &RunDirOptions {
                robot,
                tip,
                program,
            },
        )?;
        let out = path.unwrap_or_else(|| dir.join("report.html"));
        r.write_html(&out, &WriteOptions::default())?;
        Ok(out.display().to_string())
    })
    .map_err(err)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(view, m)?)?;
    Ok(())
}
