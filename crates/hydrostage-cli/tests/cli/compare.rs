//! `hydrostage compare`: the models side by side, and each mend of the refined model.

use crate::support::{examples, json, run};

#[test]
fn compare_flies_three_models_and_every_mend() {
    let v = json(&["compare", "--format", "json"]);
    let models = v["models"].as_array().unwrap();
    assert_eq!(models.len(), 3);
    let pairs: Vec<(&str, &str)> = models
        .iter()
        .map(|m| {
            (
                m["model"].as_str().unwrap(),
                m["integrator"].as_str().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        pairs,
        [
            ("chang-weng", "euler"),
            ("chang-weng", "dopri5"),
            ("refined", "dopri5")
        ]
    );
    // Each row is the same flight as `simulate` with that model and integrator.
    for (m, (model, integrator)) in models.iter().zip(&pairs) {
        let s = json(&[
            "simulate",
            "--format",
            "json",
            "--model",
            model,
            "--integrator",
            integrator,
        ]);
        assert_eq!(m["apogee_m"], s["apogee_m"], "{model} {integrator}");
        assert!(m["gap_to_paper_percent"].is_number());
    }
    let mends = v["mends"].as_array().unwrap();
    let names: Vec<&str> = mends.iter().map(|m| m["mend"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        [
            "no_jet_pressure_thrust",
            "unsteady_outflow",
            "discharge_coefficient",
            "polytropic_gas",
            "compressible_air_phase",
            "air_mass",
            "exact_separation"
        ]
    );
    for m in mends {
        let change = m["apogee_m"].as_f64().unwrap() - models[2]["apogee_m"].as_f64().unwrap();
        assert!((m["change_m"].as_f64().unwrap() - change).abs() < 1e-9);
    }
    assert_eq!(v["measured_apogee_m"], 76.67);
    let r = run(&["compare"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    for needle in [
        "measured (Table 1)",
        "refined model (dopri5)",
        "compressible_air_phase",
    ] {
        assert!(r.stdout.contains(needle), "no {needle:?} in\n{}", r.stdout);
    }
    // Another rocket: no Table 1 rows or gaps.
    let single = examples().join("single-stage.toml");
    let v = json(&["compare", single.to_str().unwrap(), "--format", "json"]);
    assert!(v.get("measured_apogee_m").is_none());
    assert!(v["models"][0].get("gap_to_paper_percent").is_none());
}
