//! The interface between a time integrator and the particle system it advances.

use crate::dim::Dim;
use crate::rates::RateArray;
use crate::state::{Evolved, State};
use crate::term::EvalMode;

/// Mutable access to the state together with read access to the latest rates.
pub struct Parts<'a, D: Dim> {
    /// The integrated fields.
    pub state: &'a mut State<D>,
    /// Rates of the latest evaluation: Q + D after a combined one, Q after a
    /// split or standard-only one.
    pub rates: &'a RateArray<D>,
    /// The frozen D of the step's split evaluation (`None` after a combined one).
    pub frozen: Option<&'a RateArray<D>>,
    /// Which particles are advanced (fluid), which stay (walls).
    pub advance: &'a [bool],
    /// Which scalar fields are integrated.
    pub evolved: Evolved,
}

/// A particle system that an integrator can advance.
pub trait System<D: Dim> {
    /// Evaluates the right-hand side at the current state and time into the rates buffer.
    fn evaluate(&mut self, mode: EvalMode);
    /// True when the rates buffer holds the combined rates of the current state
    /// (kick-drift-kick reuses them: first-same-as-last).
    fn rates_valid(&self) -> bool;
    /// State, rates and masks, borrowed together.
    fn parts(&mut self) -> Parts<'_, D>;
    /// Read-only state.
    fn state(&self) -> &State<D>;
    /// Called after the integrator wrote the state (applies the pressure closure and
    /// marks the rates stale).
    fn state_changed(&mut self);
    /// Declares the rates buffer current for the state, as first-same-as-last
    /// schemes do after their final half kick.
    fn keep_rates(&mut self);
    /// Current time.
    fn time(&self) -> f64;
    /// Sets the time at which the next evaluation happens.
    fn set_time(&mut self, t: f64);
}
