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
