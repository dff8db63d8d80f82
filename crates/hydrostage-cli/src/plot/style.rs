//! What every plot shares: colours, text sizes, line widths, ranges and thinning.

use std::ops::Range;

use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, FontDesc, FontStyle, RGBColor, TextStyle};

use super::font::FAMILY;

/// Series colours, in order (Tableau 10: distinct, and readable by most colour-blind
/// people in the first four).
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

/// The colour of series `i`.
pub fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Axis lines, tick labels and notes.
pub const INK: RGBColor = RGBColor(40, 40, 40);
/// Secondary text (notes under a title).
pub const MUTED: RGBColor = RGBColor(90, 90, 90);
/// The grid.
pub const GRID_BOLD: RGBColor = RGBColor(210, 210, 210);

/// Width of data lines, px.
pub const LINE_WIDTH: u32 = 2;

/// Text sizes, px.
pub mod size {
    /// Figure titles.
    pub const TITLE: f64 = 26.0;
    /// Notes under a title.
    pub const NOTE: f64 = 16.0;
    /// Axis descriptions ("time (s)").
    pub const AXIS: f64 = 19.0;
    /// Tick labels.
    pub const TICK: f64 = 15.0;
    /// Legend entries.
    pub const LEGEND: f64 = 16.0;
}

/// Regular text of `size` px in `colour`.
pub fn text(size: f64, colour: RGBColor) -> TextStyle<'static> {
    styled(size, FontStyle::Normal, colour)
}

/// Bold text of `size` px.
pub fn bold(size: f64, colour: RGBColor) -> TextStyle<'static> {
    styled(size, FontStyle::Bold, colour)
}

fn styled(size: f64, style: FontStyle, colour: RGBColor) -> TextStyle<'static> {
    TextStyle {
        font: FontDesc::new(FAMILY.into(), size, style),
        color: colour.to_backend_color(),
        pos: Pos::new(HPos::Left, VPos::Top),
    }
}

/// The smallest and largest finite value of `values`, if there is any.
pub fn extent(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// `lo..hi` widened by `fraction` of its span on each side (a degenerate range by ±1 or
/// ±10 % of its value), so that no line runs along the frame.
pub fn padded((lo, hi): (f64, f64), fraction: f64) -> Range<f64> {
    let span = hi - lo;
    if span > 0.0 {
        (lo - fraction * span)..(hi + fraction * span)
    } else {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo - d)..(hi + d)
    }
}

/// As [`padded`], but a range that starts at or above zero starts at zero exactly (heights,
/// apogees: the ground belongs in the picture).
pub fn padded_from_zero((lo, hi): (f64, f64), fraction: f64) -> Range<f64> {
    let r = padded((lo.min(0.0), hi), fraction);
    if lo >= 0.0 {
        0.0..r.end
    } else {
        r
    }
}

/// At most about `4 × columns` points of the polyline `points` (sorted by x) that draw the
/// same picture at `columns` pixels across `x`: in each pixel column the first, lowest,
/// highest and last point, in their order. Short lines are returned as they are.
pub fn thin(points: &[(f64, f64)], x: &Range<f64>, columns: usize) -> Vec<(f64, f64)> {
    let span = x.end - x.start;
    if points.len() <= 4 * columns || columns == 0 || span.is_nan() || span <= 0.0 {
        return points.to_vec();
    }
    let column = |px: f64| (((px - x.start) / span * columns as f64).floor()).max(-1.0) as i64;
    let mut out = Vec::with_capacity(4 * columns + 2);
    let mut start = 0;
    while start < points.len() {
        let c = column(points[start].0);
        let mut end = start + 1;
        while end < points.len() && column(points[end].0) == c {
            end += 1;
        }
        let group = &points[start..end];
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in group.iter().enumerate() {
            if p.1 < group[lo].1 {
                lo = i;
            }
            if p.1 > group[hi].1 {
                hi = i;
            }
        }
        let mut keep = [0, lo.min(hi), lo.max(hi), group.len() - 1];
        keep.sort_unstable();
        let mut last = usize::MAX;
        for k in keep {
            if k != last {
                out.push(group[k]);
                last = k;
            }
        }
        start = end;
    }
    out
}

/// The points of the path `points` (in its order, x and y going either way) that draw the
/// same picture on a plotting area of `pixels` (width, height) over the ranges `x` and `y`:
/// the first and the last, and every point that lies half a pixel or more, on either axis,
/// from the last one kept (the line then strays less than half a pixel from the path).
pub fn thin_path(
    points: &[(f64, f64)],
    (x, y): (&Range<f64>, &Range<f64>),
    pixels: (u32, u32),
) -> Vec<(f64, f64)> {
    let px = (x.end - x.start) / f64::from(pixels.0.max(1));
    let py = (y.end - y.start) / f64::from(pixels.1.max(1));
    if points.len() <= 2 || !(px > 0.0 && py > 0.0) {
        return points.to_vec();
    }
    let mut out = Vec::with_capacity(points.len().min(4 * (pixels.0 + pixels.1) as usize));
    out.push(points[0]);
    let mut last = points[0];
    for &p in &points[1..points.len() - 1] {
        if ((p.0 - last.0) / px).abs() >= 0.5 || ((p.1 - last.1) / py).abs() >= 0.5 {
            out.push(p);
            last = p;
        }
    }
    out.push(points[points.len() - 1]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_thinned_path_keeps_its_ends_and_strays_less_than_half_a_pixel() {
        // A loop there and back (x not sorted): 20 000 points on a circle of radius 50.
        let points: Vec<(f64, f64)> = (0..=20_000)
            .map(|i| {
                let a = f64::from(i) / 20_000.0 * std::f64::consts::TAU;
                (50.0 * a.cos(), 50.0 * a.sin())
            })
            .collect();
        let (x, y) = (-60.0..60.0, -60.0..60.0);
        let thin = thin_path(&points, (&x, &y), (240, 240));
        // A circumference of 100π m at 2 px a metre is 628 px: about one point a pixel.
        assert!(thin.len() < 1500 && thin.len() > 300, "{}", thin.len());
        assert_eq!(thin.first(), points.first());
        assert_eq!(thin.last(), points.last());
        // Every point dropped lies within half a pixel (0.25 m) of the one kept before it.
        let mut k = 0;
        for p in &points {
            if thin.get(k + 1) == Some(p) {
                k += 1;
            }
            let q = thin[k];
            assert!(
                (p.0 - q.0).abs() < 0.25 && (p.1 - q.1).abs() < 0.25,
                "{p:?} {q:?}"
            );
        }
        // A point, or a range of no size, is left as it is.
        let still = vec![(0.0, 0.0); 5];
        assert_eq!(thin_path(&still, (&(0.0..0.0), &y), (240, 240)), still);
    }

    #[test]
    fn thinning_keeps_the_ends_and_the_extremes() {
        let points: Vec<(f64, f64)> = (0..10_000)
            .map(|i| {
                let x = i as f64 / 1000.0;
                (x, if i == 4321 { 50.0 } else { x.sin() })
            })
            .collect();
        let thin = thin(&points, &(0.0..10.0), 100);
        assert!(thin.len() <= 400, "{}", thin.len());
        assert_eq!(thin.first(), points.first());
        assert_eq!(thin.last(), points.last());
        assert!(thin.contains(&points[4321]));
        assert!(thin.windows(2).all(|w| w[0].0 <= w[1].0));
    }

    #[test]
    fn ranges_are_padded_and_never_empty() {
        assert_eq!(padded_from_zero((3.0, 10.0), 0.05), 0.0..10.5);
        let r = padded((-2.0, 2.0), 0.25);
        assert_eq!(r, -3.0..3.0);
        let r = padded((5.0, 5.0), 0.05);
        assert!(r.start < 5.0 && r.end > 5.0);
        assert_eq!(extent([f64::NAN, 2.0, -1.0]), Some((-1.0, 2.0)));
        assert_eq!(extent([f64::NAN]), None);
    }
}
