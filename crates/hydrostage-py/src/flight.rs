//! `_core.simulate`: one flight, its CLI summary and every branch's time series as arrays.

use hydrostage::{BranchRecord, IntegratorKind, Sample, StageSample};
use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors;
use crate::rocket::PyRocket;

/// The code of a stage's label in `stage_phase`: its index in [`StageSample::LABELS`] (-1:
/// the stage is not part of the body).
fn phase_code(s: &StageSample) -> i8 {
    StageSample::LABELS
        .iter()
        .position(|&l| l == s.label())
        .and_then(|i| i8::try_from(i).ok())
        .unwrap_or(-1)
}

/// The most samples a flight may record over all its branches: about 1.5 GB of arrays for a
/// two-stage rocket (and as much again for the library's record while they are made).
/// Equal to the default `max_steps`, so that a default dopri5 flight, bounded by its steps,
/// passes.
pub const MAX_SAMPLES: f64 = 10_000_000.0;

/// Refuses, before flying, a flight whose record could exceed [`MAX_SAMPLES`]: with
/// `output_interval`, each branch (one per stage at most) records up to `t_max /
/// output_interval` samples; without it, a sample per step, at most `max_steps` over all
/// branches (Euler: also at most `t_max / dt` per branch).
fn check_record_size(loaded: &hydrostage_config::LoadedRocket) -> PyResult<()> {
    let s = &loaded.settings;
    let branches = loaded.rocket.stages().len().max(1) as f64;
    let steps = s.max_steps as f64;
    let (estimate, key, how, fix) = match (s.output_interval, s.integrator) {
        (Some(interval), _) => (
            branches * (s.t_max / interval).ceil(),
            "simulation.output_interval",
            format!(
                "t_max / output_interval = {} s / {interval} s per branch, {branches} branches",
                s.t_max
            ),
            "raise output_interval or lower t_max",
        ),
        (None, IntegratorKind::Euler) => (
            steps.min(branches * (s.t_max / s.dt).ceil()),
            "simulation.dt",
            format!(
                "a sample per step: t_max / dt = {} s / {} s per branch, {branches} branches, \
                 at most max_steps = {}",
                s.t_max, s.dt, s.max_steps
            ),
            "raise dt, lower t_max or set output_interval",
        ),
        (None, IntegratorKind::Dopri5) => (
            steps,
            "simulation.max_steps",
            format!("a sample per step, up to max_steps = {}", s.max_steps),
            "lower max_steps or set output_interval",
        ),
    };
    if estimate > MAX_SAMPLES {
        return Err(errors::argument(
            key,
            format!(
                "the flight could record {estimate:e} samples ({how}), more than the \
                 {MAX_SAMPLES:e} a flight may keep; {fix}"
            ),
        ));
    }
    Ok(())
}

/// Flies `rocket` (its own settings) and returns `{"summary_json": str, "branches": [..]}`:
/// the summary exactly as `hydrostage simulate --format json` prints it, and per branch its
/// name, stage count and one array per quantity (SI, unit in the name).
#[pyfunction]
pub fn simulate<'py>(py: Python<'py>, rocket: &PyRocket) -> PyResult<Bound<'py, PyDict>> {
    let loaded = &rocket.loaded;
    check_record_size(loaded)?;
    let flight = py
        .detach(|| hydrostage::simulate(&loaded.rocket, &loaded.environment, &loaded.settings))
        .map_err(errors::from_simulation)?;
    let comparison = hydrostage_config::paper::is_table1(&loaded.rocket, &loaded.environment)
        .then(|| hydrostage_config::paper::compare(flight.summary.apogee_m));
    let summary = serde_json::to_string(&hydrostage_config::json::summary(
        &flight.summary,
        &loaded.settings,
        comparison,
    ))
    .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    let out = PyDict::new(py);
    out.set_item("summary_json", summary)?;
    let branches = flight
        .record
        .branches
        .iter()
        .map(|b| branch(py, b))
        .collect::<PyResult<Vec<_>>>()?;
    out.set_item("branches", branches)?;
    Ok(out)
}

/// One branch as a dict of arrays: `(n,)` for the body, `(n, stage_count)` for the stages.
fn branch<'py>(py: Python<'py>, b: &BranchRecord) -> PyResult<Bound<'py, PyDict>> {
    let samples = b.samples();
    let n = samples.len();
    let d = PyDict::new(py);
    d.set_item("name", &b.name)?;
    d.set_item("stage_count", b.stage_count)?;
    for (c, name) in Sample::COLUMNS.iter().enumerate() {
        let values: Vec<f64> = samples.iter().map(|s| s.values()[c]).collect();
        d.set_item(*name, values.into_pyarray(py))?;
    }
    let firing: Vec<i64> = samples
        .iter()
        .map(|s| i64::try_from(s.firing_stage).unwrap_or(i64::MAX))
        .collect();
    d.set_item("firing_stage", firing.into_pyarray(py))?;

    let k = b.stage_count;
    // One (n, k) array per column of `StageSample::COLUMNS`, `stage_` before its name; NaN
    // where the stage is not part of the body.
    let mut columns: Vec<Vec<f64>> = StageSample::COLUMNS
        .iter()
        .map(|_| Vec::with_capacity(n * k))
        .collect();
    let mut phase = Vec::with_capacity(n * k);
    for i in 0..n {
        for j in 0..k {
            let stage = b.stage(i, j);
            let values = stage.map_or([f64::NAN; StageSample::COLUMNS.len()], StageSample::values);
            for (column, v) in columns.iter_mut().zip(values) {
                column.push(v);
            }
            phase.push(stage.map_or(-1, phase_code));
        }
    }
    for (name, values) in StageSample::COLUMNS.iter().zip(columns) {
        d.set_item(
            format!("stage_{name}"),
            values.into_pyarray(py).reshape([n, k])?,
        )?;
    }
    d.set_item("stage_phase", phase.into_pyarray(py).reshape([n, k])?)?;
    Ok(d)
}
