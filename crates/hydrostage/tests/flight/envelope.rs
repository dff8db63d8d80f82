//! Flights of random rockets drawn from the whole validity envelope ([`hydrostage::envelope`]):
//! every input anywhere in its accepted range, 1 to 10 stages, launch tubes that fit and
//! parachutes of every rule, both models, both integrators, any step from 10 µs to the
//! largest allowed.
//!
//! The property: every flight finishes or fails with a clear error that names the setting
//! to change (the step limit, a fixed step unstable or too coarse for the flight, dopri5's
//! step shrinking to nothing), never with a non-finite state or a refused input; every
//! figure of a finished flight is a finite number; and the refined model with dopri5 keeps
//! the energy ceiling (what gravity holds of each body at its apogee is at most the work
//! the bottles' gas can do expanding to ambient pressure, and the launch tube's gas on the
//! tube).
//!
//! The cases come from a counter-based stream (ChaCha8 by seed and case index), not from
//! proptest: each case is reproducible from its two numbers alone, and the long run flies
//! its cases on every core. `cargo test` flies 1 500 cases of a fixed seed and 500 of a
//! random one (printed when a case fails, with the case to replay). The long run:
//!
//! ```text
//! HYDROSTAGE_ENVELOPE_CASES=100000 cargo test --release --test flight -- --ignored \
//!     envelope::long_run --nocapture
//! ```
//!
//! Budget: each flight at most `MAX_STEPS` steps (the step limit is an accepted outcome:
//! a clear error naming `simulation.max_steps`) and summary-only (flat memory), except one
//! case in ten flown with its record on a 1 ms grid, whose samples are checked too.

use hydrostage::envelope::{self, Range};
use hydrostage::{
    simulate, simulate_summary, Deploy, Environment, IntegratorKind, LaunchTube, LaunchTubeSpec,
    Launcher, ModelKind, Parachute, ParachuteSpec, Rocket, SimulationError, SimulationSettings,
    Stage, StageSpec,
};
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::support::summary_figures;

/// The step budget of one flight.
const MAX_STEPS: u64 = 400_000;

/// One case's random numbers.
struct Draw(ChaCha8Rng);

impl Draw {
    fn new(seed: u64, case: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(case);
        Self(rng)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    /// Log-uniform in [lo, hi] (both > 0), with either end exactly one time in twenty.
    fn log(&mut self, lo: f64, hi: f64) -> f64 {
        match self.0.next_u64() % 20 {
            0 => lo,
            1 => hi,
            _ => (lo.ln() + (hi.ln() - lo.ln()) * self.unit())
                .exp()
                .clamp(lo, hi),
        }
    }
    fn range(&mut self, r: &Range) -> f64 {
        self.log(r.min, r.max)
    }
    fn index(&mut self, n: u64) -> u64 {
        self.0.next_u64() % n
    }
}

fn environment(d: &mut Draw) -> Environment {
    let mut e = Environment::default();
    if d.chance(0.6) {
        e.ambient_pressure = d.range(&envelope::AMBIENT_PRESSURE);
        e.air_density = d.range(&envelope::AIR_DENSITY);
        e.water_density = d.range(&envelope::WATER_DENSITY);
        e.gravity = d.range(&envelope::GRAVITY);
        e.temperature = d.range(&envelope::TEMPERATURE);
        e.gas_constant = d.range(&envelope::GAS_CONSTANT);
        e.heat_capacity_ratio = d.uniform(1.0 + 1e-9, 5.0 / 3.0);
    }
    e
}

/// A stage charged to at least `min_pressure` (absolute, Pa).
fn stage(d: &mut Draw, min_pressure: f64) -> StageSpec {
    let bottle = d.range(&envelope::BOTTLE_VOLUME);
    let inner = d.range(&envelope::INNER_AREA);
    let nozzle = d.log(envelope::NOZZLE_AREA.min, inner * 0.999);
    let outer = d.log(
        inner,
        envelope::OUTER_AREA.max.min(inner * 100.0).max(inner),
    );
    let water = if d.chance(0.1) {
        0.0
    } else {
        bottle * d.uniform(0.0, 0.98)
    };
    let pressure = if d.chance(0.05) {
        min_pressure
    } else {
        d.log(min_pressure, envelope::PRESSURE.max)
    };
    StageSpec {
        name: "random".into(),
        dry_mass: d.range(&envelope::DRY_MASS),
        bottle_volume: bottle,
        water_volume: water,
        pressure,
        inner_area: inner,
        outer_area: outer,
        nozzle_area: nozzle,
        drag_coefficient: if d.chance(0.5) {
            d.uniform(0.0, 1.0)
        } else {
            d.uniform(0.0, envelope::DRAG_COEFFICIENT.max)
        },
        discharge_coefficient: d.uniform(0.05, 1.0),
        neck_length: if d.chance(0.5) {
            0.0
        } else {
            d.uniform(0.0, envelope::NECK_LENGTH.max)
        },
    }
}

/// A rocket of 1 to 10 stages, each charged to at least the one below (the rule of
/// [`Rocket::from_specs`]), and its environment.
fn rocket(d: &mut Draw) -> (Rocket, Environment) {
    let env = environment(d);
    let n = match d.index(10) {
        0..=4 => 1,
        5..=7 => 2,
        8 => 3,
        _ => 1 + d.index(10) as usize,
    };
    let mut specs = Vec::with_capacity(n);
    let mut floor = env.ambient_pressure;
    for _ in 0..n {
        let s = stage(d, floor);
        floor = s.pressure;
        specs.push(s);
    }
    let valves: Vec<f64> = (1..n)
        .map(|i| {
            if d.chance(0.2) {
                0.0
            } else {
                d.uniform(0.0, specs[i].pressure)
            }
        })
        .collect();
    let bare = Rocket::from_specs("random", specs, &valves).expect("drawn inside the envelope");
    // One stage in four carries a parachute, one rocket in four sits on a launch tube.
    let stages = bare
        .stages()
        .iter()
        .map(|s| match d.chance(0.25) {
            true => s.clone().with_parachute(parachute(d)),
            false => s.clone(),
        })
        .collect();
    let rocket = Rocket::new("random", stages, bare.valves().to_vec()).expect("as drawn");
    // (A nozzle at the envelope's smallest leaves no room for a tube through it.)
    if !d.chance(0.25) || 0.99 * rocket.stages()[0].nozzle_area() <= envelope::NOZZLE_AREA.min {
        return (rocket, env);
    }
    let launcher = tube(d, &rocket.stages()[0]);
    let rocket = rocket.with_launcher(launcher).expect("a tube drawn to fit");
    (rocket, env)
}

/// A parachute of any rule, its values anywhere in their ranges.
fn parachute(d: &mut Draw) -> Parachute {
    let deploy = match d.index(4) {
        0 => Deploy::Apogee,
        1 => Deploy::Separation,
        2 => Deploy::Time {
            time_s: d.log(1e-3, 100.0),
        },
        _ => Deploy::Height {
            height_m: d.log(0.01, 1e4),
        },
    };
    Parachute::new(ParachuteSpec {
        drag_coefficient: d.uniform(0.1, envelope::DRAG_COEFFICIENT.max),
        area: d.range(&envelope::CANOPY_AREA),
        deploy,
        delay: if d.chance(0.5) {
            0.0
        } else {
            d.log(1e-3, 100.0)
        },
        inflation_time: if d.chance(0.1) {
            0.0
        } else {
            d.log(1e-3, 10.0)
        },
        max_deploy_speed: d.chance(0.5).then(|| d.log(0.1, 100.0)),
    })
    .expect("drawn inside the envelope")
}

/// A launch tube that fits `first`: narrower than its nozzle, and inside less than its gas.
fn tube(d: &mut Draw, first: &Stage) -> Launcher {
    let outer_area = d.log(envelope::NOZZLE_AREA.min, 0.99 * first.nozzle_area());
    let longest = (0.99 * first.air_volume() / outer_area).min(envelope::TUBE_LENGTH.max);
    let length = if d.chance(0.05) {
        0.0
    } else {
        d.log(1e-4_f64.min(longest), longest)
    };
    let gas_volume = if d.chance(0.5) {
        0.0
    } else {
        d.log(1e-7, envelope::LAUNCHER_GAS_VOLUME.max)
    };
    Launcher::with_tube(
        LaunchTube::new(LaunchTubeSpec {
            outer_area,
            length,
            gas_volume,
        })
        .expect("drawn inside the envelope"),
    )
}

fn settings(d: &mut Draw) -> SimulationSettings {
    let t_max = d.log(0.05, 120.0);
    // Steps within the budget for the whole of t_max, else the settings are refused.
    let dt = d.log((1e-5_f64).max(t_max / MAX_STEPS as f64), envelope::MAX_DT);
    SimulationSettings {
        model: if d.chance(0.5) {
            ModelKind::ChangWeng
        } else {
            ModelKind::Refined
        },
        integrator: if d.chance(0.5) {
            IntegratorKind::Euler
        } else {
            IntegratorKind::Dopri5
        },
        dt,
        t_max,
        max_steps: MAX_STEPS,
        ..SimulationSettings::default()
    }
}

/// The most work the gas of a bottle charged to `p0` with air volume `v0` does expanding
/// adiabatically to ambient pressure `pa`, less the work of pushing the ambient air aside:
/// `p0 v0 / (k − 1) (1 − (pa/p0)^((k−1)/k)) − pa (v1 − v0)`, `v1 = v0 (p0/pa)^(1/k)`.
fn gas_work(p0: f64, v0: f64, pa: f64, k: f64) -> f64 {
    let v1 = v0 * (p0 / pa).powf(1.0 / k);
    p0 * v0 / (k - 1.0) * (1.0 - (pa / p0).powf((k - 1.0) / k)) - pa * (v1 - v0)
}

/// What one case came to.
#[derive(Debug, Default, Clone, Copy)]
struct Tally {
    finished: u64,
    step_limit: u64,
    unstable: u64,
    underflow: u64,
    energy_checked: u64,
    records_checked: u64,
    /// The largest share of the ceiling any checked flight reached.
    worst_energy_share: f64,
}

impl Tally {
    fn add(mut self, o: Self) -> Self {
        self.finished += o.finished;
        self.step_limit += o.step_limit;
        self.unstable += o.unstable;
        self.underflow += o.underflow;
        self.energy_checked += o.energy_checked;
        self.records_checked += o.records_checked;
        self.worst_energy_share = self.worst_energy_share.max(o.worst_energy_share);
        self
    }
}

/// Flies case `case` of `seed`; `Err` says what broke the property, with the inputs.
fn fly_case(seed: u64, case: u64) -> Result<Tally, String> {
    let mut d = Draw::new(seed, case);
    let (rocket, env) = rocket(&mut d);
    let settings = settings(&mut d);
    let with_record = d.chance(0.1);
    let what = || {
        format!(
            "seed {seed} case {case}: {:?} {:?} dt {} t_max {}\n{env:?}\n{:#?}\nvalves {:?}\n{:?}\nparachutes {:?}",
            settings.model,
            settings.integrator,
            settings.dt,
            settings.t_max,
            rocket.stages().iter().map(|s| s.spec()).collect::<Vec<_>>(),
            rocket
                .valves()
                .iter()
                .map(|v| v.pressure_difference())
                .collect::<Vec<_>>(),
            rocket.launcher(),
            rocket
                .stages()
                .iter()
                .map(|s| s.parachute().map(|p| *p.spec()))
                .collect::<Vec<_>>()
        )
    };
    let mut tally = Tally::default();
    let outcome = if with_record {
        let s = SimulationSettings {
            output_interval: Some(1e-3),
            ..settings
        };
        simulate(&rocket, &env, &s).map(|f| {
            for b in &f.record.branches {
                for x in b.samples() {
                    let values = x.values();
                    if !values.iter().all(|v| v.is_finite()) {
                        return Err(format!("{}: sample {x:?} not finite", b.name));
                    }
                }
            }
            tally.records_checked += 1;
            Ok(f.summary)
        })
    } else {
        simulate_summary(&rocket, &env, &settings).map(Ok)
    };
    let summary = match outcome {
        Ok(Ok(s)) => s,
        Ok(Err(e)) => return Err(format!("{e}\n{}", what())),
        Err(SimulationError::StepLimit { .. }) => {
            tally.step_limit += 1;
            return Ok(tally);
        }
        Err(SimulationError::UnstableStep { .. })
            if settings.integrator == IntegratorKind::Euler =>
        {
            tally.unstable += 1;
            return Ok(tally);
        }
        // It names the settings to change (rtol, atol); seen once in 10⁵ cases, a paper-model
        // stack of bottles of 1 mL to 0.5 L with nozzles of 0.03 mm² to 3.6 cm².
        Err(SimulationError::StepSizeUnderflow { .. })
            if settings.integrator == IntegratorKind::Dopri5 =>
        {
            tally.underflow += 1;
            return Ok(tally);
        }
        Err(e) => return Err(format!("{e}\n{}", what())),
    };
    tally.finished += 1;
    for (name, x) in summary_figures(&summary) {
        if !x.is_finite() {
            return Err(format!("{name} = {x}\n{}", what()));
        }
    }
    if settings.model == ModelKind::Refined && settings.integrator == IntegratorKind::Dopri5 {
        let k = env.heat_capacity_ratio;
        let stages: f64 = rocket
            .stages()
            .iter()
            .map(|s| gas_work(s.pressure(), s.air_volume(), env.ambient_pressure, k))
            .sum();
        // The tube's gas pushes on the tube's cross-section: at most its adiabatic work
        // over the tube, less the ambient air's.
        let on_tube = rocket.launcher().active_tube().map_or(0.0, |t| {
            let first = &rocket.stages()[0];
            let (a, l) = (t.outer_area(), t.length());
            let v0 = first.air_volume() - a * l + t.gas_volume();
            let v1 = v0 + a * l;
            first.pressure() * v0.powf(k) * (v1.powf(1.0 - k) - v0.powf(1.0 - k)) / (1.0 - k)
                - env.ambient_pressure * a * l
        });
        let ceiling = stages + on_tube.max(0.0);
        // Each branch holds at least its top stage's shell at its apogee: the main body
        // the top stage, a spent branch the stage it began with.
        let n = rocket.stages().len();
        let held: f64 = summary
            .branches
            .iter()
            .map(|b| {
                let top = if b.name == "main" { n } else { b.first_stage };
                rocket.stages()[top - 1].dry_mass() * env.gravity * b.apogee_m
            })
            .sum();
        // Allowance: 1e-3 of the ceiling for the quasi-steady form and the tolerances
        // (measured on Table 1's first stage: 6e-5 of it), and 1e-9 J absolute.
        if held > ceiling * (1.0 + 1e-3) + 1e-9 {
            return Err(format!(
                "energy: the bodies hold {held} J at their apogees, the gas can give {ceiling} J\n{}",
                what()
            ));
        }
        tally.energy_checked += 1;
        if ceiling > 0.0 {
            tally.worst_energy_share = tally.worst_energy_share.max(held / ceiling);
        }
    }
    Ok(tally)
}

/// Flies `cases` cases of `seed` on every core; panics with the first broken property.
fn run(seed: u64, cases: u64) -> Tally {
    let results: Vec<Result<Tally, String>> = (0..cases)
        .into_par_iter()
        .map(|case| {
            std::panic::catch_unwind(|| fly_case(seed, case)).unwrap_or_else(|p| {
                let msg = p
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                Err(format!("seed {seed} case {case} panicked: {msg}"))
            })
        })
        .collect();
    let mut tally = Tally::default();
    let mut failures = Vec::new();
    for r in results {
        match r {
            Ok(t) => tally = tally.add(t),
            Err(e) => failures.push(e),
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {cases} cases broke the property; the first ones:\n{}",
        failures.len(),
        failures[..failures.len().min(5)].join("\n\n")
    );
    tally
}

#[test]
fn fixed_seed_flights_across_the_envelope_finish_or_fail_clearly() {
    let t = run(0x5eed_2026, 1_500);
    println!("envelope fixed seed: {t:?}");
    // Most flights must finish, or the property says little.
    assert!(t.finished >= 1_000, "{t:?}");
    assert!(t.energy_checked >= 200, "{t:?}");
}

#[test]
fn random_seed_flights_across_the_envelope_finish_or_fail_clearly() {
    let seed = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(1, |d| d.as_nanos() as u64);
    // Printed so that a failure can be replayed: the failure message names it too.
    println!("envelope random seed {seed}");
    let t = run(seed, 500);
    assert!(t.finished >= 250, "seed {seed}: {t:?}");
}

#[test]
#[ignore = "the long run: set HYDROSTAGE_ENVELOPE_CASES (and HYDROSTAGE_ENVELOPE_SEED)"]
fn long_run() {
    let cases = std::env::var("HYDROSTAGE_ENVELOPE_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(100_000);
    let seed = std::env::var("HYDROSTAGE_ENVELOPE_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x10_96);
    let start = std::time::Instant::now();
    let t = run(seed, cases);
    println!(
        "envelope long run: seed {seed}, {cases} cases in {:.1} s: {t:?}",
        start.elapsed().as_secs_f64()
    );
}
