//! Measured thrust records and what is read from any thrust curve: a validated
//! [`ThrustRecord`] (times and thrust in SI, with what its source says of the test), its
//! [`process`]ing with settings a user sets and sees ([`Processing`]: the zero from a quiet
//! stretch, the start by a threshold, a baseline, a moving average, the inverse of a
//! first-order high-pass signal chain), and the [`ThrustMetrics`] of a curve (impulse, burn
//! time, peaks, mean) with the [`compare`]son of two curves aligned at their starts.
//!
//! Pure: the readers of files live in `hydrostage-config`. Every value is SI (s, N, N·s,
//! Pa, kg); the curves are piecewise linear between their samples, and every integral is
//! the exact integral of that interpolant (the trapezoid rule).

mod curve;
mod high_pass;
mod metrics;
mod processing;
mod record;

#[cfg(test)]
mod tests;

pub(crate) use curve::{cumulative, integral_to, value_at};
pub use high_pass::{fit_recovery, undo_high_pass, RecoveryFit, FIT_DOWN_TO};
pub use metrics::{compare, compare_between, Comparison, ThrustMetrics, PEAK_WINDOW_S};
pub use processing::{
    process, Baseline, BaselineUsed, HighPass, HighPassUsed, Processed, Processing, Zero,
};
pub use record::{ThrustRecord, MIN_SAMPLES};
