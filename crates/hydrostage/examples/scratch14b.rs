use hydrostage::*;
fn d() -> SimulationSettings {
    SimulationSettings {
        model: ModelKind::Refined,
        integrator: IntegratorKind::Dopri5,
        ..SimulationSettings::default()
    }
}
fn ap(r: &Rocket, s: &SimulationSettings) -> f64 {
    simulate_summary(r, &Environment::default(), s)
        .unwrap()
        .apogee_m
}
fn without(name: &str) -> Mends {
    let mut m = Mends::ALL_ON;
    *m.get_mut(name).unwrap() = false;
    m
}
fn main() {
    let r = Rocket::chang_weng_table1();
    let on = ap(&r, &d());
    println!("on {on:.4}");
    for n in [
        "no_jet_pressure_thrust",
        "unsteady_outflow",
        "discharge_coefficient",
        "polytropic_gas",
        "compressible_air_phase",
        "air_mass",
        "exact_separation",
    ] {
        println!(
            "{n} {:.4}",
            ap(
                &r,
                &SimulationSettings {
                    mends: without(n),
                    ..d()
                }
            )
        );
    }
    let specs: Vec<_> = (0..2)
        .map(|i| {
            let mut s = r.stages()[i].spec().clone();
            s.discharge_coefficient = 0.9;
            s
        })
        .collect();
    let cd = Rocket::from_specs("c", specs, &[3.75 * ATM]).unwrap();
    println!(
        "cd0.9 {:.4} off {:.4}",
        ap(&cd, &d()),
        ap(
            &cd,
            &SimulationSettings {
                mends: without("discharge_coefficient"),
                ..d()
            }
        )
    );
    let n = SimulationSettings {
        polytropic_exponent: Some(1.2),
        ..d()
    };
    println!(
        "n1.2 {:.4} off {:.4}",
        ap(&r, &n),
        ap(
            &r,
            &SimulationSettings {
                mends: without("polytropic_gas"),
                ..n
            }
        )
    );
    let sharp_specs: Vec<_> = (0..2)
        .map(|i| {
            let mut s = r.stages()[i].spec().clone();
            s.neck_length = 0.0;
            s
        })
        .collect();
    let sharp = Rocket::from_specs("s", sharp_specs, &[3.75 * ATM]).unwrap();
    let at = SimulationSettings {
        quasi_steady_time: 1e-2,
        ..d()
    };
    let reference = ap(
        &sharp,
        &SimulationSettings {
            rtol: Some(1e-12),
            atol: Some(1e-12),
            ..at
        },
    );
    for dt in [100e-6, 25e-6, 6.25e-6] {
        println!(
            "sharp euler qs10ms dt {dt} err {:.5}",
            ap(
                &sharp,
                &SimulationSettings {
                    integrator: IntegratorKind::Euler,
                    dt,
                    ..at
                }
            ) - reference
        );
    }
    let reference = ap(
        &r,
        &SimulationSettings {
            rtol: Some(1e-12),
            atol: Some(1e-12),
            ..d()
        },
    );
    for dt in [100e-6, 25e-6, 6.25e-6] {
        println!(
            "default euler dt {dt} err {:.5}",
            ap(
                &r,
                &SimulationSettings {
                    integrator: IntegratorKind::Euler,
                    dt,
                    ..d()
                }
            ) - reference
        );
    }
    let s0 = simulate_summary(&sharp, &Environment::default(), &d()).unwrap();
    let s1 = simulate_summary(
        &sharp,
        &Environment::default(),
        &SimulationSettings {
            quasi_steady_time: 0.0,
            ..d()
        },
    )
    .unwrap();
    println!(
        "sharp default {:.5} steps {} qs0 {:.5} steps {}",
        s0.apogee_m, s0.stats.steps, s1.apogee_m, s1.stats.steps
    );
    let s0 = simulate_summary(&r, &Environment::default(), &d()).unwrap();
    let s1 = simulate_summary(
        &r,
        &Environment::default(),
        &SimulationSettings {
            quasi_steady_time: 0.0,
            ..d()
        },
    )
    .unwrap();
    println!(
        "neck default {:.5} steps {} ev {} qs0 {:.5} steps {}",
        s0.apogee_m, s0.stats.steps, s0.stats.evaluations, s1.apogee_m, s1.stats.steps
    );
    for m in [ModelKind::ChangWeng, ModelKind::Refined] {
        for i in [IntegratorKind::Euler, IntegratorKind::Dopri5] {
            let s = simulate_summary(
                &r,
                &Environment::default(),
                &SimulationSettings {
                    model: m,
                    integrator: i,
                    ..SimulationSettings::default()
                },
            )
            .unwrap();
            println!(
                "T1 {m:?} {i:?} apogee {:.3} max {:.1} 1ms {:.1}",
                s.apogee_m, s.max_acceleration_m_s2, s.max_acceleration_1ms_m_s2
            );
        }
    }
}
