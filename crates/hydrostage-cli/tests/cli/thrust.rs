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
