//! Unit tests of the flight layer's internals.

mod coast;
mod three_d;
