//! A large Monte Carlo of the Table 1 rocket (refined model, dopri5), for timing and memory:
//!
//! ```text
//! cargo build --release -p hydrostage --example monte_carlo
//! /usr/bin/time -v target/release/examples/monte_carlo 1000000
//! /usr/bin/time -v target/release/examples/monte_carlo 1000000 wind
//! ```
//!
//! With `wind`, the flights leave a 1 m rail at 80° towards the north in a uniform wind
//! from the west, of speed normal(3, 1) m/s truncated to [0, 8] m/s and direction
//! normal(270°, 20°): every coast is integrated and every flight lands off the pad. Prints the wall time, the flights per second and the apogee statistics. Threads:
//! rayon's default (all cores), or RAYON_NUM_THREADS.

use std::time::Instant;

use hydrostage::studies::{
    monte_carlo, Distribution, Figure, MonteCarloSettings, ParamPath, Scenario, Uncertain,
};
use hydrostage::{IntegratorKind, Launcher, ModelKind, SimulationSettings, Wind, ATM};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let samples: usize = match std::env::args().nth(1) {
        Some(n) => n.parse::<f64>()? as usize,
        None => 1_000_000,
    };
    let wind = std::env::args().nth(2).as_deref() == Some("wind");
    let mut base = Scenario {
        settings: SimulationSettings {
            model: ModelKind::Refined,
            integrator: IntegratorKind::Dopri5,
            ..SimulationSettings::default()
        },
        ..Scenario::table1()
    };
    if wind {
        base.environment.wind = Wind {
            speed: 3.0,
            direction: 270f64.to_radians(),
            ..Wind::default()
        };
        base.rocket = base.rocket.with_launcher(Launcher {
            elevation: 80f64.to_radians(),
            rail_length: 1.0,
            ..Launcher::default()
        })?;
    }
    let mut uncertain = vec![
        Uncertain {
            variable: ParamPath::parse("stage.*.pressure")?.into(),
            distribution: Distribution::Normal {
                mean: 810_400.0,
                sd: 5_000.0,
            },
        },
        Uncertain {
            variable: ParamPath::parse("stage.1.water_volume")?.into(),
            distribution: Distribution::TruncatedNormal {
                mean: 0.0006,
                sd: 0.00001,
                lo: 0.00055,
                hi: 0.00065,
            },
        },
        Uncertain {
            variable: ParamPath::parse("check_valve.pressure_difference")?.into(),
            distribution: Distribution::Normal {
                mean: 3.75 * ATM,
                sd: 0.1 * ATM,
            },
        },
    ];
    if wind {
        uncertain.push(Uncertain {
            variable: ParamPath::parse("environment.wind.speed")?.into(),
            distribution: Distribution::TruncatedNormal {
                mean: 3.0,
                sd: 1.0,
                lo: 0.0,
                hi: 8.0,
            },
        });
        uncertain.push(Uncertain {
            variable: ParamPath::parse("environment.wind.direction")?.into(),
            distribution: Distribution::Normal {
                mean: 270f64.to_radians(),
                sd: 20f64.to_radians(),
            },
        });
    }
    let settings = MonteCarloSettings {
        samples,
        seed: 1,
        ..MonteCarloSettings::default()
    };
    let start = Instant::now();
    let r = monte_carlo(&base, &uncertain, &settings, &|_, _| {}, None)?;
    let wall = start.elapsed().as_secs_f64();
    let threads = rayon::current_num_threads();
    println!(
        "{samples} flights on {threads} threads in {wall:.2} s: {:.0} flights/s, \
         {:.1} µs per flight per thread",
        samples as f64 / wall,
        wall * threads as f64 / samples as f64 * 1e6
    );
    println!(
        "succeeded {}, failures {}, no separation {}",
        r.succeeded, r.failures, r.no_separation
    );
    if let Some(a) = r.figure(Figure::ApogeeM) {
        println!(
            "apogee_m: mean {:.4}, std {:.4}, min {:.4}, p5 {:.4}, p50 {:.4}, p95 {:.4}, max {:.4}",
            a.mean, a.std, a.min, a.p5, a.p50, a.p95, a.max
        );
    }
    Ok(())
}
