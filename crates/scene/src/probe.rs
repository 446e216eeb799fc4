//! Probes of a scene: what a run measures at every output time.
//!
//! Point values are kernel interpolations of the fluid particles,
//! Shepard-normalised (Shepard 1968; Monaghan 2005, Rep. Prog. Phys. 68:1703,
//! §2):
//!
//!   f(x) = Σ_j f_j W(x − x_j, h) V_j / Σ_j W(x − x_j, h) V_j,   V_j = m_j / ρ_j,
//!
//! over the fluid particles j within the kernel support of x. The denominator,
//! the kernel sum Γ(x) = Σ_j W(x − x_j, h) V_j, is 1 inside the fluid and falls to
//! about ½ at a free surface; a wave gauge reports where Γ crosses a threshold
//! (½ by default) along its segment, as DualSPHysics's MeasureTool gauges do
//! (Domínguez et al. 2022, Comput. Part. Mech. 9:867–895).

use serde::Deserialize;

/// A fluid field a point or line probe interpolates.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Deserialize)]
pub enum ProbeField {
    /// Pressure p.
    Pressure,
    /// Density ρ.
    Density,
    /// Velocity component u_x.
    Ux,
    /// Velocity component u_y.
    Uy,
    /// Velocity component u_z (3D).
    Uz,
    /// |u| of the interpolated velocity.
    Speed,
    /// The kernel sum Γ = Σ_j W V_j itself (not normalised): 1 inside the fluid,
    /// about ½ at a free surface, 0 outside.
    KernelSum,
}

impl ProbeField {
    /// Column name in `probes/NAME.csv`.
    pub fn column(self) -> &'static str {
        match self {
            ProbeField::Pressure => "p",
            ProbeField::Density => "rho",
            ProbeField::Ux => "ux",
            ProbeField::Uy => "uy",
            ProbeField::Uz => "uz",
            ProbeField::Speed => "speed",
            ProbeField::KernelSum => "kernel_sum",
        }
    }
}

/// Default kernel-sum threshold of a wave gauge.
pub const GAUGE_THRESHOLD: f64 = 0.5;

/// A probe.
#[derive(Clone, Debug, Deserialize)]
pub enum Probe {
    /// Shepard-interpolated fluid pressure at a point (0 where no fluid
    /// particle is within the kernel support).
    Pressure {
        /// Column name.
        name: String,
        /// Position.
        at: Vec<f64>,
    },
    /// Shepard-interpolated value of a fluid field at a point (NaN where no
    /// fluid particle is within the kernel support).
    Point {
        /// Column name.
        name: String,
        /// Position.
        at: Vec<f64>,
        /// The field.
        field: ProbeField,
    },
    /// `points` points evenly spaced from `from` to `to` (both included), each
    /// field Shepard-interpolated at each: written to `probes/NAME.csv`, a row
    /// per output time, columns `time` then `<field>_<k>` for every field and
    /// point k = 0 … points − 1 (field by field).
    Line {
        /// File name (`probes/NAME.csv`).
        name: String,
        /// First point.
        from: Vec<f64>,
        /// Last point.
        to: Vec<f64>,
        /// Number of points (≥ 2).
        points: usize,
        /// Fields, in column order.
        fields: Vec<ProbeField>,
    },
    /// Wave gauge: the free-surface elevation on the segment from `from` to
    /// `to` (usually vertical). The kernel sum Γ is sampled every `step` from
    /// the upper end down; the value is the vertical coordinate (the last
    /// axis) where Γ first reaches `threshold`, interpolated linearly between
    /// the two samples around it — the upper end if Γ reaches it there, the
    /// lower end if nowhere.
    Gauge {
        /// Column name.
        name: String,
        /// One end.
        from: Vec<f64>,
        /// The other end.
        to: Vec<f64>,
        /// Sample spacing (default Δx/4).
        #[serde(default)]
        step: Option<f64>,
        /// Kernel-sum threshold of the surface (default ½).
        #[serde(default)]
        threshold: Option<f64>,
    },
    /// Surge front: the largest coordinate of a fluid particle along an axis.
    Front {
        /// Column name.
        name: String,
        /// Axis (default 0).
        #[serde(default)]
        axis: usize,
    },
    /// Semi-axis along `axis` of the ellipse (ellipsoid in 3D) with the second
    /// moment of the fluid particles: √((d + 2) σ²), σ² the variance of their
    /// coordinate (each particle counted once), d the dimension — the semi-axis
    /// itself for a uniformly filled ellipse or ellipsoid (a drop).
    SemiAxis {
        /// Column name.
        name: String,
        /// Axis (0 = x).
        axis: usize,
    },
    /// Water height: the highest fluid particle within Δx of the vertical line
    /// at x, plus Δx/2.
    WaterHeight {
        /// Column name.
        name: String,
        /// Abscissa.
        x: f64,
    },
    /// Kinetic energy Σ ½ m |u|².
    KineticEnergy {
        /// Column name.
        name: String,
    },
    /// Potential energy of the body forces.
    PotentialEnergy {
        /// Column name.
        name: String,
    },
    /// Total fluid mass.
    TotalMass {
        /// Column name.
        name: String,
    },
    /// Largest fluid particle speed max |u_i|.
    MaxSpeed {
        /// Column name.
        name: String,
    },
    /// Force of the fluid on the wall particles inside the box [min, max] (a
    /// body), component along `axis`: minus the scheme's momentum terms of the
    /// fluid–wall pairs, Σ_i m_i Σ_j∈body (du_i/dt)_ij.
    Force {
        /// Column name.
        name: String,
        /// Lower corner of the box holding the body.
        min: Vec<f64>,
        /// Upper corner.
        max: Vec<f64>,
        /// Component (0 = x).
        #[serde(default)]
        axis: usize,
    },
}

/// A parameter error of a probe: the field (relative to the probe) and what
/// was expected.
pub type ProbeError = (String, String);

impl Probe {
    /// Column name (the file name of a line probe).
    pub fn name(&self) -> &str {
        match self {
            Probe::Pressure { name, .. }
            | Probe::Point { name, .. }
            | Probe::Line { name, .. }
            | Probe::Gauge { name, .. }
            | Probe::Front { name, .. }
            | Probe::SemiAxis { name, .. }
            | Probe::WaterHeight { name, .. }
            | Probe::KineticEnergy { name }
            | Probe::PotentialEnergy { name }
            | Probe::TotalMass { name }
            | Probe::MaxSpeed { name }
            | Probe::Force { name, .. } => name,
        }
    }

    /// Whether the probe is a column of `series.csv` (every probe but a line,
    /// which has its own file).
    pub fn in_series(&self) -> bool {
        !matches!(self, Probe::Line { .. })
    }

    /// What the probe is, for `summary.json`.
    pub fn kind(&self) -> &'static str {
        match self {
            Probe::Pressure { .. } => "pressure",
            Probe::Point { .. } => "point",
            Probe::Line { .. } => "line",
            Probe::Gauge { .. } => "gauge",
            Probe::Front { .. } => "front",
            Probe::SemiAxis { .. } => "semi_axis",
            Probe::WaterHeight { .. } => "water_height",
            Probe::KineticEnergy { .. } => "kinetic_energy",
            Probe::PotentialEnergy { .. } => "potential_energy",
            Probe::TotalMass { .. } => "total_mass",
            Probe::MaxSpeed { .. } => "max_speed",
            Probe::Force { .. } => "force",
        }
    }

    /// The points the probe is placed at, by field name (`at`, or a segment's
    /// `from` and `to`), for the check that they lie in the domain.
    pub fn positions(&self) -> Vec<(&'static str, &[f64])> {
        match self {
            Probe::Pressure { at, .. } | Probe::Point { at, .. } => vec![("at", at)],
            Probe::Line { from, to, .. } | Probe::Gauge { from, to, .. } => {
                vec![("from", from), ("to", to)]
            }
            _ => Vec::new(),
        }
    }

    /// The points of a line probe, k = 0 … points − 1, evenly from `from` to
    /// `to` (both included); empty for other probes.
    pub fn line_points(&self) -> Vec<Vec<f64>> {
        match self {
            Probe::Line {
                from, to, points, ..
            } => {
                let n = (*points).max(2);
                (0..n)
                    .map(|k| {
                        let f = k as f64 / (n - 1) as f64;
                        from.iter().zip(to).map(|(a, b)| a + (b - a) * f).collect()
                    })
                    .collect()
            }
            _ => Vec::new(),
        }
    }

    /// The column headers of a line probe's file after `time`: `<field>_<k>`.
    pub fn line_columns(&self) -> Vec<String> {
        match self {
            Probe::Line { points, fields, .. } => fields
                .iter()
                .flat_map(|f| (0..*points).map(move |k| format!("{}_{k}", f.column())))
                .collect(),
            _ => Vec::new(),
        }
    }

    /// The probe's own parameter checks in a scene of dimension `dim`
    /// (positions, axes, counts); the name and the scene-wide checks are the
    /// scene's.
    pub fn check(&self, dim: usize) -> Vec<ProbeError> {
        let mut e = Vec::new();
        let vector = |v: &[f64], field: &str, e: &mut Vec<ProbeError>| {
            if v.len() != dim || !v.iter().all(|x| x.is_finite()) {
                e.push((
                    field.into(),
                    format!("expected {dim} finite numbers (the scene's dimension), found {v:?}"),
                ));
            }
        };
        let axis = |a: usize, e: &mut Vec<ProbeError>| {
            if a >= dim {
                e.push(("axis".into(), format!("expected an axis below {dim}")));
            }
        };
        let field = |f: ProbeField, path: &str, e: &mut Vec<ProbeError>| {
            if f == ProbeField::Uz && dim < 3 {
                e.push((path.into(), "Uz needs a 3D scene; expected Ux or Uy".into()));
            }
        };
        match self {
            Probe::Pressure { at, .. } => vector(at, "at", &mut e),
            Probe::Point { at, field: f, .. } => {
                vector(at, "at", &mut e);
                field(*f, "field", &mut e);
            }
            Probe::Line {
                name,
                from,
                to,
                points,
                fields,
            } => {
                vector(from, "from", &mut e);
                vector(to, "to", &mut e);
                if *points < 2 {
                    e.push((
                        "points".into(),
                        format!("expected at least 2, found {points}"),
                    ));
                }
                if fields.is_empty() {
                    e.push(("fields".into(), "expected at least one field".into()));
                }
                for (k, f) in fields.iter().enumerate() {
                    field(*f, &format!("fields[{k}]"), &mut e);
                    if fields[..k].contains(f) {
                        e.push((format!("fields[{k}]"), format!("{f:?} is listed twice")));
                    }
                }
                let file_name = name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c))
                    && !name.starts_with('.');
                if !file_name {
                    e.push((
                        "name".into(),
                        "a line probe's name is its file name: expected letters, digits, `_`, `-` or `.`, not starting with `.`".into(),
                    ));
                }
            }
            Probe::Gauge {
                from,
                to,
                step,
                threshold,
                ..
            } => {
                vector(from, "from", &mut e);
                vector(to, "to", &mut e);
                if from.len() == dim && from == to {
                    e.push(("to".into(), "expected an end other than `from`".into()));
                }
                if let Some(s) = step {
                    if !(s.is_finite() && *s > 0.0) {
                        e.push((
                            "step".into(),
                            format!("expected a positive spacing, found {s}"),
                        ));
                    }
                }
                if let Some(t) = threshold {
                    if !(*t > 0.0 && *t < 1.0) {
                        e.push((
                            "threshold".into(),
                            format!("expected a kernel sum between 0 and 1, found {t}"),
                        ));
                    }
                }
            }
            Probe::Front { axis: a, .. } | Probe::SemiAxis { axis: a, .. } => axis(*a, &mut e),
            Probe::Force {
                min, max, axis: a, ..
            } => {
                vector(min, "min", &mut e);
                vector(max, "max", &mut e);
                axis(*a, &mut e);
            }
            Probe::WaterHeight { .. }
            | Probe::KineticEnergy { .. }
            | Probe::PotentialEnergy { .. }
            | Probe::TotalMass { .. }
            | Probe::MaxSpeed { .. } => {}
        }
        e
    }
}

impl crate::Scene {
    /// The probes that are columns of `series.csv`, in column order.
    pub fn series_probes(&self) -> impl Iterator<Item = &Probe> {
        self.probes.iter().filter(|p| p.in_series())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Probe {
        ron::Options::default()
            .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
            .from_str(text)
            .expect("a probe")
    }

    #[test]
    fn line_columns_are_field_by_field() {
        let p =
            parse("Line(name: \"l\", from: [0, 0], to: [1, 0], points: 3, fields: [Ux, Pressure])");
        assert_eq!(
            p.line_columns(),
            ["ux_0", "ux_1", "ux_2", "p_0", "p_1", "p_2"]
        );
        assert!(!p.in_series());
        assert!(p.check(2).is_empty());
    }

    #[test]
    fn checks_name_the_field() {
        let fields =
            |p: &Probe, dim| -> Vec<String> { p.check(dim).into_iter().map(|e| e.0).collect() };
        let l = parse("Line(name: \"../x\", from: [0, 0], to: [1], points: 1, fields: [Uz, Uz])");
        assert_eq!(
            fields(&l, 2),
            [
                "to",
                "points",
                "fields[0]",
                "fields[1]",
                "fields[1]",
                "name"
            ]
        );
        let g = parse("Gauge(name: \"g\", from: [0.5, 0], to: [0.5, 0], step: 0, threshold: 1.5)");
        assert_eq!(fields(&g, 2), ["to", "step", "threshold"]);
        let p = parse("Point(name: \"p\", at: [0, 0, 0], field: Uz)");
        assert!(p.check(3).is_empty());
        assert_eq!(fields(&p, 2), ["at", "field"]);
    }
}
