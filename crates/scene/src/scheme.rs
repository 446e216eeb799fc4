//! Scheme presets: the numerical model, separate from the scene.

use serde::Deserialize;
use sph_integrators::IntegratorKind;
use sph_kernels::KernelKind;
use sph_terms::PressureForm;

fn default_k_a() -> f64 {
    0.25
}
fn default_k_nu() -> f64 {
    0.125
}
fn default_k_alpha() -> f64 {
    1.0
}
fn default_k_delta() -> f64 {
    0.44
}
fn default_scale() -> f64 {
    1.0
}
fn default_true() -> bool {
    true
}
fn default_skin() -> f64 {
    0.3
}

/// A scheme preset, as read from `schemes/NAME.ron`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields, rename = "Scheme")]
pub struct SchemeSpec {
    /// Preset name.
    pub name: String,
    /// One-line description (listed by `sph schemes`).
    pub description: String,
    /// Smoothing kernel.
    #[serde(default)]
    pub kernel: KernelKind,
    /// Time integrator.
    #[serde(default)]
    pub integrator: IntegratorKind,
    /// Form of the pressure gradient.
    #[serde(default)]
    pub pressure_gradient: PressureForm,
    /// Whether walls may pull fluid through the pressure term (default true);
    /// `false` keeps only the repulsive part of fluid–wall pairs (see
    /// `sph_terms::PressureGradient`).
    #[serde(default = "default_true")]
    pub wall_suction: bool,
    /// The tensile instability control of δ⁺-SPH (Sun et al. 2017): in the bulk
    /// (outside the free-surface region) a particle with p_i < 0 enters its
    /// pressure sum with |p_i| (default false; see `sph_terms::tensile_control`).
    #[serde(default)]
    pub tensile_control: bool,
    /// Monaghan–Gingold artificial viscosity (off when absent).
    #[serde(default)]
    pub artificial_viscosity: Option<ArtificialViscositySpec>,
    /// The δ-SPH momentum viscosity α h c0 ρ0 Σ π_ij ∇W V_j / ρ_i (off when absent;
    /// exclusive with `artificial_viscosity`).
    #[serde(default)]
    pub delta_sph_viscosity: Option<ArtificialViscositySpec>,
    /// Diffusion in the continuity equation, or EDAC's pressure equation (off when
    /// absent).
    #[serde(default)]
    pub density_diffusion: Option<DensityDiffusionSpec>,
    /// XSPH velocity correction (off when absent).
    #[serde(default)]
    pub xsph: Option<XsphSpec>,
    /// Density re-initialisation (Shepard or MLS every N steps; off when absent).
    #[serde(default)]
    pub density_filter: Option<DensityFilterSpec>,
    /// Particle shifting (δ⁺-SPH; off when absent).
    #[serde(default)]
    pub shifting: Option<ShiftingSpec>,
    /// δ-LES-SPH Smagorinsky eddy viscosity (off when absent; exclusive with the
    /// other numerical viscosities).
    #[serde(default)]
    pub eddy_viscosity: Option<EddyViscositySpec>,
    /// Riemann fluxes Θ^ρ, Θ^u in place of the density diffusion (off when absent;
    /// exclusive with `density_diffusion`).
    #[serde(default)]
    pub riemann: Option<RiemannSpec>,
    /// The acoustic damper α₂ ρ0 c0 h Σ (ċ_j + ċ_i)∇W V_j (off when absent).
    #[serde(default)]
    pub acoustic_damper: Option<AcousticDamperSpec>,
    /// Time-step control.
    #[serde(default)]
    pub time_step: TimeStepSpec,
    /// Neighbour-list skin as a fraction of the kernel support (default 0.3: rejected
    /// list entries cost a distance check, rebuilds a full cell sweep).
    #[serde(default = "default_skin")]
    pub neighbour_skin: f64,
}

impl SchemeSpec {
    /// α of the scheme's numerical viscosity (Monaghan–Gingold or δ-SPH; 0 when
    /// it has none).
    pub fn viscosity_alpha(&self) -> f64 {
        self.artificial_viscosity
            .as_ref()
            .or(self.delta_sph_viscosity.as_ref())
            .map_or(0.0, |v| v.alpha)
    }

    /// The scheme without each of its optional terms in turn: (the term's field
    /// name, the scheme with that field switched off), one entry per active term.
    /// Timing each against the whole scheme gives the term's marginal cost (with
    /// the pre-passes only it needs), which the fused pair pass cannot report.
    pub fn knockouts(&self) -> Vec<(&'static str, SchemeSpec)> {
        let mut out = Vec::new();
        macro_rules! off {
            ($($field:ident),*) => {$(
                if self.$field.is_some() {
                    let mut s = self.clone();
                    s.$field = None;
                    out.push((stringify!($field), s));
                }
            )*};
        }
        off!(
            artificial_viscosity,
            delta_sph_viscosity,
            density_diffusion,
            xsph,
            density_filter,
            shifting,
            eddy_viscosity,
            riemann,
            acoustic_damper
        );
        out
    }

    /// Sets α of whichever numerical viscosity the scheme has.
    pub fn set_viscosity_alpha(&mut self, alpha: f64) {
        for v in [
            &mut self.artificial_viscosity,
            &mut self.delta_sph_viscosity,
        ] {
            if let Some(v) = v.as_mut() {
                v.alpha = alpha;
            }
        }
    }
}

/// Diffusion models of the continuity (or pressure) equation.
#[derive(Clone, Debug, Deserialize)]
pub enum DensityDiffusionSpec {
    /// Molteni & Colagrossi 2009, D = ξ h c0 Δρ.
    MolteniColagrossi {
        /// ξ.
        xi: f64,
    },
    /// Ferrari et al. 2009: upwind density flux, no parameter.
    Ferrari,
    /// Antuono et al. (δ-SPH), with renormalised density gradients.
    Antuono {
        /// δ (0.1 is the usual choice).
        delta: f64,
    },
    /// Green, Vacondio & Peiró 2019: δ-SPH as a Riemann solver with limited
    /// first-order reconstruction, no δ.
    Green {
        /// Slope limiter (default van Albada).
        #[serde(default)]
        limiter: sph_diffusion::Limiter,
    },
    /// Fatehi & Manzari 2012: β Δt times the consistent pressure Laplacian.
    FatehiManzari {
        /// β (1 in the paper).
        #[serde(default = "one")]
        beta: f64,
    },
    /// Fourtakas et al. 2019: Molteni–Colagrossi on the dynamic density, between
    /// fluid particles.
    Fourtakas {
        /// δ.
        delta: f64,
    },
    /// Fourtakas et al. 2019, full variant: wall neighbours take part too.
    FourtakasFull {
        /// δ.
        delta: f64,
    },
    /// δ-LES-SPH (Di Mascio et al. 2017; Antuono et al. 2021): δ-SPH diffusion with
    /// the coefficient δ_ij from the velocity gradients, (C_δ l)² ‖D‖.
    Les {
        /// C_δ (6).
        #[serde(default = "six")]
        c_delta: f64,
        /// l/Δx (1).
        #[serde(default = "one")]
        l_over_dx: f64,
        /// K_δ of the time-step bound Δt ≤ K_δ h²/ν^δ_max (the seed's 0.44).
        #[serde(default = "default_k_delta")]
        k_delta: f64,
    },
    /// EDAC (Ramachandran & Puri 2019): the pressure evolves with
    /// dp/dt = −ρc0²∇·u + (α h c0/8)∇²p instead of following the equation of state.
    Edac {
        /// α (0.5 in the paper).
        alpha: f64,
    },
}

fn one() -> f64 {
    1.0
}
fn six() -> f64 {
    6.0
}
fn cs_default() -> f64 {
    0.12
}

impl DensityDiffusionSpec {
    /// The coefficient (ξ, δ, β or α; 1 for the parameter-free models).
    pub fn coefficient(&self) -> f64 {
        match self {
            DensityDiffusionSpec::MolteniColagrossi { xi } => *xi,
            DensityDiffusionSpec::Antuono { delta }
            | DensityDiffusionSpec::Fourtakas { delta }
            | DensityDiffusionSpec::FourtakasFull { delta } => *delta,
            DensityDiffusionSpec::FatehiManzari { beta } => *beta,
            DensityDiffusionSpec::Edac { alpha } => *alpha,
            DensityDiffusionSpec::Les { c_delta, .. } => *c_delta,
            DensityDiffusionSpec::Ferrari | DensityDiffusionSpec::Green { .. } => 1.0,
        }
    }
}

/// How shifted particles enter the equations.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Deserialize)]
pub enum AdvectionForm {
    /// Positions moved with u + δu, equations untouched (δ⁺-SPH of Sun et al. 2017).
    Plain,
    /// The consistent quasi-Lagrangian terms, constant masses (Sun et al. 2019).
    #[default]
    Consistent,
    /// δ-ALE-SPH: the consistent terms and the mass equation (Antuono et al. 2021).
    Ale,
}

/// Particle shifting: the δ⁺ shifting velocity and how it enters the equations.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShiftingSpec {
    /// δ⁺ parameters (R, n, λ_s, cap).
    #[serde(default)]
    pub delta_plus: sph_shifting::DeltaPlusParams,
    /// Free-surface detection thresholds.
    #[serde(default)]
    pub detection: sph_shifting::FreeSurfaceDetection,
    /// Plain, consistent or ALE.
    #[serde(default)]
    pub form: AdvectionForm,
    /// Ma of U = Ma c0 (default: the scene's Mach number, else 0.1).
    #[serde(default)]
    pub mach: Option<f64>,
}

/// Smagorinsky eddy viscosity ν_T = (C_S l)² ‖D‖ of δ-LES-SPH.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EddyViscositySpec {
    /// C_S (0.12).
    #[serde(default = "cs_default")]
    pub cs: f64,
    /// l/Δx (1).
    #[serde(default = "one")]
    pub l_over_dx: f64,
}

/// Riemann-solver SPH: the PVRS interface state between reconstructed states.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RiemannSpec {
    /// `FirstOrder` or `Muscl(limiter)` (default `Muscl(VanLeer)`).
    #[serde(default)]
    pub reconstruction: sph_riemann::Reconstruction,
    /// η of the low-dissipation limiter of Zhang, Hu & Adams 2017 (3 in the paper;
    /// off when absent).
    #[serde(default)]
    pub low_dissipation: Option<f64>,
}

/// The acoustic damper of δ⁺-SPH.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AcousticDamperSpec {
    /// Dimensionless α₂ of ξ = α₂ ρ0 c0 h.
    pub alpha2: f64,
}

/// XSPH parameters.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct XsphSpec {
    /// ε (0.5 is usual).
    pub epsilon: f64,
}

/// Density re-initialisation every `every` steps.
#[derive(Clone, Debug, Deserialize)]
pub enum DensityFilterSpec {
    /// Shepard (zeroth-order) filter.
    Shepard {
        /// Steps between filters.
        every: usize,
    },
    /// Moving-least-squares (first-order) filter.
    Mls {
        /// Steps between filters.
        every: usize,
    },
}

impl DensityFilterSpec {
    /// The filter and its period.
    pub fn filter(&self) -> (sph_diffusion::DensityFilter, usize) {
        match self {
            DensityFilterSpec::Shepard { every } => (sph_diffusion::DensityFilter::Shepard, *every),
            DensityFilterSpec::Mls { every } => (sph_diffusion::DensityFilter::Mls, *every),
        }
    }
}

/// Artificial viscosity parameters.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArtificialViscositySpec {
    /// α.
    pub alpha: f64,
}

/// Coefficients of Δt = min(Δt_c, Δt_v, Δt_a, Δt_δ).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeStepSpec {
    /// K_c of Δt_c = K_c h/c0 (default: per integrator, 1.3 for RK4, 0.25 otherwise).
    #[serde(default)]
    pub courant: Option<f64>,
    /// K_a of Δt_a = K_a min √(h/|a_i|).
    #[serde(default = "default_k_a")]
    pub k_a: f64,
    /// K_ν of Δt_v = K_ν h²/ν for the laminar viscosity.
    #[serde(default = "default_k_nu")]
    pub k_nu: f64,
    /// K_α of Δt_v = (K_α/α) h/c0 for the artificial viscosity (the seed: K_α = 1).
    #[serde(default = "default_k_alpha")]
    pub k_alpha: f64,
    /// A fixed time step instead of the adaptive one.
    #[serde(default)]
    pub fixed: Option<f64>,
    /// Multiplies the adaptive step after every bound (acoustic, acceleration,
    /// viscous and the terms' own, such as Δt_δ): 1 keeps the seed's bounds,
    /// above 1 goes past all of them at once.
    #[serde(default = "default_scale")]
    pub scale: f64,
}

impl Default for TimeStepSpec {
    fn default() -> Self {
        TimeStepSpec {
            courant: None,
            k_a: default_k_a(),
            k_nu: default_k_nu(),
            k_alpha: default_k_alpha(),
            fixed: None,
            scale: default_scale(),
        }
    }
}
