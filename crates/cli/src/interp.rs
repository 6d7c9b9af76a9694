//! `soave interp`: motion through given points (lecture Part II) from a CSV file or the
//! command line, printed as a table, JSON, sampled CSV or a plot.

use crate::output::{joint_columns, parse_list, print_report, read_csv, OutputArgs, SampleArgs};
use crate::plot::{Figure, Panel, PanelKind, Series};
use crate::PlanningFailure;
use anyhow::{bail, Context, Result};
use serde::Serialize;
use soave_traj::interp::timing::{interpolate, Interpolation, Method, Timing};
use soave_traj::interp::{self, BlendSpec, Limits, Overlap, SplineEnds, CONDITION_WARNING};
use soave_traj::{MultiPlan, Peaks, Plan, Trajectory};
use std::fmt::Write as _;
use std::path::PathBuf;

const AFTER_HELP: &str = "\
Points: --points FILE.csv, one row per point and one column per joint; an optional header row
names the columns, and a column named t or time holds the times [s]. Or --t 0,2,4 --q 10,20,0
(repeat --q for more joints). Without times, --vmax and --amax derive them: per-segment minimum
trapezoid times, then one uniform scaling that brings the analytic peaks up to the limits.
Units are the joints' own (e.g. degrees) and seconds.

Examples:
  soave interp spline --t 0,2,4,8,10 --q 10,20,0,30,40 --plot spline.png
  soave interp spline --points pts.csv --bc natural --vmax 1 --amax 2 --csv samples.csv
  soave interp overlap --q 0,10,30,20 --vmax 10 --amax 20 --json";

/// Interpolation method.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum InterpMethod {
    /// One polynomial of degree n-1 through the n points (reports the Vandermonde condition).
    Polynomial,
    /// Piecewise cubics with the velocities of --v, or the lecture's heuristic ones.
    Hermite,
    /// Cubic spline (C²) with the end conditions of --bc.
    Spline,
    /// Linear segments with parabolic blends (--durations or --accelerations).
    Blends,
    /// Overlapped minimum-time trapezoids under --vmax/--amax (--overlap, or chosen).
    Overlap,
}

/// End conditions of a cubic spline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Bc {
    /// End velocities --start and --end (default 0).
    Clamped,
    /// Zero end accelerations.
    Natural,
    /// Same velocity and acceleration at both ends (first and last position must match).
    Periodic,
    /// End accelerations --start and --end.
    Acceleration,
}

/// Motion through given points in joint space (lecture Part II).
///
/// Points come from --points FILE.csv or from --t and --q. The CSV file has one row per point
/// and one column per joint; an optional header row names the columns, and a column named `t`
/// or `time` holds the times [s]. Without times, give --vmax and --amax and the times are
/// derived: per-segment minimum trapezoid times, then one uniform scaling that brings the
/// analytic peaks up to the limits. Units are the joints' own (for example degrees), seconds.
///
/// Example: soave interp spline --t 0,2,4,8,10 --q 10,20,0,30,40 --plot spline.png
#[derive(clap::Args, Debug)]
#[command(after_help = AFTER_HELP)]
pub struct InterpArgs {
    /// Interpolation method.
    #[arg(value_enum)]
    pub method: InterpMethod,
    /// CSV file of points: one row per point, one column per joint, optional header, an
    /// optional time column named t or time.
    #[arg(long, conflicts_with_all = ["t", "q"])]
    pub points: Option<PathBuf>,
    /// Times at the points [s], comma-separated, strictly increasing.
    #[arg(long, allow_hyphen_values = true)]
    pub t: Option<String>,
    /// Positions at the points, comma-separated; repeat for several joints.
    #[arg(long, allow_hyphen_values = true)]
    pub q: Vec<String>,
    /// Hermite: velocities at the points [unit/s], comma-separated; repeat per joint. Default:
    /// the heuristic velocities.
    #[arg(long, allow_hyphen_values = true)]
    pub v: Vec<String>,
    /// Spline end conditions.
    #[arg(long, value_enum, default_value = "clamped")]
    pub bc: Bc,
    /// Spline: start velocity (clamped) or acceleration (acceleration).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub start: f64,
    /// Spline: end velocity (clamped) or acceleration (acceleration).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub end: f64,
    /// Blends: blend durations [s], one value or one per point.
    #[arg(long)]
    pub durations: Option<String>,
    /// Blends: blend acceleration magnitudes [unit/s²], one value or one per point.
    #[arg(long)]
    pub accelerations: Option<String>,
    /// Overlap: overlaps [s], one value or one per intermediate point (default: from limits).
    #[arg(long)]
    pub overlap: Option<String>,
    /// Velocity limit [unit/s] (derives the times when none are given; checked by blends).
    #[arg(long)]
    pub vmax: Option<f64>,
    /// Acceleration limit [unit/s²].
    #[arg(long)]
    pub amax: Option<f64>,
    #[command(flatten)]
    pub sampling: SampleArgs,
    #[command(flatten)]
    pub out: OutputArgs,
}

/// Points read from a file or the options: optional times, joints as columns.
struct Points {
    t: Option<Vec<f64>>,
    joints: Vec<Vec<f64>>,
}

fn read_points(args: &InterpArgs) -> Result<Points> {
    if let Some(path) = &args.points {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        return parse_csv(&text).with_context(|| format!("in {}", path.display()));
    }
    if args.q.is_empty() {
        bail!("give the points: --points FILE.csv, or --q (and --t, or --vmax/--amax to derive the times)");
    }
    let joints = args
        .q
        .iter()
        .map(|s| parse_list("--q", s))
        .collect::<Result<Vec<_>>>()?;
    let t = args
        .t
        .as_deref()
        .map(|s| parse_list("--t", s))
        .transpose()?;
    Ok(Points { t, joints })
}

fn parse_csv(text: &str) -> Result<Points> {
    let rows = read_csv(text)?;
    let width = rows.rows[0].len();
    let time_col = rows.header.as_ref().and_then(|h| {
        h.iter()
            .position(|c| c.eq_ignore_ascii_case("time") || c.eq_ignore_ascii_case("t"))
    });
    if width == usize::from(time_col.is_some()) {
        bail!("no joint columns (only a time column)");
    }
    let mut t = Vec::with_capacity(rows.rows.len());
    let mut joints: Vec<Vec<f64>> =
        vec![Vec::with_capacity(rows.rows.len()); width - usize::from(time_col.is_some())];
    for row in &rows.rows {
        let mut j = 0;
        for (c, &x) in row.iter().enumerate() {
            if Some(c) == time_col {
                t.push(x);
            } else {
                joints[j].push(x);
                j += 1;
            }
        }
    }
    Ok(Points {
        t: time_col.map(|_| t),
        joints,
    })
}

fn limits(args: &InterpArgs) -> Result<Option<Limits>> {
    match (args.vmax, args.amax) {
        (Some(v), Some(a)) => Ok(Some(
            Limits::new(v, a).map_err(|e| PlanningFailure(e.to_string()))?,
        )),
        (None, None) => Ok(None),
        _ => bail!("--vmax and --amax go together"),
    }
}

fn per_point(option: &str, text: &str, n: usize) -> Result<Vec<f64>> {
    let v = parse_list(option, text)?;
    match v.len() {
        1 => Ok(vec![v[0]; n]),
        k if k == n => Ok(v),
        k => bail!("{option}: {k} values; give one or one per point ({n})"),
    }
}

/// What was planned, ready for printing.
#[derive(Debug)]
struct Outcome {
    times: Vec<f64>,
    plan: MultiPlan,
    condition: Option<f64>,
}

fn plan(args: &InterpArgs, pts: &Points) -> Result<Outcome> {
    let fail = |e: soave_traj::Error| anyhow::Error::new(PlanningFailure(e.to_string()));
    let lim = limits(args)?;
    let n = pts.joints[0].len();
    let refs: Vec<&[f64]> = pts.joints.iter().map(Vec::as_slice).collect();
    if args.method == InterpMethod::Overlap {
        let Some(l) = lim else {
            bail!("overlap needs --vmax and --amax")
        };
        let ov = match &args.overlap {
            None => Overlap::FromLimits,
            Some(s) => Overlap::Given(per_point("--overlap", s, n.saturating_sub(2))?),
        };
        let r = interp::overlapped_trapezoids_multi(&refs, &[l], &ov).map_err(fail)?;
        let times = r
            .starts
            .iter()
            .copied()
            .chain(std::iter::once(
                r.starts.last().copied().unwrap_or(0.0)
                    + r.durations.last().copied().unwrap_or(0.0),
            ))
            .collect();
        let plan =
            MultiPlan::new(r.plans.into_iter().map(Plan::from).collect(), None).map_err(fail)?;
        return Ok(Outcome {
            times,
            plan,
            condition: None,
        });
    }
    let method = match args.method {
        InterpMethod::Polynomial => Method::Polynomial,
        InterpMethod::Hermite => {
            if args.v.is_empty() {
                Method::Hermite(None)
            } else {
                Method::Hermite(Some(
                    args.v
                        .iter()
                        .map(|s| parse_list("--v", s))
                        .collect::<Result<Vec<_>>>()?,
                ))
            }
        }
        InterpMethod::Spline => Method::Spline(vec![match args.bc {
            Bc::Clamped => SplineEnds::Clamped {
                start: args.start,
                end: args.end,
            },
            Bc::Natural => SplineEnds::Natural,
            Bc::Periodic => SplineEnds::Periodic,
            Bc::Acceleration => SplineEnds::Acceleration {
                start: args.start,
                end: args.end,
            },
        }]),
        InterpMethod::Blends => Method::Blends(match (&args.durations, &args.accelerations) {
            (Some(d), None) => BlendSpec::Durations(per_point("--durations", d, n)?),
            (None, Some(a)) => BlendSpec::Accelerations(per_point("--accelerations", a, n)?),
            (None, None) => match lim {
                Some(l) => BlendSpec::Accelerations(vec![l.amax(); n]),
                None => bail!("blends need --durations or --accelerations (or --vmax/--amax)"),
            },
            _ => bail!("give one of --durations and --accelerations"),
        }),
        InterpMethod::Overlap => unreachable!("handled above"),
    };
    let timing = match (&pts.t, lim) {
        (Some(t), _) => Timing::Given(t.clone()),
        (None, Some(l)) => Timing::FromLimits(vec![l]),
        (None, None) => {
            bail!("no times: give --t (or a t column) or --vmax and --amax to derive them")
        }
    };
    let r: Interpolation = interpolate(&method, &timing, &refs).map_err(fail)?;
    if let (Method::Blends(spec), Some(l), Timing::Given(t)) = (&method, lim, &timing) {
        for q in &refs {
            interp::parabolic_blends(t, q, spec, Some(&l)).map_err(fail)?;
        }
    }
    Ok(Outcome {
        times: r.times,
        plan: r.plan,
        condition: r.condition,
    })
}

/// The JSON report of `soave interp`.
#[derive(Serialize)]
struct Report {
    method: String,
    times: Vec<f64>,
    duration: f64,
    condition: Option<f64>,
    ill_conditioned: Option<bool>,
    joints: Vec<JointReport>,
}

#[derive(Serialize)]
struct JointReport {
    peaks: Peaks,
    /// [position, velocity, acceleration] at each point time.
    at_points: Vec<[f64; 3]>,
    pieces: usize,
}

fn report(name: &str, out: &Outcome, peaks: &[Peaks]) -> Report {
    let joints = out
        .plan
        .axes()
        .iter()
        .zip(peaks)
        .map(|(a, p)| JointReport {
            peaks: *p,
            at_points: out
                .times
                .iter()
                .map(|&t| a.eval(t))
                .map(|s| [s.position, s.velocity, s.acceleration])
                .collect(),
            pieces: match a {
                Plan::Piecewise(pp) => pp.pieces(),
                _ => 1,
            },
        })
        .collect();
    Report {
        method: name.to_string(),
        times: out.times.clone(),
        duration: out.plan.duration(),
        condition: out.condition,
        ill_conditioned: out.condition.map(|c| c.is_nan() || c > CONDITION_WARNING),
        joints,
    }
}

fn table(args: &InterpArgs, name: &str, out: &Outcome, peaks: &[Peaks]) -> String {
    let m = out.plan.len();
    let mut w = String::new();
    let _ = writeln!(
        w,
        "soave interp {name}: {} points, {m} joint(s), duration {:.6} s",
        out.times.len(),
        out.plan.duration()
    );
    if let Some(c) = out.condition {
        let warn = if c <= CONDITION_WARNING {
            ""
        } else {
            "  WARNING: ill-conditioned (above 1e8)"
        };
        let _ = writeln!(w, "Vandermonde condition number {c:.6e}{warn}");
    }
    let at_label = if args.method == InterpMethod::Overlap {
        "segment starts (and end)"
    } else {
        "points"
    };
    let _ = writeln!(w, "at the {at_label}:");
    let _ = write!(w, "{:>12}", "t [s]");
    for j in 0..m {
        let _ = write!(
            w,
            " {:>12} {:>12} {:>12}",
            format!("q{j}"),
            format!("v{j}"),
            format!("a{j}")
        );
    }
    let _ = writeln!(w);
    for &t in &out.times {
        let _ = write!(w, "{t:>12.6}");
        for a in out.plan.axes() {
            let s = a.eval(t);
            let _ = write!(
                w,
                " {:>12.6} {:>12.6} {:>12.6}",
                s.position, s.velocity, s.acceleration
            );
        }
        let _ = writeln!(w);
    }
    let _ = writeln!(w, "analytic peaks:");
    for (j, p) in peaks.iter().enumerate() {
        let _ = writeln!(
            w,
            "  joint {j}: |v| {:.6}, |a| {:.6}, |j| {:.6} (acceleration {})",
            p.velocity,
            p.acceleration,
            p.jerk,
            if p.acceleration_continuous {
                "continuous"
            } else {
                "jumps"
            }
        );
    }
    w
}

/// Runs `soave interp`.
pub fn run(args: InterpArgs) -> Result<()> {
    args.sampling.period()?;
    let pts = read_points(&args)?;
    let out = plan(&args, &pts)?;
    let m = out.plan.len();
    let peaks = out.plan.peaks();
    let name = format!("{:?}", args.method).to_lowercase();
    print_report(&args.out, &report(&name, &out, &peaks), || {
        table(&args, &name, &out, &peaks)
    })?;
    if args.out.csv.is_none() && args.out.plot.is_none() {
        return Ok(());
    }
    let period = args.sampling.period_for(out.plan.duration())?;
    let s = out
        .plan
        .sample(period)
        .map_err(|e| PlanningFailure(e.to_string()))?;
    if let Some(path) = &args.out.csv {
        joint_columns(&s).write(path)?;
    }
    if let Some(path) = &args.out.plot {
        let n = s.time.len();
        let col = |v: &[f64], j: usize| -> Vec<f64> { (0..n).map(|k| v[k * m + j]).collect() };
        let panel = |title: &str, unit: &str, v: &[f64], limit: Option<f64>| Panel {
            title: title.to_string(),
            x_label: "time [s]".into(),
            y_label: unit.into(),
            kind: PanelKind::Lines {
                series: (0..m)
                    .map(|j| Series {
                        name: format!("joint {j}"),
                        x: s.time.clone(),
                        y: col(v, j),
                    })
                    .collect(),
                limits: limit
                    .map(|l| vec![(format!("±{l}"), l)])
                    .unwrap_or_default(),
            },
        };
        let mut pos = panel("position", "q", &s.position, None);
        if args.method != InterpMethod::Overlap {
            // The given points, as a marker-like series of short segments.
            if let PanelKind::Lines { series, .. } = &mut pos.kind {
                for (j, q) in pts.joints.iter().enumerate() {
                    series.push(Series {
                        name: format!("points {j} (polyline)"),
                        x: out.times.clone(),
                        y: q.clone(),
                    });
                }
            }
        }
        let mut summary = vec![
            ("method".to_string(), name.clone()),
            (
                "duration [s]".to_string(),
                format!("{:.6}", out.plan.duration()),
            ),
        ];
        for (j, p) in peaks.iter().enumerate() {
            summary.push((
                format!("joint {j} peaks"),
                format!("|v| {:.4}, |a| {:.4}", p.velocity, p.acceleration),
            ));
        }
        if let Some(c) = out.condition {
            summary.push(("Vandermonde condition".to_string(), format!("{c:.4e}")));
        }
        let fig = Figure {
            title: format!("soave interp {name}"),
            panels: vec![
                pos,
                panel("velocity", "dq/dt", &s.velocity, args.vmax),
                panel("acceleration", "d²q/dt²", &s.acceleration, args.amax),
            ],
            summary,
        };
        crate::plot::write(path, &fig)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(line: &str) -> InterpArgs {
        use clap::Parser;
        #[derive(clap::Parser)]
        struct Wrap {
            #[command(flatten)]
            a: InterpArgs,
        }
        Wrap::parse_from(std::iter::once("interp").chain(line.split_whitespace())).a
    }

    #[test]
    fn every_method_plans_the_lecture_points() {
        for line in [
            "polynomial --t 0,2,4,8,10 --q 10,20,0,30,40",
            "hermite --t 0,2,4,8,10 --q 10,20,0,30,40 --v 0,-10,10,3,0",
            "hermite --t 0,2,4,8,10 --q 10,20,0,30,40",
            "spline --t 0,2,4,8,10 --q 10,20,0,30,40",
            "spline --t 0,2,4,8,10 --q 10,20,0,30,10 --bc periodic",
            "blends --t 0,2,4,8,10 --q 10,20,0,30,40 --accelerations 50",
            "overlap --q 10,20,0,30,40 --vmax 10 --amax 20",
            "spline --q 10,20,0,30,40 --q 0,1,2,3,4 --vmax 10 --amax 20",
        ] {
            let a = args(line);
            let pts = read_points(&a).unwrap();
            let out = plan(&a, &pts).unwrap_or_else(|e| panic!("{line}: {e}"));
            let last = out.plan.axes()[0].eval(out.plan.duration()).position;
            assert!(
                (last - pts.joints[0][pts.joints[0].len() - 1]).abs() < 1e-9,
                "{line}: ends at {last}"
            );
        }
        let a = args("spline --t 0,2,4,8,10 --q 10,20,0,30,40");
        let out = plan(&a, &read_points(&a).unwrap()).unwrap();
        assert!((out.plan.axes()[0].eval(1.0).position - 15.4833984375).abs() < 1e-12);
    }

    #[test]
    fn planning_failures_are_exit_code_one() {
        let a = args("blends --t 0,2,4 --q 0,10,0 --accelerations 4");
        let e = plan(&a, &read_points(&a).unwrap()).unwrap_err();
        assert!(e.downcast_ref::<PlanningFailure>().is_some());
        assert!(e.to_string().contains("blend_acceleration[0] = 4"));
        let a = args("spline --q 1,2,3");
        assert!(plan(&a, &read_points(&a).unwrap())
            .unwrap_err()
            .to_string()
            .contains("no times"));
    }

    #[test]
    fn csv_with_and_without_header() {
        let p = parse_csv("t,j0,j1\n0,1,2\n1,3,4\n").unwrap();
        assert_eq!(p.t, Some(vec![0.0, 1.0]));
        assert_eq!(p.joints, vec![vec![1.0, 3.0], vec![2.0, 4.0]]);
        let p = parse_csv("1,2\n3,4\n").unwrap();
        assert!(p.t.is_none() && p.joints.len() == 2);
        assert!(parse_csv("t,q\n0,1\n1\n").is_err());
        assert!(parse_csv("t,q\n0,x\n").is_err());
    }
}
