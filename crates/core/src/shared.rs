//! [`SharedTerm`]: a model chosen at run time behind a shared pointer, for the
//! models that a program registers beside the built-in families (see
//! `sph_scene::registry`). A built-in model is matched per pair inside its
//! family's enum; a shared one is not part of that enum (a call in one of its
//! arms would cost every built-in model's loop its registers): the solver runs
//! it in a pair loop of its own, where it costs an out-of-line virtual call
//! per pair and per particle.
//!
//! So that the other terms of that loop keep their accumulators in registers,
//! the model's class, needs and evolved fields are read once, when it is
//! shared, and its per-pair and per-particle calls are cold, out-of-line
//! functions that receive copies of the accumulators and hand them back.

use crate::context::Context;
use crate::dim::{Dim, D2, D3};
use crate::model::{Model, ParamError};
use crate::state::{Evolved, Rates};
use crate::term::{EvalMode, Fields, Needs, PairGeom, Term, TermClass, TermInfo};
use std::any::Any;
use std::fmt::Debug;
use std::sync::Arc;

/// A model that runs in two and three dimensions and checks its own
/// parameters: what a [`SharedTerm`] holds. Implemented for every type with
/// those traits and `PartialEq`.
pub trait DynModel: Term<D2> + Term<D3> + Model + Debug + Send + Sync + 'static {
    /// Whether `other` is the same model type with the same parameters.
    fn same_as(&self, other: &dyn Any) -> bool;
    /// The model as [`Any`] (for [`DynModel::same_as`]).
    fn as_any(&self) -> &dyn Any;
}

impl<M> DynModel for M
where
    M: Term<D2> + Term<D3> + Model + Debug + PartialEq + Send + Sync + 'static,
{
    fn same_as(&self, other: &dyn Any) -> bool {
        other.downcast_ref::<M>() == Some(self)
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// What the pair loop asks a term outside the pair calls, read once.
#[derive(Copy, Clone, Debug, PartialEq)]
struct Props {
    class: TermClass,
    needs: Needs,
    needs_standard: Needs,
    evolves: Evolved,
    has_flow_bound: bool,
}

impl Props {
    fn of<D: Dim>(t: &dyn Term<D>) -> Self {
        Props {
            class: t.class(),
            needs: t.needs(),
            needs_standard: t.needs_standard(),
            evolves: t.evolves(),
            has_flow_bound: t.has_flow_bound(),
        }
    }
}

/// A model behind a shared pointer, named as it was registered: a term of
/// either dimension and a [`Model`]. One pointer wide, so that the family
/// enum holding it keeps the layout of its built-in variants.
#[derive(Clone)]
pub struct SharedTerm(Arc<Shared>);

struct Shared {
    name: &'static str,
    model: Box<dyn DynModel>,
    /// [`Props`] in 2D and in 3D.
    props: [Props; 2],
}

impl SharedTerm {
    /// Shares `model` under `name` (the name a scheme file selects it by).
    pub fn new(name: &'static str, model: impl DynModel) -> Self {
        let props = [
            Props::of::<D2>(&model as &dyn Term<D2>),
            Props::of::<D3>(&model as &dyn Term<D3>),
        ];
        SharedTerm(Arc::new(Shared {
            name,
            model: Box::new(model),
            props,
        }))
    }

    /// The name it was registered under.
    pub fn name(&self) -> &'static str {
        self.0.name
    }

    /// The model, if it is an `M`.
    pub fn downcast_ref<M: 'static>(&self) -> Option<&M> {
        self.0.model.as_any().downcast_ref()
    }

    /// The model as a term of dimension `D`.
    pub fn term<D: Dim>(&self) -> &dyn Term<D> {
        D::dyn_term(&*self.0.model)
    }

    #[inline(always)]
    fn props<D: Dim>(&self) -> &Props {
        &self.0.props[usize::from(D::N == 3)]
    }
}

/// The model's accumulators of one call, passed by value so that the caller's
/// stay in registers.
type Accs<D> = [Rates<D>; 4];

#[cold]
#[inline(never)]
fn pair_mode_both<D: Dim>(
    s: &SharedTerm,
    mode: EvalMode,
    f: &Fields<'_, D>,
    g: &PairGeom<D>,
    gs: &PairGeom<D>,
    mut a: Accs<D>,
) -> Accs<D> {
    let [qi, di, qj, dj] = &mut a;
    s.term::<D>().pair_mode_both(mode, f, g, gs, qi, di, qj, dj);
    a
}

#[cold]
#[inline(never)]
fn pair_mode<D: Dim>(
    s: &SharedTerm,
    mode: EvalMode,
    f: &Fields<'_, D>,
    g: &PairGeom<D>,
    mut a: [Rates<D>; 2],
) -> [Rates<D>; 2] {
    let [q, d] = &mut a;
    s.term::<D>().pair_mode(mode, f, g, q, d);
    a
}

#[cold]
#[inline(never)]
fn particle_mode<D: Dim>(
    s: &SharedTerm,
    mode: EvalMode,
    f: &Fields<'_, D>,
    i: usize,
    mut a: [Rates<D>; 2],
) -> [Rates<D>; 2] {
    let [q, d] = &mut a;
    s.term::<D>().particle_mode(mode, f, i, q, d);
    a
}

#[cold]
#[inline(never)]
fn flow_dt_rate<D: Dim>(s: &SharedTerm, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
    s.term::<D>().flow_dt_rate(f, g)
}

impl<D: Dim> Term<D> for SharedTerm {
    fn class(&self) -> TermClass {
        self.props::<D>().class
    }
    fn needs(&self) -> Needs {
        self.props::<D>().needs
    }
    fn needs_standard(&self) -> Needs {
        self.props::<D>().needs_standard
    }
    fn evolves(&self) -> Evolved {
        self.props::<D>().evolves
    }
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut Rates<D>) {
        let mut unused = Rates::ZERO;
        self.pair_mode(EvalMode::Combined, f, g, acc, &mut unused);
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
        let (mut di, mut dj) = (Rates::ZERO, Rates::ZERO);
        let m = EvalMode::Combined;
        self.pair_mode_both(m, f, g, gs, acc_i, &mut di, acc_j, &mut dj);
    }
    #[inline(always)]
    fn particle(&self, f: &Fields<'_, D>, i: usize, acc: &mut Rates<D>) {
        let mut unused = Rates::ZERO;
        self.particle_mode(EvalMode::Combined, f, i, acc, &mut unused);
    }
    fn dt_bound(&self, ctx: &Context) -> Option<f64> {
        self.term::<D>().dt_bound(ctx)
    }
    fn has_flow_bound(&self) -> bool {
        self.props::<D>().has_flow_bound
    }
    #[inline(always)]
    fn flow_dt_rate(&self, f: &Fields<'_, D>, g: &PairGeom<D>) -> f64 {
        flow_dt_rate(self, f, g)
    }
    fn info(&self, ctx: &Context) -> Vec<TermInfo> {
        self.term::<D>().info(ctx)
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
        [*q, *d] = pair_mode(self, mode, f, g, [*q, *d]);
    }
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
        [*qi, *di, *qj, *dj] = pair_mode_both(self, mode, f, g, gs, [*qi, *di, *qj, *dj]);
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
        [*q, *d] = particle_mode(self, mode, f, i, [*q, *d]);
    }
}

impl Debug for SharedTerm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}({:?})", self.0.name, self.0.model)
    }
}

impl PartialEq for SharedTerm {
    fn eq(&self, other: &Self) -> bool {
        let (a, b) = (&self.0, &other.0);
        a.name == b.name && a.model.same_as(b.model.as_any())
    }
}

impl Model for SharedTerm {
    fn check(&self) -> Vec<ParamError> {
        self.0.model.check()
    }
    fn is_on(&self) -> bool {
        self.0.model.is_on()
    }
    fn strength_mut(&mut self) -> Option<&mut f64> {
        // The model is shared: a sweep varies a copy the registry parses.
        None
    }
}
