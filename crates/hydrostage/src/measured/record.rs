//! A measured thrust record: validated samples and what its source says of the test.

use crate::error::ValidationError;

/// The fewest samples a record may have: enough for a zero, a rise and a fall.
pub const MIN_SAMPLES: usize = 8;

/// One measured thrust curve: `thrust_n[i]` at `time_s[i]`, with the sampling rate, the
/// water mass and the charge's gauge pressure when the source gives them.
///
/// Validated on construction: at least [`MIN_SAMPLES`] samples, times finite and strictly
/// increasing, thrust finite, the optional values finite and in range.
#[derive(Debug, Clone, PartialEq)]
pub struct ThrustRecord {
    name: String,
    time_s: Vec<f64>,
    thrust_n: Vec<f64>,
    sample_rate_hz: Option<f64>,
    water_mass_kg: Option<f64>,
    gauge_pressure_pa: Option<f64>,
}

impl ThrustRecord {
    /// A record named `name` (a file name, a test's label) of `thrust_n` (N) at `time_s` (s).
    ///
    /// # Errors
    /// Different lengths (`thrust_record.thrust_n`, its length), fewer than [`MIN_SAMPLES`]
    /// samples (`thrust_record.time_s`, the count), a time that is not finite or not after
    /// the one before it (`thrust_record.time_s[i]`), a thrust that is not finite
    /// (`thrust_record.thrust_n[i]`).
    pub fn new(
        name: impl Into<String>,
        time_s: Vec<f64>,
        thrust_n: Vec<f64>,
    ) -> Result<Self, ValidationError> {
        if time_s.len() != thrust_n.len() {
            return Err(ValidationError::new(
                "thrust_record.thrust_n",
                thrust_n.len() as f64,
                format!("as many samples as thrust_record.time_s ({})", time_s.len()),
            ));
        }
        if time_s.len() < MIN_SAMPLES {
            return Err(ValidationError::new(
                "thrust_record.time_s",
                time_s.len() as f64,
                format!("at least {MIN_SAMPLES} samples"),
            ));
        }
        check_times(&time_s, "thrust_record.time_s")?;
        check_finite(&thrust_n, "thrust_record.thrust_n", "N")?;
        Ok(Self {
            name: name.into(),
            time_s,
            thrust_n,
            sample_rate_hz: None,
            water_mass_kg: None,
            gauge_pressure_pa: None,
        })
    }

    /// The same record with its sampling rate, Hz.
    ///
    /// # Errors
    /// `thrust_record.sample_rate_hz` not finite and > 0.
    pub fn with_sample_rate_hz(mut self, rate_hz: f64) -> Result<Self, ValidationError> {
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(ValidationError::new(
                "thrust_record.sample_rate_hz",
                rate_hz,
                "a finite number > 0 Hz",
            ));
        }
        self.sample_rate_hz = Some(rate_hz);
        Ok(self)
    }

    /// The same record with the mass of water the bottle was charged with, kg.
    ///
    /// # Errors
    /// `thrust_record.water_mass_kg` not finite and >= 0.
    pub fn with_water_mass_kg(mut self, mass_kg: f64) -> Result<Self, ValidationError> {
        if !(mass_kg.is_finite() && mass_kg >= 0.0) {
            return Err(ValidationError::new(
                "thrust_record.water_mass_kg",
                mass_kg,
                "a finite number >= 0 kg",
            ));
        }
        self.water_mass_kg = Some(mass_kg);
        Ok(self)
    }

    /// The same record with the charge's gauge pressure (above ambient), Pa.
    ///
    /// # Errors
    /// `thrust_record.gauge_pressure_pa` not finite and >= 0.
    pub fn with_gauge_pressure_pa(mut self, pressure_pa: f64) -> Result<Self, ValidationError> {
        if !(pressure_pa.is_finite() && pressure_pa >= 0.0) {
            return Err(ValidationError::new(
                "thrust_record.gauge_pressure_pa",
                pressure_pa,
                "a finite number >= 0 Pa (gauge)",
            ));
        }
        self.gauge_pressure_pa = Some(pressure_pa);
        Ok(self)
    }

    /// The record's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Sample times, s, strictly increasing.
    pub fn time_s(&self) -> &[f64] {
        &self.time_s
    }

    /// Thrust at each sample time, N.
    pub fn thrust_n(&self) -> &[f64] {
        &self.thrust_n
    }

    /// The sampling rate the source states, Hz.
    pub fn sample_rate_hz(&self) -> Option<f64> {
        self.sample_rate_hz
    }

    /// The water mass the source states, kg.
    pub fn water_mass_kg(&self) -> Option<f64> {
        self.water_mass_kg
    }

    /// The charge's gauge pressure the source states, Pa.
    pub fn gauge_pressure_pa(&self) -> Option<f64> {
        self.gauge_pressure_pa
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Never true: a record has at least [`MIN_SAMPLES`] samples.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }
}

/// Times finite and strictly increasing; the error names `field[i]`.
pub(crate) fn check_times(time_s: &[f64], field: &str) -> Result<(), ValidationError> {
    for (i, &t) in time_s.iter().enumerate() {
        if !t.is_finite() {
            return Err(ValidationError::new(
                format!("{field}[{i}]"),
                t,
                "a finite time in s",
            ));
        }
        if i > 0 && t <= time_s[i - 1] {
            return Err(ValidationError::new(
                format!("{field}[{i}]"),
                t,
                format!("a time after the one before it ({} s)", time_s[i - 1]),
            ));
        }
    }
    Ok(())
}

/// Values finite; the error names `field[i]`.
pub(crate) fn check_finite(values: &[f64], field: &str, unit: &str) -> Result<(), ValidationError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(ValidationError::new(
            format!("{field}[{i}]"),
            values[i],
            format!("a finite number in {unit}"),
        )),
        None => Ok(()),
    }
}
