//! δ-LES-SPH (Di Mascio et al. 2017; Antuono et al. 2021): a Smagorinsky eddy
//! viscosity in the momentum equation and a density diffusion whose coefficient
//! follows the velocity gradients, as in the seed:
//!
//! dρ̃_i/dt = −ρ̃_i Σ_j (ū_j − ū_i)·∇_iW_ij V_j + Σ_j δ_ij ψ_ij·∇_iW_ij V_j,
//! du_i/dt ∋ K (ρ0/ρ_i) Σ_j ν_ij^T π_ij ∇_iW_ij V_j,   K = 2(d + 2),
//! π_ij = (u_j − u_i)·(r_j − r_i)/|r_j − r_i|²,
//! ν_i^T = (C_S l)² ‖D_i‖,   ν_i^δ = (C_δ l)² ‖D_i‖,   ‖D‖ = √(2 D:D),
//! ν_ij^T = 2 ν_i^T ν_j^T/(ν_i^T + ν_j^T),   δ_ij = 2 ν_i^δ ν_j^δ/(ν_i^δ + ν_j^δ),
//!
//! with D the strain rate from the renormalised velocity gradient and ψ_ij the
//! δ-SPH vector 2[(ρ_j − ρ_i) − ½(⟨∇ρ⟩ᴸ_i + ⟨∇ρ⟩ᴸ_j)·(r_j − r_i)](r_j − r_i)/|r_j − r_i|²,
//! so the density term is the pairwise form of `sph_diffusion` with K_ij = δ_ij.
//! Harmonic means keep both coefficients symmetric (volume and momentum are
//! conserved) and switch the pair off when either side is at rest.
//! Choices, stated: C_S, C_δ and l are parameters; the defaults here are
//! C_S = 0.12, C_δ = 6 and l = Δx (the particle spacing, the analogue of a grid
//! LES width). Both coefficients change with the flow, so their time-step bounds
//! are checked every step: Δt ≤ K_ν h²/ν^T_max (the laminar viscous bound) and
//! Δt ≤ K_δ h²/ν^δ_max, the δ-SPH bound Δt ≤ 0.44 h/(δ c0) with δ h c0 → ν^δ;
//! K_δ is the seed's 0.44 by default (the `delta-les` preset takes 0.25: with the
//! frozen D of RK4, 0.44 is not stable on the Taylor–Green vortex,
//! docs/shifting/delta-les.md). The maxima are taken over the pair coefficients
//! ν_ij^T and δ_ij the terms apply, not over ν_i: the harmonic mean is below
//! 2 min(ν_i, ν_j), so a particle whose ‖D_i‖ alone is large (a nearly isolated
//! splash particle, whose renormalisation matrix is close to singular) does not
//! set the step of the whole run. For a uniform strain the two maxima agree.
//! References: A. Di Mascio, M. Antuono, A. Colagrossi, S. Marrone, "Smoothed particle
//! hydrodynamics method from a large eddy simulation perspective", Phys. Fluids 29
//! (2017) 035102; M. Antuono, S. Marrone, A. Di Mascio, A. Colagrossi, "Smoothed
//! particle hydrodynamics method from a large eddy simulation perspective.
//! Generalization to a quasi-Lagrangian model", Phys. Fluids 33 (2021) 015102.

use sph_core::{
    model, Context, Dim, Fields, Model, Needs, PairGeom, ParamError, Rates, Term, TermInfo,
};
use sph_diffusion::{corrected_jump, viscous_pair, viscous_pair_both, PairwiseDiffusion};

/// x².
#[inline(always)]
fn sq(x: f64) -> f64 {
    x * x
}

/// Harmonic mean 2ab/(a + b), zero when either vanishes.
#[inline(always)]
fn harmonic(a: f64, b: f64) -> f64 {
    let s = a + b;
    if s > 0.0 {
        2.0 * a * b / s
    } else {
        0.0
    }
}

/// ‖D_i‖ from the renormalised velocity gradient (computed once per particle
/// by the pre-pass).
#[inline(always)]
fn strain<D: Dim>(f: &Fields<'_, D>, i: usize) -> f64 {
    f.aux.strain[i]
}

/// The harmonic mean of ‖D_i‖ and ‖D_j‖ of a pair: both coefficients are a
/// constant times it.
#[inline(always)]
fn pair_strain<D: Dim>(f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
    harmonic(strain(f, g.i), strain(f, g.j))
}

/// The rate 1/Δt of the bound Δt ≤ k h²/ν for ν = c ‖D‖_ij.
#[inline(always)]
fn bound_rate(c: f64, k: f64, h: f64, strain_ij: f64) -> f64 {
    c * strain_ij / (k * h * h)
}

/// The Smagorinsky eddy viscosity term (Δx, ρ0, h and the bound's K_ν from the
/// run's [`Context`]); a scheme file selects it as
/// `eddy_viscosity: (cs: 0.12, l_over_dx: 1.0)`.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LesViscosity {
    /// C_S (default 0.12).
    #[serde(default = "default_cs")]
    pub cs: f64,
    /// Filter length l over the particle spacing Δx (default 1).
    #[serde(default = "one")]
    pub l_over_dx: f64,
}

fn default_cs() -> f64 {
    0.12
}
fn one() -> f64 {
    1.0
}
fn default_c_delta() -> f64 {
    6.0
}
fn default_k_delta() -> f64 {
    0.44
}

impl Default for LesViscosity {
    fn default() -> Self {
        LesViscosity {
            cs: default_cs(),
            l_over_dx: one(),
        }
    }
}

impl Model for LesViscosity {
    fn check(&self) -> Vec<ParamError> {
        let mut e: Vec<_> = model::positive(self.cs, "cs", "C_S").into_iter().collect();
        e.extend(model::positive(self.l_over_dx, "l_over_dx", "l/Δx"));
        e
    }
}

impl LesViscosity {
    /// K ν_ij^T of the pair: K = 2(d + 2) times the harmonic mean of ν_i^T, ν_j^T.
    #[inline(always)]
    fn pair_coefficient<D: Dim>(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        let nu = sq(self.cs * (self.l_over_dx * f.ctx.dx)) * pair_strain(f, g);
        2.0 * (D::N as f64 + 2.0) * nu
    }
}

impl<D: Dim> Term<D> for LesViscosity {
    fn needs(&self) -> Needs {
        Needs::STRAIN
    }
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut Rates<D>) {
        acc.du += viscous_pair(f, g, self.pair_coefficient(f, g), f.ctx.rho0);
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
        let (a, b) = viscous_pair_both(f, g, self.pair_coefficient(f, g), f.ctx.rho0);
        acc_i.du += a;
        acc_j.du += b;
    }
    fn has_flow_bound(&self) -> bool {
        true
    }
    #[inline(always)]
    fn flow_dt_rate(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        let c = sq(self.cs * (self.l_over_dx * f.ctx.dx));
        bound_rate(c, f.ctx.bounds.k_nu, f.ctx.h, pair_strain(f, g))
    }
    fn info(&self, ctx: &Context) -> Vec<TermInfo> {
        vec![TermInfo::new("les-viscosity")
            .num("cs", self.cs)
            .num("l", self.l_over_dx * ctx.dx)]
    }
}

/// The velocity-gradient density diffusion of δ-LES-SPH (Δx and h from the
/// run's [`Context`]); a scheme file selects it as
/// `density_diffusion: Les(c_delta: 6.0, l_over_dx: 1.0, k_delta: 0.44)`.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LesDiffusion {
    /// C_δ (default 6).
    #[serde(default = "default_c_delta")]
    pub c_delta: f64,
    /// Filter length l over the particle spacing Δx (default 1).
    #[serde(default = "one")]
    pub l_over_dx: f64,
    /// K_δ of the bound Δt ≤ K_δ h²/ν^δ_max (default the seed's 0.44).
    #[serde(default = "default_k_delta")]
    pub k_delta: f64,
}

impl Default for LesDiffusion {
    fn default() -> Self {
        LesDiffusion {
            c_delta: default_c_delta(),
            l_over_dx: one(),
            k_delta: default_k_delta(),
        }
    }
}

impl Model for LesDiffusion {
    fn check(&self) -> Vec<ParamError> {
        let mut e: Vec<_> = model::non_negative(self.c_delta, "c_delta", "C_δ")
            .into_iter()
            .collect();
        e.extend(model::positive(self.l_over_dx, "l_over_dx", "l/Δx"));
        e.extend(model::positive(self.k_delta, "k_delta", "K_δ"));
        e
    }
    fn is_on(&self) -> bool {
        self.c_delta > 0.0
    }
}

impl<D: Dim> PairwiseDiffusion<D> for LesDiffusion {
    fn needs(&self) -> Needs {
        Needs::GRAD_RHO.union(Needs::STRAIN)
    }
    #[inline(always)]
    fn coefficient(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        sq(self.c_delta * (self.l_over_dx * f.ctx.dx)) * pair_strain(f, g)
    }
    #[inline(always)]
    fn psi(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        corrected_jump::<D>(f.rho, &f.aux.grad_rho, g)
    }
    fn dt_bound(&self, _ctx: &Context) -> Option<f64> {
        None
    }
    fn has_flow_bound(&self) -> bool {
        true
    }
    #[inline(always)]
    fn flow_dt_rate(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        let c = sq(self.c_delta * (self.l_over_dx * f.ctx.dx));
        bound_rate(c, self.k_delta, f.ctx.h, pair_strain(f, g))
    }
    fn info(&self, ctx: &Context) -> TermInfo {
        TermInfo::new("les-diffusion")
            .num("c_delta", self.c_delta)
            .num("l", self.l_over_dx * ctx.dx)
            .num("k_delta", self.k_delta)
    }
}

sph_diffusion::pairwise_diffusion_term!(LesDiffusion);
