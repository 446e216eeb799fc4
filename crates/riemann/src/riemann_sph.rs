//! The Riemann fluxes of the quasi-Lagrangian scheme with higher-order diffusive
//! terms (the seed, "Recent advances in the use of Riemann solvers in SPH"):
//!
//! Θ^ρ_i = −ρ_i Σ_j (2u_E − (u_i + u_j)) · ∇_iW_ij V_j,
//! Θ^u_i = −Σ_j [2P_E − (P_i + P_j)] ∇_iW_ij V_j,
//!
//! added to the continuity equation and to ρ_i du_i/dt in place of the δ-SPH
//! diffusion and the artificial viscosity, inside the quasi-Lagrangian system
//! (particles moved with u + δu and the consistent terms, from `sph-shifting`).
//! u_E = u_E e_ij (+ a tangential part that ∇_iW_ij ∥ e_ij does not see) and P_E
//! solve the pair's Riemann problem ([`crate::pvrs`]) between the interface states
//! ([`crate::muscl`]): pressure and the velocity component along e_ij, each
//! reconstructed from its renormalised gradient (⟨∇P⟩ᴸ, ⟨∇u⟩ᴸ).
//!
//! With the standard terms −ρ_i Σ u_ji·∇W V_j and −Σ (P_i + P_j)∇W V_j the sums
//! become 2ρ_i Σ (u_i − u_E)·∇W V_j and −2 Σ P_E ∇W V_j: the Riemann-SPH form of
//! Vila (1999) and Zhang, Hu & Adams (2017). Without reconstruction (first order)
//! 2u_E − (u_i + u_j) = (P_i − P_j)/(ρ̄c̄) and 2P_E − (P_i + P_j) = ρ̄c̄ (u_i − u_j)·e_ij:
//! a Ferrari-type pressure diffusion and a Monaghan-type viscosity with coefficient
//! of order c h (Parshikov et al. 2000). With MUSCL both act on the unexplained part
//! of the jumps only, which the seed expands as Θ^ρ = O(R² Δ(∇·u)) + O(R³ Δ²P) and
//! Θ^u = O(R² ∇ΔP) + O(R³ Δ²u): higher order than artificial viscosity.
//!
//! Pairs: Θ^u acts on fluid and wall neighbours (a wall side is first order, with
//! the ghost velocity and extrapolated pressure of the wall model, so that the
//! normal velocity is mirrored); Θ^ρ acts between fluid particles, like the density
//! diffusion terms (the wall pressure has no gradient to reconstruct with). Both are
//! antisymmetric in the pair: fluid volume Σ V_i Θ^ρ_i/ρ_i and momentum Σ V_i Θ^u_i
//! are conserved to round-off between fluid particles.
//! Class `Diffusive`: frozen through the stages of RK4 like the terms it replaces.
//! Time-step bound: the coefficient ½ c̄ |r_ij| ≤ ½ c0 R of the upwind (Ferrari)
//! flux, Δt ≤ 0.44 (2h/R) h/c0.
//! References: J.P. Vila, Math. Models Methods Appl. Sci. 9 (1999) 161–209;
//! A.N. Parshikov, S.A. Medin, I.I. Loukashenko, V.A. Milekhin, Int. J. Impact Eng.
//! 24 (2000) 779–796; C. Zhang, X.Y. Hu, N.A. Adams, J. Comput. Phys. 335 (2017)
//! 605–620.

use crate::muscl::Reconstruction;
use crate::pvrs::{pvrs, Side};
use sph_core::{
    Context, Dim, Fields, Matrix, Model, Needs, PairGeom, ParamError, Rates, Term, TermClass,
    TermInfo, Vector,
};

/// The Θ^ρ and Θ^u fluxes (the bound's h, c0 and support R from the run's
/// [`Context`]); a scheme file selects them as
/// `riemann: (reconstruction: Muscl(VanLeer), low_dissipation: 3.0)`.
#[derive(Copy, Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RiemannSph {
    /// Interface states: `FirstOrder` or `Muscl(limiter)` (default `Muscl(VanLeer)`).
    #[serde(default)]
    pub reconstruction: Reconstruction,
    /// η of the low-dissipation limiter of Zhang, Hu & Adams 2017 (3 in the
    /// paper; off when absent).
    #[serde(default)]
    pub low_dissipation: Option<f64>,
}

impl Model for RiemannSph {
    fn check(&self) -> Vec<ParamError> {
        match self.low_dissipation {
            Some(eta) if !(eta > 0.0 && eta.is_finite()) => vec![ParamError::new(
                "low_dissipation",
                format!("expected η > 0, found {eta}"),
            )],
            _ => Vec::new(),
        }
    }
}

/// The pair's Riemann solution and the particle values it is compared with.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct PairFlux {
    /// 2u_E − (u_i + u_j)·e_ij (0 for a wall neighbour: Θ^ρ is fluid–fluid).
    pub du: f64,
    /// 2P_E − (P_i + P_j).
    pub dp: f64,
}

impl RiemannSph {
    /// The Riemann problem of pair (i, j).
    #[inline(always)]
    pub fn flux<D: Dim>(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> PairFlux {
        let (i, j) = (g.i, g.j);
        let fluid_j = f.is_fluid(j);
        // e_ij from i to j, r_ji = x_j − x_i = −r_ij.
        let r_ji = -g.r_ij;
        // Coincident particles (r = 0): e = 0 and the pair adds nothing (∇W = 0),
        // instead of 0/0.
        let e = r_ji * (1.0 / g.r_nonzero());
        let uj = if fluid_j { f.u[j] } else { f.u_visc[j] };
        let (ui_n, uj_n) = (f.u[i].dot(e), uj.dot(e));
        let (pi, pj) = (f.p[i], f.p[j]);
        let (l, r) = match self.reconstruction {
            Reconstruction::Muscl(_) if fluid_j => {
                let (gu, gp) = (&f.aux.grad_u, &f.aux.grad_p);
                let (ul, ur) = self.reconstruction.states(
                    ui_n,
                    uj_n,
                    gu[i].mul_vec(r_ji).dot(e),
                    gu[j].mul_vec(r_ji).dot(e),
                );
                let (pl, pr) = self
                    .reconstruction
                    .states(pi, pj, gp[i].dot(r_ji), gp[j].dot(r_ji));
                (Side { u: ul, p: pl }, Side { u: ur, p: pr })
            }
            _ => (Side { u: ui_n, p: pi }, Side { u: uj_n, p: pj }),
        };
        let c_bar = 0.5 * (f.c(i) + f.c(j));
        let z = 0.5 * (f.rho[i] + f.rho[j]) * c_bar;
        let (u_e, p_e) = pvrs(l, r, z, c_bar, self.low_dissipation);
        PairFlux {
            du: if fluid_j {
                2.0 * u_e - (ui_n + uj_n)
            } else {
                0.0
            },
            dp: 2.0 * p_e - (pi + pj),
        }
    }
}

impl<D: Dim> Term<D> for RiemannSph {
    fn class(&self) -> TermClass {
        TermClass::Diffusive
    }
    fn needs(&self) -> Needs {
        match self.reconstruction {
            Reconstruction::FirstOrder => Needs::NONE,
            Reconstruction::Muscl(_) => Needs::GRAD_P.union(Needs::GRAD_U),
        }
    }
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut Rates<D>) {
        let flux = self.flux(f, g);
        let vj = f.vol(g.j);
        // (2u_E − (u_i + u_j)) · ∇_iW_ij = flux.du (e_ij · ∇_iW_ij): ∇_iW_ij ∥ e_ij.
        let e_grad = -g.r_ij.dot(g.grad_w) / g.r_nonzero();
        acc.drho -= f.rho[g.i] * flux.du * e_grad * vj;
        acc.du += g.grad_w * (-flux.dp * vj / f.rho[g.i]);
    }
    // The pair's Riemann problem seen from j is the mirrored one (L and R swapped,
    // velocities along −e): u_E changes sign, P_E does not, so du changes sign and dp
    // does not; e_grad is the same from both sides. One solution serves both.
    #[inline(always)]
    fn pair_both(
        &self,
        f: &Fields<'_, D>,
        g: &PairGeom<D>,
        _gs: &PairGeom<D>,
        acc_i: &mut Rates<D>,
        acc_j: &mut Rates<D>,
    ) {
        let flux = self.flux(f, g);
        let (i, j) = (g.i, g.j);
        let e_grad = -g.r_ij.dot(g.grad_w) / g.r_nonzero();
        acc_i.drho -= f.rho[i] * flux.du * e_grad * f.vol(j);
        acc_j.drho += f.rho[j] * flux.du * e_grad * f.vol(i);
        acc_i.du += g.grad_w * (-flux.dp * f.vol(j) / f.rho[i]);
        acc_j.du += g.grad_w * (flux.dp * f.vol(i) / f.rho[j]);
    }
    fn dt_bound(&self, ctx: &Context) -> Option<f64> {
        sph_diffusion::delta_bound(ctx.radius / (2.0 * ctx.h), ctx.h, ctx.c0)
    }
    fn info(&self, _ctx: &sph_core::Context) -> Vec<TermInfo> {
        let mut t =
            TermInfo::new("riemann-pvrs").text("reconstruction", self.reconstruction.name());
        if let Reconstruction::Muscl(l) = self.reconstruction {
            t = t.text("limiter", l.name());
        }
        if let Some(eta) = self.low_dissipation {
            t = t.num("low_dissipation_eta", eta);
        }
        vec![t]
    }
}
