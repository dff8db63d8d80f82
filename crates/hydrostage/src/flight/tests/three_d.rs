//! The three-dimensional flight's general path held to the vertical one, and a coast in a
//! uniform wind against the same coast in calm air.

use crate::flight::frame::{Frame, GENERAL};
use crate::flight::motion::Motion;
use crate::flight::system::{PhaseSystem, Watch};
use crate::models::state::{compose_3d, tank_of, HEIGHT, VX, X, Y};
use crate::models::{Model, Phase, Segment};
use crate::ode::dopri5::Dopri5;
use crate::ode::{Integrator, Observer, SolverStats, Span, StateVec, Stop, MAX_EVENTS};
use crate::physics::wind::WindProfile;
use crate::vehicle::{Deploy, Parachute, ParachuteSpec, Wind};
use crate::{
    simulate, BranchSummary, Environment, FlightSummary, IntegratorKind, LaunchTube,
    LaunchTubeSpec, Launcher, ModelKind, Rocket, SimulationSettings,
};

/// `a` and `b` within `tol` relative (of at least 1).
#[track_caller]
fn near(what: &str, a: f64, b: f64, tol: f64) {
    assert!(
        (a - b).abs() <= tol * a.abs().max(b.abs()).max(1.0),
        "{what}: {a} against {b}"
    );
}

fn branch_figures(b: &BranchSummary) -> Vec<(String, f64)> {
    let mut v = vec![
        ("apogee_m".into(), b.apogee_m),
        ("apogee_time_s".into(), b.apogee_time_s),
        ("max_velocity_m_s".into(), b.max_velocity_m_s),
        ("max_acceleration_m_s2".into(), b.max_acceleration_m_s2),
        (
            "max_acceleration_1ms_m_s2".into(),
            b.max_acceleration_1ms_m_s2,
        ),
        ("end_time_s".into(), b.end_time_s),
        (
            "landing_speed_m_s".into(),
            b.landing_speed_m_s.unwrap_or(-1.0),
        ),
        ("range_m".into(), b.range_m.unwrap_or(-1.0)),
    ];
    for (i, e) in b.events.iter().enumerate() {
        v.push((format!("event {i} {:?} time", e.kind), e.time_s));
        v.push((format!("event {i} {:?} height", e.kind), e.height_m));
        v.push((format!("event {i} {:?} velocity", e.kind), e.velocity_m_s));
    }
    v
}

/// Every figure of `a` and `b` within `tol`, and the same events and warnings.
#[track_caller]
fn same_flight(what: &str, a: &FlightSummary, b: &FlightSummary, tol: f64) {
    assert_eq!(a.branches.len(), b.branches.len(), "{what}");
    assert_eq!(
        a.warnings.iter().map(|w| w.kind).collect::<Vec<_>>(),
        b.warnings.iter().map(|w| w.kind).collect::<Vec<_>>(),
        "{what}"
    );
    for (x, y) in a.branches.iter().zip(&b.branches) {
        let (fx, fy) = (branch_figures(x), branch_figures(y));
        assert_eq!(fx.len(), fy.len(), "{what} {}: events", x.name);
        for ((name, u), (_, v)) in fx.iter().zip(&fy) {
            near(&format!("{what} {} {name}", x.name), *u, *v, tol);
        }
    }
}

fn with_general<T>(f: impl FnOnce() -> T) -> T {
    GENERAL.with(|g| g.set(true));
    let r = f();
    GENERAL.with(|g| g.set(false));
    r
}

/// Table 1 with a launch tube, and with parachutes on both stages.
fn rockets() -> Vec<(&'static str, Rocket)> {
    let tube = Launcher::with_tube(
        LaunchTube::new(LaunchTubeSpec {
            outer_area: 1.7e-4,
            length: 0.3,
            gas_volume: 0.0,
        })
        .unwrap(),
    );
    let table1 = Rocket::chang_weng_table1();
    let chute = |deploy| {
        Parachute::new(ParachuteSpec {
            drag_coefficient: 1.5,
            area: 0.2,
            deploy,
            delay: 0.3,
            inflation_time: 0.2,
            max_deploy_speed: None,
        })
        .unwrap()
    };
    let stages = vec![
        table1.stages()[0]
            .clone()
            .with_parachute(chute(Deploy::Separation)),
        table1.stages()[1]
            .clone()
            .with_parachute(chute(Deploy::Apogee)),
    ];
    let chuted = Rocket::new("Table 1 with parachutes", stages, table1.valves().to_vec()).unwrap();
    vec![
        ("Table 1", Rocket::chang_weng_table1()),
        (
            "Table 1 on a tube",
            Rocket::chang_weng_table1().with_launcher(tube).unwrap(),
        ),
        ("Table 1 with parachutes", chuted),
    ]
}

/// A vertical launch in calm air flown by the general three-dimensional path (the view
/// along the axis, the rates put back in three dimensions) gives every figure of the
/// one-dimensional flight to within 1e-9 relative (the tolerance): under both
/// models and both integrators, with a launch tube and with parachutes, and on a pad
/// 2 m up (every height 2 m more).
#[test]
fn the_general_path_flies_a_vertical_launch_as_the_vertical_one() {
    let env = Environment::default();
    for (name, rocket) in rockets() {
        for model in [ModelKind::ChangWeng, ModelKind::Refined] {
            for integrator in [IntegratorKind::Euler, IntegratorKind::Dopri5] {
                let s = SimulationSettings {
                    model,
                    integrator,
                    ..SimulationSettings::default()
                };
                let what = format!("{name}, {model:?}, {integrator:?}");
                let one = simulate(&rocket, &env, &s).unwrap().summary;
                let general = with_general(|| simulate(&rocket, &env, &s))
                    .unwrap()
                    .summary;
                same_flight(&what, &one, &general, 1e-9);
                assert!(general.branches.iter().all(|b| b.range_m == Some(0.0)));
            }
        }
    }
    // On a pad above the landing plane every height is the pad's more, to rounding.
    let s = SimulationSettings::default();
    let rocket = Rocket::chang_weng_table1();
    let raised = rocket
        .clone()
        .with_launcher(Launcher {
            pad_height: 2.0,
            ..Launcher::default()
        })
        .unwrap();
    let low = simulate(&rocket, &env, &s).unwrap().summary;
    for general in [false, true] {
        GENERAL.with(|g| g.set(general));
        let high = simulate(&raised, &env, &s).unwrap().summary;
        GENERAL.with(|g| g.set(false));
        near(
            "apogee on a 2 m pad",
            high.apogee_m,
            low.apogee_m + 2.0,
            1e-9,
        );
        let burn = |f: &FlightSummary| f.burnout.unwrap();
        near(
            "burnout",
            burn(&high).height_m,
            burn(&low).height_m + 2.0,
            1e-9,
        );
        near("burnout time", burn(&high).time_s, burn(&low).time_s, 1e-9);
        assert!(high.flight_time_s > low.flight_time_s);
    }
}

/// No observer: the coast's end is all the test needs.
struct Quiet;
impl<O> Observer<O> for Quiet {
    fn step(&mut self, _t: f64, _y: &StateVec, _dy: &StateVec, _out: Option<&O>) {}
    fn wants_output(&self) -> bool {
        false
    }
}

/// A body with drag in a uniform wind drifts with the wind: its motion relative to the
/// air is the calm air's. Table 1's upper stage coasts from 20 m up at (12, −5, 15) m/s
/// relative to the air, in calm air and in a uniform 6 m/s wind from 250°; in the wind its
/// landing comes at the same time, at the calm landing point moved by the wind's velocity
/// times the flight time. Tolerance 1e-9 relative (dopri5 at 1e-12: the two runs step
/// differently, each within 1e-12 of the exact path).
#[test]
fn a_coast_in_a_uniform_wind_drifts_with_it() {
    let rocket = Rocket::chang_weng_table1();
    let calm_env = Environment::default();
    let windy_env = Environment {
        wind: Wind {
            speed: 6.0,
            direction: 250f64.to_radians(),
            reference_height: 10.0,
            profile: WindProfile::Uniform,
        },
        ..calm_env
    };
    let settings = SimulationSettings {
        model: ModelKind::Refined,
        integrator: IntegratorKind::Dopri5,
        ..SimulationSettings::default()
    };
    let model = crate::flight::refined_model(&settings, &calm_env);
    let stage = &rocket.stages()[1];
    let tank = model.initial_tank(stage, &calm_env);
    let air = [12.0, -5.0, 15.0];
    let fly = |env: &Environment| {
        // A rail off the vertical: a vertical one in calm air would be the vertical
        // flight's frame, which has no horizontal motion (the rail's direction plays no
        // part in free flight).
        let launcher = Launcher {
            elevation: 1.0,
            ..Launcher::default()
        };
        let frame = Frame::new(&launcher, env);
        let [we, wn] = frame.air_at(20.0);
        let seg = Segment {
            stage,
            env,
            payload_mass: 0.0,
            prepared: &model.prepare(stage, env),
        };
        let mut watches = [Watch::Landing; MAX_EVENTS];
        watches[0] = Watch::Landing;
        let sys = PhaseSystem {
            model: &model,
            frame: &frame,
            seg,
            regime: model.regime(Phase::Coast),
            motion: Motion::Free,
            above: None,
            watches,
            n_watches: 1,
            tube: None,
            canopy: (0.0, 0.0),
            half_rho: 0.5 * env.air_density,
            coast: None,
        };
        let span = Span {
            t0: 0.0,
            y0: compose_3d([0.0, 0.0, 20.0], [air[0] + we, air[1] + wn, air[2]], &tank),
            t_end: 60.0,
            max_steps: 1_000_000,
            step_hint: None,
        };
        let mut stats = SolverStats::default();
        match Dopri5::new(1e-12, 1e-12).integrate(&sys, span, &mut stats, &mut Quiet) {
            Stop::Event { t, y, .. } => (t, y, [we, wn]),
            other => panic!("{other:?}"),
        }
    };
    let (tc, yc, _) = fly(&calm_env);
    let (tw, yw, [we, wn]) = fly(&windy_env);
    assert!(yc[HEIGHT].abs() < 1e-9 && yw[HEIGHT].abs() < 1e-9);
    near("landing time", tw, tc, 1e-9);
    let range = yc[X].hypot(yc[Y]);
    assert!(range > 10.0, "the calm coast flies {range} m");
    let tol = 1e-9 * range.max(1.0);
    assert!(
        (yw[X] - (yc[X] + we * tc)).abs() < tol,
        "{} {}",
        yw[X],
        yc[X] + we * tc
    );
    assert!(
        (yw[Y] - (yc[Y] + wn * tc)).abs() < tol,
        "{} {}",
        yw[Y],
        yc[Y] + wn * tc
    );
    assert!((yw[VX] - we - yc[VX]).abs() < 1e-9 * yc[VX].abs().max(1.0));
    assert_eq!(tank_of(&yw), tank_of(&yc));
}
