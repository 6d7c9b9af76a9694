//! The geometric Jacobian at the tool point, in world axes.
//!
//! ```text
//! revolute i:  J_v = z_i x (p_tool - p_i),  J_w = z_i
//! prismatic i: J_v = z_i,                    J_w = 0
//! ```
//! with `z_i` the joint axis and `p_i` the body origin in the world. Rows 0..3 are the linear
//! velocity of the tool point [m/s per joint unit], rows 3..6 the angular velocity [rad/s]
//! (pinocchio's `LOCAL_WORLD_ALIGNED` frame Jacobian).

use crate::error::{Error, Result};
use crate::fk::forward_kinematics;
use crate::model::{Data, JointKind, Model};
use nalgebra::{Matrix6xX, Vector3};

/// Writes the 6 x n Jacobian at `q` into `out` (and the poses into `data`). Allocates nothing.
///
/// # Errors
/// As [`forward_kinematics`]; [`Error::InvalidInput`] when `out` is not 6 x n.
pub fn jacobian_into(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    out: &mut Matrix6xX<f64>,
) -> Result<()> {
    if out.ncols() != model.dof() {
        return Err(Error::input(
            "out",
            format!(
                "has {} columns but the robot has {} joints",
                out.ncols(),
                model.dof()
            ),
        ));
    }
    forward_kinematics(model, data, q)?;
    fill(model, data, out);
    crate::error::finite_output(model, "the Jacobian", out.as_slice(), &[("q", q)])
}

/// Fills the Jacobian from the poses already in `data`.
#[inline]
pub(crate) fn fill(model: &Model, data: &Data, out: &mut Matrix6xX<f64>) {
    for i in 0..model.dof() {
        let (v, w) = column(model, data, i);
        out.fixed_view_mut::<3, 1>(0, i).copy_from(&v);
        out.fixed_view_mut::<3, 1>(3, i).copy_from(&w);
    }
}

/// Column `i` of the Jacobian, `(J_v, J_w)`, from the poses already in `data`.
#[inline]
pub(crate) fn column(model: &Model, data: &Data, i: usize) -> (Vector3<f64>, Vector3<f64>) {
    let j = &model.joints()[i];
    let b = &data.body_poses[i];
    let z = b.rotation * j.axis;
    match j.kind {
        JointKind::Revolute => (
            z.cross(&(data.tool_pose.translation.vector - b.translation.vector)),
            z,
        ),
        JointKind::Prismatic => (z, Vector3::zeros()),
    }
}

/// The 6 x n Jacobian at `q` (allocates the matrix).
///
/// # Errors
/// As [`forward_kinematics`].
pub fn jacobian(model: &Model, data: &mut Data, q: &[f64]) -> Result<Matrix6xX<f64>> {
    let mut j = Matrix6xX::zeros(model.dof());
    jacobian_into(model, data, q, &mut j)?;
    Ok(j)
}
