//! JSON rockets that do not fit the schema, at every depth: each error names the full dotted
//! key (stages numbered from 1) and is worded in JSON's terms, never TOML's; a value that
//! breaks a rule gets the rocket file's own message.

use serde_json::{json, Value};

use crate::units::Quantity;
use crate::{parse, parse_json, TABLE1_TOML};

/// The Table 1 rocket as the JSON the web page sends.
fn table1() -> Value {
    serde_json::to_value(toml::from_str::<toml::Table>(TABLE1_TOML).unwrap()).unwrap()
}

/// `base` with the value at JSON pointer `at` (`/stage/0/dry_mass`) set to `value` (a key
/// new to its object is added).
fn with(base: &Value, at: &str, value: Value) -> Value {
    let mut v = base.clone();
    let (parent, last) = at.rsplit_once('/').unwrap();
    let parent = v
        .pointer_mut(parent)
        .unwrap_or_else(|| panic!("{parent} is not in the rocket"));
    match parent {
        Value::Array(items) => items[last.parse::<usize>().unwrap()] = value,
        other => other[last] = value,
    }
    v
}

/// `{"a": {"a": ... 1 ...}}`, `depth` objects deep.
fn deep_object(depth: usize) -> Value {
    (0..depth).fold(json!(1), |inner, _| json!({ "a": inner }))
}

/// `[[ ... 1 ... ]]`, `depth` arrays deep.
fn deep_array(depth: usize) -> Value {
    (0..depth).fold(json!(1), |inner, _| json!([inner]))
}

const STAGE_KEYS: &str = "`name`, `dry_mass`, `bottle_volume`, `water_volume`, `pressure`, \
     `gauge_pressure`, `inner_area`, `inner_diameter`, `outer_area`, `outer_diameter`, \
     `nozzle_area`, `nozzle_diameter`, `drag_coefficient`, `discharge_coefficient`, \
     `neck_length`, `parachute`";

#[test]
fn bad_shapes_name_the_full_key_in_json_words() {
    let base = table1();
    let mut no_valve = base.clone();
    no_valve.as_object_mut().unwrap().remove("check_valve");
    let one_stage = base["stage"][0].clone();
    let mass = Quantity::Mass.accepted();
    let pressure = Quantity::Pressure.accepted();
    let cases: Vec<(&str, Value, Option<&str>, String)> = vec![
        (
            "the issue's body",
            json!({"stage": [{"dry_mass": {"a": {"b": 1}}}]}),
            Some("stage.1.dry_mass"),
            format!("got an object; expected {mass}"),
        ),
        (
            "an object in the second stage",
            with(&base, "/stage/1/dry_mass", json!({"a": {"b": 1}})),
            Some("stage.2.dry_mass"),
            format!("got an object; expected {mass}"),
        ),
        (
            "an array where a value goes",
            with(&base, "/stage/1/dry_mass", json!([1, 2])),
            Some("stage.2.dry_mass"),
            format!("got an array; expected {mass}"),
        ),
        (
            "an array of objects where a value goes",
            with(&base, "/check_valve/pressure_difference", json!([{"a": 1}])),
            Some("check_valve.pressure_difference"),
            format!("got an array; expected {pressure}"),
        ),
        (
            "a boolean where a quantity goes",
            with(&base, "/stage/0/pressure", json!(true)),
            Some("stage.1.pressure"),
            format!("got a boolean; expected {pressure}"),
        ),
        (
            "a number where a string goes",
            with(&base, "/stage/0/name", json!(3)),
            Some("stage.1.name"),
            "got the number 3; expected a string in quotes".to_owned(),
        ),
        (
            "an object where a name goes",
            with(&base, "/name", json!({"a": 1})),
            Some("name"),
            "got an object; expected a string in quotes".to_owned(),
        ),
        (
            "an array where a table goes",
            with(&base, "/environment", json!([1])),
            Some("environment"),
            "got an array; expected an object with keys among `ambient_pressure`, \
             `air_density`, `water_density`, `gravity`, `temperature`, \
             `heat_capacity_ratio`, `gas_constant`, `wind`"
                .to_owned(),
        ),
        (
            "a number where the switches go",
            with(&base, "/simulation/mends", json!(1)),
            Some("simulation.mends"),
            "got the number 1; expected an object".to_owned(),
        ),
        (
            "an array where a switch goes",
            with(&base, "/simulation/mends", json!({"air_mass": [true]})),
            Some("simulation.mends.air_mass"),
            "got an array; expected true or false (without quotes)".to_owned(),
        ),
        (
            "a number where a stage goes",
            with(&base, "/stage", json!([1])),
            Some("stage.1"),
            format!("got the number 1; expected an object with keys among {STAGE_KEYS}"),
        ),
        (
            "an array where a stage goes",
            with(&base, "/stage/1", json!([one_stage.clone()])),
            Some("stage.2"),
            format!("got an array; expected an object with keys among {STAGE_KEYS}"),
        ),
        (
            "a number where the stages go",
            with(&base, "/stage", json!(1)),
            Some("stage"),
            "got the number 1; expected an object or an array of objects".to_owned(),
        ),
        (
            "one object where the stages go",
            with(&base, "/stage", one_stage),
            Some("stage"),
            "got an object; expected an array of objects, one per stage (bottom stage first)"
                .to_owned(),
        ),
        (
            "no stages",
            with(&base, "/stage", json!([])),
            Some("stage"),
            "got an empty array; expected an array of at least one object, one per stage \
             (bottom stage first)"
                .to_owned(),
        ),
        (
            "a number where a check valve goes",
            with(&base, "/check_valve", json!([1])),
            Some("check_valve.1"),
            "got the number 1; expected an object with keys among `pressure_difference`".to_owned(),
        ),
        (
            "no check valve",
            no_valve,
            Some("check_valve"),
            "missing; a two-stage rocket needs a `check_valve` object with \
             `pressure_difference` (the DP at which the stages separate)"
                .to_owned(),
        ),
        (
            "an array where the uncertainty goes",
            with(&base, "/uncertainty", json!([1])),
            Some("uncertainty"),
            "got an array; expected an object".to_owned(),
        ),
        (
            "null inside a stage",
            with(&base, "/stage/1/pressure", Value::Null),
            Some("stage.2.pressure"),
            "null is not a value: leave the key out to take its default".to_owned(),
        ),
        (
            "null for a stage",
            with(&base, "/stage/0", Value::Null),
            Some("stage.1"),
            "null is not a value: leave the key out to take its default".to_owned(),
        ),
        (
            "a whole number beyond 64 bits",
            with(&base, "/simulation/max_steps", json!(u64::MAX)),
            Some("simulation.max_steps"),
            "the whole number 18446744073709551615 is larger than a rocket file holds (at \
             most 9223372036854775807); write it with an exponent, such as \
             1.8446744073709552e19"
                .to_owned(),
        ),
        (
            "objects nested 300 deep in a value",
            with(&base, "/stage/0/dry_mass", deep_object(300)),
            Some("stage.1.dry_mass"),
            format!("got an object; expected {mass}"),
        ),
        (
            "arrays nested 300 deep in a value",
            with(&base, "/stage/1/water_volume", deep_array(300)),
            Some("stage.2.water_volume"),
            format!("got an array; expected {}", Quantity::Volume.accepted()),
        ),
        (
            "arrays nested 300 deep for the stages",
            with(&base, "/stage", deep_array(300)),
            Some("stage.1"),
            format!("got an array; expected an object with keys among {STAGE_KEYS}"),
        ),
        (
            "objects nested 300 deep in the switches",
            with(
                &base,
                "/simulation/mends",
                json!({"air_mass": deep_object(300)}),
            ),
            Some("simulation.mends.air_mass"),
            "got an object; expected true or false (without quotes)".to_owned(),
        ),
    ];
    for (what, body, key, message) in cases {
        let e = parse_json(&body, "request").expect_err(what);
        assert_eq!(e.key.as_deref(), key, "{what}: {e}");
        assert_eq!(e.message, message, "{what}");
        assert_eq!(e.position, None, "{what}");
        assert_eq!(e.file, "request", "{what}");
        for toml_word in ["[[", "table", "TOML", "line ", "integer", "borrowed"] {
            assert!(!e.message.contains(toml_word), "{what}: {toml_word} in {e}");
        }
    }
}

/// A key the schema does not have, and a value that breaks a rule, get the rocket file's
/// own message and key, word for word, whatever the value under an unknown key holds.
#[test]
fn unknown_keys_and_bad_values_are_the_rocket_files_errors() {
    let base = table1();
    let cases = [
        (
            with(&base, "/stage/1/dry_mass", json!("3 L")),
            TABLE1_TOML.replacen("dry_mass = \"174 g\"", "dry_mass = \"3 L\"", 1),
        ),
        (
            with(&base, "/simulation/dt", json!("fast")),
            TABLE1_TOML.replacen("dt = 0.0005", "dt = \"fast\"", 1),
        ),
        (
            {
                let mut v = base.clone();
                v["stage"][1]["colour"] = deep_object(300);
                v
            },
            TABLE1_TOML.replacen(
                "dry_mass = \"174 g\"",
                "dry_mass = \"174 g\"\ncolour = \"red\"",
                1,
            ),
        ),
        (
            {
                let mut v = base.clone();
                v["rocket"] = deep_array(300);
                v
            },
            format!("rocket = 1\n{TABLE1_TOML}"),
        ),
    ];
    for (json, text) in cases {
        assert_ne!(text, TABLE1_TOML);
        let from_toml = parse(&text, "request").unwrap_err();
        let from_json = parse_json(&json, "request").unwrap_err();
        assert!(from_toml.key.is_some(), "{from_toml}");
        assert_eq!(from_json.key, from_toml.key, "{from_json}");
        assert_eq!(from_json.message, from_toml.message);
        assert_eq!(from_json.position, None);
    }
}

/// Keys that hold a dot are quoted in the dotted key, as the rocket file's errors quote
/// `[uncertainty]` paths.
#[test]
fn uncertainty_entries_keep_their_quoted_key() {
    let body = with(
        &table1(),
        "/uncertainty",
        json!({"stage.1.dry_mass": {"a": 1}}),
    );
    let e = parse_json(&body, "request").unwrap_err();
    assert_eq!(
        e.key.as_deref(),
        Some("uncertainty.\"stage.1.dry_mass\""),
        "{e}"
    );
    assert!(
        e.message.starts_with("got an object; expected a string: "),
        "{e}"
    );
    let body = with(&table1(), "/uncertainty", json!({"stage.1.dry_mass": null}));
    let e = parse_json(&body, "request").unwrap_err();
    assert_eq!(
        e.key.as_deref(),
        Some("uncertainty.\"stage.1.dry_mass\""),
        "{e}"
    );
}

/// `launcher` and a stage's `parachute` read from JSON as their TOML tables do, and break
/// the same rules with the same keys and messages.
#[test]
fn launcher_and_parachutes_are_the_rocket_files() {
    let text = format!(
        "{TABLE1_TOML}\n[launcher]\ntube_outer_diameter = \"15 mm\"\ntube_length = \"30 cm\"\n"
    )
    .replacen(
        "drag_coefficient = 0.55\n",
        "drag_coefficient = 0.55\n[stage.parachute]\ndrag_coefficient = 1.5\n\
         diameter = \"35 cm\"\ndeploy = \"separation\"\ndelay = \"0.3 s\"\n",
        1,
    );
    let table: toml::Table = toml::from_str(&text).unwrap();
    let json = serde_json::to_value(&table).unwrap();
    let from_toml = parse(&text, "request").unwrap();
    assert!(from_toml.rocket.launcher().tube.is_some());
    assert!(from_toml.rocket.stages()[0].parachute().is_some());
    assert_eq!(parse_json(&json, "request").unwrap(), from_toml);
    let cases = [
        (
            with(&json, "/launcher/tube_outer_diameter", json!("30 mm")),
            text.replace("\"15 mm\"", "\"30 mm\""),
        ),
        (
            with(&json, "/launcher/bore", json!(1)),
            text.replace(
                "tube_length = \"30 cm\"",
                "tube_length = \"30 cm\"\nbore = 1",
            ),
        ),
        (
            with(&json, "/stage/0/parachute/time", json!("2 s")),
            text.replace("delay = \"0.3 s\"", "delay = \"0.3 s\"\ntime = \"2 s\""),
        ),
        (
            with(&json, "/stage/0/parachute/deploy", json!("landing")),
            text.replace("\"separation\"", "\"landing\""),
        ),
    ];
    for (json, text) in cases {
        let from_toml = parse(&text, "request").unwrap_err();
        let from_json = parse_json(&json, "request").unwrap_err();
        assert!(from_toml.key.is_some(), "{from_toml}");
        assert_eq!(from_json.key, from_toml.key, "{from_json}");
        assert_eq!(from_json.message, from_toml.message);
    }
    let e = parse_json(&with(&json, "/stage/1/parachute", json!(1)), "request").unwrap_err();
    assert_eq!(e.key.as_deref(), Some("stage.2.parachute"), "{e}");
    assert!(
        e.message
            .starts_with("got the number 1; expected an object with keys among `drag_coefficient`"),
        "{e}"
    );
    let e = parse_json(&with(&json, "/launcher", json!([1])), "request").unwrap_err();
    assert_eq!(e.key.as_deref(), Some("launcher"), "{e}");
    assert!(e.message.contains("`tube_outer_diameter`"), "{e}");
}

/// The launch (`launcher`'s pad keys) and `environment.wind` read from JSON as their TOML
/// keys do, a bare number an angle in degrees in both, and break the same rules with the
/// same keys and messages.
#[test]
fn the_launch_and_the_wind_are_the_rocket_files() {
    let text = TABLE1_TOML.replace(
        "[check_valve]",
        "[launcher]\nelevation = 45\nazimuth = \"90 deg\"\nrail_length = \"0.5 m\"\n\
         pad_height = 0.25\n\n[check_valve]",
    )
        + "\n[environment.wind]\nspeed = \"3 m/s\"\ndirection = 270\nprofile = \"power\"\n\
         exponent = 0.143\n";
    let table: toml::Table = toml::from_str(&text).unwrap();
    let json = serde_json::to_value(&table).unwrap();
    let from_toml = parse(&text, "request").unwrap();
    assert_eq!(
        from_toml.rocket.launcher().elevation,
        std::f64::consts::FRAC_PI_4
    );
    assert_eq!(from_toml.environment.wind.direction, 270.0_f64.to_radians());
    assert_eq!(parse_json(&json, "request").unwrap(), from_toml);
    let cases = [
        (
            with(&json, "/launcher/elevation", json!(0)),
            text.replace("elevation = 45", "elevation = 0"),
        ),
        (
            with(&json, "/environment/wind/speed", json!("3 m")),
            text.replace("\"3 m/s\"", "\"3 m\""),
        ),
        (
            with(&json, "/environment/wind/profile", json!("log")),
            text.replace("\"power\"", "\"log\""),
        ),
        (
            with(&json, "/environment/wind/gust", json!(1)),
            text.replace("exponent = 0.143", "exponent = 0.143\ngust = 1"),
        ),
    ];
    for (json, text) in cases {
        let from_toml = parse(&text, "request").unwrap_err();
        let from_json = parse_json(&json, "request").unwrap_err();
        assert!(from_toml.key.is_some(), "{from_toml}");
        assert_eq!(from_json.key, from_toml.key, "{from_json}");
        assert_eq!(from_json.message, from_toml.message);
    }
    let e = parse_json(&with(&json, "/environment/wind", json!(3)), "request").unwrap_err();
    assert_eq!(e.key.as_deref(), Some("environment.wind"), "{e}");
    assert!(
        e.message
            .starts_with("got the number 3; expected an object with keys among `speed`"),
        "{e}"
    );
}
