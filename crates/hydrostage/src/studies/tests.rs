//! Studies of the paper's rocket: sweeps, the optimum against a sweep, and Monte Carlo
//! reproducibility across thread counts. Each test states its tolerance and its source.

use std::ops::ControlFlow;

use super::*;
use crate::error::SimulationError;
use crate::flight::{IntegratorKind, SimulationSettings};

fn p(s: &str) -> ParamPath {
    ParamPath::parse(s).unwrap()
}

/// Table 1 with the paper's model flown by dopri5: the objective is smooth in the inputs
/// (Euler's separation at step ends makes it jump by a few cm, which no optimiser can
/// compare against a sweep).
fn table1_dopri5() -> Scenario {
    Scenario {
        settings: SimulationSettings {
            integrator: IntegratorKind::Dopri5,
            ..SimulationSettings::default()
        },
        ..Scenario::table1()
    }
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn a_sweep_is_the_same_for_one_and_two_threads_and_matches_single_flights() {
    let base = Scenario::table1();
    let def = Sweep::One(Axis::linear(p("check_valve.pressure_difference"), 1e5, 4e5, 9).unwrap());
    let one = in_pool(1, || sweep(&base, &def, &no_progress));
    let two = in_pool(2, || sweep(&base, &def, &no_progress));
    assert_eq!(one, two, "exactly equal");
    // Row 8 is DP = 4e5 Pa: the same flight as setting it by hand (exactly equal).
    let by_hand = base
        .with(&p("check_valve.pressure_difference"), 4e5)
        .unwrap()
        .simulate_summary();
    assert_eq!(one.rows[8].outcome, by_hand);
}

#[test]
fn height_rises_with_dp_while_the_stages_still_separate() {
    // The paper's first conclusion (Figs. 3 and 4), on Table 1 at 1 to 3.75 atm. Tolerance:
    // non-decreasing to 1 mm, dopri5's error at its default tolerance being far smaller.
    let r = sweep(
        &table1_dopri5(),
        &Sweep::One(
            Axis::linear(
                p("check_valve.pressure_difference"),
                1.0 * crate::ATM,
                3.75 * crate::ATM,
                12,
            )
            .unwrap(),
        ),
        &no_progress,
    );
    let apogees: Vec<f64> = r
        .rows
        .iter()
        .map(|row| row.outcome.as_ref().unwrap().apogee_m)
        .collect();
    assert!(
        apogees.windows(2).all(|w| w[1] >= w[0] - 1e-3),
        "{apogees:?}"
    );
}

#[test]
fn the_best_water_split_of_table_1_agrees_with_a_fine_sweep() {
    // Table 1's total water, 0.6 + 0.12 = 0.72 L, split between the stages. The optimiser
    // (Brent) must land within one grid step of the best point of a 141-point sweep of the
    // first stage's share from 0.13 to 0.71 L (step 4.1 mL), and its apogee must be at
    // least the sweep's best (less 1 mm: dopri5's error at its default tolerance).
    let base = table1_dopri5();
    let total = 0.0006 + 0.00012;
    let var = Variable::fixed_total(p("stage.1.water_volume"), p("stage.2.water_volume"), total);
    let (lo, hi, n) = (0.00013, 0.00071, 141);
    let step = (hi - lo) / (n - 1) as f64;
    let grid = sweep(
        &base,
        &Sweep::One(Axis::linear(var, lo, hi, n).unwrap()),
        &no_progress,
    );
    assert_eq!(
        grid.columns,
        ["stage.1.water_volume", "stage.2.water_volume"]
    );
    let best = grid.best(Figure::ApogeeM, Goal::Maximize).unwrap();
    let best_apogee = best.outcome.as_ref().unwrap().apogee_m;
    let o = optimize(
        &base,
        &[Bounded {
            variable: var,
            lower: lo,
            upper: hi,
        }],
        Figure::ApogeeM,
        Goal::Maximize,
        &OptimizeSettings::default(),
        &no_progress,
    )
    .unwrap();
    let x = o.optimum.values[0];
    assert!(
        (x - best.values[0]).abs() <= step,
        "{x} vs sweep {:?}",
        best.values
    );
    assert!(o.optimum.objective >= best_apogee - 1e-3);
    assert_eq!(
        o.summary.apogee_m, o.optimum.objective,
        "re-flown: the same flight"
    );
    assert_eq!(o.column_values, vec![x, total - x]);
    // The best share is interior: the paper's "best first-stage share".
    assert!(x > lo + step && x < hi - step);
    assert!(o.optimum.converged && o.optimum.evaluations < 40);
}

fn mc_inputs() -> [Uncertain; 2] {
    [
        Uncertain {
            variable: p("stage.*.pressure").into(),
            distribution: Distribution::TruncatedNormal {
                mean: 810_400.0,
                sd: 5_000.0,
                lo: 790_000.0,
                hi: 830_000.0,
            },
        },
        Uncertain {
            variable: Variable::fixed_total(
                p("stage.1.water_volume"),
                p("stage.2.water_volume"),
                0.00072,
            ),
            distribution: Distribution::Normal {
                mean: 0.0006,
                sd: 0.00001,
            },
        },
    ]
}

#[test]
fn monte_carlo_is_bit_identical_for_one_and_two_threads_and_any_chunk_size() {
    let base = table1_dopri5();
    let run = |threads: usize, chunk_size: usize| {
        in_pool(threads, || {
            let settings = MonteCarloSettings {
                samples: 600,
                seed: 2024,
                chunk_size,
                ..Default::default()
            };
            let mut samples = Vec::new();
            let mut sink = |s: &Draw| {
                samples.push(s.clone());
                ControlFlow::Continue(())
            };
            let r = monte_carlo(
                &base,
                &mc_inputs(),
                &settings,
                &no_progress,
                Some(&mut sink),
            )
            .unwrap();
            (r, samples)
        })
    };
    let (r1, s1) = run(1, 4096);
    let (r2, s2) = run(2, 4096);
    let (r3, s3) = run(2, 17);
    // Debug text compares every f64 to the last bit (and NaN equal to NaN).
    assert_eq!(format!("{r1:?}"), format!("{r2:?}"));
    assert_eq!(format!("{r1:?}"), format!("{r3:?}"));
    assert_eq!(s1, s2);
    assert_eq!(s1, s3);
    // The landing dispersion is part of the result: its sums too are the same.
    assert_eq!(r1.dispersion_accumulators, r3.dispersion_accumulators);
    assert_eq!(r1.branches(), ["main", "spent-stage-1"]);
    assert!(s1.iter().enumerate().all(|(i, s)| s.index == i));
    assert_eq!(r1.samples, 600);
    assert_eq!(r1.failures, 0);
    assert_eq!(
        r1.columns,
        [
            "stage.*.pressure",
            "stage.1.water_volume",
            "stage.2.water_volume"
        ]
    );
    // A different seed draws differently.
    let other = in_pool(2, || {
        monte_carlo(
            &base,
            &mc_inputs(),
            &MonteCarloSettings {
                samples: 600,
                seed: 2025,
                ..Default::default()
            },
            &no_progress,
            None,
        )
        .unwrap()
    });
    assert_ne!(other.inputs[0].mean, r1.inputs[0].mean);
}

#[test]
fn a_tiny_spread_averages_to_the_deterministic_apogee() {
    // Pressure sd 100 Pa and first-stage water sd 0.1 mL around Table 1: the apogee's mean
    // must be the deterministic apogee to within 4 standard errors of the mean (sample sd /
    // √N) plus 1 mm for the curvature bias (½ f'' σ², far below a millimetre here).
    let base = table1_dopri5();
    let deterministic = base.simulate_summary().unwrap().apogee_m;
    let inputs = [
        Uncertain {
            variable: p("stage.*.pressure").into(),
            distribution: Distribution::Normal {
                mean: 810_400.0,
                sd: 100.0,
            },
        },
        Uncertain {
            variable: p("stage.1.water_volume").into(),
            distribution: Distribution::Normal {
                mean: 0.0006,
                sd: 1e-7,
            },
        },
    ];
    let n = 2000;
    let calls = std::sync::atomic::AtomicUsize::new(0);
    let progress = |done: usize, total: usize| {
        assert!(done <= total && total == n);
        calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    };
    let r = monte_carlo(
        &base,
        &inputs,
        &MonteCarloSettings {
            samples: n,
            seed: 7,
            chunk_size: 500,
            ..Default::default()
        },
        &progress,
        None,
    )
    .unwrap();
    assert_eq!(calls.into_inner(), 4, "once per chunk");
    assert_eq!((r.succeeded, r.failures), (n, 0));
    let a = r.figure(Figure::ApogeeM).unwrap();
    assert_eq!(a.count as usize, n);
    let se = a.std / (n as f64).sqrt();
    assert!(
        (a.mean - deterministic).abs() < 4.0 * se + 1e-3,
        "mean {} vs {deterministic} (se {se})",
        a.mean
    );
    assert!(a.min <= a.p5 && a.p5 <= a.p50 && a.p50 <= a.p95 && a.p95 <= a.max);
    assert!(
        a.std > 0.0 && a.std < 0.1,
        "a tiny spread stays tiny: {}",
        a.std
    );
    // The drawn pressures have the stated mean and sd (4 standard errors).
    let pr = &r.inputs[0];
    assert!((pr.mean - 810_400.0).abs() < 4.0 * 100.0 / (n as f64).sqrt());
    // Every figure is summarised; Table 1 separates in every sample.
    assert_eq!(r.figures.len(), Figure::ALL.len());
    assert_eq!(r.figure(Figure::SeparationTimeS).unwrap().count as usize, n);
    assert_eq!(r.no_separation, 0);
}

#[test]
fn every_sample_is_the_base_with_its_values_set_by_hand_even_after_failed_samples() {
    // Each rayon job reuses one scratch scenario from sample to sample; a sample after a
    // failed one (too much water for a bottle, a lower stage above the upper one's
    // pressure: an error the setter words for the path set) must still be exactly the base
    // with its own values set, flown afresh: the same figures or the same error, bit for bit.
    let base = Scenario::table1();
    let inputs = [
        Uncertain {
            variable: p("stage.1.pressure").into(),
            distribution: Distribution::Normal {
                mean: 800_000.0,
                sd: 20_000.0,
            },
        },
        Uncertain {
            variable: Variable::fixed_total(
                p("stage.1.water_volume"),
                p("stage.2.water_volume"),
                0.0009,
            ),
            distribution: Distribution::Uniform {
                lo: 0.0001,
                hi: 0.0008,
            },
        },
        Uncertain {
            variable: p("environment.temperature").into(),
            distribution: Distribution::Normal {
                mean: 290.0,
                sd: 150.0,
            },
        },
    ];
    let settings = MonteCarloSettings {
        samples: 120,
        seed: 5,
        chunk_size: 13,
        ..Default::default()
    };
    let mut samples = Vec::new();
    let mut sink = |s: &Draw| {
        samples.push(s.clone());
        ControlFlow::Continue(())
    };
    let r = in_pool(2, || {
        monte_carlo(&base, &inputs, &settings, &no_progress, Some(&mut sink)).unwrap()
    });
    let paths: Vec<ParamPath> = r.columns.iter().map(|c| p(c)).collect();
    let mut after_failure = 0;
    for (i, s) in samples.iter().enumerate() {
        let assignments: Vec<(ParamPath, f64)> = paths
            .iter()
            .copied()
            .zip(s.values.iter().copied())
            .collect();
        let by_hand = base
            .with_all(&assignments)
            .map_err(SimulationError::from)
            .and_then(|sc| sc.simulate_summary())
            .map(|f| DrawFigures::of(&f));
        assert_eq!(s.outcome, by_hand, "sample {i}");
        if i > 0 && samples[i - 1].outcome.is_err() && s.outcome.is_ok() {
            after_failure += 1;
        }
    }
    assert!(
        r.invalid_inputs > 10 && after_failure > 5,
        "failures and successes interleave: {} invalid, {after_failure} ok after a failure",
        r.invalid_inputs
    );
}
