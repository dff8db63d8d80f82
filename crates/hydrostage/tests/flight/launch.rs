//! The launch tube (`docs/models/launch-and-recovery.md`): its exit velocity against the
//! closed form, a tube of length 0 as no tube at all, what a tube is worth, and a
//! separation on the tube.

use hydrostage::{
    simulate, EventKind, IntegratorKind, LaunchTube, LaunchTubeSpec, Launcher, ModelKind, Rocket,
    SimulationSettings, StageSpec, WarningKind, ATM,
};

use crate::support::{env, rocket, spec};

fn tube(diameter: f64, length: f64, gas_volume: f64) -> Launcher {
    Launcher::with_tube(
        LaunchTube::new(LaunchTubeSpec {
            outer_area: std::f64::consts::PI * diameter * diameter / 4.0,
            length,
            gas_volume,
        })
        .unwrap(),
    )
}

fn settings(model: ModelKind, integrator: IntegratorKind) -> SimulationSettings {
    SimulationSettings {
        model,
        integrator,
        ..SimulationSettings::default()
    }
}

const ALL: [(ModelKind, IntegratorKind); 4] = [
    (ModelKind::ChangWeng, IntegratorKind::Euler),
    (ModelKind::ChangWeng, IntegratorKind::Dopri5),
    (ModelKind::Refined, IntegratorKind::Euler),
    (ModelKind::Refined, IntegratorKind::Dopri5),
];

/// Table 1 with no drag on its first stage, the stack that slides up the tube.
fn drag_free() -> Rocket {
    let first = StageSpec {
        drag_coefficient: 0.0,
        ..spec(0)
    };
    Rocket::from_specs("Table 1, no drag", vec![first, spec(1)], &[3.75 * ATM]).unwrap()
}

/// The exit velocity of a tube of 0.3 m and 15 mm outer diameter on Table 1 (no drag:
/// vertical, constant mass M, the gas law `P V^n` with the model's n = k) against the
/// closed form `½ M v² = P0 V0^n (V1^(1−n) − V0^(1−n))/(1 − n) − P_a A_o L − M g L`,
/// `V0 = V_g0 − A_o L + V_L`, `V1 = V0 + A_o L`, with dopri5 (the exit located exactly),
/// for `V_L` = 0 and for a launcher holding 0.2 L. Tolerance 1e-6 relative (the issue's);
/// the exit's pressure is `P0 (V0/V1)^n` to 1e-12.
#[test]
fn tube_exit_velocity_matches_the_closed_form() {
    let e = env();
    for gas_volume in [0.0, 2e-4] {
        let launcher = tube(0.015, 0.3, gas_volume);
        let r = drag_free().with_launcher(launcher).unwrap();
        let t = launcher.tube.unwrap();
        let (a, l) = (t.outer_area(), t.length());
        let first = &r.stages()[0];
        let v0 = first.air_volume() - a * l + gas_volume;
        let v1 = v0 + a * l;
        let p0 = first.pressure();
        for model in [ModelKind::ChangWeng, ModelKind::Refined] {
            let f = simulate(&r, &e, &settings(model, IntegratorKind::Dopri5)).unwrap();
            let n = e.heat_capacity_ratio;
            let mass = f.record.branches[0].samples()[0].mass_kg;
            let work = p0 * v0.powf(n) * (v1.powf(1.0 - n) - v0.powf(1.0 - n)) / (1.0 - n)
                - e.ambient_pressure * a * l
                - mass * e.gravity * l;
            let expected = (2.0 * work / mass).sqrt();
            let exit = f.summary.branches[0]
                .events
                .iter()
                .find(|ev| ev.kind == EventKind::LaunchTubeExit)
                .unwrap();
            let rel = (exit.velocity_m_s - expected).abs() / expected;
            assert!(
                rel < 1e-6,
                "{model:?}, V_L {gas_volume}: {} m/s against {expected} m/s ({rel:e})",
                exit.velocity_m_s
            );
            assert!((exit.height_m - l).abs() < 1e-9 * l, "{}", exit.height_m);
            let p = exit.pressure_pa.unwrap();
            let p_expected = p0 * (v0 / v1).powf(n);
            assert!(
                (p - p_expected).abs() < 1e-12 * p_expected,
                "{p} {p_expected}"
            );
        }
    }
}

/// A tube of length 0 is no tube: every figure, event and sample of every branch is the
/// bare pad's, bit for bit, under both models and integrators.
#[test]
fn a_tube_of_length_zero_is_no_tube() {
    let bare = rocket();
    let zero = rocket().with_launcher(tube(0.015, 0.0, 1e-4)).unwrap();
    for (model, integrator) in ALL {
        let s = settings(model, integrator);
        let a = simulate(&bare, &env(), &s).unwrap();
        let b = simulate(&zero, &env(), &s).unwrap();
        assert_eq!(a.summary, b.summary, "{model:?} {integrator:?}");
        assert_eq!(a.record, b.record, "{model:?} {integrator:?}");
    }
}

/// A tube that fits raises the apogee (Table 1, 15 mm, 0.3 m: the rocket leaves it at
/// 7.8 m/s before any water has left; measured 92.67 m against 78.21 m with the paper's
/// model and dopri5, 91.31 m against 77.36 m with the refined one), and the main branch
/// begins LiftOff, LaunchTubeExit, then stage 1's water. Each of the four runs must gain
/// at least 10 %.
#[test]
fn the_tube_raises_the_apogee_of_a_rocket_it_fits() {
    let on_tube = rocket().with_launcher(tube(0.015, 0.3, 0.0)).unwrap();
    for (model, integrator) in ALL {
        let s = settings(model, integrator);
        let bare = simulate(&rocket(), &env(), &s).unwrap().summary;
        let f = simulate(&on_tube, &env(), &s).unwrap().summary;
        assert!(
            f.apogee_m > 1.1 * bare.apogee_m,
            "{model:?} {integrator:?}: {} m on the tube, {} m without",
            f.apogee_m,
            bare.apogee_m
        );
        let kinds: Vec<_> = f.branches[0].events.iter().map(|e| e.kind).collect();
        assert_eq!(
            kinds[..3],
            [
                EventKind::LiftOff,
                EventKind::LaunchTubeExit,
                EventKind::WaterDepleted
            ],
            "{model:?} {integrator:?}"
        );
        assert!(f.warnings.is_empty(), "{:?}", f.warnings);
    }
}

/// The record shows the tube: the firing stage's label is `launch-tube` until the exit,
/// its pressure falls along the gas law, no water leaves, and the thrust is the tube's
/// force `(P − P_a) A_o`.
#[test]
fn the_record_shows_the_tube_phase() {
    let launcher = tube(0.015, 0.3, 0.0);
    let r = rocket().with_launcher(launcher).unwrap();
    // On a 1 ms grid: the tube phase (77 ms) is three dopri5 steps.
    let grid = SimulationSettings {
        output_interval: Some(1e-3),
        ..settings(ModelKind::Refined, IntegratorKind::Dopri5)
    };
    let f = simulate(&r, &env(), &grid).unwrap();
    let b = &f.record.branches[0];
    let a_o = launcher.tube.unwrap().outer_area();
    let on_tube: Vec<_> = (0..b.samples().len())
        .filter(|&i| b.stage(i, 0).is_some_and(|s| s.label() == "launch-tube"))
        .collect();
    assert!(on_tube.len() > 70, "{} samples on the tube", on_tube.len());
    let water0 = b.stage(0, 0).unwrap().water_volume_m3;
    for w in on_tube.windows(2) {
        let (s0, s1) = (b.stage(w[0], 0).unwrap(), b.stage(w[1], 0).unwrap());
        assert!(s1.pressure_pa < s0.pressure_pa);
        assert_eq!(s1.water_volume_m3, water0);
    }
    for &i in &on_tube {
        let sample = b.samples()[i];
        let p = b.stage(i, 0).unwrap().pressure_pa;
        let force = (p - env().ambient_pressure) * a_o;
        assert!((sample.thrust_n - force).abs() < 1e-9 * force, "{i}");
        assert_eq!(sample.mass_flow_kg_s, 0.0);
    }
}

/// A valve whose DP the tube's falling pressure reaches parts the stages on the tube: the
/// upper stage flies off the tube's gas, the first stage slides on up it and fires after
/// its own exit (a warning says so).
#[test]
fn a_separation_on_the_tube_is_warned() {
    let r = Rocket::from_specs("small DP", vec![spec(0), spec(1)], &[2_000.0])
        .unwrap()
        .with_launcher(tube(0.015, 0.3, 0.0))
        .unwrap();
    for (model, integrator) in ALL {
        let f = simulate(&r, &env(), &settings(model, integrator))
            .unwrap()
            .summary;
        assert!(
            f.has_warning(WarningKind::SeparationOnLaunchTube),
            "{model:?} {integrator:?}: {:?}",
            f.warnings
        );
        let main: Vec<_> = f.branches[0].events.iter().map(|e| e.kind).collect();
        assert_eq!(main[..2], [EventKind::LiftOff, EventKind::Separation]);
        assert!(!main.contains(&EventKind::LaunchTubeExit));
        let spent: Vec<_> = f.branches[1].events.iter().map(|e| e.kind).collect();
        assert_eq!(
            spent[..3],
            [
                EventKind::Separation,
                EventKind::LaunchTubeExit,
                EventKind::WaterDepleted
            ]
        );
    }
}

/// A tube whose force cannot lift the rocket leaves it on the pad, with a warning; a tube
/// that does not fit is refused naming its key.
#[test]
fn weak_and_misfit_tubes() {
    let heavy = Rocket::from_specs(
        "heavy",
        vec![
            StageSpec {
                dry_mass: 50.0,
                ..spec(0)
            },
            spec(1),
        ],
        &[3.75 * ATM],
    )
    .unwrap()
    .with_launcher(tube(0.005, 0.3, 0.0))
    .unwrap();
    let f = simulate(&heavy, &env(), &SimulationSettings::default()).unwrap();
    assert!(f.summary.has_warning(WarningKind::NoLiftOff));
    assert_eq!(f.summary.apogee_m, 0.0);

    let wide = rocket().with_launcher(tube(0.019, 0.3, 0.0)).unwrap_err();
    assert_eq!(wide.field, "launcher.tube_outer_area", "{wide}");
    let long = rocket().with_launcher(tube(0.018, 8.0, 0.0)).unwrap_err();
    assert_eq!(long.field, "launcher.tube_length", "{long}");
    for (spec, field) in [
        (
            LaunchTubeSpec {
                outer_area: -1e-4,
                length: 0.3,
                gas_volume: 0.0,
            },
            "launcher.tube_outer_area",
        ),
        (
            LaunchTubeSpec {
                outer_area: 1e-4,
                length: f64::NAN,
                gas_volume: 0.0,
            },
            "launcher.tube_length",
        ),
        (
            LaunchTubeSpec {
                outer_area: 1e-4,
                length: 0.3,
                gas_volume: -1e-6,
            },
            "launcher.gas_volume",
        ),
    ] {
        let e = LaunchTube::new(spec).unwrap_err();
        assert_eq!(e.field, field, "{e}");
        assert!(!e.allowed.is_empty());
    }
}
