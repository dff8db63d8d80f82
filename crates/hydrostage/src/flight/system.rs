//! One phase of one body as the integrator sees it: the model's right-hand side in the
//! firing stage's regime, the pad's rule, and the event functions the phase watches.

use super::motion::Motion;
use crate::models::state::{compose, tank_of, HEIGHT, VELOCITY};
use crate::models::{End, Evaluation, Model, Segment};
use crate::ode::{Dynamics, StateVec, MAX_EVENTS};

/// The events a phase watches, in the order they are handled when several fire at once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Watch<R> {
    End(End<R>),
    LiftOff,
    Separation,
    Apogee,
    Landing,
}

/// One phase of one body, as the integrator sees it.
pub(super) struct PhaseSystem<'a, M: Model> {
    pub(super) model: &'a M,
    pub(super) seg: Segment<'a, M::Prepared>,
    pub(super) regime: M::Regime,
    pub(super) motion: Motion,
    /// Pressure of the stage above (frozen) and the valve's DP, while a stage is carried.
    pub(super) above: Option<(f64, f64)>,
    pub(super) watches: [Watch<M::Regime>; MAX_EVENTS],
    pub(super) n_watches: usize,
}

impl<M: Model> PhaseSystem<'_, M> {
    /// The acceleration `dv` of the model at `y` less what the pad does not feel
    /// ([`Model::unfelt_on_pad`]): the body lifts off when this is upward.
    pub(super) fn pad_net(&self, y: &StateVec, dv: f64) -> f64 {
        dv - self.model.unfelt_on_pad(&self.seg, self.regime, y)
    }

    pub(super) fn pressure(&self, y: &StateVec) -> f64 {
        self.model
            .tank_view(self.regime, self.seg.stage, self.seg.env, &tank_of(y))
            .pressure
    }
}

impl<M: Model> Dynamics for PhaseSystem<'_, M> {
    type Output = Evaluation;

    fn eval(&self, _t: f64, y: &StateVec) -> (StateVec, Evaluation) {
        let mut e = self.model.evaluate(&self.seg, self.regime, y);
        // On the pad: while the net force points down, the pad holds the rocket at rest.
        if self.motion == Motion::Pad && self.pad_net(y, e.dy[VELOCITY]) <= 0.0 {
            e.dy[HEIGHT] = 0.0;
            e.dy[VELOCITY] = 0.0;
        }
        (e.dy, e)
    }

    fn rate(&self, _t: f64, y: &StateVec) -> StateVec {
        let mut dy = self.model.rate(&self.seg, self.regime, y);
        // On the pad: while the net force points down, the pad holds the rocket at rest.
        if self.motion == Motion::Pad && self.pad_net(y, dy[VELOCITY]) <= 0.0 {
            dy[HEIGHT] = 0.0;
            dy[VELOCITY] = 0.0;
        }
        dy
    }

    fn event_count(&self) -> usize {
        self.n_watches
    }

    #[inline(always)]
    fn event(&self, i: usize, _t: f64, y: &StateVec) -> f64 {
        let env = self.seg.env;
        match self.watches[i] {
            Watch::End(end) => self.model.end_value_at(end, self.regime, &self.seg, y),
            Watch::LiftOff => self.pad_net(
                y,
                self.model.evaluate(&self.seg, self.regime, y).dy[VELOCITY],
            ),
            Watch::Separation => match self.above {
                Some((p_up, dp)) => (p_up - self.pressure(y) - dp) / env.ambient_pressure,
                None => -1.0,
            },
            Watch::Apogee => -y[VELOCITY],
            Watch::Landing => -y[HEIGHT],
        }
    }

    fn event_located(&self, i: usize) -> bool {
        self.watches[i] != Watch::Separation || self.model.exact_separation()
    }

    fn error_scale(&self) -> StateVec {
        let tank = self
            .model
            .tank_scale(self.regime, self.seg.stage, self.seg.env);
        compose(1.0, 1.0, &tank)
    }
}
