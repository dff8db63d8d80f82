//! The loader end to end: the shipped examples, the round trip through
//! [`resolved_toml`], syntax and file errors, inputs that must not panic, JSON rockets and
//! `[uncertainty]` tables.

use super::*;
use hydrostage::Mends;
use hydrostage::{Environment, IntegratorKind, ModelKind, Rocket, SimulationSettings, StageSpec};

fn example(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
}

fn examples() -> Vec<std::path::PathBuf> {
    let mut files: Vec<_> = std::fs::read_dir(example(""))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 2, "{files:?}");
    files
}

fn close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-12 * b.abs()
}

fn same_spec(a: &StageSpec, b: &StageSpec) {
    assert_eq!(a.name, b.name);
    let fields = |s: &StageSpec| {
        [
            s.dry_mass,
            s.bottle_volume,
            s.water_volume,
            s.pressure,
            s.inner_area,
            s.outer_area,
            s.nozzle_area,
            s.drag_coefficient,
            s.discharge_coefficient,
            s.neck_length,
        ]
    };
    for (i, (x, y)) in fields(a).iter().zip(fields(b)).enumerate() {
        assert!(close(*x, y), "{} field {i}: {x} vs {y}", a.name);
    }
}

#[test]
fn table1_example_is_the_library_rocket() {
    let loaded = parse(TABLE1_TOML, "chang-weng-table1.toml").unwrap();
    let paper = Rocket::chang_weng_table1();
    assert_eq!(loaded.rocket.name(), paper.name());
    assert_eq!(loaded.rocket.stages().len(), 2);
    for (a, b) in loaded.rocket.stages().iter().zip(paper.stages()) {
        same_spec(a.spec(), b.spec());
    }
    let dp = loaded.rocket.valves()[0].pressure_difference();
    assert!(close(dp, 379_968.75), "{dp}");
    assert!(close(
        loaded.rocket.valves()[0].pressure_difference(),
        paper.valves()[0].pressure_difference()
    ));
    let env = loaded.environment;
    let paper_env = Environment::default();
    assert!(close(env.temperature, 298.15));
    assert_eq!(env.ambient_pressure, paper_env.ambient_pressure);
    assert_eq!(env.air_density, paper_env.air_density);
    assert_eq!(env.water_density, paper_env.water_density);
    assert_eq!(env.gravity, paper_env.gravity);
    assert_eq!(env.heat_capacity_ratio, paper_env.heat_capacity_ratio);
    assert_eq!(env.gas_constant, paper_env.gas_constant);
    assert_eq!(loaded.settings, SimulationSettings::default());
    assert_eq!(builtin_table1(), loaded);
    // The shipped file is the embedded one.
    assert_eq!(
        std::fs::read_to_string(example("chang-weng-table1.toml")).unwrap(),
        TABLE1_TOML
    );
}

#[test]
fn single_stage_example_reads_hobbyist_units() {
    let l = load(&example("single-stage.toml")).unwrap();
    assert_eq!(l.rocket.name(), "2 L soda bottle");
    assert!(l.rocket.valves().is_empty());
    let s = l.rocket.stages()[0].spec();
    assert_eq!(s.name, "stage 1");
    assert!(close(s.dry_mass, 0.12));
    assert!(close(s.bottle_volume, 0.002));
    assert!(close(s.water_volume, 0.0007));
    assert!(close(s.pressure, 101_325.0 + 60.0 * units::PSI));
    assert!(close(
        s.nozzle_area,
        std::f64::consts::PI * 0.0216 * 0.0216 / 4.0
    ));
    assert_eq!(s.drag_coefficient, 0.5);
    assert_eq!(l.environment, Environment::default());
}

#[test]
fn tube_and_parachute_examples_are_their_bare_rockets_on_a_tube_with_canopies() {
    use hydrostage::Deploy;
    use std::f64::consts::PI;
    let tube_area = PI * 0.015 * 0.015 / 4.0;
    let l = load(&example("single-stage-tube-parachute.toml")).unwrap();
    let tube = l.rocket.launcher().tube.unwrap();
    assert!(close(tube.outer_area(), tube_area));
    assert_eq!((tube.length(), tube.gas_volume()), (0.3, 0.0));
    let s = &l.rocket.stages()[0];
    assert!(close(s.dry_mass(), 0.15));
    assert!(close(s.water_volume(), 0.001));
    assert!(close(s.pressure(), 101_325.0 + 60.0 * units::PSI));
    let p = s.parachute().unwrap();
    assert_eq!(p.spec().drag_coefficient, 1.5);
    assert!(close(p.spec().area, PI * 0.45 * 0.45 / 4.0));
    assert_eq!((p.deploy(), p.delay()), (Deploy::Apogee, 0.5));
    // Table 1 on a tube: the same stages and valve as the paper's file.
    let l = load(&example("chang-weng-table1-tube.toml")).unwrap();
    let paper = builtin_table1();
    for (a, b) in l.rocket.stages().iter().zip(paper.rocket.stages()) {
        assert_eq!(a.spec(), b.spec());
    }
    assert_eq!(l.rocket.valves(), paper.rocket.valves());
    assert_eq!(
        (l.environment, l.settings),
        (paper.environment, paper.settings)
    );
    let tube = l.rocket.launcher().tube.unwrap();
    assert!(close(tube.outer_area(), tube_area));
    assert_eq!((tube.length(), tube.gas_volume()), (0.3, 0.0));
    let chutes: Vec<_> = l
        .rocket
        .stages()
        .iter()
        .map(|s| *s.parachute().unwrap().spec())
        .collect();
    assert_eq!(
        (chutes[0].deploy, chutes[0].delay),
        (Deploy::Separation, 0.3)
    );
    assert_eq!((chutes[1].deploy, chutes[1].delay), (Deploy::Apogee, 0.0));
    assert!(chutes.iter().all(|c| c.drag_coefficient == 1.5));
}

#[test]
fn refined_example_is_table1_under_the_refined_model() {
    let refined = load(&example("chang-weng-table1-refined.toml")).unwrap();
    let paper = builtin_table1();
    assert_eq!(refined.rocket, paper.rocket);
    assert_eq!(refined.environment, paper.environment);
    assert_eq!(
        refined.settings,
        SimulationSettings {
            model: ModelKind::Refined,
            integrator: IntegratorKind::Dopri5,
            ..SimulationSettings::default()
        }
    );
}

#[test]
fn handout_example_is_the_handouts_case() {
    // The course handout's constants, as the task gives them: 2 L bottle, 1 L of water,
    // 50 psi gauge, 0.15 kg dry, C_D 0.5, C_d 0.8, 2.1 cm throat, 10.5 cm bottle, 45°,
    // rail 0.5 m, pad 0.25 m, 12.1 psi and 0.961 kg/m³ ambient, 300 K, no wind. The unit
    // factors are units.rs's, so the values are the same products.
    use std::f64::consts::{FRAC_PI_4, PI};
    let l = load(&example("handout-45deg.toml")).unwrap();
    let pad = l.rocket.launcher();
    assert_eq!(pad.elevation, FRAC_PI_4);
    assert_eq!(pad.azimuth, 0.0);
    assert_eq!((pad.rail_length, pad.pad_height), (0.5, 0.25));
    assert!(pad.tube.is_none());
    let env = l.environment;
    assert_eq!(env.wind, hydrostage::Wind::default(), "calm");
    assert_eq!(env.ambient_pressure, 12.1 * units::PSI);
    assert_eq!((env.air_density, env.temperature), (0.961, 300.0));
    let s = l.rocket.stages()[0].spec();
    assert_eq!(s.bottle_volume, 2000.0 * 1e-6);
    assert_eq!(s.water_volume, 1e-3);
    assert_eq!(s.pressure, 12.1 * units::PSI + 50.0 * units::PSI);
    assert_eq!(s.dry_mass, 0.15);
    assert!(close(s.inner_area, PI * 0.105 * 0.105 / 4.0));
    assert_eq!(s.outer_area, s.inner_area);
    assert!(close(s.nozzle_area, PI * 0.021 * 0.021 / 4.0));
    assert_eq!((s.drag_coefficient, s.discharge_coefficient), (0.5, 0.8));
    assert_eq!(l.settings.model, ModelKind::Refined);
}

/// The handout's rocket at 45° lands downrange along its rail's azimuth: in calm air the
/// flight stays in the vertical plane of the rail, so the landing bearing is the azimuth
/// (to rounding, 1e-9°), the range is positive and the apogee lower than a vertical
/// launch's.
#[test]
fn a_45_degree_launch_lands_downrange_on_its_azimuth() {
    let l = load(&example("handout-45deg.toml")).unwrap();
    let fly = |elevation_deg: f64, azimuth_deg: f64| {
        let launcher = hydrostage::Launcher {
            elevation: elevation_deg.to_radians(),
            azimuth: azimuth_deg.to_radians(),
            ..*l.rocket.launcher()
        };
        let rocket = l.rocket.clone().with_launcher(launcher).unwrap();
        hydrostage::simulate_summary(&rocket, &l.environment, &l.settings).unwrap()
    };
    let vertical = fly(90.0, 0.0);
    for azimuth in [0.0, 90.0, 200.0] {
        let s = fly(45.0, azimuth);
        let main = &s.branches[0];
        let range = main.range_m.unwrap();
        assert!(range > 1.0, "azimuth {azimuth}: range {range} m");
        let bearing = main.bearing_deg.unwrap();
        let off = (bearing - azimuth + 180.0).rem_euclid(360.0) - 180.0;
        assert!(off.abs() < 1e-9, "azimuth {azimuth}: bearing {bearing}");
        assert!(s.apogee_m < vertical.apogee_m, "{} m", s.apogee_m);
    }
}

#[test]
fn every_example_loads_and_flies() {
    for path in examples() {
        let l = load(&path).unwrap_or_else(|e| panic!("{e}"));
        let summary = hydrostage::simulate_summary(&l.rocket, &l.environment, &l.settings)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(summary.apogee_m > 1.0, "{}: {summary:?}", path.display());
    }
    let three = load(&example("three-stage.toml")).unwrap();
    assert_eq!(three.rocket.stages().len(), 3);
    assert_eq!(three.rocket.valves().len(), 2);
}

#[test]
fn resolved_toml_round_trips_bit_for_bit() {
    let mut all: Vec<LoadedRocket> = examples().iter().map(|p| load(p).unwrap()).collect();
    let odd = TABLE1_TOML
        .replace(
            "Chang & Weng, Table 1",
            "odd \\\"name\\\"\\n with 'quotes' ü",
        )
        .replace("temperature = \"25 C\"", "temperature = \"-3.3 C\"")
        .replace("dt = 0.0005", "dt = 1.234567e-4")
        .replace("t_max = 60", "t_max = 33.3\nmax_steps = 987654321");
    all.push(parse(&odd, "odd.toml").unwrap());
    // The optional keys Table 1's file leaves out, given with units and away from their
    // defaults.
    let every_key = TABLE1_TOML
        .replace(
            "temperature = \"25 C\"",
            "temperature = \"25 C\"\ngas_constant = \"296.8 J/(kg K)\"\n\
             heat_capacity_ratio = 1.39",
        )
        .replace(
            "t_max = 60",
            "t_max = 60\nrtol = 3.3e-7\natol = \"1e-9\"\noutput_interval = \"2 ms\"\n\
             polytropic_exponent = 1.2345\nquasi_steady_time = \"0.5 ms\"\n\
             [simulation.mends]\nair_mass = false\nunsteady_outflow = false",
        )
        .replace(
            "drag_coefficient = 0.55\n",
            "drag_coefficient = 0.55\ndischarge_coefficient = 0.93\nneck_length = \"16 mm\"\n",
        )
        .replace("model = \"chang-weng\"", "model = \"refined\"")
        .replace("integrator = \"euler\"", "integrator = \"dopri5\"");
    let loaded = parse(&every_key, "every.toml").unwrap();
    let s = loaded.settings;
    assert_eq!(
        (s.model, s.integrator),
        (ModelKind::Refined, IntegratorKind::Dopri5)
    );
    assert_eq!((s.rtol, s.atol), (Some(3.3e-7), Some(1e-9)));
    assert_eq!(s.output_interval, Some(0.002));
    assert_eq!(s.polytropic_exponent, Some(1.2345));
    assert_eq!(s.quasi_steady_time, 0.0005);
    assert_eq!(
        s.mends,
        Mends {
            air_mass: false,
            unsteady_outflow: false,
            ..Mends::ALL_ON
        }
    );
    assert_eq!(loaded.environment.gas_constant, 296.8);
    for stage in loaded.rocket.stages() {
        assert_eq!(stage.discharge_coefficient(), 0.93);
        assert_eq!(stage.neck_length(), 0.016);
    }
    let text = resolved_toml(&loaded);
    for line in [
        "gas_constant = 296.8",
        "rtol = 3.3e-7",
        "atol = 1e-9",
        "output_interval = 0.002",
        "polytropic_exponent = 1.2345",
        "quasi_steady_time = 0.0005",
        "[simulation.mends]",
        "air_mass = false",
        "unsteady_outflow = false",
        "exact_separation = true",
        "discharge_coefficient = 0.93",
        "neck_length = 0.016",
    ] {
        assert!(text.contains(line), "`{line}` not in:\n{text}");
    }
    all.push(loaded);
    // Every key of [launcher] and [stage.parachute], away from its default.
    let recovery = TABLE1_TOML
        .replace(
            "[check_valve]",
            "[launcher]\ntube_outer_diameter = \"15 mm\"\ntube_length = \"0.3 m\"\n\
             gas_volume = \"12 mL\"\n\n[check_valve]",
        )
        .replacen(
            "drag_coefficient = 0.55\n",
            "drag_coefficient = 0.55\n[stage.parachute]\ndrag_coefficient = 1.5\n\
             diameter = \"35 cm\"\ndeploy = \"time\"\ntime = \"2.5 s\"\ndelay = \"0.3 s\"\n\
             inflation_time = \"150 ms\"\nmax_deploy_speed = \"20 m/s\"\n",
            1,
        )
        .replace(
            "nozzle_area = 0.000012\ndrag_coefficient = 0.55\n",
            "nozzle_area = 0.000012\ndrag_coefficient = 0.55\n[stage.parachute]\n\
             drag_coefficient = 0.9\narea = 0.07\ndeploy = \"height\"\nheight = \"20 m\"\n",
        );
    let loaded = parse(&recovery, "recovery.toml").unwrap();
    let text = resolved_toml(&loaded);
    for line in [
        "[launcher]",
        "tube_length = 0.3",
        "gas_volume = 1.2e-5",
        "deploy = \"time\"",
        "time = 2.5",
        "inflation_time = 0.15",
        "max_deploy_speed = 20.0",
        "deploy = \"height\"",
        "height = 20.0",
        "# max_deploy_speed not set",
    ] {
        assert!(text.contains(line), "`{line}` not in:\n{text}");
    }
    assert_eq!(text.matches("[stage.parachute]").count(), 2, "{text}");
    assert!(
        !text.contains("elevation"),
        "a default pad writes no pad keys:\n{text}"
    );
    assert!(
        !text.contains("[environment.wind]"),
        "calm writes no wind:\n{text}"
    );
    all.push(loaded);
    // Every key of the launch and the wind, away from its default, under each profile
    // with its parameter; an uncertain angle.
    for (profile, parameter, line) in [
        ("uniform", "", "profile = \"uniform\""),
        ("power", "exponent = 0.2\n", "exponent = 0.2"),
        (
            "log",
            "roughness_length = \"2 cm\"\n",
            "roughness_length = 0.02",
        ),
    ] {
        let launch = TABLE1_TOML
            .replace(
                "[check_valve]",
                "[launcher]\nelevation = \"45 deg\"\nazimuth = 33.3\nrail_length = \"0.5 m\"\n\
                 pad_height = \"25 cm\"\n\n[check_valve]",
            )
            .replace(
                "temperature = \"25 C\"",
                &format!(
                    "temperature = \"25 C\"\n[environment.wind]\nspeed = \"10 mph\"\n\
                     direction = 270\nreference_height = \"3 m\"\nprofile = \"{profile}\"\n\
                     {parameter}"
                ),
            )
            + "\n[uncertainty]\n\"environment.wind.direction\" = \"normal(270 deg, 10 deg)\"\n\
               \"launcher.elevation\" = \"uniform(40, 50)\"\n";
        let loaded = parse(&launch, "launch.toml").unwrap_or_else(|e| panic!("{e}"));
        let text = resolved_toml(&loaded);
        for line in [
            "[launcher]",
            "elevation = \"0.7853981633974483 rad\"  # 45°, above the horizon",
            "rail_length = 0.5",
            "pad_height = 0.25",
            "[environment.wind]",
            "speed = 4.4704",
            "direction = \"4.71238898038469 rad\"",
            "reference_height = 3.0",
            line,
            "\"environment.wind.direction\" = \"normal(4.71238898038469 rad, \
             0.17453292519943295 rad)\"",
            "\"launcher.elevation\" = \"uniform(0.6981317007977318 rad, \
             0.8726646259971648 rad)\"",
        ] {
            assert!(text.contains(line), "`{line}` not in:\n{text}");
        }
        assert!(!text.contains("tube_length"), "{text}");
        all.push(loaded);
    }
    for loaded in all {
        let text = resolved_toml(&loaded);
        let again = parse(&text, "resolved.toml").unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(again, loaded, "{text}");
        assert_eq!(resolved_toml(&again), text);
        assert!(!text.contains("gauge_pressure") && !text.contains("diameter"));
        // Every switch once in [simulation.mends], and C_d and L_n in every stage
        // (`discharge_coefficient` is both a switch and a stage key).
        for name in Mends::NAMES {
            let switch = |on| text.matches(&format!("\n{name} = {on}\n")).count();
            assert_eq!(switch(true) + switch(false), 1, "{name}\n{text}");
        }
        let stages = loaded.rocket.stages().len();
        let numbers = |key: &str| {
            text.lines()
                .filter_map(|l| l.strip_prefix(key))
                .filter(|v| v.starts_with(|c: char| c.is_ascii_digit()))
                .count()
        };
        assert_eq!(numbers("discharge_coefficient = "), stages, "{text}");
        assert_eq!(numbers("neck_length = "), stages, "{text}");
    }
    let text = resolved_toml(&builtin_table1());
    for line in [
        "name = \"Chang & Weng, Table 1\"",
        "temperature = 298.15",
        "heat_capacity_ratio = 1.4",
        "max_steps = 10000000",
        "model = \"chang-weng\"",
        "integrator = \"euler\"",
        "pressure = 810400.0",
        "nozzle_area = 1.2e-5",
        "[check_valve]",
        "pressure_difference = 379968.75",
        "gas_constant = 287.05",
        "# output_interval not set",
        "# polytropic_exponent not set",
        "quasi_steady_time = 0.0003",
        "[simulation.mends]",
        "no_jet_pressure_thrust = true",
        "discharge_coefficient = 1.0",
        // Stage 1's default neck: StageSpec::default_neck_length of its areas.
        "neck_length = 0.02998103320747257",
    ] {
        assert!(text.contains(line), "`{line}` not in:\n{text}");
    }
    for line in [
        // Not set: the model's default, said so (Table 1 flies the paper's model).
        format!(
            "# rtol not set: the model's default, {:?}",
            SimulationSettings::default_tolerance(ModelKind::ChangWeng)
        ),
        format!(
            "# atol not set: the model's default, {:?}",
            SimulationSettings::default_tolerance(ModelKind::ChangWeng)
        ),
    ] {
        assert!(text.contains(&line), "`{line}` not in:\n{text}");
    }
    let three = resolved_toml(&load(&example("three-stage.toml")).unwrap());
    assert_eq!(three.matches("[[check_valve]]").count(), 2);
    assert_eq!(three.matches("[[stage]]").count(), 3);
}

#[test]
fn syntax_errors_keep_toml_line_and_column() {
    let text = TABLE1_TOML.replace("[environment]", "[environment");
    let line = text[..text.find("[environment").unwrap()].lines().count() + 1;
    let e = parse(&text, "broken.toml").unwrap_err();
    let shown = e.to_string();
    assert!(
        shown.starts_with(&format!("broken.toml:{line}:")),
        "{shown}"
    );
    assert!(shown.contains(&format!("line {line}, column")), "{shown}");
    assert!(shown.contains("[environment"), "{shown}");
    assert_eq!(e.position.map(|p| p.line), Some(line));
    assert!(e.key.is_none());
    let e = parse("a = 1\na = 2\n", "dup.toml").unwrap_err();
    assert!(
        e.to_string().contains("dup.toml") && e.to_string().contains("line 2"),
        "{e}"
    );
}

#[test]
fn load_names_the_missing_file() {
    let e = load(Path::new("/no/such/rocket.toml")).unwrap_err();
    assert_eq!(e.file, "/no/such/rocket.toml");
    assert!(
        e.to_string()
            .starts_with("/no/such/rocket.toml: cannot read"),
        "{e}"
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mine.toml");
    std::fs::write(
        &path,
        TABLE1_TOML.replace("name = \"Chang & Weng, Table 1\"\n", ""),
    )
    .unwrap();
    assert_eq!(load(&path).unwrap().rocket.name(), "mine");
    std::fs::write(&path, [0xff, 0xfe, 0x00]).unwrap();
    assert!(load(&path).unwrap_err().to_string().contains("mine.toml"));
}

#[test]
fn no_input_panics() {
    // Every prefix of a valid file, and the file with each line dropped or doubled.
    let text = TABLE1_TOML;
    let refined = std::fs::read_to_string(example("chang-weng-table1-refined.toml")).unwrap();
    let lines: Vec<&str> = refined.lines().collect();
    for i in 0..lines.len() {
        let mut dropped = lines.clone();
        dropped.remove(i);
        let _ = parse(&dropped.join("\n"), "dropped.toml");
    }
    for (i, _) in text.char_indices() {
        let _ = parse(&text[..i], "cut.toml");
    }
    let lines: Vec<&str> = text.lines().collect();
    for i in 0..lines.len() {
        let mut dropped = lines.clone();
        dropped.remove(i);
        let _ = parse(&dropped.join("\n"), "dropped.toml");
        let mut doubled = lines.clone();
        doubled.insert(i, lines[i]);
        let _ = parse(&doubled.join("\n"), "doubled.toml");
    }
    for value in [
        "inf",
        "-inf",
        "nan",
        "1e308",
        "-1e308",
        "0",
        "-0.0",
        "\"\"",
        "\"1e999 Pa\"",
        "9223372036854775807",
        "-9223372036854775808",
        "\"-\"",
        "\"1 °\"",
        "\"ü\"",
        "[]",
        "{}",
        "true",
        "1979-05-27T07:32:00Z",
    ] {
        for key in ["dry_mass", "pressure", "inner_area", "drag_coefficient"] {
            let t = text.replacen(&format!("{key} = "), &format!("{key} = {value} #"), 1);
            let _ = parse(&t, "odd.toml");
        }
        for key in [
            "dt",
            "t_max",
            "temperature",
            "pressure_difference",
            "name",
            "model",
        ] {
            let t = text.replacen(&format!("{key} = "), &format!("{key} = {value} #"), 1);
            let _ = parse(&t, "odd.toml");
        }
        let t = format!("[simulation]\nmax_steps = {value}\n");
        let _ = parse(&t, "odd.toml");
        for key in [
            "gas_constant",
            "quasi_steady_time",
            "air_mass",
            "exact_separation",
            "discharge_coefficient",
            "neck_length",
        ] {
            let t = refined.replace(&format!("{key} = "), &format!("{key} = {value} #"));
            let _ = parse(&t, "odd.toml");
        }
        for key in ["rtol", "atol", "output_interval", "polytropic_exponent"] {
            let t = refined.replace(&format!("# {key} = "), &format!("{key} = {value} #"));
            let _ = parse(&t, "odd.toml");
        }
        let t = format!("[simulation]\nmends = {value}\n");
        let _ = parse(&t, "odd.toml");
        let t = format!("[simulation.mends]\nair_mass = {value}\n");
        let _ = parse(&t, "odd.toml");
    }
}

#[test]
fn json_rocket_is_the_toml_rocket() {
    let toml_rocket = builtin_table1();
    let table: toml::Table = toml::from_str(TABLE1_TOML).unwrap();
    let json = serde_json::to_value(&table).unwrap();
    let from_json = parse_json(&json, "request").unwrap();
    assert_eq!(from_json, toml_rocket);
}

#[test]
fn json_errors_name_the_key() {
    let mut json: serde_json::Value =
        serde_json::to_value(toml::from_str::<toml::Table>(TABLE1_TOML).unwrap()).unwrap();
    json["stage"][1]["pressure"] = serde_json::json!("90 L");
    let e = parse_json(&json, "request").unwrap_err();
    assert_eq!(e.key.as_deref(), Some("stage.2.pressure"), "{e}");
    assert!(e.position.is_none());
    json["stage"][1]["pressure"] = serde_json::Value::Null;
    let e = parse_json(&json, "request").unwrap_err();
    assert_eq!(e.key.as_deref(), Some("stage.2.pressure"), "{e}");
    let e = parse_json(&serde_json::json!([1, 2]), "request").unwrap_err();
    assert!(e.message.contains("JSON object"), "{e}");
}

/// The i-th uncertain input draws the i-th number of a sample's stream, so the inputs
/// are kept in the order of their paths: a table written in another order, or the same
/// rocket as JSON (whose keys come sorted), must give the same Monte Carlo.
#[test]
fn uncertainty_order_does_not_depend_on_the_file() {
    let with =
        |table: &str| TABLE1_TOML.replace("[check_valve]", &format!("{table}\n\n[check_valve]"));
    let a = parse(
        &with("[uncertainty]\n\"stage.2.dry_mass\" = \"normal(nominal, 1 g)\"\n\"stage.1.dry_mass\" = \"normal(nominal, 2 g)\""),
        "a.toml",
    )
    .unwrap();
    let b = parse(
        &with("[uncertainty]\n\"stage.1.dry_mass\" = \"normal(nominal, 2 g)\"\n\"stage.2.dry_mass\" = \"normal(nominal, 1 g)\""),
        "b.toml",
    )
    .unwrap();
    assert_eq!(a.uncertainty.len(), 2);
    assert_eq!(a.uncertainty, b.uncertainty);
    let table: toml::Table = toml::from_str(&resolved_toml(&a)).unwrap();
    let json = parse_json(&serde_json::to_value(&table).unwrap(), "request").unwrap();
    assert_eq!(json, a);
}

#[test]
fn uncertainty_tables_read_paths_and_distributions_in_the_files_units() {
    use hydrostage::studies::{Distribution, ParamPath, Variable};
    let loaded = load(&example("chang-weng-table1-uncertainty.toml")).unwrap();
    // The same rocket as Table 1; the table adds only the inputs' spreads.
    let plain = builtin_table1();
    assert_eq!(loaded.rocket, plain.rocket);
    assert!(plain.uncertainty.is_empty());
    let find = |path: &str| {
        let v = Variable::Param(ParamPath::parse(path).unwrap());
        loaded
            .uncertainty
            .iter()
            .find(|u| u.variable == v)
            .unwrap_or_else(|| panic!("no {path}"))
            .distribution
    };
    // `nominal` is the rocket's value; 2 psi = 2 × 6894.757293168 Pa exactly.
    assert_eq!(
        find("stage.*.pressure"),
        Distribution::Normal {
            mean: 810_400.0,
            sd: 2.0 * units::PSI
        }
    );
    assert_eq!(
        find("stage.1.water_volume"),
        Distribution::Normal {
            mean: 0.0006,
            sd: 8.0 * 1e-6
        }
    );
    assert!(matches!(
        find("check_valve.pressure_difference"),
        Distribution::TruncatedNormal { mean, .. } if mean == 379_968.75
    ));
    let with =
        |table: &str| TABLE1_TOML.replace("[check_valve]", &format!("{table}\n\n[check_valve]"));
    for (table, key, needle) in [
        (
            "[uncertainty]\n\"stage.1.water\" = \"normal(1, 1)\"",
            "uncertainty.\"stage.1.water\"",
            "not a stage field",
        ),
        (
            "[uncertainty]\n\"stage.3.dry_mass\" = \"normal(1, 1)\"",
            "uncertainty.\"stage.3.dry_mass\"",
            "the rocket has 2",
        ),
        (
            "[uncertainty]\n\"stage.1.dry_mass\" = 0.195",
            "uncertainty.\"stage.1.dry_mass\"",
            "expected a string",
        ),
        (
            "[uncertainty]\n\"stage.1.dry_mass\" = \"normal(195 g, 2 mL)\"",
            "uncertainty.\"stage.1.dry_mass\"",
            "`mL` is a unit of volume",
        ),
        (
            "[uncertainty]\n\"stage.*.dry_mass\" = \"normal(nominal, 1 g)\"",
            "uncertainty.\"stage.*.dry_mass\"",
            "differ",
        ),
        (
            "[uncertainty]\n\"launcher.tube_length\" = \"normal(30 cm, 1 cm)\"",
            "uncertainty.\"launcher.tube_length\"",
            "the rocket has no launch tube: add a [launcher] table",
        ),
        (
            "[uncertainty]\n\"stage.2.parachute.area\" = \"normal(0.1, 0.01)\"",
            "uncertainty.\"stage.2.parachute.area\"",
            "stage 2 has no parachute",
        ),
    ] {
        let e = parse(&with(table), "u.toml").unwrap_err();
        assert_eq!(e.key.as_deref(), Some(key), "{e}");
        assert!(e.to_string().contains(needle), "{needle}: {e}");
        assert!(e.position.is_some(), "{e}");
    }
}

#[test]
fn uncertainty_tables_take_the_tube_and_parachute_paths_in_their_units() {
    use hydrostage::studies::{Distribution, ParamPath, Variable};
    let text = TABLE1_TOML
        .replace(
            "[check_valve]",
            "[launcher]\ntube_outer_diameter = \"15 mm\"\ntube_length = \"30 cm\"\n\n\
             [uncertainty]\n\"launcher.tube_length\" = \"normal(nominal, 5 mm)\"\n\
             \"stage.1.parachute.delay\" = \"uniform(200 ms, 0.4 s)\"\n\
             \"stage.1.parachute.max_deploy_speed\" = \"normal(72 km/h, 1 m/s)\"\n\n[check_valve]",
        )
        .replacen(
            "drag_coefficient = 0.55\n",
            "drag_coefficient = 0.55\n[stage.parachute]\ndrag_coefficient = 1.5\n\
             diameter = \"35 cm\"\nmax_deploy_speed = \"20 m/s\"\n",
            1,
        );
    let loaded = parse(&text, "u.toml").unwrap_or_else(|e| panic!("{e}"));
    let find = |path: &str| {
        let v = Variable::Param(ParamPath::parse(path).unwrap());
        loaded
            .uncertainty
            .iter()
            .find(|u| u.variable == v)
            .unwrap_or_else(|| panic!("no {path}"))
            .distribution
    };
    assert_eq!(
        find("launcher.tube_length"),
        Distribution::Normal {
            mean: 0.3,
            sd: 5.0 * 1e-3
        }
    );
    assert_eq!(
        find("stage.1.parachute.delay"),
        Distribution::Uniform {
            lo: 200.0 * 1e-3,
            hi: 0.4
        }
    );
    assert!(matches!(
        find("stage.1.parachute.max_deploy_speed"),
        Distribution::Normal { mean, sd } if (mean - 20.0).abs() < 1e-12 && sd == 1.0
    ));
    // What `hydrostage check` writes reads back to the same rocket and table.
    assert_eq!(parse(&resolved_toml(&loaded), "r.toml").unwrap(), loaded);
}

/// A key or value megabytes long is named in the error, cut to a readable length with the
/// count of what was left out.
#[test]
fn huge_keys_and_values_are_cut_in_errors() {
    let long = "x".repeat(1_000_000);
    for text in [
        format!("[[stage]]\n{long} = 1\n"),
        format!("[[stage]]\ndry_mass = \"{long} g\"\nbottle_volume = \"2 L\"\n"),
    ] {
        let e = parse(&text, "big.toml").unwrap_err().to_string();
        assert!(e.len() < 2_000, "{} bytes: {}", e.len(), &e[..200]);
        assert!(e.contains("characters left out"), "{e}");
    }
}
