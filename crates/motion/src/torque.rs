//! The torque part of the certificate for joint moves and their blends: a rigorous upper bound of
//! every joint's peak |torque| by branch and bound on interval enclosures of the inverse
//! dynamics, instead of one RNEA per control period.
//!
//! On a time box `[a, b]` inside one cubic piece the ranges of `q`, `qd`, `qdd` of every joint
//! are exact (the ends, the vertex of the velocity's parabola, the roots of the velocity). The
//! recursive Newton–Euler algorithm evaluated in interval arithmetic on those ranges (sin and cos
//! of an interval, products of intervals, each rotation element with one occurrence of sin and
//! cos) encloses every torque the arm needs anywhere in the box. A point RNEA at the box's middle
//! gives a torque that is reached. Boxes are bisected while, for some joint, the enclosure's
//! upper end exceeds the largest reached torque by more than [`TOLERANCE`] of the effort limit,
//! or exceeds the limit while the reached torque does not: the bound is then within that
//! tolerance of a reached torque, and whether it holds is decided wherever a decision is
//! possible. The rounding of floating point is not directed; the enclosure is widened by
//! [`PAD`] (relative) to cover it.

use crate::error::Result;
use crate::window::{cubic_pieces, Term};
use soave_robot::nalgebra::{Matrix3, Vector3};
use soave_robot::{Data, JointKind, Model};
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::ops::{Add, Mul, Neg, Sub};

/// Tolerance of the bound, as a share of the effort limit (of the reached peak where the arm
/// gives no limit).
pub const TOLERANCE: f64 = 0.005;

/// Relative widening of every enclosure for the rounding of floating point.
pub const PAD: f64 = 1e-9;

/// Initial box length [s]; boxes are then bisected where needed.
const INITIAL_BOX: f64 = 0.25;

/// Boxes narrower than this [s] are not bisected further (their enclosure stays the bound).
const MIN_BOX: f64 = 1e-6;

/// At most this many points over a limit are kept for the torque enforcement.
const MAX_OVER: usize = 100_000;

/// A closed interval `[lo, hi]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Iv {
    pub lo: f64,
    pub hi: f64,
}

impl Iv {
    pub const ZERO: Iv = Iv { lo: 0.0, hi: 0.0 };

    pub fn point(x: f64) -> Self {
        Iv { lo: x, hi: x }
    }

    pub fn hull(a: f64, b: f64) -> Self {
        Iv {
            lo: a.min(b),
            hi: a.max(b),
        }
    }

    fn include(&mut self, x: f64) {
        self.lo = self.lo.min(x);
        self.hi = self.hi.max(x);
    }

    /// Largest |x| over the interval.
    pub fn mag(self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }

    fn scale(self, c: f64) -> Iv {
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

    /// Whether some `x0 + 2 pi k` lies in the interval.
    fn holds_angle(self, x0: f64) -> bool {
        ((self.lo - x0) / TAU).ceil() <= ((self.hi - x0) / TAU).floor()
    }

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

type V = [Iv; 3];
type M = [[Iv; 3]; 3];

const VZERO: V = [Iv::ZERO; 3];

fn vadd(a: &V, b: &V) -> V {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn cross(a: &V, b: &V) -> V {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `c x v` for a constant `c`.
fn ccross(c: &Vector3<f64>, v: &V) -> V {
    [
        v[2].scale(c.y) - v[1].scale(c.z),
        v[0].scale(c.z) - v[2].scale(c.x),
        v[1].scale(c.x) - v[0].scale(c.y),
    ]
}

/// `m v` for a constant `m`.
fn cmul(m: &Matrix3<f64>, v: &V) -> V {
    let row = |i: usize| v[0].scale(m[(i, 0)]) + v[1].scale(m[(i, 1)]) + v[2].scale(m[(i, 2)]);
    [row(0), row(1), row(2)]
}

fn mmul(m: &M, v: &V) -> V {
    let row = |i: usize| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
    [row(0), row(1), row(2)]
}

fn mtmul(m: &M, v: &V) -> V {
    let col = |j: usize| m[0][j] * v[0] + m[1][j] * v[1] + m[2][j] * v[2];
    [col(0), col(1), col(2)]
}

fn along(axis: &Vector3<f64>, x: Iv) -> V {
    [x.scale(axis.x), x.scale(axis.y), x.scale(axis.z)]
}

fn cdot(axis: &Vector3<f64>, v: &V) -> Iv {
    v[0].scale(axis.x) + v[1].scale(axis.y) + v[2].scale(axis.z)
}

fn cvec(c: &Vector3<f64>) -> V {
    [Iv::point(c.x), Iv::point(c.y), Iv::point(c.z)]
}

/// Constants of one joint's local rotation `P Rot(a, q) = P a a^T + cos q P (I - a a^T) + sin q
/// P [a]x`: each element holds cos q and sin q once, so its interval is exact.
#[derive(Debug, Clone)]
struct JointConsts {
    fixed: Matrix3<f64>,
    cos: Matrix3<f64>,
    sin: Matrix3<f64>,
}

/// Interval inverse dynamics of one arm, with its buffers.
#[derive(Debug, Clone)]
pub(crate) struct IntervalRnea {
    consts: Vec<JointConsts>,
    rot: Vec<M>,
    trans: Vec<V>,
    force: Vec<(V, V)>,
    pub tau: Vec<Iv>,
}

impl IntervalRnea {
    pub fn new(model: &Model) -> Self {
        let consts = model
            .joints()
            .iter()
            .map(|j| {
                let p = *j.placement.rotation.matrix();
                let a = j.axis;
                let aa = a * a.transpose();
                let k = Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0);
                JointConsts {
                    fixed: p * aa,
                    cos: p * (Matrix3::identity() - aa),
                    sin: p * k,
                }
            })
            .collect();
        let n = model.dof();
        Self {
            consts,
            rot: vec![[[Iv::ZERO; 3]; 3]; n],
            trans: vec![VZERO; n],
            force: vec![(VZERO, VZERO); n],
            tau: vec![Iv::ZERO; n],
        }
    }

    /// Encloses `tau(q, qd, qdd)` (gravity, friction, armature: what `soave_robot::rnea`
    /// computes) over the boxes `q`, `qd`, `qdd` into `self.tau`, widened by [`PAD`].
    pub fn eval(&mut self, model: &Model, q: &[Iv], qd: &[Iv], qdd: &[Iv]) {
        let g = model.base().rotation.inverse() * model.gravity();
        let mut w_p = VZERO;
        let mut v_p = VZERO;
        let mut dw_p = VZERO;
        let mut dv_p = cvec(&-g);
        for (i, j) in model.joints().iter().enumerate() {
            let pt = j.placement.translation.vector;
            let (r, p) = match j.kind {
                JointKind::Revolute => {
                    let c = &self.consts[i];
                    let (s, co) = (q[i].sin(), q[i].cos());
                    let mut r = [[Iv::ZERO; 3]; 3];
                    for (a, row) in r.iter_mut().enumerate() {
                        for (b, e) in row.iter_mut().enumerate() {
                            *e = Iv::point(c.fixed[(a, b)])
                                + co.scale(c.cos[(a, b)])
                                + s.scale(c.sin[(a, b)]);
                        }
                    }
                    (r, cvec(&pt))
                }
                JointKind::Prismatic => {
                    let m = j.placement.rotation.matrix();
                    let mut r = [[Iv::ZERO; 3]; 3];
                    for (a, row) in r.iter_mut().enumerate() {
                        for (b, e) in row.iter_mut().enumerate() {
                            *e = Iv::point(m[(a, b)]);
                        }
                    }
                    let d = cmul(m, &along(&j.axis, q[i]));
                    (r, vadd(&cvec(&pt), &d))
                }
            };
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

/// One cubic piece of the timeline: it starts at `t0` [s], lasts `len`, and `coef[j]` holds
/// joint `j`'s `[q, qd, qdd, jerk]` at its start.
#[derive(Debug, Clone)]
pub(crate) struct CubicWindow {
    pub t0: f64,
    pub len: f64,
    pub coef: Vec<[f64; 4]>,
}

impl CubicWindow {
    /// The pieces of a sum of joint moves over `[u0, u1]` of the window clock that starts at
    /// `start` on the timeline.
    pub fn collect(
        terms: &[Term<'_>],
        base: &[f64],
        start: f64,
        u0: f64,
        u1: f64,
        out: &mut Vec<CubicWindow>,
    ) {
        cubic_pieces(terms, base, u0, u1, |x0, x1, coef| {
            out.push(CubicWindow {
                t0: start + x0,
                len: x1 - x0,
                coef: coef.to_vec(),
            });
        });
    }

    /// The state at `tau` of the piece's clock.
    fn state(&self, tau: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        for (j, &[p, v, a, jk]) in self.coef.iter().enumerate() {
            q[j] = p + tau * (v + tau * (0.5 * a + tau * jk / 6.0));
            qd[j] = v + tau * (a + 0.5 * tau * jk);
            qdd[j] = a + tau * jk;
        }
    }

    /// The exact ranges of q, qd, qdd over `[a, b]` of the piece's clock.
    fn ranges(&self, a: f64, b: f64, q: &mut [Iv], qd: &mut [Iv], qdd: &mut [Iv]) {
        for (j, &[p, v, acc, jk]) in self.coef.iter().enumerate() {
            let pos = |t: f64| p + t * (v + t * (0.5 * acc + t * jk / 6.0));
            let vel = |t: f64| v + t * (acc + 0.5 * t * jk);
            qdd[j] = Iv::hull(acc + a * jk, acc + b * jk);
            let mut rv = Iv::hull(vel(a), vel(b));
            let mut rq = Iv::hull(pos(a), pos(b));
            if jk != 0.0 {
                let t = -acc / jk;
                if t > a && t < b {
                    rv.include(vel(t));
                }
                let disc = acc * acc - 2.0 * jk * v;
                if disc >= 0.0 {
                    let s = disc.sqrt();
                    for t in [(-acc + s) / jk, (-acc - s) / jk] {
                        if t > a && t < b {
                            rq.include(pos(t));
                        }
                    }
                }
            } else if acc != 0.0 {
                let t = -v / acc;
                if t > a && t < b {
                    rq.include(pos(t));
                }
            }
            qd[j] = rv;
            q[j] = rq;
        }
    }
}

/// What the branch and bound found, per joint.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TorqueBound {
    /// Largest |torque| at an evaluated point (reached by the motion).
    pub reached: Vec<f64>,
    /// Upper bound of |torque| over every window.
    pub bound: Vec<f64>,
    /// Point evaluations.
    pub points: usize,
    /// Interval enclosures.
    pub boxes: usize,
    /// (window, time on the timeline [s]) of evaluated points over an effort limit, and of the
    /// middle and ends of every final box whose bound is over one (where the torque enforcement
    /// looks).
    pub over: Vec<(usize, f64)>,
}

/// Bounds every joint's |torque| over `windows` (see the module's text); `limits` are the
/// effort limits (infinite where none).
pub(crate) fn bound(
    model: &Model,
    data: &mut Data,
    windows: &[CubicWindow],
    limits: &[f64],
) -> Result<TorqueBound> {
    let n = model.dof();
    let mut ir = IntervalRnea::new(model);
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut iq, mut iqd, mut iqdd) = (vec![Iv::ZERO; n], vec![Iv::ZERO; n], vec![Iv::ZERO; n]);
    let mut out = TorqueBound {
        reached: vec![0.0; n],
        bound: vec![0.0; n],
        points: 0,
        boxes: 0,
        over: Vec::new(),
    };
    // (window, a, b, upper bound per joint) of every box still open
    let mut open: Vec<(usize, f64, f64, Vec<f64>)> = Vec::new();
    let mut visit = |w: usize, a: f64, b: f64, out: &mut TorqueBound| -> Result<Vec<f64>> {
        let win = &windows[w];
        win.state(0.5 * (a + b), &mut q, &mut qd, &mut qdd);
        let tau = soave_robot::rnea(model, data, &q, &qd, &qdd)?;
        for (j, (r, t)) in out.reached.iter_mut().zip(tau).enumerate() {
            *r = r.max(t.abs());
            if t.abs() > limits[j] && out.over.len() < MAX_OVER {
                out.over.push((w, win.t0 + 0.5 * (a + b)));
            }
        }
        win.ranges(a, b, &mut iq, &mut iqd, &mut iqdd);
        ir.eval(model, &iq, &iqd, &iqdd);
        out.points += 1;
        out.boxes += 1;
        Ok(ir.tau.iter().map(|t| t.mag()).collect())
    };
    for (w, win) in windows.iter().enumerate() {
        let k = (win.len / INITIAL_BOX).ceil().max(1.0) as usize;
        for i in 0..k {
            let a = win.len * (i as f64 / k as f64);
            let b = if i + 1 == k {
                win.len
            } else {
                win.len * ((i + 1) as f64 / k as f64)
            };
            let u = visit(w, a, b, &mut out)?;
            open.push((w, a, b, u));
        }
    }
    while let Some((w, a, b, u)) = open.pop() {
        let settled = (0..n).all(|j| {
            let l = out.reached[j];
            let lim = limits[j];
            let tol = if lim.is_finite() {
                TOLERANCE * lim
            } else {
                TOLERANCE * l
            };
            u[j] <= l + tol && !(u[j] > lim && l <= lim)
        });
        if settled || b - a <= MIN_BOX {
            for (bd, x) in out.bound.iter_mut().zip(&u) {
                *bd = bd.max(*x);
            }
            if (0..n).any(|j| u[j] > limits[j]) && out.over.len() < MAX_OVER {
                let t0 = windows[w].t0;
                out.over
                    .extend([t0 + a, t0 + 0.5 * (a + b), t0 + b].map(|t| (w, t)));
            }
            continue;
        }
        let m = 0.5 * (a + b);
        let u1 = visit(w, a, m, &mut out)?;
        let u2 = visit(w, m, b, &mut out)?;
        open.push((w, a, m, u1));
        open.push((w, m, b, u2));
    }
    for (bd, r) in out.bound.iter_mut().zip(&out.reached) {
        *bd = bd.max(*r);
    }
    Ok(out)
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
            let robot = soave_robot::builtin(name).unwrap();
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
                    let tau = soave_robot::rnea(&robot, &mut data, &q, &qd, &qdd).unwrap();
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
                let tau = soave_robot::rnea(&robot, &mut data, &qv, &qdv, &qddv).unwrap();
                for (j, t) in tau.iter().enumerate() {
                    let w = ir.tau[j].hi - ir.tau[j].lo;
                    assert!(w < 1e-8 * (1.0 + t.abs()), "{name} joint {j}: width {w}");
                    assert!(ir.tau[j].lo <= *t && *t <= ir.tau[j].hi);
                }
            }
        }
    }
}
