//! The continuity-equation filter of Fatehi & Manzari (2012). Integrating the
//! continuity equation with the velocity already updated by the momentum
//! equation, u* = uⁿ − Δt ∇p/ρ, gives dρ/dt = −ρ∇·uⁿ + Δt ∇²p: a diffusion of the
//! pressure whose coefficient is the time step, i.e. δ h c0 = Δt c0² and δ = the
//! CFL number Δt c0/h. Their filter keeps only the difference between two
//! discretisations of ∇·∇p (the compact Laplacian and the divergence of the
//! gradient), which is, in the pairwise form,
//!
//! D_i = β Δt · 2 Σ_j ψ_ji (r_ji · ∇_iW_ij) / |r_ji|² V_j,
//! ψ_ji = (p_j − p_i) − ½ (⟨∇p⟩ᴸ_j + ⟨∇p⟩ᴸ_i) · (r_j − r_i),
//!
//! with the renormalised pressure gradient ⟨∇p⟩ᴸ: zero for a linear (hydrostatic)
//! pressure, like the δ-SPH term on ρ. β (default 1) scales the filter. Time-step
//! bound: δ = β Δt c0/h in Δt ≤ 0.44/δ · h/c0 gives Δt ≤ √(0.44/β) · h/c0.
//! The reading above (the paper's filter in the seed's pairwise notation, with the
//! renormalised gradient of Randles & Libersky) is this code's; the wall boundary
//! condition of the same paper is not part of this term.
//! Reference: R. Fatehi, M.T. Manzari, "A consistent and fast weakly compressible
//! smoothed particle hydrodynamics with a new wall boundary condition", Int. J.
//! Numer. Meth. Fluids 68 (2012) 905–921.

use crate::antuono::corrected_jump;
use crate::PairwiseDiffusion;
use sph_core::{Context, Dim, Fields, Needs, PairGeom, TermInfo};

/// The Fatehi & Manzari filter (h and c0 of its bound from the run's
/// [`Context`]); a scheme file selects it as `FatehiManzari(beta: 1.0)`.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FatehiManzari {
    /// Scale β of the Δt ∇²p filter (default 1, as in the paper).
    #[serde(default = "one")]
    pub beta: f64,
}

fn one() -> f64 {
    1.0
}

sph_core::coefficient_model!(FatehiManzari, beta, "β");

impl<D: Dim> PairwiseDiffusion<D> for FatehiManzari {
    fn needs(&self) -> Needs {
        Needs::GRAD_P
    }
    #[inline(always)]
    fn coefficient(&self, f: &Fields<'_, D>, _g: &PairGeom<D>) -> f64 {
        self.beta * f.dt
    }
    #[inline(always)]
    fn psi(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        corrected_jump::<D>(f.p, &f.aux.grad_p, g)
    }
    fn dt_bound(&self, ctx: &Context) -> Option<f64> {
        (self.beta > 0.0).then(|| (0.44 / self.beta).sqrt() * ctx.h / ctx.c0)
    }
    fn info(&self, _ctx: &sph_core::Context) -> TermInfo {
        TermInfo::new("fatehi-manzari").num("beta", self.beta)
    }
}

crate::pairwise_diffusion_term!(FatehiManzari);
