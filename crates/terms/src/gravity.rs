//! Uniform body force: du_i/dt += g.

use sph_core::{Dim, Fields, Rates, Term, TermInfo, Vector};

/// Gravity (any uniform acceleration).
#[derive(Copy, Clone, Debug)]
pub struct Gravity<D: Dim> {
    /// Acceleration vector g.
    pub g: D::V,
}

impl<D: Dim> Term<D> for Gravity<D> {
    #[inline(always)]
    fn particle(&self, _f: &Fields<'_, D>, _i: usize, acc: &mut Rates<D>) {
        acc.du += self.g;
    }
    fn info(&self, _ctx: &sph_core::Context) -> Vec<TermInfo> {
        vec![TermInfo::new("gravity").vec("g", (0..D::N).map(|k| self.g.get(k)).collect())]
    }
}
