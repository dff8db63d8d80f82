//! What is read from any thrust curve (measured or predicted): impulse, burn time, peaks,
//! mean thrust; and the comparison of two curves aligned at their starts.

use super::curve::{self, cumulative, integral_to, value_at};
use crate::error::ValidationError;

/// The width of the moving mean behind [`ThrustMetrics::peak_thrust_20ms_n`], s: long
/// enough to average out a test stand's ringing (100–200 Hz, two to four periods), short
/// against a water rocket's burn (0.1–0.5 s).
pub const PEAK_WINDOW_S: f64 = 0.02;

/// The figures of one thrust curve, read with a threshold: the burn starts where the
/// thrust first reaches `threshold_n` and ends where it falls below it for good (both
/// interpolated between samples).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrustMetrics {
    /// The threshold the burn ends at (and starts at, unless `start_threshold_n` differs), N.
    pub threshold_n: f64,
    /// The threshold the burn starts at, N.
    pub start_threshold_n: f64,
    /// When the burn starts, s (in the curve's own time).
    pub start_s: f64,
    /// The burn time: from the start to when the thrust falls below the threshold for
    /// good, s.
    pub burn_time_s: f64,
    /// Whether the thrust falls below the threshold before the curve ends (if not, the
    /// burn runs to the curve's last sample).
    pub burn_ended: bool,
    /// The total impulse over the burn, N·s.
    pub impulse_n_s: f64,
    /// The largest sampled thrust, N.
    pub peak_thrust_n: f64,
    /// The largest mean thrust over any [`PEAK_WINDOW_S`] (20 ms) window inside the curve, N.
    pub peak_thrust_20ms_n: f64,
    /// Impulse / burn time, N.
    pub mean_thrust_n: f64,
}

impl ThrustMetrics {
    /// The figures of the curve `thrust_n` (N) at `time_s` (s), the burn read with
    /// `threshold_n` (N).
    ///
    /// # Errors
    /// A curve that is not one (`curve.time_s`, `curve.thrust_n`: lengths, fewer than two
    /// samples, times not increasing, values not finite), `threshold_n` not finite and > 0
    /// (`threshold_n`), or a thrust that never reaches it (`curve.thrust_n`, its largest
    /// value).
    pub fn of(time_s: &[f64], thrust_n: &[f64], threshold_n: f64) -> Result<Self, ValidationError> {
        Self::read(time_s, thrust_n, threshold_n, threshold_n, "threshold_n")
    }

    /// As [`ThrustMetrics::of`], the burn starting where the thrust first reaches
    /// `start_threshold_n` and ending where it falls below `end_threshold_n` for good: a
    /// start threshold above a stand's disturbance before the release, with the end read
    /// low on the tail.
    ///
    /// # Errors
    /// As [`ThrustMetrics::of`], the thresholds named `start_threshold_n` and
    /// `end_threshold_n`.
    pub fn between(
        time_s: &[f64],
        thrust_n: &[f64],
        start_threshold_n: f64,
        end_threshold_n: f64,
    ) -> Result<Self, ValidationError> {
        if !(end_threshold_n.is_finite() && end_threshold_n > 0.0) {
            return Err(ValidationError::new(
                "end_threshold_n",
                end_threshold_n,
                "a finite number > 0 N",
            ));
        }
        Self::read(
            time_s,
            thrust_n,
            start_threshold_n,
            end_threshold_n,
            "start_threshold_n",
        )
    }

    fn read(
        time_s: &[f64],
        thrust_n: &[f64],
        start_n: f64,
        threshold_n: f64,
        start_field: &str,
    ) -> Result<Self, ValidationError> {
        curve::check("curve", time_s, thrust_n)?;
        if !(start_n.is_finite() && start_n > 0.0) {
            return Err(ValidationError::new(
                start_field,
                start_n,
                "a finite number > 0 N",
            ));
        }
        let (t, f) = (time_s, thrust_n);
        let peak = f.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let Some(first) = f.iter().position(|&v| v >= start_n) else {
            return Err(ValidationError::new(
                "curve.thrust_n",
                peak,
                format!("a thrust that reaches {start_field} = {start_n} N"),
            ));
        };
        let start_s = if first == 0 {
            t[0]
        } else {
            crossing(t, f, first - 1, start_n)
        };
        let last_above = f
            .iter()
            .rposition(|&v| v >= threshold_n)
            .unwrap_or(first)
            .max(first);
        let burn_ended = last_above + 1 < t.len();
        let end_s = if burn_ended {
            crossing(t, f, last_above, threshold_n)
        } else {
            t[t.len() - 1]
        };
        let c = cumulative(t, f);
        let impulse_n_s = integral_to(t, f, &c, end_s) - integral_to(t, f, &c, start_s);
        let burn_time_s = end_s - start_s;
        let peak_thrust_n = f[first..=last_above]
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        Ok(Self {
            threshold_n,
            start_threshold_n: start_n,
            start_s,
            burn_time_s,
            burn_ended,
            impulse_n_s,
            peak_thrust_n,
            peak_thrust_20ms_n: peak_window_mean(t, f, &c, PEAK_WINDOW_S),
            mean_thrust_n: if burn_time_s > 0.0 {
                impulse_n_s / burn_time_s
            } else {
                peak_thrust_n
            },
        })
    }
}

/// Where the interpolant crosses `level` between samples `i` and `i + 1` (one below, one
/// at or above it).
fn crossing(t: &[f64], f: &[f64], i: usize, level: f64) -> f64 {
    let s = (level - f[i]) / (f[i + 1] - f[i]);
    t[i] + s * (t[i + 1] - t[i])
}

/// The largest mean of the interpolant over a window of `width_s` inside the curve, the
/// windows starting or ending at every sample (the mean of the whole curve when it is
/// shorter than the window).
fn peak_window_mean(t: &[f64], f: &[f64], c: &[f64], width_s: f64) -> f64 {
    let (first, last) = (t[0], t[t.len() - 1]);
    if last - first <= width_s {
        return c[c.len() - 1] / (last - first);
    }
    let mean = |a: f64| (integral_to(t, f, c, a + width_s) - integral_to(t, f, c, a)) / width_s;
    t.iter()
        .flat_map(|&ti| [ti, ti - width_s])
        .filter(|&a| a >= first && a + width_s <= last)
        .map(mean)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Two thrust curves side by side, aligned at their starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Comparison {
    /// The reference curve's figures (a prediction, or the first record).
    pub reference: ThrustMetrics,
    /// The other curve's figures.
    pub other: ThrustMetrics,
    /// The length of the window the error is taken over: from the aligned start to the
    /// later of the two burns' ends, s.
    pub window_s: f64,
    /// The root-mean-square difference of the two thrusts over that window, N.
    pub rms_error_n: f64,
}

/// Compares two curves `(time_s, thrust_n)`, each read with `threshold_n` and shifted so
/// that its burn starts at 0: the RMS of their difference from the start to the later burn
/// end. A curve has no thrust outside its samples.
///
/// The difference of two piecewise-linear curves is piecewise linear on the union of their
/// sample times, so the mean square is integrated exactly on that grid.
///
/// # Errors
/// As [`ThrustMetrics::of`] for either curve, the field named `reference.` or `other.`.
pub fn compare(
    reference: (&[f64], &[f64]),
    other: (&[f64], &[f64]),
    threshold_n: f64,
) -> Result<Comparison, ValidationError> {
    compare_between(reference, other, threshold_n, threshold_n)
}

/// As [`compare`], each burn read from `start_threshold_n` to `end_threshold_n`
/// ([`ThrustMetrics::between`]).
///
/// # Errors
/// As [`ThrustMetrics::between`] for either curve, the field named `reference.` or `other.`.
pub fn compare_between(
    reference: (&[f64], &[f64]),
    other: (&[f64], &[f64]),
    start_threshold_n: f64,
    end_threshold_n: f64,
) -> Result<Comparison, ValidationError> {
    fn named(what: &'static str) -> impl Fn(ValidationError) -> ValidationError {
        move |e| ValidationError::new(e.field.replacen("curve", what, 1), e.value, e.allowed)
    }
    let read = |c: (&[f64], &[f64])| {
        if start_threshold_n == end_threshold_n {
            ThrustMetrics::of(c.0, c.1, end_threshold_n)
        } else {
            ThrustMetrics::between(c.0, c.1, start_threshold_n, end_threshold_n)
        }
    };
    let a = read(reference).map_err(named("reference"))?;
    let b = read(other).map_err(named("other"))?;
    let window_s = a.burn_time_s.max(b.burn_time_s);
    let mut grid: Vec<f64> = reference
        .0
        .iter()
        .map(|&t| t - a.start_s)
        .chain(other.0.iter().map(|&t| t - b.start_s))
        .filter(|&t| t > 0.0 && t < window_s)
        .chain([0.0, window_s])
        .collect();
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    let diff = |x: f64| {
        value_at(reference.0, reference.1, x + a.start_s)
            - value_at(other.0, other.1, x + b.start_s)
    };
    let mut square = 0.0;
    let mut d0 = diff(grid[0]);
    for w in grid.windows(2) {
        let d1 = diff(w[1]);
        square += (w[1] - w[0]) * (d0 * d0 + d0 * d1 + d1 * d1) / 3.0;
        d0 = d1;
    }
    let rms_error_n = if window_s > 0.0 {
        (square / window_s).sqrt()
    } else {
        (diff(0.0)).abs()
    };
    Ok(Comparison {
        reference: a,
        other: b,
        window_s,
        rms_error_n,
    })
}
