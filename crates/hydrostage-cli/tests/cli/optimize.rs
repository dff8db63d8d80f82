//! `hydrostage optimize`: the optimum is a flight `simulate` agrees with.

use crate::support::{
    assert_png_drawn, json, simulated, table1_with, table1_with_water, write_rocket, FIGURES,
};

#[test]
fn the_optimum_is_a_flight_simulate_agrees_with() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("opt.png");
    let out = json(&[
        "optimize",
        "--vary",
        "stage.1.water_volume=300mL..700mL",
        "--fixed-total-water",
        "720mL",
        "--plot",
        png.to_str().unwrap(),
        "--format",
        "json",
    ]);
    let w1 = out["stage.1.water_volume"].as_f64().unwrap();
    let w2 = out["stage.2.water_volume"].as_f64().unwrap();
    assert!((300.0 * 1e-6..=700.0 * 1e-6).contains(&w1), "{w1}");
    assert!((w1 + w2 - 720e-6).abs() <= 1e-18);
    assert_eq!(out["method"], "brent");
    let evaluations = out["evaluations"].as_u64().unwrap();
    assert!(evaluations >= 3, "{out}");
    let rocket = table1_with_water(dir.path(), "opt.toml", w1, w2);
    let single = json(&["simulate", rocket.to_str().unwrap(), "--format", "json"]);
    for name in FIGURES {
        assert_eq!(
            out[name].as_f64().unwrap(),
            simulated(&single, name),
            "{name}"
        );
    }
    // The optimum beats the Table 1 split (600 + 120 mL) and both ends of the range, each
    // flown alone.
    for (a, b) in [(600e-6, 120e-6), (300e-6, 420e-6), (700e-6, 20e-6)] {
        let other = table1_with_water(dir.path(), "other.toml", a, b);
        let s = json(&["simulate", other.to_str().unwrap(), "--format", "json"]);
        assert!(
            out["apogee_m"].as_f64().unwrap() >= s["apogee_m"].as_f64().unwrap(),
            "{a}"
        );
    }
    assert_png_drawn(&png, (1000, 680));
}

#[test]
fn a_two_parameter_optimum_is_a_flight_simulate_agrees_with() {
    let dir = tempfile::tempdir().unwrap();
    let out = json(&[
        "optimize",
        "--vary",
        "stage.1.water_volume=400mL..650mL",
        "--vary",
        "check_valve.pressure_difference=2atm..5atm",
        "--integrator",
        "dopri5",
        "--format",
        "json",
    ]);
    assert_eq!(out["method"], "nelder-mead");
    let w1 = out["stage.1.water_volume"].as_f64().unwrap();
    let dp = out["check_valve.pressure_difference"].as_f64().unwrap();
    assert!((400.0 * 1e-6..=650.0 * 1e-6).contains(&w1), "{w1}");
    assert!((2.0 * 101_325.0..=5.0 * 101_325.0).contains(&dp), "{dp}");
    let text = table1_with(
        "water_volume = \"600 mL\"",
        &format!("water_volume = {w1:?}"),
    )
    .replace(
        "pressure_difference = \"3.75 atm\"",
        &format!("pressure_difference = {dp:?}"),
    );
    let rocket = write_rocket(dir.path(), "nm.toml", &text);
    let single = json(&[
        "simulate",
        rocket.to_str().unwrap(),
        "--integrator",
        "dopri5",
        "--format",
        "json",
    ]);
    for name in FIGURES {
        assert_eq!(
            out[name].as_f64().unwrap(),
            simulated(&single, name),
            "{name}"
        );
    }
    // Better than the Table 1 design flown the same way.
    let table1 = json(&["simulate", "--integrator", "dopri5", "--format", "json"]);
    assert!(out["apogee_m"].as_f64().unwrap() > table1["apogee_m"].as_f64().unwrap());
}
