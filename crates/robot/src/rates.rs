//! Joint rates of a Cartesian motion: the Jacobian-derivative term and the inverse of `J`.
//!
//! ```text
//! twist     = J(q) qd                      (v of the tool point, w; world axes)
//! twist_dot = J(q) qdd + Jdot(q, qd) qd    (their time derivatives)
//! qd  = J^-1 twist,   qdd = J^-1 (twist_dot - Jdot qd)
//! ```
//! `Jdot qd` is the tool point's acceleration (linear: the second time derivative of its
//! position, not the spatial acceleration) and the last body's angular acceleration when
//! `qdd = 0`. It is computed exactly by one outward pass over the bodies in world axes, with
//! `r` the offset of body `i` from its parent's origin and `z_i` its joint axis:
//! ```text
//! revolute:   w_i = w_p + z_i qd_i          dw_i = dw_p + (w_p x z_i) qd_i
//!             v_i = v_p + w_p x r           a_i  = a_p + dw_p x r + w_p x (w_p x r)
//! prismatic:  w_i = w_p,  dw_i = dw_p,      v_i  = v_p + w_p x r + z_i qd_i
//!             a_i = a_p + dw_p x r + w_p x (w_p x r) + 2 (w_p x z_i) qd_i
//! tool:       a_t = a_n + dw_n x r_t + w_n x (w_n x r_t)
//! ```
//! from a fixed root (`w = v = dw = a = 0`); `Jdot qd = (a_t, dw_n)`. No finite differences.
//!
//! # References
//! B. Siciliano et al., *Robotics: Modelling, Planning and Control*, §3.7 and §4.4 (the
//! second-order differential kinematics); R. Featherstone, "Rigid Body Dynamics Algorithms",
//! §2.11 (classical and spatial accelerations).

use crate::error::{self, Error, Result};
use crate::fk::fk_unchecked;
use crate::jacobian::column;
use crate::model::{Data, JointKind, Model};
use nalgebra::{Matrix6, Vector3, Vector6};

/// Smallest singular value of the Jacobian (units mix m and rad) below which
/// [`joint_rates`] reports [`Error::Singular`] instead of inverting it. At this value a twist of
/// 1 m/s or 1 rad/s can need joint rates of up to 10⁶ rad/s: the move is meaningless long
/// before, but that is for the caller's velocity limits to say; below it the solution loses
/// its digits.
pub const SINGULARITY_THRESHOLD: f64 = 1e-6;

/// `Jdot(q, qd) qd` at the tool point: rows (linear [m/s²], angular [rad/s²]), world axes, the
/// same rows as [`crate::jacobian`]. Writes the poses into `data`; allocates nothing.
///
/// # Errors
/// [`Error::InvalidInput`] / [`Error::InvalidParameter`] for a `q` or `qd` of the wrong length
/// or with a non-finite element.
pub fn jacobian_dot_times_qd(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
) -> Result<[f64; 6]> {
    let n = model.dof();
    error::joint_vector("q", q, n)?;
    error::joint_vector("qd", qd, n)?;
    fk_unchecked(model, data, q);
    let (a, dw) = jdot_qd(model, data, qd);
    let out = [a.x, a.y, a.z, dw.x, dw.y, dw.z];
    error::finite_output(model, "Jdot qd", &out, &[("q", q), ("qd", qd)])?;
    Ok(out)
}

/// The outward pass of the module formula on the poses already in `data`.
fn jdot_qd(model: &Model, data: &Data, qd: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
    let z3 = Vector3::zeros();
    let (mut w, mut dw, mut a) = (z3, z3, z3);
    let mut origin = model.base().translation.vector;
    for (i, j) in model.joints().iter().enumerate() {
        let b = &data.body_poses[i];
        let p = b.translation.vector;
        let r = p - origin;
        let z = b.rotation * j.axis;
        let wz = w.cross(&z) * qd[i];
        a += dw.cross(&r) + w.cross(&w.cross(&r));
        match j.kind {
            JointKind::Revolute => {
                dw += wz;
                w += z * qd[i];
            }
            JointKind::Prismatic => a += wz * 2.0,
        }
        origin = p;
    }
    let r = data.tool_pose.translation.vector - origin;
    a += dw.cross(&r) + w.cross(&w.cross(&r));
    (a, dw)
}

/// Joint velocities and accelerations of a 6-joint arm that give the tool point the `twist`
/// `(v [m/s], w [rad/s])` and its derivative `twist_dot` `(dv/dt [m/s²], dw/dt [rad/s²])`, world
/// axes, at `q`: `qd = J^-1 twist`, `qdd = J^-1 (twist_dot - Jdot qd)`. Writes `qd` and `qdd`
/// into the caller's slices and the poses into `data`; allocates nothing. Returns the
/// Jacobian's smallest singular value (the distance to the singularity).
///
/// # Errors
/// [`Error::InvalidInput`] for an arm that has not 6 joints or slices of the wrong length;
/// [`Error::InvalidParameter`] for a non-finite element of `q`, `twist` or `twist_dot`;
/// [`Error::Singular`] when the smallest singular value of `J` is below
/// [`SINGULARITY_THRESHOLD`] (naming it, the condition number and `q`).
pub fn joint_rates_into(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    twist: &[f64; 6],
    twist_dot: &[f64; 6],
    qd: &mut [f64],
    qdd: &mut [f64],
) -> Result<f64> {
    let n = model.dof();
    if n != 6 {
        return Err(Error::input(
            "model",
            format!(
                "{:?} has {n} joints; joint rates from a twist need exactly 6 (a square Jacobian)",
                model.name()
            ),
        ));
    }
    error::joint_vector("q", q, n)?;
    for (name, v) in [("twist", twist), ("twist_dot", twist_dot)] {
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(Error::invalid(
                format!("{name}[{i}]"),
                v[i],
                "must be finite",
            ));
        }
    }
    for (name, len) in [("qd", qd.len()), ("qdd", qdd.len())] {
        if len != n {
            return Err(Error::input(
                name,
                format!("has {len} elements but the robot has {n} joints"),
            ));
        }
    }
    fk_unchecked(model, data, q);
    let mut jac = Matrix6::zeros();
    for i in 0..6 {
        let (v, w) = column(model, data, i);
        jac.fixed_view_mut::<3, 1>(0, i).copy_from(&v);
        jac.fixed_view_mut::<3, 1>(3, i).copy_from(&w);
    }
    let s = jac.singular_values();
    let (smin, smax) = (s.min(), s.max());
    let singular = || Error::Singular {
        min_singular_value: smin,
        condition: if smin > 0.0 {
            smax / smin
        } else {
            f64::INFINITY
        },
        threshold: SINGULARITY_THRESHOLD,
        context: format!("joint rates at q = {q:?} rad"),
    };
    if smin.is_nan() || smin < SINGULARITY_THRESHOLD {
        return Err(singular());
    }
    let lu = jac.lu();
    let solve = |b: &Vector6<f64>| lu.solve(b).ok_or_else(singular);
    let x = solve(&Vector6::from_column_slice(twist))?;
    qd.copy_from_slice(x.as_slice());
    let (a, dw) = jdot_qd(model, data, qd);
    let rhs = Vector6::from_column_slice(twist_dot) - Vector6::new(a.x, a.y, a.z, dw.x, dw.y, dw.z);
    let y = solve(&rhs)?;
    qdd.copy_from_slice(y.as_slice());
    let inputs = [
        ("q", q),
        ("twist", &twist[..]),
        ("twist_dot", &twist_dot[..]),
    ];
    error::finite_output(model, "qd", qd, &inputs)?;
    error::finite_output(model, "qdd", qdd, &inputs)?;
    Ok(smin)
}

/// As [`joint_rates_into`], returning `(qd, qdd)` (allocates the two vectors).
///
/// ```
/// use soave_robot::{builtin, jacobian, joint_rates};
/// let robot = builtin("puma560")?;
/// let mut data = robot.data();
/// let q = [0.1, 0.4, -0.3, 0.2, 0.5, -0.1];
/// let twist = [0.1, 0.0, 0.0, 0.0, 0.0, 0.0]; // 0.1 m/s along world x, no rotation
/// let twist_dot = [0.0, 0.0, 0.5, 0.0, 0.0, 0.0]; // accelerating up at 0.5 m/s²
/// let (qd, qdd) = joint_rates(&robot, &mut data, &q, &twist, &twist_dot)?;
/// let v = jacobian(&robot, &mut data, &q)? * nalgebra::DVector::from_column_slice(&qd);
/// assert!((v[0] - 0.1).abs() < 1e-12 && v.rows(1, 5).amax() < 1e-12);
/// # let _ = qdd;
/// # Ok::<(), soave_robot::Error>(())
/// ```
///
/// # Errors
/// As [`joint_rates_into`].
pub fn joint_rates(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    twist: &[f64; 6],
    twist_dot: &[f64; 6],
) -> Result<(Vec<f64>, Vec<f64>)> {
    let mut qd = vec![0.0; model.dof()];
    let mut qdd = vec![0.0; model.dof()];
    joint_rates_into(model, data, q, twist, twist_dot, &mut qd, &mut qdd)?;
    Ok((qd, qdd))
}
