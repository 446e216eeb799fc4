//! Axes of the curve plots: "nice" ticks (steps of 1, 2 or 5 × 10^k on a linear
//! axis; decades, with 2 and 5 between them over short spans, on a logarithmic
//! one), the y range (robust to a few spikes), and the clipping of lines to a
//! panel.
//!
//! A logarithmic axis is drawn as log10 of the values on a linear axis: its
//! range and ticks are in log10 units, its labels the values themselves.

/// One axis of a panel.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// What it shows, with its unit.
    pub label: String,
    /// The range drawn (log10 units on a logarithmic axis).
    pub range: (f64, f64),
    /// Logarithmic.
    pub log: bool,
    /// Tick positions, inside the range, increasing.
    pub ticks: Vec<f64>,
}

impl Axis {
    /// An axis over `range` with its ticks.
    pub fn new(label: &str, range: (f64, f64), log: bool) -> Axis {
        let ticks = if log {
            log_ticks(range.0, range.1)
        } else {
            linear_ticks(range.0, range.1, 8)
        };
        Axis {
            label: label.to_string(),
            range,
            log,
            ticks,
        }
    }

    /// The label of the tick at `v` (axis units).
    pub fn tick_label(&self, v: f64) -> String {
        if self.log {
            value_label(10f64.powf(v), None)
        } else {
            let step = self
                .ticks
                .windows(2)
                .map(|w| w[1] - w[0])
                .next()
                .unwrap_or(self.range.1 - self.range.0);
            value_label(v, Some(step))
        }
    }
}

/// The axis as a plotters coordinate: linear over its range, its key points
/// the ticks (bold grid lines; no light ones).
#[derive(Clone, Debug)]
pub struct Ticked {
    range: std::ops::Range<f64>,
    ticks: Vec<f64>,
}

impl Axis {
    /// The plotters coordinate of the axis.
    pub fn coord(&self) -> Ticked {
        Ticked {
            range: self.range.0..self.range.1,
            ticks: self.ticks.clone(),
        }
    }
}

impl plotters::coord::ranged1d::Ranged for Ticked {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let (a, b) = (self.range.start, self.range.end);
        let f = if b > a { (v - a) / (b - a) } else { 0.5 };
        limit.0 + (f * (limit.1 - limit.0) as f64).round() as i32
    }

    fn key_points<H: plotters::coord::ranged1d::KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.range.clone()
    }
}

/// Ticks at the multiples of a step of 1, 2 or 5 × 10^k in [lo, hi]: the
/// smallest such step that gives at most `target` + 1 ticks.
pub fn linear_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    if hi <= lo || !lo.is_finite() || !hi.is_finite() {
        return vec![];
    }
    let raw = (hi - lo) / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0 * mag);
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last)
        .map(|k| {
            let v = k as f64 * step;
            // 0.30000000000000004 → 0.3: round to the step's decimals.
            let d = 10f64.powi((-step.log10().floor() as i32 + 1).max(0));
            (v * d).round() / d
        })
        .collect()
}

/// Ticks of a logarithmic axis over [lo, hi] (log10 units): every decade
/// (every other one beyond eight decades), with 2 and 5 between them over
/// fewer than three decades, and 1 to 9 over less than one; over a span so
/// short that fewer than two of those fall in it (figures that agree to a few
/// per cent), the nice linear ticks of the values.
pub fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    if hi <= lo || !lo.is_finite() || !hi.is_finite() {
        return vec![];
    }
    let span = hi - lo;
    let mantissas: &[f64] = if span < 1.0 {
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
    } else if span < 3.0 {
        &[1.0, 2.0, 5.0]
    } else {
        &[1.0]
    };
    let every = if span > 8.0 { 2 } else { 1 };
    let mut out = Vec::new();
    for d in (lo.floor() as i64)..=(hi.ceil() as i64) {
        if d.rem_euclid(every) != 0 {
            continue;
        }
        for m in mantissas {
            let v = d as f64 + m.log10();
            if v >= lo - 1e-12 && v <= hi + 1e-12 {
                out.push(v);
            }
        }
    }
    if out.len() < 2 {
        let (a, b) = (10f64.powf(lo), 10f64.powf(hi));
        out = linear_ticks(a, b, 5).into_iter().map(f64::log10).collect();
    }
    out
}

/// A short label for `v`: with the decimals a tick step needs, or three
/// significant digits; values below 10^-3 or from 10^5 as `1e-5`.
pub fn value_label(v: f64, step: Option<f64>) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        let s = format!("{v:.2e}");
        // 2.00e-5 → 2e-5, 2.50e-5 → 2.5e-5.
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = m.trim_end_matches('0').trim_end_matches('.');
        return format!("{m}e{e}");
    }
    let decimals = match step {
        Some(s) if s > 0.0 => (-(s.log10().floor()) as i32).max(0) as usize,
        _ => (2 - a.log10().floor() as i32).max(0) as usize,
    };
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Range of a set of values, padded by 5 % (a flat set: by half its size, or
/// ±1 around zero).
pub fn padded(lo: f64, hi: f64) -> (f64, f64) {
    let d = if hi > lo {
        0.05 * (hi - lo)
    } else if lo != 0.0 {
        0.5 * lo.abs()
    } else {
        1.0
    };
    (lo - d, hi + d)
}

/// Smallest and largest finite value.
pub fn extent(v: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    v.filter(|x| x.is_finite()).fold(None, |b, x| match b {
        None => Some((x, x)),
        Some((lo, hi)) => Some((f64::min(lo, x), f64::max(hi, x))),
    })
}

/// The y range of a panel (unpadded): the references' and the lines' extent,
/// unless a few spikes of the lines stretch it more than three times the
/// extent of their central 99 % (and of the references); then that central
/// extent, and the spikes are clipped. The flag says whether it was cut.
pub fn y_range(references: &[f64], lines: &[f64]) -> Option<((f64, f64), bool)> {
    let all = extent(references.iter().chain(lines).copied())?;
    let mut v: Vec<f64> = lines.iter().copied().filter(|x| x.is_finite()).collect();
    if v.len() < 50 {
        return Some((all, false));
    }
    v.sort_by(f64::total_cmp);
    let q = |f: f64| v[((v.len() - 1) as f64 * f).round() as usize];
    let (lo, hi) = (q(0.005), q(0.995));
    let (lo, hi) = match extent(references.iter().copied()) {
        Some((a, b)) => (lo.min(a), hi.max(b)),
        None => (lo, hi),
    };
    if hi > lo && all.1 - all.0 > 3.0 * (hi - lo) {
        Some(((lo, hi), true))
    } else {
        Some((all, false))
    }
}

/// The pieces of the polyline `pts` inside the box x × y (Liang–Barsky on each
/// segment); points that are not finite break the line.
pub fn clip(pts: &[(f64, f64)], x: (f64, f64), y: (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let inside = |p: (f64, f64)| p.0 >= x.0 && p.0 <= x.1 && p.1 >= y.0 && p.1 <= y.1;
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let flush = |cur: &mut Vec<(f64, f64)>, out: &mut Vec<Vec<(f64, f64)>>| {
        if !cur.is_empty() {
            out.push(std::mem::take(cur));
        }
    };
    if pts.len() == 1 && finite(&pts[0]) && inside(pts[0]) {
        return vec![pts.to_vec()];
    }
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        if !finite(&a) || !finite(&b) {
            flush(&mut cur, &mut out);
            continue;
        }
        match segment(a, b, x, y) {
            None => flush(&mut cur, &mut out),
            Some((p, q)) => {
                if cur.last() != Some(&p) {
                    flush(&mut cur, &mut out);
                    cur.push(p);
                }
                cur.push(q);
                if q != b {
                    flush(&mut cur, &mut out);
                }
            }
        }
    }
    flush(&mut cur, &mut out);
    out
}

/// The part of the segment a–b inside the box, if any.
fn segment(
    a: (f64, f64),
    b: (f64, f64),
    x: (f64, f64),
    y: (f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - x.0),
        (dx, x.1 - a.0),
        (-dy, a.1 - y.0),
        (dy, y.1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| {
        if t == 0.0 {
            a
        } else if t == 1.0 {
            b
        } else {
            // Clamped: the entry and exit points lie on the box's sides, which
            // a + t (b − a) can miss by an ulp.
            (
                (a.0 + t * dx).clamp(x.0, x.1),
                (a.1 + t * dy).clamp(y.0, y.1),
            )
        }
    };
    Some((at(t0), at(t1)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Whether `s` is 1, 2 or 5 × 10^k.
    fn one_two_five(s: f64) -> bool {
        let m = s / 10f64.powf(s.log10().floor());
        [1.0, 2.0, 5.0, 10.0].iter().any(|k| (m - k).abs() < 1e-6)
    }

    #[test]
    fn linear_ticks_step_by_one_two_or_five() {
        assert_eq!(linear_ticks(0.0, 1.0, 5), [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]);
        assert_eq!(linear_ticks(-0.13, 0.87, 4), [0.0, 0.5]);
        assert_eq!(linear_ticks(0.0, 1.0, 5)[3], 0.6);
        assert_eq!(linear_ticks(3.0, 3.0, 5), Vec::<f64>::new());
    }

    #[test]
    fn a_log_axis_over_a_few_per_cent_has_linear_ticks_inside_it() {
        // 4.12e-4 .. 4.62e-4: no 1..9 × 10^k inside.
        let (lo, hi) = (4.12e-4f64.log10(), 4.62e-4f64.log10());
        let t = log_ticks(lo, hi);
        assert!(t.len() >= 2, "{t:?}");
        assert!(t.iter().all(|&v| v >= lo - 1e-12 && v <= hi + 1e-12));
        let labels: Vec<String> = t
            .iter()
            .map(|&v| value_label(10f64.powf(v), None))
            .collect();
        let mut unique = labels.clone();
        unique.dedup();
        assert_eq!(unique, labels, "distinct labels");
    }

    #[test]
    fn log_ticks_are_decades_with_two_and_five_over_short_spans() {
        let values = |lo: f64, hi: f64| -> Vec<String> {
            let a = Axis::new("", (lo.log10(), hi.log10()), true);
            a.ticks.iter().map(|&t| a.tick_label(t)).collect()
        };
        // The accuracy-versus-cost axis that read 3.98, 6.31, 25.1.
        assert_eq!(
            values(3.5, 30.0),
            ["4", "5", "6", "7", "8", "9", "10", "20", "30"]
        );
        assert_eq!(
            values(1.5, 300.0),
            ["2", "5", "10", "20", "50", "100", "200"]
        );
        assert_eq!(values(1e-4, 1.0), ["1e-4", "0.001", "0.01", "0.1", "1"]);
        assert_eq!(values(1e-9, 1.0).len(), 5);
    }

    #[test]
    fn labels_are_short() {
        assert_eq!(value_label(0.30000000000000004, Some(0.1)), "0.3");
        assert_eq!(value_label(2.5e-5, None), "2.5e-5");
        assert_eq!(value_label(2e-5, None), "2e-5");
        assert_eq!(value_label(15.848, None), "15.8");
        assert_eq!(value_label(1500.0, Some(500.0)), "1500");
    }

    #[test]
    fn a_few_spikes_are_cut_from_the_y_range() {
        let mut v: Vec<f64> = (0..1000).map(|k| (k as f64 * 0.01).sin()).collect();
        v[500] = 40.0;
        let ((lo, hi), cut) = y_range(&[0.5], &v).unwrap();
        assert!(cut && hi <= 1.0 && lo >= -1.0, "{lo} {hi}");
        // A reference outside the lines stays in.
        let ((_, hi), _) = y_range(&[3.0], &v).unwrap();
        assert_eq!(hi, 3.0);
        // No spike: the whole range.
        v[500] = 0.0;
        assert!(!y_range(&[], &v).unwrap().1);
    }

    #[test]
    fn clipping_cuts_segments_at_the_box() {
        let pts = [(0.0, 0.0), (1.0, 2.0), (2.0, 0.0), (3.0, 0.5)];
        let pieces = clip(&pts, (0.0, 3.0), (0.0, 1.0));
        assert_eq!(
            pieces,
            [
                vec![(0.0, 0.0), (0.5, 1.0)],
                vec![(1.5, 1.0), (2.0, 0.0), (3.0, 0.5)]
            ]
        );
        assert!(clip(&[(0.0, 5.0), (1.0, 5.0)], (0.0, 1.0), (0.0, 1.0)).is_empty());
        let gap = clip(
            &[(0.0, 0.1), (0.5, f64::NAN), (1.0, 0.1)],
            (0.0, 1.0),
            (0.0, 1.0),
        );
        assert!(gap.is_empty());
    }

    proptest! {
        #[test]
        fn ticks_are_inside_and_evenly_one_two_five(lo in -1e3f64..1e3, span in 1e-3f64..1e4, n in 3usize..10) {
            let t = linear_ticks(lo, lo + span, n);
            prop_assert!(!t.is_empty() && t.len() <= n + 2, "{t:?}");
            for w in t.windows(2) {
                prop_assert!(one_two_five(w[1] - w[0]), "{t:?}");
            }
            for v in &t {
                prop_assert!(*v >= lo - 1e-9 * span && *v <= lo + span + 1e-9 * span);
            }
        }

        #[test]
        fn clipped_points_lie_in_the_box(pts in proptest::collection::vec((-2.0f64..2.0, -2.0f64..2.0), 0..40)) {
            for piece in clip(&pts, (-1.0, 1.0), (-0.5, 0.5)) {
                for (x, y) in piece {
                    prop_assert!((-1.0..=1.0).contains(&x) && (-0.5..=0.5).contains(&y));
                }
            }
        }
    }
}
