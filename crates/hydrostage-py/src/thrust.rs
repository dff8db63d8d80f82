//! `_core.ThrustRecord` and `_core.thrust`: measured thrust records (read by
//! `hydrostage-config`'s reader, processed by `hydrostage::measured`) and the static test
//! of one stage (`hydrostage::studies::thrust::thrust_test`) with records beside it, as
//! `hydrostage thrust --format json` reports them.

use std::path::PathBuf;

use hydrostage::measured::{
    self, Baseline, HighPass, Processed, Processing, ThrustMetrics, ThrustRecord, Zero,
};
use hydrostage::studies::thrust::thrust_test;
use hydrostage::ValidationError;
use numpy::{IntoPyArray, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors;
use crate::rocket::PyRocket;

/// A measured thrust record: validated samples (s, N) and what its source says of the test.
#[pyclass(frozen, module = "hydrostage._core", name = "ThrustRecord")]
#[derive(Debug, Clone)]
pub struct PyThrustRecord {
    pub record: ThrustRecord,
}

/// A library error about record `name`, named as the CLI names it: `name: message`.
fn of_record(name: &str, e: ValidationError) -> PyErr {
    errors::record_validation(name, e)
}

#[pymethods]
impl PyThrustRecord {
    /// Reads record text (the test-stand format or a CSV); `name` names it in errors and in
    /// the record.
    #[staticmethod]
    fn parse(text: &str, name: &str) -> PyResult<Self> {
        hydrostage_config::parse_thrust_record(text, name)
            .map(|record| Self { record })
            .map_err(errors::from_record)
    }

    /// Reads the record file at `path`, named by its file name (as the CLI names it) unless
    /// `name` is given.
    #[staticmethod]
    #[pyo3(signature = (path, name=None))]
    fn load(path: PathBuf, name: Option<String>) -> PyResult<Self> {
        let name = name.unwrap_or_else(|| {
            path.file_name().map_or_else(
                || path.display().to_string(),
                |n| n.to_string_lossy().into(),
            )
        });
        let text = std::fs::read_to_string(&path).map_err(|e| {
            errors::from_record(hydrostage_config::RecordError {
                name: path.display().to_string(),
                line: None,
                column: None,
                message: format!("cannot be read: {e}"),
            })
        })?;
        Self::parse(&text, &name)
    }

    /// A record from arrays (s, N) and the optional facts of the test, validated by the
    /// library.
    #[staticmethod]
    #[pyo3(signature = (name, time_s, thrust_n, sample_rate_hz=None, water_mass_kg=None, gauge_pressure_pa=None))]
    fn from_arrays(
        name: &str,
        time_s: PyReadonlyArray1<'_, f64>,
        thrust_n: PyReadonlyArray1<'_, f64>,
        sample_rate_hz: Option<f64>,
        water_mass_kg: Option<f64>,
        gauge_pressure_pa: Option<f64>,
    ) -> PyResult<Self> {
        let bad = |e| of_record(name, e);
        let mut record = ThrustRecord::new(
            name,
            time_s.as_array().to_vec(),
            thrust_n.as_array().to_vec(),
        )
        .map_err(bad)?;
        if let Some(v) = sample_rate_hz {
            record = record.with_sample_rate_hz(v).map_err(bad)?;
        }
        if let Some(v) = water_mass_kg {
            record = record.with_water_mass_kg(v).map_err(bad)?;
        }
        if let Some(v) = gauge_pressure_pa {
            record = record.with_gauge_pressure_pa(v).map_err(bad)?;
        }
        Ok(Self { record })
    }

    /// The record's name.
    #[getter]
    fn name(&self) -> &str {
        self.record.name()
    }

    /// Sample times, s.
    #[getter]
    fn time_s<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        self.record.time_s().to_vec().into_pyarray(py)
    }

    /// Thrust, N.
    #[getter]
    fn thrust_n<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        self.record.thrust_n().to_vec().into_pyarray(py)
    }

    /// The sampling rate the source states, Hz.
    #[getter]
    fn sample_rate_hz(&self) -> Option<f64> {
        self.record.sample_rate_hz()
    }

    /// The water mass the source states, kg.
    #[getter]
    fn water_mass_kg(&self) -> Option<f64> {
        self.record.water_mass_kg()
    }

    /// The charge's gauge pressure the source states, Pa.
    #[getter]
    fn gauge_pressure_pa(&self) -> Option<f64> {
        self.record.gauge_pressure_pa()
    }

    /// Processes the record (see [`processing`] for the arguments): a dict of the curve,
    /// what the processing used, and the curve's metrics.
    #[pyo3(signature = (zero_window_s, threshold_n, baseline, high_pass, high_pass_s, moving_average_s))]
    #[allow(clippy::too_many_arguments)]
    fn process<'py>(
        &self,
        py: Python<'py>,
        zero_window_s: f64,
        threshold_n: f64,
        baseline: &str,
        high_pass: &str,
        high_pass_s: Option<f64>,
        moving_average_s: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let settings = processing(
            zero_window_s,
            threshold_n,
            None,
            baseline,
            high_pass,
            high_pass_s,
            moving_average_s,
        )?;
        let (processed, metrics) = py.detach(|| run_processing(&self.record, &settings))?;
        processed_dict(py, &processed, &metrics, 0.0)
    }
}

/// The processing settings: the zero over the record's first `zero_window_s`, the burn's
/// end at `threshold_n` and its start at `start_threshold_n` (`threshold_n` when None), the
/// `baseline` (`none`, `constant`, `linear`), the
/// high-pass correction (`none`; `fit`; `given` with its time constant `high_pass_s`) and
/// the moving average; the post-burn window is the library's default, as in the CLI.
#[allow(clippy::too_many_arguments)]
pub(crate) fn processing(
    zero_window_s: f64,
    threshold_n: f64,
    start_threshold_n: Option<f64>,
    baseline: &str,
    high_pass: &str,
    high_pass_s: Option<f64>,
    moving_average_s: f64,
) -> PyResult<Processing> {
    let baseline = match baseline {
        "none" => Baseline::None,
        "constant" => Baseline::Constant,
        "linear" => Baseline::LinearToPostBurn,
        other => {
            return Err(errors::argument(
                "baseline",
                format!(
                    "`{other}` is not a baseline; expected \"none\", \"constant\" or \"linear\""
                ),
            ))
        }
    };
    let high_pass = match (high_pass, high_pass_s) {
        ("none", _) => HighPass::None,
        ("fit", _) => HighPass::FITTED,
        ("given", Some(time_constant_s)) => HighPass::Given { time_constant_s },
        _ => {
            return Err(errors::argument(
                "high_pass",
                "expected None, \"fit\" or a time constant in seconds".into(),
            ))
        }
    };
    Ok(Processing {
        zero: Zero::Auto {
            first_s: zero_window_s,
        },
        start_threshold_n: start_threshold_n.unwrap_or(threshold_n),
        end_threshold_n: threshold_n,
        baseline,
        moving_average_s,
        high_pass,
        ..Processing::default()
    })
}

/// Processes `record` and reads its metrics; an error names the record.
fn run_processing(
    record: &ThrustRecord,
    settings: &Processing,
) -> PyResult<(Processed, ThrustMetrics)> {
    let name = record.name();
    let processed = measured::process(record, settings).map_err(|e| of_record(name, e))?;
    let metrics = processed.metrics().map_err(|e| of_record(name, e))?;
    Ok((processed, metrics))
}

/// The metrics of a curve as a dict (the CLI's keys, with the threshold, the start and
/// whether the burn ended).
fn metrics_dict<'py>(py: Python<'py>, m: &ThrustMetrics) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("threshold_n", m.threshold_n)?;
    d.set_item("start_s", m.start_s)?;
    d.set_item("burn_time_s", m.burn_time_s)?;
    d.set_item("burn_ended", m.burn_ended)?;
    d.set_item("impulse_n_s", m.impulse_n_s)?;
    d.set_item("peak_thrust_n", m.peak_thrust_n)?;
    d.set_item("peak_thrust_20ms_n", m.peak_thrust_20ms_n)?;
    d.set_item("mean_thrust_n", m.mean_thrust_n)?;
    Ok(d)
}

/// A processed record as a dict; `aligned_s` is added to its times for `aligned_time_s`
/// (the record's burn start put at that time).
fn processed_dict<'py>(
    py: Python<'py>,
    p: &Processed,
    m: &ThrustMetrics,
    aligned_s: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", &p.name)?;
    d.set_item("time_s", p.time_s.clone().into_pyarray(py))?;
    d.set_item("thrust_n", p.thrust_n.clone().into_pyarray(py))?;
    d.set_item("smoothed_n", p.smoothed_n.clone().into_pyarray(py))?;
    let shift = aligned_s - m.start_s;
    let aligned: Vec<f64> = p.time_s.iter().map(|t| t + shift).collect();
    d.set_item("aligned_time_s", aligned.into_pyarray(py))?;
    d.set_item("start_s", p.start_s)?;
    d.set_item("zero_n", p.zero_n)?;
    d.set_item("zero_window_s", p.zero_window_s)?;
    d.set_item("noise_n", p.noise_n)?;
    d.set_item(
        "baseline",
        match p.baseline.kind {
            Baseline::None => "none",
            Baseline::Constant => "constant",
            Baseline::LinearToPostBurn => "linear",
        },
    )?;
    d.set_item("post_burn_level_n", p.baseline.post_burn_level_n)?;
    d.set_item("ramp_end_s", p.baseline.ramp_end_s)?;
    d.set_item("high_pass_time_constant_s", p.high_pass.time_constant_s)?;
    d.set_item(
        "high_pass_fit",
        p.high_pass
            .fit
            .map(|f| (f.time_constant_s, f.from_s, f.to_s, f.depth_n, f.samples)),
    )?;
    d.set_item("moving_average_s", p.settings.moving_average_s)?;
    d.set_item("threshold_n", p.settings.end_threshold_n)?;
    d.set_item("metrics", metrics_dict(py, m)?)?;
    Ok(d)
}

/// Fires `stage` of `rocket` (its own settings) on the stand with the burn threshold
/// `threshold_n`, and processes and compares each of `records` with the processing
/// arguments (as `ThrustRecord.process`): `{"summary_json", "time_s", "thrust_n",
/// "measured": [processed record dict + "rms_error_n"]}`, the summary exactly what
/// `hydrostage thrust --format json` prints.
#[pyfunction]
#[pyo3(signature = (rocket, stage, threshold_n, records, zero_window_s, baseline, high_pass, high_pass_s, moving_average_s, start_threshold_n=None))]
#[allow(clippy::too_many_arguments)]
pub fn thrust<'py>(
    py: Python<'py>,
    rocket: &PyRocket,
    stage: usize,
    threshold_n: f64,
    records: Vec<PyRef<'py, PyThrustRecord>>,
    zero_window_s: f64,
    baseline: &str,
    high_pass: &str,
    high_pass_s: Option<f64>,
    moving_average_s: f64,
    start_threshold_n: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let settings = processing(
        zero_window_s,
        threshold_n,
        start_threshold_n,
        baseline,
        high_pass,
        high_pass_s,
        moving_average_s,
    )?;
    let loaded = &rocket.loaded;
    let records: Vec<ThrustRecord> = records.iter().map(|r| r.record.clone()).collect();
    let (test, measured) = py.detach(|| -> PyResult<_> {
        let test = thrust_test(
            &loaded.rocket,
            stage,
            &loaded.environment,
            &loaded.settings,
            threshold_n,
        )
        .map_err(errors::from_simulation)?;
        let measured = records
            .iter()
            .map(|record| {
                hydrostage_config::thrust::measure(record, &settings, &test)
                    .map_err(|e| of_record(record.name(), e))
            })
            .collect::<PyResult<Vec<_>>>()?;
        Ok((test, measured))
    })?;
    let summary = hydrostage_config::thrust::thrust_json(&test, &loaded.settings, &measured);
    let d = PyDict::new(py);
    d.set_item(
        "summary_json",
        serde_json::to_string(&summary)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?,
    )?;
    d.set_item("time_s", test.time_s.clone().into_pyarray(py))?;
    d.set_item("thrust_n", test.thrust_n.clone().into_pyarray(py))?;
    d.set_item("start_s", test.metrics.start_s)?;
    let list = measured
        .iter()
        .map(|r| {
            let d = processed_dict(py, &r.processed, &r.metrics, test.metrics.start_s)?;
            d.set_item("rms_error_n", r.rms_error_n)?;
            Ok(d)
        })
        .collect::<PyResult<Vec<_>>>()?;
    d.set_item("measured", list)?;
    Ok(d)
}
