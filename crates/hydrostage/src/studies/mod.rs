//! Studies: many flights of one rocket with some inputs changed.
//!
//! - [`params`]: any numeric input addressed by a path (`stage.1.water_volume`);
//! - [`scenario`]: a rocket, its environment and its settings, changed by path;
//! - [`variable`]: what one study coordinate sets (one path, or a constrained pair);
//! - [`mod@sweep`]: one parameter over a list or a range, two as a grid;
//! - [`mod@optimize`]: the best value of one or several bounded parameters (argmin);
//! - [`mod@fit`]: parameters calibrated by least squares to observed figures and thrust
//!   records, with their uncertainties and identifiability;
//! - [`thrust`]: the static test of one stage;
//! - [`montecarlo`] and [`distribution`]: uncertain inputs, reproducible from a seed;
//! - [`statistics`]: streaming moments and percentiles that merge exactly;
//! - [`dispersion`]: landing points' mean, covariance, ellipses and circular error
//!   probable, from exact sums that merge;
//! - [`shard`]: a sweep or a Monte Carlo cut into parts that run apart and merge exactly;
//! - [`valve_test`]: the paper's pressure-difference test of the check valve.
//!
//! Everything here is pure and deterministic: flights run in parallel on rayon's current
//! pool (install your own pool to choose the thread count), results come back in input
//! order and are bit-identical whatever the number of threads. Progress is reported
//! through a [`Progress`] callback; nothing is printed or written.

pub mod dispersion;
pub mod distribution;
mod exact;
pub mod figure;
pub mod fit;
pub mod montecarlo;
pub mod optimize;
pub mod params;
pub mod scenario;
pub mod shard;
pub mod statistics;
pub mod sweep;
pub mod thrust;
pub mod valve_test;
pub mod variable;

#[cfg(test)]
mod tests;

use std::fmt;

use crate::error::{SimulationError, ValidationError};

pub use dispersion::{
    branch_names, circular_error_probable, Dispersion, DispersionState, Ellipse, Landing,
    RunningDispersion,
};
pub use distribution::Distribution;
pub use figure::{Figure, Goal};
pub use fit::{
    fit, FigureResidual, Fit, FitData, FitSettings, FittedParameter, MeasuredCurve, ObservedFigure,
    RecordResidual, ThrustCompare, ThrustData, ThrustWeights,
};
pub use montecarlo::{
    monte_carlo, Draw, DrawFigures, FirstFailure, MonteCarloPartial, MonteCarloResult,
    MonteCarloSettings, Sink, Uncertain,
};
pub use optimize::{
    optimize, optimize_fn, Bounded, OptimizeSettings, Optimum, OptimumFlight, Trial,
};
pub use params::{
    EnvironmentField, LauncherField, ParachuteField, ParamError, ParamPath, Selector,
    SimulationField, StageField, WindField,
};
pub use scenario::Scenario;
pub use shard::{MergeError, Shard, ShardError};
pub use statistics::{QuantileSketch, RunningStats, Stats, StatsState};
pub use sweep::{
    sweep, sweep_shard, sweep_shard_with, sweep_with, Axis, Sweep, SweepResult, SweepRow,
};
pub use valve_test::{ValveTest, ValveTestResult};
pub use variable::{Constraint, Variable};

/// A progress callback: `(done, total)` units of work (flights, or evaluations for an
/// optimisation). It may be called from rayon's worker threads, hence `Sync`; see each
/// study for when it is called.
pub type Progress<'a> = dyn Fn(usize, usize) + Sync + 'a;

/// A progress callback that does nothing.
pub fn no_progress(_done: usize, _total: usize) {}

/// Why a study could not run (a single failed flight inside a study is not one of these:
/// sweeps keep it in its row, Monte Carlo counts it).
#[derive(Debug, Clone, PartialEq)]
pub enum StudyError {
    /// A parameter path that does not fit the rocket, or cannot be read.
    Param(ParamError),
    /// A study setting, a bound or a distribution outside its range.
    Invalid(ValidationError),
    /// An optimisation met a point at which the flight failed; the optimisation stops
    /// there (choose bounds inside which every design is valid).
    Evaluation {
        /// The variables' values at that point, SI, in the order given.
        values: Vec<f64>,
        /// Why the flight failed there, or why it has no value of the figure.
        error: PointError,
    },
    /// The optimiser itself failed (argmin's message: its error type is opaque).
    Optimizer(String),
    /// The sample sink asked to stop (the Monte Carlo returned early).
    Stopped {
        /// Index of the sample after which it stopped.
        at_sample: usize,
    },
}

impl fmt::Display for StudyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Param(e) => e.fmt(f),
            Self::Invalid(e) => e.fmt(f),
            Self::Evaluation { values, error } => {
                write!(f, "the flight failed at {values:?}: {error}")
            }
            Self::Optimizer(m) => write!(f, "the optimiser failed: {m}"),
            Self::Stopped { at_sample } => {
                write!(f, "stopped by the sample sink after sample {at_sample}")
            }
        }
    }
}

impl std::error::Error for StudyError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Param(e) => Some(e),
            Self::Invalid(e) => Some(e),
            Self::Evaluation { error, .. } => Some(error),
            Self::Optimizer(_) | Self::Stopped { .. } => None,
        }
    }
}

/// Why a study has no value at one point of its design space.
#[derive(Debug, Clone, PartialEq)]
pub enum PointError {
    /// The values there make an invalid rocket, environment or settings.
    Invalid(ValidationError),
    /// The flight there failed.
    Flight(SimulationError),
    /// The flight there has no value of the figure (it never separated).
    NoFigure(Figure),
    /// The objective there is not a finite number.
    NotFinite(f64),
    /// The caller interrupted the study before this point.
    Interrupted,
}

impl fmt::Display for PointError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Invalid(e) => e.fmt(f),
            Self::Flight(e) => e.fmt(f),
            Self::NoFigure(figure) => {
                write!(f, "the flight has no {} (no separation)", figure.name())
            }
            Self::NotFinite(v) => write!(f, "the objective is not finite ({v})"),
            Self::Interrupted => f.write_str("interrupted"),
        }
    }
}

impl std::error::Error for PointError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Invalid(e) => Some(e),
            Self::Flight(e) => Some(e),
            Self::NoFigure(_) | Self::NotFinite(_) | Self::Interrupted => None,
        }
    }
}

impl From<ParamError> for StudyError {
    fn from(e: ParamError) -> Self {
        Self::Param(e)
    }
}

impl From<ValidationError> for StudyError {
    fn from(e: ValidationError) -> Self {
        Self::Invalid(e)
    }
}
