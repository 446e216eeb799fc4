//! Momentum viscosity of the δ-SPH scheme (Antuono et al. 2010):
//!
//! du_i/dt += α h c0 (ρ0/ρ_i) Σ_j π_ij ∇_iW_ij V_j,
//! π_ij = (u_j − u_i) · (r_j − r_i) / |r_j − r_i|²,
//!
//! applied to every pair (approaching or not); equivalent to a kinematic
//! viscosity ν = α h c0 / (2(d + 2)) for a regular distribution. π_ij is
//! symmetric and ∇_iW_ij antisymmetric, so momentum is conserved. Time-step bound
//! (the seed): Δt_v = (K_α/α) h/c0.
//! Reference: M. Antuono, A. Colagrossi, S. Marrone, D. Molteni, "Free-surface flows
//! solved by means of SPH schemes with numerical diffusive terms", Comput. Phys.
//! Commun. 181 (2010) 532–549.

use sph_core::{Context, Dim, Fields, PairGeom, Rates, Term, TermClass, TermInfo, Vector};

/// Contribution of neighbour j to c (ρ0/ρ_i) Σ_j π_ij ∇_iW_ij V_j, the pair form this
/// viscosity shares with the δ-LES eddy viscosity (c = α h c0 here, K ν_ij there).
#[inline(always)]
pub fn viscous_pair<D: Dim>(f: &Fields<'_, D>, g: &PairGeom<D>, c: f64, rho0: f64) -> D::V {
    let (i, j) = (g.i, g.j);
    // (u_j − u_i)·(r_j − r_i) = (u_i − u_j)·r_ij; zero for coincident particles.
    let pi_ij = (f.u_visc[i] - f.u_visc[j]).dot(g.r_ij) / g.r2_nonzero();
    g.grad_w * (c * rho0 / f.rho[i] * pi_ij * f.vol(j))
}

/// [`viscous_pair`] for both particles of a fluid pair: π_ji = π_ij and
/// ∇_jW_ji = −∇_iW_ij, so one π serves both sides (c symmetric in the pair).
#[inline(always)]
pub fn viscous_pair_both<D: Dim>(
    f: &Fields<'_, D>,
    g: &PairGeom<D>,
    c: f64,
    rho0: f64,
) -> (D::V, D::V) {
    let (i, j) = (g.i, g.j);
    let s = c * rho0 * (f.u_visc[i] - f.u_visc[j]).dot(g.r_ij) / g.r2_nonzero();
    (
        g.grad_w * (s * f.vol(j) / f.rho[i]),
        g.grad_w * (-s * f.vol(i) / f.rho[j]),
    )
}

/// α h c0 ρ0 Σ π_ij ∇W V_j / ρ_i (h, c0, ρ0 and the bound's K_α from the run's
/// [`Context`]); a scheme file selects it as `delta_sph_viscosity: (alpha: 0.02)`.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeltaSphViscosity {
    /// Dimensionless coefficient α.
    pub alpha: f64,
}

sph_core::coefficient_model!(DeltaSphViscosity, alpha, "α");

impl<D: Dim> Term<D> for DeltaSphViscosity {
    fn class(&self) -> TermClass {
        TermClass::Diffusive
    }
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut Rates<D>) {
        acc.du += viscous_pair(f, g, self.alpha * f.ctx.h * f.ctx.c0, f.ctx.rho0);
    }
    #[inline(always)]
    fn pair_both(
        &self,
        f: &Fields<'_, D>,
        g: &PairGeom<D>,
        _gs: &PairGeom<D>,
        acc_i: &mut Rates<D>,
        acc_j: &mut Rates<D>,
    ) {
        let (a, b) = viscous_pair_both(f, g, self.alpha * f.ctx.h * f.ctx.c0, f.ctx.rho0);
        acc_i.du += a;
        acc_j.du += b;
    }
    fn dt_bound(&self, ctx: &Context) -> Option<f64> {
        (self.alpha > 0.0).then(|| ctx.bounds.k_alpha * ctx.h / (self.alpha * ctx.c0))
    }
    fn info(&self, _ctx: &sph_core::Context) -> Vec<TermInfo> {
        vec![TermInfo::new("delta-sph-viscosity").num("alpha", self.alpha)]
    }
}
