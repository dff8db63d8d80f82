//! One module per subcommand.

pub mod check;
pub mod compare;
pub mod fit;
pub mod merge;
pub mod montecarlo;
pub mod optimize;
pub mod paper;
pub mod records;
pub mod serve;
pub mod simulate;
pub mod study;
pub mod sweep;
pub mod thrust;
pub mod valve_test;

use anyhow::Result;
use clap::{Args, ValueEnum};
use hydrostage::{IntegratorKind, ModelKind};
use std::path::PathBuf;

use crate::rocket_file::{self, LoadedRocket};

/// `--model` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ModelArg {
    /// The paper's model, exactly (docs/models/chang-weng.md).
    ChangWeng,
    /// The refined model (docs/models/refined.md).
    Refined,
}

/// `--integrator` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum IntegratorArg {
    /// Explicit Euler at the fixed step dt, as the paper.
    Euler,
    /// Dormand–Prince 5(4) with error control and exact events.
    Dopri5,
}

/// Options that change how any rocket is flown; they override the rocket file.
#[derive(Debug, Clone, Args)]
pub struct RunOptions {
    /// Fixed integration step, s (overrides `simulation.dt`).
    #[arg(long, value_name = "SECONDS")]
    pub dt: Option<f64>,
    /// Physics model (overrides `simulation.model`).
    #[arg(long, value_enum)]
    pub model: Option<ModelArg>,
    /// Integrator (overrides `simulation.integrator`).
    #[arg(long, value_enum)]
    pub integrator: Option<IntegratorArg>,
    /// Longest flight time per branch, s (overrides `simulation.t_max`).
    #[arg(long, value_name = "SECONDS")]
    pub t_max: Option<f64>,
    /// Relative tolerance of dopri5 (overrides `simulation.rtol`).
    #[arg(long)]
    pub rtol: Option<f64>,
    /// Absolute tolerance of dopri5, scaled (overrides `simulation.atol`).
    #[arg(long)]
    pub atol: Option<f64>,
    /// Record samples every this many seconds instead of at every step (overrides
    /// `simulation.output_interval`).
    #[arg(long, value_name = "SECONDS")]
    pub output_interval: Option<f64>,
}

impl RunOptions {
    /// Applies the overrides to `loaded.settings`.
    pub fn apply(&self, loaded: &mut LoadedRocket) {
        let s = &mut loaded.settings;
        if let Some(dt) = self.dt {
            s.dt = dt;
        }
        if let Some(t) = self.t_max {
            s.t_max = t;
        }
        if let Some(m) = self.model {
            s.model = match m {
                ModelArg::ChangWeng => ModelKind::ChangWeng,
                ModelArg::Refined => ModelKind::Refined,
            };
        }
        if let Some(i) = self.integrator {
            s.integrator = match i {
                IntegratorArg::Euler => IntegratorKind::Euler,
                IntegratorArg::Dopri5 => IntegratorKind::Dopri5,
            };
        }
        if let Some(v) = self.rtol {
            s.rtol = Some(v);
        }
        if let Some(v) = self.atol {
            s.atol = Some(v);
        }
        if let Some(v) = self.output_interval {
            s.output_interval = Some(v);
        }
    }
}

/// Loads `path`, or the built-in Table 1 rocket when there is none.
///
/// # Errors
/// The file cannot be read or is not a valid rocket file.
pub fn load_or_builtin(path: Option<&PathBuf>) -> Result<LoadedRocket> {
    match path {
        Some(p) => Ok(rocket_file::load(p)?),
        None => Ok(rocket_file::builtin_table1()),
    }
}

/// `--format` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum Format {
    /// Readable text.
    #[default]
    Text,
    /// JSON on stdout.
    Json,
}
