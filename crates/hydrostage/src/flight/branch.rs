//! The running state of one body (a branch of the flight) and what a run gathers across
//! its branches.

use super::canopy::Canopy;
use super::motion::Motion;
use super::record::{BranchRecord, StageSample};
use super::summary::{Separation, Warning, WarningKind};
use super::window::WindowMax;
use super::{Event, EventKind, Phase};
use crate::models::state::{Tank, HEIGHT, VELOCITY, VX, VY, X, Y};
use crate::ode::{SolverStats, StateVec};

/// The name of the main body's branch: the whole stack, then the upper stage after each
/// separation.
pub(crate) const MAIN_BRANCH: &str = "main";

/// The name of the branch of stage `stage` (from 1 at the bottom) once it drops away.
pub(crate) fn spent_branch_name(stage: usize) -> String {
    format!("spent-stage-{stage}")
}

/// The running state of one body.
pub(super) struct Branch<R> {
    pub(super) name: String,
    /// Stages of the body: `first..end`, 0-based; `active` fires.
    pub(super) first: usize,
    pub(super) active: usize,
    pub(super) end: usize,
    pub(super) t: f64,
    pub(super) y: StateVec,
    /// The firing stage's phase, and its model's regime in it.
    pub(super) phase: Phase,
    pub(super) regime: R,
    /// The record's code of the firing stage's label ([`StageSample::label`]).
    pub(super) label: u8,
    /// Integrator steps the firing stage's phase has taken so far.
    pub(super) phase_steps: u64,
    pub(super) motion: Motion,
    /// The parachutes of the body's stages.
    pub(super) canopies: Vec<Canopy>,
    pub(super) events: Vec<Event>,
    pub(super) record: Option<BranchRecord>,
    pub(super) apogee: (f64, f64),
    pub(super) max_velocity: f64,
    /// The largest |V|, m/s, up or down: for the envelope's speed limit.
    pub(super) max_speed: f64,
    pub(super) max_acceleration: f64,
    /// The largest mean acceleration over the accelerometer's window.
    pub(super) window: WindowMax,
    /// The first instant at which a fixed step `dt` was unstable for the drag, and the
    /// drag's time scale there (`M / (dD/dV)`, s): `dt` over twice it.
    pub(super) unstable: Option<(f64, f64)>,
    pub(super) warned_no_separation: bool,
    /// The integrator's proposed step when the last phase stopped, s.
    pub(super) step_hint: Option<f64>,
}

impl<R> Branch<R> {
    pub(super) fn event(&mut self, kind: EventKind, stage: Option<usize>) {
        self.events.push(Event {
            kind,
            stage: stage.map(|s| s + 1),
            time_s: self.t,
            height_m: self.y[HEIGHT],
            velocity_m_s: self.y[VELOCITY],
            x_m: self.y[X],
            y_m: self.y[Y],
            speed_m_s: speed(&self.y),
            pressure_pa: None,
        });
    }

    pub(super) fn note(&mut self, t: f64, y: &StateVec, acceleration: f64) {
        if y[HEIGHT] > self.apogee.0 {
            self.apogee = (y[HEIGHT], t);
        }
        self.max_velocity = self.max_velocity.max(y[VELOCITY]);
        self.max_speed = self.max_speed.max(speed(y));
        self.max_acceleration = self.max_acceleration.max(acceleration);
        self.window.step(t, y[VELOCITY], acceleration);
    }
}

/// A stage as it is carried, not firing: its tank at launch and the record's view of it.
pub(super) struct Launch {
    pub(super) tank: Tank,
    pub(super) waiting: StageSample,
}

/// What a run gathers across its branches.
#[derive(Default)]
pub(super) struct Tally {
    pub(super) stats: SolverStats,
    pub(super) warnings: Vec<Warning>,
    pub(super) separations: Vec<Separation>,
}

impl Tally {
    pub(super) fn warn(&mut self, kind: WarningKind, message: String) {
        self.warnings.push(Warning { kind, message });
    }
}

/// The speed over the ground of the body at `y`, m/s (|V| exactly in a vertical flight:
/// √(V²) is |V| in floating point).
pub(super) fn speed(y: &StateVec) -> f64 {
    (y[VX] * y[VX] + y[VY] * y[VY] + y[VELOCITY] * y[VELOCITY]).sqrt()
}
