//! `[launcher]` and each stage's `[stage.parachute]`: every key, its units and defaults,
//! and every rule's error naming its key.

use std::f64::consts::PI;

use hydrostage::{Deploy, ParachuteSpec};

use super::{close, fails, ok, two, ONE};

/// ONE (a 2 L-class stage: nozzle 3.6 cm², 1.3 L of gas at the charge) on a tube.
fn tube(keys: &str) -> String {
    format!("{ONE}[launcher]\n{keys}")
}

/// ONE with a parachute of these keys.
fn chute(keys: &str) -> String {
    format!("{ONE}[stage.parachute]\n{keys}")
}

/// The parachute's spec of stage `n` (from 1) of `text`.
fn spec(text: &str, n: usize) -> ParachuteSpec {
    *ok(text).rocket.stages()[n - 1]
        .parachute()
        .unwrap_or_else(|| panic!("stage {n} has no parachute"))
        .spec()
}

#[test]
fn no_launcher_table_is_a_bare_pad_and_no_parachute_table_is_none() {
    let l = ok(ONE);
    assert!(l.rocket.launcher().is_bare());
    assert!(l.rocket.stages()[0].parachute().is_none());
}

#[test]
fn the_tube_reads_diameter_or_area_length_and_gas_volume() {
    let l = ok(&tube(
        "tube_outer_diameter = \"15 mm\"\ntube_length = \"30 cm\"\n",
    ));
    let t = l.rocket.launcher().tube.unwrap();
    assert!(close(t.outer_area(), PI * 0.015 * 0.015 / 4.0));
    assert_eq!(t.length(), 0.3);
    assert_eq!(t.gas_volume(), 0.0, "the default");
    let l = ok(&tube(
        "tube_outer_area = \"1.77 cm^2\"\ntube_length = 0.25\ngas_volume = \"20 mL\"\n",
    ));
    let t = l.rocket.launcher().tube.unwrap();
    assert_eq!(t.outer_area(), 1.77 * 1e-4);
    assert_eq!(t.length(), 0.25);
    assert_eq!(t.gas_volume(), 20.0 * 1e-6);
    // Length 0: a tube that takes no part in the flight.
    let l = ok(&tube("tube_outer_area = 1e-4\ntube_length = 0\n"));
    assert!(l.rocket.launcher().active_tube().is_none());
}

#[test]
fn every_tube_rule_names_its_key() {
    fails(
        &tube("tube_outer_area = 1e-4\ntube_outer_diameter = \"1 cm\"\ntube_length = 0.3\n"),
        "launcher.tube_outer_area",
        &["launcher.tube_outer_diameter", "exactly one"],
    );
    fails(
        &tube("tube_length = 0.3\n"),
        "launcher.tube_outer_area",
        &["missing", "launcher.tube_outer_diameter", "mm"],
    );
    fails(
        &tube("tube_outer_diameter = \"15 mm\"\n"),
        "launcher.tube_length",
        &["missing", "a length", "cm"],
    );
    fails(
        &tube("tube_outer_diameter = \"15 mm\"\ntube_length = \"30 psi\"\n"),
        "launcher.tube_length",
        &["unit of pressure", "mm"],
    );
    fails(
        &tube("tube_outer_diameter = 0\ntube_length = 0.3\n"),
        "launcher.tube_outer_diameter",
        &["diameter > 0"],
    );
    // Wider than the nozzle (3.6 cm², 21.4 mm across).
    fails(
        &tube("tube_outer_diameter = \"25 mm\"\ntube_length = 0.3\n"),
        "launcher.tube_outer_area",
        &[
            "from `launcher.tube_outer_diameter`",
            "nozzle_area",
            "0.00036",
        ],
    );
    // 1.3 L of gas over 1.77 cm² is 7.3 m of tube.
    fails(
        &tube("tube_outer_diameter = \"15 mm\"\ntube_length = \"8 m\"\n"),
        "launcher.tube_length",
        &["gas space", "0.0013"],
    );
    fails(
        &tube("tube_outer_diameter = \"15 mm\"\ntube_length = \"-30 cm\"\n"),
        "launcher.tube_length",
        &["-0.3", "from 0 to 10 m"],
    );
    fails(
        &tube("tube_outer_diameter = \"15 mm\"\ntube_length = 0.3\ngas_volume = \"-1 mL\"\n"),
        "launcher.gas_volume",
        &["-0.000001", "from 0 to 1 m³"],
    );
    fails(
        &tube("tube_outer_diameter = \"15 mm\"\ntube_length = 0.3\ngas_volume = true\n"),
        "launcher.gas_volume",
        &["a boolean", "mL"],
    );
    fails(
        &tube("tube_outer_diameter = \"15 mm\"\ntube_length = 0.3\nbore = 1\n"),
        "launcher.bore",
        &["unknown key `bore`", "tube_outer_diameter"],
    );
}

#[test]
fn a_parachute_reads_every_key_with_its_units_and_defaults() {
    let p = spec(&chute("drag_coefficient = 1.5\ndiameter = \"45 cm\"\n"), 1);
    assert_eq!(p.drag_coefficient, 1.5);
    assert!(close(p.area, PI * 0.45 * 0.45 / 4.0));
    assert_eq!(p.deploy, Deploy::Apogee, "the default");
    assert_eq!(p.delay, ParachuteSpec::DEFAULT_DELAY);
    assert_eq!(p.inflation_time, ParachuteSpec::DEFAULT_INFLATION_TIME);
    assert_eq!(p.max_deploy_speed, None);
    let p = spec(
        &chute(
            "drag_coefficient = 0.8\narea = \"0.16 m^2\"\ndeploy = \"time\"\ntime = \"2.5 s\"\n\
             delay = \"500 ms\"\ninflation_time = 0.3\nmax_deploy_speed = \"72 km/h\"\n",
        ),
        1,
    );
    assert_eq!(p.area, 0.16);
    assert_eq!(p.deploy, Deploy::Time { time_s: 2.5 });
    assert_eq!(p.delay, 500.0 * 1e-3);
    assert_eq!(p.inflation_time, 0.3);
    assert!((p.max_deploy_speed.unwrap() - 20.0).abs() < 1e-12);
    let p = spec(
        &chute("drag_coefficient = 1.5\narea = 0.1\ndeploy = \"height\"\nheight = \"20 m\"\n"),
        1,
    );
    assert_eq!(p.deploy, Deploy::Height { height_m: 20.0 });
    let p = spec(
        &chute("drag_coefficient = 1.5\narea = 0.1\ndeploy = \"separation\"\n"),
        1,
    );
    assert_eq!(p.deploy, Deploy::Separation);
    // A sub-table belongs to the [[stage]] above it: here the second.
    let text = format!(
        "{ONE}{}[stage.parachute]\ndrag_coefficient = 1.5\narea = 0.1\n\
         [check_valve]\npressure_difference = 200000\n",
        ONE.replace("0.008\n", "0.0081\n")
    );
    let l = ok(&text);
    assert!(l.rocket.stages()[0].parachute().is_none());
    assert_eq!(spec(&text, 2).area, 0.1);
    // Apart from it, the rocket is the one without.
    assert_eq!(
        l.rocket.stages()[1].spec(),
        ok(&two()).rocket.stages()[1].spec()
    );
    fails(
        &text.replace("area = 0.1", "area = -0.1"),
        "stage.2.parachute.area",
        &["-0.1"],
    );
}

#[test]
fn every_parachute_rule_names_its_key() {
    let base = "drag_coefficient = 1.5\narea = 0.1\n";
    fails(
        &chute("drag_coefficient = 1.5\narea = 0.1\ndiameter = 0.3\n"),
        "stage.1.parachute.area",
        &["stage.1.parachute.diameter", "exactly one"],
    );
    fails(
        &chute("drag_coefficient = 1.5\n"),
        "stage.1.parachute.area",
        &["missing", "stage.1.parachute.diameter"],
    );
    fails(
        &chute("area = 0.1\n"),
        "stage.1.parachute.drag_coefficient",
        &["missing", "plain number"],
    );
    fails(
        &chute(&format!("{base}deploy = \"landing\"\n")),
        "stage.1.parachute.deploy",
        &[
            "unknown value \"landing\"",
            "\"apogee\", \"separation\", \"time\", \"height\"",
        ],
    );
    fails(
        &chute(&format!("{base}deploy = 3\n")),
        "stage.1.parachute.deploy",
        &["got the integer 3", "\"apogee\""],
    );
    fails(
        &chute(&format!("{base}deploy = \"time\"\n")),
        "stage.1.parachute.time",
        &["missing", "deploy = \"time\"", "after lift-off", "ms"],
    );
    fails(
        &chute(&format!("{base}deploy = \"height\"\n")),
        "stage.1.parachute.height",
        &["missing", "deploy = \"height\"", "on the way down"],
    );
    fails(
        &chute(&format!("{base}time = \"2 s\"\n")),
        "stage.1.parachute.time",
        &["only for deploy = \"time\"", "deploys at \"apogee\""],
    );
    fails(
        &chute(&format!("{base}deploy = \"time\"\ntime = 2\nheight = 20\n")),
        "stage.1.parachute.height",
        &["only for deploy = \"height\"", "deploys at \"time\""],
    );
    fails(
        &chute(&format!("{base}deploy = \"height\"\nheight = \"20 s\"\n")),
        "stage.1.parachute.height",
        &["unit of time", "cm"],
    );
    fails(
        &chute("drag_coefficient = 0\narea = 0.1\n"),
        "stage.1.parachute.drag_coefficient",
        &["> 0"],
    );
    fails(
        &chute("drag_coefficient = 1.5\narea = \"0 m2\"\n"),
        "stage.1.parachute.area",
        &["out of range", "canopy"],
    );
    fails(
        &chute("drag_coefficient = 1.5\ndiameter = \"-45 cm\"\n"),
        "stage.1.parachute.diameter",
        &["diameter > 0"],
    );
    fails(
        &chute(&format!("{base}deploy = \"time\"\ntime = \"-1 s\"\n")),
        "stage.1.parachute.time",
        &["-1", "from 0 to"],
    );
    fails(
        &chute(&format!("{base}deploy = \"height\"\nheight = -5\n")),
        "stage.1.parachute.height",
        &["-5", "from 0 to"],
    );
    fails(
        &chute(&format!("{base}delay = \"-0.5 s\"\n")),
        "stage.1.parachute.delay",
        &["-0.5"],
    );
    fails(
        &chute(&format!("{base}inflation_time = \"1e5 s\"\n")),
        "stage.1.parachute.inflation_time",
        &["100000", "hours"],
    );
    fails(
        &chute(&format!("{base}max_deploy_speed = \"0 m/s\"\n")),
        "stage.1.parachute.max_deploy_speed",
        &["positive speed"],
    );
    fails(
        &chute(&format!("{base}max_deploy_speed = \"20 m/s2\"\n")),
        "stage.1.parachute.max_deploy_speed",
        &["unit of acceleration", "a speed", "km/h"],
    );
    fails(
        &chute(&format!("{base}size = 1\n")),
        "stage.1.parachute.size",
        &["unknown key `size`", "deploy"],
    );
    let e = fails(
        &format!("{ONE}parachute = 1\n"),
        "stage.1.parachute",
        &["[stage.parachute]"],
    );
    assert!(e.position.is_some());
}
