//! Fluid generated inside a tank's walls is refused before the run, naming the
//! block and the wall; fluid reaching into an obstacle is cut out; every
//! validation scene, at its spacing and at half and twice it, generates none.

use crate::common::root;
use sph_core::{D2, D3};
use sph_solver::{overlap, setup};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

fn scene(case: &str, set: &[(&str, &str)]) -> sph_scene::Scene {
    let text =
        std::fs::read_to_string(root().join(format!("validation/{case}/scene.ron"))).unwrap();
    let set: Vec<(String, String)> = set
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    sph_scene::parse_scene("scene.ron", &text, &set).unwrap().0
}

fn molteni() -> sph_scene::SchemeSpec {
    let text = std::fs::read_to_string(root().join("schemes/molteni.ron")).unwrap();
    sph_scene::parse_scheme("molteni", &text, &[]).unwrap().0
}

fn run_error(s: &sph_scene::Scene) -> String {
    let mut rec = sph_solver::Recorder::default();
    sph_solver::run_scene(s, &molteni(), Arc::new(AtomicBool::new(false)), &mut rec)
        .map(|r| r.outcome.status)
        .expect_err("the run is refused")
}

#[test]
fn fluid_inside_the_tank_wall_is_refused_with_its_block_and_wall() {
    // The column of the dam break moved 0.1 m into the left wall of the tank.
    let s = scene(
        "dambreak",
        &[("dx", "0.04"), ("blocks[0].min", "[-0.1, 0.0]")],
    );
    let e = run_error(&s);
    assert!(e.contains("blocks[0] overlaps walls[0] (Tank)"), "{e}");
    // Two columns of particles (x = -0.08, -0.04) over the 50 rows of the column.
    assert!(e.contains(": 100 fluid particles"), "{e}");
}

#[test]
fn fluid_reaching_into_an_obstacle_is_cut_out_not_refused() {
    // The obstacle of dambreak-obstacle moved into the fluid column, a third of a
    // spacing off the fluid's lattice: the fluid inside it is not generated, and
    // what is left lies at least Δx/2 from its particles (they sit Δx/2 inside
    // its faces), so the check passes.
    let base = scene("dambreak-obstacle", &[]);
    let k = base
        .walls
        .iter()
        .position(|w| matches!(w, sph_scene::Wall::Block { .. }))
        .unwrap();
    let sph_scene::Wall::Block { min, max, .. } = &base.walls[k] else {
        unreachable!()
    };
    let sph_scene::Block::Box { max: fmax, .. } = &base.blocks[0] else {
        unreachable!()
    };
    let x0 = fmax[0] - 3.3 * base.dx;
    let w = max[0] - min[0];
    let (lo, hi) = (
        format!("[{x0}, {}]", min[1]),
        format!("[{}, {}]", x0 + w, max[1]),
    );
    let s = scene(
        "dambreak-obstacle",
        &[
            (&format!("walls[{k}].min"), &lo),
            (&format!("walls[{k}].max"), &hi),
        ],
    );
    let scheme = molteni();
    let (moved, kept) = (
        setup::particles::<D2>(&s, &scheme),
        setup::particles::<D2>(&base, &scheme),
    );
    assert!(moved.fluid_count() < kept.fluid_count());
    assert!(overlap::check(&s, &scheme, &moved).is_ok());
}

#[test]
fn no_validation_scene_generates_fluid_in_a_wall() {
    let scheme = molteni();
    let mut cases: Vec<String> = std::fs::read_dir(root().join("validation"))
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().join("scene.ron").is_file())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .collect();
    cases.sort();
    let mut checked = 0;
    for case in &cases {
        let s0 = scene(case, &[]);
        for f in [1.0, 0.5, 2.0] {
            if case == "dambreak-3d" && f < 1.0 {
                continue; // 10⁶ particles: too many for a unit test
            }
            let dx = format!("{:?}", s0.dx * f);
            let s = scene(case, &[("dx", &dx)]);
            let r = match s.dimension {
                2 => overlap::check(&s, &scheme, &setup::particles::<D2>(&s, &scheme)),
                _ => overlap::check(&s, &scheme, &setup::particles::<D3>(&s, &scheme)),
            };
            assert!(r.is_ok(), "{case} at dx = {dx}: {}", r.unwrap_err());
            checked += 1;
        }
    }
    assert!(checked >= 40, "{checked} scenes checked");
}
