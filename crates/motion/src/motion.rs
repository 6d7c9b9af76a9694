//! A planned program: one exact joint trajectory, its timing and its limit certificate.

use crate::error::{Error, Result};
use crate::program::{blend_state, Body, Step};
use crate::segment::{JointState, Workspace};
use crate::torque::{self, CubicWindow};
use crate::window::{Extremes, Term};
use rayon::prelude::*;
use soave_robot::{JointKind, Model, Transform};
use std::sync::Arc;

/// Torque points per part below which the certificate's grid is not split (handing a part to
/// another thread costs microseconds; a point, eval plus RNEA, about 0.3 us).
const TORQUE_POINTS_PER_THREAD: usize = 4000;

/// Per joint the peak |torque| of a range of grid points, the (piece, time) of the points over
/// an effort limit, and per (piece, joint) the largest |torque| with its time.
type GridPeaks = (Vec<f64>, Vec<(usize, f64)>, Vec<(f64, f64)>);

/// Golden-section iterations refining the largest sampled torque of each joint on each sampled
/// piece (the bracket, two grid intervals, shrinks by 0.618 each: 24 leave 1e-5 of it).
const TORQUE_REFINE_ITERATIONS: usize = 24;

/// One piece of the timeline: a move alone, or the blend of a move into the next.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Piece {
    Solo(usize),
    Blend(usize),
}

/// A move that was slowed (uniform time scaling: velocities / factor, accelerations /
/// factor²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slowdown {
    /// The move's index.
    pub index: usize,
    /// Its total slow-down factor (new duration / planned duration), > 1.
    pub factor: f64,
    /// The part needed for the move alone to keep the joint limits (1 when none).
    pub for_limits: f64,
    /// The part needed for its blends to keep the joint limits (1 when none).
    pub for_blends: f64,
    /// The part needed to keep the effort limits (dynamic scaling; 1 when none).
    pub for_torque: f64,
    /// The joint whose effort limit set `for_torque`.
    pub torque_joint: Option<usize>,
}

impl Slowdown {
    /// Why the move was slowed: "joint limits", "blend", "torque, joint j", joined by "; ".
    #[must_use]
    pub fn reason(&self) -> String {
        let mut r = Vec::new();
        if self.for_limits > 1.0 {
            r.push("joint limits".to_string());
        }
        if self.for_blends > 1.0 + 1e-12 {
            r.push("blend".to_string());
        }
        if let (true, Some(j)) = (self.for_torque > 1.0, self.torque_joint) {
            r.push(format!("torque, joint {j}"));
        }
        r.join("; ")
    }
}

/// When a move runs on the program's clock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoveTiming {
    /// Index of the move.
    pub index: usize,
    /// Kind of segment ("joint", "linear", "dwell", ...).
    pub kind: &'static str,
    /// Start [s] (inside the previous blend when it blends in).
    pub start: f64,
    /// End [s] (inside the next blend when it blends out).
    pub end: f64,
}

/// A blend on the program's clock: move `from` blends into move `from + 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlendTiming {
    /// Index of the move that blends out.
    pub from: usize,
    /// Start [s].
    pub start: f64,
    /// End [s].
    pub end: f64,
}

/// The limit certificate of a planned program, per joint. A use is the peak over the limit
/// (0 where the model gives no limit).
#[derive(Debug, Clone, PartialEq)]
pub struct Certificate {
    /// Peak |qd| [rad/s or m/s]: exact for joint moves and their blends, otherwise from a grid
    /// no coarser than the control period plus both sides of every break.
    pub peak_velocity: Vec<f64>,
    /// Peak |qdd| (as `peak_velocity`).
    pub peak_acceleration: Vec<f64>,
    /// Peak |jerk| inside the pieces (0 for laws without jerk, such as the trapezoid).
    pub peak_jerk: Vec<f64>,
    /// Peak |torque| [N·m or N] (rigid bodies, gravity, friction, armature): over joint moves
    /// and their blends a rigorous upper bound (interval inverse dynamics, branch and bound,
    /// within [`crate::torque::TOLERANCE`] of the effort limit above `torque_reached`); over
    /// other segments the largest on the control period's grid plus both sides of every break,
    /// each joint's largest on each piece refined by a golden-section search (sampled, not a
    /// bound).
    pub peak_torque: Vec<f64>,
    /// Largest |torque| computed at a point of the motion (a torque the motion reaches;
    /// `peak_torque` is at least this).
    pub torque_reached: Vec<f64>,
    /// Lowest q reached.
    pub min_position: Vec<f64>,
    /// Highest q reached.
    pub max_position: Vec<f64>,
    /// peak_velocity / velocity limit.
    pub velocity_use: Vec<f64>,
    /// peak_acceleration / acceleration limit.
    pub acceleration_use: Vec<f64>,
    /// peak_torque / effort limit.
    pub torque_use: Vec<f64>,
    /// Number of points where the torque was computed.
    pub torque_points: usize,
    /// Number of interval enclosures of the torque (time boxes of the branch and bound).
    pub torque_boxes: usize,
    /// Number of sampled torque maxima (one per joint and sampled piece) refined by a
    /// golden-section search between their grid neighbours; their points are counted in
    /// `torque_points`.
    pub torque_refinements: usize,
}

impl Certificate {
    /// Whether every peak is within its limit (with `tolerance`, relative) and every position
    /// within the joint range.
    #[must_use]
    pub fn holds(&self, tolerance: f64) -> bool {
        let ok = |u: &[f64]| u.iter().all(|&x| x <= 1.0 + tolerance);
        ok(&self.velocity_use) && ok(&self.acceleration_use) && ok(&self.torque_use)
    }
}

/// Samples of a planned program on a time grid (row-major: sample after sample).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MotionSamples {
    /// Number of joints.
    pub dof: usize,
    /// Times [s], the last exactly at the end.
    pub time: Vec<f64>,
    /// q, `n x dof`.
    pub q: Vec<f64>,
    /// qd, `n x dof`.
    pub qd: Vec<f64>,
    /// qdd, `n x dof`.
    pub qdd: Vec<f64>,
    /// jerk, `n x dof` (0 where the law defines none).
    pub jerk: Vec<f64>,
    /// Tool position in the world [m], `n x 3`.
    pub tcp_position: Vec<f64>,
    /// Tool twist in world axes (linear [m/s], angular [rad/s]), `n x 6`.
    pub tcp_twist: Vec<f64>,
}

/// A planned program: one exact joint trajectory from rest to rest.
#[derive(Debug, Clone)]
pub struct Motion {
    model: Arc<Model>,
    steps: Vec<Arc<Step>>,
    period: f64,
    scales: Vec<f64>,
    overlaps: Vec<f64>,
    starts: Vec<f64>,
    piece_starts: Vec<f64>,
    pieces: Vec<Piece>,
    duration: f64,
    certificate: Certificate,
    slowed: Vec<Slowdown>,
    /// (move, time) where a torque, or the bound of one, is over an effort limit.
    torque_over: Vec<(usize, f64)>,
    /// The moves that asked to fly into the next one and stop at their target instead.
    pub(crate) unmade_blends: Vec<usize>,
}

impl Motion {
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn assemble(
        model: &Arc<Model>,
        steps: &[Arc<Step>],
        period: f64,
        scales: Vec<f64>,
        overlaps: Vec<f64>,
        starts: Vec<f64>,
        pieces: Vec<(f64, Piece)>,
        duration: f64,
        kinematic: Extremes,
        slowed: Vec<Slowdown>,
    ) -> Result<Self> {
        let dof = model.dof();
        let mut m = Motion {
            model: Arc::clone(model),
            steps: steps.to_vec(),
            period,
            scales,
            overlaps,
            starts,
            piece_starts: pieces.iter().map(|p| p.0).collect(),
            pieces: pieces.iter().map(|p| p.1).collect(),
            duration,
            certificate: Certificate {
                peak_velocity: kinematic.velocity,
                peak_acceleration: kinematic.acceleration,
                peak_jerk: kinematic.jerk,
                peak_torque: vec![0.0; dof],
                torque_reached: vec![0.0; dof],
                min_position: kinematic.qmin,
                max_position: kinematic.qmax,
                velocity_use: vec![0.0; dof],
                acceleration_use: vec![0.0; dof],
                torque_use: vec![0.0; dof],
                torque_points: 0,
                torque_boxes: 0,
                torque_refinements: 0,
            },
            slowed,
            torque_over: Vec::new(),
            unmade_blends: Vec::new(),
        };
        m.torques()?;
        let c = &mut m.certificate;
        let use_of = |peak: f64, limit: f64| if limit.is_finite() { peak / limit } else { 0.0 };
        for (j, joint) in model.joints().iter().enumerate() {
            let l = joint.limits;
            c.velocity_use[j] = use_of(c.peak_velocity[j], l.velocity);
            c.acceleration_use[j] = use_of(c.peak_acceleration[j], l.planning_acceleration());
            c.torque_use[j] = use_of(c.peak_torque[j], l.effort);
        }
        Ok(m)
    }

    /// The torque part of the certificate: joint moves and their blends by the branch and
    /// bound of [`crate::torque`] (a rigorous bound), other segments on the control period's
    /// grid plus both sides of every break (sampled).
    fn torques(&mut self) -> Result<()> {
        let dof = self.model.dof();
        let mut windows = Vec::new();
        let mut sampled = vec![false; self.pieces.len()];
        // the piece of every window
        let mut window_piece = Vec::new();
        for (k, piece) in self.pieces.iter().enumerate() {
            window_piece.resize(windows.len(), k.saturating_sub(1));
            let t0 = self.piece_starts[k];
            let t1 = self
                .piece_starts
                .get(k + 1)
                .copied()
                .unwrap_or(self.duration);
            let joint = |i: usize| match &self.steps[i].body {
                Body::Joint(mv, _) => Some(mv),
                Body::Other(_) => None,
            };
            match *piece {
                Piece::Solo(i) => match joint(i) {
                    Some(mv) => {
                        let s = self.starts[i];
                        let term = Term {
                            mv,
                            scale: self.scales[i],
                            offset: 0.0,
                        };
                        CubicWindow::collect(
                            &[term],
                            &self.steps[i].qi,
                            s,
                            t0 - s,
                            t1 - s,
                            &mut windows,
                        );
                    }
                    None => sampled[k] = true,
                },
                Piece::Blend(i) => match (joint(i), joint(i + 1)) {
                    (Some(ma), Some(mb)) => {
                        let s = self.starts[i];
                        let terms = [
                            Term {
                                mv: ma,
                                scale: self.scales[i],
                                offset: 0.0,
                            },
                            Term {
                                mv: mb,
                                scale: self.scales[i + 1],
                                offset: self.starts[i + 1] - s,
                            },
                        ];
                        CubicWindow::collect(
                            &terms,
                            &self.steps[i].qi,
                            s,
                            t0 - s,
                            t1 - s,
                            &mut windows,
                        );
                    }
                    _ => sampled[k] = true,
                },
            }
        }
        window_piece.resize(windows.len(), self.pieces.len().saturating_sub(1));
        let limits: Vec<f64> = self
            .model
            .joints()
            .iter()
            .map(|j| j.limits.effort)
            .collect();
        let mut data = self.model.data();
        let b = torque::bound(&self.model, &mut data, &windows, &limits)?;
        let mut over: Vec<(usize, f64)> =
            b.over.iter().map(|&(w, t)| (window_piece[w], t)).collect();
        let mut peak = b.bound;
        let mut reached = b.reached;

        // The other segments: sampled.
        let mut times = Vec::new();
        if sampled.iter().any(|&s| s) {
            times = soave_traj::grid(0.0, self.duration, self.period)?;
            for (i, step) in self.steps.iter().enumerate() {
                for b in step.segment().breaks() {
                    let t = self.starts[i] + b * self.scales[i];
                    let eps = 1e-9 * t.abs().max(1.0);
                    times.extend([t - eps, t + eps]);
                }
            }
            for &t in &self.piece_starts {
                let eps = 1e-9 * t.abs().max(1.0);
                times.extend([t - eps, t + eps]);
            }
            times.retain(|&t| (0.0..=self.duration).contains(&t) && sampled[self.piece_at(t)]);
        }
        // The grid splits into ranges that threads share (each with its own workspace); the
        // peaks do not depend on the split.
        let parts = soave_traj::parallel::threads()
            .min(times.len() / TORQUE_POINTS_PER_THREAD)
            .max(1);
        let this = &*self;
        let chunk = times.len().div_ceil(parts).max(1);
        let lim = &limits;
        let pieces = self.pieces.len();
        let run = |ts: &[f64]| -> Result<GridPeaks> {
            let mut ws = Workspace::new(&this.model);
            let mut s = JointState::zeros(dof);
            let mut peak = vec![0.0; dof];
            let mut over = Vec::new();
            let mut best = vec![(0.0_f64, 0.0_f64); pieces * dof];
            for &t in ts {
                this.eval(t, &mut ws, &mut s)?;
                let tau = soave_robot::rnea(&this.model, &mut ws.data, &s.q, &s.qd, &s.qdd)?;
                let k = this.piece_at(t);
                for (j, (p, x)) in peak.iter_mut().zip(tau).enumerate() {
                    *p = f64::max(*p, x.abs());
                    if x.abs() > best[k * dof + j].0 {
                        best[k * dof + j] = (x.abs(), t);
                    }
                    if x.abs() > lim[j] {
                        over.push((k, t));
                    }
                }
            }
            Ok((peak, over, best))
        };
        // The ranges run on rayon's pool, shared by the whole process (no threads started per
        // plan).
        let results: Vec<Result<GridPeaks>> = if parts <= 1 {
            vec![run(&times)]
        } else {
            times.par_chunks(chunk).map(run).collect()
        };
        let mut best = vec![(0.0_f64, 0.0_f64); pieces * dof];
        for r in results {
            let (p, o, b) = r?;
            for (j, x) in p.into_iter().enumerate() {
                peak[j] = peak[j].max(x);
                reached[j] = reached[j].max(x);
            }
            over.extend(o);
            for (slot, x) in best.iter_mut().zip(b) {
                if x.0 > slot.0 {
                    *slot = x;
                }
            }
        }
        // Each joint's largest sampled torque on each sampled piece, refined by a golden-section
        // search over the two grid intervals around it (a peak between grid points is found
        // to the bracket's precision).
        let (refinements, refined_points) =
            self.refine_torques(&best, &limits, &mut peak, &mut reached, &mut over)?;
        // the moves of each piece over a limit, with the times to look at
        self.torque_over.clear();
        for (k, t) in over {
            match self.pieces[k] {
                Piece::Solo(i) => self.torque_over.push((i, t)),
                Piece::Blend(i) => self.torque_over.extend([(i, t), (i + 1, t)]),
            }
        }
        let c = &mut self.certificate;
        c.peak_torque = peak;
        c.torque_reached = reached;
        c.torque_points = times.len() + b.points + refined_points;
        c.torque_boxes = b.boxes;
        c.torque_refinements = refinements;
        Ok(())
    }

    /// The golden-section refinement of the sampled torque maxima `best` (per piece and
    /// joint: |torque| and time, 0 where the piece was not sampled). Updates the peaks, the
    /// reached torques and the points over a limit; returns the refinements made and the
    /// torque points they computed.
    fn refine_torques(
        &self,
        best: &[(f64, f64)],
        limits: &[f64],
        peak: &mut [f64],
        reached: &mut [f64],
        over: &mut Vec<(usize, f64)>,
    ) -> Result<(usize, usize)> {
        const INV_PHI: f64 = 0.618_033_988_749_894_9;
        let dof = self.model.dof();
        let mut ws = Workspace::new(&self.model);
        let mut s = JointState::zeros(dof);
        let (mut refinements, mut points) = (0, 0);
        for (slot, &(value, centre)) in best.iter().enumerate() {
            if value <= 0.0 {
                continue;
            }
            let (k, j) = (slot / dof, slot % dof);
            let lo = self.piece_starts[k];
            let hi = self
                .piece_starts
                .get(k + 1)
                .copied()
                .unwrap_or(self.duration);
            let (mut a, mut b) = (
                (centre - self.period).max(lo),
                (centre + self.period).min(hi),
            );
            if b <= a {
                continue;
            }
            let mut torque = |t: f64| -> Result<f64> {
                self.eval(t, &mut ws, &mut s)?;
                let tau = soave_robot::rnea(&self.model, &mut ws.data, &s.q, &s.qd, &s.qdd)?;
                points += 1;
                for (i, x) in tau.iter().enumerate() {
                    peak[i] = peak[i].max(x.abs());
                    reached[i] = reached[i].max(x.abs());
                    if x.abs() > limits[i] {
                        over.push((k, t));
                    }
                }
                Ok(tau[j].abs())
            };
            let mut c = b - INV_PHI * (b - a);
            let mut d = a + INV_PHI * (b - a);
            let (mut fc, mut fd) = (torque(c)?, torque(d)?);
            for _ in 0..TORQUE_REFINE_ITERATIONS {
                if fc > fd {
                    b = d;
                    d = c;
                    fd = fc;
                    c = b - INV_PHI * (b - a);
                    fc = torque(c)?;
                } else {
                    a = c;
                    c = d;
                    fc = fd;
                    d = a + INV_PHI * (b - a);
                    fd = torque(d)?;
                }
            }
            refinements += 1;
        }
        Ok((refinements, points))
    }

    /// The dynamic scaling that brings every move whose torque (or its bound) is over an effort
    /// limit within the limits: for move `i`, the smallest `k >= 1` such that, with its clock
    /// `k` times slower, `|tau_dyn / k² + tau_viscous / k + g + tau_coulomb| <= (1 - margin) L`
    /// at every checked time, for every joint and every smaller speed too (`tau_dyn`: inertia,
    /// Coriolis and armature; gravity and Coulomb friction do not scale). Checked: the control
    /// period's grid over the move (its blends included) and every time the certificate flagged.
    /// Returns `(move, k, joint that sets k)` for the moves to slow.
    ///
    /// # Errors
    /// [`Error::Move`] naming the move, the joint and the torque where gravity (with Coulomb
    /// friction) alone is over the effort limit: no slowing holds it.
    pub(crate) fn torque_slowdowns(&self, margin: f64) -> Result<Vec<(usize, f64, usize)>> {
        let mut moves: Vec<usize> = self.torque_over.iter().map(|&(i, _)| i).collect();
        moves.sort_unstable();
        moves.dedup();
        let model = &*self.model;
        let dof = model.dof();
        let mut ws = Workspace::new(model);
        let mut s = JointState::zeros(dof);
        let zeros = vec![0.0; dof];
        let dynamic = soave_robot::Terms {
            gravity: false,
            friction: false,
            armature: true,
        };
        let gravity = soave_robot::Terms {
            gravity: true,
            friction: false,
            armature: false,
        };
        let mut out = Vec::new();
        for i in moves {
            let start = self.starts[i];
            let end = start + self.steps[i].segment().duration() * self.scales[i];
            let mut times = soave_traj::grid(start, end.max(start), self.period)?;
            times.extend(
                self.torque_over
                    .iter()
                    .filter(|&&(m, _)| m == i)
                    .map(|&(_, t)| t),
            );
            let (mut k_most, mut joint) = (1.0f64, 0);
            for t in times {
                let t = t.clamp(0.0, self.duration);
                self.eval(t, &mut ws, &mut s)?;
                let d = soave_robot::rnea_with(model, &mut ws.data, &s.q, &s.qd, &s.qdd, dynamic)?
                    .to_vec();
                let g = soave_robot::rnea_with(model, &mut ws.data, &s.q, &zeros, &zeros, gravity)?;
                for (j, jt) in model.joints().iter().enumerate() {
                    let lim = jt.limits.effort;
                    if !lim.is_finite() {
                        continue;
                    }
                    let fc = jt.friction.coulomb(s.qd[j]);
                    let c = g[j] + fc;
                    if c.abs() > lim {
                        let unit = match jt.kind {
                            JointKind::Revolute => "N·m",
                            JointKind::Prismatic => "N",
                        };
                        let fraction = if end > start {
                            ((t - start) / (end - start)).clamp(0.0, 1.0)
                        } else {
                            1.0
                        };
                        return Err(Error::at_move(
                            i,
                            format!(
                                "joint {j} needs {c:.6} {unit} against gravity and Coulomb \
                                 friction (gravity {:.6}, friction {fc:.6}) at t = {t:.6} s, \
                                 over its effort limit {lim} {unit}: no slowing holds it",
                                g[j]
                            ),
                            Some(fraction),
                        ));
                    }
                    // the margin, unless gravity alone is already inside it
                    let l = if c.abs() < lim * (1.0 - margin) {
                        lim * (1.0 - margin)
                    } else {
                        lim
                    };
                    let x = largest_speed(d[j], jt.friction.viscous * s.qd[j], c, l);
                    if 1.0 / x > k_most {
                        k_most = 1.0 / x;
                        joint = j;
                    }
                }
            }
            if k_most > 1.0 {
                out.push((i, k_most, joint));
            }
        }
        Ok(out)
    }

    /// The arm.
    #[must_use]
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Number of joints.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.model.dof()
    }

    /// Total duration [s].
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The control period [s] the certificate used.
    #[must_use]
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Number of moves.
    #[must_use]
    pub fn len(&self) -> usize {
        self.steps.len()
    }

    /// Always false: a motion has at least one move.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }

    /// The limit certificate.
    #[must_use]
    pub fn certificate(&self) -> &Certificate {
        &self.certificate
    }

    /// The moves that were slowed, and by how much.
    #[must_use]
    pub fn slowed(&self) -> &[Slowdown] {
        &self.slowed
    }

    /// The moves (indices) that end with a blend (`Fly`, `FlyDistance`, `FlyCartesian`) into a
    /// next move but stop at their target instead: no overlap kept the joint limits without
    /// costing more time than it saved, or none kept the tool within the corner distance. The
    /// program is then as fast as with a stop there, never slower; this says where it
    /// happened. (The corners inside a `FlyCartesian` chain are rounded, never listed.)
    #[must_use]
    pub fn unmade_blends(&self) -> &[usize] {
        &self.unmade_blends
    }

    /// Each move's start and end on the program's clock.
    #[must_use]
    pub fn moves(&self) -> Vec<MoveTiming> {
        self.steps
            .iter()
            .enumerate()
            .map(|(i, s)| MoveTiming {
                index: i,
                kind: s.segment().kind(),
                start: self.starts[i],
                end: self.starts[i] + s.segment().duration() * self.scales[i],
            })
            .collect()
    }

    /// Each move's final joint vector: its target (a move that blends out passes near it
    /// instead of through it).
    #[must_use]
    pub fn targets(&self) -> Vec<&[f64]> {
        self.steps.iter().map(|s| s.qf.as_slice()).collect()
    }

    /// Each blend's start and end on the program's clock: the joint-space overlaps, and the
    /// rounded corners of FLY_CART chains (from the arc's start to its end).
    #[must_use]
    pub fn blends(&self) -> Vec<BlendTiming> {
        let mut out: Vec<BlendTiming> = self
            .overlaps
            .iter()
            .enumerate()
            .filter(|(_, &o)| o > 0.0)
            .map(|(i, &o)| {
                let end = self.starts[i] + self.steps[i].segment().duration() * self.scales[i];
                BlendTiming {
                    from: i,
                    start: end - o,
                    end,
                }
            })
            .collect();
        for (i, st) in self.steps.iter().enumerate() {
            if let Some((a, b)) = st.zone {
                if b > a {
                    out.push(BlendTiming {
                        from: i,
                        start: self.starts[i] + a * self.scales[i],
                        end: self.starts[i] + b * self.scales[i],
                    });
                }
            }
        }
        out.sort_by(|x, y| x.start.total_cmp(&y.start));
        out
    }

    /// Writes the joint state at `t` (clamped to `[0, duration]`) into `out`. Allocates nothing.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for a non-finite `t` or an `out` of the wrong size;
    /// [`Error::Move`] where a segment fails to evaluate.
    pub fn eval(&self, t: f64, ws: &mut Workspace, out: &mut JointState) -> Result<()> {
        if t.is_nan() {
            return Err(Error::invalid("t", t, "must be a number [s]"));
        }
        crate::segment::check_state(out, self.model.dof())?;
        let t = t.clamp(0.0, self.duration);
        let k = self.piece_at(t);
        match self.pieces[k] {
            Piece::Solo(i) => self.steps[i]
                .eval(self.scales[i], t - self.starts[i], ws, out)
                .map_err(|e| e.in_move(i)),
            Piece::Blend(i) => {
                let (a, b) = (&self.steps[i], &self.steps[i + 1]);
                let off = self.starts[i + 1] - self.starts[i];
                blend_state(
                    a,
                    b,
                    self.scales[i],
                    self.scales[i + 1],
                    off,
                    t - self.starts[i],
                    ws,
                    out,
                )
                .map_err(|e| e.in_move(i))
            }
        }
    }

    /// The pose (world frame) and twist (linear [m/s], angular [rad/s], world axes) at `t` of
    /// the TCP of the tool in force for the move that runs at `t` (in a blend: of the move
    /// blending out, whose tool `FlyDistance` bounds); `state` receives the joint state.
    /// Allocates nothing.
    ///
    /// # Errors
    /// As [`Motion::eval`].
    pub fn tcp(
        &self,
        t: f64,
        ws: &mut Workspace,
        state: &mut JointState,
    ) -> Result<(Transform, [f64; 6])> {
        self.eval(t, ws, state)?;
        // The tool and base of the move that runs at t (of the move blending out, in a blend).
        let k = self.piece_at(t.clamp(0.0, self.duration));
        let (Piece::Solo(i) | Piece::Blend(i)) = self.pieces[k];
        let kin = &self.steps[i].kin;
        let pose = soave_robot::forward_kinematics(kin, &mut ws.data, &state.q)?;
        Ok((pose, twist(kin, &ws.data, &state.qd)))
    }

    /// The index of the piece that runs at `t` (in `[0, duration]`).
    fn piece_at(&self, t: f64) -> usize {
        self.piece_starts.partition_point(|&s| s <= t).max(1) - 1
    }

    /// Samples every `period` [s] from 0, the last sample exactly at the end.
    ///
    /// # Errors
    /// [`Error::Traj`] for a period that is not finite and > 0 or gives too many samples; as
    /// [`Motion::eval`].
    pub fn sample(&self, period: f64) -> Result<MotionSamples> {
        let time = soave_traj::grid(0.0, self.duration, period)?;
        let n = self.model.dof();
        let k = time.len();
        let mut s = MotionSamples {
            dof: n,
            q: Vec::with_capacity(k * n),
            qd: Vec::with_capacity(k * n),
            qdd: Vec::with_capacity(k * n),
            jerk: Vec::with_capacity(k * n),
            tcp_position: Vec::with_capacity(k * 3),
            tcp_twist: Vec::with_capacity(k * 6),
            time: Vec::new(),
        };
        let mut ws = Workspace::new(&self.model);
        let mut st = JointState::zeros(n);
        for &t in &time {
            let (pose, tw) = self.tcp(t, &mut ws, &mut st)?;
            s.q.extend_from_slice(&st.q);
            s.qd.extend_from_slice(&st.qd);
            s.qdd.extend_from_slice(&st.qdd);
            if st.has_jerk {
                s.jerk.extend_from_slice(&st.jerk);
            } else {
                s.jerk.extend(std::iter::repeat_n(0.0, n));
            }
            s.tcp_position
                .extend_from_slice(pose.translation.vector.as_slice());
            s.tcp_twist.extend_from_slice(&tw);
        }
        s.time = time;
        Ok(s)
    }
}

/// The largest `x` in `(0, 1]` with `|a s² + b s + c| <= l` for every `s` in `[0, x]`, given
/// `|c| <= l` (the torque at speed `x` of the programmed one: `a` the inertial and Coriolis
/// part, `b` the viscous part, `c` gravity and Coulomb friction).
fn largest_speed(a: f64, b: f64, c: f64, l: f64) -> f64 {
    let mut x: f64 = 1.0;
    // first crossing of a s² + b s + (c - r) = 0 for r = l and r = -l
    for r in [l, -l] {
        let c0 = c - r;
        if a == 0.0 {
            if b != 0.0 {
                let s = -c0 / b;
                if s > 0.0 {
                    x = x.min(s);
                }
            }
            continue;
        }
        let disc = b * b - 4.0 * a * c0;
        if disc < 0.0 {
            continue;
        }
        let sq = disc.sqrt();
        // the two roots without cancellation
        let q = -0.5 * (b + b.signum() * sq);
        let roots = [q / a, if q != 0.0 { c0 / q } else { f64::INFINITY }];
        for s in roots {
            if s > 0.0 {
                x = x.min(s);
            }
        }
    }
    x.max(1e-6)
}

/// The tool twist from the poses already in `data` (after forward kinematics) and `qd`: the
/// geometric Jacobian applied without forming it.
fn twist(model: &Model, data: &soave_robot::Data, qd: &[f64]) -> [f64; 6] {
    let pt = data.tool_pose.translation.vector;
    let mut v = soave_robot::nalgebra::Vector3::zeros();
    let mut w = soave_robot::nalgebra::Vector3::zeros();
    for (i, j) in model.joints().iter().enumerate() {
        let b = &data.body_poses[i];
        let z = b.rotation * j.axis;
        match j.kind {
            JointKind::Revolute => {
                v += z.cross(&(pt - b.translation.vector)) * qd[i];
                w += z * qd[i];
            }
            JointKind::Prismatic => v += z * qd[i],
        }
    }
    [v.x, v.y, v.z, w.x, w.y, w.z]
}
