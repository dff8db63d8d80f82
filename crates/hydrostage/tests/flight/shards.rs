//! Sharded studies: a sweep and a Monte Carlo cut into shards, flown apart and merged, are
//! the study flown whole, bit for bit (no tolerance: every count, row and statistic
//! compared exactly); parts that do not make one study are refused, saying why.

use std::ops::ControlFlow;

use hydrostage::studies::{
    monte_carlo, no_progress, sweep, sweep_shard, Axis, Distribution, Draw, MergeError,
    MonteCarloPartial, MonteCarloResult, MonteCarloSettings, ParamPath, Scenario, Shard, Stats,
    Sweep, SweepResult, Uncertain, Variable,
};
use hydrostage::{IntegratorKind, SimulationSettings};

fn p(s: &str) -> ParamPath {
    ParamPath::parse(s).unwrap()
}

fn shard(k: usize, n: usize) -> Shard {
    Shard::new(k, n).unwrap()
}

/// Table 1 flown by dopri5 (fast; the sharding does not care how a point flies).
fn base() -> Scenario {
    Scenario {
        settings: SimulationSettings {
            integrator: IntegratorKind::Dopri5,
            ..SimulationSettings::default()
        },
        ..Scenario::table1()
    }
}

/// A 4 × 5 grid whose second column of DPs is invalid (a row with an error each).
fn grid() -> Sweep {
    Sweep::Grid {
        rows: Axis::linear(p("stage.1.water_volume"), 0.0004, 0.0007, 4).unwrap(),
        cols: Axis::list(
            p("check_valve.pressure_difference"),
            vec![2e5, -1.0, 3e5, 3.5e5, 4e5],
        )
        .unwrap(),
    }
}

/// Inputs of which about a sixth of the draws are invalid (second-stage water below 0),
/// so that failures, and a first failure, land in more than one shard.
fn inputs() -> Vec<Uncertain> {
    vec![
        Uncertain {
            variable: p("stage.*.pressure").into(),
            distribution: Distribution::Normal {
                mean: 810_400.0,
                sd: 20_000.0,
            },
        },
        Uncertain {
            variable: Variable::fixed_total(
                p("stage.2.water_volume"),
                p("stage.1.water_volume"),
                0.00072,
            ),
            distribution: Distribution::Normal {
                mean: 0.00012,
                sd: 0.00012,
            },
        },
    ]
}

fn settings(samples: usize, seed: u64, shard: Shard) -> MonteCarloSettings {
    MonteCarloSettings {
        samples,
        seed,
        chunk_size: 64,
        shard,
        ..Default::default()
    }
}

/// A Monte Carlo and every sample its sink saw.
fn run(samples: usize, seed: u64, shard: Shard) -> (MonteCarloResult, Vec<Draw>) {
    let mut seen = Vec::new();
    let mut sink = |d: &Draw| {
        seen.push(d.clone());
        ControlFlow::Continue(())
    };
    let r = monte_carlo(
        &base(),
        &inputs(),
        &settings(samples, seed, shard),
        &no_progress,
        Some(&mut sink),
    )
    .unwrap();
    (r, seen)
}

/// Every field of every statistic, as bits (NaN of an empty statistic included).
fn bits(stats: &[Stats]) -> Vec<(String, u64, Vec<u64>)> {
    stats
        .iter()
        .map(|s| {
            let v = [s.mean, s.std, s.min, s.max, s.p5, s.p50, s.p95];
            (
                s.name.clone(),
                s.count,
                v.iter().map(|x| x.to_bits()).collect(),
            )
        })
        .collect()
}

/// Asserts that two results are the same in every field, bit for bit.
fn assert_same<E: PartialEq + std::fmt::Debug, F: std::fmt::Display>(
    a: &MonteCarloResult<E>,
    b: &MonteCarloResult<F>,
    first_failure: impl Fn(&E) -> String,
) {
    assert_eq!(
        (a.samples, a.shard, a.study_samples, a.seed),
        (b.samples, b.shard, b.study_samples, b.seed)
    );
    assert_eq!(
        (
            a.succeeded,
            a.failures,
            a.invalid_inputs,
            a.no_lift_off,
            a.no_separation
        ),
        (
            b.succeeded,
            b.failures,
            b.invalid_inputs,
            b.no_lift_off,
            b.no_separation
        )
    );
    assert_eq!(
        a.first_failure
            .as_ref()
            .map(|(i, e)| (*i, first_failure(e))),
        b.first_failure.as_ref().map(|(i, e)| (*i, e.to_string()))
    );
    assert_eq!(a.columns, b.columns);
    assert_eq!(bits(&a.inputs), bits(&b.inputs));
    assert_eq!(bits(&a.figures), bits(&b.figures));
    assert_eq!(a.input_accumulators, b.input_accumulators);
    assert_eq!(a.figure_accumulators, b.figure_accumulators);
    assert_eq!(a.dispersion_accumulators, b.dispersion_accumulators);
    // Debug text writes every f64 of the landing figures to its last bit.
    assert_eq!(format!("{:?}", a.dispersion), format!("{:?}", b.dispersion));
    assert_eq!(
        a.percentile_relative_accuracy.to_bits(),
        b.percentile_relative_accuracy.to_bits()
    );
}

#[test]
fn a_sweep_in_three_shards_merges_into_the_whole_sweep_bit_for_bit() {
    let def = grid();
    let whole = sweep(&base(), &def, &no_progress);
    assert_eq!(whole.shard, Shard::WHOLE);
    let mut parts: Vec<SweepResult> = (1..=3)
        .map(|k| sweep_shard(&base(), &def, shard(k, 3), &no_progress))
        .collect();
    // Shard K holds the indices ⌊(K−1)·20/3⌋..⌊K·20/3⌋: 0..6, 6..13, 13..20.
    let held: Vec<Vec<usize>> = parts
        .iter()
        .map(|p| p.rows.iter().map(|r| r.index).collect())
        .collect();
    assert_eq!(held[0], (0..6).collect::<Vec<_>>());
    assert_eq!(held[1], (6..13).collect::<Vec<_>>());
    assert_eq!(held[2], (13..20).collect::<Vec<_>>());
    assert!(parts
        .iter()
        .all(|p| p.rows.iter().any(|r| r.outcome.is_err())));
    parts.reverse();
    let merged = SweepResult::merge(parts).unwrap();
    assert_eq!(merged, whole);
    // Debug text writes every f64 to its last bit.
    assert_eq!(format!("{merged:?}"), format!("{whole:?}"));
}

#[test]
fn a_monte_carlo_in_three_shards_merges_into_the_whole_run_bit_for_bit() {
    let n = 301;
    let (whole, all) = run(n, 11, Shard::WHOLE);
    assert!(whole.failures > 20 && whole.succeeded > 200, "{whole:?}");
    let mut parts = Vec::new();
    for k in 1..=3 {
        let (part, seen) = run(n, 11, shard(k, 3));
        let range = shard(k, 3).range(n);
        // Each sample of a shard is the whole run's sample of that index, as the sink sees it.
        assert_eq!(seen.as_slice(), &all[range.clone()], "shard {k}/3");
        assert_eq!((part.samples, part.study_samples), (range.len(), n));
        assert!(part.failures > 0, "failures in every shard");
        parts.push(part);
    }
    // The statistics of a shard are not the whole run's; the merge of all three is.
    assert_ne!(bits(&parts[1].figures), bits(&whole.figures));
    assert_ne!(parts[1].dispersion, whole.dispersion);
    assert_eq!(
        whole.dispersion[0].flights as usize, whole.succeeded,
        "every flight that gave figures flew its main body"
    );
    let partials: Vec<MonteCarloPartial> = parts.iter().map(MonteCarloResult::partial).collect();
    parts.swap(0, 2);
    let merged = MonteCarloResult::merge(parts).unwrap();
    assert_same(&merged, &whole, |e| e.to_string());
    assert_eq!(merged.first_failure, whole.first_failure);
    // Through plain data (what travels between machines), in another order: the same.
    let (a, b, c) = (
        partials[0].clone(),
        partials[1].clone(),
        partials[2].clone(),
    );
    let from_partials = MonteCarloPartial::merge(vec![b, c, a]).unwrap();
    assert_same(&whole, &from_partials, |e| e.to_string());
    assert_eq!(from_partials.partial(), whole.partial());
}

#[test]
fn a_shard_with_no_samples_merges_too() {
    // 2 samples in 3 shards: shard 1/3 holds none (indices 0..0, 0..1, 1..2 by the rule).
    let (whole, _) = run(2, 4, Shard::WHOLE);
    let parts: Vec<MonteCarloResult> = (1..=3).map(|k| run(2, 4, shard(k, 3)).0).collect();
    assert_eq!(
        parts.iter().map(|p| p.samples).collect::<Vec<_>>(),
        [0, 1, 1]
    );
    assert!(parts[0].inputs[0].mean.is_nan());
    assert_same(&MonteCarloResult::merge(parts).unwrap(), &whole, |e| {
        e.to_string()
    });
}

#[test]
fn parts_that_are_not_one_study_are_refused_saying_why() {
    let part = |samples, seed, k, n| run(samples, seed, shard(k, n)).0;
    let merge = |parts: Vec<MonteCarloResult>| MonteCarloResult::merge(parts).unwrap_err();
    let (a, b, c) = (part(30, 1, 1, 3), part(30, 1, 2, 3), part(30, 1, 3, 3));

    let e = merge(vec![a.clone(), b.clone(), part(30, 2, 3, 3)]);
    assert_eq!(
        e.to_string(),
        "part 3 and part 1 are parts of different studies: seed 2 in part 3, 1 in part 1"
    );
    let e = merge(vec![a.clone(), b.clone(), part(31, 1, 3, 3)]);
    assert!(
        matches!(&e, MergeError::Differs { part: 2, what, .. } if what == "samples"),
        "{e}"
    );
    let e = merge(vec![a.clone(), part(30, 1, 2, 4), c.clone()]);
    assert!(
        e.to_string()
            .contains("the number of shards N 4 (shard 2/4)"),
        "{e}"
    );
    let e = merge(vec![a.clone(), b.clone(), b.clone()]);
    assert_eq!(e.to_string(), "shard 2/3 is given twice: part 2 and part 3");
    let e = merge(vec![c.clone(), a.clone()]);
    assert_eq!(
        e.describe(&|i| ["c.json", "a.json"][i].into()),
        "missing shard: 2/3; a merge needs every shard 1/3 to 3/3 once"
    );
    assert_eq!(merge(Vec::new()), MergeError::NoParts);
    let mut other_inputs = c.clone();
    other_inputs.columns[0] = "stage.1.pressure".into();
    assert!(merge(vec![a.clone(), b.clone(), other_inputs])
        .to_string()
        .contains("inputs"));

    // Partial results edited by hand (or cut short) are caught when read back.
    let mut short = b.partial();
    short.samples -= 1;
    short.succeeded = short.samples - short.failures;
    let e = MonteCarloPartial::merge(vec![a.partial(), short, c.partial()]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "part 2 holds 9 samples, but shard 2/3 holds 10 (indices 10..20): it is not that \
         shard's output as written"
    );
    let mut bad_sum = b.partial();
    bad_sum.figures[0].sum = "0x12".into();
    let e = MonteCarloPartial::merge(vec![a.partial(), bad_sum]).unwrap_err();
    assert!(
        matches!(&e, MergeError::Corrupt { part: 1, field, .. } if field == "figures.apogee_m.sum"),
        "{e}"
    );
    let mut bad_landing = b.partial();
    bad_landing.dispersion[0].sum_of_products = bad_landing.dispersion[0].sum_x.clone();
    let e = MonteCarloPartial::merge(vec![a.partial(), bad_landing]).unwrap_err();
    assert!(
        matches!(&e, MergeError::Corrupt { part: 1, field, .. } if field == "dispersion.main.sum_of_products"),
        "{e}"
    );
    let mut bad_flights = b.partial();
    bad_flights.dispersion[1].flights = bad_flights.succeeded as u64 + 1;
    let e = bad_flights.into_result(0).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("part 1: dispersion.spent-stage-1.flights: "),
        "{e}"
    );
    let mut no_branches = b.partial();
    no_branches.dispersion.clear();
    assert!(no_branches.into_result(0).is_err());
    let mut other_branches = c.clone();
    other_branches.dispersion_accumulators.pop();
    assert!(merge(vec![a.clone(), b.clone(), other_branches])
        .to_string()
        .contains("branches"));
    let mut bad_count = a.partial();
    bad_count.succeeded += 1;
    let e = bad_count.into_result(0).unwrap_err();
    assert!(e.to_string().starts_with("part 1: succeeded: "), "{e}");

    // Sweeps of other grids do not merge either.
    let def = grid();
    let other = Sweep::One(Axis::linear(p("stage.1.water_volume"), 0.0004, 0.0007, 20).unwrap());
    let e = SweepResult::merge(vec![
        sweep_shard(&base(), &def, shard(1, 2), &no_progress),
        sweep_shard(&base(), &other, shard(2, 2), &no_progress),
    ])
    .unwrap_err();
    assert!(
        matches!(&e, MergeError::Differs { part: 1, what, .. } if what == "parameters"),
        "{e}"
    );
    let mut cut = sweep_shard(&base(), &def, shard(2, 2), &no_progress);
    cut.rows.pop();
    let e = SweepResult::merge(vec![
        sweep_shard(&base(), &def, shard(1, 2), &no_progress),
        cut,
    ])
    .unwrap_err();
    assert!(
        matches!(
            e,
            MergeError::Range {
                part: 1,
                found: 9,
                ..
            }
        ),
        "{e}"
    );
}
