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

/// `v × c` for a constant `c`.
#[must_use]
pub fn crossc<S: Scalar>(v: &Vec3<S>, c: &Vector3<f64>) -> Vec3<S> {
    [
        v[1].scale(c.z) - v[2].scale(c.y),
        v[2].scale(c.x) - v[0].scale(c.z),
        v[0].scale(c.y) - v[1].scale(c.x),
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

/// `w × (axis x)` for a constant `axis`, as `(w × axis) x`: three products by `x` instead of
/// six (two for an axis along `±z`, the common case of DH arms).
#[must_use]
pub fn cross_along<S: Scalar>(w: &Vec3<S>, axis: &Vector3<f64>, x: S) -> Vec3<S> {
    if axis.x == 0.0 && axis.y == 0.0 {
        [(w[1] * x).scale(axis.z), (w[0] * x).scale(-axis.z), S::ZERO]
    } else {
        crossc(w, axis).map(|c| c * x)
    }
}

/// `v + axis x` for a constant `axis` (only the third component for an axis along `±z`).
#[must_use]
pub fn add_along<S: Scalar>(v: &Vec3<S>, axis: &Vector3<f64>, x: S) -> Vec3<S> {
    if axis.x == 0.0 && axis.y == 0.0 {
        [v[0], v[1], v[2] + x.scale(axis.z)]
    } else {
        vadd(v, &along(axis, x))
    }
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

/// A second-order Taylor jet of intervals: enclosures of a function of one variable `s` and
/// of its first and second derivatives over a box of `s` (`v ∋ f(s)`, `d ∋ f'(s)`,
/// `dd ∋ f''(s)` for every `s` in the box). Sums and products follow the sum and product
/// rules, sin and cos the chain rule, each on the enclosures: the jet of any expression of
/// jets encloses the values and derivatives of that expression over the box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jet {
    v: Iv,
    d: Iv,
    dd: Iv,
}

impl Jet {
    /// A jet from the enclosures of a function and its two derivatives.
    #[must_use]
    pub fn new(v: Iv, d: Iv, dd: Iv) -> Self {
        Self { v, d, dd }
    }

    /// The enclosure of the value.
    #[must_use]
    pub fn v(&self) -> Iv {
        self.v
    }

    /// The enclosure of the first derivative.
    #[must_use]
    pub fn d(&self) -> Iv {
        self.d
    }

    /// The enclosure of the second derivative.
    #[must_use]
    pub fn dd(&self) -> Iv {
        self.dd
    }

    /// Every component widened by `PAD` relative to its magnitude (plus `tiny` absolute).
    #[must_use]
    pub fn padded(self, tiny: f64) -> Self {
        let p = |x: Iv| x.widen(PAD * x.mag() + tiny);
        Self {
            v: p(self.v),
            d: p(self.d),
            dd: p(self.dd),
        }
    }

    /// The jet of `self²` (tighter than `self * self`).
    #[must_use]
    pub fn sqr(self) -> Self {
        Self {
            v: self.v.sqr(),
            d: (self.v * self.d).scale(2.0),
            dd: (self.d.sqr() + self.v * self.dd).scale(2.0),
        }
    }
}

impl Add for Jet {
    type Output = Jet;
    #[inline(always)]
    fn add(self, o: Jet) -> Jet {
        Jet {
            v: self.v + o.v,
            d: self.d + o.d,
            dd: self.dd + o.dd,
        }
    }
}

impl Sub for Jet {
    type Output = Jet;
    #[inline(always)]
    fn sub(self, o: Jet) -> Jet {
        Jet {
            v: self.v - o.v,
            d: self.d - o.d,
            dd: self.dd - o.dd,
        }
    }
}

impl Neg for Jet {
    type Output = Jet;
    #[inline(always)]
    fn neg(self) -> Jet {
        Jet {
            v: -self.v,
            d: -self.d,
            dd: -self.dd,
        }
    }
}

impl Mul for Jet {
    type Output = Jet;
    #[inline(always)]
    fn mul(self, o: Jet) -> Jet {
        Jet {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
            dd: self.dd * o.v + (self.d * o.d).scale(2.0) + self.v * o.dd,
        }
    }
}

impl Scalar for Jet {
    const ZERO: Self = Jet {
        v: Iv::ZERO,
        d: Iv::ZERO,
        dd: Iv::ZERO,
    };
    #[inline(always)]
    fn cst(x: f64) -> Self {
        Jet {
            v: Iv::point(x),
            d: Iv::ZERO,
            dd: Iv::ZERO,
        }
    }
    #[inline(always)]
    fn scale(self, c: f64) -> Self {
        Jet {
            v: self.v.scale(c),
            d: self.d.scale(c),
            dd: self.dd.scale(c),
        }
    }
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = (self.v.sin(), self.v.cos());
        let d2 = self.d.sqr();
        (
            Jet {
                v: s,
                d: c * self.d,
                dd: c * self.dd - s * d2,
            },
            Jet {
                v: c,
                d: -(s * self.d),
                dd: -(c * d2) - s * self.dd,
            },
        )
    }
}

/// A revolute joint about `±z`: the sign, its placement's rotation `P` and `Pᵀ`.
type ZJoint = (f64, Matrix3<f64>, Matrix3<f64>);

/// A joint's rotation `P Rot(a, q)` in the form its products are cheapest in: about `±z`
/// (`P` constant, `Rot` by one sine and cosine: four products per rotated vector), or as a
/// matrix (any axis; nine).
#[derive(Debug, Clone)]
enum Rot<S: Scalar> {
    Z {
        p: Matrix3<f64>,
        pt: Matrix3<f64>,
        s: S,
        c: S,
    },
    M(Mat3<S>),
}

impl<S: Scalar> Rot<S> {
    /// `Rᵀ v`.
    #[inline(always)]
    fn tmul(&self, v: &Vec3<S>) -> Vec3<S> {
        match self {
            Rot::Z { pt, s, c, .. } => {
                let w = cmul(pt, v);
                [*c * w[0] + *s * w[1], *c * w[1] - *s * w[0], w[2]]
            }
            Rot::M(r) => mtmul(r, v),
        }
    }

    /// `R v`.
    #[inline(always)]
    fn mul(&self, v: &Vec3<S>) -> Vec3<S> {
        match self {
            Rot::Z { p, s, c, .. } => {
                let w = [*c * v[0] - *s * v[1], *s * v[0] + *c * v[1], v[2]];
                cmul(p, &w)
            }
            Rot::M(r) => mmul(r, v),
        }
    }
}

/// The torque decomposition along a path, on any [`Scalar`]: with `q(s)` and its derivatives
/// `q'`, `q''`, the torque at `(q, q' ṡ, q' s̈ + q'' ṡ²)` is `a s̈ + b ṡ² + c` (rigid bodies and
/// armature, no friction) with
///
/// ```text
/// c = RNEA(q, 0, 0)        a = RNEA(q, 0, q') − c        b = RNEA(q, q', q'') − c
/// ```
///
/// computed in one sweep (the three Newton–Euler passes share the joint rotations; the
/// gravity and `a` passes have no velocity terms). On [`Jet`]s of `q`, `q'`, `q''` over a box
/// of `s` it encloses `a`, `b`, `c` and their first two derivatives in `s` there. It also gives
/// the tool point's velocity per unit of `ṡ` (`J_v(q) q'`, in the last body's axes: its norm is
/// the tool speed per unit of path velocity).
#[derive(Debug, Clone)]
pub struct PathDynamics<S: Scalar> {
    consts: Vec<JointRotation>,
    /// Per joint: `Some((±1, P, Pᵀ))` for a revolute joint about `±z` (`P` its placement's
    /// rotation).
    zaxis: Vec<Option<ZJoint>>,
    rot: Vec<Rot<S>>,
    trans: Vec<Vec3<S>>,
    force: Vec<[(Vec3<S>, Vec3<S>); 3]>,
    tool: Vector3<f64>,
    /// `a` per joint (the last [`PathDynamics::eval`]).
    pub a: Vec<S>,
    /// `b` per joint.
    pub b: Vec<S>,
    /// `c` per joint (gravity).
    pub c: Vec<S>,
    /// The tool point's velocity per unit of `ṡ`, in the last body's axes.
    pub tool_velocity: Vec3<S>,
}

impl<S: Scalar> PathDynamics<S> {
    /// Buffers for `model`.
    #[must_use]
    pub fn new(model: &Model) -> Self {
        let n = model.dof();
        let zaxis = model
            .joints()
            .iter()
            .map(|j| {
                let z = j.axis;
                let p = *j.placement.rotation.matrix();
                (j.kind == JointKind::Revolute && z.x == 0.0 && z.y == 0.0 && z.z.abs() == 1.0)
                    .then_some((z.z, p, p.transpose()))
            })
            .collect();
        Self {
            consts: JointRotation::of(model),
            zaxis,
            rot: vec![Rot::M([[S::ZERO; 3]; 3]); n],
            trans: vec![vzero(); n],
            force: vec![[(vzero(), vzero()); 3]; n],
            tool: (model.flange() * model.tool()).translation.vector,
            a: vec![S::ZERO; n],
            b: vec![S::ZERO; n],
            c: vec![S::ZERO; n],
            tool_velocity: vzero(),
        }
    }

    /// The decomposition at `q`, `q'` (`d1`), `q''` (`d2`), each `model.dof()` long, into
    /// `self.a`, `self.b`, `self.c` and `self.tool_velocity` (not padded for rounding).
    pub fn eval(&mut self, model: &Model, q: &[S], d1: &[S], d2: &[S]) {
        let g = model.base().rotation.inverse() * model.gravity();
        let z = vzero::<S>();
        // Pass 0 (gravity): only the linear acceleration; pass 1 (a): the accelerations;
        // pass 2 (b): velocities and accelerations.
        let mut g_dv = cvec::<S>(&-g);
        let (mut a_dw, mut a_dv) = (z, z);
        let (mut w_p, mut v_p, mut dw_p, mut dv_p) = (z, z, z, z);
        for (i, j) in model.joints().iter().enumerate() {
            let (r, p) = match &self.zaxis[i] {
                Some((sign, m, mt)) => {
                    let (sn, c) = q[i].sin_cos();
                    (
                        Rot::Z {
                            p: *m,
                            pt: *mt,
                            s: sn.scale(*sign),
                            c,
                        },
                        cvec(&j.placement.translation.vector),
                    )
                }
                None => {
                    let (r, p) = joint_local(model, &self.consts, i, q[i]);
                    (Rot::M(r), p)
                }
            };
            // w × p for the joint's offset p (a constant for a revolute joint).
            let revolute = j.kind == JointKind::Revolute;
            let pt = j.placement.translation.vector;
            let xp = |w: &Vec3<S>| {
                if revolute {
                    crossc(w, &pt)
                } else {
                    cross(w, &p)
                }
            };
            let ine = &j.inertial;
            let com = ine.com;
            // Gravity pass: dv = Rᵀ dv_p (no angular motion).
            let dv = r.tmul(&g_dv);
            let lin_a = dv.map(|x| x.scale(ine.mass));
            let ang_a = ccross(&com, &lin_a);
            self.force[i][0] = (ang_a, lin_a);
            g_dv = dv;
            // The `a` pass: q̇ = 0, q̈ = q'.
            let mut dw = r.tmul(&a_dw);
            let mut dv = r.tmul(&vadd(&a_dv, &xp(&a_dw)));
            if revolute {
                dw = vadd(&dw, &along(&j.axis, d1[i]));
            } else {
                dv = vadd(&dv, &along(&j.axis, d1[i]));
            }
            let lin_a = vadd(&dv, &crossc(&dw, &com)).map(|x| x.scale(ine.mass));
            let ang_a = vadd(&cmul(&ine.inertia, &dw), &ccross(&com, &lin_a));
            self.force[i][1] = (ang_a, lin_a);
            a_dw = dw;
            a_dv = dv;
            // The `b` pass: q̇ = q', q̈ = q''.
            let mut wv = r.tmul(&w_p);
            let mut v = r.tmul(&vadd(&v_p, &xp(&w_p)));
            let mut dw = r.tmul(&dw_p);
            let mut dv = r.tmul(&vadd(&dv_p, &xp(&dw_p)));
            let ax = &j.axis;
            if revolute {
                // (w + s) × s = w × s: the joint's own rate enters once
                dw = vadd(&add_along(&dw, ax, d2[i]), &cross_along(&wv, ax, d1[i]));
                dv = vadd(&dv, &cross_along(&v, ax, d1[i]));
                wv = add_along(&wv, ax, d1[i]);
            } else {
                v = add_along(&v, ax, d1[i]);
                dv = vadd(&add_along(&dv, ax, d2[i]), &cross_along(&wv, ax, d1[i]));
            }
            let lin = vadd(&v, &crossc(&wv, &com)).map(|x| x.scale(ine.mass));
            let ang = vadd(&cmul(&ine.inertia, &wv), &ccross(&com, &lin));
            let lin_a = vadd(&dv, &crossc(&dw, &com)).map(|x| x.scale(ine.mass));
            let ang_a = vadd(&cmul(&ine.inertia, &dw), &ccross(&com, &lin_a));
            self.force[i][2] = (
                vadd(&vadd(&ang_a, &cross(&wv, &ang)), &cross(&v, &lin)),
                vadd(&lin_a, &cross(&wv, &lin)),
            );
            w_p = wv;
            v_p = v;
            dw_p = dw;
            dv_p = dv;
            self.rot[i] = r;
            self.trans[i] = p;
        }
        // The tool point: v + w × p_tool = v − p_tool × w.
        let t = ccross(&self.tool, &w_p);
        self.tool_velocity = [v_p[0] - t[0], v_p[1] - t[1], v_p[2] - t[2]];
        for i in (0..model.dof()).rev() {
            let j = &model.joints()[i];
            for k in 0..3 {
                let (fm, fl) = self.force[i][k];
                let tau = match j.kind {
                    JointKind::Revolute => cdot(&j.axis, &fm),
                    JointKind::Prismatic => cdot(&j.axis, &fl),
                };
                match k {
                    0 => self.c[i] = tau,
                    1 => self.a[i] = tau + d1[i].scale(j.armature),
                    _ => self.b[i] = tau + d2[i].scale(j.armature),
                }
                if i > 0 {
                    let r = &self.rot[i];
                    let fl_p = r.mul(&fl);
                    let t = if j.kind == JointKind::Revolute {
                        ccross(&j.placement.translation.vector, &fl_p)
                    } else {
                        cross(&self.trans[i], &fl_p)
                    };
                    let fm_p = vadd(&r.mul(&fm), &t);
                    let parent = &mut self.force[i - 1][k];
                    parent.0 = vadd(&parent.0, &fm_p);
                    parent.1 = vadd(&parent.1, &fl_p);
                }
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

    /// Coefficients (ascending) of a random cubic per joint, and the interval Horner enclosure
    /// of a polynomial over a box (rigorous, looser than the exact range).
    fn horner(c: &[f64], x: Iv) -> Iv {
        c.iter()
            .rev()
            .fold(Iv::ZERO, |acc, &k| acc * x + Iv::point(k))
    }

    /// The exact range of a polynomial of degree at most 3 over `x` (ends and the roots of
    /// its derivative), checked against the interval Horner enclosure.
    fn range(c: &[f64], x: Iv) -> Iv {
        let d = deriv(c);
        let mut r = Iv::hull(eval(c, x.lo), eval(c, x.hi));
        let mut crit = Vec::new();
        match d.len() {
            2 if d[1] != 0.0 => crit.push(-d[0] / d[1]),
            3 if d[2] != 0.0 => {
                let disc = d[1] * d[1] - 4.0 * d[2] * d[0];
                if disc >= 0.0 {
                    crit.push((-d[1] + disc.sqrt()) / (2.0 * d[2]));
                    crit.push((-d[1] - disc.sqrt()) / (2.0 * d[2]));
                }
            }
            3 if d[1] != 0.0 => crit.push(-d[0] / d[1]),
            _ => {}
        }
        for t in crit {
            if x.contains(t) {
                r.include(eval(c, t));
            }
        }
        let h = horner(c, x);
        assert!(h.lo <= r.lo + 1e-12 && r.hi <= h.hi + 1e-12);
        r.widen(1e-15 * (1.0 + r.mag()))
    }

    fn deriv(c: &[f64]) -> Vec<f64> {
        (1..c.len()).map(|k| k as f64 * c[k]).collect()
    }

    fn eval(c: &[f64], x: f64) -> f64 {
        c.iter().rev().fold(0.0, |acc, &k| acc * x + k)
    }

    /// The jets of q, q', q'' of polynomial joints over the box `x`.
    fn path_jets(cs: &[Vec<f64>], x: Iv) -> [Vec<Jet>; 3] {
        let mut out = [Vec::new(), Vec::new(), Vec::new()];
        for c in cs {
            let mut d = vec![c.clone()];
            for k in 0..4 {
                let next = deriv(&d[k]);
                d.push(next);
            }
            let r: Vec<Iv> = d.iter().map(|p| range(p, x)).collect();
            for k in 0..3 {
                out[k].push(Jet::new(r[k], r[k + 1], r[k + 2]));
            }
        }
        out
    }

    /// The f64 decomposition is three RNEA calls (rigid terms and armature); the tool velocity
    /// is `J_v q'`.
    #[test]
    fn path_dynamics_on_points_is_the_rnea_decomposition() {
        let rigid = crate::Terms {
            gravity: true,
            friction: false,
            armature: true,
        };
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for name in ["puma560", "ur5e"] {
            let m = crate::builtin(name).unwrap();
            let n = m.dof();
            let mut data = m.data();
            let mut pd = PathDynamics::<f64>::new(&m);
            for _ in 0..100 {
                let r = |s: f64, rng: &mut ChaCha8Rng| -> Vec<f64> {
                    (0..n).map(|_| rng.random_range(-s..s)).collect()
                };
                let (q, d1, d2) = (r(3.0, &mut rng), r(2.0, &mut rng), r(5.0, &mut rng));
                pd.eval(&m, &q, &d1, &d2);
                let z = vec![0.0; n];
                let c = crate::rnea_with(&m, &mut data, &q, &z, &z, rigid)
                    .unwrap()
                    .to_vec();
                let a = crate::rnea_with(&m, &mut data, &q, &z, &d1, rigid)
                    .unwrap()
                    .to_vec();
                let b = crate::rnea_with(&m, &mut data, &q, &d1, &d2, rigid)
                    .unwrap()
                    .to_vec();
                for j in 0..n {
                    let tol = |x: f64| 1e-10 * (1.0 + x.abs());
                    assert!((pd.c[j] - c[j]).abs() <= tol(c[j]), "{name} c {j}");
                    assert!((pd.a[j] - (a[j] - c[j])).abs() <= tol(a[j]), "{name} a {j}");
                    assert!((pd.b[j] - (b[j] - c[j])).abs() <= tol(b[j]), "{name} b {j}");
                }
                let jac = crate::jacobian(&m, &mut data, &q).unwrap();
                let v = jac.fixed_rows::<3>(0) * nalgebra::DVector::from_column_slice(&d1);
                let tv = pd.tool_velocity;
                let speed = (tv[0] * tv[0] + tv[1] * tv[1] + tv[2] * tv[2]).sqrt();
                assert!(
                    (speed - v.norm()).abs() <= 1e-10 * (1.0 + v.norm()),
                    "{name}"
                );
            }
        }
    }

    /// On random cubic paths: the jets over a box hold the values and the derivatives (by
    /// point jets, themselves checked against finite differences) of `a`, `b`, `c` and the
    /// squared tool speed at random points of the box, and are tight on small boxes.
    #[test]
    fn jets_enclose_the_path_dynamics_and_its_derivatives() {
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        for name in ["puma560", "ur5e"] {
            let m = crate::builtin(name).unwrap();
            let n = m.dof();
            let mut pj = PathDynamics::<Jet>::new(&m);
            let mut pp = PathDynamics::<Jet>::new(&m);
            let mut pf = PathDynamics::<f64>::new(&m);
            let speed2 = |p: &PathDynamics<Jet>| -> Jet {
                let v = p.tool_velocity;
                v[0].sqr() + v[1].sqr() + v[2].sqr()
            };
            let (mut worst_fd, mut widest) = (0.0f64, 0.0f64);
            for case in 0..60 {
                let cs: Vec<Vec<f64>> = (0..n)
                    .map(|_| (0..4).map(|_| rng.random_range(-2.0..2.0)).collect())
                    .collect();
                let lo = rng.random_range(0.0..0.8);
                let w = if case % 2 == 0 { 0.2 } else { 1e-3 };
                let bx = Iv { lo, hi: lo + w };
                let [q, d1, d2] = path_jets(&cs, bx);
                pj.eval(&m, &q, &d1, &d2);
                let box_out: Vec<[Jet; 3]> = (0..n).map(|j| [pj.a[j], pj.b[j], pj.c[j]]).collect();
                let box_w = speed2(&pj);
                for _ in 0..20 {
                    let s = rng.random_range(bx.lo..=bx.hi);
                    let [q, d1, d2] = path_jets(&cs, Iv::point(s));
                    pp.eval(&m, &q, &d1, &d2);
                    let pw = speed2(&pp);
                    for j in 0..n {
                        for (k, x) in [pp.a[j], pp.b[j], pp.c[j]].iter().enumerate() {
                            let e = box_out[j][k].padded(1e-12);
                            assert!(
                                e.v().contains(x.v().lo)
                                    && e.d().contains(x.d().lo)
                                    && e.dd().contains(x.dd().lo),
                                "{name} case {case} joint {j} term {k}: {x:?} outside {e:?}"
                            );
                        }
                    }
                    let e = box_w.padded(1e-12);
                    assert!(
                        e.v().contains(pw.v().lo)
                            && e.d().contains(pw.d().lo)
                            && e.dd().contains(pw.dd().lo)
                    );
                    // The point jet's derivatives against central differences of the f64 sweep.
                    let h = 1e-4;
                    let mut at = |s: f64| -> Vec<f64> {
                        let ev = |c: &Vec<f64>, k: usize| {
                            let mut p = c.clone();
                            for _ in 0..k {
                                p = deriv(&p);
                            }
                            eval(&p, s)
                        };
                        let q: Vec<f64> = cs.iter().map(|c| ev(c, 0)).collect();
                        let d1: Vec<f64> = cs.iter().map(|c| ev(c, 1)).collect();
                        let d2: Vec<f64> = cs.iter().map(|c| ev(c, 2)).collect();
                        pf.eval(&m, &q, &d1, &d2);
                        let mut v: Vec<f64> = pf.a.clone();
                        v.extend(&pf.b);
                        v.extend(&pf.c);
                        v
                    };
                    let (fm, f0, fp) = (at(s - h), at(s), at(s + h));
                    for j in 0..n {
                        for (k, x) in [pp.a[j], pp.b[j], pp.c[j]].iter().enumerate() {
                            let i = k * n + j;
                            let d = (fp[i] - fm[i]) / (2.0 * h);
                            let dd = (fp[i] - 2.0 * f0[i] + fm[i]) / (h * h);
                            let scale = 1.0 + f0[i].abs() + x.d().lo.abs() + x.dd().lo.abs();
                            worst_fd = worst_fd
                                .max((d - x.d().lo).abs() / scale)
                                .max((dd - x.dd().lo).abs() / scale);
                        }
                    }
                }
                if w < 0.01 {
                    for j in 0..n {
                        let big = box_out[j].iter().fold(1.0f64, |m, x| m.max(x.dd().mag()));
                        for x in &box_out[j] {
                            widest = widest.max(x.dd().width() / big);
                        }
                    }
                }
            }
            assert!(
                worst_fd < 1e-4,
                "{name}: finite differences off by {worst_fd:e}"
            );
            // On boxes of 1e-3 (the joints move by up to 0.02 rad) the second derivatives are
            // enclosed to within a few times the size of the largest of them (or of 1).
            eprintln!("{name}: finite differences {worst_fd:.1e}, widest {widest:.3}");
            assert!(widest < 3.0, "{name}: relative width {widest}");
        }
    }
}
