//! `sph stability`.

use crate::common::{case_folder, check_threads, cores, fail, scheme_names, Stop};
use crate::run;
use clap::Args;
use sph_compare::stability::{grid, write, Sweep};
use sph_compare::{run_all, Case};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `sph stability`.
#[derive(Args)]
pub struct StabilityArgs {
    /// A case folder of `validation/` or a path to a folder holding `scene.ron`.
    pub case: String,
    /// Schemes (default: every preset that applies).
    #[arg(long, value_delimiter = ',')]
    pub schemes: Vec<String>,
    /// Sweeps among delta, mach, courant, dt, long (default: all).
    #[arg(long, value_delimiter = ',')]
    pub sweeps: Vec<String>,
    /// Particle spacing (default: the coarsest of the case's quick ladder).
    #[arg(long)]
    pub dx: Option<f64>,
    /// The case's quick end time (where it has one).
    #[arg(long)]
    pub quick: bool,
    /// End time of the base runs.
    #[arg(long)]
    pub t_end: Option<f64>,
    /// Override a field of every run. Repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Runs at the same time (default: the number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Output folder (default: out/stability/<case>/).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// `sph stability`: exit 0 when the sweep completed (blow-ups are its results), 2
/// on bad input, 130 when interrupted.
pub fn stability(a: StabilityArgs) -> ExitCode {
    if let Err(e) = check_threads("--jobs", a.jobs) {
        return fail(e);
    }
    let Some(folder) = case_folder(&a.case) else {
        return fail(format!("no case `{}`", a.case));
    };
    let scene_file = folder.join("scene.ron");
    let (scene0, _) = match run::load(&scene_file, "plain-wcsph", &a.set, a.t_end) {
        Ok(x) => x,
        Err(errs) => {
            return fail(
                errs.iter()
                    .map(|e| e.to_string())
                    .collect::<Vec<_>>()
                    .join("\n"),
            )
        }
    };
    let case = match Case::new(&folder, &scene0) {
        Ok(c) => c,
        Err(e) => return fail(e),
    };
    let mut sweeps = Vec::new();
    for s in &a.sweeps {
        match Sweep::parse(s) {
            Some(w) => sweeps.push(w),
            None => {
                return fail(format!(
                    "--sweeps: `{s}`: expected delta, mach, courant, dt or long"
                ))
            }
        }
    }
    if sweeps.is_empty() {
        sweeps = Sweep::ALL.to_vec();
    }
    let dx =
        a.dx.unwrap_or_else(|| case.ladder(scene0.dx, true).into_iter().fold(0.0, f64::max));
    let t_end = a.t_end.or(if a.quick { case.quick_t_end() } else { None });
    let (names, explicit) = scheme_names(&a.schemes);
    let mut base = Vec::new();
    for name in &names {
        let mut set = a.set.clone();
        set.push(format!("dx={dx:?}"));
        match run::load(&scene_file, name, &set, t_end) {
            Ok((scene, scheme)) => base.push((name.clone(), scene, scheme)),
            Err(errs) if explicit => {
                return fail(
                    errs.iter()
                        .map(|e| e.to_string())
                        .collect::<Vec<_>>()
                        .join("\n"),
                )
            }
            Err(errs) => eprintln!(
                "{name} does not apply: {}",
                errs.first().map(|e| e.to_string()).unwrap_or_default()
            ),
        }
    }
    let (jobs, points) = grid(&sweeps, &base);
    if jobs.is_empty() {
        return fail("no run to do");
    }
    let cores = cores();
    let parallel = a.jobs.unwrap_or(cores).clamp(1, jobs.len());
    let threads = (cores / parallel).max(1);
    let stop = Stop::on_signals();
    eprintln!(
        "{}: {} runs at dx = {dx}, {parallel} at a time",
        case.name,
        jobs.len()
    );
    let rows = run_all(&case, &jobs, parallel, threads, stop.flag.clone(), !a.quiet);
    let out = a
        .out
        .unwrap_or_else(|| PathBuf::from(format!("out/stability/{}", case.name)));
    match write(&out, &case.name, &points, &jobs, &rows) {
        Ok(files) => {
            if let Ok(md) = std::fs::read_to_string(out.join("report.md")) {
                crate::say!("{md}");
            }
            for f in files {
                crate::say!("wrote {}", f.display());
            }
        }
        Err(e) => return fail(e),
    }
    stop.finished()
}
