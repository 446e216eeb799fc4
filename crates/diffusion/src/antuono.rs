//! Density diffusion of the δ-SPH scheme (Antuono et al. 2010, 2012), as in the seed:
//!
//! D_i = δ h c0 · 2 Σ_j ψ_ji (r_j − r_i) · ∇_iW_ij / |r_j − r_i|² V_j,
//! ψ_ji = (ρ_j − ρ_i) − ½ (⟨∇ρ⟩ᴸ_j + ⟨∇ρ⟩ᴸ_i) · (r_j − r_i),
//!
//! with ⟨∇ρ⟩ᴸ the renormalised density gradient of Randles & Libersky (1996),
//! computed in the renormalisation pre-pass. ψ_ji vanishes for a linear density
//! field, so the term is consistent up to the free surface (≈ δ h³ c0 Δ²ρ in the
//! bulk); it is antisymmetric in (i, j), so Σ_i V_i D_i = 0. δ ≈ 0.1.
//! References: M. Antuono, A. Colagrossi, S. Marrone, D. Molteni, Comput. Phys.
//! Commun. 181 (2010) 532–549; M. Antuono, A. Colagrossi, S. Marrone, Comput. Phys.
//! Commun. 183 (2012) 2570–2580.

use sph_core::{Dim, Fields, Needs, PairGeom, Rates, Term, TermClass, TermInfo, Vector};

/// The δ-SPH density diffusion.
#[derive(Copy, Clone, Debug)]
pub struct Antuono {
    /// Dimensionless coefficient δ.
    pub delta: f64,
    /// Smoothing length h.
    pub h: f64,
    /// Reference sound speed c0.
    pub c0: f64,
}

impl<D: Dim> Term<D> for Antuono {
    fn class(&self) -> TermClass {
        TermClass::Diffusive
    }
    fn needs(&self) -> Needs {
        Needs::GRAD_RHO
    }
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut Rates<D>) {
        let (i, j) = (g.i, g.j);
        if !f.is_fluid(j) {
            return;
        }
        let gr = &f.aux.grad_rho;
        // r_j − r_i = −r_ij.
        let psi = (f.rho[j] - f.rho[i]) + 0.5 * (gr[j] + gr[i]).dot(g.r_ij);
        let s = -g.r_ij.dot(g.grad_w) / g.r2;
        acc.drho += self.delta * self.h * self.c0 * 2.0 * psi * s * f.vol(j);
    }
    fn dt_bound(&self) -> Option<f64> {
        crate::delta_bound(self.delta, self.h, self.c0)
    }
    fn info(&self) -> Vec<TermInfo> {
        vec![TermInfo::new("antuono").num("delta", self.delta)]
    }
}
