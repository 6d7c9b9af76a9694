//! Limits through a robot model: joint torques by inverse dynamics (with the model's friction)
//! and the speed of the tool point.
//!
//! Along the path, with `x = ṡ²` and `u = s̈`, the recursive Newton–Euler torques split as
//!
//! ```text
//! τ(s) = a(s) u + b(s) x + c(s) + fv q'(s) ṡ + coulomb(sign q'(s))
//! c = RNEA(q, 0, 0)            (gravity)
//! a = RNEA(q, 0, q') − c       (the mass matrix times q', armature included)
//! b = RNEA(q, q', q'') − c     (M q'' plus the Coriolis and centrifugal terms)
//! ```
//!
//! (rigid terms without friction in the three calls). For `ṡ > 0` the joint velocity
//! `q' ṡ` has the sign of `q'`, so the Coulomb term is a constant per grid point; at rest
//! (`ṡ = 0`) the model's Coulomb term is zero, so both values are kept (the upper limit sees the
//! larger, the lower one the smaller). The viscous term `fv q' √x` is concave in `x`: it is
//! bounded by its tangent on the side where it grows the torque and by its chord on `[0, x_cap]`
//! (or zero) on the other, so that every linear constraint the solver uses is implied by the
//! true one (sound), and the tangent point follows the previous solution.
//!
//! The tool-point speed is `|J_v(q) q'| ṡ`, a bound on `x` per grid point.

use crate::error::{Error, Result};
use soave_robot::nalgebra::{Matrix6xX, Vector3};
use soave_robot::{jacobian_into, Data, JointKind, Model, Terms, Transform};

/// Torque limits of a robot model along the path: `lower_j ≤ τ_j ≤ upper_j` with `τ` from the
/// model's inverse dynamics (gravity, armature, and friction when asked).
#[derive(Debug, Clone, PartialEq)]
pub struct Torque {
    /// The robot (its joint count must be the path's).
    pub model: Model,
    /// Lowest torque per joint [N·m] (< 0; -inf for none).
    pub lower: Vec<f64>,
    /// Highest torque per joint [N·m] (> 0; inf for none).
    pub upper: Vec<f64>,
    /// Include the model's viscous and Coulomb friction.
    pub friction: bool,
}

impl Torque {
    /// Asymmetric torque limits.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for vectors whose length is not the model's joint count;
    /// [`Error::InvalidParameter`] for an upper limit that is not > 0 or a lower one not < 0.
    pub fn new(model: Model, lower: &[f64], upper: &[f64], friction: bool) -> Result<Self> {
        let n = model.dof();
        for (name, v) in [("torque_lower", lower), ("torque_upper", upper)] {
            if v.len() != n {
                return Err(Error::input(
                    name,
                    format!(
                        "has {} entries; the robot has {n} joints, one per joint",
                        v.len()
                    ),
                ));
            }
        }
        for j in 0..n {
            if upper[j].is_nan() || upper[j] <= 0.0 {
                return Err(Error::invalid(
                    format!("torque_upper[{j}]"),
                    upper[j],
                    "a torque > 0 (inf for none)",
                ));
            }
            if lower[j].is_nan() || lower[j] >= 0.0 {
                return Err(Error::invalid(
                    format!("torque_lower[{j}]"),
                    lower[j],
                    "a torque < 0 (-inf for none)",
                ));
            }
        }
        Ok(Self {
            model,
            lower: lower.to_vec(),
            upper: upper.to_vec(),
            friction,
        })
    }

    /// Symmetric limits `|τ_j| ≤ limit_j`.
    ///
    /// # Errors
    /// As [`Torque::new`].
    pub fn symmetric(model: Model, limit: &[f64], friction: bool) -> Result<Self> {
        let lo: Vec<f64> = limit.iter().map(|v| -v).collect();
        Self::new(model, &lo, limit, friction).map_err(|e| match e {
            Error::InvalidParameter { name, value, .. } if name.starts_with("torque_") => {
                let neg = name.starts_with("torque_lower");
                Error::InvalidParameter {
                    name: name
                        .replace("torque_lower", "torque")
                        .replace("torque_upper", "torque"),
                    value: if neg { -value } else { value },
                    allowed: "a torque > 0 (inf for none)".into(),
                }
            }
            Error::InvalidInput { name, message } => Error::InvalidInput {
                name: name.replace("torque_lower", "torque"),
                message,
            },
            e => e,
        })
    }

    /// The model's own effort limits (URDF `effort`, the built-in arms' tables).
    ///
    /// # Errors
    /// As [`Torque::new`] (a model without effort limits has infinite ones, which is allowed).
    pub fn from_model(model: Model, friction: bool) -> Result<Self> {
        let e = model.effort_limits();
        Self::symmetric(model, &e, friction)
    }

    pub(crate) fn terms(&self) -> Terms {
        Terms {
            gravity: true,
            friction: self.friction,
            armature: true,
        }
    }
}

/// A limit on the speed of the tool point (the model's TCP): `|J_v(q) q̇| ≤ speed`.
#[derive(Debug, Clone, PartialEq)]
pub struct TcpSpeed {
    /// The robot (its joint count must be the path's).
    pub model: Model,
    /// Largest tool-point speed [m/s] (> 0).
    pub speed: f64,
}

impl TcpSpeed {
    /// # Errors
    /// [`Error::InvalidParameter`] for a speed that is not a finite number > 0.
    pub fn new(model: Model, speed: f64) -> Result<Self> {
        if !(speed.is_finite() && speed > 0.0) {
            return Err(Error::invalid(
                "tcp_speed",
                speed,
                "a finite tool speed > 0 [m/s]",
            ));
        }
        Ok(Self { model, speed })
    }
}

/// Work buffers for the model evaluations (allocated once per solve).
pub(crate) struct Work {
    data: Data,
    poses: Vec<Transform>,
    /// Per joint and pass (gravity, `a`, `b`): the body force (moment, force).
    force: Vec<[(Vector3<f64>, Vector3<f64>); 3]>,
    jac: Matrix6xX<f64>,
}

impl Work {
    pub(crate) fn new(model: &Model) -> Self {
        let n = model.dof();
        Self {
            data: model.data(),
            poses: vec![Transform::identity(); n],
            force: vec![[(Vector3::zeros(), Vector3::zeros()); 3]; n],
            jac: Matrix6xX::zeros(n),
        }
    }
}

/// The torque decomposition at one point (`a`, `b`, `c` into the slices, from `q`, `q'`,
/// `q''`) in one sweep: the three Newton–Euler passes (gravity alone; `q̈ = q'`; `q̇ = q'`
/// with `q̈ = q''`, both without gravity) share the joint transforms, which cost most of an
/// RNEA. The same recursion as soave-robot's RNEA (rigid bodies and armature), so the same
/// numbers up to rounding (a unit test compares them).
#[allow(clippy::too_many_arguments, clippy::many_single_char_names)]
pub(crate) fn decompose_fused(
    model: &Model,
    w: &mut Work,
    q: &[f64],
    d1: &[f64],
    d2: &[f64],
    a: &mut [f64],
    b: &mut [f64],
    c: &mut [f64],
) {
    let g_root = model.base().rotation.inverse() * model.gravity();
    let z = Vector3::zeros();
    // Per pass: angular and linear velocity and acceleration of the parent body.
    let mut st = [(z, z, z, -g_root), (z, z, z, z), (z, z, z, z)];
    for (i, j) in model.joints().iter().enumerate() {
        let l = j.local(q[i]);
        let rt = l.rotation.inverse();
        let p = l.translation.vector;
        let ine = &j.inertial;
        let com = ine.com;
        for (k, s) in st.iter_mut().enumerate() {
            let (w_p, v_p, dw_p, dv_p) = *s;
            if k < 2 {
                // The gravity and `a` passes have q̇ = 0: no velocity anywhere, so none of its
                // terms (half of the work).
                let qdd = if k == 0 { 0.0 } else { d1[i] };
                let mut dw = rt * dw_p;
                let mut dv = rt * (dv_p + dw_p.cross(&p));
                match j.kind {
                    JointKind::Revolute => dw += j.axis * qdd,
                    JointKind::Prismatic => dv += j.axis * qdd,
                }
                let lin_a = (dv + dw.cross(&com)) * ine.mass;
                let ang_a = ine.inertia * dw + com.cross(&lin_a);
                w.force[i][k] = (ang_a, lin_a);
                *s = (z, z, dw, dv);
                continue;
            }
            let (qd, qdd) = (d1[i], d2[i]);
            let mut wv = rt * w_p;
            let mut v = rt * (v_p + w_p.cross(&p));
            let mut dw = rt * dw_p;
            let mut dv = rt * (dv_p + dw_p.cross(&p));
            let s_qd = j.axis * qd;
            match j.kind {
                JointKind::Revolute => {
                    wv += s_qd;
                    dw += j.axis * qdd + wv.cross(&s_qd);
                    dv += v.cross(&s_qd);
                }
                JointKind::Prismatic => {
                    v += s_qd;
                    dv += j.axis * qdd + wv.cross(&s_qd);
                }
            }
            let lin = (v + wv.cross(&com)) * ine.mass;
            let ang = ine.inertia * wv + com.cross(&lin);
            let lin_a = (dv + dw.cross(&com)) * ine.mass;
            let ang_a = ine.inertia * dw + com.cross(&lin_a);
            w.force[i][k] = (
                ang_a + wv.cross(&ang) + v.cross(&lin),
                lin_a + wv.cross(&lin),
            );
            *s = (wv, v, dw, dv);
        }
        w.poses[i] = l;
    }
    for i in (0..model.dof()).rev() {
        let j = &model.joints()[i];
        for k in 0..3 {
            let (fm, fl) = w.force[i][k];
            let mut tau = match j.kind {
                JointKind::Revolute => j.axis.dot(&fm),
                JointKind::Prismatic => j.axis.dot(&fl),
            };
            match k {
                0 => c[i] = tau,
                1 => {
                    tau += j.armature * d1[i];
                    a[i] = tau;
                }
                _ => {
                    tau += j.armature * d2[i];
                    b[i] = tau;
                }
            }
            if i > 0 {
                let l = &w.poses[i];
                let fl_p = l.rotation * fl;
                let fm_p = l.rotation * fm + l.translation.vector.cross(&fl_p);
                w.force[i - 1][k].0 += fm_p;
                w.force[i - 1][k].1 += fl_p;
            }
        }
    }
}

/// `|J_v(q) q'|`: the tool-point speed per unit of path velocity.
pub(crate) fn tcp_gain(model: &Model, w: &mut Work, q: &[f64], d1: &[f64]) -> f64 {
    if jacobian_into(model, &mut w.data, q, &mut w.jac).is_err() {
        return f64::NAN;
    }
    let mut v = [0.0f64; 3];
    for (i, &d) in d1.iter().enumerate() {
        for (r, vr) in v.iter_mut().enumerate() {
            *vr += w.jac[(r, i)] * d;
        }
    }
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use soave_robot::rnea_with;

    /// The torque decomposition by three calls of soave-robot's RNEA (the reference).
    #[allow(clippy::too_many_arguments)]
    fn decompose(
        model: &Model,
        w: &mut Work,
        q: &[f64],
        d1: &[f64],
        d2: &[f64],
        a: &mut [f64],
        b: &mut [f64],
        c: &mut [f64],
    ) {
        let z = vec![0.0; q.len()];
        let mut cz = vec![0.0; q.len()];
        let rigid = Terms {
            gravity: true,
            friction: false,
            armature: true,
        };
        if let Ok(t) = rnea_with(model, &mut w.data, q, &z, &z, rigid) {
            cz.copy_from_slice(t);
        }
        c.copy_from_slice(&cz);
        if let Ok(t) = rnea_with(model, &mut w.data, q, &z, d1, rigid) {
            for j in 0..a.len() {
                a[j] = t[j] - cz[j];
            }
        }
        if let Ok(t) = rnea_with(model, &mut w.data, q, d1, d2, rigid) {
            for j in 0..b.len() {
                b[j] = t[j] - cz[j];
            }
        }
    }

    /// The fused sweep against three calls of soave-robot's RNEA, on the built-in arms.
    #[test]
    fn the_fused_decomposition_matches_three_rnea_calls() {
        let mut state = 3u64;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for name in ["puma560", "ur5e"] {
            let m = soave_robot::builtin(name).unwrap();
            let n = m.dof();
            let mut w = Work::new(&m);
            for _ in 0..200 {
                let q: Vec<f64> = (0..n).map(|_| 3.0 * rnd()).collect();
                let d1: Vec<f64> = (0..n).map(|_| 2.0 * rnd()).collect();
                let d2: Vec<f64> = (0..n).map(|_| 5.0 * rnd()).collect();
                let mut r = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
                let mut f = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
                {
                    let [a, b, c] = &mut r;
                    decompose(&m, &mut w, &q, &d1, &d2, a, b, c);
                }
                {
                    let [a, b, c] = &mut f;
                    decompose_fused(&m, &mut w, &q, &d1, &d2, a, b, c);
                }
                for k in 0..3 {
                    for j in 0..n {
                        let tol = 1e-10 * (1.0 + r[k][j].abs());
                        assert!((r[k][j] - f[k][j]).abs() <= tol, "{name} {k} {j}");
                    }
                }
            }
        }
    }
}
