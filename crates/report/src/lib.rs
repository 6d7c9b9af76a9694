//! # soave-report: one self-contained HTML page of a robot motion
//!
//! A [`Report`] holds what a person needs to check a motion by watching it: the arm's
//! kinematic chain (and its URDF visual meshes, where it has them), every sample of q, qd, qdd
//! and jerk, the limits, the TCP path, the programmed targets, the blends, the program's
//! timeline, a table of the moves and the program source. [`Report::write_html`] writes it as
//! one HTML file that opens offline: the page (three.js for the 3D view, uPlot for the plots)
//! is bundled at build time from `web/report` and embedded in this crate, and the data travel
//! inside the file (see [`encode`] for the format). The page computes the arm's pose from the
//! chain and the joint vector; no per-sample link pose is stored.
//!
//! | symbol | meaning | unit |
//! |---|---|---|
//! | `q`, `qd`, `qdd`, `jerk` | joint positions and their derivatives, `n x dof`, row-major | rad (m), rad/s, rad/s², rad/s³ |
//! | `tcp` | tool position in the world, `n x 3` | m |
//! | use | peak / limit | 1 |
//!
//! ```no_run
//! use soave_motion::{MoveOptions, Program};
//! let robot = soave_robot::builtin("puma560")?;
//! let mut p = Program::new(&robot, &[0.0; 6])?;
//! p.joint_to(&[0.5, 0.3, -0.2, 0.0, 0.4, 0.0], &MoveOptions::default())?;
//! let motion = p.plan()?;
//! let report = soave_report::Report::from_motion(&motion, 0.002)?;
//! report.write_html("report.html", &soave_report::WriteOptions::default())?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]
#![allow(clippy::needless_range_loop)]
// Units are written in square brackets ([m], [rad/s]); they are not links.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod drawing;
pub mod encode;
pub mod error;
mod from_motion;
mod html;
pub mod run_dir;
mod table;

pub use drawing::{Geometry, JointDrawing, MeshFormat, RobotDrawing, Visual};
pub use error::{Error, Result};
pub use run_dir::{load_run_dir, RunDirOptions};
pub use table::{MoveRow, MoveSpan};

use serde::Serialize;

/// The samples of a motion on a time grid, row-major (sample after sample).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Samples {
    /// Number of joints.
    pub dof: usize,
    /// Times [s], non-decreasing.
    pub time: Vec<f64>,
    /// q, `n x dof` [rad or m].
    pub q: Vec<f64>,
    /// qd, `n x dof`.
    pub qd: Vec<f64>,
    /// qdd, `n x dof`.
    pub qdd: Vec<f64>,
    /// jerk, `n x dof`; `None`: the report takes central differences of qdd.
    pub jerk: Option<Vec<f64>>,
    /// Tool position in the world, `n x 3` [m]; `None`: the report computes it from q.
    pub tcp: Option<Vec<f64>>,
}

impl Samples {
    /// Number of samples.
    #[must_use]
    pub fn len(&self) -> usize {
        self.time.len()
    }
    /// Whether there is no sample.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Checks sizes and values.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] naming the array: no sample, `dof` 0, an array of the wrong
    /// length, a non-finite value, or times that decrease.
    pub fn validate(&self) -> Result<()> {
        let n = self.time.len();
        if n == 0 {
            return Err(Error::input(
                "samples.time",
                "is empty; a report needs at least one sample",
            ));
        }
        if self.dof == 0 {
            return Err(Error::input(
                "samples.dof",
                "is 0; a robot has at least one joint",
            ));
        }
        let mut arrays: Vec<(&str, &[f64], usize)> = vec![
            ("samples.time", &self.time, 1),
            ("samples.q", &self.q, self.dof),
            ("samples.qd", &self.qd, self.dof),
            ("samples.qdd", &self.qdd, self.dof),
        ];
        if let Some(j) = &self.jerk {
            arrays.push(("samples.jerk", j, self.dof));
        }
        if let Some(t) = &self.tcp {
            arrays.push(("samples.tcp", t, 3));
        }
        for (name, a, width) in arrays {
            if a.len() != n * width {
                return Err(Error::input(
                    name,
                    format!(
                        "has {} values; {n} samples x {width} need {}",
                        a.len(),
                        n * width
                    ),
                ));
            }
            if let Some(i) = a.iter().position(|v| !v.is_finite()) {
                return Err(Error::input(
                    name,
                    format!("value {} at sample {} is not finite", a[i], i / width),
                ));
            }
        }
        if let Some(i) = self.time.windows(2).position(|w| w[1] < w[0]) {
            return Err(Error::input(
                "samples.time",
                format!(
                    "decreases at sample {}: {} after {}; times must not decrease",
                    i + 1,
                    self.time[i + 1],
                    self.time[i]
                ),
            ));
        }
        Ok(())
    }

    /// The jerk: the given one, or central differences of qdd (one-sided at the ends; 0 where
    /// two samples share a time).
    #[must_use]
    pub fn jerk_or_differences(&self) -> Vec<f64> {
        match &self.jerk {
            Some(j) => j.clone(),
            None => self.qdd_differences(),
        }
    }

    /// Central differences of qdd over time (one-sided at the ends; 0 where two samples share
    /// a time), `n x dof`.
    #[must_use]
    pub fn qdd_differences(&self) -> Vec<f64> {
        let (n, d) = (self.time.len(), self.dof);
        let mut out = vec![0.0; n * d];
        if n < 2 {
            return out;
        }
        for i in 0..n {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            let dt = self.time[b] - self.time[a];
            if dt > 0.0 {
                for j in 0..d {
                    out[i * d + j] = (self.qdd[b * d + j] - self.qdd[a * d + j]) / dt;
                }
            }
        }
        out
    }
}

/// Per-joint limits as the report draws them; infinite where the model gives none.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Limits {
    /// Lowest position [rad or m].
    pub lower: Vec<f64>,
    /// Highest position.
    pub upper: Vec<f64>,
    /// Largest |qd|.
    pub velocity: Vec<f64>,
    /// Largest |qdd| (the value the planner used).
    pub acceleration: Vec<f64>,
    /// Largest |jerk|.
    pub jerk: Vec<f64>,
    /// Largest |torque| [N·m or N].
    pub effort: Vec<f64>,
}

impl Limits {
    /// The limits of a model: position, velocity and effort as given, the acceleration a
    /// planner uses ([`soave_robot::JointLimits::planning_acceleration`]), no jerk limit.
    #[must_use]
    pub fn of(model: &soave_robot::Model) -> Self {
        let j = model.joints();
        Self {
            lower: j.iter().map(|j| j.limits.lower).collect(),
            upper: j.iter().map(|j| j.limits.upper).collect(),
            velocity: j.iter().map(|j| j.limits.velocity).collect(),
            acceleration: j.iter().map(|j| j.limits.planning_acceleration()).collect(),
            jerk: vec![f64::INFINITY; j.len()],
            effort: j.iter().map(|j| j.limits.effort).collect(),
        }
    }
}

/// A programmed target, drawn as a labelled marker.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Target {
    /// Label (the variable's name, or `P1`, `P2`, ...).
    pub label: String,
    /// Position in the world [m].
    pub position: [f64; 3],
    /// Time the move towards it ends [s].
    pub time: f64,
    /// Whether the path passes it by a blend instead of stopping there.
    pub fly: bool,
}

/// A blend on the program's clock (drawn in another colour).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Blend {
    /// Index of the move that blends out (into `from + 1`).
    pub from: usize,
    /// Start [s].
    pub start: f64,
    /// End [s].
    pub end: f64,
}

/// One entry of the timeline.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Event {
    /// Time [s] (the start of a move or wait).
    pub time: f64,
    /// End [s] of a move or wait; `None` for instants.
    pub end: Option<f64>,
    /// `move`, `wait`, `output`, `input`, `hand`, `write` (or what the timeline says).
    pub kind: String,
    /// The program line, 1-based.
    pub line: Option<u32>,
    /// Text shown for it.
    pub label: String,
    /// Index of the move, for `move` events.
    #[serde(rename = "move")]
    pub move_index: Option<usize>,
}

/// A program source shown with line numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Source {
    /// File name shown above it.
    pub name: String,
    /// The text.
    pub text: String,
}

/// How [`Report::write_html`] writes.
#[derive(Debug, Clone, Default)]
pub struct WriteOptions {
    /// Show a progress bar on standard error when it is a terminal (never when piped).
    pub progress: bool,
}

/// Everything a report shows. Build it with [`Report::new`], [`Report::from_motion`] or
/// [`load_run_dir`], then write it with [`Report::write_html`].
#[derive(Debug, Clone)]
pub struct Report {
    /// Title of the page.
    pub title: String,
    /// The arm as the page draws it.
    pub robot: RobotDrawing,
    /// The arm's model (forward kinematics for the TCP, torques for the moves table).
    pub model: soave_robot::Model,
    /// Every sample.
    pub samples: Samples,
    /// The limits.
    pub limits: Limits,
    /// Programmed targets.
    pub targets: Vec<Target>,
    /// Blends.
    pub blends: Vec<Blend>,
    /// The moves (the table is computed from them and the samples when writing).
    pub moves: Vec<MoveSpan>,
    /// Timeline events.
    pub events: Vec<Event>,
    /// Program source.
    pub source: Option<Source>,
    /// Key figures shown in the header (cycle time, limits held, ...), as JSON.
    pub summary: serde_json::Map<String, serde_json::Value>,
    /// Notes shown on the page (a mesh that could not be read, ...).
    pub warnings: Vec<String>,
}

impl Report {
    /// A report of `samples` on `model` drawn without meshes, with no moves, events or source
    /// yet (fill the public fields).
    ///
    /// # Errors
    /// As [`Samples::validate`]; [`Error::InvalidInput`] when `samples.dof` differs from the
    /// model's.
    pub fn new(model: &soave_robot::Model, samples: Samples) -> Result<Self> {
        samples.validate()?;
        if samples.dof != model.dof() {
            return Err(Error::input(
                "samples.dof",
                format!(
                    "is {} but the robot {:?} has {} joints",
                    samples.dof,
                    model.name(),
                    model.dof()
                ),
            ));
        }
        Ok(Self {
            title: format!("soave: {}", model.name()),
            robot: RobotDrawing::from_model(model),
            model: model.clone(),
            limits: Limits::of(model),
            samples,
            targets: Vec::new(),
            blends: Vec::new(),
            moves: Vec::new(),
            events: Vec::new(),
            source: None,
            summary: serde_json::Map::new(),
            warnings: Vec::new(),
        })
    }

    /// The page as one HTML string (see [`Report::write_html`]).
    ///
    /// # Errors
    /// As [`Report::write_html`], without the file.
    pub fn to_html(&self, opts: &WriteOptions) -> Result<String> {
        html::render(self, opts)
    }

    /// Writes the page to `path`: one self-contained HTML file.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for samples that do not validate or a move, target or limit
    /// that is not finite where it must be; [`Error::File`] when the file cannot be written.
    pub fn write_html(&self, path: impl AsRef<std::path::Path>, opts: &WriteOptions) -> Result<()> {
        let p = path.as_ref();
        let page = self.to_html(opts)?;
        if let Some(dir) = p.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| Error::file(dir, e))?;
        }
        std::fs::write(p, page).map_err(|e| Error::file(p, e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jerk_by_central_differences() {
        // qdd = t^2 on one joint: the central difference is exactly 2 t inside
        let time: Vec<f64> = (0..5).map(|i| i as f64 * 0.5).collect();
        let s = Samples {
            dof: 1,
            qdd: time.iter().map(|t| t * t).collect(),
            q: vec![0.0; 5],
            qd: vec![0.0; 5],
            time,
            jerk: None,
            tcp: None,
        };
        let j = s.jerk_or_differences();
        for i in 1..4 {
            assert!((j[i] - 2.0 * s.time[i]).abs() < 1e-12, "{i}: {}", j[i]);
        }
        // one-sided at the ends: (0.25 - 0) / 0.5 and (4 - 2.25) / 0.5
        assert!((j[0] - 0.5).abs() < 1e-12 && (j[4] - 3.5).abs() < 1e-12);
    }
}
