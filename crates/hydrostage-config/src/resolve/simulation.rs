//! `[simulation]`: how the flight is run (model, integrator, steps and tolerances), its
//! `[simulation.mends]` switches, and the check of the polytropic exponent against the
//! environment's heat capacity ratio.

use hydrostage::Mends;
use hydrostage::{Environment, IntegratorKind, ModelKind, SimulationSettings};
use toml::Spanned;

use super::{pretty, Resolver};
use crate::error::RocketFileError;
use crate::raw::{RawMends, RawSimulation, Scalar};
use crate::units::Quantity;

impl Resolver<'_> {
    pub(super) fn settings(
        &mut self,
        raw: Option<&RawSimulation>,
    ) -> Result<SimulationSettings, RocketFileError> {
        let d = SimulationSettings::default();
        let Some(raw) = raw else { return Ok(d) };
        let settings = SimulationSettings {
            model: self
                .choice(
                    "simulation.model",
                    &raw.model,
                    &ModelKind::ALL,
                    ModelKind::as_str,
                    ModelKind::from_name,
                )?
                .unwrap_or(d.model),
            integrator: self
                .choice(
                    "simulation.integrator",
                    &raw.integrator,
                    &IntegratorKind::ALL,
                    IntegratorKind::as_str,
                    IntegratorKind::from_name,
                )?
                .unwrap_or(d.integrator),
            dt: self
                .optional("simulation.dt", &raw.dt, Quantity::Time)?
                .unwrap_or(d.dt),
            t_max: self
                .optional("simulation.t_max", &raw.t_max, Quantity::Time)?
                .unwrap_or(d.t_max),
            max_steps: self
                .count("simulation.max_steps", &raw.max_steps)?
                .unwrap_or(d.max_steps),
            rtol: self
                .optional("simulation.rtol", &raw.rtol, Quantity::Dimensionless)?
                .or(d.rtol),
            atol: self
                .optional("simulation.atol", &raw.atol, Quantity::Dimensionless)?
                .or(d.atol),
            output_interval: self
                .optional(
                    "simulation.output_interval",
                    &raw.output_interval,
                    Quantity::Time,
                )?
                .or(d.output_interval),
            mends: self.mends(raw.mends.as_ref(), d.mends)?,
            polytropic_exponent: self
                .optional(
                    "simulation.polytropic_exponent",
                    &raw.polytropic_exponent,
                    Quantity::Dimensionless,
                )?
                .or(d.polytropic_exponent),
            quasi_steady_time: self
                .optional(
                    "simulation.quasi_steady_time",
                    &raw.quasi_steady_time,
                    Quantity::Time,
                )?
                .unwrap_or(d.quasi_steady_time),
            // Not a rocket-file key (yet): the library's default.
            analytic_coast: d.analytic_coast,
        };
        settings.validated().map_err(|e| self.rejected(e))
    }

    /// The polytropic exponent may not exceed k, checked here because the library checks
    /// it (it needs the environment) only when a flight starts.
    pub(super) fn polytropic_within_k(
        &self,
        raw: Option<&RawSimulation>,
        settings: &SimulationSettings,
        env: &Environment,
    ) -> Result<(), RocketFileError> {
        let k = env.heat_capacity_ratio;
        match settings.polytropic_exponent {
            Some(n) if n > k => Err(self.error(
                "simulation.polytropic_exponent",
                raw.and_then(|r| r.polytropic_exponent.as_ref())
                    .map(Spanned::span),
                format!(
                    "the value {} is out of range; expected a number from 1 (isothermal) to \
                     environment.heat_capacity_ratio = {} (adiabatic)",
                    pretty(n),
                    pretty(k)
                ),
            )),
            _ => Ok(()),
        }
    }

    /// `[simulation.mends]`: any subset of the switches named in [`Mends::NAMES`], each
    /// `true` or `false`; the others keep their value in `defaults`.
    fn mends(&self, raw: Option<&RawMends>, defaults: Mends) -> Result<Mends, RocketFileError> {
        let mut mends = defaults;
        let Some(RawMends(entries)) = raw else {
            return Ok(mends);
        };
        for (name, value) in entries {
            let key = format!("simulation.mends.{}", name.get_ref());
            let Some(switch) = mends.get_mut(name.get_ref()) else {
                let names = Mends::NAMES
                    .iter()
                    .map(|n| format!("`{n}`"))
                    .collect::<Vec<_>>()
                    .join(", ");
                return Err(self.error(
                    &key,
                    Some(name.span()),
                    format!(
                        "unknown switch `{}`; expected one of {names} (each true or false)",
                        name.get_ref()
                    ),
                ));
            };
            match value.get_ref() {
                Scalar::Bool(on) => *switch = *on,
                other => {
                    return Err(self.error(
                        &key,
                        Some(value.span()),
                        format!(
                            "got {}; expected true or false (without quotes)",
                            other.describe(self.src.syntax)
                        ),
                    ))
                }
            }
        }
        Ok(mends)
    }
}
