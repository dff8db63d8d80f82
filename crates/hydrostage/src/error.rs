//! Errors: bad input is a [`ValidationError`] that names the field, the value and what is
//! allowed; a run that cannot finish within its bounds is a [`SimulationError`].

use std::fmt;

/// A physically meaningless input value.
///
/// `field` is a dotted path such as `stage.1.nozzle_area` (stages numbered from 1 at the
/// bottom, as in the paper), `value` the offending value in SI units, `allowed` a
/// human-readable description of the accepted range.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidationError {
    /// Where the value sits, e.g. `stage.2.water_volume`.
    pub field: String,
    /// The value that was given, in SI units.
    pub value: f64,
    /// What would have been accepted, e.g. `> 0 m² and < inner_area (0.00567 m²)`.
    pub allowed: String,
}

impl ValidationError {
    /// A new error for `field` with `value`, where `allowed` says what is accepted.
    pub fn new(field: impl Into<String>, value: f64, allowed: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            value,
            allowed: allowed.into(),
        }
    }

    /// The same error with `prefix.` put in front of the field path.
    #[must_use]
    pub fn within(mut self, prefix: &str) -> Self {
        self.field = format!("{prefix}.{}", self.field);
        self
    }
}

impl fmt::Display for ValidationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} = {} is not allowed: expected {}",
            self.field, self.value, self.allowed
        )
    }
}

impl std::error::Error for ValidationError {}

/// Why a simulation could not produce a result.
#[derive(Debug, Clone, PartialEq)]
pub enum SimulationError {
    /// The rocket, environment or settings are invalid.
    Invalid(ValidationError),
    /// The run needed more integrator steps than `max_steps` allows.
    StepLimit {
        /// The limit that was reached.
        max_steps: u64,
        /// Simulated time reached when the limit was hit, s.
        time_s: f64,
    },
    /// The state stopped being finite (a model or integrator failure, never expected).
    NonFinite {
        /// Simulated time at which it happened, s.
        time_s: f64,
    },
    /// The fixed step is unstable for this flight: drag changed the velocity on a time
    /// scale shorter than half of `simulation.dt`, where Euler's steps overshoot and grow
    /// instead of settling.
    UnstableStep {
        /// The step, s.
        dt: f64,
        /// Simulated time at which the step first became unstable, s.
        time_s: f64,
        /// The drag's time scale there, `M / (dD/dV)`, s: a stable step is under twice it.
        time_scale_s: f64,
    },
    /// The fixed step is too coarse for a firing phase: the state went non-finite within
    /// the phase's first few steps (a tank emptied past zero in one step).
    CoarseStep {
        /// The step, s.
        dt: f64,
        /// Simulated time at which the state went non-finite, s.
        time_s: f64,
        /// The firing stage, numbered from 1.
        stage: usize,
        /// Its phase (`"water"`, `"air"`).
        phase: &'static str,
        /// Steps the phase had taken.
        steps: u64,
    },
    /// The adaptive integrator's step shrank to nothing (a model with a singularity, or
    /// tolerances too tight for double precision).
    StepSizeUnderflow {
        /// Simulated time at which it happened, s.
        time_s: f64,
    },
}

impl fmt::Display for SimulationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Invalid(e) => e.fmt(f),
            Self::StepLimit { max_steps, time_s } => write!(
                f,
                "the flight needed more than max_steps = {max_steps} integrator steps \
                 (stopped at t = {time_s:.4} s); raise simulation.max_steps or use a larger dt"
            ),
            Self::StepSizeUnderflow { time_s } => write!(
                f,
                "the adaptive integrator's step shrank to nothing at t = {time_s:.6} s; loosen \
                 simulation.rtol / atol, or report the rocket file"
            ),
            Self::UnstableStep {
                dt,
                time_s,
                time_scale_s,
            } => write!(
                f,
                "simulation.dt = {dt} s is unstable for this flight: at t = {time_s:.4} s drag \
                 changes the velocity on a time scale of {time_scale_s:.3e} s, and a fixed step \
                 longer than twice that overshoots and grows; lower simulation.dt below \
                 {:.3e} s or use the dopri5 integrator",
                time_scale_s
            ),
            Self::CoarseStep {
                dt,
                time_s,
                stage,
                phase,
                steps,
            } => write!(
                f,
                "simulation.dt = {dt} s is too coarse for this flight: stage {stage}'s {phase} \
                 phase went past its end within {steps} step(s) and the state became \
                 non-finite at t = {time_s:.4} s; lower simulation.dt or use the dopri5 \
                 integrator"
            ),
            Self::NonFinite { time_s } => write!(
                f,
                "the state became non-finite at t = {time_s:.6} s; this is a bug, please report it \
                 with the rocket file"
            ),
        }
    }
}

impl std::error::Error for SimulationError {}

impl From<ValidationError> for SimulationError {
    fn from(e: ValidationError) -> Self {
        Self::Invalid(e)
    }
}

/// Checks shared by the validating constructors.
pub(crate) mod check {
    use super::ValidationError;

    /// `value` must be finite and strictly positive.
    pub fn positive(field: &str, value: f64, unit: &str) -> Result<f64, ValidationError> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(ValidationError::new(
                field,
                value,
                format!("a finite number > 0 {unit}"),
            ))
        }
    }

    /// `value` must be finite and at least zero.
    pub fn non_negative(field: &str, value: f64, unit: &str) -> Result<f64, ValidationError> {
        if value.is_finite() && value >= 0.0 {
            Ok(value)
        } else {
            Err(ValidationError::new(
                field,
                value,
                format!("a finite number >= 0 {unit}"),
            ))
        }
    }
}
