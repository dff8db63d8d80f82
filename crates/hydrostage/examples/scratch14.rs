use hydrostage::*;
fn chute(cd: f64, d: f64, deploy: Deploy, delay: f64) -> Parachute {
    Parachute::new(ParachuteSpec {
        drag_coefficient: cd,
        area: std::f64::consts::PI * d * d / 4.0,
        deploy,
        delay,
        inflation_time: 0.2,
        max_deploy_speed: Some(20.0),
    })
    .unwrap()
}
fn main() {
    let base = Rocket::chang_weng_table1();
    let env = Environment::default();
    let mut st = base.stages().to_vec();
    st[0] = st[0]
        .clone()
        .with_parachute(chute(1.5, 0.35, Deploy::Separation, 0.3));
    st[1] = st[1]
        .clone()
        .with_parachute(chute(1.5, 0.35, Deploy::Apogee, 0.0));
    let r = Rocket::new("chutes", st, base.valves().to_vec()).unwrap();
    for model in [ModelKind::ChangWeng, ModelKind::Refined] {
        for integ in [IntegratorKind::Euler, IntegratorKind::Dopri5] {
            let mut s = SimulationSettings::default();
            s.model = model;
            s.integrator = integ;
            let f = simulate(&r, &env, &s).unwrap();
            let fs = &f.summary;
            println!(
                "{:?} {:?} apogee {:.5} flight {:.3} steps {} an {} warn {:?}",
                model,
                integ,
                fs.apogee_m,
                fs.flight_time_s,
                fs.stats.steps,
                fs.stats.analytic_phases,
                fs.warnings.iter().map(|w| &w.message).collect::<Vec<_>>()
            );
            for b in &fs.branches {
                println!(
                    "  {} land {:?} apogee {:.2}",
                    b.name, b.landing_speed_m_s, b.apogee_m
                );
                for e in &b.events {
                    println!(
                        "    {:?} {:?} t {:.5} h {:.4} v {:.4}",
                        e.kind, e.stage, e.time_s, e.height_m, e.velocity_m_s
                    );
                }
            }
        }
    }
}
