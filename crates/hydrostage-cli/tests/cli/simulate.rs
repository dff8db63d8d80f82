//! `hydrostage simulate`: text, JSON, CSV and plots of one flight, and its overrides.

use std::fs;

use serde_json::Value;

use crate::support::{
    assert_png_drawn, examples, fails, json, run, snapshot, table1_with, write_rocket,
};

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
    // Where things happened: every event's position and speed; every branch's landing
    // point, range and bearing. Table 1 flies straight up in still air off a bare pad: no
    // rail, and everything on the pad's vertical.
    assert!(v["rail_exit_speed_m_s"].is_null(), "{v}");
    for group in events {
        for e in group["events"].as_array().unwrap() {
            assert_eq!(e["x_m"], 0.0, "{e}");
            assert_eq!(e["y_m"], 0.0, "{e}");
            let vz = e["velocity_m_s"].as_f64().unwrap();
            assert_eq!(e["speed_m_s"].as_f64(), Some(vz.abs()), "{e}");
        }
    }
    let branches = v["branches"].as_array().unwrap();
    assert_eq!(branches.len(), 2);
    for b in branches {
        for key in ["landing_x_m", "landing_y_m", "range_m", "bearing_deg"] {
            assert_eq!(b[key], 0.0, "{key}: {b}");
        }
    }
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
        "x_m",
        "y_m",
        "z_m",
        "vx_m_s",
        "vy_m_s",
        "vz_m_s",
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
        // Table 1 flies straight up in still air: its figure says why it has no views.
        "no side or top view: every branch flew straight up and down over the pad",
    ] {
        assert!(text.contains(needle), "the flight plot has no {needle:?}");
    }
    assert!(
        !text.contains("north y (m)"),
        "a top view of a vertical flight"
    );
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 2);
}

/// A 45° launch to the east in still air, as a rocket file: the main body lands east of the
/// pad on the launch azimuth (JSON), the text says where, the CSV's last main row is there,
/// and the plot has its side and top views (520 px taller).
#[test]
fn a_launch_at_45_degrees_to_the_east_lands_east_in_every_output() {
    let dir = tempfile::tempdir().unwrap();
    let rocket = write_rocket(
        dir.path(),
        "east.toml",
        &table1_with(
            "[check_valve]",
            "[launcher]\nelevation = \"45 deg\"\nazimuth = \"90 deg\"\n\n[check_valve]",
        ),
    );
    let rocket = rocket.to_str().unwrap();
    let v = json(&["simulate", rocket, "--format", "json"]);
    let main = &v["branches"][0];
    let (x, y, range) = (
        main["landing_x_m"].as_f64().unwrap(),
        main["landing_y_m"].as_f64().unwrap(),
        main["range_m"].as_f64().unwrap(),
    );
    assert!(x > 0.0 && y.abs() < 1e-6 * range, "{main}");
    assert!(
        (main["bearing_deg"].as_f64().unwrap() - 90.0).abs() < 1e-6,
        "{main}"
    );
    let r = run(&["simulate", rocket]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let line = format!("  landing point      main: x = {x:.2} m east, y = 0.00 m north");
    assert!(r.stdout.contains(&line), "`{line}` not in\n{}", r.stdout);

    let csv_path = dir.path().join("east.csv");
    let png = dir.path().join("east.png");
    let svg = dir.path().join("east.svg");
    for (flag, path) in [("--csv", &csv_path), ("--plot", &png), ("--plot", &svg)] {
        let r = run(&["simulate", rocket, flag, path.to_str().unwrap()]);
        assert_eq!(r.code, 0, "{}", r.stderr);
    }
    let mut reader = csv::Reader::from_path(&csv_path).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let at = |name: &str| header.iter().position(|h| h == name).unwrap();
    let last_main = reader
        .records()
        .map(Result::unwrap)
        .filter(|r| &r[0] == "main")
        .last()
        .unwrap();
    assert_eq!(last_main[at("x_m")].parse::<f64>().unwrap(), x);
    assert_png_drawn(&png, (1100, 1350 + 520));
    let text = fs::read_to_string(&svg).unwrap();
    for needle in ["height z (m)", "east x (m)", "north y (m)"] {
        assert!(text.contains(needle), "the flight plot has no {needle:?}");
    }
    assert!(!text.contains("no side or top view"));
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

/// The rocket on a launch tube with parachutes: its summary's 1 ms acceleration, landing
/// speeds and events in JSON, and the same figures in the text (the figures come from the
/// flight, so they are read from the JSON, not written here).
#[test]
fn a_tube_and_parachutes_show_in_the_summary_as_text_and_json() {
    let file = examples().join("chang-weng-table1-tube.toml");
    let file = file.to_str().unwrap();
    let v = json(&["simulate", file, "--format", "json"]);
    let peak = v["max_acceleration_m_s2"].as_f64().unwrap();
    let over_1ms = v["max_acceleration_1ms_m_s2"].as_f64().unwrap();
    // A mean over 1 ms is at most the largest instantaneous value.
    assert!(
        over_1ms > 0.0 && over_1ms <= peak * (1.0 + 1e-12),
        "{over_1ms} {peak}"
    );
    let branches = v["branches"].as_array().unwrap();
    assert_eq!(branches.len(), 2, "{v}");
    for b in branches {
        let landed = b["landed"].as_bool().unwrap();
        let speed = &b["landing_speed_m_s"];
        assert_eq!(speed.is_number(), landed, "{b}");
        assert!(speed.is_null() || speed.as_f64().unwrap() >= 0.0, "{b}");
        assert!(b["max_acceleration_1ms_m_s2"].is_number(), "{b}");
    }
    // pressure_pa only where the event has one: the launch tube's exit.
    for branch in v["events"].as_array().unwrap() {
        for e in branch["events"].as_array().unwrap() {
            let is_exit = e["kind"] == "LaunchTubeExit";
            assert_eq!(e.get("pressure_pa").is_some(), is_exit, "{e}");
        }
    }
    // The rocket on a tube is not the paper's case.
    assert!(v.get("paper").is_none(), "{v}");

    let r = run(&["simulate", file]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let (over_1ms, peak) = (format!("{over_1ms:.1}"), format!("{peak:.1}"));
    let line = if over_1ms == peak {
        format!("  max acceleration   {peak} m/s²\n")
    } else {
        format!("  max acceleration   {over_1ms} m/s² over 1 ms (instantaneous peak {peak} m/s²)\n")
    };
    assert!(r.stdout.contains(&line), "`{line}` not in\n{}", r.stdout);
    if let Some(speed) = branches[0]["landing_speed_m_s"].as_f64() {
        let line = format!("  landing speed      {speed:.2} m/s\n");
        assert!(r.stdout.contains(&line), "`{line}` not in\n{}", r.stdout);
    }
    if let Some(speed) = branches[1]["landing_speed_m_s"].as_f64() {
        let line = format!(" at {speed:.2} m/s\n");
        assert!(r.stdout.contains(&line), "`{line}` not in\n{}", r.stdout);
    }
    // Every event of the JSON is a row of the text's tables.
    for branch in v["events"].as_array().unwrap() {
        for e in branch["events"].as_array().unwrap() {
            let row = format!("  {:<17}", e["kind"].as_str().unwrap());
            assert!(r.stdout.contains(&row), "`{row}` not in\n{}", r.stdout);
        }
        let exit = branch["events"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["kind"] == "LaunchTubeExit");
        if let (Some(e), "main") = (exit, branch["branch"].as_str().unwrap()) {
            let line = format!(
                "  launch tube exit   t = {:.4} s at {:.3} m, {:.2} m/s; pressure {:.0} Pa\n",
                e["time_s"].as_f64().unwrap(),
                e["height_m"].as_f64().unwrap(),
                e["velocity_m_s"].as_f64().unwrap(),
                e["pressure_pa"].as_f64().unwrap()
            );
            assert!(r.stdout.contains(&line), "`{line}` not in\n{}", r.stdout);
        }
    }
    // The plot draws it, whatever events the flight has.
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("tube.png");
    let r = run(&["simulate", file, "--plot", png.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_png_drawn(&png, (1100, 1350));
}

#[test]
fn bad_launcher_and_parachute_keys_are_named() {
    let dir = tempfile::tempdir().unwrap();
    for (from, to, key) in [
        (
            "[check_valve]",
            "[launcher]\ntube_outer_diameter = \"30 mm\"\ntube_length = \"30 cm\"\n[check_valve]",
            "launcher.tube_outer_area",
        ),
        (
            "drag_coefficient = 0.55\n\n# Second",
            "drag_coefficient = 0.55\n[stage.parachute]\ndrag_coefficient = 1.5\n\
             diameter = \"35 cm\"\ndeploy = \"parachute\"\n\n# Second",
            "stage.1.parachute.deploy",
        ),
    ] {
        let text = table1_with(from, to);
        let path = write_rocket(dir.path(), "bad.toml", &text);
        let e = fails(&["simulate", path.to_str().unwrap()]);
        assert!(e.contains(key), "{key}: {e}");
    }
}
