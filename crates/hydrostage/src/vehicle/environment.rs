use serde::Serialize;

use super::envelope;
use crate::error::ValidationError;
use crate::physics::wind::WindProfile;

/// The wind: the air's motion over the ground, the same direction at every height, its
/// speed growing with height by a profile. All SI. The default is calm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Wind {
    /// Speed at the reference height, m/s (0: calm).
    pub speed: f64,
    /// Where it blows from, rad clockwise from north (as weather reports give it).
    pub direction: f64,
    /// The height above the ground at which `speed` holds, m.
    pub reference_height: f64,
    /// How the speed varies with height.
    pub profile: WindProfile,
}

impl Default for Wind {
    /// Calm, with a uniform profile given at 10 m (the weather stations' height).
    fn default() -> Self {
        Self {
            speed: 0.0,
            direction: 0.0,
            reference_height: 10.0,
            profile: WindProfile::Uniform,
        }
    }
}

impl Wind {
    /// Whether no air moves.
    pub fn is_calm(&self) -> bool {
        self.speed == 0.0
    }

    /// Checks every field (their names under `environment.wind`).
    ///
    /// # Errors
    /// Speed, reference height, exponent and roughness length outside their envelope
    /// ranges; a direction that is not finite; a roughness length not below the reference
    /// height.
    pub fn validated(self) -> Result<Self, ValidationError> {
        let within = |e: ValidationError| e.within("environment.wind");
        envelope::WIND_SPEED
            .check("speed", self.speed)
            .map_err(within)?;
        if !self.direction.is_finite() {
            return Err(ValidationError::new(
                "environment.wind.direction",
                self.direction,
                "a finite angle, degrees clockwise from north the wind blows from",
            ));
        }
        envelope::WIND_REFERENCE_HEIGHT
            .check("reference_height", self.reference_height)
            .map_err(within)?;
        match self.profile {
            WindProfile::Uniform => {}
            WindProfile::Power { exponent } => {
                envelope::WIND_EXPONENT
                    .check("exponent", exponent)
                    .map_err(within)?;
            }
            WindProfile::Log { roughness_length_m } => {
                envelope::ROUGHNESS_LENGTH
                    .check("roughness_length", roughness_length_m)
                    .map_err(within)?;
                if roughness_length_m >= self.reference_height {
                    return Err(ValidationError::new(
                        "environment.wind.roughness_length",
                        roughness_length_m,
                        format!(
                            "less than the reference height ({} m): the log law is 0 at \
                             the roughness length and grows above it",
                            self.reference_height
                        ),
                    ));
                }
            }
        }
        Ok(self)
    }
}

/// The air and water the rocket flies with. All SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Environment {
    /// Ambient (outlet) pressure P_e, Pa.
    pub ambient_pressure: f64,
    /// Ambient air density ρ_air, kg/m³.
    pub air_density: f64,
    /// Water density ρ, kg/m³.
    pub water_density: f64,
    /// Gravitational acceleration g, m/s².
    pub gravity: f64,
    /// Launch temperature, K.
    pub temperature: f64,
    /// Ratio of specific heats k of the air in the bottles (dimensionless).
    pub heat_capacity_ratio: f64,
    /// Specific gas constant R of the air in the bottles, J/(kg K). Used by the refined
    /// model (the gas mass and the nozzle flow).
    pub gas_constant: f64,
    /// The wind (calm by default).
    pub wind: Wind,
}

impl Default for Environment {
    /// The paper's conditions: 101 325 Pa, 1.1839 kg/m³, 997 kg/m³, 25 °C; with
    /// g = 9.81 m/s² and k = 1.4, which are our choices (the paper gives neither), and
    /// R = 287.05 J/(kg K) for dry air.
    fn default() -> Self {
        Self {
            ambient_pressure: 101_325.0,
            air_density: 1.1839,
            water_density: 997.0,
            gravity: 9.81,
            temperature: 298.15,
            heat_capacity_ratio: 1.4,
            gas_constant: 287.05,
            wind: Wind::default(),
        }
    }
}

impl Environment {
    /// The speed of sound in the ambient air, m/s: `√(k P / ρ)` for an ideal gas at the
    /// environment's own pressure and density (k of the bottles' gas, 1.4 for air).
    pub fn speed_of_sound(&self) -> f64 {
        (self.heat_capacity_ratio * self.ambient_pressure / self.air_density).sqrt()
    }

    /// Checks every field.
    ///
    /// # Errors
    /// Pressure, densities, gravity, temperature and gas constant must lie in their ranges
    /// of the validity envelope ([`crate::envelope`]); k must be greater than 1 and at most
    /// 5/3 (a monatomic gas).
    pub fn validated(self) -> Result<Self, ValidationError> {
        let within = |e: ValidationError| e.within("environment");
        envelope::AMBIENT_PRESSURE
            .check("ambient_pressure", self.ambient_pressure)
            .map_err(within)?;
        envelope::AIR_DENSITY
            .check("air_density", self.air_density)
            .map_err(within)?;
        envelope::WATER_DENSITY
            .check("water_density", self.water_density)
            .map_err(within)?;
        envelope::GRAVITY
            .check("gravity", self.gravity)
            .map_err(within)?;
        envelope::TEMPERATURE
            .check("temperature", self.temperature)
            .map_err(within)?;
        envelope::GAS_CONSTANT
            .check("gas_constant", self.gas_constant)
            .map_err(within)?;
        self.wind.validated()?;
        let k = self.heat_capacity_ratio;
        if !(k.is_finite() && k > 1.0 && k <= 5.0 / 3.0) {
            return Err(ValidationError::new(
                "environment.heat_capacity_ratio",
                k,
                "a number > 1 and <= 5/3 (1.4 for air)",
            ));
        }
        Ok(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_valid_and_every_field_is_checked() {
        let env = Environment::default().validated().unwrap();
        type Breaks = fn(&mut Environment);
        let cases: [(&str, Breaks); 9] = [
            ("environment.gas_constant", |e| e.gas_constant = 0.0),
            ("environment.ambient_pressure", |e| e.ambient_pressure = 0.0),
            ("environment.air_density", |e| e.air_density = -1.0),
            ("environment.water_density", |e| e.water_density = f64::NAN),
            ("environment.gravity", |e| e.gravity = 0.0),
            ("environment.temperature", |e| e.temperature = -3.0),
            ("environment.heat_capacity_ratio", |e| {
                e.heat_capacity_ratio = 1.0
            }),
            ("environment.heat_capacity_ratio", |e| {
                e.heat_capacity_ratio = 2.0
            }),
            ("environment.ambient_pressure", |e| {
                e.ambient_pressure = f64::INFINITY
            }),
        ];
        for (field, f) in cases {
            let mut bad = env;
            f(&mut bad);
            assert_eq!(bad.validated().unwrap_err().field, field);
        }
    }
}
