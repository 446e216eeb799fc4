//! What a comparison measures on each validation case: the resolution ladders, the
//! accuracy figures against the case's reference, and the curves that are plotted.
//!
//! * `dambreak` (Koshizuka & Oka 1996 geometry): surge-front error, the mean
//!   |Z(T) − Z_ref| over the reference points with T = t√(2g/L) ≤ 3.1
//!   (`validation/dambreak/koshizuka_oka_1996.txt`), and the pressure noise index of
//!   each wall probe;
//! * `taylor-green`: decay-rate, L1 velocity and L1 pressure errors against the exact
//!   solution ([`sph_solver::TaylorGreen`]);
//! * `hydrostatic`: the largest speed of the fluid at rest over the last fifth of the
//!   run, and the drift of the bottom pressure and of the free surface;
//! * `couette`, `poiseuille`, `cavity`: see [`crate::flows`];
//! * `standing-wave`: period and damping against linear theory ([`crate::standing_wave`]);
//! * `elliptic-drop`, `oscillating-drop`: semi-axes against their ODEs ([`crate::drops`]);
//! * `dambreak-obstacle`: the low-frequency acoustic content `acoustic_<probe>` and
//!   the noise index `noise_<probe>` of each pressure probe ([`crate::acoustics`]),
//!   and the probes' amplitude spectra (`spectrum_<probe>.png`);
//! * `cylinder`: drag, lift and Strouhal number at Re = 100 ([`crate::cylinder`]);
//! * any other case folder with a `scene.ron`: the figures every run has.
//!
//! A case folder may also list reference curves for its probes in
//! `references.ron` ([`crate::references`]; `dambreak-buchner`, `lobovsky`): each
//! adds an `error_<probe>` figure and its reference to the probe's plot.
//!
//! Every run also gets the mass drift, the energy error and the noise index (the
//! largest over the pressure probes). The energy error is the relative change of the
//! mechanical energy E = E_k + E_p (potential energy from the coordinate origin,
//! the tank floor of the dam breaks) over the run, (E_end − E_0)/E_0: for an
//! inviscid dam break the fraction of the initial energy dissipated (by the scheme
//! and the impacts). For the Taylor–Green vortex it is E_k,end / E_k,exact(t_end) − 1.

use crate::acoustics;
use crate::cylinder::Cylinder;
use crate::drops;
use crate::flows::{self, Cavity};
use crate::references::{self, mean_abs_error, Reference};
use crate::standing_wave::StandingWave;
use serde::Serialize;
use sph_scene::{Block, Probe, Scene};
use sph_solver::metrics::{front_error, pressure_noise, read_reference};
use sph_solver::{hydrostatic_scales, ChannelFlow, FreeDrop, Recorder, RestFigures, TaylorGreen};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A curve of one run, in the case's plotted units.
#[derive(Clone, Debug, Serialize)]
pub struct Curve {
    /// What it is (`front`, `P1`, `kinetic_energy`).
    pub name: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
}

/// What one run scored.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Scores {
    /// Accuracy figures of the case, by name.
    pub metrics: BTreeMap<String, f64>,
    /// (E_end − E_0)/E_0 (see the module documentation).
    pub energy_error: Option<f64>,
    /// Largest pressure noise index over the pressure probes.
    pub noise_index: Option<f64>,
    /// Curves to plot.
    #[serde(skip)]
    pub curves: Vec<Curve>,
}

/// A plot of one curve per scheme, with its reference.
#[derive(Clone, Debug)]
pub struct CurvePlot {
    /// Curve name ([`Curve::name`]) and file stem of the PNG.
    pub curve: String,
    /// Title.
    pub title: String,
    /// Axis labels.
    pub x_label: String,
    /// Axis labels.
    pub y_label: String,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// Points beyond this abscissa are not drawn.
    pub x_max: Option<f64>,
    /// Reference curves: label and points.
    pub references: Vec<(String, Vec<(f64, f64)>)>,
}

enum Kind {
    DamBreak {
        reference: Vec<(f64, f64)>,
        l: f64,
    },
    TaylorGreen,
    Hydrostatic,
    Channel {
        flow: ChannelFlow,
        y0: f64,
    },
    Cavity(Box<Cavity>),
    Wave(StandingWave),
    Drop(FreeDrop),
    /// Scored by the acoustic content of its pressure probes.
    Acoustic,
    Cylinder(Box<Cylinder>),
    Generic,
}

/// A validation case folder and how it is scored.
pub struct Case {
    /// Folder name.
    pub name: String,
    /// The folder.
    pub folder: PathBuf,
    kind: Kind,
    references: Vec<Reference>,
}

/// Width of the first box of fluid (the column of a dam break).
fn column_width(scene: &Scene) -> Option<f64> {
    scene.blocks.iter().find_map(|b| match b {
        Block::Box { min, max, .. } => Some(max[0] - min[0]),
        _ => None,
    })
}

impl Case {
    /// The case in `folder` (which holds `scene.ron`); `scene` is the parsed scene,
    /// used for the geometry the figures need.
    pub fn new(folder: &Path, scene: &Scene) -> Result<Case, String> {
        let name = folder
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_else(|| scene.name.clone());
        let kind = match name.as_str() {
            "dambreak" => {
                let file = folder.join("koshizuka_oka_1996.txt");
                let text = std::fs::read_to_string(&file)
                    .map_err(|e| format!("{}: {e}", file.display()))?;
                let reference =
                    read_reference(&text).map_err(|e| format!("{}: {e}", file.display()))?;
                let l = column_width(scene).ok_or("dambreak: the scene has no fluid box")?;
                Kind::DamBreak { reference, l }
            }
            "taylor-green" => Kind::TaylorGreen,
            "hydrostatic" => Kind::Hydrostatic,
            "couette" | "poiseuille" => {
                let (flow, y0) = flows::channel(&name, scene)?;
                Kind::Channel { flow, y0 }
            }
            "cavity" => Kind::Cavity(Box::new(Cavity::new(folder, scene)?)),
            "standing-wave" => Kind::Wave(StandingWave::new(scene)?),
            "elliptic-drop" | "oscillating-drop" => Kind::Drop(drops::drop_of(&name, scene)?),
            "dambreak-obstacle" => Kind::Acoustic,
            "cylinder" => Kind::Cylinder(Box::new(Cylinder::new(folder, scene)?)),
            _ => Kind::Generic,
        };
        let probes: Vec<&str> = scene.probes.iter().map(|p| p.name()).collect();
        let references = references::load(folder, &probes)?;
        Ok(Case {
            name,
            folder: folder.to_path_buf(),
            kind,
            references,
        })
    }

    /// The default resolution ladder (particle spacings), or the quick one.
    pub fn ladder(&self, scene_dx: f64, quick: bool) -> Vec<f64> {
        match (&self.kind, quick) {
            (Kind::DamBreak { .. }, false) => vec![0.04, 0.02],
            (Kind::DamBreak { .. }, true) => vec![0.04],
            (Kind::TaylorGreen, false) => vec![0.04, 0.02],
            (Kind::TaylorGreen, true) => vec![0.04],
            (Kind::Channel { .. } | Kind::Cavity(_), false) => vec![scene_dx, 0.5 * scene_dx],
            (Kind::Channel { .. }, true) => vec![scene_dx],
            (Kind::Wave(_), false) => vec![scene_dx, 0.5 * scene_dx],
            (Kind::Wave(_), true) => vec![scene_dx],
            (Kind::Drop(_), false) => vec![scene_dx, 0.5 * scene_dx],
            (Kind::Drop(_), true) => vec![scene_dx],
            (Kind::Cylinder(_), false) => vec![2.0 * scene_dx, scene_dx],
            (Kind::Cylinder(_), true) => vec![2.0 * scene_dx],
            // Cases scored against reference curves (the dam breaks with pressure data).
            (Kind::Generic, false) if !self.references.is_empty() => {
                vec![scene_dx, 0.5 * scene_dx]
            }
            (Kind::Generic, true) if !self.references.is_empty() => vec![scene_dx],
            (_, false) => vec![scene_dx],
            (_, true) => vec![2.0 * scene_dx],
        }
    }

    /// The end time of a quick comparison, when shorter than the scene's.
    pub fn quick_t_end(&self) -> Option<f64> {
        match self.kind {
            // Long enough for the front (T ≤ 3.1 is t ≤ 0.7 s) and the first impact.
            Kind::DamBreak { .. } => Some(1.2),
            _ => None,
        }
    }

    /// An observer for one run: channel flows and drops keep every snapshot (they
    /// are scored at each), the others only the latest.
    pub fn recorder(&self) -> Recorder {
        Recorder {
            keep_history: matches!(self.kind, Kind::Channel { .. } | Kind::Drop(_)),
            ..Recorder::default()
        }
    }

    /// The figure on the accuracy axis of the accuracy-versus-cost plot, and its label.
    pub fn primary(&self) -> (String, String) {
        let (m, l) = match self.kind {
            Kind::DamBreak { .. } => ("front_error", "surge-front mean |ΔZ| (T ≤ 3.1)"),
            Kind::TaylorGreen => ("l1_velocity", "L1 velocity error at t_end"),
            Kind::Hydrostatic => ("max_speed", "max speed / √(gH), last fifth"),
            Kind::Channel { .. } => ("l1_velocity", "L1 velocity error / V at t_end"),
            Kind::Cavity(_) => ("centreline_error", "centre-line velocity error / U"),
            Kind::Wave(_) => ("period_error", "|T − T_linear| / T_linear"),
            Kind::Drop(_) => ("semi_axis_error", "largest semi-axis error / R"),
            Kind::Acoustic => ("acoustic_P1", "acoustic RMS at P1 / ρ0gH"),
            Kind::Cylinder(_) => ("strouhal_error", "|St − St_ref| / St_ref"),
            Kind::Generic => match self.references.first() {
                Some(r) => {
                    return (
                        r.metric.clone(),
                        format!("mean |Δ| at {} vs {}", r.probe, r.label),
                    )
                }
                None => ("energy_error_abs", "|energy error|"),
            },
        };
        (m.to_string(), l.to_string())
    }

    /// The curve plots of the case.
    pub fn plots(&self, scene: &Scene) -> Vec<CurvePlot> {
        let refs = |name: &str| -> Vec<(String, Vec<(f64, f64)>)> {
            self.references
                .iter()
                .filter(|r| r.probe == name)
                .map(|r| (r.label.clone(), r.points.clone()))
                .collect()
        };
        // Pressure probes, and water-height probes that have a reference.
        let probes = || {
            scene
                .probes
                .iter()
                .filter_map(|p| {
                    let name = p.name();
                    let (what, unit) = match p {
                        Probe::Pressure { .. } => ("pressure", "p / (ρ0 g H)"),
                        Probe::WaterHeight { .. } if !refs(name).is_empty() => {
                            ("water height", "h / H")
                        }
                        _ => return None,
                    };
                    Some(CurvePlot {
                        curve: name.to_string(),
                        title: format!("{}: {what} at {name}", self.name),
                        x_label: "t √(g/H)".into(),
                        y_label: unit.into(),
                        log_y: false,
                        x_max: None,
                        references: refs(name),
                    })
                })
                .collect::<Vec<_>>()
        };
        match &self.kind {
            Kind::DamBreak { reference, .. } => {
                let mut v = vec![CurvePlot {
                    curve: "front".into(),
                    title: "dambreak: surge front".into(),
                    x_label: "T = t √(2g/L)".into(),
                    y_label: "Z = z / L".into(),
                    log_y: false,
                    // The front reaches the far wall (Z = 4) at T ≈ 3.
                    x_max: Some(3.6),
                    references: vec![("Koshizuka & Oka 1996".into(), reference.clone())],
                }];
                v.extend(probes());
                v
            }
            Kind::TaylorGreen => {
                let exact = taylor_green(scene);
                let t_end = scene.t_end;
                let pts = (0..=50)
                    .map(|k| {
                        let t = t_end * k as f64 / 50.0;
                        (t, (2.0 * exact.b() * t).exp())
                    })
                    .collect();
                vec![CurvePlot {
                    curve: "kinetic_energy".into(),
                    title: "taylor-green: kinetic-energy decay".into(),
                    x_label: "t".into(),
                    y_label: "E_k / E_k(0)".into(),
                    log_y: true,
                    x_max: None,
                    references: vec![("exact e^(2bt)".into(), pts)],
                }]
            }
            Kind::Channel { flow, .. } => flows::channel_plots(&self.name, flow, scene),
            Kind::Cavity(c) => c.plots(),
            Kind::Wave(w) => w.plots(scene),
            Kind::Drop(d) => drops::plots(&self.name, d, scene),
            Kind::Cylinder(c) => c.plots(scene),
            Kind::Acoustic => {
                let mut v = probes();
                let spectra: Vec<CurvePlot> = v
                    .iter()
                    .map(|p| CurvePlot {
                        curve: format!("spectrum_{}", p.curve),
                        title: format!("{}: amplitude spectrum at {}", self.name, p.curve),
                        x_label: "f / f_ac,  f_ac = c0/(4H)".into(),
                        y_label: "amplitude / (ρ0 g H)".into(),
                        log_y: true,
                        x_max: Some(8.0),
                        references: Vec::new(),
                    })
                    .collect();
                v.extend(spectra);
                v
            }
            Kind::Hydrostatic | Kind::Generic => probes(),
        }
    }

    /// Scores a finished (or stopped) run of `scene`.
    pub fn score(&self, scene: &Scene, rec: &Recorder) -> Scores {
        let mut s = Scores::default();
        let noise = pressure_noise(scene, &rec.table());
        s.noise_index = noise.values().copied().reduce(f64::max);
        let (Some(first), Some(last)) = (rec.rows.first(), rec.rows.last()) else {
            return s;
        };
        let e0 = first.kinetic_energy + first.potential_energy;
        // The energy the lost particles carried out of the domain was not
        // dissipated by the scheme.
        let e1 = last.kinetic_energy + last.potential_energy + last.lost.energy;
        if e0.abs() > 0.0 {
            s.energy_error = Some((e1 - e0) / e0);
        }
        let t = rec.times();
        let hs = hydrostatic_scales(scene);
        if let Some(sc) = &hs {
            for p in &scene.probes {
                let has_reference = self.references.iter().any(|r| r.probe == p.name());
                let unit = match p {
                    Probe::Pressure { .. } => sc.pressure,
                    // Water heights are plotted against their data only (the
                    // standing wave scores its own `eta` curve).
                    Probe::WaterHeight { .. } if has_reference => sc.height,
                    _ => continue,
                };
                if let Some(v) = rec.probe(p.name()) {
                    let points: Vec<(f64, f64)> = t
                        .iter()
                        .zip(&v)
                        .map(|(t, q)| (t / sc.time, q / unit))
                        .collect();
                    for r in self.references.iter().filter(|r| r.probe == p.name()) {
                        if let Some(e) = mean_abs_error(&points, &r.points) {
                            s.metrics.insert(r.metric.clone(), e);
                        }
                    }
                    s.curves.push(Curve {
                        name: p.name().to_string(),
                        points,
                    });
                }
            }
        }
        // The impact cases report each pressure probe's noise index as a metric.
        if matches!(self.kind, Kind::DamBreak { .. } | Kind::Acoustic) {
            for (k, v) in &noise {
                s.metrics.insert(format!("noise_{k}"), *v);
            }
        }
        match &self.kind {
            Kind::DamBreak { reference, l } => {
                let g = hs
                    .as_ref()
                    .map_or(9.81, |h| h.pressure / h.height / scene.fluid.rho0);
                if let Some(front) = rec.probe("front") {
                    if let Some(e) = front_error(&t, &front, *l, g, reference, 3.1) {
                        s.metrics.insert("front_error".into(), e);
                    }
                    let scale = (2.0 * g / l).sqrt();
                    s.curves.push(Curve {
                        name: "front".into(),
                        points: t
                            .iter()
                            .zip(&front)
                            .map(|(t, f)| (t * scale, f / l))
                            .collect(),
                    });
                }
            }
            Kind::TaylorGreen => {
                let exact = taylor_green(scene);
                if let Ok(e) = exact.errors(rec, "ke") {
                    s.metrics
                        .insert("decay_rate_error".into(), e.decay_rate_error);
                    s.metrics.insert("l1_velocity".into(), e.l1_velocity);
                    s.metrics
                        .insert("l1_velocity_pysph".into(), e.l1_velocity_pysph);
                    s.metrics.insert("l1_pressure".into(), e.l1_pressure);
                }
                if let Some(e) = exact.max_speed_decay_error(rec, "max_speed") {
                    s.metrics.insert("decay_rate_error_max_speed".into(), e);
                }
                if let Some(ke) = rec.probe("ke") {
                    let k0 = ke[0];
                    if k0 > 0.0 {
                        let k1 = *ke.last().unwrap_or(&k0);
                        let tl = *t.last().unwrap_or(&0.0);
                        s.energy_error = Some(k1 / (k0 * (2.0 * exact.b() * tl).exp()) - 1.0);
                        s.curves.push(Curve {
                            name: "kinetic_energy".into(),
                            points: t.iter().zip(&ke).map(|(t, e)| (*t, e / k0)).collect(),
                        });
                    }
                }
            }
            Kind::Hydrostatic => {
                if let Some(sc) = &hs {
                    let names = ("max_speed", "p_bottom", "surface");
                    if let Some(f) = RestFigures::from_recording(rec, names, sc, scene.dx) {
                        s.metrics.insert("max_speed".into(), f.max_speed);
                        s.metrics
                            .insert("bottom_pressure_drift".into(), f.bottom_pressure_drift);
                        s.metrics.insert("surface_drift".into(), f.surface_drift);
                    }
                }
            }
            Kind::Channel { flow, y0 } => {
                // The body force of the Poiseuille flow does work on the periodic
                // fluid: the mechanical energy is not a conserved figure here.
                s.energy_error = None;
                flows::score_channel(flow, *y0, scene, rec, &mut s)
            }
            Kind::Cavity(c) => c.score(scene, rec, &mut s),
            Kind::Wave(w) => w.score(rec, &mut s),
            Kind::Drop(d) => drops::score(d, scene, rec, &mut s),
            Kind::Cylinder(c) => c.score(rec, &mut s),
            Kind::Acoustic => {
                if let Some(sc) = &hs {
                    let c0 = scene.fluid.sound_speed.c0();
                    let (lo, hi) = acoustics::band(c0, sc.height);
                    let f_ac = 2.0 * lo;
                    for p in &scene.probes {
                        let (Probe::Pressure { name, .. }, Some(v)) = (p, rec.probe(p.name()))
                        else {
                            continue;
                        };
                        if let Some(spec) = acoustics::spectrum(&t, &v, 0.05 * sc.pressure) {
                            let a = acoustics::band_rms(&spec, lo, hi) / sc.pressure;
                            s.metrics.insert(format!("acoustic_{name}"), a);
                            s.curves.push(Curve {
                                name: format!("spectrum_{name}"),
                                points: spec
                                    .iter()
                                    .map(|(f, a)| (f / f_ac, a / sc.pressure))
                                    .collect(),
                            });
                        }
                    }
                }
            }
            Kind::Generic => {
                if let Some(e) = s.energy_error {
                    s.metrics.insert("energy_error_abs".into(), e.abs());
                }
            }
        }
        s
    }
}

fn taylor_green(scene: &Scene) -> TaylorGreen {
    TaylorGreen {
        u: 1.0,
        re: 1.0 / scene.fluid.viscosity,
        rho0: scene.fluid.rho0,
    }
}
