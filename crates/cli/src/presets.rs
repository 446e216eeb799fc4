//! Scheme presets embedded from `schemes/`, and loading a scheme by name or file.

include!(concat!(env!("OUT_DIR"), "/presets.rs"));

use sph_scene::{parse_scheme, ConfigError, SchemeSpec, Source};

/// Loads `--scheme NAME|FILE` (a path wins over a preset of the same name).
pub fn load(arg: &str, sets: &[(String, String)]) -> Result<(SchemeSpec, Source), ConfigError> {
    let path = std::path::Path::new(arg);
    if path.is_file() {
        let text = std::fs::read_to_string(path).map_err(|e| ConfigError {
            file: arg.into(),
            line: 0,
            col: 0,
            field: "(file)".into(),
            message: e.to_string(),
        })?;
        return parse_scheme(arg, &text, sets);
    }
    match PRESETS.iter().find(|(n, _)| *n == arg) {
        Some((n, text)) => parse_scheme(&format!("schemes/{n}.ron"), text, sets),
        None => Err(ConfigError {
            file: "--scheme".into(),
            line: 0,
            col: 0,
            field: arg.into(),
            message: format!(
                "no such preset or file; presets: {}",
                PRESETS.iter().map(|p| p.0).collect::<Vec<_>>().join(", ")
            ),
        }),
    }
}
