//! The summary as JSON, for `simulate --format json`, and the whole flight for `--json FILE`.

use hydrostage::SolverStats;
use hydrostage::{Event, Flight, FlightSummary, SimulationSettings, Warning};
use hydrostage::{Point, Separation};
use serde::Serialize;

use crate::paper::Comparison;

/// One branch's events.
#[derive(Debug, Serialize)]
pub struct BranchEvents<'a> {
    /// The branch's name.
    pub branch: &'a str,
    /// Its events in time order.
    pub events: &'a [Event],
}

/// One branch's figures (its events are under `events`).
#[derive(Debug, Serialize)]
pub struct BranchFigures<'a> {
    /// The branch's name.
    pub branch: &'a str,
    /// Lowest stage of the body when the branch began, from 1.
    pub first_stage: usize,
    /// m.
    pub apogee_m: f64,
    /// s.
    pub apogee_time_s: f64,
    /// m/s.
    pub max_velocity_m_s: f64,
    /// m/s².
    pub max_acceleration_m_s2: f64,
    /// The largest mean acceleration over any 1 ms (what an accelerometer reads), m/s².
    pub max_acceleration_1ms_m_s2: f64,
    /// The speed at landing, m/s; null when the branch did not land.
    pub landing_speed_m_s: Option<f64>,
    /// s.
    pub end_time_s: f64,
    /// Whether it ended by landing.
    pub landed: bool,
}

/// The JSON form of a summary.
#[derive(Debug, Serialize)]
pub struct SummaryJson<'a> {
    /// The rocket's name.
    pub rocket: &'a str,
    /// `chang-weng`.
    pub model: &'static str,
    /// `euler`.
    pub integrator: &'static str,
    /// The fixed step (Euler), s.
    pub dt_s: f64,
    /// Relative tolerance (dopri5).
    pub rtol: f64,
    /// Absolute tolerance, scaled (dopri5).
    pub atol: f64,
    /// m.
    pub apogee_m: f64,
    /// s.
    pub apogee_time_s: f64,
    /// m/s.
    pub max_velocity_m_s: f64,
    /// m/s².
    pub max_acceleration_m_s2: f64,
    /// The largest mean acceleration over any 1 ms (what an accelerometer reads), m/s².
    pub max_acceleration_1ms_m_s2: f64,
    /// End of the main body's last thrust.
    pub burnout: Option<&'a Point>,
    /// The first separation, or null.
    pub separation: Option<&'a Separation>,
    /// Every separation (more than one only with three or more stages).
    pub separations: &'a [Separation],
    /// s.
    pub flight_time_s: f64,
    /// Events per branch.
    pub events: Vec<BranchEvents<'a>>,
    /// Figures per branch.
    pub branches: Vec<BranchFigures<'a>>,
    /// `{kind, message}`.
    pub warnings: &'a [Warning],
    /// Integrator work.
    pub stats: SolverStats,
    /// For the paper's validation case: the comparison with Table 1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub paper: Option<Comparison>,
}

/// Builds the JSON form of `s`.
pub fn summary<'a>(
    s: &'a FlightSummary,
    settings: &SimulationSettings,
    paper: Option<Comparison>,
) -> SummaryJson<'a> {
    SummaryJson {
        rocket: &s.rocket,
        model: settings.model.as_str(),
        integrator: settings.integrator.as_str(),
        dt_s: settings.dt,
        rtol: settings.tolerances().0,
        atol: settings.tolerances().1,
        apogee_m: s.apogee_m,
        apogee_time_s: s.apogee_time_s,
        max_velocity_m_s: s.max_velocity_m_s,
        max_acceleration_m_s2: s.max_acceleration_m_s2,
        max_acceleration_1ms_m_s2: s.max_acceleration_1ms_m_s2,
        burnout: s.burnout.as_ref(),
        separation: s.separation(),
        separations: &s.separations,
        flight_time_s: s.flight_time_s,
        events: s
            .branches
            .iter()
            .map(|b| BranchEvents {
                branch: &b.name,
                events: &b.events,
            })
            .collect(),
        branches: s
            .branches
            .iter()
            .map(|b| BranchFigures {
                branch: &b.name,
                first_stage: b.first_stage,
                apogee_m: b.apogee_m,
                apogee_time_s: b.apogee_time_s,
                max_velocity_m_s: b.max_velocity_m_s,
                max_acceleration_m_s2: b.max_acceleration_m_s2,
                max_acceleration_1ms_m_s2: b.max_acceleration_1ms_m_s2,
                landing_speed_m_s: b.landing_speed_m_s,
                end_time_s: b.end_time_s,
                landed: b.landed,
            })
            .collect(),
        warnings: &s.warnings,
        stats: s.stats,
        paper,
    }
}

/// The whole flight for `--json FILE`: the summary as above and every branch's samples.
#[derive(Debug, Serialize)]
pub struct FlightJson<'a> {
    /// As `simulate --format json`.
    pub summary: SummaryJson<'a>,
    /// `{branches: [{name, stage_count, samples: [{time_s, ..., stages: [..]}]}]}`.
    pub record: &'a hydrostage::FlightRecord,
}

/// Builds the whole-flight JSON.
pub fn flight<'a>(
    f: &'a Flight,
    settings: &SimulationSettings,
    paper: Option<Comparison>,
) -> FlightJson<'a> {
    FlightJson {
        summary: summary(&f.summary, settings, paper),
        record: &f.record,
    }
}
