//! What a fit says of its parameters: their covariance from the Jacobian, their standard
//! deviations and correlations, and which of them the data cannot determine.

use super::super::optimize::Bounded;
use super::super::variable::Variable;
use super::data::{FittedParameter, CORRELATION_WARNING};
use super::solve;

/// The parameters as reported, with their correlations.
pub(super) struct Report {
    pub(super) parameters: Vec<FittedParameter>,
    pub(super) correlation: Vec<Vec<f64>>,
    /// Whether a pair is correlated beyond [`CORRELATION_WARNING`].
    pub(super) correlated: bool,
    pub(super) warnings: Vec<String>,
}

/// Reports `vars` (with their `bounds` and `start` values) at the normalised point `u`:
/// the coordinates `free` were fitted (the parameters' first, then any records' shifts),
/// the `blind` ones held at their start; `jacobian` is the whitened Jacobian over `free`
/// at `u`, its curve rows already cut to their effective samples. See the module docs for
/// when a parameter is not identifiable.
pub(super) fn report(
    vars: &[Variable],
    bounds: &[Bounded],
    start: &[f64],
    u: &[f64],
    free: &[usize],
    blind: &[bool],
    jacobian: &[Vec<f64>],
) -> Report {
    let (cov, unconstrained) = covariance(jacobian);
    let n = vars.len();
    let mut std_u = vec![f64::NAN; u.len()];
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
    let mut parameters = Vec::with_capacity(n);
    for (i, (v, b)) in vars.iter().zip(bounds).enumerate() {
        let range = b.upper - b.lower;
        let value = if blind[i] {
            start[i]
        } else {
            b.lower + u[i] * range
        };
        let at_bound = !blind[i] && (u[i] <= 1e-9 || u[i] >= 1.0 - 1e-9);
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
        parameters.push(FittedParameter {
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
    Report {
        parameters,
        correlation,
        correlated,
        warnings,
    }
}

/// The covariance `(JᵀJ)⁻¹` over its well-determined directions, and for each column
/// whether it lies in a direction with no curvature (infinite variance).
pub(super) fn covariance(j: &[Vec<f64>]) -> (Vec<Vec<f64>>, Vec<bool>) {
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
