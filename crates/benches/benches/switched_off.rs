//! A switched-off term costs nothing measurable: the preset term set (laminar
//! viscosity and central force switched off, artificial viscosity reached through
//! its enum slot) against a hand-written tuple of exactly the active terms, on the
//! same dam break (density diffusion is off too).
//!
//! `cargo bench -p sph-benches --bench switched_off`

use sph_core::{Shaped, System, D2};
use sph_integrators::{AnyIntegrator, Integrator, IntegratorKind};
use sph_kernels::{Kernel, WendlandC2};
use sph_solver::metrics::median;
use sph_solver::{setup, sim_config, standard_terms, Simulation};
use sph_terms::{CentralForce, Continuity, Gravity, MorrisViscosity};
use std::time::Instant;

fn time<T: Shaped<D2>>(sim: &mut Simulation<D2, WendlandC2, T>, steps: usize) -> f64 {
    let mut int = AnyIntegrator::new(IntegratorKind::Symplectic);
    let t0 = Instant::now();
    for _ in 0..steps {
        sim.begin_step();
        int.step(sim, 5e-5);
    }
    t0.elapsed().as_secs_f64() / steps as f64
}

fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("validation/dambreak/scene.ron")).unwrap();
    let (scene, _) = sph_scene::parse_scene("dambreak", &text, &[]).unwrap();
    let (scheme, _) = sph_scene::parse_scheme(
        "s",
        "Scheme(name: \"s\", description: \"\", artificial_viscosity: (alpha: 0.02))",
        &[],
    )
    .unwrap();
    let h = scene.h_over_dx * scene.dx;
    let preset = standard_terms::<D2>(&scene, &scheme);
    assert!(preset.central.is_none(), "the central-force slot is off");
    assert!(
        preset.laminar.is_none() && preset.diffusion.is_none(),
        "laminar viscosity and diffusion are off"
    );
    let Some(sph_solver::slots::NumericalViscosity::MonaghanGingold(av)) = preset.numerical else {
        panic!("the numerical viscosity is Monaghan–Gingold")
    };
    let g = Gravity::<D2> {
        g: setup::gravity_of::<D2>(&scene),
    };
    let bare = (Continuity, preset.pressure, av, g);
    // The same active terms plus two switched-off terms as `None`.
    let off: (Option<MorrisViscosity>, Option<CentralForce<D2>>) = (None, None);
    let with_off = (Continuity, preset.pressure, av, g, off.0, off.1);
    let k = WendlandC2::new(h, 2);
    let parts = setup::particles::<D2>(&scene, &scheme);
    let mut a = Simulation::new(parts.clone(), k, preset, sim_config(&scene, &scheme)).unwrap();
    let mut b = Simulation::new(parts.clone(), k, bare, sim_config(&scene, &scheme)).unwrap();
    let mut c = Simulation::new(parts, k, with_off, sim_config(&scene, &scheme)).unwrap();
    // Warm both into the flow.
    time(&mut a, 1500);
    time(&mut b, 1500);
    time(&mut c, 1500);
    // `ONLY=preset|bare`: run one variant (for instruction counts under callgrind,
    // which are stable where wall-clock times on a shared machine are not).
    if let Ok(which) = std::env::var("ONLY") {
        let t = match which.as_str() {
            "preset" => time(&mut a, 100),
            "off" => time(&mut c, 100),
            _ => time(&mut b, 100),
        };
        println!("{which}: {:.3} ms/step", 1e3 * t);
        return;
    }
    let (mut ta, mut tb, mut tc) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..15 {
        ta.push(time(&mut a, 200));
        tb.push(time(&mut b, 200));
        tc.push(time(&mut c, 200));
    }
    let (ma, mb, mc) = (median(ta), median(tb), median(tc));
    println!(
        "tuple of the active terms:            {:.3} ms/step",
        1e3 * mb
    );
    println!(
        "same + two switched-off terms (None): {:.3} ms/step  ratio {:.3}",
        1e3 * mc,
        mc / mb
    );
    println!(
        "preset (shaped: active slots only):   {:.3} ms/step  ratio {:.3}",
        1e3 * ma,
        ma / mb
    );
    println!(
        "(t = {:.3} s, {} particles, median of 15 blocks of 200 steps)",
        a.time(),
        a.len()
    );
}
