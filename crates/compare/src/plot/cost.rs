//! Accuracy against cost, both logarithmic, the Pareto front joined and every
//! run labelled beside its marker where no other label or marker is.

use super::axes::{extent, padded, Axis};
use super::{err, font, Rect};
use plotters::prelude::*;
use std::path::Path;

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

/// What an accuracy-versus-cost plot drew, for checks.
#[derive(Clone, Debug, PartialEq)]
pub struct CostFigure {
    /// Pixels (width, height).
    pub size: (u32, u32),
    /// Cost axis (log10 of wall seconds).
    pub x: Axis,
    /// Accuracy axis (log10 of the figure).
    pub y: Axis,
    /// The markers' boxes, in the order of the points.
    pub markers: Vec<Rect>,
    /// The labels' boxes, in the order of the points.
    pub labels: Vec<Rect>,
}

/// Accuracy against cost, both logarithmic, the Pareto front joined and labelled.
pub fn accuracy_vs_cost(
    path: &Path,
    title: &str,
    y_label: &str,
    pts: &[CostPoint],
) -> Result<CostFigure, String> {
    font();
    let tr = |p: &CostPoint| (p.cost.max(1e-6).log10(), p.error.max(1e-300).log10());
    let (Some((x0, x1)), Some((y0, y1))) = (
        extent(pts.iter().map(|p| tr(p).0)),
        extent(pts.iter().map(|p| tr(p).1)),
    ) else {
        return Err("accuracy vs cost: no finished run with the figure".into());
    };
    // Room on the right for the labels of the dearest runs.
    let (x0, x1) = padded(x0, x1);
    let x = Axis::new(
        "wall seconds (log)",
        (x0, x1 + 0.25 * (x1 - x0).max(0.1)),
        true,
    );
    let y = Axis::new(y_label, padded(y0, y1), true);
    let size = (1200, 800);
    let mut taken = super::png(path, size, |root| draw_cost(root, title, pts, &x, &y))?;
    let labels = taken.split_off(pts.len());
    Ok(CostFigure {
        size,
        x,
        y,
        markers: taken,
        labels,
    })
}

/// Draws the figure of [`accuracy_vs_cost`] on `root`; returns the boxes of the
/// markers, then of the labels, in pixels.
fn draw_cost(
    root: &super::Canvas<'_>,
    title: &str,
    pts: &[CostPoint],
    x: &Axis,
    y: &Axis,
) -> Result<Vec<Rect>, String> {
    let tr = |p: &CostPoint| (p.cost.max(1e-6).log10(), p.error.max(1e-300).log10());
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 28))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(x.coord(), y.coord())
        .map_err(err)?;
    let (xl, yl) = (|v: &f64| x.tick_label(*v), |v: &f64| y.tick_label(*v));
    chart
        .configure_mesh()
        .x_desc(&x.label)
        .y_desc(&y.label)
        .x_label_formatter(&xl)
        .y_label_formatter(&yl)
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
    Ok(taken)
}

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

#[cfg(test)]
mod tests {
    use super::*;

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
    fn crowded_runs_get_labels_clear_of_each_other_and_decade_ticks() {
        // Twelve runs within a factor 1.6 of cost, as a quick comparison gives.
        let pts: Vec<CostPoint> = (0..12)
            .map(|k| CostPoint {
                label: format!("scheme-{k} 0.02"),
                cost: 4.0 + 0.2 * k as f64,
                error: 0.02 + 0.001 * (k % 3) as f64,
                front: k % 4 == 0,
                level: 0,
            })
            .collect();
        let path = std::env::temp_dir().join(format!("sph-cost-{}.png", std::process::id()));
        let fig =
            accuracy_vs_cost(&path, "case: accuracy vs cost (dx = 0.02)", "error", &pts).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let be = |k: usize| u32::from_be_bytes(bytes[k..k + 4].try_into().unwrap());
        assert_eq!((be(16), be(20)), fig.size);
        std::fs::remove_file(&path).ok();
        assert_eq!(fig.labels.len(), pts.len());
        for (k, &a) in fig.labels.iter().enumerate() {
            for &m in &fig.markers {
                assert_eq!(overlap(a, m), 0, "label {k} covers a marker");
            }
            for &b in &fig.labels[k + 1..] {
                assert_eq!(overlap(a, b), 0, "label {k} overlaps a later one");
            }
        }
        // 3.98, 6.31 no more: the ticks are round values.
        let ticks: Vec<String> = fig.x.ticks.iter().map(|t| fig.x.tick_label(*t)).collect();
        assert!(
            ticks
                .iter()
                .all(|t| ["3", "4", "5", "6", "7", "8", "9", "10"].contains(&t.as_str())),
            "{ticks:?}"
        );
    }
}
