//! Entropically damped artificial compressibility (EDAC) of Ramachandran & Puri
//! (2019), after Clausen (2013): the pressure is a state variable with its own
//! evolution equation instead of the closure p = f(ρ),
//!
//! dp_i/dt = −ρ_i c0² ⟨∇·u⟩_i + ν_e ⟨∇²p⟩_i,   ν_e = α h c0 / 8,
//! −ρ_i c0² ⟨∇·u⟩_i = −ρ_i c0² Σ_j (u_j − u_i) · ∇_iW_ij V_j,
//! ⟨∇²p⟩_i = 2 Σ_j (p_j − p_i) (r_ji · ∇_iW_ij) / |r_ji|² V_j,
//!
//! so the diffusion acts on p (the seed: "diffusion in the equation of the
//! pressure field, in place of the density field"). The density keeps its
//! continuity equation (it gives the particle volumes). α = 0.5 in the paper.
//! Wall neighbours take part in the damping with their extrapolated pressure.
//! The damping is written in the pairwise form every diffusion of this crate
//! shares (uniform-volume form of the paper's (V_i² + V_j²)/m_i η̃_ij weight, with
//! η_i = ρ_i ν_e), which keeps Σ_i V_i dp_i = 0 for the damping exactly.
//! Split in two terms: the compression part is standard (evaluated every stage),
//! the damping is diffusive (frozen in RK4 with frozen diffusion).
//! References: P. Ramachandran, K. Puri, "Entropically damped artificial
//! compressibility for SPH", Comput. Fluids 179 (2019) 579–594; J.R. Clausen,
//! Phys. Rev. E 87 (2013) 013309.

use crate::{PairwiseDiffusion, Target};
use sph_core::{Dim, Evolved, Fields, PairGeom, Rates, Term, TermInfo};
use sph_terms::Continuity;

/// −ρ c0² ∇·u in the pressure equation (makes p evolve).
#[derive(Copy, Clone, Debug)]
pub struct EdacPressure {
    /// Reference sound speed c0.
    pub c0: f64,
}

impl<D: Dim> Term<D> for EdacPressure {
    fn evolves(&self) -> Evolved {
        Evolved {
            p: true,
            ..Default::default()
        }
    }
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut Rates<D>) {
        // c0² times the continuity rate −ρ_i (u_j − u_i)·∇W V_j.
        let mut r = Rates::<D>::default();
        Term::<D>::pair(&Continuity, f, g, &mut r);
        acc.dp += self.c0 * self.c0 * r.drho;
    }
    #[inline(always)]
    fn pair_both(
        &self,
        f: &Fields<'_, D>,
        g: &PairGeom<D>,
        gs: &PairGeom<D>,
        acc_i: &mut Rates<D>,
        acc_j: &mut Rates<D>,
    ) {
        let (mut ri, mut rj) = (Rates::<D>::default(), Rates::<D>::default());
        Term::<D>::pair_both(&Continuity, f, g, gs, &mut ri, &mut rj);
        acc_i.dp += self.c0 * self.c0 * ri.drho;
        acc_j.dp += self.c0 * self.c0 * rj.drho;
    }
    fn info(&self) -> Vec<TermInfo> {
        vec![TermInfo::new("edac-pressure")]
    }
}

/// ν_e ∇²p in the pressure equation.
#[derive(Copy, Clone, Debug)]
pub struct EdacDamping {
    /// Dimensionless α of ν_e = α h c0 / 8.
    pub alpha: f64,
    /// Smoothing length h.
    pub h: f64,
    /// Reference sound speed c0.
    pub c0: f64,
}

impl<D: Dim> PairwiseDiffusion<D> for EdacDamping {
    const TARGET: Target = Target::Pressure;
    fn h(&self) -> f64 {
        self.h
    }
    fn with_walls(&self) -> bool {
        true
    }
    #[inline(always)]
    fn coefficient(&self, _f: &Fields<'_, D>, _g: &PairGeom<D>) -> f64 {
        self.alpha * self.h * self.c0 / 8.0
    }
    #[inline(always)]
    fn psi(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        f.p[g.j] - f.p[g.i]
    }
    fn dt_bound(&self) -> Option<f64> {
        crate::delta_bound(self.alpha / 8.0, self.h, self.c0)
    }
    fn info(&self) -> TermInfo {
        TermInfo::new("edac").num("alpha", self.alpha)
    }
}

crate::pairwise_diffusion_term!(EdacDamping);

/// The EDAC pressure equation: compression and damping.
pub type Edac = (EdacPressure, EdacDamping);

/// The EDAC pair of terms for α, h and c0.
pub fn edac(alpha: f64, h: f64, c0: f64) -> Edac {
    (EdacPressure { c0 }, EdacDamping { alpha, h, c0 })
}
