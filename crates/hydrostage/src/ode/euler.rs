//! The paper's explicit Euler stepping, Eqs. (14), (17)–(19), at a fixed step.

use super::dynamics::{
    crossed, event_values, next_grid_time, Dynamics, Fired, Integrator, Observer, SolverStats,
    Span, Stop, MAX_EVENTS,
};
use super::DIM;

/// Explicit Euler at a fixed step `dt`: `y(t + dt) = y(t) + dt · f(t, y(t))`.
///
/// Events are not located inside a step: an event fires at the end of the first step after
/// which its function is zero or positive, as the paper's procedure checks its conditions
/// once per step (a function that starts at exactly zero fires once it is positive).
#[derive(Debug, Clone, Copy)]
pub struct Euler {
    dt: f64,
}

impl Euler {
    /// Euler with step `dt` s (the caller has validated it).
    pub fn new(dt: f64) -> Self {
        Self { dt }
    }
}

/// Fraction of a step by which a time may fall short of `t_end` and still count as
/// reaching it (rounding slack, see the end test in `integrate`).
const END_SLACK: f64 = 1e-6;

impl Integrator for Euler {
    fn integrate<D: Dynamics, O: Observer<D::Output> + ?Sized>(
        &self,
        sys: &D,
        span: Span,
        stats: &mut SolverStats,
        observer: &mut O,
    ) -> Stop {
        let active = sys.active().min(DIM);
        let Span {
            t0,
            y0,
            t_end,
            max_steps,
            step_hint: _,
        } = span;
        let n_events = sys.event_count().min(MAX_EVENTS);
        let mut g = event_values(sys, t0, &y0);
        let mut y = y0;
        let mut n: u64 = 0;
        let interval = observer.output_interval();
        let mut next_grid = interval.map_or(f64::INFINITY, |dt| next_grid_time(t0, dt));
        loop {
            // Time as t0 + n·dt, so that it does not drift over 10⁵ steps.
            let t = t0 + n as f64 * self.dt;
            // A t_end a whole number of steps away can be missed by a few ulps (each phase
            // restarts the count at its own t0), which would cost one step more than the
            // ceil(t_max / dt) that settings validation allows: count such a t as reached.
            if t >= t_end - END_SLACK * self.dt {
                return Stop::End { t, y };
            }
            if n >= max_steps {
                return Stop::StepLimit { t };
            }
            let (dy, out) = sys.eval(t, &y);
            stats.evaluations += 1;
            observer.step(t, &y, &dy, Some(&out));
            if let Some(interval) = interval {
                if n > 0 && t >= next_grid - 1e-9 * self.dt {
                    observer.grid(t, &y, &dy, &out);
                    next_grid = next_grid_time(t, interval);
                }
            }
            let mut next = y;
            for j in 0..active {
                next[j] += self.dt * dy[j];
            }
            n += 1;
            stats.steps += 1;
            let t_next = t0 + n as f64 * self.dt;
            if !next.iter().all(|v| v.is_finite()) {
                return Stop::NonFinite { t: t_next };
            }
            let mut fired = Fired::default();
            for (i, gi) in g.iter_mut().enumerate().take(n_events) {
                let new = sys.event(i, t_next, &next);
                // A function that is exactly zero before the step (a body lifting off at
                // S = 0 has Landing's -S = 0) fires once it turns positive.
                if crossed(*gi, new) {
                    fired.insert(i);
                }
                *gi = new;
            }
            y = next;
            if !fired.is_empty() {
                return Stop::Event {
                    t: t_next,
                    y,
                    fired,
                    step_hint: self.dt,
                };
            }
        }
    }
}
