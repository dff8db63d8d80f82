//! Properties of every flight of random valid rockets (one to three stages).

use hydrostage::{
    simulate, Environment, EventKind, Flight, Rocket, SimulationError, SimulationSettings,
    StageSpec, WarningKind, ATM,
};
use proptest::prelude::*;

use crate::support::summary_figures;

/// A valid stage: pressure 1.5-10 atm, water 0-80 % of the bottle, dry mass 50-500 g,
/// nozzle < inner <= outer area.
fn stage() -> impl Strategy<Value = StageSpec> {
    (
        0.05..0.5_f64,     // dry mass, kg
        0.0003..0.003_f64, // bottle, m³
        0.0..0.8_f64,      // water share of the bottle
        1.5..10.0_f64,     // pressure, atm
        0.001..0.01_f64,   // inner area, m²
        1.0..1.3_f64,      // outer / inner
        0.002..0.5_f64,    // nozzle / inner
        0.0..1.0_f64,      // C_D
    )
        .prop_map(
            |(dry, bottle, water, p, inner, outer, nozzle, cd)| StageSpec {
                name: "random".into(),
                dry_mass: dry,
                bottle_volume: bottle,
                water_volume: water * bottle,
                pressure: p * ATM,
                inner_area: inner,
                outer_area: outer * inner,
                nozzle_area: nozzle * inner,
                drag_coefficient: cd,
                discharge_coefficient: 1.0,
                neck_length: 0.0,
            },
        )
}

/// One stage, or two with the upper at least at the lower's pressure and DP 0-5 atm.
fn rocket() -> impl Strategy<Value = Rocket> {
    prop_oneof![
        stage().prop_map(|s| Rocket::from_specs("one", vec![s], &[]).unwrap()),
        (stage(), stage(), 0.0..5.0_f64).prop_map(|(lower, mut upper, dp)| {
            upper.pressure = upper.pressure.max(lower.pressure);
            Rocket::from_specs("two", vec![lower, upper], &[dp * ATM]).unwrap()
        }),
    ]
}

fn dt() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0005), Just(0.001), Just(0.002)]
}

/// The invariants of any flight `f` of `rocket`.
fn check(rocket: &Rocket, f: Result<Flight, SimulationError>) -> Result<(), TestCaseError> {
    prop_assert!(f.is_ok(), "{:?}", f);
    let f = f.unwrap();
    let s = &f.summary;

    for (name, x) in summary_figures(&f.summary) {
        prop_assert!(x.is_finite(), "{} = {}", name, x);
    }
    prop_assert!(s.apogee_m >= 0.0);
    prop_assert_eq!(s.branches.len(), 1 + s.separations.len());
    prop_assert!(s.separations.len() < rocket.stages().len());
    prop_assert_eq!(f.record.branches.len(), s.branches.len());

    for (b, rec) in s.branches.iter().zip(&f.record.branches) {
        for w in b.events.windows(2) {
            prop_assert!(
                w[1].time_s >= w[0].time_s,
                "{}: {:?} then {:?}",
                b.name,
                w[0],
                w[1]
            );
        }
        prop_assert!(b.apogee_m >= 0.0, "{}: apogee {}", b.name, b.apogee_m);
        let samples = rec.samples();
        prop_assert!(!samples.is_empty());
        for x in samples {
            for v in [
                x.time_s,
                x.height_m,
                x.velocity_m_s,
                x.acceleration_m_s2,
                x.mass_kg,
                x.thrust_n,
                x.drag_n,
            ] {
                prop_assert!(v.is_finite(), "{}: {:?}", b.name, x);
            }
            // Never below the pad.
            prop_assert!(x.height_m >= 0.0, "{}: {:?} {:?}", b.name, x, b.events);
            // Drag never adds energy: it always opposes the motion.
            prop_assert!(x.drag_n * x.velocity_m_s >= 0.0, "{}: {:?}", b.name, x);
        }
        for w in samples.windows(2) {
            // Mass never rises along a branch (water leaves, stages drop).
            prop_assert!(
                w[1].mass_kg <= w[0].mass_kg,
                "{}: {:?} then {:?}",
                b.name,
                w[0],
                w[1]
            );
            // Each instant is recorded once, in order.
            prop_assert!(
                w[1].time_s > w[0].time_s,
                "{}: {:?} then {:?}",
                b.name,
                w[0],
                w[1]
            );
        }
        // The branch's apogee is its highest sample.
        let highest = samples.iter().map(|x| x.height_m).fold(0.0, f64::max);
        prop_assert_eq!(b.apogee_m, highest, "{}", b.name);
        // A branch that did not land is at rest on the pad or stopped at t_max.
        if !b.landed {
            let last = samples.last().unwrap();
            prop_assert!(
                (last.height_m, last.velocity_m_s) == (0.0, 0.0)
                    || s.has_warning(WarningKind::HitTimeLimit),
                "{}: {:?} {:?}",
                b.name,
                last,
                b.events
            );
        }
    }
    // A spent branch begins at its separation.
    for (i, b) in s.branches.iter().enumerate().skip(1) {
        let first = &b.events[0];
        prop_assert_eq!(first.kind, EventKind::Separation);
        prop_assert_eq!(first.time_s, s.separations[i - 1].time_s);
    }
    Ok(())
}

/// Edge values the ranges above never hit exactly: charged to ambient, no water, DP = 0,
/// heavy shells, three stages.
fn edge_stage() -> impl Strategy<Value = StageSpec> {
    (
        stage(),
        prop_oneof![
            Just(None),
            Just(Some(ATM)),
            (1.0..1.05_f64).prop_map(|p| Some(p * ATM))
        ],
        prop_oneof![Just(None), Just(Some(0.0))],
        prop_oneof![Just(None), (0.5..5.0_f64).prop_map(Some)],
    )
        .prop_map(|(mut s, p, water, dry)| {
            s.pressure = p.unwrap_or(s.pressure);
            s.water_volume = water.unwrap_or(s.water_volume);
            s.dry_mass = dry.unwrap_or(s.dry_mass);
            s
        })
}

fn edge_rocket() -> impl Strategy<Value = Rocket> {
    let dp = || prop_oneof![Just(0.0), 0.0..9.0_f64];
    prop_oneof![
        edge_stage().prop_map(|s| Rocket::from_specs("one", vec![s], &[]).unwrap()),
        (edge_stage(), edge_stage(), dp()).prop_map(|(lower, mut upper, dp)| {
            upper.pressure = upper.pressure.max(lower.pressure);
            Rocket::from_specs("two", vec![lower, upper], &[dp * ATM]).unwrap()
        }),
        (edge_stage(), edge_stage(), edge_stage(), dp(), dp()).prop_map(
            |(a, mut b, mut c, d1, d2)| {
                b.pressure = b.pressure.max(a.pressure);
                c.pressure = c.pressure.max(b.pressure);
                Rocket::from_specs("three", vec![a, b, c], &[d1 * ATM, d2 * ATM]).unwrap()
            }
        ),
    ]
}

proptest! {
    // 64 cases each, of at most three branches, dt 0.5-2 ms: well under a second in debug.
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn every_flight_is_a_finite_ordered_result(rocket in rocket(), dt in dt()) {
        let settings = SimulationSettings { dt, ..SimulationSettings::default() };
        check(&rocket, simulate(&rocket, &Environment::default(), &settings))?;
    }

    #[test]
    fn edge_case_flights_keep_the_invariants(rocket in edge_rocket(), dt in dt()) {
        let settings = SimulationSettings { dt, ..SimulationSettings::default() };
        check(&rocket, simulate(&rocket, &Environment::default(), &settings))?;
    }
}
