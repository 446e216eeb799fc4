//! The pairwise form that every diffusion model of this crate shares:
//!
//! D_i = Σ_j K_ij ψ_ji · 2 (r_ji · ∇_iW_ij) / (|r_ji|² + η²) V_j,   η² = 0.01 h²,
//!
//! the SPH Laplacian of Brookshaw (1985) / Cleary & Monaghan (1999) applied to the
//! difference ψ_ji that a model defines (ψ_ji = ρ_j − ρ_i gives ≈ K Δρ), with a
//! coefficient K_ij that the model defines too (ξ h c0, c_ij |r_ij|/2, Δt, ...).
//! When ψ_ji = −ψ_ij and K_ij = K_ji, the pair weights V_i V_j K_ij ψ_ji (r_ji·∇_iW)
//! are antisymmetric and Σ_i V_i D_i = 0: the diffusion moves volume between
//! particles and creates none. η² only guards coincident particles.
//!
//! A model implements [`PairwiseDiffusion`] (its ψ and K) in its own file, and
//! [`pairwise_diffusion_term!`](crate::pairwise_diffusion_term) turns it into a
//! [`sph_core::Term`] of class `Diffusive`, so that the pair arithmetic, the
//! fluid/wall selection and the routing to ρ or p exist once.

use sph_core::{Context, Dim, Fields, Needs, PairGeom, TermInfo, Vector};

/// The field a diffusion term changes.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Target {
    /// dρ/dt (density diffusion).
    Density,
    /// dp/dt (pressure diffusion, for schemes that evolve p).
    Pressure,
}

/// A diffusion model in the pairwise form of this module.
pub trait PairwiseDiffusion<D: Dim>: Copy + Send + Sync {
    /// The field the term changes.
    const TARGET: Target = Target::Density;
    /// Whether wall neighbours take part (default: fluid neighbours only).
    fn with_walls(&self) -> bool {
        false
    }
    /// Pre-pass results ψ or K read.
    fn needs(&self) -> Needs {
        Needs::NONE
    }
    /// The coefficient K_ij (symmetric in i, j).
    fn coefficient(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64;
    /// The difference ψ_ji (antisymmetric in i, j).
    fn psi(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64;
    /// The diffusive time-step bound, from the model's parameters and the shared
    /// ones.
    fn dt_bound(&self, ctx: &Context) -> Option<f64>;
    /// Whether the coefficient follows the flow and bounds the step through
    /// [`PairwiseDiffusion::flow_dt_rate`].
    fn has_flow_bound(&self) -> bool {
        false
    }
    /// The pair's bound as a rate, Δt ≤ 1/rate (see `Term::flow_dt_rate`).
    #[inline(always)]
    fn flow_dt_rate(&self, _f: &Fields<'_, D>, _g: &PairGeom<D>) -> f64 {
        0.0
    }
    /// Name and parameters.
    fn info(&self, ctx: &Context) -> TermInfo;
}

/// Contribution of neighbour j to D_i (zero for a wall neighbour unless the model
/// takes walls).
#[inline(always)]
pub fn pair_rate<D: Dim, M: PairwiseDiffusion<D>>(
    m: &M,
    f: &Fields<'_, D>,
    g: &PairGeom<D>,
) -> f64 {
    if !m.with_walls() && !f.is_fluid(g.j) {
        return 0.0;
    }
    2.0 * m.coefficient(f, g) * m.psi(f, g) * laplacian_factor(f, g) * f.vol(g.j)
}

/// (r_ji · ∇_iW_ij) / (|r_ji|² + η²), the same from both sides of the pair.
#[inline(always)]
fn laplacian_factor<D: Dim>(f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
    // r_ji · ∇_iW_ij = −r_ij · ∇_iW_ij.
    -g.r_ij.dot(g.grad_w) / (g.r2 + sph_core::term::eta2(f.ctx.h))
}

/// Contributions of a fluid–fluid pair to D_i and D_j: K_ij, the Laplacian
/// factor and ψ_ji once; particle j takes ψ_ij = −ψ_ji (the antisymmetry that
/// [`PairwiseDiffusion::psi`] requires, here exact whatever the rounding of ψ
/// from either side, so that the pair conserves volume to round-off).
#[inline(always)]
pub fn pair_rates<D: Dim, M: PairwiseDiffusion<D>>(
    m: &M,
    f: &Fields<'_, D>,
    g: &PairGeom<D>,
) -> (f64, f64) {
    let k = 2.0 * m.coefficient(f, g) * laplacian_factor(f, g);
    let psi = m.psi(f, g);
    (k * psi * f.vol(g.j), k * -psi * f.vol(g.i))
}

/// Implements [`sph_core::Term`] (class `Diffusive`, frozen in RK4) for a type that
/// implements [`PairwiseDiffusion`]: `pairwise_diffusion_term!(MolteniColagrossi);`.
#[macro_export]
macro_rules! pairwise_diffusion_term {
    ($t:ty) => {
        impl<D: sph_core::Dim> sph_core::Term<D> for $t {
            fn class(&self) -> sph_core::TermClass {
                sph_core::TermClass::Diffusive
            }
            fn needs(&self) -> sph_core::Needs {
                <$t as $crate::PairwiseDiffusion<D>>::needs(self)
            }
            // A pressure diffusion makes p evolve (its rate is stored and integrated
            // even without the EDAC pressure equation beside it).
            fn evolves(&self) -> sph_core::Evolved {
                sph_core::Evolved {
                    p: matches!(
                        <$t as $crate::PairwiseDiffusion<D>>::TARGET,
                        $crate::Target::Pressure
                    ),
                    ..Default::default()
                }
            }
            #[inline(always)]
            fn pair(
                &self,
                f: &sph_core::Fields<'_, D>,
                g: &sph_core::PairGeom<D>,
                acc: &mut sph_core::Rates<D>,
            ) {
                let r = $crate::pairwise::pair_rate::<D, $t>(self, f, g);
                match <$t as $crate::PairwiseDiffusion<D>>::TARGET {
                    $crate::Target::Density => acc.drho += r,
                    $crate::Target::Pressure => acc.dp += r,
                }
            }
            #[inline(always)]
            fn pair_both(
                &self,
                f: &sph_core::Fields<'_, D>,
                g: &sph_core::PairGeom<D>,
                _gs: &sph_core::PairGeom<D>,
                acc_i: &mut sph_core::Rates<D>,
                acc_j: &mut sph_core::Rates<D>,
            ) {
                let (ri, rj) = $crate::pairwise::pair_rates::<D, $t>(self, f, g);
                match <$t as $crate::PairwiseDiffusion<D>>::TARGET {
                    $crate::Target::Density => {
                        acc_i.drho += ri;
                        acc_j.drho += rj;
                    }
                    $crate::Target::Pressure => {
                        acc_i.dp += ri;
                        acc_j.dp += rj;
                    }
                }
            }
            fn dt_bound(&self, ctx: &sph_core::Context) -> Option<f64> {
                <$t as $crate::PairwiseDiffusion<D>>::dt_bound(self, ctx)
            }
            fn has_flow_bound(&self) -> bool {
                <$t as $crate::PairwiseDiffusion<D>>::has_flow_bound(self)
            }
            #[inline(always)]
            fn flow_dt_rate(&self, f: &sph_core::Fields<'_, D>, g: &sph_core::PairGeom<D>) -> f64 {
                // A wall pair the model does not take sets no bound.
                if !<$t as $crate::PairwiseDiffusion<D>>::with_walls(self) && !f.is_fluid(g.j) {
                    return 0.0;
                }
                <$t as $crate::PairwiseDiffusion<D>>::flow_dt_rate(self, f, g)
            }
            fn info(&self, ctx: &sph_core::Context) -> Vec<sph_core::TermInfo> {
                vec![<$t as $crate::PairwiseDiffusion<D>>::info(self, ctx)]
            }
        }
    };
}
