//! A stage's parachute: its canopy, when it deploys and how fast it opens
//! (`docs/models/launch-and-recovery.md`).

use serde::Serialize;

use super::envelope;
use crate::error::ValidationError;

/// When a parachute's deployment is triggered (its delay then runs from the trigger).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "rule", rename_all = "snake_case")]
pub enum Deploy {
    /// At the apogee of the body that carries the stage.
    Apogee,
    /// At the stage's separation: for a stage with a stage above it, when it drops away
    /// spent; for the top stage, when it leaves the stage below. A single stage never
    /// separates.
    Separation,
    /// This many seconds after lift-off.
    Time {
        /// s after lift-off.
        time_s: f64,
    },
    /// On the way down, at this height above the pad.
    Height {
        /// m above the pad.
        height_m: f64,
    },
}

impl Deploy {
    /// The rule's name in files: `apogee`, `separation`, `time`, `height`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Apogee => "apogee",
            Self::Separation => "separation",
            Self::Time { .. } => "time",
            Self::Height { .. } => "height",
        }
    }
}

/// A parachute as given: plain SI numbers, not yet checked. Turn it into a [`Parachute`]
/// with [`Parachute::new`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ParachuteSpec {
    /// The canopy's drag coefficient C_D,p, referred to `area`.
    pub drag_coefficient: f64,
    /// The canopy's reference area A_p, m².
    pub area: f64,
    /// What triggers the deployment.
    pub deploy: Deploy,
    /// Time from the trigger to the deployment, s.
    pub delay: f64,
    /// Time over which the canopy's drag area grows linearly from 0 to `C_D,p A_p`, s.
    pub inflation_time: f64,
    /// The fastest the canopy may be deployed, m/s (faster: a warning); `None`: no limit.
    pub max_deploy_speed: Option<f64>,
}

impl ParachuteSpec {
    /// Default delay from the trigger, s.
    pub const DEFAULT_DELAY: f64 = 0.0;
    /// Default inflation time, s: a small canopy opens within a few tenths of a second.
    pub const DEFAULT_INFLATION_TIME: f64 = 0.2;
}

/// A validated parachute. All values SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(into = "ParachuteSpec")]
pub struct Parachute {
    spec: ParachuteSpec,
}

impl From<Parachute> for ParachuteSpec {
    fn from(p: Parachute) -> Self {
        p.spec
    }
}

impl Parachute {
    /// Validates `spec`.
    ///
    /// # Errors
    /// A [`ValidationError`] naming the first field (`parachute.area`, ...) that is not
    /// finite or outside its envelope range.
    pub fn new(spec: ParachuteSpec) -> Result<Self, ValidationError> {
        Self::check(&spec)?;
        Ok(Self { spec })
    }

    pub(crate) fn check(spec: &ParachuteSpec) -> Result<(), ValidationError> {
        envelope::DRAG_COEFFICIENT.check("parachute.drag_coefficient", spec.drag_coefficient)?;
        if spec.drag_coefficient == 0.0 {
            return Err(ValidationError::new(
                "parachute.drag_coefficient",
                0.0,
                "a number > 0 and at most 10 (a canopy's is about 0.8 to 1.5)",
            ));
        }
        envelope::CANOPY_AREA.check("parachute.area", spec.area)?;
        match spec.deploy {
            Deploy::Time { time_s } => {
                envelope::EVENT_TIME.check_up_to("parachute.time", time_s)?;
            }
            Deploy::Height { height_m } => {
                envelope::EVENT_HEIGHT.check_up_to("parachute.height", height_m)?;
            }
            Deploy::Apogee | Deploy::Separation => {}
        }
        envelope::EVENT_TIME.check_up_to("parachute.delay", spec.delay)?;
        envelope::EVENT_TIME.check_up_to("parachute.inflation_time", spec.inflation_time)?;
        if let Some(v) = spec.max_deploy_speed {
            envelope::EVENT_SPEED.check("parachute.max_deploy_speed", v)?;
        }
        Ok(())
    }

    /// The values this parachute was built from.
    pub fn spec(&self) -> &ParachuteSpec {
        &self.spec
    }
    /// The full canopy's drag area `C_D,p A_p`, m².
    pub fn drag_area(&self) -> f64 {
        self.spec.drag_coefficient * self.spec.area
    }
    /// What triggers the deployment.
    pub fn deploy(&self) -> Deploy {
        self.spec.deploy
    }
    /// Time from the trigger to the deployment, s.
    pub fn delay(&self) -> f64 {
        self.spec.delay
    }
    /// Inflation time, s.
    pub fn inflation_time(&self) -> f64 {
        self.spec.inflation_time
    }
    /// The fastest safe deployment, m/s, if given.
    pub fn max_deploy_speed(&self) -> Option<f64> {
        self.spec.max_deploy_speed
    }

    /// The spec, to change in place without a check (a study's scratch copy; see
    /// [`crate::Stage`]'s).
    pub(crate) fn spec_mut_unchecked(&mut self) -> &mut ParachuteSpec {
        &mut self.spec
    }
}
