use serde::Serialize;

use super::{CheckValve, LaunchTubeSpec, Launcher, Parachute, Stage, StageSpec};
use crate::error::ValidationError;

/// A water rocket: one stage, or a stack of stages joined by check valves.
///
/// Stages are ordered bottom first (stage 1 fires first, as in the paper); valve `i` joins
/// stage `i + 1` (below) to stage `i + 2` (above), counting stages from 1. The paper flies
/// two stages; the flight code handles any number, so more stages are a file-format
/// extension, not a rewrite.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Rocket {
    name: String,
    stages: Vec<Stage>,
    valves: Vec<CheckValve>,
    /// What it starts from (serialized only when it has a tube).
    #[serde(skip_serializing_if = "Launcher::is_bare")]
    launcher: Launcher,
}

impl Rocket {
    /// A single-stage rocket.
    pub fn single(name: impl Into<String>, stage: Stage) -> Self {
        Self {
            name: name.into(),
            stages: vec![stage],
            valves: Vec::new(),
            launcher: Launcher::default(),
        }
    }

    /// A two-stage rocket: `lower` fires first, `upper` after the valve lets go.
    ///
    /// # Errors
    /// As [`Rocket::new`].
    pub fn two_stage(
        name: impl Into<String>,
        lower: Stage,
        valve: CheckValve,
        upper: Stage,
    ) -> Result<Self, ValidationError> {
        Self::new(name, vec![lower, upper], vec![valve])
    }

    /// The most stages a rocket may have.
    pub const MAX_STAGES: usize = 10;

    /// A stack of `stages` (bottom first) joined by `valves` (one fewer than stages).
    ///
    /// # Errors
    /// No stages or more than [`Rocket::MAX_STAGES`]; a valve count other than
    /// `stages.len() - 1`; or a stage charged to a lower pressure than the stage below it
    /// (the check valve fills the upper stage from the lower one and lets nothing flow
    /// back, so the upper stage can never hold less).
    pub fn new(
        name: impl Into<String>,
        stages: Vec<Stage>,
        valves: Vec<CheckValve>,
    ) -> Result<Self, ValidationError> {
        Self::check_stack(&stages, &valves)?;
        Ok(Self {
            name: name.into(),
            stages,
            valves,
            launcher: Launcher::default(),
        })
    }

    /// The rocket on `launcher`.
    ///
    /// # Errors
    /// A launch tube that does not fit the first stage: as wide as its nozzle or wider, or
    /// filling its gas space (`launcher.tube_outer_area`, `launcher.tube_length`).
    pub fn with_launcher(mut self, launcher: Launcher) -> Result<Self, ValidationError> {
        launcher.check_pad()?;
        if let Some(tube) = &launcher.tube {
            tube.check_fit(&self.stages[0])?;
        }
        self.launcher = launcher;
        Ok(self)
    }

    /// What the rocket starts from.
    pub fn launcher(&self) -> &Launcher {
        &self.launcher
    }

    /// The launch tube's spec, to change in place without a check: as
    /// [`stage_spec_mut_unchecked`](Self::stage_spec_mut_unchecked). `None` without a tube.
    pub(crate) fn tube_spec_mut_unchecked(&mut self) -> Option<&mut LaunchTubeSpec> {
        self.launcher.tube.as_mut().map(|t| t.spec_mut_unchecked())
    }

    /// The parachute of stage `i` (from 0), to change in place without a check: as
    /// [`stage_spec_mut_unchecked`](Self::stage_spec_mut_unchecked). `None` without one.
    pub(crate) fn parachute_mut_unchecked(&mut self, i: usize) -> Option<&mut Parachute> {
        self.stages[i].parachute_mut_unchecked()
    }

    /// At most [`Rocket::MAX_STAGES`] stages: checked before anything else, so that a
    /// file of hundreds of stages is refused before any of them is built (a flight's record
    /// keeps every stage at every sample).
    fn check_count(n: usize) -> Result<(), ValidationError> {
        if n > Self::MAX_STAGES {
            return Err(ValidationError::new(
                "stage",
                n as f64,
                format!(
                    "at most {} stages: the stacks builders fly have two or three, and a \
                     flight's record grows with the stages",
                    Self::MAX_STAGES
                ),
            ));
        }
        Ok(())
    }

    /// The rules of [`Rocket::new`].
    fn check_stack(stages: &[Stage], valves: &[CheckValve]) -> Result<(), ValidationError> {
        Self::check_count(stages.len())?;
        if stages.is_empty() {
            return Err(ValidationError::new(
                "stage",
                0.0,
                "at least one stage (bottom stage first)",
            ));
        }
        if valves.len() + 1 != stages.len() {
            return Err(ValidationError::new(
                "check_valve",
                valves.len() as f64,
                format!(
                    "{} check valve(s) for {} stage(s): one between each pair of stages",
                    stages.len() - 1,
                    stages.len()
                ),
            ));
        }
        for (i, pair) in stages.windows(2).enumerate() {
            if pair[1].pressure() < pair[0].pressure() {
                return Err(ValidationError::new(
                    format!("stage.{}.pressure", i + 2),
                    pair[1].pressure(),
                    format!(
                        "at least the pressure of stage {} below it ({} Pa): the check valve \
                         fills the upper stage from the lower one and lets nothing flow back",
                        i + 1,
                        pair[0].pressure()
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Builds the stages from specs and the valves from their DPs, naming any bad field
    /// with its stage number (`stage.2.nozzle_area`).
    ///
    /// # Errors
    /// The first invalid value, as [`Stage::new`], [`CheckValve::new`] and [`Rocket::new`].
    pub fn from_specs(
        name: impl Into<String>,
        specs: Vec<StageSpec>,
        pressure_differences: &[f64],
    ) -> Result<Self, ValidationError> {
        Self::check_count(specs.len())?;
        let stages = specs
            .into_iter()
            .enumerate()
            .map(|(i, s)| Stage::new(s).map_err(|e| stage_error(i, e)))
            .collect::<Result<Vec<_>, _>>()?;
        let n = pressure_differences.len();
        let valves = pressure_differences
            .iter()
            .enumerate()
            .map(|(i, &dp)| CheckValve::new(dp).map_err(|e| valve_error(n, i, e)))
            .collect::<Result<Vec<_>, _>>()?;
        Self::new(name, stages, valves)
    }

    /// Checks the rocket again after an in-place change
    /// ([`stage_spec_mut_unchecked`](Self::stage_spec_mut_unchecked),
    /// [`pressure_difference_mut_unchecked`](Self::pressure_difference_mut_unchecked)):
    /// the same rules in the same order as [`Rocket::from_specs`], so the same first error
    /// as building the rocket afresh from its specs, and no allocation when it is valid.
    ///
    /// # Errors
    /// As [`Rocket::from_specs`].
    pub(crate) fn recheck(&self) -> Result<(), ValidationError> {
        for (i, s) in self.stages.iter().enumerate() {
            s.recheck().map_err(|e| stage_error(i, e))?;
        }
        let n = self.valves.len();
        for (i, v) in self.valves.iter().enumerate() {
            CheckValve::new(v.pressure_difference()).map_err(|e| valve_error(n, i, e))?;
        }
        Self::check_stack(&self.stages, &self.valves)?;
        self.launcher.check_pad()?;
        if let Some(tube) = &self.launcher.tube {
            tube.check_fit(&self.stages[0])?;
        }
        Ok(())
    }

    /// The launcher, to change its pad's fields in place without a check: as
    /// [`stage_spec_mut_unchecked`](Self::stage_spec_mut_unchecked).
    pub(crate) fn launcher_mut_unchecked(&mut self) -> &mut Launcher {
        &mut self.launcher
    }

    /// The spec of stage `i` (from 0), to change in place without a check: crate-internal,
    /// for a study's scratch copy that sets the same fields sample after sample. The caller
    /// must [`recheck`](Self::recheck) before the rocket is used, and put valid values back
    /// if that fails. Panics if `i` is out of range (callers resolve it first).
    pub(crate) fn stage_spec_mut_unchecked(&mut self, i: usize) -> &mut StageSpec {
        self.stages[i].spec_mut_unchecked()
    }

    /// DP of valve `i` (from 0), to change in place without a check: as
    /// [`stage_spec_mut_unchecked`](Self::stage_spec_mut_unchecked).
    pub(crate) fn pressure_difference_mut_unchecked(&mut self, i: usize) -> &mut f64 {
        self.valves[i].pressure_difference_mut_unchecked()
    }

    /// The rocket's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The stages, bottom first.
    pub fn stages(&self) -> &[Stage] {
        &self.stages
    }
    /// The check valves; `valves()[i]` sits on top of `stages()[i]`.
    pub fn valves(&self) -> &[CheckValve] {
        &self.valves
    }

    /// The rocket of the paper's validation case (Table 1), values as printed.
    pub fn chang_weng_table1() -> Self {
        let atm = 101_325.0;
        let lower = StageSpec {
            name: "first".into(),
            dry_mass: 0.195,
            bottle_volume: 0.0025,
            water_volume: 0.0006,
            pressure: 810_400.0,
            inner_area: 0.00567,
            outer_area: 0.00571,
            nozzle_area: 0.00028,
            drag_coefficient: 0.55,
            discharge_coefficient: StageSpec::DEFAULT_DISCHARGE_COEFFICIENT,
            neck_length: StageSpec::default_neck_length(0.00567, 0.00028),
        };
        let upper = StageSpec {
            name: "second".into(),
            dry_mass: 0.174,
            bottle_volume: 0.0006,
            water_volume: 0.00012,
            pressure: 810_400.0,
            inner_area: 0.00363,
            outer_area: 0.00369,
            nozzle_area: 0.000012,
            drag_coefficient: 0.55,
            discharge_coefficient: StageSpec::DEFAULT_DISCHARGE_COEFFICIENT,
            neck_length: StageSpec::default_neck_length(0.00363, 0.000012),
        };
        // The values are the paper's and pass validation; a failure here is a bug caught by
        // the unit test below, never by users.
        match Self::from_specs("Chang & Weng, Table 1", vec![lower, upper], &[3.75 * atm]) {
            Ok(r) => r,
            Err(e) => unreachable!("the Table 1 rocket is valid: {e}"),
        }
    }
}

/// A stage's error, named with its number (`stage.2.nozzle_area`).
fn stage_error(i: usize, e: ValidationError) -> ValidationError {
    e.within(&format!("stage.{}", i + 1))
}

/// A valve's error, named with its number unless it is the only one.
fn valve_error(valves: usize, i: usize, e: ValidationError) -> ValidationError {
    if valves == 1 {
        e.within("check_valve")
    } else {
        e.within(&format!("check_valve.{}", i + 1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table1_is_two_stages() {
        let r = Rocket::chang_weng_table1();
        assert_eq!(r.stages().len(), 2);
        assert_eq!(r.valves()[0].pressure_difference(), 379_968.75);
    }

    #[test]
    fn structure_is_checked() {
        let r = Rocket::chang_weng_table1();
        let s = r.stages().to_vec();
        assert_eq!(Rocket::new("x", vec![], vec![]).unwrap_err().field, "stage");
        assert_eq!(
            Rocket::new("x", s.clone(), vec![]).unwrap_err().field,
            "check_valve"
        );
        let mut low = s[1].spec().clone();
        low.pressure = 500_000.0;
        let err = Rocket::from_specs("x", vec![s[0].spec().clone(), low], &[1e5]).unwrap_err();
        assert_eq!(err.field, "stage.2.pressure");
        let mut bad = s[1].spec().clone();
        bad.nozzle_area = 1.0;
        let err = Rocket::from_specs("x", vec![s[0].spec().clone(), bad], &[1e5]).unwrap_err();
        assert_eq!(err.field, "stage.2.nozzle_area");
        let err = Rocket::from_specs("x", vec![s[0].spec().clone(), s[1].spec().clone()], &[-1.0])
            .unwrap_err();
        assert_eq!(err.field, "check_valve.pressure_difference");
    }

    #[test]
    fn recheck_after_an_in_place_change_is_from_specs_on_the_changed_values() {
        let base = Rocket::chang_weng_table1();
        type Edit = fn(&mut Rocket);
        let edits: [Edit; 7] = [
            |r| r.stage_spec_mut_unchecked(1).nozzle_area = 1.0,
            |r| r.stage_spec_mut_unchecked(0).water_volume = 0.003,
            |r| *r.pressure_difference_mut_unchecked(0) = -1.0,
            |r| r.stage_spec_mut_unchecked(1).pressure = 500_000.0,
            // Two broken rules: the first in from_specs's order (stages, valves, stack).
            |r| {
                *r.pressure_difference_mut_unchecked(0) = f64::INFINITY;
                r.stage_spec_mut_unchecked(1).pressure = 500_000.0;
                r.stage_spec_mut_unchecked(1).dry_mass = 0.0;
            },
            |r| {
                *r.pressure_difference_mut_unchecked(0) = f64::INFINITY;
                r.stage_spec_mut_unchecked(1).pressure = 500_000.0;
            },
            |r| r.stage_spec_mut_unchecked(0).water_volume = 0.0001,
        ];
        let mut failed = 0;
        for edit in edits {
            let mut r = base.clone();
            edit(&mut r);
            let specs = r.stages().iter().map(|s| s.spec().clone()).collect();
            let dps: Vec<f64> = r.valves().iter().map(|v| v.pressure_difference()).collect();
            let fresh = Rocket::from_specs(r.name(), specs, &dps);
            assert_eq!(r.recheck(), fresh.clone().map(drop));
            match fresh {
                Ok(f) => assert_eq!(f, r),
                Err(_) => failed += 1,
            }
        }
        assert_eq!(failed, 6);
    }
}
