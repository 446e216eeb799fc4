//! Smoothing kernels W(r, h), normalised in 2D and 3D, with value and radial derivative.
//!
//! Each kernel is a type (static dispatch: the solver's pair loop is
//! instantiated once per kernel); [`KernelKind`] names them in scheme files.
//! All kernels are written as W(r, h) = σ_d / h^d · f(q), q = r/h, with
//! support radius `SUPPORT · h`.

mod cubic_spline;
mod quintic_spline;
mod wendland_c2;
mod wendland_c4;

pub use cubic_spline::CubicSpline;
pub use quintic_spline::QuinticSpline;
pub use wendland_c2::WendlandC2;
pub use wendland_c4::WendlandC4;

/// A radial smoothing kernel.
pub trait Kernel: Copy + Send + Sync + std::fmt::Debug + 'static {
    /// Kebab-case name, as in scheme files.
    const NAME: &'static str;
    /// The name a scheme gives this kernel.
    const KIND: KernelKind;
    /// Support radius in units of h.
    const SUPPORT: f64;
    /// Sane range of h/Δx (outside it the scene is rejected).
    const H_OVER_DX: (f64, f64);
    /// Normalisation σ_d of the dimensionless shape f(q).
    fn sigma(dim: usize) -> f64;
    /// Shape f(q) and its derivative f'(q); both zero for q ≥ SUPPORT.
    fn shape(q: f64) -> (f64, f64);
    /// Kernel for smoothing length `h` in dimension `dim`.
    fn new(h: f64, dim: usize) -> Self;
    /// Smoothing length.
    fn h(&self) -> f64;
    /// Precomputed (σ/h^d, σ/h^(d+1)).
    fn norms(&self) -> (f64, f64);
    /// Precomputed 1/h and σ/h^(d+2).
    fn inv_h_n2(&self) -> (f64, f64);

    /// Support radius.
    #[inline(always)]
    fn radius(&self) -> f64 {
        Self::SUPPORT * self.h()
    }
    /// Shape f(q) and f'(q)/q (finite at q = 0 for the Wendland kernels, which override
    /// this to avoid the division).
    #[inline(always)]
    fn shape_over_q(q: f64) -> (f64, f64) {
        let (f, df) = Self::shape(q);
        (f, if q > 0.0 { df / q } else { 0.0 })
    }
    /// W(r) and (dW/dr)/r, so that ∇_iW_ij = r_ij · (dW/dr)/r.
    #[inline(always)]
    fn w_dw_over_r(&self, r: f64) -> (f64, f64) {
        let n0 = self.norms().0;
        let (inv_h, n2) = self.inv_h_n2();
        let (f, g) = Self::shape_over_q(r * inv_h);
        (n0 * f, n2 * g)
    }
    /// W(r) and dW/dr.
    #[inline(always)]
    fn w_dw(&self, r: f64) -> (f64, f64) {
        let (n0, n1) = self.norms();
        let (f, df) = Self::shape(r * self.inv_h_n2().0);
        (n0 * f, n1 * df)
    }
    /// W(r).
    #[inline(always)]
    fn w(&self, r: f64) -> f64 {
        self.w_dw(r).0
    }
    /// dW/dr.
    #[inline(always)]
    fn dw(&self, r: f64) -> f64 {
        self.w_dw(r).1
    }
}

/// Kernel names for scheme files.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all(serialize = "kebab-case"))]
pub enum KernelKind {
    /// Wendland C2 (default).
    #[default]
    WendlandC2,
    /// Wendland C4.
    WendlandC4,
    /// Cubic B-spline (M4).
    CubicSpline,
    /// Quintic B-spline (M6).
    QuinticSpline,
}

impl KernelKind {
    /// Kebab-case name.
    pub fn name(self) -> &'static str {
        match self {
            KernelKind::WendlandC2 => WendlandC2::NAME,
            KernelKind::WendlandC4 => WendlandC4::NAME,
            KernelKind::CubicSpline => CubicSpline::NAME,
            KernelKind::QuinticSpline => QuinticSpline::NAME,
        }
    }
    /// Support radius in units of h.
    pub fn support(self) -> f64 {
        match self {
            KernelKind::WendlandC2 => WendlandC2::SUPPORT,
            KernelKind::WendlandC4 => WendlandC4::SUPPORT,
            KernelKind::CubicSpline => CubicSpline::SUPPORT,
            KernelKind::QuinticSpline => QuinticSpline::SUPPORT,
        }
    }
    /// Sane range of h/Δx.
    pub fn h_over_dx_range(self) -> (f64, f64) {
        match self {
            KernelKind::WendlandC2 => WendlandC2::H_OVER_DX,
            KernelKind::WendlandC4 => WendlandC4::H_OVER_DX,
            KernelKind::CubicSpline => CubicSpline::H_OVER_DX,
            KernelKind::QuinticSpline => QuinticSpline::H_OVER_DX,
        }
    }
}

/// Implements the stored-h constructor and accessors shared by every kernel type.
macro_rules! kernel_storage {
    ($t:ident) => {
        /// Kernel with its smoothing length and precomputed normalisation.
        #[derive(Copy, Clone, Debug, PartialEq)]
        pub struct $t {
            h: f64,
            inv_h: f64,
            n0: f64,
            n1: f64,
            n2: f64,
        }
        impl $t {
            fn build(h: f64, dim: usize) -> Self {
                let s = <Self as $crate::Kernel>::sigma(dim);
                let hd = h.powi(dim as i32);
                $t {
                    h,
                    inv_h: 1.0 / h,
                    n0: s / hd,
                    n1: s / (hd * h),
                    n2: s / (hd * h * h),
                }
            }
        }
    };
}
pub(crate) use kernel_storage;

/// Implements the accessors of [`Kernel`] that only read the stored fields.
macro_rules! kernel_accessors {
    () => {
        fn new(h: f64, dim: usize) -> Self {
            Self::build(h, dim)
        }
        #[inline(always)]
        fn h(&self) -> f64 {
            self.h
        }
        #[inline(always)]
        fn norms(&self) -> (f64, f64) {
            (self.n0, self.n1)
        }
        #[inline(always)]
        fn inv_h_n2(&self) -> (f64, f64) {
            (self.inv_h, self.n2)
        }
    };
}
pub(crate) use kernel_accessors;

#[cfg(test)]
mod tests;
