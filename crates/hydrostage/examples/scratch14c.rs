use hydrostage::*;
fn main() {
    let e = Environment::default();
    let base = Rocket::chang_weng_table1();
    let tube = LaunchTube::new(LaunchTubeSpec {
        outer_area: std::f64::consts::PI * 0.015f64.powi(2) / 4.0,
        length: 0.3,
        gas_volume: 0.0,
    })
    .unwrap();
    for drag in [true, false] {
        let mut specs: Vec<_> = base.stages().iter().map(|s| s.spec().clone()).collect();
        if !drag {
            specs[0].drag_coefficient = 0.0;
        }
        let r = Rocket::from_specs("t", specs, &[3.75 * ATM])
            .unwrap()
            .with_launcher(Launcher::with_tube(tube))
            .unwrap();
        for m in [ModelKind::ChangWeng, ModelKind::Refined] {
            for i in [IntegratorKind::Euler, IntegratorKind::Dopri5] {
                let f = simulate(
                    &r,
                    &e,
                    &SimulationSettings {
                        model: m,
                        integrator: i,
                        ..Default::default()
                    },
                )
                .unwrap();
                let first = &r.stages()[0];
                let (a, l) = (tube.outer_area(), 0.3);
                let v0 = first.air_volume() - a * l;
                let v1 = v0 + a * l;
                let n = e.heat_capacity_ratio;
                let mass = f.record.branches[0].samples()[0].mass_kg;
                let work = first.pressure() * v0.powf(n) * (v1.powf(1.0 - n) - v0.powf(1.0 - n))
                    / (1.0 - n)
                    - e.ambient_pressure * a * l
                    - mass * e.gravity * l;
                let closed = (2.0 * work / mass).sqrt();
                let ex = f.summary.branches[0]
                    .events
                    .iter()
                    .find(|x| x.kind == EventKind::LaunchTubeExit)
                    .unwrap();
                println!("drag {drag} {m:?} {i:?}: exit t {:.5} s v {:.6} m/s (closed form {:.6}, rel {:.2e}) P {:.0} Pa; apogee {:.3} max {:.1} 1ms {:.1}", ex.time_s, ex.velocity_m_s, closed, (ex.velocity_m_s-closed)/closed, ex.pressure_pa.unwrap(), f.summary.apogee_m, f.summary.max_acceleration_m_s2, f.summary.max_acceleration_1ms_m_s2);
            }
        }
    }
}
