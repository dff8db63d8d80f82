//! The summary for people.

use std::fmt::Write;

use hydrostage::{EventKind, FlightSummary, IntegratorKind, Rocket, SimulationSettings};

use crate::paper::Comparison;

/// The readable summary of a flight: figures (the maximum acceleration over 1 ms first,
/// the launch tube's exit, the speed off the rail when there is one, each branch's landing
/// speed), separation, warnings, each branch's events, and for the paper's case the
/// comparison with Table 1.
///
/// Where each branch landed (east and north of the pad, range and bearing) and each event's
/// x and y are shown only for a flight that leaves the pad's vertical ([`leaves_the_vertical`]):
/// a vertical flight in still air lands every branch on the pad, and those lines and columns
/// would hold nothing but zeros.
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
    if rocket.launcher().rail_length > 0.0 {
        let exit = s
            .branches
            .first()
            .and_then(|b| b.events.iter().find(|e| e.kind == EventKind::RailExit));
        let value = match (exit, s.rail_exit_speed_m_s) {
            (Some(e), Some(speed)) => format!(
                "t = {:.4} s at {:.3} m, {speed:.2} m/s",
                e.time_s, e.height_m
            ),
            (None, Some(speed)) => format!("{speed:.2} m/s"),
            (_, None) => "none: the rocket never left the rail".into(),
        };
        row(&mut o, "rail exit", value);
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
    let off_vertical = leaves_the_vertical(s);
    if off_vertical {
        for b in &s.branches {
            if let (Some(x), Some(y), Some(range), Some(bearing)) =
                (b.landing_x_m, b.landing_y_m, b.range_m, b.bearing_deg)
            {
                row(
                    &mut o,
                    "landing point",
                    format!(
                        "{}: x = {} m east, y = {} m north; range {range:.2} m, bearing \
                         {bearing:.1}°",
                        b.name,
                        fixed(x, 2),
                        fixed(y, 2)
                    ),
                );
            }
        }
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
        let _ = write!(
            o,
            "  {:<17} {:>5} {:>9} {:>11} {:>14}",
            "event", "stage", "t (s)", "height (m)", "velocity (m/s)"
        );
        if off_vertical {
            let _ = write!(o, " {:>10} {:>10}", "x (m)", "y (m)");
        }
        let _ = writeln!(o);
        for e in &b.events {
            let stage = e.stage.map_or(String::new(), |s| s.to_string());
            let _ = write!(
                o,
                "  {:<17} {:>5} {:>9.4} {:>11.3} {:>14.3}",
                e.kind.as_str(),
                stage,
                e.time_s,
                e.height_m,
                e.velocity_m_s
            );
            if off_vertical {
                let _ = write!(o, " {:>10} {:>10}", fixed(e.x_m, 3), fixed(e.y_m, 3));
            }
            let _ = writeln!(o);
        }
    }
    if let Some(c) = paper {
        let _ = writeln!(o);
        o.push_str(&comparison(c));
    }
    o
}

/// Whether any branch left the pad's vertical: an event or a landing point off x = y = 0.
/// A vertical flight in still air never does (no horizontal force acts on it, so its x and
/// y stay exactly 0); a tilted rail or a wind does.
pub fn leaves_the_vertical(s: &FlightSummary) -> bool {
    s.branches.iter().any(|b| {
        b.events.iter().any(|e| e.x_m != 0.0 || e.y_m != 0.0)
            || b.landing_x_m.is_some_and(|x| x != 0.0)
            || b.landing_y_m.is_some_and(|y| y != 0.0)
    })
}

/// `v` with `digits` decimals, with no minus sign on a value that rounds to zero (a
/// landing 1 mm south of the pad's line is `0.00 m`, not `-0.00 m`).
fn fixed(v: f64, digits: usize) -> String {
    let text = format!("{v:.digits$}");
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => text,
    }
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
    use hydrostage::{Environment, Event, Launcher, Warning, WarningKind};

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

    /// Table 1 on a vertical rail 0.5 m long (the flight itself is Table 1's).
    fn on_a_rail(rocket: &Rocket) -> Rocket {
        rocket
            .clone()
            .with_launcher(Launcher {
                rail_length: 0.5,
                ..Launcher::default()
            })
            .unwrap()
    }

    #[test]
    fn the_rail_exit_its_event_and_its_warning_are_shown() {
        let (mut s, rocket, settings) = table1();
        // No rail: no row.
        assert!(!summary(&s, &rocket, &settings, None).contains("rail exit"));
        let railed = on_a_rail(&rocket);
        // A rail the rocket never left.
        let text = summary(&s, &railed, &settings, None);
        assert!(
            text.contains("  rail exit          none: the rocket never left the rail\n"),
            "{text}"
        );
        let mut exit = event(EventKind::RailExit, None, 0.0123);
        exit.height_m = 0.5;
        exit.velocity_m_s = 8.4;
        exit.speed_m_s = 8.456;
        s.branches[0].events.insert(1, exit);
        s.rail_exit_speed_m_s = Some(8.456);
        s.warnings.push(Warning {
            kind: WarningKind::LowRailExitSpeed,
            message: "left the rail at 8.46 m/s".into(),
        });
        let text = summary(&s, &railed, &settings, None);
        for line in [
            "  rail exit          t = 0.0123 s at 0.500 m, 8.46 m/s\n",
            "warning [LowRailExitSpeed]: left the rail at 8.46 m/s\n",
            "  RailExit                   0.0123       0.500          8.400\n",
        ] {
            assert!(text.contains(line), "`{line}` not in:\n{text}");
        }
        assert!(!text.contains("warnings: none"), "{text}");
    }

    #[test]
    fn landing_points_and_event_positions_show_once_a_branch_leaves_the_vertical() {
        let (mut s, rocket, settings) = table1();
        // Straight up in still air: no landing point, no x and y columns.
        assert!(!leaves_the_vertical(&s));
        let text = summary(&s, &rocket, &settings, None);
        assert!(
            !text.contains("landing point") && !text.contains("x (m)"),
            "{text}"
        );
        let main = &mut s.branches[0];
        main.landing_x_m = Some(35.214);
        main.landing_y_m = Some(-0.001);
        main.range_m = Some(35.214);
        main.bearing_deg = Some(90.0016);
        let landing = main.events.last_mut().unwrap();
        assert_eq!(landing.kind, EventKind::Landing);
        landing.x_m = 35.214;
        landing.y_m = -0.001;
        assert!(leaves_the_vertical(&s));
        let text = summary(&s, &rocket, &settings, None);
        for line in [
            "  landing point      main: x = 35.21 m east, y = 0.00 m north; range 35.21 m, \
             bearing 90.0°\n",
            // The spent stage landed on the pad: its landing point is shown too.
            "  landing point      spent-stage-1: x = 0.00 m east, y = 0.00 m north; range \
             0.00 m, bearing 0.0°\n",
            "  event             stage     t (s)  height (m) velocity (m/s)      x (m)      \
             y (m)\n",
            "      -30.678     35.214     -0.001\n",
        ] {
            assert!(text.contains(line), "`{line}` not in:\n{text}");
        }
        // A branch that did not land has no landing point.
        s.branches[1].landing_x_m = None;
        s.branches[1].range_m = None;
        let text = summary(&s, &rocket, &settings, None);
        assert!(!text.contains("spent-stage-1: x ="), "{text}");
    }

    #[test]
    fn fixed_drops_the_sign_of_a_zero() {
        assert_eq!(fixed(-0.001, 2), "0.00");
        assert_eq!(fixed(-0.0, 3), "0.000");
        assert_eq!(fixed(-0.006, 2), "-0.01");
        assert_eq!(fixed(12.345, 1), "12.3");
    }

    /// A 45° launch to the east, in still air: the main body lands east of the pad, on the
    /// launch azimuth.
    #[test]
    fn an_angled_flight_prints_where_each_branch_landed() {
        let rocket = Rocket::chang_weng_table1()
            .with_launcher(Launcher {
                elevation: 45f64.to_radians(),
                azimuth: 90f64.to_radians(),
                ..Launcher::default()
            })
            .unwrap();
        let settings = SimulationSettings::default();
        let s = hydrostage::simulate_summary(&rocket, &Environment::default(), &settings).unwrap();
        let text = summary(&s, &rocket, &settings, None);
        let main = &s.branches[0];
        let x = main.landing_x_m.unwrap();
        assert!(x > 1.0, "{x}");
        let line = format!(
            "  landing point      main: x = {x:.2} m east, y = 0.00 m north; range {x:.2} m, \
             bearing 90.0°\n"
        );
        assert!(text.contains(&line), "`{line}` not in:\n{text}");
        assert!(text.contains("x (m)"), "{text}");
    }
}
