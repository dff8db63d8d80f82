//! Flights: state, phases, events, integrators, the driver and what it records.

pub mod ballistic;
pub mod dopri5;
mod driver;
pub mod dynamics;
pub mod euler;
mod events;
mod phase;
pub mod record;
pub mod settings;
pub mod state;
pub mod summary;

pub use dynamics::{Dynamics, Integrator, Observer, SolverStats, Span, Stop};
pub use events::{Event, EventKind};
pub use phase::Phase;
pub use record::{BranchRecord, FlightRecord, Sample, StageSample};
pub use settings::{IntegratorKind, ModelKind, SimulationSettings};
pub use state::{StateVec, Tank, DIM, HEIGHT, TANK, VELOCITY};
pub use summary::{BranchSummary, FlightSummary, Point, Separation, Warning, WarningKind};

use crate::error::{SimulationError, ValidationError};
use crate::models::chang_weng::ChangWeng;
use crate::models::refined::Refined;
use crate::vehicle::{Environment, Rocket};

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

fn run(
    rocket: &Rocket,
    env: &Environment,
    settings: &SimulationSettings,
    record: bool,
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
    match (settings.model, settings.integrator) {
        (ModelKind::ChangWeng, IntegratorKind::Euler) => driver::fly(
            &ChangWeng::paper(settings.dt),
            euler::Euler::new(settings.dt),
            rocket,
            &env,
            &settings,
            record,
        ),
        (ModelKind::ChangWeng, IntegratorKind::Dopri5) => driver::fly(
            &ChangWeng::limit(),
            dopri5::Dopri5::new(rtol, atol).predictive(),
            rocket,
            &env,
            &settings,
            record,
        ),
        (ModelKind::Refined, IntegratorKind::Euler) => driver::fly(
            // Euler cannot follow a relaxation faster than its step: quasi-steady below dt.
            &Refined::new(&settings, &env, settings.quasi_steady_time.max(settings.dt)),
            euler::Euler::new(settings.dt),
            rocket,
            &env,
            &settings,
            record,
        ),
        (ModelKind::Refined, IntegratorKind::Dopri5) => driver::fly(
            &Refined::new(&settings, &env, settings.quasi_steady_time),
            dopri5::Dopri5::new(rtol, atol),
            rocket,
            &env,
            &settings,
            record,
        ),
    }
}
