//! The spatial dimension, chosen once as a type parameter.
//!
//! Every term, kernel and pass is generic over [`Dim`]; [`D2`] and [`D3`]
//! select glam's `DVec2`/`DMat2` or `DVec3`/`DMat3`. The same source runs in
//! both dimensions.

use glam::{DMat2, DMat3, DVec2, DVec3};
use std::fmt::Debug;
use std::ops::{Add, AddAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// Vector operations the solver needs from a glam vector type.
pub trait Vector:
    Copy
    + Debug
    + Default
    + PartialEq
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Neg<Output = Self>
    + Mul<f64, Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign<f64>
{
    /// The zero vector.
    const ZERO: Self;
    /// Scalar product.
    fn dot(self, other: Self) -> f64;
    /// Squared Euclidean norm.
    fn norm2(self) -> f64 {
        self.dot(self)
    }
    /// Component `k`.
    fn get(self, k: usize) -> f64;
    /// Sets component `k`.
    fn set(&mut self, k: usize, value: f64);
    /// True when every component is finite.
    fn is_finite_vec(self) -> bool;
}

/// Square-matrix operations the solver needs (renormalisation matrices, velocity gradients).
/// Beware: glam's `Default` for matrices is the identity; accumulators start from [`Matrix::ZERO`].
pub trait Matrix: Copy + Debug + Default + Send + Sync + 'static + Add<Output = Self> {
    /// Vector type the matrix acts on.
    type V: Vector;
    /// The zero matrix.
    const ZERO: Self;
    /// The identity.
    const IDENTITY: Self;
    /// Outer product a ⊗ b (entry (r, c) = a_r b_c).
    fn outer(a: Self::V, b: Self::V) -> Self;
    /// Matrix times vector.
    fn mul_vec(&self, v: Self::V) -> Self::V;
    /// Transposed matrix times vector.
    fn tr_mul_vec(&self, v: Self::V) -> Self::V;
    /// Scaled matrix.
    fn scale(&self, s: f64) -> Self;
    /// Determinant.
    fn det(&self) -> f64;
    /// Inverse, `None` when |det| is below `eps` times the scale of the matrix.
    fn try_inverse(&self, eps: f64) -> Option<Self>;
    /// Trace.
    fn trace(&self) -> f64;
    /// Entry (row, column).
    fn entry(&self, r: usize, c: usize) -> f64;
    /// Smallest eigenvalue of the symmetric part.
    fn min_sym_eigenvalue(&self) -> f64;
    /// Frobenius norm of the symmetric part, sqrt(2 S:S) (the strain-rate norm of LES models).
    fn strain_norm(&self) -> f64;
}

/// A spatial dimension: 2 or 3.
pub trait Dim: Copy + Clone + Debug + Default + Send + Sync + 'static {
    /// Number of axes.
    const N: usize;
    /// Vector type.
    type V: Vector;
    /// Matrix type.
    type M: Matrix<V = Self::V>;
    /// Builds a vector from the first `N` entries of a slice (missing entries read as 0).
    fn from_slice(s: &[f64]) -> Self::V;
    /// Pads a vector to three components (z = 0 in 2D).
    fn to_xyz(v: Self::V) -> [f64; 3];
    /// Volume of the unit ball (π in 2D, 4π/3 in 3D).
    fn unit_ball() -> f64;
    /// A model of either dimension as a term of this one (see
    /// [`crate::SharedTerm`]).
    fn dyn_term(m: &dyn crate::shared::DynModel) -> &dyn crate::Term<Self>;
}

/// Two dimensions.
#[derive(Copy, Clone, Debug, Default)]
pub struct D2;
/// Three dimensions.
#[derive(Copy, Clone, Debug, Default)]
pub struct D3;

impl Vector for DVec2 {
    const ZERO: Self = DVec2::ZERO;
    #[inline(always)]
    fn dot(self, o: Self) -> f64 {
        self.x * o.x + self.y * o.y
    }
    #[inline(always)]
    fn get(self, k: usize) -> f64 {
        self[k]
    }
    #[inline(always)]
    fn set(&mut self, k: usize, value: f64) {
        self[k] = value;
    }
    fn is_finite_vec(self) -> bool {
        self.is_finite()
    }
}

impl Vector for DVec3 {
    const ZERO: Self = DVec3::ZERO;
    #[inline(always)]
    fn dot(self, o: Self) -> f64 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    #[inline(always)]
    fn get(self, k: usize) -> f64 {
        self[k]
    }
    #[inline(always)]
    fn set(&mut self, k: usize, value: f64) {
        self[k] = value;
    }
    fn is_finite_vec(self) -> bool {
        self.is_finite()
    }
}

impl Matrix for DMat2 {
    type V = DVec2;
    const ZERO: Self = DMat2::ZERO;
    const IDENTITY: Self = DMat2::IDENTITY;
    #[inline(always)]
    fn outer(a: DVec2, b: DVec2) -> Self {
        // glam is column-major: column c holds a * b_c.
        DMat2::from_cols(a * b.x, a * b.y)
    }
    #[inline(always)]
    fn mul_vec(&self, v: DVec2) -> DVec2 {
        *self * v
    }
    #[inline(always)]
    fn tr_mul_vec(&self, v: DVec2) -> DVec2 {
        self.transpose() * v
    }
    fn scale(&self, s: f64) -> Self {
        *self * s
    }
    fn det(&self) -> f64 {
        self.determinant()
    }
    fn try_inverse(&self, eps: f64) -> Option<Self> {
        let d = self.determinant();
        let scale = self.x_axis.length_squared() + self.y_axis.length_squared();
        if !d.is_finite() || d.abs() <= eps * scale.max(f64::MIN_POSITIVE) {
            None
        } else {
            Some(self.inverse())
        }
    }
    fn trace(&self) -> f64 {
        self.x_axis.x + self.y_axis.y
    }
    fn entry(&self, r: usize, c: usize) -> f64 {
        self.col(c)[r]
    }
    fn min_sym_eigenvalue(&self) -> f64 {
        let a = self.x_axis.x;
        let d = self.y_axis.y;
        let b = 0.5 * (self.y_axis.x + self.x_axis.y);
        let m = 0.5 * (a + d);
        let r = (0.25 * (a - d) * (a - d) + b * b).sqrt();
        m - r
    }
    fn strain_norm(&self) -> f64 {
        let mut s2 = 0.0;
        for r in 0..2 {
            for c in 0..2 {
                let s = 0.5 * (self.entry(r, c) + self.entry(c, r));
                s2 += s * s;
            }
        }
        (2.0 * s2).sqrt()
    }
}

impl Matrix for DMat3 {
    type V = DVec3;
    const ZERO: Self = DMat3::ZERO;
    const IDENTITY: Self = DMat3::IDENTITY;
    #[inline(always)]
    fn outer(a: DVec3, b: DVec3) -> Self {
        DMat3::from_cols(a * b.x, a * b.y, a * b.z)
    }
    #[inline(always)]
    fn mul_vec(&self, v: DVec3) -> DVec3 {
        *self * v
    }
    #[inline(always)]
    fn tr_mul_vec(&self, v: DVec3) -> DVec3 {
        self.transpose() * v
    }
    fn scale(&self, s: f64) -> Self {
        *self * s
    }
    fn det(&self) -> f64 {
        self.determinant()
    }
    fn try_inverse(&self, eps: f64) -> Option<Self> {
        let d = self.determinant();
        let scale = (self.x_axis.length_squared()
            + self.y_axis.length_squared()
            + self.z_axis.length_squared())
        .powf(1.5);
        if !d.is_finite() || d.abs() <= eps * scale.max(f64::MIN_POSITIVE) {
            None
        } else {
            Some(self.inverse())
        }
    }
    fn trace(&self) -> f64 {
        self.x_axis.x + self.y_axis.y + self.z_axis.z
    }
    fn entry(&self, r: usize, c: usize) -> f64 {
        self.col(c)[r]
    }
    fn min_sym_eigenvalue(&self) -> f64 {
        // Closed form for the eigenvalues of a symmetric 3x3 matrix (trigonometric method).
        let s = |r: usize, c: usize| 0.5 * (self.entry(r, c) + self.entry(c, r));
        let (a11, a22, a33) = (s(0, 0), s(1, 1), s(2, 2));
        let (a12, a13, a23) = (s(0, 1), s(0, 2), s(1, 2));
        let p1 = a12 * a12 + a13 * a13 + a23 * a23;
        if p1 <= 1e-300 {
            return a11.min(a22).min(a33);
        }
        let q = (a11 + a22 + a33) / 3.0;
        let p2 = (a11 - q).powi(2) + (a22 - q).powi(2) + (a33 - q).powi(2) + 2.0 * p1;
        let p = (p2 / 6.0).sqrt();
        let b = |r: usize, c: usize| (s(r, c) - if r == c { q } else { 0.0 }) / p;
        let det_b = b(0, 0) * (b(1, 1) * b(2, 2) - b(1, 2) * b(2, 1))
            - b(0, 1) * (b(1, 0) * b(2, 2) - b(1, 2) * b(2, 0))
            + b(0, 2) * (b(1, 0) * b(2, 1) - b(1, 1) * b(2, 0));
        let r = (0.5 * det_b).clamp(-1.0, 1.0);
        let phi = r.acos() / 3.0;
        q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos()
    }
    fn strain_norm(&self) -> f64 {
        let mut s2 = 0.0;
        for r in 0..3 {
            for c in 0..3 {
                let s = 0.5 * (self.entry(r, c) + self.entry(c, r));
                s2 += s * s;
            }
        }
        (2.0 * s2).sqrt()
    }
}

impl Dim for D2 {
    const N: usize = 2;
    type V = DVec2;
    type M = DMat2;
    fn from_slice(s: &[f64]) -> DVec2 {
        DVec2::new(
            s.first().copied().unwrap_or(0.0),
            s.get(1).copied().unwrap_or(0.0),
        )
    }
    fn to_xyz(v: DVec2) -> [f64; 3] {
        [v.x, v.y, 0.0]
    }
    fn dyn_term(m: &dyn crate::shared::DynModel) -> &dyn crate::Term<Self> {
        m
    }
    fn unit_ball() -> f64 {
        std::f64::consts::PI
    }
}

impl Dim for D3 {
    const N: usize = 3;
    type V = DVec3;
    type M = DMat3;
    fn from_slice(s: &[f64]) -> DVec3 {
        DVec3::new(
            s.first().copied().unwrap_or(0.0),
            s.get(1).copied().unwrap_or(0.0),
            s.get(2).copied().unwrap_or(0.0),
        )
    }
    fn to_xyz(v: DVec3) -> [f64; 3] {
        [v.x, v.y, v.z]
    }
    fn dyn_term(m: &dyn crate::shared::DynModel) -> &dyn crate::Term<Self> {
        m
    }
    fn unit_ball() -> f64 {
        4.0 * std::f64::consts::PI / 3.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn symmetric_eigenvalues() {
        let m = DMat2::from_cols(DVec2::new(2.0, 1.0), DVec2::new(1.0, 2.0));
        assert_relative_eq!(m.min_sym_eigenvalue(), 1.0, epsilon = 1e-14);
        let m3 = DMat3::from_cols(
            DVec3::new(2.0, -1.0, 0.0),
            DVec3::new(-1.0, 2.0, -1.0),
            DVec3::new(0.0, -1.0, 2.0),
        );
        assert_relative_eq!(m3.min_sym_eigenvalue(), 2.0 - 2f64.sqrt(), epsilon = 1e-12);
        assert_relative_eq!(DMat3::IDENTITY.min_sym_eigenvalue(), 1.0);
    }

    #[test]
    fn outer_product_layout() {
        let m = DMat2::outer(DVec2::new(1.0, 2.0), DVec2::new(3.0, 5.0));
        assert_eq!(m.entry(0, 1), 5.0);
        assert_eq!(m.entry(1, 0), 6.0);
        assert_eq!(m.mul_vec(DVec2::new(1.0, 0.0)), DVec2::new(3.0, 6.0));
    }
}
