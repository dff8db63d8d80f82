use serde::Serialize;

/// What happened.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum EventKind {
    /// The net force on the pad turned upward.
    LiftOff,
    /// The rocket's nozzle left the end of the launch tube (the event's `pressure_pa` is
    /// the first stage's pressure then).
    LaunchTubeExit,
    /// The rocket left the end of the launch rail (the event's `speed_m_s` is its speed
    /// off the rail).
    RailExit,
    /// The firing stage's water is gone.
    WaterDepleted,
    /// The firing stage's pressure has fallen to ambient: its thrust is over.
    AirDepleted,
    /// The check valve let go: the stages parted.
    Separation,
    /// Velocity turned from upward to downward.
    Apogee,
    /// A stage's parachute left the body and began to inflate.
    ParachuteDeployed,
    /// A stage's parachute reached its full drag area.
    ParachuteOpen,
    /// Back on the ground.
    Landing,
}

impl EventKind {
    /// The name used in tables and files.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::LiftOff => "LiftOff",
            Self::LaunchTubeExit => "LaunchTubeExit",
            Self::RailExit => "RailExit",
            Self::WaterDepleted => "WaterDepleted",
            Self::AirDepleted => "AirDepleted",
            Self::Separation => "Separation",
            Self::Apogee => "Apogee",
            Self::ParachuteDeployed => "ParachuteDeployed",
            Self::ParachuteOpen => "ParachuteOpen",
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
    /// spent stage; for a parachute's events: the stage that carries it); `None` for the
    /// body as a whole (lift-off, the launch tube's exit, apogee, landing).
    pub stage: Option<usize>,
    /// Time, s.
    pub time_s: f64,
    /// Height above the landing plane, m.
    pub height_m: f64,
    /// Upward velocity, m/s.
    pub velocity_m_s: f64,
    /// Position east of the pad, m.
    pub x_m: f64,
    /// Position north of the pad, m.
    pub y_m: f64,
    /// Speed over the ground, m/s.
    pub speed_m_s: f64,
    /// The first stage's absolute pressure, Pa, where the event gives one (the launch
    /// tube's exit); left out of serialized output otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pressure_pa: Option<f64>,
}
