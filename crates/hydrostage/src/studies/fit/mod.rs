//! Calibration: the rocket parameters nobody measured (a discharge coefficient, a drag
//! coefficient) fitted by least squares to what was measured, with their uncertainties and
//! whether the data can see them.
//!
//! **Data.** Flight figures observed with a standard deviation (`apogee_m = 76.67 ± 0.62`),
//! and measured thrust records of one stage on a test stand ([`ThrustData`]), compared
//! either along the whole curve or by their impulse and burn time ([`ThrustCompare`]).
//! Every residual is a difference divided by its standard deviation:
//! - a figure: `(predicted − observed) / sd`;
//! - a curve: at each of the record's samples inside its burn (from its start to its end by
//!   the thresholds), `(F̄_pred(t − t0_rec + t0_pred + δ) − F_rec(t)) / σ`, the prediction
//!   aligned at its own start, `F̄` its mean over one sample interval of the record
//!   centred there (a jump of the model then crosses a sample as a ramp, which keeps the
//!   residuals smooth in the parameters), `δ` the record's own fitted shift (within
//!   ±[`MAX_SHIFT_S`]: where a threshold puts a start is uncertain by about a sample, a
//!   real release by more); `σ` is given, or estimated from the residuals at the fit
//!   (`√(SSR / (N − p))`; with figures in the same fit, the curve's RMS error there, the
//!   fit repeated until it settles to 1 %);
//! - impulse and burn time: one pair per record, with the given standard deviations or the
//!   records' own scatter about their mean (which needs two records or more).
//!
//! **Method.** Bounded Levenberg–Marquardt (our own, in `solve.rs`), each parameter within
//! its range, from its value in the rocket (or the range's centre if that is outside). The
//! Jacobian is taken by central differences of [`FitSettings::step`] of each range; its
//! points fly in parallel on rayon's pool, in order, so a fit is deterministic.
//!
//! **Uncertainty.** The covariance is `(JᵀJ)⁻¹` of the whitened residuals at the fit.
//! A thrust curve's residuals are not independent samples: the model's error runs along
//! the curve. Their weight in the covariance is therefore cut to the effective number of
//! independent samples, `n (1 − ρ) / (1 + ρ)` per record with `ρ` the lag-one
//! autocorrelation of its residuals (that of a first-order autoregressive error), which
//! widens the uncertainty by `√(n / n_eff)`. With two records or more a bootstrap over the
//! records ([`FitSettings::bootstrap`]) gives a second, assumption-free, figure.
//!
//! **Well-posedness.** A parameter is reported as not identifiable, never silently given a
//! value, when: the data do not depend on it at the start (held there, not fitted); the
//! data see only a combination of it with others (a direction of `JᵀJ` with no curvature:
//! its standard deviation is infinite); or its standard deviation exceeds `range / √12`,
//! that of a value known only to lie in its bounds. Pairs correlated beyond ±0.99 are
//! warned.

mod data;
mod problem;
mod report;
mod solve;

use std::sync::atomic::{AtomicUsize, Ordering};

use super::optimize::Bounded;
use super::scenario::Scenario;
use super::variable::Variable;
use super::StudyError;
use crate::flight::IntegratorKind;
use data::check;
use problem::{effective, prepare, rms, sample_std, Problem};
use report::{report, Report};

pub use data::{
    FigureResidual, Fit, FitData, FitSettings, FittedParameter, MeasuredCurve, ObservedFigure,
    RecordResidual, ThrustCompare, ThrustData, ThrustWeights, CORRELATION_WARNING, MAX_BOOTSTRAP,
    MAX_SHIFT_S,
};

/// Fits `parameters` of `base` to `data`. See the module docs.
///
/// # Errors
/// [`StudyError::Invalid`] for no parameters or no data, bounds not finite and
/// increasing, observations or settings out of range, a record without a burn, or no way
/// to weigh the residuals (impulse and burn time from one record with no standard
/// deviation given); [`StudyError::Evaluation`] when a flight or static test inside the
/// bounds fails; [`StudyError::Param`] for a path the rocket lacks.
pub fn fit(
    base: &Scenario,
    parameters: &[Bounded],
    data: &FitData,
    settings: &FitSettings,
) -> Result<Fit, StudyError> {
    check(parameters, data, settings)?;
    let vars: Vec<Variable> = parameters
        .iter()
        .map(|b| b.variable.validated())
        .collect::<Result<_, _>>()?;
    let mut start = Vec::with_capacity(vars.len());
    for (v, b) in vars.iter().zip(parameters) {
        let x = v.current(base)?;
        start.push(if (b.lower..=b.upper).contains(&x) {
            x
        } else {
            0.5 * (b.lower + b.upper)
        });
    }
    let records = data
        .thrust
        .as_ref()
        .map(prepare)
        .transpose()?
        .unwrap_or_default();
    let curve = data.curve();
    let shifts = if curve { records.len() } else { 0 };
    let problem = Problem {
        base,
        vars: &vars,
        bounds: parameters
            .iter()
            .map(|b| (b.lower, b.upper))
            .chain(std::iter::repeat_n((-MAX_SHIFT_S, MAX_SHIFT_S), shifts))
            .collect(),
        data,
        records: &records,
        evaluations: AtomicUsize::new(0),
    };
    let mut u0: Vec<f64> = start
        .iter()
        .chain(std::iter::repeat_n(&0.0, shifts))
        .zip(&problem.bounds)
        .map(|(&x, &(lo, hi))| (x - lo) / (hi - lo))
        .collect();
    if shifts > 0 {
        problem.scan_shifts(&mut u0)?;
    }
    let at_start = problem.predict(&u0)?;
    let mut weights = problem.initial_weights(&at_start)?;

    // Parameters the data do not see at the start are held there.
    let all: Vec<usize> = (0..u0.len()).collect();
    let j0 = solve::jacobian(
        &u0,
        &all,
        &problem.whiten(&at_start, &weights, None),
        &|us: &[Vec<f64>]| problem.residuals(us, &weights, None),
        settings.step,
    )?;
    let norms: Vec<f64> = (0..u0.len())
        .map(|k| j0.iter().map(|row| row[k] * row[k]).sum::<f64>().sqrt())
        .collect();
    let largest = norms.iter().copied().fold(0.0, f64::max);
    let blind: Vec<bool> = norms
        .iter()
        .map(|&n| !(n > 1e-9 * largest && n > 0.0))
        .collect();
    let free: Vec<usize> = all.iter().copied().filter(|&k| !blind[k]).collect();

    // With figures beside estimated curve weights, the fit is repeated until the curve's
    // standard deviation settles; the prediction at the fit does not depend on the weights.
    let lm = solve::Settings {
        max_iterations: settings.max_iterations,
        tolerance: settings.tolerance,
        step: settings.step,
    };
    let mut iterations = 0;
    let mut passes = 0;
    let (solution, at_fit) = loop {
        let w = weights;
        let solution = solve::levenberg_marquardt(
            &u0,
            &free,
            &|us: &[Vec<f64>]| problem.residuals(us, &w, None),
            lm,
        )?;
        iterations += solution.iterations;
        passes += 1;
        let at_fit = problem.predict(&solution.u)?;
        let next = problem.refit_weights(&weights, &at_fit, free.len());
        let settled = match (weights.curve_sd_n, next.curve_sd_n) {
            (Some(a), Some(b)) => (a - b).abs() <= 0.01 * a,
            _ => true,
        };
        weights = next;
        if settled || passes >= 4 || data.figures.is_empty() {
            break (solution, at_fit);
        }
    };
    // The Jacobian at the fit with the final weights (with figures they may have moved).
    let r_fit = problem.whiten(&at_fit, &weights, None);
    let j = solve::jacobian(
        &solution.u,
        &free,
        &r_fit,
        &|us: &[Vec<f64>]| problem.residuals(us, &weights, None),
        settings.step,
    )?;
    let rho = problem.autocorrelations(&at_fit);
    if curve {
        let n_eff: f64 = records
            .iter()
            .zip(&rho)
            .map(|(r, &p)| effective(r.window.len(), p))
            .sum();
        weights.effective_samples = Some(n_eff);
    }
    let Report {
        parameters: mut parameters_out,
        correlation,
        correlated,
        mut warnings,
    } = report(
        &vars,
        parameters,
        &start,
        &solution.u,
        &free,
        &blind,
        &problem.inflate_curve_rows(&j, &rho),
    );
    if data.thrust.is_some() && base.settings.integrator == IntegratorKind::Euler {
        warnings.push(
            "the static tests fly with Euler's fixed step, which moves the burn's events in \
             whole steps: the residuals jump as the parameters change, and the fit can stop \
             on a jump with too small an uncertainty; fit with the dopri5 integrator"
                .to_string(),
        );
    }
    if !solution.converged {
        warnings.push(format!(
            "the fit stopped at its iteration limit ({}) before meeting its tolerance",
            settings.max_iterations
        ));
    }

    let n = vars.len();
    let model = free.iter().take_while(|&&i| i < n).count();
    if settings.bootstrap > 0 && model > 0 {
        let replicates = problem.bootstrap(&solution.u, &free[..model], &weights, lm, settings)?;
        for (k, &i) in free[..model].iter().enumerate() {
            let range = parameters[i].upper - parameters[i].lower;
            let xs: Vec<f64> = replicates.iter().map(|u| u[k] * range).collect();
            parameters_out[i].bootstrap_std = Some(sample_std(&xs));
        }
    }

    let figures = data
        .figures
        .iter()
        .zip(at_start.figures.iter().zip(&at_fit.figures))
        .map(|(o, (&before, &after))| FigureResidual {
            observed: *o,
            before,
            after,
        })
        .collect();
    let values_at_fit = problem.values(&solution.u);
    let records_out: Vec<RecordResidual> = records
        .iter()
        .enumerate()
        .map(|(i, r)| RecordResidual {
            name: r.name.clone(),
            measured: r.metrics,
            rms_before_n: rms(&at_start.curve_errors[i]),
            rms_after_n: rms(&at_fit.curve_errors[i]),
            points: r.window.len(),
            autocorrelation: rho[i],
            shift_s: curve.then(|| values_at_fit[n + i]),
        })
        .collect();
    for r in &records_out {
        if r.shift_s
            .is_some_and(|x| x.abs() >= (1.0 - 1e-9) * MAX_SHIFT_S)
        {
            warnings.push(format!(
                "{}: its alignment with the prediction reached the {:.0} ms limit: its start \
                 is not like the model's",
                r.name,
                MAX_SHIFT_S * 1e3
            ));
        }
    }
    let values: Vec<f64> = parameters_out.iter().map(|p| p.value).collect();
    let scenario = Variable::apply_all(&vars, base, &values)?;
    let well_posed = !correlated && parameters_out.iter().all(|p| p.identifiable);
    Ok(Fit {
        parameters: parameters_out,
        figures,
        records: records_out,
        predicted: at_start.metrics.zip(at_fit.metrics),
        weights: data.thrust.as_ref().map(|_| weights),
        chi_square: r_fit.iter().map(|r| r * r).sum(),
        residual_count: r_fit.len(),
        degrees_of_freedom: r_fit.len().saturating_sub(free.len()),
        correlation,
        iterations,
        evaluations: problem.evaluations.load(Ordering::Relaxed),
        converged: solution.converged,
        well_posed,
        warnings,
        scenario,
    })
}

#[cfg(test)]
mod tests;
