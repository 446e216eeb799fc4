//! Run-time slots of the preset term set: one enum per family, so that a pair pays
//! one predicted match per family, and a family that is off pays one test of `None`.

use sph_core::{Dim, EvalMode, Fields, PairGeom, Rates, Term, TermClass, TermInfo};
use sph_terms::{ArtificialViscosity, MorrisViscosity};

/// The momentum-diffusion family: artificial and/or laminar viscosity.
#[derive(Copy, Clone, Debug)]
pub enum Viscosity {
    /// Monaghan–Gingold artificial viscosity only.
    Artificial(ArtificialViscosity),
    /// Morris et al. laminar viscosity only.
    Laminar(MorrisViscosity),
    /// Both.
    Both(ArtificialViscosity, MorrisViscosity),
}

impl Viscosity {
    /// The slot for the given parts (`None` when both are off).
    pub fn from_parts(
        av: Option<ArtificialViscosity>,
        lam: Option<MorrisViscosity>,
    ) -> Option<Self> {
        match (av, lam) {
            (Some(a), Some(l)) => Some(Viscosity::Both(a, l)),
            (Some(a), None) => Some(Viscosity::Artificial(a)),
            (None, Some(l)) => Some(Viscosity::Laminar(l)),
            (None, None) => None,
        }
    }
}

impl<D: Dim> Term<D> for Viscosity {
    /// Each part keeps its own class (artificial viscosity is numerical diffusion,
    /// frozen in RK4; laminar viscosity is physics): see `pair_mode`.
    fn class(&self) -> TermClass {
        match self {
            Viscosity::Artificial(_) => TermClass::Diffusive,
            _ => TermClass::Standard,
        }
    }
    #[inline(always)]
    fn pair_mode(
        &self,
        mode: EvalMode,
        f: &Fields<'_, D>,
        g: &PairGeom<D>,
        q: &mut Rates<D>,
        d: &mut Rates<D>,
    ) {
        match self {
            Viscosity::Artificial(a) => Term::<D>::pair_mode(a, mode, f, g, q, d),
            Viscosity::Laminar(l) => Term::<D>::pair_mode(l, mode, f, g, q, d),
            Viscosity::Both(a, l) => {
                Term::<D>::pair_mode(a, mode, f, g, q, d);
                Term::<D>::pair_mode(l, mode, f, g, q, d);
            }
        }
    }
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut Rates<D>) {
        match self {
            Viscosity::Artificial(a) => Term::<D>::pair(a, f, g, acc),
            Viscosity::Laminar(l) => Term::<D>::pair(l, f, g, acc),
            Viscosity::Both(a, l) => {
                Term::<D>::pair(a, f, g, acc);
                Term::<D>::pair(l, f, g, acc);
            }
        }
    }
    fn dt_bound(&self) -> Option<f64> {
        match self {
            Viscosity::Artificial(a) => Term::<D>::dt_bound(a),
            Viscosity::Laminar(l) => Term::<D>::dt_bound(l),
            Viscosity::Both(a, l) => {
                let (x, y) = (Term::<D>::dt_bound(a), Term::<D>::dt_bound(l));
                match (x, y) {
                    (Some(x), Some(y)) => Some(x.min(y)),
                    (x, y) => x.or(y),
                }
            }
        }
    }
    fn info(&self) -> Vec<TermInfo> {
        match self {
            Viscosity::Artificial(a) => Term::<D>::info(a),
            Viscosity::Laminar(l) => Term::<D>::info(l),
            Viscosity::Both(a, l) => {
                let mut v = Term::<D>::info(a);
                v.extend(Term::<D>::info(l));
                v
            }
        }
    }
}
