//! The fit's text and JSON faces, shared by every front end: an observed figure as written
//! (`apogee_m=76.67±0.62`) and a [`Fit`] as JSON.

use hydrostage::measured::ThrustMetrics;
use hydrostage::studies::{Figure, Fit, ObservedFigure};
use serde_json::{json, Value};

/// Reads `FIGURE=VALUE±SD` (or `+-` for `±`), the value and its standard deviation in the
/// figure's SI unit, which its name carries (`apogee_m=76.67±0.62`,
/// `flight_time_s=9.8+-0.3`).
///
/// # Errors
/// A text without `=` or `±`, a figure that is not one of [`Figure::ALL`], or numbers that
/// are not finite (a standard deviation must be > 0); the message names the text and what
/// is accepted.
pub fn parse_observed(text: &str) -> Result<ObservedFigure, String> {
    let names = || {
        Figure::ALL
            .iter()
            .map(|f| f.name())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let Some((name, rest)) = text.split_once('=') else {
        return Err(format!(
            "`{text}`: expected FIGURE=VALUE±SD (e.g. apogee_m=76.67±0.62)"
        ));
    };
    let name = name.trim();
    let figure = Figure::from_name(name).ok_or_else(|| {
        format!(
            "`{text}`: `{name}` is not a figure; expected one of {}",
            names()
        )
    })?;
    let (value, sd) = rest
        .split_once('±')
        .or_else(|| rest.split_once("+-"))
        .ok_or_else(|| {
            format!(
                "`{text}`: expected a standard deviation after ± or +- (e.g. {name}=76.67±0.62)"
            )
        })?;
    let number = |s: &str, what: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("`{text}`: the {what} `{}` is not a finite number", s.trim()))
    };
    let value = number(value, "value")?;
    let sd = number(sd, "standard deviation")?;
    if sd <= 0.0 {
        return Err(format!(
            "`{text}`: the standard deviation must be > 0, not {sd}"
        ));
    }
    Ok(ObservedFigure { figure, value, sd })
}

/// A finite number, or null (JSON has no infinity).
fn number(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

fn metrics(m: &ThrustMetrics) -> Value {
    json!({
        "impulse_n_s": m.impulse_n_s,
        "burn_time_s": m.burn_time_s,
        "peak_thrust_n": m.peak_thrust_n,
        "peak_thrust_20ms_n": m.peak_thrust_20ms_n,
        "mean_thrust_n": m.mean_thrust_n,
    })
}

/// A fit as JSON: `parameters` (a list of `{path, value, std, ...}`; `std` null when the
/// data do not constrain it), `observed` (each with its `residual`, (after − observed) /
/// sd), `records` (each with its RMS error before and after), `predicted` (`before`, `after`),
/// `weights`, the goodness of fit, `correlation` (null where undefined), `converged`,
/// `well_posed` and `warnings`.
pub fn fit_json(fit: &Fit) -> Value {
    json!({
        "parameters": fit.parameters.iter().map(|p| json!({
            "path": p.path,
            "value": p.value,
            "std": number(p.std),
            "bootstrap_std": p.bootstrap_std.map(number),
            "start": p.start,
            "lower": p.lower,
            "upper": p.upper,
            "at_bound": p.at_bound,
            "identifiable": p.identifiable,
            "note": p.note,
        })).collect::<Vec<_>>(),
        "observed": fit.figures.iter().map(|f| json!({
            "figure": f.observed.figure.name(),
            "observed": f.observed.value,
            "sd": f.observed.sd,
            "before": f.before,
            "after": f.after,
            "residual": (f.after - f.observed.value) / f.observed.sd,
        })).collect::<Vec<_>>(),
        "records": fit.records.iter().map(|r| {
            let mut v = metrics(&r.measured);
            v["name"] = json!(r.name);
            v["rms_before_n"] = json!(r.rms_before_n);
            v["rms_after_n"] = json!(r.rms_after_n);
            v["points"] = json!(r.points);
            v["autocorrelation"] = json!(r.autocorrelation);
            v["shift_s"] = json!(r.shift_s);
            v
        }).collect::<Vec<_>>(),
        "predicted": fit.predicted.map(|(before, after)| json!({
            "before": metrics(&before),
            "after": metrics(&after),
        })),
        "weights": fit.weights.map(|w| json!({
            "curve_sd_n": w.curve_sd_n,
            "impulse_sd_n_s": w.impulse_sd_n_s,
            "burn_time_sd_s": w.burn_time_sd_s,
            "estimated": w.estimated,
            "effective_samples": w.effective_samples,
        })),
        "chi_square": fit.chi_square,
        "residual_count": fit.residual_count,
        "degrees_of_freedom": fit.degrees_of_freedom,
        "correlation": fit.correlation.iter()
            .map(|row| row.iter().map(|&c| number(c)).collect::<Vec<_>>())
            .collect::<Vec<_>>(),
        "iterations": fit.iterations,
        "evaluations": fit.evaluations,
        "converged": fit.converged,
        "well_posed": fit.well_posed,
        "warnings": fit.warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn observed_figures_read_and_refuse() {
        let o = parse_observed("apogee_m=76.67±0.62").unwrap();
        assert_eq!((o.figure, o.value, o.sd), (Figure::ApogeeM, 76.67, 0.62));
        let o = parse_observed(" flight_time_s = 9.8 +- 0.3 ").unwrap();
        assert_eq!((o.figure, o.value, o.sd), (Figure::FlightTimeS, 9.8, 0.3));
        for (bad, says) in [
            ("apogee_m", "FIGURE=VALUE±SD"),
            ("height=3±1", "not a figure"),
            ("apogee_m=76.67", "standard deviation after"),
            ("apogee_m=abc±1", "value `abc`"),
            ("apogee_m=76±0", "must be > 0"),
            ("apogee_m=76±inf", "not a finite number"),
        ] {
            let e = parse_observed(bad).unwrap_err();
            assert!(e.contains(says), "{bad}: {e}");
        }
    }
}
