//! `[environment]`: the air and water the rocket flies in, each key defaulting to the
//! library's [`Environment::default`].

use hydrostage::Environment;

use super::Resolver;
use crate::error::RocketFileError;
use crate::raw::RawEnvironment;
use crate::units::Quantity;

impl Resolver<'_> {
    pub(super) fn environment(
        &mut self,
        raw: Option<&RawEnvironment>,
    ) -> Result<Environment, RocketFileError> {
        let d = Environment::default();
        let Some(raw) = raw else { return Ok(d) };
        let env = Environment {
            ambient_pressure: self
                .optional(
                    "environment.ambient_pressure",
                    &raw.ambient_pressure,
                    Quantity::Pressure,
                )?
                .unwrap_or(d.ambient_pressure),
            air_density: self
                .optional(
                    "environment.air_density",
                    &raw.air_density,
                    Quantity::Density,
                )?
                .unwrap_or(d.air_density),
            water_density: self
                .optional(
                    "environment.water_density",
                    &raw.water_density,
                    Quantity::Density,
                )?
                .unwrap_or(d.water_density),
            gravity: self
                .optional("environment.gravity", &raw.gravity, Quantity::Acceleration)?
                .unwrap_or(d.gravity),
            temperature: self
                .optional(
                    "environment.temperature",
                    &raw.temperature,
                    Quantity::Temperature,
                )?
                .unwrap_or(d.temperature),
            heat_capacity_ratio: self
                .optional(
                    "environment.heat_capacity_ratio",
                    &raw.heat_capacity_ratio,
                    Quantity::Dimensionless,
                )?
                .unwrap_or(d.heat_capacity_ratio),
            gas_constant: self
                .optional(
                    "environment.gas_constant",
                    &raw.gas_constant,
                    Quantity::GasConstant,
                )?
                .unwrap_or(d.gas_constant),
            wind: d.wind,
        };
        env.validated().map_err(|e| self.rejected(e))
    }
}
