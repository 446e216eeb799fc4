//! The rates of a simulation's latest evaluation, and what is known about them:
//! the frozen diffusion D of a split evaluation, whether they belong to the
//! current state, and the largest fluid acceleration the pass took.

use sph_core::{Dim, Evolved, RateArray, Rates};

/// The rates of the latest evaluation.
pub(super) struct RateCache<D: Dim> {
    /// Q + D after a combined evaluation, Q after a split or standard-only one.
    pub(super) latest: RateArray<D>,
    /// The frozen D of the latest split evaluation (allocated at the first).
    pub(super) frozen: RateArray<D>,
    /// Whether `frozen` belongs to the current step (no combined evaluation since).
    pub(super) frozen_current: bool,
    /// max |du/dt|² of the fluid in `latest` (+ `frozen`), when the evaluation
    /// that wrote them took it (combined and split ones); `None` once the rates
    /// change otherwise.
    pub(super) max_acc2: Option<f64>,
    /// Whether `latest` holds the combined rates of the current state.
    pub(super) valid: bool,
    /// The fields the terms evolve (which rates are stored).
    pub(super) evolved: Evolved,
}

impl<D: Dim> RateCache<D> {
    /// Rates of `n` particles, none valid yet.
    pub(super) fn new(evolved: Evolved, n: usize) -> Self {
        let mut latest = RateArray::new(evolved);
        latest.resize(n);
        RateCache {
            latest,
            frozen: RateArray::new(evolved),
            frozen_current: false,
            max_acc2: None,
            valid: false,
            evolved,
        }
    }

    /// The frozen D of particle `i` in the current step, or zero.
    pub(super) fn frozen_rate(&self, i: usize) -> Rates<D> {
        if self.frozen_current {
            self.frozen.get(i)
        } else {
            Rates::ZERO
        }
    }

    /// Reorders both arrays like the particles (see `sph_core::permute_in_place`).
    pub(super) fn permute(&mut self, order: &[u32], done: &mut Vec<u64>) {
        self.latest.permute(order, done);
        self.frozen.permute(order, done);
    }

    /// Keeps the particles `keep` marks; the acceleration is no longer known.
    pub(super) fn retain(&mut self, keep: &[bool]) {
        self.latest.retain(keep);
        self.frozen.retain(keep);
        self.max_acc2 = None;
    }
}
