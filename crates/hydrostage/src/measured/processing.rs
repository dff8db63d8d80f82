//! Turning a raw record into a thrust curve, with every choice a setting the user sees:
//! the zero, the start, the high-pass correction, the baseline and the moving average.
//!
//! The steps, in order: subtract the zero (the mean of a quiet stretch before the firing);
//! find the start (the zeroed thrust first reaching `start_threshold_n`, interpolated) and
//! put the time's origin there; undo a first-order high-pass (given or fitted, see
//! `high_pass.rs`); subtract the baseline; smooth a copy with the moving average.

use super::curve::moving_mean;
use super::high_pass::{fit_recovery, undo_high_pass, RecoveryFit};
use super::metrics::ThrustMetrics;
use super::record::ThrustRecord;
use crate::error::ValidationError;

/// Where the zero is measured: a quiet stretch before the firing, in the record's time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Zero {
    /// The record's first `first_s` seconds.
    Auto {
        /// The length of the stretch, s.
        first_s: f64,
    },
    /// A given window of the record's time.
    Window {
        /// Its start, s.
        from_s: f64,
        /// Its end, s.
        to_s: f64,
    },
}

/// What is subtracted after the zero, for a signal whose level after the burn is not the
/// level before it (a DC-coupled load cell that keeps an offset). The post-burn level is
/// the mean over `Processing::post_burn_s`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Baseline {
    /// Nothing.
    None,
    /// The post-burn level, everywhere.
    Constant,
    /// A line from zero at the start to the post-burn level where the burn ends (the last
    /// sample before the post-burn window whose thrust stands `end_threshold_n` above the
    /// post-burn level), then that level.
    LinearToPostBurn,
}

/// A correction for a first-order high-pass (AC-coupled) signal chain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HighPass {
    /// The chain is DC-coupled: nothing to undo.
    None,
    /// Undo a high-pass of this time constant.
    Given {
        /// τ, s.
        time_constant_s: f64,
    },
    /// Fit τ from the undershoot's recovery after the burn (see
    /// [`fit_recovery`](super::fit_recovery)) and undo it.
    Fitted {
        /// How long after the start the peak and the undershoot are looked for, s.
        search_s: f64,
    },
}

impl HighPass {
    /// [`HighPass::Fitted`] looking 1.5 s after the start: several time constants of the
    /// AC-coupled records' 0.3 s and several burns of a bottle rocket's.
    pub const FITTED: Self = Self::Fitted { search_s: 1.5 };
}

/// The processing settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Processing {
    /// Where the zero is measured.
    pub zero: Zero,
    /// The zeroed thrust that marks the start, N.
    pub start_threshold_n: f64,
    /// The thrust the burn ends below (for good), N: [`Processed::metrics`] reads with it.
    pub end_threshold_n: f64,
    /// The baseline.
    pub baseline: Baseline,
    /// The window where the post-burn level is measured, s after the start.
    pub post_burn_s: (f64, f64),
    /// The width of the centred moving mean of [`Processed::smoothed_n`], s (0: none).
    pub moving_average_s: f64,
    /// The high-pass correction.
    pub high_pass: HighPass,
}

impl Default for Processing {
    /// The zero over the first 0.25 s (every fixture's firing starts after 0.5 s), start
    /// and end at 5 N (some 20 times the zeroed load cell's noise, 2–3 % of a 2 L bottle's
    /// peak), no baseline, the post-burn level 1–2 s after the start (a 2 L bottle burns for
    /// under 0.5 s), a 20 ms moving mean, no high-pass correction.
    fn default() -> Self {
        Self {
            zero: Zero::Auto { first_s: 0.25 },
            start_threshold_n: 5.0,
            end_threshold_n: 5.0,
            baseline: Baseline::None,
            post_burn_s: (1.0, 2.0),
            moving_average_s: 0.02,
            high_pass: HighPass::None,
        }
    }
}

/// The baseline as applied.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaselineUsed {
    /// Which baseline.
    pub kind: Baseline,
    /// The post-burn level, N (after the zero and the high-pass correction); `None` without
    /// a baseline.
    pub post_burn_level_n: Option<f64>,
    /// Where the linear baseline reaches the post-burn level, s after the start.
    pub ramp_end_s: Option<f64>,
}

/// The high-pass correction as applied.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HighPassUsed {
    /// The time constant undone, s; `None` without a correction.
    pub time_constant_s: Option<f64>,
    /// The fit it came from, when fitted (times in the aligned time).
    pub fit: Option<RecoveryFit>,
}

/// A processed record: the thrust curve and every value the processing chose.
#[derive(Debug, Clone, PartialEq)]
pub struct Processed {
    /// The record's name.
    pub name: String,
    /// Time since the start, s (negative before it).
    pub time_s: Vec<f64>,
    /// Thrust after the zero, the high-pass correction and the baseline, N.
    pub thrust_n: Vec<f64>,
    /// `thrust_n` smoothed by the moving mean, N.
    pub smoothed_n: Vec<f64>,
    /// The start, in the record's time, s.
    pub start_s: f64,
    /// The zero subtracted, N (the raw mean over the zero window).
    pub zero_n: f64,
    /// The zero window, in the record's time, s.
    pub zero_window_s: (f64, f64),
    /// The standard deviation of the zeroed thrust over the zero window, N.
    pub noise_n: f64,
    /// The baseline as applied.
    pub baseline: BaselineUsed,
    /// The high-pass correction as applied.
    pub high_pass: HighPassUsed,
    /// The settings.
    pub settings: Processing,
}

impl Processed {
    /// The processed curve's figures, the burn read from `settings.start_threshold_n` to
    /// `settings.end_threshold_n`.
    ///
    /// # Errors
    /// A curve that never reaches the threshold (`curve.thrust_n`).
    pub fn metrics(&self) -> Result<ThrustMetrics, ValidationError> {
        ThrustMetrics::between(
            &self.time_s,
            &self.thrust_n,
            self.settings.start_threshold_n,
            self.settings.end_threshold_n,
        )
    }
}

fn positive(field: &str, value: f64, unit: &str) -> Result<(), ValidationError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ValidationError::new(
            field,
            value,
            format!("a finite number > 0 {unit}"),
        ))
    }
}

fn check(settings: &Processing) -> Result<(), ValidationError> {
    match settings.zero {
        Zero::Auto { first_s } => positive("processing.zero.first_s", first_s, "s")?,
        Zero::Window { from_s, to_s } => {
            if !from_s.is_finite() {
                return Err(ValidationError::new(
                    "processing.zero.from_s",
                    from_s,
                    "a finite time in s",
                ));
            }
            if !(to_s.is_finite() && to_s > from_s) {
                return Err(ValidationError::new(
                    "processing.zero.to_s",
                    to_s,
                    format!("a finite time after processing.zero.from_s ({from_s} s)"),
                ));
            }
        }
    }
    positive(
        "processing.start_threshold_n",
        settings.start_threshold_n,
        "N",
    )?;
    positive("processing.end_threshold_n", settings.end_threshold_n, "N")?;
    let (a, b) = settings.post_burn_s;
    positive("processing.post_burn_s.0", a, "s")?;
    if !(b.is_finite() && b > a) {
        return Err(ValidationError::new(
            "processing.post_burn_s.1",
            b,
            format!("a finite time after processing.post_burn_s.0 ({a} s)"),
        ));
    }
    let w = settings.moving_average_s;
    if !(w.is_finite() && w >= 0.0) {
        return Err(ValidationError::new(
            "processing.moving_average_s",
            w,
            "a finite number >= 0 s",
        ));
    }
    match settings.high_pass {
        HighPass::None => {}
        HighPass::Given { time_constant_s } => {
            positive("processing.high_pass.time_constant_s", time_constant_s, "s")?
        }
        HighPass::Fitted { search_s } => {
            positive("processing.high_pass.search_s", search_s, "s")?;
        }
    }
    Ok(())
}

/// The indices `[lo, hi)` of the samples of `t` within `[from, to]`; at least two, or an
/// error naming `field`.
fn window(t: &[f64], from: f64, to: f64, field: &str) -> Result<(usize, usize), ValidationError> {
    let lo = t.partition_point(|&x| x < from);
    let hi = t.partition_point(|&x| x <= to);
    if hi < lo + 2 {
        return Err(ValidationError::new(
            field,
            from,
            format!(
                "a window holding at least 2 samples of the record ({} s to {} s)",
                t[0],
                t[t.len() - 1]
            ),
        ));
    }
    Ok((lo, hi))
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Processes `record` with `settings` (see the module's steps).
///
/// # Errors
/// A setting out of range (`processing.…`, its value), a zero or post-burn window with
/// fewer than two samples, a record that never reaches the start threshold after its zero
/// window (`processing.start_threshold_n`, the largest zeroed thrust), and the fit's
/// errors (`high_pass`, `high_pass.fit`).
pub fn process(record: &ThrustRecord, settings: &Processing) -> Result<Processed, ValidationError> {
    check(settings)?;
    let t = record.time_s();
    let raw = record.thrust_n();
    let zero_window_s = match settings.zero {
        Zero::Auto { first_s } => (t[0], t[0] + first_s),
        Zero::Window { from_s, to_s } => (from_s, to_s),
    };
    let field = match settings.zero {
        Zero::Auto { .. } => "processing.zero.first_s",
        Zero::Window { .. } => "processing.zero.from_s",
    };
    let (z0, z1) = window(t, zero_window_s.0, zero_window_s.1, field)?;
    let zero_n = mean(&raw[z0..z1]);
    let zeroed: Vec<f64> = raw.iter().map(|v| v - zero_n).collect();
    let noise_n = (zeroed[z0..z1].iter().map(|v| v * v).sum::<f64>() / (z1 - z0) as f64).sqrt();

    let threshold = settings.start_threshold_n;
    let Some(first) = (z1..t.len()).find(|&i| zeroed[i] >= threshold) else {
        let largest = zeroed[z1..]
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        return Err(ValidationError::new(
            "processing.start_threshold_n",
            threshold,
            format!(
                "a threshold the zeroed thrust reaches after the zero window (it reaches \
                 {largest:.3} N after {} s)",
                zero_window_s.1
            ),
        ));
    };
    let start_s = if first == 0 {
        t[0]
    } else {
        let (f0, f1) = (zeroed[first - 1], zeroed[first]);
        t[first - 1] + (threshold - f0) / (f1 - f0) * (t[first] - t[first - 1])
    };
    let time_s: Vec<f64> = t.iter().map(|x| x - start_s).collect();

    let (thrust, high_pass) = match settings.high_pass {
        HighPass::None => (
            zeroed,
            HighPassUsed {
                time_constant_s: None,
                fit: None,
            },
        ),
        HighPass::Given { time_constant_s } => (
            undo_high_pass(&time_s, &zeroed, time_constant_s, z0)?,
            HighPassUsed {
                time_constant_s: Some(time_constant_s),
                fit: None,
            },
        ),
        HighPass::Fitted { search_s } => {
            let fit = fit_recovery(
                &time_s,
                &zeroed,
                0.0,
                search_s,
                settings.moving_average_s,
                noise_n,
            )?;
            (
                undo_high_pass(&time_s, &zeroed, fit.time_constant_s, z0)?,
                HighPassUsed {
                    time_constant_s: Some(fit.time_constant_s),
                    fit: Some(fit),
                },
            )
        }
    };

    let (thrust_n, baseline) = match settings.baseline {
        Baseline::None => (
            thrust,
            BaselineUsed {
                kind: Baseline::None,
                post_burn_level_n: None,
                ramp_end_s: None,
            },
        ),
        kind @ (Baseline::Constant | Baseline::LinearToPostBurn) => {
            let (a, b) = settings.post_burn_s;
            let (p0, p1) = window(&time_s, a, b, "processing.post_burn_s.0")?;
            let level = mean(&thrust[p0..p1]);
            if kind == Baseline::Constant {
                (
                    thrust.iter().map(|v| v - level).collect(),
                    BaselineUsed {
                        kind,
                        post_burn_level_n: Some(level),
                        ramp_end_s: None,
                    },
                )
            } else {
                let start = time_s.partition_point(|&x| x < 0.0);
                let end = (start..p0)
                    .rev()
                    .find(|&i| thrust[i] - level >= settings.end_threshold_n)
                    .map_or(0.0, |i| time_s[i]);
                let line = |x: f64| {
                    if x <= 0.0 {
                        0.0
                    } else if x >= end {
                        level
                    } else {
                        level * x / end
                    }
                };
                (
                    thrust
                        .iter()
                        .zip(&time_s)
                        .map(|(v, &x)| v - line(x))
                        .collect(),
                    BaselineUsed {
                        kind,
                        post_burn_level_n: Some(level),
                        ramp_end_s: Some(end),
                    },
                )
            }
        }
    };
    let smoothed_n = moving_mean(&time_s, &thrust_n, settings.moving_average_s);
    Ok(Processed {
        name: record.name().to_owned(),
        time_s,
        thrust_n,
        smoothed_n,
        start_s,
        zero_n,
        zero_window_s,
        noise_n,
        baseline,
        high_pass,
        settings: *settings,
    })
}
