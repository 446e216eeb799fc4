//! Density diffusion of Molteni & Colagrossi (2009):
//!
//! D_i = ξ h c0 Σ_j 2 (ρ_j − ρ_i) (r_ji · ∇_iW_ij) / |r_ji|² V_j   ≈ ξ h c0 Δρ,
//!
//! with r_ji = x_j − x_i. Pairwise antisymmetric, so Σ_i V_i D_i = 0. Not
//! consistent near a free surface (the Laplacian of the hydrostatic density is
//! not zero there, which makes a tank at rest drift).
//! Reference: D. Molteni & A. Colagrossi, "A simple procedure to improve the
//! pressure evaluation in hydrodynamic context using the SPH", Comput. Phys. Commun.
//! 180 (2009) 861–872.

use sph_core::{Dim, Fields, PairGeom, Rates, Term, TermClass, TermInfo, Vector};

/// ξ h c0 Δρ in the continuity equation.
#[derive(Copy, Clone, Debug)]
pub struct MolteniColagrossi {
    /// Dimensionless coefficient ξ.
    pub xi: f64,
    /// Smoothing length h.
    pub h: f64,
    /// Reference sound speed c0.
    pub c0: f64,
}

impl<D: Dim> Term<D> for MolteniColagrossi {
    fn class(&self) -> TermClass {
        TermClass::Diffusive
    }
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut Rates<D>) {
        if !f.is_fluid(g.j) {
            return;
        }
        // r_ji · ∇_iW_ij = −r_ij · ∇_iW_ij.
        let s = -g.r_ij.dot(g.grad_w) / g.r2;
        acc.drho += self.xi * self.h * self.c0 * 2.0 * (f.rho[g.j] - f.rho[g.i]) * s * f.vol(g.j);
    }
    fn dt_bound(&self) -> Option<f64> {
        crate::delta_bound(self.xi, self.h, self.c0)
    }
    fn info(&self) -> Vec<TermInfo> {
        vec![TermInfo::new("molteni-colagrossi").num("xi", self.xi)]
    }
}
