//! A scenario: what one flight needs, changed by parameter path.

use super::params::{ParamError, ParamPath, Selector, SimulationField};
use crate::error::{SimulationError, ValidationError};
use crate::flight::{simulate, simulate_summary, Flight, FlightSummary, SimulationSettings};
use crate::vehicle::{Environment, Rocket, StageSpec};

/// A rocket, the air it flies in and how the flight is run: the base of every study.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// The rocket (validated).
    pub rocket: Rocket,
    /// The environment (validated when a flight starts).
    pub environment: Environment,
    /// The settings (validated when a flight starts).
    pub settings: SimulationSettings,
}

impl Scenario {
    /// A scenario from its three parts.
    pub fn new(rocket: Rocket, environment: Environment, settings: SimulationSettings) -> Self {
        Self {
            rocket,
            environment,
            settings,
        }
    }

    /// The paper's validation case: the Table 1 rocket, the default environment and the
    /// default settings (the paper's model, Euler at 0.0005 s).
    pub fn table1() -> Self {
        Self::new(
            Rocket::chang_weng_table1(),
            Environment::default(),
            SimulationSettings::default(),
        )
    }

    /// Flies the scenario, summary only.
    ///
    /// # Errors
    /// As [`simulate_summary`].
    pub fn simulate_summary(&self) -> Result<FlightSummary, SimulationError> {
        simulate_summary(&self.rocket, &self.environment, &self.settings)
    }

    /// Flies the scenario and keeps its time series.
    ///
    /// # Errors
    /// As [`simulate`].
    pub fn simulate(&self) -> Result<Flight, SimulationError> {
        simulate(&self.rocket, &self.environment, &self.settings)
    }

    /// The value at `path`, SI.
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] for a stage or valve the rocket does not have;
    /// [`ParamError::Differ`] for a `*` path whose stages (or valves) differ.
    pub fn get(&self, path: &ParamPath) -> Result<f64, ParamError> {
        let stages = self.rocket.stages();
        let valves = self.rocket.valves();
        let pick = |sel: Selector, values: Vec<f64>| -> Result<f64, ParamError> {
            match sel {
                Selector::One(n) => {
                    values
                        .get(n.wrapping_sub(1))
                        .copied()
                        .ok_or(ParamError::OutOfRange {
                            path: path.to_string(),
                            available: values.len(),
                        })
                }
                Selector::All => match values.first() {
                    None => Err(ParamError::OutOfRange {
                        path: path.to_string(),
                        available: 0,
                    }),
                    Some(&v) if values.iter().all(|&x| x == v) => Ok(v),
                    Some(_) => Err(ParamError::Differ {
                        path: path.to_string(),
                        values,
                    }),
                },
            }
        };
        match *path {
            ParamPath::Stage { stage, field } => {
                pick(stage, stages.iter().map(|s| field.get(s.spec())).collect())
            }
            ParamPath::PressureDifference { valve } => pick(
                valve,
                valves.iter().map(|v| v.pressure_difference()).collect(),
            ),
            ParamPath::Environment(field) => {
                let mut env = self.environment;
                Ok(*field.slot(&mut env))
            }
            ParamPath::Simulation(field) => {
                let s = &self.settings;
                Ok(match field {
                    SimulationField::Dt => s.dt,
                    SimulationField::TMax => s.t_max,
                    SimulationField::Rtol => s.tolerances().0,
                    SimulationField::Atol => s.tolerances().1,
                    SimulationField::QuasiSteadyTime => s.quasi_steady_time,
                    SimulationField::PolytropicExponent => s
                        .polytropic_exponent
                        .unwrap_or(self.environment.heat_capacity_ratio),
                })
            }
        }
    }

    /// The same scenario with `value` (SI) at `path`, rebuilt through the validating
    /// constructors.
    ///
    /// # Errors
    /// As [`Scenario::with_all`].
    pub fn with(&self, path: &ParamPath, value: f64) -> Result<Self, ValidationError> {
        self.with_all(&[(*path, value)])
    }

    /// The same scenario with every `(path, value)` set (in order; a later one wins),
    /// then validated once, so that pairs which are only valid together (a bigger bottle
    /// and more water) can be set together.
    ///
    /// # Errors
    /// A [`ValidationError`] for the first invalid value. When the rule broken is that of
    /// a path that was set, the error is the constructor's (`stage.1.water_volume`, its
    /// value, the allowed range). When setting a path breaks a rule of another field (a
    /// smaller bottle than the water in it), the error names the path set and its value,
    /// and says which rule broke. A stage or valve the rocket does not have is an error
    /// naming the path.
    pub fn with_all(&self, assignments: &[(ParamPath, f64)]) -> Result<Self, ValidationError> {
        let mut specs: Vec<StageSpec> = self
            .rocket
            .stages()
            .iter()
            .map(|s| s.spec().clone())
            .collect();
        let mut dps: Vec<f64> = self
            .rocket
            .valves()
            .iter()
            .map(|v| v.pressure_difference())
            .collect();
        let mut env = self.environment;
        let mut settings = self.settings;
        let (mut rocket_changed, mut env_changed, mut settings_changed) = (false, false, false);
        // The concrete field names that were set, as the constructors name them.
        let mut touched: Vec<String> = Vec::new();
        let single_valve = dps.len() == 1;
        let valve_name = |i: usize| {
            if single_valve {
                "check_valve.pressure_difference".to_owned()
            } else {
                format!("check_valve.{}.pressure_difference", i + 1)
            }
        };

        for &(path, value) in assignments {
            let out_of_range = |available: usize, what: &str| {
                ValidationError::new(
                    path.to_string(),
                    value,
                    format!("a path to one of the rocket's {available} {what} (numbered from 1)"),
                )
            };
            match path {
                ParamPath::Stage { stage, field } => {
                    let range = match stage {
                        Selector::One(n) if (1..=specs.len()).contains(&n) => n - 1..n,
                        Selector::One(_) => return Err(out_of_range(specs.len(), "stages")),
                        Selector::All => 0..specs.len(),
                    };
                    for i in range {
                        field.set(&mut specs[i], value);
                        touched.push(format!("stage.{}.{}", i + 1, field.name()));
                    }
                    rocket_changed = true;
                }
                ParamPath::PressureDifference { valve } => {
                    let range = match valve {
                        Selector::One(n) if (1..=dps.len()).contains(&n) => n - 1..n,
                        Selector::One(_) => return Err(out_of_range(dps.len(), "check valves")),
                        Selector::All if dps.is_empty() => {
                            return Err(out_of_range(0, "check valves"))
                        }
                        Selector::All => 0..dps.len(),
                    };
                    for i in range {
                        dps[i] = value;
                        touched.push(valve_name(i));
                    }
                    rocket_changed = true;
                }
                ParamPath::Environment(field) => {
                    *field.slot(&mut env) = value;
                    touched.push(path.to_string());
                    env_changed = true;
                }
                ParamPath::Simulation(field) => {
                    match field {
                        SimulationField::Dt => settings.dt = value,
                        SimulationField::TMax => settings.t_max = value,
                        SimulationField::Rtol => settings.rtol = Some(value),
                        SimulationField::Atol => settings.atol = Some(value),
                        SimulationField::QuasiSteadyTime => settings.quasi_steady_time = value,
                        SimulationField::PolytropicExponent => {
                            settings.polytropic_exponent = Some(value)
                        }
                    }
                    touched.push(path.to_string());
                    settings_changed = true;
                }
            }
        }

        let explain = |e: ValidationError| -> ValidationError {
            if touched.contains(&e.field) {
                return e;
            }
            let (path, value) = assignments
                .iter()
                .map(|(p, v)| (p.to_string(), *v))
                .next()
                .unwrap_or_default();
            let others: Vec<String> = assignments
                .iter()
                .skip(1)
                .map(|(p, v)| format!("{p} = {v}"))
                .collect();
            let with = if others.is_empty() {
                String::new()
            } else {
                format!(" (with {})", others.join(", "))
            };
            ValidationError::new(
                path,
                value,
                format!("a value that keeps the rest valid{with}; with it, {e}"),
            )
        };

        let rocket = if rocket_changed {
            Rocket::from_specs(self.rocket.name(), specs, &dps).map_err(explain)?
        } else {
            self.rocket.clone()
        };
        if env_changed {
            env = env.validated().map_err(explain)?;
        }
        if settings_changed {
            settings = settings.validated().map_err(explain)?;
        }
        Ok(Self {
            rocket,
            environment: env,
            settings,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::studies::params::{EnvironmentField, StageField};

    fn p(s: &str) -> ParamPath {
        ParamPath::parse(s).unwrap()
    }

    #[test]
    fn reads_and_writes_every_kind_of_path() {
        let base = Scenario::table1();
        // Table 1 as printed (paper-model.md): exact values, no tolerance.
        assert_eq!(base.get(&p("stage.1.water_volume")).unwrap(), 0.0006);
        assert_eq!(base.get(&p("stage.2.water_volume")).unwrap(), 0.00012);
        assert_eq!(base.get(&p("stage.*.pressure")).unwrap(), 810_400.0);
        assert_eq!(
            base.get(&p("check_valve.pressure_difference")).unwrap(),
            379_968.75
        );
        assert_eq!(base.get(&p("environment.gravity")).unwrap(), 9.81);
        assert_eq!(base.get(&p("simulation.dt")).unwrap(), 0.0005);
        assert_eq!(
            base.get(&p("simulation.polytropic_exponent")).unwrap(),
            1.4,
            "unset means k"
        );

        for field in StageField::ALL {
            let path = ParamPath::stage(2, field);
            let v = base.get(&path).unwrap();
            // Every field accepts its own value back.
            assert_eq!(base.with(&path, v).unwrap(), base, "{path}");
        }
        let s = base.with(&p("stage.*.pressure"), 600_000.0).unwrap();
        assert_eq!(s.rocket.stages()[0].pressure(), 600_000.0);
        assert_eq!(s.rocket.stages()[1].pressure(), 600_000.0);
        assert_eq!(s.rocket.name(), base.rocket.name());
        let s = base
            .with(&p("check_valve.1.pressure_difference"), 2e5)
            .unwrap();
        assert_eq!(s.rocket.valves()[0].pressure_difference(), 2e5);
        let s = base.with(&p("environment.temperature"), 280.0).unwrap();
        assert_eq!(s.environment.temperature, 280.0);
        let s = base.with(&p("simulation.rtol"), 1e-8).unwrap();
        assert_eq!(s.settings.rtol, Some(1e-8));
        let s = base
            .with(&p("simulation.polytropic_exponent"), 1.2)
            .unwrap();
        assert_eq!(s.settings.polytropic_exponent, Some(1.2));
        assert_eq!(
            base.with(&ParamPath::Environment(EnvironmentField::Gravity), 9.8)
                .unwrap()
                .get(&p("environment.gravity"))
                .unwrap(),
            9.8
        );
    }

    #[test]
    fn invalid_values_are_errors_naming_the_path_and_value() {
        let base = Scenario::table1();
        let e = base.with(&p("stage.1.water_volume"), -1e-4).unwrap_err();
        assert_eq!((e.field.as_str(), e.value), ("stage.1.water_volume", -1e-4));
        let e = base.with(&p("stage.*.pressure"), f64::NAN).unwrap_err();
        assert_eq!(e.field, "stage.1.pressure");
        let e = base
            .with(&p("check_valve.pressure_difference"), -5.0)
            .unwrap_err();
        assert_eq!(
            (e.field.as_str(), e.value),
            ("check_valve.pressure_difference", -5.0)
        );
        // A smaller bottle than its water breaks the water's rule: the error still names
        // the path that was set.
        let e = base.with(&p("stage.1.bottle_volume"), 0.0005).unwrap_err();
        assert_eq!(
            (e.field.as_str(), e.value),
            ("stage.1.bottle_volume", 0.0005)
        );
        assert!(e.allowed.contains("stage.1.water_volume"), "{e}");
        // Together they are fine.
        assert!(base
            .with_all(&[
                (p("stage.1.bottle_volume"), 0.0005),
                (p("stage.1.water_volume"), 0.0002)
            ])
            .is_ok());
        // Upper stage below the lower one: the rocket's rule, named by the constructor.
        let e = base.with(&p("stage.2.pressure"), 500_000.0).unwrap_err();
        assert_eq!(e.field, "stage.2.pressure");
        let e = base
            .with(&p("environment.heat_capacity_ratio"), 3.0)
            .unwrap_err();
        assert_eq!(e.field, "environment.heat_capacity_ratio");
        let e = base.with(&p("simulation.dt"), 0.0).unwrap_err();
        assert_eq!(e.field, "simulation.dt");
        let e = base.with(&p("stage.3.pressure"), 1e6).unwrap_err();
        assert_eq!(e.field, "stage.3.pressure");
        let e = base
            .with(&p("check_valve.2.pressure_difference"), 1.0)
            .unwrap_err();
        assert_eq!(e.field, "check_valve.2.pressure_difference");
    }

    #[test]
    fn reading_paths_the_rocket_lacks_or_that_differ_is_an_error() {
        let base = Scenario::table1();
        assert!(matches!(
            base.get(&p("stage.3.dry_mass")),
            Err(ParamError::OutOfRange { available: 2, .. })
        ));
        assert!(matches!(
            base.get(&p("stage.*.dry_mass")),
            Err(ParamError::Differ { .. })
        ));
        assert!(matches!(
            base.get(&p("check_valve.2.pressure_difference")),
            Err(ParamError::OutOfRange { available: 1, .. })
        ));
    }
}
