//! Composing a scheme in Rust: the dam break with a hand-picked term set,
//! including a term written here (a linear drag), run for 0.2 s.
//!
//! `cargo run --release -p sph-solver --example compose`

use glam::DVec2;
use sph_core::{Context, Dim, Fields, Rates, Term, TermInfo, D2};
use sph_integrators::{Integrator, IntegratorKind};
use sph_kernels::{Kernel, WendlandC4};
use sph_solver::{
    run, run_settings, setup, sim_config, Diagnostics, Observer, ProbeSet, Simulation, Snapshot,
};
use sph_terms::{ArtificialViscosity, Continuity, Gravity, PressureForm, PressureGradient};
use std::sync::{atomic::AtomicBool, Arc};

/// A user term: du_i/dt −= k u_i (per particle), to show that a new model is one small type.
struct LinearDrag {
    k: f64,
}

impl<D: Dim> Term<D> for LinearDrag {
    fn particle(&self, f: &Fields<'_, D>, i: usize, acc: &mut Rates<D>) {
        acc.du -= f.u[i] * self.k;
    }
    fn info(&self, _ctx: &Context) -> Vec<TermInfo> {
        vec![TermInfo::new("linear-drag").num("k", self.k)]
    }
}

/// Prints the kinetic energy at each output time.
struct Print;

impl<D: Dim> Observer<D> for Print {
    fn diagnostics(&mut self, d: &Diagnostics) -> std::io::Result<()> {
        println!(
            "t = {:.3} s  kinetic energy = {:.3} J",
            d.time, d.kinetic_energy
        );
        Ok(())
    }
    fn snapshot(&mut self, _t: f64, _s: &Snapshot<'_, D>) -> std::io::Result<()> {
        Ok(())
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("validation/dambreak/scene.ron"))?;
    let sets = [
        ("dx".to_string(), "0.04".to_string()),
        ("t_end".into(), "0.2".into()),
        ("output_interval".into(), "0.05".into()),
    ];
    let (scene, _) = sph_scene::parse_scene("dambreak", &text, &sets)?;
    let (scheme, _) = sph_scene::parse_scheme(
        "inline",
        r#"Scheme(name: "composed", description: "Wendland C4 + drag", kernel: WendlandC4)"#,
        &[],
    )?;

    let h = scene.h_over_dx * scene.dx;
    // The composition: four standard terms and one of our own.
    let terms = (
        Continuity,
        PressureGradient {
            form: PressureForm::Sum,
            ..Default::default()
        },
        ArtificialViscosity { alpha: 0.05 },
        Gravity::<D2> {
            g: DVec2::new(0.0, -9.81),
        },
        LinearDrag { k: 0.1 },
    );
    let particles = setup::particles::<D2>(&scene, &scheme);
    let mut sim = Simulation::new(
        particles,
        WendlandC4::new(h, 2),
        terms,
        sim_config(&scene, &scheme),
    )?;
    let settings = run_settings(&scene, &scheme, Arc::new(AtomicBool::new(false)));
    let mut integrator = Integrator::<D2>::new(IntegratorKind::Rk4);
    let outcome = run(
        &mut sim,
        &mut integrator,
        &ProbeSet::from_scene(&scene),
        &settings,
        &mut Print,
    )?;
    let names: Vec<String> = sim
        .terms
        .info(sim.context())
        .into_iter()
        .map(|t| t.name)
        .collect();
    println!("terms: {}", names.join(", "));
    println!(
        "{:?} after {} steps ({} RHS evaluations)",
        outcome.status, outcome.steps, sim.evaluations
    );
    Ok(())
}
