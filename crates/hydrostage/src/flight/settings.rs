//! How a flight is run.

use serde::Serialize;

use crate::error::{check, ValidationError};
pub use crate::models::refined::Mends;
use crate::vehicle::envelope;

/// Which physics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Default)]
pub enum ModelKind {
    /// The paper's model, made exact by `docs/models/chang-weng.md`.
    #[default]
    ChangWeng,
    /// The refined model of `docs/models/refined.md`.
    Refined,
}

impl ModelKind {
    /// Every model, in the order they are documented.
    pub const ALL: [Self; 2] = [Self::ChangWeng, Self::Refined];

    /// The name used in rocket files and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::ChangWeng => "chang-weng",
            Self::Refined => "refined",
        }
    }

    /// The model called `name`, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.as_str() == name)
    }
}

/// Which integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Default)]
pub enum IntegratorKind {
    /// Explicit Euler at the fixed step `dt`, as the paper.
    #[default]
    Euler,
    /// Dormand–Prince 5(4) with step-size control and exact event location.
    Dopri5,
}

impl IntegratorKind {
    /// Every integrator.
    pub const ALL: [Self; 2] = [Self::Euler, Self::Dopri5];

    /// The name used in rocket files and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Euler => "euler",
            Self::Dopri5 => "dopri5",
        }
    }

    /// The integrator called `name`, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.as_str() == name)
    }
}

/// The setting that bounds a flight's record ([`SimulationSettings::record_bound`]): the
/// one to change for a smaller record.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RecordDriver {
    /// Samples on the output grid: `t_max / output_interval` a branch.
    OutputInterval,
    /// Euler without a grid, a sample a step: `t_max / dt` a branch.
    Dt,
    /// A sample a step, and the steps reach `max_steps` (over all branches) first.
    MaxSteps,
    /// dopri5 without a grid, whose closed-form coasts sample every 0.01 s of `t_max` a
    /// branch, more than `max_steps`.
    TMax,
}

impl RecordDriver {
    /// The setting's dotted key, as a rocket file names it (`simulation.dt`).
    pub fn field(self) -> &'static str {
        match self {
            Self::OutputInterval => "simulation.output_interval",
            Self::Dt => "simulation.dt",
            Self::MaxSteps => "simulation.max_steps",
            Self::TMax => "simulation.t_max",
        }
    }
}

/// The most samples a flight's record can hold over all its branches, known before it
/// flies ([`SimulationSettings::record_bound`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecordBound {
    /// Samples, at most (event samples, a handful a branch, come on top).
    pub samples: f64,
    /// The setting that drives the bound.
    pub driver: RecordDriver,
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
    /// Relative tolerance of the adaptive integrator; `None`: the model's default
    /// ([`SimulationSettings::default_tolerance`]).
    pub rtol: Option<f64>,
    /// Absolute tolerance of the adaptive integrator, in units of each state component's
    /// scale (1 m, 1 m/s, the bottle volume, the water or gas mass at launch); `None`: the
    /// model's default ([`SimulationSettings::default_tolerance`]).
    pub atol: Option<f64>,
    /// Record samples on this fixed time grid, s, instead of at every step (and at every
    /// event); `None`: at every step.
    pub output_interval: Option<f64>,
    /// The refined model's switches.
    pub mends: Mends,
    /// Polytropic exponent n of the gas law in the refined model, 1 (isothermal) to k
    /// (adiabatic); `None`: k.
    pub polytropic_exponent: Option<f64>,
    /// In the refined model the outlet velocity is a state with relaxation time
    /// `B / ((1 − r²) u)`; below this time, s, it is taken at its quasi-steady value
    /// (the relaxation is then too fast to matter and too stiff to integrate).
    pub quasi_steady_time: f64,
    /// Fly each coast in closed form (`flight::ballistic`: exact apogee and landing, no
    /// steps) when the integrator is adaptive (`Dopri5`) and the model's coast is ballistic
    /// (both models' is); `false`: integrate it. Euler always steps its coast, as the paper
    /// does, so this changes nothing for Euler runs.
    pub analytic_coast: bool,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        Self {
            model: ModelKind::ChangWeng,
            integrator: IntegratorKind::Euler,
            dt: 0.0005,
            t_max: 60.0,
            max_steps: 10_000_000,
            rtol: None,
            atol: None,
            output_interval: None,
            mends: Mends::ALL_ON,
            polytropic_exponent: None,
            quasi_steady_time: Self::DEFAULT_QUASI_STEADY_TIME,
            analytic_coast: true,
        }
    }
}

impl SimulationSettings {
    /// The default relative and absolute tolerance of `model`: on the grid 1, 2, 3, 5, 7
    /// × 10^k, the loosest that keeps the apogee within 1 mm of the converged one (dopri5
    /// at 1e-12) on each of 135 rockets around Table 1 (`cargo run --release -p hydrostage
    /// --example tolerance_scan`) and with which tightening the tolerance 100-fold moves
    /// the Table 1 apogee by less than the tolerance (docs/models/refined.md's convergence
    /// check): 7e-6 for the paper's model; 3e-6 for the refined model, one step tighter
    /// than the rule gives, for margin (the README has the measured errors).
    pub fn default_tolerance(model: ModelKind) -> f64 {
        match model {
            ModelKind::ChangWeng => 7e-6,
            ModelKind::Refined => 3e-6,
        }
    }

    /// The relative and absolute tolerances in force: those set, or the model's default.
    pub fn tolerances(&self) -> (f64, f64) {
        let d = Self::default_tolerance(self.model);
        (self.rtol.unwrap_or(d), self.atol.unwrap_or(d))
    }

    /// The most samples a flight of a rocket of `stages` stages, flown with these
    /// settings, records over all its branches (at most one a stage), and the setting that
    /// drives that bound:
    /// - on an output grid, `t_max / output_interval` a branch and its first sample;
    /// - Euler without a grid, a sample a step: `t_max / dt` a branch, `max_steps` in all;
    /// - dopri5 without a grid, a sample a step (`max_steps` in all), and a closed-form
    ///   coast ([`analytic_coast`](Self::analytic_coast)) a sample every 0.01 s of `t_max`
    ///   a branch.
    ///
    /// Event samples (a handful a branch) come on top. Front ends hold flights to a record
    /// size with it before they fly, naming [`RecordBound::driver`]'s key.
    pub fn record_bound(&self, stages: usize) -> RecordBound {
        let branches = stages.max(1) as f64;
        let steps = self.max_steps as f64;
        let bound = |samples, driver| RecordBound { samples, driver };
        match (self.output_interval, self.integrator) {
            (Some(interval), _) => bound(
                branches * ((self.t_max / interval).ceil() + 1.0),
                RecordDriver::OutputInterval,
            ),
            (None, IntegratorKind::Euler) => {
                let per_step = branches * (self.t_max / self.dt).ceil();
                if per_step <= steps {
                    bound(per_step, RecordDriver::Dt)
                } else {
                    bound(steps, RecordDriver::MaxSteps)
                }
            }
            (None, IntegratorKind::Dopri5) => {
                let coast = if self.analytic_coast {
                    branches * (self.t_max / crate::flight::coast::SAMPLE_SPACING).ceil()
                } else {
                    0.0
                };
                let driver = if coast > steps {
                    RecordDriver::TMax
                } else {
                    RecordDriver::MaxSteps
                };
                bound(steps + coast, driver)
            }
        }
    }

    /// Default quasi-steady threshold, s: below the relaxation times of a real neck (the
    /// default `neck_length` keeps Table 1's outflow above it throughout, so it is resolved
    /// unsteady), and where a sharp-edged orifice (`neck_length = 0`) switches, its
    /// quasi-steady form costs Table 1's apogee 3 mm against the fully unsteady flight.
    pub const DEFAULT_QUASI_STEADY_TIME: f64 = 3e-4;

    /// Checks the settings.
    ///
    /// # Errors
    /// `dt` must be in (0, 1] s, `t_max` finite and > 0 s, `max_steps` at least 1, and a
    /// fixed-step run must fit `t_max / dt` steps into `max_steps`; tolerances in
    /// [1e-14, 1e-2]; `output_interval` > 0; `polytropic_exponent` from 1 to 5/3;
    /// `quasi_steady_time` >= 0.
    pub fn validated(self) -> Result<Self, ValidationError> {
        if !(self.dt.is_finite() && self.dt > 0.0 && self.dt <= envelope::MAX_DT) {
            return Err(ValidationError::new(
                "simulation.dt",
                self.dt,
                format!(
                    "a number > 0 and <= {} s: a water rocket's water phase lasts from a few \
                     hundredths of a second, and a coarser step cannot resolve it (the \
                     paper's step is 0.0005 s)",
                    envelope::MAX_DT
                ),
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
        // Euler stops within a millionth of a step of t_max (its END_SLACK): a dt of
        // exactly t_max / max_steps fits.
        let needed = (self.t_max / self.dt - 1e-6).ceil();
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
        let (rtol, atol) = self.tolerances();
        for (field, v) in [("simulation.rtol", rtol), ("simulation.atol", atol)] {
            if !(v.is_finite() && (1e-14..=1e-2).contains(&v)) {
                return Err(ValidationError::new(
                    field,
                    v,
                    "a number from 1e-14 to 1e-2",
                ));
            }
        }
        if let Some(dt) = self.output_interval {
            check::positive("simulation.output_interval", dt, "s")?;
        }
        if let Some(n) = self.polytropic_exponent {
            if !(n.is_finite() && (1.0..=5.0 / 3.0).contains(&n)) {
                return Err(ValidationError::new(
                    "simulation.polytropic_exponent",
                    n,
                    "a number from 1 (isothermal) to 5/3; at most the heat-capacity ratio k",
                ));
            }
        }
        check::non_negative("simulation.quasi_steady_time", self.quasi_steady_time, "s")?;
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
        assert_eq!(
            f(SimulationSettings {
                rtol: Some(0.0),
                ..ok
            }),
            "simulation.rtol"
        );
        assert_eq!(
            f(SimulationSettings {
                atol: Some(0.1),
                ..ok
            }),
            "simulation.atol"
        );
        assert_eq!(
            f(SimulationSettings {
                output_interval: Some(0.0),
                ..ok
            }),
            "simulation.output_interval"
        );
        assert_eq!(
            f(SimulationSettings {
                polytropic_exponent: Some(0.9),
                ..ok
            }),
            "simulation.polytropic_exponent"
        );
        assert_eq!(
            f(SimulationSettings {
                quasi_steady_time: -1.0,
                ..ok
            }),
            "simulation.quasi_steady_time"
        );
        // An adaptive run does not need t_max / dt steps.
        let adaptive = SimulationSettings {
            integrator: IntegratorKind::Dopri5,
            dt: 1e-7,
            ..ok
        };
        assert!(adaptive.validated().is_ok());
    }

    #[test]
    fn record_bounds_name_the_setting_that_drives_them() {
        let euler = SimulationSettings::default();
        // Euler: 60 s / 0.5 ms = 120 000 steps a branch.
        let b = euler.record_bound(2);
        assert_eq!((b.samples, b.driver), (240_000.0, RecordDriver::Dt));
        let few_steps = SimulationSettings {
            max_steps: 150_000,
            ..euler
        };
        let b = few_steps.record_bound(2);
        assert_eq!((b.samples, b.driver), (150_000.0, RecordDriver::MaxSteps));
        // A grid: every branch samples t = 0 and then every interval up to t_max.
        let grid = SimulationSettings {
            output_interval: Some(0.25),
            ..euler
        };
        let b = grid.record_bound(3);
        assert_eq!(
            (b.samples, b.driver),
            (3.0 * 241.0, RecordDriver::OutputInterval)
        );
        // dopri5: its steps, and the closed-form coasts' samples every 0.01 s a branch.
        let dopri5 = SimulationSettings {
            integrator: IntegratorKind::Dopri5,
            max_steps: 1_000,
            ..euler
        };
        let b = dopri5.record_bound(2);
        assert_eq!(
            (b.samples, b.driver),
            (1_000.0 + 12_000.0, RecordDriver::TMax)
        );
        let b = SimulationSettings {
            max_steps: 1_000_000,
            ..dopri5
        }
        .record_bound(2);
        assert_eq!((b.samples, b.driver), (1_012_000.0, RecordDriver::MaxSteps));
        let b = SimulationSettings {
            analytic_coast: false,
            ..dopri5
        }
        .record_bound(0);
        assert_eq!((b.samples, b.driver), (1_000.0, RecordDriver::MaxSteps));
        assert_eq!(RecordDriver::TMax.field(), "simulation.t_max");
    }

    #[test]
    fn names_round_trip() {
        for m in ModelKind::ALL {
            assert_eq!(ModelKind::from_name(m.as_str()), Some(m));
        }
        for i in IntegratorKind::ALL {
            assert_eq!(IntegratorKind::from_name(i.as_str()), Some(i));
        }
        let mut mends = Mends::ALL_ON;
        for name in Mends::NAMES {
            *mends.get_mut(name).unwrap() = false;
            assert_eq!(mends.get(name), Some(false));
        }
        assert_eq!(mends.get("wings"), None);
    }
}
