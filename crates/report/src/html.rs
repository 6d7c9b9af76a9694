//! Assembles the page: the embedded bundle, the report's metadata as JSON and the samples and
//! meshes as base64 blocks (see [`crate::encode`]).

use crate::encode::{self, Column};
use crate::error::{Error, Result};
use crate::{table, Report, WriteOptions};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde_json::{json, Value};

const BUNDLE_JS: &str = include_str!(concat!(env!("OUT_DIR"), "/report.js"));
const BUNDLE_CSS: &str = include_str!(concat!(env!("OUT_DIR"), "/report.css"));

/// Format version of the embedded data (the page refuses another).
pub(crate) const FORMAT: u32 = 1;

/// A finite number, or null (JSON has no infinity).
fn fin(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

fn fins(v: &[f64]) -> Value {
    Value::Array(v.iter().map(|&x| fin(x)).collect())
}

pub(crate) fn render(r: &Report, opts: &WriteOptions) -> Result<String> {
    let s = &r.samples;
    s.validate()?;
    let (n, d) = (s.len(), s.dof);
    if r.model.dof() != d || r.robot.joints.len() != d {
        return Err(Error::input(
            "samples.dof",
            format!("is {d} but the robot has {} joints", r.model.dof()),
        ));
    }
    for (name, v) in [
        ("limits.lower", &r.limits.lower),
        ("limits.upper", &r.limits.upper),
        ("limits.velocity", &r.limits.velocity),
        ("limits.acceleration", &r.limits.acceleration),
        ("limits.jerk", &r.limits.jerk),
        ("limits.effort", &r.limits.effort),
    ] {
        if v.len() != d || v.iter().any(|x| x.is_nan()) {
            return Err(Error::input(
                name,
                format!(
                    "must hold {d} numbers (infinite where there is no limit), has {}",
                    v.len()
                ),
            ));
        }
    }
    for (i, m) in r.moves.iter().enumerate() {
        if !(m.start.is_finite() && m.end.is_finite() && m.end >= m.start) {
            return Err(Error::input(
                format!("moves[{i}]"),
                format!(
                    "runs from {} to {} s; a move needs finite times with end >= start",
                    m.start, m.end
                ),
            ));
        }
    }
    let want_torque = r.limits.effort.iter().any(|e| e.is_finite());
    // work units: the TCP and torque passes per sample, one per channel, the blocks of the page
    let total =
        (if want_torque { n } else { 0 } + n + (4 * d + 4) + 3 + r.robot.meshes.len()) as u64;
    let bar = if opts.progress {
        ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr())
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{msg:>10} [{bar:32}] {percent:>3}%")
            .expect("a fixed, valid template")
            .progress_chars("=> "),
    );
    let step = (n / 100).max(1);

    // the TCP from the model where the samples do not carry it
    bar.set_message("tcp");
    let tcp = match &s.tcp {
        Some(t) => t.clone(),
        None => {
            let mut data = r.model.data();
            let mut out = Vec::with_capacity(3 * n);
            for i in 0..n {
                let p =
                    soave_robot::forward_kinematics(&r.model, &mut data, &s.q[i * d..(i + 1) * d])?;
                out.extend_from_slice(p.translation.vector.as_slice());
                if i % step == 0 {
                    bar.inc(step as u64);
                }
            }
            out
        }
    };
    if s.tcp.is_some() {
        bar.inc(n as u64);
    }
    // torques for the moves table (rigid-body model, friction and armature as the model has)
    let mut torque = Vec::new();
    if want_torque {
        bar.set_message("torques");
        torque.reserve(n * d);
        let mut data = r.model.data();
        for i in 0..n {
            let k = i * d..(i + 1) * d;
            let tau = soave_robot::rnea(
                &r.model,
                &mut data,
                &s.q[k.clone()],
                &s.qd[k.clone()],
                &s.qdd[k],
            )?;
            torque.extend_from_slice(tau);
            if i % step == 0 {
                bar.inc(step as u64);
            }
        }
    }
    let rows = table::rows(s, &r.limits, &torque, &r.moves);
    // the trajectory's jerk where it has one; laws without jerk (the trapezoid) give 0 inside
    // their pieces, and their jerk is then shown as differences of qdd (the steps' impulses)
    let given = s.jerk.as_ref().is_some_and(|j| j.iter().any(|&v| v != 0.0));
    let jerk = if given {
        s.jerk.clone().unwrap_or_default()
    } else {
        s.qdd_differences()
    };

    bar.set_message("samples");
    let mut cols: Vec<(String, Column<'_>)> = vec![(
        "time".into(),
        Column {
            data: &s.time,
            offset: 0,
            stride: 1,
        },
    )];
    for (prefix, a) in [("q", &s.q), ("qd", &s.qd), ("qdd", &s.qdd), ("jerk", &jerk)] {
        for j in 0..d {
            cols.push((
                format!("{prefix}{}", j + 1),
                Column {
                    data: a,
                    offset: j,
                    stride: d,
                },
            ));
        }
    }
    for (j, axis) in ["tcp_x", "tcp_y", "tcp_z"].iter().enumerate() {
        cols.push((
            (*axis).into(),
            Column {
                data: &tcp,
                offset: j,
                stride: 3,
            },
        ));
    }
    let (headers, z) = encode::encode(n, &cols, &mut || bar.inc(1));

    let torque_peaks: Vec<f64> = (0..d)
        .map(|j| {
            (0..n)
                .map(|i| torque.get(i * d + j).map_or(0.0, |t| t.abs()))
                .fold(0.0, f64::max)
        })
        .collect();
    let meta = json!({
        "format": FORMAT,
        "title": r.title,
        "robot": r.robot,
        "samples": { "count": n, "dof": d, "channels": headers },
        "limits": {
            "lower": fins(&r.limits.lower),
            "upper": fins(&r.limits.upper),
            "velocity": fins(&r.limits.velocity),
            "acceleration": fins(&r.limits.acceleration),
            "jerk": fins(&r.limits.jerk),
            "effort": fins(&r.limits.effort),
        },
        "jerk_source": if given { "trajectory" } else { "differences" },
        "peak_torque": if torque.is_empty() { Value::Null } else { fins(&torque_peaks) },
        "targets": r.targets,
        "blends": r.blends,
        "moves": rows,
        "events": r.events,
        "source": r.source,
        "summary": r.summary,
        "warnings": r.warnings,
        "meshes": r.robot.meshes.iter().map(|m| json!({"format": m.format, "name": m.name})).collect::<Vec<_>>(),
    });
    let meta = serde_json::to_string(&meta)
        .map_err(|e| Error::input("report", format!("cannot be written as JSON: {e}")))?
        .replace("</", "<\\/");
    bar.inc(1);

    bar.set_message("page");
    let mut page = String::with_capacity(
        BUNDLE_JS.len() + BUNDLE_CSS.len() + meta.len() + z.len() * 4 / 3 + 4096,
    );
    page.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    page.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    // Nothing leaves the page: no fetch, no external script, style, image or font.
    page.push_str("<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data: blob:; connect-src data: blob:; worker-src blob:\">\n");
    page.push_str("<meta name=\"generator\" content=\"soave ");
    page.push_str(env!("CARGO_PKG_VERSION"));
    page.push_str("\">\n<title>");
    page.push_str(&escape(&r.title));
    page.push_str("</title>\n<style>");
    page.push_str(BUNDLE_CSS);
    page.push_str("</style>\n</head>\n<body>\n<div id=\"soave-app\"></div>\n<script type=\"application/json\" id=\"soave-meta\">");
    page.push_str(&meta);
    page.push_str("</script>\n<script type=\"application/octet-stream\" id=\"soave-samples\">");
    encode::base64_into(&z, &mut page);
    page.push_str("</script>\n");
    bar.inc(1);
    for (i, m) in r.robot.meshes.iter().enumerate() {
        page.push_str(&format!(
            "<script type=\"application/octet-stream\" id=\"soave-mesh-{i}\">"
        ));
        encode::base64_into(&encode::deflate(&m.bytes), &mut page);
        page.push_str("</script>\n");
        bar.inc(1);
    }
    page.push_str("<script>");
    page.push_str(BUNDLE_JS);
    page.push_str("</script>\n</body>\n</html>\n");
    bar.inc(1);
    bar.finish_and_clear();
    Ok(page)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    #[test]
    fn bundle_is_embedded_and_cannot_close_its_script_early() {
        assert!(
            super::BUNDLE_JS.len() > 100_000,
            "three.js and uPlot are in the bundle"
        );
        assert!(!super::BUNDLE_JS.to_ascii_lowercase().contains("</script"));
        assert!(super::BUNDLE_CSS.contains(".uplot"));
    }
}
