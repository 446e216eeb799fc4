//! An in-memory observer, and the figures of the tank-at-rest test computed from
//! what it records.

use crate::probes::{Diagnostics, HydrostaticScales};
use crate::runner::{Observer, Snapshot};
use sph_core::Dim;

/// Keeps every diagnostics row and the fluid fields of the latest snapshot
/// (serialisable, so that a checkpointed run can keep its recording).
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Recorder {
    /// The rows, in time order.
    pub rows: Vec<Diagnostics>,
    /// Fluid particles of the latest snapshot.
    pub last: Option<FluidFields>,
    /// Keep every snapshot in [`Recorder::history`], not only the latest.
    pub keep_history: bool,
    /// Every snapshot, in time order, when [`Recorder::keep_history`] is set.
    pub history: Vec<FluidFields>,
}

/// Positions, velocities and pressures of the fluid particles at one time (x, y, z
/// order; unused axes zero).
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct FluidFields {
    /// Simulated time.
    pub t: f64,
    /// Positions.
    pub x: Vec<[f64; 3]>,
    /// Velocities.
    pub u: Vec<[f64; 3]>,
    /// Pressures.
    pub p: Vec<f64>,
}

impl<D: Dim> Observer<D> for Recorder {
    fn diagnostics(&mut self, d: &Diagnostics) -> std::io::Result<()> {
        self.rows.push(d.clone());
        Ok(())
    }
    fn snapshot(&mut self, t: f64, s: &Snapshot<'_, D>) -> std::io::Result<()> {
        let mut f = self.last.take().unwrap_or_default();
        f.t = t;
        f.x.clear();
        f.u.clear();
        f.p.clear();
        for i in 0..s.state.len() {
            if s.kind[i] == sph_core::Kind::Fluid {
                f.x.push(D::to_xyz(s.state.x[i]));
                f.u.push(D::to_xyz(s.state.u[i]));
                f.p.push(s.state.p[i]);
            }
        }
        if self.keep_history {
            self.history.push(f.clone());
        }
        self.last = Some(f);
        Ok(())
    }
}

impl Recorder {
    /// The time series of a probe.
    pub fn probe(&self, name: &str) -> Option<Vec<f64>> {
        self.rows
            .iter()
            .map(|r| r.probes.iter().find(|(n, _)| n == name).map(|(_, v)| *v))
            .collect()
    }
    /// Rows as (time, probe values), the form of [`crate::metrics::pressure_noise`].
    pub fn table(&self) -> Vec<(f64, Vec<f64>)> {
        self.rows
            .iter()
            .map(|r| (r.time, r.probes.iter().map(|(_, v)| *v).collect()))
            .collect()
    }
    /// The output times.
    pub fn times(&self) -> Vec<f64> {
        self.rows.iter().map(|r| r.time).collect()
    }
}

/// Figures of a fluid at rest (the hydrostatic tank): how far a scheme lets it move.
#[derive(Clone, Debug, serde::Serialize)]
pub struct RestFigures {
    /// Largest particle speed over the last fifth of the run, over √(gH).
    pub max_speed: f64,
    /// Change of the bottom pressure (mean of the last 5 % of the run minus the
    /// initial value), over ρ0 g H.
    pub bottom_pressure_drift: f64,
    /// Change of the free-surface height (same averaging), over Δx.
    pub surface_drift: f64,
    /// t √(g/H) reached.
    pub time: f64,
}

impl RestFigures {
    /// From a recording with `MaxSpeed`, bottom `Pressure` and `WaterHeight`
    /// probes (named in that order), the scene's scales and its spacing `dx`.
    pub fn from_recording(
        rec: &Recorder,
        probes: (&str, &str, &str),
        scales: &HydrostaticScales,
        dx: f64,
    ) -> Option<RestFigures> {
        let t = rec.times();
        let speed = rec.probe(probes.0)?;
        let pb = rec.probe(probes.1)?;
        let surf = rec.probe(probes.2)?;
        let end = *t.last()?;
        let tail = |v: &[f64], frac: f64| -> Vec<f64> {
            t.iter()
                .zip(v)
                .filter(|(tt, _)| **tt >= (1.0 - frac) * end)
                .map(|(_, x)| *x)
                .collect()
        };
        let mean = |v: Vec<f64>| v.iter().sum::<f64>() / v.len().max(1) as f64;
        let vmax = tail(&speed, 0.2).into_iter().fold(0.0, f64::max);
        Some(RestFigures {
            max_speed: vmax / scales.speed,
            bottom_pressure_drift: (mean(tail(&pb, 0.05)) - pb[0]) / scales.pressure,
            surface_drift: (mean(tail(&surf, 0.05)) - surf[0]) / dx,
            time: end / scales.time,
        })
    }
}
