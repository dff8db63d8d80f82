//! `hydrostage thrust [ROCKET.toml] [--stage N]`: the static test of one stage.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use hydrostage::studies::thrust::{thrust_test, ThrustTest};
use hydrostage::ModelKind;
use serde_json::json;

use super::{load_or_builtin, Format, RunOptions};
use crate::output::atomic::write_atomically;
use crate::plot::{
    self,
    chart::{Chart, ChartFigure, Series},
    style,
};

/// Fire one stage held on a test stand (nozzle down, not moving) and report its thrust.
#[derive(Debug, Args)]
pub struct ThrustArgs {
    /// Rocket file (TOML); without one, the paper's Table 1 rocket.
    pub rocket: Option<PathBuf>,
    /// The stage to fire, numbered from 1 at the bottom.
    #[arg(long, default_value_t = 1)]
    pub stage: usize,
    /// The thrust that starts and ends the burn, N.
    #[arg(long, value_name = "NEWTONS", default_value_t = 5.0)]
    pub threshold: f64,
    /// How to print the figures on stdout.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    /// Write the thrust curve (`time_s`, `thrust_n`) to this CSV file.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Plot the thrust curve to this file: `.svg` or `.png`.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub run: RunOptions,
}

/// Runs the command.
///
/// # Errors
/// A bad rocket file or stage, settings that fail validation, a failed test, or an output
/// file that cannot be written.
pub fn run(args: &ThrustArgs, stdout: &mut dyn Write) -> Result<()> {
    crate::output::atomic::refuse_inputs(
        &[
            ("--csv", args.csv.as_deref()),
            ("--plot", args.plot.as_deref()),
        ],
        &[args.rocket.as_deref()],
    )?;
    if let Some(path) = &args.plot {
        plot::Format::from_path(path)?;
    }
    let mut loaded = load_or_builtin(args.rocket.as_ref())?;
    // The refined model unless --model says otherwise: the paper's model has no nozzle
    // losses, no compressible air phase and counts no gas, which a thrust curve shows.
    let model_given = args.run.model.is_some();
    loaded.settings.model = ModelKind::Refined;
    args.run.apply(&mut loaded);
    let test = thrust_test(
        &loaded.rocket,
        args.stage,
        &loaded.environment,
        &loaded.settings,
        args.threshold,
    )?;
    if let Some(path) = &args.csv {
        write_atomically(path, |w| {
            writeln!(w, "time_s,thrust_n")?;
            for (t, f) in test.time_s.iter().zip(&test.thrust_n) {
                writeln!(w, "{t},{f}")?;
            }
            Ok(())
        })
        .with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(path) = &args.plot {
        let figure = ChartFigure {
            title: format!(
                "{}: stage {} on the test stand",
                loaded.rocket.name(),
                test.stage
            ),
            notes: vec![format!(
                "model {}, integrator {}; impulse {:.2} N s, burn {:.3} s, 20 ms peak {:.1} N",
                loaded.settings.model.as_str(),
                loaded.settings.integrator.as_str(),
                test.metrics.impulse_n_s,
                test.metrics.burn_time_s,
                test.metrics.peak_thrust_20ms_n
            )],
            chart: Chart::new(
                "time t (s)",
                "thrust (N)",
                vec![Series {
                    name: "predicted".into(),
                    colour: style::colour(0),
                    points: test
                        .time_s
                        .iter()
                        .copied()
                        .zip(test.thrust_n.iter().copied())
                        .collect(),
                    markers: Vec::new(),
                }],
            ),
            size: (1000, 600),
        };
        plot::save(&figure, path).with_context(|| format!("writing {}", path.display()))?;
    }
    let model_note = if model_given {
        String::new()
    } else {
        " (the thrust command's default; --model chang-weng for the paper's)".to_string()
    };
    match args.format {
        Format::Json => {
            serde_json::to_writer_pretty(&mut *stdout, &figures(&test, &loaded.settings))?;
            writeln!(stdout)?;
        }
        Format::Text => {
            let m = &test.metrics;
            writeln!(
                stdout,
                "{}: stage {} on the test stand\nmodel {}{model_note}, integrator {}\n",
                loaded.rocket.name(),
                test.stage,
                loaded.settings.model.as_str(),
                loaded.settings.integrator.as_str()
            )?;
            writeln!(stdout, "  impulse            {:.3} N s", m.impulse_n_s)?;
            writeln!(
                stdout,
                "  burn time          {:.4} s (thrust above {} N)",
                m.burn_time_s, m.threshold_n
            )?;
            if let Some(w) = test.water_phase_s {
                writeln!(stdout, "  water phase        {w:.4} s")?;
            }
            if let Some(a) = test.air_phase_s {
                writeln!(stdout, "  air phase          {a:.4} s")?;
            }
            writeln!(stdout, "  peak thrust        {:.2} N", m.peak_thrust_n)?;
            writeln!(stdout, "  peak over 20 ms    {:.2} N", m.peak_thrust_20ms_n)?;
            writeln!(stdout, "  mean thrust        {:.2} N", m.mean_thrust_n)?;
            if let Some(isp) = test.specific_impulse_s {
                writeln!(
                    stdout,
                    "  specific impulse   {isp:.2} s (impulse per weight of its {:.0} g of water)",
                    test.water_mass_kg * 1000.0
                )?;
            }
            for w in &test.flight.summary.warnings {
                writeln!(stdout, "warning: {}", w.message)?;
            }
        }
    }
    Ok(())
}

/// The figures as JSON: the keys, SI in their names.
fn figures(test: &ThrustTest, settings: &hydrostage::SimulationSettings) -> serde_json::Value {
    let m = &test.metrics;
    json!({
        "stage": test.stage,
        "model": settings.model.as_str(),
        "integrator": settings.integrator.as_str(),
        "threshold_n": m.threshold_n,
        "impulse_n_s": m.impulse_n_s,
        "burn_time_s": m.burn_time_s,
        "water_phase_s": test.water_phase_s,
        "air_phase_s": test.air_phase_s,
        "peak_thrust_n": m.peak_thrust_n,
        "peak_thrust_20ms_n": m.peak_thrust_20ms_n,
        "mean_thrust_n": m.mean_thrust_n,
        "water_mass_kg": test.water_mass_kg,
        "specific_impulse_s": test.specific_impulse_s,
        "warnings": test.flight.summary.warnings.iter().map(|w| &w.message).collect::<Vec<_>>(),
    })
}
