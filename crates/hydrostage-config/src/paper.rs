//! The paper's validation case (Chang & Weng, Table 1) and the comparison with it.

use hydrostage::{Environment, Rocket};
use serde::Serialize;

/// The paper's predicted maximum height of the second stage, m (Table 1, "Theoretical").
pub const PAPER_APOGEE_M: f64 = 80.35;
/// The measured maximum height, m (Table 1, "Experimental").
pub const MEASURED_APOGEE_M: f64 = 76.67;
/// Its spread, ± m.
pub const MEASURED_SPREAD_M: f64 = 0.62;

/// A simulated apogee beside the paper's figures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Comparison {
    /// Measured, m.
    pub measured_apogee_m: f64,
    /// ± m.
    pub measured_spread_m: f64,
    /// The paper's prediction, m.
    pub paper_apogee_m: f64,
    /// The paper's absolute percentage error against the measurement, least and most, %
    /// (the paper prints 3.96–5.65 %).
    pub paper_error_percent: [f64; 2],
    /// hydrostage's apogee, m.
    pub hydrostage_apogee_m: f64,
    /// hydrostage against the paper's prediction, signed, %.
    pub gap_to_paper_percent: f64,
    /// hydrostage's absolute percentage error against the measurement, least and most, %.
    pub hydrostage_error_percent: [f64; 2],
}

/// Absolute percentage error of `x` against the measured value, over its ± range, as the
/// paper computes it: least and most.
fn error_range(x: f64) -> [f64; 2] {
    let lo = MEASURED_APOGEE_M - MEASURED_SPREAD_M;
    let hi = MEASURED_APOGEE_M + MEASURED_SPREAD_M;
    let a = ((x - lo) / lo).abs() * 100.0;
    let b = ((x - hi) / hi).abs() * 100.0;
    if x >= lo && x <= hi {
        [0.0, a.max(b)]
    } else {
        [a.min(b), a.max(b)]
    }
}

/// Compares `apogee_m` with Table 1.
pub fn compare(apogee_m: f64) -> Comparison {
    Comparison {
        measured_apogee_m: MEASURED_APOGEE_M,
        measured_spread_m: MEASURED_SPREAD_M,
        paper_apogee_m: PAPER_APOGEE_M,
        paper_error_percent: error_range(PAPER_APOGEE_M),
        hydrostage_apogee_m: apogee_m,
        gap_to_paper_percent: (apogee_m - PAPER_APOGEE_M) / PAPER_APOGEE_M * 100.0,
        hydrostage_error_percent: error_range(apogee_m),
    }
}

/// Whether `rocket` in `env` is the paper's validation case (values equal to 1e-9
/// relative; names do not matter). The paper flies from a bare pad with no parachute, so a
/// rocket on a launch tube or with a parachute is not its case.
pub fn is_table1(rocket: &Rocket, env: &Environment) -> bool {
    let reference = Rocket::chang_weng_table1();
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs());
    let stages_match = rocket.stages().len() == reference.stages().len()
        && rocket
            .stages()
            .iter()
            .zip(reference.stages())
            .all(|(s, r)| {
                let (s, r) = (s.spec(), r.spec());
                [
                    (s.dry_mass, r.dry_mass),
                    (s.bottle_volume, r.bottle_volume),
                    (s.water_volume, r.water_volume),
                    (s.pressure, r.pressure),
                    (s.inner_area, r.inner_area),
                    (s.outer_area, r.outer_area),
                    (s.nozzle_area, r.nozzle_area),
                    (s.drag_coefficient, r.drag_coefficient),
                ]
                .iter()
                .all(|&(a, b)| close(a, b))
            });
    let valves_match = rocket.valves().len() == reference.valves().len()
        && rocket
            .valves()
            .iter()
            .zip(reference.valves())
            .all(|(a, b)| close(a.pressure_difference(), b.pressure_difference()));
    let d = Environment::default();
    let env_match = [
        (env.ambient_pressure, d.ambient_pressure),
        (env.air_density, d.air_density),
        (env.water_density, d.water_density),
        (env.gravity, d.gravity),
        (env.temperature, d.temperature),
        (env.heat_capacity_ratio, d.heat_capacity_ratio),
    ]
    .iter()
    .all(|&(a, b)| close(a, b));
    let bare = rocket.launcher().active_tube().is_none()
        && rocket.stages().iter().all(|s| s.parachute().is_none());
    stages_match && valves_match && env_match && bare
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_papers_own_error_range_is_reproduced() {
        // Table 1 prints 3.96 - 5.65 % for 80.35 m against 76.67 ± 0.62 m.
        let c = compare(80.35);
        assert!((c.paper_error_percent[0] - 3.96).abs() < 0.005, "{c:?}");
        assert!((c.paper_error_percent[1] - 5.65).abs() < 0.005, "{c:?}");
        assert_eq!(c.gap_to_paper_percent, 0.0);
    }

    #[test]
    fn recognises_table1() {
        assert!(is_table1(
            &Rocket::chang_weng_table1(),
            &Environment::default()
        ));
        let env = Environment {
            gravity: 9.80665,
            ..Environment::default()
        };
        assert!(!is_table1(&Rocket::chang_weng_table1(), &env));
        let table1 = Rocket::chang_weng_table1();
        let tube = |length| {
            let tube = hydrostage::LaunchTube::new(hydrostage::LaunchTubeSpec {
                outer_area: 1.7e-4,
                length,
                gas_volume: 0.0,
            })
            .unwrap();
            table1
                .clone()
                .with_launcher(hydrostage::Launcher::with_tube(tube))
                .unwrap()
        };
        assert!(!is_table1(&tube(0.3), &Environment::default()));
        // A tube of length 0 takes no part in the flight.
        assert!(is_table1(&tube(0.0), &Environment::default()));
        let chute = hydrostage::Parachute::new(hydrostage::ParachuteSpec {
            drag_coefficient: 1.5,
            area: 0.07,
            deploy: hydrostage::Deploy::Apogee,
            delay: 0.0,
            inflation_time: 0.2,
            max_deploy_speed: None,
        })
        .unwrap();
        let mut stages = table1.stages().to_vec();
        stages[1] = stages[1].clone().with_parachute(chute);
        let recovered = Rocket::new(table1.name(), stages, table1.valves().to_vec()).unwrap();
        assert!(!is_table1(&recovered, &Environment::default()));
    }
}
