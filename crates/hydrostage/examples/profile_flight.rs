//! Flies one Table 1 variant many times (for profilers): `profile_flight cw|refined N`.
use hydrostage::{
    simulate_summary, Environment, IntegratorKind, ModelKind, Rocket, SimulationSettings,
};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let model = if args.get(1).map(String::as_str) == Some("refined") {
        ModelKind::Refined
    } else {
        ModelKind::ChangWeng
    };
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let s = SimulationSettings {
        integrator: IntegratorKind::Dopri5,
        model,
        ..SimulationSettings::default()
    };
    let r = Rocket::chang_weng_table1();
    let e = Environment::default();
    let mut acc = 0.0;
    let t = std::time::Instant::now();
    for _ in 0..n {
        acc += simulate_summary(std::hint::black_box(&r), &e, &s)
            .map(|x| x.apogee_m)
            .unwrap_or(0.0);
    }
    println!(
        "{:.3} us/flight, {}",
        t.elapsed().as_secs_f64() * 1e6 / n as f64,
        acc / n as f64
    );
}
