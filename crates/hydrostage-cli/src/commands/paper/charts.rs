//! The charts of `hydrostage paper figures`: Table 1 as bars, Figs. 3-4 as apogee against
//! DP, Figs. 5-10 as a quantity of the second stage against time; each as SVG and PNG.

use std::path::{Path, PathBuf};

use anyhow::Result;
use hydrostage::{EventKind, ATM};
use plotters::chart::SeriesLabelPosition;

use super::definitions::{trim, Quantity};
use super::figures::{DpResult, TimeResult};
use crate::paper::Comparison;
use crate::plot::bars::{Bar, BarFigure};
use crate::plot::chart::{Chart, ChartFigure, Marker, Series, Shape};
use crate::plot::flight::{event_shape, sample_at};
use crate::plot::{self, style, Figure, Format};

/// Size of every figure but the Table 1 chart, px.
const FIGURE_SIZE: (u32, u32) = (1000, 680);

/// Writes `DIR/STEM.svg` and `DIR/STEM.png`, each atomically, and adds them to `files`.
///
/// # Errors
/// A file cannot be drawn or written.
pub fn write_figure(
    dir: &Path,
    stem: &str,
    figure: &impl Figure,
    files: &mut Vec<PathBuf>,
) -> Result<()> {
    for format in Format::ALL {
        let path = dir.join(format!("{stem}.{}", format.extension()));
        plot::save(figure, &path)?;
        files.push(path);
    }
    Ok(())
}

/// Table 1: measured (with its spread), the paper's theory and hydrostage.
pub fn table1_figure(c: &Comparison, how: &str) -> BarFigure {
    BarFigure {
        title: "Table 1: maximum height of the second stage".into(),
        notes: vec![
            format!("Chang & Weng's two-stage rocket at 8 atm, DP = 3.75 atm; hydrostage: {how}"),
            format!(
                "hydrostage {:+.2} % vs the paper; abs. error vs measured: paper {:.2}-{:.2} %, \
                 hydrostage {:.2}-{:.2} %",
                c.gap_to_paper_percent,
                c.paper_error_percent[0],
                c.paper_error_percent[1],
                c.hydrostage_error_percent[0],
                c.hydrostage_error_percent[1]
            ),
        ],
        y_label: "maximum height S (m)".into(),
        bars: vec![
            Bar {
                label: "measured".into(),
                value: c.measured_apogee_m,
                spread: Some(c.measured_spread_m),
                colour: style::PALETTE[7],
            },
            Bar {
                label: "paper (theory)".into(),
                value: c.paper_apogee_m,
                spread: None,
                colour: style::PALETTE[0],
            },
            Bar {
                label: "hydrostage".into(),
                value: c.hydrostage_apogee_m,
                spread: None,
                colour: style::PALETTE[1],
            },
        ],
        decimals: 2,
        size: (900, 620),
    }
}

/// Fig. 3 or 4: a line per curve through the flights that separate; open rings where the
/// valve never lets go.
pub fn dp_figure(r: &DpResult, how: &str) -> ChartFigure {
    let mut any_unseparated = false;
    let series = r
        .curves
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let mut points = Vec::new();
            let mut markers = Vec::new();
            for p in &c.points {
                let (dp, s) = (p.inputs.dp_pa, &p.summary);
                if s.separation().is_some() {
                    points.push((dp / ATM, s.apogee_m));
                } else {
                    any_unseparated = true;
                    markers.push(Marker {
                        x: dp / ATM,
                        y: s.apogee_m,
                        shape: Shape::Ring,
                    });
                }
            }
            Series {
                name: c.label.clone(),
                colour: style::colour(i),
                points,
                markers,
            }
        })
        .collect();
    let mut chart = Chart::new(
        "check-valve pressure difference DP (atm)",
        "maximum height S of the second stage (m)",
        series,
    );
    chart.x_range = Some(0.0..r.dps.last().copied().unwrap_or(1.0) / ATM);
    chart.legend = Some(SeriesLabelPosition::UpperLeft);
    let mut notes = vec![format!(
        "{}; other parameters as Table 1; {how}",
        r.study.conditions
    )];
    if any_unseparated {
        chart.marker_legend = vec![("no separation (DP > P − Pe)".into(), Shape::Ring)];
        notes.push(
            "Open circles: the valve never lets go, and the stack coasts with both stages".into(),
        );
    }
    ChartFigure {
        title: format!(
            "Fig. {}: maximum height vs DP, by {}",
            r.study.number, r.study.varies
        ),
        notes,
        chart,
        size: FIGURE_SIZE,
    }
}

/// The events marked on the time figures (of the main branch: the separation, the second
/// stage's burnout, the apogee).
const MARKED: [EventKind; 3] = [
    EventKind::Separation,
    EventKind::AirDepleted,
    EventKind::Apogee,
];

/// Figure `number`: `q` of the main branch against time, a line per curve, its events
/// marked.
pub fn time_figure(r: &TimeResult, q: &Quantity, number: u8, how: &str) -> ChartFigure {
    let series = r
        .curves
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let branch = c.main_branch();
            let points = branch.map_or_else(Vec::new, |b| {
                b.samples()
                    .iter()
                    .map(|s| (s.time_s, (q.value)(s)))
                    .collect()
            });
            let markers = c
                .flight
                .summary
                .branches
                .first()
                .map_or(&[][..], |b| b.events.as_slice())
                .iter()
                .filter(|e| MARKED.contains(&e.kind))
                .filter_map(|e| {
                    let s = branch.and_then(|b| sample_at(b, e.time_s))?;
                    Some(Marker {
                        x: e.time_s,
                        y: (q.value)(s),
                        shape: event_shape(e.kind),
                    })
                })
                .collect();
            Series {
                name: c.label.clone(),
                colour: style::colour(i),
                points,
                markers,
            }
        })
        .collect();
    let mut chart = Chart::new("time t (s)", q.axis, series);
    chart.legend = Some(q.legend.clone());
    chart.marker_legend = MARKED
        .iter()
        .map(|k| {
            let name = match k {
                EventKind::AirDepleted => "AirDepleted (burnout)".to_string(),
                other => other.as_str().to_string(),
            };
            (name, event_shape(*k))
        })
        .collect();
    let mut notes = vec![
        format!(
            "{}; DP = 3.75 atm (Table 1's: the paper does not state it); other parameters as \
             Table 1",
            r.study.conditions
        ),
        format!("Before separation: the whole stack. {how}"),
    ];
    if q.zoom_to_thrust {
        // After the last burnout only gravity and drag act: a few m/s² against hundreds
        // during the thrust. Show the thrust; the CSV holds the whole flight.
        let burnout = r
            .curves
            .iter()
            .filter_map(|c| c.flight.summary.burnout.map(|b| b.time_s))
            .fold(0.0, f64::max);
        if burnout > 0.0 {
            let end = (burnout * 1.5 * 10.0).ceil() / 10.0;
            chart.x_range = Some(0.0..end);
            notes[1] = format!(
                "Time axis cut at {} s, after the last burnout (the CSV holds the whole flight). {how}",
                trim(end)
            );
        }
    }
    ChartFigure {
        title: format!(
            "Fig. {number}: {} of the second stage vs time, by {}",
            q.name, r.study.varies
        ),
        notes,
        chart,
        size: FIGURE_SIZE,
    }
}
