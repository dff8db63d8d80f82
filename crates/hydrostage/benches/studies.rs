//! Studies of the Table 1 rocket on rayon's default pool (all cores; set
//! RAYON_NUM_THREADS to choose): a 101-point DP sweep with the paper's model and Euler, with
//! the paper's model and dopri5, and with the refined model and dopri5; and a Monte Carlo of
//! 10 000 refined dopri5 flights. Throughput is in flights per second: per-flight cost is
//! its inverse times the thread count.
#![allow(missing_docs)] // criterion's macros generate undocumented items

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use hydrostage::studies::{
    monte_carlo, no_progress, sweep, Axis, Distribution, MonteCarloSettings, ParamPath, Scenario,
    Sweep, Uncertain,
};
use hydrostage::{IntegratorKind, ModelKind, SimulationSettings, ATM};

fn variants() -> [(&'static str, SimulationSettings); 3] {
    let euler = SimulationSettings::default();
    let dopri5 = SimulationSettings {
        integrator: IntegratorKind::Dopri5,
        ..euler
    };
    let refined = SimulationSettings {
        model: ModelKind::Refined,
        ..dopri5
    };
    [
        ("chang_weng_euler", euler),
        ("chang_weng_dopri5", dopri5),
        ("refined_dopri5", refined),
    ]
}

fn path(text: &str) -> ParamPath {
    match ParamPath::parse(text) {
        Ok(p) => p,
        Err(e) => unreachable!("{e}"),
    }
}

fn dp_sweep(c: &mut Criterion) {
    eprintln!("rayon threads: {}", rayon::current_num_threads());
    let def = match Axis::linear(path("check_valve.pressure_difference"), 0.0, 5.0 * ATM, 101) {
        Ok(axis) => Sweep::One(axis),
        Err(e) => unreachable!("{e}"),
    };
    let mut g = c.benchmark_group("dp_sweep_101");
    g.sample_size(10).throughput(Throughput::Elements(101));
    for (name, settings) in variants() {
        let base = Scenario {
            settings,
            ..Scenario::table1()
        };
        g.bench_function(name, |b| {
            b.iter(|| sweep(black_box(&base), &def, &no_progress).rows.len())
        });
    }
    g.finish();
}

/// Table 1 with three uncertain inputs: the charge, the first stage's water, the valve.
pub fn uncertain() -> [Uncertain; 3] {
    [
        Uncertain {
            variable: path("stage.*.pressure").into(),
            distribution: Distribution::Normal {
                mean: 810_400.0,
                sd: 5_000.0,
            },
        },
        Uncertain {
            variable: path("stage.1.water_volume").into(),
            distribution: Distribution::TruncatedNormal {
                mean: 0.0006,
                sd: 0.00001,
                lo: 0.00055,
                hi: 0.00065,
            },
        },
        Uncertain {
            variable: path("check_valve.pressure_difference").into(),
            distribution: Distribution::Normal {
                mean: 3.75 * ATM,
                sd: 0.1 * ATM,
            },
        },
    ]
}

fn monte_carlo_10k(c: &mut Criterion) {
    let Some((_, refined)) = variants().into_iter().last() else {
        return;
    };
    let base = Scenario {
        settings: refined,
        ..Scenario::table1()
    };
    let n = 10_000;
    let settings = MonteCarloSettings {
        samples: n,
        seed: 1,
        ..MonteCarloSettings::default()
    };
    let mut g = c.benchmark_group("monte_carlo");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(8))
        .throughput(Throughput::Elements(n as u64));
    g.bench_function("refined_dopri5_10k", |b| {
        b.iter(|| {
            monte_carlo(
                black_box(&base),
                &uncertain(),
                &settings,
                &no_progress,
                None,
            )
            .map(|r| r.succeeded)
        })
    });
    g.finish();
}

criterion_group!(benches, dp_sweep, monte_carlo_10k);
criterion_main!(benches);
