//! Composing a scheme in Rust, with no scheme file: the dam break with δ-SPH's
//! density diffusion and viscosity, RK4 with frozen diffusion (whose own Courant
//! coefficient, 1.3, applies), the Wendland C4 kernel named once, and a term
//! written here (a linear drag), run for 0.2 s.
//!
//! `cargo run --release -p sph-solver --example compose`

use sph_core::{Context, Dim, Fields, Rates, Term, TermInfo, D2};
use sph_diffusion::{Antuono, DeltaSphViscosity};
use sph_integrators::IntegratorKind;
use sph_kernels::WendlandC4;
use sph_scene::DensityDiffusion;
use sph_solver::{Diagnostics, Observer, Scheme, Snapshot};
use sph_terms::PressureForm;

/// A user term: du_i/dt −= k u_i (per particle), to show that a new model is one small type.
#[derive(Copy, Clone)]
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
        ("dx", "0.04"),
        ("t_end", "0.2"),
        ("output_interval", "0.05"),
    ];
    let sets = sets.map(|(k, v)| (k.to_string(), v.to_string()));
    let (scene, _) = sph_scene::parse_scene("dambreak", &text, &sets)?;
    let mut run = Scheme::new("composed")
        .pressure_gradient(PressureForm::Sum)
        .density_diffusion(DensityDiffusion::Antuono(Antuono { delta: 0.1 }))
        .delta_sph_viscosity(DeltaSphViscosity { alpha: 0.02 })
        .integrator(IntegratorKind::Rk4)
        .term(LinearDrag { k: 0.1 })
        .build::<D2, WendlandC4>(&scene)?;
    let courant = run.settings.time_step.courant;
    println!("Courant coefficient K_c = {courant} (RK4's own)");
    let report = run.run(&mut Print)?;
    let names: Vec<&str> = report
        .scheme
        .terms
        .iter()
        .map(|t| t.name.as_str())
        .collect();
    println!("terms: {}", names.join(", "));
    let o = &report.outcome;
    println!(
        "{:?} after {} steps ({} RHS evaluations)",
        o.status, o.steps, report.evaluations
    );
    Ok(())
}
