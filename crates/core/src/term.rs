//! The term traits: how a physical or numerical model plugs into the solver.
//!
//! A right-hand-side evaluation ("stage") is one fused, parallel pair pass over
//! every active [`Term`], preceded by the pre-passes the terms ask for through
//! [`Needs`] (wall extrapolation, renormalised gradients, position corrections).
//! Each term says, per pair (i, j), what neighbour j adds to the rates of
//! particle i; the solver owns the neighbour loop, so no term writes one.
//!
//! * Composition in Rust: a tuple of terms is a term, `Option<T>` is a term
//!   (`None` costs one predicted branch), and enums of terms are terms.
//! * Frozen diffusion (the seed's RK4): a term of class
//!   [`TermClass::Diffusive`] is evaluated once per step and held through the
//!   stages; [`EvalMode`] tells a pass which classes to evaluate and where to
//!   put them.
//! * State variables: a term declares which fields it makes evolve
//!   ([`Term::evolves`]); pressure-evolving (EDAC) and mass-evolving (ALE)
//!   schemes are ordinary terms.

use crate::context::Context;
use crate::dim::{Dim, Matrix, Vector};
use crate::state::{Evolved, Kind, Rates};

/// Geometry of one interacting pair, computed once and shared by all terms.
#[derive(Copy, Clone, Debug)]
pub struct PairGeom<D: Dim> {
    /// Index of the particle being updated.
    pub i: usize,
    /// Index of its neighbour.
    pub j: usize,
    /// r_ij = x_i − x_j (periodic image applied).
    pub r_ij: D::V,
    /// |r_ij|².
    pub r2: f64,
    /// |r_ij|.
    pub r: f64,
    /// W(|r_ij|, h).
    pub w: f64,
    /// ∇_i W_ij = W'(r) r_ij / r.
    pub grad_w: D::V,
}

impl<D: Dim> PairGeom<D> {
    /// |r_ij| as a denominator: floored at the smallest normal float, so that a
    /// pair term dividing by r takes its limit at coincident particles (r_ij = 0,
    /// reached by a pair collapsed in spray), where the numerator and ∇_iW_ij
    /// vanish, instead of 0/0. Equal to `r` for r > 0 in practice.
    #[inline(always)]
    pub fn r_nonzero(&self) -> f64 {
        self.r.max(f64::MIN_POSITIVE)
    }
    /// |r_ij|² as a denominator, floored like [`PairGeom::r_nonzero`].
    #[inline(always)]
    pub fn r2_nonzero(&self) -> f64 {
        self.r2.max(f64::MIN_POSITIVE)
    }
    /// The same pair seen from j: i and j exchanged, r_ji = −r_ij, ∇_jW_ji = −∇_iW_ij.
    #[inline(always)]
    pub fn swapped(&self) -> Self {
        PairGeom {
            i: self.j,
            j: self.i,
            r_ij: -self.r_ij,
            grad_w: -self.grad_w,
            ..*self
        }
    }
}

/// Per-particle fields produced by pre-passes. A vector is empty unless some
/// active term asked for it through [`Needs`].
#[derive(Clone, Debug, Default)]
pub struct Aux<D: Dim> {
    /// Renormalisation matrix L_i = [Σ_j (x_j − x_i) ⊗ ∇_iW_ij V_j]⁻¹ (Randles &
    /// Libersky 1996); filled only when a term asks for [`Needs::L_MATRIX`].
    pub l_matrix: Vec<D::M>,
    /// Smallest eigenvalue λ_i of L_i⁻¹ (≈ 1 in the bulk, small at a free surface).
    pub lambda: Vec<f64>,
    /// Renormalised density gradient ⟨∇ρ⟩ᴸ_i.
    pub grad_rho: Vec<D::V>,
    /// Renormalised pressure gradient ⟨∇p⟩ᴸ_i.
    pub grad_p: Vec<D::V>,
    /// Renormalised velocity gradient ⟨∇u⟩ᴸ_i (entry (r, c) = ∂u_r/∂x_c).
    pub grad_u: Vec<D::M>,
    /// Kernel-gradient sum n_i = −Σ_j ∇_iW_ij V_j, pointing out of the fluid near a free surface.
    pub normal: Vec<D::V>,
    /// Velocity divergence ⟨∇·u⟩_i = Σ_j (u_j − u_i)·∇_iW_ij V_j.
    pub div_u: Vec<f64>,
    /// Position correction velocity δu_i (shifting).
    pub delta_u: Vec<D::V>,
    /// Free-surface flag per particle.
    pub free_surface: Vec<bool>,
    /// Free-surface region flag per particle: a free-surface particle or one with
    /// a free-surface particle among its fluid neighbours; filled after the
    /// free-surface detection only when a term asks for [`Needs::SURFACE_REGION`].
    pub surface_region: Vec<bool>,
    /// Strain-rate norm ‖D_i‖ = √(2 D:D) of the renormalised velocity gradient
    /// (δ-LES coefficients), filled on [`Needs::STRAIN`] without storing ∇u.
    pub strain: Vec<f64>,
}

impl<D: Dim> Aux<D> {
    /// Keeps the entries of the particles whose `keep` entry is true (every
    /// field that is filled), in order.
    pub fn retain(&mut self, keep: &[bool]) {
        use crate::state::retain_mask;
        retain_mask(&mut self.l_matrix, keep);
        retain_mask(&mut self.lambda, keep);
        retain_mask(&mut self.grad_rho, keep);
        retain_mask(&mut self.grad_p, keep);
        retain_mask(&mut self.grad_u, keep);
        retain_mask(&mut self.normal, keep);
        retain_mask(&mut self.div_u, keep);
        retain_mask(&mut self.delta_u, keep);
        retain_mask(&mut self.free_surface, keep);
        retain_mask(&mut self.surface_region, keep);
        retain_mask(&mut self.strain, keep);
    }

    /// Reorders every filled field like the particles (see
    /// [`crate::permute_in_place`]; `done` is its scratch bit set).
    pub fn permute(&mut self, order: &[u32], done: &mut Vec<u64>) {
        use crate::state::permute_in_place as p;
        let Aux {
            l_matrix,
            lambda,
            grad_rho,
            grad_p,
            grad_u,
            normal,
            div_u,
            delta_u,
            free_surface,
            surface_region,
            strain,
        } = self;
        let n = order.len();
        let full = |len: usize| len == n;
        if full(l_matrix.len()) {
            p(l_matrix, order, done);
        }
        if full(grad_u.len()) {
            p(grad_u, order, done);
        }
        for v in [grad_rho, grad_p, normal, delta_u] {
            if full(v.len()) {
                p(v, order, done);
            }
        }
        for v in [lambda, div_u, strain] {
            if full(v.len()) {
                p(v, order, done);
            }
        }
        for v in [free_surface, surface_region] {
            if full(v.len()) {
                p(v, order, done);
            }
        }
    }
}

/// Per-particle quantities derived from the state once per evaluation, so that
/// the pair loop does no divisions for them.
#[derive(Clone, Debug, Default)]
pub struct Derived {
    /// V = m/ρ.
    pub vol: Vec<f64>,
    /// p/ρ².
    pub p_rho2: Vec<f64>,
    /// Sound speed c(ρ); empty when the equation of state gives one sound speed
    /// for every density ([`Derived::c_uniform`]).
    pub c: Vec<f64>,
    /// The sound speed of an equation of state whose sound speed does not depend
    /// on ρ.
    pub c_uniform: f64,
}

impl Derived {
    /// Recomputes every entry from the state (parallel, no allocation once sized).
    pub fn update<E: crate::EquationOfState>(
        &mut self,
        rho: &[f64],
        p: &[f64],
        m: &[f64],
        eos: &E,
    ) {
        use rayon::prelude::*;
        let n = rho.len();
        self.vol.resize(n, 0.0);
        self.p_rho2.resize(n, 0.0);
        self.vol
            .par_iter_mut()
            .zip(self.p_rho2.par_iter_mut())
            .enumerate()
            .with_min_len(4096)
            .for_each(|(i, (v, pr))| {
                *v = m[i] / rho[i];
                *pr = p[i] / (rho[i] * rho[i]);
            });
        match eos.uniform_sound_speed() {
            Some(c) => {
                self.c = Vec::new();
                self.c_uniform = c;
            }
            None => {
                self.c.resize(n, 0.0);
                self.c
                    .par_iter_mut()
                    .enumerate()
                    .with_min_len(4096)
                    .for_each(|(i, c)| *c = eos.sound_speed(rho[i]));
            }
        }
    }
}

/// Read-only view of everything a term may read during a pass.
#[derive(Copy, Clone)]
pub struct Fields<'a, D: Dim> {
    /// Positions.
    pub x: &'a [D::V],
    /// Velocities (prescribed velocity for wall particles).
    pub u: &'a [D::V],
    /// Velocity seen by viscous terms: u for fluid, the extrapolated ghost velocity for walls.
    pub u_visc: &'a [D::V],
    /// Densities.
    pub rho: &'a [f64],
    /// Pressures.
    pub p: &'a [f64],
    /// Masses.
    pub m: &'a [f64],
    /// Kinds.
    pub kind: &'a [Kind],
    /// Derived per-particle quantities (volume, p/ρ², sound speed).
    pub derived: &'a Derived,
    /// Pre-pass results.
    pub aux: &'a Aux<D>,
    /// Per particle: whether a fluid particle is in its neighbour list (empty:
    /// not known). Refreshed at each list build; while the list is valid no
    /// fluid particle outside it comes within the support.
    pub near_fluid: &'a [bool],
    /// Simulated time.
    pub t: f64,
    /// Size of the step being taken (terms whose coefficient depends on the CFL
    /// number read it; 0 before the first step).
    pub dt: f64,
    /// What every model shares (h, the kernel's support, c0, ρ0, the equation of
    /// state, Δx, gravity).
    pub ctx: Context,
}

impl<'a, D: Dim> Fields<'a, D> {
    /// Volume V_i = m_i / ρ_i.
    #[inline(always)]
    pub fn vol(&self, i: usize) -> f64 {
        self.derived.vol[i]
    }
    /// p_i / ρ_i².
    #[inline(always)]
    pub fn p_rho2(&self, i: usize) -> f64 {
        self.derived.p_rho2[i]
    }
    /// Sound speed c_i from the equation of state.
    #[inline(always)]
    pub fn c(&self, i: usize) -> f64 {
        match self.derived.c.get(i) {
            Some(c) => *c,
            None => self.derived.c_uniform,
        }
    }
    /// True for fluid particles.
    #[inline(always)]
    pub fn is_fluid(&self, i: usize) -> bool {
        self.kind[i] == Kind::Fluid
    }
}

/// Pre-pass results a term needs (a small bit set).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct Needs(pub u32);

impl Needs {
    /// Nothing.
    pub const NONE: Needs = Needs(0);
    /// The renormalisation pre-pass and λ (the matrix is kept only with
    /// [`Needs::L_MATRIX`]).
    pub const RENORMALISATION: Needs = Needs(1);
    /// Renormalised density gradient (implies the matrix).
    pub const GRAD_RHO: Needs = Needs(2 | 1);
    /// Renormalised pressure gradient (implies the matrix).
    pub const GRAD_P: Needs = Needs(4 | 1);
    /// Renormalised velocity gradient (implies the matrix) and divergence.
    pub const GRAD_U: Needs = Needs(8 | 1 | 64);
    /// Kernel-gradient-sum normals and free-surface flags (implies the matrix).
    pub const FREE_SURFACE: Needs = Needs(16 | 1);
    /// A position-correction velocity δu.
    pub const DELTA_U: Needs = Needs(32);
    /// Velocity divergence.
    pub const DIV_U: Needs = Needs(64);
    /// The renormalisation matrix L_i itself, kept per particle in
    /// [`Aux::l_matrix`] (implies the pre-pass). No built-in term reads it: the
    /// pre-pass uses L_i for the gradients and λ_i without storing it unless a
    /// term asks.
    pub const L_MATRIX: Needs = Needs(128 | 1);
    /// The free-surface region flags [`Aux::surface_region`] (implies the
    /// free-surface detection).
    pub const SURFACE_REGION: Needs = Needs(256 | 16 | 1);
    /// The strain-rate norm ‖D_i‖ per particle, [`Aux::strain`] (implies the
    /// pre-pass; the velocity gradient it comes from is kept only with
    /// [`Needs::GRAD_U`]).
    pub const STRAIN: Needs = Needs(512 | 1);
    /// Union.
    pub const fn union(self, o: Needs) -> Needs {
        Needs(self.0 | o.0)
    }
    /// True when every bit of `o` is set.
    pub const fn contains(self, o: Needs) -> bool {
        self.0 & o.0 == o.0
    }
    /// True when any bit of `o` is set.
    pub const fn any(self, o: Needs) -> bool {
        self.0 & o.0 != 0
    }
}

/// Whether a term belongs to the standard SPH part Q or the numerical diffusion D
/// of the seed's split dw/dt = Q + D.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum TermClass {
    /// Q: evaluated at every stage.
    Standard,
    /// D: frozen through the stages of RK4 with frozen diffusion.
    Diffusive,
}

/// What one evaluation computes and where it puts it.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum EvalMode {
    /// Q + D together, into the first accumulator.
    Combined,
    /// Q into the first accumulator, D into the second.
    Split,
    /// Q only; diffusive terms are skipped.
    StandardOnly,
}

/// A parameter of a term, for the resolved scheme description.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum Param {
    /// A number.
    Num(f64),
    /// A word.
    Text(String),
    /// A vector.
    Vec(Vec<f64>),
}

/// Name and parameters of an active term, as written to `summary.json`
/// (serialised as a map: `{"name": ..., "<param>": ...}`).
#[derive(Clone, Debug, PartialEq)]
pub struct TermInfo {
    /// Kebab-case model name.
    pub name: String,
    /// Parameters, by name.
    pub params: Vec<(String, Param)>,
}

impl serde::Serialize for TermInfo {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.params.len() + 1))?;
        m.serialize_entry("name", &self.name)?;
        for (k, v) in &self.params {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl TermInfo {
    /// A term with no parameters.
    pub fn new(name: &str) -> Self {
        TermInfo {
            name: name.to_string(),
            params: Vec::new(),
        }
    }
    /// Adds a numeric parameter.
    pub fn num(mut self, key: &str, v: f64) -> Self {
        self.params.push((key.to_string(), Param::Num(v)));
        self
    }
    /// Adds a text parameter.
    pub fn text(mut self, key: &str, v: &str) -> Self {
        self.params
            .push((key.to_string(), Param::Text(v.to_string())));
        self
    }
    /// Adds a vector parameter.
    pub fn vec(mut self, key: &str, v: Vec<f64>) -> Self {
        self.params.push((key.to_string(), Param::Vec(v)));
        self
    }
}

/// A term of the right-hand side. Implementors override `pair` (the pairwise part),
/// `particle` (a per-particle part) or both.
pub trait Term<D: Dim>: Send + Sync {
    /// Q or D.
    fn class(&self) -> TermClass {
        TermClass::Standard
    }
    /// Pre-pass results the term reads.
    fn needs(&self) -> Needs {
        Needs::NONE
    }
    /// Pre-pass results needed by the parts evaluated in every stage (class
    /// `Standard`): in the stages of RK4 where the frozen D is not evaluated, the
    /// pre-passes only diffusive terms need are skipped.
    fn needs_standard(&self) -> Needs {
        match self.class() {
            TermClass::Standard => self.needs(),
            TermClass::Diffusive => Needs::NONE,
        }
    }
    /// Fields this term makes evolve (continuity: ρ; EDAC: p).
    fn evolves(&self) -> Evolved {
        Evolved::default()
    }
    /// Contribution of neighbour j to the rates of particle i (a fluid particle;
    /// j may be fluid or wall).
    /// Contribution of neighbour j to the rates of particle i.
    #[inline(always)]
    fn pair(&self, _f: &Fields<'_, D>, _g: &PairGeom<D>, _acc: &mut Rates<D>) {}
    /// Contributions of one pair to both of its particles, for the pass that
    /// visits each pair once (Newton's third law): `acc_i` receives what
    /// [`Term::pair`] gives for `g`, `acc_j` what it gives for `gs`, the pair seen
    /// from j ([`PairGeom::swapped`]). The default calls [`Term::pair`] twice; a
    /// term overrides it to share the work of the two sides. Both particles are
    /// fluid.
    #[inline(always)]
    fn pair_both(
        &self,
        f: &Fields<'_, D>,
        g: &PairGeom<D>,
        gs: &PairGeom<D>,
        acc_i: &mut Rates<D>,
        acc_j: &mut Rates<D>,
    ) {
        self.pair(f, g, acc_i);
        self.pair(f, gs, acc_j);
    }
    /// Per-particle part, after all pairs of particle i.
    #[inline(always)]
    fn particle(&self, _f: &Fields<'_, D>, _i: usize, _acc: &mut Rates<D>) {}
    /// Upper bound on the time step this term imposes, if any, from its own
    /// parameters and the shared ones of `ctx`.
    fn dt_bound(&self, _ctx: &Context) -> Option<f64> {
        None
    }
    /// Whether the term has a time-step bound that follows the fields (a
    /// coefficient that changes with the flow, as in δ-LES); only then does the
    /// solver sweep the pairs for [`Term::flow_dt_rate`] each step.
    fn has_flow_bound(&self) -> bool {
        false
    }
    /// The bound of such a coefficient for one pair, as a rate: the pair allows
    /// Δt ≤ 1/rate (0: no bound). The step takes the largest rate over all
    /// pairs within the support, so a bound written on the pair coefficient the
    /// term actually applies is not set by a particle value that no pair uses.
    #[inline(always)]
    fn flow_dt_rate(&self, _f: &Fields<'_, D>, _g: &PairGeom<D>) -> f64 {
        0.0
    }
    /// Describes the active parts (empty when switched off).
    fn info(&self, ctx: &Context) -> Vec<TermInfo>;

    /// Routes the pairwise part to the accumulator `mode` assigns to this term's class.
    #[inline(always)]
    fn pair_mode(
        &self,
        mode: EvalMode,
        f: &Fields<'_, D>,
        g: &PairGeom<D>,
        q: &mut Rates<D>,
        d: &mut Rates<D>,
    ) {
        match (mode, self.class()) {
            (EvalMode::Combined, _) | (_, TermClass::Standard) => self.pair(f, g, q),
            (EvalMode::Split, TermClass::Diffusive) => self.pair(f, g, d),
            (EvalMode::StandardOnly, TermClass::Diffusive) => {}
        }
    }

    /// Routes [`Term::pair_both`] like [`Term::pair_mode`]: `(qi, di)` are
    /// particle i's accumulators, `(qj, dj)` particle j's. A term set that
    /// overrides `pair_mode` (tuples, options, enums of terms) overrides this
    /// too, delegating to its members.
    #[allow(clippy::too_many_arguments)]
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
        match (mode, self.class()) {
            (EvalMode::Combined, _) | (_, TermClass::Standard) => self.pair_both(f, g, gs, qi, qj),
            (EvalMode::Split, TermClass::Diffusive) => self.pair_both(f, g, gs, di, dj),
            (EvalMode::StandardOnly, TermClass::Diffusive) => {}
        }
    }

    /// Routes the per-particle part like [`Term::pair_mode`].
    #[inline(always)]
    fn particle_mode(
        &self,
        mode: EvalMode,
        f: &Fields<'_, D>,
        i: usize,
        q: &mut Rates<D>,
        d: &mut Rates<D>,
    ) {
        match (mode, self.class()) {
            (EvalMode::Combined, _) | (_, TermClass::Standard) => self.particle(f, i, q),
            (EvalMode::Split, TermClass::Diffusive) => self.particle(f, i, d),
            (EvalMode::StandardOnly, TermClass::Diffusive) => {}
        }
    }
}

/// Receives a term set as the concrete type of its active terms (see [`Shaped`]).
pub trait ShapeVisitor<D: Dim> {
    /// Result.
    type Out;
    /// Called once with the active terms.
    fn visit<T: Term<D>>(self, terms: &T) -> Self::Out;
    /// Whether the visitor evaluates in [`EvalMode::Combined`] only (a
    /// one-evaluation integrator's fused pass), so that a set may hand it a
    /// shape compiled for that mode alone through [`ShapeVisitor::visit_combined`].
    fn is_combined(&self) -> bool {
        false
    }
    /// [`ShapeVisitor::visit`] for a visitor that [`ShapeVisitor::is_combined`]:
    /// a visitor that overrides it compiles `terms` for the combined mode alone.
    fn visit_combined<T: Term<D>>(self, terms: &T) -> Self::Out
    where
        Self: Sized,
    {
        self.visit(terms)
    }
}

/// A term set that can present its active terms as a concrete type, so that the
/// fused pair loop is compiled for exactly the terms that are on: a switched-off
/// slot is absent from the loop, not tested in it. Tuples present themselves as
/// they are (the default); run-time preset sets override this to drop their `None`
/// slots.
pub trait Shaped<D: Dim>: Term<D> {
    /// Calls `v` with the active terms.
    fn with_shape<V: ShapeVisitor<D>>(&self, v: V) -> V::Out
    where
        Self: Sized,
    {
        v.visit(self)
    }
}

/// A generic pair pass: the unit the solver's single neighbour loop executes.
/// Pre-passes (wall extrapolation, renormalised gradients, shifting, density
/// re-initialisation, probes) and the fused right-hand side are all `PairPass`es.
pub trait PairPass<D: Dim>: Sync {
    /// Per-particle accumulator.
    type Acc: Copy + Send;
    /// Per-particle result.
    type Out: Send;
    /// Whether particle i is computed (others keep their output untouched).
    fn active(&self, f: &Fields<'_, D>, i: usize) -> bool;
    /// Whether neighbour j contributes (default: every neighbour).
    #[inline(always)]
    fn accepts(&self, _f: &Fields<'_, D>, _j: usize) -> bool {
        true
    }
    /// Fresh accumulator for particle i.
    fn init(&self, f: &Fields<'_, D>, i: usize) -> Self::Acc;
    /// Contribution of neighbour j (j ≠ i).
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut Self::Acc);
    /// Whether particle i's neighbours are swept (default: always). A pass answers
    /// no where none of the neighbours it accepts can lie within the support; its
    /// `finish` then receives the fresh accumulator (with the self term).
    #[inline(always)]
    fn sweep(&self, _f: &Fields<'_, D>, _i: usize) -> bool {
        true
    }
    /// Self-contribution W(0) of particle i, for passes that need it (default: none).
    #[inline(always)]
    fn self_term(&self, _f: &Fields<'_, D>, _i: usize, _w0: f64, _acc: &mut Self::Acc) {}
    /// Turns the accumulator into the output.
    fn finish(&self, f: &Fields<'_, D>, i: usize, acc: Self::Acc, out: &mut Self::Out);
}

/// Helper for terms: the regularisation η² = 0.01 h² (η = 0.1 h) of |r|², as in Monaghan 1992 and Morris et al. 1997.
#[inline(always)]
pub fn eta2(h: f64) -> f64 {
    0.01 * h * h
}

/// Identity-sized zero matrix of a dimension (convenience for passes).
#[inline(always)]
pub fn zero_matrix<D: Dim>() -> D::M {
    <D::M as Matrix>::ZERO
}

/// Zero vector of a dimension (convenience for passes).
#[inline(always)]
pub fn zero_vector<D: Dim>() -> D::V {
    <D::V as Vector>::ZERO
}
