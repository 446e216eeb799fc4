//! The acoustic damper term of δ⁺-SPH (Sun, Pilloton, Antuono & Colagrossi 2023;
//! the seed, "Diffusion and acoustic noise: the acoustic damper"):
//!
//! F^ad_i = α₂ ρ0 c0 h Σ_j (ċ_j + ċ_i) ∇_iW_ij V_j ≃ ξ ∇(∇·u),   ξ = α₂ ρ0 c0 h,
//! ċ_k = −ρ̇_k/ρ_k = Σ_l u_lk · ∇_kW_kl V_l ≃ ∇·u,
//!
//! added to ρ_i du_i/dt: a bulk viscosity that damps the compression (acoustic)
//! part of the velocity field and leaves its divergence-free part alone; like the
//! Monaghan–Gingold viscosity, ξ → 0 with h. α₂ is dimensionless.
//!
//! ċ without a second full pass: ċ_k is the divergence sum Σ_l (u_l − u_k)·∇W V_l,
//! accumulated in the renormalisation pre-pass (one dot product per pair) that the
//! δ⁺ free-surface detection runs anyway; the momentum part is one more pair term in
//! the fused pass. The ċ of the stage is used, as the seed writes it (not ρ̇ of the
//! previous stage).
//! Wall neighbours enter with ċ_j = ċ_i (zero normal gradient of ∇·u at the wall,
//! as the pressure of the wall model completes the support): the pair adds
//! 2ċ_i ∇W V_j, which with the fluid part keeps Σ_j (ċ_j + ċ_i)∇W V_j ≈ ∇ċ near walls.
//! Between fluid particles the pair force is antisymmetric (momentum conserved).
//! Class `Diffusive` (frozen through the stages of RK4, with the diffusion).
//! Time-step bound: for a mode u = û e^{ik·x} on a lattice, ċ = i S(k) û and F^ad/ρ =
//! −α₂ c0 h S(k)² û, with S(k) the symbol of the SPH derivative Σ sin(k r)∂W V; its
//! maximum is 1.10/h (Wendland C2, h/Δx = 1.3 to 2: 1.10–1.13/h), so the largest rate
//! is 1.21–1.29 α₂ c0/h. The damper is frozen through the stages (a forward-Euler
//! step for this part), stable for Δt ≤ 2/rate ≈ 1.55 h/(α₂ c0); the bound takes about
//! half of it, Δt ≤ K_ad h/(α₂ c0) with K_ad = 0.8. (The viscous bound K_ν h²/ν with
//! ν = α₂ c0 h would be 0.125 h/(α₂ c0): six times smaller than needed, as the
//! damper's two first-derivative stencil does not see the highest modes of a Laplacian.)
//! Reference: P.N. Sun, C. Pilloton, M. Antuono, A. Colagrossi, "Inclusion of an
//! acoustic damper term in weakly-compressible SPH models", J. Comput. Phys. 483
//! (2023) 112056.

use sph_core::{Context, Dim, Fields, Needs, PairGeom, Rates, Term, TermClass, TermInfo};

/// α₂ ρ0 c0 h Σ (ċ_j + ċ_i) ∇W V_j / ρ_i (ρ0, c0 and h from the run's
/// [`Context`]); a scheme file selects it as `acoustic_damper: (alpha2: 1.0)`.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AcousticDamper {
    /// Dimensionless coefficient α₂.
    pub alpha2: f64,
}

sph_core::coefficient_model!(AcousticDamper, alpha2, "α₂");

/// K_ad of the time-step bound Δt ≤ K_ad h/(α₂ c0).
pub const K_AD: f64 = 0.8;

impl<D: Dim> Term<D> for AcousticDamper {
    fn class(&self) -> TermClass {
        TermClass::Diffusive
    }
    fn needs(&self) -> Needs {
        // ċ rides in the renormalisation pre-pass.
        Needs::DIV_U.union(Needs::RENORMALISATION)
    }
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut Rates<D>) {
        let c = &f.aux.div_u;
        let ci = c[g.i];
        let cj = if f.is_fluid(g.j) { c[g.j] } else { ci };
        let xi = self.alpha2 * f.ctx.rho0 * f.ctx.c0 * f.ctx.h;
        acc.du += g.grad_w * (xi * (ci + cj) * f.vol(g.j) / f.rho[g.i]);
    }
    // Both fluid: ċ_i + ċ_j is symmetric and ∇_jW_ji = −∇_iW_ij.
    #[inline(always)]
    fn pair_both(
        &self,
        f: &Fields<'_, D>,
        g: &PairGeom<D>,
        _gs: &PairGeom<D>,
        acc_i: &mut Rates<D>,
        acc_j: &mut Rates<D>,
    ) {
        let c = &f.aux.div_u;
        let s = self.alpha2 * f.ctx.rho0 * f.ctx.c0 * f.ctx.h * (c[g.i] + c[g.j]);
        acc_i.du += g.grad_w * (s * f.vol(g.j) / f.rho[g.i]);
        acc_j.du -= g.grad_w * (s * f.vol(g.i) / f.rho[g.j]);
    }
    fn dt_bound(&self, ctx: &Context) -> Option<f64> {
        (self.alpha2 > 0.0).then(|| K_AD * ctx.h / (self.alpha2 * ctx.c0))
    }
    fn info(&self, _ctx: &sph_core::Context) -> Vec<TermInfo> {
        vec![TermInfo::new("acoustic-damper").num("alpha2", self.alpha2)]
    }
}
