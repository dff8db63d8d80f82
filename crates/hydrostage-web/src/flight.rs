//! `POST /api/simulate`, `POST /api/check` and `POST /api/compare`: one rocket.

use axum::body::Bytes;
use axum::extract::rejection::{BytesRejection, QueryRejection};
use axum::extract::{Query, State};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use hydrostage::{BranchRecord, Sample};
use hydrostage::{Flight, FlightSummary};
use hydrostage_config::{json, paper};
use serde::{Deserialize, Serialize};

use crate::app::App;
use crate::cache;
use crate::error::ApiError;
use crate::limits::FlightWeight;
use crate::request;

/// `?points=N` (samples per branch in the answer, at most; events are always kept) or
/// `?points=all`.
#[derive(Debug, Deserialize)]
pub struct SeriesQuery {
    points: Option<String>,
}

/// The indices in [`Sample::COLUMNS`] of the columns the page charts and offers as CSV: the
/// body's figures from the time to the drag, then the horizontal position and velocity
/// (`x_m`, `y_m`, `vx_m_s`, `vy_m_s`: the side and top views). Left out: the jet's velocity
/// and mass flow, which the page shows nowhere, and `z_m` and `vz_m_s`, which repeat
/// `height_m` and `velocity_m_s` (sent, they would add half again to an answer: 105 kB to
/// Table 1's 211 kB).
const SENT: [usize; 11] = [0, 1, 2, 3, 4, 5, 6, 9, 10, 12, 13];

/// One branch's time series, column by column, for the charts and the CSV: it serializes
/// as `{name, recorded_samples, time_s: [..], height_m: [..], ...}`, the columns named as
/// [`Sample::COLUMNS`] names them.
#[derive(Debug)]
pub struct BranchSeries<'a> {
    /// `main` or `spent-stage-N`.
    pub name: &'a str,
    /// Samples in the whole record (the answer may hold fewer).
    pub recorded_samples: usize,
    /// The columns of [`Sample::COLUMNS`] at the indices `SENT`, SI.
    pub columns: [Vec<f64>; SENT.len()],
}

impl Serialize for BranchSeries<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = serializer.serialize_map(Some(2 + SENT.len()))?;
        m.serialize_entry("name", self.name)?;
        m.serialize_entry("recorded_samples", &self.recorded_samples)?;
        for (&i, values) in SENT.iter().zip(&self.columns) {
            m.serialize_entry(Sample::COLUMNS[i], values)?;
        }
        m.end()
    }
}

/// Every `stride`-th sample of `branch`, its last one, and every sample at one of
/// `event_times` (which the record holds exactly), so the curves keep their corners.
pub fn series<'a>(
    branch: &'a BranchRecord,
    event_times: &[f64],
    max_points: usize,
) -> BranchSeries<'a> {
    let samples = branch.samples();
    let n = samples.len();
    let stride = n.div_ceil(max_points.max(1)).max(1);
    let mut out = BranchSeries {
        name: &branch.name,
        recorded_samples: n,
        columns: Default::default(),
    };
    for (i, s) in samples.iter().enumerate() {
        let keep = i % stride == 0 || i + 1 == n || event_times.contains(&s.time_s);
        if keep {
            let values = s.values();
            for (column, &c) in out.columns.iter_mut().zip(&SENT) {
                column.push(values[c]);
            }
        }
    }
    out
}

#[derive(Serialize)]
struct SimulateAnswer<'a> {
    summary: json::SummaryJson<'a>,
    branches: Vec<BranchSeries<'a>>,
}

fn event_times(summary: &FlightSummary, branch: &str) -> Vec<f64> {
    summary
        .branches
        .iter()
        .find(|b| b.name == branch)
        .map(|b| b.events.iter().map(|e| e.time_s).collect())
        .unwrap_or_default()
}

fn points(
    query: Result<Query<SeriesQuery>, QueryRejection>,
    default: usize,
) -> Result<usize, ApiError> {
    let q = query.map_err(|e| ApiError::whole(StatusCode::BAD_REQUEST, e.body_text()))?;
    match q.points.as_deref() {
        None => Ok(default),
        Some("all") => Ok(usize::MAX),
        Some(text) => match text.parse::<usize>() {
            Ok(n) if n >= 2 => Ok(n),
            _ => Err(ApiError::field(
                "points",
                format!("`{text}`: expected a whole number >= 2 (samples per branch) or `all`"),
            )),
        },
    }
}

pub(crate) fn json_response(bytes: impl Into<Bytes>) -> Response {
    let bytes: Bytes = bytes.into();
    ([(header::CONTENT_TYPE, "application/json")], bytes).into_response()
}

pub(crate) fn encode<T: Serialize>(value: &T) -> Result<Vec<u8>, ApiError> {
    serde_json::to_vec(value).map_err(|e| {
        ApiError::whole(
            StatusCode::INTERNAL_SERVER_ERROR,
            format!("cannot write the answer: {e}"),
        )
    })
}

/// `POST /api/simulate`: the summary exactly as `hydrostage simulate --format json` prints
/// it, and every branch's time series (at most `?points=` samples each, 1000 by default).
pub async fn simulate(
    State(app): State<App>,
    query: Result<Query<SeriesQuery>, QueryRejection>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let max_points = points(query, app.limits().default_series_points)?;
    // The same request, byte for byte, gets the same answer: from the cache if it is kept.
    let key = body.as_ref().ok().map(|b| cache::Key::new(b, max_points));
    if let Some(answer) = key.as_ref().and_then(|k| app.answers().get(k)) {
        return Ok(with_cache_header(json_response(answer), "hit"));
    }
    let value = request::json(body)?;
    // Read here (microseconds) to know the flight's queue: heavy flights wait in their own.
    let loaded = request::rocket(&value, app.limits())?;
    let weight = app
        .limits()
        .weigh(&loaded.settings, loaded.rocket.stages().len());
    let bytes = app
        .flight(weight, move || {
            let flight: Flight =
                hydrostage::simulate(&loaded.rocket, &loaded.environment, &loaded.settings)?;
            let comparison = paper::is_table1(&loaded.rocket, &loaded.environment)
                .then(|| paper::compare(flight.summary.apogee_m));
            let branches = flight
                .record
                .branches
                .iter()
                .map(|b| series(b, &event_times(&flight.summary, &b.name), max_points))
                .collect();
            encode(&SimulateAnswer {
                summary: json::summary(&flight.summary, &loaded.settings, comparison),
                branches,
            })
        })
        .await?;
    let bytes = Bytes::from(bytes);
    if let Some(key) = key {
        app.answers().put(key, bytes.clone());
    }
    Ok(with_cache_header(json_response(bytes), "miss"))
}

/// `x-hydrostage-cache: hit` when the answer came from the cache of recent flights
/// (`miss` when it was flown for this request).
fn with_cache_header(mut r: Response, value: &'static str) -> Response {
    r.headers_mut().insert(
        "x-hydrostage-cache",
        header::HeaderValue::from_static(value),
    );
    r
}

#[derive(Serialize)]
struct CheckAnswer {
    rocket: String,
    stages: usize,
    /// The rocket as the request wrote it (units kept), as a rocket file.
    toml: String,
    /// The rocket resolved: SI, absolute pressures, every default written out.
    resolved_toml: String,
}

/// `POST /api/check`: validates a rocket without flying it (what the page calls as the user
/// types), and gives it back as a rocket file; light work, whatever the rocket.
pub async fn check(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let value = request::json(body)?;
    let limits = app.limits().clone();
    let bytes = app
        .flight(FlightWeight::Light, move || {
            // The rocket as the request gives it (the server's limits checked, not applied).
            request::stages(&value, &limits)?;
            let loaded = hydrostage_config::parse_json(&value, request::SOURCE)?;
            request::hold(&value, &mut loaded.clone(), &limits)?;
            // parse_json accepted it, so it is a TOML table; this cannot fail in practice.
            let toml = toml::Table::try_from(&value)
                .ok()
                .and_then(|t| toml::to_string(&t).ok())
                .unwrap_or_default();
            encode(&CheckAnswer {
                rocket: loaded.rocket.name().to_owned(),
                stages: loaded.rocket.stages().len(),
                toml,
                resolved_toml: hydrostage_config::resolved_toml(&loaded),
            })
        })
        .await?;
    Ok(json_response(bytes))
}

/// `POST /api/compare`: what `hydrostage compare --format json` prints for the rocket.
pub async fn compare(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let value = request::json(body)?;
    let limits = app.limits().clone();
    let bytes = app
        .study(move || {
            let mut loaded = request::rocket(&value, &limits)?;
            // One Euler flight at the file's dt and the rest with dopri5.
            let euler = hydrostage::SimulationSettings {
                integrator: hydrostage::IntegratorKind::Euler,
                ..loaded.settings
            };
            let dopri5 = hydrostage::SimulationSettings {
                integrator: hydrostage::IntegratorKind::Dopri5,
                ..loaded.settings
            };
            let flights = hydrostage_config::compare::FLIGHTS;
            let share = limits.study_budget(
                std::iter::once(euler).chain(std::iter::repeat_n(dopri5, flights - 1)),
                flights,
                "simulation.dt",
                "use a larger simulation.dt or a smaller simulation.t_max",
            )?;
            if euler_needs_more(&euler, &limits) {
                return Err(ApiError::field(
                    "simulation.dt",
                    format!(
                        "{} s: the comparison's Euler flight would need {} steps, more than the \
                         {} this server flies a flight; use a larger dt or a smaller t_max",
                        euler.dt,
                        crate::limits::euler_steps(&euler),
                        limits.flight_steps
                    ),
                ));
            }
            loaded.settings.max_steps = loaded
                .settings
                .max_steps
                .min(share.max(crate::limits::euler_steps(&euler) as u64));
            let c = hydrostage_config::compare::compare(&loaded)?;
            encode(&c)
        })
        .await?;
    Ok(json_response(bytes))
}

fn euler_needs_more(s: &hydrostage::SimulationSettings, limits: &crate::limits::Limits) -> bool {
    crate::limits::euler_steps(s) > limits.flight_steps as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sent_columns_are_the_charted_ones_and_the_horizontal_ones() {
        let names: Vec<&str> = SENT.iter().map(|&i| Sample::COLUMNS[i]).collect();
        assert_eq!(
            names,
            [
                "time_s",
                "height_m",
                "velocity_m_s",
                "acceleration_m_s2",
                "mass_kg",
                "thrust_n",
                "drag_n",
                "x_m",
                "y_m",
                "vx_m_s",
                "vy_m_s"
            ]
        );
    }
}
