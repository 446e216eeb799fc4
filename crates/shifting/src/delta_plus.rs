//! δ⁺-SPH particle shifting (Sun, Colagrossi, Marrone & Zhang 2017, after Lind et
//! al. 2012), in the seed's notation:
//!
//! δr_i = −CFL · Ma · (2h)² Σ_j [1 + R (W_ij / W(Δx))ⁿ] ∇_iW_ij φ_ij m_j / (ρ_i + ρ_j),
//!
//! with the free-surface correction
//!
//! δr̂_i = 0                     if λ_i < λ_s and i ∈ free-surface region,
//! δr̂_i = (I − n_i ⊗ n_i) δr_i   if λ_i ≥ λ_s and i ∈ free-surface region,
//! δr̂_i = δr_i                  otherwise (λ_s = 0.4).
//!
//! The free-surface region is every particle that is a free-surface particle
//! (Marrone et al. 2010, [`crate::free_surface`]) or has one among its neighbours.
//!
//! Choices, stated: the seed leaves φ_ij undefined; φ_ij = 1 here, so that for
//! equal densities m_j/(ρ_i+ρ_j) = V_j/2 and, with CFL = c0 Δt / h, the shifting
//! velocity δu_i = δr̂_i / Δt is
//! δu_i = −2 h U Σ_j [1 + R (W_ij/W(Δx))ⁿ] ∇_iW_ij V_j,  U = Ma c0,
//! the form of Sun et al. 2019 (a consistent approach to particle shifting in the
//! δ⁺-SPH model) and of the δ-LES-SPH papers; it does not depend on Δt. Ma is the
//! scene's U/c0 (0.1 by default, i.e. c0 = 10 U). Like those papers, |δu_i| is
//! capped at `max_speed_ratio` · U (0.5). R = 0.2 and n = 4 as in Sun et al. 2017.
//! Wall neighbours take part with their rest volume m_j/ρ0 in place of
//! 2 m_j/(ρ_i + ρ_j): wall particles sit on a fixed lattice and do not compress,
//! so with their extrapolated density a compressed fluid sees the wall as a
//! region of lower concentration and is shifted into it (measured on the dam
//! break before this choice: particles packed at y < Δx/2 against the bottom and a
//! noise index of 1.3 ρ0 g H at the wall probe P1). Walls are impermeable: the
//! component of δu_i along s_i = Σ_wall ∇_iW_ij m_j/ρ0 (the wall direction seen by
//! particle i) is removed, so that δu carries no volume or mass through the wall.
//! Without it the normal shifting against the wall fed a coherent acoustic
//! oscillation of the near-wall layer: the dam-break noise index at P1 fell from
//! 1.17 to 0.136 with it (δ-SPH without shifting: 0.107), the surge-front error
//! from 0.189 to 0.179.
//! By default (`near_walls: Off`) a particle with a wall particle in its support
//! is not shifted at all: the tangential shifting still moved particles into
//! the wall layers where two walls meet (in a corner s_i is diagonal and a
//! shifting velocity normal to it points into one of the walls). Measured on the
//! `lobovsky` dam break at H/30 with δ⁺ (walls without suction, see
//! `sph_terms::PressureGradient`): with tangential shifting near the walls
//! fluid particles reached 4.5 cm (4.5 Δx) into the bottom-left corner at
//! t ≈ 1.3 s and the wall-sensor noise index was 1.10; with none, no particle
//! came more than 0.4 Δx inside a wall, the noise index fell to 0.50 and the
//! sensor-1 pressure error from 0.40 to 0.28 (δ-SPH: 0.27); the table of
//! docs/shifting/delta-plus.md has the other dam breaks. `Tangential` keeps the
//! projected form.
//! References: P.N. Sun, A. Colagrossi, S. Marrone, A.M. Zhang, "The δplus-SPH
//! model: simple procedures for a further improvement of the SPH scheme", Comput.
//! Methods Appl. Mech. Engrg. 315 (2017) 25–49; S.J. Lind, R. Xu, P.K. Stansby,
//! B.D. Rogers, J. Comput. Phys. 231 (2012) 1499–1523; P.N. Sun, A. Colagrossi,
//! S. Marrone, M. Antuono, A.M. Zhang, Comput. Methods Appl. Mech. Engrg. 348
//! (2019) 912–934.

use crate::free_surface::{marks_region, unit_normal};
use sph_core::{Dim, Fields, Model, PairGeom, PairPass, ParamError, TermInfo, Vector};

/// Parameters of δ⁺ shifting.
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeltaPlusParams {
    /// R (0.2).
    #[serde(default = "default_r")]
    pub r: f64,
    /// n (4).
    #[serde(default = "default_n")]
    pub n: i32,
    /// λ_s below which a particle of the free-surface region is not shifted (0.4).
    #[serde(default = "default_lambda_shift")]
    pub lambda_shift: f64,
    /// Cap of |δu| as a fraction of U (0.5).
    #[serde(default = "default_cap")]
    pub max_speed_ratio: f64,
    /// Shifting of particles with a wall particle in their support.
    #[serde(default)]
    pub near_walls: NearWalls,
}

impl Model for DeltaPlusParams {
    fn check(&self) -> Vec<ParamError> {
        let mut e = Vec::new();
        if !(self.r >= 0.0 && self.r.is_finite() && self.n >= 0) {
            e.push(ParamError::new(
                "",
                format!("expected R ≥ 0 and n ≥ 0, found {} and {}", self.r, self.n),
            ));
        }
        let cap = self.max_speed_ratio;
        if !(cap > 0.0 && cap.is_finite()) {
            e.push(ParamError::new(
                "max_speed_ratio",
                format!("expected a cap > 0, found {cap}"),
            ));
        }
        e
    }
}

/// Shifting of particles that have wall particles within their support.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum NearWalls {
    /// Not shifted.
    #[default]
    Off,
    /// Shifted without the component along the wall direction s_i.
    Tangential,
}

fn default_r() -> f64 {
    0.2
}
fn default_n() -> i32 {
    4
}
fn default_lambda_shift() -> f64 {
    0.4
}
fn default_cap() -> f64 {
    0.5
}

impl Default for DeltaPlusParams {
    fn default() -> Self {
        DeltaPlusParams {
            r: default_r(),
            n: default_n(),
            lambda_shift: default_lambda_shift(),
            max_speed_ratio: default_cap(),
            near_walls: NearWalls::Off,
        }
    }
}

/// δ⁺ shifting of a scene: parameters and scales.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct DeltaPlus {
    /// Parameters.
    pub params: DeltaPlusParams,
    /// Smoothing length h (the seed's (2h)² with CFL = c0 Δt / h).
    pub h: f64,
    /// Reference speed U = Ma c0.
    pub u_ref: f64,
    /// W(Δx) of the kernel at the initial spacing.
    pub w_dx: f64,
    /// Reference density ρ0 (rest volume of wall particles).
    pub rho0: f64,
}

impl DeltaPlus {
    /// Name and parameters for `summary.json`.
    pub fn info(&self) -> TermInfo {
        TermInfo::new("delta-plus-shifting")
            .num("R", self.params.r)
            .num("n", self.params.n as f64)
            .num("lambda_shift", self.params.lambda_shift)
            .num("max_speed_ratio", self.params.max_speed_ratio)
            .num("u_ref", self.u_ref)
            .text(
                "near_walls",
                match self.params.near_walls {
                    NearWalls::Off => "off",
                    NearWalls::Tangential => "tangential",
                },
            )
    }
}

/// Raw sum and free-surface-region flag of one particle.
#[derive(Copy, Clone, Debug)]
pub struct ShiftAcc<D: Dim> {
    sum: D::V,
    /// Σ over wall neighbours of ∇W_ij m_j/ρ0: the direction of the wall.
    wall: D::V,
    region: bool,
}

/// The shifting velocity δu_i = δr̂_i / Δt as a pair pass over fluid particles;
/// reads λ, the normal and the free-surface flags of the pre-passes.
impl<D: Dim> PairPass<D> for DeltaPlus {
    type Acc = ShiftAcc<D>;
    type Out = D::V;
    fn active(&self, f: &Fields<'_, D>, i: usize) -> bool {
        f.is_fluid(i)
    }
    fn init(&self, f: &Fields<'_, D>, i: usize) -> ShiftAcc<D> {
        ShiftAcc {
            sum: D::V::ZERO,
            wall: D::V::ZERO,
            region: f.aux.free_surface[i],
        }
    }
    #[inline(always)]
    fn pair(&self, f: &Fields<'_, D>, g: &PairGeom<D>, acc: &mut ShiftAcc<D>) {
        let (i, j) = (g.i, g.j);
        let q = g.w / self.w_dx;
        let weight = 1.0 + self.params.r * q.powi(self.params.n);
        // φ_ij = 1; m_j/(ρ_i + ρ_j) = V_j/2 for equal densities.
        acc.region |= marks_region(f, j);
        let half_vol = if f.is_fluid(j) {
            f.m[j] / (f.rho[i] + f.rho[j])
        } else {
            acc.wall += g.grad_w * (f.m[j] / self.rho0);
            0.5 * f.m[j] / self.rho0
        };
        acc.sum += g.grad_w * (weight * half_vol);
    }
    fn finish(&self, f: &Fields<'_, D>, i: usize, acc: ShiftAcc<D>, out: &mut D::V) {
        // CFL·Ma·(2h)²/Δt = (c0Δt/h)(U/c0)(2h)²/Δt = 4 h U.
        let mut du = acc.sum * (-4.0 * self.h * self.u_ref);
        if acc.region {
            if f.aux.lambda[i] < self.params.lambda_shift {
                du = D::V::ZERO;
            } else {
                let n = unit_normal(f, i);
                du -= n * n.dot(du);
            }
        }
        // Impermeable walls: no shifting along the wall direction s_i = Σ_wall ∇W V_j,
        // so that the mass and volume fluxes δu_i·s_i through the wall vanish.
        let w2 = acc.wall.norm2();
        if w2 > 0.0 {
            if self.params.near_walls == NearWalls::Off {
                *out = D::V::ZERO;
                return;
            }
            du -= acc.wall * (acc.wall.dot(du) / w2);
        }
        let cap = self.params.max_speed_ratio * self.u_ref;
        let s = du.norm2().sqrt();
        if s > cap {
            du *= cap / s;
        }
        *out = du;
    }
}
