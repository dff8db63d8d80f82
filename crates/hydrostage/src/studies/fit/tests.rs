//! The fit on data the model made: synthetic thrust records of Table 1's first stage at a
//! known discharge coefficient with noise, and the paper's apogee. Each test states its
//! tolerance and where it comes from.

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::*;
use crate::flight::{IntegratorKind, ModelKind, SimulationSettings};
use crate::measured::{cumulative, integral_to};
use crate::studies::figure::Figure;
use crate::studies::params::ParamPath;
use crate::studies::thrust::thrust_test;

fn p(s: &str) -> Variable {
    ParamPath::parse(s).unwrap().into()
}

fn bounded(path: &str, lower: f64, upper: f64) -> Bounded {
    Bounded {
        variable: p(path),
        lower,
        upper,
    }
}

/// Table 1 under the refined model with dopri5: smooth in its inputs, as a fit needs.
fn refined() -> Scenario {
    Scenario {
        settings: SimulationSettings {
            model: ModelKind::Refined,
            integrator: IntegratorKind::Dopri5,
            ..SimulationSettings::default()
        },
        ..Scenario::table1()
    }
}

/// Standard normal draws (Box–Muller on ChaCha8).
fn normals(seed: u64, n: usize) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut uniform = move || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    (0..n)
        .map(|_| {
            let (a, b) = (uniform().max(1e-300), uniform());
            (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
        })
        .collect()
}

/// `count` records of stage 1's static test at `cd`, sampled at the test stands' 1652 Hz
/// from 20 ms before the release, with white noise of `sd_n` N (seeds 1, 2, ...).
fn synthetic(base: &Scenario, cd: f64, count: usize, sd_n: f64) -> Vec<MeasuredCurve> {
    sampled(base, &vec![cd; count], sd_n, 1652.0)
}

/// One record per value of `cds` (the discharge coefficient of that firing), sampled at
/// `rate_hz` from 20 ms before the release, with white noise of `sd_n` N (seeds 1, 2, ...).
/// Each sample is the curve's mean over its sample interval: the averaging chain the fit
/// compares with (a point sample differs from it by the curve's curvature, F'' Δt² / 24,
/// which at the model's sharp start-up is a bias larger than 1 N of noise allows).
fn sampled(base: &Scenario, cds: &[f64], sd_n: f64, rate_hz: f64) -> Vec<MeasuredCurve> {
    let path = ParamPath::parse("stage.1.discharge_coefficient").unwrap();
    cds.iter()
        .enumerate()
        .map(|(k, &cd)| {
            let s = base.with(&path, cd).unwrap();
            let test = thrust_test(&s.rocket, 1, &s.environment, &s.settings, 5.0).unwrap();
            let end = test.time_s[test.time_s.len() - 1];
            let c = cumulative(&test.time_s, &test.thrust_n);
            let times: Vec<f64> = (0..)
                .map(|i| -0.02 + f64::from(i) / rate_hz)
                .take_while(|&t| t <= end)
                .collect();
            let noise = normals(k as u64 + 1, times.len());
            MeasuredCurve {
                name: format!("synthetic {}", k + 1),
                thrust_n: times
                    .iter()
                    .zip(noise)
                    .map(|(&t, z)| {
                        let h = 0.5 / rate_hz;
                        let (x, f) = (&test.time_s, &test.thrust_n);
                        (integral_to(x, f, &c, t + h) - integral_to(x, f, &c, t - h)) * rate_hz
                            + sd_n * z
                    })
                    .collect(),
                time_s: times,
            }
        })
        .collect()
}

fn thrust_data(records: Vec<MeasuredCurve>, compare: ThrustCompare) -> FitData {
    FitData {
        figures: Vec::new(),
        thrust: Some(ThrustData {
            stage: 1,
            threshold_n: 5.0,
            start_threshold_n: None,
            records,
            compare,
        }),
    }
}

#[test]
fn the_curve_fit_recovers_a_known_discharge_coefficient_within_its_uncertainty() {
    // Three records made at C_d = 0.85 with white noise of 1 N (a fifth of the 5 N
    // threshold, so that noise before the release does not start a burn); the fit starts
    // at the rocket's 1.0. Tolerance: the true value within 3 reported standard deviations
    // (a 0.3 % chance to fail for an honest σ; the seeds are fixed); the σ itself small
    // (< 0.01) and the estimated noise within 10 % of the 1 N put in.
    let base = refined();
    let records = synthetic(&base, 0.85, 3, 1.0);
    let data = thrust_data(records, ThrustCompare::Curve { sd_n: None });
    let f = fit(
        &base,
        &[bounded("stage.1.discharge_coefficient", 0.5, 1.0)],
        &data,
        &FitSettings::default(),
    )
    .unwrap();
    let c = &f.parameters[0];
    assert!(f.converged && f.well_posed && c.identifiable, "{f:#?}");
    assert_eq!(c.start, 1.0);
    assert!(c.std > 0.0 && c.std < 0.01, "{c:?}");
    assert!((c.value - 0.85).abs() < 3.0 * c.std, "{c:?}");
    let w = f.weights.unwrap();
    assert!(w.estimated);
    let sd = w.curve_sd_n.unwrap();
    assert!((sd - 1.0).abs() < 0.1, "estimated noise {sd} N");
    // White noise: hardly any autocorrelation, so the effective samples are most of them.
    let n: usize = f.records.iter().map(|r| r.points).sum();
    assert!(w.effective_samples.unwrap() > 0.8 * n as f64, "{w:?}");
    // The fit brings every record's RMS error down to the noise (within 10 %).
    for r in &f.records {
        assert!(
            r.rms_after_n < r.rms_before_n && (r.rms_after_n - 1.0).abs() < 0.1,
            "{r:?}"
        );
    }
    assert_eq!(
        f.scenario
            .get(&ParamPath::parse("stage.1.discharge_coefficient").unwrap())
            .unwrap(),
        c.value
    );
    let (before, after) = f.predicted.unwrap();
    assert!(after.impulse_n_s != before.impulse_n_s);
}

#[test]
fn a_parameter_the_stand_cannot_see_is_reported_and_held() {
    // The drag coefficient does nothing on a stand that does not move: its Jacobian column
    // is exactly zero, so it is held at its start and reported, while C_d is still fitted
    // (same tolerance as above).
    let base = refined();
    let data = thrust_data(
        synthetic(&base, 0.85, 2, 1.0),
        ThrustCompare::Curve { sd_n: Some(1.0) },
    );
    let f = fit(
        &base,
        &[
            bounded("stage.1.discharge_coefficient", 0.5, 1.0),
            bounded("stage.1.drag_coefficient", 0.1, 1.0),
        ],
        &data,
        &FitSettings::default(),
    )
    .unwrap();
    let (cd, drag) = (&f.parameters[0], &f.parameters[1]);
    assert!(
        cd.identifiable && (cd.value - 0.85).abs() < 3.0 * cd.std,
        "{cd:?}"
    );
    assert!(!drag.identifiable && drag.std.is_infinite(), "{drag:?}");
    assert_eq!(drag.value, drag.start);
    assert!(drag.note.as_deref().unwrap().contains("do not depend"));
    assert!(!f.well_posed);
    assert!(f
        .warnings
        .iter()
        .any(|w| w.contains("stage.1.drag_coefficient")));
}

#[test]
fn impulse_and_burn_time_weighted_by_the_records_scatter() {
    // Six firings that differ as real ones do, in their discharge coefficients (0.85 ±
    // 0.004, ±0.008, ±0.012) and their charge (the nominal pressure × 1 ± 0.005, ±0.01,
    // ±0.015, in another order), sampled at the stands' 1652 Hz with 1 N of noise; the
    // standard deviations taken from their own scatter (impulses about 0.1 N s apart).
    // Tolerance: 0.85, their mean, within 3 reported standard deviations; the bootstrap
    // over the records gives a spread of the same order (within a factor 3 either way of
    // the Jacobian's: six records make a coarse bootstrap).
    let base = refined();
    let pressure = ParamPath::parse("stage.*.pressure").unwrap();
    let nominal = base.get(&pressure).unwrap();
    let firings = [
        (0.846, 1.01),
        (0.854, 0.995),
        (0.842, 0.985),
        (0.858, 1.005),
        (0.838, 0.99),
        (0.862, 1.015),
    ];
    let records: Vec<MeasuredCurve> = firings
        .iter()
        .enumerate()
        .map(|(k, &(cd, scale))| {
            let s = base.with(&pressure, nominal * scale).unwrap();
            let mut r = synthetic(&s, cd, k + 1, 1.0).pop().unwrap();
            r.name = format!("firing {}", k + 1);
            r
        })
        .collect();
    let data = thrust_data(
        records,
        ThrustCompare::Metrics {
            impulse_sd_n_s: None,
            burn_time_sd_s: None,
        },
    );
    let settings = FitSettings {
        bootstrap: 32,
        ..FitSettings::default()
    };
    let f = fit(
        &base,
        &[bounded("stage.1.discharge_coefficient", 0.5, 1.0)],
        &data,
        &settings,
    )
    .unwrap();
    let c = &f.parameters[0];
    assert!(
        c.identifiable && (c.value - 0.85).abs() < 3.0 * c.std,
        "{f:#?}"
    );
    assert_eq!(f.residual_count, 12);
    let b = c.bootstrap_std.unwrap();
    assert!(
        b > c.std / 3.0 && b < c.std * 3.0,
        "bootstrap {b} against {}",
        c.std
    );
    let w = f.weights.unwrap();
    assert!(w.estimated && w.impulse_sd_n_s.unwrap() > 0.05 && w.burn_time_sd_s.unwrap() > 0.0);
}

/// Table 1 (paper model, dopri5) and the paper's measured apogee, 76.67 ± 0.62 m.
fn paper_apogee() -> (Scenario, FitData) {
    let base = Scenario {
        settings: SimulationSettings {
            integrator: IntegratorKind::Dopri5,
            ..SimulationSettings::default()
        },
        ..Scenario::table1()
    };
    let data = FitData {
        figures: vec![ObservedFigure {
            figure: Figure::ApogeeM,
            value: 76.67,
            sd: 0.62,
        }],
        thrust: None,
    };
    (base, data)
}

#[test]
fn the_paper_apogee_calibrates_the_drag_coefficient() {
    // Table 1 (paper model, dopri5) flies to 78.21 m; the measured 76.67 ± 0.62 m asks for
    // more drag. One figure, one parameter: the fit matches it (to 1 mm), and its σ is the
    // observation's carried through the slope, sd / |dA/dC_D|, the slope taken here by an
    // independent central difference (agreement to 1 %, the differences' own error).
    let (base, data) = paper_apogee();
    let f = fit(
        &base,
        &[bounded("stage.*.drag_coefficient", 0.2, 1.2)],
        &data,
        &FitSettings::default(),
    )
    .unwrap();
    let c = &f.parameters[0];
    assert!(f.converged && c.identifiable, "{f:#?}");
    assert!(
        (f.figures[0].after - 76.67).abs() < 1e-3,
        "{:?}",
        f.figures[0]
    );
    assert!(c.value > c.start);
    let path = ParamPath::parse("stage.*.drag_coefficient").unwrap();
    let h = 0.01;
    let at = |x: f64| {
        base.with(&path, x)
            .unwrap()
            .simulate_summary()
            .unwrap()
            .apogee_m
    };
    let slope = (at(c.value + h) - at(c.value - h)) / (2.0 * h);
    let expected = 0.62 / slope.abs();
    assert!(
        (c.std - expected).abs() < 0.01 * expected,
        "{} against {expected}",
        c.std
    );
    assert_eq!(f.degrees_of_freedom, 0);
}

#[test]
fn two_drag_coefficients_from_one_apogee_are_a_combination() {
    // One apogee cannot tell the two stages' drag coefficients apart: JᵀJ has rank one,
    // and both are reported as seen only in combination.
    let (base, data) = paper_apogee();
    let f = fit(
        &base,
        &[
            bounded("stage.1.drag_coefficient", 0.2, 1.2),
            bounded("stage.2.drag_coefficient", 0.2, 1.2),
        ],
        &data,
        &FitSettings::default(),
    )
    .unwrap();
    assert!(!f.well_posed);
    for q in &f.parameters {
        assert!(!q.identifiable && q.std.is_infinite(), "{q:?}");
        assert!(q.note.as_deref().unwrap().contains("combination"), "{q:?}");
    }
    assert!((f.figures[0].after - 76.67).abs() < 0.01);
}

#[test]
fn bad_fits_are_errors_naming_the_field() {
    let base = refined();
    let one = bounded("stage.1.discharge_coefficient", 0.5, 1.0);
    let apogee = |sd: f64| FitData {
        figures: vec![ObservedFigure {
            figure: Figure::ApogeeM,
            value: 76.67,
            sd,
        }],
        thrust: None,
    };
    let s = FitSettings::default();
    let field = |r: Result<Fit, StudyError>| match r {
        Err(StudyError::Invalid(e)) => e.field,
        other => panic!("{other:?}"),
    };
    assert_eq!(field(fit(&base, &[], &apogee(1.0), &s)), "fit.vary");
    assert_eq!(
        field(fit(&base, &[one], &FitData::default(), &s)),
        "fit.data"
    );
    assert_eq!(
        field(fit(&base, &[one], &apogee(0.0), &s)),
        "fit.observed.1.sd"
    );
    assert_eq!(
        field(fit(
            &base,
            &[bounded("stage.1.discharge_coefficient", 1.0, 0.5)],
            &apogee(1.0),
            &s
        )),
        "fit.vary.1.upper"
    );
    let single = thrust_data(
        synthetic(&base, 0.85, 1, 3.0),
        ThrustCompare::Metrics {
            impulse_sd_n_s: None,
            burn_time_sd_s: None,
        },
    );
    assert_eq!(field(fit(&base, &[one], &single, &s)), "fit.impulse_sd_n_s");
    let boot = FitSettings { bootstrap: 10, ..s };
    let curve = thrust_data(
        synthetic(&base, 0.85, 1, 3.0),
        ThrustCompare::Curve { sd_n: None },
    );
    assert_eq!(field(fit(&base, &[one], &curve, &boot)), "fit.bootstrap");
    let quiet = thrust_data(
        vec![MeasuredCurve {
            name: "flat".into(),
            time_s: vec![0.0, 1.0],
            thrust_n: vec![0.0, 0.0],
        }],
        ThrustCompare::Curve { sd_n: None },
    );
    assert_eq!(
        field(fit(&base, &[one], &quiet, &s)),
        "fit.records.1.curve.thrust_n"
    );
}
