//! Bad input at the public API: every error names its field.

use hydrostage::{
    simulate, simulate_summary, CheckValve, Environment, Rocket, SimulationError,
    SimulationSettings, Stage, ValidationError, ATM,
};

use crate::support::{env, rocket, settings, single, spec};

fn invalid(r: Result<impl std::fmt::Debug, SimulationError>) -> ValidationError {
    match r {
        Err(SimulationError::Invalid(e)) => {
            assert!(!e.allowed.is_empty(), "{e}");
            assert!(e.to_string().contains(&e.field), "{e}");
            e
        }
        other => panic!("expected SimulationError::Invalid, got {other:?}"),
    }
}

#[test]
fn a_stage_below_ambient_pressure_is_rejected_by_name() {
    let mut s = spec(0);
    s.pressure = 100_000.0;
    let e = invalid(simulate_summary(&single(s.clone()), &env(), &settings()));
    assert_eq!(e.field, "stage.1.pressure");
    assert_eq!(e.value, 100_000.0);
    assert!(e.allowed.contains("101325"), "{}", e.allowed);
    // Both entry points check it.
    assert_eq!(
        invalid(simulate(&single(s.clone()), &env(), &settings())).field,
        "stage.1.pressure"
    );
    // In a stack: the upper stage holds at least the lower one's pressure (Rocket::new),
    // so the lower stage is the one named.
    let mut upper = spec(1);
    upper.pressure = 100_500.0;
    let r = Rocket::from_specs("low", vec![s, upper], &[ATM]).unwrap();
    assert_eq!(
        invalid(simulate_summary(&r, &env(), &settings())).field,
        "stage.1.pressure"
    );
    // "Ambient" is the environment's: Table 1's 810 400 Pa is too little at 9 atm.
    let thick = Environment {
        ambient_pressure: 9.0 * ATM,
        ..env()
    };
    let e = invalid(simulate_summary(&rocket(), &thick, &settings()));
    assert_eq!(e.field, "stage.1.pressure");
    assert_eq!(e.value, 810_400.0);
    // Exactly ambient is allowed (a result, not an error: see outcomes.rs).
    let mut at = spec(0);
    at.pressure = ATM;
    assert!(simulate_summary(&single(at), &env(), &settings()).is_ok());
}

#[test]
fn bad_settings_name_their_field() {
    let ok = settings();
    let r = rocket();
    let cases: [(&str, SimulationSettings); 9] = [
        ("simulation.dt", SimulationSettings { dt: 0.0, ..ok }),
        ("simulation.dt", SimulationSettings { dt: -0.001, ..ok }),
        ("simulation.dt", SimulationSettings { dt: 1.5, ..ok }),
        ("simulation.dt", SimulationSettings { dt: f64::NAN, ..ok }),
        ("simulation.t_max", SimulationSettings { t_max: 0.0, ..ok }),
        (
            "simulation.t_max",
            SimulationSettings {
                t_max: f64::INFINITY,
                ..ok
            },
        ),
        (
            "simulation.max_steps",
            SimulationSettings { max_steps: 0, ..ok },
        ),
        // 60 s at 0.5 ms needs 120 000 steps.
        (
            "simulation.dt",
            SimulationSettings {
                max_steps: 119_999,
                ..ok
            },
        ),
        ("simulation.dt", SimulationSettings { dt: 1e-6, ..ok }),
    ];
    for (field, st) in cases {
        let e = invalid(simulate_summary(&r, &env(), &st));
        assert_eq!(e.field, field, "{st:?}: {e}");
        assert_eq!(invalid(simulate(&r, &env(), &st)).field, field);
    }
    // The boundary: exactly t_max / dt steps is enough.
    let exact = SimulationSettings {
        max_steps: 120_000,
        ..ok
    };
    assert!(simulate_summary(&r, &env(), &exact).is_ok());
}

#[test]
fn bad_environments_name_their_field() {
    let ok = env();
    let r = rocket();
    type Breaks = fn(&mut Environment);
    let cases: [(&str, Breaks); 10] = [
        ("environment.ambient_pressure", |e| e.ambient_pressure = 0.0),
        ("environment.ambient_pressure", |e| {
            e.ambient_pressure = f64::NAN
        }),
        ("environment.air_density", |e| e.air_density = 0.0),
        ("environment.water_density", |e| e.water_density = -997.0),
        ("environment.water_density", |e| {
            e.water_density = f64::INFINITY
        }),
        ("environment.gravity", |e| e.gravity = -9.81),
        ("environment.temperature", |e| e.temperature = 0.0),
        ("environment.heat_capacity_ratio", |e| {
            e.heat_capacity_ratio = 1.0
        }),
        ("environment.heat_capacity_ratio", |e| {
            e.heat_capacity_ratio = 1.7
        }),
        ("environment.heat_capacity_ratio", |e| {
            e.heat_capacity_ratio = f64::NAN
        }),
    ];
    for (field, f) in cases {
        let mut bad = ok;
        f(&mut bad);
        let e = invalid(simulate_summary(&r, &bad, &settings()));
        assert_eq!(e.field, field, "{bad:?}: {e}");
    }
    // k = 5/3 (monatomic) is the upper end and allowed.
    let mono = Environment {
        heat_capacity_ratio: 5.0 / 3.0,
        ..ok
    };
    assert!(simulate_summary(&r, &mono, &settings()).is_ok());
}

#[test]
fn settings_are_checked_before_the_environment_and_the_rocket() {
    // One error at a time, in a fixed order: settings, environment, stage pressures.
    let bad_env = Environment {
        gravity: 0.0,
        ..env()
    };
    let bad_settings = SimulationSettings {
        dt: 0.0,
        ..settings()
    };
    let mut low = spec(0);
    low.pressure = 50_000.0;
    let r = single(low);
    assert_eq!(
        invalid(simulate_summary(&r, &bad_env, &bad_settings)).field,
        "simulation.dt"
    );
    assert_eq!(
        invalid(simulate_summary(&r, &bad_env, &settings())).field,
        "environment.gravity"
    );
}

#[test]
fn rockets_built_from_specs_name_the_stage_and_the_valve() {
    let field = |specs, dps: &[f64]| Rocket::from_specs("x", specs, dps).unwrap_err().field;
    let mut wet = spec(0);
    wet.water_volume = wet.bottle_volume;
    assert_eq!(field(vec![wet, spec(1)], &[ATM]), "stage.1.water_volume");
    let mut draggy = spec(1);
    draggy.drag_coefficient = -0.5;
    assert_eq!(
        field(vec![spec(0), draggy], &[ATM]),
        "stage.2.drag_coefficient"
    );
    let mut wide = spec(0);
    wide.outer_area = wide.inner_area / 2.0;
    assert_eq!(field(vec![wide], &[]), "stage.1.outer_area");
    assert_eq!(
        field(vec![spec(0), spec(1)], &[f64::NAN]),
        "check_valve.pressure_difference"
    );
    // Three stages: valves are numbered.
    assert_eq!(
        field(vec![spec(0), spec(1), spec(1)], &[ATM, -1.0]),
        "check_valve.2.pressure_difference"
    );
    assert_eq!(field(vec![spec(0), spec(1)], &[]), "check_valve");
    assert_eq!(field(vec![], &[]), "stage");
    // The upper stage may not hold less than the lower one.
    let mut weak = spec(1);
    weak.pressure = 700_000.0;
    assert_eq!(field(vec![spec(0), weak], &[ATM]), "stage.2.pressure");
    // Direct constructors report the bare field.
    let mut no_mass = spec(0);
    no_mass.dry_mass = 0.0;
    assert_eq!(Stage::new(no_mass).unwrap_err().field, "dry_mass");
    assert_eq!(
        CheckValve::new(-1.0).unwrap_err().field,
        "pressure_difference"
    );
}

/// Every input's range in the validity envelope: a value just outside is refused with the
/// field's name, the range and its reason; the range's own ends are accepted.
#[test]
fn inputs_beyond_the_envelope_are_refused_with_the_reason() {
    use hydrostage::envelope;
    type Set = fn(&mut hydrostage::StageSpec, f64);
    let stage_ranges: [(&str, envelope::Range, Set); 7] = [
        ("dry_mass", envelope::DRY_MASS, |s, v| s.dry_mass = v),
        ("bottle_volume", envelope::BOTTLE_VOLUME, |s, v| {
            s.bottle_volume = v;
            s.water_volume = 0.0;
        }),
        ("inner_area", envelope::INNER_AREA, |s, v| {
            s.inner_area = v;
            s.outer_area = v;
            s.nozzle_area = v / 10.0;
        }),
        ("nozzle_area", envelope::NOZZLE_AREA, |s, v| {
            s.nozzle_area = v;
            s.inner_area = (v * 10.0).clamp(1e-6, 1.0);
            s.outer_area = s.inner_area;
        }),
        ("outer_area", envelope::OUTER_AREA, |s, v| s.outer_area = v),
        ("drag_coefficient", envelope::DRAG_COEFFICIENT, |s, v| {
            s.drag_coefficient = v
        }),
        ("neck_length", envelope::NECK_LENGTH, |s, v| {
            s.neck_length = v
        }),
    ];
    for (field, range, set) in stage_ranges {
        let mut beyond = vec![range.max * 1.001];
        if range.min > 0.0 {
            beyond.push(range.min * 0.999);
        }
        for v in beyond {
            let mut s = spec(0);
            set(&mut s, v);
            match Stage::new(s) {
                Err(e) if e.field == field => {
                    assert!(e.allowed.contains(range.why), "{field}: {e}");
                }
                other => panic!("{field} = {v}: {other:?}"),
            }
        }
        // outer_area's smallest is below what the inner area allows (its lower end is
        // checked against the inner area instead), and a nozzle of 1 m² needs a wider
        // bottle than any.
        let ends: &[f64] = if field == "outer_area" {
            &[10.0]
        } else if field == "nozzle_area" {
            &[range.min]
        } else if range.min > 0.0 {
            &[range.min, range.max]
        } else {
            &[range.max]
        };
        for &v in ends {
            let mut s = spec(0);
            set(&mut s, v);
            assert!(Stage::new(s).is_ok(), "{field} = {v}");
        }
    }
    let mut s = spec(0);
    s.pressure = envelope::PRESSURE.max * 1.001;
    let e = Stage::new(s).unwrap_err();
    assert_eq!(e.field, "pressure");
    assert!(e.allowed.contains("100 bar"), "{e}");
    let e = CheckValve::new(envelope::PRESSURE_DIFFERENCE.max * 1.001).unwrap_err();
    assert_eq!(e.field, "pressure_difference");

    type SetEnv = fn(&mut Environment, f64);
    let env_ranges: [(&str, envelope::Range, SetEnv); 6] = [
        ("ambient_pressure", envelope::AMBIENT_PRESSURE, |e, v| {
            e.ambient_pressure = v
        }),
        ("air_density", envelope::AIR_DENSITY, |e, v| {
            e.air_density = v
        }),
        ("water_density", envelope::WATER_DENSITY, |e, v| {
            e.water_density = v
        }),
        ("gravity", envelope::GRAVITY, |e, v| e.gravity = v),
        ("temperature", envelope::TEMPERATURE, |e, v| {
            e.temperature = v
        }),
        ("gas_constant", envelope::GAS_CONSTANT, |e, v| {
            e.gas_constant = v
        }),
    ];
    for (field, range, set) in env_ranges {
        for v in [range.min * 0.999, range.max * 1.001] {
            let mut e = env();
            set(&mut e, v);
            let err = e.validated().unwrap_err();
            assert_eq!(err.field, format!("environment.{field}"));
            assert!(err.allowed.contains(range.why), "{err}");
        }
        for v in [range.min, range.max] {
            let mut e = env();
            set(&mut e, v);
            assert!(e.validated().is_ok(), "{field} = {v}");
        }
    }
}
