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
use soave_robot::nalgebra::{Matrix3, Vector3};
use soave_robot::{JointKind, Model, Terms};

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

/// A 3×3 matrix by rows.
type M3 = [[f64; 3]; 3];
/// A vector of the `a` and `b` passes side by side, `[component][pass]`: the compiler keeps
/// each component's pair in one SIMD register.
type Lanes = [[f64; 2]; 3];

/// The constants of one joint for the sweep. Each body gets a frame of its own, turned so that
/// its joint moves about or along z (a DH frame already is; a URDF frame with another axis is
/// turned once here): the joint's rotation is then a sine and a cosine, and its torque the z
/// component of the body force.
#[derive(Debug, Clone, Copy)]
struct Link {
    /// The placement from the parent's turned frame: rotation by rows, and translation.
    rot: M3,
    pos: [f64; 3],
    prismatic: bool,
    mass: f64,
    /// Centre of mass, and the mass times it.
    com: [f64; 3],
    mc: [f64; 3],
    /// Inertia about the centre of mass, by rows.
    inertia: M3,
    armature: f64,
}

impl Link {
    /// The rotation and translation from this body's turned frame to its parent's at the
    /// joint position `q`, whose sine and cosine are `sc` (unused for a prismatic joint).
    #[inline(always)]
    fn place(&self, q: f64, (s, co): (f64, f64)) -> (M3, [f64; 3]) {
        let p = &self.rot;
        if self.prismatic {
            let t = [
                self.pos[0] + p[0][2] * q,
                self.pos[1] + p[1][2] * q,
                self.pos[2] + p[2][2] * q,
            ];
            (*p, t)
        } else {
            // P Rz(q)
            let mut r = *p;
            for k in 0..3 {
                r[k][0] = co * p[k][0] + s * p[k][1];
                r[k][1] = co * p[k][1] - s * p[k][0];
            }
            (r, self.pos)
        }
    }
}

/// Work buffers for the model evaluations (allocated once per solve) and the model's constants
/// for the torque sweep.
pub(crate) struct Work {
    links: Vec<Link>,
    /// The tool point in the last body's turned frame.
    tcp: [f64; 3],
    /// Gravity in the base frame.
    g_root: [f64; 3],
    /// Per joint: the rotation and translation to the parent at the current point.
    rot: Vec<(M3, [f64; 3])>,
    /// Per joint: the body moment and force of the `a` and `b` passes.
    force: Vec<[Lanes; 2]>,
    /// Per joint: gravity in the body frame.
    grav: Vec<[f64; 3]>,
    /// Per joint: the sine and cosine of its angle.
    sc: Vec<(f64, f64)>,
}

/// A rotation that takes z to the unit vector `e` (the identity for `e = z`).
fn turn_to(e: &Vector3<f64>) -> Matrix3<f64> {
    let z = e.normalize();
    if z == Vector3::z() {
        return Matrix3::identity();
    }
    if z == -Vector3::z() {
        return Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0));
    }
    // x: perpendicular to z, from the coordinate axis least aligned with it.
    let pick = if z.x.abs() <= z.y.abs() && z.x.abs() <= z.z.abs() {
        Vector3::x()
    } else if z.y.abs() <= z.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let x = pick.cross(&z).normalize();
    let y = z.cross(&x);
    Matrix3::from_columns(&[x, y, z])
}

fn rows(m: &Matrix3<f64>) -> M3 {
    [
        [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
        [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
        [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
    ]
}

impl Work {
    pub(crate) fn new(model: &Model) -> Self {
        let n = model.dof();
        let mut links = Vec::with_capacity(n);
        let mut parent = Matrix3::identity();
        for j in model.joints() {
            let turn = turn_to(&j.axis);
            let p = j.placement.rotation.matrix();
            let rot = parent.transpose() * p * turn;
            let pos = parent.transpose() * j.placement.translation.vector;
            let ine = &j.inertial;
            let com = turn.transpose() * ine.com;
            let inertia = turn.transpose() * ine.inertia * turn;
            links.push(Link {
                rot: rows(&rot),
                pos: pos.into(),
                prismatic: j.kind == JointKind::Prismatic,
                mass: ine.mass,
                com: com.into(),
                mc: (com * ine.mass).into(),
                inertia: rows(&inertia),
                armature: j.armature,
            });
            parent = turn;
        }
        let g_root = model.base().rotation.inverse() * model.gravity();
        let tcp = parent.transpose() * (model.flange() * model.tool()).translation.vector;
        Self {
            links,
            tcp: tcp.into(),
            g_root: g_root.into(),
            rot: vec![([[0.0; 3]; 3], [0.0; 3]); n],
            force: vec![[[[0.0; 2]; 3]; 2]; n],
            grav: vec![[0.0; 3]; n],
            sc: vec![(0.0, 0.0); n],
        }
    }
}

/// `R^T v` for every pass.
#[inline(always)]
fn rt_lanes(r: &M3, v: &Lanes) -> Lanes {
    let mut o = [[0.0; 2]; 3];
    for (c, oc) in o.iter_mut().enumerate() {
        for l in 0..2 {
            oc[l] = r[0][c] * v[0][l] + r[1][c] * v[1][l] + r[2][c] * v[2][l];
        }
    }
    o
}

/// `R v` for every pass.
#[inline(always)]
fn r_lanes(r: &M3, v: &Lanes) -> Lanes {
    let mut o = [[0.0; 2]; 3];
    for (c, oc) in o.iter_mut().enumerate() {
        for l in 0..2 {
            oc[l] = r[c][0] * v[0][l] + r[c][1] * v[1][l] + r[c][2] * v[2][l];
        }
    }
    o
}

/// `p × v` for every pass (`p` the same in all).
#[inline(always)]
fn cross_lanes(p: &[f64; 3], v: &Lanes) -> Lanes {
    let mut o = [[0.0; 2]; 3];
    for l in 0..2 {
        o[0][l] = p[1] * v[2][l] - p[2] * v[1][l];
        o[1][l] = p[2] * v[0][l] - p[0] * v[2][l];
        o[2][l] = p[0] * v[1][l] - p[1] * v[0][l];
    }
    o
}

#[inline(always)]
fn add_lanes(a: &mut Lanes, b: &Lanes) {
    for c in 0..3 {
        for l in 0..2 {
            a[c][l] += b[c][l];
        }
    }
}

#[inline(always)]
fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
fn add(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline(always)]
fn rt_mul(r: &M3, v: &[f64; 3]) -> [f64; 3] {
    [
        r[0][0] * v[0] + r[1][0] * v[1] + r[2][0] * v[2],
        r[0][1] * v[0] + r[1][1] * v[1] + r[2][1] * v[2],
        r[0][2] * v[0] + r[1][2] * v[1] + r[2][2] * v[2],
    ]
}

#[inline(always)]
fn mul(r: &M3, v: &[f64; 3]) -> [f64; 3] {
    [
        r[0][0] * v[0] + r[0][1] * v[1] + r[0][2] * v[2],
        r[1][0] * v[0] + r[1][1] * v[1] + r[1][2] * v[2],
        r[2][0] * v[0] + r[2][1] * v[1] + r[2][2] * v[2],
    ]
}

/// The torque decomposition at one point (`a`, `b`, `c` into the slices, from `q`, `q'`,
/// `q''`) in one sweep that shares the joint transforms, which cost most of an RNEA. `a` and
/// `b` are two Newton–Euler passes side by side (`q̈ = q'`; `q̇ = q'` with `q̈ = q''`, both
/// without gravity): their accelerations and forces obey the same recursion, and only the
/// second has velocities (in the classical form, with the accelerations of the body origins,
/// which needs the angular velocity alone). The gravity torques `c` come from each subtree's mass and first
/// moment of mass about the joint, summed from the tool inwards. The same mechanics as
/// soave-robot's RNEA (rigid bodies and armature), in the turned frames of [`Link`], so the
/// same numbers up to rounding (a unit test compares them).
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
    let n = model.dof();
    debug_assert_eq!(w.links.len(), n);
    // One length check each here rather than one per use.
    let (q, d1, d2) = (&q[..n], &d1[..n], &d2[..n]);
    let (a, b, c) = (&mut a[..n], &mut b[..n], &mut c[..n]);
    let links = &w.links[..n];
    let rots = &mut w.rot[..n];
    let forces = &mut w.force[..n];
    let gravs = &mut w.grav[..n];
    let scs = &mut w.sc[..n];
    // The parent's gravity, its angular acceleration and the acceleration of its origin per
    // pass, its angular velocity in the `b` pass.
    let mut g = w.g_root;
    let mut dw: Lanes = [[0.0; 2]; 3];
    let mut dv: Lanes = [[0.0; 2]; 3];
    let mut om = [0.0; 3];
    // The sines and cosines first: a call saves no vector register, so inside the sweep it
    // would spill the sweep's state.
    for (sc, &qi) in scs.iter_mut().zip(q) {
        *sc = qi.sin_cos();
    }
    for i in 0..n {
        let l = &links[i];
        let (r, t) = l.place(q[i], scs[i]);
        rots[i] = (r, t);
        g = rt_mul(&r, &g);
        gravs[i] = g;
        let (qd, qdd) = (d1[i], d2[i]);
        // The origin's acceleration: dv + dω × t, and ω × (ω × t) in the `b` pass.
        let mut x = cross_lanes(&t, &dw);
        let wwt = cross(&om, &cross(&om, &t));
        for k in 0..3 {
            for ln in 0..2 {
                x[k][ln] = dv[k][ln] - x[k][ln];
            }
            x[k][1] += wwt[k];
        }
        let mut dv_n = rt_lanes(&r, &x);
        let mut dw_n = rt_lanes(&r, &dw);
        let mut om_n = rt_mul(&r, &om);
        if l.prismatic {
            dv_n[2][0] += qd;
            dv_n[2][1] += qdd;
            // 2 ω × (q̇ z)
            dv_n[0][1] += 2.0 * om_n[1] * qd;
            dv_n[1][1] -= 2.0 * om_n[0] * qd;
        } else {
            dw_n[2][0] += qd;
            dw_n[2][1] += qdd;
            // ω × (q̇ z)
            dw_n[0][1] += om_n[1] * qd;
            dw_n[1][1] -= om_n[0] * qd;
            om_n[2] += qd;
        }
        // Body forces: f = m dv + dω × mc, n = I dω + c × f, plus in the `b` pass
        // ω × (ω × mc) and ω × I ω.
        let mut f = cross_lanes(&l.mc, &dw_n);
        let wwc = cross(&om_n, &cross(&om_n, &l.mc));
        for k in 0..3 {
            for ln in 0..2 {
                f[k][ln] = l.mass * dv_n[k][ln] - f[k][ln];
            }
            f[k][1] += wwc[k];
        }
        let mut m = r_lanes(&l.inertia, &dw_n);
        add_lanes(&mut m, &cross_lanes(&l.com, &f));
        let wiw = cross(&om_n, &mul(&l.inertia, &om_n));
        for k in 0..3 {
            m[k][1] += wiw[k];
        }
        forces[i] = [m, f];
        om = om_n;
        dw = dw_n;
        dv = dv_n;
    }
    // Backward: the torques, and each body's force moved to its parent. Gravity: the mass
    // and first moment of mass of the bodies from `i` outwards, in body frame `i`.
    let mut fm: Lanes = [[0.0; 2]; 3];
    let mut fl: Lanes = [[0.0; 2]; 3];
    let mut mass = 0.0;
    let mut mom = [0.0; 3];
    for i in (0..n).rev() {
        let l = &links[i];
        let [mut m, mut f] = forces[i];
        add_lanes(&mut m, &fm);
        add_lanes(&mut f, &fl);
        mass += l.mass;
        mom = add(&mom, &l.mc);
        let g = &gravs[i];
        let (tau, tau_g) = if l.prismatic {
            (f[2], -mass * g[2])
        } else {
            // z of mom × (-g)
            (m[2], mom[1] * g[0] - mom[0] * g[1])
        };
        c[i] = tau_g;
        a[i] = tau[0] + l.armature * d1[i];
        b[i] = tau[1] + l.armature * d2[i];
        let (r, t) = &rots[i];
        fl = r_lanes(r, &f);
        fm = r_lanes(r, &m);
        add_lanes(&mut fm, &cross_lanes(t, &fl));
        let mr = mul(r, &mom);
        mom = [
            mr[0] + mass * t[0],
            mr[1] + mass * t[1],
            mr[2] + mass * t[2],
        ];
    }
}

/// `|J_v(q) q'|`: the tool-point speed per unit of path velocity, by the velocity recursion
/// of the sweep (the tool point moves with the last body's origin plus its angular velocity
/// crossed with the offset; the length is the same in every frame).
pub(crate) fn tcp_gain(model: &Model, w: &mut Work, q: &[f64], d1: &[f64]) -> f64 {
    let n = model.dof();
    let (q, d1) = (&q[..n], &d1[..n]);
    for (sc, &qi) in w.sc.iter_mut().zip(q) {
        *sc = qi.sin_cos();
    }
    let mut om = [0.0; 3];
    let mut v = [0.0; 3];
    for (((l, &qi), &qd), &sc) in w.links.iter().zip(q).zip(d1).zip(&w.sc) {
        let (r, t) = l.place(qi, sc);
        let om_n = rt_mul(&r, &om);
        v = rt_mul(&r, &add(&v, &cross(&om, &t)));
        om = om_n;
        if l.prismatic {
            v[2] += qd;
        } else {
            om[2] += qd;
        }
    }
    let u = add(&v, &cross(&om, &w.tcp));
    (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use soave_robot::rnea_with;

    /// The torque decomposition by three calls of soave-robot's RNEA (the reference).
    #[allow(clippy::too_many_arguments)]
    fn decompose(
        model: &Model,
        data: &mut soave_robot::Data,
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
        if let Ok(t) = rnea_with(model, data, q, &z, &z, rigid) {
            cz.copy_from_slice(t);
        }
        c.copy_from_slice(&cz);
        if let Ok(t) = rnea_with(model, data, q, &z, d1, rigid) {
            for j in 0..a.len() {
                a[j] = t[j] - cz[j];
            }
        }
        if let Ok(t) = rnea_with(model, data, q, d1, d2, rigid) {
            for j in 0..b.len() {
                b[j] = t[j] - cz[j];
            }
        }
    }

    /// A 6-joint URDF arm with masses, tilted and negative axes, rotated origins and a
    /// prismatic joint: the turned body frames of the sweep differ from the model's here.
    const TILTED_URDF: &str = r#"<?xml version="1.0"?>
<robot name="tilted">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.01 0 0.05" rpy="0.1 0 0"/><mass value="4"/><inertia ixx="0.02" iyy="0.03" izz="0.01" ixy="0.001" ixz="0" iyz="0.002"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0 0.02 0.2"/><mass value="5"/><inertia ixx="0.08" iyy="0.07" izz="0.01" ixy="0" ixz="0.003" iyz="0"/></inertial></link>
  <link name="l3"><inertial><origin xyz="0.15 0 0.02"/><mass value="3"/><inertia ixx="0.01" iyy="0.03" izz="0.03" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l4"><inertial><origin xyz="0.03 0.01 0"/><mass value="1.2"/><inertia ixx="0.002" iyy="0.003" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l5"><inertial><origin xyz="0.02 0 0.01"/><mass value="0.8"/><inertia ixx="0.001" iyy="0.001" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l6"><inertial><origin xyz="0.03 0 0"/><mass value="0.4"/><inertia ixx="0.0005" iyy="0.0006" izz="0.0005" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3" rpy="0 0 0.2"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="50" velocity="2"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.05 0.1 0.1" rpy="0.3 0 0"/><axis xyz="0 1 0.2"/><limit lower="-3" upper="3" effort="50" velocity="2"/></joint>
  <joint name="j3" type="prismatic"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.4 0 0" rpy="0 0.4 0"/><axis xyz="1 0 0"/><limit lower="-0.2" upper="0.3" effort="50" velocity="0.5"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0.1 0 0.05" rpy="0 0 -0.5"/><axis xyz="1 0.3 0"/><limit lower="-3" upper="3" effort="50" velocity="2"/></joint>
  <joint name="j5" type="prismatic"><parent link="l4"/><child link="l5"/>
    <origin xyz="0.2 0 0" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-0.2" upper="0.2" effort="50" velocity="0.5"/></joint>
  <joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/>
    <origin xyz="0 0.08 0.02" rpy="-0.2 0 0"/><axis xyz="0 -1 0"/><limit lower="-3" upper="3" effort="50" velocity="2"/></joint>
  <joint name="t" type="fixed"><parent link="l6"/><child link="tool"/><origin xyz="0.05 0.02 0.12"/></joint>
</robot>"#;

    /// The arms of the comparison: the built-in ones (one on a tilted base, with armature), the
    /// 6R URDF arm of the time-optimal tests and [`TILTED_URDF`] with armature.
    fn test_arms() -> Vec<Model> {
        let mut arms: Vec<Model> = ["puma560", "ur5e"]
            .iter()
            .map(|n| soave_robot::builtin(n).unwrap())
            .collect();
        let mut tilted_base = arms[1].clone();
        tilted_base
            .set_base(soave_robot::pose_from_xyz_rpy([0.1, -0.2, 0.3], [0.2, -0.1, 0.4]).unwrap());
        for (i, j) in tilted_base.joints_mut().iter_mut().enumerate() {
            j.armature = 0.01 * (i + 1) as f64;
        }
        arms.push(tilted_base);
        let arm6m = include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../tests/python/data/arm6m.urdf"
        ));
        arms.push(Model::from_urdf_str(&arm6m.replace("EFFORT1", "150"), None).unwrap());
        let mut tilted = Model::from_urdf_str(TILTED_URDF, None).unwrap();
        for (i, j) in tilted.joints_mut().iter_mut().enumerate() {
            j.armature = 0.02 * (i + 1) as f64;
        }
        arms.push(tilted);
        arms
    }

    /// The fused sweep against three calls of soave-robot's RNEA, on the arms of
    /// [`test_arms`].
    #[test]
    fn the_fused_decomposition_matches_three_rnea_calls() {
        let mut rnd = crate::test_rnd(3);
        for m in test_arms() {
            let name = m.name().to_string();
            let n = m.dof();
            let mut w = Work::new(&m);
            let mut data = m.data();
            for _ in 0..200 {
                let q: Vec<f64> = (0..n).map(|_| 3.0 * rnd()).collect();
                let d1: Vec<f64> = (0..n).map(|_| 2.0 * rnd()).collect();
                let d2: Vec<f64> = (0..n).map(|_| 5.0 * rnd()).collect();
                let mut r = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
                let mut f = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
                {
                    let [a, b, c] = &mut r;
                    decompose(&m, &mut data, &q, &d1, &d2, a, b, c);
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

    /// The tool-point gain against the Jacobian's `|J_v q'|`, on the arms of [`test_arms`]
    /// as they are and with a tool (an offset and a turn).
    #[test]
    fn the_tool_point_gain_matches_the_jacobian() {
        let mut rnd = crate::test_rnd(5);
        let mut arms = test_arms();
        for mut m in test_arms() {
            m.set_tool(
                soave_robot::pose_from_xyz_rpy([0.03, -0.02, 0.17], [0.3, 0.1, -0.2]).unwrap(),
            );
            arms.push(m);
        }
        for m in arms {
            let n = m.dof();
            let mut w = Work::new(&m);
            let mut data = m.data();
            let mut jac = soave_robot::nalgebra::Matrix6xX::zeros(n);
            for _ in 0..200 {
                let q: Vec<f64> = (0..n).map(|_| 3.0 * rnd()).collect();
                let d1: Vec<f64> = (0..n).map(|_| 2.0 * rnd()).collect();
                soave_robot::jacobian_into(&m, &mut data, &q, &mut jac).unwrap();
                let v =
                    jac.fixed_rows::<3>(0) * soave_robot::nalgebra::DVector::from_column_slice(&d1);
                let want = v.norm();
                let got = tcp_gain(&m, &mut w, &q, &d1);
                assert!(
                    (got - want).abs() <= 1e-12 * (1.0 + want),
                    "{}: {got} against {want}",
                    m.name()
                );
            }
        }
    }
}
