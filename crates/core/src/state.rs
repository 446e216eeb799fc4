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

    /// Copies every field from `o` (same length), without allocating.
    pub fn copy_from(&mut self, o: &State<D>) {
        self.x.copy_from_slice(&o.x);
        self.u.copy_from_slice(&o.u);
        self.rho.copy_from_slice(&o.rho);
        self.p.copy_from_slice(&o.p);
        self.m.copy_from_slice(&o.m);
    }

    /// Resizes to match `o` and copies it (allocates only when the size changes).
    pub fn clone_from_state(&mut self, o: &State<D>) {
        if self.len() != o.len() {
            *self = o.clone();
        } else {
            self.copy_from(o);
        }
    }

    /// Applies the permutation `order` (new index k holds old particle `order[k]`),
    /// using `scratch` as buffer so that no allocation happens once it has the right size.
    pub fn permute(&mut self, order: &[u32], scratch: &mut State<D>) {
        scratch.clone_from_state(self);
        self.par_chunks_mut().for_each(|(o, s)| {
            for k in 0..s.x.len() {
                let j = order[o + k] as usize;
                s.x[k] = scratch.x[j];
                s.u[k] = scratch.u[j];
                s.rho[k] = scratch.rho[j];
                s.p[k] = scratch.p[j];
                s.m[k] = scratch.m[j];
            }
        });
    }
}

/// Applies `order` to any per-particle array, through `scratch`.
pub fn permute_vec<T: Copy + Send + Sync>(v: &mut [T], order: &[u32], scratch: &mut Vec<T>) {
    scratch.clear();
    scratch.extend_from_slice(v);
    v.par_iter_mut()
        .zip(order.par_iter())
        .for_each(|(dst, &j)| *dst = scratch[j as usize]);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dim::D2;
    use glam::DVec2;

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
        let mut scratch = State::default();
        s.permute(&order, &mut scratch);
        assert_eq!(s.x[0], DVec2::splat(2999.0));
        assert_eq!(s.u[1], DVec2::X * 2998.0);
        assert_eq!((s.rho[2], s.p[2]), (2997.0, 2.0 * 2997.0));
    }
}
