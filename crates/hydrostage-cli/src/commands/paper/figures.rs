//! `hydrostage paper figures --out DIR`: Table 1 and the paper's parameter studies
//! (Figs. 3-10), each as SVG, PNG and CSV (paper-model.md, "The paper's parameter studies").
//!
//! Every figure flies the Table 1 rocket with a few values changed ([`Variant`]); pressures
//! the paper gives in atm are absolute, X × 101 325 Pa. Figs. 3-4 sweep the check valve's
//! DP from 0 to P − P_e (beyond it the valve never lets go); Figs. 5-10 fly at the Table 1
//! DP, 3.75 atm, because the paper does not say which DP they use. The flights run in
//! parallel ([`fly_summaries`], [`fly_records`]): plain parallel maps over the library's
//! `simulate_summary` and `simulate`, which a library sweep can replace one for one.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use hydrostage::flight::BranchRecord;
use hydrostage::{
    Environment, EventKind, Flight, FlightSummary, Rocket, SimulationSettings, StageSpec, ATM,
};
use indicatif::{ProgressBar, ProgressStyle};
use plotters::chart::SeriesLabelPosition;
use rayon::prelude::*;

use crate::commands::RunOptions;
use crate::output::atomic::write_atomically;
use crate::output::text;
use crate::paper::{self, Comparison};
use crate::plot::bars::{Bar, BarFigure};
use crate::plot::chart::{Chart, ChartFigure, Marker, Series, Shape};
use crate::plot::flight::{event_shape, sample_at};
use crate::plot::{self, style, Figure, Format};
use crate::rocket_file;

/// DP values along Figs. 3 and 4 by default: 0 to 7 atm in steps of 0.1 atm.
pub const DEFAULT_DP_POINTS: usize = 71;

/// Sampling of the time series of Figs. 5-10 unless `--output-interval` is given, s
/// (events are recorded as well, at their exact times).
pub const FIGURE_SAMPLE_INTERVAL_S: f64 = 0.002;

/// The check valve's DP of Figs. 5-10: Table 1's value (the paper does not state theirs), Pa.
pub const TIME_FIGURES_DP_PA: f64 = 3.75 * ATM;

/// Size of every figure but the Table 1 chart, px.
const FIGURE_SIZE: (u32, u32) = (1000, 680);

/// The Table 1 rocket with these values changed (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variant {
    /// P_i1 = P_i2, absolute, Pa.
    pub pressure_pa: f64,
    /// Ψ_w1, m³.
    pub water1_m3: f64,
    /// Ψ_w2, m³.
    pub water2_m3: f64,
    /// The check valve's DP, Pa.
    pub dp_pa: f64,
}

impl Variant {
    /// `base` (a two-stage rocket) with this variant's pressures, water and DP.
    ///
    /// # Errors
    /// `base` does not have two stages, or the values fail validation.
    pub fn rocket(&self, base: &Rocket) -> Result<Rocket> {
        let mut specs: Vec<StageSpec> = base.stages().iter().map(|s| s.spec().clone()).collect();
        let [lower, upper] = specs.as_mut_slice() else {
            bail!("the paper's figures need a two-stage rocket");
        };
        lower.pressure = self.pressure_pa;
        lower.water_volume = self.water1_m3;
        upper.pressure = self.pressure_pa;
        upper.water_volume = self.water2_m3;
        Rocket::from_specs(base.name(), specs, &[self.dp_pa])
            .with_context(|| format!("building the rocket for {self:?}"))
    }
}

/// One curve of a figure: its legend entry and the rocket it flies.
#[derive(Debug, Clone, PartialEq)]
struct Curve {
    label: String,
    variant: Variant,
}

/// Figs. 5-7 (`by_pressure`) or 8-10: one set of three flights, three figures.
#[derive(Debug, Clone, PartialEq)]
struct TimeStudy {
    /// The numbers of the height, velocity and acceleration figures.
    numbers: [u8; 3],
    /// What varies: `pressure` or `water`.
    by: &'static str,
    /// "launch pressure" or "first-stage water".
    varies: &'static str,
    /// The conditions, for the notes.
    conditions: String,
    curves: Vec<Curve>,
}

/// Fig. 3 or 4: apogee against DP for three curves.
#[derive(Debug, Clone, PartialEq)]
struct DpStudy {
    number: u8,
    by: &'static str,
    varies: &'static str,
    conditions: String,
    curves: Vec<Curve>,
}

fn litres(m3: f64) -> String {
    format!("{} L", trim(m3 * 1000.0))
}

/// A number with as few decimals as it needs (up to 3).
fn trim(v: f64) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn atm(pa: f64) -> String {
    format!("{} atm", trim(pa / ATM))
}

fn dp_studies() -> [DpStudy; 2] {
    let (w1, w2) = (0.0008, 0.0001);
    [
        DpStudy {
            number: 3,
            by: "pressure",
            varies: "launch pressure",
            conditions: format!("Ψw1 = {}, Ψw2 = {}", litres(w1), litres(w2)),
            curves: [6.0, 7.0, 8.0]
                .iter()
                .map(|&p| Curve {
                    label: format!("P = {p} atm"),
                    variant: Variant {
                        pressure_pa: p * ATM,
                        water1_m3: w1,
                        water2_m3: w2,
                        dp_pa: 0.0,
                    },
                })
                .collect(),
        },
        DpStudy {
            number: 4,
            by: "water",
            varies: "first-stage water",
            conditions: format!("P = 8 atm, Ψw2 = {}", litres(w2)),
            curves: [0.0004, 0.0006, 0.0008]
                .iter()
                .map(|&w| Curve {
                    label: format!("Ψw1 = {}", litres(w)),
                    variant: Variant {
                        pressure_pa: 8.0 * ATM,
                        water1_m3: w,
                        water2_m3: w2,
                        dp_pa: 0.0,
                    },
                })
                .collect(),
        },
    ]
}

fn time_studies() -> [TimeStudy; 2] {
    let dp = TIME_FIGURES_DP_PA;
    [
        TimeStudy {
            numbers: [5, 6, 7],
            by: "pressure",
            varies: "launch pressure",
            conditions: "Ψw1 = 0.8 L, Ψw2 = 0.1 L".into(),
            curves: [6.0, 7.0, 8.0]
                .iter()
                .map(|&p| Curve {
                    label: format!("P = {p} atm"),
                    variant: Variant {
                        pressure_pa: p * ATM,
                        water1_m3: 0.0008,
                        water2_m3: 0.0001,
                        dp_pa: dp,
                    },
                })
                .collect(),
        },
        TimeStudy {
            numbers: [8, 9, 10],
            by: "water",
            varies: "first-stage water",
            conditions: "P = 8 atm, Ψw1 + Ψw2 = 0.9 L".into(),
            curves: [0.0005, 0.00065, 0.0008]
                .iter()
                .map(|&w| Curve {
                    label: format!("Ψw1 = {}, Ψw2 = {}", litres(w), litres(0.0009 - w)),
                    variant: Variant {
                        pressure_pa: 8.0 * ATM,
                        water1_m3: w,
                        water2_m3: 0.0009 - w,
                        dp_pa: dp,
                    },
                })
                .collect(),
        },
    ]
}

/// The DP values of a sweep: `points` values from 0 to `max_pa`, Pa.
fn dp_grid(max_pa: f64, points: usize) -> Vec<f64> {
    let last = (points - 1) as f64;
    (0..points).map(|i| max_pa * i as f64 / last).collect()
}

/// Flies every rocket and keeps its summary, in parallel, ticking `progress` per flight.
///
/// # Errors
/// The first flight that fails.
fn fly_summaries(
    rockets: &[Rocket],
    env: &Environment,
    settings: &SimulationSettings,
    progress: &ProgressBar,
) -> Result<Vec<FlightSummary>> {
    rockets
        .par_iter()
        .map(|r| {
            let s = hydrostage::simulate_summary(r, env, settings);
            progress.inc(1);
            Ok(s?)
        })
        .collect()
}

/// Flies every rocket and keeps its whole record, in parallel.
///
/// # Errors
/// The first flight that fails.
fn fly_records(
    rockets: &[Rocket],
    env: &Environment,
    settings: &SimulationSettings,
    progress: &ProgressBar,
) -> Result<Vec<Flight>> {
    rockets
        .par_iter()
        .map(|r| {
            let f = hydrostage::simulate(r, env, settings);
            progress.inc(1);
            Ok(f?)
        })
        .collect()
}

/// A progress bar on stderr when it is a terminal; a hidden one otherwise.
fn progress_bar(total: u64) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total);
    if let Ok(style) =
        ProgressStyle::with_template("{msg} [{bar:32}] {pos}/{len} flights, {elapsed} ({eta} left)")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message("paper figures");
    bar
}

/// What one DP sweep gave: for each curve, one summary per DP.
struct DpResult<'a> {
    study: &'a DpStudy,
    dps: Vec<f64>,
    summaries: Vec<Vec<FlightSummary>>,
}

/// What one set of time series gave: one flight per curve.
struct TimeResult<'a> {
    study: &'a TimeStudy,
    flights: Vec<Flight>,
}

/// Runs the command.
///
/// # Errors
/// Fewer than 2 DP points, invalid overrides, a failed flight, or a file that cannot be
/// written.
pub fn run(
    out: &Path,
    dp_points: usize,
    options: &RunOptions,
    stdout: &mut dyn Write,
) -> Result<()> {
    if dp_points < 2 {
        bail!("--dp-points must be at least 2 (got {dp_points})");
    }
    let mut loaded = rocket_file::builtin_table1();
    options.apply(&mut loaded);
    let env = loaded.environment;
    let settings = loaded.settings.validated()?;
    // Before any flight: a folder we cannot create is found at once.
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut record_settings = settings;
    if options.output_interval.is_none() {
        record_settings.output_interval = Some(FIGURE_SAMPLE_INTERVAL_S);
    }
    let base = &loaded.rocket;

    let dp_studies = dp_studies();
    let time_studies = time_studies();
    // One DP axis for both figures: up to the highest pressure less ambient, the last DP
    // at which the stages can still separate.
    let max_pressure = dp_studies
        .iter()
        .flat_map(|s| s.curves.iter().map(|c| c.variant.pressure_pa))
        .fold(0.0, f64::max);
    let dps = dp_grid(max_pressure - env.ambient_pressure, dp_points);

    let mut summary_rockets = vec![base.clone()];
    for study in &dp_studies {
        for curve in &study.curves {
            for &dp in &dps {
                summary_rockets.push(
                    Variant {
                        dp_pa: dp,
                        ..curve.variant
                    }
                    .rocket(base)?,
                );
            }
        }
    }
    let record_rockets = time_studies
        .iter()
        .flat_map(|s| s.curves.iter().map(|c| c.variant.rocket(base)))
        .collect::<Result<Vec<_>>>()?;

    let progress = progress_bar((summary_rockets.len() + record_rockets.len()) as u64);
    let summaries = fly_summaries(&summary_rockets, &env, &settings, &progress);
    let records = summaries
        .as_ref()
        .ok()
        .map(|_| fly_records(&record_rockets, &env, &record_settings, &progress));
    progress.finish_and_clear();
    let mut summaries = summaries?.into_iter();
    let mut records = records.transpose()?.unwrap_or_default().into_iter();

    let table1 = summaries.next().context("no Table 1 flight")?;
    let comparison = paper::compare(table1.apogee_m);
    let dp_results: Vec<DpResult> = dp_studies
        .iter()
        .map(|study| DpResult {
            study,
            dps: dps.clone(),
            summaries: study
                .curves
                .iter()
                .map(|_| summaries.by_ref().take(dps.len()).collect())
                .collect(),
        })
        .collect();
    let time_results: Vec<TimeResult> = time_studies
        .iter()
        .map(|study| TimeResult {
            study,
            flights: records.by_ref().take(study.curves.len()).collect(),
        })
        .collect();

    let how = format!(
        "model {}, integrator {}, {}",
        settings.model.as_str(),
        settings.integrator.as_str(),
        text::integration(&settings)
    );
    let mut files = Vec::new();
    let mut lines = Vec::new();

    let stem = "table1";
    write_csv(out, stem, &mut files, |w| table1_csv(&comparison, w))?;
    write_figure(out, stem, &table1_figure(&comparison, &how), &mut files)?;
    lines.push(format!(
        "{stem}.csv .svg .png: Table 1, measured {:.2} ± {:.2} m, paper {:.2} m, hydrostage \
         {:.2} m ({:+.2} % vs the paper)",
        comparison.measured_apogee_m,
        comparison.measured_spread_m,
        comparison.paper_apogee_m,
        comparison.hydrostage_apogee_m,
        comparison.gap_to_paper_percent
    ));

    for r in &dp_results {
        let stem = dp_stem(r.study);
        write_csv(out, &stem, &mut files, |w| dp_csv(r, w))?;
        write_figure(out, &stem, &dp_figure(r, &how), &mut files)?;
        let best: Vec<String> = r
            .study
            .curves
            .iter()
            .zip(&r.summaries)
            .map(|(c, s)| {
                let top = s
                    .iter()
                    .zip(&r.dps)
                    .filter(|(s, _)| s.separation().is_some())
                    .max_by(|a, b| a.0.apogee_m.total_cmp(&b.0.apogee_m));
                match top {
                    Some((s, dp)) => format!("{} {:.1} m at {}", c.label, s.apogee_m, atm(*dp)),
                    None => format!("{} never separates", c.label),
                }
            })
            .collect();
        lines.push(format!(
            "{stem}.csv .svg .png: Fig. {}, apogee vs DP ({} DP values, 0 to {}); highest: {}",
            r.study.number,
            r.dps.len(),
            atm(r.dps.last().copied().unwrap_or(0.0)),
            best.join("; ")
        ));
    }

    for r in &time_results {
        for (q, number) in QUANTITIES.iter().zip(r.study.numbers) {
            let stem = time_stem(number, q, r.study);
            write_csv(out, &stem, &mut files, |w| time_csv(r, q, w))?;
            write_figure(out, &stem, &time_figure(r, q, number, &how), &mut files)?;
            let peaks: Vec<String> = r
                .study
                .curves
                .iter()
                .zip(&r.flights)
                .map(|(c, f)| format!("{} {:.1}", c.label, (q.peak)(&f.summary)))
                .collect();
            lines.push(format!(
                "{stem}.csv .svg .png: Fig. {number}, {} vs t; max {} ({}): {}",
                q.name,
                q.name,
                q.unit,
                peaks.join(", ")
            ));
        }
    }

    writeln!(
        stdout,
        "wrote {} files to {} ({how}; {} flights)",
        files.len(),
        out.display(),
        summary_rockets.len() + record_rockets.len()
    )?;
    for line in lines {
        writeln!(stdout, "  {line}")?;
    }
    writeln!(
        stdout,
        "Figs. 5-10 use DP = 3.75 atm (Table 1; the paper does not state their DP)."
    )?;
    Ok(())
}

/// Writes `DIR/STEM.csv` with `fill`, atomically.
fn write_csv(
    dir: &Path,
    stem: &str,
    files: &mut Vec<PathBuf>,
    fill: impl FnOnce(&mut csv::Writer<&mut dyn Write>) -> Result<()>,
) -> Result<()> {
    let path = dir.join(format!("{stem}.csv"));
    write_atomically(&path, |w| {
        let mut writer = csv::Writer::from_writer(w);
        fill(&mut writer)?;
        writer.flush()?;
        Ok(())
    })
    .with_context(|| format!("writing {}", path.display()))?;
    files.push(path);
    Ok(())
}

/// Writes `DIR/STEM.svg` and `DIR/STEM.png`, each atomically.
fn write_figure(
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

fn number(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| v.to_string())
}

fn table1_csv(c: &Comparison, w: &mut csv::Writer<&mut dyn Write>) -> Result<()> {
    w.write_record([
        "source",
        "apogee_m",
        "spread_m",
        "gap_to_paper_percent",
        "error_vs_measured_min_percent",
        "error_vs_measured_max_percent",
    ])?;
    w.write_record([
        "measured".to_string(),
        c.measured_apogee_m.to_string(),
        c.measured_spread_m.to_string(),
        String::new(),
        String::new(),
        String::new(),
    ])?;
    w.write_record([
        "paper".to_string(),
        c.paper_apogee_m.to_string(),
        String::new(),
        "0".to_string(),
        c.paper_error_percent[0].to_string(),
        c.paper_error_percent[1].to_string(),
    ])?;
    w.write_record([
        "hydrostage".to_string(),
        c.hydrostage_apogee_m.to_string(),
        String::new(),
        c.gap_to_paper_percent.to_string(),
        c.hydrostage_error_percent[0].to_string(),
        c.hydrostage_error_percent[1].to_string(),
    ])?;
    Ok(())
}

fn table1_figure(c: &Comparison, how: &str) -> BarFigure {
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

fn dp_stem(s: &DpStudy) -> String {
    format!("fig{}-apogee-vs-dp-by-{}", s.number, s.by)
}

const DP_HEADER: [&str; 11] = [
    "pressure_pa",
    "pressure_atm",
    "water1_m3",
    "water2_m3",
    "dp_pa",
    "dp_atm",
    "separated",
    "apogee_m",
    "apogee_time_s",
    "separation_time_s",
    "separation_height_m",
];

fn dp_csv(r: &DpResult, w: &mut csv::Writer<&mut dyn Write>) -> Result<()> {
    w.write_record(DP_HEADER)?;
    for (curve, summaries) in r.study.curves.iter().zip(&r.summaries) {
        for (s, &dp) in summaries.iter().zip(&r.dps) {
            let v = &curve.variant;
            let sep = s.separation();
            w.write_record([
                v.pressure_pa.to_string(),
                (v.pressure_pa / ATM).to_string(),
                v.water1_m3.to_string(),
                v.water2_m3.to_string(),
                dp.to_string(),
                (dp / ATM).to_string(),
                sep.is_some().to_string(),
                s.apogee_m.to_string(),
                s.apogee_time_s.to_string(),
                number(sep.map(|p| p.time_s)),
                number(sep.map(|p| p.height_m)),
            ])?;
        }
    }
    Ok(())
}

fn dp_figure(r: &DpResult, how: &str) -> ChartFigure {
    let mut any_unseparated = false;
    let series = r
        .study
        .curves
        .iter()
        .zip(&r.summaries)
        .enumerate()
        .map(|(i, (c, summaries))| {
            let mut points = Vec::new();
            let mut markers = Vec::new();
            for (s, &dp) in summaries.iter().zip(&r.dps) {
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

/// What a time figure shows.
struct Quantity {
    /// In titles and file names: `height`.
    name: &'static str,
    /// The axis description.
    axis: &'static str,
    /// The CSV column.
    column: &'static str,
    unit: &'static str,
    value: fn(&hydrostage::flight::Sample) -> f64,
    peak: fn(&FlightSummary) -> f64,
    /// Whether the figure shows only the powered part of the flight.
    zoom_to_thrust: bool,
    /// Where the legend covers no line.
    legend: SeriesLabelPosition,
}

const QUANTITIES: [Quantity; 3] = [
    Quantity {
        name: "height",
        axis: "height S (m)",
        column: "height_m",
        unit: "m",
        value: |s| s.height_m,
        peak: |s| s.apogee_m,
        legend: SeriesLabelPosition::LowerMiddle,
        zoom_to_thrust: false,
    },
    Quantity {
        name: "velocity",
        axis: "velocity V (m/s)",
        column: "velocity_m_s",
        unit: "m/s",
        value: |s| s.velocity_m_s,
        peak: |s| s.max_velocity_m_s,
        legend: SeriesLabelPosition::UpperRight,
        zoom_to_thrust: false,
    },
    Quantity {
        name: "acceleration",
        axis: "acceleration dV/dt (m/s²)",
        column: "acceleration_m_s2",
        unit: "m/s²",
        value: |s| s.acceleration_m_s2,
        peak: |s| s.max_acceleration_m_s2,
        legend: SeriesLabelPosition::UpperRight,
        zoom_to_thrust: true,
    },
];

fn time_stem(number: u8, q: &Quantity, s: &TimeStudy) -> String {
    format!("fig{number}-{}-by-{}", q.name, s.by)
}

/// The main branch (the second stage, and the stack before separation).
fn main_branch(f: &Flight) -> Option<&BranchRecord> {
    f.record.branches.first()
}

fn time_csv(r: &TimeResult, q: &Quantity, w: &mut csv::Writer<&mut dyn Write>) -> Result<()> {
    w.write_record([
        "pressure_pa",
        "pressure_atm",
        "water1_m3",
        "water2_m3",
        "dp_pa",
        "time_s",
        q.column,
    ])?;
    for (curve, flight) in r.study.curves.iter().zip(&r.flights) {
        let v = &curve.variant;
        let fixed = [
            v.pressure_pa.to_string(),
            (v.pressure_pa / ATM).to_string(),
            v.water1_m3.to_string(),
            v.water2_m3.to_string(),
            v.dp_pa.to_string(),
        ];
        for s in main_branch(flight).map_or(&[][..], |b| b.samples()) {
            let mut row = fixed.to_vec();
            row.push(s.time_s.to_string());
            row.push((q.value)(s).to_string());
            w.write_record(&row)?;
        }
    }
    Ok(())
}

/// The events marked on the time figures (of the main branch: the separation, the second
/// stage's burnout, the apogee).
const MARKED: [EventKind; 3] = [
    EventKind::Separation,
    EventKind::AirDepleted,
    EventKind::Apogee,
];

fn time_figure(r: &TimeResult, q: &Quantity, number: u8, how: &str) -> ChartFigure {
    let series = r
        .study
        .curves
        .iter()
        .zip(&r.flights)
        .enumerate()
        .map(|(i, (c, f))| {
            let branch = main_branch(f);
            let points = branch.map_or_else(Vec::new, |b| {
                b.samples()
                    .iter()
                    .map(|s| (s.time_s, (q.value)(s)))
                    .collect()
            });
            let markers = f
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
            .flights
            .iter()
            .filter_map(|f| f.summary.burnout.map(|b| b.time_s))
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dp_grid_runs_from_zero_to_the_last_separating_dp() {
        let g = dp_grid(7.0 * ATM, 71);
        assert_eq!(g.len(), 71);
        assert_eq!(g[0], 0.0);
        assert_eq!(g[70], 7.0 * ATM);
        assert!((g[10] - ATM).abs() < 1e-6);
    }

    #[test]
    fn variants_change_pressure_water_and_dp_only() {
        let base = Rocket::chang_weng_table1();
        let v = Variant {
            pressure_pa: 6.0 * ATM,
            water1_m3: 0.0005,
            water2_m3: 0.0004,
            dp_pa: 1.0 * ATM,
        };
        let r = v.rocket(&base).unwrap();
        assert_eq!(r.stages()[0].pressure(), 607_950.0);
        assert_eq!(r.stages()[1].pressure(), 607_950.0);
        assert_eq!(r.stages()[0].water_volume(), 0.0005);
        assert_eq!(r.stages()[1].water_volume(), 0.0004);
        assert_eq!(r.valves()[0].pressure_difference(), ATM);
        assert_eq!(r.stages()[0].nozzle_area(), base.stages()[0].nozzle_area());
        assert_eq!(r.stages()[1].dry_mass(), base.stages()[1].dry_mass());
    }

    #[test]
    fn the_studies_are_the_papers() {
        let [f3, f4] = dp_studies();
        let p: Vec<f64> = f3
            .curves
            .iter()
            .map(|c| c.variant.pressure_pa / ATM)
            .collect();
        assert_eq!(p, [6.0, 7.0, 8.0]);
        let w: Vec<f64> = f4.curves.iter().map(|c| c.variant.water1_m3).collect();
        assert_eq!(w, [0.0004, 0.0006, 0.0008]);
        let [a, b] = time_studies();
        assert!(a.curves.iter().all(|c| c.variant.dp_pa == 3.75 * ATM));
        for c in &b.curves {
            assert!((c.variant.water1_m3 + c.variant.water2_m3 - 0.0009).abs() < 1e-12);
            assert_eq!(c.variant.pressure_pa, 8.0 * ATM);
        }
    }
}
