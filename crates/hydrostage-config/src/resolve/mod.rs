//! The rocket file resolved: one validating function from the raw structs to the library's
//! types. Units are converted to SI here (through [`units`](super::units)), gauge pressures
//! made absolute, diameters turned into areas and defaults filled in.
//!
//! One file per part of the file: [`stages`] (the `[[stage]]` tables), [`parachute`] (a
//! stage's `[stage.parachute]`), [`valves`] (the check valves), [`launcher`] (the pad, its
//! rail and the launch tube), [`environment`] (with its `[environment.wind]`),
//! [`simulation`] (`[simulation]` and its `[simulation.mends]`) and [`uncertainty`];
//! [`values`] reads one value of any kind (a quantity with its unit, a string, a choice by
//! name, a count).

mod environment;
mod launcher;
mod parachute;
mod simulation;
mod stages;
#[cfg(test)]
mod tests;
mod uncertainty;
mod values;
mod valves;

use std::ops::Range;
use std::path::Path;

use hydrostage::studies::Scenario;
use hydrostage::{Rocket, ValidationError};

use super::error::{number, RocketFileError, Source};
use super::loaded::LoadedRocket;
use super::raw::RawFile;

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
    let chutes = stages
        .iter()
        .enumerate()
        .map(|(i, s)| {
            s.parachute
                .as_ref()
                .map(|p| r.parachute(i + 1, p))
                .transpose()
        })
        .collect::<Result<Vec<_>, _>>()?;
    let dps = r.valves(raw.check_valve.as_ref(), stages.len())?;
    let rocket = Rocket::from_specs(name, specs, &dps).map_err(|e| r.rejected(e))?;
    let rocket = r.with_parachutes(rocket, chutes)?;
    let rocket = r.launcher(raw.launcher.as_ref(), rocket)?;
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
    number(format!("{value:.11e}").parse::<f64>().unwrap_or(value))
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
    /// Whether the field is an angle (in radians, most likely written in degrees).
    angle: bool,
}

/// Reads one rocket file: its source, for the errors, and where each value read so far
/// came from, for the library's rejections.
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
            angle: false,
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
        let value = match origin {
            Some(o) if o.angle => format!(
                "{} rad (= {}°)",
                pretty(e.value),
                pretty(e.value.to_degrees())
            ),
            _ => format!("{} (in SI units)", pretty(e.value)),
        };
        self.error(
            &e.field,
            origin.map(|o| o.span.clone()),
            format!(
                "the value {value}{from} is out of range; expected {}",
                e.allowed
            ),
        )
    }
}
