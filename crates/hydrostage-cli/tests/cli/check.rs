//! `hydrostage check`: rocket files resolved, and bad files named with their key.

use std::fs;

use crate::support::{examples, fails, json, run, table1_with, write_rocket};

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
