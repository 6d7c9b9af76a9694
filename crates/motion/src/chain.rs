//! A blended sequence of moves timed by TOPP as one path: the moves' joint paths joined end to
//! end, each corner rounded geometrically in joint space, and one time-optimal
//! parameterization of the whole (at rest at the chain's two ends only).
//!
//! ```
//! use soave_motion::{CartesianTopp, End, Program, ToppChain};
//! use std::sync::Arc;
//! let robot = Arc::new(soave_robot::builtin("ur5e")?);
//! let q0 = [0.0, -1.2, 1.0, -1.4, 1.2, 0.0];
//! let mut chain = ToppChain::new(&robot, &q0)?;
//! chain.joint(&[0.6, -0.9, 0.7, -1.2, 1.0, 0.3], End::Fly { percent: 50.0 })?;
//! chain.joint(&[1.0, -1.3, 1.2, -1.5, 1.3, 0.6], End::Fine)?;
//! let seg = chain.build(&CartesianTopp::default())?;
//! let corner = &seg.chain().unwrap().corners[0];
//! assert!(corner.joint_deviation > 0.0);
//! let mut p = Program::new(&robot, &q0)?;
//! p.push(Box::new(seg), End::Fine)?;
//! assert!(p.plan()?.certificate().holds(1e-9));
//! # Ok::<(), soave_motion::Error>(())
//! ```
//!
//! The path parameter `s` of the chain is the joint-space arc length of the moves as
//! programmed (the Euclidean length of a joint move's straight line; the summed knot-to-knot
//! length of a Cartesian move's fitted path), so that move `k` spans `[S_k, S_k + L_k]`. The
//! corner between moves `k` and `k + 1` (at `S_{k+1}`) is cut out over `[S_{k+1} - r,
//! S_{k+1} + r]` and replaced by the quintic (per joint) that meets both moves' `q`, `q'` and
//! `q''` where it leaves and rejoins them: the path is continuous in `q`, `q'` and `q''`
//! across every corner, so that TOPP's path acceleration stays finite through it.
//!
//! The zone's half-width `r` follows the move's [`End`], as the fly moves of the motion layer
//! do, at most half of either adjoining move (two corners of one move never overlap):
//! - [`End::Fly`] `{ percent }`: `r = percent / 100 * min(L_k, L_{k+1}) / 2`;
//! - [`End::FlyDistance`] and [`End::FlyCartesian`] `{ distance }`: the largest `r` whose
//!   rounded corner keeps the TCP within `distance` of the corner's TCP (bisection, each
//!   candidate checked by forward kinematics at 65 points of the rounded corner).

use crate::cartesian::{CartesianMove, CartesianOptions};
use crate::error::{Error, Result};
use crate::program::End;
use crate::segment::{JointState, Segment, Workspace};
use crate::time_optimal::{
    fit_path, model_limits, topp_error, CartesianTopp, PathFit, TimeOptimal,
};
use soave_robot::nalgebra::Vector3;
use soave_robot::{forward_kinematics, Model, Transform};
use soave_topp::{parameterize, JointPath, Options, Parameterization, TcpSpeed};
use soave_traj::PiecewisePolynomial;
use std::sync::Arc;

/// Points of a rounded corner where the TCP's distance from the corner is measured.
const CORNER_SAMPLES: usize = 64;

/// Bisection steps for the zone of a distance blend.
const ZONE_STEPS: usize = 40;

/// Relative distance (to the move's length) within which a cut snaps onto a knot.
const SNAP: f64 = 1e-9;

/// Grid intervals per move at most, and for the whole chain at most.
const MAX_GRID: usize = 1_000_000;

/// Pieces each rounded corner is cut into on the path (each piece's ends are points of TOPP's
/// grid, so that a small corner is resolved however fine the rest of the grid is).
const CORNER_PIECES: usize = 24;

/// The curve that rounds a chain's corners ([`ToppChain::set_corner_shape`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CornerShape {
    /// The cubic (per joint) that meets both moves' `q` and `q'`: between two joint moves the
    /// parabola of constant `q''` (the least curvature a blend of the zone can have, so the
    /// fastest corner); `q''` steps where it leaves and rejoins the moves.
    #[default]
    Cubic,
    /// The quintic that meets `q`, `q'` and `q''` too: continuous in `q''` (no step in the
    /// joint accelerations at the zone's ends), with a peak curvature 1.875 times the
    /// parabola's between two joint moves, so a slower corner.
    Quintic,
}

/// A chain of moves that blend into each other, to be timed as one path by TOPP
/// ([`ToppChain::build`]); see the module's documentation for the geometry.
#[derive(Debug, Clone)]
pub struct ToppChain {
    model: Arc<Model>,
    q0: Vec<f64>,
    moves: Vec<ChainItem>,
    shape: CornerShape,
}

/// One move of a chain as given.
#[derive(Debug, Clone)]
struct ChainItem {
    geom: Geom,
    end: End,
    qf: Vec<f64>,
}

#[derive(Debug, Clone)]
enum Geom {
    /// A joint move: the straight line from the first vector to the second.
    Joint(Vec<f64>, Vec<f64>),
    /// A linear or circular move, with the TCP speed it asks for.
    Cartesian(Arc<CartesianMove>, Option<f64>),
}

/// A move of a chain on the chain's path and clock ([`ChainReport::moves`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ChainMove {
    /// "joint", "linear" or "circular".
    pub kind: &'static str,
    /// Where the move's programmed path starts and ends on the chain's path parameter (the
    /// middles of the corners it shares with its neighbours).
    pub path_start: f64,
    /// See `path_start`.
    pub path_end: f64,
    /// When the chain passes `path_start` and `path_end` [s, on the segment's clock].
    pub start: f64,
    /// See `start`.
    pub end: f64,
    /// For a linear or circular move: how closely its fitted joint path follows its TCP path.
    pub fit: Option<PathFit>,
}

/// A rounded corner of a chain ([`ChainReport::corners`]): move `from` blends into `from + 1`.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainCorner {
    /// The move (index in the chain) that blends out.
    pub from: usize,
    /// The ending it asked for.
    pub asked: End,
    /// Half-width of the zone on the path parameter (rad of joint-space arc length).
    pub radius: f64,
    /// When the path leaves the programmed moves and rejoins them [s, segment clock].
    pub start: f64,
    /// See `start`.
    pub end: f64,
    /// The smallest distance of the rounded corner from the corner in joint space (largest
    /// joint difference) [rad or m]: how far the path passes from the via point.
    pub joint_deviation: f64,
    /// The smallest distance of the TCP on the rounded corner from the corner's TCP [m].
    pub tcp_deviation: f64,
    /// The largest distance of the TCP on the rounded corner from the corner's TCP [m]: at
    /// most the distance a [`End::FlyDistance`] asks for.
    pub tcp_max_distance: f64,
}

/// How a chain was timed ([`TimeOptimal::chain`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ChainReport {
    /// The moves in order.
    pub moves: Vec<ChainMove>,
    /// The corners in order (one per move but the last).
    pub corners: Vec<ChainCorner>,
    /// The TCP speed limit TOPP kept along the whole chain [m/s] (`None`: none).
    pub tcp_speed: Option<f64>,
}

impl ChainReport {
    /// The largest TCP deviation of a Cartesian move's fitted joint path [m] (0 without one).
    #[must_use]
    pub fn max_fit_deviation(&self) -> f64 {
        self.moves
            .iter()
            .filter_map(|m| m.fit.map(|f| f.position_deviation))
            .fold(0.0, f64::max)
    }
}

/// A knot of a cubic Hermite joint path on the chain's parameter.
#[derive(Debug, Clone)]
struct HKnot {
    s: f64,
    q: Vec<f64>,
    m: Vec<f64>,
}

/// A move's joint path as Hermite knots on `[0, len]` of its own parameter.
#[derive(Debug, Clone)]
struct Part {
    knots: Vec<HKnot>,
    len: f64,
}

/// `q`, `q'`, `q''` of a cubic Hermite interval at `x`.
fn hermite_at(a: &HKnot, b: &HKnot, x: f64, j: usize) -> (f64, f64, f64) {
    let c = cubic(a, b, j);
    let u = x - a.s;
    (
        c[0] + u * (c[1] + u * (c[2] + u * c[3])),
        c[1] + u * (2.0 * c[2] + 3.0 * u * c[3]),
        2.0 * c[2] + 6.0 * u * c[3],
    )
}

/// The power-basis coefficients (in `s - a.s`) of joint `j` of a Hermite interval.
fn cubic(a: &HKnot, b: &HKnot, j: usize) -> [f64; 4] {
    let h = b.s - a.s;
    let (p0, p1, m0, m1) = (a.q[j], b.q[j], a.m[j], b.m[j]);
    let d = (p1 - p0) / h;
    [
        p0,
        m0,
        (3.0 * d - 2.0 * m0 - m1) / h,
        (m0 + m1 - 2.0 * d) / (h * h),
    ]
}

/// The quintic (power basis in `s - s0`, width `h`) that meets `(p, v, a)` at both ends.
fn quintic(p0: f64, v0: f64, a0: f64, p1: f64, v1: f64, a1: f64, h: f64) -> [f64; 6] {
    let (h2, h3) = (h * h, h * h * h);
    let dp = p1 - p0;
    [
        p0,
        v0,
        0.5 * a0,
        (20.0 * dp - (8.0 * v1 + 12.0 * v0) * h - (3.0 * a0 - a1) * h2) / (2.0 * h3),
        (-30.0 * dp + (14.0 * v1 + 16.0 * v0) * h + (3.0 * a0 - 2.0 * a1) * h2) / (2.0 * h3 * h),
        (12.0 * dp - 6.0 * (v1 + v0) * h - (a1 - a0) * h2) / (2.0 * h3 * h2),
    ]
}

/// The cubic (power basis in `s - s0`, width `h`) that meets `(p, v)` at both ends, padded to
/// six coefficients.
fn cubic_blend(p0: f64, v0: f64, p1: f64, v1: f64, h: f64) -> [f64; 6] {
    let d = (p1 - p0) / h;
    [
        p0,
        v0,
        (3.0 * d - 2.0 * v0 - v1) / h,
        (v0 + v1 - 2.0 * d) / (h * h),
        0.0,
        0.0,
    ]
}

/// `c` (power basis about `s0`) re-expanded about `s0 + d` (a Taylor shift).
fn shifted(c: &[f64; 6], d: f64) -> [f64; 6] {
    let mut out = *c;
    let n = out.len();
    for m in 0..n {
        for i in (m..n - 1).rev() {
            out[i] += d * out[i + 1];
        }
    }
    out
}

/// Value of a power-basis polynomial at `u`.
fn horner(c: &[f64], u: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, ck| acc * u + ck)
}

impl Part {
    /// `(q, q', q'')` at `x`, from the interval left of `x` (`left`) or right of it.
    fn state(&self, x: f64, left: bool) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let k = &self.knots;
        let last = k.len() - 2;
        let i = if left {
            k.partition_point(|p| p.s < x).saturating_sub(1).min(last)
        } else {
            k.partition_point(|p| p.s <= x).saturating_sub(1).min(last)
        };
        let n = k[0].q.len();
        let (mut q, mut d, mut dd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for j in 0..n {
            (q[j], d[j], dd[j]) = hermite_at(&k[i], &k[i + 1], x, j);
        }
        (q, d, dd)
    }

    /// Where a cut at `x` lands: on a knot within [`SNAP`] of it, or at `x`.
    fn snap(&self, x: f64) -> f64 {
        let tol = SNAP * self.len;
        self.knots
            .iter()
            .find(|k| (k.s - x).abs() <= tol)
            .map_or(x, |k| k.s)
    }

    /// The knots of `[a, b]` (cuts at both ends, the same cubic on every kept piece).
    fn window(&self, a: f64, b: f64) -> Vec<HKnot> {
        let tol = SNAP * self.len;
        let (qa, da, _) = self.state(a, false);
        let (qb, db, _) = self.state(b, true);
        let mut out = vec![HKnot { s: a, q: qa, m: da }];
        out.extend(
            self.knots
                .iter()
                .filter(|k| k.s > a + tol && k.s < b - tol)
                .cloned(),
        );
        out.push(HKnot { s: b, q: qb, m: db });
        out
    }
}

impl ToppChain {
    /// An empty chain of `model` (its base and tool: the TCP of the Cartesian moves and of the
    /// corner distances) starting at rest at `q0`.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for a `q0` of another length than the model's joints or not
    /// finite.
    pub fn new(model: &Arc<Model>, q0: &[f64]) -> Result<Self> {
        check_joints("q0", q0, model.dof())?;
        Ok(Self {
            model: Arc::clone(model),
            q0: q0.to_vec(),
            moves: Vec::new(),
            shape: CornerShape::default(),
        })
    }

    /// The curve that rounds the corners (default [`CornerShape::Cubic`]).
    pub fn set_corner_shape(&mut self, shape: CornerShape) {
        self.shape = shape;
    }

    /// Where the chain stands after its last move (the start without one).
    #[must_use]
    pub fn current(&self) -> &[f64] {
        self.moves.last().map_or(&self.q0, |m| &m.qf)
    }

    /// Number of moves.
    #[must_use]
    pub fn len(&self) -> usize {
        self.moves.len()
    }

    /// Whether the chain has no move.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.moves.is_empty()
    }

    /// Adds a joint move (a straight line in joint space) to `q`, ending as `end` says (every
    /// move but the last blends; the last ends [`End::Fine`]). Returns its index in the chain.
    ///
    /// # Errors
    /// [`Error::Move`] naming the move for a target of the wrong length, not finite, outside
    /// the joint limits, equal to where the chain stands, or a bad `end`.
    pub fn joint(&mut self, q: &[f64], end: End) -> Result<usize> {
        let index = self.moves.len();
        let at = |e: Error| e.in_move(index);
        check_joints("q", q, self.model.dof()).map_err(at)?;
        self.model.check_limits(q).map_err(|e| at(e.into()))?;
        end.validate().map_err(at)?;
        let qi = self.current().to_vec();
        if qi.iter().zip(q).all(|(a, b)| a == b) {
            return Err(Error::at_move(
                index,
                "the joint move does not move (its target is where the chain stands): a chain's moves must have a path",
                None,
            ));
        }
        self.moves.push(ChainItem {
            geom: Geom::Joint(qi, q.to_vec()),
            end,
            qf: q.to_vec(),
        });
        Ok(index)
    }

    /// Adds a planned linear or circular move (planned from where the chain stands, on a model
    /// with the chain's joint count), whose TCP speed TOPP keeps at most `tcp_speed` [m/s]
    /// (`None`: no limit of its own); `end` as [`ToppChain::joint`].
    ///
    /// # Errors
    /// [`Error::Move`] naming the move for a move that starts elsewhere (by more than 1e-7),
    /// does not move, or a bad `end` or `tcp_speed`.
    pub fn cartesian(
        &mut self,
        mv: Arc<CartesianMove>,
        tcp_speed: Option<f64>,
        end: End,
    ) -> Result<usize> {
        let index = self.moves.len();
        end.validate().map_err(|e| e.in_move(index))?;
        if let Some(v) = tcp_speed {
            if !(v.is_finite() && v > 0.0) {
                return Err(
                    Error::invalid("tcp_speed", v, "must be finite and > 0 [m/s]").in_move(index),
                );
            }
        }
        if mv.model().dof() != self.model.dof() {
            return Err(Error::at_move(
                index,
                format!(
                    "the {} move is for an arm of {} joints, the chain's has {}",
                    mv.kind(),
                    mv.model().dof(),
                    self.model.dof()
                ),
                None,
            ));
        }
        if mv.duration() <= 0.0 {
            return Err(Error::at_move(
                index,
                format!(
                    "the {} move does not move: a chain's moves must have a path",
                    mv.kind()
                ),
                None,
            ));
        }
        let mut ws = Workspace::new(mv.model());
        let mut st = JointState::zeros(6);
        mv.eval(0.0, &mut ws, &mut st)?;
        let cur = self.current();
        if let Some(j) = (0..6).find(|&j| (st.q[j] - cur[j]).abs() > 1e-7) {
            return Err(Error::at_move(
                index,
                format!(
                    "the {} move starts with joint {j} at {} but the chain stands at {}",
                    mv.kind(),
                    st.q[j],
                    cur[j]
                ),
                Some(0.0),
            ));
        }
        let qf = mv.end_joints().to_vec();
        self.moves.push(ChainItem {
            geom: Geom::Cartesian(mv, tcp_speed),
            end,
            qf,
        });
        Ok(index)
    }

    /// Adds a linear move of the TCP to `target` [world] planned by
    /// [`CartesianMove::linear`] from where the chain stands, its TCP speed limited to the
    /// programmed linear speed; `end` as [`ToppChain::joint`].
    ///
    /// # Errors
    /// As [`CartesianMove::linear`] and [`ToppChain::cartesian`].
    pub fn linear(
        &mut self,
        target: &Transform,
        options: &CartesianOptions,
        end: End,
    ) -> Result<usize> {
        let index = self.moves.len();
        let mv = CartesianMove::linear(&self.model, index, self.current(), target, options)
            .map_err(|e| e.in_move(index))?;
        self.cartesian(Arc::new(mv), Some(options.limits.max_linear_velocity), end)
    }

    /// Adds a circular move through `via` [m, world] to `target` [world]; as
    /// [`ToppChain::linear`].
    ///
    /// # Errors
    /// As [`CartesianMove::circular`] and [`ToppChain::cartesian`].
    pub fn circular(
        &mut self,
        via: &Vector3<f64>,
        target: &Transform,
        options: &CartesianOptions,
        end: End,
    ) -> Result<usize> {
        let index = self.moves.len();
        let mv = CartesianMove::circular(&self.model, index, self.current(), via, target, options)
            .map_err(|e| e.in_move(index))?;
        self.cartesian(Arc::new(mv), Some(options.limits.max_linear_velocity), end)
    }

    /// Times the chain by TOPP as one path: the moves' joint paths (a Cartesian move's fitted
    /// to its IK within `topp.tolerance` and `topp.angular_tolerance`, as
    /// [`TimeOptimal::cartesian`] does), the corners rounded (see the module's documentation),
    /// under `topp.limits` (`None`: the model's own, [`model_limits`]) and a TCP speed limit
    /// of `topp.tcp_speed`, by default the lowest that a Cartesian move of the chain asks for
    /// (soave-topp keeps one tool-speed limit along a path: it holds on the joint moves of a
    /// chain with a Cartesian move too). `topp.options.grid` is the grid per move.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for an empty chain, non-zero end speeds in `topp.options`;
    /// [`Error::Move`] naming the move for a move other than the last that does not blend (or a
    /// last one that does), a zero blend (`Fly { percent: 0 }`), a fit that cannot meet the
    /// tolerances, and a timing TOPP cannot find (naming the limit and the place, with the
    /// move there).
    pub fn build(&self, topp: &CartesianTopp) -> Result<TimeOptimal> {
        let n = self.moves.len();
        if n == 0 {
            return Err(Error::invalid(
                "chain",
                "no moves",
                "add at least one move before building",
            ));
        }
        for (name, v) in [
            ("start_speed", topp.options.start_speed),
            ("end_speed", topp.options.end_speed),
        ] {
            if v != 0.0 {
                return Err(Error::invalid(
                    name,
                    v,
                    "0: a chain starts and ends at rest",
                ));
            }
        }
        for (i, m) in self.moves.iter().enumerate() {
            let last = i + 1 == n;
            if last && m.end.blends() {
                return Err(Error::at_move(
                    i,
                    "the last move of a time-optimal chain must stop (End::Fine): the chain ends at rest",
                    Some(1.0),
                ));
            }
            if !last && !m.end.blends() {
                return Err(Error::at_move(
                    i,
                    "every move of a time-optimal chain but the last must blend into the next (a fly ending)",
                    Some(1.0),
                ));
            }
            if let End::Fly { percent } = m.end {
                if !last && percent <= 0.0 {
                    return Err(Error::at_move(
                        i,
                        "a blend of 0 % leaves a sharp corner, which a time-optimal chain cannot pass in motion: ask for more than 0 %",
                        Some(1.0),
                    ));
                }
            }
        }
        // the moves' joint paths
        let mut parts = Vec::with_capacity(n);
        let mut fits = Vec::with_capacity(n);
        let mut speeds: Vec<f64> = Vec::new();
        for (i, m) in self.moves.iter().enumerate() {
            let (part, fit) = match &m.geom {
                Geom::Joint(a, b) => (line_part(a, b), None),
                Geom::Cartesian(mv, v) => {
                    speeds.extend(v);
                    let (knots, fit) = fit_path(mv, topp).map_err(|e| e.in_move(i))?;
                    (fitted_part(&knots).map_err(|e| e.in_move(i))?, Some(fit))
                }
            };
            parts.push(part);
            fits.push(fit);
        }
        // the corners
        let mut data = self.model.data();
        let mut radii = Vec::with_capacity(n.saturating_sub(1));
        for i in 0..n - 1 {
            let rmax = 0.5 * parts[i].len.min(parts[i + 1].len);
            let r = match self.moves[i].end {
                End::Fly { percent } => percent / 100.0 * rmax,
                End::FlyDistance { distance } | End::FlyCartesian { distance } => {
                    let corner = self.tcp(&mut data, &parts[i + 1].knots[0].q)?;
                    let within = |r: f64, data: &mut soave_robot::Data| -> Result<bool> {
                        let c = Corner::new(&parts[i], &parts[i + 1], r, self.shape);
                        Ok(c.tcp_distances(&self.model, data, &corner)?.1 <= distance)
                    };
                    if within(rmax, &mut data)? {
                        rmax
                    } else {
                        let (mut lo, mut hi) = (0.0, rmax);
                        for _ in 0..ZONE_STEPS {
                            let mid = 0.5 * (lo + hi);
                            if within(mid, &mut data)? {
                                lo = mid;
                            } else {
                                hi = mid;
                            }
                        }
                        lo
                    }
                }
                End::Fine => 0.0,
            };
            if r.is_nan() || r <= 0.0 {
                return Err(Error::at_move(
                    i,
                    format!("the corner into move {} cannot be rounded within the zone asked for ({:?}): a sharp corner cannot be passed in motion", i + 1, self.moves[i].end),
                    Some(1.0),
                ));
            }
            radii.push(r);
        }
        // the path
        let dof = self.model.dof();
        let mut breaks = vec![0.0];
        let mut coeffs: Vec<Vec<f64>> = vec![Vec::new(); dof];
        let mut offsets = Vec::with_capacity(n);
        let mut off = 0.0;
        let mut corners_s = Vec::with_capacity(n.saturating_sub(1));
        for i in 0..n {
            offsets.push(off);
            let part = &parts[i];
            let a = if i > 0 { part.snap(radii[i - 1]) } else { 0.0 };
            let b = if i + 1 < n {
                part.snap(part.len - radii[i])
            } else {
                part.len
            };
            if b - a > SNAP * part.len {
                let w = part.window(a, b);
                for p in w.windows(2) {
                    breaks.push(off + p[1].s);
                    for (j, c) in coeffs.iter_mut().enumerate() {
                        let k = cubic(&p[0], &p[1], j);
                        c.extend_from_slice(&k);
                        c.extend_from_slice(&[0.0, 0.0]);
                    }
                }
            }
            if i + 1 < n {
                let next = &parts[i + 1];
                let na = next.snap(radii[i]);
                let c = Corner::cut(part, b, next, na, self.shape);
                let s0 = off + b;
                let s1 = off + part.len + na;
                corners_s.push((s0, s1));
                for k in 0..CORNER_PIECES {
                    let d = c.h * k as f64 / CORNER_PIECES as f64;
                    breaks.push(if k + 1 == CORNER_PIECES {
                        s1
                    } else {
                        s0 + c.h * (k + 1) as f64 / CORNER_PIECES as f64
                    });
                    for (j, cj) in coeffs.iter_mut().enumerate() {
                        cj.extend_from_slice(&shifted(&c.coef[j], d));
                    }
                }
                if (s1 - s0 - c.h).abs() > 1e-9 * (s1 - s0).max(1.0) {
                    return Err(Error::at_move(
                        i,
                        "internal: the corner's width does not match its zone",
                        None,
                    ));
                }
            }
            off += part.len;
        }
        let joints = (0..dof)
            .map(|j| PiecewisePolynomial::new(breaks.clone(), 6, coeffs[j].clone()))
            .collect::<std::result::Result<Vec<_>, _>>()?;
        let path = JointPath::new(&joints).map_err(topp_error)?;
        let mut limits = match &topp.limits {
            Some(l) => l.clone(),
            None => model_limits(&self.model)?,
        };
        let tcp = topp
            .tcp_speed
            .or_else(|| speeds.iter().copied().reduce(f64::min));
        if let Some(v) = tcp {
            limits =
                limits.with_tcp_speed(TcpSpeed::new((*self.model).clone(), v).map_err(topp_error)?);
        }
        let options = Options {
            grid: topp.options.grid.saturating_mul(n).min(MAX_GRID),
            ..topp.options
        };
        let plan = parameterize(&path, &limits, &options).map_err(|e| {
            let spans: Vec<String> = (0..n)
                .map(|i| format!("move {i} on [{:.6}, {:.6}]", offsets[i], offsets[i] + parts[i].len))
                .collect();
            Error::at_move(
                0,
                format!(
                    "the time-optimal timing of the chain of {n} moves (s is the chain's joint-space arc length: {}): {}",
                    spans.join(", "),
                    topp_error(e)
                ),
                None,
            )
        })?;
        // the report
        let moves = (0..n)
            .map(|i| ChainMove {
                kind: match &self.moves[i].geom {
                    Geom::Joint(..) => "joint",
                    Geom::Cartesian(mv, _) => mv.kind(),
                },
                path_start: offsets[i],
                path_end: offsets[i] + parts[i].len,
                start: time_at(&plan, offsets[i]),
                end: time_at(&plan, offsets[i] + parts[i].len),
                fit: fits[i],
            })
            .collect();
        let mut corners = Vec::with_capacity(n.saturating_sub(1));
        let mut q = vec![0.0; dof];
        let (mut d1, mut d2) = (vec![0.0; dof], vec![0.0; dof]);
        for (i, &(s0, s1)) in corners_s.iter().enumerate() {
            let qc = &parts[i + 1].knots[0].q;
            let pc = self.tcp(&mut data, qc)?;
            let (mut jd, mut tmin, mut tmax) = (f64::INFINITY, f64::INFINITY, 0.0_f64);
            for k in 0..=CORNER_SAMPLES {
                let s = s0 + (s1 - s0) * k as f64 / CORNER_SAMPLES as f64;
                path.eval_into(s, &mut q, &mut d1, &mut d2);
                let dj = q
                    .iter()
                    .zip(qc)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                jd = jd.min(dj);
                let d = (self.tcp(&mut data, &q)? - pc).norm();
                tmin = tmin.min(d);
                tmax = tmax.max(d);
            }
            corners.push(ChainCorner {
                from: i,
                asked: self.moves[i].end,
                radius: radii[i],
                start: time_at(&plan, s0),
                end: time_at(&plan, s1),
                joint_deviation: jd,
                tcp_deviation: tmin,
                tcp_max_distance: tmax,
            });
        }
        let report = ChainReport {
            moves,
            corners,
            tcp_speed: tcp,
        };
        Ok(TimeOptimal::from_plan(plan).with_chain(report))
    }

    /// The TCP position at `q`.
    fn tcp(&self, data: &mut soave_robot::Data, q: &[f64]) -> Result<Vector3<f64>> {
        Ok(forward_kinematics(&self.model, data, q)?.translation.vector)
    }
}

/// A rounded corner: the quintic per joint from the cut of one part to the cut of the next.
struct Corner {
    coef: Vec<[f64; 6]>,
    h: f64,
}

impl Corner {
    /// The corner of `a` into `b` with the zone `r` on both sides.
    fn new(a: &Part, b: &Part, r: f64, shape: CornerShape) -> Self {
        Self::cut(a, a.snap(a.len - r), b, b.snap(r), shape)
    }

    /// The corner from `a` at `xa` to `b` at `xb` (their own parameters).
    fn cut(a: &Part, xa: f64, b: &Part, xb: f64, shape: CornerShape) -> Self {
        let (p0, v0, a0) = a.state(xa, true);
        let (p1, v1, a1) = b.state(xb, false);
        let h = (a.len - xa) + xb;
        let coef = (0..p0.len())
            .map(|j| match shape {
                CornerShape::Cubic => cubic_blend(p0[j], v0[j], p1[j], v1[j], h),
                CornerShape::Quintic => quintic(p0[j], v0[j], a0[j], p1[j], v1[j], a1[j], h),
            })
            .collect();
        Self { coef, h }
    }

    /// The smallest and largest TCP distance from `corner` on the rounded corner.
    fn tcp_distances(
        &self,
        model: &Model,
        data: &mut soave_robot::Data,
        corner: &Vector3<f64>,
    ) -> Result<(f64, f64)> {
        let n = self.coef.len();
        let mut q = vec![0.0; n];
        let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
        for k in 0..=CORNER_SAMPLES {
            let u = self.h * k as f64 / CORNER_SAMPLES as f64;
            for j in 0..n {
                q[j] = horner(&self.coef[j], u);
            }
            let d = (forward_kinematics(model, data, &q)?.translation.vector - corner).norm();
            lo = lo.min(d);
            hi = hi.max(d);
        }
        Ok((lo, hi))
    }
}

/// A joint move's straight line as a Hermite part on its Euclidean length.
fn line_part(a: &[f64], b: &[f64]) -> Part {
    let len = a
        .iter()
        .zip(b)
        .map(|(x, y)| (y - x).powi(2))
        .sum::<f64>()
        .sqrt();
    let m: Vec<f64> = a.iter().zip(b).map(|(x, y)| (y - x) / len).collect();
    Part {
        knots: vec![
            HKnot {
                s: 0.0,
                q: a.to_vec(),
                m: m.clone(),
            },
            HKnot {
                s: len,
                q: b.to_vec(),
                m,
            },
        ],
        len,
    }
}

/// A Cartesian move's fitted knots (on its path fraction) as a part on its joint-space length
/// (the summed distance between consecutive knots).
fn fitted_part(knots: &[crate::time_optimal::Knot]) -> Result<Part> {
    let len: f64 = knots
        .windows(2)
        .map(|w| {
            w[0].q
                .iter()
                .zip(&w[1].q)
                .map(|(x, y)| (y - x).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .sum();
    if !(len.is_finite() && len > 0.0) {
        return Err(Error::invalid(
            "move",
            "a Cartesian move whose joints do not move",
            "a chain's moves must move the joints",
        ));
    }
    Ok(Part {
        knots: knots
            .iter()
            .map(|k| HKnot {
                s: k.sigma * len,
                q: k.q.to_vec(),
                m: k.m.iter().map(|m| m / len).collect(),
            })
            .collect(),
        len,
    })
}

/// The time [s] at which the parameterization passes `s`.
fn time_at(plan: &Parameterization, s: f64) -> f64 {
    let g = plan.grid();
    let (x, u, t) = (
        plan.path_speed_squared(),
        plan.path_acceleration(),
        plan.times(),
    );
    let s = s.clamp(g[0], g[g.len() - 1]);
    let i = g
        .partition_point(|v| *v <= s)
        .saturating_sub(1)
        .min(u.len() - 1);
    let ds = s - g[i];
    let v0 = x[i].sqrt();
    let root = (x[i] + 2.0 * u[i] * ds).max(0.0).sqrt();
    let tau = if v0 + root > 0.0 {
        2.0 * ds / (v0 + root)
    } else {
        0.0
    };
    (t[i] + tau).min(plan.duration())
}

fn check_joints(name: &str, q: &[f64], n: usize) -> Result<()> {
    if q.len() != n {
        return Err(Error::invalid(
            name,
            format!("a vector of {} entries", q.len()),
            format!("one entry per joint ({n})"),
        ));
    }
    if let Some(v) = q.iter().find(|v| !v.is_finite()) {
        return Err(Error::invalid(name, v, "must be finite"));
    }
    Ok(())
}
