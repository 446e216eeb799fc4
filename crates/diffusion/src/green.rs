//! The δ-SPH diffusion read as an approximate Riemann solver, after Green, Vacondio
//! & Peiró (2019): the density flux of Ferrari et al. with the interface states
//! reconstructed to first order from the renormalised gradients,
//!
//! D_i = Σ_j c_ij (ρ_R − ρ_L) (r_ji · ∇_iW_ij) / |r_ji| V_j,   c_ij = max(c_i, c_j),
//! ρ_L = ρ_i + ½ φ ⟨∇ρ⟩ᴸ_i·r_ji,  ρ_R = ρ_j − ½ φ ⟨∇ρ⟩ᴸ_j·r_ji,
//!
//! so that ρ_R − ρ_L = Δ − Δ φ(θ), Δ = ρ_j − ρ_i, θ = ½(⟨∇ρ⟩ᴸ_i + ⟨∇ρ⟩ᴸ_j)·r_ji / Δ:
//! the ψ_ji of Antuono et al. with the reconstructed jump replaced by its limited
//! value Δ φ(θ) (van Albada by default, the best performer in their tests). For
//! the symmetric limiters used here Δ φ(θ) = φ(1/θ) × the reconstructed jump:
//! the slope is limited by the ratio of the actual jump to it, so a slope far
//! steeper than the jump is cut back to the jump (the standard TVD reading). Compared with the
//! δ-SPH form the coefficient δ h c0 is replaced by the solver's c_ij |r_ij| / 2:
//! the term has no tuning parameter, stays consistent for a linear field (θ = 1,
//! φ = 1) and falls back to the Ferrari flux where the slopes disagree. The
//! limiter is applied to the pair's mean slope (one φ per pair) so that ψ stays
//! antisymmetric and the term conserves volume exactly; the paper limits each
//! side's slope, which is the same for θ_i = θ_j.
//! Reference: M.D. Green, R. Vacondio, J. Peiró, "A smoothed particle hydrodynamics
//! numerical scheme with a consistent diffusion term for the continuity equation",
//! Comput. Fluids 179 (2019) 632–644.

use crate::{Limiter, PairwiseDiffusion};
use sph_core::{Context, Dim, Fields, Model, Needs, PairGeom, TermInfo, Vector};

/// The Riemann-solver reading of δ-SPH (h, c0 and the support R from the run's
/// [`Context`]); a scheme file selects it as `Green(limiter: VanAlbada)`.
#[derive(Copy, Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Green {
    /// Slope limiter of the reconstruction (default van Albada).
    #[serde(default)]
    pub limiter: Limiter,
}

impl Model for Green {}

impl<D: Dim> PairwiseDiffusion<D> for Green {
    fn needs(&self) -> Needs {
        Needs::GRAD_RHO
    }
    #[inline(always)]
    fn coefficient(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        crate::ferrari::upwind_coefficient(f, g)
    }
    #[inline(always)]
    fn psi(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        let gr = &f.aux.grad_rho;
        let jump = f.rho[g.j] - f.rho[g.i];
        // ½ (∇ρ_i + ∇ρ_j) · r_ji, with r_ji = −r_ij.
        let slope = -0.5 * (gr[g.i] + gr[g.j]).dot(g.r_ij);
        jump - self.limiter.limited(slope, jump)
    }
    fn dt_bound(&self, ctx: &Context) -> Option<f64> {
        crate::ferrari::upwind_bound(ctx)
    }
    fn info(&self, _ctx: &sph_core::Context) -> TermInfo {
        TermInfo::new("green").text("limiter", self.limiter.name())
    }
}

crate::pairwise_diffusion_term!(Green);
