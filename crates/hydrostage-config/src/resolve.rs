//! The rocket file resolved: one validating function from the raw structs to the library's
//! types. Units are converted to SI here (through [`units`](super::units)), gauge pressures
//! made absolute, diameters turned into areas and defaults filled in.

use std::f64::consts::PI;
use std::ops::Range;
use std::path::Path;

use hydrostage::Mends;
use hydrostage::{
    Environment, IntegratorKind, ModelKind, Rocket, SimulationSettings, StageSpec, ValidationError,
};
use toml::Spanned;

use super::error::{RocketFileError, Source};
use super::raw::{
    Field, OneOrMany, RawCheckValve, RawEnvironment, RawFile, RawMends, RawSimulation, RawStage,
    RawUncertainty, Scalar,
};
use super::study;
use super::units::{parse_quantity, Quantity};
use super::LoadedRocket;
use hydrostage::studies::{ParamError, ParamPath, Scenario, Uncertain, Variable};

/// Resolves `raw`, read from `src`, into a validated rocket, environment and settings.
///
/// # Errors
/// The first value that is missing, of the wrong type or unit, or rejected by the library,
/// named by its dotted key.
pub(super) fn resolve(raw: &RawFile, src: Source<'_>) -> Result<LoadedRocket, RocketFileError> {
    let mut r = Resolver {
        src,
        origins: Vec::new(),
    };
    let environment = r.environment(raw.environment.as_ref())?;
    let settings = r.settings(raw.simulation.as_ref())?;
    r.polytropic_within_k(raw.simulation.as_ref(), &settings, &environment)?;
    let name = r
        .text("name", &raw.name)?
        .unwrap_or_else(|| default_name(src.name));
    let stages = r.stage_list(raw.stage.as_ref())?;
    let specs = stages
        .iter()
        .enumerate()
        .map(|(i, s)| r.stage(i + 1, s, &environment))
        .collect::<Result<Vec<_>, _>>()?;
    let dps = r.valves(raw.check_valve.as_ref(), stages.len())?;
    let rocket = Rocket::from_specs(name, specs, &dps).map_err(|e| r.rejected(e))?;
    let scenario = Scenario::new(rocket, environment, settings);
    let uncertainty = r.uncertainty(raw.uncertainty.as_ref(), &scenario)?;
    Ok(LoadedRocket {
        rocket: scenario.rocket,
        environment,
        settings,
        uncertainty,
    })
}

/// The rocket's name when the file gives none: the file stem, else "rocket".
fn default_name(source: &str) -> String {
    Path::new(source)
        .file_stem()
        .and_then(|s| s.to_str())
        .filter(|s| !s.is_empty() && *s != "-")
        .unwrap_or("rocket")
        .to_owned()
}

/// `value` to 12 significant digits, so that conversions show as `-26.85`, not as
/// `-26.850000000000023`.
fn pretty(value: f64) -> String {
    format!("{value:.11e}")
        .parse::<f64>()
        .map_or_else(|_| value.to_string(), |v| v.to_string())
}

/// Where a library field's value came from, to point errors at what the user wrote.
struct Origin {
    /// The library's dotted field, e.g. `stage.2.nozzle_area`.
    field: String,
    /// The key written in the file, e.g. `stage.2.nozzle_diameter`.
    written: String,
    /// The written value's position.
    span: Range<usize>,
    /// How the field was computed from it, if not taken as is.
    how: Option<&'static str>,
}

struct Resolver<'a> {
    src: Source<'a>,
    origins: Vec<Origin>,
}

impl Resolver<'_> {
    fn error(&self, key: &str, span: Option<Range<usize>>, message: String) -> RocketFileError {
        self.src.error(key, span, message)
    }

    fn note(&mut self, field: &str, written: &str, span: Range<usize>, how: Option<&'static str>) {
        self.origins.push(Origin {
            field: field.to_owned(),
            written: written.to_owned(),
            span,
            how,
        });
    }

    /// A library [`ValidationError`], pointed at the key the user wrote.
    fn rejected(&self, e: ValidationError) -> RocketFileError {
        let origin = self.origins.iter().rev().find(|o| o.field == e.field);
        let from = match origin {
            Some(o) if o.written != o.field => format!(
                " (from `{}`{})",
                o.written,
                o.how.map(|h| format!(", {h}")).unwrap_or_default()
            ),
            _ => String::new(),
        };
        self.error(
            &e.field,
            origin.map(|o| o.span.clone()),
            format!(
                "the value {} (in SI units){from} is out of range; expected {}",
                pretty(e.value),
                e.allowed
            ),
        )
    }

    /// `field` as a quantity of `kind`, in SI.
    fn number(
        &self,
        key: &str,
        value: &Spanned<Scalar>,
        kind: Quantity,
    ) -> Result<f64, RocketFileError> {
        let span = Some(value.span());
        match value.get_ref() {
            Scalar::Integer(i) => Ok(*i as f64),
            Scalar::Float(f) => Ok(*f),
            Scalar::Text(t) => {
                parse_quantity(t, kind).map_err(|m| self.error(key, span, format!("\"{t}\": {m}")))
            }
            other => Err(self.error(
                key,
                span,
                format!("got {}; expected {}", other.describe(), kind.accepted()),
            )),
        }
    }

    /// An optional quantity taken as is for the library field of the same name.
    fn optional(
        &mut self,
        key: &str,
        field: &Field,
        kind: Quantity,
    ) -> Result<Option<f64>, RocketFileError> {
        let Some(value) = field else { return Ok(None) };
        let v = self.number(key, value, kind)?;
        self.note(key, key, value.span(), None);
        Ok(Some(v))
    }

    /// A required quantity taken as is.
    fn required(
        &mut self,
        key: &str,
        field: &Field,
        kind: Quantity,
    ) -> Result<f64, RocketFileError> {
        self.optional(key, field, kind)?
            .ok_or_else(|| self.error(key, None, format!("missing; expected {}", kind.accepted())))
    }

    /// An optional string.
    fn text(&self, key: &str, field: &Field) -> Result<Option<String>, RocketFileError> {
        match field.as_ref().map(|v| (v.get_ref(), v.span())) {
            None => Ok(None),
            Some((Scalar::Text(t), _)) => Ok(Some(t.clone())),
            Some((other, span)) => Err(self.error(
                key,
                Some(span),
                format!("got {}; expected a string in quotes", other.describe()),
            )),
        }
    }

    /// An optional choice by name: `from_name` reads it, `options` (every value, with
    /// `name`) are listed when it is not one of them. Both come from the library, so a new
    /// model or integrator needs no change here.
    fn choice<T: Copy>(
        &self,
        key: &str,
        field: &Field,
        options: &[T],
        name: fn(T) -> &'static str,
        from_name: fn(&str) -> Option<T>,
    ) -> Result<Option<T>, RocketFileError> {
        let accepted = options
            .iter()
            .map(|&o| format!("\"{}\"", name(o)))
            .collect::<Vec<_>>()
            .join(", ");
        let Some(value) = field else { return Ok(None) };
        match value.get_ref() {
            Scalar::Text(t) => match from_name(t) {
                Some(o) => Ok(Some(o)),
                None => Err(self.error(
                    key,
                    Some(value.span()),
                    format!("unknown value \"{t}\"; expected one of {accepted}"),
                )),
            },
            other => Err(self.error(
                key,
                Some(value.span()),
                format!("got {}; expected one of {accepted}", other.describe()),
            )),
        }
    }

    fn environment(
        &mut self,
        raw: Option<&RawEnvironment>,
    ) -> Result<Environment, RocketFileError> {
        let d = Environment::default();
        let Some(raw) = raw else { return Ok(d) };
        let env = Environment {
            ambient_pressure: self
                .optional(
                    "environment.ambient_pressure",
                    &raw.ambient_pressure,
                    Quantity::Pressure,
                )?
                .unwrap_or(d.ambient_pressure),
            air_density: self
                .optional(
                    "environment.air_density",
                    &raw.air_density,
                    Quantity::Density,
                )?
                .unwrap_or(d.air_density),
            water_density: self
                .optional(
                    "environment.water_density",
                    &raw.water_density,
                    Quantity::Density,
                )?
                .unwrap_or(d.water_density),
            gravity: self
                .optional("environment.gravity", &raw.gravity, Quantity::Acceleration)?
                .unwrap_or(d.gravity),
            temperature: self
                .optional(
                    "environment.temperature",
                    &raw.temperature,
                    Quantity::Temperature,
                )?
                .unwrap_or(d.temperature),
            heat_capacity_ratio: self
                .optional(
                    "environment.heat_capacity_ratio",
                    &raw.heat_capacity_ratio,
                    Quantity::Dimensionless,
                )?
                .unwrap_or(d.heat_capacity_ratio),
            gas_constant: self
                .optional(
                    "environment.gas_constant",
                    &raw.gas_constant,
                    Quantity::GasConstant,
                )?
                .unwrap_or(d.gas_constant),
        };
        env.validated().map_err(|e| self.rejected(e))
    }

    fn settings(
        &mut self,
        raw: Option<&RawSimulation>,
    ) -> Result<SimulationSettings, RocketFileError> {
        let d = SimulationSettings::default();
        let Some(raw) = raw else { return Ok(d) };
        let settings = SimulationSettings {
            model: self
                .choice(
                    "simulation.model",
                    &raw.model,
                    &ModelKind::ALL,
                    ModelKind::as_str,
                    ModelKind::from_name,
                )?
                .unwrap_or(d.model),
            integrator: self
                .choice(
                    "simulation.integrator",
                    &raw.integrator,
                    &IntegratorKind::ALL,
                    IntegratorKind::as_str,
                    IntegratorKind::from_name,
                )?
                .unwrap_or(d.integrator),
            dt: self
                .optional("simulation.dt", &raw.dt, Quantity::Time)?
                .unwrap_or(d.dt),
            t_max: self
                .optional("simulation.t_max", &raw.t_max, Quantity::Time)?
                .unwrap_or(d.t_max),
            max_steps: self
                .count("simulation.max_steps", &raw.max_steps)?
                .unwrap_or(d.max_steps),
            rtol: self
                .optional("simulation.rtol", &raw.rtol, Quantity::Dimensionless)?
                .or(d.rtol),
            atol: self
                .optional("simulation.atol", &raw.atol, Quantity::Dimensionless)?
                .or(d.atol),
            output_interval: self
                .optional(
                    "simulation.output_interval",
                    &raw.output_interval,
                    Quantity::Time,
                )?
                .or(d.output_interval),
            mends: self.mends(raw.mends.as_ref(), d.mends)?,
            polytropic_exponent: self
                .optional(
                    "simulation.polytropic_exponent",
                    &raw.polytropic_exponent,
                    Quantity::Dimensionless,
                )?
                .or(d.polytropic_exponent),
            quasi_steady_time: self
                .optional(
                    "simulation.quasi_steady_time",
                    &raw.quasi_steady_time,
                    Quantity::Time,
                )?
                .unwrap_or(d.quasi_steady_time),
            // Not a rocket-file key (yet): the library's default.
            analytic_coast: d.analytic_coast,
        };
        settings.validated().map_err(|e| self.rejected(e))
    }

    /// The polytropic exponent may not exceed k, checked here because the library checks
    /// it (it needs the environment) only when a flight starts.
    fn polytropic_within_k(
        &self,
        raw: Option<&RawSimulation>,
        settings: &SimulationSettings,
        env: &Environment,
    ) -> Result<(), RocketFileError> {
        let k = env.heat_capacity_ratio;
        match settings.polytropic_exponent {
            Some(n) if n > k => Err(self.error(
                "simulation.polytropic_exponent",
                raw.and_then(|r| r.polytropic_exponent.as_ref())
                    .map(Spanned::span),
                format!(
                    "the value {} is out of range; expected a number from 1 (isothermal) to \
                     environment.heat_capacity_ratio = {} (adiabatic)",
                    pretty(n),
                    pretty(k)
                ),
            )),
            _ => Ok(()),
        }
    }

    /// `[simulation.mends]`: any subset of the switches named in [`Mends::NAMES`], each
    /// `true` or `false`; the others keep their value in `defaults`.
    fn mends(&self, raw: Option<&RawMends>, defaults: Mends) -> Result<Mends, RocketFileError> {
        let mut mends = defaults;
        let Some(RawMends(entries)) = raw else {
            return Ok(mends);
        };
        for (name, value) in entries {
            let key = format!("simulation.mends.{}", name.get_ref());
            let Some(switch) = mends.get_mut(name.get_ref()) else {
                let names = Mends::NAMES
                    .iter()
                    .map(|n| format!("`{n}`"))
                    .collect::<Vec<_>>()
                    .join(", ");
                return Err(self.error(
                    &key,
                    Some(name.span()),
                    format!(
                        "unknown switch `{}`; expected one of {names} (each true or false)",
                        name.get_ref()
                    ),
                ));
            };
            match value.get_ref() {
                Scalar::Bool(on) => *switch = *on,
                other => {
                    return Err(self.error(
                        &key,
                        Some(value.span()),
                        format!(
                            "got {}; expected true or false (without quotes)",
                            other.describe()
                        ),
                    ))
                }
            }
        }
        Ok(mends)
    }

    /// `[uncertainty]`: each key a parameter path that fits the rocket, each value a
    /// distribution as [`study::distribution`] reads it (`nominal` is the rocket's value).
    fn uncertainty(
        &self,
        raw: Option<&RawUncertainty>,
        scenario: &Scenario,
    ) -> Result<Vec<Uncertain>, RocketFileError> {
        let Some(RawUncertainty(entries)) = raw else {
            return Ok(Vec::new());
        };
        let mut out: Vec<Uncertain> = Vec::new();
        // In the order of their paths, not of the file: the i-th input draws the i-th
        // number of each sample's stream, so a table written in another order (or read
        // from JSON, or a Python dict, whose keys come sorted) must give the same samples.
        let mut entries: Vec<_> = entries.iter().collect();
        entries.sort_by(|a, b| a.0.get_ref().cmp(b.0.get_ref()));
        for (name, value) in entries {
            let key = format!("uncertainty.\"{}\"", name.get_ref());
            let path = ParamPath::parse(name.get_ref())
                .map_err(|e| self.error(&key, Some(name.span()), e.to_string()))?;
            // A `*` path whose stages differ has no nominal value, but may still be drawn.
            let nominal = match scenario.get(&path) {
                Ok(v) => Ok(v),
                Err(e @ ParamError::Differ { .. }) => Err(e.to_string()),
                Err(e) => return Err(self.error(&key, Some(name.span()), e.to_string())),
            };
            let text = match value.get_ref() {
                Scalar::Text(t) => t,
                other => {
                    return Err(self.error(
                        &key,
                        Some(value.span()),
                        format!(
                            "got {}; expected a string: {}",
                            other.describe(),
                            study::DISTRIBUTIONS
                        ),
                    ))
                }
            };
            let distribution = study::distribution(&path, text, nominal)
                .map_err(|e| self.error(&key, Some(value.span()), e))?;
            if out.iter().any(|u| u.variable == Variable::Param(path)) {
                return Err(self.error(&key, Some(name.span()), "given twice".to_owned()));
            }
            out.push(Uncertain {
                variable: Variable::Param(path),
                distribution,
            });
        }
        Ok(out)
    }

    /// An optional whole number >= 0 (`10000000` or `1e7`).
    fn count(&mut self, key: &str, field: &Field) -> Result<Option<u64>, RocketFileError> {
        let Some(value) = field else { return Ok(None) };
        let n = match value.get_ref() {
            Scalar::Integer(i) => u64::try_from(*i).ok(),
            Scalar::Float(f) if f.fract() == 0.0 && *f >= 0.0 && *f < u64::MAX as f64 => {
                Some(*f as u64)
            }
            _ => None,
        };
        match n {
            Some(n) => {
                self.note(key, key, value.span(), None);
                Ok(Some(n))
            }
            None => Err(self.error(
                key,
                Some(value.span()),
                format!(
                    "got {}; expected a whole number >= 1, such as 10000000",
                    value.get_ref().describe()
                ),
            )),
        }
    }

    fn stage_list<'r>(
        &self,
        raw: Option<&'r OneOrMany<RawStage>>,
    ) -> Result<&'r [RawStage], RocketFileError> {
        match raw {
            Some(OneOrMany::Many(stages)) if !stages.is_empty() => Ok(stages),
            Some(OneOrMany::One(_)) => Err(self.error(
                "stage",
                None,
                "write [[stage]] with double brackets (an array of tables, one per stage, \
                 bottom stage first), not [stage]"
                    .into(),
            )),
            _ => Err(self.error(
                "stage",
                None,
                "missing; expected at least one [[stage]] table (bottom stage first)".into(),
            )),
        }
    }

    /// Stage `n` (from 1 at the bottom).
    fn stage(
        &mut self,
        n: usize,
        raw: &RawStage,
        env: &Environment,
    ) -> Result<StageSpec, RocketFileError> {
        let p = format!("stage.{n}");
        let key = |k: &str| format!("{p}.{k}");
        Ok(StageSpec {
            name: self
                .text(&key("name"), &raw.name)?
                .unwrap_or_else(|| format!("stage {n}")),
            dry_mass: self.required(&key("dry_mass"), &raw.dry_mass, Quantity::Mass)?,
            bottle_volume: self.required(
                &key("bottle_volume"),
                &raw.bottle_volume,
                Quantity::Volume,
            )?,
            water_volume: self.required(
                &key("water_volume"),
                &raw.water_volume,
                Quantity::Volume,
            )?,
            pressure: self.pressure(&p, raw, env)?,
            inner_area: self.area(&p, "inner", &raw.inner_area, &raw.inner_diameter)?,
            outer_area: self.area(&p, "outer", &raw.outer_area, &raw.outer_diameter)?,
            nozzle_area: self.area(&p, "nozzle", &raw.nozzle_area, &raw.nozzle_diameter)?,
            drag_coefficient: self.required(
                &key("drag_coefficient"),
                &raw.drag_coefficient,
                Quantity::Dimensionless,
            )?,
            discharge_coefficient: self
                .optional(
                    &key("discharge_coefficient"),
                    &raw.discharge_coefficient,
                    Quantity::Dimensionless,
                )?
                .unwrap_or(StageSpec::DEFAULT_DISCHARGE_COEFFICIENT),
            neck_length: self
                .optional(&key("neck_length"), &raw.neck_length, Quantity::Length)?
                .unwrap_or(StageSpec::DEFAULT_NECK_LENGTH),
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
        match (area, diameter) {
            (Some(_), None) => self.required(&area_key, area, Quantity::Area),
            (None, Some(v)) => {
                let d = self.number(&diameter_key, v, Quantity::Length)?;
                if !(d.is_finite() && d > 0.0) {
                    return Err(self.error(
                        &diameter_key,
                        Some(v.span()),
                        format!("the value {d} m is out of range; expected a diameter > 0 m"),
                    ));
                }
                self.note(&area_key, &diameter_key, v.span(), Some("as π d²/4"));
                Ok(PI * d * d / 4.0)
            }
            (Some(_), Some(v)) => Err(self.error(
                &area_key,
                Some(v.span()),
                format!("both `{area_key}` and `{diameter_key}` are given; expected exactly one"),
            )),
            (None, None) => Err(self.error(
                &area_key,
                None,
                format!(
                    "missing; expected `{area_key}` ({}) or `{diameter_key}` ({})",
                    Quantity::Area.accepted(),
                    Quantity::Length.accepted()
                ),
            )),
        }
    }

    /// The DPs of the check valves, bottom first; checks that their number fits the stages.
    fn valves(
        &mut self,
        raw: Option<&OneOrMany<RawCheckValve>>,
        stages: usize,
    ) -> Result<Vec<f64>, RocketFileError> {
        let count_error = |message: String| Err(self.error("check_valve", None, message));
        let valves: Vec<&RawCheckValve> =
            match (stages, raw) {
                (1, None) => Vec::new(),
                (1, Some(_)) => return count_error(
                    "a single-stage rocket has no check valve; remove the check_valve section, \
                     or add a second [[stage]] above the first"
                        .into(),
                ),
                (2, None) => {
                    return count_error(
                        "missing; a two-stage rocket needs [check_valve] with pressure_difference \
                     (the DP at which the stages separate)"
                            .into(),
                    )
                }
                (2, Some(OneOrMany::One(v))) => vec![v],
                (n, Some(OneOrMany::Many(v))) if v.len() + 1 == n => v.iter().collect(),
                (n, Some(OneOrMany::One(_))) => {
                    return count_error(format!(
                    "{n} stages need {} check valves; write one [[check_valve]] table per pair \
                     of stages (bottom first), not a single [check_valve] table",
                    n - 1
                ))
                }
                (n, Some(OneOrMany::Many(v))) => {
                    return count_error(format!(
                    "{n} stages need {} check valve(s), one per pair of stages (bottom first); \
                     found {} [[check_valve]] tables",
                    n - 1,
                    v.len()
                ))
                }
                (n, None) => {
                    return count_error(format!(
                        "missing; {n} stages need {} [[check_valve]] tables with \
                     pressure_difference, one per pair of stages (bottom first)",
                        n - 1
                    ))
                }
            };
        let single = valves.len() == 1;
        valves
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let key = if single {
                    "check_valve.pressure_difference".to_owned()
                } else {
                    format!("check_valve.{}.pressure_difference", i + 1)
                };
                self.required(&key, &v.pressure_difference, Quantity::Pressure)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{parse, LoadedRocket, RocketFileError};

    /// A valid single-stage file in plain SI.
    const ONE: &str = "[[stage]]\n\
        dry_mass = 0.1\n\
        bottle_volume = 0.002\n\
        water_volume = 0.0007\n\
        pressure = 500000\n\
        inner_area = 0.008\n\
        outer_area = 0.0082\n\
        nozzle_area = 0.00036\n\
        drag_coefficient = 0.5\n";

    /// A valid two-stage file in plain SI.
    fn two() -> String {
        format!(
            "{ONE}{}[check_valve]\npressure_difference = 200000\n",
            ONE.replace("0.008\n", "0.0081\n")
        )
    }

    fn ok(text: &str) -> LoadedRocket {
        parse(text, "dir/t.toml").unwrap_or_else(|e| panic!("{e}"))
    }

    fn stage1(text: &str) -> StageSpec {
        ok(text).rocket.stages()[0].spec().clone()
    }

    /// Asserts that `text` fails on `key` and that the message names the file, the key and
    /// every one of `needles`.
    fn fails(text: &str, key: &str, needles: &[&str]) -> RocketFileError {
        let e = parse(text, "dir/t.toml").expect_err(key);
        let shown = e.to_string();
        assert_eq!(e.key.as_deref(), Some(key), "{shown}");
        assert!(shown.starts_with("dir/t.toml"), "{shown}");
        assert!(shown.contains(key), "{shown}");
        for n in needles {
            assert!(shown.contains(n), "`{n}` not in: {shown}");
        }
        e
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs()
    }

    #[test]
    fn defaults_fill_every_missing_section_and_key() {
        let l = ok(ONE);
        assert_eq!(l.environment, Environment::default());
        assert_eq!(l.settings, SimulationSettings::default());
        assert_eq!(l.rocket.name(), "t");
        assert_eq!(l.rocket.stages()[0].name(), "stage 1");
        assert!(l.rocket.valves().is_empty());
        let l = ok(&format!("[environment]\n[simulation]\n{}", two()));
        assert_eq!(l.environment, Environment::default());
        assert_eq!(l.settings, SimulationSettings::default());
        assert_eq!(l.rocket.stages()[1].name(), "stage 2");
        let spec = l.rocket.stages()[1].spec();
        assert_eq!(spec.discharge_coefficient, 1.0);
        assert_eq!(spec.neck_length, 0.0);
        assert_eq!(parse(ONE, "").unwrap().rocket.name(), "rocket");
        assert_eq!(parse(ONE, "-").unwrap().rocket.name(), "rocket");
        assert_eq!(
            parse(&format!("name = \"Mine\"\n{ONE}"), "x.toml")
                .unwrap()
                .rocket
                .name(),
            "Mine"
        );
    }

    #[test]
    fn every_environment_and_simulation_key_is_read() {
        let text = format!(
            "[environment]\nambient_pressure = \"1 bar\"\nair_density = \"1.2 kg/m3\"\n\
             water_density = \"1 g/cm3\"\ngravity = \"9.8 m/s2\"\ntemperature = 300\n\
             heat_capacity_ratio = 1.3\ngas_constant = \"296.8 J/(kg K)\"\n\
             [simulation]\nmodel = \"chang-weng\"\nintegrator = \"euler\"\ndt = \"1 ms\"\n\
             t_max = \"30 s\"\nmax_steps = 1e6\nrtol = 1e-7\natol = 1e-10\n\
             output_interval = \"20 ms\"\npolytropic_exponent = 1.25\n\
             quasi_steady_time = \"2 ms\"\n\
             [simulation.mends]\nunsteady_outflow = false\n{ONE}"
        );
        let l = ok(&text);
        let env = l.environment;
        assert_eq!(env.ambient_pressure, 1e5);
        assert_eq!(env.air_density, 1.2);
        assert_eq!(env.water_density, 1000.0);
        assert_eq!(env.gravity, 9.8);
        assert_eq!(env.temperature, 300.0);
        assert_eq!(env.heat_capacity_ratio, 1.3);
        assert_eq!(env.gas_constant, 296.8);
        let s = l.settings;
        assert_eq!(s.model, ModelKind::ChangWeng);
        assert_eq!(s.integrator, IntegratorKind::Euler);
        assert_eq!(s.dt, 0.001);
        assert_eq!(s.t_max, 30.0);
        assert_eq!(s.max_steps, 1_000_000);
        assert_eq!(s.rtol, Some(1e-7));
        assert_eq!(s.atol, Some(1e-10));
        assert_eq!(s.output_interval, Some(0.02));
        assert_eq!(s.polytropic_exponent, Some(1.25));
        assert_eq!(s.quasi_steady_time, 0.002);
        assert_eq!(
            s.mends,
            Mends {
                unsteady_outflow: false,
                ..Mends::ALL_ON
            }
        );
        let l = ok(&format!("[simulation]\nmax_steps = 200000\n{ONE}"));
        assert_eq!(l.settings.max_steps, 200_000);
    }

    #[test]
    fn gauge_pressure_is_above_ambient_and_pressure_is_absolute() {
        let gauge = ONE.replace("pressure = 500000", "gauge_pressure = \"90 psi\"");
        assert!(close(
            stage1(&gauge).pressure,
            101_325.0 + 620_528.156_385_12
        ));
        let low_ambient = format!("[environment]\nambient_pressure = \"90 kPa\"\n{gauge}");
        assert!(close(
            stage1(&low_ambient).pressure,
            90_000.0 + 620_528.156_385_12
        ));
        let abs = ONE.replace("pressure = 500000", "pressure = \"8 atm\"");
        assert_eq!(stage1(&abs).pressure, 810_600.0);
        // Exactly ambient is allowed (an air-less stage that does nothing).
        let ambient = ONE.replace("pressure = 500000", "gauge_pressure = 0");
        assert_eq!(stage1(&ambient).pressure, 101_325.0);
    }

    #[test]
    fn diameters_become_areas() {
        let text = ONE
            .replace("inner_area = 0.008", "inner_diameter = \"101.4 mm\"")
            .replace("outer_area = 0.0082", "outer_diameter = \"10.2 cm\"")
            .replace("nozzle_area = 0.00036", "nozzle_diameter = 0.0216");
        let s = stage1(&text);
        assert!(close(s.inner_area, PI * 0.1014 * 0.1014 / 4.0));
        assert!(close(s.outer_area, PI * 0.102 * 0.102 / 4.0));
        assert!(close(s.nozzle_area, PI * 0.0216 * 0.0216 / 4.0));
        assert!((s.nozzle_area - 3.664_353_671e-4).abs() < 1e-13);
    }

    #[test]
    fn pairs_need_exactly_one_key() {
        let both = ONE.replace(
            "pressure = 500000",
            "pressure = 500000\ngauge_pressure = \"60 psi\"",
        );
        fails(
            &both,
            "stage.1.pressure",
            &["stage.1.gauge_pressure", "exactly one"],
        );
        let neither = ONE.replace("pressure = 500000\n", "");
        fails(
            &neither,
            "stage.1.pressure",
            &["stage.1.gauge_pressure", "missing", "psi"],
        );
        let both = ONE.replace(
            "nozzle_area = 0.00036",
            "nozzle_area = 1\nnozzle_diameter = 1",
        );
        fails(
            &both,
            "stage.1.nozzle_area",
            &["stage.1.nozzle_diameter", "exactly one"],
        );
        let neither = ONE.replace("inner_area = 0.008\n", "");
        fails(
            &neither,
            "stage.1.inner_area",
            &["stage.1.inner_diameter", "missing", "mm"],
        );
        let neither = ONE.replace("outer_area = 0.0082\n", "");
        fails(&neither, "stage.1.outer_area", &["stage.1.outer_diameter"]);
    }

    #[test]
    fn missing_required_keys_are_named() {
        for key in [
            "dry_mass",
            "bottle_volume",
            "water_volume",
            "drag_coefficient",
        ] {
            let text: String = ONE
                .lines()
                .filter(|l| !l.starts_with(key))
                .map(|l| format!("{l}\n"))
                .collect();
            fails(&text, &format!("stage.1.{key}"), &["missing", "expected"]);
            let text = format!("{ONE}{text}[check_valve]\npressure_difference = 1\n");
            fails(&text, &format!("stage.2.{key}"), &["missing"]);
        }
        fails("", "stage", &["missing", "[[stage]]"]);
        fails("name = \"x\"\n[environment]\n", "stage", &["[[stage]]"]);
        let e = fails(
            &two().replace("pressure_difference = 200000\n", ""),
            "check_valve.pressure_difference",
            &["missing", "atm"],
        );
        assert!(e.position.is_none());
    }

    #[test]
    fn wrong_units_and_types_are_named_with_what_is_accepted() {
        let e = fails(
            &ONE.replace("dry_mass = 0.1", "dry_mass = \"3 L\""),
            "stage.1.dry_mass",
            &["\"3 L\"", "unit of volume", "kg, g"],
        );
        assert_eq!(e.position.map(|p| (p.line, p.column)), Some((2, 12)));
        fails(
            &ONE.replace("dry_mass = 0.1", "dry_mass = \"3 stone\""),
            "stage.1.dry_mass",
            &["unknown unit `stone`", "kg, g"],
        );
        fails(
            &ONE.replace("dry_mass = 0.1", "dry_mass = true"),
            "stage.1.dry_mass",
            &["a boolean", "kg, g"],
        );
        fails(
            &ONE.replace("drag_coefficient = 0.5", "drag_coefficient = \"0.5 Pa\""),
            "stage.1.drag_coefficient",
            &["unit of pressure", "without a unit"],
        );
        fails(
            &ONE.replace("nozzle_area = 0.00036", "nozzle_diameter = \"21.6 mm2\""),
            "stage.1.nozzle_diameter",
            &["unit of area", "mm"],
        );
        fails(
            &ONE.replace("water_volume = 0.0007", "water_volume = [1, 2]"),
            "stage.1.water_volume",
            &["an array", "mL"],
        );
        fails(
            &format!("[environment]\ntemperature = \"25 F\"\n{ONE}"),
            "environment.temperature",
            &["unknown unit `F`", "K, C"],
        );
        fails(
            &format!("[environment]\ngravity = {{ x = 1 }}\n{ONE}"),
            "environment.gravity",
            &["a table", "m/s2"],
        );
        fails(
            &format!("[simulation]\ndt = \"5 mm\"\n{ONE}"),
            "simulation.dt",
            &["unit of length", "s, ms"],
        );
        fails(
            &format!("[simulation]\nmax_steps = \"many\"\n{ONE}"),
            "simulation.max_steps",
            &["whole number"],
        );
        fails(
            &format!("[simulation]\nmax_steps = -5\n{ONE}"),
            "simulation.max_steps",
            &["whole number"],
        );
        fails(&format!("name = 3\n{ONE}"), "name", &["a string"]);
        fails(
            &ONE.replace("[[stage]]\n", "[[stage]]\nname = false\n"),
            "stage.1.name",
            &["a string"],
        );
        fails(
            &two().replace(
                "pressure_difference = 200000",
                "pressure_difference = \"2 L\"",
            ),
            "check_valve.pressure_difference",
            &["unit of volume", "psi"],
        );
    }

    #[test]
    fn every_model_and_integrator_is_accepted_by_name() {
        for model in ModelKind::ALL {
            for integrator in IntegratorKind::ALL {
                let l = ok(&format!(
                    "[simulation]\nmodel = \"{}\"\nintegrator = \"{}\"\n{ONE}",
                    model.as_str(),
                    integrator.as_str()
                ));
                assert_eq!(l.settings.model, model);
                assert_eq!(l.settings.integrator, integrator);
            }
        }
        let l = ok(&format!(
            "[simulation]\nmodel = \"refined\"\nintegrator = \"dopri5\"\n{ONE}"
        ));
        assert_eq!(l.settings.model, ModelKind::Refined);
        assert_eq!(l.settings.integrator, IntegratorKind::Dopri5);
    }

    #[test]
    fn unknown_choices_list_what_is_accepted() {
        fails(
            &format!("[simulation]\nmodel = \"prusa\"\n{ONE}"),
            "simulation.model",
            &["\"prusa\"", "\"chang-weng\", \"refined\""],
        );
        fails(
            &format!("[simulation]\nmodel = \"Refined\"\n{ONE}"),
            "simulation.model",
            &["unknown value \"Refined\""],
        );
        fails(
            &format!("[simulation]\nintegrator = \"rk4\"\n{ONE}"),
            "simulation.integrator",
            &["\"rk4\"", "\"euler\", \"dopri5\""],
        );
        fails(
            &format!("[simulation]\nintegrator = 4\n{ONE}"),
            "simulation.integrator",
            &["integer 4", "\"euler\", \"dopri5\""],
        );
    }

    #[test]
    fn new_simulation_keys_take_units_and_defaults() {
        let d = SimulationSettings::default();
        let s = ok(ONE).settings;
        // Not set: the model's default.
        assert_eq!((s.rtol, s.atol), (None, None));
        assert_eq!(s.tolerances(), (7e-6, 7e-6));
        assert_eq!(s.output_interval, None);
        assert_eq!(s.polytropic_exponent, None);
        assert_eq!(
            s.quasi_steady_time,
            SimulationSettings::DEFAULT_QUASI_STEADY_TIME
        );
        assert_eq!(s.mends, Mends::ALL_ON);
        let s = ok(&format!(
            "[simulation]\nrtol = 1e-6\natol = \"1e-9\"\noutput_interval = \"10 ms\"\n\
             polytropic_exponent = 1.2\nquasi_steady_time = \"0.5 ms\"\n{ONE}"
        ))
        .settings;
        assert_eq!(s.rtol, Some(1e-6));
        assert_eq!(s.atol, Some(1e-9));
        assert_eq!(s.output_interval, Some(0.01));
        assert_eq!(s.polytropic_exponent, Some(1.2));
        assert_eq!(s.quasi_steady_time, 0.0005);
        assert_eq!(
            SimulationSettings {
                rtol: d.rtol,
                atol: d.atol,
                output_interval: None,
                polytropic_exponent: None,
                quasi_steady_time: d.quasi_steady_time,
                ..s
            },
            d
        );
        // Plain numbers are SI seconds; integers are numbers.
        let s = ok(&format!(
            "[simulation]\noutput_interval = 1\nquasi_steady_time = 0\n\
             polytropic_exponent = 1\n{ONE}"
        ))
        .settings;
        assert_eq!(s.output_interval, Some(1.0));
        assert_eq!(s.quasi_steady_time, 0.0);
        assert_eq!(s.polytropic_exponent, Some(1.0));
    }

    #[test]
    fn new_stage_and_environment_keys_take_units_and_defaults() {
        let s = stage1(ONE);
        assert_eq!(
            s.discharge_coefficient,
            StageSpec::DEFAULT_DISCHARGE_COEFFICIENT
        );
        assert_eq!(s.neck_length, StageSpec::DEFAULT_NECK_LENGTH);
        let with = |extra: &str| ONE.replace("[[stage]]\n", &format!("[[stage]]\n{extra}\n"));
        let s = stage1(&with(
            "discharge_coefficient = 0.9\nneck_length = \"25 mm\"",
        ));
        assert_eq!(s.discharge_coefficient, 0.9);
        assert!(close(s.neck_length, 0.025));
        let s = stage1(&with("discharge_coefficient = 1\nneck_length = 0.03"));
        assert_eq!(s.discharge_coefficient, 1.0);
        assert_eq!(s.neck_length, 0.03);
        assert_eq!(stage1(&with("neck_length = \"2 cm\"")).neck_length, 0.02);
        // Each stage has its own.
        let l = ok(&two().replacen(
            "drag_coefficient = 0.5\n",
            "drag_coefficient = 0.5\ndischarge_coefficient = 0.8\n",
            1,
        ));
        assert_eq!(l.rocket.stages()[0].discharge_coefficient(), 0.8);
        assert_eq!(l.rocket.stages()[1].discharge_coefficient(), 1.0);

        assert_eq!(ok(ONE).environment.gas_constant, 287.05);
        for text in [
            "296.8",
            "\"296.8\"",
            "\"296.8 J/(kg K)\"",
            "\"296.8 J/kg/K\"",
        ] {
            let l = ok(&format!("[environment]\ngas_constant = {text}\n{ONE}"));
            assert_eq!(l.environment.gas_constant, 296.8, "{text}");
            assert_eq!(
                Environment {
                    gas_constant: 287.05,
                    ..l.environment
                },
                Environment::default()
            );
        }
    }

    #[test]
    fn mends_take_any_subset_of_the_switches() {
        let mends = |table: &str| {
            ok(&format!(
                "[simulation]\nmodel = \"refined\"\n[simulation.mends]\n{table}{ONE}"
            ))
            .settings
            .mends
        };
        assert_eq!(mends(""), Mends::ALL_ON);
        for name in Mends::NAMES {
            let m = mends(&format!("{name} = false\n"));
            for other in Mends::NAMES {
                assert_eq!(m.get(other), Some(other != name), "{name} off: {other}");
            }
            assert_eq!(mends(&format!("{name} = true\n")), Mends::ALL_ON);
        }
        let all_off: String = Mends::NAMES
            .iter()
            .map(|n| format!("{n} = false\n"))
            .collect();
        let m = mends(&all_off);
        assert!(
            Mends::NAMES.iter().all(|n| m.get(n) == Some(false)),
            "{m:?}"
        );
        let m = mends("air_mass = false\nexact_separation = false\n");
        assert!(!m.air_mass && !m.exact_separation);
        assert!(m.no_jet_pressure_thrust && m.unsteady_outflow && m.discharge_coefficient);
        assert!(m.polytropic_gas && m.compressible_air_phase);
        // Dotted keys and inline tables are the same table.
        let l = ok(&format!(
            "[simulation]\nmends.polytropic_gas = false\n{ONE}"
        ));
        assert!(!l.settings.mends.polytropic_gas);
        let l = ok(&format!(
            "[simulation]\nmends = {{ air_mass = false }}\n{ONE}"
        ));
        assert!(!l.settings.mends.air_mass && l.settings.mends.polytropic_gas);
    }

    #[test]
    fn bad_mends_name_the_switch() {
        let e = fails(
            &format!("[simulation.mends]\nair_mass = false\nwings = true\n{ONE}"),
            "simulation.mends.wings",
            &["unknown switch `wings`", "true or false"],
        );
        for name in Mends::NAMES {
            assert!(e.message.contains(&format!("`{name}`")), "{name}: {e}");
        }
        assert_eq!(e.position.map(|p| (p.line, p.column)), Some((3, 1)));
        let e = fails(
            &format!("[simulation.mends]\nair_mass = \"false\"\n{ONE}"),
            "simulation.mends.air_mass",
            &["the string \"false\"", "true or false"],
        );
        assert_eq!(e.position.map(|p| (p.line, p.column)), Some((2, 12)));
        fails(
            &format!("[simulation.mends]\npolytropic_gas = 0\n{ONE}"),
            "simulation.mends.polytropic_gas",
            &["the integer 0", "true or false"],
        );
        fails(
            &format!("[simulation.mends]\nunsteady_outflow = [true]\n{ONE}"),
            "simulation.mends.unsteady_outflow",
            &["an array", "true or false"],
        );
        fails(
            &format!("[simulation]\nmends = true\n{ONE}"),
            "simulation.mends",
            &["[simulation.mends]"],
        );
        // A switch is not a key of [simulation] itself.
        fails(
            &format!("[simulation]\nair_mass = false\n{ONE}"),
            "simulation.air_mass",
            &["unknown key `air_mass`", "`mends`"],
        );
    }

    #[test]
    fn bad_new_values_name_their_key() {
        let sim = |body: &str| format!("[simulation]\n{body}\n{ONE}");
        let stage = |body: &str| ONE.replace("[[stage]]\n", &format!("[[stage]]\n{body}\n"));
        // Wrong units and types.
        fails(
            &sim("rtol = \"1e-6 s\""),
            "simulation.rtol",
            &["unit of time", "without a unit"],
        );
        fails(&sim("atol = true"), "simulation.atol", &["a boolean"]);
        fails(
            &sim("output_interval = \"5 mm\""),
            "simulation.output_interval",
            &["unit of length", "s, ms"],
        );
        fails(
            &sim("polytropic_exponent = \"1.2 K\""),
            "simulation.polytropic_exponent",
            &["unit of temperature", "without a unit"],
        );
        fails(
            &sim("quasi_steady_time = \"soon\""),
            "simulation.quasi_steady_time",
            &["does not start with a number", "s, ms"],
        );
        fails(
            &stage("discharge_coefficient = \"0.9 m\""),
            "stage.1.discharge_coefficient",
            &["unit of length", "without a unit"],
        );
        fails(
            &stage("neck_length = \"3 L\""),
            "stage.1.neck_length",
            &["unit of volume", "m, cm, mm"],
        );
        fails(
            &format!("[environment]\ngas_constant = \"287 Pa\"\n{ONE}"),
            "environment.gas_constant",
            &["unit of pressure", "J/(kg K)"],
        );
        // Out of range: the library's rules, pointed at the key.
        fails(
            &sim("rtol = 0.5"),
            "simulation.rtol",
            &["0.5", "1e-14 to 1e-2"],
        );
        fails(&sim("atol = 0"), "simulation.atol", &["1e-14 to 1e-2"]);
        let e = fails(
            &sim("output_interval = \"0 ms\""),
            "simulation.output_interval",
            &["> 0"],
        );
        assert_eq!(e.position.map(|p| p.line), Some(2));
        fails(
            &sim("polytropic_exponent = 0.9"),
            "simulation.polytropic_exponent",
            &["0.9", "isothermal"],
        );
        fails(
            &sim("quasi_steady_time = -1"),
            "simulation.quasi_steady_time",
            &["-1", ">= 0"],
        );
        fails(
            &stage("discharge_coefficient = 1.5"),
            "stage.1.discharge_coefficient",
            &["1.5", "<= 1"],
        );
        fails(
            &stage("discharge_coefficient = 0"),
            "stage.1.discharge_coefficient",
            &["> 0"],
        );
        let e = fails(
            &stage("neck_length = \"-1 mm\""),
            "stage.1.neck_length",
            &["-0.001", ">= 0"],
        );
        assert_eq!(e.position.map(|p| p.line), Some(2));
        fails(
            &format!("[environment]\ngas_constant = -287\n{ONE}"),
            "environment.gas_constant",
            &["-287", "> 0"],
        );
        // n may not exceed k: checked against the file's own k.
        let e = fails(
            &format!(
                "[environment]\nheat_capacity_ratio = 1.3\n{}",
                sim("polytropic_exponent = 1.35")
            ),
            "simulation.polytropic_exponent",
            &["1.35", "environment.heat_capacity_ratio = 1.3"],
        );
        assert_eq!(e.position.map(|p| p.line), Some(4));
        let l = ok(&format!(
            "[environment]\nheat_capacity_ratio = 1.66\n{}",
            sim("polytropic_exponent = 1.6")
        ));
        assert_eq!(l.settings.polytropic_exponent, Some(1.6));
    }

    #[test]
    fn library_rejections_keep_the_field_value_and_range() {
        let e = fails(
            &format!("{ONE}{}", two().split_at(ONE.len()).1).replace(
                "nozzle_area = 0.00036\ndrag_coefficient = 0.5\n[check",
                "nozzle_area = 0.01\ndrag_coefficient = 0.5\n[check",
            ),
            "stage.2.nozzle_area",
            &["0.01", "less than inner_area"],
        );
        assert!(e.position.is_some());
        let e = fails(
            &ONE.replace("nozzle_area = 0.00036", "nozzle_diameter = \"200 mm\""),
            "stage.1.nozzle_area",
            &[
                "stage.1.nozzle_diameter",
                "π d²/4",
                "0.0314159265359",
                "less than inner_area",
            ],
        );
        assert_eq!(e.position.map(|p| p.line), Some(8));
        fails(
            &ONE.replace("water_volume = 0.0007", "water_volume = \"3 L\""),
            "stage.1.water_volume",
            &["0.003", "less than bottle_volume"],
        );
        fails(
            &format!("[environment]\ntemperature = \"-300 C\"\n{ONE}"),
            "environment.temperature",
            &["-26.85", "> 0 K"],
        );
        fails(
            &format!("[environment]\nheat_capacity_ratio = 2\n{ONE}"),
            "environment.heat_capacity_ratio",
            &["5/3"],
        );
        fails(
            &format!("[simulation]\ndt = 2\n{ONE}"),
            "simulation.dt",
            &["the value 2 ", "<= 1 s"],
        );
        fails(
            &format!("[simulation]\nmax_steps = 0\n{ONE}"),
            "simulation.max_steps",
            &["at least 1"],
        );
        fails(
            &two().replace("pressure_difference = 200000", "pressure_difference = -1"),
            "check_valve.pressure_difference",
            &["-1", ">= 0 Pa"],
        );
        // The upper stage cannot hold less than the lower one.
        let text = two();
        let at = text.rfind("pressure = 500000").unwrap();
        let text = format!("{}pressure = 400000{}", &text[..at], &text[at + 17..]);
        fails(&text, "stage.2.pressure", &["400000", "stage 1 below it"]);
    }

    #[test]
    fn pressure_below_ambient_is_caught_here() {
        fails(
            &ONE.replace("pressure = 500000", "pressure = \"0.5 atm\""),
            "stage.1.pressure",
            &[
                "50662.5 Pa",
                "ambient_pressure = 101325 Pa",
                "gauge_pressure",
            ],
        );
        fails(
            &ONE.replace("pressure = 500000", "gauge_pressure = \"-1 psi\""),
            "stage.1.gauge_pressure",
            &[
                "-6894.75729317 Pa",
                "94430.2427068 Pa absolute",
                "gauge pressure >= 0",
            ],
        );
        fails(
            &format!("[environment]\nambient_pressure = \"6 bar\"\n{ONE}"),
            "stage.1.pressure",
            &["below environment.ambient_pressure = 600000 Pa"],
        );
        fails(
            &ONE.replace("pressure = 500000", "pressure = nan"),
            "stage.1.pressure",
            &["NaN"],
        );
        fails(
            &ONE.replace("inner_area = 0.008", "inner_diameter = -0.1"),
            "stage.1.inner_diameter",
            &["diameter > 0"],
        );
    }

    #[test]
    fn check_valves_must_fit_the_stages() {
        fails(
            &format!("{ONE}[check_valve]\npressure_difference = 1\n"),
            "check_valve",
            &["single-stage", "no check valve"],
        );
        fails(
            &two().replace("[check_valve]\npressure_difference = 200000\n", ""),
            "check_valve",
            &["missing", "two-stage", "pressure_difference"],
        );
        let three = |valves: &str| format!("{ONE}{ONE}{ONE}{valves}");
        let l = ok(&three(
            "[[check_valve]]\npressure_difference = \"1 atm\"\n\
             [[check_valve]]\npressure_difference = \"2 atm\"\n",
        ));
        let dps: Vec<f64> = l
            .rocket
            .valves()
            .iter()
            .map(|v| v.pressure_difference())
            .collect();
        assert_eq!(dps, [101_325.0, 202_650.0]);
        assert_eq!(l.rocket.stages()[2].name(), "stage 3");
        fails(
            &three("[check_valve]\npressure_difference = 1\n"),
            "check_valve",
            &["3 stages need 2", "[[check_valve]]"],
        );
        fails(
            &three("[[check_valve]]\npressure_difference = 1\n"),
            "check_valve",
            &["found 1"],
        );
        fails(&three(""), "check_valve", &["missing", "3 stages need 2"]);
        fails(
            &three("[[check_valve]]\npressure_difference = 1\n[[check_valve]]\n"),
            "check_valve.2.pressure_difference",
            &["missing"],
        );
        fails(
            &three(
                "[[check_valve]]\npressure_difference = 1\n\
                 [[check_valve]]\npressure_difference = -2\n",
            ),
            "check_valve.2.pressure_difference",
            &["-2", ">= 0 Pa"],
        );
        // Two stages may use either form.
        let l = ok(&two().replace("[check_valve]", "[[check_valve]]"));
        assert_eq!(l.rocket.valves()[0].pressure_difference(), 200_000.0);
    }

    #[test]
    fn unknown_keys_and_bad_shapes_are_named() {
        fails(
            &format!("{ONE}colour = \"red\"\n"),
            "stage.1.colour",
            &["unknown key `colour`", "drag_coefficient"],
        );
        let e = fails(
            &format!("{}colour = \"red\"\n", two()),
            "check_valve.colour",
            &["unknown key `colour`", "pressure_difference"],
        );
        assert_eq!(e.position.map(|p| p.line), Some(21));
        let text = two().replacen(
            "drag_coefficient = 0.5\n",
            "drag_coefficient = 0.5\ncd = 1\n",
            2,
        );
        let text = text.replacen("cd = 1\n", "", 1);
        fails(&text, "stage.2.cd", &["unknown key `cd`"]);
        fails(
            &format!("stages = 2\n{ONE}"),
            "stages",
            &["unknown key `stages`", "`stage`", "`check_valve`"],
        );
        fails(
            &format!("[environment]\npressure = 1\n{ONE}"),
            "environment.pressure",
            &["unknown key `pressure`", "ambient_pressure"],
        );
        fails(
            &format!("[simulation]\nsteps = 1\n{ONE}"),
            "simulation.steps",
            &["unknown key `steps`", "max_steps"],
        );
        fails(
            &format!("environment = 3\n{ONE}"),
            "environment",
            &["a table"],
        );
        fails(
            &ONE.replace("[[stage]]", "[stage]"),
            "stage",
            &["[[stage]]", "double brackets"],
        );
        fails("stage = 3\n", "stage", &["array of tables"]);
    }
}
