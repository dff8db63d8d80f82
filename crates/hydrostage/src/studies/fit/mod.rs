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

mod solve;

use std::sync::atomic::{AtomicUsize, Ordering};

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::figure::Figure;
use super::optimize::Bounded;
use super::scenario::Scenario;
use super::thrust::thrust_test;
use super::variable::Variable;
use super::{PointError, StudyError};
use crate::error::ValidationError;
use crate::flight::IntegratorKind;
use crate::measured::{cumulative, integral_to, value_at, ThrustMetrics};

/// A flight figure as observed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObservedFigure {
    /// Which figure of the flight.
    pub figure: Figure,
    /// Its observed value, SI.
    pub value: f64,
    /// Its standard deviation, SI, > 0.
    pub sd: f64,
}

/// A measured thrust curve, processed (zeroed, baselined, corrected: see
/// [`crate::measured::process`]).
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredCurve {
    /// A name for reports (the file's).
    pub name: String,
    /// Times, s, increasing (any origin: the curves are aligned at their starts).
    pub time_s: Vec<f64>,
    /// Thrust, N.
    pub thrust_n: Vec<f64>,
}

/// How the records are compared with the prediction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ThrustCompare {
    /// At every sample of each record's burn; `sd_n` the thrust's standard deviation, N,
    /// or `None` to estimate it from the residuals.
    Curve {
        /// The standard deviation of a sample, N.
        sd_n: Option<f64>,
    },
    /// By each record's impulse and burn time; `None` takes the records' scatter.
    Metrics {
        /// The standard deviation of an impulse, N·s.
        impulse_sd_n_s: Option<f64>,
        /// The standard deviation of a burn time, s.
        burn_time_sd_s: Option<f64>,
    },
}

/// Thrust records of one stage on the test stand.
#[derive(Debug, Clone, PartialEq)]
pub struct ThrustData {
    /// The stage the records are of, from 1.
    pub stage: usize,
    /// The threshold that ends a burn, N (the prediction's and the records').
    pub threshold_n: f64,
    /// The threshold that starts a record's burn, N (`None`: `threshold_n`): above the
    /// stand's disturbance before the release, which a low threshold takes for the start.
    pub start_threshold_n: Option<f64>,
    /// The records.
    pub records: Vec<MeasuredCurve>,
    /// How they are compared.
    pub compare: ThrustCompare,
}

/// What a fit is fitted to.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FitData {
    /// Flight figures.
    pub figures: Vec<ObservedFigure>,
    /// Thrust records.
    pub thrust: Option<ThrustData>,
}

/// The fit's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitSettings {
    /// Most Levenberg–Marquardt steps.
    pub max_iterations: u64,
    /// The relative fall of the cost, and the step in normalised coordinates, at which
    /// to stop.
    pub tolerance: f64,
    /// The Jacobian's central-difference step, as a fraction of each range.
    pub step: f64,
    /// Bootstrap replicates over the thrust records (0: none).
    pub bootstrap: usize,
    /// The bootstrap's seed.
    pub seed: u64,
}

impl Default for FitSettings {
    /// 200 steps (a curve fit also fits each record's shift: 17 records and one parameter
    /// take about 100), tolerance 1e-8, step 1e-3 of the range, no bootstrap, seed 0.
    fn default() -> Self {
        Self {
            max_iterations: 200,
            tolerance: 1e-8,
            step: 1e-3,
            bootstrap: 0,
            seed: 0,
        }
    }
}

/// The largest shift of a record's time against the prediction's a curve fit allows, s:
/// the threshold's start is uncertain by about a sample (0.6 ms at the test stands'
/// 1652 Hz) and a real valve's opening by a few ms.
pub const MAX_SHIFT_S: f64 = 0.02;

/// The most bootstrap replicates a fit takes.
pub const MAX_BOOTSTRAP: usize = 10_000;

/// The correlation beyond which a pair of parameters is warned as seen mostly together.
pub const CORRELATION_WARNING: f64 = 0.99;

/// One fitted parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct FittedParameter {
    /// The path (as text, as in study output).
    pub path: String,
    /// What it sets.
    pub variable: Variable,
    /// Its value at the start, SI.
    pub start: f64,
    /// Its fitted value, SI (the start when it is not identifiable and was held).
    pub value: f64,
    /// Its standard deviation, SI; infinite when the data do not constrain it.
    pub std: f64,
    /// Its standard deviation over the bootstrap replicates, SI.
    pub bootstrap_std: Option<f64>,
    /// Its range.
    pub lower: f64,
    /// Its range.
    pub upper: f64,
    /// Whether the fit ended on a bound (the uncertainty is then one-sided).
    pub at_bound: bool,
    /// Whether the data determine it (see the module docs).
    pub identifiable: bool,
    /// Why not, or what to know about it.
    pub note: Option<String>,
}

/// A figure before and after the fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FigureResidual {
    /// The observation.
    pub observed: ObservedFigure,
    /// The prediction at the start.
    pub before: f64,
    /// The prediction at the fit.
    pub after: f64,
}

/// A record before and after the fit.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordResidual {
    /// The record's name.
    pub name: String,
    /// Its figures.
    pub measured: ThrustMetrics,
    /// The RMS of prediction − record over its burn at the start, N.
    pub rms_before_n: f64,
    /// The same at the fit, N.
    pub rms_after_n: f64,
    /// Its samples inside the burn.
    pub points: usize,
    /// The lag-one autocorrelation of its residuals at the fit.
    pub autocorrelation: f64,
    /// The fitted shift of its time against the prediction's, s (curve comparison): the
    /// prediction is read at `t − t0_rec + t0_pred + shift`.
    pub shift_s: Option<f64>,
}

/// The standard deviations the thrust residuals were weighted with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrustWeights {
    /// A curve sample's, N (curve comparison).
    pub curve_sd_n: Option<f64>,
    /// An impulse's, N·s (metrics comparison).
    pub impulse_sd_n_s: Option<f64>,
    /// A burn time's, s (metrics comparison).
    pub burn_time_sd_s: Option<f64>,
    /// Whether they were estimated from the data rather than given.
    pub estimated: bool,
    /// The curves' effective number of independent samples (curve comparison).
    pub effective_samples: Option<f64>,
}

/// A fit's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The parameters, in the order given.
    pub parameters: Vec<FittedParameter>,
    /// The figures, in the order given.
    pub figures: Vec<FigureResidual>,
    /// The records, in the order given.
    pub records: Vec<RecordResidual>,
    /// The predicted thrust curve's figures at the start and at the fit.
    pub predicted: Option<(ThrustMetrics, ThrustMetrics)>,
    /// How the thrust residuals were weighted.
    pub weights: Option<ThrustWeights>,
    /// `Σ r²` of the whitened residuals at the fit.
    pub chi_square: f64,
    /// How many residuals.
    pub residual_count: usize,
    /// Residuals less fitted parameters (0 if fewer).
    pub degrees_of_freedom: usize,
    /// The parameters' correlation matrix (NaN where a standard deviation is infinite or
    /// zero).
    pub correlation: Vec<Vec<f64>>,
    /// Levenberg–Marquardt steps (over every pass).
    pub iterations: u64,
    /// Flights (or static tests) flown.
    pub evaluations: usize,
    /// Whether the method met its tolerance.
    pub converged: bool,
    /// Whether every parameter is identifiable and no pair is correlated beyond
    /// [`CORRELATION_WARNING`].
    pub well_posed: bool,
    /// What to know about the fit.
    pub warnings: Vec<String>,
    /// The scenario with the fitted values.
    pub scenario: Scenario,
}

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
    let curve = matches!(
        data.thrust,
        Some(ThrustData {
            compare: ThrustCompare::Curve { .. },
            ..
        })
    );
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

    let lm = solve::Settings {
        max_iterations: settings.max_iterations,
        tolerance: settings.tolerance,
        step: settings.step,
    };
    let mut solution;
    let mut iterations = 0;
    let mut passes = 0;
    loop {
        let w = weights;
        solution = solve::levenberg_marquardt(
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
            break;
        }
    }
    let at_fit = problem.predict(&solution.u)?;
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
    if let Some(ThrustData {
        compare: ThrustCompare::Curve { .. },
        ..
    }) = &data.thrust
    {
        let n_eff: f64 = records
            .iter()
            .zip(&rho)
            .map(|(r, &p)| effective(r.window.len(), p))
            .sum();
        weights.effective_samples = Some(n_eff);
    }
    let inflated = problem.inflate_curve_rows(&j, &rho);
    let (cov, unconstrained) = covariance(&inflated);

    let n = vars.len();
    let mut parameters_out = Vec::with_capacity(n);
    let mut std_u = vec![f64::NAN; u0.len()];
    for (k, &i) in free.iter().enumerate() {
        std_u[i] = if unconstrained[k] {
            f64::INFINITY
        } else {
            cov[k][k].sqrt()
        };
    }
    let mut warnings = Vec::new();
    let names: Vec<String> = vars.iter().map(ToString::to_string).collect();
    let mut correlation = vec![vec![f64::NAN; n]; n];
    let model = free.iter().take_while(|&&i| i < n).count();
    for (a, &i) in free[..model].iter().enumerate() {
        for (b, &k) in free[..model].iter().enumerate() {
            let (si, sk) = (std_u[i], std_u[k]);
            if si.is_finite() && sk.is_finite() && si > 0.0 && sk > 0.0 {
                correlation[i][k] = cov[a][b] / (si * sk);
            }
        }
    }
    let mut correlated = false;
    for (a, &i) in free[..model].iter().enumerate() {
        for &k in &free[a + 1..model] {
            let c = correlation[i][k];
            if c.abs() > CORRELATION_WARNING {
                correlated = true;
                warnings.push(format!(
                    "{} and {} are correlated {c:+.4}: the data see mostly a combination of \
                     the two",
                    names[i], names[k]
                ));
            }
        }
    }
    let uniform = 1.0 / 12f64.sqrt();
    for (i, (v, b)) in vars.iter().zip(parameters).enumerate() {
        let range = b.upper - b.lower;
        let value = if blind[i] {
            start[i]
        } else {
            b.lower + solution.u[i] * range
        };
        let at_bound = !blind[i] && (solution.u[i] <= 1e-9 || solution.u[i] >= 1.0 - 1e-9);
        let (identifiable, note, std) = if blind[i] {
            (
                false,
                Some("the data do not depend on it: held at its start, not fitted".to_string()),
                f64::INFINITY,
            )
        } else if std_u[i].is_infinite() {
            (
                false,
                Some(
                    "the data see only a combination of it with other parameters: no \
                     value of its own"
                        .to_string(),
                ),
                f64::INFINITY,
            )
        } else if std_u[i] > uniform {
            (
                false,
                Some(format!(
                    "its uncertainty ({:.4e}) exceeds that of a value known only to lie in \
                     its bounds ({:.4e}): the data do not constrain it",
                    std_u[i] * range,
                    uniform * range
                )),
                std_u[i] * range,
            )
        } else if at_bound {
            (
                true,
                Some("at its bound: the data want it beyond; the uncertainty is one-sided".into()),
                std_u[i] * range,
            )
        } else {
            (true, None, std_u[i] * range)
        };
        if !identifiable {
            warnings.push(format!(
                "{} is not identifiable: {}",
                names[i],
                note.clone().unwrap_or_default()
            ));
        }
        parameters_out.push(FittedParameter {
            path: names[i].clone(),
            variable: *v,
            start: start[i],
            value,
            std,
            bootstrap_std: None,
            lower: b.lower,
            upper: b.upper,
            at_bound,
            identifiable,
            note,
        });
    }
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

    if settings.bootstrap > 0 && model > 0 {
        let replicates = problem.bootstrap(&solution.u, &free[..model], &weights, lm, settings)?;
        for (k, &i) in free[..model].iter().enumerate() {
            let range = parameters[i].upper - parameters[i].lower;
            let xs: Vec<f64> = replicates.iter().map(|u| u[k] * range).collect();
            parameters_out[i].bootstrap_std = Some(sample_std(&xs));
        }
    }

    let r_all = problem.whiten(&at_fit, &weights, None);
    let chi_square = r_all.iter().map(|r| r * r).sum();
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
            shift_s: curve.then(|| problem.values(&solution.u)[n + i]),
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
        chi_square,
        residual_count: r_all.len(),
        degrees_of_freedom: r_all.len().saturating_sub(free.len()),
        correlation,
        iterations,
        evaluations: problem.evaluations.load(Ordering::Relaxed),
        converged: solution.converged,
        well_posed,
        warnings,
        scenario,
    })
}

/// A record made ready: its figures and its samples as offsets from its start.
#[derive(Debug, Clone)]
struct Prepared {
    name: String,
    metrics: ThrustMetrics,
    /// `(t − start, thrust)` for the samples inside the burn.
    window: Vec<(f64, f64)>,
    /// The record's median sample spacing, s.
    spacing_s: f64,
}

fn prepare(t: &ThrustData) -> Result<Vec<Prepared>, StudyError> {
    t.records
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let start = t.start_threshold_n.unwrap_or(t.threshold_n);
            let metrics = ThrustMetrics::between(&r.time_s, &r.thrust_n, start, t.threshold_n)
                .map_err(|e| {
                    ValidationError::new(
                        format!("fit.records.{}.{}", i + 1, e.field),
                        e.value,
                        format!("{} ({})", e.allowed, r.name),
                    )
                })?;
            let end = metrics.start_s + metrics.burn_time_s;
            let window = r
                .time_s
                .iter()
                .zip(&r.thrust_n)
                .filter(|(&x, _)| x >= metrics.start_s && x <= end)
                .map(|(&x, &f)| (x - metrics.start_s, f))
                .collect();
            let mut steps: Vec<f64> = r.time_s.windows(2).map(|w| w[1] - w[0]).collect();
            steps.sort_by(f64::total_cmp);
            Ok(Prepared {
                name: r.name.clone(),
                metrics,
                window,
                spacing_s: steps[steps.len() / 2],
            })
        })
        .collect()
}

/// One flight (and static test) at a point of the model's parameters.
#[derive(Debug, Clone)]
struct Flown {
    figures: Vec<f64>,
    /// The predicted thrust curve: times, thrust, its figures.
    curve: Option<(Vec<f64>, Vec<f64>, ThrustMetrics)>,
}

/// What the model predicts at one point, before weighting.
#[derive(Debug, Clone)]
struct Prediction {
    figures: Vec<f64>,
    /// The predicted curve's own figures.
    metrics: Option<ThrustMetrics>,
    /// Per record: prediction − record at each sample of its window, N.
    curve_errors: Vec<Vec<f64>>,
}

struct Problem<'a> {
    base: &'a Scenario,
    vars: &'a [Variable],
    /// Every coordinate's range: the parameters', then (curve comparison) each record's
    /// shift.
    bounds: Vec<(f64, f64)>,
    data: &'a FitData,
    records: &'a [Prepared],
    evaluations: AtomicUsize,
}

impl Problem<'_> {
    fn values(&self, u: &[f64]) -> Vec<f64> {
        u.iter()
            .zip(&self.bounds)
            .map(|(&c, &(lo, hi))| (lo * (1.0 - c) + hi * c).clamp(lo, hi))
            .collect()
    }

    /// Flies the model's parameters `u[..vars.len()]`.
    fn fly(&self, u: &[f64]) -> Result<Flown, StudyError> {
        let values = self.values(&u[..self.vars.len()]);
        let failed = |error: PointError| StudyError::Evaluation {
            values: values.clone(),
            error,
        };
        let scenario = Variable::apply_all(self.vars, self.base, &values)
            .map_err(|e| failed(PointError::Invalid(e)))?;
        let mut figures = Vec::with_capacity(self.data.figures.len());
        if !self.data.figures.is_empty() {
            self.evaluations.fetch_add(1, Ordering::Relaxed);
            let summary = scenario
                .simulate_summary()
                .map_err(|e| failed(PointError::Flight(e)))?;
            for o in &self.data.figures {
                figures.push(
                    o.figure
                        .of(&summary)
                        .ok_or_else(|| failed(PointError::NoFigure(o.figure)))?,
                );
            }
        }
        let curve = match &self.data.thrust {
            None => None,
            Some(t) => {
                self.evaluations.fetch_add(1, Ordering::Relaxed);
                let test = thrust_test(
                    &scenario.rocket,
                    t.stage,
                    &scenario.environment,
                    &scenario.settings,
                    t.threshold_n,
                )
                .map_err(|e| failed(PointError::Flight(e)))?;
                Some((test.time_s, test.thrust_n, test.metrics))
            }
        };
        Ok(Flown { figures, curve })
    }

    /// Reads a flight against the records, each shifted by its coordinate in `u`.
    fn read(&self, flown: &Flown, u: &[f64]) -> Result<Prediction, StudyError> {
        let values = self.values(u);
        let n = self.vars.len();
        let mut p = Prediction {
            figures: flown.figures.clone(),
            metrics: None,
            curve_errors: Vec::new(),
        };
        let (Some(t), Some((time, thrust, metrics))) = (&self.data.thrust, &flown.curve) else {
            return Ok(p);
        };
        p.metrics = Some(*metrics);
        let s0 = metrics.start_s;
        match t.compare {
            ThrustCompare::Curve { .. } => {
                // Each sample is compared with the prediction's mean over the sample's own
                // interval, as a sampling chain that averages sees it: a sharp drop of the
                // model (the water running out) then moves through a sample as a ramp, and
                // the residuals are smooth in the parameters, as least squares needs.
                let c = cumulative(time, thrust);
                p.curve_errors = self
                    .records
                    .iter()
                    .enumerate()
                    .map(|(i, r)| {
                        let at = s0 + values.get(n + i).copied().unwrap_or(0.0);
                        let h = 0.5 * r.spacing_s;
                        r.window
                            .iter()
                            .map(|&(dt, f)| {
                                let x = at + dt;
                                (integral_to(time, thrust, &c, x + h)
                                    - integral_to(time, thrust, &c, x - h))
                                    / r.spacing_s
                                    - f
                            })
                            .collect()
                    })
                    .collect();
            }
            ThrustCompare::Metrics { .. } => {
                // The curves' own errors, for the report.
                p.curve_errors = self
                    .records
                    .iter()
                    .map(|r| {
                        r.window
                            .iter()
                            .map(|&(dt, f)| value_at(time, thrust, s0 + dt) - f)
                            .collect()
                    })
                    .collect();
            }
        }
        Ok(p)
    }

    /// Starts each record's shift at its best on a grid of a quarter of its sample
    /// spacing over the whole allowed range, the parameters at their start: the sum of
    /// squares is not convex in a shift (a sharp start lines up with more than one feature
    /// of a record), and least squares from 0 can end on the wrong one.
    fn scan_shifts(&self, u: &mut [f64]) -> Result<(), StudyError> {
        let n = self.vars.len();
        let flown = self.fly(u)?;
        for (i, r) in self.records.iter().enumerate() {
            let (lo, hi) = self.bounds[n + i];
            let steps = ((hi - lo) / (0.25 * r.spacing_s)).ceil().clamp(1.0, 1e5) as usize;
            let mut best = (f64::INFINITY, u[n + i]);
            for k in 0..=steps {
                let mut trial = u.to_vec();
                trial[n + i] = k as f64 / steps as f64;
                let errors = &self.read(&flown, &trial)?.curve_errors[i];
                let ssr: f64 = errors.iter().map(|e| e * e).sum();
                if ssr < best.0 {
                    best = (ssr, trial[n + i]);
                }
            }
            u[n + i] = best.1;
        }
        Ok(())
    }

    fn predict(&self, u: &[f64]) -> Result<Prediction, StudyError> {
        self.read(&self.fly(u)?, u)
    }

    /// The whitened residuals of a prediction; `picks` the records to use (with
    /// repetition, for the bootstrap), all of them once when `None`.
    fn whiten(&self, p: &Prediction, w: &ThrustWeights, picks: Option<&[usize]>) -> Vec<f64> {
        let mut r: Vec<f64> = self
            .data
            .figures
            .iter()
            .zip(&p.figures)
            .map(|(o, &v)| (v - o.value) / o.sd)
            .collect();
        if let Some(t) = &self.data.thrust {
            let all: Vec<usize> = (0..self.records.len()).collect();
            let picks = picks.unwrap_or(&all);
            for &i in picks {
                match t.compare {
                    ThrustCompare::Curve { .. } => {
                        let sd = w.curve_sd_n.unwrap_or(1.0);
                        r.extend(p.curve_errors[i].iter().map(|e| e / sd));
                    }
                    ThrustCompare::Metrics { .. } => {
                        // A prediction with thrust data always has its curve's figures.
                        let Some(m) = p.metrics else { continue };
                        let rec = &self.records[i].metrics;
                        r.push((m.impulse_n_s - rec.impulse_n_s) / w.impulse_sd_n_s.unwrap_or(1.0));
                        r.push((m.burn_time_s - rec.burn_time_s) / w.burn_time_sd_s.unwrap_or(1.0));
                    }
                }
            }
        }
        r
    }

    /// The whitened residuals at several points, in order. Points that differ only in
    /// the records' shifts share one flight; the distinct flights fly in parallel.
    fn residuals(
        &self,
        us: &[Vec<f64>],
        w: &ThrustWeights,
        picks: Option<&[usize]>,
    ) -> Result<Vec<Vec<f64>>, StudyError> {
        let n = self.vars.len();
        let mut distinct: Vec<&[f64]> = Vec::new();
        let which: Vec<usize> = us
            .iter()
            .map(|u| {
                let key = &u[..n];
                distinct.iter().position(|d| *d == key).unwrap_or_else(|| {
                    distinct.push(key);
                    distinct.len() - 1
                })
            })
            .collect();
        let flown: Vec<Result<Flown, StudyError>> =
            distinct.par_iter().map(|u| self.fly(u)).collect();
        let flown: Vec<Flown> = flown.into_iter().collect::<Result<_, _>>()?;
        us.iter()
            .zip(which)
            .map(|(u, k)| Ok(self.whiten(&self.read(&flown[k], u)?, w, picks)))
            .collect()
    }

    fn initial_weights(&self, at_start: &Prediction) -> Result<ThrustWeights, StudyError> {
        let mut w = ThrustWeights {
            curve_sd_n: None,
            impulse_sd_n_s: None,
            burn_time_sd_s: None,
            estimated: false,
            effective_samples: None,
        };
        let Some(t) = &self.data.thrust else {
            return Ok(w);
        };
        match t.compare {
            ThrustCompare::Curve { sd_n } => {
                w.estimated = sd_n.is_none();
                let all: Vec<f64> = at_start.curve_errors.iter().flatten().copied().collect();
                w.curve_sd_n = Some(sd_n.unwrap_or_else(|| rms(&all).max(1e-6)));
            }
            ThrustCompare::Metrics {
                impulse_sd_n_s,
                burn_time_sd_s,
            } => {
                let scatter = |f: fn(&ThrustMetrics) -> f64, field: &str| {
                    let xs: Vec<f64> = self.records.iter().map(|r| f(&r.metrics)).collect();
                    let s = sample_std(&xs);
                    if xs.len() >= 2 && s > 0.0 {
                        Ok(s)
                    } else {
                        Err(ValidationError::new(
                            format!("fit.{field}"),
                            xs.len() as f64,
                            "a standard deviation: give one, or two records or more that \
                             differ, whose scatter gives it",
                        ))
                    }
                };
                w.estimated = impulse_sd_n_s.is_none() || burn_time_sd_s.is_none();
                w.impulse_sd_n_s = Some(match impulse_sd_n_s {
                    Some(s) => s,
                    None => scatter(|m| m.impulse_n_s, "impulse_sd_n_s")?,
                });
                w.burn_time_sd_s = Some(match burn_time_sd_s {
                    Some(s) => s,
                    None => scatter(|m| m.burn_time_s, "burn_time_sd_s")?,
                });
            }
        }
        Ok(w)
    }

    /// The curve's standard deviation re-estimated at the fit, when it is not given.
    fn refit_weights(
        &self,
        w: &ThrustWeights,
        at_fit: &Prediction,
        fitted: usize,
    ) -> ThrustWeights {
        let mut next = *w;
        if let Some(ThrustCompare::Curve { sd_n: None }) =
            self.data.thrust.as_ref().map(|t| t.compare)
        {
            let all: Vec<f64> = at_fit.curve_errors.iter().flatten().copied().collect();
            let ssr: f64 = all.iter().map(|e| e * e).sum();
            let dof = if self.data.figures.is_empty() {
                all.len().saturating_sub(fitted).max(1)
            } else {
                all.len().max(1)
            };
            next.curve_sd_n = Some((ssr / dof as f64).sqrt().max(1e-9));
        }
        next
    }

    /// The lag-one autocorrelation of each record's residuals at a prediction.
    fn autocorrelations(&self, p: &Prediction) -> Vec<f64> {
        p.curve_errors
            .iter()
            .map(|e| {
                if e.len() < 3 {
                    return 0.0;
                }
                let mean = e.iter().sum::<f64>() / e.len() as f64;
                let d: Vec<f64> = e.iter().map(|x| x - mean).collect();
                let var: f64 = d.iter().map(|x| x * x).sum();
                if var == 0.0 {
                    return 0.0;
                }
                d.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / var
            })
            .collect()
    }

    /// The Jacobian with each record's curve rows scaled by `√(n_eff / n)`.
    fn inflate_curve_rows(&self, j: &[Vec<f64>], rho: &[f64]) -> Vec<Vec<f64>> {
        let mut out = j.to_vec();
        let Some(ThrustData {
            compare: ThrustCompare::Curve { .. },
            ..
        }) = &self.data.thrust
        else {
            return out;
        };
        let mut row = self.data.figures.len();
        for (r, &p) in self.records.iter().zip(rho) {
            let n = r.window.len();
            let factor = (effective(n, p) / n.max(1) as f64).sqrt();
            for line in &mut out[row..row + r.window.len()] {
                for v in line.iter_mut() {
                    *v *= factor;
                }
            }
            row += r.window.len();
        }
        out
    }

    /// The fit repeated on `settings.bootstrap` resamplings of the records (with
    /// replacement), from the fit, in parallel; each replicate's values of the `free`
    /// parameters, normalised.
    fn bootstrap(
        &self,
        u: &[f64],
        free: &[usize],
        w: &ThrustWeights,
        lm: solve::Settings,
        settings: &FitSettings,
    ) -> Result<Vec<Vec<f64>>, StudyError> {
        let n = self.records.len();
        (0..settings.bootstrap)
            .into_par_iter()
            .map(|b| {
                let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
                rng.set_stream(b as u64);
                let picks: Vec<usize> = (0..n)
                    .map(|_| (rng.next_u64() % n as u64) as usize)
                    .collect();
                // The shifts of the records drawn are fitted with the parameters; those of
                // the records left out have nothing to fit.
                let mut coordinates = free.to_vec();
                if self.bounds.len() > self.vars.len() {
                    let mut drawn = picks.clone();
                    drawn.sort_unstable();
                    drawn.dedup();
                    coordinates.extend(drawn.iter().map(|&i| self.vars.len() + i));
                }
                let s = solve::levenberg_marquardt(
                    u,
                    &coordinates,
                    &|us: &[Vec<f64>]| self.residuals(us, w, Some(&picks)),
                    lm,
                )?;
                Ok(free.iter().map(|&i| s.u[i]).collect())
            })
            .collect()
    }
}

/// The covariance `(JᵀJ)⁻¹` over its well-determined directions, and for each column
/// whether it lies in a direction with no curvature (infinite variance).
fn covariance(j: &[Vec<f64>]) -> (Vec<Vec<f64>>, Vec<bool>) {
    let r = vec![0.0; j.len()];
    let (jtj, _) = solve::normal_equations(j, &r);
    let p = jtj.len();
    let (values, vectors) = solve::symmetric_eigen(jtj);
    let top = values.iter().copied().fold(0.0, f64::max);
    let mut cov = vec![vec![0.0; p]; p];
    let mut unconstrained = vec![false; p];
    for (lambda, v) in values.iter().zip(&vectors) {
        if *lambda > 1e-10 * top && *lambda > 0.0 {
            for a in 0..p {
                for b in 0..p {
                    cov[a][b] += v[a] * v[b] / lambda;
                }
            }
        } else {
            for (a, flag) in unconstrained.iter_mut().enumerate() {
                // Any share of a direction the data do not see: along it the value is
                // bounded only by the ranges.
                if v[a].abs() > 1e-3 {
                    *flag = true;
                }
            }
        }
    }
    (cov, unconstrained)
}

/// The effective number of independent samples among `n` whose errors have lag-one
/// autocorrelation `rho` (a first-order autoregressive error): `n (1 − ρ) / (1 + ρ)`, at
/// least 1; a negative `ρ` counts as 0 (never more samples than there are).
fn effective(n: usize, rho: f64) -> f64 {
    let p = rho.clamp(0.0, 0.999);
    (n as f64 * (1.0 - p) / (1.0 + p)).max(1.0)
}

fn rms(xs: &[f64]) -> f64 {
    if xs.is_empty() {
        return 0.0;
    }
    (xs.iter().map(|x| x * x).sum::<f64>() / xs.len() as f64).sqrt()
}

fn sample_std(xs: &[f64]) -> f64 {
    if xs.len() < 2 {
        return 0.0;
    }
    let mean = xs.iter().sum::<f64>() / xs.len() as f64;
    (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (xs.len() - 1) as f64).sqrt()
}

fn check(parameters: &[Bounded], data: &FitData, s: &FitSettings) -> Result<(), ValidationError> {
    if parameters.is_empty() {
        return Err(ValidationError::new(
            "fit.vary",
            0.0,
            "at least one parameter",
        ));
    }
    for (i, b) in parameters.iter().enumerate() {
        if !(b.lower.is_finite() && b.upper.is_finite() && b.upper > b.lower) {
            return Err(ValidationError::new(
                format!("fit.vary.{}.upper", i + 1),
                b.upper,
                format!("finite bounds with upper > lower ({})", b.lower),
            ));
        }
    }
    let records = data.thrust.as_ref().map_or(0, |t| t.records.len());
    if data.figures.is_empty() && records == 0 {
        return Err(ValidationError::new(
            "fit.data",
            0.0,
            "at least one observed figure or thrust record",
        ));
    }
    for (i, o) in data.figures.iter().enumerate() {
        if !o.value.is_finite() {
            return Err(ValidationError::new(
                format!("fit.observed.{}.{}", i + 1, o.figure.name()),
                o.value,
                "a finite value",
            ));
        }
        if !(o.sd.is_finite() && o.sd > 0.0) {
            return Err(ValidationError::new(
                format!("fit.observed.{}.sd", i + 1),
                o.sd,
                "a standard deviation > 0",
            ));
        }
    }
    if let Some(t) = &data.thrust {
        for (field, v) in [
            ("fit.threshold_n", t.threshold_n),
            (
                "fit.start_threshold_n",
                t.start_threshold_n.unwrap_or(t.threshold_n),
            ),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ValidationError::new(field, v, "a finite number > 0 N"));
            }
        }
        let sds = match t.compare {
            ThrustCompare::Curve { sd_n } => vec![("fit.thrust_sd_n", sd_n)],
            ThrustCompare::Metrics {
                impulse_sd_n_s,
                burn_time_sd_s,
            } => vec![
                ("fit.impulse_sd_n_s", impulse_sd_n_s),
                ("fit.burn_time_sd_s", burn_time_sd_s),
            ],
        };
        for (field, sd) in sds {
            if let Some(v) = sd {
                if !(v.is_finite() && v > 0.0) {
                    return Err(ValidationError::new(field, v, "a standard deviation > 0"));
                }
            }
        }
    }
    if s.max_iterations == 0 {
        return Err(ValidationError::new(
            "fit.max_iterations",
            0.0,
            "at least 1",
        ));
    }
    if !(s.tolerance.is_finite() && s.tolerance > 0.0 && s.tolerance < 1.0) {
        return Err(ValidationError::new(
            "fit.tolerance",
            s.tolerance,
            "a number > 0 and < 1",
        ));
    }
    if !(s.step.is_finite() && s.step > 0.0 && s.step <= 0.1) {
        return Err(ValidationError::new(
            "fit.step",
            s.step,
            "a fraction of the range > 0 and <= 0.1",
        ));
    }
    if s.bootstrap > MAX_BOOTSTRAP {
        return Err(ValidationError::new(
            "fit.bootstrap",
            s.bootstrap as f64,
            format!("at most {MAX_BOOTSTRAP} replicates"),
        ));
    }
    if s.bootstrap > 0 && records < 2 {
        return Err(ValidationError::new(
            "fit.bootstrap",
            s.bootstrap as f64,
            "0: a bootstrap over the records needs two records or more",
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests;
