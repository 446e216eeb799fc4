//! The stability map: for each swept parameter, a cell per scheme and value
//! coloured by the fraction of the end time reached.

use super::{err, font};
use plotters::prelude::*;
use std::path::Path;

/// One panel of the stability map: rows are schemes, columns the swept values,
/// cells the fraction of the end time reached (`None`: does not apply).
pub struct MapPanel {
    /// Title (the sweep).
    pub title: String,
    /// Column labels.
    pub columns: Vec<String>,
    /// Row labels.
    pub rows: Vec<String>,
    /// `cells[row][column]`.
    pub cells: Vec<Vec<Option<f64>>>,
}

/// Green for a finished run, red to orange by the fraction of t_end reached, grey
/// where the sweep does not apply.
fn reached_colour(f: Option<f64>) -> RGBColor {
    match f {
        None => RGBColor(225, 225, 225),
        Some(f) if f >= 1.0 => RGBColor(110, 190, 110),
        Some(f) => {
            let f = f.clamp(0.0, 1.0);
            let mix = |a: f64, b: f64| (a + (b - a) * f) as u8;
            RGBColor(mix(200.0, 250.0), mix(40.0, 180.0), mix(40.0, 60.0))
        }
    }
}

/// The stability map: one panel per sweep, side by side, sharing the row labels.
pub fn stability_map(path: &Path, title: &str, panels: &[MapPanel]) -> Result<(), String> {
    font();
    let rows = panels.first().map_or(0, |p| p.rows.len());
    let cols: usize = panels.iter().map(|p| p.columns.len()).sum();
    let (label_w, cell_w, cell_h, top, gap) = (190i32, 78i32, 30i32, 90i32, 24i32);
    let w = label_w + cols as i32 * cell_w + panels.len() as i32 * gap + 20;
    let w = w.max(LEGEND_WIDTH);
    let h = top + rows as i32 * cell_h + 40 + LEGEND_HEIGHT;
    super::png(path, (w as u32, h as u32), |root| {
        draw_map(
            root,
            title,
            panels,
            (rows, label_w, cell_w, cell_h, top, gap),
        )
    })
}

/// Draws the map of [`stability_map`] on `root` (rows, then the layout in pixels:
/// label width, cell width and height, top margin, gap between panels).
fn draw_map(
    root: &super::Canvas<'_>,
    title: &str,
    panels: &[MapPanel],
    (rows, label_w, cell_w, cell_h, top, gap): (usize, i32, i32, i32, i32, i32),
) -> Result<(), String> {
    let text = |s: &str, size: i32, x: i32, y: i32| {
        Text::new(
            s.to_string(),
            (x, y),
            ("sans-serif", size).into_font().color(&BLACK),
        )
    };
    root.draw(&text(title, 24, 10, 8)).map_err(err)?;
    if let Some(p) = panels.first() {
        for (r, name) in p.rows.iter().enumerate() {
            let y = top + r as i32 * cell_h + 8;
            root.draw(&text(name, 15, 10, y)).map_err(err)?;
        }
    }
    let mut x = label_w;
    for p in panels {
        root.draw(&text(&p.title, 18, x, top - 52)).map_err(err)?;
        for (c, label) in p.columns.iter().enumerate() {
            let cx = x + c as i32 * cell_w;
            root.draw(&text(label, 13, cx + 4, top - 22)).map_err(err)?;
            for r in 0..p.rows.len() {
                let f = p.cells.get(r).and_then(|row| row.get(c)).copied().flatten();
                let y = top + r as i32 * cell_h;
                let cell = [(cx, y), (cx + cell_w - 2, y + cell_h - 2)];
                root.draw(&Rectangle::new(cell, reached_colour(f).filled()))
                    .map_err(err)?;
                let s = match f {
                    None => "n/a".to_string(),
                    Some(f) if f >= 1.0 => "ok".to_string(),
                    // Rounded down: a run stopped just short of the end reads 0.99, not 1.00.
                    Some(f) => format!("{:.2}", (f * 100.0).floor() / 100.0),
                };
                root.draw(&text(&s, 13, cx + 8, y + 8)).map_err(err)?;
            }
        }
        x += p.columns.len() as i32 * cell_w + gap;
    }
    // The colour legend, under the panels.
    let y = top + rows as i32 * cell_h + 24;
    let keys: [(Option<f64>, &str); 5] = [
        (Some(1.0), "ok: reached the end time"),
        (Some(0.9), "0.90"),
        (Some(0.5), "0.50"),
        (
            Some(0.0),
            "0.00: the fraction of the end time reached before it went unstable",
        ),
        (None, "n/a: the sweep does not apply to the scheme"),
    ];
    let mut kx = 10;
    for (k, (f, label)) in keys.iter().enumerate() {
        // The three fractions share one line of swatches, then their meaning.
        let y = y + if k == 0 {
            0
        } else if k < 4 {
            26
        } else {
            52
        };
        if k == 1 || k == 4 {
            kx = 10;
        }
        root.draw(&Rectangle::new(
            [(kx, y), (kx + 30, y + 18)],
            reached_colour(*f).filled(),
        ))
        .map_err(err)?;
        root.draw(&text(label, 14, kx + 38, y + 2)).map_err(err)?;
        kx += 38 + 10 + 8 * label.chars().count() as i32;
    }
    Ok(())
}

/// Room the colour legend of the stability map takes.
const LEGEND_HEIGHT: i32 = 84;
const LEGEND_WIDTH: i32 = 760;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stability_map_has_its_colour_legend() {
        let panels = [MapPanel {
            title: "courant".into(),
            columns: vec!["0.25".into(), "0.5".into()],
            rows: vec!["molteni".into(), "plain-wcsph".into()],
            cells: vec![vec![Some(1.0), Some(0.42)], vec![None, Some(0.0)]],
        }];
        let path = std::env::temp_dir().join(format!("sph-map-{}.png", std::process::id()));
        stability_map(&path, "map", &panels).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert!(bytes.starts_with(b"\x89PNG"));
        // Width and height from the PNG header: the legend's room is added.
        let be = |k: usize| u32::from_be_bytes(bytes[k..k + 4].try_into().unwrap());
        let (w, h) = (be(16), be(20));
        assert_eq!(
            (w, h),
            (
                LEGEND_WIDTH as u32,
                (90 + 2 * 30 + 40 + LEGEND_HEIGHT) as u32
            )
        );
        std::fs::remove_file(&path).ok();
    }
}
