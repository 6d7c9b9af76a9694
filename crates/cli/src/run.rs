//! `soave run`: a PDL2 program interpreted on a simulated arm. It checks the program first (as
//! `soave check`), loads the taught values and the I/O scenario, runs, and writes
//! `trajectory.csv`, `timeline.json` and `summary.json` (`soave_pdl::output`), and a plot with
//! `--plot`. Standard output carries what the program writes to LUN_CRT and nothing else;
//! diagnostics, the runtime error and the closing report go to standard error.
//!
//! Exit codes: 0 the run completed; 1 the program, its variable file or the scenario has an
//! error, or the run stopped on a runtime error (the files are still written, `summary.json`
//! says `complete: false`); 2 usage or I/O (a file that cannot be read or written, a bad
//! `--period`, an unknown robot).

use crate::plot::{Figure, Panel, PanelKind, Series};
use anyhow::{bail, Context, Result};
use clap::Args;
use soave_pdl::output::{self, Report};
use soave_robot::Model;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Arguments of `soave run`.
#[derive(Args)]
pub struct RunArgs {
    /// The program (`name.pdl`; the PROGRAM name must be the file's base name).
    pub file: PathBuf,
    /// The variable file with the taught values; default: `name.lsv` (else a text `name.var`)
    /// next to the program, when there is one.
    #[arg(long)]
    pub var: Option<PathBuf>,
    /// The I/O scenario (TOML: `[[event]]` tables with `time`, `port`, `value`); default:
    /// `name.toml` next to the program, when there is one.
    #[arg(long)]
    pub io: Option<PathBuf>,
    /// The arm: a built-in name or a URDF file (default: the default arm, the PUMA 560).
    #[arg(long, default_value = soave_robot::DEFAULT_ROBOT)]
    pub robot: String,
    /// Sampling period of trajectory.csv [s].
    #[arg(long, default_value_t = soave_traj::DEFAULT_PERIOD, allow_hyphen_values = true)]
    pub period: f64,
    /// How many times the CYCLE part of a `BEGIN CYCLE` program runs.
    #[arg(long, default_value_t = 1)]
    pub cycles: u32,
    /// The output folder (created); default: `out/<program name>`.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Also write a plot of the run: .png, .svg or .html.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Accept OPEN/CLOSE HAND without a hand number and POS without a configuration (W5).
    #[arg(long)]
    pub lenient: bool,
    /// Also write the HTML report of the run, DIR/report.html (as `soave view DIR`).
    #[arg(long)]
    pub report: bool,
    /// Time every move that stops by TOPP (velocity, acceleration and effort limits; the TCP
    /// speed of linear and circular moves at $LIN_SPD) instead of the uniform timing: joint
    /// moves along their straight line, linear and circular moves along their path; a move
    /// TOPP cannot time keeps the uniform timing with a warning. summary.json then tells the
    /// time saved and the moves that fell back (`time_optimal`).
    #[arg(long)]
    pub time_optimal: bool,
    /// With --time-optimal or SPD_TOPP: how closely [m] the joint path that TOPP times a
    /// linear or circular move along must follow the move's TCP path (the same number in rad
    /// for the orientation); a move whose fit cannot meet it keeps the uniform timing.
    #[arg(long, value_name = "M", default_value_t = 1e-5)]
    pub path_tolerance: f64,
}

/// The variable file: the one given, else `stem.lsv` or a text `stem.var` beside the program.
fn var_file(a: &RunArgs) -> Option<PathBuf> {
    if let Some(v) = &a.var {
        return Some(v.clone());
    }
    ["lsv", "var", "LSV", "VAR"]
        .iter()
        .map(|ext| a.file.with_extension(ext))
        .find(|p| p.is_file())
}

fn is_urdf(name: &str) -> bool {
    name.ends_with(".urdf") || Path::new(name).is_file()
}

/// The I/O scenario: the one given, else `stem.toml` beside the program.
fn io_file(a: &RunArgs) -> Option<PathBuf> {
    a.io.clone()
        .or_else(|| Some(a.file.with_extension("toml")).filter(|p| p.is_file()))
}

/// A built-in arm by name, or a URDF file.
fn load_robot(name: &str) -> Result<Model> {
    if is_urdf(name) {
        Model::from_urdf_file(name, None).with_context(|| format!("--robot {name}: loading"))
    } else {
        soave_robot::builtin(name).with_context(|| format!("--robot {name}"))
    }
}

fn plural(n: usize, w: &str) -> String {
    format!("{n} {w}{}", if n == 1 { "" } else { "s" })
}

/// Runs the program; see the module for the exit codes.
pub fn run(a: RunArgs) -> Result<()> {
    if !(a.period.is_finite() && a.period > 0.0) {
        bail!("--period {}: must be finite and > 0 [s]", a.period);
    }
    if a.cycles == 0 {
        bail!("--cycles 0: must be at least 1");
    }
    let src = std::fs::read_to_string(&a.file)
        .with_context(|| format!("reading {}", a.file.display()))?;
    let shown = a.file.display().to_string();
    let model = load_robot(&a.robot)?;
    let options = soave_pdl::Options { lenient: a.lenient };

    // 1. Check, as `soave check` does (the diagnostics on stderr: stdout is the program's).
    let vars = var_file(&a);
    let var_src = match &vars {
        Some(v) => Some(
            std::fs::read_to_string(v)
                .with_context(|| format!("reading the variable file {}", v.display()))?,
        ),
        None => None,
    };
    let (checked, bindings, var_diags) = match &var_src {
        Some(vs) => soave_pdl::check_with_vars(&shown, &src, vs, &[model.dof()], &options),
        None => (
            soave_pdl::check(&shown, &src, &options),
            Vec::new(),
            Vec::new(),
        ),
    };
    let mut shown_diags = checked.render(&shown, &src);
    if let (Some(v), Some(vs)) = (&vars, &var_src) {
        shown_diags.push_str(&soave_pdl::diag::render(
            &v.display().to_string(),
            vs,
            &var_diags,
        ));
    }
    // 2. The I/O scenario.
    let (scenario, scenario_errors) = match &io_file(&a) {
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .with_context(|| format!("reading the I/O scenario {}", p.display()))?;
            match soave_pdl::io::Scenario::parse(&text) {
                Ok(s) => (s, 0),
                Err(d) => {
                    let name = p.display().to_string();
                    shown_diags.push_str(&soave_pdl::diag::render(&name, &text, &d));
                    (soave_pdl::io::Scenario::default(), d.len())
                }
            }
        }
        None => (soave_pdl::io::Scenario::default(), 0),
    };
    eprint!("{shown_diags}");
    let errors = checked
        .diagnostics
        .iter()
        .chain(&var_diags)
        .filter(|d| d.is_error())
        .count()
        + scenario_errors;
    let program = match (&checked.program, errors) {
        (Some(p), 0) => p,
        _ => {
            return Err(crate::PlanningFailure(format!(
                "{shown}: {}; not run",
                plural(errors.max(1), "error")
            ))
            .into())
        }
    };

    // 3. Run on the simulated arm.
    let run_options = soave_pdl::RunOptions {
        cycles: a.cycles,
        io: scenario,
        vars: bindings,
        var_file: vars
            .as_ref()
            .map(|v| v.display().to_string())
            .unwrap_or_default(),
        ..soave_pdl::RunOptions::default()
    };
    let model = Arc::new(model);
    let mut arm = soave_pdl::sim::SimArm::at_home(Arc::clone(&model), soave_traj::DEFAULT_PERIOD)
        .map_err(|e| anyhow::anyhow!("--robot {}: {e}", a.robot))?;
    arm.set_time_optimal(a.time_optimal);
    arm.set_path_tolerance(a.path_tolerance, a.path_tolerance)
        .map_err(|e| anyhow::anyhow!("--path-tolerance: {}", e.message))?;
    let result = soave_pdl::run(program, &mut arm, &run_options);
    print!("{}", result.output);

    // 4. The files, also after a runtime error.
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(a.file.file_stem().unwrap_or(a.file.as_os_str())));
    let mut report = Report::new(&result, &model, &shown, a.period)
        .map_err(|e| anyhow::anyhow!("--period {}: {e}", a.period))?;
    if is_urdf(&a.robot) {
        report.summary.urdf = Some(
            std::fs::canonicalize(&a.robot)
                .map_or_else(|_| a.robot.clone(), |p| p.display().to_string()),
        );
    }
    report.summary.time_optimal = arm.time_optimal_use();
    if let Some(u) = &report.summary.time_optimal {
        for f in &u.fallback {
            eprintln!(
                "{shown}:{}: warning: the {} move to {} runs with the uniform timing: TOPP cannot time it: {}",
                f.line,
                match f.kind {
                    soave_pdl::arm::MoveKind::Joint => "joint",
                    soave_pdl::arm::MoveKind::Linear => "linear",
                    soave_pdl::arm::MoveKind::Circular => "circular",
                },
                f.target,
                f.reason
            );
        }
        for f in &u.topp_only {
            eprintln!(
                "{shown}:{}: warning: the {} move to {} runs with TOPP's timing only: its uniform timing fails: {}",
                f.line,
                match f.kind {
                    soave_pdl::arm::MoveKind::Joint => "joint",
                    soave_pdl::arm::MoveKind::Linear => "linear",
                    soave_pdl::arm::MoveKind::Circular => "circular",
                },
                f.target,
                f.reason
            );
        }
    }
    let written = output::write_dir(&out, &result, &report)?;
    if let Some(p) = &a.plot {
        crate::plot::write(p, &figure(&report, &model, &shown))?;
    }
    let mut html = String::new();
    if a.report {
        let opts = soave_report::RunDirOptions {
            robot: Some(a.robot.clone()),
            tip: None,
            program: Some(a.file.clone()),
        };
        html = format!(
            ", {}",
            crate::view::write_report(&out, &opts, None)?.0.display()
        );
    }
    let s = &report.summary;
    let files = format!(
        "wrote {}, {}, {}{}{html}",
        written.trajectory.display(),
        written.timeline.display(),
        written.summary.display(),
        a.plot
            .as_ref()
            .map(|p| format!(", {}", p.display()))
            .unwrap_or_default()
    );
    if let Some(d) = &result.error {
        eprint!("{}", output::render_runtime(&shown, &src, d));
        return Err(crate::PlanningFailure(format!(
            "{shown}: stopped at {:.3} s after {} and {}; {files} (incomplete)",
            result.end_time,
            plural(s.cycles, "cycle"),
            plural(s.moves, "move")
        ))
        .into());
    }
    eprintln!(
        "{shown}: {} on {}, cycle time {}, {}, end {:.3} s, limits {}; {files}",
        plural(s.cycles, "cycle"),
        s.robot,
        s.cycle_time
            .map_or_else(|| "-".to_string(), |c| format!("{c:.3} s")),
        plural(s.moves, "move"),
        s.end_time,
        if s.limits_held { "held" } else { "EXCEEDED" }
    );
    Ok(())
}

/// The plot: joint positions, joint speeds against their limits, and the tool's path.
fn figure(r: &Report, model: &Model, shown: &str) -> Figure {
    let t = &r.trajectory;
    let n = t.dof;
    let col = |v: &[f64], j: usize, m: usize| -> Vec<f64> {
        v.iter().skip(j).step_by(m.max(1)).copied().collect()
    };
    let per_joint = |v: &[f64], unit: &str| -> Vec<Series> {
        (0..n)
            .map(|j| Series {
                name: format!("{} [{unit}]", model.joints()[j].name),
                x: t.time.clone(),
                y: col(v, j, n),
            })
            .collect()
    };
    let s = &r.summary;
    let mut summary = vec![
        ("robot".to_string(), s.robot.clone()),
        ("cycles".to_string(), s.cycles.to_string()),
        (
            "cycle time".to_string(),
            s.cycle_time
                .map_or_else(|| "-".to_string(), |c| format!("{c:.3} s")),
        ),
        ("moves".to_string(), s.moves.to_string()),
        ("end".to_string(), format!("{:.3} s", s.end_time)),
        (
            "limits".to_string(),
            if s.limits_held { "held" } else { "exceeded" }.to_string(),
        ),
    ];
    if let Some(e) = &s.error {
        summary.push(("stopped".to_string(), e.text.clone()));
    }
    let mut vlimits: Vec<(String, f64)> = Vec::new();
    for j in model.joints() {
        let v = j.limits.velocity;
        if v.is_finite() && !vlimits.iter().any(|(_, x)| (x - v).abs() < 1e-12) {
            vlimits.push((format!("{} vmax", j.name), v));
        }
    }
    Figure {
        title: format!("soave run {shown}"),
        panels: vec![
            Panel {
                title: "joint positions".into(),
                x_label: "time [s]".into(),
                y_label: "q [rad]".into(),
                kind: PanelKind::Lines {
                    series: per_joint(&t.q, "rad"),
                    limits: Vec::new(),
                },
            },
            Panel {
                title: "joint velocities and their limits".into(),
                x_label: "time [s]".into(),
                y_label: "qd [rad/s]".into(),
                kind: PanelKind::Lines {
                    series: per_joint(&t.qd, "rad/s"),
                    limits: vlimits,
                },
            },
            Panel {
                title: "tool path".into(),
                x_label: "x [m]".into(),
                y_label: "y [m]".into(),
                kind: PanelKind::Line3d {
                    x: col(&t.tcp_position, 0, 3),
                    y: col(&t.tcp_position, 1, 3),
                    z: col(&t.tcp_position, 2, 3),
                    name: "tcp".into(),
                },
            },
        ],
        summary,
    }
}
