//! The launcher: what the rocket starts from: the pad's height, the rail's direction and
//! length, and the launch tube (`docs/models/launch-and-recovery.md`).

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

/// What the rocket starts from: the launch pad and its rail, pointing at an elevation and
/// an azimuth, with an optional launch tube on the first stage along the rail. The
/// default is a bare vertical pad on the ground with no rail. All SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Launcher {
    /// The launch tube, if any.
    pub tube: Option<LaunchTube>,
    /// The rail's angle above the horizon, rad (π/2: vertical).
    pub elevation: f64,
    /// The direction the rail points in, rad clockwise from north (no matter when the rail
    /// is vertical).
    pub azimuth: f64,
    /// How far the rocket slides along the rail before it flies free, m (0: free at once).
    pub rail_length: f64,
    /// The pad's height above the landing plane, m: where the rocket starts.
    pub pad_height: f64,
}

impl Default for Launcher {
    fn default() -> Self {
        Self {
            tube: None,
            elevation: std::f64::consts::FRAC_PI_2,
            azimuth: 0.0,
            rail_length: 0.0,
            pad_height: 0.0,
        }
    }
}

impl Launcher {
    /// A vertical pad with the launch tube `tube`.
    pub fn with_tube(tube: LaunchTube) -> Self {
        Self {
            tube: Some(tube),
            ..Self::default()
        }
    }

    /// Checks the pad's own fields (the tube's fit is checked with the rocket:
    /// [`crate::Rocket::with_launcher`]).
    ///
    /// # Errors
    /// `launcher.elevation`, `launcher.rail_length` or `launcher.pad_height` outside its
    /// envelope range; an azimuth that is not finite.
    pub fn check_pad(&self) -> Result<(), ValidationError> {
        envelope::ELEVATION.check("launcher.elevation", self.elevation)?;
        if !self.azimuth.is_finite() {
            return Err(ValidationError::new(
                "launcher.azimuth",
                self.azimuth,
                "a finite angle, degrees clockwise from north",
            ));
        }
        envelope::RAIL_LENGTH.check_up_to("launcher.rail_length", self.rail_length)?;
        envelope::PAD_HEIGHT.check_up_to("launcher.pad_height", self.pad_height)?;
        Ok(())
    }

    /// The unit vector `[east, north, up]` the rail points along. Exactly `[0, 0, 1]` at
    /// 90° (cos(π/2) is 6e-17 in floating point, not 0: a vertical flight must have no
    /// horizontal motion at all).
    pub fn axis(&self) -> [f64; 3] {
        if self.elevation >= std::f64::consts::FRAC_PI_2 {
            return [0.0, 0.0, 1.0];
        }
        let (se, ce) = self.elevation.sin_cos();
        let (sa, ca) = self.azimuth.sin_cos();
        [ce * sa, ce * ca, se]
    }

    /// Whether the rail points straight up.
    pub fn is_vertical(&self) -> bool {
        self.elevation >= std::f64::consts::FRAC_PI_2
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
