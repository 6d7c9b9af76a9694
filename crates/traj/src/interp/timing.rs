//! Times at the points derived from the positions and the limits, and the multi-joint front.
//!
//! **The rule.** (1) Each segment gets the minimum time of a rest-to-rest trapezoid over its
//! displacement, the longest over the joints (`T_k = |h|/vmax + vmax/amax` when
//! `|h| >= vmax^2/amax`, else `2 sqrt(|h|/amax)`); a segment where no joint moves gets the
//! shortest time of the others. (2) The interpolant is built on these times and its analytic
//! peaks are computed. (3) All times are scaled by one factor
//! `r = max_j max(v_j/vmax_j, sqrt(a_j/amax_j))`: velocities scale by `1/r` and accelerations by
//! `1/r^2`, so the binding peak lands on its limit. For laws whose shape does not depend on the
//! time scale (one polynomial, heuristic Hermite, splines with zero or acceleration-free ends)
//! one step is exact; otherwise (given velocities, given end values, blends with fixed
//! accelerations) the step is repeated until the peaks are within the limits; a build that is
//! infeasible at some scale (overlapping blends) is retried with times 1.5 times longer; once a
//! scale that breaks a limit and one that respects them are known, the search bisects between
//! them (to 1e-9) and returns the smallest scale that respects the limits.
//! The result is always checked on the analytic peaks, up to [`LIMIT_TOLERANCE`].

use super::blends::{parabolic_blends, BlendSpec};
use super::hermite::{hermite, hermite_heuristic};
use super::spline::{cubic_spline_multi, SplineEnds};
use super::vandermonde::polynomial_plan;
use super::LIMIT_TOLERANCE;
use crate::error::{self, Error, Result};
use crate::multi::MultiPlan;
use crate::trajectory::{PiecewisePolynomial, Plan, Trajectory};

/// Scaling rounds before giving up.
const MAX_ROUNDS: usize = 60;
/// Relative closeness to the limit (or of the bracketing scales) at which the search stops.
const TIGHT: f64 = 1e-9;
/// Growth of the times after an infeasible build.
const INFEASIBLE_GROWTH: f64 = 1.5;

/// Velocity and acceleration limits of one joint (magnitudes, in the joint's units), both
/// finite and > 0: checked once, by [`Limits::new`], the only way to build them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    vmax: f64,
    amax: f64,
}

impl Limits {
    /// Checked limits: `vmax` \[unit/s\] and `amax` \[unit/s²\].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `vmax` or `amax` with its value when it is not finite
    /// and > 0.
    ///
    /// # Examples
    /// ```
    /// use soave_traj::interp::Limits;
    /// let l = Limits::new(1.5, 4.0)?;
    /// assert_eq!((l.vmax(), l.amax()), (1.5, 4.0));
    /// assert!(Limits::new(1.5, 0.0).unwrap_err().to_string().contains("amax = 0"));
    /// # Ok::<(), soave_traj::Error>(())
    /// ```
    pub fn new(vmax: f64, amax: f64) -> Result<Self> {
        error::positive("vmax", vmax)?;
        error::positive("amax", amax)?;
        Ok(Limits { vmax, amax })
    }

    /// max |velocity| \[unit/s\], finite and > 0.
    pub fn vmax(&self) -> f64 {
        self.vmax
    }

    /// max |acceleration| \[unit/s²\], finite and > 0.
    pub fn amax(&self) -> f64 {
        self.amax
    }
}

/// Checks that there is one set of limits for all joints or one per joint.
pub(crate) fn check_limits(limits: &[Limits], joints: usize) -> Result<()> {
    if limits.len() != 1 && limits.len() != joints {
        return Err(Error::input(
            "limits",
            format!(
                "has {} entries; give 1 or one per joint ({joints})",
                limits.len()
            ),
        ));
    }
    Ok(())
}

/// Where the times at the points come from.
#[derive(Debug, Clone, PartialEq)]
pub enum Timing {
    /// Given times \[s\], strictly increasing.
    Given(Vec<f64>),
    /// Derived from the positions and the limits (one entry for all joints or one per joint),
    /// starting at 0.
    FromLimits(Vec<Limits>),
}

/// An interpolation method for [`interpolate`].
#[derive(Debug, Clone, PartialEq)]
pub enum Method {
    /// One polynomial of degree n-1.
    Polynomial,
    /// Piecewise cubics with given velocities (one vector per joint), or heuristic ones (None).
    Hermite(Option<Vec<Vec<f64>>>),
    /// Cubic spline with end conditions (one for all joints or one per joint).
    Spline(Vec<SplineEnds>),
    /// Linear segments with parabolic blends (one specification for all joints).
    Blends(BlendSpec),
}

/// The result of [`interpolate`].
#[derive(Debug, Clone, PartialEq)]
pub struct Interpolation {
    /// The times at the points (given or derived) \[s\].
    pub times: Vec<f64>,
    /// One plan per joint on the shared clock.
    pub plan: MultiPlan,
    /// For [`Method::Polynomial`]: the Vandermonde condition number on `times`; None otherwise.
    pub condition: Option<f64>,
}

fn trapezoid_min_time(h: f64, lim: &Limits) -> f64 {
    let h = h.abs();
    if h >= lim.vmax() * lim.vmax() / lim.amax() {
        h / lim.vmax() + lim.vmax() / lim.amax()
    } else {
        2.0 * (h / lim.amax()).sqrt()
    }
}

/// Step (1) of the rule: times at the points from per-segment minimum trapezoid times, from 0.
///
/// # Errors
/// [`Error::InvalidInput`] for fewer than 2 points, joints of different lengths, a limits list
/// of the wrong length, or positions that never move.
pub fn segment_times(joints: &[&[f64]], limits: &[Limits]) -> Result<Vec<f64>> {
    check_joints(joints)?;
    check_limits(limits, joints.len())?;
    let n = joints[0].len();
    let lim = |j: usize| {
        if limits.len() == 1 {
            &limits[0]
        } else {
            &limits[j]
        }
    };
    let seg: Vec<f64> = (0..n - 1)
        .map(|k| {
            (0..joints.len())
                .map(|j| trapezoid_min_time(joints[j][k + 1] - joints[j][k], lim(j)))
                .fold(0.0, f64::max)
        })
        .collect();
    let shortest = seg
        .iter()
        .copied()
        .filter(|&x| x > 0.0)
        .fold(f64::INFINITY, f64::min);
    if !shortest.is_finite() {
        return Err(Error::input(
            "q",
            "never moves (all positions equal): no times can be derived from the limits; give t",
        ));
    }
    let mut t = Vec::with_capacity(n);
    t.push(0.0);
    for s in seg {
        let last = *t.last().expect("non-empty");
        t.push(last + if s > 0.0 { s } else { shortest });
    }
    overflowing_times(&t)?;
    Ok(t)
}

/// Derived times must be finite: a huge displacement against a tiny limit overflows f64.
pub(crate) fn overflowing_times(t: &[f64]) -> Result<()> {
    match t.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(k) => Err(Error::input(
            "q",
            format!(
                "moves too far for the limits: the time derived for point {k} overflows f64 ({}); raise vmax and amax or scale the units",
                t[k]
            ),
        )),
    }
}

fn check_joints(joints: &[&[f64]]) -> Result<()> {
    if joints.is_empty() {
        return Err(Error::input("q", "has no joints; at least one is needed"));
    }
    let n = joints[0].len();
    if n < 2 {
        return Err(Error::input(
            "q",
            format!("has {n} points; at least 2 are needed"),
        ));
    }
    for (j, q) in joints.iter().enumerate() {
        let nm = if joints.len() == 1 {
            "q".to_string()
        } else {
            format!("q[joint {j}]")
        };
        error::same_len(&nm, q.len(), "q[joint 0]", n)?;
        error::all_finite(&nm, q)?;
    }
    Ok(())
}

/// The whole rule: times derived from `limits` and the plans `build(times)` (one per joint)
/// whose analytic peaks respect them.
///
/// # Errors
/// As [`segment_times`]; errors of `build` other than [`Error::Infeasible`];
/// [`Error::Infeasible`] when no scale respects the limits (a given velocity above vmax, for
/// example).
pub fn derive_times<F>(
    joints: &[&[f64]],
    limits: &[Limits],
    build: F,
) -> Result<(Vec<f64>, Vec<PiecewisePolynomial>)>
where
    F: Fn(&[f64]) -> Result<Vec<PiecewisePolynomial>>,
{
    let base = segment_times(joints, limits)?;
    let lim = |j: usize| {
        if limits.len() == 1 {
            &limits[0]
        } else {
            &limits[j]
        }
    };
    // Scales known to break a limit (largest) and to respect them (smallest, with its plans).
    let mut lo: Option<f64> = None;
    let mut hi: Option<(f64, Vec<f64>, Vec<PiecewisePolynomial>)> = None;
    let mut last_err = None;
    let mut grown = false;
    let mut r = 1.0;
    for _ in 0..MAX_ROUNDS {
        let times: Vec<f64> = base.iter().map(|x| x * r).collect();
        let ratio = match build(&times) {
            Ok(plans) => {
                let ratio = plans
                    .iter()
                    .enumerate()
                    .map(|(j, p)| {
                        let pk = p.peaks();
                        (pk.velocity / lim(j).vmax()).max((pk.acceleration / lim(j).amax()).sqrt())
                    })
                    .fold(0.0, f64::max);
                if ratio <= 1.0 + 0.5 * LIMIT_TOLERANCE {
                    if ratio == 0.0 || ratio >= 1.0 - TIGHT {
                        return Ok((times, plans));
                    }
                    if hi.as_ref().is_none_or(|h| r < h.0) {
                        hi = Some((r, times, plans));
                    }
                } else {
                    lo = Some(lo.map_or(r, |l: f64| l.max(r)));
                }
                Some(ratio)
            }
            Err(e @ Error::Infeasible { .. }) => {
                last_err = Some(e);
                lo = Some(lo.map_or(r, |l: f64| l.max(r)));
                None
            }
            Err(e) => return Err(e),
        };
        // The uniform-scaling guess: exact when the shape does not depend on the scale.
        let guess = ratio.map(|x| r * x);
        r = match (lo, &hi) {
            (Some(l), Some((h, ..))) => {
                if *h / l - 1.0 < TIGHT {
                    break;
                }
                match guess {
                    Some(g) if g > l && g < *h => g,
                    _ => (l * h).sqrt(),
                }
            }
            (None, Some(_)) => guess.expect("a feasible build has a ratio"),
            (Some(_), None) => match ratio {
                // Grow: first by the guess, then faster, since the guess undershoots when the
                // shape depends on the scale.
                Some(x) if !grown => {
                    grown = true;
                    r * x * (1.0 + 1e-12)
                }
                Some(x) => r * x * x,
                None => r * INFEASIBLE_GROWTH,
            },
            (None, None) => unreachable!("every round records its scale"),
        };
    }
    if let Some((_, times, plans)) = hi {
        return Ok((times, plans));
    }
    Err(Error::infeasible(
        "vmax",
        limits[0].vmax(),
        match last_err {
            Some(e) => format!("no time scaling respects the limits (last attempt: {e})"),
            None => "no time scaling respects the limits (a given velocity or acceleration may exceed them)".to_string(),
        },
    ))
}

/// Interpolates every joint with `method` on one time grid (given or derived, see the module
/// documentation) and returns a [`MultiPlan`].
///
/// # Errors
/// The errors of the method and of [`derive_times`], naming the joint.
///
/// # Examples
/// ```
/// use soave_traj::interp::timing::{interpolate, Limits, Method, Timing};
/// use soave_traj::interp::SplineEnds;
/// let q0 = [0.0, 1.0, 0.5, 2.0];
/// let q1 = [0.0, -1.0, -1.5, -1.0];
/// let r = interpolate(&Method::Spline(vec![SplineEnds::default()]), &Timing::FromLimits(vec![Limits::new(1.0, 2.0)?]), &[&q0, &q1])?;
/// let pk = r.plan.peaks();
/// assert!(pk.iter().all(|p| p.velocity <= 1.0 + 1e-9 && p.acceleration <= 2.0 + 1e-9));
/// # Ok::<(), soave_traj::Error>(())
/// ```
pub fn interpolate(method: &Method, timing: &Timing, joints: &[&[f64]]) -> Result<Interpolation> {
    check_joints(joints)?;
    let m = joints.len();
    if let Method::Hermite(Some(v)) = method {
        if v.len() != m {
            return Err(Error::input(
                "v",
                format!("has {} joints; q has {m}", v.len()),
            ));
        }
    }
    let build = |t: &[f64]| build_with_times(method, t, joints);
    let (times, plans) = match timing {
        Timing::Given(t) => (t.clone(), build(t)?),
        Timing::FromLimits(limits) => {
            if let Method::Blends(BlendSpec::Durations(_)) = method {
                return Err(Error::input(
                    "blend_duration",
                    "cannot be combined with times derived from limits (durations do not scale with the times); give blend accelerations",
                ));
            }
            if let Method::Blends(BlendSpec::Accelerations(a)) = method {
                for (j, l) in (0..m).map(|j| {
                    (
                        j,
                        if limits.len() == 1 {
                            limits[0]
                        } else {
                            limits[j.min(limits.len() - 1)]
                        },
                    )
                }) {
                    if let Some(k) = a
                        .iter()
                        .position(|&x| x > l.amax() * (1.0 + LIMIT_TOLERANCE))
                    {
                        return Err(Error::infeasible(
                            format!("blend_acceleration[{k}]"),
                            a[k],
                            format!("must be <= amax = {} of joint {j}", l.amax()),
                        ));
                    }
                }
            }
            derive_times(joints, limits, build)?
        }
    };
    let condition = match method {
        Method::Polynomial => Some(super::vandermonde::vandermonde_condition(&times)?),
        _ => None,
    };
    let plan = MultiPlan::new(plans.into_iter().map(Plan::from).collect(), None)?;
    Ok(Interpolation {
        times,
        plan,
        condition,
    })
}

/// The plans of every joint with `method` on the given times `t` (no derivation, no copy of
/// the times beyond each plan's own breaks).
///
/// # Errors
/// The errors of the method, naming the joint when there are several.
pub fn build_with_times(
    method: &Method,
    t: &[f64],
    joints: &[&[f64]],
) -> Result<Vec<PiecewisePolynomial>> {
    // The spline checks its input in full itself (one pass over a million points, not two).
    if let Method::Spline(ends) = method {
        return cubic_spline_multi(t, joints, ends);
    }
    check_joints(joints)?;
    let m = joints.len();
    if let Method::Hermite(Some(v)) = method {
        if v.len() != m {
            return Err(Error::input(
                "v",
                format!("has {} joints; q has {m}", v.len()),
            ));
        }
    }
    joints
        .iter()
        .enumerate()
        .map(|(j, q)| {
            let r = match method {
                Method::Polynomial => polynomial_plan(t, q),
                Method::Hermite(None) => hermite_heuristic(t, q),
                Method::Hermite(Some(v)) => hermite(t, q, &v[j]),
                Method::Blends(spec) => parabolic_blends(t, q, spec, None).map(|b| b.plan),
                Method::Spline(_) => unreachable!("handled above"),
            };
            r.map_err(|e| name_joint(e, j, m))
        })
        .collect()
}

fn name_joint(e: Error, j: usize, m: usize) -> Error {
    if m == 1 {
        e
    } else {
        e.for_joint(j)
    }
}

/// Convenience for one joint: the plan alone.
///
/// # Errors
/// As [`interpolate`].
pub fn interpolate_one(method: &Method, timing: &Timing, q: &[f64]) -> Result<(Vec<f64>, Plan)> {
    let r = interpolate(method, timing, &[q])?;
    Ok((r.times, r.plan.axes()[0].clone()))
}
