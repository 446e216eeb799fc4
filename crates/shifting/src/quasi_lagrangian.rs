//! The consistent quasi-Lagrangian (ALE) terms of particles advected with u + δu,
//! in the seed's system with constant masses, V_i = m_0i/ρ_i (Sun et al. 2019;
//! Antuono et al. 2021):
//!
//! dρ_i/dt = −ρ_i ⟨div(u + δu)⟩_i + ⟨div(ρ δu)⟩_i + D_i^ρ,
//! du_i/dt = −⟨∇p⟩_i/ρ_i + ⟨div T^v⟩_i/ρ_i + g + ⟨div(u ⊗ δu)⟩_i − u_i ⟨div δu⟩_i,
//! dr_i/dt = u_i + δu_i,
//!
//! and, as the δ-ALE-SPH option, the mass equation dm_i/dt = m_i ⟨div(ρ δu)⟩_i/ρ_i.
//! This term adds what the shifting changes; the continuity term already gives
//! −ρ_i ⟨div u⟩_i. Discretisation:
//!
//! −ρ_i ⟨div δu⟩_i + ⟨div(ρ δu)⟩_i = Σ_j (ρ_j − ρ_i) (δu_j · ∇_iW_ij) V_j,
//! ⟨div(u⊗δu)⟩_i − u_i⟨div δu⟩_i ≈ (1/ρ_i)[⟨div(ρ u⊗δu)⟩_i − u_i ⟨div(ρ δu)⟩_i]
//!                              = (1/ρ_i) Σ_j m_j (u_j − u_i) (δu_j · ∇_iW_ij),
//! dm_i/dt = V_i Σ_j (ρ_j δu_j + ρ_i δu_i)·∇_iW_ij V_j.
//!
//! Choices, stated (the seed's ⟨·⟩_i leaves the operators open):
//! * in the density equation both divergences take the difference form
//!   ⟨div f⟩_i = Σ_j (f_j − f_i)·∇_iW_ij V_j, which gives the continuum δu·∇ρ with no
//!   zeroth-order part. The sum form of Sun et al. for ⟨div(ρδu)⟩ leaves
//!   2 ρ_i δu_i · Σ_j ∇_iW_ij V_j, which does not vanish at a free surface or in a
//!   disordered bulk (where δu is along −Σ_j ∇_iW_ij V_j, it is a systematic
//!   density loss): with it the dam break of `validation/dambreak` went unstable
//!   (ρ out of ρ0 (1 ± 0.3) at t = 0.99 s);
//! * the momentum correction is the seed's expression written through ρ-weighted
//!   divergences, equal to it in the continuum. It is the same operator as δ-ALE's
//!   (d(m u)/dt − u dm/dt)/m, so the two forms differ only by the mass equation; it
//!   vanishes for a uniform velocity (Galilean invariance); and its momentum
//!   balance is exact:
//!   - with the mass equation, Σ_i (m_i du_i/dt + u_i dm_i/dt) = 0 and
//!     Σ_i dm_i/dt = 0 (pairwise antisymmetric sums; the mass flux keeps the sum
//!     form for that reason);
//!   - with constant masses, Σ_i m_i du_i/dt = −Σ_i u_i ṁ_i, ṁ_i the mass flux above
//!     that the quasi-Lagrangian scheme neglects: momentum changes only by what the
//!     neglected exchange would carry (zero in a uniform flow).
//!
//! The mass diffusion D^m of δ-ALE-SPH is not included. Wall neighbours enter with
//! δu = 0, and exchange no mass (impermeable walls: Σ_fluid dm_i/dt = 0 exactly).
//! References: P.N. Sun, A. Colagrossi, S. Marrone, M. Antuono, A.M. Zhang, "A
//! consistent approach to particle shifting in the δ-Plus-SPH model", Comput.
//! Methods Appl. Mech. Engrg. 348 (2019) 912–934; M. Antuono, P.N. Sun, S. Marrone,
//! A. Colagrossi, "The δ-ALE-SPH model: an arbitrary Lagrangian-Eulerian framework
//! for the δ-SPH model with particle shifting technique", Comput. Fluids 216 (2021)
//! 104806.

use sph_core::{Dim, Evolved, Fields, Needs, PairGeom, Rates, Term, TermInfo, Vector};

/// The consistent terms of the shifted advection; `mass` switches the δ-ALE mass
/// equation on.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct QuasiLagrangian {
    /// Integrate dm/dt (δ-ALE-SPH) instead of keeping masses constant.
    pub mass: bool,
}

impl<D: Dim> Term<D> for QuasiLagrangian {
    fn needs(&self) -> Needs {
        Needs::DELTA_U
    }
    fn evolves(&self) -> Evolved {
        Evolved {
            m: self.mass,
            ..Default::default()
        }
    }
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut Rates<D>) {
        let (i, j) = (g.i, g.j);
        let (du_i, du_j) = (f.aux.delta_u[i], f.aux.delta_u[j]);
        let (rho_i, rho_j) = (f.rho[i], f.rho[j]);
        let vj = f.vol(j);
        let dj = du_j.dot(g.grad_w);
        acc.drho += (rho_j - rho_i) * dj * vj;
        acc.du += (f.u[j] - f.u[i]) * (f.m[j] * dj / rho_i);
        // Walls are impermeable: no mass crosses a fluid–wall pair (a one-sided
        // flux there would change the fluid mass, 2 % in 1.2 s of dam break).
        if self.mass && f.is_fluid(j) {
            acc.dm += f.vol(i) * (du_j * rho_j + du_i * rho_i).dot(g.grad_w) * vj;
        }
    }
    // Seen from j, ∇_jW_ji = −∇_iW_ij: the density and momentum parts take δu_i·∇_iW_ij,
    // and the mass flux changes sign (dm_j = −dm_i, mass conserved pairwise).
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
        let (du_i, du_j) = (f.aux.delta_u[i], f.aux.delta_u[j]);
        let (rho_i, rho_j) = (f.rho[i], f.rho[j]);
        let (vi, vj) = (f.vol(i), f.vol(j));
        let (di, dj) = (du_i.dot(g.grad_w), du_j.dot(g.grad_w));
        let u_ji = f.u[j] - f.u[i];
        acc_i.drho += (rho_j - rho_i) * dj * vj;
        acc_j.drho += (rho_j - rho_i) * di * vi;
        acc_i.du += u_ji * (f.m[j] * dj / rho_i);
        acc_j.du += u_ji * (f.m[i] * di / rho_j);
        if self.mass {
            let dm = vi * (du_j * rho_j + du_i * rho_i).dot(g.grad_w) * vj;
            acc_i.dm += dm;
            acc_j.dm -= dm;
        }
    }
    fn info(&self, _ctx: &sph_core::Context) -> Vec<TermInfo> {
        vec![TermInfo::new(if self.mass {
            "delta-ale"
        } else {
            "quasi-lagrangian"
        })]
    }
}
