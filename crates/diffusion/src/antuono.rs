//! Density diffusion of the δ-SPH scheme (Antuono et al. 2010, 2012), as in the seed:
//!
//! D_i = δ h c0 · 2 Σ_j ψ_ji (r_j − r_i) · ∇_iW_ij / |r_j − r_i|² V_j,
//! ψ_ji = (ρ_j − ρ_i) − ½ (⟨∇ρ⟩ᴸ_j + ⟨∇ρ⟩ᴸ_i) · (r_j − r_i),
//!
//! with ⟨∇ρ⟩ᴸ the renormalised density gradient of Randles & Libersky (1996),
//! computed in the renormalisation pre-pass. ψ_ji vanishes for a linear density
//! field, so the term is consistent up to the free surface (≈ δ h³ c0 Δ²ρ in the
//! bulk); it is antisymmetric in (i, j), so Σ_i V_i D_i = 0. δ ≈ 0.1–0.2 (linear
//! stability analysis of Antuono et al. 2012).
//! References: M. Antuono, A. Colagrossi, S. Marrone, D. Molteni, Comput. Phys.
//! Commun. 181 (2010) 532–549; M. Antuono, A. Colagrossi, S. Marrone, Comput. Phys.
//! Commun. 183 (2012) 2570–2580; P.W. Randles, L.D. Libersky, Comput. Methods Appl.
//! Mech. Engrg. 139 (1996) 375–408.

use crate::PairwiseDiffusion;
use sph_core::{Context, Dim, Fields, Needs, PairGeom, TermInfo, Vector};

/// The δ-SPH density diffusion (h and c0 from the run's [`Context`]); a scheme
/// file selects it as `Antuono(delta: 0.1)`.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Antuono {
    /// Dimensionless coefficient δ.
    pub delta: f64,
}

sph_core::coefficient_model!(Antuono, delta, "δ", sweep);

/// ψ_ji = (q_j − q_i) − ½ (∇q_j + ∇q_i) · (r_j − r_i) for a field q with gradients
/// `grad`: the part of the jump that a linear field does not explain. Shared by
/// the δ-SPH, Green et al. and Fatehi & Manzari terms.
#[inline(always)]
pub fn corrected_jump<D: Dim>(q: &[f64], grad: &[D::V], g: &PairGeom<D>) -> f64 {
    // r_j − r_i = −r_ij.
    (q[g.j] - q[g.i]) + 0.5 * (grad[g.j] + grad[g.i]).dot(g.r_ij)
}

impl<D: Dim> PairwiseDiffusion<D> for Antuono {
    fn needs(&self) -> Needs {
        Needs::GRAD_RHO
    }
    #[inline(always)]
    fn coefficient(&self, f: &Fields<'_, D>, _g: &PairGeom<D>) -> f64 {
        self.delta * f.ctx.h * f.ctx.c0
    }
    #[inline(always)]
    fn psi(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        corrected_jump::<D>(f.rho, &f.aux.grad_rho, g)
    }
    fn dt_bound(&self, ctx: &Context) -> Option<f64> {
        crate::delta_bound(self.delta, ctx.h, ctx.c0)
    }
    fn info(&self, _ctx: &sph_core::Context) -> TermInfo {
        TermInfo::new("antuono").num("delta", self.delta)
    }
}

crate::pairwise_diffusion_term!(Antuono);
