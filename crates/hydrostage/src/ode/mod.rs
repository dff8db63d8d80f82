//! Ordinary differential equations: the state vector, what an integrator sees of a system
//! ([`Dynamics`]: a right-hand side and event functions), what it reports to
//! ([`Observer`]), and the integrators: the fixed-step explicit Euler of the paper
//! ([`euler`]) and Dormand–Prince 5(4) with dense output and event location ([`dopri5`]).
//!
//! Nothing here knows of rockets: a state is [`DIM`] numbers whose meaning is the system's.

pub(crate) mod dopri5;
mod dynamics;
pub(crate) mod euler;
#[cfg(test)]
mod tests;

pub use dynamics::SolverStats;
pub(crate) use dynamics::{
    next_grid_time, Dynamics, Fired, Integrator, Observer, Span, Stop, MAX_EVENTS,
};

/// Length of the state vector.
pub const DIM: usize = 9;

/// The shorter count of active components a system may give ([`Dynamics::active`]): the
/// integrators have a form for it and one for [`DIM`].
pub const ACTIVE_SHORT: usize = 5;

/// A state: [`DIM`] numbers, whose meaning the system gives.
pub type StateVec = [f64; DIM];
