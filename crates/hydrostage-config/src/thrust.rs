//! A static test's figures as JSON, the same keys from every front end
//! (`hydrostage thrust --format json`, `POST /api/thrust`): the test's own and, for each
//! measured record put beside it, the record's with its RMS error and its processing.

use hydrostage::measured::{self, Processed, Processing, ThrustMetrics, ThrustRecord};
use hydrostage::studies::thrust::ThrustTest;
use hydrostage::SimulationSettings;
use hydrostage::ValidationError;
use serde_json::{json, Value};

/// One measured record, processed, and its comparison with the prediction.
#[derive(Debug, Clone)]
pub struct MeasuredThrust {
    /// The record's name (its file name on the command line).
    pub name: String,
    /// The record after its processing.
    pub processed: Processed,
    /// Its figures.
    pub metrics: ThrustMetrics,
    /// The RMS difference from the prediction over the burn, aligned at the start, N.
    pub rms_error_n: f64,
}

/// Processes `record` with `settings` and compares it with `test`'s curve, each burn read
/// from `settings.start_threshold_n` to `settings.end_threshold_n` and aligned at its start:
/// what every front end puts beside a prediction.
///
/// # Errors
/// The processing's, or a curve that never reaches a threshold, as the library words them.
pub fn measure(
    record: &ThrustRecord,
    settings: &Processing,
    test: &ThrustTest,
) -> Result<MeasuredThrust, ValidationError> {
    let processed = measured::process(record, settings)?;
    let metrics = processed.metrics()?;
    let c = measured::compare_between(
        (&test.time_s, &test.thrust_n),
        (&processed.time_s, &processed.thrust_n),
        settings.start_threshold_n,
        settings.end_threshold_n,
    )?;
    Ok(MeasuredThrust {
        name: record.name().to_owned(),
        processed,
        metrics,
        rms_error_n: c.rms_error_n,
    })
}

/// The test's figures, SI in their names, with `measured` (one entry a record, as
/// [`measured_json`]) when `records` is not empty.
pub fn thrust_json(
    test: &ThrustTest,
    settings: &SimulationSettings,
    records: &[MeasuredThrust],
) -> Value {
    let m = &test.metrics;
    let mut v = json!({
        "stage": test.stage,
        "model": settings.model.as_str(),
        "integrator": settings.integrator.as_str(),
        "threshold_n": m.threshold_n,
        "impulse_n_s": m.impulse_n_s,
        "burn_time_s": m.burn_time_s,
        "water_phase_s": test.water_phase_s,
        "air_phase_s": test.air_phase_s,
        "peak_thrust_n": m.peak_thrust_n,
        "peak_thrust_20ms_n": m.peak_thrust_20ms_n,
        "mean_thrust_n": m.mean_thrust_n,
        "water_mass_kg": test.water_mass_kg,
        "specific_impulse_s": test.specific_impulse_s,
        "warnings": test.flight.summary.warnings.iter().map(|w| &w.message).collect::<Vec<_>>(),
    });
    if !records.is_empty() {
        v["measured"] = records.iter().map(measured_json).collect();
    }
    v
}

/// One record's figures, with the processing it had.
pub fn measured_json(r: &MeasuredThrust) -> Value {
    let m = &r.metrics;
    let p = &r.processed;
    json!({
        "name": r.name,
        "impulse_n_s": m.impulse_n_s,
        "burn_time_s": m.burn_time_s,
        "peak_thrust_n": m.peak_thrust_n,
        "peak_thrust_20ms_n": m.peak_thrust_20ms_n,
        "mean_thrust_n": m.mean_thrust_n,
        "rms_error_n": r.rms_error_n,
        "processing": {
            "zero_n": p.zero_n,
            "zero_window_s": [p.zero_window_s.0, p.zero_window_s.1],
            "noise_n": p.noise_n,
            "baseline": format!("{:?}", p.baseline.kind),
            "post_burn_level_n": p.baseline.post_burn_level_n,
            "high_pass_time_constant_s": p.high_pass.time_constant_s,
            "moving_average_s": p.settings.moving_average_s,
        },
    })
}
