//! # hydrostage
//!
//! Water-rocket flight physics, starting from Chang & Weng, "Dynamic Characteristic
//! Analysis of a Two-Stage Water Rocket in Flight": stages joined by one-way check valves
//! that let go when the upper stage's pressure exceeds the lower one's by the valve's DP.
//!
//! The library is pure: values in, values out; no printing, files or network. Everything
//! inside is SI (m, kg, s, Pa, m², m³, K); units appear in names only at the edges
//! (`apogee_m`, `pressure_pa`).
//!
//! ```
//! use hydrostage::{simulate_summary, Environment, Rocket, SimulationSettings};
//!
//! let flight = simulate_summary(
//!     &Rocket::chang_weng_table1(),
//!     &Environment::default(),
//!     &SimulationSettings::default(),
//! )?;
//! assert!((flight.apogee_m - 80.35).abs() / 80.35 < 0.03);
//! # Ok::<(), hydrostage::SimulationError>(())
//! ```

pub mod error;
pub mod flight;
pub mod measured;
pub(crate) mod models;
pub(crate) mod ode;
pub mod physics;
pub mod studies;
pub mod vehicle;

pub use error::{SimulationError, ValidationError};
pub use flight::{
    simulate, simulate_summary, static_test, BranchRecord, BranchSummary, Event, EventKind, Flight,
    FlightRecord, FlightSummary, IntegratorKind, Mends, ModelKind, Phase, Point, RecordBound,
    RecordDriver, Sample, Separation, SimulationSettings, SolverStats, StageSample, Warning,
    WarningKind,
};
pub use vehicle::{
    envelope, CheckValve, Deploy, Environment, LaunchTube, LaunchTubeSpec, Launcher, Parachute,
    ParachuteSpec, Rocket, Stage, StageSpec, Wind,
};

/// One standard atmosphere, Pa (the paper's "atm").
pub const ATM: f64 = 101_325.0;
