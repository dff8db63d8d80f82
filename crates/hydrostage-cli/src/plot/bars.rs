//! A bar chart of a few values with their labels (the Table 1 comparison).

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::chart::{tick, title_block};
use super::style::{self, size, GRID_BOLD, INK};
use super::{Drawn, Figure};

/// One bar.
#[derive(Debug, Clone, PartialEq)]
pub struct Bar {
    /// Under the bar.
    pub label: String,
    /// Its height, in the chart's unit.
    pub value: f64,
    /// ± this, drawn as an error bar (None: exact).
    pub spread: Option<f64>,
    /// Its colour.
    pub colour: RGBColor,
}

/// A figure of bars side by side, each with its value written above it.
#[derive(Debug, Clone, PartialEq)]
pub struct BarFigure {
    /// The title.
    pub title: String,
    /// Small print under the title.
    pub notes: Vec<String>,
    /// What the bars measure, with the unit.
    pub y_label: String,
    /// The bars, left to right.
    pub bars: Vec<Bar>,
    /// Digits after the point in the value labels.
    pub decimals: usize,
    /// Width and height, px.
    pub size: (u32, u32),
}

impl Figure for BarFigure {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let body = title_block(root, &self.title, &self.notes)?;
        let n = self.bars.len().max(1) as f64;
        let top = style::extent(self.bars.iter().map(|b| b.value + b.spread.unwrap_or(0.0)))
            .map_or(1.0, |(_, hi)| hi.max(0.0));
        let y_top = if top > 0.0 { top * 1.15 } else { 1.0 };
        let count = self.bars.len() as i32;
        let mut chart = ChartBuilder::on(&body)
            .margin_top(12)
            .margin_right(28)
            .margin_left(8)
            .x_label_area_size(44)
            .y_label_area_size(84)
            .build_cartesian_2d((0..count - 1).into_segmented(), 0.0..y_top)
            .drawn()?;
        let names: Vec<String> = self.bars.iter().map(|b| b.label.clone()).collect();
        let x_fmt = |v: &SegmentValue<i32>| match v {
            SegmentValue::CenterOf(i) | SegmentValue::Exact(i) => usize::try_from(*i)
                .ok()
                .and_then(|i| names.get(i).cloned())
                .unwrap_or_default(),
            SegmentValue::Last => String::new(),
        };
        chart
            .configure_mesh()
            .disable_x_mesh()
            .y_desc(self.y_label.as_str())
            .axis_desc_style(style::text(size::AXIS, INK))
            .label_style(style::text(size::AXIS, INK))
            .axis_style(INK.stroke_width(1))
            .bold_line_style(GRID_BOLD.stroke_width(1))
            .light_line_style(TRANSPARENT)
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&|v| tick(*v))
            .y_labels(8)
            .draw()
            .drawn()?;
        let (plot_w, _) = chart.plotting_area().dim_in_pixel();
        // Bars take 60 % of their slot.
        let side = (plot_w as f64 / n * 0.2) as u32;
        let decimals = self.decimals;
        for (i, b) in (0..count).zip(&self.bars) {
            let mut bar = Rectangle::new(
                [
                    (SegmentValue::Exact(i), 0.0),
                    (SegmentValue::Exact(i + 1), b.value),
                ],
                b.colour.filled(),
            );
            bar.set_margin(0, 0, side, side);
            chart.draw_series(std::iter::once(bar)).drawn()?;
            let centre = SegmentValue::CenterOf(i);
            let mut label_top = b.value;
            if let Some(s) = b.spread {
                let (lo, hi) = (b.value - s, b.value + s);
                label_top = hi;
                let ink = INK.stroke_width(2);
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(centre.clone(), lo), (centre.clone(), hi)],
                        ink,
                    )))
                    .drawn()?;
                for y in [lo, hi] {
                    chart
                        .draw_series(std::iter::once(
                            EmptyElement::at((centre.clone(), y))
                                + PathElement::new(vec![(-12, 0), (12, 0)], ink),
                        ))
                        .drawn()?;
                }
            }
            let text = match b.spread {
                Some(s) => format!("{:.decimals$} ± {:.decimals$}", b.value, s),
                None => format!("{:.decimals$}", b.value),
            };
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at((centre, label_top))
                        + Text::new(
                            text,
                            (0, -8),
                            style::bold(size::AXIS, INK).pos(Pos::new(HPos::Center, VPos::Bottom)),
                        ),
                ))
                .drawn()?;
        }
        Ok(())
    }
}
