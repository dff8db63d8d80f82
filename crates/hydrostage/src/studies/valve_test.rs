//! The paper's pressure-difference test of the check valve ("Pressure Differences Test").
//!
//! Both stages are charged through the valve to the same absolute pressure P0 (air enters
//! the upper stage and cannot flow back). The first stage is held on the stand and its
//! water let out until the stages let go; the water discharged is measured. The first
//! stage's air then fills `Ψ = Ψ0 + ΔW` (`Ψ0 = Ψ_b − Ψ_w`), its pressure is, by the
//! paper's Eq. (13) (isentropic, exponent k), `P1 = P0 (Ψ0 / Ψ)^k`, and the upper stage
//! still holds P0, so the valve withstands `DP = P0 − P1`. The upper stage's water plays
//! no part. [`ValveTest::discharged_water`] is the reverse: how much water a valve of a
//! given DP lets out before it opens.
//!
//! Pressures are absolute, Pa; volumes m³. The front ends convert gauge pressures.

use serde::Serialize;

use crate::error::{check, ValidationError};
use crate::vehicle::{Environment, Rocket};

/// The first stage of a valve test: its bottle, its water and its charge.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ValveTest {
    bottle_volume: f64,
    water_volume: f64,
    charge_pressure: f64,
    heat_capacity_ratio: f64,
}

/// What a valve test comes to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ValveTestResult {
    /// Water let out of the first stage before the stages parted, m³.
    pub discharged_water_m3: f64,
    /// Air volume of the first stage at separation, Ψ0 + ΔW, m³.
    pub air_volume_m3: f64,
    /// Absolute pressure of the first stage at separation, Eq. (13), Pa.
    pub first_stage_pressure_pa: f64,
    /// The valve's DP: charge pressure minus the first stage's, Pa.
    pub pressure_difference_pa: f64,
}

impl ValveTest {
    /// A first stage of `bottle_volume` m³ holding `water_volume` m³, charged to
    /// `charge_pressure` Pa (absolute), whose air expands with exponent
    /// `heat_capacity_ratio` (k).
    ///
    /// # Errors
    /// A volume or pressure not finite and > 0; water < 0 or not less than the bottle;
    /// k not in (1, 5/3].
    pub fn new(
        bottle_volume: f64,
        water_volume: f64,
        charge_pressure: f64,
        heat_capacity_ratio: f64,
    ) -> Result<Self, ValidationError> {
        let within = |e: ValidationError| e.within("valve_test");
        check::positive("bottle_volume", bottle_volume, "m³").map_err(within)?;
        check::non_negative("water_volume", water_volume, "m³").map_err(within)?;
        if water_volume >= bottle_volume {
            return Err(ValidationError::new(
                "valve_test.water_volume",
                water_volume,
                format!("less than the bottle volume ({bottle_volume} m³)"),
            ));
        }
        check::positive("charge_pressure", charge_pressure, "Pa (absolute)").map_err(within)?;
        let k = heat_capacity_ratio;
        if !(k.is_finite() && k > 1.0 && k <= 5.0 / 3.0) {
            return Err(ValidationError::new(
                "valve_test.heat_capacity_ratio",
                k,
                "a number > 1 and <= 5/3 (1.4 for air)",
            ));
        }
        Ok(Self {
            bottle_volume,
            water_volume,
            charge_pressure,
            heat_capacity_ratio,
        })
    }

    /// The test on `rocket`'s first stage as loaded (its bottle, water and pressure), with
    /// `env`'s k.
    ///
    /// # Errors
    /// As [`ValveTest::new`]; also a rocket without a check valve.
    pub fn from_rocket(rocket: &Rocket, env: &Environment) -> Result<Self, ValidationError> {
        let (Some(s), false) = (rocket.stages().first(), rocket.valves().is_empty()) else {
            return Err(ValidationError::new(
                "check_valve",
                0.0,
                "a rocket with at least two stages and a check valve",
            ));
        };
        Self::new(
            s.bottle_volume(),
            s.water_volume(),
            s.pressure(),
            env.heat_capacity_ratio,
        )
    }

    /// First stage's air volume at the charge, Ψ0 = Ψ_b − Ψ_w, m³.
    pub fn initial_air_volume(&self) -> f64 {
        self.bottle_volume - self.water_volume
    }

    /// The largest DP the test can measure, Pa: that at which the last water leaves
    /// (`P0 − P0 (Ψ0 / Ψ_b)^k`). A valve that holds more never opens while water is left.
    pub fn max_pressure_difference(&self) -> f64 {
        let p0 = self.charge_pressure;
        p0 - p0 * (self.initial_air_volume() / self.bottle_volume).powf(self.heat_capacity_ratio)
    }

    /// The valve's DP when the stages let go after `discharged_water` m³ has left.
    ///
    /// # Errors
    /// `discharged_water` not finite, negative, or more than the water loaded.
    pub fn pressure_difference(
        &self,
        discharged_water: f64,
    ) -> Result<ValveTestResult, ValidationError> {
        if !(discharged_water.is_finite() && (0.0..=self.water_volume).contains(&discharged_water))
        {
            return Err(ValidationError::new(
                "valve_test.discharged_water",
                discharged_water,
                format!("from 0 to the water loaded ({} m³)", self.water_volume),
            ));
        }
        let psi0 = self.initial_air_volume();
        let psi = psi0 + discharged_water;
        let p1 = self.charge_pressure * (psi0 / psi).powf(self.heat_capacity_ratio);
        Ok(ValveTestResult {
            discharged_water_m3: discharged_water,
            air_volume_m3: psi,
            first_stage_pressure_pa: p1,
            pressure_difference_pa: self.charge_pressure - p1,
        })
    }

    /// The water a valve of `pressure_difference` Pa lets out of the first stage before
    /// it opens: `Ψ = Ψ0 (P0 / (P0 − DP))^(1/k)`, `ΔW = Ψ − Ψ0`.
    ///
    /// # Errors
    /// DP not finite, negative, or above [`ValveTest::max_pressure_difference`] (the
    /// water would be gone first).
    pub fn discharged_water(
        &self,
        pressure_difference: f64,
    ) -> Result<ValveTestResult, ValidationError> {
        let max = self.max_pressure_difference();
        let dp = pressure_difference;
        if !(dp.is_finite() && (0.0..=max).contains(&dp)) {
            return Err(ValidationError::new(
                "valve_test.pressure_difference",
                dp,
                format!(
                    "from 0 to {max} Pa: a valve that holds more opens only after all the \
                     water is out"
                ),
            ));
        }
        let p0 = self.charge_pressure;
        let p1 = p0 - dp;
        let psi0 = self.initial_air_volume();
        let psi = (psi0 * (p0 / p1).powf(1.0 / self.heat_capacity_ratio)).min(self.bottle_volume);
        Ok(ValveTestResult {
            discharged_water_m3: (psi - psi0).clamp(0.0, self.water_volume),
            air_volume_m3: psi,
            first_stage_pressure_pa: p1,
            pressure_difference_pa: dp,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's test: 1800 mL in a 2.5 L first stage (the 120 mL of the second stage
    /// play no part), charged to 90 psi gauge = 620 528 Pa + 101 325 Pa ambient.
    fn paper() -> ValveTest {
        ValveTest::new(0.0025, 0.0018, 620_528.0 + 101_325.0, 1.4).unwrap()
    }

    #[test]
    fn the_papers_procedure_on_its_own_numbers() {
        let t = paper();
        // By hand: Ψ0 = 2.5 − 1.8 = 0.7 L. Say 500 mL come out: Ψ = 1.2 L;
        // (0.7/1.2)^1.4 = exp(1.4 ln(7/12)) = exp(1.4 × −0.538 996 500 7) = exp(−0.754 595 101)
        // = 0.470 200 960; P1 = 721 853 × 0.470 200 960 = 339 415.973 Pa;
        // DP = 721 853 − 339 415.973 = 382 437.027 Pa = 3.774 atm.
        // Tolerance 1e-8 relative: the 9 digits carried by hand.
        let r = t.pressure_difference(0.0005).unwrap();
        assert!((r.air_volume_m3 - 0.0012).abs() < 1e-15);
        assert!((r.first_stage_pressure_pa - 339_415.973).abs() / 339_415.973 < 1e-8);
        assert!((r.pressure_difference_pa - 382_437.027).abs() / 382_437.027 < 1e-8);
        // The paper's valve, DP = 3.75 atm = 379 968.75 Pa: P1 = 721 853 − 379 968.75
        // = 341 884.25 Pa; Ψ = 0.7 L × (721 853 / 341 884.25)^(1/1.4)
        // = 0.7 × 2.111 390 57^0.714 285 7 = 0.7 × exp(0.533 816 0) = 0.7 × 1.705 436
        // = 1.193 805 L; so ΔW = 493.81 mL, a little under the 500 mL above, as it must.
        let r = t.discharged_water(3.75 * 101_325.0).unwrap();
        assert!((r.first_stage_pressure_pa - 341_884.25).abs() < 1e-6);
        assert!((r.discharged_water_m3 - 0.000_493_81).abs() < 1e-8, "{r:?}");
        // Nothing out: no difference; all out: the most the test can measure,
        // 721 853 × (1 − (0.7/2.5)^1.4) = 721 853 × (1 − 0.168 277) = 600 382.7 Pa.
        assert_eq!(
            t.pressure_difference(0.0).unwrap().pressure_difference_pa,
            0.0
        );
        assert!((t.max_pressure_difference() - 600_382.7).abs() < 0.1);
        let all = t.pressure_difference(0.0018).unwrap();
        assert!((all.pressure_difference_pa - t.max_pressure_difference()).abs() < 1e-6);
    }

    #[test]
    fn forward_then_reverse_gives_back_the_water() {
        // Tolerance 1e-12 relative: two powers and their inverses in double precision.
        let t = paper();
        for w in [1e-6, 0.0001, 0.0004938, 0.001, 0.0017999] {
            let dp = t.pressure_difference(w).unwrap().pressure_difference_pa;
            let back = t.discharged_water(dp).unwrap().discharged_water_m3;
            assert!(((back - w) / w).abs() < 1e-12, "{w} → {dp} Pa → {back}");
        }
    }

    #[test]
    fn bad_inputs_name_their_field() {
        let t = paper();
        let f = |r: Result<ValveTestResult, ValidationError>| r.unwrap_err().field;
        assert_eq!(
            f(t.pressure_difference(-1e-6)),
            "valve_test.discharged_water"
        );
        assert_eq!(
            f(t.pressure_difference(0.0019)),
            "valve_test.discharged_water"
        );
        assert_eq!(
            f(t.discharged_water(-1.0)),
            "valve_test.pressure_difference"
        );
        assert_eq!(f(t.discharged_water(7e5)), "valve_test.pressure_difference");
        let e = |r: Result<ValveTest, ValidationError>| r.unwrap_err().field;
        assert_eq!(
            e(ValveTest::new(0.0025, 0.0025, 7e5, 1.4)),
            "valve_test.water_volume"
        );
        assert_eq!(
            e(ValveTest::new(0.0, 0.0, 7e5, 1.4)),
            "valve_test.bottle_volume"
        );
        assert_eq!(
            e(ValveTest::new(0.0025, 0.001, -1.0, 1.4)),
            "valve_test.charge_pressure"
        );
        assert_eq!(
            e(ValveTest::new(0.0025, 0.001, 7e5, 1.0)),
            "valve_test.heat_capacity_ratio"
        );
        let table1 = ValveTest::from_rocket(&Rocket::chang_weng_table1(), &Environment::default());
        assert_eq!(table1.unwrap().initial_air_volume(), 0.0025 - 0.0006);
    }
}
