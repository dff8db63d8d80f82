//! Small pure functions of the physics: nozzle outflow of water and of gas, the gas law,
//! drag, the closed-form coast, and the wind's profile and direction.

pub mod ballistic;
pub mod compressible;
pub mod drag;
pub mod gas;
pub mod nozzle;
pub mod wind;
