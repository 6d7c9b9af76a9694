//! `soave.Program` and `soave.Motion`: programs of moves planned into one certified trajectory.
//!
//! Units: rad, m, s. Overrides are percentages (1..100) of the arm's limits.

use crate::arrays::{fixed, vector};
use crate::errors::{InfeasibleError, InvalidInputError};
use crate::robot::{matrix_of, pose_of, PyRobot};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use soave_motion as mo;
use std::sync::Mutex;

/// Errors of the motion layer: bad parameters as InvalidInputError, errors of one move (they
/// start with "move i:") as InfeasibleError.
pub(crate) fn err(e: mo::Error) -> PyErr {
    match e {
        mo::Error::InvalidInput { .. } => InvalidInputError::new_err(e.to_string()),
        mo::Error::Traj(t) => crate::errors::traj(t),
        mo::Error::Robot(r) => crate::errors::robot(r),
        mo::Error::Geom(g) => crate::errors::geom(g),
        other => InfeasibleError::new_err(other.to_string()),
    }
}

fn ok<T>(r: mo::Result<T>) -> PyResult<T> {
    r.map_err(err)
}

/// Checks `path_tolerance` [m] of a time-optimal Cartesian move.
fn path_tolerance_of(v: f64) -> PyResult<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(InvalidInputError::new_err(format!(
            "invalid path_tolerance = {v}: must be finite and > 0 [m]"
        )))
    }
}

/// Adds a linear move (or, through `via` [m, user frame], a circular one) of the program's
/// current tool to `target` (user frame) timed by TOPP ([`mo::TimeOptimal::linear`]) under the
/// arm's velocity, acceleration and effort limits and a TCP speed limit at the programmed
/// linear speed; the path fitted within `tolerance` [m, rad].
fn push_time_optimal(
    p: &mut mo::Program,
    via: Option<&soave_robot::nalgebra::Vector3<f64>>,
    target: &soave_robot::Transform,
    o: &mo::cartesian::CartesianOptions,
    end: mo::End,
    tolerance: f64,
) -> mo::Result<usize> {
    if end.blends() {
        return Err(mo::Error::invalid(
            "time_optimal",
            "True with fly, fly_distance or fly_cart",
            "a time-optimal move stops at its target: leave the fly options out",
        ));
    }
    let index = p.len();
    let mut kin = p.model().clone();
    p.frames().apply(&mut kin);
    let kin = std::sync::Arc::new(kin);
    let world = p.frames().to_world(target);
    let topp = mo::CartesianTopp {
        limits: Some(mo::time_optimal::model_limits(p.model())?),
        tolerance,
        angular_tolerance: tolerance,
        ..mo::CartesianTopp::default()
    };
    let seg = match via {
        None => mo::TimeOptimal::linear(&kin, index, p.current(), &world, o, &topp),
        Some(v) => {
            let v = p.frames().uframe * soave_robot::nalgebra::Point3::from(*v);
            mo::TimeOptimal::circular(&kin, index, p.current(), &v.coords, &world, o, &topp)
        }
    }
    .map_err(|e| e.in_move(index))?;
    p.push(Box::new(seg), mo::End::Fine)
}

#[allow(clippy::too_many_arguments)]
fn options(
    speed: f64,
    acceleration: f64,
    deceleration: f64,
    law: &str,
    jerk_time: Option<f64>,
    fly: Option<f64>,
    fly_distance: Option<f64>,
) -> PyResult<mo::MoveOptions> {
    let law = match (law, jerk_time) {
        ("trapezoid", None) => mo::ProfileKind::Trapezoid,
        ("trapezoid", Some(_)) => {
            return Err(InvalidInputError::new_err(
                "invalid jerk_time: the trapezoid has no jerk limit; use law='double_s'",
            ))
        }
        ("double_s", Some(jerk_time)) => mo::ProfileKind::DoubleS { jerk_time },
        ("double_s", None) => {
            return Err(InvalidInputError::new_err(
                "invalid jerk_time: law='double_s' needs jerk_time [s] (jerk = acceleration / jerk_time)",
            ))
        }
        (other, _) => {
            return Err(InvalidInputError::new_err(format!(
                "invalid law = {other:?}: must be 'trapezoid' or 'double_s'"
            )))
        }
    };
    let end = ending(fly, fly_distance)?;
    let o = mo::MoveOptions {
        speed,
        acceleration,
        deceleration,
        law,
        end,
    };
    ok(o.validate())?;
    Ok(o)
}

/// A 4 x 4 pose and a 6-vector twist.
type PoseAndTwist<'py> = (Bound<'py, numpy::PyArray2<f64>>, Bound<'py, PyArray1<f64>>);

/// How a move ends: fine, or one of the blends.
fn ending(fly: Option<f64>, fly_distance: Option<f64>) -> PyResult<mo::End> {
    ending3(fly, fly_distance, None)
}

/// How a linear move ends: fine, a joint-space blend, or FLY_CART (`fly_cart` [m]).
fn ending3(
    fly: Option<f64>,
    fly_distance: Option<f64>,
    fly_cart: Option<f64>,
) -> PyResult<mo::End> {
    let end = match (fly, fly_distance, fly_cart) {
        (None, None, None) => mo::End::Fine,
        (Some(percent), None, None) => mo::End::Fly { percent },
        (None, Some(distance), None) => mo::End::FlyDistance { distance },
        (None, None, Some(distance)) => mo::End::FlyCartesian { distance },
        _ => {
            return Err(InvalidInputError::new_err(
                "invalid fly, fly_distance and fly_cart: give at most one of them",
            ))
        }
    };
    ok(end.validate())?;
    Ok(end)
}

/// The options of a Cartesian move.
fn cartesian_options(
    period: f64,
    limits: [f64; 4],
    law: &str,
    max_jerk: Option<f64>,
    orientation: &str,
    config: Option<&str>,
) -> PyResult<mo::cartesian::CartesianOptions> {
    let mut o = mo::cartesian::CartesianOptions::new(soave_geom::PoseLimits {
        max_linear_velocity: limits[0],
        max_linear_acceleration: limits[1],
        max_angular_velocity: limits[2],
        max_angular_acceleration: limits[3],
    });
    o.law = soave_traj::LawSpec::parse(law, max_jerk).map_err(crate::errors::traj)?;
    o.orientation = match orientation {
        "axis_angle" => mo::cartesian::OrientationMode::AxisAngle,
        "path_relative" => mo::cartesian::OrientationMode::PathRelative,
        other => {
            return Err(InvalidInputError::new_err(format!(
                "invalid orientation = {other:?}: must be 'axis_angle' or 'path_relative'"
            )))
        }
    };
    o.period = period;
    o.configuration = config
        .map(|c| {
            c.parse::<soave_robot::Configuration>()
                .map_err(|e| InvalidInputError::new_err(e.to_string()))
        })
        .transpose()?;
    Ok(o)
}

/// The frame a relative move is written in.
fn relative_to(frame: &str) -> PyResult<mo::RelativeTo> {
    match frame {
        "base" => Ok(mo::RelativeTo::Base),
        "tool" => Ok(mo::RelativeTo::Tool),
        "user" => Ok(mo::RelativeTo::User),
        other => Err(InvalidInputError::new_err(format!(
            "invalid frame = {other:?}: must be 'base', 'tool' or 'user'"
        ))),
    }
}

const JOINT_KEYS: [&str; 5] = ["speed", "acceleration", "deceleration", "law", "jerk_time"];
const LINEAR_KEYS: [&str; 8] = [
    "linear_speed",
    "linear_acceleration",
    "angular_speed",
    "angular_acceleration",
    "law",
    "max_jerk",
    "orientation",
    "config",
];

/// How a relative move (or move_to) gets to its target, from its keyword arguments: `path`
/// ('joint', the default, or 'linear'), the options of joint_to or of linear_to for that path,
/// and fly or fly_distance.
fn path_of(period: f64, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<(mo::Path, Option<f64>)> {
    let get = |key: &str| -> PyResult<Option<Bound<'_, PyAny>>> {
        match kwargs {
            Some(d) => d.get_item(key),
            None => Ok(None),
        }
    };
    let num = |key: &str| -> PyResult<Option<f64>> {
        get(key)?
            .filter(|v| !v.is_none())
            .map(|v| {
                v.extract::<f64>().map_err(|_| {
                    InvalidInputError::new_err(format!("invalid {key}: must be a number"))
                })
            })
            .transpose()
    };
    let text = |key: &str| -> PyResult<Option<String>> {
        get(key)?
            .filter(|v| !v.is_none())
            .map(|v| {
                v.extract::<String>().map_err(|_| {
                    InvalidInputError::new_err(format!("invalid {key}: must be a string"))
                })
            })
            .transpose()
    };
    let path = text("path")?.unwrap_or_else(|| "joint".to_string());
    let allowed: &[&str] = match path.as_str() {
        "joint" => &JOINT_KEYS,
        "linear" => &LINEAR_KEYS,
        other => {
            return Err(InvalidInputError::new_err(format!(
                "invalid path = {other:?}: must be 'joint' or 'linear'"
            )))
        }
    };
    if let Some(d) = kwargs {
        for k in d.keys() {
            let k: String = k.extract()?;
            let common = if path == "linear" {
                &[
                    "path",
                    "fly",
                    "fly_distance",
                    "fly_cart",
                    "time_optimal",
                    "path_tolerance",
                ][..]
            } else {
                &["path", "fly", "fly_distance", "time_optimal"][..]
            };
            if !(allowed.contains(&k.as_str()) || common.contains(&k.as_str())) {
                return Err(InvalidInputError::new_err(format!(
                    "invalid keyword {k:?} for path = {path:?}: allowed are {}, {}",
                    common.join(", "),
                    allowed.join(", ")
                )));
            }
        }
    }
    let time_optimal = match get("time_optimal")? {
        Some(v) if !v.is_none() => v.extract::<bool>().map_err(|_| {
            InvalidInputError::new_err("invalid time_optimal: must be True or False")
        })?,
        _ => false,
    };
    let tolerance = if time_optimal {
        Some(path_tolerance_of(num("path_tolerance")?.unwrap_or(1e-5))?)
    } else {
        if num("path_tolerance")?.is_some() {
            return Err(InvalidInputError::new_err(
                "invalid path_tolerance: it applies with time_optimal=True only",
            ));
        }
        None
    };
    let (fly, fly_distance) = (num("fly")?, num("fly_distance")?);
    if path == "joint" {
        let o = options(
            num("speed")?.unwrap_or(100.0),
            num("acceleration")?.unwrap_or(100.0),
            num("deceleration")?.unwrap_or(100.0),
            text("law")?.as_deref().unwrap_or("trapezoid"),
            num("jerk_time")?,
            fly,
            fly_distance,
        )?;
        return Ok((mo::Path::Joint(o), tolerance));
    }
    let mut limits = [0.0; 4];
    for (k, key) in LINEAR_KEYS[..4].iter().enumerate() {
        limits[k] = num(key)?.ok_or_else(|| {
            InvalidInputError::new_err(format!("invalid {key}: path = 'linear' needs it"))
        })?;
    }
    let o = cartesian_options(
        period,
        limits,
        text("law")?.as_deref().unwrap_or("trapezoid"),
        num("max_jerk")?,
        text("orientation")?.as_deref().unwrap_or("axis_angle"),
        text("config")?.as_deref(),
    )?;
    Ok((
        mo::Path::Linear(o, ending3(fly, fly_distance, num("fly_cart")?)?),
        tolerance,
    ))
}

/// Adds a move to the world pose `world` along `path` timed by TOPP (stopping at its target):
/// a linear move as [`push_time_optimal`]; a joint move to the IK solution nearest where the
/// program stands, along its straight joint-space line, under the model's velocity limits
/// times the speed override, its acceleration limits times the lower of the acceleration and
/// deceleration overrides and its effort limits (torque with friction).
fn push_time_optimal_to(
    p: &mut mo::Program,
    world: &soave_robot::Transform,
    path: &mo::Path,
    tolerance: f64,
) -> mo::Result<usize> {
    let index = p.len();
    match path {
        mo::Path::Linear(o, end) => {
            let user = p.frames().to_user(world);
            push_time_optimal(p, None, &user, o, *end, tolerance)
        }
        mo::Path::Joint(o) => {
            if o.end.blends() {
                return Err(mo::Error::invalid(
                    "time_optimal",
                    "True with fly or fly_distance",
                    "a time-optimal move stops at its target: leave the fly options out",
                ));
            }
            let mut kin = p.model().clone();
            p.frames().apply(&mut kin);
            let q = soave_robot::ik_nearest(&kin, world, p.current()).map_err(|e| {
                mo::Error::at_move(index, format!("target unreachable: {e}"), Some(1.0))
            })?;
            p.model()
                .check_limits(&q)
                .map_err(|e| mo::Error::from(e).in_move(index))?;
            let (mut v, mut a) = p.model().kinematic_limits()?;
            let ka = o.acceleration.min(o.deceleration) / 100.0;
            v.iter_mut().for_each(|x| *x *= o.speed / 100.0);
            a.iter_mut().for_each(|x| *x *= ka);
            let mut limits = soave_topp::Limits::symmetric(&v, &a)
                .map_err(|e| mo::Error::invalid("limits", "as given", e.to_string()))?;
            if let Some(t) = mo::time_optimal::model_limits(p.model())?.torque {
                limits = limits.with_torque(t);
            }
            // the straight joint line, linear in the path parameter
            let lines = p
                .current()
                .iter()
                .zip(&q)
                .map(|(x, y)| {
                    soave_traj::PiecewisePolynomial::new(vec![0.0, 1.0], 2, vec![*x, y - x])
                })
                .collect::<Result<Vec<_>, _>>()?;
            let path = soave_topp::JointPath::new(&lines).map_err(|e| {
                mo::Error::at_move(index, format!("the joint move does not move: {e}"), None)
            })?;
            let seg = mo::TimeOptimal::new(&path, &limits, &soave_topp::Options::default())
                .map_err(|e| e.in_move(index))?;
            p.push(Box::new(seg), mo::End::Fine)
        }
    }
}

/// One move of a time-optimal chain from its dict (see `Program.time_optimal_chain`).
fn chain_move(
    p: &mo::Program,
    chain: &mut mo::ToppChain,
    k: usize,
    item: &Bound<'_, PyAny>,
) -> PyResult<()> {
    let d = item
        .cast::<PyDict>()
        .map_err(|_| InvalidInputError::new_err(format!("invalid moves[{k}]: must be a dict")))?;
    let get = |key: &str| -> PyResult<Option<Bound<'_, PyAny>>> {
        Ok(d.get_item(key)?.filter(|v| !v.is_none()))
    };
    let num = |key: &str| -> PyResult<Option<f64>> {
        get(key)?
            .map(|v| {
                v.extract::<f64>().map_err(|_| {
                    InvalidInputError::new_err(format!(
                        "invalid moves[{k}][{key:?}]: must be a number"
                    ))
                })
            })
            .transpose()
    };
    let text = |key: &str| -> PyResult<Option<String>> {
        get(key)?
            .map(|v| {
                v.extract::<String>().map_err(|_| {
                    InvalidInputError::new_err(format!(
                        "invalid moves[{k}][{key:?}]: must be a string"
                    ))
                })
            })
            .transpose()
    };
    let joint = get("q")?.is_some();
    let allowed: &[&str] = if joint {
        &["q", "fly", "fly_distance"]
    } else {
        &[
            "pose",
            "via",
            "fly",
            "fly_distance",
            "linear_speed",
            "linear_acceleration",
            "angular_speed",
            "angular_acceleration",
            "law",
            "max_jerk",
            "orientation",
            "config",
        ]
    };
    for key in d.keys() {
        let key: String = key.extract()?;
        if !allowed.contains(&key.as_str()) {
            return Err(InvalidInputError::new_err(format!(
                "invalid moves[{k}] key {key:?}: allowed are {} (a joint move has 'q', a linear or circular one 'pose')",
                allowed.join(", ")
            )));
        }
    }
    let end = ending(num("fly")?, num("fly_distance")?)?;
    if joint {
        let q = vector(&get("q")?.expect("checked"), &format!("moves[{k}]['q']"))?;
        return ok(chain.joint(&q, end).map(|_| ()));
    }
    let pose = get("pose")?.ok_or_else(|| {
        InvalidInputError::new_err(format!(
            "invalid moves[{k}]: needs 'q' (a joint move) or 'pose' (a linear or circular move)"
        ))
    })?;
    let mut limits = [0.0; 4];
    for (i, key) in LINEAR_KEYS[..4].iter().enumerate() {
        limits[i] = num(key)?.ok_or_else(|| {
            InvalidInputError::new_err(format!(
                "invalid moves[{k}]: a linear or circular move needs {key:?}"
            ))
        })?;
    }
    let o = cartesian_options(
        p.period(),
        limits,
        text("law")?.as_deref().unwrap_or("trapezoid"),
        num("max_jerk")?,
        text("orientation")?.as_deref().unwrap_or("axis_angle"),
        text("config")?.as_deref(),
    )?;
    let world = p.frames().to_world(&pose_of(&pose)?);
    match get("via")? {
        None => ok(chain.linear(&world, &o, end).map(|_| ())),
        Some(v) => {
            let v = fixed(&v, &format!("moves[{k}]['via']"), 3, "a point [m]")?;
            let v = p.frames().uframe * soave_robot::nalgebra::Point3::new(v[0], v[1], v[2]);
            ok(chain.circular(&v.coords, &world, &o, end).map(|_| ()))
        }
    }
}

/// A pose argument that may be None (keep the frame as it is).
fn frame_of(
    pose: Option<&Bound<'_, PyAny>>,
    name: &str,
) -> PyResult<Option<soave_robot::Transform>> {
    pose.filter(|p| !p.is_none())
        .map(|p| {
            pose_of(p).map_err(|e| {
                // "invalid pose: why" becomes "invalid tool: why", so that the message names
                // the parameter as every other refusal does.
                Python::attach(|py| {
                    let msg = e.value(py).to_string();
                    let why = msg.strip_prefix("invalid pose: ").unwrap_or(&msg);
                    InvalidInputError::new_err(format!("invalid {name}: {why}"))
                })
            })
        })
        .transpose()
}

/// A program of moves for one arm, starting at rest at q0 (rad). Each move method returns the
/// move's index; errors of a move name it ("move 2: ...") and leave the program unchanged.
#[pyclass(name = "Program", module = "soave")]
pub struct PyProgram {
    inner: mo::Program,
}

impl PyProgram {
    /// The current tool's TCP in the world where the program stands.
    fn here(&self) -> mo::Result<soave_robot::Transform> {
        let w = self.inner.current_pose()?;
        Ok(self.inner.frames().to_world(&w))
    }
}

#[pymethods]
impl PyProgram {
    /// Program(robot, q0, period=0.002): `period` [s] is the control period of the torque grid
    /// and the sampled checks.
    #[new]
    #[pyo3(signature = (robot, q0, period = 0.002))]
    fn new(robot: &PyRobot, q0: &Bound<'_, PyAny>, period: f64) -> PyResult<Self> {
        let n = robot.model.dof();
        let q0 = fixed(q0, "q0", n, "joint positions [rad]")?;
        let mut inner = ok(mo::Program::new(&robot.model, &q0))?;
        ok(inner.set_period(period))?;
        Ok(Self { inner })
    }

    /// Number of moves.
    fn __len__(&self) -> usize {
        self.inner.len()
    }

    /// The joints where the program stands after its last move [rad].
    #[getter]
    fn current<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.current())
    }

    /// Joint move to the joint vector q [rad]. speed, acceleration, deceleration: % of the
    /// arm's limits (1..100); law 'trapezoid' or 'double_s' (with jerk_time [s]: jerk limit =
    /// acceleration limit / jerk_time); fly: blend into the next move overlapping this % of the
    /// deceleration; fly_distance: blend keeping the tool within this distance [m] of the corner.
    #[pyo3(signature = (q, *, speed = 100.0, acceleration = 100.0, deceleration = 100.0, law = "trapezoid", jerk_time = None, fly = None, fly_distance = None))]
    #[allow(clippy::too_many_arguments)]
    fn joint_to(
        &mut self,
        q: &Bound<'_, PyAny>,
        speed: f64,
        acceleration: f64,
        deceleration: f64,
        law: &str,
        jerk_time: Option<f64>,
        fly: Option<f64>,
        fly_distance: Option<f64>,
    ) -> PyResult<usize> {
        let o = options(
            speed,
            acceleration,
            deceleration,
            law,
            jerk_time,
            fly,
            fly_distance,
        )?;
        let q = vector(q, "q")?;
        ok(self.inner.joint_to(&q, &o))
    }

    /// Joint move to a tool pose (4 x 4, or [x, y, z, rx, ry, rz], in the user frame): the IK solution with
    /// configuration `config` ('S E W T1:1'-style text) when given, else the one nearest the
    /// joints where the program stands. Options as joint_to.
    #[pyo3(signature = (pose, config = None, *, speed = 100.0, acceleration = 100.0, deceleration = 100.0, law = "trapezoid", jerk_time = None, fly = None, fly_distance = None))]
    #[allow(clippy::too_many_arguments)]
    fn joint_to_pose(
        &mut self,
        pose: &Bound<'_, PyAny>,
        config: Option<&str>,
        speed: f64,
        acceleration: f64,
        deceleration: f64,
        law: &str,
        jerk_time: Option<f64>,
        fly: Option<f64>,
        fly_distance: Option<f64>,
    ) -> PyResult<usize> {
        let o = options(
            speed,
            acceleration,
            deceleration,
            law,
            jerk_time,
            fly,
            fly_distance,
        )?;
        let pose = pose_of(pose)?;
        let config = config
            .map(|c| {
                c.parse::<soave_robot::Configuration>()
                    .map_err(|e| InvalidInputError::new_err(e.to_string()))
            })
            .transpose()?;
        ok(self.inner.joint_to_pose(&pose, config.as_ref(), &o))
    }

    /// Linear move of the tool to a pose (4 x 4, or [x, y, z, rx, ry, rz], in the user frame) under the tool's
    /// limits: linear_speed [m/s], linear_acceleration [m/s^2], angular_speed [rad/s],
    /// angular_acceleration [rad/s^2]; law: a Part I law name (max_jerk for double_s);
    /// orientation 'axis_angle' or 'path_relative'; config: the flags the target was taught
    /// with ('S E W'); fly (% of the deceleration) or fly_distance [m] blend into the next move
    /// in joint space; fly_cart [m]: a Cartesian blend into a next linear move (the corner
    /// rounded from this distance on, the TCP speed kept; into another move as fly_distance).
    /// time_optimal: the same path timed by TOPP (joint velocity, acceleration and effort
    /// limits with friction, the TCP speed at most linear_speed; the Cartesian accelerations
    /// and angular_speed are not imposed), its joint path fitted within path_tolerance [m, and
    /// rad for the orientation]; it stops at the target (no fly).
    #[pyo3(signature = (pose, *, linear_speed, linear_acceleration, angular_speed, angular_acceleration, law = "trapezoid", max_jerk = None, orientation = "axis_angle", config = None, fly = None, fly_distance = None, fly_cart = None, time_optimal = false, path_tolerance = 1e-5))]
    #[allow(clippy::too_many_arguments)]
    fn linear_to(
        &mut self,
        pose: &Bound<'_, PyAny>,
        linear_speed: f64,
        linear_acceleration: f64,
        angular_speed: f64,
        angular_acceleration: f64,
        law: &str,
        max_jerk: Option<f64>,
        orientation: &str,
        config: Option<&str>,
        fly: Option<f64>,
        fly_distance: Option<f64>,
        fly_cart: Option<f64>,
        time_optimal: bool,
        path_tolerance: f64,
    ) -> PyResult<usize> {
        let o = cartesian_options(
            self.inner.period(),
            [
                linear_speed,
                linear_acceleration,
                angular_speed,
                angular_acceleration,
            ],
            law,
            max_jerk,
            orientation,
            config,
        )?;
        let end = ending3(fly, fly_distance, fly_cart)?;
        let pose = pose_of(pose)?;
        if time_optimal {
            let tol = path_tolerance_of(path_tolerance)?;
            return ok(push_time_optimal(
                &mut self.inner,
                None,
                &pose,
                &o,
                end,
                tol,
            ));
        }
        ok(self.inner.linear_to(&pose, &o, end))
    }

    /// Circular move of the tool through the point `via` [m] to a pose (both in the user frame); options as
    /// linear_to (time_optimal and path_tolerance too).
    #[pyo3(signature = (via, pose, *, linear_speed, linear_acceleration, angular_speed, angular_acceleration, law = "trapezoid", max_jerk = None, orientation = "axis_angle", config = None, fly = None, fly_distance = None, time_optimal = false, path_tolerance = 1e-5))]
    #[allow(clippy::too_many_arguments)]
    fn circular_to(
        &mut self,
        via: &Bound<'_, PyAny>,
        pose: &Bound<'_, PyAny>,
        linear_speed: f64,
        linear_acceleration: f64,
        angular_speed: f64,
        angular_acceleration: f64,
        law: &str,
        max_jerk: Option<f64>,
        orientation: &str,
        config: Option<&str>,
        fly: Option<f64>,
        fly_distance: Option<f64>,
        time_optimal: bool,
        path_tolerance: f64,
    ) -> PyResult<usize> {
        let o = cartesian_options(
            self.inner.period(),
            [
                linear_speed,
                linear_acceleration,
                angular_speed,
                angular_acceleration,
            ],
            law,
            max_jerk,
            orientation,
            config,
        )?;
        let end = ending(fly, fly_distance)?;
        let via = fixed(via, "via", 3, "a point [m]")?;
        let pose = pose_of(pose)?;
        let via = soave_robot::nalgebra::Vector3::new(via[0], via[1], via[2]);
        if time_optimal {
            let tol = path_tolerance_of(path_tolerance)?;
            return ok(push_time_optimal(
                &mut self.inner,
                Some(&via),
                &pose,
                &o,
                end,
                tol,
            ));
        }
        ok(self.inner.circular_to(&via, &pose, &o, end))
    }

    /// The frames in force for the next move: dict of base, tool, uframe (4 x 4).
    #[getter]
    fn frames<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let f = self.inner.frames();
        let d = PyDict::new(py);
        set!(d, "base", matrix_of(py, &f.base)?)?;
        set!(d, "tool", matrix_of(py, &f.tool)?)?;
        set!(d, "uframe", matrix_of(py, &f.uframe)?)?;
        Ok(d)
    }

    /// Sets $BASE (the robot's root in the world), $TOOL (the tool frame in the flange) and
    /// $UFRAME (the user frame in the world) for the moves added from now on; each is a pose
    /// (4 x 4, or [x, y, z, rx, ry, rz]) or None to keep it. uframe * p = base * FK(q) * tool.
    #[pyo3(signature = (*, base = None, tool = None, uframe = None))]
    fn set_frames(
        &mut self,
        base: Option<&Bound<'_, PyAny>>,
        tool: Option<&Bound<'_, PyAny>>,
        uframe: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let mut f = *self.inner.frames();
        if let Some(b) = frame_of(base, "base")? {
            f.base = b;
        }
        if let Some(t) = frame_of(tool, "tool")? {
            f.tool = t;
        }
        if let Some(u) = frame_of(uframe, "uframe")? {
            f.uframe = u;
        }
        ok(self.inner.set_frames(&f))
    }

    /// The TCP of the current tool where the program stands, in the current user frame (4 x 4).
    #[getter]
    fn current_pose<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let p = ok(self.inner.current_pose())?;
        matrix_of(py, &p)
    }

    /// Move of the TCP to a pose in the user frame; path='joint' (default: the IK solution
    /// nearest the current joints, with joint_to's options) or path='linear' (linear_to's
    /// options); fly / fly_distance as for those.
    #[pyo3(signature = (pose, **kwargs))]
    fn move_to(
        &mut self,
        pose: &Bound<'_, PyAny>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<usize> {
        let (path, topp) = path_of(self.inner.period(), kwargs)?;
        let pose = pose_of(pose)?;
        if let Some(tol) = topp {
            let world = self.inner.frames().to_world(&pose);
            return ok(push_time_optimal_to(&mut self.inner, &world, &path, tol));
        }
        ok(self.inner.move_to(&pose, &path))
    }

    /// Translates the TCP by `by` [m] in the axes of frame 'base', 'tool' or 'user', keeping
    /// the orientation; path and options as move_to.
    #[pyo3(signature = (by, frame = "base", **kwargs))]
    fn translate(
        &mut self,
        by: &Bound<'_, PyAny>,
        frame: &str,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<usize> {
        let frame = relative_to(frame)?;
        let (path, topp) = path_of(self.inner.period(), kwargs)?;
        let by = fixed(by, "by", 3, "a vector [m]")?;
        let by = soave_robot::nalgebra::Vector3::new(by[0], by[1], by[2]);
        if let Some(tol) = topp {
            let index = self.inner.len();
            let here = ok(self.here())?;
            let world = ok(self
                .inner
                .frames()
                .translated(&here, &by, frame)
                .map_err(|e| e.in_move(index)))?;
            return ok(push_time_optimal_to(&mut self.inner, &world, &path, tol));
        }
        ok(self.inner.translate(&by, frame, &path))
    }

    /// Rotates the tool by `angle` [rad] about `axis` (in the axes of frame 'tool', 'base' or
    /// 'user') through the TCP, keeping its position; path and options as move_to.
    #[pyo3(signature = (axis, angle, frame = "tool", **kwargs))]
    fn rotate(
        &mut self,
        axis: &Bound<'_, PyAny>,
        angle: f64,
        frame: &str,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<usize> {
        let frame = relative_to(frame)?;
        let (path, topp) = path_of(self.inner.period(), kwargs)?;
        let axis = fixed(axis, "axis", 3, "a vector")?;
        let axis = soave_robot::nalgebra::Vector3::new(axis[0], axis[1], axis[2]);
        if let Some(tol) = topp {
            let index = self.inner.len();
            let here = ok(self.here())?;
            let world = ok(self
                .inner
                .frames()
                .rotated(&here, &axis, angle, frame)
                .map_err(|e| e.in_move(index)))?;
            return ok(push_time_optimal_to(&mut self.inner, &world, &path, tol));
        }
        ok(self.inner.rotate(&axis, angle, frame, &path))
    }

    /// Move to `pose` (user frame) backed off by `distance` [m] along its approach axis (its
    /// tool z); path and options as move_to.
    #[pyo3(signature = (pose, distance, **kwargs))]
    fn near(
        &mut self,
        pose: &Bound<'_, PyAny>,
        distance: f64,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<usize> {
        let (path, topp) = path_of(self.inner.period(), kwargs)?;
        let pose = pose_of(pose)?;
        if let Some(tol) = topp {
            let index = self.inner.len();
            let world = ok(
                mo::frames::near(&self.inner.frames().to_world(&pose), distance)
                    .map_err(|e| e.in_move(index)),
            )?;
            return ok(push_time_optimal_to(&mut self.inner, &world, &path, tol));
        }
        ok(self.inner.near(&pose, distance, &path))
    }

    /// Backs the TCP off by `distance` [m] from where the program stands along the current
    /// approach axis (the tool's z); path and options as move_to.
    #[pyo3(signature = (distance, **kwargs))]
    fn away(&mut self, distance: f64, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<usize> {
        let (path, topp) = path_of(self.inner.period(), kwargs)?;
        if let Some(tol) = topp {
            let index = self.inner.len();
            let here = ok(self.here())?;
            let world = ok(mo::frames::away(&here, distance).map_err(|e| e.in_move(index)))?;
            return ok(push_time_optimal_to(&mut self.inner, &world, &path, tol));
        }
        ok(self.inner.away(distance, &path))
    }

    /// A blended sequence timed by TOPP as one move: `moves` is a list of dicts, each a joint
    /// move {'q': joints} or a linear move {'pose': pose, 'linear_speed', 'linear_acceleration',
    /// 'angular_speed', 'angular_acceleration' (and law, max_jerk, orientation, config as
    /// linear_to)} or, with 'via': [x, y, z], a circular one (poses and via in the user frame),
    /// each but the last with 'fly' (% of half the shorter of its two moves) or 'fly_distance'
    /// [m] (the TCP within it of the via point), the last without. Their joint paths (the
    /// Cartesian ones fitted within path_tolerance) are joined, the corners rounded in joint
    /// space (corners='cubic', the fastest, or 'quintic', continuous in q''), and timed by one
    /// TOPP at rest at its ends under the arm's velocity, acceleration and effort limits and the
    /// lowest linear_speed of its Cartesian moves. Adds one move (the chain) and returns a dict:
    /// index (the move's), duration [s], tcp_speed (the limit kept, or None), moves (per move:
    /// kind, start, end [s on the chain's clock: when it passes the via points], path_start,
    /// path_end, fit_deviation [m] or None) and corners (per corner: from, radius, start, end,
    /// joint_deviation, tcp_deviation, tcp_max_distance [m]).
    #[pyo3(signature = (moves, *, path_tolerance = 1e-5, corners = "cubic"))]
    fn time_optimal_chain<'py>(
        &mut self,
        py: Python<'py>,
        moves: &Bound<'_, PyAny>,
        path_tolerance: f64,
        corners: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let tol = path_tolerance_of(path_tolerance)?;
        let shape = match corners {
            "cubic" => mo::CornerShape::Cubic,
            "quintic" => mo::CornerShape::Quintic,
            other => {
                return Err(InvalidInputError::new_err(format!(
                    "invalid corners = {other:?}: must be 'cubic' or 'quintic'"
                )))
            }
        };
        let list = moves
            .cast::<PyList>()
            .map_err(|_| InvalidInputError::new_err("invalid moves: must be a list of dicts"))?;
        let mut kin = self.inner.model().clone();
        self.inner.frames().apply(&mut kin);
        let mut chain = ok(mo::ToppChain::new(
            &std::sync::Arc::new(kin),
            self.inner.current(),
        ))?;
        chain.set_corner_shape(shape);
        for (k, item) in list.iter().enumerate() {
            chain_move(&self.inner, &mut chain, k, &item)?;
        }
        let topp = mo::CartesianTopp {
            limits: Some(ok(mo::time_optimal::model_limits(self.inner.model()))?),
            tolerance: tol,
            angular_tolerance: tol,
            ..mo::CartesianTopp::default()
        };
        let index = self.inner.len();
        let seg = ok(py
            .detach(|| chain.build(&topp))
            .map_err(|e| e.in_move(index)))?;
        let rep = seg
            .chain()
            .expect("a chain's timing has its report")
            .clone();
        let duration = mo::Segment::duration(&seg);
        let index = ok(self.inner.push(Box::new(seg), mo::End::Fine))?;
        let out = PyDict::new(py);
        set!(out, "index", index)?;
        set!(out, "duration", duration)?;
        set!(out, "tcp_speed", rep.tcp_speed)?;
        let ms = PyList::empty(py);
        for m in &rep.moves {
            let d = PyDict::new(py);
            set!(d, "kind", m.kind)?;
            set!(d, "start", m.start)?;
            set!(d, "end", m.end)?;
            set!(d, "path_start", m.path_start)?;
            set!(d, "path_end", m.path_end)?;
            set!(d, "fit_deviation", m.fit.map(|f| f.position_deviation))?;
            ms.append(d)?;
        }
        set!(out, "moves", ms)?;
        let cs = PyList::empty(py);
        for c in &rep.corners {
            let d = PyDict::new(py);
            set!(d, "from", c.from)?;
            set!(d, "radius", c.radius)?;
            set!(d, "start", c.start)?;
            set!(d, "end", c.end)?;
            set!(d, "joint_deviation", c.joint_deviation)?;
            set!(d, "tcp_deviation", c.tcp_deviation)?;
            set!(d, "tcp_max_distance", c.tcp_max_distance)?;
            cs.append(d)?;
        }
        set!(out, "corners", cs)?;
        Ok(out)
    }

    /// A pause of `seconds` where the program stands.
    fn dwell(&mut self, seconds: f64) -> PyResult<usize> {
        ok(self.inner.dwell(seconds))
    }

    /// Plans the program into one trajectory (a Motion).
    fn plan(&self, py: Python<'_>) -> PyResult<PyMotion> {
        let m = py.detach(|| self.inner.plan()).map_err(err)?;
        let ws = mo::Workspace::new(m.model());
        let st = mo::JointState::zeros(m.dof());
        Ok(PyMotion {
            inner: m,
            work: Mutex::new((ws, st)),
        })
    }
}

/// A planned program: one exact joint trajectory from rest to rest, its timing and its limit
/// certificate.
#[pyclass(name = "Motion", module = "soave", frozen)]
pub struct PyMotion {
    pub(crate) inner: mo::Motion,
    work: Mutex<(mo::Workspace, mo::JointState)>,
}

impl PyMotion {
    fn state_at(&self, t: f64) -> PyResult<mo::JointState> {
        let mut g = self
            .work
            .lock()
            .map_err(|_| InfeasibleError::new_err("workspace poisoned"))?;
        let (ws, st) = &mut *g;
        ok(self.inner.eval(t, ws, st))?;
        Ok(st.clone())
    }
}

#[pymethods]
impl PyMotion {
    /// Writes the HTML report of this motion to `path` (one self-contained file: animated 3D
    /// arm, timeline, joint plots with limit bands, moves table) and returns the path.
    /// `period` [s]: the sampling of the data the page keeps; `title`: the page's title;
    /// `source`: a program text shown with line numbers; `urdf`: the URDF file the robot was
    /// made from, to draw its visual meshes (STL, DAE, OBJ).
    #[pyo3(signature = (path, *, period = 0.002, title = None, source = None, urdf = None))]
    fn report(
        &self,
        py: Python<'_>,
        path: std::path::PathBuf,
        period: f64,
        title: Option<String>,
        source: Option<String>,
        urdf: Option<std::path::PathBuf>,
    ) -> PyResult<String> {
        crate::report::write_motion(py, &self.inner, path, period, title, source, urdf)
    }

    /// Total duration [s].
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }

    /// Number of moves.
    fn __len__(&self) -> usize {
        self.inner.len()
    }

    /// The state at t [s] (clamped): dict of q, qd, qdd, jerk (arrays, one value per joint).
    fn eval<'py>(&self, py: Python<'py>, t: f64) -> PyResult<Bound<'py, PyDict>> {
        let s = self.state_at(t)?;
        let d = PyDict::new(py);
        set!(d, "q", PyArray1::from_vec(py, s.q))?;
        set!(d, "qd", PyArray1::from_vec(py, s.qd))?;
        set!(d, "qdd", PyArray1::from_vec(py, s.qdd))?;
        set!(d, "jerk", PyArray1::from_vec(py, s.jerk))?;
        Ok(d)
    }

    /// The tool pose (4 x 4, world frame) and twist (6: linear [m/s], angular [rad/s], world
    /// axes) at t [s].
    fn tcp<'py>(&self, py: Python<'py>, t: f64) -> PyResult<PoseAndTwist<'py>> {
        let mut g = self
            .work
            .lock()
            .map_err(|_| InfeasibleError::new_err("workspace poisoned"))?;
        let (ws, st) = &mut *g;
        let (pose, twist) = ok(self.inner.tcp(t, ws, st))?;
        Ok((matrix_of(py, &pose)?, PyArray1::from_slice(py, &twist)))
    }

    /// Samples every `period` [s] from 0, the last sample on the end: dict of t (n,), q, qd,
    /// qdd, jerk (n, dof), tcp_position (n, 3) [m], tcp_twist (n, 6).
    #[pyo3(signature = (period = 0.002))]
    fn sample<'py>(&self, py: Python<'py>, period: f64) -> PyResult<Bound<'py, PyDict>> {
        let s = py.detach(|| self.inner.sample(period)).map_err(err)?;
        let n = s.time.len();
        let dof = s.dof;
        let d = PyDict::new(py);
        set!(d, "t", PyArray1::from_vec(py, s.time))?;
        set!(d, "q", PyArray1::from_vec(py, s.q).reshape([n, dof])?)?;
        set!(d, "qd", PyArray1::from_vec(py, s.qd).reshape([n, dof])?)?;
        set!(d, "qdd", PyArray1::from_vec(py, s.qdd).reshape([n, dof])?)?;
        set!(d, "jerk", PyArray1::from_vec(py, s.jerk).reshape([n, dof])?)?;
        set!(
            d,
            "tcp_position",
            PyArray1::from_vec(py, s.tcp_position).reshape([n, 3])?
        )?;
        set!(
            d,
            "tcp_twist",
            PyArray1::from_vec(py, s.tcp_twist).reshape([n, 6])?
        )?;
        Ok(d)
    }

    /// Each move: list of dicts with index, kind, start, end [s].
    fn moves<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let l = PyList::empty(py);
        for m in self.inner.moves() {
            let d = PyDict::new(py);
            set!(d, "index", m.index)?;
            set!(d, "kind", m.kind)?;
            set!(d, "start", m.start)?;
            set!(d, "end", m.end)?;
            l.append(d)?;
        }
        Ok(l)
    }

    /// Each blend: list of dicts with from (the move that blends out), start, end [s].
    fn blends<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let l = PyList::empty(py);
        for b in self.inner.blends() {
            let d = PyDict::new(py);
            set!(d, "from", b.from)?;
            set!(d, "start", b.start)?;
            set!(d, "end", b.end)?;
            l.append(d)?;
        }
        Ok(l)
    }

    /// The slowed moves: list of dicts with index, factor (new duration / planned),
    /// for_limits, for_blends, for_torque (dynamic scaling for the effort limits), torque_joint
    /// (the joint that set it, or None) and reason ('joint limits', 'blend', 'torque, joint j').
    fn slowed<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let l = PyList::empty(py);
        for s in self.inner.slowed() {
            let d = PyDict::new(py);
            set!(d, "index", s.index)?;
            set!(d, "factor", s.factor)?;
            set!(d, "for_limits", s.for_limits)?;
            set!(d, "for_blends", s.for_blends)?;
            set!(d, "for_torque", s.for_torque)?;
            set!(d, "torque_joint", s.torque_joint)?;
            set!(d, "reason", s.reason())?;
            l.append(d)?;
        }
        Ok(l)
    }

    /// The moves (indices) that asked to fly into the next one but stop at their target: no
    /// blend held the limits without costing more time than it saved.
    fn unmade_blends(&self) -> Vec<usize> {
        self.inner.unmade_blends().to_vec()
    }

    /// The limit certificate: dict of per-joint arrays peak_velocity, peak_acceleration,
    /// peak_jerk, peak_torque (a bound over joint moves and blends), torque_reached (the largest
    /// torque computed at a point), min_position, max_position, velocity_use,
    /// acceleration_use, torque_use (peak / limit, 0 where no limit), and torque_points,
    /// torque_boxes, torque_refinements (ints).
    fn certificate<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = self.inner.certificate();
        let d = PyDict::new(py);
        set!(
            d,
            "peak_velocity",
            PyArray1::from_slice(py, &c.peak_velocity)
        )?;
        set!(
            d,
            "peak_acceleration",
            PyArray1::from_slice(py, &c.peak_acceleration)
        )?;
        set!(d, "peak_jerk", PyArray1::from_slice(py, &c.peak_jerk))?;
        set!(d, "peak_torque", PyArray1::from_slice(py, &c.peak_torque))?;
        set!(d, "min_position", PyArray1::from_slice(py, &c.min_position))?;
        set!(d, "max_position", PyArray1::from_slice(py, &c.max_position))?;
        set!(d, "velocity_use", PyArray1::from_slice(py, &c.velocity_use))?;
        set!(
            d,
            "acceleration_use",
            PyArray1::from_slice(py, &c.acceleration_use)
        )?;
        set!(d, "torque_use", PyArray1::from_slice(py, &c.torque_use))?;
        set!(
            d,
            "torque_reached",
            PyArray1::from_slice(py, &c.torque_reached)
        )?;
        set!(d, "torque_points", c.torque_points)?;
        set!(d, "torque_boxes", c.torque_boxes)?;
        set!(d, "torque_refinements", c.torque_refinements)?;
        Ok(d)
    }
}

/// Registers the motion classes on the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyProgram>()?;
    m.add_class::<PyMotion>()?;
    Ok(())
}
