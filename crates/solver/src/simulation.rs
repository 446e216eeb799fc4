//! The particle system: state, neighbour list, pre-passes and the fused pair pass.

use crate::setup::ParticleSet;
use rayon::prelude::*;
use sph_core::{
    fused_visits, permute_in_place, retain_mask, Aux, BoundCoefficients, Context, Dim, Eos,
    EvalMode, Evolved, Fields, Kind, Needs, RatePair, Shaped, State, System, Term, Vector,
};
use sph_kernels::Kernel;
use sph_neighbours::{BuildError, CellList, Grid};
use sph_shifting::{DeltaPlus, DeltaPlusParams, FreeSurfaceDetection};
use sph_terms::{AdamiWall, WallState};
use std::time::{Duration, Instant};

mod checkpoint;
mod prepasses;
mod rates;
mod system;

use prepasses::Prepasses;
use rates::RateCache;

/// Geometry and closure settings of a simulation.
#[derive(Clone, Debug)]
pub struct SimConfig<D: Dim> {
    /// Domain lower corner (3 entries, unused ones ignored).
    pub min: [f64; 3],
    /// Domain upper corner.
    pub max: [f64; 3],
    /// Periodic axes.
    pub periodic: [bool; 3],
    /// Equation of state (pressure closure when pressure is not evolved).
    pub eos: Eos,
    /// Wall extrapolation; `None` when the scene has no walls.
    pub wall: Option<AdamiWall<D>>,
    /// Neighbour-list skin as a fraction of the kernel support.
    pub skin: f64,
    /// Particle shifting (δ⁺-SPH); `None` for Lagrangian particles.
    pub shifting: Option<ShiftingConfig>,
    /// Initial particle spacing Δx (read by models through [`Context::dx`]).
    pub dx: f64,
    /// Gravity as (x, y, z), for the models that read it ([`Context::gravity`]).
    pub gravity: [f64; 3],
    /// Coefficients of the viscous time-step bounds.
    pub bounds: BoundCoefficients,
}

/// δ⁺ shifting of a simulation: parameters and the scales the kernel needs.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ShiftingConfig {
    /// δ⁺ parameters.
    pub params: DeltaPlusParams,
    /// Free-surface detection thresholds.
    pub detection: FreeSurfaceDetection,
    /// Reference speed U = Ma c0.
    pub u_ref: f64,
    /// Initial particle spacing Δx (for W(Δx)).
    pub dx: f64,
}

/// Time spent per phase of the right-hand side.
#[derive(Copy, Clone, Debug, Default)]
pub struct Timers {
    /// Neighbour-list builds and particle reordering.
    pub neighbours: Duration,
    /// Wall extrapolation pre-pass.
    pub walls: Duration,
    /// Renormalisation pre-pass.
    pub renormalisation: Duration,
    /// Free-surface detection and shifting pre-passes.
    pub shifting: Duration,
    /// Fused pair pass.
    pub pairs: Duration,
    /// Sweep of the pairs for the bound of coefficients that follow the flow
    /// (δ-LES; zero for other schemes).
    pub flow_bound: Duration,
}

/// A weakly-compressible SPH system with the term set `T`, kernel `K`, in
/// dimension `D`: the particles, the neighbour list, the pre-pass pipeline that
/// the terms' needs select ([`Prepasses`]), the rates of the latest evaluation
/// ([`RateCache`]) and the step's own state ([`StepState`]).
pub struct Simulation<D: Dim, K: Kernel, T: Term<D>> {
    /// Integrated fields. Code that writes them directly (not through an
    /// integrator) calls [`System::state_changed`] afterwards: it closes the
    /// pressure and makes the next step check the neighbour list.
    pub state: State<D>,
    /// Kind of each particle.
    pub kind: Vec<Kind>,
    /// Original index of each particle (particles are reordered by cell).
    pub id: Vec<u32>,
    /// The composed terms.
    pub terms: T,
    /// The kernel.
    pub kernel: K,
    /// Closure and walls.
    pub config: SimConfig<D>,
    /// The neighbour list.
    pub cells: CellList<D>,
    /// Right-hand-side evaluations so far.
    pub evaluations: usize,
    /// Phase timers.
    pub timers: Timers,
    /// What every model shares: from the kernel and `config`.
    ctx: Context,
    /// The pre-passes and their results.
    passes: Prepasses<D>,
    /// The rates of the latest evaluation.
    rates: RateCache<D>,
    /// Time, step size and the neighbour list's bookkeeping between steps.
    step: StepState,
}

/// What a simulation keeps between steps besides the particles.
#[derive(Default)]
struct StepState {
    t: f64,
    dt: f64,
    /// Whether the integrator advances each particle (the fluid ones).
    advance: Vec<bool>,
    /// The list was rebuilt in the middle of the previous step (without the
    /// wrap and reorder that `begin_step` then does).
    rebuilt_mid_step: bool,
    /// The positions have not changed since the list check found no rebuild
    /// due (the step's next check can be skipped).
    x_checked: bool,
    /// Bit set of the in-place permutation at a rebuild.
    permuted: Vec<u64>,
}

impl<D: Dim, K: Kernel, T: Shaped<D>> Simulation<D, K, T> {
    /// Assembles a simulation from particles, a kernel and terms.
    pub fn new(
        set: ParticleSet<D>,
        kernel: K,
        terms: T,
        config: SimConfig<D>,
    ) -> Result<Self, BuildError> {
        let radius = kernel.radius();
        let skin = config.skin * radius;
        let grid = Grid::new(D::N, config.min, config.max, config.periodic, radius + skin)?;
        let n = set.len();
        let ctx = Context {
            gravity: config.gravity,
            bounds: config.bounds,
            ..Context::new(kernel.h(), radius, config.eos, config.dx)
        };
        let evolved = terms.evolves();
        let mut sim = Simulation {
            passes: Prepasses::new(&terms, &kernel, &config, &set.state.u),
            rates: RateCache::new(evolved, n),
            step: StepState {
                advance: set.kind.iter().map(|k| *k == Kind::Fluid).collect(),
                ..Default::default()
            },
            state: set.state,
            kind: set.kind,
            id: (0..n as u32).collect(),
            terms,
            kernel,
            cells: CellList::new(grid, radius, skin),
            evaluations: 0,
            timers: Timers::default(),
            ctx,
            config,
        };
        sim.begin_step();
        sim.state_changed();
        let eos = sim.config.eos;
        sim.passes
            .derived
            .update(&sim.state.rho, &sim.state.p, &sim.state.m, &eos);
        Ok(sim)
    }

    /// Pre-pass results (renormalisation, gradients, free surface, δu; empty
    /// where no term needs them).
    pub fn aux(&self) -> &Aux<D> {
        &self.passes.aux
    }

    /// The pre-pass results to write (a test that sets them by hand; the next
    /// evaluation computes them again).
    pub fn aux_mut(&mut self) -> &mut Aux<D> {
        &mut self.passes.aux
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.state.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.state.is_empty()
    }

    /// Fields this term set integrates.
    pub fn evolved(&self) -> Evolved {
        self.rates.evolved
    }

    /// What every model of the run shares (h, the kernel's support, c0, ρ0, the
    /// equation of state, Δx, gravity, the bound coefficients).
    pub fn context(&self) -> &Context {
        &self.ctx
    }

    /// The smallest time-step bound the terms impose (viscous, diffusive), if any.
    pub fn term_dt_bound(&self) -> Option<f64> {
        self.terms.dt_bound(&self.ctx)
    }

    /// Declares the size of the step about to be taken (read by terms through
    /// [`Fields::dt`]).
    pub fn set_step(&mut self, dt: f64) {
        self.step.dt = dt;
    }

    /// Puts back the start of a failed step from the integrator's snapshot
    /// ([`State::restore_from`]), with the pressure closure and the walls'
    /// extrapolated state recomputed from it.
    pub fn restore(&mut self, snap: &State<D>) {
        self.state.restore_from(snap, self.rates.evolved);
        self.passes.walls.far_due = true;
        self.state_changed();
        self.wall_pass();
    }

    /// The δ⁺ shifting, when on.
    pub fn shifting(&self) -> Option<&DeltaPlus> {
        self.passes.delta_plus.as_ref()
    }

    /// A copy of the rates of the latest evaluation, per particle: `q` as in
    /// [`Parts::rates`], `d` the frozen D of the step's split evaluation (zero
    /// after a combined one). For inspection; the integrators borrow them
    /// through [`System::parts`].
    pub fn rates(&self) -> Vec<RatePair<D>> {
        (0..self.len())
            .map(|i| RatePair {
                q: self.rates.latest.get(i),
                d: self.rates.frozen_rate(i),
            })
            .collect()
    }

    /// Called before each step: when the neighbour list is stale, wraps periodic
    /// positions, rebuilds the list and reorders every per-particle array by cell.
    pub fn begin_step(&mut self) {
        // A rebuild in the middle of the previous step (multi-stage integrators)
        // resets the list's reference positions but neither wraps nor reorders:
        // do both now.
        // A check in the last step may have found the list about to expire: the
        // rebuild is taken here, with the reorder, not in the next evaluation.
        if !self.step.rebuilt_mid_step && !self.cells.rebuild_ahead() && !self.list_check_due() {
            return;
        }
        self.rebuild();
    }

    /// Whether the neighbour list is due for a rebuild: the check against the
    /// positions, skipped when they have not moved since a check found the list
    /// fresh (kick-drift-kick's second half does not move them, and RK4's step
    /// evaluates at the positions `begin_step` checked).
    fn list_check_due(&mut self) -> bool {
        if self.step.x_checked {
            return false;
        }
        let due = self.cells.check_rebuild(&self.state.x);
        self.step.x_checked = !due;
        due
    }

    /// Wraps periodic positions, rebuilds the list and reorders every
    /// per-particle array by cell.
    fn rebuild(&mut self) {
        self.step.rebuilt_mid_step = false;
        self.step.x_checked = false;
        let t0 = Instant::now();
        let g = self.cells.grid.clone();
        self.state.x.par_iter_mut().for_each(|x| g.wrap(x, D::N));
        self.cells.build(&self.state.x);
        let order = self.cells.order();
        let done = &mut self.step.permuted;
        self.state.permute(order, done);
        permute_in_place(&mut self.kind, order, done);
        permute_in_place(&mut self.id, order, done);
        permute_in_place(&mut self.step.advance, order, done);
        self.rates.permute(order, done);
        // The pre-pass results stay readable between steps (the time-step bound
        // of δ-LES reads the strain before the next evaluation).
        self.passes.aux.permute(order, done);
        self.cells.reordered(&self.state.x);
        self.build_list();
        self.timers.neighbours += t0.elapsed();
    }

    /// Takes the particles `remove` (indices, any order) out of the simulation:
    /// every per-particle array keeps the others in order, the neighbour list
    /// is rebuilt, the walls are extrapolated again and the rates are marked
    /// stale (the next step evaluates them afresh). For fluid particles that
    /// left the domain (see the runner's lost particles).
    pub fn remove_particles(&mut self, remove: &[usize]) {
        if remove.is_empty() {
            return;
        }
        let mut keep = vec![true; self.len()];
        for &i in remove {
            keep[i] = false;
        }
        self.state.retain(&keep);
        retain_mask(&mut self.kind, &keep);
        retain_mask(&mut self.id, &keep);
        retain_mask(&mut self.step.advance, &keep);
        retain_mask(&mut self.passes.u_visc, &keep);
        self.rates.retain(&keep);
        self.passes.aux.retain(&keep);
        self.rebuild();
        self.state_changed();
        self.wall_pass();
    }

    /// Builds the Verlet list, lists the wall particles and marks which of them
    /// have a fluid particle in the list (the wall pre-pass skips the others'
    /// sums; no list and no marks without walls).
    fn build_list(&mut self) {
        // The fused pass sweeps the fluid particles (sph_core::scatter). With no
        // pre-pass over the fluid at each evaluation, it is the only pass over
        // the fluid's lists, and they hold only the pairs it visits.
        let kind = &self.kind;
        let fluid = |i: usize| kind[i] == Kind::Fluid;
        if self.half_list() {
            self.cells
                .build_half_list(&self.state.x, fluid, |i, j| fused_visits(kind, i, j));
        } else {
            self.cells.build_list_swept(&self.state.x, fluid);
        }
        if self.config.wall.is_none() {
            return;
        }
        self.passes.walls.near_fluid.resize(self.kind.len(), true);
        let (cells, kind) = (&self.cells, &self.kind);
        self.passes
            .walls
            .near_fluid
            .par_iter_mut()
            .enumerate()
            .with_min_len(1024)
            .for_each(|(i, near)| {
                *near = kind[i] != Kind::Wall
                    || cells
                        .list_any(i, |j| kind[j] == Kind::Fluid)
                        .unwrap_or(true);
            });
        self.passes.walls.near.clear();
        self.passes.walls.far.clear();
        for (i, k) in self.kind.iter().enumerate() {
            if *k == Kind::Wall {
                let entry = (i as u32, WallState::default());
                if self.passes.walls.near_fluid[i] {
                    self.passes.walls.near.push(entry);
                } else {
                    self.passes.walls.far.push(entry);
                }
            }
        }
        self.passes.walls.far_due = true;
    }

    /// Whether the fluid particles' neighbour lists hold only the pairs the fused
    /// pass visits ([`sph_neighbours::CellList::build_half_list`]): when no
    /// pre-pass (renormalisation, free surface, shifting) nor a time-step bound
    /// that follows the flow gathers over the fluid at every evaluation. The
    /// passes that run now and then (density filters, wall forces of the
    /// probes) then visit the cells.
    fn half_list(&self) -> bool {
        self.passes.needs == Needs::NONE && !self.terms.has_flow_bound()
    }

    pub(crate) fn fields(&self) -> Fields<'_, D> {
        Fields {
            x: &self.state.x,
            u: &self.state.u,
            u_visc: &self.passes.u_visc,
            rho: &self.state.rho,
            p: &self.state.p,
            m: &self.state.m,
            kind: &self.kind,
            derived: &self.passes.derived,
            aux: &self.passes.aux,
            near_fluid: &self.passes.walls.near_fluid,
            t: self.step.t,
            dt: self.step.dt,
            ctx: self.ctx,
        }
    }

    /// The fused pair pass alone: the rates from the current fields and the
    /// pre-pass results of the latest evaluation (what `evaluate` runs after the
    /// wall, renormalisation and shifting pre-passes; exposed for benchmarks).
    pub fn pair_pass(&mut self, mode: EvalMode) {
        let t0 = Instant::now();
        let n = self.len();
        if mode == EvalMode::Split {
            self.rates.frozen.resize(n);
        }
        let mut rates = std::mem::take(&mut self.rates.latest);
        let mut frozen = std::mem::take(&mut self.rates.frozen);
        let a2 = self.terms.with_shape(crate::fused::RhsVisitor {
            cells: &self.cells,
            kernel: &self.kernel,
            f: self.fields(),
            mode,
            rates: &mut rates,
            frozen: &mut frozen,
        });
        self.rates.latest = rates;
        self.rates.frozen = frozen;
        match mode {
            EvalMode::Split => self.rates.frozen_current = true,
            EvalMode::Combined => self.rates.frozen_current = false,
            EvalMode::StandardOnly => {}
        }
        // A standard-only evaluation's bound would lack the frozen D.
        self.rates.max_acc2 = (mode != EvalMode::StandardOnly).then_some(a2);
        self.timers.pairs += t0.elapsed();
    }

    /// The time-step bound of the terms whose coefficients follow the flow, from
    /// the fields of the latest evaluation (the largest pair rate; no sweep when
    /// no term has such a bound).
    pub fn flow_dt_bound(&mut self) -> Option<f64> {
        if !self.terms.has_flow_bound() {
            return None;
        }
        let t0 = Instant::now();
        let b = crate::flow_bound::flow_dt_bound(
            &self.cells,
            &self.kernel,
            &self.fields(),
            &self.terms,
        );
        self.timers.flow_bound += t0.elapsed();
        b
    }

    /// Largest |du/dt| over fluid particles in the latest rates (taken by the
    /// pair pass that wrote them where it could).
    pub fn max_acceleration(&self) -> f64 {
        if let Some(a2) = self.rates.max_acc2 {
            return a2.sqrt();
        }
        (0..self.len())
            .into_par_iter()
            .with_min_len(4096)
            .filter(|&i| self.kind[i] == Kind::Fluid)
            .map(|i| (self.rates.latest.get(i).du + self.rates.frozen_rate(i).du).norm2())
            .reduce(|| 0.0, f64::max)
            .sqrt()
    }
}
