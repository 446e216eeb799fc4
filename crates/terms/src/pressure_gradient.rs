//! Pressure gradient in a symmetric, momentum-conserving form:
//!
//! * `Symmetric` (Monaghan 1992):  du_i/dt = −Σ_j m_j (p_i/ρ_i² + p_j/ρ_j²) ∇_iW_ij
//! * `Sum` (the δ-SPH form of the seed): du_i/dt = −(1/ρ_i) Σ_j (p_j + p_i) ∇_iW_ij V_j
//!
//! Both make m_i du_i/dt pairwise antisymmetric, so total linear and angular
//! momentum are conserved (∇_iW_ij is parallel to r_ij).
//! References: J. J. Monaghan, "Smoothed particle hydrodynamics", Annu. Rev. Astron.
//! Astrophys. 30 (1992) 543–574; Antuono et al., Comput. Phys. Commun. 181 (2010) 532–549.

use sph_core::{Dim, Fields, PairGeom, Rates, Term, TermInfo};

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
#[derive(Copy, Clone, Debug, Default)]
pub struct PressureGradient {
    /// The discrete form.
    pub form: PressureForm,
}

impl<D: Dim> Term<D> for PressureGradient {
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut Rates<D>) {
        let (i, j) = (g.i, g.j);
        let c = match self.form {
            PressureForm::Symmetric => f.m[j] * (f.p_rho2(i) + f.p_rho2(j)),
            PressureForm::Sum => (f.p[i] + f.p[j]) * f.vol(j) / f.rho[i],
        };
        acc.du -= g.grad_w * c;
    }
    fn info(&self) -> Vec<TermInfo> {
        let form = match self.form {
            PressureForm::Symmetric => "symmetric",
            PressureForm::Sum => "sum",
        };
        vec![TermInfo::new("pressure-gradient").text("form", form)]
    }
}
