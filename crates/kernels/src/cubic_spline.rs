//! Cubic B-spline kernel M4 (Monaghan & Lattanzio 1985), support 2h:
//!
//! f(q) = 1 − 3/2 q² + 3/4 q³  (0 ≤ q < 1),  f(q) = 1/4 (2 − q)³  (1 ≤ q < 2),
//! σ_2 = 10/(7π), σ_3 = 1/π.
//!
//! Reference: J. J. Monaghan & J. C. Lattanzio, "A refined particle method for
//! astrophysical problems", Astron. Astrophys. 149 (1985) 135–143.

use crate::{kernel_accessors, kernel_storage, Kernel};
use std::f64::consts::PI;

kernel_storage!(CubicSpline);

impl Kernel for CubicSpline {
    const NAME: &'static str = "cubic-spline";
    const KIND: crate::KernelKind = crate::KernelKind::CubicSpline;
    const SUPPORT: f64 = 2.0;
    const H_OVER_DX: (f64, f64) = (1.0, 2.0);
    fn sigma(dim: usize) -> f64 {
        if dim == 2 {
            10.0 / (7.0 * PI)
        } else {
            1.0 / PI
        }
    }
    #[inline(always)]
    fn shape(q: f64) -> (f64, f64) {
        if q >= 2.0 {
            (0.0, 0.0)
        } else if q >= 1.0 {
            let b = 2.0 - q;
            (0.25 * b * b * b, -0.75 * b * b)
        } else {
            (
                1.0 - 1.5 * q * q + 0.75 * q * q * q,
                -3.0 * q + 2.25 * q * q,
            )
        }
    }
    kernel_accessors!();
}
