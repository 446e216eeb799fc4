//! Kernel evaluation: W(r) and (dW/dr)/r, as the pair pass calls them once per
//! pair, for each kernel in 2D over radii spread across the support.
//!
//! `cargo bench -p sph-benches --bench kernel`

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use sph_kernels::{CubicSpline, Kernel, QuinticSpline, WendlandC2, WendlandC4};

/// Radii per iteration: a typical 2D neighbourhood (h = 1.414 Δx holds ~37 list entries).
const PAIRS: usize = 1024;

fn radii<K: Kernel>(k: &K) -> Vec<f64> {
    // Uniform in r² over the support, as neighbours of a lattice are distributed.
    let r = k.radius();
    (0..PAIRS)
        .map(|n| r * ((n as f64 + 0.5) / PAIRS as f64).sqrt())
        .collect()
}

fn one<K: Kernel>(c: &mut Criterion) {
    let k = K::new(0.014, 2);
    let rs = radii(&k);
    let mut g = c.benchmark_group("kernel");
    g.throughput(Throughput::Elements(PAIRS as u64));
    g.bench_function(format!("{}/w_dw_over_r", K::NAME), |b| {
        b.iter(|| {
            let mut s = 0.0;
            for &r in black_box(&rs) {
                let (w, d) = k.w_dw_over_r(r);
                s += w + d;
            }
            s
        })
    });
    g.finish();
}

fn kernels(c: &mut Criterion) {
    one::<WendlandC2>(c);
    one::<WendlandC4>(c);
    one::<CubicSpline>(c);
    one::<QuinticSpline>(c);
}

criterion_group!(benches, kernels);
criterion_main!(benches);
