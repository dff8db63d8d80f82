//! A scenario: what one flight needs, changed by parameter path.

use super::params::{
    EnvironmentField, LauncherField, ParachuteField, ParamError, ParamPath, Selector,
    SimulationField, StageField, WindField,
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
    /// [`ParamError::Missing`] for a launch tube, a parachute or a parachute's field it does
    /// not have, or a wind profile's parameter under another profile;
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
        let missing = |reason: String| ParamError::Missing {
            path: path.to_string(),
            reason,
        };
        match *path {
            ParamPath::Launcher(field) => field
                .get(self.rocket.launcher())
                .ok_or_else(|| missing(NO_TUBE.to_owned())),
            ParamPath::Wind(field) => {
                let wind = &self.environment.wind;
                field.get(wind).ok_or_else(|| missing(field.lacking(wind)))
            }
            ParamPath::Parachute { stage, field } => {
                let range = match stage {
                    Selector::One(n) if (1..=stages.len()).contains(&n) => n - 1..n,
                    Selector::One(_) => {
                        return Err(ParamError::OutOfRange {
                            path: path.to_string(),
                            available: stages.len(),
                        })
                    }
                    Selector::All => 0..stages.len(),
                };
                let values = range
                    .map(|i| parachute_value(&self.rocket, i, field).map_err(&missing))
                    .collect::<Result<Vec<f64>, ParamError>>()?;
                pick(Selector::All, values)
            }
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

/// Why a launcher path has nothing to address.
const NO_TUBE: &str = "the rocket has no launch tube: add a [launcher] table with tube_length \
                       and tube_outer_diameter (or tube_outer_area)";

/// The value of `field` of stage `i`'s parachute (from 0), or why there is none.
fn parachute_value(rocket: &Rocket, i: usize, field: ParachuteField) -> Result<f64, String> {
    let Some(parachute) = rocket.stages()[i].parachute() else {
        return Err(format!(
            "stage {} has no parachute: add a [stage.parachute] table to it with \
             drag_coefficient and diameter (or area)",
            i + 1
        ));
    };
    field.get(parachute.spec()).ok_or_else(|| {
        format!(
            "stage {}'s parachute: {}",
            i + 1,
            field.lacking(parachute.spec())
        )
    })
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
    /// A field of the launch tube.
    Tube(LauncherField),
    /// A field of the launcher's pad.
    Pad(LauncherField),
    /// A field of the wind.
    Wind(WindField),
    /// A field of stage `i`'s parachute (from 0).
    Parachute(usize, ParachuteField),
}

impl Slot {
    /// Writes `value` without a check.
    fn write(self, s: &mut Scenario, value: f64) {
        match self {
            Self::Stage(i, field) => field.set(s.rocket.stage_spec_mut_unchecked(i), value),
            Self::Valve(i) => *s.rocket.pressure_difference_mut_unchecked(i) = value,
            Self::Tube(field) => {
                if let Some(t) = s.rocket.tube_spec_mut_unchecked() {
                    field.set_tube(t, value);
                }
            }
            Self::Pad(field) => field.set_pad(s.rocket.launcher_mut_unchecked(), value),
            Self::Wind(field) => field.set(&mut s.environment.wind, value),
            Self::Parachute(i, field) => {
                if let Some(p) = s.rocket.parachute_mut_unchecked(i) {
                    field.set(p.spec_mut_unchecked(), value);
                }
            }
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
            Self::Tube(field) => {
                if let (Some(t), Some(b)) = (
                    s.rocket.tube_spec_mut_unchecked(),
                    field.get(base.rocket.launcher()),
                ) {
                    field.set_tube(t, b);
                }
            }
            Self::Pad(field) => {
                if let Some(b) = field.get(base.rocket.launcher()) {
                    field.set_pad(s.rocket.launcher_mut_unchecked(), b);
                }
            }
            Self::Wind(field) => {
                if let Some(b) = field.get(&base.environment.wind) {
                    field.set(&mut s.environment.wind, b);
                }
            }
            Self::Parachute(i, field) => {
                let old = base.rocket.stages()[i]
                    .parachute()
                    .and_then(|b| field.get(b.spec()));
                if let (Some(p), Some(v)) = (s.rocket.parachute_mut_unchecked(i), old) {
                    field.set(p.spec_mut_unchecked(), v);
                }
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

/// What a path to the `available` stages or valves (`what`) must be.
fn out_of_range(available: usize, what: &str) -> String {
    format!("a path to one of the rocket's {available} {what} (numbered from 1)")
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
    /// The first path that names a stage, valve, launch tube, parachute or parachute field
    /// the rocket lacks, or a wind profile's parameter the wind lacks: its index and what a
    /// path to it must be instead.
    missing: Option<(usize, String)>,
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
            missing: None,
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
                            setter.missing = Some((k, out_of_range(stages, "stages")));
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
                            setter.missing = Some((k, out_of_range(valves, "check valves")));
                            break;
                        }
                    };
                    for i in range {
                        setter.slots.push((k, Slot::Valve(i)));
                        setter.touched.push(valve_name(i));
                    }
                    setter.rocket_changed = true;
                }
                ParamPath::Launcher(field) => {
                    let slot = if field.is_tube() {
                        if scenario.rocket.launcher().tube.is_none() {
                            setter.missing =
                                Some((k, format!("a path to a part of the rocket; {NO_TUBE}")));
                            break;
                        }
                        Slot::Tube(field)
                    } else {
                        Slot::Pad(field)
                    };
                    setter.slots.push((k, slot));
                    setter.touched.push(path.to_string());
                    setter.rocket_changed = true;
                }
                ParamPath::Wind(field) => {
                    let wind = &scenario.environment.wind;
                    if field.get(wind).is_none() {
                        let why = field.lacking(wind);
                        setter.missing =
                            Some((k, format!("a path to a parameter the wind has; {why}")));
                        break;
                    }
                    setter.slots.push((k, Slot::Wind(field)));
                    setter.touched.push(path.to_string());
                    setter.environment_changed = true;
                }
                ParamPath::Parachute { stage, field } => {
                    let range = match stage {
                        Selector::One(n) if (1..=stages).contains(&n) => n - 1..n,
                        Selector::One(_) => {
                            setter.missing = Some((k, out_of_range(stages, "stages")));
                            break;
                        }
                        Selector::All => 0..stages,
                    };
                    if let Some(why) = range
                        .clone()
                        .find_map(|i| parachute_value(&scenario.rocket, i, field).err())
                    {
                        setter.missing =
                            Some((k, format!("a path to a part of the rocket; {why}")));
                        break;
                    }
                    for i in range {
                        setter.slots.push((k, Slot::Parachute(i, field)));
                        setter
                            .touched
                            .push(format!("stage.{}.parachute.{}", i + 1, field.name()));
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
        if let Some((k, allowed)) = &self.missing {
            return Err(ValidationError::new(
                self.paths[*k].to_string(),
                values[*k],
                allowed.clone(),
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
mod tests;
