//! `_core.fit`: rocket parameters calibrated by least squares to observed flight figures
//! and measured thrust records (`hydrostage::studies::fit`), answered as the JSON text
//! `hydrostage fit --format json` prints (`hydrostage_config::fit_json`, with `model` and
//! `integrator`).

use hydrostage::measured;
use hydrostage::studies::fit::{
    fit as run_fit, FitData, FitSettings, MeasuredCurve, ObservedFigure, ThrustCompare, ThrustData,
};
use hydrostage::studies::{Bounded, Figure, ParamError, ParamPath, Variable};
use pyo3::prelude::*;

use crate::errors;
use crate::rocket::PyRocket;
use crate::thrust::{processing, PyThrustRecord};

/// A parameter to fit as Python gives it.
#[derive(Debug, FromPyObject)]
pub enum VarySpec {
    /// `("stage.1.discharge_coefficient", 0.5, 1.0)`, SI.
    Bounds(String, f64, f64),
    /// `"stage.1.discharge_coefficient=0.5..1"`, as the CLI's `--vary` (units allowed).
    Text(String),
}

/// An observed figure as Python gives it.
#[derive(Debug, FromPyObject)]
pub enum ObservedSpec {
    /// `("apogee_m", 76.67, 0.62)`.
    Triple(String, f64, f64),
    /// `"apogee_m=76.67±0.62"`.
    Text(String),
}

/// `vary[i]` as a bounded variable of `rocket`; errors name `vary[i]`.
fn bounded(spec: &VarySpec, i: usize, rocket: &PyRocket) -> PyResult<Bounded> {
    let key = format!("vary[{i}]");
    let bad = |m: String| errors::argument(&key, m);
    let (path, lower, upper) = match spec {
        VarySpec::Bounds(p, lo, hi) => (
            ParamPath::parse(p).map_err(|e| bad(e.to_string()))?,
            *lo,
            *hi,
        ),
        VarySpec::Text(text) => {
            let form = || {
                bad(format!(
                    "`{text}`: expected PATH=MIN..MAX, e.g. stage.1.discharge_coefficient=0.5..1"
                ))
            };
            let (p, range) = text.split_once('=').ok_or_else(form)?;
            let (lo, hi) = range.split_once("..").ok_or_else(form)?;
            let path = ParamPath::parse(p.trim()).map_err(|e| bad(format!("`{text}`: {e}")))?;
            let lo = hydrostage_config::study::value(&path, lo)
                .map_err(|e| bad(format!("`{text}`: {e}")))?;
            let hi = hydrostage_config::study::value(&path, hi)
                .map_err(|e| bad(format!("`{text}`: {e}")))?;
            (path, lo, hi)
        }
    };
    if matches!(path, ParamPath::Simulation(_)) {
        return Err(bad(format!(
            "`{path}`: a fit calibrates the rocket and its environment, not how the flight is \
             computed"
        )));
    }
    match rocket.scenario().get(&path) {
        Ok(_) | Err(ParamError::Differ { .. }) => {}
        Err(e) => return Err(bad(e.to_string())),
    }
    if !(lower.is_finite() && upper.is_finite() && lower < upper) {
        return Err(bad(format!(
            "{path}: the bounds ({lower}, {upper}) are not allowed: expected finite MIN < MAX \
             ({})",
            path.unit()
        )));
    }
    Ok(Bounded {
        variable: Variable::from(path),
        lower,
        upper,
    })
}

/// `observed[i]` as an observed figure; errors name `observed[i]`.
fn observed(spec: &ObservedSpec, i: usize) -> PyResult<ObservedFigure> {
    let key = format!("observed[{i}]");
    match spec {
        ObservedSpec::Text(text) => {
            hydrostage_config::parse_observed(text).map_err(|m| errors::argument(&key, m))
        }
        ObservedSpec::Triple(name, value, sd) => {
            let figure = Figure::from_name(name).ok_or_else(|| {
                errors::argument(
                    &key,
                    format!(
                        "`{name}` is not a figure; expected one of {}",
                        Figure::ALL.map(Figure::name).join(", ")
                    ),
                )
            })?;
            if !(value.is_finite() && sd.is_finite() && *sd > 0.0) {
                return Err(errors::argument(
                    &key,
                    format!(
                        "{name}: ({value}, {sd}) is not allowed: expected a finite value and a \
                         standard deviation > 0"
                    ),
                ));
            }
            Ok(ObservedFigure {
                figure,
                value: *value,
                sd: *sd,
            })
        }
    }
}

/// Fits `vary` of `rocket` (its own settings) to `observed` figures and `records` of
/// `stage` (processed with the processing arguments, as `ThrustRecord.process`), compared
/// by `compare` (`curve` or `metrics`) with the given standard deviations (None: estimated);
/// the answer is the CLI's JSON text.
#[pyfunction]
#[pyo3(signature = (rocket, vary, observed_figures, records, stage, threshold_n, compare, thrust_sd_n, impulse_sd_n_s, burn_time_sd_s, zero_window_s, baseline, high_pass, high_pass_s, moving_average_s, bootstrap, seed, max_iterations, start_threshold_n=None))]
#[allow(clippy::too_many_arguments)]
pub fn fit(
    py: Python<'_>,
    rocket: &PyRocket,
    vary: Vec<VarySpec>,
    observed_figures: Vec<ObservedSpec>,
    records: Vec<PyRef<'_, PyThrustRecord>>,
    stage: usize,
    threshold_n: f64,
    compare: &str,
    thrust_sd_n: Option<f64>,
    impulse_sd_n_s: Option<f64>,
    burn_time_sd_s: Option<f64>,
    zero_window_s: f64,
    baseline: &str,
    high_pass: &str,
    high_pass_s: Option<f64>,
    moving_average_s: f64,
    bootstrap: usize,
    seed: u64,
    max_iterations: u64,
    start_threshold_n: Option<f64>,
) -> PyResult<String> {
    if vary.is_empty() {
        return Err(errors::argument(
            "vary",
            "nothing to fit: give at least one parameter and its bounds".into(),
        ));
    }
    let bounded = vary
        .iter()
        .enumerate()
        .map(|(i, s)| bounded(s, i, rocket))
        .collect::<PyResult<Vec<_>>>()?;
    let figures = observed_figures
        .iter()
        .enumerate()
        .map(|(i, s)| observed(s, i))
        .collect::<PyResult<Vec<_>>>()?;
    if figures.is_empty() && records.is_empty() {
        return Err(errors::argument(
            "observed",
            "nothing to fit to: give observed figures (\"apogee_m=76.67±0.62\") or \
             thrust_records"
                .into(),
        ));
    }
    let sd_check = |key: &str, v: Option<f64>, allowed_with: &str| -> PyResult<Option<f64>> {
        match v {
            Some(_) if compare != allowed_with => Err(errors::argument(
                key,
                format!("only with compare=\"{allowed_with}\" (this fit compares by {compare})"),
            )),
            Some(x) if !(x.is_finite() && x > 0.0) => Err(errors::argument(
                key,
                format!("{x} is not allowed: expected a standard deviation > 0"),
            )),
            other => Ok(other),
        }
    };
    let thrust_sd_n = sd_check("thrust_sd_n", thrust_sd_n, "curve")?;
    let impulse_sd_n_s = sd_check("impulse_sd_n_s", impulse_sd_n_s, "metrics")?;
    let burn_time_sd_s = sd_check("burn_time_sd_s", burn_time_sd_s, "metrics")?;
    let compare = match compare {
        "curve" => ThrustCompare::Curve { sd_n: thrust_sd_n },
        "metrics" => ThrustCompare::Metrics {
            impulse_sd_n_s,
            burn_time_sd_s,
        },
        other => {
            return Err(errors::argument(
                "compare",
                format!("`{other}` is not allowed: expected \"curve\" or \"metrics\""),
            ))
        }
    };
    let settings = processing(
        zero_window_s,
        threshold_n,
        start_threshold_n,
        baseline,
        high_pass,
        high_pass_s,
        moving_average_s,
    )?;
    let records: Vec<_> = records.iter().map(|r| r.record.clone()).collect();
    let base = rocket.scenario();
    let (model, integrator) = (base.settings.model, base.settings.integrator);
    let fitted = py.detach(|| -> PyResult<_> {
        let thrust = if records.is_empty() {
            None
        } else {
            let curves = records
                .iter()
                .map(|r| {
                    measured::process(r, &settings)
                        .map(MeasuredCurve::from)
                        .map_err(|e| errors::record_validation(r.name(), e))
                })
                .collect::<PyResult<Vec<_>>>()?;
            Some(ThrustData {
                stage,
                threshold_n,
                start_threshold_n,
                records: curves,
                compare,
            })
        };
        let data = FitData { figures, thrust };
        let settings = FitSettings {
            max_iterations,
            bootstrap,
            seed,
            ..FitSettings::default()
        };
        run_fit(&base, &bounded, &data, &settings).map_err(errors::from_study)
    })?;
    let mut v = hydrostage_config::fit_json(&fitted);
    v["model"] = model.as_str().into();
    v["integrator"] = integrator.as_str().into();
    serde_json::to_string(&v).map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
}
