//! The event sequence of each branch of the Table 1 flight, and the separation rule.

use hydrostage::{simulate, Event, EventKind, Flight};

use crate::support::table1::{DP, DT, P0};
use crate::support::{env, rocket, settings};

fn table1_flight() -> Flight {
    simulate(&rocket(), &env(), &settings()).unwrap()
}

fn kinds(events: &[Event]) -> Vec<(EventKind, Option<usize>)> {
    events.iter().map(|e| (e.kind, e.stage)).collect()
}

#[test]
fn each_branch_has_its_exact_event_sequence() {
    use EventKind::*;
    let f = table1_flight();
    let s = &f.summary;
    assert_eq!(s.branches.len(), 2);
    assert_eq!(f.record.branches.len(), 2);
    let (main, spent) = (&s.branches[0], &s.branches[1]);
    assert_eq!(main.first_stage, 1);
    assert_eq!(spent.first_stage, 1);
    assert_eq!(
        kinds(&main.events),
        [
            (LiftOff, None),
            (WaterDepleted, Some(1)),
            (Separation, Some(1)),
            (WaterDepleted, Some(2)),
            (AirDepleted, Some(2)),
            (Apogee, None),
            (Landing, None),
        ]
    );
    assert_eq!(
        kinds(&spent.events),
        [
            (Separation, Some(1)),
            (AirDepleted, Some(1)),
            (Apogee, None),
            (Landing, None)
        ]
    );
    for b in &s.branches {
        assert!(b.landed, "{}", b.name);
        for w in b.events.windows(2) {
            assert!(
                w[1].time_s > w[0].time_s,
                "{}: {:?} then {:?}",
                b.name,
                w[0],
                w[1]
            );
        }
        let landing = b.events.last().unwrap();
        assert_eq!(landing.height_m, 0.0);
        assert_eq!(b.end_time_s, landing.time_s);
    }
    assert_eq!(s.flight_time_s, main.end_time_s);
    // The summary's apogee is the main branch's, and its Apogee event is at most one step
    // past it (the event fires at the end of the first step with V <= 0).
    assert_eq!(s.apogee_m, main.apogee_m);
    let apogee = main.events.iter().find(|e| e.kind == Apogee).unwrap();
    assert!(apogee.velocity_m_s <= 0.0);
    assert!((apogee.time_s - s.apogee_time_s).abs() <= DT * 1.000_001);
    // Burnout is the main body's last AirDepleted.
    let burnout = s.burnout.unwrap();
    let air = main.events.iter().find(|e| e.kind == AirDepleted).unwrap();
    assert_eq!(
        (burnout.time_s, burnout.height_m, burnout.velocity_m_s),
        (air.time_s, air.height_m, air.velocity_m_s)
    );
}

#[test]
fn branches_are_continuous_across_separation() {
    let f = table1_flight();
    let s = &f.summary;
    let sep = s.separation().unwrap();
    assert_eq!(s.separations.len(), 1);
    assert_eq!(sep.lower_stage, 1);
    let on_main = s.branches[0]
        .events
        .iter()
        .find(|e| e.kind == EventKind::Separation)
        .unwrap();
    let on_spent = &s.branches[1].events[0];
    // The spent branch starts where the main branch was: the same instant, exactly.
    for e in [on_main, on_spent] {
        assert_eq!(
            (e.time_s, e.height_m, e.velocity_m_s),
            (sep.time_s, sep.height_m, sep.velocity_m_s)
        );
    }
    let main = f.record.branches[0].samples();
    let spent = f.record.branches[1].samples();
    let i = main.iter().position(|x| x.firing_stage == 2).unwrap();
    let (before, after) = (&main[i - 1], &main[i]);
    assert_eq!(before.firing_stage, 1);
    // After separation the upper stage fires from the same (t, S, V) as the spent stage.
    assert_eq!(
        (after.time_s, after.height_m, after.velocity_m_s),
        (sep.time_s, sep.height_m, sep.velocity_m_s)
    );
    assert_eq!(
        (spent[0].time_s, spent[0].height_m, spent[0].velocity_m_s),
        (sep.time_s, sep.height_m, sep.velocity_m_s)
    );
    assert_eq!(spent[0].firing_stage, 1);
    // One Euler step links the last stack sample to the separation state (Eqs. 18-19);
    // tolerance: rounding of one addition, 1e-12 relative.
    let tol = |x: f64| 1e-12 * x.abs().max(1.0);
    assert!((after.time_s - (before.time_s + DT)).abs() < tol(after.time_s));
    assert!(
        (after.height_m - (before.height_m + before.velocity_m_s * DT)).abs() < tol(after.height_m)
    );
    assert!(
        (after.velocity_m_s - (before.velocity_m_s + before.acceleration_m_s2 * DT)).abs()
            < tol(after.velocity_m_s)
    );
    // The bodies part: the stack's mass splits into the upper stage's and the spent one's.
    assert!((before.mass_kg - (after.mass_kg + spent[0].mass_kg)).abs() < 1e-12);
}

#[test]
fn separation_happens_in_the_first_step_with_upper_minus_lower_at_least_dp() {
    let f = table1_flight();
    let sep = *f.summary.separation().unwrap();
    // DP = 3.75 atm = 379 968.75 Pa; the upper stage is frozen at its launch pressure.
    assert_eq!(DP, 379_968.75);
    assert_eq!(sep.upper_pressure_pa, P0);
    assert!(
        sep.upper_pressure_pa - sep.lower_pressure_pa >= DP,
        "{} - {} < DP",
        sep.upper_pressure_pa,
        sep.lower_pressure_pa
    );
    let main = &f.record.branches[0];
    let i = main
        .samples()
        .iter()
        .position(|x| x.firing_stage == 2)
        .unwrap();
    // The sample one step earlier still had the stages joined, short of DP.
    let lower = main.stage(i - 1, 0).unwrap();
    let upper = main.stage(i - 1, 1).unwrap();
    assert_eq!(upper.pressure_pa, P0);
    assert!(
        upper.pressure_pa - lower.pressure_pa < DP,
        "one step before separation: {} - {} >= DP",
        upper.pressure_pa,
        lower.pressure_pa
    );
    // ... and every stack sample before it too (the rule fires at the first such step).
    for j in 0..i {
        let lo = main.stage(j, 0).unwrap().pressure_pa;
        assert!(P0 - lo < DP, "sample {j}: {lo} Pa");
    }
    // The spent branch starts at the separation pressure; after separation the main
    // branch no longer holds stage 1.
    let spent = &f.record.branches[1];
    assert_eq!(
        spent.stage(0, 0).unwrap().pressure_pa,
        sep.lower_pressure_pa
    );
    assert!(spent.stage(0, 1).is_none());
    assert!(main.stage(i, 0).is_none());
    assert_eq!(main.stage(i, 1).unwrap().pressure_pa, P0);
}

#[test]
fn phase_ends_leave_the_tank_as_paper_model_md_says() {
    // WaterDepleted: water clamped to 0, air to the bottle volume, pressure from Eq. (13)
    // at Ψ_b: 810 400 · (0.0019 / 0.0025)^1.4 ≈ 551 872.13 Pa for stage 1 and
    // 810 400 · (0.00048 / 0.0006)^1.4 for stage 2.
    // AirDepleted: pressure clamped to P_e (the volume where Eq. (13) gives P_e).
    // Tolerance 1e-9 relative: one powf each way (rounding ~1e-15).
    use crate::support::close;
    use crate::support::table1::{K, PE, PSI_B1, PSI_B2, PSI_W1, PSI_W2};
    let f = table1_flight();
    let main = &f.record.branches[0];
    let spent = &f.record.branches[1];
    let at = |rec: &hydrostage::flight::BranchRecord, t: f64, stage: usize| {
        let i = rec
            .samples()
            .iter()
            .position(|x| x.time_s == t)
            .expect("a sample at the event");
        *rec.stage(i, stage).unwrap()
    };
    let events = &f.summary.branches[0].events;
    let water1 = events[1];
    let water2 = events[3];
    let air2 = events[4];
    assert_eq!(
        (water1.kind, water2.kind, air2.kind),
        (
            EventKind::WaterDepleted,
            EventKind::WaterDepleted,
            EventKind::AirDepleted
        )
    );
    let s = at(main, water1.time_s, 0);
    assert_eq!((s.water_volume_m3, s.air_volume_m3), (0.0, PSI_B1));
    close(
        "P1 at water out",
        s.pressure_pa,
        P0 * ((PSI_B1 - PSI_W1) / PSI_B1).powf(K),
        1e-9,
    );
    close("P1 at water out, printed", s.pressure_pa, 551_872.13, 1e-8);
    assert_eq!(s.phase, hydrostage::Phase::Air);
    let s = at(main, water2.time_s, 1);
    assert_eq!((s.water_volume_m3, s.air_volume_m3), (0.0, PSI_B2));
    close(
        "P2 at water out",
        s.pressure_pa,
        P0 * ((PSI_B2 - PSI_W2) / PSI_B2).powf(K),
        1e-9,
    );
    let s = at(main, air2.time_s, 1);
    close("P2 at burnout", s.pressure_pa, PE, 1e-9);
    assert_eq!(s.phase, hydrostage::Phase::Coast);
    let air1 = f.summary.branches[1].events[1];
    assert_eq!(air1.kind, EventKind::AirDepleted);
    let s = at(spent, air1.time_s, 0);
    close("P1 at burnout", s.pressure_pa, PE, 1e-9);
    assert_eq!(s.phase, hydrostage::Phase::Coast);
}
