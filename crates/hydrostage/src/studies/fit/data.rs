//! What a fit takes and what it gives: the observations, the settings and their checks,
//! and the fitted parameters with their residuals.

use super::super::figure::Figure;
use super::super::optimize::Bounded;
use super::super::scenario::Scenario;
use super::super::variable::Variable;
use crate::error::ValidationError;
use crate::measured::{Processed, ThrustMetrics};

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

impl From<Processed> for MeasuredCurve {
    /// A processed record's curve, under the record's name.
    fn from(p: Processed) -> Self {
        Self {
            name: p.name,
            time_s: p.time_s,
            thrust_n: p.thrust_n,
        }
    }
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

impl FitData {
    /// Whether the thrust records are compared along their curves (each with a shift).
    pub(super) fn curve(&self) -> bool {
        matches!(
            self.thrust,
            Some(ThrustData {
                compare: ThrustCompare::Curve { .. },
                ..
            })
        )
    }
}

/// Checks the parameters, the data and the settings before anything flies.
///
/// # Errors
/// The first value out of its range, named (`fit.vary.1.upper`, `fit.observed.1.sd`, ...).
pub(super) fn check(
    parameters: &[Bounded],
    data: &FitData,
    s: &FitSettings,
) -> Result<(), ValidationError> {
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
