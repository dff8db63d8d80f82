//! The inverse of a first-order high-pass signal chain (an AC-coupled amplifier), and the
//! fit of its time constant from the recovery after a burn.
//!
//! A first-order high-pass with time constant τ turns the true signal `x` into `y` with
//! `dy/dt = dx/dt - y/τ` (transfer function `sτ / (1 + sτ)`). Integrating from a time
//! `t0` where both are at rest (`x(t0) = y(t0) = 0`, the quiet stretch before a firing,
//! once zeroed) gives the exact inverse
//!
//! ```text
//! x(t) = y(t) + (1/τ) ∫_{t0}^{t} y(t') dt'
//! ```
//!
//! After a pulse that ends at `t_e`, `dx/dt = 0` and the output decays as
//! `y(t) = y(t_e) e^{-(t - t_e)/τ}`: a pulse of positive thrust leaves a negative
//! undershoot that recovers exponentially with the chain's own τ, which is what
//! [`fit_recovery`] measures.

use super::curve::{cumulative, moving_mean};
use crate::error::ValidationError;

/// `y` corrected for a first-order high-pass of time constant `time_constant_s`:
/// `x = y + (1/τ) ∫_{t[from]}^{t} y`, the integral by trapezoids from sample `from` (where
/// the signal is at rest); samples before `from` are returned as they are.
///
/// # Errors
/// `high_pass.time_constant_s` not finite and > 0.
pub fn undo_high_pass(
    time_s: &[f64],
    y: &[f64],
    time_constant_s: f64,
    from: usize,
) -> Result<Vec<f64>, ValidationError> {
    if !(time_constant_s.is_finite() && time_constant_s > 0.0) {
        return Err(ValidationError::new(
            "high_pass.time_constant_s",
            time_constant_s,
            "a finite number > 0 s",
        ));
    }
    let from = from.min(time_s.len());
    let c = cumulative(&time_s[from..], &y[from..]);
    let mut x = y.to_vec();
    for (xi, (yi, ci)) in x[from..].iter_mut().zip(y[from..].iter().zip(&c)) {
        *xi = yi + ci / time_constant_s;
    }
    Ok(x)
}

/// The time constant read from a recovery, and where it was read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecoveryFit {
    /// The fitted time constant, s.
    pub time_constant_s: f64,
    /// The fit window's start, s (the curve's own time).
    pub from_s: f64,
    /// The fit window's end, s.
    pub to_s: f64,
    /// The undershoot's depth at its deepest (of the smoothed signal), N, > 0.
    pub depth_n: f64,
    /// Samples in the fit window.
    pub samples: usize,
}

/// The share of the undershoot's depth where the fit window ends: above it the recovery
/// stands well clear of the noise (a 20 % tail of a 20 N undershoot is 4 N, against a zeroed
/// load cell's few tenths of a newton), and the window still spans 1.6 τ.
pub const FIT_DOWN_TO: f64 = 0.2;

/// Fits the time constant of the exponential recovery of `y` after a burn: `y` is smoothed
/// by a centred moving mean of `smooth_s` (a moving mean of an exponential is the same
/// exponential, scaled, so τ is unchanged, and the stand's ringing is averaged out); the
/// deepest point of the smoothed signal after its peak, both within `[start_s, start_s +
/// search_s]`, is the undershoot; the window runs from one smoothing width after it to where
/// the undershoot has recovered to [`FIT_DOWN_TO`] of its depth; and `ln(-y)` is fitted by
/// least squares with a line of slope `-1/τ` (the logarithm makes the exponential linear, and
/// staying above a fifth of the depth keeps the noise's bias on the logarithm small).
///
/// `noise_n` is the zeroed signal's noise (its standard deviation at rest): the undershoot
/// must be deeper than five times it and than 1 % of the peak.
///
/// # Errors
/// No undershoot deep enough (`high_pass`, the depth found), or a window with fewer than
/// ten samples or no decay (`high_pass.fit`, the samples or the slope).
pub fn fit_recovery(
    time_s: &[f64],
    y: &[f64],
    start_s: f64,
    search_s: f64,
    smooth_s: f64,
    noise_n: f64,
) -> Result<RecoveryFit, ValidationError> {
    let s = moving_mean(time_s, y, smooth_s);
    let lo = time_s.partition_point(|&t| t < start_s);
    let hi = time_s.partition_point(|&t| t <= start_s + search_s);
    let argmax = (lo..hi).max_by(|&i, &j| s[i].total_cmp(&s[j]));
    let argmin = argmax.and_then(|p| (p..hi).min_by(|&i, &j| s[i].total_cmp(&s[j])));
    let (Some(peak), Some(deepest)) = (argmax, argmin) else {
        return Err(ValidationError::new(
            "high_pass",
            0.0,
            "a record with samples after the start (the fit of the time constant needs a burn and its recovery)",
        ));
    };
    let depth_n = -s[deepest];
    let needed = (5.0 * noise_n).max(0.01 * s[peak]);
    if depth_n <= needed {
        return Err(ValidationError::new(
            "high_pass",
            depth_n,
            format!(
                "an undershoot after the burn deeper than {needed:.3} N (five times the noise, \
                 1 % of the peak) to fit the time constant from; this record has none, so its \
                 signal chain is not a high-pass: use high_pass = none or a given time constant"
            ),
        ));
    }
    let from_s = time_s[deepest] + smooth_s;
    let first = time_s.partition_point(|&t| t < from_s);
    let last = (first..time_s.len())
        .find(|&i| -s[i] < FIT_DOWN_TO * depth_n)
        .unwrap_or(time_s.len());
    let samples = last.saturating_sub(first);
    if samples < 10 {
        return Err(ValidationError::new(
            "high_pass.fit",
            samples as f64,
            "at least 10 samples in the recovery (the record ends too soon after the burn)",
        ));
    }
    // Least squares of ln(-s) = a + b t, with t taken from the window's start.
    let t0 = time_s[first];
    let n = samples as f64;
    let (mut st, mut sl, mut stt, mut stl) = (0.0, 0.0, 0.0, 0.0);
    for i in first..last {
        let t = time_s[i] - t0;
        let l = (-s[i]).ln();
        st += t;
        sl += l;
        stt += t * t;
        stl += t * l;
    }
    let slope = (n * stl - st * sl) / (n * stt - st * st);
    if !(slope.is_finite() && slope < 0.0) {
        return Err(ValidationError::new(
            "high_pass.fit",
            slope,
            "a recovery that decays (a negative slope of ln(-thrust) in 1/s)",
        ));
    }
    Ok(RecoveryFit {
        time_constant_s: -1.0 / slope,
        from_s: t0,
        to_s: time_s[last - 1],
        depth_n,
        samples,
    })
}
