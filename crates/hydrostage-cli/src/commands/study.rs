//! What the study commands (sweep, optimize, montecarlo) share: reading `PATH=...` flags,
//! the fixed-total-water constraint, the rows of figures, display units and the progress
//! bar.

use std::io::IsTerminal;

use anyhow::{anyhow, bail, Result};
use hydrostage::studies::{
    Bounded, Figure, ParamError, ParamPath, Scenario, Selector, StageField, Variable,
};
use hydrostage::FlightSummary;
use hydrostage_config::study;
use hydrostage_config::units::Quantity;
use indicatif::{ProgressBar, ProgressStyle};

use crate::rocket_file::LoadedRocket;

/// `PATH=REST`: the path, read, and the text after `=`.
///
/// # Errors
/// No `=`, or a path that is not one (the message lists the accepted paths).
pub fn split_assignment<'a>(flag: &str, text: &'a str) -> Result<(ParamPath, &'a str)> {
    let Some((path, rest)) = text.split_once('=') else {
        bail!(
            "{flag} \"{text}\": expected PATH=VALUES, e.g. {flag} stage.1.water_volume=400mL..800mL:9"
        );
    };
    let path = ParamPath::parse(path.trim()).map_err(|e| anyhow!("{flag} \"{text}\": {e}"))?;
    Ok((path, rest.trim()))
}

/// The values of a swept parameter: `START..END:N` (N evenly spaced values, both ends
/// included) or a list `A,B,C`; each value SI or with a unit of the path's kind.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// `START..END:N`.
    Range {
        /// First value, SI.
        start: f64,
        /// Last value, SI.
        end: f64,
        /// Number of values, >= 1.
        n: usize,
    },
    /// `A,B,C`.
    List(Vec<f64>),
}

/// Reads `--param PATH=START..END:N` or `--param PATH=A,B,C`.
///
/// # Errors
/// A bad path, a bad value (naming the path, the text and the units accepted), a missing
/// or bad N.
pub fn sweep_values(text: &str) -> Result<(ParamPath, Values)> {
    let (path, rest) = split_assignment("--param", text)?;
    let ctx = |e: String| anyhow!("--param \"{text}\": {e}");
    if let Some((start, tail)) = rest.split_once("..") {
        let Some((end, n)) = tail.rsplit_once(':') else {
            bail!(
                "--param \"{text}\": a range needs its number of points: START..END:N, e.g. \
                 {path}={start}..{tail}:11"
            );
        };
        let n: usize = n.trim().parse().map_err(|_| {
            anyhow!(
                "--param \"{text}\": N = \"{}\" is not allowed: expected a whole number of \
                 points >= 1",
                n.trim()
            )
        })?;
        if n == 0 {
            bail!("--param \"{text}\": N = 0 is not allowed: expected at least 1 point");
        }
        let start = study::value(&path, start).map_err(ctx)?;
        let end = study::value(&path, end).map_err(ctx)?;
        Ok((path, Values::Range { start, end, n }))
    } else {
        let list = rest
            .split(',')
            .map(|v| study::value(&path, v).map_err(ctx))
            .collect::<Result<Vec<f64>>>()?;
        Ok((path, Values::List(list)))
    }
}

/// Reads `--vary PATH=MIN..MAX` (SI or with units).
///
/// # Errors
/// A bad path or value, or a range that is not `MIN..MAX` with MIN < MAX.
pub fn bounds(text: &str) -> Result<(ParamPath, f64, f64)> {
    let (path, rest) = split_assignment("--vary", text)?;
    let ctx = |e: String| anyhow!("--vary \"{text}\": {e}");
    let Some((lo, hi)) = rest.split_once("..") else {
        bail!("--vary \"{text}\": expected PATH=MIN..MAX, e.g. --vary stage.1.water_volume=300mL..700mL");
    };
    let lo = study::value(&path, lo).map_err(ctx)?;
    let hi = study::value(&path, hi).map_err(ctx)?;
    if lo.partial_cmp(&hi) != Some(std::cmp::Ordering::Less) {
        bail!(
            "--vary \"{text}\": MAX = {hi} {u} is not allowed: expected more than MIN = {lo} {u}",
            u = path.unit()
        );
    }
    Ok((path, lo, hi))
}

/// Turns `path` into the coordinate it is, given `--fixed-total-water`: with a total, a
/// stage's water volume becomes the free side of `stage.1.water_volume +
/// stage.2.water_volume = total` (two-stage rockets only).
///
/// # Errors
/// A total with a rocket that has not two stages, or with no water path among the
/// parameters (checked by [`check_fixed_total_used`]).
pub fn variable(path: ParamPath, total: Option<f64>, rocket: &LoadedRocket) -> Result<Variable> {
    let Some(total) = total else {
        return Ok(Variable::Param(path));
    };
    let ParamPath::Stage {
        stage: Selector::One(n @ (1 | 2)),
        field: StageField::WaterVolume,
    } = path
    else {
        return Ok(Variable::Param(path));
    };
    let stages = rocket.rocket.stages().len();
    if stages != 2 {
        bail!(
            "--fixed-total-water: the rocket has {stages} stage(s); the fixed total ties \
             stage.1.water_volume and stage.2.water_volume of a two-stage rocket"
        );
    }
    let other = ParamPath::stage(3 - n, StageField::WaterVolume);
    Ok(Variable::fixed_total(path, other, total))
}

/// The `--vary PATH=MIN..MAX` options as bounded variables (`total`: a fixed total of
/// water the varied stage's water shares), each checked against the rocket.
///
/// # Errors
/// A bad bound or path, or a path the rocket does not have (a `*` path whose stages differ
/// is fine to set).
pub fn bounded(
    vary: &[String],
    total: Option<f64>,
    loaded: &LoadedRocket,
    base: &Scenario,
) -> Result<Vec<Bounded>> {
    vary.iter()
        .map(|text| {
            let (path, lower, upper) = bounds(text)?;
            let variable = variable(path, total, loaded)?;
            if let Err(e) = variable.current(base) {
                if !matches!(e, ParamError::Differ { .. }) {
                    bail!("--vary \"{text}\": {e}");
                }
            }
            Ok(Bounded {
                variable,
                lower,
                upper,
            })
        })
        .collect()
}

/// Refuses a `--fixed-total-water` that no parameter uses.
///
/// # Errors
/// A total given and no variable constrained by it.
pub fn check_fixed_total_used(total: Option<f64>, variables: &[Variable]) -> Result<()> {
    if total.is_some()
        && !variables
            .iter()
            .any(|v| matches!(v, Variable::Constrained(_)))
    {
        bail!(
            "--fixed-total-water needs stage.1.water_volume or stage.2.water_volume among the \
             parameters (the other stage takes the rest of the total)"
        );
    }
    Ok(())
}

/// Reads `--fixed-total-water VOLUME` (m³ or with a unit).
///
/// # Errors
/// Not a volume, or not > 0.
pub fn fixed_total(text: Option<&str>) -> Result<Option<f64>> {
    let Some(text) = text else { return Ok(None) };
    let v = hydrostage_config::units::parse_quantity(text, Quantity::Volume)
        .map_err(|e| anyhow!("--fixed-total-water: {e}"))?;
    if !(v.is_finite() && v > 0.0) {
        bail!("--fixed-total-water = {v} m³ is not allowed: expected a volume > 0");
    }
    Ok(Some(v))
}

/// The scenario a rocket file describes.
pub fn scenario(loaded: &LoadedRocket) -> Scenario {
    Scenario::new(loaded.rocket.clone(), loaded.environment, loaded.settings)
}

/// A summary's figures, in [`Figure::ALL`] order (`None`: a separation that never came).
pub fn figures(summary: &FlightSummary) -> Vec<Option<f64>> {
    Figure::ALL.iter().map(|f| f.of(summary)).collect()
}

/// Reads `--figure NAME`.
///
/// # Errors
/// A name that is not one of the figures (the message lists them).
pub fn figure(name: &str) -> Result<Figure> {
    Figure::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = Figure::ALL.iter().map(|f| f.name()).collect();
        anyhow!(
            "--figure \"{name}\" is not a figure; expected one of {}",
            names.join(", ")
        )
    })
}

/// A unit to show values of `path` in (tables and plots; files stay SI): its symbol and
/// its size in SI.
pub fn display_unit(path: &ParamPath) -> (&'static str, f64) {
    match study::quantity(path) {
        Quantity::Volume => ("mL", 1e-6),
        Quantity::Pressure => ("kPa", 1e3),
        Quantity::Mass => ("g", 1e-3),
        Quantity::Area => ("mm²", 1e-6),
        Quantity::Length => ("mm", 1e-3),
        Quantity::Time => ("s", 1.0),
        Quantity::Angle => ("°", hydrostage_config::units::DEGREE),
        _ => (path.unit(), 1.0),
    }
}

/// `path (unit)` for an axis or a column, in the display unit.
pub fn label(path: &ParamPath) -> String {
    match display_unit(path).0 {
        "" => path.to_string(),
        u => format!("{path} ({u})"),
    }
}

/// A wall time for a report: milliseconds below a second.
pub fn wall(seconds: f64) -> String {
    if seconds < 1.0 {
        format!("{:.1} ms", seconds * 1e3)
    } else {
        format!("{seconds:.2} s")
    }
}

/// A progress bar for `total` units of `what` on stderr when it is a terminal; a hidden
/// one otherwise (pipes, files and tests stay quiet).
pub fn progress_bar(total: u64, what: &str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total);
    let template = format!("[{{bar:32}}] {{pos}}/{{len}} {what}, {{elapsed}} ({{eta}} left)");
    if let Ok(style) = ProgressStyle::with_template(&template) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// A progress callback that moves `bar` (the library calls it from worker threads; calls
/// may come out of order, so the bar only moves forward).
pub fn ticker(bar: &ProgressBar) -> impl Fn(usize, usize) + Sync + '_ {
    move |done: usize, total: usize| {
        if bar.length() != Some(total as u64) {
            bar.set_length(total as u64);
        }
        if done as u64 > bar.position() {
            bar.set_position(done as u64);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_lists_take_units() {
        let (p, v) = sweep_values("stage.1.water_volume=400mL..800mL:9").unwrap();
        assert_eq!(p.to_string(), "stage.1.water_volume");
        assert_eq!(
            v,
            // The factor of units.rs, hence the same products (not 4e-4 exactly).
            Values::Range {
                start: 400.0 * 1e-6,
                end: 800.0 * 1e-6,
                n: 9
            }
        );
        let (_, v) = sweep_values("stage.*.pressure=6atm,7 atm,810400").unwrap();
        assert_eq!(v, Values::List(vec![607_950.0, 709_275.0, 810_400.0]));
    }

    #[test]
    fn bad_flags_name_the_text_and_what_is_allowed() {
        let cases = [
            ("stage.1.water=1..2:3", "not a stage field"),
            ("stage.1.water_volume", "PATH=VALUES"),
            ("stage.1.water_volume=1..2", "number of points"),
            ("stage.1.water_volume=1..2:0", "N = 0 is not allowed"),
            ("stage.1.water_volume=1..2:x", "whole number"),
            ("stage.1.water_volume=1 psi..2:3", "unit of pressure"),
        ];
        for (text, needle) in cases {
            let e = sweep_values(text).unwrap_err().to_string();
            assert!(e.contains(text) && e.contains(needle), "{text}: {e}");
        }
        let e = bounds("stage.1.water_volume=800mL..400mL")
            .unwrap_err()
            .to_string();
        assert!(e.contains("expected more than MIN"), "{e}");
        assert!(fixed_total(Some("-1 L")).is_err());
        assert_eq!(fixed_total(Some("0.9L")).unwrap(), Some(0.9 * 1e-3));
    }
}
