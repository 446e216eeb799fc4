//! The cell grid, the counting sort and neighbour enumeration.

use crate::build::ListPart;
use rayon::prelude::*;
use sph_core::{Dim, Vector};

/// A uniform grid of cells over an axis-aligned domain.
#[derive(Clone, Debug)]
pub struct Grid {
    /// Lower corner of the domain.
    pub origin: [f64; 3],
    /// Domain edge lengths.
    pub len: [f64; 3],
    /// Cells per axis (1 on unused axes).
    pub n: [usize; 3],
    /// Cell edge per axis.
    pub cell: [f64; 3],
    /// Periodic axes.
    pub periodic: [bool; 3],
}

/// Why a cell list could not be built.
#[derive(Clone, Debug, PartialEq)]
pub enum BuildError {
    /// A periodic axis holds fewer than three cells: neighbour images would repeat.
    PeriodicTooShort {
        /// Axis index.
        axis: usize,
        /// Domain length along it.
        len: f64,
        /// Minimum length (3 cells).
        min: f64,
    },
    /// The domain has zero or negative extent on an axis.
    EmptyDomain {
        /// Axis index.
        axis: usize,
    },
}

impl std::fmt::Display for BuildError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BuildError::PeriodicTooShort { axis, len, min } => write!(
                f,
                "periodic axis {axis} is {len} long; it must be at least {min} (three kernel supports)"
            ),
            BuildError::EmptyDomain { axis } => write!(f, "domain has no extent along axis {axis}"),
        }
    }
}

impl std::error::Error for BuildError {}

impl Grid {
    /// Grid over `[min, max]` with cells of edge at least `reach`.
    pub fn new(
        dim: usize,
        min: [f64; 3],
        max: [f64; 3],
        periodic: [bool; 3],
        reach: f64,
    ) -> Result<Grid, BuildError> {
        let mut g = Grid {
            origin: min,
            len: [0.0; 3],
            n: [1; 3],
            cell: [1.0; 3],
            periodic: [false; 3],
        };
        for a in 0..dim {
            let len = max[a] - min[a];
            if len.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                return Err(BuildError::EmptyDomain { axis: a });
            }
            let n = ((len / reach).floor() as usize).max(1);
            if periodic[a] && n < 3 {
                return Err(BuildError::PeriodicTooShort {
                    axis: a,
                    len,
                    min: 3.0 * reach,
                });
            }
            g.len[a] = len;
            g.n[a] = n;
            g.cell[a] = len / n as f64;
            g.periodic[a] = periodic[a];
        }
        Ok(g)
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }

    /// Integer cell coordinates of a point (clamped into the grid).
    #[inline(always)]
    pub fn coords<V: Vector>(&self, x: V, dim: usize) -> [usize; 3] {
        let mut c = [0usize; 3];
        for (a, ca) in c.iter_mut().enumerate().take(dim) {
            let t = ((x.get(a) - self.origin[a]) / self.cell[a]).floor();
            *ca = if t < 0.0 || t.is_nan() {
                0
            } else {
                (t as usize).min(self.n[a] - 1)
            };
        }
        c
    }

    /// Linear index of cell coordinates.
    #[inline(always)]
    pub fn index(&self, c: [usize; 3]) -> usize {
        c[0] + self.n[0] * (c[1] + self.n[1] * c[2])
    }

    /// Maps a position into the periodic box along the periodic axes.
    #[inline(always)]
    pub fn wrap<V: Vector>(&self, x: &mut V, dim: usize) {
        for a in 0..dim {
            if self.periodic[a] {
                let mut v = x.get(a);
                let lo = self.origin[a];
                let hi = lo + self.len[a];
                if v < lo || v >= hi {
                    v = lo + (v - lo).rem_euclid(self.len[a]);
                    if v >= hi {
                        v = lo;
                    }
                    x.set(a, v);
                }
            }
        }
    }

    /// True when `x` lies inside the domain along the non-periodic axes
    /// (a particle outside it has escaped through a wall).
    pub fn contains<V: Vector>(&self, x: V, dim: usize) -> bool {
        (0..dim).all(|a| {
            let v = x.get(a);
            self.periodic[a] || (v >= self.origin[a] && v <= self.origin[a] + self.len[a])
        })
    }
}

/// Cell-linked list over a particle set: the particles binned by cell, the
/// Verlet list built from the bins, the plan of the parallel scatter pass over
/// that list, and the motion since the build that decides when to rebuild.
#[derive(Clone, Debug)]
pub struct CellList<D: Dim> {
    /// The grid.
    pub grid: Grid,
    /// Support radius of the kernel.
    pub radius: f64,
    /// Extra reach that lets the list survive small motions.
    pub skin: f64,
    pub(crate) bins: Bins,
    pub(crate) verlet: VerletList<D>,
    /// Layout of the next single-sweep build (`crate::verlet`), from the last one.
    pub(crate) layout: BuildLayout,
    pub(crate) scatter: ScatterState,
    motion: Motion<D>,
}

/// The particles sorted by cell (a counting sort).
#[derive(Clone, Debug, Default)]
pub(crate) struct Bins {
    /// First entry of each cell in `order` (length cells + 1).
    pub(crate) start: Vec<u32>,
    /// Particle indices sorted by cell.
    pub(crate) order: Vec<u32>,
    /// Cell of each particle.
    pub(crate) cell_of: Vec<u32>,
}

/// The positions at the last build and what the checks since found: all that
/// decides when the list is rebuilt ([`CellList::motion`] and
/// [`CellList::restore_motion`] carry it through a checkpoint).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Motion<D: Dim> {
    /// Positions at the last build.
    pub x_ref: Vec<D::V>,
    /// Builds so far.
    pub builds: usize,
    /// Largest displacement since the build at the last [`CellList::check_rebuild`].
    pub disp_last: f64,
    /// A check predicted that the list expires before the next one
    /// ([`CellList::rebuild_ahead`]).
    pub ahead: bool,
}

/// The Verlet list: the neighbours of particle i within radius + skin are
/// entries `start[i]..start[i + 1]` of `list` (neighbour indices) or, when
/// every neighbour index is within ±32 767 of its particle's, of `list16`
/// (offsets j − i), with periodic shift codes in `shift`.
#[derive(Clone, Debug)]
pub(crate) struct VerletList<D: Dim> {
    pub(crate) start: Vec<u32>,
    pub(crate) list: Vec<u32>,
    pub(crate) list16: Vec<i16>,
    pub(crate) shift: Vec<u8>,
    /// Periodic shift per code (code = Σ_a 3^a (s_a + 1), s_a ∈ {−1, 0, 1}).
    pub(crate) shifts: [D::V; 27],
    /// Whether the current list is `list16`.
    pub(crate) compact: bool,
    /// Whether `list16` may be used (see [`CellList::set_compact_list`]).
    pub(crate) allow_compact: bool,
    /// Largest |j − i| of the current list.
    pub(crate) max_offset: usize,
    /// Largest ring distance min(|j − i|, n − |j − i|) of the current list:
    /// small for a periodic set, whose wrap-around pairs join its two ends.
    pub(crate) ring_offset: usize,
    /// Reach of each particle in the current list: the largest index it
    /// writes in a scatter pass, max(i, largest entry j) (`crate::pass`).
    pub(crate) reach: Vec<u32>,
    pub(crate) valid: bool,
    /// The swept particles' lists hold only the pairs a scatter pass visits
    /// ([`CellList::build_half_list`]).
    pub(crate) half: bool,
}

/// How the last list build laid its entries out, for the next one.
#[derive(Clone, Debug, Default)]
pub(crate) struct BuildLayout {
    /// The parts of a single-sweep build.
    pub(crate) parts: Vec<ListPart>,
    /// Sweeps of the cells the last build took (1, or 2 when it counted first).
    pub(crate) sweeps: u32,
}

/// What the parallel scatter pass over the current list uses.
#[derive(Clone, Debug, Default)]
pub(crate) struct ScatterState {
    /// The plan of the current list for a thread count, made by the build.
    pub(crate) plan: Option<(usize, crate::pass::Plan)>,
    /// The particles a scatter pass sweeps, one bit each
    /// ([`CellList::build_list_swept`]).
    pub(crate) swept_bits: Vec<u64>,
    /// Running sum of the list entries of the swept particles at the start of
    /// each block of 64 particles, and at n.
    pub(crate) swept_blocks: Vec<u32>,
    /// Per particle, the leading entries of its list that a scatter pass never
    /// visits: swept neighbours j < i ([`CellList::fill_below`]).
    pub(crate) below: Vec<u32>,
    /// Time of the parallel scatter phases ([`CellList::scatter_times`]).
    pub(crate) clock: crate::clock::ScatterClock,
}

impl<D: Dim> CellList<D> {
    /// Empty list over `grid` for a kernel of support `radius`, with `skin`.
    pub fn new(grid: Grid, radius: f64, skin: f64) -> Self {
        let cells = grid.cells();
        CellList {
            grid,
            radius,
            skin,
            bins: Bins {
                start: vec![0; cells + 1],
                ..Default::default()
            },
            verlet: VerletList {
                start: Vec::new(),
                list: Vec::new(),
                list16: Vec::new(),
                shift: Vec::new(),
                shifts: [D::V::ZERO; 27],
                compact: false,
                allow_compact: true,
                max_offset: 0,
                ring_offset: 0,
                reach: Vec::new(),
                valid: false,
                half: false,
            },
            layout: BuildLayout::default(),
            scatter: ScatterState::default(),
            motion: Motion {
                x_ref: Vec::new(),
                builds: 0,
                disp_last: 0.0,
                ahead: false,
            },
        }
    }

    /// Number of builds so far.
    pub fn builds(&self) -> usize {
        self.motion.builds
    }

    /// The positions of the last build and what the checks since found.
    pub fn motion(&self) -> &Motion<D> {
        &self.motion
    }

    /// Puts back a [`CellList::motion`] taken earlier (after a build from its
    /// `x_ref`, so that the list and the rebuild decisions go on as they would
    /// have).
    pub fn restore_motion(&mut self, m: Motion<D>) {
        self.motion = m;
    }

    /// Whether the last build left the particles where they were (the order is
    /// the identity): true for a build from the positions the particles were
    /// last sorted by.
    pub fn order_is_identity(&self) -> bool {
        self.bins
            .order
            .iter()
            .enumerate()
            .all(|(k, &o)| o as usize == k)
    }

    /// Cell-sorted particle order of the last build (new index k holds particle `order()[k]`).
    pub fn order(&self) -> &[u32] {
        &self.bins.order
    }

    /// True when some particle moved more than half the skin since the last build.
    pub fn needs_rebuild(&self, x: &[D::V]) -> bool {
        self.max_displacement2(x)
            .is_none_or(|d2| d2 > 0.25 * self.skin * self.skin)
    }

    /// The largest squared displacement since the last build (`None` when the
    /// particle count changed).
    fn max_displacement2(&self, x: &[D::V]) -> Option<f64> {
        (self.motion.x_ref.len() == x.len()).then(|| {
            x.par_iter()
                .zip(self.motion.x_ref.par_iter())
                .with_min_len(4096)
                .map(|(a, b)| (*a - *b).norm2())
                .reduce(|| 0.0, f64::max)
        })
    }

    /// [`CellList::needs_rebuild`], which also looks one check ahead: where the
    /// largest displacement since the build, grown by as much again as since the
    /// check before, would pass half the skin, [`CellList::rebuild_ahead`] turns
    /// true until the next build. A caller that checks in the middle of a step
    /// (after the positions moved) can then rebuild at the start of the next one,
    /// where it may also reorder, instead of rebuilding in the middle and again at
    /// the start to reorder. The decision of this check is that of
    /// `needs_rebuild`.
    pub fn check_rebuild(&mut self, x: &[D::V]) -> bool {
        let Some(d2) = self.max_displacement2(x) else {
            return true;
        };
        if d2 > 0.25 * self.skin * self.skin {
            return true;
        }
        let d = d2.sqrt();
        let grown = d + (d - self.motion.disp_last).max(0.0);
        self.motion.disp_last = d;
        self.motion.ahead |= grown > 0.5 * self.skin;
        false
    }

    /// Whether a [`CellList::check_rebuild`] since the last build predicted that
    /// the list expires before the next check.
    pub fn rebuild_ahead(&self) -> bool {
        self.motion.ahead
    }

    /// Bins the particles (counting sort by cell). Positions must already be wrapped.
    pub fn build(&mut self, x: &[D::V]) {
        let n = x.len();
        let g = &self.grid;
        self.bins.cell_of.resize(n, 0);
        self.bins
            .cell_of
            .par_iter_mut()
            .zip(x.par_iter())
            .with_min_len(4096)
            .for_each(|(c, xi)| *c = g.index(g.coords(*xi, D::N)) as u32);
        // Counting sort in `start` alone: count per cell, inclusive prefix sums
        // (start[c] = end of cell c), then place the particles from the last,
        // decrementing, which leaves start[c] at the first entry of cell c and the
        // particles of a cell in increasing index.
        let cells = self.bins.start.len() - 1;
        self.bins.start.iter_mut().for_each(|c| *c = 0);
        for &c in &self.bins.cell_of {
            self.bins.start[c as usize] += 1;
        }
        for k in 1..cells {
            self.bins.start[k] += self.bins.start[k - 1];
        }
        self.bins.start[cells] = n as u32;
        self.bins.order.resize(n, 0);
        for (i, &c) in self.bins.cell_of.iter().enumerate().rev() {
            let slot = &mut self.bins.start[c as usize];
            *slot -= 1;
            self.bins.order[*slot as usize] = i as u32;
        }
        self.motion.x_ref.clear();
        self.motion.x_ref.extend_from_slice(x);
        self.motion.disp_last = 0.0;
        self.motion.ahead = false;
        self.motion.builds += 1;
        self.verlet.valid = false;
        self.scatter.plan = None;
    }

    /// Records that the caller permuted its particle arrays by [`CellList::order`]:
    /// the list now refers to the new indices.
    pub fn reordered(&mut self, x_new: &[D::V]) {
        let n = self.bins.order.len();
        let mut k = 0usize;
        for c in 0..self.grid.cells() {
            let end = self.bins.start[c + 1] as usize;
            while k < end {
                self.bins.cell_of[k] = c as u32;
                k += 1;
            }
        }
        debug_assert_eq!(k, n);
        self.bins
            .order
            .iter_mut()
            .enumerate()
            .for_each(|(k, o)| *o = k as u32);
        self.motion.x_ref.clear();
        self.motion.x_ref.extend_from_slice(x_new);
    }

    /// Calls `f(j, r)` for every particle j with `pre(j)` and |r| < radius, r = p −
    /// x_j (periodic image applied), around the point `p` lying in cell `cell`.
    /// `pre` is asked first, so that a rejected j costs no separation.
    #[inline(always)]
    pub(crate) fn visit<P: Fn(usize) -> bool, F: FnMut(usize, D::V, f64, u8)>(
        &self,
        x: &[D::V],
        p: D::V,
        cell: [usize; 3],
        reach: f64,
        pre: P,
        mut f: F,
    ) {
        let g = &self.grid;
        let r2max = reach * reach;
        let (ylo, yhi) = if D::N > 1 { (-1i64, 1i64) } else { (0, 0) };
        let (zlo, zhi) = if D::N > 2 { (-1i64, 1i64) } else { (0, 0) };
        for dz in zlo..=zhi {
            let Some((cz, sz)) = axis_neighbour(g, 2, cell[2], dz) else {
                continue;
            };
            for dy in ylo..=yhi {
                let Some((cy, sy)) = axis_neighbour(g, 1, cell[1], dy) else {
                    continue;
                };
                let row = g.n[0] * (cy + g.n[1] * cz);
                // Fast path: the three x-cells of the row are contiguous and unwrapped.
                let contiguous = cell[0] >= 1 && cell[0] + 1 < g.n[0];
                let mut xrange = [(0usize, 0usize, 0.0f64); 3];
                let mut nr = 0;
                if contiguous {
                    xrange[0] = (row + cell[0] - 1, row + cell[0] + 1, 0.0);
                    nr = 1;
                } else {
                    for dx in -1i64..=1 {
                        if let Some((cx, sx)) = axis_neighbour(g, 0, cell[0], dx) {
                            xrange[nr] = (row + cx, row + cx, sx);
                            nr += 1;
                        }
                    }
                }
                let sign = |s: f64| {
                    if s > 0.0 {
                        2u8
                    } else if s < 0.0 {
                        0
                    } else {
                        1
                    }
                };
                for &(c0, c1, sx) in &xrange[..nr] {
                    let code = sign(sx) + 3 * sign(sy) + 9 * sign(sz);
                    let lo = self.bins.start[c0] as usize;
                    let hi = self.bins.start[c1 + 1] as usize;
                    let mut shift = D::V::ZERO;
                    let periodic_shift = sx != 0.0 || sy != 0.0 || sz != 0.0;
                    if periodic_shift {
                        shift.set(0, sx);
                        if D::N > 1 {
                            shift.set(1, sy);
                        }
                        if D::N > 2 {
                            shift.set(2, sz);
                        }
                    }
                    for k in lo..hi {
                        let j = self.bins.order[k] as usize;
                        if !pre(j) {
                            continue;
                        }
                        let mut r = p - x[j];
                        if periodic_shift {
                            r -= shift;
                        }
                        let r2 = r.norm2();
                        if r2 < r2max {
                            f(j, r, r2, code);
                        }
                    }
                }
            }
        }
    }

    /// Calls `f(j, p − x_j, |p − x_j|²)` for every particle within the radius of point `p`.
    pub fn for_each_near<F: FnMut(usize, D::V, f64)>(&self, x: &[D::V], p: D::V, mut f: F) {
        let c = self.grid.coords(p, D::N);
        self.visit(x, p, c, self.radius, |_| true, |j, r, r2, _| f(j, r, r2));
    }

    #[inline(always)]
    pub(crate) fn cell_coords(&self, i: usize) -> [usize; 3] {
        let g = &self.grid;
        let c = self.bins.cell_of[i] as usize;
        [c % g.n[0], (c / g.n[0]) % g.n[1], c / (g.n[0] * g.n[1])]
    }
}

/// Neighbour cell along one axis and the periodic shift of its images.
#[inline(always)]
fn axis_neighbour(g: &Grid, axis: usize, c: usize, d: i64) -> Option<(usize, f64)> {
    let n = g.n[axis] as i64;
    let t = c as i64 + d;
    if (0..n).contains(&t) {
        Some((t as usize, 0.0))
    } else if g.periodic[axis] {
        if t < 0 {
            Some(((t + n) as usize, -g.len[axis]))
        } else {
            Some(((t - n) as usize, g.len[axis]))
        }
    } else {
        None
    }
}
