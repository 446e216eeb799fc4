//! Composing a diffusion scheme in Rust, and writing a new diffusion model in a few
//! lines: the tank at rest with δ-SPH-style terms, the Fourtakas diffusion, XSPH,
//! and a user model — Molteni–Colagrossi switched off near the free surface
//! (where min(λ_i, λ_j) < 0.75) — built on the pairwise form every model shares.
//!
//! `cargo run --release -p sph-solver --example custom_diffusion`

use sph_core::{Context, Dim, Fields, Needs, PairGeom, TermInfo, D2};
use sph_diffusion::{DeltaSphViscosity, Fourtakas, PairwiseDiffusion, Xsph};
use sph_integrators::{AnyIntegrator, IntegratorKind};
use sph_kernels::WendlandC2;
use sph_scene::SchemeSpec;
use sph_solver::{Recorder, Run};
use sph_terms::{Continuity, Gravity, PressureForm, PressureGradient};
use std::sync::{atomic::AtomicBool, Arc};

/// A new model: ξ h c0 Δρ between bulk particles only (h and c0 from the run's
/// `Context`, shared by every model).
#[derive(Copy, Clone)]
struct BulkMolteni {
    xi: f64,
}

impl<D: Dim> PairwiseDiffusion<D> for BulkMolteni {
    fn needs(&self) -> Needs {
        Needs::RENORMALISATION // for λ
    }
    fn coefficient(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        // Symmetric in (i, j), so the term still conserves volume exactly.
        let bulk = f.aux.lambda[g.i].min(f.aux.lambda[g.j]) > 0.75;
        if bulk {
            self.xi * f.ctx.h * f.ctx.c0
        } else {
            0.0
        }
    }
    fn psi(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        f.rho[g.j] - f.rho[g.i]
    }
    fn dt_bound(&self, ctx: &Context) -> Option<f64> {
        sph_diffusion::delta_bound(self.xi, ctx.h, ctx.c0)
    }
    fn info(&self, _ctx: &Context) -> TermInfo {
        TermInfo::new("bulk-molteni").num("xi", self.xi)
    }
}
sph_diffusion::pairwise_diffusion_term!(BulkMolteni);

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("validation/hydrostatic/scene.ron"))?;
    let sets = [("t_end".to_string(), "1.0".to_string())];
    let (scene, _) = sph_scene::parse_scene("hydrostatic", &text, &sets)?;
    let rho0 = scene.fluid.rho0;

    // The composition: any tuple of terms is a term.
    let terms = (
        Continuity,
        PressureGradient {
            form: PressureForm::Sum,
            ..Default::default()
        },
        DeltaSphViscosity { alpha: 0.02 },
        Fourtakas {
            delta: 0.1,
            full: false,
        },
        BulkMolteni { xi: 0.05 },
        Xsph { epsilon: 0.1 },
        Gravity::<D2> {
            g: glam::DVec2::new(0.0, -9.81),
        },
    );
    // The rest of the scheme (kernel, time-step coefficients): the defaults.
    let mut scheme = SchemeSpec::new("custom");
    scheme.integrator = IntegratorKind::Rk4;
    let integrator = AnyIntegrator::<D2>::new(scheme.integrator);
    let stop = Arc::new(AtomicBool::new(false));
    let mut run = Run::<D2, WendlandC2, _, _>::new(&scene, &scheme, terms, integrator, stop)?;
    let mut rec = Recorder::default();
    let outcome = run.run(&mut rec)?.outcome;

    let names: Vec<String> = sph_core::Term::info(&run.sim.terms, run.sim.context())
        .into_iter()
        .map(|t| t.name)
        .collect();
    println!("terms: {}", names.join(", "));
    let p = rec.probe("p_bottom").unwrap_or_default();
    let v = rec.probe("max_speed").unwrap_or_default();
    println!(
        "{:?} after {} steps: bottom pressure {:.0} → {:.0} Pa (ρ0 g H = {:.0}), final max speed {:.2e} m/s",
        outcome.status,
        outcome.steps,
        p.first().unwrap_or(&0.0),
        p.last().unwrap_or(&0.0),
        rho0 * 9.81 * 0.5,
        v.last().unwrap_or(&0.0)
    );
    Ok(())
}
