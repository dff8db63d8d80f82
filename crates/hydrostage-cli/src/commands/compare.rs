//! `hydrostage compare [ROCKET.toml]`: the paper's model beside the refined one, and what
//! each mend of the refined model is worth.

use std::fmt::Write as _;
use std::io::Write;
use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use hydrostage::flight::settings::Mends;
use hydrostage::{simulate_summary, FlightSummary, IntegratorKind, ModelKind, SimulationSettings};
use serde::Serialize;

use super::{load_or_builtin, Format};
use crate::output::text::integration;
use crate::paper;

/// Compare the models on one rocket.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Rocket file (TOML); without one, the paper's Table 1 rocket.
    pub rocket: Option<PathBuf>,
    /// How to print the comparison.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

/// One model's figures.
#[derive(Debug, Serialize)]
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
#[derive(Debug, Serialize)]
pub struct MendRow {
    /// The mend (`[simulation.mends]` key).
    pub mend: &'static str,
    /// The apogee with this mend alone off, m.
    pub apogee_m: f64,
    /// Minus the refined model's apogee, m.
    pub change_m: f64,
}

/// The whole comparison.
#[derive(Debug, Serialize)]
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

/// Flies the comparison. The file's settings give the Euler step and the tolerances; its
/// model and integrator are replaced by each row's.
///
/// # Errors
/// A bad rocket file or a failed flight.
pub fn compare(loaded: &crate::rocket_file::LoadedRocket) -> Result<Comparison> {
    let (rocket, env) = (&loaded.rocket, &loaded.environment);
    let table1 = paper::is_table1(rocket, env);
    let base = loaded.settings;
    let variants = [
        (
            format!("paper model, Euler ({})", integration(&base)),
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

/// The comparison as text.
pub fn render(c: &Comparison) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "{}", c.rocket);
    let _ = writeln!(o);
    let dash = |v: Option<f64>, digits: usize| {
        v.map_or_else(|| "-".to_string(), |x| format!("{x:.digits$}"))
    };
    let _ = writeln!(
        o,
        "  {:<38} {:>10} {:>9} {:>10} {:>9} {:>9} {:>9} {:>10}",
        "", "apogee", "at", "max vel.", "sep. at", "sep. h", "vs paper", "vs meas."
    );
    let _ = writeln!(
        o,
        "  {:<38} {:>10} {:>9} {:>10} {:>9} {:>9} {:>9} {:>10}",
        "", "(m)", "(s)", "(m/s)", "(s)", "(m)", "(%)", "(%)"
    );
    if let (Some(m), Some(p)) = (c.measured_apogee_m, c.paper_apogee_m) {
        let _ = writeln!(
            o,
            "  {:<38} {:>10}",
            "measured (Table 1)",
            format!("{m:.2}±{:.2}", paper::MEASURED_SPREAD_M)
        );
        let _ = writeln!(
            o,
            "  {:<38} {:>10.2} {:>9} {:>10} {:>9} {:>9} {:>9} {:>+10.2}",
            "the paper's prediction (Table 1)",
            p,
            "",
            "",
            "",
            "",
            "",
            (p - m) / m * 100.0
        );
    }
    for r in &c.models {
        let _ = writeln!(
            o,
            "  {:<38} {:>10.3} {:>9.3} {:>10.2} {:>9} {:>9} {:>9} {:>10}",
            r.name,
            r.apogee_m,
            r.apogee_time_s,
            r.max_velocity_m_s,
            dash(r.separation_time_s, 4),
            dash(r.separation_height_m, 3),
            r.gap_to_paper_percent
                .map_or_else(String::new, |g| format!("{g:+.2}")),
            r.gap_to_measured_percent
                .map_or_else(String::new, |g| format!("{g:+.2}")),
        );
        if !r.warnings.is_empty() {
            let _ = writeln!(o, "  {:<38} warnings: {}", "", r.warnings.join(", "));
        }
    }
    let _ = writeln!(o);
    let _ = writeln!(
        o,
        "  the refined model with one mend off      apogee (m)   change (m)"
    );
    for m in &c.mends {
        let _ = writeln!(
            o,
            "  {:<38} {:>12.3} {:>+12.3}",
            m.mend, m.apogee_m, m.change_m
        );
    }
    o
}

/// Runs the command.
///
/// # Errors
/// A bad rocket file or a failed flight.
pub fn run(args: &CompareArgs, stdout: &mut dyn Write) -> Result<()> {
    let loaded = load_or_builtin(args.rocket.as_ref())?;
    let c = compare(&loaded)?;
    match args.format {
        Format::Text => write!(stdout, "{}", render(&c))?,
        Format::Json => {
            serde_json::to_writer_pretty(&mut *stdout, &c)?;
            writeln!(stdout)?;
        }
    }
    Ok(())
}
