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
            self.list_neighbours(x, i, 0, |_| true, f);
        } else {
            let c = self.cell_coords(i);
            let mut f = f;
            let other = |j| j != i;
            self.visit(x, x[i], c, self.radius, other, |j, r, r2, _| f(j, r, r2));
        }
    }

    /// The Verlet-list neighbours j of particle i within the support for which
    /// `keep(j)` holds, past the first `skip` entries of its list (every entry's
    /// position is read; `keep` should be cheap and free of branches). The list
    /// must be current.
    #[inline(always)]
    pub(crate) fn list_neighbours<K: Fn(usize) -> bool, F: FnMut(usize, D::V, f64)>(
        &self,
        x: &[D::V],
        i: usize,
        skip: usize,
        keep: K,
        f: F,
    ) {
        let (lo, hi) = (
            self.verlet.start[i] as usize + skip,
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

    /// The leading list entries of every particle that a scatter pass never
    /// visits (`ScatterState::below`): for each particle i that `swept`
    /// selects, the entries j < i, `swept(j)`, before its first other entry —
    /// the pairs a scatter pass visits from j ([`sph_core::PairScatter::visits`]);
    /// none for the others. The cells are swept in ascending order, so in a set
    /// without periodic axes the entries of a particle ascend and the lower
    /// half of a bulk particle's list leads: the fused pass over a full list
    /// (a scheme with pre-passes) reads half of it. None in a half list, whose
    /// swept particles hold no such entry.
    pub(crate) fn fill_below(&mut self, swept: &(impl Fn(usize) -> bool + Sync)) {
        let n = self.verlet.start.len() - 1;
        let mut below = std::mem::take(&mut self.scatter.below);
        below.clear();
        below.resize(n, 0);
        if self.verlet.half {
            self.scatter.below = below;
            return;
        }
        let this = &*self;
        sph_core::par::for_each_chunk(&mut below, 4096, &|first, chunk| {
            for (k, b) in chunk.iter_mut().enumerate() {
                let i = first + k;
                if swept(i) {
                    *b = this.leading_swept_below(i, swept);
                }
            }
        });
        self.scatter.below = below;
    }

    /// The entries of particle i before its first entry j ≥ i or `!swept(j)`.
    fn leading_swept_below(&self, i: usize, swept: &impl Fn(usize) -> bool) -> u32 {
        fn leading<E: Entry>(entries: &[E], i: usize, swept: &impl Fn(usize) -> bool) -> usize {
            entries
                .iter()
                .take_while(|e| {
                    let j = e.decode(i);
                    j < i && swept(j)
                })
                .count()
        }
        let (lo, hi) = (
            self.verlet.start[i] as usize,
            self.verlet.start[i + 1] as usize,
        );
        (if self.verlet.compact {
            leading(&self.verlet.list16[lo..hi], i, swept)
        } else {
            leading(&self.verlet.list[lo..hi], i, swept)
        }) as u32
    }

    /// Whether a scatter pass that sweeps the particles `sweeps` selects may
    /// skip the leading entries [`CellList::fill_below`] counted: the list is a
    /// full one, and every particle it counts as swept
    /// ([`CellList::build_list_swept`]) is one the pass sweeps.
    pub(crate) fn may_skip_below(&self, sweeps: impl Fn(usize) -> bool) -> bool {
        if self.verlet.half {
            // Nothing to skip.
            return false;
        }
        let bits = &self.scatter.swept_bits;
        bits.iter().enumerate().all(|(w, &b)| {
            let mut b = b;
            while b != 0 {
                let i = 64 * w + b.trailing_zeros() as usize;
                if !sweeps(i) {
                    return false;
                }
                b &= b - 1;
            }
            true
        })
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
        self.build_filtered(x, &swept, &|_, _| true, false);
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
        self.build_filtered(x, &swept, &|i, j| !swept(i) || keep(i, j), true);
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

    /// Entries of the current list a scatter pass reads (0 when not built):
    /// the swept particles' entries ([`CellList::build_list_swept`]) past the
    /// leading ones it skips ([`CellList::fill_below`]), for a pass that
    /// sweeps the particles the list counts as swept (the solver's fused pass).
    pub fn scatter_entries(&self) -> usize {
        if !self.verlet.valid {
            return 0;
        }
        let swept = self.scatter.swept_blocks.last().map_or(0, |&s| s as usize);
        let skipped: usize = self.scatter.below.iter().map(|&b| b as usize).sum();
        swept - skipped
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

#[cfg(test)]
mod tests {
    use crate::{CellList, Grid};
    use glam::DVec2;
    use proptest::prelude::*;
    use sph_core::D2;

    /// A list over `pts` in the unit square, built from the cell-sorted
    /// positions (as the solver builds it), with the particles below y = 0.15
    /// unswept (walls); the sorted positions and the swept flags.
    fn sorted_list(pts: &[(f64, f64)], periodic: bool) -> (CellList<D2>, Vec<DVec2>, Vec<bool>) {
        let (radius, skin) = (0.1, 0.02);
        let g = Grid::new(2, [0.0; 3], [1.0, 1.0, 0.0], [periodic; 3], radius + skin).unwrap();
        let x: Vec<DVec2> = pts.iter().map(|&(a, b)| DVec2::new(a, b)).collect();
        let mut cl = CellList::<D2>::new(g, radius, skin);
        cl.build(&x);
        let x: Vec<DVec2> = cl.order().iter().map(|&o| x[o as usize]).collect();
        cl.reordered(&x);
        let swept: Vec<bool> = x.iter().map(|p| p.y >= 0.15).collect();
        cl.build_list_swept(&x, |i| swept[i]);
        (cl, x, swept)
    }

    /// Particle i's list entries, in list order.
    fn entries(cl: &CellList<D2>, i: usize) -> Vec<usize> {
        let mut v = Vec::new();
        cl.list_any(i, |j| {
            v.push(j);
            false
        });
        v
    }

    proptest! {
        #[test]
        fn the_skipped_entries_are_the_leading_swept_neighbours_below(
            pts in proptest::collection::vec((0.0f64..1.0, 0.0f64..1.0), 1..300),
            periodic in any::<bool>(),
        ) {
            let (cl, x, swept) = sorted_list(&pts, periodic);
            for i in 0..x.len() {
                let e = entries(&cl, i);
                let skip = cl.scatter.below[i] as usize;
                if !swept[i] {
                    prop_assert_eq!(skip, 0);
                    continue;
                }
                prop_assert!(e[..skip].iter().all(|&j| j < i && swept[j]), "particle {}", i);
                if let Some(&j) = e.get(skip) {
                    prop_assert!(j > i || !swept[j], "particle {}: entry {} could be skipped", i, j);
                }
            }
        }
    }

    #[test]
    fn a_bulk_particle_skips_the_lower_half_of_its_list() {
        // A lattice of spacing 0.02: the lists of the swept particles away from
        // the walls and the box ascend, so their swept neighbours below lead.
        let pts: Vec<(f64, f64)> = (0..50)
            .flat_map(|a| (0..50).map(move |b| (0.01 + 0.02 * a as f64, 0.01 + 0.02 * b as f64)))
            .collect();
        let (cl, x, swept) = sorted_list(&pts, false);
        let (mut read, mut all) = (0usize, 0usize);
        for i in (0..x.len()).filter(|&i| swept[i]) {
            let (lo, hi) = (cl.verlet.start[i] as usize, cl.verlet.start[i + 1] as usize);
            all += hi - lo;
            read += hi - lo - cl.scatter.below[i] as usize;
        }
        assert_eq!(cl.scatter_entries(), read);
        let kept = read as f64 / all as f64;
        assert!(
            (0.5..0.6).contains(&kept),
            "the pass reads {kept} of the swept lists"
        );
    }
}
