//! Artificial viscosity of Monaghan & Gingold (1983), in the form of Monaghan (1992):
//!
//! du_i/dt = −Σ_j m_j Π_ij ∇_iW_ij,
//! Π_ij = −α c̄_ij μ_ij / ρ̄_ij  if u_ij·r_ij < 0, else 0,
//! μ_ij = h u_ij·r_ij / (|r_ij|² + η²),  η² = 0.01 h²,
//!
//! with u_ij = u_i − u_j, c̄_ij and ρ̄_ij the pair means of sound speed and density.
//! Wall neighbours enter with their ghost velocity (Adami et al. 2012).
//! Time-step bound (the seed): Δt_v = (K_α/α) h/c0 with K_α = 1.
//! References: J. J. Monaghan & R. A. Gingold, "Shock simulation by the particle
//! method SPH", J. Comput. Phys. 52 (1983) 374–389; J. J. Monaghan, Annu. Rev.
//! Astron. Astrophys. 30 (1992) 543–574.

use sph_core::term::eta2;
use sph_core::{Context, Dim, Fields, PairGeom, Rates, Term, TermClass, TermInfo, Vector};

/// Monaghan–Gingold artificial viscosity with coefficient α.
///
/// h and the bound's c0 and K_α come from the run's [`Context`]; a scheme file
/// selects it as `artificial_viscosity: (alpha: 0.02)`.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArtificialViscosity {
    /// Dimensionless coefficient α.
    pub alpha: f64,
}

sph_core::coefficient_model!(ArtificialViscosity, alpha, "α");

impl ArtificialViscosity {
    /// Π_ij = −α c̄ h (u_ij·r_ij)⁻ / ((r² + η²) ρ̄), with c̄ and ρ̄ the pair means
    /// (one division), symmetric in i and j.
    #[inline(always)]
    fn pi<D: Dim>(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        let (i, j) = (g.i, g.j);
        let u_ij = f.u_visc[i] - f.u_visc[j];
        // Branch-free: receding pairs (u_ij·r_ij ≥ 0) get ur = 0, hence Π_ij = 0.
        let ur = u_ij.dot(g.r_ij).min(0.0);
        let c_bar = 0.5 * (f.c(i) + f.c(j));
        let rho_bar = 0.5 * (f.rho[i] + f.rho[j]);
        let h = f.ctx.h;
        -self.alpha * c_bar * h * ur / ((g.r2 + eta2(h)) * rho_bar)
    }
}

impl<D: Dim> Term<D> for ArtificialViscosity {
    fn class(&self) -> TermClass {
        TermClass::Diffusive
    }
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut Rates<D>) {
        acc.du -= g.grad_w * (f.m[g.j] * self.pi(f, g));
    }
    // Π_ij = Π_ji: once for both sides, ∇_jW_ji = −∇_iW_ij.
    #[inline(always)]
    fn pair_both(
        &self,
        f: &Fields<'_, D>,
        g: &PairGeom<D>,
        _gs: &PairGeom<D>,
        acc_i: &mut Rates<D>,
        acc_j: &mut Rates<D>,
    ) {
        let pi = self.pi(f, g);
        acc_i.du -= g.grad_w * (f.m[g.j] * pi);
        acc_j.du += g.grad_w * (f.m[g.i] * pi);
    }
    fn dt_bound(&self, ctx: &Context) -> Option<f64> {
        (self.alpha > 0.0).then(|| ctx.bounds.k_alpha * ctx.h / (self.alpha * ctx.c0))
    }
    fn info(&self, _ctx: &sph_core::Context) -> Vec<TermInfo> {
        vec![TermInfo::new("artificial-viscosity").num("alpha", self.alpha)]
    }
}
