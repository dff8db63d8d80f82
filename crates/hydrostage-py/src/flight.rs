//! `_core.simulate`: one flight, its CLI summary and every branch's time series as arrays.

use hydrostage::{BranchRecord, IntegratorKind, RecordDriver, Sample, StageSample};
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

/// The most samples a flight may record over all its branches: about 1.6 GB of arrays for a
/// two-stage rocket (and as much again for the library's record while they are made).
/// Above the default `max_steps` of 10 million by room for the closed-form coasts' samples
/// (one every 0.01 s of `t_max` a branch), so that a default dopri5 flight, bounded by its
/// steps, passes.
pub const MAX_SAMPLES: f64 = 11_000_000.0;

/// Refuses, before flying, a flight whose record could exceed [`MAX_SAMPLES`]
/// ([`SimulationSettings::record_bound`](hydrostage::SimulationSettings::record_bound)),
/// naming the setting that drives the bound.
fn check_record_size(loaded: &hydrostage_config::LoadedRocket) -> PyResult<()> {
    let s = &loaded.settings;
    let stages = loaded.rocket.stages().len();
    let branches = stages.max(1);
    let bound = s.record_bound(stages);
    if bound.samples <= MAX_SAMPLES {
        return Ok(());
    }
    let (how, fix) = match (bound.driver, s.output_interval) {
        (RecordDriver::OutputInterval, Some(interval)) => (
            format!(
                "t_max / output_interval = {} s / {interval} s per branch, {branches} branches",
                s.t_max
            ),
            "raise output_interval or lower t_max",
        ),
        (RecordDriver::Dt, _) => (
            format!(
                "a sample per step: t_max / dt = {} s / {} s per branch, {branches} branches, \
                 at most max_steps = {}",
                s.t_max, s.dt, s.max_steps
            ),
            "raise dt, lower t_max or set output_interval",
        ),
        (RecordDriver::MaxSteps, _) if s.integrator == IntegratorKind::Euler => (
            format!(
                "a sample per step, up to max_steps = {} (t_max / dt = {} s / {} s per branch, \
                 {branches} branches)",
                s.max_steps, s.t_max, s.dt
            ),
            "lower max_steps, raise dt or set output_interval",
        ),
        _ => (
            format!(
                "a sample per step, up to max_steps = {}, and a closed-form coast's sample \
                 every 0.01 s of t_max = {} s per branch, {branches} branches",
                s.max_steps, s.t_max
            ),
            "lower max_steps or t_max, or set output_interval",
        ),
    };
    Err(errors::argument(
        bound.driver.field(),
        format!(
            "the flight could record {:e} samples ({how}), more than the {MAX_SAMPLES:e} a \
             flight may keep; {fix}",
            bound.samples
        ),
    ))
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
