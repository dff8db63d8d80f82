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
mod tests {
    use super::*;
    use crate::studies::params::{EnvironmentField, StageField};
    use crate::{Deploy, LaunchTube, LaunchTubeSpec, Launcher, Parachute, ParachuteSpec};

    fn p(s: &str) -> ParamPath {
        ParamPath::parse(s).unwrap()
    }

    /// Table 1 on a 15 mm tube 0.3 m long, stage 1's parachute deploying at separation
    /// (with a speed limit) and stage 2's at a time.
    fn recovered() -> Scenario {
        let base = Scenario::table1();
        let spec = |deploy, max_deploy_speed| ParachuteSpec {
            drag_coefficient: 1.5,
            area: 0.07,
            deploy,
            delay: 0.3,
            inflation_time: ParachuteSpec::DEFAULT_INFLATION_TIME,
            max_deploy_speed,
        };
        let stages = base.rocket.stages();
        let chutes = [
            spec(Deploy::Separation, Some(20.0)),
            spec(Deploy::Time { time_s: 2.5 }, None),
        ];
        let stages = stages
            .iter()
            .zip(chutes)
            .map(|(s, c)| s.clone().with_parachute(Parachute::new(c).unwrap()))
            .collect();
        let tube = LaunchTube::new(LaunchTubeSpec {
            outer_area: 1.767e-4,
            length: 0.3,
            gas_volume: 0.0,
        })
        .unwrap();
        let rocket = Rocket::new(base.rocket.name(), stages, base.rocket.valves().to_vec())
            .unwrap()
            .with_launcher(Launcher::with_tube(tube))
            .unwrap();
        Scenario { rocket, ..base }
    }

    #[test]
    fn tube_and_parachute_paths_read_and_write_their_fields() {
        let base = recovered();
        assert_eq!(base.get(&p("launcher.tube_length")).unwrap(), 0.3);
        assert_eq!(base.get(&p("launcher.tube_outer_area")).unwrap(), 1.767e-4);
        assert_eq!(base.get(&p("launcher.gas_volume")).unwrap(), 0.0);
        assert_eq!(base.get(&p("stage.*.parachute.area")).unwrap(), 0.07);
        assert_eq!(base.get(&p("stage.2.parachute.time")).unwrap(), 2.5);
        assert_eq!(
            base.get(&p("stage.1.parachute.max_deploy_speed")).unwrap(),
            20.0
        );
        let mut paths: Vec<ParamPath> = LauncherField::ALL
            .into_iter()
            .map(ParamPath::Launcher)
            .collect();
        paths.extend(
            [ParachuteField::DragCoefficient, ParachuteField::Area]
                .into_iter()
                .chain([ParachuteField::Delay, ParachuteField::InflationTime])
                .flat_map(|f| [ParamPath::parachute(1, f), ParamPath::parachute(2, f)]),
        );
        paths.push(p("stage.2.parachute.time"));
        paths.push(p("stage.1.parachute.max_deploy_speed"));
        for path in paths {
            let v = base.get(&path).unwrap();
            // Its own value back is the same scenario; a new one reads back as set.
            assert_eq!(base.with(&path, v).unwrap(), base, "{path}");
            let new = if v == 0.0 { 1e-5 } else { v * 0.9 };
            let changed = base.with(&path, new).unwrap();
            assert_eq!(changed.get(&path).unwrap(), new, "{path}");
            assert_ne!(changed, base, "{path}");
        }
        let s = base.with(&p("stage.*.parachute.delay"), 1.0).unwrap();
        for stage in s.rocket.stages() {
            assert_eq!(stage.parachute().unwrap().delay(), 1.0);
        }
        let s = base.with(&p("stage.2.parachute.time"), 4.0).unwrap();
        assert_eq!(
            s.rocket.stages()[1].parachute().unwrap().deploy(),
            Deploy::Time { time_s: 4.0 }
        );
        assert!(matches!(
            base.with(&p("stage.1.parachute.area"), 0.1)
                .unwrap()
                .get(&p("stage.*.parachute.area")),
            Err(ParamError::Differ { .. })
        ));
    }

    #[test]
    fn paths_to_a_tube_or_parachute_the_rocket_lacks_say_so() {
        let bare = Scenario::table1();
        for (path, needle) in [
            (
                "launcher.tube_length",
                "has no launch tube: add a [launcher] table",
            ),
            ("stage.1.parachute.area", "stage 1 has no parachute"),
            ("stage.*.parachute.delay", "stage 1 has no parachute"),
        ] {
            match bare.get(&p(path)) {
                Err(e @ ParamError::Missing { .. }) => {
                    assert!(e.to_string().starts_with(path), "{e}");
                    assert!(e.to_string().contains(needle), "{e}");
                }
                other => panic!("{path}: {other:?}"),
            }
            let e = bare.with(&p(path), 0.1).unwrap_err();
            assert_eq!((e.field.as_str(), e.value), (path, 0.1));
            assert!(e.allowed.contains(needle), "{e}");
        }
        let base = recovered();
        for (path, needle) in [
            (
                "stage.1.parachute.time",
                "stage 1's parachute: it deploys at separation",
            ),
            (
                "stage.2.parachute.height",
                "stage 2's parachute: it deploys at time",
            ),
            ("stage.*.parachute.time", "stage 1's parachute"),
            (
                "stage.2.parachute.max_deploy_speed",
                "no max_deploy_speed is given",
            ),
        ] {
            let e = base.get(&p(path)).unwrap_err();
            assert!(matches!(e, ParamError::Missing { .. }), "{e:?}");
            assert!(e.to_string().contains(needle), "{e}");
            let e = base.with(&p(path), 1.0).unwrap_err();
            assert_eq!(e.field, path);
            assert!(e.allowed.contains(needle), "{e}");
        }
        assert!(matches!(
            base.get(&p("stage.3.parachute.area")),
            Err(ParamError::OutOfRange { available: 2, .. })
        ));
        assert_eq!(
            base.with(&p("stage.3.parachute.area"), 1.0)
                .unwrap_err()
                .field,
            "stage.3.parachute.area"
        );
    }

    #[test]
    fn invalid_tube_and_parachute_values_name_the_path() {
        let base = recovered();
        let nozzle = base.rocket.stages()[0].nozzle_area();
        for (path, value, field) in [
            (
                "launcher.tube_outer_area",
                nozzle,
                "launcher.tube_outer_area",
            ),
            ("launcher.tube_outer_area", -1.0, "launcher.tube_outer_area"),
            ("launcher.tube_length", 20.0, "launcher.tube_length"),
            ("launcher.tube_length", -0.1, "launcher.tube_length"),
            ("launcher.gas_volume", f64::NAN, "launcher.gas_volume"),
            ("stage.2.parachute.area", 0.0, "stage.2.parachute.area"),
            (
                "stage.1.parachute.drag_coefficient",
                0.0,
                "stage.1.parachute.drag_coefficient",
            ),
            ("stage.*.parachute.delay", -1.0, "stage.1.parachute.delay"),
            (
                "stage.2.parachute.inflation_time",
                1e5,
                "stage.2.parachute.inflation_time",
            ),
            ("stage.2.parachute.time", -2.0, "stage.2.parachute.time"),
            (
                "stage.1.parachute.max_deploy_speed",
                0.0,
                "stage.1.parachute.max_deploy_speed",
            ),
        ] {
            let e = base.with(&p(path), value).unwrap_err();
            assert_eq!(e.field, field, "{path} = {value}: {e}");
            assert!(!e.allowed.is_empty());
        }
        // Filling the gas space: 2.5 L − 0.6 L over 1.767 cm² is 10.75 m, beyond the
        // envelope's 10 m; a tube of 5 m fits the envelope but not the bottle once the
        // water fills most of it.
        let e = base
            .with_all(&[
                (p("launcher.tube_length"), 5.0),
                (p("stage.1.water_volume"), 0.0024),
            ])
            .unwrap_err();
        assert_eq!(e.field, "launcher.tube_length", "{e}");
        // A nozzle narrowed below the tube breaks the tube's rule: the error names the
        // path set.
        let e = base.with(&p("stage.1.nozzle_area"), 1.0e-4).unwrap_err();
        assert_eq!(e.field, "stage.1.nozzle_area");
        assert!(e.allowed.contains("launcher.tube_outer_area"), "{e}");
    }

    #[test]
    fn a_setter_of_tube_and_parachute_paths_in_place_is_with_all() {
        let base = recovered();
        let paths = vec![
            p("launcher.tube_length"),
            p("launcher.gas_volume"),
            p("stage.*.parachute.area"),
            p("stage.2.parachute.time"),
            p("stage.1.parachute.max_deploy_speed"),
        ];
        let setter = Setter::new(&base, paths.clone());
        let mut scratch = base.clone();
        let mut failed = 0;
        for values in [
            [0.2, 1e-5, 0.1, 3.0, 15.0],
            [0.4, 0.0, -0.1, 3.0, 15.0],
            [0.25, 2e-5, 0.08, 2.0, 25.0],
            [30.0, 0.0, 0.08, 2.0, 25.0],
            [0.3, 0.0, 0.07, -1.0, 20.0],
            [0.1, 5e-5, 0.05, 1.5, 10.0],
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
                    assert_eq!(scratch, base, "put back");
                }
            }
        }
        assert_eq!(failed, 3);
    }

    /// Table 1 with a wind of `profile` (3 m/s from the west, given at 10 m).
    fn windy(profile: crate::physics::wind::WindProfile) -> Scenario {
        let mut s = Scenario::table1();
        s.environment.wind = crate::Wind {
            speed: 3.0,
            direction: 1.5 * std::f64::consts::PI,
            reference_height: 10.0,
            profile,
        };
        s
    }

    #[test]
    fn pad_and_wind_paths_read_and_write_their_fields() {
        use crate::physics::wind::WindProfile;
        use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
        let base = Scenario::table1();
        // The defaults (Launcher::default, Wind::default): a vertical pad on the ground with
        // no rail, calm air given at 10 m.
        for (path, value) in [
            ("launcher.elevation", FRAC_PI_2),
            ("launcher.azimuth", 0.0),
            ("launcher.rail_length", 0.0),
            ("launcher.pad_height", 0.0),
            ("environment.wind.speed", 0.0),
            ("environment.wind.direction", 0.0),
            ("environment.wind.reference_height", 10.0),
        ] {
            assert_eq!(base.get(&p(path)), Ok(value), "{path}");
        }
        let power = windy(WindProfile::Power {
            exponent: 1.0 / 7.0,
        });
        let log = windy(WindProfile::Log {
            roughness_length_m: 0.03,
        });
        for (scenario, path, value) in [
            (&base, "launcher.elevation", FRAC_PI_4),
            (&base, "launcher.azimuth", 1.5),
            (&base, "launcher.rail_length", 0.5),
            (&base, "launcher.pad_height", 0.25),
            (&base, "environment.wind.speed", 3.0),
            (&base, "environment.wind.direction", 4.7),
            (&base, "environment.wind.reference_height", 2.0),
            (&power, "environment.wind.exponent", 0.2),
            (&log, "environment.wind.roughness_length", 0.1),
        ] {
            let path = p(path);
            let old = scenario.get(&path).unwrap();
            // Its own value back is the same scenario; a new one reads back as set.
            assert_eq!(scenario.with(&path, old).unwrap(), *scenario, "{path}");
            let changed = scenario.with(&path, value).unwrap();
            assert_eq!(changed.get(&path), Ok(value), "{path}");
            assert_ne!(changed, *scenario, "{path}");
        }
        // Each path sets its own field and nothing else.
        let s = base.with(&p("launcher.elevation"), FRAC_PI_4).unwrap();
        assert_eq!(s.rocket.launcher().elevation, FRAC_PI_4);
        let s = base.with(&p("launcher.pad_height"), 0.25).unwrap();
        assert_eq!(s.rocket.launcher().pad_height, 0.25);
        assert_eq!(s.rocket.launcher().elevation, FRAC_PI_2);
        let s = base.with(&p("environment.wind.speed"), 3.0).unwrap();
        assert_eq!(s.environment.wind.speed, 3.0);
        assert_eq!(s.rocket, base.rocket);
        let s = power.with(&p("environment.wind.exponent"), 0.2).unwrap();
        assert_eq!(
            s.environment.wind.profile,
            WindProfile::Power { exponent: 0.2 }
        );
        // A pad path keeps the tube of a rocket on one.
        let tubed = recovered();
        let s = tubed.with(&p("launcher.rail_length"), 1.0).unwrap();
        assert_eq!(s.rocket.launcher().tube, tubed.rocket.launcher().tube);
        assert_eq!(s.rocket.launcher().rail_length, 1.0);
    }

    #[test]
    fn invalid_pad_and_wind_values_are_refused_naming_the_path() {
        use crate::physics::wind::WindProfile;
        let base = Scenario::table1();
        let power = windy(WindProfile::Power {
            exponent: 1.0 / 7.0,
        });
        let log = windy(WindProfile::Log {
            roughness_length_m: 0.03,
        });
        // The envelope's ranges (vehicle/envelope.rs): elevation 1° to 90°, rail 0 to 20 m,
        // pad 0 to 1000 m, wind 0 to 40 m/s given at 0.01 to 1000 m, exponent 0.01 to 1,
        // roughness length 1e-5 to 10 m and below the reference height (10 m here).
        for (scenario, path, value) in [
            (&base, "launcher.elevation", 0.0),
            (&base, "launcher.elevation", 1.6),
            (&base, "launcher.azimuth", f64::NAN),
            (&base, "launcher.rail_length", -0.1),
            (&base, "launcher.rail_length", 25.0),
            (&base, "launcher.pad_height", -0.25),
            (&base, "environment.wind.speed", 50.0),
            (&base, "environment.wind.speed", -1.0),
            (&base, "environment.wind.direction", f64::INFINITY),
            (&base, "environment.wind.reference_height", 0.0),
            (&power, "environment.wind.exponent", 0.0),
            (&log, "environment.wind.roughness_length", 10.0),
        ] {
            let e = scenario.with(&p(path), value).unwrap_err();
            assert_eq!(e.field, path, "{path} = {value}: {e}");
            assert!(
                e.value == value || (e.value.is_nan() && value.is_nan()),
                "{e}"
            );
            assert!(!e.allowed.is_empty());
        }
        // A profile's parameter under another profile: nothing to read or set.
        for (scenario, path, needle) in [
            (
                &base,
                "environment.wind.exponent",
                "the wind's profile is uniform, so it has no exponent",
            ),
            (
                &power,
                "environment.wind.roughness_length",
                "the wind's profile is power, so it has no roughness_length",
            ),
            (&log, "environment.wind.exponent", "set profile = \"power\""),
        ] {
            match scenario.get(&p(path)) {
                Err(e @ ParamError::Missing { .. }) => {
                    assert!(e.to_string().starts_with(path), "{e}");
                    assert!(e.to_string().contains(needle), "{e}");
                }
                other => panic!("{path}: {other:?}"),
            }
            let e = scenario.with(&p(path), 0.1).unwrap_err();
            assert_eq!((e.field.as_str(), e.value), (path, 0.1));
            assert!(e.allowed.contains(needle), "{e}");
        }
    }

    #[test]
    fn a_setter_of_pad_and_wind_paths_in_place_is_with_all() {
        use crate::physics::wind::WindProfile;
        let base = windy(WindProfile::Log {
            roughness_length_m: 0.03,
        });
        let paths = vec![
            p("launcher.elevation"),
            p("launcher.pad_height"),
            p("environment.wind.speed"),
            p("environment.wind.direction"),
            p("environment.wind.roughness_length"),
        ];
        let setter = Setter::new(&base, paths.clone());
        let mut scratch = base.clone();
        let mut failed = 0;
        for values in [
            [0.8, 0.25, 2.0, 0.5, 0.05],
            [0.0, 0.25, 2.0, 0.5, 0.05],
            [1.2, 0.5, 41.0, 0.5, 0.05],
            [1.0, 0.0, 5.0, 3.0, 0.1],
            [1.0, 0.0, 5.0, 3.0, 12.0],
            [0.5, 2.0, 0.0, -1.0, 0.001],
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
                    assert_eq!(scratch, base, "put back");
                }
            }
        }
        // Elevation 0, a 41 m/s wind and a roughness length above the reference height.
        assert_eq!(failed, 3);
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
