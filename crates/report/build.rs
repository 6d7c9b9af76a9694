//! Bundles the report page (web/report: three.js, uPlot and the page's own sources) into
//! OUT_DIR/report.js and OUT_DIR/report.css, which the crate embeds.
//!
//! The bundle is never committed: it is built here, so that a change of the page or of a pinned
//! package reaches every build. The npm packages are installed with `npm ci` (the lockfile's
//! exact versions) into OUT_DIR, not into the source tree, so that each worktree and profile has
//! its own copy, a build writes nothing outside OUT_DIR, and `npm ci` runs again only when
//! package.json or package-lock.json change. Set SOAVE_REPORT_BUNDLE to a folder that holds a
//! report.js and report.css (from `npm run build` in web/report) to skip npm altogether.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let web = manifest.join("../../web/report");
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets it"));
    println!("cargo:rerun-if-env-changed=SOAVE_REPORT_BUNDLE");
    println!("cargo:rerun-if-env-changed=NPM");
    if let Some(dir) = std::env::var_os("SOAVE_REPORT_BUNDLE") {
        let dir = PathBuf::from(dir);
        for f in ["report.js", "report.css"] {
            let from = dir.join(f);
            println!("cargo:rerun-if-changed={}", from.display());
            fs::copy(&from, out.join(f)).unwrap_or_else(|e| {
                fail(&format!(
                    "SOAVE_REPORT_BUNDLE={}: cannot copy {f}: {e} (the folder must hold report.js and report.css from `npm run build` in web/report)",
                    dir.display()
                ))
            });
        }
        return;
    }
    for f in ["package.json", "package-lock.json", "build.mjs", "src"] {
        println!("cargo:rerun-if-changed={}", web.join(f).display());
    }
    let stage = out.join("web");
    fs::create_dir_all(stage.join("src")).unwrap_or_else(|e| fail(&format!("{e}")));
    for f in ["package.json", "package-lock.json", "build.mjs"] {
        copy(&web.join(f), &stage.join(f));
    }
    copy_dir(&web.join("src"), &stage.join("src"));

    // npm ci only when the lockfile differs from the one the installed packages came from.
    let lock = fs::read(web.join("package-lock.json")).unwrap_or_else(|e| fail(&format!("{e}")));
    let stamp = stage.join("node_modules/.soave-lock");
    if fs::read(&stamp).ok().as_deref() != Some(lock.as_slice()) {
        let npm = std::env::var("NPM").unwrap_or_else(|_| "npm".to_string());
        run(
            Command::new(&npm)
                .args([
                    "ci",
                    "--no-audit",
                    "--no-fund",
                    "--prefer-offline",
                    "--loglevel=error",
                ])
                .current_dir(&stage),
            &format!("{npm} ci"),
        );
        fs::write(&stamp, &lock).unwrap_or_else(|e| fail(&format!("{e}")));
    }
    run(
        Command::new("node")
            .arg("build.mjs")
            .arg(&out)
            .current_dir(&stage),
        "node build.mjs",
    );
    for f in ["report.js", "report.css"] {
        if !out.join(f).is_file() {
            fail(&format!("node build.mjs wrote no {f}"));
        }
    }
}

fn copy(from: &Path, to: &Path) {
    let bytes = fs::read(from).unwrap_or_else(|e| fail(&format!("{}: {e}", from.display())));
    // rewrite only what changed, so that esbuild and npm see stable files
    if fs::read(to).ok().as_deref() != Some(bytes.as_slice()) {
        fs::write(to, bytes).unwrap_or_else(|e| fail(&format!("{}: {e}", to.display())));
    }
}

fn copy_dir(from: &Path, to: &Path) {
    let entries = fs::read_dir(from).unwrap_or_else(|e| fail(&format!("{}: {e}", from.display())));
    for e in entries.flatten() {
        let p = e.path();
        let t = to.join(e.file_name());
        if p.is_dir() {
            fs::create_dir_all(&t).unwrap_or_else(|e| fail(&format!("{e}")));
            copy_dir(&p, &t);
        } else {
            copy(&p, &t);
        }
    }
}

fn run(cmd: &mut Command, what: &str) {
    match cmd.status() {
        Ok(s) if s.success() => {}
        Ok(s) => fail(&format!(
            "`{what}` failed ({s}); the report page is bundled from web/report with Node.js and npm (run `npm ci && npm run build` there to see why)"
        )),
        Err(e) => fail(&format!(
            "cannot run `{what}`: {e}. soave-report bundles its web page (web/report: three.js, uPlot) with Node.js 18+ and npm at build time; install them, or set SOAVE_REPORT_BUNDLE to a folder with report.js and report.css built elsewhere by `npm run build` in web/report"
        )),
    }
}

fn fail(msg: &str) -> ! {
    // a panic in a build script prints its message under "failed to run custom build command"
    eprintln!("error: {msg}");
    panic!("{msg}");
}
