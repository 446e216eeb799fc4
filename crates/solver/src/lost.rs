//! Lost particles: fluid particles that leave the domain through an open side,
//! and spray particles that leave the density band.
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
//! within 0.75 Δx of that line. A wall particle means the particle came through
//! that wall; a fluid particle, or nothing, means it left the fluid through an
//! open side. A line through a wall's body passes within Δx/2 of one of its rows
//! in 2D and within Δx/√2 of one of its lattice lines in 3D, so a particle that
//! crossed the wall layers always finds one. A splash that clears the top of a
//! wall, flying above its last row by more than 0.75 Δx, finds none and is lost
//! spray. (With a whole kernel support as the line's reach, such a splash found
//! the wall's top particles and stopped the dam break with `delta-ale` at
//! t = 1.96 s as a failure.) A particle leaving the top over a dry stretch of
//! floor finds the floor first and is counted as a failure: the test errs on the
//! side of stopping.
//!
//! A fluid particle whose density leaves the band ρ0(1 ± b) stops the run as
//! unstable, unless it is *spray*: its kernel support holds fewer particles
//! (itself included, fluid and wall) than a fraction (the scene's
//! `stability.spray_fraction`, 0.25 by default) of a full support, the
//! support's volume over Δx^d (25 in 2D and 95 in 3D for a support of 2.83 Δx).
//! In 2D a quarter of a full support is about six particles: a small droplet
//! or a filament one particle thick, thrown off the bulk. Such a cluster
//! carries no resolved flow, and its few particles can pair up and compress
//! one another far out of the band (a six-particle droplet of the Buchner dam
//! break reached 1.37 ρ0 in 5 ms); it is taken out and counted, as codes that
//! exclude particles out of a density range do (DualSPHysics' `RhopOut`), but
//! only where the support is that sparse: a particle of the bulk or of the
//! resolved free surface out of the band is a blow-up and stops the run.
//! A run that loses more than [`MAX_LOST_FRACTION`] of its fluid particles, by
//! either way, is stopped as unstable.

use crate::simulation::Simulation;
use rayon::prelude::*;
use sph_core::{Dim, Kind, Shaped, Vector};
use sph_kernels::Kernel;

/// Fraction of the initial fluid particles a run may lose before it is stopped
/// as unstable.
pub const MAX_LOST_FRACTION: f64 = 0.01;

/// The reach of the inward line of an exit, in particle spacings (see the module
/// docs): above Δx/√2, the farthest a line through a wall's body can pass from
/// its lattice lines, and below Δx.
pub const EXIT_LINE_REACH: f64 = 0.75;

/// What the lost particles took out of the run, cumulative.
#[derive(Copy, Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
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
    /// How many of `particles` were spray taken out of the density band (the
    /// rest left through open sides).
    pub out_of_band: usize,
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
/// through (the first particle within [`EXIT_LINE_REACH`] · `dx` of the inward
/// line from its position, see the module docs), or `None` when it left through
/// an open side.
pub fn exit_wall<D: Dim, K: Kernel, T: Shaped<D>>(
    sim: &Simulation<D, K, T>,
    i: usize,
    dx: f64,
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
    let reach = EXIT_LINE_REACH * dx;
    let r2 = reach * reach;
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

/// The number of particles of a full kernel support: ω_d r^d / Δx^d (πr² in 2D,
/// 4πr³/3 in 3D) for a support radius r and spacing Δx.
pub fn full_support(dim: usize, radius: f64, dx: f64) -> f64 {
    let q = radius / dx;
    if dim == 3 {
        4.0 / 3.0 * std::f64::consts::PI * q * q * q
    } else {
        std::f64::consts::PI * q * q
    }
}

/// The particles within one kernel support of particle `i` (distance below the
/// support radius, periodic images included), `i` itself, fluid and wall. It
/// runs only for a particle found out of the density band.
pub fn support_count<D: Dim, K: Kernel, T: Shaped<D>>(
    sim: &Simulation<D, K, T>,
    i: usize,
) -> usize {
    let mut n = 0;
    sim.cells
        .for_each_near(&sim.state.x, sim.state.x[i], |_, _, _| n += 1);
    n
}
