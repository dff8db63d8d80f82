//! `hydrostage paper figures --out DIR`: Table 1 and the paper's parameter studies
//! (Figs. 3-10), each as SVG, PNG and CSV (docs/models/chang-weng.md, "The paper's validation
//! case and parameter studies").
//!
//! The studies are defined in [`definitions`](super::definitions) and flown through the
//! library's [`sweep_with`]: Figs. 3-4 as a grid of curves × DP that keeps each flight's
//! summary ([`Scenario::simulate_summary`], as [`studies::sweep()`] does), Figs. 5-10 as one
//! point per curve that keeps the whole flight ([`Scenario::simulate`]), since their
//! figures and CSVs are the time series. The CSVs are written by [`csv`](super::csv), the
//! charts drawn by [`charts`](super::charts).

use std::io::{IsTerminal, Write};
use std::path::Path;

use anyhow::{bail, Context, Result};
use hydrostage::flight::BranchRecord;
use hydrostage::studies::{self, sweep_with, Axis, ParamPath, Scenario, Sweep, SweepResult};
use hydrostage::{Flight, FlightSummary, SimulationError};
use indicatif::{ProgressBar, ProgressStyle};

use super::charts::{dp_figure, table1_figure, time_figure, write_figure};
use super::csv::{dp_csv, table1_csv, time_csv, write_csv};
use super::definitions::{
    atm, dp_grid, dp_studies, time_studies, DpStudy, Inputs, TimeStudy, DP,
    FIGURE_SAMPLE_INTERVAL_S, QUANTITIES,
};
use crate::commands::RunOptions;
use crate::output::text;
use crate::paper;
use crate::rocket_file;

/// One flight of a DP curve.
pub struct DpPoint {
    /// What it flew with.
    pub inputs: Inputs,
    /// What it gave.
    pub summary: FlightSummary,
}

/// One curve of Fig. 3 or 4: a flight per DP, in DP order.
pub struct DpCurve {
    /// The legend entry.
    pub label: String,
    /// The flights.
    pub points: Vec<DpPoint>,
}

/// What one DP study gave.
pub struct DpResult<'a> {
    /// The study.
    pub study: &'a DpStudy,
    /// The DP values along every curve, Pa.
    pub dps: Vec<f64>,
    /// The curves, in the study's order.
    pub curves: Vec<DpCurve>,
}

/// One curve of Figs. 5-10: a whole flight.
pub struct TimeCurve {
    /// The legend entry.
    pub label: String,
    /// What it flew with.
    pub inputs: Inputs,
    /// The flight, with its time series.
    pub flight: Flight,
}

impl TimeCurve {
    /// The main branch (the second stage, and the stack before separation).
    pub fn main_branch(&self) -> Option<&BranchRecord> {
        self.flight.record.branches.first()
    }
}

/// What one set of time series gave: one flight per curve.
pub struct TimeResult<'a> {
    /// The study.
    pub study: &'a TimeStudy,
    /// The curves, in the study's order.
    pub curves: Vec<TimeCurve>,
}

/// A study ready to fly: its base scenario and its sweep.
struct Run<'a, S> {
    study: &'a S,
    base: Scenario,
    sweep: Sweep,
}

impl<S> Run<'_, S> {
    /// Flies every point of the sweep with `eval` (calling `tick` once per flight) and
    /// pairs each result with the flight's inputs, in the sweep's order.
    ///
    /// # Errors
    /// The first point whose flight failed (or whose values the rocket refused), named by
    /// `what` and the point's values.
    fn fly<T: Send>(
        &self,
        what: &str,
        eval: impl Fn(&Scenario) -> Result<T, SimulationError> + Sync,
        tick: &studies::Progress<'_>,
    ) -> Result<Vec<(Inputs, T)>> {
        let paths: Vec<ParamPath> = self
            .sweep
            .axes()
            .iter()
            .flat_map(|a| a.variable().paths())
            .collect();
        let SweepResult { columns, rows, .. } = sweep_with(&self.base, &self.sweep, eval, tick);
        rows.into_iter()
            .map(|row| {
                let inputs = Inputs::at(&self.base, &paths, &row.values)?;
                let outcome = row.outcome.with_context(|| {
                    let at: Vec<String> = columns
                        .iter()
                        .zip(&row.values)
                        .map(|(c, v)| format!("{c} = {v}"))
                        .collect();
                    format!("{what} at {}", at.join(", "))
                })?;
                Ok((inputs, outcome))
            })
            .collect()
    }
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

/// Every flight of the command.
struct Flown<'a> {
    table1: FlightSummary,
    dp: Vec<DpResult<'a>>,
    time: Vec<TimeResult<'a>>,
}

/// Flies Table 1, then the DP studies, then the time studies (only if the summaries all
/// flew), calling `tick` once per flight.
///
/// # Errors
/// The first flight that fails.
fn fly<'a>(
    table1: &Scenario,
    dps: &[f64],
    dp_runs: &[Run<'a, DpStudy>],
    time_runs: &[Run<'a, TimeStudy>],
    tick: &studies::Progress<'_>,
) -> Result<Flown<'a>> {
    let summary = table1.simulate_summary()?;
    // Table 1's flight moves the bar as each flight of the sweeps does.
    tick(1, 1);
    let mut dp = Vec::new();
    for run in dp_runs {
        let what = format!("Fig. {}", run.study.number);
        let mut flown = run
            .fly(&what, Scenario::simulate_summary, tick)?
            .into_iter();
        let curves = run
            .study
            .curves
            .labels
            .iter()
            .map(|label| DpCurve {
                label: label.clone(),
                points: flown
                    .by_ref()
                    .take(dps.len())
                    .map(|(inputs, summary)| DpPoint { inputs, summary })
                    .collect(),
            })
            .collect();
        dp.push(DpResult {
            study: run.study,
            dps: dps.to_vec(),
            curves,
        });
    }
    let mut time = Vec::new();
    for run in time_runs {
        let [a, _, c] = run.study.numbers;
        let what = format!("Figs. {a}-{c}");
        let curves = run
            .study
            .curves
            .labels
            .iter()
            .zip(run.fly(&what, Scenario::simulate, tick)?)
            .map(|(label, (inputs, flight))| TimeCurve {
                label: label.clone(),
                inputs,
                flight,
            })
            .collect();
        time.push(TimeResult {
            study: run.study,
            curves,
        });
    }
    Ok(Flown {
        table1: summary,
        dp,
        time,
    })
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
    let table1 = Scenario::new(loaded.rocket, env, settings);
    let mut recorded = table1.clone();
    if options.output_interval.is_none() {
        recorded.settings.output_interval = Some(FIGURE_SAMPLE_INTERVAL_S);
    }

    let dp_studies = dp_studies()?;
    let time_studies = time_studies()?;
    let dp_bases = dp_studies
        .iter()
        .map(|s| s.base(&table1))
        .collect::<Result<Vec<_>>>()?;
    // One DP axis for both figures: up to the highest pressure less ambient, the last DP
    // at which the stages can still separate.
    let mut max_pressure: f64 = 0.0;
    for (study, base) in dp_studies.iter().zip(&dp_bases) {
        for inputs in study.curves.inputs(base)? {
            max_pressure = max_pressure.max(inputs.pressure_pa);
        }
    }
    let dps = dp_grid(max_pressure - env.ambient_pressure, dp_points);
    let dp_axis = Axis::list(DP, dps.clone())?;
    let dp_runs: Vec<Run<DpStudy>> = dp_studies
        .iter()
        .zip(dp_bases)
        .map(|(study, base)| Run {
            study,
            base,
            sweep: study.sweep(&dp_axis),
        })
        .collect();
    let time_runs = time_studies
        .iter()
        .map(|study| {
            Ok(Run {
                study,
                base: study.base(&recorded)?,
                sweep: study.sweep(),
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let flights = 1
        + dp_runs.iter().map(|r| r.sweep.len()).sum::<usize>()
        + time_runs.iter().map(|r| r.sweep.len()).sum::<usize>();

    let progress = progress_bar(flights as u64);
    let tick = |_: usize, _: usize| progress.inc(1);
    let flown = fly(&table1, &dps, &dp_runs, &time_runs, &tick);
    progress.finish_and_clear();
    let flown = flown?;

    let comparison = paper::compare(flown.table1.apogee_m);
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

    for r in &flown.dp {
        let stem = r.study.stem();
        write_csv(out, &stem, &mut files, |w| dp_csv(r, w))?;
        write_figure(out, &stem, &dp_figure(r, &how), &mut files)?;
        let best: Vec<String> = r
            .curves
            .iter()
            .map(|c| {
                let top = c
                    .points
                    .iter()
                    .filter(|p| p.summary.separation().is_some())
                    .max_by(|a, b| a.summary.apogee_m.total_cmp(&b.summary.apogee_m));
                match top {
                    Some(p) => format!(
                        "{} {:.1} m at {}",
                        c.label,
                        p.summary.apogee_m,
                        atm(p.inputs.dp_pa)
                    ),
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

    for r in &flown.time {
        for (q, number) in QUANTITIES.iter().zip(r.study.numbers) {
            let stem = r.study.stem(number, q);
            write_csv(out, &stem, &mut files, |w| time_csv(r, q, w))?;
            write_figure(out, &stem, &time_figure(r, q, number, &how), &mut files)?;
            let peaks: Vec<String> = r
                .curves
                .iter()
                .map(|c| format!("{} {:.1}", c.label, (q.peak)(&c.flight.summary)))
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
        "wrote {} files to {} ({how}; {flights} flights)",
        files.len(),
        out.display(),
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
