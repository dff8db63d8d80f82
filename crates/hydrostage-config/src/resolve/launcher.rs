//! `[launcher]`: what the rocket starts from: the pad (its rail's elevation, azimuth and
//! length, its height above the landing plane), and the launch tube the first stage sits on
//! (its outer diameter or area, its length inside the rocket and the launcher's gas behind
//! it). No table: a bare vertical pad on the ground; a table with only the pad's keys: a pad
//! with no tube.

use hydrostage::{LaunchTube, LaunchTubeSpec, Launcher, Rocket};

use super::Resolver;
use crate::error::RocketFileError;
use crate::raw::RawLauncher;
use crate::units::Quantity;

impl Resolver<'_> {
    /// `rocket` on the launcher of `raw`: as it is without a `[launcher]` table, else on
    /// its pad (each key defaulting to [`Launcher::default`]'s) and its tube when any tube
    /// key is given, checked on its own and against stage 1 by the library.
    pub(super) fn launcher(
        &mut self,
        raw: Option<&RawLauncher>,
        rocket: Rocket,
    ) -> Result<Rocket, RocketFileError> {
        let Some(raw) = raw else {
            return Ok(rocket);
        };
        let d = Launcher::default();
        let elevation = self
            .optional("launcher.elevation", &raw.elevation, Quantity::Angle)?
            .unwrap_or(d.elevation);
        let azimuth = self
            .optional("launcher.azimuth", &raw.azimuth, Quantity::Angle)?
            .unwrap_or(d.azimuth);
        let rail_length = self
            .optional("launcher.rail_length", &raw.rail_length, Quantity::Length)?
            .unwrap_or(d.rail_length);
        let pad_height = self
            .optional("launcher.pad_height", &raw.pad_height, Quantity::Length)?
            .unwrap_or(d.pad_height);
        let tube = self.tube(raw)?;
        rocket
            .with_launcher(Launcher {
                tube,
                elevation,
                azimuth,
                rail_length,
                pad_height,
            })
            .map_err(|e| self.rejected(e))
    }

    /// The launch tube of `raw`, validated on its own: `None` when no tube key is given;
    /// with any of them, the outer area (or diameter) and the length are required.
    fn tube(&mut self, raw: &RawLauncher) -> Result<Option<LaunchTube>, RocketFileError> {
        let keys = [
            &raw.tube_outer_area,
            &raw.tube_outer_diameter,
            &raw.tube_length,
            &raw.gas_volume,
        ];
        if keys.iter().all(|k| k.is_none()) {
            return Ok(None);
        }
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
        LaunchTube::new(LaunchTubeSpec {
            outer_area,
            length,
            gas_volume,
        })
        .map(Some)
        .map_err(|e| self.rejected(e))
    }
}
