//! The summary as JSON, for `simulate --format json`, and the whole flight for `--json FILE`.
//! Events serialize as the library's [`Event`]: `kind`, `stage`, `time_s`, `height_m`,
//! `velocity_m_s`, `x_m`, `y_m`, `speed_m_s`, and `pressure_pa` where the event has one.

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
    /// Where it landed, m east of the pad; null when the branch did not land.
    pub landing_x_m: Option<f64>,
    /// Where it landed, m north of the pad; null when the branch did not land.
    pub landing_y_m: Option<f64>,
    /// The landing point's distance from the pad over the ground, m; null when the branch
    /// did not land.
    pub range_m: Option<f64>,
    /// The landing point's bearing from the pad, degrees clockwise from north in [0, 360)
    /// (0 on the pad); null when the branch did not land.
    pub bearing_deg: Option<f64>,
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
    /// The speed off the launch rail, m/s; null without a rail (or if the rocket never
    /// left it).
    pub rail_exit_speed_m_s: Option<f64>,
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
        rail_exit_speed_m_s: s.rail_exit_speed_m_s,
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
                landing_x_m: b.landing_x_m,
                landing_y_m: b.landing_y_m,
                range_m: b.range_m,
                bearing_deg: b.bearing_deg,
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

#[cfg(test)]
mod tests {
    use super::*;
    use hydrostage::{Environment, Launcher, Rocket};
    use serde_json::Value;

    fn json_of(s: &FlightSummary) -> Value {
        serde_json::to_value(summary(s, &SimulationSettings::default(), None)).unwrap()
    }

    /// Table 1 flies straight up in still air: every branch lands on the pad (0 m east, 0 m
    /// north, range 0, bearing 0 by the library's convention), there is no rail, and every
    /// event is on the pad's vertical with its speed the magnitude of its vertical velocity.
    #[test]
    fn a_vertical_flight_lands_every_branch_on_the_pad() {
        let s = hydrostage::simulate_summary(
            &Rocket::chang_weng_table1(),
            &Environment::default(),
            &SimulationSettings::default(),
        )
        .unwrap();
        let v = json_of(&s);
        assert!(v["rail_exit_speed_m_s"].is_null(), "{v}");
        let branches = v["branches"].as_array().unwrap();
        assert_eq!(branches.len(), 2);
        for b in branches {
            assert_eq!(b["landed"], true, "{b}");
            for key in ["landing_x_m", "landing_y_m", "range_m", "bearing_deg"] {
                assert_eq!(b[key].as_f64(), Some(0.0), "{key}: {b}");
            }
        }
        for group in v["events"].as_array().unwrap() {
            for e in group["events"].as_array().unwrap() {
                assert_eq!(
                    (e["x_m"].as_f64(), e["y_m"].as_f64()),
                    (Some(0.0), Some(0.0))
                );
                let vz = e["velocity_m_s"].as_f64().unwrap();
                assert_eq!(e["speed_m_s"].as_f64(), Some(vz.abs()), "{e}");
            }
        }
    }

    /// The figures go to their own keys (a swap of east and north, or of range and bearing,
    /// fails), and a branch that did not land has null for each.
    #[test]
    fn landing_point_and_rail_exit_keys_carry_the_summarys_figures() {
        let mut s = hydrostage::simulate_summary(
            &Rocket::chang_weng_table1(),
            &Environment::default(),
            &SimulationSettings::default(),
        )
        .unwrap();
        s.rail_exit_speed_m_s = Some(12.5);
        let main = &mut s.branches[0];
        main.landing_x_m = Some(30.0);
        main.landing_y_m = Some(-40.0);
        main.range_m = Some(50.0);
        main.bearing_deg = Some(143.13);
        let spent = &mut s.branches[1];
        spent.landed = false;
        spent.landing_speed_m_s = None;
        spent.landing_x_m = None;
        spent.landing_y_m = None;
        spent.range_m = None;
        spent.bearing_deg = None;
        let v = json_of(&s);
        assert_eq!(v["rail_exit_speed_m_s"].as_f64(), Some(12.5));
        let main = &v["branches"][0];
        assert_eq!(main["landing_x_m"].as_f64(), Some(30.0));
        assert_eq!(main["landing_y_m"].as_f64(), Some(-40.0));
        assert_eq!(main["range_m"].as_f64(), Some(50.0));
        assert_eq!(main["bearing_deg"].as_f64(), Some(143.13));
        let spent = &v["branches"][1];
        for key in [
            "landing_speed_m_s",
            "landing_x_m",
            "landing_y_m",
            "range_m",
            "bearing_deg",
        ] {
            assert!(spent[key].is_null(), "{key}: {spent}");
        }
    }

    /// A 45° launch towards the east lands east of the pad, on the launch azimuth.
    #[test]
    fn a_launch_at_45_degrees_to_the_east_lands_east_of_the_pad() {
        let rocket = Rocket::chang_weng_table1()
            .with_launcher(Launcher {
                elevation: 45f64.to_radians(),
                azimuth: 90f64.to_radians(),
                ..Launcher::default()
            })
            .unwrap();
        let s = hydrostage::simulate_summary(
            &rocket,
            &Environment::default(),
            &SimulationSettings::default(),
        )
        .unwrap();
        let v = json_of(&s);
        let main = &v["branches"][0];
        let x = main["landing_x_m"].as_f64().unwrap();
        let y = main["landing_y_m"].as_f64().unwrap();
        let range = main["range_m"].as_f64().unwrap();
        assert!(x > 0.0, "{main}");
        // In still air nothing pushes the rocket off the rail's vertical plane: y is zero
        // to the rounding of the rail's direction (sin and cos of 90°).
        assert!(y.abs() < 1e-6 * range, "{main}");
        assert!((range - x.hypot(y)).abs() <= 1e-12 * range, "{main}");
        assert!(
            (main["bearing_deg"].as_f64().unwrap() - 90.0).abs() < 1e-6,
            "{main}"
        );
    }
}
