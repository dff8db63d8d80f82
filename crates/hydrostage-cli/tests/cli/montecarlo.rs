//! `hydrostage montecarlo`: reproducible samples, their statistics and the histogram.

use std::fs;

use serde_json::Value;

use crate::support::{assert_png_drawn, column, examples, f, hydrostage, json, read_csv, run};

#[test]
fn monte_carlo_is_reproducible_whatever_the_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let rocket = examples().join("chang-weng-table1-uncertainty.toml");
    let mc = |threads: &str, seed: &str, name: &str| -> (String, String) {
        let csv_path = dir.path().join(name);
        let out = hydrostage()
            .env("RAYON_NUM_THREADS", threads)
            .args([
                "montecarlo",
                rocket.to_str().unwrap(),
                "--samples",
                "300",
                "--seed",
                seed,
                "--dt",
                "0.001",
                "--samples-csv",
                csv_path.to_str().unwrap(),
                "--format",
                "json",
            ])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        (
            String::from_utf8(out.stdout).unwrap(),
            fs::read_to_string(csv_path).unwrap(),
        )
    };
    let (json1, csv1) = mc("1", "7", "one.csv");
    let (json2, csv2) = mc("2", "7", "two.csv");
    assert_eq!(json1, json2);
    assert_eq!(csv1, csv2);
    let (json3, csv3) = mc("2", "8", "three.csv");
    assert_ne!(csv1, csv3, "another seed draws other samples");
    assert_ne!(json1, json3);

    // The statistics are those of the streamed samples.
    let stats: Value = serde_json::from_str(&json1).unwrap();
    assert_eq!(stats["samples"], 300);
    assert_eq!(stats["succeeded"], 300);
    let (header, rows) = read_csv(&dir.path().join("one.csv"));
    assert_eq!(rows.len(), 300);
    // The inputs in the order of their paths (the file's order does not change the draws).
    assert_eq!(&header[..2], ["sample", "check_valve.pressure_difference"]);
    assert!(header.iter().any(|h| h == "stage.*.pressure"), "{header:?}");
    let k = column(&header, "apogee_m");
    let mut apogees: Vec<f64> = rows.iter().map(|r| f(&r[k])).collect();
    let mean = apogees.iter().sum::<f64>() / 300.0;
    let a = &stats["apogee_m"];
    // Welford's running mean vs a plain sum: equal to 1e-12 relative.
    assert!(
        (a["mean"].as_f64().unwrap() - mean).abs() <= 1e-12 * mean,
        "{a}"
    );
    apogees.sort_by(f64::total_cmp);
    assert_eq!(a["min"].as_f64().unwrap(), apogees[0]);
    assert_eq!(a["max"].as_f64().unwrap(), apogees[299]);
    // Nearest-rank median (rank ceil(0.5 × 300) = 150), to the sketch's stated 1e-4.
    let p50 = a["p50"].as_f64().unwrap();
    assert!(
        (p50 - apogees[149]).abs() <= 1e-4 * apogees[149],
        "{p50} vs {}",
        apogees[149]
    );
    // The measured 76.67 m, placed among the samples: the fraction below it.
    let below = apogees.iter().filter(|&&x| x < 76.67).count() as f64;
    assert_eq!(stats["measured"]["apogee_m"], 76.67);
    assert!(
        (stats["measured"]["percentile"].as_f64().unwrap() - 100.0 * below / 300.0).abs() < 1e-9
    );
    for name in ["std", "p5", "p95"] {
        assert!(a[name].as_f64().unwrap().is_finite(), "{name}");
    }
    assert_eq!(stats["inputs"]["stage.1.water_volume"]["count"], 300);
    // Each branch's landing point is a pair of columns, and the JSON's dispersion counts
    // are the CSV's: every flight landed its main body and (separating) its spent stage.
    let branches = ["main", "spent-stage-1"];
    for b in branches {
        let (x, y) = (
            column(&header, &format!("{b}.landing_x_m")),
            column(&header, &format!("{b}.landing_y_m")),
        );
        assert_eq!(y, x + 1);
        let landed = rows
            .iter()
            .filter(|r| !r[x].is_empty() && !r[y].is_empty())
            .count();
        let d = &stats["landing"][b];
        assert_eq!(d["landed"], landed as u64, "{d}");
        assert_eq!(d["flights"], 300, "{d}");
        // The mean of the CSV's points (a plain sum against the exact one: 1e-12 relative,
        // or 1e-12 m when the points sit at the pad).
        let mean = rows.iter().map(|r| f(&r[x])).sum::<f64>() / landed as f64;
        assert!(
            (d["mean_x_m"].as_f64().unwrap() - mean).abs() <= 1e-12 * mean.abs().max(1.0),
            "{d}"
        );
        for key in ["cep_m", "sd_x_m", "sd_y_m"] {
            assert!(d[key].as_f64().unwrap() >= 0.0, "{b}.{key}: {d}");
        }
        assert!(d["ellipse_95"]["semi_major_m"].as_f64().unwrap() >= 0.0);
    }
    let k = column(&header, "no_lift_off");
    assert_eq!(k, column(&header, "spent-stage-1.landing_y_m") + 1);
}

#[test]
fn monte_carlo_flags_and_histogram() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("hist.png");
    let r = run(&[
        "montecarlo",
        "--vary",
        "stage.1.water_volume=uniform(550mL,650mL)",
        "--vary",
        "stage.*.pressure=truncated_normal(nominal, 0.1atm, 7.8atm, 8.2atm)",
        "--samples",
        "200",
        "--integrator",
        "dopri5",
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("uniform(550.000 mL, 650.000 mL)"),
        "{}",
        r.stdout
    );
    assert!(r.stdout.contains("integrator dopri5"), "{}", r.stdout);
    assert!(
        r.stdout
            .contains("measured apogee 76.67 m sits at percentile"),
        "{}",
        r.stdout
    );
    // The apogee's histogram beside the landing points.
    assert_png_drawn(&png, (1800, 720));
    assert!(
        r.stdout
            .contains("landing points (m east and north of the pad")
            && r.stdout
                .contains("  main: landed in 200 of the 200 flights it flew")
            && r.stdout.contains("  spent-stage-1: landed in 200"),
        "{}",
        r.stdout
    );
    let out = json(&[
        "montecarlo",
        "--vary",
        "stage.1.water_volume=uniform(550mL,650mL)",
        "--samples",
        "50",
        "--format",
        "json",
    ]);
    let w = &out["inputs"]["stage.1.water_volume"];
    assert!(
        w["min"].as_f64().unwrap() >= 550e-6 && w["max"].as_f64().unwrap() <= 650e-6,
        "{w}"
    );
}
