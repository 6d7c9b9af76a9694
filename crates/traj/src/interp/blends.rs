//! Linear segments with parabolic blends through via points.
//!
//! The trajectory starts at rest at the first point and stops at the last one, passing near —
//! not through — the intermediate points: straight lines join the points, and at each interior
//! point a parabola (constant acceleration) of duration `tb_k` centred on `t_k` rounds the
//! corner. At the first and last point the blend lies inside the segment, `[t_1, t_1 + tb_1]`
//! and `[t_n - tb_n, t_n]`, so that the motion starts and ends at rest exactly at the points.
//!
//! ```text
//! first segment:  a_1 = sign(q_2 - q_1) |a_1|,  tb_1 = td_1 - sqrt(td_1^2 - 2 (q_2 - q_1)/a_1),
//!                 v_1 = (q_2 - q_1) / (td_1 - tb_1/2)
//! last segment:   a_n = sign(q_{n-1} - q_n) |a_n|, tb_n = td - sqrt(td^2 + 2 (q_n - q_{n-1})/a_n),
//!                 v_{n-1} = (q_n - q_{n-1}) / (td - tb_n/2)
//! inner segments: v_k = (q_{k+1} - q_k) / td_k
//! inner blends:   a_k = sign(v_k - v_{k-1}) |a_k|,  tb_k = (v_k - v_{k-1}) / a_k
//! ```
//!
//! With durations given instead, `a_1 = v_1 / tb_1`, `a_n = -v_{n-1} / tb_n` and
//! `a_k = (v_k - v_{k-1}) / tb_k`. Two points (one segment) give a trapezoid with
//! `v = (T - sqrt(T^2 - 4 c h)) / (2c)`, `c = 1/(2|a_1|) + 1/(2|a_2|)` from accelerations, or
//! `v = h / (T - tb_1/2 - tb_2/2)` from durations.
//!
//! # References
//! J. J. Craig, "Introduction to Robotics", §7.3; lecture Part II, "linear segments with
//! parabolic blends".

use super::{check_points, from_accelerations, Limits, LIMIT_TOLERANCE};
use crate::error::{self, Error, Result};
use crate::trajectory::PiecewisePolynomial;

/// Relative slack (against the total duration) within which two blend windows that touch are
/// taken to meet exactly, rather than overlap by a rounding error.
const WINDOW_TOLERANCE: f64 = 1e-12;

/// How the blends are set: one value per point.
#[derive(Debug, Clone, PartialEq)]
pub enum BlendSpec {
    /// Blend durations `tb_k > 0` \[s\].
    Durations(Vec<f64>),
    /// Blend acceleration magnitudes `|a_k| > 0` \[unit/s²\]; the sign follows the motion.
    Accelerations(Vec<f64>),
}

/// Linear segments with parabolic blends, with the numbers that define them.
#[derive(Debug, Clone, PartialEq)]
pub struct Blends {
    /// The exact plan (piecewise quadratic, C¹).
    pub plan: PiecewisePolynomial,
    /// Blend window `[start, end]` of each point \[s\]; empty (start = end) where no blend is
    /// needed (no change of velocity).
    pub windows: Vec<(f64, f64)>,
    /// Signed blend acceleration of each point.
    pub accelerations: Vec<f64>,
    /// Velocity of each linear segment (`n - 1` of them).
    pub velocities: Vec<f64>,
}

fn name(spec: &BlendSpec) -> &'static str {
    match spec {
        BlendSpec::Durations(_) => "blend_duration",
        BlendSpec::Accelerations(_) => "blend_acceleration",
    }
}

/// Linear segments with parabolic blends through via points `(t, q)`; `limits`, when given,
/// are checked on the result (the peaks are the segment velocities and blend accelerations).
///
/// # Errors
/// [`Error::InvalidInput`] for fewer than 2 points, mismatched lengths or non-increasing
/// times; [`Error::InvalidParameter`] for a non-finite number or a blend value that is not
/// positive; [`Error::Infeasible`] when an acceleration is too small for its segment, blend
/// windows overlap or leave the interval, or a limit is exceeded.
///
/// # Examples
/// ```
/// use soave_traj::interp::{parabolic_blends, BlendSpec};
/// use soave_traj::Trajectory;
/// let b = parabolic_blends(&[0.0, 2.0, 4.0], &[0.0, 10.0, 0.0], &BlendSpec::Accelerations(vec![50.0; 3]), None)?;
/// assert!((b.plan.eval(4.0).position).abs() < 1e-12);
/// assert!(b.plan.eval(2.0).position < 10.0); // passes near the via point
/// # Ok::<(), soave_traj::Error>(())
/// ```
pub fn parabolic_blends(
    t: &[f64],
    q: &[f64],
    spec: &BlendSpec,
    limits: Option<&Limits>,
) -> Result<Blends> {
    check_points(t, q, 2, "linear segments with parabolic blends")?;
    let n = t.len();
    let label = name(spec);
    let values = match spec {
        BlendSpec::Durations(v) | BlendSpec::Accelerations(v) => v,
    };
    error::same_len(label, values.len(), "t", n)?;
    for (k, &x) in values.iter().enumerate() {
        error::positive(&format!("{label}[{k}]"), x)?;
    }
    let td: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let mut vel = vec![0.0; n - 1];
    let mut acc = vec![0.0; n];
    let mut tb = vec![0.0; n];
    if n == 2 {
        let (h, tt) = (q[1] - q[0], td[0]);
        let v = match spec {
            BlendSpec::Durations(d) => {
                let lin = tt - 0.5 * (d[0] + d[1]);
                if d[0] + d[1] > tt * (1.0 + WINDOW_TOLERANCE) {
                    return Err(Error::infeasible(
                        "blend_duration[0] + blend_duration[1]",
                        d[0] + d[1],
                        format!("must be <= the segment duration {tt} s"),
                    ));
                }
                h / lin
            }
            BlendSpec::Accelerations(a) => {
                let c = 0.5 / a[0] + 0.5 / a[1];
                let disc = tt * tt - 4.0 * c * h.abs();
                if disc < 0.0 {
                    return Err(Error::infeasible(
                        "blend_acceleration[0]",
                        a[0],
                        format!(
                            "too small for h = {h} in T = {tt} s: need 1/(2|a_1|) + 1/(2|a_2|) <= T^2/(4|h|) = {}",
                            tt * tt / (4.0 * h.abs())
                        ),
                    ));
                }
                h.signum() * (tt - disc.sqrt()) / (2.0 * c)
            }
        };
        vel[0] = v;
        match spec {
            BlendSpec::Durations(d) => {
                tb = d.clone();
                acc = vec![v / d[0], -v / d[1]];
            }
            BlendSpec::Accelerations(a) => {
                acc = vec![v.signum() * a[0], -v.signum() * a[1]];
                tb = vec![
                    if v == 0.0 { 0.0 } else { v / acc[0] },
                    if v == 0.0 { 0.0 } else { -v / acc[1] },
                ];
            }
        }
    } else {
        // First segment.
        let h0 = q[1] - q[0];
        match spec {
            BlendSpec::Accelerations(a) => {
                if h0 != 0.0 {
                    let a0 = h0.signum() * a[0];
                    let disc = td[0] * td[0] - 2.0 * h0 / a0;
                    if disc < 0.0 {
                        return Err(Error::infeasible(
                            "blend_acceleration[0]",
                            a[0],
                            format!(
                                "must be >= 2|q[1] - q[0]|/(t[1] - t[0])^2 = {}",
                                2.0 * h0.abs() / (td[0] * td[0])
                            ),
                        ));
                    }
                    tb[0] = td[0] - disc.sqrt();
                    acc[0] = a0;
                }
                vel[0] = h0 / (td[0] - 0.5 * tb[0]);
            }
            BlendSpec::Durations(d) => {
                if d[0] > td[0] {
                    return Err(Error::infeasible(
                        "blend_duration[0]",
                        d[0],
                        format!("must be <= t[1] - t[0] = {}", td[0]),
                    ));
                }
                tb[0] = d[0];
                vel[0] = h0 / (td[0] - 0.5 * tb[0]);
                acc[0] = vel[0] / tb[0];
            }
        }
        // Last segment.
        let l = n - 2;
        let hl = q[n - 1] - q[n - 2];
        match spec {
            BlendSpec::Accelerations(a) => {
                if hl != 0.0 {
                    let al = -hl.signum() * a[n - 1];
                    let disc = td[l] * td[l] + 2.0 * hl / al;
                    if disc < 0.0 {
                        return Err(Error::infeasible(
                            format!("blend_acceleration[{}]", n - 1),
                            a[n - 1],
                            format!(
                                "must be >= 2|q[{}] - q[{}]|/(t[{}] - t[{}])^2 = {}",
                                n - 1,
                                n - 2,
                                n - 1,
                                n - 2,
                                2.0 * hl.abs() / (td[l] * td[l])
                            ),
                        ));
                    }
                    tb[n - 1] = td[l] - disc.sqrt();
                    acc[n - 1] = al;
                }
                vel[l] = hl / (td[l] - 0.5 * tb[n - 1]);
            }
            BlendSpec::Durations(d) => {
                if d[n - 1] > td[l] {
                    return Err(Error::infeasible(
                        format!("blend_duration[{}]", n - 1),
                        d[n - 1],
                        format!("must be <= t[{}] - t[{}] = {}", n - 1, n - 2, td[l]),
                    ));
                }
                tb[n - 1] = d[n - 1];
                vel[l] = hl / (td[l] - 0.5 * tb[n - 1]);
                acc[n - 1] = -vel[l] / tb[n - 1];
            }
        }
        for k in 1..l {
            vel[k] = (q[k + 1] - q[k]) / td[k];
        }
        // Inner blends.
        for k in 1..n - 1 {
            let dv = vel[k] - vel[k - 1];
            match spec {
                BlendSpec::Accelerations(a) => {
                    if dv != 0.0 {
                        acc[k] = dv.signum() * a[k];
                        tb[k] = dv / acc[k];
                    }
                }
                BlendSpec::Durations(d) => {
                    tb[k] = d[k];
                    acc[k] = dv / d[k];
                }
            }
        }
    }
    // Windows, checked for overlap.
    let windows: Vec<(f64, f64)> = (0..n)
        .map(|k| {
            if k == 0 {
                (t[0], t[0] + tb[0])
            } else if k == n - 1 {
                (t[k] - tb[k], t[k])
            } else {
                (t[k] - 0.5 * tb[k], t[k] + 0.5 * tb[k])
            }
        })
        .collect();
    let slack = WINDOW_TOLERANCE * (t[n - 1] - t[0]);
    for k in 0..n - 1 {
        let gap = windows[k + 1].0 - windows[k].1;
        if gap < -slack {
            return Err(Error::infeasible(
                format!("{label}[{}]", k + 1),
                values[k + 1],
                format!(
                    "the blends at points {k} and {} overlap by {} s (window {:?} and {:?}); {}",
                    k + 1,
                    -gap,
                    windows[k],
                    windows[k + 1],
                    match spec {
                        BlendSpec::Durations(_) => "shorten them",
                        BlendSpec::Accelerations(_) => "raise the accelerations",
                    }
                ),
            ));
        }
    }
    if let Some(lim) = limits {
        for (k, &v) in vel.iter().enumerate() {
            if v.abs() > lim.vmax() * (1.0 + LIMIT_TOLERANCE) {
                return Err(Error::infeasible(
                    format!("velocity of segment {k}"),
                    v,
                    format!("|v| must be <= vmax = {}", lim.vmax()),
                ));
            }
        }
        for (k, &a) in acc.iter().enumerate() {
            if a.abs() > lim.amax() * (1.0 + LIMIT_TOLERANCE) {
                return Err(Error::infeasible(
                    format!("acceleration of blend {k}"),
                    a,
                    format!("|a| must be <= amax = {}", lim.amax()),
                ));
            }
        }
    }
    // Pieces: blend, line, blend, ... skipping empty ones.
    let mut breaks = vec![t[0]];
    let mut pieces_acc = Vec::with_capacity(2 * n);
    for (k, &(ws, we)) in windows.iter().enumerate() {
        let last = *breaks.last().expect("starts with t[0]");
        if ws > last + slack {
            breaks.push(ws);
            pieces_acc.push(0.0);
        }
        let last = *breaks.last().expect("non-empty");
        if we > last + slack {
            breaks.push(we);
            pieces_acc.push(acc[k]);
        }
    }
    // The last window ends exactly at t[n-1]; make the last break the exact end.
    let nb = breaks.len();
    breaks[nb - 1] = t[n - 1];
    let plan = from_accelerations(breaks, q[0], 0.0, &pieces_acc)?;
    Ok(Blends {
        plan,
        windows,
        accelerations: acc,
        velocities: vel,
    })
}
