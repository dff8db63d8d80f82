//! The summary for people.

use std::fmt::Write;

use hydrostage::{EventKind, FlightSummary, IntegratorKind, Rocket, SimulationSettings};

use crate::paper::Comparison;

/// The readable summary of a flight: figures (the maximum acceleration over 1 ms first,
/// the launch tube's exit, each branch's landing speed), separation, warnings, each
/// branch's events, and for the paper's case the comparison with Table 1.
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
    row(&mut o, "max acceleration", acceleration(s));
    let tube_exit = s.branches.first().and_then(|b| {
        b.events
            .iter()
            .find(|e| e.kind == EventKind::LaunchTubeExit)
    });
    if let Some(e) = tube_exit {
        let pressure = e
            .pressure_pa
            .map_or(String::new(), |p| format!("; pressure {p:.0} Pa"));
        row(
            &mut o,
            "launch tube exit",
            format!(
                "t = {:.4} s at {:.3} m, {:.2} m/s{pressure}",
                e.time_s, e.height_m, e.velocity_m_s
            ),
        );
    }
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
    if let Some(v) = s.branches.first().and_then(|b| b.landing_speed_m_s) {
        row(&mut o, "landing speed", format!("{v:.2} m/s"));
    }
    for b in s.branches.iter().skip(1) {
        let end = match b.landing_speed_m_s {
            Some(v) => format!("lands at t = {:.3} s at {v:.2} m/s", b.end_time_s),
            None if b.landed => format!("lands at t = {:.3} s", b.end_time_s),
            None => format!("stops at t = {:.3} s", b.end_time_s),
        };
        row(
            &mut o,
            &b.name,
            format!(
                "apogee {:.2} m at t = {:.3} s, {end}",
                b.apogee_m, b.apogee_time_s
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
            "  {:<17} {:>5} {:>9} {:>11} {:>14}",
            "event", "stage", "t (s)", "height (m)", "velocity (m/s)"
        );
        for e in &b.events {
            let stage = e.stage.map_or(String::new(), |s| s.to_string());
            let _ = writeln!(
                o,
                "  {:<17} {:>5} {:>9.4} {:>11.3} {:>14.3}",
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

/// The largest acceleration: the mean over 1 ms (what an accelerometer reads), with the
/// instantaneous peak after it where the two differ as printed.
fn acceleration(s: &FlightSummary) -> String {
    let over_1ms = format!("{:.1} m/s²", s.max_acceleration_1ms_m_s2);
    let peak = format!("{:.1} m/s²", s.max_acceleration_m_s2);
    if over_1ms == peak {
        peak
    } else {
        format!("{over_1ms} over 1 ms (instantaneous peak {peak})")
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use hydrostage::{Environment, Event};

    /// The Table 1 flight's summary and rocket.
    fn table1() -> (FlightSummary, Rocket, SimulationSettings) {
        let rocket = Rocket::chang_weng_table1();
        let settings = SimulationSettings::default();
        let s = hydrostage::simulate_summary(&rocket, &Environment::default(), &settings).unwrap();
        (s, rocket, settings)
    }

    fn event(kind: EventKind, stage: Option<usize>, time_s: f64) -> Event {
        Event {
            kind,
            stage,
            time_s,
            height_m: 12.5,
            velocity_m_s: -3.25,
            x_m: 0.0,
            y_m: 0.0,
            speed_m_s: 3.25,
            pressure_pa: None,
        }
    }

    #[test]
    fn the_1ms_acceleration_leads_where_it_differs_from_the_peak() {
        let (mut s, rocket, settings) = table1();
        s.max_acceleration_m_s2 = 1430.04;
        s.max_acceleration_1ms_m_s2 = 212.03;
        let text = summary(&s, &rocket, &settings, None);
        assert!(
            text.contains(
                "  max acceleration   212.0 m/s² over 1 ms (instantaneous peak 1430.0 m/s²)\n"
            ),
            "{text}"
        );
        s.max_acceleration_1ms_m_s2 = 1430.01;
        let text = summary(&s, &rocket, &settings, None);
        assert!(
            text.contains("  max acceleration   1430.0 m/s²\n"),
            "{text}"
        );
    }

    #[test]
    fn landing_speeds_tube_exit_and_parachute_events_are_shown() {
        let (mut s, rocket, settings) = table1();
        s.branches[0].landing_speed_m_s = Some(4.567);
        s.branches[1].landing_speed_m_s = Some(5.2);
        let mut exit = event(EventKind::LaunchTubeExit, None, 0.0312);
        exit.height_m = 0.3;
        exit.velocity_m_s = 9.876;
        exit.pressure_pa = Some(612_345.4);
        s.branches[0].events.insert(1, exit);
        s.branches[0]
            .events
            .push(event(EventKind::ParachuteDeployed, Some(2), 4.0));
        s.branches[0]
            .events
            .push(event(EventKind::ParachuteOpen, Some(2), 4.2));
        let text = summary(&s, &rocket, &settings, None);
        for line in [
            "  launch tube exit   t = 0.0312 s at 0.300 m, 9.88 m/s; pressure 612345 Pa\n",
            "  landing speed      4.57 m/s\n",
            ", lands at t = ",
            " at 5.20 m/s\n",
            "  event             stage     t (s)  height (m) velocity (m/s)\n",
            "  LaunchTubeExit             0.0312       0.300          9.876\n",
            "  ParachuteDeployed     2    4.0000      12.500         -3.250\n",
            "  ParachuteOpen         2    4.2000      12.500         -3.250\n",
        ] {
            assert!(text.contains(line), "`{line}` not in:\n{text}");
        }
        // No tube, no landing: neither row.
        s.branches[0].events.remove(1);
        s.branches[0].landing_speed_m_s = None;
        let text = summary(&s, &rocket, &settings, None);
        assert!(!text.contains("launch tube exit") && !text.contains("landing speed"));
    }
}
