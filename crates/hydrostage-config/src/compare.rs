//! The model comparison of `hydrostage compare` and the web page: one rocket flown with the
//! paper's model (Euler and converged) and the refined model, and what each mend of the
//! refined model is worth. Pure computation; the front ends print it.

use hydrostage::Mends;
use hydrostage::{
    simulate_summary, FlightSummary, IntegratorKind, ModelKind, SimulationError, SimulationSettings,
};
use serde::Serialize;

use crate::{paper, LoadedRocket};

/// One model's figures.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// What was flown.
    pub name: String,
    /// `chang-weng` or `refined`.
    pub model: &'static str,
    /// `euler` or `dopri5`.
    pub integrator: &'static str,
    /// m.
    pub apogee_m: f64,
    /// s.
    pub apogee_time_s: f64,
    /// m/s.
    pub max_velocity_m_s: f64,
    /// s, if the stages separated.
    pub separation_time_s: Option<f64>,
    /// m, if the stages separated.
    pub separation_height_m: Option<f64>,
    /// Against the paper's 80.35 m, % (the Table 1 rocket only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gap_to_paper_percent: Option<f64>,
    /// Against the measured 76.67 m, % (the Table 1 rocket only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gap_to_measured_percent: Option<f64>,
    /// Integrator steps over all branches.
    pub steps: u64,
    /// Warnings, by kind.
    pub warnings: Vec<String>,
}

/// The refined model with one mend turned off.
#[derive(Debug, Clone, Serialize)]
pub struct MendRow {
    /// The mend (`[simulation.mends]` key).
    pub mend: &'static str,
    /// The apogee with this mend alone off, m.
    pub apogee_m: f64,
    /// Minus the refined model's apogee, m.
    pub change_m: f64,
}

/// The whole comparison.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// The rocket's name.
    pub rocket: String,
    /// Paper model (Euler), paper model (dopri5), refined model (dopri5).
    pub models: Vec<Row>,
    /// One row per mend of the refined model.
    pub mends: Vec<MendRow>,
    /// For the Table 1 rocket: the measured height, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub measured_apogee_m: Option<f64>,
    /// For the Table 1 rocket: the paper's prediction, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub paper_apogee_m: Option<f64>,
}

fn row(name: &str, s: &FlightSummary, settings: &SimulationSettings, table1: bool) -> Row {
    let gap = |reference: f64| table1.then(|| (s.apogee_m - reference) / reference * 100.0);
    Row {
        name: name.to_string(),
        model: settings.model.as_str(),
        integrator: settings.integrator.as_str(),
        apogee_m: s.apogee_m,
        apogee_time_s: s.apogee_time_s,
        max_velocity_m_s: s.max_velocity_m_s,
        separation_time_s: s.separation().map(|x| x.time_s),
        separation_height_m: s.separation().map(|x| x.height_m),
        gap_to_paper_percent: gap(paper::PAPER_APOGEE_M),
        gap_to_measured_percent: gap(paper::MEASURED_APOGEE_M),
        steps: s.stats.steps,
        warnings: s.warnings.iter().map(|w| format!("{:?}", w.kind)).collect(),
    }
}

/// How many flights [`compare`] makes: three models and one per mend.
pub const FLIGHTS: usize = 3 + Mends::NAMES.len();

/// Flies the comparison. The file's settings give the Euler step and the tolerances; its
/// model and integrator are replaced by each row's.
///
/// # Errors
/// A flight fails (settings that fail validation, for instance).
pub fn compare(loaded: &LoadedRocket) -> Result<Comparison, SimulationError> {
    let (rocket, env) = (&loaded.rocket, &loaded.environment);
    let table1 = paper::is_table1(rocket, env);
    let base = loaded.settings;
    let variants = [
        (
            format!("paper model, Euler (dt = {} s)", base.dt),
            SimulationSettings {
                model: ModelKind::ChangWeng,
                integrator: IntegratorKind::Euler,
                ..base
            },
        ),
        (
            "paper model, converged (dopri5)".to_string(),
            SimulationSettings {
                model: ModelKind::ChangWeng,
                integrator: IntegratorKind::Dopri5,
                ..base
            },
        ),
        (
            "refined model (dopri5)".to_string(),
            SimulationSettings {
                model: ModelKind::Refined,
                integrator: IntegratorKind::Dopri5,
                mends: Mends::ALL_ON,
                ..base
            },
        ),
    ];
    let mut models = Vec::new();
    for (name, settings) in &variants {
        let s = simulate_summary(rocket, env, settings)?;
        models.push(row(name, &s, settings, table1));
    }
    let refined = variants[2].1;
    let refined_apogee = models[2].apogee_m;
    let mut mends = Vec::new();
    for name in Mends::NAMES {
        let mut settings = refined;
        if let Some(switch) = settings.mends.get_mut(name) {
            *switch = false;
        }
        let s = simulate_summary(rocket, env, &settings)?;
        mends.push(MendRow {
            mend: name,
            apogee_m: s.apogee_m,
            change_m: s.apogee_m - refined_apogee,
        });
    }
    Ok(Comparison {
        rocket: rocket.name().to_string(),
        models,
        mends,
        measured_apogee_m: table1.then_some(paper::MEASURED_APOGEE_M),
        paper_apogee_m: table1.then_some(paper::PAPER_APOGEE_M),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_follow_the_settings_they_fly() {
        let c = compare(&crate::builtin_table1()).unwrap();
        assert_eq!(c.models.len(), 3);
        assert_eq!(c.mends.len(), Mends::NAMES.len());
        assert_eq!(c.models[0].name, "paper model, Euler (dt = 0.0005 s)");
        let kinds: Vec<_> = c.models.iter().map(|r| (r.model, r.integrator)).collect();
        assert_eq!(
            kinds,
            [
                ("chang-weng", "euler"),
                ("chang-weng", "dopri5"),
                ("refined", "dopri5")
            ]
        );
        // The first row is the same flight as `simulate` of the file (Euler, dt = 0.5 ms).
        let loaded = crate::builtin_table1();
        let s = simulate_summary(&loaded.rocket, &loaded.environment, &loaded.settings).unwrap();
        assert_eq!(c.models[0].apogee_m, s.apogee_m);
        for m in &c.mends {
            assert_eq!(m.change_m, m.apogee_m - c.models[2].apogee_m);
        }
        assert_eq!(c.measured_apogee_m, Some(paper::MEASURED_APOGEE_M));
    }
}
