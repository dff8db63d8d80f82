//! What the integrator reports to: the maxima of a branch and the samples of its record.

use super::branch::{Branch, Launch};
use super::frame::Frame;
use super::motion::Motion;
use super::record::{Sample, StageSample};
use super::tube::TubeGas;
use crate::models::state::{tank_of, HEIGHT, VELOCITY, VX, VY, X, Y};
use crate::models::{Evaluation, Model};
use crate::ode::{Observer, StateVec};
use crate::vehicle::{Environment, Rocket, Stage};

/// What the samples of a run's record are made from: the model's view of the firing tank,
/// each carried stage's launch state, and the output grid.
pub(super) struct Records<'a, M: Model> {
    pub(super) model: &'a M,
    pub(super) rocket: &'a Rocket,
    pub(super) env: &'a Environment,
    /// Each stage's tank at launch, and its view, for stages that are carried (frozen).
    pub(super) launch: Vec<Launch>,
    /// The record's output grid, s (`None`: every step).
    pub(super) output_interval: Option<f64>,
    /// The step of a fixed-step run, s, whose stability the recorder checks at each step.
    pub(super) fixed_step: Option<f64>,
    /// The launch tube's gas, when the rocket has a tube.
    pub(super) tube: Option<TubeGas>,
    /// The first stage as it fires after its launch tube, and the air of its gas (see
    /// [`TubeGas::fired`]), when the rocket has a tube.
    pub(super) first: Option<(Stage, Environment)>,
    /// The flight's three dimensions.
    pub(super) frame: Frame,
}

impl<M: Model> Records<'_, M> {
    /// Whether `b` fires the first stage and has not left the launch tube yet (on the pad
    /// or on the tube): its gas is then the tube's, at the tube's pressure.
    #[inline]
    pub(super) fn before_tube_exit(&self, b: &Branch<M::Regime>) -> bool {
        self.tube.is_some() && b.active == 0 && matches!(b.motion, Motion::Pad | Motion::LaunchTube)
    }

    /// Stage `i` (from 0) as the flight fires it.
    #[inline]
    pub(super) fn stage(&self, i: usize) -> &Stage {
        match (&self.first, i) {
            (Some((s, _)), 0) => s,
            _ => &self.rocket.stages()[i],
        }
    }

    /// The environment of stage `i`'s gas: the flight's, with the temperature the launch
    /// tube's expansion leaves for the first stage.
    #[inline]
    pub(super) fn env(&self, i: usize) -> &Environment {
        match (&self.first, i) {
            (Some((_, e)), 0) => e,
            _ => self.env,
        }
    }

    /// Notes the maxima of `b` and records a sample if it keeps a record.
    pub(super) fn sample(
        &self,
        b: &mut Branch<M::Regime>,
        t: f64,
        y: &StateVec,
        dy: &StateVec,
        e: &Evaluation,
    ) {
        b.note(t, y, dy[VELOCITY]);
        self.record(b, t, y, dy, e);
    }

    /// Records a sample if `b` keeps a record.
    pub(super) fn record(
        &self,
        b: &mut Branch<M::Regime>,
        t: f64,
        y: &StateVec,
        dy: &StateVec,
        e: &Evaluation,
    ) {
        let on_tube = self.before_tube_exit(b);
        let Some(rec) = b.record.as_mut() else {
            return;
        };
        let stage = self.stage(b.active);
        let mut view = self
            .model
            .tank_view(b.regime, stage, self.env(b.active), &tank_of(y));
        if let (Some(tube), true) = (&self.tube, on_tube) {
            view.pressure = tube.pressure(self.frame.along(y));
        }
        let (first, active, end, phase) = (b.first, b.active, b.end, b.phase);
        let label = b.label;
        let slots = (0..self.rocket.stages().len()).map(|s| {
            if s < first.max(active) || s >= end {
                None
            } else if s == active {
                Some(StageSample {
                    phase,
                    label,
                    pressure_pa: view.pressure,
                    water_volume_m3: view.water_volume,
                    air_volume_m3: view.air_volume,
                })
            } else {
                Some(self.launch[s].waiting)
            }
        });
        rec.push(
            Sample {
                time_s: t,
                height_m: y[HEIGHT],
                velocity_m_s: y[VELOCITY],
                acceleration_m_s2: dy[VELOCITY],
                mass_kg: e.mass,
                thrust_n: e.thrust,
                drag_n: e.drag,
                jet_velocity_m_s: e.jet_velocity,
                mass_flow_kg_s: e.mass_flow,
                firing_stage: active + 1,
                x_m: y[X],
                y_m: y[Y],
                vx_m_s: y[VX],
                vy_m_s: y[VY],
            },
            slots,
        );
    }
}

/// What the integrator reports to: maxima at every step; samples at every step, or at the
/// start of each phase and on the output grid.
pub(super) struct Recorder<'d, 'b, M: Model> {
    pub(super) records: &'d Records<'d, M>,
    pub(super) branch: &'b mut Branch<M::Regime>,
    pub(super) first: bool,
}

impl<M: Model> Observer<Evaluation> for Recorder<'_, '_, M> {
    fn step(&mut self, t: f64, y: &StateVec, dy: &StateVec, e: Option<&Evaluation>) {
        self.branch.note(t, y, dy[VELOCITY]);
        if let (Some(dt), Some(e)) = (self.records.fixed_step, e) {
            // Drag D = c V|V| (V the air speed) changes V at the rate λ = (dD/dV) / M =
            // 2 |D| / (M |V|), and an Euler step is stable for it while λ dt <= 2 (its factor
            // 1 − λ dt within ±1). No air speed, no drag: nothing to judge.
            let air = self.records.frame.air_speed(y);
            let rate = 2.0 * e.drag.abs() / (e.mass * air);
            if air > 0.0 && rate * dt > 2.0 && self.branch.unstable.is_none() {
                self.branch.unstable = Some((t, 1.0 / rate));
            }
        }
        if let (true, Some(e)) = (self.wants_output(), e) {
            self.records.record(self.branch, t, y, dy, e);
        }
        self.first = false;
    }

    fn wants_output(&self) -> bool {
        self.branch.record.is_some() && (self.first || self.records.output_interval.is_none())
    }

    fn output_interval(&self) -> Option<f64> {
        if self.branch.record.is_some() {
            self.records.output_interval
        } else {
            None
        }
    }

    fn grid(&mut self, t: f64, y: &StateVec, dy: &StateVec, e: &Evaluation) {
        self.records.record(self.branch, t, y, dy, e);
    }
}
