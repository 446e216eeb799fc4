//! The interface between a time integrator and the particle system it advances.

use crate::dim::Dim;
use crate::eos::Eos;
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
    /// The pressure closure p = p(ρ) of the advanced particles, when p is not
    /// evolved: the integrator's state update applies it to each particle it
    /// writes, so that [`System::state_advanced`] need not sweep the particles
    /// again. `None` when the system closes p otherwise.
    pub closure: Option<Eos>,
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
    /// Called after the integrator wrote the state through [`Parts`], with
    /// [`Parts::closure`] applied to every particle it advanced: marks the rates
    /// stale; `moved_x` says whether the positions were written (a system may
    /// then skip what depends on positions only, such as its check of the
    /// neighbour list). The default does all of [`System::state_changed`].
    fn state_advanced(&mut self, moved_x: bool) {
        let _ = moved_x;
        self.state_changed();
    }
    /// Makes `into` the latest rates. The default copies them; a system may
    /// instead exchange its buffer with `into` (no copy) when the two have the
    /// same length and stored fields, since its next evaluation writes every
    /// entry; until then its own rates are not to be read.
    fn take_rates(&mut self, into: &mut RateArray<D>) {
        into.copy_from(self.parts().rates);
    }
    /// Declares the rates buffer current for the state, as first-same-as-last
    /// schemes do after their final half kick.
    fn keep_rates(&mut self);
    /// Current time.
    fn time(&self) -> f64;
    /// Sets the time at which the next evaluation happens.
    fn set_time(&mut self, t: f64);
}
