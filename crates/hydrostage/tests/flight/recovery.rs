//! Parachutes (`docs/models/launch-and-recovery.md`): terminal descent, each deployment
//! rule at its instant, the events of both branches, the warnings, the closed-form coast
//! under an open canopy, and bad values.

use hydrostage::{
    simulate, Deploy, Event, EventKind, IntegratorKind, ModelKind, Parachute, ParachuteSpec,
    Rocket, SimulationSettings, Stage, WarningKind,
};

use crate::support::{env, spec};

fn chute(diameter: f64, deploy: Deploy, delay: f64) -> Parachute {
    Parachute::new(ParachuteSpec {
        drag_coefficient: 1.5,
        area: std::f64::consts::PI * diameter * diameter / 4.0,
        deploy,
        delay,
        inflation_time: 0.2,
        max_deploy_speed: None,
    })
    .unwrap()
}

fn settings(model: ModelKind, integrator: IntegratorKind) -> SimulationSettings {
    SimulationSettings {
        model,
        integrator,
        ..SimulationSettings::default()
    }
}

/// Table 1 with a parachute on each stage: stage 1's 0.3 s after it drops away, stage
/// 2's at its apogee.
fn table1_with_chutes(first: Parachute, second: Parachute) -> Rocket {
    let stages = vec![
        Stage::new(spec(0)).unwrap().with_parachute(first),
        Stage::new(spec(1)).unwrap().with_parachute(second),
    ];
    let valves = hydrostage::Rocket::chang_weng_table1().valves().to_vec();
    Rocket::new("Table 1 with parachutes", stages, valves).unwrap()
}

fn single_with(p: Parachute) -> Rocket {
    Rocket::single("single", Stage::new(spec(1)).unwrap().with_parachute(p))
}

fn find(events: &[Event], kind: EventKind) -> Event {
    *events
        .iter()
        .find(|e| e.kind == kind)
        .unwrap_or_else(|| panic!("no {kind:?} in {events:?}"))
}

/// A body falling long enough under a fully open canopy lands at
/// `v_t = √(2 m g / (ρ (C_D A + C_D,p A_p)))`, m its mass then (the record's), for both
/// models and integrators. Tolerance 0.5 % (the issue's); the fall from Table 1's second
/// stage's apogee (some 60 m) under a 30 cm canopy reaches v_t within a few metres.
#[test]
fn terminal_descent_under_a_canopy() {
    let p = chute(0.3, Deploy::Apogee, 0.0);
    let r = single_with(p);
    let e = env();
    for model in [ModelKind::ChangWeng, ModelKind::Refined] {
        for integrator in [IntegratorKind::Euler, IntegratorKind::Dopri5] {
            let f = simulate(&r, &e, &settings(model, integrator)).unwrap();
            let b = &f.summary.branches[0];
            let mass = f.record.branches[0].samples().last().unwrap().mass_kg;
            let s = r.stages()[0].spec();
            let area = s.drag_coefficient * s.outer_area + p.drag_area();
            let v_t = (2.0 * mass * e.gravity / (e.air_density * area)).sqrt();
            let landing = b.landing_speed_m_s.unwrap();
            assert!(
                (landing / v_t - 1.0).abs() < 5e-3,
                "{model:?} {integrator:?}: {landing} m/s against v_t {v_t} m/s"
            );
            assert!(b.landed && landing < 6.0);
        }
    }
}

/// Each rule deploys at its instant (dopri5 locates every trigger; 1e-9 s, 1e-9 m): at
/// the apogee plus the delay, at the time after lift-off, at the height on the way down,
/// at the spent stage's separation plus its delay; the canopy opens one inflation time
/// after it deploys. Euler deploys at the first step end at or after the instant.
#[test]
fn each_rule_deploys_at_its_instant() {
    let e = env();
    let s = settings(ModelKind::Refined, IntegratorKind::Dopri5);
    let events = |p: Parachute| {
        simulate(&single_with(p), &e, &s).unwrap().summary.branches[0]
            .events
            .clone()
    };

    let ev = events(chute(0.3, Deploy::Apogee, 0.5));
    let (apogee, deployed, open) = (
        find(&ev, EventKind::Apogee),
        find(&ev, EventKind::ParachuteDeployed),
        find(&ev, EventKind::ParachuteOpen),
    );
    assert!((deployed.time_s - apogee.time_s - 0.5).abs() < 1e-9);
    assert!((open.time_s - deployed.time_s - 0.2).abs() < 1e-9);
    assert_eq!(deployed.stage, Some(1));

    let ev = events(chute(0.3, Deploy::Time { time_s: 2.5 }, 0.25));
    let lift = find(&ev, EventKind::LiftOff);
    assert!((find(&ev, EventKind::ParachuteDeployed).time_s - lift.time_s - 2.75).abs() < 1e-9);

    let ev = events(chute(0.3, Deploy::Height { height_m: 20.0 }, 0.0));
    let d = find(&ev, EventKind::ParachuteDeployed);
    assert!(
        (d.height_m - 20.0).abs() < 1e-9 && d.velocity_m_s < 0.0,
        "{d:?}"
    );
    assert!(d.time_s > find(&ev, EventKind::Apogee).time_s);

    let r = table1_with_chutes(
        chute(0.35, Deploy::Separation, 0.3),
        chute(0.3, Deploy::Apogee, 0.0),
    );
    let f = simulate(&r, &e, &s).unwrap().summary;
    let spent = &f.branches[1].events;
    let sep = find(spent, EventKind::Separation);
    assert!((find(spent, EventKind::ParachuteDeployed).time_s - sep.time_s - 0.3).abs() < 1e-9);

    let euler = settings(ModelKind::Refined, IntegratorKind::Euler);
    let f = simulate(&single_with(chute(0.3, Deploy::Apogee, 0.5)), &e, &euler).unwrap();
    let ev = &f.summary.branches[0].events;
    let late = find(ev, EventKind::ParachuteDeployed).time_s - find(ev, EventKind::Apogee).time_s;
    assert!((0.5..0.5 + 1.5 * euler.dt).contains(&late), "{late}");
}

/// The event sequence per branch for Table 1 with parachutes on both stages, under both
/// models and integrators: the main body (the upper stage after separation) deploys at its
/// apogee and lands; the spent first stage deploys 0.3 s after it drops away, then
/// reaches its own apogee and lands; both land slowly (under 6 m/s; 4.4 and 4.7 m/s).
#[test]
fn both_branches_come_down_under_their_canopies() {
    let r = table1_with_chutes(
        chute(0.35, Deploy::Separation, 0.3),
        chute(0.35, Deploy::Apogee, 0.0),
    );
    use EventKind::*;
    for model in [ModelKind::ChangWeng, ModelKind::Refined] {
        for integrator in [IntegratorKind::Euler, IntegratorKind::Dopri5] {
            let f = simulate(&r, &env(), &settings(model, integrator))
                .unwrap()
                .summary;
            let kinds = |i: usize| -> Vec<(EventKind, Option<usize>)> {
                f.branches[i]
                    .events
                    .iter()
                    .map(|e| (e.kind, e.stage))
                    .collect()
            };
            assert_eq!(
                kinds(0),
                [
                    (LiftOff, None),
                    (WaterDepleted, Some(1)),
                    (Separation, Some(1)),
                    (WaterDepleted, Some(2)),
                    (AirDepleted, Some(2)),
                    (Apogee, None),
                    (ParachuteDeployed, Some(2)),
                    (ParachuteOpen, Some(2)),
                    (Landing, None),
                ],
                "{model:?} {integrator:?}"
            );
            assert_eq!(
                kinds(1),
                [
                    (Separation, Some(1)),
                    (AirDepleted, Some(1)),
                    (ParachuteDeployed, Some(1)),
                    (ParachuteOpen, Some(1)),
                    (Apogee, None),
                    (Landing, None),
                ],
                "{model:?} {integrator:?}"
            );
            for b in &f.branches {
                let v = b.landing_speed_m_s.unwrap();
                assert!(v < 6.0, "{model:?} {integrator:?} {}: {v} m/s", b.name);
            }
            assert!(f.warnings.is_empty(), "{:?}", f.warnings);
        }
    }
}

/// The warnings: a deployment faster than `max_deploy_speed`, one while the body still
/// fires, and a canopy whose height is above the apogee (it never deploys: the body
/// lands at the speed of its own drag).
#[test]
fn deployment_warnings() {
    let s = settings(ModelKind::Refined, IntegratorKind::Dopri5);
    let fast = Parachute::new(ParachuteSpec {
        max_deploy_speed: Some(10.0),
        ..*chute(0.3, Deploy::Time { time_s: 1.0 }, 0.0).spec()
    })
    .unwrap();
    let f = simulate(&single_with(fast), &env(), &s).unwrap().summary;
    assert!(
        f.has_warning(WarningKind::FastDeployment),
        "{:?}",
        f.warnings
    );
    assert!(!f.has_warning(WarningKind::DeploymentWhileFiring));

    let early = chute(0.3, Deploy::Time { time_s: 0.01 }, 0.0);
    let f = simulate(&single_with(early), &env(), &s).unwrap().summary;
    assert!(
        f.has_warning(WarningKind::DeploymentWhileFiring),
        "{:?}",
        f.warnings
    );

    let high = chute(0.3, Deploy::Height { height_m: 1000.0 }, 0.0);
    let f = simulate(&single_with(high), &env(), &s).unwrap().summary;
    assert!(
        f.has_warning(WarningKind::ParachuteNotDeployed),
        "{:?}",
        f.warnings
    );
    assert!(f.branches[0].landing_speed_m_s.unwrap() > 15.0);
    // A single stage never separates: its separation rule never comes.
    let never = chute(0.3, Deploy::Separation, 0.0);
    let f = simulate(&single_with(never), &env(), &s).unwrap().summary;
    assert!(f.has_warning(WarningKind::ParachuteNotDeployed));
}

/// Under a fully open canopy the coast is still flown in closed form, and gives the
/// integrated descent's landing: time and speed within 1e-9 relative, both flown at
/// rtol = atol = 1e-10 (at the default 3e-6 the integrated descent's own error is of the
/// order of that tolerance; measured here: 1e-11).
#[test]
fn the_closed_form_coast_flies_under_an_open_canopy() {
    let r = single_with(chute(0.3, Deploy::Apogee, 0.0));
    let closed = SimulationSettings {
        rtol: Some(1e-10),
        atol: Some(1e-10),
        ..settings(ModelKind::Refined, IntegratorKind::Dopri5)
    };
    let stepped = SimulationSettings {
        analytic_coast: false,
        ..closed
    };
    let a = simulate(&r, &env(), &closed).unwrap().summary;
    let b = simulate(&r, &env(), &stepped).unwrap().summary;
    assert!(a.stats.analytic_phases >= 2, "{:?}", a.stats);
    assert_eq!(b.stats.analytic_phases, 0);
    let (la, lb) = (&a.branches[0], &b.branches[0]);
    assert!(
        (la.end_time_s / lb.end_time_s - 1.0).abs() < 1e-9,
        "{} {}",
        la.end_time_s,
        lb.end_time_s
    );
    let (va, vb) = (la.landing_speed_m_s.unwrap(), lb.landing_speed_m_s.unwrap());
    assert!((va / vb - 1.0).abs() < 1e-9, "{va} {vb}");
}

/// Bad values are refused naming the field and what is allowed.
#[test]
fn bad_parachutes_are_refused() {
    let good = *chute(0.3, Deploy::Apogee, 0.0).spec();
    let cases: [(ParachuteSpec, &str); 7] = [
        (
            ParachuteSpec {
                drag_coefficient: 0.0,
                ..good
            },
            "parachute.drag_coefficient",
        ),
        (ParachuteSpec { area: -1.0, ..good }, "parachute.area"),
        (
            ParachuteSpec {
                deploy: Deploy::Time { time_s: f64::NAN },
                ..good
            },
            "parachute.time",
        ),
        (
            ParachuteSpec {
                deploy: Deploy::Height { height_m: -5.0 },
                ..good
            },
            "parachute.height",
        ),
        (
            ParachuteSpec {
                delay: -0.1,
                ..good
            },
            "parachute.delay",
        ),
        (
            ParachuteSpec {
                inflation_time: f64::INFINITY,
                ..good
            },
            "parachute.inflation_time",
        ),
        (
            ParachuteSpec {
                max_deploy_speed: Some(0.0),
                ..good
            },
            "parachute.max_deploy_speed",
        ),
    ];
    for (spec, field) in cases {
        let e = Parachute::new(spec).unwrap_err();
        assert_eq!(e.field, field, "{e}");
        assert!(!e.allowed.is_empty());
    }
}
