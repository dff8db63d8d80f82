use serde::Serialize;

/// What happened.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum EventKind {
    /// The net force on the pad turned upward.
    LiftOff,
    /// The firing stage's water is gone.
    WaterDepleted,
    /// The firing stage's pressure has fallen to ambient: its thrust is over.
    AirDepleted,
    /// The check valve let go: the stages parted.
    Separation,
    /// Velocity turned from upward to downward.
    Apogee,
    /// Back on the ground.
    Landing,
}

impl EventKind {
    /// The name used in tables and files.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::LiftOff => "LiftOff",
            Self::WaterDepleted => "WaterDepleted",
            Self::AirDepleted => "AirDepleted",
            Self::Separation => "Separation",
            Self::Apogee => "Apogee",
            Self::Landing => "Landing",
        }
    }
}

/// One event of a branch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Event {
    /// What happened.
    pub kind: EventKind,
    /// The stage it concerns, numbered from 1 at the bottom (for separation: the lower,
    /// spent stage); `None` for the body as a whole (lift-off, apogee, landing).
    pub stage: Option<usize>,
    /// Time, s.
    pub time_s: f64,
    /// Height above the pad, m.
    pub height_m: f64,
    /// Velocity, m/s (up is +).
    pub velocity_m_s: f64,
}
