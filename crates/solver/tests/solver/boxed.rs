//! The tests' term sets run boxed ([`BoxedTerms`], one compiled solver for all of
//! them): a boxed set must step exactly as the concrete set it holds. The preset
//! sets of the dam break, boxed, give the same particles bit for bit after 30
//! steps: one evaluation per step (Molteni–Colagrossi, symplectic) and four with
//! frozen diffusion, the renormalisation pre-pass and shifting (δ⁺-SPH, RK4).

use crate::common::root;
use sph_core::{BoxedTerms, D2};
use sph_integrators::AnyIntegrator;
use sph_kernels::WendlandC2;
use sph_solver::Run;

fn both_after(preset: &str, steps: usize) {
    let text = std::fs::read_to_string(root().join("validation/dambreak/scene.ron")).unwrap();
    let set = [("dx".to_string(), "0.04".to_string())];
    let (scene, _) = sph_scene::parse_scene("dambreak", &text, &set).unwrap();
    let text = std::fs::read_to_string(root().join(format!("schemes/{preset}.ron"))).unwrap();
    let (scheme, _) = sph_scene::parse_scheme(preset, &text, &[]).unwrap();
    let mut concrete =
        sph_solver::run::preset::<D2, WendlandC2>(&scene, &scheme, Default::default()).unwrap();
    let terms = BoxedTerms::new(sph_solver::standard_terms::<D2>(&scene, &scheme));
    let integrator = AnyIntegrator::new(scheme.integrator);
    let mut boxed =
        Run::<D2, WendlandC2, _, _>::new(&scene, &scheme, terms, integrator, Default::default())
            .unwrap();
    for _ in 0..steps {
        concrete.step();
        boxed.step();
    }
    let (a, b) = (&concrete.sim.state, &boxed.sim.state);
    assert!(a.x.len() > 100, "{preset}: {} particles", a.x.len());
    assert_eq!(a.x, b.x, "{preset}: positions");
    assert_eq!(a.u, b.u, "{preset}: velocities");
    assert_eq!(a.rho, b.rho, "{preset}: densities");
    assert!(
        a.u.iter().any(|u| u.length() > 0.0),
        "{preset}: the fluid has not moved"
    );
}

#[test]
fn a_boxed_molteni_set_steps_as_the_concrete_one() {
    both_after("molteni", 30);
}

#[test]
fn a_boxed_delta_plus_set_steps_as_the_concrete_one() {
    both_after("delta-plus", 30);
}
