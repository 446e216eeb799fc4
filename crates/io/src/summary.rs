//! `summary.json`: written with status `running` when a run starts and replaced
//! atomically (written beside, then renamed over it) when it ends, so that a
//! reader sees either the start or the end, never a half-written file, and a run
//! killed outright leaves `running`, never the previous run's result.

use serde::Serialize;
use sph_solver::{ResolvedScheme, RunReport, Status};
use std::io::Write;
use std::path::Path;

/// Share of the time loop spent in each phase.
#[derive(Serialize, Debug, Clone)]
pub struct TimerShares {
    /// Neighbour-list builds and reordering, seconds.
    pub neighbours: f64,
    /// Wall extrapolation pre-pass, seconds.
    pub walls: f64,
    /// Renormalisation pre-pass, seconds.
    pub renormalisation: f64,
    /// Free-surface detection and shifting pre-passes, seconds.
    pub shifting: f64,
    /// Fused pair pass, seconds.
    pub pairs: f64,
    /// Pair sweep of the flow-dependent time-step bound (δ-LES), seconds.
    pub flow_bound: f64,
}

/// The contents of `summary.json`.
#[derive(Serialize, Debug, Clone)]
pub struct Summary {
    /// Scene name.
    pub scene: String,
    /// The resolved composition: every active term with its parameters.
    pub scheme: ResolvedScheme,
    /// 2 or 3.
    pub dimension: usize,
    /// All particles (fluid and wall).
    pub particles: usize,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Time steps taken.
    pub steps: usize,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: usize,
    /// Simulated time reached.
    pub t_end: f64,
    /// Wall-clock time of the time loop.
    pub wall_seconds: f64,
    /// particles × steps / wall seconds.
    pub particle_steps_per_second: f64,
    /// fluid particles × steps / wall seconds.
    pub fluid_particle_steps_per_second: f64,
    /// (m_end + m_lost − m_start) / m_start over fluid particles (the mass of
    /// lost particles counts as kept: it left the domain).
    pub mass_relative_drift: f64,
    /// Fluid particles taken out of the run after leaving the domain through
    /// an open side (a splash over a wall), or as spray out of the density
    /// band; see `sph_solver::lost`.
    pub lost_particles: usize,
    /// How many of `lost_particles` were spray out of the density band.
    pub lost_out_of_band: usize,
    /// Their mass.
    pub lost_mass: f64,
    /// `ok`, `unstable` or `interrupted`.
    pub status: Status,
    /// Why the run stopped, when not ok.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// Smallest and largest time step.
    pub dt_min: f64,
    /// Largest time step.
    pub dt_max: f64,
    /// Neighbour-list builds.
    pub neighbour_builds: usize,
    /// Seconds per phase.
    pub timers: TimerShares,
    /// Rayon threads.
    pub threads: usize,
    /// Pressure noise index per pressure probe (see [`sph_solver::metrics`]); absent
    /// for scenes without gravity or pressure probes.
    #[serde(skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub pressure_noise: std::collections::BTreeMap<String, f64>,
    /// Checkpoints written by this part of the run (`checkpoint.bin`).
    pub checkpoints: usize,
    /// The wall-clock seconds they took (included in `wall_seconds`).
    pub checkpoint_seconds: f64,
    /// The simulated time of the checkpoint this part of the run went on from
    /// (`sph run --restart`); absent for a run from the start.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub restarted_from: Option<f64>,
    /// The scene's probes and where their values are ([`probe_index`]).
    pub probes: Vec<ProbeEntry>,
}

/// A probe as `summary.json` lists it: what it is and where its values are.
#[derive(Serialize, Debug, Clone, PartialEq)]
pub struct ProbeEntry {
    /// Its name: the column of `series.csv`, or the line probe's file name.
    pub name: String,
    /// What it is (`point`, `line`, `gauge`, `pressure`, `front`, …).
    pub kind: &'static str,
    /// The file holding it, relative to the run's folder: `series.csv` or
    /// `probes/NAME.csv`.
    pub file: String,
    /// A line probe's columns after `time`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub columns: Vec<String>,
    /// A line probe's points, in column order (k = 0, 1, …).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub points: Vec<Vec<f64>>,
}

/// Every probe of a scene with the file and columns that hold it.
pub fn probe_index(scene: &sph_scene::Scene) -> Vec<ProbeEntry> {
    scene
        .probes
        .iter()
        .map(|p| {
            let file = match p {
                sph_scene::Probe::Line { name, .. } => {
                    crate::ProbeLayout::line_file(name).display().to_string()
                }
                _ => "series.csv".to_string(),
            };
            ProbeEntry {
                name: p.name().to_string(),
                kind: p.kind(),
                file,
                columns: p.line_columns(),
                points: p.line_points(),
            }
        })
        .collect()
}

impl Summary {
    /// Assembles the summary of a run.
    pub fn new(scene: &str, dimension: usize, r: &RunReport, threads: usize) -> Self {
        let o = &r.outcome;
        let ps = |n: usize| {
            if o.wall_seconds > 0.0 {
                n as f64 * o.steps as f64 / o.wall_seconds
            } else {
                0.0
            }
        };
        Summary {
            scene: scene.to_string(),
            scheme: r.scheme.clone(),
            dimension,
            particles: r.particles.0,
            fluid_particles: r.particles.1,
            steps: o.steps,
            rhs_evaluations: r.evaluations,
            t_end: o.t,
            wall_seconds: o.wall_seconds,
            particle_steps_per_second: ps(r.particles.0),
            fluid_particle_steps_per_second: ps(r.particles.1),
            mass_relative_drift: o.mass_drift(),
            lost_particles: o.lost.particles,
            lost_out_of_band: o.lost.out_of_band,
            lost_mass: o.lost.mass,
            status: o.status,
            reason: o.reason.clone(),
            dt_min: o.dt_range.0,
            dt_max: o.dt_range.1,
            neighbour_builds: r.neighbour_builds,
            timers: TimerShares {
                neighbours: r.timers.neighbours.as_secs_f64(),
                walls: r.timers.walls.as_secs_f64(),
                renormalisation: r.timers.renormalisation.as_secs_f64(),
                shifting: r.timers.shifting.as_secs_f64(),
                pairs: r.timers.pairs.as_secs_f64(),
                flow_bound: r.timers.flow_bound.as_secs_f64(),
            },
            threads,
            pressure_noise: Default::default(),
            checkpoints: o.checkpoints.0,
            checkpoint_seconds: o.checkpoints.1,
            restarted_from: None,
            probes: Vec::new(),
        }
    }
}

/// What `summary.json` says while a run goes on.
#[derive(Serialize, Debug, Clone)]
pub struct RunningSummary {
    /// Scene name.
    pub scene: String,
    /// Scheme name.
    pub scheme: String,
    /// 2 or 3.
    pub dimension: usize,
    /// `running`.
    pub status: &'static str,
    /// The end time asked for.
    pub t_end: f64,
    /// Rayon threads.
    pub threads: usize,
}

impl RunningSummary {
    /// The summary of a run that has started.
    pub fn new(scene: &str, scheme: &str, dimension: usize, t_end: f64, threads: usize) -> Self {
        RunningSummary {
            scene: scene.to_string(),
            scheme: scheme.to_string(),
            dimension,
            status: "running",
            t_end,
            threads,
        }
    }
}

/// Writes `bytes` to `path` atomically: to `path.tmp` first, synced, then renamed
/// over `path`, so that a reader sees the old file or the new one, never a part.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = std::path::PathBuf::from(tmp);
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp, path)
}

/// [`write_atomic`] of `value` as pretty JSON.
pub fn write_json_atomic(path: &Path, value: &impl Serialize) -> std::io::Result<()> {
    let json = serde_json::to_vec_pretty(value).map_err(std::io::Error::other)?;
    write_atomic(path, &json)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_atomic_write_replaces_the_file_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("sph-summary-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("summary.json");
        std::fs::write(&path, "{\"status\": \"ok\"}").unwrap();
        let r = RunningSummary::new("dambreak", "molteni", 2, 2.0, 1);
        write_json_atomic(&path, &r).unwrap();
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        assert_eq!(v["status"], "running");
        assert_eq!(v["scheme"], "molteni");
        assert!(!dir.join("summary.json.tmp").exists());
        std::fs::remove_dir_all(&dir).ok();
    }
}
