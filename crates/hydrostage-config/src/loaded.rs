//! What reading a rocket file gives.

/// A rocket file, resolved: everything a flight needs, validated and in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedRocket {
    /// The rocket (stages bottom first, check valves between them).
    pub rocket: hydrostage::Rocket,
    /// The air and water it flies in.
    pub environment: hydrostage::Environment,
    /// How the flight is run.
    pub settings: hydrostage::SimulationSettings,
    /// The `[uncertainty]` table: uncertain inputs for a Monte Carlo, in the order of their
    /// parameter paths, not of the file, so that the same table gives the same samples
    /// however it is written (empty without one). A plain flight ignores it.
    pub uncertainty: Vec<hydrostage::studies::Uncertain>,
}
