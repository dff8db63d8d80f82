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

/// A RASP motor file read back: its comments, its seven header fields and its points, as
/// OpenRocket's `RASPMotorLoader` reads them (`;` comments, whitespace-separated fields).
struct Eng {
    comments: Vec<String>,
    header: Vec<String>,
    points: Vec<(f64, f64)>,
}

fn read_eng(text: &str) -> Eng {
    let mut lines = text.lines();
    let mut comments = Vec::new();
    let header = loop {
        let line = lines.next().expect("a header line");
        match line.strip_prefix(';') {
            Some(c) => comments.push(c.trim().to_owned()),
            None if line.trim().is_empty() => {}
            None => break line.split_whitespace().map(str::to_owned).collect(),
        }
    };
    let points = lines
        .take_while(|l| !l.starts_with(';'))
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            assert_eq!(v.len(), 2, "{l}");
            (v[0], v[1])
        })
        .collect();
    Eng {
        comments,
        header,
        points,
    }
}

/// `--eng` writes the predicted curve as a RASP motor file that reads back: seven header
/// fields (the name without spaces, the outer diameter, the bottle's cylinder length,
/// plugged, the water and water + dry mass, hydrostage), times strictly increasing from
/// t > 0, a last thrust of 0, a few hundred points at most, and the impulse of its points
/// (trapezoids, with the implied (0, 0)) within 1 % of the 10 kHz curve's (trapezoids over
/// the `--csv` curve). A path in a missing folder is refused and leaves no file.
#[test]
fn an_openrocket_motor_file() {
    let dir = tempfile::tempdir().unwrap();
    let eng = dir.path().join("asen.eng");
    let csv = dir.path().join("curve.csv");
    let rocket = examples().join("asen-2l-test-stand.toml");
    let r = run(&[
        "thrust",
        rocket.to_str().unwrap(),
        "--eng",
        eng.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let m = read_eng(&std::fs::read_to_string(&eng).unwrap());
    assert_eq!(m.header.len(), 7, "{:?}", m.header);
    assert_eq!(m.header[0], "ASEN_2004_2_L_bottle");
    let num = |i: usize| m.header[i].parse::<f64>().unwrap();
    // 10.5 cm outer diameter; 2 L over π (5.25 cm)² = 231 mm.
    assert!((num(1) - 105.0).abs() < 0.05, "{:?}", m.header);
    let length_mm = 2e-3 / (std::f64::consts::PI * 0.0525_f64.powi(2)) * 1000.0;
    assert!((num(2) - length_mm).abs() <= 0.5, "{:?}", m.header);
    assert_eq!(m.header[3], "P");
    // 1003 mL of water at the default 997 kg/m³ (the file's 1000 g), and 150 g dry.
    assert!((num(4) - 1.0).abs() < 0.01, "{:?}", m.header);
    assert!((num(5) - num(4) - 0.150).abs() < 1e-3, "{:?}", m.header);
    assert_eq!(m.header[6], "hydrostage");
    assert!(m.comments.iter().any(|c| c.contains("model refined")));

    let p = &m.points;
    assert!((10..=400).contains(&p.len()), "{} points", p.len());
    assert!(p[0].0 > 0.0);
    assert!(p.windows(2).all(|w| w[1].0 > w[0].0));
    assert_eq!(p.last().unwrap().1, 0.0);
    let trapezoids = |pts: &[(f64, f64)]| -> f64 {
        pts.windows(2)
            .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
            .sum()
    };
    let mut with_origin = vec![(0.0, 0.0)];
    with_origin.extend_from_slice(p);
    let (header, rows) = read_csv(&csv);
    let (t, f) = (column(&header, "time_s"), column(&header, "thrust_n"));
    let curve: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r[t].parse().unwrap(), r[f].parse().unwrap()))
        .collect();
    let (file, full) = (trapezoids(&with_origin), trapezoids(&curve));
    assert!(curve.len() > 2000, "{} samples", curve.len());
    assert!((file / full - 1.0).abs() < 0.01, "{file} vs {full} N s");
    // The peak survives the thinning.
    let peak = |pts: &[(f64, f64)]| pts.iter().map(|x| x.1).fold(0.0, f64::max);
    assert!((peak(p) / peak(&curve) - 1.0).abs() < 1e-3);

    let bad = dir.path().join("no-such-folder").join("motor.eng");
    let e = fails(&[
        "thrust",
        rocket.to_str().unwrap(),
        "--eng",
        bad.to_str().unwrap(),
    ]);
    assert!(e.contains("motor.eng"), "{e}");
    assert!(!bad.exists() && !bad.parent().unwrap().exists());
    // The file the first run wrote is the only one in the folder, beside the CSV.
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["asen.eng", "curve.csv"]);
}
