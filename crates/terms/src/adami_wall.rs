//! Solid-wall boundary of Adami, Hu & Adams (2012): wall particles carry a pressure
//! and a velocity extrapolated from the fluid around them,
//!
//! p_w = [ Σ_f p_f W_wf + (g − a_w) · Σ_f ρ_f r_wf W_wf ] / Σ_f W_wf,   r_wf = x_w − x_f,
//! ũ_w = Σ_f u_f W_wf / Σ_f W_wf,
//! u_ghost = 2 u_w − ũ_w (no-slip) or ũ_w (free-slip),   ρ_w = EOS⁻¹(p_w),
//!
//! with u_w the prescribed wall velocity and a_w its acceleration. The ghost
//! velocity enters the viscous terms only; continuity sees u_w.
//! Reference: S. Adami, X. Y. Hu, N. A. Adams, "A generalized wall boundary condition
//! for smoothed particle hydrodynamics", J. Comput. Phys. 231 (2012) 7057–7075.

use sph_core::{Dim, Eos, EquationOfState, Fields, Kind, PairGeom, PairPass, Vector};

/// No-slip or free-slip walls.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all(serialize = "kebab-case"))]
pub enum WallSlip {
    /// Zero relative velocity at the wall.
    #[default]
    NoSlip,
    /// Zero tangential stress.
    FreeSlip,
}

/// Extrapolated state of one wall particle.
#[derive(Copy, Clone, Debug, Default)]
pub struct WallState<D: Dim> {
    /// Pressure p_w.
    pub p: f64,
    /// Density ρ_w = EOS⁻¹(p_w).
    pub rho: f64,
    /// Velocity seen by viscous terms.
    pub u_ghost: D::V,
}

/// The extrapolation pre-pass (wall particles gather from fluid particles).
#[derive(Copy, Clone, Debug)]
pub struct AdamiWall<D: Dim> {
    /// Slip condition.
    pub slip: WallSlip,
    /// Equation of state.
    pub eos: Eos,
    /// Uniform body acceleration g.
    pub gravity: D::V,
    /// Central force (centre, Ω), if any.
    pub central: Option<(D::V, f64)>,
}

/// Accumulator: Σ p W, Σ ρ r W, Σ W, Σ u W.
#[derive(Copy, Clone, Debug, Default)]
pub struct WallAcc<D: Dim> {
    pw: f64,
    rho_r: D::V,
    w: f64,
    uw: D::V,
}

impl<D: Dim> PairPass<D> for AdamiWall<D> {
    type Acc = WallAcc<D>;
    type Out = WallState<D>;
    #[inline(always)]
    fn active(&self, f: &Fields<'_, D>, i: usize) -> bool {
        f.kind[i] == Kind::Wall
    }
    #[inline(always)]
    fn accepts(&self, f: &Fields<'_, D>, j: usize) -> bool {
        f.kind[j] == Kind::Fluid
    }
    /// A wall particle with no fluid particle in its neighbour list has none in
    /// reach: its state is the one `finish` gives an empty sum.
    #[inline(always)]
    fn sweep(&self, f: &Fields<'_, D>, i: usize) -> bool {
        f.near_fluid.get(i).copied().unwrap_or(true)
    }
    fn init(&self, _f: &Fields<'_, D>, _i: usize) -> WallAcc<D> {
        WallAcc::default()
    }
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut WallAcc<D>) {
        let j = g.j;
        acc.pw += f.p[j] * g.w;
        acc.rho_r += g.r_ij * (f.rho[j] * g.w);
        acc.w += g.w;
        acc.uw += f.u[j] * g.w;
    }
    fn finish(&self, f: &Fields<'_, D>, i: usize, acc: WallAcc<D>, out: &mut WallState<D>) {
        let uw = f.u[i];
        if acc.w <= 0.0 {
            *out = WallState {
                p: self.eos.pressure(self.eos.rho0()),
                rho: self.eos.rho0(),
                u_ghost: uw,
            };
            return;
        }
        let mut body = self.gravity;
        if let Some((c, om)) = self.central {
            body -= (f.x[i] - c) * (om * om);
        }
        let p = (acc.pw + body.dot(acc.rho_r)) / acc.w;
        let u_tilde = acc.uw * (1.0 / acc.w);
        let u_ghost = match self.slip {
            WallSlip::NoSlip => uw * 2.0 - u_tilde,
            WallSlip::FreeSlip => u_tilde,
        };
        *out = WallState {
            p,
            rho: self.eos.density(p),
            u_ghost,
        };
    }
}
