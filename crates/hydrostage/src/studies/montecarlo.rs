//! Monte Carlo: flights with uncertain inputs, reproducible from a seed, in flat memory.
//!
//! **Random numbers.** Draw `i` draws from its own ChaCha8 stream: key = the seed as
//! 8 little-endian bytes followed by 24 zero bytes, stream number = `i`, from the start of
//! the stream. The k-th uncertain input takes the k-th 64-bit word of that stream, mapped to
//! (0, 1) by [`open_unit`](super::distribution::open_unit()) and then through the input's
//! inverse CDF ([`Distribution::quantile`]). A sample therefore depends on the seed and its
//! index alone: not on the thread count, the chunk size, or the other samples; and adding an
//! input at the end leaves the earlier inputs' draws unchanged.
//!
//! **Parallelism and order.** Samples run in chunks of `chunk_size` on rayon's current pool,
//! each rayon job on its own scratch copy of the base scenario, whose paths are set in place
//! and checked again for every sample (no clone and no allocation per sample outside the
//! flight); each chunk's outcomes are collected in index order, then folded into the
//! statistics and handed to the sink one by one, in index order, on the calling thread
//! (one [`Draw`] whose `values` are reused). The fold is thus the same sequence of
//! floating-point operations whatever the number of threads, and the result bit-identical.
//! Memory holds one chunk of outcomes and values and the accumulators, never the N samples
//! (see [`statistics`](super::statistics) for the percentiles).
//!
//! **Landings.** Every branch the rocket can fly ([`branch_names`]) has its landing points
//! accumulated exactly, as the statistics are ([`dispersion`](super::dispersion)): the
//! flights in which it flew, and the mean, covariance, ellipses and circular error probable
//! of the points where it landed ([`MonteCarloResult::dispersion`]).
//!
//! **Failures.** A sample whose drawn inputs fail validation (a normal draw giving negative
//! water) or whose flight fails is counted in `failures`, passed to the sink with its error,
//! and left out of the figures' statistics (not of the inputs').
//!
//! **Shards.** With [`MonteCarloSettings::shard`] the run flies only that shard's block of
//! the sample indices ([`Shard::range`]), each sample exactly as the whole run draws and
//! flies it. The result keeps its accumulators (exact sums, extremes, sketch counts:
//! [`statistics`](super::statistics)), so that [`MonteCarloResult::merge`] of every
//! shard's result is the whole run's result, bit for bit; [`MonteCarloPartial`] is that
//! result as plain data, to travel between machines.

use std::fmt::Display;
use std::ops::ControlFlow;

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::dispersion::{branch_names, Dispersion, DispersionState, Landing, RunningDispersion};
use super::distribution::{open_unit, Distribution, Sampler};
use super::figure::Figure;
use super::params::ParamPath;
use super::scenario::{Scenario, Setter};
use super::shard::{self, MergeError, Shard};
use super::statistics::{RunningStats, Stats, StatsState};
use super::variable::Variable;
use super::{Progress, StudyError};
use crate::error::{SimulationError, ValidationError};
use crate::flight::{FlightSummary, WarningKind};

/// An uncertain input: what it sets and how it is distributed (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Uncertain {
    /// What a drawn value sets (for a fixed-total pair, the free coordinate is drawn).
    pub variable: Variable,
    /// How it is distributed.
    pub distribution: Distribution,
}

/// How a Monte Carlo runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MonteCarloSettings {
    /// Number of samples N.
    pub samples: usize,
    /// The seed: with the inputs, it fixes every draw.
    pub seed: u64,
    /// Samples per parallel chunk (the progress step and the memory held). Does not change
    /// the result.
    pub chunk_size: usize,
    /// Relative accuracy α of the percentiles (see
    /// [`statistics`](super::statistics)).
    pub percentile_relative_accuracy: f64,
    /// Which block of the `samples` indices to fly ([`Shard::WHOLE`]: all of them).
    pub shard: Shard,
}

impl Default for MonteCarloSettings {
    /// 1000 samples, seed 0, chunks of 4096, percentiles to 1e-4, the whole run.
    fn default() -> Self {
        Self {
            samples: 1000,
            seed: 0,
            chunk_size: 4096,
            percentile_relative_accuracy: 1e-4,
            shard: Shard::WHOLE,
        }
    }
}

/// The figures of one sampled flight.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DrawFigures {
    /// Apogee of the main body, m.
    pub apogee_m: f64,
    /// When, s.
    pub apogee_time_s: f64,
    /// Largest upward velocity of the main body, m/s.
    pub max_velocity_m_s: f64,
    /// Largest upward acceleration of the main body, m/s².
    pub max_acceleration_m_s2: f64,
    /// When the main body landed (or the run stopped), s.
    pub flight_time_s: f64,
    /// Time of the first separation, s, if the stages parted.
    pub separation_time_s: Option<f64>,
    /// The rocket never lifted off.
    pub no_lift_off: bool,
    /// The stages never parted.
    pub no_separation: bool,
}

impl DrawFigures {
    /// The figures of `summary`.
    pub fn of(summary: &FlightSummary) -> Self {
        Self {
            apogee_m: summary.apogee_m,
            apogee_time_s: summary.apogee_time_s,
            max_velocity_m_s: summary.max_velocity_m_s,
            max_acceleration_m_s2: summary.max_acceleration_m_s2,
            flight_time_s: summary.flight_time_s,
            separation_time_s: summary.separation().map(|s| s.time_s),
            no_lift_off: summary.has_warning(WarningKind::NoLiftOff),
            no_separation: summary.has_warning(WarningKind::NoSeparation),
        }
    }

    /// The value of `figure`, if present.
    pub fn get(&self, figure: Figure) -> Option<f64> {
        match figure {
            Figure::ApogeeM => Some(self.apogee_m),
            Figure::ApogeeTimeS => Some(self.apogee_time_s),
            Figure::MaxVelocityMS => Some(self.max_velocity_m_s),
            Figure::MaxAccelerationMS2 => Some(self.max_acceleration_m_s2),
            Figure::FlightTimeS => Some(self.flight_time_s),
            Figure::SeparationTimeS => self.separation_time_s,
        }
    }
}

/// One sample, as handed to the sink.
#[derive(Debug, Clone, PartialEq)]
pub struct Draw {
    /// Its index, from 0.
    pub index: usize,
    /// The value of every column of [`MonteCarloResult::columns`], SI.
    pub values: Vec<f64>,
    /// The flight's figures, or why there are none.
    pub outcome: Result<DrawFigures, SimulationError>,
    /// How each branch of [`MonteCarloResult::dispersion`] came down, in that order (all
    /// [`Landing::Absent`] when the flight failed).
    pub landings: Vec<Landing>,
}

/// What a Monte Carlo comes to: of the whole run, or of one shard of it. `E` is what a
/// failure is: the flight's error, or its message once a result has travelled as text
/// ([`MonteCarloPartial`]).
#[derive(Debug, Clone, PartialEq)]
pub struct MonteCarloResult<E = SimulationError> {
    /// Samples drawn: the run's N, or the size of the shard's block.
    pub samples: usize,
    /// Which block of the run's samples this is ([`Shard::WHOLE`] for all).
    pub shard: Shard,
    /// The whole run's N (equal to `samples` for the whole run).
    pub study_samples: usize,
    /// Samples whose flight gave figures.
    pub succeeded: usize,
    /// Samples without figures: invalid drawn inputs, or a failed flight.
    pub failures: usize,
    /// Of the failures, those whose drawn inputs were invalid.
    pub invalid_inputs: usize,
    /// The first failure: its index and error.
    pub first_failure: Option<(usize, E)>,
    /// Samples that never lifted off.
    pub no_lift_off: usize,
    /// Samples whose stages never parted.
    pub no_separation: usize,
    /// The paths that each sample's `values` are, in order.
    pub columns: Vec<String>,
    /// Statistics of the drawn inputs, one per column, over every sample.
    pub inputs: Vec<Stats>,
    /// Statistics of every [`Figure`] in [`Figure::ALL`] order, over the samples that
    /// succeeded (the separation time over those that separated).
    pub figures: Vec<Stats>,
    /// What `inputs` are worked out from, one per column: the exact accumulators that merge.
    pub input_accumulators: Vec<RunningStats>,
    /// What `figures` are worked out from, in [`Figure::ALL`] order.
    pub figure_accumulators: Vec<RunningStats>,
    /// The landing dispersion of every branch the rocket can fly ([`branch_names`]: `main`
    /// first), over the samples that succeeded.
    pub dispersion: Vec<Dispersion>,
    /// What `dispersion` is worked out from, in the same order.
    pub dispersion_accumulators: Vec<RunningDispersion>,
    /// The seed used.
    pub seed: u64,
    /// The relative accuracy of the percentiles.
    pub percentile_relative_accuracy: f64,
}

impl<E> MonteCarloResult<E> {
    /// The statistics of `figure`.
    pub fn figure(&self, figure: Figure) -> Option<&Stats> {
        self.figures.get(figure.index())
    }

    /// Works out `inputs` and `figures` from the accumulators.
    fn summarise(&mut self) {
        self.inputs = self
            .input_accumulators
            .iter()
            .zip(&self.columns)
            .map(|(acc, name)| acc.summary(name.clone()))
            .collect();
        self.figures = self
            .figure_accumulators
            .iter()
            .zip(Figure::ALL)
            .map(|(acc, f)| acc.summary(f.name()))
            .collect();
        self.dispersion = self
            .dispersion_accumulators
            .iter()
            .map(RunningDispersion::summary)
            .collect();
    }

    /// The branches of [`MonteCarloResult::dispersion`], in order.
    pub fn branches(&self) -> Vec<&str> {
        self.dispersion_accumulators
            .iter()
            .map(RunningDispersion::branch)
            .collect()
    }

    /// The landing dispersion of the branch `name`, if the rocket can fly it.
    pub fn landing(&self, name: &str) -> Option<&Dispersion> {
        self.dispersion.iter().find(|d| d.branch == name)
    }

    /// The same result with each failure turned by `f` (to its message, say).
    pub fn map_failure<F>(self, f: impl FnOnce(E) -> F) -> MonteCarloResult<F> {
        MonteCarloResult {
            samples: self.samples,
            shard: self.shard,
            study_samples: self.study_samples,
            succeeded: self.succeeded,
            failures: self.failures,
            invalid_inputs: self.invalid_inputs,
            first_failure: self.first_failure.map(|(i, e)| (i, f(e))),
            no_lift_off: self.no_lift_off,
            no_separation: self.no_separation,
            columns: self.columns,
            inputs: self.inputs,
            figures: self.figures,
            input_accumulators: self.input_accumulators,
            figure_accumulators: self.figure_accumulators,
            dispersion: self.dispersion,
            dispersion_accumulators: self.dispersion_accumulators,
            seed: self.seed,
            percentile_relative_accuracy: self.percentile_relative_accuracy,
        }
    }

    /// The whole run from the results of all its shards, in any order: every count and
    /// statistic exactly (bit for bit) the whole run's.
    ///
    /// # Errors
    /// No parts; parts of different runs (another seed, N, percentile accuracy or inputs),
    /// of different numbers of shards, the same shard twice or a shard missing; a part that
    /// does not hold its shard's number of samples.
    pub fn merge(parts: Vec<Self>) -> Result<Self, MergeError> {
        let Some(first) = parts.first() else {
            return Err(MergeError::NoParts);
        };
        for (i, p) in parts.iter().enumerate() {
            let differs = |what: &str, value: String, first: String| MergeError::Differs {
                part: i,
                what: what.into(),
                value,
                first,
            };
            if p.seed != first.seed {
                return Err(differs("seed", p.seed.to_string(), first.seed.to_string()));
            }
            if p.study_samples != first.study_samples {
                return Err(differs(
                    "samples",
                    p.study_samples.to_string(),
                    first.study_samples.to_string(),
                ));
            }
            if p.percentile_relative_accuracy.to_bits()
                != first.percentile_relative_accuracy.to_bits()
            {
                return Err(differs(
                    "percentile_relative_accuracy",
                    p.percentile_relative_accuracy.to_string(),
                    first.percentile_relative_accuracy.to_string(),
                ));
            }
            if p.columns != first.columns {
                return Err(differs(
                    "inputs",
                    format!("{:?}", p.columns),
                    format!("{:?}", first.columns),
                ));
            }
            if p.branches() != first.branches() {
                return Err(differs(
                    "branches",
                    format!("{:?}", p.branches()),
                    format!("{:?}", first.branches()),
                ));
            }
        }
        let shards: Vec<Shard> = parts.iter().map(|p| p.shard).collect();
        let order = shard::tile(&shards)?;
        for (i, p) in parts.iter().enumerate() {
            let expected = p.shard.range(p.study_samples);
            if p.samples != expected.len() {
                return Err(MergeError::Range {
                    part: i,
                    shard: p.shard,
                    expected,
                    found: p.samples,
                    unit: "samples",
                });
            }
        }
        let mut parts: Vec<Option<Self>> = parts.into_iter().map(Some).collect();
        let mut merged: Option<Self> = None;
        for k in order {
            let Some(p) = parts[k].take() else { continue };
            let Some(m) = merged.as_mut() else {
                merged = Some(p);
                continue;
            };
            m.samples += p.samples;
            m.succeeded += p.succeeded;
            m.failures += p.failures;
            m.invalid_inputs += p.invalid_inputs;
            m.no_lift_off += p.no_lift_off;
            m.no_separation += p.no_separation;
            if m.first_failure.is_none() {
                m.first_failure = p.first_failure;
            }
            for (acc, other) in m
                .input_accumulators
                .iter_mut()
                .chain(m.figure_accumulators.iter_mut())
                .zip(p.input_accumulators.iter().chain(&p.figure_accumulators))
            {
                acc.merge(other).map_err(|e| MergeError::Corrupt {
                    part: k,
                    field: e.field.clone(),
                    problem: e.to_string(),
                })?;
            }
            for (acc, other) in m
                .dispersion_accumulators
                .iter_mut()
                .zip(&p.dispersion_accumulators)
            {
                acc.merge(other).map_err(|e| MergeError::Corrupt {
                    part: k,
                    field: e.field.clone(),
                    problem: e.to_string(),
                })?;
            }
        }
        let mut m = merged.ok_or(MergeError::NoParts)?;
        m.shard = Shard::WHOLE;
        m.summarise();
        Ok(m)
    }
}

impl<E: Display> MonteCarloResult<E> {
    /// This result as plain data (failures as their messages), to write as JSON, say.
    pub fn partial(&self) -> MonteCarloPartial {
        MonteCarloPartial {
            shard: self.shard,
            study_samples: self.study_samples,
            samples: self.samples,
            seed: self.seed,
            percentile_relative_accuracy: self.percentile_relative_accuracy,
            succeeded: self.succeeded,
            failures: self.failures,
            invalid_inputs: self.invalid_inputs,
            no_lift_off: self.no_lift_off,
            no_separation: self.no_separation,
            first_failure: self.first_failure.as_ref().map(|(i, e)| FirstFailure {
                sample: *i,
                error: e.to_string(),
            }),
            columns: self.columns.clone(),
            inputs: self
                .input_accumulators
                .iter()
                .map(RunningStats::state)
                .collect(),
            figures: self
                .figure_accumulators
                .iter()
                .map(RunningStats::state)
                .collect(),
            dispersion: self
                .dispersion_accumulators
                .iter()
                .map(RunningDispersion::state)
                .collect(),
        }
    }
}

/// A [`MonteCarloResult`] as plain data: the counts, and every accumulator's
/// [`StatsState`], so that it can be written out, read back on another machine and merged
/// ([`MonteCarloPartial::into_result`], [`MonteCarloResult::merge`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MonteCarloPartial {
    /// Which block of the run's samples it holds, `K/N`.
    pub shard: Shard,
    /// The whole run's N.
    pub study_samples: usize,
    /// Samples it holds.
    pub samples: usize,
    /// The seed.
    pub seed: u64,
    /// The relative accuracy of the percentiles.
    pub percentile_relative_accuracy: f64,
    /// As [`MonteCarloResult::succeeded`].
    pub succeeded: usize,
    /// As [`MonteCarloResult::failures`].
    pub failures: usize,
    /// As [`MonteCarloResult::invalid_inputs`].
    pub invalid_inputs: usize,
    /// As [`MonteCarloResult::no_lift_off`].
    pub no_lift_off: usize,
    /// As [`MonteCarloResult::no_separation`].
    pub no_separation: usize,
    /// The first failure: its sample index and message.
    pub first_failure: Option<FirstFailure>,
    /// The paths drawn, in order.
    pub columns: Vec<String>,
    /// One accumulator per column.
    pub inputs: Vec<StatsState>,
    /// One accumulator per [`Figure`], in [`Figure::ALL`] order.
    pub figures: Vec<StatsState>,
    /// One landing accumulator per branch, as [`MonteCarloResult::dispersion`].
    pub dispersion: Vec<DispersionState>,
}

/// The first failed sample of a [`MonteCarloPartial`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FirstFailure {
    /// Its index.
    pub sample: usize,
    /// Why it failed.
    pub error: String,
}

impl MonteCarloPartial {
    /// The result this describes, checked; `part` names it in the errors.
    ///
    /// # Errors
    /// [`MergeError::Corrupt`] for counts or accumulators that no run gives (naming the
    /// key: `figures.apogee_m.sum`, `succeeded`, ...), [`MergeError::Range`] for a sample
    /// count that is not its shard's.
    pub fn into_result(self, part: usize) -> Result<MonteCarloResult<String>, MergeError> {
        let corrupt = |field: String, problem: String| MergeError::Corrupt {
            part,
            field,
            problem,
        };
        let expected = self.shard.range(self.study_samples);
        if self.study_samples == 0 {
            return Err(corrupt(
                "study_samples".into(),
                "a run has at least 1 sample".into(),
            ));
        }
        if self.samples != expected.len() {
            return Err(MergeError::Range {
                part,
                shard: self.shard,
                expected,
                found: self.samples,
                unit: "samples",
            });
        }
        let counts_ok = self.succeeded.checked_add(self.failures) == Some(self.samples)
            && self.invalid_inputs <= self.failures
            && self.no_lift_off <= self.succeeded
            && self.no_separation <= self.succeeded;
        if !counts_ok {
            return Err(corrupt(
                "succeeded".into(),
                format!(
                    "{} succeeded and {} failed ({} with invalid inputs; {} never lifted off, {} \
                     never separated) cannot be {} samples",
                    self.succeeded,
                    self.failures,
                    self.invalid_inputs,
                    self.no_lift_off,
                    self.no_separation,
                    self.samples
                ),
            ));
        }
        let first_ok = match &self.first_failure {
            None => self.failures == 0,
            Some(f) => self.failures > 0 && expected.contains(&f.sample),
        };
        if !first_ok {
            return Err(corrupt(
                "first_failure".into(),
                format!(
                    "a first failure within samples {}..{} is given exactly when some failed ({})",
                    expected.start, expected.end, self.failures
                ),
            ));
        }
        if self.inputs.len() != self.columns.len() || self.figures.len() != Figure::ALL.len() {
            return Err(corrupt(
                "inputs".into(),
                format!(
                    "{} input accumulators for {} columns and {} figure accumulators for {}",
                    self.inputs.len(),
                    self.columns.len(),
                    self.figures.len(),
                    Figure::ALL.len()
                ),
            ));
        }
        let alpha = self.percentile_relative_accuracy;
        let read = |group: &str, name: &str, state: &StatsState, most: usize| {
            let acc = RunningStats::from_state(alpha, state)
                .map_err(|(k, m)| corrupt(format!("{group}.{name}.{k}"), m))?;
            if acc.count() > most as u64 {
                return Err(corrupt(
                    format!("{group}.{name}.count"),
                    format!("{} values from at most {most} samples", acc.count()),
                ));
            }
            Ok(acc)
        };
        let input_accumulators = self
            .inputs
            .iter()
            .zip(&self.columns)
            .map(|(st, name)| read("inputs", name, st, self.samples))
            .collect::<Result<Vec<_>, _>>()?;
        let figure_accumulators = self
            .figures
            .iter()
            .zip(Figure::ALL)
            .map(|(st, f)| read("figures", f.name(), st, self.succeeded))
            .collect::<Result<Vec<_>, _>>()?;
        if self.dispersion.first().is_none_or(|d| d.branch != "main") {
            return Err(corrupt(
                "dispersion".into(),
                "the landings of every branch, `main` first".into(),
            ));
        }
        let dispersion_accumulators = self
            .dispersion
            .iter()
            .map(|st| {
                let at = |k: &str| format!("dispersion.{}.{k}", st.branch);
                if st.flights > self.succeeded as u64 {
                    return Err(corrupt(
                        at("flights"),
                        format!(
                            "{} flights of the body, but {} samples succeeded",
                            st.flights, self.succeeded
                        ),
                    ));
                }
                RunningDispersion::from_state(st).map_err(|(k, m)| corrupt(at(&k), m))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut r = MonteCarloResult {
            samples: self.samples,
            shard: self.shard,
            study_samples: self.study_samples,
            succeeded: self.succeeded,
            failures: self.failures,
            invalid_inputs: self.invalid_inputs,
            first_failure: self.first_failure.map(|f| (f.sample, f.error)),
            no_lift_off: self.no_lift_off,
            no_separation: self.no_separation,
            columns: self.columns,
            inputs: Vec::new(),
            figures: Vec::new(),
            input_accumulators,
            figure_accumulators,
            dispersion: Vec::new(),
            dispersion_accumulators,
            seed: self.seed,
            percentile_relative_accuracy: alpha,
        };
        r.summarise();
        Ok(r)
    }

    /// Reads every part ([`MonteCarloPartial::into_result`]) and merges them
    /// ([`MonteCarloResult::merge`]).
    ///
    /// # Errors
    /// As those two.
    pub fn merge(parts: Vec<Self>) -> Result<MonteCarloResult<String>, MergeError> {
        let results = parts
            .into_iter()
            .enumerate()
            .map(|(i, p)| p.into_result(i))
            .collect::<Result<Vec<_>, _>>()?;
        MonteCarloResult::merge(results)
    }
}

/// A sink for samples: called once per sample in index order; `Break` stops the run.
pub type Sink<'a> = &'a mut dyn FnMut(&Draw) -> ControlFlow<()>;

/// Runs `settings.samples` flights from `base` with `uncertain` inputs drawn afresh for
/// each, summary only.
///
/// `progress(done, total)` is called on the calling thread after each chunk, with `done`
/// rising to `total` (the shard's samples). `sink`, if given, receives every sample in
/// index order.
///
/// # Errors
/// [`StudyError::Invalid`] for no samples, a chunk size of 0, an invalid distribution,
/// variable or percentile accuracy; [`StudyError::Stopped`] when the sink breaks.
/// Failed samples are not errors: they are counted.
pub fn monte_carlo(
    base: &Scenario,
    uncertain: &[Uncertain],
    settings: &MonteCarloSettings,
    progress: &Progress<'_>,
    mut sink: Option<Sink<'_>>,
) -> Result<MonteCarloResult, StudyError> {
    if settings.samples == 0 {
        return Err(ValidationError::new("monte_carlo.samples", 0.0, "at least 1").into());
    }
    if settings.chunk_size == 0 {
        return Err(ValidationError::new("monte_carlo.chunk_size", 0.0, "at least 1").into());
    }
    let uncertain: Vec<Uncertain> = uncertain
        .iter()
        .map(|u| {
            let label = |e: ValidationError| e.within(&format!("monte_carlo.{}", u.variable));
            Ok(Uncertain {
                variable: u.variable.validated()?,
                distribution: u.distribution.validated().map_err(label)?,
            })
        })
        .collect::<Result<_, ValidationError>>()?;
    // Resolved once: the paths every sample sets (its columns) and the distributions'
    // per-draw constants. Each rayon job then sets them on its own scratch copy of `base`
    // in place: no clone of the rocket and no allocation per sample.
    let paths: Vec<ParamPath> = uncertain.iter().flat_map(|u| u.variable.paths()).collect();
    let columns: Vec<String> = paths.iter().map(ToString::to_string).collect();
    let plan = Plan {
        draws: uncertain
            .iter()
            .map(|u| (u.variable, u.distribution.sampler()))
            .collect(),
        setter: Setter::new(base, paths),
        key: seed_key(settings.seed),
    };
    let alpha = settings.percentile_relative_accuracy;
    let mut inputs = vec![RunningStats::new(alpha)?; columns.len()];
    let mut figures = vec![RunningStats::new(alpha)?; Figure::ALL.len()];
    let branches = branch_names(base.rocket.stages().len());
    let mut landed: Vec<RunningDispersion> = branches.iter().map(RunningDispersion::new).collect();

    let range = settings.shard.range(settings.samples);
    let mut result = MonteCarloResult {
        samples: range.len(),
        shard: settings.shard,
        study_samples: settings.samples,
        succeeded: 0,
        failures: 0,
        invalid_inputs: 0,
        first_failure: None,
        no_lift_off: 0,
        no_separation: 0,
        columns,
        inputs: Vec::new(),
        figures: Vec::new(),
        input_accumulators: Vec::new(),
        figure_accumulators: Vec::new(),
        dispersion: Vec::new(),
        dispersion_accumulators: Vec::new(),
        seed: settings.seed,
        percentile_relative_accuracy: alpha,
    };

    // One chunk's input values, row-major (a row of at least one slot, so that the
    // parallel split works for no inputs too), reused from chunk to chunk.
    let width = result.columns.len();
    let stride = width.max(1);
    let mut values: Vec<f64> = Vec::new();
    // One chunk's landings, one per branch a sample, likewise.
    let nb = branches.len();
    let mut landings: Vec<Landing> = Vec::new();
    // The sample handed to the sink, its `values` and `landings` reused.
    let mut handed: Vec<f64> = Vec::with_capacity(width);
    let mut handed_landings: Vec<Landing> = Vec::with_capacity(nb);
    let mut start = range.start;
    while start < range.end {
        let end = range.end.min(start.saturating_add(settings.chunk_size));
        values.clear();
        values.resize((end - start) * stride, 0.0);
        landings.clear();
        landings.resize((end - start) * nb, Landing::Absent);
        let outcomes: Vec<Outcome> = values
            .par_chunks_mut(stride)
            .zip(landings.par_chunks_mut(nb))
            .enumerate()
            .map_init(
                || base.clone(),
                |scratch, (j, (row, land))| {
                    plan.run(base, scratch, start + j, &mut row[..width], &branches, land)
                },
            )
            .collect();
        for (((j, outcome), row), land) in outcomes
            .into_iter()
            .enumerate()
            .zip(values.chunks(stride))
            .zip(landings.chunks(nb))
        {
            let index = start + j;
            let row = &row[..width];
            for (acc, &v) in inputs.iter_mut().zip(row) {
                acc.push(v);
            }
            for (acc, &l) in landed.iter_mut().zip(land) {
                acc.record(l);
            }
            match &outcome {
                Ok(f) => {
                    result.succeeded += 1;
                    result.no_lift_off += usize::from(f.no_lift_off);
                    result.no_separation += usize::from(f.no_separation);
                    for (acc, figure) in figures.iter_mut().zip(Figure::ALL) {
                        if let Some(v) = f.get(figure) {
                            acc.push(v);
                        }
                    }
                }
                Err(e) => {
                    result.failures += 1;
                    if matches!(e, SimulationError::Invalid(_)) {
                        result.invalid_inputs += 1;
                    }
                    if result.first_failure.is_none() {
                        result.first_failure = Some((index, e.clone()));
                    }
                }
            }
            if let Some(sink) = sink.as_mut() {
                handed.clear();
                handed.extend_from_slice(row);
                handed_landings.clear();
                handed_landings.extend_from_slice(land);
                let sample = Draw {
                    index,
                    values: handed,
                    outcome,
                    landings: handed_landings,
                };
                let flow = sink(&sample);
                handed = sample.values;
                handed_landings = sample.landings;
                if flow.is_break() {
                    return Err(StudyError::Stopped { at_sample: index });
                }
            }
        }
        progress(end - range.start, range.len());
        start = end;
    }

    result.input_accumulators = inputs;
    result.figure_accumulators = figures;
    result.dispersion_accumulators = landed;
    result.summarise();
    Ok(result)
}

/// The ChaCha8 key for `seed`: its 8 little-endian bytes, then zeros.
fn seed_key(seed: u64) -> [u8; 32] {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    key
}

/// The uniform numbers of sample `index`: one per uncertain input, in order.
pub fn sample_uniforms(seed: u64, index: usize, count: usize) -> Vec<f64> {
    let mut rng = sample_rng(seed_key(seed), index);
    (0..count).map(|_| open_unit(rng.next_u64())).collect()
}

/// The random stream of sample `index` (module docs).
fn sample_rng(key: [u8; 32], index: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::from_seed(key);
    rng.set_stream(index as u64);
    rng
}

/// What a sample comes to.
type Outcome = Result<DrawFigures, SimulationError>;

/// What every sample shares, resolved once.
struct Plan {
    /// Per uncertain input, in order: what it sets and how it is drawn.
    draws: Vec<(Variable, Sampler)>,
    /// Sets the inputs' paths (the columns) on a scratch copy of the base.
    setter: Setter,
    key: [u8; 32],
}

impl Plan {
    /// Draws sample `index` into `row` (one value per column), sets it on `scratch` (a
    /// copy of `base` changed only by earlier samples) and flies it; writes how each of
    /// `branches` came down into `land` (left [`Landing::Absent`] where the flight has no
    /// such branch, or failed).
    fn run(
        &self,
        base: &Scenario,
        scratch: &mut Scenario,
        index: usize,
        row: &mut [f64],
        branches: &[String],
        land: &mut [Landing],
    ) -> Outcome {
        let mut rng = sample_rng(self.key, index);
        let mut column = 0;
        for (variable, sampler) in &self.draws {
            let x = sampler.quantile(open_unit(rng.next_u64()));
            variable.for_each_assignment(x, |_, v| {
                row[column] = v;
                column += 1;
            });
        }
        self.setter
            .apply(scratch, base, row)
            .map_err(SimulationError::from)?;
        let summary = scratch.simulate_summary()?;
        for b in &summary.branches {
            if let Some(k) = branches.iter().position(|n| *n == b.name) {
                land[k] = match (b.landed, b.landing_x_m, b.landing_y_m) {
                    (true, Some(x_m), Some(y_m)) => Landing::At { x_m, y_m },
                    _ => Landing::NotLanded,
                };
            }
        }
        Ok(DrawFigures::of(&summary))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::studies::no_progress;
    use crate::studies::params::ParamPath;

    fn p(s: &str) -> ParamPath {
        ParamPath::parse(s).unwrap()
    }

    #[test]
    fn draws_depend_on_seed_and_index_only() {
        let a = sample_uniforms(42, 7, 3);
        assert_eq!(a, sample_uniforms(42, 7, 3));
        assert_eq!(
            a[..2],
            sample_uniforms(42, 7, 2)[..],
            "a prefix of the stream"
        );
        assert_ne!(a, sample_uniforms(42, 8, 3));
        assert_ne!(a, sample_uniforms(43, 7, 3));
        assert!(a.iter().all(|&u| u > 0.0 && u < 1.0));
    }

    #[test]
    fn invalid_draws_are_counted_not_fatal_and_the_sink_sees_every_sample_in_order() {
        // Water ~ Normal(0.0001, 0.0002): about 31 % of draws are negative (Φ(−0.5)).
        let base = Scenario::table1();
        let unc = [Uncertain {
            variable: p("stage.2.water_volume").into(),
            distribution: Distribution::Normal {
                mean: 0.0001,
                sd: 0.0002,
            },
        }];
        let settings = MonteCarloSettings {
            samples: 40,
            seed: 1,
            chunk_size: 7,
            ..Default::default()
        };
        let mut seen = Vec::new();
        let mut sink = |s: &Draw| {
            seen.push((s.index, s.values[0], s.outcome.is_ok()));
            ControlFlow::Continue(())
        };
        let r = monte_carlo(&base, &unc, &settings, &no_progress, Some(&mut sink)).unwrap();
        assert_eq!(seen.len(), 40);
        assert!(seen.iter().enumerate().all(|(i, s)| s.0 == i));
        let negative = seen.iter().filter(|s| s.1 < 0.0).count();
        assert!(
            negative > 0 && r.invalid_inputs == negative,
            "{negative} vs {r:?}"
        );
        assert_eq!(r.failures + r.succeeded, 40);
        assert_eq!(r.inputs[0].count, 40);
        assert_eq!(
            r.figure(Figure::ApogeeM).unwrap().count as usize,
            r.succeeded
        );
        let (i, e) = r.first_failure.clone().unwrap();
        assert!(seen[i].1 < 0.0);
        assert!(matches!(e, SimulationError::Invalid(v) if v.field == "stage.2.water_volume"));

        let mut stop = |s: &Draw| {
            if s.index == 9 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        };
        assert_eq!(
            monte_carlo(&base, &unc, &settings, &no_progress, Some(&mut stop)),
            Err(StudyError::Stopped { at_sample: 9 })
        );
        let bad = MonteCarloSettings {
            samples: 0,
            ..settings
        };
        assert!(monte_carlo(&base, &unc, &bad, &no_progress, None).is_err());
    }
}
