//! Models: each turns a firing stage (and what it carries) into a right-hand side, the
//! ends of its phases and its first steps, from plain numbers (it never sees the
//! integrator). The flight driver does the rest: the pad, the sequence of phases, staging
//! and branches.
//!
//! - [`phase`]: the phases a stage goes through, as the flight sequences them;
//! - [`state`]: the layout of a body's state (height, velocity, the firing stage's tank);
//! - [`chang_weng`]: the paper's model; [`refined`]: the refined model.

pub(crate) mod chang_weng;
pub mod phase;
pub(crate) mod refined;
pub(crate) mod state;

use std::fmt::Debug;

pub use phase::Phase;
use state::Tank;

use crate::ode::StateVec;
use crate::physics::ballistic::Ballistic;
use crate::vehicle::{Environment, Stage};

/// The firing stage and what it carries.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Segment<'a, P = ()> {
    /// The stage that fires; its outlet, inner area and drag area are the body's.
    pub stage: &'a Stage,
    /// The air and water.
    pub env: &'a Environment,
    /// Mass of everything carried above the firing stage (frozen stages), kg.
    pub payload_mass: f64,
    /// What the model derived once from the stage and the environment
    /// ([`Model::prepare`]), so that its right-hand side does not work it out again at
    /// every evaluation. Held by reference: the flight's three-dimensional path copies
    /// the segment at every evaluation off the vertical (with gravity along the body's
    /// axis), and the prepared constants are many.
    pub prepared: &'a P,
}

/// One evaluation of a model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Evaluation {
    /// `dy/dt`; `dy[VELOCITY]` is the acceleration, m/s².
    pub dy: StateVec,
    /// Propulsive force on the body, N (up is +).
    pub thrust: f64,
    /// Drag, N (positive when it acts downward).
    pub drag: f64,
    /// Mass of the body, kg.
    pub mass: f64,
    /// Outlet velocity of the jet relative to the rocket, m/s (0 when nothing flows).
    pub jet_velocity: f64,
    /// Mass flow out of the nozzle, kg/s (water or air; 0 when nothing flows).
    pub mass_flow: f64,
}

/// How a firing phase can end; the flight then moves the stage to its next phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum PhaseEnd {
    /// The water ran out: the stage goes on to its air phase.
    WaterDepleted,
    /// The pressure can drive nothing more out: the stage is spent.
    AirDepleted,
}

impl PhaseEnd {
    /// The phase a stage goes on in after this end.
    pub(crate) fn next(self) -> Phase {
        match self {
            Self::WaterDepleted => Phase::Air,
            Self::AirDepleted => Phase::Coast,
        }
    }
}

/// How a model's regime can end: with its phase, or by a change of the model's own form
/// within the phase (not an event for users).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum End<R> {
    /// The phase ends.
    Phase(PhaseEnd),
    /// The phase goes on in regime `R`.
    Regime(R),
}

/// A firing stage's tank as the record shows it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TankView {
    /// Absolute pressure, Pa.
    pub pressure: f64,
    /// Water volume, m³.
    pub water_volume: f64,
    /// Air volume, m³ (what the model tracks; see the model).
    pub air_volume: f64,
}

/// The physics of a model.
pub(crate) trait Model {
    /// Constants of a firing stage that the right-hand side needs and that depend only on
    /// the stage, the environment and the model (e.g. powers of the charge's expansion).
    type Prepared: Copy;

    /// The forms the model gives the phases: one per phase, or more where the model
    /// changes its equations within a phase (the refined model's quasi-steady outflow).
    type Regime: Copy + PartialEq + Debug + 'static;

    /// Works out [`Model::Prepared`] for `stage` (once per flight, not per evaluation).
    fn prepare(&self, stage: &Stage, env: &Environment) -> Self::Prepared;

    /// The tank of `stage` at launch.
    fn initial_tank(&self, stage: &Stage, env: &Environment) -> Tank;

    /// The phase `stage` fires in first, given its tank: [`Phase::Water`] or
    /// [`Phase::Air`]. The driver ends it at once if one of its ends already holds.
    fn firing_phase(&self, stage: &Stage, env: &Environment, tank: &Tank) -> Phase;

    /// The regime in which `stage` enters `phase` with `tank`.
    fn regime(&self, phase: Phase) -> Self::Regime;

    /// The record's name for `regime` where it is not the plain form of its phase.
    fn label(&self, _regime: Self::Regime) -> Option<&'static str> {
        None
    }

    /// `dy/dt` and forces of the body firing `seg.stage` in `regime`, before any pad rule.
    fn evaluate(
        &self,
        seg: &Segment<'_, Self::Prepared>,
        regime: Self::Regime,
        y: &StateVec,
    ) -> Evaluation;

    /// [`Model::evaluate`] for a body held fixed (a test stand): it does not move, so what
    /// it carries feels g alone (the refined model's water column: no apparent gravity
    /// from the body's acceleration). The caller zeroes the motion's rates. The default is
    /// `evaluate`, for a model whose forces do not depend on the body's acceleration.
    fn evaluate_held(
        &self,
        seg: &Segment<'_, Self::Prepared>,
        regime: Self::Regime,
        y: &StateVec,
    ) -> Evaluation {
        self.evaluate(seg, regime, y)
    }

    /// `dy/dt` alone, exactly as [`Model::evaluate`] gives it (for evaluations whose forces
    /// nobody records).
    fn rate(
        &self,
        seg: &Segment<'_, Self::Prepared>,
        regime: Self::Regime,
        y: &StateVec,
    ) -> StateVec {
        self.evaluate(seg, regime, y).dy
    }

    /// Pressure and volumes of a tank of `stage` in `regime` (the waiting one for a
    /// carried stage).
    fn tank_view(
        &self,
        regime: Self::Regime,
        stage: &Stage,
        env: &Environment,
        tank: &Tank,
    ) -> TankView;

    /// The ways `regime` can end.
    fn ends(&self, regime: Self::Regime) -> &'static [End<Self::Regime>];

    /// Event function of `end` in `regime`: negative while the regime goes on, zero or
    /// positive once it has ended.
    fn end_value(
        &self,
        end: End<Self::Regime>,
        regime: Self::Regime,
        stage: &Stage,
        env: &Environment,
        tank: &Tank,
    ) -> f64;

    /// Event function of `end` in `regime` for the body of `seg` at `y`: as
    /// [`Model::end_value`] (the default), for a model whose ends depend on the body's
    /// motion as well as the tank (the refined model's quasi-steady switch, judged under
    /// the apparent gravity the body has). What the flight calls.
    fn end_value_at(
        &self,
        end: End<Self::Regime>,
        regime: Self::Regime,
        seg: &Segment<'_, Self::Prepared>,
        y: &StateVec,
    ) -> f64 {
        self.end_value(end, regime, seg.stage, seg.env, &state::tank_of(y))
    }

    /// Whether the event function of `end` in `regime` reads more of the body than its
    /// tank: its height, its velocity or gravity (along its axis, as the flight hands it
    /// to [`Model::end_value_at`]). Where it does not, a flight off the vertical evaluates
    /// it on the state as it is, without working out the body's view along its axis.
    /// `true` (the default) is always right.
    fn end_reads_motion(&self, _end: End<Self::Regime>, _regime: Self::Regime) -> bool {
        true
    }

    /// Puts the tank into the state `end` leaves it in.
    fn end(&self, end: End<Self::Regime>, stage: &Stage, env: &Environment, tank: &mut Tank);

    /// Mass of `stage` with the given tank when carried by another stage, kg.
    fn carried_mass(&self, stage: &Stage, env: &Environment, tank: &Tank) -> f64;

    /// Typical magnitudes of the tank slots, for the adaptive integrator's absolute
    /// tolerance (e.g. the bottle volume, the water mass at launch).
    fn tank_scale(&self, regime: Self::Regime, stage: &Stage, env: &Environment) -> Tank;

    /// The part of the acceleration [`Model::evaluate`] gives at `y`, m/s², that comes from
    /// no force a pad would feel: the pad holds the body while the rest is not upward. 0
    /// (the default) for a model whose forces are all real.
    fn unfelt_on_pad(
        &self,
        _seg: &Segment<'_, Self::Prepared>,
        _regime: Self::Regime,
        _y: &StateVec,
    ) -> f64 {
        0.0
    }

    /// The exponent n of the gas law `P V^n = const` by which the model's charge expands
    /// before any gas leaves (the launch tube's phase).
    fn gas_exponent(&self, env: &Environment) -> f64;

    /// Whether separation is located at its exact instant by adaptive integrators (true),
    /// or taken at the end of the step in which it happened (false).
    fn exact_separation(&self) -> bool {
        true
    }

    /// The body's coast at `y`, if [`Model::evaluate`] makes it exactly the ballistic ODE
    /// `S' = V`, `V' = −g − k V|V|` at constant mass and frozen tank: then an adaptive run
    /// may fly it in closed form (`flight::coast`). `None` (the default): the coast is
    /// integrated.
    fn ballistic_coast(
        &self,
        _seg: &Segment<'_, Self::Prepared>,
        _y: &StateVec,
    ) -> Option<Ballistic> {
        None
    }

    /// A first step, s, for an adaptive integrator entering `regime` with the tank `tank`
    /// of `seg.stage`, at the model's default tolerance, where the model knows the time
    /// scale of the regime's start better than an estimate from the derivatives there can
    /// give (the driver scales it as the fifth root of the tolerance in force, as the
    /// step's error goes as h⁵). `None` (the default): the integrator estimates one.
    fn first_step(
        &self,
        _seg: &Segment<'_, Self::Prepared>,
        _regime: Self::Regime,
        _tank: &Tank,
    ) -> Option<f64> {
        None
    }
}
