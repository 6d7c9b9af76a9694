//! Inverse dynamics by the recursive Newton–Euler algorithm, in body coordinates.
//!
//! ```text
//! forward (i = 0..n):   v_i = X_i v_{i-1} + S_i qd_i
//!                       a_i = X_i a_{i-1} + S_i qdd_i + v_i x S_i qd_i,   a_root = (0, -g)
//!                       f_i = I_i a_i + v_i x* (I_i v_i)
//! backward (i = n..0):  tau_i = S_i^T f_i + armature_i qdd_i + viscous_i qd_i + coulomb_i(sign qd_i)
//!                       f_{i-1} += X_i^T f_i
//! ```
//! Spatial vectors are (angular, linear) pairs at the body origin; gravity enters as a fictitious
//! upward acceleration of the root (Featherstone's trick), so `tau = M(q) qdd + C(q, qd) qd + g(q)
//! + friction`.
//!
//! # References
//! R. Featherstone, "Rigid Body Dynamics Algorithms", Springer 2008, §5.3; J. Carpentier et al.,
//! "The Pinocchio C++ library", SII 2019.

use crate::error::{self, Result};
use crate::model::{Data, JointKind, Model};
use nalgebra::Vector3;

/// Which terms [`rnea_with`] includes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Terms {
    /// Gravity (the model's, in the world frame).
    pub gravity: bool,
    /// Viscous and Coulomb friction.
    pub friction: bool,
    /// Armature (reflected rotor inertia) times qdd.
    pub armature: bool,
}

impl Terms {
    /// Every term.
    pub const ALL: Terms = Terms {
        gravity: true,
        friction: true,
        armature: true,
    };
    /// Rigid bodies only (gravity, no friction, no armature): what pinocchio's `rnea` computes
    /// on a URDF model.
    pub const RIGID: Terms = Terms {
        gravity: true,
        friction: false,
        armature: false,
    };
}

/// Joint torques `tau(q, qd, qdd)` with gravity, armature and friction, written to `data.tau`
/// and returned. Allocates nothing.
///
/// # Errors
/// [`crate::Error::InvalidInput`] / [`crate::Error::InvalidParameter`] for vectors of the wrong
/// length or with non-finite elements.
pub fn rnea<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<&'a [f64]> {
    rnea_with(model, data, q, qd, qdd, Terms::ALL)
}

/// As [`rnea`], choosing the terms.
///
/// # Errors
/// As [`rnea`].
pub fn rnea_with<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    terms: Terms,
) -> Result<&'a [f64]> {
    let n = model.dof();
    error::joint_vector("q", q, n)?;
    error::joint_vector("qd", qd, n)?;
    error::joint_vector("qdd", qdd, n)?;
    rnea_unchecked(model, data, q, qd, qdd, terms);
    error::finite_output(
        model,
        "tau",
        &data.tau,
        &[("q", q), ("qd", qd), ("qdd", qdd)],
    )?;
    Ok(&data.tau)
}

/// The algorithm on checked input.
#[inline]
pub(crate) fn rnea_unchecked(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    terms: Terms,
) {
    let g_root = if terms.gravity {
        model.base().rotation.inverse() * model.gravity()
    } else {
        Vector3::zeros()
    };
    let mut w_p = Vector3::zeros();
    let mut v_p = Vector3::zeros();
    let mut dw_p = Vector3::zeros();
    let mut dv_p = -g_root;
    for (i, j) in model.joints().iter().enumerate() {
        let l = j.local(q[i]);
        data.local_poses[i] = l;
        let rt = l.rotation.inverse();
        let p = l.translation.vector;
        let mut w = rt * w_p;
        let mut v = rt * (v_p + w_p.cross(&p));
        let mut dw = rt * dw_p;
        let mut dv = rt * (dv_p + dw_p.cross(&p));
        let s_qd = j.axis * qd[i];
        match j.kind {
            JointKind::Revolute => {
                w += s_qd;
                dw += j.axis * qdd[i] + w.cross(&s_qd);
                dv += v.cross(&s_qd);
            }
            JointKind::Prismatic => {
                v += s_qd;
                dv += j.axis * qdd[i] + w.cross(&s_qd);
            }
        }
        let b = &j.inertial;
        let c = b.com;
        let lin = (v + w.cross(&c)) * b.mass;
        let ang = b.inertia * w + c.cross(&lin);
        let lin_a = (dv + dw.cross(&c)) * b.mass;
        let ang_a = b.inertia * dw + c.cross(&lin_a);
        data.force[i] = (ang_a + w.cross(&ang) + v.cross(&lin), lin_a + w.cross(&lin));
        data.velocity[i] = (w, v);
        data.acceleration[i] = (dw, dv);
        w_p = w;
        v_p = v;
        dw_p = dw;
        dv_p = dv;
    }
    for i in (0..model.dof()).rev() {
        let j = &model.joints()[i];
        let (fn_, fl) = data.force[i];
        let mut tau = match j.kind {
            JointKind::Revolute => j.axis.dot(&fn_),
            JointKind::Prismatic => j.axis.dot(&fl),
        };
        if terms.armature {
            tau += j.armature * qdd[i];
        }
        if terms.friction {
            tau += j.friction.viscous * qd[i] + j.friction.coulomb(qd[i]);
        }
        data.tau[i] = tau;
        if i > 0 {
            let l = &data.local_poses[i];
            let r = l.rotation;
            let fl_p = r * fl;
            let fn_p = r * fn_ + l.translation.vector.cross(&fl_p);
            data.force[i - 1].0 += fn_p;
            data.force[i - 1].1 += fl_p;
        }
    }
}

/// Zero velocities and accelerations for arms of up to 64 joints, without allocating.
static ZEROS: [f64; 64] = [0.0; 64];

/// The gravity torques `g(q)` (qd = qdd = 0, no friction) into `data.tau`.
///
/// # Errors
/// As [`rnea`].
pub fn gravity_torques<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> Result<&'a [f64]> {
    let n = model.dof();
    error::joint_vector("q", q, n)?;
    let terms = Terms {
        gravity: true,
        friction: false,
        armature: false,
    };
    if n <= ZEROS.len() {
        rnea_unchecked(model, data, q, &ZEROS[..n], &ZEROS[..n], terms);
    } else {
        let z = vec![0.0; n];
        rnea_unchecked(model, data, q, &z, &z, terms);
    }
    error::finite_output(model, "tau", &data.tau, &[("q", q)])?;
    Ok(&data.tau)
}

/// Torques along sampled joint states: `positions`, `velocities`, `accelerations` row-major
/// `n_samples x dof` (the layout of [`soave_traj::MultiSamples`]). Returns row-major torques.
///
/// # Errors
/// [`crate::Error::InvalidInput`] when the lengths are not a multiple of the joint count or
/// differ; as [`rnea`] for non-finite values.
pub fn torques_along(
    model: &Model,
    positions: &[f64],
    velocities: &[f64],
    accelerations: &[f64],
    terms: Terms,
) -> Result<Vec<f64>> {
    let n = model.dof();
    if positions.len() % n != 0 {
        return Err(crate::Error::input(
            "positions",
            format!(
                "has {} values, not a multiple of {n} joints",
                positions.len()
            ),
        ));
    }
    error::joint_vector("velocities", velocities, positions.len()).map_err(|_| {
        crate::Error::input(
            "velocities",
            format!("must have {} finite values like positions", positions.len()),
        )
    })?;
    error::joint_vector("accelerations", accelerations, positions.len()).map_err(|_| {
        crate::Error::input(
            "accelerations",
            format!("must have {} finite values like positions", positions.len()),
        )
    })?;
    let mut data = model.data();
    let mut out = Vec::with_capacity(positions.len());
    for k in 0..positions.len() / n {
        let r = k * n..(k + 1) * n;
        rnea_with(
            model,
            &mut data,
            &positions[r.clone()],
            &velocities[r.clone()],
            &accelerations[r],
            terms,
        )?;
        out.extend_from_slice(&data.tau);
    }
    Ok(out)
}
