//! The one state-update loop shared by every integrator.

use rayon::prelude::*;
use sph_core::{Dim, Evolved, Parts, Rates, State};
use std::ops::{Add, Mul};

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

/// `acc += dt · rate(i)` for every advanced particle, in place, on a state that
/// holds positions, velocities and the evolved scalars only (as
/// [`State::snapshot_from`] makes it). RK4 builds its final combination in it.
pub(crate) fn accumulate<D: Dim, F>(acc: &mut State<D>, adv: &[bool], ev: Evolved, dt: f64, rate: F)
where
    F: Fn(usize) -> Rates<D> + Sync,
{
    fn axpy<T, G>(v: &mut [T], adv: &[bool], dt: f64, f: G)
    where
        T: Copy + Send + Add<Output = T> + Mul<f64, Output = T>,
        G: Fn(usize) -> T + Sync,
    {
        v.par_iter_mut()
            .enumerate()
            .with_min_len(1024)
            .for_each(|(i, x)| {
                if adv[i] {
                    *x = *x + f(i) * dt;
                }
            });
    }
    axpy(&mut acc.x, adv, dt, |i| rate(i).dx);
    axpy(&mut acc.u, adv, dt, |i| rate(i).du);
    if ev.rho {
        axpy(&mut acc.rho, adv, dt, |i| rate(i).drho);
    }
    if ev.p {
        axpy(&mut acc.p, adv, dt, |i| rate(i).dp);
    }
    if ev.m {
        axpy(&mut acc.m, adv, dt, |i| rate(i).dm);
    }
}
