//! Moment and derivative checks for every kernel, in 2D and 3D.

use super::*;
use approx::assert_relative_eq;
use proptest::prelude::*;

/// ∫ W dV and ∫ x W dV over a fine midpoint grid, for a kernel centred at `c`.
fn moments<K: Kernel>(dim: usize, c: [f64; 3]) -> (f64, [f64; 3]) {
    let h = 0.7;
    let k = K::new(h, dim);
    let rmax = k.radius();
    let n = if dim == 2 { 400 } else { 120 };
    let d = 2.0 * rmax / n as f64;
    let cell = d.powi(dim as i32);
    let mut m0 = 0.0;
    let mut m1 = [0.0; 3];
    let nz = if dim == 3 { n } else { 1 };
    for a in 0..n {
        for b in 0..n {
            for e in 0..nz {
                let p = [
                    -rmax + (a as f64 + 0.5) * d,
                    -rmax + (b as f64 + 0.5) * d,
                    if dim == 3 {
                        -rmax + (e as f64 + 0.5) * d
                    } else {
                        0.0
                    },
                ];
                let r = (0..3).map(|t| (p[t] - c[t]).powi(2)).sum::<f64>().sqrt();
                let w = k.w(r) * cell;
                m0 += w;
                for t in 0..3 {
                    m1[t] += w * (p[t] - c[t]);
                }
            }
        }
    }
    (m0, m1)
}

fn check_moments<K: Kernel>() {
    for dim in [2, 3] {
        let (m0, m1) = moments::<K>(dim, [0.013, -0.021, 0.0]);
        let tol = if dim == 2 { 2e-4 } else { 2e-3 };
        assert_relative_eq!(m0, 1.0, epsilon = tol);
        for m in m1 {
            assert!(m.abs() < tol, "{}: first moment {m} in {dim}D", K::NAME);
        }
    }
}

#[test]
fn wendland_c2_moments() {
    check_moments::<WendlandC2>();
}
#[test]
fn wendland_c4_moments() {
    check_moments::<WendlandC4>();
}
#[test]
fn cubic_spline_moments() {
    check_moments::<CubicSpline>();
}
#[test]
fn quintic_spline_moments() {
    check_moments::<QuinticSpline>();
}

fn check_derivative<K: Kernel>(r: f64, dim: usize) {
    let k = K::new(0.9, dim);
    let e = 1e-6;
    let fd = (k.w(r + e) - k.w(r - e)) / (2.0 * e);
    let scale = k.norms().1;
    assert!(
        (k.dw(r) - fd).abs() <= 1e-6 * scale,
        "{} dW/dr({r}) = {} vs finite difference {fd}",
        K::NAME,
        k.dw(r)
    );
}

proptest! {
    #[test]
    fn gradients_match_finite_differences(q in 0.001f64..2.999, dim in 2usize..4) {
        let r = q * 0.9;
        if q < 1.999 {
            check_derivative::<WendlandC2>(r, dim);
            check_derivative::<WendlandC4>(r, dim);
            if (q - 1.0).abs() > 1e-4 {
                check_derivative::<CubicSpline>(r, dim);
            }
        }
        if (q - 1.0).abs() > 1e-4 && (q - 2.0).abs() > 1e-4 {
            check_derivative::<QuinticSpline>(r, dim);
        }
    }
}

#[test]
fn compact_support_and_positivity() {
    fn check<K: Kernel>() {
        let k = K::new(1.0, 2);
        assert_eq!(k.w(K::SUPPORT), 0.0);
        assert_eq!(k.w(K::SUPPORT + 0.1), 0.0);
        assert!(k.w(0.0) > 0.0);
        assert!(k.dw(0.5) < 0.0);
    }
    check::<WendlandC2>();
    check::<WendlandC4>();
    check::<CubicSpline>();
    check::<QuinticSpline>();
}

proptest! {
    #[test]
    fn gradient_factor_matches_derivative_over_r(q in 0.001f64..2.999, dim in 2usize..4) {
        fn check<K: Kernel>(r: f64, dim: usize) {
            let k = K::new(0.8, dim);
            let (w, g) = k.w_dw_over_r(r);
            let (w2, dw) = k.w_dw(r);
            assert!((w - w2).abs() <= 1e-14 * k.norms().0);
            assert!((g * r - dw).abs() <= 1e-12 * k.norms().1, "{}: {} vs {}", K::NAME, g * r, dw);
        }
        let r = q * 0.8;
        check::<WendlandC2>(r, dim);
        check::<WendlandC4>(r, dim);
        check::<CubicSpline>(r, dim);
        check::<QuinticSpline>(r, dim);
    }
}
