//! `term_as!`: a model that is a composition of other terms.

/// Implements [`crate::Term`] for a model whose terms are a composition built from
/// its parameters (a tuple, usually), every method delegating to that
/// composition: `term_as!([] Edac, |m| (EdacPressure, EdacDamping { alpha: m.alpha }));`.
/// The brackets hold the impl's generic parameters besides the dimension `D`
/// (`[X: Term<D>] WithTerms<D, X>`). Building the composition is free in the
/// pair loop (it is inlined).
#[macro_export]
macro_rules! term_as {
    ([$($g:tt)*] $t:ty, |$m:ident| $inner:expr) => {
        impl<D: $crate::Dim, $($g)*> $crate::Term<D> for $t {
            fn class(&self) -> $crate::TermClass {
                let $m = self;
                $crate::Term::<D>::class(&$inner)
            }
            fn needs(&self) -> $crate::Needs {
                let $m = self;
                $crate::Term::<D>::needs(&$inner)
            }
            fn needs_standard(&self) -> $crate::Needs {
                let $m = self;
                $crate::Term::<D>::needs_standard(&$inner)
            }
            fn evolves(&self) -> $crate::Evolved {
                let $m = self;
                $crate::Term::<D>::evolves(&$inner)
            }
            #[inline(always)]
            fn pair(
                &self,
                f: &$crate::Fields<'_, D>,
                g: &$crate::PairGeom<D>,
                acc: &mut $crate::Rates<D>,
            ) {
                let $m = self;
                $crate::Term::<D>::pair(&$inner, f, g, acc)
            }
            #[inline(always)]
            fn particle(&self, f: &$crate::Fields<'_, D>, i: usize, acc: &mut $crate::Rates<D>) {
                let $m = self;
                $crate::Term::<D>::particle(&$inner, f, i, acc)
            }
            fn dt_bound(&self, ctx: &$crate::Context) -> Option<f64> {
                let $m = self;
                $crate::Term::<D>::dt_bound(&$inner, ctx)
            }
            fn has_flow_bound(&self) -> bool {
                let $m = self;
                $crate::Term::<D>::has_flow_bound(&$inner)
            }
            #[inline(always)]
            fn flow_dt_rate(&self, f: &$crate::Fields<'_, D>, g: &$crate::PairGeom<D>) -> f64 {
                let $m = self;
                $crate::Term::<D>::flow_dt_rate(&$inner, f, g)
            }
            fn info(&self, ctx: &$crate::Context) -> Vec<$crate::TermInfo> {
                let $m = self;
                $crate::Term::<D>::info(&$inner, ctx)
            }
            #[inline(always)]
            fn pair_mode(
                &self,
                mode: $crate::EvalMode,
                f: &$crate::Fields<'_, D>,
                g: &$crate::PairGeom<D>,
                q: &mut $crate::Rates<D>,
                d: &mut $crate::Rates<D>,
            ) {
                let $m = self;
                $crate::Term::<D>::pair_mode(&$inner, mode, f, g, q, d)
            }
            #[inline(always)]
            fn pair_both(
                &self,
                f: &$crate::Fields<'_, D>,
                g: &$crate::PairGeom<D>,
                gs: &$crate::PairGeom<D>,
                acc_i: &mut $crate::Rates<D>,
                acc_j: &mut $crate::Rates<D>,
            ) {
                let $m = self;
                $crate::Term::<D>::pair_both(&$inner, f, g, gs, acc_i, acc_j)
            }
            #[inline(always)]
            #[allow(clippy::too_many_arguments)]
            fn pair_mode_both(
                &self,
                mode: $crate::EvalMode,
                f: &$crate::Fields<'_, D>,
                g: &$crate::PairGeom<D>,
                gs: &$crate::PairGeom<D>,
                qi: &mut $crate::Rates<D>,
                di: &mut $crate::Rates<D>,
                qj: &mut $crate::Rates<D>,
                dj: &mut $crate::Rates<D>,
            ) {
                let $m = self;
                $crate::Term::<D>::pair_mode_both(&$inner, mode, f, g, gs, qi, di, qj, dj)
            }
            #[inline(always)]
            fn particle_mode(
                &self,
                mode: $crate::EvalMode,
                f: &$crate::Fields<'_, D>,
                i: usize,
                q: &mut $crate::Rates<D>,
                d: &mut $crate::Rates<D>,
            ) {
                let $m = self;
                $crate::Term::<D>::particle_mode(&$inner, mode, f, i, q, d)
            }
        }
    };
}
