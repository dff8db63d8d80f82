//! The models' validity envelope: the range of every input a water rocket can have, and
//! the flight speed past which the models' drag law stops holding.
//!
//! The constructors ([`Stage::new`](crate::Stage), [`Environment::validated`](crate::Environment),
//! [`CheckValve::new`](crate::CheckValve)) refuse a value outside its range, with the reason
//! in the message. The ranges are wide: every bottle, pump and launch site a builder or a
//! lab uses sits well inside them, and what lies outside is not a water rocket (a charge no
//! bottle holds, a shell lighter than its bottle, water that boils at the ambient pressure).
//! A flight that leaves the envelope while it flies (faster than the drag law allows) is
//! flown and warned about ([`WarningKind::BeyondEnvelope`](crate::WarningKind)).

use crate::error::ValidationError;

/// An accepted range of one input, inclusive, with the reason for its ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Smallest accepted value, SI.
    pub min: f64,
    /// Largest accepted value, SI.
    pub max: f64,
    /// The unit of `min` and `max` in messages.
    pub unit: &'static str,
    /// Why the range ends where it does, for messages.
    pub why: &'static str,
}

impl Range {
    /// `value` if it is finite and within the range; otherwise an error for `field` that
    /// gives the range and its reason.
    pub(crate) fn check(&self, field: &str, value: f64) -> Result<f64, ValidationError> {
        self.within(field, value, self.min)
    }

    /// As [`check`](Self::check), for a quantity that may be zero whatever the range's
    /// smallest value says.
    pub(crate) fn check_up_to(&self, field: &str, value: f64) -> Result<f64, ValidationError> {
        self.within(field, value, 0.0)
    }

    fn within(&self, field: &str, value: f64, min: f64) -> Result<f64, ValidationError> {
        if value.is_finite() && (min..=self.max).contains(&value) {
            return Ok(value);
        }
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        let range = if min == 0.0 {
            format!("a number from 0 to {}{unit}", number(self.max))
        } else {
            format!(
                "a number from {} to {}{unit}",
                number(min),
                number(self.max)
            )
        };
        Err(ValidationError::new(
            field,
            value,
            format!("{range}: {}", self.why),
        ))
    }
}

/// `x` as people write it: plainly from 0.001 to a million, in powers of ten outside.
fn number(x: f64) -> String {
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A stage's shell (bottle, nose, fins) with what it carries besides its water.
pub const DRY_MASS: Range = Range {
    min: 1e-3,
    max: 1e3,
    unit: "kg",
    why: "a shell under 1 g is lighter than any bottle (an empty 0.5 L bottle alone weighs \
          15 g)",
};

/// A stage's bottle.
pub const BOTTLE_VOLUME: Range = Range {
    min: 1e-6,
    max: 1.0,
    unit: "m³",
    why: "from 1 mL to 1000 L, a film canister to a water tank",
};

/// A stage's charge, absolute.
pub const PRESSURE: Range = Range {
    min: 0.0,
    max: 1e7,
    unit: "Pa (absolute)",
    why: "no bottle a water rocket flies holds more than 100 bar (1450 psi): PET bursts \
          near 10 bar, fibre-wound bottles hold a few tens; and the models' incompressible \
          water and ideal-gas air are not meant for more",
};

/// A stage's inner cross-section (the water column's).
pub const INNER_AREA: Range = Range {
    min: 1e-6,
    max: 1.0,
    unit: "m²",
    why: "1.1 mm to 1.13 m across",
};

/// A stage's nozzle outlet.
pub const NOZZLE_AREA: Range = Range {
    min: 1e-8,
    max: 1.0,
    unit: "m²",
    why: "at least 0.01 mm² (0.11 mm across): through a smaller hole water does not jet, \
          it seeps",
};

/// A stage's drag reference area.
pub const OUTER_AREA: Range = Range {
    min: 1e-6,
    max: 10.0,
    unit: "m²",
    why: "the body's frontal area, 1.1 mm to 3.6 m across",
};

/// A stage's drag coefficient.
pub const DRAG_COEFFICIENT: Range = Range {
    min: 0.0,
    max: 10.0,
    unit: "",
    why: "a streamlined body has 0.1 to 0.5, a flat plate 1.2 and a parachute 1.5 to \
          2.5",
};

/// The length of a stage's neck and nozzle.
pub const NECK_LENGTH: Range = Range {
    min: 0.0,
    max: 1.0,
    unit: "m",
    why: "a bottle's neck is a few centimetres",
};

/// A check valve's DP.
pub const PRESSURE_DIFFERENCE: Range = Range {
    min: 0.0,
    max: 1e7,
    unit: "Pa",
    why: "100 bar is the largest charge a stage may have",
};

/// The ambient pressure.
pub const AMBIENT_PRESSURE: Range = Range {
    min: 5e3,
    max: 1e6,
    unit: "Pa",
    why: "below 5 kPa water boils at room temperature (its vapour pressure is 3.2 kPa at \
          25 °C)",
};

/// The ambient air's density.
pub const AIR_DENSITY: Range = Range {
    min: 0.01,
    max: 50.0,
    unit: "kg/m³",
    why: "air at sea level is 1.2 kg/m³",
};

/// The water's density.
pub const WATER_DENSITY: Range = Range {
    min: 500.0,
    max: 2000.0,
    unit: "kg/m³",
    why: "water, brine or a liquid like them (water is 997 kg/m³)",
};

/// Gravity.
pub const GRAVITY: Range = Range {
    min: 0.1,
    max: 100.0,
    unit: "m/s²",
    why: "the Earth's is 9.81 m/s², the Moon's 1.62",
};

/// The launch temperature.
pub const TEMPERATURE: Range = Range {
    min: 220.0,
    max: 400.0,
    unit: "K",
    why: "-53 to 127 °C, a polar winter's launch to water near its boiling point",
};

/// The bottles' gas constant.
pub const GAS_CONSTANT: Range = Range {
    min: 100.0,
    max: 5000.0,
    unit: "J/(kg K)",
    why: "carbon dioxide has 189, air 287, helium 2077",
};

/// A launch tube's length inside the rocket.
pub const TUBE_LENGTH: Range = Range {
    min: 0.0,
    max: 10.0,
    unit: "m",
    why: "no launch tube is longer than the tallest stack it could fit inside",
};

/// The launcher's gas behind the tube (bore and hose).
pub const LAUNCHER_GAS_VOLUME: Range = Range {
    min: 0.0,
    max: 1.0,
    unit: "m³",
    why: "a launcher's bore and hose hold far less than the largest bottle",
};

/// The launcher's elevation: the rail's angle above the horizon, rad.
pub const ELEVATION: Range = Range {
    min: std::f64::consts::PI / 180.0,
    max: std::f64::consts::FRAC_PI_2,
    unit: "rad",
    why: "from 1° (below it a launch is a slide along the ground) to 90°, straight up",
};

/// A launch rail's length.
pub const RAIL_LENGTH: Range = Range {
    min: 0.0,
    max: 20.0,
    unit: "m",
    why: "no launch rail for a bottle rocket is longer than a few metres",
};

/// The pad's height above the landing plane.
pub const PAD_HEIGHT: Range = Range {
    min: 0.0,
    max: 1000.0,
    unit: "m",
    why: "from the ground to a launch from a hill or a roof well above the landing plane",
};

/// The wind's speed at its reference height.
pub const WIND_SPEED: Range = Range {
    min: 0.0,
    max: 40.0,
    unit: "m/s",
    why: "no bottle rocket is flown in a gale (40 m/s is a storm)",
};

/// The height at which the wind's speed is given.
pub const WIND_REFERENCE_HEIGHT: Range = Range {
    min: 0.01,
    max: 1000.0,
    unit: "m",
    why: "a positive height up to 1 km (weather stations report at 10 m)",
};

/// The power-law profile's exponent.
pub const WIND_EXPONENT: Range = Range {
    min: 0.01,
    max: 1.0,
    unit: "",
    why: "about 0.1 over water to 0.4 over cities; 1/7 over open ground",
};

/// The log-law profile's roughness length.
pub const ROUGHNESS_LENGTH: Range = Range {
    min: 1e-5,
    max: 10.0,
    unit: "m",
    why: "from 0.0002 m over calm water to 2 m over a city centre",
};

/// A parachute's canopy area.
pub const CANOPY_AREA: Range = Range {
    min: 1e-4,
    max: 100.0,
    unit: "m²",
    why: "from a 1 cm² streamer to a 100 m² canopy, beyond anything a water rocket carries",
};

/// A time of a flight's events given as an input: a parachute's deployment time, delay
/// or inflation time.
pub const EVENT_TIME: Range = Range {
    min: 0.0,
    max: 1e4,
    unit: "s",
    why: "no water-rocket flight lasts hours",
};

/// A height given as an input: a parachute's deployment height.
pub const EVENT_HEIGHT: Range = Range {
    min: 0.0,
    max: 1e5,
    unit: "m",
    why: "no water rocket climbs beyond 100 km",
};

/// A speed given as an input: a parachute's largest safe deployment speed.
pub const EVENT_SPEED: Range = Range {
    min: 1e-3,
    max: 1e4,
    unit: "m/s",
    why: "a positive speed, below what any body in this envelope reaches",
};

/// The largest fixed step of the Euler integrator, s.
pub const MAX_DT: f64 = 0.01;

/// The Mach number past which a flight leaves the envelope: a constant drag coefficient
/// holds in subsonic flow, and near Mach 0.8 a body's drag begins to rise steeply (the
/// transonic drag rise). The speed of sound is
/// [`Environment::speed_of_sound`](crate::Environment::speed_of_sound).
pub const MAX_MACH: f64 = 0.8;
