//! `[environment]`, `[simulation]` and `[simulation.mends]`.

use hydrostage::Mends;
use hydrostage::{IntegratorKind, ModelKind, SimulationSettings};

use super::{fails, ok, ONE};

#[test]
fn every_environment_and_simulation_key_is_read() {
    let text = format!(
        "[environment]\nambient_pressure = \"1 bar\"\nair_density = \"1.2 kg/m3\"\n\
         water_density = \"1 g/cm3\"\ngravity = \"9.8 m/s2\"\ntemperature = 300\n\
         heat_capacity_ratio = 1.3\ngas_constant = \"296.8 J/(kg K)\"\n\
         [simulation]\nmodel = \"chang-weng\"\nintegrator = \"euler\"\ndt = \"1 ms\"\n\
         t_max = \"30 s\"\nmax_steps = 1e6\nrtol = 1e-7\natol = 1e-10\n\
         output_interval = \"20 ms\"\npolytropic_exponent = 1.25\n\
         quasi_steady_time = \"2 ms\"\n\
         [simulation.mends]\nunsteady_outflow = false\n{ONE}"
    );
    let l = ok(&text);
    let env = l.environment;
    assert_eq!(env.ambient_pressure, 1e5);
    assert_eq!(env.air_density, 1.2);
    assert_eq!(env.water_density, 1000.0);
    assert_eq!(env.gravity, 9.8);
    assert_eq!(env.temperature, 300.0);
    assert_eq!(env.heat_capacity_ratio, 1.3);
    assert_eq!(env.gas_constant, 296.8);
    let s = l.settings;
    assert_eq!(s.model, ModelKind::ChangWeng);
    assert_eq!(s.integrator, IntegratorKind::Euler);
    assert_eq!(s.dt, 0.001);
    assert_eq!(s.t_max, 30.0);
    assert_eq!(s.max_steps, 1_000_000);
    assert_eq!(s.rtol, Some(1e-7));
    assert_eq!(s.atol, Some(1e-10));
    assert_eq!(s.output_interval, Some(0.02));
    assert_eq!(s.polytropic_exponent, Some(1.25));
    assert_eq!(s.quasi_steady_time, 0.002);
    assert_eq!(
        s.mends,
        Mends {
            unsteady_outflow: false,
            ..Mends::ALL_ON
        }
    );
    let l = ok(&format!("[simulation]\nmax_steps = 200000\n{ONE}"));
    assert_eq!(l.settings.max_steps, 200_000);
}

#[test]
fn every_model_and_integrator_is_accepted_by_name() {
    for model in ModelKind::ALL {
        for integrator in IntegratorKind::ALL {
            let l = ok(&format!(
                "[simulation]\nmodel = \"{}\"\nintegrator = \"{}\"\n{ONE}",
                model.as_str(),
                integrator.as_str()
            ));
            assert_eq!(l.settings.model, model);
            assert_eq!(l.settings.integrator, integrator);
        }
    }
    let l = ok(&format!(
        "[simulation]\nmodel = \"refined\"\nintegrator = \"dopri5\"\n{ONE}"
    ));
    assert_eq!(l.settings.model, ModelKind::Refined);
    assert_eq!(l.settings.integrator, IntegratorKind::Dopri5);
}

#[test]
fn unknown_choices_list_what_is_accepted() {
    fails(
        &format!("[simulation]\nmodel = \"prusa\"\n{ONE}"),
        "simulation.model",
        &["\"prusa\"", "\"chang-weng\", \"refined\""],
    );
    fails(
        &format!("[simulation]\nmodel = \"Refined\"\n{ONE}"),
        "simulation.model",
        &["unknown value \"Refined\""],
    );
    fails(
        &format!("[simulation]\nintegrator = \"rk4\"\n{ONE}"),
        "simulation.integrator",
        &["\"rk4\"", "\"euler\", \"dopri5\""],
    );
    fails(
        &format!("[simulation]\nintegrator = 4\n{ONE}"),
        "simulation.integrator",
        &["integer 4", "\"euler\", \"dopri5\""],
    );
}

#[test]
fn optional_simulation_keys_take_units_and_defaults() {
    let d = SimulationSettings::default();
    let s = ok(ONE).settings;
    // Not set: the model's default.
    assert_eq!((s.rtol, s.atol), (None, None));
    assert_eq!(s.tolerances(), (7e-6, 7e-6));
    assert_eq!(s.output_interval, None);
    assert_eq!(s.polytropic_exponent, None);
    assert_eq!(
        s.quasi_steady_time,
        SimulationSettings::DEFAULT_QUASI_STEADY_TIME
    );
    assert_eq!(s.mends, Mends::ALL_ON);
    let s = ok(&format!(
        "[simulation]\nrtol = 1e-6\natol = \"1e-9\"\noutput_interval = \"10 ms\"\n\
         polytropic_exponent = 1.2\nquasi_steady_time = \"0.5 ms\"\n{ONE}"
    ))
    .settings;
    assert_eq!(s.rtol, Some(1e-6));
    assert_eq!(s.atol, Some(1e-9));
    assert_eq!(s.output_interval, Some(0.01));
    assert_eq!(s.polytropic_exponent, Some(1.2));
    assert_eq!(s.quasi_steady_time, 0.0005);
    assert_eq!(
        SimulationSettings {
            rtol: d.rtol,
            atol: d.atol,
            output_interval: None,
            polytropic_exponent: None,
            quasi_steady_time: d.quasi_steady_time,
            ..s
        },
        d
    );
    // Plain numbers are SI seconds; integers are numbers.
    let s = ok(&format!(
        "[simulation]\noutput_interval = 1\nquasi_steady_time = 0\n\
         polytropic_exponent = 1\n{ONE}"
    ))
    .settings;
    assert_eq!(s.output_interval, Some(1.0));
    assert_eq!(s.quasi_steady_time, 0.0);
    assert_eq!(s.polytropic_exponent, Some(1.0));
}

#[test]
fn mends_take_any_subset_of_the_switches() {
    let mends = |table: &str| {
        ok(&format!(
            "[simulation]\nmodel = \"refined\"\n[simulation.mends]\n{table}{ONE}"
        ))
        .settings
        .mends
    };
    assert_eq!(mends(""), Mends::ALL_ON);
    for name in Mends::NAMES {
        let m = mends(&format!("{name} = false\n"));
        for other in Mends::NAMES {
            assert_eq!(m.get(other), Some(other != name), "{name} off: {other}");
        }
        assert_eq!(mends(&format!("{name} = true\n")), Mends::ALL_ON);
    }
    let all_off: String = Mends::NAMES
        .iter()
        .map(|n| format!("{n} = false\n"))
        .collect();
    let m = mends(&all_off);
    assert!(
        Mends::NAMES.iter().all(|n| m.get(n) == Some(false)),
        "{m:?}"
    );
    let m = mends("air_mass = false\nexact_separation = false\n");
    assert!(!m.air_mass && !m.exact_separation);
    assert!(m.no_jet_pressure_thrust && m.unsteady_outflow && m.discharge_coefficient);
    assert!(m.polytropic_gas && m.compressible_air_phase);
    // Dotted keys and inline tables are the same table.
    let l = ok(&format!(
        "[simulation]\nmends.polytropic_gas = false\n{ONE}"
    ));
    assert!(!l.settings.mends.polytropic_gas);
    let l = ok(&format!(
        "[simulation]\nmends = {{ air_mass = false }}\n{ONE}"
    ));
    assert!(!l.settings.mends.air_mass && l.settings.mends.polytropic_gas);
}

#[test]
fn bad_mends_name_the_switch() {
    let e = fails(
        &format!("[simulation.mends]\nair_mass = false\nwings = true\n{ONE}"),
        "simulation.mends.wings",
        &["unknown switch `wings`", "true or false"],
    );
    for name in Mends::NAMES {
        assert!(e.message.contains(&format!("`{name}`")), "{name}: {e}");
    }
    assert_eq!(e.position.map(|p| (p.line, p.column)), Some((3, 1)));
    let e = fails(
        &format!("[simulation.mends]\nair_mass = \"false\"\n{ONE}"),
        "simulation.mends.air_mass",
        &["the string \"false\"", "true or false"],
    );
    assert_eq!(e.position.map(|p| (p.line, p.column)), Some((2, 12)));
    fails(
        &format!("[simulation.mends]\npolytropic_gas = 0\n{ONE}"),
        "simulation.mends.polytropic_gas",
        &["the integer 0", "true or false"],
    );
    fails(
        &format!("[simulation.mends]\nunsteady_outflow = [true]\n{ONE}"),
        "simulation.mends.unsteady_outflow",
        &["an array", "true or false"],
    );
    fails(
        &format!("[simulation]\nmends = true\n{ONE}"),
        "simulation.mends",
        &["[simulation.mends]"],
    );
    // A switch is not a key of [simulation] itself.
    fails(
        &format!("[simulation]\nair_mass = false\n{ONE}"),
        "simulation.air_mass",
        &["unknown key `air_mass`", "`mends`"],
    );
}
