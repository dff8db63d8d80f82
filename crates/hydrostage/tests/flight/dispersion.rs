//! Landing dispersion in the Monte Carlo: every branch a flight has is one of the rocket's
//! [`branch_names`], the study's per-branch counts are its samples', its figures are those
//! of the points its sink saw, and (once the flight is three-dimensional) an angled launch
//! into a crosswind spreads its landings down range.

use std::f64::consts::PI;
use std::ops::ControlFlow;

use hydrostage::studies::{
    branch_names, monte_carlo, no_progress, Distribution, Draw, Landing, MonteCarloSettings,
    ParamPath, RunningDispersion, Scenario, Uncertain,
};
use hydrostage::{
    simulate_summary, Environment, IntegratorKind, Launcher, Rocket, SimulationSettings, StageSpec,
    Wind, ATM,
};

use crate::support::spec;

fn p(s: &str) -> ParamPath {
    ParamPath::parse(s).unwrap()
}

fn dopri5() -> SimulationSettings {
    SimulationSettings {
        integrator: IntegratorKind::Dopri5,
        ..SimulationSettings::default()
    }
}

/// `examples/three-stage.toml` as specs: 2 L, 1.5 L and 0.6 L bottles at 100 psi gauge,
/// valves of 3.5 and 3 atm.
fn three_stage() -> Rocket {
    let psi = 6_894.757_293_168;
    let area = |d_mm: f64| PI / 4.0 * (d_mm * 1e-3).powi(2);
    let stage =
        |dry_g: f64, bottle_l: f64, water_ml: f64, inner: f64, outer: f64, nozzle: f64| StageSpec {
            dry_mass: dry_g * 1e-3,
            bottle_volume: bottle_l * 1e-3,
            water_volume: water_ml * 1e-6,
            pressure: ATM + 100.0 * psi,
            inner_area: area(inner),
            outer_area: area(outer),
            nozzle_area: area(nozzle),
            drag_coefficient: 0.55,
            ..spec(0)
        };
    Rocket::from_specs(
        "three-stage stack",
        vec![
            stage(180.0, 2.0, 600.0, 101.4, 102.0, 21.6),
            stage(150.0, 1.5, 400.0, 89.4, 90.0, 9.0),
            stage(100.0, 0.6, 150.0, 67.4, 68.0, 4.0),
        ],
        &[3.5 * ATM, 3.0 * ATM],
    )
    .unwrap()
}

#[test]
fn every_branch_a_flight_has_is_one_of_the_rockets_branch_names() {
    // The Monte Carlo accumulates the branches `branch_names` gives; the flight names its
    // own. They must be the same names, or landings would go uncounted.
    let one = Rocket::single("one", hydrostage::Stage::new(spec(0)).unwrap());
    for (rocket, separations) in [
        (Rocket::chang_weng_table1(), 1),
        (three_stage(), 2),
        (one, 0),
    ] {
        let names = branch_names(rocket.stages().len());
        let s = simulate_summary(&rocket, &Environment::default(), &dopri5()).unwrap();
        assert_eq!(s.separations.len(), separations, "{}", rocket.name());
        let flown: Vec<&str> = s.branches.iter().map(|b| b.name.as_str()).collect();
        assert_eq!(
            flown,
            names,
            "{}: every branch flown, in order",
            rocket.name()
        );
    }
}

/// Table 1 (dopri5) with an uncertain charge and valve: a few hundred flights, and every
/// sample as its sink saw it.
fn table1_run(
    base: &Scenario,
    samples: usize,
) -> (hydrostage::studies::MonteCarloResult, Vec<Draw>) {
    let uncertain = [
        Uncertain {
            variable: p("stage.*.pressure").into(),
            distribution: Distribution::Normal {
                mean: 810_400.0,
                sd: 20_000.0,
            },
        },
        Uncertain {
            variable: p("check_valve.pressure_difference").into(),
            // A fifth of the valves about 5.5 atm hold above the charge's P − 1 atm: those
            // flights never separate, so spent-stage-1 flies in only some of them.
            distribution: Distribution::Normal {
                mean: 5.5 * ATM,
                sd: 0.6 * ATM,
            },
        },
    ];
    let mut seen = Vec::new();
    let mut sink = |d: &Draw| {
        seen.push(d.clone());
        ControlFlow::Continue(())
    };
    let settings = MonteCarloSettings {
        samples,
        seed: 3,
        chunk_size: 37,
        ..Default::default()
    };
    let r = monte_carlo(base, &uncertain, &settings, &no_progress, Some(&mut sink)).unwrap();
    (r, seen)
}

#[test]
fn the_dispersion_counts_and_figures_are_those_of_the_samples_landings() {
    let base = Scenario {
        settings: dopri5(),
        ..Scenario::table1()
    };
    let (r, seen) = table1_run(&base, 200);
    assert_eq!(r.branches(), ["main", "spent-stage-1"]);
    let main = r.landing("main").unwrap();
    let spent = r.landing("spent-stage-1").unwrap();
    // The main body flies in every flight that gave figures; the spent stage only in those
    // that separated.
    assert_eq!(main.flights as usize, r.succeeded);
    assert_eq!(spent.flights as usize, r.succeeded - r.no_separation);
    assert!(r.no_separation > 0 && spent.flights > 0, "{r:?}");
    for d in [main, spent] {
        assert_eq!(d.landed + d.not_landed, d.flights);
    }
    // The same figures, bit for bit, as an accumulator fed the sink's landings by hand.
    for (k, name) in r.branches().into_iter().enumerate() {
        let mut by_hand = RunningDispersion::new(name);
        for d in &seen {
            assert_eq!(d.landings.len(), 2);
            if d.outcome.is_err() {
                assert_eq!(d.landings[k], Landing::Absent);
            }
            by_hand.record(d.landings[k]);
        }
        assert_eq!(by_hand, r.dispersion_accumulators[k], "{name}");
        assert_eq!(
            format!("{:?}", by_hand.summary()),
            format!("{:?}", r.dispersion[k])
        );
    }
    // A flight without a separation has no spent stage; one with one has it.
    for d in &seen {
        if let Ok(f) = &d.outcome {
            assert_eq!(f.no_separation, d.landings[1] == Landing::Absent, "{d:?}");
            assert_ne!(d.landings[0], Landing::Absent);
        }
    }
}

#[test]
fn an_angled_launch_into_a_crosswind_spreads_its_landings_down_range() {
    // Table 1 off a 45° rail pointing east (azimuth 90°), in a 3 m/s wind from the north
    // (direction 0: it blows toward the south), the charge uncertain by 20 kPa: the main
    // body lands east of the pad (the rail's bearing, give or take the wind's drift south),
    // and the flights' spread in charge spreads the landings down range. Tolerances: the
    // mean's bearing within 45° of east (the drift is a few metres against a range of
    // tens); the spread only nonzero and mostly along the range (the major axis within 30°
    // of the east-west line), as a charge that changes the speed off the rail moves a
    // landing along the flight's plane.
    let launcher = Launcher {
        elevation: PI / 4.0,
        azimuth: PI / 2.0,
        rail_length: 0.5,
        ..Launcher::default()
    };
    let rocket = Rocket::chang_weng_table1().with_launcher(launcher).unwrap();
    let environment = Environment {
        wind: Wind {
            speed: 3.0,
            direction: 0.0,
            ..Wind::default()
        },
        ..Environment::default()
    };
    let base = Scenario::new(rocket, environment, dopri5());
    let uncertain = [Uncertain {
        variable: p("stage.*.pressure").into(),
        distribution: Distribution::Normal {
            mean: 810_400.0,
            sd: 20_000.0,
        },
    }];
    let settings = MonteCarloSettings {
        samples: 200,
        seed: 1,
        ..Default::default()
    };
    let r = monte_carlo(&base, &uncertain, &settings, &no_progress, None).unwrap();
    let main = r.landing("main").unwrap();
    assert_eq!(main.landed as usize, r.succeeded, "{main:?}");
    assert!(main.mean_x_m > 0.0 && main.mean_range_m > 1.0, "{main:?}");
    assert!((main.mean_bearing_deg - 90.0).abs() < 45.0, "{main:?}");
    assert!(main.sd_x_m > 0.0 && main.cep_m > 0.0, "{main:?}");
    let o = main.ellipse_1sigma.orientation_deg;
    assert!(
        (o - 90.0).abs() < 30.0,
        "major axis along the range: {main:?}"
    );
    assert!(main.ellipse_95.semi_major_m > main.ellipse_1sigma.semi_major_m);
}
