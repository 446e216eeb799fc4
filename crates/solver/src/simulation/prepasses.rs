//! The pre-pass pipeline of a right-hand-side evaluation: the wall
//! extrapolation, then the stages the active terms' [`Needs`] select
//! (renormalisation, free surface, surface region, shifting velocity), each one
//! sweep of the neighbour list whose results the fused pair pass reads; and the
//! density re-initialisation filters. A new pre-pass is a [`Stage`], the need
//! that selects it and its sweep here.

use super::{SimConfig, Simulation};
use rayon::prelude::*;
use sph_core::{Aux, Derived, Dim, EquationOfState, Kind, Needs, Shaped, System, Term, Vector};
use sph_diffusion::{DensityFilter, Mls, Shepard};
use sph_kernels::Kernel;
use sph_shifting::{DeltaPlus, FreeSurfacePass, SurfaceRegion};
use sph_terms::{Renormalisation, RenormalisationOut, WallState};
use std::time::Instant;

/// Particles per block of the renormalisation pre-pass (the size of its output
/// buffer).
const PREPASS_BLOCK: usize = 4096;

/// A stage of the pipeline, in the order they run.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum Stage {
    /// λ, L, ∇ρ, ∇p, ∇u, ∇·u and the strain, as far as needed.
    Renormalisation,
    /// Free-surface flags and normals (Marrone et al. 2010).
    FreeSurface,
    /// The particles within a kernel support of the free surface.
    SurfaceRegion,
    /// The δ⁺ shifting velocity δu (computed with the free surface; when on).
    Shifting,
}

impl Stage {
    const ALL: [Stage; 4] = [
        Stage::Renormalisation,
        Stage::FreeSurface,
        Stage::SurfaceRegion,
        Stage::Shifting,
    ];

    /// Whether an evaluation whose terms need `needs` runs the stage.
    fn runs(self, needs: Needs) -> bool {
        match self {
            Stage::Renormalisation => needs.any(Needs::RENORMALISATION),
            Stage::FreeSurface | Stage::Shifting => needs.contains(Needs::FREE_SURFACE),
            Stage::SurfaceRegion => {
                needs.contains(Needs::FREE_SURFACE.union(Needs::SURFACE_REGION))
            }
        }
    }
}

/// The wall particles of the wall pre-pass, listed anew with each neighbour list.
#[derive(Default)]
pub(super) struct WallLists<D: Dim> {
    /// Index and state of every wall particle with fluid in its neighbour list,
    /// so that the pass's parallel split is by work.
    pub(super) near: Vec<(u32, WallState<D>)>,
    /// The other wall particles: no fluid in reach while the list lasts, so their
    /// state, the one of an empty sum, is computed once per list (`far_due`).
    pub(super) far: Vec<(u32, WallState<D>)>,
    pub(super) far_due: bool,
    /// Whether a fluid particle is in each particle's neighbour list (walls only).
    pub(super) near_fluid: Vec<bool>,
}

/// The pre-passes a term set needs, their buffers and their results.
pub(super) struct Prepasses<D: Dim> {
    /// Pre-pass results.
    pub(super) aux: Aux<D>,
    /// The stages the terms need, in order.
    stages: Vec<Stage>,
    /// What the terms need in a combined or split evaluation.
    pub(super) needs: Needs,
    /// What the standard terms alone need (the stages that skip the frozen D).
    pub(super) needs_standard: Needs,
    /// The pressure closure's derived fields (p/ρ², …).
    pub(super) derived: Derived,
    /// The velocity the viscous terms read: u, and the walls' ghost velocity.
    pub(super) u_visc: Vec<D::V>,
    pub(super) walls: WallLists<D>,
    renorm_out: Vec<RenormalisationOut<D>>,
    pub(super) surface_pass: FreeSurfacePass,
    pub(super) delta_plus: Option<DeltaPlus>,
    filter_out: Vec<f64>,
}

impl<D: Dim> Prepasses<D> {
    /// The pipeline of `terms` (and of the shifting `config` asks for) over
    /// particles of velocity `u`.
    pub(super) fn new<K: Kernel, T: Term<D>>(
        terms: &T,
        kernel: &K,
        config: &SimConfig<D>,
        u: &[D::V],
    ) -> Self {
        let n = u.len();
        // Shifting needs the free surface. Like the diffusion D, δu is frozen through
        // the stages of RK4 with frozen diffusion (computed in the first stage).
        let shift_needs = if config.shifting.is_some() {
            Needs::FREE_SURFACE.union(Needs::DELTA_U)
        } else {
            Needs::NONE
        };
        let needs = terms.needs().union(shift_needs);
        let needs_standard = terms.needs_standard();
        let delta_plus = config.shifting.map(|s| DeltaPlus {
            params: s.params,
            h: kernel.h(),
            u_ref: s.u_ref,
            w_dx: kernel.w(s.dx),
            rho0: config.eos.rho0(),
        });
        let any = needs.union(needs_standard);
        let stages = (Stage::ALL.into_iter())
            .filter(|s| s.runs(any) && (*s != Stage::Shifting || delta_plus.is_some()))
            .collect();
        Prepasses {
            aux: aux_for(needs, n),
            stages,
            needs,
            needs_standard,
            derived: Derived::default(),
            u_visc: u.to_vec(),
            walls: WallLists {
                far_due: true,
                ..Default::default()
            },
            renorm_out: if needs.any(Needs::RENORMALISATION) {
                vec![Default::default(); PREPASS_BLOCK.min(n.max(1))]
            } else {
                Vec::new()
            },
            surface_pass: FreeSurfacePass {
                detection: config.shifting.map(|s| s.detection).unwrap_or_default(),
                h: 0.5 * kernel.radius(),
            },
            delta_plus,
            filter_out: Vec::new(),
        }
    }
}

/// The pre-pass result arrays of `n` particles that `needs` asks for (the
/// others stay empty).
fn aux_for<D: Dim>(needs: Needs, n: usize) -> Aux<D> {
    let mut aux = Aux::<D>::default();
    if needs.any(Needs::RENORMALISATION) {
        aux.lambda = vec![1.0; n];
    }
    if needs.contains(Needs::L_MATRIX) {
        aux.l_matrix = vec![Default::default(); n];
    }
    let zeros = |on: bool| if on { vec![D::V::ZERO; n] } else { Vec::new() };
    aux.grad_rho = zeros(needs.contains(Needs::GRAD_RHO));
    aux.grad_p = zeros(needs.contains(Needs::GRAD_P));
    aux.normal = zeros(needs.contains(Needs::FREE_SURFACE));
    aux.delta_u = zeros(needs.contains(Needs::DELTA_U));
    let flags = |on: bool| if on { vec![false; n] } else { Vec::new() };
    aux.free_surface = flags(needs.contains(Needs::FREE_SURFACE));
    aux.surface_region = flags(needs.contains(Needs::SURFACE_REGION));
    if needs.contains(Needs::GRAD_U) {
        aux.grad_u = vec![Default::default(); n];
    }
    if needs.contains(Needs::DIV_U) {
        aux.div_u = vec![0.0; n];
    }
    if needs.contains(Needs::STRAIN) {
        aux.strain = vec![0.0; n];
    }
    aux
}

impl<D: Dim, K: Kernel, T: Shaped<D>> Simulation<D, K, T> {
    pub(super) fn wall_pass(&mut self) {
        let Some(wall) = self.config.wall else { return };
        let t0 = Instant::now();
        // The pass reads the fluid's p, ρ and u and gives the walls' ones: its
        // results go into the list of wall particles, then into the fields.
        // The walls out of the fluid's reach once per list (their state does not
        // change while it lasts), the others at every evaluation.
        let mut states = std::mem::take(&mut self.passes.walls.near);
        let mut far = std::mem::take(&mut self.passes.walls.far);
        let far_due = std::mem::take(&mut self.passes.walls.far_due);
        let f = self.fields();
        self.cells.run_pass_on(&self.kernel, &f, &wall, &mut states);
        if far_due {
            self.cells.run_pass_on(&self.kernel, &f, &wall, &mut far);
        }
        self.passes
            .u_visc
            .par_iter_mut()
            .zip(self.state.u.par_iter())
            .with_min_len(4096)
            .for_each(|(uv, u)| *uv = *u);
        let written = if far_due { &far[..] } else { &[] };
        for &(i, w) in states.iter().chain(written) {
            let i = i as usize;
            self.state.p[i] = w.p;
            self.state.rho[i] = w.rho;
            self.passes.u_visc[i] = w.u_ghost;
        }
        self.passes.walls.near = states;
        self.passes.walls.far = far;
        self.timers.walls += t0.elapsed();
    }

    /// Runs the stages of the pipeline that `needs` (the evaluation's) selects.
    pub(super) fn run_prepasses(&mut self, needs: Needs) {
        for k in 0..self.passes.stages.len() {
            let stage = self.passes.stages[k];
            if !stage.runs(needs) {
                continue;
            }
            let t0 = Instant::now();
            match stage {
                Stage::Renormalisation => self.renormalisation_pass(needs),
                Stage::FreeSurface => self.free_surface_pass(),
                Stage::SurfaceRegion => self.surface_region_pass(),
                Stage::Shifting => self.shifting_pass(),
            }
            match stage {
                Stage::Renormalisation => self.timers.renormalisation += t0.elapsed(),
                _ => self.timers.shifting += t0.elapsed(),
            }
        }
    }

    fn renormalisation_pass(&mut self, needs: Needs) {
        let pass = Renormalisation { needs };
        // The pass reads nothing of `aux`: it is held apart while the pass runs,
        // and the results go there block by block.
        let mut aux = std::mem::take(&mut self.passes.aux);
        let mut buf = std::mem::take(&mut self.passes.renorm_out);
        let f = self.fields();
        self.cells
            .run_pass_blocks(&self.kernel, &f, &pass, &mut buf, |start, out| {
                RenormalisationOut::store(&mut aux, start, out)
            });
        self.passes.aux = aux;
        self.passes.renorm_out = buf;
    }

    /// Free-surface flags (Marrone et al. 2010), after the renormalisation
    /// pre-pass. Wall entries are cleared: arrays are reordered between steps
    /// and only fluid entries are written.
    fn free_surface_pass(&mut self) {
        let n = self.len();
        // No pass reads the field it writes: it leaves `aux` while the pass
        // runs, so the results go straight into it.
        let mut flags = std::mem::take(&mut self.passes.aux.free_surface);
        // Particles the pass decides without a scan keep this value.
        let d = self.passes.surface_pass.detection;
        flags.clear();
        let lambda = &self.passes.aux.lambda;
        flags.extend((0..n).map(|i| self.kind[i] == Kind::Fluid && lambda[i] <= d.lambda_min));
        let f = self.fields();
        (self.cells).run_pass(&self.kernel, &f, &self.passes.surface_pass, &mut flags);
        self.passes.aux.free_surface = flags;
    }

    /// The free-surface region, for a term that reads it.
    fn surface_region_pass(&mut self) {
        let mut region = std::mem::take(&mut self.passes.aux.surface_region);
        region.clear();
        region.resize(self.len(), false);
        (self.cells).run_pass(&self.kernel, &self.fields(), &SurfaceRegion, &mut region);
        self.passes.aux.surface_region = region;
    }

    /// The δ⁺ shifting velocity.
    fn shifting_pass(&mut self) {
        let Some(dp) = self.passes.delta_plus else {
            return;
        };
        let mut du = std::mem::take(&mut self.passes.aux.delta_u);
        du.clear();
        du.resize(self.len(), D::V::ZERO);
        (self.cells).run_pass(&self.kernel, &self.fields(), &dp, &mut du);
        self.passes.aux.delta_u = du;
    }

    /// Replaces the density of every fluid particle by its Shepard or MLS
    /// interpolation (between steps), then applies the pressure closure. Wall
    /// particles enter with the state of the latest wall pre-pass.
    pub fn reinitialise_density(&mut self, filter: DensityFilter) {
        self.begin_step();
        let eos = self.config.eos;
        self.passes
            .derived
            .update(&self.state.rho, &self.state.p, &self.state.m, &eos);
        let mut out = std::mem::take(&mut self.passes.filter_out);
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
        self.passes.filter_out = out;
        self.state_changed();
    }
}
