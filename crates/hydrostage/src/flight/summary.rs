//! What a flight comes to: the figures people ask for first.

use serde::Serialize;

use super::{Event, SolverStats};

/// Time, height and velocity at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Point {
    /// Time, s.
    pub time_s: f64,
    /// Height above the pad, m.
    pub height_m: f64,
    /// Velocity, m/s.
    pub velocity_m_s: f64,
}

/// A separation of two stages.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Separation {
    /// The lower (spent) stage, numbered from 1.
    pub lower_stage: usize,
    /// Time, s.
    pub time_s: f64,
    /// Height, m.
    pub height_m: f64,
    /// Velocity, m/s.
    pub velocity_m_s: f64,
    /// Absolute pressure of the lower stage, Pa.
    pub lower_pressure_pa: f64,
    /// Absolute pressure of the upper stage, Pa.
    pub upper_pressure_pa: f64,
}

/// Kinds of warnings: results that are not what the user probably wanted, but are results.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum WarningKind {
    /// The net force never pointed upward: the rocket stayed on the pad.
    NoLiftOff,
    /// The pressure difference never reached the valve's DP: the stages never parted.
    NoSeparation,
    /// A branch was still in the air at `t_max`.
    HitTimeLimit,
    /// A fixed step too coarse for the flight: a firing phase ended within fewer than 10
    /// steps of `simulation.dt`, so its result is not to be trusted.
    CoarseStep,
    /// The flight left the models' validity envelope ([`crate::envelope`]): a body flew
    /// faster than [`MAX_MACH`](crate::envelope::MAX_MACH) times the speed of sound, where
    /// a constant drag coefficient no longer holds; the figures are the model's, not a
    /// rocket's.
    BeyondEnvelope,
    /// The check valve parted the stages while the first stage was still on the launch
    /// tube: the upper stage flew off the tube's gas, the first stage stayed on the tube.
    SeparationOnLaunchTube,
    /// The rocket left its rail too slowly for its fins to hold it into the air's flow
    /// (see [`MIN_RAIL_EXIT_SPEED`]), or with the air's flow too far off the rail.
    LowRailExitSpeed,
    /// A parachute deployed faster than its `max_deploy_speed`.
    FastDeployment,
    /// A parachute deployed while its body was still firing (water or air).
    DeploymentWhileFiring,
    /// A parachute's rule never triggered before its body landed or the run ended (a
    /// deployment height above the apogee, a separation that never came, ...).
    ParachuteNotDeployed,
}

/// The slowest speed off a launch rail, m/s, below which the flight warns
/// ([`WarningKind::LowRailExitSpeed`]). A fin-stabilised rocket turns into the air's flow
/// by its fins' restoring moment, which grows as the square of the air speed; the model
/// rocketry rule is some 13–15 m/s (NAR's 30 mph, 44 ft/s), and bottle rockets, lighter
/// and with larger fins for their size, are flown off short rails from about 10 m/s. Below
/// it a 2 m/s gust turns the air's flow more than 11° off the rail.
pub const MIN_RAIL_EXIT_SPEED: f64 = 10.0;

/// The most the air's flow may make with the rail when the rocket leaves it, rad, without
/// a warning: atan(1/5), the rule that a rocket leave its rail at five times the wind's
/// speed (a gust of the wind's speed then turns it no more than 11.3°).
pub const MAX_RAIL_EXIT_ANGLE: f64 = 0.197_395_559_849_880_77;

/// Fewest fixed steps a firing phase (water or air) may take before its end for the run
/// to count it resolved: below this, Euler's error in the phase is of the order of the
/// phase itself.
pub(crate) const MIN_PHASE_STEPS: u64 = 10;

/// A warning with a message for people.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Warning {
    /// What kind.
    pub kind: WarningKind,
    /// What happened, with the figures.
    pub message: String,
}

/// The summary of one branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchSummary {
    /// The branch's name.
    pub name: String,
    /// The lowest stage of the body when the branch began, numbered from 1.
    pub first_stage: usize,
    /// Highest point, m.
    pub apogee_m: f64,
    /// When, s.
    pub apogee_time_s: f64,
    /// Largest upward velocity, m/s.
    pub max_velocity_m_s: f64,
    /// Largest upward acceleration, m/s².
    pub max_acceleration_m_s2: f64,
    /// Largest mean upward acceleration over any 1 ms of the branch, m/s²: what an
    /// accelerometer logging at 1 kHz reads (the mean over the whole branch if it lasts
    /// less than 1 ms).
    pub max_acceleration_1ms_m_s2: f64,
    /// Speed at the landing, m/s (`None` if the branch did not land).
    pub landing_speed_m_s: Option<f64>,
    /// Where it landed, m east of the pad (`None` if the branch did not land).
    pub landing_x_m: Option<f64>,
    /// Where it landed, m north of the pad (`None` if the branch did not land).
    pub landing_y_m: Option<f64>,
    /// The landing point's distance from the pad over the ground, m.
    pub range_m: Option<f64>,
    /// The landing point's bearing from the pad, degrees clockwise from north in
    /// [0, 360) (0 when it landed on the pad).
    pub bearing_deg: Option<f64>,
    /// When the branch ended (landing, rest on the pad, or the time limit), s.
    pub end_time_s: f64,
    /// Whether it ended by landing.
    pub landed: bool,
    /// Its events, in time order.
    pub events: Vec<Event>,
}

/// The summary of a flight. Figures without a branch are those of the main body: the
/// whole stack, then the upper stage after separation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlightSummary {
    /// The rocket's name.
    pub rocket: String,
    /// Highest point of the main body, m.
    pub apogee_m: f64,
    /// When, s.
    pub apogee_time_s: f64,
    /// Largest upward velocity of the main body, m/s.
    pub max_velocity_m_s: f64,
    /// Largest upward acceleration of the main body, m/s².
    pub max_acceleration_m_s2: f64,
    /// Largest mean upward acceleration of the main body over any 1 ms, m/s² (see
    /// [`BranchSummary::max_acceleration_1ms_m_s2`]).
    pub max_acceleration_1ms_m_s2: f64,
    /// End of the main body's last thrust, if it ended.
    pub burnout: Option<Point>,
    /// The rocket's speed off the launch rail, m/s (`None` without a rail, or if it never
    /// left it).
    pub rail_exit_speed_m_s: Option<f64>,
    /// The separations, in order.
    pub separations: Vec<Separation>,
    /// When the main body landed (or the run stopped), s.
    pub flight_time_s: f64,
    /// Warnings.
    pub warnings: Vec<Warning>,
    /// Every branch, main body first.
    pub branches: Vec<BranchSummary>,
    /// Integrator work over all branches.
    pub stats: SolverStats,
}

impl FlightSummary {
    /// The first separation, if any.
    pub fn separation(&self) -> Option<&Separation> {
        self.separations.first()
    }

    /// Whether a warning of `kind` was given.
    pub fn has_warning(&self, kind: WarningKind) -> bool {
        self.warnings.iter().any(|w| w.kind == kind)
    }
}
