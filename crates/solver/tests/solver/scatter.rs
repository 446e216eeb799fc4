//! The fused pass with Newton's third law (each pair once, added to both
//! particles) gives the rates of the gathering pass (each pair from both sides)
//! to round-off: serially, on several threads, and in every evaluation mode, for
//! presets that exercise walls, frozen diffusion, shifting with the consistent
//! terms, an evolved pressure and an evolved mass; and in a periodic set, whose
//! parallel parts are cut from the ring of its indices.

use sph_core::{EvalMode, Kind, RatePair, System, D2};

use crate::common::{developed_case, CaseSim as Sim};

/// The dam break at dx = 0.025 with a preset, run 30 steps from rest; `viscous`
/// gives the fluid a laminar viscosity.
fn developed(preset: &str, viscous: bool) -> Sim {
    let mut set = vec![("dx".to_string(), "0.025".to_string())];
    if viscous {
        set.push(("fluid.viscosity".into(), "1e-3".into()));
    }
    developed_case("dambreak", &set, preset, 30)
}

/// Evaluates in a pool of `threads` threads (checking that the pass runs in
/// parallel parts exactly when `parts` > 1); the rates each pair once, and the
/// same rates gathered per particle on the same fields.
fn rates_in_pool(
    sim: &mut Sim,
    threads: usize,
    parts: usize,
    mode: EvalMode,
) -> (Vec<RatePair<D2>>, Vec<RatePair<D2>>) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        sim.evaluate(mode);
        let n = sim.len();
        let ran = sim.cells.scatter_parts(n);
        assert!(
            (ran > 1) == (parts > 1),
            "{threads} threads: {ran} parts (serial: 1), {parts} expected"
        );
        let mut rates = sim.rates();
        if mode == EvalMode::StandardOnly {
            // The stage evaluates Q alone; D is the one frozen before.
            rates.iter_mut().for_each(|r| r.d = Default::default());
        }
        (rates, sim.gathered_rates(mode))
    })
}

/// Largest difference of each field over the fluid particles, relative to the
/// field's largest magnitude.
fn worst(a: &[RatePair<D2>], b: &[RatePair<D2>], kind: &[Kind]) -> f64 {
    let fields = |r: &RatePair<D2>| {
        [
            r.q.dx.x, r.q.dx.y, r.q.du.x, r.q.du.y, r.q.drho, r.q.dp, r.q.dm, r.d.dx.x, r.d.dx.y,
            r.d.du.x, r.d.du.y, r.d.drho, r.d.dp, r.d.dm,
        ]
    };
    let mut scale = [0.0f64; 14];
    let mut diff = [0.0f64; 14];
    for ((ra, rb), k) in a.iter().zip(b).zip(kind) {
        if *k != Kind::Fluid {
            continue;
        }
        for (c, (x, y)) in fields(ra).iter().zip(fields(rb)).enumerate() {
            scale[c] = scale[c].max(x.abs());
            diff[c] = diff[c].max((x - y).abs());
        }
    }
    diff.iter()
        .zip(scale)
        .map(|(d, s)| if s > 0.0 { d / s } else { *d })
        .fold(0.0, f64::max)
}

/// Checks the fused rates of `sim` against the gathered ones in every mode,
/// serially and on three threads (`parts` expected there).
fn check(preset: &str, sim: &mut Sim, parts: usize) {
    check_on(preset, sim, 3, parts);
}

/// As [`check`], on `threads` threads.
fn check_on(preset: &str, sim: &mut Sim, threads: usize, parts: usize) {
    for mode in [EvalMode::Combined, EvalMode::Split, EvalMode::StandardOnly] {
        for (threads, parts) in [(1, 1), (threads, parts)] {
            let (scattered, gathered) = rates_in_pool(sim, threads, parts, mode);
            assert!(
                gathered.iter().any(|r| r.q.du.length() > 0.0),
                "{preset}: the rates are not zero"
            );
            let e = worst(&gathered, &scattered, &sim.kind);
            assert!(
                e < 1e-11,
                "{preset} {mode:?}, {threads} threads: relative difference {e:e}"
            );
            eprintln!("{preset} {mode:?} {threads} threads: {e:e}");
        }
    }
}

#[test]
fn each_pair_once_gives_the_gathered_rates_in_a_periodic_set() {
    // The Taylor–Green vortex at nx = 100: periodic in x and y, so the
    // wrap-around pairs join the two ends of the index range and the parallel
    // parts are cut from the ring (see `CellList::run_pair_scatter`).
    // Molteni's list is a half list (no pre-pass gathers over the fluid), the
    // others full ones.
    let set = [("dx".to_string(), "0.01".to_string())];
    for (preset, half) in [
        ("delta-sph", false),
        ("delta-plus-consistent", false),
        ("molteni", true),
    ] {
        let mut sim = developed_case("taylor-green", &set, preset, 30);
        assert_eq!(sim.cells.is_half(), half, "{preset}");
        check(preset, &mut sim, 2);
    }
}

#[test]
fn each_pair_once_gives_the_gathered_rates() {
    // Between them the presets exercise every term's own `pair_both`: the
    // artificial and δ-SPH viscosities, the pairwise diffusions, the consistent
    // ALE terms (with and without the mass equation), the EDAC pressure, the
    // Riemann fluxes (first order; MUSCL with the low-dissipation limiter), XSPH,
    // the acoustic damper, δ-LES and (viscous) the Morris viscosity.
    // The presets without a pre-pass over the fluid run on a half list (the
    // pairs the fused pass visits alone); the gathered reference then visits the
    // cells, so the comparison also checks that the half list holds every pair.
    for (preset, viscous, half) in [
        ("molteni", false, true),
        ("delta-plus-consistent", false, false),
        ("edac", false, true),
        ("delta-ale", false, false),
        ("riemann-pvrs", false, false),
        ("riemann-low-dissipation", false, false),
        ("xsph", false, true),
        ("delta-plus-acoustic-damper", false, false),
        ("delta-les", false, false),
        ("delta-sph", true, false),
    ] {
        let mut sim = developed(preset, viscous);
        assert_eq!(sim.cells.is_half(), half, "{preset}");
        // One thread: serial; three: in parallel parts.
        check(preset, &mut sim, 2);
    }
}

#[test]
fn each_pair_once_gives_the_gathered_rates_in_both_parallel_plans() {
    // The dam break at dx = 0.025 on three threads is cut into two colours of
    // whole parts (its parts outgrow the reaches); at dx = 0.05 on two threads
    // (1 500 particles: two parts, too few for two colours) into parts and seams.
    for (dx, threads, kind) in [("0.025", 3, "two colours"), ("0.05", 2, "seams")] {
        for preset in ["molteni", "delta-sph"] {
            let set = [("dx".to_string(), dx.to_string())];
            let mut sim = developed_case("dambreak", &set, preset, 30);
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let summary = pool
                .install(|| sim.cells.scatter_summary())
                .expect("a list");
            assert_eq!(summary.kind, kind, "{preset} at dx {dx}");
            check_on(preset, &mut sim, threads, 2);
        }
    }
}
