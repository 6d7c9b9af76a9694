//! Reading the output folder of `soave run`: `trajectory.csv`, `timeline.json`,
//! `summary.json`, and the program source when the summary records its path.
//!
//! - `trajectory.csv`: a header row, then one row per sample: `time`, `q1`..`qn` [rad],
//!   `qd1`.., `qdd1`.., optionally `jerk1`.., then `tcp_x`, `tcp_y`, `tcp_z` [m] (optional:
//!   computed from q when absent) and the orientation `tcp_qw`.. (not used).
//! - `timeline.json`: an array of events `{time, kind, line, ...}`: `move` with `start`, `end`,
//!   `target` (a name or null; optionally `target_tcp` [x, y, z] m), `output`/`input` with
//!   `port` and `value`, `hand` with `hand` and `action`, `wait` with `start` and `end`,
//!   `write` with `text`; other kinds are shown with their fields.
//! - `summary.json`: an object; `robot` (a built-in name, or an object with `name` and
//!   optionally `urdf`), optionally `urdf` and `program` (paths, relative to the folder or
//!   absolute); everything else is shown in the page's header.

use crate::drawing::RobotDrawing;
use crate::error::{Error, Result};
use crate::{Blend, Event, MoveSpan, Report, Samples, Source, Target};
use serde_json::Value;
use soave_robot::Model;
use std::path::{Path, PathBuf};

/// Options of [`load_run_dir`].
#[derive(Debug, Clone, Default)]
pub struct RunDirOptions {
    /// The robot: a built-in name or a URDF file; default: what summary.json says.
    pub robot: Option<String>,
    /// The URDF chain's last link.
    pub tip: Option<String>,
    /// The program source; default: summary.json's `program`.
    pub program: Option<PathBuf>,
}

/// Reads a `soave run` output folder into a report.
///
/// # Errors
/// [`Error::File`] for a missing or malformed file (naming it, and the row or field);
/// [`Error::InvalidInput`] when the robot cannot be found or its joints do not match the
/// trajectory's columns.
pub fn load_run_dir(dir: impl AsRef<Path>, opts: &RunDirOptions) -> Result<Report> {
    let dir = dir.as_ref();
    if !dir.is_dir() {
        return Err(Error::file(
            dir,
            "is not a folder (give the --out folder of `soave run`)",
        ));
    }
    let summary_path = dir.join("summary.json");
    let summary: Value = read_json(&summary_path)?;
    let Value::Object(summary) = summary else {
        return Err(Error::file(&summary_path, "must hold a JSON object"));
    };
    let timeline_path = dir.join("timeline.json");
    let timeline: Value = read_json(&timeline_path)?;
    let Value::Array(timeline) = timeline else {
        return Err(Error::file(
            &timeline_path,
            "must hold a JSON array of events",
        ));
    };

    let (model, urdf) = robot(dir, &summary, opts)?;
    let samples = read_csv(&dir.join("trajectory.csv"), model.dof())?;
    let mut r = Report::new(&model, samples)?;
    if let Some((text, udir)) = urdf {
        let (drawing, notes) = RobotDrawing::from_urdf(&model, &text, Some(&udir))?;
        r.robot = drawing;
        r.warnings.extend(notes);
    }
    r.title = format!(
        "soave run: {}",
        dir.file_name().map_or_else(
            || dir.display().to_string(),
            |n| n.to_string_lossy().into_owned()
        )
    );

    let program = opts.program.clone().or_else(|| {
        summary
            .get("program")
            .and_then(Value::as_str)
            .map(PathBuf::from)
    });
    if let Some(p) = program {
        let p = if p.is_absolute() || p.exists() {
            p
        } else {
            dir.join(p)
        };
        match std::fs::read_to_string(&p) {
            Ok(text) => {
                r.title = format!(
                    "soave run: {}",
                    p.file_name()
                        .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
                );
                r.source = Some(Source {
                    name: p.display().to_string(),
                    text,
                });
            }
            Err(e) => r
                .warnings
                .push(format!("program source {}: {e}", p.display())),
        }
    }
    events(&mut r, &timeline, &timeline_path)?;
    r.summary = summary;
    Ok(r)
}

fn read_json(p: &Path) -> Result<Value> {
    let text = std::fs::read_to_string(p).map_err(|e| Error::file(p, e))?;
    serde_json::from_str(&text).map_err(|e| Error::file(p, format!("is not valid JSON: {e}")))
}

type Urdf = Option<(String, PathBuf)>;

fn robot(
    dir: &Path,
    summary: &serde_json::Map<String, Value>,
    opts: &RunDirOptions,
) -> Result<(Model, Urdf)> {
    let from_summary = || -> Option<String> {
        let r = summary.get("robot");
        summary
            .get("urdf")
            .and_then(Value::as_str)
            .or_else(|| r.and_then(|r| r.get("urdf")).and_then(Value::as_str))
            .or_else(|| r.and_then(Value::as_str))
            .or_else(|| r.and_then(|r| r.get("name")).and_then(Value::as_str))
            .map(str::to_string)
    };
    let Some(name) = opts.robot.clone().or_else(from_summary) else {
        return Err(Error::input(
            "robot",
            "summary.json names no robot; give one (a built-in name or a URDF file)",
        ));
    };
    let looks_like_file = name.to_ascii_lowercase().ends_with(".urdf") || name.contains('/');
    if looks_like_file {
        let mut p = PathBuf::from(&name);
        if !p.exists() && opts.robot.is_none() {
            p = dir.join(&name);
        }
        let text = std::fs::read_to_string(&p).map_err(|e| Error::file(&p, e))?;
        let model = Model::from_urdf_str(&text, opts.tip.as_deref())?;
        let udir = p
            .parent()
            .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
        return Ok((model, Some((text, udir))));
    }
    match soave_robot::builtin(&name) {
        Ok(m) => Ok((m, None)),
        Err(e) => Err(Error::input(
            "robot",
            format!("{e}; for a URDF arm give its file (soave view DIR --robot arm.urdf)"),
        )),
    }
}

fn read_csv(p: &Path, dof: usize) -> Result<Samples> {
    let mut rd = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_path(p)
        .map_err(|e| Error::file(p, e))?;
    let header: Vec<String> = rd
        .headers()
        .map_err(|e| Error::file(p, e))?
        .iter()
        .map(|h| h.trim().to_string())
        .collect();
    let col = |name: &str| header.iter().position(|h| h == name);
    let need = |name: String| {
        col(&name).ok_or_else(|| {
            Error::file(
                p,
                format!(
                    "has no column {name:?} (the robot has {dof} joints; columns: {})",
                    header.join(",")
                ),
            )
        })
    };
    let t = need("time".into())?;
    let mut q = Vec::with_capacity(dof);
    let mut qd = Vec::with_capacity(dof);
    let mut qdd = Vec::with_capacity(dof);
    for j in 1..=dof {
        q.push(need(format!("q{j}"))?);
        qd.push(need(format!("qd{j}"))?);
        qdd.push(need(format!("qdd{j}"))?);
    }
    if col(&format!("q{}", dof + 1)).is_some() {
        return Err(Error::input(
            "robot",
            format!(
                "has {dof} joints but {} has a column q{}",
                p.display(),
                dof + 1
            ),
        ));
    }
    let jerk: Option<Vec<usize>> = (1..=dof).map(|j| col(&format!("jerk{j}"))).collect();
    let tcp: Option<Vec<usize>> = ["tcp_x", "tcp_y", "tcp_z"].iter().map(|c| col(c)).collect();
    let mut s = Samples {
        dof,
        jerk: jerk.as_ref().map(|_| Vec::new()),
        tcp: tcp.as_ref().map(|_| Vec::new()),
        ..Samples::default()
    };
    let mut rec = csv::StringRecord::new();
    let mut row = 1usize;
    loop {
        match rd.read_record(&mut rec) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => return Err(Error::file(p, e)),
        }
        row += 1;
        let get = |c: usize| -> Result<f64> {
            let cell = rec.get(c).unwrap_or("");
            cell.trim().parse::<f64>().map_err(|_| {
                Error::file(
                    p,
                    format!(
                        "row {row}, column {:?}: {cell:?} is not a number",
                        header[c]
                    ),
                )
            })
        };
        s.time.push(get(t)?);
        for j in 0..dof {
            s.q.push(get(q[j])?);
            s.qd.push(get(qd[j])?);
            s.qdd.push(get(qdd[j])?);
        }
        if let (Some(cols), Some(out)) = (&jerk, s.jerk.as_mut()) {
            for &c in cols {
                out.push(get(c)?);
            }
        }
        if let (Some(cols), Some(out)) = (&tcp, s.tcp.as_mut()) {
            for &c in cols {
                out.push(get(c)?);
            }
        }
    }
    s.validate().map_err(|e| Error::file(p, e))?;
    Ok(s)
}

fn num(v: &Value, key: &str) -> Option<f64> {
    v.get(key).and_then(Value::as_f64)
}

fn text(v: Option<&Value>) -> String {
    match v {
        None | Some(Value::Null) => String::new(),
        Some(Value::String(s)) => s.clone(),
        Some(Value::Bool(b)) => {
            if *b {
                "ON".into()
            } else {
                "OFF".into()
            }
        }
        Some(other) => other.to_string(),
    }
}

fn events(r: &mut Report, timeline: &[Value], path: &Path) -> Result<()> {
    let mut data = r.model.data();
    let dof = r.samples.dof;
    let tcp_at = |r: &Report, data: &mut soave_robot::Data, t: f64| -> Result<[f64; 3]> {
        let s = &r.samples;
        let i = s.time.partition_point(|&x| x < t).min(s.len() - 1);
        let p = soave_robot::forward_kinematics(&r.model, data, &s.q[i * dof..(i + 1) * dof])?;
        let v = p.translation.vector;
        Ok([v.x, v.y, v.z])
    };
    let mut moves: Vec<(usize, &Value)> = Vec::new();
    for (i, e) in timeline.iter().enumerate() {
        let Some(time) = num(e, "time").or_else(|| num(e, "start")) else {
            return Err(Error::file(
                path,
                format!("event {i} has no numeric \"time\""),
            ));
        };
        let kind = e
            .get("kind")
            .and_then(Value::as_str)
            .unwrap_or("event")
            .to_string();
        let line = e.get("line").and_then(Value::as_u64).map(|l| l as u32);
        let end = num(e, "end");
        let label = match kind.as_str() {
            "move" => {
                let target = e.get("target").and_then(Value::as_str);
                format!(
                    "MOVE{}",
                    target.map(|t| format!(" TO {t}")).unwrap_or_default()
                )
            }
            "output" | "input" => format!("{} = {}", text(e.get("port")), text(e.get("value"))),
            "hand" => format!(
                "{} HAND {}",
                text(e.get("action")).to_uppercase(),
                text(e.get("hand"))
            ),
            "wait" => "WAIT".into(),
            "write" => format!("WRITE {}", text(e.get("text"))),
            _ => e
                .as_object()
                .into_iter()
                .flatten()
                .filter(|(k, _)| !matches!(k.as_str(), "time" | "kind" | "line"))
                .map(|(k, v)| format!("{k}={}", text(Some(v))))
                .collect::<Vec<_>>()
                .join(" "),
        };
        let move_index = (kind == "move").then_some(moves.len());
        if kind == "move" {
            moves.push((i, e));
        }
        r.events.push(Event {
            time,
            end,
            kind,
            line,
            label,
            move_index,
        });
    }
    for (k, (i, e)) in moves.iter().enumerate() {
        let start = num(e, "start").or_else(|| num(e, "time")).unwrap_or(0.0);
        let Some(end) = num(e, "end") else {
            return Err(Error::file(
                path,
                format!("move event {i} has no numeric \"end\""),
            ));
        };
        // a move that ends after the next one starts blends into it
        let next_start = moves
            .get(k + 1)
            .and_then(|(_, n)| num(n, "start").or_else(|| num(n, "time")));
        let blend = next_start.filter(|&s| s < end - 1e-9).map(|s| end - s);
        if let Some(b) = blend {
            r.blends.push(Blend {
                from: k,
                start: end - b,
                end,
            });
        }
        let target = e.get("target").and_then(Value::as_str).map(str::to_string);
        let position = match e.get("target_tcp").and_then(Value::as_array) {
            Some(a) if a.len() == 3 && a.iter().all(Value::is_f64) => [
                a[0].as_f64().unwrap_or(0.0),
                a[1].as_f64().unwrap_or(0.0),
                a[2].as_f64().unwrap_or(0.0),
            ],
            // without the target's pose: where the arm stops, or the middle of the blend
            _ => tcp_at(r, &mut data, blend.map_or(end, |b| end - b / 2.0))?,
        };
        r.targets.push(Target {
            label: target.clone().unwrap_or_else(|| format!("P{}", k + 1)),
            position,
            time: end,
            fly: blend.is_some(),
        });
        r.moves.push(MoveSpan {
            kind: e
                .get("type")
                .or_else(|| e.get("motion"))
                .and_then(Value::as_str)
                .unwrap_or("move")
                .to_string(),
            target,
            start,
            end,
            line: e.get("line").and_then(Value::as_u64).map(|l| l as u32),
            blend,
        });
    }
    Ok(())
}
