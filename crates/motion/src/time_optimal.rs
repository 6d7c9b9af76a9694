//! A time-optimal timing as a motion segment: a joint path followed with the fastest `s(t)`
//! that soave-topp finds under the arm's velocity, acceleration and torque limits (and a
//! tool-speed limit where one is given).
//!
//! ```
//! use soave_motion::{End, Program, TimeOptimal};
//! let robot = soave_robot::builtin("ur5e")?;
//! let q0 = [0.0, -1.2, 1.0, -1.4, 1.2, 0.0];
//! let q1 = [0.6, -0.9, 0.7, -1.2, 1.0, 0.3];
//! let q2 = [1.0, -1.3, 1.2, -1.5, 1.3, 0.6];
//! let seg = TimeOptimal::through(&robot, &[&q0, &q1, &q2], None, &Default::default())?;
//! let mut p = Program::new(&robot, &q0)?;
//! p.push(Box::new(seg), End::Fine)?;
//! let motion = p.plan()?;
//! assert!(motion.duration() > 0.0);
//! # Ok::<(), soave_motion::Error>(())
//! ```

use crate::error::{Error, Result};
use crate::segment::{check_state, JointState, Segment, Workspace};
use soave_robot::Model;
use soave_topp::{parameterize, JointPath, Limits, Options, Parameterization, Torque};
use soave_traj::interp::{cubic_spline_multi, SplineEnds};

/// A joint path and its time-optimal parameterization, as a [`Segment`] for
/// [`crate::Program::push`]. It starts and ends at rest, like every segment.
#[derive(Debug, Clone)]
pub struct TimeOptimal {
    plan: Parameterization,
    ramps: (f64, f64),
}

fn topp_error(e: soave_topp::Error) -> Error {
    match e {
        soave_topp::Error::InvalidParameter {
            name,
            value,
            allowed,
        } => Error::invalid(name, value, allowed),
        soave_topp::Error::InvalidInput { name, message } => {
            Error::invalid(name, "as given", message)
        }
        soave_topp::Error::Infeasible { message } => Error::invalid(
            "limits",
            "as given",
            format!("no time-optimal timing exists: {message}"),
        ),
    }
}

impl TimeOptimal {
    /// The time-optimal timing of `path` under `limits`.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for a start or end speed other than 0 (a segment starts and
    /// ends at rest), and for every error of [`soave_topp::parameterize`] (an infeasible
    /// problem names the limit and the place).
    pub fn new(path: &JointPath, limits: &Limits, options: &Options) -> Result<Self> {
        for (name, v) in [
            ("start_speed", options.start_speed),
            ("end_speed", options.end_speed),
        ] {
            if v != 0.0 {
                return Err(Error::invalid(
                    name,
                    v,
                    "0: a motion segment starts and ends at rest",
                ));
            }
        }
        let plan = parameterize(path, limits, options).map_err(topp_error)?;
        Ok(Self::from_plan(plan))
    }

    /// Through joint waypoints (a clamped cubic spline on a uniform path parameter, at rest at
    /// both ends) under `limits`, by default the model's own: its velocity and acceleration
    /// limits ([`Model::kinematic_limits`]) and its effort limits as torque limits through its
    /// inverse dynamics, friction included (where the model gives them).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for fewer than two waypoints or waypoints of another length
    /// than the model's joint count; as [`TimeOptimal::new`] and
    /// [`Model::kinematic_limits`].
    pub fn through(
        model: &Model,
        waypoints: &[&[f64]],
        limits: Option<Limits>,
        options: &Options,
    ) -> Result<Self> {
        let n = model.dof();
        if waypoints.len() < 2 {
            return Err(Error::invalid(
                "waypoints",
                waypoints.len(),
                "at least 2 joint vectors",
            ));
        }
        if let Some((k, w)) = waypoints.iter().enumerate().find(|(_, w)| w.len() != n) {
            return Err(Error::invalid(
                format!("waypoints[{k}]"),
                format!("a vector of {} entries", w.len()),
                format!("one entry per joint ({n})"),
            ));
        }
        let m = waypoints.len();
        let s: Vec<f64> = (0..m).map(|i| i as f64 / (m - 1) as f64).collect();
        let cols: Vec<Vec<f64>> = (0..n)
            .map(|j| waypoints.iter().map(|w| w[j]).collect())
            .collect();
        let refs: Vec<&[f64]> = cols.iter().map(Vec::as_slice).collect();
        let ends = SplineEnds::Clamped {
            start: 0.0,
            end: 0.0,
        };
        let joints = cubic_spline_multi(&s, &refs, &[ends])?;
        let path = JointPath::new(&joints).map_err(topp_error)?;
        let limits = match limits {
            Some(l) => l,
            None => {
                let (v, a) = model.kinematic_limits()?;
                let mut l = Limits::symmetric(&v, &a).map_err(topp_error)?;
                if model.effort_limits().iter().any(|e| e.is_finite()) {
                    l = l.with_torque(Torque::from_model(model.clone(), true).map_err(topp_error)?);
                }
                l
            }
        };
        Self::new(&path, &limits, options)
    }

    fn from_plan(plan: Parameterization) -> Self {
        // The ramps a blend may overlap: up to where the path first stops accelerating, and
        // from where it last starts braking.
        let (t, u) = (plan.times(), plan.path_acceleration());
        let d = plan.duration();
        let first = u.iter().position(|v| *v <= 0.0).map_or(d, |i| t[i]);
        let last = u.iter().rposition(|v| *v >= 0.0).map_or(0.0, |i| t[i + 1]);
        let ramps = (first.clamp(0.0, d), (d - last).clamp(0.0, d));
        Self { plan, ramps }
    }

    /// The parameterization: the grid, `ṡ`, `s̈`, the certified peaks, the stops.
    #[must_use]
    pub fn parameterization(&self) -> &Parameterization {
        &self.plan
    }
}

impl Segment for TimeOptimal {
    fn dof(&self) -> usize {
        self.plan.path().dof()
    }

    fn duration(&self) -> f64 {
        self.plan.duration()
    }

    fn kind(&self) -> &'static str {
        "time-optimal"
    }

    fn eval(&self, t: f64, _ws: &mut Workspace, out: &mut JointState) -> Result<()> {
        check_state(out, self.dof())?;
        self.plan
            .eval_into(t, &mut out.q, &mut out.qd, &mut out.qdd);
        out.jerk.fill(0.0);
        out.has_jerk = false;
        Ok(())
    }

    fn breaks(&self) -> Vec<f64> {
        self.plan.times().to_vec()
    }

    fn ramps(&self) -> (f64, f64) {
        self.ramps
    }
}
