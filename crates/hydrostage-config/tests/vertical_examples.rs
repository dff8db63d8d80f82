//! Every shipped example that launches straight up in calm air flies as the
//! one-dimensional flight it is: its figures by the general three-dimensional path (forced,
//! `hydrostage::flight::force_general_path`) are the vertical path's to 1e-9 relative (the
//! issue's tolerance), under both models and both integrators.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use std::path::Path;

use hydrostage::flight::force_general_path;
use hydrostage::{simulate_summary, FlightSummary, IntegratorKind, ModelKind, SimulationSettings};

fn figures(f: &FlightSummary) -> Vec<(String, f64)> {
    let mut v = vec![
        ("apogee_m".to_string(), f.apogee_m),
        ("flight_time_s".to_string(), f.flight_time_s),
    ];
    for b in &f.branches {
        v.push((format!("{} apogee_m", b.name), b.apogee_m));
        v.push((format!("{} apogee_time_s", b.name), b.apogee_time_s));
        v.push((format!("{} max_velocity_m_s", b.name), b.max_velocity_m_s));
        v.push((
            format!("{} max_acceleration_m_s2", b.name),
            b.max_acceleration_m_s2,
        ));
        v.push((
            format!("{} max_acceleration_1ms_m_s2", b.name),
            b.max_acceleration_1ms_m_s2,
        ));
        v.push((format!("{} end_time_s", b.name), b.end_time_s));
        v.push((
            format!("{} landing_speed_m_s", b.name),
            b.landing_speed_m_s.unwrap_or(-1.0),
        ));
        for (i, e) in b.events.iter().enumerate() {
            v.push((format!("{} event {i} {:?} time", b.name, e.kind), e.time_s));
            v.push((
                format!("{} event {i} {:?} height", b.name, e.kind),
                e.height_m,
            ));
        }
    }
    v
}

#[test]
fn vertical_examples_fly_the_same_by_the_general_path() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut checked = 0;
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    for path in files {
        let loaded = hydrostage_config::load(&path).unwrap();
        let launcher = loaded.rocket.launcher();
        if !(launcher.is_vertical() && loaded.environment.wind.is_calm()) {
            continue;
        }
        for model in [ModelKind::ChangWeng, ModelKind::Refined] {
            for integrator in [IntegratorKind::Euler, IntegratorKind::Dopri5] {
                let s = SimulationSettings {
                    model,
                    integrator,
                    ..loaded.settings
                };
                let what = format!("{}, {model:?}, {integrator:?}", path.display());
                let one = simulate_summary(&loaded.rocket, &loaded.environment, &s).unwrap();
                force_general_path(true);
                let general = simulate_summary(&loaded.rocket, &loaded.environment, &s);
                force_general_path(false);
                let general = general.unwrap();
                let (a, b) = (figures(&one), figures(&general));
                assert_eq!(a.len(), b.len(), "{what}");
                for ((name, x), (_, y)) in a.iter().zip(&b) {
                    assert!(
                        (x - y).abs() <= 1e-9 * x.abs().max(y.abs()).max(1.0),
                        "{what} {name}: {x} against {y}"
                    );
                }
                checked += 1;
            }
        }
    }
    assert!(
        checked >= 16,
        "{checked} runs: the vertical examples went missing"
    );
}
