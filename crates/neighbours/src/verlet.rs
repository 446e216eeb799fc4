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
trait Entry: Copy + Send + Sync + Default {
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

/// Resizes `v` to `need` with headroom, so that small changes of the neighbour
/// count do not reallocate.
fn size_for<T: Copy + Default>(v: &mut Vec<T>, need: usize) {
    if need > v.capacity() {
        v.reserve(need + need / 4 - v.len());
    }
    v.resize(need, T::default());
}

impl<D: Dim> CellList<D> {
    /// Calls `f(j, r_ij, |r_ij|²)` for every neighbour j ≠ i of particle i.
    /// Uses the Verlet list when it is current and holds all of i's neighbours,
    /// the cells otherwise (a swept particle of a half list,
    /// [`CellList::build_half_list`]).
    #[inline(always)]
    pub fn for_each_neighbour<F: FnMut(usize, D::V, f64)>(&self, x: &[D::V], i: usize, f: F) {
        if self.list_valid && !self.partial(i) {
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
        let (lo, hi) = (self.list_start[i] as usize, self.list_start[i + 1] as usize);
        if self.compact {
            self.list_sweep(x, i, &self.list16[lo..hi], lo, keep, f);
        } else {
            self.list_sweep(x, i, &self.list[lo..hi], lo, keep, f);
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
            if self.list_shift.is_empty() {
                for &e in block {
                    let j = e.decode(i);
                    append(j, xi - x[j]);
                }
            } else {
                let at = lo + b * SWEEP_BLOCK;
                let codes = &self.list_shift[at..at + block.len()];
                for (&e, &code) in block.iter().zip(codes) {
                    let j = e.decode(i);
                    append(j, (xi - x[j]) - self.shifts[code as usize]);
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
        self.allow_compact = allow;
    }

    /// Whether the current Verlet list stores 16-bit offsets.
    pub fn list_is_compact(&self) -> bool {
        self.list_valid && self.compact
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
        self.half
            && self
                .swept_bits
                .get(i / 64)
                .is_some_and(|b| b >> (i % 64) & 1 == 1)
    }

    /// Whether the current list is a half list ([`CellList::build_half_list`]).
    pub fn is_half(&self) -> bool {
        self.half
    }

    /// [`CellList::build_list`], with the scatter passes over the list planned
    /// for the threads of the current pool from the work of the particles
    /// `swept` selects alone: a pass that skips a particle
    /// ([`sph_core::PairScatter::sweeps`]) spends nothing on its entries (in a
    /// tank the wall particles, most of the set in 3D).
    pub fn build_list_swept(&mut self, x: &[D::V], swept: impl Fn(usize) -> bool + Sync) {
        self.build_filtered(x, &swept, &|_, _| true);
        self.half = false;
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
        self.half = true;
    }

    fn build_filtered<S, F>(&mut self, x: &[D::V], swept: &S, keep: &F)
    where
        S: Fn(usize) -> bool + Sync,
        F: Fn(usize, usize) -> bool + Sync,
    {
        let n = x.len();
        let reach = self.radius + self.skin;
        let periodic = self.grid.periodic.iter().any(|p| *p);
        if periodic {
            for code in 0..27usize {
                let mut s = D::V::ZERO;
                let digits = [code % 3, (code / 3) % 3, code / 9];
                for a in 0..D::N {
                    s.set(a, (digits[a] as f64 - 1.0) * self.grid.len[a]);
                }
                self.shifts[code] = s;
            }
        }
        // Each particle's count goes into list_start[i + 1] (no separate count
        // array); a prefix sum then turns the counts into starts.
        let mut start = std::mem::take(&mut self.list_start);
        start.resize(n + 1, 0);
        start[0] = 0;
        let mut shift = std::mem::take(&mut self.list_shift);
        let mut list = std::mem::take(&mut self.list);
        let mut list16 = std::mem::take(&mut self.list16);
        let mut parts = std::mem::take(&mut self.list_parts);
        let mut hi = std::mem::take(&mut self.list_reach);
        hi.resize(n, 0);
        if parts.last().is_none_or(|p| p.end != n) {
            // No layout from the build before: regions of no room, so that the
            // sweep only counts.
            empty_parts(n, &mut parts);
        }
        let try_compact = self.compact && self.allow_compact;
        let cap = parts.last().map_or(0, |p| p.base + p.cap);
        if periodic {
            size_for(&mut shift, cap);
        }
        let (max_offset, ring_offset) = if try_compact {
            size_for(&mut list16, cap);
            fill_parts(
                self,
                x,
                reach,
                keep,
                &mut parts,
                &mut list16,
                &mut shift,
                Counts {
                    count: &mut start[1..],
                    hi: &mut hi,
                },
            )
        } else {
            size_for(&mut list, cap);
            fill_parts(
                self,
                x,
                reach,
                keep,
                &mut parts,
                &mut list,
                &mut shift,
                Counts {
                    count: &mut start[1..],
                    hi: &mut hi,
                },
            )
        };
        let compact = self.allow_compact && max_offset <= i16::MAX as usize;
        let one_sweep = compact == try_compact && parts.iter().all(|p| p.used <= p.cap);
        for i in 1..=n {
            start[i] += start[i - 1];
        }
        let need = start[n] as usize;
        if one_sweep {
            // Close up the regions, left to right (every part moves left or stays).
            let mut dest = 0;
            for p in parts.iter() {
                let src = p.base..p.base + p.used;
                if compact {
                    list16.copy_within(src.clone(), dest);
                } else {
                    list.copy_within(src.clone(), dest);
                }
                if periodic {
                    shift.copy_within(src, dest);
                }
                dest += p.used;
            }
            debug_assert_eq!(dest, need);
        } else {
            self.list_start = start;
            if periodic {
                size_for(&mut shift, need);
            }
            if compact {
                size_for(&mut list16, need);
                fill(self, x, reach, keep, 0, n, &mut list16, &mut shift);
            } else {
                size_for(&mut list, need);
                fill(self, x, reach, keep, 0, n, &mut list, &mut shift);
            }
            start = std::mem::take(&mut self.list_start);
        }
        if !periodic {
            shift.clear();
        }
        // The other storage is released when the kind changes (rare: a large set,
        // or a wrap-around pair, crossing the 16-bit range).
        if compact {
            list = Vec::new();
        } else {
            list16 = Vec::new();
        }
        plan_parts(&start, &mut parts);
        self.list_start = start;
        self.list = list;
        self.list16 = list16;
        self.list_shift = shift;
        self.list_parts = parts;
        self.list_reach = hi;
        self.list_sweeps = if one_sweep { 1 } else { 2 };
        self.compact = compact;
        self.max_offset = max_offset;
        self.ring_offset = ring_offset;
        self.list_valid = true;
        crate::pass::fill_swept(
            &self.list_start,
            swept,
            &mut self.swept_bits,
            &mut self.swept_blocks,
        );
        self.list_plan = Some((rayon::current_num_threads(), self.scatter_plan(n)));
    }

    /// Sweeps of the cells the last [`CellList::build_list`] took: 1 when the
    /// entries went straight into the layout of the build before, 2 otherwise (the
    /// first build, a changed particle count, a part that outgrew its region, a
    /// change of entry kind: the counts of a first sweep, then a second that fills).
    pub fn list_build_sweeps(&self) -> u32 {
        self.list_sweeps
    }

    /// Whether `pred(j)` holds for some Verlet-list entry j of particle i (every
    /// particle within support plus skin at the last build), or `None` when the
    /// list is not current or holds only some of i's neighbours.
    pub fn list_any(&self, i: usize, mut pred: impl FnMut(usize) -> bool) -> Option<bool> {
        if !self.list_valid || self.partial(i) {
            return None;
        }
        let (lo, hi) = (self.list_start[i] as usize, self.list_start[i + 1] as usize);
        Some(if self.compact {
            self.list16[lo..hi].iter().any(|e| pred(e.decode(i)))
        } else {
            self.list[lo..hi].iter().any(|e| pred(e.decode(i)))
        })
    }

    /// Entries in the Verlet list (0 when not built).
    pub fn list_len(&self) -> usize {
        if self.list_valid {
            self.list_start.last().map_or(0, |&n| n as usize)
        } else {
            0
        }
    }
}

/// Fills the Verlet list of particles lo..hi into `list` (and `shift` when periodic),
/// splitting the work recursively over rayon.
#[allow(clippy::too_many_arguments)]
fn fill<D: Dim, E: Entry, F: Fn(usize, usize) -> bool + Sync>(
    cl: &CellList<D>,
    x: &[D::V],
    reach: f64,
    keep: &F,
    lo: usize,
    hi: usize,
    list: &mut [E],
    shift: &mut [u8],
) {
    if hi - lo <= 512 {
        let base = cl.list_start[lo] as usize;
        for i in lo..hi {
            let mut k = cl.list_start[i] as usize - base;
            let kept = |j| j != i && keep(i, j);
            cl.visit(x, x[i], cl.cell_coords(i), reach, kept, |j, _, _, code| {
                list[k] = E::encode(i, j);
                if !shift.is_empty() {
                    shift[k] = code;
                }
                k += 1;
            });
        }
        return;
    }
    let mid = (lo + hi) / 2;
    let split = (cl.list_start[mid] - cl.list_start[lo]) as usize;
    let (l1, l2) = list.split_at_mut(split);
    let (s1, s2) = if shift.is_empty() {
        (&mut [][..], &mut [][..])
    } else {
        shift.split_at_mut(split)
    };
    rayon::join(
        || fill(cl, x, reach, keep, lo, mid, l1, s1),
        || fill(cl, x, reach, keep, mid, hi, l2, s2),
    );
}

/// A range of particles of the single-sweep list build and its region of the
/// entry buffer.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct ListPart {
    /// First particle.
    first: usize,
    /// One past the last particle.
    pub(crate) end: usize,
    /// First entry of the region.
    base: usize,
    /// Entries the region holds.
    cap: usize,
    /// Entries the part found at the last sweep (more than `cap` when it outgrew
    /// its region).
    used: usize,
}

/// Parts of at least this many particles, at most [`MAX_PARTS`] of them.
const MIN_PART: usize = 1024;
const MAX_PARTS: usize = 32;

/// Cuts the particles of the list `start` into parts balanced by entries, each
/// with a region of 1/16 headroom over its current count.
fn plan_parts(start: &[u32], parts: &mut Vec<ListPart>) {
    let n = start.len() - 1;
    let total = start[n] as usize;
    let count = (n / MIN_PART).clamp(1, MAX_PARTS);
    parts.clear();
    let (mut first, mut base) = (0usize, 0usize);
    for k in 1..=count {
        if first >= n {
            break;
        }
        let end = if k == count {
            n
        } else {
            let target = (total * k / count) as u32;
            start[..n]
                .partition_point(|&s| s < target)
                .clamp(first + 1, n)
        };
        let used = (start[end] - start[first]) as usize;
        let cap = used + used / 16 + 64;
        parts.push(ListPart {
            first,
            end,
            base,
            cap,
            used,
        });
        base += cap;
        first = end;
    }
}

/// Parts of about equal particle counts with regions of no room, for a build with
/// no layout from the build before.
fn empty_parts(n: usize, parts: &mut Vec<ListPart>) {
    let count = (n / MIN_PART).clamp(1, MAX_PARTS);
    parts.clear();
    parts.extend((0..count).map(|k| ListPart {
        first: n * k / count,
        end: n * (k + 1) / count,
        ..ListPart::default()
    }));
    parts.retain(|p| p.end > p.first);
}

/// What a list sweep writes per particle: its entry count and its reach.
struct Counts<'a> {
    count: &'a mut [u32],
    hi: &'a mut [u32],
}

impl<'a> Counts<'a> {
    fn split_at(self, at: usize) -> (Counts<'a>, Counts<'a>) {
        let (c1, c2) = self.count.split_at_mut(at);
        let (h1, h2) = self.hi.split_at_mut(at);
        (Counts { count: c1, hi: h1 }, Counts { count: c2, hi: h2 })
    }
}

/// One sweep over the parts: each writes its particles' entries into its region
/// (as far as the region holds them), their counts and their reach max(i,
/// largest entry j) into `out` (particle i at index i − parts[0].first) and its
/// entry count into `used`; returns the
/// largest |j − i| and the largest ring distance min(|j − i|, n − |j − i|) (n
/// particles: the spread of a periodic set once its index range is closed into
/// a ring). `list` and `shift` start at `parts[0].base`.
fn fill_parts<D: Dim, E: Entry, F: Fn(usize, usize) -> bool + Sync>(
    cl: &CellList<D>,
    x: &[D::V],
    reach: f64,
    keep: &F,
    parts: &mut [ListPart],
    list: &mut [E],
    shift: &mut [u8],
    out: Counts<'_>,
) -> (usize, usize) {
    if parts.is_empty() {
        return (0, 0);
    }
    if let [p] = parts {
        let n = x.len();
        let (cap, mut k, mut far, mut ring) = (p.cap, 0usize, 0usize, 0usize);
        for i in p.first..p.end {
            let (k0, mut top) = (k, i);
            // `keep` is asked before the separation: its outcome follows the
            // cell order and the particle kinds, so the branch is predicted, and
            // a neighbour that is not kept costs no distance.
            let kept = |j| j != i && keep(i, j);
            cl.visit(x, x[i], cl.cell_coords(i), reach, kept, |j, _, _, code| {
                if k < cap {
                    list[k] = E::encode(i, j);
                    if !shift.is_empty() {
                        shift[k] = code;
                    }
                }
                k += 1;
                let d = j.abs_diff(i);
                far = far.max(d);
                ring = ring.max(d.min(n - d));
                top = top.max(j);
            });
            out.count[i - p.first] = (k - k0) as u32;
            out.hi[i - p.first] = top as u32;
        }
        p.used = k;
        return (far, ring);
    }
    let mid = parts.len() / 2;
    let split = parts[mid].base - parts[0].base;
    let at = parts[mid].first - parts[0].first;
    let (p1, p2) = parts.split_at_mut(mid);
    let (l1, l2) = list.split_at_mut(split);
    let (o1, o2) = out.split_at(at);
    let (s1, s2) = if shift.is_empty() {
        (&mut [][..], &mut [][..])
    } else {
        shift.split_at_mut(split)
    };
    let (a, b) = rayon::join(
        || fill_parts(cl, x, reach, keep, p1, l1, s1, o1),
        || fill_parts(cl, x, reach, keep, p2, l2, s2, o2),
    );
    (a.0.max(b.0), a.1.max(b.1))
}
