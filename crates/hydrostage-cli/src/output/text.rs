//! The summary for people.

use std::fmt::Write;

use hydrostage::{FlightSummary, IntegratorKind, Rocket, SimulationSettings};

use crate::paper::Comparison;

/// The readable summary of a flight: figures, separation, warnings, each branch's events,
/// and for the paper's case the comparison with Table 1.
pub fn summary(
    s: &FlightSummary,
    rocket: &Rocket,
    settings: &SimulationSettings,
    paper: Option<&Comparison>,
) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "{}", s.rocket);
    let _ = writeln!(
        o,
        "model {}, integrator {}, {}, {} stage(s)",
        settings.model.as_str(),
        settings.integrator.as_str(),
        integration(settings),
        rocket.stages().len()
    );
    let _ = writeln!(o);
    let row = |o: &mut String, label: &str, value: String| {
        let _ = writeln!(o, "  {label:<18} {value}");
    };
    row(
        &mut o,
        "apogee",
        format!("{:.2} m at t = {:.3} s", s.apogee_m, s.apogee_time_s),
    );
    row(
        &mut o,
        "max velocity",
        format!("{:.2} m/s", s.max_velocity_m_s),
    );
    row(
        &mut o,
        "max acceleration",
        format!("{:.1} m/s²", s.max_acceleration_m_s2),
    );
    match &s.burnout {
        Some(b) => row(
            &mut o,
            "burnout",
            format!(
                "t = {:.4} s at {:.2} m, {:.2} m/s",
                b.time_s, b.height_m, b.velocity_m_s
            ),
        ),
        None => row(&mut o, "burnout", "none".into()),
    }
    if s.separations.is_empty() && rocket.stages().len() > 1 {
        row(&mut o, "separation", "none".into());
    }
    for sep in &s.separations {
        let dp = rocket
            .valves()
            .get(sep.lower_stage - 1)
            .map_or(f64::NAN, |v| v.pressure_difference());
        row(
            &mut o,
            &format!("separation {}|{}", sep.lower_stage, sep.lower_stage + 1),
            format!(
                "t = {:.4} s at {:.2} m, {:.2} m/s; pressures {:.0} Pa below, {:.0} Pa above \
                 (difference {:.0} Pa, DP {:.0} Pa)",
                sep.time_s,
                sep.height_m,
                sep.velocity_m_s,
                sep.lower_pressure_pa,
                sep.upper_pressure_pa,
                sep.upper_pressure_pa - sep.lower_pressure_pa,
                dp
            ),
        );
    }
    row(&mut o, "flight time", format!("{:.3} s", s.flight_time_s));
    for b in s.branches.iter().skip(1) {
        row(
            &mut o,
            &b.name,
            format!(
                "apogee {:.2} m at t = {:.3} s, {} at t = {:.3} s",
                b.apogee_m,
                b.apogee_time_s,
                if b.landed { "lands" } else { "stops" },
                b.end_time_s
            ),
        );
    }
    row(
        &mut o,
        "solver",
        format!(
            "{} steps ({} rejected), {} evaluations",
            s.stats.steps, s.stats.rejected_steps, s.stats.evaluations
        ),
    );
    let _ = writeln!(o);
    if s.warnings.is_empty() {
        let _ = writeln!(o, "warnings: none");
    } else {
        for w in &s.warnings {
            let _ = writeln!(o, "warning [{:?}]: {}", w.kind, w.message);
        }
    }
    for b in &s.branches {
        let _ = writeln!(o);
        let _ = writeln!(o, "events of branch {}", b.name);
        let _ = writeln!(
            o,
            "  {:<14} {:>5} {:>9} {:>11} {:>14}",
            "event", "stage", "t (s)", "height (m)", "velocity (m/s)"
        );
        for e in &b.events {
            let stage = e.stage.map_or(String::new(), |s| s.to_string());
            let _ = writeln!(
                o,
                "  {:<14} {:>5} {:>9.4} {:>11.3} {:>14.3}",
                e.kind.as_str(),
                stage,
                e.time_s,
                e.height_m,
                e.velocity_m_s
            );
        }
    }
    if let Some(c) = paper {
        let _ = writeln!(o);
        o.push_str(&comparison(c));
    }
    o
}

/// How the flight was integrated, in a few words: the step or the tolerances.
pub fn integration(settings: &SimulationSettings) -> String {
    match settings.integrator {
        IntegratorKind::Euler => format!("dt = {} s", settings.dt),
        IntegratorKind::Dopri5 => {
            let (rtol, atol) = settings.tolerances();
            format!("rtol = {rtol:e}, atol = {atol:e}")
        }
    }
}

/// The Table 1 comparison.
pub fn comparison(c: &Comparison) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "Chang & Weng, Table 1: maximum height of the second stage"
    );
    let _ = writeln!(
        o,
        "  {:<24} {:>12} {:>18} {:>26}",
        "", "height (m)", "vs paper (%)", "abs. error vs measured (%)"
    );
    let _ = writeln!(
        o,
        "  {:<24} {:>12} {:>18} {:>26}",
        "experiment (measured)",
        format!("{:.2} ± {:.2}", c.measured_apogee_m, c.measured_spread_m),
        "",
        ""
    );
    let _ = writeln!(
        o,
        "  {:<24} {:>12.2} {:>18} {:>26}",
        "paper (theory)",
        c.paper_apogee_m,
        "",
        format!(
            "{:.2} - {:.2}",
            c.paper_error_percent[0], c.paper_error_percent[1]
        )
    );
    let _ = writeln!(
        o,
        "  {:<24} {:>12.2} {:>18} {:>26}",
        "hydrostage",
        c.hydrostage_apogee_m,
        format!("{:+.2}", c.gap_to_paper_percent),
        format!(
            "{:.2} - {:.2}",
            c.hydrostage_error_percent[0], c.hydrostage_error_percent[1]
        )
    );
    o
}
