//! Two fluid particles at one position, a pair collapsed in spray that a run can
//! reach by round-off (the dam break with `delta-plus-acoustic-damper`, its step
//! scaled by 0.9999998, went non-finite at t = 1.66 s this way), give finite rates
//! with every preset: a pair term whose formula divides by |r_ij| takes its limit,
//! zero, at r_ij = 0 (∇W_ij = 0 there).

use crate::common::{developed_case, root};
use glam::DVec2;
use sph_core::{EvalMode, Kind, System};

/// The fluid particle nearest to `at`, other than `not`.
fn nearest(sim: &crate::common::CaseSim, at: DVec2, not: Option<usize>) -> usize {
    (0..sim.len())
        .filter(|&k| sim.kind[k] == Kind::Fluid && Some(k) != not)
        .min_by(|&a, &b| {
            let (da, db) = (sim.state.x[a] - at, sim.state.x[b] - at);
            da.length().total_cmp(&db.length())
        })
        .expect("fluid particles")
}

#[test]
fn coincident_particles_give_finite_rates_with_every_preset() {
    let mut presets: Vec<String> = std::fs::read_dir(root().join("schemes"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    presets.sort();
    assert!(presets.len() >= 20, "presets found: {presets:?}");
    let set = [("dx".to_string(), "0.05".to_string())];
    for preset in &presets {
        let mut sim = developed_case("dambreak", &set, preset, 5);
        // Inside the column: j moved onto its neighbour i, with another velocity.
        let i = nearest(&sim, DVec2::new(0.5, 1.0), None);
        let j = nearest(&sim, sim.state.x[i], Some(i));
        sim.state.x[j] = sim.state.x[i];
        sim.state.u[j] = sim.state.u[i] + DVec2::new(0.3, -0.2);
        sim.state_changed();
        sim.begin_step();
        for mode in [EvalMode::Combined, EvalMode::Split, EvalMode::StandardOnly] {
            sim.evaluate(mode);
            for (k, r) in sim.rates().iter().enumerate() {
                if sim.kind[k] != Kind::Fluid {
                    continue;
                }
                let finite = [r.q, r.d].iter().all(|q| {
                    q.dx.is_finite()
                        && q.du.is_finite()
                        && q.drho.is_finite()
                        && q.dp.is_finite()
                        && q.dm.is_finite()
                });
                assert!(finite, "{preset} {mode:?}: particle {k} has rates {r:?}");
            }
        }
    }
}
