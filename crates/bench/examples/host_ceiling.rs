//! The two-thread efficiency this host gives loops of the solver's shapes, with
//! no SPH in them: what `sph bench`'s efficiency can be held against.
//!
//! The five loops of [`sph_bench::host_reference`] (chain, independent,
//! sqrt, gather, gather-nodiv), each timed on one and two threads.
//!
//! `cargo run --release -p sph-bench --example host_ceiling -- [N] [STEPS] [ROUNDS]`
//! (defaults 11 000 items, 60 steps, 8 rounds; the 1- and 2-thread timings of a
//! round run next to each other, every other round in reverse order, and the
//! medians of the rounds are compared, as `sph bench --rounds` does).

use sph_bench::host_reference::{self, HostLoops, Shape};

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
    let pools = host_reference::pools(&[1, 2]).expect("thread pools");
    let mut d = HostLoops::new(n);
    println!(
        "{n} items, {} loops per step, {steps} steps per round, {rounds} rounds",
        host_reference::LOOPS
    );
    println!("shape         µs per step, 1 thread   2 threads   efficiency");
    for shape in Shape::ALL {
        let mut times = [Vec::new(), Vec::new()];
        for r in 0..rounds {
            let order = if r % 2 == 0 { [0, 1] } else { [1, 0] };
            for t in order {
                times[t].push(d.time(&pools[t], shape, steps));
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
    println!("checksum {:.6e}", d.checksum());
}
