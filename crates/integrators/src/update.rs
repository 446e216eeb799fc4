//! The one state-update loop shared by every integrator.

use sph_core::state::StateSliceMut;
use sph_core::{Dim, Eos, EquationOfState, Evolved, Parts, Rates, State};
use std::ops::{Add, Mul};

/// Writes `state = base + dt · rate(i)` for every advanced particle, in parallel,
/// with the pressure closure of `parts.closure` applied. Positions are left
/// unchanged when `move_x` is false; scalar fields change only when flagged in
/// `parts.evolved`.
pub fn apply<D: Dim, F>(parts: Parts<'_, D>, base: &State<D>, dt: f64, move_x: bool, rate: F)
where
    F: Fn(usize) -> Rates<D> + Sync,
{
    let (ev, adv, closure) = (parts.evolved, parts.advance, parts.closure);
    let b = Base {
        x: &base.x,
        u: &base.u,
        rho: &base.rho,
        p: &base.p,
        m: &base.m,
    };
    parts.state.for_each_chunk(&|o, mut s| {
        for k in 0..s.x.len() {
            let i = o + k;
            if adv[i] {
                advance(&mut s, k, &b, i, &rate(i), dt, move_x, ev, closure.as_ref());
            }
        }
    });
}

/// [`apply`] from the current state, which is first copied into `start` (the
/// start-of-step snapshot, as [`State::snapshot_from`] takes it) chunk by chunk in
/// the same sweep: `start = state`, then `state = start + dt · rate(i)`, positions
/// moved.
pub fn apply_from_start<D: Dim, F>(parts: Parts<'_, D>, start: &mut State<D>, dt: f64, rate: F)
where
    F: Fn(usize) -> Rates<D> + Sync,
{
    let (ev, adv, closure) = (parts.evolved, parts.advance, parts.closure);
    parts
        .state
        .for_each_chunk_with_snapshot(start, ev, &|o, mut s, w| {
            w.x.copy_from_slice(s.x);
            w.u.copy_from_slice(s.u);
            for (w, s, on) in [
                (&mut *w.rho, &*s.rho, ev.rho),
                (w.p, s.p, ev.p),
                (w.m, s.m, ev.m),
            ] {
                if on {
                    w.copy_from_slice(s);
                }
            }
            let b = Base {
                x: w.x,
                u: w.u,
                rho: w.rho,
                p: w.p,
                m: w.m,
            };
            for k in 0..s.x.len() {
                let i = o + k;
                if adv[i] {
                    advance(&mut s, k, &b, k, &rate(i), dt, true, ev, closure.as_ref());
                }
            }
        });
}

/// The start-of-step fields an update reads (a field outside the evolved ones
/// may be empty: it is not read).
struct Base<'a, D: Dim> {
    x: &'a [D::V],
    u: &'a [D::V],
    rho: &'a [f64],
    p: &'a [f64],
    m: &'a [f64],
}

/// Writes particle `k` of the chunk `s` from entry `bi` of `b`: `b + dt · r` in
/// u, the evolved scalars and (when `move_x`) x, then p = p(ρ) when a closure is
/// given.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn advance<D: Dim>(
    s: &mut StateSliceMut<'_, D>,
    k: usize,
    b: &Base<'_, D>,
    bi: usize,
    r: &Rates<D>,
    dt: f64,
    move_x: bool,
    ev: Evolved,
    closure: Option<&Eos>,
) {
    if move_x {
        s.x[k] = b.x[bi] + r.dx * dt;
    }
    s.u[k] = b.u[bi] + r.du * dt;
    if ev.rho {
        s.rho[k] = b.rho[bi] + r.drho * dt;
    }
    if ev.p {
        s.p[k] = b.p[bi] + r.dp * dt;
    }
    if ev.m {
        s.m[k] = b.m[bi] + r.dm * dt;
    }
    if let Some(eos) = closure {
        s.p[k] = eos.pressure(s.rho[k]);
    }
}

/// `acc += dt · rate(i)` for every advanced particle, in place, on a state that
/// holds positions, velocities and the evolved scalars only (as
/// [`State::snapshot_from`] makes it). RK4 builds its final combination in it.
pub fn accumulate<D: Dim, F>(acc: &mut State<D>, adv: &[bool], ev: Evolved, dt: f64, rate: F)
where
    F: Fn(usize) -> Rates<D> + Sync,
{
    fn axpy<T, G>(v: &mut [T], adv: &[bool], dt: f64, f: G)
    where
        T: Copy + Send + Add<Output = T> + Mul<f64, Output = T>,
        G: Fn(usize) -> T + Sync,
    {
        sph_core::par::for_each_chunk(v, 1024, &|o, chunk| {
            for (k, x) in chunk.iter_mut().enumerate() {
                if adv[o + k] {
                    *x = *x + f(o + k) * dt;
                }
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
