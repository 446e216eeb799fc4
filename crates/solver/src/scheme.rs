//! [`Scheme`]: one scheme value, from a preset file or built in Rust.
//!
//! ```ignore
//! let run = Scheme::new("mine")
//!     .density_diffusion(DensityDiffusion::Antuono(Antuono { delta: 0.1 }))
//!     .delta_sph_viscosity(DeltaSphViscosity { alpha: 0.02 })
//!     .integrator(IntegratorKind::Rk4)
//!     .term(MyTerm)
//!     .build::<D2, WendlandC2>(&scene)?   // the kernel, named once
//!     .run(&mut outputs)?;
//! ```
//!
//! The scheme owns every scheme decision: the kernel, the integrator and its
//! Courant coefficient, the terms and the time-step bounds they impose, the
//! shifting, the density filter, the neighbour skin. A preset file and the
//! builder calls that name the same models give the same [`SchemeSpec`].

use crate::run::Run;
use crate::slots::{DensityDiffusion, StandardTerms};
use sph_core::{Dim, ShapeVisitor, Shaped, Term};
use sph_diffusion::{AcousticDamper, DeltaSphViscosity, DensityFilter, Xsph};
use sph_integrators::{AnyIntegrator, Integrator, IntegratorKind};
use sph_kernels::{Kernel, KernelKind};
use sph_riemann::RiemannSph;
use sph_scene::{Scene, SchemeSpec, ShiftingSpec, TimeStepSpec};
use sph_shifting::LesViscosity;
use sph_terms::{ArtificialViscosity, PressureForm};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// The integrator of a scheme: a kind a preset names, or a user's own
/// ([`Scheme::with_integrator`]).
pub trait IntegratorChoice<D: Dim> {
    /// The integrator it makes.
    type Made: Integrator<D>;
    /// A fresh integrator.
    fn make(&self) -> Self::Made;
}

impl<D: Dim> IntegratorChoice<D> for IntegratorKind {
    type Made = AnyIntegrator<D>;
    fn make(&self) -> AnyIntegrator<D> {
        AnyIntegrator::new(*self)
    }
}

/// A user's integrator, cloned fresh for each run.
#[derive(Clone, Debug)]
pub struct Own<J>(pub J);

impl<D: Dim, J: Integrator<D> + Clone> IntegratorChoice<D> for Own<J> {
    type Made = J;
    fn make(&self) -> J {
        self.0.clone()
    }
}

/// A scheme: the [`SchemeSpec`] a preset file holds, the terms a Rust user
/// adds (`X`, a tuple) and the integrator (`I`).
#[derive(Clone, Debug)]
pub struct Scheme<X = (), I = IntegratorKind> {
    spec: SchemeSpec,
    extra: X,
    integrator: I,
}

impl Scheme {
    /// A scheme with nothing switched on beyond the standard terms (continuity,
    /// pressure gradient, the scene's viscosity and body forces), Wendland C2,
    /// kick-drift-kick, the default time-step coefficients.
    pub fn new(name: &str) -> Self {
        Scheme::from(SchemeSpec::new(name))
    }
}

impl From<SchemeSpec> for Scheme {
    fn from(spec: SchemeSpec) -> Self {
        Scheme {
            integrator: spec.integrator,
            spec,
            extra: (),
        }
    }
}

/// A builder method that sets one field of the spec.
macro_rules! setter {
    ($(#[$m:meta])* $name:ident: $t:ty => |$s:ident, $v:ident| $body:expr) => {
        $(#[$m])*
        pub fn $name(mut self, $v: $t) -> Self {
            let $s = &mut self.spec;
            $body;
            self
        }
    };
}

impl<X, I> Scheme<X, I> {
    /// The scheme value (what a preset file deserialises into).
    pub fn spec(&self) -> &SchemeSpec {
        &self.spec
    }
    setter!(
        /// One-line description.
        description: &str => |s, v| s.description = v.to_string());
    setter!(
        /// The smoothing kernel the scheme names (what a preset file says;
        /// [`Scheme::build`] sets it from its kernel type).
        kernel: KernelKind => |s, v| s.kernel = v);
    setter!(
        /// Form of the pressure gradient.
        pressure_gradient: PressureForm => |s, v| s.pressure_gradient = v);
    setter!(
        /// Monaghan–Gingold artificial viscosity.
        artificial_viscosity: ArtificialViscosity => |s, v| s.artificial_viscosity = Some(v));
    setter!(
        /// The δ-SPH momentum viscosity.
        delta_sph_viscosity: DeltaSphViscosity => |s, v| s.delta_sph_viscosity = Some(v));
    setter!(
        /// δ-LES-SPH eddy viscosity.
        eddy_viscosity: LesViscosity => |s, v| s.eddy_viscosity = Some(v));
    setter!(
        /// A density-diffusion model (or EDAC's pressure equation).
        density_diffusion: DensityDiffusion => |s, v| s.density_diffusion = Some(v.into()));
    setter!(
        /// Riemann fluxes in place of the density diffusion.
        riemann: RiemannSph => |s, v| s.riemann = Some(v));
    setter!(
        /// Particle shifting.
        shifting: ShiftingSpec => |s, v| s.shifting = Some(v));
    setter!(
        /// XSPH.
        xsph: Xsph => |s, v| s.xsph = Some(v));
    setter!(
        /// Density re-initialisation.
        density_filter: DensityFilter => |s, v| s.density_filter = Some(v));
    setter!(
        /// The acoustic damper.
        acoustic_damper: AcousticDamper => |s, v| s.acoustic_damper = Some(v));
    setter!(
        /// The tensile instability control of δ⁺-SPH.
        tensile_control: bool => |s, v| s.tensile_control = v);
    setter!(
        /// The laminar viscosity's regularisation of |r_ij|².
        viscous_regularisation: sph_terms::ViscousRegularisation => |s, v| s.viscous_regularisation = v);
    setter!(
        /// Whether walls may pull fluid through the pressure term.
        wall_suction: bool => |s, v| s.wall_suction = v);
    setter!(
        /// Time-step coefficients.
        time_step: TimeStepSpec => |s, v| s.time_step = v);
    setter!(
        /// Neighbour-list skin, as a fraction of the support.
        neighbour_skin: f64 => |s, v| s.neighbour_skin = v);

    /// A preset integrator (its own Courant coefficient applies unless
    /// `time_step.courant` is set).
    pub fn integrator(mut self, kind: IntegratorKind) -> Scheme<X, IntegratorKind> {
        self.spec.integrator = kind;
        Scheme {
            spec: self.spec,
            extra: self.extra,
            integrator: kind,
        }
    }

    /// A user's integrator (any [`Integrator`] that can be cloned), with its own
    /// Courant coefficient.
    pub fn with_integrator<J>(self, j: J) -> Scheme<X, Own<J>> {
        Scheme {
            spec: self.spec,
            extra: self.extra,
            integrator: Own(j),
        }
    }

    /// Adds a term of the user's to every pair and particle of the run.
    pub fn term<Y>(self, y: Y) -> Scheme<(X, Y), I> {
        Scheme {
            spec: self.spec,
            extra: (self.extra, y),
            integrator: self.integrator,
        }
    }

    /// The run of `scene` with this scheme in dimension `D` with kernel `K`,
    /// ready to step or to run (the scheme's kernel becomes `K`).
    pub fn build<D: Dim, K: Kernel>(&self, scene: &Scene) -> Result<SchemeRun<D, K, X, I>, String>
    where
        X: UserTerms<D>,
        I: IntegratorChoice<D>,
    {
        let mut spec = self.spec.clone();
        spec.kernel = K::KIND;
        let errors = spec.check();
        if let Some(e) = errors.first() {
            return Err(format!(
                "scheme `{}`: {}: {}",
                spec.name, e.field, e.message
            ));
        }
        let terms = self
            .extra
            .clone()
            .added_to(crate::standard_terms::<D>(scene, &spec));
        Run::new(
            scene,
            &spec,
            terms,
            self.integrator.make(),
            Arc::new(AtomicBool::new(false)),
        )
    }
}

/// The run [`Scheme::build`] gives: the scheme's terms with the user's, and its
/// integrator.
pub type SchemeRun<D, K, X, I> =
    Run<D, K, <X as UserTerms<D>>::Set, <I as IntegratorChoice<D>>::Made>;

/// The terms a Rust user adds to a scheme ([`Scheme::term`]): none (`()`), or
/// a chain of them (`((), A)`, `(((), A), B)`, …).
pub trait UserTerms<D: Dim>: Clone {
    /// The term set of the run. With no user term it is the preset set itself,
    /// so that the run is the type `sph run` builds and its simulation is the
    /// one compiled in this crate, not compiled again in the user's.
    type Set: Shaped<D>;
    /// The set of `standard` with these terms appended.
    fn added_to(self, standard: StandardTerms<D>) -> Self::Set;
}

impl<D: Dim> UserTerms<D> for () {
    type Set = StandardTerms<D>;
    fn added_to(self, standard: StandardTerms<D>) -> StandardTerms<D> {
        standard
    }
}

impl<D: Dim, X: Clone, Y: Clone> UserTerms<D> for (X, Y)
where
    (X, Y): Term<D>,
{
    type Set = WithTerms<D, (X, Y)>;
    fn added_to(self, standard: StandardTerms<D>) -> WithTerms<D, (X, Y)> {
        WithTerms {
            standard,
            extra: self,
        }
    }
}

/// The preset term set with a user's terms added to it.
#[derive(Clone, Debug)]
pub struct WithTerms<D: Dim, X> {
    /// The terms the scheme's models switch on.
    pub standard: StandardTerms<D>,
    /// The user's.
    pub extra: X,
}

sph_core::term_as!([X: Term<D>] WithTerms<D, X>, |m| (&m.standard, &m.extra));

impl<D: Dim, X: Term<D>> Shaped<D> for WithTerms<D, X> {
    fn with_shape<V: ShapeVisitor<D>>(&self, v: V) -> V::Out {
        // The active standard terms as a shape, the user's appended to it.
        self.standard.with_shape(Append {
            inner: v,
            extra: &self.extra,
        })
    }
}

/// Hands a visitor the shape it receives with `extra` appended.
struct Append<'a, V, X> {
    inner: V,
    extra: &'a X,
}

impl<D: Dim, V: ShapeVisitor<D>, X: Term<D>> ShapeVisitor<D> for Append<'_, V, X> {
    type Out = V::Out;
    fn visit<T: Term<D>>(self, terms: &T) -> V::Out {
        self.inner.visit(&(terms, self.extra))
    }
    fn is_combined(&self) -> bool {
        self.inner.is_combined()
    }
    fn visit_combined<T: Term<D>>(self, terms: &T) -> V::Out {
        self.inner.visit_combined(&(terms, self.extra))
    }
}
