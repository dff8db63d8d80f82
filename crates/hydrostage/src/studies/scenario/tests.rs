//! Tests of scenarios: paths read and set, the in-place setter against `with_all`, and
//! the errors.

use super::*;
use crate::studies::params::{EnvironmentField, StageField};
use crate::{Deploy, LaunchTube, LaunchTubeSpec, Launcher, Parachute, ParachuteSpec};

fn p(s: &str) -> ParamPath {
    ParamPath::parse(s).unwrap()
}

/// Table 1 on a 15 mm tube 0.3 m long, stage 1's parachute deploying at separation
/// (with a speed limit) and stage 2's at a time.
fn recovered() -> Scenario {
    let base = Scenario::table1();
    let spec = |deploy, max_deploy_speed| ParachuteSpec {
        drag_coefficient: 1.5,
        area: 0.07,
        deploy,
        delay: 0.3,
        inflation_time: ParachuteSpec::DEFAULT_INFLATION_TIME,
        max_deploy_speed,
    };
    let stages = base.rocket.stages();
    let chutes = [
        spec(Deploy::Separation, Some(20.0)),
        spec(Deploy::Time { time_s: 2.5 }, None),
    ];
    let stages = stages
        .iter()
        .zip(chutes)
        .map(|(s, c)| s.clone().with_parachute(Parachute::new(c).unwrap()))
        .collect();
    let tube = LaunchTube::new(LaunchTubeSpec {
        outer_area: 1.767e-4,
        length: 0.3,
        gas_volume: 0.0,
    })
    .unwrap();
    let rocket = Rocket::new(base.rocket.name(), stages, base.rocket.valves().to_vec())
        .unwrap()
        .with_launcher(Launcher::with_tube(tube))
        .unwrap();
    Scenario { rocket, ..base }
}

/// Sets each row of `cases` on `paths` of `base` with a [`Setter`] on one scratch copy,
/// and checks it against [`Scenario::with_all`]: the same scenario when that succeeds,
/// the same error and the scratch put back to `base` when it fails. The number of rows
/// that failed.
fn setter_matches_with_all(base: &Scenario, paths: &[ParamPath], cases: &[[f64; 5]]) -> usize {
    let setter = Setter::new(base, paths.to_vec());
    let mut scratch = base.clone();
    let mut failed = 0;
    for values in cases {
        let assignments: Vec<(ParamPath, f64)> =
            paths.iter().copied().zip(values.iter().copied()).collect();
        let got = setter.apply(&mut scratch, base, values);
        match base.with_all(&assignments) {
            Ok(s) => {
                assert_eq!(got, Ok(()));
                assert_eq!(scratch, s);
            }
            Err(e) => {
                failed += 1;
                assert_eq!(got, Err(e));
                assert_eq!(&scratch, base, "put back");
            }
        }
    }
    failed
}

#[test]
fn tube_and_parachute_paths_read_and_write_their_fields() {
    let base = recovered();
    assert_eq!(base.get(&p("launcher.tube_length")).unwrap(), 0.3);
    assert_eq!(base.get(&p("launcher.tube_outer_area")).unwrap(), 1.767e-4);
    assert_eq!(base.get(&p("launcher.gas_volume")).unwrap(), 0.0);
    assert_eq!(base.get(&p("stage.*.parachute.area")).unwrap(), 0.07);
    assert_eq!(base.get(&p("stage.2.parachute.time")).unwrap(), 2.5);
    assert_eq!(
        base.get(&p("stage.1.parachute.max_deploy_speed")).unwrap(),
        20.0
    );
    let mut paths: Vec<ParamPath> = LauncherField::ALL
        .into_iter()
        .map(ParamPath::Launcher)
        .collect();
    paths.extend(
        [ParachuteField::DragCoefficient, ParachuteField::Area]
            .into_iter()
            .chain([ParachuteField::Delay, ParachuteField::InflationTime])
            .flat_map(|f| [ParamPath::parachute(1, f), ParamPath::parachute(2, f)]),
    );
    paths.push(p("stage.2.parachute.time"));
    paths.push(p("stage.1.parachute.max_deploy_speed"));
    for path in paths {
        let v = base.get(&path).unwrap();
        // Its own value back is the same scenario; a new one reads back as set.
        assert_eq!(base.with(&path, v).unwrap(), base, "{path}");
        let new = if v == 0.0 { 1e-5 } else { v * 0.9 };
        let changed = base.with(&path, new).unwrap();
        assert_eq!(changed.get(&path).unwrap(), new, "{path}");
        assert_ne!(changed, base, "{path}");
    }
    let s = base.with(&p("stage.*.parachute.delay"), 1.0).unwrap();
    for stage in s.rocket.stages() {
        assert_eq!(stage.parachute().unwrap().delay(), 1.0);
    }
    let s = base.with(&p("stage.2.parachute.time"), 4.0).unwrap();
    assert_eq!(
        s.rocket.stages()[1].parachute().unwrap().deploy(),
        Deploy::Time { time_s: 4.0 }
    );
    assert!(matches!(
        base.with(&p("stage.1.parachute.area"), 0.1)
            .unwrap()
            .get(&p("stage.*.parachute.area")),
        Err(ParamError::Differ { .. })
    ));
}

#[test]
fn paths_to_a_tube_or_parachute_the_rocket_lacks_say_so() {
    let bare = Scenario::table1();
    for (path, needle) in [
        (
            "launcher.tube_length",
            "has no launch tube: add a [launcher] table",
        ),
        ("stage.1.parachute.area", "stage 1 has no parachute"),
        ("stage.*.parachute.delay", "stage 1 has no parachute"),
    ] {
        match bare.get(&p(path)) {
            Err(e @ ParamError::Missing { .. }) => {
                assert!(e.to_string().starts_with(path), "{e}");
                assert!(e.to_string().contains(needle), "{e}");
            }
            other => panic!("{path}: {other:?}"),
        }
        let e = bare.with(&p(path), 0.1).unwrap_err();
        assert_eq!((e.field.as_str(), e.value), (path, 0.1));
        assert!(e.allowed.contains(needle), "{e}");
    }
    let base = recovered();
    for (path, needle) in [
        (
            "stage.1.parachute.time",
            "stage 1's parachute: it deploys at separation",
        ),
        (
            "stage.2.parachute.height",
            "stage 2's parachute: it deploys at time",
        ),
        ("stage.*.parachute.time", "stage 1's parachute"),
        (
            "stage.2.parachute.max_deploy_speed",
            "no max_deploy_speed is given",
        ),
    ] {
        let e = base.get(&p(path)).unwrap_err();
        assert!(matches!(e, ParamError::Missing { .. }), "{e:?}");
        assert!(e.to_string().contains(needle), "{e}");
        let e = base.with(&p(path), 1.0).unwrap_err();
        assert_eq!(e.field, path);
        assert!(e.allowed.contains(needle), "{e}");
    }
    assert!(matches!(
        base.get(&p("stage.3.parachute.area")),
        Err(ParamError::OutOfRange { available: 2, .. })
    ));
    assert_eq!(
        base.with(&p("stage.3.parachute.area"), 1.0)
            .unwrap_err()
            .field,
        "stage.3.parachute.area"
    );
}

#[test]
fn invalid_tube_and_parachute_values_name_the_path() {
    let base = recovered();
    let nozzle = base.rocket.stages()[0].nozzle_area();
    for (path, value, field) in [
        (
            "launcher.tube_outer_area",
            nozzle,
            "launcher.tube_outer_area",
        ),
        ("launcher.tube_outer_area", -1.0, "launcher.tube_outer_area"),
        ("launcher.tube_length", 20.0, "launcher.tube_length"),
        ("launcher.tube_length", -0.1, "launcher.tube_length"),
        ("launcher.gas_volume", f64::NAN, "launcher.gas_volume"),
        ("stage.2.parachute.area", 0.0, "stage.2.parachute.area"),
        (
            "stage.1.parachute.drag_coefficient",
            0.0,
            "stage.1.parachute.drag_coefficient",
        ),
        ("stage.*.parachute.delay", -1.0, "stage.1.parachute.delay"),
        (
            "stage.2.parachute.inflation_time",
            1e5,
            "stage.2.parachute.inflation_time",
        ),
        ("stage.2.parachute.time", -2.0, "stage.2.parachute.time"),
        (
            "stage.1.parachute.max_deploy_speed",
            0.0,
            "stage.1.parachute.max_deploy_speed",
        ),
    ] {
        let e = base.with(&p(path), value).unwrap_err();
        assert_eq!(e.field, field, "{path} = {value}: {e}");
        assert!(!e.allowed.is_empty());
    }
    // Filling the gas space: 2.5 L − 0.6 L over 1.767 cm² is 10.75 m, beyond the
    // envelope's 10 m; a tube of 5 m fits the envelope but not the bottle once the
    // water fills most of it.
    let e = base
        .with_all(&[
            (p("launcher.tube_length"), 5.0),
            (p("stage.1.water_volume"), 0.0024),
        ])
        .unwrap_err();
    assert_eq!(e.field, "launcher.tube_length", "{e}");
    // A nozzle narrowed below the tube breaks the tube's rule: the error names the
    // path set.
    let e = base.with(&p("stage.1.nozzle_area"), 1.0e-4).unwrap_err();
    assert_eq!(e.field, "stage.1.nozzle_area");
    assert!(e.allowed.contains("launcher.tube_outer_area"), "{e}");
}

#[test]
fn a_setter_of_tube_and_parachute_paths_in_place_is_with_all() {
    let base = recovered();
    let paths = vec![
        p("launcher.tube_length"),
        p("launcher.gas_volume"),
        p("stage.*.parachute.area"),
        p("stage.2.parachute.time"),
        p("stage.1.parachute.max_deploy_speed"),
    ];
    let failed = setter_matches_with_all(
        &base,
        &paths,
        &[
            [0.2, 1e-5, 0.1, 3.0, 15.0],
            [0.4, 0.0, -0.1, 3.0, 15.0],
            [0.25, 2e-5, 0.08, 2.0, 25.0],
            [30.0, 0.0, 0.08, 2.0, 25.0],
            [0.3, 0.0, 0.07, -1.0, 20.0],
            [0.1, 5e-5, 0.05, 1.5, 10.0],
        ],
    );
    assert_eq!(failed, 3);
}

/// Table 1 with a wind of `profile` (3 m/s from the west, given at 10 m).
fn windy(profile: crate::physics::wind::WindProfile) -> Scenario {
    let mut s = Scenario::table1();
    s.environment.wind = crate::Wind {
        speed: 3.0,
        direction: 1.5 * std::f64::consts::PI,
        reference_height: 10.0,
        profile,
    };
    s
}

#[test]
fn pad_and_wind_paths_read_and_write_their_fields() {
    use crate::physics::wind::WindProfile;
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
    let base = Scenario::table1();
    // The defaults (Launcher::default, Wind::default): a vertical pad on the ground with
    // no rail, calm air given at 10 m.
    for (path, value) in [
        ("launcher.elevation", FRAC_PI_2),
        ("launcher.azimuth", 0.0),
        ("launcher.rail_length", 0.0),
        ("launcher.pad_height", 0.0),
        ("environment.wind.speed", 0.0),
        ("environment.wind.direction", 0.0),
        ("environment.wind.reference_height", 10.0),
    ] {
        assert_eq!(base.get(&p(path)), Ok(value), "{path}");
    }
    let power = windy(WindProfile::Power {
        exponent: 1.0 / 7.0,
    });
    let log = windy(WindProfile::Log {
        roughness_length_m: 0.03,
    });
    for (scenario, path, value) in [
        (&base, "launcher.elevation", FRAC_PI_4),
        (&base, "launcher.azimuth", 1.5),
        (&base, "launcher.rail_length", 0.5),
        (&base, "launcher.pad_height", 0.25),
        (&base, "environment.wind.speed", 3.0),
        (&base, "environment.wind.direction", 4.7),
        (&base, "environment.wind.reference_height", 2.0),
        (&power, "environment.wind.exponent", 0.2),
        (&log, "environment.wind.roughness_length", 0.1),
    ] {
        let path = p(path);
        let old = scenario.get(&path).unwrap();
        // Its own value back is the same scenario; a new one reads back as set.
        assert_eq!(scenario.with(&path, old).unwrap(), *scenario, "{path}");
        let changed = scenario.with(&path, value).unwrap();
        assert_eq!(changed.get(&path), Ok(value), "{path}");
        assert_ne!(changed, *scenario, "{path}");
    }
    // Each path sets its own field and nothing else.
    let s = base.with(&p("launcher.elevation"), FRAC_PI_4).unwrap();
    assert_eq!(s.rocket.launcher().elevation, FRAC_PI_4);
    let s = base.with(&p("launcher.pad_height"), 0.25).unwrap();
    assert_eq!(s.rocket.launcher().pad_height, 0.25);
    assert_eq!(s.rocket.launcher().elevation, FRAC_PI_2);
    let s = base.with(&p("environment.wind.speed"), 3.0).unwrap();
    assert_eq!(s.environment.wind.speed, 3.0);
    assert_eq!(s.rocket, base.rocket);
    let s = power.with(&p("environment.wind.exponent"), 0.2).unwrap();
    assert_eq!(
        s.environment.wind.profile,
        WindProfile::Power { exponent: 0.2 }
    );
    // A pad path keeps the tube of a rocket on one.
    let tubed = recovered();
    let s = tubed.with(&p("launcher.rail_length"), 1.0).unwrap();
    assert_eq!(s.rocket.launcher().tube, tubed.rocket.launcher().tube);
    assert_eq!(s.rocket.launcher().rail_length, 1.0);
}

#[test]
fn invalid_pad_and_wind_values_are_refused_naming_the_path() {
    use crate::physics::wind::WindProfile;
    let base = Scenario::table1();
    let power = windy(WindProfile::Power {
        exponent: 1.0 / 7.0,
    });
    let log = windy(WindProfile::Log {
        roughness_length_m: 0.03,
    });
    // The envelope's ranges (vehicle/envelope.rs): elevation 1° to 90°, rail 0 to 20 m,
    // pad 0 to 1000 m, wind 0 to 40 m/s given at 0.01 to 1000 m, exponent 0.01 to 1,
    // roughness length 1e-5 to 10 m and below the reference height (10 m here).
    for (scenario, path, value) in [
        (&base, "launcher.elevation", 0.0),
        (&base, "launcher.elevation", 1.6),
        (&base, "launcher.azimuth", f64::NAN),
        (&base, "launcher.rail_length", -0.1),
        (&base, "launcher.rail_length", 25.0),
        (&base, "launcher.pad_height", -0.25),
        (&base, "environment.wind.speed", 50.0),
        (&base, "environment.wind.speed", -1.0),
        (&base, "environment.wind.direction", f64::INFINITY),
        (&base, "environment.wind.reference_height", 0.0),
        (&power, "environment.wind.exponent", 0.0),
        (&log, "environment.wind.roughness_length", 10.0),
    ] {
        let e = scenario.with(&p(path), value).unwrap_err();
        assert_eq!(e.field, path, "{path} = {value}: {e}");
        assert!(
            e.value == value || (e.value.is_nan() && value.is_nan()),
            "{e}"
        );
        assert!(!e.allowed.is_empty());
    }
    // A profile's parameter under another profile: nothing to read or set.
    for (scenario, path, needle) in [
        (
            &base,
            "environment.wind.exponent",
            "the wind's profile is uniform, so it has no exponent",
        ),
        (
            &power,
            "environment.wind.roughness_length",
            "the wind's profile is power, so it has no roughness_length",
        ),
        (&log, "environment.wind.exponent", "set profile = \"power\""),
    ] {
        match scenario.get(&p(path)) {
            Err(e @ ParamError::Missing { .. }) => {
                assert!(e.to_string().starts_with(path), "{e}");
                assert!(e.to_string().contains(needle), "{e}");
            }
            other => panic!("{path}: {other:?}"),
        }
        let e = scenario.with(&p(path), 0.1).unwrap_err();
        assert_eq!((e.field.as_str(), e.value), (path, 0.1));
        assert!(e.allowed.contains(needle), "{e}");
    }
}

#[test]
fn a_setter_of_pad_and_wind_paths_in_place_is_with_all() {
    use crate::physics::wind::WindProfile;
    let base = windy(WindProfile::Log {
        roughness_length_m: 0.03,
    });
    let paths = vec![
        p("launcher.elevation"),
        p("launcher.pad_height"),
        p("environment.wind.speed"),
        p("environment.wind.direction"),
        p("environment.wind.roughness_length"),
    ];
    let failed = setter_matches_with_all(
        &base,
        &paths,
        &[
            [0.8, 0.25, 2.0, 0.5, 0.05],
            [0.0, 0.25, 2.0, 0.5, 0.05],
            [1.2, 0.5, 41.0, 0.5, 0.05],
            [1.0, 0.0, 5.0, 3.0, 0.1],
            [1.0, 0.0, 5.0, 3.0, 12.0],
            [0.5, 2.0, 0.0, -1.0, 0.001],
        ],
    );
    // Elevation 0, a 41 m/s wind and a roughness length above the reference height.
    assert_eq!(failed, 3);
}

#[test]
fn reads_and_writes_every_kind_of_path() {
    let base = Scenario::table1();
    // Table 1 as printed (docs/models/chang-weng.md): exact values, no tolerance.
    assert_eq!(base.get(&p("stage.1.water_volume")).unwrap(), 0.0006);
    assert_eq!(base.get(&p("stage.2.water_volume")).unwrap(), 0.00012);
    assert_eq!(base.get(&p("stage.*.pressure")).unwrap(), 810_400.0);
    assert_eq!(
        base.get(&p("check_valve.pressure_difference")).unwrap(),
        379_968.75
    );
    assert_eq!(base.get(&p("environment.gravity")).unwrap(), 9.81);
    assert_eq!(base.get(&p("simulation.dt")).unwrap(), 0.0005);
    assert_eq!(
        base.get(&p("simulation.polytropic_exponent")).unwrap(),
        1.4,
        "unset means k"
    );

    for field in StageField::ALL {
        let path = ParamPath::stage(2, field);
        let v = base.get(&path).unwrap();
        // Every field accepts its own value back.
        assert_eq!(base.with(&path, v).unwrap(), base, "{path}");
    }
    let s = base.with(&p("stage.*.pressure"), 600_000.0).unwrap();
    assert_eq!(s.rocket.stages()[0].pressure(), 600_000.0);
    assert_eq!(s.rocket.stages()[1].pressure(), 600_000.0);
    assert_eq!(s.rocket.name(), base.rocket.name());
    let s = base
        .with(&p("check_valve.1.pressure_difference"), 2e5)
        .unwrap();
    assert_eq!(s.rocket.valves()[0].pressure_difference(), 2e5);
    let s = base.with(&p("environment.temperature"), 280.0).unwrap();
    assert_eq!(s.environment.temperature, 280.0);
    let s = base.with(&p("simulation.rtol"), 1e-8).unwrap();
    assert_eq!(s.settings.rtol, Some(1e-8));
    let s = base
        .with(&p("simulation.polytropic_exponent"), 1.2)
        .unwrap();
    assert_eq!(s.settings.polytropic_exponent, Some(1.2));
    assert_eq!(
        base.with(&ParamPath::Environment(EnvironmentField::Gravity), 9.8)
            .unwrap()
            .get(&p("environment.gravity"))
            .unwrap(),
        9.8
    );
}

#[test]
fn invalid_values_are_errors_naming_the_path_and_value() {
    let base = Scenario::table1();
    let e = base.with(&p("stage.1.water_volume"), -1e-4).unwrap_err();
    assert_eq!((e.field.as_str(), e.value), ("stage.1.water_volume", -1e-4));
    let e = base.with(&p("stage.*.pressure"), f64::NAN).unwrap_err();
    assert_eq!(e.field, "stage.1.pressure");
    let e = base
        .with(&p("check_valve.pressure_difference"), -5.0)
        .unwrap_err();
    assert_eq!(
        (e.field.as_str(), e.value),
        ("check_valve.pressure_difference", -5.0)
    );
    // A smaller bottle than its water breaks the water's rule: the error still names
    // the path that was set.
    let e = base.with(&p("stage.1.bottle_volume"), 0.0005).unwrap_err();
    assert_eq!(
        (e.field.as_str(), e.value),
        ("stage.1.bottle_volume", 0.0005)
    );
    assert!(e.allowed.contains("stage.1.water_volume"), "{e}");
    // Together they are fine.
    assert!(base
        .with_all(&[
            (p("stage.1.bottle_volume"), 0.0005),
            (p("stage.1.water_volume"), 0.0002)
        ])
        .is_ok());
    // Upper stage below the lower one: the rocket's rule, named by the constructor.
    let e = base.with(&p("stage.2.pressure"), 500_000.0).unwrap_err();
    assert_eq!(e.field, "stage.2.pressure");
    let e = base
        .with(&p("environment.heat_capacity_ratio"), 3.0)
        .unwrap_err();
    assert_eq!(e.field, "environment.heat_capacity_ratio");
    let e = base.with(&p("simulation.dt"), 0.0).unwrap_err();
    assert_eq!(e.field, "simulation.dt");
    let e = base.with(&p("stage.3.pressure"), 1e6).unwrap_err();
    assert_eq!(e.field, "stage.3.pressure");
    let e = base
        .with(&p("check_valve.2.pressure_difference"), 1.0)
        .unwrap_err();
    assert_eq!(e.field, "check_valve.2.pressure_difference");
}

#[test]
fn a_setter_applied_in_place_again_and_again_is_with_all_and_puts_base_back_on_errors() {
    // The Monte Carlo's scratch copy: one scenario set sample after sample, failures
    // among them, must equal a fresh copy set once (exactly).
    let base = Scenario::table1();
    let paths = vec![
        p("stage.*.pressure"),
        p("stage.1.water_volume"),
        p("check_valve.pressure_difference"),
        p("simulation.polytropic_exponent"),
        p("environment.temperature"),
    ];
    // Unset polytropic exponent included.
    let failed = setter_matches_with_all(
        &base,
        &paths,
        &[
            [7e5, 5e-4, 2e5, 1.2, 280.0],
            [9e5, 0.003, 2e5, 1.2, 280.0],
            [8e5, 4e-4, -1.0, 1.2, 280.0],
            [8e5, 4e-4, 1e5, 1.1, 0.0],
            [8e5, 4e-4, 1e5, 2.0, 300.0],
            [7.5e5, 6e-4, 3e5, 1.3, 290.0],
        ],
    );
    assert_eq!(failed, 4);
}

#[test]
fn reading_paths_the_rocket_lacks_or_that_differ_is_an_error() {
    let base = Scenario::table1();
    assert!(matches!(
        base.get(&p("stage.3.dry_mass")),
        Err(ParamError::OutOfRange { available: 2, .. })
    ));
    assert!(matches!(
        base.get(&p("stage.*.dry_mass")),
        Err(ParamError::Differ { .. })
    ));
    assert!(matches!(
        base.get(&p("check_valve.2.pressure_difference")),
        Err(ParamError::OutOfRange { available: 1, .. })
    ));
}
