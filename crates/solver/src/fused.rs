//! The fused pair pass of one evaluation, for the concrete type of the active
//! terms: each pair once (Newton's third law, [`sph_core::RhsScatter`]).
//!
//! The gathering form of the same pass ([`sph_core::RhsPass`], each pair from both
//! sides) is kept as the reference the scatter pass is tested against
//! ([`Simulation::gathered_rates`]); it is compiled only where it is called, so
//! the solver's binaries carry one fused pass per shape of the term set.

use crate::Simulation;
use sph_core::{
    finish_scatter, Dim, EvalMode, Fields, RateArray, RatePair, Rates, RhsPass, RhsScatter,
    ShapeVisitor, Shaped, Term,
};
use sph_kernels::Kernel;
use sph_neighbours::CellList;

/// Runs the fused pair pass for the concrete type of the active terms.
pub(crate) struct RhsVisitor<'a, D: Dim, K: Kernel> {
    pub(crate) cells: &'a CellList<D>,
    pub(crate) kernel: &'a K,
    pub(crate) f: Fields<'a, D>,
    pub(crate) mode: EvalMode,
    pub(crate) rates: &'a mut RateArray<D>,
    pub(crate) frozen: &'a mut RateArray<D>,
}

impl<D: Dim, K: Kernel> ShapeVisitor<D> for RhsVisitor<'_, D, K> {
    /// The largest |du/dt|² of the fluid particles ([`finish_scatter`]).
    type Out = f64;
    fn visit<T: Term<D>>(self, t: &T) -> f64 {
        let (c, k, f) = (self.cells, self.kernel, &{ self.f });
        let r = &mut *self.rates;
        match self.mode {
            EvalMode::Combined => self.visit_combined(t),
            EvalMode::StandardOnly => {
                c.run_pair_scatter(k, f, &RhsScatter::<D, T, 2>::new(t, r, None));
                finish_scatter(t, self.mode, f, r, None)
            }
            EvalMode::Split => {
                let d = &mut *self.frozen;
                c.run_pair_scatter(k, f, &RhsScatter::<D, T, 1>::new(t, r, Some(d)));
                finish_scatter(t, self.mode, f, r, Some(self.frozen))
            }
        }
    }
    fn is_combined(&self) -> bool {
        self.mode == EvalMode::Combined
    }
    fn visit_combined<T: Term<D>>(self, t: &T) -> f64 {
        assert_eq!(self.mode, EvalMode::Combined, "a combined-mode shape");
        let (c, k, f, r) = (self.cells, self.kernel, &self.f, self.rates);
        c.run_pair_scatter(k, f, &RhsScatter::<D, T, 0>::new(t, r, None));
        finish_scatter(t, self.mode, f, r, None)
    }
}

/// The rates of every particle gathered per particle (zero for walls).
struct GatherVisitor<'a, D: Dim, K: Kernel> {
    cells: &'a CellList<D>,
    kernel: &'a K,
    f: Fields<'a, D>,
    mode: EvalMode,
}

impl<D: Dim, K: Kernel> ShapeVisitor<D> for GatherVisitor<'_, D, K> {
    type Out = Vec<RatePair<D>>;
    fn visit<T: Term<D>>(self, t: &T) -> Vec<RatePair<D>> {
        let (c, k, f) = (self.cells, self.kernel, &self.f);
        let mut out = vec![RatePair::default(); f.x.len()];
        match self.mode {
            EvalMode::Combined => {
                let mut q = vec![Rates::default(); out.len()];
                c.run_pass(k, f, &RhsPass::<D, T, 0, Rates<D>>::new(t), &mut q);
                out.iter_mut().zip(q).for_each(|(o, q)| o.q = q);
            }
            EvalMode::StandardOnly => {
                let mut q = vec![Rates::default(); out.len()];
                c.run_pass(k, f, &RhsPass::<D, T, 2, Rates<D>>::new(t), &mut q);
                out.iter_mut().zip(q).for_each(|(o, q)| o.q = q);
            }
            EvalMode::Split => {
                c.run_pass(k, f, &RhsPass::<D, T, 1, RatePair<D>>::new(t), &mut out);
            }
        }
        out
    }
}

impl<D: Dim, K: Kernel, T: Shaped<D>> Simulation<D, K, T> {
    /// The rates of the fused pass gathered per particle, each pair from both of
    /// its sides, on the fields of the latest evaluation (its pre-pass results
    /// included): the reference against which the pass that runs, each pair once,
    /// is tested. Walls read zero; in [`EvalMode::StandardOnly`] the D part
    /// reads zero.
    pub fn gathered_rates(&self, mode: EvalMode) -> Vec<RatePair<D>> {
        self.terms.with_shape(GatherVisitor {
            cells: &self.cells,
            kernel: &self.kernel,
            f: self.fields(),
            mode,
        })
    }
}
