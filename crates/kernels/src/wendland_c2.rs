//! Wendland C2 kernel (Wendland 1995), support 2h:
//!
//! W(q) = σ_d / h^d (1 − q/2)⁴ (2q + 1),  0 ≤ q ≤ 2,
//! σ_2 = 7/(4π), σ_3 = 21/(16π);  f'(q) = −5 q (1 − q/2)³.
//!
//! Reference: H. Wendland, "Piecewise polynomial, positive definite and compactly
//! supported radial functions of minimal degree", Adv. Comput. Math. 4 (1995) 389–396.

use crate::{kernel_accessors, kernel_storage, Kernel};
use std::f64::consts::PI;

kernel_storage!(WendlandC2);

impl Kernel for WendlandC2 {
    const NAME: &'static str = "wendland-c2";
    const KIND: crate::KernelKind = crate::KernelKind::WendlandC2;
    const SUPPORT: f64 = 2.0;
    const H_OVER_DX: (f64, f64) = (1.0, 3.0);
    fn sigma(dim: usize) -> f64 {
        if dim == 2 {
            7.0 / (4.0 * PI)
        } else {
            21.0 / (16.0 * PI)
        }
    }
    #[inline(always)]
    fn shape(q: f64) -> (f64, f64) {
        let (f, g) = Self::shape_over_q(q);
        (f, q * g)
    }
    #[inline(always)]
    fn shape_over_q(q: f64) -> (f64, f64) {
        if q >= 2.0 {
            return (0.0, 0.0);
        }
        let a = 1.0 - 0.5 * q;
        let a3 = a * a * a;
        (a3 * a * (2.0 * q + 1.0), -5.0 * a3)
    }
    kernel_accessors!();
}
