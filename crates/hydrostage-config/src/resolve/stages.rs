//! The `[[stage]]` tables, bottom stage first: each stage's masses and volumes, its launch
//! pressure (absolute or gauge) and its areas (as areas or as diameters).

use std::f64::consts::PI;

use hydrostage::{Environment, StageSpec};

use super::{pretty, Resolver};
use crate::error::{RocketFileError, Syntax};
use crate::raw::{Field, OneOrMany, RawStage};
use crate::units::Quantity;

impl Resolver<'_> {
    pub(super) fn stage_list<'r>(
        &self,
        raw: Option<&'r OneOrMany<RawStage>>,
    ) -> Result<&'r [RawStage], RocketFileError> {
        let syntax = self.src.syntax;
        match raw {
            Some(OneOrMany::Many(stages)) if !stages.is_empty() => Ok(stages),
            Some(OneOrMany::One(_)) => Err(self.error(
                "stage",
                None,
                syntax
                    .pick(
                        "write [[stage]] with double brackets (an array of tables, one per \
                         stage, bottom stage first), not [stage]",
                        "got an object; expected an array of objects, one per stage (bottom \
                         stage first)",
                    )
                    .into(),
            )),
            Some(OneOrMany::Many(_)) if syntax == Syntax::Json => Err(self.error(
                "stage",
                None,
                "got an empty array; expected an array of at least one object, one per stage \
                 (bottom stage first)"
                    .into(),
            )),
            _ => Err(self.error(
                "stage",
                None,
                syntax
                    .pick(
                        "missing; expected at least one [[stage]] table (bottom stage first)",
                        "missing; expected an array of at least one object, one per stage \
                         (bottom stage first)",
                    )
                    .into(),
            )),
        }
    }

    /// Stage `n` (from 1 at the bottom).
    pub(super) fn stage(
        &mut self,
        n: usize,
        raw: &RawStage,
        env: &Environment,
    ) -> Result<StageSpec, RocketFileError> {
        let p = format!("stage.{n}");
        let key = |k: &str| format!("{p}.{k}");
        // Read in the order of the keys in the docs, so that the first error is the first
        // key's; the default neck length needs both areas, so it is filled in last.
        let name = self
            .text(&key("name"), &raw.name)?
            .unwrap_or_else(|| format!("stage {n}"));
        let dry_mass = self.required(&key("dry_mass"), &raw.dry_mass, Quantity::Mass)?;
        let bottle_volume =
            self.required(&key("bottle_volume"), &raw.bottle_volume, Quantity::Volume)?;
        let water_volume =
            self.required(&key("water_volume"), &raw.water_volume, Quantity::Volume)?;
        let pressure = self.pressure(&p, raw, env)?;
        let inner_area = self.area(&p, "inner", &raw.inner_area, &raw.inner_diameter)?;
        let outer_area = self.area(&p, "outer", &raw.outer_area, &raw.outer_diameter)?;
        let nozzle_area = self.area(&p, "nozzle", &raw.nozzle_area, &raw.nozzle_diameter)?;
        let drag_coefficient = self.required(
            &key("drag_coefficient"),
            &raw.drag_coefficient,
            Quantity::Dimensionless,
        )?;
        let discharge_coefficient = self
            .optional(
                &key("discharge_coefficient"),
                &raw.discharge_coefficient,
                Quantity::Dimensionless,
            )?
            .unwrap_or(StageSpec::DEFAULT_DISCHARGE_COEFFICIENT);
        let neck_length = self
            .optional(&key("neck_length"), &raw.neck_length, Quantity::Length)?
            .unwrap_or_else(|| StageSpec::default_neck_length(inner_area, nozzle_area));
        Ok(StageSpec {
            name,
            dry_mass,
            bottle_volume,
            water_volume,
            pressure,
            inner_area,
            outer_area,
            nozzle_area,
            drag_coefficient,
            discharge_coefficient,
            neck_length,
        })
    }

    /// The absolute launch pressure of the stage at `p`, from `pressure` (absolute) or
    /// `gauge_pressure` (above ambient), checked against the ambient pressure here because
    /// the library checks it only when a flight starts.
    fn pressure(
        &mut self,
        p: &str,
        raw: &RawStage,
        env: &Environment,
    ) -> Result<f64, RocketFileError> {
        let abs_key = format!("{p}.pressure");
        let gauge_key = format!("{p}.gauge_pressure");
        let ambient = env.ambient_pressure;
        let (value, written, span, gauge) = match (&raw.pressure, &raw.gauge_pressure) {
            (Some(v), None) => (
                self.number(&abs_key, v, Quantity::Pressure)?,
                &abs_key,
                v.span(),
                None,
            ),
            (None, Some(v)) => {
                let g = self.number(&gauge_key, v, Quantity::Pressure)?;
                (ambient + g, &gauge_key, v.span(), Some(g))
            }
            (Some(_), Some(v)) => {
                return Err(self.error(
                    &abs_key,
                    Some(v.span()),
                    format!(
                        "both `{abs_key}` and `{gauge_key}` are given; expected exactly one: \
                         `pressure` is absolute, `gauge_pressure` is above ambient_pressure"
                    ),
                ))
            }
            (None, None) => {
                return Err(self.error(
                    &abs_key,
                    None,
                    format!(
                        "missing; expected `{abs_key}` (absolute) or `{gauge_key}` (above \
                         ambient_pressure), each {}",
                        Quantity::Pressure.accepted()
                    ),
                ))
            }
        };
        self.note(
            &abs_key,
            written,
            span.clone(),
            gauge.map(|_| "plus environment.ambient_pressure"),
        );
        if value.is_nan() || value < ambient {
            let message = match gauge {
                Some(g) => format!(
                    "a gauge pressure of {} Pa gives {} Pa absolute, below \
                     environment.ambient_pressure = {ambient} Pa; expected a gauge pressure >= 0",
                    pretty(g),
                    pretty(value)
                ),
                None => format!(
                    "{} Pa absolute is below environment.ambient_pressure = {ambient} Pa; \
                     expected an absolute pressure >= {ambient} Pa (for a pressure above \
                     ambient, write `gauge_pressure` instead)",
                    pretty(value)
                ),
            };
            return Err(self.error(written, Some(span), message));
        }
        Ok(value)
    }

    /// `{p}.{what}_area`, given as an area or as `{what}_diameter` (area = π d²/4).
    fn area(
        &mut self,
        p: &str,
        what: &str,
        area: &Field,
        diameter: &Field,
    ) -> Result<f64, RocketFileError> {
        let area_key = format!("{p}.{what}_area");
        let diameter_key = format!("{p}.{what}_diameter");
        self.area_or_diameter(&area_key, &diameter_key, area, diameter)
    }

    /// The area at `area_key`, given as an area or as a diameter at `diameter_key`
    /// (area = π d²/4): exactly one of the two.
    pub(super) fn area_or_diameter(
        &mut self,
        area_key: &str,
        diameter_key: &str,
        area: &Field,
        diameter: &Field,
    ) -> Result<f64, RocketFileError> {
        match (area, diameter) {
            (Some(_), None) => self.required(area_key, area, Quantity::Area),
            (None, Some(v)) => {
                let d = self.number(diameter_key, v, Quantity::Length)?;
                if !(d.is_finite() && d > 0.0) {
                    return Err(self.error(
                        diameter_key,
                        Some(v.span()),
                        format!(
                            "the value {} m is out of range; expected a diameter > 0 m",
                            pretty(d)
                        ),
                    ));
                }
                self.note(area_key, diameter_key, v.span(), Some("as π d²/4"));
                Ok(PI * d * d / 4.0)
            }
            (Some(_), Some(v)) => Err(self.error(
                area_key,
                Some(v.span()),
                format!("both `{area_key}` and `{diameter_key}` are given; expected exactly one"),
            )),
            (None, None) => Err(self.error(
                area_key,
                None,
                format!(
                    "missing; expected `{area_key}` ({}) or `{diameter_key}` ({})",
                    Quantity::Area.accepted(),
                    Quantity::Length.accepted()
                ),
            )),
        }
    }
}
