//! `hydrostage simulate [ROCKET.toml]`.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;

use super::{load_or_builtin, Format, RunOptions};
use crate::json;
use crate::output::{atomic::write_atomically, csv, text};
use crate::paper;
use crate::plot::{self, flight::FlightPlot};

/// Fly one rocket and report it.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Rocket file (TOML); without one, the paper's Table 1 rocket.
    pub rocket: Option<PathBuf>,
    /// How to print the summary on stdout.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    /// Write the time series of every branch to this CSV file.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Write the whole flight (summary and every sample) to this JSON file.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Plot height, velocity and acceleration over time, every branch and its events, to
    /// this file: `.svg` or `.png`; for a flight that leaves the pad's vertical, also a side
    /// view (height against the distance over the ground) and a top view (the ground track).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub run: RunOptions,
}

/// Runs the command.
///
/// # Errors
/// A bad rocket file, settings that fail validation, a failed flight, or an output file
/// that cannot be written.
pub fn run(args: &SimulateArgs, stdout: &mut dyn Write) -> Result<()> {
    // An output over the rocket file would destroy the input: refused before anything runs.
    crate::output::atomic::refuse_inputs(
        &[
            ("--csv", args.csv.as_deref()),
            ("--json", args.json.as_deref()),
            ("--plot", args.plot.as_deref()),
        ],
        &[args.rocket.as_deref()],
    )?;
    // A plot file we cannot write in any case is refused before the flight.
    if let Some(path) = &args.plot {
        plot::Format::from_path(path)?;
    }
    let mut loaded = load_or_builtin(args.rocket.as_ref())?;
    args.run.apply(&mut loaded);
    let flight = hydrostage::simulate(&loaded.rocket, &loaded.environment, &loaded.settings)?;
    let comparison = paper::is_table1(&loaded.rocket, &loaded.environment)
        .then(|| paper::compare(flight.summary.apogee_m));
    if let Some(path) = &args.csv {
        write_atomically(path, |w| csv::write_record(&flight.record, w))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(path) = &args.json {
        write_atomically(path, |w| {
            serde_json::to_writer(
                &mut *w,
                &json::flight(&flight, &loaded.settings, comparison),
            )?;
            Ok(w.write_all(b"\n")?)
        })
        .with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(path) = &args.plot {
        let figure = FlightPlot {
            flight: &flight,
            title: flight.summary.rocket.clone(),
            notes: plot_notes(&flight.summary, &loaded.rocket, &loaded.settings),
        };
        plot::save(&figure, path)?;
    }
    match args.format {
        Format::Text => write!(
            stdout,
            "{}",
            text::summary(
                &flight.summary,
                &loaded.rocket,
                &loaded.settings,
                comparison.as_ref()
            )
        )?,
        Format::Json => {
            serde_json::to_writer_pretty(
                &mut *stdout,
                &json::summary(&flight.summary, &loaded.settings, comparison),
            )?;
            writeln!(stdout)?;
        }
    }
    Ok(())
}

/// The small print under a flight plot's title: how it was flown and what it came to.
fn plot_notes(
    s: &hydrostage::FlightSummary,
    rocket: &hydrostage::Rocket,
    settings: &hydrostage::SimulationSettings,
) -> Vec<String> {
    let mut first = format!(
        "model {}, integrator {}, {}; apogee {:.2} m at t = {:.2} s",
        settings.model.as_str(),
        settings.integrator.as_str(),
        text::integration(settings),
        s.apogee_m,
        s.apogee_time_s
    );
    match s.separation() {
        Some(sep) => first.push_str(&format!(
            ", separation at t = {:.3} s, {:.2} m",
            sep.time_s, sep.height_m
        )),
        None if rocket.stages().len() > 1 => first.push_str(", no separation"),
        None => {}
    }
    let mut notes = vec![first];
    if !s.warnings.is_empty() {
        let kinds: Vec<String> = s.warnings.iter().map(|w| format!("{:?}", w.kind)).collect();
        notes.push(format!("warnings: {}", kinds.join(", ")));
    }
    notes
}
