//! `hydrostage fit ROCKET --vary PATH=MIN..MAX [--vary ...] (--thrust-records RECORD... |
//! --observed FIGURE=VALUE±SD ...)`: the rocket's unknown parameters calibrated by least
//! squares to measured thrust records and observed flight figures.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use hydrostage::measured;
use hydrostage::studies::fit::{
    fit, Fit, FitData, FitSettings, MeasuredCurve, ObservedFigure, ThrustCompare, ThrustData,
};
use hydrostage::studies::thrust::thrust_test;
use hydrostage::studies::Scenario;
use hydrostage::ModelKind;

use super::records::{read_records, RecordOptions};
use super::study as common;
use super::{load_or_builtin, Format, RunOptions};
use crate::plot::{
    self,
    chart::{Chart, ChartFigure, Series},
    style,
};

/// Calibrate rocket parameters against measurements, with their uncertainties.
#[derive(Debug, Args)]
pub struct FitArgs {
    /// Rocket file (TOML); without one, the paper's Table 1 rocket.
    pub rocket: Option<PathBuf>,
    /// A parameter to fit and its bounds: PATH=MIN..MAX, in SI or with units
    /// (stage.1.discharge_coefficient=0.5..1).
    #[arg(long = "vary", value_name = "PATH=MIN..MAX", required = true)]
    pub vary: Vec<String>,
    /// Measured thrust records of one stage on a test stand (the test-stand text format
    /// or a CSV, as `hydrostage thrust --measured` reads them).
    #[arg(long, value_name = "RECORD", num_args = 1..)]
    pub thrust_records: Vec<PathBuf>,
    /// An observed flight figure with its standard deviation: FIGURE=VALUE±SD (or +-) in
    /// the figure's SI unit, e.g. apogee_m=76.67±0.62.
    #[arg(long, value_name = "FIGURE=VALUE±SD", num_args = 1..)]
    pub observed: Vec<String>,
    /// The stage the thrust records are of, from 1.
    #[arg(long, default_value_t = 1)]
    pub stage: usize,
    /// How the records are compared: the whole curve over each burn, or each record's
    /// impulse and burn time.
    #[arg(long, value_enum, default_value_t = CompareArg::Curve)]
    pub compare: CompareArg,
    /// The standard deviation of a thrust sample, N (curve comparison); estimated from
    /// the residuals when not given.
    #[arg(long, value_name = "NEWTONS")]
    pub thrust_sd: Option<f64>,
    /// The standard deviation of an impulse, N s (metrics comparison); the records'
    /// scatter when not given.
    #[arg(long, value_name = "N_S")]
    pub impulse_sd: Option<f64>,
    /// The standard deviation of a burn time, s (metrics comparison); the records'
    /// scatter when not given.
    #[arg(long, value_name = "SECONDS")]
    pub burn_time_sd: Option<f64>,
    #[command(flatten)]
    pub processing: RecordOptions,
    /// Bootstrap replicates over the records (0: none), for a second uncertainty.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub bootstrap: usize,
    /// The bootstrap's seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Most Levenberg–Marquardt steps.
    #[arg(long, value_name = "N", default_value_t = FitSettings::default().max_iterations)]
    pub max_iterations: u64,
    /// How to print the fit on stdout.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    /// Plot the records over the prediction before and after the fit: .svg or .png.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub run: RunOptions,
}

/// `--compare` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CompareArg {
    /// Every sample of each record's burn.
    Curve,
    /// Each record's impulse and burn time.
    Metrics,
}

/// Reads and processes every record.
fn records(args: &FitArgs) -> Result<Vec<MeasuredCurve>> {
    let settings = args.processing.processing()?;
    read_records(&args.thrust_records)?
        .into_iter()
        .map(|(path, record)| {
            measured::process(&record, &settings)
                .map(MeasuredCurve::from)
                .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))
        })
        .collect()
}

/// Runs the command.
///
/// # Errors
/// A bad rocket file, flag, bound, record or observation, a flight that fails inside the
/// bounds, or a plot that cannot be written.
pub fn run(args: &FitArgs, stdout: &mut dyn Write) -> Result<()> {
    crate::output::atomic::refuse_inputs(
        &[("--plot", args.plot.as_deref())],
        &[args.rocket.as_deref()],
    )?;
    if let Some(path) = &args.plot {
        plot::Format::from_path(path)?;
        if args.thrust_records.is_empty() {
            bail!("--plot draws the thrust records: give --thrust-records");
        }
    }
    if args.thrust_records.is_empty() && args.observed.is_empty() {
        bail!("nothing to fit to: give --thrust-records RECORD... or --observed FIGURE=VALUE±SD");
    }
    let observed: Vec<ObservedFigure> = args
        .observed
        .iter()
        .map(|t| {
            hydrostage_config::parse_observed(t).map_err(|e| anyhow::anyhow!("--observed {e}"))
        })
        .collect::<Result<_>>()?;
    let mut loaded = load_or_builtin(args.rocket.as_ref())?;
    // With thrust records, the refined model unless --model says otherwise, as for
    // `hydrostage thrust`: a thrust curve shows what the paper's model leaves out.
    let model_default = args.run.model.is_none() && !args.thrust_records.is_empty();
    if model_default {
        loaded.settings.model = ModelKind::Refined;
    }
    args.run.apply(&mut loaded);
    loaded.settings.validated()?;
    let base = common::scenario(&loaded);
    let bounded = common::bounded(&args.vary, None, &loaded, &base)?;
    let thrust = if args.thrust_records.is_empty() {
        None
    } else {
        Some(ThrustData {
            stage: args.stage,
            threshold_n: args.processing.threshold,
            start_threshold_n: args.processing.start_threshold,
            records: records(args)?,
            compare: match args.compare {
                CompareArg::Curve => ThrustCompare::Curve {
                    sd_n: args.thrust_sd,
                },
                CompareArg::Metrics => ThrustCompare::Metrics {
                    impulse_sd_n_s: args.impulse_sd,
                    burn_time_sd_s: args.burn_time_sd,
                },
            },
        })
    };
    let data = FitData {
        figures: observed,
        thrust,
    };
    let settings = FitSettings {
        max_iterations: args.max_iterations,
        bootstrap: args.bootstrap,
        seed: args.seed,
        ..FitSettings::default()
    };
    let start = std::time::Instant::now();
    let result = fit(&base, &bounded, &data, &settings)?;
    let wall = start.elapsed().as_secs_f64();
    if let (Some(path), Some(t)) = (&args.plot, &data.thrust) {
        draw(path, &base, &result, t, loaded.rocket.name())?;
    }
    match args.format {
        Format::Json => {
            let mut v = hydrostage_config::fit_json(&result);
            v["model"] = loaded.settings.model.as_str().into();
            v["integrator"] = loaded.settings.integrator.as_str().into();
            serde_json::to_writer_pretty(&mut *stdout, &v)?;
            writeln!(stdout)?;
        }
        Format::Text => text(stdout, args, &loaded, &result, model_default, wall)?,
    }
    Ok(())
}

fn text(
    out: &mut dyn Write,
    args: &FitArgs,
    loaded: &hydrostage_config::LoadedRocket,
    f: &Fit,
    model_default: bool,
    wall: f64,
) -> Result<()> {
    writeln!(
        out,
        "{}: least-squares fit\nmodel {}{}, integrator {}; {} residuals, {} evaluations, {} steps{}, in {} wall\n",
        loaded.rocket.name(),
        loaded.settings.model.as_str(),
        if model_default {
            " (the default with thrust records; --model chang-weng for the paper's)"
        } else {
            ""
        },
        loaded.settings.integrator.as_str(),
        f.residual_count,
        f.evaluations,
        f.iterations,
        if f.converged { ", converged" } else { ", NOT converged" },
        common::wall(wall)
    )?;
    writeln!(
        out,
        "  {:<34} {:>12} {:>12} {:>12}{}",
        "parameter",
        "start",
        "fitted",
        "± std",
        if args.bootstrap > 0 {
            "   bootstrap"
        } else {
            ""
        }
    )?;
    for p in &f.parameters {
        let std = if p.std.is_finite() {
            format!("{:.4e}", p.std)
        } else {
            "—".to_string()
        };
        let boot = p
            .bootstrap_std
            .map_or(String::new(), |b| format!("  {b:>10.4e}"));
        writeln!(
            out,
            "  {:<34} {:>12.6} {:>12.6} {:>12}{boot}{}",
            p.path,
            p.start,
            p.value,
            std,
            if p.identifiable {
                ""
            } else {
                "  (not identifiable)"
            }
        )?;
        if let Some(n) = &p.note {
            writeln!(out, "      {n}")?;
        }
    }
    if !f.figures.is_empty() {
        writeln!(
            out,
            "\n  {:<20} {:>12} {:>10} {:>12} {:>12}",
            "observed", "value", "± sd", "before", "after"
        )?;
        for r in &f.figures {
            writeln!(
                out,
                "  {:<20} {:>12.4} {:>10.4} {:>12.4} {:>12.4}",
                r.observed.figure.name(),
                r.observed.value,
                r.observed.sd,
                r.before,
                r.after
            )?;
        }
    }
    if let Some((before, after)) = &f.predicted {
        writeln!(
            out,
            "\n  {:<28} {:>13} {:>9} {:>14} {:>12} {:>12}",
            "thrust", "impulse (N s)", "burn (s)", "20 ms peak (N)", "RMS before", "RMS after"
        )?;
        for (name, m) in [("predicted, start", before), ("predicted, fitted", after)] {
            writeln!(
                out,
                "  {:<28} {:>13.3} {:>9.4} {:>14.2}",
                name, m.impulse_n_s, m.burn_time_s, m.peak_thrust_20ms_n
            )?;
        }
        for r in &f.records {
            let m = &r.measured;
            writeln!(
                out,
                "  {:<28} {:>13.3} {:>9.4} {:>14.2} {:>12.2} {:>12.2}",
                r.name,
                m.impulse_n_s,
                m.burn_time_s,
                m.peak_thrust_20ms_n,
                r.rms_before_n,
                r.rms_after_n
            )?;
        }
        if let Some(w) = &f.weights {
            let how = if w.estimated { "estimated" } else { "given" };
            if let Some(sd) = w.curve_sd_n {
                writeln!(
                    out,
                    "  thrust sd {sd:.3} N ({how}); {:.0} effective independent samples",
                    w.effective_samples.unwrap_or(0.0)
                )?;
            }
            if let (Some(i), Some(t)) = (w.impulse_sd_n_s, w.burn_time_sd_s) {
                writeln!(
                    out,
                    "  impulse sd {i:.4} N s, burn time sd {t:.5} s ({how})"
                )?;
            }
        }
    }
    writeln!(
        out,
        "\n  chi-square {:.4} over {} degrees of freedom; {}",
        f.chi_square,
        f.degrees_of_freedom,
        if f.well_posed {
            "well-posed"
        } else {
            "NOT well-posed (see the warnings)"
        }
    )?;
    for w in &f.warnings {
        writeln!(out, "warning: {w}")?;
    }
    Ok(())
}

/// The records (aligned at their starts) over the predicted curves at the start and at
/// the fit.
fn draw(path: &Path, base: &Scenario, f: &Fit, t: &ThrustData, name: &str) -> Result<()> {
    let curve = |s: &Scenario| -> Result<Vec<(f64, f64)>> {
        let test = thrust_test(
            &s.rocket,
            t.stage,
            &s.environment,
            &s.settings,
            t.threshold_n,
        )?;
        let s0 = test.metrics.start_s;
        Ok(test
            .time_s
            .iter()
            .zip(&test.thrust_n)
            .map(|(&x, &y)| (x - s0, y))
            .collect())
    };
    let mut series = Vec::new();
    // A record's time t (from its start) is read against the prediction's t + shift.
    for (i, r) in t.records.iter().enumerate() {
        let m = &f.records[i].measured;
        let shift = f.records[i].shift_s.unwrap_or(0.0);
        series.push(Series {
            name: r.name.clone(),
            colour: style::colour(i + 2),
            points: r
                .time_s
                .iter()
                .zip(&r.thrust_n)
                .filter(|(&x, _)| x >= m.start_s - 0.05 && x <= m.start_s + m.burn_time_s + 0.1)
                .map(|(&x, &y)| (x - m.start_s + shift, y))
                .collect(),
            markers: Vec::new(),
        });
    }
    series.push(Series {
        name: "predicted, start".into(),
        colour: style::colour(1),
        points: curve(base)?,
        markers: Vec::new(),
    });
    series.push(Series {
        name: "predicted, fitted".into(),
        colour: style::colour(0),
        points: curve(&f.scenario)?,
        markers: Vec::new(),
    });
    let fitted: Vec<String> = f
        .parameters
        .iter()
        .map(|p| {
            if p.std.is_finite() {
                format!("{} = {:.4} ± {:.4}", p.path, p.value, p.std)
            } else {
                format!("{} = {:.4} (not identifiable)", p.path, p.value)
            }
        })
        .collect();
    let figure = ChartFigure {
        title: format!(
            "{name}: stage {} fitted to {} records",
            t.stage,
            t.records.len()
        ),
        notes: fitted,
        chart: Chart::new("time from the start of the burn (s)", "thrust (N)", series),
        size: (1000, 600),
    };
    plot::save(&figure, path).with_context(|| format!("writing {}", path.display()))
}
