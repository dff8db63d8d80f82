//! `hydrostage sweep ROCKET.toml --param PATH=START..END:N [--param ...]`: one parameter
//! over a range or a list, or two on a grid; a table, CSV or JSON of the summary figures,
//! and a plot (a curve for one parameter, a heat map for two). `--shard K/N` flies one
//! block of the points; `hydrostage merge` puts the shards' JSON back together.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{anyhow, bail, Context, Result};
use clap::Args;
use hydrostage::studies::{
    self, Axis, Figure, Goal, ParamError, Shard, Sweep, SweepResult, SweepRow, Variable,
};
use hydrostage::{FlightSummary, SimulationSettings};
pub use hydrostage_config::ordered::{Json, Ordered};
use hydrostage_config::partial::Study;

use super::study::{self as common, Values};
use super::{load_or_builtin, Format, RunOptions};
use crate::output::atomic::write_atomically;
use crate::output::text;
use crate::plot::chart::{Chart, ChartFigure, Marker, Series, Shape};
use crate::plot::heatmap::HeatMap;
use crate::plot::{self, style};

/// Sweep one or two parameters and report every flight's figures.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Rocket file (TOML); without one, the paper's Table 1 rocket.
    pub rocket: Option<PathBuf>,
    /// A parameter and its values: PATH=START..END:N (N evenly spaced values, both ends
    /// included) or PATH=A,B,C; values in SI or with units as in the rocket file
    /// (stage.1.water_volume=400mL..800mL:9). Once for a curve, twice for a grid.
    #[arg(long = "param", value_name = "PATH=VALUES", required = true)]
    pub params: Vec<String>,
    /// Keep stage.1.water_volume + stage.2.water_volume at this volume (m³ or with a
    /// unit): the swept stage's water sets the other's.
    #[arg(long, value_name = "VOLUME")]
    pub fixed_total_water: Option<String>,
    /// How to print the rows on stdout.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
    /// Write the rows to this CSV file (parameters in SI, then the figures).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Plot the figure against the parameter (a heat map for two) to this file: .svg or
    /// .png.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// The figure to plot and to pick the best row by (the largest).
    #[arg(long, value_name = "NAME", default_value = "apogee_m")]
    pub figure: String,
    /// Fly only shard K of N of the points (K from 1): the contiguous block
    /// ⌊(K−1)·P/N⌋ ≤ i < ⌊K·P/N⌋ of the P points, row-major for a grid. Its table, CSV and
    /// plot are that block's; its --format json adds the `partial` object that `hydrostage
    /// merge` reads to give the whole sweep's JSON and CSV.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<Shard>,
    #[command(flatten)]
    pub run: RunOptions,
}

/// Runs the command.
///
/// # Errors
/// A bad rocket file, flag, value or output file. A point whose flight fails is a row with
/// its error, not an error of the command.
pub fn run(args: &SweepArgs, stdout: &mut dyn Write) -> Result<()> {
    // An output over the rocket file would destroy the input: refused before anything runs.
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
    let figure = common::figure(&args.figure)?;
    let mut loaded = load_or_builtin(args.rocket.as_ref())?;
    args.run.apply(&mut loaded);
    let base = common::scenario(&loaded);
    // Settings are checked once here, so that a bad --dt is one error, not a row each.
    loaded.settings.validated()?;
    let total = common::fixed_total(args.fixed_total_water.as_deref())?;
    if args.params.len() > 2 {
        bail!(
            "--param is given {} times; a sweep takes one parameter (a curve) or two (a grid)",
            args.params.len()
        );
    }
    let mut axes = Vec::new();
    for text in &args.params {
        let (path, values) = common::sweep_values(text)?;
        let variable = common::variable(path, total, &loaded)?;
        // The path must fit the rocket; a `*` path whose stages differ is fine to set.
        if let Err(e) = variable.current(&base) {
            if !matches!(e, ParamError::Differ { .. }) {
                bail!("--param \"{text}\": {e}");
            }
        }
        let axis = match values {
            Values::Range { start, end, n } => Axis::linear(variable, start, end, n),
            Values::List(list) => Axis::list(variable, list),
        }
        .map_err(|e| anyhow!("--param \"{text}\": {e}"))?;
        axes.push(axis);
    }
    let variables: Vec<Variable> = axes.iter().map(|a| *a.variable()).collect();
    common::check_fixed_total_used(total, &variables)?;
    let sweep = match <[Axis; 2]>::try_from(axes) {
        Ok([rows, cols]) => Sweep::Grid { rows, cols },
        Err(mut one) => Sweep::One(one.remove(0)),
    };

    let shard = args.shard.unwrap_or(Shard::WHOLE);
    let bar = common::progress_bar(shard.range(sweep.len()).len() as u64, "flights");
    let start = std::time::Instant::now();
    let result = studies::sweep_shard(&base, &sweep, shard, &common::ticker(&bar));
    bar.finish_and_clear();
    let rows = written(&result);

    if let Some(path) = &args.csv {
        write_atomically(path, |w| write_csv(&rows, w))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(path) = &args.plot {
        let notes = notes(loaded.rocket.name(), &sweep, &loaded.settings);
        match &sweep {
            Sweep::One(axis) => plot::save(&curve(&result, axis, figure, notes), path)?,
            Sweep::Grid { rows, cols } => {
                plot::save(&heat_map(&result, rows, cols, figure, notes), path)?
            }
        }
    }
    match args.format {
        Format::Text => {
            if args.shard.is_some() {
                let r = shard.range(sweep.len());
                writeln!(
                    stdout,
                    "shard {shard}: points {}..{} of {} (merge the --format json of every \
                     shard with hydrostage merge)",
                    r.start,
                    r.end,
                    sweep.len()
                )?;
            }
            write!(stdout, "{}", table(&result, &sweep, figure, &loaded))?;
            writeln!(
                stdout,
                "({} flights in {} wall, {} threads)",
                result.rows.len(),
                common::wall(start.elapsed().as_secs_f64()),
                rayon::current_num_threads()
            )?;
        }
        Format::Json => {
            let mut out = json(&rows);
            if args.shard.is_some() {
                let mut partial = Ordered::default();
                partial.push("study", Study::sweep(&loaded, &sweep));
                partial.push("shard", shard);
                out.push_object("partial", partial);
            }
            serde_json::to_writer_pretty(&mut *stdout, &out)?;
            writeln!(stdout)?;
        }
    }
    Ok(())
}

/// A row's outcome as the CSV and JSON write it, and as `hydrostage merge` reads it back:
/// every figure (none where the flight has none) and the warnings' kinds, or the error.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// One per [`Figure::ALL`].
    pub figures: Vec<Option<f64>>,
    /// The warnings' kinds (`NoSeparation`).
    pub warnings: Vec<String>,
}

/// The rows as written, with the failures' messages.
pub type WrittenRows = SweepResult<Written, String>;

/// The rows of `result` as written.
fn written(result: &SweepResult) -> WrittenRows {
    SweepResult {
        columns: result.columns.clone(),
        shape: result.shape.clone(),
        shard: result.shard,
        rows: result
            .rows
            .iter()
            .map(|r| SweepRow {
                index: r.index,
                coordinates: r.coordinates.clone(),
                values: r.values.clone(),
                outcome: match &r.outcome {
                    Ok(s) => Ok(Written {
                        figures: common::figures(s),
                        warnings: s.warnings.iter().map(|w| format!("{:?}", w.kind)).collect(),
                    }),
                    Err(e) => Err(e.to_string()),
                },
            })
            .collect(),
    }
}

/// The warnings of a flight, by kind, `;`-separated.
fn warnings(s: &FlightSummary) -> String {
    s.warnings
        .iter()
        .map(|w| format!("{:?}", w.kind))
        .collect::<Vec<_>>()
        .join(";")
}

/// Writes the rows: every path in SI, every figure (empty where there is none), the
/// warnings and the error of a failed point.
pub fn write_csv(result: &WrittenRows, out: &mut dyn Write) -> Result<()> {
    let mut w = csv::Writer::from_writer(out);
    let mut header: Vec<String> = result.columns.clone();
    header.extend(Figure::ALL.iter().map(|f| f.name().to_owned()));
    header.push("warnings".into());
    header.push("error".into());
    w.write_record(&header)?;
    for row in &result.rows {
        let mut record: Vec<String> = row.values.iter().map(|v| v.to_string()).collect();
        match &row.outcome {
            Ok(s) => {
                record.extend(
                    s.figures
                        .iter()
                        .map(|v| v.map(|v| v.to_string()).unwrap_or_default()),
                );
                record.push(s.warnings.join(";"));
                record.push(String::new());
            }
            Err(e) => {
                record.extend(std::iter::repeat_n(String::new(), Figure::ALL.len() + 1));
                record.push(e.clone());
            }
        }
        w.write_record(&record)?;
    }
    w.flush()?;
    Ok(())
}

/// One row as JSON: the paths (SI), the figures (null where there is none), the warnings,
/// and `error` for a failed point.
fn json_row(columns: &[String], values: &[f64], outcome: &Result<Written, String>) -> Ordered {
    let mut row = Ordered::default();
    for (c, v) in columns.iter().zip(values) {
        row.push(c.clone(), v);
    }
    match outcome {
        Ok(s) => {
            for (f, v) in Figure::ALL.iter().zip(&s.figures) {
                row.push(f.name(), v);
            }
            row.push("warnings", &s.warnings);
        }
        Err(e) => row.push("error", e),
    }
    row
}

/// `{"parameters": [...], "shape": [...], "rows": [...]}`.
pub fn json(result: &WrittenRows) -> Ordered {
    let rows: Vec<Ordered> = result
        .rows
        .iter()
        .map(|r| json_row(&result.columns, &r.values, &r.outcome))
        .collect();
    let mut out = Ordered::default();
    out.push("parameters", &result.columns);
    out.push("shape", &result.shape);
    out.0.push(("rows".into(), Json::List(rows)));
    out
}

/// The rows as a text table, parameters in display units, and the best row.
fn table(
    result: &SweepResult,
    sweep: &Sweep,
    figure: Figure,
    loaded: &crate::rocket_file::LoadedRocket,
) -> String {
    let paths: Vec<_> = sweep
        .axes()
        .iter()
        .flat_map(|a| a.variable().paths())
        .collect();
    let mut head: Vec<String> = paths.iter().map(common::label).collect();
    head.extend(
        [
            "apogee (m)",
            "at (s)",
            "max v (m/s)",
            "max a (m/s²)",
            "flight (s)",
            "separation (s)",
        ]
        .map(String::from),
    );
    let mut lines: Vec<Vec<String>> = Vec::new();
    for row in &result.rows {
        let mut line: Vec<String> = row
            .values
            .iter()
            .zip(&paths)
            .map(|(v, p)| format!("{}", round(v / common::display_unit(p).1)))
            .collect();
        match &row.outcome {
            Ok(s) => {
                line.extend(common::figures(s).iter().map(|v| match v {
                    Some(v) => format!("{v:.3}"),
                    None => "none".into(),
                }));
                if !s.warnings.is_empty() {
                    line.push(format!("({})", warnings(s)));
                }
            }
            Err(e) => line.push(format!("failed: {e}")),
        }
        lines.push(line);
    }
    let widths: Vec<usize> = (0..head.len())
        .map(|i| {
            lines
                .iter()
                .filter_map(|l| l.get(i))
                .chain(std::iter::once(&head[i]))
                .map(|s| s.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    let fmt_line = |cells: &[String]| -> String {
        let mut s = String::new();
        for (i, c) in cells.iter().enumerate() {
            if i > 0 {
                s.push_str("  ");
            }
            match widths.get(i) {
                Some(&w) if i < head.len() => {
                    let pad = w.saturating_sub(c.chars().count());
                    s.push_str(&" ".repeat(pad));
                    s.push_str(c);
                }
                _ => s.push_str(c),
            }
        }
        s.trim_end().to_owned() + "\n"
    };
    let mut out = format!(
        "{}: {} flights (model {}, integrator {}, {})\n",
        loaded.rocket.name(),
        result.rows.len(),
        loaded.settings.model.as_str(),
        loaded.settings.integrator.as_str(),
        text::integration(&loaded.settings)
    );
    out += &fmt_line(&head);
    for l in &lines {
        out += &fmt_line(l);
    }
    let failed = result.rows.iter().filter(|r| r.outcome.is_err()).count();
    if failed > 0 {
        out += &format!("{failed} point(s) failed (see their rows)\n");
    }
    if let Some(best) = result.best(figure, Goal::Maximize) {
        let at: Vec<String> = best
            .values
            .iter()
            .zip(&paths)
            .map(|(v, p)| {
                let (u, f) = common::display_unit(p);
                format!("{p} = {} {u}", round(v / f))
            })
            .collect();
        let value = best
            .outcome
            .as_ref()
            .ok()
            .and_then(|s| figure.of(s))
            .unwrap_or(f64::NAN);
        out += &format!(
            "largest {}: {value:.3} at {}\n",
            figure.name(),
            at.join(", ")
        );
    }
    out
}

/// `v` to 10 significant digits (no `600.0000000000001` from a unit conversion).
fn round(v: f64) -> f64 {
    format!("{v:.9e}").parse().unwrap_or(v)
}

/// The small print of a sweep's plot.
fn notes(name: &str, sweep: &Sweep, settings: &SimulationSettings) -> Vec<String> {
    let mut notes = vec![format!(
        "{name}; model {}, integrator {}, {}",
        settings.model.as_str(),
        settings.integrator.as_str(),
        text::integration(settings)
    )];
    for a in sweep.axes() {
        if let Variable::Constrained(_) = a.variable() {
            let paths = a.variable().paths();
            if let Some((total, p)) = a.values().first().and_then(|&v| {
                a.variable()
                    .assignments(v)
                    .get(1)
                    .map(|d| (v + d.1, paths[1]))
            }) {
                let (u, f) = common::display_unit(&p);
                notes.push(format!(
                    "{} + {} = {} {u} (fixed total)",
                    paths[0],
                    paths[1],
                    round(total / f)
                ));
            }
        }
    }
    notes
}

/// The figure along the one swept parameter, the best point ringed.
fn curve(result: &SweepResult, axis: &Axis, figure: Figure, notes: Vec<String>) -> ChartFigure {
    let path = axis.variable().paths()[0];
    let scale = common::display_unit(&path).1;
    let mut points: Vec<(f64, f64)> = result
        .rows
        .iter()
        .filter_map(|r| {
            let y = r.outcome.as_ref().ok().and_then(|s| figure.of(s))?;
            Some((r.coordinates[0] / scale, y))
        })
        .collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let markers = if points.len() <= 60 {
        points
            .iter()
            .map(|&(x, y)| Marker {
                x,
                y,
                shape: Shape::Disc,
            })
            .collect()
    } else {
        Vec::new()
    };
    let mut series = vec![Series {
        name: String::new(),
        colour: style::colour(0),
        points,
        markers,
    }];
    if let Some(best) = result.best(figure, Goal::Maximize) {
        if let Some(y) = best.outcome.as_ref().ok().and_then(|s| figure.of(s)) {
            let x = best.coordinates[0] / scale;
            series.push(Series {
                name: format!(
                    "largest: {y:.2} at {} {}",
                    plot::chart::tick(x),
                    common::display_unit(&path).0
                ),
                colour: style::colour(3),
                points: Vec::new(),
                markers: vec![Marker {
                    x,
                    y,
                    shape: Shape::Ring,
                }],
            });
        }
    }
    let x_extent = style::extent(series[0].points.iter().map(|p| p.0));
    let mut chart = Chart::new(common::label(&path), figure_label(figure), series);
    chart.x_range = x_extent.map(|e| style::padded(e, 0.03));
    // A sweep's curve is about its shape: the y axis spans the data, not from zero.
    let y_extent = style::extent(
        chart
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1)),
    );
    chart.y_range = y_extent.map(|e| style::padded(e, 0.08));
    chart.legend = Some(plotters::chart::SeriesLabelPosition::LowerRight);
    ChartFigure {
        title: format!("{} against {path}", figure_label(figure)),
        notes,
        chart,
        size: (1000, 680),
    }
}

/// A figure's axis description with its unit.
pub fn figure_label(figure: Figure) -> String {
    match figure {
        Figure::ApogeeM => "apogee (m)".into(),
        Figure::ApogeeTimeS => "time of apogee (s)".into(),
        Figure::MaxVelocityMS => "largest velocity (m/s)".into(),
        Figure::MaxAccelerationMS2 => "largest acceleration (m/s²)".into(),
        Figure::FlightTimeS => "flight time (s)".into(),
        Figure::SeparationTimeS => "separation time (s)".into(),
    }
}

/// The figure over the grid: the first parameter up, the second across.
fn heat_map(
    result: &SweepResult,
    rows: &Axis,
    cols: &Axis,
    figure: Figure,
    notes: Vec<String>,
) -> HeatMap {
    let (py, px) = (rows.variable().paths()[0], cols.variable().paths()[0]);
    let (sy, sx) = (common::display_unit(&py).1, common::display_unit(&px).1);
    let n = cols.values().len();
    let values: Vec<Vec<Option<f64>>> = result
        .rows
        .chunks(n.max(1))
        .map(|chunk| {
            chunk
                .iter()
                .map(|r| r.outcome.as_ref().ok().and_then(|s| figure.of(s)))
                .collect()
        })
        .collect();
    let best = result
        .best(figure, Goal::Maximize)
        .map(|r| (r.index / n.max(1), r.index % n.max(1)));
    HeatMap {
        title: format!("{} over {py} and {px}", figure_label(figure)),
        notes,
        x_label: common::label(&px),
        y_label: common::label(&py),
        value_label: figure_label(figure),
        x: cols.values().iter().map(|v| v / sx).collect(),
        y: rows.values().iter().map(|v| v / sy).collect(),
        values,
        best,
        size: (1100, 760),
    }
}
