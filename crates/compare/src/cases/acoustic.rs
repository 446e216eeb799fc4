//! The acoustic content of a pressure signal, for `dambreak-obstacle` (the seed's
//! acoustic-damper example).
//!
//! A weakly-compressible fluid body rings at its acoustic modes after an impact: a
//! layer of depth d over a floor at f = c0/(4d), the tank's length-wise modes at
//! c0/(2 L_tank). With d ≤ H (the initial column height) and L_tank = 2H these start
//! at f_ac = c0/(4H). The **low-frequency acoustic content** of a probe is the RMS of
//! its pressure in the band [f_ac/2, 4 f_ac] (depths down to H/4), scaled by ρ0 g H:
//!
//! A_p = √( 2 Σ_{f_m ∈ band} |P̂_m|² ) / (n √⟨w²⟩) / (ρ0 g H),
//! P̂_m = Σ_k w_k (p_k − a − b t_k) e^{−2πi m k/n},   w_k = sin²(π k/(n − 1)),
//!
//! over the samples from the first time the probe is wet (p > 0.05 ρ0 g H) to the end:
//! the linear trend a + b t (least squares) is removed and a Hann window applied, so
//! that the slow hydrodynamic load does not leak into the band; for a sine of
//! amplitude A in the band A_p = A/√2/(ρ0 g H). With U = √(2gH) and c0 = U/Ma,
//! f_ac √(H/g) = √2/(4 Ma) = 3.5 at Ma = 0.1: the band starts at 1.8 cycles per
//! hydrodynamic time √(H/g), above the slow load. The impact itself is broadband and
//! adds to A_p the same way for
//! every scheme, so A_p ranks the acoustic noise the schemes leave. The particle-scale
//! part is the noise index of `sph_solver::metrics`, reported beside it.
//!
//! As the case `Acoustic`: the figures `acoustic_<probe>` (A_p) and
//! `noise_<probe>` of each pressure probe, and the probes' amplitude spectra
//! (`spectrum_<probe>.png`, frequency over f_ac).

use super::{CaseInfo, CaseModel, Curve, CurvePlot, Scores};
use sph_scene::Probe;
use sph_solver::{hydrostatic_scales, Recorder};

/// The case scored by the acoustic content of its pressure probes.
#[derive(Copy, Clone, Debug)]
pub struct Acoustic;

impl CaseModel for Acoustic {
    fn probe_noise(&self) -> bool {
        true
    }

    fn primary(&self) -> (String, String) {
        ("acoustic_P1".into(), "acoustic RMS at P1 / ρ0gH".into())
    }

    fn plots(&self, case: &CaseInfo) -> Vec<CurvePlot> {
        let mut v = case.probe_plots();
        let spectra: Vec<CurvePlot> = v
            .iter()
            .map(|p| CurvePlot {
                curve: format!("spectrum_{}", p.curve),
                title: format!("{}: amplitude spectrum at {}", case.name, p.curve),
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

    fn score(&self, case: &CaseInfo, rec: &Recorder, s: &mut Scores) {
        let Some(sc) = hydrostatic_scales(case.scene) else {
            return;
        };
        let t = rec.times();
        let c0 = case.scene.fluid.sound_speed.c0();
        let (lo, hi) = band(c0, sc.height);
        let f_ac = 2.0 * lo;
        for p in &case.scene.probes {
            let (Probe::Pressure { name, .. }, Some(v)) = (p, rec.probe(p.name())) else {
                continue;
            };
            if let Some(spec) = spectrum(&t, &v, 0.05 * sc.pressure) {
                let a = band_rms(&spec, lo, hi) / sc.pressure;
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

/// The band [f_lo, f_hi] (Hz) of the acoustic content, from c0 and H.
pub fn band(c0: f64, h: f64) -> (f64, f64) {
    let f_ac = c0 / (4.0 * h);
    (0.5 * f_ac, 4.0 * f_ac)
}

/// The wet part of a uniformly sampled signal, detrended (least-squares line) and
/// Hann-windowed: x_k = w_k (p_k − a − b t_k).
#[derive(Clone, Debug)]
pub struct Windowed {
    /// Windowed samples.
    pub x: Vec<f64>,
    /// Sampling interval.
    pub dt: f64,
    /// ⟨w⟩, the window's coherent gain.
    pub w_mean: f64,
    /// ⟨w²⟩.
    pub w2: f64,
}

/// The wet part (from the first sample above `wet`) of p(t), detrended and
/// windowed; `None` with fewer than 16 wet samples.
pub fn windowed(t: &[f64], p: &[f64], wet: f64) -> Option<Windowed> {
    let n0 = t.len().min(p.len());
    let start = (0..n0).find(|&k| p[k] > wet)?;
    let (t, p) = (&t[start..n0], &p[start..n0]);
    let n = t.len();
    if n < 16 {
        return None;
    }
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    // Least-squares line.
    let pts: Vec<(f64, f64)> = t.iter().copied().zip(p.iter().copied()).collect();
    let (b, tm, pm) = sph_solver::metrics::line_fit(&pts)?;
    let (mut w1, mut w2) = (0.0, 0.0);
    let x = (0..n)
        .map(|k| {
            let w = (std::f64::consts::PI * k as f64 / (n - 1) as f64)
                .sin()
                .powi(2);
            w1 += w;
            w2 += w * w;
            w * (p[k] - pm - b * (t[k] - tm))
        })
        .collect();
    Some(Windowed {
        x,
        dt,
        w_mean: w1 / n as f64,
        w2: w2 / n as f64,
    })
}

impl Windowed {
    /// |Σ_k x_k e^{−2πi f k Δt}| at any frequency f (bins and between them).
    pub fn dft(&self, f: f64) -> f64 {
        let (mut re, mut im) = (0.0, 0.0);
        let step = -2.0 * std::f64::consts::PI * f * self.dt;
        for (k, xk) in self.x.iter().enumerate() {
            let (s, c) = (step * k as f64).sin_cos();
            re += xk * c;
            im += xk * s;
        }
        (re * re + im * im).sqrt()
    }

    /// Amplitude A of a sine A sin(2πft) at f: 2 |X(f)| / (n ⟨w⟩).
    pub fn sine_amplitude(&self, f: f64) -> f64 {
        2.0 * self.dft(f) / (self.x.len() as f64 * self.w_mean)
    }
}

/// The windowed, detrended one-sided amplitude spectrum of the wet part of a
/// uniformly sampled signal: (frequency, |P̂_m|·2/(n √⟨w²⟩)) for 0 < m < n/2, the
/// amplitude of a sine on bin m. `None` with fewer than 16 wet samples.
pub fn spectrum(t: &[f64], p: &[f64], wet: f64) -> Option<Vec<(f64, f64)>> {
    let w = windowed(t, p, wet)?;
    let n = w.x.len();
    let norm = 2.0 / (n as f64 * w.w2.sqrt());
    Some(
        (1..n.div_ceil(2))
            .map(|m| {
                let f = m as f64 / (n as f64 * w.dt);
                (f, w.dft(f) * norm)
            })
            .collect(),
    )
}

/// RMS of the part of the signal in [f_lo, f_hi], from its amplitude spectrum.
pub fn band_rms(spectrum: &[(f64, f64)], f_lo: f64, f_hi: f64) -> f64 {
    let s: f64 = spectrum
        .iter()
        .filter(|(f, _)| *f >= f_lo && *f <= f_hi)
        .map(|(_, a)| a * a)
        .sum();
    // A sine of amplitude A: RMS A/√2.
    (0.5 * s).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    fn signal(f: impl Fn(f64) -> f64) -> (Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..1000).map(|k| k as f64 * 1e-3).collect();
        let p = t.iter().map(|t| f(*t)).collect();
        (t, p)
    }

    #[test]
    fn a_sine_in_the_band_gives_its_rms_and_a_ramp_gives_nothing() {
        // Band [10, 80] Hz; a 30 Hz sine of amplitude 50 on a slow load 1000 + 2000 t.
        let (t, p) = signal(|t| 1000.0 + 2000.0 * t + 50.0 * (2.0 * PI * 30.0 * t).sin());
        let s = spectrum(&t, &p, 1.0).unwrap();
        assert_relative_eq!(
            band_rms(&s, 10.0, 80.0),
            50.0 / 2f64.sqrt(),
            max_relative = 0.03
        );
        // Out of the band: below 5 % of it.
        let (t, p) = signal(|t| 1000.0 + 2000.0 * t + 50.0 * (2.0 * PI * 200.0 * t).sin());
        let s = spectrum(&t, &p, 1.0).unwrap();
        assert!(band_rms(&s, 10.0, 80.0) < 0.05 * 50.0 / 2f64.sqrt());
        // A slow hydrodynamic load alone (a half-sine of 1 s and a ramp).
        let (t, p) = signal(|t| 1000.0 * (PI * t).sin() + 300.0 * t);
        let s = spectrum(&t, &p, 1.0).unwrap();
        assert!(band_rms(&s, 10.0, 80.0) < 0.01 * 1000.0);
    }

    #[test]
    fn the_band_follows_the_quarter_wave_mode() {
        let (lo, hi) = band(24.0, 0.3);
        assert_relative_eq!(lo, 10.0);
        assert_relative_eq!(hi, 80.0);
    }
}
