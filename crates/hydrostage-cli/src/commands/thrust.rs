//! `hydrostage thrust [ROCKET.toml] [--stage N]`: the static test of one stage.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use hydrostage::studies::thrust::{thrust_test, ThrustTest};
use hydrostage::ModelKind;
use hydrostage_config::eng::{eng_motor, EngOptions};
use hydrostage_config::thrust::{thrust_json, MeasuredThrust as Measured};

use super::records::{read_records, RecordOptions};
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
    /// How to print the figures on stdout.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    /// Write the thrust curve (`time_s`, `thrust_n`) to this CSV file.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Plot the thrust curve (and the measured ones over it) to this file: `.svg` or `.png`.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Write the thrust curve as a RASP `.eng` motor file (for OpenRocket): named from the
    /// rocket, the stage's outer diameter, the bottle's volume over its inner cross-section
    /// as its length, plugged, the water as propellant, thinned to within 0.1 % of the peak.
    #[arg(long, value_name = "FILE")]
    pub eng: Option<PathBuf>,
    /// Measured thrust records to put beside the prediction: the test-stand text format
    /// (`%` header lines, lbf columns) or a CSV with `time_s`/`time_ms` and
    /// `thrust_n`/`thrust_lbf`/`thrust_kgf` columns. Each is zeroed, started and processed
    /// as the options below say, and aligned at its start with the prediction's.
    #[arg(long, value_name = "RECORD", num_args = 1..)]
    pub measured: Vec<PathBuf>,
    #[command(flatten)]
    pub records: RecordOptions,
    #[command(flatten)]
    pub run: RunOptions,
}

/// Reads and processes every `--measured` record and compares it with `test`.
fn measure(args: &ThrustArgs, test: &ThrustTest) -> Result<Vec<Measured>> {
    let settings = args.records.processing()?;
    read_records(&args.measured)?
        .iter()
        .map(|(path, record)| {
            hydrostage_config::thrust::measure(record, &settings, test)
                .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))
        })
        .collect()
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
            ("--eng", args.eng.as_deref()),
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
        args.records.threshold,
    )?;
    let records = measure(args, &test)?;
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
    if let Some(path) = &args.eng {
        let motor = eng_file(&loaded, &test)?;
        write_atomically(path, |w| Ok(w.write_all(motor.text.as_bytes())?))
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
                if records.is_empty() {
                    "time t (s)"
                } else {
                    "time from the start of the burn (s)"
                },
                "thrust (N)",
                curves(&test, &records),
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
            let v = thrust_json(&test, &loaded.settings, &records);
            serde_json::to_writer_pretty(&mut *stdout, &v)?;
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
            if !records.is_empty() {
                writeln!(
                    stdout,
                    "\nmeasured, aligned at the start ({})",
                    args.records.describe()
                )?;
                writeln!(
                    stdout,
                    "  {:<28} {:>13} {:>9} {:>14} {:>11}",
                    "", "impulse (N s)", "burn (s)", "20 ms peak (N)", "RMS err (N)"
                )?;
                let m = &test.metrics;
                writeln!(
                    stdout,
                    "  {:<28} {:>13.3} {:>9.4} {:>14.2} {:>11}",
                    "predicted", m.impulse_n_s, m.burn_time_s, m.peak_thrust_20ms_n, ""
                )?;
                for r in &records {
                    let tau = r
                        .processed
                        .high_pass
                        .time_constant_s
                        .map_or(String::new(), |t| format!("  (high-pass τ {t:.3} s)"));
                    writeln!(
                        stdout,
                        "  {:<28} {:>13.3} {:>9.4} {:>14.2} {:>11.2}{tau}",
                        r.name,
                        r.metrics.impulse_n_s,
                        r.metrics.burn_time_s,
                        r.metrics.peak_thrust_20ms_n,
                        r.rms_error_n
                    )?;
                }
            }
        }
    }
    Ok(())
}

/// The static test `test` of `loaded` as a RASP motor file, its comments saying where it
/// came from.
fn eng_file(
    loaded: &hydrostage_config::LoadedRocket,
    test: &ThrustTest,
) -> Result<hydrostage_config::eng::EngMotor> {
    let m = &test.metrics;
    let options = EngOptions {
        rocket_name: loaded.rocket.name(),
        length_m: None,
        comments: vec![
            format!(
                "{}: stage {} on the test stand, by hydrostage {} (model {}, integrator {})",
                loaded.rocket.name(),
                test.stage,
                env!("CARGO_PKG_VERSION"),
                loaded.settings.model.as_str(),
                loaded.settings.integrator.as_str()
            ),
            format!(
                "impulse {:.3} N s, burn {:.4} s above {} N, peak {:.1} N, 20 ms peak {:.1} N",
                m.impulse_n_s, m.burn_time_s, m.threshold_n, m.peak_thrust_n, m.peak_thrust_20ms_n
            ),
            "length: the bottle's volume over its inner cross-section (a rocket file gives \
             no length); delays P: a water motor has no ejection charge"
                .to_owned(),
            format!(
                "{} samples thinned to within {} % of the peak thrust",
                test.time_s.len(),
                hydrostage_config::eng::THINNING_TOLERANCE * 100.0
            ),
        ],
    };
    let stage = &loaded.rocket.stages()[test.stage - 1];
    eng_motor(test, stage, &options).map_err(|e| anyhow::anyhow!("--eng: {e}"))
}

/// The predicted curve and each record's, every one shifted so that its burn starts at 0
/// when there are records to align with.
fn curves(test: &ThrustTest, records: &[Measured]) -> Vec<Series> {
    let shift = if records.is_empty() {
        0.0
    } else {
        test.metrics.start_s
    };
    let mut series = vec![Series {
        name: "predicted".into(),
        colour: style::colour(0),
        points: test
            .time_s
            .iter()
            .zip(&test.thrust_n)
            .map(|(&t, &f)| (t - shift, f))
            .collect(),
        markers: Vec::new(),
    }];
    for (i, r) in records.iter().enumerate() {
        let start = r.metrics.start_s;
        let end = start + r.metrics.burn_time_s;
        series.push(Series {
            name: r.name.clone(),
            colour: style::colour(i + 1),
            points: r
                .processed
                .time_s
                .iter()
                .zip(&r.processed.thrust_n)
                .filter(|(&t, _)| t >= start - 0.05 && t <= end + 0.1)
                .map(|(&t, &f)| (t - start, f))
                .collect(),
            markers: Vec::new(),
        });
    }
    series
}
