//! `hydrostage thrust`: the static test of one stage.

use crate::support::{column, examples, fails, json, read_csv, run};

/// The figures hang together (mean × burn = impulse; the 20 ms peak at most the peak; the
/// water phase ends inside the burn; Isp = I / (m_w g0)), the refined model is the
/// default and says so, and `--model chang-weng` gives the paper's.
#[test]
fn the_figures_of_a_static_test() {
    let v = json(&["thrust", "--format", "json", "--integrator", "dopri5"]);
    let f = |k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{k}: {v}"));
    assert_eq!(v["model"], "refined");
    assert_eq!(v["stage"], 1);
    assert!((f("mean_thrust_n") * f("burn_time_s") / f("impulse_n_s") - 1.0).abs() < 1e-12);
    assert!(f("peak_thrust_20ms_n") <= f("peak_thrust_n"));
    // The air phase follows the water's, inside the burn.
    assert!(f("water_phase_s") < f("burn_time_s"));
    let isp = f("impulse_n_s") / (f("water_mass_kg") * 9.80665);
    assert!((f("specific_impulse_s") / isp - 1.0).abs() < 1e-12);
    // Table 1's stage 1, 600 mL at 8 bar: some 24 N s over about 0.13 s.
    assert!((15.0..35.0).contains(&f("impulse_n_s")), "{v}");

    let text = run(&["thrust"]).stdout;
    assert!(
        text.contains("model refined (the thrust command's default"),
        "{text}"
    );
    let paper = json(&["thrust", "--format", "json", "--model", "chang-weng"]);
    assert_eq!(paper["model"], "chang-weng");
    assert_ne!(paper["impulse_n_s"], v["impulse_n_s"]);
}

/// `--csv` writes the curve, `--stage 2` fires the upper stage, and bad values are refused
/// naming what is wrong.
#[test]
fn curve_stage_and_bad_values() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("curve.csv");
    let rocket = examples().join("chang-weng-table1-refined.toml");
    let r = run(&[
        "thrust",
        rocket.to_str().unwrap(),
        "--stage",
        "2",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let (header, rows) = read_csv(&csv);
    assert_eq!(header, ["time_s", "thrust_n"]);
    assert!(rows.len() > 1000, "{} rows", rows.len());
    let t = column(&header, "time_s");
    let times: Vec<f64> = rows.iter().map(|r| r[t].parse().unwrap()).collect();
    assert!(times.windows(2).all(|w| w[1] > w[0]));

    let e = fails(&["thrust", "--stage", "3"]);
    assert!(e.contains("stage") && e.contains("1 to 2"), "{e}");
    let e = fails(&["thrust", "--threshold", "1e6"]);
    assert!(
        e.contains("threshold_n") && e.contains("peak thrust"),
        "{e}"
    );
}

/// `--measured` puts records beside the prediction: a synthetic CSV record (a quiet
/// 0.3 s, then 100 N from 300 to 500 ms, in lbf, sampled every ms) reads back, between its
/// 5 N crossings on the 1 ms ramps of its piecewise-linear curve (0.05 ms up each ramp),
/// as 20 N s plus the ramps' 2 × 100 N × 1 ms × (1 − 0.05²)/2, 20.09975 N s, with a 20 ms
/// peak of 100 N (both to 1e-9 relative), and its RMS error against the prediction; a
/// broken record is refused naming its line.
#[test]
fn measured_records_beside_the_prediction() {
    let dir = tempfile::tempdir().unwrap();
    let record = dir.path().join("pulse.csv");
    let mut text = String::from("time_ms,thrust_lbf\n");
    for i in 0..=1000 {
        let t = i as f64; // ms
        let f = if (300.0..=500.0).contains(&t) {
            100.0 / 4.448_221_615_260_5
        } else {
            0.0
        };
        text.push_str(&format!("{t},{f}\n"));
    }
    std::fs::write(&record, text).unwrap();
    let v = json(&[
        "thrust",
        "--format",
        "json",
        "--measured",
        record.to_str().unwrap(),
    ]);
    let m = &v["measured"][0];
    let f = |k: &str| m[k].as_f64().unwrap_or_else(|| panic!("{k}: {m}"));
    assert_eq!(m["name"], "pulse.csv");
    assert!((f("impulse_n_s") / 20.09975 - 1.0).abs() < 1e-9, "{m}");
    assert!((f("peak_thrust_20ms_n") / 100.0 - 1.0).abs() < 1e-9, "{m}");
    assert!(f("rms_error_n") > 0.0);
    assert_eq!(m["processing"]["baseline"], "None");

    let broken = dir.path().join("broken.csv");
    std::fs::write(&broken, "time_s,thrust_n\n0,1\n0.001,x\n").unwrap();
    let e = fails(&["thrust", "--measured", broken.to_str().unwrap()]);
    assert!(e.contains("broken.csv:3") && e.contains("thrust_n"), "{e}");
}

/// The fixtures of `../shared/validation/asen-static/` (skipped with a message when the
/// folder is missing): every record reads, processes and compares against the ASEN bottle's
/// prediction; the 2016 records' fitted high-pass time constant is about 0.3 s (the
/// fixture README's: 0.2 to 0.4 s accepted).
#[test]
fn the_asen_records_beside_the_asen_bottle() {
    let dir = examples().join("../../shared/validation/asen-static");
    if !dir.is_dir() {
        eprintln!("skipped: {} is missing", dir.display());
        return;
    }
    let rocket = examples().join("asen-2l-test-stand.toml");
    let files = |sub: &str| -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir.join(sub))
            .unwrap()
            .map(|e| e.unwrap().path().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    let old = files("2016-la-tests");
    let mut args = vec![
        "thrust",
        rocket.to_str().unwrap(),
        "--format",
        "json",
        "--high-pass",
        "fit",
        "--baseline",
        "linear",
        "--measured",
    ];
    args.extend(old.iter().map(String::as_str));
    let v = json(&args);
    let measured = v["measured"].as_array().unwrap();
    assert_eq!(measured.len(), old.len());
    for m in measured {
        let tau = m["processing"]["high_pass_time_constant_s"]
            .as_f64()
            .unwrap();
        assert!((0.2..0.4).contains(&tau), "{m}");
    }
    let new = files("2020-la-demo");
    let mut args = vec![
        "thrust",
        rocket.to_str().unwrap(),
        "--format",
        "json",
        "--baseline",
        "linear",
        "--measured",
    ];
    args.extend(new.iter().map(String::as_str));
    let v = json(&args);
    assert_eq!(v["measured"].as_array().unwrap().len(), new.len());
}
