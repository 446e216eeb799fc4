//! `enum_term!`: an enum of terms that is itself a term.

/// Declares an enum of terms that is itself a term and a [`crate::Model`], each
/// method delegating to the active variant (one predicted `match` per call): how
/// a run-time slot selects one model of a family. Every variant's type
/// implements [`crate::Model`]; attributes before the name (derives) and before
/// each variant (serde's) are passed on.
///
/// ```ignore
/// enum_term!(pub Diffusion { Molteni(MolteniColagrossi), Antuono(Antuono) });
/// ```
#[macro_export]
macro_rules! enum_term {
    ($(#[$m:meta])* $vis:vis $name:ident { $($(#[$vm:meta])* $var:ident($(#[$fm:meta])* $ty:ty)),+ $(,)? }) => {
        $(#[$m])*
        #[derive(Copy, Clone, Debug)]
        $vis enum $name {
            $($(#[$vm])* $var($(#[$fm])* $ty)),+
        }
        impl $name {
            /// The variants' names, in order (the names a scheme file selects by).
            pub const NAMES: &'static [&'static str] = &[$(stringify!($var)),+];
        }
        impl<D: $crate::Dim> $crate::Term<D> for $name
        where
            $($ty: $crate::Term<D>),+
        {
            fn class(&self) -> $crate::TermClass {
                match self { $($name::$var(t) => $crate::Term::<D>::class(t)),+ }
            }
            fn needs(&self) -> $crate::Needs {
                match self { $($name::$var(t) => $crate::Term::<D>::needs(t)),+ }
            }
            fn needs_standard(&self) -> $crate::Needs {
                match self { $($name::$var(t) => $crate::Term::<D>::needs_standard(t)),+ }
            }
            fn evolves(&self) -> $crate::Evolved {
                match self { $($name::$var(t) => $crate::Term::<D>::evolves(t)),+ }
            }
            #[inline(always)]
            fn pair(&self, f: &$crate::Fields<'_, D>, g: &$crate::PairGeom<D>, acc: &mut $crate::Rates<D>) {
                match self { $($name::$var(t) => $crate::Term::<D>::pair(t, f, g, acc)),+ }
            }
            #[inline(always)]
            fn particle(&self, f: &$crate::Fields<'_, D>, i: usize, acc: &mut $crate::Rates<D>) {
                match self { $($name::$var(t) => $crate::Term::<D>::particle(t, f, i, acc)),+ }
            }
            fn dt_bound(&self, ctx: &$crate::Context) -> Option<f64> {
                match self { $($name::$var(t) => $crate::Term::<D>::dt_bound(t, ctx)),+ }
            }
            fn has_flow_bound(&self) -> bool {
                match self { $($name::$var(t) => $crate::Term::<D>::has_flow_bound(t)),+ }
            }
            #[inline(always)]
            fn flow_dt_rate(&self, f: &$crate::Fields<'_, D>, g: &$crate::PairGeom<D>) -> f64 {
                match self { $($name::$var(t) => $crate::Term::<D>::flow_dt_rate(t, f, g)),+ }
            }
            fn info(&self, ctx: &$crate::Context) -> Vec<$crate::TermInfo> {
                match self { $($name::$var(t) => $crate::Term::<D>::info(t, ctx)),+ }
            }
            #[inline(always)]
            fn pair_mode(&self, mode: $crate::EvalMode, f: &$crate::Fields<'_, D>, g: &$crate::PairGeom<D>, q: &mut $crate::Rates<D>, d: &mut $crate::Rates<D>) {
                match self { $($name::$var(t) => $crate::Term::<D>::pair_mode(t, mode, f, g, q, d)),+ }
            }
            #[inline(always)]
            fn pair_both(&self, f: &$crate::Fields<'_, D>, g: &$crate::PairGeom<D>, gs: &$crate::PairGeom<D>, acc_i: &mut $crate::Rates<D>, acc_j: &mut $crate::Rates<D>) {
                match self { $($name::$var(t) => $crate::Term::<D>::pair_both(t, f, g, gs, acc_i, acc_j)),+ }
            }
            #[inline(always)]
            #[allow(clippy::too_many_arguments)]
            fn pair_mode_both(&self, mode: $crate::EvalMode, f: &$crate::Fields<'_, D>, g: &$crate::PairGeom<D>, gs: &$crate::PairGeom<D>, qi: &mut $crate::Rates<D>, di: &mut $crate::Rates<D>, qj: &mut $crate::Rates<D>, dj: &mut $crate::Rates<D>) {
                match self { $($name::$var(t) => $crate::Term::<D>::pair_mode_both(t, mode, f, g, gs, qi, di, qj, dj)),+ }
            }
            #[inline(always)]
            fn particle_mode(&self, mode: $crate::EvalMode, f: &$crate::Fields<'_, D>, i: usize, q: &mut $crate::Rates<D>, d: &mut $crate::Rates<D>) {
                match self { $($name::$var(t) => $crate::Term::<D>::particle_mode(t, mode, f, i, q, d)),+ }
            }
        }
        impl $crate::Model for $name {
            fn check(&self) -> Vec<$crate::ParamError> {
                match self { $($name::$var(t) => $crate::Model::check(t)),+ }
            }
            fn is_on(&self) -> bool {
                match self { $($name::$var(t) => $crate::Model::is_on(t)),+ }
            }
            fn strength_mut(&mut self) -> Option<&mut f64> {
                match self { $($name::$var(t) => $crate::Model::strength_mut(t)),+ }
            }
        }
    };
}
