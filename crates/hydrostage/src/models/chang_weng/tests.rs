//! Each phase of the Chang & Weng model against the paper's printed equations, computed by
//! hand with the Table 1 numbers.
//!
//! Tolerance: 1e-9 relative throughout. The hand arithmetic below is the same handful of
//! IEEE operations as the library's, in a possibly different order, so the two agree to a
//! few ulps (~1e-15); 1e-9 leaves room for reordering and still catches any wrong term
//! (the smallest term checked, m_i (A_e/A_i) v̇_e at launch, is ~1 % of the thrust).

use super::{ChangWeng, OutletAcceleration};
use crate::models::state::{flat, vertical};
use crate::models::{Evaluation, Model, Phase, Segment};
use crate::{simulate, Environment, Rocket, Stage};

#[path = "../../../tests/flight/shared.rs"]
mod shared;
use shared::close;
use shared::table1::*;

fn env() -> Environment {
    Environment::default()
}

fn rocket() -> Rocket {
    Rocket::chang_weng_table1()
}

const REL: f64 = 1e-9;

/// Eq. (11), water, with the head h = m / (ρ A_i) (docs/models/chang-weng.md step 1).
fn ve_water(p: f64, m: f64, ai: f64, ae: f64) -> f64 {
    let h = m / (RHO * ai);
    ((2.0 * (p - PE) + 2.0 * RHO * G * h) / (RHO * (1.0 - (ae / ai) * (ae / ai)))).sqrt()
}

/// Eq. (11) for the air phase: ρ → ρ_air, h = 0 (docs/models/chang-weng.md, "Air propulsion").
fn ve_air(p: f64, ai: f64, ae: f64) -> f64 {
    (2.0 * (p - PE) / (RHO_AIR * (1.0 - (ae / ai) * (ae / ai)))).sqrt()
}

/// Eq. (13) from the launch state (P0, Ψ_air0) to Ψ.
fn p_at(psi0: f64, psi: f64) -> f64 {
    P0 * (psi0 / psi).powf(K)
}

/// ½ ρ_air V|V| A_cs C_D (Eq. (9)'s drag with V|V|, docs/models/chang-weng.md step 6).
fn drag(v: f64, acs: f64) -> f64 {
    0.5 * RHO_AIR * v * v.abs() * acs * CD
}

fn check(e: &Evaluation, dy: [f64; 5], thrust: f64, drag: f64, mass: f64) {
    for (j, (&a, &x)) in flat(&e.dy).iter().zip(&dy).enumerate() {
        close(&format!("dy[{j}]"), a, x, REL);
    }
    close("thrust", e.thrust, thrust, REL);
    close("drag", e.drag, drag, REL);
    close("mass", e.mass, mass, REL);
}

/// Payload of the stack while stage 1 fires: stage 2 dry + its 0.12 L of water.
const PAYLOAD: f64 = W2 + PSI_W2 * RHO;

/// The water-phase expectation of Eqs. (11)-(15), (12) and (9) at state (S, V, Ψ, m) of
/// stage 1 firing with the stack above it.
fn water_step_stage1(v: f64, psi: f64, m: f64, p: f64) -> ([f64; 5], f64, f64, f64) {
    let ve = ve_water(p, m, AI1, AE1); // Eq. (11)
    let psi_next = psi + AE1 * ve * DT; // Eq. (14)
    let p_next = p * (psi / psi_next).powf(K); // Eq. (13), one step
    let m_next = m - RHO * ve * AE1 * DT; // Eqs. (15), (17)
    let ve_next = ve_water(p_next, m_next, AI1, AE1); // Eq. (11) at t + Δt
    let ve_dot = (ve_next - ve) / DT; // Eq. (12)
    let mass = W1 + m + PAYLOAD; // Eq. (16) plus what stage 1 carries
    let r = AE1 / AI1;
    // Eq. (9): -D - M g + P_e A_e = M V̇ - m_i r v̇_e + (r - 1) ρ A_e v_e²
    let thrust = PE * AE1 + m * r * ve_dot - (r - 1.0) * RHO * AE1 * ve * ve;
    let d = drag(v, ACS1);
    let acc = (-d - mass * G + thrust) / mass;
    ([v, acc, AE1 * ve, -RHO * ve * AE1, 0.0], thrust, d, mass)
}

#[test]
fn water_phase_at_launch_eqs_11_12_13_9() {
    let r = rocket();
    let (s1, env) = (&r.stages()[0], env());
    let model = ChangWeng::paper(DT);
    let tank = model.initial_tank(s1, &env);
    // Ψ_air(0) = Ψ_b - Ψ_w = 0.0019 m³; m_i(0) = 0.0006 m³ · 997 kg/m³ = 0.5982 kg.
    close("Ψ_air(0)", tank[0], PSI_B1 - PSI_W1, REL);
    close("m_i(0)", tank[1], PSI_W1 * RHO, REL);
    let view = model.tank_view(Phase::Water, s1, &env, &tank);
    close("P(0)", view.pressure, P0, REL);
    close("water volume", view.water_volume, PSI_W1, REL);
    close("air volume", view.air_volume, PSI_B1 - PSI_W1, REL);

    let seg = Segment {
        stage: s1,
        env: &env,
        payload_mass: PAYLOAD,
        prepared: &ChangWeng::limit().prepare(s1, &env),
    };
    let y = vertical([0.0, 0.0, tank[0], tank[1], tank[2]]);
    let e = model.evaluate(&seg, Phase::Water, &y);
    let (dy, thrust, d, mass) = water_step_stage1(0.0, PSI_B1 - PSI_W1, PSI_W1 * RHO, P0);
    // M = 0.195 + 0.5982 + 0.174 + 0.11964 = 1.08684 kg.
    close("M by hand", mass, 1.086_84, 1e-12);
    check(&e, dy, thrust, d, mass);

    // The driver's first Euler step uses exactly this right-hand side.
    let f = simulate(&r, &env, &crate::SimulationSettings::default()).unwrap();
    let samples = f.record.branches[0].samples();
    close(
        "a(0) in the record",
        samples[0].acceleration_m_s2,
        dy[1],
        REL,
    );
    close("M(0) in the record", samples[0].mass_kg, mass, REL);
    close(
        "V(Δt) = V̇(0) Δt (Eq. 18)",
        samples[1].velocity_m_s,
        dy[1] * DT,
        REL,
    );
    close(
        "S(Δt) = S + V(0) Δt (Eq. 19)",
        samples[1].height_m,
        0.0,
        REL,
    );
}

#[test]
fn water_phase_in_flight_with_drag() {
    // Stage 1 half empty: 0.0003 m³ of water left, Ψ_air = 0.0022 m³, V = 20 m/s.
    let r = rocket();
    let (s1, env) = (&r.stages()[0], env());
    let model = ChangWeng::paper(DT);
    let (psi, m, v) = (0.0022, 0.0003 * RHO, 20.0);
    let p = p_at(PSI_B1 - PSI_W1, psi);
    let seg = Segment {
        stage: s1,
        env: &env,
        payload_mass: PAYLOAD,
        prepared: &ChangWeng::limit().prepare(s1, &env),
    };
    let y = vertical([5.0, v, psi, m, 0.0]);
    close(
        "P by Eq. (13)",
        model
            .tank_view(Phase::Water, s1, &env, &[psi, m, 0.0])
            .pressure,
        p,
        REL,
    );
    let e = model.evaluate(&seg, Phase::Water, &y);
    let (dy, thrust, d, mass) = water_step_stage1(v, psi, m, p);
    // ½ · 1.1839 · 20² · 0.00571 · 0.55 = 0.7436 N.
    close(
        "drag by hand",
        d,
        0.5 * 1.1839 * 400.0 * 0.00571 * 0.55,
        1e-12,
    );
    check(&e, dy, thrust, d, mass);
}

#[test]
fn water_phase_last_step_has_no_outlet_acceleration() {
    // docs/models/chang-weng.md: in the step in which the water runs out, v̇_e = 0. 1 mL left drains
    // in less than one step (ρ A_e v_e Δt ≈ 4 g > 1 g).
    let r = rocket();
    let (s1, env) = (&r.stages()[0], env());
    let model = ChangWeng::paper(DT);
    let (psi, m, v) = (PSI_B1 - 1e-6, 1e-6 * RHO, 27.0);
    let p = p_at(PSI_B1 - PSI_W1, psi);
    let ve = ve_water(p, m, AI1, AE1);
    assert!(
        m - RHO * ve * AE1 * DT <= 0.0,
        "the water must run out in this step"
    );
    let rr = AE1 / AI1;
    let thrust = PE * AE1 - (rr - 1.0) * RHO * AE1 * ve * ve; // Eq. (9) with v̇_e = 0
    let mass = W1 + m + PAYLOAD;
    let d = drag(v, ACS1);
    let seg = Segment {
        stage: s1,
        env: &env,
        payload_mass: PAYLOAD,
        prepared: &ChangWeng::limit().prepare(s1, &env),
    };
    let e = model.evaluate(&seg, Phase::Water, &vertical([1.0, v, psi, m, 0.0]));
    let dy = [
        v,
        (thrust - d - mass * G) / mass,
        AE1 * ve,
        -RHO * ve * AE1,
        0.0,
    ];
    check(&e, dy, thrust, d, mass);
}

#[test]
fn air_phase_of_the_stack_eq_20() {
    // Stage 1 just out of water (Ψ_air = Ψ_b1), still carrying stage 2, V = 27 m/s.
    // P = 810 400 · (0.0019 / 0.0025)^1.4 ≈ 551 872 Pa.
    let r = rocket();
    let (s1, env) = (&r.stages()[0], env());
    let model = ChangWeng::paper(DT);
    let (psi, v) = (PSI_B1, 27.0);
    let p = p_at(PSI_B1 - PSI_W1, psi);
    close("P at burnout of the water", p, 551_872.13, 1e-8);
    let ve = ve_air(p, AI1, AE1);
    let thrust = RHO_AIR * ve * ve * AE1; // Eq. (20)'s ρ_air v_e² A_e
    let mass = W1 + PAYLOAD; // M = W (air mass neglected) plus the payload
    let d = drag(v, ACS1);
    let acc = (-d - mass * G + thrust) / mass; // Eq. (20) solved for V̇
    let seg = Segment {
        stage: s1,
        env: &env,
        payload_mass: PAYLOAD,
        prepared: &ChangWeng::limit().prepare(s1, &env),
    };
    let e = model.evaluate(&seg, Phase::Air, &vertical([1.0, v, psi, 0.0, 0.0]));
    check(&e, [v, acc, AE1 * ve, 0.0, 0.0], thrust, d, mass);
}

#[test]
fn air_phase_of_the_upper_stage_eq_20() {
    // Stage 2 alone after its water: Ψ_air = Ψ_b2 and beyond (the model's growing volume).
    let r = rocket();
    let (s2, env) = (&r.stages()[1], env());
    let model = ChangWeng::paper(DT);
    let seg = Segment {
        stage: s2,
        env: &env,
        payload_mass: 0.0,
        prepared: &ChangWeng::limit().prepare(s2, &env),
    };
    for (psi, v) in [(PSI_B2, 40.0), (0.0007, 38.0), (0.0009, -2.0)] {
        let p = p_at(PSI_B2 - PSI_W2, psi);
        let ve = ve_air(p, AI2, AE2);
        let thrust = RHO_AIR * ve * ve * AE2;
        let d = drag(v, ACS2);
        let acc = (-d - W2 * G + thrust) / W2;
        let e = model.evaluate(&seg, Phase::Air, &vertical([20.0, v, psi, 0.0, 0.0]));
        check(&e, [v, acc, AE2 * ve, 0.0, 0.0], thrust, d, W2);
    }
}

#[test]
fn coast_eq_21_up_and_down() {
    // Eq. (21): M V̇ = -½ ρ_air V|V| A_cs C_D - M g; no flow, no thrust.
    let r = rocket();
    let env = env();
    let model = ChangWeng::paper(DT);
    let s2 = &r.stages()[1];
    let upper = Segment {
        stage: s2,
        env: &env,
        payload_mass: 0.0,
        prepared: &ChangWeng::limit().prepare(s2, &env),
    };
    for v in [30.0, -15.0, 0.0] {
        let d = drag(v, ACS2);
        let e = model.evaluate(&upper, Phase::Coast, &vertical([50.0, v, 0.001, 0.0, 0.0]));
        check(&e, [v, (-d - W2 * G) / W2, 0.0, 0.0, 0.0], 0.0, d, W2);
        // Drag opposes the motion on the way down too.
        assert!(e.drag * v >= 0.0);
    }
    // The stack that never separated: stage 1 coasts carrying stage 2 and its water.
    let s1 = &r.stages()[0];
    let stack = Segment {
        stage: s1,
        env: &env,
        payload_mass: PAYLOAD,
        prepared: &ChangWeng::limit().prepare(s1, &env),
    };
    let v = 12.0;
    let d = drag(v, ACS1);
    let mass = W1 + PAYLOAD;
    let e = model.evaluate(&stack, Phase::Coast, &vertical([10.0, v, 0.0035, 0.0, 0.0]));
    check(&e, [v, (-d - mass * G) / mass, 0.0, 0.0, 0.0], 0.0, d, mass);
}

/// v̇_e recovered from the thrust of Eq. (9): m r v̇_e = F - P_e A_e + (r - 1) ρ A_e v_e².
fn ve_dot_from_thrust(stage: &Stage, thrust: f64, m: f64, ve: f64) -> f64 {
    let (ai, ae) = (stage.inner_area(), stage.nozzle_area());
    let r = ae / ai;
    (thrust - PE * ae + (r - 1.0) * RHO * ae * ve * ve) / (m * r)
}

#[test]
fn outlet_acceleration_limit_is_the_derivative_along_the_flow() {
    // OutletAcceleration::Limit is dv_e/dt along the solution: v_e(Ψ(t), m(t)) with
    // dΨ/dt = A_e v_e (Eq. 14) and dm/dt = -ρ A_e v_e (Eq. 15). Check it against a central
    // difference in time of the hand Eq. (11) + (13) over ±ε along that direction.
    // Tolerance: the central difference errs by ε² |v_e'''| / 6; with a rate scale
    // λ = k A_e v_e / Ψ ≈ 8 /s (stage 1 at launch), that is ~ (λ ε)² / 6 ≈ 1e-9 relative
    // for ε = 1e-5 s, plus rounding 1e-16 · v_e / ε ≈ 4e-10 m/s² (~2e-12 relative).
    // We assert 1e-7 relative.
    let r = rocket();
    let env = env();
    let limit = ChangWeng {
        outlet_acceleration: OutletAcceleration::Limit,
    };
    let eps = 1e-5;
    let cases = [
        // (stage, Ψ_air0, state Ψ, state m, payload)
        (0, PSI_B1 - PSI_W1, PSI_B1 - PSI_W1, PSI_W1 * RHO, PAYLOAD),
        (0, PSI_B1 - PSI_W1, 0.0022, 0.0003 * RHO, PAYLOAD),
        (1, PSI_B2 - PSI_W2, PSI_B2 - PSI_W2, PSI_W2 * RHO, 0.0),
        (1, PSI_B2 - PSI_W2, 0.00055, 0.00005 * RHO, 0.0),
    ];
    for (i, psi0, psi, m, payload) in cases {
        let s = &r.stages()[i];
        let (ai, ae) = (s.inner_area(), s.nozzle_area());
        let ve_at =
            |psi_x: f64, m_x: f64| ve_water(p_at_from(s.pressure(), psi0, psi_x), m_x, ai, ae);
        let ve = ve_at(psi, m);
        let ahead = ve_at(psi + ae * ve * eps, m - RHO * ae * ve * eps);
        let behind = ve_at(psi - ae * ve * eps, m + RHO * ae * ve * eps);
        let central = (ahead - behind) / (2.0 * eps);
        let seg = Segment {
            stage: s,
            env: &env,
            payload_mass: payload,
            prepared: &ChangWeng::limit().prepare(s, &env),
        };
        // In the limit the third tank slot carries the pressure (Eq. (13) at Ψ) as a state.
        let p = p_at_from(s.pressure(), psi0, psi);
        let e = limit.evaluate(&seg, Phase::Water, &vertical([0.0, 0.0, psi, m, p]));
        let got = ve_dot_from_thrust(s, e.thrust, m, ve);
        close(&format!("v̇_e limit, stage {}", i + 1), got, central, 1e-7);
        // dP/dt = -k P (dΨ/dt) / Ψ: Eq. (13) differentiated, with Eq. (14).
        close("dP/dt", flat(&e.dy)[4], -K * p * ae * ve / psi, REL);
        // The rest of the evaluation does not depend on how v̇_e is obtained.
        let fd =
            ChangWeng::paper(DT).evaluate(&seg, Phase::Water, &vertical([0.0, 0.0, psi, m, 0.0]));
        for j in [0, 2, 3] {
            close(&format!("dy[{j}]"), e.dy[j], fd.dy[j], REL);
        }
        close("mass", e.mass, fd.mass, REL);

        // The paper's forward difference (Eq. 12) tends to the limit at first order:
        // FD(Δt) - L ≈ (Δt / 2) v̈_e, so halving Δt halves the gap (to within 5 %, the
        // O(Δt²) remainder relative to the O(Δt) term at Δt = 0.0005 s).
        let gap = |dt: f64| {
            let e = ChangWeng::paper(dt).evaluate(
                &seg,
                Phase::Water,
                &vertical([0.0, 0.0, psi, m, 0.0]),
            );
            ve_dot_from_thrust(s, e.thrust, m, ve) - got
        };
        let ratio = gap(DT) / gap(DT / 2.0);
        assert!(
            (ratio - 2.0).abs() < 0.1,
            "stage {}: FD gap ratio {ratio} (gaps {} and {})",
            i + 1,
            gap(DT),
            gap(DT / 2.0)
        );
    }
}

/// Eq. (13) from (p0, Ψ0) to Ψ.
fn p_at_from(p0: f64, psi0: f64, psi: f64) -> f64 {
    p0 * (psi0 / psi).powf(K)
}
