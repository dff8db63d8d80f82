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
    /// Most samples of a Monte Carlo (its flights are also held to
    /// [`Limits::study_steps`]).
    pub montecarlo_samples: usize,
    /// Largest `/api/thrust` and `/api/fit` request body, bytes: a load-cell record is hundreds of
    /// kilobytes of text (the ASEN records: 250 to 500 kB).
    pub thrust_body_bytes: usize,
    /// Most measured records in one `/api/thrust` or `/api/fit` request.
    pub thrust_records: usize,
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
    /// Light flights run at once by `/api/simulate` and `/api/check` (others wait their
    /// turn).
    pub concurrent_flights: usize,
    /// A flight whose record could hold more samples than this ([`Limits::weigh`]) is
    /// heavy: it waits in a queue of its own, so that light flights are not held up by it.
    pub heavy_flight_samples: u64,
    /// Heavy flights run at once (others wait their turn).
    pub concurrent_heavy_flights: usize,
    /// Studies run at once (others wait their turn).
    pub concurrent_studies: usize,
    /// Connections open at once; one more is answered 503 and closed. `hydrostage serve`
    /// lowers it to what the process's open-file limit allows ([`Limits::within_open_files`]).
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
    /// 64 KiB bodies (16 MiB and 32 records for `/api/thrust`); 1 000 000 steps a flight; 10 stages and 2 000 000 recorded samples
    /// a flight; 201 sweep points; 10 000 Monte Carlo samples; 50 000 000 Euler steps a study; 200 iterations and 4
    /// variables an optimisation; 1 000 samples a branch in an answer; 256 MiB of cached
    /// answers; twice as many light flights at once as there are cores, heavy flights
    /// (records of more than 500 000 samples) one for every two cores, two studies at once,
    /// and 30 s in the queue; 4 096 connections, closed after 30 s idle, and 120 s a
    /// request.
    ///
    /// The heavy threshold, a quarter of the record limit: the Table 1 rocket as shipped
    /// (Euler at 0.5 ms for 60 s, two branches: 240 000 samples at most) is light with
    /// room to spare, and the flights of a fine output grid near the record limit, which
    /// take seconds each, are heavy.
    fn default() -> Self {
        let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
        Self {
            body_bytes: 64 * 1024,
            flight_steps: 1_000_000,
            stages: 10,
            record_samples: 2_000_000,
            sweep_points: 201,
            montecarlo_samples: 10_000,
            thrust_body_bytes: 16 * 1024 * 1024,
            thrust_records: 32,
            study_steps: 50_000_000,
            optimize_iterations: 200,
            optimize_variables: 4,
            default_series_points: 1000,
            cache_bytes: 256 * 1024 * 1024,
            concurrent_flights: 2 * cores,
            heavy_flight_samples: 500_000,
            concurrent_heavy_flights: (cores / 2).max(1),
            concurrent_studies: 2,
            queue_wait: Duration::from_secs(30),
            connections: 4096,
            idle_timeout: Duration::from_secs(30),
            request_timeout: Duration::from_secs(120),
        }
    }
}

/// Which queue a flight waits in ([`Limits::weigh`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlightWeight {
    /// A flight whose record is bounded by [`Limits::heavy_flight_samples`] or less.
    Light,
    /// A flight that could record more.
    Heavy,
}

/// Connections over the cap being answered 503 at once, at most ([`crate::conn`]): each
/// holds an open file for up to a second, so a flood of them must not use up the files
/// the server keeps in reserve ([`RESERVED_FILES`]). One more is closed at once,
/// unanswered.
pub const REFUSING: usize = 512;

/// Open files `hydrostage serve` keeps for other things than connections: the listener,
/// the runtime's own (epoll, its wakers), the standard streams, what the system libraries
/// open (the CPU count is read from /proc and cgroup files), with room to spare; and
/// [`REFUSING`] for connections over the cap, each open while it is told so.
pub const RESERVED_FILES: u64 = 64 + REFUSING as u64;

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
    /// These limits with [`Limits::connections`] lowered, if need be, so that the
    /// connections and [`RESERVED_FILES`] fit within `open_files` (the process's limit of
    /// open files): a client over the cap is then answered 503 at once, instead of the
    /// server failing to accept it and pausing (`EMFILE`). At least one connection, and at
    /// least half the files for connections when the limit is too low for the reserve.
    #[must_use]
    pub fn within_open_files(mut self, open_files: u64) -> Self {
        let usable = open_files
            .saturating_sub(RESERVED_FILES)
            .max(open_files / 2)
            .max(1);
        self.connections = self
            .connections
            .min(usize::try_from(usable).unwrap_or(usize::MAX));
        self
    }

    /// Which queue a flight of a rocket of `stages` stages flown with `settings` waits in:
    /// heavy when its record could hold more than [`Limits::heavy_flight_samples`]
    /// ([`SimulationSettings::record_bound`]). A dopri5 flight without an output grid is
    /// light whatever its bound: it records a sample an adaptive step (tens to thousands
    /// for the rockets this server flies; Table 1 takes 25) and its closed-form coasts one
    /// every 0.01 s until landing, and the bound's `max_steps` is a guard, not an estimate.
    pub fn weigh(&self, settings: &SimulationSettings, stages: usize) -> FlightWeight {
        let adaptive =
            settings.integrator == IntegratorKind::Dopri5 && settings.output_interval.is_none();
        if !adaptive && settings.record_bound(stages).samples > self.heavy_flight_samples as f64 {
            FlightWeight::Heavy
        } else {
            FlightWeight::Light
        }
    }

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flights_are_heavy_by_their_record_bound() {
        let limits = Limits::default();
        let table1 = hydrostage_config::builtin_table1().settings;
        let weigh = |s: SimulationSettings| limits.weigh(&s, 2);
        // Euler at 0.5 ms for 60 s: 240 000 samples at most; at 0.1 ms, 1 200 000.
        assert_eq!(weigh(table1), FlightWeight::Light);
        assert_eq!(
            weigh(SimulationSettings { dt: 1e-4, ..table1 }),
            FlightWeight::Heavy
        );
        let dopri5 = SimulationSettings {
            integrator: IntegratorKind::Dopri5,
            max_steps: limits.flight_steps,
            ..table1
        };
        assert_eq!(weigh(dopri5), FlightWeight::Light);
        // A grid: 2 × (60 s / 1 ms + 1) samples is light, 2 × (60 s / 0.1 ms + 1) heavy.
        let grid = |dt| SimulationSettings {
            output_interval: Some(dt),
            ..dopri5
        };
        assert_eq!(weigh(grid(1e-3)), FlightWeight::Light);
        assert_eq!(weigh(grid(1e-4)), FlightWeight::Heavy);
    }

    #[test]
    fn connections_fit_the_open_file_limit() {
        let limits = Limits::default();
        let cap = |files| limits.clone().within_open_files(files).connections;
        assert_eq!(cap(1_000_000), limits.connections);
        assert_eq!(cap(2000), 2000 - RESERVED_FILES as usize);
        assert_eq!(cap(1024), 512);
        assert_eq!(cap(100), 50);
        assert_eq!(cap(1), 1);
        assert_eq!(cap(0), 1);
    }
}
