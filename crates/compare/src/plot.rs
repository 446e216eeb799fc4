//! PNG plots (plotters, bitmap backend, text drawn with the bundled DejaVu Sans so
//! that no system font library is needed): one curve per scheme against the
//! reference, and accuracy against cost with the Pareto front.
//!
//! Logarithmic axes are drawn as log10 of the values on a linear axis, labelled
//! with the values themselves.

use crate::cases::CurvePlot;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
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

/// Bounds of a set of points, padded by 5 %.
fn bounds(pts: impl Iterator<Item = (f64, f64)>) -> Option<((f64, f64), (f64, f64))> {
    let mut b: Option<((f64, f64), (f64, f64))> = None;
    for (x, y) in pts.filter(|(x, y)| x.is_finite() && y.is_finite()) {
        b = Some(match b {
            None => ((x, x), (y, y)),
            Some(((x0, x1), (y0, y1))) => ((x0.min(x), x1.max(x)), (y0.min(y), y1.max(y))),
        });
    }
    b.map(|((x0, x1), (y0, y1))| {
        let pad = |a: f64, b: f64| {
            // A flat series (a probe still dry, a fluid at rest) gets a range of
            // its own size, or ±1 around zero, rather than a zero-width axis.
            let d = if b > a {
                0.05 * (b - a)
            } else if a != 0.0 {
                0.5 * a.abs()
            } else {
                1.0
            };
            (a - d, b + d)
        };
        (pad(x0, x1), pad(y0, y1))
    })
}

fn log_label(v: &f64) -> String {
    let x = 10f64.powf(*v);
    if (0.01..1000.0).contains(&x) {
        // Three significant digits: the ticks sit at round positions of log10,
        // whose values (10^0.2 = 1.58…) read better short.
        let decimals = (2 - x.log10().floor() as i32).max(0) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{x:.0e}")
    }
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

/// Lines with more entries than this are drawn as small multiples.
const OVERLAY_MAX: usize = 6;

/// One line per run (`lines`: label and points) with the plot's reference: all in
/// one chart for a few runs, one panel per run (shared axes) for more.
pub fn curves(
    path: &Path,
    plot: &CurvePlot,
    lines: &[(String, Vec<(f64, f64)>)],
) -> Result<(), String> {
    font();
    let ty = |y: f64| if plot.log_y { y.max(1e-300).log10() } else { y };
    let x_max = plot.x_max.unwrap_or(f64::INFINITY);
    let keep = |&&(x, _): &&(f64, f64)| x <= x_max;
    let all = lines
        .iter()
        .flat_map(|(_, p)| p.iter())
        .chain(plot.references.iter().flat_map(|(_, p)| p.iter()))
        .filter(keep)
        .map(|&(x, y)| (x, ty(y)));
    let Some(((x0, x1), (y0, y1))) = bounds(all) else {
        return Err(format!("{}: nothing to plot", plot.curve));
    };
    let overlay = lines.len() <= OVERLAY_MAX;
    let (w, h) = if overlay { (1200, 800) } else { (1600, 1200) };
    let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let title = if overlay {
        plot.title.clone()
    } else {
        format!("{}: {} against {}", plot.title, plot.y_label, plot.x_label)
    };
    let root = root.titled(&title, ("sans-serif", 28)).map_err(err)?;
    let groups: Vec<Vec<usize>> = if overlay {
        vec![(0..lines.len()).collect()]
    } else {
        (0..lines.len()).map(|k| vec![k]).collect()
    };
    let cols = (groups.len() as f64).sqrt().ceil() as usize;
    let rows = groups.len().div_ceil(cols);
    let panels = root.split_evenly((rows, cols));
    let ylab = |v: &f64| {
        if plot.log_y {
            log_label(v)
        } else {
            format!("{v:.2}")
        }
    };
    let small = !overlay;
    for (panel, group) in panels.iter().zip(&groups) {
        let mut b = ChartBuilder::on(panel);
        b.margin(if small { 6 } else { 15 })
            .x_label_area_size(if small { 28 } else { 50 })
            .y_label_area_size(if small { 48 } else { 80 });
        if small {
            b.caption(&lines[group[0]].0, ("sans-serif", 16));
        }
        let mut chart = b.build_cartesian_2d(x0..x1, y0..y1).map_err(err)?;
        let mut mesh = chart.configure_mesh();
        mesh.y_label_formatter(&ylab)
            .label_style(("sans-serif", if small { 11 } else { 16 }))
            .axis_desc_style(("sans-serif", 20));
        if small {
            mesh.x_labels(5).y_labels(5).light_line_style(WHITE);
        } else {
            mesh.x_desc(&plot.x_label).y_desc(&plot.y_label);
        }
        mesh.draw().map_err(err)?;
        for (r, (label, pts)) in plot.references.iter().enumerate() {
            // The first reference black, further ones grey.
            let ink = if r == 0 {
                BLACK
            } else {
                RGBColor(120, 120, 120)
            };
            let series = pts.iter().filter(keep).map(|&(x, y)| (x, ty(y)));
            let ann = chart
                .draw_series(if pts.len() <= 40 {
                    series
                        .map(|p| {
                            Circle::new(p, if small { 4 } else { 6 }, ink.stroke_width(2))
                                .into_dyn()
                        })
                        .collect::<Vec<_>>()
                } else {
                    vec![
                        PathElement::new(series.collect::<Vec<_>>(), ink.stroke_width(3))
                            .into_dyn(),
                    ]
                })
                .map_err(err)?;
            if !small {
                // The legend shows the reference as it is drawn: points or a line.
                let points = pts.len() <= 40;
                ann.label(label).legend(move |(x, y)| {
                    if points {
                        Circle::new((x + 10, y), 6, ink.stroke_width(2)).into_dyn()
                    } else {
                        PathElement::new(vec![(x, y), (x + 20, y)], ink.stroke_width(3)).into_dyn()
                    }
                });
            }
        }
        for &k in group {
            let (label, pts) = &lines[k];
            let c = colour(k);
            let ann = chart
                .draw_series(LineSeries::new(
                    pts.iter().filter(keep).map(|&(x, y)| (x, ty(y))),
                    c.stroke_width(2),
                ))
                .map_err(err)?;
            if !small {
                ann.label(label).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(3))
                });
            }
        }
        if !small {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 15))
                .position(SeriesLabelPosition::UpperLeft)
                .draw()
                .map_err(err)?;
        }
    }
    root.present().map_err(err)
}

/// A point of the accuracy-versus-cost plot.
pub struct CostPoint {
    /// Scheme and resolution.
    pub label: String,
    /// Wall seconds.
    pub cost: f64,
    /// The accuracy figure (smaller is better).
    pub error: f64,
    /// On the Pareto front.
    pub front: bool,
    /// Index of the resolution in the ladder (marker shape).
    pub level: usize,
}

/// Accuracy against cost, both logarithmic, the Pareto front joined and labelled.
pub fn accuracy_vs_cost(
    path: &Path,
    title: &str,
    y_label: &str,
    pts: &[CostPoint],
) -> Result<(), String> {
    font();
    let tr = |p: &CostPoint| (p.cost.max(1e-6).log10(), p.error.max(1e-300).log10());
    let Some(((x0, x1), (y0, y1))) = bounds(pts.iter().map(tr)) else {
        return Err("accuracy vs cost: no finished run with the figure".into());
    };
    let root = BitMapBackend::new(path, (1200, 800)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 28))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1 + 0.25 * (x1 - x0).max(0.1), y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("wall seconds (log)")
        .y_desc(y_label)
        .x_label_formatter(&log_label)
        .y_label_formatter(&log_label)
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 20))
        .draw()
        .map_err(err)?;
    let mut front: Vec<(f64, f64)> = pts.iter().filter(|p| p.front).map(tr).collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    chart
        .draw_series(LineSeries::new(front, RED.stroke_width(2)))
        .map_err(err)?
        .label("Pareto front")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(3)));
    // Every marker is an obstacle for every label; labels are placed in turn.
    let px: Vec<(i32, i32)> = pts.iter().map(|p| chart.backend_coord(&tr(p))).collect();
    let mut taken: Vec<Rect> = px.iter().map(|&at| marker_box(at)).collect();
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let area = (xr.start, yr.start, xr.end, yr.end);
    for (p, &at) in pts.iter().zip(&px) {
        let (x, y) = tr(p);
        let c = if p.front { RED } else { RGBColor(60, 60, 160) };
        let style = c.filled();
        if p.level == 0 {
            chart.draw_series(std::iter::once(Circle::new((x, y), 6, style)))
        } else {
            chart.draw_series(std::iter::once(TriangleMarker::new((x, y), 8, style)))
        }
        .map_err(err)?;
        let font = ("sans-serif", 14).into_font().color(&c);
        let size = root.estimate_text_size(&p.label, &font).unwrap_or((0, 0));
        let (w, h) = (size.0 as i32, size.1 as i32);
        let off = place_label(at, (w, h), area, &mut taken);
        // A label moved off its marker's level gets a leader line to its near end.
        let end = (if off.0 > 0 { off.0 } else { off.0 + w }, off.1 + h / 2);
        let lead = if off.1 != -h / 2 {
            vec![(0, 0), end]
        } else {
            vec![]
        };
        let text = EmptyElement::at((x, y))
            + PathElement::new(lead, c.mix(0.5))
            + Text::new(p.label.clone(), off, font);
        chart.draw_series(std::iter::once(text)).map_err(err)?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(err)?;
    root.present().map_err(err)
}

/// A box in pixels: (left, top, right, bottom).
type Rect = (i32, i32, i32, i32);

/// The box a marker of the accuracy-versus-cost plot covers, centred at `at`.
fn marker_box(at: (i32, i32)) -> Rect {
    (at.0 - 8, at.1 - 8, at.0 + 8, at.1 + 8)
}

/// Area in pixels shared by two boxes.
fn overlap(a: Rect, b: Rect) -> i64 {
    let w = (a.2.min(b.2) - a.0.max(b.0)).max(0) as i64;
    let h = (a.3.min(b.3) - a.1.max(b.1)).max(0) as i64;
    w * h
}

/// Offset of a label of `size` (w, h) beside the marker at `at`: the first of
/// the positions right and left of it, level with it, then a row up, a row down,
/// … (three rows each way), that lies inside `area` and overlaps no box in
/// `taken`, else the one that overlaps least (the part outside `area` counted
/// as overlap); its box is added to `taken`.
fn place_label(at: (i32, i32), size: (i32, i32), area: Rect, taken: &mut Vec<Rect>) -> (i32, i32) {
    let (w, h) = size;
    let mut best = ((9, -h / 2), i64::MAX);
    'rows: for k in [0, -1, 1, -2, 2, -3, 3] {
        let dy = -h / 2 + k * (h + 2);
        for dx in [9, -9 - w] {
            let r = (at.0 + dx, at.1 + dy, at.0 + dx + w, at.1 + dy + h);
            let outside = (w * h) as i64 - overlap(r, area);
            let o: i64 = outside + taken.iter().map(|&t| overlap(r, t)).sum::<i64>();
            if o < best.1 {
                best = ((dx, dy), o);
                if o == 0 {
                    break 'rows;
                }
            }
        }
    }
    let (dx, dy) = best.0;
    taken.push((at.0 + dx, at.1 + dy, at.0 + dx + w, at.1 + dy + h));
    best.0
}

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
    let root = BitMapBackend::new(path, (w as u32, h as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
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
    root.present().map_err(err)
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

    #[test]
    fn labels_of_crowded_markers_do_not_overlap() {
        // Five markers within a few pixels of each other, as close runs are.
        let at = [(100, 100), (102, 101), (104, 99), (100, 103), (101, 100)];
        let mut taken: Vec<Rect> = at.iter().map(|&a| marker_box(a)).collect();
        let markers = taken.len();
        for &a in &at {
            place_label(a, (90, 14), AREA, &mut taken);
        }
        let labels = &taken[markers..];
        for (k, &a) in labels.iter().enumerate() {
            for &m in &taken[..markers] {
                assert_eq!(overlap(a, m), 0, "label {k} covers a marker");
            }
            for &b in &labels[k + 1..] {
                assert_eq!(overlap(a, b), 0, "label {k} overlaps a later one");
            }
        }
    }

    #[test]
    fn a_lone_marker_keeps_its_label_on_the_right() {
        let mut taken = vec![marker_box((100, 100))];
        assert_eq!(place_label((100, 100), (60, 14), AREA, &mut taken), (9, -7));
    }

    const AREA: Rect = (0, 0, 400, 400);

    #[test]
    fn a_label_at_the_right_edge_goes_left() {
        let mut taken = vec![marker_box((390, 100))];
        assert_eq!(
            place_label((390, 100), (60, 14), AREA, &mut taken),
            (-69, -7)
        );
    }

    #[test]
    fn a_flat_series_gets_an_axis_of_its_own_size() {
        let b = bounds([(0.0, 0.0), (1.0, 0.0)].into_iter()).unwrap();
        assert_eq!(b.1, (-1.0, 1.0));
        let b = bounds([(0.0, 3.0), (1.0, 3.0)].into_iter()).unwrap();
        assert_eq!(b.1, (1.5, 4.5));
        let b = bounds([(0.0, 1.0), (1.0, 3.0)].into_iter()).unwrap();
        assert_eq!(b.1, (0.9, 3.1));
    }

    #[test]
    fn log_axis_labels_have_three_significant_digits() {
        let at = |x: f64| log_label(&x.log10());
        assert_eq!(at(15.848_931_9), "15.8");
        assert_eq!(at(63.095_734), "63.1");
        assert_eq!(at(100.0), "100");
        assert_eq!(at(10.0), "10");
        assert_eq!(at(0.208_93), "0.209");
        assert_eq!(at(0.5), "0.5");
        assert_eq!(at(0.012_3), "0.0123");
        assert_eq!(at(2.0e4), "2e4");
    }
}
