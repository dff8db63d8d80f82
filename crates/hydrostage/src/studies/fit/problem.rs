//! The least-squares problem: the records made ready, one flight (and static test) per
//! point of the parameters, its residuals weighted, their weights, and the bootstrap.

use std::sync::atomic::{AtomicUsize, Ordering};

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::super::scenario::Scenario;
use super::super::thrust::thrust_test;
use super::super::variable::Variable;
use super::super::{PointError, StudyError};
use super::data::{FitData, FitSettings, ThrustCompare, ThrustData, ThrustWeights};
use super::solve;
use crate::error::ValidationError;
use crate::measured::{cumulative, integral_to, value_at, ThrustMetrics};

/// A record made ready: its figures and its samples as offsets from its start.
#[derive(Debug, Clone)]
pub(super) struct Prepared {
    pub(super) name: String,
    pub(super) metrics: ThrustMetrics,
    /// `(t − start, thrust)` for the samples inside the burn.
    pub(super) window: Vec<(f64, f64)>,
    /// The record's median sample spacing, s.
    pub(super) spacing_s: f64,
}

pub(super) fn prepare(t: &ThrustData) -> Result<Vec<Prepared>, StudyError> {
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
pub(super) struct Flown {
    pub(super) figures: Vec<f64>,
    /// The predicted thrust curve: times, thrust, its figures.
    pub(super) curve: Option<(Vec<f64>, Vec<f64>, ThrustMetrics)>,
}

/// What the model predicts at one point, before weighting.
#[derive(Debug, Clone)]
pub(super) struct Prediction {
    pub(super) figures: Vec<f64>,
    /// The predicted curve's own figures.
    pub(super) metrics: Option<ThrustMetrics>,
    /// Per record: prediction − record at each sample of its window, N.
    pub(super) curve_errors: Vec<Vec<f64>>,
}

pub(super) struct Problem<'a> {
    pub(super) base: &'a Scenario,
    pub(super) vars: &'a [Variable],
    /// Every coordinate's range: the parameters', then (curve comparison) each record's
    /// shift.
    pub(super) bounds: Vec<(f64, f64)>,
    pub(super) data: &'a FitData,
    pub(super) records: &'a [Prepared],
    pub(super) evaluations: AtomicUsize,
}

impl Problem<'_> {
    pub(super) fn values(&self, u: &[f64]) -> Vec<f64> {
        u.iter()
            .zip(&self.bounds)
            .map(|(&c, &(lo, hi))| (lo * (1.0 - c) + hi * c).clamp(lo, hi))
            .collect()
    }

    /// Flies the model's parameters `u[..vars.len()]`.
    pub(super) fn fly(&self, u: &[f64]) -> Result<Flown, StudyError> {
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
    pub(super) fn read(&self, flown: &Flown, u: &[f64]) -> Result<Prediction, StudyError> {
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
    pub(super) fn scan_shifts(&self, u: &mut [f64]) -> Result<(), StudyError> {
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

    pub(super) fn predict(&self, u: &[f64]) -> Result<Prediction, StudyError> {
        self.read(&self.fly(u)?, u)
    }

    /// The whitened residuals of a prediction; `picks` the records to use (with
    /// repetition, for the bootstrap), all of them once when `None`.
    pub(super) fn whiten(
        &self,
        p: &Prediction,
        w: &ThrustWeights,
        picks: Option<&[usize]>,
    ) -> Vec<f64> {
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
    pub(super) fn residuals(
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

    pub(super) fn initial_weights(
        &self,
        at_start: &Prediction,
    ) -> Result<ThrustWeights, StudyError> {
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
    pub(super) fn refit_weights(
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
    pub(super) fn autocorrelations(&self, p: &Prediction) -> Vec<f64> {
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
    pub(super) fn inflate_curve_rows(&self, j: &[Vec<f64>], rho: &[f64]) -> Vec<Vec<f64>> {
        let mut out = j.to_vec();
        if !self.data.curve() {
            return out;
        }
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
    pub(super) fn bootstrap(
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

/// The effective number of independent samples among `n` whose errors have lag-one
/// autocorrelation `rho` (a first-order autoregressive error): `n (1 − ρ) / (1 + ρ)`, at
/// least 1; a negative `ρ` counts as 0 (never more samples than there are).
pub(super) fn effective(n: usize, rho: f64) -> f64 {
    let p = rho.clamp(0.0, 0.999);
    (n as f64 * (1.0 - p) / (1.0 + p)).max(1.0)
}

pub(super) fn rms(xs: &[f64]) -> f64 {
    if xs.is_empty() {
        return 0.0;
    }
    (xs.iter().map(|x| x * x).sum::<f64>() / xs.len() as f64).sqrt()
}

pub(super) fn sample_std(xs: &[f64]) -> f64 {
    if xs.len() < 2 {
        return 0.0;
    }
    let mean = xs.iter().sum::<f64>() / xs.len() as f64;
    (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (xs.len() - 1) as f64).sqrt()
}
