//! `POST /api/thrust`: one stage's static test, with measured records beside it.

use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::State;
use axum::response::Response;
use hydrostage::measured::{self, Baseline, HighPass, Processing, Zero};
use hydrostage::studies::thrust::{thrust_test, ThrustTest, DEFAULT_SPACING};
use hydrostage::ModelKind;
use hydrostage_config::thrust::{measured_json, thrust_json, MeasuredThrust};
use hydrostage_config::units::Quantity;
use serde_json::{Map, Value};

use crate::app::App;
use crate::error::ApiError;
use crate::flight::{encode, json_response};
use crate::request::{self, count, object, quantity, required};

/// Points of each curve in the answer, at most (every `stride`-th sample and the last).
pub const CURVE_POINTS: usize = 2000;

/// Every `stride`-th point of `(t, f)` and its last, at most about `max` of them.
fn thinned(t: &[f64], f: &[f64], max: usize) -> (Vec<f64>, Vec<f64>) {
    let n = t.len();
    let stride = n.div_ceil(max.max(1)).max(1);
    (0..n)
        .filter(|&i| i % stride == 0 || i + 1 == n)
        .map(|i| (t[i], f[i]))
        .unzip()
}

/// A number of seconds, or the default when it is missing.
fn seconds(map: &Map<String, Value>, at: &str, key: &str, default: f64) -> Result<f64, ApiError> {
    map.get(key).map_or(Ok(default), |v| {
        quantity(v, &request::join(at, key), Quantity::Time)
    })
}

/// The request's `processing` (every key optional, as the CLI's defaults), with the
/// start and end thresholds `threshold_n`.
pub(crate) fn processing(value: Option<&Value>, threshold_n: f64) -> Result<Processing, ApiError> {
    let empty = Value::Object(Map::new());
    let at = "processing";
    let map = object(
        value.unwrap_or(&empty),
        at,
        &["zero_window_s", "baseline", "high_pass", "moving_average_s"],
    )?;
    let baseline = match map.get("baseline") {
        None => Baseline::None,
        Some(v) => match request::string(v, "processing.baseline")? {
            "none" => Baseline::None,
            "constant" => Baseline::Constant,
            "linear" => Baseline::LinearToPostBurn,
            other => {
                return Err(ApiError::field(
                    "processing.baseline",
                    format!("`{other}`: expected `none`, `constant` or `linear`"),
                ))
            }
        },
    };
    let high_pass = match map.get("high_pass") {
        None | Some(Value::Null) => HighPass::None,
        Some(Value::String(s)) if s == "fit" => HighPass::FITTED,
        Some(v @ Value::Number(_)) => HighPass::Given {
            time_constant_s: quantity(v, "processing.high_pass", Quantity::Time)?,
        },
        Some(v) => {
            return Err(ApiError::field(
                "processing.high_pass",
                format!("{v}: expected null, `fit` or a time constant in seconds (e.g. 0.3)"),
            ))
        }
    };
    Ok(Processing {
        zero: Zero::Auto {
            first_s: seconds(map, at, "zero_window_s", 0.25)?,
        },
        start_threshold_n: threshold_n,
        end_threshold_n: threshold_n,
        baseline,
        moving_average_s: seconds(map, at, "moving_average_s", measured::PEAK_WINDOW_S)?,
        high_pass,
        ..Processing::default()
    })
}

/// Reads, processes and compares record `i` (from 0) of `measured`.
fn record(
    item: &Value,
    i: usize,
    settings: &Processing,
    test: &ThrustTest,
) -> Result<MeasuredThrust, ApiError> {
    let at = format!("measured.{}", i + 1);
    let map = object(item, &at, &["name", "text"])?;
    let name = request::string(required(map, &at, "name")?, &format!("{at}.name"))?;
    let text = request::string(required(map, &at, "text")?, &format!("{at}.text"))?;
    let field = |e: &dyn std::fmt::Display| ApiError::field(format!("{at}.text"), e.to_string());
    let rec = hydrostage_config::parse_thrust_record(text, name).map_err(|e| field(&e))?;
    hydrostage_config::thrust::measure(&rec, settings, test).map_err(|e| field(&e))
}

/// `POST /api/thrust`: `{"rocket", "stage": 1, "threshold_n": 5, "start_threshold_n"
/// (a record's burn start; `threshold_n` when absent), "model", "measured": [{"name",
/// "text"}], "processing": {...}}`. The answer has the keys of `hydrostage thrust
/// --format json` ([`thrust_json`]), the predicted curve (`time_s`, `thrust_n`) and, for
/// each record, its curve aligned so that its burn starts when the prediction's does, each
/// curve at most [`CURVE_POINTS`] points. The refined model unless `model` says otherwise.
pub async fn thrust(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let value = request::json(body)?;
    let map = object(
        &value,
        "",
        &[
            "rocket",
            "stage",
            "threshold_n",
            "start_threshold_n",
            "model",
            "measured",
            "processing",
        ],
    )?
    .clone();
    let limits = app.limits().clone();
    let mut loaded = request::rocket(required(&map, "", "rocket")?, &limits)?;
    loaded.settings.model = match map.get("model") {
        None => ModelKind::Refined,
        Some(v) => {
            let name = request::string(v, "model")?;
            ModelKind::from_name(name).ok_or_else(|| {
                ApiError::field(
                    "model",
                    format!(
                        "`{name}`: expected one of {}",
                        ModelKind::ALL.map(ModelKind::as_str).join(", ")
                    ),
                )
            })?
        }
    };
    let stages = loaded.rocket.stages().len();
    let stage = match map.get("stage") {
        None => 1,
        Some(v) => count(v, "stage", 1, stages as u64)? as usize,
    };
    let threshold_n = match map.get("threshold_n") {
        None => 5.0,
        Some(v) => quantity(v, "threshold_n", Quantity::Dimensionless)?,
    };
    let mut settings = processing(map.get("processing"), threshold_n)?;
    match map.get("start_threshold_n") {
        None | Some(Value::Null) => {}
        Some(v) => {
            let start = quantity(v, "start_threshold_n", Quantity::Dimensionless)?;
            if !(start.is_finite() && start > 0.0) {
                return Err(ApiError::field(
                    "start_threshold_n",
                    format!("{start}: expected a thrust > 0 N"),
                ));
            }
            settings.start_threshold_n = start;
        }
    }
    let items = match map.get("measured") {
        None => Vec::new(),
        Some(Value::Array(items)) => {
            count(
                &Value::from(items.len()),
                "measured",
                0,
                limits.thrust_records as u64,
            )?;
            items.clone()
        }
        Some(v) => {
            return Err(ApiError::field(
                "measured",
                format!("{v}: expected an array of {{\"name\", \"text\"}} records"),
            ))
        }
    };
    // The curve as thrust_test samples it: its record is weighed on that grid.
    let grid = hydrostage::SimulationSettings {
        output_interval: Some(loaded.settings.output_interval.unwrap_or(DEFAULT_SPACING)),
        ..loaded.settings
    };
    loaded.settings = grid;
    request::hold(&value["rocket"], &mut loaded, &limits)?;
    let weight = limits.weigh(&grid, 1);
    let bytes = app
        .flight(weight, move || {
            let test = thrust_test(
                &loaded.rocket,
                stage,
                &loaded.environment,
                &loaded.settings,
                threshold_n,
            )?;
            let records = items
                .iter()
                .enumerate()
                .map(|(i, item)| record(item, i, &settings, &test))
                .collect::<Result<Vec<_>, _>>()?;
            let mut v = thrust_json(&test, &loaded.settings, &[]);
            let (t, f) = thinned(&test.time_s, &test.thrust_n, CURVE_POINTS);
            v["time_s"] = t.into();
            v["thrust_n"] = f.into();
            if !records.is_empty() {
                let start = test.metrics.start_s;
                let list: Vec<Value> = records
                    .iter()
                    .map(|r| {
                        let mut m = measured_json(r);
                        let shift = start - r.metrics.start_s;
                        let times: Vec<f64> =
                            r.processed.time_s.iter().map(|x| x + shift).collect();
                        let (t, f) = thinned(&times, &r.processed.thrust_n, CURVE_POINTS);
                        m["time_s"] = t.into();
                        m["thrust_n"] = f.into();
                        m
                    })
                    .collect();
                v["measured"] = list.into();
            }
            encode(&v)
        })
        .await?;
    Ok(json_response(bytes))
}
