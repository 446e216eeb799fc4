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

use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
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

/// A drawing area over an RGB bitmap in memory.
pub type Canvas<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// Draws with `draw` on a white canvas of `size` pixels and writes it to
/// `path` as an 8-bit RGB PNG (the `png` crate's encoder, so that plotters
/// needs no image library); returns what `draw` returns.
pub fn png<T>(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&Canvas<'_>) -> Result<T, String>,
) -> Result<T, String> {
    let (w, h) = size;
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    let out = {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let out = draw(&root)?;
        root.present().map_err(err)?;
        out
    };
    let at = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let file = std::fs::File::create(path).map_err(|e| at(&e))?;
    let mut enc = ::png::Encoder::new(std::io::BufWriter::new(file), w, h);
    enc.set_color(::png::ColorType::Rgb);
    enc.set_depth(::png::BitDepth::Eight);
    let mut writer = enc.write_header().map_err(|e| at(&e))?;
    writer.write_image_data(&rgb).map_err(|e| at(&e))?;
    writer.finish().map_err(|e| at(&e)).map(|()| out)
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
