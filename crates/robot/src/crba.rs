//! The joint-space mass matrix by the composite rigid body algorithm.
//!
//! ```text
//! Ic_i = I_i + sum_{children} X^T Ic_child X
//! M_ii = S_i^T Ic_i S_i + armature_i,   M_ji = S_j^T (X^T ... Ic_i S_i)  for j < i
//! ```
//! with the composite inertias kept as (mass, centre of mass, inertia about it) and spatial
//! forces as (moment, force) pairs in body frames.
//!
//! # References
//! R. Featherstone, "Rigid Body Dynamics Algorithms", Springer 2008, §6.2.

use crate::error::{self, Result};
use crate::model::{Data, JointKind, Model};
use nalgebra::{DMatrix, Vector3};

/// The spatial force `Ic S` of the joint's unit motion on a composite body (mass m, centre c,
/// inertia I_c about c): revolute `(I_o a, m a x c)` with `I_o = I_c + m (|c|² 1 - c c^T)`,
/// prismatic `(m c x a, m a)`.
#[inline]
fn unit_force(
    kind: JointKind,
    axis: &Vector3<f64>,
    b: &crate::model::Inertial,
) -> (Vector3<f64>, Vector3<f64>) {
    match kind {
        JointKind::Revolute => {
            let l = axis.cross(&b.com) * b.mass;
            (b.inertia * axis + b.com.cross(&l), l)
        }
        JointKind::Prismatic => {
            let l = axis * b.mass;
            (b.com.cross(&l), l)
        }
    }
}

#[inline]
fn project(kind: JointKind, axis: &Vector3<f64>, f: &(Vector3<f64>, Vector3<f64>)) -> f64 {
    match kind {
        JointKind::Revolute => axis.dot(&f.0),
        JointKind::Prismatic => axis.dot(&f.1),
    }
}

/// Writes the n x n mass matrix `M(q)` (armature included) into `out`. Allocates nothing.
///
/// # Errors
/// As [`crate::forward_kinematics`]; [`crate::Error::InvalidInput`] when `out` is not n x n.
pub fn mass_matrix_into(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    out: &mut DMatrix<f64>,
) -> Result<()> {
    let n = model.dof();
    error::joint_vector("q", q, n)?;
    if out.nrows() != n || out.ncols() != n {
        return Err(crate::Error::input(
            "out",
            format!("is {} x {} but must be {n} x {n}", out.nrows(), out.ncols()),
        ));
    }
    let joints = model.joints();
    for (i, j) in joints.iter().enumerate() {
        data.local_poses[i] = j.local(q[i]);
        data.composite[i] = j.inertial;
    }
    // composite bodies: Ic_{i-1} += X_i^T Ic_i X_i (mass, centre, inertia moved to the parent)
    for i in (1..n).rev() {
        let moved = data.composite[i].transformed(&data.local_poses[i]);
        data.composite[i - 1] = data.composite[i - 1].merged(&moved);
    }
    for i in 0..n {
        let j = &joints[i];
        let mut f = unit_force(j.kind, &j.axis, &data.composite[i]);
        out[(i, i)] = project(j.kind, &j.axis, &f) + j.armature;
        for k in (1..=i).rev() {
            // the force seen from body k - 1
            let l = &data.local_poses[k];
            let fl = l.rotation * f.1;
            f = (l.rotation * f.0 + l.translation.vector.cross(&fl), fl);
            let jk = &joints[k - 1];
            let v = project(jk.kind, &jk.axis, &f);
            out[(k - 1, i)] = v;
            out[(i, k - 1)] = v;
        }
    }
    error::finite_output(model, "the mass matrix", out.as_slice(), &[("q", q)])
}

/// The n x n mass matrix `M(q)` (allocates the matrix).
///
/// # Errors
/// As [`mass_matrix_into`].
pub fn mass_matrix(model: &Model, data: &mut Data, q: &[f64]) -> Result<DMatrix<f64>> {
    let mut m = DMatrix::zeros(model.dof(), model.dof());
    mass_matrix_into(model, data, q, &mut m)?;
    Ok(m)
}
