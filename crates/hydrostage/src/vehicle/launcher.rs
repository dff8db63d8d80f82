//! The launcher: what the rocket starts from. Today its launch tube
//! (`docs/models/launch-and-recovery.md`).

use serde::Serialize;

use super::{envelope, Stage};
use crate::error::ValidationError;

/// A launch tube as given: plain SI numbers, not yet checked. Turn it into a
/// [`LaunchTube`] with [`LaunchTube::new`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LaunchTubeSpec {
    /// The tube's outer cross-section A_o, m²: what the gas pushes on while the rocket
    /// slides up it.
    pub outer_area: f64,
    /// Its length inside the rocket L_t, m: how far the rocket slides before its nozzle
    /// leaves the tube's end (0: no tube).
    pub length: f64,
    /// The launcher's gas behind the tube V_L (its bore and hose), m³: one gas with the
    /// first stage's while the rocket is on the tube.
    pub gas_volume: f64,
}

/// A validated launch tube, on the first stage. All values SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(into = "LaunchTubeSpec")]
pub struct LaunchTube {
    spec: LaunchTubeSpec,
}

impl From<LaunchTube> for LaunchTubeSpec {
    fn from(t: LaunchTube) -> Self {
        t.spec
    }
}

impl LaunchTube {
    /// Validates `spec` on its own (the fit with the first stage is checked when the
    /// rocket is built: [`crate::Rocket::with_launcher`]).
    ///
    /// # Errors
    /// A [`ValidationError`] naming `launcher.tube_outer_area`, `launcher.tube_length` or
    /// `launcher.gas_volume` when it is not finite or outside its envelope range.
    pub fn new(spec: LaunchTubeSpec) -> Result<Self, ValidationError> {
        Self::check(&spec)?;
        Ok(Self { spec })
    }

    fn check(spec: &LaunchTubeSpec) -> Result<(), ValidationError> {
        envelope::NOZZLE_AREA.check("launcher.tube_outer_area", spec.outer_area)?;
        envelope::TUBE_LENGTH.check_up_to("launcher.tube_length", spec.length)?;
        envelope::LAUNCHER_GAS_VOLUME.check_up_to("launcher.gas_volume", spec.gas_volume)?;
        Ok(())
    }

    /// The rules of a tube that fits `stage` (the first): narrower than its nozzle, and
    /// its length inside less than the stage's gas space at the charge.
    pub(crate) fn check_fit(&self, stage: &Stage) -> Result<(), ValidationError> {
        Self::check(&self.spec)?;
        let s = &self.spec;
        if s.outer_area >= stage.nozzle_area() {
            return Err(ValidationError::new(
                "launcher.tube_outer_area",
                s.outer_area,
                format!(
                    "less than stage 1's nozzle_area ({} m²): the tube passes up through the \
                     nozzle",
                    stage.nozzle_area()
                ),
            ));
        }
        let inside = s.outer_area * s.length;
        if inside >= stage.air_volume() {
            return Err(ValidationError::new(
                "launcher.tube_length",
                s.length,
                format!(
                    "less than {} m: the tube inside the rocket ({} m² × its length) must \
                     leave stage 1 some of its gas space ({} m³ at the charge)",
                    stage.air_volume() / s.outer_area,
                    s.outer_area,
                    stage.air_volume()
                ),
            ));
        }
        Ok(())
    }

    /// The values this tube was built from.
    pub fn spec(&self) -> &LaunchTubeSpec {
        &self.spec
    }
    /// Outer cross-section A_o, m².
    pub fn outer_area(&self) -> f64 {
        self.spec.outer_area
    }
    /// Length inside the rocket L_t, m.
    pub fn length(&self) -> f64 {
        self.spec.length
    }
    /// The launcher's gas volume V_L, m³.
    pub fn gas_volume(&self) -> f64 {
        self.spec.gas_volume
    }

    /// The spec, to change in place without a check (see
    /// [`crate::Rocket::launcher_mut_unchecked`]).
    pub(crate) fn spec_mut_unchecked(&mut self) -> &mut LaunchTubeSpec {
        &mut self.spec
    }
}

/// What the rocket starts from: the launch pad, with an optional launch tube on the first
/// stage. The default is a bare pad.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Launcher {
    /// The launch tube, if any.
    pub tube: Option<LaunchTube>,
}

impl Launcher {
    /// A pad with the launch tube `tube`.
    pub fn with_tube(tube: LaunchTube) -> Self {
        Self { tube: Some(tube) }
    }

    /// Whether this is a bare pad: no tube.
    pub fn is_bare(&self) -> bool {
        self.tube.is_none()
    }

    /// The tube that takes part in the flight: one of positive length (a tube of length 0
    /// is no tube, so that the flight is the one without it, bit for bit).
    pub fn active_tube(&self) -> Option<&LaunchTube> {
        self.tube.as_ref().filter(|t| t.length() > 0.0)
    }
}
