//! The `hydrostage` binary, run as a user runs it: exit codes, stdout, stderr, files.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use std::fs;
use std::path::{Path, PathBuf};

use assert_cmd::Command;
use serde_json::Value;

fn hydrostage() -> Command {
    Command::cargo_bin("hydrostage").unwrap()
}

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

fn run(args: &[&str]) -> Run {
    let out = hydrostage().args(args).output().unwrap();
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8(out.stdout).unwrap(),
        stderr: String::from_utf8(out.stderr).unwrap(),
    }
}

/// A failed run: non-zero exit, a message on stderr, nothing on stdout, never a panic.
fn fails(args: &[&str]) -> String {
    let r = run(args);
    assert_ne!(r.code, 0, "{args:?} should fail; stdout: {}", r.stdout);
    assert!(
        r.stdout.is_empty(),
        "{args:?} printed to stdout: {}",
        r.stdout
    );
    assert!(
        !r.stderr.contains("panicked"),
        "{args:?} panicked: {}",
        r.stderr
    );
    assert!(!r.stderr.contains("RUST_BACKTRACE"), "{}", r.stderr);
    r.stderr
}

fn json(args: &[&str]) -> Value {
    let r = run(args);
    assert_eq!(r.code, 0, "{args:?}: {}", r.stderr);
    serde_json::from_str(&r.stdout).unwrap()
}

fn write_rocket(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    fs::write(&path, text).unwrap();
    path
}

fn table1_with(replace: &str, with: &str) -> String {
    let text = fs::read_to_string(examples().join("chang-weng-table1.toml")).unwrap();
    assert!(text.contains(replace), "the example has no {replace:?}");
    text.replace(replace, with)
}

/// Compares `actual` with the snapshot file, or rewrites it when UPDATE_SNAPSHOTS is set.
fn snapshot(name: &str, actual: &str) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/snapshots")
        .join(name);
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        fs::write(&path, actual).unwrap();
        return;
    }
    let expected = fs::read_to_string(&path).unwrap_or_else(|_| {
        panic!(
            "no snapshot {}; run with UPDATE_SNAPSHOTS=1",
            path.display()
        )
    });
    assert_eq!(
        actual, expected,
        "output differs from {}; if the change is intended, rerun with UPDATE_SNAPSHOTS=1 and \
         review the diff",
        name
    );
}

#[test]
fn simulate_without_a_file_flies_table1_and_compares_with_the_paper() {
    let r = run(&["simulate"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
    for needle in [
        "Chang & Weng, Table 1",
        "apogee",
        "80.35",
        "76.67 ± 0.62",
        "Separation",
    ] {
        assert!(r.stdout.contains(needle), "no {needle:?} in\n{}", r.stdout);
    }
    snapshot("simulate_table1.txt", &r.stdout);
}

#[test]
fn simulate_json_has_the_documented_fields() {
    let v = json(&["simulate", "--format", "json"]);
    // Table 1 of the paper: 80.35 m predicted; hydrostage within 3 %.
    let apogee = v["apogee_m"].as_f64().unwrap();
    assert!((apogee - 80.35).abs() / 80.35 < 0.03, "{apogee}");
    for key in [
        "apogee_time_s",
        "max_velocity_m_s",
        "max_acceleration_m_s2",
        "flight_time_s",
    ] {
        assert!(v[key].as_f64().unwrap() > 0.0, "{key}");
    }
    let sep = &v["separation"];
    for key in [
        "time_s",
        "height_m",
        "velocity_m_s",
        "lower_pressure_pa",
        "upper_pressure_pa",
    ] {
        assert!(sep[key].is_number(), "separation.{key}: {sep}");
    }
    // The valve lets go once the upper stage leads by DP = 3.75 atm.
    let dp = 3.75 * 101_325.0;
    let diff =
        sep["upper_pressure_pa"].as_f64().unwrap() - sep["lower_pressure_pa"].as_f64().unwrap();
    assert!(diff >= dp, "{diff}");
    assert!(v["warnings"].as_array().unwrap().is_empty());
    let events = v["events"].as_array().unwrap();
    assert_eq!(events.len(), 2, "a main branch and the spent first stage");
    let kinds: Vec<&str> = events[0]["events"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["kind"].as_str().unwrap())
        .collect();
    assert_eq!(
        kinds,
        [
            "LiftOff",
            "WaterDepleted",
            "Separation",
            "WaterDepleted",
            "AirDepleted",
            "Apogee",
            "Landing"
        ]
    );
    assert_eq!(events[1]["branch"], "spent-stage-1");
    assert!(v["paper"]["paper_apogee_m"].as_f64().unwrap() == 80.35);
}

#[test]
fn dt_override_changes_the_flight() {
    let coarse = json(&["simulate", "--format", "json", "--dt", "0.002"]);
    let fine = json(&["simulate", "--format", "json"]);
    assert_eq!(coarse["dt_s"], 0.002);
    assert_ne!(coarse["apogee_m"], fine["apogee_m"]);
    let msg = fails(&["simulate", "--dt", "0"]);
    assert!(msg.contains("simulation.dt"), "{msg}");
    let msg = fails(&["simulate", "--dt", "nope"]);
    assert!(msg.contains("--dt"), "{msg}");
    let msg = fails(&["simulate", "--model", "magic"]);
    assert!(msg.contains("chang-weng"), "{msg}");
}

#[test]
fn csv_and_json_files_hold_every_branch() {
    let dir = tempfile::tempdir().unwrap();
    let csv_path = dir.path().join("flight.csv");
    let json_path = dir.path().join("flight.json");
    let r = run(&[
        "simulate",
        "--csv",
        csv_path.to_str().unwrap(),
        "--json",
        json_path.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let mut reader = csv::Reader::from_path(&csv_path).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    for col in [
        "branch",
        "time_s",
        "height_m",
        "velocity_m_s",
        "acceleration_m_s2",
        "mass_kg",
        "thrust_n",
        "drag_n",
        "stage1_pressure_pa",
        "stage1_water_volume_m3",
        "stage1_air_volume_m3",
        "stage1_phase",
        "stage2_pressure_pa",
    ] {
        assert!(
            header.iter().any(|h| h == col),
            "no column {col}: {header:?}"
        );
    }
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    let main = rows.iter().filter(|r| &r[0] == "main").count();
    let spent = rows.iter().filter(|r| &r[0] == "spent-stage-1").count();
    // 0.0005 s steps over flights of about 8 s and 6 s.
    assert!(main > 10_000 && spent > 10_000, "{main} {spent}");
    assert_eq!(main + spent, rows.len());
    let flight: Value = serde_json::from_str(&fs::read_to_string(&json_path).unwrap()).unwrap();
    let branches = flight["record"]["branches"].as_array().unwrap();
    assert_eq!(branches.len(), 2);
    assert_eq!(branches[0]["samples"].as_array().unwrap().len(), main);
    assert!(flight["summary"]["apogee_m"].is_number());
    // Nothing else is left in the folder: no temporary files.
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 2);
}

#[test]
fn an_unwritable_output_is_an_error_and_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no/such/dir/flight.csv");
    let msg = fails(&["simulate", "--csv", missing.to_str().unwrap()]);
    assert!(msg.contains("flight.csv"), "{msg}");
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn paper_table1_reproduces_the_papers_error_range() {
    let r = run(&["paper", "table1"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    for needle in ["76.67 ± 0.62", "80.35", "3.96 - 5.65", "hydrostage"] {
        assert!(r.stdout.contains(needle), "no {needle:?} in\n{}", r.stdout);
    }
    let v = json(&["paper", "table1", "--format", "json"]);
    let gap = v["gap_to_paper_percent"].as_f64().unwrap();
    assert!(gap.abs() < 3.0, "{gap}");
}

#[test]
fn every_example_checks_and_flies() {
    let mut count = 0;
    for entry in fs::read_dir(examples()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            count += 1;
            let p = path.to_str().unwrap();
            let r = run(&["check", p]);
            assert_eq!(r.code, 0, "check {p}: {}", r.stderr);
            let v = json(&["simulate", p, "--format", "json"]);
            assert!(v["apogee_m"].as_f64().unwrap() > 1.0, "{p}: {v}");
        }
    }
    assert!(
        count >= 2,
        "the examples folder should hold at least two rockets"
    );
}

#[test]
fn check_prints_a_file_that_resolves_to_the_same_flight() {
    let dir = tempfile::tempdir().unwrap();
    let r = run(&[
        "check",
        examples().join("chang-weng-table1.toml").to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("810400"), "{}", r.stdout);
    let resolved = write_rocket(dir.path(), "resolved.toml", &r.stdout);
    let a = json(&["simulate", "--format", "json"]);
    let b = json(&["simulate", resolved.to_str().unwrap(), "--format", "json"]);
    assert_eq!(a["apogee_m"], b["apogee_m"]);
}

#[test]
fn bad_files_are_errors_that_name_the_file_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.toml");
    let msg = fails(&["simulate", missing.to_str().unwrap()]);
    assert!(msg.contains("missing.toml"), "{msg}");

    let cases = [
        (
            "dry_mass = \"195 g\"",
            "dry_mass = \"195 parsecs\"",
            "dry_mass",
        ),
        (
            "nozzle_area = 0.00028",
            "nozzle_area = 0.1",
            "stage.1.nozzle_area",
        ),
        (
            "water_volume = \"600 mL\"",
            "water_volume = \"3 L\"",
            "stage.1.water_volume",
        ),
        (
            "drag_coefficient = 0.55\n",
            "drag_coefficient = 0.55\nwings = 2\n",
            "wings",
        ),
        ("dt = 0.0005", "dt = true", "dt"),
        (
            "pressure = \"810400 Pa\"",
            "pressure = \"50000 Pa\"",
            "stage.1.pressure",
        ),
    ];
    for (i, (from, to, key)) in cases.iter().enumerate() {
        let name = format!("bad{i}.toml");
        let path = write_rocket(dir.path(), &name, &table1_with(from, to));
        for cmd in ["simulate", "check"] {
            let msg = fails(&[cmd, path.to_str().unwrap()]);
            assert!(msg.contains(key), "{cmd} {to:?}: no {key:?} in {msg}");
            assert!(msg.contains(&name), "{cmd} {to:?}: no file name in {msg}");
        }
    }
}

#[test]
fn no_separation_and_no_lift_off_are_results_with_warnings() {
    let dir = tempfile::tempdir().unwrap();
    // The upper stage can never lead by 8 atm: it holds 8 atm absolute, the lower one
    // falls to 1 atm at the least.
    let never = write_rocket(
        dir.path(),
        "never.toml",
        &table1_with(
            "pressure_difference = \"3.75 atm\"",
            "pressure_difference = \"8 atm\"",
        ),
    );
    let v = json(&["simulate", never.to_str().unwrap(), "--format", "json"]);
    assert!(v["separation"].is_null());
    assert_eq!(v["warnings"][0]["kind"], "NoSeparation");
    assert!(v["warnings"][0]["message"].as_str().unwrap().contains("Pa"));

    let heavy = write_rocket(
        dir.path(),
        "heavy.toml",
        "name = \"brick\"\n[[stage]]\ndry_mass = \"20 kg\"\nbottle_volume = \"2 L\"\n\
         water_volume = \"0.5 L\"\ngauge_pressure = \"10 psi\"\ninner_area = 0.008\n\
         outer_area = 0.009\nnozzle_area = 0.0003\ndrag_coefficient = 0.5\n",
    );
    let r = run(&["simulate", heavy.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("NoLiftOff"), "{}", r.stdout);
    let v = json(&["simulate", heavy.to_str().unwrap(), "--format", "json"]);
    assert_eq!(v["apogee_m"], 0.0);
    assert_eq!(v["warnings"][0]["kind"], "NoLiftOff");
}

#[test]
fn help_and_version_work() {
    let r = run(&["--help"]);
    assert_eq!(r.code, 0);
    for cmd in ["simulate", "paper", "check"] {
        assert!(r.stdout.contains(cmd), "{}", r.stdout);
    }
    assert_eq!(run(&["--version"]).code, 0);
    let msg = fails(&["fly"]);
    assert!(msg.contains("fly"), "{msg}");
}

#[test]
fn compare_flies_three_models_and_every_mend() {
    let v = json(&["compare", "--format", "json"]);
    let models = v["models"].as_array().unwrap();
    assert_eq!(models.len(), 3);
    let pairs: Vec<(&str, &str)> = models
        .iter()
        .map(|m| {
            (
                m["model"].as_str().unwrap(),
                m["integrator"].as_str().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        pairs,
        [
            ("chang-weng", "euler"),
            ("chang-weng", "dopri5"),
            ("refined", "dopri5")
        ]
    );
    // Each row is the same flight as `simulate` with that model and integrator.
    for (m, (model, integrator)) in models.iter().zip(&pairs) {
        let s = json(&[
            "simulate",
            "--format",
            "json",
            "--model",
            model,
            "--integrator",
            integrator,
        ]);
        assert_eq!(m["apogee_m"], s["apogee_m"], "{model} {integrator}");
        assert!(m["gap_to_paper_percent"].is_number());
    }
    let mends = v["mends"].as_array().unwrap();
    let names: Vec<&str> = mends.iter().map(|m| m["mend"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        [
            "no_jet_pressure_thrust",
            "unsteady_outflow",
            "discharge_coefficient",
            "polytropic_gas",
            "compressible_air_phase",
            "air_mass",
            "exact_separation"
        ]
    );
    for m in mends {
        let change = m["apogee_m"].as_f64().unwrap() - models[2]["apogee_m"].as_f64().unwrap();
        assert!((m["change_m"].as_f64().unwrap() - change).abs() < 1e-9);
    }
    assert_eq!(v["measured_apogee_m"], 76.67);
    let r = run(&["compare"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    for needle in [
        "measured (Table 1)",
        "refined model (dopri5)",
        "compressible_air_phase",
    ] {
        assert!(r.stdout.contains(needle), "no {needle:?} in\n{}", r.stdout);
    }
    // Another rocket: no Table 1 rows or gaps.
    let single = examples().join("single-stage.toml");
    let v = json(&["compare", single.to_str().unwrap(), "--format", "json"]);
    assert!(v.get("measured_apogee_m").is_none());
    assert!(v["models"][0].get("gap_to_paper_percent").is_none());
}

#[test]
fn every_model_and_integrator_flies_from_the_command_line() {
    for model in ["chang-weng", "refined"] {
        for integrator in ["euler", "dopri5"] {
            let v = json(&[
                "simulate",
                "--format",
                "json",
                "--model",
                model,
                "--integrator",
                integrator,
            ]);
            assert_eq!(v["model"], model);
            assert_eq!(v["integrator"], integrator);
            let apogee = v["apogee_m"].as_f64().unwrap();
            // Every variant of the Table 1 flight lands within 15 % of the measured 76.67 m.
            assert!(
                (apogee - 76.67).abs() / 76.67 < 0.15,
                "{model} {integrator}: {apogee}"
            );
            assert!(v["warnings"].as_array().unwrap().is_empty(), "{v}");
        }
    }
    let msg = fails(&["simulate", "--integrator", "dopri5", "--rtol", "0"]);
    assert!(msg.contains("simulation.rtol"), "{msg}");
}

#[test]
fn output_interval_thins_the_record() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("f.csv");
    let p = path.to_str().unwrap();
    let r = run(&[
        "simulate",
        "--integrator",
        "dopri5",
        "--output-interval",
        "0.01",
        "--csv",
        p,
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let mut reader = csv::Reader::from_path(&path).unwrap();
    let times: Vec<(String, f64)> = reader
        .records()
        .map(|r| {
            let r = r.unwrap();
            (r[0].to_string(), r[1].parse().unwrap())
        })
        .collect();
    let main: Vec<f64> = times
        .iter()
        .filter(|(b, _)| b == "main")
        .map(|t| t.1)
        .collect();
    // About 8.15 s at 0.01 s, plus a sample at each phase start and the landing.
    assert!((800..900).contains(&main.len()), "{}", main.len());
    assert!(
        main.windows(2).all(|w| w[1] >= w[0]),
        "samples in time order"
    );
}

// ---- Plots and the paper's figures ------------------------------------------------------

/// Decodes a PNG: (width, height, RGB(A) bytes, bytes per pixel).
fn decode_png(path: &Path) -> (u32, u32, Vec<u8>, usize) {
    let decoder = png::Decoder::new(fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    let channels = info.color_type.samples();
    (info.width, info.height, buf, channels)
}

/// A PNG of `size` with a white background, dark text and coloured lines: at least 1 % of
/// its pixels are not white, and some are coloured (not grey).
fn assert_png_drawn(path: &Path, size: (u32, u32)) {
    let (w, h, buf, channels) = decode_png(path);
    assert_eq!((w, h), size, "{}", path.display());
    let pixels: Vec<&[u8]> = buf.chunks(channels).collect();
    assert_eq!(
        pixels[0][..3],
        [255, 255, 255],
        "{}: background",
        path.display()
    );
    let inked = pixels.iter().filter(|p| p[..3] != [255, 255, 255]).count();
    assert!(
        inked * 100 > pixels.len(),
        "{}: only {inked} of {} pixels drawn",
        path.display(),
        pixels.len()
    );
    let coloured = pixels
        .iter()
        .filter(|p| {
            let (lo, hi) = (p[..3].iter().min().unwrap(), p[..3].iter().max().unwrap());
            hi - lo > 60
        })
        .count();
    assert!(
        coloured > 500,
        "{}: {coloured} coloured pixels",
        path.display()
    );
}

/// Reads a CSV: its header and rows.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut reader = csv::Reader::from_path(path).unwrap();
    let header = reader.headers().unwrap().iter().map(String::from).collect();
    let rows = reader
        .records()
        .map(|r| r.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

/// Rows of a figure's CSV grouped by the value of `key`, in file order: (key, rows).
fn groups(rows: &[Vec<String>], key: usize) -> Vec<(f64, Vec<Vec<String>>)> {
    let mut out: Vec<(f64, Vec<Vec<String>>)> = Vec::new();
    for r in rows {
        let k: f64 = r[key].parse().unwrap();
        match out.last_mut() {
            Some((last, g)) if *last == k => g.push(r.clone()),
            _ => out.push((k, vec![r.clone()])),
        }
    }
    out
}

fn f(s: &str) -> f64 {
    s.parse().unwrap_or_else(|_| panic!("not a number: {s:?}"))
}

const TIME_FIGURES: [(&str, &str); 6] = [
    ("fig5-height-by-pressure", "height_m"),
    ("fig6-velocity-by-pressure", "velocity_m_s"),
    ("fig7-acceleration-by-pressure", "acceleration_m_s2"),
    ("fig8-height-by-water", "height_m"),
    ("fig9-velocity-by-water", "velocity_m_s"),
    ("fig10-acceleration-by-water", "acceleration_m_s2"),
];

fn paper_figures(dir: &Path) -> Run {
    let r = run(&["paper", "figures", "--out", dir.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    r
}

#[test]
fn paper_figures_writes_every_figure_as_svg_png_and_csv() {
    let tmp = tempfile::tempdir().unwrap();
    // A folder that does not exist yet is created.
    let dir = tmp.path().join("figures");
    let r = paper_figures(&dir);
    // Not a terminal: no progress bar.
    assert!(r.stderr.is_empty(), "{}", r.stderr);
    assert!(r.stdout.contains("wrote 27 files"), "{}", r.stdout);
    assert!(r.stdout.contains("3.75 atm"), "{}", r.stdout);

    let mut stems = vec![
        "table1",
        "fig3-apogee-vs-dp-by-pressure",
        "fig4-apogee-vs-dp-by-water",
    ];
    stems.extend(TIME_FIGURES.iter().map(|t| t.0));
    let mut expected: Vec<String> = stems
        .iter()
        .flat_map(|s| ["csv", "svg", "png"].map(|e| format!("{s}.{e}")))
        .collect();
    expected.sort();
    let mut found: Vec<String> = fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    found.sort();
    // Every file, and nothing else (no temporary files).
    assert_eq!(found, expected);
    for stem in &stems {
        assert!(
            r.stdout.contains(stem),
            "{stem} not in the summary:\n{}",
            r.stdout
        );
    }

    // Pictures: the right size, drawn, and SVGs with their axis descriptions as text.
    for stem in &stems {
        let size = if *stem == "table1" {
            (900, 620)
        } else {
            (1000, 680)
        };
        assert_png_drawn(&dir.join(format!("{stem}.png")), size);
        let svg = fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap();
        assert!(svg.contains("<svg"), "{stem}.svg");
        let labels: &[&str] = match *stem {
            "table1" => &[
                "maximum height S (m)",
                "measured",
                "paper (theory)",
                "hydrostage",
            ],
            s if s.contains("-vs-dp-") => &[
                "check-valve pressure difference DP (atm)",
                "maximum height S of the second stage (m)",
            ],
            s if s.contains("-height-") => &["time t (s)", "height S (m)", "DP = 3.75 atm"],
            s if s.contains("-velocity-") => &["time t (s)", "velocity V (m/s)"],
            _ => &["time t (s)", "acceleration dV/dt (m/s²)"],
        };
        for label in labels {
            assert!(svg.contains(label), "{stem}.svg has no {label:?}");
        }
    }
    let fig3 = fs::read_to_string(dir.join("fig3-apogee-vs-dp-by-pressure.svg")).unwrap();
    for legend in ["P = 6 atm", "P = 7 atm", "P = 8 atm"] {
        assert!(fig3.contains(legend), "fig3 legend has no {legend:?}");
    }

    // Data: headers with units, the expected rows.
    let (header, rows) = read_csv(&dir.join("table1.csv"));
    assert_eq!(
        header,
        [
            "source",
            "apogee_m",
            "spread_m",
            "gap_to_paper_percent",
            "error_vs_measured_min_percent",
            "error_vs_measured_max_percent"
        ]
    );
    let sources: Vec<&str> = rows.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(sources, ["measured", "paper", "hydrostage"]);
    assert_eq!(rows[0][1], "76.67");
    assert_eq!(rows[1][1], "80.35");

    for stem in [
        "fig3-apogee-vs-dp-by-pressure",
        "fig4-apogee-vs-dp-by-water",
    ] {
        let (header, rows) = read_csv(&dir.join(format!("{stem}.csv")));
        assert_eq!(
            header,
            [
                "pressure_pa",
                "pressure_atm",
                "water1_m3",
                "water2_m3",
                "dp_pa",
                "dp_atm",
                "separated",
                "apogee_m",
                "apogee_time_s",
                "separation_time_s",
                "separation_height_m"
            ]
        );
        // Three curves of 71 DP values, 0 to 7 atm (8 atm less ambient).
        assert_eq!(rows.len(), 3 * 71, "{stem}");
        let dp = column(&header, "dp_atm");
        assert_eq!(f(&rows[0][dp]), 0.0);
        assert!((f(&rows[70][dp]) - 7.0).abs() < 1e-9, "{}", rows[70][dp]);
    }

    for (i, (stem, quantity)) in TIME_FIGURES.iter().enumerate() {
        let (header, rows) = read_csv(&dir.join(format!("{stem}.csv")));
        assert_eq!(
            header,
            [
                "pressure_pa",
                "pressure_atm",
                "water1_m3",
                "water2_m3",
                "dp_pa",
                "time_s",
                quantity
            ]
        );
        let key = column(&header, if i < 3 { "pressure_pa" } else { "water1_m3" });
        let series = groups(&rows, key);
        assert_eq!(series.len(), 3, "{stem}: three curves");
        for (_, g) in &series {
            let t: Vec<f64> = g.iter().map(|r| f(&r[5])).collect();
            assert_eq!(t[0], 0.0, "{stem}");
            assert!(t.windows(2).all(|w| w[1] > w[0]), "{stem}: time order");
            // Sampled every 2 ms over a flight of about 8 s, plus the events.
            let expected = (t[t.len() - 1] / 0.002) as usize;
            assert!(
                (expected..expected + 20).contains(&g.len()),
                "{stem}: {} rows for {} s",
                g.len(),
                t[t.len() - 1]
            );
            assert!(g.iter().all(|r| f(&r[4]) == 3.75 * 101_325.0), "{stem}: DP");
        }
        // The three figures of a set show the same flights.
        let sibling = TIME_FIGURES[i / 3 * 3].0;
        let (_, first) = read_csv(&dir.join(format!("{sibling}.csv")));
        assert_eq!(rows.len(), first.len(), "{stem} vs {sibling}");
    }
}

/// The largest value of column `name` per curve (grouped by `key`), in file order.
fn peaks(dir: &Path, stem: &str, key: &str, name: &str) -> Vec<f64> {
    let (header, rows) = read_csv(&dir.join(format!("{stem}.csv")));
    let (k, c) = (column(&header, key), column(&header, name));
    groups(&rows, k)
        .iter()
        .map(|(_, g)| g.iter().map(|r| f(&r[c])).fold(f64::MIN, f64::max))
        .collect()
}

fn rising(v: &[f64]) -> bool {
    v.windows(2).all(|w| w[1] > w[0])
}

/// The conclusions Chang & Weng draw from Figs. 3-10 (their section "Results and
/// discussion" and the numbered conclusions), checked on the data `paper figures` writes.
#[test]
fn paper_figures_show_the_papers_trends() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    paper_figures(dir);

    // Fig. 3: "the greater the pressure difference that the one-way check valve can
    // withstand, the higher the flight height" (for every pressure, while the stages still
    // separate); and a higher pressure flies higher. In hydrostage the curves cross between
    // about 1.8 and 3.1 atm, where a lower pressure has already emptied its first stage
    // before the valve lets go and a higher one has not (the paper: a higher pressure
    // "needs to withstand a greater pressure difference so that the water in the first stage
    // can be completely discharged"), so the pressure order is checked below and above that.
    let (header, rows) = read_csv(&dir.join("fig3-apogee-vs-dp-by-pressure.csv"));
    let (p, dp, sep, apogee) = (
        column(&header, "pressure_atm"),
        column(&header, "dp_atm"),
        column(&header, "separated"),
        column(&header, "apogee_m"),
    );
    let curves = groups(&rows, p);
    let mut best = Vec::new();
    for (pressure, g) in &curves {
        let separated: Vec<f64> = g
            .iter()
            .filter(|r| r[sep] == "true")
            .map(|r| f(&r[apogee]))
            .collect();
        assert!(
            separated.windows(2).all(|w| w[1] >= w[0]),
            "{pressure} atm: height falls with DP"
        );
        // The stages separate up to DP = P - 1 atm and not beyond.
        let last = g.iter().rev().find(|r| r[sep] == "true").unwrap();
        assert!(
            (f(&last[dp]) - (pressure - 1.0)).abs() < 0.051,
            "{pressure} atm"
        );
        best.push(separated.iter().copied().fold(f64::MIN, f64::max));
    }
    assert!(rising(&best), "highest flight per pressure: {best:?}");
    for i in (0..=15).chain(35..=50) {
        let at: Vec<f64> = curves.iter().map(|(_, g)| f(&g[i][apogee])).collect();
        assert!(rising(&at), "DP = {} atm: {at:?}", f(&curves[0].1[i][dp]));
    }

    // Fig. 4: with a valve strong enough, more first-stage water flies the second stage
    // higher; "if the one-way check valve cannot withstand enough pressure difference, the
    // flight height of the second stage may be lower" with more water.
    let (header, rows) = read_csv(&dir.join("fig4-apogee-vs-dp-by-water.csv"));
    let (w, apogee) = (column(&header, "water1_m3"), column(&header, "apogee_m"));
    let curves = groups(&rows, w);
    for (water, g) in &curves {
        let h: Vec<f64> = g.iter().map(|r| f(&r[apogee])).collect();
        assert!(
            h.windows(2).all(|w| w[1] >= w[0]),
            "{water} m³: height falls with DP"
        );
    }
    let at = |i: usize| -> Vec<f64> { curves.iter().map(|(_, g)| f(&g[i][apogee])).collect() };
    assert!(rising(&at(70)), "DP = 7 atm: {:?}", at(70));
    for i in 5..=20 {
        let mut h = at(i);
        h.reverse();
        assert!(
            rising(&h),
            "DP = {} atm: more water should fly lower: {:?}",
            i as f64 / 10.0,
            at(i)
        );
    }

    // Figs. 5-7: "as the air pressure within the two-stage water rocket increases, the flight
    // height increases, and the maximum flight velocity and maximum flight acceleration also
    // increase".
    for (stem, quantity) in &TIME_FIGURES[..3] {
        let v = peaks(dir, stem, "pressure_pa", quantity);
        assert!(rising(&v), "{stem}: peak {quantity} for 6, 7, 8 atm: {v:?}");
    }

    // Figs. 8-10: from Ψw1 = 0.5 to 0.65 to 0.8 L (of 0.9 L in all), the maximum velocity and
    // acceleration keep rising while the height peaks at 0.65 L: "an optimal flight height
    // is reached for a fixed total water amount".
    let h = peaks(dir, "fig8-height-by-water", "water1_m3", "height_m");
    assert!(
        h[1] > h[0] && h[1] > h[2],
        "apogee for 0.5, 0.65, 0.8 L: {h:?}"
    );
    for (stem, quantity) in &TIME_FIGURES[4..] {
        let v = peaks(dir, stem, "water1_m3", quantity);
        assert!(
            rising(&v),
            "{stem}: peak {quantity} for 0.5, 0.65, 0.8 L: {v:?}"
        );
    }
}

#[test]
fn simulate_plots_png_and_svg_with_every_branch_and_event() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("flight.png");
    let svg = dir.path().join("flight.svg");
    for path in [&png, &svg] {
        let r = run(&["simulate", "--plot", path.to_str().unwrap()]);
        assert_eq!(r.code, 0, "{}", r.stderr);
        assert!(r.stdout.contains("apogee"), "{}", r.stdout);
    }
    assert_png_drawn(&png, (1100, 1350));
    let text = fs::read_to_string(&svg).unwrap();
    for needle in [
        "<svg",
        "Chang &amp; Weng, Table 1",
        "time t (s)",
        "height S (m)",
        "velocity V (m/s)",
        "acceleration dV/dt (m/s²)",
        "main (top stage)",
        "spent stage 1",
        "LiftOff",
        "WaterDepleted",
        "Separation",
        "Apogee",
        "Landing",
    ] {
        assert!(text.contains(needle), "the flight plot has no {needle:?}");
    }
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 2);
}

#[test]
fn simulate_plots_with_every_model_and_integrator() {
    let dir = tempfile::tempdir().unwrap();
    for model in ["chang-weng", "refined"] {
        for integrator in ["euler", "dopri5"] {
            let path = dir.path().join(format!("{model}-{integrator}.png"));
            let r = run(&[
                "simulate",
                "--model",
                model,
                "--integrator",
                integrator,
                "--plot",
                path.to_str().unwrap(),
            ]);
            assert_eq!(r.code, 0, "{model} {integrator}: {}", r.stderr);
            assert_png_drawn(&path, (1100, 1350));
        }
    }
}

#[test]
fn a_plot_with_an_unknown_extension_is_refused_before_flying() {
    let dir = tempfile::tempdir().unwrap();
    let jpg = dir.path().join("flight.jpg");
    let csv = dir.path().join("flight.csv");
    let msg = fails(&[
        "simulate",
        "--csv",
        csv.to_str().unwrap(),
        "--plot",
        jpg.to_str().unwrap(),
    ]);
    assert!(msg.contains("\".jpg\""), "{msg}");
    assert!(msg.contains(".svg or .png"), "{msg}");
    // Refused up front: not even the CSV was written.
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    let msg = fails(&[
        "simulate",
        "--plot",
        dir.path().join("flight").to_str().unwrap(),
    ]);
    assert!(msg.contains("no extension"), "{msg}");
}

#[test]
fn an_unwritable_plot_is_an_error_and_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["plot.png", "plot.svg"] {
        let missing = dir.path().join("no/such/dir").join(name);
        let msg = fails(&["simulate", "--plot", missing.to_str().unwrap()]);
        assert!(msg.contains(name), "{msg}");
    }
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    // `paper figures --out` naming a file, not a folder.
    let file = dir.path().join("a-file");
    fs::write(&file, "x").unwrap();
    let msg = fails(&["paper", "figures", "--out", file.to_str().unwrap()]);
    assert!(msg.contains("a-file"), "{msg}");
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    assert_eq!(fs::read_to_string(&file).unwrap(), "x");
}

// ---- Studies: sweep, optimize, montecarlo, valve-test -------------------------------------

/// The Table 1 rocket file with both stages' water set to these SI values (written in
/// their shortest exact form, so the flight sees the same f64s as the study did).
fn table1_with_water(dir: &Path, name: &str, w1: f64, w2: f64) -> PathBuf {
    let text = table1_with(
        "water_volume = \"600 mL\"",
        &format!("water_volume = {w1:?}"),
    );
    assert!(text.contains("water_volume = \"120 mL\""));
    let text = text.replace(
        "water_volume = \"120 mL\"",
        &format!("water_volume = {w2:?}"),
    );
    write_rocket(dir, name, &text)
}

const FIGURES: [&str; 6] = [
    "apogee_m",
    "apogee_time_s",
    "max_velocity_m_s",
    "max_acceleration_m_s2",
    "flight_time_s",
    "separation_time_s",
];

/// A figure of `simulate --format json` by its study name.
fn simulated(summary: &Value, figure: &str) -> f64 {
    match figure {
        "separation_time_s" => summary["separation"]["time_s"].as_f64().unwrap(),
        name => summary[name].as_f64().unwrap(),
    }
}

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
    assert_png_drawn(&png, (1000, 680));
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

#[test]
fn study_errors_name_the_flag_the_value_and_what_is_allowed() {
    let dir = tempfile::tempdir().unwrap();
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (
            vec!["sweep", "--param", "stage.1.water=1..2:3"],
            vec!["stage.1.water", "not a stage field", "water_volume"],
        ),
        (
            vec!["sweep", "--param", "stage.3.water_volume=1mL..2mL:3"],
            vec!["stage.3.water_volume", "the rocket has 2"],
        ),
        (
            vec!["sweep", "--param", "stage.1.water_volume=1mL..2mL:0"],
            vec!["N = 0 is not allowed"],
        ),
        (
            vec!["sweep", "--param", "stage.1.water_volume=1mL..2mL"],
            vec!["START..END:N"],
        ),
        (
            vec!["sweep", "--param", "stage.1.water_volume=1psi..2mL:3"],
            vec!["stage.1.water_volume", "`psi` is a unit of pressure", "mL"],
        ),
        (
            vec![
                "sweep",
                "--param",
                "stage.1.pressure=1e6",
                "--param",
                "stage.2.pressure=1e6",
                "--param",
                "stage.1.dry_mass=1",
            ],
            vec!["one parameter", "or two"],
        ),
        (
            vec![
                "sweep",
                "--param",
                "stage.*.pressure=7atm",
                "--fixed-total-water",
                "0.9L",
            ],
            vec!["--fixed-total-water needs stage.1.water_volume"],
        ),
        (
            vec![
                "sweep",
                "--param",
                "stage.1.water_volume=1mL",
                "--plot",
                "x.jpg",
            ],
            vec!["\".jpg\"", ".svg or .png"],
        ),
        (
            vec![
                "sweep",
                "--param",
                "stage.1.water_volume=1mL",
                "--figure",
                "height",
            ],
            vec!["\"height\"", "apogee_m"],
        ),
        (
            vec!["optimize", "--vary", "stage.1.water_volume=700mL..300mL"],
            vec!["MAX", "expected more than MIN"],
        ),
        (
            vec!["optimize", "--vary", "stage.1.water_volume=300mL"],
            vec!["PATH=MIN..MAX"],
        ),
        (
            vec!["montecarlo"],
            vec!["no uncertain inputs", "[uncertainty]", "normal(MEAN, SD)"],
        ),
        (
            vec!["montecarlo", "--vary", "stage.1.water_volume=normal(600mL)"],
            vec!["stage.1.water_volume", "`normal` takes 2 values"],
        ),
        (
            vec!["montecarlo", "--vary", "stage.1.water_volume=gauss(1,2)"],
            vec!["unknown distribution `gauss`", "uniform(LO, HI)"],
        ),
        (
            vec![
                "montecarlo",
                "--vary",
                "stage.1.water_volume=uniform(2L,1L)",
            ],
            vec!["hi = 0.001 (SI) is not allowed", "at least lo"],
        ),
        (
            vec![
                "montecarlo",
                "--vary",
                "stage.1.water_volume=normal(1,1)",
                "--samples",
                "0",
            ],
            vec!["--samples 0"],
        ),
        (
            vec![
                "valve-test",
                "--bottle-volume",
                "2.5L",
                "--water",
                "2.5L",
                "--gauge-pressure",
                "90psi",
                "--discharged",
                "1mL",
            ],
            vec!["--water = 0.0025", "less than the bottle"],
        ),
        (
            vec![
                "valve-test",
                "--bottle-volume",
                "2.5L",
                "--water",
                "1.8L",
                "--gauge-pressure",
                "90psi",
                "--pressure-difference",
                "7atm",
            ],
            vec![
                "--pressure-difference",
                "opens only after all the water is out",
            ],
        ),
        (
            vec![
                "valve-test",
                "--bottle-volume",
                "2.5L",
                "--water",
                "1.8L",
                "--discharged",
                "1mL",
            ],
            vec!["--pressure", "--gauge-pressure"],
        ),
    ];
    for (args, needles) in cases {
        let e = fails(&args);
        for n in needles {
            assert!(e.contains(n), "{args:?}: {n:?} not in: {e}");
        }
    }
    // A `*` path over stages that differ can be set (both take the value), but has no
    // `nominal` to draw around.
    let out = json(&[
        "sweep",
        "--param",
        "stage.*.dry_mass=150g,200g",
        "--format",
        "json",
    ]);
    assert_eq!(out["rows"][1]["stage.*.dry_mass"], 0.2);
    let r = run(&[
        "montecarlo",
        "--vary",
        "stage.*.dry_mass=normal(180g,1g)",
        "--samples",
        "20",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let e = fails(&[
        "montecarlo",
        "--vary",
        "stage.*.dry_mass=normal(nominal,1g)",
    ]);
    assert!(
        e.contains("`nominal` has no value") && e.contains("different values"),
        "{e}"
    );
    // A bad [uncertainty] table names the file and the key.
    let bad = table1_with(
        "[check_valve]",
        "[uncertainty]\n\"stage.1.water_volume\" = \"normal(600 mL, -1 mL)\"\n\n[check_valve]",
    );
    let path = write_rocket(dir.path(), "bad.toml", &bad);
    let e = fails(&["montecarlo", path.to_str().unwrap()]);
    assert!(
        e.contains("bad.toml")
            && e.contains("uncertainty.\"stage.1.water_volume\"")
            && e.contains("sd"),
        "{e}"
    );
    let bad = table1_with(
        "[check_valve]",
        "[uncertainty]\n\"stage.1.water\" = \"normal(600 mL, 1 mL)\"\n\n[check_valve]",
    );
    let path = write_rocket(dir.path(), "bad2.toml", &bad);
    let e = fails(&["check", path.to_str().unwrap()]);
    assert!(e.contains("not a stage field"), "{e}");
}

/// The paper's pressure-difference test on its own numbers: 1800 mL of water in the 2.5 L
/// first stage (the 120 mL of the second play no part), both charged to 90 psi gauge.
#[test]
fn valve_test_reproduces_the_papers_procedure() {
    let base = [
        "valve-test",
        "--bottle-volume",
        "2.5 L",
        "--water",
        "1800 mL",
        "--gauge-pressure",
        "90 psi",
        "--format",
        "json",
    ];
    let with = |extra: &[&str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        json(&a)
    };
    // By hand: P0 = 90 × 6894.757 + 101 325 = 721 853.16 Pa; 500 mL out of 0.7 L of air
    // gives Ψ = 1.2 L, P1 = P0 (7/12)^1.4 = 721 853.16 × 0.470 200 960 = 339 416.05 Pa,
    // DP = 382 437.1 Pa. Tolerance 1e-8 relative (the 9 digits carried by hand).
    let out = with(&["--discharged", "500 mL"]);
    let close = |v: &Value, x: f64| (v.as_f64().unwrap() - x).abs() <= 1e-8 * x;
    assert!(close(&out["charge_pressure_pa"], 721_853.156_385), "{out}");
    assert!(close(&out["air_volume_m3"], 0.0012), "{out}");
    assert!(
        close(
            &out["first_stage_pressure_pa"],
            721_853.156_385 * 0.470_200_960
        ),
        "{out}"
    );
    assert!(
        close(
            &out["pressure_difference_pa"],
            721_853.156_385 * (1.0 - 0.470_200_960)
        ),
        "{out}"
    );
    // The reverse: Table 1's valve, DP = 3.75 atm, lets out 493.8 mL before it opens; fed
    // back, that water gives the same DP (1e-9 relative: powers and their inverses).
    let back = with(&["--pressure-difference", "3.75 atm"]);
    let w = back["discharged_water_m3"].as_f64().unwrap();
    assert!((w - 493.81e-6).abs() < 0.01e-6, "{back}");
    let again = with(&["--discharged", &format!("{w:?}")]);
    assert!(
        close(&again["pressure_difference_pa"], 3.75 * 101_325.0),
        "{again}"
    );
    // Absolute and gauge are the same test when they name the same pressure.
    let abs = json(&[
        "valve-test",
        "--bottle-volume",
        "2.5L",
        "--water",
        "1800mL",
        "--pressure",
        "721853.156385 Pa",
        "--discharged",
        "500mL",
        "--format",
        "json",
    ]);
    assert!(close(
        &abs["pressure_difference_pa"],
        out["pressure_difference_pa"].as_f64().unwrap()
    ));
    let text = run(&[
        "valve-test",
        "--bottle-volume",
        "2.5L",
        "--water",
        "1800mL",
        "--gauge-pressure",
        "90psi",
        "--discharged",
        "500mL",
    ]);
    assert_eq!(text.code, 0);
    assert!(
        text.stdout
            .contains("valve DP = P0 − P1: 382437 Pa = 3.7744 atm"),
        "{}",
        text.stdout
    );
}
