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
/// `packages` (pip specifiers), created and installed on first use.
pub fn python_with(name: &str, packages: &[&str]) -> PathBuf {
    let venv = std::env::temp_dir().join(format!("sph-test-python-{name}"));
    let python = venv.join("bin/python");
    // Written once the packages are in: a folder left by an interrupted
    // install is made again.
    let installed = venv.join("sph-test-installed");
    if !installed.is_file() {
        let st = Command::new("python3")
            .arg("-m")
            .arg("venv")
            .arg(&venv)
            .status();
        assert!(st.is_ok_and(|s| s.success()), "python3 -m venv");
        let st = Command::new(venv.join("bin/pip"))
            .args(["install", "--quiet"])
            .args(packages)
            .status()
            .unwrap();
        assert!(st.success(), "pip install {packages:?}");
        std::fs::write(&installed, packages.join("\n")).unwrap();
    }
    python
}
