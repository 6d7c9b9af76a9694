//! `soave view DIR`: the HTML report of a `soave run` output folder.

use anyhow::{Context, Result};
use std::path::PathBuf;

/// Write the HTML report of a `soave run` output folder (DIR/report.html).
///
/// Reads DIR/trajectory.csv, DIR/timeline.json and DIR/summary.json, the robot that
/// summary.json names (or --robot), and the program source when summary.json records its path
/// (or --program). The page is one self-contained file that opens offline: an animated 3D arm,
/// the timeline, joint plots with limit bands, the moves table and the source.
///
/// Example:
///   soave view out/ --robot ur5e
#[derive(clap::Args, Debug)]
pub struct ViewArgs {
    /// The output folder of `soave run`.
    dir: PathBuf,
    /// The robot: a built-in name (`soave robot list`) or a URDF file, whose visual meshes
    /// (STL, DAE, OBJ) are drawn. Default: the one summary.json names.
    #[arg(long)]
    robot: Option<String>,
    /// The last link of the URDF chain.
    #[arg(long)]
    tip: Option<String>,
    /// The program source to show. Default: the `program` path in summary.json.
    #[arg(long)]
    program: Option<PathBuf>,
    /// Where to write the page. Default: DIR/report.html.
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(a: ViewArgs) -> Result<()> {
    let opts = soave_report::RunDirOptions {
        robot: a.robot,
        tip: a.tip,
        program: a.program,
    };
    let (_, said) = write_report(&a.dir, &opts, a.out)?;
    println!("{said}");
    Ok(())
}

/// Writes the report of the run folder `dir` (to `out`, default `dir/report.html`); returns
/// the path and a line that says what was written: `soave view`, and `soave run --report`
/// after its files. Warnings (a mesh that cannot be read) go to standard error.
pub fn write_report(
    dir: &std::path::Path,
    opts: &soave_report::RunDirOptions,
    out: Option<PathBuf>,
) -> Result<(PathBuf, String)> {
    let report = soave_report::load_run_dir(dir, opts)?;
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    let out = out.unwrap_or_else(|| dir.join("report.html"));
    report
        .write_html(&out, &soave_report::WriteOptions { progress: true })
        .with_context(|| format!("writing {}", out.display()))?;
    let size = std::fs::metadata(&out).map_or(0, |m| m.len());
    let said = format!(
        "wrote {} ({:.1} MB: {} samples, {} moves)",
        out.display(),
        size as f64 / 1e6,
        report.samples.len(),
        report.moves.len()
    );
    Ok((out, said))
}
