//! The [`System`] interface the integrators drive: evaluation (list check, wall
//! pass, pre-passes, fused pair pass), the state and rates they borrow, and the
//! closure applied after they write.

use super::Simulation;
use rayon::prelude::*;
use sph_core::Dim;
use sph_core::{EquationOfState, EvalMode, Kind, Parts, RateArray, Shaped, State, System};
use sph_kernels::Kernel;
use std::time::Instant;

impl<D: Dim, K: Kernel, T: Shaped<D>> System<D> for Simulation<D, K, T> {
    fn evaluate(&mut self, mode: EvalMode) {
        if self.list_check_due() {
            // Mid-step rebuild: no reordering (the integrator holds per-particle
            // buffers); positions are wrapped so that every particle is binned in
            // its own cell, and the next step starts with a full rebuild.
            let t0 = Instant::now();
            let g = self.cells.grid.clone();
            self.state.x.par_iter_mut().for_each(|x| g.wrap(x, D::N));
            self.step.rebuilt_mid_step = true;
            self.cells.build(&self.state.x);
            self.build_list();
            self.timers.neighbours += t0.elapsed();
        }
        let eos = self.config.eos;
        if self.config.wall.is_some() {
            self.wall_pass();
        } else {
            self.passes.u_visc.copy_from_slice(&self.state.u);
        }
        self.passes
            .derived
            .update(&self.state.rho, &self.state.p, &self.state.m, &eos);
        // Stages that skip the frozen D skip the pre-passes only D needs.
        let needs = match mode {
            EvalMode::StandardOnly => self.passes.needs_standard,
            _ => self.passes.needs,
        };
        self.run_prepasses(needs);
        self.pair_pass(mode);
        self.evaluations += 1;
        self.rates.valid = mode == EvalMode::Combined;
    }

    fn rates_valid(&self) -> bool {
        self.rates.valid
    }

    fn parts(&mut self) -> Parts<'_, D> {
        Parts {
            state: &mut self.state,
            rates: &self.rates.latest,
            frozen: self.rates.frozen_current.then_some(&self.rates.frozen),
            advance: &self.step.advance,
            evolved: self.rates.evolved,
            closure: (!self.rates.evolved.p).then_some(self.config.eos),
        }
    }

    fn state(&self) -> &State<D> {
        &self.state
    }

    fn state_changed(&mut self) {
        self.step.x_checked = false;
        if !self.rates.evolved.p {
            let eos = self.config.eos;
            let kind = &self.kind;
            self.state
                .p
                .par_iter_mut()
                .zip(self.state.rho.par_iter())
                .enumerate()
                .with_min_len(4096)
                .for_each(|(i, (p, rho))| {
                    if kind[i] == Kind::Fluid {
                        *p = eos.pressure(*rho);
                    }
                });
        }
        self.rates.valid = false;
    }

    fn state_advanced(&mut self, moved_x: bool) {
        // The integrator applied the closure (`Parts::closure`) as it wrote.
        self.rates.valid = false;
        self.step.x_checked &= !moved_x;
    }

    fn take_rates(&mut self, into: &mut RateArray<D>) {
        // The next evaluation zeroes and writes every entry (`RhsScatter::new`).
        if into.len() == self.rates.latest.len() && into.stored() == self.rates.latest.stored() {
            std::mem::swap(into, &mut self.rates.latest);
            self.rates.valid = false;
            self.rates.max_acc2 = None;
        } else {
            into.copy_from(&self.rates.latest);
        }
    }

    fn keep_rates(&mut self) {
        self.rates.valid = true;
    }

    fn time(&self) -> f64 {
        self.step.t
    }

    fn set_time(&mut self, t: f64) {
        self.step.t = t;
    }
}
