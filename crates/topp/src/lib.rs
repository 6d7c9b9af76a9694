//! Time-optimal path parameterization (TOPP) by reachability analysis, with every limit
//! certified between grid points, not only at them.
//!
//! Given a joint path `q(s)` ([`JointPath`]) and per-joint velocity and acceleration limits
//! (asymmetric allowed, [`Limits`]), optionally joint torque limits through a robot's inverse
//! dynamics ([`Torque`]) and a tool-speed limit ([`TcpSpeed`]), [`parameterize`] finds the
//! fastest `s(t)` that keeps every limit. With `x = ṡ²` and `u = s̈`,
//!
//! ```text
//! q̇  = q'(s) ṡ                 → x ≤ (v / |q'|)²           (velocity)
//! q̈  = q'(s) u + q''(s) x      → a_lo ≤ q' u + q'' x ≤ a_hi (acceleration)
//! τ  = a(s) u + b(s) x + c(s) + friction                      (torque, see [`dynamics`])
//! |J_v q'| ṡ ≤ v_tcp           → x ≤ (v_tcp / |J_v q'|)²   (tool speed)
//! ```
//!
//! are linear in `(u, x)` (the viscous friction term is bounded linearly, soundly). On a grid
//! `s_0 < … < s_N` the path acceleration `u_i` is constant on each interval, so `x` is linear
//! in `s` there (`x_{i+1} = x_i + 2 Δ_i u_i`) and `s(t)` is a quadratic in `t`: the result is
//! exact between grid points. Each interval's constraints are imposed at both of its ends (with
//! the same `u_i`). A backward pass computes the controllable sets `K_i` (the `x_i` from which
//! the end is reachable); a forward pass takes the largest `u_i` that stays controllable. Each
//! step is a two-variable linear program, solved in closed form (the projection of the
//! constraint polygon on `x` is an intersection of half-lines, one per pair of an upper and a
//! lower bound on `u`), without allocating.
//!
//! The certificate: on each interval the joint acceleration `q' u + q'' x(s)` and the joint
//! velocity `q' √x(s)` are exact functions of `s` whose extremes (roots of their derivatives,
//! and the ends) are compared with the limits. The torque and the tool speed are bounded
//! rigorously between the grid points (module `bound`): their exact values at the ends, plus
//! `Δ²/8` times an enclosure of their second derivative along the interval (interval Taylor
//! jets of the Newton–Euler recursion over boxes of `s`, computed once per path and refined
//! where an interval near a limit needs it), with the viscous and Coulomb friction bounded
//! apart. An interval that exceeds a limit has its limits tightened by the excess, and the
//! passes run again until every interval holds; the velocity caps and the acceleration limits
//! are narrowed beforehand where the excess between grid points is known to be small, so that
//! the first solution mostly holds. A result is returned only when it holds.
//!
//! # References
//! H. Pham, Q.-C. Pham, "A New Approach to Time-Optimal Path Parameterization Based on
//! Reachability Analysis", IEEE T-RO 34(3), 2018.

// The passes index several parallel per-joint arrays with one index, as the formulas do.
#![allow(clippy::needless_range_loop)]

mod bound;
pub mod dynamics;
pub mod error;
pub mod jerk;
pub mod path;

pub use dynamics::{TcpSpeed, Torque};
pub use error::{Error, Result};
pub use jerk::{parameterize_jerk, Jerk, JerkParameterization};
pub use path::JointPath;

use dynamics::Work;
use std::sync::{Arc, Mutex, OnceLock};

/// Relative slack within which a point counts as satisfying a constraint in the LPs.
const LP_TOL: f64 = 1e-10;
/// Relative tolerance of the certificate (what "within the limit" means for the result).
const CERT_TOL: f64 = 1e-12;
/// The box that closes the LP's polygon when the constraints leave it open.
const BIG: f64 = 1e100;
/// How many rounds of certification (split or tighten, then solve again) at most.
const MAX_ROUNDS: usize = 60;

/// Per-joint velocity and acceleration limits; the lower ones are negative (asymmetric limits
/// allowed), an infinite limit is no limit. Torque limits and a tool-speed limit are optional.
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// Lowest joint velocity (< 0).
    pub velocity_lower: Vec<f64>,
    /// Highest joint velocity (> 0).
    pub velocity_upper: Vec<f64>,
    /// Lowest joint acceleration (< 0).
    pub acceleration_lower: Vec<f64>,
    /// Highest joint acceleration (> 0).
    pub acceleration_upper: Vec<f64>,
    /// Joint torques through the robot's inverse dynamics.
    pub torque: Option<Torque>,
    /// The tool-point speed.
    pub tcp_speed: Option<TcpSpeed>,
    /// Places where every limit is tightened: `(s_from, s_to, factor)`, see
    /// [`Limits::with_local_scale`].
    local: Vec<(f64, f64, f64)>,
}
impl Limits {
    /// Symmetric limits `|q̇_j| ≤ v_j`, `|q̈_j| ≤ a_j`.
    ///
    /// # Errors
    /// As [`Limits::asymmetric`].
    pub fn symmetric(v: &[f64], a: &[f64]) -> Result<Self> {
        Self::asymmetric(
            &v.iter().map(|x| -x).collect::<Vec<_>>(),
            v,
            &a.iter().map(|x| -x).collect::<Vec<_>>(),
            a,
        )
    }

    /// Asymmetric limits `vl_j ≤ q̇_j ≤ vu_j`, `al_j ≤ q̈_j ≤ au_j`.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for vectors of different lengths or empty ones;
    /// [`Error::InvalidParameter`] for an upper limit that is not > 0 (or NaN), a lower one that
    /// is not < 0.
    pub fn asymmetric(vl: &[f64], vu: &[f64], al: &[f64], au: &[f64]) -> Result<Self> {
        let n = vu.len();
        if n == 0 {
            return Err(Error::input(
                "velocity_upper",
                "is empty; one limit per joint is needed",
            ));
        }
        for (name, v) in [
            ("velocity_lower", vl),
            ("acceleration_lower", al),
            ("acceleration_upper", au),
        ] {
            if v.len() != n {
                return Err(Error::input(
                    name,
                    format!(
                        "has {} entries; velocity_upper has {n}, one per joint",
                        v.len()
                    ),
                ));
            }
        }
        for (name, v, upper) in [
            ("velocity_upper", vu, true),
            ("acceleration_upper", au, true),
            ("velocity_lower", vl, false),
            ("acceleration_lower", al, false),
        ] {
            for (j, &x) in v.iter().enumerate() {
                let ok = if upper { x > 0.0 } else { x < 0.0 };
                if !ok {
                    return Err(Error::invalid(
                        format!("{name}[{j}]"),
                        x,
                        if upper {
                            "a number > 0 (inf for none)"
                        } else {
                            "a number < 0 (-inf for none)"
                        },
                    ));
                }
            }
        }
        Ok(Self {
            velocity_lower: vl.to_vec(),
            velocity_upper: vu.to_vec(),
            acceleration_lower: al.to_vec(),
            acceleration_upper: au.to_vec(),
            torque: None,
            tcp_speed: None,
            local: Vec::new(),
        })
    }

    /// These limits and joint torque limits through a robot's inverse dynamics.
    #[must_use]
    pub fn with_torque(mut self, torque: Torque) -> Self {
        self.torque = Some(torque);
        self
    }

    /// These limits and a limit on the tool-point speed.
    #[must_use]
    pub fn with_tcp_speed(mut self, tcp: TcpSpeed) -> Self {
        self.tcp_speed = Some(tcp);
        self
    }

    /// Checks the models against the path's joint count.
    fn check_models(&self, n: usize) -> Result<()> {
        if let Some(t) = &self.torque {
            if t.model.dof() != n {
                return Err(Error::input(
                    "torque",
                    format!(
                        "is for a robot of {} joints; the path has {n}",
                        t.model.dof()
                    ),
                ));
            }
        }
        if let Some(t) = &self.tcp_speed {
            if t.model.dof() != n {
                return Err(Error::input(
                    "tcp_speed",
                    format!(
                        "is for a robot of {} joints; the path has {n}",
                        t.model.dof()
                    ),
                ));
            }
        }
        Ok(())
    }

    /// These limits tightened in places: on every grid interval that overlaps
    /// `[s_from, s_to]` of an entry, every limit (velocity, acceleration, torque, tool speed) is
    /// multiplied by its `factor` (the smallest where entries overlap). The jerk smoothing
    /// leaves room with it where its average would exceed a limit.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a factor outside `(0, 1]` or an `s_to` below `s_from`
    /// (or NaN).
    pub fn with_local_scale(mut self, places: &[(f64, f64, f64)]) -> Result<Self> {
        for (k, &(a, b, f)) in places.iter().enumerate() {
            if !(f > 0.0 && f <= 1.0) {
                return Err(Error::invalid(
                    format!("local_scale[{k}].factor"),
                    f,
                    "a factor in (0, 1]",
                ));
            }
            if b.is_nan() || a.is_nan() || b < a {
                return Err(Error::invalid(
                    format!("local_scale[{k}].s_to"),
                    b,
                    format!("a path parameter >= s_from = {a}"),
                ));
            }
        }
        self.local = places.to_vec();
        Ok(self)
    }

    /// The places of [`Limits::with_local_scale`].
    #[must_use]
    pub fn local_scale(&self) -> &[(f64, f64, f64)] {
        &self.local
    }

    /// The factor of each grid interval from the local scale (1 where none applies).
    fn interval_scales(&self, s: &[f64]) -> Vec<f64> {
        let mut sc = vec![1.0; s.len() - 1];
        for &(a, b, f) in &self.local {
            // The intervals [s_i, s_i+1] that overlap [a, b].
            let first = s.partition_point(|x| *x <= a).saturating_sub(1);
            for i in first..sc.len() {
                if s[i] > b {
                    break;
                }
                if s[i + 1] >= a {
                    sc[i] = f64::min(sc[i], f);
                }
            }
        }
        sc
    }

    fn dof(&self) -> usize {
        self.velocity_upper.len()
    }
}

/// Options of [`parameterize`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Number of grid intervals on `s` (the path's breaks are added to it).
    pub grid: usize,
    /// Path velocity `ṡ` at the start (≥ 0).
    pub start_speed: f64,
    /// Path velocity `ṡ` at the end (≥ 0).
    pub end_speed: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            grid: 1000,
            start_speed: 0.0,
            end_speed: 0.0,
        }
    }
}

/// Which kind of limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Joint velocity.
    Velocity,
    /// Joint acceleration.
    Acceleration,
    /// Joint torque (inverse dynamics).
    Torque,
    /// Tool-point speed (not a joint's: `joint` is 0).
    TcpSpeed,
}

/// One limit of one joint: its kind, the joint and the side (upper or lower).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Constraint {
    /// Velocity or acceleration.
    pub kind: Kind,
    /// The joint (0-based).
    pub joint: usize,
    /// The upper limit (else the lower one).
    pub upper: bool,
}

impl Constraint {
    fn new(kind: Kind, joint: usize, upper: bool) -> Self {
        Self { kind, joint, upper }
    }
}

impl std::fmt::Display for Constraint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let kind = match self.kind {
            Kind::Velocity => "velocity",
            Kind::Acceleration => "acceleration",
            Kind::Torque => "torque",
            Kind::TcpSpeed => return write!(f, "tool speed limit"),
        };
        let side = if self.upper { "upper" } else { "lower" };
        write!(f, "joint {} {kind} ({side} limit)", self.joint)
    }
}

/// A place where the path velocity falls to zero inside the path, and the limits that hold it
/// there.
#[derive(Debug, Clone, PartialEq)]
pub struct Stop {
    /// Where on the path.
    pub s: f64,
    /// The limits active there (empty when none is: the path itself forces it).
    pub binding: Vec<Constraint>,
}

/// A half-plane `a u + b x ≤ c`, with the limit it comes from (`None`: a structural one).
#[derive(Debug, Clone, Copy)]
struct Half {
    a: f64,
    b: f64,
    c: f64,
    tag: Option<Constraint>,
}

impl Half {
    fn slack(&self, u: f64, x: f64) -> f64 {
        self.c - self.a * u - self.b * x
    }
    fn holds(&self, u: f64, x: f64) -> bool {
        let scale = (self.a * u).abs() + (self.b * x).abs() + self.c.abs();
        self.slack(u, x) >= -LP_TOL * scale
    }
}

/// Maximizes `wu u + wx x` over the polygon by enumerating the vertices (exact; the polygon is
/// closed by a `BIG` box). `None` when empty.
fn lp(h: &[Half], wu: f64, wx: f64) -> Option<(f64, f64)> {
    let mut best: Option<(f64, f64, f64)> = None;
    for i in 0..h.len() {
        for k in i + 1..h.len() {
            let (p, q) = (&h[i], &h[k]);
            let det = p.a * q.b - p.b * q.a;
            let norm = (p.a.hypot(p.b)) * (q.a.hypot(q.b));
            if det.abs() <= 1e-14 * norm {
                continue;
            }
            let u = (p.c * q.b - p.b * q.c) / det;
            let x = (p.a * q.c - p.c * q.a) / det;
            if !(u.is_finite() && x.is_finite() && h.iter().all(|c| c.holds(u, x))) {
                continue;
            }
            let v = wu * u + wx * x;
            if best.is_none_or(|b| v > b.0) {
                best = Some((v, u, x));
            }
        }
    }
    best.map(|b| (b.1, b.2))
}

/// The polygon as bounds on `u` that are linear in `x` (`u ≤ pc - pb x` for each row with
/// `a > 0`, `u ≥ qc - qb x` for each with `a < 0`) and plain bounds on `x`; reused buffers.
#[derive(Default)]
struct Rows {
    up: Vec<(f64, f64)>,
    dn: Vec<(f64, f64)>,
    lo: f64,
    hi: f64,
    empty: bool,
}

/// `g(x) = min_p (pc - pb x) - max_q (qc - qb x)`, the room left for `u` at `x`, with the slopes
/// of the active rows (`left`: the one-sided derivative from the left, else from the right)
/// and a rounding tolerance.
fn room(r: &Rows, x: f64, left: bool) -> (f64, f64, f64) {
    let (mut uv, mut ub) = (f64::INFINITY, 0.0);
    for &(c, b) in &r.up {
        let v = c - b * x;
        // Ties: from the left the line that falls fastest leftwards (smallest b) is the min.
        if v < uv || (v == uv && (b < ub) == left) {
            uv = v;
            ub = b;
        }
    }
    let (mut lv, mut lb) = (f64::NEG_INFINITY, 0.0);
    for &(c, b) in &r.dn {
        let v = c - b * x;
        if v > lv || (v == lv && (b > lb) == left) {
            lv = v;
            lb = b;
        }
    }
    let tol = LP_TOL * (uv.abs() + lv.abs());
    (uv - lv, lb - ub, tol)
}

/// The range of `x` over the polygon, `None` when empty. `g` above is concave and piecewise
/// linear in `x`, so Newton's method on it from the far end of the plain bounds reaches the
/// extreme root exactly in finitely many steps (each step lands on a new piece, never beyond
/// the root: the tangent of a concave function lies above it). `O(m)` per step, a few steps;
/// [`x_range_pairs`] (all pairs) is the fallback should it not settle.
#[cfg(test)]
fn x_range(h: &[Half], r: &mut Rows) -> Option<(f64, f64)> {
    r.clear();
    for c in h {
        r.add(c.a, c.b, f64::NEG_INFINITY, c.c);
    }
    r.range().unwrap_or_else(|()| x_range_pairs(h))
}

impl Rows {
    fn clear(&mut self) {
        self.up.clear();
        self.dn.clear();
        self.lo = f64::NEG_INFINITY;
        self.hi = f64::INFINITY;
        self.empty = false;
    }

    /// Adds `lo ≤ a u + b x ≤ hi` (either side may be infinite).
    #[inline(always)]
    fn add(&mut self, a: f64, b: f64, lo: f64, hi: f64) {
        if a != 0.0 {
            let t = 1.0 / a;
            let pb = b * t;
            let (top, bottom) = if a > 0.0 { (hi, lo) } else { (lo, hi) };
            if top.is_finite() {
                self.up.push((top * t, pb));
            }
            if bottom.is_finite() {
                self.dn.push((bottom * t, pb));
            }
        } else if b != 0.0 {
            let (xhi, xlo) = if b > 0.0 {
                (hi / b, lo / b)
            } else {
                (lo / b, hi / b)
            };
            self.hi = self.hi.min(xhi);
            self.lo = self.lo.max(xlo);
        } else if hi < 0.0 || lo > 0.0 {
            self.empty = true;
        }
    }

    /// The range of `x` by Newton's method (see [`x_range`]); `Err` where the pairs must
    /// decide.
    fn range(&self) -> std::result::Result<Option<(f64, f64)>, ()> {
        let (lo, hi) = (self.lo, self.hi);
        if self.empty {
            return Ok(None);
        }
        // From the closing box (x ≤ BIG) a Newton step would lose every digit: let the pairs
        // find the top where no finite cap bounds x (no velocity limit).
        if !(lo.is_finite() && hi < 0.5 * BIG) || self.up.is_empty() || self.dn.is_empty() {
            return Err(());
        }
        let mut top = None;
        let mut x = hi;
        for _ in 0..64 {
            let (g, slope, tol) = room(self, x, true);
            if g >= -tol {
                top = Some(x);
                break;
            }
            if slope >= 0.0 {
                return if x >= lo { Ok(None) } else { Err(()) };
            }
            let next = x - g / slope;
            if next.is_nan() || next >= x || next < lo - LP_TOL * lo.abs().max(hi.abs()) {
                // No progress (rounding) or past the lower bound: let the exact pairs decide.
                return Err(());
            }
            x = next;
        }
        let top = top.ok_or(())?;
        let mut bottom = None;
        let mut x = lo;
        for _ in 0..64 {
            let (g, slope, tol) = room(self, x, false);
            if g >= -tol {
                bottom = Some(x);
                break;
            }
            if slope <= 0.0 {
                return Err(());
            }
            let next = x - g / slope;
            if next.is_nan() || next <= x || next > top {
                return Err(());
            }
            x = next;
        }
        let bottom = bottom.ok_or(())?;
        Ok(Some((bottom.min(top), top)))
    }
}

/// The range of `x` over the polygon (its projection), `None` when empty. Exact and
/// `O(m_+ m_-)`: `x` is feasible when every constraint with `a > 0` (an upper bound on `u`)
/// lies above every one with `a < 0` (a lower bound), and each such pair is a half-line in `x`.
fn x_range_pairs(h: &[Half]) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    // How far `lo` may exceed `hi` by rounding alone: the tolerances of the pairs that set them.
    let (mut hi_slack, mut lo_slack) = (0.0f64, 0.0f64);
    for c in h.iter().filter(|c| c.a == 0.0) {
        if c.b > 0.0 {
            hi = hi.min(c.c / c.b);
        } else if c.b < 0.0 {
            lo = lo.max(c.c / c.b);
        } else if c.c < 0.0 {
            return None;
        }
    }
    for p in h.iter().filter(|c| c.a > 0.0) {
        let (pc, pb) = (p.c / p.a, p.b / p.a);
        for q in h.iter().filter(|c| c.a < 0.0) {
            let (qc, qb) = (q.c / q.a, q.b / q.a);
            // (pc - pb x) - (qc - qb x) >= 0  <=>  alpha - beta x >= 0
            let alpha = pc - qc;
            let beta = pb - qb;
            let tol = LP_TOL * (pc.abs() + qc.abs());
            if beta.abs() <= 1e-14 * (pb.abs() + qb.abs()) {
                if alpha < -tol {
                    return None;
                }
            } else if beta > 0.0 {
                if alpha / beta < hi {
                    hi = alpha / beta;
                    hi_slack = tol / beta;
                }
            } else {
                if alpha / beta > lo {
                    lo = alpha / beta;
                    lo_slack = -tol / beta;
                }
            }
        }
    }
    (lo <= hi + hi_slack + lo_slack + LP_TOL * lo.abs()).then_some((lo.min(hi), hi))
}

/// The time-optimal parameterization: `s(t)` piecewise quadratic on the grid.
#[derive(Debug, Clone)]
pub struct Parameterization {
    path: JointPath,
    s: Vec<f64>,
    x: Vec<f64>,
    u: Vec<f64>,
    t: Vec<f64>,
    stops: Vec<Stop>,
    rounds: usize,
    velocity_peak: Vec<f64>,
    acceleration_peak: Vec<f64>,
    torque_peak: Option<TorqueRange>,
    tcp_peak: Option<f64>,
}

/// What narrowing the certified torque range needs: the grid's decomposition, the enclosures
/// computed so far, the solution and the certificate's bounds per interval and joint.
struct RangeWork {
    pre: Pre,
    torque: Torque,
    enc: bound::Enclosures,
    x: Vec<f64>,
    u: Vec<f64>,
    tlo: Vec<f64>,
    thi: Vec<f64>,
}

/// The certified torque range of a result, narrowed to within [`bound::RANGE_SLACK`] of the
/// limits of the torque reached on first request (shared by the clones of a result).
#[derive(Clone)]
struct TorqueRange {
    range: Arc<OnceLock<(Vec<f64>, Vec<f64>)>>,
    work: Arc<Mutex<Option<Box<RangeWork>>>>,
}

impl TorqueRange {
    fn new(work: RangeWork) -> Self {
        Self {
            range: Arc::new(OnceLock::new()),
            work: Arc::new(Mutex::new(Some(Box::new(work)))),
        }
    }

    fn get(&self) -> &(Vec<f64>, Vec<f64>) {
        self.range.get_or_init(|| {
            let mut guard = self
                .work
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            let w = guard.as_mut().expect("the range is narrowed once");
            let RangeWork {
                pre,
                torque,
                enc,
                x,
                u,
                tlo,
                thi,
            } = &mut **w;
            bound::tighten_range(pre, torque, enc, x, u, tlo, thi);
            let n = pre.n;
            let m = pre.intervals();
            let lo = (0..n)
                .map(|j| (0..m).fold(f64::INFINITY, |a, i| a.min(tlo[i * n + j])))
                .collect();
            let hi = (0..n)
                .map(|j| (0..m).fold(f64::NEG_INFINITY, |a, i| a.max(thi[i * n + j])))
                .collect();
            *guard = None;
            (lo, hi)
        })
    }
}

impl std::fmt::Debug for TorqueRange {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.range.get() {
            Some(r) => write!(f, "TorqueRange({r:?})"),
            None => write!(f, "TorqueRange(not narrowed yet)"),
        }
    }
}

impl Parameterization {
    /// Duration of the motion \[s\].
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.t[self.t.len() - 1]
    }

    /// The grid on `s`.
    #[must_use]
    pub fn grid(&self) -> &[f64] {
        &self.s
    }

    /// `ṡ²` at the grid points.
    #[must_use]
    pub fn path_speed_squared(&self) -> &[f64] {
        &self.x
    }

    /// The constant `s̈` of each grid interval.
    #[must_use]
    pub fn path_acceleration(&self) -> &[f64] {
        &self.u
    }

    /// The times of the grid points.
    #[must_use]
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// Where the path velocity falls to zero inside the path, and why.
    #[must_use]
    pub fn stops(&self) -> &[Stop] {
        &self.stops
    }

    /// How many rounds of solve-and-certify it took (1: the first solution held).
    #[must_use]
    pub fn rounds(&self) -> usize {
        self.rounds
    }

    /// The certified largest |q̇_j| over the whole motion, per joint.
    #[must_use]
    pub fn velocity_peaks(&self) -> &[f64] {
        &self.velocity_peak
    }

    /// The certified largest |q̈_j| over the whole motion, per joint.
    #[must_use]
    pub fn acceleration_peaks(&self) -> &[f64] {
        &self.acceleration_peak
    }

    /// The lowest and highest torque per joint over the motion (with torque limits only): the
    /// certificate's bounds, which hold between the grid points as well as at them. On the
    /// first call they are narrowed (sub-intervals, finer enclosures) until each is within
    /// 0.5 % of its limit of the torque reached at the grid points, or as close as 64
    /// sub-intervals of single-interval enclosures get; that costs about as much again as the
    /// certificate itself, which is why it waits to be asked for.
    #[must_use]
    pub fn torque_range(&self) -> Option<(&[f64], &[f64])> {
        self.torque_peak.as_ref().map(|r| {
            let (a, b) = r.get();
            (a.as_slice(), b.as_slice())
        })
    }

    /// The highest tool-point speed over the motion (with a tool-speed limit only): the
    /// certificate's bound, between the grid points too.
    #[must_use]
    pub fn tcp_speed_peak(&self) -> Option<f64> {
        self.tcp_peak
    }

    /// The path.
    #[must_use]
    pub fn path(&self) -> &JointPath {
        &self.path
    }

    /// `(s, ṡ, s̈)` at time `t` (clamped to `[0, duration]`).
    #[must_use]
    pub fn path_state(&self, t: f64) -> (f64, f64, f64) {
        let t = t.clamp(0.0, self.duration());
        let n = self.u.len();
        let i = match self.t[1..n].binary_search_by(|b| b.total_cmp(&t)) {
            Ok(i) => i + 1,
            Err(i) => i,
        };
        let tau = t - self.t[i];
        let (v0, u) = (self.x[i].sqrt(), self.u[i]);
        let s = (self.s[i] + v0 * tau + 0.5 * u * tau * tau).clamp(self.s[i], self.s[i + 1]);
        let sd = (v0 + u * tau).max(0.0);
        (s, sd, u)
    }

    /// Joint positions, velocities and accelerations at time `t` into the three slices (each
    /// `dof` long). Allocates nothing.
    pub fn eval_into(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let (s, sd, u) = self.path_state(t);
        self.path.eval_into(s, q, qd, qdd);
        for j in 0..q.len() {
            let (d1, d2) = (qd[j], qdd[j]);
            qd[j] = d1 * sd;
            qdd[j] = d1 * u + d2 * sd * sd;
        }
    }
}

/// Everything the passes need, computed once per grid: per interval end (index `2 i + k`,
/// `k = 0` at `s_i`, `1` at `s_{i+1}`, both from interval `i`'s piece) the path derivatives
/// and the torque decomposition, per interval its piece and its local polynomials.
struct Pre {
    n: usize,
    s: Vec<f64>,
    piece: Vec<usize>,
    d1: Vec<f64>,
    d2: Vec<f64>,
    /// Torque: `a`, `b`, `c`, viscous `fv q'` (per end and joint).
    ta: Vec<f64>,
    tb: Vec<f64>,
    tc: Vec<f64>,
    tv: Vec<f64>,
    /// The largest and smallest Coulomb term on each interval (per interval and joint): the
    /// values it takes where `q̇_j` is positive, negative, and zero (at rest).
    tfu: Vec<f64>,
    tfl: Vec<f64>,
    /// `|J_v q'|` per end.
    gain: Vec<f64>,
    /// Joint `j`'s polynomial on interval `i` in powers of `s - s_i`: `local[(i n + j) o ..]`.
    local: Vec<f64>,
    order: usize,
    /// The first place where gravity alone is outside a torque limit: (joint, s, c, limit).
    gravity: Option<(usize, f64, f64, f64)>,
    /// Per end: the cap on `x` by the velocity and tool-speed limits (unscaled), and its limit.
    cap: Vec<f64>,
    cap_tag: Vec<Option<Constraint>>,
    /// Per interval and joint: how much its acceleration limits are narrowed so that the
    /// acceleration between the grid points stays within them (`bound::acceleration_margin`).
    amargin: Vec<f64>,
    /// Where the torque rows leave the certificate's curvature margin (`torque_margins`).
    tm: Margins,
    /// Per interval and joint: whether its torque can come near the upper (bit 0) or lower
    /// (bit 1) limit (`torque_margins`); per interval a guess of the fastest `x` (the most the
    /// torque limits and velocity caps allow at `u = 0`, at the faster end).
    near: Vec<u8>,
    guess: Vec<f64>,
}

/// The curvature margins of the torque rows: per box of grid intervals and joint the parts
/// `max(0, -T0.lo), max(0, T0.hi), max(0, -T1.lo), max(0, T1.hi), max(0, -T2.lo),
/// max(0, T2.hi)` of the enclosures `T0 ⊇ a'' + 4 b'`, `T1 ⊇ b''`, `T2 ⊇ c''` over the box, the
/// box of each interval, and per interval and joint the sides that leave one (bit 0: the upper
/// limit, bit 1: the lower one). Empty: none.
#[derive(Default)]
struct Margins {
    box_of: Vec<u32>,
    terms: Vec<[f64; 6]>,
    on: Vec<u8>,
}

impl Pre {
    fn intervals(&self) -> usize {
        self.s.len() - 1
    }
}

/// How far a torque can go on an interval, for `torque_margins`, at each end while the
/// decomposition there is at hand: with `X` the velocity cap (of the joint that moves fastest
/// for its limit) and `U` the largest `|u|` the acceleration limits of the joint that moves
/// fastest allow at `X`, the torque stays within `c + Coulomb ± (|a| U + |fv q'| √X)` plus
/// `b X` where that raises (lowers) it; a side is near where that comes within 8 times
/// [`MARGIN_SHARE`] of its limit (the largest margin a side leaves).
struct Near {
    /// Per joint: 1 / the velocity limit on each side of `q'`, the acceleration bound, and
    /// what counts as near each torque limit.
    inv_v: Vec<[f64; 2]>,
    acc: Vec<f64>,
    upper: Vec<f64>,
    lower: Vec<f64>,
    tu: Vec<f64>,
    tl: Vec<f64>,
    viscous: bool,
    /// The last end's torque reach per joint (without Coulomb), its guess of x, and whether
    /// X and U bounded it: an interval's start on the same piece as the previous interval's
    /// end is the same point.
    hi: Vec<f64>,
    lo: Vec<f64>,
    y: f64,
    bounded: bool,
}

impl Near {
    fn new(lim: &Limits, t: &Torque, wide: bool) -> Self {
        let n = lim.dof();
        let share = 8.0 * MARGIN_SHARE + if wide { 0.02 } else { 0.0 };
        Self {
            inv_v: (0..n)
                .map(|j| [1.0 / lim.velocity_upper[j], -1.0 / lim.velocity_lower[j]])
                .collect(),
            acc: (0..n)
                .map(|j| lim.acceleration_upper[j].max(-lim.acceleration_lower[j]))
                .collect(),
            upper: (0..n)
                .map(|j| t.upper[j] - share * t.upper[j].abs())
                .collect(),
            lower: (0..n)
                .map(|j| t.lower[j] + share * t.lower[j].abs())
                .collect(),
            tu: t.upper.clone(),
            tl: t.lower.clone(),
            viscous: t.friction,
            hi: vec![0.0; n],
            lo: vec![0.0; n],
            y: 0.0,
            bounded: false,
        }
    }

    /// The bits of `Pre::near` and the guess of `Pre::guess` at end `e` (ORed and maxed into
    /// its interval's).
    fn end(&mut self, pre: &mut Pre, e: usize, same: bool) {
        let n = pre.n;
        let i = e / 2;
        if !same {
            self.reach(pre, e);
        }
        let (fu, fl) = (&pre.tfu[i * n..(i + 1) * n], &pre.tfl[i * n..(i + 1) * n]);
        let near = &mut pre.near[i * n..(i + 1) * n];
        let b = !self.bounded;
        for j in 0..n {
            near[j] |= u8::from(b || self.hi[j] + fu[j] >= self.upper[j])
                | (u8::from(b || self.lo[j] + fl[j] <= self.lower[j]) << 1);
        }
        pre.guess[i] = pre.guess[i].max(self.y);
    }

    /// The reach of each joint's torque at end `e`, and the guess there.
    fn reach(&mut self, pre: &Pre, e: usize) {
        let n = pre.n;
        let i = e / 2;
        let r = e * n..(e + 1) * n;
        let (d1, d2) = (&pre.d1[r.clone()], &pre.d2[r.clone()]);
        // The joints that move fastest, for their velocity limit and outright.
        let (mut fv, mut fa, mut ja) = (0.0f64, 0.0f64, 0);
        for j in 0..n {
            fv = fv.max((d1[j] * self.inv_v[j][usize::from(d1[j] < 0.0)]).abs());
            if d1[j].abs() > fa {
                (fa, ja) = (d1[j].abs(), j);
            }
        }
        let x = if fv > 0.0 {
            let r = 1.0 / fv;
            r * r
        } else {
            f64::INFINITY
        };
        // (u, x) within 0 ≤ x ≤ X and joint ja's acceleration limits: a parallelogram, whose
        // corners are u = ±u0 at x = 0 and u = u1, u2 at x = X.
        let (u0, u1, u2) = if fa > 0.0 {
            let (r, q2, acc) = (1.0 / d1[ja], d2[ja] * x, self.acc[ja]);
            (acc * r.abs(), (acc - q2) * r, (-acc - q2) * r)
        } else {
            (f64::INFINITY, 0.0, 0.0)
        };
        self.bounded = x.is_finite() && u0.is_finite();
        let rx = if self.viscous { x.sqrt() } else { 0.0 };
        let (ta, tb, tc, tv) = (
            &pre.ta[r.clone()],
            &pre.tb[r.clone()],
            &pre.tc[r.clone()],
            &pre.tv[r],
        );
        let (fu, fl) = (&pre.tfu[i * n..(i + 1) * n], &pre.tfl[i * n..(i + 1) * n]);
        // The guess as a fraction num / den (den > 0), the fastest over the torque limits.
        let (mut num, mut den) = (x.min(1e300), 1.0f64);
        for j in 0..n {
            let (a, b, c) = (ta[j], tb[j], tc[j]);
            let (f0, f1, f2) = (a.abs() * u0, a * u1 + b * x, a * u2 + b * x);
            let w = tv[j].abs() * rx;
            self.hi[j] = c + w + f0.max(f1).max(f2);
            self.lo[j] = c - w + (-f0).min(f1).min(f2);
            let room = if b > 0.0 {
                (self.tu[j] - c - fu[j]).max(0.0)
            } else {
                (c + fl[j] - self.tl[j]).max(0.0)
            };
            let bb = b.abs();
            if bb > 0.0 && room * den < num * bb {
                (num, den) = (room, bb);
            }
        }
        self.y = num / den;
    }
}

pub(crate) fn precompute(path: &JointPath, s: Vec<f64>, lim: &Limits) -> Pre {
    let n = path.dof();
    let m = s.len() - 1;
    let order = path.order();
    let mut pre = Pre {
        n,
        piece: Vec::with_capacity(m),
        d1: vec![0.0; 2 * m * n],
        d2: vec![0.0; 2 * m * n],
        ta: Vec::new(),
        tb: Vec::new(),
        tc: Vec::new(),
        tv: Vec::new(),
        tfu: Vec::new(),
        tfl: Vec::new(),
        gain: Vec::new(),
        local: vec![0.0; m * n * order],
        order,
        gravity: None,
        cap: Vec::new(),
        cap_tag: Vec::new(),
        amargin: Vec::new(),
        tm: Margins::default(),
        near: Vec::new(),
        guess: Vec::new(),
        s,
    };
    let mut q = vec![0.0; 2 * m * n];
    for i in 0..m {
        let (s0, s1) = (pre.s[i], pre.s[i + 1]);
        let k = path.piece_index(0.5 * (s0 + s1));
        pre.piece.push(k);
        for (e, se) in [(0, s0), (1, s1)] {
            let r = (2 * i + e) * n..(2 * i + e + 1) * n;
            let (qq, d1, d2) = (&mut q[r.clone()], &mut pre.d1[r.clone()], &mut pre.d2[r]);
            path.eval_in_piece(k, se, qq, d1, d2);
        }
        for j in 0..n {
            let at = (i * n + j) * order;
            path.local_into(k, j, s0, &mut pre.local[at..at + order]);
        }
    }
    if let Some(t) = &lim.torque {
        let len = 2 * m * n;
        pre.ta = vec![0.0; len];
        pre.tb = vec![0.0; len];
        pre.tc = vec![0.0; len];
        pre.tv = vec![0.0; len];
        pre.tfu = vec![0.0; m * n];
        pre.tfl = vec![0.0; m * n];
        // Without friction the Coulomb envelope is 0 (as filled): no signs of q' to find.
        if t.friction {
            let mut roots = Vec::new();
            for i in 0..m {
                for j in 0..n {
                    let (pos, neg) = signs_on(&pre, i, j, &mut roots);
                    let (fu, fl) = coulomb_envelope(t, j, pos, neg);
                    pre.tfu[i * n + j] = fu;
                    pre.tfl[i * n + j] = fl;
                }
            }
        }
        let mut w = Work::new(&t.model);
        let fr: Vec<_> = t.model.joints().iter().map(|j| j.friction).collect();
        let (mut a, mut b, mut c) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        pre.near = vec![0; m * n];
        pre.guess = vec![0.0; m];
        // On fine grids the reach is taken at every `stride`-th point only (the torque changes
        // little over a few intervals there), with a wider allowance.
        let stride = (m / 1000).max(1);
        let mut near = Near::new(lim, t, stride > 1);
        for e in 0..2 * m {
            let r = e * n..(e + 1) * n;
            // An interval's start shares the previous interval's end when both lie on one piece.
            let same = e % 2 == 0 && e > 0 && pre.piece[e / 2] == pre.piece[e / 2 - 1];
            if same {
                let p = (e - 1) * n;
                for j in 0..n {
                    pre.ta[e * n + j] = pre.ta[p + j];
                    pre.tb[e * n + j] = pre.tb[p + j];
                    pre.tc[e * n + j] = pre.tc[p + j];
                }
            } else {
                dynamics::decompose_fused(
                    &t.model,
                    &mut w,
                    &q[r.clone()],
                    &pre.d1[r.clone()],
                    &pre.d2[r.clone()],
                    &mut a,
                    &mut b,
                    &mut c,
                );
                pre.ta[r.clone()].copy_from_slice(&a);
                pre.tb[r.clone()].copy_from_slice(&b);
                pre.tc[r.clone()].copy_from_slice(&c);
            }
            for j in 0..n {
                let d1 = pre.d1[e * n + j];
                let f = &fr[j];
                if t.friction {
                    pre.tv[e * n + j] = f.viscous * d1;
                }
                let c = pre.tc[e * n + j];
                if pre.gravity.is_none() {
                    let s = pre.s[e / 2 + e % 2];
                    if c > t.upper[j] {
                        pre.gravity = Some((j, s, c, t.upper[j]));
                    } else if c < t.lower[j] {
                        pre.gravity = Some((j, s, c, t.lower[j]));
                    }
                }
            }
            if stride == 1 {
                near.end(&mut pre, e, same);
            }
        }
        if stride > 1 {
            for i in (0..m).step_by(stride) {
                near.reach(&pre, 2 * i);
                for k in i..(i + stride).min(m) {
                    near.end(&mut pre, 2 * k, true);
                }
            }
        }
    }
    if let Some(t) = &lim.tcp_speed {
        pre.gain = vec![0.0; 2 * m];
        let mut w = Work::new(&t.model);
        for e in 0..2 * m {
            let r = e * n..(e + 1) * n;
            pre.gain[e] = dynamics::tcp_gain(&t.model, &mut w, &q[r.clone()], &pre.d1[r]);
        }
    }
    pre.cap = vec![f64::INFINITY; 2 * m];
    pre.cap_tag = vec![None; 2 * m];
    // The velocity caps hold between the grid points too (bound::velocity_caps), so that the
    // certificate of the joint velocities passes without another round.
    let mut buf = CertBuf::default();
    for i in 0..m {
        for (k, (c, j)) in bound::velocity_caps(&pre, lim, i, &mut buf)
            .into_iter()
            .enumerate()
        {
            let e = 2 * i + k;
            if let Some(j) = j {
                pre.cap[e] = c;
                pre.cap_tag[e] = Some(Constraint {
                    kind: Kind::Velocity,
                    joint: j,
                    upper: pre.d1[e * n + j] > 0.0,
                });
            }
        }
    }
    let mut am = vec![0.0; m * n];
    for (i, row) in am.chunks_mut(n).enumerate() {
        bound::acceleration_margin(&pre, lim, i, row);
    }
    pre.amargin = am;
    for e in 0..2 * m {
        if let Some(t) = &lim.tcp_speed {
            let g = pre.gain[e];
            if g > 0.0 {
                let c = (t.speed / g).powi(2);
                if c < pre.cap[e] {
                    pre.cap[e] = c;
                    pre.cap_tag[e] = Some(Constraint {
                        kind: Kind::TcpSpeed,
                        joint: 0,
                        upper: true,
                    });
                }
            }
        }
    }
    pre
}

/// Where the linear bounds of the viscous term touch, per interval `i` at `TANGENT i ..`: the
/// tangent points at its two ends (`ṡ²`), the range `[lo, hi]` of `x_{i+1}` over which the
/// chord at its far end holds (`K_{i+1}`, or `[0, ∞)`: up to the velocity cap), and a second
/// pair of tangent points for the slow end of `K_i` (0: none; see `refine_tangents`); empty:
/// leave the viscous term out.
type Tangent = [f64];

/// Values per interval in a [`Tangent`].
const TANGENT: usize = 6;

/// The half-planes of interval `i` in `(u, x_i)`, limits scaled by `sc`, without `K_{i+1}`.
fn halves(pre: &Pre, i: usize, lim: &Limits, sc: f64, y0: &Tangent, out: &mut Vec<Half>) {
    out.clear();
    emit(
        pre,
        i,
        lim,
        sc,
        y0,
        &mut |a, b, lo, hi, tags: [Option<Constraint>; 2]| {
            if hi.is_finite() {
                out.push(Half {
                    a,
                    b,
                    c: hi,
                    tag: tags[1],
                });
            }
            if lo.is_finite() {
                out.push(Half {
                    a: -a,
                    b: -b,
                    c: -lo,
                    tag: tags[0],
                });
            }
        },
    );
}

/// Hands each constraint `lo ≤ a u + b x_i ≤ hi` of interval `i` (either side may be
/// infinite: none), with the limits of its two sides, to `sink`: the passes consume them as
/// they come, without storing them, and the two sides of a limit share one division.
#[allow(clippy::too_many_lines)]
#[inline(always)]
fn emit(
    pre: &Pre,
    i: usize,
    lim: &Limits,
    sc: f64,
    y0: &Tangent,
    sink: &mut impl FnMut(f64, f64, f64, f64, [Option<Constraint>; 2]),
) {
    let n = pre.n;
    let dl = pre.s[i + 1] - pre.s[i];
    let inf = f64::INFINITY;
    // The caps scale with the square of the limits' scale; the binding joint does not move.
    let cap = [pre.cap[2 * i] * sc * sc, pre.cap[2 * i + 1] * sc * sc];
    let tag = [pre.cap_tag[2 * i], pre.cap_tag[2 * i + 1]];
    // A row `lo ≤ au u + by y ≤ hi` on the end's own `y = x_i + 2 Δ k u`, in (u, x_i).
    let mut band = |k: usize, au: f64, by: f64, lo: f64, hi: f64, tags| {
        sink(au + 2.0 * dl * k as f64 * by, by, lo, hi, tags);
    };
    for j in 0..n {
        let am = pre.amargin[i * n + j];
        let (hi, lo) = (
            (lim.acceleration_upper[j] - am) * sc,
            (lim.acceleration_lower[j] + am) * sc,
        );
        let tags = [
            Some(Constraint::new(Kind::Acceleration, j, false)),
            Some(Constraint::new(Kind::Acceleration, j, true)),
        ];
        for k in 0..2 {
            let e = (2 * i + k) * n + j;
            band(k, pre.d1[e], pre.d2[e], lo, hi, tags);
        }
    }
    if let Some(t) = &lim.torque {
        for j in 0..n {
            // The scale tightens the room the limits leave over gravity and Coulomb friction
            // (all of it a bound on the motion's own torque), not the limits themselves: a
            // limit scaled below gravity would stop the path where it is feasible at rest.
            let shrink = |room: f64| if room > 0.0 { room * sc } else { room };
            let tags = [
                Some(Constraint::new(Kind::Torque, j, false)),
                Some(Constraint::new(Kind::Torque, j, true)),
            ];
            let on = if pre.tm.on.is_empty() {
                0
            } else {
                pre.tm.on[i * n + j]
            };
            for k in 0..2 {
                let e = (2 * i + k) * n + j;
                let (a, b, c, w) = (pre.ta[e], pre.tb[e], pre.tc[e], pre.tv[e]);
                let (fu, fl) = (pre.tfu[i * n + j], pre.tfl[i * n + j]);
                // The room for `a u + b x` (and the viscous term) over each side.
                let (rh, rl) = (shrink(t.upper[j] - c - fu), -shrink(c + fl - t.lower[j]));
                let margin = (on != 0).then(|| {
                    let g = &pre.tm.terms[pre.tm.box_of[i] as usize * n + j];
                    (on, g, [a, b, c, w])
                });
                if w == 0.0 || y0.is_empty() {
                    torque_rows(sink, tags, k, dl, a, b, rl, rh, margin);
                    continue;
                }
                // Linear bounds of w √y: `up.0 y + up.1` above, `dn.0 y + dn.1` below. A
                // tangent point of 0 stands where `y` is held at 0 (the viscous term is 0).
                let v = &y0[TANGENT * i..TANGENT * (i + 1)];
                let tangent = |y0: f64| {
                    if y0 > 0.0 {
                        (w / (2.0 * y0.sqrt()), 0.5 * w * y0.sqrt())
                    } else {
                        (0.0, 0.0)
                    }
                };
                // The chord over the range `y` keeps to: `[0, cap]`, or at the end `x_{i+1}`
                // the controllable set `K_{i+1}` where the backward pass has found it.
                let (l, h) = if k == 0 {
                    (0.0, cap[0])
                } else {
                    (v[2], v[3].min(cap[1]))
                };
                let chord = if h.is_finite() && h > 0.0 {
                    let (rl, rh) = (l.max(0.0).min(h).sqrt(), h.sqrt());
                    (w / (rl + rh), w * rl * rh / (rl + rh))
                } else {
                    (0.0, 0.0)
                };
                let (up, dn) = if w > 0.0 {
                    (tangent(v[k]), chord)
                } else {
                    (chord, tangent(v[k]))
                };
                torque_rows(sink, tags, k, dl, a, b + up.0, -inf, rh - up.1, margin);
                torque_rows(sink, tags, k, dl, a, b + dn.0, rl - dn.1, inf, margin);
            }
        }
    }
    if cap[0].is_finite() {
        sink(0.0, 1.0, -inf, cap[0], [None, tag[0]]);
    }
    if cap[1].is_finite() {
        sink(2.0 * dl, 1.0, -inf, cap[1], [None, tag[1]]);
    }
    // 0 ≤ x ≤ BIG and the closing box on u.
    sink(0.0, 1.0, 0.0, BIG, [None, None]);
    sink(1.0, 0.0, -BIG, BIG, [None, None]);
}

/// The rows `lo ≤ a u + b y ≤ hi` of a joint's torque at end `k` of an interval (`y = x_i +
/// 2 Δ k u`) in `(u, x_i)`, each side less the curvature margin of `torque_margins` where it
/// has one: with `d = Δ²/8` and the box's terms, above `d (T0⁻ u⁺ + T0⁺ u⁻ + T1⁻ x̄ + T2⁻)`
/// (`x̄` the larger `x` of the interval, `u⁻ = max(0, -u)`; the lower side with the signs
/// swapped), plus the rounding pad of the end value. The margin is convex in `u`: two rows
/// per side, one exact for each sign of `u`, the other below it there.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn torque_rows(
    sink: &mut impl FnMut(f64, f64, f64, f64, [Option<Constraint>; 2]),
    tags: [Option<Constraint>; 2],
    k: usize,
    dl: f64,
    a: f64,
    b: f64,
    lo: f64,
    hi: f64,
    margin: Option<(u8, &[f64; 6], [f64; 4])>,
) {
    let au = a + 2.0 * dl * k as f64 * b;
    let Some((on, g, [ea, eb, ec, ew])) = margin else {
        sink(au, b, lo, hi, tags);
        return;
    };
    let inf = f64::INFINITY;
    let d = 0.125 * dl * dl * (1.0 + 1e-9);
    // The certificate pads an end value by PAD of its terms' magnitudes and 1e-10 (twice
    // here, for the solver's own tolerance); |w| √y ≤ |w| (1 + y) / 2.
    const P: f64 = 2.0 * soave_robot::interval::PAD;
    let (pa, pb, pc) = (
        P * ea.abs(),
        P * (eb.abs() + 0.5 * ew.abs()),
        P * (ec.abs() + 0.5 * ew.abs()) + 2e-10,
    );
    let two = 2.0 * dl;
    if on & 1 != 0 && hi.is_finite() {
        let (p, q, r, c) = (d * g[0] + pa, d * g[1] + pa, d * g[2] + pb, d * g[4] + pc);
        sink(au + p + two * r, b + r, -inf, hi - c, tags);
        sink(au - q, b + r, -inf, hi - c, tags);
    } else {
        sink(au, b, -inf, hi, tags);
    }
    if on & 2 != 0 && lo.is_finite() {
        let (p, q, r, c) = (d * g[1] + pa, d * g[0] + pa, d * g[3] + pb, d * g[5] + pc);
        sink(au - p - two * r, b - r, lo + c, inf, tags);
        sink(au + q, b - r, lo + c, inf, tags);
    } else {
        sink(au, b, lo, inf, tags);
    }
}

fn describe(tags: &[Constraint]) -> String {
    if tags.is_empty() {
        "no joint limit (the path's geometry)".to_string()
    } else {
        tags.iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The limits among `h` active (zero slack, relatively) at `(u, x)`.
fn active(h: &[Half], u: f64, x: f64) -> Vec<Constraint> {
    let mut out: Vec<Constraint> = Vec::new();
    for c in h {
        if let Some(tag) = c.tag {
            let scale = (c.a * u).abs() + (c.b * x).abs() + c.c.abs();
            if c.slack(u, x).abs() <= 1e-7 * scale && !out.contains(&tag) {
                out.push(tag);
            }
        }
    }
    out
}

/// The gravity note of an infeasible problem (where gravity alone is outside a torque limit).
fn gravity_note(pre: &Pre) -> String {
    match pre.gravity {
        Some((j, s, c, l)) => format!(
            "; the torque limit of joint {j} is below gravity: at s = {s:.6} gravity alone needs \
             {c:.6e} N·m, the limit is {l:.6e}"
        ),
        None => String::new(),
    }
}

/// The passes' results, kept between rounds: the controllable sets `[klo_i, khi_i]` and the
/// solution `x_i`, `u_i` (NaN before the first solve).
struct Solved {
    klo: Vec<f64>,
    khi: Vec<f64>,
    x: Vec<f64>,
    u: Vec<f64>,
}

impl Solved {
    fn new(n: usize) -> Self {
        Self {
            klo: vec![f64::NAN; n + 1],
            khi: vec![f64::NAN; n + 1],
            x: vec![f64::NAN; n + 1],
            u: vec![f64::NAN; n],
        }
    }
}

/// One backward and one forward pass on the grid, from scratch.
#[allow(clippy::too_many_arguments)]
fn solve(
    pre: &Pre,
    lim: &Limits,
    sc: &[f64],
    x_start: f64,
    x_end: f64,
    h: &mut Vec<Half>,
    rows: &mut Rows,
) -> Result<Solved> {
    let n = pre.intervals();
    let mut st = Solved::new(n);
    let mut marks = Marks::new(n);
    resolve(
        pre,
        lim,
        sc,
        &mut [],
        x_start,
        x_end,
        h,
        rows,
        &mut st,
        &mut marks,
        true,
    )?;
    Ok(st)
}

/// The range of `x_i` from which interval `i` reaches `[klo1, khi1]` (`K_{i+1}`), `None`:
/// none.
#[allow(clippy::too_many_arguments)]
fn interval_range(
    pre: &Pre,
    lim: &Limits,
    sc: f64,
    y0: &Tangent,
    i: usize,
    klo1: f64,
    khi1: f64,
    h: &mut Vec<Half>,
    rows: &mut Rows,
) -> Option<(f64, f64)> {
    let dl = pre.s[i + 1] - pre.s[i];
    rows.clear();
    emit(pre, i, lim, sc, y0, &mut |a, b, lo, hi, _| {
        rows.add(a, b, lo, hi);
    });
    rows.add(2.0 * dl, 1.0, klo1, khi1);
    rows.range().unwrap_or_else(|()| {
        halves(pre, i, lim, sc, y0, h);
        h.push(Half {
            a: 2.0 * dl,
            b: 1.0,
            c: khi1,
            tag: None,
        });
        h.push(Half {
            a: -2.0 * dl,
            b: -1.0,
            c: -klo1,
            tag: None,
        });
        x_range_pairs(h)
    })
}

/// The viscous bounds of interval `i` where the solution can be, and `K_i` with them. The
/// tangent at the far end moves into `K_{i+1}` (closer to every point there, it bounds the
/// term more tightly on all of it), the chord there spans `K_{i+1}` (held by its row); the
/// near end's tangent starts from the same place and then moves into the `K_i` found, which
/// only tightens its bound on `K_i`: every point of it still reaches `K_{i+1}`. Where the
/// slow end of `K_i` comes out raised, a second set touching at the slow end of `K_{i+1}`
/// (slots 4, 5) is tried, and `K_i` is the union of the two ranges where they overlap.
#[allow(clippy::too_many_arguments)]
fn refine_tangents(
    pre: &Pre,
    lim: &Limits,
    sc: f64,
    y0: &mut Tangent,
    i: usize,
    klo1: f64,
    khi1: f64,
    h: &mut Vec<Half>,
    rows: &mut Rows,
) -> Option<(f64, f64)> {
    let at = TANGENT * i;
    let into = |y0: &mut Tangent, slot: usize, r: Option<(f64, f64)>| {
        if let Some((lo, hi)) = r {
            if hi > 0.0 {
                y0[at + slot] = y0[at + slot].clamp(lo.max(0.0), hi);
            }
        }
    };
    // First with the previous solution's points, moved into K_{i+1}.
    {
        let v = &mut y0[at..at + TANGENT];
        v[1] = if khi1 > 0.0 {
            v[1].clamp(klo1, khi1)
        } else {
            0.0
        };
        if khi1 > 0.0 {
            v[0] = v[0].clamp(klo1, khi1);
        }
        v[2] = klo1;
        v[3] = khi1;
        v[4] = 0.0;
        v[5] = 0.0;
    }
    let a = interval_range(pre, lim, sc, y0, i, klo1, khi1, h, rows);
    let raised = a.is_none_or(|(lo, _)| lo > 0.0);
    let low = klo1.max(1e-6 * khi1);
    if !(raised && khi1 > 0.0 && low < y0[at + 1]) {
        into(y0, 0, a);
        return a;
    }
    // The second set, computed in slots 0, 1 and kept in 4, 5: touching at the slow end of
    // the range found (or of K_{i+1}), then at points four times slower while the range
    // reaches lower and still overlaps the first (the forward pass needs one of the two to
    // hold at every point of the union).
    let keep = [y0[at], y0[at + 1]];
    let overlap = |(al, ah): (f64, f64), (bl, bh): (f64, f64)| {
        let tol = 1e-12 * ah.max(bh);
        bl <= ah + tol && al <= bh + tol
    };
    let mut best: Option<((f64, f64), [f64; 2])> = None;
    let mut t = a.map_or(klo1, |(lo, _)| lo).max(low);
    for _ in 0..8 {
        y0[at] = t;
        y0[at + 1] = t.clamp(klo1, khi1);
        let b = interval_range(pre, lim, sc, y0, i, klo1, khi1, h, rows);
        into(y0, 0, b);
        let fits = b.is_some_and(|rb| a.is_none_or(|ra| overlap(ra, rb)));
        let lower = b.is_some_and(|rb| best.is_none_or(|(r, _)| rb.0 < r.0));
        if fits && lower {
            best = Some((b.expect("some"), [y0[at], y0[at + 1]]));
        } else if best.is_some() {
            break;
        }
        if t <= low {
            break;
        }
        t = (0.25 * t).max(low);
    }
    y0[at] = keep[0];
    y0[at + 1] = keep[1];
    into(y0, 0, a);
    match (a, best) {
        (Some(ra), Some((rb, pts))) => {
            y0[at + 4] = pts[0];
            y0[at + 5] = pts[1];
            Some((ra.0.min(rb.0), ra.1.max(rb.1)))
        }
        (None, Some((rb, pts))) => {
            y0[at] = pts[0];
            y0[at + 1] = pts[1];
            Some(rb)
        }
        (_, None) => a,
    }
}

/// A torque for a message: four significant digits, plain where that reads well.
fn nm(v: f64) -> String {
    let a = v.abs();
    if a < 1e-9 {
        "0".to_string()
    } else if (1e-2..1e5).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        format!("{v:.digits$}")
    } else {
        format!("{v:.3e}")
    }
}

/// A torque limit of interval `i` that gravity plus the Coulomb friction exceed at low speed,
/// where the terms in `u` and `x` vanish: the largest excess, said with the joint, the two
/// terms, the place and the limit. (The certificate's tightening scales only the room a limit
/// leaves over these two terms, so it never causes this; see `why_empty`.)
fn low_speed_excess(pre: &Pre, lim: &Limits, i: usize) -> Option<String> {
    let n = pre.n;
    let t = lim.torque.as_ref()?;
    // (excess over the limit relative to it, message)
    let mut worst: Option<(f64, String)> = None;
    for k in 0..2 {
        for j in 0..n {
            let c = pre.tc[(2 * i + k) * n + j];
            let (fu, fl) = (pre.tfu[i * n + j], pre.tfl[i * n + j]);
            for (need, f, limit, upper) in [
                (c + fu, fu, t.upper[j], true),
                (c + fl, fl, t.lower[j], false),
            ] {
                let over = if upper { need - limit } else { limit - need };
                if !(over > 0.0 && limit.is_finite()) {
                    continue;
                }
                let r = over / limit.abs().max(1e-300);
                if worst.as_ref().is_some_and(|w| w.0 >= r) {
                    continue;
                }
                let side = if upper {
                    "over its upper"
                } else {
                    "below its lower"
                };
                let fric = if f == 0.0 {
                    String::new()
                } else {
                    format!(" + Coulomb {}", nm(f))
                };
                let grav = nm(if c.abs() < 1e-9 * need.abs() { 0.0 } else { c });
                worst = Some((
                    r,
                    format!(
                        "joint {j} needs {} N·m at low speed (gravity {grav}{fric}) at s = {:.6}, \
                         {side} torque limit {}",
                        nm(need),
                        pre.s[i + k],
                        nm(limit)
                    ),
                ));
            }
        }
    }
    worst.map(|w| w.1)
}

/// Why interval `i` admits no `(u, x_i)` at all (with `x_{i+1} ≤ khi1`): a torque limit that
/// gravity and Coulomb friction exceed at low speed (the first of the ends and joints, by the
/// largest excess), a limit the certificate tightened (the interval is feasible at the limits
/// asked for: a finer grid helps), or else the limits without which it would be feasible.
fn why_empty(
    pre: &Pre,
    lim: &Limits,
    sc: f64,
    y0: &Tangent,
    i: usize,
    khi1: f64,
    h: &mut Vec<Half>,
) -> String {
    let dl = pre.s[i + 1] - pre.s[i];
    if let Some(msg) = low_speed_excess(pre, lim, i) {
        return msg;
    }
    // The polygon of the interval with the limits scaled by `s`, less its half `skip`.
    let empty = |s: f64, skip: Option<usize>, h: &mut Vec<Half>| {
        halves(pre, i, lim, s, y0, h);
        h.push(Half {
            a: 2.0 * dl,
            b: 1.0,
            c: khi1,
            tag: None,
        });
        if let Some(k) = skip {
            h.remove(k);
        }
        lp(h, 0.0, 1.0).is_none()
    };
    if sc < 1.0 && !empty(1.0, None, h) {
        return format!(
            "its limits are tightened by {sc:.6} there by the certificate, so that they hold \
             between the grid points, and so tightened admit no path velocity (at the limits \
             asked for it is feasible); a finer grid needs less tightening"
        );
    }
    halves(pre, i, lim, sc, y0, h);
    let count = h.len();
    let tags: Vec<Option<Constraint>> = h.iter().map(|c| c.tag).collect();
    let mut essential: Vec<Constraint> = Vec::new();
    for k in 0..count {
        if let Some(tag) = tags[k] {
            if !essential.contains(&tag) && !empty(sc, Some(k), h) {
                essential.push(tag);
            }
        }
    }
    if essential.is_empty() {
        "the limits there together admit no path velocity".to_string()
    } else {
        format!(
            "{} together admit no path velocity there",
            describe(&essential)
        )
    }
}

/// What changed in a round: the intervals whose limits were tightened (`tight[i] == round`),
/// the controllable sets that came out different (`set[i] == round`), and the intervals whose
/// solution was recomputed.
struct Marks {
    round: u32,
    tight: Vec<u32>,
    set: Vec<u32>,
    redone: Vec<usize>,
}

impl Marks {
    fn new(n: usize) -> Self {
        Self {
            round: 0,
            tight: vec![0; n],
            set: vec![0; n + 1],
            redone: Vec::with_capacity(n),
        }
    }
}

/// The passes again after the intervals marked tight this round had their limits changed (or
/// all of them); the rest of the previous solution in `st` stands. A controllable set `K_i`
/// depends only on `K_{i+1}` and interval `i`, so the backward pass recomputes it only where
/// one of them changed; `x_{i+1}` depends only on `x_i`, `K_{i+1}` and interval `i`, so the
/// forward pass likewise. The intervals recomputed are listed in `marks.redone`.
#[allow(clippy::too_many_arguments, clippy::too_many_lines)]
fn resolve(
    pre: &Pre,
    lim: &Limits,
    sc: &[f64],
    y0: &mut Tangent,
    x_start: f64,
    x_end: f64,
    h: &mut Vec<Half>,
    rows: &mut Rows,
    st: &mut Solved,
    marks: &mut Marks,
    all: bool,
) -> Result<()> {
    let n = pre.intervals();
    let (klo, khi) = (&mut st.klo, &mut st.khi);
    let r = marks.round;
    klo[n] = x_end;
    khi[n] = x_end;
    for i in (0..n).rev() {
        if !all && marks.tight[i] != r && marks.set[i + 1] != r {
            continue;
        }
        let dl = pre.s[i + 1] - pre.s[i];
        // Where this leaves the slow end of `K_i` raised (or nothing), the viscous bounds
        // touching at the slow end of `K_{i+1}` instead may open it: a tangent at a faster
        // point overestimates the viscous torque at low speed, which would raise the floor of
        // `K_i` for nothing. `K_i` is the union of the two where they overlap; the forward
        // pass uses whichever holds at its `x_i` (`TANGENT` slots 4 and 5, 0: none).
        let range = if y0.is_empty() {
            interval_range(pre, lim, sc[i], y0, i, klo[i + 1], khi[i + 1], h, rows)
        } else {
            refine_tangents(pre, lim, sc[i], y0, i, klo[i + 1], khi[i + 1], h, rows)
        };
        let Some((bottom, top)) = range else {
            halves(pre, i, lim, sc[i], y0, h);
            h.push(Half {
                a: 2.0 * dl,
                b: 1.0,
                c: khi[i + 1],
                tag: None,
            });
            // Which limits keep x_{i+1} below what the rest of the path needs: the vertex that
            // reaches the furthest without the K_{i+1} floor.
            let (msg, tags) = match lp(h, 2.0 * dl, 1.0) {
                Some((u, x)) => (
                    format!(
                        "the path velocity ṡ = {:.6e} needed at s = {:.6} (to meet the later \
                         constraints or the end speed) cannot be reached: at most {:.6e}",
                        klo[i + 1].sqrt(),
                        pre.s[i + 1],
                        (x + 2.0 * dl * u).max(0.0).sqrt()
                    ),
                    active(h, u, x),
                ),
                None => {
                    return Err(Error::infeasible(format!(
                        "no path velocity is admissible on s in [{:.6}, {:.6}]: {}{}",
                        pre.s[i],
                        pre.s[i + 1],
                        why_empty(pre, lim, sc[i], y0, i, khi[i + 1], h),
                        gravity_note(pre)
                    )));
                }
            };
            // Where the floor of the speed needed comes from: the first interval after this one
            // whose controllable set reaches rest, and a torque limit that gravity and Coulomb
            // friction exceed at low speed there.
            let mut o = i + 1;
            while o < n && klo[o + 1] > 0.0 {
                o += 1;
            }
            let origin = (o < n)
                .then(|| low_speed_excess(pre, lim, o))
                .flatten()
                .map(|m| {
                    format!(
                        "; the motion cannot be slower at s in [{:.6}, {:.6}]: {m}",
                        pre.s[o],
                        pre.s[o + 1]
                    )
                })
                .unwrap_or_default();
            return Err(Error::infeasible(format!(
                "{msg}; limited by {}{origin}{}",
                describe(&tags),
                gravity_note(pre)
            )));
        };
        if top >= BIG * 0.5 {
            return Err(Error::infeasible(format!(
                "the path velocity is unbounded at s = {:.6}: no joint moves there and no limit \
                 applies (a path that does not move, or infinite limits)",
                pre.s[i]
            )));
        }
        let (lo, hi) = (bottom.max(0.0), top.max(bottom.max(0.0)));
        if all || lo != klo[i] || hi != khi[i] {
            marks.set[i] = r;
        }
        klo[i] = lo;
        khi[i] = hi;
    }
    if x_start > khi[0] * (1.0 + 1e-9) {
        return Err(Error::invalid(
            "start_speed",
            x_start.sqrt(),
            format!(
                "at most {:.9e} (faster cannot keep within the limits and reach the end)",
                khi[0].sqrt()
            ),
        ));
    }
    if x_start < klo[0] * (1.0 - 1e-9) - 1e-300 {
        return Err(Error::invalid(
            "start_speed",
            x_start.sqrt(),
            format!(
                "at least {:.9e} (the end speed asked for is out of reach from slower)",
                klo[0].sqrt()
            ),
        ));
    }
    let (x, u) = (&mut st.x, &mut st.u);
    let x0 = x_start.clamp(klo[0], khi[0]);
    let mut moved = all || x0 != x[0];
    x[0] = x0;
    marks.redone.clear();
    for i in 0..n {
        if !moved && marks.tight[i] != r && marks.set[i + 1] != r {
            continue;
        }
        marks.redone.push(i);
        let dl = pre.s[i + 1] - pre.s[i];
        let xi = x[i];
        let u_range = |y0: &Tangent| {
            let (mut ulo, mut uhi) = (
                (klo[i + 1] - xi) / (2.0 * dl),
                (khi[i + 1] - xi) / (2.0 * dl),
            );
            emit(pre, i, lim, sc[i], y0, &mut |a, b, lo, hi, _| {
                if a != 0.0 {
                    let t = 1.0 / a;
                    let (top, bottom) = if a > 0.0 { (hi, lo) } else { (lo, hi) };
                    if top.is_finite() {
                        uhi = uhi.min((top - b * xi) * t);
                    }
                    if bottom.is_finite() {
                        ulo = ulo.max((bottom - b * xi) * t);
                    }
                }
            });
            (ulo, uhi)
        };
        let (mut ulo, mut uhi) = u_range(y0);
        let at = TANGENT * i;
        if !y0.is_empty() && y0[at + 4] > 0.0 && uhi < ulo {
            // The viscous bounds touching at the slow end hold here (see `refine_tangents`).
            y0.swap(at, at + 4);
            y0.swap(at + 1, at + 5);
            let (l2, h2) = u_range(y0);
            if h2 - l2 > uhi - ulo {
                (ulo, uhi) = (l2, h2);
            } else {
                y0.swap(at, at + 4);
                y0.swap(at + 1, at + 5);
            }
        }
        let ui = if uhi >= ulo { uhi } else { ulo };
        let xn = (xi + 2.0 * dl * ui).clamp(klo[i + 1], khi[i + 1]).max(0.0);
        moved = xn != x[i + 1];
        x[i + 1] = xn;
        u[i] = (xn - xi) / (2.0 * dl);
    }
    Ok(())
}

/// Real roots in `(0, l)` of the polynomial `c` (ascending), closed form up to degree 2.
fn roots_into(c: &[f64], l: f64, out: &mut Vec<f64>) {
    out.clear();
    let mut d = c.len();
    while d > 0 && c[d - 1] == 0.0 {
        d -= 1;
    }
    match d {
        0 | 1 => {}
        2 => out.push(-c[0] / c[1]),
        3 => {
            let (a, b, cc) = (c[2], c[1], c[0]);
            let disc = b * b - 4.0 * a * cc;
            if disc >= 0.0 {
                let q = -0.5 * (b + b.signum() * disc.sqrt());
                if q != 0.0 {
                    out.push(cc / q);
                }
                out.push(q / a);
            }
        }
        _ => out.extend(soave_traj::poly::roots_in(&c[..d], 0.0, l)),
    }
    out.retain(|r| *r > 0.0 && *r < l);
}

/// The unit tests' seeded uniform numbers in [-1, 1) (a linear congruential generator: the
/// same sequence for a seed on every machine, no dependency in the library's tests).
#[cfg(test)]
pub(crate) fn test_rnd(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Newton projection against all pairs, on random polygons (feasible and empty ones).
    #[test]
    fn x_range_matches_the_pairs() {
        let mut rnd = crate::test_rnd(99);
        let (mut some, mut none) = (0, 0);
        let mut r = Rows::default();
        for case in 0..20000 {
            let mut h = Vec::new();
            // Every row holds at (u0, x0) by a random margin.
            let (u0, x0) = (rnd() * 5.0, 0.5 + 0.5 * rnd());
            for _ in 0..(3 + case % 40) {
                let (a, b) = (rnd(), rnd() * 3.0);
                h.push(Half {
                    a,
                    b,
                    c: a * u0 + b * x0 + 0.3 * rnd().abs(),
                    tag: None,
                });
            }
            for (a, b, c) in [
                (0.0, -1.0, 0.0),
                (0.0, 1.0, BIG),
                (1.0, 0.0, BIG),
                (-1.0, 0.0, BIG),
            ] {
                h.push(Half { a, b, c, tag: None });
            }
            if case % 4 == 0 {
                // Empty: u ≤ -1 - x and u ≥ 1 + x with x ≥ 0.
                for a in [1.0, -1.0] {
                    h.push(Half {
                        a,
                        b: 1.0,
                        c: -1.0,
                        tag: None,
                    });
                }
            }
            // A cap on x (a velocity limit) on most: the fast path.
            if case % 5 != 0 {
                h.push(Half {
                    a: 0.0,
                    b: 1.0,
                    c: x0 + 2.0 * rnd().abs(),
                    tag: None,
                });
            }
            let fast = x_range(&h, &mut r);
            let slow = x_range_pairs(&h);
            match (fast, slow) {
                (Some(f), Some(s)) => {
                    some += 1;
                    let tol = 1e-9 * (1.0 + s.1.abs());
                    assert!(
                        (f.0 - s.0).abs() <= tol && (f.1 - s.1).abs() <= tol,
                        "{f:?} {s:?}"
                    );
                }
                (None, None) => none += 1,
                (f, s) => {
                    // Only a set that is a single point up to rounding may differ.
                    let w = f.or(s).unwrap();
                    assert!(
                        (w.1 - w.0).abs() <= 1e-9 * (1.0 + w.1.abs()),
                        "case {case}: {f:?} {s:?}"
                    );
                }
            }
        }
        assert!(some > 1000 && none > 100, "{some} {none}");
    }

    /// Every (u, x) that keeps a torque's rows with their curvature margins keeps the
    /// certificate's bound at that end (end value, rounding pad and curvature margin over the
    /// interval, as `bound::certify_torque` computes them) within the limit, on both sides, for
    /// either sign of u, and the rows without a margin are the plain ones.
    #[test]
    fn margin_rows_imply_the_certificate_bound() {
        use soave_robot::interval::{Iv, PAD};
        let mut rnd = crate::test_rnd(7);
        let (mut tight, mut checked) = (0, 0);
        for case in 0..4000 {
            let dl = 10f64.powf(-1.0 - 3.0 * rnd().abs());
            let g = [(); 6].map(|()| rnd().abs() * 10f64.powf(3.0 + 3.0 * rnd()));
            let (a, b, c) = (3.0 * rnd(), 2.0 * rnd(), 20.0 * rnd());
            let (hi, lo) = (30.0 + 5.0 * rnd(), -30.0 + 5.0 * rnd());
            let (rh, rl) = (hi - c, lo - c);
            let k = case % 2;
            let on = 1 + (case / 2) % 3;
            let mut rows = Vec::new();
            torque_rows(
                &mut |ra, rb, l, h, _| rows.push((ra, rb, l, h)),
                [None, None],
                k,
                dl,
                a,
                b,
                rl,
                rh,
                Some((on as u8, &g, [a, b, c, 0.0])),
            );
            let (t0, t1, t2) = (
                Iv {
                    lo: -g[0],
                    hi: g[1],
                },
                Iv {
                    lo: -g[2],
                    hi: g[3],
                },
                Iv {
                    lo: -g[4],
                    hi: g[5],
                },
            );
            for _ in 0..20 {
                let (u, x) = (20.0 * rnd(), 2.0 * rnd().abs());
                let x1 = x + 2.0 * dl * u;
                if x1 < 0.0
                    || !rows.iter().all(|r| {
                        let v = r.0 * u + r.1 * x;
                        v <= r.3 && v >= r.2
                    })
                {
                    continue;
                }
                checked += 1;
                let y = x + 2.0 * dl * k as f64 * u;
                let f = a * u + b * y;
                let pad = PAD * ((a * u).abs() + (b * y).abs() + c.abs()) + 1e-10;
                let m = (t0.scale(u) + t1 * Iv::hull(x, x1) + t2).scale(0.125 * dl * dl);
                if on & 1 != 0 {
                    assert!(f + pad + (-m.lo).max(0.0) <= rh, "case {case} upper");
                    tight += usize::from(f + pad + (-m.lo).max(0.0) > rh - 0.05 * (hi - c).abs());
                } else {
                    assert!(f <= rh);
                }
                if on & 2 != 0 {
                    assert!(f - pad - m.hi.max(0.0) >= rl, "case {case} lower");
                } else {
                    assert!(f >= rl);
                }
            }
        }
        assert!(checked > 20000 && tight > 100, "{checked} {tight}");
    }

    /// The closed form for cubics against the general root finder.
    #[test]
    fn cubic_extremes_match_the_general_ones() {
        let mut rnd = crate::test_rnd(5);
        let mut b = CertBuf::default();
        for _ in 0..20000 {
            let p = [rnd(), rnd() * 3.0, rnd() * 10.0, rnd() * 30.0];
            let (dl, x0) = (0.05 + 0.2 * rnd().abs(), rnd().abs() * 2.0);
            // x stays >= 0 on the interval, as in every solution.
            let u = (rnd() * 5.0).max(-x0 / (2.0 * dl));
            let fast = cubic_extremes(p, dl, x0, u);
            let slow = general_extremes(&p, dl, x0, u, &mut b);
            for k in 0..4 {
                let tol = 1e-9 * (1.0 + slow[k].abs());
                assert!(
                    (fast[k] - slow[k]).abs() <= tol,
                    "{k}: {fast:?} {slow:?} {p:?}"
                );
            }
        }
    }
}

/// Reused buffers of the certificate.
#[derive(Default)]
struct CertBuf {
    d1: Vec<f64>,
    d2: Vec<f64>,
    g: Vec<f64>,
    roots: Vec<f64>,
}

fn poly_eval(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &a| acc * x + a)
}

/// Extremes of joint `j`'s velocity and acceleration on interval `i`: `(v_min, v_max, a_min,
/// a_max)`, exact up to rounding.
fn interval_extremes(pre: &Pre, i: usize, j: usize, x0: f64, u: f64, b: &mut CertBuf) -> [f64; 4] {
    let o = pre.order;
    let dl = pre.s[i + 1] - pre.s[i];
    let p = &pre.local[(i * pre.n + j) * o..(i * pre.n + j + 1) * o];
    if o <= 4 {
        let mut c = [0.0; 4];
        c[..o].copy_from_slice(p);
        return cubic_extremes(c, dl, x0, u);
    }
    general_extremes(p, dl, x0, u, b)
}

/// [`interval_extremes`] for a polynomial of any order `p` (local coefficients).
fn general_extremes(p: &[f64], dl: f64, x0: f64, u: f64, b: &mut CertBuf) -> [f64; 4] {
    let o = p.len();
    b.d1.clear();
    b.d1.extend((1..o).map(|k| k as f64 * p[k]));
    b.d2.clear();
    b.d2.extend((1..b.d1.len()).map(|k| k as f64 * b.d1[k]));
    // acc(σ) = d1 u + d2 (x0 + 2 u σ); acc' = d1' u + d2' x + 2 u d2 = d2 u + d2' x + 2 u d2.
    // With x(σ) = x0 + 2uσ: acc'(σ) = 3 u d2(σ) + d2'(σ) x(σ).
    let m = b.d2.len();
    b.g.clear();
    b.g.resize(m + 1, 0.0);
    for k in 0..m {
        b.g[k] += 3.0 * u * b.d2[k];
    }
    for k in 1..m {
        let d2p = k as f64 * b.d2[k];
        b.g[k - 1] += d2p * x0;
        b.g[k] += d2p * 2.0 * u;
    }
    roots_into(&b.g, dl, &mut b.roots);
    let acc = |s: f64, b: &CertBuf| {
        poly_eval(&b.d1, s) * u + poly_eval(&b.d2, s) * (x0 + 2.0 * u * s).max(0.0)
    };
    let (mut amin, mut amax) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..b.roots.len() + 2 {
        let s = match k {
            0 => 0.0,
            1 => dl,
            _ => b.roots[k - 2],
        };
        let a = acc(s, b);
        amin = amin.min(a);
        amax = amax.max(a);
    }
    // vel(σ) = d1 √x; vel' ∝ d1' x + u d1 = d2 x + u d1.
    let m1 = b.d1.len();
    b.g.clear();
    b.g.resize(m1 + 1, 0.0);
    for k in 0..m1 {
        b.g[k] += u * b.d1[k];
    }
    for k in 0..b.d2.len() {
        b.g[k] += b.d2[k] * x0;
        b.g[k + 1] += b.d2[k] * 2.0 * u;
    }
    roots_into(&b.g, dl, &mut b.roots);
    let (mut vmin, mut vmax) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..b.roots.len() + 2 {
        let s = match k {
            0 => 0.0,
            1 => dl,
            _ => b.roots[k - 2],
        };
        let v = poly_eval(&b.d1, s) * (x0 + 2.0 * u * s).max(0.0).sqrt();
        vmin = vmin.min(v);
        vmax = vmax.max(v);
    }
    [vmin, vmax, amin, amax]
}

/// [`interval_extremes`] in closed form for a cubic `q = p0 + p1 σ + p2 σ² + p3 σ³`: the joint
/// acceleration is the quadratic `A + B σ + C σ²` (`A = p1 u + 2 p2 x0`, `B = 6 (p2 u + p3 x0)`,
/// `C = 15 p3 u`), whose extreme is at its vertex, and the joint velocity is extreme where the
/// acceleration is zero (its roots).
fn cubic_extremes(p: [f64; 4], dl: f64, x0: f64, u: f64) -> [f64; 4] {
    let (aa, bb, cc) = (
        p[1] * u + 2.0 * p[2] * x0,
        6.0 * (p[2] * u + p[3] * x0),
        15.0 * p[3] * u,
    );
    let acc = |s: f64| aa + s * (bb + s * cc);
    let vel =
        |s: f64| (p[1] + s * (2.0 * p[2] + s * 3.0 * p[3])) * (x0 + 2.0 * u * s).max(0.0).sqrt();
    let (a0, a1) = (acc(0.0), acc(dl));
    let (mut amin, mut amax) = (a0.min(a1), a0.max(a1));
    let (v0, v1) = (vel(0.0), vel(dl));
    let (mut vmin, mut vmax) = (v0.min(v1), v0.max(v1));
    if cc != 0.0 {
        let sv = -bb / (2.0 * cc);
        if sv > 0.0 && sv < dl {
            let a = acc(sv);
            amin = amin.min(a);
            amax = amax.max(a);
        }
    }
    let mut roots = [f64::NAN; 2];
    if cc != 0.0 {
        let disc = bb * bb - 4.0 * cc * aa;
        if disc >= 0.0 {
            let q = -0.5 * (bb + bb.signum() * disc.sqrt());
            roots = [q / cc, if q != 0.0 { aa / q } else { f64::NAN }];
        }
    } else if bb != 0.0 {
        roots[0] = -aa / bb;
    }
    for r in roots {
        if r > 0.0 && r < dl {
            let v = vel(r);
            vmin = vmin.min(v);
            vmax = vmax.max(v);
        }
    }
    [vmin, vmax, amin, amax]
}

/// Whether `q'_j` takes positive (negative) values on interval `i` (its extremes, exactly).
fn signs_on(pre: &Pre, i: usize, j: usize, roots: &mut Vec<f64>) -> (bool, bool) {
    let o = pre.order;
    let dl = pre.s[i + 1] - pre.s[i];
    let p = &pre.local[(i * pre.n + j) * o..(i * pre.n + j + 1) * o];
    let d1 = |s: f64| (1..o).rev().fold(0.0, |acc, k| acc * s + k as f64 * p[k]);
    // Roots of q''(σ) = Σ k (k - 1) p_k σ^(k-2): closed form up to cubics, else the general
    // root finder (which allocates; paths above cubic order only).
    let mut c = [0.0f64; 3];
    if o <= 5 {
        for k in 2..o {
            c[k - 2] = (k * (k - 1)) as f64 * p[k];
        }
        roots_into(&c[..o.saturating_sub(2).max(1)], dl, roots);
    } else {
        let d2: Vec<f64> = (2..o).map(|k| (k * (k - 1)) as f64 * p[k]).collect();
        roots_into(&d2, dl, roots);
    }
    let (mut pos, mut neg) = (false, false);
    for s in [0.0, dl].iter().chain(roots.iter()) {
        let v = d1(*s);
        pos |= v > 0.0;
        neg |= v < 0.0;
    }
    (pos, neg)
}

/// The largest and the smallest Coulomb term on an interval where `q̇_j` takes positive
/// (`pos`) or negative (`neg`) values (and zero, at rest).
fn coulomb_envelope(t: &Torque, j: usize, pos: bool, neg: bool) -> (f64, f64) {
    if !t.friction {
        return (0.0, 0.0);
    }
    let f = &t.model.joints()[j].friction;
    let (fp, fn_) = (f.coulomb(1.0), f.coulomb(-1.0));
    let vals = [0.0, if pos { fp } else { 0.0 }, if neg { fn_ } else { 0.0 }];
    (
        vals.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v)),
        vals.iter().fold(f64::INFINITY, |m, v| m.min(*v)),
    )
}

/// The time-optimal parameterization of `path` under `limits`.
///
/// # Errors
/// [`Error::InvalidInput`] for limits of another joint count than the path;
/// [`Error::InvalidParameter`] for a grid of fewer than 1 interval or more than 10⁶, a start or
/// end speed that is negative or not finite, or a start speed out of the controllable range
/// (the range is given); [`Error::Infeasible`] when no parameterization exists (names the
/// limit and the place, and a joint whose torque limit is below gravity), or when the
/// certificate cannot be met in its rounds.
#[allow(clippy::too_many_lines)]
pub fn parameterize(
    path: &JointPath,
    limits: &Limits,
    options: &Options,
) -> Result<Parameterization> {
    let n = path.dof();
    if limits.dof() != n {
        return Err(Error::input(
            "limits",
            format!("are for {} joints; the path has {n}", limits.dof()),
        ));
    }
    limits.check_models(n)?;
    if options.grid == 0 || options.grid > 1_000_000 {
        return Err(Error::invalid(
            "grid",
            options.grid as f64,
            "an interval count in 1..=1000000",
        ));
    }
    for (name, v) in [
        ("start_speed", options.start_speed),
        ("end_speed", options.end_speed),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(Error::invalid(name, v, "a finite path velocity >= 0"));
        }
    }
    // The grid: uniform in s, with every break of the path on it.
    let (s0, s1) = (path.start(), path.end());
    let len = s1 - s0;
    let mut s: Vec<f64> = (0..=options.grid)
        .map(|i| s0 + len * i as f64 / options.grid as f64)
        .collect();
    s.extend_from_slice(path.breaks());
    s.sort_by(f64::total_cmp);
    s.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * len);
    *s.last_mut().expect("non-empty") = s1;
    let mut pre = precompute(path, s, limits);
    let m = pre.intervals();
    let mut sc = limits.interval_scales(&pre.s);
    let (xs, xe) = (options.start_speed.powi(2), options.end_speed.powi(2));
    let mut h = Vec::with_capacity(8 * n + 16);
    // The viscous term's tangent points follow the previous solution (the first from a solve
    // without it).
    let viscous = limits
        .torque
        .as_ref()
        .is_some_and(|_| pre.tv.iter().any(|v| *v != 0.0));
    let mut rows = Rows::default();
    let mut y0: Vec<f64> = Vec::new();
    if viscous {
        let first = solve(&pre, limits, &sc, xs, xe, &mut h, &mut rows)?;
        y0 = tangent_points(&first.x);
    }
    // The enclosures between grid points (one set where both limits use the same model).
    let same =
        matches!((&limits.torque, &limits.tcp_speed), (Some(a), Some(b)) if a.model == b.model);
    let mut tw = limits
        .torque
        .as_ref()
        .map(|t| bound::Enclosures::new(&pre, &t.model, true, same));
    if let (Some(t), Some(w)) = (&limits.torque, tw.as_mut()) {
        pre.tm = torque_margins(&pre, t, w);
    }
    let mut cw = if same {
        None
    } else {
        limits
            .tcp_speed
            .as_ref()
            .map(|t| bound::Enclosures::new(&pre, &t.model, false, true))
    };
    let mut cb = CertBuf::default();
    // Per interval and joint: |q̇|, |q̈| maxima, torque bounds; per interval the tool speed.
    let mut vpk = vec![0.0f64; m * n];
    let mut apk = vec![0.0f64; m * n];
    let mut tlo = vec![f64::INFINITY; m * n];
    let mut thi = vec![f64::NEG_INFINITY; m * n];
    let mut cpk = vec![0.0f64; m];
    let mut sol = Solved::new(m);
    let mut marks = Marks::new(m);
    let mut all = true;
    let mut bad: Vec<(usize, f64)> = Vec::new();
    for round in 1..=MAX_ROUNDS {
        marks.round = round as u32;
        let mut done = resolve(
            &pre, limits, &sc, &mut y0, xs, xe, &mut h, &mut rows, &mut sol, &mut marks, all,
        );
        // The viscous bounds touch where the previous solution went (the first: without the
        // viscous term, faster); where the motion must be much slower than that, their
        // overestimate at low speed can close the passes on a feasible problem. Touching
        // sixteen times slower each time (at most four), the passes see the slow motion.
        let mut lower = 0;
        while viscous && lower < 4 && matches!(done, Err(Error::Infeasible { .. })) {
            lower += 1;
            let keep = std::mem::take(&mut y0);
            y0 = tangent_points(&sol_x_or(&keep, m, 16f64.powi(-lower)));
            done = resolve(
                &pre, limits, &sc, &mut y0, xs, xe, &mut h, &mut rows, &mut sol, &mut marks, true,
            );
            if done.is_err() {
                y0 = keep;
            }
        }
        done?;
        bad.clear();
        for k in 0..marks.redone.len() {
            let i = marks.redone[k];
            let mut worst = 1.0f64;
            let (x0, u) = (sol.x[i], sol.u[i]);
            for j in 0..n {
                let [vmin, vmax, amin, amax] = interval_extremes(&pre, i, j, x0, u, &mut cb);
                vpk[i * n + j] = vmax.abs().max(vmin.abs());
                apk[i * n + j] = amax.abs().max(amin.abs());
                for (val, lim) in [
                    (vmax, limits.velocity_upper[j]),
                    (vmin, limits.velocity_lower[j]),
                    (amax, limits.acceleration_upper[j]),
                    (amin, limits.acceleration_lower[j]),
                ] {
                    let r = val / lim;
                    if r > 1.0 + CERT_TOL {
                        worst = worst.max(r);
                    }
                }
            }
            if let (Some(t), Some(w)) = (&limits.torque, tw.as_mut()) {
                let r = (i * n..(i + 1) * n, i * n..(i + 1) * n);
                tlo[r.0.clone()].fill(f64::INFINITY);
                thi[r.1.clone()].fill(f64::NEG_INFINITY);
                let r =
                    bound::certify_torque(&pre, t, w, i, x0, u, &mut tlo[r.0], &mut thi[r.1], None);
                if r > 1.0 + CERT_TOL {
                    worst = worst.max(r);
                }
            }
            if let (Some(t), Some(w)) = (&limits.tcp_speed, cw.as_mut().or(tw.as_mut())) {
                let (r, pk) = bound::certify_tcp(&pre, t, w, i, x0, u);
                cpk[i] = pk;
                if r > 1.0 + CERT_TOL {
                    worst = worst.max(r);
                }
            }
            if worst > 1.0 {
                bad.push((i, worst));
            }
        }
        if bad.is_empty() {
            let fold = |v: &[f64], init: f64, f: fn(f64, f64) -> f64| -> Vec<f64> {
                (0..n)
                    .map(|j| (0..m).fold(init, |acc, i| f(acc, v[i * n + j])))
                    .collect()
            };
            let tcp_peak = limits
                .tcp_speed
                .as_ref()
                .map(|_| cpk.iter().fold(0.0f64, |a, b| a.max(*b)));
            return finish(
                path,
                &pre,
                limits,
                &sc,
                &y0,
                sol,
                round,
                [fold(&vpk, 0.0, f64::max), fold(&apk, 0.0, f64::max)],
                tcp_peak,
            )
            .map(|mut p| {
                // The torque range is narrowed towards the true one on first request (it
                // costs about as much as the certificate itself, and a result holds without it).
                if let (Some(t), Some(enc)) = (&limits.torque, tw.take()) {
                    let mut pre = pre;
                    for v in [&mut pre.d1, &mut pre.d2, &mut pre.gain, &mut pre.amargin] {
                        *v = Vec::new();
                    }
                    pre.cap = Vec::new();
                    pre.cap_tag = Vec::new();
                    pre.tm = Margins::default();
                    pre.near = Vec::new();
                    pre.guess = Vec::new();
                    p.torque_peak = Some(TorqueRange::new(RangeWork {
                        x: p.x.clone(),
                        u: p.u.clone(),
                        pre,
                        torque: t.clone(),
                        enc,
                        tlo,
                        thi,
                    }));
                }
                p
            });
        }
        for &(i, r) in &bad {
            if !r.is_finite() {
                return Err(Error::infeasible(format!(
                    "the model could not be evaluated on s in [{:.6}, {:.6}]",
                    pre.s[i],
                    pre.s[i + 1]
                )));
            }
            // Twice the excess: the neighbours' own tightening moves this interval too.
            sc[i] *= (1.0 - 1e-9) / (r * r);
            marks.tight[i] = round as u32 + 1;
        }
        // New tangent points change every interval's constraints.
        all = viscous;
        if viscous {
            y0 = tangent_points(&sol.x);
        }
    }
    Err(Error::infeasible(format!(
        "the limits could not be certified between grid points in {MAX_ROUNDS} rounds; try a \
         finer grid (grid = {})",
        options.grid
    )))
}

/// The share of a torque limit up to which the solver leaves the certificate's curvature
/// margin beforehand (`torque_margins`); a larger one is left to the certificate, which
/// refines such an interval (sub-intervals) and tightens it by less.
const MARGIN_SHARE: f64 = 5e-4;

/// Where the torque rows leave the certificate's curvature margin, so that the first solution
/// already holds the torque between the grid points (the certificate still decides). On
/// interval `i` the certificate bounds joint `j`'s torque by its larger end value (padded for
/// rounding) plus `Δ²/8 max(0, -(T0 u + T1 x + T2).lo)` over the interval (the lower side with
/// `.hi`), the `T` enclosures over the interval's box ([`bound::Enclosures`]); bounding each
/// term apart gives a margin linear in `x` and, for each sign of `u`, in `u` (`torque_rows`).
///
/// A side leaves it where it can bind and the margin is small: where its torque can come near
/// the limit (`Pre::near`, see [`Near`]) and where the margin at a guess of the speed
/// (`Pre::guess`) is at most [`MARGIN_SHARE`] of the limit (twice that in a box that is not
/// cut further, 8 times where fewer than an eighth of a long box's intervals are over it:
/// another round would cost more than their tightening). Where a quarter of a long box's
/// intervals would leave one but for a margin over that share, the box is cut first (into up
/// to 8 boxes of at least 16 intervals: a box's jets cost about as much as another round on 16
/// intervals; into at least 4, fewer narrow too little).
fn torque_margins(pre: &Pre, t: &Torque, enc: &mut bound::Enclosures) -> Margins {
    let n = pre.n;
    let m = pre.intervals();
    // Per joint and side: 1 / (the share of the limit) (0: no limit), and a rounding pad.
    let inv: Vec<[f64; 2]> = (0..n)
        .map(|j| {
            [t.upper[j], t.lower[j]].map(|l| {
                if l.is_finite() {
                    1.0 / (MARGIN_SHARE * l.abs())
                } else {
                    0.0
                }
            })
        })
        .collect();
    let pad: Vec<[f64; 2]> = (0..n)
        .map(|j| {
            [t.upper[j], t.lower[j]].map(|l| 4.0 * soave_robot::interval::PAD * l.abs() + 2e-10)
        })
        .collect();
    // Interval i with its box's terms `g` (per joint): into `on` the sides that leave a
    // margin (bits), and the largest excess over the share among those that can bind but are
    // over it.
    let flags = |i: usize, g: &[[f64; 6]], allow: f64, on: &mut [u8]| -> f64 {
        let dl = pre.s[i + 1] - pre.s[i];
        let d = 0.125 * dl * dl;
        let x = pre.guess[i];
        let mut worst = 0.0f64;
        for j in 0..n {
            let near = pre.near[i * n + j];
            on[j] = 0;
            for s in 0..2 {
                if near & (1 << s) == 0 || inv[j][s] == 0.0 {
                    continue;
                }
                let over = (d * (g[j][2 + s] * x + g[j][4 + s]) + pad[j][s]) * inv[j][s];
                if over <= allow {
                    on[j] |= 1 << s;
                } else {
                    worst = worst.max(over);
                }
            }
        }
        worst
    };
    let parts = |v: [soave_robot::interval::Iv; 3]| {
        let [t0, t1, t2] = v;
        [
            (-t0.lo).max(0.0),
            t0.hi.max(0.0),
            (-t1.lo).max(0.0),
            t1.hi.max(0.0),
            (-t2.lo).max(0.0),
            t2.hi.max(0.0),
        ]
    };
    let mut tm = Margins {
        box_of: vec![0; m],
        terms: Vec::new(),
        on: vec![0; m * n],
    };
    let mut i = 0;
    while i < m {
        let (i0, i1) = enc.box_span(i);
        let b = tm.terms.len() / n;
        for j in 0..n {
            tm.terms.push(parts(enc.curvature_terms(pre, i0, j)));
        }
        // Whether to cut the box: from up to 64 of its intervals.
        let len = i1 - i0;
        let mut row = vec![0u8; n];
        let cut = if len >= 32 {
            let step = len.div_ceil(64);
            let (mut worst, mut count, mut seen) = (0.0f64, 0, 0);
            for k in (i0..i1).step_by(step) {
                seen += 1;
                let w = flags(k, &tm.terms[b * n..], 1.0, &mut row);
                if w > 1.0 {
                    count += 1;
                    worst = worst.max(w);
                }
            }
            // A cut into fewer than 4 (a box under 64 intervals) narrows too little.
            let k = (worst.powf(0.6).ceil() as usize).clamp(2, 8).min(len / 16);
            if 4 * count >= seen && k >= 4.min(worst.powf(0.6).ceil() as usize) {
                Ok(k)
            } else {
                Err(8 * count < seen)
            }
        } else {
            Ok(0)
        };
        // How far over the share a side may be and still leave its margin: up to twice where
        // the box is not cut further, 8 times where few intervals of a long box are over
        // (another round would cost more than their tightening).
        let allow = match cut {
            Ok(k) if k >= 2 => {
                tm.terms.truncate(b * n);
                enc.cut_into(i0, k);
                continue;
            }
            Ok(_) => 2.0,
            Err(true) => 8.0,
            Err(false) => 1.0,
        };
        for k in i0..i1 {
            tm.box_of[k] = b as u32;
            let (g, on) = (
                &tm.terms[b * n..(b + 1) * n],
                &mut tm.on[k * n..(k + 1) * n],
            );
            flags(k, g, allow, on);
        }
        i = i1;
    }
    tm
}

/// The grid points' `x` that the tangent points `y0` stand for, times `f`.
fn sol_x_or(y0: &Tangent, m: usize, f: f64) -> Vec<f64> {
    let mut x = vec![0.0; m + 1];
    for i in 0..m {
        x[i] = y0[TANGENT * i] * f;
        x[i + 1] = y0[TANGENT * i + 1] * f;
    }
    x
}

/// Tangent points of the viscous bounds per interval end from a solution (floored, so that
/// the tangent's slope stays finite).
fn tangent_points(x: &[f64]) -> Vec<f64> {
    let xmax = x.iter().fold(0.0f64, |m, v| m.max(*v));
    // A tangent at a tiny x would hold the next solution there (its slope grows as 1/√x).
    let floor = (1e-2 * xmax).max(1e-300);
    let m = x.len() - 1;
    let mut y = vec![0.0; TANGENT * m];
    for i in 0..m {
        y[TANGENT * i] = x[i].max(floor);
        y[TANGENT * i + 1] = x[i + 1].max(floor);
        y[TANGENT * i + 3] = f64::INFINITY;
    }
    y
}

#[allow(clippy::too_many_arguments)]
fn finish(
    path: &JointPath,
    pre: &Pre,
    limits: &Limits,
    sc: &[f64],
    y0: &Tangent,
    sol: Solved,
    rounds: usize,
    [velocity_peak, acceleration_peak]: [Vec<f64>; 2],
    tcp_peak: Option<f64>,
) -> Result<Parameterization> {
    let n = pre.intervals();
    let s = &pre.s;
    let mut t = vec![0.0; n + 1];
    let mut stuck = None;
    for i in 0..n {
        let den = sol.x[i].sqrt() + sol.x[i + 1].sqrt();
        if den <= 0.0 {
            stuck = Some(i);
            t[i + 1] = f64::INFINITY;
        } else {
            t[i + 1] = t[i] + 2.0 * (s[i + 1] - s[i]) / den;
        }
    }
    let xmax = sol.x.iter().fold(0.0f64, |m, v| m.max(*v));
    let mut stops = Vec::new();
    let mut h = Vec::new();
    for (i, &si) in s.iter().enumerate().take(n).skip(1) {
        if sol.x[i] <= 1e-12 * xmax {
            let mut binding = Vec::new();
            for k in [i - 1, i] {
                halves(pre, k, limits, sc[k], y0, &mut h);
                for c in active(&h, sol.u[k], sol.x[k]) {
                    if !binding.contains(&c) {
                        binding.push(c);
                    }
                }
            }
            stops.push(Stop { s: si, binding });
        }
    }
    if let Some(i) = stuck {
        halves(pre, i, limits, sc[i], y0, &mut h);
        let why = active(&h, sol.u[i], sol.x[i]);
        return Err(Error::infeasible(format!(
            "the path velocity is zero on the whole of s in [{:.6}, {:.6}], so the motion never \
             passes it; limited by {}{}",
            s[i],
            s[i + 1],
            describe(&why),
            gravity_note(pre)
        )));
    }
    Ok(Parameterization {
        path: path.clone(),
        s: pre.s.clone(),
        x: sol.x,
        u: sol.u,
        t,
        stops,
        rounds,
        velocity_peak,
        acceleration_peak,
        torque_peak: None,
        tcp_peak,
    })
}
