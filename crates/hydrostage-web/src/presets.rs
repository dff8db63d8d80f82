//! `GET /api/presets`: rockets to start from. The example files (embedded), and the rockets
//! of the paper's parameter studies (Figs. 3-10: the Table 1 rocket with the launch
//! pressure, the water and the check valve's DP changed, as `hydrostage paper figures`
//! flies them).

use std::sync::LazyLock;

use axum::response::{IntoResponse, Response};
use serde::Serialize;
use serde_json::{json, Value};

use crate::flight::json_response;

/// A suggested sweep for a preset (the paper's Figs. 3-4 sweep the DP).
#[derive(Debug, Clone, Serialize)]
pub struct SuggestedSweep {
    /// Parameter path.
    pub path: &'static str,
    /// From, with its unit.
    pub from: String,
    /// To, with its unit.
    pub to: String,
    /// Points.
    pub points: usize,
}

/// One preset.
#[derive(Debug, Clone, Serialize)]
pub struct Preset {
    /// Stable id (`table1`, `fig5-p6`).
    pub id: String,
    /// For the picker's groups.
    pub group: &'static str,
    /// What it is.
    pub title: String,
    /// The rocket in the rocket file's schema (what `/api/simulate` takes).
    pub rocket: Value,
    /// The same as a rocket file.
    pub toml: String,
    /// A sweep worth trying on it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SuggestedSweep>,
}

const EXAMPLES: [(&str, &str, &str); 6] = [
    (
        "table1",
        "The paper's validation case (Table 1)",
        hydrostage_config::TABLE1_TOML,
    ),
    (
        "table1-refined",
        "Table 1 under the refined model",
        include_str!("../../../examples/chang-weng-table1-refined.toml"),
    ),
    (
        "single-stage",
        "A single-stage 2 L soda bottle",
        include_str!("../../../examples/single-stage.toml"),
    ),
    (
        "three-stage",
        "A three-stage stack",
        include_str!("../../../examples/three-stage.toml"),
    ),
    (
        "single-stage-tube-parachute",
        "A 2 L bottle on a launch tube, with a parachute",
        include_str!("../../../examples/single-stage-tube-parachute.toml"),
    ),
    (
        "table1-tube",
        "Table 1 on a launch tube, with parachutes",
        include_str!("../../../examples/chang-weng-table1-tube.toml"),
    ),
];

/// The paper's figure cases: (id, title, pressure in atm, Ψw1 in L, Ψw2 in L, DP sweep?).
/// Figs. 5-10 fly at Table 1's DP of 3.75 atm (the paper does not state theirs).
const FIGURE_CASES: [(&str, &str, f64, f64, f64, bool); 7] = [
    (
        "fig3-p6",
        "Figs. 3 and 5-7: P = 6 atm, 0.8 L + 0.1 L",
        6.0,
        0.8,
        0.1,
        true,
    ),
    (
        "fig3-p7",
        "Figs. 3 and 5-7: P = 7 atm, 0.8 L + 0.1 L",
        7.0,
        0.8,
        0.1,
        true,
    ),
    (
        "fig3-p8",
        "Figs. 3, 4 and 5-10: P = 8 atm, 0.8 L + 0.1 L",
        8.0,
        0.8,
        0.1,
        true,
    ),
    (
        "fig4-w04",
        "Fig. 4: P = 8 atm, 0.4 L + 0.1 L",
        8.0,
        0.4,
        0.1,
        true,
    ),
    (
        "fig4-w06",
        "Fig. 4: P = 8 atm, 0.6 L + 0.1 L",
        8.0,
        0.6,
        0.1,
        true,
    ),
    (
        "fig8-w05",
        "Figs. 8-10: P = 8 atm, 0.5 L + 0.4 L",
        8.0,
        0.5,
        0.4,
        false,
    ),
    (
        "fig8-w065",
        "Figs. 8-10: P = 8 atm, 0.65 L + 0.25 L",
        8.0,
        0.65,
        0.25,
        false,
    ),
];

fn table(text: &str) -> Option<Value> {
    let t: toml::Table = toml::from_str(text).ok()?;
    serde_json::to_value(t).ok()
}

fn figure_case(p_atm: f64, w1: f64, w2: f64, title: &str) -> Option<Value> {
    let mut v = table(hydrostage_config::TABLE1_TOML)?;
    v["name"] = json!(format!("Chang & Weng, {title}"));
    let stages = v.get_mut("stage")?.as_array_mut()?;
    for (stage, water) in stages.iter_mut().zip([w1, w2]) {
        stage["pressure"] = json!(format!("{p_atm} atm"));
        stage["water_volume"] = json!(format!("{} mL", (water * 1000.0).round()));
    }
    v["check_valve"]["pressure_difference"] = json!("3.75 atm");
    Some(v)
}

fn build() -> Vec<Preset> {
    let mut out = Vec::new();
    for (id, title, text) in EXAMPLES {
        // The examples are valid rocket files (the crate's tests check every one).
        if let Some(rocket) = table(text) {
            out.push(Preset {
                id: id.to_owned(),
                group: "Examples",
                title: title.to_owned(),
                rocket,
                toml: text.to_owned(),
                sweep: None,
            });
        }
    }
    for (id, title, p, w1, w2, dp_sweep) in FIGURE_CASES {
        let Some(rocket) = figure_case(p, w1, w2, title) else {
            continue;
        };
        let toml = toml::Table::try_from(&rocket)
            .ok()
            .and_then(|t| toml::to_string(&t).ok())
            .unwrap_or_default();
        out.push(Preset {
            id: id.to_owned(),
            group: "The paper's figures",
            title: title.to_owned(),
            rocket,
            toml,
            // DP from 0 to P - 1 atm, beyond which the valve never lets go (0.1 atm apart).
            sweep: dp_sweep.then(|| SuggestedSweep {
                path: "check_valve.pressure_difference",
                from: "0 atm".to_owned(),
                to: format!("{} atm", p - 1.0),
                points: ((p - 1.0) * 10.0).round() as usize + 1,
            }),
        });
    }
    out
}

/// Every preset, built once.
pub fn all() -> &'static [Preset] {
    static PRESETS: LazyLock<Vec<Preset>> = LazyLock::new(build);
    &PRESETS
}

/// `GET /api/presets`: `{"presets": [{id, group, title, rocket, toml, sweep?}]}`.
pub async fn presets() -> Response {
    static BODY: LazyLock<Vec<u8>> =
        LazyLock::new(|| serde_json::to_vec(&json!({ "presets": all() })).unwrap_or_default());
    json_response(BODY.clone()).into_response()
}
