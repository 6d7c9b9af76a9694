//! Extremes of joint motion over a time window: exact for sums of joint moves (cubic pieces),
//! sampled (a grid plus both sides of every break) for any other segment.

use crate::error::Result;
use crate::joint::JointMove;
use crate::segment::JointState;

/// Per-joint extremes over a window: peak |qd|, |qdd|, |jerk| and the range of q.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Extremes {
    pub velocity: Vec<f64>,
    pub acceleration: Vec<f64>,
    pub jerk: Vec<f64>,
    pub qmin: Vec<f64>,
    pub qmax: Vec<f64>,
}

impl Extremes {
    pub fn new(n: usize) -> Self {
        Self {
            velocity: vec![0.0; n],
            acceleration: vec![0.0; n],
            jerk: vec![0.0; n],
            qmin: vec![f64::INFINITY; n],
            qmax: vec![f64::NEG_INFINITY; n],
        }
    }

    pub fn clear(&mut self) {
        self.velocity.fill(0.0);
        self.acceleration.fill(0.0);
        self.jerk.fill(0.0);
        self.qmin.fill(f64::INFINITY);
        self.qmax.fill(f64::NEG_INFINITY);
    }

    pub fn merge(&mut self, o: &Extremes) {
        for j in 0..self.velocity.len() {
            self.velocity[j] = self.velocity[j].max(o.velocity[j]);
            self.acceleration[j] = self.acceleration[j].max(o.acceleration[j]);
            self.jerk[j] = self.jerk[j].max(o.jerk[j]);
            self.qmin[j] = self.qmin[j].min(o.qmin[j]);
            self.qmax[j] = self.qmax[j].max(o.qmax[j]);
        }
    }

    fn position(&mut self, j: usize, q: f64) {
        self.qmin[j] = self.qmin[j].min(q);
        self.qmax[j] = self.qmax[j].max(q);
    }

    fn state(&mut self, s: &JointState) {
        for j in 0..self.velocity.len() {
            self.velocity[j] = self.velocity[j].max(s.qd[j].abs());
            self.acceleration[j] = self.acceleration[j].max(s.qdd[j].abs());
            if s.has_jerk {
                self.jerk[j] = self.jerk[j].max(s.jerk[j].abs());
            }
            self.position(j, s.q[j]);
        }
    }
}

/// One joint move in a sum: it contributes `h sigma((u - offset) / scale)` at window time `u`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Term<'a> {
    pub mv: &'a JointMove,
    pub scale: f64,
    pub offset: f64,
}

/// The cubic pieces of `q(u) = base + sum_k h_k sigma_k((u - offset_k) / scale_k)` over
/// `[u0, u1]`: `f(x0, x1, coef)` for every interval between breaks, `coef[j] = [q, qd, qdd,
/// jerk]` of joint `j` at `x0`, so that `q_j(x0 + tau) = q + tau qd + tau² qdd / 2 + tau³ jerk /
/// 6` on it.
pub(crate) fn cubic_pieces(
    terms: &[Term<'_>],
    base: &[f64],
    u0: f64,
    u1: f64,
    mut f: impl FnMut(f64, f64, &[[f64; 4]]),
) {
    let mut cuts: Vec<f64> = Vec::with_capacity(2 + 8 * terms.len());
    cuts.push(u0);
    for t in terms {
        for &b in t.mv.profile().breaks() {
            let u = t.offset + b * t.scale;
            if u > u0 && u < u1 {
                cuts.push(u);
            }
        }
    }
    cuts.push(u1);
    cuts.sort_by(f64::total_cmp);
    let n = base.len();
    let mut scaled: Vec<[f64; 4]> = Vec::with_capacity(terms.len());
    let mut coef = vec![[0.0; 4]; n];
    for w in cuts.windows(2) {
        let (x0, x1) = (w[0], w[1]);
        let mid = 0.5 * (x0 + x1);
        scaled.clear();
        for t in terms {
            let s =
                t.mv.profile()
                    .eval_on_piece_of((mid - t.offset) / t.scale, (x0 - t.offset) / t.scale);
            let r = 1.0 / t.scale;
            scaled.push([s[0], s[1] * r, s[2] * r * r, s[3] * r * r * r]);
        }
        for j in 0..n {
            let mut c = [base[j], 0.0, 0.0, 0.0];
            for (t, s) in terms.iter().zip(&scaled) {
                let h = t.mv.displacement()[j];
                for k in 0..4 {
                    c[k] += h * s[k];
                }
            }
            coef[j] = c;
        }
        f(x0, x1, &coef);
    }
}

/// Exact extremes of `q(u) = base + sum_k h_k sigma_k((u - offset_k) / scale_k)` over
/// `[u0, u1]`: on every interval between breaks each joint is a cubic, whose velocity peaks at
/// the ends or at the vertex of its parabola, acceleration at the ends, and position at the ends
/// or where the velocity vanishes.
pub(crate) fn analytic(terms: &[Term<'_>], base: &[f64], u0: f64, u1: f64, ex: &mut Extremes) {
    cubic_pieces(terms, base, u0, u1, |x0, x1, coef| {
        let len = x1 - x0;
        for (j, &[q, v, a, jk]) in coef.iter().enumerate() {
            let vel = |tau: f64| v + tau * (a + 0.5 * tau * jk);
            let pos = |tau: f64| q + tau * (v + tau * (0.5 * a + tau * jk / 6.0));
            let mut vmax = v.abs().max(vel(len).abs());
            if jk != 0.0 {
                let tau = -a / jk;
                if tau > 0.0 && tau < len {
                    vmax = vmax.max(vel(tau).abs());
                }
            }
            ex.velocity[j] = ex.velocity[j].max(vmax);
            ex.acceleration[j] = ex.acceleration[j].max(a.abs().max((a + jk * len).abs()));
            if len > 0.0 {
                ex.jerk[j] = ex.jerk[j].max(jk.abs());
            }
            ex.position(j, q);
            ex.position(j, pos(len));
            // Where the velocity vanishes inside: 0.5 jk tau^2 + a tau + v = 0.
            let mut root = |tau: f64| {
                if tau > 0.0 && tau < len {
                    ex.position(j, pos(tau));
                }
            };
            if jk == 0.0 {
                if a != 0.0 {
                    root(-v / a);
                }
            } else {
                let disc = a * a - 2.0 * jk * v;
                if disc >= 0.0 {
                    let s = disc.sqrt();
                    root((-a + s) / jk);
                    root((-a - s) / jk);
                }
            }
        }
    });
}

/// Extremes over `[u0, u1]` from samples: a grid no coarser than `step` and both sides of each
/// of `breaks` inside the window, then each joint's largest |qd| and |qdd| refined by a
/// golden-section search over the two grid intervals around it (a peak between samples is not
/// missed by the sampling error). `eval` writes the state at window time `u`.
pub(crate) fn sampled(
    u0: f64,
    u1: f64,
    step: f64,
    breaks: &[f64],
    state: &mut JointState,
    mut eval: impl FnMut(f64, &mut JointState) -> Result<()>,
    ex: &mut Extremes,
) -> Result<()> {
    let span = (u1 - u0).max(0.0);
    let count = (span / step).ceil().max(1.0) as usize;
    let h = span / count as f64;
    let n = ex.velocity.len();
    // (value, time) of each joint's largest |qd| and |qdd| on the grid
    let mut best = vec![(0.0f64, u0); 2 * n];
    for k in 0..=count {
        let u = if k == count {
            u1
        } else {
            u0 + span * (k as f64 / count as f64)
        };
        eval(u, state)?;
        ex.state(state);
        for j in 0..n {
            if state.qd[j].abs() > best[j].0 {
                best[j] = (state.qd[j].abs(), u);
            }
            if state.qdd[j].abs() > best[n + j].0 {
                best[n + j] = (state.qdd[j].abs(), u);
            }
        }
    }
    for &b in breaks {
        if b > u0 && b < u1 {
            let eps = 1e-9 * b.abs().max(1.0);
            for u in [b - eps, b, b + eps] {
                eval(u.clamp(u0, u1), state)?;
                ex.state(state);
            }
        }
    }
    if h <= 0.0 {
        return Ok(());
    }
    const INV_PHI: f64 = 0.618_033_988_749_894_9;
    for (slot, &(_, centre)) in best.iter().enumerate() {
        let (j, accel) = (slot % n, slot >= n);
        let value = |s: &JointState| if accel { s.qdd[j].abs() } else { s.qd[j].abs() };
        let (mut a, mut b) = ((centre - h).max(u0), (centre + h).min(u1));
        let mut c = b - INV_PHI * (b - a);
        let mut d = a + INV_PHI * (b - a);
        eval(c, state)?;
        let mut fc = value(state);
        ex.state(state);
        eval(d, state)?;
        let mut fd = value(state);
        ex.state(state);
        for _ in 0..24 {
            if fc > fd {
                b = d;
                d = c;
                fd = fc;
                c = b - INV_PHI * (b - a);
                eval(c, state)?;
                fc = value(state);
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + INV_PHI * (b - a);
                eval(d, state)?;
                fd = value(state);
            }
            ex.state(state);
        }
    }
    Ok(())
}
