//! The `[[stage]]` tables and the check valves between them.

use std::f64::consts::PI;

use hydrostage::{Environment, StageSpec};

use super::{close, fails, ok, stage1, two, ONE};

#[test]
fn gauge_pressure_is_above_ambient_and_pressure_is_absolute() {
    let gauge = ONE.replace("pressure = 500000", "gauge_pressure = \"90 psi\"");
    assert!(close(
        stage1(&gauge).pressure,
        101_325.0 + 620_528.156_385_12
    ));
    let low_ambient = format!("[environment]\nambient_pressure = \"90 kPa\"\n{gauge}");
    assert!(close(
        stage1(&low_ambient).pressure,
        90_000.0 + 620_528.156_385_12
    ));
    let abs = ONE.replace("pressure = 500000", "pressure = \"8 atm\"");
    assert_eq!(stage1(&abs).pressure, 810_600.0);
    // Exactly ambient is allowed (an air-less stage that does nothing).
    let ambient = ONE.replace("pressure = 500000", "gauge_pressure = 0");
    assert_eq!(stage1(&ambient).pressure, 101_325.0);
}

#[test]
fn diameters_become_areas() {
    let text = ONE
        .replace("inner_area = 0.008", "inner_diameter = \"101.4 mm\"")
        .replace("outer_area = 0.0082", "outer_diameter = \"10.2 cm\"")
        .replace("nozzle_area = 0.00036", "nozzle_diameter = 0.0216");
    let s = stage1(&text);
    assert!(close(s.inner_area, PI * 0.1014 * 0.1014 / 4.0));
    assert!(close(s.outer_area, PI * 0.102 * 0.102 / 4.0));
    assert!(close(s.nozzle_area, PI * 0.0216 * 0.0216 / 4.0));
    assert!((s.nozzle_area - 3.664_353_671e-4).abs() < 1e-13);
}

#[test]
fn pairs_need_exactly_one_key() {
    let both = ONE.replace(
        "pressure = 500000",
        "pressure = 500000\ngauge_pressure = \"60 psi\"",
    );
    fails(
        &both,
        "stage.1.pressure",
        &["stage.1.gauge_pressure", "exactly one"],
    );
    let neither = ONE.replace("pressure = 500000\n", "");
    fails(
        &neither,
        "stage.1.pressure",
        &["stage.1.gauge_pressure", "missing", "psi"],
    );
    let both = ONE.replace(
        "nozzle_area = 0.00036",
        "nozzle_area = 1\nnozzle_diameter = 1",
    );
    fails(
        &both,
        "stage.1.nozzle_area",
        &["stage.1.nozzle_diameter", "exactly one"],
    );
    let neither = ONE.replace("inner_area = 0.008\n", "");
    fails(
        &neither,
        "stage.1.inner_area",
        &["stage.1.inner_diameter", "missing", "mm"],
    );
    let neither = ONE.replace("outer_area = 0.0082\n", "");
    fails(&neither, "stage.1.outer_area", &["stage.1.outer_diameter"]);
}

#[test]
fn missing_required_keys_are_named() {
    for key in [
        "dry_mass",
        "bottle_volume",
        "water_volume",
        "drag_coefficient",
    ] {
        let text: String = ONE
            .lines()
            .filter(|l| !l.starts_with(key))
            .map(|l| format!("{l}\n"))
            .collect();
        fails(&text, &format!("stage.1.{key}"), &["missing", "expected"]);
        let text = format!("{ONE}{text}[check_valve]\npressure_difference = 1\n");
        fails(&text, &format!("stage.2.{key}"), &["missing"]);
    }
    fails("", "stage", &["missing", "[[stage]]"]);
    fails("name = \"x\"\n[environment]\n", "stage", &["[[stage]]"]);
    let e = fails(
        &two().replace("pressure_difference = 200000\n", ""),
        "check_valve.pressure_difference",
        &["missing", "atm"],
    );
    assert!(e.position.is_none());
}

#[test]
fn optional_stage_and_environment_keys_take_units_and_defaults() {
    let s = stage1(ONE);
    assert_eq!(
        s.discharge_coefficient,
        StageSpec::DEFAULT_DISCHARGE_COEFFICIENT
    );
    assert_eq!(
        s.neck_length,
        StageSpec::default_neck_length(s.inner_area, s.nozzle_area)
    );
    let with = |extra: &str| ONE.replace("[[stage]]\n", &format!("[[stage]]\n{extra}\n"));
    let s = stage1(&with(
        "discharge_coefficient = 0.9\nneck_length = \"25 mm\"",
    ));
    assert_eq!(s.discharge_coefficient, 0.9);
    assert!(close(s.neck_length, 0.025));
    let s = stage1(&with("discharge_coefficient = 1\nneck_length = 0.03"));
    assert_eq!(s.discharge_coefficient, 1.0);
    assert_eq!(s.neck_length, 0.03);
    assert_eq!(stage1(&with("neck_length = \"2 cm\"")).neck_length, 0.02);
    // Each stage has its own.
    let l = ok(&two().replacen(
        "drag_coefficient = 0.5\n",
        "drag_coefficient = 0.5\ndischarge_coefficient = 0.8\n",
        1,
    ));
    assert_eq!(l.rocket.stages()[0].discharge_coefficient(), 0.8);
    assert_eq!(l.rocket.stages()[1].discharge_coefficient(), 1.0);

    assert_eq!(ok(ONE).environment.gas_constant, 287.05);
    for text in [
        "296.8",
        "\"296.8\"",
        "\"296.8 J/(kg K)\"",
        "\"296.8 J/kg/K\"",
    ] {
        let l = ok(&format!("[environment]\ngas_constant = {text}\n{ONE}"));
        assert_eq!(l.environment.gas_constant, 296.8, "{text}");
        assert_eq!(
            Environment {
                gas_constant: 287.05,
                ..l.environment
            },
            Environment::default()
        );
    }
}

#[test]
fn pressure_below_ambient_is_caught_here() {
    fails(
        &ONE.replace("pressure = 500000", "pressure = \"0.5 atm\""),
        "stage.1.pressure",
        &[
            "50662.5 Pa",
            "ambient_pressure = 101325 Pa",
            "gauge_pressure",
        ],
    );
    fails(
        &ONE.replace("pressure = 500000", "gauge_pressure = \"-1 psi\""),
        "stage.1.gauge_pressure",
        &[
            "-6894.75729317 Pa",
            "94430.2427068 Pa absolute",
            "gauge pressure >= 0",
        ],
    );
    fails(
        &format!("[environment]\nambient_pressure = \"6 bar\"\n{ONE}"),
        "stage.1.pressure",
        &["below environment.ambient_pressure = 600000 Pa"],
    );
    fails(
        &ONE.replace("pressure = 500000", "pressure = nan"),
        "stage.1.pressure",
        &["NaN"],
    );
    fails(
        &ONE.replace("inner_area = 0.008", "inner_diameter = -0.1"),
        "stage.1.inner_diameter",
        &["diameter > 0"],
    );
}

#[test]
fn check_valves_must_fit_the_stages() {
    fails(
        &format!("{ONE}[check_valve]\npressure_difference = 1\n"),
        "check_valve",
        &["single-stage", "no check valve"],
    );
    fails(
        &two().replace("[check_valve]\npressure_difference = 200000\n", ""),
        "check_valve",
        &["missing", "two-stage", "pressure_difference"],
    );
    let three = |valves: &str| format!("{ONE}{ONE}{ONE}{valves}");
    let l = ok(&three(
        "[[check_valve]]\npressure_difference = \"1 atm\"\n\
         [[check_valve]]\npressure_difference = \"2 atm\"\n",
    ));
    let dps: Vec<f64> = l
        .rocket
        .valves()
        .iter()
        .map(|v| v.pressure_difference())
        .collect();
    assert_eq!(dps, [101_325.0, 202_650.0]);
    assert_eq!(l.rocket.stages()[2].name(), "stage 3");
    fails(
        &three("[check_valve]\npressure_difference = 1\n"),
        "check_valve",
        &["3 stages need 2", "[[check_valve]]"],
    );
    fails(
        &three("[[check_valve]]\npressure_difference = 1\n"),
        "check_valve",
        &["found 1"],
    );
    fails(&three(""), "check_valve", &["missing", "3 stages need 2"]);
    fails(
        &three("[[check_valve]]\npressure_difference = 1\n[[check_valve]]\n"),
        "check_valve.2.pressure_difference",
        &["missing"],
    );
    fails(
        &three(
            "[[check_valve]]\npressure_difference = 1\n\
             [[check_valve]]\npressure_difference = -2\n",
        ),
        "check_valve.2.pressure_difference",
        &["-2", "from 0 to 1e7 Pa"],
    );
    // Two stages may use either form.
    let l = ok(&two().replace("[check_valve]", "[[check_valve]]"));
    assert_eq!(l.rocket.valves()[0].pressure_difference(), 200_000.0);
}
