//! Small pure functions of the physics: nozzle outflow, the gas law, drag.

pub mod drag;
pub mod gas;
pub mod nozzle;
