//! Central force field of the seed's oscillating-drop example:
//!
//! du_i/dt += −Ω² (x_i − x_c),   potential φ = ½ Ω² |x − x_c|²
//!
//! (the seed writes the potential as −B²(x² + y²) with its own sign convention;
//! the force is attractive towards the centre).
//! Reference: J. J. Monaghan & A. Rafiee, "A simple SPH algorithm for multi-fluid flow
//! with high density ratios", Int. J. Numer. Meth. Fluids 71 (2013) 537–561.

use sph_core::{Dim, Fields, Rates, Term, TermInfo, Vector};

/// Attraction −Ω² r towards a centre.
#[derive(Copy, Clone, Debug)]
pub struct CentralForce<D: Dim> {
    /// Centre x_c.
    pub centre: D::V,
    /// Angular frequency Ω.
    pub omega: f64,
}

impl<D: Dim> Term<D> for CentralForce<D> {
    #[inline(always)]
    fn particle(&self, f: &Fields<'_, D>, i: usize, acc: &mut Rates<D>) {
        acc.du -= (f.x[i] - self.centre) * (self.omega * self.omega);
    }
    fn info(&self, _ctx: &sph_core::Context) -> Vec<TermInfo> {
        vec![TermInfo::new("central-force")
            .vec("centre", (0..D::N).map(|k| self.centre.get(k)).collect())
            .num("omega", self.omega)]
    }
}
