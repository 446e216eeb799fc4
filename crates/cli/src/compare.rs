//! `sph compare`.

use crate::common::{case_folder, check_threads, config_errors, cores, fail, scheme_names, Stop};
use crate::run;
use clap::Args;
use sph_compare::{run_all_kept, Case, Job};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `sph compare`.
#[derive(Args)]
pub struct CompareArgs {
    /// A case folder of `validation/` (`dambreak`, `taylor-green`, ...) or a path to
    /// a folder holding `scene.ron`.
    pub case: String,
    /// Schemes to compare, comma-separated presets or scheme files (default: every
    /// preset that applies to the case).
    #[arg(long, value_delimiter = ',')]
    pub schemes: Vec<String>,
    /// Particle spacings, comma-separated (default: the case's ladder).
    #[arg(long, value_delimiter = ',')]
    pub resolutions: Vec<f64>,
    /// The case's fast ladder (and a shorter end time where the case allows).
    #[arg(long)]
    pub quick: bool,
    /// End time of every run (overrides the scene's and the quick one).
    #[arg(long)]
    pub t_end: Option<f64>,
    /// Also draw each curve plot with every scheme in one axes, a colour per
    /// scheme (`NAME_overlay.png`; `NAME.png` is one panel per scheme beyond six).
    #[arg(long)]
    pub overlay: bool,
    /// Override a field of every run, as `sph run --set`. Repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Runs at the same time (default: the number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Threads per run (default: cores / jobs, at least 1).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Output folder (default: out/compare/<case>/).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Go on with an interrupted comparison into the same output folder: the
    /// runs that finished are kept, the interrupted ones go on from their
    /// checkpoints (the same arguments give the same runs; a run whose scene or
    /// scheme changed starts again).
    #[arg(long)]
    pub resume: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// `sph compare`: exit 0 when the comparison completed (runs that blew up are rows
/// of it), 2 on bad input, 130 when interrupted.
pub fn compare(a: CompareArgs) -> ExitCode {
    if let Err(e) =
        check_threads("--threads", a.threads).and_then(|_| check_threads("--jobs", a.jobs))
    {
        return fail(e);
    }
    let Some(folder) = case_folder(&a.case) else {
        return fail(format!(
            "no case `{}`: expected a folder of validation/ with a scene.ron, or a path to one",
            a.case
        ));
    };
    let scene_file = folder.join("scene.ron");
    let (names, explicit) = scheme_names(&a.schemes);
    // The case as written, for its ladder and reference, loaded with the first
    // scheme of the comparison (a `--set` of a scheme field applies to that
    // scheme, not to one the comparison does not run).
    let (scene0, _) = match run::load(&scene_file, &names[0], &a.set, a.t_end) {
        Ok(x) => x,
        Err(errs) => return config_errors(errs),
    };
    let case = match Case::new(&folder, &scene0) {
        Ok(c) => c,
        Err(e) => return fail(e),
    };
    let ladder = if a.resolutions.is_empty() {
        case.ladder(scene0.dx, a.quick)
    } else {
        a.resolutions.clone()
    };
    if let Some(bad) = ladder.iter().find(|d| !(d.is_finite() && **d > 0.0)) {
        return fail(format!("--resolutions: {bad} is not a positive spacing"));
    }
    let t_end = a.t_end.or(if a.quick { case.quick_t_end() } else { None });
    // Every (resolution, scheme) is validated before anything runs; the finest
    // resolutions first, so that the longest runs do not finish last alone.
    let mut fine_first = ladder.clone();
    fine_first.sort_by(|x, y| x.total_cmp(y));
    let mut jobs = Vec::new();
    for dx in &fine_first {
        for name in &names {
            let mut set = a.set.clone();
            set.push(format!("dx={dx:?}"));
            match run::load_with_source(&scene_file, name, &set, t_end) {
                Ok((scene, scheme, source)) => jobs.push(Job {
                    scheme_name: name.clone(),
                    scheme,
                    scene,
                    source,
                }),
                Err(errs) if explicit => return config_errors(errs),
                Err(errs) => eprintln!(
                    "{name} does not apply to {} at dx = {dx}: {}",
                    case.name,
                    errs.first().map(|e| e.to_string()).unwrap_or_default()
                ),
            }
        }
    }
    if jobs.is_empty() {
        return fail("no run to do");
    }
    let cores = cores();
    let parallel = a.jobs.unwrap_or(cores).clamp(1, jobs.len());
    let threads = a.threads.unwrap_or((cores / parallel).max(1));
    let stop = Stop::on_signals();
    eprintln!(
        "{}: {} runs ({} schemes × dx [{}]), {parallel} at a time, {threads} thread(s) each",
        case.name,
        jobs.len(),
        names.len(),
        ladder
            .iter()
            .map(|d| sph_compare::report::Dx(*d).to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("out/compare/{}", case.name)));
    // Each run's checkpoints and finished row: kept for `--resume`, else cleared.
    let runs = out.join("runs");
    if !a.resume {
        let _ = std::fs::remove_dir_all(&runs);
    }
    let mut rows = run_all_kept(
        &case,
        &jobs,
        parallel,
        threads,
        stop.flag.clone(),
        !a.quiet,
        Some(&runs),
    );
    if stop.stopped() {
        eprintln!(
            "interrupted: the same command with --resume goes on from each run's checkpoint ({})",
            runs.display()
        );
    }
    sph_compare::time_terms(&jobs, &mut rows, cores, &stop.flag, !a.quiet);
    // The table: coarse to fine, schemes in the order asked for.
    let order = |n: &str| names.iter().position(|m| m == n).unwrap_or(usize::MAX);
    rows.sort_by(|x, y| {
        y.dx.total_cmp(&x.dx)
            .then(order(&x.scheme).cmp(&order(&y.scheme)))
    });
    let (primary, _) = case.primary();
    crate::say!("{}", sph_compare::table(&rows, &primary));
    match sph_compare::write(
        &out,
        &case,
        &case.plots(&jobs[0].scene),
        &rows,
        a.quick,
        a.overlay,
    ) {
        Ok((files, warnings)) => {
            for w in warnings {
                eprintln!("warning: {w}");
            }
            for f in files {
                crate::say!("wrote {}", f.display());
            }
        }
        Err(e) => return fail(e),
    }
    stop.finished()
}
