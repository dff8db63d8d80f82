//! The reader on broken inputs and on every fixture of `../shared/validation/asen-static/`
//! (skipped, with a message, when the folder is missing), and the fixtures' figures raw and
//! processed (`--nocapture` prints them).

use std::path::PathBuf;

use hydrostage::measured::{process, Baseline, HighPass, Processing, ThrustRecord};

use super::*;

fn parse(text: &str) -> Result<ThrustRecord, RecordError> {
    parse_thrust_record(text, "test.csv")
}

// ---- CSV -------------------------------------------------------------------------------

fn csv_text(header: &str, n: usize) -> String {
    let mut s = format!("{header}\n");
    for i in 0..n {
        s.push_str(&format!("{},{}\n", i * 10, i as f64 * 0.5));
    }
    s
}

#[test]
fn a_csv_converts_its_units_where_read() {
    let r = parse(&csv_text("time_ms,thrust_lbf", 10)).unwrap();
    assert_eq!(r.len(), 10);
    assert_eq!(r.time_s()[3], 30.0 * 1e-3);
    assert_eq!(r.thrust_n()[3], 1.5 * LBF);
    assert_eq!(r.sample_rate_hz(), None);
    assert_eq!(r.water_mass_kg(), None);
    let r = parse(&csv_text("time_s,thrust_kgf", 10)).unwrap();
    assert_eq!((r.time_s()[2], r.thrust_n()[2]), (20.0, 1.0 * KGF));
    // Other columns are ignored, order is free, case and quotes do not matter.
    let r = parse("\"Thrust_N\",pressure_pa,Time_S\n1,9,0\n2,9,0.1\n3,9,0.2\n4,9,0.3\n5,9,0.4\n6,9,0.5\n7,9,0.6\n8,9,0.7\n").unwrap();
    assert_eq!((r.time_s()[7], r.thrust_n()[7]), (0.7, 8.0));
}

#[test]
fn a_csv_without_a_header_is_refused_on_line_1() {
    let e = parse("0,1\n0.1,2\n").unwrap_err();
    assert_eq!(e.line, Some(1));
    assert!(e.message.contains("no header"), "{e}");
}

#[test]
fn a_bad_number_is_named_by_its_line_and_column() {
    let mut text = csv_text("time_s,thrust_n", 10);
    text = text.replacen("40,2", "40,2x", 1);
    let e = parse(&text).unwrap_err();
    assert_eq!(
        (e.line, e.column.as_deref()),
        (Some(6), Some("thrust_n")),
        "{e}"
    );
    assert!(
        e.to_string()
            .starts_with("test.csv:6: thrust_n: `2x` is not a number"),
        "{e}"
    );
    let e = parse("time_s,thrust_n\n0,1\n0.1,nan\n").unwrap_err();
    assert_eq!(e.line, Some(3), "{e}");
}

#[test]
fn a_missing_column_or_field_is_named() {
    let e = parse(&csv_text("time_s,force_n", 10)).unwrap_err();
    assert_eq!(
        (e.line, e.column.as_deref()),
        (Some(1), Some("thrust")),
        "{e}"
    );
    assert!(
        e.message.contains("`thrust_n`, `thrust_lbf`, `thrust_kgf`"),
        "{e}"
    );
    let e = parse("time_s,thrust_n\n0,1\n0.1\n").unwrap_err();
    assert_eq!(
        (e.line, e.column.as_deref()),
        (Some(3), Some("thrust_n")),
        "{e}"
    );
}

#[test]
fn an_unknown_unit_is_named() {
    let e = parse(&csv_text("time_min,thrust_n", 10)).unwrap_err();
    assert_eq!(
        (e.line, e.column.as_deref()),
        (Some(1), Some("time_min")),
        "{e}"
    );
    assert!(e.message.contains("unknown unit `min`"), "{e}");
    let e = parse(&csv_text("time_s,thrust", 10)).unwrap_err();
    assert!(e.message.contains("unknown unit ``"), "{e}");
}

#[test]
fn times_out_of_order_and_short_records_are_refused() {
    let e = parse("time_s,thrust_n\n0,1\n0.2,1\n0.1,1\n").unwrap_err();
    assert_eq!(e.line, Some(4), "{e}");
    let e = parse("time_s,thrust_n\n0,1\n0.2,1\n").unwrap_err();
    assert_eq!(e.column.as_deref(), Some("thrust_record.time_s"), "{e}");
    let e = parse("\n  \n").unwrap_err();
    assert!(e.message.contains("empty"), "{e}");
}

// ---- the test-stand format -------------------------------------------------------------

/// A small file in the fixtures' layout (CRLF, tabs), with `water` and `pressure` fields.
fn stand_text(water: &str, pressure: &str, samples: &[&str]) -> String {
    let mut s = String::from(
        "%Load Cell 1 (lbf)\tLoad Cell 2 (lbf)\tSummed Load (lbf)\tSampling Frequency 1.652000 kHz\t\r\n",
    );
    s.push_str(&format!("\t% Water:\t{water}\tgrams\t\r\n"));
    s.push_str(&format!("\t% Pressure:\t{pressure}\t(psi)\t\r\n"));
    s.push_str("\t% Temperature:\t38\t(C)\t\r\n\t%Comments:\tStandard test\t\r\n\t%Group Number\t1\t%3/8/20163:08 PM\r\n");
    for l in samples {
        s.push_str(l);
        s.push_str("\r\n");
    }
    s
}

const SAMPLES: [&str; 8] = [
    "0.1\t0.2\t0.3",
    "0.1\t0.2\t0.3",
    "1\t2\t3",
    "10\t20\t30",
    "5\t5\t10",
    "1\t1\t2",
    "0\t0\t0",
    "0\t0\t0",
];

#[test]
fn the_test_stand_format_reads_the_summed_column_and_the_header() {
    let r = parse_thrust_record(&stand_text("996", "40", &SAMPLES), "LA.txt").unwrap();
    assert_eq!(r.len(), 8);
    assert_eq!(r.sample_rate_hz(), Some(1652.0));
    assert_eq!(r.time_s()[3], 3.0 / 1652.0);
    assert_eq!(r.thrust_n()[3], 30.0 * LBF);
    assert_eq!(r.water_mass_kg(), Some(0.996));
    assert_eq!(r.gauge_pressure_pa(), Some(40.0 * PSI));
    // Blank fields are unknown, not zero.
    let r = parse_thrust_record(&stand_text("", "", &SAMPLES), "LA.txt").unwrap();
    assert_eq!((r.water_mass_kg(), r.gauge_pressure_pa()), (None, None));
}

#[test]
fn the_test_stand_format_names_what_breaks() {
    let mut bad = SAMPLES;
    bad[4] = "5\t5\tfive";
    let e = parse_thrust_record(&stand_text("1000", "40", &bad), "LA.txt").unwrap_err();
    // 6 header lines, then the fifth sample.
    assert_eq!(
        (e.line, e.column.as_deref()),
        (Some(11), Some("Summed Load (lbf)")),
        "{e}"
    );
    bad[4] = "5\t5";
    let e = parse_thrust_record(&stand_text("1000", "40", &bad), "LA.txt").unwrap_err();
    assert_eq!(e.line, Some(11), "{e}");
    let e = parse_thrust_record(&stand_text("a lot", "40", &SAMPLES), "LA.txt").unwrap_err();
    assert_eq!(
        (e.line, e.column.as_deref()),
        (Some(2), Some("Water")),
        "{e}"
    );
    let text = stand_text("1000", "40", &SAMPLES).replace("(psi)", "(atm)");
    let e = parse_thrust_record(&text, "LA.txt").unwrap_err();
    assert!(e.message.contains("unknown unit `(atm)`"), "{e}");
    let text = stand_text("1000", "40", &SAMPLES).replace("Summed Load (lbf)", "Summed Load (kip)");
    let e = parse_thrust_record(&text, "LA.txt").unwrap_err();
    assert!(e.message.contains("unknown unit `kip`"), "{e}");
    let text = stand_text("1000", "40", &SAMPLES).replace("Summed Load", "Load Cell 3");
    let e = parse_thrust_record(&text, "LA.txt").unwrap_err();
    assert!(e.message.contains("no `Summed Load (lbf)` column"), "{e}");
    let text = stand_text("1000", "40", &SAMPLES).replace("Sampling Frequency 1.652000 kHz", "");
    let e = parse_thrust_record(&text, "LA.txt").unwrap_err();
    assert!(e.message.contains("Sampling Frequency"), "{e}");
    let text = stand_text("1000", "40", &SAMPLES).replace("1.652000 kHz", "1.652000 MHz");
    let e = parse_thrust_record(&text, "LA.txt").unwrap_err();
    assert!(e.message.contains("unknown unit `MHz`"), "{e}");
}

// ---- the fixtures ----------------------------------------------------------------------

/// `$HYDROSTAGE_VALIDATION_DIR/asen-static` (or the variable's folder itself when it is
/// the fixtures' folder), or `../shared/validation/asen-static` beside the workspace; `None`
/// (with a message) when it is missing, as in a clone.
fn fixtures() -> Option<PathBuf> {
    let dir = match std::env::var_os("HYDROSTAGE_VALIDATION_DIR") {
        Some(d) if PathBuf::from(&d).join("2016-la-tests").is_dir() => PathBuf::from(d),
        Some(d) => PathBuf::from(d).join("asen-static"),
        None => {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/validation/asen-static")
        }
    };
    if dir.is_dir() {
        Some(dir)
    } else {
        println!(
            "skipped: no fixtures at {} (set HYDROSTAGE_VALIDATION_DIR to the validation folder)",
            dir.display()
        );
        None
    }
}

/// Every fixture file, sorted, with its folder's name.
fn fixture_files(dir: &std::path::Path) -> Vec<(String, PathBuf)> {
    let mut files = Vec::new();
    for folder in ["2016-la-tests", "2020-la-demo"] {
        let Ok(entries) = std::fs::read_dir(dir.join(folder)) else {
            continue;
        };
        for e in entries.flatten() {
            if e.path().extension().is_some_and(|x| x == "txt") {
                files.push((folder.to_owned(), e.path()));
            }
        }
    }
    files.sort();
    files
}

fn read(path: &std::path::Path) -> ThrustRecord {
    let text = std::fs::read_to_string(path).unwrap();
    let name = path.file_name().unwrap().to_string_lossy().into_owned();
    match parse_thrust_record(&text, &name) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn every_fixture_reads_with_its_header() {
    let Some(dir) = fixtures() else { return };
    let files = fixture_files(&dir);
    assert_eq!(files.len(), 22, "{files:?}");
    for (folder, path) in &files {
        let r = read(path);
        let name = r.name().to_owned();
        assert_eq!(r.sample_rate_hz(), Some(1652.0), "{name}");
        // The 2016 files hold 12 000 samples (the fixture README says 14 000 or 52 000,
        // true of the 2020 files only).
        let counts: &[usize] = if folder == "2016-la-tests" {
            &[12_000]
        } else {
            &[14_000, 52_000]
        };
        assert!(counts.contains(&r.len()), "{name}: {} samples", r.len());
        assert!((r.time_s()[1] - 1.0 / 1652.0).abs() < 1e-15, "{name}");
        // Water and pressure as their headers give them: blank in two 2020 files.
        if name == "LA_Demo_301_2.txt" || name == "LA_Demo_301_4.txt" {
            assert_eq!(
                (r.water_mass_kg(), r.gauge_pressure_pa()),
                (None, None),
                "{name}"
            );
        } else {
            let water = r.water_mass_kg().unwrap();
            assert!((0.996..=1.004).contains(&water), "{name}: {water} kg");
            assert!(
                (r.gauge_pressure_pa().unwrap() - 40.0 * PSI).abs() < 1e-9,
                "{name}"
            );
        }
        // Every record fires: some 170–270 N at its peak.
        let peak = r.thrust_n().iter().copied().fold(f64::MIN, f64::max);
        assert!((150.0..300.0).contains(&peak), "{name}: peak {peak} N");
    }
}

#[test]
fn fixture_figures_raw_and_processed() {
    let Some(dir) = fixtures() else { return };
    println!(
        "{:<20} {:>9} {:>8} {:>8} | {:>9} {:>8} {:>8} {:>7} {:>7}  processing",
        "record", "raw N·s", "burn s", "20ms N", "proc N·s", "burn s", "20ms N", "tau s", "post N"
    );
    for (folder, path) in fixture_files(&dir) {
        let r = read(&path);
        let raw = process(&r, &Processing::default())
            .unwrap()
            .metrics()
            .unwrap();
        // Both chains keep a positive offset after the burn: the 2020 records show it, the
        // 2016 ones once the high-pass is undone (it settles at 11–14 N): a linear baseline
        // for both.
        let (settings, label) = if folder == "2016-la-tests" {
            let s = Processing {
                high_pass: HighPass::FITTED,
                baseline: Baseline::LinearToPostBurn,
                ..Processing::default()
            };
            (s, "high-pass fitted, linear baseline")
        } else {
            let s = Processing {
                baseline: Baseline::LinearToPostBurn,
                ..Processing::default()
            };
            (s, "linear baseline")
        };
        let p = process(&r, &settings).unwrap();
        let m = p.metrics().unwrap();
        let tau = p
            .high_pass
            .time_constant_s
            .map_or("-".to_owned(), |t| format!("{t:.4}"));
        let ended = |b: bool| if b { " " } else { "+" };
        println!(
            "{:<20} {:>9.3} {:>7.4}{} {:>8.2} | {:>9.3} {:>7.4}{} {:>8.2} {:>7} {:>7.2}  {label}",
            r.name(),
            raw.impulse_n_s,
            raw.burn_time_s,
            ended(raw.burn_ended),
            raw.peak_thrust_20ms_n,
            m.impulse_n_s,
            m.burn_time_s,
            ended(m.burn_ended),
            m.peak_thrust_20ms_n,
            tau,
            p.baseline.post_burn_level_n.unwrap_or(f64::NAN),
        );
        if folder == "2016-la-tests" {
            // The fixture README: the same time constant in every 2016 file, about 0.3 s.
            let tau = p.high_pass.time_constant_s.unwrap();
            assert!((0.2..0.4).contains(&tau), "{}: tau {tau} s", r.name());
            // Undoing the high-pass adds what the undershoot took away.
            assert!(m.impulse_n_s > raw.impulse_n_s, "{}", r.name());
        }
        assert!(m.burn_ended, "{}: {m:?}", r.name());
    }
}
