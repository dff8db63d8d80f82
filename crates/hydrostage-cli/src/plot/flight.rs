//! `simulate --plot`: height, velocity and acceleration over time, three panels stacked,
//! one colour per branch, every event marked.

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use hydrostage::{BranchRecord, Sample};
use hydrostage::{EventKind, Flight};

use super::chart::{title_block, Chart, Marker, Series, Shape};
use super::style;
use super::Figure;

/// The shape that marks an event of `kind`, the same on every panel and in every plot.
pub fn event_shape(kind: EventKind) -> Shape {
    match kind {
        EventKind::LiftOff => Shape::Disc,
        EventKind::LaunchTubeExit | EventKind::RailExit => Shape::TriangleRight,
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

impl Figure for FlightPlot<'_> {
    fn size(&self) -> (u32, u32) {
        (1100, 1350)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let body = title_block(root, &self.title, &self.notes)?;
        let charts = self.charts();
        let (_, h) = body.dim_in_pixel();
        // The bottom panel also carries the time axis description.
        let panel = (h as i32 - 24) / 3;
        let (a, rest) = body.split_vertically(panel);
        let (b, c) = rest.split_vertically(panel);
        for (chart, area) in charts.iter().zip([a, b, c]) {
            chart.draw_on(&area)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
