//! Free-surface detection of Marrone et al. (2010), from the renormalisation
//! matrix of the pre-pass:
//!
//! λ_i = min eig( Σ_j ∇_iW_ij ⊗ (x_j − x_i) V_j ),   n_i = −L_i Σ_j ∇_iW_ij V_j / |·|,
//!
//! * λ_i ≤ λ_min (0.2): free-surface particle;
//! * λ_i > λ_max (0.75): interior particle;
//! * otherwise the "umbrella" scan: with T = x_i + h n_i, particle i is interior
//!   when some neighbour j lies in the scan region
//!   |x_ji| ≥ √2 h and |x_j − T| < h,  or  |x_ji| < √2 h and |n_i·x_jT| + |τ_i·x_jT| < h,
//!   (in 3D |τ_i·x_jT| is the norm of the tangential part of x_jT), a cone of
//!   aperture 90° from x_i capped by the disc of radius h around T; otherwise it
//!   is a free-surface particle.
//!
//! The free-surface region is every free-surface particle and every fluid
//! particle with one among its fluid neighbours ([`SurfaceRegion`]).
//!
//! Here h is half the kernel support (the convention of the paper, whose kernels
//! reach 2h). Wall neighbours count as fluid: a particle against a wall is not at
//! the free surface.
//! Reference: S. Marrone, A. Colagrossi, D. Le Touzé, G. Graziani, "Fast free-surface
//! detection and level-set function definition in SPH solvers", J. Comput. Phys.
//! 229 (2010) 3652–3663.

use sph_core::{Dim, Fields, Model, PairGeom, PairPass, ParamError, Vector};

/// Thresholds of the detection.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FreeSurfaceDetection {
    /// At or below: free surface without a scan (0.2 in the paper).
    #[serde(default = "default_lambda_min")]
    pub lambda_min: f64,
    /// Above: interior without a scan (0.75 in the paper).
    #[serde(default = "default_lambda_max")]
    pub lambda_max: f64,
}

fn default_lambda_min() -> f64 {
    0.2
}
fn default_lambda_max() -> f64 {
    0.75
}

impl Default for FreeSurfaceDetection {
    fn default() -> Self {
        FreeSurfaceDetection {
            lambda_min: default_lambda_min(),
            lambda_max: default_lambda_max(),
        }
    }
}

impl Model for FreeSurfaceDetection {
    fn check(&self) -> Vec<ParamError> {
        let (lo, hi) = (self.lambda_min, self.lambda_max);
        (!(0.0 <= lo && lo <= hi && hi <= 1.5))
            .then(|| {
                ParamError::new(
                    "",
                    format!("expected 0 ≤ lambda_min ≤ lambda_max ≤ 1.5, found {lo} and {hi}"),
                )
            })
            .into_iter()
            .collect()
    }
}

/// The detection as a pair pass over fluid particles (output: the flag).
#[derive(Copy, Clone, Debug)]
pub struct FreeSurfacePass {
    /// Thresholds.
    pub detection: FreeSurfaceDetection,
    /// h of the scan region (half the kernel support).
    pub h: f64,
}

/// Unit normal n_i from the pre-pass normal, or zero where it vanishes.
#[inline(always)]
pub fn unit_normal<D: Dim>(f: &Fields<'_, D>, i: usize) -> D::V {
    let n = f.aux.normal[i];
    let l = n.norm2().sqrt();
    if l > 1e-12 {
        n * (1.0 / l)
    } else {
        D::V::ZERO
    }
}

/// Scan state: the unit normal, T and whether a neighbour fell in the region.
#[derive(Copy, Clone, Debug)]
pub struct ScanAcc<D: Dim> {
    n: D::V,
    covered: bool,
}

impl<D: Dim> PairPass<D> for FreeSurfacePass {
    type Acc = ScanAcc<D>;
    type Out = bool;
    /// Only fluid particles in the band λ_min < λ ≤ λ_max are scanned; the caller
    /// sets the others (surface where λ ≤ λ_min).
    fn active(&self, f: &Fields<'_, D>, i: usize) -> bool {
        let lambda = f.aux.lambda[i];
        f.is_fluid(i) && lambda > self.detection.lambda_min && lambda <= self.detection.lambda_max
    }
    fn init(&self, f: &Fields<'_, D>, i: usize) -> ScanAcc<D> {
        ScanAcc {
            n: unit_normal(f, i),
            covered: false,
        }
    }
    #[inline(always)]
    fn pair(&self, _f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut ScanAcc<D>) {
        if acc.covered {
            return;
        }
        let h = self.h;
        // x_ji = x_j − x_i = −r_ij; x_jT = x_ji − h n.
        let x_ji = -g.r_ij;
        let x_jt = x_ji - acc.n * h;
        let inside = if g.r2 >= 2.0 * h * h {
            x_jt.norm2() < h * h
        } else {
            let a = acc.n.dot(x_jt);
            let tangential = (x_jt - acc.n * a).norm2().sqrt();
            a.abs() + tangential < h
        };
        acc.covered |= inside;
    }
    fn finish(&self, _f: &Fields<'_, D>, _i: usize, acc: ScanAcc<D>, out: &mut bool) {
        *out = !acc.covered;
    }
}

/// Whether neighbour j puts a fluid particle in the free-surface region: a fluid
/// free-surface particle (the region's definition, shared by [`SurfaceRegion`]
/// and the δ⁺ pass, which marks the region in its own sweep).
#[inline(always)]
pub fn marks_region<D: Dim>(f: &Fields<'_, D>, j: usize) -> bool {
    f.is_fluid(j) && f.aux.free_surface[j]
}

/// The free-surface region: a fluid particle that is a free-surface particle or
/// has one among its fluid neighbours (reads the free-surface flags).
#[derive(Copy, Clone, Debug, Default)]
pub struct SurfaceRegion;

impl<D: Dim> PairPass<D> for SurfaceRegion {
    type Acc = bool;
    type Out = bool;
    fn active(&self, f: &Fields<'_, D>, i: usize) -> bool {
        f.is_fluid(i)
    }
    fn init(&self, f: &Fields<'_, D>, i: usize) -> bool {
        f.aux.free_surface[i]
    }
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut bool) {
        *acc |= marks_region(f, g.j);
    }
    fn finish(&self, _f: &Fields<'_, D>, _i: usize, acc: bool, out: &mut bool) {
        *out = acc;
    }
}
