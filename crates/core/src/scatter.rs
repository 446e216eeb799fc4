//! The fused right-hand side with Newton's third law: each pair (i, j), i < j,
//! is visited once and adds to both particles.
//!
//! The gather pass ([`crate::RhsPass`]) visits every pair twice, once from each
//! side, and computes the geometry (distance, kernel and its gradient) and every
//! term both times. The scatter pass computes the geometry once and lets each
//! term give both contributions ([`Term::pair_both`]); the contributions to j
//! are added to j's rates directly, so the pass that drives it
//! (`CellList::run_pair_scatter`) partitions the particles so that no two
//! threads add to one particle at the same time.

use crate::dim::{Dim, Vector};
use crate::rates::{RateArray, SharedRates};
use crate::rhs::{finish_particle, RatePair};
use crate::state::Kind;
use crate::term::{EvalMode, Fields, PairGeom, Term};

/// The pairs the fused pass ([`RhsScatter`]) visits from fluid particle i: the
/// fluid j > i and every wall j (walls are never swept, so each pair is visited
/// once). A half neighbour list built with it (`CellList::build_half_list`)
/// stores these pairs alone.
#[inline(always)]
pub fn fused_visits(kind: &[Kind], i: usize, j: usize) -> bool {
    (j > i) | (kind[j] != Kind::Fluid)
}

/// A pair pass that visits each pair once, i < j, and adds to both particles.
pub trait PairScatter<D: Dim>: Sync {
    /// Per-particle accumulator.
    type Acc: Copy + Send + Default;
    /// Whether the neighbours of particle i are swept.
    fn sweeps(&self, f: &Fields<'_, D>, i: usize) -> bool;
    /// Whether the pair (i, j) is visited from i (default: j > i, so that each
    /// pair is visited once). A pass may visit a pair with j < i from i where
    /// j is never swept, provided [`PairScatter::flush`] does not write to j;
    /// it never visits a pair (i, j < i) where it sweeps j (that pair is
    /// visited from j), and the pair loop skips such entries where they lead
    /// i's list (`CellList::run_pair_scatter`).
    #[inline(always)]
    fn visits(&self, _f: &Fields<'_, D>, i: usize, j: usize) -> bool {
        j > i
    }
    /// The pair (i, j): `g` seen from i, `gs` from j; contributions to i go into
    /// `acc_i`, to j into `acc_j`.
    fn pair(
        &self,
        f: &Fields<'_, D>,
        g: &PairGeom<D>,
        gs: &PairGeom<D>,
        acc_i: &mut Self::Acc,
        acc_j: &mut Self::Acc,
    );
    /// Adds an accumulator to the output of particle i.
    ///
    /// # Safety
    /// No other thread may access particle i's output during the call.
    unsafe fn flush(&self, f: &Fields<'_, D>, i: usize, acc: &Self::Acc);
}

/// The fused right-hand side of a term set as a [`PairScatter`] (the mode is a
/// const parameter as in [`crate::RhsPass`]: 0 combined, 1 split, 2 standard
/// only). Only fluid particles are swept: fluid–fluid pairs from the lower index
/// through [`Term::pair_mode_both`], every fluid–wall pair from its fluid
/// particle through [`Term::pair_mode`] (walls receive no rates).
pub struct RhsScatter<'a, D: Dim, T: Term<D>, const MODE: u8> {
    terms: &'a T,
    q: SharedRates<'a, D>,
    d: Option<SharedRates<'a, D>>,
}

impl<'a, D: Dim, T: Term<D>, const MODE: u8> RhsScatter<'a, D, T, MODE> {
    /// The mode of this instantiation.
    pub const MODE_VALUE: EvalMode = match MODE {
        0 => EvalMode::Combined,
        1 => EvalMode::Split,
        _ => EvalMode::StandardOnly,
    };

    /// The pass for `terms`, adding Q (or Q + D) into `q` and, in the split
    /// mode, D into `d`. Zeroes every entry first: the walls' entries read zero
    /// whatever the arrays held (a system may hand its evaluation a buffer of
    /// an earlier step, see [`crate::System::take_rates`]).
    pub fn new(terms: &'a T, q: &'a mut RateArray<D>, d: Option<&'a mut RateArray<D>>) -> Self {
        assert_eq!(
            d.is_some(),
            MODE == 1,
            "a D array exactly in the split mode"
        );
        q.zero();
        let d = d.map(|d| {
            d.zero();
            d.shared()
        });
        RhsScatter {
            terms,
            q: q.shared(),
            d,
        }
    }
}

impl<D: Dim, T: Term<D>, const MODE: u8> PairScatter<D> for RhsScatter<'_, D, T, MODE> {
    type Acc = RatePair<D>;
    #[inline(always)]
    fn sweeps(&self, f: &Fields<'_, D>, i: usize) -> bool {
        f.is_fluid(i)
    }
    #[inline(always)]
    fn visits(&self, f: &Fields<'_, D>, i: usize, j: usize) -> bool {
        fused_visits(f.kind, i, j)
    }
    #[inline(always)]
    fn pair(
        &self,
        f: &Fields<'_, D>,
        g: &PairGeom<D>,
        gs: &PairGeom<D>,
        ai: &mut RatePair<D>,
        aj: &mut RatePair<D>,
    ) {
        // i is fluid (only fluid particles are swept).
        let m = Self::MODE_VALUE;
        if f.is_fluid(g.j) {
            self.terms
                .pair_mode_both(m, f, g, gs, &mut ai.q, &mut ai.d, &mut aj.q, &mut aj.d)
        } else {
            self.terms.pair_mode(m, f, g, &mut ai.q, &mut ai.d)
        }
    }
    #[inline(always)]
    unsafe fn flush(&self, f: &Fields<'_, D>, i: usize, acc: &RatePair<D>) {
        if f.is_fluid(i) {
            // SAFETY: exclusive access to entry i is the caller's obligation.
            unsafe {
                self.q.add(i, &acc.q);
                if let Some(d) = &self.d {
                    d.add(i, &acc.d);
                }
            }
        }
    }
}

/// After a scatter pass: the per-particle parts and the advection velocity of
/// every fluid particle ([`finish_particle`]), in parallel. Returns the largest
/// |du/dt|² over the fluid particles of what it wrote (q, plus d in the split
/// mode): the time step's acceleration bound, taken in the same sweep.
pub fn finish_scatter<D: Dim, T: Term<D>>(
    terms: &T,
    mode: EvalMode,
    f: &Fields<'_, D>,
    q: &mut RateArray<D>,
    d: Option<&mut RateArray<D>>,
) -> f64 {
    use crate::rates::RATE_CHUNK;
    let one = |c: usize,
               qc: &mut crate::RateChunk<'_, D>,
               mut dc: Option<&mut crate::RateChunk<'_, D>>| {
        let mut a2 = 0.0f64;
        for k in 0..qc.len() {
            let i = c * RATE_CHUNK + k;
            if !f.is_fluid(i) {
                continue;
            }
            let mut acc = RatePair {
                q: qc.get(k),
                d: dc.as_ref().map_or(Default::default(), |d| d.get(k)),
            };
            finish_particle(terms, mode, f, i, &mut acc);
            qc.set(k, acc.q);
            let du = match dc.as_mut() {
                Some(d) => {
                    d.set(k, acc.d);
                    acc.q.du + acc.d.du
                }
                None => acc.q.du,
            };
            a2 = a2.max(du.norm2());
        }
        a2
    };
    q.max_over_chunks(d, &one)
}
