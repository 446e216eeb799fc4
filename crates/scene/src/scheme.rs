//! Scheme presets: the numerical model, separate from the scene.

use crate::DensityDiffusionChoice;
use serde::{Deserialize, Serialize};
use sph_core::{Model, ParamError};
use sph_diffusion::{AcousticDamper, DeltaSphViscosity, DensityFilter, Xsph};
use sph_integrators::IntegratorKind;
use sph_kernels::KernelKind;
use sph_riemann::RiemannSph;
use sph_shifting::LesViscosity;
use sph_terms::{ArtificialViscosity, PressureForm, ViscousRegularisation};

fn default_k_a() -> f64 {
    0.25
}
fn default_k_nu() -> f64 {
    0.125
}
fn default_k_alpha() -> f64 {
    1.0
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

/// Calls `$m!` with the scheme's optional model fields, the one list of them
/// (knock-outs, parameter checks).
macro_rules! optional_models {
    ($m:ident) => {
        $m!(
            artificial_viscosity,
            delta_sph_viscosity,
            density_diffusion,
            xsph,
            density_filter,
            shifting,
            eddy_viscosity,
            riemann,
            acoustic_damper
        )
    };
}

/// A scheme preset, as read from `schemes/NAME.ron`: every model field holds
/// the model type itself (its own parameters; what models share comes from the
/// run's [`sph_core::Context`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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
    /// How the laminar viscosity (Morris et al. 1997, on when the fluid has a
    /// viscosity) regularises |r_ij|²: `Sum`, Morris et al.'s |r_ij|² + η²
    /// (default; the effective viscosity is 1.4 % low), or `Floor`,
    /// max(|r_ij|², η²) (see `sph_terms::MorrisViscosity`).
    #[serde(default)]
    pub viscous_regularisation: ViscousRegularisation,
    /// Monaghan–Gingold artificial viscosity (off when absent).
    #[serde(default)]
    pub artificial_viscosity: Option<ArtificialViscosity>,
    /// The δ-SPH momentum viscosity α h c0 ρ0 Σ π_ij ∇W V_j / ρ_i (off when absent;
    /// exclusive with `artificial_viscosity`).
    #[serde(default)]
    pub delta_sph_viscosity: Option<DeltaSphViscosity>,
    /// Diffusion in the continuity equation, or EDAC's pressure equation (off when
    /// absent); a built-in model or one registered by name ([`crate::registry`]).
    #[serde(default, deserialize_with = "crate::registry::density_diffusion")]
    pub density_diffusion: Option<DensityDiffusionChoice>,
    /// XSPH velocity correction (off when absent).
    #[serde(default)]
    pub xsph: Option<Xsph>,
    /// Density re-initialisation (Shepard or MLS every N steps; off when absent).
    #[serde(default)]
    pub density_filter: Option<DensityFilter>,
    /// Particle shifting (δ⁺-SPH; off when absent).
    #[serde(default)]
    pub shifting: Option<ShiftingSpec>,
    /// δ-LES-SPH Smagorinsky eddy viscosity (off when absent; exclusive with the
    /// other numerical viscosities).
    #[serde(default)]
    pub eddy_viscosity: Option<LesViscosity>,
    /// Riemann fluxes Θ^ρ, Θ^u in place of the density diffusion (off when absent;
    /// exclusive with `density_diffusion`).
    #[serde(default)]
    pub riemann: Option<RiemannSph>,
    /// The acoustic damper α₂ ρ0 c0 h Σ (ċ_j + ċ_i)∇W V_j (off when absent).
    #[serde(default)]
    pub acoustic_damper: Option<AcousticDamper>,
    /// Time-step control.
    #[serde(default)]
    pub time_step: TimeStepSpec,
    /// Neighbour-list skin as a fraction of the kernel support (default 0.3: rejected
    /// list entries cost a distance check, rebuilds a full cell sweep).
    #[serde(default = "default_skin")]
    pub neighbour_skin: f64,
}

impl SchemeSpec {
    /// A scheme named `name` with every field at its default: nothing switched
    /// on beyond the standard terms (what a file with only a name and a
    /// description reads as).
    pub fn new(name: &str) -> Self {
        SchemeSpec {
            name: name.to_string(),
            description: String::new(),
            kernel: KernelKind::default(),
            integrator: IntegratorKind::default(),
            pressure_gradient: PressureForm::default(),
            wall_suction: default_true(),
            tensile_control: false,
            viscous_regularisation: ViscousRegularisation::default(),
            artificial_viscosity: None,
            delta_sph_viscosity: None,
            density_diffusion: None,
            xsph: None,
            density_filter: None,
            shifting: None,
            eddy_viscosity: None,
            riemann: None,
            acoustic_damper: None,
            time_step: TimeStepSpec::default(),
            neighbour_skin: default_skin(),
        }
    }

    /// α of the scheme's numerical viscosity (Monaghan–Gingold or δ-SPH; 0 when
    /// it has none).
    pub fn viscosity_alpha(&self) -> f64 {
        let av = self.artificial_viscosity.map(|v| v.alpha);
        av.or(self.delta_sph_viscosity.map(|v| v.alpha))
            .unwrap_or(0.0)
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
        optional_models!(off);
        out
    }

    /// Sets α of whichever numerical viscosity the scheme has.
    pub fn set_viscosity_alpha(&mut self, alpha: f64) {
        if let Some(v) = self.artificial_viscosity.as_mut() {
            v.alpha = alpha;
        }
        if let Some(v) = self.delta_sph_viscosity.as_mut() {
            v.alpha = alpha;
        }
    }

    /// The checks of every model the scheme holds, each error's field given from
    /// the scheme's root (`density_diffusion.delta`), and the checks of the
    /// scheme's own fields (one numerical viscosity, the Riemann fluxes in place
    /// of the density diffusion, the time-step coefficients, the skin).
    pub fn check(&self) -> Vec<ParamError> {
        let mut e = Vec::new();
        macro_rules! add {
            ($($field:ident),*) => {$(
                if let Some(m) = &self.$field {
                    let path = stringify!($field);
                    e.extend(Model::check(m).into_iter().map(|x| x.within(path)));
                }
            )*};
        }
        optional_models!(add);
        let mut rule = |ok: bool, field: &str, message: &str| {
            if !ok {
                e.push(ParamError::new(field, message));
            }
        };
        rule(
            self.delta_sph_viscosity.is_none() || self.artificial_viscosity.is_none(),
            "delta_sph_viscosity",
            "choose one numerical viscosity: `artificial_viscosity` or `delta_sph_viscosity`",
        );
        rule(
            self.riemann.is_none() || self.density_diffusion.is_none(),
            "riemann",
            "the Riemann fluxes replace the density diffusion: remove `density_diffusion`",
        );
        rule(
            self.eddy_viscosity.is_none()
                || (self.artificial_viscosity.is_none() && self.delta_sph_viscosity.is_none()),
            "eddy_viscosity",
            "choose one numerical viscosity: `artificial_viscosity`, `delta_sph_viscosity` or `eddy_viscosity`",
        );
        e.extend(
            self.time_step
                .check()
                .into_iter()
                .map(|x| x.within("time_step")),
        );
        let skin = self.neighbour_skin;
        if !(0.0..1.0).contains(&skin) {
            e.push(ParamError::new(
                "neighbour_skin",
                format!("expected a fraction of the support in [0, 1), found {skin}"),
            ));
        }
        e
    }
}

/// How shifted particles enter the equations.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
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
#[derive(Copy, Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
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

/// Coefficients of Δt = min(Δt_c, Δt_v, Δt_a, Δt_δ).
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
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

impl TimeStepSpec {
    /// The coefficients set above their documented bounds — K_c above the
    /// integrator's default `courant`, K_a, K_ν, K_α above the seed's values, `scale`
    /// above 1 — each as `name = value (bound b)`.
    pub fn past_bounds(&self, courant: f64) -> Vec<String> {
        let mut out = Vec::new();
        let mut check = |name: &str, v: f64, bound: f64| {
            if v > bound {
                out.push(format!("{name} = {v} (bound {bound})"));
            }
        };
        if let Some(c) = self.courant {
            check("time_step.courant", c, courant);
        }
        check("time_step.k_a", self.k_a, default_k_a());
        check("time_step.k_nu", self.k_nu, default_k_nu());
        check("time_step.k_alpha", self.k_alpha, default_k_alpha());
        check("time_step.scale", self.scale, default_scale());
        out
    }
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

impl Model for ShiftingSpec {
    fn check(&self) -> Vec<ParamError> {
        let mut e: Vec<_> = self
            .delta_plus
            .check()
            .into_iter()
            .map(|x| x.within("delta_plus"))
            .collect();
        e.extend(
            self.detection
                .check()
                .into_iter()
                .map(|x| x.within("detection")),
        );
        if let Some(m) = self.mach {
            if !(m > 0.0 && m < 1.0) {
                e.push(ParamError::new(
                    "mach",
                    format!("expected 0 < Ma < 1, found {m}"),
                ));
            }
        }
        e
    }
}

impl TimeStepSpec {
    /// The coefficients that are not positive.
    pub fn check(&self) -> Vec<ParamError> {
        let mut e = Vec::new();
        let mut positive = |v: Option<f64>, field: &str, what: &str| {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    e.push(ParamError::new(
                        field,
                        format!("expected a positive {what}, found {v}"),
                    ));
                }
            }
        };
        positive(self.courant, "courant", "coefficient");
        positive(Some(self.k_a), "k_a", "coefficient");
        positive(Some(self.k_nu), "k_nu", "coefficient");
        positive(Some(self.k_alpha), "k_alpha", "coefficient");
        positive(Some(self.scale), "scale", "factor");
        positive(self.fixed, "fixed", "time step");
        e
    }
}
