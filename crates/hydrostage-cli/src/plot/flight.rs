//! `simulate --plot`: height, velocity and acceleration over time, three panels stacked,
//! one colour per branch, every event marked; below them, for a flight that leaves the
//! pad's vertical, a side view (height against the distance over the ground from the pad)
//! and a top view (the ground track, east against north at one scale).

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use hydrostage::{BranchRecord, Sample};
use hydrostage::{Event, EventKind, Flight};

use super::chart::{title_block, Chart, Marker, Series, Shape};
use super::style::{self, INK};
use super::Figure;

/// The shape that marks an event of `kind`, the same on every panel and in every plot.
pub fn event_shape(kind: EventKind) -> Shape {
    match kind {
        EventKind::LiftOff => Shape::Disc,
        EventKind::LaunchTubeExit => Shape::TriangleRight,
        EventKind::RailExit => Shape::Bar,
        EventKind::WaterDepleted => Shape::Triangle,
        EventKind::AirDepleted => Shape::TriangleDown,
        EventKind::Separation => Shape::Square,
        EventKind::Apogee => Shape::Ring,
        EventKind::ParachuteDeployed => Shape::Hexagon,
        EventKind::ParachuteOpen => Shape::Dome,
        EventKind::Landing => Shape::Diamond,
    }
}

/// Every event kind, in flight order.
const EVENT_KINDS: [EventKind; 10] = [
    EventKind::LiftOff,
    EventKind::LaunchTubeExit,
    EventKind::RailExit,
    EventKind::WaterDepleted,
    EventKind::AirDepleted,
    EventKind::Separation,
    EventKind::Apogee,
    EventKind::ParachuteDeployed,
    EventKind::ParachuteOpen,
    EventKind::Landing,
];

/// The sample of `branch` at `time_s` (events are recorded as samples; otherwise the
/// nearest one).
pub fn sample_at(branch: &BranchRecord, time_s: f64) -> Option<&Sample> {
    let samples = branch.samples();
    let i = samples.partition_point(|s| s.time_s < time_s);
    [i.checked_sub(1), Some(i)]
        .into_iter()
        .flatten()
        .filter_map(|j| samples.get(j))
        .min_by(|a, b| {
            (a.time_s - time_s)
                .abs()
                .total_cmp(&(b.time_s - time_s).abs())
        })
}

/// A flight's plot.
#[derive(Debug, Clone)]
pub struct FlightPlot<'a> {
    /// The flight.
    pub flight: &'a Flight,
    /// The title (the rocket's name).
    pub title: String,
    /// Small print under the title (model, integrator, the main figures).
    pub notes: Vec<String>,
}

/// What one panel shows.
struct Quantity {
    label: &'static str,
    value: fn(&Sample) -> f64,
}

const QUANTITIES: [Quantity; 3] = [
    Quantity {
        label: "height S (m)",
        value: |s| s.height_m,
    },
    Quantity {
        label: "velocity V (m/s)",
        value: |s| s.velocity_m_s,
    },
    Quantity {
        label: "acceleration dV/dt (m/s²)",
        value: |s| s.acceleration_m_s2,
    },
];

impl FlightPlot<'_> {
    fn charts(&self) -> Vec<Chart> {
        let record = &self.flight.record;
        let summary = &self.flight.summary;
        let end = style::extent(
            record
                .branches
                .iter()
                .filter_map(|b| b.samples().last().map(|s| s.time_s)),
        )
        .map_or(1.0, |(_, hi)| hi);
        let kinds_seen: Vec<EventKind> = EVENT_KINDS
            .into_iter()
            .filter(|k| {
                summary
                    .branches
                    .iter()
                    .any(|b| b.events.iter().any(|e| e.kind == *k))
            })
            .collect();
        QUANTITIES
            .iter()
            .enumerate()
            .map(|(panel, q)| {
                let series = record
                    .branches
                    .iter()
                    .enumerate()
                    .map(|(i, b)| {
                        let events = summary
                            .branches
                            .iter()
                            .find(|s| s.name == b.name)
                            .map_or(&[][..], |s| s.events.as_slice());
                        let markers = events
                            .iter()
                            .filter_map(|e| {
                                sample_at(b, e.time_s).map(|s| Marker {
                                    x: e.time_s,
                                    y: (q.value)(s),
                                    shape: event_shape(e.kind),
                                })
                            })
                            .collect();
                        Series {
                            name: branch_label(&b.name),
                            colour: style::colour(i),
                            points: b
                                .samples()
                                .iter()
                                .map(|s| (s.time_s, (q.value)(s)))
                                .collect(),
                            markers,
                        }
                    })
                    .collect();
                let mut chart = Chart::new("time t (s)", q.label, series);
                chart.x_range = Some(0.0..end.max(1e-3));
                chart.show_x_label = panel + 1 == QUANTITIES.len();
                // The branches' legend on the height panel, the events' on the velocity
                // panel: both at the upper right, where a flight is low and falling.
                match panel {
                    0 => chart.legend = Some(SeriesLabelPosition::UpperRight),
                    1 => {
                        chart.legend = Some(SeriesLabelPosition::UpperRight);
                        chart.marker_legend = kinds_seen
                            .iter()
                            .map(|k| (k.as_str().to_string(), event_shape(*k)))
                            .collect();
                        for s in &mut chart.series {
                            s.name.clear();
                        }
                    }
                    _ => chart.legend = None,
                }
                chart
            })
            .collect()
    }
}

/// How a branch is named in the legend.
fn branch_label(name: &str) -> String {
    match name {
        "main" => "main (top stage)".to_string(),
        other => match other.strip_prefix("spent-stage-") {
            Some(n) => format!("spent stage {n}"),
            None => other.to_string(),
        },
    }
}

/// The figure's size without the views, px.
const SIZE: (u32, u32) = (1100, 1350);
/// The height of the row of views under the time panels, px, and the side view's width
/// in it (the top view, a map at one scale, takes the rest).
const VIEWS_HEIGHT: u32 = 520;
const SIDE_VIEW_WIDTH: i32 = 620;

/// The note under the title of a flight drawn without its views.
pub const NO_VIEWS_NOTE: &str =
    "no side or top view: every branch flew straight up and down over the pad";

impl FlightPlot<'_> {
    /// Each branch's path through the air and what happened along it.
    fn tracks(&self) -> Vec<Track> {
        let summary = &self.flight.summary;
        self.flight
            .record
            .branches
            .iter()
            .map(|b| {
                let s = summary.branches.iter().find(|s| s.name == b.name);
                Track {
                    name: b.name.clone(),
                    points: b
                        .samples()
                        .iter()
                        .map(|s| [s.x_m, s.y_m, s.height_m])
                        .collect(),
                    events: s.map_or_else(Vec::new, |s| s.events.clone()),
                    landing: s.and_then(|s| Some([s.landing_x_m?, s.landing_y_m?])),
                }
            })
            .collect()
    }

    /// Whether the figure has its views: some branch left the pad's vertical.
    fn has_views(&self) -> bool {
        self.flight
            .record
            .branches
            .iter()
            .any(|b| b.samples().iter().any(|s| s.x_m != 0.0 || s.y_m != 0.0))
    }
}

impl Figure for FlightPlot<'_> {
    fn size(&self) -> (u32, u32) {
        if self.has_views() {
            (SIZE.0, SIZE.1 + VIEWS_HEIGHT)
        } else {
            SIZE
        }
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let views = self.has_views();
        let mut notes = self.notes.clone();
        if !views {
            notes.push(NO_VIEWS_NOTE.to_string());
        }
        let body = title_block(root, &self.title, &notes)?;
        let (time, below) = if views {
            let (_, h) = body.dim_in_pixel();
            let (time, below) = body.split_vertically(h as i32 - VIEWS_HEIGHT as i32);
            (time, Some(below))
        } else {
            (body, None)
        };
        let charts = self.charts();
        let (_, h) = time.dim_in_pixel();
        // The bottom panel also carries the time axis description.
        let panel = (h as i32 - 24) / 3;
        let (a, rest) = time.split_vertically(panel);
        let (b, c) = rest.split_vertically(panel);
        for (chart, area) in charts.iter().zip([a, b, c]) {
            chart.draw_on(&area)?;
        }
        if let Some(area) = below {
            draw_views(&area, &self.tracks())?;
        }
        Ok(())
    }
}

/// One branch as the views draw it.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// The branch's name.
    pub name: String,
    /// Its samples' positions: [east, north, height], m.
    pub points: Vec<[f64; 3]>,
    /// Its events.
    pub events: Vec<Event>,
    /// Where it landed, [east, north] m (`None`: it did not land).
    pub landing: Option<[f64; 2]>,
}

/// The distance over the ground from the pad of the point `east`, `north`, m.
fn ground_distance(east: f64, north: f64) -> f64 {
    east.hypot(north)
}

/// The side view: height against the distance over the ground from the pad, one line per
/// branch with its events marked.
///
/// The distance over the ground, √(x² + y²), rather than the distance along the launch
/// azimuth: it is the range the summary gives at each landing, it means the same for a
/// vertical rail drifting in a wind (whose azimuth says nothing) as for a tilted one, and the
/// top view beside it shows the direction.
pub fn side_view(tracks: &[Track]) -> Chart {
    let series: Vec<Series> = tracks
        .iter()
        .enumerate()
        .map(|(i, t)| Series {
            name: String::new(),
            colour: style::colour(i),
            points: t
                .points
                .iter()
                .map(|p| (ground_distance(p[0], p[1]), p[2]))
                .collect(),
            markers: t
                .events
                .iter()
                .map(|e| Marker {
                    x: ground_distance(e.x_m, e.y_m),
                    y: e.height_m,
                    shape: event_shape(e.kind),
                })
                .collect(),
        })
        .collect();
    let distances = series.iter().flat_map(|s| {
        s.points
            .iter()
            .map(|p| p.0)
            .chain(s.markers.iter().map(|m| m.x))
    });
    let x = match style::extent(distances) {
        // From the pad, a little room beyond the farthest point.
        Some((lo, hi)) if hi > lo => style::padded_from_zero((lo, hi), 0.04),
        // Straight up: the line in the middle.
        _ => style::padded((0.0, 0.0), 0.0),
    };
    let mut chart = Chart::new(
        "distance over the ground from the pad √(x² + y²) (m)",
        "height z (m)",
        series,
    );
    chart.x_range = Some(x);
    chart.paths = true;
    chart.legend = None;
    chart
}

/// The top view: the ground track of each branch (east against north, one scale on both
/// axes), its landing point marked, and the pad.
pub fn top_view(tracks: &[Track]) -> Chart {
    let mut series: Vec<Series> = tracks
        .iter()
        .enumerate()
        .map(|(i, t)| Series {
            name: String::new(),
            colour: style::colour(i),
            points: t.points.iter().map(|p| (p[0], p[1])).collect(),
            markers: t
                .landing
                .iter()
                .map(|l| Marker {
                    x: l[0],
                    y: l[1],
                    shape: event_shape(EventKind::Landing),
                })
                .collect(),
        })
        .collect();
    series.push(Series {
        name: "pad".into(),
        colour: INK,
        points: Vec::new(),
        markers: vec![Marker {
            x: 0.0,
            y: 0.0,
            shape: Shape::Cross,
        }],
    });
    let range = |axis: fn(&(f64, f64)) -> f64, marker: fn(&Marker) -> f64| {
        let values = series.iter().flat_map(|s| {
            s.points
                .iter()
                .map(axis)
                .chain(s.markers.iter().map(marker))
        });
        style::padded(style::extent(values).unwrap_or((0.0, 0.0)), 0.06)
    };
    let x = range(|p| p.0, |m| m.x);
    let y = range(|p| p.1, |m| m.y);
    let mut chart = Chart::new("east x (m)", "north y (m)", series);
    chart.x_range = Some(x);
    chart.y_range = Some(y);
    chart.paths = true;
    chart.equal_scale = true;
    chart.legend = Some(SeriesLabelPosition::UpperRight);
    chart.marker_legend = vec![(
        EventKind::Landing.as_str().to_string(),
        event_shape(EventKind::Landing),
    )];
    chart
}

/// Draws the side view and the top view side by side on `area`.
///
/// # Errors
/// A drawing error from plotters.
pub fn draw_views<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    tracks: &[Track],
) -> Result<()> {
    let (side, top) = area.split_horizontally(SIDE_VIEW_WIDTH);
    side_view(tracks).draw_on(&side)?;
    top_view(tracks).draw_on(&top)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::{render, Format};

    /// A branch flown east and a little north: a parabola 80 m long and 30 m high, its
    /// events at lift-off, apogee and landing.
    fn eastward(name: &str, length: f64, north: f64) -> Track {
        let n = 400;
        let points: Vec<[f64; 3]> = (0..=n)
            .map(|i| {
                let f = f64::from(i) / f64::from(n);
                [length * f, north * f, 120.0 * f * (1.0 - f)]
            })
            .collect();
        let event = |kind, p: [f64; 3]| Event {
            kind,
            stage: None,
            time_s: 0.0,
            height_m: p[2],
            velocity_m_s: 0.0,
            x_m: p[0],
            y_m: p[1],
            speed_m_s: 0.0,
            pressure_pa: None,
        };
        let last = points[n as usize];
        Track {
            name: name.into(),
            events: vec![
                event(EventKind::LiftOff, points[0]),
                event(EventKind::Apogee, points[n as usize / 2]),
                event(EventKind::Landing, last),
            ],
            landing: Some([last[0], last[1]]),
            points,
        }
    }

    #[test]
    fn the_side_view_is_height_against_the_distance_from_the_pad() {
        let chart = side_view(&[eastward("main", 80.0, 60.0)]);
        let s = &chart.series[0];
        // 80 m east and 60 m north is 100 m over the ground.
        assert_eq!(s.points.last(), Some(&(100.0, 0.0)));
        assert_eq!(s.points[200], (50.0, 30.0));
        let shapes: Vec<(f64, f64, Shape)> =
            s.markers.iter().map(|m| (m.x, m.y, m.shape)).collect();
        assert_eq!(
            shapes,
            [
                (0.0, 0.0, Shape::Disc),
                (50.0, 30.0, Shape::Ring),
                (100.0, 0.0, Shape::Diamond)
            ]
        );
        // From the pad to a little beyond the landing.
        let x = chart.x_extent();
        assert!(x.start == 0.0 && x.end > 100.0 && x.end < 110.0, "{x:?}");
        // Straight up: a vertical line in the middle of the view.
        let up = side_view(&[eastward("main", 0.0, 0.0)]);
        assert_eq!(up.x_extent(), -1.0..1.0);
    }

    #[test]
    fn the_top_view_is_a_map_with_the_pad_and_each_landing() {
        let chart = top_view(&[
            eastward("main", 80.0, 60.0),
            eastward("spent-stage-1", 40.0, -10.0),
        ]);
        assert_eq!(chart.series.len(), 3, "two tracks and the pad");
        assert_eq!(chart.series[0].points.last(), Some(&(80.0, 60.0)));
        let landing = chart.series[1].markers[0];
        assert_eq!(
            (landing.x, landing.y, landing.shape),
            (40.0, -10.0, Shape::Diamond)
        );
        let pad = &chart.series[2];
        assert!(pad.points.is_empty());
        assert_eq!(
            (pad.markers[0].x, pad.markers[0].y, pad.markers[0].shape),
            (0.0, 0.0, Shape::Cross)
        );
        // One scale: on a 480 × 520 area a metre spans as many pixels on x as on y, and every
        // point is inside.
        let area = (480, 520);
        let (x, y) = chart.ranges(area);
        let (w, h) = (480.0 - 8.0 - 28.0 - 84.0, 520.0 - 12.0 - 4.0 - 58.0);
        let (sx, sy) = ((x.end - x.start) / w, (y.end - y.start) / h);
        assert!((sx - sy).abs() <= 1e-12 * sx, "{sx} {sy} m/px");
        assert!(
            x.start < 0.0 && x.end > 80.0 && y.start < -10.0 && y.end > 60.0,
            "{x:?} {y:?}"
        );
    }

    /// The views drawn: some pixels in each branch's colour and the pad's cross in ink.
    #[test]
    fn the_views_draw_every_track() {
        struct Views(Vec<Track>);
        impl Figure for Views {
            fn size(&self) -> (u32, u32) {
                (1100, VIEWS_HEIGHT)
            }
            fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
                draw_views(root, &self.0)
            }
        }
        let views = Views(vec![
            eastward("main", 80.0, 60.0),
            eastward("spent-stage-1", 40.0, -10.0),
        ]);
        let png = render(&views, Format::Png).unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(png));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (1100, VIEWS_HEIGHT));
        let pixels: Vec<&[u8]> = buf[..info.buffer_size()].chunks(3).collect();
        for (i, name) in ["main", "spent-stage-1"].iter().enumerate() {
            let c = style::colour(i);
            let n = pixels.iter().filter(|p| p[..] == [c.0, c.1, c.2]).count();
            // Two lines a few hundred pixels long, 2 px wide, in each view.
            assert!(n > 1000, "{name}: {n} pixels of its colour");
        }
        let svg = String::from_utf8(render(&views, Format::Svg).unwrap()).unwrap();
        // plotters writes each text on a line of its own.
        for needle in [
            "height z (m)",
            "east x (m)",
            "north y (m)",
            "\npad\n",
            "\nLanding\n",
        ] {
            assert!(svg.contains(needle), "no {needle:?} in the views");
        }
    }

    #[test]
    fn every_event_kind_has_a_shape_of_its_own() {
        let shapes: Vec<Shape> = EVENT_KINDS.iter().map(|&k| event_shape(k)).collect();
        for (i, a) in shapes.iter().enumerate() {
            for (j, b) in shapes.iter().enumerate().skip(i + 1) {
                assert_ne!(a, b, "{:?} and {:?}", EVENT_KINDS[i], EVENT_KINDS[j]);
            }
        }
    }
}
