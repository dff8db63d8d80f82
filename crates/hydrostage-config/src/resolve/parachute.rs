//! A stage's `[stage.parachute]` table: its canopy (a drag coefficient and a diameter or
//! an area), what triggers its deployment (`deploy`, with `time` or `height` for the rules
//! that take one), its delay, its inflation time and its largest safe deployment speed.

use hydrostage::{Deploy, Parachute, ParachuteSpec, Rocket};

use super::Resolver;
use crate::error::RocketFileError;
use crate::raw::{Field, RawParachute};
use crate::units::Quantity;

/// Every deployment rule, by the library's names (`time` and `height` with placeholders
/// that the file's `time` and `height` replace).
const RULES: [Deploy; 4] = [
    Deploy::Apogee,
    Deploy::Separation,
    Deploy::Time { time_s: 0.0 },
    Deploy::Height { height_m: 0.0 },
];

fn rule_named(name: &str) -> Option<Deploy> {
    RULES.into_iter().find(|r| r.as_str() == name)
}

impl Resolver<'_> {
    /// The parachute of stage `n` (from 1), validated by the library.
    pub(super) fn parachute(
        &mut self,
        n: usize,
        raw: &RawParachute,
    ) -> Result<Parachute, RocketFileError> {
        let p = format!("stage.{n}.parachute");
        let key = |k: &str| format!("{p}.{k}");
        let drag_coefficient = self.required(
            &key("drag_coefficient"),
            &raw.drag_coefficient,
            Quantity::Dimensionless,
        )?;
        let area =
            self.area_or_diameter(&key("area"), &key("diameter"), &raw.area, &raw.diameter)?;
        let rule = self
            .choice(
                &key("deploy"),
                &raw.deploy,
                &RULES,
                Deploy::as_str,
                rule_named,
            )?
            .unwrap_or(Deploy::Apogee);
        let time = self.for_rule(&p, "time", &raw.time, Quantity::Time, rule)?;
        let height = self.for_rule(&p, "height", &raw.height, Quantity::Length, rule)?;
        let deploy = match (rule, time, height) {
            (Deploy::Time { .. }, Some(time_s), _) => Deploy::Time { time_s },
            (Deploy::Height { .. }, _, Some(height_m)) => Deploy::Height { height_m },
            (other, _, _) => other,
        };
        let spec = ParachuteSpec {
            drag_coefficient,
            area,
            deploy,
            delay: self
                .optional(&key("delay"), &raw.delay, Quantity::Time)?
                .unwrap_or(ParachuteSpec::DEFAULT_DELAY),
            inflation_time: self
                .optional(&key("inflation_time"), &raw.inflation_time, Quantity::Time)?
                .unwrap_or(ParachuteSpec::DEFAULT_INFLATION_TIME),
            max_deploy_speed: self.optional(
                &key("max_deploy_speed"),
                &raw.max_deploy_speed,
                Quantity::Speed,
            )?,
        };
        Parachute::new(spec).map_err(|e| self.rejected(e.within(&format!("stage.{n}"))))
    }

    /// `{p}.{name}`, the value of the deployment rule called `name` (`time`, `height`):
    /// required when `rule` is that rule, refused otherwise.
    fn for_rule(
        &mut self,
        p: &str,
        name: &str,
        field: &Field,
        kind: Quantity,
        rule: Deploy,
    ) -> Result<Option<f64>, RocketFileError> {
        let key = format!("{p}.{name}");
        let what = match name {
            "time" => "the time after lift-off",
            _ => "the height above the pad on the way down",
        };
        match field {
            Some(v) if rule.as_str() != name => Err(self.error(
                &key,
                Some(v.span()),
                format!(
                    "`{name}` is only for deploy = \"{name}\", and this parachute deploys at \
                     \"{}\"; remove `{name}`, or set deploy = \"{name}\"",
                    rule.as_str()
                ),
            )),
            Some(_) => self.optional(&key, field, kind),
            None if rule.as_str() == name => Err(self.error(
                &key,
                None,
                format!(
                    "missing; deploy = \"{name}\" needs `{name}`, {what}: {}",
                    kind.accepted()
                ),
            )),
            None => Ok(None),
        }
    }

    /// `rocket` with each stage's parachute from `chutes` (bottom first).
    pub(super) fn with_parachutes(
        &self,
        rocket: Rocket,
        chutes: Vec<Option<Parachute>>,
    ) -> Result<Rocket, RocketFileError> {
        if chutes.iter().all(Option::is_none) {
            return Ok(rocket);
        }
        let stages = rocket
            .stages()
            .iter()
            .zip(chutes)
            .map(|(s, c)| match c {
                Some(c) => s.clone().with_parachute(c),
                None => s.clone(),
            })
            .collect();
        Rocket::new(rocket.name(), stages, rocket.valves().to_vec()).map_err(|e| self.rejected(e))
    }
}
