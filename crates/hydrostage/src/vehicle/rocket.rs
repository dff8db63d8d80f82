use serde::Serialize;

use super::{CheckValve, Stage, StageSpec};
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
}

impl Rocket {
    /// A single-stage rocket.
    pub fn single(name: impl Into<String>, stage: Stage) -> Self {
        Self {
            name: name.into(),
            stages: vec![stage],
            valves: Vec::new(),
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

    /// A stack of `stages` (bottom first) joined by `valves` (one fewer than stages).
    ///
    /// # Errors
    /// No stages; a valve count other than `stages.len() - 1`; or a stage charged to a lower
    /// pressure than the stage below it (the check valve fills the upper stage from the lower
    /// one and lets nothing flow back, so the upper stage can never hold less).
    pub fn new(
        name: impl Into<String>,
        stages: Vec<Stage>,
        valves: Vec<CheckValve>,
    ) -> Result<Self, ValidationError> {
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
        Ok(Self {
            name: name.into(),
            stages,
            valves,
        })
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
        let stages = specs
            .into_iter()
            .enumerate()
            .map(|(i, s)| Stage::new(s).map_err(|e| e.within(&format!("stage.{}", i + 1))))
            .collect::<Result<Vec<_>, _>>()?;
        let valves = pressure_differences
            .iter()
            .enumerate()
            .map(|(i, &dp)| {
                CheckValve::new(dp).map_err(|e| {
                    if pressure_differences.len() == 1 {
                        e.within("check_valve")
                    } else {
                        e.within(&format!("check_valve.{}", i + 1))
                    }
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Self::new(name, stages, valves)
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
            neck_length: StageSpec::DEFAULT_NECK_LENGTH,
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
            neck_length: StageSpec::DEFAULT_NECK_LENGTH,
        };
        // The values are the paper's and pass validation; a failure here is a bug caught by
        // the unit test below, never by users.
        match Self::from_specs("Chang & Weng, Table 1", vec![lower, upper], &[3.75 * atm]) {
            Ok(r) => r,
            Err(e) => unreachable!("the Table 1 rocket is valid: {e}"),
        }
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
}
