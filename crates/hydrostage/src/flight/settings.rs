//! How a flight is run.

use serde::Serialize;

use crate::error::{check, ValidationError};

/// Which physics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Default)]
pub enum ModelKind {
    /// The paper's model, made exact by `shared/docs/paper-model.md`.
    #[default]
    ChangWeng,
}

impl ModelKind {
    /// The name used in rocket files and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::ChangWeng => "chang-weng",
        }
    }
}

/// Which integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Default)]
pub enum IntegratorKind {
    /// Explicit Euler at the fixed step `dt`, as the paper.
    #[default]
    Euler,
}

impl IntegratorKind {
    /// The name used in rocket files and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Euler => "euler",
        }
    }
}

/// Settings of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SimulationSettings {
    /// The physics.
    pub model: ModelKind,
    /// The integrator.
    pub integrator: IntegratorKind,
    /// Fixed step for Euler, s (the paper's 0.0005 s by default).
    pub dt: f64,
    /// No branch is flown past this time, s.
    pub t_max: f64,
    /// No run takes more integrator steps than this, over all branches.
    pub max_steps: u64,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        Self {
            model: ModelKind::ChangWeng,
            integrator: IntegratorKind::Euler,
            dt: 0.0005,
            t_max: 60.0,
            max_steps: 10_000_000,
        }
    }
}

impl SimulationSettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// `dt` must be in (0, 1] s, `t_max` finite and > 0 s, `max_steps` at least 1, and a
    /// fixed-step run must fit `t_max / dt` steps into `max_steps`.
    pub fn validated(self) -> Result<Self, ValidationError> {
        if !(self.dt.is_finite() && self.dt > 0.0 && self.dt <= 1.0) {
            return Err(ValidationError::new(
                "simulation.dt",
                self.dt,
                "a number > 0 and <= 1 s",
            ));
        }
        check::positive("simulation.t_max", self.t_max, "s")?;
        if self.max_steps == 0 {
            return Err(ValidationError::new(
                "simulation.max_steps",
                0.0,
                "at least 1",
            ));
        }
        let needed = (self.t_max / self.dt).ceil();
        if self.integrator == IntegratorKind::Euler && needed > self.max_steps as f64 {
            return Err(ValidationError::new(
                "simulation.dt",
                self.dt,
                format!(
                    "at least t_max / max_steps = {} s (t_max = {} s would need {needed} steps, \
                     more than max_steps = {}); raise max_steps or lower t_max",
                    self.t_max / self.max_steps as f64,
                    self.t_max,
                    self.max_steps
                ),
            ));
        }
        Ok(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_settings_name_their_field() {
        let ok = SimulationSettings::default();
        assert!(ok.validated().is_ok());
        let f = |s: SimulationSettings| s.validated().unwrap_err().field;
        assert_eq!(f(SimulationSettings { dt: 0.0, ..ok }), "simulation.dt");
        assert_eq!(f(SimulationSettings { dt: 2.0, ..ok }), "simulation.dt");
        assert_eq!(
            f(SimulationSettings { dt: f64::NAN, ..ok }),
            "simulation.dt"
        );
        assert_eq!(
            f(SimulationSettings { t_max: -1.0, ..ok }),
            "simulation.t_max"
        );
        assert_eq!(
            f(SimulationSettings { max_steps: 0, ..ok }),
            "simulation.max_steps"
        );
        assert_eq!(f(SimulationSettings { dt: 1e-7, ..ok }), "simulation.dt");
    }
}
