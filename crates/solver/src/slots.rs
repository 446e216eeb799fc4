//! The preset term set: slots switched on or off per run. Through [`Shaped`] the
//! fused pair loop is compiled for the active slots only (one instantiation per
//! on/off shape), so a switched-off slot costs nothing in the loop; within a slot
//! that is on, an enum of the family's models (`sph_scene::DensityDiffusion`,
//! `sph_scene::NumericalViscosity`) selects the model. A density-diffusion
//! model a program registered (`sph_scene::register_density_diffusion`) is not
//! in the family's enum: it takes a shape of its own.

use sph_core::{Dim, ShapeVisitor, Shaped, SharedTerm};
use sph_diffusion::{AcousticDamper, Xsph};
pub use sph_scene::{DensityDiffusion, NumericalViscosity};
use sph_shifting::QuasiLagrangian;
use sph_terms::{
    CentralForce, Continuity, Gravity, MorrisViscosity, PressureGradient, VelocityRelaxation,
};

/// The term set of the scheme presets.
#[derive(Clone, Debug)]
pub struct StandardTerms<D: Dim> {
    /// Continuity equation.
    pub continuity: Continuity,
    /// Pressure gradient.
    pub pressure: PressureGradient,
    /// Numerical viscosity.
    pub numerical: Option<NumericalViscosity>,
    /// Laminar viscosity (when the scene's fluid is viscous; a predicted branch
    /// when off, like XSPH).
    pub laminar: Option<MorrisViscosity>,
    /// Density diffusion.
    pub diffusion: Option<DensityDiffusion>,
    /// A registered density-diffusion model (in place of `diffusion`).
    pub registered: Option<SharedTerm>,
    /// XSPH (one predicted branch per pair when off: not part of the shape).
    pub xsph: Option<Xsph>,
    /// Consistent quasi-Lagrangian / δ-ALE terms of shifted particles (a predicted
    /// branch when off, like XSPH).
    pub ale: Option<QuasiLagrangian>,
    /// The acoustic damper (a predicted branch when off, like XSPH).
    pub damper: Option<AcousticDamper>,
    /// Gravity.
    pub gravity: Option<Gravity<D>>,
    /// Central force.
    pub central: Option<CentralForce<D>>,
    /// Velocity relaxation zone.
    pub relaxation: Option<VelocityRelaxation<D>>,
}

impl<D: Dim> StandardTerms<D> {
    /// The slots as a tuple (the composition every method delegates to).
    #[allow(clippy::type_complexity)]
    fn tuple(
        &self,
    ) -> (
        Continuity,
        PressureGradient,
        Option<NumericalViscosity>,
        Option<MorrisViscosity>,
        Option<DensityDiffusion>,
        &Option<SharedTerm>,
        (
            Option<Xsph>,
            Option<QuasiLagrangian>,
            Option<AcousticDamper>,
        ),
        Option<Gravity<D>>,
        (Option<CentralForce<D>>, Option<VelocityRelaxation<D>>),
    ) {
        (
            self.continuity,
            self.pressure,
            self.numerical,
            self.laminar,
            self.diffusion,
            &self.registered,
            (self.xsph, self.ale, self.damper),
            self.gravity,
            (self.central, self.relaxation),
        )
    }
}

sph_core::term_as!([] StandardTerms<D>, |m| m.tuple());

impl<D: Dim> Shaped<D> for StandardTerms<D> {
    fn with_shape<V: ShapeVisitor<D>>(&self, v: V) -> V::Out {
        let (c, p, cf) = (
            self.continuity,
            self.pressure,
            (self.central, self.relaxation),
        );
        // Gravity, XSPH, the ALE terms and the acoustic damper share a tuple element:
        // each off slot is a predicted branch.
        let g = (self.gravity, self.xsph, self.ale, self.damper);
        if let Some(r) = &self.registered {
            // One shape for a registered model, whatever else is on (its own
            // call per pair outweighs the predicted branches of the others).
            return v.visit(&(c, p, self.numerical, self.laminar, r, g, cf));
        }
        // The laminar viscosity is a predicted branch too (off in the inviscid
        // scenes), kept in its place before the diffusion so that the terms add
        // up in the same order: four shapes instead of eight, each compiled for
        // every dimension, kernel and evaluation mode.
        let l = self.laminar;
        match (self.numerical, self.diffusion) {
            (None, None) => v.visit(&(c, p, l, g, cf)),
            (Some(a), None) => v.visit(&(c, p, a, l, g, cf)),
            (None, Some(d)) => v.visit(&(c, p, l, d, g, cf)),
            (Some(a), Some(d)) => {
                // The one-evaluation schemes of the common diffusion models get a pass
                // compiled for their model (the Molteni scheme's pair pass took a
                // fifth longer with the nine-model enum matched per pair); in the
                // combined mode only, to bound the code it adds.
                if v.is_combined() {
                    match d {
                        DensityDiffusion::MolteniColagrossi(m) => {
                            return v.visit_combined(&(c, p, a, l, m, g, cf))
                        }
                        DensityDiffusion::Ferrari(m) => {
                            return v.visit_combined(&(c, p, a, l, m, g, cf))
                        }
                        DensityDiffusion::Fourtakas(m) | DensityDiffusion::FourtakasFull(m) => {
                            return v.visit_combined(&(c, p, a, l, m, g, cf))
                        }
                        _ => {}
                    }
                }
                v.visit(&(c, p, a, l, d, g, cf))
            }
        }
    }
}
