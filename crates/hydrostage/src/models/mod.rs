//! Models: each turns a firing stage (and what it carries) into a right-hand side and the
//! events that end its phases. The flight driver does the rest (pad, staging, branches).

pub mod chang_weng;
pub mod refined;

use crate::flight::ballistic::Ballistic;
use crate::flight::{Phase, StateVec, Tank};
use crate::vehicle::{Environment, Stage};

/// The firing stage and what it carries.
#[derive(Debug, Clone, Copy)]
pub struct Segment<'a, P = ()> {
    /// The stage that fires; its outlet, inner area and drag area are the body's.
    pub stage: &'a Stage,
    /// The air and water.
    pub env: &'a Environment,
    /// Mass of everything carried above the firing stage (frozen stages), kg.
    pub payload_mass: f64,
    /// What the model derived once from the stage and the environment
    /// ([`Model::prepare`]), so that its right-hand side does not work it out again at
    /// every evaluation.
    pub prepared: P,
}

/// One evaluation of a model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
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

/// How a phase can end.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PhaseEnd {
    /// The water ran out.
    WaterDepleted,
    /// The pressure can drive nothing more out.
    AirDepleted,
    /// The outflow's relaxation became too fast to resolve: from here the outlet velocity
    /// is quasi-steady (a change of form within the water phase, not an event for users).
    QuasiSteady,
    /// The air flow stopped being choked (the pressure fell to the critical ratio): the
    /// refined model's change from sonic to subsonic outflow (a change of form within the
    /// air phase, not an event for users).
    Unchoked,
}

/// A firing stage's tank as the record shows it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankView {
    /// Absolute pressure, Pa.
    pub pressure: f64,
    /// Water volume, m³.
    pub water_volume: f64,
    /// Air volume, m³ (what the model tracks; see the model).
    pub air_volume: f64,
}

/// The physics of a model.
pub trait Model {
    /// Constants of a firing stage that the right-hand side needs and that depend only on
    /// the stage, the environment and the model (e.g. powers of the charge's expansion).
    type Prepared: Copy;

    /// Works out [`Model::Prepared`] for `stage` (once per phase, not per evaluation).
    fn prepare(&self, stage: &Stage, env: &Environment) -> Self::Prepared;

    /// The tank of `stage` at launch.
    fn initial_tank(&self, stage: &Stage, env: &Environment) -> Tank;

    /// The phase `stage` fires in first, given its tank. The driver ends it at once if one
    /// of its ends already holds.
    fn initial_phase(&self, stage: &Stage, env: &Environment, tank: &Tank) -> Phase;

    /// `dy/dt` and forces of the body firing `seg.stage` in `phase`, before any pad rule.
    fn evaluate(&self, seg: &Segment<'_, Self::Prepared>, phase: Phase, y: &StateVec)
        -> Evaluation;

    /// `dy/dt` alone, exactly as [`Model::evaluate`] gives it (for evaluations whose forces
    /// nobody records).
    fn rate(&self, seg: &Segment<'_, Self::Prepared>, phase: Phase, y: &StateVec) -> StateVec {
        self.evaluate(seg, phase, y).dy
    }

    /// Pressure and volumes of a tank of `stage` in `phase` (`Waiting` for a carried
    /// stage).
    fn tank_view(&self, phase: Phase, stage: &Stage, env: &Environment, tank: &Tank) -> TankView;

    /// The ways `phase` can end.
    fn phase_ends(&self, phase: Phase) -> &'static [PhaseEnd];

    /// Event function of `end` in `phase`: negative while the phase goes on, zero or
    /// positive once it has ended.
    fn phase_end_value(
        &self,
        end: PhaseEnd,
        phase: Phase,
        stage: &Stage,
        env: &Environment,
        tank: &Tank,
    ) -> f64;

    /// Puts the tank into the state `end` leaves it in and returns the next phase.
    fn end_phase(&self, end: PhaseEnd, stage: &Stage, env: &Environment, tank: &mut Tank) -> Phase;

    /// Mass of `stage` with the given tank when carried by another stage, kg.
    fn carried_mass(&self, stage: &Stage, env: &Environment, tank: &Tank) -> f64;

    /// Typical magnitudes of the tank slots, for the adaptive integrator's absolute
    /// tolerance (e.g. the bottle volume, the water mass at launch).
    fn tank_scale(&self, phase: Phase, stage: &Stage, env: &Environment) -> Tank;

    /// Whether separation is located at its exact instant by adaptive integrators (true),
    /// or taken at the end of the step in which it happened (false).
    fn exact_separation(&self) -> bool {
        true
    }

    /// The body's coast (`Phase::Coast`) at `y`, if [`Model::evaluate`] makes it exactly
    /// the ballistic ODE `S' = V`, `V' = −g − k V|V|` at constant mass and frozen tank: then
    /// an adaptive run may fly it in closed form (`flight::ballistic`). `None` (the
    /// default): the coast is integrated.
    fn ballistic_coast(
        &self,
        _seg: &Segment<'_, Self::Prepared>,
        _y: &StateVec,
    ) -> Option<Ballistic> {
        None
    }

    /// A first step, s, for an adaptive integrator entering `phase` with the tank `tank`
    /// of `seg.stage`, at the model's default tolerance, where the model knows the time
    /// scale of the phase's start better than an estimate from the derivatives there can
    /// give (the driver scales it as the fifth root of the tolerance in force, as the
    /// step's error goes as h⁵). `None` (the default): the integrator estimates one.
    fn first_step(
        &self,
        _seg: &Segment<'_, Self::Prepared>,
        _phase: Phase,
        _tank: &Tank,
    ) -> Option<f64> {
        None
    }
}
