//! Per-term cost by knock-out: the fused pair pass evaluates every term of a pair
//! in one loop, so a term's cost cannot be clocked inside it. Instead the scheme
//! is timed whole and once without each of its optional terms (with the pre-passes
//! only that term needs), from the same initial state and for the same number of
//! steps; the term's share is 1 − t_without / t_whole per step.

use crate::bench_scene;
use sph_scene::{Scene, SchemeSpec};
use sph_solver::metrics::median;
use std::collections::BTreeMap;

/// Seconds per step of `scheme` on `scene`, timed over `steps` steps from t = 0 on
/// `threads` threads.
fn seconds_per_step(
    scene: &Scene,
    scheme: &SchemeSpec,
    steps: usize,
    threads: usize,
) -> Result<f64, String> {
    let r = bench_scene(scene, scheme, 0.0, steps, &[threads])?;
    Ok(r.first()
        .map_or(f64::INFINITY, |(_, r)| r.seconds / r.steps.max(1) as f64))
}

/// The share of a step's cost due to each optional term of `scheme` (keyed by the
/// scheme field: `density_diffusion`, `shifting`, `riemann`, ...), measured by
/// knock-out. Every variant is timed over the same steps (as many as take the
/// whole scheme about `min_seconds`, at least 3), in `rounds` rounds of whole
/// scheme then each knock-out; a term's share is 1 − the median over the rounds
/// of t_without / t_whole. Each ratio is taken between timings seconds apart, so
/// that the slow drifts of a shared machine's speed (±30 % between identical runs
/// on a small virtual machine) cancel, and the median drops the rounds that a
/// burst of load spoiled. Shares are as measured: a term cheaper than the noise
/// may come out slightly negative. The rest of the step (pressure, continuity,
/// physical viscosity, walls, neighbour search) is `1 − Σ shares` to within it.
pub fn term_costs(
    scene: &Scene,
    scheme: &SchemeSpec,
    min_seconds: f64,
    rounds: usize,
    threads: usize,
) -> Result<BTreeMap<String, f64>, String> {
    let guess = seconds_per_step(scene, scheme, 3, threads)?;
    let steps = (min_seconds / guess).ceil().clamp(3.0, 10_000.0) as usize;
    let variants = scheme.knockouts();
    // A knock-out the solver refuses (a term another one requires) has no share.
    let mut ratios: Vec<Option<Vec<f64>>> = vec![Some(Vec::new()); variants.len()];
    for _ in 0..rounds.max(1) {
        let whole = seconds_per_step(scene, scheme, steps, threads)?;
        for ((_, spec), r) in variants.iter().zip(ratios.iter_mut()) {
            if let Some(v) = r {
                match seconds_per_step(scene, spec, steps, threads) {
                    Ok(t) => v.push(t / whole),
                    Err(_) => *r = None,
                }
            }
        }
    }
    Ok(variants
        .iter()
        .zip(ratios)
        .filter_map(|((name, _), r)| r.map(|r| (name.to_string(), 1.0 - median(r))))
        .collect())
}
