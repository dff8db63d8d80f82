//! One phase of one body as the integrator sees it: the model's right-hand side in the
//! firing stage's regime, the pad's rule, and the event functions the phase watches.

use super::frame::{hold, Frame, View};
use super::motion::Motion;
use super::tube::TubeGas;
use crate::models::state::{compose_3d, tank_of, HEIGHT, VELOCITY, VX, VY, X, Y};
use crate::models::{End, Evaluation, Model, Segment};
use crate::ode::{Dynamics, StateVec, MAX_EVENTS};

/// The events a phase watches, in the order they are handled when several fire at once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Watch<R> {
    End(End<R>),
    LiftOff,
    /// The nozzle leaves the launch tube's end.
    TubeExit,
    /// The body leaves the rail's end.
    RailExit,
    /// A canopy deploys or opens at this time, s.
    Timer(f64),
    /// The body comes down through this height, m, where a canopy waits.
    Height(f64),
    Separation,
    Apogee,
    Landing,
}

/// One phase of one body, as the integrator sees it.
pub(super) struct PhaseSystem<'a, M: Model> {
    pub(super) model: &'a M,
    /// The flight's three dimensions: the models' view along the axis.
    pub(super) frame: &'a Frame,
    pub(super) seg: Segment<'a, M::Prepared>,
    pub(super) regime: M::Regime,
    pub(super) motion: Motion,
    /// Pressure of the stage above (frozen) and the valve's DP, while a stage is carried.
    pub(super) above: Option<(f64, f64)>,
    pub(super) watches: [Watch<M::Regime>; MAX_EVENTS],
    pub(super) n_watches: usize,
    /// The launch tube's gas while the body slides up it ([`Motion::LaunchTube`]), and the
    /// model's coast regime, in which the body's mass and drag are evaluated then (no
    /// water flows).
    pub(super) tube: Option<(TubeGas, M::Regime)>,
    /// The deployed canopies' drag area `a + b t`, m² ([`super::canopy::drag_area_line`]),
    /// and `½ ρ_air`, kg/m³.
    pub(super) canopy: (f64, f64),
    pub(super) half_rho: f64,
    /// A coast off the vertical or in wind whose model makes it the ballistic ODE
    /// ([`Model::ballistic_coast`]): its `k` (drag over mass, 1/m, the open canopies'
    /// included) and the body's mass, kg. The coast is then evaluated in three dimensions
    /// at once, `dV/dt = −k |V_rel| V_rel − g ẑ`, without the model's view along the axis:
    /// the same forces, the drag opposing `V_rel` and the mass constant, at a fraction of
    /// the cost (a flight in wind spends most of its evaluations coasting).
    pub(super) coast: Option<(f64, f64)>,
}

impl<M: Model> PhaseSystem<'_, M> {
    /// The acceleration `dv` along the axis the model gives at the view `v` less what the
    /// pad does not feel ([`Model::unfelt_on_pad`]): the body lifts off when this is
    /// forward.
    pub(super) fn pad_net(&self, v: &View, dv: f64) -> f64 {
        Frame::along_axis(&self.seg, v, |seg| {
            dv - self.model.unfelt_on_pad(seg, self.regime, &v.y)
        })
    }

    /// [`PhaseSystem::pad_net`] where the state is the model's view
    /// ([`Frame::plain`](super::frame::Frame)).
    #[inline]
    fn plain_pad_net(&self, y: &StateVec, dv: f64) -> f64 {
        dv - self.model.unfelt_on_pad(&self.seg, self.regime, y)
    }

    pub(super) fn pressure(&self, y: &StateVec) -> f64 {
        if let Some((tube, _)) = &self.tube {
            return tube.pressure(self.frame.along(y));
        }
        self.model
            .tank_view(self.regime, self.seg.stage, self.seg.env, &tank_of(y))
            .pressure
    }

    /// Adds the canopies' drag at `t` to `e`, for the view `v` (its drag along the axis). A
    /// canopy deployed while the stage still fires slows the body but not the water in it:
    /// the water's apparent gravity is the model's (the flight warns of such a deployment).
    #[inline]
    fn add_canopy(&self, t: f64, v: &View, e: &mut Evaluation) {
        let (a, b) = self.canopy;
        let area = (a + b * t).max(0.0);
        let u = v.y[VELOCITY];
        let drag = self.half_rho * area * u * u.abs();
        e.drag += drag;
        e.dy[VELOCITY] -= drag / e.mass;
    }

    #[inline]
    fn has_canopy(&self) -> bool {
        self.canopy != (0.0, 0.0)
    }

    /// On the launch tube: the body's coast (mass, drag, gravity, a frozen tank) with the
    /// tube's force `(P − P_a) A_o` as its thrust.
    #[inline]
    fn on_tube(&self, tube: &TubeGas, coast: M::Regime, y: &StateVec, v: &View) -> Evaluation {
        let mut e = Frame::along_axis(&self.seg, v, |seg| self.model.evaluate(seg, coast, &v.y));
        e.thrust = tube.force(self.frame.along(y));
        e.dy[VELOCITY] += e.thrust / e.mass;
        e
    }

    /// The model's evaluation at the view `v` of `y`, with the canopies and the pad's
    /// rule, in the view's terms.
    #[inline(always)]
    fn eval_view(&self, t: f64, v: &View) -> Evaluation {
        let mut e = Frame::along_axis(&self.seg, v, |seg| {
            self.model.evaluate(seg, self.regime, &v.y)
        });
        if self.has_canopy() {
            self.add_canopy(t, v, &mut e);
        }
        e
    }
}

impl<M: Model> PhaseSystem<'_, M> {
    /// The ballistic coast's rates at `y` and its drag, N (see [`PhaseSystem::coast`]).
    #[inline(always)]
    fn ballistic(&self, k: f64, mass: f64, y: &StateVec) -> (StateVec, f64) {
        let [we, wn] = self.frame.air_at(y[HEIGHT]);
        let rel = [y[VX] - we, y[VY] - wn, y[VELOCITY]];
        let speed = (rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2]).sqrt();
        let c = k * speed;
        let mut dy = [0.0; crate::ode::DIM];
        dy[X] = y[VX];
        dy[Y] = y[VY];
        dy[HEIGHT] = y[VELOCITY];
        dy[VX] = -c * rel[0];
        dy[VY] = -c * rel[1];
        dy[VELOCITY] = -c * rel[2] - self.frame.gravity;
        (dy, c * speed * mass)
    }
}

impl<M: Model> Dynamics for PhaseSystem<'_, M> {
    type Output = Evaluation;

    fn eval(&self, t: f64, y: &StateVec) -> (StateVec, Evaluation) {
        if self.frame.plain && self.tube.is_none() && self.motion != Motion::Stand {
            // The vertical flight from the ground: the state is the model's view.
            let mut e = self.model.evaluate(&self.seg, self.regime, y);
            if self.has_canopy() {
                let v = View {
                    y: *y,
                    axis: [0.0, 0.0, 1.0],
                    gravity: self.frame.gravity,
                };
                self.add_canopy(t, &v, &mut e);
            }
            if self.motion == Motion::Pad && self.plain_pad_net(y, e.dy[VELOCITY]) <= 0.0 {
                hold(&mut e.dy);
            }
            return (e.dy, e);
        }
        if let Some((k, mass)) = self.coast {
            let (dy, drag) = self.ballistic(k, mass, y);
            let e = Evaluation {
                dy,
                thrust: 0.0,
                drag,
                mass,
                jet_velocity: 0.0,
                mass_flow: 0.0,
            };
            return (dy, e);
        }
        let v = self.frame.view(self.motion, y);
        if let Some((tube, coast)) = &self.tube {
            let mut e = self.on_tube(tube, *coast, y, &v);
            if self.has_canopy() {
                self.add_canopy(t, &v, &mut e);
            }
            e.dy = self.frame.rates(self.motion, y, &v, &e.dy);
            return (e.dy, e);
        }
        if self.motion == Motion::Stand {
            let mut e = Frame::along_axis(&self.seg, &v, |seg| {
                self.model.evaluate_held(seg, self.regime, &v.y)
            });
            hold(&mut e.dy);
            return (e.dy, e);
        }
        let mut e = self.eval_view(t, &v);
        // On the pad: while the net force points back, the pad holds the rocket at rest.
        let held = self.motion == Motion::Pad && self.pad_net(&v, e.dy[VELOCITY]) <= 0.0;
        e.dy = self.frame.rates(self.motion, y, &v, &e.dy);
        if held {
            hold(&mut e.dy);
        }
        (e.dy, e)
    }

    fn rate(&self, t: f64, y: &StateVec) -> StateVec {
        if let Some((k, mass)) = self.coast {
            return self.ballistic(k, mass, y).0;
        }
        if self.tube.is_some() || self.has_canopy() || self.motion == Motion::Stand {
            return self.eval(t, y).0;
        }
        if self.frame.plain {
            // The vertical flight from the ground: the state is the model's view.
            let mut dy = self.model.rate(&self.seg, self.regime, y);
            if self.motion == Motion::Pad && self.plain_pad_net(y, dy[VELOCITY]) <= 0.0 {
                hold(&mut dy);
            }
            return dy;
        }
        let v = self.frame.view(self.motion, y);
        let dv = Frame::along_axis(&self.seg, &v, |seg| self.model.rate(seg, self.regime, &v.y));
        let held = self.motion == Motion::Pad && self.pad_net(&v, dv[VELOCITY]) <= 0.0;
        let mut dy = self.frame.rates(self.motion, y, &v, &dv);
        // On the pad: while the net force points back, the pad holds the rocket at rest.
        if held {
            hold(&mut dy);
        }
        dy
    }

    fn event_count(&self) -> usize {
        self.n_watches
    }

    #[inline(always)]
    fn event(&self, i: usize, t: f64, y: &StateVec) -> f64 {
        let env = self.seg.env;
        match self.watches[i] {
            Watch::End(end)
                if self.frame.plain || !self.model.end_reads_motion(end, self.regime) =>
            {
                self.model.end_value_at(end, self.regime, &self.seg, y)
            }
            Watch::End(end) => {
                let v = self.frame.view(self.motion, y);
                Frame::along_axis(&self.seg, &v, |seg| {
                    self.model.end_value_at(end, self.regime, seg, &v.y)
                })
            }
            Watch::LiftOff => {
                let v = self.frame.view(self.motion, y);
                let dv = Frame::along_axis(&self.seg, &v, |seg| {
                    self.model.evaluate(seg, self.regime, &v.y).dy[VELOCITY]
                });
                self.pad_net(&v, dv)
            }
            Watch::Separation => match self.above {
                Some((p_up, dp)) => (p_up - self.pressure(y) - dp) / env.ambient_pressure,
                None => -1.0,
            },
            Watch::TubeExit => match &self.tube {
                Some((tube, _)) => (self.frame.along(y) - tube.length) / tube.length,
                None => -1.0,
            },
            Watch::RailExit => {
                let l = self.frame.rail_length;
                (self.frame.along(y) - l) / l
            }
            Watch::Timer(at) => (t - at) / at.abs().max(1.0),
            Watch::Height(h) => (h - y[HEIGHT]) / h.max(1.0),
            Watch::Apogee => -y[VELOCITY],
            Watch::Landing => -y[HEIGHT],
        }
    }

    fn active(&self) -> usize {
        // A vertical flight in calm air never moves its horizontal components.
        if self.frame.vertical {
            crate::ode::ACTIVE_SHORT
        } else {
            crate::ode::DIM
        }
    }

    fn event_located(&self, i: usize) -> bool {
        self.watches[i] != Watch::Separation || self.model.exact_separation()
    }

    fn error_scale(&self) -> StateVec {
        let tank = self
            .model
            .tank_scale(self.regime, self.seg.stage, self.seg.env);
        compose_3d([1.0; 3], [1.0; 3], &tank)
    }
}
