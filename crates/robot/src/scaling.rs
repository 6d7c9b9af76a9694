//! Dynamic scaling: the smallest uniform time stretch that keeps every joint torque within its
//! limit (the lecture's "scalatura dinamica").
//!
//! # Formula
//! Stretching a trajectory in time, `q~(t) = q(t / r)`, gives `qd~ = qd / r` and
//! `qdd~ = qdd / r²`. With `s = 1 / r` the torque at the matching instant is
//!
//! ```text
//! tau(s) = [g(q) + coulomb(sign qd)] + s [viscous qd] + s² [M(q) qdd + C(q, qd) qd]
//!        =            A              + s      V       + s²              B
//! ```
//! (gravity and Coulomb friction do not scale, viscous friction scales as 1/r, inertial and
//! Coulomb/centrifugal terms as 1/r²). For each check point and joint, the largest `s` with
//! `|tau(s')| <= limit` for every `s'` in `[0, s]` is the smallest positive root of
//! `B s² + V s + A = ±limit`; the factor is `r = max(1, 1 / min s)`.
//!
//! This crate never speeds a trajectory up (`r >= 1`): the trajectory was planned to respect
//! kinematic limits, which a compression would break.
//!
//! # Between samples
//! The check points are a uniform grid (`period`), every break of the piecewise axes (on both
//! sides), and a refinement: around every grid point where the admissible `s` is locally
//! smallest, a golden-section search over the two neighbouring intervals finds the worst instant
//! between the samples, which joins the check points; the reported peak ratios are refined the
//! same way around every local maximum. The torque is smooth inside pieces, so on grid intervals
//! much shorter than the motion's time scale this finds the true maximum to rounding; it is a
//! refinement, not an interval bound.
//!
//! # References
//! J. M. Hollerbach, "Dynamic scaling of manipulator trajectories", ASME J. Dyn. Sys. Meas.
//! Control 106(1), 1984; lecture "Pianificazione di traiettorie", dynamic scaling.

use crate::error::{Error, Result};
use crate::model::{Data, Model};
use crate::rnea::{rnea_unchecked, Terms};
use serde::Serialize;
use soave_traj::{Cycloidal, Harmonic, MultiPlan, PiecewisePolynomial, Plan, Trajectory};

/// The most golden-section steps [`ScalingOptions::refine_steps`] may ask for.
pub const MAX_REFINE_STEPS: usize = 1000;

/// Settings of [`dynamic_scaling`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ScalingOptions {
    /// Spacing of the check grid in the original time [s].
    pub period: f64,
    /// Fewest grid intervals over the duration.
    pub min_intervals: usize,
    /// Golden-section steps of the refinement inside an interval, at most [`MAX_REFINE_STEPS`].
    pub refine_steps: usize,
}

impl Default for ScalingOptions {
    fn default() -> Self {
        Self {
            period: 1e-3,
            min_intervals: 200,
            refine_steps: 40,
        }
    }
}

/// The result of [`dynamic_scaling`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DynamicScaling {
    /// The stretch factor r >= 1: the new duration is r times the old one.
    pub factor: f64,
    /// The joint whose limit sets the factor (None when r = 1 and no limit binds).
    pub binding_joint: Option<usize>,
    /// The instant that sets the factor, in the original time [s].
    pub binding_time: f64,
    /// Peak |tau| / limit per joint before scaling.
    pub ratios_before: Vec<f64>,
    /// Peak |tau| / limit per joint after scaling (1 on the binding joint when r > 1).
    pub ratios_after: Vec<f64>,
    /// Number of instants checked.
    pub checked_points: usize,
    /// The stretched trajectory.
    #[serde(skip)]
    pub trajectory: MultiPlan,
}

/// Torque parts A (constant), V (1/r), B (1/r²) per joint at one instant.
struct Parts {
    a: Vec<f64>,
    v: Vec<f64>,
    b: Vec<f64>,
}

struct Evaluator<'m> {
    model: &'m Model,
    data: Data,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    zero: Vec<f64>,
    parts: Parts,
}

impl<'m> Evaluator<'m> {
    fn new(model: &'m Model) -> Self {
        let n = model.dof();
        Self {
            model,
            data: model.data(),
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
            zero: vec![0.0; n],
            parts: Parts {
                a: vec![0.0; n],
                v: vec![0.0; n],
                b: vec![0.0; n],
            },
        }
    }
    fn at(&mut self, plan: &MultiPlan, t: f64) {
        for (i, ax) in plan.axes().iter().enumerate() {
            let s = ax.eval(t);
            self.q[i] = s.position;
            self.qd[i] = s.velocity;
            self.qdd[i] = s.acceleration;
        }
        rnea_unchecked(
            self.model,
            &mut self.data,
            &self.q,
            &self.zero,
            &self.zero,
            Terms {
                gravity: true,
                friction: false,
                armature: false,
            },
        );
        for (i, j) in self.model.joints().iter().enumerate() {
            self.parts.a[i] = self.data.tau[i] + j.friction.coulomb(self.qd[i]);
            self.parts.v[i] = j.friction.viscous * self.qd[i];
        }
        rnea_unchecked(
            self.model,
            &mut self.data,
            &self.q,
            &self.qd,
            &self.qdd,
            Terms {
                gravity: false,
                friction: false,
                armature: true,
            },
        );
        self.parts.b.copy_from_slice(&self.data.tau);
    }
}

/// Smallest positive root of `b s² + v s + c = 0`, or infinity.
fn smallest_positive_root(b: f64, v: f64, c: f64) -> f64 {
    let scale = b.abs().max(v.abs()).max(c.abs());
    if scale == 0.0 {
        return f64::INFINITY;
    }
    if b.abs() <= 1e-15 * scale {
        if v.abs() <= 1e-15 * scale {
            return f64::INFINITY;
        }
        let s = -c / v;
        return if s > 0.0 { s } else { f64::INFINITY };
    }
    let disc = v * v - 4.0 * b * c;
    if disc < 0.0 {
        return f64::INFINITY;
    }
    // numerically stable pair of roots
    let sq = disc.sqrt();
    let qq = -0.5 * (v + if v >= 0.0 { sq } else { -sq });
    let r1 = qq / b;
    let r2 = if qq != 0.0 { c / qq } else { r1 };
    [r1, r2]
        .into_iter()
        .filter(|&s| s > 0.0)
        .fold(f64::INFINITY, f64::min)
}

/// The largest admissible s at the evaluator's instant, and the joint that sets it.
fn admissible(parts: &Parts, limits: &[f64]) -> (f64, usize) {
    let mut best = (f64::INFINITY, 0);
    for i in 0..limits.len() {
        let (a, v, b, l) = (parts.a[i], parts.v[i], parts.b[i], limits[i]);
        let s = smallest_positive_root(b, v, a - l).min(smallest_positive_root(b, v, a + l));
        if s < best.0 {
            best = (s, i);
        }
    }
    best
}

fn stretch_plan(p: &Plan, t0: f64, r: f64) -> Result<Plan> {
    Ok(match p {
        Plan::Piecewise(pp) => {
            let breaks: Vec<f64> = pp.breaks().iter().map(|b| t0 + r * (b - t0)).collect();
            let order = pp.order();
            let mut coeffs = pp.coefficients().to_vec();
            for piece in coeffs.chunks_mut(order) {
                let mut f = 1.0;
                for c in piece.iter_mut() {
                    *c /= f;
                    f *= r;
                }
            }
            Plan::Piecewise(PiecewisePolynomial::new(breaks, order, coeffs)?)
        }
        // Stretched about the start, which stays where it was.
        Plan::Harmonic(h) => Plan::Harmonic(Harmonic::new(h.qi(), h.h(), h.duration() * r)?)
            .shifted(h.start_time())?,
        Plan::Cycloidal(c) => Plan::Cycloidal(Cycloidal::new(c.qi(), c.h(), c.duration() * r)?)
            .shifted(c.start_time())?,
        _ => {
            return Err(Error::input(
                "trajectory",
                "has an axis of a kind this version cannot stretch in time",
            ))
        }
    })
}

/// Golden-section search for the minimum of `f` on `[lo, hi]`; returns the best point seen.
fn golden_min(
    mut lo: f64,
    mut hi: f64,
    steps: usize,
    mut f: impl FnMut(f64) -> Result<f64>,
) -> Result<(f64, f64)> {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = hi - g * (hi - lo);
    let mut x2 = lo + g * (hi - lo);
    let mut f1 = f(x1)?;
    let mut f2 = f(x2)?;
    let mut best = if f1 < f2 { (x1, f1) } else { (x2, f2) };
    for _ in 0..steps {
        if f1 < f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - g * (hi - lo);
            f1 = f(x1)?;
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + g * (hi - lo);
            f2 = f(x2)?;
        }
        for c in [(x1, f1), (x2, f2)] {
            if c.1 < best.1 {
                best = c;
            }
        }
    }
    Ok(best)
}

/// Peak |tau_i(s)| / limit_i per joint: the grid values, refined by a golden-section search
/// around every grid-local maximum within 10 % of the joint's grid peak.
/// `cache` holds the parts (A, V, B) of every grid point, `3 n` values per point.
fn peak_ratios(
    ev: &mut Evaluator<'_>,
    plan: &MultiPlan,
    times: &[f64],
    cache: &[f64],
    limits: &[f64],
    s: f64,
    steps: usize,
) -> Vec<f64> {
    let n = limits.len();
    let mut grid = vec![0.0f64; times.len() * n];
    for k in 0..times.len() {
        let c = &cache[3 * n * k..3 * n * (k + 1)];
        for i in 0..n {
            grid[k * n + i] = (c[i] + c[n + i] * s + c[2 * n + i] * s * s).abs() / limits[i];
        }
    }
    let mut peak = vec![0.0f64; n];
    for i in 0..n {
        let col = |k: usize| grid[k * n + i];
        let top = (0..times.len()).map(col).fold(0.0, f64::max);
        peak[i] = top;
        for k in 1..times.len().saturating_sub(1) {
            // a local maximum (not a plateau), close to the joint's peak
            let local = col(k) >= col(k - 1)
                && col(k) >= col(k + 1)
                && (col(k) > col(k - 1) || col(k) > col(k + 1));
            if top > 0.0 && local && col(k) >= 0.9 * top {
                let r = golden_min(times[k - 1], times[k + 1], steps, |t| {
                    ev.at(plan, t);
                    Ok(-ratio(&ev.parts, limits, i, s))
                });
                if let Ok((_, v)) = r {
                    peak[i] = peak[i].max(-v);
                }
            }
        }
    }
    peak
}

#[inline]
fn ratio(p: &Parts, limits: &[f64], i: usize, s: f64) -> f64 {
    (p.a[i] + p.v[i] * s + p.b[i] * s * s).abs() / limits[i]
}

/// Stretches every axis of `plan` by `r` about its start time (`t -> t0 + r (t - t0)`).
///
/// # Errors
/// [`Error::InvalidParameter`] for `r` not finite and positive; [`Error::InvalidInput`] for an
/// axis kind that cannot be stretched.
pub fn stretch(plan: &MultiPlan, r: f64) -> Result<MultiPlan> {
    if !(r.is_finite() && r > 0.0) {
        return Err(Error::invalid("factor", r, "must be finite and > 0"));
    }
    let t0 = plan.start_time();
    let axes = plan
        .axes()
        .iter()
        .map(|a| stretch_plan(a, t0, r))
        .collect::<Result<Vec<_>>>()?;
    Ok(MultiPlan::new(axes, plan.governing())?)
}

/// Finds the smallest `r >= 1` for which the stretched trajectory keeps `|tau_i| <= limit_i` on
/// every joint, and returns it with the peak torque ratios and the stretched trajectory.
///
/// # Errors
/// [`Error::InvalidInput`] when the plan's axes or the limits do not match the joints;
/// [`Error::InvalidParameter`] for a limit that is not finite and positive or bad options
/// (a period that is not finite and positive or asks for more than `MAX_SAMPLES` points,
/// `min_intervals` from `MAX_SAMPLES`, `refine_steps` beyond [`MAX_REFINE_STEPS`]);
/// [`Error::Infeasible`] when gravity (plus Coulomb friction) alone reaches a limit somewhere,
/// so that no stretch helps.
pub fn dynamic_scaling(
    model: &Model,
    plan: &MultiPlan,
    torque_limits: &[f64],
    options: &ScalingOptions,
) -> Result<DynamicScaling> {
    let n = model.dof();
    if plan.len() != n {
        return Err(Error::input(
            "trajectory",
            format!("has {} axes but the robot has {n} joints", plan.len()),
        ));
    }
    if torque_limits.len() != n {
        return Err(Error::input(
            "torque_limits",
            format!(
                "has {} values but the robot has {n} joints",
                torque_limits.len()
            ),
        ));
    }
    for (i, &l) in torque_limits.iter().enumerate() {
        if !(l.is_finite() && l > 0.0) {
            return Err(Error::invalid(
                format!("torque_limits[{i}]"),
                l,
                "must be finite and > 0 [N·m]",
            ));
        }
    }
    if !(options.period.is_finite() && options.period > 0.0) {
        return Err(Error::invalid(
            "period",
            options.period,
            "must be finite and > 0 [s]",
        ));
    }
    if options.min_intervals >= soave_traj::MAX_SAMPLES {
        return Err(Error::invalid(
            "min_intervals",
            options.min_intervals as f64,
            format!(
                "must be below {} (the most samples of a grid)",
                soave_traj::MAX_SAMPLES
            ),
        ));
    }
    if options.refine_steps > MAX_REFINE_STEPS {
        return Err(Error::invalid(
            "refine_steps",
            options.refine_steps as f64,
            format!("must be at most {MAX_REFINE_STEPS} (each golden-section step shrinks the interval 0.618 times: 80 reach the rounding of f64)"),
        ));
    }
    let t0 = plan.start_time();
    let dur = plan.duration();
    // The grid's size is checked before anything is allocated: a subnormal period would
    // otherwise ask for more points than memory holds (the Python fuzz found a capacity
    // overflow at period = 1.4e-45 s).
    let intervals = (soave_traj::grid_len(dur, options.period)? - 1)
        .max(options.min_intervals)
        .max(1);
    let mut times: Vec<f64> = (0..=intervals)
        .map(|k| t0 + dur * k as f64 / intervals as f64)
        .collect();
    let eps = 1e-9 * dur.max(1e-9);
    for ax in plan.axes() {
        if let Plan::Piecewise(pp) = ax {
            for &b in pp.breaks() {
                times.push((b - eps).max(t0));
                times.push(b);
            }
        }
    }
    times.sort_by(f64::total_cmp);
    times.dedup();

    let mut ev = Evaluator::new(model);
    let mut s_at = Vec::with_capacity(times.len());
    let mut points: Vec<(f64, f64, usize)> = Vec::with_capacity(times.len()); // (t, s, joint)
    let check = |ev: &mut Evaluator<'_>, t: f64| -> Result<(f64, usize)> {
        ev.at(plan, t);
        for i in 0..n {
            if ev.parts.a[i].abs() >= torque_limits[i] {
                return Err(Error::infeasible(
                    format!("torque_limits[{i}]"),
                    torque_limits[i],
                    format!(
                        "gravity (with Coulomb friction) alone needs |tau| = {:.6} N·m on joint {i} ({}) at t = {t:.6} s; no time scaling helps, the limit must exceed it",
                        ev.parts.a[i].abs(),
                        model.joints()[i].name
                    ),
                ));
            }
        }
        Ok(admissible(&ev.parts, torque_limits))
    };
    let mut cache = Vec::with_capacity(3 * n * times.len());
    for &t in &times {
        let (s, j) = check(&mut ev, t)?;
        s_at.push(s);
        points.push((t, s, j));
        cache.extend_from_slice(&ev.parts.a);
        cache.extend_from_slice(&ev.parts.v);
        cache.extend_from_slice(&ev.parts.b);
    }
    // refinement: around every local minimum of s on the grid, the worst instant inside
    for k in 1..times.len().saturating_sub(1) {
        let local = s_at[k] <= s_at[k - 1]
            && s_at[k] <= s_at[k + 1]
            && (s_at[k] < s_at[k - 1] || s_at[k] < s_at[k + 1]);
        if local && s_at[k].is_finite() {
            let (t, v) = golden_min(times[k - 1], times[k + 1], options.refine_steps, |t| {
                check(&mut ev, t).map(|x| x.0)
            })?;
            let (_, j) = check(&mut ev, t)?;
            points.push((t, v, j));
        }
    }
    let (bt, bs, bj) =
        points.iter().copied().fold(
            (t0, f64::INFINITY, 0),
            |acc, p| if p.1 < acc.1 { p } else { acc },
        );
    let s = bs.min(1.0);
    let factor = 1.0 / s;
    let before = peak_ratios(
        &mut ev,
        plan,
        &times,
        &cache,
        torque_limits,
        1.0,
        options.refine_steps,
    );
    let after = peak_ratios(
        &mut ev,
        plan,
        &times,
        &cache,
        torque_limits,
        s,
        options.refine_steps,
    );
    // Torques beyond f64 (a motion of 1e300 rad in 0.05 s) leave no finite factor or ratio.
    let worst = before
        .iter()
        .chain(&after)
        .position(|x| !x.is_finite())
        .map(|k| k % n);
    if let Some(j) = worst.or((!factor.is_finite()).then_some(bj)) {
        return Err(Error::invalid(
            format!("trajectory[{j}]"),
            before[j],
            format!(
                "needs a torque on joint {j} beyond the range of f64 (peak |tau| / limit = {}, stretch factor {factor}); the motion is too far or too fast",
                before[j]
            ),
        ));
    }
    let trajectory = if factor == 1.0 {
        plan.clone()
    } else {
        stretch(plan, factor)?
    };
    Ok(DynamicScaling {
        factor,
        binding_joint: (bs <= 1.0).then_some(bj),
        binding_time: bt,
        ratios_before: before,
        ratios_after: after,
        checked_points: points.len(),
        trajectory,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots() {
        // s² - 3s + 2 = 0 -> 1, 2
        assert!((smallest_positive_root(1.0, -3.0, 2.0) - 1.0).abs() < 1e-15);
        // linear: 2 s - 1 = 0
        assert!((smallest_positive_root(0.0, 2.0, -1.0) - 0.5).abs() < 1e-15);
        // no positive root
        assert!(smallest_positive_root(1.0, 1.0, 1.0).is_infinite());
        // pure quadratic: 4 s² - 1 = 0
        assert!((smallest_positive_root(4.0, 0.0, -1.0) - 0.5).abs() < 1e-15);
    }
}
