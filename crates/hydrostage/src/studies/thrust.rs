//! The static test of one stage as a study: its thrust curve on the stand
//! ([`crate::flight::static_test`]) and the figures a test stand reports
//! ([`crate::measured::ThrustMetrics`]), with the phases' durations and the specific impulse.

use crate::error::{SimulationError, ValidationError};
use crate::flight::{static_test, EventKind, Flight, SimulationSettings};
use crate::measured::ThrustMetrics;
use crate::vehicle::{Environment, Rocket};

/// Standard gravity g0, m/s²: the specific impulse's unit of weight.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// The thrust curve's sample spacing when the settings set none, s: 10 kHz, six times the
/// test stands' 1.65 kHz, so that the 20 ms peak and the impulse read from it are the
/// curve's, not the sampling's.
pub const DEFAULT_SPACING: f64 = 1e-4;

/// One stage's static test.
#[derive(Debug, Clone)]
pub struct ThrustTest {
    /// The stage, numbered from 1.
    pub stage: usize,
    /// Times of the curve, s, from the release.
    pub time_s: Vec<f64>,
    /// Thrust, N: what the stand's load cell reads, tared with the stage's weight.
    pub thrust_n: Vec<f64>,
    /// The figures of the curve.
    pub metrics: ThrustMetrics,
    /// How long the water phase lasted, s (`None` for an air-only stage).
    pub water_phase_s: Option<f64>,
    /// How long the air phase lasted, s (`None` if it never ended within `t_max`).
    pub air_phase_s: Option<f64>,
    /// The water at the start, kg.
    pub water_mass_kg: f64,
    /// Impulse per weight of water at g0, `I / (m_w g0)`, s (`None` for an air-only stage).
    pub specific_impulse_s: Option<f64>,
    /// The static test as flown (its record and events).
    pub flight: Flight,
}

/// Fires stage `stage` (from 1) of `rocket` on the stand, samples its thrust every
/// `settings.output_interval` (or [`DEFAULT_SPACING`]) and reads its figures with the burn
/// threshold `threshold_n` N.
///
/// # Errors
/// A stage that is not in the rocket (`stage`), settings or inputs the flight refuses, or a
/// thrust that never reaches the threshold (`threshold_n`).
pub fn thrust_test(
    rocket: &Rocket,
    stage: usize,
    env: &Environment,
    settings: &SimulationSettings,
    threshold_n: f64,
) -> Result<ThrustTest, SimulationError> {
    let n = rocket.stages().len();
    if stage == 0 || stage > n {
        return Err(ValidationError::new(
            "stage",
            stage as f64,
            format!("a stage of the rocket: 1 to {n}"),
        )
        .into());
    }
    let s = &rocket.stages()[stage - 1];
    let settings = SimulationSettings {
        output_interval: Some(settings.output_interval.unwrap_or(DEFAULT_SPACING)),
        ..*settings
    };
    let flight = static_test(s, env, &settings)?;
    let samples = flight.record.branches[0].samples();
    let time_s: Vec<f64> = samples.iter().map(|x| x.time_s).collect();
    let thrust_n: Vec<f64> = samples.iter().map(|x| x.thrust_n).collect();
    let metrics = ThrustMetrics::of(&time_s, &thrust_n, threshold_n).map_err(|e| {
        if e.field == "threshold_n" {
            e
        } else {
            ValidationError::new(
                "threshold_n",
                threshold_n,
                format!(
                    "below the stage's peak thrust of {:.3} N: it never reaches the threshold",
                    thrust_n.iter().copied().fold(0.0, f64::max)
                ),
            )
        }
    })?;
    let at = |kind: EventKind| {
        flight.summary.branches[0]
            .events
            .iter()
            .find(|e| e.kind == kind)
            .map(|e| e.time_s)
    };
    let water_end = at(EventKind::WaterDepleted);
    let air_end = at(EventKind::AirDepleted);
    let water_mass_kg = s.water_volume() * env.water_density;
    Ok(ThrustTest {
        stage,
        water_phase_s: water_end,
        air_phase_s: match (water_end, air_end) {
            (Some(w), Some(a)) => Some(a - w),
            (None, Some(a)) if water_mass_kg == 0.0 => Some(a),
            _ => None,
        },
        specific_impulse_s: (water_mass_kg > 0.0)
            .then(|| metrics.impulse_n_s / (water_mass_kg * STANDARD_GRAVITY)),
        water_mass_kg,
        time_s,
        thrust_n,
        metrics,
        flight,
    })
}
