//! What an integrator sees: a right-hand side and event functions.

use super::StateVec;

/// A system of ODEs with event functions, as integrators see it.
///
/// An event `i` fires where its function `event(i, t, y)` goes from negative to zero or
/// positive. The system never sees a step size: the physics does not depend on how it is
/// integrated (a model that needs a step, like the paper's forward difference of Eq. (12),
/// is configured with it when it is built).
pub trait Dynamics {
    /// What an evaluation yields besides `dy/dt` (forces, mass), for the record.
    type Output: Copy;

    /// `dy/dt` at `(t, y)` and the quantities computed on the way.
    fn eval(&self, t: f64, y: &StateVec) -> (StateVec, Self::Output);

    /// `dy/dt` alone, as [`Dynamics::eval`] gives it: for the evaluations whose by-products
    /// nobody records (an adaptive integrator's inner stages). A system may compute it more
    /// cheaply, never differently.
    fn rate(&self, t: f64, y: &StateVec) -> StateVec {
        self.eval(t, y).0
    }

    /// How many event functions there are.
    fn event_count(&self) -> usize;

    /// Event function `i` at `(t, y)`.
    fn event(&self, i: usize, t: f64, y: &StateVec) -> f64;

    /// Whether adaptive integrators locate event `i` at its exact instant (true), or let
    /// it fire at the end of the step in which its function changed sign (false).
    fn event_located(&self, _i: usize) -> bool {
        true
    }

    /// How many of the state's components, from the first, change: the integrators step
    /// those alone and carry the rest as they are (their rates must be 0). [`DIM`](super::DIM)
    /// unless the system knows its last components stay put (a vertical flight's horizontal
    /// position and velocity): stepping five numbers rather than nine is much of a step's
    /// cost. [`ACTIVE_SHORT`](super::ACTIVE_SHORT) or `DIM`.
    fn active(&self) -> usize {
        super::DIM
    }

    /// Typical magnitude of each state component: the absolute tolerance of adaptive
    /// integrators is `atol` times this.
    fn error_scale(&self) -> StateVec {
        [1.0; super::DIM]
    }
}

/// Most event functions a system may have.
pub const MAX_EVENTS: usize = 8;

/// Every event function of `sys` at `(t, y)` (unused slots 0).
pub fn event_values<D: Dynamics>(sys: &D, t: f64, y: &StateVec) -> [f64; MAX_EVENTS] {
    let mut g = [0.0; MAX_EVENTS];
    for (i, gi) in g
        .iter_mut()
        .enumerate()
        .take(sys.event_count().min(MAX_EVENTS))
    {
        *gi = sys.event(i, t, y);
    }
    g
}

/// Whether an event function went from `g0` to `g1` across its firing threshold: from
/// negative to zero or positive, or from exactly zero to positive.
pub fn crossed(g0: f64, g1: f64) -> bool {
    (g0 < 0.0 && g1 >= 0.0) || (g0 == 0.0 && g1 > 0.0)
}

/// Event functions that fired, as a bit set over their indices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Fired(pub u32);

impl Fired {
    /// Whether event `i` fired.
    pub fn contains(self, i: usize) -> bool {
        self.0 & (1 << i) != 0
    }
    /// Marks event `i`.
    pub fn insert(&mut self, i: usize) {
        self.0 |= 1 << i;
    }
    /// Whether none fired.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }
}

/// Why an integration stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stop {
    /// One or more events fired at `t`; `y` is the state there.
    Event {
        /// Time, s.
        t: f64,
        /// State at `t`.
        y: StateVec,
        /// Which events.
        fired: Fired,
        /// The step size the integrator would have tried next, s (NaN when there is none,
        /// as after a closed-form coast: the next phase estimates its own).
        step_hint: f64,
    },
    /// `t_end` was reached.
    End {
        /// Time, s (>= t_end, up to rounding: Euler allows 1e-6 of a step short).
        t: f64,
        /// State at `t`.
        y: StateVec,
    },
    /// The step budget ran out.
    StepLimit {
        /// Time reached, s.
        t: f64,
    },
    /// The state or its derivative stopped being finite.
    NonFinite {
        /// Time reached, s.
        t: f64,
    },
    /// An adaptive step shrank below what the time's precision can resolve.
    StepSizeUnderflow {
        /// Time reached, s.
        t: f64,
    },
}

/// Work done by an integrator, for reports and benchmarks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct SolverStats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (adaptive integrators only).
    pub rejected_steps: u64,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
    /// Phases flown in closed form rather than stepped (each leg of a coast flown by
    /// `flight::ballistic`: up to the apogee, down to the landing); their evaluations (the
    /// record's samples) count in `evaluations`, nothing in `steps`.
    pub analytic_phases: u64,
}

/// Where an integration starts and how far it may go.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    /// Start time, s.
    pub t0: f64,
    /// Start state.
    pub y0: StateVec,
    /// Stop when time reaches this, s.
    pub t_end: f64,
    /// Take at most this many steps.
    pub max_steps: u64,
    /// A first step size to try, s, e.g. what the integrator proposed when the previous
    /// phase stopped at an event; `None`: the integrator estimates one.
    pub step_hint: Option<f64>,
}

/// Receives every accepted step, and points on a fixed output grid if it asks for them.
pub trait Observer<O> {
    /// Called at the start of every accepted step (and so at `t0`), with the derivative
    /// `dy` evaluated there and what came with it: `out` is `Some` whenever
    /// [`wants_output`](Self::wants_output) said so before the step.
    fn step(&mut self, t: f64, y: &StateVec, dy: &StateVec, out: Option<&O>);

    /// Whether the next [`step`](Self::step) needs the model's outputs (thrust, mass, ...)
    /// beside `dy`. An observer that keeps only maxima answers `false`, and an adaptive
    /// integrator then evaluates just `dy/dt` at the step's end (a summary-only flight
    /// spends a sixth of its time less on the right-hand side).
    fn wants_output(&self) -> bool {
        true
    }

    /// The spacing of the output grid (multiples of it from t = 0), s, if this observer
    /// wants points on one.
    fn output_interval(&self) -> Option<f64> {
        None
    }

    /// A point of the output grid strictly after `t0`: adaptive integrators interpolate it
    /// from their dense output; fixed-step ones give the first step at or after it.
    fn grid(&mut self, _t: f64, _y: &StateVec, _dy: &StateVec, _out: &O) {}
}

/// The first multiple of `interval` strictly after `t` (by more than a rounding error).
pub fn next_grid_time(t: f64, interval: f64) -> f64 {
    let k = (t / interval * (1.0 + 1e-12)).floor() + 1.0;
    k * interval
}

/// Something that advances a [`Dynamics`] until an event fires or the span ends.
pub trait Integrator {
    /// Integrates `sys` over `span`, reporting accepted steps to `observer` and adding its
    /// work to `stats`.
    fn integrate<D: Dynamics, O: Observer<D::Output> + ?Sized>(
        &self,
        sys: &D,
        span: Span,
        stats: &mut SolverStats,
        observer: &mut O,
    ) -> Stop;
}
