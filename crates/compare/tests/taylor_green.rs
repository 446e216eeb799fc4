//! The Taylor–Green vortex (`validation/taylor-green`) at nx = 25, Re = 100, to
//! t = 2 with the physical viscosity only (α = 0): shifting keeps the particles
//! ordered and the decay rate right; δ-SPH without shifting lets them cluster
//! along the streamlines and dissipates several times too fast. The full study
//! (nx = 25, 50, 100, every shifting preset) is `just study taylor-green`.

use sph_compare::cases::taylor_green::{TaylorGreen, TaylorGreenErrors};
use sph_solver::{Recorder, Status};
use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

fn errors(preset: &str) -> (TaylorGreenErrors, f64) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("validation/taylor-green/scene.ron")).unwrap();
    let set = [("dx".to_string(), "0.04".to_string())];
    let (scene, _) = sph_scene::parse_scene("taylor-green", &text, &set).unwrap();
    let stext = std::fs::read_to_string(root.join(format!("schemes/{preset}.ron"))).unwrap();
    let (mut scheme, _) = sph_scene::parse_scheme(preset, &stext, &[]).unwrap();
    scheme.set_viscosity_alpha(0.0);
    let mut rec = Recorder::default();
    let r =
        sph_solver::run_scene(&scene, &scheme, Arc::new(AtomicBool::new(false)), &mut rec).unwrap();
    assert_eq!(
        r.outcome.status,
        Status::Ok,
        "{preset}: {:?}",
        r.outcome.reason
    );
    let exact = TaylorGreen::of(&scene);
    let e = exact.errors(&rec, "ke").unwrap();
    let from_max_speed = exact.max_speed_decay_error(&rec, "max_speed").unwrap();
    eprintln!("{preset}: {e:?}, decay-rate error from the max speed {from_max_speed:.4}");
    (e, from_max_speed)
}

#[test]
fn shifting_keeps_the_taylor_green_decay_rate() {
    let (ale, ale_v) = errors("delta-ale");
    let (consistent, consistent_v) = errors("delta-plus-consistent");
    let (unshifted, _) = errors("delta-sph");
    assert!((ale.t - 2.0).abs() < 1e-9);
    for e in [&ale, &consistent] {
        assert!(
            e.decay_rate_error < 0.04,
            "decay-rate error {:.4}",
            e.decay_rate_error
        );
        assert!(e.l1_velocity < 0.03, "L1 velocity {:.4}", e.l1_velocity);
    }
    // The largest speed decays at the same rate b (measured 2.3 % and 1.5 %).
    for v in [ale_v, consistent_v] {
        assert!(v < 0.04, "decay-rate error from the max speed {v:.4}");
    }
    assert!(
        unshifted.decay_rate_error > 2.0 * consistent.decay_rate_error,
        "δ-SPH {:.4} vs δ⁺ consistent {:.4}",
        unshifted.decay_rate_error,
        consistent.decay_rate_error
    );
}

/// At nx ≡ 2 (mod 4) the cell-centred lattice has rows of particles on the
/// flow's mirror lines x = 1/4, 3/4 (and y = 1/4, 3/4). A scheme symmetric under
/// the mirror keeps every particle of such a row on its line and the particle set
/// mirror-symmetric: the degenerate configuration that makes nx = 50 an outlier
/// of the resolution ladder (validation/taylor-green/README.md).
#[test]
fn particles_on_a_mirror_line_of_the_vortex_stay_on_it() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("validation/taylor-green/scene.ron")).unwrap();
    let set = [
        ("dx".to_string(), format!("{:?}", 1.0 / 18.0)),
        ("t_end".to_string(), "0.4".to_string()),
        ("snapshot_interval".to_string(), "0.1".to_string()),
    ];
    let (scene, _) = sph_scene::parse_scene("taylor-green", &text, &set).unwrap();
    let stext = std::fs::read_to_string(root.join("schemes/delta-plus.ron")).unwrap();
    let (scheme, _) = sph_scene::parse_scheme("delta-plus", &stext, &[]).unwrap();
    let mut rec = Recorder::default();
    let r =
        sph_solver::run_scene(&scene, &scheme, Arc::new(AtomicBool::new(false)), &mut rec).unwrap();
    assert_eq!(r.outcome.status, Status::Ok, "{:?}", r.outcome.reason);
    let last = rec.last.as_ref().unwrap();
    assert!((last.t - 0.4).abs() < 1e-9);
    let on_line = |c: f64| {
        last.x
            .iter()
            .filter(|x| (x[0] - c).abs() < 1e-9 || (x[1] - c).abs() < 1e-9)
            .count()
    };
    // 18 particles on x = c and 18 on y = c, one on both.
    assert_eq!(on_line(0.25), 35);
    assert_eq!(on_line(0.75), 35);
    // Every particle has its mirror image about x = 1/4 (periodic).
    let wrap = |v: f64| v - v.floor();
    let mut moved = 0.0f64;
    for p in &last.x {
        let m = [wrap(0.5 - p[0]), p[1]];
        let d = last
            .x
            .iter()
            .map(|q| {
                let dx = (q[0] - m[0]).abs();
                let dy = (q[1] - m[1]).abs();
                dx.min(1.0 - dx).max(dy.min(1.0 - dy))
            })
            .fold(f64::INFINITY, f64::min);
        assert!(d < 1e-9, "no mirror image of {p:?}: nearest {d:e}");
        let k = p[0] * 18.0 - 0.5;
        moved = moved.max((k - k.round()).abs());
    }
    // The particles did move off the lattice (the check is not of a frozen set).
    assert!(moved > 0.05, "largest offset from the lattice {moved}");
}
