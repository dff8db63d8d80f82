//! `POST /api/fit`: rocket parameters calibrated by least squares to observed flight
//! figures and measured thrust records (the library's `studies::fit`), as `hydrostage fit
//! --format json` reports them.

use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::State;
use axum::response::Response;
use hydrostage::measured;
use hydrostage::studies::fit::{
    fit, FitData, FitSettings, MeasuredCurve, ObservedFigure, ThrustCompare, ThrustData,
};
use hydrostage::studies::{Bounded, Figure, ParamPath, Scenario, Variable};
use hydrostage::{IntegratorKind, ModelKind};
use hydrostage_config::study::quantity as quantity_of;
use hydrostage_config::units::Quantity;
use serde_json::{Map, Value};

use crate::app::App;
use crate::error::ApiError;
use crate::flight::{encode, json_response};
use crate::limits::Limits;
use crate::request::{self, count, object, param_path, quantity, required};
use crate::studies::fitting;
use crate::thrust::processing;

/// Most bootstrap replicates one request may ask for (each refits every parameter).
pub const MAX_BOOTSTRAP: u64 = 1000;

/// `POST /api/fit`: `{"rocket", "vary": [{"path", "lower", "upper"}] or ["PATH=MIN..MAX"],
/// "observed": ["apogee_m=76.67±0.62"] or [{"figure", "value", "sd"}], "thrust": {"stage",
/// "threshold_n", "records": [{"name", "text"}], "processing", "compare": "curve" |
/// "metrics", "thrust_sd_n", "impulse_sd_n_s", "burn_time_sd_s"}, "bootstrap", "seed",
/// "max_iterations", "model", "integrator"}`; the answer is
/// [`hydrostage_config::fit_json`] with `model` and `integrator`. With thrust records the
/// refined model unless `model` says otherwise, as for the CLI.
pub async fn fit_route(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let value = request::json(body)?;
    let limits = app.limits().clone();
    let bytes = app.study(move || run_fit(&value, &limits)).await?;
    Ok(json_response(bytes))
}

fn choice<T: Copy>(
    value: &Value,
    field: &str,
    all: &[T],
    name: impl Fn(T) -> &'static str,
) -> Result<T, ApiError> {
    let given = request::string(value, field)?;
    all.iter()
        .copied()
        .find(|&k| name(k) == given)
        .ok_or_else(|| {
            ApiError::field(
                field,
                format!(
                    "`{given}`: expected one of {}",
                    all.iter().map(|&k| name(k)).collect::<Vec<_>>().join(", ")
                ),
            )
        })
}

/// A list at `field`, of 1 to `max` items.
fn list<'a>(
    value: &'a Value,
    field: &str,
    what: &str,
    max: usize,
) -> Result<&'a [Value], ApiError> {
    let items = value
        .as_array()
        .ok_or_else(|| ApiError::field(field, format!("{value}: expected an array of {what}")))?;
    count(&Value::from(items.len()), field, 1, max as u64)?;
    Ok(items)
}

/// One `vary` item: `{"path", "lower", "upper"}` (numbers in SI or strings with units) or
/// the CLI's `"PATH=MIN..MAX"`.
fn bounded(item: &Value, at: &str, base: &Scenario) -> Result<Bounded, ApiError> {
    let path_field = format!("{at}.path");
    let (path, lower, upper, upper_field) = match item {
        Value::String(text) => {
            let bad = |m: String| ApiError::field(at, format!("`{text}`: {m}"));
            let Some((path, range)) = text.split_once('=') else {
                return Err(bad(
                    "expected PATH=MIN..MAX, e.g. stage.1.discharge_coefficient=0.5..1".into(),
                ));
            };
            let path = ParamPath::parse(path.trim()).map_err(|e| bad(e.to_string()))?;
            let Some((lo, hi)) = range.split_once("..") else {
                return Err(bad(
                    "expected PATH=MIN..MAX, e.g. stage.1.discharge_coefficient=0.5..1".into(),
                ));
            };
            let lo = hydrostage_config::study::value(&path, lo).map_err(bad)?;
            let hi = hydrostage_config::study::value(&path, hi).map_err(bad)?;
            let path = fitting(path, base, at)?;
            (path, lo, hi, at.to_owned())
        }
        _ => {
            let m = object(item, at, &["path", "lower", "upper"])?;
            let path = fitting(
                param_path(required(m, at, "path")?, &path_field)?,
                base,
                &path_field,
            )?;
            let kind = quantity_of(&path);
            let lower = quantity(required(m, at, "lower")?, &format!("{at}.lower"), kind)?;
            let upper = quantity(required(m, at, "upper")?, &format!("{at}.upper"), kind)?;
            (path, lower, upper, format!("{at}.upper"))
        }
    };
    if matches!(path, ParamPath::Simulation(_)) {
        return Err(ApiError::field(
            if item.is_string() { at } else { &path_field },
            format!(
                "`{path}`: a fit calibrates the rocket and its environment, not how the flight \
                 is computed"
            ),
        ));
    }
    if lower.partial_cmp(&upper) != Some(std::cmp::Ordering::Less) {
        return Err(ApiError::field(
            upper_field,
            format!("{upper}: expected more than lower = {lower} (SI)"),
        ));
    }
    Ok(Bounded {
        variable: Variable::from(path),
        lower,
        upper,
    })
}

/// One `observed` item: `"FIGURE=VALUE±SD"` or `{"figure", "value", "sd"}`.
fn observed(item: &Value, at: &str) -> Result<ObservedFigure, ApiError> {
    if let Value::String(text) = item {
        return hydrostage_config::parse_observed(text).map_err(|m| ApiError::field(at, m));
    }
    let m = object(item, at, &["figure", "value", "sd"])?;
    let figure_field = format!("{at}.figure");
    let name = request::string(required(m, at, "figure")?, &figure_field)?;
    let figure = Figure::from_name(name).ok_or_else(|| {
        ApiError::field(
            &figure_field,
            format!(
                "`{name}`: expected one of {}",
                Figure::ALL.map(Figure::name).join(", ")
            ),
        )
    })?;
    let value = quantity(
        required(m, at, "value")?,
        &format!("{at}.value"),
        Quantity::Dimensionless,
    )?;
    let sd_field = format!("{at}.sd");
    let sd = quantity(required(m, at, "sd")?, &sd_field, Quantity::Dimensionless)?;
    if sd <= 0.0 {
        return Err(ApiError::field(sd_field, format!("{sd}: expected > 0")));
    }
    Ok(ObservedFigure { figure, value, sd })
}

/// An optional standard deviation (> 0) at `thrust.key`, allowed only with `compare`
/// `allowed_with`.
fn sd(
    map: &Map<String, Value>,
    key: &str,
    compare: &str,
    allowed_with: &str,
) -> Result<Option<f64>, ApiError> {
    let Some(v) = map.get(key) else {
        return Ok(None);
    };
    let field = format!("thrust.{key}");
    if compare != allowed_with {
        return Err(ApiError::field(
            field,
            format!("only with \"compare\": \"{allowed_with}\" (this fit compares by {compare})"),
        ));
    }
    let x = quantity(v, &field, Quantity::Dimensionless)?;
    if x <= 0.0 {
        return Err(ApiError::field(field, format!("{x}: expected > 0")));
    }
    Ok(Some(x))
}

/// The request's `thrust`: the records read and processed, each error naming its record.
fn thrust(value: &Value, stages: usize, limits: &Limits) -> Result<ThrustData, ApiError> {
    let at = "thrust";
    let map = object(
        value,
        at,
        &[
            "stage",
            "threshold_n",
            "start_threshold_n",
            "records",
            "processing",
            "compare",
            "thrust_sd_n",
            "impulse_sd_n_s",
            "burn_time_sd_s",
        ],
    )?;
    let stage = match map.get("stage") {
        None => 1,
        Some(v) => count(v, "thrust.stage", 1, stages as u64)? as usize,
    };
    let threshold_n = match map.get("threshold_n") {
        None => 5.0,
        Some(v) => quantity(v, "thrust.threshold_n", Quantity::Dimensionless)?,
    };
    let start_threshold_n = match map.get("start_threshold_n") {
        None | Some(Value::Null) => None,
        Some(v) => Some(quantity(
            v,
            "thrust.start_threshold_n",
            Quantity::Dimensionless,
        )?),
    };
    let mut settings = processing(map.get("processing"), threshold_n).map_err(|e| e.within(at))?;
    if let Some(start) = start_threshold_n {
        settings.start_threshold_n = start;
    }
    let compare_name = match map.get("compare") {
        None => "curve",
        Some(v) => match request::string(v, "thrust.compare")? {
            c @ ("curve" | "metrics") => c,
            other => {
                return Err(ApiError::field(
                    "thrust.compare",
                    format!("`{other}`: expected `curve` or `metrics`"),
                ))
            }
        },
    };
    let compare = if compare_name == "curve" {
        ThrustCompare::Curve {
            sd_n: sd(map, "thrust_sd_n", compare_name, "curve")?,
        }
    } else {
        ThrustCompare::Metrics {
            impulse_sd_n_s: sd(map, "impulse_sd_n_s", compare_name, "metrics")?,
            burn_time_sd_s: sd(map, "burn_time_sd_s", compare_name, "metrics")?,
        }
    };
    // A standard deviation of the other comparison is refused, not ignored.
    if compare_name == "curve" {
        for key in ["impulse_sd_n_s", "burn_time_sd_s"] {
            sd(map, key, compare_name, "metrics")?;
        }
    } else {
        sd(map, "thrust_sd_n", compare_name, "curve")?;
    }
    let items = list(
        required(map, at, "records")?,
        "thrust.records",
        "{\"name\", \"text\"} records",
        limits.thrust_records,
    )?;
    let records = items
        .iter()
        .enumerate()
        .map(|(i, item)| {
            let at = format!("thrust.records.{}", i + 1);
            let m = object(item, &at, &["name", "text"])?;
            let name = request::string(required(m, &at, "name")?, &format!("{at}.name"))?;
            let text = request::string(required(m, &at, "text")?, &format!("{at}.text"))?;
            let field =
                |e: &dyn std::fmt::Display| ApiError::field(format!("{at}.text"), e.to_string());
            let rec = hydrostage_config::parse_thrust_record(text, name).map_err(|e| field(&e))?;
            measured::process(&rec, &settings)
                .map(MeasuredCurve::from)
                .map_err(|e| field(&e))
        })
        .collect::<Result<Vec<_>, ApiError>>()?;
    Ok(ThrustData {
        stage,
        threshold_n,
        start_threshold_n,
        records,
        compare,
    })
}

fn run_fit(value: &Value, limits: &Limits) -> Result<Vec<u8>, ApiError> {
    let map = object(
        value,
        "",
        &[
            "rocket",
            "vary",
            "observed",
            "thrust",
            "bootstrap",
            "seed",
            "max_iterations",
            "model",
            "integrator",
        ],
    )?;
    let rocket = required(map, "", "rocket")?;
    let mut loaded = request::rocket(rocket, limits)?;
    // With thrust records, the refined model unless `model` says otherwise, as for
    // `hydrostage fit`: a thrust curve shows what the paper's model leaves out.
    match map.get("model") {
        Some(v) => loaded.settings.model = choice(v, "model", &ModelKind::ALL, ModelKind::as_str)?,
        None if map.contains_key("thrust") => loaded.settings.model = ModelKind::Refined,
        None => {}
    }
    if let Some(v) = map.get("integrator") {
        loaded.settings.integrator = choice(
            v,
            "integrator",
            &IntegratorKind::ALL,
            IntegratorKind::as_str,
        )?;
    }
    loaded.settings = loaded
        .settings
        .validated()
        .map_err(|e| ApiError::field(e.field.clone(), e.to_string()))?;
    request::hold(rocket, &mut loaded, limits)?;
    let stages = loaded.rocket.stages().len();
    let (model, integrator) = (loaded.settings.model, loaded.settings.integrator);
    let mut base = Scenario::new(loaded.rocket, loaded.environment, loaded.settings);

    let vary = list(
        required(map, "", "vary")?,
        "vary",
        "{path, lower, upper} or \"PATH=MIN..MAX\"",
        limits.optimize_variables,
    )?;
    let bounded = vary
        .iter()
        .enumerate()
        .map(|(i, v)| bounded(v, &format!("vary.{}", i + 1), &base))
        .collect::<Result<Vec<_>, _>>()?;
    let figures = match map.get("observed") {
        None => Vec::new(),
        Some(Value::Array(items)) => items
            .iter()
            .enumerate()
            .map(|(i, v)| observed(v, &format!("observed.{}", i + 1)))
            .collect::<Result<Vec<_>, _>>()?,
        Some(v) => {
            return Err(ApiError::field(
                "observed",
                format!("{v}: expected an array of \"FIGURE=VALUE±SD\" or {{figure, value, sd}}"),
            ))
        }
    };
    let thrust = map
        .get("thrust")
        .map(|v| thrust(v, stages, limits))
        .transpose()?;
    if figures.is_empty() && thrust.is_none() {
        return Err(ApiError::field(
            "observed",
            "nothing to fit to: give `observed` figures (\"apogee_m=76.67±0.62\") or \
             `thrust` records",
        ));
    }
    let max_iterations = match map.get("max_iterations") {
        Some(v) => count(v, "max_iterations", 1, limits.optimize_iterations)?,
        None => FitSettings::default()
            .max_iterations
            .min(limits.optimize_iterations),
    };
    let bootstrap = match map.get("bootstrap") {
        Some(v) => count(v, "bootstrap", 0, MAX_BOOTSTRAP)?,
        None => 0,
    };
    let seed = match map.get("seed") {
        Some(v) => count(v, "seed", 0, u64::MAX)?,
        None => 0,
    };
    // Each Levenberg–Marquardt step flies a Jacobian (one flight a parameter) and a trial
    // or two; each bootstrap replicate fits again.
    let n = bounded.len() as u64;
    let evaluations = (max_iterations * (n + 2) + n + 2) * (bootstrap + 1);
    let flights = usize::try_from(evaluations).unwrap_or(usize::MAX);
    let share = limits.study_budget(
        std::iter::repeat_n(base.settings, flights),
        flights,
        "max_iterations",
        "use fewer iterations or bootstrap replicates, a larger simulation.dt or a smaller \
         simulation.t_max",
    )?;
    if base.settings.integrator == IntegratorKind::Dopri5 {
        base.settings.max_steps = base.settings.max_steps.min(share);
    }
    let settings = FitSettings {
        max_iterations,
        bootstrap: usize::try_from(bootstrap).unwrap_or(usize::MAX),
        seed,
        ..FitSettings::default()
    };
    let data = FitData { figures, thrust };
    let result = fit(&base, &bounded, &data, &settings)?;
    let mut v = hydrostage_config::fit_json(&result);
    v["model"] = model.as_str().into();
    v["integrator"] = integrator.as_str().into();
    encode(&v)
}
