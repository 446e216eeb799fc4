//! The time loop does not allocate: after a warm-up, steps of the dam break
//! (neighbour-list rebuilds and reordering included) make no heap allocation.

use sph_core::System;
use sph_integrators::{AnyIntegrator, Integrator, IntegratorKind};
use sph_kernels::WendlandC2;
use std::alloc::{GlobalAlloc, Layout, System as Sys};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { Sys.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { Sys.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { Sys.realloc(p, l, n) }
    }
}

#[global_allocator]
static A: Counting = Counting;

#[test]
fn steps_do_not_allocate() {
    // The time loop runs inside the pool, as `sph run` does: parallel loops started
    // from a worker use its own deque (jobs injected from outside the pool would
    // allocate queue blocks now and then).
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    pool.install(run);
}

fn run() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("validation/dambreak/scene.ron")).unwrap();
    let (scene, _) =
        sph_scene::parse_scene("dambreak", &text, &[("dx".into(), "0.05".into())]).unwrap();
    for kind in [
        IntegratorKind::Symplectic,
        IntegratorKind::PredictorCorrector,
        IntegratorKind::Rk4,
    ] {
        let (mut scheme, _) = sph_scene::parse_scheme(
            "s",
            "Scheme(name: \"s\", description: \"\", artificial_viscosity: (alpha: 0.02))",
            &[],
        )
        .unwrap();
        scheme.integrator = kind;
        let mut sim = sph_solver::build::<sph_core::D2, WendlandC2>(&scene, &scheme).unwrap();
        let mut int = AnyIntegrator::new(kind);
        let dt = 2e-4;
        // Warm-up: buffers reach their working sizes (the fluid moves, lists are rebuilt).
        for _ in 0..300 {
            sim.begin_step();
            int.step(&mut sim, dt);
        }
        let builds = sim.cells.builds();
        let before = ALLOCS.load(Ordering::Relaxed);
        for _ in 0..200 {
            sim.begin_step();
            int.step(&mut sim, dt);
        }
        let after = ALLOCS.load(Ordering::Relaxed);
        assert!(
            sim.cells.builds() > builds,
            "the measured steps include rebuilds"
        );
        assert_eq!(
            after - before,
            0,
            "{kind:?}: {} allocations in 200 steps",
            after - before
        );
        assert!(sim.time() > 0.09);
    }
}
