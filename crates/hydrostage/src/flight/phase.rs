use serde::Serialize;

/// What a stage is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum Phase {
    /// Carried by the stage below, not firing (its air is held by the check valve).
    Waiting,
    /// Expelling water.
    Water,
    /// Expelling water with the outlet velocity at its quasi-steady value (the refined
    /// model, once the flow's relaxation is too fast to resolve).
    WaterQuasiSteady,
    /// Expelling air (in the refined model with mend 5, choked: sonic at the outlet).
    Air,
    /// Expelling air subsonically (the refined model with mend 5, below the critical
    /// pressure ratio).
    AirSubsonic,
    /// Spent: no thrust.
    Coast,
}

impl Phase {
    /// A lower-case name for tables and files.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Waiting => "waiting",
            Self::Water => "water",
            Self::WaterQuasiSteady => "water-quasi-steady",
            Self::Air => "air",
            Self::AirSubsonic => "air-subsonic",
            Self::Coast => "coast",
        }
    }
}
