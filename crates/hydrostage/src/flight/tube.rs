//! The launch-tube phase's gas (`docs/models/launch-and-recovery.md`): while the rocket
//! slides up its tube, the first stage's gas and the launcher's are one gas that expands by
//! the model's gas law as the tube's end withdraws from the rocket, and pushes on the
//! tube's cross-section. No water leaves; the water moves with the rocket.

use crate::vehicle::{Environment, LaunchTube, Stage};

/// The gas of the launch-tube phase and what it leaves the first stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct TubeGas {
    /// The charge's absolute pressure, Pa.
    p0: f64,
    /// The gas volume at the start, `V_g0 − A_o L_t + V_L`, m³.
    v0: f64,
    /// The tube's outer cross-section A_o, m².
    pub(super) area: f64,
    /// How far the rocket slides, L_t, m.
    pub(super) length: f64,
    /// The gas law's exponent (the model's: k, or the polytropic n).
    exponent: f64,
    ambient: f64,
}

impl TubeGas {
    /// The gas of `tube` under the first stage `stage`, expanding with `exponent`.
    pub(super) fn new(tube: &LaunchTube, stage: &Stage, env: &Environment, exponent: f64) -> Self {
        Self {
            p0: stage.pressure(),
            v0: stage.air_volume() - tube.outer_area() * tube.length() + tube.gas_volume(),
            area: tube.outer_area(),
            length: tube.length(),
            exponent,
            ambient: env.ambient_pressure,
        }
    }

    /// The pressure after sliding `x` m up the tube, Pa: `P0 (V0 / (V0 + A_o x))^n`. Not
    /// clamped at the tube's ends: an adaptive step's trial stages past the exit see the
    /// smooth continuation, which keeps the step's error estimate and dense output (which
    /// locates the exit) true; the volume's floor only keeps any trial state finite.
    #[inline]
    pub(super) fn pressure(&self, x: f64) -> f64 {
        let volume = (self.v0 + self.area * x).max(1e-3 * self.v0);
        self.p0 * (self.v0 / volume).powf(self.exponent)
    }

    /// The force along the tube after sliding `x` m, N: `(P − P_a) A_o`.
    #[inline]
    pub(super) fn force(&self, x: f64) -> f64 {
        (self.pressure(x) - self.ambient) * self.area
    }

    /// The first stage as it fires after the tube: its gas at the pressure the tube left
    /// (`V_g0` at `P(L_t)`; the launcher's gas stays behind), in air whose gas
    /// temperature is the adiabat's `T0 (P/P0)^((n−1)/n)`.
    pub(super) fn fired(&self, stage: &Stage, env: &Environment) -> (Stage, Environment) {
        let p = self.pressure(self.length);
        let mut gas_env = *env;
        gas_env.temperature =
            env.temperature * (p / self.p0).powf((self.exponent - 1.0) / self.exponent);
        (stage.with_pressure_unchecked(p), gas_env)
    }
}
