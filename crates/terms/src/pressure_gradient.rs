//! Pressure gradient in a symmetric, momentum-conserving form:
//!
//! * `Symmetric` (Monaghan 1992):  du_i/dt = −Σ_j m_j (p_i/ρ_i² + p_j/ρ_j²) ∇_iW_ij
//! * `Sum` (the δ-SPH form of the seed): du_i/dt = −(1/ρ_i) Σ_j (p_j + p_i) ∇_iW_ij V_j
//!
//! Both make m_i du_i/dt pairwise antisymmetric, so total linear and angular
//! momentum are conserved (∇_iW_ij is parallel to r_ij).
//!
//! Walls that push but do not pull (`wall_suction: false`): for a wall neighbour j
//! the pair coefficient, (p_i + p_w) V_j/ρ_i or m_j (p_i/ρ_i² + p_w/ρ_w²), is
//! replaced by its positive part. With the Adami extrapolation p_w follows the
//! fluid's pressure, so where the fluid next to a wall is in tension (the thin
//! surge tip of a dam break, p ≈ −0.3 ρ0 g H) the wall attracts it, and a particle
//! pulled along ∇W towards a wall particle gains attraction as it closes in: the
//! tensile instability at the wall, by which particles enter the wall layers. The
//! clip removes that force only; it leaves the fluid–fluid pairs (and so the
//! conservation of the fluid's momentum up to wall forces) untouched.
//! With `tensile_control` the own-pressure factor of a particle in tension in the
//! bulk changes sign (`crate::tensile_control`, Sun et al. 2017).
//!
//! References: J. J. Monaghan, "Smoothed particle hydrodynamics", Annu. Rev. Astron.
//! Astrophys. 30 (1992) 543–574; Antuono et al., Comput. Phys. Commun. 181 (2010) 532–549.

use crate::tensile_control::own_pressure;
use sph_core::{Dim, Fields, Needs, PairGeom, Rates, Term, TermInfo};

/// Which symmetric form.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all(serialize = "kebab-case"))]
pub enum PressureForm {
    /// −Σ m_j (p_i/ρ_i² + p_j/ρ_j²) ∇W.
    #[default]
    Symmetric,
    /// −(1/ρ_i) Σ (p_i + p_j) ∇W V_j.
    Sum,
}

/// −⟨∇p⟩_i / ρ_i.
#[derive(Copy, Clone, Debug)]
pub struct PressureGradient {
    /// The discrete form.
    pub form: PressureForm,
    /// Whether a wall may attract fluid (negative pair coefficient); `false` keeps
    /// only the repulsive part of fluid–wall pairs.
    pub wall_suction: bool,
    /// The tensile instability control of δ⁺-SPH (reads the free-surface region,
    /// `Aux::surface_region`).
    pub tensile_control: bool,
}

impl Default for PressureGradient {
    fn default() -> Self {
        PressureGradient {
            form: PressureForm::default(),
            wall_suction: true,
            tensile_control: false,
        }
    }
}

impl PressureGradient {
    /// Particle i's own factor in its pair sums (p_i, or p_i/ρ_i² in the symmetric
    /// form), after the tensile control.
    #[inline(always)]
    fn own<D: Dim>(&self, f: &Fields<'_, D>, i: usize, value: f64) -> f64 {
        if self.tensile_control && value < 0.0 {
            own_pressure(f, i, value)
        } else {
            value
        }
    }
}

impl<D: Dim> Term<D> for PressureGradient {
    fn needs(&self) -> Needs {
        if self.tensile_control {
            Needs::SURFACE_REGION
        } else {
            Needs::NONE
        }
    }
    // The region of a step's first evaluation is held through the stages of RK4
    // with frozen diffusion, like the shifting velocity: it is not recomputed in
    // the stages that evaluate only the standard terms.
    fn needs_standard(&self) -> Needs {
        Needs::NONE
    }
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut Rates<D>) {
        let (i, j) = (g.i, g.j);
        let mut c = match self.form {
            PressureForm::Symmetric => f.m[j] * (self.own(f, i, f.p_rho2(i)) + f.p_rho2(j)),
            PressureForm::Sum => (self.own(f, i, f.p[i]) + f.p[j]) * f.vol(j) / f.rho[i],
        };
        if !self.wall_suction && !f.is_fluid(j) {
            c = c.max(0.0);
        }
        acc.du -= g.grad_w * c;
    }
    // Both fluid: the pair's pressure factor once, ∇_jW_ji = −∇_iW_ij.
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
        let (ci, cj) = match self.form {
            PressureForm::Symmetric => {
                let (a, b) = (f.p_rho2(i), f.p_rho2(j));
                if self.tensile_control && (a < 0.0 || b < 0.0) {
                    let (a2, b2) = (self.own(f, i, a), self.own(f, j, b));
                    (f.m[j] * (a2 + b), f.m[i] * (a + b2))
                } else {
                    let s = a + b;
                    (f.m[j] * s, f.m[i] * s)
                }
            }
            PressureForm::Sum => {
                let (a, b) = (f.p[i], f.p[j]);
                let (si, sj) = if self.tensile_control && (a < 0.0 || b < 0.0) {
                    (self.own(f, i, a) + b, a + self.own(f, j, b))
                } else {
                    (a + b, a + b)
                };
                (si * f.vol(j) / f.rho[i], sj * f.vol(i) / f.rho[j])
            }
        };
        acc_i.du -= g.grad_w * ci;
        acc_j.du += g.grad_w * cj;
    }
    fn info(&self, _ctx: &sph_core::Context) -> Vec<TermInfo> {
        let form = match self.form {
            PressureForm::Symmetric => "symmetric",
            PressureForm::Sum => "sum",
        };
        let mut info = TermInfo::new("pressure-gradient").text("form", form);
        if !self.wall_suction {
            info = info.text("walls", "repulsive only");
        }
        if self.tensile_control {
            info = info.text("tensile_control", "sun-2017");
        }
        vec![info]
    }
}
