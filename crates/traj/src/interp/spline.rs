//! Cubic splines: C² piecewise cubics through the points, in O(n).
//!
//! The unknowns are the velocities `v_k` at the points (the lecture reports them); continuity
//! of the acceleration at every interior point gives one row of a tridiagonal system
//!
//! ```text
//! h_k v_{k-1} + 2 (h_{k-1} + h_k) v_k + h_{k-1} v_{k+1} = 3 (h_{k-1} s_k + h_k s_{k-1})
//! h_k = t_{k+1} - t_k,  s_k = (q_{k+1} - q_k) / h_k
//! ```
//!
//! closed by the end conditions of [`SplineEnds`]. It is solved by the Thomas algorithm (no
//! pivoting is needed: the matrix is strictly diagonally dominant), or, for a periodic spline,
//! by the Thomas algorithm with a Sherman–Morrison correction for the two corner entries.
//!
//! A million points is routine, so the non-periodic builds are tuned for it:
//! - one joint (`spline_one`): two passes over the points, the forward values kept in the
//!   result's own storage, the pivots from the leading minors so that no division sits on the
//!   chain from one point to the next; beyond 65536 pieces (`spline_one_ranges`) the same
//!   sweep runs over ranges that threads share, each converging from a guess like the blocks
//!   below;
//! - several joints on one grid (`spline_open_shared`): one elimination for all, solved in
//!   blocks that stay in the cache and converge from a guess over an overlap (exact to
//!   rounding, see there), so that each coefficient is written once; long splines split their
//!   blocks across threads ([`crate::parallel`]) with results that do not depend on how many;
//! - large results are written once, never zeroed first (`soave_alloc::written`);
//! - every joint's plan holds the same breaks (one shared copy), which lets the evaluation find
//!   each sample's piece once for all joints.
//!
//! Periodic joints on one time grid share one elimination ([`cubic_spline_multi`]).

use super::{check_points, check_times, hermite_coefficients};
use crate::error::{self, Error, Result};
use crate::trajectory::PiecewisePolynomial;
use std::sync::Arc;

/// Relative tolerance (against the largest |q|) within which a periodic spline's first and last
/// positions count as equal.
const PERIODIC_TOLERANCE: f64 = 1e-12;

/// End conditions of a cubic spline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SplineEnds {
    /// Given velocities at the first and last point (the lecture's default: both zero).
    Clamped {
        /// Velocity at the first point.
        start: f64,
        /// Velocity at the last point.
        end: f64,
    },
    /// Zero acceleration at both ends.
    Natural,
    /// Given accelerations at the first and last point.
    Acceleration {
        /// Acceleration at the first point.
        start: f64,
        /// Acceleration at the last point.
        end: f64,
    },
    /// Velocity and acceleration at the last point equal those at the first; needs
    /// `q_first == q_last`.
    Periodic,
}

impl Default for SplineEnds {
    fn default() -> Self {
        SplineEnds::Clamped {
            start: 0.0,
            end: 0.0,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Clamped,
    Acceleration,
    Periodic,
}

fn kind_of(e: &SplineEnds) -> Kind {
    match e {
        SplineEnds::Clamped { .. } => Kind::Clamped,
        SplineEnds::Natural | SplineEnds::Acceleration { .. } => Kind::Acceleration,
        SplineEnds::Periodic => Kind::Periodic,
    }
}

/// The elimination of a periodic spline's cyclic system, for one time grid: the unknowns are
/// `v_0..v_{m-1}` with `m = n - 1` (`v_{n-1} = v_0`), and the two corner entries are handled by
/// a Sherman–Morrison correction of the tridiagonal part.
struct Factor {
    /// Modified super-diagonal c'_k of the forward sweep.
    cp: Vec<f64>,
    /// Reciprocal pivots 1 / (b_k - a_k c'_{k-1}).
    w: Vec<f64>,
    /// The Sherman–Morrison vector z (A' z = u) and the constants.
    z: Vec<f64>,
    gamma: f64,
    beta: f64,
}

/// Sub-, main and super-diagonal entries of row `k` of the cyclic system (row 0 wraps to the
/// last piece).
#[inline]
fn row(t: &[f64], k: usize) -> (f64, f64, f64) {
    let n = t.len();
    let h = |i: usize| t[i + 1] - t[i];
    let hp = if k == 0 { h(n - 2) } else { h(k - 1) };
    let hk = h(k);
    (hk, 2.0 * (hp + hk), hp)
}

impl Factor {
    fn new(t: &[f64]) -> Self {
        let m = t.len() - 1;
        let mut cp = vec![0.0; m];
        let mut w = vec![0.0; m];
        // A' = A with b_0 -= gamma, b_{m-1} -= alpha beta / gamma, where beta is the top-right
        // entry (row 0, column m-1) and alpha the bottom-left (row m-1, column 0).
        let (beta, b0, _) = row(t, 0);
        let (_, _, alpha) = row(t, m - 1);
        let gamma = -b0;
        let mut prev_cp = 0.0;
        for k in 0..m {
            let (a, mut b, c) = row(t, k);
            let a = if k == 0 { 0.0 } else { a };
            let c = if k == m - 1 { 0.0 } else { c };
            if k == 0 {
                b -= gamma;
            }
            if k == m - 1 {
                b -= alpha * beta / gamma;
            }
            let inv = 1.0 / (b - a * prev_cp);
            w[k] = inv;
            cp[k] = c * inv;
            prev_cp = cp[k];
        }
        let mut f = Factor {
            cp,
            w,
            z: Vec::new(),
            gamma,
            beta,
        };
        let mut u = vec![0.0; m];
        u[0] = gamma;
        u[m - 1] += alpha;
        f.solve_modified(t, &mut u);
        f.z = u;
        f
    }

    /// Solves the modified tridiagonal system in place: `d` holds the right-hand side on entry
    /// and the solution on exit.
    fn solve_modified(&self, t: &[f64], d: &mut [f64]) {
        let m = d.len();
        let mut prev = 0.0;
        for (k, (dk, wk)) in d.iter_mut().zip(&self.w).enumerate() {
            let a = if k == 0 { 0.0 } else { row(t, k).0 };
            *dk = (*dk - a * prev) * wk;
            prev = *dk;
        }
        for k in (0..m - 1).rev() {
            d[k] -= self.cp[k] * d[k + 1];
        }
    }

    /// Knot velocities for positions `q`.
    fn solve(&self, t: &[f64], q: &[f64]) -> Vec<f64> {
        let n = t.len();
        let m = n - 1;
        let mut d = vec![0.0; n];
        let slope = |i: usize| (q[i + 1] - q[i]) / (t[i + 1] - t[i]);
        for k in 1..n - 1 {
            let (hp, hk) = (t[k] - t[k - 1], t[k + 1] - t[k]);
            d[k] = 3.0 * (hp * slope(k) + hk * slope(k - 1));
        }
        let (hp, hk) = (t[n - 1] - t[n - 2], t[1] - t[0]);
        d[0] = 3.0 * (hp * slope(0) + hk * slope(n - 2));
        let x = &mut d[..m];
        self.solve_modified(t, x);
        let (g, b) = (self.gamma, self.beta);
        let factor = (x[0] + b * x[m - 1] / g) / (1.0 + self.z[0] + b * self.z[m - 1] / g);
        for (xi, zi) in x.iter_mut().zip(&self.z) {
            *xi -= factor * zi;
        }
        d[n - 1] = d[0];
        d
    }
}

/// The whole interval within f64 (each step may be while the span is not).
fn check_span(t: &[f64]) -> Result<()> {
    let (first, last) = (t[0], t[t.len() - 1]);
    if (last - first).is_finite() {
        return Ok(());
    }
    Err(Error::input(
        "t",
        format!("the times of a cubic spline span from {first} to {last}, a duration beyond the range of f64"),
    ))
}

fn check_ends(t: &[f64], q: &[f64], ends: &SplineEnds, joint: Option<usize>) -> Result<()> {
    let label = |s: &str| match joint {
        Some(j) => format!("{s}[joint {j}]"),
        None => s.to_string(),
    };
    match *ends {
        SplineEnds::Clamped { start, end } => {
            error::finite(&label("start_velocity"), start)?;
            error::finite(&label("end_velocity"), end)?;
        }
        SplineEnds::Acceleration { start, end } => {
            error::finite(&label("start_acceleration"), start)?;
            error::finite(&label("end_acceleration"), end)?;
        }
        SplineEnds::Natural => {}
        SplineEnds::Periodic => {
            let n = q.len();
            if n < 3 {
                return Err(Error::input(
                    "t",
                    format!("has {n} points; a periodic spline needs at least 3"),
                ));
            }
            let scale = q
                .iter()
                .fold(0.0f64, |s, x| s.max(x.abs()))
                .max(f64::MIN_POSITIVE);
            if (q[n - 1] - q[0]).abs() > PERIODIC_TOLERANCE * scale {
                return Err(Error::invalid(
                    label(&format!("q[{}]", n - 1)),
                    q[n - 1],
                    format!(
                        "a periodic spline needs the last position equal to the first, q[0] = {}",
                        q[0]
                    ),
                ));
            }
            let _ = t;
        }
    }
    Ok(())
}

/// The velocities at the points of the cubic spline through `(t, q)` with end conditions `ends`.
///
/// # Errors
/// As [`cubic_spline`].
pub fn knot_velocities(t: &[f64], q: &[f64], ends: SplineEnds) -> Result<Vec<f64>> {
    check_points(t, q, 2, "a cubic spline")?;
    check_ends(t, q, &ends, None)?;
    if ends == SplineEnds::Periodic {
        return Ok(Factor::new(t).solve(t, q));
    }
    // The spline's pieces start at the velocities; the last is the end of the last piece.
    let c = cubic_spline(t, q, ends)?.coefficients().to_vec();
    let h = t[t.len() - 1] - t[t.len() - 2];
    let last = &c[c.len() - 4..];
    let end = match ends {
        SplineEnds::Clamped { end, .. } => end,
        _ => last[1] + h * (2.0 * last[2] + 3.0 * h * last[3]),
    };
    Ok(c.chunks_exact(4).map(|p| p[1]).chain([end]).collect())
}

/// The cubic spline through `(t, q)`: C², minimum curvature, with end conditions `ends`.
///
/// # Errors
/// [`Error::InvalidInput`] for fewer than 2 points (3 for periodic), mismatched lengths or
/// non-increasing times; [`Error::InvalidParameter`] for a non-finite number or a periodic
/// spline whose last position differs from its first.
///
/// # Examples
/// ```
/// use soave_traj::interp::{cubic_spline, SplineEnds};
/// use soave_traj::Trajectory;
/// let t = [0.0, 2.0, 4.0, 8.0, 10.0];
/// let p = cubic_spline(&t, &[10.0, 20.0, 0.0, 30.0, 40.0], SplineEnds::default())?;
/// assert!((p.eval(1.0).position - 15.4833984375).abs() < 1e-12);
/// # Ok::<(), soave_traj::Error>(())
/// ```
///
/// # References
/// Lecture Part II, "cubic splines"; Biagiotti and Melchiorri §4.4.
pub fn cubic_spline(t: &[f64], q: &[f64], ends: SplineEnds) -> Result<PiecewisePolynomial> {
    check_points(t, q, 2, "a cubic spline")?;
    Ok(cubic_spline_multi(t, &[q], &[ends])?
        .pop()
        .expect("one joint in, one plan out"))
}

/// Cubic splines of several joints on one time grid; `ends` has one entry per joint or a
/// single entry for all. Periodic joints share one elimination.
///
/// # Errors
/// As [`cubic_spline`], naming the joint; [`Error::InvalidInput`] for no joints or an `ends`
/// of the wrong length.
pub fn cubic_spline_multi(
    t: &[f64],
    joints: &[&[f64]],
    ends: &[SplineEnds],
) -> Result<Vec<PiecewisePolynomial>> {
    if joints.is_empty() {
        return Err(Error::input("q", "has no joints; at least one is needed"));
    }
    if ends.len() != 1 && ends.len() != joints.len() {
        return Err(Error::input(
            "ends",
            format!(
                "has {} entries; give 1 (for all joints) or one per joint ({})",
                ends.len(),
                joints.len()
            ),
        ));
    }
    check_times(t, 2, "a cubic spline")?;
    check_span(t)?;
    let end_of = |j: usize| if ends.len() == 1 { ends[0] } else { ends[j] };
    for (j, q) in joints.iter().enumerate() {
        let name = if joints.len() == 1 {
            "q".to_string()
        } else {
            format!("q[joint {j}]")
        };
        error::same_len(&name, q.len(), "t", t.len())?;
        error::all_finite(&name, q)?;
        check_ends(t, q, &end_of(j), (joints.len() > 1).then_some(j))?;
    }
    // All joints with the same non-periodic kind: one shared elimination, joints interleaved.
    let kind0 = kind_of(&end_of(0));
    if joints.len() > 1
        && kind0 != Kind::Periodic
        && (0..joints.len()).all(|j| kind_of(&end_of(j)) == kind0)
    {
        let e: Vec<SplineEnds> = (0..joints.len()).map(end_of).collect();
        return spline_open_shared(t, &Arc::from(t), Points::Columns(joints), &e);
    }
    // Otherwise joint by joint, still on one shared copy of the breaks.
    let breaks: Arc<[f64]> = Arc::from(t);
    let mut factor: Option<Factor> = None;
    let mut out = Vec::with_capacity(joints.len());
    for (j, q) in joints.iter().enumerate() {
        let e = end_of(j);
        if e == SplineEnds::Periodic {
            let v = factor.get_or_insert_with(|| Factor::new(t)).solve(t, q);
            // The other ends check their pieces' bounds as they write them; these, here.
            let p = super::bounded(pieces(t, &breaks, q, &v), "a cubic spline");
            out.push(p.map_err(|e| if j == 0 { e } else { e.for_joint(j) })?);
            continue;
        }
        // The sequential sweep: for one joint it is faster than the blocks, even on several
        // threads (the blocks' forward sweep has a latency chain of its own).
        let one = if t.len() - 1 > ONE_RANGE {
            spline_one_ranges(t, &breaks, q, &e)
        } else {
            spline_one(t, &breaks, q, &e)
        };
        out.push(one.ok_or_else(|| overflow(t, |k| q[k].abs()))?);
    }
    Ok(out)
}

fn pieces(t: &[f64], breaks: &Arc<[f64]>, q: &[f64], v: &[f64]) -> PiecewisePolynomial {
    let n = t.len();
    let mut coeffs = vec![0.0; 4 * (n - 1)];
    for (k, c) in coeffs.chunks_exact_mut(4).enumerate() {
        c.copy_from_slice(&hermite_coefficients(
            q[k],
            q[k + 1],
            v[k],
            v[k + 1],
            t[k + 1] - t[k],
        ));
    }
    PiecewisePolynomial::shared_unchecked(Arc::clone(breaks), 4, coeffs)
}

/// Bounds outside which the determinant recurrence of [`spline_one`] is rescaled.
const THETA_MIN: f64 = 1.0e-150;
const THETA_MAX: f64 = 1.0e150;

/// The power of two nearest `1 / x` from above in magnitude's exponent (`x` normal): scaling
/// by it changes only the exponent, so it is exact. 1 for zero, subnormal or non-finite `x`.
#[cold]
fn exact_inverse_scale(x: f64) -> f64 {
    let e = (x.to_bits() >> 52) & 0x7ff;
    if e == 0 || e == 0x7ff {
        1.0
    } else {
        f64::from_bits((2046 - e) << 52)
    }
}

/// One non-periodic spline, as [`spline_open_shared`] with one joint, but with the pivots of
/// the elimination taken from the leading principal minors `theta_k` of the matrix, which obey
/// `theta_k = b_k theta_{k-1} - a_k c_{k-1} theta_{k-2}`: pivot `p_k = theta_k / theta_{k-1}`.
/// The usual recurrence `p_k = b_k - a_k c_{k-1} / p_{k-1}` puts a division on the chain from
/// one point to the next (some 25 cycles a point); this one has a multiply and a subtract on it
/// and the division beside it, about three times faster. It is as accurate: `theta` is the
/// dominant solution of its recurrence (the matrix is diagonally dominant, `p_k > 1.5 h_k`), so
/// a rounding error in it moves `theta_k` and `theta_{k-1}` together and leaves their ratio
/// alone. `theta` is rescaled by an exact power of two when it leaves [1e-150, 1e150].
///
/// Returns `None` where it overflowed (time steps beyond about 1e±150 s, or positions near the
/// largest float); [`overflow`] says which.
fn spline_one(
    t: &[f64],
    breaks: &Arc<[f64]>,
    q: &[f64],
    ends: &SplineEnds,
) -> Option<PiecewisePolynomial> {
    let n = t.len();
    let (b0, c0, r0, a_l, b_l, r_l) = end_rows(t, q, ends);
    // The forward sweep as one `extend` over a range: it writes each piece's slots once,
    // without zeroing the storage first and without a capacity check (or a call) in the loop,
    // so that the sweep keeps its values in registers.
    let mut c: Vec<[f64; 4]> = Vec::with_capacity(n - 1);
    let w0 = 1.0 / b0;
    let h0 = t[1] - t[0];
    c.push([q[0], r0 * w0, c0 * w0, 1.0 / h0]);
    // State: theta_{k-2}, theta_{k-1}, c_{k-1}, h_{k-1}, s_{k-1}, d'_{k-1}.
    let mut st = (1.0, b0, c0, h0, (q[1] - q[0]) / h0, r0 * w0);
    c.extend(
        t[1..]
            .windows(2)
            .zip(q[1..].windows(2))
            .map(move |(tk, qk)| {
                let (next, slot) = forward_row(st, (tk[0], tk[1]), (qk[0], qk[1]));
                st = next;
                slot
            }),
    );
    let [_, dp, cp, _] = c[n - 2];
    let v1 = (r_l - a_l * dp) / (b_l - a_l * cp);
    let sums = back_substitute(&mut c, &q[1..], v1);
    let c = c.into_flattened();
    all_bounded(t, &c, sums)
        .then(|| PiecewisePolynomial::shared_unchecked(Arc::clone(breaks), 4, c))
}

/// The sum of bounds on |position|, |velocity|, |acceleration| and |jerk| of the cubic `c`
/// over a piece of length `l`, the one `crate::trajectory::unbounded_piece` takes (same
/// operations, so the same verdict): finite exactly when the piece stays within f64.
///
/// It only adds and multiplies non-negative numbers, and rounding is monotone, so it does not
/// decrease when any `|c_i|` or `l` grows: given for each power the sum of `|c_i|` over all the
/// pieces of a spline and the whole span of its times, it bounds every piece's bound. Finite
/// there, every piece stays within f64; [`all_bounded`] tests the pieces one by one only when
/// it is not.
#[inline(always)]
fn piece_bound(c: &[f64; 4], l: f64) -> f64 {
    let (a0, a1, a2, a3) = (c[0].abs(), c[1].abs(), c[2].abs(), c[3].abs());
    let l = l.abs();
    let b3 = 6.0 * a3;
    let b2 = 2.0 * a2 + b3 * l;
    let b1 = a1 + l * (2.0 * a2 + 3.0 * a3 * l);
    let b0 = a0 + l * (a1 + l * (a2 + l * a3));
    b0 + b1 + b2 + b3
}

/// Adds `|c_i|` to `sums[i]`: four additions a piece, off the sweeps' chains, where the bound of
/// each piece ([`piece_bound`]) took some twenty operations. A sum of non-negative numbers is at
/// least each of them, infinite where one is and NaN where one is.
#[inline(always)]
fn add_abs(sums: &mut [f64; 4], c: &[f64; 4]) {
    for (s, x) in sums.iter_mut().zip(c) {
        *s += x.abs();
    }
}

/// Whether every piece of the cubics `coeffs` on the breaks `t` stays within f64, given
/// `sums`, the sums of their coefficients' absolute values ([`add_abs`]): one bound from the
/// sums and the span of `t` (no piece is longer) decides for all the pieces (see
/// [`piece_bound`]); only where that bound is not finite, which takes numbers near the limits
/// of f64, are the pieces tested one by one, with the verdict of
/// `crate::trajectory::unbounded_piece`.
fn all_bounded(t: &[f64], coeffs: &[f64], sums: [f64; 4]) -> bool {
    piece_bound(&sums, t[t.len() - 1] - t[0]).is_finite()
        || crate::trajectory::unbounded_piece(t, 4, coeffs).is_none()
}

/// The back substitution of [`spline_one`]'s sweep over `slots` (`[q_k, d'_k, c'_k, 1/h_k]`
/// of the forward sweep, turned into the pieces' coefficients in place), from `v1`, the
/// velocity at the point after the last slot; `q_next[k]` is the position after slot `k`.
/// The sums of the coefficients' absolute values, per power ([`add_abs`]).
#[inline(always)]
fn back_substitute(slots: &mut [[f64; 4]], q_next: &[f64], mut v1: f64) -> [f64; 4] {
    let mut sums = [0.0; 4];
    for (slot, &qk1) in slots.iter_mut().zip(q_next).rev() {
        let (qk, dpk, cpk, ih) = (slot[0], slot[1], slot[2], slot[3]);
        let v0 = dpk - cpk * v1;
        let s = (qk1 - qk) * ih;
        let a = (3.0 * s - 2.0 * v0 - v1) * ih;
        let b = (v0 + v1 - 2.0 * s) * ih * ih;
        slot[1] = v0;
        slot[2] = a;
        slot[3] = b;
        add_abs(&mut sums, slot);
        v1 = v0;
    }
    sums
}

/// Pieces per range of [`spline_one_ranges`].
const ONE_RANGE: usize = 1 << 16;

/// [`spline_one`] for long splines, in ranges of [`ONE_RANGE`] pieces that threads share:
/// each range is swept as in [`spline_one`] from [`WARM`] points before it (from a guess, as
/// the blocks of [`spline_open_shared`] start) to [`WARM`] points after it, and written once
/// into its part of one vector. Exact to rounding for the reason the blocks are (see
/// [`spline_open_shared`]). The ranges do not depend on the number of threads, nor do the
/// numbers.
fn spline_one_ranges(
    t: &[f64],
    breaks: &Arc<[f64]>,
    q: &[f64],
    ends: &SplineEnds,
) -> Option<PiecewisePolynomial> {
    let pieces = t.len() - 1;
    let rows = end_rows(t, q, ends);
    let ranges = pieces.div_ceil(ONE_RANGE);
    // A range is about half a millisecond of work, well above the cost of a thread, but a
    // thread for a short last range is not (70000 pieces: 0.46 ms on one thread, 0.50 on two;
    // 1e5: 0.66 and 0.53 ms): a thread per range, the ranges counted to the nearest.
    let threads = crate::parallel::threads()
        .min((pieces + ONE_RANGE / 2) / ONE_RANGE)
        .max(1);
    let b: Vec<usize> = crate::parallel::bounds(ranges, threads)
        .into_iter()
        .map(|r| (r * ONE_RANGE).min(pieces))
        .collect();
    let run = move |lo: usize, hi: usize, mut part: soave_alloc::Tail<'_, [f64; 4]>| {
        (lo..hi).step_by(ONE_RANGE).fold([0.0; 4], |sums, s| {
            let e = (s + ONE_RANGE).min(hi);
            add_sums(
                sums,
                spline_one_range(t, q, rows, s, e, part.split_off(e - s)),
            )
        })
    };
    let (c, sums) = soave_alloc::written(pieces, |mut tail| {
        let parts: Vec<_> = (0..threads)
            .map(|r| tail.split_off(b[r + 1] - b[r]))
            .collect();
        crate::parallel::run_parts(parts, |r, part| run(b[r], b[r + 1], part))
            .into_iter()
            .fold([0.0; 4], add_sums)
    });
    let c = c.into_flattened();
    all_bounded(t, &c, sums)
        .then(|| PiecewisePolynomial::shared_unchecked(Arc::clone(breaks), 4, c))
}

/// The sums of two sets of pieces ([`add_abs`]).
fn add_sums(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]]
}

/// The state of [`spline_one`]'s forward sweep after a row.
type Sweep = (f64, f64, f64, f64, f64, f64);

/// One row of [`spline_one`]'s forward sweep, for the piece from `(t_k, q_k)` to
/// `(t_{k+1}, q_{k+1})`: from the state after row `k - 1` (theta_{k-2}, theta_{k-1}, c_{k-1},
/// h_{k-1}, s_{k-1}, d'_{k-1}), the state after row `k` and row `k`'s slot
/// `[q_k, d'_k, c'_k, 1/h_k]`.
#[inline(always)]
fn forward_row(st: Sweep, (t0, t1): (f64, f64), (q0, q1): (f64, f64)) -> (Sweep, [f64; 4]) {
    let (th_pp, mut th_p, c_prev, h_prev, s_prev, dp) = st;
    let h = t1 - t0;
    let ih = 1.0 / h;
    let sk = (q1 - q0) * ih;
    let mut th = 2.0 * (h_prev + h) * th_p - (h * c_prev) * th_pp;
    if !(THETA_MIN..=THETA_MAX).contains(&th.abs()) {
        let sc = exact_inverse_scale(th);
        th *= sc;
        th_p *= sc;
    }
    let w = th_p / th;
    let cp = h_prev * w;
    let dpk = 3.0 * (h_prev * sk + h * s_prev) * w - (h * w) * dp;
    ((th_p, th, h_prev, h, sk, dpk), [q0, dpk, cp, ih])
}

/// Pieces `lo..hi` of [`spline_one_ranges`] into `out`; the sums of their coefficients'
/// absolute values ([`add_abs`]).
fn spline_one_range(
    t: &[f64],
    q: &[f64],
    (b0, c0, r0, a_l, b_l, r_l): (f64, f64, f64, f64, f64, f64),
    lo: usize,
    hi: usize,
    mut out: soave_alloc::Tail<'_, [f64; 4]>,
) -> [f64; 4] {
    let n = t.len();
    let k0 = lo.saturating_sub(WARM);
    // The back substitution starts at v_{k1}: exact at the last point, else guessed.
    let k1 = (hi + WARM).min(n - 1);
    // Forward rows through kf (the last row apart, which closes the system).
    let kf = if k1 == n - 1 { n - 2 } else { k1 };
    let h0 = t[k0 + 1] - t[k0];
    let s0 = (q[k0 + 1] - q[k0]) / h0;
    // State after row k: theta_{k-1}, theta_k, c_k, h_k, s_k, d'_k; and row k's slot.
    let (mut st, first) = if k0 == 0 {
        let w0 = 1.0 / b0;
        (
            (1.0, b0, c0, h0, s0, r0 * w0),
            [q[0], r0 * w0, c0 * w0, 1.0 / h0],
        )
    } else {
        // c'_{k0} = 1/4 (theta_{k0-1} / theta_{k0} = c'_{k0} / c_{k0}) and d'_{k0} = 0, as
        // the blocks guess.
        let hp = t[k0] - t[k0 - 1];
        ((0.25, hp, hp, h0, s0, 0.0), [q[k0], 0.0, 0.25, 1.0 / h0])
    };
    // The rows before the range (from the guess), then the range's own, then those past it
    // (d'_k and c'_k, for the back substitution to start from). Plain loops: the state stays
    // in registers.
    for k in k0 + 1..lo {
        st = forward_row(st, (t[k], t[k + 1]), (q[k], q[k + 1])).0;
    }
    let from = if lo == k0 {
        out.push(first);
        lo + 1
    } else {
        lo
    };
    for k in from..hi {
        let (next, slot) = forward_row(st, (t[k], t[k + 1]), (q[k], q[k + 1]));
        st = next;
        out.push(slot);
    }
    let mut after: Vec<(f64, f64)> = Vec::with_capacity((kf + 1).saturating_sub(hi));
    for k in hi..=kf {
        let (next, slot) = forward_row(st, (t[k], t[k + 1]), (q[k], q[k + 1]));
        st = next;
        after.push((slot[1], slot[2]));
    }
    // v at k1, then down through the rows past the range to v_hi.
    let mut v1 = if k1 == n - 1 {
        let (dp, cp) = after.last().copied().unwrap_or_else(|| {
            let s = out.written_mut()[hi - lo - 1];
            (s[1], s[2])
        });
        (r_l - a_l * dp) / (b_l - a_l * cp)
    } else {
        after.last().expect("rows past the range").0
    };
    // Rows hi..k1 (k1 itself is v1 already).
    for &(dp, cp) in after[..k1 - hi].iter().rev() {
        v1 = dp - cp * v1;
    }
    back_substitute(out.written_mut(), &q[lo + 1..=hi], v1)
}

/// The rows closing a non-periodic system: `(b0, c0, r0, a_l, b_l, r_l)` for
/// `b0 v0 + c0 v1 = r0` and `a_l v_{n-2} + b_l v_{n-1} = r_l`, from the first two and last two
/// points (`t`, `q` of length 2 or 4).
fn end_rows(t: &[f64], q: &[f64], ends: &SplineEnds) -> (f64, f64, f64, f64, f64, f64) {
    let n = t.len();
    let (h0, hl) = (t[1] - t[0], t[n - 1] - t[n - 2]);
    let (s0, sl) = ((q[1] - q[0]) / h0, (q[n - 1] - q[n - 2]) / hl);
    match *ends {
        SplineEnds::Clamped { start, end } => (1.0, 0.0, start, 0.0, 1.0, end),
        SplineEnds::Natural => (2.0, 1.0, 3.0 * s0, 1.0, 2.0, 3.0 * sl),
        SplineEnds::Acceleration { start, end } => (
            2.0,
            1.0,
            3.0 * s0 - 0.5 * start * h0,
            1.0,
            2.0,
            3.0 * sl + 0.5 * end * hl,
        ),
        SplineEnds::Periodic => unreachable!("periodic splines take the cyclic path"),
    }
}

/// The positions of `m` joints at the points of one time grid, as the builders receive them.
#[derive(Clone, Copy)]
enum Points<'a> {
    /// One slice per joint.
    Columns(&'a [&'a [f64]]),
    /// Row-major, `m` joints: joint `j` at point `k` is `q[k * m + j]` (a numpy `(n, m)` array).
    Rows(&'a [f64], usize),
}

impl Points<'_> {
    fn joints(&self) -> usize {
        match self {
            Points::Columns(c) => c.len(),
            Points::Rows(_, m) => *m,
        }
    }
    fn at(&self, j: usize, k: usize) -> f64 {
        match self {
            Points::Columns(c) => c[j][k],
            Points::Rows(q, m) => q[k * m + j],
        }
    }
    /// Points `k0..k0 + out.len() / m` into `out`, row-major.
    fn gather(&self, k0: usize, out: &mut [f64]) {
        match self {
            Points::Rows(q, m) => out.copy_from_slice(&q[k0 * m..k0 * m + out.len()]),
            Points::Columns(c) => {
                let m = c.len();
                let len = out.len() / m;
                for (j, col) in c.iter().enumerate() {
                    for (x, &y) in out[j..].iter_mut().step_by(m).zip(&col[k0..k0 + len]) {
                        *x = y;
                    }
                }
            }
        }
    }
}

/// Scratch buffers up to this many values are kept by the thread between builds.
const SCRATCH_KEPT: usize = 1 << 20;

thread_local! {
    static SCRATCH: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Runs `f` on a scratch buffer of `len` values (contents unspecified): the thread's own
/// buffer when it is free and `len` is at most [`SCRATCH_KEPT`], else a fresh one.
fn with_scratch<R>(len: usize, f: impl FnOnce(&mut [f64]) -> R) -> R {
    let mut f = Some(f);
    let kept = (len <= SCRATCH_KEPT)
        .then(|| {
            SCRATCH.with(|cell| {
                cell.try_borrow_mut().ok().map(|mut buf| {
                    if buf.len() < len {
                        buf.resize(len, 0.0);
                    }
                    (f.take().expect("called once"))(&mut buf[..len])
                })
            })
        })
        .flatten();
    match kept {
        Some(r) => r,
        None => (f.take().expect("called once"))(&mut vec![0.0; len]),
    }
}

/// The error of a spline whose numbers overflow: its time steps (outside about 1e±150 s) or
/// its positions (near the largest float). `q_abs(k)` is the largest |q| at point `k`.
fn overflow(t: &[f64], q_abs: impl Fn(usize) -> f64) -> Error {
    let (lo, hi) = t
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), h| {
            (lo.min(h), hi.max(h))
        });
    if !(THETA_MIN * 1e10..=THETA_MAX * 1e-10).contains(&lo) || hi > THETA_MAX * 1e-10 {
        let h = if hi > THETA_MAX * 1e-10 { hi } else { lo };
        return Error::invalid(
            "t",
            h,
            "has a time step outside 1e-140..1e140 s, which the spline's elimination cannot scale; rescale the times",
        );
    }
    let big = (0..t.len()).map(q_abs).fold(0.0, f64::max);
    Error::invalid(
        "q",
        big,
        "gives spline coefficients that overflow; scale the positions (or the times) down",
    )
}

/// Points in one block of [`spline_open_shared`]'s sweeps.
const BLOCK: usize = 2048;
/// Points by which a block's sweeps run past each of its ends to converge (see below).
const WARM: usize = 128;

/// Non-periodic splines of `m` joints on one grid, the elimination shared between them.
/// `q(j, k)` is the position of joint `j` at point `k` (columns or row-major storage alike);
/// every joint gets `breaks` (a copy of `t`).
///
/// The system is solved by the Thomas algorithm in blocks of [`BLOCK`] points, so that its
/// intermediate values stay in the cache and each coefficient is written once: for the pieces
/// of one block, the forward sweep starts [`WARM`] points before the block and the back
/// substitution [`WARM`] points after it, each from a guess where that is not an end of the
/// spline. This is exact to rounding, because the Thomas algorithm forgets its start fast on a
/// diagonally dominant system like this one: with `p_k >= 2 h_{k-1} + 1.5 h_k` (from
/// `c'_{k-1} <= 1/2`), an error in `d'_{k-1}` reaches `d'_k` times `h_k / p_k < 2/3`, one in
/// `c'_{k-1}` reaches `c'_k` times less than 1/12, and one in `v_{k+1}` reaches `v_k` times
/// `c'_k <= 1/2`, whatever the spacing of the points. After 128 points a wrong start has shrunk
/// by (2/3)^128 < 3e-23, far below the rounding of the values themselves. A spline of up to
/// [`BLOCK`] points is one block and takes no guess at all.
///
/// # Errors
/// [`Error::InvalidParameter`] when the positions are so large that a coefficient overflows.
fn spline_open_shared(
    t: &[f64],
    breaks: &Arc<[f64]>,
    points: Points<'_>,
    ends: &[SplineEnds],
) -> Result<Vec<PiecewisePolynomial>> {
    let setup = Setup::new(t, points, ends);
    let (m, pieces) = (setup.m, t.len() - 1);
    let scratch = setup.scratch_len();
    let threads = crate::parallel::split(pieces * m);
    let overflowed = || {
        overflow(t, |k| {
            (0..m).map(|j| points.at(j, k).abs()).fold(0.0, f64::max)
        })
    };
    // Every joint's coefficients in one block when that block is large: the allocator of
    // soave's binaries (like numpy's) hints huge pages from 4 MiB, and a 1e5-point spline of 7
    // joints is 22 MB in one block but seven blocks of 3.2 MB that would each fault in 800
    // pages of 4 KiB. Small splines keep a vector per joint, appended block by block (written
    // once, never zeroed first).
    if threads == 1 && (m == 1 || pieces * m * 32 < ONE_BLOCK_FROM) {
        let mut cs: Vec<Vec<f64>> = (0..m).map(|_| Vec::with_capacity(4 * pieces)).collect();
        return match with_scratch(scratch, |buf| setup.solve(0, pieces, &mut cs, buf)) {
            Some(sums) if cs.iter().all(|c| all_bounded(t, c, sums)) => Ok(cs
                .into_iter()
                .map(|c| PiecewisePolynomial::shared_unchecked(Arc::clone(breaks), 4, c))
                .collect()),
            _ => Err(overflowed()),
        };
    }
    // One block, joint after joint, written once (never zeroed first); ranges of pieces on
    // threads of their own, each writing its part of every joint. The ranges start on block
    // boundaries, so the blocks are those of a single thread and so are the numbers.
    let b: Vec<usize> = crate::parallel::bounds(pieces.div_ceil(BLOCK), threads)
        .into_iter()
        .map(|x| (x * BLOCK).min(pieces))
        .collect();
    let setup = &setup;
    let (all, solved) = soave_alloc::written(4 * m * pieces, |mut tail| {
        let mut parts: Vec<Vec<soave_alloc::Tail<'_, f64>>> =
            (0..threads).map(|_| Vec::with_capacity(m)).collect();
        for _ in 0..m {
            for (r, w) in parts.iter_mut().enumerate() {
                w.push(tail.split_off(4 * (b[r + 1] - b[r])));
            }
        }
        crate::parallel::run_parts(parts, |r, mut w| {
            with_scratch(scratch, |buf| setup.solve(b[r], b[r + 1], &mut w, buf))
        })
        .into_iter()
        .try_fold([0.0; 4], |sums, r| Some(add_sums(sums, r?)))
    });
    let len = 4 * pieces;
    match solved {
        Some(sums) if all.chunks_exact(len).all(|c| all_bounded(t, c, sums)) => {}
        _ => return Err(overflowed()),
    }
    let block = Arc::new(all);
    Ok((0..m)
        .map(|j| {
            PiecewisePolynomial::shared_block_unchecked(
                Arc::clone(breaks),
                4,
                Arc::clone(&block),
                j * len..(j + 1) * len,
            )
        })
        .collect())
}

/// Bytes of coefficients from which the joints of a spline share one block.
const ONE_BLOCK_FROM: usize = 4 << 20;

/// Where [`Setup::solve`] puts the pieces of one joint, block by block: `pieces` holds the
/// block's coefficients, four per piece, in order.
trait Sink {
    fn flush(&mut self, pieces: &[f64]);
}

/// Appends.
impl Sink for Vec<f64> {
    fn flush(&mut self, pieces: &[f64]) {
        self.extend_from_slice(pieces);
    }
}

/// One joint's part of a [`soave_alloc::written`] block, written with streaming stores.
impl Sink for soave_alloc::Tail<'_, f64> {
    fn flush(&mut self, pieces: &[f64]) {
        self.stream(pieces);
    }
}

/// What every block of [`spline_open_shared`] needs: the grid, the positions, the end rows.
struct Setup<'a> {
    t: &'a [f64],
    points: Points<'a>,
    /// Per joint: `(b0, c0, r0, a_l, b_l, r_l)` of [`end_rows`].
    rows: Vec<(f64, f64, f64, f64, f64, f64)>,
    m: usize,
}

impl<'a> Setup<'a> {
    fn new(t: &'a [f64], points: Points<'a>, ends: &[SplineEnds]) -> Self {
        let n = t.len();
        let m = points.joints();
        let q = |j: usize, k: usize| points.at(j, k);
        let rows = (0..m)
            .map(|j| {
                let four = [q(j, 0), q(j, 1), q(j, n - 2), q(j, n - 1)];
                let (tt, qq) = if n == 2 {
                    (t, &four[..2])
                } else {
                    (&[t[0], t[1], t[n - 2], t[n - 1]][..], &four[..])
                };
                end_rows(tt, qq, &ends[j])
            })
            .collect();
        Setup { t, points, rows, m }
    }

    /// Points in one block's sweeps, at most.
    fn span(&self) -> usize {
        (BLOCK + 2 * WARM + 2).min(self.t.len())
    }

    /// Values of scratch [`Setup::solve`] needs.
    fn scratch_len(&self) -> usize {
        self.span() * (8 * self.m + 4)
    }

    /// Pieces `lo..hi` of every joint into `sinks` (one per joint), block by block, with
    /// `buf` of [`Setup::scratch_len`] values as scratch. `None` when the pivots' recurrence
    /// cannot be scaled (time steps beyond about 1e±150 s); else the sums of the pieces'
    /// coefficients' absolute values, all joints together ([`add_abs`]).
    fn solve<S: Sink>(
        &self,
        lo: usize,
        hi: usize,
        sinks: &mut [S],
        buf: &mut [f64],
    ) -> Option<[f64; 4]> {
        let (t, m, rows) = (self.t, self.m, &self.rows);
        let n = t.len();
        // Row 0 and the last row have the same kind for every joint (their matrix entries
        // depend on the kind only).
        let (b0, c0, a_l, b_l) = (rows[0].0, rows[0].1, rows[0].3, rows[0].4);
        let span = self.span();
        // The current block, per point k (index i = k - k0): 1/h_k, h_k, w_k, c'_k; per point
        // and joint (row i, joint j at i * m + j): positions, slopes of piece k, d'_k, v_k;
        // per joint, the block's pieces (`4 * span` values from `4 * span * j`).
        let (pieces, rest) = buf.split_at_mut(4 * span * m);
        let (qbuf, rest) = rest.split_at_mut(span * m);
        let (sl, rest) = rest.split_at_mut(span * m);
        let (dp, rest) = rest.split_at_mut(span * m);
        let (v, rest) = rest.split_at_mut(span * m);
        let (hv, rest) = rest.split_at_mut(span);
        let (ihv, rest) = rest.split_at_mut(span);
        let (wv, cp) = rest.split_at_mut(span);
        let mut sums = [0.0; 4];
        let mut s = lo;
        while s < hi {
            let e = (s + BLOCK).min(hi);
            // The sweeps run over the points k0..=k1, the forward one to kf (the last row apart).
            let k0 = s.saturating_sub(WARM);
            let k1 = (e + WARM).min(n - 1);
            let kf = k1.min(n - 2);
            // The forward sweep's last row, kf, needs the piece after it: positions through
            // kf + 1 (every value the sweeps read is computed in this block, none left over).
            let len = kf + 2 - k0;
            // Row-major positions are read in place; columns are gathered into rows.
            let qb: &[f64] = match self.points {
                Points::Rows(q, _) => &q[k0 * m..(k0 + len) * m],
                Points::Columns(_) => {
                    self.points.gather(k0, &mut qbuf[..len * m]);
                    &qbuf[..len * m]
                }
            };
            for (i, (h, ih)) in hv[..len - 1]
                .iter_mut()
                .zip(&mut ihv[..len - 1])
                .enumerate()
            {
                *h = t[k0 + i + 1] - t[k0 + i];
                *ih = 1.0 / *h;
            }
            for (i, row) in sl[..(len - 1) * m].chunks_exact_mut(m).enumerate() {
                let (a, b) = (&qb[i * m..(i + 1) * m], &qb[(i + 1) * m..(i + 2) * m]);
                let ih = ihv[i];
                for ((x, qa), qn) in row.iter_mut().zip(a).zip(b) {
                    *x = (qn - qa) * ih;
                }
            }
            // The elimination: c'_k and the reciprocal pivots w_k, from the leading minors
            // theta as in `spline_one` (no division on the chain from point to point).
            let (mut th_pp, mut th_p, mut c_prev);
            if k0 == 0 {
                (th_pp, th_p, c_prev) = (1.0, b0, c0);
                wv[0] = 1.0 / b0;
                cp[0] = c0 * wv[0];
                for (d, r) in dp[..m].iter_mut().zip(rows.iter()) {
                    *d = r.2 * wv[0];
                }
            } else {
                // A guess, c'_{k0} = 1/4 (theta_{-1} / theta_0 = c'_{k0} / c_{k0}), and
                // d'_{k0} = 0: forgotten within WARM points (see above).
                cp[0] = 0.25;
                (th_pp, th_p, c_prev) = (0.25, t[k0] - t[k0 - 1], t[k0] - t[k0 - 1]);
                dp[..m].fill(0.0);
            }
            for i in 1..=kf - k0 {
                let (h_prev, h) = (hv[i - 1], hv[i]);
                let mut th = 2.0 * (h_prev + h) * th_p - (h * c_prev) * th_pp;
                if !(THETA_MIN..=THETA_MAX).contains(&th.abs()) {
                    let sc = exact_inverse_scale(th);
                    th *= sc;
                    th_p *= sc;
                }
                let w = th_p / th;
                wv[i] = w;
                cp[i] = h_prev * w;
                (th_pp, th_p, c_prev) = (th_p, th, h_prev);
            }
            if !th_p.is_finite() || th_p == 0.0 {
                return None;
            }
            for i in 1..=kf - k0 {
                let (h_prev, h, w) = (hv[i - 1], hv[i], wv[i]);
                let (before, now) = dp.split_at_mut(i * m);
                let rows_now = now[..m].iter_mut().zip(&before[(i - 1) * m..]);
                let slopes = sl[i * m..(i + 1) * m].iter().zip(&sl[(i - 1) * m..i * m]);
                for ((d, &d_prev), (&s_now, &s_prev)) in rows_now.zip(slopes) {
                    *d = (3.0 * (h_prev * s_now + h * s_prev) - h * d_prev) * w;
                }
            }
            // Back substitution from k1 down to s.
            let il = k1 - k0;
            if k1 == n - 1 {
                let wl = 1.0 / (b_l - a_l * cp[il - 1]);
                for (j, r) in rows.iter().enumerate() {
                    v[il * m + j] = (r.5 - r.3 * dp[(il - 1) * m + j]) * wl;
                }
            } else {
                // v_{k1+1} guessed 0: forgotten within WARM points.
                v[il * m..(il + 1) * m].copy_from_slice(&dp[il * m..(il + 1) * m]);
            }
            let (i0, i1) = (s - k0, e - k0);
            for i in (i1..il).rev() {
                let c = cp[i];
                let (now, after) = v.split_at_mut((i + 1) * m);
                for ((x, &next), &d) in now[i * m..]
                    .iter_mut()
                    .zip(&after[..m])
                    .zip(&dp[i * m..(i + 1) * m])
                {
                    *x = d - c * next;
                }
            }
            // From the block's end down, each piece is written as soon as the velocities at
            // its two ends are known: one pass for the back substitution and the pieces.
            for i in (i0..i1).rev() {
                let (c, ih, at) = (cp[i], ihv[i], 4 * (i - i0));
                let (now, after) = v.split_at_mut((i + 1) * m);
                let rows = now[i * m..]
                    .iter_mut()
                    .zip(&after[..m])
                    .zip(&dp[i * m..(i + 1) * m]);
                let data = sl[i * m..(i + 1) * m].iter().zip(&qb[i * m..(i + 1) * m]);
                for (((x, &v1), &d), ((&sx, &qk), out)) in
                    rows.zip(data.zip(pieces.chunks_exact_mut(4 * span)))
                {
                    let v0 = d - c * v1;
                    *x = v0;
                    let p = [
                        qk,
                        v0,
                        (3.0 * sx - 2.0 * v0 - v1) * ih,
                        (v0 + v1 - 2.0 * sx) * ih * ih,
                    ];
                    add_abs(&mut sums, &p);
                    out[at..at + 4].copy_from_slice(&p);
                }
            }
            for (sink, out) in sinks.iter_mut().zip(pieces.chunks_exact(4 * span)) {
                sink.flush(&out[..4 * (e - s)]);
            }
            s = e;
        }
        Some(sums)
    }
}

/// Cubic splines of `joints` joints whose positions are stored row-major (`q[k * joints + j]`
/// is joint `j` at point `k`, the layout of a numpy array of shape `(n, joints)`), without
/// copying them into columns first. Same results as [`cubic_spline_multi`].
///
/// # Errors
/// As [`cubic_spline_multi`]; [`Error::InvalidInput`] when `q.len() != t.len() * joints`.
pub fn cubic_spline_rows(
    t: &[f64],
    q: &[f64],
    joints: usize,
    ends: &[SplineEnds],
) -> Result<Vec<PiecewisePolynomial>> {
    if joints == 0 {
        return Err(Error::input("q", "has no joints; at least one is needed"));
    }
    if q.len() != t.len() * joints {
        return Err(Error::input(
            "q",
            format!(
                "has {} values; {} points of {joints} joints need {}",
                q.len(),
                t.len(),
                t.len() * joints
            ),
        ));
    }
    if ends.len() != 1 && ends.len() != joints {
        return Err(Error::input(
            "ends",
            format!(
                "has {} entries; give 1 (for all joints) or one per joint ({joints})",
                ends.len()
            ),
        ));
    }
    let end_of = |j: usize| if ends.len() == 1 { ends[0] } else { ends[j] };
    let kind0 = kind_of(&end_of(0));
    if kind0 == Kind::Periodic || (0..joints).any(|j| kind_of(&end_of(j)) != kind0) {
        let cols: Vec<Vec<f64>> = (0..joints)
            .map(|j| (0..t.len()).map(|k| q[k * joints + j]).collect())
            .collect();
        let refs: Vec<&[f64]> = cols.iter().map(Vec::as_slice).collect();
        return cubic_spline_multi(t, &refs, ends);
    }
    check_times(t, 2, "a cubic spline")?;
    check_span(t)?;
    // Branch-free first (it vectorizes), the search for the index only on failure.
    let finite = q.iter().fold(true, |ok, x| ok & x.is_finite());
    if let Some(i) = (!finite)
        .then(|| q.iter().position(|x| !x.is_finite()))
        .flatten()
    {
        return Err(Error::invalid(
            format!("q[{}, {}]", i / joints, i % joints),
            q[i],
            "must be finite",
        ));
    }
    let e: Vec<SplineEnds> = (0..joints).map(end_of).collect();
    for (j, end) in e.iter().enumerate() {
        check_ends(t, &[], end, (joints > 1).then_some(j))?;
    }
    spline_open_shared(t, &Arc::from(t), Points::Rows(q, joints), &e)
}
