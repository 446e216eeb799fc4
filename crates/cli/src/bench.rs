//! `sph bench`.

use crate::run::load;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `sph bench`.
#[derive(Args)]
pub struct BenchArgs {
    /// Scene to time (default: the dam break at dx = 0.01, about 21 000 fluid particles).
    #[arg(default_value = "validation/dambreak/scene.ron")]
    pub scene: PathBuf,
    /// Scheme preset or file.
    #[arg(long, default_value = "plain-wcsph")]
    pub scheme: String,
    /// Overrides, as for `sph run` (default: `dx=0.01` for the default scene).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Thread counts to time (default: 1 and all cores).
    #[arg(long, value_delimiter = ',')]
    pub threads: Vec<usize>,
    /// Timed steps.
    #[arg(long, default_value_t = 200)]
    pub steps: usize,
    /// Simulated warm-up time before timing, so that the flow and its neighbour-list
    /// rebuild rate are developed (0.2 s: the dam-break surge is under way).
    #[arg(long, default_value_t = 0.2)]
    pub warmup: f64,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs the benchmark.
pub fn bench(a: BenchArgs) -> ExitCode {
    let mut set = a.set.clone();
    if set.is_empty() && a.scene == *"validation/dambreak/scene.ron" {
        set.push("dx=0.01".into());
    }
    let (scene, scheme) = match load(&a.scene, &a.scheme, &set, None) {
        Ok(x) => x,
        Err(errs) => {
            for e in errs {
                eprintln!("error: {e}");
            }
            return ExitCode::from(2);
        }
    };
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut threads = a.threads.clone();
    if threads.is_empty() {
        threads = if cores > 1 { vec![1, cores] } else { vec![1] };
    }
    let rows = match sph_solver::bench_scene(&scene, &scheme, a.warmup, a.steps, &threads) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    if a.json {
        let v: Vec<_> = rows
            .iter()
            .map(|(t, r)| serde_json::json!({"scene": scene.name, "scheme": scheme.name, "threads": t, "result": r}))
            .collect();
        println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    } else {
        println!(
            "scene {} with {}: {} particles ({} fluid)",
            scene.name, scheme.name, rows[0].1.particles, rows[0].1.fluid_particles
        );
        println!(
            "timed {} steps from t = {} s (warm-up), {} neighbour-list builds, {:.1} list entries per particle",
            a.steps, a.warmup, rows[0].1.neighbour_builds, rows[0].1.mean_list_entries
        );
        println!("threads  M particle-steps/s  RHS/s    neighbours  walls   renorm  pairs (s)");
        for (t, r) in &rows {
            println!(
                "{t:>7}  {:>18.3}  {:>7.1}  {:>10.3}  {:>6.3}  {:>6.3}  {:>6.3}",
                r.particle_steps_per_second / 1e6,
                r.rhs_evaluations_per_second,
                r.neighbours_seconds,
                r.walls_seconds,
                r.renormalisation_seconds,
                r.pairs_seconds
            );
        }
        if rows.len() > 1 {
            let (t1, r1) = &rows[0];
            let (tn, rn) = &rows[rows.len() - 1];
            let eff = rn.particle_steps_per_second
                / r1.particle_steps_per_second
                / (*tn as f64 / *t1 as f64);
            println!(
                "parallel efficiency {t1} → {tn} threads: {:.0} %",
                100.0 * eff
            );
        }
    }
    ExitCode::SUCCESS
}
