//! The cell grid, the counting sort and neighbour enumeration.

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

/// Cell-linked list over a particle set.
#[derive(Clone, Debug)]
pub struct CellList<D: Dim> {
    /// The grid.
    pub grid: Grid,
    /// Support radius of the kernel.
    pub radius: f64,
    /// Extra reach that lets the list survive small motions.
    pub skin: f64,
    /// First entry of each cell in `order` (length cells + 1).
    pub(crate) start: Vec<u32>,
    /// Particle indices sorted by cell.
    pub(crate) order: Vec<u32>,
    /// Cell of each particle.
    pub(crate) cell_of: Vec<u32>,
    /// Positions at the last build.
    x_ref: Vec<D::V>,
    counts: Vec<u32>,
    builds: usize,
    /// Verlet list: neighbours of particle i within radius + skin are
    /// `list[list_start[i]..list_start[i + 1]]`, with periodic shift codes in `list_shift`.
    pub(crate) list_start: Vec<u32>,
    pub(crate) list: Vec<u32>,
    pub(crate) list_shift: Vec<u8>,
    /// Periodic shift per code (code = Σ_a 3^a (s_a + 1), s_a ∈ {−1, 0, 1}).
    pub(crate) shifts: [D::V; 27],
    pub(crate) list_valid: bool,
    list_count: Vec<u32>,
}

impl<D: Dim> CellList<D> {
    /// Empty list over `grid` for a kernel of support `radius`, with `skin`.
    pub fn new(grid: Grid, radius: f64, skin: f64) -> Self {
        let cells = grid.cells();
        CellList {
            grid,
            radius,
            skin,
            start: vec![0; cells + 1],
            order: Vec::new(),
            cell_of: Vec::new(),
            x_ref: Vec::new(),
            counts: vec![0; cells],
            builds: 0,
            list_start: Vec::new(),
            list: Vec::new(),
            list_shift: Vec::new(),
            shifts: [D::V::ZERO; 27],
            list_valid: false,
            list_count: Vec::new(),
        }
    }

    /// Number of builds so far.
    pub fn builds(&self) -> usize {
        self.builds
    }

    /// Cell-sorted particle order of the last build (new index k holds particle `order()[k]`).
    pub fn order(&self) -> &[u32] {
        &self.order
    }

    /// True when some particle moved more than half the skin since the last build.
    pub fn needs_rebuild(&self, x: &[D::V]) -> bool {
        if self.x_ref.len() != x.len() {
            return true;
        }
        let lim = 0.25 * self.skin * self.skin;
        x.par_iter()
            .zip(self.x_ref.par_iter())
            .with_min_len(4096)
            .any(|(a, b)| (*a - *b).norm2() > lim)
    }

    /// Bins the particles (counting sort by cell). Positions must already be wrapped.
    pub fn build(&mut self, x: &[D::V]) {
        let n = x.len();
        let g = &self.grid;
        self.cell_of.resize(n, 0);
        self.cell_of
            .par_iter_mut()
            .zip(x.par_iter())
            .with_min_len(4096)
            .for_each(|(c, xi)| *c = g.index(g.coords(*xi, D::N)) as u32);
        self.counts.iter_mut().for_each(|c| *c = 0);
        for &c in &self.cell_of {
            self.counts[c as usize] += 1;
        }
        let mut acc = 0u32;
        for (k, c) in self.counts.iter().enumerate() {
            self.start[k] = acc;
            acc += c;
        }
        let cells = self.counts.len();
        self.start[cells] = acc;
        self.order.resize(n, 0);
        // Reuse `counts` as insertion cursors.
        self.counts.copy_from_slice(&self.start[..cells]);
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut self.counts[c as usize];
            self.order[*slot as usize] = i as u32;
            *slot += 1;
        }
        self.x_ref.clear();
        self.x_ref.extend_from_slice(x);
        self.builds += 1;
        self.list_valid = false;
    }

    /// Records that the caller permuted its particle arrays by [`CellList::order`]:
    /// the list now refers to the new indices.
    pub fn reordered(&mut self, x_new: &[D::V]) {
        let n = self.order.len();
        let mut k = 0usize;
        for c in 0..self.grid.cells() {
            let end = self.start[c + 1] as usize;
            while k < end {
                self.cell_of[k] = c as u32;
                k += 1;
            }
        }
        debug_assert_eq!(k, n);
        self.order
            .iter_mut()
            .enumerate()
            .for_each(|(k, o)| *o = k as u32);
        self.x_ref.clear();
        self.x_ref.extend_from_slice(x_new);
    }

    /// Calls `f(j, r)` for every particle j with |r| < radius, r = p − x_j (periodic
    /// image applied), around the point `p` lying in cell `cell`; `skip` is excluded.
    #[inline(always)]
    pub(crate) fn visit<F: FnMut(usize, D::V, f64, u8)>(
        &self,
        x: &[D::V],
        p: D::V,
        cell: [usize; 3],
        skip: usize,
        reach: f64,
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
                    let lo = self.start[c0] as usize;
                    let hi = self.start[c1 + 1] as usize;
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
                        let j = self.order[k] as usize;
                        if j == skip {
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

    /// Calls `f(j, r_ij, |r_ij|²)` for every neighbour j ≠ i of particle i.
    /// Uses the Verlet list when it is current, the cells otherwise.
    #[inline(always)]
    pub fn for_each_neighbour<F: FnMut(usize, D::V, f64)>(&self, x: &[D::V], i: usize, mut f: F) {
        let r2max = self.radius * self.radius;
        if self.list_valid {
            let xi = x[i];
            let (lo, hi) = (self.list_start[i] as usize, self.list_start[i + 1] as usize);
            if self.list_shift.is_empty() {
                for &j in &self.list[lo..hi] {
                    let j = j as usize;
                    let r = xi - x[j];
                    let r2 = r.norm2();
                    if r2 < r2max {
                        f(j, r, r2);
                    }
                }
            } else {
                for k in lo..hi {
                    let j = self.list[k] as usize;
                    let r = (xi - x[j]) - self.shifts[self.list_shift[k] as usize];
                    let r2 = r.norm2();
                    if r2 < r2max {
                        f(j, r, r2);
                    }
                }
            }
        } else {
            let c = self.cell_coords(i);
            self.visit(x, x[i], c, i, self.radius, |j, r, r2, _| f(j, r, r2));
        }
    }

    /// Calls `f(j, p − x_j, |p − x_j|²)` for every particle within the radius of point `p`.
    pub fn for_each_near<F: FnMut(usize, D::V, f64)>(&self, x: &[D::V], p: D::V, mut f: F) {
        let c = self.grid.coords(p, D::N);
        self.visit(x, p, c, usize::MAX, self.radius, |j, r, r2, _| f(j, r, r2));
    }

    /// Builds the Verlet list (neighbours within radius + skin) from the cells, in
    /// parallel; reuses its buffers. Call after [`CellList::build`] or
    /// [`CellList::reordered`] with the same positions.
    pub fn build_list(&mut self, x: &[D::V]) {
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
        let mut count = std::mem::take(&mut self.list_count);
        count.resize(n, 0);
        {
            let this = &*self;
            count
                .par_iter_mut()
                .enumerate()
                .with_min_len(256)
                .for_each(|(i, c)| {
                    let mut k = 0u32;
                    this.visit(x, x[i], this.cell_coords(i), i, reach, |_, _, _, _| k += 1);
                    *c = k;
                });
        }
        self.list_start.resize(n + 1, 0);
        let mut acc = 0u32;
        for i in 0..n {
            self.list_start[i] = acc;
            acc += count[i];
        }
        self.list_start[n] = acc;
        // Grow with headroom so that small changes of the neighbour count do not reallocate.
        let need = acc as usize;
        if need > self.list.capacity() {
            self.list.reserve(need + need / 4 - self.list.len());
        }
        self.list.resize(need, 0);
        if periodic {
            if need > self.list_shift.capacity() {
                self.list_shift
                    .reserve(need + need / 4 - self.list_shift.len());
            }
            self.list_shift.resize(need, 0);
        } else {
            self.list_shift.clear();
        }
        let mut list = std::mem::take(&mut self.list);
        let mut shift = std::mem::take(&mut self.list_shift);
        fill(self, x, reach, 0, n, &mut list, &mut shift);
        self.list = list;
        self.list_shift = shift;
        self.list_count = count;
        self.list_valid = true;
    }

    /// The Verlet-list entries of particle i (every particle within support plus
    /// skin at the last build), or `None` when the list is not current.
    pub fn list_entries(&self, i: usize) -> Option<&[u32]> {
        self.list_valid
            .then(|| &self.list[self.list_start[i] as usize..self.list_start[i + 1] as usize])
    }

    /// Entries in the Verlet list (0 when not built).
    pub fn list_len(&self) -> usize {
        if self.list_valid {
            self.list.len()
        } else {
            0
        }
    }

    #[inline(always)]
    fn cell_coords(&self, i: usize) -> [usize; 3] {
        let g = &self.grid;
        let c = self.cell_of[i] as usize;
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

/// Fills the Verlet list of particles lo..hi into `list` (and `shift` when periodic),
/// splitting the work recursively over rayon.
fn fill<D: Dim>(
    cl: &CellList<D>,
    x: &[D::V],
    reach: f64,
    lo: usize,
    hi: usize,
    list: &mut [u32],
    shift: &mut [u8],
) {
    if hi - lo <= 512 {
        let base = cl.list_start[lo] as usize;
        for i in lo..hi {
            let mut k = cl.list_start[i] as usize - base;
            cl.visit(x, x[i], cl.cell_coords(i), i, reach, |j, _, _, code| {
                list[k] = j as u32;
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
        || fill(cl, x, reach, lo, mid, l1, s1),
        || fill(cl, x, reach, mid, hi, l2, s2),
    );
}
