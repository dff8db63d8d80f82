//! Flights that end in a result with a warning, and runs that hit their step budget.

use hydrostage::{
    simulate, simulate_summary, EventKind, Phase, Rocket, SimulationError, SimulationSettings,
    WarningKind, ATM,
};

use crate::support::table1::{DT, P0, PSI_W2, RHO, W1, W2};
use crate::support::{close, env, rocket, settings, single, spec, table1_with_dp};

#[test]
fn a_valve_that_never_lets_go_leaves_one_stack() {
    // DP = 8 atm = 810 600 Pa: more than P2 - P_e = 709 075 Pa, the most the difference
    // can reach (stage 1 ends its thrust at P_e), so the stages never part.
    let r = table1_with_dp(8.0 * ATM);
    let f = simulate(&r, &env(), &settings()).unwrap();
    let s = &f.summary;
    assert!(s.has_warning(WarningKind::NoSeparation), "{:?}", s.warnings);
    assert_eq!(s.warnings.len(), 1, "{:?}", s.warnings);
    let msg = &s.warnings[0].message;
    // The message gives the pressures: stage 1 at P_e, stage 2 at 810 400, DP 810 600.
    for figure in ["101325 Pa", "810400 Pa", "810600 Pa"] {
        assert!(msg.contains(figure), "{figure} not in: {msg}");
    }
    assert!(s.separations.is_empty());
    assert!(s.separation().is_none());
    assert_eq!(s.branches.len(), 1);
    assert_eq!(f.record.branches.len(), 1);
    let kinds: Vec<_> = s.branches[0]
        .events
        .iter()
        .map(|e| (e.kind, e.stage))
        .collect();
    use EventKind::*;
    assert_eq!(
        kinds,
        [
            (LiftOff, None),
            (WaterDepleted, Some(1)),
            (AirDepleted, Some(1)),
            (Apogee, None),
            (Landing, None)
        ]
    );
    // After stage 1's burnout the stack coasts with stage 2's water:
    // M = W1 + W2 + 0.12 L · 997 = 0.195 + 0.174 + 0.11964 = 0.48864 kg.
    let burnout = s.burnout.unwrap().time_s;
    let rec = &f.record.branches[0];
    let stack = W1 + W2 + PSI_W2 * RHO;
    let mut coasting = 0;
    for (i, x) in rec.samples().iter().enumerate() {
        assert_eq!(x.firing_stage, 1);
        let upper = rec.stage(i, 1).unwrap();
        assert_eq!(upper.phase, Phase::Waiting);
        assert_eq!(upper.pressure_pa, P0);
        if x.time_s >= burnout {
            coasting += 1;
            assert!(
                (x.mass_kg - stack).abs() < 1e-12,
                "t = {}: {}",
                x.time_s,
                x.mass_kg
            );
            assert_eq!(x.thrust_n, 0.0);
            assert_eq!(rec.stage(i, 0).unwrap().phase, Phase::Coast);
        }
    }
    assert!(coasting > 1000, "{coasting} coast samples");
}

#[test]
fn a_heavy_weakly_pumped_rocket_stays_on_the_pad() {
    // 1 000 Pa over ambient and 5 kg dry: at launch the thrust of Eq. (9) is about 29 N
    // (mostly P_e A_e = 28.4 N) against a weight of 5.6 kg · 9.81 = 54.7 N.
    let mut s = spec(0);
    s.pressure = ATM + 1000.0;
    s.dry_mass = 5.0;
    let f = simulate(&single(s), &env(), &settings()).unwrap();
    let sum = &f.summary;
    assert!(
        sum.has_warning(WarningKind::NoLiftOff),
        "{:?}",
        sum.warnings
    );
    assert_eq!(sum.apogee_m, 0.0);
    assert_eq!(sum.max_velocity_m_s, 0.0);
    let events = &sum.branches[0].events;
    assert!(events.iter().all(|e| e.kind != EventKind::LiftOff));
    assert!(events.iter().all(|e| e.kind != EventKind::Landing));
    assert!(!sum.branches[0].landed);
    for x in f.record.branches[0].samples() {
        assert_eq!((x.height_m, x.velocity_m_s), (0.0, 0.0));
    }
    assert!(sum.warnings[0].message.contains("never lifted off"));
}

#[test]
fn an_empty_bottle_at_ambient_pressure_stays_on_the_pad() {
    // Charged exactly to P_e with no water: nothing can flow, the thrust is over at t = 0.
    let mut s = spec(0);
    s.pressure = ATM;
    s.water_volume = 0.0;
    let sum = simulate_summary(&single(s), &env(), &settings()).unwrap();
    assert!(
        sum.has_warning(WarningKind::NoLiftOff),
        "{:?}",
        sum.warnings
    );
    assert_eq!(sum.apogee_m, 0.0);
    let events = &sum.branches[0].events;
    assert_eq!(events.len(), 1, "{events:?}");
    assert_eq!(events[0].kind, EventKind::AirDepleted);
    assert_eq!(events[0].time_s, 0.0);
    assert_eq!(sum.flight_time_s, 0.0);
    assert_eq!(sum.stats.steps, 0);
}

#[test]
fn a_short_time_limit_ends_every_branch_in_the_air() {
    let st = SimulationSettings {
        t_max: 1.0,
        ..settings()
    };
    let f = simulate(&rocket(), &env(), &st).unwrap();
    let s = &f.summary;
    assert!(s.has_warning(WarningKind::HitTimeLimit));
    // Both bodies are still in the air at 1 s (they land after 8.2 s and 6.4 s).
    let limits = s
        .warnings
        .iter()
        .filter(|w| w.kind == WarningKind::HitTimeLimit)
        .count();
    assert_eq!(limits, 2, "{:?}", s.warnings);
    for (b, rec) in s.branches.iter().zip(&f.record.branches) {
        assert!(!b.landed, "{}", b.name);
        assert!(b.events.iter().all(|e| e.kind != EventKind::Landing));
        // It stops at the first step at or past t_max (to rounding).
        assert!((b.end_time_s - 1.0).abs() < 1e-9, "{}", b.end_time_s);
        assert!(rec.samples().last().unwrap().height_m > 0.0);
    }
    assert!((s.flight_time_s - 1.0).abs() < 1e-9);
    // 2 000 steps for the main body, 1 867 for the spent stage (from 0.0665 s).
    assert_eq!(s.stats.steps, 2000 + 1867);
}

#[test]
fn the_step_budget_counts_both_branches() {
    // Validation lets t_max / dt <= max_steps through, which one branch can never exceed;
    // two branches can. The Table 1 flight takes exactly `steps` steps in all.
    let steps = simulate_summary(&rocket(), &env(), &settings())
        .unwrap()
        .stats
        .steps;
    let t_max = 10.0; // 20 000 steps of 0.5 ms, more than either branch needs
    let with = |max_steps| SimulationSettings {
        t_max,
        max_steps,
        ..settings()
    };
    assert!(simulate_summary(&rocket(), &env(), &with(steps)).is_ok());
    assert!(matches!(
        simulate_summary(&rocket(), &env(), &with(steps - 1)),
        Err(SimulationError::StepLimit { max_steps, .. }) if max_steps == steps - 1
    ));

    // max_steps = t_max / dt exactly: the main branch (16 338 steps) fits, the spent stage
    // (12 723 more) runs out 20 000 - 16 338 = 3 662 steps after separation.
    let ok = simulate_summary(&rocket(), &env(), &settings()).unwrap();
    let main_steps = (ok.branches[0].end_time_s / DT).round() as u64;
    let sep = ok.separation().unwrap().time_s;
    let max_steps = (t_max / DT).round() as u64;
    match simulate_summary(&rocket(), &env(), &with(max_steps)) {
        Err(SimulationError::StepLimit {
            max_steps: m,
            time_s,
        }) => {
            assert_eq!(m, 20_000);
            let expected = sep + (max_steps - main_steps) as f64 * DT;
            assert!((time_s - expected).abs() < 1e-9, "{time_s} vs {expected}");
        }
        other => panic!("expected StepLimit, got {other:?}"),
    }
    // The same budget is plenty for the first stage alone.
    let one = single(spec(0));
    assert!(simulate_summary(&one, &env(), &with(max_steps)).is_ok());
}

#[test]
fn a_validated_time_limit_never_needs_one_step_more() {
    // With max_steps = ceil(t_max / dt), which validation accepts, a single branch that
    // reaches t_max where t_max is a whole number of steps (e.g. 1.146 s at 1 ms: 1146
    // steps) must end with HitTimeLimit, not StepLimit: each phase restarts its time count
    // at its own t0, and the sum of the phases' steps may fall a few ulps short of t_max.
    let one = single(spec(0));
    for (t_max, dt) in [(1.146, 0.001), (0.1185, 0.0005), (0.9268, 0.0007)] {
        let st = SimulationSettings {
            t_max,
            dt,
            max_steps: (t_max / dt).ceil() as u64,
            ..settings()
        };
        let s = simulate_summary(&one, &env(), &st)
            .unwrap_or_else(|e| panic!("t_max {t_max}, dt {dt}: {e}"));
        assert!(s.has_warning(WarningKind::HitTimeLimit));
    }
    // And across many whole-step limits: k steps of 1 ms, k = 1..=400.
    for k in 1..=400_u32 {
        let t_max = f64::from(k) * 0.001;
        let st = SimulationSettings {
            t_max,
            dt: 0.001,
            max_steps: (t_max / 0.001).ceil() as u64,
            ..settings()
        };
        let s =
            simulate_summary(&one, &env(), &st).unwrap_or_else(|e| panic!("t_max {t_max}: {e}"));
        assert!(s.has_warning(WarningKind::HitTimeLimit), "t_max {t_max}");
    }
}

#[test]
fn thrust_that_ends_on_the_pad_is_not_a_lift_off() {
    // Regression (found by the invariants property): a light stage with a wide nozzle whose
    // flow stops on the pad (AirDepleted with water left). In that step the water phase's
    // Eq. (9), evaluated with no flow, still gives P_e A_e = 75.6 N against a weight of
    // 6.5 N, so LiftOff fired together with AirDepleted; the stage then coasted from S = 0
    // and, since Euler's Landing event (-S) started at exactly 0 and never was negative,
    // fell through the ground: "still in the air at t_max = 60 s (height -17637.55 m)".
    let s = hydrostage::StageSpec {
        name: "wide nozzle".into(),
        dry_mass: 0.05,
        bottle_volume: 0.001_036_815_269_341_434,
        water_volume: 0.000_786_316_045_430_122_8,
        pressure: 206_056.975_874_119_87,
        inner_area: 0.001_670_732_935_612_558_2,
        outer_area: 0.001_670_732_935_612_558_2,
        nozzle_area: 0.000_745_702_398_457_303_5,
        drag_coefficient: 0.0,
        discharge_coefficient: 1.0,
        neck_length: 0.0,
    };
    let f = simulate(&single(s), &env(), &settings()).unwrap();
    let sum = &f.summary;
    assert!(
        sum.has_warning(WarningKind::NoLiftOff),
        "{:?}",
        sum.warnings
    );
    assert!(
        !sum.has_warning(WarningKind::HitTimeLimit),
        "{:?}",
        sum.warnings
    );
    let kinds: Vec<_> = sum.branches[0].events.iter().map(|e| e.kind).collect();
    assert_eq!(kinds, [EventKind::AirDepleted]);
    assert_eq!(sum.apogee_m, 0.0);
    for x in f.record.branches[0].samples() {
        assert_eq!((x.height_m, x.velocity_m_s), (0.0, 0.0), "{x:?}");
    }
}

/// A rocket of more than `Rocket::MAX_STAGES` stages is refused before any stage is built,
/// naming the stage list and the limit; one of exactly that many is a rocket.
#[test]
fn too_many_stages_is_an_error_naming_the_limit() {
    let too_many = Rocket::MAX_STAGES + 1;
    let specs = vec![spec(1); too_many];
    let e = Rocket::from_specs("tall", specs, &vec![0.0; too_many - 1]).unwrap_err();
    assert_eq!(e.field, "stage");
    assert_eq!(e.value, too_many as f64);
    assert!(e.allowed.contains(&Rocket::MAX_STAGES.to_string()), "{e}");
    let most = vec![spec(1); Rocket::MAX_STAGES];
    assert!(Rocket::from_specs("tallest", most, &[0.0; Rocket::MAX_STAGES - 1]).is_ok());
}

/// A fixed step too coarse for a firing phase is a warning naming `simulation.dt`: Table 1's
/// first water phase lasts 0.064 s (the paper's Fig. 5), so at dt = 0.01 s (the largest
/// step allowed) it ends within 7 steps. At the paper's 0.0005 s (128 steps) and with dopri5
/// there is no such warning; a step over 0.01 s is refused.
#[test]
fn a_coarse_fixed_step_is_a_warning_naming_dt() {
    let coarse = SimulationSettings {
        dt: 0.01,
        ..settings()
    };
    let s = simulate_summary(&rocket(), &env(), &coarse).unwrap();
    let w: Vec<_> = s
        .warnings
        .iter()
        .filter(|w| w.kind == WarningKind::CoarseStep)
        .collect();
    assert_eq!(w.len(), 1, "{:?}", s.warnings);
    assert!(
        w[0].message.contains("simulation.dt = 0.01 s"),
        "{}",
        w[0].message
    );
    for fine in [
        settings(),
        SimulationSettings {
            integrator: hydrostage::IntegratorKind::Dopri5,
            dt: 0.01,
            ..settings()
        },
    ] {
        let s = simulate_summary(&rocket(), &env(), &fine).unwrap();
        assert!(!s.has_warning(WarningKind::CoarseStep), "{:?}", s.warnings);
    }
    let too_coarse = SimulationSettings {
        dt: 0.0101,
        ..settings()
    };
    let e = simulate_summary(&rocket(), &env(), &too_coarse).unwrap_err();
    assert!(e.to_string().contains("simulation.dt"), "{e}");
}

/// The paper's Eq. (9) counts the outlet pressure `P_e A_e` (28.4 N on Table 1's first
/// nozzle) but not the ambient pressure on the rest of the body, which cancels it; the pad
/// holds the rocket until the thrust without it exceeds the weight. Table 1's first stage
/// alone weighs (0.195 + 0.598) kg · 9.81 = 7.8 N, and its water jet pushes with about
/// `2 (P − P_e) A_e`: uncharged (0 N) or 5 kPa over ambient (2.8 N) it stays on the pad in
/// both integrators, where with the term it would have lifted off; 30 kPa over (16.8 N) it
/// flies.
#[test]
fn the_paper_models_outlet_pressure_term_lifts_no_rocket_off_the_pad() {
    for integrator in [
        hydrostage::IntegratorKind::Euler,
        hydrostage::IntegratorKind::Dopri5,
    ] {
        let st = SimulationSettings {
            integrator,
            ..settings()
        };
        for gauge in [0.0, 5_000.0] {
            let mut s = spec(0);
            s.pressure = ATM + gauge;
            let sum = simulate_summary(&single(s), &env(), &st).unwrap();
            assert!(
                sum.has_warning(WarningKind::NoLiftOff),
                "{integrator:?}, {gauge} Pa: {:?}",
                sum.warnings
            );
            assert_eq!(sum.apogee_m, 0.0, "{integrator:?}, {gauge} Pa");
        }
        let mut s = spec(0);
        s.pressure = ATM + 30_000.0;
        let sum = simulate_summary(&single(s), &env(), &st).unwrap();
        assert!(!sum.has_warning(WarningKind::NoLiftOff), "{integrator:?}");
        assert!(sum.apogee_m > 0.0, "{integrator:?}");
        assert_eq!(sum.branches[0].events[0].kind, EventKind::LiftOff);
    }
}

/// A 2 L bottle of 1 g dry with C_D = 10 on 0.05 m², in the paper's model: drag changes
/// its velocity on a time scale of `M / (ρ C_D A |V|)`, 0.13 ms near the end of the water
/// phase, so Euler's 0.5 ms step overshoots and grows. That is an error naming
/// `simulation.dt` (and the step it needs), not a result; dopri5 and a fine enough fixed
/// step fly it, to the same apogee within 1 % (measured: 1.558 m both).
#[test]
fn an_unstable_fixed_step_is_an_error_naming_dt() {
    let light = hydrostage::StageSpec {
        name: "light".into(),
        dry_mass: 0.001,
        bottle_volume: 0.002,
        water_volume: 0.0007,
        pressure: ATM + 60.0 * 6894.757,
        inner_area: 0.008_07,
        outer_area: 0.05,
        nozzle_area: 0.000_366,
        drag_coefficient: 10.0,
        discharge_coefficient: 1.0,
        neck_length: 0.0,
    };
    let rocket = single(light);
    match simulate_summary(&rocket, &env(), &settings()) {
        Err(e @ SimulationError::UnstableStep { .. }) => {
            let msg = e.to_string();
            assert!(msg.contains("simulation.dt = 0.0005 s"), "{msg}");
            assert!(msg.contains("dopri5"), "{msg}");
        }
        other => panic!("expected UnstableStep, got {other:?}"),
    }
    let adaptive = SimulationSettings {
        integrator: hydrostage::IntegratorKind::Dopri5,
        ..settings()
    };
    let reference = simulate_summary(&rocket, &env(), &adaptive).unwrap();
    let fine = SimulationSettings {
        dt: 2e-5,
        ..settings()
    };
    let s = simulate_summary(&rocket, &env(), &fine).unwrap();
    close("apogee", s.apogee_m, reference.apogee_m, 0.01);
}

/// A flight faster than Mach 0.8 (a 100 bar charge on a 50 g shell, no drag) is flown and
/// warned about: the constant drag coefficient does not hold there. Table 1 (43 m/s) and
/// the same rocket at 6 bar are not.
#[test]
fn a_flight_beyond_the_envelopes_speed_is_a_warning() {
    let fast = hydrostage::StageSpec {
        name: "fast".into(),
        dry_mass: 0.05,
        bottle_volume: 0.0005,
        water_volume: 0.0001,
        pressure: 1e7,
        inner_area: 0.003,
        outer_area: 0.003,
        nozzle_area: 0.0001,
        drag_coefficient: 0.0,
        discharge_coefficient: 1.0,
        neck_length: 0.0,
    };
    for model in [
        hydrostage::ModelKind::ChangWeng,
        hydrostage::ModelKind::Refined,
    ] {
        let st = SimulationSettings {
            model,
            integrator: hydrostage::IntegratorKind::Dopri5,
            ..settings()
        };
        let s = simulate_summary(&single(fast.clone()), &env(), &st).unwrap();
        let w: Vec<_> = s
            .warnings
            .iter()
            .filter(|w| w.kind == WarningKind::BeyondEnvelope)
            .collect();
        assert_eq!(w.len(), 1, "{model:?}: {:?}", s.warnings);
        assert!(
            s.max_velocity_m_s > 0.8 * env().speed_of_sound(),
            "{}",
            s.max_velocity_m_s
        );
        assert!(w[0].message.contains("Mach"), "{}", w[0].message);
        let slow = hydrostage::StageSpec {
            pressure: 6e5,
            ..fast.clone()
        };
        let s = simulate_summary(&single(slow), &env(), &st).unwrap();
        assert!(
            !s.has_warning(WarningKind::BeyondEnvelope),
            "{:?}",
            s.warnings
        );
        let s = simulate_summary(&rocket(), &env(), &st).unwrap();
        assert!(
            !s.has_warning(WarningKind::BeyondEnvelope),
            "{:?}",
            s.warnings
        );
    }
}
