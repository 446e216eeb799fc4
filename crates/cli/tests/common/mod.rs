//! What the CLI's test binaries share: the `sph` command run from the source
//! tree, a fresh temporary folder per test, and `summary.json` read back.
// Each test binary uses its own part of these.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// The source tree's root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The `sph` binary, run in the source tree's root.
pub fn sph() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_sph"));
    c.current_dir(root());
    c
}

/// An empty temporary folder for `name`, distinct per test process.
pub fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// `summary.json` of a run's output folder.
pub fn summary(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    serde_json::from_str(&text).expect("valid JSON")
}

/// The Python of a virtual environment under the temporary folder holding
/// `packages` (pip specifiers), created and installed on first use; a package
/// given as a local folder (`path[extras]`) is installed again whenever its
/// sources change.
pub fn python_with(name: &str, packages: &[&str]) -> PathBuf {
    let venv = std::env::temp_dir().join(format!("sph-test-python-{name}"));
    let python = venv.join("bin/python");
    let local: Vec<PathBuf> = packages
        .iter()
        .map(|p| PathBuf::from(p.split('[').next().unwrap_or(p)))
        .filter(|p| p.is_dir())
        .collect();
    let stamp = format!("{}\n{:x}", packages.join("\n"), sources_hash(&local));
    // Written once the packages are in: a folder left by an interrupted
    // install is made again.
    let installed = venv.join("sph-test-installed");
    let done = std::fs::read_to_string(&installed).ok();
    if done.as_deref() != Some(stamp.as_str()) {
        if done.is_none() {
            let st = Command::new("python3")
                .arg("-m")
                .arg("venv")
                .arg(&venv)
                .status();
            assert!(st.is_ok_and(|s| s.success()), "python3 -m venv");
        }
        let st = Command::new(venv.join("bin/pip"))
            .args(["install", "--quiet"])
            .args(packages)
            .status()
            .unwrap();
        assert!(st.success(), "pip install {packages:?}");
        if !local.is_empty() {
            let st = Command::new(venv.join("bin/pip"))
                .args(["install", "--quiet", "--force-reinstall", "--no-deps"])
                .args(&local)
                .status()
                .unwrap();
            assert!(st.success(), "pip install {local:?}");
        }
        std::fs::write(&installed, stamp).unwrap();
    }
    python
}

/// A hash of the Python sources and `pyproject.toml` files under `dirs`.
fn sources_hash(dirs: &[PathBuf]) -> u64 {
    use std::hash::{Hash, Hasher};
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries.flatten() {
            let p = e.path();
            let name = e.file_name().to_string_lossy().to_string();
            if p.is_dir() && name != "build" && !name.ends_with(".egg-info") {
                walk(&p, out);
            } else if name.ends_with(".py") || name == "pyproject.toml" {
                out.push(p);
            }
        }
    }
    let mut files = Vec::new();
    for d in dirs {
        walk(d, &mut files);
    }
    files.sort();
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for f in files {
        f.hash(&mut h);
        std::fs::read(&f).unwrap_or_default().hash(&mut h);
    }
    h.finish()
}
