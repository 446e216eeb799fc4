//! Density diffusion of Molteni & Colagrossi (2009):
//!
//! D_i = ξ h c0 · 2 Σ_j (ρ_j − ρ_i) (r_ji · ∇_iW_ij) / |r_ji|² V_j   ≈ ξ h c0 Δρ,
//!
//! with r_ji = x_j − x_i (the seed's D_i ≃ ξ h c0 Δρ). Pairwise antisymmetric, so
//! Σ_i V_i D_i = 0. Not consistent near a free surface: the truncated kernel gives
//! the hydrostatic density a non-zero Laplacian there, which makes a tank at rest
//! drift (the seed's "problems close to the free surface").
//! Reference: D. Molteni & A. Colagrossi, "A simple procedure to improve the
//! pressure evaluation in hydrodynamic context using the SPH", Comput. Phys. Commun.
//! 180 (2009) 861–872.

use crate::PairwiseDiffusion;
use sph_core::{Context, Dim, Fields, PairGeom, TermInfo};

/// ξ h c0 Δρ in the continuity equation (h and c0 from the run's
/// [`Context`]); a scheme file selects it as `MolteniColagrossi(xi: 0.1)`.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MolteniColagrossi {
    /// Dimensionless coefficient ξ.
    pub xi: f64,
}

sph_core::coefficient_model!(MolteniColagrossi, xi, "ξ", sweep);

impl<D: Dim> PairwiseDiffusion<D> for MolteniColagrossi {
    #[inline(always)]
    fn coefficient(&self, f: &Fields<'_, D>, _g: &PairGeom<D>) -> f64 {
        self.xi * f.ctx.h * f.ctx.c0
    }
    #[inline(always)]
    fn psi(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        f.rho[g.j] - f.rho[g.i]
    }
    fn dt_bound(&self, ctx: &Context) -> Option<f64> {
        crate::delta_bound(self.xi, ctx.h, ctx.c0)
    }
    fn info(&self, _ctx: &sph_core::Context) -> TermInfo {
        TermInfo::new("molteni-colagrossi").num("xi", self.xi)
    }
}

crate::pairwise_diffusion_term!(MolteniColagrossi);
