//! Forward kinematics: the world pose of every body, the flange and the tool.
//!
//! ```text
//! T_world_tool(q) = $BASE * prod_i (placement_i * motion_i(q_i)) * flange * $TOOL
//! ```

use crate::error::{self, Result};
use crate::model::{Data, Model};
use crate::pose::Transform;

/// Computes the world pose of every body, the flange and the tool into `data` and returns the
/// tool pose. Allocates nothing.
///
/// # Errors
/// [`crate::Error::InvalidInput`] for a `q` of the wrong length, [`crate::Error::InvalidParameter`]
/// for a non-finite element.
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) -> Result<Transform> {
    error::joint_vector("q", q, model.dof())?;
    fk_unchecked(model, data, q);
    let t = &data.tool_pose;
    error::finite_output(
        model,
        "the tool position",
        t.translation.vector.as_slice(),
        &[("q", q)],
    )?;
    error::finite_output(
        model,
        "the tool rotation",
        t.rotation.matrix().as_slice(),
        &[("q", q)],
    )?;
    Ok(data.tool_pose)
}

/// As [`forward_kinematics`] for a `q` already checked (internal hot loops).
#[inline]
pub(crate) fn fk_unchecked(model: &Model, data: &mut Data, q: &[f64]) {
    let mut t = *model.base();
    for (i, (j, &qi)) in model.joints().iter().zip(q).enumerate() {
        let l = j.local(qi);
        data.local_poses[i] = l;
        t *= l;
        data.body_poses[i] = t;
    }
    data.flange_pose = t * model.flange();
    data.tool_pose = data.flange_pose * model.tool();
}

/// The pose of the flange in the robot's root frame (no $BASE, no $TOOL), without a workspace.
/// Used by the closed-form solvers' checks.
#[must_use]
pub(crate) fn flange_in_root(model: &Model, q: &[f64]) -> Transform {
    let mut t = Transform::identity();
    for (j, &qi) in model.joints().iter().zip(q) {
        t *= j.local(qi);
    }
    t * model.flange()
}

/// Convenience: the tool pose at `q` with a fresh workspace (allocates).
///
/// # Errors
/// As [`forward_kinematics`].
pub fn tool_pose(model: &Model, q: &[f64]) -> Result<Transform> {
    let mut d = model.data();
    forward_kinematics(model, &mut d, q)
}
