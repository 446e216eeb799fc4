//! The Verlet list build: a sweep of the cells per particle, written straight
//! into the regions the build before laid out (one sweep) or, when a part
//! outgrew its region, counted first and filled at the counted starts (two).

use crate::verlet::Entry;
use crate::CellList;
use sph_core::{Dim, Vector};

impl<D: Dim> CellList<D> {
    /// Builds the Verlet list of every particle (the lists of the particles
    /// `swept` marks for the scatter pass), keeping the pairs `keep` accepts:
    /// one sweep of the cells into the layout of the build before when every
    /// part fits and the entry kind stays, else a count then a fill.
    pub(crate) fn build_filtered<S, F>(&mut self, x: &[D::V], swept: &S, keep: &F, half: bool)
    where
        S: Fn(usize) -> bool + Sync,
        F: Fn(usize, usize) -> bool + Sync,
    {
        let n = x.len();
        let reach = self.radius + self.skin;
        let periodic = self.grid.periodic.iter().any(|p| *p);
        if periodic {
            self.set_shifts();
        }
        let mut b = self.take_buffers(n);
        let try_compact = self.verlet.compact && self.verlet.allow_compact;
        let (max_offset, ring_offset) =
            self.first_sweep(x, reach, keep, try_compact, periodic, &mut b);
        let compact = self.verlet.allow_compact && max_offset <= i16::MAX as usize;
        let one_sweep = compact == try_compact && b.parts.iter().all(|p| p.used <= p.cap);
        for i in 1..=n {
            b.start[i] += b.start[i - 1];
        }
        if one_sweep {
            b.close_up(compact, periodic);
        } else {
            self.second_sweep(x, reach, keep, compact, periodic, &mut b);
        }
        if !periodic {
            b.shift.clear();
        }
        // The other storage is released when the kind changes (rare: a large set,
        // or a wrap-around pair, crossing the 16-bit range).
        if compact {
            b.list = Vec::new();
        } else {
            b.list16 = Vec::new();
        }
        plan_parts(&b.start, &mut b.parts);
        self.put_buffers(b);
        self.layout.sweeps = if one_sweep { 1 } else { 2 };
        self.verlet.compact = compact;
        self.verlet.max_offset = max_offset;
        self.verlet.ring_offset = ring_offset;
        self.verlet.valid = true;
        self.verlet.half = half;
        self.fill_below(swept);
        crate::pass::fill_swept(
            &self.verlet.start,
            swept,
            &mut self.scatter.swept_bits,
            &mut self.scatter.swept_blocks,
        );
        self.scatter.plan = Some((rayon::current_num_threads(), self.scatter_plan(n)));
    }

    /// The periodic shift of every code (code = Σ_a 3^a (s_a + 1)).
    fn set_shifts(&mut self) {
        for code in 0..27usize {
            let mut s = D::V::ZERO;
            let digits = [code % 3, (code / 3) % 3, code / 9];
            for a in 0..D::N {
                s.set(a, (digits[a] as f64 - 1.0) * self.grid.len[a]);
            }
            self.verlet.shifts[code] = s;
        }
    }

    /// The list's storage, out of the list for a build of `n` particles.
    fn take_buffers(&mut self, n: usize) -> Buffers {
        // Each particle's count goes into start[i + 1] (no separate count
        // array); a prefix sum then turns the counts into starts.
        let mut start = std::mem::take(&mut self.verlet.start);
        start.resize(n + 1, 0);
        start[0] = 0;
        let mut parts = std::mem::take(&mut self.layout.parts);
        if parts.last().is_none_or(|p| p.end != n) {
            // No layout from the build before: regions of no room, so that the
            // sweep only counts.
            empty_parts(n, &mut parts);
        }
        let mut reach = std::mem::take(&mut self.verlet.reach);
        reach.resize(n, 0);
        Buffers {
            start,
            shift: std::mem::take(&mut self.verlet.shift),
            list: std::mem::take(&mut self.verlet.list),
            list16: std::mem::take(&mut self.verlet.list16),
            parts,
            reach,
        }
    }

    fn put_buffers(&mut self, b: Buffers) {
        self.verlet.start = b.start;
        self.verlet.list = b.list;
        self.verlet.list16 = b.list16;
        self.verlet.shift = b.shift;
        self.layout.parts = b.parts;
        self.verlet.reach = b.reach;
    }

    /// The sweep into the regions of the last layout, counting every
    /// particle's entries; (largest |j − i|, largest ring distance).
    fn first_sweep<F: Fn(usize, usize) -> bool + Sync>(
        &self,
        x: &[D::V],
        reach: f64,
        keep: &F,
        compact: bool,
        periodic: bool,
        b: &mut Buffers,
    ) -> (usize, usize) {
        let cap = b.parts.last().map_or(0, |p| p.base + p.cap);
        if periodic {
            size_for(&mut b.shift, cap);
        }
        let counts = Counts {
            count: &mut b.start[1..],
            hi: &mut b.reach,
        };
        if compact {
            size_for(&mut b.list16, cap);
            fill_parts(
                self,
                x,
                reach,
                keep,
                &mut b.parts,
                &mut b.list16,
                &mut b.shift,
                counts,
            )
        } else {
            size_for(&mut b.list, cap);
            fill_parts(
                self,
                x,
                reach,
                keep,
                &mut b.parts,
                &mut b.list,
                &mut b.shift,
                counts,
            )
        }
    }

    /// The fill at the counted starts, when the first sweep's regions did not
    /// hold every part (or the entry kind changed).
    #[allow(clippy::too_many_arguments)]
    fn second_sweep<F: Fn(usize, usize) -> bool + Sync>(
        &mut self,
        x: &[D::V],
        reach: f64,
        keep: &F,
        compact: bool,
        periodic: bool,
        b: &mut Buffers,
    ) {
        let n = x.len();
        let need = b.start[n] as usize;
        // `fill` reads the starts from the list.
        self.verlet.start = std::mem::take(&mut b.start);
        if periodic {
            size_for(&mut b.shift, need);
        }
        if compact {
            size_for(&mut b.list16, need);
            fill(self, x, reach, keep, 0, n, &mut b.list16, &mut b.shift);
        } else {
            size_for(&mut b.list, need);
            fill(self, x, reach, keep, 0, n, &mut b.list, &mut b.shift);
        }
        b.start = std::mem::take(&mut self.verlet.start);
    }
}

/// The Verlet list's storage while a build fills it.
struct Buffers {
    start: Vec<u32>,
    shift: Vec<u8>,
    list: Vec<u32>,
    list16: Vec<i16>,
    parts: Vec<ListPart>,
    /// The largest index each particle writes (`VerletList::reach`).
    reach: Vec<u32>,
}

impl Buffers {
    /// Closes up the regions of a one-sweep build, left to right (every part
    /// moves left or stays).
    fn close_up(&mut self, compact: bool, periodic: bool) {
        let mut dest = 0;
        for p in self.parts.iter() {
            let src = p.base..p.base + p.used;
            if compact {
                self.list16.copy_within(src.clone(), dest);
            } else {
                self.list.copy_within(src.clone(), dest);
            }
            if periodic {
                self.shift.copy_within(src, dest);
            }
            dest += p.used;
        }
        debug_assert_eq!(Some(&(dest as u32)), self.start.last());
    }
}

/// Resizes `v` to `need` with headroom, so that small changes of the neighbour
/// count do not reallocate.
fn size_for<T: Copy + Default>(v: &mut Vec<T>, need: usize) {
    if need > v.capacity() {
        v.reserve(need + need / 4 - v.len());
    }
    v.resize(need, T::default());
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
    let leaf = |lo: usize, hi: usize, list: &mut [E], shift: &mut [u8]| {
        let base = cl.verlet.start[lo] as usize;
        for i in lo..hi {
            let mut k = cl.verlet.start[i] as usize - base;
            let kept = |j| j != i && keep(i, j);
            cl.visit(x, x[i], cl.cell_coords(i), reach, kept, |j, _, _, code| {
                list[k] = E::encode(i, j);
                if !shift.is_empty() {
                    shift[k] = code;
                }
                k += 1;
            });
        }
    };
    split_range(&cl.verlet.start, lo, hi, list, shift, &leaf);
}

/// The fill of particles lo..hi in [`fill`], into its regions of the list and
/// the shifts.
type RangeLeaf<'f, E> = dyn Fn(usize, usize, &mut [E], &mut [u8]) + Sync + 'f;

/// Splits lo..hi in halves over rayon down to ranges of 512 particles, each
/// handed to `leaf` with its region of `list` and `shift` (`start` the list's
/// offsets). The leaf, generic over the list's filter, is called through a
/// pointer, so that this recursion and its rayon joins are compiled once per
/// entry type (see [`sph_core::par`]).
fn split_range<E: Entry>(
    start: &[u32],
    lo: usize,
    hi: usize,
    list: &mut [E],
    shift: &mut [u8],
    leaf: &RangeLeaf<'_, E>,
) {
    if hi - lo <= 512 {
        leaf(lo, hi, list, shift);
        return;
    }
    let mid = (lo + hi) / 2;
    let split = (start[mid] - start[lo]) as usize;
    let (l1, l2) = list.split_at_mut(split);
    let (s1, s2) = if shift.is_empty() {
        (&mut [][..], &mut [][..])
    } else {
        shift.split_at_mut(split)
    };
    rayon::join(
        || split_range(start, lo, mid, l1, s1, leaf),
        || split_range(start, mid, hi, l2, s2, leaf),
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
#[allow(clippy::too_many_arguments)]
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
    let leaf = |p: &mut ListPart, list: &mut [E], shift: &mut [u8], out: Counts<'_>| {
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
        (far, ring)
    };
    split_parts(parts, list, shift, out, &leaf)
}

/// The sweep of one part in [`fill_parts`]: its part, its regions of the list
/// and the shifts, its particles' counts; (largest |j − i|, largest ring distance).
type PartLeaf<'f, E> =
    dyn Fn(&mut ListPart, &mut [E], &mut [u8], Counts<'_>) -> (usize, usize) + Sync + 'f;

/// Splits the parts in halves over rayon down to single parts, each handed to
/// `leaf` (called through a pointer, as in [`split_range`]).
fn split_parts<E: Entry>(
    parts: &mut [ListPart],
    list: &mut [E],
    shift: &mut [u8],
    out: Counts<'_>,
    leaf: &PartLeaf<'_, E>,
) -> (usize, usize) {
    if parts.is_empty() {
        return (0, 0);
    }
    if let [p] = parts {
        return leaf(p, list, shift, out);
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
        || split_parts(p1, l1, s1, o1, leaf),
        || split_parts(p2, l2, s2, o2, leaf),
    );
    (a.0.max(b.0), a.1.max(b.1))
}
