//! Curve plots: one line per scheme with the case's reference data, all in one
//! axes (overlay: a colour per scheme) or one panel per scheme sharing the axes
//! (grid). A plot is first built as a [`CurveFigure`] — panels, axes with their
//! ticks, the series clipped to their panel, the legend — and then drawn from
//! it, so that what a PNG shows can be checked on the figure.

use super::axes::{clip, extent, padded, y_range, Axis};
use super::{colour, err, font, Rect};
use crate::cases::CurvePlot;
use plotters::prelude::*;
use std::path::Path;

/// How the schemes' lines share the figure.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Layout {
    /// All in one axes, a colour per scheme.
    Overlay,
    /// One panel per scheme, the axes shared.
    Grid,
}

/// More lines than this are drawn as a grid, unless an overlay is asked for.
pub const OVERLAY_MAX: usize = 6;

/// Reference series of more points than this are drawn as a line.
const POINTS_MAX: usize = 40;

/// How a series is drawn.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Mark {
    /// A line through the points.
    Line,
    /// A circle at each point.
    Points,
}

/// A series as drawn: its pieces inside the panel, in axis units.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Reference data (or a scheme's line).
    pub reference: bool,
    /// Colour (r, g, b).
    pub colour: (u8, u8, u8),
    /// Line or points.
    pub mark: Mark,
    /// The polylines (or points) left inside the panel's axes after clipping.
    pub pieces: Vec<Vec<(f64, f64)>>,
}

/// One panel.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Caption (a grid panel's scheme).
    pub caption: Option<String>,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// References first, then the schemes.
    pub series: Vec<Series>,
}

/// A legend entry.
#[derive(Clone, Debug, PartialEq)]
pub struct LegendEntry {
    /// Label.
    pub label: String,
    /// Reference data (or a scheme).
    pub reference: bool,
    /// Colour.
    pub colour: (u8, u8, u8),
    /// As drawn.
    pub mark: Mark,
}

/// A curve plot as it will be drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct CurveFigure {
    /// Pixels (width, height).
    pub size: (u32, u32),
    /// Title.
    pub title: String,
    /// Overlay or grid.
    pub layout: Layout,
    /// The panels, row by row.
    pub panels: Vec<Panel>,
    /// Every reference (with its source) and every scheme.
    pub legend: Vec<LegendEntry>,
    /// Whether a few spikes were cut off the shared y range (the title says so).
    pub clipped: bool,
    /// Height of the grid's legend strip under the title (0 for an overlay,
    /// whose legend is a column right of its axes, clear of the data).
    pub legend_strip: u32,
}

const BLACK_RGB: (u8, u8, u8) = (0, 0, 0);
const GREY_RGB: (u8, u8, u8) = (120, 120, 120);

/// Height of a row of a legend.
const LEGEND_ROW: u32 = 24;

/// Entries per row of the grid's legend strip: references, then schemes.
const REFERENCES_PER_ROW: usize = 2;
const SCHEMES_PER_ROW: usize = 4;

/// Width of the overlay's legend column, right of its axes.
const LEGEND_COLUMN: u32 = 380;

fn rgb(c: (u8, u8, u8)) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

/// The figure of `plot` with the schemes' `lines` (label, points).
pub fn curve_figure(
    plot: &CurvePlot,
    lines: &[(String, Vec<(f64, f64)>)],
    layout: Layout,
) -> Result<CurveFigure, String> {
    let x_max = plot.x_max.unwrap_or(f64::INFINITY);
    let ty = |y: f64| if plot.log_y { y.max(1e-300).log10() } else { y };
    let tr = |pts: &[(f64, f64)]| -> Vec<(f64, f64)> {
        pts.iter()
            .filter(|p| p.0 <= x_max)
            .map(|&(x, y)| (x, ty(y)))
            .collect()
    };
    let refs: Vec<(String, Vec<(f64, f64)>)> = plot
        .references
        .iter()
        .map(|(l, p)| (l.clone(), tr(p)))
        .collect();
    let runs: Vec<(String, Vec<(f64, f64)>)> =
        lines.iter().map(|(l, p)| (l.clone(), tr(p))).collect();
    let xs = refs
        .iter()
        .chain(&runs)
        .flat_map(|(_, p)| p.iter().map(|q| q.0));
    let (Some((x0, x1)), Some(((y0, y1), clipped))) = (
        extent(xs),
        y_range(
            &refs
                .iter()
                .flat_map(|(_, p)| p.iter().map(|q| q.1))
                .collect::<Vec<_>>(),
            &runs
                .iter()
                .flat_map(|(_, p)| p.iter().map(|q| q.1))
                .collect::<Vec<_>>(),
        ),
    ) else {
        return Err(format!("{}: nothing to plot", plot.curve));
    };
    let x = Axis::new(&plot.x_label, padded(x0, x1), false);
    let y = Axis::new(&plot.y_label, padded(y0, y1), plot.log_y);
    let (xr, yr) = (x.range, y.range);
    let references: Vec<Series> = refs
        .iter()
        .enumerate()
        .map(|(r, (label, pts))| {
            let mark = if pts.len() <= POINTS_MAX {
                Mark::Points
            } else {
                Mark::Line
            };
            let pieces = match mark {
                Mark::Points => pts
                    .iter()
                    .filter(|p| p.0 >= xr.0 && p.0 <= xr.1 && p.1 >= yr.0 && p.1 <= yr.1)
                    .map(|&p| vec![p])
                    .collect(),
                Mark::Line => clip(pts, xr, yr),
            };
            Series {
                label: label.clone(),
                reference: true,
                colour: if r == 0 { BLACK_RGB } else { GREY_RGB },
                mark,
                pieces,
            }
        })
        .collect();
    let schemes: Vec<Series> = runs
        .iter()
        .enumerate()
        .map(|(k, (label, pts))| {
            let c = colour(k);
            Series {
                label: label.clone(),
                reference: false,
                colour: (c.0, c.1, c.2),
                mark: Mark::Line,
                pieces: clip(pts, xr, yr),
            }
        })
        .collect();
    let legend = references
        .iter()
        .chain(&schemes)
        .map(|s| LegendEntry {
            label: s.label.clone(),
            reference: s.reference,
            colour: s.colour,
            mark: s.mark,
        })
        .collect();
    let panels: Vec<Panel> = match layout {
        Layout::Overlay => vec![Panel {
            caption: None,
            x: x.clone(),
            y: y.clone(),
            series: references.iter().chain(&schemes).cloned().collect(),
        }],
        Layout::Grid => schemes
            .iter()
            .map(|s| Panel {
                caption: Some(s.label.clone()),
                x: x.clone(),
                y: y.clone(),
                series: references.iter().cloned().chain([s.clone()]).collect(),
            })
            .collect(),
    };
    let legend_strip = match layout {
        Layout::Overlay => 0,
        Layout::Grid => LEGEND_ROW * legend_rows(&references, &schemes) + 8,
    };
    let size = match layout {
        Layout::Overlay => (1200 + LEGEND_COLUMN, 800),
        Layout::Grid => (1600, 1200 + legend_strip),
    };
    let mut title = plot.title.clone();
    if clipped {
        title.push_str(" (y axis cut at the spikes)");
    }
    Ok(CurveFigure {
        size,
        title,
        layout,
        panels,
        legend,
        clipped,
        legend_strip,
    })
}

/// Rows of the grid's legend strip: the references, then the schemes four to a row.
fn legend_rows(references: &[Series], schemes: &[Series]) -> u32 {
    (references.len().div_ceil(REFERENCES_PER_ROW) + schemes.len().div_ceil(SCHEMES_PER_ROW)) as u32
}

/// Builds the figure of `plot` and draws it to `path`; returns the figure.
pub fn curves(
    path: &Path,
    plot: &CurvePlot,
    lines: &[(String, Vec<(f64, f64)>)],
    layout: Layout,
) -> Result<CurveFigure, String> {
    let fig = curve_figure(plot, lines, layout)?;
    render(path, &fig)?;
    Ok(fig)
}

/// Draws a figure.
pub fn render(path: &Path, fig: &CurveFigure) -> Result<(), String> {
    super::png(path, fig.size, |root| draw(root, fig).map(|_| ()))
}

/// Draws a figure on `root` (filled white by the caller); returns each
/// panel's plotting area in pixels.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    fig: &CurveFigure,
) -> Result<Vec<Rect>, String> {
    font();
    let titled = root.titled(&fig.title, ("sans-serif", 28)).map_err(err)?;
    let grid = fig.layout == Layout::Grid;
    let body = if grid {
        let (strip, body) = titled.split_vertically(fig.legend_strip as i32);
        legend_strip(&strip, &fig.legend)?;
        body
    } else {
        let (body, column) = titled.split_horizontally((fig.size.0 - LEGEND_COLUMN) as i32);
        legend_column(&column, &fig.legend)?;
        body
    };
    let cols = (fig.panels.len() as f64).sqrt().ceil().max(1.0) as usize;
    let rows = fig.panels.len().div_ceil(cols).max(1);
    let areas = body.split_evenly((rows, cols));
    areas
        .iter()
        .zip(&fig.panels)
        .map(|(area, panel)| draw_panel(area, panel, grid))
        .collect()
}

/// One legend entry, its swatch at (x, y) (the row's top left).
fn legend_entry<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    e: &LegendEntry,
    (x, y): (i32, i32),
) -> Result<(), String> {
    let c = rgb(e.colour);
    let cy = y + LEGEND_ROW as i32 / 2;
    match e.mark {
        Mark::Points => area.draw(&Circle::new((x + 10, cy), 6, c.stroke_width(2))),
        Mark::Line => area.draw(&PathElement::new(
            vec![(x, cy), (x + 24, cy)],
            c.stroke_width(3),
        )),
    }
    .map_err(err)?;
    area.draw(&Text::new(
        e.label.clone(),
        (x + 32, cy - 9),
        ("sans-serif", 15).into_font().color(&BLACK),
    ))
    .map_err(err)
}

/// The grid's legend: the references two to a row, then the schemes four to a row.
fn legend_strip<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    legend: &[LegendEntry],
) -> Result<(), String> {
    let (w, _) = area.dim_in_pixel();
    let (refs, schemes): (Vec<&LegendEntry>, Vec<&LegendEntry>) =
        legend.iter().partition(|e| e.reference);
    let mut y = 4;
    for (entries, per_row) in [(refs, REFERENCES_PER_ROW), (schemes, SCHEMES_PER_ROW)] {
        for row in entries.chunks(per_row) {
            for (k, e) in row.iter().enumerate() {
                let x = 20 + k as i32 * (w as i32 - 40) / per_row as i32;
                legend_entry(area, e, (x, y))?;
            }
            y += LEGEND_ROW as i32;
        }
    }
    Ok(())
}

/// The overlay's legend: one entry per row, from the top of the axes.
fn legend_column<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    legend: &[LegendEntry],
) -> Result<(), String> {
    for (k, e) in legend.iter().enumerate() {
        legend_entry(area, e, (10, 20 + k as i32 * LEGEND_ROW as i32))?;
    }
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
    small: bool,
) -> Result<Rect, String> {
    let (x, y) = (&panel.x, &panel.y);
    let mut b = ChartBuilder::on(area);
    b.margin(if small { 8 } else { 15 })
        .x_label_area_size(if small { 40 } else { 55 })
        .y_label_area_size(if small { 62 } else { 85 });
    if let Some(c) = &panel.caption {
        b.caption(c, ("sans-serif", 16));
    }
    let mut chart = b.build_cartesian_2d(x.coord(), y.coord()).map_err(err)?;
    let xl = |v: &f64| x.tick_label(*v);
    let yl = |v: &f64| y.tick_label(*v);
    chart
        .configure_mesh()
        .x_label_formatter(&xl)
        .y_label_formatter(&yl)
        .x_desc(&x.label)
        .y_desc(&y.label)
        .label_style(("sans-serif", if small { 12 } else { 16 }))
        .axis_desc_style(("sans-serif", if small { 13 } else { 20 }))
        .draw()
        .map_err(err)?;
    for s in &panel.series {
        let c = rgb(s.colour);
        let elements: Vec<DynElement<'static, DB, (f64, f64)>> = match s.mark {
            Mark::Points => s
                .pieces
                .iter()
                .flatten()
                .map(|&p| Circle::new(p, if small { 4 } else { 6 }, c.stroke_width(2)).into_dyn())
                .collect(),
            // Segment by segment: a thick polyline is drawn with mitred joins,
            // which shoot far past the points at a sharp spike (out of the
            // panel, into the captions); separate segments have none.
            Mark::Line => s
                .pieces
                .iter()
                .flat_map(|p| p.windows(2))
                .map(|w| {
                    PathElement::new(w.to_vec(), c.stroke_width(if s.reference { 3 } else { 2 }))
                        .into_dyn()
                })
                .collect(),
        };
        chart.draw_series(elements).map_err(err)?;
    }
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    Ok((xr.start, yr.start, xr.end, yr.end))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Labelled lines.
    type Lines = Vec<(String, Vec<(f64, f64)>)>;

    /// A front-like plot: reference points, and `n` schemes with a spike each.
    fn plot_and_lines(n: usize) -> (CurvePlot, Lines) {
        let plot = CurvePlot {
            curve: "front".into(),
            title: "dambreak: surge front".into(),
            x_label: "t √(g/H)".into(),
            y_label: "x_front / H".into(),
            log_y: false,
            x_max: Some(3.0),
            references: vec![(
                "Koshizuka & Oka 1996 (experiment)".into(),
                (0..12)
                    .map(|k| (0.25 * k as f64, 1.0 + 0.3 * k as f64))
                    .collect(),
            )],
        };
        let lines = (0..n)
            .map(|s| {
                let pts: Vec<(f64, f64)> = (0..400)
                    .map(|k| {
                        let t = 0.01 * k as f64;
                        let spike = if k == 100 + 10 * s { 50.0 } else { 0.0 };
                        (t, 1.0 + 1.1 * t + 0.01 * s as f64 + spike)
                    })
                    .collect();
                (format!("scheme-{s} dx=0.02"), pts)
            })
            .collect();
        (plot, lines)
    }

    fn png_size(path: &Path) -> (u32, u32) {
        let bytes = std::fs::read(path).unwrap();
        assert!(bytes.starts_with(b"\x89PNG"));
        let be = |k: usize| u32::from_be_bytes(bytes[k..k + 4].try_into().unwrap());
        (be(16), be(20))
    }

    #[test]
    fn every_scheme_and_the_reference_are_in_the_legend_and_no_point_leaves_its_panel() {
        for (layout, n) in [(Layout::Overlay, 8), (Layout::Grid, 9)] {
            let (plot, lines) = plot_and_lines(n);
            let path = std::env::temp_dir()
                .join(format!("sph-curves-{layout:?}-{}.png", std::process::id()));
            let fig = curves(&path, &plot, &lines, layout).unwrap();
            assert_eq!(png_size(&path), fig.size, "{layout:?}");
            std::fs::remove_file(&path).ok();
            let legend: Vec<&str> = fig.legend.iter().map(|e| e.label.as_str()).collect();
            assert!(legend.contains(&"Koshizuka & Oka 1996 (experiment)"));
            for (label, _) in &lines {
                assert!(legend.contains(&label.as_str()), "{layout:?}: {label}");
            }
            let panels = if layout == Layout::Grid { n } else { 1 };
            assert_eq!(fig.panels.len(), panels);
            // The spikes are cut off the y axis and clipped away.
            assert!(fig.clipped && fig.title.contains("cut"));
            for p in &fig.panels {
                assert!(p.y.range.1 < 10.0, "{:?}", p.y.range);
                assert!(
                    p.x.range.1 <= 3.0 * 1.05 + 1e-9,
                    "x_max kept: {:?}",
                    p.x.range
                );
                for s in &p.series {
                    for &(x, y) in s.pieces.iter().flatten() {
                        assert!(
                            (p.x.range.0..=p.x.range.1).contains(&x)
                                && (p.y.range.0..=p.y.range.1).contains(&y),
                            "{}: ({x}, {y}) outside {:?} × {:?}",
                            s.label,
                            p.x.range,
                            p.y.range
                        );
                    }
                }
                // Every panel is labelled, with its ticks at 1-2-5 steps.
                assert_eq!(p.x.label, "t √(g/H)");
                assert_eq!(p.y.label, "x_front / H");
                assert!(p.x.ticks.len() >= 3 && p.y.ticks.len() >= 3);
                let labels: Vec<String> = p.x.ticks.iter().map(|t| p.x.tick_label(*t)).collect();
                assert_eq!(labels, ["0", "0.5", "1", "1.5", "2", "2.5", "3"]);
            }
            // A grid panel holds the reference and its own scheme.
            if layout == Layout::Grid {
                let p = &fig.panels[4];
                assert_eq!(p.caption.as_deref(), Some("scheme-4 dx=0.02"));
                assert_eq!(p.series.len(), 2);
                assert!(p.series[0].reference && !p.series[1].reference);
            }
        }
    }

    #[test]
    fn a_sharp_spike_stays_inside_its_panel() {
        // One scheme with spikes up to the top of the range and down to the
        // bottom between flat stretches (as a wall-pressure probe at impact).
        let (plot, _) = plot_and_lines(0);
        // About a pixel apart, as 240 output times across a grid panel are.
        let pts: Vec<(f64, f64)> = (0..1000)
            .map(|k| {
                let y = match k {
                    500 => 9.0,
                    501 => -6.0,
                    502 => 8.0,
                    _ => 1.0,
                };
                (0.002 * k as f64, y)
            })
            .collect();
        let mut plot = plot;
        plot.references.clear();
        let fig = curve_figure(&plot, &[("spiky".into(), pts)], Layout::Overlay).unwrap();
        assert!(!fig.clipped);
        let (w, h) = fig.size;
        let mut buf = vec![0u8; (w * h * 3) as usize];
        let boxes = {
            let root = BitMapBackend::with_buffer(&mut buf, fig.size).into_drawing_area();
            root.fill(&WHITE).unwrap();
            let boxes = draw(&root, &fig).unwrap();
            root.present().unwrap();
            boxes
        };
        let (l, t, r, b) = boxes[0];
        let c = colour(0);
        let mut outside = 0;
        for y in 0..h as i32 {
            for x in 0..w as i32 {
                let k = 3 * (y as usize * w as usize + x as usize);
                // The legend column's swatch is the line's colour too.
                let legend = x >= (w - LEGEND_COLUMN) as i32;
                let inside = x >= l - 2 && x <= r + 2 && y >= t - 2 && y <= b + 2;
                if !inside && !legend && buf[k..k + 3] == [c.0, c.1, c.2] {
                    outside += 1;
                }
            }
        }
        assert_eq!(
            outside, 0,
            "pixels of the line outside its panel {:?}",
            boxes[0]
        );
    }

    #[test]
    fn a_log_axis_has_decade_ticks() {
        let (mut plot, mut lines) = plot_and_lines(2);
        plot.log_y = true;
        plot.references.clear();
        for (_, pts) in &mut lines {
            for (k, p) in pts.iter_mut().enumerate() {
                p.1 = 10f64.powf(-(k as f64) / 100.0);
            }
        }
        let fig = curve_figure(&plot, &lines, Layout::Overlay).unwrap();
        let y = &fig.panels[0].y;
        let labels: Vec<String> = y.ticks.iter().map(|t| y.tick_label(*t)).collect();
        assert_eq!(labels, ["0.001", "0.01", "0.1", "1"]);
        assert!(!fig.clipped);
    }
}
