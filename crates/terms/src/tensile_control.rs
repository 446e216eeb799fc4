//! Tensile instability control (TIC) of δ⁺-SPH (Sun, Colagrossi, Marrone & Zhang
//! 2017, §2.3), on the sum form of the pressure gradient:
//!
//! du_i/dt = −(1/ρ_i) Σ_j F_ij ∇_iW_ij V_j,
//!
//! F_ij = p_j + p_i   if p_i ≥ 0, or i in the free-surface region,
//! F_ij = p_j − p_i   if p_i < 0 and i not in the free-surface region.
//!
//! In the bulk a particle in tension sees Σ_j (p_j − p_i) ∇W V_j, a gradient
//! estimate that is zero for a uniform pressure whatever the particle
//! distribution, instead of the sum form's attraction 2p_i Σ_j ∇W V_j towards its
//! denser side, the tensile instability by which particles clump where p < 0. At
//! the free surface, where the pressure is near zero and the kernel truncated,
//! the sum form (and its balance of the missing neighbours) is kept. The
//! pressure gradient becomes non-conservative in the bulk where p < 0 (the pair
//! forces of i and j differ there); Sun et al. accept this loss where it is
//! active.
//!
//! The same switch is applied to the symmetric form, p_i/ρ_i² → |p_i|/ρ_i².
//! The free-surface region (a free-surface particle, or one with a free-surface
//! fluid neighbour) is the one the δ⁺ shifting uses (`sph_shifting`); the solver
//! fills it after the free-surface detection when a term asks for
//! `Needs::SURFACE_REGION`, with or without shifting.
//!
//! Reference: P.N. Sun, A. Colagrossi, S. Marrone, A.M. Zhang, "The δplus-SPH
//! model: simple procedures for a further improvement of the SPH scheme", Comput.
//! Methods Appl. Mech. Engrg. 315 (2017) 25–49.

use sph_core::{Dim, Fields};

/// The own-pressure factor of particle i in its pair sums: `value` (p_i or
/// p_i/ρ_i²) where the sum form is kept, |value| in the bulk in tension.
#[inline(always)]
pub fn own_pressure<D: Dim>(f: &Fields<'_, D>, i: usize, value: f64) -> f64 {
    if f.aux.surface_region[i] {
        value
    } else {
        value.abs()
    }
}
