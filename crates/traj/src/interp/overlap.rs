//! Overlapped trapezoids: chained point-to-point trapezoidal moves where the next one starts
//! before the previous one ends, superposed (their velocity profiles add up), so that the
//! motion flows through the intermediate points without stopping.
//!
//! Segment `k` (from point `k` to `k + 1`) is a trapezoidal velocity profile of duration `T_k`
//! and acceleration time `ta_k`, starting at `s_k`; the next starts at
//! `s_{k+1} = s_k + T_k - o_k`, where `o_k` is the overlap at point `k + 1`. The position is
//! `q_1` plus the integral of the sum of the profiles, so the motion ends exactly at `q_n`
//! (each profile moves by its own displacement) and passes near the intermediate points.
//!
//! **Segment times from the limits.** Each segment gets the minimum-time trapezoid of the joint
//! that needs longest (`ta = vmax/amax`, `T = |h|/vmax + ta` with a cruise, else
//! `ta = sqrt(|h|/amax)`, `T = 2 ta`); every joint then moves in that `T` with one shared
//! `ta` inside each joint's feasible range
//! `(T - sqrt(T^2 - 4|h|/amax))/2 <= ta <= min(T/2, T - |h|/vmax)` (T grows by 1% steps in the
//! rare case, with different limits per joint, where the ranges do not meet).
//!
//! **Overlap from the limits.** `o_k = min(ta_k, ta_{k+1})` when no joint reverses at point
//! `k + 1` (the deceleration of one segment and the acceleration of the next have opposite
//! signs and cancel, so neither |velocity| nor |acceleration| exceeds the limits); `o_k = 0`
//! where some joint reverses (the two accelerations would add up to twice the limit).
//! A given overlap is checked against the analytic peaks.

use super::{from_accelerations, Limits, LIMIT_TOLERANCE};
use crate::error::{self, Error, Result};
use crate::trajectory::{PiecewisePolynomial, Trajectory};

/// Relative slack (against the total duration) under which two event times are merged.
const EVENT_TOLERANCE: f64 = 1e-12;
/// Growth steps of a shared segment time when the joints' ranges of `ta` do not meet.
const MAX_GROWTH_STEPS: usize = 2000;

/// How much consecutive segments overlap.
#[derive(Debug, Clone, PartialEq)]
pub enum Overlap {
    /// Chosen from the limits (see the module documentation).
    FromLimits,
    /// Given overlaps \[s\], one per intermediate point (`n - 2` values), each in
    /// `[0, min(T_k, T_{k+1})]`.
    Given(Vec<f64>),
}

/// The superposed trapezoids with the numbers that define them.
#[derive(Debug, Clone, PartialEq)]
pub struct OverlappedTrapezoids {
    /// One exact plan per joint (piecewise quadratic, C¹), all on the same breaks.
    pub plans: Vec<PiecewisePolynomial>,
    /// Start time `s_k` of each segment \[s\].
    pub starts: Vec<f64>,
    /// Duration `T_k` of each segment \[s\].
    pub durations: Vec<f64>,
    /// Acceleration time `ta_k` of each segment \[s\].
    pub acceleration_times: Vec<f64>,
    /// Overlap `o_k` at each intermediate point \[s\].
    pub overlaps: Vec<f64>,
}

fn min_time(h: f64, lim: &Limits) -> f64 {
    let h = h.abs();
    if h >= lim.vmax() * lim.vmax() / lim.amax() {
        h / lim.vmax() + lim.vmax() / lim.amax()
    } else {
        2.0 * (h / lim.amax()).sqrt()
    }
}

/// Overlapped trapezoids through the positions `q` of one joint, starting at time 0.
///
/// # Errors
/// As [`overlapped_trapezoids_multi`].
///
/// # Examples
/// ```
/// use soave_traj::interp::{overlapped_trapezoids, Limits, Overlap};
/// use soave_traj::Trajectory;
/// let r = overlapped_trapezoids(&[0.0, 10.0, 30.0], Limits::new(10.0, 20.0)?, &Overlap::FromLimits)?;
/// let p = &r.plans[0];
/// assert!((p.eval(p.end_time()).position - 30.0).abs() < 1e-9);
/// assert!(p.peaks().velocity <= 10.0 * (1.0 + 1e-9));
/// # Ok::<(), soave_traj::Error>(())
/// ```
pub fn overlapped_trapezoids(
    q: &[f64],
    limits: Limits,
    overlap: &Overlap,
) -> Result<OverlappedTrapezoids> {
    overlapped_trapezoids_multi(&[q], &[limits], overlap)
}

/// Overlapped trapezoids for several joints on one clock; `limits` has one entry for all joints
/// or one per joint.
///
/// # Errors
/// [`Error::InvalidInput`] for fewer than 2 points, joints of different lengths, a segment
/// where no joint moves, or overlaps of the wrong count; [`Error::InvalidParameter`] for a
/// non-finite position or an overlap outside its range; [`Error::Infeasible`] when given
/// overlaps make a peak exceed its limit.
pub fn overlapped_trapezoids_multi(
    joints: &[&[f64]],
    limits: &[Limits],
    overlap: &Overlap,
) -> Result<OverlappedTrapezoids> {
    if joints.is_empty() {
        return Err(Error::input("q", "has no joints; at least one is needed"));
    }
    super::timing::check_limits(limits, joints.len())?;
    if limits.len() != 1 && limits.len() != joints.len() {
        return Err(Error::input(
            "limits",
            format!(
                "has {} entries; give 1 or one per joint ({})",
                limits.len(),
                joints.len()
            ),
        ));
    }
    let lim = |j: usize| {
        if limits.len() == 1 {
            &limits[0]
        } else {
            &limits[j]
        }
    };
    let n = joints[0].len();
    for (j, q) in joints.iter().enumerate() {
        let nm = if joints.len() == 1 {
            "q".to_string()
        } else {
            format!("q[joint {j}]")
        };
        error::same_len(&nm, q.len(), "q[joint 0]", n)?;
        error::all_finite(&nm, q)?;
    }
    if n < 2 {
        return Err(Error::input(
            "q",
            format!("has {n} points; overlapped trapezoids need at least 2"),
        ));
    }
    let segs = n - 1;
    let mut durations = vec![0.0; segs];
    let mut tas = vec![0.0; segs];
    for k in 0..segs {
        let h = |j: usize| joints[j][k + 1] - joints[j][k];
        let mut tt = (0..joints.len())
            .map(|j| min_time(h(j), lim(j)))
            .fold(0.0, f64::max);
        super::timing::overflowing_times(&[tt])?;
        if tt == 0.0 {
            return Err(Error::input(
                "q",
                format!(
                    "point {} repeats point {k} for every joint; remove it",
                    k + 1
                ),
            ));
        }
        let mut steps = 0;
        let ta = loop {
            let (mut lo, mut hi) = (0.0f64, 0.5 * tt);
            for j in 0..joints.len() {
                let (hj, l) = (h(j).abs(), lim(j));
                let disc = (tt * tt - 4.0 * hj / l.amax()).max(0.0);
                lo = lo.max(0.5 * (tt - disc.sqrt()));
                hi = hi.min(tt - hj / l.vmax());
            }
            if lo <= hi + EVENT_TOLERANCE * tt {
                break lo.min(hi).max(0.0);
            }
            steps += 1;
            if steps > MAX_GROWTH_STEPS {
                return Err(Error::infeasible(
                    "q",
                    h(0),
                    format!("no shared acceleration time found for segment {k}"),
                ));
            }
            tt *= 1.01;
        };
        durations[k] = tt;
        tas[k] = ta;
    }
    let overlaps: Vec<f64> = match overlap {
        Overlap::FromLimits => (0..segs.saturating_sub(1))
            .map(|k| {
                let reverses = joints
                    .iter()
                    .any(|q| (q[k + 1] - q[k]) * (q[k + 2] - q[k + 1]) < 0.0);
                if reverses {
                    0.0
                } else {
                    tas[k].min(tas[k + 1])
                }
            })
            .collect(),
        Overlap::Given(o) => {
            if o.len() != segs.saturating_sub(1) {
                return Err(Error::input(
                    "overlap",
                    format!(
                        "has {} values; {n} points need {} (one per intermediate point)",
                        o.len(),
                        segs.saturating_sub(1)
                    ),
                ));
            }
            for (k, &x) in o.iter().enumerate() {
                let max = durations[k].min(durations[k + 1]);
                if !(x.is_finite() && x >= 0.0 && x <= max) {
                    return Err(Error::invalid(
                        format!("overlap[{k}]"),
                        x,
                        format!("must be in [0, min(T_{k}, T_{}) = {max}] s", k + 1),
                    ));
                }
            }
            o.clone()
        }
    };
    let mut starts = vec![0.0; segs];
    for k in 1..segs {
        starts[k] = starts[k - 1] + durations[k - 1] - overlaps[k - 1];
    }
    let end = (0..segs)
        .map(|k| starts[k] + durations[k])
        .fold(0.0, f64::max);
    if !end.is_finite() {
        return Err(Error::invalid(
            "q",
            end,
            "the overlapped segments' total time overflows (the displacements are too large for the limits); it must be finite [s]",
        ));
    }
    let slack = EVENT_TOLERANCE * end;
    let mut events: Vec<f64> = Vec::with_capacity(4 * segs);
    for k in 0..segs {
        let s = starts[k];
        events.extend_from_slice(&[s, s + tas[k], s + durations[k] - tas[k], s + durations[k]]);
    }
    events.sort_by(f64::total_cmp);
    let mut breaks: Vec<f64> = Vec::with_capacity(events.len());
    for e in events {
        match breaks.last() {
            Some(&b) if e <= b + slack => {}
            _ => breaks.push(e),
        }
    }
    let nb = breaks.len();
    breaks[nb - 1] = end;
    let pieces = nb - 1;
    let mut plans = Vec::with_capacity(joints.len());
    for (j, q) in joints.iter().enumerate() {
        let mut acc = vec![0.0; pieces];
        for k in 0..segs {
            let h = q[k + 1] - q[k];
            if h == 0.0 {
                continue;
            }
            let a = h / ((durations[k] - tas[k]) * tas[k]);
            let (s, ta, tt) = (starts[k], tas[k], durations[k]);
            let first = breaks.partition_point(|&b| b < s - slack);
            for i in first..pieces {
                let mid = 0.5 * (breaks[i] + breaks[i + 1]);
                if mid > s + tt {
                    break;
                }
                if mid < s + ta {
                    acc[i] += a;
                } else if mid > s + tt - ta {
                    acc[i] -= a;
                }
            }
        }
        let plan = from_accelerations(breaks.clone(), q[0], 0.0, &acc)?;
        let pk = plan.peaks();
        let l = lim(j);
        if pk.velocity > l.vmax() * (1.0 + LIMIT_TOLERANCE) {
            return Err(Error::infeasible(
                "overlap",
                pk.velocity,
                format!(
                    "gives peak |velocity| {} on joint {j}, above vmax = {}",
                    pk.velocity,
                    l.vmax()
                ),
            ));
        }
        if pk.acceleration > l.amax() * (1.0 + LIMIT_TOLERANCE) {
            return Err(Error::infeasible(
                "overlap",
                pk.acceleration,
                format!(
                    "gives peak |acceleration| {} on joint {j}, above amax = {}",
                    pk.acceleration,
                    l.amax()
                ),
            ));
        }
        plans.push(plan);
    }
    Ok(OverlappedTrapezoids {
        plans,
        starts,
        durations,
        acceleration_times: tas,
        overlaps,
    })
}
