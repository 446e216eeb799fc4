//! The fused right-hand side: every active term of a set in one [`PairPass`].

use crate::dim::Dim;
use crate::state::Rates;
use crate::term::{EvalMode, Fields, PairGeom, PairPass, Term};

/// Rates of Q and D for one particle, as accumulated by the fused right-hand-side pass.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct RatePair<D: Dim> {
    /// Standard part Q (or Q + D in [`EvalMode::Combined`]).
    pub q: Rates<D>,
    /// Numerical-diffusion part D ([`EvalMode::Split`] only).
    pub d: Rates<D>,
}

/// What the fused pass writes per particle: the rates alone ([`Rates`]: Q + D
/// when combined, Q alone in the stages that keep a frozen D) or both parts
/// ([`RatePair`], for the split evaluation).
pub trait RateOut<D: Dim>: Copy + Default + Send + Sync {
    /// Stores the accumulated rates of one particle.
    fn put(acc: RatePair<D>, out: &mut Self);
}

impl<D: Dim> RateOut<D> for Rates<D> {
    #[inline(always)]
    fn put(acc: RatePair<D>, out: &mut Self) {
        *out = acc.q;
    }
}

impl<D: Dim> RateOut<D> for RatePair<D> {
    #[inline(always)]
    fn put(acc: RatePair<D>, out: &mut Self) {
        *out = acc;
    }
}

/// The fused right-hand side of a term set, as a [`PairPass`] over fluid particles.
/// The evaluation mode is a const parameter (0 combined, 1 split, 2 standard only),
/// so that routing terms to Q or D costs nothing in the pair loop; `O` is what it
/// writes per particle.
pub struct RhsPass<'t, D: Dim, T: Term<D>, const MODE: u8, O: RateOut<D>> {
    /// The composed terms.
    pub terms: &'t T,
    /// Marker.
    pub _d: std::marker::PhantomData<(D, O)>,
}

impl<'t, D: Dim, T: Term<D>, const MODE: u8, O: RateOut<D>> RhsPass<'t, D, T, MODE, O> {
    /// The pass for `terms`.
    pub fn new(terms: &'t T) -> Self {
        RhsPass {
            terms,
            _d: std::marker::PhantomData,
        }
    }
    /// The mode of this instantiation.
    pub const MODE_VALUE: EvalMode = match MODE {
        0 => EvalMode::Combined,
        1 => EvalMode::Split,
        _ => EvalMode::StandardOnly,
    };
}

impl<'t, D: Dim, T: Term<D>, const MODE: u8, O: RateOut<D>> PairPass<D>
    for RhsPass<'t, D, T, MODE, O>
{
    type Acc = RatePair<D>;
    type Out = O;
    #[inline(always)]
    fn active(&self, f: &Fields<'_, D>, i: usize) -> bool {
        f.is_fluid(i)
    }
    #[inline(always)]
    fn init(&self, _f: &Fields<'_, D>, _i: usize) -> RatePair<D> {
        RatePair::default()
    }
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut RatePair<D>) {
        self.terms
            .pair_mode(Self::MODE_VALUE, f, g, &mut acc.q, &mut acc.d);
    }
    #[inline(always)]
    fn finish(&self, f: &Fields<'_, D>, i: usize, mut acc: RatePair<D>, out: &mut O) {
        finish_particle(self.terms, Self::MODE_VALUE, f, i, &mut acc);
        O::put(acc, out);
    }
}

/// Completes the rates of fluid particle i once all its pairs are summed: the
/// terms' per-particle parts and the advection velocity dx/dt = u + δu (+ any
/// correction the terms added).
#[inline(always)]
pub fn finish_particle<D: Dim, T: Term<D>>(
    terms: &T,
    mode: EvalMode,
    f: &Fields<'_, D>,
    i: usize,
    acc: &mut RatePair<D>,
) {
    terms.particle_mode(mode, f, i, &mut acc.q, &mut acc.d);
    acc.q.dx += f.u[i];
    if let Some(du) = f.aux.delta_u.get(i) {
        acc.q.dx += *du;
    }
}
