//! `[environment]`: the air and water the rocket flies in, each key defaulting to the
//! library's [`Environment::default`]; and `[environment.wind]`, the wind (absent: calm),
//! each key defaulting to [`Wind::default`]'s, the profile's own key to the value below.

use hydrostage::physics::wind::WindProfile;
use hydrostage::{Environment, Wind};

use super::Resolver;
use crate::error::RocketFileError;
use crate::raw::{Field, RawEnvironment, RawWind};
use crate::units::Quantity;

/// The power law's exponent when `profile = "power"` gives none: 1/7, the classic figure
/// for open, level ground.
pub(crate) const DEFAULT_EXPONENT: f64 = 1.0 / 7.0;

/// The log law's roughness length when `profile = "log"` gives none, m: open, flat ground
/// with short grass (the "open" class of the Davenport roughness classification).
pub(crate) const DEFAULT_ROUGHNESS_LENGTH: f64 = 0.03;

/// Every profile, by its name in the file (the laws' parameters are placeholders that the
/// file's `exponent` and `roughness_length` replace).
const PROFILES: [WindProfile; 3] = [
    WindProfile::Uniform,
    WindProfile::Power { exponent: 0.0 },
    WindProfile::Log {
        roughness_length_m: 0.0,
    },
];

fn profile_named(name: &str) -> Option<WindProfile> {
    PROFILES.into_iter().find(|p| p.as_str() == name)
}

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
            wind: self.wind(raw.wind.as_ref())?,
        };
        env.validated().map_err(|e| self.rejected(e))
    }

    /// `[environment.wind]` (none: calm), checked with the environment by the library.
    fn wind(&mut self, raw: Option<&RawWind>) -> Result<Wind, RocketFileError> {
        let d = Wind::default();
        let Some(raw) = raw else { return Ok(d) };
        let key = |k: &str| format!("environment.wind.{k}");
        let speed = self
            .optional(&key("speed"), &raw.speed, Quantity::Speed)?
            .unwrap_or(d.speed);
        let direction = self
            .optional(&key("direction"), &raw.direction, Quantity::Angle)?
            .unwrap_or(d.direction);
        let reference_height = self
            .optional(
                &key("reference_height"),
                &raw.reference_height,
                Quantity::Length,
            )?
            .unwrap_or(d.reference_height);
        let profile = self
            .choice(
                &key("profile"),
                &raw.profile,
                &PROFILES,
                WindProfile::as_str,
                profile_named,
            )?
            .unwrap_or(d.profile);
        let exponent =
            self.for_profile("exponent", &raw.exponent, Quantity::Dimensionless, profile)?;
        let roughness = self.for_profile(
            "roughness_length",
            &raw.roughness_length,
            Quantity::Length,
            profile,
        )?;
        let profile = match profile {
            WindProfile::Uniform => WindProfile::Uniform,
            WindProfile::Power { .. } => WindProfile::Power {
                exponent: exponent.unwrap_or(DEFAULT_EXPONENT),
            },
            WindProfile::Log { .. } => WindProfile::Log {
                roughness_length_m: roughness.unwrap_or(DEFAULT_ROUGHNESS_LENGTH),
            },
        };
        Ok(Wind {
            speed,
            direction,
            reference_height,
            profile,
        })
    }

    /// `environment.wind.{name}`, the parameter of the profile that takes it (`exponent`:
    /// `power`, `roughness_length`: `log`): read when `profile` is that one, refused
    /// otherwise (it would be ignored).
    fn for_profile(
        &mut self,
        name: &str,
        field: &Field,
        kind: Quantity,
        profile: WindProfile,
    ) -> Result<Option<f64>, RocketFileError> {
        let key = format!("environment.wind.{name}");
        let owner = if name == "exponent" { "power" } else { "log" };
        match field {
            Some(v) if profile.as_str() != owner => Err(self.error(
                &key,
                Some(v.span()),
                format!(
                    "`{name}` is only for profile = \"{owner}\", and this wind's profile is \
                     \"{}\"; remove `{name}`, or set profile = \"{owner}\"",
                    profile.as_str()
                ),
            )),
            _ => self.optional(&key, field, kind),
        }
    }
}
