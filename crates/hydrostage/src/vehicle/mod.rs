//! The vehicle: stages, check valves, parachutes, the rocket they make, the launcher it
//! starts from, and the air it flies in.
//!
//! Every type here is validated on construction, holds SI values and is immutable outside
//! the crate (the studies change a scratch copy of a rocket in place and check it again, by
//! the same rules, before it flies).

mod check_valve;
pub mod envelope;
mod environment;
mod launcher;
mod parachute;
mod rocket;
mod stage;

pub use check_valve::CheckValve;
pub use environment::{Environment, Wind};
pub use launcher::{LaunchTube, LaunchTubeSpec, Launcher};
pub use parachute::{Deploy, Parachute, ParachuteSpec};
pub use rocket::Rocket;
pub use stage::{Stage, StageSpec};
