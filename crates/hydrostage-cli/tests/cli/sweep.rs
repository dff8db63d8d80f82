//! `hydrostage sweep`: one parameter or a grid, each point the flight `simulate` flies.

use std::fs;

use crate::support::{
    assert_png_drawn, f, json, read_csv, run, simulated, table1_with_water, FIGURES,
};

#[test]
fn a_sweep_is_the_same_flights_run_one_by_one() {
    let dir = tempfile::tempdir().unwrap();
    let csv_path = dir.path().join("sweep.csv");
    let args = [
        "sweep",
        "--param",
        "stage.1.water_volume=400mL..800mL:5",
        "--fixed-total-water",
        "0.9 L",
        "--dt",
        "0.001",
        "--csv",
        csv_path.to_str().unwrap(),
        "--format",
        "json",
    ];
    let out = json(&args);
    assert_eq!(
        out["parameters"],
        serde_json::json!(["stage.1.water_volume", "stage.2.water_volume"])
    );
    assert_eq!(out["shape"], serde_json::json!([5]));
    let rows = out["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 5);
    let (header, csv_rows) = read_csv(&csv_path);
    let mut expected_header = vec![
        "stage.1.water_volume".to_owned(),
        "stage.2.water_volume".to_owned(),
    ];
    expected_header.extend(FIGURES.iter().map(|s| s.to_string()));
    expected_header.extend(["warnings".to_owned(), "error".to_owned()]);
    assert_eq!(header, expected_header);
    assert_eq!(csv_rows.len(), 5);
    for (i, (row, csv_row)) in rows.iter().zip(&csv_rows).enumerate() {
        let w1 = row["stage.1.water_volume"].as_f64().unwrap();
        let w2 = row["stage.2.water_volume"].as_f64().unwrap();
        // The range's ends are exact, and the pair always sums to the total (to an ulp).
        let expected_w1 = [400e-6, 500e-6, 600e-6, 700e-6, 800e-6][i];
        assert!((w1 - expected_w1).abs() <= 1e-18, "{w1}");
        assert!((w1 + w2 - 0.0009).abs() <= 1e-18, "{w1} + {w2}");
        assert_eq!(f(&csv_row[0]), w1);
        assert_eq!(f(&csv_row[1]), w2);
        // The same flight, flown alone by `simulate` with the same settings: identical.
        let rocket = table1_with_water(dir.path(), &format!("r{i}.toml"), w1, w2);
        let single = json(&[
            "simulate",
            rocket.to_str().unwrap(),
            "--dt",
            "0.001",
            "--format",
            "json",
        ]);
        for (k, name) in FIGURES.iter().enumerate() {
            assert_eq!(
                row[*name].as_f64().unwrap(),
                simulated(&single, name),
                "row {i} {name}"
            );
            assert_eq!(
                f(&csv_row[2 + k]),
                simulated(&single, name),
                "csv row {i} {name}"
            );
        }
    }
}

#[test]
fn a_grid_sweep_is_row_major_and_plots_a_heat_map() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("grid.png");
    let out = json(&[
        "sweep",
        "--param",
        "stage.*.pressure=6atm,7atm,8atm",
        "--param",
        "check_valve.pressure_difference=1atm..4atm:4",
        "--plot",
        png.to_str().unwrap(),
        "--format",
        "json",
    ]);
    let rows = out["rows"].as_array().unwrap();
    assert_eq!(out["shape"], serde_json::json!([3, 4]));
    assert_eq!(rows.len(), 12);
    for (k, row) in rows.iter().enumerate() {
        let p = row["stage.*.pressure"].as_f64().unwrap();
        let dp = row["check_valve.pressure_difference"].as_f64().unwrap();
        assert_eq!(p, [6.0, 7.0, 8.0][k / 4] * 101_325.0);
        assert!((dp - [1.0, 2.0, 3.0, 4.0][k % 4] * 101_325.0).abs() < 1e-9);
    }
    assert_png_drawn(&png, (1100, 760));
    // One parameter: a curve, as SVG.
    let svg = dir.path().join("curve.svg");
    let r = run(&[
        "sweep",
        "--param",
        "stage.1.water_volume=300mL..800mL:6",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("largest apogee_m"), "{}", r.stdout);
    let text = fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("stage.1.water_volume (mL)"));
    let png = dir.path().join("curve.png");
    let r = run(&[
        "sweep",
        "--param",
        "stage.1.water_volume=300mL..800mL:6",
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_png_drawn(&png, (1000, 680));
}
