//! From a scene and a scheme preset to the preset term set: only what the two
//! switch on is built.

use crate::slots::{DensityDiffusion, NumericalViscosity, StandardTerms};
use crate::{setup, smoothing_length};
use sph_core::Dim;
use sph_diffusion::{
    edac, AcousticDamper, Antuono, DeltaSphViscosity, FatehiManzari, Ferrari, Fourtakas, Green,
    MolteniColagrossi, Xsph,
};
use sph_scene::{AdvectionForm, BodyForce, DensityDiffusionSpec, Scene, SchemeSpec};
use sph_shifting::{LesDiffusion, LesViscosity, QuasiLagrangian};
use sph_terms::{
    ArtificialViscosity, CentralForce, Continuity, Gravity, MorrisViscosity, PressureGradient,
    VelocityRelaxation,
};

/// The diffusion slot of a scheme.
fn diffusion<D: Dim>(scene: &Scene, scheme: &SchemeSpec) -> Option<DensityDiffusion> {
    let h = smoothing_length(scene);
    let c0 = scene.fluid.sound_speed.c0();
    let radius = scheme.kernel.support() * h;
    let eos = setup::eos_of(scene);
    if let Some(r) = &scheme.riemann {
        return Some(DensityDiffusion::Riemann(sph_riemann::RiemannSph {
            reconstruction: r.reconstruction,
            low_dissipation: r.low_dissipation,
            h,
            c0,
            radius,
        }));
    }
    let spec = scheme
        .density_diffusion
        .as_ref()
        .filter(|d| d.coefficient() > 0.0)?;
    Some(match *spec {
        DensityDiffusionSpec::MolteniColagrossi { xi } => {
            DensityDiffusion::Molteni(MolteniColagrossi { xi, h, c0 })
        }
        DensityDiffusionSpec::Ferrari => DensityDiffusion::Ferrari(Ferrari { h, c0, radius }),
        DensityDiffusionSpec::Antuono { delta } => {
            DensityDiffusion::Antuono(Antuono { delta, h, c0 })
        }
        DensityDiffusionSpec::Green { limiter } => DensityDiffusion::Green(Green {
            limiter,
            h,
            c0,
            radius,
        }),
        DensityDiffusionSpec::FatehiManzari { beta } => {
            DensityDiffusion::FatehiManzari(FatehiManzari { beta, h, c0 })
        }
        DensityDiffusionSpec::Fourtakas { delta }
        | DensityDiffusionSpec::FourtakasFull { delta } => DensityDiffusion::Fourtakas(Fourtakas {
            delta,
            h,
            c0,
            g: D::to_xyz(setup::gravity_of::<D>(scene)),
            eos,
            full: matches!(spec, DensityDiffusionSpec::FourtakasFull { .. }),
        }),
        DensityDiffusionSpec::Edac { alpha } => DensityDiffusion::Edac(edac(alpha, h, c0)),
        DensityDiffusionSpec::Les {
            c_delta,
            l_over_dx,
            k_delta,
        } => DensityDiffusion::Les(LesDiffusion {
            c_delta,
            l: l_over_dx * scene.dx,
            h,
            k_delta,
        }),
    })
}

/// Builds the preset term set: only what the scene and scheme switch on.
pub fn standard_terms<D: Dim>(scene: &Scene, scheme: &SchemeSpec) -> StandardTerms<D> {
    let h = smoothing_length(scene);
    let eos = setup::eos_of(scene);
    let g = setup::gravity_of::<D>(scene);
    let central = scene.body_forces.iter().find_map(|b| match b {
        BodyForce::Central { centre, omega } => Some(CentralForce {
            centre: D::from_slice(centre),
            omega: *omega,
        }),
        _ => None,
    });
    let c0 = scene.fluid.sound_speed.c0();
    let k_alpha = scheme.time_step.k_alpha;
    let mg = scheme
        .artificial_viscosity
        .as_ref()
        .filter(|a| a.alpha > 0.0)
        .map(|a| {
            NumericalViscosity::MonaghanGingold(ArtificialViscosity {
                alpha: a.alpha,
                h,
                eos,
                k_alpha,
            })
        });
    let dsv = scheme
        .delta_sph_viscosity
        .as_ref()
        .filter(|a| a.alpha > 0.0)
        .map(|a| {
            NumericalViscosity::DeltaSph(DeltaSphViscosity {
                alpha: a.alpha,
                h,
                c0,
                rho0: scene.fluid.rho0,
                k_alpha,
            })
        });
    let les = scheme.eddy_viscosity.as_ref().map(|e| {
        NumericalViscosity::Les(LesViscosity {
            cs: e.cs,
            l: e.l_over_dx * scene.dx,
            rho0: scene.fluid.rho0,
            h,
            k_nu: scheme.time_step.k_nu,
        })
    });
    let ale = scheme.shifting.as_ref().and_then(|s| match s.form {
        AdvectionForm::Plain => None,
        AdvectionForm::Consistent => Some(QuasiLagrangian { mass: false }),
        AdvectionForm::Ale => Some(QuasiLagrangian { mass: true }),
    });
    let laminar = (scene.fluid.viscosity > 0.0).then_some(MorrisViscosity {
        nu: scene.fluid.viscosity,
        h,
        k_nu: scheme.time_step.k_nu,
    });
    StandardTerms {
        continuity: Continuity,
        pressure: PressureGradient {
            form: scheme.pressure_gradient,
            wall_suction: scheme.wall_suction,
            tensile_control: scheme.tensile_control,
        },
        numerical: mg.or(dsv).or(les),
        laminar,
        diffusion: diffusion::<D>(scene, scheme),
        xsph: scheme
            .xsph
            .as_ref()
            .filter(|x| x.epsilon > 0.0)
            .map(|x| Xsph { epsilon: x.epsilon }),
        ale,
        damper: scheme
            .acoustic_damper
            .as_ref()
            .filter(|a| a.alpha2 > 0.0)
            .map(|a| AcousticDamper {
                alpha2: a.alpha2,
                h,
                c0,
                rho0: scene.fluid.rho0,
            }),
        gravity: scene
            .body_forces
            .iter()
            .any(|b| matches!(b, BodyForce::Gravity(_)))
            .then_some(Gravity { g }),
        central,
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
