//! `_core.sweep`, `_core.optimize`, `_core.monte_carlo`: `hydrostage::studies` with the GIL
//! released and Ctrl-C honoured ([`crate::run`]); results as NumPy arrays. A sweep or a Monte
//! Carlo can fly one shard of its points (`shard`), and `_core.merge_sweep` /
//! `_core.merge_monte_carlo` put the shards back together with the library's checks.

use std::ops::ControlFlow;

use std::fmt::Display;

use hydrostage::studies::{
    self, Axis, Dispersion, Distribution, DrawFigures, Ellipse, Figure, Goal, Landing,
    MonteCarloPartial, MonteCarloResult, MonteCarloSettings, OptimizeSettings, ParamError,
    ParamPath, PointError, Scenario, Shard, Stats, StudyError, Sweep, SweepResult, SweepRow,
    Uncertain, Variable,
};
use hydrostage::{SimulationError, ValidationError};
use hydrostage_config::partial::{same_study, Study};
use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors;
use crate::rocket::PyRocket;
use crate::run::{interruptible, Cancel};

/// What a study coordinate sets, as Python gives it: a parameter path, or
/// `(free_path, dependent_path, total)` for a fixed-total pair.
#[derive(Debug, FromPyObject)]
pub enum VarSpec {
    /// `"stage.1.water_volume"`.
    Path(String),
    /// `("stage.1.water_volume", "stage.2.water_volume", 0.0009)`.
    Pair(String, String, f64),
}

/// A shard as Python gives it: `(K, N)` or `"K/N"` (K from 1).
#[derive(Debug, FromPyObject)]
pub enum ShardSpec {
    /// `(2, 8)`.
    Pair(i64, i64),
    /// `"2/8"`.
    Text(String),
}

/// The shard `spec` names (the whole study for none).
fn shard(spec: Option<ShardSpec>) -> PyResult<Option<Shard>> {
    let text = match spec {
        None => return Ok(None),
        Some(ShardSpec::Pair(k, n)) => format!("{k}/{n}"),
        Some(ShardSpec::Text(t)) => t,
    };
    text.parse().map(Some).map_err(errors::from_shard)
}

fn path(text: &str) -> PyResult<ParamPath> {
    ParamPath::parse(text).map_err(errors::from_param)
}

/// The variable `spec` names, each of its paths one that `base` has: a path to a stage, a
/// launch tube or a parachute the rocket lacks is refused here, before any flight, rather
/// than failing every point. A `*` path over stages that hold different values is fine (a
/// study sets it).
fn variable(spec: &VarSpec, base: &Scenario) -> PyResult<Variable> {
    let v = match spec {
        VarSpec::Path(p) => Variable::Param(path(p)?),
        VarSpec::Pair(a, b, total) => Variable::fixed_total(path(a)?, path(b)?, *total),
    };
    for p in v.paths() {
        match base.get(&p) {
            Ok(_) | Err(ParamError::Differ { .. }) => {}
            Err(e) => return Err(errors::from_param(e)),
        }
    }
    v.validated().map_err(errors::from_validation)
}

fn figure(name: &str) -> PyResult<Figure> {
    Figure::from_name(name).ok_or_else(|| {
        let names: Vec<_> = Figure::ALL.iter().map(|f| f.name()).collect();
        errors::argument(
            "figure",
            format!(
                "`{name}` is not a figure; expected one of {}",
                names.join(", ")
            ),
        )
    })
}

fn goal(name: &str) -> PyResult<Goal> {
    match name {
        "max" | "maximize" | "maximise" => Ok(Goal::Maximize),
        "min" | "minimize" | "minimise" => Ok(Goal::Minimize),
        other => Err(errors::argument(
            "goal",
            format!("`{other}` is not a goal; expected \"max\" or \"min\""),
        )),
    }
}

fn distribution(kind: &str, p: &[f64]) -> PyResult<Distribution> {
    let want = |n: usize, names: &str| -> PyResult<()> {
        if p.len() == n {
            Ok(())
        } else {
            Err(errors::argument(
                "distribution",
                format!("{kind} takes {n} numbers ({names}), not {}", p.len()),
            ))
        }
    };
    let d = match kind {
        "normal" => {
            want(2, "mean, sd")?;
            Distribution::Normal {
                mean: p[0],
                sd: p[1],
            }
        }
        "uniform" => {
            want(2, "lo, hi")?;
            Distribution::Uniform { lo: p[0], hi: p[1] }
        }
        "truncated_normal" | "truncated-normal" => {
            want(4, "mean, sd, lo, hi")?;
            Distribution::TruncatedNormal {
                mean: p[0],
                sd: p[1],
                lo: p[2],
                hi: p[3],
            }
        }
        other => {
            return Err(errors::argument(
                "distribution",
                format!(
                    "`{other}` is not a distribution; expected normal, uniform or \
                     truncated_normal"
                ),
            ))
        }
    };
    Ok(d)
}

/// The error put in the rows a cancelled sweep skipped (never seen: the caller gets the
/// `KeyboardInterrupt`).
fn interrupted() -> SimulationError {
    SimulationError::Invalid(ValidationError::new(
        "interrupted",
        f64::NAN,
        "an uninterrupted run",
    ))
}

/// Per-point figures of a sweep or a Monte Carlo, as columns.
#[derive(Default)]
struct FigureColumns {
    figures: Vec<Vec<f64>>,
    ok: Vec<bool>,
    no_lift_off: Vec<bool>,
    no_separation: Vec<bool>,
    errors: Vec<(usize, String)>,
}

impl FigureColumns {
    fn new() -> Self {
        Self {
            figures: vec![Vec::new(); Figure::ALL.len()],
            ..Self::default()
        }
    }

    fn push(&mut self, index: usize, outcome: &Result<DrawFigures, SimulationError>) {
        match outcome {
            Ok(f) => {
                for (col, fig) in self.figures.iter_mut().zip(Figure::ALL) {
                    col.push(f.get(fig).unwrap_or(f64::NAN));
                }
                self.ok.push(true);
                self.no_lift_off.push(f.no_lift_off);
                self.no_separation.push(f.no_separation);
            }
            Err(e) => {
                for col in &mut self.figures {
                    col.push(f64::NAN);
                }
                self.ok.push(false);
                self.no_lift_off.push(false);
                self.no_separation.push(false);
                self.errors.push((index, e.to_string()));
            }
        }
    }

    /// Puts `figures` (name → array), `ok`, `no_lift_off`, `no_separation`, `errors`.
    fn into_dict(self, d: &Bound<'_, PyDict>) -> PyResult<()> {
        let py = d.py();
        let figures = PyDict::new(py);
        for (col, fig) in self.figures.into_iter().zip(Figure::ALL) {
            figures.set_item(fig.name(), col.into_pyarray(py))?;
        }
        d.set_item("figures", figures)?;
        d.set_item("ok", self.ok.into_pyarray(py))?;
        d.set_item("no_lift_off", self.no_lift_off.into_pyarray(py))?;
        d.set_item("no_separation", self.no_separation.into_pyarray(py))?;
        d.set_item("errors", self.errors)?;
        Ok(())
    }
}

/// `n × width` values, flat, as a 2-D array.
fn matrix<'py>(
    py: Python<'py>,
    flat: Vec<f64>,
    width: usize,
) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
    let n = flat.len().checked_div(width).unwrap_or(0);
    flat.into_pyarray(py).reshape([n, width])
}

/// Flies every point of one axis, or of a grid of two; `axes` is `[(variable, values)]`;
/// with `shard`, only that shard's points (then `indices`, `shard` and `study` say which).
#[pyfunction]
#[pyo3(signature = (rocket, axes, shard_spec=None))]
pub fn sweep<'py>(
    py: Python<'py>,
    rocket: &PyRocket,
    axes: Vec<(VarSpec, Vec<f64>)>,
    shard_spec: Option<ShardSpec>,
) -> PyResult<Bound<'py, PyDict>> {
    let part = shard(shard_spec)?;
    let base = rocket.scenario();
    let mut built = Vec::with_capacity(axes.len());
    for (spec, values) in axes {
        built.push(Axis::list(variable(&spec, &base)?, values).map_err(errors::from_validation)?);
    }
    let definition = match <[Axis; 2]>::try_from(built) {
        Ok([rows, cols]) => Sweep::Grid { rows, cols },
        Err(mut one) if one.len() == 1 => Sweep::One(one.remove(0)),
        Err(other) => {
            return Err(errors::argument(
                "sweep",
                format!("one or two axes, not {}", other.len()),
            ))
        }
    };
    let cancel = Cancel::default();
    let result = interruptible(py, &cancel, || {
        studies::sweep_shard_with(
            &base,
            &definition,
            part.unwrap_or(Shard::WHOLE),
            |s: &Scenario| {
                if cancel.is_set() {
                    return Err(interrupted());
                }
                s.simulate_summary().map(|f| DrawFigures::of(&f))
            },
            &studies::no_progress,
        )
    })?;
    let d = PyDict::new(py);
    let naxes = result.shape.len();
    let ncols = result.columns.len();
    let mut coordinates = Vec::with_capacity(result.rows.len() * naxes);
    let mut values = Vec::with_capacity(result.rows.len() * ncols);
    let mut figures = FigureColumns::new();
    for row in &result.rows {
        coordinates.extend_from_slice(&row.coordinates);
        values.extend_from_slice(&row.values);
        figures.push(row.index, &row.outcome);
    }
    d.set_item("columns", &result.columns)?;
    d.set_item("shape", &result.shape)?;
    d.set_item("coordinates", matrix(py, coordinates, naxes)?)?;
    d.set_item("values", matrix(py, values, ncols)?)?;
    figures.into_dict(&d)?;
    if let Some(part) = part {
        let indices: Vec<usize> = result.rows.iter().map(|r| r.index).collect();
        d.set_item("indices", indices.into_pyarray(py))?;
        d.set_item("shard", part.to_string())?;
        d.set_item(
            "study",
            to_json(&Study::sweep(&rocket.loaded, &definition))?,
        )?;
    }
    Ok(d)
}

fn to_json(value: &impl serde::Serialize) -> PyResult<String> {
    serde_json::to_string(value)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
}

/// Names part `i` (from 0) as the Python caller counts them.
fn part_name(i: usize) -> String {
    format!("parts[{i}]")
}

/// The order (positions in the list) in which sweep parts concatenate into the whole
/// sweep, after checking that they are every shard of one sweep once: `parts` is
/// `[(study, shard, columns, shape, indices)]` as `sweep` gave them.
#[pyfunction]
#[allow(clippy::type_complexity)]
pub fn merge_sweep(
    parts: Vec<(String, String, Vec<String>, Vec<usize>, Vec<usize>)>,
) -> PyResult<Vec<usize>> {
    let studies = parts
        .iter()
        .enumerate()
        .map(|(i, p)| read_json::<Study>(&p.0, i, "study"))
        .collect::<PyResult<Vec<_>>>()?;
    same_study(&studies.iter().collect::<Vec<_>>(), &part_name).map_err(errors::merge)?;
    if studies.first().is_some_and(|s| s.kind != "sweep") {
        return Err(errors::merge(format!("{} is not a sweep", part_name(0))));
    }
    let mut results = Vec::with_capacity(parts.len());
    for (i, (_, shard_text, columns, shape, indices)) in parts.into_iter().enumerate() {
        let shard: Shard = shard_text
            .parse()
            .map_err(|e: studies::ShardError| errors::merge(format!("{}: {e}", part_name(i))))?;
        let rows = indices
            .into_iter()
            .map(|index| SweepRow {
                index,
                coordinates: Vec::new(),
                values: Vec::new(),
                outcome: Ok::<usize, ()>(i),
            })
            .collect();
        results.push(SweepResult {
            columns,
            shape,
            rows,
            shard,
        });
    }
    let merged = SweepResult::merge(results).map_err(|e| errors::merge(e.describe(&part_name)))?;
    let mut order: Vec<usize> = Vec::new();
    for row in merged.rows {
        if let Ok(i) = row.outcome {
            if order.last() != Some(&i) {
                order.push(i);
            }
        }
    }
    Ok(order)
}

/// Reads part `i`'s `what` from JSON text.
fn read_json<T: serde::de::DeserializeOwned>(text: &str, i: usize, what: &str) -> PyResult<T> {
    serde_json::from_str(text).map_err(|e| errors::merge(format!("{}: {what}: {e}", part_name(i))))
}

/// The best `figure` for `goal` over bounded variables `[(variable, lower, upper)]`:
/// `studies::optimize`, with an objective that also stops on Ctrl-C.
#[pyfunction]
#[pyo3(signature = (rocket, variables, figure_name, goal_name, max_iterations, x_tolerance, f_tolerance))]
#[allow(clippy::too_many_arguments)]
pub fn optimize<'py>(
    py: Python<'py>,
    rocket: &PyRocket,
    variables: Vec<(VarSpec, f64, f64)>,
    figure_name: &str,
    goal_name: &str,
    max_iterations: u64,
    x_tolerance: f64,
    f_tolerance: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let fig = figure(figure_name)?;
    let g = goal(goal_name)?;
    let base = rocket.scenario();
    let mut vars = Vec::with_capacity(variables.len());
    let mut bounds = Vec::with_capacity(variables.len());
    for (spec, lo, hi) in &variables {
        vars.push(variable(spec, &base)?);
        bounds.push((*lo, *hi));
    }
    let settings = OptimizeSettings {
        max_iterations,
        x_tolerance,
        f_tolerance,
    };
    let cancel = Cancel::default();
    // `studies::optimize` with one more check in its objective: a cancelled run fails its
    // next evaluation, which stops argmin. Otherwise the same objective and final flight.
    let result = interruptible(py, &cancel, || -> Result<_, StudyError> {
        let objective = |xs: &[f64]| -> Result<f64, PointError> {
            if cancel.is_set() {
                return Err(PointError::Interrupted);
            }
            let scenario = Variable::apply_all(&vars, &base, xs).map_err(PointError::Invalid)?;
            let summary = scenario.simulate_summary().map_err(PointError::Flight)?;
            fig.of(&summary).ok_or(PointError::NoFigure(fig))
        };
        let optimum =
            studies::optimize_fn(&bounds, objective, g, &settings, &studies::no_progress)?;
        let scenario = Variable::apply_all(&vars, &base, &optimum.values)?;
        let summary = scenario
            .simulate_summary()
            .map_err(|e| StudyError::Evaluation {
                values: optimum.values.clone(),
                error: PointError::Flight(e),
            })?;
        Ok((optimum, scenario, summary))
    })?;
    let (optimum, scenario, summary) = result.map_err(errors::from_study)?;
    let columns: Vec<String> = vars.iter().flat_map(Variable::columns).collect();
    let column_values: Vec<f64> = vars
        .iter()
        .zip(&optimum.values)
        .flat_map(|(v, &x)| v.assignments(x).into_iter().map(|(_, y)| y))
        .collect();
    let comparison = hydrostage_config::paper::is_table1(&scenario.rocket, &scenario.environment)
        .then(|| hydrostage_config::paper::compare(summary.apogee_m));
    let summary_json = serde_json::to_string(&hydrostage_config::json::summary(
        &summary,
        &scenario.settings,
        comparison,
    ))
    .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;

    let d = PyDict::new(py);
    let n = vars.len();
    let mut path_values = Vec::with_capacity(optimum.path.len() * n);
    let mut path_objective = Vec::with_capacity(optimum.path.len());
    for e in &optimum.path {
        path_values.extend_from_slice(&e.values);
        path_objective.push(e.objective);
    }
    d.set_item(
        "variables",
        vars.iter().map(|v| v.to_string()).collect::<Vec<_>>(),
    )?;
    d.set_item("x", optimum.values.clone().into_pyarray(py))?;
    d.set_item("objective", optimum.objective)?;
    d.set_item("evaluations", optimum.evaluations)?;
    d.set_item("iterations", optimum.iterations)?;
    d.set_item("method", optimum.method)?;
    d.set_item("converged", optimum.converged)?;
    d.set_item("columns", columns)?;
    d.set_item("column_values", column_values.into_pyarray(py))?;
    d.set_item("path_x", matrix(py, path_values, n)?)?;
    d.set_item("path_objective", path_objective.into_pyarray(py))?;
    d.set_item("summary_json", summary_json)?;
    d.set_item(
        "rocket",
        PyRocket {
            loaded: hydrostage_config::LoadedRocket {
                rocket: scenario.rocket,
                environment: scenario.environment,
                settings: scenario.settings,
                uncertainty: rocket.loaded.uncertainty.clone(),
            },
        },
    )?;
    Ok(d)
}

fn stats<'py>(py: Python<'py>, s: &Stats) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", &s.name)?;
    d.set_item("count", s.count)?;
    for (k, v) in [
        ("mean", s.mean),
        ("std", s.std),
        ("min", s.min),
        ("max", s.max),
        ("p5", s.p5),
        ("p50", s.p50),
        ("p95", s.p95),
    ] {
        d.set_item(k, v)?;
    }
    Ok(d)
}

fn ellipse<'py>(py: Python<'py>, e: &Ellipse) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("semi_major_m", e.semi_major_m)?;
    d.set_item("semi_minor_m", e.semi_minor_m)?;
    d.set_item("orientation_deg", e.orientation_deg)?;
    Ok(d)
}

/// One branch's landing dispersion, keyed as in `hydrostage montecarlo --format json`'s
/// `landing` (NaN where that has null), with its `branch`.
fn dispersion<'py>(py: Python<'py>, s: &Dispersion) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("branch", &s.branch)?;
    d.set_item("flights", s.flights)?;
    d.set_item("landed", s.landed)?;
    d.set_item("not_landed", s.not_landed)?;
    for (k, v) in [
        ("mean_x_m", s.mean_x_m),
        ("mean_y_m", s.mean_y_m),
        ("mean_range_m", s.mean_range_m),
        ("mean_bearing_deg", s.mean_bearing_deg),
        ("sd_x_m", s.sd_x_m),
        ("sd_y_m", s.sd_y_m),
        ("covariance_xy_m2", s.covariance_xy_m2),
        ("correlation", s.correlation),
    ] {
        d.set_item(k, v)?;
    }
    d.set_item("ellipse_1sigma", ellipse(py, &s.ellipse_1sigma)?)?;
    d.set_item("ellipse_95", ellipse(py, &s.ellipse_95)?)?;
    d.set_item("cep_m", s.cep_m)?;
    Ok(d)
}

/// `samples` flights with `uncertain = [(variable, kind, params)]` drawn afresh for each
/// (seeded); every sample's inputs, figures and landing points kept when `keep_samples`;
/// with `shard`, only that shard's samples (then `partial` holds what `merge_monte_carlo`
/// needs, as JSON).
#[pyfunction]
#[pyo3(signature = (rocket, uncertain, samples, seed, chunk_size, percentile_relative_accuracy, keep_samples, shard_spec=None))]
#[allow(clippy::too_many_arguments)]
pub fn monte_carlo<'py>(
    py: Python<'py>,
    rocket: &PyRocket,
    uncertain: Vec<(VarSpec, String, Vec<f64>)>,
    samples: usize,
    seed: u64,
    chunk_size: usize,
    percentile_relative_accuracy: f64,
    keep_samples: bool,
    shard_spec: Option<ShardSpec>,
) -> PyResult<Bound<'py, PyDict>> {
    let part = shard(shard_spec)?;
    let base = rocket.scenario();
    let mut inputs = Vec::with_capacity(uncertain.len());
    for (spec, kind, params) in &uncertain {
        inputs.push(Uncertain {
            variable: variable(spec, &base)?,
            distribution: distribution(kind, params)?,
        });
    }
    let settings = MonteCarloSettings {
        samples,
        seed,
        chunk_size,
        percentile_relative_accuracy,
        shard: part.unwrap_or(Shard::WHOLE),
    };
    let cancel = Cancel::default();
    let (result, kept, values, landings) = interruptible(py, &cancel, || {
        let mut kept = FigureColumns::new();
        let mut values = Vec::new();
        // Per branch, each sample's (x, y), flat; NaN where it did not land.
        let mut landings: Vec<Vec<f64>> = Vec::new();
        let mut sink = |s: &studies::Draw| {
            if cancel.is_set() {
                return ControlFlow::Break(());
            }
            if keep_samples {
                values.extend_from_slice(&s.values);
                kept.push(s.index, &s.outcome);
                landings.resize(s.landings.len(), Vec::new());
                for (column, l) in landings.iter_mut().zip(&s.landings) {
                    match l {
                        Landing::At { x_m, y_m } => column.extend([*x_m, *y_m]),
                        Landing::Absent | Landing::NotLanded => {
                            column.extend([f64::NAN, f64::NAN]);
                        }
                    }
                }
            }
            ControlFlow::Continue(())
        };
        let result = studies::monte_carlo(
            &base,
            &inputs,
            &settings,
            &studies::no_progress,
            Some(&mut sink),
        );
        (result, kept, values, landings)
    })?;
    let result = result.map_err(errors::from_study)?;
    let d = monte_carlo_dict(py, &result)?;
    if keep_samples {
        let width = result.columns.len();
        d.set_item("values", matrix(py, values, width)?)?;
        kept.into_dict(&d)?;
        let points = PyDict::new(py);
        for (k, name) in result.branches().into_iter().enumerate() {
            // A run of no samples hands the sink none: its columns are empty.
            let column = landings.get(k).cloned().unwrap_or_default();
            points.set_item(name, matrix(py, column, 2)?)?;
        }
        d.set_item("landings", points)?;
    }
    if let Some(part) = part {
        let partial = serde_json::json!({
            "study": Study::monte_carlo(&rocket.loaded, &inputs),
            "result": result.partial(),
        });
        d.set_item("shard", part.to_string())?;
        d.set_item("partial", partial.to_string())?;
    }
    Ok(d)
}

/// The whole Monte Carlo from every shard's `partial` (as `monte_carlo` gave them), checked
/// and merged exactly: the counts and statistics that `monte_carlo` gives for the whole run.
#[pyfunction]
pub fn merge_monte_carlo<'py>(
    py: Python<'py>,
    partials: Vec<String>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut studies = Vec::with_capacity(partials.len());
    let mut results = Vec::with_capacity(partials.len());
    for (i, text) in partials.iter().enumerate() {
        let value: serde_json::Value = read_json(text, i, "partial")?;
        studies.push(read_json::<Study>(
            &value["study"].to_string(),
            i,
            "partial.study",
        )?);
        results.push(read_json::<MonteCarloPartial>(
            &value["result"].to_string(),
            i,
            "partial.result",
        )?);
    }
    same_study(&studies.iter().collect::<Vec<_>>(), &part_name).map_err(errors::merge)?;
    let merged =
        MonteCarloPartial::merge(results).map_err(|e| errors::merge(e.describe(&part_name)))?;
    monte_carlo_dict(py, &merged)
}

/// A Monte Carlo's counts and statistics as a dict.
fn monte_carlo_dict<'py, E: Display>(
    py: Python<'py>,
    result: &MonteCarloResult<E>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("samples", result.samples)?;
    d.set_item("succeeded", result.succeeded)?;
    d.set_item("failures", result.failures)?;
    d.set_item("invalid_inputs", result.invalid_inputs)?;
    d.set_item(
        "first_failure",
        result
            .first_failure
            .as_ref()
            .map(|(i, e)| (*i, e.to_string())),
    )?;
    d.set_item("no_lift_off_count", result.no_lift_off)?;
    d.set_item("no_separation_count", result.no_separation)?;
    d.set_item("seed", result.seed)?;
    d.set_item(
        "percentile_relative_accuracy",
        result.percentile_relative_accuracy,
    )?;
    d.set_item("columns", &result.columns)?;
    let input_stats = result
        .inputs
        .iter()
        .map(|s| stats(py, s))
        .collect::<PyResult<Vec<_>>>()?;
    d.set_item("input_stats", input_stats)?;
    let figure_stats = result
        .figures
        .iter()
        .map(|s| stats(py, s))
        .collect::<PyResult<Vec<_>>>()?;
    d.set_item("figure_stats", figure_stats)?;
    let landing = result
        .dispersion
        .iter()
        .map(|s| dispersion(py, s))
        .collect::<PyResult<Vec<_>>>()?;
    d.set_item("dispersion", landing)?;
    Ok(d)
}
