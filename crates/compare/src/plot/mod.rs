//! PNG plots (plotters, bitmap backend, text drawn with the bundled DejaVu Sans so
//! that no system font library is needed): the schemes' curves against the
//! reference ([`curves`]), accuracy against cost with the Pareto front
//! ([`cost`]), and the stability map ([`map`]).
//!
//! Logarithmic axes are drawn as log10 of the values on a linear axis, labelled
//! with the values themselves ([`axes`]).

pub mod axes;
pub mod cost;
pub mod curves;
pub mod map;

pub use cost::{accuracy_vs_cost, CostFigure, CostPoint};
pub use curves::{curve_figure, curves, CurveFigure, Layout, OVERLAY_MAX};
pub use map::{stability_map, MapPanel};

use plotters::prelude::*;
use std::sync::Once;

/// A box in pixels: (left, top, right, bottom).
pub type Rect = (i32, i32, i32, i32);

static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn font() {
    REGISTER.call_once(|| {
        // The bundled font is valid; a failure would only leave the labels blank.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// Sixteen colours that stay apart on white (Tableau 10, then darker tones).
const COLOURS: [(u8, u8, u8); 16] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
    (188, 189, 34),
    (23, 190, 207),
    (0, 0, 128),
    (128, 0, 0),
    (0, 100, 0),
    (85, 85, 0),
    (75, 0, 130),
    (0, 90, 90),
];

/// The colour of line `k`.
pub fn colour(k: usize) -> RGBColor {
    let (r, g, b) = COLOURS[k % COLOURS.len()];
    RGBColor(r, g, b)
}
