use serde::Serialize;

/// The mends of the refined model (`docs/models/refined.md`), each of which can be
/// turned off alone to see what it is worth. All on by default.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub struct Mends {
    /// 1. No pressure thrust `P_e A_e` on the water jet (it leaves at ambient pressure).
    pub no_jet_pressure_thrust: bool,
    /// 2. Unsteady outflow under apparent gravity `g + a`, with the water's inertance.
    pub unsteady_outflow: bool,
    /// 3. The stage's discharge coefficient on every outlet mass flow.
    pub discharge_coefficient: bool,
    /// 4. Polytropic gas law with exponent n and the gas temperature tracked.
    pub polytropic_gas: bool,
    /// 5. The air phase as compressible (choked or subsonic) nozzle flow of the gas
    ///    really in the tank.
    pub compressible_air_phase: bool,
    /// 6. The gas in every stage counted in the vehicle's mass.
    pub air_mass: bool,
    /// 7. Separation located at the exact instant `P_2 − P_1 = DP`, not at a step end.
    pub exact_separation: bool,
}

impl Default for Mends {
    fn default() -> Self {
        Self::ALL_ON
    }
}

impl Mends {
    /// Every mend on: the refined model.
    pub const ALL_ON: Self = Self {
        no_jet_pressure_thrust: true,
        unsteady_outflow: true,
        discharge_coefficient: true,
        polytropic_gas: true,
        compressible_air_phase: true,
        air_mass: true,
        exact_separation: true,
    };

    /// The names used in rocket files (`[simulation.mends]`) and reports, in order.
    pub const NAMES: [&'static str; 7] = [
        "no_jet_pressure_thrust",
        "unsteady_outflow",
        "discharge_coefficient",
        "polytropic_gas",
        "compressible_air_phase",
        "air_mass",
        "exact_separation",
    ];

    /// The switch called `name`, for reading and writing by name.
    pub fn get_mut(&mut self, name: &str) -> Option<&mut bool> {
        Some(match name {
            "no_jet_pressure_thrust" => &mut self.no_jet_pressure_thrust,
            "unsteady_outflow" => &mut self.unsteady_outflow,
            "discharge_coefficient" => &mut self.discharge_coefficient,
            "polytropic_gas" => &mut self.polytropic_gas,
            "compressible_air_phase" => &mut self.compressible_air_phase,
            "air_mass" => &mut self.air_mass,
            "exact_separation" => &mut self.exact_separation,
            _ => return None,
        })
    }

    /// The value of the switch called `name`.
    pub fn get(&self, name: &str) -> Option<bool> {
        let mut copy = *self;
        copy.get_mut(name).map(|b| *b)
    }
}
