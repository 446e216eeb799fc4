//! Density-diffusion models defined outside the workspace, selectable from a
//! scheme file by the name they are registered under:
//!
//! ```ignore
//! sph_scene::register_density_diffusion::<MyDiffusion>("MyDiffusion")?;
//! // schemes/mine.ron: density_diffusion: MyDiffusion(delta: 0.1),
//! ```
//!
//! The model is the user's own file (a [`sph_core::Term`] of both dimensions,
//! a [`sph_core::Model`], serde's `Deserialize`); this one call is its
//! registration. The scheme then holds it as
//! [`DensityDiffusionChoice::Registered`], and the solver runs it in a pair
//! loop of its own: a virtual call per pair and particle, where a
//! built-in model is matched in the family's enum, whose loops it leaves as
//! they are.

use crate::families::DensityDiffusion;
use serde::de::{self, DeserializeOwned, IntoDeserializer};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use sph_core::{DynModel, Model, ParamError, SharedTerm};
use std::sync::RwLock;

/// A scheme's density diffusion: a built-in model of the family or a model a
/// program registered. A scheme file names either the same way
/// (`density_diffusion: Antuono(delta: 0.1)`, `density_diffusion: Mine(xi: 0.1)`).
#[derive(Clone, Debug, PartialEq)]
pub enum DensityDiffusionChoice {
    /// A model of the family.
    Builtin(DensityDiffusion),
    /// A registered model ([`register_density_diffusion`]).
    Registered(SharedTerm),
}

impl From<DensityDiffusion> for DensityDiffusionChoice {
    fn from(d: DensityDiffusion) -> Self {
        DensityDiffusionChoice::Builtin(d)
    }
}

impl From<SharedTerm> for DensityDiffusionChoice {
    fn from(s: SharedTerm) -> Self {
        DensityDiffusionChoice::Registered(s)
    }
}

impl Model for DensityDiffusionChoice {
    fn check(&self) -> Vec<ParamError> {
        match self {
            DensityDiffusionChoice::Builtin(d) => d.check(),
            DensityDiffusionChoice::Registered(s) => s.check(),
        }
    }
    fn is_on(&self) -> bool {
        match self {
            DensityDiffusionChoice::Builtin(d) => d.is_on(),
            DensityDiffusionChoice::Registered(s) => s.is_on(),
        }
    }
    fn strength_mut(&mut self) -> Option<&mut f64> {
        match self {
            DensityDiffusionChoice::Builtin(d) => d.strength_mut(),
            DensityDiffusionChoice::Registered(s) => s.strength_mut(),
        }
    }
}

/// A built-in model as its variant; a registered one by its name alone (its
/// parameters are the model's own and it need not serialise them).
impl Serialize for DensityDiffusionChoice {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            DensityDiffusionChoice::Builtin(d) => d.serialize(s),
            DensityDiffusionChoice::Registered(t) => s.serialize_str(t.name()),
        }
    }
}

/// Parses a registered model's parameters.
type Parse = for<'de> fn(
    &'static str,
    &mut dyn erased_serde::Deserializer<'de>,
) -> Result<SharedTerm, erased_serde::Error>;

static DENSITY_DIFFUSION: RwLock<Vec<(&'static str, Parse)>> = RwLock::new(Vec::new());

fn parse<M: DynModel + DeserializeOwned>(
    name: &'static str,
    d: &mut dyn erased_serde::Deserializer<'_>,
) -> Result<SharedTerm, erased_serde::Error> {
    Ok(SharedTerm::new(name, erased_serde::deserialize::<M>(d)?))
}

/// Makes `M` selectable as `density_diffusion: NAME(…)` in every scheme read
/// after this call (by this process). An error when `name` is a built-in model
/// or already registered; registering the same type under the same name again
/// is not an error.
pub fn register_density_diffusion<M: DynModel + DeserializeOwned>(
    name: &'static str,
) -> Result<(), String> {
    if DensityDiffusion::NAMES.contains(&name) {
        return Err(format!("`{name}` is a built-in density-diffusion model"));
    }
    let mut list = DENSITY_DIFFUSION.write().unwrap_or_else(|e| e.into_inner());
    let entry: Parse = parse::<M>;
    match list.iter().find(|(n, _)| *n == name) {
        Some((_, p)) if std::ptr::fn_addr_eq(*p, entry) => Ok(()),
        Some(_) => Err(format!(
            "`{name}` is already registered as another density-diffusion model"
        )),
        None => {
            list.push((name, entry));
            Ok(())
        }
    }
}

/// The registered density-diffusion models' names, in order of registration.
pub fn registered_density_diffusion() -> Vec<&'static str> {
    let list = DENSITY_DIFFUSION.read().unwrap_or_else(|e| e.into_inner());
    list.iter().map(|(n, _)| *n).collect()
}

fn lookup(name: &str) -> Option<(&'static str, Parse)> {
    let list = DENSITY_DIFFUSION.read().unwrap_or_else(|e| e.into_inner());
    list.iter().find(|(n, _)| *n == name).copied()
}

/// Reads the scheme's `density_diffusion` field: a built-in model by its
/// variant, a registered one by its name.
pub(crate) fn density_diffusion<'de, D: Deserializer<'de>>(
    d: D,
) -> Result<Option<DensityDiffusionChoice>, D::Error> {
    d.deserialize_option(OptionVisitor)
}

struct OptionVisitor;

impl<'de> de::Visitor<'de> for OptionVisitor {
    type Value = Option<DensityDiffusionChoice>;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a density-diffusion model")
    }
    fn visit_none<E: de::Error>(self) -> Result<Self::Value, E> {
        Ok(None)
    }
    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        d.deserialize_enum("DensityDiffusion", DensityDiffusion::NAMES, FamilyVisitor)
            .map(Some)
    }
}

struct FamilyVisitor;

impl<'de> de::Visitor<'de> for FamilyVisitor {
    type Value = DensityDiffusionChoice;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a density-diffusion model")
    }
    fn visit_enum<A: de::EnumAccess<'de>>(self, data: A) -> Result<Self::Value, A::Error> {
        let (Ident(name), variant) = data.variant::<Ident>()?;
        if let Some((name, parse)) = lookup(&name) {
            return de::VariantAccess::newtype_variant_seed(variant, Registered { name, parse })
                .map(DensityDiffusionChoice::Registered);
        }
        let builtin = DensityDiffusion::NAMES.iter().any(|n| *n == name) && name != "Riemann";
        if !builtin {
            let known: Vec<String> = (DensityDiffusion::NAMES.iter().copied())
                .filter(|n| *n != "Riemann")
                .chain(registered_density_diffusion())
                .map(|n| format!("`{n}`"))
                .collect();
            return Err(de::Error::custom(format!(
                "unknown variant `{name}`, expected one of {}",
                known.join(", ")
            )));
        }
        DensityDiffusion::deserialize(Replay { name, variant }).map(DensityDiffusionChoice::Builtin)
    }
}

/// A variant's name, read as the identifier it is.
struct Ident(String);

impl<'de> Deserialize<'de> for Ident {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl de::Visitor<'_> for V {
            type Value = Ident;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("the name of a density-diffusion model")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Ident, E> {
                Ok(Ident(v.to_string()))
            }
        }
        d.deserialize_identifier(V)
    }
}

/// A registered model's parameters, read through its own `Deserialize`.
struct Registered {
    name: &'static str,
    parse: Parse,
}

impl<'de> de::DeserializeSeed<'de> for Registered {
    type Value = SharedTerm;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<SharedTerm, D::Error> {
        let mut erased = <dyn erased_serde::Deserializer>::erase(d);
        (self.parse)(self.name, &mut erased).map_err(de::Error::custom)
    }
}

/// An enum whose variant name was already read: hands the name and the rest
/// of the input to the family's derived `Deserialize`.
struct Replay<A> {
    name: String,
    variant: A,
}

impl<'de, A: de::VariantAccess<'de>> Deserializer<'de> for Replay<A> {
    type Error = A::Error;
    fn deserialize_any<W: de::Visitor<'de>>(self, w: W) -> Result<W::Value, A::Error> {
        w.visit_enum(self)
    }
    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
        bytes byte_buf option unit unit_struct newtype_struct seq tuple
        tuple_struct map struct enum identifier ignored_any
    }
}

impl<'de, A: de::VariantAccess<'de>> de::EnumAccess<'de> for Replay<A> {
    type Error = A::Error;
    type Variant = A;
    fn variant_seed<S: de::DeserializeSeed<'de>>(self, seed: S) -> Result<(S::Value, A), A::Error> {
        let value = seed.deserialize(self.name.into_deserializer())?;
        Ok((value, self.variant))
    }
}
