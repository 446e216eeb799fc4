//! Scenes and scheme presets in RON.
//!
//! Reading a file goes through three layers, each of which names the place of a
//! mistake as `file:line:col`:
//! 1. `--set KEY=VALUE` overrides are spliced into the text at their dotted path
//!    ([`ron_index::set`]);
//! 2. serde deserialises the text (unknown keys and missing fields are errors);
//! 3. [`validate`] checks physical sense (positive Δx and density, h/Δx inside
//!    the kernel's range, fluid present and inside the domain, ...).

mod families;
mod packing;
mod probe;
pub mod registry;
pub mod ron_index;
mod scene;
mod scheme;
mod validate;

pub use families::{DensityDiffusion, NumericalViscosity};
pub use packing::{Packing, PackingError};
pub use probe::{Probe, ProbeError, ProbeField, GAUGE_THRESHOLD};
pub use registry::{
    register_density_diffusion, registered_density_diffusion, DensityDiffusionChoice,
};
pub use scene::*;
pub use scheme::*;
pub use validate::{validate, wall_layers};

use ron::extensions::Extensions;
use std::fmt;

/// A configuration error with its location.
#[derive(Clone, Debug, PartialEq)]
pub struct ConfigError {
    /// File (or `--set`).
    pub file: String,
    /// 1-based line (0 when unknown).
    pub line: usize,
    /// 1-based column (0 when unknown).
    pub col: usize,
    /// Dotted path of the field.
    pub field: String,
    /// What is wrong and what was expected.
    pub message: String,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}: field `{}`: {}",
            self.file, self.line, self.col, self.field, self.message
        )
    }
}

impl std::error::Error for ConfigError {}

/// The text of a configuration file with its span index.
#[derive(Clone, Debug)]
pub struct Source {
    /// File name as given by the user.
    pub file: String,
    /// Text after overrides.
    pub text: String,
    root: Option<ron_index::Node>,
}

impl Source {
    /// Wraps text (already overridden).
    pub fn new(file: &str, text: String) -> Self {
        let root = ron_index::index(&text);
        Source {
            file: file.to_string(),
            text,
            root,
        }
    }

    /// An error located at the dotted `path` (or the nearest existing parent).
    pub fn error_at(&self, path: &str, message: impl Into<String>) -> ConfigError {
        let (line, col) = match &self.root {
            Some(r) => ron_index::line_col(&self.text, r.find_nearest(path).start),
            None => (0, 0),
        };
        ConfigError {
            file: self.file.clone(),
            line,
            col,
            field: path.to_string(),
            message: message.into(),
        }
    }
}

/// Splits `KEY=VALUE`.
pub fn parse_override(s: &str) -> Result<(String, String), ConfigError> {
    match s.split_once('=') {
        Some((k, v)) if !k.trim().is_empty() => Ok((k.trim().to_string(), v.trim().to_string())),
        _ => Err(ConfigError {
            file: "--set".into(),
            line: 0,
            col: 0,
            field: s.to_string(),
            message: "expected KEY=VALUE with KEY a dotted path such as `dx` or `scheme.kernel`"
                .into(),
        }),
    }
}

fn apply_overrides(
    file: &str,
    text: &str,
    sets: &[(String, String)],
) -> Result<String, ConfigError> {
    let mut t = text.to_string();
    for (k, v) in sets {
        t = ron_index::set(&t, k, v).map_err(|m| ConfigError {
            file: "--set".into(),
            line: 0,
            col: 0,
            field: k.clone(),
            message: format!("cannot apply to {file}: {m}"),
        })?;
    }
    Ok(t)
}

fn deserialize<T: for<'a> serde::Deserialize<'a>>(src: &Source) -> Result<T, ConfigError> {
    deserialize_with(src, Extensions::IMPLICIT_SOME)
}

/// Deserialises with the RON extensions `ext`.
fn deserialize_with<T: for<'a> serde::Deserialize<'a>>(
    src: &Source,
    ext: Extensions,
) -> Result<T, ConfigError> {
    let opts = ron::Options::default().with_default_extension(ext);
    opts.from_str::<T>(&src.text).map_err(|e| {
        let field = match &e.code {
            ron::Error::MissingStructField { field, .. } => field.to_string(),
            ron::Error::NoSuchStructField { found, .. } => found.to_string(),
            ron::Error::NoSuchEnumVariant { found, .. } => found.to_string(),
            _ => "(syntax)".to_string(),
        };
        ConfigError {
            file: src.file.clone(),
            line: e.position.line,
            col: e.position.col,
            field,
            message: e.code.to_string(),
        }
    })
}

/// Parses any other RON document of the project (a case's `validate.ron`), with
/// the same `file:line:col` errors as scenes and schemes.
pub fn parse_ron<T: for<'a> serde::Deserialize<'a>>(
    file: &str,
    text: &str,
) -> Result<T, ConfigError> {
    deserialize(&Source::new(file, text.to_string()))
}

/// Parses a scene from text, after applying the overrides that do not start with `scheme.`.
pub fn parse_scene(
    file: &str,
    text: &str,
    sets: &[(String, String)],
) -> Result<(Scene, Source), ConfigError> {
    let own: Vec<_> = sets
        .iter()
        .filter(|(k, _)| !k.starts_with("scheme."))
        .cloned()
        .collect();
    let src = Source::new(file, apply_overrides(file, text, &own)?);
    Ok((deserialize(&src)?, src))
}

/// Parses a scheme from text, after applying the overrides that start with `scheme.`.
pub fn parse_scheme(
    file: &str,
    text: &str,
    sets: &[(String, String)],
) -> Result<(SchemeSpec, Source), ConfigError> {
    let own: Vec<_> = sets
        .iter()
        .filter_map(|(k, v)| {
            k.strip_prefix("scheme.")
                .map(|k| (k.to_string(), v.clone()))
        })
        .collect();
    let src = Source::new(file, apply_overrides(file, text, &own)?);
    // A model family is an enum of the model types themselves: the variant's
    // parentheses hold the model's fields (`Antuono(delta: 0.1)`).
    let ext = Extensions::IMPLICIT_SOME | Extensions::UNWRAP_VARIANT_NEWTYPES;
    Ok((deserialize_with(&src, ext)?, src))
}
