//! `hydrostage montecarlo ROCKET.toml --samples N --seed S`: flights with uncertain inputs
//! (the rocket file's `[uncertainty]` table and `--vary PATH=DISTRIBUTION` flags), their
//! statistics and each branch's landing dispersion, a histogram of the apogee beside the
//! landing points, and every sample streamed to a CSV file.
//! `--shard K/N` flies one block of the samples; `hydrostage merge` combines the shards'
//! JSON into the whole run's, exactly.

use std::fmt::Display;
use std::io::Write;
use std::ops::ControlFlow;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{anyhow, bail, Context, Result};
use clap::Args;
use hydrostage::studies::{
    self, Dispersion, Distribution, Draw, Figure, Landing, MonteCarloResult, MonteCarloSettings,
    ParamError, Shard, Stats, Uncertain, Variable,
};
use hydrostage_config::montecarlo::{montecarlo_json, Placement};
use hydrostage_config::partial::Study;
use hydrostage_config::study;
use serde::{Deserialize, Serialize};

use super::study as common;
use super::sweep::{figure_label, Ordered};
use super::{load_or_builtin, Format, RunOptions};
use crate::output::atomic::write_atomically;
use crate::output::text;
use crate::paper;
use crate::plot;
use crate::plot::chart::ChartRow;
use crate::plot::montecarlo::{landing_chart, landing_extent, MeasuredApogee};

/// Fly many rockets with uncertain inputs and summarise their figures.
#[derive(Debug, Args)]
pub struct MonteCarloArgs {
    /// Rocket file (TOML); without one, the paper's Table 1 rocket.
    pub rocket: Option<PathBuf>,
    /// Number of flights.
    #[arg(long, value_name = "N", default_value_t = 1000)]
    pub samples: usize,
    /// The seed: the same seed and inputs give the same samples, whatever the thread count.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    /// An uncertain input: PATH=normal(MEAN,SD), PATH=uniform(LO,HI) or
    /// PATH=truncated_normal(MEAN,SD,LO,HI), values in SI or with units; MEAN, LO or HI may
    /// be `nominal` (the rocket's value). Adds to the file's [uncertainty] table, or
    /// replaces its entry for the same path.
    #[arg(long = "vary", value_name = "PATH=DISTRIBUTION")]
    pub vary: Vec<String>,
    /// How to print the statistics on stdout.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    /// Write every sample (its inputs in SI, its figures) to this CSV file, streamed.
    #[arg(long, value_name = "FILE")]
    pub samples_csv: Option<PathBuf>,
    /// Plot a histogram of the apogee and, beside it, every branch's landing points with
    /// their mean and 1σ and 95 % ellipses (the first 5000 of each branch), to this file:
    /// .svg or .png.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// A measured apogee, m, to place in the distribution (default: the paper's measured
    /// 76.67 m for the Table 1 rocket).
    #[arg(long, value_name = "METRES")]
    pub measured: Option<f64>,
    /// Bars of the histogram.
    #[arg(long, value_name = "N", default_value_t = 40)]
    pub bins: usize,
    /// Fly only shard K of N of the samples (K from 1): the indices ⌊(K−1)·S/N⌋ ≤ i <
    /// ⌊K·S/N⌋ of the S samples, each drawn and flown exactly as in the whole run. Its
    /// statistics, --samples-csv rows and plot are that block's; its --format json adds
    /// the `partial` object that `hydrostage merge` reads to give the whole run's JSON.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<Shard>,
    #[command(flatten)]
    pub run: RunOptions,
}

/// What the sink gathers besides the library's statistics.
#[derive(Debug, Default)]
struct Observed {
    /// Successful samples with an apogee below / equal to the measured one.
    below: u64,
    ties: u64,
    /// Successful samples within the measured value's ± spread.
    within: u64,
    /// Apogees, kept only for the histogram (8 bytes a sample).
    apogees: Vec<f64>,
    /// Each branch's first [`LANDINGS_DRAWN`] landing points, kept only for the plot.
    landings: Vec<Vec<(f64, f64)>>,
}

/// Landing points of each branch the plot draws at most: the first of the run (more add
/// nothing a reader sees, and memory stays flat).
const LANDINGS_DRAWN: usize = 5000;

/// A measured apogee and its spread, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Measured {
    /// m.
    pub apogee_m: f64,
    /// m.
    pub spread_m: f64,
}

/// Where the measured apogee sits among a shard's samples: counts that add over shards.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Placing {
    /// The measured apogee.
    #[serde(flatten)]
    pub measured: Measured,
    /// Successful samples with an apogee below it.
    pub below: u64,
    /// Successful samples with an apogee equal to it.
    pub ties: u64,
    /// Successful samples within its ± spread.
    pub within: u64,
}

/// The measured apogee, its percentile among `succeeded` samples and the percentage of
/// them within its spread.
pub type Placed = (Measured, f64, f64);

/// Places `p` among `succeeded` samples.
pub fn place(p: &Placing, succeeded: usize) -> Placed {
    let n = succeeded.max(1) as f64;
    (
        p.measured,
        100.0 * (p.below as f64 + 0.5 * p.ties as f64) / n,
        100.0 * p.within as f64 / n,
    )
}

/// Runs the command.
///
/// # Errors
/// A bad rocket file, flag or distribution, no uncertain input, or an output file that
/// cannot be written. Failed samples are counted, not errors.
pub fn run(args: &MonteCarloArgs, stdout: &mut dyn Write) -> Result<()> {
    // An output over the rocket file would destroy the input: refused before anything runs.
    crate::output::atomic::refuse_inputs(
        &[
            ("--samples-csv", args.samples_csv.as_deref()),
            ("--plot", args.plot.as_deref()),
        ],
        &[args.rocket.as_deref()],
    )?;
    if let Some(path) = &args.plot {
        plot::Format::from_path(path)?;
    }
    if args.bins == 0 {
        bail!("--bins 0 is not allowed: expected at least 1");
    }
    let mut loaded = load_or_builtin(args.rocket.as_ref())?;
    args.run.apply(&mut loaded);
    loaded.settings.validated()?;
    let base = common::scenario(&loaded);
    let mut uncertain: Vec<Uncertain> = loaded.uncertainty.clone();
    for text in &args.vary {
        let (path, rest) = common::split_assignment("--vary", text)?;
        let nominal = match base.get(&path) {
            Ok(v) => Ok(v),
            // `stage.*` over stages that differ: drawable, but without a nominal value.
            Err(e @ ParamError::Differ { .. }) => Err(e.to_string()),
            Err(e) => bail!("--vary \"{text}\": {e}"),
        };
        let distribution = study::distribution(&path, rest, nominal)
            .map_err(|e| anyhow!("--vary \"{text}\": {e}"))?;
        let u = Uncertain {
            variable: Variable::Param(path),
            distribution,
        };
        match uncertain.iter_mut().find(|x| x.variable == u.variable) {
            Some(slot) => *slot = u,
            None => uncertain.push(u),
        }
    }
    if uncertain.is_empty() {
        bail!(
            "no uncertain inputs: give the rocket file an [uncertainty] table \
             (docs/rocket-file.md) or --vary PATH=DISTRIBUTION, with {}",
            study::DISTRIBUTIONS
        );
    }
    if args.samples == 0 {
        bail!("--samples 0 is not allowed: expected at least 1 flight");
    }
    let measured = args
        .measured
        .map(|m| Measured {
            apogee_m: m,
            spread_m: 0.0,
        })
        .or_else(|| {
            paper::is_table1(&loaded.rocket, &loaded.environment).then_some(Measured {
                apogee_m: paper::MEASURED_APOGEE_M,
                spread_m: paper::MEASURED_SPREAD_M,
            })
        });
    let shard = args.shard.unwrap_or(Shard::WHOLE);
    let flown = shard.range(args.samples).len();
    let settings = MonteCarloSettings {
        samples: args.samples,
        seed: args.seed,
        // Chunks are the progress bar's steps (about 50 of them); they do not change the
        // result (the library's guarantee, tested by the thread-count test).
        chunk_size: (flown / 50).clamp(256, 4096),
        shard,
        ..MonteCarloSettings::default()
    };
    let keep_apogees = args.plot.is_some();
    let mut seen = Observed::default();
    let observe = |s: &Draw, seen: &mut Observed| {
        if let Ok(f) = &s.outcome {
            if let Some(m) = measured {
                if f.apogee_m < m.apogee_m {
                    seen.below += 1;
                } else if f.apogee_m == m.apogee_m {
                    seen.ties += 1;
                }
                if (f.apogee_m - m.apogee_m).abs() <= m.spread_m {
                    seen.within += 1;
                }
            }
            if keep_apogees {
                seen.apogees.push(f.apogee_m);
            }
        }
        if keep_apogees {
            seen.landings.resize(s.landings.len(), Vec::new());
            for (kept, l) in seen.landings.iter_mut().zip(&s.landings) {
                if let (Landing::At { x_m, y_m }, true) = (l, kept.len() < LANDINGS_DRAWN) {
                    kept.push((*x_m, *y_m));
                }
            }
        }
    };

    let bar = common::progress_bar(flown as u64, "flights");
    let start = Instant::now();
    let result = match &args.samples_csv {
        None => {
            let mut sink = |s: &Draw| {
                observe(s, &mut seen);
                ControlFlow::Continue(())
            };
            studies::monte_carlo(
                &base,
                &uncertain,
                &settings,
                &common::ticker(&bar),
                Some(&mut sink),
            )
            .map_err(anyhow::Error::from)
        }
        Some(path) => {
            let mut out: Option<MonteCarloResult> = None;
            write_atomically(path, |w| {
                let mut csv = csv::Writer::from_writer(w);
                let columns: Vec<String> = uncertain
                    .iter()
                    .flat_map(|u| u.variable.columns())
                    .collect();
                let branches = studies::branch_names(base.rocket.stages().len());
                csv.write_record(samples_header(&columns, &branches))?;
                let mut failed: Option<anyhow::Error> = None;
                let mut sink = |s: &Draw| {
                    observe(s, &mut seen);
                    match write_sample(&mut csv, s) {
                        Ok(()) => ControlFlow::Continue(()),
                        Err(e) => {
                            failed = Some(e);
                            ControlFlow::Break(())
                        }
                    }
                };
                let r = studies::monte_carlo(
                    &base,
                    &uncertain,
                    &settings,
                    &common::ticker(&bar),
                    Some(&mut sink),
                );
                if let Some(e) = failed {
                    return Err(e);
                }
                out = Some(r?);
                csv.flush()?;
                Ok(())
            })
            .with_context(|| format!("writing {}", path.display()))?;
            out.ok_or_else(|| anyhow!("the Monte Carlo gave no result"))
        }
    };
    bar.finish_and_clear();
    let result = result?;
    let wall = start.elapsed().as_secs_f64();

    let placing = measured.map(|m| Placing {
        measured: m,
        below: seen.below,
        ties: seen.ties,
        within: seen.within,
    });
    let placed = placing.map(|p| place(&p, result.succeeded));
    if let Some(path) = &args.plot {
        let figure = figure(&seen, &result, args.bins, placed, &loaded)?;
        plot::save(&figure, path)?;
    }
    match args.format {
        Format::Text => {
            if args.shard.is_some() {
                let r = shard.range(args.samples);
                writeln!(
                    stdout,
                    "shard {shard}: samples {}..{} of {} (merge the --format json of every \
                     shard with hydrostage merge)",
                    r.start, r.end, args.samples
                )?;
            }
            write!(stdout, "{}", report(&result, &uncertain, placed, &loaded))?;
            writeln!(
                stdout,
                "({} flights in {} wall, {} threads)",
                result.samples,
                common::wall(wall),
                rayon::current_num_threads()
            )?;
        }
        Format::Json => {
            let mut out = json(&result, placed);
            if args.shard.is_some() {
                let mut partial = Ordered::default();
                partial.push("study", Study::monte_carlo(&loaded, &uncertain));
                partial.push("measured", placing);
                partial.push("result", result.partial());
                out.push_object("partial", partial);
            }
            serde_json::to_writer_pretty(&mut *stdout, &out)?;
            writeln!(stdout)?;
        }
    }
    Ok(())
}

/// The samples CSV's header: `sample`, the columns drawn, the figures, each branch's
/// landing point (`main.landing_x_m`, `main.landing_y_m`, `spent-stage-1.landing_x_m`,
/// ...), the flags, `error`.
pub fn samples_header(columns: &[String], branches: &[impl AsRef<str>]) -> Vec<String> {
    let mut header = vec!["sample".to_owned()];
    header.extend(columns.iter().cloned());
    header.extend(Figure::ALL.iter().map(|f| f.name().to_owned()));
    for b in branches {
        let b = b.as_ref();
        header.push(format!("{b}.landing_x_m"));
        header.push(format!("{b}.landing_y_m"));
    }
    header.extend(["no_lift_off", "no_separation", "error"].map(String::from));
    header
}

/// One CSV row: the sample's index, inputs (SI), figures, landing points (empty where a
/// branch did not land or was not flown), flags and error.
fn write_sample<W: Write>(csv: &mut csv::Writer<W>, s: &Draw) -> Result<()> {
    let mut row = vec![s.index.to_string()];
    row.extend(s.values.iter().map(|v| v.to_string()));
    let landings = s.landings.iter().flat_map(|l| match l {
        Landing::At { x_m, y_m } => [x_m.to_string(), y_m.to_string()],
        Landing::Absent | Landing::NotLanded => [String::new(), String::new()],
    });
    match &s.outcome {
        Ok(f) => {
            row.extend(
                Figure::ALL
                    .iter()
                    .map(|&fig| f.get(fig).map(|v| v.to_string()).unwrap_or_default()),
            );
            row.extend(landings);
            row.push(f.no_lift_off.to_string());
            row.push(f.no_separation.to_string());
            row.push(String::new());
        }
        Err(e) => {
            row.extend(std::iter::repeat_n(String::new(), Figure::ALL.len()));
            row.extend(landings);
            row.extend([String::new(), String::new()]);
            row.push(e.to_string());
        }
    }
    csv.write_record(&row)?;
    Ok(())
}

/// The run's JSON ([`montecarlo_json`]), with the measured apogee's place.
pub fn json<E: Display>(r: &MonteCarloResult<E>, placed: Option<Placed>) -> Ordered {
    let placement = placed.map(|(m, percentile, within)| Placement {
        apogee_m: m.apogee_m,
        spread_m: m.spread_m,
        percentile,
        within_spread_percent: within,
    });
    montecarlo_json(r, placement.as_ref())
}

fn report(
    r: &MonteCarloResult,
    uncertain: &[Uncertain],
    placed: Option<Placed>,
    loaded: &crate::rocket_file::LoadedRocket,
) -> String {
    let mut out = format!(
        "{}: {} samples, seed {} (model {}, integrator {}, {})\n",
        loaded.rocket.name(),
        r.samples,
        r.seed,
        loaded.settings.model.as_str(),
        loaded.settings.integrator.as_str(),
        text::integration(&loaded.settings)
    );
    out += "inputs:\n";
    for u in uncertain {
        out += &format!("  {} ~ {}\n", u.variable, describe(u));
    }
    let row = |name: &str, s: &Stats, scale: f64, unit: &str| -> String {
        format!(
            "  {name:<32} {:>10} {:>9} {:>10} {:>10} {:>10} {:>10} {:>10}  {unit}\n",
            fmt(s.mean / scale),
            fmt(s.std / scale),
            fmt(s.min / scale),
            fmt(s.p5 / scale),
            fmt(s.p50 / scale),
            fmt(s.p95 / scale),
            fmt(s.max / scale),
        )
    };
    let head = format!(
        "  {:<32} {:>10} {:>9} {:>10} {:>10} {:>10} {:>10} {:>10}\n",
        "", "mean", "std", "min", "p5", "p50", "p95", "max"
    );
    out += &head;
    for s in &r.figures {
        out += &row(&s.name, s, 1.0, "");
    }
    out += "drawn inputs:\n";
    for s in &r.inputs {
        let (unit, scale) = hydrostage::studies::ParamPath::parse(&s.name)
            .map(|p| common::display_unit(&p))
            .unwrap_or(("", 1.0));
        out += &row(&s.name, s, scale, unit);
    }
    out += &format!(
        "{} flights succeeded, {} failed ({} with invalid inputs); {} never lifted off, {} never separated\n",
        r.succeeded, r.failures, r.invalid_inputs, r.no_lift_off, r.no_separation
    );
    if let Some((i, e)) = &r.first_failure {
        out += &format!("first failure: sample {i}: {e}\n");
    }
    if let Some((m, pct, within)) = placed {
        out += &format!(
            "measured apogee {} m sits at percentile {pct:.1} of the predicted apogees",
            m.apogee_m
        );
        if m.spread_m > 0.0 {
            out += &format!("; {within:.1} % of them fall within its ± {} m", m.spread_m);
        }
        out += "\n";
    }
    out += &landing_report(&r.dispersion);
    out
}

/// Each branch's landing dispersion, a block of lines each.
fn landing_report(dispersion: &[Dispersion]) -> String {
    let mut out = "landing points (m east and north of the pad; bearings in degrees from north):\n"
        .to_owned();
    for d in dispersion {
        out += &format!(
            "  {}: landed in {} of the {} flights it flew",
            d.branch, d.landed, d.flights
        );
        if d.not_landed > 0 {
            out += &format!(
                " ({} still in the air at t_max or never off the pad)",
                d.not_landed
            );
        }
        out += "\n";
        if d.landed == 0 {
            continue;
        }
        out += &format!(
            "    mean      ({}, {}), range {} at bearing {}\n",
            fixed(d.mean_x_m, 3),
            fixed(d.mean_y_m, 3),
            fixed(d.mean_range_m, 3),
            fixed(d.mean_bearing_deg, 1)
        );
        out += &format!(
            "    spread    sd x {}, sd y {}, correlation {}\n",
            fixed(d.sd_x_m, 3),
            fixed(d.sd_y_m, 3),
            fixed(d.correlation, 3)
        );
        for (name, e) in [("1σ", &d.ellipse_1sigma), ("95 %", &d.ellipse_95)] {
            out += &format!(
                "    {name:<9} ellipse {} × {} (semi-axes), major axis at bearing {}\n",
                fixed(e.semi_major_m, 3),
                fixed(e.semi_minor_m, 3),
                fixed(e.orientation_deg, 1)
            );
        }
        out += &format!(
            "    CEP       {} (the normal model's: half the landings within it of the mean)\n",
            fixed(d.cep_m, 3)
        );
    }
    out
}

/// `v` to `digits` decimals (metres to the millimetre, degrees to a tenth); `-` when it is
/// not a number (the spread of fewer than two landings, the axis of a circle).
fn fixed(v: f64, digits: usize) -> String {
    if v.is_finite() {
        format!("{v:.digits$}")
    } else {
        "-".into()
    }
}

/// A distribution in the display unit of its path.
fn describe(u: &Uncertain) -> String {
    let path = u.variable.paths()[0];
    let (unit, f) = common::display_unit(&path);
    let v = |x: f64| format!("{} {unit}", fmt(x / f)).trim_end().to_owned();
    match u.distribution {
        Distribution::Normal { mean, sd } => format!("normal({}, {})", v(mean), v(sd)),
        Distribution::Uniform { lo, hi } => format!("uniform({}, {})", v(lo), v(hi)),
        Distribution::TruncatedNormal { mean, sd, lo, hi } => format!(
            "truncated_normal({}, {}, {}, {})",
            v(mean),
            v(sd),
            v(lo),
            v(hi)
        ),
    }
}

/// A number to 5 significant digits for the table.
fn fmt(v: f64) -> String {
    if !v.is_finite() {
        return "-".into();
    }
    let a = v.abs();
    if a == 0.0 {
        // Exactly zero (a truncated normal's lower bound, a spread that does not vary):
        // written as such, not as 0.000e0 (nor -0).
        return "0".into();
    }
    let d = if a >= 1000.0 {
        1
    } else if a >= 1.0 {
        3
    } else if a >= 0.01 {
        5
    } else {
        return format!("{v:.3e}");
    };
    format!("{v:.d$}")
}

/// The figure of `--plot`: the apogees' histogram, and beside it the landing points.
fn figure(
    seen: &Observed,
    r: &MonteCarloResult,
    bins: usize,
    placed: Option<Placed>,
    loaded: &crate::rocket_file::LoadedRocket,
) -> Result<ChartRow> {
    let apogee = r
        .figure(Figure::ApogeeM)
        .ok_or_else(|| anyhow!("no apogee statistics"))?;
    let capped = r
        .dispersion
        .iter()
        .any(|d| d.landed as usize > LANDINGS_DRAWN);
    let mut row = ChartRow {
        title: format!(
            "Apogee and landing points of {} flights, seed {}",
            r.samples, r.seed
        ),
        notes: vec![
            format!(
                "{}; model {}, integrator {}, {}; apogee mean {:.2} m, sd {:.2} m",
                loaded.rocket.name(),
                loaded.settings.model.as_str(),
                loaded.settings.integrator.as_str(),
                text::integration(&loaded.settings),
                apogee.mean,
                apogee.std
            ),
            format!(
                "landings: each branch's points{}, its mean (diamond), its 1σ (inner) and 95 % \
                 (outer) ellipses; the pad (triangle); equal scales",
                if capped {
                    format!(" (the first {LANDINGS_DRAWN})")
                } else {
                    String::new()
                }
            ),
        ],
        charts: vec![
            (
                plot::montecarlo::histogram(
                    &seen.apogees,
                    apogee,
                    bins,
                    placed.map(|(m, percentile, _)| MeasuredApogee {
                        apogee_m: m.apogee_m,
                        spread_m: m.spread_m,
                        percentile,
                    }),
                    &figure_label(Figure::ApogeeM),
                ),
                1000,
            ),
            (landing_chart(&seen.landings, &r.dispersion), 800),
        ],
        size: (1800, 720),
    };
    if let Some((chart, _)) = row.charts.get_mut(1) {
        // The landings at one scale on both axes (widened when drawn).
        let (x, y) = landing_extent(chart);
        chart.x_range = Some(x);
        chart.y_range = Some(y);
        chart.equal_scale = true;
    }
    Ok(row)
}

#[cfg(test)]
mod tests {
    use super::*;
    use hydrostage::studies::RunningDispersion;

    #[test]
    fn table_numbers_keep_five_significant_digits_and_zero_is_zero() {
        assert_eq!(fmt(0.0), "0");
        assert_eq!(fmt(-0.0), "0");
        assert_eq!(fmt(3.0), "3.000");
        assert_eq!(fmt(0.0123456), "0.01235");
        assert_eq!(fmt(1234.5), "1234.5");
        assert_eq!(fmt(0.0012), "1.200e-3");
        assert_eq!(fmt(f64::NAN), "-");
    }

    #[test]
    fn the_landing_text_names_every_branch_and_its_figures() {
        let (_, dispersion) = crate::plot::montecarlo::tests::clouds();
        let text = landing_report(&dispersion);
        let d = &dispersion[0];
        assert!(
            text.contains("main: landed in 400 of the 400 flights it flew"),
            "{text}"
        );
        assert!(
            text.contains(&format!("CEP       {:.3}", d.cep_m)),
            "{text}"
        );
        assert!(
            text.contains(&format!(
                "95 %      ellipse {:.3} × {:.3}",
                d.ellipse_95.semi_major_m, d.ellipse_95.semi_minor_m
            )),
            "{text}"
        );
        assert!(text.contains("spent-stage-1: landed in 400"), "{text}");
        let mut none = RunningDispersion::new("spent-stage-1");
        none.record(Landing::NotLanded);
        let text = landing_report(&[none.summary()]);
        assert_eq!(
            text.lines().nth(1),
            Some(
                "  spent-stage-1: landed in 0 of the 1 flights it flew (1 still in the air at \
                 t_max or never off the pad)"
            )
        );
    }
}
