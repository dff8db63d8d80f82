//! The paper's model under the adaptive integrator: exact events, converged apogees, and
//! the paper's Euler procedure converging to it as its step shrinks.

use hydrostage::{
    simulate_summary, EventKind, FlightSummary, IntegratorKind, ModelKind, SimulationSettings,
};

use crate::support::{env, rocket, settings, single, spec};

fn dopri5(tol: f64) -> SimulationSettings {
    SimulationSettings {
        integrator: IntegratorKind::Dopri5,
        rtol: Some(tol),
        atol: Some(tol),
        ..settings()
    }
}

fn kinds(s: &FlightSummary, branch: usize) -> Vec<(EventKind, Option<usize>)> {
    s.branches[branch]
        .events
        .iter()
        .map(|e| (e.kind, e.stage))
        .collect()
}

#[test]
fn dopri5_flies_table1_through_the_same_events_with_exact_separation() {
    let euler = simulate_summary(&rocket(), &env(), &settings()).unwrap();
    let adaptive = simulate_summary(&rocket(), &env(), &dopri5(1e-8)).unwrap();
    assert!(adaptive.warnings.is_empty(), "{:?}", adaptive.warnings);
    assert_eq!(kinds(&adaptive, 0), kinds(&euler, 0));
    assert_eq!(kinds(&adaptive, 1), kinds(&euler, 1));
    // Separation is located where P2 − P1 = DP = 3.75 atm (not at a step end, where Euler
    // finds 414 571 Pa): 810 400 − 379 968.75 = 430 431.25 Pa, to 1e-9 relative (the root
    // is found to a few ulps of time; P1 falls at ~6e7 Pa/s, so 1e-16 s ~ 1e-8 Pa).
    let sep = adaptive.separation().unwrap();
    assert!(
        (sep.lower_pressure_pa - 430_431.25).abs() < 430_431.25 * 1e-9,
        "{}",
        sep.lower_pressure_pa
    );
    // Both branches start from the same instant and state.
    let spent = &adaptive.branches[1].events[0];
    assert_eq!(spent.kind, EventKind::Separation);
    assert_eq!(spent.time_s, sep.time_s);
    // The apogee is the maximum height: the located apogee event of the main branch.
    let apogee = adaptive.branches[0]
        .events
        .iter()
        .find(|e| e.kind == EventKind::Apogee)
        .unwrap();
    assert!((apogee.height_m - adaptive.apogee_m).abs() < 1e-9);
    assert!(apogee.velocity_m_s.abs() < 1e-9, "{}", apogee.velocity_m_s);
}

#[test]
fn default_tolerances_converge_the_apogee_to_a_millimetre() {
    // Reference: rtol = atol = 1e-12. The default settings (what `integrator = "dopri5"`
    // gives, the paper model's 7e-6, the coasts in closed form) must be within 1 mm
    // (measured 0.06 mm). Tightening the tolerance 100-fold moves the apogee by less than
    // the requested relative tolerance times the apogee at the default (measured 0.11 ×),
    // the check docs/models/refined.md asks of the refined model; from tighter tolerances it
    // can pass 1 × (each step's error is bounded, and the flight's integrated phases add
    // theirs up). We assert 1 at the default and 3 (a guard against regressions) below it.
    let reference = simulate_summary(&rocket(), &env(), &dopri5(1e-12)).unwrap();
    let defaults = SimulationSettings {
        integrator: IntegratorKind::Dopri5,
        ..settings()
    };
    let d = simulate_summary(&rocket(), &env(), &defaults).unwrap();
    let err = (d.apogee_m - reference.apogee_m).abs();
    assert!(err < 1e-3, "default tolerances: apogee off by {err} m");
    for tol in [
        SimulationSettings::default_tolerance(ModelKind::ChangWeng),
        1e-7,
        1e-8,
    ] {
        let a = simulate_summary(&rocket(), &env(), &dopri5(tol))
            .unwrap()
            .apogee_m;
        let b = simulate_summary(&rocket(), &env(), &dopri5(tol / 100.0))
            .unwrap()
            .apogee_m;
        let allowed = if tol == SimulationSettings::default_tolerance(ModelKind::ChangWeng) {
            1.0
        } else {
            3.0
        };
        assert!(
            (a - b).abs() < allowed * tol * a,
            "tol {tol}: {a} vs {b} at tol/100 ({:e} m, {:.2} × tol)",
            a - b,
            (a - b).abs() / (tol * a)
        );
    }
}

/// Apogee errors of the Euler procedure against dopri5 at 1e-12, for dt = 5e-4 / 2^k,
/// k = 0..=6.
fn euler_errors(rocket: &hydrostage::Rocket) -> Vec<(f64, f64)> {
    let limit = simulate_summary(rocket, &env(), &dopri5(1e-12))
        .unwrap()
        .apogee_m;
    (0..7)
        .map(|k| {
            let dt = 5e-4 / f64::from(1 << k);
            let s = simulate_summary(rocket, &env(), &SimulationSettings { dt, ..settings() });
            (dt, s.unwrap().apogee_m - limit)
        })
        .collect()
}

#[test]
fn euler_converges_to_dopri5_at_first_order() {
    // The paper's procedure (Euler, forward-difference v̇_e, phases ended and clamped at the
    // end of the step in which they end, separation at the end of its step) tends to the
    // model's Δt → 0 limit, which dopri5 integrates at 1e-12. The phase ends and the
    // separation land anywhere within their step, so the error is first order but not a
    // smooth function of dt: error/dt wanders within a band instead of settling. We check
    // the band (first order: error/dt neither grows, as O(1) would, nor falls towards 0,
    // as O(dt²) would) and that a 64-fold smaller step gives a 16- to 256-fold smaller
    // error. Bands measured: Table 1, 519-1375 m/s; its upper stage alone, 20-93 m/s.
    for (name, r, band) in [
        ("Table 1", rocket(), 200.0..=2000.0),
        ("stage 2 alone", single(spec(1)), 15.0..=200.0),
    ] {
        let errors = euler_errors(&r);
        for &(dt, e) in &errors {
            assert!(
                band.contains(&(e / dt)),
                "{name}: error/dt at dt = {dt}: {errors:?}"
            );
        }
        let drop = errors[0].1 / errors[6].1;
        assert!(
            (16.0..=256.0).contains(&drop),
            "{name}: 64× smaller step, {drop}× smaller error: {errors:?}"
        );
    }
}
