//! The integrators on problems with known solutions.

mod dopri5;
mod euler;
