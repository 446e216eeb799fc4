//! Kernel interpolation of the fluid at a point, and the free-surface
//! elevation of a wave gauge.
//!
//! Shepard-normalised interpolation (Shepard 1968; Monaghan 2005, Rep. Prog.
//! Phys. 68:1703, §2), over the fluid particles j within the kernel support:
//!
//!   f(x) = Σ_j f_j W(x − x_j, h) V_j / Γ(x),   Γ(x) = Σ_j W(x − x_j, h) V_j,   V_j = m_j / ρ_j.
//!
//! Γ is 1 inside the fluid (to the kernel's discretisation error) and about ½
//! at a free surface; a gauge reports where Γ falls below a threshold
//! (½ by default), as DualSPHysics's MeasureTool gauges do (Domínguez et al.
//! 2022, Comput. Part. Mech. 9:867–895).

use crate::simulation::Simulation;
use sph_core::{Dim, Kind, Shaped, Vector};
use sph_kernels::Kernel;
use sph_scene::ProbeField;

/// The kernel sums of the fluid at a point: Γ and Σ_j f_j W V_j of each field.
#[derive(Copy, Clone, Debug)]
pub struct Sample<D: Dim> {
    /// Γ = Σ_j W V_j.
    pub kernel_sum: f64,
    /// Σ_j p_j W V_j.
    pub p: f64,
    /// Σ_j ρ_j W V_j.
    pub rho: f64,
    /// Σ_j u_j W V_j.
    pub u: D::V,
}

impl<D: Dim> Sample<D> {
    /// The Shepard-normalised value of a field (Γ itself for
    /// [`ProbeField::KernelSum`]); NaN where no fluid particle is within the
    /// support.
    pub fn value(&self, field: ProbeField) -> f64 {
        let g = self.kernel_sum;
        match field {
            ProbeField::KernelSum => g,
            _ if g <= 0.0 => f64::NAN,
            ProbeField::Pressure => self.p / g,
            ProbeField::Density => self.rho / g,
            ProbeField::Ux => self.u.get(0) / g,
            ProbeField::Uy => self.u.get(1) / g,
            ProbeField::Uz if D::N > 2 => self.u.get(2) / g,
            ProbeField::Uz => 0.0,
            ProbeField::Speed => self.u.norm2().sqrt() / g,
        }
    }
}

/// The kernel sums of the fluid at `at`.
pub fn sample<D: Dim, K: Kernel, T: Shaped<D>>(sim: &Simulation<D, K, T>, at: D::V) -> Sample<D> {
    let s = &sim.state;
    let mut out = Sample {
        kernel_sum: 0.0,
        p: 0.0,
        rho: 0.0,
        u: D::V::ZERO,
    };
    sim.cells.for_each_near(&s.x, at, |j, _r, r2| {
        if sim.kind[j] == Kind::Fluid {
            let w = sim.kernel.w(r2.sqrt()) * s.m[j] / s.rho[j];
            out.kernel_sum += w;
            out.p += s.p[j] * w;
            out.rho += s.rho[j] * w;
            out.u += s.u[j] * w;
        }
    });
    out
}

/// The free-surface elevation on the segment `a`–`b`: Γ sampled every `step`
/// (the spacing rounded down to a whole number of intervals) from the upper
/// end down; the vertical coordinate (the last axis) where Γ first reaches
/// `threshold`, interpolated linearly between the samples around it; the upper
/// end's if Γ reaches it there, the lower end's if nowhere.
pub fn gauge<D: Dim, K: Kernel, T: Shaped<D>>(
    sim: &Simulation<D, K, T>,
    a: D::V,
    b: D::V,
    step: f64,
    threshold: f64,
) -> f64 {
    let up = D::N - 1;
    let (top, bottom) = if b.get(up) >= a.get(up) {
        (b, a)
    } else {
        (a, b)
    };
    let n = ((top - bottom).norm2().sqrt() / step).ceil().max(1.0) as usize;
    let at = |k: usize| top + (bottom - top) * (k as f64 / n as f64);
    let mut above = None;
    for k in 0..=n {
        let x = at(k);
        let g = sample(sim, x).kernel_sum;
        if g >= threshold {
            return match above {
                None => x.get(up),
                Some((xa, ga)) => {
                    let f = (threshold - ga) / (g - ga);
                    let xa: D::V = xa;
                    (xa + (x - xa) * f).get(up)
                }
            };
        }
        above = Some((x, g));
    }
    bottom.get(up)
}
