//! What the integrator reports to: the maxima of a branch and the samples of its record.

use super::branch::Branch;
use super::driver::Driver;
use super::record::{Sample, StageSample};
use crate::models::state::{tank_of, HEIGHT, VELOCITY};
use crate::models::{Evaluation, Model};
use crate::ode::{Integrator, Observer, StateVec};

impl<M: Model, I: Integrator> Driver<'_, M, I> {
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
        let Some(rec) = b.record.as_mut() else {
            return;
        };
        let stage = &self.rocket.stages()[b.active];
        let view = self.model.tank_view(b.regime, stage, self.env, &tank_of(y));
        let (first, active, end, phase) = (b.first, b.active, b.end, b.phase);
        let regime = self.model.label(b.regime);
        let slots = (0..self.rocket.stages().len()).map(|s| {
            if s < first.max(active) || s >= end {
                None
            } else if s == active {
                Some(StageSample {
                    phase,
                    regime,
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
            },
            slots,
        );
    }
}

/// What the integrator reports to: maxima at every step; samples at every step, or at the
/// start of each phase and on the output grid.
pub(super) struct Recorder<'d, 'b, M: Model, I> {
    pub(super) driver: &'d Driver<'d, M, I>,
    pub(super) branch: &'b mut Branch<M::Regime>,
    pub(super) first: bool,
}

impl<M: Model, I: Integrator> Observer<Evaluation> for Recorder<'_, '_, M, I> {
    fn step(&mut self, t: f64, y: &StateVec, dy: &StateVec, e: Option<&Evaluation>) {
        self.branch.note(t, y, dy[VELOCITY]);
        if let (true, Some(e)) = (self.wants_output(), e) {
            self.driver.record(self.branch, t, y, dy, e);
        }
        self.first = false;
    }

    fn wants_output(&self) -> bool {
        self.branch.record.is_some() && (self.first || self.driver.output_interval.is_none())
    }

    fn output_interval(&self) -> Option<f64> {
        if self.branch.record.is_some() {
            self.driver.output_interval
        } else {
            None
        }
    }

    fn grid(&mut self, t: f64, y: &StateVec, dy: &StateVec, e: &Evaluation) {
        self.driver.record(self.branch, t, y, dy, e);
    }
}
