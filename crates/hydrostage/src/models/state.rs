//! The layout of a flying body's state: height, velocity, and three slots for the firing
//! stage's tank (each model says what its slots hold).
//!
//! Stages that are carried but not firing are frozen (their air cannot leave through the
//! closed check valve), so only the firing stage's tank is integrated. That keeps the
//! state the same size whatever the number of stages.

use crate::ode::StateVec;

/// The firing stage's part of the state.
pub type Tank = [f64; 3];

/// Index of the height S, m.
pub const HEIGHT: usize = 0;
/// Index of the velocity V, m/s.
pub const VELOCITY: usize = 1;
/// Index of the first tank slot.
pub const TANK: usize = 2;

/// Builds a state `[S (m), V (m/s), tank[0], tank[1], tank[2]]` from height, velocity and
/// tank.
pub fn compose(height: f64, velocity: f64, tank: &Tank) -> StateVec {
    [height, velocity, tank[0], tank[1], tank[2]]
}

/// The tank part of `y`.
pub fn tank_of(y: &StateVec) -> Tank {
    [y[TANK], y[TANK + 1], y[TANK + 2]]
}
