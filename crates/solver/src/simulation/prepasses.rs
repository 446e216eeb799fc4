//! The pre-passes of a right-hand-side evaluation (wall extrapolation,
//! renormalisation, free surface and shifting) and the density
//! re-initialisation filters: each one sweep of the neighbour list whose
//! results the fused pair pass reads.

use super::Simulation;
use rayon::prelude::*;
use sph_core::{Dim, Kind, Needs, Shaped, System, Vector};
use sph_diffusion::{DensityFilter, Mls, Shepard};
use sph_kernels::Kernel;
use sph_shifting::SurfaceRegion;
use sph_terms::{Renormalisation, RenormalisationOut};
use std::time::Instant;

impl<D: Dim, K: Kernel, T: Shaped<D>> Simulation<D, K, T> {
    pub(super) fn wall_pass(&mut self) {
        let Some(wall) = self.config.wall else { return };
        let t0 = Instant::now();
        // The pass reads the fluid's p, ρ and u and gives the walls' ones: its
        // results go into the list of wall particles, then into the fields.
        // The walls out of the fluid's reach once per list (their state does not
        // change while it lasts), the others at every evaluation.
        let mut states = std::mem::take(&mut self.wall_states);
        let mut far = std::mem::take(&mut self.far_walls);
        let far_due = std::mem::take(&mut self.far_walls_due);
        let f = self.fields();
        self.cells.run_pass_on(&self.kernel, &f, &wall, &mut states);
        if far_due {
            self.cells.run_pass_on(&self.kernel, &f, &wall, &mut far);
        }
        self.u_visc
            .par_iter_mut()
            .zip(self.state.u.par_iter())
            .with_min_len(4096)
            .for_each(|(uv, u)| *uv = *u);
        let written = if far_due { &far[..] } else { &[] };
        for &(i, w) in states.iter().chain(written) {
            let i = i as usize;
            self.state.p[i] = w.p;
            self.state.rho[i] = w.rho;
            self.u_visc[i] = w.u_ghost;
        }
        self.wall_states = states;
        self.far_walls = far;
        self.timers.walls += t0.elapsed();
    }

    pub(super) fn renormalisation_pass(&mut self, needs: Needs) {
        if !needs.any(Needs::RENORMALISATION) {
            return;
        }
        let t0 = Instant::now();
        let pass = Renormalisation { needs };
        // The pass reads nothing of `aux`: it is held apart while the pass runs,
        // and the results go there block by block.
        let mut aux = std::mem::take(&mut self.aux);
        let mut buf = std::mem::take(&mut self.renorm_out);
        let f = self.fields();
        self.cells
            .run_pass_blocks(&self.kernel, &f, &pass, &mut buf, |start, out| {
                RenormalisationOut::store(&mut aux, start, out)
            });
        self.aux = aux;
        self.renorm_out = buf;
        self.timers.renormalisation += t0.elapsed();
    }

    /// Free-surface flags (Marrone et al. 2010), the free-surface region (for a term
    /// that reads it) and the δ⁺ shifting velocity, after the renormalisation
    /// pre-pass. Wall entries are cleared: arrays are reordered between steps and
    /// only fluid entries are written.
    pub(super) fn shifting_pass(&mut self, needs: Needs) {
        if !needs.contains(Needs::FREE_SURFACE) {
            return;
        }
        let t0 = Instant::now();
        let n = self.len();
        // Neither pass reads the field it writes: it leaves `aux` while the pass
        // runs, so the results go straight into it.
        let mut flags = std::mem::take(&mut self.aux.free_surface);
        // Particles the pass decides without a scan keep this value.
        let d = self.surface_pass.detection;
        flags.clear();
        flags.extend(
            (0..n).map(|i| self.kind[i] == Kind::Fluid && self.aux.lambda[i] <= d.lambda_min),
        );
        self.cells
            .run_pass(&self.kernel, &self.fields(), &self.surface_pass, &mut flags);
        self.aux.free_surface = flags;
        if needs.contains(Needs::SURFACE_REGION) {
            let mut region = std::mem::take(&mut self.aux.surface_region);
            region.clear();
            region.resize(n, false);
            self.cells
                .run_pass(&self.kernel, &self.fields(), &SurfaceRegion, &mut region);
            self.aux.surface_region = region;
        }
        if let Some(dp) = self.delta_plus {
            let mut du = std::mem::take(&mut self.aux.delta_u);
            du.clear();
            du.resize(n, D::V::ZERO);
            self.cells
                .run_pass(&self.kernel, &self.fields(), &dp, &mut du);
            self.aux.delta_u = du;
        }
        self.timers.shifting += t0.elapsed();
    }

    /// Replaces the density of every fluid particle by its Shepard or MLS
    /// interpolation (between steps), then applies the pressure closure. Wall
    /// particles enter with the state of the latest wall pre-pass.
    pub fn reinitialise_density(&mut self, filter: DensityFilter) {
        self.begin_step();
        let eos = self.config.eos;
        self.derived
            .update(&self.state.rho, &self.state.p, &self.state.m, &eos);
        let mut out = std::mem::take(&mut self.filter_out);
        out.resize(self.len(), 0.0);
        let f = self.fields();
        match filter {
            DensityFilter::Shepard { .. } => {
                self.cells.run_pass(&self.kernel, &f, &Shepard, &mut out)
            }
            DensityFilter::Mls { .. } => self.cells.run_pass(&self.kernel, &f, &Mls, &mut out),
        }
        let kind = &self.kind;
        self.state
            .rho
            .par_iter_mut()
            .zip(out.par_iter())
            .enumerate()
            .with_min_len(4096)
            .for_each(|(i, (rho, new))| {
                if kind[i] == Kind::Fluid {
                    *rho = *new;
                }
            });
        self.filter_out = out;
        self.state_changed();
    }
}
