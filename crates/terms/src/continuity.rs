//! Continuity equation, in the form of the seed document:
//!
//! dρ_i/dt = −ρ_i ⟨∇·u⟩_i = −ρ_i Σ_j (u_j − u_i) · ∇_iW_ij V_j,   V_j = m_j / ρ_j.
//!
//! Reference: M. Antuono, A. Colagrossi, S. Marrone, D. Molteni, "Free-surface flows
//! solved by means of SPH schemes with numerical diffusive terms", Comput. Phys.
//! Commun. 181 (2010) 532–549 (the continuity equation of the δ-SPH system).
//! Wall neighbours enter with their prescribed velocity.

use sph_core::{Dim, Evolved, Fields, PairGeom, Rates, Term, TermInfo, Vector};

/// −ρ_i ⟨∇·u⟩_i.
#[derive(Copy, Clone, Debug, Default)]
pub struct Continuity;

impl<D: Dim> Term<D> for Continuity {
    fn evolves(&self) -> Evolved {
        Evolved {
            rho: true,
            ..Default::default()
        }
    }
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut Rates<D>) {
        let u_ji = f.u[g.j] - f.u[g.i];
        acc.drho -= f.rho[g.i] * u_ji.dot(g.grad_w) * f.vol(g.j);
    }
    // (u_i − u_j)·∇_jW_ji = (u_j − u_i)·∇_iW_ij: one dot product for both sides.
    #[inline(always)]
    fn pair_both(
        &self,
        f: &Fields<'_, D>,
        g: &PairGeom<D>,
        _gs: &PairGeom<D>,
        acc_i: &mut Rates<D>,
        acc_j: &mut Rates<D>,
    ) {
        let d = (f.u[g.j] - f.u[g.i]).dot(g.grad_w);
        acc_i.drho -= f.rho[g.i] * d * f.vol(g.j);
        acc_j.drho -= f.rho[g.j] * d * f.vol(g.i);
    }
    fn info(&self, _ctx: &sph_core::Context) -> Vec<TermInfo> {
        vec![TermInfo::new("continuity")]
    }
}
