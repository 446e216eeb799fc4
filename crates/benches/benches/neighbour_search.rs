//! Neighbour search on a jittered 2D lattice of 150 × 150 particles with the
//! dam-break resolution (h = 1.414 Δx, support 2h, skin 0.3 of
//! the support, as the solver sets it): binning by cell,
//! the Verlet-list build (full, and half: each pair once, as the fused pass of a
//! fluid-only set visits it), and one sweep over the list.
//!
//! `cargo bench -p sph-benches --bench neighbour_search`

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use glam::DVec2;
use sph_core::D2;
use sph_neighbours::{CellList, Grid};

const SIDE: usize = 150;
const DX: f64 = 0.01;

/// A cell-ordered lattice, each point moved by up to 0.2 Δx (deterministic).
fn setup() -> (CellList<D2>, Vec<DVec2>) {
    let h = 1.414 * DX;
    let radius = 2.0 * h;
    let skin = 0.3 * radius;
    let len = SIDE as f64 * DX;
    let grid = Grid::new(2, [0.0; 3], [len, len, 0.0], [false; 3], radius + skin).unwrap();
    let mut seed = 12345u64;
    let mut jitter = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.4 * DX
    };
    let mut x: Vec<DVec2> = (0..SIDE * SIDE)
        .map(|k| {
            let (i, j) = (k % SIDE, k / SIDE);
            DVec2::new(
                (i as f64 + 0.5) * DX + jitter(),
                (j as f64 + 0.5) * DX + jitter(),
            )
        })
        .collect();
    let mut cells = CellList::<D2>::new(grid, radius, skin);
    cells.build(&x);
    x = cells.order().iter().map(|&k| x[k as usize]).collect();
    cells.reordered(&x);
    cells.build_list(&x);
    (cells, x)
}

fn neighbour_search(c: &mut Criterion) {
    let (mut cells, x) = setup();
    let mut g = c.benchmark_group("neighbour_search");
    g.throughput(Throughput::Elements(x.len() as u64));
    g.bench_function("bin_by_cell", |b| b.iter(|| cells.build(black_box(&x))));
    g.bench_function("verlet_list", |b| {
        b.iter(|| cells.build_list(black_box(&x)))
    });
    g.bench_function("verlet_half_list", |b| {
        b.iter(|| cells.build_half_list(black_box(&x), |_| true, |i, j| j > i))
    });
    cells.build_list(&x);
    g.bench_function("list_sweep", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for i in 0..x.len() {
                cells.for_each_neighbour(&x, i, |_, _, r2| s += r2);
            }
            s
        })
    });
    g.finish();
}

criterion_group!(benches, neighbour_search);
criterion_main!(benches);
