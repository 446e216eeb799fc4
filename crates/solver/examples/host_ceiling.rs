//! The two-thread efficiency this host gives loops of the solver's shapes, with
//! no SPH in them: what `sph bench`'s efficiency can be held against.
//!
//! Each loop runs `loops` times per step over `n` items in rayon chunks of 256,
//! so that the two threads balance by stealing and no part waits on a plan:
//!
//! * `chain`: one dependent multiply–add chain per item (latency-bound compute);
//! * `independent`: eight independent chains per item (throughput-bound compute);
//! * `sqrt`: eight independent chains through a square root (the divider's unit);
//! * `gather`: per item, 21 neighbours within three rows of 90 items, six of 36
//!   per-item arrays read for each (about 290 B per item, as the particle set of
//!   the dam break), one division per neighbour, written to the item only;
//! * `gather-nodiv`: the same gather with the division replaced by a product.
//!
//! `cargo run --release -p sph-solver --example host_ceiling -- [N] [STEPS] [ROUNDS]`
//! (defaults 11 000 items, 60 steps, 8 rounds; the 1- and 2-thread timings of a
//! round run next to each other, every other round in reverse order, and the
//! medians of the rounds are compared, as `sph bench --rounds` does).

use rayon::prelude::*;
use std::time::Instant;

/// Per-item arrays of the gather loops.
const ARRAYS: usize = 36;
/// Items per row of the gather's neighbourhood (a row of cells of the dam break).
const ROW: isize = 90;
/// Loops per step, about the parallel loops of a one-evaluation step.
const LOOPS: usize = 12;

#[derive(Copy, Clone, Debug)]
enum Shape {
    Chain,
    Independent,
    Sqrt,
    Gather { divide: bool },
}

impl Shape {
    fn name(self) -> &'static str {
        match self {
            Shape::Chain => "chain",
            Shape::Independent => "independent",
            Shape::Sqrt => "sqrt",
            Shape::Gather { divide: true } => "gather",
            Shape::Gather { divide: false } => "gather-nodiv",
        }
    }
}

struct Data {
    fields: Vec<Vec<f64>>,
    out: Vec<f64>,
    offsets: Vec<isize>,
}

fn compute(x: &mut f64, shape: Shape) {
    match shape {
        Shape::Chain => {
            let mut v = *x;
            for _ in 0..40 {
                v = v * 0.999_999 + 1e-9;
            }
            *x = v;
        }
        Shape::Independent | Shape::Sqrt => {
            let mut v = [*x; 8];
            let rounds = if matches!(shape, Shape::Sqrt) { 2 } else { 10 };
            for _ in 0..rounds {
                for (k, e) in v.iter_mut().enumerate() {
                    let y = *e * 0.999_999 + 1e-9 * k as f64;
                    *e = if matches!(shape, Shape::Sqrt) {
                        y.sqrt()
                    } else {
                        y
                    };
                }
            }
            *x = v.iter().sum::<f64>() * 0.125;
        }
        Shape::Gather { .. } => unreachable!("gathers read their neighbours"),
    }
}

fn gather(d: &Data, n: usize, i: usize, divide: bool) -> f64 {
    let n = n as isize;
    let f = &d.fields;
    let mut acc = 0.0;
    for &o in &d.offsets {
        let j = (i as isize + o).rem_euclid(n) as usize;
        let r = f[0][j] - f[0][i] + f[1][j] - f[1][i];
        let q = r * r + 1e-3;
        let s = q + f[4][j] * f[5][j] + 1.0;
        acc += (f[2][j] + f[3][j]) * if divide { q / s } else { q * s };
    }
    acc
}

fn step(d: &mut Data, shape: Shape) {
    for _ in 0..LOOPS {
        match shape {
            Shape::Gather { divide } => {
                let mut out = std::mem::take(&mut d.out);
                let n = out.len();
                out.par_chunks_mut(256).enumerate().for_each(|(k, c)| {
                    for (o, x) in c.iter_mut().enumerate() {
                        *x = 0.5 * *x + 1e-6 * gather(d, n, k * 256 + o, divide);
                    }
                });
                d.out = out;
            }
            _ => d
                .out
                .par_chunks_mut(256)
                .for_each(|c| c.iter_mut().for_each(|x| compute(x, shape))),
        }
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("arguments: N STEPS ROUNDS, whole numbers"))
        .collect();
    let n = args.first().copied().unwrap_or(11_000).max(256);
    let steps = args.get(1).copied().unwrap_or(60).max(1);
    let rounds = args.get(2).copied().unwrap_or(8).max(1);
    let pools: Vec<rayon::ThreadPool> = [1, 2]
        .iter()
        .map(|&t| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .expect("thread pool")
        })
        .collect();
    let offsets = (-1..=1)
        .flat_map(|row| (-3..=3).map(move |dx| row * ROW + dx))
        .collect();
    let mut d = Data {
        fields: (0..ARRAYS)
            .map(|k| (0..n).map(|i| ((i * 7 + k) % 13) as f64 * 0.1).collect())
            .collect(),
        out: vec![1.0; n],
        offsets,
    };
    println!("{n} items, {LOOPS} loops per step, {steps} steps per round, {rounds} rounds");
    println!("shape         µs per step, 1 thread   2 threads   efficiency");
    for shape in [
        Shape::Chain,
        Shape::Independent,
        Shape::Sqrt,
        Shape::Gather { divide: true },
        Shape::Gather { divide: false },
    ] {
        let mut times = [Vec::new(), Vec::new()];
        for r in 0..rounds {
            let order = if r % 2 == 0 { [0, 1] } else { [1, 0] };
            for t in order {
                let start = Instant::now();
                pools[t].install(|| (0..steps).for_each(|_| step(&mut d, shape)));
                times[t].push(start.elapsed().as_secs_f64() / steps as f64);
            }
        }
        let (one, two) = (median(&mut times[0]), median(&mut times[1]));
        println!(
            "{:<13} {:>22.1} {:>11.1} {:>11.1} %",
            shape.name(),
            one * 1e6,
            two * 1e6,
            100.0 * one / (2.0 * two)
        );
    }
    // Keeps the loops' results alive.
    println!("checksum {:.6e}", d.out.iter().sum::<f64>());
}
