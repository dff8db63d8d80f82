//! One whole Table 1 flight: summary only, and with the full record.
#![allow(missing_docs)] // criterion's macros generate undocumented items

use criterion::{criterion_group, criterion_main, Criterion};
use hydrostage::{simulate, simulate_summary, Environment, Rocket, SimulationSettings};
use std::hint::black_box;

fn table1(c: &mut Criterion) {
    let rocket = Rocket::chang_weng_table1();
    let env = Environment::default();
    let settings = SimulationSettings::default();
    let mut g = c.benchmark_group("table1_chang_weng_euler");
    g.bench_function("summary", |b| {
        b.iter(|| simulate_summary(black_box(&rocket), &env, &settings).map(|s| s.apogee_m))
    });
    g.bench_function("full_record", |b| {
        b.iter(|| simulate(black_box(&rocket), &env, &settings).map(|f| f.summary.apogee_m))
    });
    g.finish();
}

criterion_group!(benches, table1);
criterion_main!(benches);
