//! [`SharedTerm`]: a model chosen at run time behind a shared pointer, for the
//! models that a program registers beside the built-in families (see
//! `sph_scene::registry`). A built-in model is matched per pair inside its
//! family's enum; a shared one is not part of that enum (a call in one of its
//! arms would cost every built-in model's loop its registers): the solver runs
//! it in a pair loop of its own, where each of its calls is one virtual call.

use crate::dim::{Dim, D2, D3};
use crate::model::{Model, ParamError};
use crate::term::Term;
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

/// A model behind a shared pointer, named as it was registered: a term of
/// either dimension and a [`Model`].
#[derive(Clone)]
pub struct SharedTerm {
    name: &'static str,
    model: Arc<dyn DynModel>,
}

impl SharedTerm {
    /// Shares `model` under `name` (the name a scheme file selects it by).
    pub fn new(name: &'static str, model: impl DynModel) -> Self {
        SharedTerm {
            name,
            model: Arc::new(model),
        }
    }

    /// The name it was registered under.
    pub fn name(&self) -> &'static str {
        self.name
    }

    /// The model, if it is an `M`.
    pub fn downcast_ref<M: 'static>(&self) -> Option<&M> {
        self.model.as_any().downcast_ref()
    }

    /// The model as a term of dimension `D`.
    #[inline(always)]
    pub fn term<D: Dim>(&self) -> &dyn Term<D> {
        D::dyn_term(&*self.model)
    }
}

crate::term_as!([] SharedTerm, |m| *m.term::<D>());

impl Debug for SharedTerm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}({:?})", self.name, self.model)
    }
}

impl PartialEq for SharedTerm {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name && self.model.same_as(other.model.as_any())
    }
}

impl Model for SharedTerm {
    fn check(&self) -> Vec<ParamError> {
        self.model.check()
    }
    fn is_on(&self) -> bool {
        self.model.is_on()
    }
    fn strength_mut(&mut self) -> Option<&mut f64> {
        // The model is shared: a sweep varies a copy the registry parses.
        None
    }
}
