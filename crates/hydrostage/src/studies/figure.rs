//! The figures of a flight that studies optimise and summarise.

use crate::flight::FlightSummary;

/// A figure of a [`FlightSummary`], named as in output (`apogee_m`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Figure {
    /// Highest point of the main body, m.
    ApogeeM,
    /// When it was reached, s.
    ApogeeTimeS,
    /// Largest upward velocity of the main body, m/s.
    MaxVelocityMS,
    /// Largest upward acceleration of the main body, m/s².
    MaxAccelerationMS2,
    /// When the main body landed (or the run stopped), s.
    FlightTimeS,
    /// Time of the first separation, s; absent when the stages never part.
    SeparationTimeS,
}

impl Figure {
    /// Every figure, in output order.
    pub const ALL: [Self; 6] = [
        Self::ApogeeM,
        Self::ApogeeTimeS,
        Self::MaxVelocityMS,
        Self::MaxAccelerationMS2,
        Self::FlightTimeS,
        Self::SeparationTimeS,
    ];

    /// The name with its unit, as in [`FlightSummary`]'s fields.
    pub fn name(self) -> &'static str {
        match self {
            Self::ApogeeM => "apogee_m",
            Self::ApogeeTimeS => "apogee_time_s",
            Self::MaxVelocityMS => "max_velocity_m_s",
            Self::MaxAccelerationMS2 => "max_acceleration_m_s2",
            Self::FlightTimeS => "flight_time_s",
            Self::SeparationTimeS => "separation_time_s",
        }
    }

    /// The figure called `name`, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The figure's value in `summary` (SI); `None` for a separation time without a
    /// separation.
    pub fn of(self, summary: &FlightSummary) -> Option<f64> {
        match self {
            Self::ApogeeM => Some(summary.apogee_m),
            Self::ApogeeTimeS => Some(summary.apogee_time_s),
            Self::MaxVelocityMS => Some(summary.max_velocity_m_s),
            Self::MaxAccelerationMS2 => Some(summary.max_acceleration_m_s2),
            Self::FlightTimeS => Some(summary.flight_time_s),
            Self::SeparationTimeS => summary.separation().map(|s| s.time_s),
        }
    }

    pub(crate) fn index(self) -> usize {
        match self {
            Self::ApogeeM => 0,
            Self::ApogeeTimeS => 1,
            Self::MaxVelocityMS => 2,
            Self::MaxAccelerationMS2 => 3,
            Self::FlightTimeS => 4,
            Self::SeparationTimeS => 5,
        }
    }
}

/// Whether a figure is wanted large or small.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Goal {
    /// The larger the better (apogee).
    #[default]
    Maximize,
    /// The smaller the better.
    Minimize,
}

impl Goal {
    /// Whether `a` is strictly better than `b` (NaN is never better).
    pub fn better(self, a: f64, b: f64) -> bool {
        match self {
            Self::Maximize => a > b,
            Self::Minimize => a < b,
        }
    }

    /// The cost to minimise for a figure value: `−value` to maximise, `value` to minimise.
    pub(crate) fn cost(self, value: f64) -> f64 {
        match self {
            Self::Maximize => -value,
            Self::Minimize => value,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_indices_follow_all() {
        for (i, f) in Figure::ALL.into_iter().enumerate() {
            assert_eq!(Figure::from_name(f.name()), Some(f));
            assert_eq!(f.index(), i);
        }
        assert!(Goal::Maximize.better(2.0, 1.0) && Goal::Minimize.better(1.0, 2.0));
        assert!(!Goal::Maximize.better(f64::NAN, 1.0));
    }
}
