//! A jerk-limited time-optimal timing along the same path: the TOPP result smoothed, with
//! every limit of the original problem and per-joint jerk limits certified between samples.
//!
//! The TOPP result has a piecewise-constant `s̈`, so the joint jerk is unbounded wherever it
//! switches. [`parameterize_jerk`] smooths it by a moving average of the path position over a
//! window `T` (causal: `S(t) = (1/T) ∫_{t-T}^{t} s(τ) dτ`, with `s` held at the ends outside
//! the motion). Then
//!
//! ```text
//! Ṡ(t) = (s(t) − s(t−T)) / T      S̈(t) = (ṡ(t) − ṡ(t−T)) / T      S⃛(t) = (s̈(t) − s̈(t−T)) / T
//! ```
//!
//! so `S⃛` is piecewise constant (its breaks are the grid times `t_i` and `t_i + T`), `S(t)` is
//! piecewise cubic and exact, the motion starts and ends at rest with zero path acceleration,
//! and it lasts `T` longer than the TOPP result it smooths. The joint jerk is
//!
//! ```text
//! q⃛ = q'(S) S⃛ + 3 q''(S) Ṡ S̈ + q'''(S) Ṡ³
//! ```
//!
//! Its first term falls as `1/T`; the window is the shortest (found by a scan and bisection on
//! samples of the joint jerk) that brings every joint within its jerk limit. On a straight path this is the
//! double-S profile: a trapezoidal `ṡ` averaged over `T = A/J` has the trapezoidal acceleration
//! of the minimum-time jerk-limited motion, whose duration is the trapezoid's plus `A/J`. Where
//! the window is long against the motion, a golden-section search over a speed factor (the TOPP
//! velocity limits times it, the accelerations times its square: `s̈`, and with it the window,
//! scales with its square) takes the shortest TOPP duration plus window.
//!
//! # The certificate
//! On a time box inside one piece the ranges of `S`, `Ṡ`, `S̈`, `S⃛` are exact (polynomials in
//! `t`, `S` monotone), and those of `q` to `q''''` on the `s`-range are exact from the
//! path's polynomials (ends and roots of the derivative; a Bernstein enclosure for degrees above
//! three). Interval products then enclose `q̇`, `q̈` and `q⃛` over the box, intersected with
//! their mean value forms about the box's middle (each quantity's value there plus the
//! enclosure of its time derivative times the half-width; the snap `d q⃛/dt` needs `q''''`),
//! which stay tight where the terms cancel, as where the acceleration follows its limit; the
//! mean value forms are used only where the box's `s`-range lies in one polynomial piece of the
//! path (its derivatives may jump at the breaks). The torque is enclosed by the interval
//! Newton–Euler recursion of soave-robot on the same boxes (friction
//! included as the limit asks), the tool speed by the interval forward recursion of the link
//! velocities. A box whose enclosure is not within every limit, or is looser than a small
//! tolerance above the value reached at its middle, is bisected. The rounding of floating point
//! is covered by a relative widening of every enclosure.
//!
//! # Where a limit fails
//! Smoothing moves the path velocity off the TOPP boundary, so the other limits can be exceeded
//! where the TOPP result meets them. The first round smooths the plain TOPP result; each failing
//! round tightens every limit of the TOPP solve on the stretch of path that the failing state
//! averages (through [`Limits::with_local_scale`]) by the excess found there, after
//! `LOCAL_ROUNDS` rounds each kind of limit that still fails everywhere; where the jerk fails
//! between samples, it widens the window and slows the motion by its excess; then it solves
//! again, up to [`MAX_ROUNDS`]. Where the path's own geometry (`q''' ṡ³`) needs more than the
//! jerk limit at the TOPP speed, the velocity and acceleration limits of the solve are scaled
//! down as a time scaling would. A result is returned only when every box holds; otherwise the
//! error names the limit, the joint, the time and the place on the path.

// The passes index several parallel per-joint arrays with one index, as the formulas do.
#![allow(clippy::needless_range_loop)]

use crate::dynamics::{tcp_gain, Work};
use crate::error::{Error, Result};
use crate::path::JointPath;
use crate::{parameterize, Limits, Options, Parameterization, TcpSpeed, Torque};
use soave_robot::interval::{
    along, cross, cvec, joint_local, mtmul, vadd, vzero, IntervalRnea, Iv, JointRotation, Vec3,
};
use soave_robot::{rnea_with, Friction, JointKind, Model};

/// How many rounds (solve, smooth, certify) at most.
pub const MAX_ROUNDS: usize = 16;
/// Rounds that tighten the limits where they fail; later rounds tighten them everywhere.
const LOCAL_ROUNDS: usize = 8;
/// A window longer than this share of the TOPP result's duration starts a search for a slower
/// speed (the window then costs more than slowing down would).
const SLOW_WHEN: f64 = 0.25;
/// Relative tolerance of the certificate: an enclosure within `limit · (1 + CERT_TOL)` holds.
/// (Where a value touches its limit, as the plain TOPP result does at its grid points, the
/// boxes must be bisected until their enclosures are within it of the limit.)
const CERT_TOL: f64 = 5e-10;
/// Relative widening of every kinematic enclosure for the rounding of floating point.
const PAD: f64 = 1e-14;
/// The same for the torque: the interval RNEA widens its enclosures by
/// `soave_robot::interval::PAD` (1e-9), so its limits are decided to that tolerance.
const CERT_TOL_MODEL: f64 = 1e-9;
/// Boxes one piece may be split into at most; beyond, what is undecided counts as exceeded.
const PIECE_BOXES: usize = 8192;
/// A box is bisected while an enclosure exceeds the value reached at its middle by more than
/// this share of the limit (so that the reported peaks are this close to reached values).
const TIGHT: f64 = 1e-2;
/// The same for the torque and the tool speed (each box costs an interval RNEA there).
const TIGHT_MODEL: f64 = 1e-2;
/// Bisections of a box at most (for tightness; for a decision, [`DECIDE_DEPTH`]).
const TIGHT_DEPTH: u32 = 6;
const DECIDE_DEPTH: u32 = 40;
/// The window search stops within this relative width; the window then brings the sampled
/// jerk within `1 - JERK_ROOM` of its limit (the room keeps the certificate from bisecting
/// deep where the jerk is at its limit; it costs that share of the window).
const WINDOW_REL: f64 = 1e-5;
/// The shortest window, relative to the duration of the result it smooths.
const MIN_WINDOW: f64 = 1e-4;
/// The longest first guess of the window, relative to that duration: beyond it the jerk limit
/// is refused as too small for the path.
const MAX_WINDOW: f64 = 1e6;
const JERK_ROOM: f64 = 1e-3;

/// Per-joint jerk limits `lower_j ≤ q⃛_j ≤ upper_j` (an infinite one is no limit).
#[derive(Debug, Clone, PartialEq)]
pub struct Jerk {
    /// Lowest joint jerk (< 0).
    pub lower: Vec<f64>,
    /// Highest joint jerk (> 0).
    pub upper: Vec<f64>,
}

/// The largest finite jerk limit [rad/s³ or m/s³ per joint]. Above it the smoothing window falls far below the control
/// period and the exact pieces lose precision (measured: +0.07 % at 1e10, +0.2 % at 1e13 and
/// absurd results from 1e20 on a 6 s spline); no arm needs a limit near it.
pub const MAX_LIMIT: f64 = 1e9;

const LIMIT_RANGE: &str = "a jerk limit > 0 and at most 1e9 (inf for none)";

/// A limit magnitude in `(0, MAX_LIMIT]`, or infinite (none).
fn ok_limit(x: f64) -> bool {
    x == f64::INFINITY || (x > 0.0 && x <= MAX_LIMIT)
}

impl Jerk {
    /// Symmetric limits `|q⃛_j| ≤ limit_j`.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for no limits; [`Error::InvalidParameter`] for a limit outside
    /// `(0, 1e9]` other than inf (or NaN), naming `jerk[j]`.
    pub fn symmetric(limit: &[f64]) -> Result<Self> {
        if limit.is_empty() {
            return Err(Error::input(
                "jerk",
                "is empty; one limit per joint is needed",
            ));
        }
        for (j, &x) in limit.iter().enumerate() {
            if !ok_limit(x) {
                return Err(Error::invalid(format!("jerk[{j}]"), x, LIMIT_RANGE));
            }
        }
        Ok(Self {
            lower: limit.iter().map(|x| -x).collect(),
            upper: limit.to_vec(),
        })
    }

    /// Asymmetric limits `lower_j ≤ q⃛_j ≤ upper_j`.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for vectors of different lengths or empty ones;
    /// [`Error::InvalidParameter`] for an upper limit outside `(0, 1e9]` or a lower one outside
    /// `[-1e9, 0)` (infinite ones are none).
    pub fn asymmetric(lower: &[f64], upper: &[f64]) -> Result<Self> {
        if upper.is_empty() {
            return Err(Error::input(
                "jerk_upper",
                "is empty; one limit per joint is needed",
            ));
        }
        if lower.len() != upper.len() {
            return Err(Error::input(
                "jerk_lower",
                format!(
                    "has {} entries; jerk_upper has {}, one per joint",
                    lower.len(),
                    upper.len()
                ),
            ));
        }
        for j in 0..upper.len() {
            if !ok_limit(upper[j]) {
                return Err(Error::invalid(
                    format!("jerk_upper[{j}]"),
                    upper[j],
                    LIMIT_RANGE,
                ));
            }
            if !ok_limit(-lower[j]) {
                return Err(Error::invalid(
                    format!("jerk_lower[{j}]"),
                    lower[j],
                    "a jerk limit < 0 and at least -1e9 (-inf for none)",
                ));
            }
        }
        Ok(Self {
            lower: lower.to_vec(),
            upper: upper.to_vec(),
        })
    }
}

/// Which limit a certificate found exceeded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Limit {
    /// Joint velocity.
    Velocity,
    /// Joint acceleration.
    Acceleration,
    /// Joint jerk.
    Jerk,
    /// Joint torque (inverse dynamics).
    Torque,
    /// Tool-point speed (`joint` is 0).
    TcpSpeed,
}

impl Limit {
    fn name(self) -> &'static str {
        match self {
            Limit::Velocity => "velocity",
            Limit::Acceleration => "acceleration",
            Limit::Jerk => "jerk",
            Limit::Torque => "torque",
            Limit::TcpSpeed => "tool speed",
        }
    }
}

/// The worst excess a certificate found: which limit, where, and by how much.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Excess {
    /// The limit.
    limit: Limit,
    /// The joint (0 for the tool speed).
    joint: usize,
    /// The upper limit (else the lower one).
    upper: bool,
    /// The value over the limit (the enclosure's where the box could not be decided).
    ratio: f64,
    /// When [s].
    t: f64,
    /// Where on the path.
    s: f64,
}

impl std::fmt::Display for Excess {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.limit == Limit::TcpSpeed {
            write!(f, "the tool speed limit")?;
        } else {
            let side = if self.upper { "upper" } else { "lower" };
            write!(
                f,
                "joint {} {} ({side} limit)",
                self.joint,
                self.limit.name()
            )?;
        }
        write!(
            f,
            " reaches {:.6} times its limit at t = {:.6} s, s = {:.6}",
            self.ratio, self.t, self.s
        )
    }
}

/// The jerk-limited timing: `s(t)` piecewise cubic, with its certified peaks.
#[derive(Debug, Clone)]
pub struct JerkParameterization {
    base: Parameterization,
    plain: f64,
    window: f64,
    scale: [f64; 4],
    speed: f64,
    local: Vec<(f64, f64, f64)>,
    rounds: usize,
    boxes: usize,
    /// Breaks of the pieces (times).
    tau: Vec<f64>,
    /// Per piece `[S, Ṡ, S̈, S⃛]` at its start.
    c: Vec<[f64; 4]>,
    velocity_peak: Vec<f64>,
    acceleration_peak: Vec<f64>,
    jerk_peak: Vec<f64>,
    torque_peak: Option<(Vec<f64>, Vec<f64>)>,
    tcp_peak: Option<f64>,
}

impl JerkParameterization {
    /// Duration of the motion \[s\].
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.tau[self.tau.len() - 1]
    }

    /// Duration of the plain TOPP result under the same limits, without the jerk limit \[s\]:
    /// `duration() / topp_duration() - 1` is what the jerk limit costs.
    #[must_use]
    pub fn topp_duration(&self) -> f64 {
        self.plain
    }

    /// The averaging window `T` \[s\] (0 when no jerk limit is finite).
    #[must_use]
    pub fn window(&self) -> f64 {
        self.window
    }

    /// The factors (≤ 1) by which the velocity, acceleration, torque and tool-speed limits of
    /// the TOPP solve that was smoothed were tightened everywhere (all 1 unless the local
    /// tightening, [`JerkParameterization::local_tightening`], did not settle).
    #[must_use]
    pub fn tightening(&self) -> [f64; 4] {
        self.scale
    }

    /// Where every limit of the TOPP solve that was smoothed was tightened, and by how much:
    /// `(s_from, s_to, factor)` (empty: nowhere).
    #[must_use]
    pub fn local_tightening(&self) -> &[(f64, f64, f64)] {
        &self.local
    }

    /// The factor (≤ 1) on the velocity limits (its square on the acceleration limits) of the
    /// TOPP solve where the path's geometry needed a slower motion for its jerk.
    #[must_use]
    pub fn speed_scale(&self) -> f64 {
        self.speed
    }

    /// The TOPP result that was smoothed (under the tightened limits).
    #[must_use]
    pub fn base(&self) -> &Parameterization {
        &self.base
    }

    /// How many rounds of solve, smooth and certify it took (1: the first held).
    #[must_use]
    pub fn rounds(&self) -> usize {
        self.rounds
    }

    /// How many time boxes the last certificate decided.
    #[must_use]
    pub fn boxes(&self) -> usize {
        self.boxes
    }

    /// The breaks of the cubic pieces of `s(t)` (times).
    #[must_use]
    pub fn breaks(&self) -> &[f64] {
        &self.tau
    }

    /// The path.
    #[must_use]
    pub fn path(&self) -> &JointPath {
        self.base.path()
    }

    /// The certified largest |q̇_j| per joint.
    #[must_use]
    pub fn velocity_peaks(&self) -> &[f64] {
        &self.velocity_peak
    }

    /// The certified largest |q̈_j| per joint.
    #[must_use]
    pub fn acceleration_peaks(&self) -> &[f64] {
        &self.acceleration_peak
    }

    /// The certified largest |q⃛_j| per joint.
    #[must_use]
    pub fn jerk_peaks(&self) -> &[f64] {
        &self.jerk_peak
    }

    /// The certified lowest and highest torque per joint (with torque limits only).
    #[must_use]
    pub fn torque_range(&self) -> Option<(&[f64], &[f64])> {
        self.torque_peak
            .as_ref()
            .map(|(a, b)| (a.as_slice(), b.as_slice()))
    }

    /// The certified highest tool-point speed (with a tool-speed limit only).
    #[must_use]
    pub fn tcp_speed_peak(&self) -> Option<f64> {
        self.tcp_peak
    }

    /// `[s, ṡ, s̈, s⃛]` at time `t` (clamped to `[0, duration]`).
    #[must_use]
    pub fn path_state(&self, t: f64) -> [f64; 4] {
        state_at(&self.tau, &self.c, self.path(), t)
    }

    /// Joint positions, velocities, accelerations and jerks at time `t` into the four slices
    /// (each `dof` long). Allocates nothing.
    pub fn eval_into(
        &self,
        t: f64,
        q: &mut [f64],
        qd: &mut [f64],
        qdd: &mut [f64],
        jerk: &mut [f64],
    ) {
        let st = self.path_state(t);
        let path = self.path();
        let k = path.piece_index(st[0]);
        let mut c = [0.0; MAX_ORDER];
        for j in 0..q.len() {
            let d = derivs(path, k, j, st[0], &mut c);
            let [a, b, cc, dd] = joint_point(d, st);
            q[j] = a;
            qd[j] = b;
            qdd[j] = cc;
            jerk[j] = dd;
        }
    }
}

/// The longest polynomial the point evaluations handle on the stack.
const MAX_ORDER: usize = 16;

/// `q, q', q'', q'''` of joint `j` at `s` on path piece `k`.
fn derivs(path: &JointPath, k: usize, j: usize, s: f64, buf: &mut [f64; MAX_ORDER]) -> [f64; 4] {
    let o = path.order();
    let b = path.breaks()[k];
    if o <= MAX_ORDER {
        let c = &mut buf[..o];
        path.local_into(k, j, b, c);
        soave_traj::poly::eval_derivatives(c, s - b)
    } else {
        let mut c = vec![0.0; o];
        path.local_into(k, j, b, &mut c);
        soave_traj::poly::eval_derivatives(&c, s - b)
    }
}

/// `q, q̇, q̈, q⃛` from the path derivatives and the path state.
fn joint_point(d: [f64; 4], st: [f64; 4]) -> [f64; 4] {
    let [_, sd, sdd, sddd] = st;
    [
        d[0],
        d[1] * sd,
        d[1] * sdd + d[2] * sd * sd,
        d[1] * sddd + 3.0 * d[2] * sd * sdd + d[3] * sd * sd * sd,
    ]
}

fn state_at(tau: &[f64], c: &[[f64; 4]], path: &JointPath, t: f64) -> [f64; 4] {
    let end = tau[tau.len() - 1];
    if t >= end {
        // At rest at the end of the path (the integration of the pieces reaches it to rounding).
        return [path.end(), 0.0, 0.0, 0.0];
    }
    let t = t.max(0.0);
    let n = c.len();
    let k = match tau[1..n].binary_search_by(|b| b.total_cmp(&t)) {
        Ok(i) => i + 1,
        Err(i) => i,
    };
    let [s, v, a, j] = piece_state(&c[k], t - tau[k]);
    [s.clamp(path.start(), path.end()), v.max(0.0), a, j]
}

fn piece_state(c: &[f64; 4], th: f64) -> [f64; 4] {
    let [s, v, a, j] = *c;
    [
        s + th * (v + th * (0.5 * a + th * j / 6.0)),
        v + th * (a + 0.5 * j * th),
        a + j * th,
        j,
    ]
}

/// The TOPP result as functions of time, held at rest outside `[0, t_N]`.
struct BaseTiming {
    t: Vec<f64>,
    /// `s_i - s_0`.
    s: Vec<f64>,
    v: Vec<f64>,
    u: Vec<f64>,
}

impl BaseTiming {
    fn new(b: &Parameterization) -> Self {
        let s0 = b.grid()[0];
        let s: Vec<f64> = b.grid().iter().map(|x| x - s0).collect();
        let v: Vec<f64> = b.path_speed_squared().iter().map(|x| x.sqrt()).collect();
        let u = b.path_acceleration().to_vec();
        let t = b.times().to_vec();
        Self { t, s, v, u }
    }

    fn end(&self) -> f64 {
        self.t[self.t.len() - 1]
    }

    fn interval(&self, t: f64) -> usize {
        let n = self.u.len();
        match self.t[1..n].binary_search_by(|b| b.total_cmp(&t)) {
            Ok(i) => i + 1,
            Err(i) => i,
        }
    }

    /// `s - s_0` at `t` (held at the ends outside the motion).
    fn s_at(&self, t: f64) -> f64 {
        if t <= 0.0 {
            return 0.0;
        }
        if t >= self.end() {
            return self.s[self.s.len() - 1];
        }
        let i = self.interval(t);
        let h = t - self.t[i];
        self.s[i] + h * (self.v[i] + 0.5 * self.u[i] * h)
    }

    /// `s̈` at `t` (0 outside the motion).
    fn u_at(&self, t: f64) -> f64 {
        if t <= 0.0 || t >= self.end() {
            0.0
        } else {
            self.u[self.interval(t)]
        }
    }
}

/// The pieces of the smoothed `s(t)` for window `w`: breaks and `[S, Ṡ, S̈, S⃛]` at each start.
fn smooth(b: &BaseTiming, s0: f64, w: f64) -> (Vec<f64>, Vec<[f64; 4]>) {
    let n = b.u.len();
    if w <= 0.0 {
        let c = (0..n).map(|i| [s0 + b.s[i], b.v[i], b.u[i], 0.0]).collect();
        return (b.t.clone(), c);
    }
    // Breaks: t_i and t_i + w, merged.
    let mut tau = Vec::with_capacity(2 * n + 2);
    let (mut i, mut k) = (0usize, 0usize);
    while i <= n || k <= n {
        let a = if i <= n { b.t[i] } else { f64::INFINITY };
        let c = if k <= n { b.t[k] + w } else { f64::INFINITY };
        let x = if a <= c {
            i += 1;
            a
        } else {
            k += 1;
            c
        };
        if tau.last().is_none_or(|l| x > *l) {
            tau.push(x);
        }
    }
    // Integrate from rest: S⃛ is constant on each piece.
    let mut c = Vec::with_capacity(tau.len() - 1);
    let mut st = [s0, 0.0, 0.0, 0.0];
    for k in 0..tau.len() - 1 {
        let m = 0.5 * (tau[k] + tau[k + 1]);
        st[3] = (b.u_at(m) - b.u_at(m - w)) / w;
        c.push(st);
        let h = tau[k + 1] - tau[k];
        let e = piece_state(&st, h);
        st = [e[0], e[1], e[2], 0.0];
    }
    (tau, c)
}

/// Path derivatives kept per piece: `q` to `q''''`.
const D: usize = 5;

/// The path's polynomials per piece and joint, and their exact ranges on an interval.
struct PathRanges {
    order: usize,
    dof: usize,
    breaks: Vec<f64>,
    /// `coef[((piece * dof + joint) * D + d) * order ..]`: the `d`-th derivative's ascending
    /// coefficients (in `s - break`), zero-padded (`D` = 5: `q` to `q''''`).
    coef: Vec<f64>,
}

impl PathRanges {
    fn new(path: &JointPath) -> Self {
        let order = path.order();
        let dof = path.dof();
        let breaks = path.breaks().to_vec();
        let pieces = breaks.len() - 1;
        let mut coef = vec![0.0; pieces * dof * D * order];
        let mut c = vec![0.0; order];
        for k in 0..pieces {
            for j in 0..dof {
                path.local_into(k, j, breaks[k], &mut c);
                for d in 0..D {
                    let at = ((k * dof + j) * D + d) * order;
                    for (m, out) in coef[at..at + order].iter_mut().enumerate() {
                        // the d-th derivative of c: coefficient m is c[m + d] (m+d)!/m!
                        let src = m + d;
                        if src < order {
                            let mut f = 1.0;
                            for r in 0..d {
                                f *= (src - r) as f64;
                            }
                            *out = c[src] * f;
                        }
                    }
                }
            }
        }
        Self {
            order,
            dof,
            breaks,
            coef,
        }
    }

    fn piece_index(&self, s: f64) -> usize {
        let n = self.breaks.len() - 1;
        match self.breaks[1..n].binary_search_by(|b| b.total_cmp(&s)) {
            Ok(i) => i + 1,
            Err(i) => i,
        }
    }

    /// The ranges of `q` to `q''''` of every joint on `[sa, sb]` into `out[j][d]`.
    fn ranges(&self, sa: f64, sb: f64, out: &mut [[Iv; D]], tmp: &mut Vec<f64>) {
        let (ka, kb) = (self.piece_index(sa), self.piece_index(sb));
        for j in 0..self.dof {
            for d in 0..D {
                let mut r: Option<Iv> = None;
                for k in ka..=kb {
                    let b = self.breaks[k];
                    let lo = sa.max(b) - b;
                    let hi = sb.min(self.breaks[k + 1]) - b;
                    let at = ((k * self.dof + j) * D + d) * self.order;
                    let c = &self.coef[at..at + self.order];
                    let x = poly_range(c, lo, hi.max(lo), tmp);
                    r = Some(match r {
                        None => x,
                        Some(y) => Iv::hull(y.lo.min(x.lo), y.hi.max(x.hi)),
                    });
                }
                out[j][d] = r.unwrap_or(Iv::ZERO);
            }
        }
    }
}

/// Real roots in `(a, b)` of `c0 + c1 x + c2 x²`.
fn quad_roots(c0: f64, c1: f64, c2: f64, a: f64, b: f64, out: &mut [f64; 2]) -> usize {
    let mut n = 0;
    let mut push = |x: f64, n: &mut usize| {
        if x > a && x < b && x.is_finite() {
            out[*n] = x;
            *n += 1;
        }
    };
    if c2 == 0.0 {
        if c1 != 0.0 {
            push(-c0 / c1, &mut n);
        }
        return n;
    }
    let disc = c1 * c1 - 4.0 * c2 * c0;
    if disc < 0.0 {
        return 0;
    }
    let q = -0.5 * (c1 + c1.signum() * disc.sqrt());
    if q != 0.0 {
        push(q / c2, &mut n);
        push(c0 / q, &mut n);
    } else {
        push(0.0, &mut n);
    }
    n
}

/// The range of the polynomial `c` (ascending) on `[a, b]`: exact up to degree 3 (ends and the
/// real roots of the derivative), a Bernstein enclosure above, widened for rounding.
fn poly_range(c: &[f64], a: f64, b: f64, tmp: &mut Vec<f64>) -> Iv {
    let mut deg = c.len();
    while deg > 0 && c[deg - 1] == 0.0 {
        deg -= 1;
    }
    let c = &c[..deg];
    let ev = |x: f64| soave_traj::poly::eval(c, x);
    let mut r = Iv::hull(ev(a), ev(b));
    let mut scale = r.mag();
    if deg <= 2 {
        // constant or linear: the ends
    } else if deg <= 4 {
        let d1 = c[1];
        let d2 = 2.0 * c[2];
        let d3 = if deg == 4 { 3.0 * c[3] } else { 0.0 };
        let mut roots = [0.0; 2];
        let k = quad_roots(d1, d2, d3, a, b, &mut roots);
        for &x in &roots[..k] {
            let v = ev(x);
            r = Iv::hull(r.lo.min(v), r.hi.max(v));
        }
        scale = scale.max(r.mag());
    } else {
        // Bernstein coefficients of c on [a, b]: shift to a, scale by (b - a).
        let n = deg - 1;
        tmp.clear();
        tmp.extend_from_slice(c);
        for m in 0..deg {
            for i in (m..deg - 1).rev() {
                let v = tmp[i + 1];
                tmp[i] += a * v;
            }
        }
        let h = b - a;
        let mut f = 1.0;
        for (m, v) in tmp.iter_mut().enumerate() {
            if m > 0 {
                f *= h;
            }
            *v *= f;
            scale = scale.max(v.abs());
        }
        // b_i = Σ_{k ≤ i} C(i, k) / C(n, k) a_k
        for i in 1..n {
            let mut bi = 0.0;
            let mut cik = 1.0; // C(i, k)
            let mut cnk = 1.0; // C(n, k)
            for k in 0..=i {
                if k > 0 {
                    cik *= (i + 1 - k) as f64 / k as f64;
                    cnk *= (n + 1 - k) as f64 / k as f64;
                }
                bi += cik / cnk * tmp[k];
            }
            r = Iv::hull(r.lo.min(bi), r.hi.max(bi));
        }
        scale = scale.max(r.mag());
    }
    let pad = PAD * scale + f64::MIN_POSITIVE;
    Iv {
        lo: r.lo - pad,
        hi: r.hi + pad,
    }
}

/// The intersection of two enclosures of one quantity.
fn meet(a: Iv, b: Iv) -> Iv {
    let (lo, hi) = (a.lo.max(b.lo), a.hi.min(b.hi));
    if lo <= hi {
        Iv { lo, hi }
    } else {
        // Both hold the value: they overlap up to rounding.
        Iv::hull(lo, hi)
    }
}

fn widen(x: Iv) -> Iv {
    let pad = PAD * x.mag() + f64::MIN_POSITIVE;
    Iv {
        lo: x.lo - pad,
        hi: x.hi + pad,
    }
}

/// The speed factor below 1 (velocity limits times it, accelerations times its square) whose
/// TOPP result and window add up to the shortest motion, by golden-section search; 1 where
/// none is shorter than `at_one` (the duration at full speed).
fn best_speed(
    path: &JointPath,
    limits: &Limits,
    options: &Options,
    jerk: &Jerk,
    s0: f64,
    at_one: f64,
) -> f64 {
    let total = |k: f64| -> f64 {
        let lim = scaled(limits, &[1.0; 4], k);
        let Ok(b) = parameterize(path, &lim, options) else {
            return f64::INFINITY;
        };
        let bt = BaseTiming::new(&b);
        choose_window(&bt, s0, path, jerk, 0.0).map_or(f64::INFINITY, |w| b.duration() + w)
    };
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (0.05f64, 1.0f64);
    let (mut x1, mut x2) = (b - g * (b - a), a + g * (b - a));
    let (mut f1, mut f2) = (total(x1), total(x2));
    for _ in 0..14 {
        if f1 <= f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - g * (b - a);
            f1 = total(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + g * (b - a);
            f2 = total(x2);
        }
    }
    let (k, f) = if f1 <= f2 { (x1, f1) } else { (x2, f2) };
    if f < at_one * (1.0 - 1e-3) {
        k
    } else {
        1.0
    }
}

/// The local factors per grid interval as places `(s_from, s_to, factor)`, runs of one factor
/// merged. A place covers the inside of its intervals (a little inside their ends), so that it
/// reaches no neighbour.
fn local_places(grid: &[f64], local: &[f64]) -> Vec<(f64, f64, f64)> {
    let mut out: Vec<(f64, f64, f64)> = Vec::new();
    let mut i = 0;
    while i < local.len() {
        if local[i] >= 1.0 {
            i += 1;
            continue;
        }
        let mut k = i;
        while k + 1 < local.len() && local[k + 1] == local[i] {
            k += 1;
        }
        let inset = 1e-9 * (grid[k + 1] - grid[i]);
        out.push((grid[i] + inset, grid[k + 1] - inset, local[i]));
        i = k + 1;
    }
    out
}

/// The limits scaled for a TOPP solve: each kind by its `scale` (velocity, acceleration,
/// torque, tool speed), the velocities and the tool speed also by `speed`, the accelerations
/// by `speed²`.
fn scaled(lim: &Limits, scale: &[f64; 4], speed: f64) -> Limits {
    let f = |v: &[f64], k: f64| v.iter().map(|x| x * k).collect::<Vec<_>>();
    let (fv, fa) = (scale[0] * speed, scale[1] * speed * speed);
    Limits {
        velocity_lower: f(&lim.velocity_lower, fv),
        velocity_upper: f(&lim.velocity_upper, fv),
        acceleration_lower: f(&lim.acceleration_lower, fa),
        acceleration_upper: f(&lim.acceleration_upper, fa),
        torque: lim.torque.as_ref().map(|t| Torque {
            model: t.model.clone(),
            lower: f(&t.lower, scale[2]),
            upper: f(&t.upper, scale[2]),
            friction: t.friction,
        }),
        tcp_speed: lim.tcp_speed.as_ref().map(|t| TcpSpeed {
            model: t.model.clone(),
            speed: t.speed * scale[3] * speed,
        }),
        local: lim.local_scale().to_vec(),
    }
}

/// Largest sampled ratio of joint jerk to its limit on the smoothed timing (the piece ends and
/// middles), and of its geometric part (`3 q'' ṡ s̈ + q''' ṡ³`, what the window cannot lower).
fn sampled_jerk(tau: &[f64], c: &[[f64; 4]], path: &JointPath, jerk: &Jerk) -> (f64, f64) {
    let n = path.dof();
    let mut buf = [0.0; MAX_ORDER];
    let (mut worst, mut geo) = (0.0f64, 0.0f64);
    for k in 0..c.len() {
        let h = tau[k + 1] - tau[k];
        for th in [0.0, 0.5 * h, h] {
            let st = piece_state(&c[k], th);
            let st = [
                st[0].clamp(path.start(), path.end()),
                st[1].max(0.0),
                st[2],
                st[3],
            ];
            let p = path.piece_index(st[0]);
            for j in 0..n {
                let d = derivs(path, p, j, st[0], &mut buf);
                let jk = joint_point(d, st)[3];
                let g = 3.0 * d[2] * st[1] * st[2] + d[3] * st[1].powi(3);
                let lim = |x: f64| {
                    if x >= 0.0 {
                        x / jerk.upper[j]
                    } else {
                        x / jerk.lower[j]
                    }
                };
                worst = worst.max(lim(jk));
                geo = geo.max(lim(g));
            }
        }
    }
    (worst, geo)
}

/// The shortest window (bisection on the sampled jerk) at or above `floor`, or `Err(ratio)`
/// with the geometric part's ratio where no window up to a large one suffices.
fn choose_window(
    b: &BaseTiming,
    s0: f64,
    path: &JointPath,
    jerk: &Jerk,
    floor: f64,
) -> std::result::Result<f64, f64> {
    let n = path.dof();
    if jerk
        .upper
        .iter()
        .chain(&jerk.lower)
        .all(|x| x.is_infinite())
    {
        return Ok(0.0);
    }
    // A first guess: the largest |q'| times the range of s̈, over the jerk limit.
    let (umin, umax) =
        b.u.iter()
            .fold((0.0f64, 0.0f64), |(l, h), &x| (l.min(x), h.max(x)));
    let mut dmax = vec![0.0f64; n];
    let mut buf = [0.0; MAX_ORDER];
    let grid_s: Vec<f64> = b.s.iter().map(|x| x + s0).collect();
    for &s in &grid_s {
        let k = path.piece_index(s);
        for j in 0..n {
            dmax[j] = dmax[j].max(derivs(path, k, j, s, &mut buf)[1].abs());
        }
    }
    let mut guess = 0.0f64;
    for j in 0..n {
        let jl = jerk.upper[j].min(-jerk.lower[j]);
        guess = guess.max(dmax[j] * (umax - umin) / jl);
    }
    let target = 1.0 - JERK_ROOM;
    let ratio = |w: f64| {
        let (tau, c) = smooth(b, s0, w);
        sampled_jerk(&tau, &c, path, jerk)
    };
    // The sampled jerk is not monotone in the window (a window as long as a cruise overlaps an
    // acceleration with the deceleration after it): scan up from an eighth of the guess in
    // steps of 10 %, then bisect between the last window that fails and the first that holds.
    if guess / 8.0 > MAX_WINDOW * b.end() {
        // A window of more than a million times the motion: the limit is far too small for the
        // path (the search would take as many rounds, each over astronomic spans).
        return Err(f64::INFINITY);
    }
    // A window below 1e-4 of the motion changes the time by less than that, while its short
    // pieces (S⃛ = Δs̈ / window) lose the precision of the exact evaluation and certificate.
    let start = (guess / 8.0).max(floor).max(MIN_WINDOW * b.end());
    let mut prev = floor;
    let mut w = start;
    let mut steps = 0;
    loop {
        let r = ratio(w);
        if r.0 <= target {
            break;
        }
        // The geometric part alone over the limit at a long window: no window will do.
        if steps == 120 || (r.1 > target && w > 16.0 * guess.max(start)) {
            return Err(r.1);
        }
        prev = w;
        w *= 1.1;
        steps += 1;
    }
    if w == floor {
        return Ok(w);
    }
    let (mut lo, mut hi) = (prev, w);
    while hi - lo > WINDOW_REL * hi {
        let mid = 0.5 * (lo + hi);
        if ratio(mid).0 <= target {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(hi)
}

/// Interval forward recursion of the link velocities: the tool point's speed per unit of path
/// velocity, enclosed for joint positions in `q` and path derivatives `q'` in `d1`.
struct IntervalTcp {
    rot: Vec<JointRotation>,
    /// The tool point in the last link's frame.
    tool: Vec3<Iv>,
}

impl IntervalTcp {
    fn new(model: &Model) -> Self {
        let t = (model.flange() * model.tool()).translation.vector;
        Self {
            rot: JointRotation::of(model),
            tool: cvec(&t),
        }
    }

    /// An upper bound of `|J_v(q) d1|` over the boxes.
    fn gain(&self, model: &Model, q: &[Iv], d1: &[Iv]) -> f64 {
        let mut w: Vec3<Iv> = vzero();
        let mut v: Vec3<Iv> = vzero();
        for (i, j) in model.joints().iter().enumerate() {
            let (r, p) = joint_local(model, &self.rot, i, q[i]);
            // w = R^T w_p, v = R^T (v_p + w_p x p), then the joint's own rate.
            v = mtmul(&r, &vadd(&v, &cross(&w, &p)));
            w = mtmul(&r, &w);
            let s = along(&j.axis, d1[i]);
            match j.kind {
                JointKind::Revolute => w = vadd(&w, &s),
                JointKind::Prismatic => v = vadd(&v, &s),
            }
        }
        let vt = vadd(&v, &cross(&w, &self.tool));
        let sq: f64 = vt.iter().map(|x| x.mag() * x.mag()).sum();
        sq.sqrt() * (1.0 + 1e-9) + 1e-300
    }
}

/// What the certificate of one timing found.
struct Certified {
    worst: Option<Excess>,
    /// The worst excess per kind of limit (velocity, acceleration, jerk, torque, tool speed).
    ratio: [f64; 5],
    /// Every excess but the jerk's: when, and by how much.
    places: Vec<(f64, f64)>,
    boxes: usize,
    velocity: Vec<f64>,
    acceleration: Vec<f64>,
    jerk: Vec<f64>,
    torque: Option<(Vec<f64>, Vec<f64>)>,
    tcp: Option<f64>,
}

/// Buffers of the certificate.
struct CertWork {
    ranges: Vec<[Iv; D]>,
    tmp: Vec<f64>,
    q: Vec<Iv>,
    qd: Vec<Iv>,
    qdd: Vec<Iv>,
    d1: Vec<Iv>,
    ej: Vec<Iv>,
    pq: Vec<f64>,
    pqd: Vec<f64>,
    pqdd: Vec<f64>,
    pd1: Vec<f64>,
    /// The interval RNEA, point RNEA buffers, and the model it runs on (friction removed where
    /// the limit leaves it out: the interval recursion always includes it).
    rnea: Option<(IntervalRnea, soave_robot::Data, Model)>,
    tcp: Option<(IntervalTcp, Work)>,
}

/// A box's verdict on one quantity.
#[derive(PartialEq, Eq, PartialOrd, Ord, Clone, Copy)]
enum Verdict {
    Holds,
    Refine,
    Exceeds,
}

/// Judges the enclosure `e` (and the value `p` reached inside) against `[lo, hi]`: `tol` is the
/// relative tolerance of the limits, `pad` the relative widening the enclosure carries (below
/// which bisection cannot decide), `tight` the share of the limit by which an enclosure may
/// exceed the reached value before the box is bisected for the peaks.
#[allow(clippy::too_many_arguments)]
fn judge(
    e: Iv,
    p: f64,
    lo: f64,
    hi: f64,
    tol: f64,
    pad: f64,
    tight: f64,
    depth: u32,
    budget: bool,
) -> (Verdict, f64, bool) {
    let tol_hi = hi * (1.0 + tol);
    let tol_lo = lo * (1.0 + tol);
    if p > tol_hi {
        return (Verdict::Exceeds, p / hi, true);
    }
    if p < tol_lo {
        return (Verdict::Exceeds, p / lo, false);
    }
    let over_hi = e.hi > tol_hi;
    if over_hi || e.lo < tol_lo {
        // Undecided: bisect, unless the value is too close to the limit for any enclosure.
        let gap = if over_hi { tol_hi - p } else { p - tol_lo };
        if depth < DECIDE_DEPTH && budget && gap > 4.0 * pad * p.abs() + 1e-300 {
            return (Verdict::Refine, 0.0, true);
        }
        return if over_hi {
            (Verdict::Exceeds, e.hi / hi, true)
        } else {
            (Verdict::Exceeds, e.lo / lo, false)
        };
    }
    // Within the limits: refine while the enclosure is loose against a finite limit.
    let width = hi.min(-lo);
    if depth < TIGHT_DEPTH && budget && width.is_finite() && e.mag() - p.abs() > tight * width {
        return (Verdict::Refine, 0.0, true);
    }
    (Verdict::Holds, 0.0, true)
}

#[allow(clippy::too_many_lines)]
fn certify(
    tau: &[f64],
    c: &[[f64; 4]],
    path: &JointPath,
    pr: &PathRanges,
    lim: &Limits,
    jerk: &Jerk,
    w: &mut CertWork,
) -> Certified {
    let n = path.dof();
    let mut out = Certified {
        worst: None,
        ratio: [0.0; 5],
        places: Vec::new(),
        boxes: 0,
        velocity: vec![0.0; n],
        acceleration: vec![0.0; n],
        jerk: vec![0.0; n],
        torque: lim
            .torque
            .as_ref()
            .map(|_| (vec![f64::INFINITY; n], vec![f64::NEG_INFINITY; n])),
        tcp: lim.tcp_speed.as_ref().map(|_| 0.0),
    };
    let mut stack: Vec<(f64, f64, u32)> = Vec::new();
    let mut buf = [0.0; MAX_ORDER];
    let note = |out: &mut Certified, kind: Limit, j: usize, up: bool, r: f64, t: f64, s: f64| {
        let slot = kind as usize;
        out.ratio[slot] = out.ratio[slot].max(r);
        if kind != Limit::Jerk && out.places.len() < 100_000 {
            out.places.push((t, r));
        }
        if out.worst.is_none_or(|x| r > x.ratio) {
            out.worst = Some(Excess {
                limit: kind,
                joint: j,
                upper: up,
                ratio: r,
                t,
                s,
            });
        }
    };
    for k in 0..c.len() {
        let h = tau[k + 1] - tau[k];
        stack.clear();
        stack.push((0.0, h, 0));
        let mut used = 0usize;
        while let Some((a, b, depth)) = stack.pop() {
            out.boxes += 1;
            used += 1;
            let budget = used < PIECE_BOXES;
            let p = &c[k];
            let sa = piece_state(p, a);
            let sb = piece_state(p, b);
            let (s_lo, s_hi) = (
                sa[0].clamp(path.start(), path.end()),
                sb[0].clamp(path.start(), path.end()),
            );
            let (s_lo, s_hi) = (s_lo.min(s_hi), s_lo.max(s_hi));
            // Ṡ: quadratic in θ; S̈: linear; S⃛: constant.
            let mut v = Iv::hull(sa[1], sb[1]);
            if p[3] != 0.0 {
                let th = -p[2] / p[3];
                if th > a && th < b {
                    let x = piece_state(p, th)[1];
                    v = Iv::hull(v.lo.min(x), v.hi.max(x));
                }
            }
            let v = widen(v);
            let v = Iv {
                lo: v.lo.max(0.0),
                hi: v.hi.max(0.0),
            };
            let acc = widen(Iv::hull(sa[2], sb[2]));
            let jk = Iv::point(p[3]);
            pr.ranges(s_lo, s_hi, &mut w.ranges, &mut w.tmp);
            // The point at the middle.
            let tm = 0.5 * (a + b);
            let pm = piece_state(p, tm);
            let pm = [
                pm[0].clamp(path.start(), path.end()),
                pm[1].max(0.0),
                pm[2],
                pm[3],
            ];
            let pk = path.piece_index(pm[0]);
            let v2 = v * v;
            let v3 = v2 * v;
            let va = v * acc;
            // The mean value forms hold where the path is one polynomial over the box (its
            // derivatives may jump at the breaks); elsewhere they are left out.
            let mv = pr.piece_index(s_lo) == pr.piece_index(s_hi);
            let half = Iv::hull(-0.5 * (b - a), 0.5 * (b - a));
            let meet = |x: Iv, y: Iv| if mv { meet(x, y) } else { x };
            let mut verdict = Verdict::Holds;
            let t_abs = tau[k] + tm;
            for j in 0..n {
                let d = derivs(path, pk, j, pm[0], &mut buf);
                let pt = joint_point(d, pm);
                w.pq[j] = pt[0];
                w.pqd[j] = pt[1];
                w.pqdd[j] = pt[2];
                w.pd1[j] = d[1];
                let [r0, r1, r2, r3, r4] = w.ranges[j];
                // Each quantity enclosed twice, the intersection kept: by interval products,
                // and by the mean value theorem around the middle with the enclosure of its
                // time derivative (second order where the terms cancel, as where the
                // acceleration follows its limit while q'' and ṡ² both vary).
                let snap = (r2 * v * jk).scale(4.0)
                    + (r2 * acc.sqr()).scale(3.0)
                    + (r3 * v2 * acc).scale(6.0)
                    + r4 * v2 * v2;
                let e_j = meet(
                    r1 * jk + (r2 * va).scale(3.0) + r3 * v3,
                    Iv::point(pt[3]) + snap * half,
                );
                let e_a = meet(r1 * acc + r2 * v2, Iv::point(pt[2]) + e_j * half);
                let mut e_v = widen(meet(r1 * v, Iv::point(pt[1]) + e_a * half));
                // ṡ ≥ 0: where q' keeps its sign on the box, so does q̇ (the rounding margin
                // must not put the other sign in, which would bring the other side's Coulomb
                // friction into the torque enclosure).
                if r1.lo > 0.0 {
                    e_v.lo = e_v.lo.max(0.0);
                } else if r1.hi < 0.0 {
                    e_v.hi = e_v.hi.min(0.0);
                }
                let e_a = widen(e_a);
                let e_j = widen(e_j);
                w.ej[j] = e_j;
                w.q[j] = r0;
                w.qd[j] = e_v;
                w.qdd[j] = e_a;
                w.d1[j] = r1;
                for (kind, e, pv, lo, hi, tight) in [
                    (
                        Limit::Velocity,
                        e_v,
                        pt[1],
                        lim.velocity_lower[j],
                        lim.velocity_upper[j],
                        TIGHT,
                    ),
                    (
                        Limit::Acceleration,
                        e_a,
                        pt[2],
                        lim.acceleration_lower[j],
                        lim.acceleration_upper[j],
                        TIGHT,
                    ),
                    (Limit::Jerk, e_j, pt[3], jerk.lower[j], jerk.upper[j], TIGHT),
                ] {
                    let (vd, r, up) = judge(e, pv, lo, hi, CERT_TOL, PAD, tight, depth, budget);
                    if vd == Verdict::Exceeds {
                        note(&mut out, kind, j, up, r, t_abs, pm[0]);
                    }
                    verdict = verdict.max(vd);
                }
            }
            let mut torque_e: Option<&[Iv]> = None;
            if let (Some(t), Some((ir, data, fm))) = (&lim.torque, w.rnea.as_mut()) {
                ir.eval(fm, &w.q, &w.qd, &w.qdd);
                let tp = rnea_with(&t.model, data, &w.pq, &w.pqd, &w.pqdd, t.terms());
                for j in 0..n {
                    let pv = match &tp {
                        Ok(x) => x[j],
                        Err(_) => f64::NAN,
                    };
                    let e = ir.tau[j];
                    if !(pv.is_finite() && e.lo.is_finite() && e.hi.is_finite()) {
                        note(
                            &mut out,
                            Limit::Torque,
                            j,
                            true,
                            f64::INFINITY,
                            t_abs,
                            pm[0],
                        );
                        verdict = Verdict::Exceeds;
                        continue;
                    }
                    let (vd, r, up) = judge(
                        e,
                        pv,
                        t.lower[j],
                        t.upper[j],
                        CERT_TOL_MODEL,
                        soave_robot::interval::PAD,
                        TIGHT_MODEL,
                        depth,
                        budget,
                    );
                    if vd == Verdict::Exceeds {
                        note(&mut out, Limit::Torque, j, up, r, t_abs, pm[0]);
                    }
                    verdict = verdict.max(vd);
                }
                torque_e = Some(&ir.tau);
            }
            let mut tcp_e = 0.0;
            if let (Some(t), Some((it, tw))) = (&lim.tcp_speed, w.tcp.as_mut()) {
                tcp_e = it.gain(&t.model, &w.q, &w.d1) * v.hi;
                let pv = tcp_gain(&t.model, tw, &w.pq, &w.pd1) * pm[1];
                let e = Iv::hull(0.0, tcp_e);
                if !(pv.is_finite() && tcp_e.is_finite()) {
                    note(
                        &mut out,
                        Limit::TcpSpeed,
                        0,
                        true,
                        f64::INFINITY,
                        t_abs,
                        pm[0],
                    );
                    verdict = Verdict::Exceeds;
                } else {
                    let (vd, r, up) = judge(
                        e,
                        pv,
                        f64::NEG_INFINITY,
                        t.speed,
                        CERT_TOL,
                        1e-9,
                        TIGHT_MODEL,
                        depth,
                        budget,
                    );
                    if vd == Verdict::Exceeds {
                        note(&mut out, Limit::TcpSpeed, 0, up, r, t_abs, pm[0]);
                    }
                    verdict = verdict.max(vd);
                }
            }
            if verdict == Verdict::Refine {
                stack.push((a, tm, depth + 1));
                stack.push((tm, b, depth + 1));
                continue;
            }
            // Decided: the enclosures are the certified peaks.
            for j in 0..n {
                out.velocity[j] = out.velocity[j].max(w.qd[j].mag());
                out.acceleration[j] = out.acceleration[j].max(w.qdd[j].mag());
                out.jerk[j] = out.jerk[j].max(w.ej[j].mag());
            }
            if let (Some((lo, hi)), Some(e)) = (out.torque.as_mut(), torque_e) {
                for j in 0..n {
                    lo[j] = lo[j].min(e[j].lo);
                    hi[j] = hi[j].max(e[j].hi);
                }
            }
            if let Some(pk) = out.tcp.as_mut() {
                *pk = pk.max(tcp_e);
            }
        }
    }
    out
}

/// The jerk-limited time-optimal timing of `path` under `limits` and the joint jerk limits
/// `jerk`: the TOPP result smoothed by a moving average, every limit certified between samples
/// (see the module documentation).
///
/// # Errors
/// [`Error::InvalidInput`] for limits of another joint count than the path;
/// [`Error::InvalidParameter`] for a start or end speed other than 0 (the smoothed motion starts
/// and ends at rest) and as [`parameterize`] for the grid; [`Error::Infeasible`] as
/// [`parameterize`] (with the tightening said), or when the limits cannot be certified in
/// [`MAX_ROUNDS`] rounds (names the limit, the joint, the time and the place).
#[allow(clippy::too_many_lines)]
pub fn parameterize_jerk(
    path: &JointPath,
    limits: &Limits,
    jerk: &Jerk,
    options: &Options,
) -> Result<JerkParameterization> {
    let n = path.dof();
    if jerk.upper.len() != n || jerk.lower.len() != n {
        return Err(Error::input(
            "jerk",
            format!(
                "has {} limits; the path has {n} joints, one per joint",
                jerk.upper.len()
            ),
        ));
    }
    for (name, v) in [
        ("start_speed", options.start_speed),
        ("end_speed", options.end_speed),
    ] {
        if v != 0.0 {
            return Err(Error::invalid(
                name,
                v,
                "0 with a jerk limit (the smoothed motion starts and ends at rest)",
            ));
        }
    }
    let s0 = path.start();
    let pr = PathRanges::new(path);
    let mut w = CertWork {
        ranges: vec![[Iv::ZERO; D]; n],
        tmp: Vec::new(),
        q: vec![Iv::ZERO; n],
        qd: vec![Iv::ZERO; n],
        qdd: vec![Iv::ZERO; n],
        d1: vec![Iv::ZERO; n],
        ej: vec![Iv::ZERO; n],
        pq: vec![0.0; n],
        pqd: vec![0.0; n],
        pqdd: vec![0.0; n],
        pd1: vec![0.0; n],
        rnea: limits.torque.as_ref().map(|t| {
            let mut m = t.model.clone();
            if !t.friction {
                for j in m.joints_mut() {
                    j.friction = Friction::symmetric(0.0, 0.0);
                }
            }
            (IntervalRnea::new(&m), t.model.data(), m)
        }),
        tcp: limits
            .tcp_speed
            .as_ref()
            .map(|t| (IntervalTcp::new(&t.model), Work::new(&t.model))),
    };
    // The tightening of each kind of limit (velocity, acceleration, torque, tool speed).
    let (mut scale, mut speed, mut floor) = ([1.0f64; 4], 1.0f64, 0.0f64);
    let mut plain = None;
    let mut searched = false;
    let mut grid: Option<Vec<f64>> = None;
    let mut last: Option<Excess> = None;
    // The last tightening whose TOPP solve succeeded, and how often a failed one stepped back.
    // The local tightening (every limit, per grid interval of the TOPP solve) that the rounds
    // build where the smoothing exceeds a limit, as places for Limits::with_local_scale.
    let mut local: Vec<f64> = Vec::new();
    let mut solved = (scale, speed, local.clone());
    let mut retreats = 0;
    let said = |scale: &[f64; 4], speed: f64| {
        format!(
            "the velocity, acceleration, torque and tool-speed limits tightened to {:.4}, \
             {:.4}, {:.4} and {:.4} times, the velocities scaled by {speed:.4}",
            scale[0], scale[1], scale[2], scale[3]
        )
    };
    for round in 1..=MAX_ROUNDS {
        let lim = if scale == [1.0; 4] && speed == 1.0 && local.iter().all(|f| *f == 1.0) {
            limits.clone()
        } else {
            let mut places = limits.local_scale().to_vec();
            places.extend(local_places(grid.as_deref().unwrap_or(&[]), &local));
            scaled(limits, &scale, speed).with_local_scale(&places)?
        };
        let base = match parameterize(path, &lim, options) {
            Ok(b) => b,
            // A tightened solve can fail where the plain one holds (a torque limit tightened
            // toward gravity): step back half way toward the last tightening that solved.
            Err(Error::Infeasible { message }) if round > 1 => {
                if retreats < 3 {
                    retreats += 1;
                    for k in 0..4 {
                        scale[k] = 0.5 * (scale[k] + solved.0[k]);
                    }
                    speed = 0.5 * (speed + solved.1);
                    for (f, g) in local.iter_mut().zip(&solved.2) {
                        *f = (*f * g).sqrt();
                    }
                    continue;
                }
                return Err(Error::infeasible(format!(
                    "{message} (with {} to leave room for the jerk limit)",
                    said(&scale, speed)
                )));
            }
            Err(e) => return Err(e),
        };
        solved = (scale, speed, local.clone());
        if plain.is_none() {
            plain = Some(base.duration());
            grid = Some(base.grid().to_vec());
            local = vec![1.0; base.grid().len() - 1];
        }
        let bt = BaseTiming::new(&base);
        let win = match choose_window(&bt, s0, path, jerk, floor) {
            Ok(x) => x,
            Err(geo) if geo.is_infinite() => {
                let (j, v) = jerk
                    .upper
                    .iter()
                    .zip(&jerk.lower)
                    .map(|(u, l)| u.min(-l))
                    .enumerate()
                    .fold(
                        (0, f64::INFINITY),
                        |m, (j, v)| if v < m.1 { (j, v) } else { m },
                    );
                return Err(Error::invalid(
                    format!("jerk[{j}]"),
                    v,
                    format!(
                        "a jerk limit this path can meet: the first estimate of the smoothing \
                         window is over {MAX_WINDOW:e} times its {:.6} s motion",
                        base.duration()
                    ),
                ));
            }
            Err(geo) => {
                // The path's geometry needs more than the jerk limit at this speed: slow down
                // as a time scaling would (jerk ∝ speed³).
                speed *= (0.98 / geo.max(1.0 + 1e-6)).cbrt();
                floor = 0.0;
                continue;
            }
        };
        if round == 1 && !searched && win > SLOW_WHEN * base.duration() {
            // A window long against the motion: a slower TOPP result needs a shorter one (its
            // s̈ scales with the square of the speed), which can make the whole shorter.
            searched = true;
            let k = best_speed(path, limits, options, jerk, s0, base.duration() + win);
            if k < 1.0 {
                speed = k;
                continue;
            }
        }
        let (tau, c) = smooth(&bt, s0, win);
        let cert = certify(&tau, &c, path, &pr, limits, jerk, &mut w);
        let Some(worst) = cert.worst else {
            return Ok(JerkParameterization {
                base,
                plain: plain.unwrap_or(f64::NAN),
                window: win,
                scale,
                speed,
                local: local_places(grid.as_deref().unwrap_or(&[]), &local),
                rounds: round,
                boxes: cert.boxes,
                tau,
                c,
                velocity_peak: cert.velocity,
                acceleration_peak: cert.acceleration,
                jerk_peak: cert.jerk,
                torque_peak: cert.torque,
                tcp_peak: cert.tcp,
            });
        };
        if !worst.ratio.is_finite() {
            return Err(Error::infeasible(format!(
                "the model could not be evaluated at t = {:.6} s, s = {:.6}",
                worst.t, worst.s
            )));
        }
        last = Some(worst);
        let [rv, ra, rj, rt, rc] = cert.ratio;
        if round <= LOCAL_ROUNDS {
            // Where a limit fails at time t, the smoothed state averages the TOPP result over
            // [t - T, t]: every limit there (and a quarter window around) is tightened by the
            // excess (the smoothing's own excess scales with the timing it smooths), and a
            // little more so that the next round does not land on the limit.
            let g = grid.as_deref().unwrap_or(&[]);
            let mut need = vec![1.0f64; local.len()];
            let pad = 0.25 * win;
            for &(t, r) in &cert.places {
                let a = s0 + bt.s_at(t - win - pad);
                let b = s0 + bt.s_at(t + pad);
                let first = g.partition_point(|x| *x <= a).saturating_sub(1);
                for i in first..need.len() {
                    if g[i] > b {
                        break;
                    }
                    need[i] = need[i].max(r);
                }
            }
            for (f, r) in local.iter_mut().zip(&need) {
                if *r > 1.0 {
                    *f *= (1.0 - 1e-3) / r;
                }
            }
        } else {
            // The local tightening did not settle: each kind of limit that failed is tightened
            // everywhere by its excess.
            for (k, r) in [rv, ra, rt, rc].into_iter().enumerate() {
                if r > 1.0 {
                    scale[k] *= (1.0 - 1e-4) / r;
                }
            }
        }
        // The jerk over its limit between the samples: a longer window for its first term and
        // a slower motion for its geometric part (jerk ∝ speed³), each by the excess.
        floor = if rj > 1.0 {
            speed *= (1.0 - 1e-4) / rj.cbrt();
            win * rj * (1.0 + 1e-4)
        } else {
            0.0
        };
    }
    let why = last.map_or_else(
        || "the path's geometry needs more jerk than allowed at every speed tried".to_string(),
        |e| e.to_string(),
    );
    Err(Error::infeasible(format!(
        "the jerk-limited timing could not be certified in {MAX_ROUNDS} rounds: {why}; with {}",
        said(&scale, speed)
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn poly_range_is_sound_and_tight() {
        let mut tmp = Vec::new();
        let mut rnd = crate::test_rnd(7);
        for deg in 1..=6usize {
            for _ in 0..300 {
                let c: Vec<f64> = (0..deg).map(|_| 3.0 * rnd()).collect();
                let (a, b) = {
                    let (x, y) = (rnd(), rnd());
                    (x.min(y), x.max(y))
                };
                let r = poly_range(&c, a, b, &mut tmp);
                let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
                for i in 0..=2000 {
                    let x = a + (b - a) * i as f64 / 2000.0;
                    let v = soave_traj::poly::eval(&c, x);
                    lo = lo.min(v);
                    hi = hi.max(v);
                    assert!(v >= r.lo && v <= r.hi, "deg {deg}: {v} outside {r:?}");
                }
                if deg <= 4 {
                    // exact up to cubics (the sampled extremes are within the grid's error)
                    let tol = 1e-6 * (1.0 + hi.abs().max(lo.abs()));
                    assert!(
                        r.hi - hi <= tol && lo - r.lo <= tol,
                        "deg {deg}: {r:?} vs {lo} {hi}"
                    );
                }
            }
        }
    }
}
