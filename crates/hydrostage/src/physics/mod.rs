//! Small pure functions of the physics: nozzle outflow of water and of gas, the gas law,
//! drag, and the closed-form coast.

pub mod ballistic;
pub mod compressible;
pub mod drag;
pub mod gas;
pub mod nozzle;
