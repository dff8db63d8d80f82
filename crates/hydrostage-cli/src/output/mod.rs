//! What the CLI writes: text for people, JSON and CSV for programs, always atomically.

pub mod atomic;
pub mod csv;
pub mod text;
