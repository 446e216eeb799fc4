//! Density diffusion of Ferrari, Dumbser, Toro & Armanini (2009): the monotone
//! upwind flux of Ben Moussa & Vila, in the density equation only,
//!
//! D_i = Σ_j c_ij (ρ_j − ρ_i) (r_ji · ∇_iW_ij) / |r_ji| V_j,   c_ij = max(c_i, c_j),
//!
//! i.e. the pairwise Laplacian with K_ij = c_ij |r_ij| / 2. It approximates the
//! Laplacian of ρ like Molteni & Colagrossi's term (the seed: "both diffusive
//! terms approximate the Laplacian of the density field"), with no free parameter
//! and a coefficient that grows with the pair distance; it shares that term's
//! inconsistency at a free surface. Time-step bound: the effective ξ is at most
//! (R/2h)·max c/c0 for a kernel of support R, so Δt_δ = 0.44 (2h/R) h/c0 (taking
//! c ≈ c0, as weak compressibility keeps it within a few per cent).
//! Reference: A. Ferrari, M. Dumbser, E.F. Toro, A. Armanini, "A new 3D parallel SPH
//! scheme for free surface flows", Comput. Fluids 38 (2009) 1203–1217.

use crate::PairwiseDiffusion;
use sph_core::{Context, Dim, Fields, Model, PairGeom, TermInfo};

/// The Ferrari et al. upwind density flux: no parameter (h, c0 and the support
/// R from the run's [`Context`]); a scheme file selects it as `Ferrari`.
#[derive(Copy, Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Ferrari;

impl Model for Ferrari {}

/// Riemann-solver coefficient c_ij |r_ij| / 2 with c_ij = max(c_i, c_j): shared
/// by the Ferrari and Green terms.
#[inline(always)]
pub fn upwind_coefficient<D: Dim>(f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
    0.5 * f.c(g.i).max(f.c(g.j)) * g.r
}

/// Δt_δ of a coefficient K_ij ≤ c0 R / 2.
pub fn upwind_bound(ctx: &Context) -> Option<f64> {
    crate::delta_bound(ctx.radius / (2.0 * ctx.h), ctx.h, ctx.c0)
}

impl<D: Dim> PairwiseDiffusion<D> for Ferrari {
    #[inline(always)]
    fn coefficient(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        upwind_coefficient(f, g)
    }
    #[inline(always)]
    fn psi(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        f.rho[g.j] - f.rho[g.i]
    }
    fn dt_bound(&self, ctx: &Context) -> Option<f64> {
        upwind_bound(ctx)
    }
    fn info(&self, _ctx: &sph_core::Context) -> TermInfo {
        TermInfo::new("ferrari")
    }
}

crate::pairwise_diffusion_term!(Ferrari);
