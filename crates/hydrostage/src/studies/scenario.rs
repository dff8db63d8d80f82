//! A scenario: what one flight needs, changed by parameter path.

use super::params::{
    EnvironmentField, ParamError, ParamPath, Selector, SimulationField, StageField,
};
use crate::error::{SimulationError, ValidationError};
use crate::flight::{simulate, simulate_summary, Flight, FlightSummary, SimulationSettings};
use crate::vehicle::{Environment, Rocket};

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

    /// The same scenario with `value` (SI) at `path`, checked by the validating
    /// constructors' rules.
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
        let setter = Setter::new(self, assignments.iter().map(|&(p, _)| p).collect());
        let values: Vec<f64> = assignments.iter().map(|&(_, v)| v).collect();
        let mut changed = self.clone();
        setter.apply(&mut changed, self, &values)?;
        Ok(changed)
    }
}

/// A concrete field of a scenario that a path sets.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Slot {
    /// A field of stage `i` (from 0).
    Stage(usize, StageField),
    /// The DP of valve `i` (from 0).
    Valve(usize),
    Environment(EnvironmentField),
    Simulation(SimulationField),
}

impl Slot {
    /// Writes `value` without a check.
    fn write(self, s: &mut Scenario, value: f64) {
        match self {
            Self::Stage(i, field) => field.set(s.rocket.stage_spec_mut_unchecked(i), value),
            Self::Valve(i) => *s.rocket.pressure_difference_mut_unchecked(i) = value,
            Self::Environment(field) => *field.slot(&mut s.environment) = value,
            Self::Simulation(field) => {
                let t = &mut s.settings;
                match field {
                    SimulationField::Dt => t.dt = value,
                    SimulationField::TMax => t.t_max = value,
                    SimulationField::Rtol => t.rtol = Some(value),
                    SimulationField::Atol => t.atol = Some(value),
                    SimulationField::QuasiSteadyTime => t.quasi_steady_time = value,
                    SimulationField::PolytropicExponent => t.polytropic_exponent = Some(value),
                }
            }
        }
    }

    /// Puts back `base`'s value (for the polytropic exponent, unset stays unset).
    fn restore(self, s: &mut Scenario, base: &Scenario) {
        match self {
            Self::Stage(i, field) => field.set(
                s.rocket.stage_spec_mut_unchecked(i),
                field.get(base.rocket.stages()[i].spec()),
            ),
            Self::Valve(i) => {
                *s.rocket.pressure_difference_mut_unchecked(i) =
                    base.rocket.valves()[i].pressure_difference();
            }
            Self::Environment(field) => {
                let mut env = base.environment;
                *field.slot(&mut s.environment) = *field.slot(&mut env);
            }
            Self::Simulation(field) => {
                let (t, b) = (&mut s.settings, &base.settings);
                match field {
                    SimulationField::Dt => t.dt = b.dt,
                    SimulationField::TMax => t.t_max = b.t_max,
                    SimulationField::Rtol => t.rtol = b.rtol,
                    SimulationField::Atol => t.atol = b.atol,
                    SimulationField::QuasiSteadyTime => t.quasi_steady_time = b.quasi_steady_time,
                    SimulationField::PolytropicExponent => {
                        t.polytropic_exponent = b.polytropic_exponent
                    }
                }
            }
        }
    }
}

/// A list of paths resolved once against a scenario, to set them again and again in place:
/// what [`Scenario::with_all`] does, and the Monte Carlo's per-thread scratch copy, which
/// takes new values every sample without cloning the rocket or allocating.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Setter {
    /// The paths, in the order given.
    paths: Vec<ParamPath>,
    /// What they write, in order: the index of the path and the field.
    slots: Vec<(usize, Slot)>,
    /// The first path that names a stage or valve the rocket lacks: its index, how many
    /// there are and what they are.
    out_of_range: Option<(usize, usize, &'static str)>,
    /// The concrete field names that are set, as the constructors name them.
    touched: Vec<String>,
    rocket_changed: bool,
    environment_changed: bool,
    settings_changed: bool,
}

impl Setter {
    /// `paths` resolved against `scenario`'s stages and valves.
    pub(crate) fn new(scenario: &Scenario, paths: Vec<ParamPath>) -> Self {
        let stages = scenario.rocket.stages().len();
        let valves = scenario.rocket.valves().len();
        let mut setter = Self {
            paths: Vec::new(),
            slots: Vec::new(),
            out_of_range: None,
            touched: Vec::new(),
            rocket_changed: false,
            environment_changed: false,
            settings_changed: false,
        };
        let valve_name = |i: usize| {
            if valves == 1 {
                "check_valve.pressure_difference".to_owned()
            } else {
                format!("check_valve.{}.pressure_difference", i + 1)
            }
        };
        for (k, &path) in paths.iter().enumerate() {
            match path {
                ParamPath::Stage { stage, field } => {
                    let range = match stage {
                        Selector::One(n) if (1..=stages).contains(&n) => n - 1..n,
                        Selector::One(_) => {
                            setter.out_of_range = Some((k, stages, "stages"));
                            break;
                        }
                        Selector::All => 0..stages,
                    };
                    for i in range {
                        setter.slots.push((k, Slot::Stage(i, field)));
                        setter
                            .touched
                            .push(format!("stage.{}.{}", i + 1, field.name()));
                    }
                    setter.rocket_changed = true;
                }
                ParamPath::PressureDifference { valve } => {
                    let range = match valve {
                        Selector::One(n) if (1..=valves).contains(&n) => n - 1..n,
                        Selector::All if valves > 0 => 0..valves,
                        Selector::One(_) | Selector::All => {
                            setter.out_of_range = Some((k, valves, "check valves"));
                            break;
                        }
                    };
                    for i in range {
                        setter.slots.push((k, Slot::Valve(i)));
                        setter.touched.push(valve_name(i));
                    }
                    setter.rocket_changed = true;
                }
                ParamPath::Environment(field) => {
                    setter.slots.push((k, Slot::Environment(field)));
                    setter.touched.push(path.to_string());
                    setter.environment_changed = true;
                }
                ParamPath::Simulation(field) => {
                    setter.slots.push((k, Slot::Simulation(field)));
                    setter.touched.push(path.to_string());
                    setter.settings_changed = true;
                }
            }
        }
        setter.paths = paths;
        setter
    }

    /// Sets `values[k]` at path `k` of `target` (in order; a later one wins), then checks
    /// what changed once, by the constructors' rules. `target` must be the scenario the
    /// setter was made for, `base`, or a copy of it changed only by this setter, and
    /// `values` must hold one value per path. On an error `target` is `base` again.
    ///
    /// # Errors
    /// As [`Scenario::with_all`].
    pub(crate) fn apply(
        &self,
        target: &mut Scenario,
        base: &Scenario,
        values: &[f64],
    ) -> Result<(), ValidationError> {
        debug_assert_eq!(values.len(), self.paths.len());
        if let Some((k, available, what)) = self.out_of_range {
            return Err(ValidationError::new(
                self.paths[k].to_string(),
                values[k],
                format!("a path to one of the rocket's {available} {what} (numbered from 1)"),
            ));
        }
        for &(k, slot) in &self.slots {
            slot.write(target, values[k]);
        }
        let checked = self.check(target);
        if let Err(e) = checked {
            for &(_, slot) in &self.slots {
                slot.restore(target, base);
            }
            return Err(self.explain(e, values));
        }
        Ok(())
    }

    /// The checks of what changed: the rocket, then the environment, then the settings.
    fn check(&self, s: &Scenario) -> Result<(), ValidationError> {
        if self.rocket_changed {
            s.rocket.recheck()?;
        }
        if self.environment_changed {
            s.environment.validated()?;
        }
        if self.settings_changed {
            s.settings.validated()?;
        }
        Ok(())
    }

    /// `e` as is when it names a field that was set; otherwise an error naming the first
    /// path set and its value, with the others, that says which rule broke.
    fn explain(&self, e: ValidationError, values: &[f64]) -> ValidationError {
        if self.touched.contains(&e.field) {
            return e;
        }
        let (path, value) = self
            .paths
            .iter()
            .zip(values)
            .map(|(p, v)| (p.to_string(), *v))
            .next()
            .unwrap_or_default();
        let others: Vec<String> = self
            .paths
            .iter()
            .zip(values)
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
        // Table 1 as printed (docs/models/chang-weng.md): exact values, no tolerance.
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
    fn a_setter_applied_in_place_again_and_again_is_with_all_and_puts_base_back_on_errors() {
        // The Monte Carlo's scratch copy: one scenario set sample after sample, failures
        // among them, must equal a fresh copy set once (exactly).
        let base = Scenario::table1();
        let paths = vec![
            p("stage.*.pressure"),
            p("stage.1.water_volume"),
            p("check_valve.pressure_difference"),
            p("simulation.polytropic_exponent"),
            p("environment.temperature"),
        ];
        let setter = Setter::new(&base, paths.clone());
        let mut scratch = base.clone();
        let mut failed = 0;
        for values in [
            [7e5, 5e-4, 2e5, 1.2, 280.0],
            [9e5, 0.003, 2e5, 1.2, 280.0],
            [8e5, 4e-4, -1.0, 1.2, 280.0],
            [8e5, 4e-4, 1e5, 1.1, 0.0],
            [8e5, 4e-4, 1e5, 2.0, 300.0],
            [7.5e5, 6e-4, 3e5, 1.3, 290.0],
        ] {
            let assignments: Vec<(ParamPath, f64)> = paths.iter().copied().zip(values).collect();
            let got = setter.apply(&mut scratch, &base, &values);
            match base.with_all(&assignments) {
                Ok(s) => {
                    assert_eq!(got, Ok(()));
                    assert_eq!(scratch, s);
                }
                Err(e) => {
                    failed += 1;
                    assert_eq!(got, Err(e));
                    // Unset polytropic exponent included.
                    assert_eq!(scratch, base, "put back");
                }
            }
        }
        assert_eq!(failed, 4);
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
