//! `[launcher]`: the launch tube the first stage sits on (its outer diameter or area, its
//! length inside the rocket and the launcher's gas behind it). No table: a bare pad.

use hydrostage::{LaunchTube, LaunchTubeSpec, Launcher, Rocket};

use super::Resolver;
use crate::error::RocketFileError;
use crate::raw::RawLauncher;
use crate::units::Quantity;

impl Resolver<'_> {
    /// `rocket` on the launcher of `raw`: as it is without a `[launcher]` table, else on
    /// its tube, checked on its own and against stage 1 by the library.
    pub(super) fn launcher(
        &mut self,
        raw: Option<&RawLauncher>,
        rocket: Rocket,
    ) -> Result<Rocket, RocketFileError> {
        let Some(raw) = raw else {
            return Ok(rocket);
        };
        let outer_area = self.area_or_diameter(
            "launcher.tube_outer_area",
            "launcher.tube_outer_diameter",
            &raw.tube_outer_area,
            &raw.tube_outer_diameter,
        )?;
        let length = self.required("launcher.tube_length", &raw.tube_length, Quantity::Length)?;
        let gas_volume = self
            .optional("launcher.gas_volume", &raw.gas_volume, Quantity::Volume)?
            .unwrap_or(0.0);
        let tube = LaunchTube::new(LaunchTubeSpec {
            outer_area,
            length,
            gas_volume,
        })
        .map_err(|e| self.rejected(e))?;
        rocket
            .with_launcher(Launcher::with_tube(tube))
            .map_err(|e| self.rejected(e))
    }
}
