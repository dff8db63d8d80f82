//! One whole Table 1 flight, summary only: the paper's model with Euler at dt = 0.0005 s,
//! the paper's model with dopri5 (coasts in closed form, the default, and integrated), the
//! refined model with dopri5; and the Euler flight with its full record. Before timing,
//! each variant's apogee error against a dopri5 run at a tolerance of 1e-12 (same model)
//! and its step and evaluation counts are printed.
#![allow(missing_docs)] // criterion's macros generate undocumented items

use criterion::{criterion_group, criterion_main, Criterion};
use hydrostage::{
    simulate, simulate_summary, Environment, IntegratorKind, ModelKind, Rocket, SimulationSettings,
};
use std::hint::black_box;

fn variants() -> [(&'static str, SimulationSettings); 4] {
    let euler = SimulationSettings::default();
    let dopri5 = SimulationSettings {
        integrator: IntegratorKind::Dopri5,
        ..euler
    };
    [
        ("chang_weng_euler", euler),
        ("chang_weng_dopri5", dopri5),
        (
            "chang_weng_dopri5_integrated_coast",
            SimulationSettings {
                analytic_coast: false,
                ..dopri5
            },
        ),
        (
            "refined_dopri5",
            SimulationSettings {
                model: ModelKind::Refined,
                ..dopri5
            },
        ),
    ]
}

fn report(rocket: &Rocket, env: &Environment) {
    for (name, settings) in variants() {
        let reference = SimulationSettings {
            integrator: IntegratorKind::Dopri5,
            rtol: Some(1e-12),
            atol: Some(1e-12),
            ..settings
        };
        let (Ok(s), Ok(r)) = (
            simulate_summary(rocket, env, &settings),
            simulate_summary(rocket, env, &reference),
        ) else {
            eprintln!("{name}: the flight failed");
            continue;
        };
        eprintln!(
            "{name}: apogee {:.6} m, error {:+.3e} m against dopri5 at 1e-12 ({:.6} m); \
             {} steps ({} rejected), {} evaluations, {} coast legs in closed form",
            s.apogee_m,
            s.apogee_m - r.apogee_m,
            r.apogee_m,
            s.stats.steps,
            s.stats.rejected_steps,
            s.stats.evaluations,
            s.stats.analytic_phases
        );
    }
}

fn table1(c: &mut Criterion) {
    let rocket = Rocket::chang_weng_table1();
    let env = Environment::default();
    report(&rocket, &env);
    let mut g = c.benchmark_group("table1");
    for (name, settings) in variants() {
        g.bench_function(format!("{name}/summary"), |b| {
            b.iter(|| simulate_summary(black_box(&rocket), &env, &settings).map(|s| s.apogee_m))
        });
    }
    let euler = SimulationSettings::default();
    g.bench_function("chang_weng_euler/full_record", |b| {
        b.iter(|| simulate(black_box(&rocket), &env, &euler).map(|f| f.summary.apogee_m))
    });
    g.finish();
}

criterion_group!(benches, table1);
criterion_main!(benches);
