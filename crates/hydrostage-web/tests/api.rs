//! The JSON API: every route, the limits and bad input. Requests go through the router with
//! tower's `oneshot`, except the concurrency check, which uses a real bound port.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use std::time::Duration;

use axum::body::Body;
use axum::http::{header, Method, Request, StatusCode};
use axum::Router;
use http_body_util::BodyExt;
use hydrostage::studies::{
    self, Axis, Bounded, Figure, Goal, OptimizeSettings, ParamPath, Scenario, Sweep, Variable,
};
use hydrostage_config::{json, paper, LoadedRocket, TABLE1_TOML};
use hydrostage_web::{router, Limits};
use serde_json::{json as j, Value};
use tower::ServiceExt;

fn app() -> Router {
    router(Limits::default())
}

async fn call(
    app: &Router,
    method: Method,
    uri: &str,
    body: Option<String>,
) -> (StatusCode, Value) {
    let (status, bytes, _) = raw(app, method, uri, body).await;
    let value = serde_json::from_slice(&bytes)
        .unwrap_or_else(|e| panic!("{uri}: not JSON ({e}): {}", String::from_utf8_lossy(&bytes)));
    (status, value)
}

async fn raw(
    app: &Router,
    method: Method,
    uri: &str,
    body: Option<String>,
) -> (StatusCode, Vec<u8>, axum::http::HeaderMap) {
    let req = Request::builder()
        .method(method)
        .uri(uri)
        .header(header::CONTENT_TYPE, "application/json")
        .body(body.map_or_else(Body::empty, Body::from))
        .unwrap();
    let resp = app.clone().oneshot(req).await.unwrap();
    let status = resp.status();
    let headers = resp.headers().clone();
    let bytes = resp
        .into_body()
        .collect()
        .await
        .unwrap()
        .to_bytes()
        .to_vec();
    (status, bytes, headers)
}

async fn post(app: &Router, uri: &str, body: &Value) -> (StatusCode, Value) {
    call(app, Method::POST, uri, Some(body.to_string())).await
}

/// The rocket file `text` as the JSON the page sends.
fn as_json(text: &str) -> Value {
    serde_json::to_value(toml::from_str::<toml::Table>(text).unwrap()).unwrap()
}

fn table1() -> Value {
    as_json(TABLE1_TOML)
}

fn example(name: &str) -> String {
    std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../examples")
            .join(name),
    )
    .unwrap()
}

/// `{field, message}` of an error answer, after checking its shape.
fn error_of(status: StatusCode, v: &Value, expected: StatusCode) -> (Option<String>, String) {
    assert_eq!(status, expected, "{v}");
    let e = &v["error"];
    assert!(e.is_object() && v.as_object().unwrap().len() == 1, "{v}");
    let field = e["field"].as_str().map(str::to_owned);
    assert!(field.is_some() || e["field"].is_null(), "{v}");
    (field, e["message"].as_str().unwrap().to_owned())
}

/// The Table 1 rocket as the file says it (the library's own constructor differs in the last
/// bits: 195 g is 195 × 1e-3 kg in the file).
fn table1_scenario() -> Scenario {
    let l = hydrostage_config::builtin_table1();
    Scenario::new(l.rocket, l.environment, l.settings)
}

fn summary_json(loaded: &LoadedRocket) -> Value {
    let flight =
        hydrostage::simulate(&loaded.rocket, &loaded.environment, &loaded.settings).unwrap();
    let comparison = paper::is_table1(&loaded.rocket, &loaded.environment)
        .then(|| paper::compare(flight.summary.apogee_m));
    serde_json::to_value(json::summary(&flight.summary, &loaded.settings, comparison)).unwrap()
}

#[tokio::test]
async fn simulate_answers_the_cli_summary_and_every_branch() {
    let app = app();
    let (status, v) = post(&app, "/api/simulate", &table1()).await;
    assert_eq!(status, StatusCode::OK, "{v}");
    // The summary is what `simulate --format json` prints: the same function of the same
    // flight (the browser test compares it with the binary's output too).
    assert_eq!(
        v["summary"],
        summary_json(&hydrostage_config::builtin_table1())
    );
    assert!(v["summary"]["paper"]["paper_apogee_m"].as_f64() == Some(80.35));
    let branches = v["branches"].as_array().unwrap();
    let names: Vec<&str> = branches
        .iter()
        .map(|b| b["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["main", "spent-stage-1"]);
    let loaded = hydrostage_config::builtin_table1();
    let flight =
        hydrostage::simulate(&loaded.rocket, &loaded.environment, &loaded.settings).unwrap();
    for (b, record) in branches.iter().zip(&flight.record.branches) {
        let t: Vec<f64> = serde_json::from_value(b["time_s"].clone()).unwrap();
        let samples = record.samples();
        assert_eq!(b["recorded_samples"], samples.len());
        // Thinned to 1000 samples plus the events' own; first and last kept.
        assert!(samples.len() > 5000, "{}", samples.len());
        assert!(t.len() <= 1000 + 12 && t.len() >= 500, "{}", t.len());
        assert_eq!(t[0], samples[0].time_s);
        assert_eq!(*t.last().unwrap(), samples.last().unwrap().time_s);
        let branch = flight
            .summary
            .branches
            .iter()
            .find(|s| s.name == record.name)
            .unwrap();
        for e in &branch.events {
            assert!(
                t.contains(&e.time_s),
                "{}: event {:?} at {} dropped",
                record.name,
                e.kind,
                e.time_s
            );
        }
        let keys = [
            "height_m",
            "velocity_m_s",
            "acceleration_m_s2",
            "mass_kg",
            "thrust_n",
            "drag_n",
            "x_m",
            "y_m",
            "vx_m_s",
            "vy_m_s",
        ];
        for key in keys {
            assert_eq!(b[key].as_array().unwrap().len(), t.len(), "{key}");
        }
        // The name, the sample count and those columns, no other.
        assert_eq!(b.as_object().unwrap().len(), 3 + keys.len(), "{b}");
        // Every value is a recorded sample's, at its time.
        let column = |key: &str| -> Vec<f64> { serde_json::from_value(b[key].clone()).unwrap() };
        let h = column("height_m");
        for (i, time) in t.iter().enumerate().step_by(97) {
            let s = samples.iter().find(|s| s.time_s == *time).unwrap();
            assert_eq!(h[i], s.height_m);
        }
        // Straight up in still air: the horizontal position and velocity 0 throughout.
        for key in ["x_m", "y_m", "vx_m_s", "vy_m_s"] {
            assert!(column(key).iter().all(|&x| x == 0.0), "{key}");
        }
    }
    // ?points=all: every sample.
    let (_, all) = post(&app, "/api/simulate?points=all", &table1()).await;
    for (b, record) in all["branches"]
        .as_array()
        .unwrap()
        .iter()
        .zip(&flight.record.branches)
    {
        assert_eq!(
            b["time_s"].as_array().unwrap().len(),
            record.samples().len()
        );
    }
    let (_, few) = post(&app, "/api/simulate?points=50", &table1()).await;
    assert!(few["branches"][0]["time_s"].as_array().unwrap().len() <= 50 + 12);
    for bad in ["1", "x", "-3", "1e3"] {
        let (s, v) = post(&app, &format!("/api/simulate?points={bad}"), &table1()).await;
        let (field, message) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
        assert_eq!(field.as_deref(), Some("points"));
        assert!(message.contains("`all`"), "{message}");
    }
}

#[tokio::test]
async fn every_example_and_preset_flies_with_units_as_strings() {
    let app = app();
    for name in [
        "single-stage.toml",
        "three-stage.toml",
        "chang-weng-table1-refined.toml",
        "single-stage-tube-parachute.toml",
        "chang-weng-table1-tube.toml",
    ] {
        let text = example(name);
        let (status, v) = post(&app, "/api/simulate", &as_json(&text)).await;
        assert_eq!(status, StatusCode::OK, "{name}: {v}");
        let loaded = hydrostage_config::parse(&text, "request").unwrap();
        assert_eq!(v["summary"], summary_json(&loaded), "{name}");
    }
    let (status, v) = call(&app, Method::GET, "/api/presets", None).await;
    assert_eq!(status, StatusCode::OK);
    let presets = v["presets"].as_array().unwrap();
    let ids: Vec<&str> = presets.iter().map(|p| p["id"].as_str().unwrap()).collect();
    for id in [
        "table1",
        "table1-refined",
        "single-stage",
        "three-stage",
        "single-stage-tube-parachute",
        "table1-tube",
        "fig3-p6",
        "fig4-w04",
        "fig8-w05",
    ] {
        assert!(ids.contains(&id), "{id} not in {ids:?}");
    }
    let table1 = &presets[0];
    assert_eq!(table1["id"], "table1");
    assert_eq!(table1["toml"], TABLE1_TOML);
    assert_eq!(
        hydrostage_config::parse_json(&table1["rocket"], "x").unwrap(),
        hydrostage_config::builtin_table1()
    );
    for p in presets {
        let (status, v) = post(&app, "/api/simulate?points=10", &p["rocket"]).await;
        assert_eq!(status, StatusCode::OK, "{}: {v}", p["id"]);
        // The preset's TOML is the same rocket.
        let from_toml = hydrostage_config::parse(p["toml"].as_str().unwrap(), "x").unwrap();
        assert_eq!(
            hydrostage_config::parse_json(&p["rocket"], "x")
                .unwrap()
                .rocket,
            from_toml.rocket
        );
    }
    // The figure cases are the Table 1 rocket with the paper's pressure, water and DP.
    let fig = presets.iter().find(|p| p["id"] == "fig3-p6").unwrap();
    let loaded = hydrostage_config::parse_json(&fig["rocket"], "x").unwrap();
    let stages = loaded.rocket.stages();
    assert_eq!(stages[0].spec().pressure, 6.0 * hydrostage::ATM);
    assert_eq!(stages[1].spec().pressure, 6.0 * hydrostage::ATM);
    assert!((stages[0].spec().water_volume - 0.0008).abs() < 1e-15);
    assert!((stages[1].spec().water_volume - 0.0001).abs() < 1e-15);
    assert_eq!(
        loaded.rocket.valves()[0].pressure_difference(),
        3.75 * hydrostage::ATM
    );
    assert_eq!(fig["sweep"]["to"], "5 atm");
    assert_eq!(fig["sweep"]["points"], 51);
}

/// A request's error is the rocket file's: the same key and message as `parse` of the same
/// rocket written as TOML (what `hydrostage simulate` prints after the file name).
#[tokio::test]
async fn bad_values_get_the_rocket_files_key_and_message() {
    let app = app();
    let cases = [
        (
            "pressure = \"810400 Pa\"\ninner_area = 0.00363",
            "pressure = \"90 L\"\ninner_area = 0.00363",
        ),
        ("dry_mass = \"195 g\"", "dry_mass = \"3 L\""),
        ("nozzle_area = 0.000012", "nozzle_area = 0.01"),
        ("water_volume = \"600 mL\"", "water_volume = \"3000 mL\""),
        (
            "drag_coefficient = 0.55\n\n# DP",
            "drag_coefficient = 0.55\ncolour = \"red\"\n\n# DP",
        ),
        (
            "pressure_difference = \"3.75 atm\"",
            "pressure_difference = \"-1 atm\"",
        ),
        ("dt = 0.0005", "dt = 2"),
        ("model = \"chang-weng\"", "model = \"newton\""),
        ("gravity = 9.81", "gravity = \"9.81 m\""),
        (
            "name = \"second\"\ndry_mass = \"174 g\"",
            "name = \"second\"",
        ),
    ];
    for (from, to) in cases {
        assert!(TABLE1_TOML.contains(from), "{from}");
        let text = TABLE1_TOML.replacen(from, to, 1);
        let expected = hydrostage_config::parse(&text, "request").unwrap_err();
        for route in ["/api/simulate", "/api/check", "/api/compare"] {
            let (status, v) = post(&app, route, &as_json(&text)).await;
            let (field, message) = error_of(status, &v, StatusCode::UNPROCESSABLE_ENTITY);
            assert_eq!(field, expected.key, "{to} on {route}");
            assert_eq!(message, expected.message, "{to} on {route}");
            assert!(field.is_some(), "{to}: {message}");
        }
    }
    let mut null = table1();
    null["stage"][1]["pressure"] = Value::Null;
    let (s, v) = post(&app, "/api/simulate", &null).await;
    let (field, message) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
    assert_eq!(field.as_deref(), Some("stage.2.pressure"));
    assert!(message.contains("null"), "{message}");
}

/// `{"a": {"a": ... 1 ... }}`, `depth` objects deep.
fn deep_object(depth: usize) -> Value {
    (0..depth).fold(j!(1), |inner, _| j!({ "a": inner }))
}

/// `[[ ... 1 ... ]]`, `depth` arrays deep.
fn deep_array(depth: usize) -> Value {
    (0..depth).fold(j!(1), |inner, _| j!([inner]))
}

/// Words of the rocket file's format that an error about a JSON body never uses.
const TOML_WORDS: [&str; 6] = ["[[", "table", "TOML", "line ", "integer", "borrowed"];

/// A rocket whose shape does not fit the schema, at any depth: a 422 naming the full dotted
/// key (stages numbered from 1) with `parse_json`'s message in JSON's words, on every route
/// that takes a rocket; a body nested deeper than the server reads names the key where it
/// does.
#[tokio::test]
async fn bad_shapes_get_the_full_key_in_json_words() {
    let app = router(Limits {
        body_bytes: 1 << 20,
        ..Limits::default()
    });
    let base = table1();
    let set = |f: &dyn Fn(&mut Value)| {
        let mut r = base.clone();
        f(&mut r);
        r
    };
    let cases: Vec<(&str, Value, &str)> = vec![
        (
            "the issue's body",
            j!({"stage": [{"dry_mass": {"a": {"b": 1}}}]}),
            "stage.1.dry_mass",
        ),
        (
            "an object in the second stage",
            set(&|r| r["stage"][1]["dry_mass"] = j!({"a": {"b": 1}})),
            "stage.2.dry_mass",
        ),
        (
            "an array where a value goes",
            set(&|r| r["stage"][1]["nozzle_area"] = j!([1, 2])),
            "stage.2.nozzle_area",
        ),
        (
            "arrays in a value of a table",
            set(&|r| r["environment"]["gravity"] = j!([[9.81]])),
            "environment.gravity",
        ),
        (
            "a boolean where a quantity goes",
            set(&|r| r["check_valve"]["pressure_difference"] = j!(false)),
            "check_valve.pressure_difference",
        ),
        (
            "a number where a stage goes",
            set(&|r| r["stage"][1] = j!(1)),
            "stage.2",
        ),
        (
            "a string for the stages",
            set(&|r| r["stage"] = j!("x")),
            "stage",
        ),
        (
            "an array for a table",
            set(&|r| r["simulation"] = j!([{"dt": 1}])),
            "simulation",
        ),
        (
            "an object for a switch",
            set(&|r| r["simulation"]["mends"] = j!({"air_mass": {"a": [1]}})),
            "simulation.mends.air_mass",
        ),
        (
            "objects 100 deep in a value",
            set(&|r| r["stage"][0]["dry_mass"] = deep_object(100)),
            "stage.1.dry_mass",
        ),
        (
            "arrays 100 deep for the check valves",
            set(&|r| r["check_valve"] = deep_array(100)),
            "check_valve.1",
        ),
        (
            "a whole number beyond 64 bits",
            set(&|r| r["simulation"]["max_steps"] = j!(u64::MAX)),
            "simulation.max_steps",
        ),
    ];
    for (what, rocket, key) in cases {
        let expected = hydrostage_config::parse_json(&rocket, "request").unwrap_err();
        assert_eq!(expected.key.as_deref(), Some(key), "{what}: {expected}");
        let sweep = j!({"rocket": rocket, "path": "stage.1.water_volume", "values": [0.0005]});
        for (route, body) in [
            ("/api/simulate", &rocket),
            ("/api/check", &rocket),
            ("/api/compare", &rocket),
            ("/api/sweep", &sweep),
        ] {
            let (s, v) = post(&app, route, body).await;
            let (field, message) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
            assert_eq!(field.as_deref(), Some(key), "{what} on {route}: {message}");
            assert_eq!(message, expected.message, "{what} on {route}");
            for word in TOML_WORDS {
                assert!(!message.contains(word), "{what} on {route}: {message}");
            }
        }
    }
    // Past serde_json's 127 levels the body is not read, and the answer names the key at
    // which it went too deep.
    for (rocket, key) in [
        (
            set(&|r| r["stage"][0]["dry_mass"] = deep_object(300)),
            "stage.1.dry_mass.a.a.a",
        ),
        (set(&|r| r["stage"] = deep_array(300)), "stage.1.1.1"),
    ] {
        let (s, v) = post(&app, "/api/simulate", &rocket).await;
        let (field, message) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
        let field = field.unwrap();
        assert!(field.starts_with(key) && field.ends_with('…'), "{field}");
        assert!(message.contains("nested more than 127 deep"), "{message}");
        for word in TOML_WORDS {
            assert!(!message.contains(word), "{message}");
        }
    }
}

#[tokio::test]
async fn bad_bodies_and_routes_get_json_errors() {
    let app = app();
    let (s, v) = call(
        &app,
        Method::POST,
        "/api/simulate",
        Some("{\"stage\": [".into()),
    )
    .await;
    let (field, message) = error_of(s, &v, StatusCode::BAD_REQUEST);
    assert_eq!(field, None);
    assert!(
        message.starts_with("the request body is not JSON: EOF"),
        "{message}"
    );
    let (s, v) = call(&app, Method::POST, "/api/simulate", None).await;
    error_of(s, &v, StatusCode::BAD_REQUEST);
    let (s, v) = post(&app, "/api/simulate", &j!([1, 2])).await;
    let (_, message) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
    assert!(message.contains("JSON object"), "{message}");
    // Past the body limit: 413, still JSON.
    let big = format!("{{\"name\": \"{}\"}}", "x".repeat(70 * 1024));
    let (s, v) = call(&app, Method::POST, "/api/simulate", Some(big)).await;
    let (_, message) = error_of(s, &v, StatusCode::PAYLOAD_TOO_LARGE);
    assert!(message.contains("larger"), "{message}");
    let (s, v) = call(&app, Method::GET, "/api/simulate", None).await;
    error_of(s, &v, StatusCode::METHOD_NOT_ALLOWED);
    let (s, v) = call(&app, Method::GET, "/api/nothing", None).await;
    error_of(s, &v, StatusCode::NOT_FOUND);
    // Nothing reads files: a path is only a path.
    let (s, v) = call(&app, Method::GET, "/../../Cargo.toml", None).await;
    error_of(s, &v, StatusCode::NOT_FOUND);
    let (s, v) = call(&app, Method::GET, "/vendor/../js/main.js", None).await;
    assert!(s == StatusCode::NOT_FOUND || s == StatusCode::OK, "{v}");
}

/// Odd values anywhere in the rocket: always a 4xx answer naming a field, never a 5xx.
#[tokio::test]
async fn no_value_crashes_the_server() {
    let app = app();
    let odd = [
        j!(null),
        j!([]),
        j!({}),
        j!(true),
        j!("inf"),
        j!("nan Pa"),
        j!(1e308),
        j!(-1e308),
        j!(-1),
        j!(0),
        j!(""),
        j!("abc"),
        j!("1e999 Pa"),
        j!(u64::MAX),
        j!([[[[1]]]]),
    ];
    let base = table1();
    let mut paths: Vec<(String, Option<usize>, String)> = Vec::new();
    for (table, v) in base.as_object().unwrap() {
        match v {
            Value::Object(m) => paths.extend(m.keys().map(|k| (table.clone(), None, k.clone()))),
            Value::Array(items) => {
                for (i, item) in items.iter().enumerate() {
                    paths.extend(
                        item.as_object()
                            .unwrap()
                            .keys()
                            .map(|k| (table.clone(), Some(i), k.clone())),
                    );
                }
            }
            _ => paths.push((String::new(), None, table.clone())),
        }
    }
    assert!(paths.len() > 25, "{}", paths.len());
    for (table, index, key) in &paths {
        for value in &odd {
            let mut rocket = base.clone();
            let slot = match (table.as_str(), index) {
                ("", _) => &mut rocket[key.as_str()],
                (t, Some(i)) => &mut rocket[t][*i][key.as_str()],
                (t, None) => &mut rocket[t][key.as_str()],
            };
            *slot = value.clone();
            let (s, v) = post(&app, "/api/check", &rocket).await;
            assert!(
                s == StatusCode::OK || s == StatusCode::UNPROCESSABLE_ENTITY,
                "{table}.{key} = {value}: {s} {v}"
            );
            if s != StatusCode::OK {
                assert!(v["error"]["message"].is_string(), "{v}");
            }
        }
    }
}

#[tokio::test]
async fn flights_are_held_to_the_step_limit() {
    let app = app();
    // Euler at dt = 10 µs for 60 s: 6 million steps (the file's max_steps allows 10 million).
    let mut r = table1();
    r["simulation"]["dt"] = j!("0.01 ms");
    let (s, v) = post(&app, "/api/simulate", &r).await;
    let (field, message) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
    assert_eq!(field.as_deref(), Some("simulation.dt"));
    assert!(
        message.contains("6000000 Euler steps") && message.contains("at most 1000000"),
        "{message}"
    );
    // Past the file's own max_steps, the rocket file's message.
    r["simulation"]["dt"] = j!("0.001 ms");
    let text = TABLE1_TOML.replace("dt = 0.0005", "dt = \"0.001 ms\"");
    let expected = hydrostage_config::parse(&text, "request").unwrap_err();
    let (s, v) = post(&app, "/api/simulate", &r).await;
    let (field, message) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
    assert_eq!((field, message), (expected.key, expected.message));
    // The same dt over a short t_max is fine.
    r["simulation"]["dt"] = j!("0.01 ms");
    r["simulation"]["t_max"] = j!(0.5);
    let (s, v) = post(&app, "/api/simulate?points=10", &r).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    let mut r = table1();
    r["simulation"]["max_steps"] = j!(50_000_000);
    let (s, v) = post(&app, "/api/simulate", &r).await;
    let (field, _) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
    assert_eq!(field.as_deref(), Some("simulation.max_steps"));
    // A dopri5 flight that needs more steps than the server allows fails alone.
    let small = router(Limits {
        flight_steps: 5,
        ..Limits::default()
    });
    let mut r = table1();
    r["simulation"]["integrator"] = j!("dopri5");
    let (s, v) = post(&small, "/api/simulate", &r).await;
    let (field, message) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
    assert_eq!(field.as_deref(), Some("simulation.max_steps"));
    assert!(message.contains("max_steps = 5"), "{message}");
}

#[tokio::test]
async fn check_gives_the_rocket_back_as_a_file() {
    let app = app();
    let text = example("single-stage.toml");
    let (s, v) = post(&app, "/api/check", &as_json(&text)).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    assert_eq!(v["rocket"], "2 L soda bottle");
    assert_eq!(v["stages"], 1);
    let written = v["toml"].as_str().unwrap();
    assert!(written.contains("gauge_pressure = \"60 psi\""), "{written}");
    let original = hydrostage_config::parse(&text, "request").unwrap();
    assert_eq!(
        hydrostage_config::parse(written, "request").unwrap(),
        original
    );
    assert_eq!(
        v["resolved_toml"],
        hydrostage_config::resolved_toml(&original)
    );
}

#[tokio::test]
async fn compare_is_the_cli_comparison() {
    let app = app();
    let (s, v) = post(&app, "/api/compare", &table1()).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    let expected =
        hydrostage_config::compare::compare(&hydrostage_config::builtin_table1()).unwrap();
    assert_eq!(v, serde_json::to_value(expected).unwrap());
    assert_eq!(v["models"].as_array().unwrap().len(), 3);
    // A dopri5 rocket whose Euler row would be too long for the server.
    let mut r = table1();
    r["simulation"]["integrator"] = j!("dopri5");
    r["simulation"]["dt"] = j!(1e-6);
    let (s, v) = post(&app, "/api/compare", &r).await;
    let (field, message) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
    assert_eq!(field.as_deref(), Some("simulation.dt"), "{message}");
}

#[tokio::test]
async fn sweep_flies_every_point_and_marks_the_best() {
    let app = app();
    let body = j!({
        "rocket": table1(), "path": "stage.1.water_volume",
        "from": 0.0004, "to": "1 L", "points": 7,
    });
    let (s, v) = post(&app, "/api/sweep", &body).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    let path = ParamPath::parse("stage.1.water_volume").unwrap();
    let axis = Axis::linear(path, 0.0004, 0.001, 7).unwrap();
    let base = table1_scenario();
    let expected = studies::sweep(&base, &Sweep::One(axis.clone()), &studies::no_progress);
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 7);
    for ((row, x), e) in rows.iter().zip(axis.values()).zip(&expected.rows) {
        assert_eq!(row["value"].as_f64(), Some(*x));
        let s = e.outcome.as_ref().unwrap();
        assert_eq!(row["apogee_m"].as_f64(), Some(s.apogee_m));
        assert_eq!(row["flight_time_s"].as_f64(), Some(s.flight_time_s));
        assert!(row["error"].is_null());
    }
    let best = expected.best(Figure::ApogeeM, Goal::Maximize).unwrap();
    assert_eq!(v["best"]["index"], best.index);
    assert_eq!(v["best"]["value"].as_f64(), Some(axis.values()[best.index]));
    assert_eq!(v["base_value"].as_f64(), Some(0.0006));
    assert_eq!(v["unit"], "m³");
    // Points that cannot fly are rows with their error; the others still fly.
    let body = j!({"rocket": table1(), "path": "stage.1.water_volume", "values": ["1 L", "3 L"]});
    let (s, v) = post(&app, "/api/sweep", &body).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    assert!(v["rows"][0]["error"].is_null() && v["rows"][0]["apogee_m"].is_f64());
    assert_eq!(v["rows"][1]["error"]["field"], "stage.1.water_volume");
    assert!(v["rows"][1]["apogee_m"].is_null());
    // Minimising another figure.
    let body = j!({"rocket": table1(), "path": "check_valve.pressure_difference", "from": "0 atm",
        "to": "6 atm", "points": 5, "figure": "flight_time_s", "goal": "minimize"});
    let (s, v) = post(&app, "/api/sweep", &body).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    let times: Vec<f64> = v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["flight_time_s"].as_f64().unwrap())
        .collect();
    let least = times.iter().cloned().fold(f64::INFINITY, f64::min);
    assert_eq!(v["best"]["figure_value"].as_f64(), Some(least));
}

#[tokio::test]
async fn sweep_limits_and_bad_fields() {
    let app = app();
    let ok = j!({"rocket": table1(), "path": "stage.1.water_volume", "from": "400 mL", "to": "1 L", "points": 5});
    let with = |key: &str, value: Value| {
        let mut b = ok.clone();
        b[key] = value;
        b
    };
    let cases = [
        (with("points", j!(202)), "points", "from 2 to 201"),
        (with("points", j!(1)), "points", "from 2 to 201"),
        (with("points", j!("5")), "points", "whole number"),
        (
            with("path", j!("stage.3.water_volume")),
            "path",
            "the rocket has 2",
        ),
        (
            with("path", j!("stage.1.colour")),
            "path",
            "accepted: stage.N.<field>",
        ),
        (with("from", j!("400 psi")), "from", "unit of pressure"),
        (with("to", j!(null)), "to", "expected a volume"),
        (with("figure", j!("height")), "figure", "apogee_m"),
        (with("goal", j!("best")), "goal", "maximize"),
        (with("colour", j!(1)), "colour", "unknown key"),
        (with("values", j!([1])), "values", "not both"),
        (with("rocket", j!({"stage": []})), "stage", "stage"),
    ];
    for (body, field, needle) in cases {
        let (s, v) = post(&app, "/api/sweep", &body).await;
        let (f, message) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
        assert_eq!(f.as_deref(), Some(field), "{message}");
        assert!(message.contains(needle), "{field}: {message}");
    }
    let mut missing = ok.clone();
    missing.as_object_mut().unwrap().remove("points");
    let (s, v) = post(&app, "/api/sweep", &missing).await;
    let (f, _) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
    assert_eq!(f.as_deref(), Some("points"));
    // The work budget: 201 Euler flights of up to t_max / dt = 1 000 000 steps each.
    let mut r = table1();
    r["simulation"]["dt"] = j!(6e-5);
    let (s, v) = post(
        &app,
        "/api/sweep",
        &j!({"rocket": r, "path": "stage.1.water_volume",
        "from": "400 mL", "to": "1 L", "points": 201}),
    )
    .await;
    let (f, message) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
    assert_eq!(f.as_deref(), Some("points"));
    assert!(message.contains("more than the 50000000"), "{message}");
    // A sweep of dt counts each point's own steps.
    let (s, v) = post(&app, "/api/sweep", &j!({"rocket": table1(), "path": "simulation.dt",
        "values": [0.0005, 1e-4, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5, 6e-5]})).await;
    let (f, _) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
    assert_eq!(f.as_deref(), Some("points"));
}

#[tokio::test]
async fn montecarlo_answers_the_cli_json_with_the_landing_dispersion() {
    let app = app();
    // The uncertainty example's table, its charge's entry replaced by `vary` and the
    // first-stage water's spread widened, flown by dopri5.
    let mut rocket = as_json(&example("chang-weng-table1-uncertainty.toml"));
    rocket["simulation"]["integrator"] = j!("dopri5");
    let body = j!({"rocket": rocket, "samples": 300, "seed": 4,
        "vary": ["stage.*.pressure=normal(nominal, 3 psi)",
                 "stage.1.water_volume=uniform(550 mL, 650 mL)"]});
    let (s, v) = post(&app, "/api/montecarlo", &body).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    // The library's run of the same study, written by the CLI's JSON builder.
    let mut loaded = hydrostage_config::parse_json(&rocket, "request").unwrap();
    // The distributions as the CLI's `--vary` reads them.
    let mut uncertain = loaded.uncertainty.clone();
    let base = table1_scenario();
    for (path, text) in [
        ("stage.*.pressure", "normal(nominal, 3 psi)"),
        ("stage.1.water_volume", "uniform(550 mL, 650 mL)"),
    ] {
        let path = ParamPath::parse(path).unwrap();
        let u = studies::Uncertain {
            variable: path.into(),
            distribution: hydrostage_config::study::distribution(
                &path,
                text,
                base.get(&path).map_err(|e| e.to_string()),
            )
            .unwrap(),
        };
        let slot = uncertain
            .iter_mut()
            .find(|x| x.variable == u.variable)
            .unwrap();
        *slot = u;
    }
    // The server gives each dopri5 flight an equal share of its 50 000 000-step budget.
    loaded.settings.max_steps = loaded.settings.max_steps.min(50_000_000 / 300 / 10);
    let base = Scenario::new(loaded.rocket, loaded.environment, loaded.settings);
    let settings = studies::MonteCarloSettings {
        samples: 300,
        seed: 4,
        ..Default::default()
    };
    let r =
        studies::monte_carlo(&base, &uncertain, &settings, &studies::no_progress, None).unwrap();
    let expected =
        serde_json::to_value(hydrostage_config::montecarlo::montecarlo_json(&r, None)).unwrap();
    assert_eq!(v, expected);
    // Every branch's landings: the flights that gave figures, counted; figures as numbers
    // (or null where not one).
    assert_eq!(v["samples"], 300);
    for branch in ["main", "spent-stage-1"] {
        let d = &v["landing"][branch];
        assert_eq!(d["flights"], v["succeeded"], "{branch}: {d}");
        assert!(d["cep_m"].is_number() && d["ellipse_95"]["semi_major_m"].is_number());
    }
    assert!(v.get("measured").is_none());
}

#[tokio::test]
async fn montecarlo_limits_and_bad_fields() {
    let app = app();
    let mut rocket = table1();
    rocket["simulation"]["integrator"] = j!("dopri5");
    let ok =
        j!({"rocket": rocket, "samples": 20, "vary": ["stage.1.dry_mass=normal(nominal, 1 g)"]});
    let with = |key: &str, value: Value| {
        let mut b = ok.clone();
        b[key] = value;
        b
    };
    let (s, v) = post(&app, "/api/montecarlo", &ok).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    assert_eq!(v["succeeded"], 20);
    let cases = [
        (with("samples", j!(0)), "samples", "from 1 to 10000"),
        (with("samples", j!(10_001)), "samples", "from 1 to 10000"),
        (with("seed", j!(-1)), "seed", "whole number"),
        (
            with("vary", j!("stage.1.dry_mass=normal(nominal, 1 g)")),
            "vary",
            "array",
        ),
        (with("vary", j!([])), "vary", "no uncertain inputs"),
        (with("vary", j!([3])), "vary.1", "expected a string"),
        (
            with("vary", j!(["stage.1.dry_mass"])),
            "vary.1",
            "PATH=DISTRIBUTION",
        ),
        (
            with("vary", j!(["stage.3.dry_mass=normal(1 g, 1 g)"])),
            "vary.1",
            "the rocket has 2",
        ),
        (
            with("vary", j!(["stage.1.dry_mass=gamma(1, 2)"])),
            "vary.1",
            "unknown distribution",
        ),
        (
            with("vary", j!(["stage.1.dry_mass=normal(nominal, -1 g)"])),
            "vary.1",
            "sd",
        ),
        (
            with("vary", j!(["simulation.dt=uniform(1e-4, 1e-3)"])),
            "vary.1",
            "not how the flight",
        ),
        (with("colour", j!(1)), "colour", "unknown key"),
    ];
    for (body, field, needle) in cases {
        let (s, v) = post(&app, "/api/montecarlo", &body).await;
        let (f, message) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
        assert_eq!(f.as_deref(), Some(field), "{message}");
        assert!(message.contains(needle), "{field}: {message}");
    }
    // The work budget: 1000 Euler flights of t_max / dt = 120 000 steps each.
    let (s, v) = post(
        &app,
        "/api/montecarlo",
        &j!({"rocket": table1(), "samples": 1000,
        "vary": ["stage.1.dry_mass=normal(nominal, 1 g)"]}),
    )
    .await;
    let (f, message) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
    assert_eq!(f.as_deref(), Some("samples"));
    assert!(message.contains("more than the 50000000"), "{message}");
}

#[tokio::test]
async fn optimize_finds_the_librarys_optimum() {
    let app = app();
    let body = j!({"rocket": table1(), "variables": [
        {"path": "stage.1.water_volume", "lower": 0.0003, "upper": 0.0015}]});
    let (s, v) = post(&app, "/api/optimize", &body).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    let expected = studies::optimize(
        &table1_scenario(),
        &[Bounded {
            variable: Variable::from(ParamPath::parse("stage.1.water_volume").unwrap()),
            lower: 0.0003,
            upper: 0.0015,
        }],
        Figure::ApogeeM,
        Goal::Maximize,
        &OptimizeSettings {
            max_iterations: 100,
            ..OptimizeSettings::default()
        },
        &studies::no_progress,
    )
    .unwrap();
    assert_eq!(v["method"], "brent");
    assert_eq!(v["values"][0].as_f64(), Some(expected.optimum.values[0]));
    assert_eq!(v["objective"].as_f64(), Some(expected.optimum.objective));
    assert_eq!(v["evaluations"], expected.optimum.evaluations);
    assert_eq!(
        v["summary"]["apogee_m"].as_f64(),
        Some(expected.summary.apogee_m)
    );
    assert_eq!(
        v["history"].as_array().unwrap().len(),
        expected.optimum.evaluations
    );
    assert_eq!(v["paths"], j!(["stage.1.water_volume"]));
    // Two variables: Nelder-Mead.
    let body = j!({"rocket": table1(), "max_iterations": 20, "variables": [
        {"path": "stage.1.water_volume", "lower": "300 mL", "upper": "1.5 L"},
        {"path": "check_valve.pressure_difference", "lower": "1 atm", "upper": "5 atm"}]});
    let (s, v) = post(&app, "/api/optimize", &body).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    assert_eq!(v["method"], "nelder-mead");
    let bad = [
        (
            j!([{"path": "stage.1.water_volume", "lower": "1 L", "upper": "0.5 L"}]),
            "variables.1.upper",
        ),
        (
            j!([{"path": "simulation.dt", "lower": 1e-4, "upper": 1e-3}]),
            "variables.1.path",
        ),
        (
            j!([{"path": "stage.1.water_volume", "lower": "1 L"}]),
            "variables.1.upper",
        ),
        (
            j!([{"path": "stage.1.water_volume", "lower": "1 L", "upper": "2 L", "step": 1}]),
            "variables.1.step",
        ),
        (j!([]), "variables"),
        (j!("stage.1.water_volume"), "variables"),
    ];
    for (variables, field) in bad {
        let (s, v) = post(
            &app,
            "/api/optimize",
            &j!({"rocket": table1(), "variables": variables}),
        )
        .await;
        let (f, message) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
        assert_eq!(f.as_deref(), Some(field), "{message}");
    }
    let (s, v) = post(
        &app,
        "/api/optimize",
        &j!({"rocket": table1(), "max_iterations": 201,
        "variables": [{"path": "stage.1.water_volume", "lower": "1 L", "upper": "2 L"}]}),
    )
    .await;
    let (f, _) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
    assert_eq!(f.as_deref(), Some("max_iterations"));
    // A bound inside which a design cannot fly stops the search with the study's message.
    let (s, v) = post(
        &app,
        "/api/optimize",
        &j!({"rocket": table1(),
        "variables": [{"path": "stage.1.water_volume", "lower": "1 L", "upper": "4 L"}]}),
    )
    .await;
    let (_, message) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
    assert!(message.contains("the flight failed"), "{message}");
}

#[tokio::test]
async fn the_page_and_its_assets_are_served_from_the_binary() {
    let app = app();
    for (uri, kind, needle) in [
        (
            "/",
            "text/html",
            "<script type=\"module\" src=\"/js/main.js\">",
        ),
        (
            "/index.html",
            "text/html",
            "<script src=\"/vendor/uPlot.iife.min.js\">",
        ),
        ("/js/flight.js", "text/javascript", "/api/simulate"),
        ("/style.css", "text/css", "@media"),
        ("/vendor/uPlot.iife.min.js", "text/javascript", "uPlot"),
        ("/vendor/uPlot.min.css", "text/css", ".uplot"),
    ] {
        let (s, body, headers) = raw(&app, Method::GET, uri, None).await;
        assert_eq!(s, StatusCode::OK, "{uri}");
        assert!(
            headers[header::CONTENT_TYPE]
                .to_str()
                .unwrap()
                .starts_with(kind),
            "{uri}"
        );
        assert!(String::from_utf8_lossy(&body).contains(needle), "{uri}");
        let csp = headers[header::CONTENT_SECURITY_POLICY].to_str().unwrap();
        assert!(csp.starts_with("default-src 'self'"), "{csp}");
    }
    // The page loads nothing from elsewhere.
    let (_, page, _) = raw(&app, Method::GET, "/", None).await;
    let page = String::from_utf8(page).unwrap();
    assert!(
        !page.contains("http://") && !page.contains("https://"),
        "{page}"
    );
}

/// Every ES module of the page (each file under `static/js/`) is served from the binary as it is
/// on disk, as JavaScript (a browser runs a module only with a JavaScript content type), and
/// every module a module imports is one of them.
#[tokio::test]
async fn every_page_module_is_served_as_javascript() {
    let app = app();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("static/js");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".js"))
        .collect();
    names.sort();
    assert!(names.iter().any(|n| n == "main.js"), "{names:?}");
    for name in &names {
        let uri = format!("/js/{name}");
        let (s, body, headers) = raw(&app, Method::GET, &uri, None).await;
        assert_eq!(s, StatusCode::OK, "{uri}");
        assert_eq!(
            headers[header::CONTENT_TYPE],
            "text/javascript; charset=utf-8",
            "{uri}"
        );
        assert_eq!(body, std::fs::read(dir.join(name)).unwrap(), "{uri}");
        let text = String::from_utf8(body).unwrap();
        for import in text.split("from \"./").skip(1) {
            let imported = &import[..import.find('"').unwrap()];
            assert!(
                names.iter().any(|n| n == imported),
                "{uri} imports {imported}, which is not under static/js"
            );
        }
    }
}

/// Writes one HTTP/1.1 request on a fresh connection and reads the whole answer.
async fn http(addr: std::net::SocketAddr, path: &str, body: &str) -> String {
    use tokio::io::{AsyncReadExt, AsyncWriteExt};
    let mut s = tokio::net::TcpStream::connect(addr).await.unwrap();
    let req = format!(
        "POST {path} HTTP/1.1\r\nHost: test\r\nContent-Type: application/json\r\n\
         Content-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    );
    s.write_all(req.as_bytes()).await.unwrap();
    let mut out = String::new();
    s.read_to_string(&mut out).await.unwrap();
    out
}

/// A long sweep does not hold up a flight asked for while it runs: the flight's answer
/// comes back first. (An order, not a time: the sweep is a few hundred flights, the flight
/// one.)
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_sweep_does_not_stall_other_requests() {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
    let server = tokio::spawn(hydrostage_web::serve(listener, Limits::default(), async {
        let _ = stopped.await;
    }));
    let sweep_body = j!({"rocket": table1(), "path": "stage.1.water_volume",
        "from": "300 mL", "to": "1.5 L", "points": 201})
    .to_string();
    let order = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let o = order.clone();
    let sweep = tokio::spawn(async move {
        let answer = http(addr, "/api/sweep", &sweep_body).await;
        o.lock().unwrap().push("sweep");
        answer
    });
    tokio::time::sleep(Duration::from_millis(30)).await;
    let flight = http(addr, "/api/simulate?points=10", &table1().to_string()).await;
    order.lock().unwrap().push("flight");
    let sweep = sweep.await.unwrap();
    assert!(flight.starts_with("HTTP/1.1 200"), "{flight}");
    assert!(
        sweep.starts_with("HTTP/1.1 200"),
        "{}",
        &sweep[..200.min(sweep.len())]
    );
    assert_eq!(*order.lock().unwrap(), ["flight", "sweep"]);
    let _ = stop.send(());
    server.await.unwrap().unwrap();
}

/// A study that finds every study slot taken, and no time to wait, is told the server is busy
/// (503, JSON); the flight routes are not held up by it.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_full_queue_answers_busy() {
    let app = router(Limits {
        concurrent_studies: 1,
        queue_wait: Duration::ZERO,
        ..Limits::default()
    });
    let long = j!({"rocket": table1(), "path": "stage.1.water_volume",
        "from": "300 mL", "to": "1.5 L", "points": 201});
    let first = {
        let app = app.clone();
        let long = long.clone();
        tokio::spawn(async move { post(&app, "/api/sweep", &long).await })
    };
    tokio::time::sleep(Duration::from_millis(30)).await;
    let (s, v) = post(&app, "/api/sweep", &long).await;
    let (field, message) = error_of(s, &v, StatusCode::SERVICE_UNAVAILABLE);
    assert_eq!(field, None);
    assert!(message.contains("busy"), "{message}");
    let (s, _) = post(&app, "/api/simulate?points=10", &table1()).await;
    assert_eq!(s, StatusCode::OK);
    let (s, v) = first.await.unwrap();
    assert_eq!(s, StatusCode::OK, "{v}");
}

/// Heavy flights wait in a queue of their own: with every place in it held, light flights
/// (Table 1 as shipped, dopri5 without a grid, a coarse grid) are still answered, and a
/// heavy one (a fine grid) is told the server is busy; once a place is free it flies.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn light_flights_are_not_queued_behind_heavy_ones() {
    let limits = Limits {
        queue_wait: Duration::ZERO,
        // Records of more than 20 000 samples are heavy here (the default is 500 000).
        heavy_flight_samples: 20_000,
        ..Limits::default()
    };
    let app = hydrostage_web::App::new(limits.clone());
    let routes = hydrostage_web::router_with(app.clone());
    let grid = |interval: f64| {
        let mut r = table1();
        r["simulation"]["integrator"] = j!("dopri5");
        r["simulation"]["output_interval"] = j!(interval);
        r
    };
    let mut dopri5 = table1();
    dopri5["simulation"]["integrator"] = j!("dopri5");
    // 2 × (60 s / 0.01 s + 1) = 12 002 samples at most; 2 × (60 s / 1 ms + 1) = 120 002.
    let (light, heavy) = (grid(0.01), grid(0.001));
    let weigh = |r: &Value| {
        let l = hydrostage_config::parse_json(r, "x").unwrap();
        limits.weigh(&l.settings, l.rocket.stages().len())
    };
    assert_eq!(weigh(&light), hydrostage_web::FlightWeight::Light);
    assert_eq!(weigh(&heavy), hydrostage_web::FlightWeight::Heavy);
    let mut held = Vec::new();
    for _ in 0..limits.concurrent_heavy_flights {
        held.push(app.turn(hydrostage_web::Queue::HeavyFlights).await.unwrap());
    }
    assert!(app.turn(hydrostage_web::Queue::HeavyFlights).await.is_err());
    for rocket in [&light, &dopri5] {
        let (s, v) = post(&routes, "/api/simulate?points=10", rocket).await;
        assert_eq!(s, StatusCode::OK, "{v}");
    }
    let (s, v) = post(&routes, "/api/simulate?points=10", &heavy).await;
    let (field, message) = error_of(s, &v, StatusCode::SERVICE_UNAVAILABLE);
    assert_eq!(field, None);
    assert!(message.contains("heavy flights"), "{message}");
    // Table 1 as shipped: 240 000 samples at most, heavy at this threshold.
    let (s, _) = post(&routes, "/api/simulate?points=10", &table1()).await;
    assert_eq!(s, StatusCode::SERVICE_UNAVAILABLE);
    drop(held);
    let (s, v) = post(&routes, "/api/simulate?points=10", &heavy).await;
    assert_eq!(s, StatusCode::OK, "{v}");
}

/// A request that comes again byte for byte is answered from the cache of recent flights,
/// with the same bytes; another body or another `?points=` is flown.
#[tokio::test]
async fn repeated_requests_are_answered_from_the_cache() {
    let app = app();
    let body = table1().to_string();
    let get = |uri: &'static str, body: String| {
        let app = app.clone();
        async move {
            let (status, bytes, headers) = raw(&app, Method::POST, uri, Some(body)).await;
            assert_eq!(status, StatusCode::OK);
            let cache = headers["x-hydrostage-cache"].to_str().unwrap().to_owned();
            (bytes, cache)
        }
    };
    let (first, c1) = get("/api/simulate", body.clone()).await;
    let (second, c2) = get("/api/simulate", body.clone()).await;
    assert_eq!((c1.as_str(), c2.as_str()), ("miss", "hit"));
    assert_eq!(first, second);
    let (fewer, c3) = get("/api/simulate?points=50", body.clone()).await;
    assert_eq!(c3, "miss");
    assert_ne!(fewer, first);
    let mut other = table1();
    other["check_valve"]["pressure_difference"] = serde_json::json!("3 atm");
    let (_, c4) = get("/api/simulate", other.to_string()).await;
    assert_eq!(c4, "miss");
    // Bad requests are never kept: the same bad body is refused again, with its message.
    let bad = r#"{"stage": 1}"#.to_owned();
    for _ in 0..2 {
        let (status, _, _) = raw(&app, Method::POST, "/api/simulate", Some(bad.clone())).await;
        assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY);
    }
}

/// A rocket of more stages than the server flies is refused before it flies (300 stages
/// once recorded 6.5 GB): a 422 naming `stage` and the limit, on every route that flies it.
#[tokio::test]
async fn too_many_stages_are_refused_before_flying() {
    // A larger body limit than the default, which these long stage tables exceed.
    let app = router(Limits {
        body_bytes: 4 << 20,
        ..Limits::default()
    });
    let limit = Limits::default().stages;
    let mut r = table1();
    let stage = r["stage"][1].clone();
    let valve = r["check_valve"].clone();
    r["stage"] = Value::Array(vec![stage; 300]);
    r["check_valve"] = Value::Array(vec![valve; 299]);
    for route in ["/api/simulate", "/api/check", "/api/compare"] {
        let (s, v) = post(&app, route, &r).await;
        let (field, message) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
        assert_eq!(field.as_deref(), Some("stage"), "{route}: {message}");
        assert!(
            message.contains(&format!("at most {limit} stages")),
            "{route}: {message}"
        );
    }
    // At the limit the rocket is accepted.
    r["stage"].as_array_mut().unwrap().truncate(limit);
    r["check_valve"].as_array_mut().unwrap().truncate(limit - 1);
    let (s, v) = post(&app, "/api/check", &r).await;
    assert_eq!(s, StatusCode::OK, "{v}");
}

/// A record that could hold more samples than the server keeps is refused before flying:
/// a fine output grid (1e-8 s once reached 7.2 GB) or, with Euler, a fine step.
#[tokio::test]
async fn records_too_large_are_refused_before_flying() {
    let app = app();
    let limit = Limits::default().record_samples;
    let mut r = table1();
    r["simulation"]["integrator"] = j!("dopri5");
    r["simulation"]["output_interval"] = j!(1e-8);
    for route in ["/api/simulate", "/api/check"] {
        let (s, v) = post(&app, route, &r).await;
        let (field, message) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
        assert_eq!(
            field.as_deref(),
            Some("simulation.output_interval"),
            "{message}"
        );
        assert!(
            message.contains(&format!("the {limit} this server")),
            "{message}"
        );
    }
    // A grid the record can hold flies.
    r["simulation"]["output_interval"] = j!(0.001);
    let (s, v) = post(&app, "/api/simulate?points=10", &r).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    // dopri5 without a grid: a closed-form coast samples every 0.01 s of t_max a branch.
    let mut r = table1();
    r["simulation"]["integrator"] = j!("dopri5");
    r["simulation"]["t_max"] = j!(1e6);
    let (s, v) = post(&app, "/api/simulate", &r).await;
    let (field, message) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
    assert_eq!(field.as_deref(), Some("simulation.t_max"), "{message}");
    // Euler records a sample a step: held by the record limit when it is below the steps'.
    let small = router(Limits {
        record_samples: 1000,
        ..Limits::default()
    });
    let (s, v) = post(&small, "/api/simulate", &table1()).await;
    let (field, message) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
    assert_eq!(field.as_deref(), Some("simulation.dt"), "{message}");
}

/// The answer cache is bounded in bytes: an answer over an eighth of the budget is flown
/// again every time, and smaller ones are kept.
#[tokio::test]
async fn the_cache_does_not_keep_answers_over_its_share() {
    let body = table1().to_string();
    let cache_of = |app: &Router, uri: &'static str| {
        let app = app.clone();
        let body = body.clone();
        async move {
            let (status, bytes, headers) = raw(&app, Method::POST, uri, Some(body)).await;
            assert_eq!(status, StatusCode::OK);
            let cache = headers["x-hydrostage-cache"].to_str().unwrap().to_owned();
            (bytes.len(), cache)
        }
    };
    let app = router(Limits {
        cache_bytes: 800_000,
        ..Limits::default()
    });
    let (all, c1) = cache_of(&app, "/api/simulate?points=all").await;
    assert!(
        all > 100_000,
        "{all} bytes: the test needs an answer over 800 kB / 8"
    );
    let (_, c2) = cache_of(&app, "/api/simulate?points=all").await;
    assert_eq!((c1.as_str(), c2.as_str()), ("miss", "miss"));
    let (small, c3) = cache_of(&app, "/api/simulate?points=10").await;
    assert!(small < 90_000, "{small}");
    let (_, c4) = cache_of(&app, "/api/simulate?points=10").await;
    assert_eq!((c3.as_str(), c4.as_str()), ("miss", "hit"));
}

/// The Table 1 rocket on a 15 mm launch tube 30 cm long, with a 35 cm canopy on the first
/// stage (out 0.3 s after the separation) and a 30 cm one on the second (at apogee), as the
/// page sends it.
fn table1_tube_parachutes() -> Value {
    let mut r = table1();
    r["launcher"] = j!({"tube_outer_diameter": "15 mm", "tube_length": "30 cm"});
    r["stage"][0]["parachute"] = j!({"drag_coefficient": 1.5, "diameter": "35 cm",
        "deploy": "separation", "delay": "0.3 s"});
    r["stage"][1]["parachute"] = j!({"drag_coefficient": 1.5, "diameter": "30 cm"});
    r
}

/// The events of `branch` in the summary `v`.
fn events_of<'a>(v: &'a Value, branch: &str) -> &'a [Value] {
    v["events"]
        .as_array()
        .unwrap()
        .iter()
        .find(|b| b["branch"] == branch)
        .unwrap_or_else(|| panic!("no branch {branch}: {v}"))["events"]
        .as_array()
        .unwrap()
}

fn event<'a>(events: &'a [Value], kind: &str) -> &'a Value {
    events
        .iter()
        .find(|e| e["kind"] == kind)
        .unwrap_or_else(|| panic!("no {kind} in {events:?}"))
}

fn branch_figures<'a>(v: &'a Value, branch: &str) -> &'a Value {
    v["branches"]
        .as_array()
        .unwrap()
        .iter()
        .find(|b| b["branch"] == branch)
        .unwrap_or_else(|| panic!("no branch {branch}: {v}"))
}

#[tokio::test]
async fn a_launch_tube_and_parachutes_fly_with_their_events_and_figures() {
    let app = app();
    let rocket = table1_tube_parachutes();
    let (status, v) = post(&app, "/api/simulate", &rocket).await;
    assert_eq!(status, StatusCode::OK, "{v}");
    let loaded = hydrostage_config::parse_json(&rocket, "request").unwrap();
    assert!(loaded.rocket.launcher().active_tube().is_some());
    assert!(loaded
        .rocket
        .stages()
        .iter()
        .all(|s| s.parachute().is_some()));
    // The summary is the CLI's, new keys included.
    let s = &v["summary"];
    assert_eq!(*s, summary_json(&loaded));
    let peak = s["max_acceleration_m_s2"].as_f64().unwrap();
    let over_1ms = s["max_acceleration_1ms_m_s2"].as_f64().unwrap();
    // Euler's velocity moves by a·dt a step, so a mean over 1 ms is a mean of the samples'
    // accelerations: above zero, at most the largest of them.
    assert!(over_1ms > 0.0 && over_1ms <= peak, "{over_1ms} vs {peak}");
    for b in s["branches"].as_array().unwrap() {
        assert!(b["max_acceleration_1ms_m_s2"].is_f64(), "{b}");
        assert_eq!(b["landing_speed_m_s"].is_f64(), b["landed"] == true, "{b}");
    }

    // The tube's exit: after lift-off, once the rocket has risen the tube's 0.3 m, before the
    // water runs out; the only event with a pressure.
    let main = events_of(s, "main");
    let kinds: Vec<&str> = main.iter().map(|e| e["kind"].as_str().unwrap()).collect();
    let at = |k: &str| kinds.iter().position(|&x| x == k).unwrap();
    assert!(
        at("LiftOff") < at("LaunchTubeExit") && at("LaunchTubeExit") < at("WaterDepleted"),
        "{kinds:?}"
    );
    let exit = event(main, "LaunchTubeExit");
    assert!(
        (exit["height_m"].as_f64().unwrap() - 0.3).abs() < 1e-3,
        "{exit}"
    );
    let p = exit["pressure_pa"].as_f64().unwrap();
    assert!(p > hydrostage::ATM && p < 810_400.0, "{exit}");
    for b in s["events"].as_array().unwrap() {
        for e in b["events"].as_array().unwrap() {
            assert_eq!(
                e.get("pressure_pa").is_some(),
                e["kind"] == "LaunchTubeExit",
                "{e}"
            );
        }
    }

    // Each parachute's events on the body that carries it, named by its stage: the upper
    // stage's at apogee, the lower stage's 0.3 s after the separation; each open 0.2 s (the
    // default inflation time) after it is deployed.
    let separation = event(main, "Separation")["time_s"].as_f64().unwrap();
    for (branch, stage, deployed_at) in [
        ("main", 2, event(main, "Apogee")["time_s"].as_f64().unwrap()),
        ("spent-stage-1", 1, separation + 0.3),
    ] {
        let events = events_of(s, branch);
        let deployed = event(events, "ParachuteDeployed");
        let open = event(events, "ParachuteOpen");
        assert_eq!(deployed["stage"], stage, "{deployed}");
        assert_eq!(open["stage"], stage, "{open}");
        let t = deployed["time_s"].as_f64().unwrap();
        assert!(
            (t - deployed_at).abs() < 1e-3,
            "{branch}: deployed at {t}, expected {deployed_at}"
        );
        let inflation = open["time_s"].as_f64().unwrap() - t;
        assert!(
            (inflation - 0.2).abs() < 1e-3,
            "{branch}: inflated in {inflation} s"
        );
    }

    // Under its canopy the upper stage lands at its terminal speed sqrt(2 m g / (rho C_D A)),
    // m its 174 g of dry mass: between the canopy's drag area alone (1.5 x pi 0.15^2 m^2)
    // and that plus the bottle's (0.55 x 0.00369 m^2), within 3 % for the step's and the
    // approach's error; without parachutes it falls several times faster.
    let e = &loaded.environment;
    let terminal = |drag_area: f64| (2.0 * 0.174 * e.gravity / (e.air_density * drag_area)).sqrt();
    let canopy = 1.5 * std::f64::consts::PI * 0.15 * 0.15;
    let landing = branch_figures(s, "main")["landing_speed_m_s"]
        .as_f64()
        .unwrap();
    let (low, high) = (terminal(canopy + 0.55 * 0.00369), terminal(canopy));
    assert!(
        landing > 0.97 * low && landing < 1.03 * high,
        "{landing} m/s, terminal {low}..{high} m/s"
    );
    let (_, bare) = post(&app, "/api/simulate?points=10", &table1()).await;
    let bare_landing = branch_figures(&bare["summary"], "main")["landing_speed_m_s"]
        .as_f64()
        .unwrap();
    assert!(
        bare_landing > 3.0 * landing,
        "{bare_landing} vs {landing} m/s"
    );
    assert!(!events_of(&bare["summary"], "main")
        .iter()
        .any(|e| e["kind"] == "LaunchTubeExit" || e["kind"] == "ParachuteDeployed"));

    // The charts' series keep every event's sample.
    let series = v["branches"].as_array().unwrap();
    let times = series[0]["time_s"].as_array().unwrap();
    for kind in ["LaunchTubeExit", "ParachuteDeployed", "ParachuteOpen"] {
        assert!(times.contains(&event(main, kind)["time_s"]), "{kind}");
    }

    // The rocket written back as a file reads as the same rocket.
    let (status, c) = post(&app, "/api/check", &rocket).await;
    assert_eq!(status, StatusCode::OK, "{c}");
    let written = c["toml"].as_str().unwrap();
    assert!(
        written.contains("[launcher]") && written.contains("[stage.parachute]"),
        "{written}"
    );
    assert_eq!(
        hydrostage_config::parse(written, "request").unwrap(),
        loaded
    );
}

/// A launch at 45° to the east from a 0.5 m rail on a 0.25 m pad, in a 3 m/s wind from the
/// west, as the page sends it: the summary is the CLI's, the main body leaves the rail
/// (RailExit, its speed) and lands east of the pad, and its series run east.
#[tokio::test]
async fn an_angled_launch_in_a_wind_lands_downrange() {
    let app = app();
    let mut rocket = table1();
    rocket["launcher"] = j!({"elevation": "45 deg", "azimuth": "90 deg",
        "rail_length": "0.5 m", "pad_height": "0.25 m"});
    rocket["environment"] = j!({"wind": {"speed": "3 m/s", "direction": "270 deg"}});
    let (status, v) = post(&app, "/api/simulate", &rocket).await;
    assert_eq!(status, StatusCode::OK, "{v}");
    let loaded = hydrostage_config::parse_json(&rocket, "request").unwrap();
    let s = &v["summary"];
    assert_eq!(*s, summary_json(&loaded));
    let exit = event(events_of(s, "main"), "RailExit");
    let speed = s["rail_exit_speed_m_s"].as_f64().unwrap();
    assert_eq!(exit["speed_m_s"].as_f64(), Some(speed));
    let main = branch_figures(s, "main");
    let x = main["landing_x_m"].as_f64().unwrap();
    assert!(x > 0.0, "{main}");
    let bearing = main["bearing_deg"].as_f64().unwrap();
    assert!(bearing > 45.0 && bearing < 135.0, "{main}");
    let series = &v["branches"][0];
    let xs: Vec<f64> = serde_json::from_value(series["x_m"].clone()).unwrap();
    assert_eq!(xs.last(), Some(&x));
    assert_eq!(xs[0], 0.0);
}

#[tokio::test]
async fn studies_take_the_launch_tube_and_parachute_paths() {
    let app = app();
    let rocket = table1_tube_parachutes();
    let base = {
        let l = hydrostage_config::parse_json(&rocket, "request").unwrap();
        Scenario::new(l.rocket, l.environment, l.settings)
    };
    // Each sweep's rows are the library's sweep of the same axis.
    for (path, from, to, unit) in [
        ("launcher.tube_length", j!("10 cm"), j!(0.5), "m"),
        ("launcher.tube_outer_area", j!("1 cm2"), j!("2 cm2"), "m²"),
        ("stage.2.parachute.area", j!(0.05), j!("0.2 m2"), "m²"),
        ("stage.1.parachute.delay", j!("0 s"), j!("1 s"), "s"),
    ] {
        let body = j!({"rocket": rocket, "path": path, "from": from, "to": to, "points": 3,
            "figure": "flight_time_s"});
        let (s, v) = post(&app, "/api/sweep", &body).await;
        assert_eq!(s, StatusCode::OK, "{path}: {v}");
        assert_eq!(v["unit"], unit, "{path}");
        let values: Vec<f64> = v["rows"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["value"].as_f64().unwrap())
            .collect();
        let axis = Axis::list(ParamPath::parse(path).unwrap(), values).unwrap();
        let expected = studies::sweep(&base, &Sweep::One(axis), &studies::no_progress);
        for (row, e) in v["rows"].as_array().unwrap().iter().zip(&expected.rows) {
            let e = e.outcome.as_ref().unwrap();
            assert_eq!(
                row["flight_time_s"].as_f64(),
                Some(e.flight_time_s),
                "{path}"
            );
            assert_eq!(row["apogee_m"].as_f64(), Some(e.apogee_m), "{path}");
        }
    }
    // The optimiser takes them too.
    let body = j!({"rocket": rocket, "figure": "flight_time_s", "variables": [
        {"path": "stage.2.parachute.area", "lower": 0.03, "upper": 0.3}]});
    let (s, v) = post(&app, "/api/optimize", &body).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    assert!(
        v["values"][0]
            .as_f64()
            .is_some_and(|x| (0.03..=0.3).contains(&x)),
        "{v}"
    );
    // A path to a tube or a parachute the rocket does not have names the path.
    for (path, needle) in [
        ("launcher.tube_length", "launch tube"),
        ("stage.1.parachute.area", "parachute"),
    ] {
        let body = j!({"rocket": table1(), "path": path, "from": 0.1, "to": 0.2, "points": 2});
        let (s, v) = post(&app, "/api/sweep", &body).await;
        let (field, message) = error_of(s, &v, StatusCode::UNPROCESSABLE_ENTITY);
        assert_eq!(field.as_deref(), Some("path"), "{message}");
        assert!(message.contains(needle), "{path}: {message}");
    }
}

/// A synthetic CSV record: quiet for 0.3 s, 100 N (in lbf) from 300 to 500 ms, every
/// `step_ms` ms to 1 s.
fn pulse_record(step_ms: f64) -> String {
    let mut text = String::from("time_ms,thrust_lbf\n");
    let n = (1000.0 / step_ms).round() as usize;
    for i in 0..=n {
        let t = i as f64 * step_ms;
        let f = if (300.0..=500.0).contains(&t) {
            100.0 / 4.448_221_615_260_5
        } else {
            0.0
        };
        text.push_str(&format!("{t},{f}\n"));
    }
    text
}

/// `/api/thrust` answers what `hydrostage thrust --format json` prints (the same
/// `thrust_json`, key for key and value for value, on the refined model by default), the
/// curve thinned to at most 2000 points from the 10 kHz one, and a measured record (a
/// synthetic pulse sampled at 10 kHz, a body of some 200 kB, past the other routes' 64 KiB)
/// with its figures (as the CLI test's, to 1e-9) and its curve aligned at the start.
#[tokio::test]
async fn thrust_answers_the_cli_figures_and_the_curves() {
    let app = app();
    let rocket = as_json(&example("asen-2l-test-stand.toml"));
    let mut loaded = hydrostage_config::parse_json(&rocket, "request").unwrap();
    loaded.settings.model = hydrostage::ModelKind::Refined;
    let test = hydrostage::studies::thrust::thrust_test(
        &loaded.rocket,
        1,
        &loaded.environment,
        &loaded.settings,
        5.0,
    )
    .unwrap();
    let expected = hydrostage_config::thrust::thrust_json(&test, &loaded.settings, &[]);

    let record = pulse_record(0.1);
    let body = j!({"rocket": rocket, "measured": [{"name": "pulse.csv", "text": record}]});
    assert!(body.to_string().len() > 128 * 1024);
    let (status, v) = post(&app, "/api/thrust", &body).await;
    assert_eq!(status, StatusCode::OK, "{v}");
    for (key, value) in expected.as_object().unwrap() {
        assert_eq!(&v[key], value, "{key}");
    }
    assert_eq!(v["model"], "refined");
    let times = v["time_s"].as_array().unwrap();
    assert!(times.len() <= 2000 && times.len() > 1000, "{}", times.len());
    assert_eq!(times.len(), v["thrust_n"].as_array().unwrap().len());
    assert!(test.time_s.len() > 2000);
    assert_eq!(times.last().unwrap().as_f64(), test.time_s.last().copied());

    let m = &v["measured"][0];
    let f = |k: &str| m[k].as_f64().unwrap_or_else(|| panic!("{k}"));
    assert_eq!(m["name"], "pulse.csv");
    // 20 N s and its two 0.1 ms ramps above their 5 N crossings: 100 N × 0.1 ms × (1 − 0.05²).
    let expected_impulse = 20.0 + 100.0 * 1e-4 * (1.0 - 0.05 * 0.05);
    assert!((f("impulse_n_s") / expected_impulse - 1.0).abs() < 1e-9);
    assert!(f("rms_error_n") > 0.0);
    // Aligned: the record's 5 N crossing (0.05 ms up its ramp from 299.9 ms) is at the
    // prediction's start (which starts at full thrust, t = 0).
    let (mt, mf) = (
        m["time_s"].as_array().unwrap(),
        m["thrust_n"].as_array().unwrap(),
    );
    assert!(mt.len() <= 2000 && mt.len() == mf.len());
    let first = mt
        .iter()
        .zip(mf)
        .find(|(_, f)| f.as_f64().unwrap() > 5.0)
        .map(|(t, _)| t.as_f64().unwrap())
        .unwrap();
    assert!(first.abs() < 1e-3, "{first}");

    // Another model when asked, and stage 2 of Table 1.
    let (status, v) = post(
        &app,
        "/api/thrust",
        &j!({"rocket": table1(), "model": "chang-weng", "stage": 2}),
    )
    .await;
    assert_eq!(status, StatusCode::OK, "{v}");
    assert_eq!(
        (v["model"].as_str(), v["stage"].as_u64()),
        (Some("chang-weng"), Some(2))
    );
    assert!(v.get("measured").is_none());
}

/// Bad values are refused naming the field: a stage the rocket lacks, an unknown model,
/// baseline or key, a high-pass that is neither `fit` nor seconds, a broken record (its
/// line), a record without text, a threshold above the peak.
#[tokio::test]
async fn thrust_refuses_bad_values_naming_the_field() {
    let app = app();
    let cases = [
        (j!({"rocket": table1(), "stage": 3}), "stage", "1 to 2"),
        (j!({"rocket": table1(), "model": "x"}), "model", "refined"),
        (
            j!({"rocket": table1(), "processing": {"baseline": "cubic"}}),
            "processing.baseline",
            "linear",
        ),
        (
            j!({"rocket": table1(), "processing": {"high_pass": "yes"}}),
            "processing.high_pass",
            "fit",
        ),
        (
            j!({"rocket": table1(), "processing": {"window": 1}}),
            "processing.window",
            "zero_window_s",
        ),
        (
            j!({"rocket": table1(), "measured": [{"name": "b.csv", "text": "time_s,thrust_n\n0,1\n0.001,x\n"}]}),
            "measured.1.text",
            "b.csv:3",
        ),
        (
            j!({"rocket": table1(), "measured": [{"name": "b.csv"}]}),
            "measured.1.text",
            "required",
        ),
        (
            j!({"rocket": table1(), "threshold_n": 1e6}),
            "threshold_n",
            "peak thrust",
        ),
        (j!({"stage": 1}), "rocket", "required"),
        (
            j!({"rocket": table1(), "start_threshold_n": -1}),
            "start_threshold_n",
            "> 0 N",
        ),
    ];
    for (body, field, words) in cases {
        let (status, v) = post(&app, "/api/thrust", &body).await;
        let (f, message) = error_of(status, &v, StatusCode::UNPROCESSABLE_ENTITY);
        assert_eq!(f.as_deref(), Some(field), "{v}");
        assert!(message.contains(words), "{field}: {message}");
    }
}

/// `/api/fit` answers what the library's `fit` gives for the same rocket, bounds and data
/// (every key of `fit_json`, exactly): Table 1 on the paper's model and dopri5, its drag
/// coefficient calibrated to the paper's apogee 76.67 ± 0.62 m; the bounds given in either
/// form, the observation in either form.
#[tokio::test]
async fn fit_answers_the_librarys_fit() {
    use hydrostage::studies::fit::{fit, FitData, FitSettings, ObservedFigure};
    let app = app();
    let mut loaded = hydrostage_config::parse_json(&table1(), "request").unwrap();
    loaded.settings.model = hydrostage::ModelKind::ChangWeng;
    loaded.settings.integrator = hydrostage::IntegratorKind::Dopri5;
    let base = Scenario::new(loaded.rocket, loaded.environment, loaded.settings);
    let bounded = [Bounded {
        variable: Variable::from(ParamPath::parse("stage.*.drag_coefficient").unwrap()),
        lower: 0.2,
        upper: 1.2,
    }];
    let data = FitData {
        figures: vec![ObservedFigure {
            figure: Figure::ApogeeM,
            value: 76.67,
            sd: 0.62,
        }],
        thrust: None,
    };
    let expected =
        hydrostage_config::fit_json(&fit(&base, &bounded, &data, &FitSettings::default()).unwrap());
    assert!(expected["parameters"][0]["std"].as_f64().unwrap() > 0.0);
    for (vary, observed) in [
        (
            j!([{"path": "stage.*.drag_coefficient", "lower": 0.2, "upper": 1.2}]),
            j!(["apogee_m=76.67±0.62"]),
        ),
        (
            j!(["stage.*.drag_coefficient=0.2..1.2"]),
            j!([{"figure": "apogee_m", "value": 76.67, "sd": 0.62}]),
        ),
    ] {
        let body = j!({"rocket": table1(), "vary": vary, "observed": observed,
            "model": "chang-weng", "integrator": "dopri5"});
        let (status, v) = post(&app, "/api/fit", &body).await;
        assert_eq!(status, StatusCode::OK, "{v}");
        for (key, value) in expected.as_object().unwrap() {
            assert_eq!(&v[key], value, "{key}");
        }
        assert_eq!(
            v["parameters"][0]["value"],
            expected["parameters"][0]["value"]
        );
        assert_eq!(v["parameters"][0]["std"], expected["parameters"][0]["std"]);
        assert_eq!(
            (v["model"].as_str(), v["integrator"].as_str()),
            (Some("chang-weng"), Some("dopri5"))
        );
    }
}

/// A synthetic `time_s,thrust_n` record of Table 1's stage 1 on the stand at discharge
/// coefficient `cd` (the refined model, dopri5): quiet for 0.4 s before the release, then
/// the predicted curve, sampled at 1652 Hz with deterministic noise of about 1 N (a
/// xorshift's uniform on ±√3 N, seeded by `seed`).
fn synthetic_record(cd: f64, seed: u64) -> String {
    let mut loaded = hydrostage_config::parse_json(&table1(), "request").unwrap();
    loaded.settings.model = hydrostage::ModelKind::Refined;
    loaded.settings.integrator = hydrostage::IntegratorKind::Dopri5;
    let s = Scenario::new(loaded.rocket, loaded.environment, loaded.settings)
        .with(
            &ParamPath::parse("stage.1.discharge_coefficient").unwrap(),
            cd,
        )
        .unwrap();
    let test =
        hydrostage::studies::thrust::thrust_test(&s.rocket, 1, &s.environment, &s.settings, 5.0)
            .unwrap();
    let (ts, fs) = (&test.time_s, &test.thrust_n);
    let at = |t: f64| -> f64 {
        if t < ts[0] {
            return 0.0;
        }
        let i = ts.partition_point(|&x| x <= t).min(ts.len() - 1).max(1);
        let w = (t - ts[i - 1]) / (ts[i] - ts[i - 1]);
        fs[i - 1] + w.clamp(0.0, 1.0) * (fs[i] - fs[i - 1])
    };
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut text = String::from("time_s,thrust_n\n");
    let end = ts[ts.len() - 1];
    for i in 0.. {
        let t = -0.4 + f64::from(i) / 1652.0;
        if t > end {
            break;
        }
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let u = (state >> 11) as f64 / (1u64 << 53) as f64;
        let noise = (2.0 * u - 1.0) * 3f64.sqrt();
        text.push_str(&format!("{t},{}\n", at(t) + noise));
    }
    text
}

/// Two synthetic records made at C_d = 0.85 (refined model, the default with records;
/// dopri5, smooth in its inputs as a fit needs): the curve fit from 0.5..1 recovers it within
/// 3 of its standard deviations (a 0.3 % chance to fail for an honest σ; the seeds are
/// fixed), well posed.
#[tokio::test]
async fn fit_recovers_a_discharge_coefficient_from_thrust_records() {
    let app = app();
    let records = j!([
        {"name": "a.csv", "text": synthetic_record(0.85, 1)},
        {"name": "b.csv", "text": synthetic_record(0.85, 2)},
    ]);
    let body = j!({"rocket": table1(), "vary": ["stage.1.discharge_coefficient=0.5..1"],
        "integrator": "dopri5", "thrust": {"records": records, "compare": "curve"}});
    let (status, v) = post(&app, "/api/fit", &body).await;
    assert_eq!(status, StatusCode::OK, "{v}");
    assert_eq!(v["model"], "refined");
    let p = &v["parameters"][0];
    let (value, std) = (p["value"].as_f64().unwrap(), p["std"].as_f64().unwrap());
    assert!(
        std > 0.0 && (value - 0.85).abs() < 3.0 * std,
        "{value} ± {std}"
    );
    assert_eq!(v["records"].as_array().unwrap().len(), 2);
    assert_eq!(v["well_posed"], true, "{v}");
}

/// Bad input is refused naming the field: bounds, paths, observations, records (with the
/// record's line), comparison settings, counts, and a request with nothing to fit to.
#[tokio::test]
async fn fit_refuses_bad_input_naming_the_field() {
    let app = app();
    let vary = j!(["stage.*.drag_coefficient=0.2..1.2"]);
    let obs = j!(["apogee_m=76.67±0.62"]);
    let bad_record =
        j!({"records": [{"name": "b.csv", "text": "time_s,thrust_n\n0,1\n0.001,x\n"}]});
    let cases = [
        (
            j!({"rocket": table1(), "observed": obs}),
            "vary",
            "required",
        ),
        (
            j!({"rocket": table1(), "vary": [], "observed": obs}),
            "vary",
            "1 to 4",
        ),
        (
            j!({"rocket": table1(), "vary": [{"path": "stage.1.colour", "lower": 0, "upper": 1}], "observed": obs}),
            "vary.1.path",
            "stage.1.colour",
        ),
        (
            j!({"rocket": table1(), "vary": [{"path": "stage.3.drag_coefficient", "lower": 0.2, "upper": 1.2}], "observed": obs}),
            "vary.1.path",
            "stage",
        ),
        (
            j!({"rocket": table1(), "vary": [{"path": "stage.1.drag_coefficient", "lower": 1.2, "upper": 0.2}], "observed": obs}),
            "vary.1.upper",
            "more than lower",
        ),
        (
            j!({"rocket": table1(), "vary": ["stage.1.drag_coefficient=0.2"], "observed": obs}),
            "vary.1",
            "PATH=MIN..MAX",
        ),
        (
            j!({"rocket": table1(), "vary": ["simulation.dt=0.001..0.01"], "observed": obs}),
            "vary.1",
            "not how the flight",
        ),
        (
            j!({"rocket": table1(), "vary": vary, "observed": ["apogee_m:76"]}),
            "observed.1",
            "FIGURE=VALUE±SD",
        ),
        (
            j!({"rocket": table1(), "vary": vary, "observed": ["height_m=76±1"]}),
            "observed.1",
            "apogee_m",
        ),
        (
            j!({"rocket": table1(), "vary": vary, "observed": [{"figure": "apogee_m", "value": 76, "sd": 0}]}),
            "observed.1.sd",
            "> 0",
        ),
        (
            j!({"rocket": table1(), "vary": vary}),
            "observed",
            "nothing to fit to",
        ),
        (
            j!({"rocket": table1(), "vary": vary, "thrust": bad_record}),
            "thrust.records.1.text",
            "b.csv:3",
        ),
        (
            j!({"rocket": table1(), "vary": vary, "thrust": {"records": []}}),
            "thrust.records",
            "1 to 32",
        ),
        (
            j!({"rocket": table1(), "vary": vary, "thrust": {"stage": 1}}),
            "thrust.records",
            "required",
        ),
        (
            j!({"rocket": table1(), "vary": vary, "thrust": {"stage": 3, "records": []}}),
            "thrust.stage",
            "1 to 2",
        ),
        (
            j!({"rocket": table1(), "vary": vary, "thrust": {"compare": "shape", "records": []}}),
            "thrust.compare",
            "metrics",
        ),
        (
            j!({"rocket": table1(), "vary": vary, "thrust": {"compare": "metrics", "thrust_sd_n": 1, "records": []}}),
            "thrust.thrust_sd_n",
            "curve",
        ),
        (
            j!({"rocket": table1(), "vary": vary, "thrust": {"processing": {"baseline": "cubic"}, "records": []}}),
            "thrust.processing.baseline",
            "linear",
        ),
        (
            j!({"rocket": table1(), "vary": vary, "observed": obs, "model": "x"}),
            "model",
            "refined",
        ),
        (
            j!({"rocket": table1(), "vary": vary, "observed": obs, "integrator": "rk4"}),
            "integrator",
            "dopri5",
        ),
        (
            j!({"rocket": table1(), "vary": vary, "observed": obs, "bootstrap": 5000}),
            "bootstrap",
            "0 to 1000",
        ),
        (
            j!({"rocket": table1(), "vary": vary, "observed": obs, "max_iterations": 0}),
            "max_iterations",
            "1 to 200",
        ),
        (
            j!({"rocket": table1(), "vary": vary, "observed": obs, "weights": 1}),
            "weights",
            "unknown key",
        ),
        (j!({"vary": vary, "observed": obs}), "rocket", "required"),
    ];
    for (body, field, words) in cases {
        let (status, v) = post(&app, "/api/fit", &body).await;
        let (f, message) = error_of(status, &v, StatusCode::UNPROCESSABLE_ENTITY);
        assert_eq!(f.as_deref(), Some(field), "{v}");
        assert!(message.contains(words), "{field}: {message}");
    }
}

/// A record whose stand is shaken before the release (10 N over 10 ms, 40 ms before a
/// 100 N, 0.3 s pulse): read above 5 N its burn starts at the shaking; with
/// `start_threshold_n` 30 it starts at the pulse, and lasts the pulse's 0.3 s (within two
/// 0.1 ms samples: the interpolated crossings at both ends).
#[tokio::test]
async fn thrust_start_threshold_skips_a_shake_before_the_release() {
    let app = app();
    let mut text = String::from("time_s,thrust_n\n");
    for i in 0..15_000 {
        let t = -1.0 + f64::from(i) * 1e-4;
        let f = if (-0.05..-0.04).contains(&t) {
            10.0
        } else if (0.0..0.3).contains(&t) {
            100.0
        } else {
            0.0
        };
        text.push_str(&format!("{t},{f}\n"));
    }
    let burn = |start: Option<f64>| {
        let mut body =
            j!({"rocket": table1(), "measured": [{"name": "shaken.csv", "text": text.clone()}]});
        if let Some(s) = start {
            body["start_threshold_n"] = j!(s);
        }
        body
    };
    let (status, low) = post(&app, "/api/thrust", &burn(None)).await;
    assert_eq!(status, StatusCode::OK, "{low}");
    let (status, high) = post(&app, "/api/thrust", &burn(Some(30.0))).await;
    assert_eq!(status, StatusCode::OK, "{high}");
    let b = |v: &Value| v["measured"][0]["burn_time_s"].as_f64().unwrap();
    assert!((b(&low) - 0.35).abs() < 2e-4, "{}", b(&low));
    assert!((b(&high) - 0.3).abs() < 2e-4, "{}", b(&high));
}
