//! Shared helpers: the Table 1 inputs as printed, and a relative-closeness check.

use hydrostage::{Environment, FlightSummary, Rocket, SimulationSettings, Stage, StageSpec, ATM};

#[path = "shared.rs"]
mod shared;
pub use shared::{close, table1};

pub fn env() -> Environment {
    Environment::default()
}

pub fn settings() -> SimulationSettings {
    SimulationSettings::default()
}

pub fn rocket() -> Rocket {
    Rocket::chang_weng_table1()
}

/// Table 1 with sharp-edged orifices (`neck_length = 0` on both stages): the outflow's
/// start-up transient at its fastest, what the refined model's quasi-steady switch is
/// tested on.
pub fn sharp() -> Rocket {
    let specs = (0..2)
        .map(|i| StageSpec {
            neck_length: 0.0,
            ..spec(i)
        })
        .collect();
    Rocket::from_specs(
        "Table 1, sharp-edged orifices",
        specs,
        &[3.75 * hydrostage::ATM],
    )
    .unwrap()
}

/// Table 1's stage `i` (0-based) as a spec, to be modified.
pub fn spec(i: usize) -> StageSpec {
    rocket().stages()[i].spec().clone()
}

/// The Table 1 rocket with the valve's DP replaced, Pa.
pub fn table1_with_dp(dp: f64) -> Rocket {
    Rocket::from_specs("Table 1, other DP", vec![spec(0), spec(1)], &[dp]).unwrap()
}

/// A one-stage rocket from a spec.
pub fn single(spec: StageSpec) -> Rocket {
    Rocket::single("single", Stage::new(spec).unwrap())
}

/// Every figure of the summary and every event.
pub fn summary_figures(s: &FlightSummary) -> Vec<(String, f64)> {
    let mut v = vec![
        ("apogee_m".to_string(), s.apogee_m),
        ("apogee_time_s".into(), s.apogee_time_s),
        ("max_velocity_m_s".into(), s.max_velocity_m_s),
        ("max_acceleration_m_s2".into(), s.max_acceleration_m_s2),
        (
            "max_acceleration_1ms_m_s2".into(),
            s.max_acceleration_1ms_m_s2,
        ),
        ("flight_time_s".into(), s.flight_time_s),
    ];
    if let Some(b) = s.burnout {
        v.extend([
            ("burnout.time_s".into(), b.time_s),
            ("burnout.height_m".into(), b.height_m),
            ("burnout.velocity_m_s".into(), b.velocity_m_s),
        ]);
    }
    for sep in &s.separations {
        v.extend([
            ("separation.time_s".into(), sep.time_s),
            ("separation.height_m".into(), sep.height_m),
            ("separation.velocity_m_s".into(), sep.velocity_m_s),
            ("separation.lower_pressure_pa".into(), sep.lower_pressure_pa),
            ("separation.upper_pressure_pa".into(), sep.upper_pressure_pa),
        ]);
    }
    for b in &s.branches {
        v.extend([
            (format!("{}.apogee_m", b.name), b.apogee_m),
            (format!("{}.apogee_time_s", b.name), b.apogee_time_s),
            (format!("{}.max_velocity_m_s", b.name), b.max_velocity_m_s),
            (
                format!("{}.max_acceleration_m_s2", b.name),
                b.max_acceleration_m_s2,
            ),
            (
                format!("{}.max_acceleration_1ms_m_s2", b.name),
                b.max_acceleration_1ms_m_s2,
            ),
            (format!("{}.end_time_s", b.name), b.end_time_s),
        ]);
        if let Some(v_land) = b.landing_speed_m_s {
            v.push((format!("{}.landing_speed_m_s", b.name), v_land));
        }
        for e in &b.events {
            v.extend([
                (format!("{}.{:?}.time_s", b.name, e.kind), e.time_s),
                (format!("{}.{:?}.height_m", b.name, e.kind), e.height_m),
                (
                    format!("{}.{:?}.velocity_m_s", b.name, e.kind),
                    e.velocity_m_s,
                ),
            ]);
        }
    }
    v
}

#[test]
fn table1_constants_are_the_librarys_inputs() {
    // The hand computations below use the constants of `table1`; they are only meaningful
    // if the library's Table 1 rocket and default environment hold the same numbers.
    use table1::*;
    let r = rocket();
    let (s1, s2) = (&r.stages()[0], &r.stages()[1]);
    assert_eq!(
        (
            s1.dry_mass(),
            s1.bottle_volume(),
            s1.water_volume(),
            s1.pressure()
        ),
        (W1, PSI_B1, PSI_W1, P0)
    );
    assert_eq!(
        (
            s1.inner_area(),
            s1.outer_area(),
            s1.nozzle_area(),
            s1.drag_coefficient()
        ),
        (AI1, ACS1, AE1, CD)
    );
    assert_eq!(
        (
            s2.dry_mass(),
            s2.bottle_volume(),
            s2.water_volume(),
            s2.pressure()
        ),
        (W2, PSI_B2, PSI_W2, P0)
    );
    assert_eq!(
        (
            s2.inner_area(),
            s2.outer_area(),
            s2.nozzle_area(),
            s2.drag_coefficient()
        ),
        (AI2, ACS2, AE2, CD)
    );
    assert_eq!(r.valves()[0].pressure_difference(), DP);
    assert_eq!(DP, 3.75 * ATM);
    let e = env();
    assert_eq!(
        (
            e.ambient_pressure,
            e.air_density,
            e.water_density,
            e.gravity,
            e.heat_capacity_ratio
        ),
        (PE, RHO_AIR, RHO, G, K)
    );
    assert_eq!(settings().dt, DT);
}
