//! From a scene and a scheme preset to the preset term set: only what the two
//! switch on is built. The scheme holds the model types themselves, so there is
//! nothing to translate: a model whose parameters switch it off
//! ([`sph_core::Model::is_on`]) is left out, and what the models share comes
//! from the run's [`sph_core::Context`].

use crate::setup;
use crate::slots::{DensityDiffusion, NumericalViscosity, StandardTerms};
use sph_core::{Dim, Model};
use sph_scene::{AdvectionForm, BodyForce, DensityDiffusionChoice, Scene, SchemeSpec};
use sph_shifting::QuasiLagrangian;
use sph_terms::{
    CentralForce, Continuity, Gravity, MorrisViscosity, PressureGradient, VelocityRelaxation,
};

/// A model of the scheme, when its parameters switch it on.
fn on<M: Model + Copy>(m: &Option<M>) -> Option<M> {
    m.filter(|m| m.is_on())
}

/// Builds the preset term set: only what the scene and scheme switch on.
pub fn standard_terms<D: Dim>(scene: &Scene, scheme: &SchemeSpec) -> StandardTerms<D> {
    let numerical = on(&scheme.artificial_viscosity)
        .map(NumericalViscosity::MonaghanGingold)
        .or(on(&scheme.delta_sph_viscosity).map(NumericalViscosity::DeltaSph))
        .or(on(&scheme.eddy_viscosity).map(NumericalViscosity::Les));
    // The Riemann fluxes take the diffusion slot; a registered model has a slot
    // of its own.
    let (builtin, registered) = match scheme.density_diffusion.as_ref().filter(|d| d.is_on()) {
        Some(DensityDiffusionChoice::Builtin(d)) => (Some(*d), None),
        Some(DensityDiffusionChoice::Registered(s)) => (None, Some(s.clone())),
        None => (None, None),
    };
    let diffusion = scheme.riemann.map(DensityDiffusion::Riemann).or(builtin);
    let ale = scheme.shifting.as_ref().and_then(|s| match s.form {
        AdvectionForm::Plain => None,
        AdvectionForm::Consistent => Some(QuasiLagrangian { mass: false }),
        AdvectionForm::Ale => Some(QuasiLagrangian { mass: true }),
    });
    StandardTerms {
        continuity: Continuity,
        pressure: PressureGradient {
            form: scheme.pressure_gradient,
            wall_suction: scheme.wall_suction,
            tensile_control: scheme.tensile_control,
        },
        numerical,
        laminar: (scene.fluid.viscosity > 0.0).then_some(MorrisViscosity {
            nu: scene.fluid.viscosity,
            regularisation: scheme.viscous_regularisation,
        }),
        diffusion,
        registered,
        xsph: on(&scheme.xsph),
        ale,
        damper: on(&scheme.acoustic_damper),
        gravity: scene
            .body_forces
            .iter()
            .any(|b| matches!(b, BodyForce::Gravity(_)))
            .then_some(Gravity {
                g: setup::gravity_of::<D>(scene),
            }),
        central: scene.body_forces.iter().find_map(|b| match b {
            BodyForce::Central { centre, omega } => Some(CentralForce {
                centre: D::from_slice(centre),
                omega: *omega,
            }),
            _ => None,
        }),
        relaxation: scene.body_forces.iter().find_map(|b| match b {
            BodyForce::Relaxation {
                min,
                max,
                velocity,
                time,
            } => Some(VelocityRelaxation {
                min: D::from_slice(min),
                max: D::from_slice(max),
                velocity: D::from_slice(velocity),
                time: *time,
            }),
            _ => None,
        }),
    }
}
