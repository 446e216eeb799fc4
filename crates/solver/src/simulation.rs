//! The particle system: state, neighbour list, pre-passes and the fused pair pass.

use crate::setup::ParticleSet;
use rayon::prelude::*;
use sph_core::{
    fused_visits, permute_in_place, retain_mask, Aux, BoundCoefficients, Context, Derived, Dim,
    Eos, EquationOfState, EvalMode, Evolved, Fields, Kind, Needs, RateArray, RatePair, Rates,
    Shaped, State, System, Term, Vector,
};
use sph_kernels::Kernel;
use sph_neighbours::{BuildError, CellList, Grid};
use sph_shifting::{DeltaPlus, DeltaPlusParams, FreeSurfaceDetection, FreeSurfacePass};
use sph_terms::{AdamiWall, RenormalisationOut, WallState};
use std::time::{Duration, Instant};

mod prepasses;
mod system;

/// Particles per block of the wall and renormalisation pre-passes (the size of
/// their output buffers).
const PREPASS_BLOCK: usize = 4096;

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

/// A weakly-compressible SPH system with the term set `T`, kernel `K`, in dimension `D`.
pub struct Simulation<D: Dim, K: Kernel, T: Term<D>> {
    /// Integrated fields. Code that writes them directly (not through an
    /// integrator) calls [`System::state_changed`] afterwards: it closes the
    /// pressure and makes the next step check the neighbour list.
    pub state: State<D>,
    /// Kind of each particle.
    pub kind: Vec<Kind>,
    /// Original index of each particle (particles are reordered by cell).
    pub id: Vec<u32>,
    /// Pre-pass results.
    pub aux: Aux<D>,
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
    advance: Vec<bool>,
    u_visc: Vec<D::V>,
    derived: Derived,
    /// Q + D after a combined evaluation, Q after a split or standard-only one.
    rates: RateArray<D>,
    /// The frozen D of the latest split evaluation (allocated at the first).
    frozen: RateArray<D>,
    /// Whether `frozen` belongs to the current step (no combined evaluation since).
    frozen_current: bool,
    /// max |du/dt|² of the fluid in `rates` (+ `frozen`), when the evaluation
    /// that wrote them took it (combined and split ones); `None` once the rates
    /// change otherwise.
    max_acc2: Option<f64>,
    rates_valid: bool,
    /// Index and state of every wall particle with fluid in its neighbour list,
    /// from the latest wall pre-pass (listed anew with each neighbour list), so
    /// that the pass's parallel split is by work.
    wall_states: Vec<(u32, WallState<D>)>,
    /// The other wall particles: no fluid in reach while the list lasts, so their
    /// state, the one of an empty sum, is computed once per list
    /// (`far_walls_due`).
    far_walls: Vec<(u32, WallState<D>)>,
    far_walls_due: bool,
    renorm_out: Vec<RenormalisationOut<D>>,
    rebuilt_mid_step: bool,
    /// The positions have not changed since the list check found no rebuild
    /// due (the step's next check can be skipped).
    x_checked: bool,
    surface_pass: FreeSurfacePass,
    delta_plus: Option<DeltaPlus>,
    needs: Needs,
    needs_standard: Needs,
    evolved: Evolved,
    t: f64,
    dt: f64,
    /// Bit set of the in-place permutation at a rebuild.
    permuted: Vec<u64>,
    /// Whether a fluid particle is in each particle's neighbour list (walls only).
    near_fluid: Vec<bool>,
    filter_out: Vec<f64>,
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
        // Shifting needs the free surface. Like the diffusion D, δu is frozen through
        // the stages of RK4 with frozen diffusion (computed in the first stage).
        let shift_needs = if config.shifting.is_some() {
            Needs::FREE_SURFACE.union(Needs::DELTA_U)
        } else {
            Needs::NONE
        };
        let needs = terms.needs().union(shift_needs);
        let terms_needs_standard = terms.needs_standard();
        let delta_plus = config.shifting.map(|s| DeltaPlus {
            params: s.params,
            h: kernel.h(),
            u_ref: s.u_ref,
            w_dx: kernel.w(s.dx),
            rho0: config.eos.rho0(),
        });
        let surface_pass = FreeSurfacePass {
            detection: config.shifting.map(|s| s.detection).unwrap_or_default(),
            h: 0.5 * radius,
        };
        let evolved = terms.evolves();
        let ctx = Context {
            gravity: config.gravity,
            bounds: config.bounds,
            ..Context::new(kernel.h(), radius, config.eos, config.dx)
        };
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
        if needs.contains(Needs::FREE_SURFACE) {
            aux.free_surface = vec![false; n];
        }
        if needs.contains(Needs::SURFACE_REGION) {
            aux.surface_region = vec![false; n];
        }
        if needs.contains(Needs::GRAD_U) {
            aux.grad_u = vec![Default::default(); n];
        }
        if needs.contains(Needs::DIV_U) {
            aux.div_u = vec![0.0; n];
        }
        if needs.contains(Needs::STRAIN) {
            aux.strain = vec![0.0; n];
        }
        let advance = set.kind.iter().map(|k| *k == Kind::Fluid).collect();
        let mut sim = Simulation {
            u_visc: set.state.u.clone(),
            derived: Derived::default(),
            state: set.state,
            kind: set.kind,
            id: (0..n as u32).collect(),
            aux,
            terms,
            kernel,
            cells: CellList::new(grid, radius, skin),
            evaluations: 0,
            timers: Timers::default(),
            ctx,
            advance,
            rates: {
                let mut r = RateArray::new(evolved);
                r.resize(n);
                r
            },
            frozen: RateArray::new(evolved),
            frozen_current: false,
            max_acc2: None,
            rates_valid: false,
            wall_states: Vec::new(),
            far_walls: Vec::new(),
            far_walls_due: true,
            renorm_out: if needs.any(Needs::RENORMALISATION) {
                vec![Default::default(); PREPASS_BLOCK.min(n.max(1))]
            } else {
                Vec::new()
            },
            rebuilt_mid_step: false,
            x_checked: false,
            surface_pass,
            delta_plus,
            config,
            needs,
            needs_standard: terms_needs_standard,
            evolved,
            t: 0.0,
            dt: 0.0,
            permuted: Vec::new(),
            near_fluid: Vec::new(),
            filter_out: Vec::new(),
        };
        sim.begin_step();
        sim.state_changed();
        let eos = sim.config.eos;
        sim.derived
            .update(&sim.state.rho, &sim.state.p, &sim.state.m, &eos);
        Ok(sim)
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
        self.evolved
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
        self.dt = dt;
    }

    /// Puts back the start of a failed step from the integrator's snapshot
    /// ([`State::restore_from`]), with the pressure closure and the walls'
    /// extrapolated state recomputed from it.
    pub fn restore(&mut self, snap: &State<D>) {
        self.state.restore_from(snap, self.evolved);
        self.far_walls_due = true;
        self.state_changed();
        self.wall_pass();
    }

    /// The δ⁺ shifting, when on.
    pub fn shifting(&self) -> Option<&DeltaPlus> {
        self.delta_plus.as_ref()
    }

    /// A copy of the rates of the latest evaluation, per particle: `q` as in
    /// [`Parts::rates`], `d` the frozen D of the step's split evaluation (zero
    /// after a combined one). For inspection; the integrators borrow them
    /// through [`System::parts`].
    pub fn rates(&self) -> Vec<RatePair<D>> {
        (0..self.len())
            .map(|i| RatePair {
                q: self.rates.get(i),
                d: self.frozen_rate(i),
            })
            .collect()
    }

    /// The frozen D of particle `i` in the current step, or zero.
    fn frozen_rate(&self, i: usize) -> Rates<D> {
        if self.frozen_current {
            self.frozen.get(i)
        } else {
            Rates::ZERO
        }
    }

    /// Called before each step: when the neighbour list is stale, wraps periodic
    /// positions, rebuilds the list and reorders every per-particle array by cell.
    pub fn begin_step(&mut self) {
        // A rebuild in the middle of the previous step (multi-stage integrators)
        // resets the list's reference positions but neither wraps nor reorders:
        // do both now.
        // A check in the last step may have found the list about to expire: the
        // rebuild is taken here, with the reorder, not in the next evaluation.
        if !self.rebuilt_mid_step && !self.cells.rebuild_ahead() && !self.list_check_due() {
            return;
        }
        self.rebuild();
    }

    /// Whether the neighbour list is due for a rebuild: the check against the
    /// positions, skipped when they have not moved since a check found the list
    /// fresh (kick-drift-kick's second half does not move them, and RK4's step
    /// evaluates at the positions `begin_step` checked).
    fn list_check_due(&mut self) -> bool {
        if self.x_checked {
            return false;
        }
        let due = self.cells.check_rebuild(&self.state.x);
        self.x_checked = !due;
        due
    }

    /// Wraps periodic positions, rebuilds the list and reorders every
    /// per-particle array by cell.
    fn rebuild(&mut self) {
        self.rebuilt_mid_step = false;
        self.x_checked = false;
        let t0 = Instant::now();
        let g = self.cells.grid.clone();
        self.state.x.par_iter_mut().for_each(|x| g.wrap(x, D::N));
        self.cells.build(&self.state.x);
        let order = self.cells.order();
        let done = &mut self.permuted;
        self.state.permute(order, done);
        permute_in_place(&mut self.kind, order, done);
        permute_in_place(&mut self.id, order, done);
        permute_in_place(&mut self.advance, order, done);
        self.rates.permute(order, done);
        self.frozen.permute(order, done);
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
        retain_mask(&mut self.advance, &keep);
        retain_mask(&mut self.u_visc, &keep);
        self.rates.retain(&keep);
        self.frozen.retain(&keep);
        self.max_acc2 = None;
        self.aux.retain(&keep);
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
        self.near_fluid.resize(self.kind.len(), true);
        let (cells, kind) = (&self.cells, &self.kind);
        self.near_fluid
            .par_iter_mut()
            .enumerate()
            .with_min_len(1024)
            .for_each(|(i, near)| {
                *near = kind[i] != Kind::Wall
                    || cells
                        .list_any(i, |j| kind[j] == Kind::Fluid)
                        .unwrap_or(true);
            });
        self.wall_states.clear();
        self.far_walls.clear();
        for (i, k) in self.kind.iter().enumerate() {
            if *k == Kind::Wall {
                let entry = (i as u32, WallState::default());
                if self.near_fluid[i] {
                    self.wall_states.push(entry);
                } else {
                    self.far_walls.push(entry);
                }
            }
        }
        self.far_walls_due = true;
    }

    /// Whether the fluid particles' neighbour lists hold only the pairs the fused
    /// pass visits ([`sph_neighbours::CellList::build_half_list`]): when no
    /// pre-pass (renormalisation, free surface, shifting) nor a time-step bound
    /// that follows the flow gathers over the fluid at every evaluation. The
    /// passes that run now and then (density filters, wall forces of the
    /// probes) then visit the cells.
    fn half_list(&self) -> bool {
        self.needs == Needs::NONE && !self.terms.has_flow_bound()
    }

    pub(crate) fn fields(&self) -> Fields<'_, D> {
        Fields {
            x: &self.state.x,
            u: &self.state.u,
            u_visc: &self.u_visc,
            rho: &self.state.rho,
            p: &self.state.p,
            m: &self.state.m,
            kind: &self.kind,
            derived: &self.derived,
            aux: &self.aux,
            near_fluid: &self.near_fluid,
            t: self.t,
            dt: self.dt,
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
            self.frozen.resize(n);
        }
        let mut rates = std::mem::take(&mut self.rates);
        let mut frozen = std::mem::take(&mut self.frozen);
        let a2 = self.terms.with_shape(crate::fused::RhsVisitor {
            cells: &self.cells,
            kernel: &self.kernel,
            f: self.fields(),
            mode,
            rates: &mut rates,
            frozen: &mut frozen,
        });
        self.rates = rates;
        self.frozen = frozen;
        match mode {
            EvalMode::Split => self.frozen_current = true,
            EvalMode::Combined => self.frozen_current = false,
            EvalMode::StandardOnly => {}
        }
        // A standard-only evaluation's bound would lack the frozen D.
        self.max_acc2 = (mode != EvalMode::StandardOnly).then_some(a2);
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
        if let Some(a2) = self.max_acc2 {
            return a2.sqrt();
        }
        (0..self.len())
            .into_par_iter()
            .with_min_len(4096)
            .filter(|&i| self.kind[i] == Kind::Fluid)
            .map(|i| (self.rates.get(i).du + self.frozen_rate(i).du).norm2())
            .reduce(|| 0.0, f64::max)
            .sqrt()
    }
}
