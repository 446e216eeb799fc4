//! Laminar viscosity of Morris, Fox & Zhu (1997):
//!
//! du_i/dt = Σ_j m_j (μ_i + μ_j) / (ρ_i ρ_j) · (r_ij·∇_iW_ij) / (|r_ij|² + η²) · u_ij,
//!
//! with μ = ρν the dynamic viscosity, u_ij = u_i − u_j and η² = 0.01 h².
//! Wall neighbours enter with their ghost velocity (no-slip: 2u_w − ũ).
//!
//! The regularisation |r_ij|² + η² of Morris et al. guards against coincident
//! particles, and also lowers every pair's weight by η²/(|r_ij|² + η²): the
//! effective viscosity is ν (1 − ε) with ε the kernel-weighted mean of that
//! fraction, independent of Δx at fixed h/Δx — 1.43 % for the Wendland C2 kernel
//! at h = 2Δx on a square lattice (computed over its neighbours), the 1.5 %
//! that the steady Poiseuille centre speed runs high at every resolution
//! (`validation/poiseuille/README.md`). `Floor` regularises with max(|r_ij|², η²)
//! instead: the same guard, no bias for pairs farther apart than η = 0.1 h.
//! `Sum` (Morris et al.'s form) stays the default.
//! Time-step bound: Δt_v = K_ν h²/ν with K_ν = 0.125 (Morris et al. 1997).
//! Reference: J. P. Morris, P. J. Fox, Y. Zhu, "Modeling low Reynolds number
//! incompressible flows using SPH", J. Comput. Phys. 136 (1997) 214–226.

use sph_core::term::eta2;
use sph_core::{Context, Dim, Fields, PairGeom, Rates, Term, TermInfo, Vector};

/// How |r_ij|² is regularised in the laminar viscosity.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum ViscousRegularisation {
    /// |r_ij|² + η² (Morris et al. 1997): the effective viscosity is lowered by
    /// about 1.4 % (see the module's text).
    #[default]
    Sum,
    /// max(|r_ij|², η²): exact for pairs farther apart than η.
    Floor,
}

/// Morris et al. (1997) laminar viscosity with kinematic viscosity ν.
#[derive(Copy, Clone, Debug)]
pub struct MorrisViscosity {
    /// Kinematic viscosity ν (the fluid's; h and the bound's K_ν come from the
    /// run's [`Context`]).
    pub nu: f64,
    /// The regularisation of |r_ij|².
    pub regularisation: ViscousRegularisation,
}

impl MorrisViscosity {
    /// Morris et al.'s term, regularised as they do.
    pub fn new(nu: f64) -> Self {
        MorrisViscosity {
            nu,
            regularisation: ViscousRegularisation::Sum,
        }
    }
}

impl MorrisViscosity {
    /// (μ_i + μ_j)/(ρ_i ρ_j) · (r_ij·∇_iW_ij)/(|r_ij|² + η²) with μ = ρν, symmetric in the pair.
    #[inline(always)]
    fn factor<D: Dim>(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        let (i, j) = (g.i, g.j);
        let mu = self.nu * (f.rho[i] + f.rho[j]) / (f.rho[i] * f.rho[j]);
        let eta2 = eta2(f.ctx.h);
        let r2 = match self.regularisation {
            ViscousRegularisation::Sum => g.r2 + eta2,
            ViscousRegularisation::Floor => g.r2.max(eta2),
        };
        mu * g.r_ij.dot(g.grad_w) / r2
    }
}

impl<D: Dim> Term<D> for MorrisViscosity {
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut Rates<D>) {
        let (i, j) = (g.i, g.j);
        acc.du += (f.u_visc[i] - f.u_visc[j]) * (f.m[j] * self.factor(f, g));
    }
    // u_ji = −u_ij and r_ji·∇_jW_ji = r_ij·∇_iW_ij: one factor for both sides.
    #[inline(always)]
    fn pair_both(
        &self,
        f: &Fields<'_, D>,
        g: &PairGeom<D>,
        _gs: &PairGeom<D>,
        acc_i: &mut Rates<D>,
        acc_j: &mut Rates<D>,
    ) {
        let (i, j) = (g.i, g.j);
        let u_ij = (f.u_visc[i] - f.u_visc[j]) * self.factor(f, g);
        acc_i.du += u_ij * f.m[j];
        acc_j.du -= u_ij * f.m[i];
    }
    fn dt_bound(&self, ctx: &Context) -> Option<f64> {
        (self.nu > 0.0).then(|| ctx.bounds.k_nu * ctx.h * ctx.h / self.nu)
    }
    fn info(&self, _ctx: &sph_core::Context) -> Vec<TermInfo> {
        let reg = match self.regularisation {
            ViscousRegularisation::Sum => "sum",
            ViscousRegularisation::Floor => "floor",
        };
        vec![TermInfo::new("morris-viscosity")
            .num("nu", self.nu)
            .text("regularisation", reg)]
    }
}
