use serde::Serialize;

use super::{envelope, Parachute};
use crate::error::{check, ValidationError};

/// What a stage is made of, as given: plain SI numbers, not yet checked.
///
/// Turn it into a [`Stage`] with [`Stage::new`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StageSpec {
    /// A name for messages and output, e.g. `"first"`.
    pub name: String,
    /// Dry (shell) mass W, kg.
    pub dry_mass: f64,
    /// Bottle volume Ψ_b, m³.
    pub bottle_volume: f64,
    /// Water loaded at launch Ψ_w, m³ (zero: an air-only stage).
    pub water_volume: f64,
    /// Absolute air pressure at launch P_i, Pa.
    pub pressure: f64,
    /// Inner cross-section A_i, m² (the water column is a cylinder of this area).
    pub inner_area: f64,
    /// Outer cross-section A_cs that the drag acts on, m².
    pub outer_area: f64,
    /// Nozzle outlet area A_e, m².
    pub nozzle_area: f64,
    /// Drag coefficient C_D referred to `outer_area`, dimensionless.
    pub drag_coefficient: f64,
    /// Discharge coefficient C_d of the nozzle, in (0, 1] (1: an ideal nozzle). Used by
    /// the refined model only: the paper has none.
    pub discharge_coefficient: f64,
    /// Inertance length L_n of the neck and nozzle, m: `∫ A_e / A(z) dz` from the
    /// cylinder's end to the outlet (0: a sharp-edged orifice in a flat end). Used by the
    /// refined model only, as part of the water's inertance; see
    /// [`StageSpec::default_neck_length`].
    pub neck_length: f64,
}

impl StageSpec {
    /// Default discharge coefficient: an ideal nozzle.
    pub const DEFAULT_DISCHARGE_COEFFICIENT: f64 = 1.0;

    /// The straight neck of a PET bottle, m: the PCO 1881 finish and the short
    /// cylinder below it, about 2 cm.
    pub const BOTTLE_NECK: f64 = 0.02;
    /// The bore of a PET bottle's neck, m (PCO 1881: 21.7 mm).
    pub const BOTTLE_NECK_BORE: f64 = 0.0217;

    /// The default inertance length `∫ A_e / A(z) dz` of a nozzle of area `nozzle_area`
    /// (diameter d) on a cylinder of `inner_area` (diameter D), m: a PET bottle's neck of
    /// bore `d_n = max(d, 21.7 mm)` (a smaller outlet is a restrictor in it) and length
    /// [`BOTTLE_NECK`](Self::BOTTLE_NECK), below a conical shoulder from D to d_n over
    /// `L_s = 0.75 (D − d_n)` (a 34° half-angle, as on soda bottles), and the outlet's end
    /// correction, 0.6 of its radius (as in acoustics):
    /// `L_n = (d/d_n)² (L_neck + L_s d_n/D) + 0.3 d`. A 2 L bottle (D = 100 mm, d = 21.7 mm)
    /// comes to 39 mm. The water in the neck takes this length to start: with 0 the outflow
    /// starts in no time and the shell's acceleration spikes for microseconds, which no
    /// measured thrust curve shows.
    pub fn default_neck_length(inner_area: f64, nozzle_area: f64) -> f64 {
        let diameter = |a: f64| (4.0 * a / std::f64::consts::PI).sqrt();
        let (big, d) = (diameter(inner_area), diameter(nozzle_area));
        let bore = d.max(Self::BOTTLE_NECK_BORE);
        let shoulder = 0.75 * (big - bore).max(0.0);
        (d / bore).powi(2) * (Self::BOTTLE_NECK + shoulder * bore / big) + 0.3 * d
    }
}

/// One validated stage of a water rocket, with its parachute if it carries one. All
/// values SI.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stage {
    #[serde(flatten)]
    spec: StageSpec,
    #[serde(skip_serializing_if = "Option::is_none")]
    parachute: Option<Parachute>,
}

impl Stage {
    /// Validates `spec`.
    ///
    /// # Errors
    /// A [`ValidationError`] naming the first field that is not finite or out of range:
    /// every value must lie in its range of the validity envelope ([`crate::envelope`]);
    /// water must be >= 0 and less than the bottle volume; the nozzle must be smaller than
    /// the inner area and the outer area at least the inner area; the pressure must be > 0
    /// (the check against ambient pressure needs the environment and is made when a flight
    /// starts).
    pub fn new(spec: StageSpec) -> Result<Self, ValidationError> {
        Self::check(&spec)?;
        Ok(Self {
            spec,
            parachute: None,
        })
    }

    /// The stage carrying `parachute`.
    pub fn with_parachute(mut self, parachute: Parachute) -> Self {
        self.parachute = Some(parachute);
        self
    }

    /// The stage charged to `pressure` Pa instead, without a check: for the flight, whose
    /// launch tube leaves the first stage at a lower pressure than its charge.
    pub(crate) fn with_pressure_unchecked(&self, pressure: f64) -> Self {
        let mut s = self.clone();
        s.spec.pressure = pressure;
        s
    }

    /// Takes the parachute off.
    pub(crate) fn clear_parachute(&mut self) {
        self.parachute = None;
    }

    /// The stage's parachute, if it carries one.
    pub fn parachute(&self) -> Option<&Parachute> {
        self.parachute.as_ref()
    }

    /// The parachute, to change in place without a check: as
    /// [`spec_mut_unchecked`](Self::spec_mut_unchecked).
    pub(crate) fn parachute_mut_unchecked(&mut self) -> Option<&mut Parachute> {
        self.parachute.as_mut()
    }

    /// The rules of [`Stage::new`], on a spec in place.
    fn check(spec: &StageSpec) -> Result<(), ValidationError> {
        envelope::DRY_MASS.check("dry_mass", spec.dry_mass)?;
        envelope::BOTTLE_VOLUME.check("bottle_volume", spec.bottle_volume)?;
        check::non_negative("water_volume", spec.water_volume, "m³")?;
        if spec.water_volume >= spec.bottle_volume {
            return Err(ValidationError::new(
                "water_volume",
                spec.water_volume,
                format!(
                    "less than bottle_volume ({} m³): the stage needs some air",
                    spec.bottle_volume
                ),
            ));
        }
        check::positive("pressure", spec.pressure, "Pa (absolute)")?;
        envelope::PRESSURE.check("pressure", spec.pressure)?;
        envelope::INNER_AREA.check("inner_area", spec.inner_area)?;
        envelope::NOZZLE_AREA.check("nozzle_area", spec.nozzle_area)?;
        if spec.nozzle_area >= spec.inner_area {
            return Err(ValidationError::new(
                "nozzle_area",
                spec.nozzle_area,
                format!("less than inner_area ({} m²)", spec.inner_area),
            ));
        }
        envelope::OUTER_AREA.check("outer_area", spec.outer_area)?;
        if spec.outer_area < spec.inner_area {
            return Err(ValidationError::new(
                "outer_area",
                spec.outer_area,
                format!("at least inner_area ({} m²)", spec.inner_area),
            ));
        }
        envelope::DRAG_COEFFICIENT.check_up_to("drag_coefficient", spec.drag_coefficient)?;
        let cd = spec.discharge_coefficient;
        if !(cd.is_finite() && cd > 0.0 && cd <= 1.0) {
            return Err(ValidationError::new(
                "discharge_coefficient",
                cd,
                "a number > 0 and <= 1 (1: an ideal nozzle)",
            ));
        }
        envelope::NECK_LENGTH.check_up_to("neck_length", spec.neck_length)?;
        Ok(())
    }

    /// Checks the stage again, as [`Stage::new`] would, after
    /// [`spec_mut_unchecked`](Self::spec_mut_unchecked).
    ///
    /// # Errors
    /// As [`Stage::new`].
    pub(crate) fn recheck(&self) -> Result<(), ValidationError> {
        Self::check(&self.spec)?;
        match &self.parachute {
            Some(p) => Parachute::check(p.spec()),
            None => Ok(()),
        }
    }

    /// The spec, to change in place without a check: crate-internal, for a study's
    /// scratch copy that sets the same fields sample after sample. The caller must
    /// [`recheck`](Self::recheck) (through [`Rocket::recheck`](crate::Rocket)) before the
    /// stage is used, and put valid values back if that fails.
    pub(crate) fn spec_mut_unchecked(&mut self) -> &mut StageSpec {
        &mut self.spec
    }

    /// The values this stage was built from.
    pub fn spec(&self) -> &StageSpec {
        &self.spec
    }
    /// Name for messages and output.
    pub fn name(&self) -> &str {
        &self.spec.name
    }
    /// Dry mass W, kg.
    pub fn dry_mass(&self) -> f64 {
        self.spec.dry_mass
    }
    /// Bottle volume Ψ_b, m³.
    pub fn bottle_volume(&self) -> f64 {
        self.spec.bottle_volume
    }
    /// Water volume at launch, m³.
    pub fn water_volume(&self) -> f64 {
        self.spec.water_volume
    }
    /// Air volume at launch Ψ_air(0) = Ψ_b − Ψ_w, m³.
    pub fn air_volume(&self) -> f64 {
        self.spec.bottle_volume - self.spec.water_volume
    }
    /// Absolute launch pressure P_i(0), Pa.
    pub fn pressure(&self) -> f64 {
        self.spec.pressure
    }
    /// Inner cross-section A_i, m².
    pub fn inner_area(&self) -> f64 {
        self.spec.inner_area
    }
    /// Outer (drag) cross-section A_cs, m².
    pub fn outer_area(&self) -> f64 {
        self.spec.outer_area
    }
    /// Nozzle outlet area A_e, m².
    pub fn nozzle_area(&self) -> f64 {
        self.spec.nozzle_area
    }
    /// Drag coefficient C_D.
    pub fn drag_coefficient(&self) -> f64 {
        self.spec.drag_coefficient
    }
    /// Discharge coefficient C_d, in (0, 1].
    pub fn discharge_coefficient(&self) -> f64 {
        self.spec.discharge_coefficient
    }
    /// Neck and nozzle length L_n, m.
    pub fn neck_length(&self) -> f64 {
        self.spec.neck_length
    }
    /// Area ratio r = A_e / A_i (in (0, 1)).
    pub fn area_ratio(&self) -> f64 {
        self.spec.nozzle_area / self.spec.inner_area
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn table1_second() -> StageSpec {
        StageSpec {
            name: "second".into(),
            dry_mass: 0.174,
            bottle_volume: 0.0006,
            water_volume: 0.00012,
            pressure: 810_400.0,
            inner_area: 0.00363,
            outer_area: 0.00369,
            nozzle_area: 0.000012,
            drag_coefficient: 0.55,
            discharge_coefficient: 1.0,
            neck_length: 0.0,
        }
    }

    fn rejects(field: &str, f: impl FnOnce(&mut StageSpec)) {
        let mut spec = table1_second();
        f(&mut spec);
        let err = Stage::new(spec).expect_err(field);
        assert_eq!(err.field, field, "{err}");
        assert!(!err.allowed.is_empty());
    }

    /// A 2 L soda bottle (D = 100 mm, d = 21.7 mm): 20 mm of neck, 0.75 × 78.3 mm of
    /// shoulder at d/D = 0.217 (12.7 mm), and 0.3 d (6.5 mm) of end correction: 39.2 mm by
    /// hand. A 4 mm restrictor in the same neck: (4/21.7)² of the neck and shoulder plus
    /// 1.2 mm.
    #[test]
    fn the_default_neck_is_a_bottles() {
        let area = |d: f64| std::f64::consts::PI * d * d / 4.0;
        let soda = StageSpec::default_neck_length(area(0.1), area(0.0217));
        assert!((soda - 0.0392).abs() < 1e-4, "{soda}");
        let restrictor = StageSpec::default_neck_length(area(0.1), area(0.004));
        let by_hand = (0.004_f64 / 0.0217).powi(2) * (0.02 + 0.75 * 0.0783 * 0.217) + 0.0012;
        assert!(
            (restrictor - by_hand).abs() < 1e-6,
            "{restrictor} {by_hand}"
        );
    }

    #[test]
    fn accepts_the_paper_stage_and_air_only_stages() {
        assert!(Stage::new(table1_second()).is_ok());
        let mut air_only = table1_second();
        air_only.water_volume = 0.0;
        let s = Stage::new(air_only).unwrap();
        assert_eq!(s.air_volume(), 0.0006);
    }

    #[test]
    fn every_rule_names_its_field() {
        rejects("dry_mass", |s| s.dry_mass = 0.0);
        rejects("dry_mass", |s| s.dry_mass = -1.0);
        rejects("dry_mass", |s| s.dry_mass = f64::NAN);
        rejects("bottle_volume", |s| s.bottle_volume = 0.0);
        rejects("bottle_volume", |s| s.bottle_volume = f64::INFINITY);
        rejects("water_volume", |s| s.water_volume = -1e-6);
        rejects("water_volume", |s| s.water_volume = 0.0007);
        rejects("water_volume", |s| s.water_volume = 0.0006);
        rejects("pressure", |s| s.pressure = 0.0);
        rejects("pressure", |s| s.pressure = f64::NAN);
        rejects("inner_area", |s| s.inner_area = 0.0);
        rejects("nozzle_area", |s| s.nozzle_area = -0.1);
        rejects("nozzle_area", |s| s.nozzle_area = 0.00363);
        rejects("nozzle_area", |s| s.nozzle_area = 0.005);
        rejects("outer_area", |s| s.outer_area = 0.0036);
        rejects("outer_area", |s| s.outer_area = f64::NEG_INFINITY);
        rejects("drag_coefficient", |s| s.drag_coefficient = -0.1);
        rejects("drag_coefficient", |s| s.drag_coefficient = f64::NAN);
        rejects("discharge_coefficient", |s| s.discharge_coefficient = 0.0);
        rejects("discharge_coefficient", |s| s.discharge_coefficient = 1.01);
        rejects("neck_length", |s| s.neck_length = -0.01);
    }
}
