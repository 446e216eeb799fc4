//! The preset term set: slots switched on or off per run. Through [`Shaped`] the
//! fused pair loop is compiled for the active slots only (one instantiation per
//! shape of the viscosity slot), so a switched-off slot costs nothing in the loop.

use sph_core::{
    Dim, EvalMode, Evolved, Fields, Needs, PairGeom, Rates, ShapeVisitor, Shaped, Term, TermClass,
    TermInfo,
};
use sph_terms::{ArtificialViscosity, MorrisViscosity};
use sph_terms::{CentralForce, Continuity, Gravity, PressureGradient};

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

/// The term set of the scheme presets.
#[derive(Copy, Clone, Debug)]
pub struct StandardTerms<D: Dim> {
    /// Continuity equation.
    pub continuity: Continuity,
    /// Pressure gradient.
    pub pressure: PressureGradient,
    /// Artificial and/or laminar viscosity.
    pub viscosity: Option<Viscosity>,
    /// Gravity.
    pub gravity: Option<Gravity<D>>,
    /// Central force.
    pub central: Option<CentralForce<D>>,
}

impl<D: Dim> StandardTerms<D> {
    /// The slots as a tuple (the composition every method delegates to).
    #[allow(clippy::type_complexity)]
    fn tuple(
        &self,
    ) -> (
        Continuity,
        PressureGradient,
        Option<Viscosity>,
        Option<Gravity<D>>,
        Option<CentralForce<D>>,
    ) {
        (
            self.continuity,
            self.pressure,
            self.viscosity,
            self.gravity,
            self.central,
        )
    }
}

impl<D: Dim> Term<D> for StandardTerms<D> {
    fn needs(&self) -> Needs {
        self.tuple().needs()
    }
    fn evolves(&self) -> Evolved {
        self.tuple().evolves()
    }
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut Rates<D>) {
        self.tuple().pair(f, g, acc)
    }
    fn particle(&self, f: &Fields<'_, D>, i: usize, acc: &mut Rates<D>) {
        self.tuple().particle(f, i, acc)
    }
    fn dt_bound(&self) -> Option<f64> {
        self.tuple().dt_bound()
    }
    fn info(&self) -> Vec<TermInfo> {
        self.tuple().info()
    }
    fn pair_mode(
        &self,
        mode: EvalMode,
        f: &Fields<'_, D>,
        g: &PairGeom<D>,
        q: &mut Rates<D>,
        d: &mut Rates<D>,
    ) {
        self.tuple().pair_mode(mode, f, g, q, d)
    }
    fn particle_mode(
        &self,
        mode: EvalMode,
        f: &Fields<'_, D>,
        i: usize,
        q: &mut Rates<D>,
        d: &mut Rates<D>,
    ) {
        self.tuple().particle_mode(mode, f, i, q, d)
    }
}

impl<D: Dim> Shaped<D> for StandardTerms<D> {
    fn with_shape<V: ShapeVisitor<D>>(&self, v: V) -> V::Out {
        let (c, p, g, cf) = (self.continuity, self.pressure, self.gravity, self.central);
        match self.viscosity {
            None => v.visit(&(c, p, g, cf)),
            Some(Viscosity::Artificial(a)) => v.visit(&(c, p, a, g, cf)),
            Some(Viscosity::Laminar(l)) => v.visit(&(c, p, l, g, cf)),
            Some(Viscosity::Both(a, l)) => v.visit(&(c, p, a, l, g, cf)),
        }
    }
}
