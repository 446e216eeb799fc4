//! Figures computed from the recorded time series of a run.
//!
//! **Pressure noise index** of a pressure probe: the RMS of the pressure minus its
//! centred moving average, scaled by the hydrostatic pressure ρ0 g H of the
//! initial fluid height,
//!
//! N_p = √( ⟨ (p(t) − p̄_τ(t))² ⟩_t ) / (ρ0 g H),
//! p̄_τ(t) = mean of p over [t − τ/2, t + τ/2],   τ = 0.1 √(H/g),
//!
//! over the samples from the first time the probe is wet (p > 0.05 ρ0 g H: the
//! impact, for a wall probe of a dam break) to the end, excluding the half-window at
//! each end. The moving average keeps the impact and the slow sloshing, so N_p
//! measures the high-frequency (acoustic and particle-scale) part only: 0 for a
//! smooth signal, ≈ A/√2/(ρ0 g H) for a superposed oscillation of amplitude A and
//! period ≪ τ. With outputs every Δt_out, oscillations faster than 2Δt_out are
//! aliased but still counted (the RMS of a sampled sine does not depend on the
//! sampling phase).

/// The noise index of `p` sampled at times `t`, for the scale ρ0 g H = `p_ref` and
/// the window `tau`; `None` when the probe is never wet or too few samples remain.
pub fn pressure_noise_index(t: &[f64], p: &[f64], p_ref: f64, tau: f64) -> Option<f64> {
    let n = t.len().min(p.len());
    let start = (0..n).find(|&k| p[k] > 0.05 * p_ref)?;
    let (mut sum, mut count) = (0.0, 0usize);
    let means = centred_moving_average(&t[start..n], &p[start..n], tau);
    for (k, mean) in means.iter().enumerate() {
        if let Some(mean) = mean {
            let d = p[start + k] - mean;
            sum += d * d;
            count += 1;
        }
    }
    (count >= 3).then(|| (sum / count as f64).sqrt() / p_ref)
}

/// The centred moving average of v(t) over windows of width `tau`; `None` within
/// τ/2 of either end, where the window is cut.
pub fn centred_moving_average(t: &[f64], v: &[f64], tau: f64) -> Vec<Option<f64>> {
    let n = t.len().min(v.len());
    let half = 0.5 * tau;
    let mut out = vec![None; n];
    // Window bounds move monotonically: O(n) with a running sum.
    let (mut lo, mut hi, mut acc) = (0, 0, 0.0);
    for k in 0..n {
        if t[k] - t[0] < half || t[n - 1] - t[k] < half {
            continue;
        }
        while hi < n && t[hi] <= t[k] + half {
            acc += v[hi];
            hi += 1;
        }
        while t[lo] < t[k] - half {
            acc -= v[lo];
            lo += 1;
        }
        out[k] = Some(acc / (hi - lo) as f64);
    }
    out
}

/// The noise index of every `Pressure` probe of a scene over recorded rows (time,
/// probe values in the scene's order), with the scene's ρ0 g H and τ = 0.1 √(H/g).
/// Empty without gravity.
pub fn pressure_noise(
    scene: &sph_scene::Scene,
    rows: &[(f64, Vec<f64>)],
) -> std::collections::BTreeMap<String, f64> {
    let mut out = std::collections::BTreeMap::new();
    let Some(sc) = crate::hydrostatic_scales(scene) else {
        return out;
    };
    let t: Vec<f64> = rows.iter().map(|(t, _)| *t).collect();
    for (k, probe) in scene.series_probes().enumerate() {
        if let sph_scene::Probe::Pressure { name, .. } = probe {
            let p: Vec<f64> = rows.iter().map(|(_, v)| v[k]).collect();
            if let Some(n) = pressure_noise_index(&t, &p, sc.pressure, 0.1 * sc.time) {
                out.insert(name.clone(), n);
            }
        }
    }
    out
}

/// The median of a list (the mean of the middle two for an even length; NaN
/// when empty).
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Least-squares line through `points`: (slope, mean x, mean y), the line being
/// y = mean y + slope (x − mean x). `None` with fewer than two distinct abscissae.
pub fn line_fit(points: &[(f64, f64)]) -> Option<(f64, f64, f64)> {
    let n = points.len() as f64;
    if points.len() < 2 {
        return None;
    }
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let (num, den) = points.iter().fold((0.0, 0.0), |(a, b), (x, y)| {
        (a + (x - mx) * (y - my), b + (x - mx) * (x - mx))
    });
    (den > 0.0).then(|| (num / den, mx, my))
}

/// Mean spacing of the up-crossings of `level` by v(t) (linearly interpolated
/// between samples): the period of an oscillation. `None` with fewer than two.
pub fn up_crossing_period(t: &[f64], v: &[f64], level: f64) -> Option<f64> {
    let mut ups = Vec::new();
    for k in 1..v.len().min(t.len()) {
        let (a, b) = (v[k - 1] - level, v[k] - level);
        if a < 0.0 && b >= 0.0 {
            ups.push(t[k - 1] + (t[k] - t[k - 1]) * (-a) / (b - a));
        }
    }
    (ups.len() >= 2).then(|| (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn series(f: impl Fn(f64) -> f64) -> (Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..4000).map(|k| k as f64 * 1e-3).collect();
        let p = t.iter().map(|&t| f(t)).collect();
        (t, p)
    }

    #[test]
    fn a_smooth_signal_has_no_noise() {
        // Slow rise and sloshing, well resolved by the window.
        let (t, p) = series(|t| 1000.0 * (1.0 + 0.3 * (0.5 * t).sin()));
        let n = pressure_noise_index(&t, &p, 1000.0, 0.1).unwrap();
        assert!(n < 1e-4, "smooth signal: N = {n}");
    }

    #[test]
    fn a_fast_oscillation_gives_its_rms() {
        // 50 Hz noise of amplitude 0.1 p_ref on a slow signal: N = 0.1/√2.
        let (t, p) = series(|t| {
            1000.0
                * (1.0
                    + 0.3 * (0.5 * t).sin()
                    + 0.1 * (2.0 * std::f64::consts::PI * 50.0 * t).sin())
        });
        let n = pressure_noise_index(&t, &p, 1000.0, 0.1).unwrap();
        assert_relative_eq!(n, 0.1 / 2f64.sqrt(), max_relative = 0.02);
    }

    #[test]
    fn a_dry_probe_has_no_index() {
        let (t, p) = series(|_| 0.0);
        assert_eq!(pressure_noise_index(&t, &p, 1000.0, 0.1), None);
    }

    #[test]
    fn a_line_and_a_sine_are_recovered() {
        let pts: Vec<(f64, f64)> = (0..10).map(|k| (k as f64, 3.0 - 0.5 * k as f64)).collect();
        let (slope, mx, my) = super::line_fit(&pts).unwrap();
        assert!((slope + 0.5).abs() < 1e-14 && (my - (3.0 - 0.5 * mx)).abs() < 1e-14);
        assert!(super::line_fit(&[(1.0, 2.0), (1.0, 3.0)]).is_none());
        let t: Vec<f64> = (0..2000).map(|k| k as f64 * 1e-3).collect();
        let v: Vec<f64> = t
            .iter()
            .map(|t| (2.0 * std::f64::consts::PI * t / 0.3).sin())
            .collect();
        let p = super::up_crossing_period(&t, &v, 0.0).unwrap();
        assert!((p - 0.3).abs() < 1e-6, "{p}");
    }
}
