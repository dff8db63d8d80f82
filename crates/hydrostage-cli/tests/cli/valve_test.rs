//! `hydrostage valve-test`: the paper's pressure-difference test of the check valve.

use serde_json::Value;

use crate::support::{json, run};

/// The paper's pressure-difference test on its own numbers: 1800 mL of water in the 2.5 L
/// first stage (the 120 mL of the second play no part), both charged to 90 psi gauge.
#[test]
fn valve_test_reproduces_the_papers_procedure() {
    let base = [
        "valve-test",
        "--bottle-volume",
        "2.5 L",
        "--water",
        "1800 mL",
        "--gauge-pressure",
        "90 psi",
        "--format",
        "json",
    ];
    let with = |extra: &[&str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        json(&a)
    };
    // By hand: P0 = 90 × 6894.757 + 101 325 = 721 853.16 Pa; 500 mL out of 0.7 L of air
    // gives Ψ = 1.2 L, P1 = P0 (7/12)^1.4 = 721 853.16 × 0.470 200 960 = 339 416.05 Pa,
    // DP = 382 437.1 Pa. Tolerance 1e-8 relative (the 9 digits carried by hand).
    let out = with(&["--discharged", "500 mL"]);
    let close = |v: &Value, x: f64| (v.as_f64().unwrap() - x).abs() <= 1e-8 * x;
    assert!(close(&out["charge_pressure_pa"], 721_853.156_385), "{out}");
    assert!(close(&out["air_volume_m3"], 0.0012), "{out}");
    assert!(
        close(
            &out["first_stage_pressure_pa"],
            721_853.156_385 * 0.470_200_960
        ),
        "{out}"
    );
    assert!(
        close(
            &out["pressure_difference_pa"],
            721_853.156_385 * (1.0 - 0.470_200_960)
        ),
        "{out}"
    );
    // The reverse: Table 1's valve, DP = 3.75 atm, lets out 493.8 mL before it opens; fed
    // back, that water gives the same DP (1e-9 relative: powers and their inverses).
    let back = with(&["--pressure-difference", "3.75 atm"]);
    let w = back["discharged_water_m3"].as_f64().unwrap();
    assert!((w - 493.81e-6).abs() < 0.01e-6, "{back}");
    let again = with(&["--discharged", &format!("{w:?}")]);
    assert!(
        close(&again["pressure_difference_pa"], 3.75 * 101_325.0),
        "{again}"
    );
    // Absolute and gauge are the same test when they name the same pressure.
    let abs = json(&[
        "valve-test",
        "--bottle-volume",
        "2.5L",
        "--water",
        "1800mL",
        "--pressure",
        "721853.156385 Pa",
        "--discharged",
        "500mL",
        "--format",
        "json",
    ]);
    assert!(close(
        &abs["pressure_difference_pa"],
        out["pressure_difference_pa"].as_f64().unwrap()
    ));
    let text = run(&[
        "valve-test",
        "--bottle-volume",
        "2.5L",
        "--water",
        "1800mL",
        "--gauge-pressure",
        "90psi",
        "--discharged",
        "500mL",
    ]);
    assert_eq!(text.code, 0);
    assert!(
        text.stdout
            .contains("valve DP = P0 − P1: 382437 Pa = 3.7744 atm"),
        "{}",
        text.stdout
    );
}
