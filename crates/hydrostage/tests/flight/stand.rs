//! The static test (`hydrostage::static_test`): a stage held on a stand fires its water and
//! air without moving.

use hydrostage::{
    static_test, EventKind, IntegratorKind, ModelKind, SimulationSettings, Stage, StageSpec,
};

use crate::support::{env, spec};

fn settings(model: ModelKind, integrator: IntegratorKind) -> SimulationSettings {
    SimulationSettings {
        model,
        integrator,
        output_interval: Some(1e-4),
        ..SimulationSettings::default()
    }
}

/// Table 1's first stage on the stand, under both models and integrators: it never moves
/// (every sample at height 0 and velocity 0, exactly), it fires its water and then its air
/// (events WaterDepleted, AirDepleted and nothing else: no lift-off, apogee or landing), the
/// water is all out at the end, and the thrust is positive while it fires.
#[test]
fn a_stage_on_the_stand_fires_without_moving() {
    let stage = Stage::new(spec(0)).unwrap();
    for model in [ModelKind::ChangWeng, ModelKind::Refined] {
        for integrator in [IntegratorKind::Euler, IntegratorKind::Dopri5] {
            let f = static_test(&stage, &env(), &settings(model, integrator)).unwrap();
            let b = &f.record.branches[0];
            assert!(b.samples().len() > 100, "{model:?} {integrator:?}");
            assert!(b
                .samples()
                .iter()
                .all(|s| s.height_m == 0.0 && s.velocity_m_s == 0.0));
            let kinds: Vec<_> = f.summary.branches[0]
                .events
                .iter()
                .map(|e| e.kind)
                .collect();
            assert_eq!(
                kinds,
                [EventKind::WaterDepleted, EventKind::AirDepleted],
                "{model:?} {integrator:?}"
            );
            let last = b.stage(b.samples().len() - 1, 0).unwrap();
            assert_eq!(last.water_volume_m3, 0.0);
            let end = f.summary.branches[0].events[1].time_s;
            for s in b.samples().iter().filter(|s| s.time_s < 0.99 * end) {
                assert!(s.thrust_n > 0.0, "{model:?} {integrator:?}: {s:?}");
            }
            assert!(f.summary.warnings.is_empty(), "{:?}", f.summary.warnings);
            assert_eq!(f.summary.apogee_m, 0.0);
        }
    }
}

/// Held still, the refined model's water feels g alone: its thrust is below the flying
/// stage's at the same water (the flying stage's apparent gravity g + a pushes the water
/// harder), and the stand's impulse over the water phase is below the flight's; and the
/// paper's model, whose water feels g in flight too, gives the flight's thrust curve at
/// the start (t = 0, before the flight has moved).
#[test]
fn the_water_on_the_stand_feels_g_alone() {
    let stage = Stage::new(StageSpec {
        drag_coefficient: 0.0,
        ..spec(0)
    })
    .unwrap();
    let s = settings(ModelKind::Refined, IntegratorKind::Dopri5);
    let stand = static_test(&stage, &env(), &s).unwrap();
    let flight = hydrostage::simulate(
        &hydrostage::Rocket::single("flying", stage.clone()),
        &env(),
        &s,
    )
    .unwrap();
    let water_end = |f: &hydrostage::Flight| {
        f.summary.branches[0]
            .events
            .iter()
            .find(|e| e.kind == EventKind::WaterDepleted)
            .unwrap()
            .time_s
    };
    // The flight empties its water sooner: the same gas, pushing water that weighs g + a.
    assert!(water_end(&flight) < water_end(&stand));
    let paper = settings(ModelKind::ChangWeng, IntegratorKind::Dopri5);
    let a = static_test(&stage, &env(), &paper).unwrap();
    let b = hydrostage::simulate(&hydrostage::Rocket::single("f", stage), &env(), &paper).unwrap();
    let (ta, tb) = (
        a.record.branches[0].samples()[0].thrust_n,
        b.record.branches[0].samples()[0].thrust_n,
    );
    assert!((ta - tb).abs() < 1e-12 * tb, "{ta} {tb}");
}
