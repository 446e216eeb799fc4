//! `sph validate`.

use crate::common::{case_folder, check_threads, config_errors, cores, fail, Stop};
use crate::run;
use clap::Args;
use sph_compare::validate::{judge, verdict_table, Check, ValidateSpec, Verdict};
use sph_compare::{run_cases, Case, Job, RunRow};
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

/// One case of the set: its checks, the runs they judge (one per distinct
/// scheme and overrides) and the jobs of those runs.
struct Plan {
    name: String,
    case: Case,
    checks: Vec<Check>,
    keys: Vec<(String, Vec<String>)>,
    jobs: Vec<Job>,
}

impl Plan {
    /// The spacing of the case's runs (every job of a plan has its level's).
    fn case_dx(&self) -> f64 {
        self.jobs.first().map_or(0.0, |j| j.scene.dx)
    }
}

/// Reads the case `name`'s `validate.ron` and scene and builds its jobs at the
/// quick or full level; `None` when no check applies.
fn plan(name: &str, quick: bool) -> Result<Option<Plan>, ExitCode> {
    let Some(folder) = case_folder(name) else {
        return Err(fail(format!("no case `{name}` under validation/")));
    };
    let file = folder.join("validate.ron");
    let label = file.display().to_string();
    let spec: ValidateSpec = match std::fs::read_to_string(&file) {
        Ok(text) => sph_scene::parse_ron(&label, &text).map_err(|e| config_errors(vec![e]))?,
        Err(e) => return Err(fail(format!("{label}: {e}"))),
    };
    let level = if quick { &spec.quick } else { &spec.full };
    let scene_file = folder.join("scene.ron");
    let checks: Vec<Check> = spec
        .checks
        .into_iter()
        .filter(|c| c.applies(quick))
        .collect();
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
        let (scene, spec, source) =
            run::load_with_source(&scene_file, scheme, &set, level.t_end).map_err(config_errors)?;
        jobs.push(Job {
            scheme_name: scheme.clone(),
            scheme: spec,
            scene,
            source,
        });
    }
    let Some(first) = jobs.first() else {
        return Ok(None);
    };
    let case = Case::new(&folder, &first.scene).map_err(fail)?;
    Ok(Some(Plan {
        name: name.to_string(),
        case,
        checks,
        keys,
        jobs,
    }))
}

/// `sph validate`: exit 0 when every check passes, 1 when one fails, 2 on bad
/// input, 130 when interrupted. Every case is read before the first run starts;
/// the runs of all cases then share the cores, longest first.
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
    let mut plans = Vec::new();
    for name in &names {
        match plan(name, a.quick) {
            Ok(Some(p)) => plans.push(p),
            Ok(None) => {}
            Err(code) => return code,
        }
    }
    let stop = Stop::on_signals();
    let grid: Vec<(&Case, &Job)> = plans
        .iter()
        .flat_map(|p| p.jobs.iter().map(move |j| (&p.case, j)))
        .collect();
    for p in &plans {
        eprintln!("{}: {} runs at dx = {}", p.name, p.jobs.len(), p.case_dx());
    }
    let cores = cores();
    let parallel = a.jobs.unwrap_or(cores).clamp(1, grid.len().max(1));
    let threads = (cores / parallel).max(1);
    let mut rows =
        run_cases(&grid, parallel, threads, stop.flag.clone(), !a.quiet, None).into_iter();
    let mut verdicts: Vec<Verdict> = Vec::new();
    for p in &plans {
        let case_rows: Vec<RunRow> = rows.by_ref().take(p.jobs.len()).collect();
        for c in &p.checks {
            if let Some(row) = p
                .keys
                .iter()
                .position(|k| *k == c.run_key())
                .and_then(|k| case_rows.get(k))
            {
                verdicts.push(judge(&p.name, c, row));
            }
        }
    }
    report(&verdicts, a.out, &stop)
}

/// Prints and writes the verdicts (`report.md`, `verdicts.json`) and gives the
/// exit code.
fn report(verdicts: &[Verdict], out: Option<PathBuf>, stop: &Stop) -> ExitCode {
    let table = verdict_table(verdicts);
    crate::say!("{table}");
    let out = out.unwrap_or_else(|| PathBuf::from("out/validate"));
    let written = std::fs::create_dir_all(&out)
        .and_then(|_| sph_io::write_atomic(&out.join("report.md"), table.as_bytes()))
        .and_then(|_| {
            let json = serde_json::to_string_pretty(verdicts).unwrap_or_default();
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
