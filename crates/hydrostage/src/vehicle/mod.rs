//! The vehicle: stages, check valves, the rocket they make, and the air it flies in.
//!
//! Every type here is validated on construction, holds SI values and is immutable outside
//! the crate (the studies change a scratch copy of a rocket in place and check it again, by
//! the same rules, before it flies).

mod check_valve;
pub mod envelope;
mod environment;
mod rocket;
mod stage;

pub use check_valve::CheckValve;
pub use environment::Environment;
pub use rocket::Rocket;
pub use stage::{Stage, StageSpec};
