//! Lost particles: fluid particles that leave the domain through an open side.
//!
//! A splash thrown over the top of a tank wall, or a droplet that leaves through
//! the open top of the domain, is not a failure of the scheme: like every
//! free-surface code, the run takes such a particle out and counts it (its mass
//! and mechanical energy are kept in [`Lost`] so that conservation can still be
//! checked). A particle that leaves the domain *through a wall* is a failure of
//! the wall boundary and stops the run as unstable.
//!
//! Which of the two: from the exit point, look back into the domain along the
//! inward normal of the face the particle crossed, and take the first particle
//! within one kernel support of that line. A wall particle means the particle
//! came through that wall; a fluid particle, or nothing, means it left the fluid
//! through an open side. (A particle leaving the top over a dry stretch of floor
//! finds the floor first and is counted as a failure: the test errs on the side
//! of stopping.) A run that loses more than [`MAX_LOST_FRACTION`] of its fluid
//! particles is stopped as unstable.

use crate::simulation::Simulation;
use rayon::prelude::*;
use sph_core::{Dim, Kind, Shaped, Vector};
use sph_kernels::Kernel;

/// Fraction of the initial fluid particles a run may lose before it is stopped
/// as unstable.
pub const MAX_LOST_FRACTION: f64 = 0.01;

/// What the lost particles took out of the run, cumulative.
#[derive(Copy, Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct Lost {
    /// Fluid particles taken out.
    pub particles: usize,
    /// Their mass.
    pub mass: f64,
    /// Their mechanical energy when taken out: ½ m |u|² plus the potential of
    /// the body forces.
    pub energy: f64,
    /// Simulated time of the first loss.
    pub first_time: Option<f64>,
}

impl Lost {
    /// Whether `more` further losses take the run past [`MAX_LOST_FRACTION`] of
    /// its `fluid` initial fluid particles (at least one loss is always allowed).
    pub fn too_many(&self, more: usize, fluid: usize) -> bool {
        let limit = ((fluid as f64 * MAX_LOST_FRACTION) as usize).max(1);
        self.particles + more > limit
    }
}

/// For fluid particle `i`, found outside the domain: the wall particle it came
/// through (the first particle on the inward line from its position, see the
/// module docs), or `None` when it left through an open side.
pub fn exit_wall<D: Dim, K: Kernel, T: Shaped<D>>(
    sim: &Simulation<D, K, T>,
    i: usize,
) -> Option<usize> {
    let g = &sim.cells.grid;
    let x = sim.state.x[i];
    // The face crossed: the axis with the largest excess, and the inward sign.
    let mut face: Option<(usize, f64, f64)> = None;
    for a in 0..D::N {
        if g.periodic[a] {
            continue;
        }
        let (v, lo) = (x.get(a), g.origin[a]);
        let hi = lo + g.len[a];
        let (excess, inward) = if v < lo {
            (lo - v, 1.0)
        } else if v > hi {
            (v - hi, -1.0)
        } else {
            continue;
        };
        if face.is_none_or(|(_, e, _)| excess > e) {
            face = Some((a, excess, inward));
        }
    }
    let (a, _, inward) = face?;
    let r2 = sim.cells.radius * sim.cells.radius;
    let s = &sim.state;
    let first = (0..s.len())
        .into_par_iter()
        .with_min_len(4096)
        .filter(|&j| j != i)
        .filter_map(|j| {
            let d = s.x[j] - x;
            let along = inward * d.get(a);
            if along <= 0.0 || d.norm2() - along * along >= r2 {
                return None;
            }
            Some((along, j))
        })
        .min_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)))?;
    (sim.kind[first.1] == Kind::Wall).then_some(first.1)
}
