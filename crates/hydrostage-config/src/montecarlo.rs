//! A Monte Carlo as JSON, shared by every front end (`hydrostage montecarlo --format
//! json`, `hydrostage merge`, `POST /api/montecarlo`): the counts, every figure's and
//! input's statistics, each branch's landing dispersion, the measured apogee's place and
//! the first failure, keys in that order. Figures that are not numbers (the spread of
//! fewer than two values) are null.

use std::fmt::Display;

use hydrostage::studies::{Dispersion, Ellipse, MonteCarloResult, Stats};

use crate::ordered::Ordered;

/// Where a measured apogee sits among the samples that succeeded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// The measured apogee, m.
    pub apogee_m: f64,
    /// Its ± spread, m.
    pub spread_m: f64,
    /// Its percentile among the predicted apogees (ties count half).
    pub percentile: f64,
    /// The percentage of the predicted apogees within its spread.
    pub within_spread_percent: f64,
}

/// `{"count", "mean", "std", "min", "p5", "p50", "p95", "max"}`.
pub fn stats_json(s: &Stats) -> Ordered {
    let mut o = Ordered::default();
    o.push("count", s.count);
    for (k, v) in [
        ("mean", s.mean),
        ("std", s.std),
        ("min", s.min),
        ("p5", s.p5),
        ("p50", s.p50),
        ("p95", s.p95),
        ("max", s.max),
    ] {
        o.push(k, v);
    }
    o
}

fn ellipse_json(e: &Ellipse) -> Ordered {
    let mut o = Ordered::default();
    o.push("semi_major_m", e.semi_major_m);
    o.push("semi_minor_m", e.semi_minor_m);
    o.push("orientation_deg", e.orientation_deg);
    o
}

/// One branch's landing dispersion: `{"flights", "landed", "not_landed", "mean_x_m",
/// "mean_y_m", "mean_range_m", "mean_bearing_deg", "sd_x_m", "sd_y_m", "covariance_xy_m2",
/// "correlation", "ellipse_1sigma": {"semi_major_m", "semi_minor_m", "orientation_deg"},
/// "ellipse_95": {...}, "cep_m"}`.
pub fn dispersion_json(d: &Dispersion) -> Ordered {
    let mut o = Ordered::default();
    o.push("flights", d.flights);
    o.push("landed", d.landed);
    o.push("not_landed", d.not_landed);
    for (k, v) in [
        ("mean_x_m", d.mean_x_m),
        ("mean_y_m", d.mean_y_m),
        ("mean_range_m", d.mean_range_m),
        ("mean_bearing_deg", d.mean_bearing_deg),
        ("sd_x_m", d.sd_x_m),
        ("sd_y_m", d.sd_y_m),
        ("covariance_xy_m2", d.covariance_xy_m2),
        ("correlation", d.correlation),
    ] {
        o.push(k, v);
    }
    o.push_object("ellipse_1sigma", ellipse_json(&d.ellipse_1sigma));
    o.push_object("ellipse_95", ellipse_json(&d.ellipse_95));
    o.push("cep_m", d.cep_m);
    o
}

/// The run's JSON: `samples`, `seed`, the counts, each figure's statistics by its name,
/// `landing` (each branch's [`dispersion_json`] by its name), `inputs` (each drawn path's
/// statistics), `percentile_relative_accuracy`, then `measured` (with a placement) and
/// `first_failure` (`{"sample", "error"}`, when a sample failed).
pub fn montecarlo_json<E: Display>(
    r: &MonteCarloResult<E>,
    measured: Option<&Placement>,
) -> Ordered {
    let mut e = Ordered::default();
    e.push("samples", r.samples);
    e.push("seed", r.seed);
    e.push("succeeded", r.succeeded);
    e.push("failures", r.failures);
    e.push("invalid_inputs", r.invalid_inputs);
    e.push("no_lift_off", r.no_lift_off);
    e.push("no_separation", r.no_separation);
    for s in &r.figures {
        e.push_object(s.name.clone(), stats_json(s));
    }
    let mut landing = Ordered::default();
    for d in &r.dispersion {
        landing.push_object(d.branch.clone(), dispersion_json(d));
    }
    e.push_object("landing", landing);
    let mut inputs = Ordered::default();
    for s in &r.inputs {
        inputs.push_object(s.name.clone(), stats_json(s));
    }
    e.push_object("inputs", inputs);
    e.push(
        "percentile_relative_accuracy",
        r.percentile_relative_accuracy,
    );
    if let Some(m) = measured {
        let mut o = Ordered::default();
        o.push("apogee_m", m.apogee_m);
        o.push("spread_m", m.spread_m);
        o.push("percentile", m.percentile);
        o.push("within_spread_percent", m.within_spread_percent);
        e.push_object("measured", o);
    }
    if let Some((i, err)) = &r.first_failure {
        let mut o = Ordered::default();
        o.push("sample", i);
        o.push("error", err.to_string());
        e.push_object("first_failure", o);
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;
    use hydrostage::studies::{
        monte_carlo, no_progress, Distribution, MonteCarloSettings, ParamPath, Scenario, Uncertain,
    };
    use serde_json::Value;

    #[test]
    fn the_json_holds_every_branchs_dispersion_in_order() {
        let settings = MonteCarloSettings {
            samples: 20,
            seed: 1,
            ..Default::default()
        };
        let inputs = [Uncertain {
            variable: ParamPath::parse("stage.*.pressure").unwrap().into(),
            distribution: Distribution::Normal {
                mean: 810_400.0,
                sd: 5_000.0,
            },
        }];
        let r = monte_carlo(&Scenario::table1(), &inputs, &settings, &no_progress, None).unwrap();
        let text = serde_json::to_string(&montecarlo_json(&r, None)).unwrap();
        let keys: Vec<&str> = [
            "\"apogee_m\"",
            "\"landing\"",
            "\"main\"",
            "\"spent-stage-1\"",
        ]
        .into_iter()
        .collect();
        let at: Vec<usize> = keys.iter().map(|k| text.find(k).unwrap()).collect();
        assert!(at.windows(2).all(|w| w[0] < w[1]), "{text}");
        let v: Value = serde_json::from_str(&text).unwrap();
        let main = &v["landing"]["main"];
        let d = r.landing("main").unwrap();
        assert_eq!(main["flights"], 20);
        assert_eq!(main["landed"].as_u64(), Some(d.landed));
        assert_eq!(main["cep_m"].as_f64(), Some(d.cep_m));
        assert_eq!(
            main["ellipse_95"]["semi_major_m"].as_f64(),
            Some(d.ellipse_95.semi_major_m)
        );
        // A vertical flight in calm air lands on the pad every time: no spread, so its
        // correlation is not a number, written null.
        assert!(d.correlation.is_nan());
        assert!(main["correlation"].is_null());
        assert!(v.get("measured").is_none() && v.get("first_failure").is_none());
    }
}
