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
use sph_core::{Context, Dim, Evolved, Fields, PairGeom, Rates, Term, TermInfo};
use sph_terms::Continuity;

/// −ρ c0² ∇·u in the pressure equation (makes p evolve; c0 from the run's
/// [`Context`]).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct EdacPressure;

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
        acc.dp += f.ctx.c0 * f.ctx.c0 * r.drho;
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
        acc_i.dp += f.ctx.c0 * f.ctx.c0 * ri.drho;
        acc_j.dp += f.ctx.c0 * f.ctx.c0 * rj.drho;
    }
    fn info(&self, _ctx: &sph_core::Context) -> Vec<TermInfo> {
        vec![TermInfo::new("edac-pressure")]
    }
}

/// ν_e ∇²p in the pressure equation (h and c0 from the run's [`Context`]).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct EdacDamping {
    /// Dimensionless α of ν_e = α h c0 / 8.
    pub alpha: f64,
}

impl<D: Dim> PairwiseDiffusion<D> for EdacDamping {
    const TARGET: Target = Target::Pressure;
    fn with_walls(&self) -> bool {
        true
    }
    #[inline(always)]
    fn coefficient(&self, f: &Fields<'_, D>, _g: &PairGeom<D>) -> f64 {
        self.alpha * f.ctx.h * f.ctx.c0 / 8.0
    }
    #[inline(always)]
    fn psi(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        f.p[g.j] - f.p[g.i]
    }
    fn dt_bound(&self, ctx: &Context) -> Option<f64> {
        crate::delta_bound(self.alpha / 8.0, ctx.h, ctx.c0)
    }
    fn info(&self, _ctx: &sph_core::Context) -> TermInfo {
        TermInfo::new("edac").num("alpha", self.alpha)
    }
}

crate::pairwise_diffusion_term!(EdacDamping);

/// The EDAC pressure equation, compression and damping: the terms
/// ([`EdacPressure`], [`EdacDamping`]); a scheme file selects it as
/// `Edac(alpha: 0.5)`.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Edac {
    /// Dimensionless α of ν_e = α h c0 / 8 (0.5 in the paper).
    pub alpha: f64,
}

sph_core::term_as!([] Edac, |m| (EdacPressure, EdacDamping { alpha: m.alpha }));

sph_core::coefficient_model!(Edac, alpha, "α");
