//! The rocket file as written: plain serde structs, no units converted, nothing checked
//! beyond the shape of the tables (unknown keys are refused here).
//!
//! Leaf values are kept as [`Scalar`]s with their position, so that a value of the wrong
//! type is reported by `resolve` with its dotted key and what the key accepts.

use std::fmt;

use serde::de::{self, value::MapAccessDeserializer, value::SeqAccessDeserializer, IgnoredAny};
use serde::{Deserialize, Deserializer};
use toml::Spanned;

use crate::error::{number, Syntax};

/// One leaf value with its byte range in the file; `None` when the key is absent.
pub type Field = Option<Spanned<Scalar>>;

/// A leaf value as written.
#[derive(Debug, Clone, PartialEq)]
pub enum Scalar {
    /// A TOML integer.
    Integer(i64),
    /// A TOML float.
    Float(f64),
    /// A TOML string.
    Text(String),
    /// A TOML boolean (only the switches of `[simulation.mends]` take one).
    Bool(bool),
    /// Anything else, by what it is: always an error.
    Other(Composite),
}

/// A value that is not a leaf.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Composite {
    /// A TOML array, a JSON array.
    Array,
    /// A TOML table, a JSON object.
    Table,
    /// A TOML date or time (JSON has none).
    DateTime,
}

impl Scalar {
    /// What the value is, for messages, in the words of `syntax` (a TOML table is a JSON
    /// object; TOML's integers and floats are JSON's numbers).
    pub fn describe(&self, syntax: Syntax) -> String {
        match self {
            Self::Integer(i) => syntax.pick(format!("the integer {i}"), format!("the number {i}")),
            Self::Float(f) => format!("the number {}", number(*f)),
            Self::Text(s) => format!("the string \"{s}\""),
            Self::Bool(_) => "a boolean".to_owned(),
            Self::Other(Composite::Array) => "an array".to_owned(),
            Self::Other(Composite::Table) => syntax.pick("a table", "an object").to_owned(),
            Self::Other(Composite::DateTime) => "a date or time".to_owned(),
        }
    }
}

impl<'de> Deserialize<'de> for Scalar {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(ScalarVisitor)
    }
}

struct ScalarVisitor;

impl<'de> de::Visitor<'de> for ScalarVisitor {
    type Value = Scalar;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a number or a string")
    }
    fn visit_bool<E: de::Error>(self, v: bool) -> Result<Scalar, E> {
        Ok(Scalar::Bool(v))
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Scalar, E> {
        Ok(Scalar::Integer(v))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Scalar, E> {
        Ok(i64::try_from(v).map_or(Scalar::Float(v as f64), Scalar::Integer))
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Scalar, E> {
        Ok(Scalar::Float(v))
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Scalar, E> {
        Ok(Scalar::Text(v.to_owned()))
    }
    fn visit_string<E: de::Error>(self, v: String) -> Result<Scalar, E> {
        Ok(Scalar::Text(v))
    }
    fn visit_seq<A: de::SeqAccess<'de>>(self, mut seq: A) -> Result<Scalar, A::Error> {
        while seq.next_element::<IgnoredAny>()?.is_some() {}
        Ok(Scalar::Other(Composite::Array))
    }
    fn visit_map<A: de::MapAccess<'de>>(self, mut map: A) -> Result<Scalar, A::Error> {
        // toml hands dates and times over as a map with one private key.
        let mut what = Composite::Table;
        while let Some(key) = map.next_key::<String>()? {
            if key.contains("toml_private_datetime") {
                what = Composite::DateTime;
            }
            map.next_value::<IgnoredAny>()?;
        }
        Ok(Scalar::Other(what))
    }
}

/// A section written either as one table (`[check_valve]`) or as an array of tables
/// (`[[check_valve]]`); `resolve` decides which one the rocket needs.
#[derive(Debug, Clone, PartialEq)]
pub enum OneOrMany<T> {
    /// `[section]`.
    One(T),
    /// `[[section]]`, in file order.
    Many(Vec<T>),
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for OneOrMany<T> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(OneOrManyVisitor(std::marker::PhantomData))
    }
}

/// What a [`OneOrMany`] section accepts, in the rocket file's words (serde's messages quote
/// it); [`ONE_OR_MANY_IN_JSON`] says the same of a JSON rocket.
pub const ONE_OR_MANY: &str = "a table ([section]) or an array of tables ([[section]])";

/// [`ONE_OR_MANY`] in JSON's words.
pub const ONE_OR_MANY_IN_JSON: &str = "an object or an array of objects";

struct OneOrManyVisitor<T>(std::marker::PhantomData<T>);

impl<'de, T: Deserialize<'de>> de::Visitor<'de> for OneOrManyVisitor<T> {
    type Value = OneOrMany<T>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(ONE_OR_MANY)
    }
    fn visit_map<A: de::MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
        T::deserialize(MapAccessDeserializer::new(map)).map(OneOrMany::One)
    }
    fn visit_seq<A: de::SeqAccess<'de>>(self, seq: A) -> Result<Self::Value, A::Error> {
        Vec::<T>::deserialize(SeqAccessDeserializer::new(seq)).map(OneOrMany::Many)
    }
}

/// `[simulation.mends]`: switch names and their values, in file order. The names are
/// checked against the library's list (`Mends::NAMES`) by `resolve`, not here, so that the
/// list lives in one place.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RawMends(pub Vec<(Spanned<String>, Spanned<Scalar>)>);

impl<'de> Deserialize<'de> for RawMends {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_map(RawMendsVisitor)
    }
}

struct RawMendsVisitor;

impl<'de> de::Visitor<'de> for RawMendsVisitor {
    type Value = RawMends;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a table: [simulation.mends]")
    }
    fn visit_map<A: de::MapAccess<'de>>(self, mut map: A) -> Result<RawMends, A::Error> {
        let mut entries = Vec::new();
        while let Some(entry) = map.next_entry()? {
            entries.push(entry);
        }
        Ok(RawMends(entries))
    }
}

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a rocket file")]
pub struct RawFile {
    /// Rocket name.
    pub name: Field,
    /// `[environment]`.
    pub environment: Option<RawEnvironment>,
    /// `[simulation]`.
    pub simulation: Option<RawSimulation>,
    /// `[[stage]]`, bottom first.
    pub stage: Option<OneOrMany<RawStage>>,
    /// `[check_valve]` or `[[check_valve]]`, bottom first.
    pub check_valve: Option<OneOrMany<RawCheckValve>>,
    /// `[uncertainty]`: parameter paths and their distributions, for Monte Carlo.
    pub uncertainty: Option<RawUncertainty>,
    /// `[launcher]`: the pad, its rail and the launch tube; absent, a bare vertical pad.
    pub launcher: Option<RawLauncher>,
}

/// `[launcher]`: the pad the rocket starts from (its rail's angles and length, its height)
/// and the launch tube the first stage sits on.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table: [launcher]")]
pub struct RawLauncher {
    /// Angle: the rail's elevation above the horizon.
    pub elevation: Field,
    /// Angle: the direction the rail points, clockwise from north.
    pub azimuth: Field,
    /// Length: how far the rocket slides along the rail.
    pub rail_length: Field,
    /// Length: the pad's height above the landing plane.
    pub pad_height: Field,
    /// Length: the tube's outer diameter.
    pub tube_outer_diameter: Field,
    /// Area: the tube's outer cross-section.
    pub tube_outer_area: Field,
    /// Length: the tube's length inside the rocket.
    pub tube_length: Field,
    /// Volume: the launcher's gas behind the tube (bore and hose).
    pub gas_volume: Field,
}

/// `[stage.parachute]`: the parachute of the `[[stage]]` above it.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table: [stage.parachute]")]
pub struct RawParachute {
    /// Plain number: the canopy's C_D.
    pub drag_coefficient: Field,
    /// Length: the canopy's diameter.
    pub diameter: Field,
    /// Area: the canopy's reference area.
    pub area: Field,
    /// String: what triggers the deployment (`apogee`, `separation`, `time`, `height`).
    pub deploy: Field,
    /// Time after lift-off (`deploy = "time"` only).
    pub time: Field,
    /// Length: height on the way down (`deploy = "height"` only).
    pub height: Field,
    /// Time from the trigger to the deployment.
    pub delay: Field,
    /// Time: the canopy's inflation.
    pub inflation_time: Field,
    /// Speed: the fastest safe deployment.
    pub max_deploy_speed: Field,
}

/// `[uncertainty]`: `"stage.1.water_volume" = "normal(600 mL, 5 mL)"` entries in file
/// order. The paths and distributions are read by `resolve` (the same reader as the CLI's
/// `--vary`), not here.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RawUncertainty(pub Vec<(Spanned<String>, Spanned<Scalar>)>);

impl<'de> Deserialize<'de> for RawUncertainty {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_map(RawUncertaintyVisitor)
    }
}

struct RawUncertaintyVisitor;

impl<'de> de::Visitor<'de> for RawUncertaintyVisitor {
    type Value = RawUncertainty;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a table: [uncertainty] with \"PATH\" = \"DISTRIBUTION\" entries")
    }
    fn visit_map<A: de::MapAccess<'de>>(self, mut map: A) -> Result<RawUncertainty, A::Error> {
        let mut entries = Vec::new();
        while let Some(entry) = map.next_entry()? {
            entries.push(entry);
        }
        Ok(RawUncertainty(entries))
    }
}

/// `[environment]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table: [environment]")]
pub struct RawEnvironment {
    /// Pressure: ambient (outlet) pressure.
    pub ambient_pressure: Field,
    /// Density: ambient air.
    pub air_density: Field,
    /// Density: water.
    pub water_density: Field,
    /// Acceleration: gravity.
    pub gravity: Field,
    /// Temperature at launch.
    pub temperature: Field,
    /// Plain number: k.
    pub heat_capacity_ratio: Field,
    /// Specific gas constant R (plain number or J/(kg K)).
    pub gas_constant: Field,
    /// `[environment.wind]`: absent, calm.
    pub wind: Option<RawWind>,
}

/// `[environment.wind]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table: [environment.wind]")]
pub struct RawWind {
    /// Speed at the reference height.
    pub speed: Field,
    /// Angle: where the wind blows from, clockwise from north.
    pub direction: Field,
    /// Length: the height at which `speed` holds.
    pub reference_height: Field,
    /// String: the profile with height (`uniform`, `power`, `log`).
    pub profile: Field,
    /// Plain number: the power law's exponent (`profile = "power"` only).
    pub exponent: Field,
    /// Length: the log law's roughness length (`profile = "log"` only).
    pub roughness_length: Field,
}

/// `[simulation]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table: [simulation]")]
pub struct RawSimulation {
    /// Model name.
    pub model: Field,
    /// Integrator name.
    pub integrator: Field,
    /// Time: step.
    pub dt: Field,
    /// Time: end of the run.
    pub t_max: Field,
    /// Integer: step limit.
    pub max_steps: Field,
    /// Plain number: relative tolerance of the adaptive integrator.
    pub rtol: Field,
    /// Plain number: absolute (scaled) tolerance of the adaptive integrator.
    pub atol: Field,
    /// Time: sampling interval of the record.
    pub output_interval: Field,
    /// Plain number: polytropic exponent n of the refined model.
    pub polytropic_exponent: Field,
    /// Time: quasi-steady threshold of the refined model's outlet velocity.
    pub quasi_steady_time: Field,
    /// `[simulation.mends]`: the refined model's switches.
    pub mends: Option<RawMends>,
}

/// One `[[stage]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table: [[stage]]")]
pub struct RawStage {
    /// Stage name.
    pub name: Field,
    /// Mass: dry (shell) mass.
    pub dry_mass: Field,
    /// Volume: bottle.
    pub bottle_volume: Field,
    /// Volume: water at launch.
    pub water_volume: Field,
    /// Pressure, absolute.
    pub pressure: Field,
    /// Pressure above ambient.
    pub gauge_pressure: Field,
    /// Area: inner cross-section.
    pub inner_area: Field,
    /// Length: inner diameter.
    pub inner_diameter: Field,
    /// Area: outer (drag) cross-section.
    pub outer_area: Field,
    /// Length: outer diameter.
    pub outer_diameter: Field,
    /// Area: nozzle outlet.
    pub nozzle_area: Field,
    /// Length: nozzle outlet diameter.
    pub nozzle_diameter: Field,
    /// Plain number: C_D.
    pub drag_coefficient: Field,
    /// Plain number: C_d of the nozzle.
    pub discharge_coefficient: Field,
    /// Length: neck and nozzle.
    pub neck_length: Field,
    /// `[stage.parachute]`: the stage's parachute.
    pub parachute: Option<RawParachute>,
}

/// One `[check_valve]` / `[[check_valve]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table: [check_valve]")]
pub struct RawCheckValve {
    /// Pressure: DP.
    pub pressure_difference: Field,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leaves_keep_their_type_and_span() {
        let text = "dry_mass = \"195 g\"\nwater_volume = 6e-4\nbottle_volume = 1\n\
                    pressure = true\ninner_area = [1]\nouter_area = { a = 1 }\n\
                    nozzle_area = 1979-05-27\n";
        let s: RawStage = toml::from_str(text).unwrap();
        let dry = s.dry_mass.unwrap();
        assert_eq!(dry.get_ref(), &Scalar::Text("195 g".into()));
        assert_eq!(&text[dry.span()], "\"195 g\"");
        assert_eq!(s.water_volume.unwrap().into_inner(), Scalar::Float(6e-4));
        assert_eq!(s.bottle_volume.unwrap().into_inner(), Scalar::Integer(1));
        assert_eq!(s.pressure.unwrap().into_inner(), Scalar::Bool(true));
        assert_eq!(
            s.inner_area.unwrap().into_inner(),
            Scalar::Other(Composite::Array)
        );
        let table = s.outer_area.unwrap().into_inner();
        assert_eq!(table, Scalar::Other(Composite::Table));
        assert_eq!(table.describe(Syntax::Toml), "a table");
        assert_eq!(table.describe(Syntax::Json), "an object");
        assert_eq!(
            s.nozzle_area.unwrap().into_inner(),
            Scalar::Other(Composite::DateTime)
        );
        assert!(s.name.is_none());
    }

    #[test]
    fn sections_may_be_one_table_or_many() {
        let one: RawFile = toml::from_str("[check_valve]\npressure_difference = 1\n").unwrap();
        assert!(matches!(one.check_valve, Some(OneOrMany::One(_))));
        let many: RawFile =
            toml::from_str("[[check_valve]]\npressure_difference = 1\n[[check_valve]]\n").unwrap();
        assert!(matches!(many.check_valve, Some(OneOrMany::Many(v)) if v.len() == 2));
        let err = toml::from_str::<RawFile>("[[stage]]\ncolour = 1\n").unwrap_err();
        assert!(err.message().contains("unknown field `colour`"), "{err}");
        assert!(err.span().is_some());
    }

    #[test]
    fn launcher_and_parachutes_are_tables_that_refuse_unknown_keys() {
        let text = "[launcher]\ntube_length = \"30 cm\"\n\
                    [[stage]]\n[[stage]]\n[stage.parachute]\ndiameter = \"45 cm\"\n";
        let f: RawFile = toml::from_str(text).unwrap();
        let launcher = f.launcher.unwrap();
        assert_eq!(
            launcher.tube_length.unwrap().into_inner(),
            Scalar::Text("30 cm".into())
        );
        assert!(launcher.tube_outer_diameter.is_none());
        let Some(OneOrMany::Many(stages)) = f.stage else {
            panic!("two stages")
        };
        // TOML: the sub-table belongs to the last [[stage]] above it.
        assert!(stages[0].parachute.is_none());
        let chute = stages[1].parachute.as_ref().unwrap();
        assert_eq!(
            chute.diameter.as_ref().unwrap().get_ref(),
            &Scalar::Text("45 cm".into())
        );
        let f: RawFile = toml::from_str(
            "[launcher]\nelevation = \"45 deg\"\nazimuth = 90\nrail_length = \"0.5 m\"\n\
             pad_height = 0.25\n[environment.wind]\nspeed = \"3 m/s\"\nprofile = \"log\"\n",
        )
        .unwrap();
        let launcher = f.launcher.unwrap();
        assert_eq!(
            launcher.elevation.unwrap().into_inner(),
            Scalar::Text("45 deg".into())
        );
        assert_eq!(launcher.azimuth.unwrap().into_inner(), Scalar::Integer(90));
        assert!(launcher.tube_length.is_none());
        let wind = f.environment.unwrap().wind.unwrap();
        assert_eq!(
            wind.profile.unwrap().into_inner(),
            Scalar::Text("log".into())
        );
        assert!(wind.direction.is_none());
        for (bad, key) in [
            (
                "[launcher]\ntube_diameter = 1\n",
                "unknown field `tube_diameter`",
            ),
            ("[environment.wind]\ngust = 1\n", "unknown field `gust`"),
            ("[environment]\nwind = 3\n", "[environment.wind]"),
            (
                "[[stage]]\n[stage.parachute]\nsize = 1\n",
                "unknown field `size`",
            ),
            ("launcher = 1\n", "[launcher]"),
            ("[[stage]]\nparachute = 1\n", "[stage.parachute]"),
        ] {
            let err = toml::from_str::<RawFile>(bad).unwrap_err();
            assert!(err.message().contains(key), "{bad}: {err}");
        }
    }

    #[test]
    fn mends_keep_names_values_and_order() {
        let text = "[simulation.mends]
air_mass = false
wings = 1
polytropic_gas = true
";
        let f: RawFile = toml::from_str(text).unwrap();
        let RawMends(entries) = f.simulation.unwrap().mends.unwrap();
        let got: Vec<(&str, &Scalar)> = entries
            .iter()
            .map(|(k, v)| (k.get_ref().as_str(), v.get_ref()))
            .collect();
        assert_eq!(
            got,
            [
                ("air_mass", &Scalar::Bool(false)),
                ("wings", &Scalar::Integer(1)),
                ("polytropic_gas", &Scalar::Bool(true)),
            ]
        );
        assert_eq!(&text[entries[1].0.span()], "wings");
        assert_eq!(&text[entries[1].1.span()], "1");
        // Dotted keys inside [simulation] are the same table.
        let f: RawFile = toml::from_str(
            "[simulation]
mends.air_mass = false
",
        )
        .unwrap();
        assert_eq!(f.simulation.unwrap().mends.unwrap().0.len(), 1);
        let err = toml::from_str::<RawFile>(
            "[simulation]
mends = true
",
        )
        .unwrap_err();
        assert!(err.message().contains("[simulation.mends]"), "{err}");
    }
}
