//! The resolver through [`parse`]: defaults, and errors that name the key, the value and
//! what is accepted, whichever part of the file they are in. The stages and check valves
//! are in [`stages`], the launch tube and the parachutes in [`launcher`], the pad's launch
//! keys and the wind in [`launch`], the environment and simulation settings in
//! [`simulation`].

mod launch;
mod launcher;
mod simulation;
mod stages;

use hydrostage::{Environment, SimulationSettings, StageSpec};

use crate::{parse, LoadedRocket, RocketFileError};

/// A valid single-stage file in plain SI.
const ONE: &str = "[[stage]]\n\
    dry_mass = 0.1\n\
    bottle_volume = 0.002\n\
    water_volume = 0.0007\n\
    pressure = 500000\n\
    inner_area = 0.008\n\
    outer_area = 0.0082\n\
    nozzle_area = 0.00036\n\
    drag_coefficient = 0.5\n";

/// A valid two-stage file in plain SI.
fn two() -> String {
    format!(
        "{ONE}{}[check_valve]\npressure_difference = 200000\n",
        ONE.replace("0.008\n", "0.0081\n")
    )
}

fn ok(text: &str) -> LoadedRocket {
    parse(text, "dir/t.toml").unwrap_or_else(|e| panic!("{e}"))
}

fn stage1(text: &str) -> StageSpec {
    ok(text).rocket.stages()[0].spec().clone()
}

/// Asserts that `text` fails on `key` and that the message names the file, the key and
/// every one of `needles`.
fn fails(text: &str, key: &str, needles: &[&str]) -> RocketFileError {
    let e = parse(text, "dir/t.toml").expect_err(key);
    let shown = e.to_string();
    assert_eq!(e.key.as_deref(), Some(key), "{shown}");
    assert!(shown.starts_with("dir/t.toml"), "{shown}");
    assert!(shown.contains(key), "{shown}");
    for n in needles {
        assert!(shown.contains(n), "`{n}` not in: {shown}");
    }
    e
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs()
}

#[test]
fn defaults_fill_every_missing_section_and_key() {
    let l = ok(ONE);
    assert_eq!(l.environment, Environment::default());
    assert_eq!(l.settings, SimulationSettings::default());
    assert_eq!(l.rocket.name(), "t");
    assert_eq!(l.rocket.stages()[0].name(), "stage 1");
    assert!(l.rocket.valves().is_empty());
    let l = ok(&format!("[environment]\n[simulation]\n{}", two()));
    assert_eq!(l.environment, Environment::default());
    assert_eq!(l.settings, SimulationSettings::default());
    assert_eq!(l.rocket.stages()[1].name(), "stage 2");
    let spec = l.rocket.stages()[1].spec();
    assert_eq!(spec.discharge_coefficient, 1.0);
    assert_eq!(
        spec.neck_length,
        StageSpec::default_neck_length(spec.inner_area, spec.nozzle_area)
    );
    assert_eq!(parse(ONE, "").unwrap().rocket.name(), "rocket");
    assert_eq!(parse(ONE, "-").unwrap().rocket.name(), "rocket");
    assert_eq!(
        parse(&format!("name = \"Mine\"\n{ONE}"), "x.toml")
            .unwrap()
            .rocket
            .name(),
        "Mine"
    );
}

#[test]
fn wrong_units_and_types_are_named_with_what_is_accepted() {
    let e = fails(
        &ONE.replace("dry_mass = 0.1", "dry_mass = \"3 L\""),
        "stage.1.dry_mass",
        &["\"3 L\"", "unit of volume", "kg, g"],
    );
    assert_eq!(e.position.map(|p| (p.line, p.column)), Some((2, 12)));
    fails(
        &ONE.replace("dry_mass = 0.1", "dry_mass = \"3 stone\""),
        "stage.1.dry_mass",
        &["unknown unit `stone`", "kg, g"],
    );
    fails(
        &ONE.replace("dry_mass = 0.1", "dry_mass = true"),
        "stage.1.dry_mass",
        &["a boolean", "kg, g"],
    );
    fails(
        &ONE.replace("drag_coefficient = 0.5", "drag_coefficient = \"0.5 Pa\""),
        "stage.1.drag_coefficient",
        &["unit of pressure", "without a unit"],
    );
    fails(
        &ONE.replace("nozzle_area = 0.00036", "nozzle_diameter = \"21.6 mm2\""),
        "stage.1.nozzle_diameter",
        &["unit of area", "mm"],
    );
    fails(
        &ONE.replace("water_volume = 0.0007", "water_volume = [1, 2]"),
        "stage.1.water_volume",
        &["an array", "mL"],
    );
    fails(
        &format!("[environment]\ntemperature = \"25 F\"\n{ONE}"),
        "environment.temperature",
        &["unknown unit `F`", "K, C"],
    );
    fails(
        &format!("[environment]\ngravity = {{ x = 1 }}\n{ONE}"),
        "environment.gravity",
        &["a table", "m/s2"],
    );
    fails(
        &format!("[simulation]\ndt = \"5 mm\"\n{ONE}"),
        "simulation.dt",
        &["unit of length", "s, ms"],
    );
    fails(
        &format!("[simulation]\nmax_steps = \"many\"\n{ONE}"),
        "simulation.max_steps",
        &["whole number"],
    );
    fails(
        &format!("[simulation]\nmax_steps = -5\n{ONE}"),
        "simulation.max_steps",
        &["whole number"],
    );
    fails(&format!("name = 3\n{ONE}"), "name", &["a string"]);
    fails(
        &ONE.replace("[[stage]]\n", "[[stage]]\nname = false\n"),
        "stage.1.name",
        &["a string"],
    );
    fails(
        &two().replace(
            "pressure_difference = 200000",
            "pressure_difference = \"2 L\"",
        ),
        "check_valve.pressure_difference",
        &["unit of volume", "psi"],
    );
}

#[test]
fn bad_optional_values_name_their_key() {
    let sim = |body: &str| format!("[simulation]\n{body}\n{ONE}");
    let stage = |body: &str| ONE.replace("[[stage]]\n", &format!("[[stage]]\n{body}\n"));
    // Wrong units and types.
    fails(
        &sim("rtol = \"1e-6 s\""),
        "simulation.rtol",
        &["unit of time", "without a unit"],
    );
    fails(&sim("atol = true"), "simulation.atol", &["a boolean"]);
    fails(
        &sim("output_interval = \"5 mm\""),
        "simulation.output_interval",
        &["unit of length", "s, ms"],
    );
    fails(
        &sim("polytropic_exponent = \"1.2 K\""),
        "simulation.polytropic_exponent",
        &["unit of temperature", "without a unit"],
    );
    fails(
        &sim("quasi_steady_time = \"soon\""),
        "simulation.quasi_steady_time",
        &["does not start with a number", "s, ms"],
    );
    fails(
        &stage("discharge_coefficient = \"0.9 m\""),
        "stage.1.discharge_coefficient",
        &["unit of length", "without a unit"],
    );
    fails(
        &stage("neck_length = \"3 L\""),
        "stage.1.neck_length",
        &["unit of volume", "m, cm, mm"],
    );
    fails(
        &format!("[environment]\ngas_constant = \"287 Pa\"\n{ONE}"),
        "environment.gas_constant",
        &["unit of pressure", "J/(kg K)"],
    );
    // Out of range: the library's rules, pointed at the key.
    fails(
        &sim("rtol = 0.5"),
        "simulation.rtol",
        &["0.5", "1e-14 to 1e-2"],
    );
    fails(&sim("atol = 0"), "simulation.atol", &["1e-14 to 1e-2"]);
    let e = fails(
        &sim("output_interval = \"0 ms\""),
        "simulation.output_interval",
        &["> 0"],
    );
    assert_eq!(e.position.map(|p| p.line), Some(2));
    fails(
        &sim("polytropic_exponent = 0.9"),
        "simulation.polytropic_exponent",
        &["0.9", "isothermal"],
    );
    fails(
        &sim("quasi_steady_time = -1"),
        "simulation.quasi_steady_time",
        &["-1", ">= 0"],
    );
    fails(
        &stage("discharge_coefficient = 1.5"),
        "stage.1.discharge_coefficient",
        &["1.5", "<= 1"],
    );
    fails(
        &stage("discharge_coefficient = 0"),
        "stage.1.discharge_coefficient",
        &["> 0"],
    );
    let e = fails(
        &stage("neck_length = \"-1 mm\""),
        "stage.1.neck_length",
        &["-0.001", "from 0 to 1 m"],
    );
    assert_eq!(e.position.map(|p| p.line), Some(2));
    fails(
        &format!("[environment]\ngas_constant = -287\n{ONE}"),
        "environment.gas_constant",
        &["-287", "from 100 to 5000 J/(kg K)"],
    );
    // n may not exceed k: checked against the file's own k.
    let e = fails(
        &format!(
            "[environment]\nheat_capacity_ratio = 1.3\n{}",
            sim("polytropic_exponent = 1.35")
        ),
        "simulation.polytropic_exponent",
        &["1.35", "environment.heat_capacity_ratio = 1.3"],
    );
    assert_eq!(e.position.map(|p| p.line), Some(4));
    let l = ok(&format!(
        "[environment]\nheat_capacity_ratio = 1.66\n{}",
        sim("polytropic_exponent = 1.6")
    ));
    assert_eq!(l.settings.polytropic_exponent, Some(1.6));
}

#[test]
fn library_rejections_keep_the_field_value_and_range() {
    let e = fails(
        &format!("{ONE}{}", two().split_at(ONE.len()).1).replace(
            "nozzle_area = 0.00036\ndrag_coefficient = 0.5\n[check",
            "nozzle_area = 0.01\ndrag_coefficient = 0.5\n[check",
        ),
        "stage.2.nozzle_area",
        &["0.01", "less than inner_area"],
    );
    assert!(e.position.is_some());
    let e = fails(
        &ONE.replace("nozzle_area = 0.00036", "nozzle_diameter = \"200 mm\""),
        "stage.1.nozzle_area",
        &[
            "stage.1.nozzle_diameter",
            "π d²/4",
            "0.0314159265359",
            "less than inner_area",
        ],
    );
    assert_eq!(e.position.map(|p| p.line), Some(8));
    fails(
        &ONE.replace("water_volume = 0.0007", "water_volume = \"3 L\""),
        "stage.1.water_volume",
        &["0.003", "less than bottle_volume"],
    );
    fails(
        &format!("[environment]\ntemperature = \"-300 C\"\n{ONE}"),
        "environment.temperature",
        &["-26.85", "from 220 to 400 K"],
    );
    fails(
        &format!("[environment]\nheat_capacity_ratio = 2\n{ONE}"),
        "environment.heat_capacity_ratio",
        &["5/3"],
    );
    fails(
        &format!("[simulation]\ndt = 2\n{ONE}"),
        "simulation.dt",
        &["the value 2 ", "<= 0.01 s"],
    );
    fails(
        &format!("[simulation]\nmax_steps = 0\n{ONE}"),
        "simulation.max_steps",
        &["at least 1"],
    );
    fails(
        &two().replace("pressure_difference = 200000", "pressure_difference = -1"),
        "check_valve.pressure_difference",
        &["-1", "from 0 to 1e7 Pa"],
    );
    // The upper stage cannot hold less than the lower one.
    let text = two();
    let at = text.rfind("pressure = 500000").unwrap();
    let text = format!("{}pressure = 400000{}", &text[..at], &text[at + 17..]);
    fails(&text, "stage.2.pressure", &["400000", "stage 1 below it"]);
}

#[test]
fn unknown_keys_and_bad_shapes_are_named() {
    fails(
        &format!("{ONE}colour = \"red\"\n"),
        "stage.1.colour",
        &["unknown key `colour`", "drag_coefficient"],
    );
    let e = fails(
        &format!("{}colour = \"red\"\n", two()),
        "check_valve.colour",
        &["unknown key `colour`", "pressure_difference"],
    );
    assert_eq!(e.position.map(|p| p.line), Some(21));
    let text = two().replacen(
        "drag_coefficient = 0.5\n",
        "drag_coefficient = 0.5\ncd = 1\n",
        2,
    );
    let text = text.replacen("cd = 1\n", "", 1);
    fails(&text, "stage.2.cd", &["unknown key `cd`"]);
    fails(
        &format!("stages = 2\n{ONE}"),
        "stages",
        &["unknown key `stages`", "`stage`", "`check_valve`"],
    );
    fails(
        &format!("[environment]\npressure = 1\n{ONE}"),
        "environment.pressure",
        &["unknown key `pressure`", "ambient_pressure"],
    );
    fails(
        &format!("[simulation]\nsteps = 1\n{ONE}"),
        "simulation.steps",
        &["unknown key `steps`", "max_steps"],
    );
    fails(
        &format!("environment = 3\n{ONE}"),
        "environment",
        &["a table"],
    );
    fails(
        &ONE.replace("[[stage]]", "[stage]"),
        "stage",
        &["[[stage]]", "double brackets"],
    );
    fails("stage = 3\n", "stage", &["array of tables"]);
}
