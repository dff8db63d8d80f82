//! `POST /api/sweep`, `POST /api/optimize` and `POST /api/montecarlo`: many flights of one
//! rocket.

use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::State;
use axum::response::Response;
use hydrostage::studies::{
    self, no_progress, Axis, Bounded, Figure, Goal, MonteCarloSettings, OptimizeSettings,
    ParamError, ParamPath, Scenario, Sweep, Uncertain, Variable,
};
use hydrostage::{FlightSummary, SimulationError};
use hydrostage_config::montecarlo::montecarlo_json;
use hydrostage_config::study::{self as study_text, DISTRIBUTIONS};
use hydrostage_config::{json, LoadedRocket};
use serde::Serialize;
use serde_json::{Map, Value};

use crate::app::App;
use crate::error::ApiError;
use crate::flight::{encode, json_response};
use crate::limits::Limits;
use crate::request::{self, count, object, param_path, quantity, required};
use hydrostage_config::study::quantity as quantity_of;

fn figure_and_goal(map: &Map<String, Value>) -> Result<(Figure, Goal), ApiError> {
    let figure = match map.get("figure") {
        None => Figure::ApogeeM,
        Some(v) => {
            let name = request::string(v, "figure")?;
            Figure::from_name(name).ok_or_else(|| {
                ApiError::field(
                    "figure",
                    format!(
                        "`{name}`: expected one of {}",
                        Figure::ALL.map(Figure::name).join(", ")
                    ),
                )
            })?
        }
    };
    let goal = match map
        .get("goal")
        .map(|v| request::string(v, "goal"))
        .transpose()?
    {
        None | Some("maximize") => Goal::Maximize,
        Some("minimize") => Goal::Minimize,
        Some(other) => {
            return Err(ApiError::field(
                "goal",
                format!("`{other}`: expected `maximize` or `minimize`"),
            ))
        }
    };
    Ok((figure, goal))
}

fn goal_name(goal: Goal) -> &'static str {
    match goal {
        Goal::Maximize => "maximize",
        Goal::Minimize => "minimize",
    }
}

fn scenario(loaded: LoadedRocket) -> Scenario {
    Scenario::new(loaded.rocket, loaded.environment, loaded.settings)
}

/// A path the rocket has (a stage or valve it lacks is refused before any flight).
pub(crate) fn fitting(
    path: ParamPath,
    base: &Scenario,
    field: &str,
) -> Result<ParamPath, ApiError> {
    match base.get(&path) {
        Ok(_) | Err(ParamError::Differ { .. }) => Ok(path),
        Err(e) => Err(ApiError::field(field, e.to_string())),
    }
}

/// Every figure of a flight, by name.
#[derive(Debug, Serialize)]
struct Figures {
    apogee_m: f64,
    apogee_time_s: f64,
    max_velocity_m_s: f64,
    max_acceleration_m_s2: f64,
    flight_time_s: f64,
    separation_time_s: Option<f64>,
    warnings: Vec<String>,
}

impl Figures {
    fn of(s: &FlightSummary) -> Self {
        Self {
            apogee_m: s.apogee_m,
            apogee_time_s: s.apogee_time_s,
            max_velocity_m_s: s.max_velocity_m_s,
            max_acceleration_m_s2: s.max_acceleration_m_s2,
            flight_time_s: s.flight_time_s,
            separation_time_s: Figure::SeparationTimeS.of(s),
            warnings: s.warnings.iter().map(|w| format!("{:?}", w.kind)).collect(),
        }
    }
}

#[derive(Debug, Serialize)]
struct ErrorBody {
    field: Option<String>,
    message: String,
}

#[derive(Debug, Serialize)]
struct SweepRowJson {
    /// The swept value, SI.
    value: f64,
    #[serde(flatten)]
    figures: Option<Figures>,
    /// Why this point has no flight.
    error: Option<ErrorBody>,
}

#[derive(Debug, Serialize)]
struct Best {
    index: usize,
    value: f64,
    figure_value: f64,
}

#[derive(Debug, Serialize)]
struct SweepAnswer {
    path: String,
    unit: &'static str,
    figure: &'static str,
    goal: &'static str,
    /// The rocket's own value at `path` (null for a `*` path whose stages differ).
    base_value: Option<f64>,
    rows: Vec<SweepRowJson>,
    best: Option<Best>,
}

fn row_error(e: SimulationError) -> ErrorBody {
    let e = ApiError::from(e);
    ErrorBody {
        field: e.field,
        message: e.message,
    }
}

/// `POST /api/sweep`: `{"rocket", "path", "from", "to", "points"}` (or `"values": [..]`
/// instead of the range), optional `"figure"` (`apogee_m`) and `"goal"` (`maximize`).
/// Values are SI numbers or strings with units. Every point is a row; a point that cannot
/// fly is a row with its error.
pub async fn sweep(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let value = request::json(body)?;
    let limits = app.limits().clone();
    let bytes = app
        .study(move || {
            let answer = run_sweep(&value, &limits)?;
            encode(&answer)
        })
        .await?;
    Ok(json_response(bytes))
}

fn run_sweep(value: &Value, limits: &Limits) -> Result<SweepAnswer, ApiError> {
    let map = object(
        value,
        "",
        &[
            "rocket", "path", "from", "to", "points", "values", "figure", "goal",
        ],
    )?;
    let (figure, goal) = figure_and_goal(map)?;
    let mut base = scenario(request::rocket(required(map, "", "rocket")?, limits)?);
    let path = fitting(
        param_path(required(map, "", "path")?, "path")?,
        &base,
        "path",
    )?;
    let kind = quantity_of(&path);
    let max = limits.sweep_points as u64;
    let axis = match map.get("values") {
        Some(list) => {
            if ["from", "to", "points"]
                .iter()
                .any(|k| map.contains_key(*k))
            {
                return Err(ApiError::field(
                    "values",
                    "give either `values` or `from`, `to` and `points`, not both",
                ));
            }
            let items = list
                .as_array()
                .ok_or_else(|| ApiError::field("values", "expected an array of values"))?;
            count(&Value::from(items.len()), "values", 1, max)?;
            let xs = items
                .iter()
                .enumerate()
                .map(|(i, v)| quantity(v, &format!("values.{}", i + 1), kind))
                .collect::<Result<Vec<_>, _>>()?;
            Axis::list(path, xs)
        }
        None => {
            let from = quantity(required(map, "", "from")?, "from", kind)?;
            let to = quantity(required(map, "", "to")?, "to", kind)?;
            let n = count(required(map, "", "points")?, "points", 2, max)?;
            Axis::linear(path, from, to, usize::try_from(n).unwrap_or(2))
        }
    }
    .map_err(|e| ApiError::field("values", e.to_string()))?;
    let def = Sweep::One(axis);
    // Each point's own settings (a sweep of simulation.dt changes the work per flight).
    let points: Vec<Vec<f64>> = (0..def.len()).filter_map(|i| def.point(i)).collect();
    let variable = Variable::from(path);
    let settings: Vec<_> = points
        .iter()
        .filter_map(|p| variable.apply(&base, p[0]).ok())
        .map(|s| s.settings)
        .collect();
    let share = limits.study_budget(
        settings.into_iter(),
        def.len(),
        "points",
        "use fewer points, a larger simulation.dt or a smaller simulation.t_max",
    )?;
    if base.settings.integrator == hydrostage::IntegratorKind::Dopri5 {
        base.settings.max_steps = base.settings.max_steps.min(share);
    }
    let result = studies::sweep(&base, &def, &no_progress);
    let best = result.best(figure, goal).and_then(|r| {
        let summary = r.outcome.as_ref().ok()?;
        Some(Best {
            index: r.index,
            value: r.coordinates[0],
            figure_value: figure.of(summary)?,
        })
    });
    let rows = result
        .rows
        .into_iter()
        .map(|r| {
            let value = r.coordinates[0];
            match r.outcome {
                Ok(s) => SweepRowJson {
                    value,
                    figures: Some(Figures::of(&s)),
                    error: None,
                },
                Err(e) => SweepRowJson {
                    value,
                    figures: None,
                    error: Some(row_error(e)),
                },
            }
        })
        .collect();
    Ok(SweepAnswer {
        path: path.to_string(),
        unit: path.unit(),
        figure: figure.name(),
        goal: goal_name(goal),
        base_value: base.get(&path).ok(),
        rows,
        best,
    })
}

#[derive(Serialize)]
struct EvaluationJson {
    values: Vec<f64>,
    objective: f64,
}

#[derive(Serialize)]
struct OptimizeAnswer<'a> {
    figure: &'static str,
    goal: &'static str,
    /// The variables' paths, in order.
    paths: Vec<String>,
    /// Their units (SI).
    units: Vec<&'static str>,
    /// The best values, SI, one per variable.
    values: Vec<f64>,
    /// The figure there.
    objective: f64,
    evaluations: usize,
    iterations: u64,
    method: &'static str,
    converged: bool,
    /// Every evaluation, in order.
    history: Vec<EvaluationJson>,
    /// The flight at the optimum, as `simulate --format json` prints it.
    summary: json::SummaryJson<'a>,
}

/// `POST /api/optimize`: `{"rocket", "variables": [{"path", "lower", "upper"}, ..]}`,
/// optional `"figure"`, `"goal"` and `"max_iterations"` (100). Brent's method for one
/// variable, Nelder–Mead for several (the library's `optimize`).
pub async fn optimize(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let value = request::json(body)?;
    let limits = app.limits().clone();
    let bytes = app.study(move || run_optimize(&value, &limits)).await?;
    Ok(json_response(bytes))
}

fn run_optimize(value: &Value, limits: &Limits) -> Result<Vec<u8>, ApiError> {
    let map = object(
        value,
        "",
        &["rocket", "variables", "figure", "goal", "max_iterations"],
    )?;
    let (figure, goal) = figure_and_goal(map)?;
    let mut base = scenario(request::rocket(required(map, "", "rocket")?, limits)?);
    let list = required(map, "", "variables")?
        .as_array()
        .ok_or_else(|| ApiError::field("variables", "expected an array of {path, lower, upper}"))?;
    count(
        &Value::from(list.len()),
        "variables",
        1,
        limits.optimize_variables as u64,
    )?;
    let mut variables = Vec::new();
    for (i, v) in list.iter().enumerate() {
        let at = format!("variables.{}", i + 1);
        let m = object(v, &at, &["path", "lower", "upper"])?;
        let path_field = format!("{at}.path");
        let path = fitting(
            param_path(required(m, &at, "path")?, &path_field)?,
            &base,
            &path_field,
        )?;
        if matches!(path, ParamPath::Simulation(_)) {
            return Err(ApiError::field(
                path_field,
                format!(
                    "`{path}`: the optimiser varies the rocket and its environment, not how the \
                     flight is computed (sweep simulation settings instead)"
                ),
            ));
        }
        let kind = quantity_of(&path);
        let lower = quantity(required(m, &at, "lower")?, &format!("{at}.lower"), kind)?;
        let upper = quantity(required(m, &at, "upper")?, &format!("{at}.upper"), kind)?;
        if lower >= upper {
            return Err(ApiError::field(
                format!("{at}.upper"),
                format!("{upper}: expected more than lower = {lower} (SI)"),
            ));
        }
        variables.push(Bounded {
            variable: Variable::from(path),
            lower,
            upper,
        });
    }
    let max_iterations = match map.get("max_iterations") {
        Some(v) => count(v, "max_iterations", 1, limits.optimize_iterations)?,
        None => 100.min(limits.optimize_iterations),
    };
    let n = variables.len() as u64;
    let evaluations = if n == 1 {
        max_iterations + 2
    } else {
        max_iterations * (n + 2) + n + 2
    };
    let flights = usize::try_from(evaluations).unwrap_or(usize::MAX);
    let share = limits.study_budget(
        std::iter::repeat_n(base.settings, flights),
        flights,
        "max_iterations",
        "use fewer iterations, a larger simulation.dt or a smaller simulation.t_max",
    )?;
    if base.settings.integrator == hydrostage::IntegratorKind::Dopri5 {
        base.settings.max_steps = base.settings.max_steps.min(share);
    }
    let settings = OptimizeSettings {
        max_iterations,
        ..OptimizeSettings::default()
    };
    let best = studies::optimize(&base, &variables, figure, goal, &settings, &no_progress)?;
    let paths: Vec<ParamPath> = variables.iter().flat_map(|b| b.variable.paths()).collect();
    encode(&OptimizeAnswer {
        figure: figure.name(),
        goal: goal_name(goal),
        paths: paths.iter().map(ToString::to_string).collect(),
        units: paths.iter().map(ParamPath::unit).collect(),
        values: best.optimum.values.clone(),
        objective: best.optimum.objective,
        evaluations: best.optimum.evaluations,
        iterations: best.optimum.iterations,
        method: best.optimum.method,
        converged: best.optimum.converged,
        history: best
            .optimum
            .path
            .iter()
            .map(|e| EvaluationJson {
                values: e.values.clone(),
                objective: e.objective,
            })
            .collect(),
        summary: json::summary(&best.summary, &base.settings, None),
    })
}

/// `POST /api/montecarlo`: `{"rocket", "vary": ["PATH=DISTRIBUTION", ..], "samples",
/// "seed"}`: the rocket's `uncertainty` table, and `vary` (as `hydrostage montecarlo
/// --vary`: added, or replacing the table's entry for the same path), drawn afresh for
/// each of `samples` flights (1000 by default) from `seed` (0). The answer is what
/// `hydrostage montecarlo --format json` prints
/// ([`hydrostage_config::montecarlo::montecarlo_json`]: the statistics and each branch's
/// landing dispersion), without the CLI's `measured`.
pub async fn montecarlo(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let value = request::json(body)?;
    let limits = app.limits().clone();
    let bytes = app.study(move || run_montecarlo(&value, &limits)).await?;
    Ok(json_response(bytes))
}

/// One `vary` item, `PATH=DISTRIBUTION` (`stage.1.water_volume=normal(600 mL, 8 mL)`),
/// `at` naming it.
fn uncertain_input(item: &Value, at: &str, base: &Scenario) -> Result<Uncertain, ApiError> {
    let text = request::string(item, at)?;
    let bad = |m: String| ApiError::field(at, format!("`{text}`: {m}"));
    let Some((path, rest)) = text.split_once('=') else {
        return Err(bad(format!(
            "expected PATH=DISTRIBUTION, with {DISTRIBUTIONS}"
        )));
    };
    let path = ParamPath::parse(path.trim()).map_err(|e| bad(e.to_string()))?;
    let nominal = match base.get(&path) {
        Ok(v) => Ok(v),
        // `stage.*` over stages that differ: drawable, but without a nominal value.
        Err(e @ ParamError::Differ { .. }) => Err(e.to_string()),
        Err(e) => return Err(bad(e.to_string())),
    };
    let distribution = study_text::distribution(&path, rest, nominal).map_err(bad)?;
    Ok(Uncertain {
        variable: Variable::Param(path),
        distribution,
    })
}

fn run_montecarlo(value: &Value, limits: &Limits) -> Result<Vec<u8>, ApiError> {
    let map = object(value, "", &["rocket", "vary", "samples", "seed"])?;
    let loaded = request::rocket(required(map, "", "rocket")?, limits)?;
    let mut uncertain = loaded.uncertainty.clone();
    let mut base = scenario(loaded);
    for u in &uncertain {
        if let Some(p) = u
            .variable
            .paths()
            .into_iter()
            .find(|p| matches!(p, ParamPath::Simulation(_)))
        {
            return Err(ApiError::field(
                format!("uncertainty.\"{p}\""),
                "a Monte Carlo draws the rocket and its environment, not how the flight is \
                 computed",
            ));
        }
    }
    if let Some(list) = map.get("vary") {
        let items = list.as_array().ok_or_else(|| {
            ApiError::field(
                "vary",
                format!("{list}: expected an array of \"PATH=DISTRIBUTION\""),
            )
        })?;
        for (i, item) in items.iter().enumerate() {
            let at = format!("vary.{}", i + 1);
            let u = uncertain_input(item, &at, &base)?;
            if u.variable
                .paths()
                .iter()
                .any(|p| matches!(p, ParamPath::Simulation(_)))
            {
                return Err(ApiError::field(
                    at,
                    format!(
                        "`{}`: a Monte Carlo draws the rocket and its environment, not how the \
                         flight is computed",
                        u.variable
                    ),
                ));
            }
            match uncertain.iter_mut().find(|x| x.variable == u.variable) {
                Some(slot) => *slot = u,
                None => uncertain.push(u),
            }
        }
    }
    if uncertain.is_empty() {
        return Err(ApiError::field(
            "vary",
            format!(
                "no uncertain inputs: give the rocket an `uncertainty` table or `vary`: \
                 [\"PATH=DISTRIBUTION\"], with {DISTRIBUTIONS}"
            ),
        ));
    }
    let most = limits.montecarlo_samples as u64;
    let samples = match map.get("samples") {
        Some(v) => count(v, "samples", 1, most)?,
        None => 1000.min(most),
    };
    let seed = match map.get("seed") {
        Some(v) => count(v, "seed", 0, u64::MAX)?,
        None => 0,
    };
    let flights = usize::try_from(samples).unwrap_or(usize::MAX);
    let share = limits.study_budget(
        std::iter::repeat_n(base.settings, flights),
        flights,
        "samples",
        "use fewer samples, the dopri5 integrator, a larger simulation.dt or a smaller \
         simulation.t_max",
    )?;
    if base.settings.integrator == hydrostage::IntegratorKind::Dopri5 {
        base.settings.max_steps = base.settings.max_steps.min(share);
    }
    let settings = MonteCarloSettings {
        samples: flights,
        seed,
        ..MonteCarloSettings::default()
    };
    let result = studies::monte_carlo(&base, &uncertain, &settings, &no_progress, None)?;
    encode(&montecarlo_json(&result, None))
}
