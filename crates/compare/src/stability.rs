//! Stability at the extremes: sweeps of the diffusion coefficient δ, the Mach
//! number and the acoustic time-step coefficient, and long runs, per scheme. Each
//! point reports the time the run lasted (a blow-up is detected by the time loop:
//! a non-finite field, a density out of ρ0(1 ± band) or a particle outside the
//! domain, and the run stops cleanly with its reason), and the noise index.
//!
//! * `delta`: δ ∈ {0, 0.01, 0.1, 0.2, 0.5} on the schemes whose density diffusion
//!   has a δ-like coefficient (Molteni–Colagrossi ξ, δ-SPH δ, Fourtakas δ);
//! * `mach`: Ma ∈ {0.05, 0.1, 0.2, 0.3}, c0 = U/Ma, for scenes that give the sound
//!   speed as a Mach number;
//! * `courant`: K_c of Δt_c = K_c h/c0 at {0.5, 1, 1.5, 2, 3} × the integrator's
//!   default (0.25 for one-stage schemes, 1.3 for RK4: the seed's bounds), i.e. up
//!   to and past the bound;
//! * `dt`: the whole adaptive step (every bound: acoustic, acceleration, viscous
//!   and the terms' own, such as Δt_δ, which sets the step of the Riemann
//!   presets) at {0.5, 1, 1.5, 2, 3} × its value;
//! * `long`: the scene's end time × {1, 4}.

use crate::jobs::{Job, RunRow};
use crate::plot::{stability_map, MapPanel};
use serde::Serialize;
use sph_core::Model;
use sph_scene::{Scene, SchemeSpec, SoundSpeed};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// A swept parameter.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Sweep {
    /// Diffusion coefficient.
    Delta,
    /// Mach number.
    Mach,
    /// Acoustic time-step coefficient, as a multiple of the default.
    Courant,
    /// The adaptive time step (all of its bounds), as a multiple of its value.
    Dt,
    /// End time, as a multiple of the scene's.
    Long,
}

impl Sweep {
    /// Every sweep.
    pub const ALL: [Sweep; 5] = [
        Sweep::Delta,
        Sweep::Mach,
        Sweep::Courant,
        Sweep::Dt,
        Sweep::Long,
    ];

    /// By name (`delta`, `mach`, `courant`, `dt`, `long`).
    pub fn parse(s: &str) -> Option<Sweep> {
        Sweep::ALL.into_iter().find(|w| w.name() == s)
    }
    /// Name.
    pub fn name(self) -> &'static str {
        match self {
            Sweep::Delta => "delta",
            Sweep::Mach => "mach",
            Sweep::Courant => "courant",
            Sweep::Dt => "dt",
            Sweep::Long => "long",
        }
    }
    /// The swept values.
    pub fn values(self) -> &'static [f64] {
        match self {
            Sweep::Delta => &[0.0, 0.01, 0.1, 0.2, 0.5],
            Sweep::Mach => &[0.05, 0.1, 0.2, 0.3],
            Sweep::Courant | Sweep::Dt => &[0.5, 1.0, 1.5, 2.0, 3.0],
            Sweep::Long => &[1.0, 4.0],
        }
    }
    /// Label of a value.
    pub fn label(self, v: f64) -> String {
        match self {
            Sweep::Delta => format!("δ={v}"),
            Sweep::Mach => format!("Ma={v}"),
            Sweep::Courant => format!("{v}×K_c"),
            Sweep::Dt => format!("{v}×Δt"),
            Sweep::Long => format!("{v}×t_end"),
        }
    }
}

/// The δ-like coefficient of a scheme's density diffusion, if its model has one
/// ([`sph_core::Model::strength_mut`]).
fn diffusion_coefficient(s: &mut SchemeSpec) -> Option<&mut f64> {
    s.density_diffusion.as_mut()?.strength_mut()
}

/// The (scene, scheme) of one sweep point, or `None` when the sweep does not apply.
pub fn apply(
    sweep: Sweep,
    v: f64,
    scene: &Scene,
    scheme: &SchemeSpec,
) -> Option<(Scene, SchemeSpec)> {
    let (mut scene, mut scheme) = (scene.clone(), scheme.clone());
    match sweep {
        Sweep::Delta => *diffusion_coefficient(&mut scheme)? = v,
        Sweep::Mach => match &mut scene.fluid.sound_speed {
            SoundSpeed::Mach { mach, .. } => *mach = v,
            SoundSpeed::Value(_) => return None,
        },
        Sweep::Courant => {
            let k = scheme
                .time_step
                .courant
                .unwrap_or(scheme.integrator.default_courant());
            scheme.time_step.courant = Some(v * k);
        }
        Sweep::Dt => scheme.time_step.scale *= v,
        Sweep::Long => scene.t_end *= v,
    }
    Some((scene, scheme))
}

/// One point of a sweep, with the job's index in the grid.
#[derive(Clone, Debug)]
pub struct Point {
    /// Sweep.
    pub sweep: Sweep,
    /// Value.
    pub value: f64,
    /// Scheme name.
    pub scheme: String,
    /// Index of its job, `None` when the sweep does not apply to the scheme.
    pub job: Option<usize>,
}

/// The jobs of the sweeps over `schemes` (validated base scene and scheme each).
pub fn grid(sweeps: &[Sweep], base: &[(String, Scene, SchemeSpec)]) -> (Vec<Job>, Vec<Point>) {
    let (mut jobs, mut points) = (Vec::new(), Vec::new());
    for &sweep in sweeps {
        for (name, scene, scheme) in base {
            for &v in sweep.values() {
                let job = apply(sweep, v, scene, scheme).map(|(scene, scheme)| {
                    jobs.push(Job {
                        scheme_name: name.clone(),
                        scheme,
                        scene,
                        source: Default::default(),
                    });
                    jobs.len() - 1
                });
                points.push(Point {
                    sweep,
                    value: v,
                    scheme: name.clone(),
                    job,
                });
            }
        }
    }
    (jobs, points)
}

/// One point's result in `stability.json`.
#[derive(Serialize)]
struct PointResult<'a> {
    sweep: Sweep,
    value: f64,
    scheme: &'a str,
    status: &'a str,
    /// Time reached over the end time (1 when the run finished).
    reached: f64,
    t_reached: f64,
    t_end: f64,
    /// The run stopped by the time loop's own check, with a reason, and left its
    /// figures (no crash, no silent NaN).
    stopped_cleanly: bool,
    reason: Option<&'a str>,
    /// Fluid particles taken out after leaving the domain through an open side.
    lost_particles: usize,
    noise_index: Option<f64>,
    steps: usize,
    wall_seconds: f64,
}

/// Writes `report.md`, `stability.json` and `stability_map.png` into `out`.
pub fn write(
    out: &Path,
    case: &str,
    points: &[Point],
    jobs: &[Job],
    rows: &[RunRow],
) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut results = Vec::new();
    let mut md = format!("# `sph stability {case}`\n\n");
    let mut panels = Vec::new();
    let mut schemes: Vec<&str> = Vec::new();
    for p in points {
        if !schemes.contains(&p.scheme.as_str()) {
            schemes.push(&p.scheme);
        }
    }
    for sweep in Sweep::ALL {
        let sp: Vec<&Point> = points.iter().filter(|p| p.sweep == sweep).collect();
        if sp.is_empty() {
            continue;
        }
        let values = sweep.values();
        let _ = write!(md, "## {}\n\n| scheme |", sweep.name());
        for v in values {
            let _ = write!(md, " {} |", sweep.label(*v));
        }
        md.push_str("\n|---|");
        md.push_str(&"---|".repeat(values.len()));
        md.push('\n');
        let mut cells = Vec::new();
        for name in &schemes {
            let _ = write!(md, "| {name} |");
            let mut row_cells = Vec::new();
            for v in values {
                let p = sp.iter().find(|p| p.scheme == *name && p.value == *v);
                let cell = p.and_then(|p| p.job).map(|k| (k, &rows[k], &jobs[k]));
                match cell {
                    None => {
                        md.push_str(" n/a |");
                        row_cells.push(None);
                    }
                    Some((_, r, j)) => {
                        let t_end = j.scene.t_end;
                        let reached = if r.ok() { 1.0 } else { r.t_reached / t_end };
                        let noise = r
                            .scores
                            .noise_index
                            .map_or(String::new(), |n| format!(", N {n:.2}"));
                        let lost = match r.lost_particles {
                            0 => String::new(),
                            n => format!(", {n} lost"),
                        };
                        let _ = write!(
                            md,
                            " {}{lost}{noise} |",
                            if r.ok() {
                                "stable".to_string()
                            } else {
                                format!("{} at {:.2} s", r.status, r.t_reached)
                            }
                        );
                        row_cells.push(Some(reached));
                        results.push(PointResult {
                            sweep,
                            value: *v,
                            scheme: name,
                            status: &r.status,
                            reached,
                            t_reached: r.t_reached,
                            t_end,
                            stopped_cleanly: r.ok()
                                || (r.status == "unstable" && r.reason.is_some()),
                            reason: r.reason.as_deref(),
                            lost_particles: r.lost_particles,
                            noise_index: r.scores.noise_index,
                            steps: r.steps,
                            wall_seconds: r.wall_seconds,
                        });
                    }
                }
            }
            md.push('\n');
            cells.push(row_cells);
        }
        md.push('\n');
        panels.push(MapPanel {
            title: sweep.name().to_string(),
            columns: values.iter().map(|v| sweep.label(*v)).collect(),
            rows: schemes.iter().map(|s| s.to_string()).collect(),
            cells,
        });
    }
    let clean = results.iter().filter(|r| r.stopped_cleanly).count();
    let _ = writeln!(
        md,
        "Cells: `stable` when the run reached its end time, otherwise the status and the time it \
         stopped; \"k lost\": fluid particles taken out after leaving the domain \
         through an open side or as spray out of the density band; N is the noise index. {clean} of {} runs ended cleanly (reached the end, or \
         were stopped by the time loop's check with a reason).\n\n![stability map](stability_map.png)",
        results.len()
    );
    let mut files = Vec::new();
    let png = out.join("stability_map.png");
    stability_map(&png, &format!("{case}: fraction of t_end reached"), &panels)?;
    files.push(png);
    let path = out.join("report.md");
    sph_io::write_atomic(&path, md.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))?;
    files.push(path);
    let path = out.join("stability.json");
    let json = serde_json::to_string_pretty(&results).map_err(|e| e.to_string())?;
    sph_io::write_atomic(&path, json.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))?;
    files.push(path);
    Ok(files)
}
