//! The `soave` command: glue between the library crates, files and the terminal.
//!
//! Exit codes: 0 success, 1 planning or program failure, 2 usage or I/O error.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

// `print!`/`println!` for every module below (macro_rules scoping: defined before the `mod`s):
// std's versions panic when stdout is a closed pipe (`soave robot list | head`); these end the
// process quietly with success instead, the behaviour of every Unix filter.
macro_rules! print {
    ($($arg:tt)*) => {
        $crate::output::write_stdout(format_args!($($arg)*), false)
    };
}
macro_rules! println {
    ($($arg:tt)*) => {
        $crate::output::write_stdout(format_args!($($arg)*), true)
    };
}

mod check;
mod interp;
mod output;
mod path;
mod plot;
mod profile;
mod robot;
mod run;
mod view;

/// Robot trajectory planning: timing laws, interpolation, paths, robot models.
#[derive(Parser)]
#[command(name = "soave", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check a PDL2 program: every error and warning, `file:line:col: error CODE: message`.
    Check(check::CheckArgs),
    /// Motion through given points in joint space (lecture Part II).
    Interp(interp::InterpArgs),
    /// An operational-space move: a path in space with an orientation law (lecture Part III).
    Path(path::PathArgs),
    /// A point-to-point timing law for one joint or coordinated joints (lecture Part I).
    Profile(profile::ProfileArgs),
    /// Robot models: built-in arms and URDF/DH models, FK, IK, dynamic scaling.
    Robot(robot::RobotArgs),
    /// Run a PDL2 program on a simulated arm: trajectory.csv, timeline.json, summary.json.
    Run(run::RunArgs),
    /// The HTML report of a `soave run` output folder: 3D arm, timeline, plots, moves.
    View(view::ViewArgs),
}

/// An error that the user caused through the planning problem (exit 1), as opposed to usage or
/// I/O (exit 2).
#[derive(Debug)]
pub struct PlanningFailure(pub String);

impl std::fmt::Display for PlanningFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for PlanningFailure {}

/// mimalloc: it keeps freed memory for reuse a while and hints huge pages for its large
/// regions, so a long spline and its samples fault in a few 2 MiB pages instead of thousands of
/// 4 KiB ones.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result: anyhow::Result<()> = match cli.command {
        Command::Check(a) => check::run(a),
        Command::Interp(a) => interp::run(a),
        Command::Path(a) => path::run(a),
        Command::Profile(a) => profile::run(a),
        Command::Robot(a) => robot::run(a),
        Command::Run(a) => run::run(a),
        Command::View(a) => view::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            if e.downcast_ref::<PlanningFailure>().is_some() {
                ExitCode::from(1)
            } else {
                ExitCode::from(2)
            }
        }
    }
}
