//! What one request may ask of the server, and the checks that hold it to that.
//!
//! Nothing a request sends can run for ever: every flight is bounded by its integrator steps
//! (Euler flies `t_max / dt` steps at most, dopri5 at most `max_steps`), and a study by the
//! sum over its flights. A dopri5 step costs about ten Euler steps (seven evaluations of the
//! model and the error control), so work is counted in Euler steps with that weight.

use std::time::Duration;

use hydrostage::{IntegratorKind, RecordDriver, SimulationSettings};
use hydrostage_config::LoadedRocket;

use crate::error::ApiError;

/// Work of one dopri5 step, in Euler steps.
pub const DOPRI5_STEP_WEIGHT: u64 = 10;

/// The server's limits. [`Limits::default`] is what `hydrostage serve` uses.
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// Largest request body, bytes.
    pub body_bytes: usize,
    /// Most integrator steps of one flight (its whole run, every branch).
    pub flight_steps: u64,
    /// Most stages of one rocket: every stage adds a branch to the record and a column
    /// group to every sample, so the record grows with the square of the stage count.
    pub stages: usize,
    /// Most samples one flight may record (every branch), as bounded before it flies:
    /// [`SimulationSettings::record_bound`] of its settings.
    pub record_samples: u64,
    /// Most points of a sweep.
    pub sweep_points: usize,
    /// Most work of one study (sweep, optimisation, comparison), in Euler steps.
    pub study_steps: u64,
    /// Most iterations of an optimisation.
    pub optimize_iterations: u64,
    /// Most variables of an optimisation.
    pub optimize_variables: usize,
    /// Samples per branch in a simulation's answer unless the request asks otherwise.
    pub default_series_points: usize,
    /// Most bytes the cache of `/api/simulate` answers holds (answers and the requests
    /// they are for); an answer larger than an eighth of it is not kept.
    pub cache_bytes: usize,
    /// Flights run at once by `/api/simulate` and `/api/check` (others wait their turn).
    pub concurrent_flights: usize,
    /// Studies run at once (others wait their turn).
    pub concurrent_studies: usize,
    /// Connections open at once; one more is answered 503 and closed.
    pub connections: usize,
    /// How long a connection may wait without a byte for a request, or make no progress
    /// taking its answer, before it is closed.
    pub idle_timeout: Duration,
    /// How long a request may take from its first byte to its answer's first byte.
    pub request_timeout: Duration,
    /// How long a request waits for its turn before it is told the server is busy.
    pub queue_wait: Duration,
}

impl Default for Limits {
    /// 64 KiB bodies; 1 000 000 steps a flight; 10 stages and 2 000 000 recorded samples
    /// a flight; 201 sweep points; 50 000 000 Euler steps a
    /// study; 200 iterations and 4 variables an optimisation; 1 000 samples a branch in an
    /// answer; 256 MiB of cached answers; twice as many flights at once as there are cores, two studies at once, and
    /// 30 s in the queue; 256 connections, closed after 30 s idle, and 120 s a request.
    fn default() -> Self {
        let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
        Self {
            body_bytes: 64 * 1024,
            flight_steps: 1_000_000,
            stages: 10,
            record_samples: 2_000_000,
            sweep_points: 201,
            study_steps: 50_000_000,
            optimize_iterations: 200,
            optimize_variables: 4,
            default_series_points: 1000,
            cache_bytes: 256 * 1024 * 1024,
            concurrent_flights: 2 * cores,
            concurrent_studies: 2,
            queue_wait: Duration::from_secs(30),
            connections: 256,
            idle_timeout: Duration::from_secs(30),
            request_timeout: Duration::from_secs(120),
        }
    }
}

/// Euler steps a flight flown with `settings` needs at most: `t_max / dt`.
pub fn euler_steps(settings: &SimulationSettings) -> f64 {
    (settings.t_max / settings.dt).ceil()
}

/// The error for a rocket of `stages` stages, over `limit`.
pub fn too_many_stages(stages: usize, limit: usize) -> ApiError {
    ApiError::field(
        "stage",
        format!("{stages} stages: this server flies rockets of at most {limit} stages"),
    )
}

impl Limits {
    /// Holds one flight to [`Limits::flight_steps`]: an explicit `simulation.max_steps`
    /// above it, or an Euler run whose `t_max / dt` exceeds it, is refused (naming the key
    /// the user can change); otherwise `max_steps` is lowered to the limit.
    ///
    /// `explicit_max_steps` is whether the request gave `simulation.max_steps` itself.
    ///
    /// # Errors
    /// As above.
    pub fn hold_flight(
        &self,
        loaded: &mut LoadedRocket,
        explicit_max_steps: bool,
    ) -> Result<(), ApiError> {
        let s = &mut loaded.settings;
        if explicit_max_steps && s.max_steps > self.flight_steps {
            return Err(ApiError::field(
                "simulation.max_steps",
                format!(
                    "{}: this server flies at most {} steps a flight; leave max_steps out or \
                     give at most that",
                    s.max_steps, self.flight_steps
                ),
            ));
        }
        if s.integrator == IntegratorKind::Euler && euler_steps(s) > self.flight_steps as f64 {
            return Err(ApiError::field(
                "simulation.dt",
                format!(
                    "{} s: t_max = {} s at this step needs {} Euler steps, and this server flies \
                     at most {} a flight; use dt >= {} s or a smaller t_max",
                    s.dt,
                    s.t_max,
                    euler_steps(s),
                    self.flight_steps,
                    s.t_max / self.flight_steps as f64
                ),
            ));
        }
        s.max_steps = s.max_steps.min(self.flight_steps);
        let stages = loaded.rocket.stages().len();
        if stages > self.stages {
            return Err(too_many_stages(stages, self.stages));
        }
        let bound = loaded.settings.record_bound(stages);
        if bound.samples > self.record_samples as f64 {
            let s = &loaded.settings;
            let hint = match bound.driver {
                RecordDriver::OutputInterval => format!(
                    "use output_interval >= {} s or a smaller t_max",
                    s.t_max * stages.max(1) as f64 / self.record_samples as f64
                ),
                RecordDriver::Dt => {
                    "use a larger dt, a smaller t_max or an output_interval".to_owned()
                }
                RecordDriver::MaxSteps | RecordDriver::TMax => {
                    "use a smaller t_max, a smaller max_steps or an output_interval".to_owned()
                }
            };
            return Err(ApiError::field(
                bound.driver.field(),
                format!(
                    "this flight of {stages} stages could record up to {} samples \
                     (t_max = {} s), more than the {} this server records a flight; {hint}",
                    bound.samples, s.t_max, self.record_samples
                ),
            ));
        }
        Ok(())
    }

    /// Holds `flights` flights of a study to [`Limits::study_steps`]: each dopri5 flight
    /// gets an equal share of the budget as its `max_steps` (a flight that needs more fails
    /// alone, with a step-limit error), and the Euler flights' `t_max / dt` must fit what is
    /// left. `settings` yields the settings of every flight of the study; `what` names the
    /// study's size in the message (e.g. `points`) and `hint` says how to shrink it.
    ///
    /// Returns the `max_steps` each dopri5 flight gets.
    ///
    /// # Errors
    /// The Euler flights need more steps than the budget allows.
    pub fn study_budget(
        &self,
        settings: impl Iterator<Item = SimulationSettings>,
        flights: usize,
        what: &str,
        hint: &str,
    ) -> Result<u64, ApiError> {
        let flights_u64 = u64::try_from(flights.max(1)).unwrap_or(u64::MAX);
        let dopri5_share =
            (self.study_steps / flights_u64 / DOPRI5_STEP_WEIGHT).clamp(1, self.flight_steps);
        let mut total = 0.0;
        for s in settings {
            total += match s.integrator {
                IntegratorKind::Euler => euler_steps(&s),
                IntegratorKind::Dopri5 => (dopri5_share * DOPRI5_STEP_WEIGHT) as f64,
            };
        }
        if total > self.study_steps as f64 {
            return Err(ApiError::field(
                what,
                format!(
                    "this study of {flights} flights could take up to {total} Euler steps \
                     (t_max / dt each), more than the {} this server runs in one study; {hint}",
                    self.study_steps
                ),
            ));
        }
        Ok(dopri5_share)
    }
}
