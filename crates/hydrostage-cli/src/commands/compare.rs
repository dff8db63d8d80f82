//! `hydrostage compare [ROCKET.toml]`: the paper's model beside the refined one, and what
//! each mend of the refined model is worth.

use std::fmt::Write as _;
use std::io::Write;
use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
// The computation is shared with the web page; this command prints it.
use hydrostage_config::compare::{compare, Comparison};

use super::{load_or_builtin, Format};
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
