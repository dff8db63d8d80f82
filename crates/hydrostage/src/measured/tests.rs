//! Analytic cases: curves whose figures are known in closed form, a high-passed pulse in
//! closed form and its inverse, the fit of a known time constant.

use super::*;

const RATE_HZ: f64 = 1652.0;

/// `n` sample times at `RATE_HZ` from `t0`.
fn times(t0: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| t0 + i as f64 / RATE_HZ).collect()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

// ---- the record ------------------------------------------------------------------------

#[test]
fn a_record_refuses_what_is_not_a_curve() {
    let t = times(0.0, 10);
    let f = vec![1.0; 10];
    assert!(ThrustRecord::new("ok", t.clone(), f.clone()).is_ok());
    let e = ThrustRecord::new("short", t[..5].to_vec(), f[..5].to_vec()).unwrap_err();
    assert_eq!((e.field.as_str(), e.value), ("thrust_record.time_s", 5.0));
    let e = ThrustRecord::new("lengths", t.clone(), f[..9].to_vec()).unwrap_err();
    assert_eq!(e.field, "thrust_record.thrust_n");
    let mut back = t.clone();
    back[4] = back[3];
    let e = ThrustRecord::new("back", back, f.clone()).unwrap_err();
    assert_eq!(e.field, "thrust_record.time_s[4]");
    let mut nan = f.clone();
    nan[7] = f64::NAN;
    let e = ThrustRecord::new("nan", t.clone(), nan).unwrap_err();
    assert_eq!(e.field, "thrust_record.thrust_n[7]");
    let rec = ThrustRecord::new("ok", t, f).unwrap();
    let e = rec.clone().with_sample_rate_hz(0.0).unwrap_err();
    assert_eq!(e.field, "thrust_record.sample_rate_hz");
    let e = rec.clone().with_water_mass_kg(-1.0).unwrap_err();
    assert_eq!(e.field, "thrust_record.water_mass_kg");
    let e = rec.with_gauge_pressure_pa(f64::INFINITY).unwrap_err();
    assert_eq!(e.field, "thrust_record.gauge_pressure_pa");
}

// ---- metrics ---------------------------------------------------------------------------

/// A rectangle of `height` N from `t_on` to `t_off`, sampled at `RATE_HZ` over `[0, 1]` s
/// (the edges fall between samples: the interpolant ramps over one sample interval).
fn rectangle(height: f64, t_on: f64, t_off: f64) -> (Vec<f64>, Vec<f64>) {
    let t = times(0.0, RATE_HZ as usize);
    let f = t
        .iter()
        .map(|&x| {
            if (t_on..t_off).contains(&x) {
                height
            } else {
                0.0
            }
        })
        .collect();
    (t, f)
}

#[test]
fn metrics_of_a_rectangle_are_its_height_and_length() {
    // F = 100 N for T = 0.3 s; threshold 5 N. The interpolant's edges are ramps one sample
    // (dt = 1/1652 s) long, so the start and end each sit within dt of the true edges and
    // the impulse is F T within F dt = 0.061 N·s.
    let (f_n, t_on, t_off) = (100.0, 0.2, 0.5);
    let (t, f) = rectangle(f_n, t_on, t_off);
    let m = ThrustMetrics::of(&t, &f, 5.0).unwrap();
    let dt = 1.0 / RATE_HZ;
    assert!(close(m.start_s, t_on, dt), "{m:?}");
    assert!(close(m.burn_time_s, t_off - t_on, dt), "{m:?}");
    assert!(
        close(m.impulse_n_s, f_n * (t_off - t_on), f_n * dt),
        "{m:?}"
    );
    assert!(m.burn_ended);
    assert_eq!(m.peak_thrust_n, f_n);
    // A 20 ms window inside the flat top has mean F exactly.
    assert!(close(m.peak_thrust_20ms_n, f_n, 1e-9), "{m:?}");
    assert!(close(m.mean_thrust_n, f_n, f_n * 2.0 * dt / 0.3), "{m:?}");
}

#[test]
fn a_start_threshold_above_a_disturbance_starts_the_burn_at_the_pulse() {
    // The 100 N rectangle of 0.2..0.5 s, with a 10 N bump over 0.15..0.16 s before it (a
    // stand shaken before the release). Read above 5 N the burn starts at the bump; read
    // from 30 N up to 5 N down it starts at the pulse (within a sample, dt) and its end,
    // impulse and peak are the rectangle's (within F dt, as above).
    let (t, mut f) = rectangle(100.0, 0.2, 0.5);
    for (x, v) in t.iter().zip(f.iter_mut()) {
        if (0.15..0.16).contains(x) {
            *v = 10.0;
        }
    }
    let dt = 1.0 / RATE_HZ;
    let low = ThrustMetrics::of(&t, &f, 5.0).unwrap();
    assert!(close(low.start_s, 0.15, dt), "{low:?}");
    let m = ThrustMetrics::between(&t, &f, 30.0, 5.0).unwrap();
    assert!(
        close(m.start_s, 0.2, dt) && close(m.burn_time_s, 0.3, 2.0 * dt),
        "{m:?}"
    );
    assert!(close(m.impulse_n_s, 30.0, 100.0 * dt), "{m:?}");
    assert_eq!((m.start_threshold_n, m.threshold_n), (30.0, 5.0));
    // The same thresholds in `compare_between`: the curve against itself is no error.
    let c = compare_between((&t, &f), (&t, &f), 30.0, 5.0).unwrap();
    assert_eq!(c.rms_error_n, 0.0);
    let e = ThrustMetrics::between(&t, &f, 0.0, 5.0).unwrap_err();
    assert_eq!(e.field, "start_threshold_n");
    let e = ThrustMetrics::between(&t, &f, 30.0, f64::NAN).unwrap_err();
    assert_eq!(e.field, "end_threshold_n");
}

#[test]
fn metrics_of_a_triangle_follow_from_its_geometry() {
    // Rises linearly from 0 at t = 0.1 s to 200 N at 0.2 s, falls to 0 at 0.4 s. With a
    // threshold h = 10 N the burn runs where f >= h: from 0.1 + 0.1 h/200 to 0.4 - 0.2 h/200,
    // and its impulse is the triangle's area minus the two corner triangles below h. The
    // interpolant of a triangle sampled at 1652 Hz differs only in the sample interval at
    // the apex, where it cuts off at most peak × dt / 4 = 0.03 N·s of the 29.8 N·s: 2e-3
    // relative covers it.
    let t = times(0.0, 1000);
    let tri = |x: f64| {
        if (0.1..0.2).contains(&x) {
            200.0 * (x - 0.1) / 0.1
        } else if (0.2..0.4).contains(&x) {
            200.0 * (0.4 - x) / 0.2
        } else {
            0.0
        }
    };
    let f: Vec<f64> = t.iter().map(|&x| tri(x)).collect();
    let h = 10.0;
    let m = ThrustMetrics::of(&t, &f, h).unwrap();
    let start = 0.1 + 0.1 * h / 200.0;
    let end = 0.4 - 0.2 * h / 200.0;
    assert!(close(m.start_s, start, 1e-9), "{m:?}");
    assert!(close(m.burn_time_s, end - start, 1e-9), "{m:?}");
    let area = 0.5 * 200.0 * 0.3;
    let corners = 0.5 * h * (0.1 * h / 200.0) + 0.5 * h * (0.2 * h / 200.0);
    let expected = area - corners;
    assert!(
        close(m.impulse_n_s, expected, 2e-3 * expected),
        "{} vs {expected}",
        m.impulse_n_s
    );
    // The largest 20 ms mean straddles the apex: over [0.2 - a, 0.22 - a] with the two
    // slopes 2000 N/s and 1000 N/s the mean is maximal for a = 20 ms / 3, giving
    // 200 - (2000 a² + 1000 (0.02 - a)²) / (2 × 0.02) = 186.67 N.
    let a = 0.02 / 3.0;
    let best = 200.0 - (2000.0 * a * a + 1000.0 * (0.02 - a) * (0.02 - a)) / (2.0 * 0.02);
    assert!(
        close(m.peak_thrust_20ms_n, best, 0.05),
        "{} vs {best}",
        m.peak_thrust_20ms_n
    );
    assert!(m.peak_thrust_n <= 200.0 && m.peak_thrust_n > 199.0);
}

#[test]
fn a_burn_that_never_falls_back_runs_to_the_end_and_says_so() {
    let (t, mut f) = rectangle(100.0, 0.2, 0.5);
    for v in f.iter_mut().skip(900) {
        *v = 20.0;
    }
    let m = ThrustMetrics::of(&t, &f, 5.0).unwrap();
    assert!(!m.burn_ended);
    assert!(close(m.start_s + m.burn_time_s, t[t.len() - 1], 1e-12));
}

#[test]
fn metrics_refuse_a_curve_that_never_reaches_the_threshold() {
    let (t, f) = rectangle(3.0, 0.2, 0.5);
    let e = ThrustMetrics::of(&t, &f, 5.0).unwrap_err();
    assert_eq!((e.field.as_str(), e.value), ("curve.thrust_n", 3.0));
    let e = ThrustMetrics::of(&t, &f, f64::NAN).unwrap_err();
    assert_eq!(e.field, "threshold_n");
}

#[test]
fn comparison_of_shifted_copies_is_zero_and_of_scaled_ones_is_their_difference() {
    let (t, f) = rectangle(100.0, 0.2, 0.5);
    let (t2, f2) = rectangle(100.0, 0.35, 0.65);
    // The same rectangle 0.15 s later: its edges are the same one-sample ramps, and the
    // starts, interpolated at 5 N, align them exactly: nothing but rounding is left.
    let c = compare((&t, &f), (&t2, &f2), 5.0).unwrap();
    assert!(c.rms_error_n < 1e-9, "{c:?}");
    assert!(close(
        c.other.start_s - c.reference.start_s,
        0.15,
        1.0 / RATE_HZ
    ));
    // 90 N against 100 N: the difference is 10 N all over the burn.
    let f3: Vec<f64> = f.iter().map(|v| 0.9 * v).collect();
    let c = compare((&t, &f), (&t, &f3), 5.0).unwrap();
    assert!(close(c.rms_error_n, 10.0, 0.5), "{c:?}");
    assert!(close(c.window_s, 0.3, 2.0 / RATE_HZ));
}

// ---- the high-pass correction ----------------------------------------------------------

/// A half-sine pulse of `peak` N and length `len` s starting at `t_on`, and what a
/// first-order high-pass of time constant `tau` makes of it, both in closed form:
/// `y = x - I/τ` with `I(t) = ∫ e^{-(t-s)/τ} x(s) ds`, which for `x = F sin ωs` on `[0, T]`
/// is `F A (sin ωt - ωτ cos ωt + ωτ e^{-t/τ})`, `A = τ/(1 + ω²τ²)`, and after the pulse
/// `I(T) e^{-(t-T)/τ}`.
fn half_sine_high_passed(
    t: &[f64],
    peak: f64,
    t_on: f64,
    len: f64,
    tau: f64,
) -> (Vec<f64>, Vec<f64>) {
    let w = std::f64::consts::PI / len;
    let a = tau / (1.0 + w * w * tau * tau);
    let i_of =
        |s: f64| peak * a * ((w * s).sin() - w * tau * (w * s).cos() + w * tau * (-s / tau).exp());
    let i_end = i_of(len);
    let mut x = Vec::with_capacity(t.len());
    let mut y = Vec::with_capacity(t.len());
    for &ti in t {
        let s = ti - t_on;
        let (xi, ii) = if s < 0.0 {
            (0.0, 0.0)
        } else if s < len {
            (peak * (w * s).sin(), i_of(s))
        } else {
            (0.0, i_end * (-(s - len) / tau).exp())
        };
        x.push(xi);
        y.push(xi - ii / tau);
    }
    (x, y)
}

#[test]
fn undoing_a_high_pass_recovers_a_half_sine_pulse() {
    // 200 N for 0.2 s, τ = 0.3 s, sampled at 1652 Hz. The trapezoid integral's error is
    // dt²/12 × ∫|y''| ≈ 3.7e-7/12 × F ω² T × (2/π) ≈ 2e-4 N·s, /τ ≈ 1e-3 N: a tolerance of
    // 0.01 N (5e-5 of the peak) everywhere.
    let t = times(0.0, 4 * RATE_HZ as usize);
    let tau = 0.3;
    let (x, y) = half_sine_high_passed(&t, 200.0, 0.5, 0.2, tau);
    // The high-passed pulse undershoots by tens of newtons: the case is not trivial.
    let min_y = y.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(min_y < -30.0, "{min_y}");
    let back = undo_high_pass(&t, &y, tau, 0).unwrap();
    let worst = back
        .iter()
        .zip(&x)
        .map(|(b, a)| (b - a).abs())
        .fold(0.0, f64::max);
    assert!(worst < 0.01, "largest error {worst} N");
    // Its impulse is the half-sine's, 2 F T / π.
    let m = ThrustMetrics::of(&t, &back, 5.0).unwrap();
    let exact_inside = {
        // The burn above 5 N cuts off the two ends where F sin < 5 N.
        let w = std::f64::consts::PI / 0.2;
        let s0 = (5.0_f64 / 200.0).asin() / w;
        2.0 * 200.0 / w * (w * s0).cos()
    };
    assert!(
        close(m.impulse_n_s, exact_inside, 1e-3),
        "{} vs {exact_inside}",
        m.impulse_n_s
    );
    // The wrong time constant does not invert it.
    let wrong = undo_high_pass(&t, &y, 0.6, 0).unwrap();
    let worst = wrong
        .iter()
        .zip(&x)
        .map(|(b, a)| (b - a).abs())
        .fold(0.0, f64::max);
    assert!(worst > 5.0, "{worst}");
}

#[test]
fn the_time_constant_is_fitted_from_the_recovery() {
    // τ = 0.3 s (the 2016 records' order); a noiseless record gives it back to 1e-3: the
    // moving mean of an exponential is the same exponential and the window is one.
    let t = times(0.0, 5 * RATE_HZ as usize);
    let (_, y) = half_sine_high_passed(&t, 200.0, 0.5, 0.2, 0.3);
    let fit = fit_recovery(&t, &y, 0.5, 1.5, 0.02, 0.0).unwrap();
    assert!(close(fit.time_constant_s, 0.3, 3e-4), "{fit:?}");
    assert!(fit.depth_n > 30.0 && fit.samples > 500, "{fit:?}");
    // With a ringing stand (2 N at 130 Hz, not a null of the 20 ms mean, which leaves
    // ~0.23 N of it) and a 0.5 N sine hum at 7 Hz, within 0.5 %.
    let noisy: Vec<f64> = t
        .iter()
        .zip(&y)
        .map(|(&x, &v)| {
            v + 2.0 * (2.0 * std::f64::consts::PI * 130.0 * x).sin()
                + 0.5 * (2.0 * std::f64::consts::PI * 7.0 * x).sin()
        })
        .collect();
    let fit = fit_recovery(&t, &noisy, 0.5, 1.5, 0.02, 0.5).unwrap();
    assert!(close(fit.time_constant_s, 0.3, 0.3 * 0.005), "{fit:?}");
    for tau in [0.1, 0.5] {
        let (_, y) = half_sine_high_passed(&t, 200.0, 0.5, 0.2, tau);
        let fit = fit_recovery(&t, &y, 0.5, 1.5, 0.02, 0.0).unwrap();
        assert!(
            close(fit.time_constant_s, tau, 1e-3 * tau),
            "{tau}: {fit:?}"
        );
    }
}

#[test]
fn a_pulse_without_undershoot_has_no_time_constant_to_fit() {
    let t = times(0.0, 3 * RATE_HZ as usize);
    let (x, _) = half_sine_high_passed(&t, 200.0, 0.5, 0.2, 0.3);
    let e = fit_recovery(&t, &x, 0.5, 1.5, 0.02, 0.1).unwrap_err();
    assert_eq!(e.field, "high_pass");
}

// ---- processing ------------------------------------------------------------------------

/// A record: `offset` N of zero error, a rectangle of 100 N from 1.0 to 1.3 s, then
/// `after` N of offset after the burn.
fn offset_record(offset: f64, after: f64) -> ThrustRecord {
    let t = times(0.0, 4 * RATE_HZ as usize);
    let f = t
        .iter()
        .map(|&x| {
            offset
                + if (1.0..1.3).contains(&x) {
                    100.0
                } else if x >= 1.3 {
                    after
                } else {
                    0.0
                }
        })
        .collect();
    ThrustRecord::new("synthetic", t, f).unwrap()
}

#[test]
fn processing_takes_the_zero_and_aligns_the_start() {
    let rec = offset_record(3.0, 0.0);
    let p = process(&rec, &Processing::default()).unwrap();
    assert!(close(p.zero_n, 3.0, 1e-12));
    assert_eq!(p.noise_n, 0.0);
    // The step at 1.0 s falls between samples: the start is within a sample of it.
    assert!(close(p.start_s, 1.0, 1.0 / RATE_HZ), "{}", p.start_s);
    let m = p.metrics().unwrap();
    assert!(close(m.start_s, 0.0, 1.0 / RATE_HZ), "{m:?}");
    assert!(close(m.impulse_n_s, 30.0, 100.0 / RATE_HZ), "{m:?}");
    assert!(close(m.burn_time_s, 0.3, 2.0 / RATE_HZ), "{m:?}");
    // A given window gives the same zero.
    let given = Processing {
        zero: Zero::Window {
            from_s: 0.5,
            to_s: 0.9,
        },
        ..Processing::default()
    };
    assert!(close(process(&rec, &given).unwrap().zero_n, 3.0, 1e-12));
}

#[test]
fn a_linear_baseline_removes_an_offset_left_after_the_burn() {
    // 12 N stays after the burn (a DC-coupled cell's offset, as in the 2020 records): raw,
    // the burn never ends above 5 N; with the linear baseline it ends at 1.3 s again and
    // the impulse is 30 N·s less the ramp's half of 12 N × 0.3 s (1.8 N·s).
    let rec = offset_record(0.0, 12.0);
    let raw = process(&rec, &Processing::default())
        .unwrap()
        .metrics()
        .unwrap();
    assert!(!raw.burn_ended);
    let lin = Processing {
        baseline: Baseline::LinearToPostBurn,
        ..Processing::default()
    };
    let p = process(&rec, &lin).unwrap();
    assert!(close(p.baseline.post_burn_level_n.unwrap(), 12.0, 1e-9));
    assert!(
        close(p.baseline.ramp_end_s.unwrap(), 0.3, 2.0 / RATE_HZ),
        "{:?}",
        p.baseline
    );
    let m = p.metrics().unwrap();
    assert!(m.burn_ended);
    assert!(close(m.burn_time_s, 0.3, 2.0 / RATE_HZ), "{m:?}");
    assert!(close(m.impulse_n_s, 30.0 - 1.8, 0.2), "{m:?}");
}

#[test]
fn processing_with_a_fitted_high_pass_gives_the_true_pulse_back() {
    // The high-passed half-sine with 0.4 N of zero error: fitted τ within 1e-3 and the
    // impulse within 1e-3 relative of the true pulse's.
    let t = times(0.0, 5 * RATE_HZ as usize);
    let (x, y) = half_sine_high_passed(&t, 200.0, 0.5, 0.2, 0.3);
    let rec = ThrustRecord::new("hp", t.clone(), y.iter().map(|v| v + 0.4).collect()).unwrap();
    let settings = Processing {
        high_pass: HighPass::FITTED,
        ..Processing::default()
    };
    let p = process(&rec, &settings).unwrap();
    let tau = p.high_pass.time_constant_s.unwrap();
    assert!(close(tau, 0.3, 3e-4), "{:?}", p.high_pass);
    let truth = ThrustMetrics::of(&t, &x, 5.0).unwrap();
    let m = p.metrics().unwrap();
    assert!(
        close(m.impulse_n_s, truth.impulse_n_s, 1e-3 * truth.impulse_n_s),
        "{m:?} vs {truth:?}"
    );
    assert!(
        close(m.burn_time_s, truth.burn_time_s, 2.0 / RATE_HZ),
        "{m:?} vs {truth:?}"
    );
    // Raw, the burn ends early and the impulse is short.
    let raw = process(&rec, &Processing::default())
        .unwrap()
        .metrics()
        .unwrap();
    assert!(raw.impulse_n_s < 0.9 * truth.impulse_n_s, "{raw:?}");
}

#[test]
fn processing_names_the_setting_it_refuses() {
    let rec = offset_record(0.0, 0.0);
    let bad = |s: Processing| process(&rec, &s).unwrap_err().field;
    let d = Processing::default();
    assert_eq!(
        bad(Processing {
            start_threshold_n: -1.0,
            ..d
        }),
        "processing.start_threshold_n"
    );
    assert_eq!(
        bad(Processing {
            start_threshold_n: 500.0,
            ..d
        }),
        "processing.start_threshold_n"
    );
    assert_eq!(
        bad(Processing {
            moving_average_s: f64::NAN,
            ..d
        }),
        "processing.moving_average_s"
    );
    assert_eq!(
        bad(Processing {
            zero: Zero::Window {
                from_s: 9.0,
                to_s: 9.5
            },
            ..d
        }),
        "processing.zero.from_s"
    );
    assert_eq!(
        bad(Processing {
            zero: Zero::Window {
                from_s: 1.0,
                to_s: 0.5
            },
            ..d
        }),
        "processing.zero.to_s"
    );
    assert_eq!(
        bad(Processing {
            baseline: Baseline::Constant,
            post_burn_s: (8.0, 9.0),
            ..d
        }),
        "processing.post_burn_s.0"
    );
    assert_eq!(
        bad(Processing {
            high_pass: HighPass::Given {
                time_constant_s: 0.0
            },
            ..d
        }),
        "processing.high_pass.time_constant_s"
    );
    assert_eq!(
        bad(Processing {
            high_pass: HighPass::FITTED,
            ..d
        }),
        "high_pass"
    );
}
