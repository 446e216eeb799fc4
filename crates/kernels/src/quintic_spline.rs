//! Quintic B-spline kernel M6 (Morris, Fox & Zhu 1997), support 3h:
//!
//! f(q) = (3 − q)⁵₊ − 6 (2 − q)⁵₊ + 15 (1 − q)⁵₊,  σ_2 = 7/(478π), σ_3 = 1/(120π),
//!
//! where (x)₊ = max(x, 0).
//! Reference: J. P. Morris, P. J. Fox & Y. Zhu, "Modeling low Reynolds number
//! incompressible flows using SPH", J. Comput. Phys. 136 (1997) 214–226.

use crate::{kernel_accessors, kernel_storage, Kernel};
use std::f64::consts::PI;

kernel_storage!(QuinticSpline);

impl Kernel for QuinticSpline {
    const NAME: &'static str = "quintic-spline";
    const KIND: crate::KernelKind = crate::KernelKind::QuinticSpline;
    const SUPPORT: f64 = 3.0;
    const H_OVER_DX: (f64, f64) = (0.8, 2.0);
    fn sigma(dim: usize) -> f64 {
        if dim == 2 {
            7.0 / (478.0 * PI)
        } else {
            1.0 / (120.0 * PI)
        }
    }
    #[inline(always)]
    fn shape(q: f64) -> (f64, f64) {
        if q >= 3.0 {
            return (0.0, 0.0);
        }
        let mut f = 0.0;
        let mut df = 0.0;
        for (c, edge) in [(1.0, 3.0), (-6.0, 2.0), (15.0, 1.0)] {
            let b: f64 = edge - q;
            if b > 0.0 {
                let b4 = b * b * b * b;
                f += c * b4 * b;
                df -= 5.0 * c * b4;
            }
        }
        (f, df)
    }
    kernel_accessors!();
}
