//! Loops of the solver's shapes with no SPH in them, to time what the host gives
//! one and two threads at a given moment: the reference that `sph bench
//! --reference` times beside each round, and the `host_ceiling` example's five
//! loops.
//!
//! Each loop runs [`LOOPS`] times per step over `n` items in rayon chunks of 256,
//! so that the threads balance by stealing and no part waits on a plan:
//!
//! * [`Shape::Chain`]: one dependent multiply–add chain per item (latency-bound
//!   compute);
//! * [`Shape::Independent`]: eight independent chains per item (throughput-bound
//!   compute);
//! * [`Shape::Sqrt`]: eight independent chains through a square root (the
//!   divider's unit);
//! * [`Shape::Gather`]: per item, 21 neighbours within three rows of 90 items, six
//!   of 36 per-item arrays read for each (about 290 B per item, as the particle set
//!   of the dam break), one division per neighbour (or a product), written to the
//!   item only.
//!
//! On a virtual machine the host decides where the two vCPUs run, and its choice
//! changes within seconds: a solver's two-thread efficiency measured alone cannot
//! tell its own losses from the host's, while the same ratio of a balanced loop
//! timed next to it can.

use rayon::prelude::*;
use std::time::Instant;

/// Per-item arrays of the gather loops.
const ARRAYS: usize = 36;
/// Items per row of the gather's neighbourhood (a row of cells of the dam break).
const ROW: isize = 90;
/// Loops per step, about the parallel loops of a one-evaluation step.
pub const LOOPS: usize = 12;

/// A loop shape.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Shape {
    /// One dependent chain per item.
    Chain,
    /// Eight independent chains per item.
    Independent,
    /// Eight independent chains through a square root.
    Sqrt,
    /// A 21-neighbour gather, with a division per neighbour or a product.
    Gather {
        /// Divide (true) or multiply (false) per neighbour.
        divide: bool,
    },
}

impl Shape {
    /// Every shape, in the order the `host_ceiling` example prints them.
    pub const ALL: [Shape; 5] = [
        Shape::Chain,
        Shape::Independent,
        Shape::Sqrt,
        Shape::Gather { divide: true },
        Shape::Gather { divide: false },
    ];

    /// Short name.
    pub fn name(self) -> &'static str {
        match self {
            Shape::Chain => "chain",
            Shape::Independent => "independent",
            Shape::Sqrt => "sqrt",
            Shape::Gather { divide: true } => "gather",
            Shape::Gather { divide: false } => "gather-nodiv",
        }
    }
}

/// The items and arrays the loops run over.
pub struct HostLoops {
    fields: Vec<Vec<f64>>,
    out: Vec<f64>,
    offsets: Vec<isize>,
}

impl HostLoops {
    /// `n` items (at least 256), their arrays filled.
    pub fn new(n: usize) -> Self {
        let n = n.max(256);
        HostLoops {
            fields: (0..ARRAYS)
                .map(|k| (0..n).map(|i| ((i * 7 + k) % 13) as f64 * 0.1).collect())
                .collect(),
            out: vec![1.0; n],
            offsets: (-1..=1)
                .flat_map(|row| (-3..=3).map(move |dx| row * ROW + dx))
                .collect(),
        }
    }

    /// One step: [`LOOPS`] parallel loops of `shape`, on the current rayon pool.
    pub fn step(&mut self, shape: Shape) {
        for _ in 0..LOOPS {
            let mut out = std::mem::take(&mut self.out);
            let n = out.len();
            match shape {
                Shape::Gather { divide } => {
                    out.par_chunks_mut(256).enumerate().for_each(|(k, c)| {
                        for (o, x) in c.iter_mut().enumerate() {
                            *x = 0.5 * *x + 1e-6 * self.gather(n, k * 256 + o, divide);
                        }
                    });
                }
                _ => out
                    .par_chunks_mut(256)
                    .for_each(|c| c.iter_mut().for_each(|x| compute(x, shape))),
            }
            self.out = out;
        }
    }

    /// Seconds per step of `steps` steps of `shape` on `pool`.
    pub fn time(&mut self, pool: &rayon::ThreadPool, shape: Shape, steps: usize) -> f64 {
        let steps = steps.max(1);
        let start = Instant::now();
        pool.install(|| (0..steps).for_each(|_| self.step(shape)));
        start.elapsed().as_secs_f64() / steps as f64
    }

    /// Sum of the items, which keeps the loops' results alive.
    pub fn checksum(&self) -> f64 {
        self.out.iter().sum()
    }

    fn gather(&self, n: usize, i: usize, divide: bool) -> f64 {
        let n = n as isize;
        let f = &self.fields;
        let mut acc = 0.0;
        for &o in &self.offsets {
            let j = (i as isize + o).rem_euclid(n) as usize;
            let r = f[0][j] - f[0][i] + f[1][j] - f[1][i];
            let q = r * r + 1e-3;
            let s = q + f[4][j] * f[5][j] + 1.0;
            acc += (f[2][j] + f[3][j]) * if divide { q / s } else { q * s };
        }
        acc
    }
}

/// One rayon pool per thread count, for timings that alternate the counts.
pub fn pools(counts: &[usize]) -> Result<Vec<rayon::ThreadPool>, String> {
    counts
        .iter()
        .map(|&t| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t.max(1))
                .build()
                .map_err(|e| e.to_string())
        })
        .collect()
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Each loop gives the same items on one thread and on two: the work is the
    /// same whatever the split, so the two timings compare.
    #[test]
    fn the_loops_give_the_same_items_on_one_thread_and_on_two() {
        let pools = pools(&[1, 2]).unwrap();
        for shape in Shape::ALL {
            let mut a = HostLoops::new(1000);
            let mut b = HostLoops::new(1000);
            a.time(&pools[0], shape, 2);
            b.time(&pools[1], shape, 2);
            assert_eq!(a.out, b.out, "{}", shape.name());
            assert!(a.checksum().is_finite() && a.checksum() != 1000.0);
        }
    }
}
