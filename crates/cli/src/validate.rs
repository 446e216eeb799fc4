//! `sph validate`.

use crate::common::{case_folder, check_threads, config_errors, cores, fail, Stop};
use crate::run;
use clap::Args;
use sph_compare::validate::{judge, verdict_table, ValidateSpec, Verdict};
use sph_compare::{run_all, Case, Job};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `sph validate`.
#[derive(Args)]
pub struct ValidateArgs {
    /// Cases (folders of `validation/` with a `validate.ron`; default: all of them).
    pub cases: Vec<String>,
    /// The quick set (what CI runs).
    #[arg(long)]
    pub quick: bool,
    /// Runs at the same time (default: the number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Output folder for verdicts.json and report.md (default: out/validate/).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// The cases of `validation/` that have a `validate.ron`, by name.
fn all_cases() -> Vec<String> {
    let mut names: Vec<String> = [
        "validation".into(),
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../validation"),
    ]
    .iter()
    .find(|d| d.is_dir())
    .and_then(|d| std::fs::read_dir(d).ok())
    .into_iter()
    .flatten()
    .filter_map(|e| e.ok())
    .filter(|e| e.path().join("validate.ron").is_file())
    .map(|e| e.file_name().to_string_lossy().to_string())
    .collect();
    names.sort();
    names
}

/// `sph validate`: exit 0 when every check passes, 1 when one fails, 2 on bad
/// input, 130 when interrupted.
pub fn validate(a: ValidateArgs) -> ExitCode {
    if let Err(e) = check_threads("--jobs", a.jobs) {
        return fail(e);
    }
    let names = if a.cases.is_empty() {
        all_cases()
    } else {
        a.cases.clone()
    };
    if names.is_empty() {
        return fail("no case with a validate.ron under validation/");
    }
    let stop = Stop::on_signals();
    let cores = cores();
    let mut verdicts: Vec<Verdict> = Vec::new();
    for name in &names {
        let Some(folder) = case_folder(name) else {
            return fail(format!("no case `{name}` under validation/"));
        };
        let file = folder.join("validate.ron");
        let label = file.display().to_string();
        let spec: ValidateSpec = match std::fs::read_to_string(&file) {
            Ok(text) => match sph_scene::parse_ron(&label, &text) {
                Ok(s) => s,
                Err(e) => return config_errors(vec![e]),
            },
            Err(e) => return fail(format!("{label}: {e}")),
        };
        let level = if a.quick { &spec.quick } else { &spec.full };
        let scene_file = folder.join("scene.ron");
        let checks: Vec<_> = spec.checks.iter().filter(|c| c.applies(a.quick)).collect();
        let mut keys: Vec<(String, Vec<String>)> = Vec::new();
        for c in &checks {
            if !keys.contains(&c.run_key()) {
                keys.push(c.run_key());
            }
        }
        let mut jobs = Vec::new();
        for (scheme, set) in &keys {
            let mut set = set.clone();
            set.push(format!("dx={:?}", level.dx));
            match run::load_with_source(&scene_file, scheme, &set, level.t_end) {
                Ok((scene, spec, source)) => jobs.push(Job {
                    scheme_name: scheme.clone(),
                    scheme: spec,
                    scene,
                    source,
                }),
                Err(errs) => return config_errors(errs),
            }
        }
        let Some(first) = jobs.first() else { continue };
        let case = match Case::new(&folder, &first.scene) {
            Ok(c) => c,
            Err(e) => return fail(e),
        };
        let parallel = a.jobs.unwrap_or(cores).clamp(1, jobs.len());
        let threads = (cores / parallel).max(1);
        eprintln!("{name}: {} runs at dx = {}", jobs.len(), level.dx);
        let rows = run_all(&case, &jobs, parallel, threads, stop.flag.clone(), !a.quiet);
        for c in &checks {
            if let Some(k) = keys.iter().position(|k| *k == c.run_key()) {
                verdicts.push(judge(name, c, &rows[k]));
            }
        }
        if stop.stopped() {
            break;
        }
    }
    let table = verdict_table(&verdicts);
    crate::say!("{table}");
    let out = a.out.unwrap_or_else(|| PathBuf::from("out/validate"));
    let written = std::fs::create_dir_all(&out)
        .and_then(|_| sph_io::write_atomic(&out.join("report.md"), table.as_bytes()))
        .and_then(|_| {
            let json = serde_json::to_string_pretty(&verdicts).unwrap_or_default();
            sph_io::write_atomic(&out.join("verdicts.json"), json.as_bytes())
        });
    if let Err(e) = written {
        eprintln!("error: writing {}: {e}", out.display());
    }
    let failed = verdicts.iter().filter(|v| !v.pass).count();
    crate::say!("{} checks, {failed} failed", verdicts.len());
    if stop.stopped() {
        stop.exit_code()
    } else if failed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
