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
use soave_robot::interval::{IntervalRnea, Iv};
use soave_robot::{Data, Model};

/// Tolerance of the bound, as a share of the effort limit (of the reached peak where the arm
/// gives no limit).
pub const TOLERANCE: f64 = 0.005;

/// Relative widening of every enclosure for the rounding of floating point (soave-robot's).
pub use soave_robot::interval::PAD;

/// Initial box length [s]; boxes are then bisected where needed.
const INITIAL_BOX: f64 = 0.25;

/// Boxes narrower than this [s] are not bisected further (their enclosure stays the bound).
const MIN_BOX: f64 = 1e-6;

/// At most this many points over a limit are kept for the torque enforcement.
const MAX_OVER: usize = 100_000;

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
