//! Velocity relaxation zone (sponge layer):
//!
//! du_i/dt += (U − u_i) / τ   for fluid particles with x_i in the zone [min, max],
//!
//! which drives the velocity towards U on the time scale τ. In a periodic flow
//! past a body the zone placed upstream of the body turns the wake that leaves
//! the domain at one end into the uniform inflow U that enters at the other.
//! Explicit integration is stable for Δt < 2τ; the term bounds Δt by τ.
//! Reference (sponge layers): M. Israeli & S. A. Orszag, "Approximation of
//! radiation boundary conditions", J. Comput. Phys. 41 (1981) 115–135.

use sph_core::{Dim, Fields, Rates, Term, TermInfo, Vector};

/// A relaxation zone.
#[derive(Copy, Clone, Debug)]
pub struct VelocityRelaxation<D: Dim> {
    /// Lower corner of the zone.
    pub min: D::V,
    /// Upper corner of the zone.
    pub max: D::V,
    /// Target velocity U.
    pub velocity: D::V,
    /// Relaxation time τ.
    pub time: f64,
}

impl<D: Dim> VelocityRelaxation<D> {
    /// Whether x lies in the zone.
    #[inline(always)]
    pub fn contains(&self, x: D::V) -> bool {
        (0..D::N).all(|a| x.get(a) >= self.min.get(a) && x.get(a) <= self.max.get(a))
    }
}

impl<D: Dim> Term<D> for VelocityRelaxation<D> {
    #[inline(always)]
    fn particle(&self, f: &Fields<'_, D>, i: usize, acc: &mut Rates<D>) {
        if self.contains(f.x[i]) {
            acc.du += (self.velocity - f.u[i]) * (1.0 / self.time);
        }
    }
    fn dt_bound(&self, _ctx: &sph_core::Context) -> Option<f64> {
        Some(self.time)
    }
    fn info(&self, _ctx: &sph_core::Context) -> Vec<TermInfo> {
        let v = |x: D::V| (0..D::N).map(|k| x.get(k)).collect();
        vec![TermInfo::new("velocity-relaxation")
            .vec("min", v(self.min))
            .vec("max", v(self.max))
            .vec("velocity", v(self.velocity))
            .num("time", self.time)]
    }
}
