//! How far the default-tolerance apogee is from the converged one, over 135 rockets around
//! Table 1: what the default tolerances of `SimulationSettings` were chosen from.
//!
//! ```text
//! cargo run --release -p hydrostage --example tolerance_scan -- chang-weng 1e-6 5e-6 1e-5
//! cargo run --release -p hydrostage --example tolerance_scan -- refined 1e-6 2e-6 3e-6
//! ```
//!
//! The rockets: Table 1 with both pressures at 0.6, 1 and 1.3 times its own, the first
//! stage's water at 400, 600 and 800 mL, its nozzle at 0.7, 1 and 1.5 times its area, and
//! five pairs of the valve's DP and the second stage's water (50 to 300 mL, DP from 1 Pa to
//! twice Table 1's), some of which do not separate. Each flies with dopri5 at rtol = atol =
//! each tolerance given and at 1e-12 (the reference); printed: the worst apogee error, the
//! worst error as a multiple of the tolerance times the apogee, the mean error and the mean
//! evaluations.

use hydrostage::studies::{ParamPath, Scenario};
use hydrostage::{IntegratorKind, ModelKind, SimulationSettings};

fn rockets(model: ModelKind) -> Result<Vec<Scenario>, Box<dyn std::error::Error>> {
    let base = Scenario::table1();
    let p = ParamPath::parse;
    let pressure = base.get(&p("stage.1.pressure")?)?;
    let nozzle = base.get(&p("stage.1.nozzle_area")?)?;
    let dp = base.get(&p("check_valve.pressure_difference")?)?;
    let mut out = Vec::new();
    for pressure_factor in [0.6, 1.0, 1.3] {
        for water_1 in [0.0004, 0.0006, 0.0008] {
            for nozzle_factor in [0.7, 1.0, 1.5] {
                for (dp_factor, water_2) in [
                    (0.0, 0.00012),
                    (1.0, 0.0002),
                    (2.0, 0.0003),
                    (0.6, 0.00005),
                    (1.6, 0.00015),
                ] {
                    let s = base.with_all(&[
                        (p("stage.*.pressure")?, pressure * pressure_factor),
                        (p("stage.1.water_volume")?, water_1),
                        (p("stage.1.nozzle_area")?, nozzle * nozzle_factor),
                        (p("check_valve.pressure_difference")?, dp * dp_factor + 1.0),
                        (p("stage.2.water_volume")?, water_2),
                    ])?;
                    out.push(Scenario {
                        settings: SimulationSettings {
                            model,
                            integrator: IntegratorKind::Dopri5,
                            ..s.settings
                        },
                        ..s
                    });
                }
            }
        }
    }
    Ok(out)
}

fn with_tolerance(s: &Scenario, tol: f64) -> Scenario {
    Scenario {
        settings: SimulationSettings {
            rtol: Some(tol),
            atol: Some(tol),
            ..s.settings
        },
        ..s.clone()
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let model = match args.first().map(String::as_str) {
        Some("refined") => ModelKind::Refined,
        Some("chang-weng") => ModelKind::ChangWeng,
        _ => return Err("usage: tolerance_scan chang-weng|refined TOL...".into()),
    };
    let cases = rockets(model)?;
    let references = cases
        .iter()
        .map(|c| with_tolerance(c, 1e-12).simulate_summary())
        .collect::<Result<Vec<_>, _>>()?;
    println!("{} rockets, model {model:?}", cases.len());
    for tol in &args[1..] {
        let tol: f64 = tol.parse()?;
        let (mut worst, mut worst_multiple, mut evaluations) = (0.0_f64, 0.0_f64, 0_u64);
        let mut total = 0.0_f64;
        let mut worst_case = 0;
        for (i, (c, r)) in cases.iter().zip(&references).enumerate() {
            let s = with_tolerance(c, tol).simulate_summary()?;
            let err = (s.apogee_m - r.apogee_m).abs();
            total += err;
            if err > worst {
                worst = err;
                worst_case = i;
            }
            worst_multiple = worst_multiple.max(err / (tol * r.apogee_m));
            evaluations += s.stats.evaluations;
        }
        println!(
            "tol {tol:e}: worst apogee error {:.3} mm (rocket {worst_case}), worst error / \
             (tol · apogee) {worst_multiple:.2}, mean error {:.3} mm, mean evaluations {:.1}",
            worst * 1e3,
            total * 1e3 / cases.len() as f64,
            evaluations as f64 / cases.len() as f64
        );
    }
    Ok(())
}
