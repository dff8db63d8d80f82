//! Whole flights with `analytic_coast` on and off: the closed-form coast changes a flight
//! by no more than the integrator's tolerance, and Euler never uses it.

use hydrostage::{
    simulate, simulate_summary, EventKind, FlightSummary, IntegratorKind, ModelKind,
    SimulationSettings,
};

use crate::support::{env, rocket, settings};

fn dopri5(model: ModelKind, tol: f64, analytic_coast: bool) -> SimulationSettings {
    SimulationSettings {
        model,
        integrator: IntegratorKind::Dopri5,
        rtol: Some(tol),
        atol: Some(tol),
        analytic_coast,
        ..settings()
    }
}

fn landing(s: &FlightSummary, branch: usize) -> f64 {
    let b = &s.branches[branch];
    assert!(b.landed, "{} did not land", b.name);
    b.end_time_s
}

#[test]
fn table1_with_and_without_the_closed_form_coast() {
    // Both models at dopri5 1e-10: the coasts integrated, or flown in closed form, give
    // the same apogees, apogee times and landing times of both branches to 1e-6 (m, s)
    // (measured: apogees within 5.5e-10 m, apogee and landing times within 1.7e-10 s: the
    // integrated coast's own error at 1e-10). The same events in the same order.
    for model in ModelKind::ALL {
        let on = simulate_summary(&rocket(), &env(), &dopri5(model, 1e-10, true)).unwrap();
        let off = simulate_summary(&rocket(), &env(), &dopri5(model, 1e-10, false)).unwrap();
        assert!(on.warnings.is_empty(), "{:?}", on.warnings);
        for b in 0..2 {
            let kinds = |s: &FlightSummary| -> Vec<EventKind> {
                s.branches[b].events.iter().map(|e| e.kind).collect()
            };
            assert_eq!(kinds(&on), kinds(&off), "{model:?}, branch {b}");
            let (a, c) = (&on.branches[b], &off.branches[b]);
            assert!(
                (a.apogee_m - c.apogee_m).abs() < 1e-6,
                "{model:?} {b}: apogee"
            );
            assert!(
                (a.apogee_time_s - c.apogee_time_s).abs() < 1e-6,
                "{model:?} {b}: apogee time"
            );
            assert!(
                (landing(&on, b) - landing(&off, b)).abs() < 1e-6,
                "{model:?} {b}: landing"
            );
        }
        // The four coast legs (main and spent stage, each up and down) are closed-form:
        // counted, and no steps.
        assert_eq!(on.stats.analytic_phases, 4);
        assert_eq!(off.stats.analytic_phases, 0);
        assert!(
            on.stats.steps < off.stats.steps,
            "{:?} vs {:?}",
            on.stats,
            off.stats
        );
    }
}

#[test]
fn euler_never_flies_the_closed_form() {
    // The paper's procedure steps its coast whatever the setting: bit-for-bit the same.
    for model in ModelKind::ALL {
        let s = SimulationSettings {
            model,
            ..settings()
        };
        let on = simulate(&rocket(), &env(), &s).unwrap();
        let off = simulate(
            &rocket(),
            &env(),
            &SimulationSettings {
                analytic_coast: false,
                ..s
            },
        )
        .unwrap();
        assert_eq!(on, off, "{model:?}");
        assert_eq!(on.summary.stats.analytic_phases, 0);
    }
}

#[test]
fn closed_form_coast_records_a_smooth_exact_series() {
    // Without an output grid: the coast sampled every 0.01 s (multiples from t = 0), the
    // apogee and the landing as samples, times strictly increasing, the branch maxima
    // those of the samples; with a grid: the coast's samples on it.
    let s = dopri5(ModelKind::ChangWeng, 1e-6, true);
    let f = simulate(&rocket(), &env(), &s).unwrap();
    for (b, rec) in f.summary.branches.iter().zip(&f.record.branches) {
        let xs = rec.samples();
        let apogee = b
            .events
            .iter()
            .find(|e| e.kind == EventKind::Apogee)
            .unwrap();
        assert!(
            xs.windows(2).all(|w| w[1].time_s > w[0].time_s),
            "{}",
            b.name
        );
        assert!(xs.iter().all(|x| x.height_m >= 0.0), "{}", b.name);
        let highest = xs.iter().map(|x| x.height_m).fold(0.0, f64::max);
        assert_eq!(b.apogee_m, highest, "{}", b.name);
        assert_eq!(b.apogee_m, apogee.height_m, "{}", b.name);
        assert!(xs
            .iter()
            .any(|x| x.time_s == apogee.time_s && x.velocity_m_s == 0.0));
        let last = xs.last().unwrap();
        assert_eq!((last.time_s, last.height_m), (b.end_time_s, 0.0));
        // From the apogee to the landing: one sample per 0.01 s and the two ends.
        let down = xs.iter().filter(|x| x.time_s > apogee.time_s).count();
        let expected = ((b.end_time_s / 0.01).ceil() - (apogee.time_s / 0.01).ceil()) as usize;
        assert!(
            down.abs_diff(expected + 1) <= 1,
            "{}: {down} vs {expected}",
            b.name
        );
    }
    let grid = SimulationSettings {
        output_interval: Some(0.05),
        ..s
    };
    let f = simulate(&rocket(), &env(), &grid).unwrap();
    let main = &f.record.branches[0];
    let apogee_time = f.summary.apogee_time_s;
    for x in main
        .samples()
        .iter()
        .filter(|x| x.time_s > apogee_time + 1e-9)
    {
        let on_grid = (x.time_s / 0.05).round() * 0.05;
        assert!(
            (x.time_s - on_grid).abs() < 1e-9 || x.time_s == f.summary.flight_time_s,
            "{}",
            x.time_s
        );
    }
}
