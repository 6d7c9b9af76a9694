//! Interval arithmetic and the inverse dynamics evaluated on it: enclosures of every torque an
//! arm needs over a box of joint positions, velocities and accelerations.
//!
//! [`Iv`] is a closed interval with the operations the Newton–Euler recursion uses (sums,
//! products, sin and cos, scaling by a constant). [`IntervalRnea`] runs the recursion of
//! [`crate::rnea`] on intervals: each rotation element holds `cos q` and `sin q` once (the
//! joint's rotation is written `P a aᵀ + cos q P (I − a aᵀ) + sin q P [a]×`), so the rotations
//! are exact, and the enclosure of the torques holds every `rnea(q, qd, qdd)` with `q`, `qd`,
//! `qdd` in the boxes. The operations are generic over [`Scalar`] (implemented for `f64` and
//! [`Iv`]), so the same vector algebra serves other number types.
//!
//! Rounding: floating point rounds to nearest, not outwards. Every sum and product of the
//! recursion is off by at most a few ulps relative to the magnitudes involved, so the torque
//! enclosures are widened by [`PAD`] (relative to their magnitude, plus `1e-12` absolute),
//! which covers it with a wide margin for arms of up to a few dozen joints.

use crate::model::{JointKind, Model};
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::ops::{Add, Mul, Neg, Sub};

/// Relative widening of every torque enclosure for the rounding of floating point.
pub const PAD: f64 = 1e-9;

/// The numbers the recursion runs on: a ring with constants, scaling by a constant, and sine
/// and cosine.
pub trait Scalar:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    /// Zero.
    const ZERO: Self;
    /// The constant `x`.
    fn cst(x: f64) -> Self;
    /// `self × c` for a constant `c`.
    #[must_use]
    fn scale(self, c: f64) -> Self;
    /// `(sin self, cos self)`.
    fn sin_cos(self) -> (Self, Self);
}

impl Scalar for f64 {
    const ZERO: Self = 0.0;
    fn cst(x: f64) -> Self {
        x
    }
    fn scale(self, c: f64) -> Self {
        self * c
    }
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
}

/// A closed interval `[lo, hi]` (`lo ≤ hi`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Iv {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

impl Iv {
    /// `[0, 0]`.
    pub const ZERO: Iv = Iv { lo: 0.0, hi: 0.0 };

    /// `[x, x]`.
    #[must_use]
    pub fn point(x: f64) -> Self {
        Iv { lo: x, hi: x }
    }

    /// The smallest interval holding `a` and `b`.
    #[must_use]
    pub fn hull(a: f64, b: f64) -> Self {
        Iv {
            lo: a.min(b),
            hi: a.max(b),
        }
    }

    /// Widens the interval to hold `x`.
    pub fn include(&mut self, x: f64) {
        self.lo = self.lo.min(x);
        self.hi = self.hi.max(x);
    }

    /// Largest |x| over the interval.
    #[must_use]
    pub fn mag(self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }

    /// `hi - lo`.
    #[must_use]
    pub fn width(self) -> f64 {
        self.hi - self.lo
    }

    /// Whether `x` lies in the interval.
    #[must_use]
    pub fn contains(self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// The interval widened by `d ≥ 0` on both sides.
    #[must_use]
    pub fn widen(self, d: f64) -> Iv {
        Iv {
            lo: self.lo - d,
            hi: self.hi + d,
        }
    }

    /// `{x c}` for a constant `c`.
    #[must_use]
    pub fn scale(self, c: f64) -> Iv {
        if c >= 0.0 {
            Iv {
                lo: self.lo * c,
                hi: self.hi * c,
            }
        } else {
            Iv {
                lo: self.hi * c,
                hi: self.lo * c,
            }
        }
    }

    /// `{x²}`: tighter than `self * self` where the interval holds 0.
    #[must_use]
    pub fn sqr(self) -> Iv {
        let (a, b) = (self.lo * self.lo, self.hi * self.hi);
        if self.lo <= 0.0 && self.hi >= 0.0 {
            Iv {
                lo: 0.0,
                hi: a.max(b),
            }
        } else {
            Iv::hull(a, b)
        }
    }

    /// Whether some `x0 + 2 pi k` lies in the interval.
    fn holds_angle(self, x0: f64) -> bool {
        ((self.lo - x0) / TAU).ceil() <= ((self.hi - x0) / TAU).floor()
    }

    /// `{sin x}`.
    #[must_use]
    pub fn sin(self) -> Iv {
        if self.hi - self.lo >= TAU {
            return Iv { lo: -1.0, hi: 1.0 };
        }
        let mut r = Iv::hull(self.lo.sin(), self.hi.sin());
        if self.holds_angle(FRAC_PI_2) {
            r.hi = 1.0;
        }
        if self.holds_angle(-FRAC_PI_2) {
            r.lo = -1.0;
        }
        r
    }

    /// `{cos x}`.
    #[must_use]
    pub fn cos(self) -> Iv {
        if self.hi - self.lo >= TAU {
            return Iv { lo: -1.0, hi: 1.0 };
        }
        let mut r = Iv::hull(self.lo.cos(), self.hi.cos());
        if self.holds_angle(0.0) {
            r.hi = 1.0;
        }
        if self.holds_angle(PI) {
            r.lo = -1.0;
        }
        r
    }
}

impl Add for Iv {
    type Output = Iv;
    fn add(self, o: Iv) -> Iv {
        Iv {
            lo: self.lo + o.lo,
            hi: self.hi + o.hi,
        }
    }
}

impl Sub for Iv {
    type Output = Iv;
    fn sub(self, o: Iv) -> Iv {
        Iv {
            lo: self.lo - o.hi,
            hi: self.hi - o.lo,
        }
    }
}

impl Neg for Iv {
    type Output = Iv;
    fn neg(self) -> Iv {
        Iv {
            lo: -self.hi,
            hi: -self.lo,
        }
    }
}

impl Mul for Iv {
    type Output = Iv;
    fn mul(self, o: Iv) -> Iv {
        let (a, b, c, d) = (
            self.lo * o.lo,
            self.lo * o.hi,
            self.hi * o.lo,
            self.hi * o.hi,
        );
        // finite operands: plain comparisons (f64::min and max also order NaNs)
        let (l1, h1) = if a < b { (a, b) } else { (b, a) };
        let (l2, h2) = if c < d { (c, d) } else { (d, c) };
        Iv {
            lo: if l1 < l2 { l1 } else { l2 },
            hi: if h1 > h2 { h1 } else { h2 },
        }
    }
}

impl Scalar for Iv {
    const ZERO: Self = Iv::ZERO;
    fn cst(x: f64) -> Self {
        Iv::point(x)
    }
    fn scale(self, c: f64) -> Self {
        Iv::scale(self, c)
    }
    fn sin_cos(self) -> (Self, Self) {
        (self.sin(), self.cos())
    }
}

/// A 3-vector of scalars.
pub type Vec3<S> = [S; 3];
/// A 3×3 matrix of scalars, row-major.
pub type Mat3<S> = [[S; 3]; 3];

/// The zero vector.
#[must_use]
pub fn vzero<S: Scalar>() -> Vec3<S> {
    [S::ZERO; 3]
}

/// `a + b`.
#[must_use]
pub fn vadd<S: Scalar>(a: &Vec3<S>, b: &Vec3<S>) -> Vec3<S> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `a × b`.
#[must_use]
pub fn cross<S: Scalar>(a: &Vec3<S>, b: &Vec3<S>) -> Vec3<S> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `c × v` for a constant `c`.
#[must_use]
pub fn ccross<S: Scalar>(c: &Vector3<f64>, v: &Vec3<S>) -> Vec3<S> {
    [
        v[2].scale(c.y) - v[1].scale(c.z),
        v[0].scale(c.z) - v[2].scale(c.x),
        v[1].scale(c.x) - v[0].scale(c.y),
    ]
}

/// `m v` for a constant `m`.
#[must_use]
pub fn cmul<S: Scalar>(m: &Matrix3<f64>, v: &Vec3<S>) -> Vec3<S> {
    let row = |i: usize| v[0].scale(m[(i, 0)]) + v[1].scale(m[(i, 1)]) + v[2].scale(m[(i, 2)]);
    [row(0), row(1), row(2)]
}

/// `m v`.
#[must_use]
pub fn mmul<S: Scalar>(m: &Mat3<S>, v: &Vec3<S>) -> Vec3<S> {
    let row = |i: usize| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
    [row(0), row(1), row(2)]
}

/// `mᵀ v`.
#[must_use]
pub fn mtmul<S: Scalar>(m: &Mat3<S>, v: &Vec3<S>) -> Vec3<S> {
    let col = |j: usize| m[0][j] * v[0] + m[1][j] * v[1] + m[2][j] * v[2];
    [col(0), col(1), col(2)]
}

/// `axis x` for a constant `axis`.
#[must_use]
pub fn along<S: Scalar>(axis: &Vector3<f64>, x: S) -> Vec3<S> {
    [x.scale(axis.x), x.scale(axis.y), x.scale(axis.z)]
}

/// `axis · v` for a constant `axis`.
#[must_use]
pub fn cdot<S: Scalar>(axis: &Vector3<f64>, v: &Vec3<S>) -> S {
    v[0].scale(axis.x) + v[1].scale(axis.y) + v[2].scale(axis.z)
}

/// The constant vector `c`.
#[must_use]
pub fn cvec<S: Scalar>(c: &Vector3<f64>) -> Vec3<S> {
    [S::cst(c.x), S::cst(c.y), S::cst(c.z)]
}

/// Constants of one joint's local rotation `P Rot(a, q) = P a aᵀ + cos q P (I − a aᵀ) + sin q
/// P [a]×`: each element holds cos q and sin q once, so its interval is exact.
#[derive(Debug, Clone)]
pub struct JointRotation {
    fixed: Matrix3<f64>,
    cos: Matrix3<f64>,
    sin: Matrix3<f64>,
}

impl JointRotation {
    /// The constants of every joint of `model` (a prismatic joint uses its placement alone).
    #[must_use]
    pub fn of(model: &Model) -> Vec<Self> {
        model
            .joints()
            .iter()
            .map(|j| {
                let p = *j.placement.rotation.matrix();
                let a = j.axis;
                let aa = a * a.transpose();
                let k = Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0);
                JointRotation {
                    fixed: p * aa,
                    cos: p * (Matrix3::identity() - aa),
                    sin: p * k,
                }
            })
            .collect()
    }

    /// The rotation at `(sin q, cos q)`.
    #[must_use]
    pub fn at<S: Scalar>(&self, s: S, co: S) -> Mat3<S> {
        let mut r = [[S::ZERO; 3]; 3];
        for (a, row) in r.iter_mut().enumerate() {
            for (b, e) in row.iter_mut().enumerate() {
                *e = S::cst(self.fixed[(a, b)])
                    + co.scale(self.cos[(a, b)])
                    + s.scale(self.sin[(a, b)]);
            }
        }
        r
    }
}

/// The local transform of joint `i` at `q` (a scalar of any kind): rotation and translation
/// of its frame in its parent's.
pub fn joint_local<S: Scalar>(
    model: &Model,
    rot: &[JointRotation],
    i: usize,
    q: S,
) -> (Mat3<S>, Vec3<S>) {
    let j = &model.joints()[i];
    let pt = j.placement.translation.vector;
    match j.kind {
        JointKind::Revolute => {
            let (s, co) = q.sin_cos();
            (rot[i].at(s, co), cvec(&pt))
        }
        JointKind::Prismatic => {
            let m = j.placement.rotation.matrix();
            let mut r = [[S::ZERO; 3]; 3];
            for (a, row) in r.iter_mut().enumerate() {
                for (b, e) in row.iter_mut().enumerate() {
                    *e = S::cst(m[(a, b)]);
                }
            }
            let d = cmul(m, &along(&j.axis, q));
            (r, vadd(&cvec(&pt), &d))
        }
    }
}

/// Interval inverse dynamics of one arm, with its buffers.
#[derive(Debug, Clone)]
pub struct IntervalRnea {
    consts: Vec<JointRotation>,
    rot: Vec<Mat3<Iv>>,
    trans: Vec<Vec3<Iv>>,
    force: Vec<(Vec3<Iv>, Vec3<Iv>)>,
    /// The torque enclosures of the last [`IntervalRnea::eval`], per joint.
    pub tau: Vec<Iv>,
}

impl IntervalRnea {
    /// Buffers for `model`.
    #[must_use]
    pub fn new(model: &Model) -> Self {
        let n = model.dof();
        Self {
            consts: JointRotation::of(model),
            rot: vec![[[Iv::ZERO; 3]; 3]; n],
            trans: vec![vzero(); n],
            force: vec![(vzero(), vzero()); n],
            tau: vec![Iv::ZERO; n],
        }
    }

    /// Encloses `tau(q, qd, qdd)` (gravity, friction, armature: what [`crate::rnea`]
    /// computes) over the boxes `q`, `qd`, `qdd` into `self.tau`, widened by [`PAD`]. The
    /// slices are `model.dof()` long.
    pub fn eval(&mut self, model: &Model, q: &[Iv], qd: &[Iv], qdd: &[Iv]) {
        let g = model.base().rotation.inverse() * model.gravity();
        let mut w_p = vzero();
        let mut v_p = vzero();
        let mut dw_p = vzero();
        let mut dv_p = cvec(&-g);
        for (i, j) in model.joints().iter().enumerate() {
            let (r, p) = joint_local(model, &self.consts, i, q[i]);
            // w = R^T w_p, v = R^T (v_p + w_p x p), and the same for the accelerations.
            let mut w = mtmul(&r, &w_p);
            let mut v = mtmul(&r, &vadd(&v_p, &cross(&w_p, &p)));
            let mut dw = mtmul(&r, &dw_p);
            let mut dv = mtmul(&r, &vadd(&dv_p, &cross(&dw_p, &p)));
            let s_qd = along(&j.axis, qd[i]);
            match j.kind {
                JointKind::Revolute => {
                    // (w + s) x s = w x s: the joint's own rate enters once
                    dw = vadd(&vadd(&dw, &along(&j.axis, qdd[i])), &cross(&w, &s_qd));
                    dv = vadd(&dv, &cross(&v, &s_qd));
                    w = vadd(&w, &s_qd);
                }
                JointKind::Prismatic => {
                    v = vadd(&v, &s_qd);
                    dv = vadd(&vadd(&dv, &along(&j.axis, qdd[i])), &cross(&w, &s_qd));
                }
            }
            let b = &j.inertial;
            let c = b.com;
            let lin = vadd(&v, &cross(&w, &cvec(&c))).map(|x| x.scale(b.mass));
            let ang = vadd(&cmul(&b.inertia, &w), &ccross(&c, &lin));
            let lin_a = vadd(&dv, &cross(&dw, &cvec(&c))).map(|x| x.scale(b.mass));
            let ang_a = vadd(&cmul(&b.inertia, &dw), &ccross(&c, &lin_a));
            self.force[i] = (
                vadd(&vadd(&ang_a, &cross(&w, &ang)), &cross(&v, &lin)),
                vadd(&lin_a, &cross(&w, &lin)),
            );
            self.rot[i] = r;
            self.trans[i] = p;
            w_p = w;
            v_p = v;
            dw_p = dw;
            dv_p = dv;
        }
        for i in (0..model.dof()).rev() {
            let j = &model.joints()[i];
            let (fn_, fl) = self.force[i];
            let mut tau = match j.kind {
                JointKind::Revolute => cdot(&j.axis, &fn_),
                JointKind::Prismatic => cdot(&j.axis, &fl),
            };
            tau = tau + qdd[i].scale(j.armature) + qd[i].scale(j.friction.viscous);
            let mut coulomb = Iv::point(j.friction.coulomb(qd[i].lo));
            coulomb.include(j.friction.coulomb(qd[i].hi));
            if qd[i].lo < 0.0 && qd[i].hi > 0.0 {
                coulomb.include(0.0);
            }
            tau = tau + coulomb;
            let pad = PAD * tau.mag() + 1e-12;
            self.tau[i] = Iv {
                lo: tau.lo - pad,
                hi: tau.hi + pad,
            };
            if i > 0 {
                let r = &self.rot[i];
                let fl_p = mmul(r, &fl);
                let fn_p = vadd(&mmul(r, &fn_), &cross(&self.trans[i], &fl_p));
                let parent = &mut self.force[i - 1];
                parent.0 = vadd(&parent.0, &fn_p);
                parent.1 = vadd(&parent.1, &fl_p);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn sin_and_cos_of_intervals_enclose_the_functions() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..2000 {
            let lo = rng.random_range(-8.0..8.0);
            let hi = lo + rng.random_range(0.0..4.0);
            let x = Iv { lo, hi };
            let (s, c) = (x.sin(), x.cos());
            let (mut ts, mut tc) = (Iv::point(lo.sin()), Iv::point(lo.cos()));
            for k in 0..=400 {
                let t = lo + (hi - lo) * f64::from(k) / 400.0;
                let t = t.min(hi);
                assert!(
                    s.lo <= t.sin() && t.sin() <= s.hi,
                    "{x:?} {s:?} {t} {}",
                    t.sin()
                );
                assert!(
                    c.lo <= t.cos() && t.cos() <= c.hi,
                    "{x:?} {c:?} {t} {}",
                    t.cos()
                );
                ts.include(t.sin());
                tc.include(t.cos());
            }
            // tight: the dense samples come within their spacing of both ends
            assert!(
                ts.lo - s.lo < 1e-3 && s.hi - ts.hi < 1e-3,
                "{x:?} {s:?} {ts:?}"
            );
            assert!(
                tc.lo - c.lo < 1e-3 && c.hi - tc.hi < 1e-3,
                "{x:?} {c:?} {tc:?}"
            );
        }
    }

    #[test]
    fn interval_rnea_encloses_point_rnea_and_is_exact_on_points() {
        for name in ["puma560", "ur5e"] {
            let robot = crate::builtin(name).unwrap();
            let n = robot.dof();
            let mut data = robot.data();
            let mut ir = IntervalRnea::new(&robot);
            let mut rng = ChaCha8Rng::seed_from_u64(11);
            for _ in 0..200 {
                let c: Vec<[f64; 3]> = (0..n)
                    .map(|_| {
                        [
                            rng.random_range(-2.5..2.5),
                            rng.random_range(-2.0..2.0),
                            rng.random_range(-5.0..5.0),
                        ]
                    })
                    .collect();
                let wid: f64 = rng.random_range(0.0..0.2);
                let boxes = |k: usize| -> Vec<Iv> {
                    c.iter()
                        .map(|x| Iv {
                            lo: x[k] - wid,
                            hi: x[k] + wid,
                        })
                        .collect()
                };
                let (bq, bqd, bqdd) = (boxes(0), boxes(1), boxes(2));
                ir.eval(&robot, &bq, &bqd, &bqdd);
                for _ in 0..50 {
                    let pick = |b: &[Iv], rng: &mut ChaCha8Rng| -> Vec<f64> {
                        b.iter().map(|x| rng.random_range(x.lo..=x.hi)).collect()
                    };
                    let (q, qd, qdd) = (
                        pick(&bq, &mut rng),
                        pick(&bqd, &mut rng),
                        pick(&bqdd, &mut rng),
                    );
                    let tau = crate::rnea(&robot, &mut data, &q, &qd, &qdd).unwrap();
                    for (j, t) in tau.iter().enumerate() {
                        assert!(
                            ir.tau[j].lo <= *t && *t <= ir.tau[j].hi,
                            "{name} joint {j}: {t} outside {:?}",
                            ir.tau[j]
                        );
                    }
                }
                // on a point box (qd away from 0) the enclosure is the point to rounding
                let p = |k: usize| -> Vec<Iv> { c.iter().map(|x| Iv::point(x[k])).collect() };
                let qd: Vec<Iv> = c
                    .iter()
                    .map(|x| Iv::point(if x[1] == 0.0 { 0.1 } else { x[1] }))
                    .collect();
                ir.eval(&robot, &p(0), &qd, &p(2));
                let qv: Vec<f64> = c.iter().map(|x| x[0]).collect();
                let qdv: Vec<f64> = qd.iter().map(|x| x.lo).collect();
                let qddv: Vec<f64> = c.iter().map(|x| x[2]).collect();
                let tau = crate::rnea(&robot, &mut data, &qv, &qdv, &qddv).unwrap();
                for (j, t) in tau.iter().enumerate() {
                    let w = ir.tau[j].hi - ir.tau[j].lo;
                    assert!(w < 1e-8 * (1.0 + t.abs()), "{name} joint {j}: width {w}");
                    assert!(ir.tau[j].lo <= *t && *t <= ir.tau[j].hi);
                }
            }
        }
    }
}
