use serde::Serialize;

use super::envelope;
use crate::error::ValidationError;

/// The one-way check valve that joins two stages.
///
/// Air can pass upward into the upper stage but not back; friction holds the stages
/// together until the upper stage's pressure exceeds the lower one's by
/// [`pressure_difference`](Self::pressure_difference) (the paper's DP).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CheckValve {
    pressure_difference: f64,
}

impl CheckValve {
    /// A valve that withstands `pressure_difference` Pa (DP).
    ///
    /// # Errors
    /// DP must be finite, >= 0 Pa and within the envelope ([`crate::envelope::PRESSURE_DIFFERENCE`]).
    pub fn new(pressure_difference: f64) -> Result<Self, ValidationError> {
        envelope::PRESSURE_DIFFERENCE.check_up_to("pressure_difference", pressure_difference)?;
        Ok(Self {
            pressure_difference,
        })
    }

    /// DP, Pa.
    pub fn pressure_difference(&self) -> f64 {
        self.pressure_difference
    }

    /// DP, to change in place without a check: crate-internal, as
    /// [`Stage::spec_mut_unchecked`](crate::Stage); [`Rocket::recheck`](crate::Rocket)
    /// checks it again.
    pub(crate) fn pressure_difference_mut_unchecked(&mut self) -> &mut f64 {
        &mut self.pressure_difference
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dp_must_be_finite_and_non_negative() {
        assert!(CheckValve::new(0.0).is_ok());
        assert_eq!(
            CheckValve::new(3.75 * 101_325.0)
                .unwrap()
                .pressure_difference(),
            379_968.75
        );
        for bad in [-1.0, f64::NAN, f64::INFINITY] {
            assert_eq!(
                CheckValve::new(bad).unwrap_err().field,
                "pressure_difference"
            );
        }
    }
}
