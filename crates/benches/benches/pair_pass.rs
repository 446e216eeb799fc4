//! The fused pair pass of five presets on the dam break at dx = 0.01 (24 218
//! particles, Wendland C2), after a warm-up to t = 0.05 s so that the surge has
//! started: one pass (each pair once, as the solver runs it, and gathered per
//! particle, each pair from both sides), with the pre-pass results of the latest
//! evaluation, and one whole right-hand-side evaluation (wall, renormalisation and shifting
//! pre-passes included).
//!
//! `cargo bench -p sph-benches --bench pair_pass`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use sph_core::{EvalMode, System, D2};
use sph_kernels::WendlandC2;
use std::path::Path;

const PRESETS: [&str; 5] = [
    "plain-wcsph",
    "molteni",
    "delta-sph",
    "delta-plus-consistent",
    "riemann-pvrs",
];

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn pair_pass(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dx = [("dx".to_string(), "0.01".to_string())];
    let text = read(&root.join("validation/dambreak/scene.ron"));
    let (scene, _) = sph_scene::parse_scene("dambreak", &text, &dx).expect("scene");
    let mut g = c.benchmark_group("pair_pass");
    g.sample_size(20);
    for name in PRESETS {
        let text = read(&root.join(format!("schemes/{name}.ron")));
        let (scheme, _) = sph_scene::parse_scheme(name, &text, &[]).expect("scheme");
        let mut run =
            sph_solver::run::preset::<D2, WendlandC2>(&scene, &scheme, Default::default())
                .expect("build");
        while run.sim.time() < 0.05 {
            run.step();
        }
        let sim = &mut run.sim;
        g.throughput(Throughput::Elements(sim.len() as u64));
        g.bench_function(format!("{name}/fused_pass"), |b| {
            b.iter(|| sim.pair_pass(EvalMode::Combined))
        });
        // The same pass gathered per particle, each pair from both sides (it
        // allocates its output, 112 B per particle, at each call).
        g.bench_function(format!("{name}/gathered_pass"), |b| {
            b.iter(|| sim.gathered_rates(EvalMode::Combined))
        });
        g.bench_function(format!("{name}/evaluation"), |b| {
            b.iter(|| sim.evaluate(EvalMode::Combined))
        });
    }
    g.finish();
}

criterion_group!(benches, pair_pass);
criterion_main!(benches);
