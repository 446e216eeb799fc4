//! The Verlet list: every particle's neighbours within support + skin, built from
//! the cells and reused until some particle has moved half the skin.
//!
//! Particles are sorted by cell, so a neighbour's index is close to its
//! particle's: when every |j − i| fits in 16 bits, entries are stored as offsets
//! j − i (2 bytes instead of 4 per entry: half the list's memory and the memory
//! traffic of every pass); otherwise (large sets, periodic wrap-around) as
//! absolute indices.

use crate::CellList;
use sph_core::{Dim, Vector};
use std::mem::MaybeUninit;

/// One stored neighbour of particle i.
pub(crate) trait Entry: Copy + Send + Sync + Default {
    fn encode(i: usize, j: usize) -> Self;
    fn decode(self, i: usize) -> usize;
}

impl Entry for u32 {
    #[inline(always)]
    fn encode(_i: usize, j: usize) -> Self {
        j as u32
    }
    #[inline(always)]
    fn decode(self, _i: usize) -> usize {
        self as usize
    }
}

impl Entry for i16 {
    #[inline(always)]
    fn encode(i: usize, j: usize) -> Self {
        (j as isize - i as isize) as i16
    }
    #[inline(always)]
    fn decode(self, i: usize) -> usize {
        (i as isize + self as isize) as usize
    }
}

/// Entries per block of a list sweep (see `CellList::list_sweep`).
const SWEEP_BLOCK: usize = 64;

impl<D: Dim> CellList<D> {
    /// Calls `f(j, r_ij, |r_ij|²)` for every neighbour j ≠ i of particle i.
    /// Uses the Verlet list when it is current and holds all of i's neighbours,
    /// the cells otherwise (a swept particle of a half list,
    /// [`CellList::build_half_list`]).
    #[inline(always)]
    pub fn for_each_neighbour<F: FnMut(usize, D::V, f64)>(&self, x: &[D::V], i: usize, f: F) {
        if self.verlet.valid && !self.partial(i) {
            self.list_neighbours(x, i, |_| true, f);
        } else {
            let c = self.cell_coords(i);
            let mut f = f;
            let other = |j| j != i;
            self.visit(x, x[i], c, self.radius, other, |j, r, r2, _| f(j, r, r2));
        }
    }

    /// The Verlet-list neighbours j of particle i within the support for which
    /// `keep(j)` holds (every entry's position is read; `keep` should be cheap and
    /// free of branches). The list must be current.
    #[inline(always)]
    pub(crate) fn list_neighbours<K: Fn(usize) -> bool, F: FnMut(usize, D::V, f64)>(
        &self,
        x: &[D::V],
        i: usize,
        keep: K,
        f: F,
    ) {
        let (lo, hi) = (
            self.verlet.start[i] as usize,
            self.verlet.start[i + 1] as usize,
        );
        if self.verlet.compact {
            self.list_sweep(x, i, &self.verlet.list16[lo..hi], lo, keep, f);
        } else {
            self.list_sweep(x, i, &self.verlet.list[lo..hi], lo, keep, f);
        }
    }

    /// The list entries `entries` (starting at list position `lo`) of particle i.
    ///
    /// Entries are taken in blocks of [`SWEEP_BLOCK`]: a first loop computes every
    /// entry's separation and appends it to a small buffer, advancing the buffer's
    /// end only where the entry is kept and within the support (no branch: about
    /// 40 % of a Verlet list lies in the skin, a test the branch predictor cannot
    /// learn); a second loop calls `f` on the kept entries, in list order.
    #[inline(always)]
    fn list_sweep<E: Entry, K: Fn(usize) -> bool, F: FnMut(usize, D::V, f64)>(
        &self,
        x: &[D::V],
        i: usize,
        entries: &[E],
        lo: usize,
        keep: K,
        mut f: F,
    ) {
        let r2max = self.radius * self.radius;
        let xi = x[i];
        // Left uninitialised: zeroing the 2 KB of buffers for every particle's
        // sweep cost 6 % of a plain WCSPH step.
        let mut js = [const { MaybeUninit::<usize>::uninit() }; SWEEP_BLOCK];
        let mut rs = [const { MaybeUninit::<D::V>::uninit() }; SWEEP_BLOCK];
        let mut r2s = [const { MaybeUninit::<f64>::uninit() }; SWEEP_BLOCK];
        for (b, block) in entries.chunks(SWEEP_BLOCK).enumerate() {
            let mut n = 0;
            // Appends neighbour j at separation r; the end advances only for a kept
            // neighbour within the support.
            let mut append = |j: usize, r: D::V| {
                let r2 = r.norm2();
                js[n].write(j);
                rs[n].write(r);
                r2s[n].write(r2);
                n += (keep(j) & (r2 < r2max)) as usize;
            };
            if self.verlet.shift.is_empty() {
                for &e in block {
                    let j = e.decode(i);
                    append(j, xi - x[j]);
                }
            } else {
                let at = lo + b * SWEEP_BLOCK;
                let codes = &self.verlet.shift[at..at + block.len()];
                for (&e, &code) in block.iter().zip(codes) {
                    let j = e.decode(i);
                    append(j, (xi - x[j]) - self.verlet.shifts[code as usize]);
                }
            }
            for k in 0..n {
                // SAFETY: slot k < n was written in this block: the end n
                // advances only past a slot that `append` has just written.
                let (j, r, r2) = unsafe {
                    (
                        js[k].assume_init(),
                        rs[k].assume_init(),
                        r2s[k].assume_init(),
                    )
                };
                f(j, r, r2);
            }
        }
    }

    /// Whether the Verlet list may store 16-bit offsets (on by default; off keeps
    /// absolute 32-bit indices whatever the offsets). Takes effect at the next
    /// [`CellList::build_list`].
    pub fn set_compact_list(&mut self, allow: bool) {
        self.verlet.allow_compact = allow;
    }

    /// Whether the current Verlet list stores 16-bit offsets.
    pub fn list_is_compact(&self) -> bool {
        self.verlet.valid && self.verlet.compact
    }

    /// Builds the Verlet list (neighbours within radius + skin) from the cells, in
    /// parallel; reuses its buffers. Call after [`CellList::build`] or
    /// [`CellList::reordered`] with the same positions.
    ///
    /// One sweep of the cells when the layout of the last build still fits: the
    /// particles are cut into parts (balanced by list entries at the last build),
    /// each part writes its entries into a region with 1/16 headroom over its last
    /// count, and the regions are then closed up. A part that outgrows its region,
    /// a change of the entry kind, or a changed particle count (then the regions
    /// have no room and the sweep only counts) fall back to a second sweep that
    /// fills from the counts of the first.
    ///
    /// The scatter passes over the list are planned with every particle's entries
    /// as its work; [`CellList::build_list_swept`] counts only the particles a
    /// pass sweeps.
    pub fn build_list(&mut self, x: &[D::V]) {
        self.build_list_swept(x, |_| true);
    }

    /// Whether particle i's list holds only some of its neighbours: it is swept
    /// by the scatter passes of a half list ([`CellList::build_half_list`]).
    #[inline(always)]
    pub fn partial(&self, i: usize) -> bool {
        self.verlet.half
            && self
                .scatter
                .swept_bits
                .get(i / 64)
                .is_some_and(|b| b >> (i % 64) & 1 == 1)
    }

    /// Whether the current list is a half list ([`CellList::build_half_list`]).
    pub fn is_half(&self) -> bool {
        self.verlet.half
    }

    /// [`CellList::build_list`], with the scatter passes over the list planned
    /// for the threads of the current pool from the work of the particles
    /// `swept` selects alone: a pass that skips a particle
    /// ([`sph_core::PairScatter::sweeps`]) spends nothing on its entries (in a
    /// tank the wall particles, most of the set in 3D).
    pub fn build_list_swept(&mut self, x: &[D::V], swept: impl Fn(usize) -> bool + Sync) {
        self.build_filtered(x, &swept, &|_, _| true);
        self.verlet.half = false;
    }

    /// [`CellList::build_list_swept`], keeping in the list of each swept
    /// particle i only the neighbours j with `keep(i, j)` (the others keep all
    /// their neighbours): with `keep` the [`sph_core::PairScatter::visits`] of the
    /// scatter passes that run over the list, each pair of a swept particle is
    /// stored once, as they run it, which halves the entries the list holds and
    /// those passes read. `keep` must accept every pair a scatter pass
    /// over the list visits. A gather over a swept particle
    /// ([`CellList::run_pass`], [`CellList::for_each_neighbour`]) then visits the
    /// cells instead of its list: for sets whose passes over swept particles are
    /// scatter passes alone.
    pub fn build_half_list(
        &mut self,
        x: &[D::V],
        swept: impl Fn(usize) -> bool + Sync,
        keep: impl Fn(usize, usize) -> bool + Sync,
    ) {
        self.build_filtered(x, &swept, &|i, j| !swept(i) || keep(i, j));
        self.verlet.half = true;
    }

    /// Sweeps of the cells the last [`CellList::build_list`] took: 1 when the
    /// entries went straight into the layout of the build before, 2 otherwise (the
    /// first build, a changed particle count, a part that outgrew its region, a
    /// change of entry kind: the counts of a first sweep, then a second that fills).
    pub fn list_build_sweeps(&self) -> u32 {
        self.layout.sweeps
    }

    /// Whether `pred(j)` holds for some Verlet-list entry j of particle i (every
    /// particle within support plus skin at the last build), or `None` when the
    /// list is not current or holds only some of i's neighbours.
    pub fn list_any(&self, i: usize, mut pred: impl FnMut(usize) -> bool) -> Option<bool> {
        if !self.verlet.valid || self.partial(i) {
            return None;
        }
        let (lo, hi) = (
            self.verlet.start[i] as usize,
            self.verlet.start[i + 1] as usize,
        );
        Some(if self.verlet.compact {
            self.verlet.list16[lo..hi].iter().any(|e| pred(e.decode(i)))
        } else {
            self.verlet.list[lo..hi].iter().any(|e| pred(e.decode(i)))
        })
    }

    /// Entries in the Verlet list (0 when not built).
    pub fn list_len(&self) -> usize {
        if self.verlet.valid {
            self.verlet.start.last().map_or(0, |&n| n as usize)
        } else {
            0
        }
    }
}
