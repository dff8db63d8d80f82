//! One chart of lines and markers, and a figure made of one chart with a title.

use std::ops::Range;

use anyhow::Result;
use plotters::coord::Shift;
use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_backend::{BackendCoord, DrawingErrorKind};

use super::style::{self, size, GRID_BOLD, INK, LINE_WIDTH, MUTED};
use super::{Drawn, Figure};

/// The shape of a marker (an event on a line, or a point without a line).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// A filled disc.
    Disc,
    /// An open circle.
    Ring,
    /// A filled triangle, point up.
    Triangle,
    /// A filled triangle, point down.
    TriangleDown,
    /// A filled square.
    Square,
    /// A filled diamond.
    Diamond,
    /// A filled triangle, point right.
    TriangleRight,
    /// A filled hexagon.
    Hexagon,
    /// A filled half disc, flat side down (a canopy).
    Dome,
    /// An upright cross (a fixed place on the ground: the pad).
    Cross,
    /// A filled upright bar (a rail).
    Bar,
    /// A small filled disc without an outline (one point of a scatter of thousands).
    Dot,
}

/// A marker of `shape` in `colour` at `at`, drawn in pixels so that it keeps its size
/// whatever the axes (a plotters element of its own: composed elements would have to be
/// boxed, and boxed elements need a `'static` backend).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarkerElement<C> {
    at: C,
    shape: Shape,
    colour: RGBColor,
}

/// A marker element of `shape` in `colour` at `at`.
pub fn marker<C>(shape: Shape, at: C, colour: RGBColor) -> MarkerElement<C> {
    MarkerElement { at, shape, colour }
}

impl<'a, C> PointCollection<'a, C> for &'a MarkerElement<C> {
    type Point = &'a C;
    type IntoIter = std::iter::Once<&'a C>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<DB: DrawingBackend, C> Drawable<DB> for MarkerElement<C> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut pos: I,
        backend: &mut DB,
        _parent_dim: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = pos.next() else {
            return Ok(());
        };
        let fill = self.colour.filled();
        let edge = INK.stroke_width(1);
        let at = |p: &[(i32, i32)]| -> Vec<(i32, i32)> {
            p.iter().map(|&(dx, dy)| (x + dx, y + dy)).collect()
        };
        let polygon = |backend: &mut DB, p: &[(i32, i32)]| {
            backend.fill_polygon(at(p), &fill)?;
            let mut outline = at(p);
            outline.push(outline[0]);
            backend.draw_path(outline, &edge)
        };
        match self.shape {
            Shape::Disc => {
                backend.draw_circle((x, y), 5, &fill, true)?;
                backend.draw_circle((x, y), 5, &edge, false)
            }
            Shape::Ring => {
                backend.draw_circle((x, y), 6, &WHITE.filled(), true)?;
                backend.draw_circle((x, y), 6, &self.colour.stroke_width(2), false)?;
                backend.draw_circle((x, y), 5, &self.colour.stroke_width(2), false)
            }
            Shape::Triangle => polygon(backend, &[(0, -7), (6, 4), (-6, 4)]),
            Shape::TriangleDown => polygon(backend, &[(0, 7), (6, -4), (-6, -4)]),
            Shape::Square => polygon(backend, &[(-5, -5), (5, -5), (5, 5), (-5, 5)]),
            Shape::Diamond => polygon(backend, &[(0, -7), (6, 0), (0, 7), (-6, 0)]),
            Shape::TriangleRight => polygon(backend, &[(7, 0), (-4, 6), (-4, -6)]),
            Shape::Hexagon => polygon(
                backend,
                &[(-3, -6), (3, -6), (6, 0), (3, 6), (-3, 6), (-6, 0)],
            ),
            Shape::Bar => polygon(backend, &[(-3, -7), (3, -7), (3, 7), (-3, 7)]),
            Shape::Dot => backend.draw_circle((x, y), 2, &fill, true),
            Shape::Cross => {
                let stroke = self.colour.stroke_width(3);
                backend.draw_line((x - 7, y), (x + 7, y), &stroke)?;
                backend.draw_line((x, y - 7), (x, y + 7), &stroke)
            }
            Shape::Dome => polygon(
                backend,
                &[
                    (-7, 3),
                    (-6, -1),
                    (-4, -4),
                    (0, -6),
                    (4, -4),
                    (6, -1),
                    (7, 3),
                ],
            ),
        }
    }
}

/// A marker on a chart, in data coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Marker {
    /// x, in the chart's units.
    pub x: f64,
    /// y, in the chart's units.
    pub y: f64,
    /// Its shape.
    pub shape: Shape,
}

/// One line of a chart (and its markers, in the line's colour).
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Its legend entry (empty: none).
    pub name: String,
    /// Its colour.
    pub colour: RGBColor,
    /// The line, sorted by x unless its chart draws [`Chart::paths`] (empty: markers only).
    pub points: Vec<(f64, f64)>,
    /// Markers on or beside the line.
    pub markers: Vec<Marker>,
}

/// One chart: axes with their descriptions, lines, markers, and a legend.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// What x is, with its unit: `time (s)`.
    pub x_label: String,
    /// What y is, with its unit.
    pub y_label: String,
    /// The x range; `None`: the data's, unpadded.
    pub x_range: Option<Range<f64>>,
    /// The y range; `None`: the data's, padded (from zero when the data are all positive).
    pub y_range: Option<Range<f64>>,
    /// The lines.
    pub series: Vec<Series>,
    /// Where the legend goes; `None`: no legend.
    pub legend: Option<SeriesLabelPosition>,
    /// Extra legend entries that explain marker shapes (drawn in grey).
    pub marker_legend: Vec<(String, Shape)>,
    /// Whether to write the x description (off for the upper panels of a stack).
    pub show_x_label: bool,
    /// Whether the lines are paths, drawn in the order given with x going either way (a
    /// ground track), rather than curves sorted by x: they are then not clipped to
    /// `x_range` and are thinned by [`style::thin_path`].
    pub paths: bool,
    /// Whether a metre on x is as long as a metre on y (a map): the ranges are widened
    /// about their centres until both axes have the same scale.
    pub equal_scale: bool,
    /// Whether the markers of series without a line (a scatter) are drawn first, under
    /// every line (ellipses over a cloud of points), rather than over them.
    pub scatter_under_lines: bool,
}

/// The chart's margins and label areas, px (what [`Chart::draw_on`] builds with, and what
/// the equal scale's plotting area is worked out from).
mod layout {
    pub const MARGIN_TOP: u32 = 12;
    pub const MARGIN_RIGHT: u32 = 28;
    pub const MARGIN_LEFT: u32 = 8;
    pub const MARGIN_BOTTOM: u32 = 4;
    pub const X_LABEL_AREA: u32 = 58;
    pub const X_LABEL_AREA_BARE: u32 = 34;
    pub const Y_LABEL_AREA: u32 = 84;
}

impl Chart {
    /// A chart of `series` with these axis descriptions, ranges from the data, the legend
    /// at the upper right.
    pub fn new(
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        series: Vec<Series>,
    ) -> Self {
        Self {
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_range: None,
            y_range: None,
            series,
            legend: Some(SeriesLabelPosition::UpperRight),
            marker_legend: Vec::new(),
            show_x_label: true,
            paths: false,
            equal_scale: false,
            scatter_under_lines: false,
        }
    }

    /// The x and y ranges drawn on an area `width` × `height` px: [`Chart::x_extent`] and
    /// [`Chart::y_extent`], widened for [`Chart::equal_scale`] so that a unit spans as many
    /// pixels on either axis.
    pub fn ranges(&self, (width, height): (u32, u32)) -> (Range<f64>, Range<f64>) {
        let (x, y) = (self.x_extent(), self.y_extent());
        if !self.equal_scale {
            return (x, y);
        }
        let (w, h) = self.plot_area((width, height));
        let (w, h) = (f64::from(w.max(1)), f64::from(h.max(1)));
        let per_px = ((x.end - x.start) / w).max((y.end - y.start) / h);
        let widen = |r: Range<f64>, px: f64| {
            let centre = 0.5 * (r.start + r.end);
            let half = 0.5 * per_px * px;
            (centre - half)..(centre + half)
        };
        (widen(x, w), widen(y, h))
    }

    /// The plotting area inside an area of `width` × `height` px: less the margins and the
    /// label areas.
    pub fn plot_area(&self, (width, height): (u32, u32)) -> (u32, u32) {
        use layout::*;
        let x_labels = if self.show_x_label {
            X_LABEL_AREA
        } else {
            X_LABEL_AREA_BARE
        };
        (
            width.saturating_sub(MARGIN_LEFT + MARGIN_RIGHT + Y_LABEL_AREA),
            height.saturating_sub(MARGIN_TOP + MARGIN_BOTTOM + x_labels),
        )
    }

    fn data_x(&self) -> impl Iterator<Item = f64> + '_ {
        self.series.iter().flat_map(|s| {
            s.points
                .iter()
                .map(|p| p.0)
                .chain(s.markers.iter().map(|m| m.x))
        })
    }

    /// The x range drawn.
    pub fn x_extent(&self) -> Range<f64> {
        self.x_range.clone().unwrap_or_else(|| {
            style::padded(style::extent(self.data_x()).unwrap_or((0.0, 1.0)), 0.0)
        })
    }

    /// The y range drawn.
    pub fn y_extent(&self) -> Range<f64> {
        if let Some(r) = &self.y_range {
            return r.clone();
        }
        let x = self.x_extent();
        let inside = |px: f64| px >= x.start && px <= x.end;
        let ys = self.series.iter().flat_map(|s| {
            s.points
                .iter()
                .filter(move |p| inside(p.0))
                .map(|p| p.1)
                .chain(s.markers.iter().filter(move |m| inside(m.x)).map(|m| m.y))
        });
        style::padded_from_zero(style::extent(ys).unwrap_or((0.0, 1.0)), 0.05)
    }

    /// Draws the chart on `area`.
    ///
    /// # Errors
    /// A drawing error from plotters.
    pub fn draw_on<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        use layout::*;
        let (x, y) = self.ranges(area.dim_in_pixel());
        let mut chart = ChartBuilder::on(area)
            .margin_top(MARGIN_TOP)
            .margin_right(MARGIN_RIGHT)
            .margin_left(MARGIN_LEFT)
            .margin_bottom(MARGIN_BOTTOM)
            .x_label_area_size(if self.show_x_label {
                X_LABEL_AREA
            } else {
                X_LABEL_AREA_BARE
            })
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x.clone(), y.clone())
            .drawn()?;
        let fmt = |v: &f64| tick(*v);
        let mut mesh = chart.configure_mesh();
        mesh.y_desc(self.y_label.as_str())
            .axis_desc_style(style::text(size::AXIS, INK))
            .label_style(style::text(size::TICK, INK))
            .axis_style(INK.stroke_width(1))
            .bold_line_style(GRID_BOLD.stroke_width(1))
            .light_line_style(TRANSPARENT)
            .x_labels(12)
            .y_labels(8)
            .x_label_formatter(&fmt)
            .y_label_formatter(&fmt);
        if self.show_x_label {
            mesh.x_desc(self.x_label.as_str());
        }
        mesh.draw().drawn()?;

        if y.start < 0.0 && y.end > 0.0 {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(x.start, 0.0), (x.end, 0.0)],
                    MUTED.stroke_width(1),
                )))
                .drawn()?;
        }

        let pixels = chart.plotting_area().dim_in_pixel();
        let columns = pixels.0 as usize;
        let under = |s: &Series| self.scatter_under_lines && s.points.is_empty();
        let markers_of = |s: &Series| {
            s.markers
                .iter()
                .filter(|m| m.x >= x.start && m.x <= x.end)
                .map(|m| marker(m.shape, (m.x, m.y), s.colour))
                .collect::<Vec<_>>()
        };
        for s in self.series.iter().filter(|s| under(s)) {
            chart.draw_series(markers_of(s)).drawn()?;
        }
        for s in &self.series {
            let line = if self.paths {
                style::thin_path(&s.points, (&x, &y), pixels)
            } else {
                style::thin(&clip_x(&s.points, &x), &x, columns)
            };
            let colour = s.colour;
            let has_line = !line.is_empty();
            let first_shape = s.markers.first().map(|m| m.shape);
            let ann = chart
                .draw_series(LineSeries::new(line, colour.stroke_width(LINE_WIDTH)))
                .drawn()?;
            if !s.name.is_empty() && self.legend.is_some() {
                ann.label(s.name.as_str());
                if has_line || first_shape.is_none() {
                    ann.legend(move |(px, py)| {
                        PathElement::new(vec![(px - 4, py), (px + 18, py)], colour.stroke_width(3))
                    });
                } else if let Some(shape) = first_shape {
                    ann.legend(move |(px, py)| marker(shape, (px + 7, py), colour));
                }
            }
        }
        for s in self.series.iter().filter(|s| !under(s)) {
            chart.draw_series(markers_of(s)).drawn()?;
        }
        if let Some(position) = &self.legend {
            // Only the shapes that appear.
            let shown = |shape: Shape| {
                self.series.iter().any(|s| {
                    s.markers
                        .iter()
                        .any(|m| m.shape == shape && m.x >= x.start && m.x <= x.end)
                })
            };
            for (name, shape) in self.marker_legend.iter().filter(|(_, s)| shown(*s)) {
                let shape = *shape;
                chart
                    .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
                    .drawn()?
                    .label(name.as_str())
                    .legend(move |(px, py)| marker(shape, (px + 7, py), MUTED));
            }
            chart
                .configure_series_labels()
                .position(position.clone())
                .margin(12)
                .legend_area_size(30)
                .label_font(style::text(size::LEGEND, INK))
                .background_style(WHITE.mix(0.9))
                .border_style(GRID_BOLD)
                .draw()
                .drawn()?;
        }
        Ok(())
    }
}

/// The points of `points` inside `x` (plus one on each side, so the line reaches the
/// frame), when `x` is narrower than the data.
fn clip_x(points: &[(f64, f64)], x: &Range<f64>) -> Vec<(f64, f64)> {
    let first = points.partition_point(|p| p.0 < x.start).saturating_sub(1);
    let last = (points.partition_point(|p| p.0 <= x.end) + 1).min(points.len());
    if first >= last {
        return Vec::new();
    }
    points[first..last]
        .iter()
        .map(|&(px, py)| (px.clamp(x.start, x.end), py))
        .collect()
}

/// A tick label: as few digits as the value needs (no `0.30000000000000004`).
pub fn tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    let digits = if a >= 100.0 {
        0
    } else if a >= 10.0 {
        1
    } else if a >= 1.0 {
        2
    } else {
        3
    };
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A figure of one chart under a title and notes.
#[derive(Debug, Clone, PartialEq)]
pub struct ChartFigure {
    /// The title.
    pub title: String,
    /// Lines of small print under the title (conditions, the source of a choice).
    pub notes: Vec<String>,
    /// The chart.
    pub chart: Chart,
    /// Width and height, px.
    pub size: (u32, u32),
}

impl Figure for ChartFigure {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let body = title_block(root, &self.title, &self.notes)?;
        self.chart.draw_on(&body)
    }
}

/// A figure of charts side by side under one title and notes.
#[derive(Debug, Clone, PartialEq)]
pub struct ChartRow {
    /// The title.
    pub title: String,
    /// Lines of small print under the title.
    pub notes: Vec<String>,
    /// The charts, left to right, each with its width, px (the last takes what is left).
    pub charts: Vec<(Chart, u32)>,
    /// Width and height, px.
    pub size: (u32, u32),
}

impl ChartRow {
    /// The pixels of each chart's panel: its width, and the height below the title.
    pub fn panels(&self) -> Vec<(u32, u32)> {
        let h = self
            .size
            .1
            .saturating_sub(title_height(self.notes.len()) as u32);
        let mut left = self.size.0;
        let n = self.charts.len();
        self.charts
            .iter()
            .enumerate()
            .map(|(i, (_, w))| {
                let w = if i + 1 == n { left } else { (*w).min(left) };
                left -= w;
                (w, h)
            })
            .collect()
    }
}

impl Figure for ChartRow {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let mut rest = title_block(root, &self.title, &self.notes)?;
        let n = self.charts.len();
        for (i, ((chart, _), (w, _))) in self.charts.iter().zip(self.panels()).enumerate() {
            if i + 1 == n {
                chart.draw_on(&rest)?;
            } else {
                let (panel, right) = rest.split_horizontally(w);
                chart.draw_on(&panel)?;
                rest = right;
            }
        }
        Ok(())
    }
}

/// The height of [`title_block`] with `notes` lines of notes, px.
fn title_height(notes: usize) -> i32 {
    let title_h = 14 + size::TITLE as i32 + 6;
    let note_h = size::NOTE as i32 + 6;
    title_h + note_h * notes as i32 + 4
}

/// Draws `title` and `notes` at the top of `root`, centred, and returns the area below.
///
/// # Errors
/// A drawing error from plotters.
pub fn title_block<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    notes: &[String],
) -> Result<DrawingArea<DB, Shift>> {
    let (w, _) = root.dim_in_pixel();
    let title_h = 14 + size::TITLE as i32 + 6;
    let note_h = size::NOTE as i32 + 6;
    let (top, rest) = root.split_vertically(title_height(notes.len()));
    let centre = Pos::new(HPos::Center, VPos::Top);
    top.draw(&Text::new(
        title.to_string(),
        (w as i32 / 2, 14),
        style::bold(size::TITLE, INK).pos(centre),
    ))
    .drawn()?;
    for (i, note) in notes.iter().enumerate() {
        top.draw(&Text::new(
            note.clone(),
            (w as i32 / 2, title_h + note_h * i as i32),
            style::text(size::NOTE, MUTED).pos(centre),
        ))
        .drawn()?;
    }
    Ok(rest)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_have_no_float_noise() {
        assert_eq!(tick(0.30000000000000004), "0.3");
        assert_eq!(tick(250.0), "250");
        assert_eq!(tick(-12.5), "-12.5");
        assert_eq!(tick(0.0), "0");
        assert_eq!(tick(3.75), "3.75");
    }

    #[test]
    fn clipping_keeps_one_point_beyond_each_edge() {
        let p: Vec<(f64, f64)> = (0..10).map(|i| (i as f64, i as f64)).collect();
        let c = clip_x(&p, &(2.5..5.5));
        assert_eq!(c.first(), Some(&(2.5, 2.0)));
        assert_eq!(c.last(), Some(&(5.5, 6.0)));
        assert_eq!(c.len(), 5);
    }
}
