//! The property every input must keep, and the kind of an error (for the corpus).
//!
//! The reader (`parse` for TOML, `parse_json` for JSON) returns `Ok` or an error; it never
//! panics. An error names a key (`stage.2.nozzle_area`) or, for TOML, says where the syntax
//! broke (a line and column inside the text); a JSON value that is not an object at all is the
//! one error that can do neither, and says that a rocket is an object. Every error displays in
//! at most [`MAX_ERROR_CHARS`] characters, however long the input. An `Ok` rocket's every
//! number is finite, and the rocket written back by `resolved_toml` reads back to itself.

use std::panic::{catch_unwind, AssertUnwindSafe};

use hydrostage::physics::wind::WindProfile;
use hydrostage::studies::Distribution;
use hydrostage::Deploy;
use hydrostage_config::{parse, parse_json, resolved_toml, LoadedRocket, RocketFileError};

/// The name every input is read under (errors must name it as their file).
pub const SOURCE: &str = "fuzz.toml";

/// The longest an error may display, in characters. `readable` (`src/error.rs`) cuts a key
/// and a message each to at most about 900 characters (a word past 120, a quoted stretch past
/// 240, the whole past 900), and the file name here is short: 2 000 holds any error with room
/// to spare, and nothing near the size of a huge input.
pub const MAX_ERROR_CHARS: usize = 2_000;

/// One input of the reader.
#[derive(Clone)]
pub enum Input {
    /// A rocket file's text, read by `parse`.
    Toml(String),
    /// A rocket as JSON, read by `parse_json`.
    Json(serde_json::Value),
}

impl Input {
    /// The input as the text of a corpus file.
    pub fn text(&self) -> String {
        match self {
            Self::Toml(t) => t.clone(),
            Self::Json(v) => v.to_string(),
        }
    }

    /// The extension of its corpus file.
    pub fn extension(&self) -> &'static str {
        match self {
            Self::Toml(_) => "toml",
            Self::Json(_) => "json",
        }
    }
}

/// Shows at most the first 2 000 characters of the input (a failing case is written out in
/// full by the runner instead).
impl std::fmt::Debug for Input {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let text = self.text();
        let n = text.chars().count();
        let shown: String = text.chars().take(2_000).collect();
        let more = if n > 2_000 {
            format!(" … ({} more characters)", n - 2_000)
        } else {
            String::new()
        };
        write!(f, "{}({shown:?}{more})", self.extension())
    }
}

/// What the reader made of an input that kept the property.
#[derive(Debug)]
pub enum Outcome {
    /// A rocket.
    Ok,
    /// An error that names what it is about.
    Error(RocketFileError),
}

/// Reads `input` and checks the property; `Err` says how it was broken.
pub fn check(input: &Input) -> Result<Outcome, String> {
    let read = catch_unwind(AssertUnwindSafe(|| match input {
        Input::Toml(text) => parse(text, SOURCE),
        Input::Json(value) => parse_json(value, SOURCE),
    }))
    .map_err(|p| format!("the reader panicked: {}", panic_message(&*p)))?;
    match read {
        Ok(loaded) => {
            all_finite(&loaded)?;
            reads_back(&loaded)?;
            Ok(Outcome::Ok)
        }
        Err(e) => {
            names_what_it_is_about(input, &e)?;
            Ok(Outcome::Error(e))
        }
    }
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".to_owned())
}

fn all_finite(loaded: &LoadedRocket) -> Result<(), String> {
    let mut numbers: Vec<(String, f64)> = Vec::new();
    for (i, s) in loaded.rocket.stages().iter().enumerate() {
        let n = i + 1;
        for (what, v) in [
            ("dry_mass", s.dry_mass()),
            ("bottle_volume", s.bottle_volume()),
            ("water_volume", s.water_volume()),
            ("air_volume", s.air_volume()),
            ("pressure", s.pressure()),
            ("inner_area", s.inner_area()),
            ("outer_area", s.outer_area()),
            ("nozzle_area", s.nozzle_area()),
            ("area_ratio", s.area_ratio()),
            ("drag_coefficient", s.drag_coefficient()),
            ("discharge_coefficient", s.discharge_coefficient()),
            ("neck_length", s.neck_length()),
        ] {
            numbers.push((format!("stage.{n}.{what}"), v));
        }
        if let Some(p) = s.parachute() {
            let spec = p.spec();
            let rule = match spec.deploy {
                Deploy::Time { time_s } => Some(time_s),
                Deploy::Height { height_m } => Some(height_m),
                Deploy::Apogee | Deploy::Separation => None,
            };
            for (what, v) in [
                ("drag_coefficient", Some(spec.drag_coefficient)),
                ("area", Some(spec.area)),
                ("time or height", rule),
                ("delay", Some(spec.delay)),
                ("inflation_time", Some(spec.inflation_time)),
                ("max_deploy_speed", spec.max_deploy_speed),
            ] {
                if let Some(v) = v {
                    numbers.push((format!("stage.{n}.parachute.{what}"), v));
                }
            }
        }
    }
    let l = loaded.rocket.launcher();
    for (what, v) in [
        ("elevation", l.elevation),
        ("azimuth", l.azimuth),
        ("rail_length", l.rail_length),
        ("pad_height", l.pad_height),
    ] {
        numbers.push((format!("launcher.{what}"), v));
    }
    let w = &loaded.environment.wind;
    let parameter = match w.profile {
        WindProfile::Uniform => None,
        WindProfile::Power { exponent } => Some(exponent),
        WindProfile::Log { roughness_length_m } => Some(roughness_length_m),
    };
    for (what, v) in [
        ("speed", Some(w.speed)),
        ("direction", Some(w.direction)),
        ("reference_height", Some(w.reference_height)),
        ("exponent or roughness_length", parameter),
    ] {
        if let Some(v) = v {
            numbers.push((format!("environment.wind.{what}"), v));
        }
    }
    if let Some(t) = &loaded.rocket.launcher().tube {
        for (what, v) in [
            ("tube_outer_area", t.outer_area()),
            ("tube_length", t.length()),
            ("gas_volume", t.gas_volume()),
        ] {
            numbers.push((format!("launcher.{what}"), v));
        }
    }
    for (i, v) in loaded.rocket.valves().iter().enumerate() {
        numbers.push((
            format!("check_valve.{}.pressure_difference", i + 1),
            v.pressure_difference(),
        ));
    }
    let e = &loaded.environment;
    for (what, v) in [
        ("ambient_pressure", e.ambient_pressure),
        ("air_density", e.air_density),
        ("water_density", e.water_density),
        ("gravity", e.gravity),
        ("temperature", e.temperature),
        ("heat_capacity_ratio", e.heat_capacity_ratio),
        ("gas_constant", e.gas_constant),
    ] {
        numbers.push((format!("environment.{what}"), v));
    }
    let s = &loaded.settings;
    for (what, v) in [
        ("dt", Some(s.dt)),
        ("t_max", Some(s.t_max)),
        ("rtol", s.rtol),
        ("atol", s.atol),
        ("output_interval", s.output_interval),
        ("polytropic_exponent", s.polytropic_exponent),
        ("quasi_steady_time", Some(s.quasi_steady_time)),
    ] {
        if let Some(v) = v {
            numbers.push((format!("simulation.{what}"), v));
        }
    }
    for u in &loaded.uncertainty {
        let values = match u.distribution {
            Distribution::Normal { mean, sd } => vec![mean, sd],
            Distribution::Uniform { lo, hi } => vec![lo, hi],
            Distribution::TruncatedNormal { mean, sd, lo, hi } => vec![mean, sd, lo, hi],
        };
        for v in values {
            numbers.push((format!("uncertainty.{}", u.variable), v));
        }
    }
    match numbers.iter().find(|(_, v)| !v.is_finite()) {
        Some((what, v)) => Err(format!("the rocket was read with {what} = {v}")),
        None => Ok(()),
    }
}

fn reads_back(loaded: &LoadedRocket) -> Result<(), String> {
    let again = catch_unwind(AssertUnwindSafe(|| {
        let text = resolved_toml(loaded);
        (parse(&text, "resolved.toml"), text)
    }))
    .map_err(|p| format!("resolved_toml panicked: {}", panic_message(&*p)))?;
    match again {
        (Ok(back), _) if back == *loaded => Ok(()),
        (Ok(back), text) => Err(format!(
            "resolved_toml reads back to another rocket:\n{text}\n{back:?}\nvs\n{loaded:?}"
        )),
        (Err(e), text) => Err(format!("resolved_toml does not read back: {e}\n{text}")),
    }
}

fn names_what_it_is_about(input: &Input, e: &RocketFileError) -> Result<(), String> {
    let shown = e.to_string();
    let chars = shown.chars().count();
    if chars > MAX_ERROR_CHARS {
        let head: String = shown.chars().take(300).collect();
        return Err(format!(
            "an error of {chars} characters (more than {MAX_ERROR_CHARS}): {head}…"
        ));
    }
    if e.file != SOURCE {
        return Err(format!("the error names the file {:?}: {shown}", e.file));
    }
    if e.message.trim().is_empty() {
        return Err(format!("an error without a message: {shown}"));
    }
    if e.key.as_deref().is_some_and(|k| k.trim().is_empty()) {
        return Err(format!("an error naming an empty key: {shown}"));
    }
    match input {
        Input::Toml(text) => {
            if let Some(p) = e.position {
                let lines: Vec<&str> = text.split('\n').collect();
                let line = p.line.checked_sub(1).and_then(|i| lines.get(i));
                match line {
                    Some(l) if p.column >= 1 && p.column <= l.chars().count() + 1 => {}
                    _ => {
                        return Err(format!(
                            "the error points outside the text ({} lines): {shown}",
                            lines.len()
                        ))
                    }
                }
            } else if e.key.is_none() {
                return Err(format!(
                    "an error with neither a key nor a position: {shown}"
                ));
            }
        }
        Input::Json(value) => {
            if e.position.is_some() {
                return Err(format!(
                    "a JSON error with a position (of the TOML made from it): {shown}"
                ));
            }
            if e.key.is_none() && value.is_object() {
                return Err(format!("a JSON error that names no key: {shown}"));
            }
        }
    }
    Ok(())
}

/// The phrases that tell the reader's messages apart, most specific first: the kind of an
/// error is the first of them its message holds.
const PHRASES: &[&str] = &[
    "a rocket must be a JSON object",
    "nested more than",
    "null is not a value",
    "cannot read the rocket as a rocket file",
    "write [[stage]] with double brackets",
    "a single-stage rocket has no check valve",
    "check valve(s), one per pair",
    "[[check_valve]] tables with",
    "not a single [check_valve] table",
    "needs [check_valve]",
    "[[check_valve]] tables",
    "not a distribution",
    "missing the closing",
    "unknown distribution",
    "values, got",
    "has no value",
    "(SI) is not allowed",
    "has no launch tube",
    "has no parachute",
    "so it has no",
    "no max_deploy_speed is given",
    "the rocket has",
    "is not a stage field",
    "is not an environment field",
    "is not a numeric simulation setting",
    "is not a launcher field",
    "is not a parachute field",
    "is not a stage number",
    "is not a valve number",
    "not a parameter path",
    "given twice",
    "unknown switch",
    "is only for deploy",
    "needs `",
    "unknown value",
    "unknown key",
    "both `",
    "does not start with a number",
    "is a unit of",
    "unknown unit",
    "Pa absolute is below",
    "a gauge pressure of",
    "expected a diameter > 0",
    "(isothermal) to",
    "is out of range",
    "missing; expected at least one [[stage]]",
    "missing; expected `",
    "missing;",
    "got a boolean",
    "got a table",
    "got an array",
    "got a date or time",
    "got the integer",
    "got the number",
    "got the string",
    "invalid type: boolean",
    "invalid type: floating point",
    "invalid type: integer",
    "invalid type: string",
    "invalid type: sequence",
    "invalid type: map",
    "invalid length",
];

/// The kind of an outcome, for keeping one example of each: `ok` (for TOML or JSON), the
/// first of [`PHRASES`] an error's message holds (with its table for the phrases every table
/// words alike: a missing key, a value out of range, an unknown key), or for toml's own errors
/// what broke, as toml says it under its `^` marker, numbers and quoted text left out.
pub fn kind(input: &Input, outcome: &Outcome) -> String {
    let e = match outcome {
        Outcome::Ok => return format!("ok ({})", input.extension()),
        Outcome::Error(e) => e,
    };
    if let Some(phrase) = PHRASES.iter().find(|p| e.message.contains(*p)) {
        let per_table = [
            "unknown key",
            "is out of range",
            "missing;",
            "missing; expected `",
        ];
        return match &e.key {
            Some(k) if per_table.contains(phrase) => {
                let table = k
                    .split('.')
                    .next()
                    .filter(|t| {
                        [
                            "stage",
                            "environment",
                            "simulation",
                            "check_valve",
                            "launcher",
                        ]
                        .contains(t)
                    })
                    .unwrap_or("top level");
                format!("{phrase} ({table})")
            }
            _ => (*phrase).to_owned(),
        };
    }
    // toml's messages quote the line under a `^` marker; what broke is written after it.
    let broke = match e.message.rsplit_once('^') {
        Some((_, after)) => after.trim(),
        None => e.message.as_str(),
    };
    let first_line = broke.lines().next().unwrap_or("");
    let mut out = String::from("toml: ");
    let mut in_quote = false;
    for c in first_line.chars() {
        match c {
            '`' => in_quote = !in_quote,
            _ if in_quote => {}
            c if c.is_ascii_digit() => {
                if !out.ends_with('N') {
                    out.push('N');
                }
            }
            c => out.push(c),
        }
    }
    out
}
