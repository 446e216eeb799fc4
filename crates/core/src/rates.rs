//! Per-particle storage of the rates of an evaluation.
//!
//! The pair pass accumulates a full [`Rates`] per particle (dx, du, dρ, dp, dm),
//! but only EDAC-type schemes evolve p and only mass-exchanging ALE schemes evolve
//! m. [`RateArray`] therefore stores dx, du and dρ for every particle and dp, dm
//! only when the scheme evolves them (16 B per particle and array saved in 2D
//! otherwise, a third of a 2D rates array). What is not stored reads as zero.

use crate::dim::{Dim, Vector};
use crate::state::{permute_in_place, retain_mask, Evolved, Rates};
use rayon::prelude::*;

/// Particles per chunk of [`RateArray::par_chunks_mut`].
pub const RATE_CHUNK: usize = 128;

/// The rates every scheme stores.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
struct Core<D: Dim> {
    dx: D::V,
    du: D::V,
    drho: f64,
}

impl<D: Dim> Core<D> {
    const ZERO: Self = Core {
        dx: D::V::ZERO,
        du: D::V::ZERO,
        drho: 0.0,
    };
}

/// Rates per particle: dx, du, dρ always, dp and dm when [`RateArray::stored`]
/// says so (a field that is not stored reads as zero and is dropped on write).
///
/// A field that is not stored keeps one placeholder per chunk of
/// [`RATE_CHUNK`] particles, so that the parallel chunk iterator has one type
/// whatever is stored (an `Either` of iterators would compile the pair pass
/// once per combination).
#[derive(Clone, Debug, Default)]
pub struct RateArray<D: Dim> {
    core: Vec<Core<D>>,
    dp: Vec<f64>,
    dm: Vec<f64>,
    stored: Evolved,
}

/// A per-chunk function of [`RateArray::max_over_chunks`]: chunk index, the
/// chunk of q, the same chunk of d where there is one.
pub type ChunkMax<'f, D> =
    dyn Fn(usize, &mut RateChunk<'_, D>, Option<&mut RateChunk<'_, D>>) -> f64 + Sync + 'f;

/// Mutable view of consecutive particles of a [`RateArray`] (see
/// [`RateArray::par_chunks_mut`]).
pub struct RateChunk<'a, D: Dim> {
    core: &'a mut [Core<D>],
    dp: &'a mut [f64],
    dm: &'a mut [f64],
    stored: Evolved,
}

impl<D: Dim> RateChunk<'_, D> {
    /// Stores the rates of the chunk's particle `k`.
    #[inline(always)]
    pub fn set(&mut self, k: usize, r: Rates<D>) {
        put(self.core, self.dp, self.dm, self.stored, k, r);
    }

    /// The rates of the chunk's particle `k` (zero in the fields that are not stored).
    #[inline(always)]
    pub fn get(&self, k: usize) -> Rates<D> {
        fetch(self.core, self.dp, self.dm, self.stored, k)
    }

    /// Number of particles in the chunk.
    pub fn len(&self) -> usize {
        self.core.len()
    }

    /// True for an empty chunk.
    pub fn is_empty(&self) -> bool {
        self.core.is_empty()
    }
}

/// Writes `r` into entry `k` of the arrays (dp, dm only where stored).
#[inline(always)]
fn put<D: Dim>(
    core: &mut [Core<D>],
    dp: &mut [f64],
    dm: &mut [f64],
    stored: Evolved,
    k: usize,
    r: Rates<D>,
) {
    core[k] = Core {
        dx: r.dx,
        du: r.du,
        drho: r.drho,
    };
    if stored.p {
        dp[k] = r.dp;
    }
    if stored.m {
        dm[k] = r.dm;
    }
}

/// Reads entry `k` of the arrays (zero in dp, dm where not stored).
#[inline(always)]
fn fetch<D: Dim>(core: &[Core<D>], dp: &[f64], dm: &[f64], stored: Evolved, k: usize) -> Rates<D> {
    let c = core[k];
    Rates {
        dx: c.dx,
        du: c.du,
        drho: c.drho,
        dp: if stored.p { dp[k] } else { 0.0 },
        dm: if stored.m { dm[k] } else { 0.0 },
    }
}

/// Entries of a scalar field for `n` particles: `n` when stored, one
/// placeholder per chunk otherwise.
fn scalar_len(n: usize, stored: bool) -> usize {
    if stored {
        n
    } else {
        n.div_ceil(RATE_CHUNK)
    }
}

impl<D: Dim> RateArray<D> {
    /// An empty array that stores dp when `stored.p` and dm when `stored.m`
    /// (`stored.rho` is ignored: dρ is always stored).
    pub fn new(stored: Evolved) -> Self {
        RateArray {
            stored,
            ..Default::default()
        }
    }

    /// Which of dp, dm are stored.
    pub fn stored(&self) -> Evolved {
        self.stored
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.core.len()
    }

    /// True when it holds no particle.
    pub fn is_empty(&self) -> bool {
        self.core.is_empty()
    }

    /// Resizes to `n` particles; new entries are zero. Allocates only when it grows.
    pub fn resize(&mut self, n: usize) {
        self.core.resize(n, Core::ZERO);
        self.dp.resize(scalar_len(n, self.stored.p), 0.0);
        self.dm.resize(scalar_len(n, self.stored.m), 0.0);
    }

    /// The rates of particle `i` (zero in the fields that are not stored).
    #[inline(always)]
    pub fn get(&self, i: usize) -> Rates<D> {
        fetch(&self.core, &self.dp, &self.dm, self.stored, i)
    }

    /// Stores the rates of particle `i` (the fields that are not stored are dropped).
    pub fn set(&mut self, i: usize, r: Rates<D>) {
        put(
            &mut self.core,
            &mut self.dp,
            &mut self.dm,
            self.stored,
            i,
            r,
        );
    }

    /// Makes `self` a copy of `o` (its length and stored fields); allocates only
    /// when it grows.
    pub fn copy_from(&mut self, o: &RateArray<D>) {
        self.stored = o.stored;
        self.core.clear();
        self.core.extend_from_slice(&o.core);
        self.dp.clear();
        self.dp.extend_from_slice(&o.dp);
        self.dm.clear();
        self.dm.extend_from_slice(&o.dm);
    }

    /// Parallel iterator over consecutive chunks of [`RATE_CHUNK`] particles (the
    /// last one shorter); chunk c holds particles `c * RATE_CHUNK ..`.
    pub fn par_chunks_mut(&mut self) -> impl IndexedParallelIterator<Item = RateChunk<'_, D>> {
        let stored = self.stored;
        let size = |on: bool| if on { RATE_CHUNK } else { 1 };
        self.core
            .par_chunks_mut(RATE_CHUNK)
            .zip(self.dp.par_chunks_mut(size(stored.p)))
            .zip(self.dm.par_chunks_mut(size(stored.m)))
            .map(move |((core, dp), dm)| RateChunk {
                core,
                dp,
                dm,
                stored,
            })
    }

    /// The largest of `one(c, q chunk c, d chunk c)` over the chunks of this
    /// array and, where given, the same chunks of `d` (0 for an empty array),
    /// in parallel. `one` is called through a pointer, once per chunk of
    /// [`RATE_CHUNK`] particles, so that the pool's machinery is compiled once
    /// per dimension rather than once per caller (a caller per term set).
    pub fn max_over_chunks(&mut self, d: Option<&mut RateArray<D>>, one: &ChunkMax<'_, D>) -> f64 {
        match d {
            Some(d) => self
                .par_chunks_mut()
                .zip(d.par_chunks_mut())
                .enumerate()
                .map(|(c, (mut qc, mut dc))| one(c, &mut qc, Some(&mut dc)))
                .reduce(|| 0.0, f64::max),
            None => self
                .par_chunks_mut()
                .enumerate()
                .map(|(c, mut qc)| one(c, &mut qc, None))
                .reduce(|| 0.0, f64::max),
        }
    }

    /// Applies the permutation `order` in place (see [`permute_in_place`]); an
    /// empty array (a frozen D not yet allocated) stays empty.
    pub fn permute(&mut self, order: &[u32], done: &mut Vec<u64>) {
        if self.core.is_empty() {
            return;
        }
        permute_in_place(&mut self.core, order, done);
        if self.stored.p {
            permute_in_place(&mut self.dp, order, done);
        }
        if self.stored.m {
            permute_in_place(&mut self.dm, order, done);
        }
    }

    /// Keeps the particles whose `keep` entry is true, in order.
    pub fn retain(&mut self, keep: &[bool]) {
        retain_mask(&mut self.core, keep);
        let n = self.core.len();
        for (v, on) in [(&mut self.dp, self.stored.p), (&mut self.dm, self.stored.m)] {
            if on {
                retain_mask(v, keep);
            } else {
                v.truncate(scalar_len(n, false));
            }
        }
    }
}

/// Shared, unsynchronised write access to a [`RateArray`], for the pair pass that
/// visits each pair once and adds to both of its particles
/// ([`RateArray::shared`]). The pass partitions the particles so that no two
/// threads touch one entry at the same time; that partition is the caller's
/// obligation, hence `unsafe` adds.
pub struct SharedRates<'a, D: Dim> {
    core: *mut Core<D>,
    dp: *mut f64,
    dm: *mut f64,
    len: usize,
    stored: Evolved,
    _borrow: std::marker::PhantomData<&'a mut RateArray<D>>,
}

// SAFETY: the pointers come from a `&mut RateArray` held for 'a; concurrent
// access is governed by the contract of `SharedRates::add`.
unsafe impl<D: Dim> Send for SharedRates<'_, D> {}
unsafe impl<D: Dim> Sync for SharedRates<'_, D> {}

impl<D: Dim> SharedRates<'_, D> {
    /// Adds `r` to the rates of particle `i` (the fields that are not stored are
    /// dropped).
    ///
    /// # Safety
    /// No other thread may read or write entry `i` during the call.
    #[inline(always)]
    pub unsafe fn add(&self, i: usize, r: &Rates<D>) {
        assert!(i < self.len, "rates index {i} out of range {}", self.len);
        // SAFETY: in range (checked above); exclusive by the caller's contract.
        unsafe {
            let c = &mut *self.core.add(i);
            c.dx += r.dx;
            c.du += r.du;
            c.drho += r.drho;
            if self.stored.p {
                *self.dp.add(i) += r.dp;
            }
            if self.stored.m {
                *self.dm.add(i) += r.dm;
            }
        }
    }
}

impl<D: Dim> RateArray<D> {
    /// Sets every entry to zero.
    pub fn zero(&mut self) {
        self.par_chunks_mut().for_each(|ch| {
            ch.core.fill(Core::ZERO);
            ch.dp.fill(0.0);
            ch.dm.fill(0.0);
        });
    }

    /// Shared write access for a pass that adds to arbitrary particles (see
    /// [`SharedRates`]).
    pub fn shared(&mut self) -> SharedRates<'_, D> {
        SharedRates {
            core: self.core.as_mut_ptr(),
            dp: self.dp.as_mut_ptr(),
            dm: self.dm.as_mut_ptr(),
            len: self.core.len(),
            stored: self.stored,
            _borrow: std::marker::PhantomData,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dim::D2;
    use glam::DVec2;

    fn rate(i: usize) -> Rates<D2> {
        let f = i as f64;
        Rates {
            dx: DVec2::new(f, -f),
            du: DVec2::new(2.0 * f, 1.0),
            drho: 3.0 * f,
            dp: 4.0 * f + 1.0,
            dm: 5.0 * f + 2.0,
        }
    }

    fn key(r: Rates<D2>) -> (DVec2, DVec2, f64, f64, f64) {
        (r.dx, r.du, r.drho, r.dp, r.dm)
    }

    #[test]
    fn stored_fields_round_trip_and_the_others_read_zero() {
        for (p, m) in [(false, false), (true, false), (false, true), (true, true)] {
            let ev = Evolved { rho: true, p, m };
            let mut a = RateArray::<D2>::new(ev);
            a.resize(1000);
            a.par_chunks_mut().enumerate().for_each(|(c, mut ch)| {
                for k in 0..ch.len() {
                    ch.set(k, rate(c * RATE_CHUNK + k));
                }
            });
            for i in [0, 127, 128, 999] {
                let (r, w) = (a.get(i), rate(i));
                assert_eq!((r.dx, r.du, r.drho), (w.dx, w.du, w.drho));
                assert_eq!(r.dp, if p { w.dp } else { 0.0 });
                assert_eq!(r.dm, if m { w.dm } else { 0.0 });
            }
            let order: Vec<u32> = (0..1000u32).rev().collect();
            let mut b = RateArray::new(Evolved::default());
            b.copy_from(&a);
            b.permute(&order, &mut Vec::new());
            assert_eq!(key(b.get(0)), key(a.get(999)));
            let keep: Vec<bool> = (0..1000).map(|i| i % 3 == 0).collect();
            b.retain(&keep);
            assert_eq!((b.len(), key(b.get(1))), (334, key(a.get(996))));
            let mut empty = RateArray::<D2>::new(ev);
            empty.permute(&order, &mut Vec::new());
            assert!(empty.is_empty());
        }
    }
}
