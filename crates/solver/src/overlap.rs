//! Fluid generated inside a wall: a fluid particle outside the inner box of a
//! `Tank` but within its wall layers, or closer than Δx/2 to any wall particle,
//! is an input error named by its block and its wall, before the run starts
//! (such a setup fails later as particles lost through the walls or pushed out
//! of the density band, with no hint of the cause). Obstacles (`Block`, `Disc`)
//! cut the fluid inside them out when it is generated, and their particles sit
//! Δx/2 inside their faces, so next to them the distance test finds nothing by
//! construction; it guards against every other way of generating the two too
//! close.

use crate::setup::ParticleSet;
use sph_core::{Dim, Kind, Vector};
use sph_scene::{Scene, Wall};
use std::collections::HashMap;

/// Checks the generated particles `set` of `scene` (with the wall layers
/// `layers` thick); `Err` names the first overlapping (block, wall) pair.
pub fn check<D: Dim>(scene: &Scene, set: &ParticleSet<D>, layers: f64) -> Result<(), String> {
    let dx = scene.dx;
    let cell = |x: D::V| -> [i64; 3] {
        let mut c = [0; 3];
        for (a, v) in c.iter_mut().enumerate().take(D::N) {
            *v = (x.get(a) / dx).floor() as i64;
        }
        c
    };
    let mut walls: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    for i in (0..set.len()).filter(|&i| set.kind[i] == Kind::Wall) {
        walls.entry(cell(set.state.x[i])).or_default().push(i);
    }
    let reach: i64 = 1;
    let span = |a: usize| if a < D::N { -reach..=reach } else { 0..=0 };
    // (block, wall) -> (count, first position).
    let mut found: Vec<((usize, usize), usize, D::V)> = Vec::new();
    let mut note = |block: usize, wall: usize, x: D::V| match found
        .iter_mut()
        .find(|f| f.0 == (block, wall))
    {
        Some(f) => f.1 += 1,
        None => found.push(((block, wall), 1, x)),
    };
    for i in (0..set.len()).filter(|&i| set.kind[i] == Kind::Fluid) {
        let x = set.state.x[i];
        let block = set.origin.get(i).copied().unwrap_or(0);
        let inside_tank = scene.walls.iter().position(|w| match w {
            Wall::Tank { min, max, open_top } => {
                let inner = (0..D::N).all(|a| x.get(a) >= min[a] && x.get(a) <= max[a]);
                let outer = (0..D::N).all(|a| {
                    let top = if a == D::N - 1 && *open_top {
                        max[a]
                    } else {
                        max[a] + layers
                    };
                    x.get(a) >= min[a] - layers && x.get(a) <= top
                });
                outer && !inner
            }
            _ => false,
        });
        if let Some(w) = inside_tank {
            note(block, w, x);
            continue;
        }
        let c = cell(x);
        'near: for di in span(0) {
            for dj in span(1) {
                for dk in span(2) {
                    let Some(list) = walls.get(&[c[0] + di, c[1] + dj, c[2] + dk]) else {
                        continue;
                    };
                    for &j in list {
                        if (set.state.x[j] - x).norm2() < 0.25 * dx * dx * (1.0 - 1e-9) {
                            note(block, set.origin.get(j).copied().unwrap_or(0), x);
                            break 'near;
                        }
                    }
                }
            }
        }
    }
    let Some(&((block, wall), n, x)) = found.first() else {
        return Ok(());
    };
    let at: Vec<String> = (0..D::N).map(|a| format!("{:.6}", x.get(a))).collect();
    let kind = |w: &Wall| match w {
        Wall::Tank { .. } => "Tank",
        Wall::Block { .. } => "Block",
        Wall::Disc { .. } => "Disc",
    };
    Err(format!(
        "blocks[{block}] overlaps walls[{wall}] ({}): {n} fluid particles lie inside the wall or within Δx/2 of its particles (the first at [{}]); keep the fluid inside the wall's inner faces",
        kind(&scene.walls[wall]),
        at.join(", ")
    ))
}
