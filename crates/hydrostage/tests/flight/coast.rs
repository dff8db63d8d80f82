//! The coast of Eq. (21) without drag, against the ballistic height V0² / (2g) and the
//! exact error of the paper's Euler steps (Eqs. 18-19).

use hydrostage::{simulate_summary, EventKind, SimulationSettings};

use crate::support::table1::G;
use crate::support::{env, settings, single, spec};

/// Height gained after burnout, burnout velocity V0, and apogee of a drag-free single
/// stage (Table 1's first stage with C_D = 0) flown at step `dt`.
fn coast(dt: f64) -> (f64, f64) {
    let mut s = spec(0);
    s.drag_coefficient = 0.0;
    let summary =
        simulate_summary(&single(s), &env(), &SimulationSettings { dt, ..settings() }).unwrap();
    assert!(summary.warnings.is_empty(), "{:?}", summary.warnings);
    let kinds: Vec<_> = summary.branches[0].events.iter().map(|e| e.kind).collect();
    assert_eq!(
        kinds,
        [
            EventKind::LiftOff,
            EventKind::WaterDepleted,
            EventKind::AirDepleted,
            EventKind::Apogee,
            EventKind::Landing
        ]
    );
    let b = summary.burnout.expect("a burnout");
    assert!(b.velocity_m_s > 0.0);
    (summary.apogee_m - b.height_m, b.velocity_m_s)
}

/// The error of the Euler coast, by hand.
///
/// From burnout (S0, V0) the steps are V_n = V0 - n g dt, S_{n+1} = S_n + V_n dt. Heights
/// rise while V_n > 0, so the highest sample is S_N with N = ceil(V0 / (g dt)), the first
/// n with V_n <= 0. Writing N = V0 / (g dt) + θ, θ in [0, 1):
///
///   S_N - S0 = dt Σ_{n<N} V_n = N V0 dt - g dt² N (N - 1) / 2
///            = V0² / (2g) + V0 dt / 2 + g dt² θ (1 - θ) / 2,
///
/// so the error E = (S_N - S0) - V0² / (2g) lies in [V0 dt / 2, V0 dt / 2 + g dt² / 8].
/// The bound is exact; we allow 1e-9 m more for rounding (about 10⁴ additions of
/// heights ~50 m, ulp 7e-15 m: ~1e-10 m).
fn assert_euler_coast_error(dt: f64) -> f64 {
    let (gained, v0) = coast(dt);
    let error = gained - v0 * v0 / (2.0 * G);
    let (lo, hi) = (v0 * dt / 2.0, v0 * dt / 2.0 + G * dt * dt / 8.0);
    assert!(
        error >= lo - 1e-9 && error <= hi + 1e-9,
        "dt = {dt}: coast error {error:e} m outside [{lo:e}, {hi:e}] (V0 = {v0} m/s)"
    );
    error
}

#[test]
fn drag_free_coast_matches_ballistics_within_the_euler_error() {
    let e1 = assert_euler_coast_error(0.0005);
    let e2 = assert_euler_coast_error(0.00025);
    // First order: E ≈ V0 dt / 2, so halving dt halves E: the ratio is 2 V0(dt) / V0(dt/2)
    // up to g dt / (4 V0) ≈ 2e-5. V0 itself moves by O(dt) between the two runs (measured:
    // 61.00910 vs 61.00862 m/s, 8e-6 relative; ratio 2.00003), so 2 to within 0.1 %.
    let ratio = e1 / e2;
    assert!(
        (ratio - 2.0).abs() < 0.002,
        "error ratio {ratio} ({e1:e}, {e2:e})"
    );
}
