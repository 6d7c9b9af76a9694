//! `soave view DIR` on a `soave run` folder written from a planned soave-motion program.

#[path = "../../report/tests/fixture/mod.rs"]
mod fixture;

use std::process::Command;

fn meta_of(page: &str) -> serde_json::Value {
    let a = page.find("id=\"soave-meta\">").unwrap() + "id=\"soave-meta\">".len();
    let b = a + page[a..].find("</script>").unwrap();
    serde_json::from_str(&page[a..b]).unwrap()
}

#[test]
fn view_writes_the_report_of_a_run_folder() {
    let d = std::env::temp_dir().join(format!("soave-cli-view-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let motion = fixture::ten_moves();
    fixture::write_run_dir(&motion, &d);
    let o = Command::new(env!("CARGO_BIN_EXE_soave"))
        .arg("view")
        .arg(&d)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    // piped: no progress bar on stderr
    assert!(err.trim().is_empty(), "{err}");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("report.html") && out.contains("9 moves"),
        "{out}"
    );
    let page = std::fs::read_to_string(d.join("report.html")).unwrap();
    let meta = meta_of(&page);
    assert_eq!(meta["moves"].as_array().unwrap().len(), 9);
    assert_eq!(meta["robot"]["name"], "puma560");
    assert_eq!(meta["source"]["text"].as_str().unwrap().lines().count(), 31);
    assert!((meta["summary"]["cycle_time"].as_f64().unwrap() - motion.duration()).abs() < 1e-12);

    // another robot than the run's: the trajectory's columns must match its joints
    std::fs::write(d.join("summary.json"), r#"{"robot": "puma560"}"#).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_soave"))
        .args(["view", d.to_str().unwrap(), "--robot", "nosuch", "--out"])
        .arg(d.join("x.html"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("nosuch") && err.contains("puma560"), "{err}");

    // a folder without the files names the one that is missing
    let empty = d.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_soave"))
        .arg("view")
        .arg(&empty)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("summary.json"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn run_with_report_writes_the_page_of_the_lecture_program() {
    let d = std::env::temp_dir().join(format!("soave-cli-run-report-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let o = Command::new(env!("CARGO_BIN_EXE_soave"))
        .current_dir(&root)
        .args(["run", "examples/pezzo.pdl", "--report", "--out"])
        .arg(&d)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(err.contains("report.html"), "{err}");
    let page = std::fs::read_to_string(d.join("report.html")).unwrap();
    let meta = meta_of(&page);
    let timeline: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("timeline.json")).unwrap()).unwrap();
    let moves: Vec<&serde_json::Value> = timeline
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["kind"] == "move")
        .collect();
    let rows = meta["moves"].as_array().unwrap();
    assert_eq!(rows.len(), moves.len());
    for (row, ev) in rows.iter().zip(&moves) {
        assert_eq!(row["target"], ev["target"]);
        assert_eq!(row["line"], ev["line"]);
    }
    let source = std::fs::read_to_string(root.join("examples/pezzo.pdl")).unwrap();
    assert_eq!(meta["source"]["text"].as_str(), Some(source.as_str()));
    assert_eq!(
        meta["events"].as_array().unwrap().len(),
        timeline.as_array().unwrap().len()
    );
    let _ = std::fs::remove_dir_all(&d);
}
