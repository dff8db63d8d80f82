use serde::Serialize;

/// What a stage is doing, as the flight sequences it: carried, then firing its water, then
/// its air, then spent. The driver moves a stage from one phase to the next when its model
/// says a phase has ended; how a model flows a phase (the refined model's quasi-steady
/// outflow, its subsonic air flow) is the model's own regime, which the record labels
/// ([`StageSample::regime`](crate::StageSample)) but the flight does not sequence.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum Phase {
    /// Carried by the stage below, not firing (its air is held by the check valve).
    Waiting,
    /// Expelling water.
    Water,
    /// Expelling air.
    Air,
    /// Spent: no thrust.
    Coast,
}

impl Phase {
    /// A lower-case name for tables and files.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Waiting => "waiting",
            Self::Water => "water",
            Self::Air => "air",
            Self::Coast => "coast",
        }
    }
}
