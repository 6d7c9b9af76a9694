//! The report of a planned program: what the page receives, how long writing takes, and the
//! folder format of `soave run` read back.

mod fixture;

use fixture::{ten_moves, write_run_dir};
use soave_report::{load_run_dir, Report, RunDirOptions, WriteOptions};
use std::time::Instant;

fn meta_of(page: &str) -> serde_json::Value {
    let a = page.find("id=\"soave-meta\">").unwrap() + "id=\"soave-meta\">".len();
    let b = a + page[a..].find("</script>").unwrap();
    serde_json::from_str(&page[a..b]).unwrap()
}

#[test]
fn ten_move_program_report() {
    let motion = ten_moves();
    assert_eq!(motion.len(), 10);
    let dir = tempfile::tempdir().unwrap();
    let path = std::env::var_os("SOAVE_REPORT_OUT")
        .map_or_else(|| dir.path().join("report.html"), std::path::PathBuf::from);
    // best of three: the machine is shared; this is a figure, not a pass/fail bound
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let t = Instant::now();
        let r = Report::from_motion(&motion, 0.002).unwrap();
        r.write_html(&path, &WriteOptions::default()).unwrap();
        best = best.min(t.elapsed().as_secs_f64());
    }
    let page = std::fs::read_to_string(&path).unwrap();
    eprintln!(
        "10-move report: {} samples, {} bytes, written in {:.1} ms (best of 3)",
        motion.sample(0.002).unwrap().time.len(),
        page.len(),
        best * 1e3
    );
    let meta = meta_of(&page);
    assert_eq!(meta["moves"].as_array().unwrap().len(), 10);
    assert_eq!(meta["robot"]["joints"].as_array().unwrap().len(), 6);
    // the fly moves that blend (the motion says which) are the report's blends
    let blends = motion.blends();
    assert!(blends.len() >= 2, "{blends:?}");
    let mb = meta["blends"].as_array().unwrap();
    assert_eq!(mb.len(), blends.len());
    for (a, b) in mb.iter().zip(&blends) {
        assert_eq!(a["from"].as_u64(), Some(b.from as u64));
        assert!((a["start"].as_f64().unwrap() - b.start).abs() < 1e-12);
    }
    // nine targets (the dwell has none), each at the FK of the move's final joint vector
    let targets = meta["targets"].as_array().unwrap();
    assert_eq!(targets.len(), 9);
    let last = soave_robot::tool_pose(motion.model(), motion.targets()[9]).unwrap();
    let p = &targets[8]["position"];
    for k in 0..3 {
        assert!((p[k].as_f64().unwrap() - last.translation.vector[k]).abs() < 1e-12);
    }
    // the binding joint of every move uses at most 100 % (+ tolerance) of its limits
    for row in meta["moves"].as_array().unwrap() {
        for key in ["use_velocity", "use_acceleration"] {
            for u in row[key].as_array().unwrap() {
                assert!(u.as_f64().unwrap() <= 1.0 + 1e-6, "{key} {u}");
            }
        }
    }
    let rows = meta["moves"].as_array().unwrap();
    assert!(rows.iter().any(|r| r["binding"].is_u64()));
    assert!(meta["summary"]["limits_held"].as_bool().unwrap());
    // nothing that reaches out of the page
    for needle in ["http://", "https://", "src=\"", "href=\"http"] {
        let hits = page.matches(needle).count();
        // three.js and uPlot mention URLs in strings (docs, error messages), never in markup
        if needle.starts_with("src") || needle.starts_with("href") {
            assert_eq!(hits, 0, "{needle}");
        }
    }
}

#[test]
fn samples_of_the_wrong_size_are_refused_by_name() {
    let robot = soave_robot::builtin("ur5e").unwrap();
    let s = soave_report::Samples {
        dof: 6,
        time: vec![0.0, 0.1],
        q: vec![0.0; 12],
        qd: vec![0.0; 12],
        qdd: vec![0.0; 11],
        jerk: None,
        tcp: None,
    };
    let e = Report::new(&robot, s.clone()).unwrap_err().to_string();
    assert!(e.contains("samples.qdd") && e.contains("11"), "{e}");
    let mut bad = s.clone();
    bad.qdd = vec![0.0; 12];
    bad.q[7] = f64::NAN;
    let e = Report::new(&robot, bad).unwrap_err().to_string();
    assert!(e.contains("samples.q") && e.contains("sample 1"), "{e}");
    let mut back = s;
    back.qdd = vec![0.0; 12];
    back.time = vec![0.1, 0.0];
    let e = Report::new(&robot, back).unwrap_err().to_string();
    assert!(e.contains("samples.time") && e.contains("decreases"), "{e}");
}

#[test]
fn run_folder_is_read_back() {
    let motion = ten_moves();
    let dir = tempfile::tempdir().unwrap();
    write_run_dir(&motion, dir.path());
    let r = load_run_dir(dir.path(), &RunDirOptions::default()).unwrap();
    assert_eq!(r.moves.len(), 9);
    assert_eq!(r.samples.len(), motion.sample(0.002).unwrap().time.len());
    assert_eq!(r.moves[0].target.as_deref(), Some("pnt0000p"));
    assert_eq!(r.moves[0].line, Some(10));
    // the blends are found again from the overlapping move events
    assert_eq!(r.blends.len(), motion.blends().len());
    for (a, b) in r.blends.iter().zip(motion.blends()) {
        assert!((a.start - b.start).abs() < 1e-9 && (a.end - b.end).abs() < 1e-9);
    }
    assert!(r.source.as_ref().unwrap().text.starts_with("-- line 1\n"));
    assert_eq!(r.events.len(), 9 + 2 + 2);
    assert!(r
        .events
        .iter()
        .any(|e| e.kind == "output" && e.label == "$DOUT[3] = ON"));
    let out = dir.path().join("report.html");
    r.write_html(&out, &WriteOptions::default()).unwrap();
    let meta = meta_of(&std::fs::read_to_string(out).unwrap());
    assert_eq!(meta["moves"].as_array().unwrap().len(), 9);
    // a robot that is not built in, without a URDF, is an error that says what to give
    std::fs::write(dir.path().join("summary.json"), r#"{"robot": "kr16"}"#).unwrap();
    let e = load_run_dir(dir.path(), &RunDirOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("kr16") && e.contains("URDF"), "{e}");
}

#[test]
fn urdf_visuals_ride_on_their_bodies_and_missing_meshes_are_named() {
    let dir =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/python/data/meshed_arm");
    let text = std::fs::read_to_string(dir.join("arm.urdf")).unwrap();
    let model = soave_robot::Model::from_urdf_str(&text, None).unwrap();
    assert_eq!(model.dof(), 3);
    let (d, notes) = soave_report::RobotDrawing::from_urdf(&model, &text, Some(&dir)).unwrap();
    assert!(notes.is_empty(), "{notes:?}");
    // base (root), shoulder (joint 0), upper arm (1), forearm (2), tool (fixed below 2)
    let mut bodies: Vec<i64> = d.visuals.iter().map(|v| v.body).collect();
    bodies.sort_unstable();
    assert_eq!(bodies, [-1, 0, 1, 2, 2]);
    // package://meshed_arm/meshes/upper_arm.stl and meshes/forearm.dae, both found
    assert_eq!(d.meshes.len(), 2);
    assert_eq!(d.meshes[0].bytes.len(), 84 + 12 * 50);
    assert!(String::from_utf8_lossy(&d.meshes[1].bytes).contains("<COLLADA"));
    // the tool box sits 0.25 m along z of the forearm's frame; the base cylinder 0.05 m up
    let tool = d
        .visuals
        .iter()
        .find(|v| matches!(v.geometry, soave_report::Geometry::Box { .. }))
        .unwrap();
    assert!((tool.origin[2] - 0.25).abs() < 1e-12 && tool.origin[0].abs() < 1e-12);
    let base = d.visuals.iter().find(|v| v.body == -1).unwrap();
    assert!((base.origin[2] - 0.05).abs() < 1e-12);
    assert_eq!(base.color, Some([0.6, 0.62, 0.66, 1.0]));

    // a mesh that is not there: a note naming it, and the body drawn from the kinematics
    let moved = text.replace("meshes/forearm.dae", "meshes/nothere.dae");
    let (d, notes) = soave_report::RobotDrawing::from_urdf(&model, &moved, Some(&dir)).unwrap();
    assert_eq!(d.visuals.len(), 4);
    assert_eq!(notes.len(), 1);
    assert!(
        notes[0].contains("nothere.dae") && notes[0].contains("not found"),
        "{}",
        notes[0]
    );
}
