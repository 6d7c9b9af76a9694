//! What a run leaves behind, computed from a [`RunResult`]: the sampled trajectory, the
//! timeline and the summary, as values (for the Python API) and as the three files of a run's
//! output folder (for `soave run`):
//!
//! - `trajectory.csv`: `time`, `q1`…`qn` [rad or m], `qd1`…, `qdd1`…, `tcp_x`, `tcp_y`, `tcp_z`
//!   [m] and `tcp_qw`, `tcp_qx`, `tcp_qy`, `tcp_qz` (the tool's orientation in the world as a
//!   unit quaternion), one row per sample;
//! - `timeline.json`: the events, one object per line, in time order;
//! - `summary.json`: the cycle time, the moves, the robot, the peak use of every joint limit and
//!   whether the run completed ([`Summary`]).
//!
//! The trajectory is sampled every `period` seconds from 0, the last sample exactly at the end
//! of the run (or of the motion, whichever is later: the arm stands still after its last move).
//! The quaternion's sign is chosen for continuity: the first sample has `qw ≥ 0`, every later
//! one lies on the same hemisphere as the one before it, so that a plotted component never
//! jumps between `q` and `-q`.

use crate::diag::Diagnostic;
use crate::run::{Event, RunResult};
use serde::Serialize;
use soave_motion::{JointState, Motion, Workspace};
use soave_robot::nalgebra::UnitQuaternion;
use soave_robot::Model;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// Relative tolerance of "every limit held": a peak may exceed its limit by this share (the
/// rounding of the planner's own arithmetic), no more.
pub const LIMIT_TOLERANCE: f64 = 1e-9;

/// Why the output could not be made.
#[derive(Debug)]
pub enum OutputError {
    /// A parameter outside its domain (the sampling period), named with its value.
    Invalid(String),
    /// The motion failed to evaluate at a sample time.
    Motion(soave_motion::Error),
    /// A file could not be written.
    Io {
        /// The file.
        path: PathBuf,
        /// What failed.
        error: std::io::Error,
    },
}

impl std::fmt::Display for OutputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OutputError::Invalid(m) => f.write_str(m),
            OutputError::Motion(e) => write!(f, "sampling the trajectory: {e}"),
            OutputError::Io { path, error } => write!(f, "writing {}: {error}", path.display()),
        }
    }
}

impl std::error::Error for OutputError {}

/// The trajectory on a time grid, row-major (sample after sample).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    /// Number of joints.
    pub dof: usize,
    /// Sample times [s], from 0, the last exactly at the end.
    pub time: Vec<f64>,
    /// q [rad or m], `n × dof`.
    pub q: Vec<f64>,
    /// qd [rad/s or m/s], `n × dof`.
    pub qd: Vec<f64>,
    /// qdd [rad/s² or m/s²], `n × dof`.
    pub qdd: Vec<f64>,
    /// The tool centre point in the world [m], `n × 3`.
    pub tcp_position: Vec<f64>,
    /// The tool's orientation in the world, `n × 4` as `w, x, y, z` (sign: see the module).
    pub tcp_quaternion: Vec<f64>,
}

/// The sampling period, checked: finite and > 0, and not so small that the grid over
/// `duration` would exceed [`soave_traj::MAX_SAMPLES`]. The error names `period`.
///
/// # Errors
/// [`OutputError::Invalid`] naming `period`, its value and what is allowed.
pub fn check_period(period: f64, duration: f64) -> Result<usize, OutputError> {
    if !(period.is_finite() && period > 0.0) {
        return Err(OutputError::Invalid(format!(
            "invalid period = {period}: must be finite and > 0 [s]"
        )));
    }
    soave_traj::grid_len(duration, period)
        .map_err(|e| OutputError::Invalid(format!("invalid period = {period}: {e}")))
}

impl Trajectory {
    /// Samples `motion` every `period` [s] over `[0, duration]` (`duration` below the motion's
    /// own is raised to it; past it the arm rests at its last target).
    ///
    /// # Errors
    /// [`OutputError::Invalid`] for a bad period ([`check_period`]); [`OutputError::Motion`]
    /// when the motion fails to evaluate.
    pub fn sample(motion: &Motion, duration: f64, period: f64) -> Result<Self, OutputError> {
        let duration = duration.max(motion.duration());
        check_period(period, duration)?;
        let time = soave_traj::grid(0.0, duration, period)
            .map_err(|e| OutputError::Invalid(format!("invalid period = {period}: {e}")))?;
        let n = motion.dof();
        let k = time.len();
        let mut out = Trajectory {
            dof: n,
            q: Vec::with_capacity(k * n),
            qd: Vec::with_capacity(k * n),
            qdd: Vec::with_capacity(k * n),
            tcp_position: Vec::with_capacity(k * 3),
            tcp_quaternion: Vec::with_capacity(k * 4),
            time: Vec::new(),
        };
        let mut ws = Workspace::new(motion.model());
        let mut st = JointState::zeros(n);
        let mut prev: Option<[f64; 4]> = None;
        for &t in &time {
            let (pose, _) = motion
                .tcp(t, &mut ws, &mut st)
                .map_err(OutputError::Motion)?;
            out.q.extend_from_slice(&st.q);
            out.qd.extend_from_slice(&st.qd);
            out.qdd.extend_from_slice(&st.qdd);
            out.tcp_position
                .extend_from_slice(pose.translation.vector.as_slice());
            let u = UnitQuaternion::from_rotation_matrix(&pose.rotation);
            let mut w = [u.w, u.i, u.j, u.k];
            let flip = match prev {
                None => w[0] < 0.0,
                Some(p) => p.iter().zip(&w).map(|(a, b)| a * b).sum::<f64>() < 0.0,
            };
            if flip {
                w = w.map(|x| -x);
            }
            prev = Some(w);
            out.tcp_quaternion.extend_from_slice(&w);
        }
        out.time = time;
        Ok(out)
    }

    /// A trajectory without samples (a run that moved nothing), for `dof` joints.
    #[must_use]
    pub fn empty(dof: usize) -> Self {
        Trajectory {
            dof,
            ..Trajectory::default()
        }
    }

    /// Number of samples.
    #[must_use]
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether there are no samples.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// The CSV header: `time`, `q1`…, `qd1`…, `qdd1`…, `tcp_x`, `tcp_y`, `tcp_z`, `tcp_qw`,
    /// `tcp_qx`, `tcp_qy`, `tcp_qz`.
    #[must_use]
    pub fn columns(&self) -> Vec<String> {
        let mut h = vec!["time".to_string()];
        for q in ["q", "qd", "qdd"] {
            h.extend((1..=self.dof).map(|j| format!("{q}{j}")));
        }
        h.extend(
            [
                "tcp_x", "tcp_y", "tcp_z", "tcp_qw", "tcp_qx", "tcp_qy", "tcp_qz",
            ]
            .map(String::from),
        );
        h
    }

    /// Writes the CSV (header, then one row per sample; numbers in their shortest text that
    /// reads back to the same value).
    ///
    /// # Errors
    /// What writing to `w` gives.
    pub fn write_csv<W: std::io::Write>(&self, w: W) -> std::io::Result<()> {
        let io = |e: csv::Error| match e.into_kind() {
            csv::ErrorKind::Io(e) => e,
            other => std::io::Error::other(format!("{other:?}")),
        };
        let mut out = csv::WriterBuilder::new()
            .buffer_capacity(1 << 16)
            .from_writer(w);
        out.write_record(self.columns()).map_err(io)?;
        let n = self.dof;
        // zmij: the shortest text that reads back to the same number (as serde_json writes
        // them), 4x faster than `{}` here: 1.1 million numbers in 60 ms instead of 220 ms.
        let mut fmt = zmij::Buffer::new();
        let mut field = |out: &mut csv::Writer<W>, x: f64| out.write_field(fmt.format(x));
        for k in 0..self.len() {
            field(&mut out, self.time[k]).map_err(io)?;
            for v in [&self.q, &self.qd, &self.qdd] {
                for &x in &v[k * n..(k + 1) * n] {
                    field(&mut out, x).map_err(io)?;
                }
            }
            for &x in &self.tcp_position[3 * k..3 * k + 3] {
                field(&mut out, x).map_err(io)?;
            }
            for &x in &self.tcp_quaternion[4 * k..4 * k + 4] {
                field(&mut out, x).map_err(io)?;
            }
            out.write_record(None::<&[u8]>).map_err(io)?;
        }
        out.flush()
    }
}

/// The use of one joint's limits over the run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointUse {
    /// The joint's name in the model.
    pub name: String,
    /// Lowest and highest position reached [rad or m] (the certificate's range, widened by the
    /// samples'); null when nothing moved.
    pub min_position: Option<f64>,
    /// See `min_position`.
    pub max_position: Option<f64>,
    /// How far the joint went from the middle of its range toward a limit: the larger of
    /// `(max_position - mid) / half` and `(mid - min_position) / half` (1 = at a limit; 0 for a
    /// joint without position limits).
    pub position_use: f64,
    /// Peak |qd| / velocity limit (0 without a limit).
    pub velocity_use: f64,
    /// Peak |qdd| / acceleration limit.
    pub acceleration_use: f64,
    /// Peak |torque| / effort limit.
    pub torque_use: f64,
    /// Peak |qd| [rad/s or m/s].
    pub peak_velocity: f64,
    /// Peak |qdd| [rad/s² or m/s²].
    pub peak_acceleration: f64,
    /// Peak |torque| [N·m or N].
    pub peak_torque: f64,
}

/// The runtime error of a stopped run, as `summary.json` gives it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunError {
    /// The R-code (`"R4"`).
    pub code: String,
    /// 1-based line of the statement.
    pub line: u32,
    /// 1-based column.
    pub col: u32,
    /// The message.
    pub message: String,
    /// The headline `file:line:col: runtime error CODE: message`.
    pub text: String,
}

/// `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The program file as shown in messages.
    pub program: String,
    /// The robot's name.
    pub robot: String,
    /// The URDF file the robot was read from, when it was (for `soave view`); absent for a
    /// built-in arm. [`Report::new`] leaves it empty; the caller that loaded the file sets it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub urdf: Option<String>,
    /// Whether the run completed (false: it stopped on `error`).
    pub complete: bool,
    /// The runtime error that stopped it, or null.
    pub error: Option<RunError>,
    /// The mean duration of the completed cycles [s] (the whole run for a program without
    /// `BEGIN CYCLE`); null when no cycle completed.
    pub cycle_time: Option<f64>,
    /// The number of cycles started.
    pub cycles: usize,
    /// When each cycle started [s].
    pub cycle_starts: Vec<f64>,
    /// The duration of each completed cycle [s] (the last one ends with the run).
    pub cycle_times: Vec<f64>,
    /// The number of moves queued.
    pub moves: usize,
    /// When the program ended or stopped [s].
    pub end_time: f64,
    /// The duration of the planned motion [s] (0 when nothing moved).
    pub motion_duration: f64,
    /// The sampling period of `trajectory.csv` [s].
    pub period: f64,
    /// The number of rows of `trajectory.csv`.
    pub samples: usize,
    /// Per joint, the peak use of its limits.
    pub joints: Vec<JointUse>,
    /// Whether every joint stayed within its position, velocity, acceleration and torque
    /// limits (to [`LIMIT_TOLERANCE`]).
    pub limits_held: bool,
    /// With `soave run --time-optimal` or a move with `$SPD_OPT = SPD_TOPP`: the moves timed
    /// by TOPP (joint, linear, circular), their durations under both timings and the moves TOPP
    /// could not time, which ran with the uniform timing ([`crate::sim::TimeOptimalUse`]);
    /// absent otherwise. [`Report::new`]
    /// leaves it empty; the caller that set the arm's option sets it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_optimal: Option<crate::sim::TimeOptimalUse>,
}

/// The headline of a runtime error: `file:line:col: runtime error CODE: message`.
#[must_use]
pub fn runtime_headline(file: &str, d: &Diagnostic) -> String {
    format!(
        "{file}:{}:{}: runtime error {}: {}",
        d.span.line, d.span.col, d.code, d.message
    )
}

/// A runtime error rendered as `soave check` renders a diagnostic: the headline, the source line,
/// a caret under the statement and the hint.
#[must_use]
pub fn render_runtime(file: &str, source: &str, d: &Diagnostic) -> String {
    let full = crate::diag::render(file, source, std::slice::from_ref(d));
    let rest = full.split_once('\n').map_or("", |(_, r)| r);
    format!("{}\n{rest}", runtime_headline(file, d))
}

fn joint_uses(model: &Model, motion: Option<&Motion>, traj: &Trajectory) -> Vec<JointUse> {
    let n = model.dof();
    model
        .joints()
        .iter()
        .enumerate()
        .map(|(j, joint)| {
            let mut u = JointUse {
                name: joint.name.clone(),
                min_position: None,
                max_position: None,
                position_use: 0.0,
                velocity_use: 0.0,
                acceleration_use: 0.0,
                torque_use: 0.0,
                peak_velocity: 0.0,
                peak_acceleration: 0.0,
                peak_torque: 0.0,
            };
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            if let Some(m) = motion {
                let c = m.certificate();
                lo = c.min_position[j];
                hi = c.max_position[j];
                u.velocity_use = c.velocity_use[j];
                u.acceleration_use = c.acceleration_use[j];
                u.torque_use = c.torque_use[j];
                u.peak_velocity = c.peak_velocity[j];
                u.peak_acceleration = c.peak_acceleration[j];
                u.peak_torque = c.peak_torque[j];
            }
            if traj.dof == n {
                for k in 0..traj.len() {
                    let q = traj.q[k * n + j];
                    lo = lo.min(q);
                    hi = hi.max(q);
                }
            }
            if lo <= hi {
                u.min_position = Some(lo);
                u.max_position = Some(hi);
                let (a, b) = (joint.limits.lower, joint.limits.upper);
                if a.is_finite() && b.is_finite() && b > a {
                    let mid = 0.5 * (a + b);
                    let half = 0.5 * (b - a);
                    u.position_use = ((hi - mid) / half).max((mid - lo) / half).max(0.0);
                }
            }
            u
        })
        .collect()
}

/// Everything a run leaves behind, computed once: the sampled trajectory and the summary (the
/// timeline is the result's own).
#[derive(Debug, Clone)]
pub struct Report {
    /// The trajectory on the sampling grid.
    pub trajectory: Trajectory,
    /// The summary.
    pub summary: Summary,
}

impl Report {
    /// Samples and summarises `result`. `model` is the arm the program ran on (its joint names
    /// and limits; the result's motion carries the same one when something moved); `program`
    /// is the file name shown in the error's headline.
    ///
    /// # Errors
    /// As [`Trajectory::sample`]; the period is checked even when nothing moved.
    pub fn new(
        result: &RunResult,
        model: &Model,
        program: &str,
        period: f64,
    ) -> Result<Self, OutputError> {
        let trajectory = match &result.motion {
            Some(m) => Trajectory::sample(m, result.end_time, period)?,
            None => {
                check_period(period, result.end_time.max(0.0))?;
                Trajectory::empty(model.dof())
            }
        };
        let model = result.motion.as_ref().map_or(model, |m| m.model());
        let joints = joint_uses(model, result.motion.as_ref(), &trajectory);
        let within = |x: f64| x <= 1.0 + LIMIT_TOLERANCE;
        let limits_held = joints.iter().all(|u| {
            within(u.position_use)
                && within(u.velocity_use)
                && within(u.acceleration_use)
                && within(u.torque_use)
        });
        let starts = &result.cycle_starts;
        let mut cycle_times: Vec<f64> = starts.windows(2).map(|w| w[1] - w[0]).collect();
        if let (Some(&last), true) = (starts.last(), result.completed()) {
            cycle_times.push(result.end_time - last);
        }
        let cycle_time = (!cycle_times.is_empty())
            .then(|| cycle_times.iter().sum::<f64>() / cycle_times.len() as f64);
        let error = result.error.as_ref().map(|d| RunError {
            code: d.code.to_string(),
            line: d.span.line,
            col: d.span.col,
            message: d.message.clone(),
            text: runtime_headline(program, d),
        });
        let summary = Summary {
            program: program.to_string(),
            robot: result.robot.clone(),
            urdf: None,
            complete: result.completed(),
            error,
            cycle_time,
            cycles: starts.len(),
            cycle_starts: starts.clone(),
            cycle_times,
            moves: result.moves,
            end_time: result.end_time,
            motion_duration: result.motion.as_ref().map_or(0.0, Motion::duration),
            period,
            samples: trajectory.len(),
            joints,
            limits_held,
            time_optimal: None,
        };
        Ok(Report {
            trajectory,
            summary,
        })
    }
}

/// `timeline.json`: a JSON array, one event object per line.
#[must_use]
pub fn timeline_json(events: &[Event]) -> String {
    let mut s = String::with_capacity(80 * events.len() + 4);
    s.push('[');
    for (i, e) in events.iter().enumerate() {
        s.push_str(if i == 0 { "\n  " } else { ",\n  " });
        // An event holds strings and finite numbers only: serialising cannot fail.
        s.push_str(&serde_json::to_string(e).unwrap_or_default());
    }
    s.push_str(if events.is_empty() { "]\n" } else { "\n]\n" });
    s
}

/// The three files of a run's output folder.
#[derive(Debug, Clone)]
pub struct Written {
    /// `DIR/trajectory.csv`.
    pub trajectory: PathBuf,
    /// `DIR/timeline.json`.
    pub timeline: PathBuf,
    /// `DIR/summary.json`.
    pub summary: PathBuf,
}

/// Writes `trajectory.csv`, `timeline.json` and `summary.json` into `dir` (created).
///
/// # Errors
/// [`OutputError::Io`] naming the file that could not be written.
pub fn write_dir(dir: &Path, result: &RunResult, report: &Report) -> Result<Written, OutputError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |error| OutputError::Io { path, error }
    };
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let written = Written {
        trajectory: dir.join("trajectory.csv"),
        timeline: dir.join("timeline.json"),
        summary: dir.join("summary.json"),
    };
    let f = std::fs::File::create(&written.trajectory).map_err(io(&written.trajectory))?;
    report
        .trajectory
        .write_csv(f)
        .map_err(io(&written.trajectory))?;
    std::fs::write(&written.timeline, timeline_json(&result.timeline))
        .map_err(io(&written.timeline))?;
    let mut f = std::fs::File::create(&written.summary).map_err(io(&written.summary))?;
    serde_json::to_writer_pretty(&mut f, &report.summary)
        .map_err(std::io::Error::from)
        .and_then(|()| f.write_all(b"\n"))
        .map_err(io(&written.summary))?;
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diag::{Severity, Span};
    use crate::run::{EventKind, IoValue};
    use soave_motion::{End, MoveOptions, Program};

    /// A real three-move program on the UR5e: a stop, then a blended pair.
    fn motion() -> (Model, Motion) {
        let model = soave_robot::builtin("ur5e").unwrap();
        let mut p = Program::new(&model, &[0.0, -1.2, 1.0, 0.0, 0.5, 0.0]).unwrap();
        let fine = MoveOptions::default();
        let fly = MoveOptions {
            end: End::Fly { percent: 50.0 },
            speed: 60.0,
            ..MoveOptions::default()
        };
        p.joint_to(&[0.8, -1.0, 1.2, 0.3, 0.9, -0.4], &fine)
            .unwrap();
        p.joint_to(&[0.2, -1.6, 0.7, -0.2, 0.4, 0.6], &fly).unwrap();
        p.joint_to(&[-0.5, -1.1, 1.4, 0.1, 0.6, 0.2], &fine)
            .unwrap();
        let m = p.plan().unwrap();
        (model, m)
    }

    fn result(m: &Motion, error: Option<Diagnostic>, end_time: f64) -> RunResult {
        let moves = m.moves();
        RunResult {
            robot: "ur5e".into(),
            motion: Some(m.clone()),
            timeline: moves
                .iter()
                .map(|t| Event {
                    time: t.start,
                    line: 5 + t.index as u32,
                    kind: EventKind::Move {
                        motion: crate::arm::MoveKind::Joint,
                        start: t.start,
                        end: t.end,
                        target: Some(format!("p{}", t.index)),
                    },
                })
                .chain(std::iter::once(Event {
                    time: moves[0].end,
                    line: 6,
                    kind: EventKind::Output {
                        port: "$DOUT[3]".into(),
                        value: IoValue::Bool(true),
                    },
                }))
                .collect(),
            output: String::new(),
            moves: moves.len(),
            cycle_starts: vec![0.0, moves[1].start],
            end_time,
            error,
        }
    }

    #[test]
    fn trajectory_rows_are_the_motion_at_the_grid_times() {
        let (model, m) = motion();
        let r = result(&m, None, m.duration());
        let rep = Report::new(&r, &model, "t.pdl", 0.002).unwrap();
        let t = &rep.trajectory;
        let n = 6;
        assert_eq!(t.len(), soave_traj::grid_len(m.duration(), 0.002).unwrap());
        assert!(t.len() > 100, "{}", t.len());
        let mut buf = Vec::new();
        t.write_csv(&mut buf).unwrap();
        let text = String::from_utf8(buf).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(header.len(), 1 + 3 * n + 7);
        assert_eq!(&header[..3], ["time", "q1", "q2"]);
        assert_eq!(header[6], "q6");
        assert_eq!(header[7], "qd1");
        assert_eq!(header[13], "qdd1");
        assert_eq!(
            &header[19..],
            ["tcp_x", "tcp_y", "tcp_z", "tcp_qw", "tcp_qx", "tcp_qy", "tcp_qz"]
        );
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), t.len());
        assert_eq!(rows.last().unwrap()[0], m.duration());
        let mut ws = Workspace::new(m.model());
        let mut st = JointState::zeros(n);
        let mut prev_q: Option<UnitQuaternion<f64>> = None;
        for (k, row) in rows.iter().enumerate() {
            assert_eq!(row[0], (k as f64 * 0.002).min(m.duration()));
            let (pose, _) = m.tcp(row[0], &mut ws, &mut st).unwrap();
            // Shortest round-trip text: the values read back exactly.
            assert_eq!(&row[1..7], st.q.as_slice(), "row {k}");
            assert_eq!(&row[7..13], st.qd.as_slice(), "row {k}");
            assert_eq!(&row[13..19], st.qdd.as_slice(), "row {k}");
            assert_eq!(&row[19..22], pose.translation.vector.as_slice(), "row {k}");
            let q = UnitQuaternion::from_quaternion(soave_robot::nalgebra::Quaternion::new(
                row[22], row[23], row[24], row[25],
            ));
            let want = UnitQuaternion::from_rotation_matrix(&pose.rotation);
            assert!(q.angle_to(&want) < 1e-12, "row {k}");
            if let Some(p) = prev_q {
                assert!(p.coords.dot(&q.coords) > 0.0, "row {k}: sign jump");
            } else {
                assert!(row[22] >= 0.0);
            }
            prev_q = Some(q);
        }
        // The robot moved: the joints are not constant.
        assert!(rows[0][1] != rows[rows.len() - 1][1]);
    }

    #[test]
    fn sampling_runs_to_the_end_of_the_run_past_the_motion() {
        let (model, m) = motion();
        let r = result(&m, None, m.duration() + 1.0);
        let rep = Report::new(&r, &model, "t.pdl", 0.01).unwrap();
        let t = &rep.trajectory;
        assert_eq!(*t.time.last().unwrap(), m.duration() + 1.0);
        let n = t.len();
        // At rest at the last target after the motion ended.
        assert_eq!(&t.q[(n - 1) * 6..], &[-0.5, -1.1, 1.4, 0.1, 0.6, 0.2]);
        assert!(t.qd[(n - 1) * 6..].iter().all(|&v| v == 0.0));
        assert_eq!(rep.summary.samples, n);
    }

    #[test]
    fn bad_periods_name_the_period() {
        let (model, m) = motion();
        let r = result(&m, None, m.duration());
        for p in [0.0, -0.002, f64::NAN, f64::INFINITY, 1e-12] {
            let e = Report::new(&r, &model, "t.pdl", p).unwrap_err().to_string();
            assert!(e.starts_with(&format!("invalid period = {p}")), "{e}");
        }
        let still = RunResult { motion: None, ..r };
        assert!(Report::new(&still, &model, "t.pdl", -1.0).is_err());
    }

    #[test]
    fn summary_has_the_certificate_and_the_cycles() {
        let (model, m) = motion();
        let r = result(&m, None, m.duration());
        let rep = Report::new(&r, &model, "cell.pdl", 0.002).unwrap();
        let s = &rep.summary;
        let c = m.certificate();
        assert!(s.complete && s.error.is_none());
        assert_eq!(s.moves, 3);
        assert_eq!(s.cycles, 2);
        let starts = [0.0, m.moves()[1].start];
        assert_eq!(s.cycle_times, [starts[1], m.duration() - starts[1]]);
        assert_eq!(s.cycle_time, Some(m.duration() / 2.0));
        assert_eq!(s.joints.len(), 6);
        for (j, u) in s.joints.iter().enumerate() {
            assert_eq!(u.name, model.joints()[j].name);
            assert_eq!(u.velocity_use, c.velocity_use[j]);
            assert_eq!(u.torque_use, c.torque_use[j]);
            assert_eq!(u.peak_acceleration, c.peak_acceleration[j]);
            let (lo, hi) = (u.min_position.unwrap(), u.max_position.unwrap());
            assert!(lo <= c.min_position[j] && hi >= c.max_position[j]);
            let l = model.joints()[j].limits;
            let (mid, half) = (0.5 * (l.lower + l.upper), 0.5 * (l.upper - l.lower));
            let want = ((hi - mid) / half).max((mid - lo) / half);
            assert!((u.position_use - want).abs() < 1e-15, "joint {j}");
            assert!(u.position_use > 0.0 && u.position_use < 1.0, "joint {j}");
        }
        // Joint 1 went from 0 to 0.8 and back to -0.5 within ±2π.
        assert!((s.joints[0].position_use - 0.8 / (2.0 * std::f64::consts::PI)).abs() < 1e-9);
        // The leading joint of a full-speed move uses its acceleration limit to the full.
        assert!(s
            .joints
            .iter()
            .any(|u| u.velocity_use > 0.99 || u.acceleration_use > 0.99));
        assert!(s.limits_held);
        let v: serde_json::Value = serde_json::to_value(s).unwrap();
        for key in [
            "program",
            "robot",
            "complete",
            "error",
            "cycle_time",
            "cycles",
            "moves",
            "joints",
            "limits_held",
            "period",
            "samples",
        ] {
            assert!(v.get(key).is_some(), "summary.json lacks {key}");
        }
        assert_eq!(v["robot"], "ur5e");
        assert_eq!(v["error"], serde_json::Value::Null);
        assert_eq!(
            v["joints"][0]["velocity_use"].as_f64(),
            Some(c.velocity_use[0])
        );
    }

    #[test]
    fn a_limit_past_its_range_is_reported() {
        let (mut model, m) = motion();
        // Narrow joint 1's range below what the motion reaches (0.8 rad).
        model.joints_mut()[0].limits.upper = 0.5;
        model.joints_mut()[0].limits.lower = -0.6;
        let r = RunResult {
            motion: None,
            ..result(&m, None, m.duration())
        };
        // Without motion nothing is used, so the limits held.
        let rep = Report::new(&r, &model, "t.pdl", 0.002).unwrap();
        assert!(rep.summary.limits_held && rep.trajectory.is_empty());
        assert!(rep.summary.joints.iter().all(|u| u.position_use == 0.0));
        // With the motion on the narrowed model: joint 1 at 0.8 > 0.5.
        let t = Trajectory::sample(&m, m.duration(), 0.002).unwrap();
        let uses = joint_uses(&model, Some(&m), &t);
        assert!((uses[0].position_use - (0.8 + 0.05) / 0.55).abs() < 1e-9);
    }

    #[test]
    fn a_stopped_run_is_incomplete_with_its_error() {
        let (model, m) = motion();
        let d = Diagnostic {
            severity: Severity::Error,
            code: "R4",
            span: Span {
                line: 7,
                col: 3,
                start: 14,
                end: 18,
            },
            message: "'scarto' is unreachable".into(),
            hint: None,
        };
        let r = result(&m, Some(d), m.moves()[1].end);
        let rep = Report::new(&r, &model, "cell.pdl", 0.002).unwrap();
        let s = &rep.summary;
        assert!(!s.complete);
        // The second cycle did not complete: only the first counts.
        assert_eq!(s.cycle_times, [m.moves()[1].start]);
        let e = s.error.as_ref().unwrap();
        assert_eq!(
            e.text,
            "cell.pdl:7:3: runtime error R4: 'scarto' is unreachable"
        );
        let v = serde_json::to_value(s).unwrap();
        assert_eq!(v["complete"], false);
        assert_eq!(v["error"]["code"], "R4");
        assert_eq!(v["error"]["line"], 7);
        let src = "a\nb\nc\nd\ne\nf\n  MOVE TO scarto\n";
        let shown = render_runtime("cell.pdl", src, r.error.as_ref().unwrap());
        assert_eq!(
            shown,
            "cell.pdl:7:3: runtime error R4: 'scarto' is unreachable\n  |\n7 |   MOVE TO scarto\n  |   ^~~~\n"
        );
    }

    #[test]
    fn the_folder_holds_the_three_files() {
        let (model, m) = motion();
        let r = result(&m, None, m.duration());
        let rep = Report::new(&r, &model, "cell.pdl", 0.004).unwrap();
        let dir = std::env::temp_dir().join(format!("soave-pdl-output-{}", std::process::id()));
        let w = write_dir(&dir.join("run"), &r, &rep).unwrap();
        let csv_text = std::fs::read_to_string(&w.trajectory).unwrap();
        assert_eq!(csv_text.lines().count(), rep.trajectory.len() + 1);
        let tl_text = std::fs::read_to_string(&w.timeline).unwrap();
        let tl: serde_json::Value = serde_json::from_str(&tl_text).unwrap();
        let events = tl.as_array().unwrap();
        assert_eq!(events.len(), 4);
        assert_eq!(events[0]["kind"], "move");
        assert_eq!(events[0]["target"], "p0");
        assert_eq!(events[1]["start"].as_f64(), Some(m.moves()[1].start));
        assert_eq!(events[3]["kind"], "output");
        assert_eq!(events[3]["port"], "$DOUT[3]");
        assert_eq!(events[3]["value"], true);
        // One event a line, each the event's own serialisation (compared as text: the JSON
        // numbers are the shortest round-trip form).
        let lines: Vec<&str> = tl_text.lines().collect();
        assert_eq!(lines.len(), r.timeline.len() + 2);
        for (line, e) in lines[1..].iter().zip(&r.timeline) {
            let want = serde_json::to_string(e).unwrap();
            assert_eq!(line.trim_start().trim_end_matches(','), want);
        }
        let s_text = std::fs::read_to_string(&w.summary).unwrap();
        assert_eq!(
            s_text,
            serde_json::to_string_pretty(&rep.summary).unwrap() + "\n"
        );
        let s: serde_json::Value = serde_json::from_str(&s_text).unwrap();
        assert_eq!(s["samples"].as_u64(), Some(rep.trajectory.len() as u64));
        assert_eq!(timeline_json(&[]), "[]\n");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
