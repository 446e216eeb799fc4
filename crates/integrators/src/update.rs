//! The one state-update loop shared by every integrator.

use rayon::prelude::*;
use sph_core::{Dim, Parts, Rates, State};

/// Writes `state = base + dt · rate(i)` for every advanced particle, in parallel.
/// Positions are left unchanged when `move_x` is false; scalar fields change only
/// when flagged in `parts.evolved`.
pub(crate) fn apply<D: Dim, F>(parts: Parts<'_, D>, base: &State<D>, dt: f64, move_x: bool, rate: F)
where
    F: Fn(usize) -> Rates<D> + Sync,
{
    let ev = parts.evolved;
    let adv = parts.advance;
    parts.state.par_chunks_mut().for_each(|(o, s)| {
        for k in 0..s.x.len() {
            let i = o + k;
            if !adv[i] {
                continue;
            }
            let r = rate(i);
            if move_x {
                s.x[k] = base.x[i] + r.dx * dt;
            }
            s.u[k] = base.u[i] + r.du * dt;
            if ev.rho {
                s.rho[k] = base.rho[i] + r.drho * dt;
            }
            if ev.p {
                s.p[k] = base.p[i] + r.dp * dt;
            }
            if ev.m {
                s.m[k] = base.m[i] + r.dm * dt;
            }
        }
    });
}
