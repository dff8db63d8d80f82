//! Flights: the settings, the one place that picks a model and an integrator
//! ([`simulate`]), the driver (the pad, the stages' phases, separation and branches), the
//! body's motion, and what a flight records and sums up.

mod branch;
mod canopy;
mod coast;
mod deploy;
mod driver;
mod events;
mod frame;
mod motion;
pub mod record;
mod recorder;
pub mod settings;
mod summary;
mod system;
#[cfg(test)]
mod tests;
mod tube;
mod window;

pub use crate::models::Phase;
pub use crate::ode::SolverStats;
pub(crate) use branch::{spent_branch_name, MAIN_BRANCH};
pub use events::{Event, EventKind};
pub use record::{BranchRecord, FlightRecord, Sample, StageSample};
pub use settings::{
    IntegratorKind, Mends, ModelKind, RecordBound, RecordDriver, SimulationSettings,
};
pub use summary::{
    BranchSummary, FlightSummary, Point, Separation, Warning, WarningKind, MAX_RAIL_EXIT_ANGLE,
    MIN_RAIL_EXIT_SPEED,
};

use crate::error::{SimulationError, ValidationError};
use crate::models::chang_weng::ChangWeng;
use crate::models::refined::Refined;
use crate::ode::{dopri5::Dopri5, euler::Euler};
use crate::vehicle::{Environment, Rocket};

/// With an adaptive integrator, the refined model's start-up transient is resolved unless
/// its relaxation time is below this fraction of `quasi_steady_time`.
const START_UP_RESOLUTION: f64 = 1e-3;

/// A flown flight: its summary and, when asked for, its full record.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Flight {
    /// The figures.
    pub summary: FlightSummary,
    /// The time series of every branch.
    pub record: FlightRecord,
}

/// Flies `rocket` in `env` and keeps every sample.
///
/// # Errors
/// [`SimulationError::Invalid`] for invalid settings, an environment that fails
/// [`Environment::validated`], or a stage charged below ambient pressure;
/// [`SimulationError::StepLimit`] when the run needs more than `settings.max_steps` steps.
/// A rocket that does not lift off or does not separate is not an error: see the summary's
/// warnings.
pub fn simulate(
    rocket: &Rocket,
    env: &Environment,
    settings: &SimulationSettings,
) -> Result<Flight, SimulationError> {
    let (summary, record) = run(rocket, env, settings, true)?;
    Ok(Flight {
        summary,
        record: record.unwrap_or(FlightRecord {
            branches: Vec::new(),
        }),
    })
}

/// Flies `rocket` in `env` and keeps only the summary (no time series: fast, flat memory).
///
/// # Errors
/// As [`simulate`].
pub fn simulate_summary(
    rocket: &Rocket,
    env: &Environment,
    settings: &SimulationSettings,
) -> Result<FlightSummary, SimulationError> {
    Ok(run(rocket, env, settings, false)?.0)
}

/// Fires `stage` held on a test stand (nozzle down, the stand holding it still: the water
/// feels g alone) and keeps every sample: the thrust curve is the record's `thrust_n`, the
/// force a load cell under the stand reads once tared with the stage's weight. The test ends
/// when the stage is spent (its `AirDepleted`). No lift-off, apogee or landing; a launch
/// tube or parachute the stage might have on a rocket plays no part.
///
/// # Errors
/// As [`simulate`].
pub fn static_test(
    stage: &crate::vehicle::Stage,
    env: &Environment,
    settings: &SimulationSettings,
) -> Result<Flight, SimulationError> {
    let mut bare = stage.clone();
    bare.clear_parachute();
    let rocket = Rocket::single(stage.name(), bare);
    let (summary, record) = run_in(&rocket, env, settings, true, true)?;
    Ok(Flight {
        summary,
        record: record.unwrap_or(FlightRecord {
            branches: Vec::new(),
        }),
    })
}

fn run(
    rocket: &Rocket,
    env: &Environment,
    settings: &SimulationSettings,
    record: bool,
) -> Result<(FlightSummary, Option<FlightRecord>), SimulationError> {
    run_in(rocket, env, settings, record, false)
}

/// [`run`] on the pad, or held on a test stand (`stand`).
fn run_in(
    rocket: &Rocket,
    env: &Environment,
    settings: &SimulationSettings,
    record: bool,
    stand: bool,
) -> Result<(FlightSummary, Option<FlightRecord>), SimulationError> {
    let settings = settings.validated()?;
    let env = env.validated()?;
    for (i, stage) in rocket.stages().iter().enumerate() {
        if stage.pressure() < env.ambient_pressure {
            return Err(ValidationError::new(
                format!("stage.{}.pressure", i + 1),
                stage.pressure(),
                format!(
                    "at least the ambient pressure ({} Pa): pressures are absolute",
                    env.ambient_pressure
                ),
            )
            .into());
        }
    }
    if let Some(n) = settings.polytropic_exponent {
        if n > env.heat_capacity_ratio {
            return Err(ValidationError::new(
                "simulation.polytropic_exponent",
                n,
                format!(
                    "from 1 to the heat-capacity ratio k = {} (adiabatic)",
                    env.heat_capacity_ratio
                ),
            )
            .into());
        }
    }
    let (rtol, atol) = settings.tolerances();
    // The one place that picks a model and an integrator: the paper's model with the
    // forward difference of its Eq. (12) over Euler's step, or its Δt → 0 limit; the
    // refined model as `refined_model` sets it for the integrator.
    match (settings.model, settings.integrator) {
        (ModelKind::ChangWeng, IntegratorKind::Euler) => driver::fly(
            &ChangWeng::paper(settings.dt),
            Euler::new(settings.dt),
            rocket,
            &env,
            &settings,
            record,
            stand,
        ),
        (ModelKind::ChangWeng, IntegratorKind::Dopri5) => driver::fly(
            &ChangWeng::limit(),
            Dopri5::new(rtol, atol).predictive(),
            rocket,
            &env,
            &settings,
            record,
            stand,
        ),
        (ModelKind::Refined, IntegratorKind::Euler) => driver::fly(
            &refined_model(&settings, &env),
            Euler::new(settings.dt),
            rocket,
            &env,
            &settings,
            record,
            stand,
        ),
        (ModelKind::Refined, IntegratorKind::Dopri5) => driver::fly(
            &refined_model(&settings, &env),
            Dopri5::new(rtol, atol),
            rocket,
            &env,
            &settings,
            record,
            stand,
        ),
    }
}

/// For tests of front ends and examples: while `on`, every flight this thread flies takes
/// the general three-dimensional path even when it is a vertical launch in calm air, which
/// otherwise hands the models the state as it is. The two give the same figures to 1e-9;
/// this lets a test outside the library hold them together. Not for use in programs.
#[doc(hidden)]
pub fn force_general_path(on: bool) {
    frame::GENERAL.with(|g| g.set(on));
}

/// The refined model as [`simulate`] flies it with `settings`: quasi-steady below Euler's
/// step (a fixed step cannot follow a faster relaxation), or resolving its start-up
/// transients down to a thousandth of its quasi-steady time with dopri5.
pub(crate) fn refined_model(settings: &SimulationSettings, env: &Environment) -> Refined {
    let qs = settings.quasi_steady_time;
    match settings.integrator {
        IntegratorKind::Euler => Refined::new(
            settings.mends,
            settings.polytropic_exponent,
            env,
            qs.max(settings.dt),
            settings.dt,
        ),
        IntegratorKind::Dopri5 => Refined::new(
            settings.mends,
            settings.polytropic_exponent,
            env,
            qs,
            qs * START_UP_RESOLUTION,
        ),
    }
}
