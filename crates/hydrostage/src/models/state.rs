//! The layout of a flying body's state: position and velocity in three dimensions (x east,
//! y north, z up: z is the height above the landing plane), and three slots for the firing
//! stage's tank (each model says what its slots hold).
//!
//! Stages that are carried but not firing are frozen (their air cannot leave through the
//! closed check valve), so only the firing stage's tank is integrated. That keeps the
//! state the same size whatever the number of stages.
//!
//! The models see the body along its axis ([`crate::flight`] builds the view): in the view
//! slot [`HEIGHT`] is the height above the pad and slot [`VELOCITY`] the velocity along the
//! axis relative to the air, and the rate the model gives in slot [`VELOCITY`] is the
//! acceleration along the axis.

use crate::ode::StateVec;

/// The firing stage's part of the state.
pub type Tank = [f64; 3];

// The vertical flight's five components come first (height, velocity, tank): a vertical
// flight in calm air steps those alone (`ode::ACTIVE_SHORT`), its horizontal ones staying 0.

/// Index of the height z, m (in a model's view: above the pad).
pub const HEIGHT: usize = 0;
/// Index of the upward velocity, m/s (in a model's view: along the axis, relative to the
/// air).
pub const VELOCITY: usize = 1;
/// Index of the first tank slot.
pub const TANK: usize = 2;
/// Index of the position east of the pad, m.
pub const X: usize = 5;
/// Index of the position north of the pad, m.
pub const Y: usize = 6;
/// Index of the velocity east, m/s.
pub const VX: usize = 7;
/// Index of the velocity north, m/s.
pub const VY: usize = 8;

/// Builds a vertical state: height, upward velocity and tank, at rest horizontally over
/// the pad.
pub fn compose(height: f64, velocity: f64, tank: &Tank) -> StateVec {
    compose_3d([0.0, 0.0, height], [0.0, 0.0, velocity], tank)
}

/// Builds a state from position, velocity and tank.
pub fn compose_3d(position: [f64; 3], velocity: [f64; 3], tank: &Tank) -> StateVec {
    let mut y = [0.0; crate::ode::DIM];
    y[X] = position[0];
    y[Y] = position[1];
    y[HEIGHT] = position[2];
    y[VX] = velocity[0];
    y[VY] = velocity[1];
    y[VELOCITY] = velocity[2];
    y[TANK..TANK + 3].copy_from_slice(tank);
    y
}

/// The tank part of `y`.
pub fn tank_of(y: &StateVec) -> Tank {
    [y[TANK], y[TANK + 1], y[TANK + 2]]
}

/// A vertical state from `[S, V, tank[0], tank[1], tank[2]]` (tests written for the
/// vertical flight's layout).
#[cfg(test)]
pub fn vertical(a: [f64; 5]) -> StateVec {
    compose(a[0], a[1], &[a[2], a[3], a[4]])
}

/// `[S, V, tank[0], tank[1], tank[2]]` of `y`: the vertical flight's layout.
#[cfg(test)]
pub fn flat(y: &StateVec) -> [f64; 5] {
    [y[HEIGHT], y[VELOCITY], y[TANK], y[TANK + 1], y[TANK + 2]]
}
