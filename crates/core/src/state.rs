//! Struct-of-arrays particle state and per-particle time derivatives.
//!
//! [`State`] holds the integrated fields (position, velocity, density,
//! pressure, mass); [`Rates`] holds their time derivatives for one particle.
//! Which of density, pressure and mass are integrated is given by
//! [`Evolved`]: a scheme that evolves pressure (EDAC) or mass (δ-ALE) sets the
//! flag and the integrators treat the field like any other, with no special case.

use crate::dim::{Dim, Vector};
use rayon::prelude::*;

/// Particle kinds.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[repr(u8)]
pub enum Kind {
    /// A fluid particle: integrated in time.
    Fluid = 0,
    /// A solid wall particle: pressure and velocity extrapolated from the fluid.
    Wall = 1,
}

/// Which scalar fields besides position and velocity the integrator advances.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default, serde::Serialize)]
pub struct Evolved {
    /// Density ρ (the continuity equation).
    pub rho: bool,
    /// Pressure p (EDAC-type schemes).
    pub p: bool,
    /// Mass m (ALE schemes with mass exchange).
    pub m: bool,
}

/// Time derivatives of one particle.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Rates<D: Dim> {
    /// dx/dt (the advection velocity, u + δu).
    pub dx: D::V,
    /// du/dt.
    pub du: D::V,
    /// dρ/dt.
    pub drho: f64,
    /// dp/dt.
    pub dp: f64,
    /// dm/dt.
    pub dm: f64,
}

impl<D: Dim> Rates<D> {
    /// All-zero rates.
    pub const ZERO: Self = Rates {
        dx: D::V::ZERO,
        du: D::V::ZERO,
        drho: 0.0,
        dp: 0.0,
        dm: 0.0,
    };

    /// `self + s * o`, field by field.
    #[inline(always)]
    pub fn add_scaled(&self, o: &Self, s: f64) -> Self {
        Rates {
            dx: self.dx + o.dx * s,
            du: self.du + o.du * s,
            drho: self.drho + o.drho * s,
            dp: self.dp + o.dp * s,
            dm: self.dm + o.dm * s,
        }
    }
}

/// The integrated particle fields, one array per field.
#[derive(Clone, Debug, Default)]
pub struct State<D: Dim> {
    /// Positions.
    pub x: Vec<D::V>,
    /// Velocities.
    pub u: Vec<D::V>,
    /// Densities.
    pub rho: Vec<f64>,
    /// Pressures.
    pub p: Vec<f64>,
    /// Masses.
    pub m: Vec<f64>,
}

/// The per-chunk function of [`State::for_each_chunk_with_snapshot`]: first
/// index, the chunk of the state, the same chunk of the snapshot.
pub type SnapshotChunk<'f, D> =
    dyn Fn(usize, StateSliceMut<'_, D>, StateSliceMut<'_, D>) + Sync + 'f;

/// Mutable view of a contiguous range of a [`State`].
pub struct StateSliceMut<'a, D: Dim> {
    /// Positions.
    pub x: &'a mut [D::V],
    /// Velocities.
    pub u: &'a mut [D::V],
    /// Densities.
    pub rho: &'a mut [f64],
    /// Pressures.
    pub p: &'a mut [f64],
    /// Masses.
    pub m: &'a mut [f64],
}

/// Particles per parallel work item in state updates.
pub const CHUNK: usize = 1024;

impl<D: Dim> State<D> {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Appends one particle.
    pub fn push(&mut self, x: D::V, u: D::V, rho: f64, p: f64, m: f64) {
        self.x.push(x);
        self.u.push(u);
        self.rho.push(rho);
        self.p.push(p);
        self.m.push(m);
    }

    /// `f(first index, view)` for each chunk of [`CHUNK`] particles, in
    /// parallel; `f` is called through a pointer, once per chunk (see
    /// [`crate::par`]).
    pub fn for_each_chunk(&mut self, f: &(dyn Fn(usize, StateSliceMut<'_, D>) + Sync)) {
        self.par_chunks_mut().for_each(|(o, s)| f(o, s));
    }

    /// Parallel iterator over chunks of [`CHUNK`] particles: (first index, view).
    pub fn par_chunks_mut(
        &mut self,
    ) -> impl IndexedParallelIterator<Item = (usize, StateSliceMut<'_, D>)> {
        self.x
            .par_chunks_mut(CHUNK)
            .zip(self.u.par_chunks_mut(CHUNK))
            .zip(self.rho.par_chunks_mut(CHUNK))
            .zip(self.p.par_chunks_mut(CHUNK))
            .zip(self.m.par_chunks_mut(CHUNK))
            .enumerate()
            .map(|(c, ((((x, u), rho), p), m))| (c * CHUNK, StateSliceMut { x, u, rho, p, m }))
    }

    /// Makes `self` the start-of-step copy of `o` that a multi-stage integrator
    /// needs: positions, velocities and the scalar fields in `ev`; a field outside
    /// `ev` is left empty (a step does not change it). Allocates only when a
    /// field grows.
    pub fn snapshot_from(&mut self, o: &State<D>, ev: Evolved) {
        fn put<T: Copy>(dst: &mut Vec<T>, src: &[T], on: bool) {
            dst.clear();
            if on {
                dst.extend_from_slice(src);
            }
        }
        put(&mut self.x, &o.x, true);
        put(&mut self.u, &o.u, true);
        put(&mut self.rho, &o.rho, ev.rho);
        put(&mut self.p, &o.p, ev.p);
        put(&mut self.m, &o.m, ev.m);
    }

    /// Runs `f` in parallel on each chunk of [`CHUNK`] particles of `self`
    /// beside the same chunk of `snap`, which is sized first as a snapshot with
    /// the evolved fields `ev` (as [`State::snapshot_from`] leaves it: x, u and
    /// the fields of `ev` as long as `self`, the others empty; a field of `snap`
    /// outside `ev` reaches `f` as an empty slice). `f(first index, chunk of self,
    /// chunk of snap)` is to write the whole snapshot chunk: an integrator takes
    /// its start-of-step snapshot in the sweep that advances the state, instead of
    /// a copy before it. Allocates only when a field grows.
    /// `f` is called through a pointer, once per chunk (see [`crate::par`]).
    pub fn for_each_chunk_with_snapshot(
        &mut self,
        snap: &mut State<D>,
        ev: Evolved,
        f: &SnapshotChunk<'_, D>,
    ) {
        let n = self.len();
        let chunks = n.div_ceil(CHUNK);
        // A field outside `ev` holds one placeholder per chunk during the sweep
        // (chunks of one), so that every field yields one slice per chunk.
        fn size<T: Copy>(v: &mut Vec<T>, on: bool, n: usize, chunks: usize, zero: T) -> usize {
            v.resize(if on { n } else { chunks }, zero);
            if on {
                CHUNK
            } else {
                1
            }
        }
        let z = D::V::ZERO;
        size(&mut snap.x, true, n, chunks, z);
        size(&mut snap.u, true, n, chunks, z);
        let c_rho = size(&mut snap.rho, ev.rho, n, chunks, 0.0);
        let c_p = size(&mut snap.p, ev.p, n, chunks, 0.0);
        let c_m = size(&mut snap.m, ev.m, n, chunks, 0.0);
        fn on(v: &mut [f64], on: bool) -> &mut [f64] {
            if on {
                v
            } else {
                &mut v[..0]
            }
        }
        self.par_chunks_mut()
            .zip(
                snap.x
                    .par_chunks_mut(CHUNK)
                    .zip(snap.u.par_chunks_mut(CHUNK))
                    .zip(snap.rho.par_chunks_mut(c_rho))
                    .zip(snap.p.par_chunks_mut(c_p))
                    .zip(snap.m.par_chunks_mut(c_m)),
            )
            .for_each(|((o, s), ((((x, u), rho), p), m))| {
                let w = StateSliceMut {
                    x,
                    u,
                    rho: on(rho, ev.rho),
                    p: on(p, ev.p),
                    m: on(m, ev.m),
                };
                f(o, s, w)
            });
        for (v, on) in [
            (&mut snap.rho, ev.rho),
            (&mut snap.p, ev.p),
            (&mut snap.m, ev.m),
        ] {
            if !on {
                v.clear();
            }
        }
    }

    /// Writes a snapshot taken by [`State::snapshot_from`] with the same `ev` back
    /// (the fields outside `ev` keep their values).
    pub fn restore_from(&mut self, snap: &State<D>, ev: Evolved) {
        self.x.copy_from_slice(&snap.x);
        self.u.copy_from_slice(&snap.u);
        if ev.rho {
            self.rho.copy_from_slice(&snap.rho);
        }
        if ev.p {
            self.p.copy_from_slice(&snap.p);
        }
        if ev.m {
            self.m.copy_from_slice(&snap.m);
        }
    }

    /// Keeps the particles whose `keep` entry is true, in order.
    pub fn retain(&mut self, keep: &[bool]) {
        retain_mask(&mut self.x, keep);
        retain_mask(&mut self.u, keep);
        retain_mask(&mut self.rho, keep);
        retain_mask(&mut self.p, keep);
        retain_mask(&mut self.m, keep);
    }

    /// Applies the permutation `order` (new index k holds old particle `order[k]`)
    /// in place (see [`permute_in_place`]); `done` is its reusable bit set.
    pub fn permute(&mut self, order: &[u32], done: &mut Vec<u64>) {
        permute_in_place(&mut self.x, order, done);
        permute_in_place(&mut self.u, order, done);
        permute_in_place(&mut self.rho, order, done);
        permute_in_place(&mut self.p, order, done);
        permute_in_place(&mut self.m, order, done);
    }
}

/// Keeps the elements of `v` whose `keep` entry is true, in order. An empty `v`
/// (a field no term asked for) stays empty.
pub fn retain_mask<T>(v: &mut Vec<T>, keep: &[bool]) {
    if v.is_empty() {
        return;
    }
    assert_eq!(v.len(), keep.len(), "mask of another length");
    let mut k = 0;
    v.retain(|_| {
        k += 1;
        keep[k - 1]
    });
}

/// Applies `order` (new index k holds old element `order[k]`) to `v` in place by
/// following the permutation's cycles: no copy of the array, one bit per element
/// in `done` (reused, so that no allocation happens once it has the right size).
/// Serial; cheap for the near-identity orders of a cell re-sort, whose cycles are
/// short and local.
pub fn permute_in_place<T: Copy>(v: &mut [T], order: &[u32], done: &mut Vec<u64>) {
    let n = v.len();
    assert_eq!(order.len(), n, "permutation of another length");
    done.clear();
    done.resize(n.div_ceil(64), 0);
    for start in 0..n {
        if (done[start / 64] >> (start % 64)) & 1 == 1 {
            continue;
        }
        let first = v[start];
        let mut k = start;
        loop {
            done[k / 64] |= 1 << (k % 64);
            let src = order[k] as usize;
            if src == start {
                v[k] = first;
                break;
            }
            // v[src] is still the old value: the cycle writes k before src.
            v[k] = v[src];
            k = src;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dim::D2;
    use glam::DVec2;

    #[test]
    fn retain_keeps_the_marked_particles_in_order() {
        let mut s = State::<D2>::default();
        for i in 0..5 {
            s.push(DVec2::splat(i as f64), DVec2::X, i as f64, 0.0, 1.0);
        }
        s.retain(&[true, false, true, true, false]);
        assert_eq!(s.len(), 3);
        assert_eq!(s.rho, vec![0.0, 2.0, 3.0]);
        assert_eq!(s.x[2], DVec2::splat(3.0));
        let mut empty: Vec<f64> = Vec::new();
        retain_mask(&mut empty, &[true, false]);
        assert!(empty.is_empty());
    }

    #[test]
    fn permutation_moves_every_field() {
        let mut s = State::<D2>::default();
        for i in 0..3000 {
            s.push(
                DVec2::splat(i as f64),
                DVec2::X * i as f64,
                i as f64,
                2.0 * i as f64,
                3.0,
            );
        }
        let order: Vec<u32> = (0..3000u32).rev().collect();
        let mut done = Vec::new();
        s.permute(&order, &mut done);
        assert_eq!(s.x[0], DVec2::splat(2999.0));
        assert_eq!(s.u[1], DVec2::X * 2998.0);
        assert_eq!((s.rho[2], s.p[2]), (2997.0, 2.0 * 2997.0));
    }

    proptest::proptest! {
        /// In-place cycle following gives the gather new[k] = old[order[k]] for any
        /// permutation, including near-identity ones with long and short cycles.
        #[test]
        fn in_place_permutation_is_the_gather(
            keys in proptest::collection::vec(0u32..1000, 1..400),
        ) {
            // A permutation: the indices sorted by random keys (ties by index).
            let mut order: Vec<u32> = (0..keys.len() as u32).collect();
            order.sort_by_key(|&k| (keys[k as usize], k));
            let old: Vec<u64> = (0..keys.len() as u64).map(|k| 7 * k + 3).collect();
            let want: Vec<u64> = order.iter().map(|&j| old[j as usize]).collect();
            let mut v = old.clone();
            let mut done = vec![u64::MAX; 3];
            permute_in_place(&mut v, &order, &mut done);
            proptest::prop_assert_eq!(v, want);
        }
    }
}
