//! `hydrostage fit`: calibration against observed figures and thrust records.

use crate::support::{examples, fails, json, run};

/// Table 1 (paper model, dopri5) flies to 78.21 m; the paper measured 76.67 ± 0.62 m. The
/// drag coefficient of both stages fitted to it brings the apogee to the measurement (to
/// 1 mm) with a finite standard deviation, and the text says what was fitted.
#[test]
fn the_paper_apogee_calibrates_the_drag_coefficient() {
    let args = [
        "fit",
        "--vary",
        "stage.*.drag_coefficient=0.2..1.2",
        "--observed",
        "apogee_m=76.67±0.62",
        "--integrator",
        "dopri5",
    ];
    let mut with_json = args.to_vec();
    with_json.extend(["--format", "json"]);
    let v = json(&with_json);
    let p = &v["parameters"][0];
    assert_eq!(p["path"], "stage.*.drag_coefficient");
    assert_eq!(p["identifiable"], true);
    let (value, std) = (p["value"].as_f64().unwrap(), p["std"].as_f64().unwrap());
    assert!(value > p["start"].as_f64().unwrap() && std > 0.0, "{v}");
    let after = v["observed"][0]["after"].as_f64().unwrap();
    assert!((after - 76.67).abs() < 1e-3, "{v}");
    assert_eq!(v["model"], "chang-weng");
    assert_eq!(v["converged"], true);
    let text = run(&args).stdout;
    assert!(
        text.contains("stage.*.drag_coefficient") && text.contains("apogee_m"),
        "{text}"
    );
}

/// No data, a bad observation, a bad bound and a record that is not one are refused
/// naming what is wrong.
#[test]
fn bad_fits_are_refused() {
    let e = fails(&["fit", "--vary", "stage.1.discharge_coefficient=0.5..1"]);
    assert!(e.contains("nothing to fit to"), "{e}");
    let e = fails(&[
        "fit",
        "--vary",
        "stage.1.drag_coefficient=0.2..1",
        "--observed",
        "height=3±1",
    ]);
    assert!(e.contains("not a figure") && e.contains("apogee_m"), "{e}");
    let e = fails(&[
        "fit",
        "--vary",
        "stage.1.drag_coefficient=1..0.2",
        "--observed",
        "apogee_m=76.67±0.62",
    ]);
    assert!(
        e.contains("MAX = 0.2") && e.contains("more than MIN = 1"),
        "{e}"
    );
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "time_s,thrust_n\n0,1\n0.001,abc\n").unwrap();
    let e = fails(&[
        "fit",
        "--vary",
        "stage.1.discharge_coefficient=0.5..1",
        "--thrust-records",
        bad.to_str().unwrap(),
    ]);
    assert!(e.contains("bad.csv") && e.contains('3'), "{e}");
}

/// The ASEN 2020 records (skipped with a message when ../shared is missing), by impulse
/// and burn time with their own scatter: the discharge coefficient is identifiable, inside
/// its bounds, and the fitted burn time lies within the records' spread; the drag
/// coefficient, which a stand cannot see, is reported, not fitted.
#[test]
fn the_asen_records_calibrate_the_discharge_coefficient() {
    let dir = examples().join("../../shared/validation/asen-static/2020-la-demo");
    if !dir.is_dir() {
        eprintln!("skipped: {} is missing", dir.display());
        return;
    }
    let rocket = examples().join("asen-2l-test-stand.toml");
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path().to_string_lossy().into_owned())
        .filter(|p| !p.ends_with("LA_Demo_303_9.txt"))
        .collect();
    files.sort();
    let mut args = vec![
        "fit",
        rocket.to_str().unwrap(),
        "--vary",
        "stage.1.discharge_coefficient=0.3..1",
        "--vary",
        "stage.1.drag_coefficient=0.1..1",
        "--compare",
        "metrics",
        "--baseline",
        "linear",
        "--format",
        "json",
        "--thrust-records",
    ];
    args.extend(files.iter().map(String::as_str));
    let v = json(&args);
    let cd = &v["parameters"][0];
    assert_eq!(cd["identifiable"], true, "{v}");
    let value = cd["value"].as_f64().unwrap();
    assert!(
        value > 0.3 && value < 1.0 && cd["std"].as_f64().unwrap() > 0.0,
        "{v}"
    );
    let drag = &v["parameters"][1];
    assert_eq!(drag["identifiable"], false);
    assert!(drag["std"].is_null());
    assert_eq!(v["well_posed"], false);
    let burns: Vec<f64> = v["records"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["burn_time_s"].as_f64().unwrap())
        .collect();
    let after = v["predicted"]["after"]["burn_time_s"].as_f64().unwrap();
    let (lo, hi) = burns
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(after > lo && after < hi, "{after} outside {lo}..{hi}");
}
