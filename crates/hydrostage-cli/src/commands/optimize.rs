//! `hydrostage optimize ROCKET.toml --vary PATH=MIN..MAX [--vary ...]`: the best value of
//! a figure (the apogee by default) over bounded parameters, with the objective along the
//! way.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use hydrostage::studies::{self, Figure, Goal, OptimizeSettings, OptimumFlight};

use super::study as common;
use super::sweep::{figure_label, Ordered};
use super::{load_or_builtin, Format, RunOptions};
use crate::output::text;
use crate::plot::chart::{Chart, ChartFigure, Marker, Series, Shape};
use crate::plot::{self, style};

/// Find the parameters that give the best figure.
#[derive(Debug, Args)]
pub struct OptimizeArgs {
    /// Rocket file (TOML); without one, the paper's Table 1 rocket.
    pub rocket: Option<PathBuf>,
    /// A parameter and its bounds: PATH=MIN..MAX, in SI or with units
    /// (stage.1.water_volume=300mL..700mL). One for Brent's method, more for Nelder–Mead.
    #[arg(long = "vary", value_name = "PATH=MIN..MAX", required = true)]
    pub vary: Vec<String>,
    /// Keep stage.1.water_volume + stage.2.water_volume at this volume (m³ or with a
    /// unit): the varied stage's water sets the other's.
    #[arg(long, value_name = "VOLUME")]
    pub fixed_total_water: Option<String>,
    /// The figure to optimise.
    #[arg(long, value_name = "NAME", default_value = "apogee_m")]
    pub figure: String,
    /// Look for the smallest value instead of the largest.
    #[arg(long)]
    pub minimize: bool,
    /// Most iterations of the method.
    #[arg(long, value_name = "N", default_value_t = OptimizeSettings::default().max_iterations)]
    pub max_iterations: u64,
    /// How to print the optimum on stdout.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    /// Plot the objective at every evaluation, and the best so far, to this file: .svg or
    /// .png.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub run: RunOptions,
}

/// Runs the command.
///
/// # Errors
/// A bad rocket file, flag or bound, a flight that fails inside the bounds, or a plot that
/// cannot be written.
pub fn run(args: &OptimizeArgs, stdout: &mut dyn Write) -> Result<()> {
    // An output over the rocket file would destroy the input: refused before anything runs.
    crate::output::atomic::refuse_inputs(
        &[("--plot", args.plot.as_deref())],
        &[args.rocket.as_deref()],
    )?;
    if let Some(path) = &args.plot {
        plot::Format::from_path(path)?;
    }
    let figure = common::figure(&args.figure)?;
    let goal = if args.minimize {
        Goal::Minimize
    } else {
        Goal::Maximize
    };
    let mut loaded = load_or_builtin(args.rocket.as_ref())?;
    args.run.apply(&mut loaded);
    loaded.settings.validated()?;
    let base = common::scenario(&loaded);
    let total = common::fixed_total(args.fixed_total_water.as_deref())?;
    let bounded = common::bounded(&args.vary, total, &loaded, &base)?;
    let variables: Vec<_> = bounded.iter().map(|b| b.variable).collect();
    common::check_fixed_total_used(total, &variables)?;
    let settings = OptimizeSettings {
        max_iterations: args.max_iterations,
        ..OptimizeSettings::default()
    };
    let bar = common::progress_bar(0, "evaluations (at most)");
    let start = std::time::Instant::now();
    let found = studies::optimize(
        &base,
        &bounded,
        figure,
        goal,
        &settings,
        &common::ticker(&bar),
    );
    bar.finish_and_clear();
    let found = found?;

    if let Some(path) = &args.plot {
        let mut notes = vec![
            format!(
                "{}; model {}, integrator {}, {}",
                loaded.rocket.name(),
                loaded.settings.model.as_str(),
                loaded.settings.integrator.as_str(),
                text::integration(&loaded.settings)
            ),
            format!(
                "{} ({}): {} evaluations, best {:.3}, at",
                found.optimum.method,
                if found.optimum.converged {
                    "converged"
                } else {
                    "iteration limit"
                },
                found.optimum.evaluations,
                found.optimum.objective,
            ),
        ];
        // The values, as many to a line as fit the figure's width.
        let mut line = String::new();
        for part in at(&found).split(", ") {
            if !line.is_empty() && line.len() + part.len() > 100 {
                notes.push(std::mem::take(&mut line));
            }
            if !line.is_empty() {
                line.push_str(", ");
            }
            line.push_str(part);
        }
        notes.push(line);
        plot::save(&progress_plot(&found, figure, goal, notes), path)?;
    }
    match args.format {
        Format::Text => {
            write!(stdout, "{}", report(&found, figure, goal, &loaded))?;
            writeln!(
                stdout,
                "({} flights in {} wall)",
                found.optimum.evaluations + 1,
                common::wall(start.elapsed().as_secs_f64())
            )?;
        }
        Format::Json => {
            serde_json::to_writer_pretty(&mut *stdout, &json(&found, figure))?;
            writeln!(stdout)?;
        }
    }
    Ok(())
}

/// `path = value unit, ...` at the optimum, in display units.
fn at(found: &OptimumFlight) -> String {
    found
        .columns
        .iter()
        .zip(&found.column_values)
        .map(|(c, v)| match hydrostage::studies::ParamPath::parse(c) {
            Ok(p) => {
                let (u, f) = common::display_unit(&p);
                format!("{c} = {:.4} {u}", v / f)
            }
            Err(_) => format!("{c} = {v}"),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn report(
    found: &OptimumFlight,
    figure: Figure,
    goal: Goal,
    loaded: &crate::rocket_file::LoadedRocket,
) -> String {
    let o = &found.optimum;
    let s = &found.summary;
    let mut out = format!(
        "{}: {} {} (model {}, integrator {}, {})\n",
        loaded.rocket.name(),
        match goal {
            Goal::Maximize => "largest",
            Goal::Minimize => "smallest",
        },
        figure.name(),
        loaded.settings.model.as_str(),
        loaded.settings.integrator.as_str(),
        text::integration(&loaded.settings)
    );
    out += &format!("optimum     {}\n", at(found));
    out += &format!("{:<12}{:.4}\n", figure.name(), o.objective);
    if figure != Figure::ApogeeM {
        out += &format!("{:<12}{:.4}\n", "apogee_m", s.apogee_m);
    }
    match s.separation() {
        Some(sep) => {
            out += &format!(
                "separation  t = {:.4} s at {:.3} m\n",
                sep.time_s, sep.height_m
            )
        }
        None => out += "separation  none\n",
    }
    out += &format!(
        "method      {}, {} iterations, {} evaluations, {}\n",
        o.method,
        o.iterations,
        o.evaluations,
        if o.converged {
            "converged"
        } else {
            "stopped at the iteration limit (not converged)"
        }
    );
    for w in &s.warnings {
        out += &format!("warning: {}\n", w.message);
    }
    out
}

/// The optimum: every path in SI, the figures there, and how it was found.
fn json(found: &OptimumFlight, figure: Figure) -> Ordered {
    let mut out = Ordered::default();
    for (c, v) in found.columns.iter().zip(&found.column_values) {
        out.push(c.clone(), v);
    }
    for (f, v) in Figure::ALL.iter().zip(common::figures(&found.summary)) {
        out.push(f.name(), v);
    }
    let o = &found.optimum;
    out.push("figure", figure.name());
    out.push("objective", o.objective);
    out.push("method", o.method);
    out.push("converged", o.converged);
    out.push("iterations", o.iterations);
    out.push("evaluations", o.evaluations);
    out
}

/// The objective at each evaluation (dots) and the best so far (a line).
fn progress_plot(
    found: &OptimumFlight,
    figure: Figure,
    goal: Goal,
    notes: Vec<String>,
) -> ChartFigure {
    let path = &found.optimum.path;
    let dots: Vec<Marker> = path
        .iter()
        .enumerate()
        .map(|(i, e)| Marker {
            x: (i + 1) as f64,
            y: e.objective,
            shape: Shape::Disc,
        })
        .collect();
    let mut best_line = Vec::new();
    let mut best = f64::NAN;
    for (i, e) in path.iter().enumerate() {
        if best.is_nan() || goal.better(e.objective, best) {
            best = e.objective;
        }
        best_line.push(((i + 1) as f64, best));
    }
    let series = vec![
        Series {
            name: "each evaluation".into(),
            colour: style::colour(0),
            points: Vec::new(),
            markers: dots,
        },
        Series {
            name: "best so far".into(),
            colour: style::colour(1),
            points: best_line,
            markers: Vec::new(),
        },
    ];
    let mut chart = Chart::new("evaluation", figure_label(figure), series);
    chart.legend = Some(plotters::chart::SeriesLabelPosition::LowerRight);
    // The interesting part is near the optimum: from the worst evaluation that is not far
    // below the rest (the first probes of a wide box can be far off), padded.
    if let Some((lo, hi)) = style::extent(path.iter().map(|e| e.objective)) {
        chart.y_range = Some(style::padded((lo, hi), 0.08));
    }
    chart.x_range = Some(0.0..(path.len() as f64 + 1.0));
    ChartFigure {
        title: format!(
            "{} {}, evaluation by evaluation",
            match goal {
                Goal::Maximize => "Maximising the",
                Goal::Minimize => "Minimising the",
            },
            figure_label(figure)
        ),
        notes,
        chart,
        size: (1000, 680),
    }
}
