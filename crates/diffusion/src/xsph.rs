//! XSPH velocity correction of Monaghan (1989): particles move with a velocity
//! smoothed over their neighbours,
//!
//! dx_i/dt = u_i + ε Σ_j (m_j / ρ̄_ij) (u_j − u_i) W_ij,   ρ̄_ij = (ρ_i + ρ_j)/2,
//!
//! which orders the particle motion without changing the momentum equation (the
//! correction is antisymmetric, so Σ_i m_i δu_i = 0). ε ≈ 0.5. One of the early
//! remedies for noisy WCSPH, listed with artificial viscosity in the seed.
//! Fluid neighbours only.
//! Reference: J.J. Monaghan, "On the problem of penetration in particle methods",
//! J. Comput. Phys. 82 (1989) 1–15.

use sph_core::{Dim, Fields, Model, PairGeom, ParamError, Rates, Term, TermInfo};

/// ε Σ m_j/ρ̄_ij (u_j − u_i) W_ij added to dx/dt; a scheme file selects it as
/// `xsph: (epsilon: 0.5)`.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Xsph {
    /// ε.
    pub epsilon: f64,
}

impl Model for Xsph {
    fn check(&self) -> Vec<ParamError> {
        let e = self.epsilon;
        (!(0.0..=1.0).contains(&e))
            .then(|| ParamError::new("epsilon", format!("expected 0 ≤ ε ≤ 1, found {e}")))
            .into_iter()
            .collect()
    }
    fn is_on(&self) -> bool {
        self.epsilon > 0.0
    }
}

impl<D: Dim> Term<D> for Xsph {
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut Rates<D>) {
        if !f.is_fluid(g.j) {
            return;
        }
        let rho_bar = 0.5 * (f.rho[g.i] + f.rho[g.j]);
        acc.dx += (f.u[g.j] - f.u[g.i]) * (self.epsilon * f.m[g.j] / rho_bar * g.w);
    }
    // Both particles are fluid; u_ij W_ij changes sign, ρ̄_ij does not.
    #[inline(always)]
    fn pair_both(
        &self,
        f: &Fields<'_, D>,
        g: &PairGeom<D>,
        _gs: &PairGeom<D>,
        acc_i: &mut Rates<D>,
        acc_j: &mut Rates<D>,
    ) {
        let rho_bar = 0.5 * (f.rho[g.i] + f.rho[g.j]);
        let d = (f.u[g.j] - f.u[g.i]) * (self.epsilon / rho_bar * g.w);
        acc_i.dx += d * f.m[g.j];
        acc_j.dx -= d * f.m[g.i];
    }
    fn info(&self, _ctx: &sph_core::Context) -> Vec<TermInfo> {
        vec![TermInfo::new("xsph").num("epsilon", self.epsilon)]
    }
}
