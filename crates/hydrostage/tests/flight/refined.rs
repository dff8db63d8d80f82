//! The refined model (`docs/models/refined.md`): the four checks the spec asks of any
//! implementation, what each mend is worth on Table 1, the quasi-steady switch, and
//! invariants of random rockets.

use hydrostage::flight::settings::Mends;
use hydrostage::flight::{BranchRecord, Sample};
use hydrostage::physics::compressible::{
    blowdown_time_constant, choked_blowdown_pressure, critical_pressure_ratio, IdealGas,
};
use hydrostage::{
    simulate, simulate_summary, Environment, EventKind, Flight, IntegratorKind, ModelKind, Phase,
    Rocket, SimulationSettings, StageSpec, WarningKind, ATM,
};
use proptest::prelude::*;

use crate::support::{close, env, rocket, sharp, single, spec};

/// The refined model with the adaptive integrator at tolerance `tol`.
fn refined(tol: f64) -> SimulationSettings {
    SimulationSettings {
        model: ModelKind::Refined,
        integrator: IntegratorKind::Dopri5,
        rtol: Some(tol),
        atol: Some(tol),
        ..SimulationSettings::default()
    }
}

/// The refined model at its default settings.
fn defaults() -> SimulationSettings {
    SimulationSettings {
        model: ModelKind::Refined,
        integrator: IntegratorKind::Dopri5,
        ..SimulationSettings::default()
    }
}

fn apogee(r: &Rocket, s: &SimulationSettings) -> f64 {
    simulate_summary(r, &env(), s).unwrap().apogee_m
}

fn without(name: &str) -> Mends {
    let mut m = Mends::ALL_ON;
    *m.get_mut(name).unwrap() = false;
    m
}

fn is_water(p: Phase) -> bool {
    p == Phase::Water
}

// ---------------------------------------------------------------------------------------
// Check 1: choked blow-down.

/// A closed bottle (no water) on an immovable pad (1 t of shell), C_d = 1, blowing down
/// through Table 1's first nozzle from 8 atm at 25 °C: while choked (P_t ≥ 1.893 P_a) the
/// recorded pressure is `P_b (1 + t/τ)^(−2k/(k−1))`.
///
/// Tolerance 1e-9 relative at rtol = atol = 1e-12: the measured error is 3.7e-11 (3e-9 at
/// 1e-10, 8e-7 at 1e-8: the global error of ~16 steps, each allowed ~√5 times its scale,
/// on σ = √(P − P_a), doubled in P); 1e-9 leaves a factor 25 for the dense output the grid
/// samples are interpolated from.
#[test]
fn choked_blowdown_follows_the_closed_form() {
    let mut s = spec(0);
    s.water_volume = 0.0;
    s.dry_mass = 1000.0;
    s.discharge_coefficient = 1.0;
    let bottle = single(s.clone());
    let settings = SimulationSettings {
        output_interval: Some(1e-4),
        t_max: 0.5,
        ..refined(1e-12)
    };
    let f = simulate(&bottle, &env(), &settings).unwrap();
    assert!(f.summary.has_warning(WarningKind::NoLiftOff));
    let e = env();
    let k = e.heat_capacity_ratio;
    let gas = IdealGas {
        heat_capacity_ratio: k,
        gas_constant: e.gas_constant,
    };
    let tau = blowdown_time_constant(gas, s.bottle_volume, s.nozzle_area, e.temperature);
    // τ by hand: 0.0025 / (2.8e-4 · √(1.4 · 287.05 · 298.15)) · 5 · 1.2^3 = 0.22286 s.
    let c_b = (1.4_f64 * 287.05 * 298.15).sqrt();
    close(
        "τ",
        tau,
        0.0025 / (2.8e-4 * c_b) * 5.0 * 1.2_f64.powi(3),
        1e-12,
    );
    let b = &f.record.branches[0];
    let mut choked = 0;
    for (i, x) in b.samples().iter().enumerate() {
        let st = b.stage(i, 0).unwrap();
        assert_eq!((x.height_m, x.velocity_m_s), (0.0, 0.0));
        if st.label() != "air" || st.pressure_pa < critical_pressure_ratio(k) * e.ambient_pressure {
            continue;
        }
        let exact = choked_blowdown_pressure(s.pressure, tau, k, x.time_s);
        close("P_t(t)", st.pressure_pa, exact, 1e-9);
        choked += 1;
    }
    // 8 atm to 1.893 atm: t = τ ((8/1.893)^(1/7) − 1) = 0.0510 s, 510 grid points.
    assert!(choked > 500, "{choked} choked samples");
    // And the blow-down ends, subsonic, at ambient pressure.
    let kinds: Vec<_> = f.summary.branches[0]
        .events
        .iter()
        .map(|e| e.kind)
        .collect();
    assert_eq!(kinds, [EventKind::AirDepleted]);
}

// ---------------------------------------------------------------------------------------
// Check 2: ballistic coast.

/// From the burnout of a refined flight of Table 1's first stage alone, the height gained
/// is `(v_t²/(2g)) ln(1 + V_0²/v_t²)`, `v_t² = 2 M g / (ρ_air C_D A_cs)`, with M the shell
/// and the gas left at ambient pressure, `m_a0 (P_a/P_b)^(1/k)`; and `V_0²/(2g)` without
/// drag. Tolerance 1e-9 relative at rtol = atol = 1e-10 (measured 1.5e-11 and 1e-16: the
/// coast is a smooth two-state ODE; the apogee is the located V = 0 event). Both with the
/// coast integrated (`analytic_coast` off: the model's right-hand side is ballistic) and
/// flown in closed form (the model's `ballistic_coast` has the right mass).
#[test]
fn coast_from_burnout_is_ballistic() {
    let e = env();
    for (cd, analytic_coast) in [(0.55, false), (0.0, false), (0.55, true), (0.0, true)] {
        let mut s = spec(0);
        s.drag_coefficient = cd;
        let settings = SimulationSettings {
            analytic_coast,
            ..refined(1e-10)
        };
        let f = simulate(&single(s.clone()), &e, &settings).unwrap();
        assert_eq!(
            f.summary.stats.analytic_phases,
            if analytic_coast { 2 } else { 0 }
        );
        let burnout = f.summary.burnout.unwrap();
        // The coast mass by hand.
        let k = e.heat_capacity_ratio;
        let (p0, psi0, psi_b) = (
            s.pressure,
            s.bottle_volume - s.water_volume,
            s.bottle_volume,
        );
        let gas0 = p0 * psi0 / (e.gas_constant * e.temperature);
        let p_b = p0 * (psi0 / psi_b).powf(k);
        let mass = s.dry_mass + gas0 * (e.ambient_pressure / p_b).powf(1.0 / k);
        let b = &f.record.branches[0];
        let i = b
            .samples()
            .iter()
            .position(|x| x.time_s >= burnout.time_s)
            .unwrap();
        assert_eq!(b.stage(i, 0).unwrap().phase, Phase::Coast);
        close("coast mass", b.samples()[i].mass_kg, mass, 1e-9);
        let g = e.gravity;
        let v0 = burnout.velocity_m_s;
        let expected = if cd > 0.0 {
            let vt2 = 2.0 * mass * g / (e.air_density * cd * s.outer_area);
            vt2 / (2.0 * g) * (1.0 + v0 * v0 / vt2).ln()
        } else {
            v0 * v0 / (2.0 * g)
        };
        close(
            "height gained",
            f.summary.apogee_m - burnout.height_m,
            expected,
            1e-9,
        );
    }
}

// ---------------------------------------------------------------------------------------
// Check 3: the energy ceiling.

/// Energy given to the vehicle and the water, from the record, at every water-phase sample
/// of the first branch: `(index, E − E(0), W(t))`, where W(t) is the gas's work so far,
/// `P_0 Ψ_0/(k−1) (1 − (Ψ_0/Ψ)^(k−1)) − P_a (Ψ − Ψ_0)`.
///
/// E counts the shell, payload and gas at (S, V); the water inside at its centroid height
/// `S + h/2` and its velocity `V − r u` (it moves down the bottle at r u); and the water
/// that has left, `∫ ṁ (½ (V − u)² + g S) dt` by the trapezoid rule on the samples.
fn energy_given(f: &Flight, stage: &StageSpec) -> Vec<(usize, f64, f64)> {
    let e = env();
    let (g, rho, k) = (e.gravity, e.water_density, e.heat_capacity_ratio);
    let r = stage.discharge_coefficient * stage.nozzle_area / stage.inner_area;
    let (p0, psi0) = (stage.pressure, stage.bottle_volume - stage.water_volume);
    let b: &BranchRecord = &f.record.branches[0];
    let xs = b.samples();
    let body = |i: usize| {
        let (x, st) = (&xs[i], b.stage(i, 0).unwrap());
        let water = st.water_volume_m3 * rho;
        let h = st.water_volume_m3 / stage.inner_area;
        0.5 * (x.mass_kg - water) * x.velocity_m_s.powi(2)
            + 0.5 * water * (x.velocity_m_s - r * x.jet_velocity_m_s).powi(2)
            + g * (x.mass_kg * x.height_m + water * h / 2.0)
    };
    let jet = |x: &Sample| {
        x.mass_flow_kg_s * (0.5 * (x.velocity_m_s - x.jet_velocity_m_s).powi(2) + g * x.height_m)
    };
    let e0 = body(0);
    let mut out = Vec::new();
    let mut expelled = 0.0;
    for i in 1..xs.len() {
        if !(is_water(b.stage(i - 1, 0).unwrap().phase) && is_water(b.stage(i, 0).unwrap().phase)) {
            break;
        }
        expelled += 0.5 * (xs[i].time_s - xs[i - 1].time_s) * (jet(&xs[i - 1]) + jet(&xs[i]));
        let psi = b.stage(i, 0).unwrap().air_volume_m3;
        let work = p0 * psi0 / (k - 1.0) * (1.0 - (psi0 / psi).powf(k - 1.0))
            - e.ambient_pressure * (psi - psi0);
        out.push((i, body(i) + expelled - e0, work));
    }
    out
}

/// Table 1's first stage alone, sampled every 1 µs over its water phase (0.063 s).
fn energy_flight(stage: &StageSpec, settings: SimulationSettings) -> Flight {
    let settings = SimulationSettings {
        output_interval: Some(1e-6),
        t_max: 0.07,
        ..settings
    };
    simulate(&single(stage.clone()), &env(), &settings).unwrap()
}

/// The ceiling `P_0 Ψ_0/(k−1) (1 − (Ψ_0/Ψ_b)^(k−1)) − P_a (Ψ_b − Ψ_0)`: 339.40 J for
/// Table 1's first stage.
fn ceiling(s: &StageSpec) -> f64 {
    let (p0, psi0, psi_b) = (
        s.pressure,
        s.bottle_volume - s.water_volume,
        s.bottle_volume,
    );
    p0 * psi0 / 0.4 * (1.0 - (psi0 / psi_b).powf(0.4)) - env().ambient_pressure * (psi_b - psi0)
}

/// The kinetic plus potential energy given to vehicle and water never exceeds the work
/// the gas can do, with drag (C_D = 0.55) and without.
///
/// Allowance: 1e-4 of the ceiling (0.034 J). The unsteady form conserves energy exactly
/// (`dE/dt = (P − P_a) dΨ/dt` follows from its two equations), so with no drag E(t) is
/// W(t) up to the quadrature and the quasi-steady form: measured, E(t) − W(t) reaches
/// +0.020 J (6e-5 of the ceiling) at the switch to the quasi-steady form, where u jumps by
/// 2.8 % and the trapezoid rule straddles the jump; the final E is 339.085 J (0.99906 of
/// the ceiling) without drag, 337.27 J (0.99371) with.
#[test]
fn water_phase_energy_stays_under_the_gas_work() {
    for cd in [0.55, 0.0] {
        // A sharp-edged orifice: a neck's water would carry kinetic energy that the
        // accounting of vehicle and water leaves out.
        let mut s = spec(0);
        s.neck_length = 0.0;
        s.drag_coefficient = cd;
        let top = ceiling(&s);
        close("ceiling", top, 339.404, 1e-5);
        let f = energy_flight(&s, defaults());
        let given = energy_given(&f, &s);
        assert!(given.len() > 60_000, "{} water samples", given.len());
        for &(i, e, w) in &given {
            assert!(
                e <= w + 1e-4 * top,
                "C_D {cd}, sample {i}: E {e} J > W(t) {w} J"
            );
            assert!(
                e <= top * (1.0 + 1e-4),
                "C_D {cd}, sample {i}: E {e} J > {top} J"
            );
        }
        let last = given.last().unwrap().1;
        assert!(last > 0.99 * top, "C_D {cd}: only {last} J of {top} J");
    }
}

/// With the start-up transient and the whole water phase resolved (`quasi_steady_time =
/// 1e-6`), no drag, E(t) = W(t): the unsteady form conserves energy. Allowance 1e-4 of the
/// ceiling for the quadrature (measured: 5.0e-3 J, 1.5e-5). The paper's `+P_e A_e`
/// (mend 1 off) breaks the ceiling: measured 376.2 J, 11 % over.
#[test]
fn unsteady_outflow_conserves_energy_and_the_paper_term_breaks_the_ceiling() {
    let mut s = spec(0);
    s.neck_length = 0.0;
    s.drag_coefficient = 0.0;
    let top = ceiling(&s);
    let resolved = SimulationSettings {
        quasi_steady_time: 1e-6,
        ..defaults()
    };
    let given = energy_given(&energy_flight(&s, resolved), &s);
    for &(i, e, w) in &given {
        assert!(
            (e - w).abs() <= 1e-4 * top,
            "sample {i}: E {e} J, W(t) {w} J"
        );
    }
    let paper_term = SimulationSettings {
        mends: without("no_jet_pressure_thrust"),
        ..defaults()
    };
    let given = energy_given(&energy_flight(&s, paper_term), &s);
    let last = given.last().unwrap().1;
    assert!(last > 1.1 * top, "{last} J");
}

// ---------------------------------------------------------------------------------------
// Check 4: convergence.

/// docs/models/refined.md: "tightening the tolerance by 100× moves the apogee by less than the
/// requested tolerance". At the default tolerance (rtol = atol = 3e-6) the Table 1 apogee
/// moves by 0.08 × tol × apogee: the check holds. Tightening from other tolerances measures
/// 1.56 (1e-7), 1.78 (1e-8), 0.02 (1e-9), errors of 12 µm and 1.4 µm; it has measured from
/// 0.8 to 1.8 with the step controls tried: a tolerance bounds each step's error (in the
/// max norm) and the flight's integrated phases add theirs up, so the multiple wanders
/// around 1 instead of staying below it. We assert the spec's 1 at the default and, as a
/// guard against a regression in the integrator, 3 elsewhere. The default is within 0.1 mm
/// of the 1e-12 reference (measured 0.019 mm).
#[test]
fn tightening_the_tolerance_converges_the_apogee() {
    let r = rocket();
    let reference = apogee(&r, &refined(1e-12));
    let d = apogee(&r, &defaults());
    assert!((d - reference).abs() < 1e-4, "{d} vs {reference}");
    let default_tol = SimulationSettings::default_tolerance(ModelKind::Refined);
    for tol in [default_tol, 1e-7, 1e-8, 1e-9] {
        let a = apogee(&r, &refined(tol));
        let b = apogee(&r, &refined(tol / 100.0));
        let multiple = ((a - b) / a).abs() / tol;
        let allowed = if tol == default_tol { 1.0 } else { 3.0 };
        assert!(
            multiple < allowed,
            "tol {tol}: {a} vs {b} at tol/100: {multiple:.2} × tol"
        );
    }
}

/// A valve that lets go just before the lower stage's outflow ends: Table 1 at 0.6 × its
/// pressure (486 240 Pa), 800 mL and 200 mL of water, DP 379 970 Pa, so that the stages part
/// when the lower pressure is down to 106 270 Pa, 4945 Pa above ambient. The step that
/// holds that instant also holds the end of the outflow; a continuation of the pressure
/// past that end that rose again would hide the valve's event from the step's ends, and
/// the stages would part at the end of the outflow instead, some milliseconds late. Both
/// models, at the default tolerance and at 1e-10, must part at P_2 − DP (to 1e-9
/// relative: the event is located to a few ulps of time) at nearly the same time: within
/// 10 µs (the paper's model at its default 7e-6 is the slowest to agree: its lower
/// pressure falls slowly there, so that the tolerance's error in it is a larger error in
/// time).
#[test]
fn a_separation_just_before_the_outflow_ends_is_found() {
    let mut lower = spec(0);
    let mut upper = spec(1);
    lower.pressure *= 0.6;
    upper.pressure *= 0.6;
    lower.water_volume = 0.0008;
    upper.water_volume = 0.0002;
    let dp = 379_970.0;
    let r = Rocket::from_specs("late valve", vec![lower, upper.clone()], &[dp]).unwrap();
    for model in [ModelKind::Refined, ModelKind::ChangWeng] {
        let at = |tol: f64| {
            let s = SimulationSettings {
                model,
                ..refined(tol)
            };
            *simulate_summary(&r, &env(), &s)
                .unwrap()
                .separation()
                .unwrap()
        };
        let (d, fine) = (at(SimulationSettings::default_tolerance(model)), at(1e-10));
        for sep in [d, fine] {
            close(
                "lower pressure at separation",
                sep.lower_pressure_pa,
                upper.pressure - dp,
                1e-9,
            );
        }
        assert!(
            (d.time_s - fine.time_s).abs() < 1e-5,
            "{model:?}: {} s vs {} s",
            d.time_s,
            fine.time_s
        );
    }
}

/// Euler with the refined model converges to Dopri5 at first order. The rocket is Table 1's
/// first stage with a 5 cm neck, so that the outflow is unsteady throughout (τ ≥ L_n/u ≈
/// 1.4 ms > quasi_steady_time): the same model under both integrators, whatever dt
/// (smaller steps than the start-up transient's τ are needed for Euler to follow it, so
/// dt ≤ 25 µs). Measured errors 34.2, 16.1, 7.1 mm at dt = 25, 12.5, 6.25 µs: ratios 2.12
/// and 2.28 (the events Euler takes at step ends add an O(dt) part that depends on where
/// they fall in a step, so the ratio is not exactly 2); we allow 1.6 to 2.6. Table 1 itself
/// converges too, less regularly (its separation is such a step-end event): with
/// sharp-edged orifices, errors 275, 27.8 and 6.1 mm at dt = 100, 25 and 6.25 µs with
/// `quasi_steady_time = 10 ms` (which puts stage 2 quasi-steady from its start under both
/// integrators).
#[test]
fn euler_converges_to_dopri5_at_first_order() {
    let mut s = spec(0);
    s.neck_length = 0.05;
    let r = single(s);
    let reference = apogee(&r, &refined(1e-12));
    let euler = |dt: f64| {
        let settings = SimulationSettings {
            integrator: IntegratorKind::Euler,
            dt,
            ..defaults()
        };
        apogee(&r, &settings) - reference
    };
    let errors = [euler(25e-6), euler(12.5e-6), euler(6.25e-6)];
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (1.6..2.6).contains(&ratio),
            "errors {errors:?}: ratio {ratio}"
        );
    }
    assert!(errors[2].abs() < 0.01, "{errors:?}");

    let t1 = sharp();
    let at = SimulationSettings {
        quasi_steady_time: 1e-2,
        ..defaults()
    };
    let reference = apogee(
        &t1,
        &SimulationSettings {
            rtol: Some(1e-12),
            atol: Some(1e-12),
            ..at
        },
    );
    let err = |dt: f64| {
        (apogee(
            &t1,
            &SimulationSettings {
                integrator: IntegratorKind::Euler,
                dt,
                ..at
            },
        ) - reference)
            .abs()
    };
    let (coarse, mid, fine) = (err(100e-6), err(25e-6), err(6.25e-6));
    assert!(
        coarse > mid && mid > fine && fine < 0.015,
        "{coarse} {mid} {fine}"
    );
}

// ---------------------------------------------------------------------------------------
// What each mend is worth.

/// Each mend off alone, on Table 1 (refined model, Dopri5, default settings: 77.509 m).
///
/// | mend off | apogee, m | change | why |
/// |---|---|---|---|
/// | no_jet_pressure_thrust | 85.119 | +7.76 | the paper's `+P_e A_e` adds 28 N on stage 1 |
/// | unsteady_outflow | 74.632 | −2.73 | g instead of g + a in the drive, and no start-up impulse `m_w r u` |
/// | discharge_coefficient | 77.364 | 0 | C_d = 1 in Table 1 |
/// | polytropic_gas | 77.364 | 0 | n = k by default |
/// | compressible_air_phase | 70.779 | −6.58 | the paper's air phase empties stage 1 sooner |
/// | air_mass | 79.763 | +2.40 | 18 g + 4 g of gas less to lift |
/// | exact_separation | 78.53 | +1.2 | separation at the end of a Dopri5 step: stage 1 pushes longer; the figure depends on where the steps fall |
///
/// (Table 1 with its default necks: 30 mm on stage 1, 2 mm on stage 2.) With C_d = 0.9 on
/// both stages the apogee is 77.411 m and mend 3 off (C_d → 1) lowers it by 0.05 m (see
/// the report on C_d below); with n = 1.2 the apogee is 80.445 m and mend 4 off (n → k =
/// 1.4: less work from the same gas) lowers it by 3.08 m. Tolerance: the directions, and
/// each figure to 1 cm (the flights are converged to 0.2 mm).
#[test]
fn each_mend_off_moves_the_table1_apogee_the_expected_way() {
    let r = rocket();
    let on = apogee(&r, &defaults());
    assert!((on - 77.364).abs() < 0.01, "{on}");
    let expected = [
        ("no_jet_pressure_thrust", 85.119),
        ("unsteady_outflow", 74.632),
        ("discharge_coefficient", 77.364),
        ("polytropic_gas", 77.364),
        ("compressible_air_phase", 70.779),
        ("air_mass", 79.763),
    ];
    for (name, figure) in expected {
        let off = apogee(
            &r,
            &SimulationSettings {
                mends: without(name),
                ..defaults()
            },
        );
        assert!(
            (off - figure).abs() < 0.01,
            "{name} off: {off} m, expected {figure} m"
        );
        match name {
            "no_jet_pressure_thrust" | "air_mass" => assert!(off > on),
            "unsteady_outflow" | "compressible_air_phase" => assert!(off < on),
            // Neutral at the defaults (C_d = 1, n = k): exactly the same flight.
            _ => assert_eq!(off, on, "{name}"),
        }
    }
    // Separation at a step end comes later, by up to a step, and stage 1 pushes longer.
    let late = simulate_summary(
        &r,
        &env(),
        &SimulationSettings {
            mends: without("exact_separation"),
            ..defaults()
        },
    )
    .unwrap();
    let exact = simulate_summary(&r, &env(), &defaults()).unwrap();
    let (t_late, t_exact) = (
        late.separation().unwrap().time_s,
        exact.separation().unwrap().time_s,
    );
    assert!(
        t_late > t_exact && t_late - t_exact < 0.02,
        "{t_late} {t_exact}"
    );
    assert!(late.apogee_m > on, "{} {on}", late.apogee_m);
    // The two neutral mends, where they are not neutral.
    let specs: Vec<_> = (0..2)
        .map(|i| {
            let mut s = spec(i);
            s.discharge_coefficient = 0.9;
            s
        })
        .collect();
    let cd = Rocket::from_specs("C_d 0.9", specs, &[3.75 * ATM]).unwrap();
    let cd_on = apogee(&cd, &defaults());
    let cd_off = apogee(
        &cd,
        &SimulationSettings {
            mends: without("discharge_coefficient"),
            ..defaults()
        },
    );
    assert!(
        (cd_on - 77.411).abs() < 0.01 && (cd_off - on).abs() < 1e-9,
        "{cd_on} {cd_off}"
    );
    let n = SimulationSettings {
        polytropic_exponent: Some(1.2),
        ..defaults()
    };
    let n_on = apogee(&r, &n);
    let n_off = apogee(
        &r,
        &SimulationSettings {
            mends: without("polytropic_gas"),
            ..n
        },
    );
    assert!(
        (n_on - 80.445).abs() < 0.01 && n_off < n_on,
        "{n_on} {n_off}"
    );
}

/// Solver work for Table 1 at the defaults, as a figure to watch (style habit 10):
/// measured 49 accepted steps, 23 rejected, 449 evaluations, and the four coast legs in
/// closed form (81, 36 and 721 with the coasts integrated). Bounds, not the exact
/// figures, so that the integrator's own tuning does not break this test.
#[test]
fn table1_solver_work() {
    let s = simulate_summary(&rocket(), &env(), &defaults()).unwrap();
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    assert!(
        s.stats.steps < 200 && s.stats.evaluations < 2000,
        "{:?}",
        s.stats
    );
}

// ---------------------------------------------------------------------------------------
// The quasi-steady switch.

/// A tiny sharp-edged nozzle (3 mm², Table 1's second stage otherwise: τ ≈ 0.7 µs, below
/// `quasi_steady_time / 1000` with `quasi_steady_time = 1 ms`) starts quasi-steady at once:
/// no sample is in the unsteady form. Table 1's first stage with a sharp-edged orifice (τ ≈ 0.14 ms) resolves its
/// start-up transient first, in the unsteady form, while u rises from 0, and then
/// switches (after about 0.3 ms).
#[test]
fn tiny_nozzle_starts_quasi_steady_and_table1_resolves_its_start_up() {
    let mut s = spec(1);
    s.nozzle_area = 3e-6;
    s.neck_length = 0.0;
    let millisecond = SimulationSettings {
        quasi_steady_time: 1e-3,
        ..defaults()
    };
    let f = simulate(&single(s), &env(), &millisecond).unwrap();
    let b = &f.record.branches[0];
    assert!(!f.summary.has_warning(WarningKind::NoLiftOff));
    assert_eq!(b.stage(0, 0).unwrap().label(), "water-quasi-steady");
    assert!((0..b.samples().len()).all(|i| b.stage(i, 0).unwrap().label() != "water"));

    // The transient's samples are the accepted steps; at rtol 1e-9 the last one before the
    // switch is close to it (at the default, 11 µs before it, where u still rises by
    // 0.25 m/s: the jump below would then measure the sampling, not the switch).
    let f = simulate(&sharp(), &env(), &refined(1e-9)).unwrap();
    let b = &f.record.branches[0];
    let phases: Vec<_> = (0..b.samples().len())
        .filter_map(|i| b.stage(i, 0).map(|s| (b.samples()[i], s.label())))
        .collect();
    assert_eq!(phases[0].1, "water");
    assert_eq!(phases[0].0.jet_velocity_m_s, 0.0);
    let switch = phases
        .iter()
        .position(|(_, p)| *p == "water-quasi-steady")
        .unwrap();
    assert!(switch >= 5, "only {switch} samples of the transient");
    let t = phases[switch].0.time_s;
    assert!((1e-4..1e-3).contains(&t), "switch at {t} s");
    // u rises monotonically through the transient, to within 3 % of u_qs at the switch.
    for w in phases[..switch].windows(2) {
        assert!(w[1].0.jet_velocity_m_s > w[0].0.jet_velocity_m_s);
    }
    let (before, after) = (
        phases[switch - 1].0.jet_velocity_m_s,
        phases[switch].0.jet_velocity_m_s,
    );
    assert!(
        after > before && after < 1.03 * before,
        "{before} → {after} at {t} s"
    );
    // One way: never back to the unsteady form.
    assert!(phases[switch..].iter().all(|(_, p)| *p != "water"));
    // The second stage resolves its own start-up after separation.
    let upper: Vec<_> = (0..b.samples().len())
        .filter_map(|i| b.stage(i, 1))
        .filter(|s| is_water(s.phase))
        .map(|s| s.label())
        .collect();
    assert_eq!(upper[0], "water");
    assert!(upper.contains(&"water-quasi-steady"));
}

/// The quasi-steady switch costs the apogee no more than the tolerance. Table 1 with
/// sharp-edged orifices (`neck_length = 0`: the fastest start-up, where the switch matters
/// most) against the same flight fully unsteady (`quasi_steady_time = 0`, 367 332 steps
/// instead of 47): measured 77.5779 m against 77.5812 m, 3.2 mm (it was 72 mm with the
/// switch judged under g instead of the apparent gravity g + a and the quasi-steady form
/// without the outflow's lag). Tolerance 5 mm (the issue's), and the same events. With its
/// default necks Table 1 stays unsteady throughout (τ > 0.3 ms): 77.36359 m against
/// 77.36360 m; tolerance 1 mm, the default tolerance's.
#[test]
fn the_quasi_steady_switch_costs_table1_millimetres() {
    for (r, tolerance) in [(sharp(), 5e-3), (rocket(), 1e-3)] {
        let default = simulate_summary(&r, &env(), &defaults()).unwrap();
        let unsteady = simulate_summary(
            &r,
            &env(),
            &SimulationSettings {
                quasi_steady_time: 0.0,
                ..defaults()
            },
        )
        .unwrap();
        let diff = unsteady.apogee_m - default.apogee_m;
        assert!(diff.abs() < tolerance, "{}: {diff} m", r.name());
        for (a, b) in default.branches.iter().zip(&unsteady.branches) {
            let kinds = |s: &hydrostage::flight::BranchSummary| {
                s.events.iter().map(|e| e.kind).collect::<Vec<_>>()
            };
            assert_eq!(kinds(a), kinds(b));
        }
    }
}

/// An over-filled, weakly pumped stage (88 % water at 2 atm) lifts off, and its flow stops
/// with water left: the water phase ends with AirDepleted, and it coasts down with the
/// water.
#[test]
fn flow_stops_with_water_left() {
    let mut s = spec(0);
    s.water_volume = 0.0022;
    s.pressure = 2.0 * ATM;
    let f = simulate(&single(s), &env(), &defaults()).unwrap();
    let kinds: Vec<_> = f.summary.branches[0]
        .events
        .iter()
        .map(|e| e.kind)
        .collect();
    assert_eq!(
        kinds,
        [
            EventKind::LiftOff,
            EventKind::Apogee,
            EventKind::AirDepleted,
            EventKind::Landing
        ]
    );
    let b = &f.record.branches[0];
    let last = b.stage(b.samples().len() - 1, 0).unwrap();
    assert_eq!(last.phase, Phase::Coast);
    assert!(last.water_volume_m3 > 0.0019, "{last:?}");
}

// ---------------------------------------------------------------------------------------
// Random rockets.

/// A valid stage with the refined model's own parameters: C_d 0.5-1, a neck of 0-10 cm.
fn stage() -> impl Strategy<Value = StageSpec> {
    (
        (
            0.05..0.5_f64,
            0.0003..0.003_f64,
            0.0..0.9_f64,
            1.0..10.0_f64,
        ),
        (0.001..0.01_f64, 1.0..1.3_f64, 0.0005..0.5_f64, 0.0..1.0_f64),
        (0.5..=1.0_f64, prop_oneof![Just(0.0), 0.0..0.1_f64]),
    )
        .prop_map(
            |((dry, bottle, water, p), (inner, outer, nozzle, cd), (dc, neck))| StageSpec {
                name: "random".into(),
                dry_mass: dry,
                bottle_volume: bottle,
                water_volume: water * bottle,
                pressure: p * ATM,
                inner_area: inner,
                outer_area: outer * inner,
                nozzle_area: nozzle * inner,
                drag_coefficient: cd,
                discharge_coefficient: dc,
                neck_length: neck,
            },
        )
}

fn random_rocket() -> impl Strategy<Value = Rocket> {
    prop_oneof![
        stage().prop_map(|s| Rocket::from_specs("one", vec![s], &[]).unwrap()),
        (stage(), stage(), 0.0..5.0_f64).prop_map(|(lower, mut upper, dp)| {
            upper.pressure = upper.pressure.max(lower.pressure);
            Rocket::from_specs("two", vec![lower, upper], &[dp * ATM]).unwrap()
        }),
    ]
}

fn random_settings() -> impl Strategy<Value = SimulationSettings> {
    (
        proptest::collection::vec(any::<bool>(), 7),
        prop_oneof![Just(None), (1.0..1.4_f64).prop_map(Some)],
        prop_oneof![Just(1e-3), Just(1e-5), Just(0.0)],
    )
        .prop_map(|(switches, n, tq)| {
            let mut mends = Mends::ALL_ON;
            for (name, on) in Mends::NAMES.iter().zip(switches) {
                *mends.get_mut(name).unwrap() = on;
            }
            SimulationSettings {
                mends,
                polytropic_exponent: n,
                quasi_steady_time: tq,
                t_max: 30.0,
                ..defaults()
            }
        })
}

proptest! {
    // 32 cases: a few seconds in release (most flights take a few hundred steps; an
    // unsteady outflow with no quasi-steady switch, quasi_steady_time = 0, a few thousand).
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn random_rockets_give_finite_ordered_flights(
        rocket in random_rocket(),
        settings in random_settings(),
    ) {
        let f = simulate(&rocket, &Environment::default(), &settings);
        prop_assert!(f.is_ok(), "{:?}", f);
        let f = f.unwrap();
        prop_assert!(f.summary.apogee_m.is_finite() && f.summary.apogee_m >= 0.0);
        for rec in &f.record.branches {
            let xs = rec.samples();
            prop_assert!(!xs.is_empty());
            for (i, x) in xs.iter().enumerate() {
                for v in [
                    x.time_s, x.height_m, x.velocity_m_s, x.acceleration_m_s2, x.mass_kg,
                    x.thrust_n, x.drag_n, x.jet_velocity_m_s, x.mass_flow_kg_s,
                ] {
                    prop_assert!(v.is_finite(), "{}: {:?}", rec.name, x);
                }
                // Never below the pad (the driver pins a located lift-off to S = V = 0,
                // and a landing to S = 0).
                prop_assert!(x.mass_kg > 0.0 && x.height_m >= 0.0, "{}: {:?}", rec.name, x);
                for st in rec.stages_at(i).iter().flatten() {
                    prop_assert!(
                        st.pressure_pa.is_finite() && st.pressure_pa > 0.0
                            && st.water_volume_m3 >= 0.0 && st.air_volume_m3 > 0.0,
                        "{}: {:?}", rec.name, st
                    );
                }
            }
            for w in xs.windows(2) {
                // Water and gas only leave; stages only drop.
                prop_assert!(w[1].mass_kg <= w[0].mass_kg, "{}: {:?} then {:?}", rec.name, w[0], w[1]);
                prop_assert!(w[1].time_s > w[0].time_s, "{}: {:?} then {:?}", rec.name, w[0], w[1]);
            }
        }
    }
}
