//! Wendland C4 kernel (Wendland 1995), support 2h:
//!
//! W(q) = σ_d / h^d (1 − q/2)⁶ (35/12 q² + 3q + 1),  0 ≤ q ≤ 2,
//! σ_2 = 9/(4π), σ_3 = 495/(256π);  f'(q) = −(14/3) q (1 + 5q/2) (1 − q/2)⁵.
//!
//! Reference: H. Wendland (1995), Adv. Comput. Math. 4, 389–396; normalisation as in
//! W. Dehnen & H. Aly, "Improving convergence in SPH simulations without pairing
//! instability", MNRAS 425 (2012) 1068–1082.

use crate::{kernel_accessors, kernel_storage, Kernel};
use std::f64::consts::PI;

kernel_storage!(WendlandC4);

impl Kernel for WendlandC4 {
    const NAME: &'static str = "wendland-c4";
    const KIND: crate::KernelKind = crate::KernelKind::WendlandC4;
    const SUPPORT: f64 = 2.0;
    const H_OVER_DX: (f64, f64) = (1.0, 3.0);
    fn sigma(dim: usize) -> f64 {
        if dim == 2 {
            9.0 / (4.0 * PI)
        } else {
            495.0 / (256.0 * PI)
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
        let a5 = a * a * a * a * a;
        (
            a5 * a * (35.0 / 12.0 * q * q + 3.0 * q + 1.0),
            -(14.0 / 3.0) * (1.0 + 2.5 * q) * a5,
        )
    }
    kernel_accessors!();
}
