//! Composition of terms: `Option<T>` and tuples of terms are terms.

use crate::context::Context;
use crate::dim::Dim;
use crate::state::{Evolved, Rates};
use crate::term::{EvalMode, Fields, Needs, PairGeom, Shaped, Term, TermClass, TermInfo};

impl<D: Dim, T: Term<D>> Term<D> for Option<T> {
    fn class(&self) -> TermClass {
        self.as_ref().map_or(TermClass::Standard, |t| t.class())
    }
    fn needs(&self) -> Needs {
        self.as_ref().map_or(Needs::NONE, |t| t.needs())
    }
    fn needs_standard(&self) -> Needs {
        self.as_ref().map_or(Needs::NONE, |t| t.needs_standard())
    }
    fn evolves(&self) -> Evolved {
        self.as_ref().map_or(Evolved::default(), |t| t.evolves())
    }
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut Rates<D>) {
        if let Some(t) = self {
            t.pair(f, g, acc)
        }
    }
    #[inline(always)]
    fn particle(&self, f: &Fields<'_, D>, i: usize, acc: &mut Rates<D>) {
        if let Some(t) = self {
            t.particle(f, i, acc)
        }
    }
    fn dt_bound(&self, ctx: &Context) -> Option<f64> {
        self.as_ref().and_then(|t| t.dt_bound(ctx))
    }
    fn has_flow_bound(&self) -> bool {
        self.as_ref().is_some_and(|t| t.has_flow_bound())
    }
    #[inline(always)]
    fn flow_dt_rate(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        self.as_ref().map_or(0.0, |t| t.flow_dt_rate(f, g))
    }
    fn info(&self, ctx: &Context) -> Vec<TermInfo> {
        self.as_ref().map_or(Vec::new(), |t| t.info(ctx))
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
        if let Some(t) = self {
            t.pair_mode(mode, f, g, q, d)
        }
    }
    #[inline(always)]
    fn pair_both(
        &self,
        f: &Fields<'_, D>,
        g: &PairGeom<D>,
        gs: &PairGeom<D>,
        acc_i: &mut Rates<D>,
        acc_j: &mut Rates<D>,
    ) {
        if let Some(t) = self {
            t.pair_both(f, g, gs, acc_i, acc_j)
        }
    }
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn pair_mode_both(
        &self,
        mode: EvalMode,
        f: &Fields<'_, D>,
        g: &PairGeom<D>,
        gs: &PairGeom<D>,
        qi: &mut Rates<D>,
        di: &mut Rates<D>,
        qj: &mut Rates<D>,
        dj: &mut Rates<D>,
    ) {
        if let Some(t) = self {
            t.pair_mode_both(mode, f, g, gs, qi, di, qj, dj)
        }
    }
    #[inline(always)]
    fn particle_mode(
        &self,
        mode: EvalMode,
        f: &Fields<'_, D>,
        i: usize,
        q: &mut Rates<D>,
        d: &mut Rates<D>,
    ) {
        if let Some(t) = self {
            t.particle_mode(mode, f, i, q, d)
        }
    }
}

fn or_evolved(a: Evolved, b: Evolved) -> Evolved {
    Evolved {
        rho: a.rho || b.rho,
        p: a.p || b.p,
        m: a.m || b.m,
    }
}

fn min_bound(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(x), Some(y)) => Some(x.min(y)),
        (x, None) => x,
        (None, y) => y,
    }
}

macro_rules! tuple_term {
    ($($name:ident $idx:tt),+) => {
        impl<D: Dim, $($name: Term<D>),+> Shaped<D> for ($($name,)+) {}
        impl<D: Dim, $($name: Term<D>),+> Term<D> for ($($name,)+) {
            fn needs(&self) -> Needs {
                Needs::NONE$(.union(self.$idx.needs()))+
            }
            fn needs_standard(&self) -> Needs {
                Needs::NONE$(.union(self.$idx.needs_standard()))+
            }
            fn evolves(&self) -> Evolved {
                let mut e = Evolved::default();
                $(e = or_evolved(e, self.$idx.evolves());)+
                e
            }
            #[inline(always)]
            fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut Rates<D>) {
                $(self.$idx.pair(f, g, acc);)+
            }
            #[inline(always)]
            fn particle(&self, f: &Fields<'_, D>, i: usize, acc: &mut Rates<D>) {
                $(self.$idx.particle(f, i, acc);)+
            }
            fn dt_bound(&self, ctx: &Context) -> Option<f64> {
                let mut b = None;
                $(b = min_bound(b, self.$idx.dt_bound(ctx));)+
                b
            }
            fn has_flow_bound(&self) -> bool {
                false $(|| self.$idx.has_flow_bound())+
            }
            #[inline(always)]
            fn flow_dt_rate(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
                let mut r = 0.0_f64;
                $(r = r.max(self.$idx.flow_dt_rate(f, g));)+
                r
            }
            fn info(&self, ctx: &Context) -> Vec<TermInfo> {
                let mut v = Vec::new();
                $(v.extend(self.$idx.info(ctx));)+
                v
            }
            #[inline(always)]
            fn pair_mode(&self, mode: EvalMode, f: &Fields<'_, D>, g: &PairGeom<D>, q: &mut Rates<D>, d: &mut Rates<D>) {
                $(self.$idx.pair_mode(mode, f, g, q, d);)+
            }
            #[inline(always)]
            fn particle_mode(&self, mode: EvalMode, f: &Fields<'_, D>, i: usize, q: &mut Rates<D>, d: &mut Rates<D>) {
                $(self.$idx.particle_mode(mode, f, i, q, d);)+
            }
            #[inline(always)]
            fn pair_both(&self, f: &Fields<'_, D>, g: &PairGeom<D>, gs: &PairGeom<D>, acc_i: &mut Rates<D>, acc_j: &mut Rates<D>) {
                $(self.$idx.pair_both(f, g, gs, acc_i, acc_j);)+
            }
            #[inline(always)]
            #[allow(clippy::too_many_arguments)]
            fn pair_mode_both(&self, mode: EvalMode, f: &Fields<'_, D>, g: &PairGeom<D>, gs: &PairGeom<D>, qi: &mut Rates<D>, di: &mut Rates<D>, qj: &mut Rates<D>, dj: &mut Rates<D>) {
                $(self.$idx.pair_mode_both(mode, f, g, gs, qi, di, qj, dj);)+
            }
        }
    };
}

tuple_term!(A 0);
tuple_term!(A 0, B 1);
tuple_term!(A 0, B 1, C 2);
tuple_term!(A 0, B 1, C 2, E 3);
tuple_term!(A 0, B 1, C 2, E 3, F 4);
tuple_term!(A 0, B 1, C 2, E 3, F 4, G 5);
tuple_term!(A 0, B 1, C 2, E 3, F 4, G 5, H 6);
tuple_term!(A 0, B 1, C 2, E 3, F 4, G 5, H 6, I 7);
tuple_term!(A 0, B 1, C 2, E 3, F 4, G 5, H 6, I 7, J 8);
tuple_term!(A 0, B 1, C 2, E 3, F 4, G 5, H 6, I 7, J 8, K 9);

// A reference to a term is the term: how a composition borrows the terms it
// adds to (`(&standard, &extra)` is a tuple of terms).
crate::term_as!([T: Term<D> + ?Sized] &T, |m| **m);

/// No term: the start of a composition that terms are added to.
impl<D: Dim> Term<D> for () {
    fn info(&self, _ctx: &Context) -> Vec<TermInfo> {
        Vec::new()
    }
}
