//! A density-diffusion model defined here, outside the model crates, and made
//! selectable from a scheme file by one registration call
//! (`sph_scene::register_density_diffusion`): the diffusion of the pressure
//! difference, D_i = ξ h c0 · 2 Σ_j (p_j − p_i)/c0² (r_ji · ∇_iW_ij)/|r_ji|² V_j,
//! which with the linear equation of state p = c0²(ρ − ρ0) is
//! Molteni–Colagrossi's ξ h c0 Δρ. It conserves volume to round-off, gives
//! Molteni's rates to round-off, runs the dam break from a scheme file beside
//! the `molteni` preset, and its bad parameters and a misspelt name are errors
//! that say which.

use crate::common::*;
use proptest::prelude::*;
use sph_core::{Context, Dim, Fields, Kind, PairGeom, SharedTerm, System, TermInfo, D2};
use sph_diffusion::{MolteniColagrossi, PairwiseDiffusion};
use sph_kernels::WendlandC2;
use sph_scene::{DensityDiffusion, DensityDiffusionChoice, Scene};

/// ψ_ji = (p_j − p_i)/c0², K = ξ h c0.
#[derive(Copy, Clone, Debug, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct PressureDiffusion {
    xi: f64,
}

sph_core::coefficient_model!(PressureDiffusion, xi, "ξ");

impl<D: Dim> PairwiseDiffusion<D> for PressureDiffusion {
    fn coefficient(&self, f: &Fields<'_, D>, _g: &PairGeom<D>) -> f64 {
        self.xi * f.ctx.h * f.ctx.c0
    }
    fn psi(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        (f.p[g.j] - f.p[g.i]) / (f.ctx.c0 * f.ctx.c0)
    }
    fn dt_bound(&self, ctx: &Context) -> Option<f64> {
        sph_diffusion::delta_bound(self.xi, ctx.h, ctx.c0)
    }
    fn info(&self, _ctx: &Context) -> TermInfo {
        TermInfo::new("pressure-diffusion").num("xi", self.xi)
    }
}

sph_diffusion::pairwise_diffusion_term!(PressureDiffusion);

/// The registration: the one line a program adds beside the model.
fn register() {
    sph_scene::register_density_diffusion::<PressureDiffusion>("PressureDiffusion").unwrap();
}

fn scheme(diffusion: &str) -> Result<sph_scene::SchemeSpec, String> {
    scheme_with("Symplectic", diffusion)
}

fn scheme_with(integrator: &str, diffusion: &str) -> Result<sph_scene::SchemeSpec, String> {
    register();
    let text = format!(
        "Scheme(name: \"mine\", description: \"α = 0.02, a registered diffusion\",
    kernel: WendlandC2, integrator: {integrator}, pressure_gradient: Symmetric,
    artificial_viscosity: (alpha: 0.02),
    density_diffusion: {diffusion},
)"
    );
    sph_scene::parse_scheme("mine.ron", &text, &[])
        .map(|(s, _)| s)
        .map_err(|e| e.to_string())
}

fn dambreak() -> Scene {
    let text = std::fs::read_to_string(root().join("validation/dambreak/scene.ron")).unwrap();
    let sets = [("dx".to_string(), "0.04".to_string())];
    sph_scene::parse_scene("dambreak", &text, &sets).unwrap().0
}

#[test]
fn a_registered_model_is_read_from_a_scheme_file() {
    let s = scheme("PressureDiffusion(xi: 0.1)").unwrap();
    let Some(DensityDiffusionChoice::Registered(t)) = &s.density_diffusion else {
        panic!("not the registered model: {:?}", s.density_diffusion);
    };
    assert_eq!(t.name(), "PressureDiffusion");
    assert_eq!(
        t.downcast_ref::<PressureDiffusion>(),
        Some(&PressureDiffusion { xi: 0.1 })
    );
    assert!(s.check().is_empty(), "{:?}", s.check());
    // The built-in names still read as before, and cannot be registered over.
    assert!(matches!(
        scheme("MolteniColagrossi(xi: 0.1)")
            .unwrap()
            .density_diffusion,
        Some(DensityDiffusionChoice::Builtin(
            DensityDiffusion::MolteniColagrossi(_)
        ))
    ));
    assert!(matches!(
        scheme("Ferrari").unwrap().density_diffusion,
        Some(DensityDiffusionChoice::Builtin(DensityDiffusion::Ferrari(
            _
        )))
    ));
    assert!(sph_scene::register_density_diffusion::<PressureDiffusion>("Antuono").is_err());
}

#[test]
fn bad_input_to_a_registered_model_names_it() {
    // Its own parameter check, with the field's path.
    let s = scheme("PressureDiffusion(xi: -1.0)").unwrap();
    let e = s.check();
    assert_eq!(e.len(), 1, "{e:?}");
    assert_eq!(e[0].field, "density_diffusion.xi");
    assert!(e[0].message.contains("ξ ≥ 0"), "{}", e[0].message);
    // An unknown field of the model and a misspelt name: errors at their
    // position, the second listing the registered names beside the built-ins.
    let e = scheme("PressureDiffusion(x: 0.1)").unwrap_err();
    assert!(e.contains("mine.ron:4:") && e.contains("`x`"), "{e}");
    let e = scheme("PresureDiffusion(xi: 0.1)").unwrap_err();
    assert!(e.contains("mine.ron:4:"), "{e}");
    assert!(
        e.contains("`PressureDiffusion`") && e.contains("`Antuono`"),
        "{e}"
    );
}

#[test]
fn a_registered_model_runs_the_dam_break_as_the_preset_it_equals() {
    let text = std::fs::read_to_string(root().join("schemes/molteni.ron")).unwrap();
    let molteni = sph_scene::parse_scheme("molteni", &text, &[]).unwrap().0;
    let mine = scheme("PressureDiffusion(xi: 0.1)").unwrap();
    same_dam_break(&mine, &molteni, 100);
    // RK4 with frozen diffusion: the registered model is evaluated in the first
    // stage only, like the built-in one.
    let rk4 = |d| scheme_with("Rk4", d).unwrap();
    let builtin = rk4("MolteniColagrossi(xi: 0.1)");
    same_dam_break(&rk4("PressureDiffusion(xi: 0.1)"), &builtin, 40);
}

/// Runs the dam break `steps` steps with each scheme and checks that the two
/// agree.
fn same_dam_break(mine: &sph_scene::SchemeSpec, builtin: &sph_scene::SchemeSpec, steps: usize) {
    let scene = dambreak();
    let run = |s| {
        let mut r =
            sph_solver::run::preset::<D2, WendlandC2>(&scene, s, Default::default()).unwrap();
        for _ in 0..steps {
            r.step();
        }
        r
    };
    let (a, b) = (run(mine), run(builtin));
    let info = sph_core::Term::<D2>::info(&a.sim.terms, a.sim.context());
    assert!(
        info.iter().any(|t| t.name == "pressure-diffusion"),
        "{info:?}"
    );
    let (ta, tb) = (a.sim.time(), b.sim.time());
    assert!((ta - tb).abs() <= 1e-12 * tb, "t = {ta} vs {tb}");
    // ψ from p differs from ρ_j − ρ_i by the rounding of p = c0²(ρ − ρ0): the
    // runs agree to that over these steps.
    let fluid = |i: usize| a.sim.kind[i] == Kind::Fluid;
    let (mut drho, mut dx) = (0.0f64, 0.0f64);
    for i in (0..a.sim.len()).filter(|&i| fluid(i)) {
        drho = drho.max((a.sim.state.rho[i] - b.sim.state.rho[i]).abs() / 1000.0);
        dx = dx.max((a.sim.state.x[i] - b.sim.state.x[i]).length() / scene.dx);
    }
    assert!(drho < 1e-9 && dx < 1e-9, "Δρ/ρ0 = {drho:e}, Δx/dx = {dx:e}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]
    #[test]
    fn a_registered_model_conserves_volume_and_equals_molteni(j in jitter(16), walls in any::<bool>()) {
        let noisy = |_: glam::DVec2, r: f64| 1000.0 * (1.0 + 0.01 * r);
        let shared = SharedTerm::new("PressureDiffusion", PressureDiffusion { xi: 0.1 });
        let a = sim(set(&j, 16, walls, noisy), (shared,), walls);
        let b = sim(set(&j, 16, walls, noisy), (MolteniColagrossi { xi: 0.1 },), walls);
        let (mut sum, mut abs, mut diff, mut scale) = (0.0, 0.0, 0.0f64, 0.0f64);
        for (i, (ra, rb)) in a.rates().iter().zip(b.rates()).enumerate() {
            if a.kind[i] == Kind::Fluid {
                let v = a.state.m[i] / a.state.rho[i] * ra.q.drho;
                sum += v;
                abs += v.abs();
                diff = diff.max((ra.q.drho - rb.q.drho).abs());
                scale = scale.max(rb.q.drho.abs());
            }
        }
        prop_assert!(abs > 0.0);
        prop_assert!(sum.abs() <= 1e-13 * abs, "Σ V D = {sum} vs Σ |V D| = {abs}");
        prop_assert!(diff <= 1e-11 * scale, "max |D − D_molteni| = {diff:e}, max |D_molteni| = {scale:e}");
    }
}
