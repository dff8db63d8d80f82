//! The flight in three dimensions (issue 16): a drag-free coast against its closed form,
//! the rail's release against the work of the along-rail force, the symmetry of the launch
//! azimuth and the wind, the events of an angled two-stage flight with a parachute, and the
//! rail's warnings.

use hydrostage::physics::wind::WindProfile;
use hydrostage::{
    simulate, simulate_summary, Deploy, EventKind, FlightSummary, IntegratorKind, LaunchTube,
    LaunchTubeSpec, Launcher, ModelKind, Parachute, ParachuteSpec, Rocket, SimulationSettings,
    Stage, StageSpec, WarningKind, Wind,
};

use crate::support::{env, rocket, single, spec};

fn angled(elevation_deg: f64, azimuth_deg: f64, rail: f64) -> Launcher {
    Launcher {
        elevation: elevation_deg.to_radians(),
        azimuth: azimuth_deg.to_radians(),
        rail_length: rail,
        ..Launcher::default()
    }
}

fn dopri5(model: ModelKind) -> SimulationSettings {
    SimulationSettings {
        model,
        integrator: IntegratorKind::Dopri5,
        ..SimulationSettings::default()
    }
}

fn wind(speed: f64, from_deg: f64) -> hydrostage::Environment {
    hydrostage::Environment {
        wind: Wind {
            speed,
            direction: from_deg.to_radians(),
            reference_height: 10.0,
            profile: WindProfile::Uniform,
        },
        ..env()
    }
}

/// A drag-free coast from the burnout's position and velocity vector is the parabola:
/// apogee `z0 + vz²/2g`, landing after `(vz + √(vz² + 2 g z0))/g`, at `x0 + vx t`,
/// `y0 + vy t`. Table 1's upper stage alone without drag, at 60° towards 30°, off a 0.5 m
/// rail 1.5 m above the landing plane, under both models with dopri5 (which integrates a
/// quadratic path exactly, and locates the events to a few ulps): every figure to 1e-9
/// relative (the issue's).
#[test]
fn a_drag_free_coast_is_the_parabola() {
    let e = env();
    let g = e.gravity;
    let r = single(StageSpec {
        drag_coefficient: 0.0,
        ..spec(1)
    })
    .with_launcher(Launcher {
        pad_height: 1.5,
        ..angled(60.0, 30.0, 0.5)
    })
    .unwrap();
    for model in [ModelKind::ChangWeng, ModelKind::Refined] {
        let f = simulate(&r, &e, &dopri5(model)).unwrap();
        let main = &f.summary.branches[0];
        let burnout = main
            .events
            .iter()
            .find(|ev| ev.kind == EventKind::AirDepleted)
            .unwrap();
        let b = f.record.branches[0]
            .samples()
            .iter()
            .find(|s| s.time_s == burnout.time_s)
            .unwrap();
        let (vx, vy, vz) = (b.vx_m_s, b.vy_m_s, b.velocity_m_s);
        assert!(vz > 0.0 && vx > 0.0 && vy > 0.0, "{b:?}");
        let close = |what: &str, got: f64, want: f64| {
            assert!(
                (got - want).abs() <= 1e-9 * want.abs().max(1.0),
                "{model:?} {what}: {got} against {want}"
            );
        };
        close("apogee", main.apogee_m, b.height_m + vz * vz / (2.0 * g));
        close("apogee time", main.apogee_time_s, b.time_s + vz / g);
        let fall = (vz + (vz * vz + 2.0 * g * b.height_m).sqrt()) / g;
        close("landing time", main.end_time_s, b.time_s + fall);
        close("landing x", main.landing_x_m.unwrap(), b.x_m + vx * fall);
        close("landing y", main.landing_y_m.unwrap(), b.y_m + vy * fall);
        let (x, y) = (b.x_m + vx * fall, b.y_m + vy * fall);
        close("range", main.range_m.unwrap(), x.hypot(y));
        close("bearing", main.bearing_deg.unwrap(), 30.0);
        let speed = (vx * vx + vy * vy + (vz * vz + 2.0 * g * b.height_m)).sqrt();
        close("landing speed", main.landing_speed_m_s.unwrap(), speed);
    }
}

/// A rail releases at the speed the along-rail force gives. Table 1 without drag on a
/// 0.3 m launch tube of 15 mm inside a 0.3 m rail at 50°: the tube's gas alone pushes the
/// stack along the rail, and at its end `½ M v² = P0 V0^n (V1^(1−n) − V0^(1−n))/(1 − n)
/// − P_a A_o L − M g sin(50°) L` (the closed form of the vertical tube with the weight's
/// share along the rail). Tolerance 1e-6 relative, the vertical tube's; the exit is 0.3 m
/// along the rail, 0.3 sin 50° m up.
#[test]
fn a_rail_releases_at_the_speed_its_force_gives() {
    let e = env();
    let tube = LaunchTube::new(LaunchTubeSpec {
        outer_area: std::f64::consts::PI * 0.015 * 0.015 / 4.0,
        length: 0.3,
        gas_volume: 0.0,
    })
    .unwrap();
    let first = StageSpec {
        drag_coefficient: 0.0,
        ..spec(0)
    };
    let r = Rocket::from_specs(
        "Table 1, no drag",
        vec![first, spec(1)],
        &[rocket().valves()[0].pressure_difference()],
    )
    .unwrap()
    .with_launcher(Launcher {
        tube: Some(tube),
        ..angled(50.0, 200.0, 0.3)
    })
    .unwrap();
    let (a, l) = (tube.outer_area(), tube.length());
    let stage = &r.stages()[0];
    let v0 = stage.air_volume() - a * l;
    let v1 = v0 + a * l;
    let sin = 50f64.to_radians().sin();
    for model in [ModelKind::ChangWeng, ModelKind::Refined] {
        let f = simulate(&r, &e, &dopri5(model)).unwrap();
        let n = e.heat_capacity_ratio;
        let mass = f.record.branches[0].samples()[0].mass_kg;
        let work = stage.pressure() * v0.powf(n) * (v1.powf(1.0 - n) - v0.powf(1.0 - n))
            / (1.0 - n)
            - e.ambient_pressure * a * l
            - mass * e.gravity * sin * l;
        let expected = (2.0 * work / mass).sqrt();
        let exit = f.summary.branches[0]
            .events
            .iter()
            .find(|ev| ev.kind == EventKind::RailExit)
            .unwrap();
        let rel = (exit.speed_m_s - expected).abs() / expected;
        assert!(
            rel < 1e-6,
            "{model:?}: {} against {expected}",
            exit.speed_m_s
        );
        assert_eq!(f.summary.rail_exit_speed_m_s, Some(exit.speed_m_s));
        assert!((exit.height_m - l * sin).abs() < 1e-9, "{}", exit.height_m);
        assert!((exit.velocity_m_s - exit.speed_m_s * sin).abs() < 1e-9 * expected);
    }
}

/// Turning the launch azimuth and the wind's direction together by any angle turns the
/// landing point of every branch by that angle about the pad, and leaves the apogees and
/// times. Table 1 (refined, dopri5 at rtol = atol = 1e-11) at 70° off a 1 m rail in a
/// 3 m/s wind blowing across the launch; turned by 90°, 137° and 300°. Tolerance 1e-8 of
/// the range (the runs step differently: the error test takes each axis's component on
/// its own, so the steps are not the same when the axes are turned; each run is within
/// its tolerance of its path, and the figures move by up to some hundred times it when
/// the steps change).
#[test]
fn turning_the_launch_and_the_wind_turns_the_landing() {
    let s = SimulationSettings {
        rtol: Some(1e-11),
        atol: Some(1e-11),
        ..dopri5(ModelKind::Refined)
    };
    let fly = |turn: f64| {
        let r = rocket().with_launcher(angled(70.0, turn, 1.0)).unwrap();
        simulate_summary(&r, &wind(3.0, 90.0 + turn), &s).unwrap()
    };
    let base = fly(0.0);
    for turn in [90.0, 137.0, 300.0_f64] {
        let f = fly(turn);
        let (sin, cos) = turn.to_radians().sin_cos();
        for (b0, b) in base.branches.iter().zip(&f.branches) {
            let (x0, y0) = (b0.landing_x_m.unwrap(), b0.landing_y_m.unwrap());
            // Clockwise from north by `turn`: east' = east cos + north sin, north' =
            // north cos − east sin.
            let (x, y) = (x0 * cos + y0 * sin, y0 * cos - x0 * sin);
            let range = b0.range_m.unwrap();
            assert!(range > 10.0, "{} lands {range} m out", b0.name);
            let tol = 1e-8 * range;
            let (gx, gy) = (b.landing_x_m.unwrap(), b.landing_y_m.unwrap());
            assert!(
                (gx - x).abs() < tol && (gy - y).abs() < tol,
                "{} turned {turn}°: ({gx}, {gy}) against ({x}, {y})",
                b.name
            );
            assert!((b.range_m.unwrap() - range).abs() < tol);
            assert!((b.apogee_m - b0.apogee_m).abs() < 1e-8 * b0.apogee_m);
            assert!((b.end_time_s - b0.end_time_s).abs() < 1e-8 * b0.end_time_s);
        }
    }
}

/// Table 1 at 75° towards the east off a 0.2 m rail, with a parachute on the upper stage
/// at its apogee and one on the spent stage 0.2 s after it drops away: the main body's
/// events come in the flight's order, the rail's exit, stage 1's water, the separation
/// (in stage 1's air phase, which the spent stage ends on its own branch), stage 2's water
/// and air, the
/// apogee as the highest point (its height the apogee, its vertical velocity 0), the
/// canopy, the landing on the landing plane (z = 0) east of the pad; the spent stage's
/// from its separation to its landing; both models, both integrators.
#[test]
fn an_angled_two_stage_flight_with_a_parachute_has_its_events_in_order() {
    let chute = |deploy, delay| {
        Parachute::new(ParachuteSpec {
            drag_coefficient: 1.5,
            area: 0.1,
            deploy,
            delay,
            inflation_time: 0.2,
            max_deploy_speed: None,
        })
        .unwrap()
    };
    let stages = vec![
        Stage::new(spec(0))
            .unwrap()
            .with_parachute(chute(Deploy::Separation, 0.2)),
        Stage::new(spec(1))
            .unwrap()
            .with_parachute(chute(Deploy::Apogee, 0.0)),
    ];
    let r = Rocket::new("angled, parachutes", stages, rocket().valves().to_vec())
        .unwrap()
        .with_launcher(angled(75.0, 90.0, 0.2))
        .unwrap();
    use EventKind::*;
    for model in [ModelKind::ChangWeng, ModelKind::Refined] {
        for integrator in [IntegratorKind::Euler, IntegratorKind::Dopri5] {
            let s = SimulationSettings {
                model,
                integrator,
                ..SimulationSettings::default()
            };
            let f: FlightSummary = simulate_summary(&r, &env(), &s).unwrap();
            let what = format!("{model:?} {integrator:?}");
            assert!(f.warnings.is_empty(), "{what}: {:?}", f.warnings);
            let main = &f.branches[0];
            let kinds: Vec<_> = main.events.iter().map(|e| (e.kind, e.stage)).collect();
            assert_eq!(
                kinds,
                [
                    (LiftOff, None),
                    (RailExit, None),
                    (WaterDepleted, Some(1)),
                    (Separation, Some(1)),
                    (WaterDepleted, Some(2)),
                    (AirDepleted, Some(2)),
                    (Apogee, None),
                    (ParachuteDeployed, Some(2)),
                    (ParachuteOpen, Some(2)),
                    (Landing, None),
                ],
                "{what}"
            );
            let apogee = main.events.iter().find(|e| e.kind == Apogee).unwrap();
            assert!((apogee.height_m - main.apogee_m).abs() < 1e-9 * main.apogee_m);
            // Dopri5 locates the apogee (vz = 0 to rounding); Euler takes it at the end of
            // the step in which vz turned, within a step's g dt.
            let vz_tol = match integrator {
                IntegratorKind::Dopri5 => 1e-9,
                IntegratorKind::Euler => env().gravity * s.dt * 1.01,
            };
            assert!(apogee.velocity_m_s.abs() <= vz_tol, "{what}: {apogee:?}");
            let landing = main.events.last().unwrap();
            assert_eq!(landing.height_m, 0.0);
            assert!(landing.x_m > 1.0 && main.range_m.unwrap() > 1.0, "{what}");
            assert!((main.bearing_deg.unwrap() - 90.0).abs() < 1e-6, "{what}");
            let spent = &f.branches[1];
            let kinds: Vec<_> = spent.events.iter().map(|e| (e.kind, e.stage)).collect();
            assert_eq!(
                kinds,
                [
                    (Separation, Some(1)),
                    (AirDepleted, Some(1)),
                    (ParachuteDeployed, Some(1)),
                    (ParachuteOpen, Some(1)),
                    (Apogee, None),
                    (Landing, None),
                ],
                "{what}"
            );
            assert!(spent.landed && spent.range_m.unwrap() > 1.0, "{what}");
            assert!(main.events.windows(2).all(|w| w[0].time_s <= w[1].time_s));
        }
    }
}

/// The rail's warnings: a rocket that leaves a 5 cm rail at less than 10 m/s, one that
/// leaves a good rail with a crosswind over a fifth of its speed, and an angled launch
/// with no rail at all are each warned (and fly); Table 1 off a 1 m rail at 80° in calm
/// air is not.
#[test]
fn slow_or_windy_rail_exits_are_warned() {
    let s = dopri5(ModelKind::Refined);
    let warned = |r: &Rocket, e: &hydrostage::Environment| {
        simulate_summary(r, e, &s)
            .unwrap()
            .has_warning(WarningKind::LowRailExitSpeed)
    };
    let on = |l: Launcher| rocket().with_launcher(l).unwrap();
    let short = on(angled(80.0, 0.0, 0.05));
    let f = simulate_summary(&short, &env(), &s).unwrap();
    assert!(
        f.rail_exit_speed_m_s.unwrap() < 10.0,
        "{:?}",
        f.rail_exit_speed_m_s
    );
    assert!(warned(&short, &env()));
    let good = on(angled(80.0, 0.0, 1.0));
    assert!(!warned(&good, &env()));
    // A 9 m/s wind from the east across a rail pointing north: the rocket leaves at some
    // 26 m/s, the air's flow some 19° off the rail.
    assert!(warned(&good, &wind(9.0, 90.0)));
    assert!(warned(&on(angled(80.0, 0.0, 0.0)), &env()));
    assert!(!warned(&rocket(), &env()));
}
