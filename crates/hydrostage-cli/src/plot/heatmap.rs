//! A heat map: a value over a grid of two parameters, with a colour bar.

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::chart::{marker, tick, title_block, Shape};
use super::style::{self, size, INK, MUTED};
use super::{Drawn, Figure};

/// Values on a grid: `values[i][j]` at `(x[j], y[i])`; `None` where there is none.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    /// The title.
    pub title: String,
    /// Small print under it.
    pub notes: Vec<String>,
    /// What x is, with its unit.
    pub x_label: String,
    /// What y is, with its unit.
    pub y_label: String,
    /// What the colour is, with its unit.
    pub value_label: String,
    /// Grid x values (columns), increasing or decreasing.
    pub x: Vec<f64>,
    /// Grid y values (rows).
    pub y: Vec<f64>,
    /// Rows of values.
    pub values: Vec<Vec<Option<f64>>>,
    /// A cell to mark (row, column): the best.
    pub best: Option<(usize, usize)>,
    /// Width and height, px.
    pub size: (u32, u32),
}

/// Viridis at `t` in [0, 1] (a perceptually even map, readable in grey and by most
/// colour-blind people), interpolated between nine of its stops.
pub fn viridis(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The edges of cells centred on `centres`: halfway between neighbours, half a step
/// beyond the ends (one value: ±0.5 or ±5 % of it).
fn edges(centres: &[f64]) -> Vec<f64> {
    match centres {
        [] => vec![0.0, 1.0],
        [c] => {
            let r = style::padded((*c, *c), 0.0);
            vec![r.start, r.end]
        }
        _ => {
            let n = centres.len();
            let mut e = Vec::with_capacity(n + 1);
            e.push(centres[0] - (centres[1] - centres[0]) / 2.0);
            for w in centres.windows(2) {
                e.push((w[0] + w[1]) / 2.0);
            }
            e.push(centres[n - 1] + (centres[n - 1] - centres[n - 2]) / 2.0);
            e
        }
    }
}

impl Figure for HeatMap {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let body = title_block(root, &self.title, &self.notes)?;
        let (w, _) = body.dim_in_pixel();
        let (main, bar) = body.split_horizontally(w.saturating_sub(150));
        let (lo, hi) =
            style::extent(self.values.iter().flatten().flatten().copied()).unwrap_or((0.0, 1.0));
        let span = if hi > lo { hi - lo } else { 1.0 };
        let xe = edges(&self.x);
        let ye = edges(&self.y);
        let range = |e: &[f64]| {
            let (a, b) = (e[0], e[e.len() - 1]);
            if a <= b {
                a..b
            } else {
                b..a
            }
        };
        let mut chart = ChartBuilder::on(&main)
            .margin_top(12)
            .margin_right(16)
            .margin_left(8)
            .margin_bottom(4)
            .x_label_area_size(58)
            .y_label_area_size(84)
            .build_cartesian_2d(range(&xe), range(&ye))
            .drawn()?;
        let fmt = |v: &f64| tick(*v);
        chart
            .configure_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .axis_desc_style(style::text(size::AXIS, INK))
            .label_style(style::text(size::TICK, INK))
            .axis_style(INK.stroke_width(1))
            .disable_mesh()
            .x_labels(10)
            .y_labels(8)
            .x_label_formatter(&fmt)
            .y_label_formatter(&fmt)
            .draw()
            .drawn()?;
        for (i, row) in self.values.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                let (Some(&x0), Some(&x1), Some(&y0), Some(&y1)) =
                    (xe.get(j), xe.get(j + 1), ye.get(i), ye.get(i + 1))
                else {
                    continue;
                };
                let colour = match v {
                    Some(v) => viridis((v - lo) / span).filled(),
                    None => RGBColor(225, 225, 225).filled(),
                };
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x0, y0), (x1, y1)],
                        colour,
                    )))
                    .drawn()?;
            }
        }
        if let Some((i, j)) = self.best {
            if let (Some(&x), Some(&y)) = (self.x.get(j), self.y.get(i)) {
                chart
                    .draw_series(std::iter::once(marker(Shape::Ring, (x, y), WHITE)))
                    .drawn()?;
            }
        }

        // The colour bar: a column of the map with ticks, and what it is.
        let (_, bh) = bar.dim_in_pixel();
        let (top, bottom) = (20i32, bh as i32 - 70);
        let (left, right) = (20i32, 48i32);
        let height = (bottom - top).max(1);
        for k in 0..height {
            let t = 1.0 - k as f64 / height as f64;
            bar.draw(&Rectangle::new(
                [(left, top + k), (right, top + k + 1)],
                viridis(t).filled(),
            ))
            .drawn()?;
        }
        bar.draw(&Rectangle::new(
            [(left, top), (right, bottom)],
            INK.stroke_width(1),
        ))
        .drawn()?;
        let ticks = 5;
        for k in 0..=ticks {
            let t = k as f64 / ticks as f64;
            let y = bottom - (t * height as f64).round() as i32;
            bar.draw(&PathElement::new(vec![(right, y), (right + 5, y)], INK))
                .drawn()?;
            bar.draw(&Text::new(
                tick(lo + t * (hi - lo)),
                (right + 8, y),
                style::text(size::TICK, INK).pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .drawn()?;
        }
        bar.draw(&Text::new(
            self.value_label.clone(),
            (left - 8, bottom + 22),
            style::text(size::LEGEND, MUTED).pos(Pos::new(HPos::Left, VPos::Top)),
        ))
        .drawn()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_edges_are_halfway_and_the_map_spans_its_stops() {
        assert_eq!(edges(&[1.0, 2.0, 4.0]), vec![0.5, 1.5, 3.0, 5.0]);
        assert_eq!(edges(&[2.0]).len(), 2);
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(f64::NAN), RGBColor(68, 1, 84));
    }
}
