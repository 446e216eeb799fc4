//! Density diffusion of Fourtakas, Domínguez, Vacondio & Rogers (2019): the
//! Molteni & Colagrossi term applied to the dynamic density ρ^D = ρ − ρ^H only,
//!
//! D_i = δ h c0 · 2 Σ_j ψ_ji (r_ji · ∇_iW_ij) / |r_ji|² V_j,
//! ψ_ji = (ρ_j − ρ_i) − ρ^H_ji,   ρ^H_ji = ρ(p^H_ji) − ρ0,   p^H_ji = ρ0 g · (x_j − x_i),
//!
//! with ρ(p) the inverse equation of state, so that the hydrostatic jump between
//! two particles is not diffused and a tank at rest stays at rest without the
//! renormalised gradient of δ-SPH. Without gravity it is the Molteni & Colagrossi
//! term. For a non-linear (Tait) equation of state ρ^H_ji is taken as the odd part
//! ½[ρ(p^H_ji) − ρ(−p^H_ji)], exact for the linear law and within O((p^H/B)²) of
//! the paper's value otherwise, so that ψ_ji = −ψ_ij and the term conserves volume
//! to round-off.
//!
//! Two variants, named after DualSPHysics' "inner fluid" and "full" options (their
//! reading here is this code's): the inner one diffuses between fluid particles
//! only; the full one also takes the wall neighbours, whose density the wall
//! pre-pass extrapolates from the fluid with the hydrostatic correction.
//! Reference: G. Fourtakas, J.M. Domínguez, R. Vacondio, B.D. Rogers, "Local uniform
//! stencil (LUST) boundary condition for arbitrary 3-D boundaries in parallel
//! smoothed particle hydrodynamics (SPH) models", Comput. Fluids 190 (2019) 346–361.

use crate::PairwiseDiffusion;
use sph_core::{Context, Dim, Eos, EquationOfState, Fields, PairGeom, TermInfo, Vector};

/// Molteni–Colagrossi diffusion of the dynamic density (h, c0, gravity and the
/// equation of state from the run's [`Context`]); a scheme file selects it as
/// `Fourtakas(delta: 0.1)`, the full variant as `FourtakasFull(delta: 0.1)`.
#[derive(Copy, Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fourtakas {
    /// Dimensionless coefficient δ.
    pub delta: f64,
    /// Whether wall neighbours take part (the "full" variant; in a scheme file,
    /// the variant's name says it).
    #[serde(skip)]
    pub full: bool,
}

/// Reads `(delta: …)` as the full variant (`FourtakasFull` of a scheme file).
pub fn fourtakas_full<'de, De: serde::Deserializer<'de>>(d: De) -> Result<Fourtakas, De::Error> {
    let m = <Fourtakas as serde::Deserialize>::deserialize(d)?;
    Ok(Fourtakas { full: true, ..m })
}

sph_core::coefficient_model!(Fourtakas, delta, "δ", sweep);

/// ρ^H_ji for the hydrostatic pressure jump p^H_ji.
#[inline(always)]
fn hydrostatic_jump(ctx: &Context, p_h: f64) -> f64 {
    match ctx.eos {
        Eos::Linear(_) => p_h / (ctx.c0 * ctx.c0),
        Eos::Tait(_) => 0.5 * (ctx.eos.density(p_h) - ctx.eos.density(-p_h)),
    }
}

impl<D: Dim> PairwiseDiffusion<D> for Fourtakas {
    fn with_walls(&self) -> bool {
        self.full
    }
    #[inline(always)]
    fn coefficient(&self, f: &Fields<'_, D>, _g: &PairGeom<D>) -> f64 {
        self.delta * f.ctx.h * f.ctx.c0
    }
    #[inline(always)]
    fn psi(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        // g · (x_j − x_i) = −g · r_ij.
        let mut g_dot = 0.0;
        for k in 0..D::N {
            g_dot -= f.ctx.gravity[k] * g.r_ij.get(k);
        }
        let p_h = f.ctx.rho0 * g_dot;
        (f.rho[g.j] - f.rho[g.i]) - hydrostatic_jump(&f.ctx, p_h)
    }
    fn dt_bound(&self, ctx: &Context) -> Option<f64> {
        crate::delta_bound(self.delta, ctx.h, ctx.c0)
    }
    fn info(&self, _ctx: &sph_core::Context) -> TermInfo {
        TermInfo::new(if self.full {
            "fourtakas-full"
        } else {
            "fourtakas"
        })
        .num("delta", self.delta)
    }
}

crate::pairwise_diffusion_term!(Fourtakas);
