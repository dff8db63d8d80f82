//! A thrust curve as the linear interpolant of its samples: its exact integrals, values
//! between samples and moving means. Callers pass validated curves (at least two samples,
//! times strictly increasing, values finite).

use super::record::{check_finite, check_times};
use crate::error::ValidationError;

/// Checks a curve given as two slices: equal lengths, at least two samples, times finite
/// and strictly increasing, thrust finite. The errors name `{what}.time_s` / `{what}.thrust_n`.
pub(crate) fn check(what: &str, time_s: &[f64], thrust_n: &[f64]) -> Result<(), ValidationError> {
    if time_s.len() != thrust_n.len() {
        return Err(ValidationError::new(
            format!("{what}.thrust_n"),
            thrust_n.len() as f64,
            format!("as many samples as {what}.time_s ({})", time_s.len()),
        ));
    }
    if time_s.len() < 2 {
        return Err(ValidationError::new(
            format!("{what}.time_s"),
            time_s.len() as f64,
            "at least 2 samples",
        ));
    }
    check_times(time_s, &format!("{what}.time_s"))?;
    check_finite(thrust_n, &format!("{what}.thrust_n"), "N")
}

/// `c[i]` = the integral of the interpolant from `t[0]` to `t[i]` (trapezoids).
pub(crate) fn cumulative(t: &[f64], f: &[f64]) -> Vec<f64> {
    let mut c = Vec::with_capacity(t.len());
    let mut sum = 0.0;
    c.push(0.0);
    for i in 1..t.len() {
        sum += 0.5 * (f[i] + f[i - 1]) * (t[i] - t[i - 1]);
        c.push(sum);
    }
    c
}

/// The index `i` of the segment `[t[i], t[i+1]]` that holds `x` (`t[0] <= x <= t[last]`).
fn segment(t: &[f64], x: f64) -> usize {
    t.partition_point(|&ti| ti <= x).clamp(1, t.len() - 1) - 1
}

/// The interpolant's value at `x`; zero outside `[t[0], t[last]]` (no sample, no thrust).
pub(crate) fn value_at(t: &[f64], f: &[f64], x: f64) -> f64 {
    let last = t.len() - 1;
    if x < t[0] || x > t[last] {
        return 0.0;
    }
    let i = segment(t, x);
    let s = (x - t[i]) / (t[i + 1] - t[i]);
    f[i] + s * (f[i + 1] - f[i])
}

/// The exact integral of the interpolant from `t[0]` to `x`, `x` clamped to the curve;
/// `c` is [`cumulative`]'s result.
pub(crate) fn integral_to(t: &[f64], f: &[f64], c: &[f64], x: f64) -> f64 {
    let last = t.len() - 1;
    if x <= t[0] {
        return 0.0;
    }
    if x >= t[last] {
        return c[last];
    }
    let i = segment(t, x);
    let h = x - t[i];
    let slope = (f[i + 1] - f[i]) / (t[i + 1] - t[i]);
    c[i] + f[i] * h + 0.5 * slope * h * h
}

/// The centred moving mean of width `width_s` at every sample: the interpolant's mean over
/// `[t - width/2, t + width/2]`, the window cut to the curve at its ends. A width of zero
/// gives the samples back.
pub(crate) fn moving_mean(t: &[f64], f: &[f64], width_s: f64) -> Vec<f64> {
    if width_s <= 0.0 {
        return f.to_vec();
    }
    let c = cumulative(t, f);
    let (first, last) = (t[0], t[t.len() - 1]);
    t.iter()
        .map(|&ti| {
            let a = (ti - 0.5 * width_s).max(first);
            let b = (ti + 0.5 * width_s).min(last);
            (integral_to(t, f, &c, b) - integral_to(t, f, &c, a)) / (b - a)
        })
        .collect()
}
