//! The paper's validation case, Table 1.

use hydrostage::simulate_summary;

use crate::support::{env, rocket, settings};

/// Table 1, "Theoretical Height": 80.35 m (the experiment: 76.67 ± 0.62 m).
const PAPER_THEORY_M: f64 = 80.35;

#[test]
fn table1_apogee_within_3_percent_of_the_papers_theory() {
    // Source: the paper's Table 1, theory 80.35 m. Tolerance 3 %: docs/models/chang-weng.md says an
    // exact implementation of its reading "lands within a few per cent of 80.35 m"; the
    // paper's own theory-vs-experiment gap is 3.96 %-5.65 %, so 3 % is tighter than that.
    let s = simulate_summary(&rocket(), &env(), &settings()).unwrap();
    let gap = (s.apogee_m - PAPER_THEORY_M) / PAPER_THEORY_M;
    assert!(
        gap.abs() < 0.03,
        "apogee {:.4} m is {:+.2} % from the paper's {PAPER_THEORY_M} m",
        s.apogee_m,
        100.0 * gap
    );
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
}

#[test]
fn regression_snapshot_table1_figures() {
    // REGRESSION SNAPSHOT, not a physical tolerance: values measured at commit 04fb255 and
    // unchanged at 14c5d3c (Euler, dt = 0.0005 s, the Table 1 rocket; -2.17 % from the
    // paper's 80.35 m).
    // Update only with an explanation of why the model or the integrator changed.
    // Tolerance 1e-3 m on heights: far above rounding (~1e-10 m), far below any real
    // change of the model. The step count and event times are exact integers of dt.
    let s = simulate_summary(&rocket(), &env(), &settings()).unwrap();
    assert!(
        (s.apogee_m - 78.602_856).abs() < 1e-3,
        "apogee {:.6} m",
        s.apogee_m
    );
    assert!(
        (s.apogee_time_s - 3.7955).abs() < 1e-9,
        "{}",
        s.apogee_time_s
    );
    let sep = s.separation().unwrap();
    assert!((sep.time_s - 0.0665).abs() < 1e-9, "{}", sep.time_s);
    assert!((sep.height_m - 0.864_328).abs() < 1e-3, "{}", sep.height_m);
    let burnout = s.burnout.unwrap();
    assert!((burnout.time_s - 0.868).abs() < 1e-9, "{}", burnout.time_s);
    assert!((burnout.height_m - 31.729_219).abs() < 1e-3);
    assert!((s.branches[1].apogee_m - 49.708_418).abs() < 1e-3);
    assert!(
        (s.flight_time_s - 8.169).abs() < 1e-9,
        "{}",
        s.flight_time_s
    );
    // Solver statistics beside the result, so that a change in cost shows in review: 16 338
    // steps for the main branch (0 to 8.169 s) plus 12 723 for the spent stage (0.0665 s to
    // 6.428 s).
    assert_eq!(s.stats.steps, 29_061);
    assert_eq!(s.stats.evaluations, 29_061);
    assert_eq!(s.stats.rejected_steps, 0);
}
