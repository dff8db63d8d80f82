//! Unit tests of the refined model's forms: each against the equations it solves.

use super::*;
use crate::flight::{refined_model, IntegratorKind, ModelKind, SimulationSettings};
use crate::models::state::compose;
use crate::models::{End, Model, Phase, PhaseEnd, Segment};
use crate::vehicle::{Rocket, StageSpec};

/// Every regime of the model.
const EVERY_REGIME: [Regime; 6] = [
    Regime::Waiting,
    Regime::Water,
    Regime::WaterQuasiSteady,
    Regime::Air,
    Regime::AirSubsonic,
    Regime::Coast,
];

fn env() -> Environment {
    Environment::default()
}

/// The model as a flight with `settings` flies it.
fn model(settings: SimulationSettings) -> Refined {
    refined_model(&settings, &env())
}

fn adaptive() -> SimulationSettings {
    SimulationSettings {
        model: ModelKind::Refined,
        integrator: IntegratorKind::Dopri5,
        ..SimulationSettings::default()
    }
}

fn stage(f: impl FnOnce(&mut StageSpec)) -> Stage {
    let mut spec = Rocket::chang_weng_table1().stages()[0].spec().clone();
    f(&mut spec);
    Stage::new(spec).unwrap()
}

/// Relative closeness.
#[track_caller]
fn close(what: &str, a: f64, e: f64, rel: f64) {
    assert!(
        (a - e).abs() <= rel * e.abs().max(1e-300),
        "{what}: {a:e} vs {e:e} (rel {:.2e})",
        ((a - e) / e).abs()
    );
}

/// The water-phase state of Table 1's stage 1 with `water` kg left, flying at 20 m/s
/// 10 m up, outlet velocity `u`.
fn flying(m: &Refined, stage: &Stage, water: f64, u: f64) -> StateVec {
    let mut tank = m.initial_tank(stage, &env());
    tank[WATER_MASS] = water;
    tank[GAS_PRESSURE] = m.gas_law_pressure(stage, &env(), water);
    tank[OUTLET] = u;
    compose(10.0, 20.0, &tank)
}

/// The two equations of mend 2 hold for what `evaluate` returns: unsteady Bernoulli
/// `B du/dt + ½(1 − r²)u² = (P − P_a)/ρ + (g + a)h` and `M a = F − D − M g` with
/// `F = ρ A_e' u²(1 − r) + m_w r du/dt`; with and without a neck, and with C_d < 1.
#[test]
fn unsteady_form_solves_both_equations() {
    let e = env();
    let m = model(adaptive());
    for (neck, cd) in [(0.0, 1.0), (0.05, 1.0), (0.0, 0.8), (0.03, 0.9)] {
        let s = stage(|s| {
            s.neck_length = neck;
            s.discharge_coefficient = cd;
        });
        let seg = Segment {
            stage: &s,
            env: &e,
            payload_mass: 0.3,
            prepared: &model(adaptive()).prepare(&s, &e),
        };
        for (water, u) in [(0.5, 5.0), (0.3, 36.0), (0.05, 41.0)] {
            let y = flying(&m, &s, water, u);
            let ev = m.evaluate(&seg, Regime::Water, &y);
            let a = ev.dy[VELOCITY];
            let u_dot = ev.dy[TANK + OUTLET];
            let ae = cd * s.nozzle_area();
            let r = ae / s.inner_area();
            let h = water / (e.water_density * s.inner_area());
            let psi = s.bottle_volume() - water / e.water_density;
            let p = s.pressure() * (s.air_volume() / psi).powf(1.4);
            let b = h * r + neck;
            let lhs = b * u_dot + 0.5 * (1.0 - r * r) * u * u;
            let rhs = (p - e.ambient_pressure) / e.water_density + (e.gravity + a) * h;
            close("Bernoulli", lhs, rhs, 1e-12);
            let f = e.water_density * ae * u * u * (1.0 - r) + water * r * u_dot;
            close("thrust", ev.thrust, f, 1e-12);
            let mass = s.dry_mass() + water + m.charge(&s, &e).mass + 0.3;
            close("mass", ev.mass, mass, 1e-15);
            close("motion", mass * a, f - ev.drag - mass * e.gravity, 1e-12);
            close("mass flow", ev.mass_flow, e.water_density * ae * u, 1e-15);
            assert_eq!(ev.dy[TANK + WATER_MASS], -ev.mass_flow);
        }
    }
}

/// The quasi-steady form: `u² = 2((P − P_a)/ρ + (g + a)h − B du/dt)/(1 − r²)` (the
/// unsteady Bernoulli equation) at the acceleration it returns, with du/dt from the chain
/// rule of the quasi-steady velocity, and the thrust with that du/dt.
#[test]
fn quasi_steady_form_solves_its_equations() {
    let e = env();
    let settings = SimulationSettings {
        polytropic_exponent: Some(1.2),
        ..adaptive()
    };
    let m = model(settings);
    let s = stage(|s| s.discharge_coefficient = 0.9);
    let seg = Segment {
        stage: &s,
        env: &e,
        payload_mass: 0.3,
        prepared: &model(adaptive()).prepare(&s, &e),
    };
    let y = flying(&m, &s, 0.3, 0.0);
    let ev = m.evaluate(&seg, Regime::WaterQuasiSteady, &y);
    let a = ev.dy[VELOCITY];
    let (ae, n) = (0.9 * s.nozzle_area(), 1.2);
    let r = ae / s.inner_area();
    let h = 0.3 / (e.water_density * s.inner_area());
    let psi = s.bottle_volume() - 0.3 / e.water_density;
    let p = s.pressure() * (s.air_volume() / psi).powf(n);
    let u_dot = -(n * p * ae / (e.water_density * psi) + (e.gravity + a) * r) / (1.0 - r * r);
    let b = h * r + s.neck_length();
    let u2 = 2.0 * ((p - e.ambient_pressure) / e.water_density + (e.gravity + a) * h - b * u_dot)
        / (1.0 - r * r);
    close("u²", ev.jet_velocity * ev.jet_velocity, u2, 1e-12);
    let f = e.water_density * ae * u2 * (1.0 - r) + 0.3 * r * u_dot;
    close("thrust", ev.thrust, f, 1e-12);
    close(
        "motion",
        ev.mass * a,
        f - ev.drag - ev.mass * e.gravity,
        1e-12,
    );
    // u is algebraic here: slot 2 is frozen.
    assert_eq!(ev.dy[TANK + OUTLET], 0.0);
}

/// On the pad with the net force down, the water feels g (a = 0), and the sign of the
/// returned acceleration is the sign of the net force.
#[test]
fn the_pad_holds_the_water_at_g() {
    let e = env();
    let m = model(adaptive());
    let s = stage(|s| s.dry_mass = 1000.0);
    let seg = Segment {
        stage: &s,
        env: &e,
        payload_mass: 0.0,
        prepared: &model(adaptive()).prepare(&s, &e),
    };
    let mut y = flying(&m, &s, 0.5, 20.0);
    y[HEIGHT] = 0.0;
    y[VELOCITY] = 0.0;
    let ev = m.evaluate(&seg, Regime::Water, &y);
    assert!(ev.dy[VELOCITY] < 0.0);
    let col = m.column(&s, &e, &tank_of(&y));
    let b = Refined::inertance(&s, &col);
    let u_dot = (col.drive - 0.5 * (1.0 - col.r * col.r) * 400.0) / b;
    close("du/dt at a = 0", ev.dy[TANK + OUTLET], u_dot, 1e-12);
    let qs = m.evaluate(&seg, Regime::WaterQuasiSteady, &y);
    let (s0, _) = m.quasi_steady_rate(&e, &col);
    let u2 = 2.0 * (col.drive - b * s0) / (1.0 - col.r * col.r);
    close("u_qs at a = 0", qs.jet_velocity, u2.sqrt(), 1e-12);
}

/// Mend 1 off adds the paper's `P_a A_e`; mend 6 off drops the gas from the mass. (In
/// the paper's water phase, mend 2 off, so that the outflow does not depend on a.)
#[test]
fn jet_pressure_thrust_and_gas_mass_switches() {
    let e = env();
    let s = stage(|_| {});
    let seg = Segment {
        stage: &s,
        env: &e,
        payload_mass: 0.0,
        prepared: &model(adaptive()).prepare(&s, &e),
    };
    let mut mends = Mends::ALL_ON;
    mends.unsteady_outflow = false;
    let on = model(SimulationSettings {
        mends,
        ..adaptive()
    });
    mends.no_jet_pressure_thrust = false;
    mends.air_mass = false;
    let off = model(SimulationSettings {
        mends,
        ..adaptive()
    });
    let y = flying(&on, &s, 0.4, 0.0);
    let a = on.evaluate(&seg, Regime::Water, &y);
    let b = off.evaluate(&seg, Regime::Water, &y);
    let gas = on.charge(&s, &e).mass;
    close("gas mass", a.mass - b.mass, gas, 1e-9);
    close(
        "P_a A_e",
        b.thrust - a.thrust,
        e.ambient_pressure * s.nozzle_area(),
        1e-9,
    );
    let tank = on.initial_tank(&s, &e);
    close(
        "carried",
        on.carried_mass(&s, &e, &tank) - off.carried_mass(&s, &e, &tank),
        gas,
        1e-12,
    );
}

/// The gas: `m_a = P V/(R T)` at launch; the pressure is continuous from the water phase
/// into the air phase at burnout, and into the coast at the end of the air phase.
#[test]
fn gas_state_is_continuous_across_phases() {
    let e = env();
    for compressible in [true, false] {
        let mut mends = Mends::ALL_ON;
        mends.compressible_air_phase = compressible;
        let m = model(SimulationSettings {
            mends,
            polytropic_exponent: Some(1.25),
            ..adaptive()
        });
        let s = stage(|_| {});
        let mut tank = m.initial_tank(&s, &e);
        close(
            "m_a",
            m.charge(&s, &e).mass,
            810_400.0 * 0.0019 / (287.05 * 298.15),
            1e-12,
        );
        let waiting = m.tank_view(Regime::Waiting, &s, &e, &tank);
        close("P at launch", waiting.pressure, 810_400.0, 1e-14);
        // Slot 1 at burnout as the gas law gives it (a flight's follows it to within
        // the tolerance).
        tank[WATER_MASS] = 1e-12;
        tank[GAS_PRESSURE] = m.gas_law_pressure(&s, &e, 1e-12);
        let before = m.tank_view(Regime::WaterQuasiSteady, &s, &e, &tank);
        m.end(End::Phase(PhaseEnd::WaterDepleted), &s, &e, &mut tank);
        assert_eq!(m.regime(PhaseEnd::WaterDepleted.next()), Regime::Air);
        let after = m.tank_view(Regime::Air, &s, &e, &tank);
        let p_b = 810_400.0 * (0.0019_f64 / 0.0025).powf(1.25);
        close("P_b (water)", before.pressure, p_b, 1e-9);
        close("P_b (air)", after.pressure, p_b, 1e-12);
        close("Ψ_b", after.air_volume, 0.0025, 1e-12);
        // End of the air phase: clamped to P_a, the gas mass lowered to match.
        tank[OUTLET] = 0.0;
        assert!(
            m.end_value(
                End::Phase(PhaseEnd::AirDepleted),
                Regime::Air,
                &s,
                &e,
                &tank
            ) >= 0.0
        );
        let m0 = tank[GAS_MASS];
        m.end(End::Phase(PhaseEnd::AirDepleted), &s, &e, &mut tank);
        assert_eq!(m.regime(PhaseEnd::AirDepleted.next()), Regime::Coast);
        let coast = m.tank_view(Regime::Coast, &s, &e, &tank);
        close("P_a", coast.pressure, e.ambient_pressure, 1e-12);
        assert!(tank[GAS_MASS] < m0);
    }
}

/// In the air phase, σ and m_a move together along the isentrope:
/// `dP/dt = 2σ dσ/dt = k P (dm_a/dt)/m_a` (mend 5), and for the paper's air phase
/// `dP/dt = −n P (dΨ/dt)/Ψ` with the growing volume.
#[test]
fn air_phase_rates_follow_the_isentrope() {
    let e = env();
    let s = stage(|s| s.discharge_coefficient = 0.85);
    let seg = Segment {
        stage: &s,
        env: &e,
        payload_mass: 0.0,
        prepared: &model(adaptive()).prepare(&s, &e),
    };
    let m = model(adaptive());
    let charge = m.charge(&s, &e);
    // Choked, subsonic, and just above ambient.
    for p in [5e5, 1.5e5, 101_325.0 * (1.0 + 1e-10)] {
        let sigma = (p - e.ambient_pressure).sqrt();
        let gas = charge.mass * (p / charge.burnout_pressure).powf(1.0 / 1.4);
        let y = compose(10.0, 20.0, &[0.0, gas, sigma]);
        let phase = if p > 1.9 * e.ambient_pressure {
            Regime::Air
        } else {
            Regime::AirSubsonic
        };
        let ev = m.evaluate(&seg, phase, &y);
        let p_dot = 2.0 * sigma * ev.dy[TANK + OUTLET];
        let by_mass = 1.4 * p * ev.dy[TANK + GAS_MASS] / gas;
        close("dP/dt", p_dot, by_mass, 1e-9);
        assert!(ev.dy[TANK + OUTLET] < 0.0 && ev.dy[TANK + OUTLET].is_finite());
    }
    // At σ = 0 the rate is finite and negative: σ crosses zero at a finite slope.
    let gas = charge.mass * (e.ambient_pressure / charge.burnout_pressure).powf(1.0 / 1.4);
    let ev = m.evaluate(
        &seg,
        Regime::AirSubsonic,
        &compose(10.0, 20.0, &[0.0, gas, 0.0]),
    );
    assert!(ev.dy[TANK + OUTLET] < 0.0 && ev.dy[TANK + OUTLET].is_finite());
    assert_eq!((ev.mass_flow, ev.thrust), (0.0, 0.0));

    let mut mends = Mends::ALL_ON;
    mends.compressible_air_phase = false;
    let paper = model(SimulationSettings {
        mends,
        ..adaptive()
    });
    let p = 3e5;
    let sigma = (p - e.ambient_pressure).sqrt();
    let tank = [0.0, charge.mass * 0.5, sigma];
    let view = paper.tank_view(Regime::Air, &s, &e, &tank);
    let ev = paper.evaluate(&seg, Regime::Air, &compose(10.0, 20.0, &tank));
    let r = 0.85 * s.nozzle_area() / s.inner_area();
    let ve = (2.0 * (p - e.ambient_pressure) / (e.air_density * (1.0 - r * r))).sqrt();
    close("Eq. (11)", ev.jet_velocity, ve, 1e-12);
    close(
        "Eq. (20)",
        ev.thrust,
        e.air_density * 0.85 * s.nozzle_area() * ve * ve,
        1e-12,
    );
    let psi_dot = 0.85 * s.nozzle_area() * ve;
    close(
        "Eq. (13)",
        2.0 * sigma * ev.dy[TANK + OUTLET],
        -1.4 * p * psi_dot / view.air_volume,
        1e-12,
    );
    assert!(view.air_volume > s.bottle_volume());
}

/// The quasi-steady switch: Table 1's stage 1 at launch with a sharp-edged orifice
/// (`neck_length = 0`: τ ≈ 0.14 ms < 0.3 ms) waits for its start-up transient; once u has
/// settled it switches; a tiny nozzle switches at once; with `quasi_steady_time = 0`
/// never.
#[test]
fn quasi_steady_switch_waits_for_the_start_up_transient() {
    let e = env();
    let m = model(adaptive());
    let s = stage(|s| s.neck_length = 0.0);
    let end = |m: &Refined, s: &Stage, tank: &Tank| {
        m.end_value(
            End::Regime(Regime::WaterQuasiSteady),
            Regime::Water,
            s,
            &e,
            tank,
        )
    };
    let mut tank = m.initial_tank(&s, &e);
    let g0 = end(&m, &s, &tank);
    assert!(g0 < 0.0, "{g0}");
    let u_qs = Refined::static_velocity(&m.column(&s, &e, &tank));
    tank[OUTLET] = u_qs;
    assert!(end(&m, &s, &tank) >= 0.0);
    // Every end but the switch is far off at the start.
    let start = m.initial_tank(&s, &e);
    for end in [
        End::Phase(PhaseEnd::WaterDepleted),
        End::Phase(PhaseEnd::AirDepleted),
    ] {
        assert!(m.end_value(end, Regime::Water, &s, &e, &start) < 0.0);
    }

    let tiny = stage(|s| {
        s.nozzle_area = 1e-7;
        s.neck_length = 0.0;
    });
    let tank = m.initial_tank(&tiny, &e);
    assert!(end(&m, &tiny, &tank) >= 0.0);

    let never = model(SimulationSettings {
        quasi_steady_time: 0.0,
        ..adaptive()
    });
    let mut tank = never.initial_tank(&s, &e);
    tank[OUTLET] = u_qs;
    assert!(end(&never, &s, &tank) < 0.0);
    assert!(end(&never, &tiny, &tank) < 0.0);
    // The switch, a change of form, leaves the tank as it is.
    let before = tank;
    never.end(End::Regime(Regime::WaterQuasiSteady), &s, &e, &mut tank);
    assert_eq!(tank, before);
}

/// Out-of-range states an integrator may try never give NaN.
#[test]
fn no_nan_for_odd_trial_states() {
    let e = env();
    for mends in [Mends::ALL_ON, {
        let mut m = Mends::ALL_ON;
        m.unsteady_outflow = false;
        m.compressible_air_phase = false;
        m
    }] {
        let m = model(SimulationSettings {
            mends,
            ..adaptive()
        });
        let s = stage(|_| {});
        let seg = Segment {
            stage: &s,
            env: &e,
            payload_mass: 0.0,
            prepared: &model(adaptive()).prepare(&s, &e),
        };
        for tank in [
            [-1e-6, 0.018, 30.0],
            [-1e-6, 0.018, -1e-3],
            [0.0, 0.0, 0.0],
            [0.0, -1e-9, -5.0],
            [1e-15, 0.018, 0.0],
        ] {
            for phase in [
                Regime::Water,
                Regime::WaterQuasiSteady,
                Regime::Air,
                Regime::Coast,
                Regime::Waiting,
            ] {
                // Slot 1 is a pressure while the stage holds water: 0.018 kg of gas
                // stands for 5.4 bar.
                let mut tank = tank;
                if holds_water(phase, &tank) {
                    tank[GAS_PRESSURE] *= 3e7;
                }
                let ev = m.evaluate(&seg, phase, &compose(0.0, 0.0, &tank));
                assert!(
                    ev.dy.iter().all(|x| x.is_finite()) && ev.thrust.is_finite(),
                    "{phase:?} {tank:?} {ev:?}"
                );
                let view = m.tank_view(phase, &s, &e, &tank);
                assert!(view.pressure.is_finite() && view.pressure >= 0.0);
                for &end in m.ends(phase) {
                    assert!(m.end_value(end, phase, &s, &e, &tank).is_finite());
                }
            }
        }
    }
}

/// The record names every regime: each label the model gives, and each phase's name, is
/// one of `StageSample::LABELS` (whose index the record keeps).
#[test]
fn every_label_is_one_the_record_keeps() {
    use crate::flight::StageSample;
    let m = model(adaptive());
    for regime in EVERY_REGIME {
        if let Some(label) = m.label(regime) {
            assert!(StageSample::LABELS.contains(&label), "{label}");
        }
    }
    for phase in [Phase::Waiting, Phase::Water, Phase::Air, Phase::Coast] {
        assert!(StageSample::LABELS.contains(&phase.as_str()), "{phase:?}");
    }
}

/// What `end_reads_motion` declares holds: every end it calls the tank's alone gives the
/// same event value (to the bit) whatever the body's height, velocity and gravity along its
/// axis, for every regime and both water-phase forms; and the two it calls motion's do
/// change with them (so the declaration is not vacuous).
#[test]
fn ends_that_read_only_the_tank_ignore_the_motion() {
    let e = env();
    let tilted = Environment {
        gravity: e.gravity * 0.5,
        ..e
    };
    let s = stage(|_| {});
    let mut paper_water = Mends::ALL_ON;
    paper_water.unsteady_outflow = false;
    let ends = [
        End::Phase(PhaseEnd::WaterDepleted),
        End::Phase(PhaseEnd::AirDepleted),
        End::Regime(Regime::WaterQuasiSteady),
        End::Regime(Regime::AirSubsonic),
        End::Regime(Regime::Air),
    ];
    let mut motion_read = 0;
    for mends in [Mends::ALL_ON, paper_water] {
        let m = model(SimulationSettings {
            mends,
            ..adaptive()
        });
        let prepared = m.prepare(&s, &e);
        let seg = |env| Segment {
            stage: &s,
            env,
            payload_mass: 0.1,
            prepared: &prepared,
        };
        // A water-phase tank part-way (u settled near its quasi-steady value) and the same
        // tank on a body elsewhere, faster, under half the gravity.
        let y = flying(&m, &s, 0.3, 36.0);
        let mut moved = y;
        moved[HEIGHT] = 40.0;
        moved[VELOCITY] = -7.0;
        for regime in EVERY_REGIME {
            for &end in &ends {
                let a = m.end_value_at(end, regime, &seg(&e), &y);
                let b = m.end_value_at(end, regime, &seg(&tilted), &moved);
                if m.end_reads_motion(end, regime) {
                    motion_read += usize::from(a != b);
                } else {
                    assert_eq!(
                        a.to_bits(),
                        b.to_bits(),
                        "{end:?} in {regime:?}: {a} vs {b}"
                    );
                }
            }
        }
    }
    // The quasi-steady switch in the water phase (both forms) and the paper's water end.
    assert!(motion_read >= 2, "{motion_read}");
}
